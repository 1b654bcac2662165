"""SVG crease patterns, read as people draw them (Origami Simulator's convention).

The stroke colour of each line says what it is, its opacity how far it folds:

=================  ==========  ===================================================
stroke             assignment  target fold angle [deg]
=================  ==========  ===================================================
black  #000000     B boundary  none
red    #ff0000     M mountain  −180 × opacity
blue   #0000ff     V valley    +180 × opacity
green  #00ff00     C cut       none (``green``, #008000, is read as a cut too)
yellow #ffff00     F facet     0 (a flat facet edge: the two faces stay coplanar)
magenta #ff00ff    U undriven  none (a hinge that turns freely)
=================  ==========  ===================================================

opacity = ``opacity`` × ``stroke-opacity`` of the element, however they are given
(attributes, ``style=``, CSS classes in a ``<style>`` sheet); Origami Simulator reads one or
the other, which is the same wherever a file gives one of them (every file seen).

Parsing, transforms, CSS and colours come from svgelements (a maintained SVG library): every
``path``, ``line``, ``polyline``, ``polygon`` and ``rect``, inside any groups and transforms,
is reduced to segments in the drawing's user units. Curves are refused by name unless they are
straight (a Bézier whose control points lie on its chord is a line); circles and ellipses are
refused. Shapes without a stroke (a white background, text) draw no line and are skipped.

Then the drawing becomes a planar graph, as Origami Simulator builds it:

1. end points closer than ``merge_tol`` × the drawing's larger side (default 2e-3: 2 units of
   a 1000-unit drawing; Origami Simulator merges within 3 units) are one vertex;
2. segments are split where they cross or where a vertex lies on one (T-junctions), and
   overlapping collinear segments share their pieces; where two lines lie on one edge,
   the boundary wins over a cut over a crease, and a mountain over a valley is an error;
3. zero-length and repeated edges go, as do lines that end inside a face (dangling chains,
   which bound no face: reference marks);
4. a degree-2 vertex between two collinear edges of one assignment and angle is dropped
   (a line drawn in pieces is one crease);
5. faces are the bounded faces of the graph, without holes (faces bounded by B lines alone;
   Origami Simulator drops those bounded by cuts too, but a strip between two cuts is
   paper), then checked as every crease pattern is
   (:func:`origami_sim.patterns.sheet.sheet_from_graph`).

Coordinates: (x, −y) of the drawing, so the sheet seen from +z looks as the drawing does on
screen (SVG's y points down) and a valley folds towards the viewer. The file's units are kept.

Pure NumPy/SciPy (and svgelements); no mujoco: the pattern layer.
"""

from __future__ import annotations

import itertools
import logging
import math
from collections import Counter
from pathlib import Path

import numpy as np
from numpy.typing import NDArray
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from origami_sim.errors import OrigamiError
from origami_sim.patterns.sheet import Sheet, _one_component, sheet_from_graph

Array = NDArray[np.float64]
log = logging.getLogger(__name__)

#: Stroke colour (r, g, b) -> FOLD assignment.
STROKES: dict[tuple[int, int, int], str] = {
    (0, 0, 0): "B",
    (255, 0, 0): "M",
    (0, 0, 255): "V",
    (0, 255, 0): "C",
    (0, 128, 0): "C",
    (255, 255, 0): "F",
    (255, 0, 255): "U",
}
VALID_STROKES = "black B, red M, blue V, green C, yellow F, magenta U"
#: Vertices closer than this fraction of the drawing's larger side are one.
MERGE_TOL = 2e-3
#: Two collinear edges meeting at a degree-2 vertex within this angle [rad] are one line.
STRAIGHT_TOL = 1e-2
#: Which of two lines drawn on one edge wins (the lower rank).
_RANK = {"B": 0, "C": 1, "M": 2, "V": 2, "F": 3, "U": 4}


def looks_like_svg(text: str) -> bool:
    """Whether a file's text is an SVG document (by content, not by name)."""
    head = text.lstrip("\ufeff \t\r\n")[:4096].lower()
    return head.startswith("<") and "<svg" in head


def read_svg(path: Path, component: int | None = None, merge_tol: float = MERGE_TOL) -> Sheet:
    """The crease pattern drawn in an SVG file (see the module docstring)."""
    what = str(path)
    p, q, asg, angle = _segments(what, Path(path))
    size = float(np.ptp(np.concatenate([p, q]), axis=0).max())
    if not size > 0:
        raise OrigamiError(f"{what}: its lines have no extent")
    tol = merge_tol * size
    P, E, asg, angle = _planar_graph(what, p, q, asg, angle, tol)
    P = P * np.array([1.0, -1.0])  # SVG's y points down: keep the drawing's handedness
    title = Path(path).stem
    sheet = sheet_from_graph(what, P, E, asg, angle, title=title, drop_holes=True)
    return _one_component(what, sheet, component)


