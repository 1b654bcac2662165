"""The main job: analyse, simulate, render and export one fold of the n² lattice.

``python scripts/simulate.py --plates 9`` and ``origami-sim simulate --plates N`` both run
:func:`run_job`. The fold is the one pipeline's (:mod:`origami_sim.sim.sheet`): the lattice's
sheet (:func:`origami_sim.patterns.trilattice.lattice_sheet`) through ``mechanism_of``, its
pivots as the drive and its closed form as the reference, in the one job
(:func:`origami_sim.app.sheet_job.run_plan`) that folds a crease pattern from a file. What
this module adds is the lattice's own (:func:`lattice_plan`): its analysis (DOF, the
folding patterns, the folding range), its summary keys (θ, lock, interference, crease limit)
and its output formats (θ along ``angles.csv`` and the figure, the lattice's FOLD document).
The output folder's contract is every job's (:mod:`.runs`): complete or absent, a failed run
kept and marked (``summary.json`` status, ``FAILED.txt``, exit status 1).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from origami_sim.app import runs
from origami_sim.app.runs import OutputOptions, PhysicalOptions, Progress, _num, encode_video
from origami_sim.errors import OrigamiError
from origami_sim.outputs.outdir import default_name
from origami_sim.patterns.trilattice import THETA_FLAT, Drive, check_drive, check_pattern

#: The names every job shares, which lived here before :mod:`.runs`: still answered here.
_FROM_RUNS = (
    "Terminated", "in_output_folder", "print_result", "run_with_progress",
    "simulation_failures", "terminate_as_interrupt", "write_summary",
)  # fmt: skip

__all__ = [
    "HOME_THETA", "JobOptions", "OutputOptions", "PhysicalOptions", "Progress",
    "encode_video", "run_job", *_FROM_RUNS,
]  # fmt: skip


def __getattr__(name: str) -> Any:
    if name in _FROM_RUNS:
        return getattr(runs, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


#: The lattice's home for n <= 14 (description.HOME_FOLD from flat); larger n lock soon after
#: flat and start nearer it (:func:`origami_sim.sim.lattice.fold_target` checks a target).
HOME_THETA = THETA_FLAT - math.radians(2.0)


@dataclass
class JobOptions(PhysicalOptions, OutputOptions):
    """What a run does (validated by :meth:`check` before anything is built or written; the
    target ``theta_end`` against the lattice's home once its mechanism is built, before the
    output folder is claimed)."""

    n: int
    pattern: int = 0
    drive: Drive = "symmetric"
    theta_end: float | None = None  # [rad]
    duration: float = 4.0  # ramp [s of simulated time]
    seed: int = 0

    def check(self) -> None:
        if isinstance(self.n, bool) or not isinstance(self.n, int) or self.n < 2:
            raise OrigamiError(
                f"plates must be a perfect square n² with n >= 2 (4, 9, 16, ...), got n = {self.n}"
            )
        check_pattern(self.n, self.pattern)
        check_drive(self.drive)
        if not (math.isfinite(self.duration) and self.duration > 0):
            raise OrigamiError(
                f"--duration must be a positive number of seconds, got {self.duration}"
            )
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise OrigamiError(f"--seed must be an integer >= 0, got {self.seed!r}")
        self.physical()  # validates side, thickness, density, bevel, timestep

    def out_dir(self) -> Path:
        if self.out is not None:
            return self.out
        return Path("runs") / default_name(f"{self.n * self.n}-p{self.pattern}")


def run_job(opt: JobOptions) -> tuple[int, dict[str, Any]]:
    """Run the job; returns (exit status, summary). Raises OrigamiError on bad input."""
    from origami_sim.app.sheet_job import run_plan

    opt.check()
    return run_plan(opt, lattice_plan(opt))


def lattice_plan(opt: JobOptions) -> Any:
    """The lattice's run for the one job (:class:`~origami_sim.app.sheet_job.JobPlan`): its
    folding range as the default end, θ along the progress line and the files, its closed form
    as the reference, its analysis as the header and its keys in the summary. ``--theta-end``
    is checked here against the lattice's own home (nearer flat than 58° for n ≥ 15)."""
    from origami_sim.app.sheet_job import JobPlan, progress_stream
    from origami_sim.kinematics.lattice.interference import folding_range
    from origami_sim.kinematics.mechanism import lattice_mechanism_of
    from origami_sim.model.description import from_sheet
    from origami_sim.sim.lattice import fold_target

    phys = opt.physical()
    rng = folding_range(opt.n, opt.pattern, fold_limit=phys.fold_limit)
    mech = lattice_mechanism_of(opt.n, opt.pattern, phys.fold_limit, opt.drive)
    desc = from_sheet(mech)
    t_end = fold_target(desc, opt.theta_end, "--theta-end")
    home = THETA_FLAT * (1.0 - desc.home_t)  # θ = 60° - t · 60°
    target = rng.end if opt.theta_end is None else opt.theta_end
    return JobPlan(
        mech=mech,
        desc=desc,
        label=f"{opt.n * opt.n}-plate lattice, pattern {opt.pattern}",
        header=lambda: _analysis(opt, phys, rng),
        progress=Progress(progress_stream(opt), home, target),
        progress_of=lambda q: _theta(mech, q),
        simulate=dict(
            t_end=t_end, duration=opt.duration, qvel_noise=1e-3, rng=np.random.default_rng(opt.seed)
        ),
        reference="closed-form",
        write_files=lambda res, stage, rec: _write_files(opt, mech, res, rng, stage, rec),
        keys=lambda res: {**_lattice_keys(mech, res, rng), "seed": opt.seed},
        report=lambda s, res: _report(res, s),
    )


