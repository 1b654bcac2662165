"""The ``origami-sim`` command.

    origami-sim analyze --plates N [--patterns all|P,P,...] [--json]
    origami-sim angles  --plates N --pattern P --theta DEG[,DEG...] [--json]
    origami-sim angles  --plates N --pattern P --drive free --gaps DEG,...[;DEG,...] [--json]

Bad input is one line on stderr and exit status 2, never a traceback.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any, NoReturn

import numpy as np

from origami_sim.errors import OrigamiError
from origami_sim.patterns import names
from origami_sim.patterns.trilattice import (
    DRIVES,
    check_pattern,
    lattice,
    n_from_plates,
    pattern_count,
)

PROG = "origami-sim"
#: analyze lists every pattern's folding range up to this many patterns unless asked for all;
#: above n = LARGE_N only the first LARGE_N_PATTERNS (a range costs ~5 s at n = 20).
DEFAULT_RANGE_PATTERNS = 32
LARGE_N = 10
LARGE_N_PATTERNS = 4


class _Help(argparse.HelpFormatter):
    """Adds "(default: X)" to an option's help unless it says its default itself or has none
    worth saying (None, False)."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        if "default" in text or action.default in (None, False, argparse.SUPPRESS):
            return text
        if action.option_strings:
            return f"{text} (default: %(default)s)"
        return text


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:
        # One line, exit 2 (argparse would print the usage block first).
        self.exit(2, f"{self.prog}: error: {message}\n")


def _degrees_list(text: str, what: str, hi: float = 60.0) -> list[float]:
    """Comma-separated degrees in [0, hi]; no empty entries ("50,,40" is refused)."""
    parts = [v.strip() for v in text.split(",")]
    if not text.strip() or any(v == "" for v in parts):
        raise OrigamiError(
            f"{what} must be comma-separated degrees with no empty entry, got {text!r}"
        )
    try:
        vals = [float(v) for v in parts]
    except ValueError:
        raise OrigamiError(f"{what} must be comma-separated degrees, got {text!r}") from None
    for v in vals:
        if not (math.isfinite(v) and 0.0 <= v <= hi):
            raise OrigamiError(f"{what} values must be in [0, {hi:g}] degrees, got {v:g}")
    return vals


def _patterns(text: str | None, n: int) -> list[int] | None:
    count = pattern_count(n)
    if text is None:
        k = DEFAULT_RANGE_PATTERNS if n <= LARGE_N else LARGE_N_PATTERNS
        return None if count <= k else list(range(k))
    if text == "all":
        return None
    out = []
    for tok in text.split(","):
        tok = tok.strip()
        try:
            if not (tok.isascii() and tok.isdigit()):
                raise ValueError(tok)
            out.append(check_pattern(n, int(tok)))
        except ValueError:
            raise OrigamiError(
                f"--patterns takes 'all' or comma-separated integers in 0..{count - 1}, "
                f"got {text!r}"
            ) from None
    dup = sorted({p for p in out if out.count(p) > 1})
    if dup:
        raise OrigamiError(f"--patterns lists {', '.join(map(str, dup))} more than once")
    return out


def add_sheet_arguments(p: argparse.ArgumentParser) -> None:
    """A crease pattern instead of the lattice: a FOLD file or a generator."""
    p.add_argument(
        "--fold",
        "--svg",
        dest="fold",
        default=None,
        help="a crease pattern file, FOLD or SVG (told by content; instead of --plates)",
    )
    p.add_argument("--frame", type=int, default=0, help="--fold: the file frame to read")
    p.add_argument("--component", type=int, default=None, help="--fold: which piece of a sheet")
    p.add_argument(
        "--miura",
        default=None,
        help="a Miura-ori of COLSxROWS cells, e.g. 4x4 (instead of --plates)",
    )
    p.add_argument("--miura-angle", type=float, default=60.0, help="--miura: sector angle [deg]")
    p.add_argument(
        "--waterbomb", default=None, help="a waterbomb tessellation of COLSxROWS bases, e.g. 3x3"
    )
    p.add_argument(
        "--square-twist",
        type=float,
        default=None,
        metavar="DEG",
        help="a square twist of this twist angle, e.g. 30 (not rigidly foldable, bistable)",
    )
    p.add_argument("--vertex", default=None, help="one vertex with sector angles DEG,... (sum 360)")
    p.add_argument("--assign", default=None, help="--vertex: one of M/V/U per crease, e.g. MMMV")
    p.add_argument(
        "--drive-crease",
        default=None,
        help="driving creases and targets NAME=DEG,... (as many as the DOF; default: the "
        "pattern's own drive, towards edges_foldAngle where the file has them)",
    )


def sheet_from_args(args: argparse.Namespace) -> Any:
    """The Sheet the arguments name (--fold, --miura, --waterbomb, --square-twist, --vertex),
    or None for the lattice."""
    from origami_sim.patterns.generators import miura, single_vertex, square_twist, waterbomb
    from origami_sim.patterns.read import read_pattern

    kinds = ("fold", "miura", "waterbomb", "square_twist", "vertex")
    given = [k for k in kinds if getattr(args, k, None) is not None]
    flags = ["--" + k.replace("_", "-") for k in given]
    if len(given) > 1:
        raise OrigamiError("give one crease pattern: " + " or ".join(flags) + ", not several")
    if given and getattr(args, "plates", None) not in (None, "9"):
        raise OrigamiError(f"{flags[0]} replaces --plates; give one of them")
    if not given:
        return None
    if args.fold is not None:
        return read_pattern(Path(args.fold), frame=args.frame, component=args.component)
    if getattr(args, "square_twist", None) is not None:
        return square_twist(args.square_twist)
    for kind in ("miura", "waterbomb"):
        text = getattr(args, kind)
        if text is None:
            continue
        cols, x, rows = str(text).lower().partition("x")
        if not (x and cols.isdigit() and rows.isdigit()):
            raise OrigamiError(f"--{kind} takes COLSxROWS, e.g. 4x4; got {text!r}")
        if kind == "miura":
            return miura(int(cols), int(rows), args.miura_angle)
        return waterbomb(int(cols), int(rows))
    return single_vertex(_degrees_list(args.vertex, "--vertex", hi=180.0), args.assign)


def _generated_name(args: argparse.Namespace, default: str) -> str:
    """A run folder's name for a generated pattern."""
    if getattr(args, "miura", None):
        return f"miura-{args.miura}"
    if getattr(args, "waterbomb", None):
        return f"waterbomb-{args.waterbomb}"
    if getattr(args, "square_twist", None) is not None:
        return f"square-twist-{args.square_twist:g}"
    return default


def sheet_mechanism(args: argparse.Namespace, sheet: Any, fold_limit: float) -> Any:
    """The SheetMechanism of ``sheet`` with the arguments' drive."""
    from origami_sim.kinematics.folding import parse_drive_creases
    from origami_sim.kinematics.mechanism import mechanism_of

    spec = parse_drive_creases(args.drive_crease) if args.drive_crease else None
    return mechanism_of(sheet, fold_limit=fold_limit, drive_creases=spec)


