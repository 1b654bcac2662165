"""Rigid folding of any crease pattern: fold-angle kinematics of a sheet of polygonal plates.

The unknowns are the fold angles ρ (C,) of the creases (FOLD sign: valley > 0, seen from the
sheet's +z side). Plates keep their shape by construction; a fold-angle vector is a folded
state of the sheet exactly when every interior vertex closes (Belcastro & Hull; Tachi):

    R_v(ρ) = Π_i Rx(ρ_{c_i}) · Rz(α_i) = I,

the product running counter-clockwise over the creases c_i at v (x along the crease, out from
the vertex) with α_i the sector angle to the next crease; F edges inside a plate add their sector
and no rotation. For a sheet that is a topological disc these conditions are also sufficient:
every loop of plates is a product of loops around interior vertices, so the plate poses placed
from one held plate along a spanning tree agree across every off-tree crease (the loop gap,
:func:`loop_gap`, checks it numerically). Sheets with holes need loop conditions around each
hole and are refused (:func:`rigid_sheet` says so).

* Residual: r_v = vee(R_v - R_vᵀ)/2, 3 rows per interior vertex. Its Jacobian is analytic:
  ∂R_v/∂ρ_i = [ω_i]× R_v with ω_i the crease's axis after the preceding rotations (= ω_i
  itself at a closed vertex), assembled sparse (scipy.sparse).
* DOF = C - rank J (singular values, relative tolerance RANK_RTOL). At the flat state every ω_i
  lies in the plane: the rows about the normal vanish and the flat state is singular, with
  C - 2·V_int first-order motions against C - rank J at a folded state.
* Branch choice (rigid foldability): the flat state is a bifurcation point where every branch
  meets, and first-order motions (tangents) do not tell them apart: a degree-4 vertex has a
  2-dimensional space of them but two 1-dimensional branches. The branch is found instead
  at a small but finite fold, where the exact conditions hold only on real branches: the fold
  angles are written ρ_i = ε·m_i·exp(u_i) with m_i the crease's assigned sign (U creases:
  ρ_i = ε·u_i, either sign), so every M and V crease folds strictly with its assignment, and
  Levenberg-Marquardt solves the closure conditions (the in-plane rows scaled by 1/ε, the
  rows about the normal, second order near flat, by 1/ε²) with the geometric mean of the
  assigned |ρ_i| fixed at ε. A pattern is *rigidly foldable with its assignment* when a
  solution exists with every assigned crease folded (|ρ_i| > 1e-3 of the mean); otherwise
  :class:`NotRigidlyFoldable` names the crease that would have to stay flat or the vertex
  that cannot close. Where no local solve from flat finds the branch (large sheets mix fold
  angles of order δ and √δ near flat: the n = 15 lattice) and the file gives a folded state
  (``edges_foldAngle`` of every assigned crease, of its sign) that closes, the seed is
  reached from that state instead, down the drive's straight line towards flat
  (:func:`_descend`). Where a crease crosses flat on that way, the seed is reached along a
  curve on the solution set instead, every crease keeping its sign (:func:`_descend_curved`),
  and the drive runs back along that curve through waypoints to the file's state
  (:func:`curve_drive`); where no such curve is found either, the refusal says so.
* Driving: DOF driving creases D (the user's, or the pivot creases of the null space at the
  seed, preferring creases with target angles) move linearly in the fold parameter t,
  ρ_D(t) = t·ρ*_D (or along the waypoints of a curved drive), towards their targets ρ*_D
  (the file's ``edges_foldAngle``, else the seed's direction scaled so that the largest
  reaches 180°); the other creases follow from the closure conditions (Gauss-Newton on the
  sparse normal equations, SuperLU). t = 1 is the target.
* The range ends at the target, where a crease reaches the plates' fold limit, where two plates
  that share only a vertex meet (the exact sector test of
  :func:`~origami_sim.kinematics.contact.vertex_pair_hits`), where plates that share no
  vertex meet (:func:`distant_intersections`, on sheets of up to DISTANT_MAX_PLATES plates),
  at a lock where the drive cannot advance (the Jacobian of the followers turns singular),
  or where an assigned crease returns to flat (past it the sheet would fold that crease
  against its assignment: the motion of the assignment ends there).

Pure NumPy and SciPy: no mujoco, no gymnasium.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, cast

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

from origami_sim.errors import OrigamiError
from origami_sim.kinematics.contact import (
    DEFAULT_FOLD_LIMIT,
    VertexPairs,
    triangles_intersect,
    vertex_pair_hits,
)
from origami_sim.patterns.sheet import Sheet, _edge_faces

Array = NDArray[np.float64]

#: Relative rank tolerance on singular values (sparse route).
RANK_RTOL = 1e-9
#: ... and through the eigenvalues of JᵀJ (dense route): σ_i counts towards the rank if
#: σ_i > GRAM_RTOL·σ_max, i.e. λ_i > GRAM_RTOL²·λ_max (JᵀJ squares the conditioning, so the
#: tolerance sits above its rounding, ~1e-16·λ_max; the smallest non-null σ of most patterns
#: here are above ~1e-4·σ_max, the null ones at ~1e-8 of it or below; large lattices near flat
#: have non-null σ below 1e-6·σ_max, which GRAM_FLOOR hands to the SVD).
GRAM_RTOL = 1e-6
#: Below this fraction of λ_max an eigenvalue of JᵀJ is rounding (σ null); between it and
#: GRAM_RTOL² the Gram route cannot tell, and the SVD decides (:func:`_null_dense`).
GRAM_FLOOR = 1e-15
#: Fold scale of the branch seed [rad] (geometric mean of the assigned |fold angles|).
SEED_EPS = 1e-2
#: A seed crease smaller than this fraction of the largest stays flat: not a fold of its sign.
SEED_FLAT = 1e-3
#: ... and no seed crease may exceed SEED_SPAN·SEED_EPS (the seed stays near flat).
SEED_SPAN = 20.0
#: Closure residual [rad] at which a state counts as folded exactly.
CLOSE_TOL = 1e-11
#: Largest crease-angle change between two path points [rad] (samples stay dense).
MAX_STEP_ANGLE = math.radians(5.0)
#: Smallest relative shrink step of the curved descent (:func:`_descend_curved`).
CURVE_MIN_STEP = 1e-3
#: Dense SVD up to this many creases; above, the smallest eigenvalues of JᵀJ (shift-invert).
DENSE_LIMIT = 2500

END_REASONS = ("target", "crease_limit", "self_intersection", "lock", "crease_flat")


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
    faces = sheet.faces
    V = sheet.vertices.shape[0]
    groups = sheet.plates()
    plate_of_face = np.empty(len(faces), dtype=np.intp)
    for p, g in enumerate(groups):
        plate_of_face[g] = p
    owners = _edge_faces(faces)
    # Which face has the directed edge a -> b (counter-clockwise faces: it lies left of it).
    left_of: dict[tuple[int, int], int] = {}
    for f, cyc in enumerate(faces):
        for i, a in enumerate(cyc):
            left_of[(a, cyc[(i + 1) % len(cyc)])] = f
    crease_edge, ends, plates_lr, mv, target = [], [], [], [], []
    for e, (a, b) in enumerate(sheet.edges.tolist()):
        asg = sheet.assignment[e]
        fs = owners.get((min(a, b), max(a, b)), [])
        if asg not in "MVU" or len(fs) != 2:
            continue
        fl = left_of.get((a, b))
        if fl is None:
            a, b = b, a
            fl = left_of[(a, b)]
        fr = left_of[(b, a)]
        pl, pr = int(plate_of_face[fl]), int(plate_of_face[fr])
        if pl == pr:
            raise OrigamiError(
                f"crease {sheet.edge_names[e]} ({asg}) lies inside one plate: the F edges around "
                "it join its two sides; make them creases or this edge F"
            )
        crease_edge.append(e)
        ends.append((a, b))
        plates_lr.append((pl, pr))
        mv.append({"M": -1, "V": 1, "U": 0}[asg])
        target.append(math.radians(sheet.fold_angle[e]))
    C = len(crease_edge)
    if C == 0:
        raise OrigamiError(f"{sheet.title or 'the sheet'} has no creases (M, V or U edges)")
    crease_of_edge = {int(e): c for c, e in enumerate(crease_edge)}
    _check_disc(sheet, owners)

    # Interior vertices: every incident edge has two faces and is a crease or F.
    inc: list[list[int]] = [[] for _ in range(V)]
    for e, (a, b) in enumerate(sheet.edges.tolist()):
        inc[a].append(e)
        inc[b].append(e)
    P = sheet.vertices
    interior, loops = [], []
    for v in range(V):
        es = inc[v]
        if not es:
            continue
        ok = all(
            sheet.assignment[e] in "MVUF" and len(owners.get(_key(sheet.edges[e]), [])) == 2
            for e in es
        )
        if not ok:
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

    # Spanning tree of plates from the one nearest the centroid, breadth first (levels).
    n_plates = len(groups)
    adj: list[list[tuple[int, int, bool]]] = [[] for _ in range(n_plates)]
    for c, (pl, pr) in enumerate(plates_lr):
        adj[pr].append((pl, c, True))
        adj[pl].append((pr, c, False))
    cen = np.array([P[[v for f in g for v in faces[f]]].mean(axis=0) for g in groups])
    base = sorted({int(plate_of_face[f]) for f in sheet.base_faces})
    if sheet.held_face is not None:
        root = int(plate_of_face[sheet.held_face])
        if base and root not in base:
            raise OrigamiError("origami_sim:held_face must be one of origami_sim:base_faces")
    else:
        pick = base if base else list(range(len(groups)))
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
    pairs, tris = _corner_pairs(sheet, groups, plate_of_face, plates_lr)
    base_plates = np.array([p for p in base if p != root], dtype=np.intp)
    paths = []
    for p in base_plates.tolist():
        chain = []
        while parent[p] >= 0:
            chain.append(int(via[p]))
            p = int(parent[p])
        paths.append(np.array(chain[::-1], dtype=np.intp))
    return RigidSheet(
        sheet=sheet,
        plate_faces=tuple(tuple(g) for g in groups),
        plate_of_face=plate_of_face,
        crease_edge=np.array(crease_edge, dtype=np.intp),
        crease_ends=np.array(ends, dtype=np.intp),
        crease_plates=np.array(plates_lr, dtype=np.intp),
        mv=np.array(mv, dtype=np.int8),
        target=np.array(target),
        names=tuple(sheet.edge_names[e] for e in crease_edge),
        interior=np.array(interior, dtype=np.intp),
        loop_crease=loop_crease,
        loop_alpha=loop_alpha,
        root=root,
        order=order_arr,
        parent=parent,
        via=via,
        left=left,
        vertices3=np.column_stack([P, np.zeros(V)]),
        corner_pairs=pairs,
        corner_tris=tris,
        levels=levels,
        base_plates=base_plates,
        base_paths=tuple(paths),
    )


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


# ----------------------------------------------------------------------------------------------
# Closure conditions
# ----------------------------------------------------------------------------------------------


def _rx(a: Array) -> Array:
    c, s = np.cos(a), np.sin(a)
    R = np.zeros((*a.shape, 3, 3))
    R[..., 0, 0] = 1.0
    R[..., 1, 1], R[..., 1, 2], R[..., 2, 1], R[..., 2, 2] = c, -s, s, c
    return R


def _rz(a: Array) -> Array:
    c, s = np.cos(a), np.sin(a)
    R = np.zeros((*a.shape, 3, 3))
    R[..., 2, 2] = 1.0
    R[..., 0, 0], R[..., 0, 1], R[..., 1, 0], R[..., 1, 1] = c, -s, s, c
    return R


def _vee_skew(M: Array) -> Array:
    """vee((M - Mᵀ)/2) over the last two axes: (..., 3)."""
    return 0.5 * np.stack(
        [M[..., 2, 1] - M[..., 1, 2], M[..., 0, 2] - M[..., 2, 0], M[..., 1, 0] - M[..., 0, 1]],
        axis=-1,
    )


def _loops(rs: RigidSheet, rho: Array) -> tuple[Array, Array]:
    """(Vi, 3, 3) loop products and (Vi, K, 3) crease axes ω after the preceding rotations."""
    lc = rs.loop_crease
    ang = np.where(lc >= 0, rho[np.maximum(lc, 0)], 0.0)
    Vi, K = lc.shape
    R = np.broadcast_to(np.eye(3), (Vi, 3, 3)).copy()
    omega = np.empty((Vi, K, 3))
    step = _rx(ang) @ _rz(rs.loop_alpha)  # (Vi, K, 3, 3)
    for j in range(K):
        omega[:, j] = R[:, :, 0]
        R = R @ step[:, j]
    return R, omega


def residual(rs: RigidSheet, rho: Array) -> Array:
    """(3·Vi + 3·B,) closure residual vee(skew(R_v)) of every interior vertex [rad], then the
    base-plane rows of every base plate (:func:`_base_rows`)."""
    R, _ = _loops(rs, np.asarray(rho, dtype=float))
    r = _vee_skew(R).ravel()
    if rs.base_plates.size:
        r = np.concatenate([r, _base_rows(rs, np.asarray(rho, dtype=float))[0]])
    return r


def _base_terms(rs: RigidSheet) -> dict[str, NDArray[Any]]:
    """What :func:`_base_rows` needs of the sheet, flattened over every (base plate, crease on
    its tree path) pair and built once: the pair's base-plate row, parent plate, the crease's
    axis (signed for the child's side) and its first end, in the flat sheet."""
    got = rs._cache.get("base_terms")
    if isinstance(got, dict):
        return got
    X = rs.vertices3
    idx, cs, pars, axes, ends = [], [], [], [], []
    for i, chain in enumerate(rs.base_paths):
        for c in chain.tolist():
            child = _child_of(rs, c)
            e = X[rs.crease_ends[c, 1]] - X[rs.crease_ends[c, 0]]
            e = e / np.linalg.norm(e)
            idx.append(i)
            cs.append(c)
            pars.append(int(rs.parent[child]))
            axes.append(e if rs.left[child] else -e)
            ends.append(X[rs.crease_ends[c, 0]])
    k = np.array(idx, dtype=np.intp)
    terms: dict[str, NDArray[Any]] = {
        "pair_row": k,
        "parent": np.array(pars, dtype=np.intp),
        "axis": np.array(axes, dtype=float).reshape(-1, 3),
        "end": np.array(ends, dtype=float).reshape(-1, 3),
        "first_vertex": np.array(
            [rs.plate_vertices(p)[0] for p in rs.base_plates.tolist()], dtype=np.intp
        ),
        # Each pair fills its crease's column in the plate's three rows.
        "rows": (3 * k[:, None] + np.arange(3)).T.ravel(),
        "cols": np.tile(np.array(cs, dtype=np.intp), 3),
    }
    rs._cache["base_terms"] = terms
    return terms


def _base_rows(rs: RigidSheet, rho: Array) -> tuple[Array, sp.csr_matrix]:
    """Rows holding the base plates in the root's plane: for each, the tilt of its normal
    (R_p[0, 2], R_p[1, 2]) and the height of its first vertex [file units], with their
    Jacobian: every crease c on the plate's tree path turns it about its world axis ω_c
    through a_c, so ∂R_p/∂ρ_c = [ω_c]× R_p and ∂x/∂ρ_c = ω_c × (x - a_c). (Vectorised over
    every plate and crease: the closure of a large lattice's FOLD export calls it at every
    solve.)"""
    R, t = plate_poses(rs, rho)
    T = _base_terms(rs)
    bp = rs.base_plates
    Rb = R[bp]  # (B, 3, 3)
    x = np.einsum("bij,bj->bi", Rb, rs.vertices3[T["first_vertex"]]) + t[bp]  # (B, 3)
    res = np.stack([Rb[:, 0, 2], Rb[:, 1, 2], x[:, 2]], axis=1).ravel()
    k, par = T["pair_row"], T["parent"]
    Rpar = R[par]
    w = np.einsum("mij,mj->mi", Rpar, T["axis"])  # (M, 3) crease axes, world
    d = x[k] - (np.einsum("mij,mj->mi", Rpar, T["end"]) + t[par])  # x - a
    Rk = Rb[k]
    d02 = w[:, 1] * Rk[:, 2, 2] - w[:, 2] * Rk[:, 1, 2]
    d12 = w[:, 2] * Rk[:, 0, 2] - w[:, 0] * Rk[:, 2, 2]
    dz = w[:, 0] * d[:, 1] - w[:, 1] * d[:, 0]  # (ω × (x - a))_z
    vals = np.concatenate([d02, d12, dz])
    J = sp.csr_matrix((vals, (T["rows"], T["cols"])), shape=(3 * len(bp), rs.n_creases))
    return res, J


def _child_of(rs: RigidSheet, c: int) -> int:
    """The plate whose tree edge to its parent is crease c."""
    got = rs._cache.get("child_of")
    if got is None:
        got = {int(rs.via[p]): p for p in range(rs.n_plates) if rs.via[p] >= 0}
        rs._cache["child_of"] = got
    return got[c]  # type: ignore[index]


def closure(rs: RigidSheet, rho: Array) -> tuple[Array, sp.csr_matrix]:
    """Residual (3·Vi + 3·B,) and its Jacobian ∂r/∂ρ (rows, C), sparse, analytic."""
    r, (vals, rows, cols), shape, base = _closure_terms(rs, np.asarray(rho, dtype=float))
    J = sp.csr_matrix((vals, (rows, cols)), shape=shape)
    if base is not None:
        r = np.concatenate([r, base[0]])
        J = sp.vstack([J, base[1]]).tocsr()
    return r, J


def closure_dense(rs: RigidSheet, rho: Array) -> tuple[Array, Array]:
    """:func:`closure` with a dense Jacobian: for small sheets, where the sparse containers'
    own overhead costs more than the arithmetic (the kinematic reference of a simulation
    solves at every sample)."""
    r, (vals, rows, cols), shape, base = _closure_terms(rs, np.asarray(rho, dtype=float))
    J = np.zeros(shape)
    J[rows, cols] = vals  # one entry per (vertex row, crease): no duplicates
    if base is not None:
        r = np.concatenate([r, base[0]])
        J = np.vstack([J, base[1].toarray()])
    return r, J


def _closure_terms(
    rs: RigidSheet, rho: Array
) -> tuple[
    Array,
    tuple[Array, NDArray[np.intp], NDArray[np.intp]],
    tuple[int, int],
    tuple[Array, sp.csr_matrix] | None,
]:
    """Vertex residual, the Jacobian's (values, rows, cols) and shape, and the base rows."""
    R, omega = _loops(rs, rho)
    r = _vee_skew(R).ravel()
    lc = rs.loop_crease
    vi, j = np.nonzero(lc >= 0)
    w = omega[vi, j]  # (m, 3)
    W = np.zeros((len(vi), 3, 3))
    W[:, 0, 1], W[:, 0, 2], W[:, 1, 2] = -w[:, 2], w[:, 1], -w[:, 0]
    W[:, 1, 0], W[:, 2, 0], W[:, 2, 1] = w[:, 2], -w[:, 1], w[:, 0]
    d = _vee_skew(W @ R[vi])  # (m, 3)
    rows = (3 * vi[:, None] + np.arange(3)).ravel()
    cols = np.repeat(lc[vi, j], 3)
    base = _base_rows(rs, rho) if rs.base_plates.size else None
    return r, (d.ravel(), rows, cols), (3 * lc.shape[0], rs.n_creases), base


def closure_error(rs: RigidSheet, rho: Array) -> float:
    """Largest ‖R_v - I‖ (Frobenius) over the interior vertices: 0 on a folded state."""
    out = 0.0
    if rs.loop_crease.shape[0]:
        R, _ = _loops(rs, np.asarray(rho, dtype=float))
        out = float(np.linalg.norm(R - np.eye(3), axis=(1, 2)).max())
    if rs.base_plates.size:
        out = max(out, float(np.abs(_base_rows(rs, np.asarray(rho, dtype=float))[0]).max()))
    return out


# ----------------------------------------------------------------------------------------------
# Poses
# ----------------------------------------------------------------------------------------------


def _axis_rot(e: Array, a: Array) -> Array:
    """(m, 3, 3) rotations by a (m,) about unit axes e (m, 3) (Rodrigues)."""
    K = np.zeros((len(a), 3, 3))
    K[:, 0, 1], K[:, 0, 2], K[:, 1, 2] = -e[:, 2], e[:, 1], -e[:, 0]
    K[:, 1, 0], K[:, 2, 0], K[:, 2, 1] = e[:, 2], -e[:, 1], e[:, 0]
    s, c = np.sin(a)[:, None, None], np.cos(a)[:, None, None]
    return np.eye(3) + s * K + (1 - c) * (K @ K)


def plate_poses(rs: RigidSheet, rho: Array) -> tuple[Array, Array]:
    """Each plate's pose (R (P, 3, 3), t (P, 3)) with the root plate held: x = R·x_flat + t."""
    rho = np.asarray(rho, dtype=float)
    n = rs.n_plates
    R = np.zeros((n, 3, 3))
    t = np.zeros((n, 3))
    R[rs.root] = np.eye(3)
    X = rs.vertices3
    for lev in rs.levels:
        c = rs.via[lev]
        a = X[rs.crease_ends[c, 0]]
        e = X[rs.crease_ends[c, 1]] - a
        e /= np.linalg.norm(e, axis=1, keepdims=True)
        # A left child turns about +ê by ρ relative to its parent (valley > 0), a right one -ê.
        Q = _axis_rot(np.where(rs.left[lev][:, None], e, -e), rho[c])
        Rp, tp = R[rs.parent[lev]], t[rs.parent[lev]]
        R[lev] = Rp @ Q
        t[lev] = np.einsum("mij,mj->mi", Rp, a - np.einsum("mij,mj->mi", Q, a)) + tp
    return R, t


def _copies(rs: RigidSheet) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    got = rs._cache.get("copies")
    if got is None:
        pl, vs = [], []
        for p in range(rs.n_plates):
            for v in rs.plate_vertices(p):
                pl.append(p)
                vs.append(v)
        got = (np.array(pl, dtype=np.intp), np.array(vs, dtype=np.intp))
        rs._cache["copies"] = got
    return got  # type: ignore[return-value]


def vertex_copies_of_poses(rs: RigidSheet, R: Array, t: Array) -> Array:
    """(..., K, 3) every plate's copy of each of its vertices (the copies of :func:`_copies`)
    placed by plate poses R (..., P, 3, 3), t (..., P, 3) [file units]."""
    pl, vs = _copies(rs)
    return np.asarray(
        np.einsum("...kij,kj->...ki", R[..., pl, :, :], rs.vertices3[vs]) + t[..., pl, :]
    )


def positions(rs: RigidSheet, rho: Array) -> Array:
    """(V, 3) vertex positions [file units], each from the first plate that has it."""
    X = vertex_copies_of_poses(rs, *plate_poses(rs, rho))
    vs = _copies(rs)[1]
    out = np.zeros_like(rs.vertices3)
    first = np.unique(vs, return_index=True)[1]
    out[vs[first]] = X[first]
    return out


def loop_gap(rs: RigidSheet, rho: Array) -> float:
    """Largest distance between two plates' copies of one vertex [file units]: 0 when the
    plates placed along the tree agree across every off-tree crease."""
    return loop_gap_of_poses(rs, *plate_poses(rs, rho))


def loop_gap_of_poses(rs: RigidSheet, R: Array, t: Array) -> float:
    """:func:`loop_gap` of plate poses R (P, 3, 3), t (P, 3) [file units] (e.g. measured)."""
    return float(loop_gaps_of_poses(rs, R, t))


def loop_gaps_of_poses(rs: RigidSheet, R: Array, t: Array) -> Array:
    """(...) :func:`loop_gap` of plate poses R (..., P, 3, 3), t (..., P, 3) [file units]: the
    largest distance of a vertex's copy from its first copy."""
    X = vertex_copies_of_poses(rs, R, t)
    return np.asarray(np.linalg.norm(X - X[..., _first_copy(rs), :], axis=-1).max(axis=-1))


def _first_copy(rs: RigidSheet) -> NDArray[np.intp]:
    """(K,) for each vertex copy of :func:`_copies`, the index of its vertex's first copy."""
    got = rs._cache.get("first_copy")
    if got is None:
        _, first, inverse = np.unique(_copies(rs)[1], return_index=True, return_inverse=True)
        got = np.asarray(first[inverse], dtype=np.intp)
        rs._cache["first_copy"] = got
    return got  # type: ignore[return-value]


def fold_angles_from_positions(rs: RigidSheet, R: Array) -> Array:
    """(..., C) fold angles [rad] measured from plate rotations R (..., P, 3, 3): the angle
    from the left plate's normal to the right one's about the crease, FOLD sign."""
    X = rs.vertices3
    e = X[rs.crease_ends[:, 1]] - X[rs.crease_ends[:, 0]]
    Rl, Rr = R[..., rs.crease_plates[:, 0], :, :], R[..., rs.crease_plates[:, 1], :, :]
    ew = np.einsum("...cij,cj->...ci", Rl, e)
    n1, n2 = Rl[..., :, 2], Rr[..., :, 2]
    sin = np.einsum("...i,...i->...", np.cross(n2, n1), ew)
    cos = np.einsum("...i,...i->...", n1, n2) * np.linalg.norm(ew, axis=-1)
    return np.asarray(np.arctan2(sin, cos))


def self_intersections(rs: RigidSheet, rho: Array) -> NDArray[np.intp]:
    """(k, 2) plate pairs sharing only a vertex that intersect beyond it."""
    return self_intersections_of_poses(rs, *plate_poses(rs, rho))


def self_intersections_of_poses(rs: RigidSheet, R: Array, t: Array) -> NDArray[np.intp]:
    """:func:`self_intersections` of plate poses R (P, 3, 3), t (P, 3) [file units]."""
    hits = corner_pair_hits(rs, R, t)
    plate = _corner_plate(rs)
    return np.asarray(plate[rs.corner_pairs.pairs[hits]], dtype=np.intp).reshape(-1, 2)


def corner_pair_hits(rs: RigidSheet, R: Array, t: Array) -> NDArray[np.bool_]:
    """(..., K) which of the K corner pairs (plates sharing only a vertex) intersect beyond it,
    from plate poses R (..., P, 3, 3), t (..., P, 3) [file units]."""
    if rs.corner_pairs.pairs.size == 0:
        return np.zeros((*R.shape[:-3], 0), dtype=bool)
    plate = _corner_plate(rs)
    Xc = (
        np.einsum("...kij,kmj->...kmi", R[..., plate, :, :], rs.vertices3[rs.corner_tris])
        + t[..., plate, None, :]
    )
    return vertex_pair_hits(Xc, rs.corner_pairs)


#: Sheets of at most this many plates also test plates that share no vertex along the path
#: (above it the kinematic range leaves them to MuJoCo's contacts: the pair count of a
#: compactly folded sheet grows too fast).
DISTANT_MAX_PLATES = 150


def _triangles(
    rs: RigidSheet,
) -> tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.int64]]:
    """Every plate cut into triangles (convex pieces fanned), as (T, 3) vertex indices and
    (T,) plates, and the plate pairs that share a vertex, as sorted keys a·P + b (a < b; those
    are tested at their vertex)."""
    got = rs._cache.get("triangles")
    if got is None:
        from origami_sim.kinematics.solids import convex_pieces

        X = rs.vertices3
        tris, plates = [], []
        for p in range(rs.n_plates):
            for f in rs.plate_faces[p]:
                cyc = list(rs.sheet.faces[f])
                for piece in convex_pieces(X[cyc, :2]):
                    vs = [cyc[i] for i in piece]
                    for k in range(1, len(vs) - 1):
                        tris.append((vs[0], vs[k], vs[k + 1]))
                        plates.append(p)
        at_vertex: dict[int, set[int]] = {}
        for p in range(rs.n_plates):
            for v in rs.plate_vertices(p):
                at_vertex.setdefault(v, set()).add(p)
        P = rs.n_plates
        near = np.unique(
            np.array(
                [a * P + b for ps in at_vertex.values() for a in ps for b in ps if a < b],
                dtype=np.int64,
            )
        )
        got = (np.array(tris, dtype=np.intp), np.array(plates, dtype=np.intp), near)
        rs._cache["triangles"] = got
    return got  # type: ignore[return-value]


