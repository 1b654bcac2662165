"""The builder of a :class:`~origami_sim.model.description.SheetDescription` (any crease pattern
of polygonal plates): a spanning tree of crease hinges from the held plate, base plates on
carriers, loops closed by equalities, one servo per driving crease."""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import NDArray

from origami_sim.errors import OrigamiError
from origami_sim.kinematics import rigid
from origami_sim.kinematics.graph import spanning_tree
from origami_sim.kinematics.rigid.poses import plate_poses
from origami_sim.kinematics.rigid.structure import RigidSheet
from origami_sim.kinematics.solids import (
    convex_pieces,
    polygon_halves,
    polygon_solid,
)
from origami_sim.model.description import SheetDescription
from origami_sim.model.mjcf.layout import Layout
from origami_sim.model.mjcf.loops import add_loop_equalities
from origami_sim.model.mjcf.physical import CARRIER_MASS_FRACTION, Array, Physical
from origami_sim.model.mjcf.scene import (
    _add_sensors,
    add_assets,
    add_plate_geoms,
    add_scene,
    tree_depth,
)
from origami_sim.patterns import names


def plate_name(p: int) -> str:
    return f"p{p}"


def sheet_pivots(desc: SheetDescription) -> list[tuple[int, int, int]]:
    """The pivots a crease pattern declares by its base plane
    (:func:`origami_sim.kinematics.rigid.sheet_pivots`) as (plate, plate, vertex): pairs of
    plates both held in it that share one vertex and no crease. About that vertex such plates
    can only turn in the plane, so an in-plane hinge joins them exactly (the n² lattice's
    pivots, whose gaps drive it), where a carrier's weld holds a plate in the plane only as
    stiffly as the equality solver (nine plates under gravity, past the ramp's start: 4.2e-5°
    from the closed form on carriers, 5.7e-6° on pivots)."""
    piv = rigid.sheet_pivots(desc.mechanism.rigid)
    return [
        (int(a), int(b), int(v)) for a, b, v in zip(piv.plate_a, piv.plate_b, piv.apex, strict=True)
    ]


def _pivot_sign(rs: RigidSheet, parent: int, child: int, vertex: int) -> float:
    """+1 where the child's turn about +z at ``vertex`` closes the pivot's gap (δ grows), -1
    where it opens it: the pivot joint's axis is that sign times z, so that its coordinate is
    the gap's closing δ (:func:`origami_sim.kinematics.rigid.gap_closing`)."""
    piv = rigid.sheet_pivots(rs)
    X = rs.vertices3
    for k in range(len(piv)):
        if int(piv.apex[k]) == vertex and {int(piv.plate_a[k]), int(piv.plate_b[k])} == {
            parent,
            child,
        }:
            u = X[piv.a[k]] - X[vertex]
            w = X[piv.b[k]] - X[vertex]
            ccw = float(np.cross(u, w)[2]) > 0  # b lies counter-clockwise of a
            child_is_a = int(piv.plate_a[k]) == child
            # Turning b counter-clockwise away from a opens the gap; turning a towards b closes.
            return 1.0 if ccw == child_is_a else -1.0
    raise OrigamiError(f"no pivot joins plates p{parent} and p{child} at vertex v{vertex}")


@dataclass(frozen=True)
class _Tree:
    """The model's spanning tree of plates.

    Attributes:
        parent: parent plate per plate (-1: the held plate).
        via: the edge to the parent per plate: a crease index, or C + k for pivot k.
        left: whether the plate is that crease's left plate.
        pivots: the sheet's pivots (:func:`sheet_pivots`).
    """

    parent: list[int]
    via: list[int]
    left: list[bool]
    pivots: list[tuple[int, int, int]]


