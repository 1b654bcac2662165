"""The closing solve every route shares: with the driving creases held, Gauss-Newton on the
closure conditions for the others (dense or sparse Cholesky of the normal equations); with a
pivot drive, on the closure conditions and the gaps together."""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from origami_sim.kinematics.rigid.closure import closure, closure_dense, residual
from origami_sim.kinematics.rigid.drive import SheetDrive
from origami_sim.kinematics.rigid.pivots import gap_jacobian
from origami_sim.kinematics.rigid.structure import Array, RigidSheet

#: Closure residual [rad] at which a state counts as folded exactly.
CLOSE_TOL = 1e-11

#: Sheets with at most this many creases follow their branch with dense linear algebra.
DENSE_FOLLOW = 150


class _Cholesky:
    """solve() of an SPD matrix through its Cholesky factor (the dense twin of SuperLU's)."""

    def __init__(self, A: Array) -> None:
        self.L = np.linalg.cholesky(A)

    def solve(self, b: Array) -> Array:
        y = np.linalg.solve(self.L, b)
        return np.asarray(np.linalg.solve(self.L.T, y))


class _Follower:
    """Newton on the closure conditions with the driving creases fixed."""

    def __init__(self, rs: RigidSheet, drive: SheetDrive) -> None:
        self.rs, self.drive = rs, drive
        C = rs.n_creases
        mask = np.ones(C, dtype=bool)
        mask[drive.creases] = False
        self.others = np.nonzero(mask)[0]
        self.dense = C <= DENSE_FOLLOW

    def _parts(self, rho: Array) -> tuple[Array, Any, Any]:
        if self.dense:
            r, Jd_ = closure_dense(self.rs, rho)
            return r, Jd_[:, self.others], Jd_[:, self.drive.creases]
        r, J = closure(self.rs, rho)
        Jc = J.tocsc()
        return r, Jc[:, self.others], Jc[:, self.drive.creases]

    def factor(
        self, rho: Array, parts: tuple[Array, Any, Any] | None = None
    ) -> tuple[Any, Any, Any] | None:
        """A factorisation of the followers' normal matrix Joᵀ·Jo at ``rho`` (with Jo and Jd):
        SuperLU, or Cholesky for small sheets. ``parts``: :meth:`_parts` at ``rho``, where
        the caller has them (the closure's assembly is a third of a Newton step)."""
        _, Jo, Jd = self._parts(rho) if parts is None else parts
        if self.dense:
            try:
                return _Cholesky(Jo.T @ Jo), Jo, Jd
            except np.linalg.LinAlgError:
                return None
        try:
            lu = spla.splu((Jo.T @ Jo).tocsc(), permc_spec="MMD_AT_PLUS_A")
        except RuntimeError:
            return None
        return lu, Jo, Jd

    def solve(
        self, rho: Array, values: Array, tol: float = CLOSE_TOL, iters: int = 8
    ) -> Array | None:
        """The state with ρ_D = values nearest ``rho`` (Gauss-Newton), or None.

        (Reusing one factorisation over a step, the chord method, diverges here: the normal
        matrix squares the conditioning, so each iteration factorises afresh.)"""
        x = rho.copy()
        x[self.drive.creases] = values
        for _ in range(iters):
            parts = self._parts(x)
            r, Jo, _ = parts
            if float(np.abs(r).max(initial=0.0)) < tol:
                return x
            f = self.factor(x, parts)
            if f is None:
                return None
            step = f[0].solve(-(Jo.T @ r))
            if not np.isfinite(step).all() or np.abs(step).max() > 0.5:
                return None
            x[self.others] += step
        r = residual(self.rs, x)
        return x if np.abs(r).max(initial=0.0) < tol else None

    def tangent(self, rho: Array, slope: Array | None = None) -> tuple[Array, spla.SuperLU] | None:
        """dρ/dt at ``rho`` with the driving creases moving at ``slope`` (d,) (default the
        straight drive's targets), and the factorisation it used."""
        f = self.factor(rho)
        if f is None:
            return None
        lu, Jo, Jd = f
        sl = self.drive.targets if slope is None else slope
        d = np.zeros(self.rs.n_creases)
        d[self.drive.creases] = sl
        d[self.others] = lu.solve(-(Jo.T @ (Jd @ sl)))
        return (d, lu) if np.isfinite(d).all() else None