def distant_intersections(rs: RigidSheet, rho: Array) -> NDArray[np.intp]:
    """(k, 2) plate pairs that share no vertex and touch or intersect at ``rho`` (mid-planes):
    a k-d tree on the triangles' centres finds the candidates, the separating-axis test of
    :func:`~origami_sim.kinematics.contact.triangles_intersect` decides."""
    from scipy.spatial import cKDTree

    tri, plate, near = _triangles(rs)
    R, t = plate_poses(rs, rho)
    T = np.einsum("kij,kmj->kmi", R[plate], rs.vertices3[tri]) + t[plate][:, None, :]
    c = T.mean(axis=1)
    rad = float(np.linalg.norm(T - c[:, None, :], axis=2).max())
    pairs = cKDTree(c).query_pairs(2 * rad * (1 + 1e-9), output_type="ndarray")
    if len(pairs) == 0:
        return np.zeros((0, 2), dtype=np.intp)
    pa, pb = plate[pairs[:, 0]], plate[pairs[:, 1]]
    lo, hi = np.minimum(pa, pb), np.maximum(pa, pb)
    keep = (lo != hi) & ~np.isin(lo.astype(np.int64) * rs.n_plates + hi, near)
    if not keep.any():
        return np.zeros((0, 2), dtype=np.intp)
    k = pairs[keep]
    scale = float(np.ptp(rs.vertices3, axis=0).max())
    hit = triangles_intersect(T[k[:, 0]], T[k[:, 1]], tol=1e-9 * scale)
    out = np.stack([lo[keep][hit], hi[keep][hit]], axis=1)
    return np.unique(out, axis=0) if len(out) else out.reshape(0, 2)


