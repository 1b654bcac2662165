"""Plate poses of a folded state (placed along the spanning tree), vertex positions and their
copies, the loop gap, fold angles read back from poses, and the plate-interference tests
(plates sharing a vertex; plates sharing nothing, on small sheets)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from origami_sim.kinematics.contact import (
    RigidConeScreen,
    triangles_intersect,
    vertex_pair_hits,
)
from origami_sim.kinematics.rigid.structure import Array, RigidSheet
from origami_sim.kinematics.vectors import cross, dot, rotate


def plate_poses(rs: RigidSheet, rho: Array) -> tuple[Array, Array]:
    """Each plate's pose (R (P, 3, 3), t (P, 3)) with the root plate held: x = R·x_flat + t."""
    rho = np.asarray(rho, dtype=float)
    n = rs.n_plates
    R = np.zeros((n, 3, 3))
    t = np.zeros((n, 3))
    R[rs.root] = np.eye(3)
    for lv in _levels(rs):
        # Rodrigues about the level's signed axes: Q = I + sin·K + (1 - cos)·K², and the
        # child turns about its crease's point a, so t = R_p (a - Q a) + t_p.
        a_ = rho[lv.creases]
        s, c1 = np.sin(a_), 1.0 - np.cos(a_)
        Q = np.eye(3) + s[:, None, None] * lv.K + c1[:, None, None] * lv.KK
        Rp, tp = R[lv.parent], t[lv.parent]
        R[lv.plates] = Rp @ Q
        shift = -(s[:, None] * lv.Ka + c1[:, None] * lv.KKa)  # a - Q a
        t[lv.plates] = np.einsum("mij,mj->mi", Rp, shift) + tp
    return R, t


class _Level:
    """One level of the plates' tree, what placing it needs that does not change with the
    fold: its plates (m,), their parents and creases (m,), each crease's point a (m, 3) and
    the cross-product matrix K of its axis signed by side (a left child turns about +ê by
    ρ, valley > 0, a right one about -ê) with K² = êêᵀ - I (m, 3, 3), and K a, K² a (m, 3)."""

    def __init__(self, rs: RigidSheet, lev: NDArray[np.intp]) -> None:
        X = rs.vertices3
        self.plates, self.creases, self.parent = lev, rs.via[lev], rs.parent[lev]
        a = X[rs.crease_ends[self.creases, 0]]
        e = X[rs.crease_ends[self.creases, 1]] - a
        e /= np.linalg.norm(e, axis=1, keepdims=True)
        e = np.where(rs.left[lev][:, None], e, -e)
        K = np.zeros((len(lev), 3, 3))
        K[:, 0, 1], K[:, 0, 2], K[:, 1, 2] = -e[:, 2], e[:, 1], -e[:, 0]
        K[:, 1, 0], K[:, 2, 0], K[:, 2, 1] = e[:, 2], -e[:, 1], e[:, 0]
        self.K, self.KK = K, K @ K
        self.Ka = np.einsum("mij,mj->mi", K, a)
        self.KKa = np.einsum("mij,mj->mi", self.KK, a)


def _levels(rs: RigidSheet) -> list[_Level]:
    """The tree's levels as :class:`_Level` (computed once per sheet)."""
    got = rs._cache.get("levels")
    if got is None:
        got = rs._cache["levels"] = [_Level(rs, lev) for lev in rs.levels]
    return got  # type: ignore[return-value]


def vertex_copies(rs: RigidSheet) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """(K,) plate and (K,) vertex of every vertex copy: each plate's copy of each of its
    vertices, plate by plate (a vertex on m plates has m copies). Computed once per sheet."""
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
    """(..., K, 3) every plate's copy of each of its vertices (the copies of :func:`vertex_copies`)
    placed by plate poses R (..., P, 3, 3), t (..., P, 3) [file units]."""
    pl, vs = vertex_copies(rs)
    return np.asarray(
        np.einsum("...kij,kj->...ki", R[..., pl, :, :], rs.vertices3[vs]) + t[..., pl, :]
    )


def positions(rs: RigidSheet, rho: Array) -> Array:
    """(V, 3) vertex positions [file units], each from the first plate that has it."""
    X = vertex_copies_of_poses(rs, *plate_poses(rs, rho))
    vs = vertex_copies(rs)[1]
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
    """(K,) for each vertex copy of :func:`vertex_copies`, the index of its vertex's first copy."""
    got = rs._cache.get("first_copy")
    if got is None:
        _, first, inverse = np.unique(vertex_copies(rs)[1], return_index=True, return_inverse=True)
        got = np.asarray(first[inverse], dtype=np.intp)
        rs._cache["first_copy"] = got
    return got  # type: ignore[return-value]


def fold_angles_from_positions(rs: RigidSheet, R: Array) -> Array:
    """(..., C) fold angles [rad] measured from plate rotations R (..., P, 3, 3): the angle
    from the left plate's normal to the right one's about the crease, FOLD sign."""
    X = rs.vertices3
    e = X[rs.crease_ends[:, 1]] - X[rs.crease_ends[:, 0]]
    Rl, Rr = R[..., rs.crease_plates[:, 0], :, :], R[..., rs.crease_plates[:, 1], :, :]
    # Elementwise products (vectors.*): every sample and env step measures this, and
    # np.cross / einsum / norm cost several times the arithmetic on one state's arrays.
    ew = rotate(Rl, e)
    n1, n2 = Rl[..., :, 2], Rr[..., :, 2]
    sin = dot(cross(n2, n1), ew)
    cos = dot(n1, n2) * np.sqrt(dot(ew, ew))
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
    if _corner_screen(rs).apart(R).all():  # the rotations alone clear every pair
        return np.zeros((*R.shape[:-3], len(rs.corner_pairs.pairs)), dtype=bool)
    plate = _corner_plate(rs)
    Rk, V = R[..., plate, None, :, :], rs.vertices3[rs.corner_tris]  # (..., K, 1, 3, 3), (K, 3, 3)
    # R @ each corner, as elementwise products (tested on every sample and env step).
    Xc = (
        Rk[..., 0] * V[..., 0, None]
        + Rk[..., 1] * V[..., 1, None]
        + Rk[..., 2] * V[..., 2, None]
        + t[..., plate, None, :]
    )
    return vertex_pair_hits(Xc, rs.corner_pairs, screen=False)  # screened above


def _corner_screen(rs: RigidSheet) -> RigidConeScreen:
    """The corner pairs' cone screen on the plates' rotations (built once per sheet)."""
    got = rs._cache.get("corner_screen")
    if not isinstance(got, RigidConeScreen):
        V = rs.vertices3[rs.corner_tris]
        got = RigidConeScreen.of(V, rs.corner_pairs, _corner_plate(rs))
        rs._cache["corner_screen"] = got
    return got


#: Sheets of at most this many plates also test plates that share no vertex along the path
#: (above it the kinematic range leaves them to MuJoCo's contacts: the pair count of a
#: compactly folded sheet grows too fast). 450 takes the n² lattice up to n = 21: its n = 20
#: pattern 441991 ends where two plates that share no vertex meet (θ = 56.18°, 18-70 ms a
#: test at 400 plates), and with 150 the path passed through them to 52.41°.
DISTANT_MAX_PLATES = 450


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
