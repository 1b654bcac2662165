"""The node model (Origami Simulator's formulation in MuJoCo: nodes as bodies, bars as tendon
springs, hinges from NumPy): its hinge forces are the gradient of the hinge energy, it
conserves energy undamped (springs read from the state being stepped, not the last one), and
its settled states are the quasi-static reference's, which is the same energy."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from origami_sim.angles import angle_dist
from origami_sim.kinematics import compliant as bh
from origami_sim.kinematics import compliant_faces as faces
from origami_sim.patterns.generators import miura, single_vertex
from origami_sim.sim import compliant as cs
from origami_sim.sim import compliant_nodes as cn

OS = bh.Compliance.origami_simulator()


def _state(nm: cn.NodeModel, scale: float, seed: int) -> mujoco.MjData:
    d = mujoco.MjData(nm.model)
    rng = np.random.default_rng(seed)
    d.qpos[:] = nm.seed() + scale * rng.standard_normal(nm.model.nq)
    mujoco.mj_forward(nm.model, d)
    return d


def test_hinge_forces_are_minus_the_gradient_of_the_hinge_energy() -> None:
    """At rest (no damping force), the applied forces are -∂U/∂q of the hinges' and the
    corner springs' energy by central differences on the free nodes' slide joints, at a
    random state."""
    m = bh.bar_and_hinge(miura(2, 2), OS)
    nm = cs.build_compliant(m, cs.NodePhysics(contact=False))
    nm.set_percent(0.4)
    d = _state(nm, 0.03, 2)
    d.qvel[:] = 0.0
    nm.apply_springs(d)
    no_bars = bh.BarHinge(**{**m.__dict__, "k_bar": 0.0 * m.k_bar})

    def energy(q: np.ndarray) -> float:
        d.qpos[:] = q
        return bh.energy(no_bars, nm.positions(d), nm.rest_angle)

    q0 = d.qpos.copy()
    h = 1e-6
    grad = np.array([(energy(q0 + h * e) - energy(q0 - h * e)) / (2 * h) for e in np.eye(len(q0))])
    d.qpos[:] = q0
    assert np.abs(d.qfrc_applied + grad).max() < 1e-6 * np.abs(grad).max()


def test_the_compiled_hinge_kernel_is_the_references_geometry() -> None:
    """apply_springs' and fold_rates' compiled pass (sim/hinge_kernel.py) gives, at a random
    moving state, the reference's fold angles and gradients (kinematics/compliant.py, NumPy):
    its rates Σ ∇θ·v and damped forces −(k·(θ − θ_rest) + c·θ̇)·∇θ, also for rest angles
    across the ±180° wrap from the fold angles (a plain difference there would be a 360°
    spring)."""
    m = bh.bar_and_hinge(miura(3, 2), OS)
    nm = cs.build_compliant(m, cs.NodePhysics(contact=False))
    d = _state(nm, 0.05, 3)
    d.qvel[:] = np.random.default_rng(4).standard_normal(nm.model.nv)
    X = nm.positions(d)
    th, G = bh.hinge_angles(X, m.hinges), bh.hinge_gradients(X, m.hinges)  # (H,), (H, 4, 3)
    V = np.zeros_like(X)
    V[nm.free] = d.qvel[nm.dof]
    want_rate = np.einsum("hkj,hkj->h", G, V[m.hinges])
    rest = th + np.random.default_rng(5).uniform(-0.3, 0.3, len(th))
    rest[:4] = np.where(th[:4] > 0, th[:4] - 2 * math.pi + 0.01, th[:4] + 2 * math.pi - 0.01)
    rest = (rest + math.pi) % (2 * math.pi) - math.pi  # every rest angle in [-π, π)
    nm.rest_angle = rest
    rate = nm.apply_springs(d)
    scale = np.abs(want_rate).max()
    assert np.abs(rate - want_rate).max() < 1e-12 * scale
    assert np.abs(nm.fold_rates(d) - want_rate).max() < 1e-12 * scale
    some = np.array([0, 3, 5])
    assert np.abs(nm.fold_rates(d, some) - want_rate[some]).max() < 1e-12 * scale
    dth = np.array([math.remainder(a - b, 2 * math.pi) for a, b in zip(th, rest, strict=True)])
    assert np.abs(dth[:4]).max() < 0.02  # the wrapped ones: 0.01 rad apart, not 2π
    tau = m.k_hinge * dth + nm.hinge_c * want_rate
    F = np.zeros_like(X)
    np.add.at(F, m.hinges.ravel(), (-tau[:, None, None] * G).reshape(-1, 3))
    # With Origami Simulator's settings the triangles' corner springs push too.
    assert m.k_face > 0
    corners = np.zeros_like(X)
    faces.face_gradient(X, m.tris, m.alpha0, m.k_face, corners)
    assert np.abs(corners).max() > 1e-3 * np.abs(F).max()
    F -= corners
    want = F[nm.free]
    got = d.qfrc_applied[nm.dof]
    assert np.abs(got - want).max() < 1e-12 * np.abs(want).max()


def test_undamped_energy_stays_where_it_was() -> None:
    """With every damping off, 2000 steps from a perturbed state keep the total energy within
    5 % (springs computed from the bodies' frames after mj_step, a step late, pumped it up
    18x)."""
    m = bh.bar_and_hinge(miura(3, 3), OS)
    nm = cs.build_compliant(m, cs.NodePhysics(contact=False, hinge_damping=0.0))
    nm.model.dof_damping[:] = 0.0
    nm.set_percent(0.1)
    d = _state(nm, 1e-3, 0)
    mass = np.repeat(cn.node_masses(m, nm.phys.density)[nm.free], 3)

    def total() -> float:
        kinetic = 0.5 * float(np.sum(mass * d.qvel[nm.dof.ravel()] ** 2))
        return bh.energy(m, nm.positions(d), nm.rest_angle) + kinetic

    e0 = total()
    for _ in range(2000):
        nm.apply_springs(d)
        mujoco.mj_step(nm.model, d)
    assert abs(total() / e0 - 1.0) < 0.05


@pytest.mark.parametrize(
    "sheet",
    [miura(3, 3), single_vertex([90, 90, 90, 90], "MMMV")],
    ids=["miura3x3", "vertex-MMMV"],
)
def test_settled_nodes_are_the_quasi_static_reference(sheet: object) -> None:
    """A Miura-ori (rigidly foldable) and a degree-4 vertex that must bend to fold, in Origami
    Simulator's units: at every fold percent each crease of the settled MuJoCo sheet is within
    0.01° of the reference of the same energy (measured: 9e-5° on the Miura-ori)."""
    m = bh.bar_and_hinge(sheet, OS)  # type: ignore[arg-type]
    ps = np.array([0.2, 0.4, 0.6])
    ref = bh.fold_static(m, ps)
    run = cs.fold_compliant(cs.build_compliant(m, cs.NodePhysics(contact=False)), ps)
    assert run.settled.all(), run.steps
    err = max(float(angle_dist(run.fold[k], ref.fold[k]).max()) for k in range(len(ps)))
    assert math.degrees(err) < 0.01, math.degrees(err)
    assert np.abs(run.fold[-1]).max() > math.radians(50), "the sheet did not fold"


def test_the_damping_follows_the_settled_states_slowest_rate() -> None:
    """After each fold-percent step the node model damps for the settled state's own
    slowest rate (never below the flat one's): a 6x6 Miura-ori in Origami Simulator's units
    stiffens as it folds (its rate 1.95x the flat one's at 60 %), so its later steps settle
    sooner (4,460 steps against 5,630, measured) to the same states (4e-4°, within the
    settle's tolerance) and to the reference; the nodes' damping is 2·m·ω_s at the rate it
    ends on; with ``retune`` off nothing moves; a second fold starts from the flat rate."""
    import dataclasses

    m = bh.bar_and_hinge(miura(6, 6), OS)
    ps = [0.2, 0.4, 0.6, 0.8]
    runs, models = {}, {}
    for on in (False, True):
        nm = cn.build_nodes(m, dataclasses.replace(cn.NodePhysics(), retune=on))
        runs[on], models[on] = cs.fold_compliant(nm, ps), nm
    fixed, tuned = models[False], models[True]
    assert fixed.slow_rate == fixed.flat_rate
    assert tuned.flat_rate == fixed.flat_rate and tuned.slow_rate > 1.2 * tuned.flat_rate
    mass = tuned.model.body_mass[tuned.node_body[tuned.free]]
    np.testing.assert_allclose(
        tuned.model.dof_damping[tuned.dof], 2.0 * mass[:, None] * tuned.slow_rate * np.ones(3)
    )
    assert runs[True].settled.all() and runs[False].settled.all()
    assert runs[True].steps.sum() < 0.9 * runs[False].steps.sum(), runs[True].steps
    assert math.degrees(float(angle_dist(runs[True].fold, runs[False].fold).max())) < 0.002
    ref = bh.fold_static(m, ps)
    assert math.degrees(float(angle_dist(runs[True].fold, ref.fold).max())) < 0.01
    # A second fold on the same model starts from flat again, with the flat state's
    # damping, not the rate the first one ended on: the same steps, the same states.
    again = cs.fold_compliant(tuned, ps)
    assert again.steps.tolist() == runs[True].steps.tolist()
    np.testing.assert_array_equal(again.fold, runs[True].fold)


def test_a_flat_folded_miura_stops_at_contact_in_the_job(tmp_path: object) -> None:
    """The job with ``formulation="nodes"``: a Miura-ori folded to 100 % checks against the
    reference where no contact acts and stops where its layers meet (flex self-collision)."""
    from pathlib import Path

    from origami_sim.app.compliant_job import CompliantJobOptions, run_compliant_job

    opt = CompliantJobOptions(
        sheet=miura(3, 3), steps=5, formulation="nodes", stiffness="origami-simulator",
        out=Path(str(tmp_path)) / "run", quiet=True, video=False,
    )  # fmt: skip
    code, s = run_compliant_job(opt)
    assert code == 0 and s["status"] == "passed", s["failures"]
    assert s["compliant_model"] == "nodes" and s["stiffness"] == "origami-simulator"
    assert s["max_fold_angle_error_deg"] < 0.01
    assert s["stop_reason"] == "contact" and s["fold_reached"] > 0.95
    assert (Path(s["files"]["stl"])).stat().st_size > 0
    # Origami Simulator's face strain beside its bar strain: a Miura-ori bends its panels a
    # little to fold, so its corners change a little.
    assert 0 < s["mean_face_strain"] <= s["max_face_strain"] < 0.1
    import json

    from origami_sim.kinematics.compliant_faces import vertex_face_strain

    frames = json.loads(Path(s["files"]["fold"]).read_text())["file_frames"]
    last = np.array(frames[-1]["origami_sim:vertices_faceStrain"])
    assert last.mean() == pytest.approx(s["mean_face_strain"], rel=1e-6)
    m = bh.bar_and_hinge(miura(3, 3), OS)
    flat = vertex_face_strain(m.X0, m.tris, m.alpha0, len(m.X0))
    assert len(last) == len(flat) and not flat.any()


def test_the_sheet_is_drawn_in_strain_colours() -> None:
    """colour_by: the flex is drawn through viridis by per-node values (texture coordinates
    set at run time), so the video shows strain: all nodes at 0 draw the sheet viridis' dark
    violet, all at the top its yellow; and model.xml (no texture in MJCF) still loads."""
    nm = cs.build_compliant(bh.bar_and_hinge(miura(2, 2), OS), cs.NodePhysics())
    d = _state(nm, 0.0, 0)
    r = mujoco.Renderer(nm.model, 120, 160)
    seg = mujoco.Renderer(nm.model, 120, 160)
    seg.enable_segmentation_rendering()
    seg.update_scene(d, camera="top")
    ids = seg.render()
    sheet = ids[..., 1] == int(mujoco.mjtObj.mjOBJ_FLEX)
    assert sheet.mean() > 0.1, "the top camera does not see the sheet"
    means = []
    for value in (0.0, 1.0):
        nm.colour_by(np.full(len(nm.bh.X0), value), 1.0)
        r.update_scene(d, camera="top")
        means.append(r.render()[sheet].astype(float).mean(axis=0))
    low, high = means
    assert low[2] > low[1] and low[2] > low[0]  # violet: blue above green and red
    assert high[0] > high[2] + 60 and high[1] > high[2] + 60  # yellow
    mujoco.MjModel.from_xml_string(nm.xml)
    r.close()
    seg.close()


def test_a_sheet_that_overflows_mujocos_memory_is_diverged_not_a_traceback() -> None:
    """MuJoCo's arena overflowing (a crumpled sheet's thousands of contacts) ends the fold as
    "diverged" with a one-line reason naming the contacts, the fold percent and the fastest
    DOF's speed, after the percents that settled."""
    import dataclasses

    nm = cn.build_nodes(bh.bar_and_hinge(miura(3, 3), OS))
    small = mujoco.MjModel.from_xml_string(
        nm.xml.replace("<option", '<size memory="30K"/><option', 1)
    )
    small.opt.timestep = nm.model.opt.timestep
    small.dof_damping[:] = nm.model.dof_damping
    small.flex_solref[:] = nm.model.flex_solref
    run = cs.fold_compliant(dataclasses.replace(nm, model=small), [0.5, 1.0])
    assert run.stop_reason == "diverged"
    assert "MuJoCo error with" in run.stop_detail and "out of memory" in run.stop_detail
    assert "\n" not in run.stop_detail and run.percent.tolist() == [0.5]
    # where: on the ramp from 0.5 to 1.0, and how fast the sheet moved (a snap, a crumple)
    at = float(run.stop_detail.split("at fold percent ")[1].split()[0])
    assert 0.5 < at <= 1.0 and "fastest DOF" in run.stop_detail


def test_origami_simulators_settings_give_its_equal_node_masses() -> None:
    """With Origami Simulator's stiffness the nodes weigh alike, as in Origami Simulator (the
    lumped sheet's mass shared evenly); with the sheet's own stiffness they are lumped. Equal
    masses narrow the span of rates the step has to cross (on a waterbomb tessellation, whose
    triangles differ in size)."""
    from origami_sim.patterns.generators import waterbomb

    sheet = waterbomb(2, 2)
    os_units = bh.bar_and_hinge(sheet, OS)
    lumped = cn.lumped_mass(os_units, 800.0)
    equal = cn.node_masses(os_units, 800.0)
    assert np.ptp(equal) == 0 and equal.sum() == pytest.approx(lumped.sum()) and np.ptp(lumped) > 0
    nm = cn.build_nodes(os_units)
    assert np.allclose(nm.model.body_mass[nm.node_body], equal)
    fast_l, slow_l = cn.rates(os_units, lumped)
    fast_e, slow_e = cn.rates(os_units, equal)
    assert fast_e / slow_e < fast_l / slow_l
    si = bh.bar_and_hinge(sheet, bh.Compliance())
    assert np.array_equal(cn.node_masses(si, 800.0), cn.lumped_mass(si, 800.0))


def test_folded_slowly_the_sheet_keeps_to_the_quasi_static_path() -> None:
    """Origami Simulator's triangulated hypar (4 rings, its units, its face stiffness) has
    wells side by side at 10 %: folded in 5 % steps with the rest angles ramped over 3
    slow time constants (the default), MuJoCo's sheet overshoots at 10 % into a lower well
    (23° from the quasi-static path; a minimum of the same energy no higher than the path's,
    which the job accepts as its twin), and ramped over 10 it stays on the path (measured:
    0.0005°)."""
    import dataclasses

    from origami_sim.patterns.generators import hypar

    m = bh.bar_and_hinge(hypar(4, triangulated=True), OS)
    ps = np.array([0.05, 0.1, 0.15])
    ref = bh.fold_static(m, ps)
    runs = {}
    for ramp in (3.0, 10.0):
        phys = dataclasses.replace(cs.NodePhysics(contact=False), ramp_constants=ramp)
        runs[ramp] = cs.fold_compliant(cs.build_compliant(m, phys), ps)
        assert runs[ramp].settled.all()
    slow = math.degrees(float(angle_dist(runs[10.0].fold, ref.fold).max()))
    assert slow < 0.01, slow
    fast = runs[3.0]
    assert math.degrees(float(angle_dist(fast.fold[1], ref.fold[1]).max())) > 10.0
    rest = m.rest(0.1)
    twin = bh.twin_equilibrium(m, fast.nodes[1], ref.X[1], rest)
    assert twin is not None and bh.energy(m, twin, rest) < bh.energy(m, ref.X[1], rest)