def _analyze_sheet(args: argparse.Namespace, sheet: Any) -> int:
    from origami_sim.kinematics.contact import fold_limit
    from origami_sim.kinematics.folding import not_foldable_summary
    from origami_sim.kinematics.rigid import NotRigidlyFoldable

    ideal = args.thickness == 0
    phys = _physical(args) if not ideal else None
    limit = math.pi if phys is None else fold_limit(phys.thickness, phys.bevel_width)
    try:
        res = sheet_mechanism(args, sheet, limit).summary()
    except NotRigidlyFoldable as e:
        res = not_foldable_summary(sheet, e)
    if args.json:
        print(json.dumps(res))
        return 0
    d = res["dof"]
    print(
        f"{res['title'] or 'crease pattern'}: {res['plates']} plates, {res['creases']} creases, "
        f"{res['interior_vertices']} interior vertices"
    )
    folded = "-" if d["folded"] is None else d["folded"]
    print(
        f"Degrees of freedom (C - rank of the vertex closure Jacobian): flat {d['flat']}, "
        f"folded {folded}" + (" (the flat state is singular)" if res["flat_singular"] else "")
    )
    if not res["rigidly_foldable"]:
        print(f"Rigid foldability: no. {res['reason']}")
        return 0
    dr, rg = res["drive"], res["range"]
    print("Rigid foldability: yes, with every M and V crease folding with its sign")
    print(
        f"Drive ({dr['source']}): "
        + ", ".join(
            f"{c} -> {t:.2f}°" for c, t in zip(dr["creases"], dr["targets_deg"], strict=True)
        )
        + " at fold parameter 1"
    )
    if dr.get("note"):
        print(f"  ({dr['note']})")
    print(
        f"Range: ends at fold parameter {rg['end_fold']:.4f} ({rg['end_reason']}: "
        f"{rg['end_detail']}); largest fold angle there {rg['max_fold_angle_deg']:.2f}°"
    )
    return 0


def _say(args: argparse.Namespace, line: str) -> None:
    """A note on stderr (not with --json or --quiet)."""
    if not (getattr(args, "json", False) or getattr(args, "quiet", False)):
        print(f"origami-sim: {line}", file=sys.stderr)


def _compliant_analysis(args: argparse.Namespace, sheet: Any, command: str) -> int:
    """``analyze`` / ``angles`` with compliant panels (or auto on a pattern that is not
    rigidly foldable): the quasi-static bar-and-hinge solution, no MuJoCo."""
    from origami_sim.kinematics import compliant as bh
    from origami_sim.kinematics.compliant_analysis import compliant_states, compliant_summary

    if sheet is None:
        sheet = _lattice_sheet_of(args)
    if args.panels == "auto":
        from origami_sim.kinematics.mechanism import mechanism_of
        from origami_sim.kinematics.rigid import NotRigidlyFoldable

        try:
            mechanism_of(sheet)
        except NotRigidlyFoldable as e:
            _say(args, f"panels auto -> compliant ({e})")
        else:
            _say(args, "panels auto -> rigid (rigidly foldable)")
            return (
                _analyze_sheet(args, sheet) if command == "analyze" else _angles_sheet(args, sheet)
            )
    if args.thickness <= 0:
        raise OrigamiError("compliant panels need a sheet thickness > 0 (--thickness [m])")
    compliance = bh.named_compliance(args.stiffness, args.thickness, args.side, "--stiffness")
    sheet = _with_crease_targets(args, sheet)
    if command == "analyze":
        res = compliant_summary(sheet, compliance, args.fold_percent, args.fold_steps)
    else:
        if args.fold_percent is None:
            raise OrigamiError("angles --panels compliant needs --fold-percent P[,P...] in (0, 1]")
        res = compliant_states(sheet, compliance, _numbers(args.fold_percent, "--fold-percent"))
    if args.json:
        print(json.dumps(res))
        return 0
    _print_compliant(res, command)
    return 0


def _lattice_sheet_of(args: argparse.Namespace) -> Any:
    """The lattice's sheet that --plates and --pattern (angles) or one --patterns (analyze)
    name."""
    from origami_sim.patterns.trilattice import lattice_sheet

    n = n_from_plates(args.plates, min_n=2)
    if hasattr(args, "patterns"):
        pats = [0] if args.patterns is None else _patterns(args.patterns, n)
        if pats is None or len(pats) != 1:
            raise OrigamiError("compliant panels analyse one lattice pattern: --patterns P")
        return lattice_sheet(n, pats[0])
    return lattice_sheet(n, check_pattern(n, args.pattern))


def _numbers(text: str, what: str) -> list[float]:
    try:
        return [float(v) for v in str(text).split(",")]
    except ValueError:
        raise OrigamiError(f"{what} takes numbers P[,P...], got {text!r}") from None


def _print_compliant(res: dict[str, Any], command: str) -> None:
    title = res["title"] or "crease pattern"
    if command == "analyze":
        print(
            f"{title}, compliant panels (bar and hinge, quasi-static): {res['triangles']} "
            f"triangles, {res['bars']} bars, {res['creases']} creases, "
            f"{res['facet_hinges']} facet hinges"
        )
        energy = "energy [J]" if res.get("units", "SI") == "SI" else "energy [OS]"
        print(f"  {'percent':>8} {'reached':>8} {'max strain':>11} {'mean strain':>12} "
              f"{'face strain':>12} {'facet bend [deg]':>17} {energy:>11}")  # fmt: skip
        for st in res["steps"]:
            print(
                f"  {st['fold_percent']:>8.3f} {st['fold_reached']:>8.3f} "
                f"{st['max_strain']:>11.2e} {st['mean_strain']:>12.2e} "
                f"{st['max_face_strain']:>12.2e} "
                f"{st['max_facet_fold_deg']:>17.3f} {st['energy_J']:>11.3e}"
            )
        if res["solved_to"] < res["fold_target"]:
            print(
                f"  (the solution stops at {res['solved_to']:.3f}: the next step did not converge)"
            )
        return
    for st in res["states"]:
        if not st["solved"]:
            print(f"fold percent {st['fold_percent']:g}: not reached (a step did not converge)")
            continue
        print(
            f"fold percent {st['fold_percent']:g} (reached {st['fold_reached']:.4f}, "
            f"max strain {st['max_strain']:.2e}):"
        )
        print(f"  {'crease':<9} {'fold [deg]':>11}")
        for name, c in st["creases"].items():
            print(f"  {name:<9} {c['fold_angle_deg']:>11.4f}")


def _fmt(x: float | None, nd: int = 2) -> str:
    return "-" if x is None else f"{x:.{nd}f}"


