"""The n² lattice as one crease pattern among others: its Sheet made in memory, the generic
kinematics and simulation on it, and its closed form as their independent reference."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from origami_sim.angles import max_angle_dist
from origami_sim.errors import OrigamiError
from origami_sim.kinematics import rigid
from origami_sim.kinematics.folding import PathReference, SheetMechanism
from origami_sim.kinematics.lattice.forward import forward
from origami_sim.kinematics.lattice.reference import ClosedFormReference, near_flat_fold
from origami_sim.kinematics.mechanism import mechanism_of
from origami_sim.patterns.generators import miura
from origami_sim.patterns.sheet import read_fold
from origami_sim.patterns.trilattice import LatticeSource, lattice, lattice_sheet, pattern_count

#: The generic path follower and the closed form are two solutions of one set of conditions:
#: they agree to their Newton tolerances (measured: <= 1.6e-9 rad up to n = 10 at every path
#: point, 2e-9 at n = 20).
AGREE = 1e-8


@pytest.mark.parametrize(("n", "pattern"), [(2, 1), (3, 0), (3, 1), (5, 11)])
def test_the_lattice_sheet_is_the_lattice(n: int, pattern: int) -> None:
    """Creases first, in the closed form's order and with its names; the pattern's M/V; the
    bottom plates as base faces and one of them held; its producer's data; and the closed
    form's states close the generic vertex conditions with the same signs."""
    sheet = lattice_sheet(n, pattern)
    lat = lattice(n)
    cp = lat.crease_pattern
    rs = rigid.rigid_sheet(sheet)
    assert rs.names == cp.crease_names
    assert rs.n_plates == n * n and len(sheet.faces) == n * n
    assert (rs.mv == lat.mv_assignment(pattern)).all()
    assert sheet.base_faces == tuple(range(n)) and sheet.held_face in sheet.base_faces
    assert sheet.source == LatticeSource(n=n, pattern=pattern)
    assert np.isnan(sheet.fold_angle).all()  # the branch is the assignment's, no targets
    st = forward(n, pattern, np.radians([55.0, 40.0]))
    for fold in st.fold:
        assert rigid.closure_error(rs, fold) < 1e-12
        assert (np.sign(fold) == rs.mv).all()


def test_the_lattice_sheet_equals_its_fold_export_read_back(tmp_path: Path) -> None:
    """The in-memory sheet and the lattice's FOLD export (what `simulate --plates` writes)
    read back as a generic file: the same vertices, edges, assignments, faces and supports."""
    from origami_sim.outputs.export import lattice_fold_document, write_fold

    n, pattern = 4, 5
    f = tmp_path / "lattice.fold"
    write_fold(f, lattice_fold_document(n, pattern, np.radians([58.0])))
    back = read_fold(f)
    sheet = lattice_sheet(n, pattern)
    assert np.allclose(back.vertices, sheet.vertices, atol=1e-12)
    key = {frozenset(e): a for e, a in zip(sheet.edges.tolist(), sheet.assignment, strict=True)}
    got = {frozenset(e): a for e, a in zip(back.edges.tolist(), back.assignment, strict=True)}
    assert got == key
    assert {frozenset(f) for f in back.faces} == {frozenset(f) for f in sheet.faces}
    assert back.base_faces == sheet.base_faces and back.held_face == sheet.held_face
    # And the sheet's own FOLD (no frames) reads back to itself; FOLD does not carry the
    # producer, so a file is a plain crease pattern again.
    g = tmp_path / "sheet.fold"
    g.write_text(json.dumps(sheet.to_fold()))
    again = read_fold(g)
    assert again.assignment == sheet.assignment and again.edge_names == sheet.edge_names
    assert again.source is None


