"""The main job: analyse, simulate, render and export one fold into an output folder.

``python scripts/simulate.py --plates 9`` and ``origami-sim simulate`` both run
:func:`run_job`. The output folder's contract (:mod:`origami_sim.outputs.outdir`): files are written
into a hidden staging folder beside the target and renamed into place only when every file is
complete, so bad input, a crash or an interruption (Ctrl-C, SIGTERM, SIGHUP) leaves nothing.
A run that completes but fails its cross-check or diverges keeps its folder as evidence, marked
unmistakably: ``summary.json`` has ``"status": "failed"`` with the reasons, a ``FAILED.txt``
says why, and the exit status is 1.
"""

from __future__ import annotations

import json
import math
import signal
import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from types import FrameType
from typing import TYPE_CHECKING, Any, Protocol, TextIO, TypeVar

import numpy as np

from origami_sim.errors import OrigamiError
from origami_sim.outputs.outdir import OutputFolder, default_name
from origami_sim.outputs.render import VideoSettings
from origami_sim.outputs.summary import complete
from origami_sim.patterns.trilattice import THETA_FLAT, Drive, check_drive, check_pattern

if TYPE_CHECKING:  # the recorder imports mujoco; the CLI imports this module before it
    from origami_sim.outputs.render import FrameRecorder

#: The run starts this folded (description.HOME_FOLD): targets must lie at or below it.
HOME_THETA = THETA_FLAT - math.radians(2.0)


class Terminated(KeyboardInterrupt):
    """SIGTERM or SIGHUP, raised where the run is so that it cleans up as on Ctrl-C."""

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


@contextmanager
def terminate_as_interrupt() -> Iterator[None]:
    """Within the block, SIGTERM and SIGHUP raise :class:`Terminated` (main thread only)."""
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum: int, _frame: FrameType | None) -> None:
        raise Terminated(signum)

    old = {s: signal.signal(s, handler) for s in (signal.SIGTERM, signal.SIGHUP)}
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)


@dataclass(kw_only=True)
class PhysicalOptions:
    """The physical settings every run takes (lattice or crease pattern), as
    :class:`origami_sim.model.mjcf.Physical` validates them."""

    side: float = 0.1
    thickness: float = 0.002
    density: float = 700.0
    bevel: float | None = None  # [m]; None: side / 10
    timestep: float | None = None  # None: mjcf.default_timestep
    gravity: bool = True
    integrator: str | None = None  # None: mjcf.default_integrator
    servo_hz: float = 10.0
    servo_damping: float = 1.0

    def physical(self) -> Any:
        from origami_sim.model.mjcf import Physical

        return Physical(
            side=self.side,
            thickness=self.thickness,
            density=self.density,
            bevel=self.bevel,
            timestep=self.timestep,
            gravity=self.gravity,
            integrator=self.integrator,
            servo_hz=self.servo_hz,
            servo_damping=self.servo_damping,
        )


@dataclass(kw_only=True)
class OutputOptions:
    """Where and how every job writes and speaks: the output folder (None: a new one under
    ``runs/`` named after ``name``), the video, and quiet or one JSON line."""

    out: Path | None = None
    video: bool = True
    video_settings: VideoSettings = field(default_factory=VideoSettings)
    quiet: bool = False
    json: bool = False
    name: str = "sheet"

    def out_dir(self) -> Path:
        return self.out if self.out is not None else Path("runs") / default_name(self.name)


@dataclass
class JobOptions(PhysicalOptions, OutputOptions):
    """What a run does (validated by :meth:`check` before anything is built or written)."""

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
        if self.theta_end is not None and not (
            math.isfinite(self.theta_end) and 0 <= self.theta_end <= HOME_THETA + 1e-12
        ):
            raise OrigamiError(
                f"--theta-end must be in [0, {math.degrees(HOME_THETA):g}] degrees (the run "
                f"starts folded at {math.degrees(HOME_THETA):g}°; nearer flat the sheet is at a "
                f"bifurcation point), got {math.degrees(self.theta_end):g}"
            )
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


