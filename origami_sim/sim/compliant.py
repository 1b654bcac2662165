"""Panels that bend, in MuJoCo: the bar-and-hinge model as rigid triangles on spring hinges.

The model (:func:`build_compliant`) is the bar-and-hinge model of
:mod:`origami_sim.kinematics.compliant` with its bars made rigid inside each triangle, which is
what MuJoCo's bodies are:

* every triangle of the triangulated sheet is a body (a thin prism of the sheet's thickness,
  its mass from the sheet's density);
* the hinges on a spanning tree of the triangles (breadth first from the held triangle) are
  hinge joints with ``stiffness`` k (the same k as the reference's) about ``springref``; the
  rest angle moves at run time through ``model.qpos_spring`` (fold percent × target);
* every other hinge closes its loop with two ``connect`` equalities (at the ends of its axis;
  their softness is the only in-plane compliance left, far stiffer than the reference's bars)
  and carries its spring as equal and opposite torques about its axis, applied each step from
  the bodies' poses (MuJoCo has no spring on an equality-closed hinge);
* each joint is damped at the critical rate of its own stiffness against its own inertia
  (``damping_ratio`` 1 by default), so a fold percent settles in a few of its periods;
* triangles that share no vertex collide (MuJoCo contacts between the prisms); those that
  share one are excluded, as in the rigid model.

:func:`fold_compliant` steps the fold percent and lets the sheet settle at each one; its fold
angles are then checked against the quasi-static reference's at the same fold percent
(:func:`origami_sim.kinematics.compliant.fold_static`), crease by crease. The flat state's
bifurcation is treated as there: the sheet starts from the same nudged flat state
(:func:`origami_sim.kinematics.compliant.flat_seed`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from typing import overload

import mujoco
import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from origami_sim.angles import angle_diff
from origami_sim.errors import OrigamiError
from origami_sim.kinematics import compliant as bh
from origami_sim.kinematics.graph import spanning_tree
from origami_sim.kinematics.solids import polygon_solid
from origami_sim.model import health
from origami_sim.model.mjcf import sheet_scene, tree_depth
from origami_sim.patterns import names
from origami_sim.sim.compliant_nodes import NodeModel, NodePhysics, build_nodes

Array = NDArray[np.float64]
IntArray = NDArray[np.intp]

#: The quasi-static reference a compliant MuJoCo run is checked against has its bars this much
#: stiffer than the sheet's membrane (:func:`origami_sim.kinematics.compliant.inextensible`):
#: MuJoCo's triangles are rigid and its loops close through stiff equalities, so its in-plane
#: compliance is far below the sheet's (a flapping bird strains 2e-6 in MuJoCo, 1e-4 in the
#: reference as it is). The job's cross-check and the envs' reference use it alike.
MEMBRANE = 30.0


@dataclass(frozen=True)
class CompliantPhysics:
    """MuJoCo settings of the compliant model.

    Attributes:
        density: the sheet's density [kg/m³] (paper about 800).
        damping_ratio: each hinge's damping against its own stiffness and inertia.
        timestep: the largest MuJoCo step [s]; the step is also kept under a fifth of the
            stiffest hinge's period.
        gravity: gravity on (the reference has none: off for the cross-check).
        contact: contacts between triangles that share no vertex.
        eq_solref_steps: the loop connects' time constant in steps (MuJoCo's floor is 2).
        facet_armature: after the first fold-percent step, give each joint stiffer than
            the fastest crease (the facet hinges: panel bending, 40-300x stiffer than
            creases) armature, rotor inertia on its own DOF, that slows it to the fastest
            crease's rate. The equilibria are those of the same energy (armature is inertia,
            not weight), and the step that those stiff hinges set grows: 10x on Origami
            Simulator's Miura-ori, 6x on its flapping bird, with the same settled angles
            (docs/library.md). Not at the first step: the jump out of the nudged flat state
            with slow facets left a 3x3 Miura-ori's branch.
    """

    density: float = 800.0
    damping_ratio: float = 1.0
    timestep: float = 2e-4
    gravity: bool = False
    contact: bool = True
    eq_solref_steps: float = 2.0
    facet_armature: bool = True


@dataclass(frozen=True, eq=False)
class _LoopSprings:
    """The loop hinges' springs, gathered once: their triangles' bodies (K,), axes in the
    left triangle's frame (K, 3), stiffness (K,) [N·m/rad], and the (bodies, K) map of each
    hinge's torque onto its right (+1) and left (−1) triangle."""

    left: IntArray
    right: IntArray
    axis: Array
    k: Array
    scatter: sp.csr_matrix


