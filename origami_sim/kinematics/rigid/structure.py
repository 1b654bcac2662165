"""A sheet's rigid-folding model (:class:`RigidSheet`): plates (faces joined by F edges),
creases with their ends, plates and assignment, the loops around interior vertices, the
spanning tree from the held plate, the base plates and the plate corners the interference
test needs."""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from origami_sim.errors import OrigamiError
from origami_sim.kinematics.contact import (
    VertexPairs,
)
from origami_sim.patterns.sheet import Sheet, _edge_faces

Array = NDArray[np.float64]


class NotRigidlyFoldable(OrigamiError):
    """The sheet has no rigid motion out of the flat state with its M/V assignment."""


@dataclass(frozen=True, eq=False)
class RigidSheet:
    """A sheet's rigid-folding model.

    Attributes:
        sheet: the crease pattern.
        plate_faces: faces of each plate (faces joined by F edges are one plate).
        plate_of_face: (F,) plate of each face.
        crease_edge: (C,) index into ``sheet.edges`` of each crease.
        crease_ends: (C, 2) vertices a, b with the crease's left plate on the left of a -> b.
        crease_plates: (C, 2) left and right plate.
        mv: (C,) assigned sign: -1 mountain, +1 valley, 0 unassigned (U).
        target: (C,) target fold angle [rad], NaN where the file gives none.
        names: C crease names (the file's, else e<edge index>).
        interior: (Vi,) interior vertices (closed fans).
        loop_crease: (Vi, K) creases counter-clockwise around each interior vertex (-1 pads).
        loop_alpha: (Vi, K) sector angle after each of them [rad] (0 pads).
        root: the plate held still (nearest the sheet's centroid).
        order: plates in breadth-first order from the root, with ``parent`` and ``via``
            (the crease to the parent, -1 for the root) and ``left`` (the plate is the crease's
            left plate).
        vertices3: (V, 3) flat positions, z = 0 [file units].
        corner_pairs: plate corners sharing a vertex but no crease, for the interference test.
        corner_tris: (K, 3) vertex triples (shared, next, previous) of those corners.
    """

    sheet: Sheet
    plate_faces: tuple[tuple[int, ...], ...]
    plate_of_face: NDArray[np.intp]
    crease_edge: NDArray[np.intp]
    crease_ends: NDArray[np.intp]
    crease_plates: NDArray[np.intp]
    mv: NDArray[np.int8]
    target: Array
    names: tuple[str, ...]
    interior: NDArray[np.intp]
    loop_crease: NDArray[np.intp]
    loop_alpha: Array
    root: int
    order: NDArray[np.intp]
    parent: NDArray[np.intp]
    via: NDArray[np.intp]
    left: NDArray[np.bool_]
    vertices3: Array
    corner_pairs: VertexPairs
    corner_tris: NDArray[np.intp]
    levels: tuple[NDArray[np.intp], ...] = field(default=())
    #: Plates held in the base plane besides the root, and for each the creases on its tree
    #: path from the root (see :func:`_base_rows`).
    base_plates: NDArray[np.intp] = field(default_factory=lambda: np.zeros(0, dtype=np.intp))
    base_paths: tuple[NDArray[np.intp], ...] = field(default=())
    _cache: dict[str, object] = field(default_factory=dict, repr=False)

    @property
    def n_creases(self) -> int:
        return int(self.crease_edge.shape[0])

    @property
    def n_plates(self) -> int:
        return len(self.plate_faces)

    def crease_index(self, name: str) -> int:
        """Index of the crease called ``name``."""
        try:
            return self.names.index(name)
        except ValueError:
            shown = ", ".join(self.names[:12]) + (", ..." if self.n_creases > 12 else "")
            raise OrigamiError(f"no crease {name!r}; creases are {shown}") from None

    def plate_vertices(self, p: int) -> list[int]:
        """Vertices of plate p (each once, in face order)."""
        seen: dict[int, None] = {}
        for f in self.plate_faces[p]:
            for v in self.sheet.faces[f]:
                seen[v] = None
        return list(seen)