def _sheet_tree(desc: SheetDescription) -> _Tree:
    """Spanning tree of plates with every driving crease on it (those first), then the
    edges of a breadth-first walk from the held plate over pivots (:func:`sheet_pivots`,
    first at each plate) and creases, as the lattice's own builder grows its tree.

    Coupled pivots (one servo, the lattice's symmetric drive): walking the pivots with the
    creases hangs each plate from the nearest base, so the servo's joint drives the plates
    above its base, as in the lattice's model, rather than one base plate alone (n = 10: the
    joint saw 3.8x less inertia, its stiffness, capped by the explicit step on that inertia,
    was 3.8x lower, and gravity beat it). Otherwise (driving creases, or a servo per pivot)
    the creases follow in the kinematics' breadth-first order over creases alone: with a
    servo per pivot, a pivot carrying the next pivot's base and its plates got servo gains
    that left the branch under RK4 (n = 4, pattern 2, gaps closing 1 : 0.8 : 0.9)."""
    rs = desc.mechanism.rigid
    C = rs.n_creases
    driving = [int(c) for c in desc.mechanism.drive.creases]
    pivots = sheet_pivots(desc)
    ends = np.vstack(
        [np.asarray(rs.crease_plates, dtype=np.intp), np.array(pivots, dtype=np.intp)[:, :2]]
        if pivots
        else [np.asarray(rs.crease_plates, dtype=np.intp)]
    )
    if pivots and desc.mechanism.drive.coupled:
        bfs = _walk(rs.n_plates, ends, C, desc.fixed_plate)
    else:
        bfs = list(range(C, C + len(pivots))) + [int(rs.via[p]) for p in rs.order if rs.via[p] >= 0]
    order = driving + bfs + list(range(C))
    tree = spanning_tree(rs.n_plates, ends, order, desc.fixed_plate)
    if set(tree.skipped) & set(driving):
        raise OrigamiError(
            f"driving creases {', '.join(rs.names[d] for d in driving)} close a loop of "
            "plates among themselves; pick creases that do not"
        )
    parent, via = tree.parent.tolist(), tree.via.tolist()
    left = [0 <= v < C and int(ends[v, 0]) == q for q, v in enumerate(via)]
    return _Tree(parent, via, left, pivots)


def _walk(n: int, ends: NDArray[np.intp], first: int, root: int) -> list[int]:
    """The edges (E, 2 plates) by which a breadth-first walk from ``root`` reaches each
    plate, edges ``first`` and above (the pivots) taken before the others at each plate."""
    adj: list[list[tuple[int, int]]] = [[] for _ in range(n)]
    for e, (a, b) in enumerate(ends.tolist()):
        key = e - first if e >= first else len(ends) + e
        adj[a].append((key, e))
        adj[b].append((key, e))
    seen, out, queue = {root}, [], deque([root])
    while queue:
        p = queue.popleft()
        for _, e in sorted(adj[p]):
            a, b = (int(x) for x in ends[e])
            q = b if a == p else a
            if q not in seen:
                seen.add(q)
                out.append(e)
                queue.append(q)
    return out


def _sheet_plate_geoms(
    spec: mujoco.MjSpec,
    b: mujoco.MjsBody,
    p: int,
    desc: SheetDescription,
    phys: Physical,
    X: Array,
    centre: Array,
    crease_edges: set[frozenset[int]],
    meshes: dict[bytes, str],
) -> None:
    """Plate p's geoms on body b: each face's convex pieces as a bevelled solid (collision,
    hidden) and its front and back halves (visual, the sheet's two colours)."""
    rs = desc.mechanism.rigid
    faces = desc.mechanism.sheet.faces
    held = p == desc.fixed_plate
    k = 0
    for f in rs.plate_faces[p]:
        cyc = list(faces[f])
        for piece in convex_pieces(X[cyc, :2]):
            vs = [cyc[i] for i in piece]
            poly = X[vs] - centre
            bev = np.array(
                [frozenset((vs[i], vs[(i + 1) % len(vs)])) in crease_edges for i in range(len(vs))]
            )
            # Pieces of one shape, orientation and bevels share their meshes.
            key = np.round(poly, 12).tobytes() + bev.tobytes()
            mesh = meshes.get(key, "")
            if not mesh:
                mesh = meshes[key] = names.mesh(str(len(meshes)))
                verts, tris = polygon_solid(poly, phys.thickness, phys.bevel_width, bev)
                spec.add_mesh(
                    name=mesh, uservert=verts.ravel().tolist(), userface=tris.ravel().tolist()
                )
                halves = polygon_halves(poly, phys.thickness, phys.bevel_width, bev)
                for side_name, (hv, hf) in zip(("front", "back"), halves, strict=True):
                    spec.add_mesh(
                        name=f"{mesh}_{side_name}",
                        uservert=hv.ravel().tolist(),
                        userface=hf.ravel().tolist(),
                    )
            add_plate_geoms(b, mesh, plate_name(p), held, phys.density, suffix=f"_{k}")
            k += 1


