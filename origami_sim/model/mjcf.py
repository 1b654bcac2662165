"""MJCF models of a mechanism, built with ``mujoco.MjSpec`` (no XML templates).

From a :class:`~origami_sim.model.description.ModelDescription`:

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
from typing import Any

import mujoco
import numpy as np
from numpy.typing import NDArray

from origami_sim.errors import OrigamiError
from origami_sim.kinematics.contact import DEFAULT_BEVEL, fold_limit
from origami_sim.kinematics.geometry import fold_angles
from origami_sim.kinematics.solids import (
    bevelled_edges,
    convex_pieces,
    plate_halves,
    plate_solid,
    polygon_halves,
    polygon_solid,
)
from origami_sim.model import health  # noqa: F401  (health: MuJoCo warnings to logging)
from origami_sim.model.description import ModelDescription, SheetDescription
from origami_sim.patterns import names

Array = NDArray[np.float64]


def default_integrator(plates: int) -> str:
    """Default MuJoCo integrator for a sheet of ``plates`` plates.

    RK4 up to 144 plates: it keeps the soft loop constraints tightest at the 0.25 ms step
    (nine plates: loop gap 2e-8 against 1.5e-6 for Euler and 9e-6 for implicitfast). Above,
    at the 0.1 ms step, MuJoCo's semi-implicit Euler closes the loops as tightly as RK4 and
    folds to the same fold angles at about 3x its speed (measured on the default far folds:
    n = 15 pattern 2916: 0.011° both, loop gap 2.2e-7 both, 1161 against 365 steps/s; n = 20
    pattern 441991: the same errors, 494 against 150 steps/s; scripts/benchmark.py --only
    large), where implicitfast opens the loops 30x wider.
    """
    return "rk4" if plates <= 144 else "euler"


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


#: A base carrier's mass as a fraction of a plate's. MuJoCo's soft weld is only as stiff as the
#: lighter body lets it be (the constraint's regularisation scales with its inverse mass): at
#: 1% the n = 5 lattice read back from FOLD drifted at rest 10x faster than at 30% (|qacc| 538
#: against 56 rad/s²), and at 100% the n = 6 one stalled short of its target. The carrier adds
#: that much inertia to the base plate's in-plane motion, which a quasi-static fold does not
#: feel.
CARRIER_MASS_FRACTION = 0.3

#: Valid ranges of the physical parameters (MuJoCo refuses meshes, masses and inertias far
#: below these; above them the defaults of the servo and the timestep no longer apply).
SIDE_RANGE = (1e-3, 10.0)  # [m]
DENSITY_RANGE = (1.0, 25000.0)  # [kg/m³]: foam .. tungsten
#: thickness / side
THICKNESS_RATIO_RANGE = (1e-4, 0.2)
TIMESTEP_RANGE = (1e-6, 0.01)  # [s]


def _number(what: str, v: object, lo: float, hi: float, unit: str) -> float:
    """``v`` as a float in [lo, hi], or an OrigamiError naming ``what`` and the range."""
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise OrigamiError(f"{what} must be a number in [{lo:g}, {hi:g}] {unit}, got {v!r}")
    if not lo <= v <= hi:
        raise OrigamiError(f"{what} must be in [{lo:g}, {hi:g}] {unit}, got {v:g}")
    return float(v)


@dataclass(frozen=True)
class Physical:
    """Physical parameters of the model (SI units).

    Defaults look like a card model: 0.1 m plates, 2 mm thick, 700 kg/m³, creases bevelled
    over 10 mm (so they fold to ±168.58°, :attr:`fold_limit`).
    """

    side: float = 0.1
    thickness: float = 0.002
    density: float = 700.0
    #: Bevel width along each crease [m] (see origami_sim.kinematics.solids); None: a tenth of the
    #: side.
    bevel: float | None = None
    #: MuJoCo step [s]; None picks :func:`default_timestep` for the sheet's size.
    timestep: float | None = None
    gravity: bool = True
    #: Drive servo natural frequency [Hz] and damping ratio, against the inertia the drive
    #: joint sees through the closed loops at home (see :func:`constrained_inertia`).
    servo_hz: float = 10.0
    servo_damping: float = 1.0
    #: MuJoCo integrator (names.INTEGRATORS); None picks :func:`default_integrator` for the
    #: sheet's size (RK4 up to 144 plates, semi-implicit Euler above).
    integrator: str | None = None
    #: Equality softness: solref time constant in timesteps (MuJoCo clamps below 2).
    eq_timeconst_steps: float = 2.0
    eq_solimp: tuple[float, float, float, float, float] = (0.9999, 0.9999, 0.001, 0.5, 2.0)

    def resolve(self, plates: int) -> Physical:
        """This, with the timestep and integrator (for a sheet of ``plates`` plates) and the
        bevel filled in."""
        out = self
        if out.timestep is None:
            out = replace(out, timestep=default_timestep(plates))
        if out.integrator is None:
            out = replace(out, integrator=default_integrator(plates))
        if out.bevel is None:
            out = replace(out, bevel=DEFAULT_BEVEL * out.side)
        return out

    @property
    def dt(self) -> float:
        """The timestep [s] (resolve() first when it was left to the default)."""
        if self.timestep is None:
            raise OrigamiError("timestep not resolved: call Physical.resolve(plates) first")
        return self.timestep

    @property
    def mj_integrator(self) -> mujoco.mjtIntegrator:
        """MuJoCo's integrator (resolve() first when it was left to the default)."""
        if self.integrator is None:
            raise OrigamiError("integrator not resolved: call Physical.resolve(plates) first")
        return _INTEGRATORS[self.integrator]

    @property
    def bevel_width(self) -> float:
        """The bevel width [m] (a tenth of the side unless set)."""
        return DEFAULT_BEVEL * self.side if self.bevel is None else self.bevel

    @property
    def fold_limit(self) -> float:
        """Largest |fold angle| of a crease [rad]: π - 2·atan(t / 2w)."""
        return fold_limit(self.thickness, self.bevel_width)

    def __post_init__(self) -> None:
        side = _number("side", self.side, *SIDE_RANGE, "m")
        lo, hi = THICKNESS_RATIO_RANGE
        _number("thickness", self.thickness, lo * side, hi * side, f"m for a {side:g} m side")
        _number("density", self.density, *DENSITY_RANGE, "kg/m³")
        if self.timestep is not None:
            _number("timestep", self.timestep, *TIMESTEP_RANGE, "s")
        if self.bevel is not None:
            # Below the smallest inradius of the lattice's plates (0.232 sides, 30-30-120).
            _number("bevel", self.bevel, 0.01 * side, 0.2 * side, f"m for a {side:g} m side")
        if not isinstance(self.gravity, bool):
            raise OrigamiError(f"gravity must be True or False, got {self.gravity!r}")
        _number("servo_hz", self.servo_hz, 0.1, 1000.0, "Hz")
        _number("servo_damping", self.servo_damping, 0.01, 100.0, "(damping ratio)")
        _number("eq_timeconst_steps", self.eq_timeconst_steps, 2.0, 1000.0, "timesteps")
        if self.integrator is not None and self.integrator not in _INTEGRATORS:
            raise OrigamiError(
                f"integrator must be one of {', '.join(_INTEGRATORS)}, got {self.integrator!r}"
            )


