"""Any crease pattern in MuJoCo: model contract, MuJoCo against the path follower, the CLI's
outputs read back by our reader and by the FOLD reference library."""

from __future__ import annotations

import csv
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest
from conftest import fold_library_frames

from origami_sim.angles import max_angle_dist
from origami_sim.kinematics import rigid
from origami_sim.kinematics.folding import SheetMechanism
from origami_sim.model.description import from_sheet
from origami_sim.model.mjcf import Physical, compile_model
from origami_sim.patterns import names
from origami_sim.patterns.generators import miura, single_vertex
from origami_sim.patterns.sheet import read_fold
from origami_sim.sim.sheet import simulate_sheet

ROOT = Path(__file__).resolve().parents[1]
#: The issue's target for MuJoCo against the path follower [deg] (the CI floor is 0.1°).
TARGET_DEG = 0.01


@pytest.fixture(scope="module")
def miura_run() -> object:
    phys = Physical()
    mech = SheetMechanism.build(miura(3, 3), fold_limit=phys.fold_limit)
    return simulate_sheet(mech, phys=phys)


def test_miura_in_mujoco_matches_the_path_follower(miura_run: object) -> None:
    res = miura_run
    assert res.stop_reason == "crease_limit"  # type: ignore[attr-defined]
    # Every crease, tree hinges and loop creases alike, over the whole motion to the limit.
    assert res.max_fold_angle_error < math.radians(TARGET_DEG)  # type: ignore[attr-defined]
    assert res.loop_gap.max() < 1e-5  # type: ignore[attr-defined]
    assert np.abs(res.fold[-1]).max() > math.radians(168.0)  # type: ignore[attr-defined]
    s = res.summary()  # type: ignore[attr-defined]
    for key in ("stop_reason", "max_fold_angle_error_deg", "max_loop_gap", "steps", "wall_s"):
        assert key in s


def test_multi_dof_vertex_in_mujoco_matches_the_path_follower() -> None:
    """A degree-5 vertex (2 DOF) driven by two servos along its default drive."""
    phys = Physical()
    mech = SheetMechanism.build(single_vertex([60, 70, 80, 70, 80]), fold_limit=phys.fold_limit)
    assert mech.dof()["folded"] == 2 and len(mech.drive.creases) == 2
    res = simulate_sheet(mech, phys=phys, t_end=0.6)
    assert res.stop_reason == "target"
    assert res.max_fold_angle_error < math.radians(TARGET_DEG)
    assert res.loop_gap.max() < 1e-5
    # It got there: both driving creases at their targets.
    D = mech.drive.creases
    assert max_angle_dist(res.fold[-1][D], 0.6 * mech.drive.targets) < math.radians(0.1)


def _lattice_fold_file(n: int, pattern: int, path: Path) -> Path:
    """The n² lattice written as FOLD with its base plates (origami_sim:base_faces), from 58°
    to 1° past its range end."""
    from origami_sim.kinematics.lattice.interference import folding_range
    from origami_sim.outputs.export import lattice_fold_document, write_fold

    end = folding_range(n, pattern).end
    thetas = np.linspace(math.radians(58.0), end + math.radians(1.0), 4)
    write_fold(path, lattice_fold_document(n, pattern, thetas))
    return path


