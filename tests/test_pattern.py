"""The lattice, its names, folding patterns and M/V assignments."""

import math

import numpy as np
import pytest

from origami_sim import OrigamiError, lattice, n_from_plates, pattern_count
from origami_sim.kinematics.lattice.forward import measured_mv
from origami_sim.kinematics.lattice.nine_plate import TABLE1_PRINTED
from origami_sim.patterns.trilattice import MAX_N, check_pattern


@pytest.mark.parametrize("n", range(1, 9))
def test_counts(n: int) -> None:
    lat = lattice(n)
    cp = lat.crease_pattern
    assert cp.n_faces == n * n
    assert cp.n_vertices == (n + 1) * (n + 2) // 2
    assert lat.n_rhombi == n * (n - 1) // 2
    assert cp.n_creases == 3 * n * (n - 1) // 2
    assert len(lat.pivots) == n - 1
    # Every plate is a unit equilateral or a 30-30-120 plate with sides 1, 1, √3.
    for tri in cp.vertices[cp.faces]:
        sides = sorted(np.linalg.norm(tri - np.roll(tri, 1, axis=0), axis=1))
        assert np.allclose(sides, [1, 1, 1]) or np.allclose(sides, [1, 1, math.sqrt(3)])


def test_nine_plate_keeps_table1_and_letters() -> None:
    lat = lattice(3)
    assert lat.vertex_names == ("A", "B", "C", "D", "I", "J", "E", "H", "F", "G")
    for name, xyz in TABLE1_PRINTED.items():
        got = lat.flat[lat.vertex_names.index(name)]
        assert np.allclose(got, xyz, atol=0.005), name  # Table 1 prints two decimals
    assert lat.fixed_plate == 1
    assert lat.crease_pattern.face_names[lat.fixed_plate] == "BCJ"
    assert set(lat.crease_pattern.crease_names) == {
        "B-I",
        "J-B",
        "B-H",
        "C-J",
        "E-C",
        "C-F",
        "J-H",
        "F-J",
        "J-G",
    }


def test_four_plate_layout() -> None:
    lat = lattice(2)
    pos = dict(zip(lat.vertex_names, lat.flat, strict=True))
    assert all(pos[v][1] == 0 for v in "ABC")
    assert pos["B"][0] == 0  # B is the held middle pivot
    assert pos["F"][0] < 0 < pos["D"][0] and pos["E"][1] > pos["F"][1]
    names = {frozenset(c.split("-")) for c in lat.crease_pattern.crease_names}
    assert names == {frozenset("BF"), frozenset("BD"), frozenset("BE")}


def test_single_plate() -> None:
    lat = lattice(1)
    assert lat.crease_pattern.n_faces == 1 and lat.crease_pattern.n_creases == 0
    assert pattern_count(1) == 1


def test_general_names() -> None:
    lat = lattice(4)
    assert lat.vertex_names[0] == "0.0" and lat.vertex_names[-1] == "4.0"
    assert lat.flat[lat.node(0, 2)][0] == 0  # bottom row centred


@pytest.mark.parametrize("plates", [0, -4, 8, 2.5, "abc", "2.5", 441, True, None, (MAX_N + 1) ** 2])
def test_bad_plate_counts(plates: object) -> None:
    with pytest.raises(OrigamiError, match="perfect square"):
        n_from_plates(plates)


@pytest.mark.parametrize("plates,n", [(1, 1), (4, 2), ("9", 3), (9.0, 3), (400, 20)])
def test_plate_counts(plates: object, n: int) -> None:
    assert n_from_plates(plates) == n


@pytest.mark.parametrize("n", [0, -1, 21, 2.0, "3"])
def test_bad_n(n: object) -> None:
    with pytest.raises(OrigamiError, match=r"1\.\.20"):
        lattice(n)  # type: ignore[arg-type]


@pytest.mark.parametrize("p", [-1, 4, 1.5, "0"])
def test_bad_pattern(p: object) -> None:
    with pytest.raises(OrigamiError, match=r"0\.\.3"):
        check_pattern(3, p)


def test_pattern_bits_are_rows() -> None:
    lat = lattice(4)
    for p in range(8):
        tents = lat.tents(p)
        for i, r in enumerate(lat.rhombus_row):
            assert tents[i] == (1 if (p >> r) & 1 else -1)


@pytest.mark.parametrize("n", range(2, 9))
def test_mv_rule_matches_kinematics(n: int) -> None:
    """The combinatorial M/V rule equals the fold-angle signs of the closed form near flat."""
    lat = lattice(n)
    for p in range(pattern_count(n)):
        mv = lat.mv_assignment(p)
        assert np.all(mv != 0)
        assert np.array_equal(mv, measured_mv(n, p)), p


def test_mirror_patterns_flip_every_crease() -> None:
    lat = lattice(5)
    for p in range(16):
        assert np.array_equal(lat.mv_assignment(p), -lat.mv_assignment(15 ^ p))