def rigid_sheet(sheet: Sheet) -> RigidSheet:
    """The rigid-folding model of ``sheet`` (refusing what the vertex conditions cannot
    describe: holes, and creases inside one plate)."""
    groups = sheet.plates()
    plate_of_face = np.empty(len(sheet.faces), dtype=np.intp)
    for p, g in enumerate(groups):
        plate_of_face[g] = p
    owners = _edge_faces(sheet.faces)
    cr = _creases(sheet, plate_of_face, owners)
    _check_disc(sheet, owners)
    interior, loop_crease, loop_alpha = _vertex_loops(sheet, owners, cr["edge"])
    tree = _plate_tree(sheet, groups, plate_of_face, cr["plates"])
    pairs, tris = _corner_pairs(sheet, groups, plate_of_face, cr["plates"])
    P = sheet.vertices
    return RigidSheet(
        sheet=sheet,
        plate_faces=tuple(tuple(g) for g in groups),
        plate_of_face=plate_of_face,
        crease_edge=np.array(cr["edge"], dtype=np.intp),
        crease_ends=np.array(cr["ends"], dtype=np.intp),
        crease_plates=np.array(cr["plates"], dtype=np.intp),
        mv=np.array(cr["mv"], dtype=np.int8),
        target=np.array(cr["target"]),
        names=tuple(sheet.edge_names[e] for e in cr["edge"]),
        interior=interior,
        loop_crease=loop_crease,
        loop_alpha=loop_alpha,
        vertices3=np.column_stack([P, np.zeros(P.shape[0])]),
        corner_pairs=pairs,
        corner_tris=tris,
        **tree,
    )


def _creases(
    sheet: Sheet, plate_of_face: NDArray[np.intp], owners: dict[tuple[int, int], list[int]]
) -> dict[str, list[Any]]:
    """The creases (M, V, U edges between two faces) in edge order: ``edge`` (index into
    ``sheet.edges``), ``ends`` (a, b with the left plate on the left of a -> b), ``plates``
    (left, right), ``mv`` (-1, +1, 0) and ``target`` [rad, NaN: none]."""
    # Which face has the directed edge a -> b (counter-clockwise faces: it lies left of it).
    left_of: dict[tuple[int, int], int] = {}
    for f, cyc in enumerate(sheet.faces):
        for i, a in enumerate(cyc):
            left_of[(a, cyc[(i + 1) % len(cyc)])] = f
    out: dict[str, list[Any]] = {k: [] for k in ("edge", "ends", "plates", "mv", "target")}
    for e, (a, b) in enumerate(sheet.edges.tolist()):
        asg = sheet.assignment[e]
        if asg not in "MVU" or len(owners.get((min(a, b), max(a, b)), [])) != 2:
            continue
        fl = left_of.get((a, b))
        if fl is None:
            a, b = b, a
            fl = left_of[(a, b)]
        pl, pr = int(plate_of_face[fl]), int(plate_of_face[left_of[(b, a)]])
        if pl == pr:
            raise OrigamiError(
                f"crease {sheet.edge_names[e]} ({asg}) lies inside one plate: the F edges around "
                "it join its two sides; make them creases or this edge F"
            )
        out["edge"].append(e)
        out["ends"].append((a, b))
        out["plates"].append((pl, pr))
        out["mv"].append({"M": -1, "V": 1, "U": 0}[asg])
        out["target"].append(math.radians(sheet.fold_angle[e]))
    if not out["edge"]:
        raise OrigamiError(f"{sheet.title or 'the sheet'} has no creases (M, V or U edges)")
    return out