class Progress:
    """Folding progress (drive θ from start to target) on a stream.

    On a terminal: one bar redrawn in place. Elsewhere (a log file, CI): a plain line every
    10 %. :meth:`done` ends it at 100 % of what ran, on its own line.
    """

    def __init__(
        self,
        stream: TextIO | None,
        start: float,
        target: float,
        what: str = "θ",
        degrees: bool = True,
    ) -> None:
        self.stream, self.start, self.target = stream, start, target
        self.what, self.degrees = what, degrees
        self.tty = bool(stream is not None and stream.isatty())
        self.last = -1
        self.theta, self.t = start, 0.0
        self.open = False

    def _pct(self, theta: float) -> int:
        span = self.start - self.target
        frac = 1.0 if span == 0 else min(max((self.start - theta) / span, 0.0), 1.0)
        return int(frac * 100)

    def _line(self, pct: int, theta: float, t: float) -> str:
        bar = "#" * (pct // 4) + "-" * (25 - pct // 4)
        value = f"{math.degrees(theta):6.2f}°" if self.degrees else f"{theta:6.4f}"
        return f"  folding [{bar}] {pct:3d}%  {self.what} = {value}  t = {t:5.2f} s"

    def __call__(self, theta: float, t: float) -> None:
        self.theta, self.t = theta, t
        if self.stream is None:
            return
        pct = self._pct(theta)
        step = 1 if self.tty else 10
        if pct // step == self.last // step:
            return
        self.last = pct
        if self.tty:
            self.stream.write("\r" + self._line(pct, theta, t))
            self.open = True
        else:
            self.stream.write(self._line(pct, theta, t).rstrip() + "\n")
        self.stream.flush()

    def done(self, note: str = "") -> None:
        """End the bar at 100 % of what ran (``note``: how it ended)."""
        if self.stream is None:
            return
        text = self._line(100, self.theta, self.t) + (f"  ({note})" if note else "")
        self.stream.write(("\r" + text + "\n") if self.tty else text + "\n")
        self.stream.flush()
        self.open = False

    def interrupted(self) -> None:
        """Close an open bar line so that what follows starts on its own line."""
        if self.stream is not None and self.open:
            self.stream.write("\n")
            self.stream.flush()
            self.open = False


def in_output_folder(
    out: Path,
    body: Callable[[OutputFolder], tuple[int, dict[str, Any]]],
    quiet: bool = False,
    json_out: bool = False,
) -> tuple[int, dict[str, Any]]:
    """Every job's frame: claim ``out``, run ``body`` on it (it writes into the staging folder
    and returns (exit status, summary)), rename it into place when complete, or leave nothing
    on any exception or signal (SIGTERM and SIGHUP too)."""
    with terminate_as_interrupt():
        folder = OutputFolder.claim(out)
        try:
            if folder.swept and not quiet and not json_out:
                names = ", ".join(p.name for p in folder.swept)
                print(f"origami-sim: removed leftovers of dead runs: {names}", file=sys.stderr)
            result = body(folder)
            folder.commit()
        except BaseException:
            folder.abort()
            raise
    return result


def print_result(
    summary: dict[str, Any], json_out: bool, report: Callable[[], None] | None
) -> None:
    """The summary as one JSON line, or ``report()`` for a person (None: quiet); then each
    failure, always."""
    if json_out:
        print(json.dumps(summary))
    elif report is not None:
        report()
    for f in summary["failures"]:
        print(f"origami-sim: {f} (evidence kept in {summary['out']}/)", file=sys.stderr)


def run_job(opt: JobOptions) -> tuple[int, dict[str, Any]]:
    """Run the job; returns (exit status, summary). Raises OrigamiError on bad input."""
    opt.check()
    code, summary = in_output_folder(
        opt.out_dir(), lambda folder: _run(opt, folder), opt.quiet, opt.json
    )
    _finish(opt, summary, code)
    return code, summary


def _say(opt: JobOptions, text: str = "") -> None:
    if not opt.quiet and not opt.json:
        print(text, flush=True)


def _analysis(opt: JobOptions, phys: Any) -> Any:
    """Print what the kinematics says of the mechanism; return its folding range."""
    from origami_sim.kinematics.lattice.analysis import dof_table
    from origami_sim.kinematics.lattice.branches import patterns_line, prove_branches
    from origami_sim.kinematics.lattice.interference import folding_range

    n, p = opt.n, opt.pattern
    rng = folding_range(n, p, fold_limit=phys.fold_limit)
    if opt.quiet or opt.json:
        return rng
    dof = {(d.drive, d.state): d.null_dim for d in dof_table(n, rng.end, p)}
    deg = math.degrees
    _say(opt, f"{n * n}-plate rigid origami mechanism, pattern {p}, {opt.drive} drive")
    _say(
        opt,
        f"  DOF (null space of the constraint Jacobian): symmetric drive "
        f"{dof[('symmetric', 'folded')]} folded / {dof[('symmetric', 'flat')]} flat; free "
        f"drive {dof[('free', 'folded')]} folded / {dof[('free', 'flat')]} flat",
    )
    _say(opt, "  folding patterns: " + patterns_line(prove_branches(n)))
    lock = "none" if rng.lock is None else f"{deg(rng.lock):.2f}°"
    inter = "none" if rng.interference is None else f"{deg(rng.interference):.2f}° ({rng.detail})"
    _say(opt, f"  folding range of pattern {p}: 60° -> lock {lock}, first interference {inter}")
    _say(
        opt,
        f"  plates {opt.thickness * 1e3:g} mm thick, bevelled {phys.bevel_width * 1e3:g} mm: "
        f"creases fold to ±{deg(phys.fold_limit):.2f}°; the range ends at "
        f"{deg(rng.end):.2f}° ({rng.end_detail})",
    )
    return rng


def _run(opt: JobOptions, folder: OutputFolder) -> tuple[int, dict[str, Any]]:
    from origami_sim.outputs.render import CreaseLines, FrameRecorder
    from origami_sim.patterns.trilattice import lattice
    from origami_sim.sim.lattice import CROSS_CHECK_TOL, simulate

    t_all = time.perf_counter()
    phys = opt.physical()
    rng = _analysis(opt, phys)
    recorder = None
    if opt.video:
        lat = lattice(opt.n)
        lines = CreaseLines.of(
            lat.crease_pattern, lat.mv_assignment(opt.pattern), opt.side, opt.thickness
        )
        recorder = FrameRecorder(opt.video_settings, creases=lines)
    stream = None if (opt.quiet or opt.json) else sys.stderr
    target = rng.end if opt.theta_end is None else opt.theta_end
    progress = Progress(stream, HOME_THETA, target)

    def on_sample(model: Any, data: Any) -> None:
        if recorder is not None:
            recorder(model, data)
        qadr = model.jnt_qposadr[model.actuator_trnid[:, 0]]
        progress(float(np.mean(data.qpos[qadr])), float(data.time))

    res = run_with_progress(
        lambda: simulate(
            opt.n,
            opt.pattern,
            opt.drive,
            theta_end=opt.theta_end,
            duration=opt.duration,
            phys=phys,
            on_sample=on_sample,
            qvel_noise=1e-3,
            rng=np.random.default_rng(opt.seed),
        ),
        progress,
        recorder,
    )
    summary = res.summary()
    failures = simulation_failures(
        res.stop_reason, res.stop_detail, res.max_fold_angle_error, "closed-form"
    )
    t0 = time.perf_counter()
    files, notes = _write_files(opt, res, rng, folder.stage, recorder)
    t_export = time.perf_counter() - t0 - notes["encode"]
    deg = math.degrees
    summary.update(
        {
            "status": "failed" if failures else "passed",
            "failures": failures,
            "cross_check_tol_deg": deg(CROSS_CHECK_TOL),
            "cross_check_passed": not any(f.startswith("cross-check") for f in failures),
            "lock_deg": None if rng.lock is None else deg(rng.lock),
            "interference_deg": None if rng.interference is None else deg(rng.interference),
            "crease_limit_deg": None if rng.crease_limit is None else deg(rng.crease_limit),
            "range_end_reason": rng.end_reason,
            "video": notes["video"],
            "seed": opt.seed,
            "real_time_factor": res.sim_time / res.wall_s if res.wall_s > 0 else None,
            "timing_s": {
                "simulate": res.wall_s - (recorder.render_s if recorder else 0.0),
                "render": recorder.render_s if recorder else 0.0,
                "encode": notes["encode"],
                "export": t_export,
            },
            "out": str(folder.out),
            "files": {k: str(folder.out / v) for k, v in files.items()},
            "frames_off_branch": notes["violations"],
        }
    )
    summary["timing_s"]["total"] = time.perf_counter() - t_all
    summary = write_summary(
        folder, summary, f"{opt.n * opt.n}-plate lattice, pattern {opt.pattern}"
    )
    summary["_res"] = res
    return (1 if failures else 0), summary


def write_summary(
    folder: OutputFolder, summary: dict[str, Any], label: str, panels: str = "rigid"
) -> dict[str, Any]:
    """Every job's last write: ``FAILED.txt`` where the run failed (listed in ``files``), then
    the summary completed to the one schema (:func:`origami_sim.outputs.summary.complete`) as
    ``summary.json``; returns it."""
    failures = summary["failures"]
    if failures:
        (folder.stage / "FAILED.txt").write_text(
            "This run completed but FAILED:\n" + "".join(f"- {f}\n" for f in failures)
        )
        summary["files"]["failed"] = str(folder.out / "FAILED.txt")
    summary = complete(summary, label, panels)
    _write_json_atomic(folder.stage / "summary.json", summary)
    return summary


def _write_json_atomic(path: Path, obj: Any) -> None:
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(obj, indent=1))
    tmp.replace(path)


