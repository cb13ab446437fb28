"""An independent derivation of the model: SymPy's Lagrange equations of the geometry.

It uses only the segment table (mass, length, COM, inertia) and the point positions of the
coordinate convention, written out again here, never kneelig's Pinocchio path or its URDF.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import sympy as sp

import kneelig


@dataclass(frozen=True)
class Reference:
    mass_matrix: Callable[..., np.ndarray]
    christoffel_cqd: Callable[..., np.ndarray]
    gravity: Callable[..., np.ndarray]
    kinetic: Callable[..., float]
    potential: Callable[..., float]


@lru_cache(maxsize=8)
def _derive(key: tuple[tuple[float, float, float, float], ...], g: float) -> Reference:
    th1, th2, th3, x = sp.symbols("theta1 theta2 theta3 x", real=True)
    q = sp.Matrix([th1, th2, th3, x])
    qd = sp.Matrix(sp.symbols("dtheta1 dtheta2 dtheta3 dx", real=True))
    (m1, l1, r1, i1), (m2, l2, r2, i2), (m3, _l3, r3, i3) = key

    u1 = sp.Matrix([sp.sin(th1), sp.cos(th1)])
    u2 = sp.Matrix([-sp.sin(th2), sp.cos(th2)])
    u3 = sp.Matrix([sp.sin(th3), sp.cos(th3)])
    p1 = r1 * u1
    b = (l1 + x) * u1
    p2 = b + r2 * u2
    c = b + l2 * u2
    p3 = c + r3 * u3
    omegas = [qd[0], -qd[1], qd[2]]  # absolute angular velocities (sign irrelevant in ω²)

    def velocity(p: sp.Matrix) -> sp.Matrix:
        return p.jacobian(q) * qd

    kinetic = sp.Rational(1, 2) * sum(
        m * (velocity(p).T * velocity(p))[0] + inertia * w**2
        for m, p, inertia, w in zip((m1, m2, m3), (p1, p2, p3), (i1, i2, i3), omegas, strict=True)
    )
    potential = g * (m1 * p1[1] + m2 * p2[1] + m3 * p3[1])
    mass = sp.hessian(kinetic, qd)
    n = 4
    cqd = sp.zeros(n, 1)
    for k in range(n):
        total = 0
        for i in range(n):
            for j in range(n):
                christoffel = (
                    sp.diff(mass[k, j], q[i])
                    + sp.diff(mass[k, i], q[j])
                    - sp.diff(mass[i, j], q[k])
                ) / 2
                total += christoffel * qd[i] * qd[j]
        cqd[k] = total
    gravity = sp.Matrix([sp.diff(potential, v) for v in q])
    args = (list(q), list(qd))
    return Reference(
        mass_matrix=sp.lambdify(args, mass, "numpy"),
        christoffel_cqd=sp.lambdify(args, cqd, "numpy"),
        gravity=sp.lambdify(args, gravity, "numpy"),
        kinetic=sp.lambdify(args, kinetic, "numpy"),
        potential=sp.lambdify(args, potential, "numpy"),
    )


def derive(parameters: kneelig.Parameters) -> Reference:
    key = tuple((s.mass, s.length, s.com, s.inertia) for s in parameters.segments)
    return _derive(key, parameters.gravity)  # type: ignore[arg-type]


def reference_generalized_forces(
    parameters: kneelig.Parameters, t: float, q: np.ndarray, qd: np.ndarray
) -> np.ndarray:
    """Q of the paper written out by hand: τ0 e^{bt} - k θ - c θ̇, and -F_L on x."""
    k, c = parameters.muscles.stiffness, parameters.muscles.damping
    lig = parameters.ligament
    e = q[3] / lig.rest_length
    if e < 0:
        elastic = 0.0
    elif e <= 2 * lig.strain_level:
        elastic = lig.stiffness * e**2 / (4 * lig.strain_level)
    else:
        elastic = lig.stiffness * (e - lig.strain_level)
    force = np.zeros(4)
    force[:3] = (
        parameters.torques.peak * np.exp(parameters.torques.rate * t) - k * q[:3] - c * qd[:3]
    )
    force[3] = -(elastic + lig.damping * qd[3])
    return force