def _pattern_or_compliant(args: argparse.Namespace, command: str) -> tuple[Any, int | None]:
    """The crease pattern the arguments name (None: the lattice) and, where its panels are
    compliant, ``command``'s answer for them already given (its exit status; else None)."""
    sheet = sheet_from_args(args)
    if sheet is None and args.plates is None:
        raise OrigamiError(
            f"{command} needs --plates N² or a crease pattern (--fold, --miura, --vertex)"
        )
    if args.panels == "rigid":
        if args.stiffness != "sheet" or args.crease_target is not None:
            raise OrigamiError(
                f"--stiffness and --crease-target are compliant panels' (--panels compliant or "
                f"auto); {command} with rigid panels takes neither"
            )
        return sheet, None
    if sheet is None and args.panels == "auto":
        _say(args, "panels auto -> rigid (every lattice pattern folds rigidly)")
        return sheet, None
    return sheet, _compliant_analysis(args, sheet, command)


def cmd_analyze(args: argparse.Namespace) -> int:
    from origami_sim.kinematics.contact import fold_limit
    from origami_sim.kinematics.lattice.analysis import analyze

    sheet, compliant = _pattern_or_compliant(args, "analyze")
    if compliant is not None:
        return compliant
    if sheet is not None:
        return _analyze_sheet(args, sheet)
    n = n_from_plates(args.plates)
    pats = _patterns(args.patterns, n)
    # --thickness 0: the paper's zero-thickness rigid origami (no crease limit).
    ideal = args.thickness == 0
    phys = _physical(args) if not ideal else None
    limit = math.pi if phys is None else fold_limit(phys.thickness, phys.bevel_width)
    res = analyze(n, pats, limit)
    if args.json:
        print(json.dumps(res))
        return 0
    _print_lattice_analysis(res, n, phys)
    if pats is not None and len(pats) < pattern_count(n):
        print(f"  ({len(pats)} of {pattern_count(n)} patterns; --patterns all for every one)")
    return 0


def _print_lattice_analysis(res: dict[str, Any], n: int, phys: Any) -> None:
    """``analyze --plates N`` as text: DOF, the paper's Jacobian, eq. (1), folding ranges."""
    d = res["dof"]
    sh = res["jacobian_shapes"]
    print(
        f"{n * n}-plate mechanism (n = {n}): {res['vertices']} vertices, "
        f"{res['creases']} creases, {res['rhombi']} rhombi"
    )
    print(
        "\nDegrees of freedom (null-space dimension of the constraint Jacobian, "
        f"rank tolerance {res['rank_rtol']:g}·σ_max):"
    )
    print(f"  {'drive':<10} {'Jacobian':>10} {'flat':>6} {'folded':>7}")
    for drive in DRIVES:
        shape = "x".join(str(v) for v in sh[drive]["folded"])
        print(f"  {drive:<10} {shape:>10} {d[drive]['flat']:>6} {d[drive]['folded']:>7}")
    if "paper_jacobian" in res:
        pj = res["paper_jacobian"]
        print(
            f"\nPaper's Jacobian (eq. 2-4): {pj['shape'][0]}x{pj['shape'][1]}, null space "
            f"{pj['null_dim_folded']} folded (θ = {pj['folded_theta_deg']:g}°), "
            f"{pj['null_dim_flat']} flat"
        )
    p = res["patterns"]
    tents = f"2^{p['candidates'].bit_length() - 1} tent choices"
    if p["proved"]:
        line = (
            f"{p['count']} branches leave the flat state, proved by first-order analysis of "
            f"all {tents} (one diagonal sign per row)"
        )
    else:
        line = f"the first-order proof does not close: {p['proof_detail']}"
    if p["enumerated"] is not None:
        line += f"; enumerated at finite ε: {p['enumerated']}"
    print(f"\nFolding patterns: eq. (1) 2^(n-1) = {p['formula']}; {line}")
    plates = (
        "zero-thickness plates (no crease limit)"
        if phys is None
        else f"plates {phys.thickness * 1e3:g} mm thick with {phys.bevel_width * 1e3:g} mm "
        f"bevels: creases fold to ±{res['fold_limit_deg']:.2f}°"
    )
    print(f"\nFolding range under the symmetric drive (θ going down from 60°), {plates}:")
    print(
        f"  {'pattern':>7} {'lock':>8} {'interference':>13} {'crease limit':>13} {'end':>8}  what"
    )
    for r in res["ranges"]:
        what = r["detail"] or ""
        if r["end_reason"] == "crease limit":
            what = f"crease {r['crease_limit_crease']} at its limit"
        elif r["end_reason"] == "lock":
            what = "the branch locks"
        print(
            f"  {r['pattern']:>7} {_fmt(r['lock_deg']):>8} "
            f"{_fmt(r['interference_deg']):>13} {_fmt(r['crease_limit_deg']):>13} "
            f"{_fmt(r['end_deg']):>8}  {r['end_reason'] or '-'}: {what}"
        )


def _state_json(lat: Any, st: Any, i: int, theta_deg: float | None) -> dict[str, Any]:
    cp = lat.crease_pattern
    exists = bool(st.exists[i])
    out: dict[str, Any] = {
        "theta_deg": theta_deg,
        "gaps_deg": [math.degrees(g) for g in st.gaps[i]],
        "exists": exists,
    }
    if exists:
        out["vertices"] = {
            name: [float(c) for c in st.positions[i, v]] for v, name in enumerate(cp.vertex_names)
        }
        out["creases"] = {
            name: {
                "fold_angle_deg": math.degrees(float(st.fold[i, c])),
                "dihedral_deg": math.degrees(float(st.dihedral[i, c])),
            }
            for c, name in enumerate(cp.crease_names)
        }
    else:
        out["vertices"] = None
        out["creases"] = None
    return out


def _angles_sheet(args: argparse.Namespace, sheet: Any) -> int:
    from origami_sim.kinematics import rigid
    from origami_sim.kinematics.contact import DEFAULT_FOLD_LIMIT

    if args.at is None:
        raise OrigamiError("--at T[,T...] (fold parameters in [0, 1]) is required with a pattern")
    try:
        ts = [float(v) for v in args.at.split(",")]
    except ValueError:
        raise OrigamiError(
            f"--at takes fold parameters T[,T...] in [0, 1], got {args.at!r}"
        ) from None
    if not all(math.isfinite(t) and 0 <= t <= 1 for t in ts):
        raise OrigamiError(f"--at values must be in [0, 1] (fold parameters), got {args.at!r}")
    mech = sheet_mechanism(args, sheet, DEFAULT_FOLD_LIMIT)
    states = []
    for t in ts:
        ok = t <= mech.path.end_t
        st: dict[str, Any] = {"fold": t, "exists": bool(ok)}
        if ok:
            rho = mech.at(t)
            X = rigid.positions(mech.rigid, rho)
            st["vertices"] = [[float(v) for v in p] for p in X]
            st["creases"] = {
                n: {"fold_angle_deg": math.degrees(float(a))}
                for n, a in zip(mech.names, rho, strict=True)
            }
            st["loop_gap"] = rigid.loop_gap(mech.rigid, rho)
        states.append(st)
    res = {"title": sheet.title, "drive": list(mech.driving_names), "states": states}
    if args.json:
        print(json.dumps(res))
        return 0
    for st in states:
        if not st["exists"]:
            print(
                f"fold {st['fold']:g}: outside the motion [0, {mech.path.end_t:.4f}] "
                f"({mech.path.end_reason})"
            )
            continue
        print(f"fold {st['fold']:g} (loop gap {st['loop_gap']:.1e}):")
        _print_creases(st["creases"])
    return 0