def _vertex_loops(
    sheet: Sheet, owners: dict[tuple[int, int], list[int]], crease_edge: list[int]
) -> tuple[NDArray[np.intp], NDArray[np.intp], Array]:
    """Interior vertices (every incident edge has two faces and is a crease or F) with their
    creases counter-clockwise and the sector after each [rad]: (Vi,), (Vi, K), (Vi, K)
    padded with -1 and 0."""
    crease_of_edge = {int(e): c for c, e in enumerate(crease_edge)}
    V = sheet.vertices.shape[0]
    inc: list[list[int]] = [[] for _ in range(V)]
    for e, (a, b) in enumerate(sheet.edges.tolist()):
        inc[a].append(e)
        inc[b].append(e)
    P = sheet.vertices
    interior, loops = [], []
    for v in range(V):
        es = inc[v]
        if not es or not all(
            sheet.assignment[e] in "MVUF" and len(owners.get(_key(sheet.edges[e]), [])) == 2
            for e in es
        ):
            continue
        other = [
            int(sheet.edges[e, 1] if sheet.edges[e, 0] == v else sheet.edges[e, 0]) for e in es
        ]
        ang = [math.atan2(P[w, 1] - P[v, 1], P[w, 0] - P[v, 0]) for w in other]
        idx = sorted(range(len(es)), key=lambda k: ang[k])
        creases_here = [k for k in idx if es[k] in crease_of_edge]
        if not creases_here:
            continue
        # Sector after each crease: to the next crease counter-clockwise (F edges skipped).
        loop = []
        for j, k in enumerate(creases_here):
            k2 = creases_here[(j + 1) % len(creases_here)]
            alpha = (ang[k2] - ang[k]) % (2 * math.pi)
            if len(creases_here) == 1:
                alpha = 2 * math.pi
            loop.append((crease_of_edge[es[k]], alpha))
        interior.append(v)
        loops.append(loop)
    K = max((len(lp) for lp in loops), default=1)
    loop_crease = np.full((len(loops), K), -1, dtype=np.intp)
    loop_alpha = np.zeros((len(loops), K))
    for i, lp in enumerate(loops):
        for j, (c, alpha) in enumerate(lp):
            loop_crease[i, j], loop_alpha[i, j] = c, alpha
    return np.array(interior, dtype=np.intp), loop_crease, loop_alpha


def _plate_tree(
    sheet: Sheet,
    groups: list[list[int]],
    plate_of_face: NDArray[np.intp],
    plates_lr: list[tuple[int, int]],
) -> dict[str, Any]:
    """The spanning tree of plates, breadth first from the held plate (the file's, else the
    base plate or plate nearest the centroid): the RigidSheet fields ``root``, ``order``,
    ``parent``, ``via``, ``left``, ``levels``, ``base_plates`` and ``base_paths``."""
    n_plates = len(groups)
    adj: list[list[tuple[int, int, bool]]] = [[] for _ in range(n_plates)]
    for c, (pl, pr) in enumerate(plates_lr):
        adj[pr].append((pl, c, True))
        adj[pl].append((pr, c, False))
    P = sheet.vertices
    cen = np.array([P[[v for f in g for v in sheet.faces[f]]].mean(axis=0) for g in groups])
    base = sorted({int(plate_of_face[f]) for f in sheet.base_faces})
    if sheet.held_face is not None:
        root = int(plate_of_face[sheet.held_face])
        if base and root not in base:
            raise OrigamiError("origami_sim:held_face must be one of origami_sim:base_faces")
    else:
        pick = base if base else list(range(n_plates))
        root = pick[int(np.argmin(np.linalg.norm(cen[pick] - P.mean(axis=0), axis=1)))]
    parent = np.full(n_plates, -2, dtype=np.intp)
    via = np.full(n_plates, -1, dtype=np.intp)
    left = np.zeros(n_plates, dtype=bool)
    depth = np.zeros(n_plates, dtype=np.intp)
    parent[root] = -1
    order = [root]
    queue = deque([root])
    while queue:
        p = queue.popleft()
        for q, c, is_left in adj[p]:
            if parent[q] == -2:
                parent[q], via[q], left[q], depth[q] = p, c, is_left, depth[p] + 1
                order.append(q)
                queue.append(q)
    if (parent == -2).any():  # pragma: no cover - read_fold refuses disconnected sheets
        raise OrigamiError("the plates are not all connected by creases")
    order_arr = np.array(order, dtype=np.intp)
    levels = tuple(order_arr[depth[order_arr] == d] for d in range(1, int(depth.max()) + 1))
    base_plates = np.array([p for p in base if p != root], dtype=np.intp)
    paths = []
    for p in base_plates.tolist():
        chain = []
        while parent[p] >= 0:
            chain.append(int(via[p]))
            p = int(parent[p])
        paths.append(np.array(chain[::-1], dtype=np.intp))
    return dict(
        root=root, order=order_arr, parent=parent, via=via, left=left, levels=levels,
        base_plates=base_plates, base_paths=tuple(paths),
    )  # fmt: skip


