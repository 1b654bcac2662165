"""Crease patterns of any shape: a flat sheet of polygonal faces, read from and written to FOLD.

A :class:`Sheet` is the generic crease pattern that FOLD files and the parametric generators
produce: flat vertex coordinates, edges with their FOLD assignment (B boundary, M mountain,
V valley, F flat facet edge, U unassigned, C cut) and optional target fold angle, and polygonal
faces (counter-clockwise, any number of sides, convex or not). A polygonal face is one rigid
plate; faces joined by an F edge act as one plate too (:meth:`Sheet.plates`).

:func:`read_fold` reads FOLD 1.1 / 1.2 files as tools write them, not only as the spec
idealises them, and refuses what is not a crease pattern with one line that names the element
and the fix:

* coordinates 2D or 3D; a flat sheet in any plane (Origami Simulator writes the x-z plane with
  ~1e-5 noise) is projected onto its plane; one that is not planar is a folded form, refused;
* ``frame_classes`` are not trusted: the coordinates decide; ``file_frames`` are read with
  FOLD inheritance, frame 0 by default;
* ``faces_vertices`` used when present (checked), else built from the planar graph;
* NaN/inf coordinates, coincident vertices, zero-length or duplicate edges, unknown
  assignments, faces that are not simple or that overlap, edges that no face uses, an edge
  with more than two faces, a sheet in several pieces (``component`` picks one) are errors.

This module is pure NumPy (no mujoco): it is the pattern layer of the design.
"""

from __future__ import annotations

import itertools
import json
import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from origami_sim.errors import OrigamiError

Array = NDArray[np.float64]

ASSIGNMENTS = ("B", "M", "V", "F", "U", "C")
#: A sheet deviating from its best-fit plane by more than this fraction of its size is folded.
PLANAR_TOL = 1e-3
#: Vertices closer than this fraction of the sheet's size coincide.
COINCIDENT_TOL = 1e-9


@dataclass(frozen=True)
class PatternSource:
    """Who produced a sheet, carrying the producer's own data (a producer subclasses it: the
    n² lattice's :class:`~origami_sim.patterns.trilattice.LatticeSource` holds its size and
    pattern index). Everything downstream sees a :class:`Sheet`; only a producer's own
    references (the lattice's closed form) read this.

    Attributes:
        kind: the producer ("lattice", ...).
    """

    kind: str

    def to_json(self) -> dict[str, Any]:
        """What FOLD keeps of it (``origami_sim:source``; a reader checks the pattern against
        the producer's before trusting it: :func:`origami_sim.patterns.read.read_pattern`)."""
        return {"kind": self.kind}

    def summary_keys(self) -> dict[str, Any]:
        """What a run's summary says of the producer, in the one schema's keys
        (:data:`origami_sim.outputs.summary.KEYS`; none by default)."""
        return {}


