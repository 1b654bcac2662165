"""What every job shares: the physical and output options, the output folder's frame, the
progress line, the summary's last write, the video's encoding and the failure rules.

The output folder's contract (:mod:`origami_sim.outputs.outdir`): files are written into a
hidden staging folder beside the target and renamed into place only when every file is
complete, so bad input, a crash or an interruption (Ctrl-C, SIGTERM, SIGHUP) leaves nothing.
A run that completes but fails its cross-check or diverges keeps its folder as evidence, marked
unmistakably: ``summary.json`` has ``"status": "failed"`` with the reasons, a ``FAILED.txt``
says why, and the exit status is 1. The jobs: :mod:`.sheet_job` (any rigid crease pattern, the
lattice's too), :mod:`.job` (``--plates N``: the lattice's analysis and its output formats on
the same run) and :mod:`.compliant_job` (panels that bend).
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

from origami_sim.outputs.outdir import OutputFolder, default_name
from origami_sim.outputs.render import VideoSettings
from origami_sim.outputs.summary import complete

if TYPE_CHECKING:  # the recorder imports mujoco; the CLI imports this module before it
    from origami_sim.outputs.render import FrameRecorder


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
    from origami_sim.sim.stepping import CROSS_CHECK_TOL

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