_INTEGRATORS = {
    name: getattr(mujoco.mjtIntegrator, f"mjINT_{name.upper()}") for name in names.INTEGRATORS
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


#: Camera field of view [deg] and the frame aspect the cameras are fitted for (640x480).
FOVY = 40.0
ASPECT = 4.0 / 3.0
#: Colours: the sheet's front (+z side in the flat sheet) and back, and the held plate.
FRONT_RGBA = (0.80, 0.55, 0.30, 1.0)
BACK_RGBA = (0.32, 0.50, 0.68, 1.0)
HELD_RGBA = (0.55, 0.55, 0.55, 1.0)
#: Mountain and valley crease lines in renders (the usual red and blue).
MOUNTAIN_RGBA = (0.85, 0.10, 0.10, 1.0)
VALLEY_RGBA = (0.10, 0.25, 0.90, 1.0)


def fit_camera(
    points: Array, direction: Array, fovy: float = FOVY, aspect: float = ASPECT
) -> Array:
    """Eye position of a camera looking along ``direction`` that frames every point.

    Iterates on the aim point and the distance until the points' projection is centred in
    the frame and spans 1/1.08 of its width or height (whichever binds), so the sheet fills
    most of the frame without leaving it.
    """
    fwd = direction / np.linalg.norm(direction)
    up0 = np.array([0.0, 0.0, 1.0]) if abs(fwd[2]) < 0.99 else np.array([0.0, 1.0, 0.0])
    right = np.cross(fwd, up0)
    right /= np.linalg.norm(right)
    up = np.cross(right, fwd)
    ty = math.tan(math.radians(fovy) / 2)
    tx = ty * aspect
    aim = 0.5 * (points.min(axis=0) + points.max(axis=0))
    dist = 3.0 * float(np.ptp(points, axis=0).max()) + 1e-9
    for _ in range(60):
        eye = aim - fwd * dist
        rel = points - eye
        depth = np.maximum(rel @ fwd, 1e-9)
        u = (rel @ right) / (depth * tx)  # -1..1 across the frame
        v = (rel @ up) / (depth * ty)
        umid, vmid = 0.5 * (u.max() + u.min()), 0.5 * (v.max() + v.min())
        span = max(0.5 * float(np.ptp(u)), 0.5 * float(np.ptp(v)))
        d = float(np.median(depth))
        aim = aim + right * (umid * d * tx) + up * (vmid * d * ty)
        dist *= 0.3 + 0.7 * span * 1.08
    return np.asarray(aim - fwd * dist, dtype=float)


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
    _add_assets(spec)
    plates = _add_plates(spec, desc, phys, parent, how)
    loops = _add_loops(spec, desc, phys, plates.tree_creases)
    act_names = _add_drive(spec, desc, phys, plates)
    _add_contact_excludes(spec, desc)
    _add_sensors(spec, [*plates.pivot_joints, *plates.tree_creases.values()], plates.gauge)
    _add_scene(spec, desc.pattern.vertices, desc.motion, phys)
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


def _add_assets(spec: mujoco.MjSpec) -> None:
    """Sky, floor texture and the materials of the sheet's two sides."""
    spec.add_texture(
        name="sky",
        type=mujoco.mjtTexture.mjTEXTURE_SKYBOX,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT,
        rgb1=[0.80, 0.84, 0.90],
        rgb2=[0.35, 0.40, 0.48],
        width=256,
        height=256,
    )
    spec.add_texture(
        name="floor",
        type=mujoco.mjtTexture.mjTEXTURE_2D,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
        rgb1=[0.62, 0.64, 0.66],
        rgb2=[0.54, 0.56, 0.58],
        width=256,
        height=256,
    )
    floor = spec.add_material(name="floor", texrepeat=[8, 8], reflectance=0.0)
    floor.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "floor"
    # Moderate specular and no emission: the shading stays visible on every face.
    for name, rgba in (("front", FRONT_RGBA), ("back", BACK_RGBA), ("held", HELD_RGBA)):
        spec.add_material(name=name, rgba=list(rgba), specular=0.1, shininess=0.3)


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
    limit = phys.fold_limit
    limit_solref = [phys.eq_timeconst_steps * phys.dt, 1.0]

    bodies: dict[int, mujoco.MjsBody] = {}
    tree_creases: dict[int, str] = {}
    pivot_joints = [names.pivot_joint(vn[pv.vertex]) for pv in desc.pivots]
    gauge_name: str | None = None
    local = np.zeros((cp.n_faces, 3, 3))
    meshes: dict[bytes, str] = {}  # plates of one shape (and bevels) share their meshes
    order = sorted(range(cp.n_faces), key=lambda f: _depth(parent, f))
    for f in order:
        pbody = spec.worldbody if parent[f] == -1 else bodies[parent[f]]
        pcen = np.zeros(3) if parent[f] == -1 else cen[parent[f]]
        b = pbody.add_body(name=names.body(plate_names[f]), pos=(cen[f] - pcen).tolist())
        bodies[f] = b
        tri = V[cp.faces[f]] - cen[f]
        local[f] = tri
        key = np.round(tri, 12).tobytes() + bevelled[f].tobytes()
        if key not in meshes:
            base = names.mesh(str(len(meshes)))
            meshes[key] = base
            verts, faces = plate_solid(tri, phys.thickness, phys.bevel_width, bevelled[f])
            spec.add_mesh(
                name=base, uservert=verts.ravel().tolist(), userface=faces.ravel().tolist()
            )
            halves = plate_halves(tri, phys.thickness, phys.bevel_width, bevelled[f])
            for side_name, (hv, hf) in zip(("front", "back"), halves, strict=True):
                spec.add_mesh(
                    name=f"{base}_{side_name}",
                    uservert=hv.ravel().tolist(),
                    userface=hf.ravel().tolist(),
                )
        mesh = meshes[key]
        _add_plate_geoms(b, mesh, plate_names[f], f in held, phys.density)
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
                # The bevelled plates meet face to face at ±fold_limit (loop creases, which
                # have no joint, are watched by the simulation instead).
                limited=mujoco.mjtLimited.mjLIMITED_TRUE,
                range=[-limit, limit],
                solref_limit=limit_solref,
            )
            tree_creases[idx] = jn
    return _Plates(bodies, tree_creases, pivot_joints, gauge_name, local)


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
    solref = [phys.eq_timeconst_steps * phys.dt, 1.0]
    loops = []
    for c in range(cp.n_creases):
        if c in tree_creases:
            continue
        loops.append(c)
        f1, f2 = (int(x) for x in cp.crease_faces[c])
        for v in cp.creases[c]:
            eq = spec.add_equality(
                name=names.loop_equality(cp.crease_names[c], cp.vertex_names[v]),
                type=mujoco.mjtEq.mjEQ_CONNECT,
                objtype=mujoco.mjtObj.mjOBJ_BODY,
                name1=names.body(cp.face_names[f1]),
                name2=names.body(cp.face_names[f2]),
                solref=solref,
                solimp=list(phys.eq_solimp),
            )
            eq.data[0:3] = (V[v] - cen[f1]).tolist()
    return loops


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


