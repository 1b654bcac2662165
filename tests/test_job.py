"""The main job: every output, the FOLD file's validity, bad input, interruption, no GL."""

import json
import math
import subprocess
import sys
from pathlib import Path

import imageio.v3 as iio
import mujoco
import numpy as np
import pytest
import trimesh

from origami_sim import lattice
from origami_sim.cli import main
from origami_sim.job import JobOptions, run_job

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
    assert s["n"] == 3 and s["stop_reason"] == "contact" and s["cross_check_passed"]
    assert s["contact_theta_deg"] == pytest.approx(22.6, abs=0.3)
    assert set(s["timing_s"]) >= {"simulate", "render", "encode", "export", "total"}


def test_angles_csv(nine_plate_run: Path) -> None:
    lines = (nine_plate_run / "angles.csv").read_text().splitlines()
    head = lines[0].split(",")
    assert head[:2] == ["time_s", "theta_deg"] and len(head) == 2 + 2 * 9
    assert "J-G_measured_deg" in head and "J-G_analytic_deg" in head
    rows = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    assert rows.shape[0] > 50
    meas, ana = rows[:, 2:11], rows[:, 11:]
    assert np.abs(meas - ana).max() < 0.1
    assert rows[0, 1] == pytest.approx(58.0, abs=0.01) and rows[-1, 1] < 23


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
    stl = trimesh.load(nine_plate_run / "final.stl")
    assert len(stl.faces) == 9 * 8
    glb = trimesh.load(nine_plate_run / "final.glb")
    assert sum(len(g.faces) for g in glb.geometry.values()) == 9 * 8
    assert stl.bounds[1, 2] > 0.05  # folded up: the tent rises above the base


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
        (["--theta-end", "-1"], "[0, 60]"),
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


def test_unwritable_out(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("x")
    code = main(["simulate", "--out", str(blocker / "run"), "--quiet", "--no-video"])
    assert code == 2 and "cannot be written" in capsys.readouterr().err


def test_interrupted_run_leaves_nothing(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import origami_sim.sim as sim

    def interrupt(*_: object, **__: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(sim, "simulate", interrupt)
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
