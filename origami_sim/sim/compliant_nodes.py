"""Panels that bend, in MuJoCo, as Origami Simulator models them: the nodes are the bodies.

The panel model (:mod:`origami_sim.sim.compliant`) makes every triangle a rigid body and
closes the sheet's loops with equalities; its constraint solve is dense in the spanning tree's
DOF, so beyond about a hundred triangles a step costs milliseconds (the Huffman waterbomb's
798 triangles: 17 ms). This model is the bar-and-hinge model itself
(:mod:`origami_sim.kinematics.compliant`), with nothing made rigid:

* every node of the triangulated sheet is a body of its lumped mass (a third of each triangle
  on it, from the sheet's density and thickness; with Origami Simulator's settings its
  masses, all equal: :func:`node_masses`) on three slide joints; the held triangle's three
  nodes are fixed (bodies without joints), as the reference holds them;
* every bar is a spatial tendon between its two nodes with the bar's stiffness k_b about its
  rest length: MuJoCo's own passive spring (undamped: tendon damping at each bar's critical
  rate made the Huffman waterbomb diverge, in ``implicitfast`` as explicit);
* every hinge (crease and facet) is the spring ½·k·(θ − θ_rest)² on its dihedral angle,
  applied each step as the generalized forces −k·(θ − θ_rest)·∇θ on its four nodes by a
  compiled pass (MuJoCo has no dihedral spring; :meth:`NodeModel.apply_springs`,
  :mod:`~origami_sim.sim.hinge_kernel`);
* with Origami Simulator's settings every triangle's corners are springs on their angles
  (its face stiffness, :mod:`~origami_sim.kinematics.compliant_faces`), applied the same way;
* the triangles are one 2D flex of the sheet's thickness (radius t/2) over the node bodies:
  it draws the sheet, and where contact is on, its triangles that share no vertex collide
  (MuJoCo's flex self-collision).

This is the reference's energy term for term, with the bars of the sheet's own membrane, so
MuJoCo's settled states are checked against the quasi-static reference as it is (the panel
model is checked against one with stiffened bars, ``MEMBRANE``, because its triangles are
rigid). The mass matrix is diagonal and there are no equality constraints: a step costs time
linear in the nodes (0.2 ms on the Huffman waterbomb's 440 nodes, 0.47 ms with its flex
self-collision). It folds the Huffman waterbomb to 100 %, where the panel model takes hours.
The price is the explicit bars: the step is set by the stiffest bar and the settle by the
slowest mode (1,254 steps per slowest time constant on the Huffman waterbomb in Origami
Simulator's units; 1,600 on a 3x3 Miura-ori in the sheet's physical units), so the model
suits Origami Simulator's stiffness settings (``Compliance.origami_simulator``) best.

**Time and damping.** The bars are explicit springs, so the step is bounded by the fastest
node's rate (a Gershgorin bound of M⁻¹K over bars and hinges): dt = ``step_safety`` /
ω_max. Every node is damped in proportion to its mass, c_i = 2·m_i·ω_s, with ω_s the sheet's
slowest rate (the smallest eigenvalue of M⁻¹K at the flat state, from SciPy's sparse
eigensolver; floored at 1 % of the softest crease's node rate for a sheet with a mechanism):
every mode then decays at least as fast as e^(−ω_s·t), the slowest one critically; the bars
ring down in those and in the hinges' own damping (``hinge_damping``). After each
fold-percent step ω_s is the settled state's own slowest rate, never below the flat one's
(:meth:`NodeModel.retune`): a folded sheet is stiffer. The sheet has settled when no hinge
would turn more than ``settle_tol`` [rad] in one slow time constant (|θ̇| / ω_s).
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from dataclasses import dataclass
from functools import cached_property

import mujoco
import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

from origami_sim.errors import OrigamiError
from origami_sim.kinematics import compliant as bh
from origami_sim.kinematics import compliant_faces as faces
from origami_sim.model.mjcf import sheet_scene
from origami_sim.patterns import names
from origami_sim.sim.hinge_kernel import face_forces, hinge_forces

Array = NDArray[np.float64]
IntArray = NDArray[np.intp]

#: The colour-map texture the sheet is drawn with, and the texture coordinates of its two
#: ends (the centres of the first and last texels: no wrap to the other end).
STRAIN_TEXTURE = "strain"
TEX_LO, TEX_HI = 0.5 / 256, 1.0 - 0.5 / 256


@dataclass(frozen=True)
class NodePhysics:
    """MuJoCo settings of the node model.

    Attributes:
        density: the sheet's density [kg/m³].
        gravity: gravity on (the reference has none: off for the cross-check).
        contact: flex self-collision between triangles that share no vertex.
        step_safety: the step as a fraction of 1/ω_max (stability needs ω_max·dt < 2).
        hinge_damping: each hinge's damping on its fold rate, as a fraction of critical for
            its stiffness against its own inertia (the fast local modes ring down; the slow
            ones hardly feel it).
        settle_tol: settled when no hinge turns faster than this [rad] per slow time
            constant 1/ω_s.
        ramp_constants: a fold-percent step's rest angles move over this many slow time
            constants (folding, not a jump).
        max_constants: a fold-percent step that has not settled after this many slow time
            constants is "unsettled".
        retune: after each fold-percent step, the nodes' damping and the settle's time scale
            follow the settled state's own slowest rate (:meth:`NodeModel.retune`), never
            below the flat state's.
    """

    density: float = 800.0
    gravity: bool = False
    contact: bool = True
    step_safety: float = 0.9
    hinge_damping: float = 0.5
    settle_tol: float = 2e-6
    ramp_constants: float = 3.0
    max_constants: float = 400.0
    retune: bool = True


@dataclass(eq=False)
class NodeModel:
    """A compiled node model and what the simulation needs to drive and read it.

    Attributes:
        bh: the bar-and-hinge model it implements (its reference, as it is).
        model: the compiled MjModel; xml: its MJCF.
        node_body: (V,) body id of each node; free: (F,) the nodes that move;
        dof: (F, 3) their slide joints' DOF addresses; qadr: (F, 3) their qpos addresses.
        rest_angle: (H,) every hinge's rest angle now [rad] (:meth:`set_percent`).
        slow_rate: ω_s [rad/s], the sheet's slowest rate (the damping and settle scale):
            the flat state's (``flat_rate``) until :meth:`retune` moves it.
    """

    bh: bh.BarHinge
    model: mujoco.MjModel
    node_body: IntArray
    free: IntArray
    dof: IntArray
    qadr: IntArray
    slow_rate: float
    phys: NodePhysics
    hinge_c: Array | None = None
    xml: str = ""
    rest_angle: Array | None = None
    flat_rate: float = 0.0

    has_armature = False

    def use_armature(self, on: bool) -> None:
        """No joint here is stiffer than its own rate allows: nothing to switch."""

    def set_percent(self, percent: float | Array) -> None:
        """Move every hinge's rest angle to fold ``percent`` (a number or (C,) per crease)."""
        self.rest_angle = self.bh.rest(percent)

    def retune(self, data: mujoco.MjData, percent: float | None) -> None:
        """Damp the nodes for the settled state's slowest rate (``phys.retune``): the
        smallest eigenvalue of M⁻¹H with the reference's full Hessian H at this state and
        fold ``percent``, never below the flat state's rate (a state near a limit point,
        softer than flat, keeps the flat rate). Mass-proportional damping makes every mode
        decay as e^(−ω_s·t), so the flat sheet's rate, its softest (measured on the Huffman
        waterbomb: 0.78 rad/s flat, 0.97, 1.18, 1.30 and 1.91 at 25-100 %), made every
        later step settle slower than it need: its four steps take 62,130 steps with it,
        49,020 retuned, the same states to 1e-4°. ``percent`` None: back to the flat
        state's rate (a fold starts from flat)."""
        rate = self.flat_rate
        if percent is not None and self.phys.retune:
            H = bh.hessian(self.bh, self.positions(data), self.bh.rest(percent))
            mass = self.model.body_mass[self.node_body]
            rate = max(rate, _slowest_rate(H, mass, self.bh, 0.0))
        self.damp(rate)

    def damp(self, rate: float) -> None:
        """Damp every node in proportion to its mass for the slowest rate ``rate`` [rad/s]
        (c = 2·m·ω_s on each of its slide joints), the settle's time scale."""
        self.slow_rate = rate
        mass = self.model.body_mass[self.node_body[self.free]]
        self.model.dof_damping[self.dof.ravel()] = np.repeat(2.0 * mass * rate, 3)

    def colour_by(self, values: Array, top: float) -> None:
        """Draw the sheet coloured by (V,) per-node ``values`` on viridis, 0 .. ``top``
        (the flex's texture coordinates, read at the next ``update_scene``)."""
        u = np.clip(np.asarray(values, dtype=float) / max(top, 1e-300), 0.0, 1.0)
        adr = int(self.model.flex_texcoordadr[0])
        self.model.flex_texcoord[adr : adr + len(u), 0] = TEX_LO + (TEX_HI - TEX_LO) * u

    def positions(self, data: mujoco.MjData) -> Array:
        """(V, 3) node positions [m], from ``qpos`` itself: after ``mj_step`` the bodies'
        ``xpos`` are still those of the state before the step, and springs computed from
        them lag a step, which pumps energy into the sheet (measured: a 3x3 Miura-ori's
        energy grew 18x in 2000 undamped steps)."""
        X = self.bh.X0.copy()
        X[self.free] += data.qpos[self.qadr]
        return X

    def fold_angles(self, data: mujoco.MjData, which: IntArray | None = None) -> Array:
        """(H,) every hinge's fold angle [rad] (FOLD sign), or of the hinges ``which``."""
        H = self.bh.hinges if which is None else self.bh.hinges[which]
        return bh.hinge_angles(self.positions(data), H)

    def fold_rates(self, data: mujoco.MjData, which: IntArray | None = None) -> Array:
        """(H,) every hinge's fold rate θ̇ = Σ ∇θ·v [rad/s], or of the hinges ``which``
        (the compiled pass of :meth:`apply_springs`, its forces discarded)."""
        h = self._h if which is None else np.ascontiguousarray(self.bh.hinges[which])
        X, V = self._state(data)
        zero = np.zeros(len(h))
        rate = np.empty(len(h))
        hinge_forces(X, V, h, zero, zero, zero, np.zeros_like(X), rate)
        return rate

    def _state(self, data: mujoco.MjData) -> tuple[Array, Array]:
        """(V, 3) node positions [m] and velocities [m/s], from qpos and qvel."""
        V = np.zeros(self.bh.X0.shape)
        V[self.free] = data.qvel[self.dof]
        return self.positions(data), V

    def apply_springs(self, data: mujoco.MjData) -> Array:
        """The hinges' springs (and the triangles' corner springs, where the model has them)
        as generalized forces on the free nodes' slide joints, into ``data.qfrc_applied``
        (before each step); returns (H,) the fold-angle rates θ̇ [rad/s] at this state, for
        the settle test. Compiled (:mod:`~origami_sim.sim.hinge_kernel`): a pass over the
        hinges, one over the triangles."""
        assert self.rest_angle is not None and self.hinge_c is not None
        X, V = self._state(data)
        F = np.zeros_like(X)
        rate = np.empty(len(self.bh.hinges))
        hinge_forces(X, V, self._h, self.bh.k_hinge, self.hinge_c, self.rest_angle, F, rate)
        if self.bh.k_face:
            face_forces(X, self._tris, self.bh.alpha0, self.bh.k_face, F)
        data.qfrc_applied[self.dof] = F[self.free]
        return rate

    # -- what the fold loop asks (sim.compliant.fold_compliant; the panel model the same) --

    def is_settled(self, data: mujoco.MjData, rates: Array | None) -> bool:
        """Whether no hinge turns more than settle_tol in one slow time constant (``rates``
        from :meth:`apply_springs`)."""
        r = self.apply_springs(data) if rates is None else rates
        return float(np.abs(r).max(initial=0.0)) < self.phys.settle_tol * self.slow_rate

    def ramp_seconds(self, dp: float, rate: float = 0.0) -> float:
        """How long a fold-percent step's rest angles take to move [s]: ramp_constants slow
        time constants (``rate`` is the panel model's; this model's time is its own)."""
        return self.phys.ramp_constants / self.slow_rate if dp else 0.0

    def settle_seconds(self, max_time: float = 0.0) -> float:
        """How long a fold-percent step may take to settle [s]: max_constants slow time
        constants."""
        return self.phys.max_constants / self.slow_rate

    def seed(self) -> Array:
        """(nq,) the nudged flat state (:func:`seed_qpos`)."""
        return seed_qpos(self)

    def nodes(self, data: mujoco.MjData) -> Array:
        """(V, 3) node positions [m]."""
        return self.positions(data)

    @cached_property
    def _h(self) -> IntArray:
        """(H, 4) the hinges' nodes, contiguous, as the compiled kernel takes them."""
        return np.ascontiguousarray(self.bh.hinges, dtype=np.intp)

    @cached_property
    def _tris(self) -> IntArray:
        """(T, 3) the triangles' nodes, contiguous, for the corner springs' kernel."""
        return np.ascontiguousarray(self.bh.tris, dtype=np.intp)


