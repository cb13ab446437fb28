"""The human model's calibration reproduces its constants; the README shows `kneelig validate`."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from kneelig.body.human import CALIBRATED
from kneelig.cli import main
from kneelig.studies import validation

README = Path(__file__).resolve().parents[1] / "README.md"


@pytest.fixture(scope="module")
def rows() -> list[validation.Comparison]:
    return validation.comparison()


def test_calibration_reproduces_the_constants() -> None:
    fitted, residuals = validation.calibrate()
    assert fitted.landing_stiffness == pytest.approx(CALIBRATED.landing_stiffness, rel=2e-3)
    assert fitted.damping == pytest.approx(CALIBRATED.damping, rel=2e-3)
    assert len(residuals) == len(validation.CALIBRATION_DATA)
    assert max(abs(r) for r in residuals) < 0.2  # the fit reaches the data within 20 %


def test_the_rows_within_their_ranges_stay_there(rows) -> None:
    inside = {(r.source, r.quantity) for r in rows if r.within}
    assert ("Torry2011a", "peak knee flexion") in inside
    assert ("Tamura2021", "negative work absorbed, ankle") in inside
    assert all(not r.calibrated for r in rows if r.within is not None)


def test_the_reported_misses_are_misses(rows) -> None:
    grf = [r for r in rows if r.quantity == "peak vertical GRF" and r.within is not None]
    assert grf and all(r.model > r.high for r in grf)  # reported in the README, not hidden


def test_readme_shows_what_validate_prints(tmp_path, capsys) -> None:
    block = re.search(
        r"<!-- validation:start -->\n(.*?)\n<!-- validation:end -->", README.read_text(), re.S
    )
    assert block, "README lost its validation block"
    assert main(["validate", "--output", str(tmp_path)]) == 0
    printed = capsys.readouterr().out
    for line in block.group(1).strip().splitlines():
        assert line in printed
    assert (tmp_path / "validation_grf.png").exists()
    assert (tmp_path / "validation_laxity.png").exists()


def test_the_landings_anterior_tibial_translation_is_within_myers_and_its_acl_strain_a_miss(
    rows,
) -> None:
    translation = [r for r in rows if r.quantity.startswith("peak anterior tibial translation")]
    assert len(translation) == 2 and all(r.within for r in translation)  # held out, not fitted
    acl = [r for r in rows if r.quantity.startswith("peak ACL strain") and r.within is not None]
    assert acl and all(r.model > r.high for r in acl)  # reported in the README, not hidden