def _corner_plate(rs: RigidSheet) -> NDArray[np.intp]:
    got = rs._cache.get("corner_plate")
    if got is None:
        tri = rs.corner_tris
        # The plate of each corner: the plate of a face holding the directed edge v -> next.
        left_of: dict[tuple[int, int], int] = {}
        for f, cyc in enumerate(rs.sheet.faces):
            for i, a in enumerate(cyc):
                left_of[(a, cyc[(i + 1) % len(cyc)])] = f
        got = np.array(
            [rs.plate_of_face[left_of[(int(v), int(nx))]] for v, nx, _ in tri.tolist()],
            dtype=np.intp,
        )
        rs._cache["corner_plate"] = got
    return got  # type: ignore[return-value]


# ----------------------------------------------------------------------------------------------
# Mobility
# ----------------------------------------------------------------------------------------------


def null_space(rs: RigidSheet, rho: Array, rtol: float = RANK_RTOL) -> Array:
    """(C, d) orthonormal basis of the first-order motions at ``rho`` (null space of J).

    Remembered for the last NULL_MEMO states asked about: the curved descent and the drive
    through its states (:func:`curve_drive`) ask for the same ones (at n = 20, 570 creases,
    each takes ~0.1 s). The caller must not modify the basis."""
    rho = np.asarray(rho, dtype=float)
    memo = cast("dict[tuple[bytes, float], Array]", rs._cache.setdefault("null_space", {}))
    key = (rho.tobytes(), rtol)
    got = memo.get(key)
    if got is None:
        got = _null_space(rs, rho, rtol)
        got.setflags(write=False)
        if len(memo) >= NULL_MEMO:
            del memo[next(iter(memo))]  # the oldest
        memo[key] = got
    return got


