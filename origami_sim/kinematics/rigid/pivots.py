"""Pivots and their gaps: plates held in the base plane that share one vertex and no crease
(the n² lattice's bottom row) turn against each other about that vertex in the plane, and
the angle of the wedge between them, the *gap*, is a coordinate that drives the sheet (the
paper's driving angle θ of the lattice).

A pivot is (apex, a, b, plate A, plate B): the wedge at ``apex`` between A's edge apex -> a
and B's edge apex -> b, the two edges of the plates that face each other (the pair with the
smallest angle at flat). Its *drive coordinate* is how far the gap has closed from flat,
δ = gap_flat - gap [rad] (0 flat, growing as the sheet folds), so that a pivot drive moves
δ(t) = t·targets like a crease drive moves ρ_D(t).

The gaps' Jacobian is analytic, as the base rows' (:func:`.closure._base_rows`): every crease c
on a plate's tree path turns it about its world axis ω_c, so an edge u of the plate moves
as du/dρ_c = ω_c × u, and d(gap)/dρ_c = -(dcos)/sin(gap) with dcos the change of
u·w / (|u||w|) (edge lengths stay).

Pure NumPy/SciPy (no mujoco).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from origami_sim.kinematics.rigid.closure import _child_of
from origami_sim.kinematics.rigid.poses import plate_poses
from origami_sim.kinematics.rigid.structure import Array, RigidSheet
from origami_sim.kinematics.vectors import cross, dot, rotate

IntArray = NDArray[np.intp]


@dataclass(frozen=True, eq=False)
class Pivots:
    """A sheet's pivots, P of them (module docstring).

    Attributes:
        apex, a, b: (P,) vertices: the wedge at ``apex`` between apex -> a and apex -> b.
        plate_a, plate_b: (P,) the plates that hold a and b.
        flat: (P,) the gaps at flat [rad].
    """

    apex: IntArray
    a: IntArray
    b: IntArray
    plate_a: IntArray
    plate_b: IntArray
    flat: Array

    def __len__(self) -> int:
        return len(self.apex)

    def names(self) -> tuple[str, ...]:
        """A name per pivot: ``pivot_v<apex>`` (the vertex it turns about)."""
        return tuple(f"pivot_v{int(v)}" for v in self.apex)


def _angle(u: Array, w: Array) -> Array:
    """(P,) the angles between vectors u and w (P, 3) [rad], in [0, π]."""
    c = cross(u, w)
    return np.asarray(np.arctan2(np.sqrt(dot(c, c)), dot(u, w)))


def sheet_pivots(rs: RigidSheet) -> Pivots:
    """The pivots the sheet declares through its base plane: pairs of base plates (the held
    plate and ``origami_sim:base_faces``) that share one vertex and no crease, in the order
    of the base plates (empty where the sheet has no base)."""
    got = rs._cache.get("pivots")
    if isinstance(got, Pivots):
        return got
    X = rs.vertices3
    rows: list[tuple[int, int, int, int, int]] = []
    if rs.base_plates.size:
        flat = sorted({int(rs.root), *rs.base_plates.tolist()})
        creased = {frozenset(int(x) for x in pq) for pq in rs.crease_plates}
        for i, pa in enumerate(flat):
            for pb in flat[i + 1 :]:
                shared = set(rs.plate_vertices(pa)) & set(rs.plate_vertices(pb))
                if len(shared) != 1 or frozenset((pa, pb)) in creased:
                    continue
                v = shared.pop()
                rows.append((v, *_facing(rs, v, pa, pb, X), pa, pb))
    arr = np.array(rows, dtype=np.intp).reshape(-1, 5)
    apex, a, b = arr[:, 0], arr[:, 1], arr[:, 2]
    piv = Pivots(apex, a, b, arr[:, 3], arr[:, 4], _angle(X[a] - X[apex], X[b] - X[apex]))
    rs._cache["pivots"] = piv
    return piv


def _facing(rs: RigidSheet, v: int, pa: int, pb: int, X: Array) -> tuple[int, int]:
    """(a, b): the neighbours of ``v`` on plates pa and pb whose edges from v make the
    smallest angle at flat (the two edges that bound the wedge between the plates)."""

    def nbrs(p: int) -> list[int]:
        out: list[int] = []
        for f in rs.plate_faces[p]:
            face = list(rs.sheet.faces[f])
            if v in face:
                k = face.index(v)
                out += [face[k - 1], face[(k + 1) % len(face)]]
        return sorted(set(out))

    best = min(
        ((float(_angle(X[i] - X[v], X[j] - X[v])), i, j) for i in nbrs(pa) for j in nbrs(pb)),
    )
    return best[1], best[2]


def _paths(rs: RigidSheet, plates: IntArray) -> list[IntArray]:
    """The creases on each plate's tree path from the root (none for the root)."""
    index = {int(p): i for i, p in enumerate(rs.base_plates.tolist())}
    return [
        np.zeros(0, dtype=np.intp) if int(p) == rs.root else rs.base_paths[index[int(p)]]
        for p in plates.tolist()
    ]


