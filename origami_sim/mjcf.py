"""MJCF models of a mechanism, built with ``mujoco.MjSpec`` (no XML templates).

From a :class:`~origami_sim.description.ModelDescription`:

* one body per plate, a thin triangular prism mesh whose mass and inertia MuJoCo computes from
  the density; every body frame is parallel to the world in the flat sheet, at the plate's
  centroid, so the reference configuration (qpos0) is the flat sheet;
* a spanning tree of the plate graph, rooted at the held plate (or, with none held, at the
  plate left of the held pivot, hung from the world by a gauge hinge that turns it by half that
  pivot's fold), built breadth first with the in-plane pivots taken before creases: pivots are
  hinges about +z whose coordinate is the gap angle (``ref`` = the flat gap), creases are
  hinges along the crease whose coordinate is the FOLD fold angle (valley > 0);
* every crease off the tree closes its loop with two connect equalities, one at each end;
* symmetric drive: one position actuator on the driving pivot and joint equalities holding
  every other gap equal to it; free drive: one position actuator per pivot;
* a jointpos sensor per hinge, cameras (overview, top, side), a light, and a ``home``
  keyframe at a slightly folded state of the chosen pattern that closes every loop;
* plates that share an edge or a vertex are excluded from colliding; every other pair collides.

Units are SI: plate side, thickness [m], density [kg/m³], timestep [s].
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field, replace

import mujoco
import numpy as np
from numpy.typing import NDArray

from origami_sim import names
from origami_sim.description import ModelDescription
from origami_sim.errors import OrigamiError
from origami_sim.kinematics.geometry import fold_angles

Array = NDArray[np.float64]


def default_timestep(plates: int) -> float:
    """Default MuJoCo step [s] for a sheet of ``plates`` plates.

    0.25 ms up to 144 plates (n = 12); 0.1 ms above: the longer chains of soft loops of a
    large sheet need the stiffer closure (solref = 2·dt) to stay on their branch near the flat
    state (measured: n = 20 left its branch 0.2° after home at 0.25 ms and folded to contact
    at 0.1 ms; scripts/benchmark.py).
    """
    return 0.00025 if plates <= 144 else 0.0001


#: Largest servo stiffness per joint inertia, in units of 1/dt² (see compile_model).
SERVO_STEP_CAP = 1.0


@dataclass(frozen=True)
class Physical:
    """Physical parameters of the model (SI units).

    Defaults look like a card model: 0.1 m plates, 2 mm thick, 700 kg/m³.
    """

    side: float = 0.1
    thickness: float = 0.002
    density: float = 700.0
    #: MuJoCo step [s]; None picks :func:`default_timestep` for the sheet's size.
    timestep: float | None = None
    gravity: bool = True
    #: Drive servo natural frequency [Hz] and damping ratio, against the inertia the drive
    #: joint sees through the closed loops at home (see :func:`constrained_inertia`).
    servo_hz: float = 10.0
    servo_damping: float = 1.0
    #: RK4 keeps the soft loop constraints ~1000x tighter than implicitfast at equal timestep
    #: (measured: nine-plate loop gap 1.7e-6 vs 6.5e-4 plate sides; scripts/benchmark.py).
    integrator: str = "rk4"
    #: Equality softness: solref time constant in timesteps (MuJoCo clamps below 2).
    eq_timeconst_steps: float = 2.0
    eq_solimp: tuple[float, float, float, float, float] = (0.9999, 0.9999, 0.001, 0.5, 2.0)

    def resolve(self, plates: int) -> Physical:
        """This, with the timestep filled in for a sheet of ``plates`` plates."""
        if self.timestep is not None:
            return self
        return replace(self, timestep=default_timestep(plates))

    @property
    def dt(self) -> float:
        """The timestep [s] (resolve() first when it was left to the default)."""
        if self.timestep is None:
            raise OrigamiError("timestep not resolved: call Physical.resolve(plates) first")
        return self.timestep

    def __post_init__(self) -> None:
        for what in ("side", "thickness", "density", "timestep"):
            v = getattr(self, what)
            if what == "timestep" and v is None:
                continue
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise OrigamiError(f"{what} must be a positive number, got {v!r}")
        if self.thickness >= 0.5 * self.side:
            raise OrigamiError(
                f"thickness must be below half the plate side ({0.5 * self.side:g} m), "
                f"got {self.thickness:g} m"
            )
        if self.integrator not in _INTEGRATORS:
            raise OrigamiError(
                f"integrator must be one of {', '.join(_INTEGRATORS)}, got {self.integrator!r}"
            )


_INTEGRATORS = {
    "euler": mujoco.mjtIntegrator.mjINT_EULER,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
    "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
    "rk4": mujoco.mjtIntegrator.mjINT_RK4,
}


@dataclass(frozen=True, eq=False)
class Layout:
    """How the description maps onto the model (names, tree), for measuring it.

    Attributes:
        bodies: body name per plate.
        parent: parent plate per plate (-1: the world).
        tree_creases: crease index -> joint name, for creases on the tree.
        loop_creases: crease indices closed by equalities.
        pivot_joints: joint name per pivot (coordinate = gap angle [rad]).
        gauge_joint: name of the gauge hinge, if any.
        actuators: actuator names, in ctrl order.
        local_vertices: (F, 3, 3) each plate's vertices in its body frame [m].
        home_qpos: {joint name: value} at home.
    """

    bodies: tuple[str, ...]
    parent: tuple[int, ...]
    tree_creases: dict[int, str]
    loop_creases: tuple[int, ...]
    pivot_joints: tuple[str, ...]
    gauge_joint: str | None
    actuators: tuple[str, ...]
    local_vertices: Array
    home_qpos: dict[str, float] = field(default_factory=dict)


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


def _prism(tri: Array, t: float) -> tuple[Array, NDArray[np.intp]]:
    """A triangular prism of thickness t centred on the triangle's plane (z)."""
    half = np.array([0.0, 0.0, t / 2])
    v = np.vstack([tri + half, tri - half])
    faces = np.array(
        [[0, 1, 2], [3, 5, 4], [0, 3, 4], [0, 4, 1], [1, 4, 5], [1, 5, 2], [2, 5, 3], [2, 3, 0]]
    )
    return v, faces