@dataclass(eq=False)
class CompliantModel:
    """A compiled compliant model and what the simulation needs to drive and read it.

    Attributes:
        bh: the bar-and-hinge model it implements.
        model: the compiled MjModel.
        tri_body: (T,) body id of each triangle.
        joint_hinge: (J,) the hinge each joint is; joint_qadr: (J,) its qpos address.
        loop_hinge: (K,) hinges closed by equalities; loop_axis: (K, 3) their axes in the
            left triangle's frame (unit); their springs' rest angles are ``loop_rest``.
        axis_local: (H, 3) each hinge's axis a -> b in its left triangle's frame.
        left_body, right_body: (H,) body ids of each hinge's two triangles.
    """

    bh: bh.BarHinge
    model: mujoco.MjModel
    tri_body: IntArray
    joint_hinge: IntArray
    joint_qadr: IntArray
    loop_hinge: IntArray
    axis_local: Array
    left_body: IntArray
    right_body: IntArray
    xml: str = ""
    loop_rest: Array = field(default_factory=lambda: np.zeros(0))
    #: The joints' stepping settings without armature and with it (None: the model has
    #: none, CompliantPhysics.facet_armature); set by build_compliant.
    stepping: tuple[_Stepping, _Stepping | None] | None = None
    dof_adr: IntArray = field(default_factory=lambda: np.zeros(0, dtype=np.intp))
    #: Settled when every joint is slower than this [rad/s].
    vel_tol: float = 1e-5

    @property
    def has_armature(self) -> bool:
        """Whether fold_compliant switches to armature after its first step."""
        return self.stepping is not None and self.stepping[1] is not None

    def use_armature(self, on: bool) -> None:
        """Switch the joints to their armature settings (CompliantPhysics.facet_armature)
        or back: armature, damping, the step and the contacts' time constant with it (the
        settings without armature where the model has none)."""
        if self.stepping is None:
            raise OrigamiError("the compliant model has no stepping settings: build_compliant")
        plain, quick = self.stepping
        st = quick if on and quick is not None else plain
        m = self.model
        m.dof_armature[self.dof_adr] = st.armature
        m.dof_damping[self.dof_adr] = st.damping
        m.opt.timestep = st.timestep
        # Contacts as stiff as the step allows (MuJoCo's default 20 ms time constant lets
        # thin panels sink through each other at these time scales).
        m.geom_solref[:] = [4 * st.timestep, 1.0]

    def set_percent(self, percent: float | Array) -> None:
        """Move every hinge's rest angle to fold ``percent`` (tree: qpos_spring; loops)."""
        rest = self.bh.rest(percent)
        self.model.qpos_spring[self.joint_qadr] = rest[self.joint_hinge]
        self.loop_rest = rest[self.loop_hinge]

    def fold_angles(self, data: mujoco.MjData, which: IntArray | None = None) -> Array:
        """(H,) every hinge's fold angle [rad] from its two triangles' poses (FOLD sign), or
        of the hinges ``which`` only."""
        h = slice(None) if which is None else which
        R = data.xmat.reshape(-1, 3, 3)
        Rl, Rr = R[self.left_body[h]], R[self.right_body[h]]
        e = np.einsum("hij,hj->hi", Rl, self.axis_local[h])
        n1, n2 = Rl[:, :, 2], Rr[:, :, 2]
        sin = np.einsum("hi,hi->h", np.cross(n2, n1), e)
        return np.asarray(np.arctan2(sin, np.einsum("hi,hi->h", n1, n2)))

    def fold_rates(self, data: mujoco.MjData, which: IntArray | None = None) -> Array:
        """(H,) every hinge's fold-angle velocity [rad/s] (or the hinges ``which``'):
        (ω_left - ω_right)·ê from MuJoCo's cvel, ê the axis in the world."""
        h = slice(None) if which is None else which
        R = data.xmat.reshape(-1, 3, 3)
        e = np.einsum("hij,hj->hi", R[self.left_body[h]], self.axis_local[h])
        w = data.cvel[:, :3]
        return np.asarray(np.einsum("hi,hi->h", w[self.left_body[h]] - w[self.right_body[h]], e))

    # -- what the fold loop asks of a compliant model (NodeModel answers the same) ----------

    def apply_springs(self, data: mujoco.MjData) -> None:
        """The forces MuJoCo does not apply itself, before each step: the loop springs."""
        self.apply_loop_springs(data)

    def is_settled(self, data: mujoco.MjData, rates: object = None) -> bool:
        """Whether every joint is slower than ``vel_tol`` [rad/s]."""
        return float(np.abs(data.qvel).max()) < self.vel_tol

    def settle_seconds(self, max_time: float) -> float:
        """How long a fold-percent step may take to settle [s]: ``max_time``."""
        return max_time

    def retune(self, data: mujoco.MjData, percent: float | None) -> None:
        """Nothing: the panel model's damping is its joints' own (the node model retunes)."""

    def ramp_seconds(self, dp: float, rate: float) -> float:
        """How long a fold-percent step of ``dp`` ramps [s]: at ``rate`` [1/s]."""
        return dp / rate

    def seed(self) -> Array:
        """(nq,) the nudged flat state (:func:`seed_qpos`)."""
        return seed_qpos(self)

    def nodes(self, data: mujoco.MjData) -> Array:
        """(V, 3) node positions [m] (:func:`node_positions`)."""
        return node_positions(self, data)

    def apply_loop_springs(self, data: mujoco.MjData) -> None:
        """The loop hinges' springs as torques ±k(θ − θ_rest)·ê on their two triangles
        (a right triangle turns about −ê as θ grows), into ``data.xfrc_applied`` (pure
        torques: MuJoCo maps them to joint forces in its own step). It runs before every
        step, so each quantity is computed once, from arrays gathered once (_LoopSprings)."""
        data.xfrc_applied[:] = 0.0
        if not len(self.loop_hinge):
            return
        ls = self._loop_springs
        R = data.xmat.reshape(-1, 3, 3)
        Rl, Rr = R[ls.left], R[ls.right]
        e = np.einsum("kij,kj->ki", Rl, ls.axis)  # the axes in the world
        n1, n2 = Rl[:, :, 2], Rr[:, :, 2]
        theta = np.arctan2(
            np.einsum("ki,ki->k", np.cross(n2, n1), e), np.einsum("ki,ki->k", n1, n2)
        )
        t = (ls.k * angle_diff(theta, self.loop_rest))[:, None] * e
        data.xfrc_applied[:, 3:] = ls.scatter @ t

    @cached_property
    def _loop_springs(self) -> _LoopSprings:
        h = self.loop_hinge
        left, right = self.left_body[h], self.right_body[h]
        scatter = np.zeros((self.model.nbody, len(h)))
        np.add.at(scatter, (right, np.arange(len(h))), 1.0)
        np.add.at(scatter, (left, np.arange(len(h))), -1.0)
        return _LoopSprings(
            left, right, self.axis_local[h], self.bh.k_hinge[h], sp.csr_matrix(scatter)
        )


