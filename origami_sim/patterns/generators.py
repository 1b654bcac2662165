"""Parametric crease patterns users reach for, as :class:`~origami_sim.patterns.sheet.Sheet` (and
FOLD).

* :func:`miura` — Miura-ori: ``cols`` x ``rows`` parallelogram cells (quads, one rigid plate
  each) with sector angle γ and sides a (along the straight crease lines) and b (along the
  zigzags). The zigzag lines alternate mountain / valley; along each straight line the
  assignment alternates at every vertex, shifted by one from row to row, so each interior
  vertex has three creases of one kind and one of the other (Maekawa).
* :func:`waterbomb` — the waterbomb tessellation: rows of waterbomb bases, every other row
  shifted by half a base.
* :func:`single_vertex` — one degree-k vertex: k sectors with the given angles around it,
  each a triangular plate out to a rim at distance 1.
* :func:`hypar` — the pleated hyperbolic paraboloid: concentric squares and their diagonals;
  not rigidly foldable (it folds by bending its panels), the classic test of compliant models.
* :func:`square_twist` — the square twist: a central square and four pleats leaving it at a
  twist angle; flat-foldable at every vertex, not rigidly foldable, bistable.
* :func:`map_fold` — a map's fold: a ``cols`` x ``rows`` grid of square panels, straight
  creases one way alternating valley / mountain, the crossing lines alternating at every
  crease they cross (each vertex three of one kind, one of the other: flat-foldable). Folded
  one line at a time, never all at once: not rigidly foldable (every vertex is two straight
  creases crossing at right angles, which fold one line at a time).

Pure NumPy, like the rest of the pattern layer.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from origami_sim.errors import OrigamiError
from origami_sim.patterns.sheet import Sheet, sheet_from_graph


def _positive_int(what: str, v: object, hi: int) -> int:
    if isinstance(v, bool) or not isinstance(v, int) or not 1 <= v <= hi:
        raise OrigamiError(f"{what} must be an integer in 1..{hi}, got {v!r}")
    return v


def _positive(what: str, v: object) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not (math.isfinite(v) and v > 0):
        raise OrigamiError(f"{what} must be a positive number, got {v!r}")
    return float(v)


def miura(cols: int, rows: int, angle: float = 60.0, a: float = 1.0, b: float = 1.0) -> Sheet:
    """Miura-ori of ``cols`` x ``rows`` cells; ``angle`` = sector angle γ in (0, 90) [deg]."""
    cols = _positive_int("--cols", cols, 200)
    rows = _positive_int("--rows", rows, 200)
    a, b = _positive("--a", a), _positive("--b", b)
    if not (isinstance(angle, (int, float)) and 0 < angle < 90):
        raise OrigamiError(f"--angle (the sector angle) must be in (0, 90) degrees, got {angle!r}")
    g = math.radians(angle)
    # Vertex (i, j): row j is a straight crease line; column i zigzags from row to row.
    V = np.array(
        [
            [i * a + (j % 2) * b * math.cos(g), j * b * math.sin(g)]
            for j in range(rows + 1)
            for i in range(cols + 1)
        ]
    )

    def vid(i: int, j: int) -> int:
        return j * (cols + 1) + i

    edges, asg = [], []
    for j in range(rows + 1):  # straight lines
        for i in range(cols):
            edges.append((vid(i, j), vid(i + 1, j)))
            boundary = j in (0, rows)
            # The odd crease of a vertex bounds its two small sectors (γ): the straight crease
            # on the side the zigzags lean to, so the sign alternates with i + j.
            asg.append("B" if boundary else "M" if (i + j) % 2 == 1 else "V")
    for j in range(rows):  # zigzag lines
        for i in range(cols + 1):
            edges.append((vid(i, j), vid(i, j + 1)))
            boundary = i in (0, cols)
            asg.append("B" if boundary else "M" if i % 2 == 0 else "V")
    faces = [
        (vid(i, j), vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1))
        for j in range(rows)
        for i in range(cols)
    ]
    return Sheet(
        V,
        np.array(edges, dtype=np.intp),
        tuple(asg),
        np.full(len(edges), np.nan),
        tuple(faces),
        tuple(f"e{k}" for k in range(len(edges))),
        f"Miura-ori {cols}x{rows}, sector angle {angle:g}°",
    )


def single_vertex(sectors: list[float], assignment: str | None = None) -> Sheet:
    """One degree-k vertex with sector angles [deg] summing to 360, creases M/V/U per
    ``assignment`` (one letter per crease, counter-clockwise from +x; default all U)."""
    k = len(sectors)
    if k < 3:
        raise OrigamiError(f"a vertex needs at least 3 sectors, got {k}")
    for s in sectors:
        if not (isinstance(s, (int, float)) and 0 < s < 180):
            raise OrigamiError(f"sector angles must be in (0, 180) degrees, got {s!r}")
    if abs(sum(sectors) - 360.0) > 1e-9:
        raise OrigamiError(f"sector angles must add up to 360 degrees, got {sum(sectors):g}")
    letters = "U" * k if assignment is None else assignment.upper()
    if len(letters) != k or any(c not in "MVU" for c in letters):
        raise OrigamiError(
            f"--assign needs {k} letters of M, V or U (one per crease), got {assignment!r}"
        )
    angles = np.radians(np.concatenate([[0.0], np.cumsum(sectors[:-1])]))
    V = np.vstack([[0.0, 0.0], np.stack([np.cos(angles), np.sin(angles)], axis=1)])
    edges = [(0, 1 + i) for i in range(k)] + [(1 + i, 1 + (i + 1) % k) for i in range(k)]
    asg = list(letters) + ["B"] * k
    faces = [(0, 1 + i, 1 + (i + 1) % k) for i in range(k)]
    return Sheet(
        V,
        np.array(edges, dtype=np.intp),
        tuple(asg),
        np.full(len(edges), np.nan),
        tuple(faces),
        tuple([f"c{i}" for i in range(k)] + [f"rim{i}" for i in range(k)]),
        f"degree-{k} vertex, sectors {', '.join(f'{s:g}' for s in sectors)}°",
    )


def waterbomb(cols: int, rows: int, angle: float = 45.0, width: float = 2.0) -> Sheet:
    """The waterbomb tessellation: ``rows`` rows of ``cols`` waterbomb bases, every other row
    shifted by half a base.

    A base is a rectangle ``width`` wide and width·tan(angle) tall whose centre is a degree-6
    vertex: two horizontal creases to the side midpoints (M) and four diagonals to the corners
    (V), at ``angle`` [deg] in (0, 90) from the horizontal. The horizontal lines between rows are
    mountain creases: the bottom corners of one row's bases lie on the top edges of the row
    below, where two diagonals meet the line (a degree-4 vertex with a 180° sector). Where a
    shifted row runs past the sheet's side its half base is kept.
    """
    cols = _positive_int("--cols", cols, 100)
    rows = _positive_int("--rows", rows, 100)
    width = _positive("--width", width)
    if not (isinstance(angle, (int, float)) and 0 < angle < 90):
        raise OrigamiError(
            f"--angle (diagonal to horizontal) must be in (0, 90) degrees, got {angle!r}"
        )
    half = width / 2
    height = width * math.tan(math.radians(angle))
    pts: dict[tuple[int, int], int] = {}

    def vid(x2: int, y2: int) -> int:
        # Integer coordinates in units of half a base's width and half its height.
        return pts.setdefault((x2, y2), len(pts))

    edges: dict[tuple[int, int], str] = {}

    def add(a: int, b: int, asg: str) -> None:
        key = (min(a, b), max(a, b))
        edges[key] = "B" if edges.get(key) == "B" else asg

    X2 = 2 * cols  # sheet width in half-widths
    for j in range(rows):
        yc = 2 * j + 1
        # Base centres at odd half-widths (even rows), even ones (shifted rows, half bases at
        # the sides included).
        centres = [c for c in range(X2 + 1) if (c - 1 - (j % 2)) % 2 == 0]
        for c in centres:
            for dx, dy in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                if 0 <= c + dx <= X2:
                    add(vid(c, yc), vid(c + dx, yc + dy), "V")
        line = sorted({0, X2, *centres})
        for a, b in itertools.pairwise(line):
            add(vid(a, yc), vid(b, yc), "M")
    for y2 in range(0, 2 * rows + 1, 2):
        xs = sorted(x for (x, y) in pts if y == y2)
        if 0 not in xs:
            xs = [0, *xs]
        if X2 not in xs:
            xs = [*xs, X2]
        boundary = y2 in (0, 2 * rows)
        for a, b in itertools.pairwise(xs):
            add(vid(a, y2), vid(b, y2), "B" if boundary else "M")
    for x2 in (0, X2):
        ys = sorted(y for (x, y) in pts if x == x2)
        for a, b in itertools.pairwise(ys):
            add(vid(x2, a), vid(x2, b), "B")
    order = sorted(pts, key=pts.__getitem__)
    V = np.array([[x * half, y * height / 2] for x, y in order])
    E = np.array(list(edges), dtype=np.intp)
    asg = tuple(edges.values())
    from origami_sim.patterns.sheet import _check_faces, _faces_from_graph

    faces = _check_faces("waterbomb", V, E, list(asg), _faces_from_graph(V, E, list(asg)))
    return Sheet(
        V,
        E,
        asg,
        np.full(len(E), np.nan),
        tuple(faces),
        tuple(f"e{k}" for k in range(len(E))),
        f"waterbomb {cols}x{rows}, diagonals at {angle:g}°",
    )


def hypar(rings: int = 4, triangulated: bool = False) -> Sheet:
    """The pleated hypar: ``rings`` concentric squares (half-sizes k / rings, the outermost the
    boundary) alternating valley and mountain from the outside in, and the two diagonals in
    segments alternating along their length so that every vertex keeps Maekawa's rule
    (M − V = ±2). Targets ±180°. It has no rigid folding motion with this assignment.

    ``triangulated``: every trapezoid of a ring also split by an unassigned (U) diagonal,
    as Origami Simulator draws its hypar: free hinges along which the rings' panels bend,
    from two opposite outer corners of each ring to the inner corners beside them, the pair
    of corners alternating from ring to ring."""
    rings = _positive_int("rings", rings, 50)
    if rings < 2:
        raise OrigamiError(f"rings must be at least 2 (one crease ring), got {rings}")
    pts: dict[tuple[float, float], int] = {}

    def v(x: float, y: float) -> int:
        return pts.setdefault((round(x, 12), round(y, 12)), len(pts))

    edges: list[tuple[int, int]] = []
    asg: list[str] = []
    centre = v(0.0, 0.0)
    for k in range(rings, 0, -1):
        r, q = k / rings, (k - 1) / rings
        ring = [v(r, r), v(-r, r), v(-r, -r), v(r, -r)]
        inner = [v(q, q), v(-q, q), v(-q, -q), v(q, -q)] if k > 1 else [centre] * 4
        kind = "B" if k == rings else ("M" if (rings - k) % 2 else "V")
        for i in range(4):
            edges += [(ring[i], ring[(i + 1) % 4]), (ring[i], inner[i])]
            asg += [kind, "M" if (rings - k) % 2 == 0 else "V"]
        if triangulated and k > 1:
            for c in (1, 3) if (rings - k) % 2 == 0 else (0, 2):
                edges += [(ring[c], inner[(c - 1) % 4]), (ring[c], inner[(c + 1) % 4])]
                asg += ["U", "U"]
    P = np.zeros((len(pts), 2))
    for (x, y), i in pts.items():
        P[i] = (x, y)
    fold = np.array([{"M": -180.0, "V": 180.0}.get(a, math.nan) for a in asg])
    title = f"hypar, {rings} rings" + (", triangulated" if triangulated else "")
    return sheet_from_graph(title, P, np.array(edges), asg, fold, title=title)


def square_twist(twist: float = 30.0, size: float = 3.0) -> Sheet:
    """The square twist: a central square (half-side 1) whose sides are mountains, and four
    pleats, one leaving each side at ``twist`` degrees from its outward normal (counter-
    clockwise): a valley line from the side's first corner and a mountain line from its
    second, out to a square sheet of half-side ``size``. Every vertex is flat-foldable
    (Kawasaki: its sectors are 90 - twist, 90, 90 + twist, 90; Maekawa; the smallest sector
    between a valley and a mountain), and the whole is not rigidly foldable: it twists flat by
    bending its panels, which makes it bistable (Silverberg et al., Nature Materials 14, 389
    (2015)). Targets ±180°."""
    tw = _positive("twist", twist)
    size = _positive("size", size)
    if not tw < 45.0:
        raise OrigamiError(f"twist must be in (0, 45) degrees, got {twist!r}")
    if not size > 1.0:  # (below 45° the pleats then leave through the sheet's sides)
        raise OrigamiError(f"size must exceed the central square's half-side 1, got {size!r}")
    a = math.radians(tw)

    def turn(k: int, x: float, y: float) -> tuple[float, float]:
        c, s = round(math.cos(k * math.pi / 2)), round(math.sin(k * math.pi / 2))
        return c * x - s * y, s * x + c * y

    corners = [turn(k, -1.0, -1.0) for k in range(4)]  # c_k: side k runs c_k -> c_(k+1)
    P = [list(c) for c in corners]
    edges: list[tuple[int, int]] = [(k, (k + 1) % 4) for k in range(4)]
    asg = ["M"] * 4
    for k in range(4):
        dx, dy = turn(k, math.sin(a), -math.cos(a))
        for end, kind in ((k, "V"), ((k + 1) % 4, "M")):
            x, y = P[end]
            tx = (math.copysign(size, dx) - x) / dx if dx else math.inf
            ty = (math.copysign(size, dy) - y) / dy if dy else math.inf
            reach = min(tx, ty)
            P.append([x + reach * dx, y + reach * dy])
            edges.append((end, len(P) - 1))
            asg.append(kind)
    rim = list(range(4, len(P)))
    P += [[size, size], [-size, size], [-size, -size], [size, -size]]
    rim += list(range(len(P) - 4, len(P)))
    rim.sort(key=lambda i: math.atan2(P[i][1], P[i][0]))
    for i, j in zip(rim, rim[1:] + rim[:1], strict=True):
        edges.append((i, j))
        asg.append("B")
    fold = np.array([math.nan if g == "B" else (-180.0 if g == "M" else 180.0) for g in asg])
    title = f"square twist, {tw:g}°"
    return sheet_from_graph(title, np.array(P), np.array(edges), asg, fold, title=title)


def map_fold(cols: int, rows: int, side: float = 1.0) -> Sheet:
    """A map's fold of ``cols`` x ``rows`` square panels of ``side`` (module docstring): the
    ``cols - 1`` lines x = i alternate V, M from the left; each segment of the ``rows - 1``
    lines y = j between two of them alternates along the line, starting with V on line 1 and
    with M on line 2, and so on. Targets ±180°."""
    cols = _positive_int("cols", cols, 500)
    rows = _positive_int("rows", rows, 500)
    side = _positive("side", side)
    if cols < 2 and rows < 2:
        raise OrigamiError("a map needs at least two panels (cols or rows >= 2)")

    def vid(i: int, j: int) -> int:
        return j * (cols + 1) + i

    P = np.array([[i * side, j * side] for j in range(rows + 1) for i in range(cols + 1)])
    edges: list[tuple[int, int]] = []
    asg: list[str] = []
    for j in range(rows + 1):  # horizontal segments
        for i in range(cols):
            edges.append((vid(i, j), vid(i + 1, j)))
            asg.append("B" if j in (0, rows) else "V" if (i + j) % 2 else "M")
    for i in range(cols + 1):  # vertical lines
        for j in range(rows):
            edges.append((vid(i, j), vid(i, j + 1)))
            asg.append("B" if i in (0, cols) else "V" if i % 2 else "M")
    fold = np.array([math.nan if a == "B" else (-180.0 if a == "M" else 180.0) for a in asg])
    title = f"map fold {cols}x{rows}"
    return sheet_from_graph(title, P, np.array(edges), asg, fold, title=title)