def node_masses(model: bh.BarHinge, density: float) -> Array:
    """(V,) the node bodies' masses [kg]: lumped (:func:`lumped_mass`) with the sheet's own
    stiffness; with Origami Simulator's normalised settings its own choice, every node
    alike (its ``Node.getSimMass`` is 1), here the lumped sheet's mass shared evenly, so the
    time scale stays the sheet's. The equilibria do not depend on the masses; the span of
    rates does: the fastest rate is a small triangle's light node's, so equal masses cut the
    steps per slowest time constant (measured: the library's hypar 19,030 -> 9,251, flapping
    bird 201 -> 75, Huffman waterbomb 1,128 -> 1,034)."""
    mass = lumped_mass(model, density)
    return np.full_like(mass, mass.mean()) if model.normalized else mass


def lumped_mass(model: bh.BarHinge, density: float) -> Array:
    """(V,) each node's mass [kg]: a third of every triangle on it (density × thickness ×
    area)."""
    X, T = model.X0, model.tris
    area = 0.5 * np.abs(np.cross(X[T[:, 1]] - X[T[:, 0]], X[T[:, 2]] - X[T[:, 0]])[:, 2])
    mass = np.zeros(len(X))
    np.add.at(mass, T.ravel(), np.repeat(area / 3.0, 3))
    return mass * density * model.thickness


