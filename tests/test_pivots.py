"""Pivots in the generic kinematics and model: base plates that turn about a shared vertex,
their gaps as a drive (the n² lattice's θ, coupled or free), the Jacobian the follower uses,
and the MuJoCo pivot joints whose coordinate is the gap's closing."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from origami_sim.errors import OrigamiError
from origami_sim.kinematics import rigid
from origami_sim.kinematics.lattice.reference import ClosedFormReference
from origami_sim.kinematics.mechanism import mechanism_of
from origami_sim.patterns.generators import miura
from origami_sim.patterns.trilattice import lattice, lattice_sheet


@pytest.mark.parametrize(("n", "pattern"), [(2, 1), (3, 0), (4, 2), (6, 7)])
def test_the_pivots_are_the_lattices_and_their_gaps_its_closed_forms(n: int, pattern: int) -> None:
    """Found from the base plane alone, the sheet's pivots are the lattice's own drives
    (apex and the two facing edges), 60° at flat; at a folded state their gaps are the ones
    the closed-form reference reads, and the analytic Jacobian matches central differences."""
    mech = mechanism_of(lattice_sheet(n, pattern))
    rs = mech.rigid
    piv = rigid.sheet_pivots(rs)
    lat = lattice(n)
    assert np.c_[piv.apex, piv.a, piv.b].tolist() == [[d.apex, d.a, d.b] for d in lat.drives()]
    assert np.allclose(piv.flat, math.pi / 3, atol=1e-12)
    rho = mech.path.fold[len(mech.path.t) // 2]
    d, J = rigid.gap_jacobian(rs, rho, piv)
    assert np.allclose(piv.flat - d, ClosedFormReference(rs).gaps(rho), atol=1e-12)
    h = 1e-6
    for c in range(rs.n_creases):
        e = np.zeros(rs.n_creases)
        e[c] = h
        fd = (rigid.gap_closing(rs, rho + e, piv) - rigid.gap_closing(rs, rho - e, piv)) / (2 * h)
        assert np.abs(J[:, c] - fd).max() < 1e-8


def test_a_free_pivot_drive_follows_the_closed_form_at_unequal_gaps() -> None:
    """The lattice's free drive, gaps closing in the ratio 1 : 0.8 : 0.9 (n = 4): the generic
    follower's states are the closed form's at their own (unequal) gaps."""
    mech = mechanism_of(lattice_sheet(4, 2))
    rs = mech.rigid
    drive = rigid.pivot_drive(rs, np.radians([60.0, 48.0, 54.0]))
    assert not drive.coupled and drive.n_controls == 3
    path = rigid.follow(rs, drive=drive, seed=mech.seed, fold_limit=mech.fold_limit,
                        cross_flat=True)  # fmt: skip
    assert len(path.t) > 10
    ref = ClosedFormReference(rs)
    for x in path.fold:
        closing = drive.read(rs, x)
        assert closing / closing[0] == pytest.approx([1.0, 0.8, 0.9], abs=1e-9)
        at = ref.at(x)
        assert at is not None and np.abs(at - x).max() < 1e-8


def test_pivot_drives_refuse_what_they_cannot_drive() -> None:
    rs = rigid.rigid_sheet(miura(2, 2))
    with pytest.raises(OrigamiError, match="declares no pivots"):
        rigid.pivot_drive(rs)
    lat = rigid.rigid_sheet(lattice_sheet(3, 0))
    with pytest.raises(OrigamiError, match="2 positive gap closings"):
        rigid.pivot_drive(lat, np.radians([60.0, -1.0]))
    with pytest.raises(OrigamiError, match="2 positive gap closings"):
        rigid.pivot_drive(lat, np.radians([60.0]))


def test_the_coupled_drive_is_one_control() -> None:
    rs = rigid.rigid_sheet(lattice_sheet(4, 0))
    drive = rigid.pivot_drive(rs)
    assert drive.coupled and drive.size == 3 and drive.n_controls == 1
    assert drive.control_map.shape == (3, 1) and np.allclose(drive.control_map, 1.0)
    assert drive.controls(np.array([0.1, 0.1, 0.1])).tolist() == [0.1]
    assert drive.describe(rs, np.radians([34.0, 34.0, 34.0])) == "θ ≈ 26.00°"
    assert drive.labels(rs) == ("pivot_v1", "pivot_v2", "pivot_v3")


@pytest.mark.parametrize("n", [3, 4])
def test_the_models_pivot_joints_read_the_gaps_closing(n: int) -> None:
    """In the generic MuJoCo model of a lattice sheet every pivot joint's coordinate is its
    gap's closing δ (the joint turns about +z or -z to make it so): at the home keyframe they
    equal the kinematics' δ there; the coupled drive has one servo, on the first pivot, and a
    joint equality holding each other pivot to it."""
    from origami_sim.model.description import from_sheet
    from origami_sim.model.mjcf import compile_model
    from origami_sim.patterns import names

    mech = mechanism_of(lattice_sheet(n, 0))
    desc = from_sheet(mech)
    _, model, layout = compile_model(desc)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(names.HOME_KEY).id)
    want = rigid.gap_closing(mech.rigid, desc.home_fold, mech.drive.pivots)
    got = [float(data.qpos[model.joint(jn).qposadr[0]]) for jn in layout.pivots.values()]
    assert sorted(got) == pytest.approx(sorted(want.tolist()), abs=1e-12)
    assert np.ptp(got) < 1e-12 and got[0] > 0  # closed from flat, all alike
    assert len(layout.actuators) == 1 and layout.driving == ()
    couplings = [model.equality(i).name for i in range(model.neq)]
    assert sum(c.startswith("couple_") for c in couplings) == n - 2


def test_a_free_pivot_drive_in_mujoco_keeps_its_ratios_and_the_closed_form() -> None:
    """One servo per pivot (the free drive, gaps closing 1 : 0.8 : 0.9, n = 4 under gravity):
    the sheet folds to the crease limit with its gaps in those ratios (0.7992, 0.9002
    measured) and every crease within the cross-check's 0.1° of the closed form at the
    measured gaps (4.3e-3° measured)."""
    from origami_sim.kinematics.folding import SheetMechanism
    from origami_sim.kinematics.lattice.reference import near_flat_fold
    from origami_sim.model.mjcf import Physical
    from origami_sim.sim.sheet import simulate_sheet
    from origami_sim.sim.stepping import CROSS_CHECK_TOL

    sheet = lattice_sheet(4, 2)
    targets = np.radians([60.0, 48.0, 54.0])
    mech = SheetMechanism.build(
        sheet,
        start=near_flat_fold(sheet),
        independent=ClosedFormReference,
        drive=lambda rs: rigid.pivot_drive(rs, targets),
        cross_flat=True,
    )
    res = simulate_sheet(mech, phys=Physical())
    assert res.stop_reason == "crease_limit" and res.summary()["drive"] == "free"
    assert res.max_fold_angle_error < CROSS_CHECK_TOL
    closing = mech.drive.read(mech.rigid, res.fold[-1])
    assert closing / closing[0] == pytest.approx([1.0, 0.8, 0.9], abs=0.005)
