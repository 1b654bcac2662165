"""Measured against analytic: fold-angle errors of a simulated (or any measured) fold.

Two measures, both in radians:

* **error at the measured drive**: closed-form fold angles at the pivot gaps actually reached,
  minus the measured ones (wrapped to (-π, π]). This is the cross-check the tests gate on. It
  is only as well conditioned as the map from gaps to fold angles: near the flat state of a
  large lattice that map amplifies a gap error by 1e3..1e5 (n = 10..20; measured in
  tests/test_compare.py), so a 1e-7 rad gap mismatch from the soft loops shows as degrees.
* **distance to the branch**: the smallest fold-angle error over all gaps near the measured
  ones (Gauss-Newton on the gaps), i.e. how far the measured state is from any state of the
  branch. It stays small where the first one is ill conditioned, and grows when the mechanism
  really leaves its branch.
* **error within the measurement's uncertainty** (:func:`error_within_uncertainty`, what the
  simulation's cross-check reports): the first, except where the closed form at gaps no
  farther from the measured ones than the measurement's own inconsistency fits better. The
  gaps are read from plate edges whose endpoints disagree between plates by up to the loop
  gap (one plate side long: an angle uncertain by up to twice that), so closed forms within
  that box are as much "at the measured drive" as the one at its centre. Where the map is
  well conditioned this changes nothing; near flat on a large lattice it separates the
  physics' error (3e-4°, n = 9..12 without gravity) from the drive's conditioning (0.2..1° at
  the box's centre). The shift used is reported, so is the error at the centre.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from origami_sim.angles import wrap
from origami_sim.kinematics.lattice.forward import forward
from origami_sim.patterns.trilattice import lattice

Array = NDArray[np.float64]


def error_at_gaps(n: int, pattern: int, gaps: Array, fold: Array) -> tuple[Array, Array]:
    """Closed-form fold angles at ``gaps`` (k, P) and the wrapped error (k, C) [rad].

    Rows where the branch does not exist at those gaps are NaN.
    """
    st = forward(n, pattern, gaps, "free")
    return st.fold, wrap(fold - st.fold)


def branch_distances(n: int, gaps: Array, fold: Array) -> Array:
    """How far m measured states are from every folding pattern's branch, at the measured
    gaps: (m, 2^(n-1)) max over creases of the wrapped fold-angle error [rad] (inf where a
    branch has no state at those gaps). Which branch a sheet left flat on is the argmin; near
    flat every branch is close (they all meet there), so read it with a depth.

    Args: gaps (m, n-1) [rad], fold (m, C) [rad] in the lattice's crease order.
    """
    lat = lattice(n)
    K, m = 1 << (n - 1), gaps.shape[0]
    tents = np.stack([lat.tents(p) for p in range(K)])  # (K, R)
    # One closed-form call for all K branches at all m states: rows p·m + i.
    st = forward(n, 0, np.tile(gaps, (K, 1)), "free", tents=np.repeat(tents, m, axis=0))
    err = np.abs(wrap(np.tile(fold, (K, 1)) - st.fold)).max(axis=1)
    out = np.where(np.isfinite(err), err, np.inf)
    return out.reshape(K, m).T


def fit_gaps(
    n: int,
    pattern: int,
    gaps: Array,
    fold: Array,
    iterations: int = 4,
    h: float = 1e-7,
    enough: float = 0.0,
) -> tuple[Array, float]:
    """The gaps (P,) near ``gaps`` whose closed form fits the measured fold (C,) best
    (Gauss-Newton from ``gaps``), and that fit's max |error| [rad]; (gaps, inf) where the
    branch has no state at the measured gaps. With ``enough`` > 0 it stops at the first fit
    within it (for a yes/no question: "within ``enough`` of the branch?" gets the same answer
    as from the full fit, whose error is never larger; each iteration is P + 1 closed-form
    evaluations, ~10 ms at n = 20)."""
    g = np.array(gaps, dtype=float)
    P = g.size
    best, best_g = np.inf, g.copy()
    if enough > 0:
        # The yes/no question is most often settled at the measured gaps themselves: ask
        # there alone first (one closed-form state, not the P + 1 of an iteration: at
        # n = 20, 3.4 ms against 14 ms).
        st = forward(n, pattern, g[None, :], "free")
        if not st.exists[0]:
            return best_g, float(best)
        e = float(np.abs(wrap(fold - st.fold[0])).max())
        if e <= enough:
            return best_g, e
    for _ in range(iterations):
        probes = np.vstack([g, g + h * np.eye(P)])
        st = forward(n, pattern, probes, "free")
        if not st.exists[0]:
            return best_g, float(best)
        r = wrap(fold - st.fold[0])
        e = float(np.abs(r).max())
        if e < best:
            best, best_g = e, g.copy()
        if best <= enough or not st.exists.all():  # (a probe past the branch's edge: no step)
            return best_g, float(best)
        J = (st.fold[1:] - st.fold[0]).T / h  # (C, P)
        step = np.linalg.lstsq(J, r, rcond=None)[0]
        g = g + step
        if float(np.abs(step).max()) < 1e-13:
            break
    st = forward(n, pattern, g, "free")
    if st.exists[0]:
        e = float(np.abs(wrap(fold - st.fold[0])).max())
        if e < best:
            best, best_g = e, g
    return best_g, float(best)


def fit_gaps_many(
    n: int, pattern: int, gaps: Array, fold: Array, iterations: int = 4, h: float = 1e-7
) -> tuple[Array, Array]:
    """:func:`fit_gaps` of k samples at once: gaps (k, P) and measured fold (k, C) [rad] ->
    the best-fitting gaps (k, P) and their fit's max |error| (k,) [rad] (inf where the branch
    has no state at the measured gaps). Every Gauss-Newton iteration is one closed-form call
    for all the samples still moving (k (P + 1) rows), and each step a least-squares solve
    (a pseudo-inverse, as lstsq's default cut-off): 818 samples of an n = 10 run in 0.4 s,
    where one call per sample took 5.4 s."""
    g = np.array(gaps, dtype=float)
    fold = np.asarray(fold, dtype=float)
    k, P = g.shape
    C = fold.shape[1]
    best, best_g = np.full(k, np.inf), g.copy()
    active = np.ones(k, dtype=bool)
    offsets = np.vstack([np.zeros(P), h * np.eye(P)])  # (P + 1, P)
    for _ in range(iterations):
        idx = np.nonzero(active)[0]
        if not idx.size:
            break
        st = forward(n, pattern, (g[idx, None, :] + offsets).reshape(-1, P), "free")
        exists = st.exists.reshape(len(idx), P + 1)
        F = st.fold.reshape(len(idx), P + 1, C)
        r = wrap(fold[idx] - F[:, 0])
        e = np.where(exists[:, 0], np.abs(r).max(axis=1, initial=0.0), np.inf)
        better = e < best[idx]
        best[idx[better]], best_g[idx[better]] = e[better], g[idx[better]]
        # As fit_gaps: no state at the gaps, or a probe past the branch's edge: no step.
        moving = exists.all(axis=1)
        step = np.zeros((len(idx), P))
        if moving.any():
            J = np.swapaxes(F[moving, 1:] - F[moving, :1], 1, 2) / h  # (m, C, P)
            pinv = np.linalg.pinv(J, rcond=np.finfo(float).eps * max(C, P))
            step[moving] = np.einsum("mpc,mc->mp", pinv, r[moving])
        g[idx[moving]] += step[moving]
        still = moving & (np.abs(step).max(axis=1, initial=0.0) >= 1e-13)
        active[idx[~still]] = False
    st = forward(n, pattern, g, "free")
    e = np.where(st.exists, np.abs(wrap(fold - st.fold)).max(axis=1, initial=0.0), np.inf)
    better = e < best
    best[better], best_g[better] = e[better], g[better]
    return best_g, best


def distance_to_branch(
    n: int, pattern: int, gaps: Array, fold: Array, enough: float = 0.0
) -> float:
    """Max |fold - closed form| [rad] after fitting the gaps (P,) to the measured fold (C,)
    (the first fit within ``enough``, where that is all the caller asks: see fit_gaps)."""
    return fit_gaps(n, pattern, gaps, fold, enough=enough)[1]


#: A gap is an angle between two plate edges one plate side long whose ends are known to the
#: loop gap: its uncertainty, in loop gaps [rad per plate side].
GAP_UNCERTAINTY = 2.0


def error_within_uncertainty(
    n: int, pattern: int, gaps: Array, fold: Array, loop: Array, refit_above: float
) -> tuple[Array, Array, Array, Array]:
    """Closed-form fold angles (k, C), the wrapped error (k, C), the gap shift used (k,) and
    the largest |error| at the measured gaps themselves (k,; inf where the branch has no state
    there) [rad]: at the measured gaps (k, P), except in the samples whose error there exceeds
    ``refit_above`` [rad] (or that have no state there), where the best-fitting gaps no
    farther than GAP_UNCERTAINTY x the sample's loop gap (k,) [plate sides] from the measured
    ones are used if they fit better (module docstring)."""
    analytic, err = error_at_gaps(n, pattern, gaps, fold)
    shift = np.zeros(len(gaps))
    worst = np.where(np.isfinite(err).all(axis=1), np.abs(err).max(axis=1, initial=0.0), np.inf)
    for i in np.nonzero(worst > refit_above)[0].tolist():
        g, e = fit_gaps(n, pattern, gaps[i], fold[i])
        d = float(np.abs(g - gaps[i]).max(initial=0.0))
        if e < worst[i] and d <= GAP_UNCERTAINTY * float(loop[i]):
            st = forward(n, pattern, g, "free")
            analytic[i] = st.fold[0]
            err[i] = wrap(fold[i] - st.fold[0])
            shift[i] = d
    return analytic, err, shift, worst