@dataclass(frozen=True, eq=False)
class Sheet:
    """A flat crease pattern of polygonal faces.

    Attributes:
        vertices: (V, 2) flat coordinates [the file's unit].
        edges: (E, 2) vertex indices.
        assignment: E FOLD assignments (B, M, V, F, U, C).
        fold_angle: (E,) target fold angles [deg], FOLD sign (valley > 0); NaN where none.
        faces: F vertex cycles, counter-clockwise.
        edge_names: E names (the file's, else "e<index>").
        title: the file's title.
        base_faces: faces held in the base plane (free to turn and slide in it), as the n²
            lattice's bottom plates are (FOLD ``origami_sim:base_faces``; other tools ignore
            it and see a free sheet).
        held_face: the face welded to the world (FOLD ``origami_sim:held_face``), or None
            (the one nearest the sheet's centre; a base face where there are any).
        source: the producer and its own data, where one made the sheet in memory (None for
            files; FOLD does not carry it).
    """

    vertices: Array
    edges: NDArray[np.intp]
    assignment: tuple[str, ...]
    fold_angle: Array
    faces: tuple[tuple[int, ...], ...]
    edge_names: tuple[str, ...]
    title: str = ""
    base_faces: tuple[int, ...] = ()
    held_face: int | None = None
    source: PatternSource | None = None

    @property
    def creases(self) -> NDArray[np.intp]:
        """Indices of the edges that fold (M, V, U)."""
        return np.array([i for i, a in enumerate(self.assignment) if a in "MVU"], dtype=np.intp)

    def with_fold_angles(self, targets: dict[str, float]) -> Sheet:
        """This sheet with other target fold angles [deg, FOLD sign: valley > 0] for the
        creases named in ``targets`` (the rest keep theirs): what a fold percent scales, per
        crease. Each must be a crease of the sheet (M, V or U), within [-180, 180], and of
        its assignment's sign (a mountain's <= 0, a valley's >= 0); else an OrigamiError
        naming it."""
        angle = self.fold_angle.copy()
        index = {name: i for i, name in enumerate(self.edge_names)}
        for name, deg in targets.items():
            e = index.get(name)
            if e is None or self.assignment[e] not in "MVU":
                some = ", ".join(self.edge_names[int(c)] for c in self.creases[:8])
                more = ", ..." if len(self.creases) > 8 else ""
                raise OrigamiError(f"no crease named {name!r} (this sheet's creases: {some}{more})")
            if not (isinstance(deg, int | float) and math.isfinite(deg) and -180 <= deg <= 180):
                raise OrigamiError(
                    f"crease {name}'s target must be in [-180, 180] deg, got {deg!r}"
                )
            a = self.assignment[e]
            if (a == "M" and deg > 0) or (a == "V" and deg < 0):
                sign = "<= 0" if a == "M" else ">= 0"
                kind = "mountain" if a == "M" else "valley"
                raise OrigamiError(
                    f"crease {name} is a {kind}: its target must be {sign} deg (FOLD sign, "
                    f"valley > 0), got {deg:g}"
                )
            angle[e] = float(deg)
        return replace(self, fold_angle=angle)

    def plates(self) -> list[list[int]]:
        """Groups of faces that move as one rigid plate (joined by F edges)."""
        parent = list(range(len(self.faces)))

        def find(a: int) -> int:
            while parent[a] != a:
                parent[a] = parent[parent[a]]
                a = parent[a]
            return a

        owners = _edge_faces(self.faces)
        for e, (a, b) in enumerate(self.edges.tolist()):
            fs = owners.get((min(a, b), max(a, b)), [])
            if self.assignment[e] == "F" and len(fs) == 2:
                parent[find(fs[0])] = find(fs[1])
        groups: dict[int, list[int]] = {}
        for f in range(len(self.faces)):
            groups.setdefault(find(f), []).append(f)
        return list(groups.values())

    def to_fold(self, title: str | None = None) -> dict[str, Any]:
        """The sheet as a FOLD 1.1 crease pattern (2D coordinates)."""
        doc: dict[str, Any] = {
            "file_spec": 1.1,
            "file_creator": "origami_sim",
            "file_title": self.title if title is None else title,
            "file_classes": ["singleModel"],
            "frame_classes": ["creasePattern"],
            "frame_attributes": ["2D"],
            "vertices_coords": [[float(x), float(y)] for x, y in self.vertices],
            "edges_vertices": self.edges.tolist(),
            "edges_assignment": list(self.assignment),
            "faces_vertices": [list(f) for f in self.faces],
        }
        if self.edge_names != tuple(f"e{i}" for i in range(len(self.edges))):
            doc["origami_sim:edges_name"] = list(self.edge_names)  # read_fold reads them back
        if self.base_faces:
            doc["origami_sim:base_faces"] = list(self.base_faces)
        if self.held_face is not None:
            doc["origami_sim:held_face"] = self.held_face
        if self.source is not None:
            doc["origami_sim:source"] = self.source.to_json()
        if np.isfinite(self.fold_angle).any():
            doc["edges_foldAngle"] = [
                None if not math.isfinite(a) else float(a) for a in self.fold_angle
            ]
        return doc

    def write(self, path: Path) -> None:
        """Write :meth:`to_fold` to ``path`` (atomically)."""
        tmp = path.with_name(f".{path.name}.tmp")
        tmp.write_text(json.dumps(self.to_fold(), indent=1))
        tmp.replace(path)


def _edge_faces(faces: tuple[tuple[int, ...], ...]) -> dict[tuple[int, int], list[int]]:
    owners: dict[tuple[int, int], list[int]] = {}
    for f, cyc in enumerate(faces):
        for i, a in enumerate(cyc):
            b = cyc[(i + 1) % len(cyc)]
            owners.setdefault((min(a, b), max(a, b)), []).append(f)
    return owners


