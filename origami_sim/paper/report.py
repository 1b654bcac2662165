"""The paper reproduction report: every claim of the paper, its value, ours, and a verdict.

``python scripts/reproduce_paper.py`` writes ``docs/paper_reproduction.md`` (and its figure)
from :func:`build_report`; ``tests/test_report.py`` rebuilds the text and fails if the committed
report disagrees with the code. Numbers are rounded to what they are good for (angles to
0.01°, formula errors to 0.0001°, MuJoCo errors to 0.001°) so that the text is reproducible.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from origami_sim.angles import max_angle_dist
from origami_sim.kinematics.contact import DEFAULT_FOLD_LIMIT
from origami_sim.kinematics.lattice import nine_plate as npl
from origami_sim.kinematics.lattice.analysis import dof_table, paper_jacobian, ranges
from origami_sim.kinematics.lattice.branches import (
    count_branches,
    lattice_mechanism,
    prove_branches,
)
from origami_sim.kinematics.lattice.continuation import Path as FoldPath
from origami_sim.kinematics.lattice.continuation import follow
from origami_sim.kinematics.lattice.forward import forward
from origami_sim.kinematics.lattice.interference import folding_range
from origami_sim.patterns.trilattice import THETA_FLAT, lattice, pattern_count

Array = NDArray[np.float64]
S3 = math.sqrt(3)
THETA_HF = 2 * math.atan(1 / (3 * S3))


@dataclass(frozen=True)
class Claim:
    claim: str
    paper: str
    ours: str
    verdict: str


def _eq11_as_printed(theta: Array) -> Array:
    """Eq. (11)-(12) literally: arccos[8√3(a - b²)] / (-3 cot θ), a, b as printed."""
    t = np.asarray(theta, dtype=float)
    with np.errstate(all="ignore"):
        a = np.sin(t**2 / 2) - 1 / np.tan(t**2 / 2) / 16 - 1 / 16
        b = np.sin(t / 2) - 1 / (4 * np.sin(t / 2))
        return np.arccos(8 * S3 * (a - b**2)) / (-3 / np.tan(t))


def _deg(x: float) -> str:
    return f"{math.degrees(x):.2f}°"


def _small(x: float, nd: int = 3) -> str:
    v = math.degrees(x)
    return f"< {10**-nd:.{nd}f}°" if v < 10**-nd else f"{v:.{nd}f}°"


def nine_plate_claims() -> list[Claim]:
    """The paper's printed claims on the nine-plate mechanism, each checked: Table 1 and the
    Jacobian, the closed forms (11)-(15), and where F meets H and the sheet's extents."""
    lat = lattice(3)
    th = np.linspace(0.0, THETA_FLAT, 60001)
    cf = npl.closed_form(0, th).interior
    return _table_claims(lat) + _formula_claims(th, cf) + _meeting_claims(lat, cf)


def _table_claims(lat: Any) -> list[Claim]:
    """Table 1's coordinates and the Jacobian's size and null space (eqs. 2-7)."""
    out: list[Claim] = []
    # Table 1.
    worst = max(
        float(np.abs(lat.flat[lat.vertex_names.index(v)] - np.array(xyz)).max())
        for v, xyz in npl.TABLE1_PRINTED.items()
    )
    out.append(
        Claim(
            "Table 1: node coordinates",
            "A..J, two decimals",
            f"largest difference {worst:.4f} (√3/2 = 0.8660 printed 0.87)",
            "holds (to the printed precision)",
        )
    )
    # Jacobian.
    pj = paper_jacobian()
    out.append(
        Claim(
            "Eq. (2)-(7): Jacobian and DOF",
            "29×30, null space 1",
            f"{pj['shape'][0]}×{pj['shape'][1]}; null space {pj['null_dim_folded']} "
            f"folded (θ = 40°), {pj['null_dim_flat']} flat (rank tol "
            f"{pj['rank_rtol']:g}·σmax)",
            "holds when folded; the flat state is singular (3)",
        )
    )
    return out


