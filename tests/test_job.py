"""The main job: every output, the FOLD file's validity, bad input, interruption, no GL."""

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import imageio.v3 as iio
import mujoco
import numpy as np
import pytest
import trimesh
from conftest import QUICK_LATTICE, fold_library_frames

from origami_sim import lattice
from origami_sim.angles import max_angle_dist
from origami_sim.app.cli import main
from origami_sim.app.job import JobOptions, run_job
from origami_sim.kinematics.geometry import fold_angles

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def nine_plate_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("job") / "run"
    code = main(
        [
            "simulate",
            "--plates",
            "9",
            "--out",
            str(out),
            "--quiet",
            "--duration",
            "1.5",
            "--width",
            "160",
            "--height",
            "120",
            "--fps",
            "20",
        ]
    )
    assert code == 0
    return out


def test_outputs(nine_plate_run: Path) -> None:
    names = {p.name for p in nine_plate_run.iterdir()}
    assert names == {
        "summary.json",
        "angles.csv",
        "fold_angles.png",
        "fold.mp4",
        "fold.gif",
        "model.xml",
        "fold.fold",
        "final.stl",
        "final.glb",
    }
    s = json.loads((nine_plate_run / "summary.json").read_text())
    assert s["n"] == 3 and s["stop_reason"] == "crease_limit" and s["cross_check_passed"]
    assert s["status"] == "passed" and s["failures"] == []
    # 2 mm plates: crease J-G's bevels meet at ±168.58° at θ = 25.99°.
    assert s["theta_end_deg"] == pytest.approx(s["range_end_deg"], abs=0.3)
    assert s["range_end_reason"] == "crease limit" and s["frames_off_branch"] == 0
    assert set(s["timing_s"]) >= {"simulate", "render", "encode", "export", "total"}
    # Every file the summary lists exists and is not empty.
    for f in s["files"].values():
        assert Path(f).is_file() and Path(f).stat().st_size > 0


def test_angles_csv(nine_plate_run: Path) -> None:
    lines = (nine_plate_run / "angles.csv").read_text().splitlines()
    head = lines[0].split(",")
    assert head[:2] == ["time_s", "theta_deg"] and len(head) == 2 + 2 * 9 + 1
    assert "J-G_fold_measured_deg" in head and "J-G_fold_reference_deg" in head
    assert head[-1] == "reference_note"
    # One name per crease: the CSV's are the pattern's, as in the summary and the FOLD file.
    s = json.loads((nine_plate_run / "summary.json").read_text())
    names = [h.removesuffix("_fold_measured_deg") for h in head[2:11]]
    assert names == list(s["max_fold_angle_error_per_crease_deg"])
    assert names == list(lattice(3).crease_pattern.crease_names)
    rows = np.array([[float(v) for v in ln.split(",")[:-1]] for ln in lines[1:]])
    assert rows.shape[0] > 50
    meas, ana = rows[:, 2:11], rows[:, 11:]
    assert max_angle_dist(meas, ana, period=360.0) < 0.1
    assert rows[0, 1] == pytest.approx(58.0, abs=0.01) and rows[-1, 1] < 26.5
    assert all(ln.endswith(",") for ln in lines[1:])  # every row has its reference


# imageio-ffmpeg's reader leaves its subprocess's stdin open (a third-party leak in the
# reading side, used only here to check the video).
@pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning")
def test_video_frames(nine_plate_run: Path) -> None:
    with iio.imopen(nine_plate_run / "fold.mp4", "r", plugin="FFMPEG") as video:
        frames = np.stack(list(video.iter()))
    assert frames.shape[1:] == (120, 160, 3) and frames.shape[0] >= 20
    assert frames[-1].std() > 5  # not a blank image
    gif = iio.imread(nine_plate_run / "fold.gif")
    assert gif.shape[0] >= 5


def test_model_xml_is_the_model_that_ran(nine_plate_run: Path) -> None:
    m = mujoco.MjModel.from_xml_path(str(nine_plate_run / "model.xml"))
    assert m.nbody == 10 and m.nu == 1 and m.opt.timestep == pytest.approx(0.00025)


