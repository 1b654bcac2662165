"""Parameter sweeps: many simulate runs, one table and one figure, on a local pool or on Ray.

A sweep is a grid (the Cartesian product of each swept option's values; optionally ``samples``
points drawn at random from it instead) over the options of ``origami-sim simulate``. Values
come from the command line (``--plates 4,9,16 --thickness 0.0005:0.004:8``: a list, or
``start:stop:count`` evenly spaced, both ends included) or from a TOML file (a ``[sweep]``
table of lists or such strings, and a ``[fixed]`` table of single values).

Each point runs the main job (no video by default) into its own folder
``<out>/points/<key>/`` (key: the point's index and a hash of its parameters) and becomes one
row of ``<out>/results.csv`` (and ``results.parquet`` when pyarrow is installed): its
parameters, status, stop reason, contact/lock angles, errors, loop gap, steps, wall time and
folder. The table is rewritten atomically after every finished point, so Ctrl-C leaves the
finished rows and their folders valid, and ``--resume`` skips the points already in it (by
key). A point that fails or diverges is a row with its reason; it never stops the sweep.
``<out>/summary.png`` plots each swept parameter against the stop angle and the error.

Engines: a local process pool (``jobs`` workers, the default; nothing to install or start),
or an existing Ray cluster (``ray="auto"`` or an address; ``pip install origami_sim[cluster]``).
Both run the same function on the same points, so they give the same rows (but for wall
times).
"""

from __future__ import annotations

import csv
import hashlib
import itertools
import json
import math
import os
import shutil
import sys
import time
import tomllib
from collections.abc import Callable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from origami_sim.errors import OrigamiError, finite_float

#: The options a sweep may vary or fix, with their types (as on the simulate command line).
PARAMETERS: dict[str, type] = {
    "plates": int,
    "pattern": int,
    "drive": str,
    "theta_end": float,  # [deg]
    "duration": float,
    "seed": int,
    "side": float,
    "thickness": float,
    "density": float,
    "bevel": float,
    "timestep": float,
    "integrator": str,
    "servo_hz": float,
    "servo_damping": float,
    "gravity": bool,
    "video": bool,
    # A crease pattern instead of the lattice: a FOLD file, or a generated Miura-ori "CxR".
    "fold": str,
    "miura": str,
    # A crease pattern's panels: rigid, compliant or auto (as simulate --panels), and the
    # fold percent compliant panels fold to.
    "panels": str,
    "fold_percent": float,
    "fold_steps": int,
    # Compliant panels' MuJoCo model (panels or nodes) and stiffness (sheet or
    # origami-simulator), as simulate --compliant-model / --stiffness.
    "compliant_model": str,
    "stiffness": str,
}
#: Columns of results.csv after the parameters.
RESULT_COLUMNS = [
    "key",
    "status",
    "reason",
    "stop_reason",
    "theta_end_deg",
    "contact_theta_deg",
    "lock_deg",
    "range_end_deg",
    "max_fold_angle_error_deg",
    "max_branch_distance_deg",
    "max_loop_gap",
    "panels",
    "max_strain",
    "mean_strain",
    "fold_reached",
    "contacts",
    "steps",
    "wall_s",
    "folder",
]
#: Columns that differ between runs of the same point (left out when comparing engines).
TIMING_COLUMNS = ("wall_s",)