@pytest.mark.parametrize("pivots", [True, False], ids=["pivots", "carriers"])
@pytest.mark.parametrize(("n", "pattern"), [(4, 2), (6, 7)])
def test_base_plates_are_held_in_their_plane_in_mujoco(
    n: int, pattern: int, pivots: bool, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A file's base plates (the lattice's bottom row) slide and turn in the base plane in
    MuJoCo as in the kinematics: the model's loops and supports leave exactly the sheet's
    DOF (without supports they left the flat state's 3(n - 1) more: the sheet sagged off
    its branch within 60 steps), and the model follows the branch. Base plates that share
    a vertex hang from each other by in-plane hinges (the lattice's pivots); where none do,
    each rides a carrier (both routes here: the pivots switched off for the second)."""
    from origami_sim.model.mjcf import sheet as sheet_builder
    from origami_sim.model.mjcf.queries import _null_space

    if not pivots:
        monkeypatch.setattr(sheet_builder, "sheet_pivots", lambda desc: [])
    sheet = read_fold(_lattice_fold_file(n, pattern, tmp_path / "lattice.fold"))
    assert len(sheet.base_faces) == n
    phys = Physical(gravity=False)
    mech = SheetMechanism.build(sheet, fold_limit=phys.fold_limit)
    desc = from_sheet(mech)
    _, model, layout = compile_model(desc, phys)
    # The held plate is one of the base plates; the rest hang on pivots, else on carriers.
    assert len(layout.pivots if pivots else layout.carriers) == n - 1
    assert not (layout.carriers if pivots else layout.pivots)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(names.HOME_KEY).id)
    _, N = _null_space(model, data.qpos.copy())
    assert N.shape[1] == mech.dof()["folded"] == n - 1
    mujoco.mj_forward(model, data)
    assert np.abs(data.efc_pos[: data.ne]).max() < 1e-9  # home closes every weld and loop
    res = simulate_sheet(mech, phys=phys, t_end=0.3)
    assert res.stop_reason == "target"
    assert res.max_fold_angle_error < math.radians(TARGET_DEG)


def test_unstable_gravity_hold_of_a_multi_drive_sheet_is_found_and_named(tmp_path: Path) -> None:
    """The n = 10 lattice read back from FOLD, under gravity: its home (2° folded) is an
    unstable equilibrium of the nine crease servos (the unstable motion need not be the
    ramp's). The hold's Jacobian says so (largest eigenvalue of -∂h/∂q above 1), a 1 s hold
    at home falls back towards flat, and its stop says why and what to change; without
    gravity the same hold stays. (The n = 5 lattice's hold was unstable too, 2.65, until
    the servos counted the hinges' damping they move: now 0.63, and it folds.)"""
    sheet = read_fold(_lattice_fold_file(10, 3, tmp_path / "lattice.fold"))
    phys = Physical()
    mech = SheetMechanism.build(sheet, fold_limit=phys.fold_limit)
    home_t = from_sheet(mech).home_t
    res = simulate_sheet(mech, phys=phys, t_end=home_t, settle=1.0)  # hold at home for 1 s
    assert res.gravity_stiffness > 1.0
    assert res.stop_reason in ("left_branch", "lock")
    assert "fell back towards flat" in res.stop_detail
    assert "--no-gravity" in res.stop_detail
    assert res.summary()["gravity_to_servo_stiffness"] == res.gravity_stiffness
    calm = simulate_sheet(mech, phys=Physical(gravity=False), t_end=home_t, settle=1.0)
    assert calm.stop_reason == "target"
    assert calm.max_fold_angle_error < math.radians(TARGET_DEG)
    assert math.isnan(calm.gravity_stiffness)
    # A sheet that holds (the 3 x 3 Miura-ori): below 1.
    miura_mech = SheetMechanism.build(miura(3, 3), fold_limit=phys.fold_limit)
    desc = from_sheet(miura_mech)
    _, model, layout = compile_model(desc, phys)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(names.HOME_KEY).id)
    from origami_sim.sim.sheet import sheet_gravity_stiffness

    adr = [model.jnt_qposadr[model.actuator(a).trnid[0]] for a in layout.actuators]
    start = data.qpos[adr].copy()
    assert sheet_gravity_stiffness(model, layout, desc, start, data.ctrl - start) < 1.0


def test_sheet_model_holds_home_under_gravity_for_10_s() -> None:
    mech = SheetMechanism.build(miura(2, 3, angle=50.0))
    desc = from_sheet(mech)
    _, model, layout = compile_model(desc)
    assert model.nu == 1 and model.neq == 2 * len(layout.loop_creases)
    for b in layout.bodies:
        model.body(b)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(names.HOME_KEY).id)
    q0 = data.qpos.copy()
    mujoco.mj_step(model, data, nstep=round(10.0 / model.opt.timestep))  # 10 s at home ctrl
    assert np.abs(data.qpos - q0).max() < math.radians(0.05)
    assert all(w.number == 0 for w in data.warning)


def test_non_convex_plates_get_convex_pieces(tmp_path: Path) -> None:
    """A plate made of an L-shaped face and a square (joined by F edges) beside a straight
    crease whose middle vertex is a straight corner of the other plate: collision geometry in
    convex pieces, and MuJoCo folds it as the kinematics does."""
    V = [(0, 0), (2, 0), (3, 0), (3, 2), (2, 2), (0, 2), (1, 1), (2, 1), (1, 2)]
    E = [(0, 1), (1, 2), (2, 3), (3, 4), (4, 8), (8, 5), (5, 0)]  # boundary
    E += [(1, 7), (7, 4), (7, 6), (6, 8)]  # crease x = 2 (two edges), F edges of the plate
    doc = {
        "file_spec": 1.1,
        "vertices_coords": [list(map(float, v)) for v in V],
        "edges_vertices": [list(e) for e in E],
        "edges_assignment": ["B"] * 7 + ["V", "V", "F", "F"],
        "faces_vertices": [[0, 1, 7, 6, 8, 5], [6, 7, 4, 8], [1, 2, 3, 4, 7]],
    }
    f = tmp_path / "l.fold"
    f.write_text(json.dumps(doc))
    phys = Physical()
    mech = SheetMechanism.build(read_fold(f), fold_limit=phys.fold_limit)
    assert mech.rigid.n_plates == 2 and mech.dof() == {"flat": 1, "folded": 1}
    desc = from_sheet(mech)
    _, model, _ = compile_model(desc, phys)
    held = model.body(names.body("p0")).id
    other = model.body(names.body("p1")).id
    n_geoms = [int((model.geom_bodyid == b).sum()) for b in (held, other)]
    # L face: 4 ear triangles; square and the right face (straight corner merged): 1 each;
    # three geoms (collision, front, back) per piece.
    assert sorted(n_geoms) == [3, 15]
    res = simulate_sheet(mech, phys=phys, t_end=0.5)
    assert res.stop_reason == "target"
    assert res.max_fold_angle_error < math.radians(TARGET_DEG)


def _run_cli(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "origami_sim", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        env={**os.environ, "MUJOCO_GL": "egl"},
        timeout=600,
    )


@pytest.fixture(scope="module")
def miura_cli_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    tmp = tmp_path_factory.mktemp("sheet")
    pat = tmp / "m.fold"
    miura(2, 2, angle=55.0).write(pat)
    out = tmp / "run"
    p = _run_cli("simulate", "--fold", str(pat), "--no-video", "--json", "--out", str(out), cwd=tmp)
    assert p.returncode == 0, p.stderr
    summary = json.loads(p.stdout)
    assert summary["status"] == "passed"
    return out


def test_simulate_fold_writes_the_lattice_outputs(miura_cli_run: Path) -> None:
    out = miura_cli_run
    s = json.loads((out / "summary.json").read_text())
    for key in ("stop_reason", "max_fold_angle_error_deg", "max_loop_gap", "steps", "wall_s"):
        assert key in s
    assert s["max_fold_angle_error_deg"] < TARGET_DEG
    with (out / "angles.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    mech = SheetMechanism.build(read_fold(out / "fold.fold"))
    for c in mech.names:
        assert f"{c}_fold_measured_deg" in rows[0] and f"{c}_fold_reference_deg" in rows[0]
    for f in ("model.xml", "fold_angles.png", "final.stl", "final.glb"):
        assert (out / f).stat().st_size > 0


def test_fold_export_round_trips_to_the_same_mechanism(miura_cli_run: Path, tmp_path: Path) -> None:
    pat = miura(2, 2, angle=55.0)
    back = read_fold(miura_cli_run / "fold.fold")
    assert back.assignment == pat.assignment and back.edge_names == pat.edge_names
    np.testing.assert_allclose(back.vertices, pat.vertices, atol=1e-12)
    a, b = SheetMechanism.build(pat), SheetMechanism.build(back)
    assert a.dof() == b.dof()
    np.testing.assert_allclose(a.at(0.5), b.at(0.5), atol=1e-9)
    # Every folded frame read with FOLD inheritance by the reference library.
    js = fold_library_frames(miura_cli_run / "fold.fold")
    assert js["frames"] > 10 and js["checked"] > 0
    assert js["max_error_deg"] < 1e-4  # 1e-9 rounding of the coordinates


def test_analyze_fold_json(tmp_path: Path) -> None:
    pat = tmp_path / "m.fold"
    miura(3, 3).write(pat)
    p = _run_cli("analyze", "--fold", str(pat), "--json", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    r = json.loads(p.stdout)
    assert r["plates"] == 9 and r["creases"] == 12
    assert r["dof"] == {"flat": 4, "folded": 1}
    assert r["rigidly_foldable"] is True
    assert r["range"]["end_reason"] == "crease_limit" and 0.9 < r["range"]["end_fold"] < 1
    bad = _run_cli(
        "analyze", "--vertex", "80,100,100,80", "--assign", "MMMM", "--json", cwd=tmp_path
    )
    assert bad.returncode == 0
    rb = json.loads(bad.stdout)
    assert rb["rigidly_foldable"] is False and rb["dof"]["folded"] is None
    assert rb["range"] == {"end_reason": None, "end_fold": None}


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("--miura", "2x2", "--drive-crease", "e2=90,e3=20"), "give 1 driving crease"),
        (("--miura", "2x2", "--drive-crease", "nope=30"), "no crease 'nope'"),
        (("--miura", "2x2", "--drive-crease", "e2"), "NAME=DEG"),
        (("--miura", "2by2"), "COLSxROWS"),
        (("--vertex", "80,100,100,80", "--assign", "MMVV"), "not rigidly foldable"),
        (("--miura", "2x2", "--pattern", "1"), "the lattice's"),
    ],
)
def test_simulate_pattern_errors_are_one_line(
    args: tuple[str, ...], message: str, tmp_path: Path
) -> None:
    out = tmp_path / "run"
    p = _run_cli("simulate", *args, "--no-video", "--out", str(out), cwd=tmp_path)
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], p.stderr
    assert not out.exists()
    assert rigid is not None