def _area(P: Array) -> float:
    x, y = P[:, 0], P[:, 1]
    return 0.5 * float(x @ np.roll(y, -1) - y @ np.roll(x, -1))


def _segments_cross(p: Array, q: Array, r: Array, s: Array) -> bool:
    """Whether segments pq and rs cross at a point interior to both."""

    def orient(a: Array, b: Array, c: Array) -> float:
        return float((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))

    d1, d2 = orient(r, s, p), orient(r, s, q)
    d3, d4 = orient(p, q, r), orient(p, q, s)
    return d1 * d2 < 0 and d3 * d4 < 0


def _flatten_frame(doc: dict[str, Any], frame: int, what: str) -> dict[str, Any]:
    """FOLD frame ``frame`` (0: the file's own) with inheritance applied. Every frame is
    checked, not only the one read: a file with a broken frame is a broken file."""
    frames = doc.get("file_frames") or []
    if not isinstance(frames, list) or not all(isinstance(f, dict) for f in frames):
        raise OrigamiError(f"{what}: file_frames must be a list of frame objects")
    parents = [_frame_parent(what, k, fr, len(frames)) for k, fr in enumerate(frames, 1)]
    if not 0 <= frame <= len(frames):
        raise OrigamiError(
            f"{what}: frame {frame} does not exist: the file has frames "
            f"0..{len(frames)} (0 = its own)"
        )
    for start in range(1, len(frames) + 1):  # no chain of parents may loop
        _frame_chain(what, start, parents)
    chain = _frame_chain(what, frame, parents)
    k = parents[chain[-1] - 1] if chain else 0
    own = {key: v for key, v in doc.items() if key != "file_frames"} if k == 0 else {}
    for f in reversed(chain):  # the parent first, each child's own keys over it
        own = {**own, **frames[f - 1]}
    return own


def _frame_chain(what: str, frame: int, parents: list[int | None]) -> list[int]:
    """frame, its parent, ... as far as they inherit (0, the file's own, not listed)."""
    chain: list[int] = []
    k: int | None = frame
    while k:
        if k in chain:
            raise OrigamiError(f"{what}: frame {chain[0]}'s frame_parent chain returns to {k}")
        chain.append(k)
        k = parents[k - 1]
    return chain


def _frame_parent(what: str, k: int, fr: dict[str, Any], n_frames: int) -> int | None:
    """Frame k's parent index where it inherits (0: the file's own), else None."""
    if not fr.get("frame_inherit"):
        return None
    parent = fr.get("frame_parent", 0)
    if not isinstance(parent, int) or isinstance(parent, bool):
        raise OrigamiError(f"{what}: frame {k}: frame_parent must be a frame index, got {parent!r}")
    if not 0 <= parent <= n_frames:
        raise OrigamiError(
            f"{what}: frame {k}: frame_parent {parent} does not exist (frames 0..{n_frames})"
        )
    return parent


def _to_plane(X: Array, what: str) -> Array:
    """(V, 2) coordinates of a flat sheet given in 2D or 3D (any plane), or an error."""
    if X.shape[1] == 2:
        return X
    c = X.mean(axis=0)
    vt = np.linalg.svd(X - c)[2]
    size = float(np.ptp(X, axis=0).max())
    off = np.abs((X - c) @ vt[2]).max() if X.shape[0] >= 3 else 0.0
    if size > 0 and off > PLANAR_TOL * size:
        raise OrigamiError(
            f"{what} is not flat: its vertices stand up to {off:.3g} ({off / size:.1%} of its "
            "size) off a plane; give the crease pattern, not a folded form"
        )
    e1, e2 = vt[0], vt[1]
    # Keep the file's orientation where the sheet lies in a coordinate plane (x-y, x-z).
    n = np.cross(e1, e2)
    if n @ np.array([0.0, 0.0, 1.0]) < 0 and abs(n[2]) > 0.5:
        e2 = -e2
    if abs(n[1]) > 0.5:  # the x-z plane (Origami Simulator): x and -z as seen from +y
        e1, e2 = np.array([1.0, 0, 0]), np.array([0, 0, -1.0])
    return np.stack([(X - c) @ e1, (X - c) @ e2], axis=1)


def read_fold(path: Path, frame: int = 0, component: int | None = None) -> Sheet:
    """The crease pattern of a FOLD file (see the module docstring); for FOLD or SVG by
    content, :func:`origami_sim.patterns.read.read_pattern`."""
    return fold_sheet(fold_document(path), str(path), frame, component)


