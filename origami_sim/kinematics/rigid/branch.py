"""The branch of an assignment: the seed at a small finite fold (Levenberg-Marquardt in
sign-keeping variables), or from the file's folded state down a line or a curve towards
flat; :func:`find_branch`, else :class:`NotRigidlyFoldable`."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

from origami_sim.kinematics.rigid.closure import _loops, closure, closure_dense, closure_error
from origami_sim.kinematics.rigid.drive import (
    SEED_EPS,
    SEED_FLAT,
    SEED_SPAN,
    Seed,
    SheetDrive,
    _against,
    _pivots,
    _signs_ok,
)
from origami_sim.kinematics.rigid.mobility import DENSE_LIMIT, RANK_RTOL, null_space
from origami_sim.kinematics.rigid.newton import CLOSE_TOL, _Follower
from origami_sim.kinematics.rigid.structure import Array, NotRigidlyFoldable, RigidSheet
from origami_sim.kinematics.rigid.vertices import degree4_refusal, kawasaki_misses

#: Smallest relative shrink step of the curved descent (:func:`_descend_curved`).
CURVE_MIN_STEP = 1e-3
#: In the second-order seed, every assigned crease folds with its sign by at least this
#: fraction of the assigned creases' mean fold.
SECOND_ORDER_MARGIN = 0.01


def _lm(
    fun: Callable[[Array], tuple[Array, sp.csr_matrix]],
    x0: Array,
    done: Callable[[Array], bool],
    iters: int = 100,
) -> tuple[Array, float]:
    """Levenberg-Marquardt on a sparse least-squares problem fun(x) -> (res, J), until
    ``done(x)``."""
    x = x0.copy()
    r, J = fun(x)
    cost = float(r @ r)
    lam = 1e-3
    for _ in range(iters):
        if done(x):
            break
        JtJ = (J.T @ J).tocsc()
        g = J.T @ r
        diag = JtJ.diagonal()
        damp = sp.diags(lam * np.maximum(diag, 1e-12) + 1e-14)
        try:
            dx = spla.spsolve((JtJ + damp).tocsc(), -g, permc_spec="MMD_AT_PLUS_A")
        except RuntimeError:  # pragma: no cover - singular even damped
            lam *= 10
            continue
        if not np.isfinite(dx).all():
            lam *= 10
            continue
        xn = x + dx
        rn, Jn = fun(xn)
        cn = float(rn @ rn)
        if cn < cost:
            x, r, J, cost = xn, rn, Jn, cn
            lam = max(lam / 3, 1e-12)
        else:
            lam *= 4
            if lam > 1e12:
                break
    return x, cost


def _orthant_walk(rs: RigidSheet, eps: float, pin: int, w: Array, iters: int = 300) -> Array | None:
    """A folded state at scale ε with the assigned signs, by walking on the solution set.

    Start from the first-order motion nearest the signs, project it onto the closure
    conditions (Gauss-Newton, minimum-norm steps), then descend a penalty on wrong signs
    along the solution set's tangent (the null space of the Jacobian) and project back, until
    every assigned crease has its sign. Dense linear algebra: for sheets up to DENSE_LIMIT
    creases (1-DOF tessellations need no walk: their seed is isolated once scaled)."""
    C = rs.n_creases
    signed = rs.mv != 0
    m = np.where(signed, rs.mv, 0).astype(float)
    pin_row = np.zeros(C)
    pin_row[pin] = 1.0 / eps
    N0 = null_space(rs, np.zeros(C))
    d = N0 @ (N0.T @ np.where(signed, m, 0.0))
    if not np.abs(d).max() > 0 or abs(d[pin]) < 1e-9 * np.abs(d).max():
        return None
    target_pin = eps * (m[pin] if signed[pin] else np.sign(d[pin]))
    x = d * (target_pin / d[pin])

    def system(x: Array) -> tuple[Array, Array]:
        r, J = closure(rs, x)
        A = np.vstack([(sp.diags(w) @ J).toarray(), pin_row[None, :]])
        return np.concatenate([w * r, [(x[pin] - target_pin) / eps]]), A

    def project(x: Array) -> Array | None:
        for _ in range(30):
            res, A = system(x)
            if closure_error(rs, x) < CLOSE_TOL and abs(x[pin] - target_pin) < 1e-12:
                return x
            x = x - np.linalg.lstsq(A, res, rcond=None)[0]
            if not np.isfinite(x).all() or np.abs(x).max() > 10 * SEED_SPAN * eps:
                return None
        return x if closure_error(rs, x) < CLOSE_TOL else None

    got = project(x)
    if got is None:
        return None
    x = got
    margin = 2 * SEED_FLAT
    for _ in range(iters):
        if _signs_ok(rs, x, eps):
            return x
        peak = float(np.abs(x).max())
        short = np.where(signed, np.maximum(margin * peak - m * x, 0.0), 0.0)  # > 0: wrong
        _, A = system(x)
        # Only Vᵀ is needed: the full U of a tall A (rows >= columns) costs most of the SVD.
        _, sv, vt = np.linalg.svd(A, full_matrices=A.shape[0] < A.shape[1])
        rank = int((sv > RANK_RTOL * sv[0]).sum())
        T = vt[rank:].T  # tangent of the solution set (scale fixed by the pin)
        if T.shape[1] == 0:
            return None
        step = T @ (T.T @ (m * short))
        size = float(np.abs(step).max())
        if size < 1e-14:
            return None
        got = project(x + step * min(1.0, 0.2 * eps / size))
        if got is None:
            return None
        x = got
    return None


#: The second-order seed's closure to second order: |q| below this x max|t|².
SECOND_ORDER_TOL = 1e-6
#: ... tried up to this many first-order motions (SLSQP's dense steps cost the cube of it:
#: the n = 20 lattice's 228 take 16 s).
SECOND_ORDER_MAX_DIM = 300


def _normal_terms(rs: RigidSheet) -> tuple[NDArray[np.intp], ...]:
    """The second-order closure condition about each interior vertex's normal, as pair terms:
    vertex, creases i and j (i before j counter-clockwise) and the coefficient (ω_i × ω_j)_z / 2
    of ρ_i·ρ_j, ω the creases' flat directions. At flat the rows about the normal vanish to
    first order; their second-order part Σ_{i<j} ρ_i ρ_j (ω_i × ω_j)_z / 2 decides which first-
    order motions are motions (the product of the vertex's rotations, expanded)."""
    got = rs._cache.get("normal_terms")
    if isinstance(got, tuple):
        return got
    lc, al = rs.loop_crease, rs.loop_alpha
    vs, ci, cj, coef = [], [], [], []
    for v in range(lc.shape[0]):
        ks = np.nonzero(lc[v] >= 0)[0]
        ang = np.concatenate([[0.0], np.cumsum(al[v, ks])[:-1]])
        a, b = np.triu_indices(len(ks), 1)
        vs.append(np.full(len(a), v))
        ci.append(lc[v, ks[a]])
        cj.append(lc[v, ks[b]])
        coef.append(0.5 * np.sin(ang[b] - ang[a]))
    out = tuple(np.concatenate(x) if x else np.zeros(0) for x in (vs, ci, cj, coef))
    rs._cache["normal_terms"] = out
    return out  # type: ignore[return-value]


def _second_order_seed(rs: RigidSheet) -> Array | None:
    """A start for the seed from the flat state's second-order analysis: a first-order motion
    t = N₀·a (N₀ the null space at flat) that keeps every vertex closed to second order (the
    normal rows q(t), :func:`_normal_terms`) and folds every assigned crease with its sign,
    a direction (its scale is the caller's); None where there is none.

    The signs are linear in a: m_i·(N₀·a)_i >= SECOND_ORDER_MARGIN x their mean, with the
    mean fixed (Σ m_i·t_i = number of assigned creases), a polytope. A linear program finds a
    point deepest inside it; SLSQP then minimises |q(N₀·a)|² over it (quartic, with its
    gradient), never leaving the signs' orthant. (Least squares with the signs as penalties
    found the n = 7 lattice's patterns 9 and 14 from none of 64 starts; this finds them from
    one, and every n = 6 pattern.)"""
    from scipy.optimize import LinearConstraint, linprog, minimize

    C = rs.n_creases
    signed = rs.mv != 0
    N0 = null_space(rs, np.zeros(C))
    k = N0.shape[1]
    if k == 0 or k > SECOND_ORDER_MAX_DIM or not signed.any():
        return None
    S = (rs.mv.astype(float)[:, None] * N0)[signed]  # rows: m_i·t_i as functions of a
    count = S.shape[0]
    total = S.sum(axis=0)
    # Deepest point: max s with S·a >= s and Σ S·a = count (s <= 1 bounds it).
    lp = linprog(
        np.concatenate([np.zeros(k), [-1.0]]),
        A_ub=np.hstack([-S, np.ones((count, 1))]),
        b_ub=np.zeros(count),
        A_eq=np.concatenate([total, [0.0]])[None, :],
        b_eq=[float(count)],
        bounds=[(None, None)] * k + [(None, 1.0)],
    )
    if not lp.success or lp.x[-1] <= 0:
        return None  # no first-order motion folds every assigned crease with its sign
    v, ci, cj, coef = _normal_terms(rs)
    Vi = rs.loop_crease.shape[0]

    def f(a: Array) -> tuple[float, Array]:
        t = N0 @ a
        q = np.bincount(v, coef * t[ci] * t[cj], minlength=Vi)
        g = np.zeros(C)
        np.add.at(g, ci, 2 * q[v] * coef * t[cj])
        np.add.at(g, cj, 2 * q[v] * coef * t[ci])
        return float(q @ q), N0.T @ g

    cons = [
        LinearConstraint(S, SECOND_ORDER_MARGIN, np.inf),
        LinearConstraint(total[None, :], float(count), float(count)),
    ]
    sol = minimize(
        f, lp.x[:k], jac=True, method="SLSQP", constraints=cons,
        options={"maxiter": 1000, "ftol": 1e-24},
    )  # fmt: skip
    t = N0 @ sol.x
    q = np.bincount(v, coef * t[ci] * t[cj], minlength=Vi)
    if not np.abs(q).max(initial=0.0) < SECOND_ORDER_TOL * float(np.abs(t).max()) ** 2:
        return None
    if not (np.sign(t[signed]) == rs.mv[signed]).all():
        return None
    return t


def _seed_weights(rs: RigidSheet, eps: float) -> Array:
    """Row weights of the closure residual at fold scale ε: 1/ε in the plane, 1/ε² about
    the local normal (those rows are second order near flat), 1/ε for the base rows."""
    Vi = rs.loop_crease.shape[0]
    w = np.tile([1 / eps, 1 / eps, 1 / eps**2], Vi)
    return np.concatenate([w, np.full(3 * len(rs.base_plates), 1 / eps)])


def _seed_system(
    rs: RigidSheet, eps: float, pin: int, ray: tuple[NDArray[np.intp], Array] | None = None
) -> tuple[Callable[[Array], tuple[Array, Array]], Callable[[Array], tuple[Array, sp.csr_matrix]]]:
    """The seed's least-squares problem at scale ε (module docstring): ρ(u) with its
    derivative, and the weighted residual with its Jacobian in u, the scale set by ``pin``
    (u_pin = 0: |ρ_pin| = ε; an unassigned pin: ρ_pin = ε) and, with ``ray`` = (D, ρ*_D),
    ρ_D = ε·exp(λ)·ρ*_D/|ρ*_D| (λ = u[C])."""
    C = rs.n_creases
    signed = rs.mv != 0
    m = np.where(signed, rs.mv, 1).astype(float)
    w = _seed_weights(rs, eps)

    def rho_of(u: Array) -> tuple[Array, Array]:
        x = u[:C]
        ex = np.exp(np.clip(x, -50, 50))
        return np.where(signed, eps * m * ex, eps * x), np.where(signed, eps * m * ex, eps)

    dn = None if ray is None else ray[1] / np.linalg.norm(ray[1])

    def fun(u: Array) -> tuple[Array, sp.csr_matrix]:
        rho, drho = rho_of(u)
        r, J = closure(rs, rho)
        res = [w * r]
        blocks = [sp.diags(w) @ J @ sp.diags(drho)]
        # Scale: one crease (a sparse row: a dense one would fill the normal equations in).
        res.append(np.array([u[pin] - (0.0 if signed[pin] else 1.0)]))
        blocks.append(sp.csr_matrix(([1.0], ([0], [pin])), shape=(1, C)))
        if ray is None or dn is None:
            return np.concatenate(res), sp.vstack(blocks).tocsr()
        D = ray[0]
        # The ray's scale exp(λ), clipped as the creases' own are (a wild LM step must not
        # overflow).
        lam = math.exp(float(np.clip(u[C], -50, 50)))
        res.append((rho[D] - eps * lam * dn) / eps)
        blocks.append(sp.csr_matrix((drho[D] / eps, (np.arange(len(D)), D)), shape=(len(D), C)))
        J = sp.vstack(blocks).tocsr()
        col = np.zeros(J.shape[0])
        col[-len(D) :] = -lam * dn
        J = sp.hstack([J, sp.csr_matrix(col[:, None])]).tocsr()
        return np.concatenate(res), J

    return rho_of, fun


def _seed_variables(rs: RigidSheet, rho: Array, eps: float, like: Array) -> Array:
    """The seed system's variables u (:func:`_seed_system`) of fold angles ``rho``: assigned
    creases ρ = ε·m·exp(u), the others ρ = ε·u; the rest of ``like`` (the ray's scale) kept."""
    u = like.copy()
    signed = rs.mv != 0
    u[: rs.n_creases] = np.where(signed, np.log(np.maximum(np.abs(rho), 1e-300) / eps), rho / eps)
    return u


def _known_fold(rs: RigidSheet) -> Array | None:
    """The file's own folded state, if it gives one: its target fold angles, when every
    assigned crease has one of its sign (unassigned creases without one start flat)."""
    signed = rs.mv != 0
    tgt = rs.target
    if not np.isfinite(tgt[signed]).all() or not (np.sign(tgt[signed]) == rs.mv[signed]).all():
        return None
    return np.where(np.isfinite(tgt), tgt, 0.0)


@dataclass(frozen=True)
class Descent:
    """What :func:`_descend` found going from a folded state towards flat.

    Attributes:
        seed: (C,) the seed reached, or None.
        why: why not, a phrase (None with a seed, or where the folded state does not close).
        closes: whether the folded state closes (exactly, once its followers are solved).
        curve: (K, C) the states from the seed to the folded state, where the seed was
            reached along a curve rather than down the drive's line (else None).
    """

    seed: Array | None
    why: str | None
    closes: bool
    curve: Array | None = None


def _descend(
    rs: RigidSheet,
    known: Array,
    eps: float,
    ray: tuple[NDArray[np.intp], Array] | None = None,
    max_points: int = 400,
) -> Descent:
    """A seed reached from a folded state: down the drive's straight line towards flat.

    The driving creases D (the ray's, else DOF pivot creases of the null space at ``known``,
    preferring creases with targets) are held at t·ρ*_D (ρ*_D: the ray's directions, else
    ``known``'s own) while the others close the vertices (the path follower's Gauss-Newton);
    t falls from ``known``'s own value on the line until the state is a seed
    (:func:`_signs_ok` at scale ε). Every state on the way is exact, so the seed is on the
    branch that ``known`` is on, and on the drive's line. No seed where ``known`` does not
    close with D held, or where the line locks or a crease crosses flat before the seed's
    scale (then the file's assignment is its folded state's, not that of the way there).

    This is what makes large sheets with a folded state in their file tractable: near flat
    their branch mixes fold angles of order δ and √δ (the n = 15 lattice: 315 creases, 14
    DOF), and no local solve from flat finds it there.
    """
    if ray is not None:
        D, dirs = ray
    else:
        N = null_space(rs, known)
        if N.shape[1] == 0:
            return Descent(None, None, False)
        D = np.array(sorted(_pivots(N, np.isfinite(rs.target))), dtype=np.intp)
        dirs = known[D]
    if not np.abs(dirs).max(initial=0.0) > 0:
        return Descent(None, None, False)
    fol = _Follower(rs, SheetDrive(D, dirs, "file"))
    t = float(dirs @ known[D]) / float(dirs @ dirs)
    x = fol.solve(known, t * dirs, iters=20) if t > 0 else None
    if x is None:
        return Descent(None, None, False)
    h = 0.05 * t
    for _ in range(max_points):
        if _signs_ok(rs, x, eps):
            return Descent(x, None, True)
        if np.abs(x).max() <= eps:
            return _or_curved(rs, known, eps, ray, "it reaches flat with a crease left flat")
        wrong = _against(rs, x)
        if wrong.size:
            c = int(wrong[0])
            why = (
                f"{wrong.size} crease(s) cross flat on the way, first {rs.names[c]} "
                f"({'M' if rs.mv[c] < 0 else 'V'}) at {100 * t:.0f}% of the drive"
            )
            return _or_curved(rs, known, eps, ray, why)
        got = fol.tangent(x)
        if got is None:
            return _or_curved(rs, known, eps, ray, "the drive locks on the way")
        tn = max(t - h, 0.5 * t)
        y = fol.solve(x + (tn - t) * got[0], tn * dirs)
        if y is None:
            h /= 2
            if h < 1e-9 * t:
                return _or_curved(rs, known, eps, ray, "the drive locks on the way")
            continue
        t, x = tn, y
        h *= 1.5
    return _or_curved(rs, known, eps, ray, "it does not reach flat")


def _or_curved(
    rs: RigidSheet,
    known: Array,
    eps: float,
    ray: tuple[NDArray[np.intp], Array] | None,
    why: str,
) -> Descent:
    """Where the drive's straight line from the folded state does not reach a seed (``why``):
    a seed along a curve instead (:func:`_descend_curved`; not where the seed must lie on a
    given ray)."""
    curve = _descend_curved(rs, known, eps) if ray is None else None
    if curve is None:
        return Descent(None, why, True)
    return Descent(curve[0], None, True, curve)


def _retract(rs: RigidSheet, x: Array, iters: int = 30) -> Array | None:
    """The closed state nearest ``x`` (Gauss-Newton, minimum-norm steps, dense), or None."""
    for _ in range(iters):
        if closure_error(rs, x) < CLOSE_TOL:
            return x
        r, J = closure_dense(rs, x)
        x = x - np.linalg.lstsq(J, r, rcond=None)[0]
        if not np.isfinite(x).all():
            return None
    return x if closure_error(rs, x) < CLOSE_TOL else None


def _descend_curved(
    rs: RigidSheet, known: Array, eps: float, max_points: int = 400
) -> Array | None:
    """(K, C) exact states from a seed to a folded state: the seed reached from ``known``
    along a curve on the solution set towards flat, or None.

    Where the drive's straight line from ``known`` makes a crease cross flat, the sheet (of
    more than one DOF) may still fold there with every sign, along a curve: each step shrinks
    every crease by the same fraction h, as nearly as the solution set's tangent allows in
    the relative metric (least squares on Δρ_i/|ρ_i|, so a crease near flat is held to its
    share), then closes the vertices again (Gauss-Newton, minimum-norm). A step that would
    flip a sign or more than halve a crease is halved (down to CURVE_MIN_STEP). Every state
    on the way is exact and keeps every sign, so the seed reached is connected to ``known``
    by a rigid motion with the file's assignment. Dense linear algebra: for sheets of up to
    DENSE_LIMIT creases.
    (Measured: the n = 7 lattice read back as FOLD, patterns 13, 18, 45 and 50, whose straight
    descents cross flat at 34-59% of the drive, reach a seed in 11-16 steps.)"""
    if rs.n_creases > DENSE_LIMIT:
        return None
    signed = rs.mv != 0
    x = _retract(rs, known)
    if x is None or _against(rs, x).size:
        return None
    h = 0.05
    states = [x]
    T: Array | None = None  # the tangent at x, computed once per state
    for _ in range(max_points):
        if _signs_ok(rs, x, eps):
            return np.array(states[::-1])
        if T is None:
            T = null_space(rs, x)  # dense here (C <= DENSE_LIMIT); remembered for the drive
            if T.shape[1] == 0:
                return None
        peak = float(np.abs(x).max())
        # Relative metric for the assigned creases (never below 1e-6 of the peak), absolute
        # (on the peak's scale) for unassigned ones, which may pass through flat.
        scale = np.where(signed, np.maximum(np.abs(x), 1e-6 * peak), peak)
        a = np.linalg.lstsq(T / scale[:, None], -h * x / scale, rcond=None)[0]
        y = _retract(rs, x + T @ a)
        if y is None or _against(rs, y).size or (np.abs(y[signed]) < 0.5 * np.abs(x[signed])).any():
            h /= 2
            # Steps of 0.1 % mean a crease is pressed against flat: the curve is stuck at
            # the signs' boundary (every descent that succeeded on the n = 6 and 7 lattices'
            # exports kept h >= 0.019; the stuck ones crept at 1e-5 for 400 steps).
            if h < CURVE_MIN_STEP:
                return None
            continue
        x, T = y, None
        states.append(x)
        h = min(0.3, 1.5 * h)
    return None


def _refusal(rs: RigidSheet, rho: Array, descent: Descent | None) -> NotRigidlyFoldable:
    """Why no seed was found, from the best failed attempt ``rho``: the assigned crease it
    kept flat, else the vertex it could not close; and, where the file's folded state is rigid
    but its way back to flat is not, why."""
    signed = rs.mv != 0
    small = np.nonzero(signed & (np.abs(rho) <= SEED_FLAT * np.abs(rho).max()))[0]
    if small.size:
        c = int(small[np.argmin(np.abs(rho[small]))])
        why = (
            f"closing every vertex would keep crease {rs.names[c]} "
            f"({'M' if rs.mv[c] < 0 else 'V'}) flat"
        )
    else:
        R, _ = _loops(rs, rho)
        v = int(np.argmax(np.linalg.norm(R - np.eye(3), axis=(1, 2))))
        why = f"vertex {int(rs.interior[v])} cannot close with its creases' signs"
        miss = kawasaki_misses(rs)
        if miss.size:
            # Say so: such a sheet is most likely a rigidly foldable design drawn to a few
            # digits, and the user's remedy is the drawing's precision or panels that bend.
            why += (
                f"; {miss.size} of the sheet's degree-4 vertices miss flat-foldability (Kawasaki: "
                f"α1 + α3 = 180°) by up to {math.degrees(float(miss.max())):.2g}°, as a "
                "drawing rounded to a few digits does: exact coordinates may fold rigidly, "
                "and --panels auto folds it as drawn with panels that bend"
            )
    if descent is not None and descent.closes and descent.why is not None:
        # The file's folded state is rigid: the assignment is its signs, not the motion's.
        why += (
            f"; the pattern's folded state (its target fold angles, a FOLD file's "
            f"edges_foldAngle) is rigid, but followed back "
            f"towards flat along the drive {descent.why}: the M/V assignment describes the "
            "folded state, not the motion to it"
        )
    return NotRigidlyFoldable(
        f"not rigidly foldable with this M/V assignment: no rigid motion out of the flat "
        f"state folds every M and V crease with its sign ({why})"
    )


class _Attempts:
    """Levenberg-Marquardt tries at a seed from starts in the seed's variables, scaled on
    crease ``pin``; the best failures kept for the refusal's reason."""

    def __init__(
        self, rs: RigidSheet, eps: float, pin: int, ray: tuple[NDArray[np.intp], Array] | None
    ) -> None:
        self.rs, self.eps, self.pin, self.ray = rs, eps, pin, ray
        self.signed = rs.mv != 0
        self.best: list[tuple[float, Array]] = []

    def __call__(self, u0: Array, iters: int = 100) -> Seed | None:
        rs, C = self.rs, self.rs.n_creases
        u0 = u0.copy()
        u0[self.pin] = 0.0 if self.signed[self.pin] else 1.0
        if self.ray is not None:
            u0[C] = 0.0
        rho_of, fun = _seed_system(rs, self.eps, self.pin, self.ray)
        u, _cost = _lm(fun, u0, lambda u: closure_error(rs, rho_of(u)[0]) < CLOSE_TOL, iters)
        rho, _ = rho_of(u)
        err = closure_error(rs, rho)
        ok = _signs_ok(rs, rho, self.eps)
        if err < CLOSE_TOL and ok:
            return Seed(rho, err)
        self.best.append((err + (0.0 if ok else 1.0), rho))
        return None


def find_branch(
    rs: RigidSheet,
    ray: tuple[NDArray[np.intp], Array] | None = None,
    eps: float = SEED_EPS,
    tries: int = 12,
    start: Array | None = None,
) -> Seed:
    """A folded state near flat on the branch of the assignment (module docstring).

    ``ray`` = (creases D, directions ρ*_D): also require ρ_D ∝ ρ*_D (a positive multiple), so
    that the drive's straight line from flat passes through the seed.

    Raises:
        NotRigidlyFoldable: no such state (naming the crease or vertex that prevents it).
    """
    # First the vertices alone: a degree-4 vertex that cannot fold with its signs decides at
    # once (exact, rs-wide; the search below, refusing, has tried every start: minutes).
    refused = degree4_refusal(rs)
    if refused is not None:
        raise refused
    C = rs.n_creases
    signed = rs.mv != 0
    # The scale is set on one crease (a sparse row: a dense one would fill the normal
    # equations in). First the crease nearest the sheet's centre (assigned ones first) and the
    # plain start u = 0: enough for 1-DOF tessellations, whose seed is isolated once scaled.
    mid = rs.vertices3[rs.crease_ends].mean(axis=1)
    dist = np.linalg.norm(mid - rs.vertices3.mean(axis=0), axis=1) + np.where(signed, 0, 1e9)
    attempt = _Attempts(rs, eps, int(np.argmin(dist)), ray)
    plain = np.zeros(C + (1 if ray is not None else 0))
    plain[:C] = np.where(signed, 0.0, 1.0)
    if start is not None and _signs_ok(rs, start, SEED_SPAN * eps):
        err = closure_error(rs, start)
        if ray is None and err < CLOSE_TOL:
            return Seed(np.array(start, dtype=float), err)  # a state of the branch already
        # A seed found before (without the ray): its magnitudes are a good start.
        pin = attempt.pin
        scale = float(np.abs(start[pin])) if signed[pin] and start[pin] != 0 else 1.0
        got = attempt(_seed_variables(rs, start * (eps / scale), eps, plain))
        if got is not None:
            return got
    got = attempt(plain, iters=60)
    if got is not None:
        return got
    # Then from the file's own folded state, if it closes: down the drive's line to flat.
    known = _known_fold(rs)
    descent = _descend(rs, known, eps, ray) if known is not None else None
    if descent is not None and descent.seed is not None:
        return Seed(descent.seed, closure_error(rs, descent.seed), descent.curve)
    got = _from_flat_analysis(rs, eps, ray, plain, attempt) if C <= DENSE_LIMIT else None
    if got is not None:
        return got
    rng = np.random.default_rng(0)
    for _ in range(tries):
        got = attempt(rng.normal(0.0, 1.0, len(plain)))
        if got is not None:
            return got
    raise _refusal(rs, min(attempt.best, key=lambda b: b[0])[1], descent)


def _from_flat_analysis(
    rs: RigidSheet,
    eps: float,
    ray: tuple[NDArray[np.intp], Array] | None,
    plain: Array,
    attempt: _Attempts,
) -> Seed | None:
    """The seed searches that need dense linear algebra (sheets of up to DENSE_LIMIT
    creases): from the flat state's second-order analysis; then the fastest crease of the
    first-order motion nearest the signs as the scale (so no other crease leaves the seed's
    scale), with a walk on the solution set into the signs' orthant
    (:func:`_orthant_walk`)."""
    C = rs.n_creases
    signed = rs.mv != 0
    if ray is None:
        guess = _second_order_seed(rs)
        if guess is not None:
            attempt.pin = int(np.argmax(np.abs(guess)))  # the scale on its largest crease
            got = attempt(_seed_variables(rs, guess * (eps / abs(guess[attempt.pin])), eps, plain))
            if got is not None:
                return got
    if not signed.any():
        return None
    N0 = null_space(rs, np.zeros(C))
    d = N0 @ (N0.T @ np.where(signed, rs.mv, 0).astype(float))
    if np.abs(d).max() <= 0:
        return None
    pin = attempt.pin = int(np.argmax(np.where(signed, np.abs(d), -1.0)))
    if ray is None:
        walked = _orthant_walk(rs, eps, pin, _seed_weights(rs, eps))
        if walked is not None:
            return Seed(walked, closure_error(rs, walked))
    d = d / abs(d[pin])
    mag = np.maximum(np.abs(d), 1e-3)
    m = np.where(signed, rs.mv, 1).astype(float)
    u0 = plain.copy()
    u0[:C] = np.where(signed, np.where(d * m > 0, np.log(mag), np.log(1e-2)), d)
    return attempt(u0)