def test_mujoco_follows_a_curved_drive_through_its_waypoints(tmp_path: Path) -> None:
    """n = 6 pattern 4 read back from FOLD: no straight drive from flat reaches the file's
    state with every sign, so the drive runs through waypoints (rigid.curve_drive). The
    servo targets follow the polyline (not the chord from home to the goal), and MuJoCo
    stays on the branch past several corners to the goal."""
    sheet = read_fold(_lattice_fold_file(6, 4, tmp_path / "lattice.fold"))
    phys = Physical(gravity=False)
    mech = SheetMechanism.build(sheet, fold_limit=phys.fold_limit)
    drive = mech.drive
    assert drive.via_t is not None
    t_end = 0.3
    corners = drive.corners(from_sheet(mech).home_t, t_end)
    assert len(corners) >= 3
    # Each sample's control was set for the step before it, at time - timestep.
    ctrls: list[tuple[float, np.ndarray]] = []
    res = simulate_sheet(
        mech,
        phys=phys,
        t_end=t_end,
        on_sample=lambda m, d: ctrls.append((d.time - m.opt.timestep, d.ctrl.copy())),
    )
    assert res.stop_reason == "target"
    assert res.max_fold_angle_error < math.radians(TARGET_DEG)
    D = drive.creases
    assert max_angle_dist(res.fold[-1][D], drive.at(t_end)) < math.radians(0.1)
    # The commanded targets at every sample are the polyline's at the commanded parameter
    # (no gravity: no holding offset). The chord would miss the corners by up to 0.37°.
    t_home = res.fold_param[0]
    frac = (res.fold_param - t_home) / (t_end - t_home)
    k = int(np.searchsorted(frac, 0.5))
    ramp = res.time[k] / frac[k]  # the parameter runs linearly in time over the ramp
    for when, ctrl in ctrls[1 : len(res.fold_param)]:
        t = t_home + (t_end - t_home) * min(when / ramp, 1.0)
        assert np.abs(ctrl - drive.at(t)).max() < 1e-6
    home, goal = drive.at(t_home), drive.at(t_end)
    off = []
    for tc in corners:
        w = drive.at(float(tc))
        u = float((w - home) @ (goal - home) / ((goal - home) @ (goal - home)))
        off.append(np.abs(home + u * (goal - home) - w).max())
    assert max(off) > math.radians(0.2)


