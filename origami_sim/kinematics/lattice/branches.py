"""How many branches leave the flat state: the paper's eq. (1), m = 2^(n-1), proved and tested.

A candidate branch picks a tent side (mountain or valley diagonal) for every rhombus
independently: 2^(n(n-1)/2) candidates. It leaves the flat state if every rhombus can close
(forward.py's sin²ψ >= 0) at θ = π/3 - ε for small ε. Near flat the rhombus margins grow like
ε (or fail like -ε), so a candidate is judged at several ε (``EPSILONS``) and the count must
agree across them.

Two searches give the same answer:

* :func:`count_branches_exhaustive` builds all 2^R candidates at once (R rhombi; n <= 6);
* :func:`count_branches` places rhombi in order, bottom row first, and drops a partial
  candidate as soon as a rhombus cannot close. A rhombus's margin depends only on the rhombi
  below it, so this drops exactly the candidates the exhaustive search would reject, and it
  reaches n = 10 and beyond (survivors stay few).

Both are probes at finite ε, exact only while every branch is still in its linear regime at
the probe (n <= 14). :func:`prove_branches` decides every candidate from the leading term of
its margins instead (exact in the limit ε -> 0, which is what "leaves the flat state" means),
and by the row structure needs only the row-uniform prefixes: it proves eq. (1) for every n
(n = 20 in 0.5 s). The two routes agree wherever both run (tests, n <= 14).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from functools import partial

import numpy as np
from numpy.typing import NDArray

from origami_sim.errors import OrigamiError
from origami_sim.kinematics.lattice.forward import (
    EXIST_TOL,
    bottom_rotations,
    place_top,
    place_vertices,
    place_vertices_soa,
)
from origami_sim.patterns.triangulated import Mechanism
from origami_sim.patterns.trilattice import (
    THETA_FLAT,
    Drive,
    Lattice,
    check_drive,
    check_n,
    check_pattern,
    lattice,
)

Array = NDArray[np.float64]

#: Drive offsets from flat at which candidates are judged [rad].
EPSILONS = (1e-2, 1e-3, 1e-4)
#: Exhaustive search cap (2^R candidates).
MAX_EXHAUSTIVE_RHOMBI = 15
#: The pruned search agrees across EPSILONS up to here. Above, the probe ε no longer sits
#: in the part of the range where every branch's margins grow like ε (n = 15, 16 disagree
#: across EPSILONS: some branches lock within 0.6° of flat), and its 2^(n-1) survivors of
#: ~n²/2 vertices each outgrow memory (n = 20: ~3 GB). :func:`prove_branches` has neither
#: limit: it is what analyze and simulate report.
MAX_ENUMERATED_N = 14
#: ``analyze`` also runs the enumeration up to here (0.05 s at n = 10; 4.7 s at n = 14).
ENUMERATE_IN_ANALYSIS = 10


@dataclass(frozen=True)
class BranchCount:
    """Branches leaving the flat state.

    Attributes:
        n: lattice size.
        count: number of surviving candidates (equal at every ε).
        formula: 2^(n-1) from eq. (1).
        candidates: 2^(number of rhombi).
        tents: (count, R) the surviving tent assignments (-1 mountain / +1 valley).
        row_uniform: whether every survivor has one diagonal sign per rhombus row.
    """

    n: int
    count: int
    formula: int
    candidates: int
    tents: NDArray[np.int8]
    row_uniform: bool


def _result(n: int, per_eps: list[NDArray[np.int8]]) -> BranchCount:
    keys = [{tuple(t) for t in s.tolist()} for s in per_eps]
    if any(k != keys[0] for k in keys[1:]):
        raise OrigamiError(
            f"branch count for n = {n} depends on the probe ε: "
            f"{[len(k) for k in keys]} at ε = {EPSILONS}"
        )
    lat = lattice(n)
    tents = np.array(sorted(keys[0]), dtype=np.int8).reshape(len(keys[0]), lat.n_rhombi)
    rows = lat.rhombus_row
    uniform = all(len(set(t[rows == r].tolist())) <= 1 for t in tents for r in range(max(n - 1, 0)))
    return BranchCount(
        n=n,
        count=len(keys[0]),
        formula=2 ** (n - 1),
        candidates=2**lat.n_rhombi,
        tents=tents,
        row_uniform=uniform,
    )


def count_branches_exhaustive(n: int) -> BranchCount:
    """Judge all 2^R tent assignments of the n-lattice at once (R <= 15, i.e. n <= 6)."""
    lat = lattice(check_n(n))
    R = lat.n_rhombi
    if R > MAX_EXHAUSTIVE_RHOMBI:
        raise OrigamiError(
            f"exhaustive search is for n <= 6 ({2**MAX_EXHAUSTIVE_RHOMBI} candidates); "
            f"n = {n} has 2^{R}: use count_branches"
        )
    cands = np.array(list(itertools.product((-1, 1), repeat=R)), dtype=np.int8).reshape(2**R, R)
    per_eps = []
    for eps in EPSILONS:
        gaps = np.full((cands.shape[0], lat.n - 1), THETA_FLAT - eps)
        _, margin = place_vertices(lat, gaps, cands)
        ok = margin.min(axis=1) >= -EXIST_TOL if R else np.ones(1, bool)
        per_eps.append(cands[ok])
    return _result(lat.n, per_eps)


def count_branches(n: int) -> BranchCount:
    """Pruned search: place rhombi in order and drop partial candidates that cannot close.

    For n <= :data:`MAX_ENUMERATED_N`; larger n is refused with the reason.
    """
    if check_n(n) > MAX_ENUMERATED_N:
        raise OrigamiError(
            f"the branch enumeration is exact for n <= {MAX_ENUMERATED_N}; n = {n} has "
            f"2^{n - 1} branches by eq. (1), which is not enumerated there"
        )
    lat = lattice(n)
    R = lat.n_rhombi
    per_eps = []
    for eps in EPSILONS:
        gaps = np.full((1, lat.n - 1), THETA_FLAT - eps)
        # The bottom plates from the full construction; every rhombus top is placed again
        # below, in order, before anything reads it.
        X, _ = place_vertices_soa(lat, gaps, np.zeros(R, np.int8))  # (V, 3, 1)
        tents = np.zeros((1, 0), dtype=np.int8)
        for b, lft, rgt, top in lat.rhombi.tolist():
            # A rhombus's margin does not depend on its own tent: test, then branch on it.
            keep = place_top(X, np.zeros(X.shape[2]), b, lft, rgt, top) >= -EXIST_TOL
            X, tents = X[:, :, keep], tents[keep]
            k = tents.shape[0]
            X = np.concatenate([X, X.copy()], axis=2)
            col = np.r_[np.full(k, -1, np.int8), np.full(k, 1, np.int8)][:, None]
            tents = np.concatenate([np.r_[tents, tents], col], axis=1).astype(np.int8)
            place_top(X, -tents[:, -1].astype(float), b, lft, rgt, top)
        per_eps.append(tents.reshape(tents.shape[0], R))
    return _result(lat.n, per_eps)


# ----------------------------------------------------------------------------------------------
# Eq. (1) for any n: a first-order proof instead of a probe
# ----------------------------------------------------------------------------------------------

#: A leading coefficient counts as decided when its size exceeds this fraction of the size of
#: the terms it is the sum of (rounding is ~1e-15 of them per operation).
DECIDED_RTOL = 1e-9


@dataclass(frozen=True)
class BranchProof:
    """Eq. (1) shown by the first-order (tangent-cone) analysis of every tent choice.

    Near flat, at θ = π/3 - ε, in-plane positions move by ε·x1 and heights by √ε·h1, and
    each rhombus's margin is sin²ψ = ε·q + O(ε²) (the mechanism is mirror symmetric, so
    heights are odd and in-plane motions even in √ε, and the leading terms close on
    themselves). A tent choice leaves the flat state iff every rhombus has q > 0; q < 0
    anywhere and it cannot. The proof, by rows bottom up:

    1. every row-uniform choice (one diagonal sign per row, 2^(n-1) of them) has q > 0 at
       every rhombus;
    2. for every row-uniform choice of the rows below row r and both orders of a mismatch
       (σ, -σ) at adjacent rhombi k, k+1 of row r, the rhombus of row r+1 resting on them has
       q < 0. Its margin depends on nothing else, so every choice that is not row-uniform
       fails at the first mismatch of its lowest non-uniform row (row n-2 is one rhombus).

    Each q is decided when \\|q\\| > DECIDED_RTOL × the size of its terms; an undecided or wrong
    sign makes ``proved`` False and ``detail`` says where.

    Attributes:
        n: lattice size.
        count: row-uniform choices that pass (1) (2^(n-1) when proved).
        formula: 2^(n-1).
        candidates: 2^(number of rhombi), every tent choice the proof covers.
        proved: whether (1) and (2) both hold with every sign decided.
        checks: rhombus margins evaluated.
        min_decided: smallest \\|q\\| / size of its terms over all checks.
        detail: "" when proved, else the first check that failed.
    """

    n: int
    count: int
    formula: int
    candidates: int
    proved: bool
    checks: int
    min_decided: float
    detail: str

    @property
    def row_uniform(self) -> bool:
        """Whether the branches are exactly the row-uniform choices (what the proof shows)."""
        return self.proved


def _bottom_first_order(lat: Lattice) -> Array:
    """(V, 2) in-plane motion per unit ε of the bottom plates' nodes (rows 0, 1; others 0).

    The bottom chain of :func:`forward.place_vertices_soa`, differentiated at ρ = 0: plate k
    turns by ρ_k = ε·ρ'_k (ρ' from the rotations at δ = 1, which are linear in δ).
    """
    n = lat.n
    # bottom_rotations takes gaps: δ = π/3 - gap = 1.
    drho = bottom_rotations(lat, np.full((1, max(n - 1, 0)), THETA_FLAT - 1.0))[0]  # (n,)
    x1 = np.zeros((len(lat.nodes), 2))
    s3h = math.sqrt(3.0) / 2
    c = (n - 1) // 2 if n % 2 else n // 2
    for k in range(c, n):
        left = lat.node(0, k)
        x1[lat.node(0, k + 1)] = x1[left] + drho[k] * np.array([0.0, 1.0])
        x1[lat.node(1, k)] = x1[left] + drho[k] * np.array([-s3h, 0.5])
    for k in range(c - 1, -1, -1):
        left = lat.node(0, k)
        x1[left] = x1[lat.node(0, k + 1)] - drho[k] * np.array([0.0, 1.0])
        x1[lat.node(1, k)] = x1[left] + drho[k] * np.array([-s3h, 0.5])
    return x1


def _flat_rhombus(lat: Lattice, r: int, k: int = 0) -> Array:
    """(4, 2) flat positions of b, l, r, top of rhombus k of row r (all rhombi are alike)."""
    nodes = [lat.node(r, k + 1), lat.node(r + 1, k), lat.node(r + 1, k + 1), lat.node(r + 2, k)]
    return np.asarray(lat.flat[nodes, :2])


def _rhombus_first_order(
    x0: Array, x1: dict[str, Array], h: dict[str, Array]
) -> tuple[Array, Array, Array]:
    """Leading margin coefficient of rhombi from their b, l, r nodes.

    Args:
        x0: (4, 2) flat positions of b, l, r, top [plate sides].
        x1: "b", "l", "r" -> (..., 2) in-plane motion per ε.
        h: "b", "l", "r" -> (...) height per √ε.

    Returns:
        q (...) margin per ε, its decidedness \\|w\\| / size of w's terms (...), and w (...)
        with \\|lr\\|² = 1 + ε·w (which :func:`_top_first_order` needs).
    """
    _, l0, r0, _ = x0
    d0 = r0 - l0
    d1 = x1["r"] - x1["l"]
    dh = h["r"] - h["l"]
    lin = 2.0 * (d1 @ d0)
    w = lin + dh * dh  # |lr|² = 1 + ε·w
    size = np.abs(lin) + dh * dh
    with np.errstate(invalid="ignore", divide="ignore"):
        decided = np.where(size > 0, np.abs(w) / size, 0.0)
    return -4.0 * w / 3.0, decided, w


def _top_first_order(
    x0: Array, x1: dict[str, Array], h: dict[str, Array], q: Array, w: Array, side: Array
) -> tuple[Array, Array]:
    """In-plane motion per ε (..., 2) and height per √ε (...) of rhombi tops (q >= 0).

    ``side`` (...) is +1 for a mountain diagonal, -1 for a valley (as :func:`place_top`).
    """
    b0, l0, r0, _ = x0
    mid0 = 0.5 * (l0 + r0)
    mid1 = 0.5 * (x1["l"] + x1["r"])
    hmid = 0.5 * (h["l"] + h["r"])
    a0, c0 = r0 - b0, l0 - b0  # n = (r - b) × (l - b), as place_top
    ah, ch = h["r"] - h["b"], h["l"] - h["b"]
    nz = a0[0] * c0[1] - a0[1] * c0[0]
    nxy = np.stack([a0[1] * ch - ah * c0[1], ah * c0[0] - a0[0] * ch], axis=-1) / abs(nz)
    e0 = math.sqrt(3.0) / 2
    s = side * np.sqrt(np.clip(q, 0.0, None))  # sin ψ per √ε, signed
    top1 = 2.0 * mid1 - x1["b"] + (2.0 * w / 3.0)[..., None] * (mid0 - b0) + e0 * s[..., None] * nxy
    toph = 2.0 * hmid - h["b"] + e0 * s * math.copysign(1.0, nz)
    return top1, toph


def prove_branches(n: int) -> BranchProof:
    """Eq. (1) for the n-lattice by the first-order analysis of :class:`BranchProof`.

    Work and memory grow as 2^(n-1) times the row length (n = 20: 0.5 s, 170 MB peak
    resident for the whole process).
    """
    lat = lattice(check_n(n))
    n = lat.n
    x1v = _bottom_first_order(lat)
    # Per prefix (row-uniform choice of the rows below): in-plane motion and height of every
    # node of the two levels the current row reads (level r: its b's; level r+1: l's and r's).
    X1 = {r: x1v[[lat.node(r, k) for k in range(n - r + 1)]][None] for r in (0, 1)}
    H = {r: np.zeros((1, n - r + 1)) for r in (0, 1)}
    checks, min_dec, count = 0, math.inf, 1
    detail = ""

    def fail(msg: str) -> None:
        nonlocal detail
        detail = detail or msg

    for r in range(n - 1):
        K = n - r - 1  # rhombi in row r: b = (r, k+1), l = (r+1, k), r = (r+1, k+1), top (r+2, k)
        ks = np.arange(K)
        xin = {"b": X1[r][:, ks + 1], "l": X1[r + 1][:, ks], "r": X1[r + 1][:, ks + 1]}
        hin = {"b": H[r][:, ks + 1], "l": H[r + 1][:, ks], "r": H[r + 1][:, ks + 1]}
        # Every rhombus has the same flat shape: the row's first stands for all.
        f0 = _flat_rhombus(lat, r)
        q, dec, w = _rhombus_first_order(f0, xin, hin)
        checks += q.size
        min_dec = min(min_dec, float(dec.min()))
        bad = (q <= 0) | (dec <= DECIDED_RTOL)
        if bad.any():
            p, k = np.argwhere(bad)[0]
            fail(f"row {r} rhombus {k} of a row-uniform choice has q = {q[p, k]:.3g}")
        tops = {}
        for sgn in (-1, 1):  # tent: -1 mountain, +1 valley; side = -tent
            side = np.full(q.shape, -float(sgn))
            tops[sgn] = _top_first_order(f0, xin, hin, q, w, side)
        # (2) a mismatch at k, k+1 of row r: the rhombus of row r+1 on them must not close.
        if r <= n - 3:
            kk = np.arange(K - 1)
            for sgn in (-1, 1):
                t_left, t_right = tops[sgn], tops[-sgn]
                xm = {"b": X1[r + 1][:, kk + 1], "l": t_left[0][:, kk], "r": t_right[0][:, kk + 1]}
                hm = {"b": H[r + 1][:, kk + 1], "l": t_left[1][:, kk], "r": t_right[1][:, kk + 1]}
                qm, decm, _ = _rhombus_first_order(_flat_rhombus(lat, r + 1), xm, hm)
                checks += qm.size
                min_dec = min(min_dec, float(decm.min()))
                badm = (qm >= 0) | (decm <= DECIDED_RTOL)
                if badm.any():
                    p, k = np.argwhere(badm)[0]
                    fail(
                        f"a mismatch at row {r} rhombi {k}, {k + 1} leaves row {r + 1} "
                        f"closable (q = {qm[p, k]:.3g})"
                    )
        # Extend the prefixes by both uniform signs of row r.
        ok = ~bad.any(axis=1)
        count = 2 * int(ok.sum())
        X1 = {
            r + 1: np.concatenate([X1[r + 1][ok]] * 2),
            r + 2: np.concatenate([tops[-1][0][ok], tops[1][0][ok]]),
        }
        H = {
            r + 1: np.concatenate([H[r + 1][ok]] * 2),
            r + 2: np.concatenate([tops[-1][1][ok], tops[1][1][ok]]),
        }
    return BranchProof(
        n=n,
        count=count,
        formula=2 ** (n - 1),
        candidates=2**lat.n_rhombi,
        proved=not detail,
        checks=checks,
        min_decided=min_dec if checks else math.inf,
        detail=detail,
    )


def _first_order(lat: Lattice, tents: NDArray[np.int8]) -> tuple[Array, Array, Array]:
    """Margins q (m, R), in-plane motion per ε X1 (m, V, 2) and height per √ε H (m, V) of
    every node for m tent choices (m, R): the rhombi placed in order as
    :func:`forward.place_vertices_soa` does, a rhombus with q < 0 placed flat (sin ψ = 0)."""
    m = tents.shape[0]
    x0 = lat.flat[:, :2]
    X1 = np.broadcast_to(_bottom_first_order(lat), (m, len(lat.nodes), 2)).copy()
    H = np.zeros((m, len(lat.nodes)))
    q = np.zeros((m, lat.n_rhombi))
    for i, quad in enumerate(lat.rhombi.tolist()):
        b, lft, rgt, top = quad
        xin = {"b": X1[:, b], "l": X1[:, lft], "r": X1[:, rgt]}
        hin = {"b": H[:, b], "l": H[:, lft], "r": H[:, rgt]}
        q[:, i], _, w = _rhombus_first_order(x0[quad], xin, hin)
        X1[:, top], H[:, top] = _top_first_order(
            x0[quad], xin, hin, q[:, i], w, -tents[:, i].astype(float)
        )
    return q, X1, H


def first_order_margins(n: int, tents: NDArray[np.int8]) -> Array:
    """(m, R) leading margin coefficient q (sin²ψ = ε·q + O(ε²)) of every rhombus for m tent
    choices (m, R), placing rhombi in order as :func:`forward.place_vertices_soa`; a rhombus
    with q < 0 is placed flat (sin ψ = 0), as the construction clamps it.

    The check of :func:`prove_branches` against finite ε (tests) and for any one choice.
    """
    lat = lattice(check_n(n))
    return _first_order(lat, np.atleast_2d(np.asarray(tents, dtype=np.int8)))[0]


def near_flat_state(n: int, pattern: int, delta: float) -> Array:
    """(V, 3) the pattern's state at the symmetric drive θ = π/3 - ``delta`` [rad] to first
    order: the flat sheet moved in plane by δ·X1 and lifted by √δ·H (the expansion of
    :func:`first_order_margins`, from the tents alone: no closed form). Off the exact state
    by O(δ^1.5) (n = 20: 1e-4 plate sides at δ = 7e-6), close enough for Newton to converge
    in a few steps where a height field fitted to the signs alone does not (n >= 15)."""
    lat = lattice(check_n(n))
    _, X1, H = _first_order(lat, lat.tents(pattern)[None, :])
    X = np.array(lat.flat, dtype=float)
    X[:, :2] += delta * X1[0]
    X[:, 2] += math.sqrt(max(delta, 0.0)) * H[0]
    return X


def patterns_line(proof: BranchProof) -> str:
    """One line on eq. (1) for the CLI: the formula, the count and how it was obtained."""
    head = f"2^(n-1) = {proof.formula} by eq. (1); "
    if proof.proved:
        return (
            f"{head}{proof.count} branches leave the flat state, proved by first-order "
            f"analysis of all 2^{proof.candidates.bit_length() - 1} tent choices "
            "(one diagonal sign per row)"
        )
    return f"{head}the first-order proof does not close: {proof.detail}"


def lattice_mechanism(n: int, pattern: int, drive: Drive = "symmetric") -> Mechanism:
    """The n-lattice as a generic :class:`~origami_sim.patterns.triangulated.Mechanism` on the
    branch of ``pattern`` (with its first-order state near flat, :func:`near_flat_state`, which the
    path follower starts from). Here, not on the lattice: the lattice's own module stays below the
    kinematics that reads it (no import circle)."""
    lat = lattice(n)
    return Mechanism(
        pattern=lat.crease_pattern,
        conditions=lat.boundary_conditions(),
        drives=lat.drives(),
        coupled=check_drive(drive) == "symmetric",
        mv=lat.mv_assignment(pattern),
        near_flat=partial(near_flat_state, n, check_pattern(n, pattern)),
    )