def test_fold_file_is_valid(nine_plate_run: Path) -> None:
    doc = json.loads((nine_plate_run / "fold.fold").read_text())
    assert doc["file_spec"] in (1.1, 1.2)
    V = len(doc["vertices_coords"])
    assert V == 10 and all(len(v) == 2 for v in doc["vertices_coords"])
    E = doc["edges_vertices"]
    assert len(doc["edges_assignment"]) == len(doc["edges_foldAngle"]) == len(E) == 18
    assert all(0 <= a < V and 0 <= b < V and a != b for a, b in E)
    assert set(doc["edges_assignment"]) <= {"M", "V", "B", "F", "U"}
    assert doc["edges_assignment"].count("B") == 9  # the boundary: 9 unit edges
    for a, ang in zip(doc["edges_assignment"], doc["edges_foldAngle"], strict=True):
        assert (a == "V" and ang > 0) or (a == "M" and ang < 0) or (a == "B" and ang == 0)
    edge_set = {frozenset(e) for e in E}
    P = np.array(doc["vertices_coords"])
    for f in doc["faces_vertices"]:
        assert all(frozenset((f[i], f[(i + 1) % 3])) in edge_set for i in range(3))
        d1, d2 = P[f[1]] - P[f[0]], P[f[2]] - P[f[0]]
        assert d1[0] * d2[1] - d1[1] * d2[0] > 0  # counter-clockwise
    frames = doc["file_frames"]
    assert len(frames) >= 10
    for fr in frames:
        assert fr["frame_parent"] == 0 and fr["frame_inherit"] is True
        X = np.array(fr["vertices_coords"])
        assert X.shape == (V, 3)
        # Rigid: every edge keeps its length in the folded frames (to the soft loops' gap).
        for a, b in E:
            L0 = np.linalg.norm(P[a] - P[b])
            assert abs(np.linalg.norm(X[a] - X[b]) - L0) < 1e-5
    # The crease pattern's M/V equals the lattice's assignment for pattern 0.
    lat = lattice(3)
    cp = lat.crease_pattern
    mv = dict(zip(map(frozenset, cp.creases.tolist()), lat.mv_assignment(0), strict=True))
    for (a, b), asg in zip(E, doc["edges_assignment"], strict=True):
        if asg != "B":
            assert asg == ("V" if mv[frozenset((a, b))] > 0 else "M")


def test_meshes(nine_plate_run: Path) -> None:
    """Each plate is a closed solid, named, in both files (STL: one solid per plate)."""
    names = set(lattice(3).crease_pattern.face_names)
    text = (nine_plate_run / "final.stl").read_text()
    assert {ln.split()[1] for ln in text.splitlines() if ln.startswith("solid ")} == names
    stl = trimesh.load(nine_plate_run / "final.stl")
    assert len(stl.geometry) == 9
    for m in stl.geometry.values():
        m.merge_vertices()
        assert m.is_watertight and m.is_winding_consistent and m.volume > 0
    glb = trimesh.load(nine_plate_run / "final.glb")
    assert set(glb.graph.nodes_geometry) == names
    for m in glb.geometry.values():
        assert m.is_watertight and m.volume > 0
    assert glb.bounds[1, 2] > 0.05  # folded up: the tent rises above the base


def test_plot_is_an_image(nine_plate_run: Path) -> None:
    img = iio.imread(nine_plate_run / "fold_angles.png")
    assert img.shape[0] > 400 and img.shape[1] > 600


