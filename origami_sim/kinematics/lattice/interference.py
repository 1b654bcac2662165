"""Plate-plate interference and the physical folding range.

Going down from the flat state (θ = π/3) a branch can end in two ways:

* **lock**: some rhombus can no longer close (its sides l, r end up more than one plate side
  apart, see forward.py): the drive cannot go further on this branch;
* **interference**: two plates that share no vertex intersect, two plates that share only a
  vertex intersect away from it, or two vertices coincide. The rigid kinematics does not see
  material, so this is where a physical model must stop;
* **crease limit**: a crease folds further than the plates' thickness allows
  (:func:`fold_limit`).

Thick plates, the crease limit and the plate-pair tests are the generic
:mod:`origami_sim.kinematics.contact` (any crease pattern uses them); this module applies them
to the lattice.

Events are located on a grid of ``step`` (default 0.25°) and refined by bisection (boolean
events) or golden-section search (distance minima) to ~1e-10 rad. An event that starts and ends
between two grid points is not seen: the grid is the resolution.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

import numpy as np
from numpy.typing import NDArray

from origami_sim.errors import OrigamiError
from origami_sim.kinematics.contact import (
    DEFAULT_FOLD_LIMIT,
    VertexPairs,
    triangles_intersect,
    vertex_pair_hits,
)
from origami_sim.kinematics.lattice.forward import forward
from origami_sim.patterns.trilattice import THETA_FLAT, lattice

Array = NDArray[np.float64]

#: Two vertices closer than this [plate sides] coincide.
COINCIDENCE_TOL = 1e-7
#: Default grid step for the scan [rad].
STEP = math.radians(0.25)
#: Bisection stops at this bracket width [rad].
REFINE_TOL = 1e-10


@cache
def _pairs(n: int) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Plate pairs that share no vertex, and vertex pairs not joined by a plate edge."""
    lat = lattice(n)
    P = lat.plates
    share = (P[:, None, :, None] == P[None, :, None, :]).any(axis=(2, 3))
    i, j = np.nonzero(np.triu(~share, 1))
    plate_pairs = np.stack([i, j], axis=1)
    V = len(lat.nodes)
    vi, vj = np.triu_indices(V, 1)
    return plate_pairs, np.stack([vi, vj], axis=1)


@cache
def _vertex_pairs(n: int) -> VertexPairs:
    return VertexPairs.of(lattice(n).crease_pattern)


def _plate_hits(n: int, X: Array, pairs: NDArray[np.intp] | None = None) -> NDArray[np.bool_]:
    """(m, P + K) which plate pairs intersect in X (m, V, 3): the P pairs that share no vertex
    (or ``pairs``), then (by default) the K pairs that share one vertex, away from it."""
    lat = lattice(n)
    pp = _pairs(n)[0] if pairs is None else pairs
    vp = _vertex_pairs(n) if pairs is None else VertexPairs(np.zeros((0, 2), np.intp), pp[:0])
    K = vp.pairs.shape[0]
    out = np.zeros((X.shape[0], pp.shape[0] + K), dtype=bool)
    T = X[:, lat.crease_pattern.faces]  # (m, F, 3, 3)
    if pp.size:
        cen = T.mean(axis=2)
        # Bounding spheres: circumradius 1/√3 (bottom plates) or 1 (30-30-120 plates).
        d = np.linalg.norm(cen[:, pp[:, 0]] - cen[:, pp[:, 1]], axis=-1)
        s, k = np.nonzero(d <= 2.0 + 1e-9)
        if s.size:
            out[s, k] = triangles_intersect(T[s, pp[k, 0]], T[s, pp[k, 1]])
    if K:
        out[:, pp.shape[0] :] = vertex_pair_hits(T, vp)
    return out


def _hit_names(n: int, hits: NDArray[np.bool_]) -> str:
    """Names of (up to three) intersecting plate pairs from one row of :func:`_plate_hits`."""
    names = lattice(n).crease_pattern.face_names
    allp = np.concatenate([_pairs(n)[0], _vertex_pairs(n).pairs])
    return ", ".join(f"{names[a]} x {names[b]}" for a, b in allp[hits][:3].tolist())


def _min_vertex_distance(n: int, X: Array) -> Array:
    """(m, P) distances of the vertex pairs not joined by a plate edge."""
    _, vp = _pairs(n)
    return np.linalg.norm(X[:, vp[:, 0]] - X[:, vp[:, 1]], axis=-1)


