"""Closed-form forward kinematics of the n²-plate mechanism, vectorised over drive values.

The construction is explicit, row by row:

1. The bottom plates stay in z = 0. With pivot gaps g_k (π/3 flat), consecutive bottom plates
   turn by δ_k = π/3 - g_k relative to each other about their shared pivot; the middle plate
   (odd n) or the middle pivot (even n, each neighbour turning by ∓δ/2) is held, so the
   symmetric drive keeps the mirror symmetry x -> -x.
2. Each rhombus (bottom b, left l, right r, top t) has |bl| = |br| = 1 and needs |tl| = |tr| = 1,
   |bt| = √3. With w = |lr|/2 and M the midpoint of lr, b and t both lie at distance
   e = √(1 - w²) from M in the plane bisecting lr; the law of cosines gives the angle ψ between
   (M - b) and (t - M): cos ψ = 3/(2e²) - 1. So

       t = M + e·(cos ψ·û + s·sin ψ·n̂),    û = (M - b)/e,  n̂ = unit((r - b) × (l - b)),

   with s = +1 for a mountain diagonal and s = -1 for a valley; n̂ is the +z side of the
   triangle (b, r, l) as it was in the flat sheet. It can only flip where that triangle
   degenerates, which for |bl| = |br| = 1 and |lr| <= 1 means l and r coincide: a vertex
   coincidence, the singular point where branches cross and the physical fold ends anyway
   (interference.py). Below such a point this construction stays on the branch whose n̂ follows
   the triangle, which is not the analytic continuation (the numerical path follower goes
   through on the analytic one). A real solution needs cos ψ <= 1, i.e. |lr| <= 1: where it
   fails the branch does not exist (the mechanism has locked) and the state is flagged.

Row r+2's nodes are the tops of row r's rhombi, so one pass bottom-up places every node.
Every plate edge keeps its length to rounding (checked in tests to 1e-12).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from origami_sim.errors import OrigamiError
from origami_sim.kinematics.geometry import cross0, dihedral_angles, dot0, fold_angles_soa
from origami_sim.patterns.trilattice import THETA_FLAT, Drive, Lattice, check_drive, lattice

Array = NDArray[np.float64]

#: sin²ψ below -EXIST_TOL counts as "no real solution" (a locked branch); above it the
#: rounding at the flat state (sin²ψ = 0 exactly in theory) is clamped to 0.
EXIST_TOL = 1e-12
#: Drive values per chunk in :func:`forward`.
CHUNK = 4096


@dataclass(frozen=True)
class State:
    """Folded states for m drive values.

    Attributes:
        gaps: (m, n-1) pivot gap angles [rad].
        positions: (m, V, 3) vertex positions [plate sides]; NaN where the branch does not exist.
        exists: (m,) whether the branch exists at that drive value.
        margin: (m,) min over rhombi of sin²ψ: > 0 folded, 0 flat or at a lock, < 0 no branch.
        fold: (m, C) signed fold angles [rad] (FOLD convention: valley > 0).
        dihedral: (m, C) interior dihedral angles [rad], π flat.
    """

    gaps: Array
    positions: Array
    exists: NDArray[np.bool_]
    margin: Array
    fold: Array
    dihedral: Array


def gaps_for(n: int, theta: ArrayLike, drive: Drive = "symmetric") -> Array:
    """(m, n-1) pivot gaps: θ at every pivot (symmetric) or the given per-pivot gaps (free).

    Args:
        theta: symmetric: (m,) or scalar drive angle [rad]; free: (m, n-1) or (n-1,) gaps [rad].
    """
    lat = lattice(n)
    npiv = lat.n - 1
    if check_drive(drive) == "symmetric":
        t = np.atleast_1d(np.asarray(theta, dtype=float))
        if t.ndim != 1:
            raise OrigamiError("symmetric drive takes a scalar or 1-D array of θ values")
        return np.repeat(t[:, None], npiv, axis=1)
    g = np.asarray(theta, dtype=float)
    if g.ndim == 1:
        g = g[None, :]
    if g.ndim != 2 or g.shape[1] != npiv:
        raise OrigamiError(
            f"free drive takes {npiv} pivot gap(s) for n = {n} (one per pivot), "
            f"got shape {np.shape(theta)}"
        )
    return g


def bottom_rotations(lat: Lattice, gaps: Array) -> Array:
    """(m, n) in-plane rotation ρ_k of each bottom plate [rad]."""
    n, m = lat.n, gaps.shape[0]
    delta = THETA_FLAT - gaps  # (m, n-1): δ at pivot k+1 between plates k and k+1
    rho = np.zeros((m, n))
    if n % 2:
        c = (n - 1) // 2
        for k in range(c + 1, n):
            rho[:, k] = rho[:, k - 1] + delta[:, k - 1]
        for k in range(c - 1, -1, -1):
            rho[:, k] = rho[:, k + 1] - delta[:, k]
    else:
        c = n // 2  # pivot c sits between plates c-1 and c
        rho[:, c] = delta[:, c - 1] / 2
        rho[:, c - 1] = -delta[:, c - 1] / 2
        for k in range(c + 1, n):
            rho[:, k] = rho[:, k - 1] + delta[:, k - 1]
        for k in range(c - 2, -1, -1):
            rho[:, k] = rho[:, k + 1] - delta[:, k]
    return rho


def place_vertices_soa(lat: Lattice, gaps: Array, tents: NDArray[np.int8]) -> tuple[Array, Array]:
    """Vertex positions for pivot gaps and per-rhombus diagonal assignments, (V, 3, m) layout.

    Args:
        lat: the lattice.
        gaps: (m, n-1) pivot gaps [rad].
        tents: (R,) or (m, R) diagonal assignment per rhombus, -1 mountain / +1 valley.

    Returns:
        positions (V, 3, m) [plate sides] (clamped, not NaN, where the branch fails) and
        margin (R, m) sin²ψ per rhombus (< 0 where the rhombus cannot close).
    """
    n, m = lat.n, gaps.shape[0]
    X = np.zeros((len(lat.nodes), 3, m))
    rho = bottom_rotations(lat, gaps).T  # (n, m)
    cos, sin = np.cos(rho), np.sin(rho)
    s3h = math.sqrt(3.0) / 2
    # Start from the held node (left node of the middle plate, or the middle pivot) and chain
    # outward along the base.
    c = (n - 1) // 2 if n % 2 else n // 2
    start = lat.node(0, c)
    X[start] = lat.flat[start][:, None]
    base = np.stack([cos, sin])  # (2, n, m) direction of plate k's base
    apex = np.stack([0.5 * cos - s3h * sin, 0.5 * sin + s3h * cos])
    for k in range(c, n):
        left = lat.node(0, k)
        X[lat.node(0, k + 1), :2] = X[left, :2] + base[:, k]
        X[lat.node(1, k), :2] = X[left, :2] + apex[:, k]
    for k in range(c - 1, -1, -1):
        left = lat.node(0, k)
        X[left, :2] = X[lat.node(0, k + 1), :2] - base[:, k]
        X[lat.node(1, k), :2] = X[left, :2] + apex[:, k]
    margin = np.zeros((lat.n_rhombi, m))
    side = -np.broadcast_to(np.asarray(tents, dtype=float), (m, lat.n_rhombi)).T
    # A row's rhombi rest only on rows below (row r+2's nodes are row r's tops): one row at
    # a time, its rhombi together (the same arithmetic per rhombus: the same bits as one
    # at a time, in n - 1 passes instead of n(n-1)/2).
    for rows in _row_slices(lat):
        b, lft, rgt, top = lat.rhombi[rows].T
        margin[rows] = place_tops(X, side[rows], b, lft, rgt, top)
    return X, margin


@functools.cache
def _row_slices(lat: Lattice) -> list[slice]:
    """The rhombi of each row, bottom up, as slices (the rhombi are listed row by row)."""
    starts = np.flatnonzero(np.diff(lat.rhombus_row, prepend=-1)).tolist()
    if not starts:  # n = 1: no rhombus
        return []
    return [slice(a, b) for a, b in zip(starts, [*starts[1:], lat.n_rhombi], strict=True)]


def place_tops(
    X: Array,
    side: Array,
    b: NDArray[np.intp],
    lft: NDArray[np.intp],
    rgt: NDArray[np.intp],
    top: NDArray[np.intp],
) -> Array:
    """Place k rhombi's top nodes in X (V, 3, m), in place (rhombi that do not rest on each
    other's tops: one row): nodes (k,) each, ``side`` (k, m) +1 for a mountain diagonal (top
    on the +n̂ side), -1 for a valley; returns their sin²ψ, (k, m)."""
    with np.errstate(invalid="ignore", divide="ignore"):  # a locked rhombus gives NaN: flagged
        pb, pl, pr = X[b], X[lft], X[rgt]
        mid = 0.5 * (pl + pr)
        d = pr - pl
        e2 = 1.0 - 0.25 * dot0(d, d)
        e = np.sqrt(e2)[:, None, :]
        u = (mid - pb) / e
        nrm = cross0(pr - pb, pl - pb)
        nrm /= np.sqrt(dot0(nrm, nrm))[:, None, :]
        cpsi = 1.5 / e2 - 1.0
        s2 = 1.0 - cpsi * cpsi
        spsi = np.sqrt(np.clip(s2, 0.0, None))
        X[top] = mid + e * (cpsi[:, None, :] * u + (side * spsi)[:, None, :] * nrm)
        return np.where(np.isfinite(s2), s2, -np.inf)


def place_vertices(lat: Lattice, gaps: Array, tents: NDArray[np.int8]) -> tuple[Array, Array]:
    """:func:`place_vertices_soa` as positions (m, V, 3) and margin (m, R)."""
    X, margin = place_vertices_soa(lat, gaps, tents)
    return np.moveaxis(X, 2, 0), margin.T


def place_top(X: Array, side: Array, b: int, lft: int, rgt: int, top: int) -> Array:
    """Place one rhombus's top node in X (V, 3, m), in place; returns its sin²ψ, (m,).

    ``side`` (m,) is +1 for a mountain diagonal (top on the +n̂ side), -1 for a valley.
    """
    idx = [np.array([v], dtype=np.intp) for v in (b, lft, rgt, top)]
    return place_tops(X, np.asarray(side, dtype=float)[None, :], *idx)[0]


def forward(
    n: int,
    pattern: int,
    theta: ArrayLike,
    drive: Drive = "symmetric",
    *,
    tents: NDArray[np.int8] | None = None,
) -> State:
    """Forward kinematics of the n-lattice on the branch of ``pattern``.

    Args:
        n: lattice size (n² plates).
        pattern: folding pattern index in [0, 2^(n-1)).
        theta: symmetric drive: scalar or (m,) θ [rad]; free drive: (n-1,) or (m, n-1) gaps [rad].
        drive: "symmetric" or "free".
        tents: optional (R,) per-rhombus diagonal assignment overriding ``pattern`` (used to
            enumerate candidate branches); -1 mountain, +1 valley.

    Returns:
        :class:`State` with positions, existence flags and fold/dihedral angles.
    """
    lat = lattice(n)
    gaps = gaps_for(lat.n, theta, drive)
    if tents is None:
        tents = lat.tents(pattern)
    m = gaps.shape[0]
    tents = np.broadcast_to(np.asarray(tents, dtype=np.int8), (m, lat.n_rhombi))
    Xs = np.empty((len(lat.nodes), 3, m))
    minmargin = np.zeros(m)
    fold = np.empty((lat.crease_pattern.n_creases, m))
    # Chunks keep the working set in cache: the construction is memory bound, not arithmetic.
    for s in range(0, m, CHUNK):
        sl = slice(s, min(s + CHUNK, m))
        X, margin = place_vertices_soa(lat, gaps[sl], tents[sl])
        if margin.shape[0]:
            minmargin[sl] = margin.min(axis=0)
        ok = (minmargin[sl] >= -EXIST_TOL) & np.all(
            (gaps[sl] >= 0.0) & (gaps[sl] <= THETA_FLAT + 1e-15), axis=1
        )
        if not ok.all():
            X[:, :, ~ok] = np.nan
        Xs[:, :, sl] = X
        fold[:, sl] = fold_angles_soa(lat.crease_pattern, X)
    exists = ~np.isnan(Xs[0, 0])
    fold_t = fold.T
    return State(
        gaps=gaps,
        positions=np.moveaxis(Xs, 2, 0),
        exists=exists,
        margin=minmargin,
        fold=fold_t,
        dihedral=dihedral_angles(fold_t),
    )


def measured_mv(n: int, pattern: int, *, probe: float = 1e-3) -> NDArray[np.int8]:
    """(C,) mountain (-1) / valley (+1) / flat (0) of every crease, measured.

    Read off the closed-form state a little folded from flat (θ = π/3 - ``probe``): the signs of
    its fold angles. Checks :meth:`Lattice.mv_assignment`'s rule.
    """
    st = forward(n, pattern, THETA_FLAT - probe)
    if not st.exists[0]:
        raise OrigamiError(f"pattern {pattern} of n = {n} does not leave the flat state")
    f = st.fold[0]
    return np.where(np.abs(f) < 1e-12, 0, np.sign(f)).astype(np.int8)
