"""The one job: ``origami-sim simulate`` of any crease pattern (``--fold FILE``, a generator
or the lattice, ``--plates``), through :func:`run_plan`.

A producer hands the job a :class:`JobPlan` (its mechanism, its header, its progress measure,
its reference's name, its files and summary keys): a crease pattern's is :func:`sheet_plan`,
the lattice's :func:`origami_sim.app.job.lattice_plan`. The job does the rest the same way for
all: outputs are staged and renamed into place only when complete, bad input leaves nothing,
a run that diverges or fails its cross-check keeps its folder marked failed (``summary.json``
status, ``FAILED.txt``, exit status 1). A crease pattern's outputs: ``summary.json``,
``model.xml``, ``angles.csv`` (``<crease>_fold_measured_deg`` and
``<crease>_fold_reference_deg`` for every crease, the reference being the path follower's state
at the measured driving creases), ``fold_angles.png``, ``fold.fold`` (the pattern as read plus
folded frames), ``final.stl`` / ``final.glb`` and the video.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

import numpy as np
from numpy.typing import NDArray

from origami_sim.app.runs import (
    OutputOptions,
    PhysicalOptions,
    Progress,
    _num,
    encode_video,
    in_output_folder,
    print_result,
    run_with_progress,
    simulation_failures,
    write_summary,
)
from origami_sim.errors import OrigamiError
from origami_sim.outputs.outdir import OutputFolder
from origami_sim.patterns.sheet import Sheet

Array = NDArray[np.float64]


@dataclass
class SheetJobOptions(PhysicalOptions, OutputOptions):
    """What a crease-pattern run does (validated before anything is built or written)."""

    sheet: Sheet
    drive_creases: dict[str, float] | None = None  # {name: target [rad]}
    fold_end: float | None = None  # fold parameter to reach (default: the motion's end)
    duration: float | None = None  # ramp [s]; None: quasi-static rate


def job_mechanism(opt: SheetJobOptions) -> Any:
    """The mechanism the job folds: the pattern with the options' fold limit and drive.
    Raises NotRigidlyFoldable where the pattern is not (``--panels auto`` decides by it and
    hands the mechanism to :func:`run_sheet_job`, which then builds it no second time)."""
    from origami_sim.kinematics.mechanism import mechanism_of

    return mechanism_of(opt.sheet, opt.physical().fold_limit, opt.drive_creases)


@dataclass
class JobPlan:
    """What a producer of crease patterns hands the one job (:func:`run_plan`): its
    mechanism and what is its own about the run (the lattice's, :mod:`.job`; a crease
    pattern's, :func:`sheet_plan`). The job does the rest the same way for every pattern: the
    model, the video, the fold under its progress line, the verdict, the files every run
    writes, the summary's common keys and the output folder's contract."""

    mech: Any  #: the SheetMechanism folded
    label: str  #: what the summary and FAILED.txt call the run
    header: Callable[[], None]  #: says what the kinematics says, before the fold
    progress: Progress
    #: the progress line's value from the servos' joint coordinates (nu,)
    progress_of: Callable[[Array], float]
    simulate: dict[str, Any]  #: simulate_sheet's keywords (t_end, duration, qvel_noise, rng)
    reference: str  #: how a failed cross-check names the reference ("closed-form", "branch")
    #: (res, stage, recorder) -> ({key: file name}, notes: "encode" [s], "video", "off")
    write_files: Callable[[Any, Path, Any], tuple[dict[str, str], dict[str, Any]]]
    keys: Callable[[Any], dict[str, Any]]  #: the producer's own summary keys from the result
    report: Callable[[dict[str, Any], Any], None]  #: the result for a person (summary, res)
    desc: Any = None  #: the model's SheetDescription where the producer built it already


def progress_stream(opt: OutputOptions) -> TextIO | None:
    """Where a job's progress line goes: stderr, or nowhere under --quiet / --json."""
    return None if (opt.quiet or opt.json) else sys.stderr


def run_plan(opt: Any, plan: JobPlan) -> tuple[int, dict[str, Any]]:
    """The one job: fold ``plan`` into ``opt``'s output folder; returns (exit status,
    summary). ``opt``: the producer's options (PhysicalOptions and OutputOptions)."""
    out: list[Any] = []

    def body(folder: OutputFolder) -> tuple[int, dict[str, Any]]:
        code, summary, res = _run(opt, plan, folder)
        out.append(res)
        return code, summary

    code, summary = in_output_folder(opt.out_dir(), body, opt.quiet, opt.json)
    print_result(summary, opt.json, None if opt.quiet else lambda: plan.report(summary, out[0]))
    return code, summary


def _run(opt: Any, plan: JobPlan, folder: OutputFolder) -> tuple[int, dict[str, Any], Any]:
    from origami_sim.model.description import from_sheet
    from origami_sim.sim.sheet import simulate_sheet

    t_all = time.perf_counter()
    phys = opt.physical()
    if not opt.quiet and not opt.json:
        plan.header()
    # The model's description, once: the recorder's crease lines and the run.
    desc = plan.desc if plan.desc is not None else from_sheet(plan.mech)
    recorder = recorder_of(opt, desc, phys)

    def on_sample(model: Any, data: Any) -> None:
        if recorder is not None:
            recorder(model, data)
        qadr = model.jnt_qposadr[model.actuator_trnid[:, 0]]
        plan.progress(plan.progress_of(data.qpos[qadr]), float(data.time))

    res = run_with_progress(
        lambda: simulate_sheet(
            plan.mech, phys=phys, on_sample=on_sample, desc=desc, **plan.simulate
        ),
        plan.progress,
        recorder,
    )
    failures = simulation_failures(
        res.stop_reason, res.stop_detail, res.max_fold_angle_error, plan.reference
    )
    t0 = time.perf_counter()
    files, notes = plan.write_files(res, folder.stage, recorder)
    export_s = time.perf_counter() - t0 - notes["encode"]
    summary = res.summary()
    summary.update(run_keys(plan.mech, res, failures, recorder, folder, files, notes, export_s))
    summary.update(plan.keys(res))
    summary["timing_s"]["total"] = time.perf_counter() - t_all
    summary = write_summary(folder, summary, plan.label)
    return (1 if failures else 0), summary, res


def run_sheet_job(opt: SheetJobOptions, mech: Any = None) -> tuple[int, dict[str, Any]]:
    """Run it; returns (exit status, summary). Raises OrigamiError on bad input (including
    a pattern that is not rigidly foldable with its assignment) before writing anything.
    ``mech``: :func:`job_mechanism` of ``opt`` where the caller has it already."""
    phys = opt.physical()
    if opt.duration is not None and not (math.isfinite(opt.duration) and opt.duration > 0):
        raise OrigamiError(f"--duration must be a positive number of seconds, got {opt.duration}")
    if mech is None:
        mech = job_mechanism(opt)
    return run_plan(opt, sheet_plan(opt, mech, phys))


def sheet_plan(opt: SheetJobOptions, mech: Any, phys: Any) -> JobPlan:
    """A crease pattern's run: along the fold parameter, checked against the path follower's
    branch, the pattern's own FOLD document and figure."""
    goal = np.abs(mech.drive.controls(mech.drive.targets))
    return JobPlan(
        mech=mech,
        label=opt.sheet.title or opt.name,
        header=lambda: _header(opt, mech),
        progress=Progress(progress_stream(opt), 0.0, mech.path.end_t, what="fold", degrees=False),
        progress_of=lambda q: float(np.max(np.abs(q) / goal)),
        simulate={"t_end": opt.fold_end, "duration": opt.duration},
        reference="branch",
        write_files=lambda res, stage, rec: _write_outputs(opt, mech, phys, res, rec, stage),
        keys=lambda res: {"rigidly_foldable": True},
        report=_report,
    )


def _header(opt: SheetJobOptions, mech: Any) -> None:
    rs = mech.rigid
    d = mech.dof()
    print(
        f"{opt.sheet.title or 'crease pattern'}: {rs.n_plates} plates, {rs.n_creases} creases; "
        f"DOF {d['folded']} folded / {d['flat']} flat; rigidly foldable with its assignment"
    )
    print(
        f"  drive ({mech.drive.source}): "
        + ", ".join(
            f"{n} -> {math.degrees(float(v)):.1f}°"
            for n, v in zip(mech.driving_names, mech.drive.targets, strict=True)
        )
        + f"; the motion ends at fold {mech.path.end_t:.4f} ({mech.path.end_detail})",
        flush=True,
    )
    if mech.drive.note:
        print(f"  ({mech.drive.note})", flush=True)


def run_keys(
    mech: Any,
    res: Any,
    failures: list[str],
    recorder: Any,
    folder: OutputFolder,
    files: dict[str, str],
    notes: dict[str, Any],
    export_s: float,
) -> dict[str, Any]:
    """The summary keys every rigid run's job adds to its simulation's: the verdict, the
    drive, the video, timings and files (``notes``: the writer's ``encode`` [s], ``video``
    and ``off``, the frames off the branch)."""
    from origami_sim.sim.stepping import CROSS_CHECK_TOL

    render = recorder.render_s if recorder else 0.0
    return {
        "status": "failed" if failures else "passed",
        "failures": failures,
        "cross_check_tol_deg": math.degrees(CROSS_CHECK_TOL),
        "cross_check_passed": not any(f.startswith("cross-check") for f in failures),
        "dof": mech.dof(),
        "drive_source": mech.drive.source,
        "video": notes["video"],
        "frames_off_branch": notes["off"],
        "real_time_factor": res.sim_time / res.wall_s if res.wall_s > 0 else None,
        "timing_s": {
            "simulate": res.wall_s - render,
            "render": render,
            "encode": notes["encode"],
            "export": export_s,
        },
        "out": str(folder.out),
        "files": {key: str(folder.out / v) for key, v in files.items()},
    }


def recorder_of(opt: Any, desc: Any, phys: Any) -> Any:
    """A FrameRecorder with the crease lines and the first driving crease in the caption,
    or None without video (``desc``: the model's SheetDescription)."""
    from origami_sim.outputs.render import CreaseLines, FrameRecorder

    mech = desc.mechanism
    rs = mech.rigid
    recorder = None
    if opt.video:
        lines = CreaseLines.of_sheet(desc, phys.side, opt.thickness)

        def label(model: Any, data: Any) -> str:
            # The first servo's joint: the first drive coordinate (a coupled drive's one).
            q = float(data.qpos[model.jnt_qposadr[model.actuator_trnid[0, 0]]])
            return mech.drive.describe(rs, np.array([q]))

        recorder = FrameRecorder(opt.video_settings, creases=lines, label=label)
    return recorder


def _write_outputs(
    opt: SheetJobOptions, mech: Any, phys: Any, res: Any, recorder: Any, stage: Path
) -> tuple[dict[str, str], dict[str, Any]]:
    """Every output file into ``stage``: {key: file name} (written and not empty) and notes."""
    from origami_sim.outputs import export
    from origami_sim.outputs.plot import FOLD_PARAMETER_LABEL, sheet_fold_figure
    from origami_sim.sim.sheet import sample_vertices

    rs = mech.rigid
    files: dict[str, str] = {}
    (stage / "model.xml").write_text(res.xml)
    files["model"] = "model.xml"
    export.write_angles_csv(
        stage / "angles.csv",
        res.crease_names,
        res.time,
        res.fold_param,
        res.fold,
        res.reference,
        drive_column="fold_parameter",
        note="no branch state at these driving-crease angles (past the end of the motion)",
    )
    files["angles"] = "angles.csv"
    # A pivot drive's plot runs along its gaps (the lattice's θ), a crease drive's along t.
    x = np.degrees(res.gap) if res.gap.size else res.fold_param
    sheet_fold_figure(
        stage / "fold_angles.png",
        x,
        res.fold,
        res.reference,
        res.crease_names,
        res.driving,
        fold_limit=res.fold_limit,
        title=f"{res.label}: fold angles",
        reference_label=res.reference_label,
        x_label="θ, the pivots' mean gap [deg] (60° flat)"
        if res.gap.size
        else FOLD_PARAMETER_LABEL,
    )
    files["plot"] = "fold_angles.png"
    k = len(res.time)
    pick = np.unique(np.linspace(0, k - 1, min(k, 40)).astype(int))

    doc, off = export.sheet_fold_document(
        opt.sheet,
        rs.crease_edge,
        [sample_vertices(rs, res, int(i)) for i in pick],
        [res.fold[i] for i in pick],
        [res.reference[i] for i in pick],
        [float(res.time[i]) for i in pick],
    )
    export.write_fold(stage / "fold.fold", doc)
    files["fold"] = "fold.fold"
    unit = float(
        np.median(
            np.linalg.norm(
                rs.vertices3[rs.crease_ends[:, 1]] - rs.vertices3[rs.crease_ends[:, 0]], axis=1
            )
        )
    )
    solids = export.sheet_solids(
        rs,
        res.poses_R[-1],
        res.poses_t[-1],
        phys.side / unit,
        opt.thickness,
        phys.resolve(rs.n_plates).bevel_width,
    )
    solids.write_stl(stage / "final.stl")
    solids.write_glb(stage / "final.glb")
    files["stl"], files["glb"] = "final.stl", "final.glb"
    video_note, encode = encode_video(recorder, stage, opt.video_settings.fps, files)
    return files, {"encode": encode, "video": video_note, "off": off}


def _report(s: dict[str, Any], res: Any) -> None:
    print(f"\nResult: {res.stop_reason} — {res.stop_detail}")
    print(
        f"  fold {s['fold_start']:.4f} -> {s['fold_end']:.4f} (motion ends at "
        f"{s['range_end_fold']:.4f}: {s['range_end_reason']}); largest fold angle "
        f"{s['max_fold_angle_deg']:.2f}°"
    )
    err = s["max_fold_angle_error_deg"]
    print(
        f"  cross-check against the {s['reference']}, every crease: max |error| {_num(err)}° "
        f"(tolerance {s['cross_check_tol_deg']:g}°) — {s['status'].upper()}"
    )
    print(
        f"  loop gap {s['max_loop_gap']:.2e} plate sides; {s['steps']} steps in {s['wall_s']:.1f} s"
    )
    print(f"  outputs in {s['out']}/: " + ", ".join(Path(v).name for v in s["files"].values()))