#: How many states' null spaces :func:`null_space` remembers.
NULL_MEMO = 64


def _null_space(rs: RigidSheet, rho: Array, rtol: float) -> Array:
    _, J = closure(rs, rho)
    C = rs.n_creases
    if J.shape[0] == 0:
        return np.eye(C)
    if C <= DENSE_LIMIT:
        return _null_dense(J, rtol)
    # Large sheets: the smallest eigenpairs of JᵀJ (its eigenvalues are σ², hence rtol²).
    A = (J.T @ J).tocsc()
    scale = float(spla.norm(A, 1))
    k = min(12, C - 1)
    while True:
        w, v = spla.eigsh(A, k=k, sigma=-1e-9 * scale, which="LM")
        keep = w < (rtol**2) * scale * 1e3
        if not keep.all() or k >= C - 1:  # one non-null eigenvalue found: the basis is whole
            return np.asarray(v[:, keep])
        k = min(2 * k, C - 1)


def dof(rs: RigidSheet, rho: Array) -> int:
    """Degrees of freedom at ``rho``: C - rank J (singular values only, where dense)."""
    C = rs.n_creases
    if C > DENSE_LIMIT:
        return int(null_space(rs, rho).shape[1])
    _, J = closure(rs, rho)
    if J.shape[0] == 0:
        return C
    return int(_null_dense(J, RANK_RTOL).shape[1])


def _null_dense(J: sp.csr_matrix, rtol: float) -> Array:
    """(C, d) orthonormal null space of J, dense: through the eigenpairs of JᵀJ (σ² and the
    right singular vectors, at a third of the SVD's cost) where they decide it, else through
    the SVD itself. JᵀJ resolves σ only down to ~1e-8·σ_max (its rounding is ~1e-16·λ_max), so
    an eigenvalue between that floor and GRAM_RTOL² of the largest is one the Gram route
    cannot call: there the singular values decide, at ``rtol``. (Measured: the n = 20 lattice
    read back as FOLD, 59° from flat, has its n - 1 = 19 null σ at ~1e-17·σ_max and the next
    at 3e-7 and 7e-7 of it: the Gram route alone counted 21.)"""
    w, V = np.linalg.eigh((J.T @ J).toarray())
    lam = max(float(w[-1]), 1e-300)
    null = w <= (GRAM_RTOL**2) * lam
    if not (null & (w > GRAM_FLOOR * lam)).any():
        return np.asarray(V[:, null])
    _, sv, Vt = np.linalg.svd(J.toarray())
    rank = int((sv > rtol * sv[0]).sum())
    return np.asarray(Vt[rank:].T)


# ----------------------------------------------------------------------------------------------
# The branch of an assignment
# ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Seed:
    """A state on the assignment's branch near flat.

    Attributes:
        fold: (C,) fold angles [rad].
        residual: closure error there.
        curve: (K, C) exact states from this seed to the file's folded state, where the seed
            was reached from that state along a curve (:func:`_descend_curved`), else None.
    """

    fold: Array
    residual: float
    curve: Array | None = None


def _lm(
    fun: Callable[[Array], tuple[Array, sp.csr_matrix]],
    x0: Array,
    done: Callable[[Array], bool],
    iters: int = 100,
) -> tuple[Array, float]:
    """Levenberg-Marquardt on a sparse least-squares problem fun(x) -> (res, J), until
    ``done(x)``."""
    x = x0.copy()
    r, J = fun(x)
    cost = float(r @ r)
    lam = 1e-3
    for _ in range(iters):
        if done(x):
            break
        JtJ = (J.T @ J).tocsc()
        g = J.T @ r
        diag = JtJ.diagonal()
        damp = sp.diags(lam * np.maximum(diag, 1e-12) + 1e-14)
        try:
            dx = spla.spsolve((JtJ + damp).tocsc(), -g, permc_spec="MMD_AT_PLUS_A")
        except RuntimeError:  # pragma: no cover - singular even damped
            lam *= 10
            continue
        if not np.isfinite(dx).all():
            lam *= 10
            continue
        xn = x + dx
        rn, Jn = fun(xn)
        cn = float(rn @ rn)
        if cn < cost:
            x, r, J, cost = xn, rn, Jn, cn
            lam = max(lam / 3, 1e-12)
        else:
            lam *= 4
            if lam > 1e12:
                break
    return x, cost


def _signs_ok(rs: RigidSheet, rho: Array, eps: float) -> bool:
    """Near flat, and every assigned crease folded with its sign (not relatively flat)."""
    signed = rs.mv != 0
    peak = float(np.abs(rho).max())
    return bool(
        peak <= SEED_SPAN * eps
        and (~signed | ((np.sign(rho) == rs.mv) & (np.abs(rho) > SEED_FLAT * peak))).all()
    )


def _against(rs: RigidSheet, rho: Array) -> NDArray[np.intp]:
    """Assigned creases folded against their assignment (or flat) in ``rho``."""
    return np.nonzero((rs.mv != 0) & (np.sign(rho) != rs.mv))[0]


def _orthant_walk(rs: RigidSheet, eps: float, pin: int, w: Array, iters: int = 300) -> Array | None:
    """A folded state at scale ε with the assigned signs, by walking on the solution set.

    Start from the first-order motion nearest the signs, project it onto the closure
    conditions (Gauss-Newton, minimum-norm steps), then descend a penalty on wrong signs
    along the solution set's tangent (the null space of the Jacobian) and project back, until
    every assigned crease has its sign. Dense linear algebra: for sheets up to DENSE_LIMIT
    creases (1-DOF tessellations need no walk: their seed is isolated once scaled)."""
    C = rs.n_creases
    signed = rs.mv != 0
    m = np.where(signed, rs.mv, 0).astype(float)
    pin_row = np.zeros(C)
    pin_row[pin] = 1.0 / eps
    N0 = null_space(rs, np.zeros(C))
    d = N0 @ (N0.T @ np.where(signed, m, 0.0))
    if not np.abs(d).max() > 0 or abs(d[pin]) < 1e-9 * np.abs(d).max():
        return None
    target_pin = eps * (m[pin] if signed[pin] else np.sign(d[pin]))
    x = d * (target_pin / d[pin])

    def system(x: Array) -> tuple[Array, Array]:
        r, J = closure(rs, x)
        A = np.vstack([(sp.diags(w) @ J).toarray(), pin_row[None, :]])
        return np.concatenate([w * r, [(x[pin] - target_pin) / eps]]), A

    def project(x: Array) -> Array | None:
        for _ in range(30):
            res, A = system(x)
            if closure_error(rs, x) < CLOSE_TOL and abs(x[pin] - target_pin) < 1e-12:
                return x
            x = x - np.linalg.lstsq(A, res, rcond=None)[0]
            if not np.isfinite(x).all() or np.abs(x).max() > 10 * SEED_SPAN * eps:
                return None
        return x if closure_error(rs, x) < CLOSE_TOL else None

    got = project(x)
    if got is None:
        return None
    x = got
    margin = 2 * SEED_FLAT
    for _ in range(iters):
        if _signs_ok(rs, x, eps):
            return x
        peak = float(np.abs(x).max())
        short = np.where(signed, np.maximum(margin * peak - m * x, 0.0), 0.0)  # > 0: wrong
        _, A = system(x)
        # Only Vᵀ is needed: the full U of a tall A (rows >= columns) costs most of the SVD.
        _, sv, vt = np.linalg.svd(A, full_matrices=A.shape[0] < A.shape[1])
        rank = int((sv > RANK_RTOL * sv[0]).sum())
        T = vt[rank:].T  # tangent of the solution set (scale fixed by the pin)
        if T.shape[1] == 0:
            return None
        step = T @ (T.T @ (m * short))
        size = float(np.abs(step).max())
        if size < 1e-14:
            return None
        got = project(x + step * min(1.0, 0.2 * eps / size))
        if got is None:
            return None
        x = got
    return None


