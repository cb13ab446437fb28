"""The README's printed summary is what `kneelig simulate` prints (robot_descriptions style)."""

from __future__ import annotations

import re
from pathlib import Path

from kneelig.cli import main

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_summary_matches_cli(tmp_path, capsys) -> None:
    block = re.search(r"<!-- summary:start -->\n```text\n(.*?)```", README.read_text(), re.S)
    assert block, "README lost its summary block"
    assert main(["simulate", "--output", str(tmp_path)]) == 0
    printed = capsys.readouterr().out.splitlines()
    expected = block.group(1).splitlines()
    # every line but the last: the energy drift varies in its last digits across machines
    assert printed[: len(expected) - 1] == expected[:-1]
    assert printed[len(expected) - 1].startswith("energy balance: max drift")


def test_readme_initial_velocity_table_matches_script() -> None:
    import importlib.util

    script = README.parent / "examples" / "initial_velocities.py"
    spec = importlib.util.spec_from_file_location("initial_velocities", script)
    assert spec and spec.loader
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    block = re.search(
        r"<!-- initial-velocities:start -->\n(.*?)\n<!-- initial-velocities:end -->",
        README.read_text(),
        re.S,
    )
    assert block, "README lost its initial-velocity table"
    assert block.group(1) == module.comparison_table()
