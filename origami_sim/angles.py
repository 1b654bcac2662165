"""Angle differences, the one way every part of origami_sim compares two angles.

A fold angle is an angle: -180° and +180° are the same fold (two plates face to face), and a
crease measured from body poses by ``atan2`` lands on either side of the wrap depending on the
last bit of a machine's floating point. So a difference of two angles is taken modulo 2π,
never as plain subtraction: ``angle_diff(a, b)`` in (-π, π], ``angle_dist(a, b) = |angle_diff|``
in [0, π]. Plain subtraction would turn an agreement at ±180° into a 360° error (issue 21:
the report's closed form vs path following read 360.000000° on one machine, 1e-7° on
another). Every comparison of angles in the package and the tests goes through here.

Pure NumPy; broadcasts like subtraction; NaN stays NaN. Degrees with ``period=360``.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

Array = NDArray[np.float64]

TAU = 2.0 * math.pi


def wrap(a: ArrayLike, period: float = TAU) -> Array:
    """Angles wrapped to (-period/2, period/2] (radians by default), same shape as ``a``."""
    half = 0.5 * period
    return np.asarray(half - np.mod(half - np.asarray(a, dtype=float), period))


def angle_diff(a: ArrayLike, b: ArrayLike, period: float = TAU) -> Array:
    """a − b modulo ``period``, in (-period/2, period/2]; broadcasts (0-d for scalars)."""
    return wrap(np.subtract(a, b, dtype=float), period)


def angle_dist(a: ArrayLike, b: ArrayLike, period: float = TAU) -> Array:
    """|a − b| modulo ``period``, in [0, period/2]: how far apart two angles are."""
    return np.abs(angle_diff(a, b, period))


def max_angle_dist(a: ArrayLike, b: ArrayLike, period: float = TAU) -> float:
    """The largest :func:`angle_dist` over all elements (NaN if any element is NaN)."""
    return float(np.max(angle_dist(a, b, period), initial=0.0))