def parse_values(name: str, text: str) -> list[Any]:
    """The values of option ``name`` from "a,b,c" or "start:stop:count" (numbers only)."""
    if name not in PARAMETERS:
        raise OrigamiError(f"cannot sweep {name!r}; options: {', '.join(PARAMETERS)}")
    kind = PARAMETERS[name]
    text = str(text).strip()
    if ":" in text:
        parts = text.split(":")
        if kind not in (int, float) or len(parts) != 3:
            raise OrigamiError(
                f"--{name.replace('_', '-')} range must be start:stop:count (numbers), got {text!r}"
            )
        try:
            a, b, k = float(parts[0]), float(parts[1]), int(parts[2])
        except ValueError:
            raise OrigamiError(
                f"--{name.replace('_', '-')} range {text!r} is not numbers"
            ) from None
        if k < 1 or not (math.isfinite(a) and math.isfinite(b)):
            raise OrigamiError(f"--{name.replace('_', '-')} range needs count >= 1, got {text!r}")
        vals: list[Any] = np.linspace(a, b, k).tolist()
        if kind is int:
            ints = sorted({round(v) for v in vals})
            return ints
        return vals
    items = [t.strip() for t in text.split(",")]
    if not text or any(t == "" for t in items):
        raise OrigamiError(f"--{name.replace('_', '-')} takes comma-separated values, got {text!r}")
    out = [_convert(name, kind, t) for t in items]
    if len(set(map(str, out))) != len(out):
        raise OrigamiError(f"--{name.replace('_', '-')} lists a value more than once: {text!r}")
    return out


def _convert(name: str, kind: type, value: Any) -> Any:
    flag = f"--{name.replace('_', '-')}"
    if kind is bool:
        if isinstance(value, bool):
            return value
        t = str(value).lower()
        if t in ("true", "1", "yes", "on"):
            return True
        if t in ("false", "0", "no", "off"):
            return False
        raise OrigamiError(f"{flag} takes true or false, got {value!r}")
    if kind is int:
        if isinstance(value, int) and not isinstance(value, bool):
            return value
        t = str(value)
        if not (t.isascii() and t.lstrip("-").isdigit()):
            raise OrigamiError(f"{flag} takes integers, got {value!r}")
        return int(t)
    if name == "fold":
        f = Path(str(value)).expanduser()
        if not f.is_file():
            raise OrigamiError(f"--fold {value}: no such file")
        return str(f.resolve())  # workers (a Ray cluster's too) need no working directory
    if kind is float:
        return finite_float(value, flag)
    return str(value)


@dataclass
class SweepSpec:
    """What to sweep: swept values per option, fixed options, and optional random samples."""

    swept: dict[str, list[Any]]
    fixed: dict[str, Any] = field(default_factory=dict)
    samples: int | None = None
    sample_seed: int = 0

    @staticmethod
    def from_toml(path: Path) -> SweepSpec:
        """``[sweep]`` (lists or "start:stop:count"), ``[fixed]``, optional ``samples``."""
        try:
            data = tomllib.loads(path.read_text())
        except OSError as e:
            raise OrigamiError(f"cannot read {path}: {e.strerror or e}") from None
        except tomllib.TOMLDecodeError as e:
            raise OrigamiError(f"{path} is not valid TOML: {e}") from None
        unknown = set(data) - {"sweep", "fixed", "samples", "sample_seed"}
        if unknown:
            raise OrigamiError(
                f"{path}: unknown table(s) {', '.join(sorted(unknown))}; use [sweep], [fixed], "
                "samples, sample_seed"
            )
        swept = {}
        for k, v in data.get("sweep", {}).items():
            if isinstance(v, list):
                swept[k] = parse_values(k, ",".join(map(str, v)))
            else:
                swept[k] = parse_values(k, str(v))
        fixed = {}
        for k, v in data.get("fixed", {}).items():
            if k not in PARAMETERS:
                raise OrigamiError(f"{path}: cannot set {k!r}; options: {', '.join(PARAMETERS)}")
            fixed[k] = _convert(k, PARAMETERS[k], v)
        return SweepSpec(swept, fixed, data.get("samples"), int(data.get("sample_seed", 0)))

    def points(self) -> list[dict[str, Any]]:
        """Every point's full parameters (swept ones first, in the order given)."""
        if not self.swept:
            raise OrigamiError("nothing to sweep: give at least one option with several values")
        both = set(self.swept) & set(self.fixed)
        if both:
            raise OrigamiError(f"{', '.join(sorted(both))} both swept and fixed")
        names = list(self.swept)
        grid = [
            dict(zip(names, combo, strict=True))
            for combo in itertools.product(*(self.swept[k] for k in names))
        ]
        if self.samples is not None:
            if (
                isinstance(self.samples, bool)
                or not isinstance(self.samples, int)
                or self.samples < 1
            ):
                raise OrigamiError(f"samples must be a positive integer, got {self.samples!r}")
            rng = np.random.default_rng(self.sample_seed)
            pick = rng.choice(len(grid), size=min(self.samples, len(grid)), replace=False)
            grid = [grid[i] for i in sorted(pick.tolist())]
        return [{**p, **self.fixed} for p in grid]


