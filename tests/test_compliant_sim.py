"""Panels that bend in MuJoCo, checked against the quasi-static reference of the same energy:
the loop springs' forces against finite differences of their energy, every crease of a
settled sheet against the reference at the same fold percent, and where the two models part
(a pattern that must stretch to fold)."""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np
import pytest

from origami_sim.angles import angle_dist, max_angle_dist
from origami_sim.kinematics import compliant as bh
from origami_sim.patterns.generators import hypar, miura, single_vertex
from origami_sim.sim import compliant as cs

NO_CONTACT = cs.CompliantPhysics(contact=False)


def test_loop_springs_are_the_gradient_of_their_energy() -> None:
    """The torques applied on equality-closed hinges are -∂U/∂q of ½k(θ - θ_rest)² summed
    over those hinges, at a random state (central differences on the joint angles)."""
    m = bh.bar_and_hinge(miura(3, 2))
    cm = cs.build_compliant(m, NO_CONTACT)
    assert len(cm.loop_hinge) > 0
    rng = np.random.default_rng(3)
    d = mujoco.MjData(cm.model)
    d.qpos[:] = cs.seed_qpos(cm) + 0.05 * rng.standard_normal(cm.model.nq)
    cm.set_percent(0.3)
    mujoco.mj_forward(cm.model, d)
    cm.apply_loop_springs(d)
    # The applied body torques as joint forces (what mj_step does with xfrc_applied).
    qfrc = np.zeros(cm.model.nv)
    for b in range(cm.model.nbody):
        if np.any(d.xfrc_applied[b]):
            mujoco.mj_applyFT(
                cm.model, d, d.xfrc_applied[b, :3], d.xfrc_applied[b, 3:], d.xipos[b], b, qfrc
            )

    def energy(q: np.ndarray) -> float:
        dd = mujoco.MjData(cm.model)
        dd.qpos[:] = q
        mujoco.mj_kinematics(cm.model, dd)
        th = cm.fold_angles(dd)[cm.loop_hinge]
        return float(0.5 * np.sum(m.k_hinge[cm.loop_hinge] * (th - cm.loop_rest) ** 2))

    h = 1e-6
    grad = np.array([
        (energy(d.qpos + h * e) - energy(d.qpos - h * e)) / (2 * h)
        for e in np.eye(cm.model.nq)
    ])  # fmt: skip
    # The loops are open at a random state, so the equality-closed hinge's angle depends a
    # little on which triangle's frame reads it: agreement to that level.
    assert np.abs(qfrc + grad).max() < 0.02 * np.abs(grad).max()


@pytest.mark.parametrize(
    "sheet",
    [miura(3, 3), single_vertex([90, 90, 90, 90], "MMMV")],
    ids=["miura3x3", "vertex-MMMV"],
)
def test_settled_sheet_matches_the_quasi_static_reference(sheet: object) -> None:
    """A Miura-ori (rigidly foldable; four loops) and a degree-4 vertex that is not rigidly
    foldable with its assignment: at every fold percent the settled MuJoCo sheet's creases are
    within 0.1° of the reference's (measured: 0.007° at most)."""
    m = bh.bar_and_hinge(sheet)  # type: ignore[arg-type]
    ps = np.array([0.025, 0.2, 0.4, 0.6])
    ref = bh.fold_static(m, ps)
    run = cs.fold_compliant(cs.build_compliant(m, NO_CONTACT), ps, max_time=2.0)
    assert run.settled.all(), run.steps
    err = np.array([angle_dist(run.fold[k], ref.fold[k]).max() for k in range(len(ps))])
    assert math.degrees(err.max()) < 0.1, np.degrees(err)
    assert np.abs(run.fold[-1]).max() > math.radians(50), "the sheet did not fold"
    assert run.strain_max.max() < 1e-6 and (run.contact == 0).all()