def _sheet_loops(
    spec: mujoco.MjSpec,
    desc: SheetDescription,
    phys: Physical,
    X: Array,
    centres: Array,
    tree_creases: dict[int, str],
) -> list[int]:
    """Every crease off the tree closes its loop: a connect equality at each of its ends."""
    rs = desc.mechanism.rigid
    pl = rs.crease_plates[:, 0]
    return add_loop_equalities(
        spec,
        phys,
        tree_creases,
        rs.names,
        [(names.body(plate_name(a)), names.body(plate_name(b))) for a, b in rs.crease_plates],
        [(f"v{a}", f"v{b}") for a, b in rs.crease_ends.tolist()],
        X[rs.crease_ends] - centres[pl][:, None, :],
    )


def _sheet_bases(
    spec: mujoco.MjSpec,
    desc: SheetDescription,
    phys: Physical,
    centres: Array,
    plate_mass: float,
    plate_inertia: float,
    on_pivots: set[int],
) -> dict[int, tuple[str, str, str]]:
    """Hold every base plate in the base plane, free to slide and turn in it (the kinematics'
    base rows, :func:`origami_sim.kinematics.rigid.closure._base_rows`): a carrier body on the world
    with two slides and a turn about z, and the plate welded to it (6 rows against the
    carrier's 3 DOF: the plate's tilt and height). MuJoCo has no planar equality of its own.
    The carrier sits where the plate's body frame is in the flat sheet, so the weld's relative
    pose (from qpos0) is the identity. Plates ``on_pivots`` hang from an in-plane plate by
    an in-plane hinge: the plane holds them already."""
    rs = desc.mechanism.rigid
    solref = [phys.eq_timeconst_steps * phys.dt, 1.0]
    mass = CARRIER_MASS_FRACTION * plate_mass
    inertia = max(CARRIER_MASS_FRACTION * plate_inertia, 1e-12)
    out: dict[int, tuple[str, str, str]] = {}
    for p in rs.base_plates.tolist():
        if p in on_pivots:
            continue
        plate = plate_name(p)
        carrier = spec.worldbody.add_body(name=names.base_carrier(plate), pos=centres[p].tolist())
        carrier.mass = mass
        carrier.inertia = [inertia, inertia, inertia]
        carrier.explicitinertial = True
        joints = (
            names.base_joint(plate, "x"),
            names.base_joint(plate, "y"),
            names.base_joint(plate, "rz"),
        )
        for jn, kind, axis in zip(
            joints,
            (mujoco.mjtJoint.mjJNT_SLIDE, mujoco.mjtJoint.mjJNT_SLIDE, mujoco.mjtJoint.mjJNT_HINGE),
            ([1, 0, 0], [0, 1, 0], [0, 0, 1]),
            strict=True,
        ):
            carrier.add_joint(name=jn, type=kind, axis=axis)
        eq = spec.add_equality(
            name=names.base_equality(plate),
            type=mujoco.mjtEq.mjEQ_WELD,
            objtype=mujoco.mjtObj.mjOBJ_BODY,
            name1=names.base_carrier(plate),
            name2=names.body(plate),
            solref=solref,
            solimp=list(phys.eq_solimp),
        )
        # Anchor at the carrier's origin, relative pose from qpos0 (zero quaternion), full
        # torque.
        eq.data[:] = [0.0] * 10 + [1.0] + [0.0] * (len(eq.data) - 11)
        out[p] = joints
    return out