def _segments(what: str, path: Path) -> tuple[Array, Array, list[str], Array]:
    """Every stroked straight segment: starts (S, 2), ends (S, 2), assignments, targets [deg]."""
    import svgelements as se

    try:
        svg = se.SVG.parse(str(path), reify=True)
    except (OSError, ValueError, SyntaxError) as err:  # ParseError is a SyntaxError
        raise OrigamiError(f"cannot read {what} as SVG: {err}") from None
    starts: list[tuple[float, float]] = []
    ends: list[tuple[float, float]] = []
    asg: list[str] = []
    angle: list[float] = []
    unknown: Counter[str] = Counter()
    curves: Counter[str] = Counter()
    for el in svg.elements():
        if not isinstance(el, se.Shape) or el.stroke is None or el.stroke.value is None:
            continue
        kind = _kind(el)
        if isinstance(el, se.Circle | se.Ellipse):
            curves[kind] += 1
            continue
        c = el.stroke
        a = STROKES.get((c.red, c.green, c.blue))
        if a is None:
            unknown[c.hexrgb] += 1
            continue
        target = _target(a, _opacity(el))
        for s in se.Path(el).segments():
            if isinstance(s, se.Move) or s.start is None or s.end is None:
                continue
            if not isinstance(s, se.Line | se.Close) and not _straight(s):
                curves[f"{kind} ({type(s).__name__})"] += 1
                continue
            starts.append((float(s.start.x), float(s.start.y)))
            ends.append((float(s.end.x), float(s.end.y)))
            asg.append(a)
            angle.append(target)
    if unknown:
        listed = ", ".join(f"{k} ({n} element{'s' * (n > 1)})" for k, n in unknown.most_common())
        raise OrigamiError(f"{what}: strokes of no meaning: {listed}; valid: {VALID_STROKES}")
    if curves:
        listed = ", ".join(f"{k} x{n}" for k, n in curves.most_common())
        raise OrigamiError(
            f"{what}: curves are not crease lines: {listed}; flatten them to straight segments"
        )
    if not starts:
        raise OrigamiError(f"{what}: no stroked lines (valid strokes: {VALID_STROKES})")
    return np.array(starts), np.array(ends), asg, np.array(angle)


def _kind(el: object) -> str:
    name = type(el).__name__.lower()
    return {"simpleline": "line"}.get(name, name)


def _opacity(el: object) -> float:
    """opacity × stroke-opacity of an element, from its attributes, style or CSS [0, 1]."""
    values = getattr(el, "values", {})
    out = 1.0
    for key in ("opacity", "stroke-opacity"):
        try:
            v = float(values.get(key, 1.0))
        except (TypeError, ValueError):
            continue
        out *= min(max(v, 0.0), 1.0) if math.isfinite(v) else 1.0
    return out


def _target(assignment: str, opacity: float) -> float:
    """Target fold angle [deg] of a line (FOLD sign: valley > 0), NaN where none."""
    if assignment == "M":
        return -180.0 * opacity
    if assignment == "V":
        return 180.0 * opacity
    return 0.0 if assignment == "F" else math.nan


def _straight(seg: object) -> bool:
    """Whether a curve segment lies on its chord (its control points do, within 1e-9)."""
    pts = [getattr(seg, k, None) for k in ("start", "control", "control1", "control2", "end")]
    xy = np.array([(float(p.x), float(p.y)) for p in pts if p is not None])
    if type(seg).__name__ == "Arc" or len(xy) < 3:
        return False
    d = xy[-1] - xy[0]
    n = float(np.hypot(*d))
    if n == 0:
        return False
    t = (xy[1:-1] - xy[0]) @ d / n**2
    off = np.abs((xy[1:-1] - xy[0]) @ np.array([-d[1], d[0]])) / n
    return bool((off <= 1e-9 * n).all() and (t >= 0).all() and (t <= 1).all())


def _merge(points: Array, tol: float) -> tuple[NDArray[np.intp], Array]:
    """Clusters of points closer than ``tol`` (transitively): each point's cluster (N,) and
    the clusters' mean positions (K, 2)."""
    pairs = cKDTree(points).query_pairs(tol, output_type="ndarray")
    n = len(points)
    g = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    k, label = connected_components(g, directed=False)
    centre = np.zeros((k, 2))
    np.add.at(centre, label, points)
    centre /= np.bincount(label, minlength=k)[:, None]
    return label.astype(np.intp), centre