def _add_sensors(spec: mujoco.MjSpec, joints: list[str], gauge: str | None) -> None:
    """A jointpos sensor on every hinge."""
    for j in [*joints, *([gauge] if gauge else [])]:
        spec.add_sensor(
            name=names.sensor(j),
            type=mujoco.mjtSensor.mjSENS_JOINTPOS,
            objtype=mujoco.mjtObj.mjOBJ_JOINT,
            objname=j,
        )


def _add_scene(spec: mujoco.MjSpec, flat: Array, motion: Array | None, phys: Physical) -> None:
    """Floor (visual only) under the whole motion, a shadow-casting light, fitted cameras.

    ``flat`` (V, 3) and ``motion`` (k, V, 3) are in plate sides."""
    s = phys.side
    motion = motion if motion is not None and motion.size else None
    pts = (flat if motion is None else motion.reshape(-1, 3)) * s
    pts = np.vstack([pts, flat * s])  # the flat sheet too
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    size = float(np.ptp(pts, axis=0).max())
    spec.stat.extent = size
    spec.stat.center = (0.5 * (lo + hi)).tolist()
    vis = spec.visual
    vis.global_.offwidth = 1280
    vis.global_.offheight = 960
    vis.global_.fovy = FOVY
    vis.quality.shadowsize = 2048
    vis.map.shadowclip = 3.0  # the shadow map covers the floor in view: no acne at its edge
    vis.headlight.ambient = [0.22, 0.22, 0.22]
    vis.headlight.diffuse = [0.28, 0.28, 0.28]
    vis.headlight.specular = [0.0, 0.0, 0.0]
    floor_z = float(lo[2]) - phys.thickness - 0.15 * size
    wb = spec.worldbody
    wb.add_geom(
        name=names.FLOOR,
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[2 * size, 2 * size, 0.1 * size],
        pos=[float(0.5 * (lo[0] + hi[0])), float(0.5 * (lo[1] + hi[1])), floor_z],
        material="floor",
        contype=0,
        conaffinity=0,
        group=0,
    )
    for cam, direction in (
        ("overview", np.array([-0.45, 1.0, -0.75])),
        ("top", np.array([0.0, 1e-3, -1.0])),
        ("side", np.array([-1.0, 0.0, -0.2])),
    ):
        eye = fit_camera(pts, direction)
        target = eye + direction / np.linalg.norm(direction)
        wb.add_camera(name=cam, pos=eye.tolist(), quat=_look_at(eye, target).tolist(), fovy=FOVY)
    wb.add_light(
        name="sun",
        pos=[float(lo[0]) - 0.5 * size, float(lo[1]) - 0.8 * size, float(hi[2]) + 2.0 * size],
        dir=[0.35, 0.55, -1.0],
        type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL,
        castshadow=True,
        diffuse=[0.5, 0.5, 0.5],
        specular=[0.1, 0.1, 0.1],
        ambient=[0.1, 0.1, 0.1],
    )


