"""Measurements on folded states of a generic crease pattern: fold angles, lengths, angles.

All functions take vertex positions X of shape (..., V, 3) [plate sides] and broadcast over the
leading axes.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from origami_sim.pattern import AngleDrive, CreasePattern

Array = NDArray[np.float64]


def face_normals(pattern: CreasePattern, X: Array) -> Array:
    """(..., F, 3) unit normals of the plates, oriented as +z in the flat sheet."""
    f = pattern.faces
    p0, p1, p2 = X[..., f[:, 0], :], X[..., f[:, 1], :], X[..., f[:, 2], :]
    nrm = np.cross(p1 - p0, p2 - p0)
    return nrm / np.linalg.norm(nrm, axis=-1, keepdims=True)


def fold_angles(pattern: CreasePattern, X: Array) -> Array:
    """(..., C) signed fold angle of every crease [rad], FOLD convention.

    0 flat, valley > 0, mountain < 0, seen from the side that faces +z in the flat sheet;
    range (-π, π]. With ê the unit crease direction a -> b and n1, n2 the normals of the plates
    left and right of it, the fold angle is atan2((n2 × n1)·ê, n1·n2).
    """
    n = face_normals(pattern, X)
    cf = pattern.crease_faces
    n1, n2 = n[..., cf[:, 0], :], n[..., cf[:, 1], :]
    c = pattern.creases
    e = X[..., c[:, 1], :] - X[..., c[:, 0], :]
    e = e / np.linalg.norm(e, axis=-1, keepdims=True)
    sin = np.einsum("...i,...i->...", np.cross(n2, n1), e)
    cos = np.einsum("...i,...i->...", n1, n2)
    return np.arctan2(sin, cos)


def dihedral_angles(fold: Array) -> Array:
    """Interior dihedral angle between the two plates [rad]: π flat, π - |fold angle|."""
    return np.pi - np.abs(fold)


def edge_lengths(pattern: CreasePattern, X: Array) -> Array:
    """(..., E) length of every plate edge [plate sides]."""
    e = pattern.edges
    return np.linalg.norm(X[..., e[:, 1], :] - X[..., e[:, 0], :], axis=-1)


def drive_angles(drives: tuple[AngleDrive, ...], X: Array) -> Array:
    """(..., D) the driving angles ∠(a, apex, b) [rad]."""
    idx = np.array([[d.apex, d.a, d.b] for d in drives], dtype=np.intp).reshape(-1, 3)
    p, a, b = X[..., idx[:, 0], :], X[..., idx[:, 1], :], X[..., idx[:, 2], :]
    u, v = a - p, b - p
    cross = np.linalg.norm(np.cross(u, v), axis=-1)
    return np.arctan2(cross, np.einsum("...i,...i->...", u, v))