def _write_files(
    opt: JobOptions, res: Any, rng: Any, stage: Path, recorder: Any
) -> tuple[dict[str, str], dict[str, Any]]:
    """Every output file into ``stage``; returns {key: file name} and notes for the summary.

    A file is listed only if it was written and is not empty.
    """
    from origami_sim.outputs.export import (
        fold_document,
        plates_solids,
        write_angles_csv,
        write_fold,
    )
    from origami_sim.outputs.plot import fold_angles_figure
    from origami_sim.patterns.trilattice import LatticeSource, lattice_supports

    n, p = opt.n, opt.pattern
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
        meas.fold,
        interference=rng.interference,
        contact=res.contact_theta,
        lock=rng.lock,
        crease_limit=rng.crease_limit,
        fold_limit=res.fold_limit,
    )
    files["plot"] = "fold_angles.png"
    pick = np.unique(np.linspace(0, len(meas.time) - 1, min(len(meas.time), 40)).astype(int))
    verts = res.vertex_positions  # (k, V, 3) plate sides
    doc, violations = fold_document(
        res.pattern_description,
        res.mv,
        [verts[k] for k in pick],
        reference=[res.analytic[k] for k in pick],
        times=[float(meas.time[k]) for k in pick],
        side=opt.side,
        title=f"{n * n}-plate mechanism, pattern {p}",
        **lattice_supports(n),
        source=LatticeSource(n=n, pattern=p).to_json(),
    )
    write_fold(stage / "fold.fold", doc)
    files["fold"] = "fold.fold"
    solids = plates_solids(
        res.pattern_description,
        res.final_plate_vertices * opt.side,
        opt.thickness,
        opt.physical().bevel_width,
    )
    solids.write_stl(stage / "final.stl")
    solids.write_glb(stage / "final.glb")
    files["stl"], files["glb"] = "final.stl", "final.glb"
    video_note, encode = encode_video(recorder, stage, opt.video_settings.fps, files)
    return files, {
        "video": video_note,
        "encode": encode,
        "violations": violations,
    }