def _planar_graph(
    what: str, p: Array, q: Array, asg: list[str], angle: Array, tol: float
) -> tuple[Array, NDArray[np.intp], list[str], Array]:
    """Segments -> a planar graph: (V, 2) vertices, (E, 2) edges, assignments, targets."""
    label, V = _merge(np.concatenate([p, q]), tol)
    S = len(p)
    seg = np.stack([label[:S], label[S:]], axis=1)
    keep = seg[:, 0] != seg[:, 1]  # shorter than the tolerance: a point, not a line
    seg, idx = seg[keep], np.nonzero(keep)[0]
    V, seg, owner = _split(V, seg, tol)
    label, V = _merge(V, tol)  # crossings that fell on (or beside) existing vertices
    seg = label[seg]
    E, asg2, ang2 = _unique_edges(
        what, V, seg, [asg[int(i)] for i in idx[owner]], angle[idx[owner]]
    )
    E, asg2, ang2 = _drop_dangling(E, asg2, ang2)
    if not len(E):
        raise OrigamiError(f"{what}: its lines bound no face (is the boundary closed?)")
    E, asg2, ang2 = _merge_straight(V, E, asg2, ang2)
    used = np.unique(E)
    remap = np.full(len(V), -1, dtype=np.intp)
    remap[used] = np.arange(len(used))
    return V[used], remap[E], asg2, ang2