class _LeastSquares:
    """Least-squares solves of A·x ≈ b for one (m, C) matrix A of full column rank, without
    forming AᵀA (whose squared conditioning left Newton wandering at 1e-3 rad on the n = 20
    lattice near flat): dense QR for small sheets, else SuperLU of the augmented system
    [[I, A], [Aᵀ, 0]]·[s; x] = [b; 0]. ``None`` from :meth:`of` where A is singular."""

    def __init__(self, A: Any, dense: bool) -> None:
        self.m, self.n = A.shape
        self.dense = dense
        if dense:
            self.Q, self.R = np.linalg.qr(np.asarray(A))
            d = np.abs(np.diag(self.R))
            if d.min(initial=np.inf) <= 1e-14 * max(float(d.max(initial=0.0)), 1e-300):
                raise np.linalg.LinAlgError("rank deficient")
        else:
            K = sp.bmat([[sp.identity(self.m), A], [A.T, None]], format="csc")
            self.lu = spla.splu(K, permc_spec="MMD_AT_PLUS_A")

    @classmethod
    def of(cls, A: Any, dense: bool) -> _LeastSquares | None:
        try:
            return cls(A, dense)
        except (np.linalg.LinAlgError, RuntimeError):
            return None

    def solve(self, b: Array) -> Array:
        """(C,) or (C, k): the least-squares solution for b (m,) or (m, k)."""
        if self.dense:
            return np.asarray(np.linalg.solve(self.R, self.Q.T @ b))
        pad = np.zeros((self.n, *b.shape[1:]))
        return np.asarray(self.lu.solve(np.concatenate([b, pad]))[self.m :])


class _PivotFollower:
    """Newton on the closure conditions and a pivot drive's gaps, δ(ρ) = values, over every
    crease: Gauss-Newton on the stacked rows A = [closure; δ - values] (full column rank
    where the gaps fix the motion), each step a least-squares solve (:class:`_LeastSquares`).
    The twin of :class:`_Follower` for a drive that holds no crease."""

    def __init__(self, rs: RigidSheet, drive: SheetDrive) -> None:
        if drive.pivots is None:
            raise ValueError("a pivot follower needs a pivot drive")
        self.rs, self.drive, self.pivots = rs, drive, drive.pivots
        self.dense = rs.n_creases <= DENSE_FOLLOW

    def _rows(self, rho: Array) -> tuple[Array, Array, Any]:
        """(closure residual, δ, the stacked Jacobian [J; G]) at ``rho``."""
        if self.dense:
            r, J = closure_dense(self.rs, rho)
        else:
            r, J = closure(self.rs, rho)
        d, G = gap_jacobian(self.rs, rho, self.pivots)
        A = np.vstack([J, G]) if self.dense else sp.vstack([J, sp.csr_matrix(G)]).tocsc()
        return r, d, A

    def solve(
        self, rho: Array, values: Array, tol: float = CLOSE_TOL, iters: int = 8
    ) -> Array | None:
        """The state with δ = values nearest ``rho`` (Gauss-Newton), or None."""
        x = np.asarray(rho, dtype=float).copy()
        values = np.asarray(values, dtype=float)
        for _ in range(iters + 1):
            r, d, A = self._rows(x)
            e = d - values
            if max(float(np.abs(r).max(initial=0.0)), float(np.abs(e).max())) < tol:
                return x  # (converged: no factorisation of the last iterate)
            ls = _LeastSquares.of(A, self.dense)
            if ls is None:
                return None
            step = ls.solve(-np.concatenate([r, e]))
            if not np.isfinite(step).all() or np.abs(step).max() > 0.5:
                return None
            x += step
        return None

    def _motion(self, rho: Array, rhs: Array) -> Array | None:
        """dρ with the closure held and the gaps closing by ``rhs`` (P,) or (P, k)."""
        r, _, A = self._rows(np.asarray(rho, dtype=float))
        ls = _LeastSquares.of(A, self.dense)
        if ls is None:
            return None
        zero = np.zeros((len(r), *rhs.shape[1:]))
        out = ls.solve(np.concatenate([zero, rhs]))
        return out if np.isfinite(out).all() else None

    def tangent(self, rho: Array, slope: Array | None = None) -> tuple[Array, Any] | None:
        """dρ/dt at ``rho`` with the gaps closing at ``slope`` (P,) (default the straight
        drive's targets): the closure held (J dρ = 0) and G dρ = slope."""
        sl = self.drive.targets if slope is None else slope
        d = self._motion(rho, np.asarray(sl, dtype=float))
        return None if d is None else (d, None)

    def basis(self, rho: Array) -> Array | None:
        """(C, P) ∂ρ/∂δ at ``rho``: every crease's motion per unit closing of each gap."""
        return self._motion(rho, np.eye(len(self.pivots)))


def follower(rs: RigidSheet, drive: SheetDrive) -> _Follower | _PivotFollower:
    """The closing solve for ``drive``: driving creases eliminated, or a pivot drive's gaps
    as rows."""
    return _PivotFollower(rs, drive) if drive.pivots is not None else _Follower(rs, drive)
