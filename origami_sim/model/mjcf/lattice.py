"""The builder of a :class:`~origami_sim.model.description.ModelDescription` (the n² lattice
and other triangulated mechanisms): a spanning tree with the in-plane pivots as hinges, the
creases off the tree closed by connect equalities, the drive (symmetric with coupled gaps, or
free), the home state."""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np
from numpy.typing import NDArray

from origami_sim.errors import OrigamiError
from origami_sim.kinematics.geometry import fold_angles
from origami_sim.kinematics.solids import (
    bevelled_edges,
    plate_halves,
    plate_solid,
)
from origami_sim.model.description import ModelDescription
from origami_sim.model.mjcf.layout import Layout
from origami_sim.model.mjcf.loops import add_loop_equalities
from origami_sim.model.mjcf.physical import Array, Physical
from origami_sim.model.mjcf.scene import _add_sensors, add_assets, add_scene
from origami_sim.patterns import names


def tree_depth(parent: list[int], f: int) -> int:
    """Depth of node ``f`` in the tree ``parent`` (-1 at the root): 0 for the root."""
    d = 0
    while parent[f] != -1:
        f = parent[f]
        d += 1
    return d


def _spanning_tree(desc: ModelDescription) -> tuple[list[int], list[tuple[str, int]], int]:
    """Breadth-first tree over pivots (first) and creases.

    Returns the parent plate per plate (-1 for the root), how each plate attaches
    ("pivot", k) or ("crease", c) or ("root", -1), and the root plate.
    """
    cp = desc.pattern
    F = cp.n_faces
    adj: list[list[tuple[int, str, int]]] = [[] for _ in range(F)]
    for k, pv in enumerate(desc.pivots):
        adj[pv.left].append((0, "pivot", k))
        adj[pv.right].append((0, "pivot", k))
    for c, (f1, f2) in enumerate(cp.crease_faces.tolist()):
        adj[f1].append((1, "crease", c))
        adj[f2].append((1, "crease", c))
    for a in adj:
        a.sort()
    if desc.fixed_plate is not None:
        root = desc.fixed_plate
    elif desc.root_pivot is not None:
        root = desc.pivots[desc.root_pivot].left
    else:
        raise OrigamiError("the description holds neither a plate nor a pivot")
    parent = [-2] * F
    how: list[tuple[str, int]] = [("", -1)] * F
    parent[root], how[root] = -1, ("root", -1)
    queue = deque([root])
    while queue:
        p = queue.popleft()
        for _, kind, idx in adj[p]:
            if kind == "pivot":
                pv = desc.pivots[idx]
                other = pv.right if pv.left == p else pv.left
            else:
                f1, f2 = cp.crease_faces[idx]
                other = int(f2 if f1 == p else f1)
            if parent[other] == -2:
                parent[other], how[other] = p, (kind, idx)
                queue.append(other)
    if any(v == -2 for v in parent):
        raise OrigamiError("the plates are not all connected by creases and pivots")
    return parent, how, root


def build_spec(
    desc: ModelDescription, phys: Physical | None = None
) -> tuple[mujoco.MjSpec, Layout]:
    """The model of ``desc`` as an MjSpec, and its :class:`Layout`."""
    phys = (phys or Physical()).resolve(desc.pattern.n_faces)
    spec = mujoco.MjSpec()
    spec.modelname = desc.label.replace(" ", "_").replace(",", "")
    spec.compiler.degree = False
    spec.option.timestep = phys.dt
    spec.option.integrator = phys.mj_integrator
    spec.option.gravity = [0.0, 0.0, -9.81 if phys.gravity else 0.0]
    parent, how, _root = _spanning_tree(desc)
    add_assets(spec)
    plates = _add_plates(spec, desc, phys, parent, how)
    loops = _add_loops(spec, desc, phys, plates.tree_creases)
    act_names = _add_drive(spec, desc, phys, plates)
    _add_contact_excludes(spec, desc)
    _add_sensors(spec, [*plates.pivot_joints, *plates.tree_creases.values()], plates.gauge)
    add_scene(spec, desc.pattern.vertices, desc.motion, phys)
    home = _joint_values(
        desc,
        plates.tree_creases,
        plates.pivot_joints,
        plates.gauge,
        desc.home_positions,
        desc.home_gaps,
    )
    layout = Layout(
        bodies=tuple(names.body(p) for p in desc.pattern.face_names),
        parent=tuple(parent),
        tree_creases=plates.tree_creases,
        loop_creases=tuple(loops),
        pivot_joints=tuple(plates.pivot_joints),
        gauge_joint=plates.gauge,
        actuators=tuple(act_names),
        local_vertices=plates.local,
        home_qpos=home,
    )
    return spec, layout