def cmd_angles(args: argparse.Namespace) -> int:
    from origami_sim.kinematics.lattice.forward import forward

    sheet, compliant = _pattern_or_compliant(args, "angles")
    if compliant is not None:
        return compliant
    if args.panels == "rigid" and args.fold_percent is not None:
        raise OrigamiError(
            "--fold-percent is compliant panels' (--panels compliant); rigid "
            "panels take --at T (a pattern) or --theta / --gaps (the lattice)"
        )
    if sheet is not None:
        return _angles_sheet(args, sheet)
    n = n_from_plates(args.plates)
    pattern = check_pattern(n, args.pattern)
    lat = lattice(n)
    if args.drive == "symmetric":
        if args.gaps is not None:
            raise OrigamiError("--gaps is for --drive free; the symmetric drive takes --theta")
        if args.theta is None:
            raise OrigamiError("--theta DEG[,DEG...] is required with the symmetric drive")
        thetas = _degrees_list(args.theta, "--theta")
        st = forward(n, pattern, np.radians(thetas))
        labels: list[float | None] = list(thetas)
    else:
        if args.gaps is None:
            raise OrigamiError(f"--drive free needs --gaps with {n - 1} value(s) per state")
        states = [_degrees_list(s, "--gaps") for s in args.gaps.split(";")]
        for s in states:
            if len(s) != n - 1:
                raise OrigamiError(
                    f"--gaps needs {n - 1} value(s) per state for n = {n} (one per pivot), "
                    f"got {len(s)}"
                )
        st = forward(n, pattern, np.radians(np.array(states).reshape(len(states), n - 1)), "free")
        labels = [None] * len(states)
    res = {
        "n": n,
        "pattern": pattern,
        "drive": args.drive,
        "states": [_state_json(lat, st, i, t) for i, t in enumerate(labels)],
    }
    if args.json:
        print(json.dumps(res))
        return 0
    for s in res["states"]:
        head = (
            f"θ = {s['theta_deg']:g}°"
            if s["theta_deg"] is not None
            else "gaps = " + ", ".join(f"{g:g}°" for g in s["gaps_deg"])
        )
        if not s["exists"]:
            print(f"{head}: the branch of pattern {pattern} does not exist here (locked)")
            continue
        print(f"{head}:")
        print(f"  {'vertex':<7} {'x':>9} {'y':>9} {'z':>9}")
        for name, (x, y, z) in s["vertices"].items():
            print(f"  {name:<7} {x:>9.5f} {y:>9.5f} {z:>9.5f}")
        _print_creases(s["creases"], dihedral=True)
    return 0


def _print_creases(creases: dict[str, dict[str, float]], dihedral: bool = False) -> None:
    """A state's crease table: each fold angle [deg] (and dihedral, with ``dihedral``)."""
    extra = f" {'dihedral [deg]':>15}" if dihedral else ""
    print(f"  {'crease':<9} {'fold [deg]':>11}{extra}")
    for name, c in creases.items():
        extra = f" {c['dihedral_deg']:>15.4f}" if dihedral else ""
        print(f"  {name:<9} {c['fold_angle_deg']:>11.4f}{extra}")


def _physical(args: argparse.Namespace) -> Any:
    """The plates' Physical from --side, --thickness, --bevel (validated, one-line errors)."""
    from origami_sim.model.mjcf import Physical

    return Physical(side=args.side, thickness=args.thickness, bevel=args.bevel)


def _add_panels_option(p: argparse.ArgumentParser, compliant: str) -> None:
    """--panels rigid|compliant|auto (of any pattern, the lattice's too)."""
    p.add_argument(
        "--panels",
        choices=("rigid", "compliant", "auto"),
        default="rigid",
        help=f"the panels of any pattern, the lattice's too: rigid plates, compliant "
        f"({compliant}: panels that bend a little), or auto (rigid where the pattern is "
        "rigidly foldable, else compliant)",
    )


def _add_stiffness_option(p: argparse.ArgumentParser) -> None:
    """--stiffness and --crease-target, the same for MuJoCo's compliant runs and the
    quasi-static solution."""
    p.add_argument(
        "--stiffness",
        choices=names.STIFFNESS,
        default="sheet",
        help="compliant panels' stiffness: from the sheet's thickness and modulus, or "
        "Origami Simulator's default axial / crease / panel settings (its units)",
    )
    p.add_argument(
        "--crease-target",
        default=None,
        metavar="NAME=DEG[,...]",
        help="compliant panels: per-crease target fold angles [deg, valley > 0] in place of "
        "the file's (each crease's rest angle is the fold percent x its target)",
    )


def _with_crease_targets(args: argparse.Namespace, sheet: Any) -> Any:
    """``sheet`` with --crease-target's targets, where given."""
    if getattr(args, "crease_target", None) is None:
        return sheet
    from origami_sim.kinematics.folding import parse_named_angles

    return sheet.with_fold_angles(parse_named_angles(args.crease_target, "--crease-target", True))


def _add_panels_arguments(p: argparse.ArgumentParser, percents: str) -> None:
    """--panels, and the fold percent(s) of compliant panels (``analyze``: one, with steps;
    ``angles``: a list)."""
    _add_panels_option(p, "the quasi-static bar-and-hinge solution")
    _add_stiffness_option(p)
    if percents == "one":
        p.add_argument(
            "--fold-percent", type=float, default=1.0,
            help="compliant panels: the fold percent to reach (rest angles = percent x targets)",
        )  # fmt: skip
        p.add_argument("--fold-steps", type=int, default=10, help="compliant panels: steps")
    else:
        p.add_argument(
            "--fold-percent", default=None,
            help="compliant panels: fold percents P[,P...] in (0, 1] (solved folding from flat)",
        )  # fmt: skip
        p.add_argument("--side", type=float, default=0.1, help="compliant panels: side [m]")
        p.add_argument(
            "--thickness", type=float, default=0.002, help="compliant panels: thickness [m]"
        )


def _add_plate_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--side", type=float, default=0.1, help="plate side [m], 0.001..10")
    p.add_argument(
        "--thickness",
        type=float,
        default=0.002,
        help="plate thickness [m], 1e-4..0.2 of the side (with --bevel it sets the fold "
        "limit; analyze also takes 0: zero-thickness plates)",
    )
    p.add_argument(
        "--bevel",
        type=float,
        default=None,
        help="bevel width along each crease [m], 0.01..0.2 of the side (default: side / 10); "
        "creases fold to ±(180° - 2·atan(thickness / 2·bevel))",
    )