#: What a crease-pattern point takes besides its pattern (the lattice's pattern, drive,
#: theta_end and plates do not apply).
SHEET_PARAMETERS = (
    "duration",
    "side",
    "thickness",
    "density",
    "bevel",
    "timestep",
    "integrator",
    "servo_hz",
    "servo_damping",
    "gravity",
    "video",
    "seed",
    "panels",
    "fold_percent",
    "fold_steps",
    "compliant_model",
    "stiffness",
)


def _run_sheet_point(p: dict[str, Any], folder: str) -> dict[str, Any]:
    """One crease-pattern point (``fold`` or ``miura``): run_sheet_job; raises OrigamiError
    for options that do not apply."""
    from origami_sim.app.sheet_job import SheetJobOptions, job_mechanism, run_sheet_job
    from origami_sim.patterns.generators import miura
    from origami_sim.patterns.read import read_pattern

    if "fold" in p and "miura" in p:
        raise OrigamiError("a point has one crease pattern: fold or miura, not both")
    if "fold" in p:
        sheet = read_pattern(Path(p.pop("fold")))
    else:
        text = str(p.pop("miura")).lower()
        cols, x, rows = text.partition("x")
        if not (x and cols.isdigit() and rows.isdigit()):
            raise OrigamiError(f"miura takes COLSxROWS, e.g. 4x4; got {text!r}")
        sheet = miura(int(cols), int(rows))
    bad = [k for k in p if k not in SHEET_PARAMETERS]
    if bad:
        raise OrigamiError(
            f"{', '.join(bad)} do not apply to a crease pattern; it takes "
            + ", ".join(SHEET_PARAMETERS)
        )
    p.pop("seed", None)  # the pattern run starts at rest: the seed changes nothing
    panels = str(p.pop("panels", "rigid"))
    percent = p.pop("fold_percent", None)
    steps = p.pop("fold_steps", None)
    own: dict[str, Any] = {k: p.pop(k) for k in ("compliant_model", "stiffness") if k in p}
    if panels not in ("rigid", "compliant", "auto"):
        raise OrigamiError(f"panels must be rigid, compliant or auto, got {panels!r}")
    mech = None
    if panels == "auto":
        from origami_sim.kinematics.rigid import NotRigidlyFoldable

        try:
            mech = job_mechanism(SheetJobOptions(sheet=sheet, **p))
            # Rigid: the compliant model's fold percent and steps do not apply, as simulate
            # --panels auto ignores them (a sweep over a library of patterns gives them all).
            panels, percent, steps, own = "rigid", None, None, {}
        except NotRigidlyFoldable:
            panels = "compliant"
    if panels == "compliant":
        return _run_compliant_point(sheet, {**p, **own}, percent, steps, folder)
    if percent is not None or steps is not None or own:
        raise OrigamiError(
            "fold_percent, fold_steps, compliant_model and stiffness apply to compliant "
            "panels only (panels=compliant)"
        )
    code, s = run_sheet_job(
        SheetJobOptions(
            sheet=sheet, out=Path(folder), quiet=True, video=bool(p.pop("video", False)), **p
        ),
        mech,
    )
    return {
        "status": "passed" if code == 0 else "failed",
        "reason": "; ".join(s["failures"]),
        "stop_reason": s["stop_reason"],
        "range_end_deg": None,
        "max_fold_angle_error_deg": s["max_fold_angle_error_deg"],
        "max_loop_gap": s["max_loop_gap"],
        "panels": "rigid",
        "steps": s["steps"],
    }