def _sheet_drive(
    spec: mujoco.MjSpec,
    desc: SheetDescription,
    phys: Physical,
    tree_creases: dict[int, str],
    pivot_joints: dict[int, str],
) -> tuple[tuple[int, ...], list[str]]:
    """A position servo on each driving crease's hinge, or on each driven pivot's (a pivot
    drive; coupled: one servo on the first pivot and joint equalities holding every other
    gap's closing in the targets' ratio to it, the lattice's symmetric drive). Gains are set
    in compile_model. Returns the driving creases (none for a pivot drive) and the servos."""
    rs = desc.mechanism.rigid
    drive = desc.mechanism.drive
    driving = tuple(int(c) for c in drive.creases)
    if drive.pivots is None:
        joints = [(rs.names[c], tree_creases[c]) for c in driving]
    else:
        joints = _pivot_servo_joints(spec, desc, phys, pivot_joints)
    acts = []
    for label, jn in joints:
        an = names.actuator(label)
        act = spec.add_actuator(
            name=an,
            trntype=mujoco.mjtTrn.mjTRN_JOINT,
            target=jn,
            ctrlrange=[-math.pi, math.pi],
            ctrllimited=True,
        )
        act.set_to_position(kp=1.0, kv=0.0)  # gains set in compile_model from the inertia
        acts.append(an)
    return driving, acts


def _pivot_servo_joints(
    spec: mujoco.MjSpec, desc: SheetDescription, phys: Physical, pivot_joints: dict[int, str]
) -> list[tuple[str, str]]:
    """(label, joint) of each servo of a pivot drive; a coupled drive's couplings added."""
    drive = desc.mechanism.drive
    piv = drive.pivots
    assert piv is not None
    on_tree = set(pivot_joints.values())
    joints = []
    for k in range(len(piv)):
        jn = names.pivot_joint(f"v{int(piv.apex[k])}")
        if jn not in on_tree:
            raise OrigamiError(
                f"pivot {piv.names()[k]} is not on the model's tree (it closes a loop of plates)"
            )
        joints.append(jn)
    labels = list(piv.names())
    if not drive.coupled:
        return list(zip(labels, joints, strict=True))
    ratio = drive.control_map[:, 0]
    for k in range(1, len(piv)):
        eq = spec.add_equality(
            name=names.coupling_equality(f"v{int(piv.apex[k])}"),
            type=mujoco.mjtEq.mjEQ_JOINT,
            objtype=mujoco.mjtObj.mjOBJ_JOINT,
            name1=joints[k],
            name2=joints[0],
            solref=[phys.eq_timeconst_steps * phys.dt, 1.0],
            solimp=list(phys.eq_solimp),
        )
        eq.data[0:5] = [0.0, float(ratio[k]), 0.0, 0.0, 0.0]
    return [("pivots", joints[0])]


def _sheet_excludes(spec: mujoco.MjSpec, desc: SheetDescription) -> None:
    """Plates sharing a vertex never collide (their solids meet at the seams by construction;
    the simulation checks them from the measured poses instead)."""
    rs = desc.mechanism.rigid
    P = rs.n_plates
    at_vertex: dict[int, list[int]] = {}
    for p in range(P):
        for v in rs.plate_vertices(p):
            at_vertex.setdefault(v, []).append(p)
    pairs = {(a, b) for ps in at_vertex.values() for a in ps for b in ps if a < b}
    for i, j in sorted(pairs):
        spec.add_exclude(bodyname1=names.body(plate_name(i)), bodyname2=names.body(plate_name(j)))