def _tree(model: bh.BarHinge) -> tuple[IntArray, IntArray, IntArray]:
    """The triangles' spanning tree of the stiffest hinges (Kruskal, stiffest first): the
    off-tree hinges carry their springs explicitly, so they should be the soft ones (creases,
    not facets), which keeps the time step large. Each triangle's parent (-1 root, the held
    triangle) and the hinge to it (-1 root), and the hinges off the tree."""
    left, right = _sides(model)
    held = set(model.held.tolist())
    root = next(t for t, tri in enumerate(model.tris.tolist()) if set(tri) == held)
    order = np.argsort(-model.k_hinge, kind="stable")
    tree = spanning_tree(len(model.tris), np.stack([left, right], axis=1), order, root)
    if not tree.connected:
        raise OrigamiError("the triangulated sheet is not connected through its hinges")
    parent, via = tree.parent, tree.via
    loops = np.nonzero(~tree.on_tree)[0].astype(np.intp)
    return parent, via, loops


def _sides(model: bh.BarHinge) -> tuple[IntArray, IntArray]:
    """(H,) each hinge's left triangle (a -> b counter-clockwise in it) and right one."""
    tri_of = {}
    for t, tri in enumerate(model.tris.tolist()):
        for u, v in ((tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])):
            tri_of[(u, v)] = t
    ab = model.hinges[:, :2].tolist()
    left = np.array([tri_of[(a, b)] for a, b in ab], dtype=np.intp)
    right = np.array([tri_of[(b, a)] for a, b in ab], dtype=np.intp)
    return left, right