def _run_compliant_point(
    sheet: Any, p: dict[str, Any], percent: float | None, steps: int | None, folder: str
) -> dict[str, Any]:
    """One crease-pattern point with compliant panels: run_compliant_job (plate side,
    thickness and density apply; the rigid servo and integrator options do not)."""
    from origami_sim.app.compliant_job import CompliantJobOptions, run_compliant_job

    takes = {"side", "thickness", "density", "gravity", "video", "compliant_model", "stiffness"}
    bad = [k for k in p if k not in takes]
    if bad:
        raise OrigamiError(
            f"{', '.join(bad)} do not apply to compliant panels; they take "
            + ", ".join(sorted(takes | {"fold_percent", "fold_steps"}))
        )
    code, s = run_compliant_job(
        CompliantJobOptions(
            sheet=sheet, fold_end=1.0 if percent is None else float(percent),
            steps=CompliantJobOptions.steps if steps is None else int(steps), out=Path(folder),
            quiet=True, video=bool(p.pop("video", False)),
            formulation=str(p.pop("compliant_model", "panels")), **p,
        )
    )  # fmt: skip
    return {
        "status": "passed" if code == 0 else "failed",
        "reason": "; ".join(s["failures"]),
        "stop_reason": s["stop_reason"],
        "max_fold_angle_error_deg": s["max_fold_angle_error_deg"],
        "panels": "compliant",
        "max_strain": s["max_strain"],
        "mean_strain": s["mean_strain"],
        "fold_reached": s["fold_reached"],
        "contacts": s["contacts"],
        "steps": s["steps"],
    }


def point_key(index: int, params: dict[str, Any]) -> str:
    """A point's stable name: its index and a hash of its parameters."""
    digest = hashlib.sha256(json.dumps(params, sort_keys=True).encode()).hexdigest()[:10]
    return f"p{index:04d}-{digest}"


def run_point(params: dict[str, Any], folder: str) -> dict[str, Any]:
    """Run one point's simulation into ``folder``; never raises (failures are rows)."""
    import math as _math

    from origami_sim.outputs.render import choose_gl_backend

    choose_gl_backend()
    from origami_sim.app.job import JobOptions, run_job
    from origami_sim.patterns.trilattice import n_from_plates

    row: dict[str, Any] = {"status": "error", "reason": "", "folder": folder}
    t0 = time.perf_counter()
    try:
        p = dict(params)
        if "fold" in p or "miura" in p:
            row.update(_run_sheet_point(p, folder))
            row["wall_s"] = time.perf_counter() - t0
            return row
        if p.pop("panels", "rigid") != "rigid" or "fold_percent" in p:
            raise OrigamiError("panels and fold_percent are a crease pattern's (fold or miura)")
        n = n_from_plates(p.pop("plates", 9), min_n=2)
        theta = p.pop("theta_end", None)
        opt = JobOptions(
            n=n,
            theta_end=None if theta is None else _math.radians(theta),
            out=Path(folder),
            quiet=True,
            video=bool(p.pop("video", False)),
            **p,
        )
        code, s = run_job(opt)
        row.update(
            status="passed" if code == 0 else "failed",
            reason="; ".join(s["failures"]),
            stop_reason=s["stop_reason"],
            theta_end_deg=s["theta_end_deg"],
            contact_theta_deg=s["contact_theta_deg"],
            lock_deg=s["lock_deg"],
            range_end_deg=s["range_end_deg"],
            max_fold_angle_error_deg=s["max_fold_angle_error_deg"],
            max_branch_distance_deg=s["max_branch_distance_deg"],
            max_loop_gap=s["max_loop_gap"],
            steps=s["steps"],
        )
    except OrigamiError as e:
        row.update(status="invalid", reason=str(e))
    except Exception as e:  # a crash in one point is that point's row, not the sweep's end
        row.update(status="error", reason=f"{type(e).__name__}: {e}")
    row["wall_s"] = time.perf_counter() - t0
    return row


class _Engine:
    """Submit points, get (index, row) back as they finish."""

    def run(
        self, todo: list[tuple[int, dict[str, Any], str]]
    ) -> Iterator[tuple[int, dict[str, Any]]]:
        raise NotImplementedError

    def close(self, interrupted: bool = False) -> None:
        pass


