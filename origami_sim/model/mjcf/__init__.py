"""MJCF models of a mechanism, built with ``mujoco.MjSpec`` (no XML templates): the one builder.

From a :class:`~origami_sim.model.description.SheetDescription` (any crease pattern's mechanism,
the n² lattice's sheet among them):

* one body per plate, a thin prism mesh (convex pieces for a non-convex plate) whose mass and
  inertia MuJoCo computes from the density; every body frame is parallel to the world in the
  flat sheet, at the plate's centroid, so the reference configuration (qpos0) is the flat sheet;
* a spanning tree of the plate graph from the held plate, driving creases first, then (where
  the producer declares pivots, as the lattice does) the pivots: hinges about ±z whose
  coordinate is the gap's closing; creases are hinges along the crease whose coordinate is the
  FOLD fold angle (valley > 0); base plates without a pivot ride on carriers in the plane;
* every crease off the tree closes its loop with two connect equalities, one at each end;
* a position servo per driving crease, or on the pivots (coupled: one servo and joint
  equalities holding every other closing equal to it);
* a jointpos sensor per hinge, cameras (overview, top, side), a light, and a ``home``
  keyframe at a slightly folded state that closes every loop;
* plates that share an edge or a vertex are excluded from colliding; every other pair collides.

Units are SI: plate side, thickness [m], density [kg/m³], timestep [s].

The builder, one module per concern (each imports only those before it): :mod:`.physical`
(the :class:`Physical` settings), :mod:`.scene` (floor, light, cameras, colours, sensors, plate
geoms), :mod:`.sheet` (:func:`build_sheet_spec`), :mod:`.queries` (null space, holding torque,
constrained inertia and damping of a compiled model) and :mod:`.compile` (:func:`compile_model`).
Every name is importable from here.
"""

from __future__ import annotations

from origami_sim.model.mjcf.compile import compile_model
from origami_sim.model.mjcf.layout import Layout, SheetLayout
from origami_sim.model.mjcf.physical import (
    CARRIER_MASS_FRACTION,
    DENSITY_RANGE,
    SERVO_STEP_CAP,
    SIDE_RANGE,
    THICKNESS_RATIO_RANGE,
    TIMESTEP_RANGE,
    Physical,
    default_integrator,
    default_timestep,
)
from origami_sim.model.mjcf.queries import (
    actuated_joint,
    constrained_damping,
    constrained_inertia,
    holding_ctrl,
    holding_torque,
    sheet_basis,
)
from origami_sim.model.mjcf.scene import (
    ASPECT,
    BACK_RGBA,
    FOVY,
    FRONT_RGBA,
    HELD_RGBA,
    MOUNTAIN_RGBA,
    VALLEY_RGBA,
    add_assets,
    add_scene,
    fit_camera,
    sheet_scene,
    tree_depth,
)
from origami_sim.model.mjcf.sheet import build_sheet_spec, plate_name, sheet_qpos

__all__ = [
    "ASPECT",
    "BACK_RGBA",
    "CARRIER_MASS_FRACTION",
    "DENSITY_RANGE",
    "FOVY",
    "FRONT_RGBA",
    "HELD_RGBA",
    "MOUNTAIN_RGBA",
    "SERVO_STEP_CAP",
    "SIDE_RANGE",
    "THICKNESS_RATIO_RANGE",
    "TIMESTEP_RANGE",
    "VALLEY_RGBA",
    "Layout",
    "Physical",
    "SheetLayout",
    "actuated_joint",
    "add_assets",
    "add_scene",
    "build_sheet_spec",
    "compile_model",
    "constrained_damping",
    "constrained_inertia",
    "default_integrator",
    "default_timestep",
    "fit_camera",
    "holding_ctrl",
    "holding_torque",
    "plate_name",
    "sheet_basis",
    "sheet_qpos",
    "sheet_scene",
    "tree_depth",
]