def physics_of(
    formulation: str, density: float, gravity: bool = False, what: str = "compliant_model"
) -> CompliantPhysics | NodePhysics:
    """The default physics of a compliant model by name (``names.COMPLIANT_MODELS``: "panels"
    this module's, "nodes" :mod:`~origami_sim.sim.compliant_nodes`'); for any other name an
    OrigamiError naming ``what`` (the option as its caller spells it) and the choices."""
    if formulation not in names.COMPLIANT_MODELS:
        raise OrigamiError(
            f"{what} must be one of {', '.join(names.COMPLIANT_MODELS)}, got {formulation!r}"
        )
    kind = NodePhysics if formulation == "nodes" else CompliantPhysics
    return kind(density=density, gravity=gravity)


def reference_model(cm: CompliantModel | NodeModel) -> bh.BarHinge:
    """The quasi-static model a MuJoCo run of ``cm`` is checked against: the node model is the
    bar-and-hinge energy itself; the panel model's triangles are rigid, so its reference's
    bars are stiffened (:data:`MEMBRANE`)."""
    return cm.bh if isinstance(cm, NodeModel) else bh.inextensible(cm.bh, MEMBRANE)


@overload
def build_compliant(model: bh.BarHinge, phys: NodePhysics) -> NodeModel: ...
@overload
def build_compliant(model: bh.BarHinge, phys: CompliantPhysics | None = None) -> CompliantModel: ...
def build_compliant(
    model: bh.BarHinge, phys: CompliantPhysics | NodePhysics | None = None
) -> CompliantModel | NodeModel:
    """The compliant MuJoCo model of ``model``: the panel model (see the module docstring),
    or with :class:`~origami_sim.sim.compliant_nodes.NodePhysics` the node model."""
    if isinstance(phys, NodePhysics):
        return build_nodes(model, phys)
    phys = phys or CompliantPhysics()
    X = model.X0
    tris = model.tris
    T = len(tris)
    parent, via, loops = _tree(model)
    left, right = _sides(model)
    cen = X[tris].mean(axis=1)
    thick = model.thickness  # the prisms' thickness: the sheet's, for mass and contact [m]
    spec = mujoco.MjSpec()
    spec.modelname = "compliant_sheet"
    spec.compiler.degree = False
    spec.option.timestep = phys.timestep
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.gravity = [0.0, 0.0, -9.81 if phys.gravity else 0.0]
    order = np.argsort([tree_depth(parent.tolist(), t) for t in range(T)], kind="stable")
    bodies: dict[int, mujoco.MjsBody] = {}
    joint_hinge: list[int] = []
    for t in order.tolist():
        p = int(parent[t])
        pb = spec.worldbody if p == -1 else bodies[p]
        pc = np.zeros(3) if p == -1 else cen[p]
        b = pb.add_body(name=names.body(f"t{t}"), pos=(cen[t] - pc).tolist())
        bodies[t] = b
        verts, faces = polygon_solid(X[tris[t]] - cen[t], thick, 0.0, np.zeros(3, dtype=bool))
        spec.add_mesh(
            name=f"tri{t}", uservert=verts.ravel().tolist(), userface=faces.ravel().tolist()
        )
        b.add_geom(
            type=mujoco.mjtGeom.mjGEOM_MESH, meshname=f"tri{t}", density=phys.density,
            contype=1 if phys.contact else 0, conaffinity=1 if phys.contact else 0,
            rgba=[0.92, 0.9, 0.82, 1.0], name=names.geom(f"t{t}"),
        )  # fmt: skip
        if p == -1:
            continue
        h = int(via[t])
        a, bb = model.hinges[h, :2].tolist()
        e = X[bb] - X[a]
        e /= np.linalg.norm(e)
        is_left = int(left[h]) == t  # a left child rises about +ê (valley > 0)
        b.add_joint(
            name=names.crease_joint(f"h{h}"), type=mujoco.mjtJoint.mjJNT_HINGE,
            pos=(X[a] - cen[t]).tolist(), axis=(e if is_left else -e).tolist(),
            stiffness=float(model.k_hinge[h]), springref=0.0,
        )  # fmt: skip
        joint_hinge.append(h)
    solref = [phys.eq_solref_steps * phys.timestep, 1.0]
    for h in loops.tolist():
        a, bb = model.hinges[h, :2].tolist()
        tl, tr = int(left[h]), int(right[h])
        for v in (a, bb):
            eq = spec.add_equality(
                name=f"loop_h{h}_v{v}", type=mujoco.mjtEq.mjEQ_CONNECT,
                objtype=mujoco.mjtObj.mjOBJ_BODY, name1=names.body(f"t{tl}"),
                name2=names.body(f"t{tr}"), solref=solref, solimp=[0.9999, 0.9999, 0.001, 0.5, 2],
            )  # fmt: skip
            eq.data[0:3] = (X[v] - cen[tl]).tolist()
    _excludes(spec, tris)
    sheet_scene(spec, X, thick)
    m = spec.compile()
    cm = _finish(model, m, joint_hinge, loops, (left, right), phys)
    cm.xml = spec.to_xml()
    return cm


