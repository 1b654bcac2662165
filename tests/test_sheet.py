"""FOLD crease patterns in: reading files as tools write them, refusing what is not a crease
pattern with one line, and the generators' round trip (read back by npm fold too)."""

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from conftest import fold_library_counts

from origami_sim import OrigamiError
from origami_sim.app.cli import main
from origami_sim.patterns.generators import hypar, miura, single_vertex, square_twist
from origami_sim.patterns.sheet import Sheet, read_fold


def _write(tmp: Path, doc: Any, name: str = "x.fold") -> Path:
    p = tmp / name
    p.write_text(doc if isinstance(doc, str) else json.dumps(doc))
    return p


def _square(split: str = "F") -> dict[str, Any]:
    """A unit square split along a diagonal (assignment ``split``)."""
    return {
        "vertices_coords": [[0, 0], [1, 0], [1, 1], [0, 1]],
        "edges_vertices": [[0, 1], [1, 2], [2, 3], [3, 0], [0, 2]],
        "edges_assignment": ["B", "B", "B", "B", split],
        "faces_vertices": [[0, 1, 2], [0, 2, 3]],
    }


def _cycles(faces: tuple[tuple[int, ...], ...]) -> list[tuple[int, ...]]:
    """Faces as cycles starting at their smallest vertex, sorted (order-free comparison)."""
    out = []
    for f in faces:
        k = f.index(min(f))
        out.append(f[k:] + f[:k])
    return sorted(out)


def _same(a: Sheet, b: Sheet) -> None:
    assert np.allclose(a.vertices, b.vertices) and np.array_equal(a.edges, b.edges)
    assert a.assignment == b.assignment and _cycles(a.faces) == _cycles(b.faces)


@pytest.mark.parametrize(
    "sheet",
    [
        miura(4, 3, 70.0),
        miura(2, 5, 45.0, 1.5, 0.7),
        single_vertex([100, 80, 100, 80], "MMMV"),
        square_twist(20.0, 2.5),
    ],
    ids=["miura4x3", "miura2x5", "vertex4", "square_twist"],
)
def test_generators_round_trip(sheet: Sheet, tmp_path: Path) -> None:
    path = tmp_path / "p.fold"
    sheet.write(path)
    _same(read_fold(path), sheet)
    # Without faces_vertices the reader builds the same faces from the planar graph.
    doc = json.loads(path.read_text())
    del doc["faces_vertices"]
    _same(read_fold(_write(tmp_path, doc, "nofaces.fold")), sheet)
    # And the FOLD reference library rebuilds the same faces and reads the same M/V.
    faces, m, v = fold_library_counts(path)
    assert faces == len(sheet.faces)
    assert (m, v) == (sheet.assignment.count("M"), sheet.assignment.count("V"))


def test_miura_is_maekawa_at_every_interior_vertex() -> None:
    s = miura(5, 4)
    deg: dict[int, list[str]] = {}
    for (a, b), asg in zip(s.edges.tolist(), s.assignment, strict=True):
        for v in (a, b):
            deg.setdefault(v, []).append(asg)
    interior = [v for v, asgs in deg.items() if "B" not in asgs]
    assert len(interior) == 4 * 3
    for v in interior:
        assert abs(deg[v].count("M") - deg[v].count("V")) == 2
    assert len(s.plates()) == 20 and all(len(f) == 4 for f in s.faces)


def test_origami_simulator_export_in_the_xz_plane(tmp_path: Path) -> None:
    """3D coordinates in the x-z plane with ~1e-5 noise and frame_classes foldedForm: read
    as the flat crease pattern it is."""
    rng = np.random.default_rng(0)
    doc = _square("V")
    doc["vertices_coords"] = [
        [x, -8e-6 + 1e-5 * rng.standard_normal(), -y] for x, y in doc["vertices_coords"]
    ]
    doc["frame_classes"] = ["foldedForm"]
    doc["edges_foldAngle"] = [None, None, None, None, 90]
    s = read_fold(_write(tmp_path, doc))
    assert np.allclose(
        np.abs(s.vertices - s.vertices[0]), [[0, 0], [1, 0], [1, 1], [0, 1]], atol=1e-4
    )
    assert s.fold_angle[4] == 90 and np.isnan(s.fold_angle[:4]).all()
    assert s.creases.tolist() == [4]


