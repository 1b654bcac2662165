"""simulate --panels compliant|auto: the summary keeps the crease-pattern summary's keys and
adds the compliant ones, the outputs are complete (FOLD frames with simulated angles and
strain), auto picks the model by rigid foldability, bad input leaves nothing."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest
from conftest import fold_library_frames

from origami_sim.angles import max_angle_dist
from origami_sim.app.cli import main

FAST = ["--fold-percent", "0.5", "--fold-steps", "5", "--no-video", "--json"]


def _summary(capsys: pytest.CaptureFixture[str]) -> dict:  # type: ignore[type-arg]
    out = capsys.readouterr().out.strip().splitlines()
    return json.loads(out[-1])  # type: ignore[no-any-return]


def test_compliant_run_has_the_rigid_keys_and_its_own(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert (
        main(["simulate", "--miura", "2x2", "--no-video", "--json", "--out", str(tmp_path / "r")])
        == 0
    )
    rigid = _summary(capsys)
    code = main(
        ["simulate", "--miura", "2x2", "--panels", "compliant", *FAST, "--out", str(tmp_path / "c")]
    )
    comp = _summary(capsys)
    assert code == 0, comp["failures"]
    assert set(rigid) <= set(comp)
    assert {"panels", "max_strain", "mean_strain", "fold_reached", "contacts"} <= set(comp)
    assert comp["panels"] == "compliant" and comp["stop_reason"] == "target"
    assert comp["fold_end"] == pytest.approx(0.5) and 0.3 < comp["fold_reached"] < 0.7
    assert comp["max_fold_angle_error_deg"] < 0.1 and comp["max_strain"] < 1e-5
    for f in comp["files"].values():
        assert Path(f).is_file() and Path(f).stat().st_size > 0
    doc = json.loads((tmp_path / "c" / "fold.fold").read_text())
    frames = doc["file_frames"]
    assert len(frames) == 5 and all("origami_sim:vertices_strain" in fr for fr in frames)
    assert len(frames[-1]["origami_sim:vertices_strain"]) == len(doc["vertices_coords"])
    # The frames carry the simulated angles (not the targets): they grow with the percent.
    last = [abs(a) for a in frames[-1]["edges_foldAngle"]]
    first = [abs(a) for a in frames[0]["edges_foldAngle"]]
    assert max(last) > 5 * max(first) > 0 and max(last) < 180 * 0.5 * 1.6
    # Frame 0 is the pattern as drawn; the folded frames are the model's triangles (a bent
    # quad is no planar face), diagonals as F edges: the FOLD reference library finds every
    # frame's angles in its coordinates (to their 1e-9 m rounding), facets' bends included.
    assert len(doc["faces_vertices"]) == 4
    assert len(frames[-1]["faces_vertices"]) == 8
    assert frames[-1]["edges_assignment"].count("F") == 4
    js = fold_library_frames(tmp_path / "c" / "fold.fold")
    assert js["frames"] == 5 and js["checked"] == 5 * (4 + 4)  # 4 creases, 4 diagonals
    assert js["max_error_deg"] < 1e-4
    # The creases' angles in the file are the simulated ones (the CSV's, to the loop gap).
    with (tmp_path / "c" / "angles.csv").open() as f:
        rows = list(csv.DictReader(f))
    names = doc["origami_sim:edges_name"]
    for name in comp["driving_creases"]:
        e = names.index(name)
        assert frames[-1]["edges_foldAngle"][e] == pytest.approx(
            float(rows[-1][f"{name}_fold_measured_deg"]), abs=1e-3
        )


def test_auto_chooses_by_rigid_foldability(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """Rigid where the pattern is rigidly foldable (its mechanism, built to decide, is the
    job's: built once), else compliant, saying why."""
    import origami_sim.kinematics.mechanism as mechanism

    built = []
    real = mechanism.mechanism_of

    def counted(*a: object, **k: object) -> object:
        built.append(1)
        return real(*a, **k)  # type: ignore[arg-type]

    monkeypatch.setattr(mechanism, "mechanism_of", counted)
    assert (
        main(
            [
                "simulate",
                "--miura",
                "2x2",
                "--panels",
                "auto",
                "--no-video",
                "--out",
                str(tmp_path / "a"),
            ]
        )
        == 0
    )
    assert "panels auto -> rigid" in capsys.readouterr().err
    assert len(built) == 1
    vertex = ["--vertex", "90,90,90,90", "--assign", "MMMV", "--panels", "auto"]
    code = main(
        [
            "simulate",
            *vertex,
            "--fold-percent",
            "0.3",
            "--fold-steps",
            "3",
            "--out",
            str(tmp_path / "b"),
        ]
    )
    err = capsys.readouterr().err
    assert code == 0 and "panels auto -> compliant (not rigidly foldable" in err
    s = json.loads((tmp_path / "b" / "summary.json").read_text())
    assert s["panels"] == "compliant" and s["rigidly_foldable"] is False


@pytest.mark.parametrize(
    "extra,needle",
    [
        (["--fold-percent", "1.5"], "--fold-percent must be in (0, 1]"),
        (["--fold-steps", "0"], "--fold-steps must be in 1..1000"),
        (["--drive-crease", "e0=90"], "compliant panels take --fold-percent"),
    ],
)
def test_bad_compliant_input_is_one_line_and_writes_nothing(
    extra: list[str], needle: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "x"
    assert (
        main(["simulate", "--miura", "2x2", "--panels", "compliant", *extra, "--out", str(out)])
        == 2
    )
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1
    assert not out.exists()


def test_every_run_writes_one_summary_schema(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The lattice, a rigid crease pattern and compliant panels: the same keys, in the same
    order (origami_sim.outputs.summary.KEYS), null where a key does not apply."""
    from origami_sim.outputs.summary import KEYS

    runs = {
        "lattice": ["--plates", "4", "--duration", "0.5"],
        "miura": ["--miura", "2x2"],
        "compliant": ["--miura", "2x2", "--panels", "compliant", "--fold-percent", "0.3",
                      "--fold-steps", "3"],
    }  # fmt: skip
    keys = {}
    for name, args in runs.items():
        assert main(["simulate", *args, "--no-video", "--json", "--out", str(tmp_path / name)]) == 0
        s = _summary(capsys)
        assert list(s)[: len(KEYS)] == list(KEYS), name
        on_disk = json.loads((tmp_path / name / "summary.json").read_text())
        assert list(on_disk) == list(s)
        keys[name] = set(s)
    assert keys["lattice"] == keys["miura"] == set(KEYS)
    lat = json.loads((tmp_path / "lattice" / "summary.json").read_text())
    # The lattice runs in the one pipeline: its pivot drive's fold parameter t is there too,
    # with θ = 60° (1 - t) (θ and t of one run).
    assert lat["panels"] == "rigid" and lat["n"] == 2 and lat["pattern"] == 0
    assert lat["theta_start_deg"] == pytest.approx(60.0 * (1.0 - lat["fold_start"]), abs=1e-6)
    assert lat["label"] == "4-plate lattice, pattern 0"


def test_the_lattice_folds_with_compliant_panels(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`--plates N --panels compliant`: the lattice's sheet in the compliant pipeline (its
    creases' names, its label); a rigidly foldable pattern strains next to nothing and agrees
    with the quasi-static reference; the rigid lattice's options are refused by name."""
    code = main(
        ["simulate", "--plates", "9", "--pattern", "1", "--panels", "compliant", *FAST,
         "--out", str(tmp_path / "c")]
    )  # fmt: skip
    s = _summary(capsys)
    assert code == 0, s["failures"]
    assert s["label"] == "9-plate lattice, pattern 1" and s["panels"] == "compliant"
    assert "J-G" in s["max_fold_angle_error_per_crease_deg"]
    assert s["max_fold_angle_error_deg"] < 0.1 and s["max_strain"] < 1e-5
    assert s["reference"] == "quasi-static solver"
    assert main(["simulate", "--plates", "9", "--panels", "compliant", "--theta-end", "40"]) == 2
    assert "--theta-end are the rigid lattice's" in capsys.readouterr().err


def test_compliant_runs_write_meshes_coloured_by_strain(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """final.stl / final.glb: one closed prism per triangle at the settled state, where the
    FOLD file's last frame puts its nodes (to the sheet's thickness), coloured by strain in
    the GLB (a sheet that must bend: the MMMV vertex, its strain unequal)."""
    import trimesh

    out = tmp_path / "v"
    args = ["--vertex", "90,90,90,90", "--assign", "MMMV", "--panels", "compliant"]
    assert main(["simulate", *args, *FAST, "--out", str(out)]) == 0
    s = _summary(capsys)
    assert {"stl", "glb"} <= set(s["files"])
    scene = trimesh.load(out / "final.glb")
    meshes = list(scene.geometry.values())
    assert len(meshes) == 4 and all(m.is_watertight for m in meshes)
    colours = {tuple(m.visual.vertex_colors[0]) for m in meshes}
    assert len(colours) > 1  # strain differs from panel to panel
    doc = json.loads((out / "fold.fold").read_text())
    nodes = np.array(doc["file_frames"][-1]["vertices_coords"])  # the file's units
    stl = (out / "final.stl").read_text()
    assert stl.count("endsolid t") == 4
    # The meshes are in the model's metres (the sheet scaled to its 0.1 m side, centred), as
    # the rigid jobs' are: the last frame's nodes taken there.
    from origami_sim.kinematics import compliant as bh
    from origami_sim.patterns.generators import single_vertex

    sheet = single_vertex([90, 90, 90, 90], "MMMV")
    X0 = bh.bar_and_hinge(sheet, bh.Compliance(thickness=0.002, side=0.1)).X0
    scale = np.ptp(sheet.vertices, axis=0).max() / np.ptp(X0, axis=0).max()
    centre = np.append(sheet.vertices.mean(axis=0), 0.0)
    nodes_m = (nodes - centre) / scale
    corners = np.concatenate([m.vertices for m in meshes])
    # Every prism corner lies within the thickness of a node of the last frame.
    d = np.linalg.norm(corners[:, None, :] - nodes_m[None, :, :], axis=2).min(axis=1)
    assert d.max() < 0.002


def test_the_square_twist_folds_in_mujoco_as_the_reference_does_until_it_snaps(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The square twist (not rigidly foldable, bistable: `--panels auto` says so and picks
    compliant panels) folds on its near-flat branch, its panels bending, and MuJoCo's settled
    sheet matches the quasi-static reference at every step to 95 % (measured 0.30°). Between
    95 % and 100 % the reference's symmetric state turns unstable and it snaps to an
    asymmetric one, which MuJoCo's sheet does not take (docs/library.md): the run fails, and
    its failure says where the snap is and what the error was before it."""
    from origami_sim.patterns.generators import square_twist

    f = tmp_path / "twist.fold"
    square_twist(30.0, 3.0).write(f)
    out = tmp_path / "r"
    args = ["simulate", "--fold", str(f), "--panels", "auto", "--fold-percent", "1",
            "--fold-steps", "20", "--no-video", "--json", "--out", str(out)]  # fmt: skip
    assert main(args) == 1
    s = _summary(capsys)
    assert s["rigidly_foldable"] is False and s["stop_reason"] == "target"
    (fail,) = s["failures"]
    assert "the reference snaps" in fail and "from fold percent 0.950 to 1.000" in fail, fail
    with (out / "angles.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    names = [c[: -len("_fold_measured_deg")] for c in rows[0] if c.endswith("_fold_measured_deg")]
    for r in rows[:-1]:  # up to 95 %
        err = max(
            max_angle_dist(
                math.radians(float(r[f"{n}_fold_measured_deg"])),
                math.radians(float(r[f"{n}_fold_reference_deg"])),
            )
            for n in names
        )
        assert math.degrees(err) < 0.5, (r["fold_percent"], err)
    assert 0.1 < s["fold_reached"] < 0.2  # stiff panels: it twists only as far as they bend


def test_a_reference_that_stops_short_leaves_the_check_incomplete_only_without_contact() -> None:
    """The reference has no contact, so the check is made wherever no contact acts: a
    reference that stops before a percent where panels touch leaves nothing unchecked (the
    flapping bird: its reference stops at 0.28, the run touches at 0.3), one that stops
    before a percent without contact makes the run fail "incomplete"."""
    from types import SimpleNamespace

    from origami_sim.app.compliant_job import _cross_check

    fold = np.radians([[10.0, -10.0], [20.0, -20.0], [30.0, -30.0]])
    ref = SimpleNamespace(percent=np.array([0.1, 0.2]), fold=fold[:2] + 1e-6)
    for contact, incomplete in (([0, 0, 9], False), ([0, 0, 0], True)):
        run = SimpleNamespace(percent=np.array([0.1, 0.2, 0.3]), fold=fold, stop_reason="contact",
                              contact=np.array(contact))  # fmt: skip
        _, err, worst, failures = _cross_check(run, ref)
        assert math.isclose(worst, 1e-6, rel_tol=1e-6) and np.isnan(err[2]).all()
        assert [f.startswith("cross-check incomplete") for f in failures] == (
            [True] if incomplete else []
        ), failures
        if incomplete:
            assert "reached 0.300 without contact" in failures[0]


def test_a_run_with_contact_at_every_percent_is_not_passed_unchecked() -> None:
    """Where panels touch at every settled percent (Origami Simulator's Huffman waterbomb in
    one fold step: contact at 100 %), nothing was compared with the reference, and the run
    says so ("cross-check incomplete") instead of passing with no error measured."""
    from types import SimpleNamespace

    from origami_sim.app.compliant_job import _cross_check

    fold = np.radians([[10.0, -10.0], [20.0, -20.0]])
    ref = SimpleNamespace(percent=np.array([0.5, 1.0]), fold=fold + 1e-6)
    for contact, unchecked in (([3, 3], True), ([0, 3], False)):
        run = SimpleNamespace(percent=np.array([0.5, 1.0]), fold=fold, stop_reason="contact",
                              contact=np.array(contact))  # fmt: skip
        _, _, worst, failures = _cross_check(run, ref)
        assert math.isnan(worst) == unchecked
        assert any("touch at every fold percent" in f for f in failures) == unchecked, failures


def test_an_error_at_a_percent_that_never_settled_is_named_so() -> None:
    """A sheet near a limit point barely stops moving (the slowest mode loses its
    stiffness): its last state is not an equilibrium, and a disagreement there is said to be
    at a percent MuJoCo had not settled at, with the error where it had."""
    from types import SimpleNamespace

    from origami_sim.app.compliant_job import _cross_check

    fold = np.radians([[10.0, -10.0], [20.0, -20.0]])
    ref = SimpleNamespace(percent=np.array([0.25, 0.375]), fold=fold + np.radians([[1e-4], [1.6]]))
    for settled, named in (([True, False], True), ([True, True], False)):
        run = SimpleNamespace(percent=np.array([0.25, 0.375]), fold=fold, stop_reason="unsettled",
                              contact=np.array([0, 0]), settled=np.array(settled))  # fmt: skip
        _, _, worst, failures = _cross_check(run, ref)
        assert math.degrees(worst) == pytest.approx(1.6)
        (fail,) = failures
        assert fail.startswith("cross-check failed: 1.6")
        assert ("at fold percent 0.375, where MuJoCo's sheet had not settled" in fail) == named
        assert ("where it settled, 1.00e-04°" in fail) == named, fail


def test_a_run_on_the_paths_twin_is_checked_against_the_twin(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Off the path but on an equilibrium as low as the path's (the other side of a fork of
    equal energy: Origami Simulator's hypar at 20 %, where MuJoCo's sheet was 18.9° from the
    path and 0.0001° from its mirror twin), a run is compared with that twin and the percent
    is listed; on a higher equilibrium it is compared with the path and fails."""
    from types import SimpleNamespace

    from origami_sim.app import compliant_job as cj
    from origami_sim.kinematics import compliant as bh
    from origami_sim.patterns.generators import hypar

    m = bh.bar_and_hinge(hypar(2))
    p = bh.FIRST_PERCENT
    with monkeypatch.context() as mp:
        mp.setattr(bh, "lowest_branch", lambda m, X, rest, tol=1e-7, **k: (X, 0, 0.0, None))
        high, _, _ = bh._first_state(m, p, 1e-7)
    low, _, _ = bh._first_state(m, p, 1e-7)

    def fold(X: np.ndarray) -> np.ndarray:
        return bh.hinge_angles(X, m.hinges)[m.creases][None]

    for run_X, path_X, twin in ((low, high, True), (high, low, False)):
        run = SimpleNamespace(
            percent=np.array([p]), fold=fold(run_X), nodes=run_X[None], contact=np.array([0]),
            settled=np.array([True]), stop_reason="target", stop_detail="",
        )  # fmt: skip
        ref = SimpleNamespace(percent=np.array([p]), fold=fold(path_X), X=path_X[None])
        ref_fold, err, worst, failures = cj._cross_check(run, ref)
        assert worst > math.radians(1.0) and failures  # off the path
        twins = cj._twin_percents(m, run, ref, ref_fold, err)
        assert twins == ([p] if twin else [])
        assert (np.nanmax(err) < math.radians(1e-4)) == twin