@dataclass(frozen=True)
class FoldingRange:
    """Where a pattern's branch ends going down from flat (symmetric drive).

    Attributes:
        n, pattern: the mechanism and pattern.
        lock: θ [rad] at which the branch locks, or None if it reaches θ = 0.
        interference: first θ [rad] of plate-plate intersection or vertex coincidence, or None.
        interference_kind: "plates" | "vertices" | None.
        detail: what met (plate or vertex names).
        fold_limit: the crease limit ρ_max [rad] the range was computed for (π: none).
        crease_limit: first θ [rad] at which some crease reaches ±fold_limit, or None.
        crease_limit_detail: which crease.
    """

    n: int
    pattern: int
    lock: float | None
    interference: float | None
    interference_kind: str | None
    detail: str | None
    fold_limit: float = math.pi
    crease_limit: float | None = None
    crease_limit_detail: str | None = None

    @property
    def end(self) -> float:
        """Lowest θ [rad] the physical fold reaches: the largest of lock, interference and
        crease limit."""
        return max(self.lock or 0.0, self.interference or 0.0, self.crease_limit or 0.0)

    @property
    def end_reason(self) -> str | None:
        """What ends the range: "lock", "plates", "vertices", "crease limit", or None."""
        events = [
            (self.lock, "lock"),
            (self.interference, self.interference_kind),
            (self.crease_limit, "crease limit"),
        ]
        hit = [(t, r) for t, r in events if t is not None]
        return max(hit, key=lambda e: e[0])[1] if hit else None

    @property
    def end_detail(self) -> str:
        """One line on what ends the range."""
        reason = self.end_reason
        if reason is None:
            return "reaches θ = 0"
        if reason == "lock":
            return "the branch locks"
        if reason == "crease limit":
            return (
                f"crease {self.crease_limit_detail} reaches ±{math.degrees(self.fold_limit):.2f}°"
            )
        return str(self.detail)


def _bisect(pred: Callable[[float], bool], hi_ok: float, lo_bad: float) -> float:
    """Largest θ in (lo_bad, hi_ok] at which ``pred`` turns True, to REFINE_TOL."""
    while hi_ok - lo_bad > REFINE_TOL:
        mid = 0.5 * (hi_ok + lo_bad)
        if pred(mid):
            lo_bad = mid
        else:
            hi_ok = mid
    return lo_bad


def folding_range(
    n: int,
    pattern: int,
    step: float = STEP,
    chunk: int = 24,
    fold_limit: float = DEFAULT_FOLD_LIMIT,
) -> FoldingRange:
    """Lock, first interference and crease limit of ``pattern``'s branch (symmetric drive).

    Args:
        n, pattern: the mechanism.
        step: scan grid [rad], > 0.
        chunk: grid points per vectorised batch.
        fold_limit: largest |fold angle| the plates allow [rad] (:func:`fold_limit`; π for
            zero-thickness plates). Cached per argument set.
    """
    if not (isinstance(step, (int, float)) and math.isfinite(step) and 0 < step <= 0.1):
        raise OrigamiError(f"step must be a grid step in (0, 0.1] rad, got {step!r}")
    if isinstance(chunk, bool) or not isinstance(chunk, int) or chunk < 1:
        raise OrigamiError(f"chunk must be a positive integer, got {chunk!r}")
    if not (isinstance(fold_limit, (int, float)) and 0 < fold_limit <= math.pi):
        raise OrigamiError(f"fold_limit must be in (0, π] rad, got {fold_limit!r}")
    return _folding_range(n, pattern, float(step), chunk, float(fold_limit))


