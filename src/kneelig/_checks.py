"""Input checks shared by the parameter classes and the simulator.

Each check raises :class:`~kneelig.errors.ParameterError` naming the parameter and the allowed
range, before the value can reach Pinocchio or the integrator.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import ParameterError

__all__ = ["ParameterError", "finite", "non_negative", "positive", "vector"]


def finite(name: str, value: float) -> float:
    """Return ``value`` as a float, or raise if it is not a finite real number."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ParameterError(name, f"must be a real number, got {value!r}") from None
    if not math.isfinite(number):
        raise ParameterError(name, f"must be finite, got {number}")
    return number


def positive(name: str, value: float) -> float:
    """Return ``value`` as a float, or raise unless it is finite and > 0."""
    number = finite(name, value)
    if number <= 0.0:
        raise ParameterError(name, f"must be > 0, got {number}")
    return number


def non_negative(name: str, value: float) -> float:
    """Return ``value`` as a float, or raise unless it is finite and >= 0."""
    number = finite(name, value)
    if number < 0.0:
        raise ParameterError(name, f"must be >= 0, got {number}")
    return number


def vector(name: str, value: ArrayLike, size: int, *, sign: str = "any") -> NDArray[np.float64]:
    """Return ``value`` as a read-only float array of shape ``(size,)``.

    ``sign`` is ``"any"``, ``"non_negative"`` or ``"positive"``.
    """
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(name, f"must be {size} real numbers, got {value!r}") from None
    if array.shape != (size,):
        raise ParameterError(name, f"must have shape ({size},), got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ParameterError(name, f"must be finite, got {array.tolist()}")
    if sign == "positive" and np.any(array <= 0.0):
        raise ParameterError(name, f"every entry must be > 0, got {array.tolist()}")
    if sign == "non_negative" and np.any(array < 0.0):
        raise ParameterError(name, f"every entry must be >= 0, got {array.tolist()}")
    array.setflags(write=False)
    return array