def _seed_weights(rs: RigidSheet, eps: float) -> Array:
    """Row weights of the closure residual at fold scale ε: 1/ε in the plane, 1/ε² about
    the local normal (those rows are second order near flat), 1/ε for the base rows."""
    Vi = rs.loop_crease.shape[0]
    w = np.tile([1 / eps, 1 / eps, 1 / eps**2], Vi)
    return np.concatenate([w, np.full(3 * len(rs.base_plates), 1 / eps)])


def _seed_system(
    rs: RigidSheet, eps: float, pin: int, ray: tuple[NDArray[np.intp], Array] | None = None
) -> tuple[Callable[[Array], tuple[Array, Array]], Callable[[Array], tuple[Array, sp.csr_matrix]]]:
    """The seed's least-squares problem at scale ε (module docstring): ρ(u) with its
    derivative, and the weighted residual with its Jacobian in u, the scale set by ``pin``
    (u_pin = 0: |ρ_pin| = ε; an unassigned pin: ρ_pin = ε) and, with ``ray`` = (D, ρ*_D),
    ρ_D = ε·exp(λ)·ρ*_D/|ρ*_D| (λ = u[C])."""
    C = rs.n_creases
    signed = rs.mv != 0
    m = np.where(signed, rs.mv, 1).astype(float)
    w = _seed_weights(rs, eps)

    def rho_of(u: Array) -> tuple[Array, Array]:
        x = u[:C]
        ex = np.exp(np.clip(x, -50, 50))
        return np.where(signed, eps * m * ex, eps * x), np.where(signed, eps * m * ex, eps)

    dn = None if ray is None else ray[1] / np.linalg.norm(ray[1])

    def fun(u: Array) -> tuple[Array, sp.csr_matrix]:
        rho, drho = rho_of(u)
        r, J = closure(rs, rho)
        res = [w * r]
        blocks = [sp.diags(w) @ J @ sp.diags(drho)]
        # Scale: one crease (a sparse row: a dense one would fill the normal equations in).
        res.append(np.array([u[pin] - (0.0 if signed[pin] else 1.0)]))
        blocks.append(sp.csr_matrix(([1.0], ([0], [pin])), shape=(1, C)))
        if ray is None or dn is None:
            return np.concatenate(res), sp.vstack(blocks).tocsr()
        D = ray[0]
        # The ray's scale exp(λ), clipped as the creases' own are (a wild LM step must not
        # overflow).
        lam = math.exp(float(np.clip(u[C], -50, 50)))
        res.append((rho[D] - eps * lam * dn) / eps)
        blocks.append(sp.csr_matrix((drho[D] / eps, (np.arange(len(D)), D)), shape=(len(D), C)))
        J = sp.vstack(blocks).tocsr()
        col = np.zeros(J.shape[0])
        col[-len(D) :] = -lam * dn
        J = sp.hstack([J, sp.csr_matrix(col[:, None])]).tocsr()
        return np.concatenate(res), J

    return rho_of, fun


def _known_fold(rs: RigidSheet) -> Array | None:
    """The file's own folded state, if it gives one: its target fold angles, when every
    assigned crease has one of its sign (unassigned creases without one start flat)."""
    signed = rs.mv != 0
    tgt = rs.target
    if not np.isfinite(tgt[signed]).all() or not (np.sign(tgt[signed]) == rs.mv[signed]).all():
        return None
    return np.where(np.isfinite(tgt), tgt, 0.0)


@dataclass(frozen=True)
class Descent:
    """What :func:`_descend` found going from a folded state towards flat.

    Attributes:
        seed: (C,) the seed reached, or None.
        why: why not, a phrase (None with a seed, or where the folded state does not close).
        closes: whether the folded state closes (exactly, once its followers are solved).
        curve: (K, C) the states from the seed to the folded state, where the seed was
            reached along a curve rather than down the drive's line (else None).
    """

    seed: Array | None
    why: str | None
    closes: bool
    curve: Array | None = None


def _descend(
    rs: RigidSheet,
    known: Array,
    eps: float,
    ray: tuple[NDArray[np.intp], Array] | None = None,
    max_points: int = 400,
) -> Descent:
    """A seed reached from a folded state: down the drive's straight line towards flat.

    The driving creases D (the ray's, else DOF pivot creases of the null space at ``known``,
    preferring creases with targets) are held at t·ρ*_D (ρ*_D: the ray's directions, else
    ``known``'s own) while the others close the vertices (the path follower's Gauss-Newton);
    t falls from ``known``'s own value on the line until the state is a seed
    (:func:`_signs_ok` at scale ε). Every state on the way is exact, so the seed is on the
    branch that ``known`` is on, and on the drive's line. No seed where ``known`` does not
    close with D held, or where the line locks or a crease crosses flat before the seed's
    scale (then the file's assignment is its folded state's, not that of the way there).

    This is what makes large sheets with a folded state in their file tractable: near flat
    their branch mixes fold angles of order δ and √δ (the n = 15 lattice: 315 creases, 14
    DOF), and no local solve from flat finds it there.
    """
    if ray is not None:
        D, dirs = ray
    else:
        N = null_space(rs, known)
        if N.shape[1] == 0:
            return Descent(None, None, False)
        D = np.array(sorted(_pivots(N, np.isfinite(rs.target))), dtype=np.intp)
        dirs = known[D]
    if not np.abs(dirs).max(initial=0.0) > 0:
        return Descent(None, None, False)
    fol = _Follower(rs, SheetDrive(D, dirs, "file"))
    t = float(dirs @ known[D]) / float(dirs @ dirs)
    x = fol.solve(known, t * dirs, iters=20) if t > 0 else None
    if x is None:
        return Descent(None, None, False)
    h = 0.05 * t
    for _ in range(max_points):
        if _signs_ok(rs, x, eps):
            return Descent(x, None, True)
        if np.abs(x).max() <= eps:
            return _or_curved(rs, known, eps, ray, "it reaches flat with a crease left flat")
        wrong = _against(rs, x)
        if wrong.size:
            c = int(wrong[0])
            why = (
                f"{wrong.size} crease(s) cross flat on the way, first {rs.names[c]} "
                f"({'M' if rs.mv[c] < 0 else 'V'}) at {100 * t:.0f}% of the drive"
            )
            return _or_curved(rs, known, eps, ray, why)
        got = fol.tangent(x)
        if got is None:
            return _or_curved(rs, known, eps, ray, "the drive locks on the way")
        tn = max(t - h, 0.5 * t)
        y = fol.solve(x + (tn - t) * got[0], tn * dirs)
        if y is None:
            h /= 2
            if h < 1e-9 * t:
                return _or_curved(rs, known, eps, ray, "the drive locks on the way")
            continue
        t, x = tn, y
        h *= 1.5
    return _or_curved(rs, known, eps, ray, "it does not reach flat")


def _or_curved(
    rs: RigidSheet,
    known: Array,
    eps: float,
    ray: tuple[NDArray[np.intp], Array] | None,
    why: str,
) -> Descent:
    """Where the drive's straight line from the folded state does not reach a seed (``why``):
    a seed along a curve instead (:func:`_descend_curved`; not where the seed must lie on a
    given ray)."""
    curve = _descend_curved(rs, known, eps) if ray is None else None
    if curve is None:
        return Descent(None, why, True)
    return Descent(curve[0], None, True, curve)


def _retract(rs: RigidSheet, x: Array, iters: int = 30) -> Array | None:
    """The closed state nearest ``x`` (Gauss-Newton, minimum-norm steps, dense), or None."""
    for _ in range(iters):
        if closure_error(rs, x) < CLOSE_TOL:
            return x
        r, J = closure_dense(rs, x)
        x = x - np.linalg.lstsq(J, r, rcond=None)[0]
        if not np.isfinite(x).all():
            return None
    return x if closure_error(rs, x) < CLOSE_TOL else None


