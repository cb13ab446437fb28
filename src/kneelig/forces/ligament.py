r"""The equivalent knee ligament: Blankevoort's nonlinear spring with a linear damper.

The ligament acts along the prismatic knee coordinate ``x`` [m], the distraction of the thigh
from the shank along the shank's axis. Its strain is :math:`e = x / L_0`. The elastic force
(tension positive) is Blankevoort and Huiskes' piecewise law, as used by Stanev et al. and in
OpenSim's ``Blankevoort1991Ligament``:

.. math::

    F_e(e) = \begin{cases}
        0 & e < 0 \\
        \dfrac{k_L e^2}{4 e_l} & 0 \le e \le 2 e_l \\
        k_L (e - e_l) & e > 2 e_l
    \end{cases}

and the damping force is :math:`c_L \dot x`, so :math:`F = F_e + c_L \dot x`. The damper acts
in tension and in compression, as in the paper's dissipation function, equation (4),
:math:`D = \tfrac12 c_L \dot x^2`. (OpenSim's ligament instead switches its damper off in
slack; kneelig follows the paper.)

The potential is the paper's equation (3) with the constant that the paper drops in its third
branch restored, so that it is continuous at :math:`e = 2 e_l` and :math:`dV/dx = F_e`:

.. math::

    V_L(x) = \begin{cases}
        0 & e < 0 \\
        \dfrac{k_L x^3}{12 e_l L_0^2} & 0 \le e \le 2 e_l \\
        k_L x \dfrac{x - 2 e_l L_0}{2 L_0} + \tfrac23 k_L e_l^2 L_0 & e > 2 e_l
    \end{cases}

:func:`paper_energy` gives the paper's printed (3), without the constant, for comparison.

Constants (Stanev, Moustakas, Gliatis, Koutsojannis, "ACL reconstruction decision support:
personalized simulation of the Lachman test and custom activities", Methods Inf. Med. 55(1),
2016, and the OpenSim knee models that use the same set): ten bundles per knee, whose
stiffnesses add to 24 100 N, so :math:`k_L` = 48 200 N over both knees; nonlinear strain level
:math:`e_l` = 0.03; rest length :math:`L_0` = the geometric mean of the bundles' zero-load
lengths (:data:`BUNDLE_REST_LENGTHS`) = 43.076 mm (quoted as 43.07 mm). The damping
:math:`c_L` = 4000 N s/m is the paper's Table I.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _checks
from ..errors import PlausibilityWarning
from .base import ArrayLaw, Kernel

BUNDLE_REST_LENGTHS: dict[str, float] = {
    "aACL": 31.67e-3,
    "pACL": 24.06e-3,
    "aPCL": 33.51e-3,
    "pPCL": 24.71e-3,
    "aMCL": 70.78e-3,
    "iMCL": 73.10e-3,
    "pMCL": 86.27e-3,
    "dMCL": 39.46e-3,
    "eMCL": 36.12e-3,
    "aLCL": 54.80e-3,
}
"""Zero-load lengths [m] of the ten knee-ligament bundles (Stanev et al. 2016)."""

STANEV_REST_LENGTH: float = math.exp(
    sum(math.log(length) for length in BUNDLE_REST_LENGTHS.values()) / len(BUNDLE_REST_LENGTHS)
)
"""Geometric mean of :data:`BUNDLE_REST_LENGTHS`, 43.076e-3 m: the equivalent ligament's L0."""

STANEV_STIFFNESS_PER_KNEE: float = 24_100.0
"""Sum of the ten bundles' stiffnesses in one knee [N] (Stanev et al. 2016)."""

PLAUSIBLE_STIFFNESS = (1.0e3, 1.0e6)
"""The range [N] outside which a ligament stiffness warns: Stanev's 48 200 N for both knees
divided or multiplied by about 50 (a single bundle is about 2 000-5 000 N)."""

STANEV_STRAIN_LEVEL: float = 0.03
"""Blankevoort's nonlinear (toe-region) strain level e_l [1] (Stanev et al. 2016)."""