def _key(e: NDArray[np.intp]) -> tuple[int, int]:
    a, b = int(e[0]), int(e[1])
    return (a, b) if a < b else (b, a)


def _check_disc(sheet: Sheet, owners: dict[tuple[int, int], list[int]]) -> None:
    """Refuse a sheet with holes: χ = V' - E' + F of the glued surface must be 1 (a disc)."""
    glued = {
        k
        for e, (a, b) in enumerate(sheet.edges.tolist())
        if len(_fs := owners.get(k := (min(a, b), max(a, b)), [])) == 2
        and sheet.assignment[e] != "C"
    }
    n_edges = sum(1 if k in glued else len(fs) for k, fs in owners.items())
    # Vertices split where cuts or boundaries open their fan: count fans (face components).
    fan_parent: dict[tuple[int, int], tuple[int, int]] = {}

    def find(x: tuple[int, int]) -> tuple[int, int]:
        while fan_parent[x] != x:
            fan_parent[x] = fan_parent[fan_parent[x]]
            x = fan_parent[x]
        return x

    for f, cyc in enumerate(sheet.faces):
        for v in cyc:
            fan_parent[(v, f)] = (v, f)
    for k in glued:
        f1, f2 = owners[k]
        for v in k:
            fan_parent[find((v, f1))] = find((v, f2))
    n_vertices = len({find(x) for x in fan_parent})
    chi = n_vertices - n_edges + len(sheet.faces)
    if chi != 1:
        raise OrigamiError(
            f"{sheet.title or 'the sheet'} has {1 - chi} hole(s) (its plates do not form a disc): "
            "rigid folding here closes loops around vertices only; fill the holes with faces"
        )


def _corner_pairs(
    sheet: Sheet,
    groups: list[list[int]],
    plate_of_face: NDArray[np.intp],
    plates_lr: list[tuple[int, int]],
) -> tuple[VertexPairs, NDArray[np.intp]]:
    """Plate corners (convex, one face) that share a vertex with another plate but no crease."""
    faces = sheet.faces
    P = sheet.vertices
    corners: list[tuple[int, int, int, int]] = []  # plate, v, next, prev
    at_vertex: dict[int, list[int]] = {}
    for f, cyc in enumerate(faces):
        m = len(cyc)
        for i, v in enumerate(cyc):
            nx, pv = cyc[(i + 1) % m], cyc[(i - 1) % m]
            d1, d2 = P[nx] - P[v], P[pv] - P[v]
            if d1[0] * d2[1] - d1[1] * d2[0] <= 0:  # reflex corner: not a sector below π
                continue
            at_vertex.setdefault(v, []).append(len(corners))
            corners.append((int(plate_of_face[f]), v, nx, pv))
    hinged = {frozenset(p) for p in plates_lr}
    pairs = []
    for ks in at_vertex.values():
        for i in range(len(ks)):
            for j in range(i + 1, len(ks)):
                pa, pb = corners[ks[i]][0], corners[ks[j]][0]
                if pa != pb and frozenset((pa, pb)) not in hinged:
                    pairs.append((ks[i], ks[j]))
    tris = np.array([c[1:] for c in corners], dtype=np.intp).reshape(-1, 3)
    idx = np.array(pairs, dtype=np.intp).reshape(-1, 2)
    return VertexPairs(idx, np.zeros_like(idx)), tris