def fold_document(path: Path) -> dict[str, Any]:
    """A FOLD file's JSON object, read once (one-line errors naming what it is not)."""
    what = str(path)
    try:
        text = Path(path).read_text()
    except OSError as err:
        raise OrigamiError(f"cannot read {what}: {err.strerror or err}") from None
    except UnicodeDecodeError:
        raise OrigamiError(f"{what} is not text, so neither FOLD nor SVG") from None
    try:
        doc = json.loads(text)
    except ValueError:
        raise OrigamiError(f"{what} is neither JSON nor SVG, so not a FOLD or SVG file") from None
    if not isinstance(doc, dict):
        raise OrigamiError(f"{what} is not a FOLD file (its JSON is not an object)")
    return doc


def fold_sheet(
    doc: dict[str, Any], what: str, frame: int = 0, component: int | None = None
) -> Sheet:
    """The crease pattern of a FOLD document (:func:`fold_document`); ``what`` names it in
    errors."""
    g = _flatten_frame(doc, frame, what)
    if "vertices_coords" not in g or "edges_vertices" not in g:
        raise OrigamiError(
            f"{what} is not a FOLD crease pattern: it needs vertices_coords and edges_vertices"
        )
    try:
        X = np.array(g["vertices_coords"], dtype=float)
        E = np.array(g["edges_vertices"], dtype=np.intp)
    except (TypeError, ValueError):
        raise OrigamiError(
            f"{what}: vertices_coords and edges_vertices must be number lists"
        ) from None
    if X.ndim != 2 or X.shape[1] not in (2, 3) or X.shape[0] < 3:
        raise OrigamiError(f"{what}: vertices_coords must be 3 or more points of 2 or 3 numbers")
    if E.ndim != 2 or E.shape[1] != 2:
        raise OrigamiError(f"{what}: edges_vertices must be pairs of vertex indices")
    bad = np.nonzero(~np.isfinite(X).all(axis=1))[0]
    if bad.size:
        raise OrigamiError(f"{what}: vertex {int(bad[0])} has a NaN or infinite coordinate")
    if (E < 0).any() or (E >= len(X)).any():
        raise OrigamiError(f"{what}: an edge names a vertex outside 0..{len(X) - 1}")
    P = _to_plane(X, what)
    asg = g.get("edges_assignment") or ["U"] * len(E)
    if not isinstance(asg, list):
        raise OrigamiError(f"{what}: edges_assignment must be a list of strings, one per edge")
    if len(asg) != len(E):
        raise OrigamiError(f"{what}: edges_assignment has {len(asg)} entries for {len(E)} edges")
    for e, a in enumerate(asg):
        if str(a).upper() not in ASSIGNMENTS:
            raise OrigamiError(
                f"{what}: edge {e} has assignment {a!r}; valid: {', '.join(ASSIGNMENTS)}"
            )
    asg = [str(a).upper() for a in asg]
    fold = _fold_angles(what, g.get("edges_foldAngle"), len(E))
    names_field = next((k for k in g if k.endswith(":edges_name") or k == "edges_name"), None)
    named = g.get(names_field) if names_field is not None else None
    edge_names = (
        tuple(str(v) for v in named) if isinstance(named, list) and len(named) == len(E) else None
    )
    faces: list[tuple[int, ...]] | None = None
    if g.get("faces_vertices"):
        fv = g["faces_vertices"]
        if not isinstance(fv, list) or not all(
            isinstance(f, list) and all(isinstance(v, int) and not isinstance(v, bool) for v in f)
            for f in fv
        ):
            raise OrigamiError(f"{what}: faces_vertices must be lists of vertex indices")
        faces = [tuple(f) for f in fv]
    sheet = sheet_from_graph(
        what, P, E, asg, fold, faces=faces, edge_names=edge_names,
        title=str(g.get("file_title", "")), extras=g,
    )  # fmt: skip
    return _one_component(what, sheet, component)