def _excludes(spec: mujoco.MjSpec, tris: IntArray) -> None:
    """Triangles that share a vertex never collide (their prisms meet at the seams)."""
    at: dict[int, list[int]] = {}
    for t, tri in enumerate(tris.tolist()):
        for v in tri:
            at.setdefault(v, []).append(t)
    pairs = {(a, b) for ts in at.values() for a in ts for b in ts if a < b}
    for a, b in sorted(pairs):
        spec.add_exclude(bodyname1=names.body(f"t{a}"), bodyname2=names.body(f"t{b}"))


def _finish(
    model: bh.BarHinge,
    m: mujoco.MjModel,
    joint_hinge: list[int],
    loops: IntArray,
    sides: tuple[IntArray, IntArray],
    phys: CompliantPhysics,
) -> CompliantModel:
    """Ids and local frames; each joint's damping and the time step from its stiffness and
    its own inertia (the mass matrix's diagonal in the flat state)."""
    tris = model.tris
    tri_body = np.array([m.body(names.body(f"t{t}")).id for t in range(len(tris))], dtype=np.intp)
    jh = np.array(joint_hinge, dtype=np.intp)
    jid = [m.joint(names.crease_joint(f"h{h}")).id for h in jh.tolist()]
    qadr = m.jnt_qposadr[jid].astype(np.intp)
    dadr = m.jnt_dofadr[jid].astype(np.intp)
    H = model.hinges
    left, right = sides
    e = model.X0[H[:, 1]] - model.X0[H[:, 0]]
    axis = e / np.linalg.norm(e, axis=1, keepdims=True)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, M)
    inertia = np.diag(M)[dadr]
    k = model.k_hinge[jh]
    k_eff = np.where(k > 0, k, np.max(k, initial=1e-9) * 1e-3)
    w_loop = _loop_rate(model, m.body_mass[tri_body], loops, sides)
    plain = _Stepping.of(k_eff, inertia, np.zeros(len(jh)), w_loop, phys)
    quick = None
    crease = np.isin(jh, model.creases)
    if phys.facet_armature and crease.any():
        # No joint faster than the fastest crease (CompliantPhysics.facet_armature): M's
        # diagonal grows by exactly the armature.
        cap2 = float(np.max(k_eff[crease] / inertia[crease]))
        arm = np.where(crease, 0.0, np.maximum(0.0, k_eff / cap2 - inertia))
        quick = _Stepping.of(k_eff, inertia, arm, w_loop, phys)
    m.geom_solimp[:] = [0.99, 0.999, 0.1 * model.thickness, 0.5, 2.0]
    m.geom_margin[:] = 0.0
    cm = CompliantModel(
        model, m, tri_body, jh, qadr, loops, axis, tri_body[left], tri_body[right],
    )  # fmt: skip
    cm.stepping = (plain, quick)
    cm.dof_adr = dadr
    cm.use_armature(False)
    cm.set_percent(0.0)
    return cm