@pytest.mark.parametrize(
    "args,needle",
    [
        (["--plates", "0"], "perfect square"),
        (["--plates", "-4"], "perfect square"),
        (["--plates", "8"], "perfect square"),
        (["--plates", "2.5"], "perfect square"),
        (["--plates", "abc"], "perfect square"),
        (["--plates", "441"], "limit of 400"),
        (["--pattern", "4"], "0..3"),
        (["--theta-end", "61"], "[0, 60]"),
        (["--theta-end", "59"], "[0, 58.00] degrees"),
        (["--theta-end", "-1"], "[0, 60]"),
        (["--seed=-1"], "--seed must be an integer >= 0"),
        (["--width", "641", "--height", "481"], "even number of pixels"),
        (["--fps", "0"], "--fps"),
        (["--width", "-5"], "--width"),
        (["--thickness", "0"], "thickness"),
        (["--duration", "0"], "--duration"),
        (["--camera", "nowhere"], "camera"),
    ],
)
def test_bad_input_writes_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str], needle: str
) -> None:
    out = tmp_path / "run"
    code = main(["simulate", "--out", str(out), "--quiet", "--no-video", *args])
    err = capsys.readouterr().err
    assert code == 2 and needle in err and err.count("\n") == 1
    assert list(tmp_path.iterdir()) == []