def sheet_from_graph(
    what: str,
    P: Array,
    E: NDArray[np.intp],
    asg: list[str],
    fold: Array,
    *,
    faces: list[tuple[int, ...]] | None = None,
    edge_names: tuple[str, ...] | None = None,
    title: str = "",
    extras: dict[str, Any] | None = None,
    drop_holes: bool = False,
) -> Sheet:
    """A checked :class:`Sheet` from a flat planar graph: (V, 2) coordinates, (E, 2) edges,
    their assignments and target angles [deg, NaN none]; faces as given (checked) or built
    from the graph, where ``drop_holes`` leaves out faces bounded by B edges alone
    (holes, as Origami Simulator reads SVGs, which drops those bounded by cuts too: a strip
    between two cuts is paper here). ``extras``: origami_sim's FOLD keys. Every
    reader of crease patterns (FOLD, SVG) ends here."""
    size = float(np.ptp(P, axis=0).max())
    # Coincident vertices.
    order = np.lexsort((P[:, 1], P[:, 0]))
    for i, j in itertools.pairwise(order.tolist()):
        if np.linalg.norm(P[i] - P[j]) <= COINCIDENT_TOL * size:
            raise OrigamiError(f"{what}: vertices {int(i)} and {int(j)} coincide; merge them")
    seen: dict[tuple[int, int], int] = {}
    for e, (a, b) in enumerate(E.tolist()):
        if a == b or np.linalg.norm(P[a] - P[b]) <= COINCIDENT_TOL * size:
            raise OrigamiError(f"{what}: edge {e} ({a}-{b}) has zero length; remove it")
        key = (min(a, b), max(a, b))
        if key in seen:
            raise OrigamiError(f"{what}: edges {seen[key]} and {e} join the same vertices")
        seen[key] = e
    if faces is None:
        faces = _faces_from_graph(P, E, asg)
        if drop_holes:
            holes = [f for f in faces if _bounded_by(f, E, asg, "B")]
            if len(holes) < len(faces):  # a sheet that is one face has no hole
                faces = [f for f in faces if f not in holes]
    faces = _check_faces(what, P, E, asg, faces)
    base, held = _base_and_held(what, extras or {}, len(faces))
    names = edge_names if edge_names is not None else tuple(f"e{i}" for i in range(len(E)))
    return Sheet(P, E, tuple(asg), fold, tuple(faces), names, title, base, held)


def _bounded_by(face: tuple[int, ...], E: NDArray[np.intp], asg: list[str], kinds: str) -> bool:
    """Whether every side of ``face`` is an edge assigned one of ``kinds``."""
    of = {(min(a, b), max(a, b)): asg[e] for e, (a, b) in enumerate(E.tolist())}
    sides = zip(face, face[1:] + face[:1], strict=True)
    return all(of.get((min(a, b), max(a, b)), "") in kinds for a, b in sides)


def _fold_angles(what: str, ang: Any, n_edges: int) -> Array:
    """(E,) edges_foldAngle [deg] (NaN where null), each a number in [-180, 180], or an error."""
    fold = np.full(n_edges, np.nan)
    if ang is None:
        return fold
    if not isinstance(ang, list) or len(ang) != n_edges:
        got = f"{len(ang)} entries" if isinstance(ang, list) else type(ang).__name__
        raise OrigamiError(
            f"{what}: edges_foldAngle must list one angle per edge ({n_edges}), got {got}"
        )
    for e, v in enumerate(ang):
        if v is None:
            continue
        if not isinstance(v, int | float) or isinstance(v, bool) or not math.isfinite(v):
            raise OrigamiError(f"{what}: edge {e}'s edges_foldAngle is {v!r}, not a number [deg]")
        if abs(v) > 180.0:
            raise OrigamiError(
                f"{what}: edge {e}'s edges_foldAngle is {v}°, outside -180..180 [deg]"
            )
        fold[e] = float(v)
    return fold


def _base_and_held(
    what: str, g: dict[str, Any], n_faces: int
) -> tuple[tuple[int, ...], int | None]:
    """origami_sim's own FOLD keys: faces held in the base plane, and the held face."""
    base = g.get("origami_sim:base_faces") or []
    held = g.get("origami_sim:held_face")
    ok = isinstance(base, list) and all(
        isinstance(f, int) and not isinstance(f, bool) and 0 <= f < n_faces for f in base
    )
    if not ok:
        raise OrigamiError(
            f"{what}: origami_sim:base_faces must list face indices 0..{n_faces - 1}"
        )
    if held is not None and not (
        isinstance(held, int) and not isinstance(held, bool) and 0 <= held < n_faces
    ):
        raise OrigamiError(f"{what}: origami_sim:held_face must be a face index 0..{n_faces - 1}")
    return tuple(int(f) for f in base), held