def encode_video(recorder: Any, stage: Path, fps: int, files: dict[str, str]) -> tuple[str, float]:
    """Write the recorder's frames as fold.mp4 and fold.gif into ``stage``, add them to
    ``files``, then drop every listed file that is missing or empty; returns the video note
    for the summary and the encoding time [s]."""
    from origami_sim.outputs.render import write_gif, write_mp4

    encode = 0.0
    note = "video off (--no-video)"
    if recorder is not None:
        if recorder.error is not None:
            note = f"no video: {recorder.error}"
        elif recorder.frames:
            t0 = time.perf_counter()
            write_mp4(stage / "fold.mp4", recorder.frames, fps)
            write_gif(stage / "fold.gif", recorder.frames, fps)
            encode = time.perf_counter() - t0
            files["video"], files["gif"] = "fold.mp4", "fold.gif"
            note = f"{len(recorder.frames)} frames at {fps} fps"
    for k, v in list(files.items()):
        f = stage / v
        if not f.is_file() or f.stat().st_size == 0:
            del files[k]
            note += f"; {v} came out empty and is not listed" if k in ("video", "gif") else ""
    return note, encode


def _finish(opt: JobOptions, summary: dict[str, Any], code: int) -> None:
    """Print the result (after the folder is in place)."""
    res = summary.pop("_res")
    if opt.json:
        print(json.dumps(summary))
    else:
        _report(opt, res, summary)
    for f in summary["failures"]:
        print(f"origami-sim: {f} (evidence kept in {summary['out']}/)", file=sys.stderr)