def build_nodes(model: bh.BarHinge, phys: NodePhysics | None = None) -> NodeModel:
    """The node model of ``model`` (see the module docstring)."""
    phys = phys or NodePhysics()
    X = model.X0
    V = len(X)
    mass = node_masses(model, phys.density)
    held = set(model.held.tolist())
    spec = mujoco.MjSpec()
    spec.modelname = "compliant_sheet_nodes"
    spec.compiler.degree = False
    # The nodes' masses are explicit (no geoms): without this to_xml drops them and
    # model.xml would not load ("mass and inertia of moving bodies must be larger than ...").
    spec.compiler.saveinertial = True
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.gravity = [0.0, 0.0, -9.81 if phys.gravity else 0.0]
    for i in range(V):
        # Point masses: the inertia only keeps MuJoCo's body checks quiet (no rotation DOF).
        b = spec.worldbody.add_body(
            name=names.body(f"n{i}"), pos=X[i].tolist(), mass=float(mass[i]),
            inertia=[float(mass[i]) * 1e-8] * 3,
        )  # fmt: skip
        b.add_site(name=f"node{i}")
        if i in held:
            continue
        for k, axis in enumerate(np.eye(3).tolist()):
            b.add_joint(name=f"n{i}_{'xyz'[k]}", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=axis)
    for k, (i, j) in enumerate(model.bars.tolist()):
        # Undamped: with tendon damping (critical per bar) the Huffman waterbomb diverged
        # within 300 steps of its first fold step, and without it it folds to 100 %; the
        # bars' ringing dies in the nodes' and hinges' damping. (MuJoCo's implicit damping
        # keeps only the mass matrix's sparsity, each node's own block: a tendon's coupling
        # of its two nodes stays explicit, so a bar's damping is bounded as its spring is.)
        t = spec.add_tendon(
            name=f"bar{k}", stiffness=float(model.k_bar[k]),
            springlength=[float(model.L0[k])] * 2,
        )  # fmt: skip
        t.wrap_site(f"node{i}")
        t.wrap_site(f"node{j}")
    flex = _flex(spec, model, phys)
    sheet_scene(spec, X, model.thickness)
    with warnings.catch_warnings():
        # MuJoCo warns that the flex has no forces of its own: its bars are the tendons and
        # its hinges are applied by the compiled kernel (the flex only draws and collides).
        warnings.filterwarnings("ignore", "flex 'sheet' is not rigid", UserWarning)
        spec.compile()
        # The MJCF first: MuJoCo writes no texture given as pixels, so model.xml draws the
        # sheet in one colour and the colour map is added to the model in memory only.
        xml = spec.to_xml()
        _strain_texture(spec, flex, len(X))
        m = spec.compile()
    return _finish(model, m, mass, phys, xml)