def test_bad_input_leaves_no_parent_folders(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code = main(["simulate", "--out", str(tmp_path / "a" / "b" / "run"), "--seed=-1"])
    assert code == 2 and list(tmp_path.iterdir()) == []


def test_unwritable_out(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("x")
    code = main(["simulate", "--out", str(blocker / "run"), "--quiet", "--no-video"])
    assert code == 2 and "cannot be written" in capsys.readouterr().err


def test_interrupted_run_leaves_nothing(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import origami_sim.sim.sheet as sim

    def interrupt(*_: object, **__: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(sim, "simulate_sheet", interrupt)
    out = tmp_path / "run"
    assert main(["simulate", "--out", str(out), "--quiet", "--no-video"]) == 130
    assert list(tmp_path.iterdir()) == []


def test_no_gl_still_completes(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    def no_gl(*_: object, **__: object) -> None:
        raise RuntimeError("no OpenGL context")

    monkeypatch.setattr(mujoco, "Renderer", no_gl)
    out = tmp_path / "run"
    code, summary = run_job(JobOptions(n=2, out=out, quiet=True, duration=0.5))
    assert code == 0
    assert "no video" in summary["video"] and "no OpenGL context" in summary["video"]
    assert not (out / "fold.mp4").exists() and (out / "summary.json").exists()


def test_script_entry_point_help() -> None:
    p = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "simulate.py"), "--help"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert p.returncode == 0
    for opt in (
        "--plates",
        "--pattern",
        "--theta-end",
        "--duration",
        "--seed",
        "--out",
        "--no-video",
        "--quiet",
        "--json",
        "--fps",
        "--camera",
    ):
        assert opt in p.stdout
    assert "(default: 9)" in p.stdout


def test_json_summary(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code = main(
        [
            "simulate",
            "--plates",
            "4",
            "--out",
            str(tmp_path / "r"),
            "--json",
            "--no-video",
            "--duration",
            "0.5",
        ]
    )
    s = json.loads(capsys.readouterr().out)
    assert code == 0 and s["n"] == 2 and s["files"]["fold"].endswith("fold.fold")
    assert math.isfinite(s["max_fold_angle_error_deg"])


# -- FOLD frames read back ---------------------------------------------------------------------


def _flatten(doc: dict, i: int) -> dict:  # type: ignore[type-arg]
    """FOLD frame i (0 = the key frame) with inheritance applied, as the spec defines it."""
    if i == 0:
        return {k: v for k, v in doc.items() if k != "file_frames"}
    fr = doc["file_frames"][i - 1]
    base = _flatten(doc, fr.get("frame_parent", 0)) if fr.get("frame_inherit") else {}
    return {**base, **fr}


def _frame_errors(doc: dict) -> float:  # type: ignore[type-arg]
    """Largest |fold angle from a frame's coordinates - its edges_foldAngle| [deg]."""
    cp = lattice(3).crease_pattern
    edges = [tuple(e) for e in doc["edges_vertices"]]
    worst = 0.0
    for i in range(1, 1 + len(doc["file_frames"])):
        g = _flatten(doc, i)
        X = np.array(g["vertices_coords"])
        fold = np.degrees(fold_angles(cp, X))
        for c, (a, b) in enumerate(cp.creases.tolist()):
            e = edges.index((a, b)) if (a, b) in edges else edges.index((b, a))
            worst = max(worst, max_angle_dist(fold[c], g["edges_foldAngle"][e], period=360.0))
    return worst


def test_every_fold_frame_carries_its_own_fold_angles(nine_plate_run: Path) -> None:
    """Read with FOLD inheritance, each frame's edges_foldAngle is the fold of its own
    coordinates (to the 1e-9 m rounding), in Python and in the FOLD reference library."""
    doc = json.loads((nine_plate_run / "fold.fold").read_text())
    assert _frame_errors(doc) < 1e-4
    js = fold_library_frames(nine_plate_run / "fold.fold")
    assert js["frames"] == len(doc["file_frames"]) and js["checked"] == 9 * js["frames"]
    assert js["max_error_deg"] < 1e-4
    assert (js["mountain"], js["valley"], js["boundary"]) == (3, 6, 9)


def test_the_frame_check_catches_inherited_angles(nine_plate_run: Path, tmp_path: Path) -> None:
    """Frames without their own edges_foldAngle inherit the key frame's (the final state's):
    both readers then see errors of tens of degrees."""
    doc = json.loads((nine_plate_run / "fold.fold").read_text())
    for fr in doc["file_frames"]:
        del fr["edges_foldAngle"]
    assert _frame_errors(doc) > 50
    bad = tmp_path / "inherited.fold"
    bad.write_text(json.dumps(doc))
    js = fold_library_frames(bad)
    assert js["max_error_deg"] > 50


def test_plates_on_a_crease_do_not_overlap(nine_plate_run: Path) -> None:
    """At the final state (crease J-G at its fold limit) the two solids of every crease share
    no volume: points sampled in one plate's solid lie outside the other's (to 0.5 %)."""
    glb = trimesh.load(nine_plate_run / "final.glb")
    solids = {name: glb.geometry[glb.graph[name][1]] for name in glb.graph.nodes_geometry}
    cp = lattice(3).crease_pattern
    rng = np.random.default_rng(0)

    def inside_convex(m: trimesh.Trimesh, pts: np.ndarray) -> np.ndarray:
        # Convex: inside every face's plane (outward normals); GLB stores float32: 1 µm slack.
        d = np.einsum("pfk,fk->pf", pts[:, None, :] - m.triangles[None, :, 0, :], m.face_normals)
        return np.asarray((d <= 1e-6).all(axis=1))

    for f1, f2 in cp.crease_faces.tolist():
        a, b = solids[cp.face_names[f1]], solids[cp.face_names[f2]]
        assert inside_convex(a, a.vertices).all() and inside_convex(b, b.vertices).all()
        lo, hi = a.bounds
        box = lo + (hi - lo) * rng.random((200000, 3))
        pts = box[inside_convex(a, box)]
        assert len(pts) > 1000
        both = inside_convex(b, pts).mean()
        assert both < 0.005, (cp.face_names[f1], cp.face_names[f2], both)


# -- the output folder's contract -----------------------------------------------------------


def _cmd(*args: str, plates: str = "4") -> list[str]:
    """The simulate command line, run as a user would (a separate process)."""
    return [
        sys.executable,
        "-m",
        "origami_sim",
        "simulate",
        "--plates",
        plates,
        "--no-video",
        *args,
    ]


def _job(*args: str, cwd: Path, timeout: float = 120) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        _cmd(*args),
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=timeout,
        check=False,
        env={**os.environ, "MUJOCO_GL": "egl"},
    )


def test_runs_started_together_never_collide(tmp_path: Path) -> None:
    """Three runs started at once get three folders (one-second stamps are not unique)."""
    procs = [
        subprocess.Popen(
            _cmd("--quiet", "--duration", "0.5", "--seed", str(k)),
            cwd=tmp_path,
            stderr=subprocess.PIPE,
            text=True,
        )
        for k in (1, 2, 3)
    ]
    errs = [p.communicate(timeout=120)[1] for p in procs]
    assert [p.returncode for p in procs] == [0, 0, 0], errs
    runs = sorted((tmp_path / "runs").iterdir())
    assert len(runs) == 3 and all((r / "summary.json").is_file() for r in runs)
    assert not [p for p in (tmp_path / "runs").iterdir() if p.name.startswith(".")]


def test_a_target_held_by_another_run_is_refused(tmp_path: Path) -> None:
    out = tmp_path / "run"
    first = subprocess.Popen(
        _cmd("--quiet", "--out", str(out), "--duration", "3"),
        cwd=tmp_path,
    )
    lock = tmp_path / ".run.lock"
    # As long as the first run lives (loaded, as under the parallel suite, it can take well
    # over 15 s to import and analyse before it takes the lock).
    deadline = time.monotonic() + 300
    while not lock.exists():
        assert first.poll() is None and time.monotonic() < deadline, "the run never took its lock"
        time.sleep(0.05)
    second = _job("--out", str(out), "--quiet", cwd=tmp_path)
    assert second.returncode == 2 and "being written by another run" in second.stderr
    assert second.stderr.count("\n") == 1
    assert first.wait(timeout=120) == 0
    assert (out / "summary.json").is_file() and not lock.exists()


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGHUP, signal.SIGINT])
def test_signals_leave_nothing(tmp_path: Path, sig: signal.Signals) -> None:
    """SIGTERM and SIGHUP (timeout, CI, docker stop) clean up like Ctrl-C."""
    out = tmp_path / "deep" / "run"
    p = subprocess.Popen(
        _cmd("--out", str(out), "--duration", "20", plates="9"),
        cwd=tmp_path,
        stderr=subprocess.PIPE,
        stdout=subprocess.DEVNULL,
        text=True,
        # A suite started in the background (``cmd &``) hands its children SIGINT ignored, and
        # Python then keeps it ignored, as a background job should: give the run the default.
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    # Wait for the staging folder as long as the run lives (a loaded machine can take over 30 s
    # to import and analyse before it claims its folder; a fixed deadline there let the run
    # finish before the signal was sent).
    deadline = time.monotonic() + 300
    while not any((tmp_path / "deep").glob(".run.partial-*")):
        assert p.poll() is None and time.monotonic() < deadline, "the run never staged its folder"
        time.sleep(0.05)
    time.sleep(0.5)
    p.send_signal(sig)
    err = p.communicate(timeout=60)[1]
    assert p.returncode == 128 + int(sig), err
    assert "interrupted" in err and err.splitlines()[-1].startswith("origami-sim: interrupted")
    assert list(tmp_path.iterdir()) == []  # not even the parent it made


def test_stale_staging_of_dead_runs_is_swept(tmp_path: Path) -> None:
    dead = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"],
        capture_output=True,
        text=True,
        check=True,
    )
    pid = int(dead.stdout)
    stale = tmp_path / f".old.partial-{pid}"
    stale.mkdir()
    (stale / "angles.csv").write_text("half")
    (tmp_path / ".old.lock").write_text(str(pid))
    r = _job("--out", str(tmp_path / "new"), "--duration", "0.5", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "removed leftovers of dead runs" in r.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["new"]


def test_a_lock_left_empty_or_half_made_is_swept(tmp_path: Path) -> None:
    """A writer killed between creating its lock and writing its PID (the sweep's interrupted
    worker did this) left an empty lock that blocked the folder for good ("being written by
    another run (pid )"); and one killed between writing its PID file and linking it leaves
    that file. Both name no live process: the next claim sweeps them and goes ahead. The lock
    itself is never empty now (written to a file of its own, then hard-linked)."""
    from origami_sim.outputs.outdir import OutputFolder

    dead = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"],
        capture_output=True, text=True, check=True,
    )  # fmt: skip
    (tmp_path / ".run.lock").write_text("")
    (tmp_path / f".run.lock.{int(dead.stdout)}.tmp").write_text(dead.stdout)
    folder = OutputFolder.claim(tmp_path / "run")
    try:
        assert {p.name for p in folder.swept} == {".run.lock", f".run.lock.{int(dead.stdout)}.tmp"}
        assert folder.lock.read_text() == str(os.getpid())
        assert not list(tmp_path.glob(".run.lock.*.tmp"))
    finally:
        folder.abort()
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def test_out_symlink_to_empty_folder(tmp_path: Path) -> None:
    real = tmp_path / "elsewhere" / "target"
    real.mkdir(parents=True)
    (tmp_path / "parent").mkdir()
    link = tmp_path / "parent" / "link"
    link.symlink_to(real)
    r = _job("--out", str(link), "--quiet", "--duration", "0.5", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert link.is_symlink() and (real / "summary.json").is_file()
    assert sorted(p.name for p in real.parent.iterdir()) == ["target"]
    assert sorted(p.name for p in (tmp_path / "parent").iterdir()) == ["link"]


@pytest.mark.parametrize("case", ["dangling", "file", "full", "unmovable"])
def test_bad_out_targets_are_refused_before_any_work(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], case: str
) -> None:
    out = tmp_path / "out"
    if case == "dangling":
        out.symlink_to(tmp_path / "nowhere")
        needle = "does not exist"
    elif case == "file":
        out.write_text("x")
        needle = "not a folder"
    elif case == "full":
        out.mkdir()
        (out / "keep").write_text("x")
        needle = "not an empty folder"
    else:
        out.mkdir()
        real_rename = os.rename

        def refuse(a: object, b: object) -> None:
            if Path(str(a)) == out:
                raise PermissionError(1, "Operation not permitted")
            real_rename(a, b)  # type: ignore[arg-type]

        monkeypatch.setattr(os, "rename", refuse)
        needle = "cannot be replaced"
    import origami_sim.sim.sheet as sim

    def never(*_: object, **__: object) -> None:
        raise AssertionError("the simulation ran")

    monkeypatch.setattr(sim, "simulate_sheet", never)
    before = sorted(p.name for p in tmp_path.iterdir())
    code = main(["simulate", "--plates", "4", "--no-video", "--quiet", "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and needle in err and err.count("\n") == 1, err
    assert sorted(p.name for p in tmp_path.iterdir()) == before


def test_failed_cross_check_keeps_marked_evidence(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    import origami_sim.sim.stepping as stepping

    monkeypatch.setattr(stepping, "CROSS_CHECK_TOL", 0.0)
    out = tmp_path / "run"
    code = main([*QUICK_LATTICE, "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 1 and "cross-check failed" in err and "evidence kept" in err
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "failed" and s["failures"] and not s["cross_check_passed"]
    assert "FAILED" in (out / "FAILED.txt").read_text()


def test_progress_is_a_line_log_off_a_terminal(tmp_path: Path) -> None:
    r = _job("--out", str(tmp_path / "r"), "--duration", "0.5", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "\r" not in r.stderr
    bars = [ln for ln in r.stderr.splitlines() if "folding [" in ln]
    assert 3 <= len(bars) <= 12 and "100%" in bars[-1] and "crease_limit" in bars[-1]


def test_the_runs_fold_file_reads_back_as_the_lattice(nine_plate_run: Path) -> None:
    """The run's fold.fold carries the producer's tag; read back, its pattern is the
    lattice's (its crease order, its closed form as the reference)."""
    from origami_sim.patterns.read import read_pattern
    from origami_sim.patterns.trilattice import LatticeSource

    doc = json.loads((nine_plate_run / "fold.fold").read_text())
    assert doc["origami_sim:source"] == {"kind": "lattice", "n": 3, "pattern": 0}
    assert read_pattern(nine_plate_run / "fold.fold").source == LatticeSource(n=3, pattern=0)
