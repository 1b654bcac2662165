"""How a model description maps onto the compiled model: one :class:`Layout` for every
producer (pivots and base carriers are its optional parts), read by the queries and the
simulation to measure the model."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from origami_sim.model.mjcf.physical import Array


@dataclass(frozen=True, eq=False)
class Layout:
    """How the description maps onto the model (names, tree), for measuring it.

    Attributes:
        bodies: body name per plate.
        parent: parent plate per plate (-1: the world).
        tree_creases: crease index -> joint name, for creases on the tree.
        loop_creases: crease indices closed by equalities.
        actuators: actuator names, in ctrl order.
        home_qpos: {joint name: value} at home (the tree's hinges; a crease pattern's
            carriers follow from them, :func:`origami_sim.model.mjcf.sheet.sheet_qpos`).
        driving: crease indices of the actuated creases, in ctrl order (none where pivots
            are driven: the lattice).
        centres: (P, 3) each body's origin in the flat sheet [plate sides] (crease patterns:
            body frames are world-parallel when flat, so a plate's pose is
            x = xmat·(x_flat - centre) + xpos).
        carriers: plates held in the base plane through a carrier (``origami_sim:base_faces``,
            the held plate excepted): plate -> its carrier's joint names (slide x, slide y,
            turn z).
        pivots: plates hung from an in-plane parent by an in-plane hinge at their shared
            vertex (a crease pattern's pivots, :func:`origami_sim.model.mjcf.sheet.sheet_pivots`):
            plate -> joint name (coordinate: its gap's closing from flat, δ [rad], the
            pivot drive's coordinate: the joint turns about +z or -z, ``pivot_signs``).
        pivot_signs: plate -> +1 or -1, the axis of its pivot joint (±z).
    """

    bodies: tuple[str, ...]
    parent: tuple[int, ...]
    tree_creases: dict[int, str]
    loop_creases: tuple[int, ...]
    actuators: tuple[str, ...]
    home_qpos: dict[str, float] = field(default_factory=dict)
    driving: tuple[int, ...] = ()
    centres: Array = field(default_factory=lambda: np.zeros((0, 3)))
    carriers: dict[int, tuple[str, str, str]] = field(default_factory=dict)
    pivots: dict[int, str] = field(default_factory=dict)
    pivot_signs: dict[int, float] = field(default_factory=dict)


#: The crease-pattern builder's layout is the one Layout (its name before the two builders'
#: layouts were merged, kept for a release).
SheetLayout = Layout