def build_sheet_spec(
    desc: SheetDescription, phys: Physical | None = None
) -> tuple[mujoco.MjSpec, Layout]:
    """The model of a crease pattern as an MjSpec: one body per plate (its faces as bevelled
    prisms, convex pieces for collision), hinges on a spanning tree holding the driving
    creases, connect equalities closing every other crease, a position servo per driving
    crease, the held plate welded to the world."""
    rs = desc.mechanism.rigid
    phys = (phys or Physical()).resolve(rs.n_plates)
    spec = mujoco.MjSpec()
    spec.modelname = "".join(ch if ch.isalnum() else "_" for ch in desc.label)[:60] or "sheet"
    spec.compiler.degree = False
    spec.option.timestep = phys.dt
    spec.option.integrator = phys.mj_integrator
    spec.option.gravity = [0.0, 0.0, -9.81 if phys.gravity else 0.0]
    add_assets(spec)
    s = phys.side
    X = desc.vertices * s  # (V, 3) [m]
    faces = desc.mechanism.sheet.faces
    tree = _sheet_tree(desc)
    P = rs.n_plates
    centres = np.array([X[rs.plate_vertices(p)].mean(axis=0) for p in range(P)])  # [m]
    # Hinge damping as for the lattice: critical for a plate flapping at 30 Hz.
    area = np.mean(
        [
            0.5 * abs(float(np.cross(X[f[1]] - X[f[0]], X[f[2]] - X[f[0]])[2])) * (len(f) - 2)
            for f in faces
        ]
    )
    plate_inertia = area * phys.thickness * phys.density * area / 12
    damping = 2 * 1.0 * (2 * math.pi * 30) * plate_inertia
    tree_creases, pivots, pivot_signs = _sheet_bodies(spec, desc, phys, tree, X, centres, damping)
    loops = _sheet_loops(spec, desc, phys, X, centres, tree_creases)
    mass = float(area * phys.thickness * phys.density)
    carriers = _sheet_bases(spec, desc, phys, centres, mass, float(plate_inertia), set(pivots))
    driving, acts = _sheet_drive(spec, desc, phys, tree_creases, pivots)
    _sheet_excludes(spec, desc)
    _add_sensors(spec, [*tree_creases.values(), *pivots.values()])
    add_scene(spec, desc.vertices, desc.motion, phys)
    home = {jn: float(desc.home_fold[c]) for c, jn in tree_creases.items()}
    layout = Layout(
        bodies=tuple(names.body(plate_name(p)) for p in range(P)),
        parent=tuple(tree.parent),
        tree_creases=tree_creases,
        loop_creases=tuple(loops),
        driving=driving,
        actuators=tuple(acts),
        centres=centres / s,
        home_qpos=home,
        carriers=carriers,
        pivots=pivots,
        pivot_signs=pivot_signs,
    )
    # The pivots' home (a pivot drive's servo starts there): their closings at home.
    turns = pivot_turns(layout, rs, desc.home_fold) if pivots else np.zeros(0)
    home.update(zip(pivots.values(), turns.tolist(), strict=True))
    return spec, layout


def _sheet_bodies(
    spec: mujoco.MjSpec,
    desc: SheetDescription,
    phys: Physical,
    tree: _Tree,
    X: Array,
    centres: Array,
    damping: float,
) -> tuple[dict[int, str], dict[int, str], dict[int, float]]:
    """Every plate as a body on the spanning tree (parents first), its geoms, and the hinge
    to its parent: about their crease (damping [N m s], limited to the plates' fold limit),
    or about ±z at their pivot's vertex, the sign that makes its coordinate the gap's
    closing (:func:`sheet_pivots`, :func:`_pivot_sign`; unlimited: a turn past another
    plate is the intersection test's). X (V, 3) and centres (P, 3) in metres. Returns the
    joint names of the tree's creases (by crease) and of its pivots (by child plate), and
    the pivots' axis signs (by child plate)."""
    rs = desc.mechanism.rigid
    parent, via, left, pivots = tree.parent, tree.via, tree.left, tree.pivots
    crease_edges = {frozenset(rs.crease_ends[c].tolist()) for c in range(rs.n_creases)}
    limit = phys.fold_limit
    limit_solref = [phys.eq_timeconst_steps * phys.dt, 1.0]
    bodies: dict[int, mujoco.MjsBody] = {}
    tree_creases: dict[int, str] = {}
    pivot_joints: dict[int, str] = {}
    pivot_signs: dict[int, float] = {}
    meshes: dict[bytes, str] = {}
    for p in sorted(range(rs.n_plates), key=lambda p: tree_depth(parent, p)):
        pbody = spec.worldbody if parent[p] == -1 else bodies[parent[p]]
        pcen = np.zeros(3) if parent[p] == -1 else centres[parent[p]]
        b = pbody.add_body(name=names.body(plate_name(p)), pos=(centres[p] - pcen).tolist())
        bodies[p] = b
        _sheet_plate_geoms(spec, b, p, desc, phys, X, centres[p], crease_edges, meshes)
        if parent[p] == -1:
            continue
        c = via[p]
        if c >= rs.n_creases:
            v = pivots[c - rs.n_creases][2]
            jn = names.pivot_joint(f"v{v}")
            sign = _pivot_sign(rs, parent[p], p, v)  # the coordinate: the gap's closing δ
            b.add_joint(
                name=jn, type=mujoco.mjtJoint.mjJNT_HINGE, pos=(X[v] - centres[p]).tolist(),
                axis=[0.0, 0.0, sign], damping=damping,
            )  # fmt: skip
            pivot_joints[p] = jn
            pivot_signs[p] = sign
            continue
        a_, b_ = (int(v) for v in rs.crease_ends[c])
        e = X[b_] - X[a_]
        e /= np.linalg.norm(e)
        jn = names.crease_joint(rs.names[c])
        b.add_joint(
            name=jn,
            type=mujoco.mjtJoint.mjJNT_HINGE,
            pos=(X[a_] - centres[p]).tolist(),
            axis=(e if left[p] else -e).tolist(),  # a left child rises about +ê (valley > 0)
            damping=damping,
            limited=mujoco.mjtLimited.mjLIMITED_TRUE,
            range=[-limit, limit],
            solref_limit=limit_solref,
        )
        tree_creases[c] = jn
    return tree_creases, pivot_joints, pivot_signs


