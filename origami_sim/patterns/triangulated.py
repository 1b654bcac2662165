"""The generic triangulated mechanism: vertices, triangular plates, creases, supports, drives.

:class:`CreasePattern` and :class:`Mechanism` are the description (vertices, triangular plates,
creases, boundary conditions, driving angles) that the constraint model, the numerical path
follower, the closed-form interference tests and the MJCF builder of the n² lattice work on;
the lattice (:mod:`origami_sim.patterns.trilattice`) is one producer of it. Crease patterns of
polygonal plates, read from FOLD or generated, are :class:`origami_sim.patterns.sheet.Sheet`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from origami_sim.errors import OrigamiError
from origami_sim.patterns import names

# ----------------------------------------------------------------------------------------------
# Generic description
# ----------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class CreasePattern:
    """A flat triangulated sheet: vertices, triangular plates and the creases between them.

    Attributes:
        vertices: (V, 3) flat positions [plate sides], z = 0.
        faces: (F, 3) vertex indices of each plate, counter-clockwise seen from +z.
        vertex_names: V names.
        face_names: F names.

    Creases are derived: every edge shared by exactly two plates, oriented a -> b so that its
    first plate lies on the left of a -> b seen from +z.
    """

    vertices: NDArray[np.float64]
    faces: NDArray[np.intp]
    vertex_names: tuple[str, ...]
    face_names: tuple[str, ...]

    def __post_init__(self) -> None:
        v = np.asarray(self.vertices, dtype=float)
        f = np.asarray(self.faces, dtype=np.intp)
        if v.ndim != 2 or v.shape[1] != 3 or f.ndim != 2 or f.shape[1] != 3:
            raise OrigamiError("vertices must be (V, 3) and faces (F, 3)")
        # Orient every face counter-clockwise seen from +z: the fold-angle sign relies on it.
        e1 = v[f[:, 1], :2] - v[f[:, 0], :2]
        e2 = v[f[:, 2], :2] - v[f[:, 0], :2]
        area2 = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
        if np.any(np.abs(area2) < 1e-12):
            raise OrigamiError("a plate is degenerate (zero area) in the flat sheet")
        f = np.where((area2 < 0)[:, None], f[:, [0, 2, 1]], f)
        object.__setattr__(self, "vertices", v)
        object.__setattr__(self, "faces", f)

    @cached_property
    def edges(self) -> NDArray[np.intp]:
        """(E, 2) every plate edge once, as sorted vertex pairs."""
        e = np.concatenate([self.faces[:, [0, 1]], self.faces[:, [1, 2]], self.faces[:, [2, 0]]])
        return np.unique(np.sort(e, axis=1), axis=0)

    @cached_property
    def _crease_table(self) -> tuple[NDArray[np.intp], NDArray[np.intp], NDArray[np.intp]]:
        owners: dict[tuple[int, int], list[tuple[int, int]]] = {}
        for fi, tri in enumerate(self.faces.tolist()):
            for j in range(3):
                a, b, c = tri[j], tri[(j + 1) % 3], tri[(j + 2) % 3]
                owners.setdefault((min(a, b), max(a, b)), []).append((fi, c))
        creases, faces, opposite = [], [], []
        for (a, b), own in sorted(owners.items()):
            if len(own) > 2:
                raise OrigamiError(f"edge {a}-{b} is shared by more than two plates")
            if len(own) != 2:
                continue
            (f1, c1), (f2, c2) = own
            # Put the first plate on the left of a -> b: its apex c1 must be left of a -> b.
            pa, pb, pc = self.vertices[a, :2], self.vertices[b, :2], self.vertices[c1, :2]
            cross = (pb[0] - pa[0]) * (pc[1] - pa[1]) - (pb[1] - pa[1]) * (pc[0] - pa[0])
            if cross < 0:
                a, b = b, a
            creases.append((a, b))
            faces.append((f1, f2))
            opposite.append((c1, c2))
        return (
            np.array(creases, dtype=np.intp).reshape(-1, 2),
            np.array(faces, dtype=np.intp).reshape(-1, 2),
            np.array(opposite, dtype=np.intp).reshape(-1, 2),
        )

    @property
    def creases(self) -> NDArray[np.intp]:
        """(C, 2) crease end vertices a, b; the crease's first plate is left of a -> b."""
        return self._crease_table[0]

    @property
    def crease_faces(self) -> NDArray[np.intp]:
        """(C, 2) the plate left and the plate right of each crease."""
        return self._crease_table[1]

    @property
    def crease_opposite(self) -> NDArray[np.intp]:
        """(C, 2) the apex vertex of the left plate and of the right plate of each crease."""
        return self._crease_table[2]

    @cached_property
    def crease_names(self) -> tuple[str, ...]:
        vn = self.vertex_names
        return tuple(names.crease_name(vn[a], vn[b]) for a, b in self.creases.tolist())

    @property
    def n_vertices(self) -> int:
        return int(self.vertices.shape[0])

    @property
    def n_faces(self) -> int:
        return int(self.faces.shape[0])

    @property
    def n_creases(self) -> int:
        return int(self.creases.shape[0])

    def crease_index(self, name: str) -> int:
        """Index of the crease called ``name`` (either vertex order)."""
        a, _, b = name.partition("-")
        for i, cn in enumerate(self.crease_names):
            if cn in (name, names.crease_name(b, a)):
                return i
        raise OrigamiError(f"no crease {name!r}; creases are {', '.join(self.crease_names)}")


@dataclass(frozen=True)
class LinearCondition:
    """A boundary condition Σ coef·x[vertex, axis] = value (axis 0, 1, 2 = x, y, z)."""

    terms: tuple[tuple[int, int, float], ...]
    value: float
    label: str


@dataclass(frozen=True)
class AngleDrive:
    """A driving coordinate: the angle ∠(a, apex, b) between two plate edges [rad]."""

    apex: int
    a: int
    b: int
    name: str


@dataclass(frozen=True, eq=False)
class Mechanism:
    """A crease pattern with what makes it a mechanism: supports, drives, and the branch.

    Attributes:
        pattern: the crease pattern.
        conditions: linear boundary conditions (supports, in-plane constraints, gauge).
        drives: the driving angles.
        coupled: if True all driving angles are held equal (one DOF drives them all).
        mv: (C,) intended mountain (-1) / valley (+1) / flat (0) of each crease, which picks the
            branch to follow out of the flat state.
        near_flat: where the mechanism knows its branch to first order near flat: δ [rad] ->
            (V, 3) the state with every driving angle δ below its flat value (the lattice's,
            from its tents: kinematics.branches.near_flat_state); None: the path follower
            starts from a height field fitted to ``mv``.
    """

    pattern: CreasePattern
    conditions: tuple[LinearCondition, ...]
    drives: tuple[AngleDrive, ...]
    coupled: bool
    mv: NDArray[np.int8] = field(default_factory=lambda: np.zeros(0, dtype=np.int8))
    near_flat: Callable[[float], NDArray[np.float64]] | None = None
