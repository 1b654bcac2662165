"""SVG crease patterns in: every element type and style form of Origami Simulator's
convention, drawn here by hand as Inkscape, Illustrator and Origami Simulator write them; the
planar graph (merging, splitting, holes, cuts); every error path; the round trip to FOLD (read
back by npm fold too)."""

import json
import math
from collections import Counter
from pathlib import Path

import numpy as np
import pytest
from conftest import fold_library_counts

from origami_sim import OrigamiError
from origami_sim.app.cli import main
from origami_sim.patterns.read import read_pattern
from origami_sim.patterns.sheet import Sheet, read_fold
from origami_sim.patterns.svg import read_svg

HEAD = '<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100">'


def _svg(tmp: Path, body: str, name: str = "cp.svg", head: str = HEAD) -> Path:
    p = tmp / name
    p.write_text(f'<?xml version="1.0" encoding="UTF-8"?>\n{head}\n{body}\n</svg>\n')
    return p


def _border(style: str = 'stroke="black" fill="none"') -> str:
    return f'<rect x="0" y="0" width="100" height="100" {style}/>'


def _creases(s: Sheet) -> dict[str, list[float | None]]:
    """Crease assignments with their target angles [deg] (None: no target), order-free."""
    out: dict[str, list[float | None]] = {}
    for a, t in zip(s.assignment, s.fold_angle.tolist(), strict=True):
        if a != "B":
            out.setdefault(a, []).append(None if math.isnan(t) else round(t, 6))
    return {k: sorted(v, key=lambda x: -1e9 if x is None else x) for k, v in out.items()}


# -- element types ---------------------------------------------------------------------------

ELEMENTS = {
    "line": '<line x1="0" y1="50" x2="100" y2="50" stroke="#ff0000"/>',
    "path absolute": '<path d="M 0 50 L 100 50" stroke="#ff0000" fill="none"/>',
    "path H": '<path d="M0,50H100" stroke="#ff0000"/>',
    "path relative": '<path d="m 0,50 l 50,0 h 50" stroke="#ff0000"/>',
    "polyline": '<polyline points="0,50 40,50 100,50" stroke="#ff0000" fill="none"/>',
    "straight cubic": '<path d="M0 50 C 20 50 80 50 100 50" stroke="#ff0000"/>',
}


@pytest.mark.parametrize("body", ELEMENTS.values(), ids=list(ELEMENTS))
def test_each_element_type_draws_one_crease(body: str, tmp_path: Path) -> None:
    s = read_svg(_svg(tmp_path, _border() + body))
    assert len(s.faces) == 2 and _creases(s) == {"M": [-180.0]}
    assert Counter(s.assignment)["B"] == 6  # the border split where the crease meets it


def test_polygon_and_path_borders_with_vertical_creases(tmp_path: Path) -> None:
    body = (
        '<polygon points="0,0 100,0 100,100 0,100" stroke="#000" fill="#fff"/>'
        '<path d="M 50 0 V 100" stroke="#00f"/>'
        '<path d="M25,0v100 M75,0 75,100" stroke="#ff00ff"/>'
    )
    s = read_svg(_svg(tmp_path, body))
    assert len(s.faces) == 4
    assert _creases(s) == {"V": [180.0], "U": [None, None]}


# -- style forms -----------------------------------------------------------------------------

STYLES = {
    "attribute hex": ('stroke="#0000ff" opacity="0.5"', 90.0),
    "short hex": ('stroke="#00F" stroke-opacity="0.5"', 90.0),
    "colour name": ('stroke="blue"', 180.0),
    "rgb()": ('stroke="rgb(0, 0, 255)" opacity="0.25"', 45.0),
    "inkscape style": ('style="fill:none;stroke:#0000ff;stroke-opacity:0.5;stroke-width:1"', 90.0),
    "style opacity": ('style="stroke:#0000ff;opacity:0.5"', 90.0),
    "both opacities": ('stroke="#0000ff" opacity="0.5" stroke-opacity="0.5"', 45.0),
    "css class": ('class="valley"', 90.0),
}