def cmd_simulate(args: argparse.Namespace) -> int:
    from origami_sim.outputs.render import choose_gl_backend

    choose_gl_backend()  # before mujoco is imported: headless EGL, else OSMesa
    from origami_sim.app.job import JobOptions, run_job

    if getattr(args, "panels", "rigid") == "rigid" and (
        args.compliant_model != "panels" or args.stiffness != "sheet" or args.crease_target
    ):
        raise OrigamiError(
            "--compliant-model, --stiffness and --crease-target are compliant panels' (--panels "
            "compliant or auto); rigid panels take --thickness, --side and --density"
        )
    sheet = sheet_from_args(args)
    if sheet is not None:
        return _simulate_sheet(args, sheet)
    n = n_from_plates(args.plates, min_n=2)
    panels = getattr(args, "panels", "rigid")
    if panels == "compliant":
        # The lattice is one crease pattern among others: its sheet, with panels that bend.
        from origami_sim.patterns.trilattice import lattice_sheet

        sheet = lattice_sheet(n, check_pattern(n, args.pattern))
        return _simulate_compliant(args, sheet, True, f"{n * n}-p{args.pattern}")
    if panels == "auto" and not (args.quiet or args.json):
        print(
            "origami-sim: panels auto -> rigid (every lattice pattern folds rigidly)",
            file=sys.stderr,
        )
    theta_end = None
    if args.theta_end is not None:
        vals = _degrees_list(args.theta_end, "--theta-end")
        if len(vals) != 1:
            raise OrigamiError("--theta-end takes one angle in degrees")
        theta_end = math.radians(vals[0])
    opt = JobOptions(
        n=n,
        pattern=check_pattern(n, args.pattern),
        drive=args.drive,
        theta_end=theta_end,
        duration=args.duration,
        seed=args.seed,
        **_run_options(args),
    )
    code, _ = run_job(opt)
    return code


def _run_options(args: argparse.Namespace) -> dict[str, Any]:
    """The options the lattice's and a crease pattern's main job share (plates, physics,
    outputs)."""
    from origami_sim.outputs.render import VideoSettings

    return {
        "side": args.side,
        "thickness": args.thickness,
        "density": args.density,
        "bevel": args.bevel,
        "timestep": args.timestep,
        "gravity": not args.no_gravity,
        "integrator": args.integrator,
        "servo_hz": args.servo_hz,
        "servo_damping": args.servo_damping,
        "out": None if args.out is None else Path(args.out),
        "video": not args.no_video,
        "video_settings": VideoSettings(args.width, args.height, args.fps, args.camera),
        "quiet": args.quiet,
        "json": args.json,
    }


def _simulate_sheet(args: argparse.Namespace, sheet: Any) -> int:
    from origami_sim.app.sheet_job import job_mechanism, run_sheet_job

    if args.pattern != 0 or args.drive != "symmetric" or args.theta_end is not None:
        raise OrigamiError(
            "--pattern, --drive and --theta-end are the lattice's; a crease pattern takes "
            "--drive-crease NAME=DEG,... and --fold-end T"
        )
    panels = getattr(args, "panels", "rigid")
    if panels == "compliant":
        return _simulate_compliant(args, sheet, None)
    opt = _sheet_job_options(args, sheet)
    mech = None
    if panels == "auto":
        from origami_sim.kinematics.rigid import NotRigidlyFoldable

        try:
            mech = job_mechanism(opt)
        except NotRigidlyFoldable as e:
            if not (args.quiet or args.json):
                print(f"origami-sim: panels auto -> compliant ({e})", file=sys.stderr)
            return _simulate_compliant(args, sheet, False)
        if args.crease_target is not None:
            raise OrigamiError(
                "--crease-target is compliant panels': this pattern is rigidly foldable, so "
                "--panels auto folds it rigidly (driven by --drive-crease NAME=DEG); "
                "--panels compliant folds it with panels that bend to your targets"
            )
        if not (args.quiet or args.json):
            print("origami-sim: panels auto -> rigid (rigidly foldable)", file=sys.stderr)
    code, _ = run_sheet_job(opt, mech)
    return code


def _sheet_job_options(args: argparse.Namespace, sheet: Any) -> Any:
    """The crease-pattern job's options from the simulate arguments."""
    from origami_sim.app.sheet_job import SheetJobOptions
    from origami_sim.kinematics.folding import parse_drive_creases

    fold_end = None
    if args.fold_end is not None:
        try:
            fold_end = float(args.fold_end)
        except ValueError:
            raise OrigamiError(
                f"--fold-end takes a fold parameter, got {args.fold_end!r}"
            ) from None
    name = Path(args.fold).stem if args.fold else _generated_name(args, "vertex")
    return SheetJobOptions(
        sheet=sheet,
        drive_creases=parse_drive_creases(args.drive_crease) if args.drive_crease else None,
        fold_end=fold_end,
        duration=None if args.duration == DEFAULT_DURATION else args.duration,
        **_run_options(args),
        name="".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in name),
    )


def _simulate_compliant(
    args: argparse.Namespace, sheet: Any, rigid: bool | None, name: str | None = None
) -> int:
    from origami_sim.app.compliant_job import CompliantJobOptions, run_compliant_job

    if args.fold_end is not None or args.drive_crease is not None:
        raise OrigamiError(
            "--fold-end and --drive-crease are rigid panels'; compliant panels take "
            "--fold-percent P (0..1] and --fold-steps N"
        )
    if args.drive != "symmetric" or args.theta_end is not None:
        raise OrigamiError(
            "--drive and --theta-end are the rigid lattice's; compliant panels take "
            "--fold-percent P (0..1] and --fold-steps N"
        )
    sheet = _with_crease_targets(args, sheet)
    if name is None:
        name = Path(args.fold).stem if args.fold else _generated_name(args, "sheet")
    opt = CompliantJobOptions(
        sheet=sheet,
        fold_end=args.fold_percent,
        steps=args.fold_steps,
        side=args.side,
        thickness=args.thickness,
        density=args.density,
        gravity=False,
        formulation=args.compliant_model,
        stiffness=args.stiffness,
        out=None if args.out is None else Path(args.out),
        quiet=args.quiet,
        json=args.json,
        video=not args.no_video,
        name="".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in name) + "-compliant",
        rigidly_foldable=rigid,
    )
    code, _ = run_compliant_job(opt)
    return code


#: The lattice job's ramp time [s]; a crease pattern left at it ramps at its quasi-static rate.
DEFAULT_DURATION = 4.0


def _add_compliant_run_options(s: argparse.ArgumentParser) -> None:
    """--panels and the compliant panels' options of a MuJoCo run."""
    _add_panels_option(s, "the bar-and-hinge model in MuJoCo")
    s.add_argument(
        "--fold-percent",
        type=float,
        default=1.0,
        help="compliant panels: the fold percent to reach (rest angles = percent x targets)",
    )
    s.add_argument(
        "--fold-steps", type=int, default=20, help="compliant panels: fold-percent steps"
    )
    s.add_argument(
        "--compliant-model",
        choices=names.COMPLIANT_MODELS,
        default="panels",
        help="compliant panels in MuJoCo: rigid triangles on spring hinges (panels), or "
        "Origami Simulator's formulation, nodes as bodies and bars as springs (nodes: "
        "linear cost per step, for large sheets; best with --stiffness origami-simulator)",
    )
    _add_stiffness_option(s)


