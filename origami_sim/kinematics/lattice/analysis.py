"""The mechanism analysis behind ``origami-sim analyze``: DOF, patterns, folding ranges.

Everything here is assembled from the kinematics package; this module only chooses the states
at which to evaluate and shapes the results into plain data (JSON-ready dicts).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from origami_sim.errors import OrigamiError
from origami_sim.kinematics.contact import DEFAULT_FOLD_LIMIT
from origami_sim.kinematics.lattice.branches import (
    ENUMERATE_IN_ANALYSIS,
    count_branches,
    lattice_mechanism,
    prove_branches,
)
from origami_sim.kinematics.lattice.constraints import RANK_RTOL, constraint_system, mobility
from origami_sim.kinematics.lattice.forward import forward
from origami_sim.kinematics.lattice.interference import FoldingRange, folding_range
from origami_sim.kinematics.lattice.nine_plate import paper_mechanism
from origami_sim.patterns.trilattice import THETA_FLAT, Drive, lattice, pattern_count

Array = NDArray[np.float64]


def mirror(n: int, pattern: int) -> int:
    """The pattern mirrored in z = 0 (every M/V flipped): the same motion, upside down."""
    return (2 ** (n - 1) - 1) ^ pattern


def ranges(
    n: int, patterns: list[int] | None = None, fold_limit: float = DEFAULT_FOLD_LIMIT
) -> list[FoldingRange]:
    """Folding ranges for ``patterns`` (default all) with the plates' ``fold_limit`` [rad];
    mirror pairs are computed once."""
    pats = list(range(pattern_count(n))) if patterns is None else patterns
    done: dict[int, FoldingRange] = {}
    out = []
    for p in pats:
        q = mirror(n, p)
        if q in done:
            r = done[q]
            r = replace(r, pattern=p)
        else:
            r = folding_range(n, p, fold_limit=fold_limit)
        done[p] = r
        out.append(r)
    return out


@dataclass(frozen=True)
class DofState:
    """Where the DOF was evaluated: drive, the gaps, and the Jacobian's null space."""

    drive: Drive
    state: str  # "flat" | "folded"
    gaps: Array
    shape: tuple[int, int]
    null_dim: int
    smallest_nonzero: float  # σ_rank / σ_max: how clearly the rank is separated


def folded_gaps(n: int, drive: Drive, end: float, pattern: int = 0) -> Array:
    """A folded state inside ``pattern``'s range: halfway from flat to its ``end``; the free
    drive spreads the gaps by ±10 % of the fold so that they are unequal."""
    theta = THETA_FLAT - 0.5 * (THETA_FLAT - end)
    if drive == "symmetric" or n < 3:
        return np.full(max(n - 1, 0), theta)
    spread = 0.1 * (THETA_FLAT - theta)
    for _ in range(20):
        gaps = theta + spread * np.linspace(-1.0, 1.0, n - 1)
        if forward(n, pattern, gaps, "free").exists[0]:
            return gaps
        spread /= 2
    raise OrigamiError(f"no folded free-drive state found for n = {n}")  # pragma: no cover


def dof_table(n: int, end: float | None = None, pattern: int = 0) -> list[DofState]:
    """DOF under the symmetric and the free drive, flat and folded on ``pattern``'s branch
    (``end``: that branch's range end, computed when not given)."""
    lat = lattice(n)
    if end is None:
        end = folding_range(n, pattern).end
    out = []
    for drive in ("symmetric", "free"):
        system = constraint_system(lattice_mechanism(lat.n, pattern, drive))
        for state in ("flat", "folded"):
            if state == "flat" or n == 1:
                gaps = np.full(n - 1, THETA_FLAT)
            else:
                gaps = folded_gaps(n, drive, end, pattern)
            X = forward(n, pattern, gaps, "free").positions[0]
            mob = mobility(system.jacobian(X.ravel()))
            out.append(DofState(drive, state, gaps, mob.shape, mob.null_dim, mob.gap))
    return out


def paper_jacobian(theta: float = math.radians(40.0)) -> dict[str, Any]:
    """The paper's 29×30 Jacobian (eq. 2-4) and its null space, folded (pattern 0) and flat."""
    system = constraint_system(paper_mechanism())
    lat = lattice(3)
    folded = mobility(system.jacobian(forward(3, 0, theta).positions[0].ravel()))
    flat = mobility(system.jacobian(lat.flat.ravel()))
    return {
        "shape": list(folded.shape),
        "null_dim_folded": folded.null_dim,
        "null_dim_flat": flat.null_dim,
        "folded_theta_deg": math.degrees(theta),
        "rank_rtol": RANK_RTOL,
    }


def _deg(x: float | None) -> float | None:
    return None if x is None else math.degrees(x)


def analyze(
    n: int, patterns: list[int] | None = None, fold_limit: float = DEFAULT_FOLD_LIMIT
) -> dict[str, Any]:
    """The whole analysis of the n-lattice as a JSON-ready dict (see the CLI's --json).

    ``fold_limit`` [rad]: the plates' crease limit (default: 2 mm plates with 10 mm bevels on
    0.1 m sides, as ``simulate``), which the folding ranges include.
    """
    lat = lattice(n)
    rng = ranges(n, patterns, fold_limit=fold_limit)
    end0 = next((r.end for r in rng if r.pattern == 0), None)
    dof = dof_table(n, end0)
    table: dict[str, dict[str, int]] = {"symmetric": {}, "free": {}}
    shapes: dict[str, dict[str, list[int]]] = {"symmetric": {}, "free": {}}
    for d in dof:
        table[d.drive][d.state] = d.null_dim
        shapes[d.drive][d.state] = list(d.shape)
    proof = prove_branches(n)
    # The ε-probe enumeration, an independent route, where it is quick.
    branches = count_branches(n) if n <= ENUMERATE_IN_ANALYSIS else None
    out: dict[str, Any] = {
        "n": n,
        "plates": n * n,
        "creases": lat.crease_pattern.n_creases,
        "vertices": lat.crease_pattern.n_vertices,
        "rhombi": lat.n_rhombi,
        "dof": table,
        "jacobian_shapes": shapes,
        "rank_rtol": RANK_RTOL,
        "patterns": {
            "formula": 2 ** (n - 1),
            # Branches leaving the flat state, by the first-order proof (every n).
            "count": proof.count,
            "proved": proof.proved,
            "method": "first-order analysis of every tent choice",
            "proof_detail": proof.detail,
            # By the ε-probe enumeration, n <= ENUMERATE_IN_ANALYSIS only (else None).
            "enumerated": None if branches is None else branches.count,
            "candidates": 2**lat.n_rhombi,
            "row_uniform": proof.row_uniform,
        },
        "ranges": [
            {
                "pattern": r.pattern,
                "lock_deg": _deg(r.lock),
                "interference_deg": _deg(r.interference),
                "interference": r.interference_kind,
                "detail": r.detail,
                "crease_limit_deg": _deg(r.crease_limit),
                "crease_limit_crease": r.crease_limit_detail,
                "end_deg": math.degrees(r.end),
                "end_reason": r.end_reason,
            }
            for r in rng
        ],
        "fold_limit_deg": math.degrees(fold_limit),
    }
    if n == 3:
        out["paper_jacobian"] = paper_jacobian()
    return out
