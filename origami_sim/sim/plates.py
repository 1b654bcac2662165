"""Plate corners, fold angles, pivot gaps and the loop gap of a triangulated sheet, from the
body poses of its one model (:func:`origami_sim.model.mjcf.compile_model` of
:func:`origami_sim.model.description.from_sheet`), batched for the envs' hot path.

:class:`PlateProbe` is the n² lattice tasks' probe (``OrigamiFold-v0`` with ``plates=``, the
Compact, Branch and Shape tasks): their observations are in the lattice's own terms (its crease
order, its pivots' gaps θ, its plates' corners for the footprint, the shape and the
vertex-pair intersection test), measured on the same model every other pattern runs on. A
plate's body frame is world-parallel in the flat sheet with its origin at the layout's centre,
so a corner's body coordinates are its flat position less that centre.
"""

from __future__ import annotations

from functools import cached_property

import mujoco
import numpy as np
from numpy.typing import NDArray

from origami_sim.kinematics.contact import VertexPairs, vertex_pair_hits
from origami_sim.kinematics.geometry import crease_rates, cross, dot
from origami_sim.model.mjcf import Layout
from origami_sim.patterns.triangulated import CreasePattern

Array = NDArray[np.float64]


class PlateProbe:
    """Reads fold angles, pivot gaps, loop gap and plate corners from an MjData's body poses.

    Args:
        model: the compiled model (its plate bodies named by ``layout.bodies``).
        layout: the model's layout (``centres``: each body's origin in the flat sheet).
        pattern: the triangulated sheet, plate f = face f = body f [plate sides].
        pivots: (P, 5) per pivot its vertex, left plate, right plate, the left plate's vertex
            a and the right plate's vertex b that span its gap ∠(a, vertex, b).
        side: plate side [m].
        unit: the model's file units per plate side (``SheetDescription.unit``).
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        layout: Layout,
        pattern: CreasePattern,
        pivots: NDArray[np.intp],
        side: float,
        unit: float = 1.0,
    ) -> None:
        self.pattern, self.side = pattern, side
        self.body_ids = np.array([model.body(b).id for b in layout.bodies])
        faces = pattern.faces
        # Each plate's corners in its body frame [m].
        centres = np.asarray(layout.centres) * unit
        self.local = (pattern.vertices[faces] - centres[:, None, :]) * (side / unit)
        self.cf = pattern.crease_faces
        # Crease ends (a, b) as corner indices within the left plate.
        self.corner = np.array(
            [
                [list(faces[f1]).index(a), list(faces[f1]).index(b)]
                for (a, b), (f1, _) in zip(pattern.creases, self.cf, strict=True)
            ],
            dtype=np.intp,
        ).reshape(-1, 2)
        # Unit crease directions a -> b in their left plate's body frame (fold_rates).
        c = np.arange(self.cf.shape[0])
        left = self.local[self.cf[:, 0]]  # (C, 3, 3)
        d = left[c, self.corner[:, 1]] - left[c, self.corner[:, 0]]
        self._crease_dir = d / np.linalg.norm(d, axis=1, keepdims=True)
        self.copy_a, self.copy_b = _copy_pairs(faces, pattern.n_vertices)
        self.vertex_pairs = VertexPairs.of(pattern)

        def corner_of(f: int, v: int) -> int:
            return list(faces[f]).index(v)

        self.piv = np.array(
            [
                [lf, corner_of(lf, v), corner_of(lf, a), r, corner_of(r, v), corner_of(r, b)]
                for v, lf, r, a, b in np.asarray(pivots, dtype=np.intp).reshape(-1, 5).tolist()
            ],
            dtype=np.intp,
        ).reshape(-1, 6)

    def vertices(self, xpos: Array, xmat: Array) -> Array:
        """(..., F, 3, 3) every plate's corners in the world [plate sides] from body poses
        (..., F, 3), (..., F, 9)."""
        R = xmat.reshape(*xmat.shape[:-1], 3, 3)
        return (xpos[..., None, :] + self.local @ np.swapaxes(R, -1, -2)) / self.side

    def vertex_positions(self, xpos: Array, xmat: Array) -> Array:
        """(..., V, 3) vertex positions [plate sides], averaged over the plates that share one."""
        return self.vertex_mean(self.vertices(xpos, xmat))

    def vertex_mean(self, P: Array) -> Array:
        """(..., V, 3) vertex positions from plate corners P (..., F, 3, 3) [plate sides]: each
        vertex the mean of its copies."""
        return np.asarray(self._mean_of_copies @ P.reshape(*P.shape[:-3], -1, 3))

    @cached_property
    def _mean_of_copies(self) -> Array:
        """(V, 3F) the average over each vertex's copies (plate corners), as one product."""
        faces = self.pattern.faces
        A = np.zeros((self.pattern.n_vertices, faces.size))
        A[faces.reshape(-1), np.arange(faces.size)] = 1.0
        return A / A.sum(axis=1, keepdims=True)

    def fold_rates(self, xpos: Array, xmat: Array, cvel: Array) -> Array:
        """(..., C) fold-angle velocities [rad/s] from body poses (..., F, 3|9) and MuJoCo's
        cvel (..., F, 6) (:func:`~origami_sim.kinematics.geometry.crease_rates`)."""
        return crease_rates(xmat, cvel, self.cf[:, 0], self.cf[:, 1], self._crease_dir)

    def intersecting(
        self, xpos: Array, xmat: Array, plates: Array | None = None
    ) -> list[tuple[int, int]]:
        """Plate pairs that share only a vertex and intersect away from it (mid-planes)
        (from their :meth:`vertices`, where the caller has them already)."""
        P = self.vertices(xpos, xmat) if plates is None else plates
        hits = vertex_pair_hits(P, self.vertex_pairs)
        return [tuple(p) for p in self.vertex_pairs.pairs[hits].tolist()]

    def measure(
        self, xpos: Array, xmat: Array, plates: Array | None = None
    ) -> tuple[Array, Array, Array]:
        """Fold angles (..., C) [rad], gaps (..., P) [rad], loop gap (...) [plate sides] from
        body poses (..., F, 3|9) (and their :meth:`vertices`, where the caller has them)."""
        P = self.vertices(xpos, xmat) if plates is None else plates
        R = xmat.reshape(*xmat.shape[:-1], 3, 3)
        normal = R[..., :, 2]  # body z = plate normal (frames are world-parallel when flat)
        n1, n2 = normal[..., self.cf[:, 0], :], normal[..., self.cf[:, 1], :]
        left = P[..., self.cf[:, 0], :, :]
        c = np.arange(len(self.corner))
        e = left[..., c, self.corner[:, 1], :] - left[..., c, self.corner[:, 0], :]
        # Explicit components (geometry.cross, dot): this runs on every env step.
        fold = np.arctan2(dot(cross(n2, n1), e), dot(n1, n2) * np.sqrt(dot(e, e)))
        pv = self.piv
        u = P[..., pv[:, 0], pv[:, 2], :] - P[..., pv[:, 0], pv[:, 1], :]
        v = P[..., pv[:, 3], pv[:, 5], :] - P[..., pv[:, 3], pv[:, 4], :]
        uv = cross(u, v)
        gaps = np.arctan2(np.sqrt(dot(uv, uv)), dot(u, v))
        if self.copy_a.size:
            d = (
                P[..., self.copy_a[:, 0], self.copy_a[:, 1], :]
                - P[..., self.copy_b[:, 0], self.copy_b[:, 1], :]
            )
            loop = np.sqrt(dot(d, d)).max(axis=-1)
        else:
            loop = np.zeros(P.shape[:-3])
        return fold, gaps, loop


def _copy_pairs(faces: NDArray[np.intp], n_vertices: int) -> tuple[NDArray[np.intp], ...]:
    """(K, 2) and (K, 2): (plate, corner) of a vertex's first copy and of each other copy."""
    copies: list[list[tuple[int, int]]] = [[] for _ in range(n_vertices)]
    for f, tri in enumerate(faces.tolist()):
        for j, v in enumerate(tri):
            copies[v].append((f, j))
    pairs = [(c[0], c[i]) for c in copies for i in range(1, len(c))]
    a = np.array([p[0] for p in pairs], dtype=np.intp).reshape(-1, 2)
    b = np.array([p[1] for p in pairs], dtype=np.intp).reshape(-1, 2)
    return a, b