def add_simulate_arguments(s: argparse.ArgumentParser) -> None:
    """The main job's options (shared with scripts/simulate.py)."""
    s.add_argument("--plates", default="9", help="plate count n²: 4, 9, 16, ..., 400")
    add_sheet_arguments(s)
    s.add_argument(
        "--fold-end",
        default=None,
        help="a crease pattern's fold parameter to reach (default: the end of its motion)",
    )
    _add_compliant_run_options(s)
    s.add_argument("--pattern", type=int, default=0, help="folding pattern 0..2^(n-1)-1")
    s.add_argument("--drive", choices=DRIVES, default="symmetric", help="driving mode")
    s.add_argument(
        "--theta-end",
        default=None,
        help="target drive angle [deg] in [0, 58] (the run starts at 58°; default: the end "
        "of the pattern's folding range, where plates meet or it locks)",
    )
    s.add_argument(
        "--duration",
        type=float,
        default=4.0,
        help="ramp time from home to the target [s of simulated time]",
    )
    s.add_argument(
        "--seed",
        type=int,
        default=0,
        help="seed >= 0 of the initial joint-velocity noise (1e-3 rad/s)",
    )
    _add_plate_arguments(s)
    s.add_argument("--density", type=float, default=700.0, help="plate density [kg/m³], 1..25000")
    s.add_argument(
        "--timestep",
        type=float,
        default=None,
        help="MuJoCo timestep [s], 1e-6..0.01 (default: 0.00025 up to 144 plates, 0.0001 above)",
    )
    s.add_argument("--no-gravity", action="store_true", help="switch gravity off")
    s.add_argument(
        "--integrator",
        choices=names.INTEGRATORS,
        default=None,
        help="MuJoCo integrator (default: rk4 up to 144 plates, euler above, as fast and as "
        "tight there; implicitfast left its branch at n = 5: see the README)",
    )
    s.add_argument(
        "--servo-hz", type=float, default=10.0, help="drive servo natural frequency [Hz], 0.1..1000"
    )
    s.add_argument(
        "--servo-damping", type=float, default=1.0, help="drive servo damping ratio, 0.01..100"
    )
    s.add_argument(
        "--out",
        default=None,
        help="output folder, new or empty (default: runs/<plates>-p<pattern>-<time>-<id>)",
    )
    s.add_argument("--width", type=int, default=640, help="video width [px], even, 16..1280")
    s.add_argument("--height", type=int, default=480, help="video height [px], even, 16..960")
    s.add_argument("--fps", type=int, default=30, help="video frame rate")
    s.add_argument("--camera", default="overview", help="camera: overview, top or side")
    s.add_argument("--no-video", action="store_true", help="skip rendering (no mp4/gif)")
    s.add_argument("--quiet", action="store_true", help="print nothing but errors")
    s.add_argument("--json", action="store_true", help="print the summary as one JSON object")


def cmd_sweep(args: argparse.Namespace) -> int:
    from origami_sim.app.sweep import PARAMETERS, SweepSpec, parse_values, run_sweep
    from origami_sim.outputs.outdir import default_name

    spec = SweepSpec(swept={}) if args.config is None else SweepSpec.from_toml(Path(args.config))
    for name in PARAMETERS:
        text = getattr(args, name, None)
        if text is None:
            continue
        vals = parse_values(name, text)
        if name in spec.swept or name in spec.fixed:
            raise OrigamiError(f"--{name.replace('_', '-')} is given both here and in --config")
        if len(vals) == 1:
            spec.fixed[name] = vals[0]
        else:
            spec.swept[name] = vals
    for switch, name in (("no_video", "video"), ("no_gravity", "gravity")):
        if getattr(args, switch, False):
            if getattr(args, name, None) is not None or name in spec.swept:
                raise OrigamiError(f"--{switch.replace('_', '-')} and --{name} contradict")
            spec.fixed[name] = False
    if args.samples is not None:
        spec.samples = args.samples
        spec.sample_seed = args.sample_seed
    out = Path(args.out) if args.out else Path("sweeps") / default_name("sweep")
    rows = run_sweep(
        spec,
        out,
        jobs=args.jobs,
        ray=args.ray,
        resume=args.resume,
        stream=None if args.quiet else sys.stderr,
    )
    bad = [r for r in rows if r["status"] != "passed"]
    if not args.quiet:
        print(
            f"{len(rows)} points: {len(rows) - len(bad)} passed, {len(bad)} failed or invalid; "
            f"table {out / 'results.csv'}, figure {out / 'summary.png'}"
        )
    return 0


def cmd_pattern(args: argparse.Namespace) -> int:
    from origami_sim.patterns.generators import (
        hypar,
        map_fold,
        miura,
        single_vertex,
        square_twist,
        waterbomb,
    )
    from origami_sim.patterns.read import read_pattern

    if args.kind in ("check", "convert"):
        if args.file is None:
            raise OrigamiError(
                f"pattern {args.kind} needs a FOLD or SVG file: "
                f"origami-sim pattern {args.kind} FILE"
                + (" -o OUT.fold" if args.kind == "convert" else "")
            )
        if args.kind == "convert" and args.output is None:
            raise OrigamiError("pattern convert needs -o OUT.fold: the FOLD file to write")
        sheet = read_pattern(Path(args.file), frame=args.frame, component=args.component)
    elif args.kind == "miura":
        sheet = miura(args.cols, args.rows, args.angle, args.a, args.b)
    elif args.kind == "waterbomb":
        sheet = waterbomb(args.cols, args.rows, args.angle)
    elif args.kind == "square-twist":
        sheet = square_twist(args.twist, args.size)
    elif args.kind == "hypar":
        sheet = hypar(args.rings, args.triangulated)
    elif args.kind == "map":
        sheet = map_fold(args.cols, args.rows)
    elif args.kind == "lattice":
        from origami_sim.patterns.trilattice import lattice_sheet

        n = n_from_plates(args.plates, min_n=2)
        sheet = lattice_sheet(n, check_pattern(n, args.pattern))
    else:
        sectors = _degrees_list(args.sectors or "", "--sectors", hi=180.0)
        sheet = single_vertex(sectors, args.assign)
    counts = {a: sheet.assignment.count(a) for a in "BMVFUC" if a in sheet.assignment}
    sides = sorted({len(f) for f in sheet.faces})
    summary = {
        "title": sheet.title,
        "vertices": len(sheet.vertices),
        "edges": len(sheet.edges),
        "faces": len(sheet.faces),
        "face_sides": sides,
        "plates": len(sheet.plates()),
        "assignments": counts,
    }
    if args.output is not None:
        out = Path(args.output)
        if out.exists() and out.is_dir():
            raise OrigamiError(f"-o {out} is a folder; give a file name ending in .fold")
        try:
            sheet.write(out)
        except OSError as e:
            raise OrigamiError(f"-o {out} cannot be written: {e.strerror or e}") from None
        summary["file"] = str(out)
    if args.json:
        print(json.dumps(summary))
    else:
        print(
            f"{sheet.title or 'crease pattern'}: {summary['vertices']} vertices, "
            f"{summary['edges']} edges, {summary['faces']} faces ({'/'.join(map(str, sides))}"
            f"-gons) = {summary['plates']} rigid plates; assignments "
            + ", ".join(f"{k} {v}" for k, v in counts.items())
            + (f"; wrote {summary['file']}" if "file" in summary else "")
        )
    return 0