def sheet_qpos(
    model: mujoco.MjModel, layout: Layout, fold: Array, rs: RigidSheet | None = None
) -> Array:
    """(nq,) the model's qpos at fold angles ``fold`` (C,) [rad]: the tree's hinges, its
    pivots (the plates' turns, from the kinematics ``rs``, needed where the layout has
    pivots) and each base carrier where its plate is (the plate's in-plane offset and turn
    from the flat sheet, read from the tree's forward kinematics)."""
    if not layout.carriers:
        return _tree_qpos(model, layout, fold, rs)
    return _sheet_state(model, layout, fold, rs)[0]


def _tree_qpos(model: mujoco.MjModel, layout: Layout, fold: Array, rs: RigidSheet | None) -> Array:
    """qpos0 with the tree's hinges at fold angles ``fold``, and its pivots at the turns
    that the kinematics' plate poses there give (R_parent^T R_child = Rz(turn))."""
    qpos = model.qpos0.copy()
    for c, jn in layout.tree_creases.items():
        qpos[model.joint(jn).qposadr[0]] = float(fold[c])
    if layout.pivots:
        if rs is None:
            raise OrigamiError("the model has pivots: their turns need the sheet's kinematics")
        turns = pivot_turns(layout, rs, fold)
        for jn, turn in zip(layout.pivots.values(), turns.tolist(), strict=True):
            qpos[model.joint(jn).qposadr[0]] = turn
    return qpos


def pivot_turns(layout: Layout, rs: RigidSheet, fold: Array) -> Array:
    """(K,) each pivot joint's coordinate [rad] at fold angles ``fold`` (C,), in
    ``layout.pivots``' order: the turn about its axis ±z from the kinematics' plate poses,
    R_parent^T R_child = Rz(sign·q) (q is the gap's closing)."""
    R, _ = plate_poses(rs, fold)
    rel = [R[layout.parent[p]].T @ R[p] for p in layout.pivots]
    return np.array(
        [
            layout.pivot_signs.get(p, 1.0) * math.atan2(r[1, 0], r[0, 0])
            for p, r in zip(layout.pivots, rel, strict=True)
        ]
    )


def _sheet_state(
    model: mujoco.MjModel, layout: Layout, fold: Array, rs: RigidSheet | None = None
) -> tuple[Array, mujoco.MjData]:
    """:func:`sheet_qpos` and MjData with the plates' poses there (mj_kinematics: the plates
    hang from the tree only, so the carriers do not move them)."""
    qpos = _tree_qpos(model, layout, fold, rs)
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_kinematics(model, data)
    for p, joints in layout.carriers.items():
        b = model.body(layout.bodies[p]).id
        R = data.xmat[b].reshape(3, 3)
        origin = model.body(names.base_carrier(plate_name(p))).id
        move = data.xpos[b] - model.body_pos[origin]
        values = (float(move[0]), float(move[1]), math.atan2(R[1, 0], R[0, 0]))
        for jn, v in zip(joints, values, strict=True):
            qpos[model.joint(jn).qposadr[0]] = v
    return qpos, data
