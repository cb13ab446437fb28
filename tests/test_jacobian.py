"""The human model's Jacobian ∂ẏ/∂y, which its implicit integrators are handed.

Its rigid-body part is Pinocchio's ABA derivatives (checked against central differences of
ABA to 1e-7); its force-element part is forward differences of the kernels, each along the
coordinates the element declares it reads (checked: the others leave its kernel unchanged,
bit for bit). A landing integrated with it equals one integrated without it to the solvers'
tolerance, with fewer evaluations.
"""

from __future__ import annotations

import numpy as np
import pytest

import kneelig
from kneelig.dynamics.human_model import HumanLandingModel
from kneelig.forces.base import kernel_of
from kneelig.forces.human_layout import ANKLE, ANTERIOR, DISTRACTION, KNEE, PITCH, SIZE, Y
from kneelig.simulation.human_landing import landing_model, touchdown_state


def central_differences(model: HumanLandingModel, t: float, y: np.ndarray) -> np.ndarray:
    """∂ẏ/∂y by central differences of ``model.state_derivative``, (18, 18)."""
    columns = []
    for j in range(y.size):
        step = 1e-5 * max(abs(y[j]), 1.0)
        up, down = y.copy(), y.copy()
        up[j] += step
        down[j] -= step
        columns.append((model.state_derivative(t, up) - model.state_derivative(t, down)) / 2 / step)
    return np.array(columns).T


def assert_columns_close(actual: np.ndarray, expected: np.ndarray, rtol: float) -> None:
    """Each column equal to ``rtol`` of its largest entry, or of 1 [SI] if that is smaller."""
    scale = np.maximum(np.max(np.abs(expected), axis=0), 1.0)
    np.testing.assert_array_less(np.abs(actual - expected) / scale, rtol)


@pytest.fixture(scope="module")
def landing() -> tuple[HumanLandingModel, np.ndarray, np.ndarray]:
    model = HumanLandingModel(kneelig.HumanParameters.physiological())
    q0, qd0 = touchdown_state(model, 0.45)
    return landing_model(model, q0), q0, qd0


def states(model: HumanLandingModel, q0: np.ndarray, qd0: np.ndarray) -> list[np.ndarray]:
    """In the air; the toes in the floor; heel and toes in it, the knee pressed and pulled.

    The knee moves (ȧ, ḋ, φ̇ not 0) so that no bundle sits at its damper's kink (L̇ = 0).
    """
    n = SIZE
    flight = model.augmented_state(q0, qd0)
    flight[[n + ANTERIOR, n + DISTRACTION]] = (0.03, -0.02)
    toes = flight.copy()
    toes[Y] -= 0.01  # 9 mm into the floor, falling
    flat = toes.copy()
    flat[PITCH] = 0.05  # the foot nearly flat, both points in
    flat[Y] -= 0.05
    flat[[n + PITCH, n + ANKLE, n + KNEE]] = (1.0, -2.0, 6.0)
    pulled, pressed = flat.copy(), flat.copy()
    pulled[DISTRACTION], pulled[n + DISTRACTION] = 2.0e-3, 0.05  # the bundles taut
    pressed[DISTRACTION], pressed[n + DISTRACTION] = -4.0e-4, -0.05  # the plateau pressed
    return [flight, toes, flat, pulled, pressed]


def test_jacobian_equals_central_differences(landing):
    model, q0, qd0 = landing
    jacobian = model.jacobian_function()
    for t, y in zip((0.0, 0.01, 0.05, 0.2, 0.6), states(model, q0, qd0), strict=True):
        # forward differences of the kernels: about √ε of the forces, times M⁻¹ (up to ~70)
        assert_columns_close(jacobian(t, y), central_differences(model, t, y), 1e-4)


def test_rigid_body_part_is_pinocchios_aba_derivative(landing):
    model, q0, qd0 = landing
    free = model.with_elements(())  # no forces: ∂ẏ/∂y is the free chain's alone
    y = states(model, q0, qd0)[3]
    assert_columns_close(free.jacobian_function()(0.0, y), central_differences(free, 0.0, y), 1e-7)