def _depth(parent: list[int], f: int) -> int:
    d = 0
    while parent[f] != -1:
        f = parent[f]
        d += 1
    return d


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


def holding_ctrl(
    model: mujoco.MjModel,
    layout: Layout | SheetLayout,
    qpos: Array,
    basis: Array | None = None,
) -> Array:
    """(A,) position-servo targets minus joint values that hold the model still at ``qpos``
    against gravity: holding torque / kp (see :func:`holding_torque`)."""
    joints = [_act_joint(model, a) for a in layout.actuators]
    kp = np.array([float(model.actuator(a).gainprm[0]) for a in layout.actuators])
    return holding_torque(model, qpos, joints, basis) / kp


def compile_model(
    desc: ModelDescription | SheetDescription,
    phys: Physical | None = None,
    ctrl_min: float | None = None,
) -> tuple[mujoco.MjSpec, mujoco.MjModel, Any]:
    """Build, compile, and add the ``home`` keyframe (qpos and ctrl at the home state).

    The home control holds the home pose against gravity (:func:`holding_ctrl`), so a model
    left at its home control stays there. ``ctrl_min`` [rad] lowers the actuators' range below
    the mechanism's (to command a drive past a lock and see it stall).
    """
    layout: Layout | SheetLayout
    if isinstance(desc, SheetDescription):
        phys = (phys or Physical()).resolve(desc.n_plates)
        spec, layout = build_sheet_spec(desc, phys)
    else:
        phys = (phys or Physical()).resolve(desc.pattern.n_faces)
        spec, layout = build_spec(desc, phys)
    if ctrl_min is not None:
        for a in layout.actuators:
            act = spec.actuator(a)
            act.ctrlrange = [min(float(act.ctrlrange[0]), ctrl_min), float(act.ctrlrange[1])]
    # The home keyframe, filled in below: the one compile then holds it (the gains and the
    # keyframe are written into the compiled model as into the spec; a second compile took a
    # fifth of a 5626-body sheet's build).
    key = spec.add_key(name=names.HOME_KEY)
    try:
        model = spec.compile()
    except ValueError as e:  # pragma: no cover - Physical's ranges keep MuJoCo content
        raise OrigamiError(f"MuJoCo refused the model: {e}") from None
    # Servo gains from the drive joint's inertia through the loops: kp = ω²·I, kv = 2ζω·I.
    w = 2 * math.pi * phys.servo_hz
    if isinstance(desc, SheetDescription) and isinstance(layout, SheetLayout):
        qpos = sheet_qpos(model, layout, desc.home_fold)  # base carriers too
    else:
        qpos = model.qpos0.copy()
        for jn, v in layout.home_qpos.items():
            qpos[model.joint(jn).qposadr[0]] = v
    joints = [_act_joint(model, a) for a in layout.actuators]
    basis = (
        sheet_basis(model, layout, desc, desc.home_fold)
        if isinstance(desc, SheetDescription) and isinstance(layout, SheetLayout)
        else None
    )
    inertias = constrained_inertia(model, qpos, joints, basis)
    sheet = isinstance(desc, SheetDescription) and isinstance(layout, SheetLayout)
    # Crease patterns only: the lattice's servo is overdamped by its hinges too (nine plates:
    # 1.27x critical), but its stop angles and tolerances are calibrated on these gains.
    dampings = constrained_damping(model, qpos, joints, basis) if sheet else [0.0] * len(joints)
    zeta = phys.servo_damping
    kps = []
    for a, inertia, c in zip(layout.actuators, inertias, dampings, strict=True):
        # Near the flat state (large n lock soon after it) the loops make the drive's inertia
        # huge; the servo must still not outrun the explicit step on the joint's own inertia.
        # kp <= SERVO_STEP_CAP·I_own/dt², i.e. ω_own·dt <= √SERVO_STEP_CAP.
        own = 1.0 / float(model.actuator(a).acc0[0])
        kp_max = SERVO_STEP_CAP * own / phys.dt**2
        inertia = min(inertia, kp_max / w**2)
        kp, kv = w * w * inertia, 2 * zeta * w * inertia
        # The hinges' damping that the drive moves through the loops is damping of the servo
        # too: the servo's own kv makes up the rest of the critical damping, and where the
        # hinges alone exceed it (multi-DOF sheets: 2.5-7x, which left the servos creeping
        # with 0.1-0.2 s time constants), kp rises until they are critical (up to the cap).
        if c >= kv:
            kp, kv = min(max(kp, (c / (2 * zeta)) ** 2 / inertia), kp_max), 0.0
        else:
            kv -= c
        act = spec.actuator(a)
        act.set_to_position(kp=kp, kv=kv)
        i = model.actuator(a).id
        model.actuator_gainprm[i] = act.gainprm
        model.actuator_biasprm[i] = act.biasprm
        kps.append(kp)
    # The home control holds against gravity: holding torque / kp (holding_ctrl; the torque
    # does not depend on the gains, so the first compile serves).
    torque = holding_torque(model, qpos, joints, basis)
    ctrl = np.array([layout.home_qpos[j] for j in joints]) + torque / np.array(kps)
    key.qpos, key.ctrl = qpos.tolist(), ctrl.tolist()
    k = model.key(names.HOME_KEY).id
    model.key_qpos[k], model.key_ctrl[k] = qpos, ctrl
    return spec, model, layout