def _candidate_pairs(A: Array, B: Array, tol: float) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Pairs (i < j) of segments whose bounding boxes, grown by ``tol``, overlap (sweep on x)."""
    lo = np.minimum(A, B) - tol
    hi = np.maximum(A, B) + tol
    order = np.argsort(lo[:, 0], kind="stable")
    xs = lo[order, 0]
    stop = np.searchsorted(xs, hi[order, 0], side="right")
    start = np.arange(len(order)) + 1
    counts = np.maximum(stop - start, 0)
    first = np.repeat(np.arange(len(order)), counts)
    offs = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
    second = start[first] + offs
    i, j = order[first], order[second]
    ok = (lo[i, 1] <= hi[j, 1]) & (lo[j, 1] <= hi[i, 1])
    return i[ok], j[ok]


def _split(
    V: Array, seg: NDArray[np.intp], tol: float
) -> tuple[Array, NDArray[np.intp], NDArray[np.intp]]:
    """Segments split where they cross, touch or overlap: new vertices (V', 2), pieces
    (P, 2) and each piece's original segment (P,)."""
    A, B = V[seg[:, 0]], V[seg[:, 1]]
    i, j = _candidate_pairs(A, B, tol)
    cuts: list[list[float]] = [[] for _ in range(len(seg))]

    def add(k: NDArray[np.intp], t: Array) -> None:
        L = np.linalg.norm(B[k] - A[k], axis=1)
        inner = (t * L > tol) & ((1 - t) * L > tol)
        for kk, tt in zip(k[inner].tolist(), t[inner].tolist(), strict=True):
            cuts[kk].append(tt)

    d, e = B[i] - A[i], B[j] - A[j]
    w = A[j] - A[i]
    den = d[:, 0] * e[:, 1] - d[:, 1] * e[:, 0]
    Ld, Le = np.linalg.norm(d, axis=1), np.linalg.norm(e, axis=1)
    crossing = np.abs(den) > 1e-12 * Ld * Le
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (w[:, 0] * e[:, 1] - w[:, 1] * e[:, 0]) / den
        u = (w[:, 0] * d[:, 1] - w[:, 1] * d[:, 0]) / den
    # A crossing counts where it lies on both segments (to within tol of their ends).
    on = crossing & (t * Ld >= -tol) & ((1 - t) * Ld >= -tol) & (u * Le >= -tol)
    on &= (1 - u) * Le >= -tol
    add(i[on], t[on])
    add(j[on], u[on])
    # Parallel segments: where one's end lies on the other (collinear overlap, or touching).
    par = ~crossing
    for ka, kb, src in ((i, j, A), (i, j, B), (j, i, A), (j, i, B)):
        k, m = ka[par], kb[par]  # split segment k at segment m's end point
        x = src[m]
        dk = B[k] - A[k]
        Lk = np.linalg.norm(dk, axis=1)
        tk = np.einsum("ij,ij->i", x - A[k], dk) / Lk**2
        off = np.abs((x - A[k])[:, 0] * dk[:, 1] - (x - A[k])[:, 1] * dk[:, 0]) / Lk
        near = off <= tol
        add(k[near], tk[near])
    points = [V]
    pieces: list[tuple[int, int]] = []
    owner: list[int] = []
    n = len(V)
    for s, ts in enumerate(cuts):
        a, b = int(seg[s, 0]), int(seg[s, 1])
        if not ts:
            pieces.append((a, b))
            owner.append(s)
            continue
        ts = sorted(set(ts))
        new = A[s] + np.array(ts)[:, None] * (B[s] - A[s])
        points.append(new)
        chain = [a, *range(n, n + len(ts)), b]
        n += len(ts)
        pieces.extend(itertools.pairwise(chain))
        owner.extend([s] * (len(chain) - 1))
    return np.concatenate(points), np.array(pieces, dtype=np.intp), np.array(owner, dtype=np.intp)


def _unique_edges(
    what: str, V: Array, seg: NDArray[np.intp], asg: list[str], angle: Array
) -> tuple[NDArray[np.intp], list[str], Array]:
    """One edge per vertex pair (zero-length pieces gone); where lines overlap, B beats C
    beats a crease; a mountain on a valley (or two targets) is an error."""
    best: dict[tuple[int, int], int] = {}
    for k, (a, b) in enumerate(seg.tolist()):
        if a == b:
            continue
        key = (min(a, b), max(a, b))
        if key not in best:
            best[key] = k
            continue
        o = best[key]
        ra, rb = _RANK[asg[k]], _RANK[asg[o]]
        if ra < rb:
            best[key] = k
        elif ra == rb and ra == _RANK["M"] and (asg[k] != asg[o] or angle[k] != angle[o]):
            x, y = V[a] * np.array([1.0, -1.0])
            raise OrigamiError(
                f"{what}: two creases lie on one line near ({x:.4g}, {y:.4g}) of the drawing "
                f"({asg[o]} {angle[o]:.4g}° and {asg[k]} {angle[k]:.4g}°); keep one"
            )
    keys = sorted(best)
    ks = [best[key] for key in keys]
    return np.array(keys, dtype=np.intp).reshape(-1, 2), [asg[k] for k in ks], angle[ks]


def _drop_dangling(
    E: NDArray[np.intp], asg: list[str], angle: Array
) -> tuple[NDArray[np.intp], list[str], Array]:
    """Without chains of edges that end at a degree-1 vertex (they bound no face)."""
    keep = np.ones(len(E), dtype=bool)
    while True:
        deg = np.bincount(E[keep].ravel(), minlength=int(E.max(initial=0)) + 1)
        loose = keep & ((deg[E[:, 0]] == 1) | (deg[E[:, 1]] == 1))
        if not loose.any():
            break
        keep &= ~loose
    if (~keep).any():
        log.info("SVG: %d line pieces end inside a face (bound no face) and were dropped",
                 int((~keep).sum()))  # fmt: skip
    return E[keep], [a for a, k in zip(asg, keep, strict=True) if k], angle[keep]


def _merge_straight(
    V: Array, E: NDArray[np.intp], asg: list[str], angle: Array
) -> tuple[NDArray[np.intp], list[str], Array]:
    """Degree-2 vertices between collinear edges of one assignment and target removed."""
    edges = [tuple(e) for e in E.tolist()]
    alive = [True] * len(edges)
    at: dict[int, list[int]] = {}
    for k, (a, b) in enumerate(edges):
        at.setdefault(a, []).append(k)
        at.setdefault(b, []).append(k)
    same = lambda x, y: x == y or (math.isnan(x) and math.isnan(y))  # noqa: E731
    for v, ks in at.items():
        live = [k for k in ks if alive[k]]
        if len(live) != 2:
            continue
        k1, k2 = live
        if asg[k1] != asg[k2] or not same(float(angle[k1]), float(angle[k2])):
            continue
        a = edges[k1][0] if edges[k1][1] == v else edges[k1][1]
        b = edges[k2][0] if edges[k2][1] == v else edges[k2][1]
        if a == b:
            continue
        u, w = V[a] - V[v], V[b] - V[v]
        cos = float(u @ w) / float(np.linalg.norm(u) * np.linalg.norm(w))
        if cos > -math.cos(STRAIGHT_TOL):
            continue
        edges[k1] = (a, b)
        alive[k2] = False
        for x in (a, b):
            at[x] = [k1 if k == k2 else k for k in at[x]]
    ks = [k for k in range(len(edges)) if alive[k]]
    return (
        np.array([edges[k] for k in ks], dtype=np.intp).reshape(-1, 2),
        [asg[k] for k in ks],
        angle[ks],
    )