def test_f_edges_make_one_plate_and_frames_inherit(tmp_path: Path) -> None:
    assert len(read_fold(_write(tmp_path, _square("F"))).plates()) == 1
    assert len(read_fold(_write(tmp_path, _square("M"))).plates()) == 2
    doc = _square("M")
    doc["file_frames"] = [
        {"frame_inherit": True, "frame_parent": 0, "edges_assignment": ["B", "B", "B", "B", "V"]}
    ]
    assert read_fold(_write(tmp_path, doc), frame=1).assignment[4] == "V"
    # Two levels: frame 2 keeps frame 1's assignment and the file's coordinates.
    doc["file_frames"].append({"frame_inherit": True, "frame_parent": 1, "file_title": "two"})
    two = read_fold(_write(tmp_path, doc), frame=2)
    assert two.assignment[4] == "V" and two.title == "two" and len(two.vertices) == 4
    doc["file_frames"].pop()
    with pytest.raises(OrigamiError, match="frame 2 does not exist"):
        read_fold(_write(tmp_path, doc), frame=2)


def _bad_cases() -> list[tuple[str, Any, str]]:
    def sq(**over: Any) -> dict[str, Any]:
        return {**_square("M"), **over}

    folded = sq(vertices_coords=[[0, 0, 0], [1, 0, 0], [1, 1, 0.5], [0, 1, 0]])
    two = {
        "vertices_coords": [[0, 0], [1, 0], [0, 1], [3, 0], [4, 0], [3, 1]],
        "edges_vertices": [[0, 1], [1, 2], [2, 0], [3, 4], [4, 5], [5, 3]],
        "edges_assignment": ["B"] * 6,
    }
    return [
        ("not json", "{oops", "neither JSON nor SVG"),
        ("not fold", {"hello": 1}, "needs vertices_coords and edges_vertices"),
        ("folded", folded, "not flat"),
        ("nan", sq(vertices_coords=[[0, 0], [1, 0], [float("nan"), 1], [0, 1]]), "NaN"),
        ("coincident", sq(vertices_coords=[[0, 0], [1, 0], [1, 0], [0, 1]]), "coincide"),
        ("zero edge", sq(edges_vertices=[[0, 1], [1, 2], [2, 3], [3, 3], [0, 2]]), "zero length"),
        (
            "duplicate edge",
            sq(edges_vertices=[[0, 1], [1, 2], [2, 3], [3, 0], [1, 0]]),
            "join the same vertices",
        ),
        ("assignment", sq(edges_assignment=["B", "B", "B", "B", "X"]), "valid: B, M, V, F, U, C"),
        (
            "unused edge",
            {
                **sq(),
                "vertices_coords": [[0, 0], [1, 0], [1, 1], [0, 1], [5, 5]],
                "edges_vertices": [[0, 1], [1, 2], [2, 3], [3, 0], [0, 2], [2, 4]],
                "edges_assignment": ["B"] * 4 + ["M", "B"],
            },
            "used by no face",
        ),
        ("three faces", sq(faces_vertices=[[0, 1, 2], [0, 2, 3], [2, 0, 1]]), "faces"),
        ("not simple", sq(faces_vertices=[[0, 2, 1, 3]]), "not"),
        (
            "same side",
            {
                "vertices_coords": [[0, 0], [1, 0], [1, 1], [0.6, 0.2]],
                "edges_vertices": [[0, 1], [1, 2], [2, 0], [2, 3], [3, 0]],
                "edges_assignment": ["B", "B", "M", "B", "B"],
                "faces_vertices": [[0, 1, 2], [0, 2, 3]],
            },
            "overlap",
        ),
        ("pieces", two, "not connected: 2 pieces"),
        ("angle strings", sq(edges_foldAngle=[None] * 4 + ["-180"]), "not a number"),
        ("angle huge", sq(edges_foldAngle=[None] * 4 + [1e9]), "outside -180..180"),
        ("angle bool", sq(edges_foldAngle=[None] * 4 + [True]), "not a number"),
        ("angles not a list", sq(edges_foldAngle="M"), "one angle per edge"),
        ("assignment string", sq(edges_assignment="BBBBM"), "must be a list"),
        ("frames string", sq(file_frames="frames"), "file_frames must be a list"),
        (
            "parent missing",
            sq(file_frames=[{"frame_inherit": True, "frame_parent": 7}]),
            "frame_parent 7 does not exist",
        ),
        (
            "parent loop",
            sq(file_frames=[{"frame_inherit": True, "frame_parent": 1}]),
            "frame_parent chain returns",
        ),
        ("face strings", sq(faces_vertices=[["0", "1", "2"], [0, 2, 3]]), "faces_vertices must"),
        (
            "layers",
            {
                **two,
                "vertices_coords": [[0, 0], [1, 0], [0, 1], [0.2, 0.2], [1.2, 0.2], [0.2, 1.2]],
            },
            "faces 0 and 1 overlap",
        ),
    ]


