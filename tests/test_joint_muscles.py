"""The human model's joint muscles: gravity support, balance, and a landing that stands up again."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pinocchio as pin
import pytest

import kneelig
from kneelig.body.human import body_geometry
from kneelig.forces.base import kernel_from_compiled
from kneelig.forces.human_layout import ANTERIOR, DISTRACTION, HIP, SIZE
from kneelig.forces.joint_muscles import (
    JOINT_INDICES,
    Balance,
    com_offset,
    gravity_torques,
    minimum_jerk,
)
from kneelig.simulation.plausibility import LIGAMENT_STRAIN


@pytest.fixture(scope="module")
def subject() -> kneelig.HumanParameters:
    return kneelig.HumanParameters.physiological()


@pytest.fixture(scope="module")
def model(subject) -> kneelig.HumanLandingModel:
    return kneelig.HumanLandingModel(subject)


def _states(n: int = 12) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(11)
    q, qd = rng.uniform(-1.0, 1.0, (n, SIZE)), rng.uniform(-4.0, 4.0, (n, SIZE))
    q[:, DISTRACTION] *= 0.02  # the distraction [m]
    q[:, ANTERIOR] *= 0.02  # the anterior translation [m]
    return q, qd


def test_gravity_support_is_pinocchios_generalized_gravity(subject, model) -> None:
    body = subject.joint_muscles.gravity_support
    q, _ = _states()
    ours = gravity_torques(body, q)
    theirs = np.array(
        [pin.computeGeneralizedGravity(model.pin_model, model.pin_data, a) for a in q]
    )[:, JOINT_INDICES]
    scale = np.max(np.abs(theirs))
    assert scale > 100.0  # N m: the trunk's weight about the hip and below
    # Pinocchio's counts the 1e-9 kg ligament link between the knee's slides too
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-10 * scale)


def test_the_balance_reads_pinocchios_com_and_the_middle_of_the_foot(subject, model) -> None:
    body = subject.joint_muscles.balance.body
    q, qd = _states()
    offset, speed = com_offset(body, q, qd)
    com, rate = model.com_positions(q)[:, 0], model.com_velocities(q, qd)[:, 0]
    points = model.points(q)
    middle = 0.5 * (points["heel"][:, 0] + points["toe"][:, 0])
    # Pinocchio's COM counts the three 1e-9 kg links too: 4e-11 of the mass
    np.testing.assert_allclose(offset, com - middle, rtol=0, atol=1e-10)
    np.testing.assert_allclose(speed, rate, rtol=0, atol=1e-9 * np.max(np.abs(rate)))


def test_the_reference_moves_from_touchdown_to_the_landing_posture_then_to_standing(
    subject,
) -> None:
    muscles = dataclasses.replace(subject.joint_muscles, touchdown=(-0.6, 0.24, 0.72))
    times = np.array([0.0, muscles.landing_time, muscles.recovery_start, 5.0])
    target, rate, stiffness, damping = muscles.reference(times)
    np.testing.assert_allclose(target[0], muscles.touchdown)
    np.testing.assert_allclose(target[1], muscles.landing_posture)
    np.testing.assert_allclose(target[2], muscles.landing_posture)
    np.testing.assert_allclose(target[3], 0.0, atol=1e-15)  # standing
    np.testing.assert_allclose(rate, 0.0, atol=1e-15)  # at rest at each end of a path
    np.testing.assert_allclose(stiffness[[0, 2]], np.array([muscles.stiffness] * 2))
    np.testing.assert_allclose(stiffness[3], muscles.standing_stiffness)
    np.testing.assert_allclose(damping[3], muscles.standing_damping)
    # the rate is the reference's time derivative, through both paths
    t = np.linspace(0.0, 1.5, 3001)
    target, rate, _, _ = muscles.reference(t)
    numeric = np.gradient(target, t, axis=0)
    np.testing.assert_allclose(rate[1:-1], numeric[1:-1], atol=2e-3 * np.max(np.abs(rate)))


def test_the_damping_follows_the_landing_paths_rate_by_its_rate_tracking(subject) -> None:
    muscles = dataclasses.replace(subject.joint_muscles, touchdown=(-0.6, 0.24, 0.72))
    t = np.array([0.02, 0.05, 0.35, 0.8])  # in the landing path, then in the recovery's
    _, full, _, _ = muscles.reference(t)
    _, none, _, _ = dataclasses.replace(muscles, rate_tracking=0.0).reference(t)
    _, half, _, _ = dataclasses.replace(muscles, rate_tracking=0.5).reference(t)
    landing = full[:2]  # before the recovery starts: the landing path's rate alone
    assert np.all(np.abs(landing[:, 1:]) > 1.0)  # the planned squat [rad/s]
    np.testing.assert_allclose(none[:2], 0.0, atol=1e-15)  # about rest: every flexion braked
    np.testing.assert_allclose(half, 0.5 * (full + none), rtol=1e-12, atol=1e-15)
    assert np.any(np.abs(none[3]) > 0.1)  # the recovery's rate is followed either way
    # the compiled law agrees with the readable one for each (checked when a model is built)
    for tracking in (0.0, 0.5):
        parameters = dataclasses.replace(
            subject,
            joint_muscles=dataclasses.replace(subject.joint_muscles, rate_tracking=tracking),
        )
        kneelig.HumanLandingModel(parameters)


def test_the_landing_gains_respond_after_the_delay_from_their_preactivated_share(subject) -> None:
    muscles = subject.joint_muscles
    delayed = dataclasses.replace(
        muscles, preactivation=(1.0, 0.3, 0.5), response_delay=0.04, response_time=0.03
    )
    t = np.array([0.0, 0.02, 0.04, 0.055, 0.07, 0.2])
    _, _, k, c = muscles.reference(t)
    _, _, k_d, c_d = delayed.reference(t)
    s, _ = minimum_jerk((t - 0.04) / 0.03)
    share = np.array([1.0, 0.3, 0.5]) + np.outer(s, [0.0, 0.7, 0.5])
    np.testing.assert_allclose(k_d, share * k, rtol=1e-14)
    np.testing.assert_allclose(c_d, share * c, rtol=1e-14)
    np.testing.assert_array_equal(k_d[-2:], k[-2:])  # full from t_d + T_d on
    assert share[2, 1] == pytest.approx(0.3) and share[3, 1] == pytest.approx(0.65)
    # no pre-activation is the model's law, bit for bit, readable and compiled
    q, qd = _states()
    undelayed = dataclasses.replace(muscles, response_delay=0.04)
    plain = kernel_from_compiled(muscles.compiled_kernel(SIZE), SIZE)
    same = kernel_from_compiled(undelayed.compiled_kernel(SIZE), SIZE)
    for time in (0.0, 0.05, 0.5):
        np.testing.assert_array_equal(undelayed.torques(time, q, qd), muscles.torques(time, q, qd))
        for row in range(len(q)):
            state = [*q[row], *qd[row]]
            np.testing.assert_array_equal(same(time, state), plain(time, state))
    # the delayed law, compiled, agrees with its readable law (checked when a model is built)
    kneelig.HumanLandingModel(dataclasses.replace(subject, joint_muscles=delayed))
    for change, name in (
        ({"preactivation": (1.0, 0.0, 0.5)}, "joint_muscles.preactivation"),
        ({"preactivation": (1.0, 1.2, 0.5)}, "joint_muscles.preactivation"),
        ({"response_delay": -0.01}, "joint_muscles.response_delay"),
        ({"response_time": 0.0}, "joint_muscles.response_time"),
    ):
        with pytest.raises(kneelig.ParameterError) as error:
            dataclasses.replace(muscles, **change)
        assert error.value.name == name


def test_a_delayed_response_landing_closes_its_energy_account(subject) -> None:
    muscles = dataclasses.replace(
        subject.joint_muscles, preactivation=(1.0, 0.5, 0.5), response_delay=0.04
    )
    landing = kneelig.simulate_landing(
        dataclasses.replace(subject, joint_muscles=muscles),
        0.45,
        t_end=0.4,
        check_plausibility=False,
    )
    total = landing.energies.total
    scale = np.max(np.abs(landing.energies.kinetic)) + np.max(np.abs(landing.energies.torque_work))
    assert np.max(np.abs(total - total[0])) <= 1e-6 * scale


def test_the_ankles_window_keeps_its_drive_within_the_feet(subject) -> None:
    muscles, balance = subject.joint_muscles, subject.joint_muscles.balance
    low, high = balance.window(10.0, muscles.strength[0])
    weight = balance.support_fraction * balance.body.weight
    assert low == pytest.approx(-weight * subject.foot.toe[0])
    assert high == pytest.approx(-weight * subject.foot.heel[0])
    early_low, early_high = balance.window(0.0, muscles.strength[0])
    assert early_low < low - 2.9 * muscles.strength[0] and early_high > high
    # a drive far beyond the toes' lever is held at the window (the sole on the floor, unloaded)
    q, qd = np.zeros(SIZE), np.zeros(SIZE)
    q[1] = -subject.foot.heel[1]
    q[HIP] = 1.4  # the trunk far forward: a large plantarflexor drive
    assert balance.load(q, qd) == pytest.approx(balance.body.weight, rel=1e-3)
    torque = muscles.torques(10.0, q, qd)[0]
    assert low <= torque < 0.0 and torque == pytest.approx(low, rel=0.05)


def test_the_ankles_window_widens_with_the_load_the_foot_stands_on(subject) -> None:
    muscles, balance, ground = subject.joint_muscles, subject.joint_muscles.balance, subject.ground
    weight = balance.body.weight
    q, qd = np.zeros(SIZE), np.zeros(SIZE)
    depth = (1.5 * weight / ground.stiffness) ** (1.0 / 3.0)  # each point: 1.5 W, both 3 W
    q[1] = -subject.foot.heel[1] - depth
    floor = ground.generalized_force(0.0, q, qd)[1]
    assert floor == pytest.approx(3.0 * weight)
    load = balance.load(q, qd)
    assert load == pytest.approx(floor, rel=2e-4)  # the smooth maximum: the floor's, well above W
    low, high = balance.window(10.0, muscles.strength[0], load)
    one_low, one_high = balance.window(10.0, muscles.strength[0])
    assert (low, high) == pytest.approx((3.0 * one_low, 3.0 * one_high), rel=2e-4)
    # the subject's window bears its own floor, also after its ground is changed
    softer = dataclasses.replace(subject, ground=dataclasses.replace(ground, stiffness=1.0e7))
    assert softer.joint_muscles.balance.ground is softer.ground
    assert dataclasses.replace(balance, ground=None).load(q, qd) == weight


def test_the_muscles_hold_the_subjects_own_body_after_a_replace(subject) -> None:
    # the gravity support and the balance hold the chain's masses, lengths and g
    q = np.zeros(SIZE)
    q[HIP] = 0.6  # the trunk forward: every joint holds a moment
    on_mars = dataclasses.replace(subject, gravity=3.71)
    own = body_geometry(on_mars.segments, on_mars.foot, 3.71)
    assert on_mars.joint_muscles.gravity_support == own == on_mars.joint_muscles.balance.body
    np.testing.assert_allclose(
        gravity_torques(on_mars.joint_muscles.gravity_support, q),
        3.71 / subject.gravity * gravity_torques(subject.joint_muscles.gravity_support, q),
        rtol=1e-12,
    )
    foot, *above = subject.segments
    lighter = dataclasses.replace(
        subject, segments=(foot, *(dataclasses.replace(s, mass=0.5 * s.mass) for s in above))
    )
    assert lighter.joint_muscles.balance.body.masses[1:] == tuple(0.5 * m for m in own.masses[1:])
    assert lighter.joint_muscles.balance.ground is lighter.ground
    unchanged = dataclasses.replace(subject, height=subject.height)
    assert unchanged.joint_muscles is subject.joint_muscles  # nothing to rebind: the same law


def test_the_blend_and_the_window_follow_minimum_jerk_paths(subject) -> None:
    balance = subject.joint_muscles.balance
    assert minimum_jerk((balance.delay - balance.delay) / balance.blend)[0] == 0.0
    assert minimum_jerk(1.0)[0] == 1.0 and minimum_jerk(0.5)[0] == pytest.approx(0.5)


@pytest.mark.parametrize("height", [0.2, 0.3, 0.45, 0.6, 0.8])
def test_the_body_lands_and_stands_up_again(subject, height) -> None:
    landing = kneelig.simulate_landing(subject, height, t_end=2.0)
    outcome = landing.outcome()
    crossed = {f.bound.quantity for f in landing.plausibility()}
    assert crossed <= {LIGAMENT_STRAIN}  # no hyperextension, no pulling ground (the ACL's
    assert (LIGAMENT_STRAIN in crossed) == (height >= 0.45)  # strain: a validation miss)
    assert outcome.recovered and 1.255 <= outcome.recovery_time <= 1.865  # README: 1.26-1.86 s
    final = np.rad2deg(landing.model.segment_angles(landing.q[-1]))
    assert np.all(np.abs(final) < 5.0)
    assert np.all(np.abs(landing.qd[-1]) < 0.15)  # settling (0.8 m stands up only by 1.86 s)
    upright = np.zeros(SIZE)
    upright[1] = -subject.foot.heel[1]  # the sole on the floor
    standing = landing.model.com_positions(upright[None])[0, 1]
    final = landing.model.com_positions(landing.q[-1:])[0, 1]
    assert standing - 0.02 < final < standing  # upright; the soft ground takes 1.5 cm at 1 BW
    assert math.radians(30.0) < outcome.peak_knee_flexion < math.radians(110.0)


@pytest.mark.parametrize(
    ("change", "name"),
    [
        ({"com_stiffness": -1.0}, "balance.com_stiffness"),
        ({"blend": 0.0}, "balance.blend"),
        ({"support_fraction": 1.5}, "balance.support_fraction"),
        ({"window_time": math.nan}, "balance.window_time"),
        ({"body": None}, "balance.body"),
        ({"ground": 1.0}, "balance.ground"),
    ],
)
def test_bad_balance_settings_name_the_parameter(subject, change, name) -> None:
    with pytest.raises(kneelig.ParameterError) as error:
        dataclasses.replace(subject.joint_muscles.balance, **change)
    assert error.value.name == name


def test_bad_muscle_settings_name_the_parameter(subject) -> None:
    muscles = subject.joint_muscles
    for change, name in (
        ({"landing_time": 0.0}, "joint_muscles.landing_time"),
        ({"recovery_start": -0.1}, "joint_muscles.recovery_start"),
        ({"landing_posture": (0.0, 1.0)}, "joint_muscles.landing_posture"),
        ({"balance": 3.0}, "joint_muscles.balance"),
        ({"gravity_support": "yes"}, "joint_muscles.gravity_support"),
        ({"rate_tracking": -0.1}, "joint_muscles.rate_tracking"),
        ({"rate_tracking": 1.5}, "joint_muscles.rate_tracking"),
    ):
        with pytest.raises(kneelig.ParameterError) as error:
            dataclasses.replace(muscles, **change)
        assert error.value.name == name
    assert isinstance(muscles.balance, Balance)