@dataclass
class _Plates:
    bodies: dict[int, mujoco.MjsBody]
    tree_creases: dict[int, str]
    pivot_joints: list[str]
    gauge: str | None
    local: Array


def _add_plates(
    spec: mujoco.MjSpec,
    desc: ModelDescription,
    phys: Physical,
    parent: list[int],
    how: list[tuple[str, int]],
) -> _Plates:
    """One body per plate down the spanning tree, with its hinge, solid and two coloured sides.

    The collision geom is the whole bevelled solid (it carries the mass; hidden, group 3); the
    front and back halves are visual only, in the two side colours.
    """
    cp = desc.pattern
    s = phys.side
    V = cp.vertices * s
    cen = V[cp.faces].mean(axis=1)  # (F, 3)
    plate_names = cp.face_names
    vn = cp.vertex_names
    bevelled = bevelled_edges(cp)
    held = {desc.fixed_plate} if desc.fixed_plate is not None else set()
    # Hinge damping, critical for a plate flapping at 30 Hz about its crease: it calms the fast
    # modes the soft loops allow, and c·dt/I ≈ 0.4 at 1 ms keeps the explicit RK4 step stable.
    area = math.sqrt(3) / 4 * s * s
    plate_inertia = area * phys.thickness * phys.density * s * s / 12
    damping = 2 * 1.0 * (2 * math.pi * 30) * plate_inertia
    bodies: dict[int, mujoco.MjsBody] = {}
    tree_creases: dict[int, str] = {}
    pivot_joints = [names.pivot_joint(vn[pv.vertex]) for pv in desc.pivots]
    gauge_name: str | None = None
    local = np.zeros((cp.n_faces, 3, 3))
    meshes: dict[bytes, str] = {}  # plates of one shape (and bevels) share their meshes
    order = sorted(range(cp.n_faces), key=lambda f: tree_depth(parent, f))
    hinge = {"damping": damping, "limit": phys.fold_limit,
             "solref": [phys.eq_timeconst_steps * phys.dt, 1.0]}  # fmt: skip
    for f in order:
        pbody = spec.worldbody if parent[f] == -1 else bodies[parent[f]]
        pcen = np.zeros(3) if parent[f] == -1 else cen[parent[f]]
        b = pbody.add_body(name=names.body(plate_names[f]), pos=(cen[f] - pcen).tolist())
        bodies[f] = b
        local[f] = V[cp.faces[f]] - cen[f]
        mesh = _plate_meshes(spec, local[f], bevelled[f], phys, meshes)
        _add_plate_geoms(b, mesh, plate_names[f], f in held, phys.density)
        joint = _add_plate_joint(b, f, how[f], desc, V, cen[f], pivot_joints, hinge)
        if how[f][0] == "crease":
            tree_creases[how[f][1]] = joint or ""
        elif how[f][0] == "root" and joint is not None:
            gauge_name = joint
    return _Plates(bodies, tree_creases, pivot_joints, gauge_name, local)


def _plate_meshes(
    spec: mujoco.MjSpec,
    tri: Array,
    bevelled: NDArray[np.bool_],
    phys: Physical,
    meshes: dict[bytes, str],
) -> str:
    """The mesh name of a plate of corners ``tri`` (3, 3) [m, about its centre] and bevels: its
    solid and its front and back halves, added once per shape (``meshes`` remembers them)."""
    key = np.round(tri, 12).tobytes() + bevelled.tobytes()
    if key not in meshes:
        base = names.mesh(str(len(meshes)))
        meshes[key] = base
        verts, faces = plate_solid(tri, phys.thickness, phys.bevel_width, bevelled)
        spec.add_mesh(name=base, uservert=verts.ravel().tolist(), userface=faces.ravel().tolist())
        halves = plate_halves(tri, phys.thickness, phys.bevel_width, bevelled)
        for side_name, (hv, hf) in zip(("front", "back"), halves, strict=True):
            spec.add_mesh(
                name=f"{base}_{side_name}", uservert=hv.ravel().tolist(),
                userface=hf.ravel().tolist(),
            )  # fmt: skip
    return meshes[key]