class _Stopped(Protocol):
    @property
    def stop_reason(self) -> str: ...


R = TypeVar("R", bound=_Stopped)


def run_with_progress(
    run: Callable[[], R], progress: Progress, recorder: FrameRecorder | None
) -> R:
    """Run a simulation under its progress line: an interruption is said on it, the video is
    closed either way, and the line ends with the stop reason."""
    try:
        res = run()
    except BaseException:
        progress.interrupted()
        raise
    finally:
        if recorder is not None:
            recorder.close()
    progress.done(res.stop_reason)
    return res


def simulation_failures(stop: str, detail: str, err: float, reference: str) -> list[str]:
    """Why a run failed: it diverged, or its largest fold-angle error ``err`` [rad] against
    the ``reference`` ("closed-form", "branch") exceeds CROSS_CHECK_TOL or has no state."""
    from origami_sim.sim.lattice import CROSS_CHECK_TOL

    failures = []
    if stop == "diverged":
        failures.append(f"the simulation diverged: {detail}")
    if not math.isfinite(err):
        failures.append(f"cross-check failed: no {reference} state to compare with")
    elif err > CROSS_CHECK_TOL:
        failures.append(
            f"cross-check failed: {_num(math.degrees(err))}° > {math.degrees(CROSS_CHECK_TOL):g}°"
        )
    return failures


def _num(x: float | None, nd: int = 4) -> str:
    """A number for the report, or "n/a" where there is none (no closed-form state); small
    ones in scientific notation (rather than a row of zeros)."""
    if x is None:
        return "n/a"
    return f"{x:.{nd}f}" if x == 0 or abs(x) >= 10 ** (1 - nd) else f"{x:.2e}"


#: The crease-error table lists at most this many creases (the largest errors first).
TABLE_ROWS = 12


def _report(opt: JobOptions, res: Any, s: dict[str, Any]) -> None:
    if opt.quiet:
        return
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