def _flex(spec: mujoco.MjSpec, model: bh.BarHinge, phys: NodePhysics) -> mujoco.MjsFlex:
    """The sheet's triangles as one 2D flex over the node bodies: drawn, and colliding with
    itself where contact is on."""
    V = len(model.X0)
    f = spec.add_flex()
    f.name = "sheet"
    f.dim = 2
    f.radius = 0.5 * model.thickness
    f.vertbody = [names.body(f"n{i}") for i in range(V)]
    f.vert = [0.0] * (3 * V)  # at each body's origin
    f.elem = model.tris.ravel().tolist()
    f.rgba = [0.92, 0.9, 0.82, 1.0]
    f.contype = 1 if phys.contact else 0
    f.conaffinity = 1 if phys.contact else 0
    f.selfcollide = (
        mujoco.mjtFlexSelf.mjFLEXSELF_AUTO if phys.contact else mujoco.mjtFlexSelf.mjFLEXSELF_NONE
    )
    return f


def _strain_texture(spec: mujoco.MjSpec, flex: mujoco.MjsFlex, V: int) -> None:
    """Draw the flex through a colour-map texture (viridis along u, for
    :meth:`NodeModel.colour_by`): a flex has one colour, but its per-vertex texture
    coordinates can change at run time."""
    tex = spec.add_texture(name=STRAIN_TEXTURE, type=mujoco.mjtTexture.mjTEXTURE_2D,
                           width=256, height=1, nchannel=3)  # fmt: skip
    tex.data = _viridis_texels(256)
    mat = spec.add_material(name=STRAIN_TEXTURE)
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = STRAIN_TEXTURE
    flex.material = STRAIN_TEXTURE
    flex.texcoord = [TEX_LO, 0.5] * V


