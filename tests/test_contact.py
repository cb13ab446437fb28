"""Tibiofemoral contact, the ground reaction force, and the CLI landing from a height."""

from __future__ import annotations

import numpy as np
import pytest

import kneelig
from kneelig.cli import main
from kneelig.contact import DRAINED, IMPACT, BoneContact, elastic_foundation_stiffness

E4 = np.array([0.0, 0.0, 0.0, 1.0])


def test_contact_law() -> None:
    contact = BoneContact()
    assert contact.stiffness == pytest.approx(elastic_foundation_stiffness(IMPACT))
    assert float(contact.force(0.001, 0.0)) == 0.0  # distraction: no contact
    assert float(contact.force(-0.001, 0.0)) == pytest.approx(contact.stiffness * 1e-6)
    # Hunt-Crossley damping resists penetration and never pulls (no adhesion)
    assert float(contact.force(-0.001, -0.5)) > float(contact.force(-0.001, 0.0))
    assert float(contact.force(-0.001, 100.0)) == 0.0
    xs = np.linspace(-4e-3, 1e-3, 51)
    h = 1e-9
    q = np.zeros((xs.size, 4))
    q[:, 3] = xs
    dv = (contact.potential_energy(q + h * E4) - contact.potential_energy(q - h * E4)) / (2 * h)
    np.testing.assert_allclose(-dv, contact.force(xs, 0.0), rtol=1e-6, atol=1e-3)
    qd = np.zeros_like(q)
    for rate in (-2.0, -0.1, 0.3, 50.0):
        qd[:, 3] = rate
        assert np.all(contact.dissipated_power(q, qd) >= 0.0)


def test_bone_contact_flag() -> None:
    assert kneelig.Parameters.paper().bone_contact is None
    assert isinstance(kneelig.Parameters.paper(bone_contact=True).bone_contact, BoneContact)
    p = kneelig.Parameters.from_subject(60, 1.6, bone_contact=True)
    assert len(p.force_elements()) == 4
    with pytest.raises(ValueError, match=r"^bone_contact:"):
        kneelig.Parameters.paper(bone_contact="yes")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"^bone_contact\.stiffness:"):
        BoneContact(stiffness=-1.0)


@pytest.fixture(scope="module")
def contact_landing() -> kneelig.SimulationResult:
    model = kneelig.LandingModel(kneelig.Parameters.paper(bone_contact=True))
    q0, qd0 = kneelig.paper_initial_state()
    times = np.linspace(0.0, 1.0, 20001)
    return kneelig.simulate(model, q0, qd0, t_end=1.0, rtol=1e-10, atol=1e-11, t_eval=times)


def test_contact_keeps_compression_below_2_mm(contact_landing, paper_landing) -> None:
    assert np.min(paper_landing.q[:, 3]) < -0.1  # without contact: 12 cm of overlap
    assert -2e-3 < np.min(contact_landing.q[:, 3]) < 0.0


def test_drained_cartilage_is_softer() -> None:
    soft = BoneContact(stiffness=elastic_foundation_stiffness(DRAINED))
    model = kneelig.LandingModel(kneelig.Parameters.paper(bone_contact=soft))
    q0, qd0 = kneelig.paper_initial_state()
    result = kneelig.simulate(model, q0, qd0, t_end=0.4)
    assert -5e-3 < np.min(result.q[:, 3]) < -3e-3


def test_energy_balance_with_contact(contact_landing) -> None:
    e = contact_landing.energies
    assert np.max(np.abs(e.total - e.total[0])) <= 1e-6 * np.max(e.kinetic)
    assert np.max(e.contact_elastic) > 0.0


def test_ground_reaction_impulse_is_momentum_change(contact_landing) -> None:
    """∫ F dt = m Δv_COM - m g t over the landing (trapezoid on a 50 µs grid)."""
    r = contact_landing
    p = r.model.parameters
    grf = r.ground_reaction()
    assert grf.shape == (r.t.size, 2)
    i0, i1 = 4000, r.t.size - 1  # from 0.2 s: past the sharpest transient
    h = 1e-7
    v_com = [
        (
            kneelig.coordinates.com_position(p.segments, r.q[i] + h * r.qd[i])
            - kneelig.coordinates.com_position(p.segments, r.q[i] - h * r.qd[i])
        )
        / (2 * h)
        for i in (i0, i1)
    ]
    duration = r.t[i1] - r.t[i0]
    expected = (
        p.total_mass * (v_com[1] - v_com[0]) + p.total_mass * np.array([0.0, p.gravity]) * duration
    )
    impulse = np.trapezoid(grf[i0 : i1 + 1], r.t[i0 : i1 + 1], axis=0)
    np.testing.assert_allclose(impulse, expected, rtol=1e-4, atol=1e-3)
    # standing still at the end: the vertical GRF is close to body weight
    assert grf[-1, 1] == pytest.approx(p.total_mass * p.gravity, rel=0.05)


def test_cli_landing_from_height(tmp_path, capsys) -> None:
    argv = [
        "simulate",
        "--height",
        "0.5",
        "--posture",
        "30,55,33",
        "--knee",
        "locked",
        "--bone-contact",
        "--output",
        str(tmp_path),
    ]
    assert main(argv) == 0
    out = capsys.readouterr().out
    assert "landing from H = 0.5 m" in out and "knee locked" in out
    assert "peak vertical ground reaction" in out
    for name in ("fig2_coordinates.png", "ligament.png", "ground_reaction.png", "energies.png"):
        assert (tmp_path / name).stat().st_size > 10_000


def test_cli_rejects_bad_height(capsys) -> None:
    assert main(["simulate", "--height", "-1"]) == 2
    assert "drop_height: must be >= 0" in capsys.readouterr().err
