"""Fast verdicts from single vertices: a degree-4 vertex that cannot fold alone with its
creases' signs makes the whole sheet not rigidly foldable, and that is decided exactly.

A rigid motion of the sheet out of the flat state moves every vertex's fan rigidly, so each
interior vertex must have a motion of its own creases with their signs: a necessary
condition, checked before the sheet-wide branch search (which, refusing, has tried every
start it has: minutes on a 75x75 box pleat). Near flat a vertex's motions are, to first
order, the in-plane closure's null space N (Σ t_i ω_i = 0, ω_i the crease directions) and,
to second order, its normal row q(t) = Σ_{i<j} t_i t_j (ω_i × ω_j)_z = 0 (the tangent cone
of the vertex's configuration space at flat). For a degree-4 vertex N is two-dimensional and
q restricted to it an indefinite 2x2 form whose zeros are two lines: the two branches out of
flat, each leaving along ± its line. A branch keeps the signs when every assigned crease
moves with its sign along it. A crease that does not move to first order (the second line of
a right-angle vertex, where two straight creases cross: folding one line keeps the other
flat) stays flat along the whole branch where the vertex is flat-foldable (Kawasaki, α1 + α3
= π: along each branch the creases' tan(ρ/2) are fixed multiples of one another, Huffman's
relation), so it cannot take an M or V sign there; elsewhere such a crease leaves the verdict
to the sheet-wide search. A degenerate form (q ≡ 0 or semi-definite on N) decides nothing.

Pure NumPy.
"""

from __future__ import annotations

import math

import numpy as np

from origami_sim.kinematics.rigid.structure import Array, NotRigidlyFoldable, RigidSheet

#: A direction's component below this (relative to its largest) does not move to first order.
FLAT_REL = 1e-9
#: |α1 + α3 - π| below this [rad]: the vertex is flat-foldable.
KAWASAKI_TOL = 1e-9
#: ... and below this [rad] but above KAWASAKI_TOL it misses flat-foldability by what a drawing
#: rounded to a few digits leaves (Origami Simulator's Miura-ori: rows 92 and 92.001 apart,
#: 3.2e-6 rad), which can take a rigidly foldable tessellation just off its rigid motion.
NEAR_KAWASAKI = 1e-4


def _branches(alpha: Array) -> tuple[Array, Array] | None:
    """The two first-order directions (4,) of a degree-4 vertex's branches out of flat from
    its sector angles ``alpha`` (4,) [rad] (sector i after crease i, counter-clockwise), or
    None where its second-order form on the first-order motions is degenerate."""
    theta = np.concatenate([[0.0], np.cumsum(alpha)[:-1]])
    W = np.vstack([np.cos(theta), np.sin(theta)])  # (2, 4): Σ t_i ω_i = 0
    _, s, Vt = np.linalg.svd(W)
    if s[-1] < 1e-9:  # the creases lie on one line: not a vertex that folds
        return None
    N = Vt[2:].T  # (4, 2) first-order motions
    A = 0.5 * np.sin(theta[None, :] - theta[:, None])  # A_ij = (ω_i × ω_j)_z / 2, i < j
    A = np.triu(A, 1)
    Q = N.T @ (A + A.T) @ N / 2
    lam, U = np.linalg.eigh(Q)
    scale = float(np.abs(lam).max())
    if scale <= 0 or lam[0] >= -1e-9 * scale or lam[1] <= 1e-9 * scale:
        return None  # semi-definite: no pair of lines, nothing decided here
    # u^T Q u = 0 on the lines √|λ1|·e2 ± √λ2·e1 of the eigenbasis.
    a, b = math.sqrt(-lam[0]), math.sqrt(lam[1])
    d1 = N @ (U @ np.array([b, a]))
    d2 = N @ (U @ np.array([b, -a]))
    return d1, d2


def _keeps(d: Array, mv: Array, flat_foldable: bool) -> bool:
    """Whether leaving flat along ``d`` folds every assigned crease with its sign (a crease
    that does not move to first order: flat along the branch if the vertex is flat-foldable,
    else undecided, counted as keeping)."""
    d = d / float(np.abs(d).max())
    for di, m in zip(d.tolist(), mv.tolist(), strict=True):
        if m == 0:
            continue
        if abs(di) < FLAT_REL:
            if flat_foldable:
                return False
            continue
        if (di > 0) != (m > 0):
            return False
    return True


def _letters(d: Array) -> str:
    d = d / float(np.abs(d).max())
    return "".join("-" if abs(x) < FLAT_REL else ("V" if x > 0 else "M") for x in d.tolist())


def degree4_refusal(rs: RigidSheet) -> NotRigidlyFoldable | None:
    """The refusal where some degree-4 interior vertex cannot fold alone with its creases'
    signs (module docstring; the first such vertex named), else None (nothing decided)."""
    lc, al = rs.loop_crease, rs.loop_alpha
    for i in range(lc.shape[0]):
        ks = np.nonzero(lc[i] >= 0)[0]
        if len(ks) != 4:
            continue
        c, alpha = lc[i, ks], al[i, ks]
        mv = rs.mv[c]
        if not mv.any():
            continue
        got = _branches(alpha)
        if got is None:
            continue
        ff = abs(float(alpha[0] + alpha[2]) - math.pi) < KAWASAKI_TOL
        rays = (got[0], -got[0], got[1], -got[1])
        if any(_keeps(r, mv, ff) for r in rays):
            continue
        names = ", ".join(rs.names[int(k)] for k in c)
        signs = "".join({-1: "M", 1: "V", 0: "U"}[int(m)] for m in mv)
        moves = " or ".join(_letters(d) for d in got)
        sectors = "/".join(f"{math.degrees(float(a)):.4g}" for a in alpha)
        return NotRigidlyFoldable(
            "not rigidly foldable with this M/V assignment: no rigid motion out of the flat "
            f"state folds every M and V crease with its sign (vertex {int(rs.interior[i])}, "
            f"degree 4, sectors {sectors}°, creases {names} assigned {signs}, cannot fold "
            f"alone: its only motions out of flat fold them {moves}, or those reversed; '-' "
            "stays flat)"
        )
    return None


def kawasaki_misses(rs: RigidSheet) -> Array:
    """(n,) |α1 + α3 − π| [rad] of the degree-4 interior vertices that miss flat-foldability
    by more than :data:`KAWASAKI_TOL` and less than :data:`NEAR_KAWASAKI` (a drawing's
    rounding, not a design's intent)."""
    deg4 = (rs.loop_crease >= 0).sum(axis=1) == 4
    al = rs.loop_alpha[deg4]
    miss = np.abs(al[:, 0] + al[:, 2] - math.pi) if len(al) else np.zeros(0)
    return np.asarray(miss[(miss > KAWASAKI_TOL) & (miss < NEAR_KAWASAKI)])