def test_servos_count_the_hinge_damping_they_move(tmp_path: Path) -> None:
    """Each crease servo moves the other hinges through the loops, and their damping is the
    servo's too: the model's servo damping plus the hinges' it moves is critical for the
    servo's stiffness and the inertia it sees. Before, the hinges alone were 2.5-7x critical
    on the n = 6 lattice's export and the servos crept: a fold to t = 0.2 stopped 0.44° short
    of its target after a second of settling ("lock"); now it reaches it."""
    from origami_sim.model.mjcf import (
        SERVO_STEP_CAP,
        actuated_joint,
        constrained_damping,
        constrained_inertia,
        sheet_basis,
        sheet_qpos,
    )

    sheet = read_fold(_lattice_fold_file(6, 13, tmp_path / "lattice.fold"))
    phys = Physical(gravity=False)
    mech = SheetMechanism.build(sheet, fold_limit=phys.fold_limit)
    desc = from_sheet(mech)
    _, model, layout = compile_model(desc, phys)
    q = sheet_qpos(model, layout, desc.home_fold, mech.rigid)
    basis = sheet_basis(model, layout, desc, desc.home_fold)
    joints = [actuated_joint(model, a) for a in layout.actuators]
    inertia = constrained_inertia(model, q, joints, basis)
    hinges = constrained_damping(model, q, joints, basis)
    res = phys.resolve(rigid.rigid_sheet(sheet).n_plates)
    w = 2 * math.pi * res.servo_hz
    overdamped = 0
    for k, a in enumerate(layout.actuators):
        kp = float(model.actuator(a).gainprm[0])
        kv = -float(model.actuator(a).biasprm[2])
        kp_max = SERVO_STEP_CAP / float(model.actuator(a).acc0[0]) / res.dt**2
        I = min(inertia[k], kp_max / w**2)  # noqa: E741 - the inertia the gains are set for
        critical = 2 * res.servo_damping * math.sqrt(kp * I)
        overdamped += hinges[k] > 2 * res.servo_damping * w * I
        if kp < kp_max * (1 - 1e-9):
            assert kv + hinges[k] == pytest.approx(critical, rel=1e-6)
        else:  # stiffened to the step's cap: as near critical as the step allows
            assert kv + hinges[k] >= critical * (1 - 1e-6)
    assert overdamped >= 1  # the case the rule is for
    run = simulate_sheet(mech, phys=phys, t_end=0.2)
    assert run.stop_reason == "target"
    assert run.max_fold_angle_error < math.radians(TARGET_DEG)