def _formula_claims(th: Array, cf: Array) -> list[Claim]:
    """Eqs. (11)-(15) as printed (and as read) against the closed form ``cf`` (k, 9) [rad]
    at the drives ``th`` (k,) [rad]."""
    out: list[Claim] = []
    phys = th >= THETA_HF
    e11 = _eq11_as_printed(th[1:])
    ok11 = np.isfinite(e11)
    d11 = float(np.abs(e11[ok11] - cf[1:, 0][ok11]).max()) if ok11.any() else math.nan
    t11 = th[1:][ok11]
    out.append(
        Claim(
            "Eq. (11)-(12): θ1 = θ3 = θ4 = θ6",
            "arccos[8√3(a−b²)]/(−3 cot θ)",
            "undefined (arccos of a value outside [−1, 1]) except for θ in "
            f"[{math.degrees(t11.min()):.2f}°, {math.degrees(t11.max()):.2f}°], where "
            f"it is off by up to {math.degrees(d11):.0f}°",
            "wrong as printed; derived form below",
        )
    )
    e13 = npl.eq13_as_printed(th)
    ok13 = np.isfinite(e13)
    d13p = float(np.nanmax(np.abs(e13 - cf[:, 1])))
    d13r = float(np.abs(npl.eq13_as_read(th) - cf[:, 1]).max())
    out.append(
        Claim(
            "Eq. (13) as printed: θ2 = θ5",
            "2 arcsin(2 arcsin(θ/2))",
            f"defined only up to θ = {math.degrees(th[ok13].max()):.2f}°; off by up to "
            f"{math.degrees(d13p):.2f}° there",
            "extraction error",
        )
    )
    out.append(
        Claim(
            "Eq. (13) read: θ2 = θ5",
            "2 arcsin(2 sin(θ/2))",
            f"largest difference {_small(d13r, 4)} on [0, 60°]",
            "holds",
        )
    )
    out.append(
        Claim(
            "Eq. (14): θ7 = θ8",
            "π − PQR − θ2",
            "PQR is defined only in a lost figure",
            "not checkable; derived form below",
        )
    )
    e15 = npl.eq15_as_printed(th)
    d15 = np.abs(e15 - cf[:, 8])
    out.append(
        Claim(
            "Eq. (15): θ9",
            "−2 arcsin[2√3 cos(θ/2 + π/3) − 1]",
            f"off by up to {math.degrees(float(d15[phys].max())):.2f}° on the physical "
            f"range, {math.degrees(float(d15.max())):.2f}° on [0, 60°]; exact only when "
            "flat",
            "wrong: cos(θ/2) frozen at √3/2",
        )
    )
    return out


def _meeting_claims(lat: Any, cf: Array) -> list[Claim]:
    """Where plates F and H meet (the turning points of θ7, θ8), and the sheet's extents."""
    out: list[Claim] = []
    zero15 = 2 * math.acos(1 / (2 * S3)) - 2 * math.pi / 3  # where eq. (15)'s θ9 is zero
    # F and H, turning points.
    rng = folding_range(3, 0)
    th8 = cf[:, 7]
    stationary = int(np.sum(np.diff(np.sign(np.diff(th8))) != 0))
    out.append(
        Claim(
            "F and H meet",
            "at the turning points of θ7, θ8",
            f"F meets H at θ = {_deg(rng.interference or 0.0)} "
            f"(= 2·atan(1/(3√3)) = {_deg(THETA_HF)}), every pattern; eq. (15) would "
            f"say {math.degrees(zero15):.2f}°; θ7, θ8 have {stationary} stationary "
            "points on (0, 60°)",
            "holds (they meet); the 'turning point' is the singular point itself",
        )
    )
    # Closing claim: Y shorter, Z longer.
    X0 = lat.flat
    Xe = forward(3, 0, THETA_HF).positions[0]
    out.append(
        Claim(
            "Folding shortens Y, lengthens Z",
            "qualitative",
            f"Y extent {np.ptp(X0[:, 1]):.3f} → {np.ptp(Xe[:, 1]):.3f}, Z extent "
            f"{np.ptp(X0[:, 2]):.3f} → {np.ptp(Xe[:, 2]):.3f} (plate sides, flat → "
            "F meets H)",
            "holds",
        )
    )
    return out


def eq1_table(ns: range = range(2, 11)) -> list[tuple[int, int, int, int, bool]]:
    """(n, 2^(n-1), branches found, candidates, row-uniform) per n."""
    rows = []
    for n in ns:
        b = count_branches(n)
        rows.append((n, b.formula, b.count, b.candidates, b.row_uniform))
    return rows


def eq1_proof_table(ns: range = range(2, 21)) -> list[tuple[int, int, int, bool, int]]:
    """(n, 2^(n-1), branches proved, proved, margins checked) per n, by the first-order
    proof (kinematics.branches.prove_branches)."""
    return [(p.n, p.formula, p.count, p.proved, p.checks) for p in (prove_branches(n) for n in ns)]