@pytest.mark.parametrize(("style", "target"), STYLES.values(), ids=list(STYLES))
def test_each_style_form_gives_the_assignment_and_target(
    style: str, target: float, tmp_path: Path
) -> None:
    css = "<style>.valley { stroke: #0000FF; stroke-opacity: 0.5 }</style>"
    s = read_svg(
        _svg(tmp_path, css + _border() + f'<line x1="50" y1="0" x2="50" y2="100" {style}/>')
    )
    assert _creases(s) == {"V": [target]}


def test_group_transforms_and_inherited_strokes(tmp_path: Path) -> None:
    """Lines inside transformed groups land where they are drawn; a group's stroke is its
    children's; the sheet is the drawing seen on screen (y up, so (x, -y))."""
    body = (
        '<g transform="translate(10,20)"><g transform="scale(2)">'
        '<rect width="50" height="50" stroke="black" fill="none"/>'
        '<g stroke="red"><line x1="0" y1="0" x2="50" y2="50"/></g>'
        "</g></g>"
        '<line x1="10" y1="120" x2="110" y2="20" transform="matrix(1 0 0 1 0 0)" '
        'stroke="#ffff00"/>'
    )
    s = read_svg(_svg(tmp_path, body, head='<svg xmlns="http://www.w3.org/2000/svg">'))
    lo, hi = s.vertices.min(axis=0), s.vertices.max(axis=0)
    assert np.allclose(lo, [10, -120]) and np.allclose(hi, [110, -20])
    # The diagonal and the yellow line cross at the square's centre: two pieces each.
    assert _creases(s) == {"M": [-180.0] * 2, "F": [0.0] * 2} and len(s.faces) == 4
    rot = read_svg(
        _svg(tmp_path, '<g transform="rotate(90 50 50)">' + _border() + ELEMENTS["line"] + "</g>")
    )
    m = rot.edges[rot.assignment.index("M")]
    assert np.allclose(rot.vertices[m, 0], 50.0)  # the horizontal crease turned vertical


def test_green_cut_yellow_facet_and_a_hole(tmp_path: Path) -> None:
    """A square hole (black, inside the sheet) is no face; a slit (green) from the border to
    it keeps its two sides apart; a yellow line is a facet edge with target 0 (its two faces
    one plate); red lines from the border to the hole split the ring into simple faces."""
    body = (
        _border()
        + '<rect x="40" y="40" width="20" height="20" stroke="black" fill="none"/>'
        + '<path d="M0 50H40 M60 50H100" stroke="red"/>'
        + '<line x1="50" y1="0" x2="50" y2="40" stroke="lime"/>'
        + '<line x1="50" y1="60" x2="50" y2="100" stroke="#ffff00"/>'
    )
    s = read_svg(_svg(tmp_path, body))
    assert _creases(s) == {"C": [None], "M": [-180.0] * 2, "F": [0.0]}
    area = sum(abs(_area(s.vertices[list(f)])) for f in s.faces)
    assert len(s.faces) == 4 and area == pytest.approx(100 * 100 - 20 * 20)
    assert len(s.plates()) == 3  # the F edge joins the two lower faces
    green = s.edges[s.assignment.index("C")]
    owners = [f for f in s.faces if set(green.tolist()) <= set(f)]
    assert len(owners) == 2  # the slit has paper on both sides


def _area(P: np.ndarray) -> float:
    x, y = P[:, 0], P[:, 1]
    return 0.5 * float(x @ np.roll(y, -1) - y @ np.roll(x, -1))


# -- the planar graph ------------------------------------------------------------------------


def test_crossings_t_junctions_near_misses_and_pieces(tmp_path: Path) -> None:
    """Two diagonals cross (one vertex); a line that stops 0.05 short of the border (under
    the 2e-3 x 100 = 0.2 tolerance) meets it; a line drawn as two collinear pieces is one
    crease; a crease drawn again over the border is the border."""
    body = (
        _border()
        + '<line x1="0" y1="0" x2="100" y2="100" stroke="red"/>'
        + '<line x1="100" y1="0" x2="0" y2="100" stroke="red"/>'
        + '<line x1="50" y1="0.05" x2="50" y2="30" stroke="blue"/>'
        + '<line x1="50" y1="30" x2="50" y2="50" stroke="blue"/>'
        + '<line x1="0" y1="0" x2="100" y2="0" stroke="blue"/>'
    )
    s = read_svg(_svg(tmp_path, body))
    assert len(s.vertices) == 6  # 4 corners, the centre, the top's midpoint
    assert _creases(s) == {"M": [-180.0] * 4, "V": [180.0]}
    assert len(s.faces) == 5