def _analysis(opt: JobOptions, phys: Any, rng: Any) -> None:
    """Print what the kinematics says of the mechanism (``rng``: its folding range)."""
    from origami_sim.kinematics.lattice.analysis import dof_table
    from origami_sim.kinematics.lattice.branches import patterns_line, prove_branches

    n, p = opt.n, opt.pattern
    dof = {(d.drive, d.state): d.null_dim for d in dof_table(n, rng.end, p)}
    deg = math.degrees
    say = functools.partial(print, flush=True)
    say(f"{n * n}-plate rigid origami mechanism, pattern {p}, {opt.drive} drive")
    say(
        f"  DOF (null space of the constraint Jacobian): symmetric drive "
        f"{dof[('symmetric', 'folded')]} folded / {dof[('symmetric', 'flat')]} flat; free "
        f"drive {dof[('free', 'folded')]} folded / {dof[('free', 'flat')]} flat",
    )
    say("  folding patterns: " + patterns_line(prove_branches(n)))
    lock = "none" if rng.lock is None else f"{deg(rng.lock):.2f}°"
    inter = "none" if rng.interference is None else f"{deg(rng.interference):.2f}° ({rng.detail})"
    say(f"  folding range of pattern {p}: 60° -> lock {lock}, first interference {inter}")
    say(
        f"  plates {opt.thickness * 1e3:g} mm thick, bevelled {phys.bevel_width * 1e3:g} mm: "
        f"creases fold to ±{deg(phys.fold_limit):.2f}°; the range ends at "
        f"{deg(rng.end):.2f}° ({rng.end_detail})",
    )


def _theta(mech: Any, closing: Any) -> float:
    """The driving angle θ [rad]: the pivots' mean gap at their mean closing ``closing``."""
    return float(mech.drive.pivots.flat.mean() - np.mean(closing))


def _lattice_keys(mech: Any, res: Any, rng: Any) -> dict[str, Any]:
    """The summary's lattice keys: the folding range in θ, the first contact's θ, the
    largest distance to the branch (at up to 50 samples spread over the run)."""
    deg = math.degrees
    ref = mech.make_reference()
    k = len(res.time)
    picks = np.unique(np.linspace(0, k - 1, min(k, 50)).astype(int))
    branch = max(ref.distance(res.fold[i]) for i in picks.tolist())
    return {
        "contact_theta_deg": None if res.contact_theta is None else deg(res.contact_theta),
        "lock_deg": None if rng.lock is None else deg(rng.lock),
        "interference_deg": None if rng.interference is None else deg(rng.interference),
        "crease_limit_deg": None if rng.crease_limit is None else deg(rng.crease_limit),
        "range_end_deg": deg(rng.end),
        "range_end_reason": rng.end_reason,
        "max_branch_distance_deg": deg(branch) if math.isfinite(branch) else None,
    }


