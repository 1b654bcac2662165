"""Numerical path following on the constraint equations, independent of the closed forms.

Works on any generic :class:`~origami_sim.patterns.triangulated.Mechanism` (vertices, triangular
plates, boundary conditions, driving angles, an M/V assignment that names the branch). The driving
angles are moved along a straight line from the flat state towards a target,

    g(t) = g_flat + t·(g_target - g_flat),   t in [0, 1],

and the configuration x(t) solves F(x, t) = [rigidity; boundary conditions; drive(x) - g(t)] = 0.

* Start: the flat sheet is a bifurcation point (all branches meet there and the Jacobian is
  rank deficient), so the path cannot start on it. The seed, at a drive a little off flat, is
  the mechanism's own first-order state where it has one (``Mechanism.near_flat``: the
  lattice's, from its tents, kinematics.branches), else the flat sheet lifted out of plane by
  a small height field whose linearised fold angles best match the requested M/V assignment
  (least squares). Gauss-Newton pulls it onto the constraint manifold and the signs of the
  resulting fold angles must match the assignment, else the start fails loudly. (The fitted
  height field is too crude for large lattices: Newton from it diverges for most patterns of
  n = 15 and every one tried at n = 20; from the first-order state it converges in 3-4 steps.)
* Then predictor-corrector: the tangent dx/dt = J⁻¹ ∂g/∂t predicts, Newton corrects to
  ``tol``; the step grows after easy corrections and halves after failed ones. The path ends
  at the target, or where the step falls below ``min_step``: a lock (the drive cannot go
  further) or a singular configuration (a vertex coincidence where branches cross).

The closed forms are not used anywhere here: the M/V assignment (and, for the lattice, the
first-order expansion its tents give) is the only input about the branch.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import ArrayLike, NDArray

from origami_sim.errors import OrigamiError
from origami_sim.kinematics.geometry import drive_angles, fold_angles
from origami_sim.kinematics.lattice.constraints import constraint_system, drive_gradient_blocks
from origami_sim.patterns.triangulated import Mechanism

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Path:
    """A followed path.

    Attributes:
        t: (k,) path parameter of each accepted point.
        drives: (k, D) driving angles reached [rad].
        positions: (k, V, 3) vertex positions [plate sides].
        fold: (k, C) fold angles [rad].
        residual: (k,) max |F| at each accepted point.
        stop_reason: "target" if t = 1 was reached, else "stalled" (lock or singular point).
        newton_iterations: total corrector iterations.
    """

    t: Array
    drives: Array
    positions: Array
    fold: Array
    residual: Array
    stop_reason: Literal["target", "stalled"]
    newton_iterations: int


def _linearised_fold_operator(mech: Mechanism) -> Array:
    """(C, V) d(fold angle)/dz at the flat sheet: a crease folds by Δ_p/h_p + Δ_q/h_q where Δ is
    the height of a plate's apex over the crease line and h its distance from it."""
    cp = mech.pattern
    P = cp.vertices[:, :2]
    L = np.zeros((cp.n_creases, cp.n_vertices))
    for c, ((a, b), apexes) in enumerate(zip(cp.creases, cp.crease_opposite, strict=True)):
        ab = P[b] - P[a]
        ab2 = float(ab @ ab)
        for p in apexes:
            s = float((P[p] - P[a]) @ ab) / ab2
            h = float(np.linalg.norm(P[p] - (P[a] + s * ab)))
            L[c, p] += 1 / h
            L[c, a] -= (1 - s) / h
            L[c, b] -= s / h
    return L


def _seed(mech: Mechanism, eps: float) -> Array:
    """Flat sheet plus a height field of size ~√eps with the assignment's fold signs."""
    cp = mech.pattern
    L = _linearised_fold_operator(mech)
    # z-only boundary conditions (plates held in their plane) as heavily weighted rows.
    rows, rhs = [], []
    for cond in mech.conditions:
        if all(axis == 2 for _, axis, _ in cond.terms):
            r = np.zeros(cp.n_vertices)
            for v, _, coef in cond.terms:
                r[v] += coef
            rows.append(10 * r)
            rhs.append(10 * cond.value)
    A = np.vstack([L, *rows]) if rows else L
    y = np.concatenate([mech.mv.astype(float), rhs])
    z = np.linalg.lstsq(A, y, rcond=None)[0]
    z *= np.sqrt(eps) / max(np.abs(z).max(), 1e-300)
    X = cp.vertices.copy()
    X[:, 2] = z
    return X.ravel()


