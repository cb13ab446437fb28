# kneelig: two commands for a newcomer.
#   make demo   set up .venv, simulate the paper's landing, write figures/, print a summary
#   make test   set up .venv with the test tools (and Debian's Chromium for the browser tests),
#               lint, type-check and run the test suite
PYTHON ?= python3
VENV ?= .venv
BIN := $(VENV)/bin

.PHONY: demo test setup setup-test setup-browser lint clean

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip

setup: $(BIN)/python
	$(BIN)/python -m pip install --quiet -e .

setup-test: $(BIN)/python
	$(BIN)/python -m pip install --quiet -e ".[test]"

demo: setup
	$(BIN)/kneelig simulate --output figures

# The viewer tests drive Debian's Chromium through Playwright, which cannot fetch a browser here.
setup-browser:
	@if [ ! -x /usr/bin/chromium ]; then \
		sudo=""; if [ "$$(id -u)" -ne 0 ]; then sudo="sudo"; fi; \
		$$sudo apt-get update && $$sudo apt-get install -y chromium; \
	fi

lint: setup-test
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/mypy

test: lint setup-browser
	$(BIN)/python -m pytest

clean:
	rm -rf $(VENV) figures .pytest_cache .mypy_cache .ruff_cache
