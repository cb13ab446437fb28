"""Knee co-contraction: both muscle groups add a moment, the net torque stays, the tibia moves."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import kneelig
from kneelig.forces.human_layout import ANTERIOR, DISTRACTION, KNEE, SIZE
from kneelig.forces.knee_tendons import (
    HAMSTRING_MOMENT_ARM,
    hamstring_angle,
    tendon_angle,
    tendon_forces,
    tendon_moment_arm,
)
from kneelig.studies import acl_flexion


@pytest.fixture(scope="module")
def subject() -> kneelig.HumanParameters:
    return kneelig.HumanParameters.physiological()


def test_co_contraction_adds_both_pulls_and_keeps_the_net_moments_pull() -> None:
    flexion = np.radians([0.0, 10.0, 25.0, 40.0, 70.0])
    for moment in (-50.0, 0.0, 80.0):
        plain = np.array(tendon_forces(moment, flexion))
        both = np.array(tendon_forces(moment, flexion, 30.0))
        quadriceps = 30.0 / tendon_moment_arm(flexion)
        hamstrings = 30.0 / HAMSTRING_MOMENT_ARM
        beta, gamma = tendon_angle(flexion), hamstring_angle(flexion)
        added_a = quadriceps * np.sin(beta) - hamstrings * np.sin(gamma)
        added_d = -quadriceps * np.cos(beta) - hamstrings * np.cos(gamma)
        np.testing.assert_allclose(both - plain, [added_a, added_d], rtol=1e-12, atol=1e-9)
    added = np.array(tendon_forces(0.0, flexion, 30.0))
    assert added[0][0] > 0.0 > added[0][-1]  # straight: drawn forward; flexed: drawn back
    assert np.all(added[1] < 0.0)  # and always pressed together


def test_the_joint_torques_do_not_change_only_the_tibias_pull(subject) -> None:
    muscles = subject.joint_muscles
    both = replace(muscles, cocontraction=40.0)
    rng = np.random.default_rng(2)
    for t in (0.0, 0.02, 0.1, 0.5):
        q, qd = rng.uniform(-0.5, 0.5, SIZE), rng.uniform(-2.0, 2.0, SIZE)
        q[KNEE] = rng.uniform(0.1, 1.2)
        plain, pulled = muscles.generalized_force(t, q, qd), both.generalized_force(t, q, qd)
        others = [i for i in range(SIZE) if i not in (ANTERIOR, DISTRACTION)]
        np.testing.assert_array_equal(plain[others], pulled[others])
        assert pulled[DISTRACTION] < plain[DISTRACTION]  # pressed harder
    with pytest.raises(kneelig.ParameterError, match=r"joint_muscles\.cocontraction"):
        replace(muscles, cocontraction=-1.0)
    with pytest.raises(kneelig.ParameterError, match="needs tendons=True"):
        replace(muscles, tendons=False, cocontraction=10.0)


def test_a_co_contracting_landing_closes_its_energy_account(subject) -> None:
    cocontracting = acl_flexion.with_cocontraction(subject, 0.15)
    assert cocontracting.joint_muscles.cocontraction == pytest.approx(
        0.15 * subject.joint_muscles.strength[1]
    )
    landing = kneelig.simulate_landing(cocontracting, 0.45, t_end=0.4, check_plausibility=False)
    total = landing.energies.total
    scale = np.max(np.abs(landing.energies.kinetic)) + np.max(np.abs(landing.energies.torque_work))
    assert np.max(np.abs(total - total[0])) <= 1e-6 * scale


@pytest.fixture(scope="module")
def study() -> object:
    return acl_flexion.cocontraction_study(levels=(0.0, 0.15))


def test_without_co_contraction_it_is_the_flexion_study(study) -> None:
    plain = study[study["cocontraction"] == 0.0].reset_index(drop=True)
    flexion = acl_flexion.flexion_study(heights=(acl_flexion.MECHANISM_HEIGHT,))
    np.testing.assert_allclose(plain["peak_acl_strain"], flexion["peak_acl_strain"], rtol=1e-12)


def test_co_contraction_turns_the_premise_round(study) -> None:
    # the README: without it no clear trend, if anything the strain falls as the flexion falls;
    # at 15 % of the knee's strength it rises as the flexion falls, the premise
    rho = {
        level: next(iter(acl_flexion.trend(group).values()))
        for level, group in study.groupby("cocontraction")
    }
    assert 0.5 < rho[0.0] < 0.8 and rho[0.15] < -0.8  # +0.68 and -1
    flexed = study[np.isclose(study["knee_flexion"], math.radians(35.0))]
    assert flexed["peak_acl_strain"].iloc[1] < flexed["peak_acl_strain"].iloc[0]  # drawn back
    straight = study[np.isclose(study["knee_flexion"], math.radians(5.0))]
    assert straight["peak_acl_strain"].iloc[1] > straight["peak_acl_strain"].iloc[0]  # forward
    text = " ".join((Path(__file__).parents[1] / "README.md").read_text(encoding="utf-8").split())
    low, high = 100 * flexed["peak_acl_strain"].iloc[1], 100 * straight["peak_acl_strain"].iloc[1]
    assert f"from {low:.1f} % at 35° to {high:.1f} % at 5°" in text


def test_the_readme_states_what_it_does_to_the_validation(subject) -> None:
    from kneelig.studies import validation

    rows = validation.comparison(acl_flexion.with_cocontraction(subject, 0.15))
    held = [r.source for r in rows if r.within]
    assert held == ["Tamura2021", "Taylor2011", "Torry2011a", "Harato2021", "Harato2021"]
    assert validation.summary(rows)["within"] == 5  # Verniba's stiff landings lost
    text = " ".join((Path(__file__).parents[1] / "README.md").read_text(encoding="utf-8").split())
    assert f"so 5 of the {validation.summary(rows)['ranges']} ranges hold" in text
    acl = next(r for r in rows if r.quantity.startswith("peak ACL strain (in vivo)"))
    moved = next(r for r in rows if r.source == "Torry2011a" and "translation" in r.quantity)
    text = " ".join((Path(__file__).parents[1] / "README.md").read_text(encoding="utf-8").split())
    assert f"at 15 % the ACL's peak strain from 0.45 m is {acl.model:.1f} %" in text
    assert f"since touchdown at 0.40 m {moved.model:.1f} mm, which holds Torry's range" in text
    stiff = next(r for r in rows if r.source == "Verniba2017" and "stiff" in r.differs)
    assert not stiff.within and f"the knee moment ({stiff.model:.2f} N m/kg)" in text


def test_the_premise_figure_draws_the_levels_beside_the_heights(study) -> None:
    flexion = acl_flexion.flexion_study(heights=(acl_flexion.MECHANISM_HEIGHT,))
    figure = acl_flexion.figure(flexion, study)
    assert len(figure.axes) == 3
    third = figure.axes[2]
    labels = [line.get_label() for line in third.get_lines()]
    assert labels[:2] == ["0 % of knee strength (ρ = +0.68)", "15 % of knee strength (ρ = -1.00)"]
    assert labels[-1] == "ACL failure begins" and third.get_lines()[-1].get_ydata()[0] == 11.0
    assert len(acl_flexion.figure(flexion).axes) == 2  # without the study: two panels


def test_a_sweep_takes_the_co_contraction_by_its_dotted_name(subject) -> None:
    grid = {"joint_muscles.cocontraction": [0.0, 60.0]}  # [N m], both knees
    frame = kneelig.sweep(subject, grid, drop_height=0.45, t_end=0.3, processes=1)
    assert list(frame["joint_muscles.cocontraction"]) == [0.0, 60.0]
    assert (frame["error"] == "").all()
    plain = kneelig.simulate_landing(subject, 0.45, t_end=0.3, check_plausibility=False)
    assert frame["peak_acl_strain"].iloc[0] == plain.outcome().peak_acl_strain
    assert frame["peak_acl_strain"].iloc[1] != frame["peak_acl_strain"].iloc[0]


def test_the_quasi_static_knee_reads_the_models_co_contraction(subject) -> None:
    from kneelig.dynamics.knee import BundleKnee, seat_slope, subject_bundles
    from kneelig.dynamics.knee_loading import knee_loading
    from kneelig.simulation.human_landing import landing_model, touchdown_state

    parameters = replace(subject, joint_muscles=replace(subject.joint_muscles, cocontraction=60.0))
    model = kneelig.HumanLandingModel(parameters)
    q0, qd0 = touchdown_state(model, 0.45)
    landing = landing_model(model, q0)
    standin = landing.with_elements(  # the bundles' linear stand-in: no bundle acting, so the
        e.linearized(q0) if isinstance(e, BundleKnee) else e  # ligaments come from the
        for e in landing.force_elements  # quasi-static balance of knee_loading
    )
    result = kneelig.simulate(standin, q0, qd0, t_end=0.05)
    strains = result.ligament_strains()["ACL_max_strain_frac"].to_numpy()
    knee, seat = subject_bundles(parameters), seat_slope(parameters)
    args = (standin, result.t, result.q, result.qd, result.accelerations(), knee, seat)
    with_it = knee_loading(*args, cocontraction=60.0).strains[:, knee.group_indices("ACL")]
    without = knee_loading(*args).strains[:, knee.group_indices("ACL")]
    np.testing.assert_allclose(strains, with_it.max(axis=1), rtol=0, atol=1e-12)
    assert np.max(np.abs(with_it - without)) > 1e-3  # the added pulls move the tibia