def dof_rows(ns: range = range(2, 9)) -> list[tuple[int, int, int, int, int]]:
    out = []
    for n in ns:
        d = {(r.drive, r.state): r.null_dim for r in dof_table(n)}
        out.append(
            (
                n,
                d[("symmetric", "flat")],
                d[("symmetric", "folded")],
                d[("free", "flat")],
                d[("free", "folded")],
            )
        )
    return out


@dataclass(frozen=True)
class RangeRow:
    """Folding ranges of every pattern of one n: how many lock first, where ranges end."""

    n: int
    patterns: int
    lock_first: int
    end_min: float
    end_max: float
    widest: int
    earliest_lock: float | None


def range_rows(ns: range = range(2, 7), fold_limit: float = math.pi) -> list[RangeRow]:
    """Range statistics per n for plates whose creases fold to ±fold_limit (π: the paper's
    zero-thickness rigid origami)."""
    out = []
    for n in ns:
        rs = ranges(n, fold_limit=fold_limit)
        locks = [r.lock for r in rs if r.lock is not None and r.lock >= (r.interference or 0.0)]
        ends = [r.end for r in rs]
        out.append(
            RangeRow(
                n=n,
                patterns=pattern_count(n),
                lock_first=len(locks),
                end_min=min(ends),
                end_max=max(ends),
                widest=min(rs, key=lambda r: r.end).pattern,
                earliest_lock=max(locks) if locks else None,
            )
        )
    return out


@dataclass(frozen=True)
class Fig6Data:
    theta_mj: Array
    dihedral_mj: Array
    theta_num: Array
    dihedral_num: Array
    err_num: float
    err_mj: float
    contact: float | None
    stop_theta: float
    stop_detail: str


#: How far below the lock the path follower's last point may read its drive [rad]: it lands on
#: the target to its Newton tolerance, and its drive is measured from the coordinates, so on
#: one machine it reads THETA_HF and on another one bit below it.
LOCK_READ_TOL = 1e-9


def physical_path() -> tuple[FoldPath, NDArray[np.bool_]]:
    """The path follower's nine-plate fold (pattern 0) to the lock, and which of its points
    are physical (drive at or above THETA_HF, to :data:`LOCK_READ_TOL`)."""
    path = follow(lattice_mechanism(3, 0), THETA_HF)
    return path, path.drives[:, 0] >= THETA_HF - LOCK_READ_TOL


def fig6_data() -> Fig6Data:
    """Closed form, path following and MuJoCo on the nine-plate fold (pattern 0)."""
    from origami_sim.kinematics.geometry import dihedral_angles
    from origami_sim.kinematics.mechanism import lattice_mechanism_of
    from origami_sim.model.mjcf import Physical
    from origami_sim.sim.sheet import simulate_sheet

    path, keep = physical_path()
    st = forward(3, 0, path.drives[keep], "free")
    err_num = max_angle_dist(st.fold, path.fold[keep])
    # MuJoCo as `simulate --plates 9` runs it: the lattice's sheet in the one pipeline.
    phys = Physical()
    r = simulate_sheet(lattice_mechanism_of(3, 0, phys.resolve(9).fold_limit), phys=phys)
    return Fig6Data(
        theta_mj=r.gap,
        dihedral_mj=dihedral_angles(r.fold),
        theta_num=path.drives[keep, 0],
        dihedral_num=dihedral_angles(path.fold[keep]),
        err_num=err_num,
        err_mj=r.max_fold_angle_error,
        contact=r.contact_theta,
        stop_theta=float(r.gap[-1]),
        stop_detail=r.stop_detail,
    )