@pytest.mark.parametrize("name,doc,needle", _bad_cases(), ids=[c[0] for c in _bad_cases()])
def test_bad_files_are_one_line_errors(
    name: str, doc: Any, needle: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _write(tmp_path, doc)
    with pytest.raises(OrigamiError, match=needle):
        read_fold(path)
    assert main(["pattern", "check", str(path)]) == 2
    err = capsys.readouterr().err
    assert needle.split(":")[0] in err and err.count("\n") == 1


def test_component_picks_a_piece(tmp_path: Path) -> None:
    doc = next(d for name, d, _ in _bad_cases() if name == "pieces")
    s = read_fold(_write(tmp_path, doc), component=1)
    assert len(s.vertices) == 3 and len(s.faces) == 1 and s.vertices[:, 0].min() == 3


def test_pattern_cli_writes_and_checks(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "miura.fold"
    assert main(["pattern", "miura", "--cols", "3", "--rows", "2", "-o", str(out), "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["faces"] == 6 and s["plates"] == 6 and s["face_sides"] == [4] and out.is_file()
    for kind, faces in (("square-twist", 9), ("hypar", 16), ("map", 16),
                        ("hypar --triangulated", 28)):  # fmt: skip
        assert main(["pattern", *kind.split(), "--json"]) == 0
        got = json.loads(capsys.readouterr().out)
        assert got["faces"] == faces and got["title"], (kind, got)
    for args, needle in (
        (["pattern", "square-twist", "--twist", "50"], "(0, 45)"),
        (["pattern", "miura", "--angle", "95"], "(0, 90)"),
        (["pattern", "vertex", "--sectors", "90,90,90"], "add up to 360"),
        (["pattern", "vertex", "--sectors", "90,90,90,90", "--assign", "MMQ"], "--assign"),
        (["pattern", "check"], "needs a FOLD or SVG file"),
    ):
        assert main(args) == 2
        err = capsys.readouterr().err
        assert needle in err and err.count("\n") == 1, err


def test_pattern_lattice_writes_the_lattice_as_a_crease_pattern(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`pattern lattice`: the lattice's sheet as FOLD (its crease names kept), which reads back
    as the same pattern here and in the FOLD reference library (faces rebuilt, M/V counted)."""
    from origami_sim.patterns.trilattice import lattice, lattice_sheet

    out = tmp_path / "l16.fold"
    assert main(["pattern", "lattice", "--plates", "16", "--pattern", "5", "-o", str(out)]) == 0
    assert "16-plate lattice, pattern 5" in capsys.readouterr().out
    back, sheet = read_fold(out), lattice_sheet(4, 5)
    _same(back, sheet)
    assert back.edge_names == sheet.edge_names and back.base_faces == sheet.base_faces
    mv = lattice(4).mv_assignment(5)
    assert main(["pattern", "lattice", "--plates", "10"]) == 2
    assert "perfect square" in capsys.readouterr().err
    faces, m, v = fold_library_counts(out)
    assert faces == 16 and (m, v) == (int((mv < 0).sum()), int((mv > 0).sum()))


@pytest.mark.parametrize("twist", [10.0, 30.0, 44.0])
def test_the_square_twist_is_flat_foldable_at_every_vertex(twist: float) -> None:
    """Every interior vertex has degree 4, sectors 90 - twist, 90, 90 + twist, 90 (Kawasaki:
    the alternate sums are 180°), three mountains and a valley (Maekawa), and its smallest
    sector lies between a mountain and a valley (big-little-big): flat-foldable vertex by
    vertex, with the pleats leaving through the sheet's sides."""
    s = square_twist(twist, 3.0)
    P = s.vertices
    star: dict[int, list[tuple[float, str]]] = {}
    for (a, b), asg in zip(s.edges.tolist(), s.assignment, strict=True):
        for u, w in ((a, b), (b, a)):
            d = P[w] - P[u]
            star.setdefault(u, []).append((math.atan2(d[1], d[0]), asg))
    interior = {v: sorted(e) for v, e in star.items() if all(g != "B" for _, g in e)}
    assert len(interior) == 4 and np.abs(P[list(interior)]).max() == pytest.approx(1.0)
    for rays in interior.values():
        ang = [r[0] for r in rays]
        sectors = np.degrees(np.diff([*ang, ang[0] + 2 * math.pi]))
        assert sorted(sectors) == pytest.approx(sorted([90 - twist, 90, 90 + twist, 90]))
        assert sectors[0] + sectors[2] == pytest.approx(180.0)
        kinds = [r[1] for r in rays]
        assert sorted(kinds) == ["M", "M", "M", "V"]
        k = int(np.argmin(sectors))
        assert {kinds[k], kinds[(k + 1) % 4]} == {"M", "V"}
    assert len(s.faces) == 9 and np.abs(P).max() == pytest.approx(3.0)


@pytest.mark.parametrize(
    ("kw", "needle"),
    [({"twist": 0.0}, "twist"), ({"twist": 45.0}, r"twist must be in \(0, 45\)"),
     ({"size": 1.0}, "size must exceed")],
)  # fmt: skip
def test_bad_square_twists_are_refused(kw: dict[str, float], needle: str) -> None:
    with pytest.raises(OrigamiError, match=needle):
        square_twist(**kw)


def test_the_square_twist_is_a_generator_flag_everywhere(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """`--square-twist DEG` names the pattern wherever a crease pattern is accepted, as
    `--miura` does, and only one pattern at a time."""
    args = ["analyze", "--square-twist", "20", "--panels", "compliant", "--fold-percent", "0.2",
            "--fold-steps", "2", "--json"]  # fmt: skip
    assert main(args) == 0
    got = json.loads(capsys.readouterr().out)
    assert "square twist, 20°" in json.dumps(got, ensure_ascii=False)
    assert main(["simulate", "--square-twist", "30", "--miura", "2x2"]) == 2
    err = capsys.readouterr().err
    assert "give one crease pattern: --miura or --square-twist" in err


def test_the_triangulated_hypar_is_origami_simulators() -> None:
    """hypar(triangulated=True): each ring's trapezoids split by U diagonals from two
    opposite outer corners, the pair alternating ring to ring (as Origami Simulator's
    hypar.svg); the creases and their targets are the plain hypar's."""
    plain, tri = hypar(4), hypar(4, triangulated=True)
    assert tri.assignment.count("U") == 2 * 2 * 3 and "U" not in plain.assignment
    assert len(tri.faces) == 28 and all(len(f) == 3 for f in tri.faces)
    for a in "MVB":
        assert tri.assignment.count(a) == plain.assignment.count(a)
    P = tri.vertices
    corners = []
    for e in np.nonzero(np.array(tri.assignment) == "U")[0]:
        a, b = tri.edges[e]
        outer = a if np.abs(P[a]).max() > np.abs(P[b]).max() else b
        corners.append((round(float(np.abs(P[outer]).max()), 6), tuple(np.sign(P[outer]))))
    outermost = {c for r, c in corners if r == 1.0}
    assert outermost == {(-1.0, 1.0), (1.0, -1.0)}
    assert {c for r, c in corners if r == 0.75} == {(1.0, 1.0), (-1.0, -1.0)}