def _faces_from_graph(P: Array, E: NDArray[np.intp], asg: list[str]) -> list[tuple[int, ...]]:
    """The bounded faces of the planar graph (every edge but cuts' other side): each directed
    edge u -> v continues along the next edge clockwise around v; the outer face (negative
    area) is dropped."""
    nbrs: dict[int, list[int]] = {}
    for a, b in E.tolist():
        nbrs.setdefault(a, []).append(b)
        nbrs.setdefault(b, []).append(a)
    for v, ns in nbrs.items():
        centre = P[v]
        ns.sort(key=lambda w: math.atan2(P[w, 1] - centre[1], P[w, 0] - centre[0]))
    used: set[tuple[int, int]] = set()
    faces = []
    for a, b in E.tolist():
        for u, v in ((a, b), (b, a)):
            if (u, v) in used:
                continue
            cyc = [u]
            cur, nxt = u, v
            while (cur, nxt) not in used:
                used.add((cur, nxt))
                cyc.append(nxt)
                ns = nbrs[nxt]
                k = ns.index(cur)
                cur, nxt = nxt, ns[(k - 1) % len(ns)]  # the next edge clockwise: a left turn
            cyc = cyc[:-1]
            if len(cyc) >= 3 and _area(P[cyc]) > 0:
                faces.append(tuple(cyc))
    return faces


def _check_faces(
    what: str,
    P: Array,
    E: NDArray[np.intp],
    asg: list[str],
    faces: list[tuple[int, ...]],
) -> list[tuple[int, ...]]:
    edge_set = {(min(a, b), max(a, b)) for a, b in E.tolist()}
    out = []
    for f, cyc in enumerate(faces):
        if len(cyc) < 3 or len(set(cyc)) != len(cyc):
            raise OrigamiError(f"{what}: face {f} is not a simple polygon (repeated vertices)")
        if any(v < 0 or v >= len(P) for v in cyc):
            raise OrigamiError(f"{what}: face {f} names a vertex outside 0..{len(P) - 1}")
        for i, a in enumerate(cyc):
            b = cyc[(i + 1) % len(cyc)]
            if (min(a, b), max(a, b)) not in edge_set:
                raise OrigamiError(f"{what}: face {f} uses {a}-{b}, which is not an edge")
        Q = P[list(cyc)]
        k = len(cyc)
        for i in range(k):
            for j in range(i + 2, k):
                if i == 0 and j == k - 1:
                    continue
                if _segments_cross(Q[i], Q[(i + 1) % k], Q[j], Q[(j + 1) % k]):
                    raise OrigamiError(f"{what}: face {f} is not simple: its sides cross")
        area = _area(Q)
        if abs(area) < 1e-15:
            raise OrigamiError(f"{what}: face {f} has zero area")
        out.append(cyc if area > 0 else tuple(reversed(cyc)))
    owners = _edge_faces(tuple(out))
    for e, (a, b) in enumerate(E.tolist()):
        n = len(owners.get((min(a, b), max(a, b)), []))
        if n == 0:
            raise OrigamiError(f"{what}: edge {e} ({a}-{b}) is used by no face; remove it")
        if n > 2:
            raise OrigamiError(f"{what}: edge {e} ({a}-{b}) is shared by {n} faces (at most 2)")
        if n == 2 and asg[e] == "B":
            raise OrigamiError(f"{what}: edge {e} is a boundary (B) between two faces")
    _check_no_overlap(what, P, out, owners)
    return out


def _directed(cyc: tuple[int, ...]) -> set[tuple[int, int]]:
    return {(a, cyc[(i + 1) % len(cyc)]) for i, a in enumerate(cyc)}


def _inside(pt: Array, Q: Array) -> bool:
    """Whether ``pt`` lies strictly inside polygon Q (even-odd rule, away from its sides)."""
    x, y = float(pt[0]), float(pt[1])
    inside = False
    k = len(Q)
    for i in range(k):
        (x1, y1), (x2, y2) = Q[i], Q[(i + 1) % k]
        if (y1 > y) != (y2 > y):
            xc = x1 + (y - y1) * (x2 - x1) / (y2 - y1)
            if xc > x:
                inside = not inside
    return inside