def _null_space(model: mujoco.MjModel, qpos: Array) -> tuple[mujoco.MjData, Array]:
    """MjData at ``qpos`` (at rest) and a basis N (nv, k) of the equality Jacobian's null
    space: the motions the closed loops and couplings allow (the mechanism's DOF)."""
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_forward(model, data)
    rows = data.efc_type[: data.nefc] == mujoco.mjtConstraint.mjCNSTR_EQUALITY
    J = _efc_jacobian(model, data)[rows]
    if not J.shape[0]:
        return data, np.eye(model.nv)
    _, sv, vt = np.linalg.svd(J)
    # Relative 1e-12: the null σ come out at ~1e-16 of the largest, the smallest non-null ones
    # of the n = 20 lattice near flat at 3e-10 of it (1e-9 took two of those for motions).
    rank = int(np.sum(sv > max(1e-12 * sv[0], 1e-14)))  # rows all ~0: constraints on the axis
    return data, vt[rank:].T


def _state(model: mujoco.MjModel, qpos: Array) -> mujoco.MjData:
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_forward(model, data)
    return data


def holding_torque(
    model: mujoco.MjModel, qpos: Array, joints: list[str], basis: Array | None = None
) -> Array:
    """(A,) torques on the actuated ``joints`` that hold the mechanism still at ``qpos``.

    At rest the loops and couplings leave the motions N (:func:`_null_space`); the state is in
    equilibrium when Nᵀ(E·u - qfrc_bias) = 0, E the actuated dofs' unit columns and qfrc_bias
    gravity (velocities are zero). Solved for u in the least-squares sense (exact when the
    actuators span the DOF, as the lattice's do).
    """
    data, N = _null_space(model, qpos) if basis is None else (_state(model, qpos), basis)
    dofs = [int(model.joint(j).dofadr[0]) for j in joints]
    E = np.zeros((model.nv, len(dofs)))
    E[dofs, range(len(dofs))] = 1.0
    u, *_ = np.linalg.lstsq(N.T @ E, N.T @ np.asarray(data.qfrc_bias), rcond=None)
    return np.asarray(u, dtype=float)