@pytest.mark.parametrize("n", [2, 3, 4, 5, 6])
def test_the_generic_follower_equals_the_closed_form_on_every_pattern(n: int) -> None:
    """Every folding pattern of n = 2..6 (63) through the generic kinematics on the lattice's
    own drive (its pivots coupled: branch search from the producer's start, the path
    follower to the range end): every pivot gap equal at every point, the closed form at
    that point's own gaps the same fold angles for every crease, and the path ends where
    the lattice's own folding range ends (its reason, θ within 1e-6°: 7.5e-8° measured).
    Within 1e-3° of a lock (a limit point of the drive, where the fold angles go as the
    square root of the distance to it) the two states with the same gaps can differ by
    the square root of the solves' tolerance: up to 1e-6 rad there (3.8e-7 measured)."""
    from origami_sim.kinematics.contact import DEFAULT_FOLD_LIMIT
    from origami_sim.kinematics.lattice.interference import folding_range

    reasons = {"crease limit": "crease_limit", "lock": "lock", "plates": "self_intersection"}
    for pattern in range(pattern_count(n)):
        mech = mechanism_of(lattice_sheet(n, pattern))
        assert mech.drive.pivots is not None and mech.drive.coupled
        ref = mech.make_reference()
        assert isinstance(ref, ClosedFormReference)
        assert len(mech.path.t) > 10
        closing = mech.path_drive  # (k, n - 1)
        assert np.ptp(closing, axis=1).max() < 1e-12
        theta = math.pi / 3 - closing[:, 0]
        rng = folding_range(n, pattern, fold_limit=DEFAULT_FOLD_LIMIT)
        assert mech.path.end_reason == reasons[rng.end_reason], (n, pattern)
        assert abs(math.degrees(theta[-1] - rng.end)) < 1e-6, (n, pattern)
        near_lock = (mech.path.end_reason == "lock") & (
            np.abs(theta - theta[-1]) < math.radians(1e-3)
        )
        for fold, at_lock in zip(mech.path.fold, near_lock, strict=True):
            at = ref.at(fold)
            assert at is not None, (n, pattern)
            assert max_angle_dist(fold, at) < (1e-6 if at_lock else AGREE), (n, pattern)


@pytest.mark.parametrize(("n", "pattern"), [(15, 2916), (20, 441991), (20, 0)])
def test_large_lattices_find_their_branch_from_the_producers_start(n: int, pattern: int) -> None:
    """The n = 20 lattice's pattern 441991 has no seed the branch search finds from its
    assignment alone (66 s, refused: its branch leaves flat in a sliver); with the state
    its producer hands the search (the closed form 0.006° from flat) it is found at once,
    and the generic path on the lattice's drive follows the closed form at every point and
    ends where the lattice's range ends, for the same reason: n = 15 at the crease limit
    (θ = 54.31°), n = 20 pattern 441991 where two plates that share no vertex meet (56.18°:
    with the distant-plate test on sheets of up to 150 plates it passed through them to the
    crease limit at 52.41°), and n = 20 pattern 0 at its lock, 0.19° from flat (its Newton
    steps solve least squares without the normal equations, whose squared conditioning
    there left them wandering at 1e-3 rad)."""
    from origami_sim.kinematics.contact import DEFAULT_FOLD_LIMIT
    from origami_sim.kinematics.lattice.interference import folding_range

    sheet = lattice_sheet(n, pattern)
    mech = mechanism_of(sheet)
    start = near_flat_fold(sheet)
    assert max_angle_dist(mech.seed.fold, start) < 1e-6  # the start, moved onto the drive
    ref = mech.make_reference()
    thetas = np.degrees(math.pi / 3 - mech.path_drive.mean(axis=1))
    theta = float(thetas[-1])
    # Pattern 0 folds only 0.19° before it locks: every state is near flat, where the fold
    # angles go as the square root of the gaps' closing (the n = 20 tangent is 3.7e3 rad
    # per rad there), and the two routes agree to 2.1e-7 rad (measured), then within 1e-3°
    # of the lock as the square root of the distance to it (1.2e-4 rad at 1e-6°).
    tol = AGREE if pattern else 1e-6
    away = (mech.path.end_reason != "lock") | (np.abs(thetas - theta) > 1e-3)
    worst = max(
        max_angle_dist(x, at)
        for x, ok in zip(mech.path.fold, away, strict=True)
        if ok and (at := ref.at(x)) is not None
    )
    assert worst < tol
    rng = folding_range(n, pattern, fold_limit=DEFAULT_FOLD_LIMIT)
    reasons = {"crease limit": "crease_limit", "lock": "lock", "plates": "self_intersection"}
    assert mech.path.end_reason == reasons[rng.end_reason]
    assert theta == pytest.approx(math.degrees(rng.end), abs=1e-6)


