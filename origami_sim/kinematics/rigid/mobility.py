"""Mobility: the null space of the closure Jacobian and the DOF (dense SVD, or the Gram
route; shift-invert eigenvalues for large sheets), remembered per state."""

from __future__ import annotations

from typing import cast

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from origami_sim.kinematics.rigid.closure import closure
from origami_sim.kinematics.rigid.structure import Array, RigidSheet

#: Relative rank tolerance on singular values (sparse route).
RANK_RTOL = 1e-9

#: ... and through the eigenvalues of JᵀJ (dense route): σ_i counts towards the rank if
#: σ_i > GRAM_RTOL·σ_max, i.e. λ_i > GRAM_RTOL²·λ_max (JᵀJ squares the conditioning, so the
#: tolerance sits above its rounding, ~1e-16·λ_max; the smallest non-null σ of most patterns
#: here are above ~1e-4·σ_max, the null ones at ~1e-8 of it or below; large lattices near flat
#: have non-null σ below 1e-6·σ_max, which GRAM_FLOOR hands to the SVD).
GRAM_RTOL = 1e-6

#: Below this fraction of λ_max an eigenvalue of JᵀJ is rounding (σ null); between it and
#: GRAM_RTOL² the Gram route cannot tell, and the SVD decides (:func:`_null_dense`).
GRAM_FLOOR = 1e-15

#: Dense SVD up to this many creases; above, the smallest eigenvalues of JᵀJ (shift-invert).
DENSE_LIMIT = 2500


def null_space(rs: RigidSheet, rho: Array, rtol: float = RANK_RTOL) -> Array:
    """(C, d) orthonormal basis of the first-order motions at ``rho`` (null space of J).

    Remembered for the last NULL_MEMO states asked about: the curved descent and the drive
    through its states (:func:`curve_drive`) ask for the same ones (at n = 20, 570 creases,
    each takes ~0.1 s). The caller must not modify the basis."""
    rho = np.asarray(rho, dtype=float)
    memo = cast("dict[tuple[bytes, float], Array]", rs._cache.setdefault("null_space", {}))
    key = (rho.tobytes(), rtol)
    got = memo.get(key)
    if got is None:
        got = _null_space(rs, rho, rtol)
        got.setflags(write=False)
        if len(memo) >= NULL_MEMO:
            del memo[next(iter(memo))]  # the oldest
        memo[key] = got
    return got


#: How many states' null spaces :func:`null_space` remembers.
NULL_MEMO = 64


def _null_space(rs: RigidSheet, rho: Array, rtol: float) -> Array:
    _, J = closure(rs, rho)
    C = rs.n_creases
    if J.shape[0] == 0:
        return np.eye(C)
    if C <= DENSE_LIMIT:
        return _null_dense(J, rtol)
    # Large sheets: the smallest eigenpairs of JᵀJ (its eigenvalues are σ², hence rtol²).
    A = (J.T @ J).tocsc()
    scale = float(spla.norm(A, 1))
    # At least C - (rows that are not zero) motions: start there (at flat the normal rows
    # vanish and the bound is C - 2·V_int, often the answer: one eigsh call, not five).
    live = int(np.count_nonzero(np.asarray(abs(J).sum(axis=1)).ravel() > 1e-12 * scale**0.5))
    k = min(max(12, C - live + 12), C - 1)
    while True:
        w, v = spla.eigsh(A, k=k, sigma=-1e-9 * scale, which="LM")
        keep = w < (rtol**2) * scale * 1e3
        if not keep.all() or k >= C - 1:  # one non-null eigenvalue found: the basis is whole
            return np.asarray(v[:, keep])
        k = min(2 * k, C - 1)


def dof(rs: RigidSheet, rho: Array) -> int:
    """Degrees of freedom at ``rho``: C - rank J (singular values only, where dense)."""
    C = rs.n_creases
    if C > DENSE_LIMIT:
        return int(null_space(rs, rho).shape[1])
    _, J = closure(rs, rho)
    if J.shape[0] == 0:
        return C
    return int(_null_dense(J, RANK_RTOL).shape[1])


def _null_dense(J: sp.csr_matrix, rtol: float) -> Array:
    """(C, d) orthonormal null space of J, dense: through the eigenpairs of JᵀJ (σ² and the
    right singular vectors, at a third of the SVD's cost) where they decide it, else through
    the SVD itself. JᵀJ resolves σ only down to ~1e-8·σ_max (its rounding is ~1e-16·λ_max), so
    an eigenvalue between that floor and GRAM_RTOL² of the largest is one the Gram route
    cannot call: there the singular values decide, at ``rtol``. (Measured: the n = 20 lattice
    read back as FOLD, 59° from flat, has its n - 1 = 19 null σ at ~1e-17·σ_max and the next
    at 3e-7 and 7e-7 of it: the Gram route alone counted 21.)"""
    w, V = np.linalg.eigh((J.T @ J).toarray())
    lam = max(float(w[-1]), 1e-300)
    null = w <= (GRAM_RTOL**2) * lam
    if not (null & (w > GRAM_FLOOR * lam)).any():
        return np.asarray(V[:, null])
    _, sv, Vt = np.linalg.svd(J.toarray())
    rank = int((sv > rtol * sv[0]).sum())
    return np.asarray(Vt[rank:].T)
