"""The closing solve every route shares: with the driving creases held, Gauss-Newton on the
closure conditions for the others (dense or sparse Cholesky of the normal equations)."""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.sparse.linalg as spla

from origami_sim.kinematics.rigid.closure import closure, closure_dense, residual
from origami_sim.kinematics.rigid.drive import SheetDrive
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