def _add_plate_joint(
    b: mujoco.MjsBody,
    f: int,
    how: tuple[str, int],
    desc: ModelDescription,
    V: Array,
    centre: Array,
    pivot_joints: list[str],
    hinge: dict[str, Any],
) -> str | None:
    """Plate ``f``'s joint to its parent, as the tree says (``how``: a pivot, a crease or the
    root's gauge where no plate is held): its name, or None (a held root). V (V, 3) and
    ``centre`` (3,) [m]; ``hinge``: damping [N m s], the fold limit [rad] and its solref."""
    cp = desc.pattern
    kind, idx = how
    if kind == "root" and desc.fixed_plate is None and desc.root_pivot is not None:
        rp = desc.pivots[desc.root_pivot]
        name = names.gauge_joint(cp.vertex_names[rp.vertex])
        # Turns the plate by half the held pivot's fold: ref = flat gap / 2, coord = gap / 2.
        b.add_joint(
            name=name, type=mujoco.mjtJoint.mjJNT_HINGE, pos=(V[rp.vertex] - centre).tolist(),
            axis=[0.0, 0.0, 1.0 if rp.left == f else -1.0], ref=rp.flat_gap / 2,
            damping=hinge["damping"],
        )  # fmt: skip
        return name
    if kind == "pivot":
        pv = desc.pivots[idx]
        # Closing the gap turns the right plate counter-clockwise relative to the left one
        # by (flat gap - gap): axis -z on the right plate, +z on the left one. The gap can
        # neither close past zero (the plates would overlap in their plane) nor open past flat
        # (no rhombus could close).
        b.add_joint(
            name=pivot_joints[idx], type=mujoco.mjtJoint.mjJNT_HINGE,
            pos=(V[pv.vertex] - centre).tolist(), axis=[0.0, 0.0, -1.0 if pv.right == f else 1.0],
            ref=pv.flat_gap, damping=hinge["damping"], limited=mujoco.mjtLimited.mjLIMITED_TRUE,
            range=[0.0, pv.flat_gap],
        )  # fmt: skip
        return pivot_joints[idx]
    if kind == "crease":
        a_, b_ = cp.creases[idx]
        e = V[b_] - V[a_]
        e /= np.linalg.norm(e)
        child_is_left = cp.crease_faces[idx, 0] == f
        name = names.crease_joint(cp.crease_names[idx])
        # About +ê a left child rises (valley > 0); a right child needs -ê. The bevelled
        # plates meet face to face at ±fold_limit (loop creases, which have no joint, are
        # watched by the simulation instead).
        b.add_joint(
            name=name, type=mujoco.mjtJoint.mjJNT_HINGE, pos=(V[a_] - centre).tolist(),
            axis=(e if child_is_left else -e).tolist(), damping=hinge["damping"],
            limited=mujoco.mjtLimited.mjLIMITED_TRUE,
            range=[-hinge["limit"], hinge["limit"]], solref_limit=hinge["solref"],
        )  # fmt: skip
        return name
    return None


def _add_plate_geoms(
    b: mujoco.MjsBody, mesh: str, plate: str, held: bool, density: float, suffix: str = ""
) -> None:
    """A plate's (or plate piece's) geoms: the whole bevelled solid for collision and mass
    (hidden, group 3) and its front and back halves, visual only, in the sides' colours (the
    held plate grey)."""
    b.add_geom(
        type=mujoco.mjtGeom.mjGEOM_MESH,
        meshname=mesh,
        density=density,
        group=3,
        rgba=[0.5, 0.5, 0.5, 0.0],
        name=f"{names.geom(plate)}{suffix}",
    )
    for side_name in ("front", "back"):
        b.add_geom(
            type=mujoco.mjtGeom.mjGEOM_MESH,
            meshname=f"{mesh}_{side_name}",
            material="held" if held else side_name,
            contype=0,
            conaffinity=0,
            density=0.0,
            group=1,
            name=f"{names.visual_geom(plate, side_name)}{suffix}",
        )


