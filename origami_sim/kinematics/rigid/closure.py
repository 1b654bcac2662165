"""The closure conditions of the interior vertices, R_v(ρ) = Π Rx(ρ_c)·Rz(α) = I, and their
analytic sparse Jacobian, with the rows that keep extra base plates in the plane."""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from origami_sim.kinematics.rigid.poses import plate_poses
from origami_sim.kinematics.rigid.structure import Array, RigidSheet


def _turn(a: Array, axis: int) -> Array:
    """(..., 3, 3) rotations by angles ``a`` (...) [rad] about coordinate axis ``axis``."""
    i, j = (axis + 1) % 3, (axis + 2) % 3
    c, s = np.cos(a), np.sin(a)
    R = np.zeros((*a.shape, 3, 3))
    R[..., axis, axis] = 1.0
    R[..., i, i], R[..., i, j], R[..., j, i], R[..., j, j] = c, -s, s, c
    return R


def _rx(a: Array) -> Array:
    return _turn(a, 0)


def _rz(a: Array) -> Array:
    return _turn(a, 2)


def _vee_skew(M: Array) -> Array:
    """vee((M - Mᵀ)/2) over the last two axes: (..., 3)."""
    return 0.5 * np.stack(
        [M[..., 2, 1] - M[..., 1, 2], M[..., 0, 2] - M[..., 2, 0], M[..., 1, 0] - M[..., 0, 1]],
        axis=-1,
    )


def _loops(rs: RigidSheet, rho: Array) -> tuple[Array, Array]:
    """(Vi, 3, 3) loop products and (Vi, K, 3) crease axes ω after the preceding rotations."""
    lc = rs.loop_crease
    ang = np.where(lc >= 0, rho[np.maximum(lc, 0)], 0.0)
    Vi, K = lc.shape
    R = np.broadcast_to(np.eye(3), (Vi, 3, 3)).copy()
    omega = np.empty((Vi, K, 3))
    step = _rx(ang) @ _rz(rs.loop_alpha)  # (Vi, K, 3, 3)
    for j in range(K):
        omega[:, j] = R[:, :, 0]
        R = R @ step[:, j]
    return R, omega


def residual(rs: RigidSheet, rho: Array) -> Array:
    """(3·Vi + 3·B,) closure residual vee(skew(R_v)) of every interior vertex [rad], then the
    base-plane rows of every base plate (:func:`_base_rows`)."""
    R, _ = _loops(rs, np.asarray(rho, dtype=float))
    r = _vee_skew(R).ravel()
    if rs.base_plates.size:
        r = np.concatenate([r, _base_rows(rs, np.asarray(rho, dtype=float))[0]])
    return r


def _base_terms(rs: RigidSheet) -> dict[str, NDArray[Any]]:
    """What :func:`_base_rows` needs of the sheet, flattened over every (base plate, crease on
    its tree path) pair and built once: the pair's base-plate row, parent plate, the crease's
    axis (signed for the child's side) and its first end, in the flat sheet."""
    got = rs._cache.get("base_terms")
    if isinstance(got, dict):
        return got
    X = rs.vertices3
    idx, cs, pars, axes, ends = [], [], [], [], []
    for i, chain in enumerate(rs.base_paths):
        for c in chain.tolist():
            child = _child_of(rs, c)
            e = X[rs.crease_ends[c, 1]] - X[rs.crease_ends[c, 0]]
            e = e / np.linalg.norm(e)
            idx.append(i)
            cs.append(c)
            pars.append(int(rs.parent[child]))
            axes.append(e if rs.left[child] else -e)
            ends.append(X[rs.crease_ends[c, 0]])
    k = np.array(idx, dtype=np.intp)
    terms: dict[str, NDArray[Any]] = {
        "pair_row": k,
        "parent": np.array(pars, dtype=np.intp),
        "axis": np.array(axes, dtype=float).reshape(-1, 3),
        "end": np.array(ends, dtype=float).reshape(-1, 3),
        "first_vertex": np.array(
            [rs.plate_vertices(p)[0] for p in rs.base_plates.tolist()], dtype=np.intp
        ),
        # Each pair fills its crease's column in the plate's three rows.
        "rows": (3 * k[:, None] + np.arange(3)).T.ravel(),
        "cols": np.tile(np.array(cs, dtype=np.intp), 3),
    }
    rs._cache["base_terms"] = terms
    return terms


