"""Small vector operations on stacked arrays, shared by every kinematic model (pure NumPy):
cross and dot products over the last axis, and over the component axis -2 of the
"structure of arrays" layout (..., 3, m) that the forward kinematics uses."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


#: Component orders of a cross product: (a × b)_i = a_{i+1} b_{i+2} - a_{i+2} b_{i+1}.
_NEXT = np.array([1, 2, 0])
_NEXT2 = np.array([2, 0, 1])


def cross(a: Array, b: Array) -> Array:
    """Cross product over the last axis, broadcasting. Seven NumPy calls, the arithmetic of
    np.cross (so the same bits) at a fraction of its cost on the small arrays of one state:
    what a per-step measurement wants."""
    return np.asarray(a[..., _NEXT] * b[..., _NEXT2] - a[..., _NEXT2] * b[..., _NEXT])


def dot(a: Array, b: Array) -> Array:
    """Dot product over the last axis, broadcasting (summed in component order)."""
    return np.asarray(a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1] + a[..., 2] * b[..., 2])


def rotate(R: Array, v: Array) -> Array:
    """R @ v for rotations R (..., M, 3, 3) and vectors v (M, 3) -> (..., M, 3), as sums of
    elementwise products: the same bits whatever the batch's shape (a vector env's envs
    must match single ones), at a fraction of einsum's cost on one state's small arrays."""
    return np.asarray(
        R[..., 0] * v[:, 0, None] + R[..., 1] * v[:, 1, None] + R[..., 2] * v[:, 2, None]
    )


def cross0(a: Array, b: Array) -> Array:
    """Cross product over the component axis -2 of the (..., 3, m) layout."""
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    a0, a1, a2 = a[..., 0, :], a[..., 1, :], a[..., 2, :]
    b0, b1, b2 = b[..., 0, :], b[..., 1, :], b[..., 2, :]
    out[..., 0, :] = a1 * b2 - a2 * b1
    out[..., 1, :] = a2 * b0 - a0 * b2
    out[..., 2, :] = a0 * b1 - a1 * b0
    return out


def dot0(a: Array, b: Array) -> Array:
    """Dot product over the component axis -2."""
    return a[..., 0, :] * b[..., 0, :] + a[..., 1, :] * b[..., 1, :] + a[..., 2, :] * b[..., 2, :]