def _descend_curved(
    rs: RigidSheet, known: Array, eps: float, max_points: int = 400
) -> Array | None:
    """(K, C) exact states from a seed to a folded state: the seed reached from ``known``
    along a curve on the solution set towards flat, or None.

    Where the drive's straight line from ``known`` makes a crease cross flat, the sheet (of
    more than one DOF) may still fold there with every sign, along a curve: each step shrinks
    every crease by the same fraction h, as nearly as the solution set's tangent allows in
    the relative metric (least squares on Δρ_i/|ρ_i|, so a crease near flat is held to its
    share), then closes the vertices again (Gauss-Newton, minimum-norm). A step that would
    flip a sign or more than halve a crease is halved (down to CURVE_MIN_STEP). Every state
    on the way is exact and keeps every sign, so the seed reached is connected to ``known``
    by a rigid motion with the file's assignment. Dense linear algebra: for sheets of up to
    DENSE_LIMIT creases.
    (Measured: the n = 7 lattice read back as FOLD, patterns 13, 18, 45 and 50, whose straight
    descents cross flat at 34-59% of the drive, reach a seed in 11-16 steps.)"""
    if rs.n_creases > DENSE_LIMIT:
        return None
    signed = rs.mv != 0
    x = _retract(rs, known)
    if x is None or _against(rs, x).size:
        return None
    h = 0.05
    states = [x]
    T: Array | None = None  # the tangent at x, computed once per state
    for _ in range(max_points):
        if _signs_ok(rs, x, eps):
            return np.array(states[::-1])
        if T is None:
            T = null_space(rs, x)  # dense here (C <= DENSE_LIMIT); remembered for the drive
            if T.shape[1] == 0:
                return None
        peak = float(np.abs(x).max())
        # Relative metric for the assigned creases (never below 1e-6 of the peak), absolute
        # (on the peak's scale) for unassigned ones, which may pass through flat.
        scale = np.where(signed, np.maximum(np.abs(x), 1e-6 * peak), peak)
        a = np.linalg.lstsq(T / scale[:, None], -h * x / scale, rcond=None)[0]
        y = _retract(rs, x + T @ a)
        if y is None or _against(rs, y).size or (np.abs(y[signed]) < 0.5 * np.abs(x[signed])).any():
            h /= 2
            # Steps of 0.1 % mean a crease is pressed against flat: the curve is stuck at
            # the signs' boundary (every descent that succeeded on the n = 6 and 7 lattices'
            # exports kept h >= 0.019; the stuck ones crept at 1e-5 for 400 steps).
            if h < CURVE_MIN_STEP:
                return None
            continue
        x, T = y, None
        states.append(x)
        h = min(0.3, 1.5 * h)
    return None


def find_branch(
    rs: RigidSheet,
    ray: tuple[NDArray[np.intp], Array] | None = None,
    eps: float = SEED_EPS,
    tries: int = 12,
    start: Array | None = None,
) -> Seed:
    """A folded state near flat on the branch of the assignment (module docstring).

    ``ray`` = (creases D, directions ρ*_D): also require ρ_D ∝ ρ*_D (a positive multiple), so
    that the drive's straight line from flat passes through the seed.

    Raises:
        NotRigidlyFoldable: no such state (naming the crease or vertex that prevents it).
    """
    C = rs.n_creases
    signed = rs.mv != 0
    m = np.where(signed, rs.mv, 1).astype(float)
    # The scale is set on one crease (a sparse row: a dense one would fill the normal
    # equations in). First the crease nearest the sheet's centre (assigned ones first) and the
    # plain start u = 0: enough for 1-DOF tessellations, whose seed is isolated once scaled.
    mid = rs.vertices3[rs.crease_ends].mean(axis=1)
    dist = np.linalg.norm(mid - rs.vertices3.mean(axis=0), axis=1) + np.where(signed, 0, 1e9)
    pin = int(np.argmin(dist))
    n_u = C + (1 if ray is not None else 0)
    best: list[tuple[float, Array]] = []

    def attempt(u0: Array, iters: int = 100) -> Seed | None:
        u0 = u0.copy()
        u0[pin] = 0.0 if signed[pin] else 1.0
        if ray is not None:
            u0[C] = 0.0
        rho_of, fun = _seed_system(rs, eps, pin, ray)
        u, _cost = _lm(fun, u0, lambda u: closure_error(rs, rho_of(u)[0]) < CLOSE_TOL, iters)
        rho, _ = rho_of(u)
        err = closure_error(rs, rho)
        ok = _signs_ok(rs, rho, eps)
        if err < CLOSE_TOL and ok:
            return Seed(rho, err)
        best.append((err + (0.0 if ok else 1.0), rho))
        return None

    plain = np.zeros(n_u)
    plain[:C] = np.where(signed, 0.0, 1.0)
    if start is not None and _signs_ok(rs, start, SEED_SPAN * eps):
        # A seed found before (without the ray): its magnitudes are a good start.
        scale = float(np.abs(start[pin])) if signed[pin] and start[pin] != 0 else 1.0
        st = start * (eps / scale)
        u0 = plain.copy()
        u0[:C] = np.where(signed, np.log(np.maximum(np.abs(st), 1e-300) / eps), st / eps)
        got = attempt(u0)
        if got is not None:
            return got
    got = attempt(plain, iters=60)
    if got is not None:
        return got
    # Then from the file's own folded state, if it closes: down the drive's line to flat.
    known = _known_fold(rs)
    descent = _descend(rs, known, eps, ray) if known is not None else None
    if descent is not None and descent.seed is not None:
        return Seed(descent.seed, closure_error(rs, descent.seed), descent.curve)
    # Then, where dense linear algebra is affordable, the fastest crease of the first-order
    # motion nearest the signs as the scale (so no other crease leaves the seed's scale), and
    # a walk on the solution set into the signs' orthant (:func:`_orthant_walk`).
    if C <= DENSE_LIMIT and signed.any():
        N0 = null_space(rs, np.zeros(C))
        d = N0 @ (N0.T @ np.where(signed, rs.mv, 0).astype(float))
        if np.abs(d).max() > 0:
            pin = int(np.argmax(np.where(signed, np.abs(d), -1.0)))
            if ray is None:
                walked = _orthant_walk(rs, eps, pin, _seed_weights(rs, eps))
                if walked is not None:
                    return Seed(walked, closure_error(rs, walked))
            d = d / abs(d[pin])
            mag = np.maximum(np.abs(d), 1e-3)
            u0 = plain.copy()
            u0[:C] = np.where(signed, np.where(d * m > 0, np.log(mag), np.log(1e-2)), d)
            got = attempt(u0)
            if got is not None:
                return got
    rng = np.random.default_rng(0)
    for _ in range(tries):
        u0 = rng.normal(0.0, 1.0, n_u)
        got = attempt(u0)
        if got is not None:
            return got
    rho = min(best, key=lambda b: b[0])[1]
    small = np.nonzero(signed & (np.abs(rho) <= SEED_FLAT * np.abs(rho).max()))[0]
    if small.size:
        c = int(small[np.argmin(np.abs(rho[small]))])
        why = (
            f"closing every vertex would keep crease {rs.names[c]} "
            f"({'M' if rs.mv[c] < 0 else 'V'}) flat"
        )
    else:
        R, _ = _loops(rs, rho)
        v = int(np.argmax(np.linalg.norm(R - np.eye(3), axis=(1, 2))))
        why = f"vertex {int(rs.interior[v])} cannot close with its creases' signs"
    if descent is not None and descent.closes and descent.why is not None:
        # The file's folded state is rigid: the assignment is its signs, not the motion's.
        why += (
            f"; the file's folded state (edges_foldAngle) is rigid, but followed back "
            f"towards flat along the drive {descent.why}: the M/V assignment describes the "
            "folded state, not the motion to it"
        )
    raise NotRigidlyFoldable(
        f"not rigidly foldable with this M/V assignment: no rigid motion out of the flat "
        f"state folds every M and V crease with its sign ({why})"
    )


# ----------------------------------------------------------------------------------------------
# Driving and path following
# ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SheetDrive:
    """Driving creases and their values along the fold parameter t in [0, 1]: ρ_D(t) =
    t·targets, or, with waypoints, the polyline from flat through ``via`` at ``via_t`` to the
    targets at t = 1 (past t = 1, on along the last segment).

    Attributes:
        creases: (d,) crease indices.
        targets: (d,) target fold angles [rad], the driving creases' values at t = 1.
        source: "file" (edges_foldAngle), "user" (--drive-crease) or "branch" (the seed's
            direction, the largest reaching 180°).
        note: why this drive, where it is not the documented default (else "").
        via_t: (K,) fold parameters of the waypoints, increasing in (0, 1), or None.
        via: (K, d) the driving creases' values there [rad], or None.
    """

    creases: NDArray[np.intp]
    targets: Array
    source: str
    note: str = ""
    via_t: Array | None = None
    via: Array | None = None

    @cached_property
    def _knots(self) -> tuple[Array, Array]:
        """(K + 2,) fold parameters and (K + 2, d) values of the polyline's corners."""
        d = len(self.creases)
        if self.via_t is None or self.via is None:
            return np.array([0.0, 1.0]), np.vstack([np.zeros(d), self.targets])
        return (
            np.concatenate([[0.0], self.via_t, [1.0]]),
            np.vstack([np.zeros(d), self.via, self.targets]),
        )

    def _segment(self, t: float) -> tuple[float, Array, Array]:
        """The segment from t on: its start's fold parameter and value, and its slope."""
        T, W = self._knots
        k = int(np.clip(np.searchsorted(T, t, side="right") - 1, 0, len(T) - 2))
        return float(T[k]), W[k], (W[k + 1] - W[k]) / (T[k + 1] - T[k])

    def at(self, t: float) -> Array:
        """(d,) the driving creases' values at fold parameter t [rad]."""
        if self.via_t is None:
            return np.asarray(t * self.targets)
        t0, w0, sl = self._segment(t)
        return np.asarray(w0 + (t - t0) * sl)

    def slope(self, t: float) -> Array:
        """(d,) dρ_D/dt on the segment from t on [rad per unit t]."""
        if self.via_t is None:
            return np.asarray(self.targets)
        return np.asarray(self._segment(t)[2])

    @property
    def first(self) -> Array:
        """(d,) direction of the drive out of flat (the first segment's slope)."""
        return self.slope(0.0)

    @property
    def speed(self) -> float:
        """The fastest driving crease's largest speed along the drive [rad per unit t]."""
        T, W = self._knots
        return float((np.abs(np.diff(W, axis=0)) / np.diff(T)[:, None]).max())

    def corners(self, lo: float, hi: float) -> Array:
        """Fold parameters in (lo, hi) where the drive turns (its waypoints)."""
        T, _ = self._knots
        return np.asarray(T[(T > lo) & (T < hi)])