def _sheet_run(folder: Path) -> bool:
    """Whether a run folder is a crease pattern's (its summary has no lattice n)."""
    try:
        s = json.loads((folder / "summary.json").read_text())
    except (OSError, ValueError) as e:
        raise OrigamiError(f"{folder} is not a run folder of origami-sim simulate ({e})") from None
    return s.get("n") is None


def _compliant_run(folder: Path) -> bool:
    """Whether a run folder is one with compliant panels (after :func:`_sheet_run`)."""
    s = json.loads((folder / "summary.json").read_text())
    return bool(s.get("panels") == "compliant")


def cmd_view(args: argparse.Namespace) -> int:
    import functools
    import time

    from origami_sim.outputs.render import choose_gl_backend

    choose_gl_backend()
    from origami_sim.app.viewer import Viewer

    if not (isinstance(args.port, int) and 1 <= args.port <= 65535):
        raise OrigamiError(f"--port must be in 1..65535, got {args.port}")
    sheet = sheet_from_args(args)
    sheet_run: Path | None = None
    pb: Any
    if sheet is not None:
        from origami_sim.app.viewer import SheetViewer
        from origami_sim.kinematics.folding import parse_drive_creases

        spec = parse_drive_creases(args.drive_crease) if args.drive_crease else None
        make: Any = functools.partial(
            SheetViewer, sheet, spec, host=args.host, port=args.port, fast_render=args.fast_render
        )
        pb = None
    elif args.run is not None and _sheet_run(Path(args.run)) and _compliant_run(Path(args.run)):
        from origami_sim.app.compliant_viewer import CompliantViewer

        make = functools.partial(
            CompliantViewer, Path(args.run), host=args.host, port=args.port,
            fast_render=args.fast_render,
        )  # fmt: skip
        pb = None
    elif args.run is not None and _sheet_run(Path(args.run)):
        from origami_sim.app.viewer import SheetViewer
        from origami_sim.patterns.read import read_pattern

        # The run's fold.fold holds the pattern as read (frame 0) and the folded frames.
        sheet_run = Path(args.run)
        make = functools.partial(
            SheetViewer, read_pattern(sheet_run / "fold.fold"), None, host=args.host,
            port=args.port, fast_render=args.fast_render,
        )  # fmt: skip
        pb = None
    else:
        if args.run is not None:
            n, pattern, pb = Viewer.run_playback(Path(args.run))
        else:
            n, pattern, pb = n_from_plates(args.plates, min_n=2), args.pattern, None
            check_pattern(n, pattern)
        make = functools.partial(
            Viewer, n, pattern, host=args.host, port=args.port, fast_render=args.fast_render
        )
    try:
        viewer = make()
    except OSError as e:
        raise OrigamiError(f"cannot serve on {args.host}:{args.port}: {e.strerror or e}") from None
    if sheet_run is not None:
        pb = viewer.run_playback(sheet_run, viewer.mech)
    if pb is not None:
        viewer.load_playback(pb)
    print(f"origami-sim view: {viewer.url}  (Ctrl-C to stop)", flush=True)
    if not args.fast_render:
        # Shadows and reflections cost ~2/3 of a frame in software WebGL (benchmark.py).
        print(
            "  a browser without a GPU (the page says 'Software WebGL rendering detected') "
            "moves faster with 'fast rendering' ticked, or --fast-render",
            flush=True,
        )
    if args.open:
        import webbrowser

        webbrowser.open(viewer.url)
    try:
        while True:
            time.sleep(1.0)
    finally:
        viewer.stop()


def _add_pattern_parser(sub: Any) -> None:
    """``origami-sim pattern KIND``: one subcommand per generator, each with its own help."""
    t = sub.add_parser(
        "pattern",
        help="crease patterns: generate one (miura, waterbomb, square-twist, hypar, map, vertex, "
        "lattice), check or "
        "convert a file",
        description="Generate a crease pattern, check a FOLD or SVG file, or convert one to "
        "FOLD. 'origami-sim pattern KIND --help' lists each kind's options.",
        formatter_class=_Help,
    )
    kinds = t.add_subparsers(dest="kind", required=True, metavar="KIND", parser_class=_Parser)

    def kind(name: str, text: str) -> argparse.ArgumentParser:
        k = kinds.add_parser(name, help=text, description=text, formatter_class=_Help)
        k.set_defaults(func=cmd_pattern)
        return k

    m = kind("miura", "a Miura-ori sheet of parallelogram cells")
    m.add_argument("--cols", type=int, default=4, help="cells along the straight lines")
    m.add_argument("--rows", type=int, default=4, help="cells along the zigzags")
    m.add_argument("--angle", type=float, default=60.0, help="sector angle [deg], in (0, 90)")
    m.add_argument("--a", type=float, default=1.0, help="cell side along the rows")
    m.add_argument("--b", type=float, default=1.0, help="cell side along the zigzags")
    w = kind("waterbomb", "a waterbomb tessellation of square cells")
    w.add_argument("--cols", type=int, default=4, help="cells across")
    w.add_argument("--rows", type=int, default=4, help="cells up")
    w.add_argument("--angle", type=float, default=45.0, help="the diagonals' angle [deg]")
    st = kind("square-twist", "a square twist: not rigidly foldable, bistable")
    st.add_argument("--twist", type=float, default=30.0, help="the pleats' twist [deg], (0, 45)")
    st.add_argument("--size", type=float, default=3.0, help="sheet half-side (central square 1)")
    hy = kind("hypar", "the pleated hyperbolic paraboloid: concentric squares and diagonals")
    hy.add_argument("--rings", type=int, default=4, help="concentric squares, the boundary's too")
    hy.add_argument(
        "--triangulated", action="store_true",
        help="split every ring's trapezoids by unassigned diagonals, as Origami Simulator draws it",
    )  # fmt: skip
    mp = kind("map", "a map fold: a grid of square panels, not rigidly foldable")
    mp.add_argument("--cols", type=int, default=4, help="panels across")
    mp.add_argument("--rows", type=int, default=4, help="panels up")
    v = kind("vertex", "one vertex with the given sector angles")
    v.add_argument("--sectors", default=None, help="sector angles DEG,... (sum 360)")
    v.add_argument("--assign", default=None, help="one of M/V/U per crease, e.g. MMMV")
    lat = kind("lattice", "the n²-plate lattice's folding pattern as a crease pattern")
    lat.add_argument("--plates", default="9", help="plate count n²: 4, 9, 16, ..., 400")
    lat.add_argument("--pattern", type=int, default=0, help="folding pattern in [0, 2^(n-1))")
    c = kind("check", "read a FOLD or SVG crease pattern and say what it holds")
    cv = kind("convert", "read a FOLD or SVG crease pattern and write it as FOLD (-o)")
    for k in (c, cv):
        k.add_argument("file", nargs="?", default=None, help="the FOLD or SVG file to read")
        k.add_argument("--frame", type=int, default=0, help="FOLD: the file frame to read")
        k.add_argument("--component", type=int, default=None, help="which piece of a sheet")
    for k in (m, w, st, hy, mp, v, lat, c, cv):
        k.add_argument("-o", "--output", default=None, help="write the pattern to this .fold file")
        k.add_argument("--json", action="store_true", help="one JSON object on stdout")


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(
        prog=PROG,
        description="Reference simulator for rigid origami: any crease pattern "
        "(FOLD and SVG files, generators, the n²-plate lattice), its kinematics, MuJoCo "
        "simulation checked against it, exports, envs and sweeps.",
    )
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    _add_analyze_parser(sub)
    _add_angles_parser(sub)
    s = sub.add_parser(
        "simulate",
        help="fold in MuJoCo, cross-check against the kinematics, write video, plot, exports",
        formatter_class=_Help,
    )
    add_simulate_arguments(s)
    s.set_defaults(func=cmd_simulate)
    _add_sweep_parser(sub)
    _add_pattern_parser(sub)
    _add_view_parser(sub)
    return p