@cache
def _folding_range(n: int, pattern: int, step: float, chunk: int, limit: float) -> FoldingRange:
    lat = lattice(n)
    grid = np.append(np.arange(THETA_FLAT, 0.0, -step), 0.0)
    st = forward(n, pattern, grid)
    # Lock: first grid point (θ > 0) where the branch is gone, refined on the existence flag.
    lock = None
    gone = np.nonzero(~st.exists[:-1])[0]
    stop = len(grid)
    if gone.size:
        k = int(gone[0])
        lock = _bisect(lambda t: not forward(n, pattern, t).exists[0], grid[k - 1], grid[k])
        stop = k
    X, g = st.positions[:stop], grid[:stop]

    def positions(t: float) -> Array:
        return forward(n, pattern, t).positions

    # Crease limit: first grid point where some |fold| exceeds the limit, refined.
    theta_c, detail_c = None, None
    if limit < math.pi:
        over = np.abs(st.fold[:stop]) > limit
        if over.any():
            k = int(np.argmax(over.any(axis=1)))

            def past(t: float) -> bool:
                return bool((np.abs(forward(n, pattern, t).fold) > limit).any())

            theta_c = float(g[0]) if k == 0 else _bisect(past, float(g[k - 1]), float(g[k]))
            c = int(np.argmax(np.abs(forward(n, pattern, theta_c).fold[0])))
            detail_c = lat.crease_pattern.crease_names[c]
    # Plates: scan in chunks from flat and stop at the first hit; refine on the pairs that hit.
    theta_p, detail_p = None, None
    for c0 in range(0, len(g), chunk):
        hits = _plate_hits(n, X[c0 : c0 + chunk])
        if hits.any():
            k = c0 + int(np.argmax(hits.any(axis=1)))
            # All pairs in the bisection: another pair may touch first inside the bracket.
            theta_p = (
                float(g[0])
                if k == 0
                else _bisect(lambda t: bool(_plate_hits(n, positions(t)).any()), g[k - 1], g[k])
            )
            detail_p = _hit_names(n, _plate_hits(n, positions(theta_p))[0])
            stop = k + 1
            break
    # Vertices: local minima of pair distances (above the plate hit) that refine to ~0.
    theta_v, detail_v = None, None
    D = _min_vertex_distance(n, X[: min(stop + 1, len(g))])
    if D.shape[0] >= 3:
        low = (D[1:-1] <= D[:-2]) & (D[1:-1] <= D[2:]) & (D[1:-1] < 0.1)
        _, vp = _pairs(n)
        vn = lat.vertex_names
        for k, p in sorted(zip(*np.nonzero(low), strict=True)):

            def dist(t: float, p: int = int(p)) -> float:
                return float(_min_vertex_distance(n, positions(t))[0, p])

            t_min, d_min = _golden(dist, float(g[k + 2]), float(g[k]))
            if d_min < COINCIDENCE_TOL and (theta_v is None or t_min > theta_v):
                theta_v, detail_v = t_min, f"{vn[vp[p, 0]]} meets {vn[vp[p, 1]]}"
            if theta_v is not None and g[k] < theta_v:
                break
        # The last grid point can be θ = 0 itself, where the gaps close and l = r meet.
        last = D[-1]
        if theta_v is None and g[-1] == 0.0 and (last < COINCIDENCE_TOL).any():
            p = int(np.argmax(last < COINCIDENCE_TOL))
            theta_v, detail_v = 0.0, f"{vn[vp[p, 0]]} meets {vn[vp[p, 1]]}"
    # A tie (to the refinement) is one event: two vertices meeting as their plates close onto
    # each other (F meets H as BJH and CFJ fold together); it is named by the vertices.
    if theta_p is not None and (theta_v is None or theta_p > theta_v + 10 * REFINE_TOL):
        inter, kind, detail = theta_p, "plates", detail_p
    elif theta_v is not None:
        inter, kind, detail = theta_v, "vertices", detail_v
    else:
        inter, kind, detail = None, None, None
    return FoldingRange(n, pattern, lock, inter, kind, detail, limit, theta_c, detail_c)


def _golden(
    fn: Callable[[float], float], a: float, b: float, tol: float = REFINE_TOL
) -> tuple[float, float]:
    """Minimise fn on [a, b] by golden-section search; returns (argmin, min)."""
    r = (math.sqrt(5) - 1) / 2
    c, d = b - r * (b - a), a + r * (b - a)
    fc, fd = fn(c), fn(d)
    while b - a > tol:
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - r * (b - a)
            fc = fn(c)
        else:
            a, c, fc = c, d, fd
            d = a + r * (b - a)
            fd = fn(d)
    t = 0.5 * (a + b)
    return t, float(fn(t))


def home_theta(end: float, home_fold: float) -> float:
    """The lattice's home drive [rad]: ``home_fold`` [rad] folded from flat, or a quarter of
    the folding range down to ``end`` [rad] where that is shorter (large n lock soon after
    flat)."""
    return THETA_FLAT - min(home_fold, 0.25 * (THETA_FLAT - end))
