"""Plate-plate interference and the physical folding range.

Going down from the flat state (θ = π/3) a branch can end in two ways:

* **lock**: some rhombus can no longer close (its sides l, r end up more than one plate side
  apart, see forward.py): the drive cannot go further on this branch;
* **interference**: two plates that share no vertex intersect, or two vertices coincide. The
  rigid kinematics does not see material, so this is where a physical model must stop.

Triangle-triangle intersection uses the separating-axis test with the 17 candidate axes of two
triangles (both normals, the 9 edge-edge cross products and the 6 in-plane edge normals, which
cover the coplanar case); touching counts as intersecting. Vertex coincidence is a point event
(two vertices pass through each other), so it is found as a local minimum of a vertex-vertex
distance that refines to below ``COINCIDENCE_TOL``.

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

from origami_sim.kinematics.forward import forward
from origami_sim.pattern import THETA_FLAT, lattice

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


def triangles_intersect(T1: Array, T2: Array, tol: float = 1e-12) -> NDArray[np.bool_]:
    """Whether triangles intersect (touching included), by the separating-axis test.

    Args:
        T1, T2: (..., 3, 3) triangles (three vertices each).
        tol: a gap larger than this along some axis separates them [plate sides].
    """
    e1 = np.roll(T1, -1, axis=-2) - T1
    e2 = np.roll(T2, -1, axis=-2) - T2
    n1 = np.cross(e1[..., 0, :], e1[..., 1, :])
    n2 = np.cross(e2[..., 0, :], e2[..., 1, :])
    axes = [n1[..., None, :], n2[..., None, :]]
    axes.append(np.cross(e1[..., :, None, :], e2[..., None, :, :]).reshape(*e1.shape[:-2], 9, 3))
    axes.append(np.cross(n1[..., None, :], e1))
    axes.append(np.cross(n2[..., None, :], e2))
    A = np.concatenate(axes, axis=-2)  # (..., 17, 3)
    norm = np.linalg.norm(A, axis=-1)
    ok = norm > 1e-12  # parallel edges give no axis
    A = A / np.where(ok, norm, 1.0)[..., None]
    p1 = np.einsum("...ak,...vk->...av", A, T1)
    p2 = np.einsum("...ak,...vk->...av", A, T2)
    sep = (p1.max(-1) < p2.min(-1) - tol) | (p2.max(-1) < p1.min(-1) - tol)
    return ~np.any(sep & ok, axis=-1)


def _plate_hits(n: int, X: Array, pairs: NDArray[np.intp] | None = None) -> NDArray[np.bool_]:
    """(m, P) which plate pairs (default: all that share no vertex) intersect in X (m, V, 3)."""
    lat = lattice(n)
    pp = _pairs(n)[0] if pairs is None else pairs
    out = np.zeros((X.shape[0], pp.shape[0]), dtype=bool)
    if pp.size == 0:
        return out
    T = X[:, lat.plates]  # (m, F, 3, 3)
    cen = T.mean(axis=2)
    # Bounding spheres: circumradius 1/√3 (bottom plates) or 1 (30-30-120 plates); 1 is safe.
    s, k = np.nonzero(np.linalg.norm(cen[:, pp[:, 0]] - cen[:, pp[:, 1]], axis=-1) <= 2.0 + 1e-9)
    if s.size:
        out[s, k] = triangles_intersect(T[s, pp[k, 0]], T[s, pp[k, 1]])
    return out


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
    """

    n: int
    pattern: int
    lock: float | None
    interference: float | None
    interference_kind: str | None
    detail: str | None

    @property
    def end(self) -> float:
        """Lowest θ [rad] the physical fold reaches: the larger of lock and interference."""
        return max(self.lock or 0.0, self.interference or 0.0)


def _bisect(pred: Callable[[float], bool], hi_ok: float, lo_bad: float) -> float:
    """Largest θ in (lo_bad, hi_ok] at which ``pred`` turns True, to REFINE_TOL."""
    while hi_ok - lo_bad > REFINE_TOL:
        mid = 0.5 * (hi_ok + lo_bad)
        if pred(mid):
            lo_bad = mid
        else:
            hi_ok = mid
    return lo_bad


def folding_range(n: int, pattern: int, step: float = STEP, chunk: int = 24) -> FoldingRange:
    """Lock and first interference of ``pattern``'s branch under the symmetric drive."""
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
            pp = _pairs(n)[0]
            now = _plate_hits(n, positions(theta_p))[0]
            names = lat.crease_pattern.face_names
            detail_p = ", ".join(f"{names[a]} x {names[b]}" for a, b in pp[now][:3].tolist())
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
    if theta_p is not None and (theta_v is None or theta_p >= theta_v):
        return FoldingRange(n, pattern, lock, theta_p, "plates", detail_p)
    if theta_v is not None:
        return FoldingRange(n, pattern, lock, theta_v, "vertices", detail_v)
    return FoldingRange(n, pattern, lock, None, None, None)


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