def test_elements_read_only_the_coordinates_they_declare(landing):
    model = landing[0]
    rng = np.random.default_rng(3)
    for element in model.force_elements:
        reads = element.coordinates_read(SIZE)
        if reads is None:
            continue
        kernel = kernel_of(element, SIZE)
        others = [j for j in range(SIZE) if j not in reads]
        for _ in range(20):
            s = [*rng.uniform(-0.5, 0.5, SIZE), *rng.uniform(-3.0, 3.0, SIZE)]
            s[1] = rng.uniform(-0.05, 0.05)  # the feet in and out of the floor
            s[DISTRACTION] = rng.uniform(-2e-3, 4e-3)  # the knee pressed and pulled
            s[ANTERIOR] = rng.uniform(-5e-3, 5e-3)
            moved = list(s)
            for j in others:
                moved[j] += rng.uniform(-1.0, 1.0)
                moved[SIZE + j] += rng.uniform(-5.0, 5.0)
            assert kernel(0.1, moved) == kernel(0.1, s), type(element).__name__


def test_landing_with_the_jacobian_equals_one_without(landing, monkeypatch):
    model, q0, qd0 = landing
    with_jacobian = kneelig.simulate(model, q0, qd0, 0.3, check_plausibility=False)
    monkeypatch.setattr(HumanLandingModel, "jacobian_function", lambda self: None)
    differenced = kneelig.simulate(model, q0, qd0, 0.3, check_plausibility=False)
    np.testing.assert_allclose(with_jacobian.q, differenced.q, atol=1e-5)
    assert with_jacobian.nfev < 0.7 * differenced.nfev


@pytest.mark.parametrize("method", ["odeint", "BDF"])
def test_other_implicit_methods_take_it(landing, method):
    model, q0, qd0 = landing
    result = kneelig.simulate(model, q0, qd0, 0.1, method=method, check_plausibility=False)
    reference = kneelig.simulate(model, q0, qd0, 0.1, check_plausibility=False)
    np.testing.assert_allclose(result.q[-1], reference.q[-1], atol=1e-5)


def test_paper_model_has_none():
    assert kneelig.LandingModel(kneelig.Parameters.paper()).jacobian_function() is None


def test_an_element_that_reads_more_than_it_declares_is_refused() -> None:
    class KneeFriction(kneelig.forces.BoneContact):  # reads the knee's rate, says it does not
        def generalized_force(self, t, q, qd):
            force = super().generalized_force(t, q, qd)
            force[..., KNEE] -= 3.0 * np.asarray(qd)[..., KNEE]
            return force

        def dissipated_power(self, q, qd):
            return super().dissipated_power(q, qd) + 3.0 * np.asarray(qd)[..., KNEE] ** 2

        def kernel(self, size):
            inner = super().kernel(size)

            def kernel(t, s):
                out = list(inner(t, s))
                out[KNEE] -= 3.0 * s[SIZE + KNEE]
                out[SIZE + 1] += 3.0 * s[SIZE + KNEE] ** 2
                return tuple(out)

            return kernel

    parameters = kneelig.HumanParameters.physiological()
    elements = (*parameters.force_elements(), KneeFriction(coordinate=4))
    with pytest.raises(kneelig.ParameterError, match="coordinates_read"):
        HumanLandingModel(parameters, elements)

    class Declared(KneeFriction):
        def coordinates_read(self, size):
            return (DISTRACTION, KNEE)

    model = HumanLandingModel(parameters, (*parameters.force_elements(), Declared(coordinate=4)))
    y = states(model, *touchdown_state(model, 0.45))[3]
    assert_columns_close(
        model.jacobian_function()(0.0, y), central_differences(model, 0.0, y), 5e-5
    )


def test_the_bundle_knee_shows_a_nan_state_in_its_law_and_kernel(landing) -> None:
    model = landing[0]
    knee = next(e for e in model.force_elements if type(e).__name__ == "BundleKnee")
    kernel = kernel_of(knee, SIZE)
    for index in (DISTRACTION, ANTERIOR, KNEE, SIZE + DISTRACTION, SIZE + ANTERIOR, SIZE + KNEE):
        s = [0.1] * (2 * SIZE)
        s[index] = float("nan")
        q, qd = np.array(s[:SIZE]), np.array(s[SIZE:])
        law = [*knee.generalized_force(0.0, q, qd), 0.0, float(knee.dissipated_power(q, qd))]
        np.testing.assert_array_equal(np.isnan(kernel(0.0, [*s, 0.0, 0.0])), np.isnan(law))
        assert np.isnan(law[KNEE]) and np.isnan(law[-1])