@dataclass(frozen=True)
class _Stepping:
    """One set of the joints' armature and damping [per DOF] and the step [s] that goes
    with them."""

    armature: Array
    damping: Array
    timestep: float

    @classmethod
    def of(
        cls, k: Array, inertia: Array, arm: Array, w_loop: float, phys: CompliantPhysics
    ) -> _Stepping:
        """Each joint damped at ``phys.damping_ratio`` of critical for its stiffness ``k``
        against its inertia plus armature; the step a fifth of the fastest period (the
        joints' or, explicit, the loop springs' ``w_loop`` [rad/s]), at most phys.timestep."""
        inertia = inertia + arm
        damping = 2.0 * phys.damping_ratio * np.sqrt(k * inertia)
        w = max(float(np.sqrt(np.max(k / inertia, initial=1.0))), w_loop)
        return cls(arm, damping, min(phys.timestep, 0.2 / w))


def _loop_rate(
    model: bh.BarHinge, mass: Array, loops: IntArray, sides: tuple[IntArray, IntArray]
) -> float:
    """The fastest loop spring's rate [rad/s]: it is explicit, so its hinge's lighter
    triangle turning about the axis alone (I = m h² / 6; ``mass`` (T,) [kg]) must stay well
    within the step's stability limit (ω dt < 2). 0 without loops."""
    if not len(loops):
        return 0.0
    H, X, tris = model.hinges, model.X0, model.tris
    L = np.linalg.norm(X[H[loops, 1]] - X[H[loops, 0]], axis=1)
    w = 0.0
    for side in sides:
        ts = side[loops]
        h2 = (np.abs(np.cross(X[tris[ts, 1]] - X[tris[ts, 0]],
                              X[tris[ts, 2]] - X[tris[ts, 0]])[:, 2]) / L) ** 2  # fmt: skip
        w = max(w, float(np.sqrt(np.max(model.k_hinge[loops] / (mass[ts] * h2 / 6)))))
    return w


@dataclass(frozen=True, eq=False)
class CompliantRun:
    """The compliant sheet settled at each fold percent.

    Attributes:
        percent: (k,) fold percents; fold: (k, C) crease fold angles [rad]; facet_fold: (k,);
        strain_max, strain_mean: (k,) vertex strain (the loops' opening; the triangles are
        rigid); settled: (k,) whether the sheet came to rest; steps: (k,); time: (k,) [s];
        contact: (k,) MuJoCo contacts at the end of each percent; qpos: (k, nq);
        time: (k,) simulated time at each [s]; nodes: (k, V, 3) node positions [m];
        vertex_strain, vertex_face_strain: (k, V) Origami Simulator's bar and face strain
        per vertex; stop_reason: "target", "contact" (triangles that share no
        vertex touch: the fold stops there), "unsettled" or "diverged", with its detail.
    """

    percent: Array
    fold: Array
    facet_fold: Array
    strain_max: Array
    strain_mean: Array
    settled: NDArray[np.bool_]
    steps: NDArray[np.int_]
    contact: NDArray[np.int_]
    qpos: Array
    time: Array
    nodes: Array
    vertex_strain: Array
    vertex_face_strain: Array
    stop_reason: str = "target"
    stop_detail: str = ""