def _write_files(
    opt: JobOptions, mech: Any, res: Any, rng: Any, stage: Path, recorder: Any
) -> tuple[dict[str, str], dict[str, Any]]:
    """Every output file into ``stage`` in the lattice's formats (θ along the angles and the
    figure, the lattice's FOLD document); returns {key: file name} and notes for the summary.

    A file is listed only if it was written and is not empty.
    """
    from origami_sim.outputs.export import (
        fold_document,
        plates_solids,
        write_angles_csv,
        write_fold,
    )
    from origami_sim.outputs.plot import fold_angles_figure
    from origami_sim.patterns.trilattice import LatticeSource, lattice, lattice_supports
    from origami_sim.sim.sheet import sample_vertices

    n, p = opt.n, opt.pattern
    lat = lattice(n)
    files: dict[str, str] = {}
    (stage / "model.xml").write_text(res.xml)
    files["model"] = "model.xml"
    write_angles_csv(stage / "angles.csv", res.crease_names, res.time, res.gap, res.fold,
                     res.reference)  # fmt: skip
    files["angles"] = "angles.csv"
    fold_angles_figure(
        stage / "fold_angles.png", n, p, res.gap, res.fold, interference=rng.interference,
        contact=res.contact_theta, lock=rng.lock,
        crease_limit=rng.crease_limit, fold_limit=res.fold_limit,
    )  # fmt: skip
    files["plot"] = "fold_angles.png"
    pick = np.unique(np.linspace(0, len(res.time) - 1, min(len(res.time), 40)).astype(int))
    doc, violations = fold_document(
        lat.crease_pattern,
        lat.mv_assignment(p),
        [sample_vertices(mech.rigid, res, k) for k in pick.tolist()],
        reference=[res.reference[k] for k in pick],
        times=[float(res.time[k]) for k in pick],
        side=opt.side,
        title=f"{n * n}-plate mechanism, pattern {p}",
        **lattice_supports(n),
        source=LatticeSource(n=n, pattern=p).to_json(),
    )
    write_fold(stage / "fold.fold", doc)
    files["fold"] = "fold.fold"
    last = sample_vertices(mech.rigid, res, len(res.time) - 1)
    plates = last[np.asarray(lat.crease_pattern.faces)]  # (F, 3, 3) [plate sides]
    solids = plates_solids(
        lat.crease_pattern, plates * opt.side, opt.thickness, opt.physical().bevel_width
    )
    solids.write_stl(stage / "final.stl")
    solids.write_glb(stage / "final.glb")
    files["stl"], files["glb"] = "final.stl", "final.glb"
    video_note, encode = encode_video(recorder, stage, opt.video_settings.fps, files)
    return files, {"video": video_note, "encode": encode, "off": violations}


#: The crease-error table lists at most this many creases (the largest errors first).
TABLE_ROWS = 12


def _report(res: Any, s: dict[str, Any]) -> None:
    ok = s["status"] == "passed"
    print(f"\nResult: {res.stop_reason} — {res.stop_detail}")
    print(
        f"  θ {s['theta_start_deg']:.2f}° -> {s['theta_end_deg']:.2f}°"
        + (
            ""
            if s["contact_theta_deg"] is None
            else f"; first contact at θ = {s['contact_theta_deg']:.2f}°"
        )
    )
    print(
        f"  max |fold-angle error| vs closed form {_num(s['max_fold_angle_error_deg'])}° "
        f"({'pass' if s['cross_check_passed'] else 'FAIL'}, tolerance "
        f"{s['cross_check_tol_deg']:g}°); max loop gap {s['max_loop_gap']:.1e} plate sides"
    )
    if s.get("max_gap_shift_rad"):
        # The drive's own conditioning, kept apart from the physics' error
        # (origami_sim.kinematics.lattice.compare).
        print(
            f"  (closed form at gaps within the measurement's uncertainty, 2 x the loop gap, "
            f"shifted up to {s['max_gap_shift_rad']:.1e} rad; at the measured gaps themselves "
            f"{_num(s['max_fold_angle_error_at_measured_gaps_deg'])}°)"
        )
    per = s["max_fold_angle_error_per_crease_deg"]
    rows = sorted(per.items(), key=lambda kv: -(kv[1] if kv[1] is not None else -1))
    shown = rows[:TABLE_ROWS]
    cut = "" if len(rows) <= TABLE_ROWS else f" (largest {TABLE_ROWS} of {len(rows)} creases)"
    print(f"  {'crease':<12} {'max error [deg]':>16}{cut}")
    for c, e in shown:
        print(f"  {c:<12} {_num(e, 5):>16}")
    if cut:
        print(f"  ... {len(rows) - TABLE_ROWS} more in summary.json")
    t = s["timing_s"]
    print(
        f"  {res.steps} steps, {s['sim_time_s']:.2f} s simulated in {res.wall_s:.2f} s "
        f"(real-time factor {s['real_time_factor']:.2f}); total {t['total']:.2f} s = simulate "
        f"{t['simulate']:.2f} + render {t['render']:.2f} + encode {t['encode']:.2f} + export "
        f"{t['export']:.2f}"
    )
    print(f"  video: {s['video']}")
    print(f"Outputs in {s['out']}/{'' if ok else '  (FAILED: see FAILED.txt)'}:")
    for k, v in s["files"].items():
        print(f"  {k:<6} {v}")