def _base_rows(rs: RigidSheet, rho: Array) -> tuple[Array, sp.csr_matrix]:
    """Rows holding the base plates in the root's plane: for each, the tilt of its normal
    (R_p[0, 2], R_p[1, 2]) and the height of its first vertex [file units], with their
    Jacobian: every crease c on the plate's tree path turns it about its world axis ω_c
    through a_c, so ∂R_p/∂ρ_c = [ω_c]× R_p and ∂x/∂ρ_c = ω_c × (x - a_c). (Vectorised over
    every plate and crease: the closure of a large lattice's FOLD export calls it at every
    solve.)"""
    R, t = plate_poses(rs, rho)
    T = _base_terms(rs)
    bp = rs.base_plates
    Rb = R[bp]  # (B, 3, 3)
    x = np.einsum("bij,bj->bi", Rb, rs.vertices3[T["first_vertex"]]) + t[bp]  # (B, 3)
    res = np.stack([Rb[:, 0, 2], Rb[:, 1, 2], x[:, 2]], axis=1).ravel()
    k, par = T["pair_row"], T["parent"]
    Rpar = R[par]
    w = np.einsum("mij,mj->mi", Rpar, T["axis"])  # (M, 3) crease axes, world
    d = x[k] - (np.einsum("mij,mj->mi", Rpar, T["end"]) + t[par])  # x - a
    Rk = Rb[k]
    d02 = w[:, 1] * Rk[:, 2, 2] - w[:, 2] * Rk[:, 1, 2]
    d12 = w[:, 2] * Rk[:, 0, 2] - w[:, 0] * Rk[:, 2, 2]
    dz = w[:, 0] * d[:, 1] - w[:, 1] * d[:, 0]  # (ω × (x - a))_z
    vals = np.concatenate([d02, d12, dz])
    J = sp.csr_matrix((vals, (T["rows"], T["cols"])), shape=(3 * len(bp), rs.n_creases))
    return res, J


def _child_of(rs: RigidSheet, c: int) -> int:
    """The plate whose tree edge to its parent is crease c."""
    got = rs._cache.get("child_of")
    if got is None:
        got = {int(rs.via[p]): p for p in range(rs.n_plates) if rs.via[p] >= 0}
        rs._cache["child_of"] = got
    return got[c]  # type: ignore[index]


def closure(rs: RigidSheet, rho: Array) -> tuple[Array, sp.csr_matrix]:
    """Residual (3·Vi + 3·B,) and its Jacobian ∂r/∂ρ (rows, C), sparse, analytic."""
    r, (vals, rows, cols), shape, base = _closure_terms(rs, np.asarray(rho, dtype=float))
    J = sp.csr_matrix((vals, (rows, cols)), shape=shape)
    if base is not None:
        r = np.concatenate([r, base[0]])
        J = sp.vstack([J, base[1]]).tocsr()
    return r, J


def closure_dense(rs: RigidSheet, rho: Array) -> tuple[Array, Array]:
    """:func:`closure` with a dense Jacobian: for small sheets, where the sparse containers'
    own overhead costs more than the arithmetic (the kinematic reference of a simulation
    solves at every sample)."""
    r, (vals, rows, cols), shape, base = _closure_terms(rs, np.asarray(rho, dtype=float))
    J = np.zeros(shape)
    J[rows, cols] = vals  # one entry per (vertex row, crease): no duplicates
    if base is not None:
        r = np.concatenate([r, base[0]])
        J = np.vstack([J, base[1].toarray()])
    return r, J


def _closure_terms(
    rs: RigidSheet, rho: Array
) -> tuple[
    Array,
    tuple[Array, NDArray[np.intp], NDArray[np.intp]],
    tuple[int, int],
    tuple[Array, sp.csr_matrix] | None,
]:
    """Vertex residual, the Jacobian's (values, rows, cols) and shape, and the base rows."""
    R, omega = _loops(rs, rho)
    r = _vee_skew(R).ravel()
    lc = rs.loop_crease
    vi, j = np.nonzero(lc >= 0)
    w = omega[vi, j]  # (m, 3)
    W = np.zeros((len(vi), 3, 3))
    W[:, 0, 1], W[:, 0, 2], W[:, 1, 2] = -w[:, 2], w[:, 1], -w[:, 0]
    W[:, 1, 0], W[:, 2, 0], W[:, 2, 1] = w[:, 2], -w[:, 1], w[:, 0]
    d = _vee_skew(W @ R[vi])  # (m, 3)
    rows = (3 * vi[:, None] + np.arange(3)).ravel()
    cols = np.repeat(lc[vi, j], 3)
    base = _base_rows(rs, rho) if rs.base_plates.size else None
    return r, (d.ravel(), rows, cols), (3 * lc.shape[0], rs.n_creases), base


def closure_error(rs: RigidSheet, rho: Array) -> float:
    """Largest ‖R_v - I‖ (Frobenius) over the interior vertices: 0 on a folded state."""
    out = 0.0
    if rs.loop_crease.shape[0]:
        R, _ = _loops(rs, np.asarray(rho, dtype=float))
        out = float(np.linalg.norm(R - np.eye(3), axis=(1, 2)).max())
    if rs.base_plates.size:
        out = max(out, float(np.abs(_base_rows(rs, np.asarray(rho, dtype=float))[0]).max()))
    return out