def test_the_closed_form_reference_sees_a_state_off_the_branch() -> None:
    """Its distance is the closed form's after refitting the gaps: a state on the branch is
    within the agreement, one crease moved by 3° is 3° off, whatever the gaps say."""
    mech = mechanism_of(lattice_sheet(3, 1))
    ref = mech.make_reference()
    fold = mech.path.fold[len(mech.path.t) // 2]
    assert ref.distance(fold) < AGREE
    bent = fold.copy()
    bent[4] += math.radians(3.0)
    assert ref.distance(bent) > math.radians(1.0)


def test_other_sheets_keep_the_path_follower_as_their_reference() -> None:
    mech = mechanism_of(miura(2, 2))
    assert mech.independent is None
    assert isinstance(mech.make_reference(), PathReference)
    with pytest.raises(OrigamiError, match="not an n² lattice"):
        ClosedFormReference(mech.rigid)
    # Built without its producer's plug, the lattice's sheet is checked by the path follower.
    plain = SheetMechanism.build(lattice_sheet(3, 0))
    assert isinstance(plain.make_reference(), PathReference)


def test_the_generic_simulation_of_the_lattice_sheet_checks_against_the_closed_form() -> None:
    """A third route: the lattice's sheet in the generic MuJoCo model (bottom plates joined
    by in-plane hinges at their pivots, driven there: one servo and the other gaps coupled
    to it, the lattice's symmetric drive) folds to the crease limit where the lattice's own
    model does (θ = 26.0°, the kinematics' 25.99°), and every crease stays within the
    cross-check's 0.1° of the closed form at the pivot gaps it reached (measured 1.3e-6°
    without gravity, from the lattice's own home)."""
    from origami_sim.model.mjcf import Physical
    from origami_sim.sim.sheet import simulate_sheet
    from origami_sim.sim.stepping import CROSS_CHECK_TOL

    phys = Physical(gravity=False)
    mech = mechanism_of(lattice_sheet(3, 0), fold_limit=phys.resolve(9).fold_limit)
    res = simulate_sheet(mech, phys=phys)
    assert res.reference_label == "closed form" and res.summary()["reference"] == "closed form"
    assert res.stop_reason == "crease_limit"
    assert res.max_fold_angle_error < CROSS_CHECK_TOL
    theta = math.degrees(float(ClosedFormReference(mech.rigid).gaps(res.fold[-1]).mean()))
    assert theta == pytest.approx(26.0, abs=0.05)


def test_the_lattice_under_gravity_folds_its_run_within_1e_4_degrees() -> None:
    """The one model of the nine-plate lattice, from its producer's sheet and on its drive
    (the coupled pivots), folds the lattice's run (θ = 58° -> 26.0°, to the crease limit)
    under gravity within 1e-4° of the closed form (2.0e-6° measured; the lattice's own model,
    retired in 0.2, gave 6.9e-6°). Its home is the lattice's (θ = 58°, the largest crease
    39.85° folded; from a crease pattern's home 2° folded, near flat where the closed form is
    ill conditioned, the ramp's start gave 8.6e-5°)."""
    from origami_sim.model.mjcf import Physical
    from origami_sim.sim.sheet import simulate_sheet

    phys = Physical()
    mech = mechanism_of(lattice_sheet(3, 0), fold_limit=phys.resolve(9).fold_limit)
    res = simulate_sheet(mech, phys=phys)
    ref = ClosedFormReference(mech.rigid)
    thetas = [math.degrees(float(ref.gaps(res.fold[k]).mean())) for k in (0, -1)]
    assert thetas == pytest.approx([58.0, 26.0], abs=0.05)
    assert res.stop_reason == "crease_limit"
    assert res.max_fold_angle_error < math.radians(1e-4)


def test_a_lattice_file_reads_back_as_the_lattice(tmp_path: Path) -> None:
    """FOLD written from the lattice's sheet (`pattern lattice`, Sheet.to_fold) or its export
    (`simulate --plates` writes the same tag) carries origami_sim:source; the reader checks
    the crease pattern against the lattice's before trusting it, and the sheet it returns
    is the lattice's (its crease order and names) with the closed form as reference. A file
    edited elsewhere (a vertex moved, an assignment flipped) reads as what it is."""
    from origami_sim.outputs.export import lattice_fold_document
    from origami_sim.patterns.read import read_pattern

    f = tmp_path / "l.fold"
    lattice_sheet(4, 5).write(f)
    back = read_pattern(f)
    assert back.source == LatticeSource(n=4, pattern=5)
    assert isinstance(mechanism_of(back).make_reference(), ClosedFormReference)
    # The export, in metres and in its own edge order, with its targets at 58°.
    doc = lattice_fold_document(3, 1, np.radians([58.0]))
    assert doc["origami_sim:source"] == {"kind": "lattice", "n": 3, "pattern": 1}
    g = tmp_path / "export.fold"
    g.write_text(json.dumps(doc))
    sheet = read_pattern(g)
    assert sheet.source == LatticeSource(n=3, pattern=1)
    assert rigid.rigid_sheet(sheet).names == lattice(3).crease_pattern.crease_names
    jg = sheet.edge_names.index("J-G")
    target = forward(3, 1, np.radians([58.0])).fold[0][jg]  # the crease's, in its order
    assert sheet.fold_angle[jg] == pytest.approx(math.degrees(target), abs=1e-4)
    for edit in ("vertex", "assignment"):
        d = json.loads(json.dumps(doc))
        if edit == "vertex":
            d["vertices_coords"][5][0] += 0.01
        else:
            k = d["edges_assignment"].index("M")
            d["edges_assignment"][k] = "V"
        h = tmp_path / f"{edit}.fold"
        h.write_text(json.dumps(d))
        assert read_pattern(h).source is None, edit


def test_the_crease_pattern_job_names_the_reference_it_checked_against(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`simulate --fold` of a lattice file says it checked against the closed form (its
    summary's reference), not the path follower it names for other patterns."""
    from origami_sim.app.cli import main

    f = tmp_path / "l.fold"
    lattice_sheet(2, 0).write(f)
    out = tmp_path / "run"
    assert main(["simulate", "--fold", str(f), "--no-video", "--out", str(out)]) == 0
    said = capsys.readouterr().out
    assert json.loads((out / "summary.json").read_text())["reference"] == "closed form"
    assert "cross-check against the closed form, every crease" in said


def test_the_closed_form_refits_only_within_the_measurements_uncertainty() -> None:
    """n = 10 near flat: fold angles 1e-6 rad off an exact state place gaps whose closed form
    is 0.05° away (the drive's conditioning, not the state's distance); the gaps that fit best
    lie 2.5e-7 rad off and fit to 2e-4°. The refit is taken within twice the loop gap, and
    refused where the loop gap is too small to allow that shift; the batched fit is the
    one-sample fit's. The path follower's reading of its driving creases is exact: it never
    refits."""
    from origami_sim.kinematics.lattice.compare import fit_gaps

    n = 10
    rs = rigid.rigid_sheet(lattice_sheet(n, 0))
    ref = ClosedFormReference(rs)
    exact = forward(n, 0, np.radians([58.5, 58.3])).fold  # (the lock: 58.07°)
    fold = exact + np.random.default_rng(1).normal(0.0, 1e-6, exact.shape)
    at = [ref.at(f) for f in fold]
    for f, a in zip(fold, at, strict=True):
        assert a is not None and max_angle_dist(f, a) > math.radians(0.01)
    refit, shift = ref.refit(fold, np.array([1e-5, 1e-5]))
    for i in range(2):
        assert max_angle_dist(fold[i], refit[i]) < 0.01 * max_angle_dist(fold[i], at[i])
        g, e = fit_gaps(n, 0, ref.gaps(fold[i]), fold[i])
        assert max_angle_dist(fold[i], refit[i]) == pytest.approx(e, rel=1e-6)
        assert np.abs(g - ref.gaps(fold[i])).max() == pytest.approx(shift[i], rel=1e-6)
    assert (shift > 0).all() and (shift <= 2 * 1e-5).all()
    # A shift past 2 x the loop gap is refused (the first sample), the other kept.
    refit2, shift2 = ref.refit(fold, np.array([0.1 * shift[0], 1e-5]))
    assert np.isnan(refit2[0]).all() and shift2[0] == 0 and np.isfinite(refit2[1]).all()
    path = PathReference(mechanism_of(lattice_sheet(2, 0)))
    got, moved = path.refit(np.zeros((3, len(path.rs.names))), np.ones(3))
    assert np.isnan(got).all() and not moved.any()