def constrained_inertia(
    model: mujoco.MjModel, qpos: Array, joints: list[str], basis: Array | None = None
) -> list[float]:
    """Inertia each joint sees with the equality constraints held hard, at ``qpos``.

    With N a basis of the equality Jacobian's null space (the mechanism's DOF) and M the joint
    inertia matrix, a unit torque at dof j accelerates it by e_jᵀ N (NᵀMN)⁻¹ Nᵀ e_j: the
    inertia is the inverse of that. (MuJoCo's actuator_acc0 ignores the loops and is far
    smaller: the whole sheet moves with the drive.)

    ``basis``: N given (e.g. from the kinematics, for a sheet too large for the dense SVD of
    the constraint Jacobian); M·N is then formed column by column (mj_mulM), never M.
    """
    if basis is None:
        data, N = _null_space(model, qpos)
        M = np.zeros((model.nv, model.nv))
        mujoco.mj_fullM(model, data, M)
        MN = M @ N
    else:
        data, N = _state(model, qpos), basis
        MN = np.zeros_like(N)
        for k in range(N.shape[1]):
            col = np.zeros(model.nv)
            mujoco.mj_mulM(model, data, col, np.ascontiguousarray(N[:, k]))
            MN[:, k] = col
    Minv = np.linalg.inv(N.T @ MN)
    out = []
    for jn in joints:
        j = int(model.joint(jn).dofadr[0])
        acc = float(N[j] @ Minv @ N[j])
        out.append(1.0 / acc)
    return out


def constrained_damping(
    model: mujoco.MjModel, qpos: Array, joints: list[str], basis: Array | None = None
) -> list[float]:
    """Passive joint damping each joint sees through the loops with the other joints held,
    at ``qpos``: c_k = b_kᵀ·diag(dof_damping)·b_k, b_k the motion per unit of joint k with
    the others fixed (B = N·N[J]⁻¹, N the mechanism's motions). Zeros where the joints do not
    fix the motion (fewer or more than its DOF)."""
    if basis is None:
        _, N = _null_space(model, qpos)
    else:
        N = basis
    J = [int(model.joint(jn).dofadr[0]) for jn in joints]
    if N.shape[1] != len(J):
        return [0.0] * len(J)
    try:
        B = N @ np.linalg.inv(N[J])
    except np.linalg.LinAlgError:  # pragma: no cover - the drive fixes the motion
        return [0.0] * len(J)
    C = np.asarray(model.dof_damping, dtype=float)
    return [float(b @ (C * b)) for b in B.T]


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


# ----------------------------------------------------------------------------------------------
# Any crease pattern (polygonal plates)
# ----------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class SheetLayout:
    """How a :class:`SheetDescription` maps onto the model.

    Attributes:
        bodies: body name per plate.
        parent: parent plate per plate (-1: the world).
        tree_creases: crease index -> joint name, for creases on the tree.
        loop_creases: crease indices closed by equalities.
        driving: crease indices of the actuated creases, in ctrl order.
        actuators: actuator names, in ctrl order.
        centres: (P, 3) each body's origin in the flat sheet [plate sides] (body frames are
            world-parallel when flat, so a plate's pose is x = xmat·(x_flat - centre) + xpos).
        home_qpos: {joint name: value} at home (the tree's hinges; carriers follow from them,
            :func:`sheet_qpos`).
    """

    bodies: tuple[str, ...]
    parent: tuple[int, ...]
    tree_creases: dict[int, str]
    loop_creases: tuple[int, ...]
    driving: tuple[int, ...]
    actuators: tuple[str, ...]
    centres: Array
    home_qpos: dict[str, float] = field(default_factory=dict)
    #: Plates held in the base plane through a carrier (origami_sim:base_faces, the held
    #: plate excepted): plate -> its carrier's joint names (slide x, slide y, turn z).
    carriers: dict[int, tuple[str, str, str]] = field(default_factory=dict)