def test_a_dangling_line_is_dropped(tmp_path: Path) -> None:
    body = _border() + ELEMENTS["line"] + '<line x1="30" y1="20" x2="30" y2="40" stroke="red"/>'
    s = read_svg(_svg(tmp_path, body))
    assert _creases(s) == {"M": [-180.0]} and len(s.faces) == 2


def test_merge_tolerance_is_relative_to_the_drawing(tmp_path: Path) -> None:
    """The same drawing at 1000x scale reads the same (the tolerance scales with it)."""
    body = _border() + '<line x1="50" y1="0.05" x2="50" y2="100" stroke="blue"/>'
    big = body.replace('width="100" height="100"', 'width="100000" height="100000"').replace(
        'x1="50" y1="0.05" x2="50" y2="100"', 'x1="50000" y1="50" x2="50000" y2="100000"'
    )
    a = read_svg(_svg(tmp_path, body, "a.svg"))
    b = read_svg(_svg(tmp_path, big, "b.svg", head='<svg xmlns="http://www.w3.org/2000/svg">'))
    assert len(a.faces) == len(b.faces) == 2 and np.allclose(a.vertices * 1000, b.vertices)
    tight = read_svg(_svg(tmp_path, body, "c.svg"), merge_tol=1e-5)
    assert len(tight.faces) == 1 and "V" not in tight.assignment  # the crease dangles: dropped


# -- errors ----------------------------------------------------------------------------------

BAD = {
    "unknown colour": (
        _border() + '<line x1="0" y1="50" x2="100" y2="50" stroke="#123456"/>'
        '<line x1="50" y1="0" x2="50" y2="100" stroke="#123456"/>',
        "strokes of no meaning: #123456 (2 elements)",
    ),
    "curve": (
        _border() + '<path d="M0 50 C 30 10 70 90 100 50" stroke="red"/>',
        "curves are not crease lines: path (CubicBezier)",
    ),
    "arc": (_border() + '<path d="M0 50 A 50 50 0 0 1 100 50" stroke="red"/>', "Arc"),
    "circle": (_border() + '<circle cx="50" cy="50" r="10" stroke="red"/>', "circle"),
    "no lines": ('<rect width="10" height="10" fill="red"/>', "no stroked lines"),
    "mountain on valley": (
        _border() + ELEMENTS["line"] + '<line x1="0" y1="50" x2="100" y2="50" stroke="blue"/>',
        "two creases lie on one line",
    ),
    "open border": ('<path d="M0 0 H100 V100" stroke="black"/>', "no face"),
}