def _look_at(eye: Array, target: Array) -> Array:
    """Quaternion of a camera at ``eye`` looking at ``target`` with world +z up-ish."""
    back = eye - target
    back = back / np.linalg.norm(back)
    up = np.array([0.0, 0.0, 1.0]) if abs(back[2]) < 0.99 else np.array([0.0, 1.0, 0.0])
    x = np.cross(up, back)
    x /= np.linalg.norm(x)
    y = np.cross(back, x)
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.column_stack([x, y, back]).ravel())
    return quat


def build_spec(
    desc: ModelDescription, phys: Physical | None = None
) -> tuple[mujoco.MjSpec, Layout]:
    """The model of ``desc`` as an MjSpec, and its :class:`Layout`."""
    phys = (phys or Physical()).resolve(desc.pattern.n_faces)
    cp = desc.pattern
    s = phys.side
    V = cp.vertices * s
    cen = V[cp.faces].mean(axis=1)  # (F, 3)
    plate_names = cp.face_names
    vn = cp.vertex_names

    spec = mujoco.MjSpec()
    spec.modelname = desc.label.replace(" ", "_").replace(",", "")
    spec.compiler.degree = False
    spec.option.timestep = phys.dt
    spec.option.integrator = _INTEGRATORS[phys.integrator]
    spec.option.gravity = [0.0, 0.0, -9.81 if phys.gravity else 0.0]
    spec.visual.global_.offwidth = 1280
    spec.visual.global_.offheight = 960
    spec.stat.extent = float(np.ptp(V[:, :2], axis=0).max())
    spec.stat.center = [0.0, float(V[:, 1].mean()), 0.0]

    parent, how, _root = _spanning_tree(desc)
    # Hinge damping, critical for a plate flapping at 30 Hz about its crease: it calms the fast
    # modes the soft loops allow, and c·dt/I ≈ 0.4 at 1 ms keeps the explicit RK4 step stable.
    area = math.sqrt(3) / 4 * s * s
    plate_inertia = area * phys.thickness * phys.density * s * s / 12
    damping = 2 * 1.0 * (2 * math.pi * 30) * plate_inertia

    spec.add_texture(
        name="sky",
        type=mujoco.mjtTexture.mjTEXTURE_SKYBOX,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT,
        rgb1=[0.93, 0.95, 0.98],
        rgb2=[0.55, 0.62, 0.72],
        width=256,
        height=256,
    )
    spec.add_material(name="card_base", rgba=[0.85, 0.72, 0.52, 1])
    spec.add_material(name="card", rgba=[0.93, 0.89, 0.80, 1])
    n_bottom = {pv.left for pv in desc.pivots} | {pv.right for pv in desc.pivots}
    if desc.fixed_plate is not None:
        n_bottom.add(desc.fixed_plate)

    bodies: dict[int, mujoco.MjsBody] = {}
    tree_creases: dict[int, str] = {}
    pivot_joints = [names.pivot_joint(vn[pv.vertex]) for pv in desc.pivots]
    gauge_name: str | None = None
    local = np.zeros((cp.n_faces, 3, 3))
    meshes: dict[bytes, str] = {}  # plates of one shape share a mesh
    order = sorted(range(cp.n_faces), key=lambda f: _depth(parent, f))
    for f in order:
        pbody = spec.worldbody if parent[f] == -1 else bodies[parent[f]]
        pcen = np.zeros(3) if parent[f] == -1 else cen[parent[f]]
        b = pbody.add_body(name=names.body(plate_names[f]), pos=(cen[f] - pcen).tolist())
        bodies[f] = b
        tri = V[cp.faces[f]] - cen[f]
        local[f] = tri
        key = np.round(tri, 12).tobytes()
        if key not in meshes:
            meshes[key] = names.mesh(str(len(meshes)))
            verts, faces = _prism(tri, phys.thickness)
            spec.add_mesh(
                name=meshes[key],
                uservert=verts.ravel().tolist(),
                userface=faces.ravel().tolist(),
            )
        b.add_geom(
            type=mujoco.mjtGeom.mjGEOM_MESH,
            meshname=meshes[key],
            density=phys.density,
            material="card_base" if f in n_bottom else "card",
            name=f"geom_{plate_names[f]}",
        )
        kind, idx = how[f]
        if kind == "root" and desc.fixed_plate is None and desc.root_pivot is not None:
            rp = desc.pivots[desc.root_pivot]
            gauge_name = names.gauge_joint(vn[rp.vertex])
            # Turns the plate by half the held pivot's fold: ref = flat gap / 2, coord = gap / 2.
            b.add_joint(
                name=gauge_name,
                type=mujoco.mjtJoint.mjJNT_HINGE,
                pos=(V[rp.vertex] - cen[f]).tolist(),
                axis=[0.0, 0.0, 1.0 if rp.left == f else -1.0],
                ref=rp.flat_gap / 2,
                damping=damping,
            )
        elif kind == "pivot":
            pv = desc.pivots[idx]
            # Closing the gap turns the right plate counter-clockwise relative to the left one
            # by (flat gap - gap): axis -z on the right plate, +z on the left one.
            b.add_joint(
                name=pivot_joints[idx],
                type=mujoco.mjtJoint.mjJNT_HINGE,
                pos=(V[pv.vertex] - cen[f]).tolist(),
                axis=[0.0, 0.0, -1.0 if pv.right == f else 1.0],
                ref=pv.flat_gap,
                damping=damping,
                # The gap can neither close past zero (the plates would overlap in their plane)
                # nor open past flat (no rhombus could close).
                limited=mujoco.mjtLimited.mjLIMITED_TRUE,
                range=[0.0, pv.flat_gap],
            )
        elif kind == "crease":
            a_, b_ = cp.creases[idx]
            e = V[b_] - V[a_]
            e /= np.linalg.norm(e)
            child_is_left = cp.crease_faces[idx, 0] == f
            jn = names.crease_joint(cp.crease_names[idx])
            b.add_joint(
                name=jn,
                type=mujoco.mjtJoint.mjJNT_HINGE,
                pos=(V[a_] - cen[f]).tolist(),
                # About +ê a left child rises (valley > 0); a right child needs -ê.
                axis=(e if child_is_left else -e).tolist(),
                damping=damping,
            )
            tree_creases[idx] = jn

    # Loops: every crease off the tree, connected at both ends.
    solref = [phys.eq_timeconst_steps * phys.dt, 1.0]
    loops = []
    for c in range(cp.n_creases):
        if c in tree_creases:
            continue
        loops.append(c)
        f1, f2 = (int(x) for x in cp.crease_faces[c])
        for v in cp.creases[c]:
            eq = spec.add_equality(
                name=names.loop_equality(cp.crease_names[c], vn[v]),
                type=mujoco.mjtEq.mjEQ_CONNECT,
                objtype=mujoco.mjtObj.mjOBJ_BODY,
                name1=names.body(plate_names[f1]),
                name2=names.body(plate_names[f2]),
                solref=solref,
                solimp=list(phys.eq_solimp),
            )
            eq.data[0:3] = (V[v] - cen[f1]).tolist()

    # Gauge and drive couplings: y - y0 = a1 (x - x0).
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

    if gauge_name is not None and desc.root_pivot is not None:
        rp = desc.pivots[desc.root_pivot]
        joint_eq(
            names.gauge_equality(vn[rp.vertex]), gauge_name, pivot_joints[desc.root_pivot], 0.5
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

    # Contacts: plates sharing a vertex never collide (they meet at seams by construction).
    faces = cp.faces
    share = (faces[:, None, :, None] == faces[None, :, None, :]).any(axis=(2, 3))
    for i, j in zip(*np.nonzero(np.triu(share, 1)), strict=True):
        spec.add_exclude(bodyname1=names.body(plate_names[i]), bodyname2=names.body(plate_names[j]))

    # Sensors on every hinge.
    for j in [*pivot_joints, *tree_creases.values(), *([gauge_name] if gauge_name else [])]:
        spec.add_sensor(
            name=names.sensor(j),
            type=mujoco.mjtSensor.mjSENS_JOINTPOS,
            objtype=mujoco.mjtObj.mjOBJ_JOINT,
            objname=j,
        )

    # Cameras and light.
    width = float(np.ptp(V[:, 0]))
    height = float(np.ptp(V[:, 1]))
    target = np.array([0.0, 0.45 * height, 0.0])
    size = max(width, height)
    wb = spec.worldbody
    for cam, eye in (
        ("overview", target + np.array([0.55 * size, -1.25 * size, 0.9 * size])),
        ("top", target + np.array([0.0, 0.0, 1.9 * size])),
        ("side", target + np.array([1.8 * size, 0.0, 0.35 * size])),
    ):
        wb.add_camera(name=cam, pos=eye.tolist(), quat=_look_at(eye, target).tolist(), fovy=45)
    wb.add_light(
        name="sun",
        pos=[0.0, 0.0, 3 * size],
        dir=[0.0, 0.3, -1.0],
        type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL,
        castshadow=False,
        diffuse=[0.8, 0.8, 0.8],
    )
    spec.visual.headlight.ambient = [0.35, 0.35, 0.35]

    home = _home_qpos(desc, tree_creases, pivot_joints, gauge_name)
    layout = Layout(
        bodies=tuple(names.body(p) for p in plate_names),
        parent=tuple(parent),
        tree_creases=tree_creases,
        loop_creases=tuple(loops),
        pivot_joints=tuple(pivot_joints),
        gauge_joint=gauge_name,
        actuators=tuple(act_names),
        local_vertices=local,
        home_qpos=home,
    )
    return spec, layout


def _depth(parent: list[int], f: int) -> int:
    d = 0
    while parent[f] != -1:
        f = parent[f]
        d += 1
    return d


def _home_qpos(
    desc: ModelDescription,
    tree_creases: dict[int, str],
    pivot_joints: list[str],
    gauge: str | None,
) -> dict[str, float]:
    fold = fold_angles(desc.pattern, desc.home_positions)
    q = {jn: float(fold[c]) for c, jn in tree_creases.items()}
    for k, jn in enumerate(pivot_joints):
        q[jn] = float(desc.home_gaps[k])
    if gauge is not None and desc.root_pivot is not None:
        q[gauge] = float(desc.home_gaps[desc.root_pivot]) / 2
    return q


def compile_model(
    desc: ModelDescription, phys: Physical | None = None, ctrl_min: float | None = None
) -> tuple[mujoco.MjSpec, mujoco.MjModel, Layout]:
    """Build, compile, and add the ``home`` keyframe (qpos and ctrl at the home state).

    ``ctrl_min`` [rad] lowers the actuators' range below the mechanism's (to command a drive
    past a lock and see it stall).
    """
    phys = (phys or Physical()).resolve(desc.pattern.n_faces)
    spec, layout = build_spec(desc, phys)
    if ctrl_min is not None:
        for a in layout.actuators:
            act = spec.actuator(a)
            act.ctrlrange = [min(float(act.ctrlrange[0]), ctrl_min), float(act.ctrlrange[1])]
    model = spec.compile()
    # Servo gains from the drive joint's inertia through the loops: kp = ω²·I, kv = 2ζω·I.
    w = 2 * math.pi * phys.servo_hz
    qpos = model.qpos0.copy()
    for jn, v in layout.home_qpos.items():
        qpos[model.joint(jn).qposadr[0]] = v
    inertias = constrained_inertia(model, qpos, [_act_joint(model, a) for a in layout.actuators])
    for a, inertia in zip(layout.actuators, inertias, strict=True):
        # Near the flat state (large n lock soon after it) the loops make the drive's inertia
        # huge; the servo must still not outrun the explicit step on the joint's own inertia.
        # kp <= SERVO_STEP_CAP·I_own/dt², i.e. ω_own·dt <= √SERVO_STEP_CAP.
        own = 1.0 / float(model.actuator(a).acc0[0])
        inertia = min(inertia, SERVO_STEP_CAP * own / (w * phys.dt) ** 2)
        act = spec.actuator(a)
        act.set_to_position(kp=w * w * inertia, kv=2 * phys.servo_damping * w * inertia)
    ctrl = np.array([layout.home_qpos[_act_joint(model, a)] for a in layout.actuators])
    spec.add_key(name=names.HOME_KEY, qpos=qpos.tolist(), ctrl=ctrl.tolist())
    model = spec.compile()
    return spec, model, layout


def constrained_inertia(model: mujoco.MjModel, qpos: Array, joints: list[str]) -> list[float]:
    """Inertia each joint sees with the equality constraints held hard, at ``qpos``.

    With N a basis of the equality Jacobian's null space (the mechanism's DOF) and M the joint
    inertia matrix, a unit torque at dof j accelerates it by e_jᵀ N (NᵀMN)⁻¹ Nᵀ e_j: the
    inertia is the inverse of that. (MuJoCo's actuator_acc0 ignores the loops and is far
    smaller: the whole sheet moves with the drive.)
    """
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_forward(model, data)
    M = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, M)
    rows = data.efc_type[: data.nefc] == mujoco.mjtConstraint.mjCNSTR_EQUALITY
    J = _efc_jacobian(model, data)[rows]
    if J.shape[0]:
        _, sv, vt = np.linalg.svd(J)
        rank = int(np.sum(sv > 1e-9 * sv[0]))
        N = vt[rank:].T
    else:
        N = np.eye(model.nv)
    Minv = np.linalg.inv(N.T @ M @ N)
    out = []
    for jn in joints:
        j = int(model.joint(jn).dofadr[0])
        acc = float(N[j] @ Minv @ N[j])
        out.append(1.0 / acc)
    return out


def _efc_jacobian(model: mujoco.MjModel, data: mujoco.MjData) -> Array:
    """(nefc, nv) constraint Jacobian, dense whether MuJoCo stored it dense or sparse."""
    nefc, nv = data.nefc, model.nv
    if not mujoco.mj_isSparse(model):
        return np.array(data.efc_J[: nefc * nv]).reshape(nefc, nv)
    J = np.zeros((nefc, nv))
    for r in range(nefc):
        a, k = data.efc_J_rowadr[r], data.efc_J_rownnz[r]
        J[r, data.efc_J_colind[a : a + k]] = data.efc_J[a : a + k]
    return J


def _act_joint(model: mujoco.MjModel, actuator: str) -> str:
    jid = int(model.actuator(actuator).trnid[0])
    return str(model.joint(jid).name)