def plate_name(p: int) -> str:
    return f"p{p}"


def _sheet_tree(desc: SheetDescription) -> tuple[list[int], list[int], list[bool]]:
    """Spanning tree of plates with every driving crease on it (those first, then the rest in
    breadth-first order from the held plate). Returns parent plate, crease to the parent and
    whether the plate is that crease's left plate, per plate."""
    rs = desc.mechanism.rigid
    P = rs.n_plates
    uf = list(range(P))

    def find(a: int) -> int:
        while uf[a] != a:
            uf[a] = uf[uf[a]]
            a = uf[a]
        return a

    driving = [int(c) for c in desc.mechanism.drive.creases]
    bfs = [int(rs.via[p]) for p in rs.order if rs.via[p] >= 0]
    chosen = []
    for c in dict.fromkeys(driving + bfs + list(range(rs.n_creases))):
        a, b = (find(int(x)) for x in rs.crease_plates[c])
        if a == b:
            if c in driving:
                raise OrigamiError(
                    f"driving creases {', '.join(rs.names[d] for d in driving)} close a loop of "
                    "plates among themselves; pick creases that do not"
                )
            continue
        uf[a] = b
        chosen.append(c)
    adj: list[list[tuple[int, int, bool]]] = [[] for _ in range(P)]
    for c in chosen:
        pl, pr = (int(x) for x in rs.crease_plates[c])
        adj[pr].append((pl, c, True))
        adj[pl].append((pr, c, False))
    parent, via, left = [-2] * P, [-1] * P, [False] * P
    root = desc.fixed_plate
    parent[root] = -1
    queue = deque([root])
    while queue:
        p = queue.popleft()
        for q, c, is_left in adj[p]:
            if parent[q] == -2:
                parent[q], via[q], left[q] = p, c, is_left
                queue.append(q)
    return parent, via, left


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
            _add_plate_geoms(b, mesh, plate_name(p), held, phys.density, suffix=f"_{k}")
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
    solref = [phys.eq_timeconst_steps * phys.dt, 1.0]
    loops = []
    for c in range(rs.n_creases):
        if c in tree_creases:
            continue
        loops.append(c)
        pl, pr = (int(x) for x in rs.crease_plates[c])
        for v in rs.crease_ends[c].tolist():
            eq = spec.add_equality(
                name=names.loop_equality(rs.names[c], f"v{v}"),
                type=mujoco.mjtEq.mjEQ_CONNECT,
                objtype=mujoco.mjtObj.mjOBJ_BODY,
                name1=names.body(plate_name(pl)),
                name2=names.body(plate_name(pr)),
                solref=solref,
                solimp=list(phys.eq_solimp),
            )
            eq.data[0:3] = (X[v] - centres[pl]).tolist()
    return loops