DERIVATION = r"""
## The nine-plate closed forms, corrected

θ is the driving gap ∠IBJ = ∠JCE (60° flat); B, C, J and the plate BCJ are fixed; t0, t1 = −1
(mountain) or +1 (valley) are the pattern's row-0 (BH, CF) and row-1 (JG) assignments. All
four patterns share these interior angles; only the signs of the fold angles change.

1. **Elevation of BH.** BI and BJ lie in the base plane with the gap θ between them; BH
   (length √3) makes 30° with both, so its elevation φ above the plane satisfies
   cos φ = cos 30° / cos(θ/2), and H = B + √3 (cos φ · b + σ sin φ · z) with b the in-plane
   bisector (at 60° + θ/2) and σ = −t0.
2. **θ2 = θ5 = 2 arcsin(2 sin(θ/2)).** I and J are each 1/2 from BH with their feet at its
   midpoint, so |IJ| = 2 sin(θ/2) = sin(θ2/2). (This is eq. 13 with its inner "arcsin" read as
   "sin".)
3. **θ1 = θ3 = θ4 = θ6 = 180° − atan2(sin φ, cos φ sin(θ/2)).** H is √3/2 from BJ; its height
   is √3 sin φ and its in-plane distance from the line BJ is √3 cos φ sin(θ/2).
4. **θ9 = 2 arcsin(1 − 3 cos(60° + θ/2)/cos(θ/2)).** H and F are each 1/2 from JG with their feet
   at its midpoint, so |HF| = sin(θ9/2), and by the mirror symmetry |HF| = −2 x_H with
   x_H = −1/2 + (3/2) cos(60° + θ/2)/cos(θ/2). Eq. (15) is this with cos(θ/2) replaced by its
   flat value √3/2. θ9 reaches 0 — F meets H — at tan(θ/2) = 1/(3√3), θ = 21.79°.
5. **θ7 = θ8 = arccos(1 − (2/√3)(G − J)_y).** In the mirror plane x = 0 let d = y_H − √3/2,
   z = z_H and e² = d² + z². G lies at e from the midpoint of HF and √3 from J, so
   G − J = (3/(2e)) (d, z)/e + s e sin ψ (−z, d)/e with cos ψ = 3/(2e²) − 1 and s = −t1. B's and
   G's feet on JH are 2 apart and both √3/2 from it, so |BG|² = 11/2 − (3/2) cos θ8, while
   |BG|² = 4 + √3 (G − J)_y.

Fold angles (FOLD convention, valley > 0) are ±(180° − θi): the diagonals BH, CF take t0, JG
takes t1, and each rhombus's lower edges (BI, BJ; CJ, CE; JH, JF) take the opposite sign of
its diagonal.
"""


def build_report(figure: Path | None = None) -> str:
    """The report's Markdown; writes the Fig. 6 PNG to ``figure`` if given."""
    eq1 = eq1_table()
    proof = eq1_proof_table()
    fig = fig6_data()
    if figure is not None:
        _fig6_figure(figure, fig)
    lines = _claims_section(nine_plate_claims(), eq1, proof, fig)
    lines += _eq1_section(eq1, proof)
    lines += _fig6_and_dof_section(fig, dof_rows())
    lines += _range_section(range_rows(), range_rows(fold_limit=DEFAULT_FOLD_LIMIT))
    return "\n".join(lines)


def _fig6_figure(figure: Path, fig: Fig6Data) -> None:
    """Fig. 6 redone as a PNG: the closed form, the path follower and MuJoCo's dihedrals."""
    from origami_sim.outputs.plot import fold_angles_figure

    fr = folding_range(3, 0, fold_limit=math.pi)
    thick = folding_range(3, 0)
    fold_angles_figure(
        figure,
        3,
        0,
        fig.theta_mj,
        fig.dihedral_mj,
        interference=fr.interference,
        contact=fig.contact,
        crease_limit=thick.crease_limit,
        numerical=(fig.theta_num, fig.dihedral_num),
        title="Fig. 6 redone: nine-plate mechanism, pattern 0",
        quantity="dihedral",
    )


def _table(columns: Sequence[str], rows: Iterable[Sequence[object]]) -> list[str]:
    """A markdown table: the header, its rule and a line per row (each cell as ``str``)."""

    def line(cells: Iterable[object]) -> str:
        return "| " + " | ".join(str(c) for c in cells) + " |"

    return [line(columns), "|" + "---|" * len(columns), *(line(r) for r in rows)]


def _claims_section(
    claims: list[Claim], eq1: list[Any], proof: list[Any], fig: Fig6Data
) -> list[str]:
    """The title and the claims table: each printed claim, Eq. (1) and Fig. 6's errors."""
    eq1_ok = all(f == c for _, f, c, _, _ in eq1)
    proof_ok = all(ok and f == c for _, f, c, ok, _ in proof)
    lines = [
        "# Paper reproduction: *A New Rigid Origami Mechanism and Motion Analysis*",
        "",
        "Generated by `python scripts/reproduce_paper.py` from the code; `tests/test_report.py`",
        "fails if this file disagrees with it. Angles in degrees; lengths in plate sides.",
        "",
        "## Claims",
        "",
        *_table(
            ("claim", "paper", "ours", "verdict"),
            [(c.claim, c.paper, c.ours, c.verdict) for c in claims],
        ),
    ]
    lines += [
        f"| Eq. (1): m = 2^(n-1) folding patterns | n = 2..10 | branches leaving the flat "
        f"state by pruned exhaustive search: "
        f"{', '.join(str(c) for _, _, c, _, _ in eq1)}; by the first-order proof, "
        f"2^(n-1) for n = 2..{proof[-1][0]} | "
        f"{'holds' if eq1_ok and proof_ok else 'fails'} |",
        f"| Fig. 6: dihedral angles vs θ | pattern 1 (the four patterns share these interior "
        f"angles) | closed form vs numerical "
        f"path following {_small(fig.err_num, 5)}, vs MuJoCo {_small(fig.err_mj)} (max over "
        f"the fold) | redone below |",
        "",
    ]
    return lines