def _check_no_overlap(
    what: str, P: Array, faces: list[tuple[int, ...]], owners: dict[tuple[int, int], list[int]]
) -> None:
    """Faces of a flat crease pattern tile the sheet: two faces on one edge lie on its two
    sides (they traverse it in opposite directions), and no two faces' interiors meet."""
    directed = [_directed(c) for c in faces]
    for (a, b), fs in owners.items():
        if len(fs) == 2 and ((a, b) in directed[fs[0]]) == ((a, b) in directed[fs[1]]):
            raise OrigamiError(
                f"{what}: faces {fs[0]} and {fs[1]} lie on the same side of edge {a}-{b} (they "
                "overlap); give a crease pattern, not a layered folded form"
            )
    boxes = np.array([[*P[list(c)].min(axis=0), *P[list(c)].max(axis=0)] for c in faces])
    span = float(np.ptp(P, axis=0).max())
    eps = 1e-9 * span
    for i in range(len(faces)):
        lo = boxes[i, :2]
        hi = boxes[i, 2:]
        near = np.nonzero(
            (boxes[i + 1 :, 0] < hi[0] - eps)
            & (boxes[i + 1 :, 2] > lo[0] + eps)
            & (boxes[i + 1 :, 1] < hi[1] - eps)
            & (boxes[i + 1 :, 3] > lo[1] + eps)
        )[0]
        Qi = P[list(faces[i])]
        for j in (i + 1 + near).tolist():
            Qj = P[list(faces[j])]
            shared = set(faces[i]) & set(faces[j])
            # A vertex of one strictly inside the other, or two sides crossing: their
            # interiors meet.
            hit = any(_inside(P[v], Qi) for v in faces[j] if v not in shared) or any(
                _inside(P[v], Qj) for v in faces[i] if v not in shared
            )
            if not hit:
                ki, kj = len(Qi), len(Qj)
                hit = any(
                    _segments_cross(Qi[a], Qi[(a + 1) % ki], Qj[b], Qj[(b + 1) % kj])
                    for a in range(ki)
                    for b in range(kj)
                )
            if not hit and len(shared) == len(faces[i]) == len(faces[j]):
                hit = True  # the same polygon twice
            if hit:
                raise OrigamiError(
                    f"{what}: faces {i} and {j} overlap; give a crease pattern, not a layered "
                    "folded form"
                )


def _one_component(what: str, sheet: Sheet, component: int | None) -> Sheet:
    """The sheet, refusing several pieces unless ``component`` picks one."""
    faces = sheet.faces
    parent = list(range(len(faces)))

    def find(a: int) -> int:
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    owners = _edge_faces(faces)
    cut = {
        (min(a, b), max(a, b))
        for e, (a, b) in enumerate(sheet.edges.tolist())
        if sheet.assignment[e] == "C"
    }
    for key, fs in owners.items():
        if len(fs) == 2 and key not in cut:
            parent[find(fs[0])] = find(fs[1])
    comps: dict[int, list[int]] = {}
    for f in range(len(faces)):
        comps.setdefault(find(f), []).append(f)
    pieces = sorted(comps.values(), key=lambda c: min(c))
    if len(pieces) == 1:
        if component not in (None, 0):
            raise OrigamiError(f"{what} has one component; --component must be 0, got {component}")
        return sheet
    if component is None:
        raise OrigamiError(
            f"{what} is not connected: {len(pieces)} pieces; pick one with --component "
            f"0..{len(pieces) - 1}"
        )
    if not 0 <= component < len(pieces):
        raise OrigamiError(f"--component must be in 0..{len(pieces) - 1}, got {component}")
    keep = pieces[component]
    verts = sorted({v for f in keep for v in faces[f]})
    remap = {v: i for i, v in enumerate(verts)}
    used_edges = [
        e
        for e, (a, b) in enumerate(sheet.edges.tolist())
        if a in remap
        and b in remap
        and (min(a, b), max(a, b)) in _edge_faces(tuple(faces[f] for f in keep))
    ]
    return Sheet(
        sheet.vertices[verts],
        np.array([[remap[a], remap[b]] for a, b in sheet.edges[used_edges].tolist()], np.intp),
        tuple(sheet.assignment[e] for e in used_edges),
        sheet.fold_angle[used_edges],
        tuple(tuple(remap[v] for v in faces[f]) for f in keep),
        tuple(sheet.edge_names[e] for e in used_edges),
        sheet.title,
        tuple(keep.index(f) for f in sheet.base_faces if f in keep),
        keep.index(sheet.held_face) if sheet.held_face in keep else None,
    )