class LocalPool(_Engine):
    """A local process pool (spawned workers: each imports MuJoCo itself)."""

    def __init__(self, jobs: int) -> None:
        import multiprocessing as mp

        self.pool = ProcessPoolExecutor(max_workers=jobs, mp_context=mp.get_context("spawn"))

    def run(
        self, todo: list[tuple[int, dict[str, Any], str]]
    ) -> Iterator[tuple[int, dict[str, Any]]]:
        futs: dict[Future[dict[str, Any]], int] = {
            self.pool.submit(run_point, params, folder): i for i, params, folder in todo
        }
        pending = set(futs)
        while pending:
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            for f in done:
                yield futs[f], f.result()

    def close(self, interrupted: bool = False) -> None:
        if interrupted:
            # Ctrl-C in a terminal reaches the workers too; an interrupt raised here alone
            # must stop them the same way (SIGTERM: each job removes its staging folder).
            for proc in list(getattr(self.pool, "_processes", {}).values()):
                proc.terminate()
        self.pool.shutdown(wait=True, cancel_futures=True)


class RayEngine(_Engine):
    """An existing Ray cluster (``address``: "auto", "local" for a fresh local instance, or
    ray://host:port)."""

    def __init__(self, address: str) -> None:
        try:
            import ray
        except ImportError:
            raise OrigamiError(
                "--ray needs the ray package: pip install 'origami_sim[cluster]'"
            ) from None
        self.ray = ray
        self.started = not ray.is_initialized()
        if self.started:
            ray.init(address=None if address == "local" else address, log_to_driver=False)
        self.remote = ray.remote(run_point)

    def run(
        self, todo: list[tuple[int, dict[str, Any], str]]
    ) -> Iterator[tuple[int, dict[str, Any]]]:
        refs = {self.remote.remote(params, folder): i for i, params, folder in todo}
        pending = list(refs)
        while pending:
            done, pending = self.ray.wait(pending, num_returns=1)
            for r in done:
                yield refs[r], self.ray.get(r)

    def close(self, interrupted: bool = False) -> None:
        if self.started:
            self.ray.shutdown()


def _read_rows(path: Path) -> dict[str, dict[str, str]]:
    if not path.is_file():
        return {}
    with path.open(newline="") as fh:
        return {r["key"]: r for r in csv.DictReader(fh)}


def _write_rows(path: Path, columns: list[str], rows: list[dict[str, Any]]) -> None:
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    with tmp.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=columns, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in columns})
    tmp.replace(path)


class _Progress:
    def __init__(self, stream: TextIO | None, total: int) -> None:
        self.stream, self.total, self.t0 = stream, total, time.perf_counter()
        self.tty = bool(stream is not None and stream.isatty())

    def __call__(self, done: int, row: dict[str, Any]) -> None:
        if self.stream is None:
            return
        el = time.perf_counter() - self.t0
        eta = el / done * (self.total - done) if done else 0.0
        text = (
            f"  sweep [{done}/{self.total}] {row['key']} {row['status']}"
            f" ({row.get('stop_reason') or row['reason'][:60]})  elapsed {el:5.0f} s  "
            f"ETA {eta:5.0f} s"
        )
        self.stream.write(("\r" + text + "\x1b[K") if self.tty else text + "\n")
        self.stream.flush()

    def done(self) -> None:
        if self.stream is not None and self.tty:
            self.stream.write("\n")