def _eq1_section(eq1: list[Any], proof: list[Any]) -> list[str]:
    """Eq. (1) by enumeration and by the first-order proof."""
    lines = [
        "## Eq. (1), by enumeration",
        "",
        "Every choice of tent side for every rhombus is a candidate; it leaves the flat state if",
        "every rhombus can close at θ = 60° − ε (ε = 1e-2, 1e-3, 1e-4 rad, all agreeing).",
        "",
        *_table(
            ("n", "2^(n-1)", "branches found", "candidates", "one diagonal sign per row"),
            [(n, f, c, k, "yes" if u else "no") for n, f, c, k, u in eq1],
        ),
        "",
        "The probe stops being exact at n = 15 (some branches lock within 0.6° of flat, so",
        "ε = 1e-2 is past their end). The first-order proof (`kinematics.branches`) decides",
        "every candidate from the leading term of its margins, sin²ψ = ε·q + O(ε²): every",
        "row-uniform choice has q > 0 at every rhombus, and a mismatch between neighbours of a",
        "row (rows below uniform) gives q < 0 at the rhombus resting on them, so nothing else",
        "leaves flat.",
        "",
        *_table(
            ("n", "2^(n-1)", "branches proved", "proof closes", "margins checked"),
            [(n, f, c, "yes" if ok else "no", k) for n, f, c, ok, k in proof],
        ),
        "",
    ]
    return lines


def _fig6_and_dof_section(fig: Fig6Data, dof: list[Any]) -> list[str]:
    """Fig. 6 redone with the derivation of the closed forms, and the n² family's DOF."""
    lines = [
        "## Fig. 6 redone",
        "",
        "![Fig. 6 redone](img/fig6.png)",
        "",
        "Lines: the closed forms below; crosses: numerical path following on the constraint",
        "equations; circles: MuJoCo (2 mm plates, RK4, gravity). The paper's figure plots the",
        "curves down to θ = 0; for zero-thickness plates the fold ends where F meets H (dashed).",
        "Plates 2 mm thick (creases bevelled over 10 mm, fold limit ±168.58°) stop earlier: the",
        f"simulation ends at θ = {_deg(fig.stop_theta)} ({fig.stop_detail}).",
        DERIVATION,
        "## DOF of the n² family",
        "",
        "Null-space dimension of the constraint Jacobian (bars, bottom plates in their plane, the",
        "middle plate or pivot held); folded at half of pattern 0's range.",
        "",
        *_table(("n", "symmetric, flat", "symmetric, folded", "free, flat", "free, folded"), dof),
        "",
        "Folded: 1 under the symmetric drive and n − 1 under the free drive. Flat: n(n−1)/2, one",
        "out-of-plane motion per rhombus top, under both: the flat state is singular.",
        "",
    ]
    return lines


def _range_section(rng: list[Any], rng_thick: list[Any]) -> list[str]:
    """The folding range against n, zero-thickness and 2 mm plates."""
    columns = (
        "n", "patterns", "branch locks before interfering", "range ends between",
        "widest pattern", "earliest lock", "2 mm plates: range ends between",
    )  # fmt: skip
    rows = [
        (
            r.n,
            r.patterns,
            r.lock_first,
            f"{_deg(r.end_max)} – {_deg(r.end_min)}",
            r.widest,
            "-" if r.earliest_lock is None else _deg(r.earliest_lock),
            f"{_deg(t.end_max)} – {_deg(t.end_min)}",
        )
        for r, t in zip(rng, rng_thick, strict=True)
    ]
    return [
        "## Folding range against n (symmetric drive)",
        "",
        *_table(columns, rows),
        "",
        "'Range ends' is the larger of lock and first interference (plates that share no vertex",
        "intersecting, plates that share one intersecting away from it, or two vertices",
        "meeting), for zero-thickness plates as in the paper. The last column adds the crease",
        "limit of the default plates (2 mm thick, 10 mm bevels: ±168.58°, derived in",
        "`origami_sim/kinematics/lattice/interference.py`). `origami-sim analyze --plates N` lists",
        "every pattern.",
        "",
    ]