def _viridis_texels(n: int) -> bytes:
    """n RGB texels of matplotlib's viridis, 0 .. 1 left to right."""
    from matplotlib import colormaps

    rgb = colormaps["viridis"](np.linspace(0.0, 1.0, n))[:, :3]
    return bytes(np.round(rgb * 255).astype(np.uint8).tobytes())


def _finish(
    model: bh.BarHinge, m: mujoco.MjModel, mass: Array, phys: NodePhysics, xml: str
) -> NodeModel:
    """Ids, the step from the fastest rate, the damping from the slowest."""
    V = len(model.X0)
    node_body = np.array([m.body(names.body(f"n{i}")).id for i in range(V)], dtype=np.intp)
    free = np.array([i for i in range(V) if m.body_jntnum[node_body[i]] == 3], dtype=np.intp)
    jnt = m.body_jntadr[node_body[free]][:, None] + np.arange(3)
    dof = m.jnt_dofadr[jnt].astype(np.intp)
    qadr = m.jnt_qposadr[jnt].astype(np.intp)
    fast, slow = rates(model, mass)
    m.opt.timestep = phys.step_safety / fast
    # Contacts as stiff as the step allows (a 20 ms default would let thin layers sink).
    m.flex_solref[:] = [4 * m.opt.timestep, 1.0]
    c = _hinge_damping(model, mass, phys.hinge_damping, m.opt.timestep)
    nm = NodeModel(model, m, node_body, free, dof, qadr, slow, phys, c, xml, flat_rate=slow)
    nm.damp(slow)
    nm.set_percent(0.0)
    return nm


def _hinge_damping(model: bh.BarHinge, mass: Array, ratio: float, dt: float) -> Array:
    """(H,) each hinge's damping on its fold rate [N·m·s/rad]: ``ratio`` of critical for its
    stiffness against its own inertia in its angle, 1 / Σ|∇θ_j|²/m_j (at the flat state).
    It is explicit (applied with the springs) and a node feels the sum of its hinges', so all
    of it is scaled down where needed to keep dt·λ_max(M⁻¹C) ≤ 1 (Gershgorin, as for the
    step): beyond 2 it diverges (measured on the Huffman waterbomb within 40 steps)."""
    X = bh.flat_seed(model)
    G = bh.hinge_gradients(X, model.hinges)  # (H, 4, 3)
    m_theta = 1.0 / np.einsum("hkj,hkj,hk->h", G, G, 1.0 / mass[model.hinges])
    c = 2.0 * ratio * np.sqrt(model.k_hinge * m_theta)
    C = stiffness(dataclasses.replace(model, k_bar=0.0 * model.k_bar, k_hinge=c, k_face=0.0), X)
    bound = float((np.asarray(abs(C).sum(axis=1)).ravel() * np.repeat(1.0 / mass, 3)).max())
    return c * min(1.0, 1.0 / (bound * dt)) if bound > 0 else c