class _Problem:
    """F(x, t) = [bars; boundary conditions; drives - g(t)] and its sparse Jacobian (a bar
    touches 6 coordinates, a drive 9: at n = 20 the 693 x 693 Jacobian is 0.8% full, and a
    sparse LU solves it ~10x faster than the dense one)."""

    def __init__(self, mech: Mechanism, g0: Array, g1: Array) -> None:
        self.mech = mech
        self.system = constraint_system(mech, couple=False)
        self.g0, self.g1 = g0, g1
        e = mech.pattern.edges
        ax = np.arange(3)
        self._e = e
        n_bars = len(e)
        A, _ = self.system._cond_matrix()
        cond = sp.coo_matrix(A)
        self._cond = (cond.row + n_bars, cond.col, cond.data)
        self._bar_rows = np.repeat(np.arange(n_bars), 6)
        self._bar_cols = np.concatenate([3 * e[:, 1:2] + ax, 3 * e[:, 0:1] + ax], axis=1).ravel()
        dr = mech.drives
        first = self.system.n_equations
        self._drive_rows = np.repeat(np.arange(first, first + len(dr)), 9)
        ends = [np.array([getattr(d, k) for d in dr], dtype=np.intp) for k in ("a", "b", "apex")]
        self._drive_cols = np.concatenate([3 * v[:, None] + ax for v in ends], axis=1).ravel()
        self._shape = (first + len(dr), self.system.n_vars)

    def F(self, x: Array, t: float) -> Array:
        g = drive_angles(self.mech.drives, x.reshape(-1, 3))
        return np.concatenate([self.system.residual(x), g - (self.g0 + t * (self.g1 - self.g0))])

    def J(self, x: Array) -> sp.csc_matrix:
        """∂F/∂x, sparse: the rows of ConstraintSystem.jacobian and constraints.drive_gradients."""
        X = x.reshape(-1, 3)
        d = X[self._e[:, 1]] - X[self._e[:, 0]]
        bars = np.concatenate([2 * d, -2 * d], axis=1).ravel()
        gu, gv = drive_gradient_blocks(self.mech, x)  # LinAlgError at 0 or π: the step fails
        drives = np.concatenate([gu, gv, -(gu + gv)], axis=1).ravel()
        rows = np.concatenate([self._bar_rows, self._cond[0], self._drive_rows])
        cols = np.concatenate([self._bar_cols, self._cond[1], self._drive_cols])
        vals = np.concatenate([bars, self._cond[2], drives])
        return sp.csc_matrix((vals, (rows, cols)), shape=self._shape)

    def dFdt(self) -> Array:
        out = np.zeros(self.system.n_equations + len(self.mech.drives))
        out[self.system.n_equations :] = -(self.g1 - self.g0)
        return out


def _solve(J: sp.csc_matrix, r: Array) -> Array:
    if J.shape[0] == J.shape[1]:
        try:
            return np.asarray(spla.splu(J).solve(r), dtype=np.float64)
        except RuntimeError as e:  # "Factor is exactly singular"
            raise np.linalg.LinAlgError(str(e)) from None
    return np.asarray(np.linalg.lstsq(J.toarray(), r, rcond=None)[0], dtype=np.float64)


def _newton(
    prob: _Problem, x: Array, t: float, tol: float, max_iter: int
) -> tuple[Array, int, bool, float]:
    res = np.inf
    for it in range(1, max_iter + 1):
        F = prob.F(x, t)
        res = float(np.abs(F).max())
        if not np.isfinite(res):
            return x, it, False, res
        if res < tol:
            # On the manifold. Near flat on a large lattice the Jacobian is nearly singular and
            # a further step only wanders along it (n = 20: 1e-7 steps at a 1e-13 residual).
            return x, it, True, res
        try:
            dx = _solve(prob.J(x), -F)
        except np.linalg.LinAlgError:
            return x, it, False, res
        x = x + dx
        if float(np.abs(dx).max()) < tol:
            res = float(np.abs(prob.F(x, t)).max())
            return x, it, res < 10 * tol, res
    return x, max_iter, False, res


def follow(
    mech: Mechanism,
    target: ArrayLike,
    *,
    start: float = 1e-4,
    step: float = 0.02,
    max_step: float = 0.05,
    min_step: float = 1e-7,
    tol: float = 1e-13,
    max_points: int = 100_000,
) -> Path:
    """Follow ``mech``'s branch from the flat state towards the driving angles ``target``.

    Args:
        mech: the mechanism; ``mech.mv`` picks the branch.
        target: (D,) driving angles to reach [rad], or a scalar for all of them.
        start: drive offset from flat of the first point, as a fraction of the path.
        step, max_step, min_step: initial, largest and smallest step in t.
        tol: Newton tolerance on the coordinate update [plate sides].
        max_points: safety cap on accepted points.
    """
    cp = mech.pattern
    X0 = cp.vertices
    g0 = drive_angles(mech.drives, X0)
    g1 = np.broadcast_to(np.asarray(target, dtype=float), g0.shape).copy()
    prob = _Problem(mech, g0, g1)
    span = float(np.abs(g1 - g0).max())
    if span < 1e-12:
        raise OrigamiError("target drive equals the flat state: nothing to follow")
    t = start
    equal = bool(np.allclose(g0 - g1, span, rtol=0.0, atol=1e-12 * max(span, 1.0)))
    x0 = (
        np.asarray(mech.near_flat(span * start), dtype=float).ravel()
        if mech.near_flat is not None and equal  # its state is for equal driving angles
        else _seed(mech, span * start)
    )
    x, iters, ok, res = _newton(prob, x0, t, tol, 50)
    fold = fold_angles(cp, x.reshape(-1, 3))
    assigned = mech.mv != 0
    if not ok or np.any(np.sign(fold[assigned]) != mech.mv[assigned]):
        raise OrigamiError(
            "path following could not start on the requested branch "
            f"(Newton {'converged' if ok else 'failed'}, residual {res:.1e})"
        )
    ts, xs, rs, total = [t], [x], [res], iters
    h = step
    stop: Literal["target", "stalled"] = "target"
    while t < 1.0 and len(ts) < max_points:
        h = min(h, 1.0 - t)
        try:
            tangent = _solve(prob.J(x), -prob.dFdt())
        except np.linalg.LinAlgError:
            tangent = np.zeros_like(x)
        xn, it, ok, res = _newton(prob, x + h * tangent, t + h, tol, 8)
        total += it
        if ok:
            t, x = t + h, xn
            ts.append(t)
            xs.append(x)
            rs.append(res)
            if it <= 3:
                h = min(h * 1.6, max_step)
        else:
            h /= 2
            if h < min_step:
                stop = "stalled"
                break
    P = np.array(xs).reshape(len(xs), -1, 3)
    return Path(
        t=np.array(ts),
        drives=drive_angles(mech.drives, P),
        positions=P,
        fold=fold_angles(cp, P),
        residual=np.array(rs),
        stop_reason=stop if t < 1.0 else "target",
        newton_iterations=total,
    )