@dataclass(frozen=True)
class Ligament(ArrayLaw):
    """Parameters and constitutive law of the equivalent knee ligament (both knees).

    Attributes
    ----------
    stiffness
        :math:`k_L` [N], force per unit strain in the linear region; > 0.
    damping
        :math:`c_L` [N s/m]; >= 0.
    strain_level
        :math:`e_l` [1], half the strain at which the toe region ends; > 0.
    rest_length
        :math:`L_0` [m], the zero-load length; > 0.
    coordinate
        Index of the distraction x in the model's coordinates (3 in the paper's model, 4 in
        the human model).
    """

    stiffness: float = 2 * STANEV_STIFFNESS_PER_KNEE
    damping: float = 4000.0
    strain_level: float = STANEV_STRAIN_LEVEL
    rest_length: float = STANEV_REST_LENGTH
    coordinate: int = 3

    def __post_init__(self) -> None:
        object.__setattr__(
            self, "stiffness", _checks.positive("ligament.stiffness", self.stiffness)
        )
        object.__setattr__(self, "damping", _checks.non_negative("ligament.damping", self.damping))
        object.__setattr__(
            self, "strain_level", _checks.positive("ligament.strain_level", self.strain_level)
        )
        object.__setattr__(
            self, "rest_length", _checks.positive("ligament.rest_length", self.rest_length)
        )
        object.__setattr__(
            self, "coordinate", _checks.integer("ligament.coordinate", self.coordinate, 0)
        )
        low, high = PLAUSIBLE_STIFFNESS
        if not low <= self.stiffness <= high:
            warnings.warn(
                PlausibilityWarning(
                    f"ligament.stiffness {self.stiffness:g} N is outside [{low:g}, {high:g}] N, "
                    "far from any knee's ligaments"
                ),
                stacklevel=3,
            )

    def strain(self, x: ArrayLike) -> NDArray[np.float64]:
        """Strain :math:`e = x / L_0` [1] for the distraction ``x`` [m]."""
        return np.asarray(x, dtype=float) / self.rest_length

    def elastic_force(self, x: ArrayLike) -> NDArray[np.float64]:
        """Blankevoort elastic force :math:`F_e` [N], tension positive, zero in compression."""
        e = self.strain(x)
        e_l = self.strain_level
        toe = self.stiffness * e**2 / (4.0 * e_l)
        linear = self.stiffness * (e - e_l)
        return np.where(e < 0.0, 0.0, np.where(e <= 2.0 * e_l, toe, linear))

    def force(self, x: ArrayLike, xd: ArrayLike) -> NDArray[np.float64]:
        r"""Total ligament force :math:`F_e(x/L_0) + c_L \dot x` [N], tension positive.

        Parameters
        ----------
        x
            Distraction [m].
        xd
            Distraction rate [m/s].
        """
        return self.elastic_force(x) + self.damping * np.asarray(xd, dtype=float)

    def energy(self, x: ArrayLike) -> NDArray[np.float64]:
        """Elastic energy :math:`V_L(x)` [J], continuous, with :math:`dV_L/dx = F_e`."""
        x = np.asarray(x, dtype=float)
        k, e_l, length = self.stiffness, self.strain_level, self.rest_length
        e = x / length
        toe = k * x**3 / (12.0 * e_l * length**2)
        linear = k * x * (x - 2.0 * e_l * length) / (2.0 * length) + 2.0 / 3.0 * k * e_l**2 * length
        return np.where(e < 0.0, 0.0, np.where(e <= 2.0 * e_l, toe, linear))

    def paper_energy(self, x: ArrayLike) -> NDArray[np.float64]:
        r"""The paper's equation (3) as printed [J]: :meth:`energy` less its restored constant.

        It jumps by :math:`-\tfrac23 k_L e_l^2 L_0` at :math:`e = 2 e_l`; use it only to compare
        with the paper.
        """
        x = np.asarray(x, dtype=float)
        drop = 2.0 / 3.0 * self.stiffness * self.strain_level**2 * self.rest_length
        beyond = x / self.rest_length > 2.0 * self.strain_level
        return self.energy(x) - np.where(beyond, drop, 0.0)

    def generalized_force(
        self, t: float, q: NDArray[np.float64], qd: NDArray[np.float64]
    ) -> NDArray[np.float64]:
        """Q = (0, 0, 0, -F) [N m, N m, N m, N]: tension pulls the thigh back onto the shank.

        Shape (4,), or (N, 4) along a trajectory.
        """
        force = np.zeros(np.shape(q))
        i = self.coordinate
        force[..., i] = -self.force(q[..., i], qd[..., i])
        return force

    def potential_energy(self, q: ArrayLike) -> NDArray[np.float64]:
        """:meth:`energy` of the distraction x = q[..., coordinate] [J]."""
        return self.energy(np.asarray(q)[..., self.coordinate])

    def dissipated_power(self, q: ArrayLike, qd: ArrayLike) -> NDArray[np.float64]:
        """c_L ẋ² [W]."""
        return self.damping * np.asarray(qd)[..., self.coordinate] ** 2

    def coordinates_read(self, size: int) -> tuple[int, ...]:
        """Its coordinate alone: x (paper's model) or the distraction d (human model)."""
        return (self.coordinate,)

    def kernel(self, size: int) -> Kernel:
        """Q_x = -(F_e(x / L0) + c_L ẋ) and P_diss = c_L ẋ² on plain floats."""
        rest_length, e_l = self.rest_length, self.strain_level  # L0 [m], e_l [1]
        k, c = self.stiffness, self.damping  # k_L [N], c_L [N s/m]
        toe_end, four_e_l = 2.0 * e_l, 4.0 * e_l
        i, before, after = (
            self.coordinate,
            (0.0,) * self.coordinate,
            (0.0,) * (size - 1 - self.coordinate),
        )

        def ligament(t: float, s: Sequence[float]) -> tuple[float, ...]:
            x, v = s[i], s[size + i]  # x [m], ẋ [m/s]
            e = x / rest_length  # strain [1]
            if e < 0.0:
                force = -c * v  # slack: the damper only [N]
            elif e <= toe_end:
                force = -(k * (e * e) / four_e_l + c * v)  # toe region
            else:
                force = -(k * (e - e_l) + c * v)  # linear region
            return (*before, force, *after, 0.0, c * v**2)

        return ligament
