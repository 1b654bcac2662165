"""Rigid folding of any crease pattern (origami_sim.kinematics.rigid).

Independent routes: the closure conditions are checked against the plate poses they imply (the
loop gap, the fold angles measured back from the plate normals), against finite differences
(the Jacobian), and the Miura-ori's path against its closed form
tan(ρ_straight/2) = cos γ · tan(ρ_zigzag/2) (flat-foldable degree-4 vertex).
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from origami_sim.angles import max_angle_dist
from origami_sim.errors import OrigamiError
from origami_sim.kinematics import rigid
from origami_sim.kinematics.contact import DEFAULT_FOLD_LIMIT
from origami_sim.patterns.generators import miura, single_vertex
from origami_sim.patterns.sheet import Sheet, read_fold


def _straight_and_zigzag(
    s: Sheet, rs: rigid.RigidSheet, cols: int, rows: int
) -> tuple[list[int], list[int]]:
    n_straight = (rows + 1) * cols  # the generator writes the straight lines first
    st = [c for c, e in enumerate(rs.crease_edge) if e < n_straight]
    zz = [c for c, e in enumerate(rs.crease_edge) if e >= n_straight]
    return st, zz


@pytest.mark.parametrize(("cols", "rows", "angle"), [(2, 2, 60.0), (3, 4, 70.0), (5, 3, 45.0)])
def test_miura_folds_with_one_dof_along_its_closed_form(cols: int, rows: int, angle: float) -> None:
    s = miura(cols, rows, angle=angle)
    rs = rigid.rigid_sheet(s)
    C, Vi = rs.n_creases, len(rs.interior)
    assert Vi == (cols - 1) * (rows - 1)
    # Flat: only the in-plane rows count (2 per vertex); folded: one DOF.
    assert rigid.dof(rs, np.zeros(C)) == C - 2 * Vi
    path = rigid.follow(rs)
    assert path.end_reason == "crease_limit"
    mid = path.fold[len(path.t) // 2]
    assert rigid.dof(rs, mid) == 1
    for x in path.fold:
        assert rigid.closure_error(rs, x) < 1e-9  # every interior vertex closes
        assert rigid.loop_gap(rs, x) < 1e-9  # ... so the plates agree around every loop
        assert np.all(np.sign(x) == rs.mv)
        R, _ = rigid.plate_poses(rs, x)
        assert np.abs(rigid.fold_angles_from_positions(rs, R) - x).max() < 1e-9
    st, zz = _straight_and_zigzag(s, rs, cols, rows)
    g = math.radians(angle)
    lhs = np.tan(np.abs(path.fold[:, st]) / 2)
    rhs = math.cos(g) * np.tan(np.abs(path.fold[:, zz]) / 2)
    assert np.abs(lhs - rhs[:, :1]).max() < 1e-8
    assert np.abs(rhs - rhs[:, :1]).max() < 1e-8  # every zigzag crease folds alike
    # It ends where the zigzag creases (the fastest) reach the plates' fold limit.
    assert abs(float(np.abs(path.fold[-1]).max()) - DEFAULT_FOLD_LIMIT) < 1e-8


@pytest.mark.parametrize("k", [4, 5, 6, 7])
def test_single_vertex_has_k_minus_3_dof_folded(k: int) -> None:
    rng = np.random.default_rng(k)
    w = rng.uniform(0.7, 1.3, k)
    sectors = list(360.0 * w / w.sum())
    sectors[-1] = 360.0 - sum(sectors[:-1])
    rs = rigid.rigid_sheet(single_vertex(sectors))  # all U: any branch
    seed = rigid.find_branch(rs)
    assert rigid.dof(rs, np.zeros(k)) == k - 2  # flat: singular, one more
    assert rigid.dof(rs, seed.fold) == k - 3
    path = rigid.follow(rs, seed=seed)
    assert rigid.dof(rs, path.fold[len(path.t) // 2]) == k - 3
    assert path.end_reason in rigid.END_REASONS


def test_null_spaces_are_remembered_per_state_and_read_only() -> None:
    """The same state gives the same (read-only) basis without solving again; another state
    gives its own, equal to a fresh solve; the memo keeps at most NULL_MEMO states."""
    rs = rigid.rigid_sheet(single_vertex([80.0, 100.0, 90.0, 50.0, 40.0]))
    seed = rigid.find_branch(rs)
    a = rigid.null_space(rs, seed.fold)
    assert rigid.null_space(rs, seed.fold.copy()) is a
    with pytest.raises(ValueError, match="read-only"):
        a[0, 0] = 1.0
    other = rigid.null_space(rs, 2 * seed.fold)
    assert other is not a
    assert np.array_equal(other, rigid.mobility._null_space(rs, 2 * seed.fold, rigid.RANK_RTOL))
    for k in range(rigid.NULL_MEMO + 5):
        rigid.null_space(rs, (1 + 1e-3 * k) * seed.fold)
    assert len(rs._cache["null_space"]) == rigid.NULL_MEMO  # type: ignore[arg-type]


def test_jacobian_matches_finite_differences() -> None:
    rs = rigid.rigid_sheet(miura(3, 3, angle=55.0))
    rng = np.random.default_rng(1)
    for _ in range(3):
        x = rng.uniform(-2.5, 2.5, rs.n_creases)  # not a folded state: the general case
        _, J = rigid.closure(rs, x)
        h = 1e-6
        num = np.column_stack(
            [
                (rigid.residual(rs, x + h * e) - rigid.residual(rs, x - h * e)) / (2 * h)
                for e in np.eye(rs.n_creases)
            ]
        )
        assert np.abs(J.toarray() - num).max() < 1e-8


@pytest.mark.parametrize(
    ("sectors", "assign"),
    [
        ([80, 100, 100, 80], "MMMM"),  # a degree-4 vertex folds 3 + 1
        ([80, 100, 100, 80], "MMVV"),
        ([90, 90, 90, 90], "MVMM"),  # a square vertex folds only along a straight line
    ],
)
def test_not_rigidly_foldable_vertices_are_reported(sectors: list[float], assign: str) -> None:
    rs = rigid.rigid_sheet(single_vertex(sectors, assign))
    with pytest.raises(rigid.NotRigidlyFoldable, match="not rigidly foldable with this M/V"):
        rigid.find_branch(rs)


def test_miura_with_one_crease_flipped_is_not_rigidly_foldable() -> None:
    s = miura(3, 3)
    c = next(i for i, a in enumerate(s.assignment) if a in "MV")
    asg = list(s.assignment)
    asg[c] = "V" if asg[c] == "M" else "M"
    bad = Sheet(s.vertices, s.edges, tuple(asg), s.fold_angle, s.faces, s.edge_names, "")
    with pytest.raises(rigid.NotRigidlyFoldable):
        rigid.find_branch(rigid.rigid_sheet(bad))


def test_file_targets_are_reached(tmp_path: Path) -> None:
    """A file whose edges_foldAngle is a folded state of its own branch folds to it at t = 1."""
    s = miura(3, 2, angle=65.0)
    rs = rigid.rigid_sheet(s)
    goal = rigid.follow(rs).fold[20]
    doc = s.to_fold()
    ang = [None] * len(s.edges)
    for c, e in enumerate(rs.crease_edge):
        ang[int(e)] = math.degrees(float(goal[c]))
    doc["edges_foldAngle"] = ang
    f = tmp_path / "m.fold"
    f.write_text(json.dumps(doc))
    rs2 = rigid.rigid_sheet(read_fold(f))
    path = rigid.follow(rs2)
    assert path.drive.source == "file"
    assert path.end_reason == "target" and path.end_t == pytest.approx(1.0)
    assert max_angle_dist(path.fold[-1], goal) < 1e-9


def test_user_drive_is_checked() -> None:
    rs = rigid.rigid_sheet(miura(2, 2))
    seed = rigid.find_branch(rs)
    c = rs.names[0]
    sign = math.copysign(1.0, seed.fold[0])
    with pytest.raises(OrigamiError, match="has 1 DOF on this branch: give 1"):
        rigid.user_drive(rs, seed, {c: 0.5, rs.names[1]: 0.5})
    with pytest.raises(OrigamiError, match="has the other sign"):
        rigid.user_drive(rs, seed, {c: -sign * 0.5})
    with pytest.raises(OrigamiError, match="no crease 'nope'"):
        rigid.user_drive(rs, seed, {"nope": 0.5})
    drive = rigid.user_drive(rs, seed, {c: sign * math.radians(90)})
    path = rigid.follow(rs, drive=drive, seed=seed)
    assert path.end_reason == "target"
    assert path.fold[-1][0] == pytest.approx(sign * math.radians(90), abs=1e-12)
    rs6 = rigid.rigid_sheet(single_vertex([60.0] * 6))
    s6 = rigid.find_branch(rs6)
    assert rigid.null_space(rs6, s6.fold).shape[1] == 3
    with pytest.raises(OrigamiError, match="give 3 driving"):
        rigid.user_drive(rs6, s6, {"c0": 0.3})


def _two_vertices(tmp_path: Path) -> Path:
    """A 4 x 2 sheet with two degree-4 vertices whose creases all run to the edge: 2 DOF, one
    per vertex (the faces are left to the reader's planar-graph construction)."""
    V = [(0, 0), (2, 0), (4, 0), (4, 2), (2, 2), (0, 2)]  # corners and edge midpoints
    V += [(1, 1), (0, 1), (0.6, 2), (0.6, 0)]  # A and its left creases' ends: 6..9
    V += [(3, 1), (4, 1), (3.4, 2), (3.4, 0)]  # B and its right creases' ends: 10..13
    E = [(6, 7), (6, 8), (6, 9), (6, 4), (10, 11), (10, 12), (10, 13), (10, 1)]
    ring = [0, 9, 1, 13, 2, 11, 3, 12, 4, 8, 5, 7]
    E += [(ring[i], ring[(i + 1) % len(ring)]) for i in range(len(ring))]
    doc = {
        "file_spec": 1.1,
        "vertices_coords": [list(map(float, v)) for v in V],
        "edges_vertices": [list(e) for e in E],
        "edges_assignment": ["U"] * 8 + ["B"] * len(ring),
    }
    f = tmp_path / "two.fold"
    f.write_text(json.dumps(doc))
    return f


def test_dependent_drive_is_refused(tmp_path: Path) -> None:
    rs = rigid.rigid_sheet(read_fold(_two_vertices(tmp_path)))
    seed = rigid.find_branch(rs)
    assert rigid.dof(rs, seed.fold) == 2
    sign = np.sign(seed.fold)
    with pytest.raises(OrigamiError, match="e0, e1 are dependent"):
        rigid.user_drive(rs, seed, {"e0": 0.5 * sign[0], "e1": 0.5 * sign[1]})
    drive = rigid.user_drive(rs, seed, {"e0": 0.8 * sign[0], "e4": 0.4 * sign[4]})
    path = rigid.follow(rs, drive=drive, seed=seed)
    assert path.end_reason == "target"
    assert max_angle_dist(path.fold[-1][[0, 4]], [0.8 * sign[0], 0.4 * sign[4]]) < 1e-12
    assert rigid.closure_error(rs, path.fold[-1]) < 1e-9


def test_holes_and_creases_inside_a_plate_are_refused() -> None:
    # A square annulus: 4 trapezoids around a square hole.
    outer = [(0, 0), (3, 0), (3, 3), (0, 3)]
    inner = [(1, 1), (2, 1), (2, 2), (1, 2)]
    V = np.array(outer + inner, dtype=float)
    faces = ((0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7))
    edges = [(0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4)]
    edges += [(0, 4), (1, 5), (2, 6), (3, 7)]
    asg = ("B",) * 8 + ("M", "V", "M", "V")
    sheet = Sheet(
        V, np.array(edges), asg, np.full(12, np.nan), faces, tuple(f"e{i}" for i in range(12))
    )
    with pytest.raises(OrigamiError, match=r"1 hole\(s\)"):
        rigid.rigid_sheet(sheet)


def test_kinematics_imports_neither_mujoco_nor_gymnasium() -> None:
    code = (
        "import sys; import origami_sim.kinematics.rigid, origami_sim.kinematics.lattice.forward, "
        "origami_sim.patterns.generators, origami_sim.patterns.sheet; "
        "print(sorted(m for m in ('mujoco', 'gymnasium') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_envs_register_when_gymnasium_is_imported_after() -> None:
    code = (
        "import origami_sim; import gymnasium as gym; "
        "print('OrigamiFold-v0' in gym.registry, 'OrigamiCompact-v0' in gym.registry)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "True True"


@pytest.mark.parametrize("module", ["origami_sim.envs", "origami_sim.envs.vector"])
def test_envs_register_when_an_env_module_is_the_first_import(module: str) -> None:
    # Importing an env module first makes origami_sim.envs import gymnasium half-loaded: the
    # registration hook must not import from it then (it did: ImportError, circular import).
    code = (
        f"import {module}; import gymnasium as gym; "
        "print('OrigamiFold-v0' in gym.registry, 'OrigamiCompact-v0' in gym.registry)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "True True"


def _write_lattice_fold(n: int, pattern: int, thetas: np.ndarray, folder: Path) -> Path:
    """The n² lattice's FOLD export at drive angles ``thetas`` (its base plates included)."""
    from origami_sim.outputs.export import lattice_fold_document, write_fold

    f = folder / "lattice.fold"
    write_fold(f, lattice_fold_document(n, pattern, thetas))
    return f


@pytest.mark.parametrize(
    ("n", "pattern"), [(2, 0), (3, 0), (3, 1), (4, 2), (5, 5), (5, 7), (15, 2916)]
)
def test_lattice_read_back_from_its_fold_export_is_the_same_mechanism(
    n: int, pattern: int, tmp_path: Path
) -> None:
    """The n² lattice written as FOLD (with its base plates, origami_sim:base_faces) and read
    back as a generic crease pattern: the same DOF as the lattice's free drive (n - 1), and at
    its own driving creases the generic kinematics gives the closed form's fold angles.

    n = 15 (315 creases, 14 DOF) is found only from the file's folded state (no local solve
    from flat finds its branch: :func:`rigid.branch._descend`); n = 5 pattern 7 has two creases
    that cross flat along the lattice's own motion, and a motion of the file's signs."""
    from origami_sim.kinematics.lattice.forward import forward
    from origami_sim.kinematics.lattice.interference import folding_range
    from origami_sim.patterns.trilattice import lattice

    cp = lattice(n).crease_pattern
    end = folding_range(n, pattern).end
    thetas = np.linspace(math.radians(58.0), end + 0.3 * (math.radians(58.0) - end), 4)
    st = forward(n, pattern, thetas)
    sheet = read_fold(_write_lattice_fold(n, pattern, thetas, tmp_path))
    rs = rigid.rigid_sheet(sheet)
    seed = rigid.find_branch(rs)
    gen = {frozenset(rs.crease_ends[c].tolist()): c for c in range(rs.n_creases)}
    to_gen = np.array([gen[frozenset(e)] for e in cp.creases.tolist()])
    assert rigid.dof(rs, seed.fold) == n - 1
    drive = rigid.default_drive(rs, seed)
    path = rigid.follow(rs, drive, seed)
    assert path.end_reason == "target"
    # The file's fold angles are written to 1e-6° or so: the branch reaches its state.
    assert max_angle_dist(path.fold[-1], rs.target) < math.radians(1e-4)
    for k in range(len(thetas)):
        exact = np.zeros(rs.n_creases)
        exact[to_gen] = st.fold[k]
        assert rigid.closure_error(rs, exact) < 1e-12  # the lattice's state folds the sheet
        assert rigid.dof(rs, exact) == n - 1
        got = rigid.reference_at(rs, drive, exact[drive.creases], seed.fold)
        assert got is not None
        assert np.abs(got - exact).max() <= 1e-9


def test_a_curved_drive_to_the_files_state_where_no_straight_drive_reaches_it(
    tmp_path: Path,
) -> None:
    """n = 6 pattern 13: the seed folds every crease with its sign, but no state near flat
    lies on a straight line of driving creases to the file's targets with those signs (the
    line from the file's state crosses flat), so following the file's drive is refused. A
    curve from the file's state back to flat keeps every sign (rigid.branch._descend_curved): the
    mechanism is driven along it, through waypoints, to the file's state, and says why."""
    from origami_sim.kinematics.folding import SheetMechanism
    from origami_sim.kinematics.lattice.interference import folding_range

    n, pattern = 6, 13
    end = folding_range(n, pattern).end
    thetas = np.linspace(math.radians(58.0), end + 0.3 * (math.radians(58.0) - end), 4)
    sheet = read_fold(_write_lattice_fold(n, pattern, thetas, tmp_path))
    rs = rigid.rigid_sheet(sheet)
    seed = rigid.find_branch(rs)
    assert rigid.drive._signs_ok(rs, seed.fold, rigid.SEED_EPS)
    file_drive = rigid.default_drive(rs, seed)
    assert file_drive.source == "file" and len(file_drive.creases) == n - 1
    with pytest.raises(rigid.NotRigidlyFoldable, match="cross flat on the way"):
        rigid.follow(rs, file_drive, seed)
    mech = SheetMechanism.build(sheet)
    drive = mech.drive
    assert drive.source == "file" and drive.via_t is not None and drive.via is not None
    summary = mech.summary()["drive"]
    assert "waypoints" in drive.note and summary["note"] == drive.note
    assert [w["fold"] for w in summary["waypoints"]] == drive.via_t.tolist()
    assert np.allclose([w["deg"] for w in summary["waypoints"]], np.degrees(drive.via))
    assert len(drive.creases) == n - 1
    # The polyline: flat at 0, through every waypoint, the file's own targets at 1.
    assert np.allclose(drive.at(0.0), 0.0)
    for tk, wk in zip(drive.via_t, drive.via, strict=True):
        assert np.allclose(drive.at(float(tk)), wk)
    assert np.allclose(drive.at(1.0), rs.target[drive.creases])
    # The path reaches the file's folded state, exact and with every sign all the way.
    p = mech.path
    assert p.end_reason == "target"
    assert max_angle_dist(p.fold[-1], rs.target) < math.radians(1e-4)
    assert max(rigid.closure_error(rs, x) for x in p.fold) < 1e-9
    signed = rs.mv != 0
    assert (np.sign(p.fold[:, signed]) == rs.mv[signed]).all()
    assert set(np.round(drive.via_t, 12)) <= set(np.round(p.t, 12))  # a point at each corner


def test_the_range_ends_where_a_crease_returns_to_flat(tmp_path: Path) -> None:
    """n = 7 pattern 24: every crease changes sign along the lattice's own motion, and no
    curve from the file's state to flat keeps the signs, so the mechanism is driven along its
    branch's own direction; that branch brings a crease back to flat at t ~ 0.57, where the
    motion of the assignment ends (before, the path went on with crossed creases)."""
    from origami_sim.kinematics.folding import SheetMechanism
    from origami_sim.kinematics.lattice.interference import folding_range

    n, pattern = 7, 24
    end = folding_range(n, pattern).end
    thetas = np.linspace(math.radians(58.0), end + 0.3 * (math.radians(58.0) - end), 4)
    sheet = read_fold(_write_lattice_fold(n, pattern, thetas, tmp_path))
    mech = SheetMechanism.build(sheet)
    rs, p = mech.rigid, mech.path
    assert mech.drive.source == "branch" and "edges_foldAngle" in mech.drive.note
    assert p.end_reason == "crease_flat" and "returns to flat" in p.end_detail
    signed = rs.mv != 0
    assert (np.sign(p.fold[:, signed]) == rs.mv[signed]).all()
    # At the end one assigned crease is (nearly) flat: the next bit of drive flips it.
    rel = np.abs(p.fold[-1][signed]) / np.abs(p.fold[-1]).max()
    assert rel.min() < 1e-6
    assert max(rigid.closure_error(rs, x) for x in p.fold) < 1e-9


def test_a_large_sheet_whose_creases_cross_flat_along_the_lattice_motion(
    tmp_path: Path,
) -> None:
    """n = 20 pattern 441991: 28 of its creases change sign 0.8° from flat along the lattice's
    motion, so the FOLD file's assignment (its folded state's signs) is not that motion's,
    and followed back along the default drive's straight line creases cross flat too. A
    curve from the file's state to flat keeps every sign (the sheet has 19 DOF): the
    mechanism is driven along it to the file's state (this pattern was refused, after 44 s,
    before the curved descent)."""
    from origami_sim.kinematics.folding import SheetMechanism
    from origami_sim.kinematics.lattice.forward import forward
    from origami_sim.patterns.trilattice import lattice

    n, pattern = 20, 441991
    thetas = np.radians([59.5, 57.0])
    st = forward(n, pattern, thetas)
    assert (np.sign(st.fold[-1]) != lattice(n).mv_assignment(pattern)).sum() == 28
    sheet = read_fold(_write_lattice_fold(n, pattern, thetas, tmp_path))
    rs = rigid.rigid_sheet(sheet)
    known = rigid.branch._known_fold(rs)
    assert known is not None
    N = rigid.null_space(rs, known)
    D = np.array(sorted(rigid.drive._pivots(N, np.isfinite(rs.target))), dtype=np.intp)
    line = rigid.branch._descend(rs, known, rigid.SEED_EPS, ray=(D, known[D]))  # the line only
    assert line.seed is None and line.closes
    assert line.why is not None and "cross flat on the way" in line.why
    mech = SheetMechanism.build(sheet)
    p = mech.path
    assert mech.drive.via_t is not None and p.end_reason == "target"
    assert max_angle_dist(p.fold[-1], rs.target) < math.radians(1e-4)
    signed = rs.mv != 0
    assert (np.sign(p.fold[:, signed]) == rs.mv[signed]).all()
    assert max(rigid.closure_error(rs, x) for x in p.fold[::4]) < 1e-9


def test_dof_of_a_large_lattice_near_flat_is_n_minus_1(tmp_path: Path) -> None:
    """The n = 20 lattice read back as FOLD, 1° from flat: 19 DOF, though its smallest
    non-null singular values (3e-7 and 7e-7 of the largest) are below what the eigenvalues
    of JᵀJ resolve (the Gram route alone counted 21)."""
    from origami_sim.kinematics.lattice.forward import forward
    from origami_sim.patterns.trilattice import lattice

    n, pattern = 20, 441991
    cp = lattice(n).crease_pattern
    thetas = np.array([math.radians(59.0)])
    st = forward(n, pattern, thetas)
    rs = rigid.rigid_sheet(read_fold(_write_lattice_fold(n, pattern, thetas, tmp_path)))
    gen = {frozenset(rs.crease_ends[c].tolist()): c for c in range(rs.n_creases)}
    exact = np.zeros(rs.n_creases)
    exact[[gen[frozenset(e)] for e in cp.creases.tolist()]] = st.fold[0]
    assert rigid.closure_error(rs, exact) < 1e-12
    sv = np.linalg.svd(rigid.closure(rs, exact)[1].toarray(), compute_uv=False)
    assert sv[-n] < 1e-6 * sv[0]  # the case the Gram route cannot call
    assert rigid.dof(rs, exact) == n - 1
    assert rigid.null_space(rs, exact).shape == (rs.n_creases, n - 1)


def test_a_straight_sector_only_folds_along_its_line() -> None:
    """A degree-4 vertex with a 180° sector (two collinear creases and two on one side) folds
    only along the line: the other two creases stay flat. This is why the flat waterbomb
    tessellation, whose row lines carry such vertices, has no rigid motion with its classic
    assignment (next test), while each waterbomb base alone folds with 3 DOF."""
    V = np.array([[0, 0], [1, 0], [1, 0.5], [-1, 0.5], [-1, 0], [-1, -1], [1, -1]], float)
    E = [(0, 1), (0, 2), (0, 3), (0, 4), (1, 2), (2, 3), (3, 4), (4, 5), (5, 6), (6, 1)]
    faces = ((0, 1, 2), (0, 2, 3), (0, 3, 4), (0, 4, 5, 6, 1))

    def sheet(asg: str) -> Sheet:
        return Sheet(
            V,
            np.array(E),
            (*asg, *"B" * 6),
            np.full(10, np.nan),
            faces,
            tuple(f"e{i}" for i in range(10)),
        )

    seed = rigid.find_branch(rigid.rigid_sheet(sheet("UUUU")))
    # The side creases stay flat (to the seed's tolerance), the line folds as one.
    assert max(abs(seed.fold[1]), abs(seed.fold[2])) < 1e-3 * abs(seed.fold[0])
    assert seed.fold[0] == pytest.approx(seed.fold[3], rel=1e-3)
    with pytest.raises(rigid.NotRigidlyFoldable, match=r"e1 .V. flat|e2 .V. flat"):
        rigid.find_branch(rigid.rigid_sheet(sheet("MVVM")))


def test_waterbomb_tessellation() -> None:
    from origami_sim.patterns.generators import waterbomb

    one = rigid.rigid_sheet(waterbomb(1, 1))  # a single base: degree-6 vertex, 3 DOF
    assert rigid.dof(one, rigid.find_branch(one).fold) == 3
    with pytest.raises(rigid.NotRigidlyFoldable):
        rigid.find_branch(rigid.rigid_sheet(waterbomb(2, 2)))


def test_sparse_null_space_route_agrees_with_the_dense_one(monkeypatch: pytest.MonkeyPatch) -> None:
    """Above DENSE_LIMIT creases the null space comes from shift-invert eigenpairs of JᵀJ; it
    must find the same dimension as the dense route, also when it exceeds the first batch."""
    rs = rigid.rigid_sheet(miura(8, 8))
    seed = rigid.find_branch(rs)
    flat = np.zeros(rs.n_creases)
    dense = (rigid.null_space(rs, flat).shape[1], rigid.null_space(rs, seed.fold).shape[1])
    monkeypatch.setattr(rigid.mobility, "DENSE_LIMIT", 10)
    sparse = (rigid.null_space(rs, flat).shape[1], rigid.null_space(rs, seed.fold).shape[1])
    assert dense == sparse == (rs.n_creases - 2 * len(rs.interior), 1)
    N = rigid.null_space(rs, seed.fold)
    _, J = rigid.closure(rs, seed.fold)
    assert np.abs(J @ N).max() < 1e-8


def test_plates_without_a_common_vertex_end_the_range(tmp_path: Path) -> None:
    """A strip folded twice the same way (a U): its end plates, which share no vertex, meet
    long before the crease limit, where the short plate's tip (2.5 - 1.5|cos φ|, 1.5 sin φ)
    reaches the long plate, x - 2 = z·|cot φ|: cos φ = -1/6, φ = 99.594° for equal folds."""
    V = [(0, 0), (2, 0), (2.5, 0), (4, 0), (4, 1), (2.5, 1), (2, 1), (0, 1)]
    E = [(0, 1), (1, 2), (2, 3), (3, 4), (4, 5), (5, 6), (6, 7), (7, 0), (1, 6), (2, 5)]
    doc = {
        "file_spec": 1.1,
        "vertices_coords": [list(map(float, v)) for v in V],
        "edges_vertices": [list(e) for e in E],
        "edges_assignment": ["B"] * 8 + ["V", "V"],
        "edges_foldAngle": [None] * 8 + [180.0, 180.0],
    }
    f = tmp_path / "u.fold"
    f.write_text(json.dumps(doc))
    rs = rigid.rigid_sheet(read_fold(f))
    path = rigid.follow(rs)
    assert path.end_reason == "self_intersection"
    assert "no vertex in common" in path.end_detail
    phi = math.degrees(float(np.abs(path.fold[-1]).max()))
    assert phi == pytest.approx(math.degrees(math.acos(-1 / 6)), abs=1e-4)
    before = path.fold[-2]
    assert len(rigid.distant_intersections(rs, before)) == 0


def _lattice_mv_only(n: int, pattern: int, folder: Path) -> tuple[Sheet, np.ndarray]:
    """The n² lattice's FOLD export with its M/V assignment only (no edges_foldAngle, no
    frames) read back, and the closed form's state at θ = 58° in the sheet's crease order."""
    from origami_sim.kinematics.lattice.forward import forward
    from origami_sim.outputs.export import lattice_fold_document
    from origami_sim.patterns.trilattice import lattice

    theta = math.radians(58.0)
    doc = lattice_fold_document(n, pattern, np.array([theta]))
    doc.pop("file_frames", None)
    doc["edges_foldAngle"] = [None] * len(doc["edges_assignment"])
    f = folder / "mv_only.fold"
    f.write_text(json.dumps(doc))
    sheet = read_fold(f)
    rs = rigid.rigid_sheet(sheet)
    gen = {frozenset(rs.crease_ends[c].tolist()): c for c in range(rs.n_creases)}
    cp = lattice(n).crease_pattern
    exact = np.zeros(rs.n_creases)
    exact[[gen[frozenset(e)] for e in cp.creases.tolist()]] = forward(n, pattern, [theta]).fold[0]
    return sheet, exact


def test_the_normal_rows_second_order_terms_are_the_closures() -> None:
    """The second-order seed's pair terms are the closure's rows about each vertex normal to
    second order: at ε·t, t a first-order motion, the residual's normal rows are ε²·q(t), up to
    a rest of order ε⁴ (the rows are even in ρ: the mirrored sheet folds the other way), checked
    at two scales on a Miura-ori and a degree-6 vertex."""
    from origami_sim.kinematics.rigid.branch import _normal_terms

    rng = np.random.default_rng(3)
    for sheet in (miura(3, 3), single_vertex([50, 70, 60, 55, 65, 60], "MVMVMV")):
        rs = rigid.rigid_sheet(sheet)
        N0 = rigid.null_space(rs, np.zeros(rs.n_creases))
        t = N0 @ rng.normal(size=N0.shape[1])
        t /= np.abs(t).max()
        v, ci, cj, coef = _normal_terms(rs)
        q = np.bincount(v, coef * t[ci] * t[cj], minlength=rs.loop_crease.shape[0])
        errs = []
        for eps in (1e-2, 1e-3):
            normal = rigid.residual(rs, eps * t)[: 3 * len(rs.interior)].reshape(-1, 3)[:, 2]
            errs.append(np.abs(normal / eps**2 - q).max())
        assert np.abs(q).max() > 1e-3  # a random first-order motion is not a motion
        assert errs[0] < 1e-3 * np.abs(q).max()
        assert errs[1] < 0.02 * errs[0]  # the rest is O(ε²): a hundred times smaller at ε/10


@pytest.mark.parametrize(("n", "pattern"), [(6, 6), (6, 12), (6, 19), (6, 25), (7, 9), (7, 14)])
def test_lattice_from_its_mv_assignment_alone_finds_its_branch(
    n: int, pattern: int, tmp_path: Path
) -> None:
    """The lattice read as FOLD with the M/V assignment only (the signs at 58°): no local solve
    from every crease at the seed's scale found these seeds (NotRigidlyFoldable after 9-35 s);
    the flat state's second-order analysis finds a first-order motion that closes every vertex
    to second order with the assigned signs, and the seed from it is on the lattice's branch:
    the branch followed from it reaches the closed form's state at θ = 58° (free drive)."""
    sheet, exact = _lattice_mv_only(n, pattern, tmp_path)
    rs = rigid.rigid_sheet(sheet)
    seed = rigid.find_branch(rs)
    assert rigid.dof(rs, seed.fold) == n - 1
    D = rigid.default_drive(rs, seed).creases
    path = rigid.follow(rs, rigid.SheetDrive(D, exact[D], "closed form"), seed)
    assert path.end_reason == "target"
    assert max_angle_dist(path.fold[-1], exact) < 1e-9


def _walks_to(rs: rigid.RigidSheet, start: np.ndarray, goal: np.ndarray, steps: int) -> bool:
    """Whether the closure's solution set joins ``start`` and ``goal`` near the straight
    segment between them with every assigned crease keeping its sign: each point of the
    segment projected onto it (minimum-norm Gauss-Newton) stays within a fifth of the fold."""
    signed = rs.mv != 0
    for s in np.linspace(0.0, 1.0, steps + 1)[1:]:
        y = (1 - s) * start + s * goal
        z = y.copy()
        for _ in range(20):
            r, J = rigid.closure(rs, z)
            if np.abs(r).max() < 1e-12:
                break
            z = z - np.linalg.lstsq(J.toarray(), r, rcond=None)[0]
        if np.abs(rigid.residual(rs, z)).max() > 1e-10:
            return False
        if not (np.sign(z[signed]) == rs.mv[signed]).all():
            return False
        if np.abs(z - y).max() > 0.2 * np.abs(y).max():
            return False
    return True


def test_far_folding_n15_lattice_from_its_mv_assignment_alone(tmp_path: Path) -> None:
    """n = 15 pattern 2916 (315 creases, 14 DOF) as FOLD with M/V only: its branch near flat
    mixes fold angles of two orders, and it was found only from the file's own folded state
    (edges_foldAngle); the second-order seed finds it from the signs alone. The seed is on the
    lattice's branch: the solution set joins it to the closed form's state of the same size
    near flat, every crease keeping its sign."""
    from scipy.optimize import brentq

    from origami_sim.kinematics.lattice.forward import forward
    from origami_sim.patterns.trilattice import lattice

    n, pattern = 15, 2916
    sheet, _ = _lattice_mv_only(n, pattern, tmp_path)
    rs = rigid.rigid_sheet(sheet)
    seed = rigid.find_branch(rs)
    assert rigid.dof(rs, seed.fold) == n - 1
    gen = {frozenset(rs.crease_ends[c].tolist()): c for c in range(rs.n_creases)}
    to_gen = [gen[frozenset(e)] for e in lattice(n).crease_pattern.creases.tolist()]

    def state(d: float) -> np.ndarray:
        x = np.zeros(rs.n_creases)
        x[to_gen] = forward(n, pattern, [math.radians(60.0 - d)]).fold[0]
        return x

    size = float(np.linalg.norm(seed.fold))
    near = state(brentq(lambda d: float(np.linalg.norm(state(d))) - size, 1e-7, 1.0))
    assert _walks_to(rs, seed.fold, near, 40)
    mirror = -near  # the other branch through flat: its signs are all wrong
    assert not _walks_to(rs, seed.fold, mirror, 40)