def seed_qpos(cm: CompliantModel) -> Array:
    """(nq,) joint angles of :func:`~origami_sim.kinematics.compliant.flat_seed`'s state."""
    th = bh.hinge_angles(bh.flat_seed(cm.bh), cm.bh.hinges)
    q = np.zeros(cm.model.nq)
    q[cm.joint_qadr] = th[cm.joint_hinge]
    return q


def settle(
    cm: CompliantModel | NodeModel,
    data: mujoco.MjData,
    max_time: float = 2.0,
    ramp: tuple[float, float, float] | None = None,
    on_sample: Callable[[mujoco.MjModel, mujoco.MjData], None] | None = None,
) -> tuple[bool, int]:
    """Step until the sheet has settled (``cm.is_settled``, tested every 10 steps after at
    least 20 and the ramp) or ``max_time`` [s] of simulated time (the model's own
    ``settle_seconds``): (settled, steps). ``ramp`` = (from, to, seconds) moves the fold
    percent linearly first (folding, not a jump: a jump of the rest angles can throw a
    non-rigid sheet onto another equilibrium)."""
    m = cm.model
    n = int(cm.settle_seconds(max_time) / m.opt.timestep)
    n_ramp = 0 if ramp is None else max(1, int(ramp[2] / m.opt.timestep))
    for k in range(1, n + 1):
        if ramp is not None and k <= n_ramp:
            cm.set_percent(ramp[0] + (ramp[1] - ramp[0]) * k / n_ramp)
        rates = cm.apply_springs(data)
        try:
            mujoco.mj_step(m, data)
        except mujoco.FatalError as e:
            raise OrigamiError(
                f"the compliant simulation failed after {k} steps{_where(ramp, k, n_ramp, data)}: "
                f"{health.fatal(e, data)}"
            ) from e
        if on_sample is not None:
            on_sample(m, data)
        if not np.isfinite(data.qpos).all():
            raise OrigamiError(f"the compliant simulation diverged after {k} steps")
        if k >= max(20, n_ramp) and k % 10 == 0 and cm.is_settled(data, rates):
            return True, k
    return False, n


def _where(
    ramp: tuple[float, float, float] | None, k: int, n_ramp: int, data: mujoco.MjData
) -> str:
    """Where a step failed: the fold percent then (on a ramp) and the fastest DOF's speed
    (a sheet that snaps through a limit point moves orders of magnitude faster than it
    folds, and what it piles into overflows MuJoCo's arena: Origami Simulator's box pleat
    "cross" at 40 %: 1.2e4 m/s and 14,443 contacts when the arena overflowed)."""
    at = ""
    if ramp is not None:
        at = f" at fold percent {ramp[0] + (ramp[1] - ramp[0]) * min(k, n_ramp) / n_ramp:.3f}"
    return f"{at} (fastest DOF {float(np.abs(data.qvel).max(initial=0.0)):.3g} per s)"


#: The largest fold percent set at once from the nudged flat state [0..1]; a larger first
#: percent is ramped to from here. Set at once, 10 % leaves every library pattern on the
#: slow fold's branch (docs/library.md); a ramp from much nearer flat let the panel model's
#: 3x3 Miura-ori leave its branch (its loops' equalities give way while the hinges pull
#: weakly), and a jump to 50 % put Origami Simulator's Huffman waterbomb on another
#: equilibrium, 11.7° from the slow fold's.
FIRST_JUMP = 0.1