def _add_loops(
    spec: mujoco.MjSpec, desc: ModelDescription, phys: Physical, tree_creases: dict[int, str]
) -> list[int]:
    """Every crease off the tree closes its loop: a connect equality at each of its ends."""
    cp = desc.pattern
    V = cp.vertices * phys.side
    cen = V[cp.faces].mean(axis=1)
    f1 = cp.crease_faces[:, 0]
    return add_loop_equalities(
        spec,
        phys,
        tree_creases,
        cp.crease_names,
        [(names.body(cp.face_names[a]), names.body(cp.face_names[b])) for a, b in cp.crease_faces],
        [(cp.vertex_names[a], cp.vertex_names[b]) for a, b in cp.creases],
        V[cp.creases] - cen[f1][:, None, :],
    )


def _add_drive(
    spec: mujoco.MjSpec, desc: ModelDescription, phys: Physical, plates: _Plates
) -> list[str]:
    """Gauge and drive couplings (joint equalities y - y0 = a1 (x - x0)) and the actuators."""
    vn = desc.pattern.vertex_names
    solref = [phys.eq_timeconst_steps * phys.dt, 1.0]
    pivot_joints = plates.pivot_joints

    def joint_eq(name: str, dep: str, drv: str, a1: float) -> None:
        eq = spec.add_equality(
            name=name,
            type=mujoco.mjtEq.mjEQ_JOINT,
            objtype=mujoco.mjtObj.mjOBJ_JOINT,
            name1=dep,
            name2=drv,
            solref=solref,
            solimp=list(phys.eq_solimp),
        )
        eq.data[0:5] = [0.0, a1, 0.0, 0.0, 0.0]

    if plates.gauge is not None and desc.root_pivot is not None:
        rp = desc.pivots[desc.root_pivot]
        joint_eq(
            names.gauge_equality(vn[rp.vertex]), plates.gauge, pivot_joints[desc.root_pivot], 0.5
        )
    actuated = list(desc.driven)
    if desc.coupled and desc.pivots:
        drv = pivot_joints[desc.driven[0]]
        for k, pv in enumerate(desc.pivots):
            if k != desc.driven[0]:
                joint_eq(names.coupling_equality(vn[pv.vertex]), pivot_joints[k], drv, 1.0)
        actuated = [desc.driven[0]]
    act_names = []
    lo, hi = desc.gap_range
    for k in actuated:
        an = names.actuator(None if desc.coupled else vn[desc.pivots[k].vertex])
        act = spec.add_actuator(
            name=an,
            trntype=mujoco.mjtTrn.mjTRN_JOINT,
            target=pivot_joints[k],
            ctrlrange=[lo, hi],
            ctrllimited=True,
        )
        act.set_to_position(kp=1.0, kv=0.0)  # gains set in compile_model from the inertia
        act_names.append(an)
    return act_names


def _add_contact_excludes(spec: mujoco.MjSpec, desc: ModelDescription) -> None:
    """Plates sharing a vertex never collide (their solids meet at the seams by construction;
    the simulation checks them from the measured poses instead)."""
    cp = desc.pattern
    faces = cp.faces
    share = (faces[:, None, :, None] == faces[None, :, None, :]).any(axis=(2, 3))
    for i, j in zip(*np.nonzero(np.triu(share, 1)), strict=True):
        spec.add_exclude(
            bodyname1=names.body(cp.face_names[i]), bodyname2=names.body(cp.face_names[j])
        )


def _joint_values(
    desc: ModelDescription,
    tree_creases: dict[int, str],
    pivot_joints: list[str] | tuple[str, ...],
    gauge: str | None,
    positions: Array,
    gaps: Array,
) -> dict[str, float]:
    """{joint: value} of the state with vertex ``positions`` (V, 3) and pivot ``gaps`` (P,)."""
    fold = fold_angles(desc.pattern, positions)
    q = {jn: float(fold[c]) for c, jn in tree_creases.items()}
    for k, jn in enumerate(pivot_joints):
        q[jn] = float(gaps[k])
    if gauge is not None and desc.root_pivot is not None:
        q[gauge] = float(gaps[desc.root_pivot]) / 2
    return q


def state_qpos(
    model: mujoco.MjModel, layout: Layout, desc: ModelDescription, positions: Array, gaps: Array
) -> Array:
    """(nq,) the model's qpos at a kinematic state (vertex positions (V, 3), gaps (P,))."""
    q = _joint_values(
        desc, layout.tree_creases, layout.pivot_joints, layout.gauge_joint, positions, gaps
    )
    qpos = model.qpos0.copy()
    for jn, v in q.items():
        qpos[model.joint(jn).qposadr[0]] = v
    return qpos
