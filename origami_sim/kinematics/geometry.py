"""Measurements on folded states of a generic crease pattern: fold angles, lengths, angles.

All functions take vertex positions X of shape (..., V, 3) [plate sides] and broadcast over the
leading axes. The fold angles are computed component by component on the "structure of arrays"
layout (V, 3, m), which keeps every operation on contiguous runs of m states: ``*_soa`` take
that layout directly (the forward kinematics builds it), the others transpose to it.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.transform import Rotation

from origami_sim.kinematics.vectors import cross, cross0, dot, dot0
from origami_sim.patterns.triangulated import AngleDrive, CreasePattern

__all__ = ["cross", "cross0", "dot", "dot0"]  # re-exported: their home is vectors

Array = NDArray[np.float64]


def to_soa(X: Array) -> Array:
    """(..., V, 3) -> (V, 3, M) contiguous, M = the product of the leading axes."""
    V = X.shape[-2]
    return np.ascontiguousarray(np.moveaxis(X.reshape(-1, V, 3), 0, -1))


def face_normals_soa(pattern: CreasePattern, Xs: Array) -> Array:
    """(F, 3, m) unit plate normals, +z in the flat sheet, from Xs (V, 3, m)."""
    f = pattern.faces
    p0 = Xs[f[:, 0]]
    nrm = cross0(Xs[f[:, 1]] - p0, Xs[f[:, 2]] - p0)
    nrm /= np.sqrt(dot0(nrm, nrm))[..., None, :]
    return nrm


def face_normals(pattern: CreasePattern, X: Array) -> Array:
    """(..., F, 3) unit normals of the plates, oriented as +z in the flat sheet."""
    out = np.moveaxis(face_normals_soa(pattern, to_soa(X)), -1, 0)
    return out.reshape(*X.shape[:-2], pattern.n_faces, 3)


def fold_angles_soa(pattern: CreasePattern, Xs: Array) -> Array:
    """(C, m) fold angles from positions in the (V, 3, m) layout; see :func:`fold_angles`."""
    n = face_normals_soa(pattern, Xs)
    cf = pattern.crease_faces
    n1, n2 = n[cf[:, 0]], n[cf[:, 1]]  # (C, 3, m)
    c = pattern.creases
    e = Xs[c[:, 1]] - Xs[c[:, 0]]
    # atan2 is scale-free only if both arguments carry |e|: scale the cosine by |e| too.
    return np.arctan2(dot0(cross0(n2, n1), e), dot0(n1, n2) * np.sqrt(dot0(e, e)))


def fold_angles(pattern: CreasePattern, X: Array) -> Array:
    """(..., C) signed fold angle of every crease [rad], FOLD convention.

    0 flat, valley > 0, mountain < 0, seen from the side that faces +z in the flat sheet;
    range (-π, π]. With ê the unit crease direction a -> b and n1, n2 the normals of the plates
    left and right of it, the fold angle is atan2((n2 × n1)·ê, n1·n2).
    """
    out = fold_angles_soa(pattern, to_soa(X)).T
    return out.reshape(*X.shape[:-2], pattern.n_creases)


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


def aligned_rms(X: Array, Y: Array) -> float:
    """RMS distance between point sets X and Y (V, 3) after the rigid motion that best maps X
    onto Y (Kabsch, by SciPy's ``Rotation.align_vectors`` on the centred sets); inf where X
    is not finite. Same units as the points."""
    if not np.isfinite(X).all():
        return float("inf")
    a, b = X - X.mean(axis=0), Y - Y.mean(axis=0)
    rot, _ = Rotation.align_vectors(b, a)
    d = rot.apply(a) - b
    return float(np.sqrt((d * d).sum(axis=1).mean()))


def crease_rates(
    xmat: Array, cvel: Array, left: NDArray[np.intp], right: NDArray[np.intp], direction: Array
) -> Array:
    """(..., C) fold-angle velocities [rad/s] of rigid plates: a crease folds at its plates'
    relative angular velocity about its axis, (ω_left - ω_right)·ê, from the plates'
    orientations xmat (..., P, 9), their spatial velocities cvel (..., P, 6; angular first,
    MuJoCo's layout), each crease's plates ``left``, ``right`` (C,) and its unit direction in
    its left plate's frame ``direction`` (C, 3)."""
    R = xmat[..., left, :].reshape(*xmat.shape[:-2], len(left), 3, 3)
    e = (R @ direction[:, :, None])[..., 0]  # unit crease directions, world axes
    w = cvel[..., :3]
    return np.asarray(dot(w[..., left, :] - w[..., right, :], e))