def run_sweep(
    spec: SweepSpec,
    out: Path,
    *,
    jobs: int = 1,
    ray: str | None = None,
    resume: bool = False,
    stream: TextIO | None = sys.stderr,
    engine_factory: Callable[[], _Engine] | None = None,
) -> list[dict[str, Any]]:
    """Run the sweep into ``out``; returns the rows (in point order)."""
    points = spec.points()
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise OrigamiError(f"--jobs must be a positive integer, got {jobs!r}")
    table = out / "results.csv"
    if out.exists() and not resume and any(out.iterdir()):
        raise OrigamiError(f"--out {out} already holds a sweep; add --resume to continue it")
    (out / "points").mkdir(parents=True, exist_ok=True)
    names = list(dict.fromkeys([*spec.swept, *spec.fixed]))
    columns = [*names, *RESULT_COLUMNS]
    keys = [point_key(i, p) for i, p in enumerate(points)]
    old = _read_rows(table) if resume else {}
    rows: dict[int, dict[str, Any]] = {}
    for i, k in enumerate(keys):
        if k in old and old[k].get("status") in ("passed", "failed", "invalid"):
            rows[i] = old[k]
    todo = [(i, p, str(out / "points" / keys[i])) for i, p in enumerate(points) if i not in rows]
    # A point folder with no row in the table (a run that finished after the sweep was
    # interrupted, before its row was written): the table decides, so run it again.
    for _, _, folder in todo:
        if Path(folder).is_dir():
            shutil.rmtree(folder)
    progress = _Progress(stream, len(points))
    engine = engine_factory() if engine_factory else RayEngine(ray) if ray else LocalPool(jobs)
    interrupted = True
    try:
        for i, row in engine.run(todo):
            row = {**points[i], **row, "key": keys[i]}
            rows[i] = row
            _write_rows(table, columns, [rows[j] for j in sorted(rows)])
            progress(len(rows), row)
        interrupted = False
    finally:
        progress.done()
        engine.close(interrupted)
    ordered = [rows[j] for j in sorted(rows)]
    _write_parquet(out / "results.parquet", columns, ordered)
    summary_figure(out / "summary.png", list(spec.swept), ordered)
    return ordered


def _write_parquet(path: Path, columns: list[str], rows: list[dict[str, Any]]) -> None:
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return
    data = {c: [None if r.get(c) in ("", None) else str(r.get(c)) for r in rows] for c in columns}
    tmp = path.with_name(f".{path.name}.tmp")
    pq.write_table(pa.table(data), tmp)
    tmp.replace(path)


def _num(v: Any) -> float:
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def summary_figure(path: Path, swept: list[str], rows: list[dict[str, Any]]) -> None:
    """Each swept parameter against the stop angle and the fold-angle error (PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    k = max(1, len(swept))
    fig, axes = plt.subplots(2, k, figsize=(3.6 * k, 6.0), dpi=110, squeeze=False)
    ok = [r for r in rows if r.get("status") in ("passed", "failed")]
    for j, name in enumerate(swept):
        xs = [r.get(name) for r in ok]
        numeric = all(isinstance(x, (int, float)) or _is_number(x) for x in xs)
        labels = sorted({str(x) for x in xs})
        pos = [_num(x) for x in xs] if numeric else [labels.index(str(x)) for x in xs]
        for row_ax, col, unit in (
            (0, "theta_end_deg", "stop angle θ [deg]"),
            (1, "max_fold_angle_error_deg", "max fold-angle error [deg]"),
        ):
            ax = axes[row_ax][j]
            ys = [_num(r.get(col)) for r in ok]
            colours = ["tab:blue" if r.get("status") == "passed" else "tab:red" for r in ok]
            ax.scatter(pos, ys, c=colours, s=18)
            ax.set_xlabel(name)
            ax.set_ylabel(unit)
            if not numeric:
                # Files by name (their folders are in the table), long labels turned.
                short = [Path(x).name if name == "fold" else x for x in labels]
                ax.set_xticks(range(len(labels)), short, rotation=30 if len(short) > 2 else 0)
            if row_ax == 1 and any(y > 0 for y in ys if math.isfinite(y)):
                ax.set_yscale("log")
            ax.grid(alpha=0.3)
    fig.suptitle(f"sweep: {len(rows)} points ({len(ok)} ran; red = failed check)")
    fig.tight_layout()
    tmp = path.with_name(f".{path.name}.tmp.png")
    fig.savefig(tmp)
    plt.close(fig)
    tmp.replace(path)


def _is_number(x: Any) -> bool:
    return math.isfinite(_num(x))