def _pivots(N: Array, prefer: NDArray[np.bool_]) -> list[int]:
    """d rows of N (C, d) spanning its column space, largest first (pivoted Gram-Schmidt),
    from the preferred rows while they suffice."""
    A = N.T.copy()
    d = A.shape[0]
    picks: list[int] = []
    for _ in range(d):
        norms = np.linalg.norm(A, axis=0)
        cand = np.where(prefer, norms, -1.0)
        j = int(np.argmax(cand)) if cand.max() > 1e-6 * max(norms.max(), 1e-300) else -1
        if j < 0:
            j = int(np.argmax(norms))
        picks.append(j)
        q = A[:, j] / np.linalg.norm(A[:, j])
        A -= np.outer(q, q @ A)
    return picks


def default_drive(rs: RigidSheet, seed: Seed) -> SheetDrive:
    """The documented default drive (module docstring): DOF pivot creases of the null space
    at the seed, preferring creases with targets; targets from the file, else the branch."""
    N = null_space(rs, seed.fold)
    has_t = np.isfinite(rs.target)
    # Prefer creases with targets; else creases that move at the seed (a crease the branch
    # leaves flat there would get no target of its own along the seed's direction).
    moving = np.abs(seed.fold) > 1e-3 * float(np.abs(seed.fold).max())
    D = np.array(sorted(_pivots(N, has_t if has_t.any() else moving)), dtype=np.intp)
    if has_t[D].all():
        return SheetDrive(D, rs.target[D], "file")
    return branch_drive(seed, D)


def curve_drive(rs: RigidSheet, seed: Seed) -> SheetDrive | None:
    """A drive through the states of ``seed.curve`` (the rigid motion found from the file's
    folded state back to the seed) to the file's folded state at t = 1, or None where no
    choice of driving creases fixes the sheet all along it.

    The driving creases are the set, among the DOF pivot creases of the null space at each
    state of the curve (preferring creases with targets), that fixes the motion best all
    along it: the largest smallest singular value of the null-space rows N[D] over the
    curve's states (those that do not fix it at every state are out). How well they fix it
    matters in MuJoCo, whose servos lag: on the n = 6 lattice's export, pattern 13, the
    pivots at the folded state (0.08 by that measure) let the sheet cross a singularity of
    the followers 0.3 s into the ramp and leave its branch by 2°, and the best set (0.27)
    reaches the target 0.0002° from the path follower. The waypoints are the curve's states,
    at fold parameters proportional to the driving creases' distance travelled (flat at 0,
    the seed at the first waypoint)."""
    curve = seed.curve
    if curve is None or len(curve) < 2:
        return None
    has_t = np.isfinite(rs.target)
    Ns = [null_space(rs, x) for x in curve]
    if any(N.shape[1] != Ns[0].shape[1] or N.shape[1] == 0 for N in Ns):
        return None
    cands = {tuple(sorted(_pivots(N, has_t))) for N in Ns}

    def worst(D: tuple[int, ...]) -> float:
        return min(float(np.linalg.svd(N[list(D)], compute_uv=False)[-1]) for N in Ns)

    ranked = sorted(cands, key=worst, reverse=True)
    D = next(
        (
            np.array(c, dtype=np.intp)
            for c in ranked
            if all(_fixes(rs, x, np.array(c)) for x in curve)
        ),
        None,
    )
    if D is None:
        return None
    W = curve[:, D].copy()
    # The last waypoint is the file's state: its own values, where it gives them (the curve
    # ends at the closed state nearest the file's, which its rounding may move slightly).
    W[-1] = np.where(has_t[D], rs.target[D], W[-1])
    legs = np.concatenate([[np.linalg.norm(W[0])], np.linalg.norm(np.diff(W, axis=0), axis=1)])
    T = np.cumsum(legs) / legs.sum()
    return SheetDrive(
        D,
        W[-1].copy(),
        "file",
        f"no straight drive from flat to the file's folded state (edges_foldAngle) keeps every "
        f"crease's sign; the drive follows, through {len(W) - 1} waypoints, a rigid motion with "
        "every sign found from the file's state back to flat",
        T[:-1].copy(),
        W[:-1].copy(),
    )


def curve_seed(rs: RigidSheet, eps: float = SEED_EPS) -> Seed | None:
    """A seed reached from the file's folded state along a curve (:func:`_descend_curved`),
    with that curve, or None (no folded state in the file, or no such curve)."""
    known = _known_fold(rs)
    curve = _descend_curved(rs, known, eps) if known is not None else None
    if curve is None:
        return None
    return Seed(curve[0], closure_error(rs, curve[0]), curve)


def _fixes(rs: RigidSheet, rho: Array, D: NDArray[np.intp]) -> bool:
    """Whether holding the creases D fixes the sheet's motion at ``rho``: the followers'
    Jacobian has full column rank, at the rank tolerance that counts the DOF (near flat the
    n = 20 lattice's smallest such σ are ~3e-8 of the largest, and still fix it)."""
    _, J = closure_dense(rs, rho)
    others = np.setdiff1d(np.arange(rs.n_creases), D)
    sv = np.linalg.svd(J[:, others], compute_uv=False)
    return bool(sv.size == len(others) and sv[-1] > RANK_RTOL * max(float(sv[0]), 1e-300))


def branch_drive(seed: Seed, D: NDArray[np.intp], note: str = "") -> SheetDrive:
    """Driving creases D along the seed's own direction, the largest reaching 180° at t = 1
    (the seed is on this drive's line by construction)."""
    scale = math.pi / float(np.abs(seed.fold[D]).max())
    return SheetDrive(D, seed.fold[D] * scale, "branch", note)


def user_drive(rs: RigidSheet, seed: Seed, spec: dict[str, float]) -> SheetDrive:
    """Driving creases named by the user {name: target [rad]}: as many as the DOF, independent,
    and with targets of the branch's signs."""
    N = null_space(rs, seed.fold)
    d = N.shape[1]
    D = np.array([rs.crease_index(k) for k in spec], dtype=np.intp)
    names_ = ", ".join(spec)
    if len(D) != d:
        raise OrigamiError(
            f"the pattern has {d} DOF on this branch: give {d} driving crease(s), got "
            f"{len(D)} ({names_})"
        )
    s = np.linalg.svd(N[D], compute_uv=False)
    if s.min() < 1e-6 * max(s.max(), 1e-300):
        raise OrigamiError(
            f"driving creases {names_} are dependent: fixing them does not fix the sheet's "
            "motion (pick creases that move independently)"
        )
    targets = np.array(list(spec.values()), dtype=float)
    if d == 1:
        c = int(D[0])
        if targets[0] * seed.fold[c] <= 0:
            kind = "valley (> 0)" if seed.fold[c] > 0 else "mountain (< 0)"
            raise OrigamiError(
                f"crease {rs.names[c]} folds {kind} on this branch; its target "
                f"{math.degrees(targets[0]):g}° has the other sign"
            )
    return SheetDrive(D, targets, "user")


@dataclass(frozen=True)
class SheetPath:
    """A followed branch.

    Attributes:
        t: (k,) fold parameter of each point.
        fold: (k, C) fold angles [rad].
        drive: the drive.
        end_reason: one of END_REASONS.
        end_detail: a sentence.
        end_t: fold parameter where the motion ends.
        seed: the branch seed.
    """

    t: Array
    fold: Array
    drive: SheetDrive
    end_reason: str
    end_detail: str
    seed: Seed

    @property
    def end_t(self) -> float:
        return float(self.t[-1])


#: Sheets with at most this many creases follow their branch with dense linear algebra.
DENSE_FOLLOW = 150


class _Cholesky:
    """solve() of an SPD matrix through its Cholesky factor (the dense twin of SuperLU's)."""

    def __init__(self, A: Array) -> None:
        self.L = np.linalg.cholesky(A)

    def solve(self, b: Array) -> Array:
        y = np.linalg.solve(self.L, b)
        return np.asarray(np.linalg.solve(self.L.T, y))


