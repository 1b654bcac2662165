"""The main job: analyse, simulate, render and export one fold into an output folder.

``python scripts/simulate.py --plates 9`` and ``origami-sim simulate`` both run
:func:`run_job`. Everything is written into a hidden sibling folder first and renamed into
place only when every file is complete, so a failed or interrupted run (Ctrl-C included)
leaves nothing that looks finished.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import sys
import time
from dataclasses import dataclass, field
from datetime import datetime
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from origami_sim.errors import OrigamiError
from origami_sim.pattern import Drive, check_drive, check_pattern
from origami_sim.render import VideoSettings


@dataclass
class JobOptions:
    """What a run does (validated by :meth:`check` before anything is built)."""

    n: int
    pattern: int = 0
    drive: Drive = "symmetric"
    theta_end: float | None = None  # [rad]
    duration: float = 4.0  # ramp [s of simulated time]
    seed: int = 0
    side: float = 0.1
    thickness: float = 0.002
    density: float = 700.0
    timestep: float | None = None  # None: mjcf.default_timestep
    gravity: bool = True
    out: Path | None = None
    video: bool = True
    video_settings: VideoSettings = field(default_factory=VideoSettings)
    quiet: bool = False
    json: bool = False

    def check(self) -> None:
        if self.n < 2:
            raise OrigamiError(
                "a single plate (n = 1) has no drive to simulate; plates must be >= 4"
            )
        check_pattern(self.n, self.pattern)
        check_drive(self.drive)
        if self.theta_end is not None and not (0 <= self.theta_end <= math.pi / 3 + 1e-12):
            raise OrigamiError(
                f"--theta-end must be in [0, 60] degrees, got {math.degrees(self.theta_end):g}"
            )
        if not (math.isfinite(self.duration) and self.duration > 0):
            raise OrigamiError(
                f"--duration must be a positive number of seconds, got {self.duration}"
            )
        self.physical()  # validates side, thickness, density, timestep

    def physical(self) -> Any:
        from origami_sim.mjcf import Physical

        return Physical(
            side=self.side,
            thickness=self.thickness,
            density=self.density,
            timestep=self.timestep,
            gravity=self.gravity,
        )

    def out_dir(self) -> Path:
        if self.out is not None:
            return self.out
        stamp = datetime.now().strftime("%Y%m%d-%H%M%S")
        return Path("runs") / f"{self.n * self.n}-p{self.pattern}-{stamp}"


def prepare_out(out: Path) -> Path:
    """Check ``out`` can be written and make the staging folder beside it."""
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise OrigamiError(f"--out {out} already exists and is not an empty folder")
    parent = out.resolve().parent
    try:
        parent.mkdir(parents=True, exist_ok=True)
        stage = parent / f".{out.name}.partial-{os.getpid()}"
        stage.mkdir()
    except OSError as e:
        raise OrigamiError(f"--out {out} cannot be written: {e.strerror or e}") from None
    return stage


class Progress:
    """A one-line progress bar on a stream (drive θ from start to target)."""

    def __init__(self, stream: TextIO | None, start: float, target: float) -> None:
        self.stream, self.start, self.target = stream, start, target
        self.last = -1

    def __call__(self, theta: float, t: float) -> None:
        if self.stream is None:
            return
        span = self.start - self.target
        frac = 1.0 if span == 0 else min(max((self.start - theta) / span, 0.0), 1.0)
        pct = int(frac * 100)
        if pct == self.last:
            return
        self.last = pct
        bar = "#" * (pct // 4) + "-" * (25 - pct // 4)
        self.stream.write(
            f"\r  folding [{bar}] {pct:3d}%  θ = {math.degrees(theta):6.2f}°  t = {t:5.2f} s"
        )
        self.stream.flush()

    def done(self) -> None:
        if self.stream is not None:
            self.stream.write("\n")
            self.stream.flush()


def run_job(opt: JobOptions) -> tuple[int, dict[str, Any]]:
    """Run the job; returns (exit status, summary). Raises OrigamiError on bad input."""
    opt.check()
    out = opt.out_dir()
    stage = prepare_out(out)
    try:
        return _run(opt, out, stage)
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        raise


def _say(opt: JobOptions, text: str = "") -> None:
    if not opt.quiet and not opt.json:
        print(text, flush=True)


def _run(opt: JobOptions, out: Path, stage: Path) -> tuple[int, dict[str, Any]]:
    from origami_sim.analysis import dof_table
    from origami_sim.export import fold_document, plates_mesh, write_angles_csv, write_fold
    from origami_sim.kinematics.branches import count_branches
    from origami_sim.kinematics.geometry import dihedral_angles
    from origami_sim.kinematics.interference import folding_range
    from origami_sim.plot import fold_angles_figure
    from origami_sim.render import FrameRecorder, write_gif, write_mp4
    from origami_sim.sim import CROSS_CHECK_TOL, simulate

    n, p = opt.n, opt.pattern
    t_all = time.perf_counter()
    rng = folding_range(n, p)
    branches = count_branches(n)
    dof = {(d.drive, d.state): d.null_dim for d in dof_table(n, rng.end)}
    deg = math.degrees
    _say(opt, f"{n * n}-plate rigid origami mechanism, pattern {p}, {opt.drive} drive")
    _say(
        opt,
        f"  DOF (null space of the constraint Jacobian): symmetric drive "
        f"{dof[('symmetric', 'folded')]} folded / {dof[('symmetric', 'flat')]} flat; free "
        f"drive {dof[('free', 'folded')]} folded / {dof[('free', 'flat')]} flat",
    )
    _say(
        opt,
        f"  folding patterns: 2^(n-1) = {branches.formula} by eq. (1), {branches.count} "
        f"by enumeration of {branches.candidates} tent choices",
    )
    lock = "none" if rng.lock is None else f"{deg(rng.lock):.2f}°"
    inter = "none" if rng.interference is None else f"{deg(rng.interference):.2f}° ({rng.detail})"
    _say(opt, f"  folding range of pattern {p}: 60° -> lock {lock}, first interference {inter}")

    recorder = FrameRecorder(opt.video_settings) if opt.video else None
    progress: Progress | None = None
    stream = None if (opt.quiet or opt.json) else sys.stderr
    target = rng.end if opt.theta_end is None else opt.theta_end
    progress = Progress(stream, math.pi / 3, target)

    def on_sample(model: Any, data: Any) -> None:
        if recorder is not None:
            recorder(model, data)
        qadr = model.jnt_qposadr[model.actuator_trnid[:, 0]]
        progress(float(np.mean(data.qpos[qadr])), float(data.time))

    rng_noise = np.random.default_rng(opt.seed)
    res = simulate(
        n,
        p,
        opt.drive,
        theta_end=opt.theta_end,
        duration=opt.duration,
        phys=opt.physical(),
        on_sample=on_sample,
        qvel_noise=1e-3,
        rng=rng_noise,
    )
    progress.done()
    t_sim = res.wall_s
    if recorder is not None:
        recorder.close()

    # Files.
    t0 = time.perf_counter()
    summary = res.summary()
    ok = res.stop_reason != "diverged" and res.max_fold_angle_error <= CROSS_CHECK_TOL
    meas = res.measured
    files: dict[str, str] = {}
    (stage / "model.xml").write_text(res.xml)
    files["model"] = "model.xml"
    write_angles_csv(
        stage / "angles.csv",
        res.crease_names,
        meas.time,
        meas.gaps.mean(axis=1),
        meas.fold,
        res.analytic,
    )
    files["angles"] = "angles.csv"
    fold_angles_figure(
        stage / "fold_angles.png",
        n,
        p,
        meas.gaps.mean(axis=1),
        dihedral_angles(meas.fold),
        interference=rng.interference,
        contact=res.contact_theta,
        lock=rng.lock,
    )
    files["plot"] = "fold_angles.png"
    pick = np.unique(np.linspace(0, len(meas.time) - 1, min(len(meas.time), 40)).astype(int))
    verts = res.vertex_positions  # (k, V, 3) plate sides
    doc = fold_document(
        res.pattern_description,
        res.mv,
        [verts[k] for k in pick],
        side=opt.side,
        title=f"{n * n}-plate mechanism, pattern {p}",
    )
    write_fold(stage / "fold.fold", doc)
    files["fold"] = "fold.fold"
    mesh = plates_mesh(res.final_plate_vertices * opt.side, opt.thickness)
    mesh.export(stage / "final.stl")
    mesh.export(stage / "final.glb")
    files["stl"], files["glb"] = "final.stl", "final.glb"
    t_export = time.perf_counter() - t0
    t_encode = 0.0
    video_note = "video off (--no-video)"
    if recorder is not None:
        if recorder.error is not None:
            video_note = f"no video: {recorder.error}"
        elif recorder.frames:
            t0 = time.perf_counter()
            fps = opt.video_settings.fps
            write_mp4(stage / "fold.mp4", recorder.frames, fps)
            write_gif(stage / "fold.gif", recorder.frames, fps)
            t_encode = time.perf_counter() - t0
            files["video"], files["gif"] = "fold.mp4", "fold.gif"
            video_note = f"{len(recorder.frames)} frames at {fps} fps"
    summary.update(
        {
            "cross_check_tol_deg": deg(CROSS_CHECK_TOL),
            "cross_check_passed": bool(ok),
            "lock_deg": None if rng.lock is None else deg(rng.lock),
            "interference_deg": None if rng.interference is None else deg(rng.interference),
            "video": video_note,
            "seed": opt.seed,
            "real_time_factor": res.sim_time / res.wall_s if res.wall_s > 0 else None,
            "timing_s": {
                "simulate": t_sim - (recorder.render_s if recorder else 0.0),
                "render": recorder.render_s if recorder else 0.0,
                "encode": t_encode,
                "export": t_export,
            },
            "out": str(out),
            "files": {k: str(out / v) for k, v in files.items()},
        }
    )
    summary["timing_s"]["total"] = time.perf_counter() - t_all
    (stage / "summary.json").write_text(json.dumps(summary, indent=1))
    if out.exists():
        out.rmdir()  # empty (checked in prepare_out)
    stage.rename(out)

    if opt.json:
        print(json.dumps(summary))
    else:
        _report(opt, res, summary, ok)
    if res.stop_reason == "diverged":
        print(f"origami-sim: the simulation diverged: {res.stop_detail}", file=sys.stderr)
    elif not ok:
        print(
            f"origami-sim: cross-check failed: {_num(summary['max_fold_angle_error_deg'])}° > "
            f"{deg(CROSS_CHECK_TOL):g}°",
            file=sys.stderr,
        )
    return (0 if ok else 1), summary


def _num(x: float | None, nd: int = 4) -> str:
    """A number for the report, or "n/a" where there is none (no closed-form state)."""
    return "n/a" if x is None else f"{x:.{nd}f}"


def _report(opt: JobOptions, res: Any, s: dict[str, Any], ok: bool) -> None:
    if opt.quiet:
        return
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
        f"({'pass' if ok else 'FAIL'}, tolerance {s['cross_check_tol_deg']:g}°); "
        f"max loop gap {s['max_loop_gap']:.1e} plate sides"
    )
    print(f"  {'crease':<12} {'max error [deg]':>16}")
    per = s["max_fold_angle_error_per_crease_deg"]
    for c, e in sorted(per.items(), key=lambda kv: -(kv[1] if kv[1] is not None else -1))[:12]:
        print(f"  {c:<12} {_num(e, 5):>16}")
    t = s["timing_s"]
    print(
        f"  {res.steps} steps, {s['sim_time_s']:.2f} s simulated in {res.wall_s:.2f} s "
        f"(real-time factor {s['real_time_factor']:.2f}); total {t['total']:.2f} s = simulate "
        f"{t['simulate']:.2f} + render {t['render']:.2f} + encode {t['encode']:.2f} + export "
        f"{t['export']:.2f}"
    )
    print(f"  video: {s['video']}")
    print(f"Outputs in {s['out']}/:")
    for k, v in s["files"].items():
        print(f"  {k:<6} {v}")