def rates(model: bh.BarHinge, mass: Array) -> tuple[float, float]:
    """(ω_max, ω_s) [rad/s] at the flat state: a Gershgorin bound on the fastest rate of
    M⁻¹K (bars and hinges) and the slowest rate (the smallest eigenvalue of M⁻¹K over the
    free nodes, the hinges' Gauss-Newton stiffness k·∇θ∇θᵀ; floored at 1 % of the softest
    crease's node rate)."""
    K = stiffness(model, bh.flat_seed(model))
    rowsum = np.asarray(abs(K).sum(axis=1)).ravel()
    minv = np.repeat(1.0 / mass, 3)
    fast = math.sqrt(float((rowsum * minv).max()))
    floor = 0.0
    kc = model.k_hinge[model.creases]
    if (kc > 0).any():
        Lh = np.linalg.norm(model.X0[model.hinges[:, 1]] - model.X0[model.hinges[:, 0]], axis=1)
        h = bh._mean_heights(model.X0, model.hinges, Lh)[model.creases]
        floor = 0.01 * math.sqrt(float((kc[kc > 0] / h[kc > 0] ** 2).min() / mass.max()))
    slow = max(_slowest_rate(K, mass, model, floor), floor)
    if not slow > 0:
        raise OrigamiError("the node model's sheet has no stiffness to fold it (every crease U?)")
    return fast, slow


def _slowest_rate(K: sp.spmatrix, mass: Array, model: bh.BarHinge, floor: float) -> float:
    """√(the smallest eigenvalue of M⁻¹K) over the free nodes' DOF [rad/s] (K (3V, 3V), mass
    (V,) [kg]); 0 where it is not positive or the solver fails. ``floor`` [rad/s] sets the
    shift the eigensolver looks near."""
    free = bh.free_coordinates(model)
    Kf = K[free][:, free].tocsc()
    Mf = sp.diags(np.repeat(mass, 3)[free]).tocsc()
    try:
        # A fixed start vector: ARPACK's default is random, and ω_s sets the damping and
        # the settle test, so two builds of one sheet would step differently in the last bit.
        v0 = np.ones(Kf.shape[0])
        lam = spla.eigsh(Kf, k=1, M=Mf, sigma=-(floor**2) - 1e-12, which="LM", v0=v0,
                         return_eigenvectors=False)  # fmt: skip
    except (RuntimeError, spla.ArpackNoConvergence):  # pragma: no cover - a solver failure
        return 0.0
    return math.sqrt(max(float(lam[0]), 0.0))


def stiffness(model: bh.BarHinge, X: Array) -> sp.csr_matrix:
    """(3V, 3V) the bars' stiffness and the hinges' and corner springs' Gauss-Newton
    stiffness (k·∇θ∇θᵀ, k_face·∇α∇αᵀ) at X."""
    d = X[model.bars[:, 1]] - X[model.bars[:, 0]]
    u = d / np.linalg.norm(d, axis=1, keepdims=True)
    Kb = model.k_bar[:, None, None] * u[:, :, None] * u[:, None, :]
    G = bh.hinge_gradients(X, model.hinges).reshape(-1, 12)
    Kh = model.k_hinge[:, None, None] * G[:, :, None] * G[:, None, :]
    parts = [(model.bars, bh.bar_blocks(Kb)), (model.hinges, Kh)]
    if model.k_face:
        parts.append((model.tris, faces.gauss_newton(X, model.tris, model.k_face)))
    return bh.assemble(3 * len(X), parts)


def seed_qpos(nm: NodeModel) -> Array:
    """(nq,) the slide joints at :func:`~origami_sim.kinematics.compliant.flat_seed`'s
    nudged flat state."""
    X = bh.flat_seed(nm.bh)
    q = np.zeros(nm.model.nq)
    q[nm.qadr] = (X - nm.bh.X0)[nm.free]
    return q