def test_the_default_end_stops_short_of_a_lock_near_home() -> None:
    """The run stops 0.2° of drive before a lock, or a quarter of the way from home where the
    lock is nearer (the n = 20 lattice locks 0.14° of θ from its home: the margin alone put
    the target behind home, and the run was refused). A target up to the drive's own t = 1 is
    taken: past a lock the drive stalls there (the lattice's lock test)."""
    from types import SimpleNamespace
    from typing import Any

    from origami_sim.errors import OrigamiError
    from origami_sim.sim.sheet import LOCK_STOP_MARGIN, _fold_end

    speed = math.radians(60.0)  # the lattice's pivots: 60° of closing per unit of t

    def mech(end_t: float) -> Any:
        path = SimpleNamespace(end_t=end_t, end_reason="lock")
        return SimpleNamespace(path=path, drive=SimpleNamespace(speed=speed))

    assert _fold_end(mech(0.5), 0.03, None) == pytest.approx(0.5 - LOCK_STOP_MARGIN / speed)
    near = mech(0.0031)
    assert _fold_end(near, 0.0008, None) == pytest.approx(0.0031 - 0.25 * (0.0031 - 0.0008))
    assert _fold_end(near, 0.0008, 1.0) == 1.0
    with pytest.raises(OrigamiError, match="fold parameter to reach must be in"):
        _fold_end(near, 0.0008, 1.01)