class _Follower:
    """Newton on the closure conditions with the driving creases fixed."""

    def __init__(self, rs: RigidSheet, drive: SheetDrive) -> None:
        self.rs, self.drive = rs, drive
        C = rs.n_creases
        mask = np.ones(C, dtype=bool)
        mask[drive.creases] = False
        self.others = np.nonzero(mask)[0]
        self.dense = C <= DENSE_FOLLOW

    def _parts(self, rho: Array) -> tuple[Array, Any, Any]:
        if self.dense:
            r, Jd_ = closure_dense(self.rs, rho)
            return r, Jd_[:, self.others], Jd_[:, self.drive.creases]
        r, J = closure(self.rs, rho)
        Jc = J.tocsc()
        return r, Jc[:, self.others], Jc[:, self.drive.creases]

    def factor(
        self, rho: Array, parts: tuple[Array, Any, Any] | None = None
    ) -> tuple[Any, Any, Any] | None:
        """A factorisation of the followers' normal matrix Joᵀ·Jo at ``rho`` (with Jo and Jd):
        SuperLU, or Cholesky for small sheets. ``parts``: :meth:`_parts` at ``rho``, where
        the caller has them (the closure's assembly is a third of a Newton step)."""
        _, Jo, Jd = self._parts(rho) if parts is None else parts
        if self.dense:
            try:
                return _Cholesky(Jo.T @ Jo), Jo, Jd
            except np.linalg.LinAlgError:
                return None
        try:
            lu = spla.splu((Jo.T @ Jo).tocsc(), permc_spec="MMD_AT_PLUS_A")
        except RuntimeError:
            return None
        return lu, Jo, Jd

    def solve(
        self, rho: Array, values: Array, tol: float = CLOSE_TOL, iters: int = 8
    ) -> Array | None:
        """The state with ρ_D = values nearest ``rho`` (Gauss-Newton), or None.

        (Reusing one factorisation over a step, the chord method, diverges here: the normal
        matrix squares the conditioning, so each iteration factorises afresh.)"""
        x = rho.copy()
        x[self.drive.creases] = values
        for _ in range(iters):
            parts = self._parts(x)
            r, Jo, _ = parts
            if float(np.abs(r).max(initial=0.0)) < tol:
                return x
            f = self.factor(x, parts)
            if f is None:
                return None
            step = f[0].solve(-(Jo.T @ r))
            if not np.isfinite(step).all() or np.abs(step).max() > 0.5:
                return None
            x[self.others] += step
        r = residual(self.rs, x)
        return x if np.abs(r).max(initial=0.0) < tol else None

    def tangent(self, rho: Array, slope: Array | None = None) -> tuple[Array, spla.SuperLU] | None:
        """dρ/dt at ``rho`` with the driving creases moving at ``slope`` (d,) (default the
        straight drive's targets), and the factorisation it used."""
        f = self.factor(rho)
        if f is None:
            return None
        lu, Jo, Jd = f
        sl = self.drive.targets if slope is None else slope
        d = np.zeros(self.rs.n_creases)
        d[self.drive.creases] = sl
        d[self.others] = lu.solve(-(Jo.T @ (Jd @ sl)))
        return (d, lu) if np.isfinite(d).all() else None


def follow(
    rs: RigidSheet,
    drive: SheetDrive | None = None,
    seed: Seed | None = None,
    fold_limit: float = DEFAULT_FOLD_LIMIT,
    t_end: float = 1.0,
    min_step: float = 1e-9,
) -> SheetPath:
    """Follow the assignment's branch from near flat along ``drive`` (default
    :func:`default_drive`) to ``t_end`` or the end of the motion (module docstring)."""
    seed = find_branch(rs) if seed is None else seed
    drive = default_drive(rs, seed) if drive is None else drive
    D, tgt = drive.creases, drive.first  # out of flat: along the first segment
    # A zero target holds an unassigned crease flat; an assigned one must fold.
    zero = tgt == 0
    if zero.all() or (rs.mv[D[zero]] != 0).any():
        c = int(D[np.nonzero(zero)[0][0]])
        raise OrigamiError(
            f"driving crease {rs.names[c]} has a zero target; pick creases that fold on this "
            "branch (--drive-crease)"
        )
    nz = ~zero
    ratios = seed.fold[D[nz]] / tgt[nz]
    held_flat = bool(np.all(np.abs(seed.fold[D[zero]]) <= 1e-12))
    # A seed already on the drive's line (a branch drive is built from it) starts as it is.
    if ratios[0] <= 0 or not held_flat or not np.allclose(ratios, ratios[0], rtol=1e-9):
        seed = find_branch(rs, ray=(D, tgt), start=seed.fold)
        ratios = seed.fold[D[nz]] / tgt[nz]
        if (ratios <= 0).any():
            raise OrigamiError(
                "the driving creases' targets have signs that the branch does not take"
            )
    fol = _Follower(rs, drive)
    t = float(np.mean(ratios))
    x = fol.solve(seed.fold, drive.at(t))
    if x is None:  # pragma: no cover - the seed is on the ray
        raise OrigamiError("the path follower could not start from the branch seed")
    ts, xs = [t], [x]
    h = 0.02
    reason, detail = "target", "reached the targets"

    def hit_of(y: Array) -> tuple[str, str] | None:
        back = _against(rs, y)
        if back.size:
            c = int(back[0])
            return "crease_flat", (
                f"crease {rs.names[c]} ({'M' if rs.mv[c] < 0 else 'V'}) returns to flat: past "
                "it the sheet would fold it against its assignment"
            )
        peak = np.abs(y)
        if peak.max() >= fold_limit:
            c = int(np.argmax(peak))
            return "crease_limit", (
                f"crease {rs.names[c]} reaches the plates' fold limit "
                f"±{math.degrees(fold_limit):.2f}°"
            )
        pairs = self_intersections(rs, y)
        if len(pairs):
            a, b = (int(p) for p in pairs[0])
            return "self_intersection", f"plates p{a} and p{b}, which share a vertex, meet"
        if rs.n_plates <= DISTANT_MAX_PLATES:
            far = distant_intersections(rs, y)
            if len(far):
                a, b = (int(p) for p in far[0])
                return "self_intersection", f"plates p{a} and p{b} (no vertex in common) meet"
        return None

    while t < t_end - 1e-15:
        if len(ts) >= 2 and ts[-1] > ts[-2]:
            # Secant predictor from the last two points: no factorisation (the corrector's
            # Newton iterations are where the time goes).
            tau = (xs[-1] - xs[-2]) / (ts[-1] - ts[-2])
        else:
            got = fol.tangent(x, drive.slope(t))
            if got is None:
                reason, detail = "lock", "the followers' Jacobian is singular"
                break
            tau = got[0]
        h = min(h, t_end - t, MAX_STEP_ANGLE / max(float(np.abs(tau).max()), 1e-12))
        turn = drive.corners(t + 1e-12, t + h)
        if turn.size:  # a path point at each of the drive's corners
            h = float(turn[0]) - t
        guess = x + h * tau
        if len(ts) >= 3 and ts[-1] > ts[-2] > ts[-3]:
            # Quadratic extrapolation through the last three points: the corrector then needs
            # one or two Newton steps (each a factorisation) instead of two or three.
            t0_, t1_, t2_ = ts[-3], ts[-2], ts[-1]
            tn = t + h
            l0 = (tn - t1_) * (tn - t2_) / ((t0_ - t1_) * (t0_ - t2_))
            l1 = (tn - t0_) * (tn - t2_) / ((t1_ - t0_) * (t1_ - t2_))
            l2 = (tn - t0_) * (tn - t1_) / ((t2_ - t0_) * (t2_ - t1_))
            guess = l0 * xs[-3] + l1 * xs[-2] + l2 * xs[-1]
        y = fol.solve(guess, drive.at(t + h))
        if y is None:
            h /= 2
            if h < min_step:
                reason, detail = (
                    "lock",
                    (f"the drive cannot advance past t = {t:.6f}: the branch turns back"),
                )
                break
            continue
        hit = hit_of(y)
        if hit is not None and hit[0] == "crease_limit":
            # Where the crease reaches the limit: Newton on t along the path (few solves).
            c = int(np.argmax(np.abs(y)))
            tc, xc = t, x
            for _ in range(6):
                got = fol.tangent(xc, drive.slope(tc))
                if got is None:
                    break
                dt = (fold_limit - abs(xc[c])) / max(abs(got[0][c]), 1e-12)
                z = fol.solve(xc + dt * got[0], drive.at(tc + dt))
                if z is None:
                    break
                tc, xc = tc + dt, z
                if abs(abs(xc[c]) - fold_limit) < 1e-12:
                    break
            if hit_of(xc) is None or abs(abs(xc[c]) - fold_limit) < 1e-9:
                if float(np.abs(xc).max()) <= fold_limit + 1e-9:
                    ts.append(tc)
                    xs.append(xc)
                    reason, detail = hit
                    break
        if hit is not None:
            lo, hi, xlo = t, t + h, x
            while hi - lo > 1e-9 * max(1.0, hi):
                mid = 0.5 * (lo + hi)
                z = fol.solve(xlo + (mid - lo) * tau, drive.at(mid))
                if z is None:
                    break
                if hit_of(z) is None:
                    lo, xlo = mid, z
                else:
                    hi = mid
            ts.append(lo)
            xs.append(xlo)
            reason, detail = hit
            break
        t += h
        x = y
        ts.append(t)
        xs.append(x)
        h *= 1.5
    return SheetPath(np.array(ts), np.array(xs), drive, reason, detail, seed)


def motion_basis(rs: RigidSheet, drive: SheetDrive, rho: Array) -> Array:
    """(C, d) ∂ρ/∂ρ_D at ``rho``: how every crease moves per unit of each driving crease
    (identity rows on the driving creases), a basis of the first-order motions."""
    fol = _Follower(rs, drive)
    f = fol.factor(np.asarray(rho, dtype=float))
    if f is None:
        raise OrigamiError("the driving creases do not fix the sheet's motion here (singular)")
    lu, Jo, Jd = f
    d = len(drive.creases)
    T = np.zeros((rs.n_creases, d))
    T[drive.creases, np.arange(d)] = 1.0
    rhs = -np.asarray(Jo.T @ Jd if fol.dense else (Jo.T @ Jd).toarray())
    T[fol.others] = lu.solve(rhs) if d > 1 else lu.solve(rhs[:, 0])[:, None]
    return T


def reference_at(rs: RigidSheet, drive: SheetDrive, values: Array, guess: Array) -> Array | None:
    """The branch state with the driving creases at ``values`` [rad], from ``guess`` (a state
    of the branch): Newton directly, else along a straight line of driving values from the
    guess's (in more and more steps), or None where the branch has no such state."""
    fol = _Follower(rs, drive)
    guess = np.asarray(guess, float)
    values = np.asarray(values, float)
    x = fol.solve(guess, values)
    if x is not None:
        return x
    g0 = guess[drive.creases]
    for k in (4, 16, 64):
        y: Array | None = guess
        for s in np.linspace(0.0, 1.0, k + 1)[1:]:
            assert y is not None
            y = fol.solve(y, g0 + s * (values - g0))
            if y is None:
                break
        if y is not None:
            return y
    return None