def _add_analyze_parser(sub: Any) -> None:
    """``analyze``: DOF, patterns and ranges (lattice or crease pattern)."""
    a = sub.add_parser(
        "analyze", help="DOF, folding patterns and folding ranges", formatter_class=_Help
    )
    a.add_argument("--plates", default=None, help="plate count n² (1, 4, 9, ..., 400)")
    add_sheet_arguments(a)
    a.add_argument(
        "--patterns",
        default=None,
        help=f"patterns whose folding range to list: 'all' or P,P,... (default: all up to "
        f"{DEFAULT_RANGE_PATTERNS} patterns, else the first {DEFAULT_RANGE_PATTERNS}; above "
        f"n = {LARGE_N} the first {LARGE_N_PATTERNS})",
    )
    _add_plate_arguments(a)
    _add_panels_arguments(a, percents="one")
    a.add_argument("--json", action="store_true", help="one JSON object on stdout")
    a.set_defaults(func=cmd_analyze)


def _add_angles_parser(sub: Any) -> None:
    """``angles``: states at given drive values."""
    g = sub.add_parser("angles", help="vertex positions and fold angles at given drive values")
    g.add_argument("--plates", default=None, help="plate count n² (1, 4, 9, ..., 400)")
    add_sheet_arguments(g)
    g.add_argument("--at", default=None, help="a pattern's fold parameters T[,T...] in [0, 1]")
    g.add_argument("--pattern", type=int, default=0, help="folding pattern 0..2^(n-1)-1")
    g.add_argument(
        "--theta",
        default=None,
        help="symmetric drive angles θ, DEG[,DEG...] in [0, 60] (60 = flat)",
    )
    g.add_argument(
        "--drive",
        choices=DRIVES,
        default="symmetric",
        help="symmetric: one angle θ at every pivot (--theta); free: one gap per pivot (--gaps)",
    )
    g.add_argument(
        "--gaps",
        default=None,
        help="free drive: n-1 pivot gaps DEG,... per state, states separated by ';'",
    )
    _add_panels_arguments(g, percents="list")
    g.add_argument("--json", action="store_true", help="one JSON object on stdout")
    g.set_defaults(func=cmd_angles)


def _add_sweep_parser(sub: Any) -> None:
    """``sweep``: simulate's options as grids, simulate's switches fixed."""
    w = sub.add_parser(
        "sweep",
        help="many simulate runs over a grid of options: one table, one figure",
        formatter_class=_Help,
    )
    from origami_sim.app.sweep import PARAMETERS

    for name in PARAMETERS:
        w.add_argument(
            f"--{name.replace('_', '-')}",
            dest=name,
            default=None,
            help=f"{name}: V or V1,V2,... or start:stop:count (as simulate's option)",
        )
    # simulate's switches, as a user coming from simulate types them: fixed for every point.
    w.add_argument("--no-video", action="store_true", help="as simulate: --video false")
    w.add_argument("--no-gravity", action="store_true", help="as simulate: --gravity false")
    w.add_argument("--config", default=None, help="TOML file with [sweep] and [fixed] tables")
    w.add_argument("--samples", type=int, default=None, help="run K random points of the grid")
    w.add_argument("--sample-seed", type=int, default=0, help="seed of --samples")
    w.add_argument("--jobs", type=int, default=1, help="local worker processes")
    w.add_argument(
        "--ray", default=None, help="run on Ray instead: auto (a running cluster), an address"
    )
    w.add_argument("--resume", action="store_true", help="skip points already in --out")
    w.add_argument("--out", default=None, help="sweep folder (default: sweeps/sweep-<time>-<id>)")
    w.add_argument("--quiet", action="store_true", help="no progress")
    w.set_defaults(func=cmd_sweep)


def _add_view_parser(sub: Any) -> None:
    """``view``: the live web viewer (a pattern, or a run folder to play)."""
    v = sub.add_parser(
        "view", help="live web viewer: move the drive, play a simulation", formatter_class=_Help
    )
    v.add_argument("run", nargs="?", default=None, help="a run folder of simulate to play")
    v.add_argument("--plates", default="9", help="plate count n²: 4, 9, 16, ..., 400")
    v.add_argument("--pattern", type=int, default=0, help="folding pattern 0..2^(n-1)-1")
    add_sheet_arguments(v)
    v.add_argument("--host", default="127.0.0.1", help="address to serve on")
    v.add_argument("--port", type=int, default=8080, help="port to serve on")
    v.add_argument("--open", action="store_true", help="open a browser on the page")
    v.add_argument(
        "--fast-render",
        action="store_true",
        help="no shadows or reflections (for a browser without GPU; also a checkbox on the page)",
    )
    v.set_defaults(func=cmd_view)


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except OrigamiError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        # The reader went away (`origami-sim angles ... | head`): stop quietly, as Unix tools
        # do; stdout is pointed at /dev/null so that the interpreter's final flush is silent.
        import os

        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 141
    except KeyboardInterrupt as e:
        # SIGTERM/SIGHUP arrive as job.Terminated (a KeyboardInterrupt with the signal number).
        signum = getattr(e, "signum", 2)
        name = "SIGINT" if signum == 2 else str(e)
        what = (
            "finished points are in results.csv; --resume continues"
            if args.command == "sweep"
            else "nothing was left in the output folder"
        )
        print(f"\n{PROG}: interrupted ({name}); {what}", file=sys.stderr)
        return 128 + signum


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