def test_a_pattern_that_must_stretch_parts_from_the_reference() -> None:
    """The hypar folds only by stretching its panels. MuJoCo's panels are rigid and its loops
    close softly (connects): its in-plane compliance is the equalities', not the sheet's, so
    it strains more (1.6e-5 against 4e-6 for the reference with inextensible bars) and the
    fold angles differ by up to 0.7° here: the same branch and signs, not the same state.
    What this test pins is that limit as it stands, so that a change of it shows."""
    m = bh.bar_and_hinge(hypar(3))
    ps = np.array([0.025, 0.2, 0.4])
    ref = bh.fold_static(bh.inextensible(m), ps)
    run = cs.fold_compliant(cs.build_compliant(m, NO_CONTACT), ps, max_time=2.0)
    assert run.settled.all()
    big = np.abs(ref.fold[-1]) > math.radians(1)
    assert (np.sign(run.fold[-1][big]) == np.sign(ref.fold[-1][big])).all()
    err = max(float(angle_dist(run.fold[k], ref.fold[k]).max()) for k in range(len(ps)))
    assert math.radians(0.1) < err < math.radians(1.0)
    assert run.strain_max[-1] > 2 * ref.strain_max[-1]


def test_stacking_layers_stop_where_they_meet(tmp_path: object) -> None:
    """The simple vertex (square, one M line across, its perpendicular half M, half V: Origami
    Simulator's first demo) folds its M line, then snaps its other line flat: the quadrants
    stack. With 2 mm panels the fold stops at the first contact between panels that share no
    vertex, the layers touching, not passed through (penetration under 10 % of a thickness)."""
    from origami_sim.patterns.svg import read_svg

    path = tmp_path / "vertex.svg"  # type: ignore[operator]
    path.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100">'
        '<rect width="100" height="100" stroke="black" fill="none"/>'
        '<path d="M0 50H100 M50 0V50" stroke="red"/><path d="M50 50V100" stroke="blue"/></svg>'
    )
    t = 2e-3
    m = bh.bar_and_hinge(read_svg(path), bh.Compliance(thickness=t))
    cm = cs.build_compliant(m, cs.CompliantPhysics(density=700.0))
    run = cs.fold_compliant(cm, np.linspace(0.05, 1.0, 20), stop_at_contact=True)
    assert run.stop_reason == "contact" and run.percent[-1] < 1.0, run.stop_detail
    d = mujoco.MjData(cm.model)
    d.qpos[:] = run.qpos[-1]
    mujoco.mj_forward(cm.model, d)
    dist = np.array([c.dist for c in d.contact[: d.ncon]])
    assert d.ncon > 0 and dist.min() > -0.1 * t, dist
    assert np.abs(run.fold[-1]).max() > math.radians(150)  # stacked: folded nearly flat


def test_facet_armature_keeps_the_equilibria_and_shortens_the_settle() -> None:
    """Armature on the joints stiffer than the fastest crease (the facet hinges), from the
    second fold-percent step on: the same settled sheet (armature is inertia, not weight),
    in fewer steps (a larger step; measured 0.53x the steps here, 0.1x on Origami
    Simulator's Miura-ori). The first step, a jump out of the nudged flat state, is the same."""
    m = bh.bar_and_hinge(miura(3, 3))
    ps = [0.025, 0.2, 0.4, 0.6]
    quick = cs.build_compliant(m, NO_CONTACT)
    plain = cs.build_compliant(m, dataclasses.replace(NO_CONTACT, facet_armature=False))
    a, b = cs.fold_compliant(quick, ps), cs.fold_compliant(plain, ps)
    assert quick.model.opt.timestep > plain.model.opt.timestep  # switched after the first
    assert float(np.abs(quick.model.dof_armature).max()) > 0.0
    assert max(float(max_angle_dist(x, y)) for x, y in zip(a.fold, b.fold, strict=True)) < (
        math.radians(0.001)
    )
    assert a.steps[0] == b.steps[0] and a.steps[1:].sum() < 0.7 * b.steps[1:].sum()
