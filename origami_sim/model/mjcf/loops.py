"""Closing the kinematic loops: a crease off the spanning tree becomes a connect equality
at each of its two ends (every model builder's, the lattice's and a crease pattern's)."""

from __future__ import annotations

from collections.abc import Sequence

import mujoco

from origami_sim.model.mjcf.physical import Array, Physical
from origami_sim.patterns import names


def add_loop_equalities(
    spec: mujoco.MjSpec,
    phys: Physical,
    tree_creases: dict[int, str],
    crease_names: Sequence[str],
    bodies: Sequence[tuple[str, str]],
    ends: Sequence[tuple[str, str]],
    anchors: Array,
) -> list[int]:
    """Add the loop equalities; returns the creases they close, in order.

    Args:
        tree_creases: creases on the tree (crease index -> joint name): skipped.
        crease_names: (C,) each crease's name.
        bodies: (C,) each crease's two plate bodies (the anchor's body first).
        ends: (C,) the names of each crease's two end vertices.
        anchors: (C, 2, 3) each end in the first body's frame [m].
    """
    solref = [phys.eq_timeconst_steps * phys.dt, 1.0]
    loops = []
    for c, crease in enumerate(crease_names):
        if c in tree_creases:
            continue
        loops.append(c)
        for end, anchor in zip(ends[c], anchors[c], strict=True):
            eq = spec.add_equality(
                name=names.loop_equality(crease, end),
                type=mujoco.mjtEq.mjEQ_CONNECT,
                objtype=mujoco.mjtObj.mjOBJ_BODY,
                name1=bodies[c][0],
                name2=bodies[c][1],
                solref=solref,
                solimp=list(phys.eq_solimp),
            )
            eq.data[0:3] = anchor.tolist()
    return loops