@pytest.mark.parametrize(("body", "needle"), BAD.values(), ids=list(BAD))
def test_bad_drawings_are_one_line_errors(
    body: str, needle: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _svg(tmp_path, body)
    with pytest.raises(OrigamiError, match=needle.split("(")[0].strip()):
        read_pattern(path)
    assert main(["pattern", "check", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and str(path) in err, err


def test_broken_xml_and_frames(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    broken = tmp_path / "broken.svg"
    broken.write_text("<svg xmlns='http://www.w3.org/2000/svg'><line x1='0' ")
    assert main(["analyze", "--svg", str(broken)]) == 2
    assert "cannot read" in capsys.readouterr().err
    good = _svg(tmp_path, _border() + ELEMENTS["line"])
    assert main(["analyze", "--fold", str(good), "--frame", "1"]) == 2
    assert "has no frames" in capsys.readouterr().err


# -- round trip and the pipeline -------------------------------------------------------------


def _bird_base(tmp: Path) -> Path:
    """The bird base as Origami Simulator's library draws it: inexact coordinates (292 for
    500·(√2 − 1)·√2/√2...), lines ending on other lines' interiors, opacity 0.5 diagonals."""
    lines = [
        ("FF0000", (0, 0, 0, -292)), ("FF0000", (0, 0, -292, 0)), ("FF0000", (0, 0, 292, 0)),
        ("FF0000", (0, 0, 0, 292)), ("FF0000", (-500, -500, 0, -292)),
        ("FF0000", (-500, -500, -292, 0)), ("FF0000", (500, -500, 0, -292)),
        ("FF0000", (-500, 500, -292, 0)), ("FF0000", (500, 500, 292, 0)),
        ("FF0000", (500, 500, 0, 292)), ("FF0000", (500, -500, 292, 0)),
        ("FF0000", (-500, 500, 0, 292)), ("FF00FF", (-292, 0, 0, -292)),
        ("FF00FF", (0, -292, 146, -146)), ("FF00FF", (-292, 0, -146, 146)),
        ("FF00FF", (292, 0, 0, 292)), ("FF00FF", (292, 0, 146, -146)),
        ("FF00FF", (0, 292, -146, 146)), ("0000FF", (0, -292, 0, -500)),
        ("0000FF", (-292, 0, -500, 0)), ("0000FF", (292, 0, 500, 0)),
        ("0000FF", (0, 292, 0, 500)),
    ]  # fmt: skip
    body = ['<rect x="-500" y="-500" fill="#FFFFFF" stroke="#000000" width="1000" height="1000"/>']
    body += [
        f'<line stroke="#{c}" x1="{a}" y1="{b}" x2="{x}" y2="{y}"/>' for c, (a, b, x, y) in lines
    ]
    for x, y in ((-500, -500), (500, 500), (500, -500), (-500, 500)):
        body.append(f'<line opacity="0.5" stroke="#0000FF" x1="0" y1="0" x2="{x}" y2="{y}"/>')
    head = '<svg xmlns="http://www.w3.org/2000/svg" viewBox="-600 -600 1200 1200">'
    return _svg(tmp, "\n".join(body), "birdBase.svg", head=head)


def test_bird_base_reads_as_origami_simulator_builds_it(tmp_path: Path) -> None:
    s = read_svg(_bird_base(tmp_path))
    assert (len(s.vertices), len(s.edges), len(s.faces)) == (17, 40, 24)
    assert Counter(s.assignment) == {"M": 12, "V": 12, "B": 8, "U": 8}
    assert Counter(s.fold_angle[np.isfinite(s.fold_angle)].tolist()) == {
        -180.0: 12,
        180.0: 4,
        90.0: 8,
    }


def test_convert_round_trip_and_the_fold_library(tmp_path: Path) -> None:
    """pattern convert writes FOLD (assignments, targets from the opacities, faces) that reads
    back to the same pattern, here and in the FOLD reference library."""
    src = _bird_base(tmp_path)
    out = tmp_path / "bird.fold"
    assert main(["pattern", "convert", str(src), "-o", str(out), "--json"]) == 0
    a, b = read_svg(src), read_fold(out)
    assert np.allclose(a.vertices, b.vertices) and np.array_equal(a.edges, b.edges)
    assert a.assignment == b.assignment and a.faces == b.faces
    assert np.array_equal(np.isnan(a.fold_angle), np.isnan(b.fold_angle))
    assert np.allclose(
        a.fold_angle[np.isfinite(a.fold_angle)], b.fold_angle[np.isfinite(b.fold_angle)]
    )
    doc = json.loads(out.read_text())
    assert doc["edges_foldAngle"].count(90.0) == 8
    assert fold_library_counts(out) == [24, 12, 12]


def test_convert_needs_an_output_and_refuses_nothing_else(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    src = _svg(tmp_path, _border() + ELEMENTS["line"])
    assert main(["pattern", "convert", str(src)]) == 2
    assert "needs -o" in capsys.readouterr().err
    assert not list(tmp_path.glob("*.fold"))


def test_an_svg_runs_where_a_fold_file_does(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """analyze --svg and --fold FILE.svg (by content, whatever the name) give the same answer."""
    src = _svg(tmp_path, _border() + ELEMENTS["line"], name="drawing.txt")
    assert main(["analyze", "--svg", str(src), "--json"]) == 0
    a = json.loads(capsys.readouterr().out)
    assert main(["analyze", "--fold", str(src), "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == a
    assert a["creases"] == 1 and a["dof"] == {"flat": 1, "folded": 1} and a["rigidly_foldable"]
    assert a["drive"]["targets_deg"] == [-180.0] and a["title"] == "drawing"