def fold_compliant(
    cm: CompliantModel | NodeModel,
    percents: Array | list[float],
    max_time: float = 2.0,
    rate: float = 1.0,
    stop_at_contact: bool = False,
    on_sample: Callable[[mujoco.MjModel, mujoco.MjData], None] | None = None,
) -> CompliantRun:
    """Fold percent by percent from the nudged flat state: the rest angles are set at once
    to the first percent, at most :data:`FIRST_JUMP` (a ramp from 0 would let the nudge
    relax back to flat, off the branch), then ramped at ``rate`` [1/s] to each percent in
    turn, and the sheet settles at each: the fold angles, strain and contacts there. With
    ``stop_at_contact`` the fold ends at the first percent where triangles touch."""
    data = mujoco.MjData(cm.model)
    data.qpos[:] = cm.seed()
    mujoco.mj_forward(cm.model, data)
    cm.retune(data, None)  # from flat: the flat state's damping, whatever a last fold left
    out: dict[str, list[object]] = {
        k: [] for k in CompliantRun.__dataclass_fields__ if k not in ("stop_reason", "stop_detail")
    }
    last: float | None = None
    reason, detail = "target", "reached the last fold percent"
    ps = np.asarray(percents, dtype=float).tolist()
    for p in ps:
        start = min(p, FIRST_JUMP) if last is None else last
        if last is None:
            cm.set_percent(start)
        ramp = None if start == p else (start, p, cm.ramp_seconds(abs(p - start), rate))
        try:
            ok, steps = settle(cm, data, max_time, ramp=ramp, on_sample=on_sample)
        except OrigamiError as e:
            reason, detail = "diverged", str(e)
            break
        cm.set_percent(p)
        if last is None and cm.has_armature:
            cm.use_armature(True)  # from the second step on (CompliantPhysics)
        last = p
        _record(cm, data, p, ok, steps, out)
        if stop_at_contact and data.ncon > 0:
            reason, detail = "contact", f"{data.ncon} contacts between panels at fold {p:.3f}"
            break
        if not ok:
            reason = "unsettled"
            detail = f"still moving {cm.settle_seconds(max_time):.3g} s after fold {p:.3f}"
            break
        if p < ps[-1]:
            cm.retune(data, p)  # the next step's damping, for the state it starts from
    if not out["percent"]:
        raise OrigamiError(f"the compliant simulation failed at its first step: {detail}")
    run = {k: np.array(v) for k, v in out.items()}
    return CompliantRun(**run, stop_reason=reason, stop_detail=detail)


def _record(
    cm: CompliantModel | NodeModel, data: mujoco.MjData, p: float, ok: bool, steps: int,
    out: dict[str, list[object]],
) -> None:  # fmt: skip
    th = cm.fold_angles(data)
    nodes = cm.nodes(data)
    s = bh.vertex_strain(cm.bh, nodes)
    for key, value in (
        ("percent", p), ("fold", th[cm.bh.creases]),
        ("facet_fold", float(np.abs(th[cm.bh.facet]).max(initial=0.0))),
        ("strain_max", float(s.max())), ("strain_mean", float(s.mean())), ("settled", ok),
        ("steps", steps), ("contact", int(data.ncon)), ("qpos", data.qpos.copy()),
        ("time", float(data.time)), ("nodes", nodes), ("vertex_strain", s),
        ("vertex_face_strain", bh.vertex_face_strain(cm.bh, nodes)),
    ):  # fmt: skip
        out[key].append(value)


def node_positions(cm: CompliantModel, data: mujoco.MjData) -> Array:
    """(V, 3) node positions averaged over the triangles that have them [m] (a loop that
    opens shows as strain of the bars across it)."""
    R = data.xmat.reshape(-1, 3, 3)
    tris = cm.bh.tris
    cen = cm.bh.X0[tris].mean(axis=1)
    acc = np.zeros_like(cm.bh.X0)
    cnt = np.zeros(len(cm.bh.X0))
    for j in range(3):
        v = tris[:, j]
        b = cm.tri_body
        p = data.xpos[b] + np.einsum("tij,tj->ti", R[b], cm.bh.X0[v] - cen)
        np.add.at(acc, v, p)
        np.add.at(cnt, v, 1.0)
    return acc / cnt[:, None]