def _sheet_bases(
    spec: mujoco.MjSpec,
    desc: SheetDescription,
    phys: Physical,
    centres: Array,
    plate_mass: float,
    plate_inertia: float,
) -> dict[int, tuple[str, str, str]]:
    """Hold every base plate in the base plane, free to slide and turn in it (the kinematics'
    base rows, :func:`origami_sim.kinematics.rigid._base_rows`): a carrier body on the world
    with two slides and a turn about z, and the plate welded to it (6 rows against the
    carrier's 3 DOF: the plate's tilt and height). MuJoCo has no planar equality of its own.
    The carrier sits where the plate's body frame is in the flat sheet, so the weld's relative
    pose (from qpos0) is the identity."""
    rs = desc.mechanism.rigid
    solref = [phys.eq_timeconst_steps * phys.dt, 1.0]
    mass = CARRIER_MASS_FRACTION * plate_mass
    inertia = max(CARRIER_MASS_FRACTION * plate_inertia, 1e-12)
    out: dict[int, tuple[str, str, str]] = {}
    for p in rs.base_plates.tolist():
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
    spec: mujoco.MjSpec, desc: SheetDescription, tree_creases: dict[int, str]
) -> tuple[tuple[int, ...], list[str]]:
    """A position servo on each driving crease's hinge (gains set in compile_model)."""
    rs = desc.mechanism.rigid
    driving = tuple(int(c) for c in desc.mechanism.drive.creases)
    acts = []
    for c in driving:
        an = names.actuator(rs.names[c])
        act = spec.add_actuator(
            name=an,
            trntype=mujoco.mjtTrn.mjTRN_JOINT,
            target=tree_creases[c],
            ctrlrange=[-math.pi, math.pi],
            ctrllimited=True,
        )
        act.set_to_position(kp=1.0, kv=0.0)  # gains set in compile_model from the inertia
        acts.append(an)
    return driving, acts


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
) -> tuple[mujoco.MjSpec, SheetLayout]:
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
    _add_assets(spec)
    s = phys.side
    X = desc.vertices * s  # (V, 3) [m]
    faces = desc.mechanism.sheet.faces
    crease_edges = {frozenset(rs.crease_ends[c].tolist()) for c in range(rs.n_creases)}
    parent, via, left = _sheet_tree(desc)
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
    limit = phys.fold_limit
    limit_solref = [phys.eq_timeconst_steps * phys.dt, 1.0]
    order = sorted(range(P), key=lambda p: _depth(parent, p))
    bodies: dict[int, mujoco.MjsBody] = {}
    tree_creases: dict[int, str] = {}
    meshes: dict[bytes, str] = {}
    for p in order:
        pbody = spec.worldbody if parent[p] == -1 else bodies[parent[p]]
        pcen = np.zeros(3) if parent[p] == -1 else centres[parent[p]]
        b = pbody.add_body(name=names.body(plate_name(p)), pos=(centres[p] - pcen).tolist())
        bodies[p] = b
        _sheet_plate_geoms(spec, b, p, desc, phys, X, centres[p], crease_edges, meshes)
        if parent[p] == -1:
            continue
        c = via[p]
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
    loops = _sheet_loops(spec, desc, phys, X, centres, tree_creases)
    carriers = _sheet_bases(
        spec, desc, phys, centres, float(area * phys.thickness * phys.density), float(plate_inertia)
    )
    driving, acts = _sheet_drive(spec, desc, tree_creases)
    _sheet_excludes(spec, desc)
    _add_sensors(spec, list(tree_creases.values()), None)
    _add_scene(spec, desc.vertices, desc.motion, phys)
    home = {jn: float(desc.home_fold[c]) for c, jn in tree_creases.items()}
    layout = SheetLayout(
        bodies=tuple(names.body(plate_name(p)) for p in range(P)),
        parent=tuple(parent),
        tree_creases=tree_creases,
        loop_creases=tuple(loops),
        driving=driving,
        actuators=tuple(acts),
        centres=centres / s,
        home_qpos=home,
        carriers=carriers,
    )
    return spec, layout


def sheet_qpos(model: mujoco.MjModel, layout: SheetLayout, fold: Array) -> Array:
    """(nq,) the model's qpos at fold angles ``fold`` (C,) [rad]: the tree's hinges, and each
    base carrier where its plate is (the plate's in-plane offset and turn from the flat
    sheet, read from the tree's forward kinematics)."""
    if not layout.carriers:
        return _tree_qpos(model, layout, fold)
    return _sheet_state(model, layout, fold)[0]


def _tree_qpos(model: mujoco.MjModel, layout: SheetLayout, fold: Array) -> Array:
    """qpos0 with the tree's hinges at fold angles ``fold``."""
    qpos = model.qpos0.copy()
    for c, jn in layout.tree_creases.items():
        qpos[model.joint(jn).qposadr[0]] = float(fold[c])
    return qpos


def _sheet_state(
    model: mujoco.MjModel, layout: SheetLayout, fold: Array
) -> tuple[Array, mujoco.MjData]:
    """:func:`sheet_qpos` and MjData with the plates' poses there (mj_kinematics: the plates
    hang from the tree only, so the carriers do not move them)."""
    qpos = _tree_qpos(model, layout, fold)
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


def sheet_basis(
    model: mujoco.MjModel, layout: SheetLayout, desc: SheetDescription, fold: Array
) -> Array:
    """(nv, d) the sheet's motions at fold angles ``fold`` in joint velocities, from the
    kinematics (∂ρ/∂ρ_D of :func:`origami_sim.kinematics.rigid.motion_basis` on the tree
    hinges): the null space of the loop constraints without a dense SVD of their Jacobian."""
    from origami_sim.kinematics.rigid import motion_basis

    T = motion_basis(desc.mechanism.rigid, desc.mechanism.drive, fold)
    N = np.zeros((model.nv, T.shape[1]))
    for c, jn in layout.tree_creases.items():
        N[int(model.joint(jn).dofadr[0])] = T[c]
    if layout.carriers:
        # Each carrier moves with its plate: the plate body's in-plane velocity at its origin
        # (where the carrier's is) and its turn rate, from the tree's Jacobian.
        _, data = _sheet_state(model, layout, fold)
        mujoco.mj_comPos(model, data)
        jacp = np.zeros((3, model.nv))
        jacr = np.zeros((3, model.nv))
        for p, joints in layout.carriers.items():
            b = model.body(layout.bodies[p]).id
            mujoco.mj_jac(model, data, jacp, jacr, data.xpos[b], b)
            rows = (jacp[0] @ N, jacp[1] @ N, jacr[2] @ N)
            for jn, row in zip(joints, rows, strict=True):
                N[int(model.joint(jn).dofadr[0])] = row
    return N
