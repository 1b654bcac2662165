"""Numerical path following on the constraint equations, independent of the closed forms.

Works on any generic :class:`~origami_sim.pattern.Mechanism` (vertices, triangular plates,
boundary conditions, driving angles, an M/V assignment that names the branch). The driving
angles are moved along a straight line from the flat state towards a target,

    g(t) = g_flat + t·(g_target - g_flat),   t in [0, 1],

and the configuration x(t) solves F(x, t) = [rigidity; boundary conditions; drive(x) - g(t)] = 0.

* Start: the flat sheet is a bifurcation point (all branches meet there and the Jacobian is
  rank deficient), so the path cannot start on it. The seed is the flat sheet lifted out of
  plane by a small height field whose linearised fold angles best match the requested M/V
  assignment (least squares), at a drive a little off flat; Gauss-Newton pulls it onto the
  constraint manifold and the signs of the resulting fold angles must match the assignment,
  else the start fails loudly.
* Then predictor-corrector: the tangent dx/dt = J⁻¹ ∂g/∂t predicts, Newton corrects to
  ``tol``; the step grows after easy corrections and halves after failed ones. The path ends
  at the target, or where the step falls below ``min_step``: a lock (the drive cannot go
  further) or a singular configuration (a vertex coincidence where branches cross).

The closed forms are not used anywhere here: the M/V assignment is the only input about the
branch.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from origami_sim.errors import OrigamiError
from origami_sim.kinematics.constraints import constraint_system, drive_gradients
from origami_sim.kinematics.geometry import drive_angles, fold_angles
from origami_sim.pattern import Mechanism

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
    def __init__(self, mech: Mechanism, g0: Array, g1: Array) -> None:
        self.mech = mech
        self.system = constraint_system(mech, couple=False)
        self.g0, self.g1 = g0, g1

    def F(self, x: Array, t: float) -> Array:
        g = drive_angles(self.mech.drives, x.reshape(-1, 3))
        return np.concatenate([self.system.residual(x), g - (self.g0 + t * (self.g1 - self.g0))])

    def J(self, x: Array) -> Array:
        return np.vstack([self.system.jacobian(x), drive_gradients(self.mech, x)])

    def dFdt(self) -> Array:
        out = np.zeros(self.system.n_equations + len(self.mech.drives))
        out[self.system.n_equations :] = -(self.g1 - self.g0)
        return out


def _solve(J: Array, r: Array) -> Array:
    if J.shape[0] == J.shape[1]:
        return np.asarray(np.linalg.solve(J, r), dtype=np.float64)
    return np.asarray(np.linalg.lstsq(J, r, rcond=None)[0], dtype=np.float64)


def _newton(
    prob: _Problem, x: Array, t: float, tol: float, max_iter: int
) -> tuple[Array, int, bool, float]:
    res = np.inf
    for it in range(1, max_iter + 1):
        F = prob.F(x, t)
        res = float(np.abs(F).max())
        if not np.isfinite(res):
            return x, it, False, res
        try:
            dx = _solve(prob.J(x), -F)
        except np.linalg.LinAlgError:
            return x, it, False, res
        x = x + dx
        if float(np.abs(dx).max()) < tol or res < tol:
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
    x, iters, ok, res = _newton(prob, _seed(mech, span * start), t, tol, 50)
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
