"""Contact between plates of any crease pattern: the crease limit that thick plates set, and
the plate-pair intersection tests. Generic (no lattice): the rigid kinematics of every sheet
and the lattice's folding range (:mod:`origami_sim.kinematics.lattice.interference`) use them.

Thick plates. The plates are solids of thickness t hinged on their mid-plane. Two plates that
share a crease and stand at an interior angle φ = π - |ρ| (ρ the fold angle) overlap near the
crease: a point of one plate's inner face at distance x from the crease lies inside the other
plate when x·sin φ <= (t/2)(1 + cos φ), i.e. for x <= (t/2)·cot(φ/2); with square plate edges
they overlap at every fold but flat. Real thick panels that fold on a mid-plane hinge are
bevelled along the crease (Chen, Peng & You, Science 2015, discuss the alternative: hinges offset
to the valley-side surface, which changes the kinematics). Here every plate edge along a crease
is bevelled on both faces over a width w (the plate is a knife edge at the crease and full
thickness w from it), i.e. at a half-angle β = atan(t / 2w). Two such plates meet face to face
when φ = 2β, so no crease may pass

    |ρ| <= ρ_max = π - 2·atan(t / 2w)          (:func:`fold_limit`)

and up to it the two plates' solids do not overlap. Defaults (:data:`DEFAULT_THICKNESS`,
:data:`DEFAULT_BEVEL`: 2 mm card, 10 mm bevels on 0.1 m plates) give ρ_max = 168.58°.

Triangle-triangle intersection uses the separating-axis test with the 17 candidate axes of two
triangles (both normals, the 9 edge-edge cross products and the 6 in-plane edge normals, which
cover the coplanar case); touching counts as intersecting. Vertex coincidence is a point event
(two vertices pass through each other), so it is found as a local minimum of a vertex-vertex
distance that refines to below ``COINCIDENCE_TOL``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray

from origami_sim.errors import OrigamiError
from origami_sim.kinematics.vectors import cross, dot

Array = NDArray[np.float64]

#: Default plate thickness and crease bevel width [plate sides] (0.1 m plates: 2 mm, 10 mm).
DEFAULT_THICKNESS = 0.02
DEFAULT_BEVEL = 0.1


def fold_limit(thickness: float, bevel: float) -> float:
    """Largest |fold angle| [rad] two bevelled plates of ``thickness`` allow: π - 2·atan(t/2w).

    Args:
        thickness: plate thickness t [any length unit].
        bevel: bevel width w along each crease [same unit]; see the module docstring.
    """
    if not (math.isfinite(thickness) and thickness >= 0):
        raise OrigamiError(f"thickness must be a number >= 0, got {thickness!r}")
    if not (math.isfinite(bevel) and bevel > 0):
        raise OrigamiError(f"bevel width must be a positive number, got {bevel!r}")
    return math.pi - 2.0 * math.atan(thickness / (2.0 * bevel))


#: ρ_max of the default plates [rad].
DEFAULT_FOLD_LIMIT = fold_limit(DEFAULT_THICKNESS, DEFAULT_BEVEL)


@dataclass(frozen=True, eq=False)
class VertexPairs:
    """Plate pairs that share exactly one vertex (and no crease).

    Attributes:
        pairs: (K, 2) plate indices.
        corners: (K, 2) index (0..2) of the shared vertex within each plate.
    """

    pairs: NDArray[np.intp]
    corners: NDArray[np.intp]

    @cached_property
    def gather(self) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
        """(K, 2, 3) plate and corner indices of each side's corners, the shared one first
        (the sector test's gather, built once)."""
        c = self.corners[:, :, None] + np.arange(3)
        plate = np.broadcast_to(self.pairs[:, :, None], c.shape).copy()
        return plate, c % 3

    @staticmethod
    def of(pattern: Any) -> VertexPairs:
        """The pairs of a triangulated pattern: anything with ``faces`` (F, 3) vertex indices
        (the lattice's :class:`~origami_sim.patterns.triangulated.CreasePattern`)."""
        f = np.asarray(pattern.faces)
        same = f[:, None, :, None] == f[None, :, None, :]  # (F, F, 3, 3)
        count = same.sum(axis=(2, 3))
        i, j = np.nonzero(np.triu(count == 1, 1))
        ci = same[i, j].any(axis=2).argmax(axis=1)
        cj = same[i, j].any(axis=1).argmax(axis=1)
        return VertexPairs(
            np.stack([i, j], axis=1).astype(np.intp), np.stack([ci, cj], axis=1).astype(np.intp)
        )


#: How far apart [rad] two sectors' bounding cones must be for :func:`vertex_pair_hits` to
#: skip the exact test: far above the rounding of the few operations the screen takes.
SCREEN_MARGIN = 1e-6


def _cones_apart(S: Array, len2: Array) -> NDArray[np.bool_]:
    """(..., K) whether the two sectors of each pair certainly share no direction.

    A sector of angle φ lies in the cone of half-angle φ/2 about its bisector, so two sectors
    whose bisectors are more than the sum of their half-angles apart are disjoint (the
    triangle inequality on the sphere). Degenerate sides give NaN, which never counts as apart.

    Args:
        S: (..., K, 2 sectors, 2 sides, 3) sector sides; len2: (..., K, 2, 2) their squared
            lengths.
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        b, bb, half = _sector_cones(S, len2)
        cos_g = dot(b[..., 0, :], b[..., 1, :]) / np.sqrt(bb[..., 0] * bb[..., 1])
        gap = np.arccos(np.clip(cos_g, -1.0, 1.0)) - half
    return np.asarray(gap > SCREEN_MARGIN)


def _sector_cones(S: Array, len2: Array) -> tuple[Array, Array, Array]:
    """Each pair's sectors' bisectors b (..., K, 2, 3) (|b| = 2 cos(φ/2)), their squared
    lengths (..., K, 2) and the sum of the two half-angles (..., K) [rad], from the sides S
    (..., K, 2, 2, 3) and their squared lengths (NaN for degenerate sides)."""
    u = S / np.sqrt(len2)[..., None]
    b = u[..., 0, :] + u[..., 1, :]
    bb = dot(b, b)
    return b, bb, np.arccos(np.clip(0.5 * np.sqrt(bb), -1.0, 1.0)).sum(axis=-1)


@dataclass(frozen=True, eq=False)
class RigidConeScreen:
    """:func:`_cones_apart` for triangles that ride rigidly on bodies (plates), from the
    bodies' rotations alone: a sector's angle is its body's, and its bisector turns with it,
    so the screen is one rotation of K x 2 unit vectors and one dot product (the world
    screen: the triangles' corners placed, then eleven NumPy calls on them). The same test:
    apart where the bisectors' angle exceeds the half-angles' sum plus SCREEN_MARGIN.

    Attributes:
        body: (K, 2) the body carrying each side's triangle.
        bisector: (K, 2, 3) each sector's unit bisector in its body's frame.
        cos_limit: (K,) apart where the world bisectors' cosine is below it (-inf: never,
            for degenerate or too wide sectors).
    """

    body: NDArray[np.intp]
    bisector: Array
    cos_limit: Array

    @staticmethod
    def of(P0: Array, vp: VertexPairs, body_of: NDArray[np.intp]) -> RigidConeScreen:
        """From the triangles' corners (F, 3, 3) in their bodies' frames, the pairs, and
        each triangle's body (F,)."""
        plate, corner = vp.gather
        Q = P0[plate, corner, :]  # (K, 2, 3, 3)
        S = Q[..., 1:, :] - Q[..., :1, :]  # (K, 2, 2, 3)
        with np.errstate(divide="ignore", invalid="ignore"):
            b, bb, half = _sector_cones(S, dot(S, S))
            limit = half + SCREEN_MARGIN
            cos_limit = np.where(np.isfinite(limit) & (limit < np.pi), np.cos(limit), -np.inf)
            unit = b / np.sqrt(bb)[..., None]
        bad = ~np.isfinite(unit).all(axis=(-2, -1))
        cos_limit[bad] = -np.inf
        unit[bad] = 0.0
        return RigidConeScreen(body_of[plate[..., 0]], unit, cos_limit)

    def apart(self, R: Array) -> NDArray[np.bool_]:
        """(..., K) whether each pair's sectors certainly share no direction, for the
        bodies' rotations R (..., B, 3, 3)."""
        Rk = R[..., self.body, :, :]  # (..., K, 2, 3, 3)
        b = self.bisector
        w = (
            Rk[..., 0] * b[..., 0, None]
            + Rk[..., 1] * b[..., 1, None]
            + Rk[..., 2] * b[..., 2, None]
        )
        return np.asarray(dot(w[..., 0, :], w[..., 1, :]) < self.cos_limit)


def vertex_pair_hits(
    P: Array, vp: VertexPairs, tol: float = 1e-9, screen: bool = True
) -> NDArray[np.bool_]:
    """(..., K) which plates of ``vp`` intersect anywhere but at their shared vertex.

    Two triangles that share a vertex p intersect beyond it exactly when their sectors at p
    (the cones of directions from p into each triangle) share a direction: their intersection
    is convex and contains p, so with another point q it holds the whole segment p -> q, whose
    direction lies in both sectors, and near p each triangle is its sector. Planes that cross
    meet in the line along nA × nB: the test is whether it (either way) lies in both sectors.
    Coplanar sectors overlap when a side of one lies strictly inside the other, and touch when
    they have a side direction in common. Touching counts (within ``tol``, relative).

    A direction d lies in the sector s1 -> s2 (normal n = s1 × s2, angle < π) when
    (s1 × d)·n = d·(n × s1) and (d × s2)·n = d·(s2 × n) are both >= 0, so every sector test
    is one product of the candidate directions with the two "inward" vectors n × s1, s2 × n:
    the whole test is a few dozen NumPy calls whatever the batch (it runs on every env step).

    Away from contact every pair's sectors are far apart, which a bounding-cone screen shows
    in a third of the exact test's NumPy calls (``screen``; :func:`_cones_apart`): then the
    answer is "none" without the exact test.

    Args:
        P: (..., F, 3, 3) every plate's corners [plate sides].
        vp: the K plate pairs that share one vertex.
        screen: skip the exact test where the screen clears every pair (same answer).
    """
    lead = P.shape[:-3]
    K = vp.pairs.shape[0]
    if K == 0:
        return np.zeros((*lead, 0), dtype=bool)
    plate, corner = vp.gather
    Q = P[..., plate, corner, :]  # (..., K, 2, 3, 3): shared corner, next, next-next
    S = Q[..., 1:, :] - Q[..., :1, :]  # (..., K, 2 sectors, 2 sides s1 s2, 3)
    len2 = dot(S, S)  # (..., K, 2, 2)
    if screen and _cones_apart(S, len2).all():
        return np.zeros((*lead, K), dtype=bool)
    s1, s2 = S[..., 0, :], S[..., 1, :]
    n = cross(s1, s2)  # (..., K, 2, 3): each sector's normal
    size = np.sqrt(dot(n, n))  # |s1||s2| sin(angle)
    len_s = np.sqrt(len2.max(axis=-1))
    L = cross(n[..., 0, :], n[..., 1, :])  # (..., K, 3): where the two planes meet
    # Candidate directions per sector: L, and the other sector's two sides.
    D = np.concatenate(
        [np.broadcast_to(L[..., None, None, :], (*L.shape[:-1], 2, 1, 3)), S[..., ::-1, :, :]],
        axis=-2,
    )  # (..., K, 2, 3, 3)
    U = cross(np.stack([n, s2], axis=-2), np.stack([s1, n], axis=-2))  # n × s1, s2 × n
    ab = D @ np.swapaxes(U, -1, -2)  # (..., K, 2 sectors, 3 directions, 2 tests)
    eps = (tol * np.sqrt(dot(D, D)) * (size * len_s)[..., None])[..., None]
    # The planes cross: L or -L in both sectors (non-strict: touching counts).
    L_in = ab[..., 0, :]  # (..., K, 2, 2)
    e0 = eps[..., 0, :]
    hit = (L_in >= -e0).all(axis=(-2, -1)) | (L_in <= e0).all(axis=(-2, -1))
    coplanar = ~(np.sqrt(dot(L, L)) > 1e-9 * size[..., 0] * size[..., 1])
    if coplanar.any():  # rare away from flat: only those pairs (this runs on every env step)
        ab_c, eps_c, S_c, len2_c = ab[coplanar], eps[coplanar], S[coplanar], len2[coplanar]
        # Coplanar: a side of one strictly inside the other sector ...
        side_in = (ab_c[:, :, 1:, :] > eps_c[:, :, 1:, :]).all(axis=-1).any(axis=(-2, -1))
        # ... or touching along a common side direction (the plates lie edge to edge).
        x, y = S_c[:, 0, :, None, :], S_c[:, 1, None, :, :]  # (m, 2, 1, 3), (m, 1, 2, 3)
        cr = cross(x, y)
        same = (dot(cr, cr) <= tol * tol * len2_c[:, 0, :, None] * len2_c[:, 1, None, :]) & (
            dot(x, y) > 0
        )
        hit[coplanar] = side_in | same.any(axis=(-2, -1))
    return np.asarray(hit)


def triangles_intersect(T1: Array, T2: Array, tol: float = 1e-12) -> NDArray[np.bool_]:
    """Whether triangles intersect (touching included), by the separating-axis test.

    Args:
        T1, T2: (..., 3, 3) triangles (three vertices each).
        tol: a gap larger than this along some axis separates them [plate sides].
    """
    e1 = np.roll(T1, -1, axis=-2) - T1
    e2 = np.roll(T2, -1, axis=-2) - T2
    n1 = np.cross(e1[..., 0, :], e1[..., 1, :])
    n2 = np.cross(e2[..., 0, :], e2[..., 1, :])
    axes = [n1[..., None, :], n2[..., None, :]]
    axes.append(np.cross(e1[..., :, None, :], e2[..., None, :, :]).reshape(*e1.shape[:-2], 9, 3))
    axes.append(np.cross(n1[..., None, :], e1))
    axes.append(np.cross(n2[..., None, :], e2))
    A = np.concatenate(axes, axis=-2)  # (..., 17, 3)
    norm = np.linalg.norm(A, axis=-1)
    ok = norm > 1e-12  # parallel edges give no axis
    A = A / np.where(ok, norm, 1.0)[..., None]
    p1 = np.einsum("...ak,...vk->...av", A, T1)
    p2 = np.einsum("...ak,...vk->...av", A, T2)
    sep = (p1.max(-1) < p2.min(-1) - tol) | (p2.max(-1) < p1.min(-1) - tol)
    return ~np.any(sep & ok, axis=-1)