def gap_closing(rs: RigidSheet, rho: Array, piv: Pivots) -> Array:
    """(P,) δ = gap_flat - gap at the state ``rho`` (C,) [rad]: how far each pivot's gap has
    closed from flat."""
    return gap_closing_of_poses(rs, *plate_poses(rs, rho), piv)


def gap_closing_of_poses(rs: RigidSheet, R: Array, t: Array, piv: Pivots) -> Array:
    """(P,) δ at plate poses R (P, 3, 3), t (P, 3) [file units] (measured ones: a
    simulation's, read without placing the plates again)."""
    return piv.flat - _gaps(rs, R, piv)[0]


def _gaps(rs: RigidSheet, R: Array, piv: Pivots) -> tuple[Array, Array, Array]:
    """(P,) the gaps [rad] at plate rotations R (P, 3, 3) (the translations cancel), and the
    two edges u, w (P, 3)."""
    X = rs.vertices3
    # Edges of one plate each, so its translation cancels; rotating the flat edge is a few
    # elementwise products (measured at every sample).
    u = rotate(R[piv.plate_a], X[piv.a] - X[piv.apex])
    w = rotate(R[piv.plate_b], X[piv.b] - X[piv.apex])
    return _angle(u, w), u, w


def gap_jacobian(rs: RigidSheet, rho: Array, piv: Pivots) -> tuple[Array, Array]:
    """(δ (P,), ∂δ/∂ρ (P, C)) at ``rho`` (C,) [rad] (module docstring). Vectorised over
    every (pivot, side, crease on that side's tree path), built once per sheet."""
    R, _ = plate_poses(rs, rho)
    gap, u, w = _gaps(rs, R, piv)
    T = _jacobian_terms(rs, piv)
    om = np.einsum("mij,mj->mi", R[T.parent], T.axis)  # (M, 3) crease axes, world
    k, side = T.pivot, T.side
    edge = np.where(side[:, None] == 0, u[k], w[k])
    other = np.where(side[:, None] == 0, w[k], u[k])
    nu = np.linalg.norm(u, axis=1) * np.linalg.norm(w, axis=1)
    dcos = np.einsum("mi,mi->m", other, np.cross(om, edge)) / nu[k]
    J = np.zeros((len(piv), rs.n_creases))
    np.add.at(J, (k, T.crease), dcos / np.maximum(np.sin(gap[k]), 1e-300))  # δ = flat - gap
    return piv.flat - gap, J


@dataclass(frozen=True)
class _Terms:
    """Per (pivot, side, crease on the side's plate's tree path) (M,): the pivot, the side
    (0: a, 1: b), the crease, its child plate's parent, and its axis (M, 3) signed for the
    child (flat)."""

    pivot: IntArray
    side: IntArray
    crease: IntArray
    parent: IntArray
    axis: Array


def _jacobian_terms(rs: RigidSheet, piv: Pivots) -> _Terms:
    """:class:`_Terms` of the sheet's pivots, built once per sheet."""
    # Kept for the sheet's own pivots (sheet_pivots' cached object), built afresh for others.
    own = rs._cache.get("pivots") is piv
    got = rs._cache.get("pivot_terms") if own else None
    if isinstance(got, _Terms):
        return got
    X = rs.vertices3
    rows: list[tuple[int, int, int, int]] = []
    axes: list[Array] = []
    for side, plates in enumerate((piv.plate_a, piv.plate_b)):
        for i, chain in enumerate(_paths(rs, plates)):
            for c in chain.tolist():
                child = _child_of(rs, c)
                e = X[rs.crease_ends[c, 1]] - X[rs.crease_ends[c, 0]]
                e = e / np.linalg.norm(e)
                rows.append((i, side, c, int(rs.parent[child])))
                axes.append(e if rs.left[child] else -e)
    arr = np.array(rows, dtype=np.intp).reshape(-1, 4)
    terms = _Terms(
        arr[:, 0], arr[:, 1], arr[:, 2], arr[:, 3], np.array(axes, dtype=float).reshape(-1, 3)
    )
    if own:
        rs._cache["pivot_terms"] = terms
    return terms
