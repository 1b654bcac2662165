"""Panels that bend: the bar-and-hinge model of a crease pattern, and its quasi-static solution.

Most patterns people fold are not rigidly foldable (bases, birds, tessellations): paper folds
them because its facets bend a little and stretch a very little. The bar-and-hinge model
(Schenk & Guest 2011; Filipov et al. 2017, SWOMPS; Liu & Paulino 2017, MERLIN2; Origami
Simulator) captures that with three elements on the triangulated sheet (four in Origami
Simulator's):

* **bars** on every edge of the triangulation: in-plane stretching, energy ½·k_b·(ℓ − ℓ0)²;
* **crease hinges** on the M, V and U creases: energy ½·k_c·(θ − θ_rest)², θ the fold angle
  between the two triangles (FOLD sign: valley > 0), θ_rest = fold percent × target;
  U creases have no stiffness (they turn freely, as in Origami Simulator);
* **facet hinges** on the facet edges (F) and on the diagonals the triangulation adds: the
  panels' bending, energy ½·k_f·θ² (rest 0), much stiffer than a crease;
* with Origami Simulator's settings, **corner springs** on every triangle's three angles,
  energy ½·k_face·(α − α0)² (its face stiffness; :mod:`~origami_sim.kinematics.compliant_faces`):
  its bars are soft, and without them sliver triangles collapse.

Faces are triangulated as Origami Simulator does: a quad along its shorter diagonal, larger
polygons by ear clipping (mapbox-earcut). Cuts (C) are refused: splitting their vertices is
not done here.

**Stiffness from the sheet** (:class:`Compliance`, SI units; after SWOMPS and MERLIN2, which
derive hinge stiffness from plate theory): panel bending rigidity D = E·t³ / (12·(1 − ν²));
a facet hinge of length L between triangles of mean height h̄ over it: k_f = D·L / h̄; a crease
of width W (the band over which it bends), weakened by folding to a fraction f_c of the panel's
rigidity: k_c = f_c·D·L / W; a bar of rest length ℓ0 carrying the membrane stiffness E·t of its
tributary area A (a third of each triangle on it): k_b = E·t·A / ℓ0². The sheet is scaled so
that its larger side is ``side`` metres; no corner springs (the bars carry the membrane).
Origami Simulator's settings (axial 20, crease 0.7, panel 0.7 per unit length, face 0.2; on
a sheet scaled to a bounding radius of 1) map to ``Compliance.origami_simulator()``, which
uses them as they are (k_b = 20/ℓ0, k_c = 0.7·L, k_f = 0.7·L, and every triangle's corners
on springs ½·0.2·(α − α0)², :mod:`~origami_sim.kinematics.compliant_faces`, in its
normalised units).

**Strain** (:func:`vertex_strain`) is Origami Simulator's measure: the mean over a vertex's
bars of |ℓ/ℓ0 − 1|; the model reports its largest and mean over the vertices. Face-angle
strain is Origami Simulator's other measure (its ``calcFaceStrain``): the mean over a
vertex's corners of |α − α0| / α0 (:func:`~origami_sim.kinematics.compliant_faces.
vertex_face_strain`), reported beside it as ``max_face_strain`` / ``mean_face_strain``
(a triangle's bars fix its angles, so it is no independent strain, but it is the one that
shows shear and sliver collapse).

**The quasi-static solver** (:func:`fold_static`) steps the fold percent and finds, at each
step, a minimum of the total energy by Newton's method with a sparse Hessian (analytic for the
bars; for the hinges the Gauss-Newton term k·∇θ∇θᵀ plus k·(θ − θ_rest)·∇²θ, the latter by
central differences of the analytic gradient ∇θ), a Levenberg-Marquardt shift where the
Hessian is not positive definite, and an Armijo line search; the three corners of the held
triangle are fixed. The flat state is a bifurcation point (every crease can leave it up or
down): the first step is taken from a flat sheet perturbed out of plane by a tenth of a degree
in the direction the assignment folds (each crease's wings lifted by the sign of its target),
which selects the assignment's branch, at a small fold percent (:data:`FIRST_PERCENT`);
where the bars are far stiffer than the creases (a sheet's own membrane) it is solved first
with bars a thousand times softer (the nudge stretches bars to second order, which stiff
bars would answer by snapping flat). From there the solver follows the fold through every
multiple of :data:`MAX_PERCENT_STEP` and the percents asked for (those are recorded), each
step's Newton started from the last solution moved along the path's tangent dX/dp
(:func:`tangent`, a predictor-corrector continuation) and halved where it lands more than
:data:`PREDICTOR_TURN` from the prediction. A sheet may have several equilibria at one fold
percent (the Huffman waterbomb has two at 25 %), and a large step can land on another than the
slow fold reaches (from the last solution as it was, Origami Simulator's hypar's 5 % steps
did); followed this way the path does not depend on the percents asked for.
Newton converges to saddles as well as minima, so the path is kept on minima
(:func:`lowest_branch`): the first state is the lowest of the equilibria its softest mode
leads to (the nudge can leave the sheet in the higher of two wells side by side: Origami
Simulator's hypar's two twists at 2.5 %), and a state with a negative eigenvalue is kicked
off its saddle along that mode to the lower side. Where both sides are equally low (a
symmetric fork), another route's sheet on the other side is the path's twin
(:func:`twin_equilibrium`).

Pure NumPy/SciPy (no mujoco): an independent reference for the MuJoCo simulation of the same
energy.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

from origami_sim.angles import angle_diff, max_angle_dist
from origami_sim.errors import OrigamiError
from origami_sim.kinematics import compliant_faces as faces
from origami_sim.patterns import names
from origami_sim.patterns.sheet import Sheet

Array = NDArray[np.float64]
IntArray = NDArray[np.intp]


@dataclass(frozen=True)
class Compliance:
    """The sheet's stiffness, SI units (see the module docstring for the mapping).

    Attributes:
        thickness: panel thickness t [m].
        modulus: Young's modulus E [Pa] (paper and card: 2..6 GPa).
        poisson: Poisson's ratio ν.
        crease_width: W, the width a crease bends over [m].
        crease_factor: f_c, a crease's bending rigidity as a fraction of the panel's.
        side: the sheet's larger side [m].
        normalized: Origami Simulator's axial, crease, panel and face stiffness used as they
            are (the first three per unit length on a sheet of bounding radius 1; face per
            corner), or None for the physical ones.
    """

    thickness: float = 5e-4
    modulus: float = 4e9
    poisson: float = 0.3
    crease_width: float = 1e-3
    crease_factor: float = 1e-3
    side: float = 0.1
    normalized: tuple[float, float, float, float] | None = None

    @classmethod
    def origami_simulator(
        cls, axial: float = 20.0, crease: float = 0.7, panel: float = 0.7, face: float = 0.2
    ) -> Compliance:
        """Origami Simulator's stiffness settings (its defaults), in its normalised units
        (``face`` 0 leaves the triangles' corners free, as the bars alone hold them)."""
        return cls(normalized=(float(axial), float(crease), float(panel), float(face)))

    def __post_init__(self) -> None:
        checks = {
            "thickness": (self.thickness, 1e-6, 0.1, "m"),
            "modulus": (self.modulus, 1e3, 1e13, "Pa"),
            "poisson": (self.poisson, 0.0, 0.49, ""),
            "crease_width": (self.crease_width, 1e-6, 1.0, "m"),
            "crease_factor": (self.crease_factor, 1e-9, 1e3, ""),
            "side": (self.side, 1e-3, 100.0, "m"),
        }
        for name, (v, lo, hi, unit) in checks.items():
            if not (isinstance(v, int | float) and math.isfinite(v) and lo <= v <= hi):
                raise OrigamiError(f"{name} must be in {lo:g}..{hi:g} {unit}, got {v!r}")
        if self.normalized is not None and not (
            all(math.isfinite(k) and k > 0 for k in self.normalized[:3])
            and math.isfinite(self.normalized[3]) and self.normalized[3] >= 0
        ):  # fmt: skip
            raise OrigamiError(
                f"stiffness settings must be positive (face: positive or 0), got {self.normalized}"
            )

    @property
    def bending_rigidity(self) -> float:
        """D = E·t³ / (12 (1 − ν²)) [N·m]."""
        return self.modulus * self.thickness**3 / (12.0 * (1.0 - self.poisson**2))


def named_compliance(
    stiffness: str, thickness: float, side: float, what: str = "stiffness"
) -> Compliance:
    """The :class:`Compliance` a stiffness name gives (``names.STIFFNESS``), for a sheet of
    this thickness and side [m]; for any other name an OrigamiError naming ``what`` (the
    option as its caller spells it) and the choices."""
    if stiffness not in names.STIFFNESS:
        raise OrigamiError(f"{what} must be one of {', '.join(names.STIFFNESS)}, got {stiffness!r}")
    if stiffness == "origami-simulator":
        return Compliance.origami_simulator()
    return Compliance(thickness=thickness, side=side)


@dataclass(frozen=True, eq=False)
class BarHinge:
    """A crease pattern's bar-and-hinge model.

    Attributes:
        sheet: the crease pattern.
        X0: (V, 3) flat node positions, z = 0 [m] (normalised units with Origami Simulator's
            settings).
        tris: (T, 3) triangles, counter-clockwise.
        bars: (B, 2) node pairs; L0: (B,) rest lengths; k_bar: (B,) stiffness [N/m].
        hinges: (H, 4) nodes (a, b, c, d): axis a -> b, c on its left (triangle a, b, c),
            d on its right (triangle b, a, d).
        k_hinge: (H,) stiffness [N·m/rad]; target: (H,) rest angle at fold percent 1 [rad].
        edge: (H,) the sheet edge of each hinge (-1: a diagonal the triangulation added).
        facet: (H,) whether the hinge is a facet hinge (F edges and diagonals).
        creases: (C,) hinge of each of the sheet's creases (M, V, U), in ``sheet.creases``
            order.
        held: (3,) nodes held fixed (a triangle of the held face).
        tri_of_face: (T,) the sheet face of each triangle.
        thickness: the sheet's thickness [m] (Compliance.thickness; 1e-3 in Origami
            Simulator's normalised units).
        normalized: whether the stiffness is Origami Simulator's normalised settings
            (``Compliance.origami_simulator``), not the sheet's physical one.
        k_face: the triangles' corner-angle stiffness [J/rad²]
            (:mod:`~origami_sim.kinematics.compliant_faces`; 0: none); alpha0: (T, 3) their
            flat corner angles [rad].
    """

    sheet: Sheet
    X0: Array
    tris: IntArray
    bars: IntArray
    L0: Array
    k_bar: Array
    hinges: IntArray
    k_hinge: Array
    target: Array
    edge: IntArray
    facet: NDArray[np.bool_]
    creases: IntArray
    held: IntArray
    tri_of_face: IntArray
    thickness: float = 5e-4
    _adjacent: list[IntArray] = field(default_factory=list, repr=False)
    normalized: bool = False
    k_face: float = 0.0
    alpha0: Array = field(default_factory=lambda: np.zeros((0, 3)), repr=False)

    @property
    def n_dof(self) -> int:
        return 3 * len(self.X0)

    def rest(self, percent: float | Array) -> Array:
        """(H,) rest angles [rad] at fold ``percent`` (a number, or (C,) per crease)."""
        out = np.zeros(len(self.hinges))
        p = np.broadcast_to(np.asarray(percent, dtype=float), (len(self.creases),))
        out[self.creases] = p * self.target[self.creases]
        return out


def inextensible(model: BarHinge, factor: float = 1e3) -> BarHinge:
    """``model`` with bars ``factor`` times stiffer: panels that do not stretch, which is what
    MuJoCo's rigid triangles are (:mod:`origami_sim.sim.compliant`), so the reference its
    settled states are checked against. (With the sheet's own membrane stiffness, a non-rigid
    pattern strains 1e-4 where MuJoCo's loops open 2e-6, and the two differ by ~0.5°.)"""
    return dataclasses.replace(model, k_bar=model.k_bar * factor)


# -- building the model ----------------------------------------------------------------------


def triangulate(sheet: Sheet) -> tuple[IntArray, IntArray]:
    """(T, 3) counter-clockwise triangles of the sheet's faces and (T,) each one's face: a
    triangle as it is, a quad along its shorter diagonal, larger polygons by mapbox-earcut."""
    import mapbox_earcut as earcut

    P = sheet.vertices
    tris: list[tuple[int, int, int]] = []
    owner: list[int] = []
    for f, cyc in enumerate(sheet.faces):
        c = list(cyc)
        if len(c) == 3:
            new = [tuple(c)]
        elif len(c) == 4 and _convex(P[c]):
            d02 = float(np.linalg.norm(P[c[0]] - P[c[2]]))
            d13 = float(np.linalg.norm(P[c[1]] - P[c[3]]))
            new = (
                [(c[0], c[1], c[2]), (c[0], c[2], c[3])]
                if d02 <= d13
                else [(c[1], c[2], c[3]), (c[1], c[3], c[0])]
            )
        else:
            idx = earcut.triangulate_float64(P[c], np.array([len(c)], dtype=np.uint32))
            new = [(c[i], c[j], c[k]) for i, j, k in idx.reshape(-1, 3).tolist()]
        for t in new:
            a, b, cc = t
            area = _cross2(P[b] - P[a], P[cc] - P[a])
            tris.append((a, b, cc) if area > 0 else (a, cc, b))
            owner.append(f)
    return np.array(tris, dtype=np.intp), np.array(owner, dtype=np.intp)


def _cross2(u: Array, v: Array) -> float:
    return float(u[0] * v[1] - u[1] * v[0])


def _convex(Q: Array) -> bool:
    k = len(Q)
    s = [_cross2(Q[(i + 1) % k] - Q[i], Q[(i + 2) % k] - Q[(i + 1) % k]) for i in range(k)]
    return all(x > 0 for x in s) or all(x < 0 for x in s)


def bar_and_hinge(sheet: Sheet, compliance: Compliance | None = None) -> BarHinge:
    """The bar-and-hinge model of ``sheet`` (see the module docstring)."""
    comp = compliance or Compliance()
    if "C" in sheet.assignment:
        raise OrigamiError(
            f"the compliant model does not take cuts (C edges: {sheet.assignment.count('C')})"
        )
    P = np.asarray(sheet.vertices, dtype=float)
    if comp.normalized is None:
        scale = comp.side / float(np.ptp(P, axis=0).max())
    else:  # Origami Simulator: centred, bounding radius 1
        scale = 1.0 / float(np.linalg.norm(P - P.mean(axis=0), axis=1).max())
    P = (P - P.mean(axis=0)) * scale
    X0 = np.column_stack([P, np.zeros(len(P))])
    tris, owner = triangulate(sheet)
    edge_of = {(min(a, b), max(a, b)): e for e, (a, b) in enumerate(sheet.edges.tolist())}
    sides: dict[tuple[int, int], list[tuple[int, int]]] = {}  # (min, max) -> [(tri, third)]
    for t, (a, b, c) in enumerate(tris.tolist()):
        for u, v, w in ((a, b, c), (b, c, a), (c, a, b)):
            sides.setdefault((min(u, v), max(u, v)), []).append((t, w))
    bars = np.array(sorted(sides), dtype=np.intp)
    L0 = np.linalg.norm(X0[bars[:, 1]] - X0[bars[:, 0]], axis=1)
    tri_area = 0.5 * np.abs(
        np.cross(X0[tris[:, 1]] - X0[tris[:, 0]], X0[tris[:, 2]] - X0[tris[:, 0]])[:, 2]
    )
    hinges, edge, facet = _hinges(tris, sides, edge_of, sheet)
    H = np.array(hinges, dtype=np.intp).reshape(-1, 4)
    edge_arr = np.array(edge, dtype=np.intp)
    facet_arr = np.array(facet, dtype=bool)
    L = np.linalg.norm(X0[H[:, 1]] - X0[H[:, 0]], axis=1)
    tributary = np.array(
        [sum(tri_area[t] for t, _ in sides[tuple(b)]) / 3.0 for b in bars.tolist()]
    )
    kinds = np.array([sheet.assignment[e] if e >= 0 else "F" for e in edge_arr.tolist()])
    if comp.normalized is None:
        D = comp.bending_rigidity
        hbar = _mean_heights(X0, H, L)
        k_hinge = np.where(facet_arr, D * L / hbar, comp.crease_factor * D * L / comp.crease_width)
        k_bar = comp.modulus * comp.thickness * tributary / L0**2
        k_face = 0.0
    else:
        axial, crease, panel, k_face = comp.normalized
        k_hinge = np.where(facet_arr, panel * L, crease * L)
        k_bar = axial / L0
    k_hinge = np.where(kinds == "U", 0.0, k_hinge)
    target = np.zeros(len(H))
    crease_edges = sheet.creases
    hinge_of_edge = {int(e): h for h, e in enumerate(edge_arr.tolist()) if e >= 0}
    creases = np.array([hinge_of_edge[int(e)] for e in crease_edges], dtype=np.intp)
    t_deg = np.asarray(sheet.fold_angle, dtype=float)[crease_edges]
    mv = np.array([{"M": -1.0, "V": 1.0}.get(sheet.assignment[int(e)], 0.0) for e in crease_edges])
    # Without a target in the file, an M or V crease folds flat (±180°), as Origami Simulator.
    target[creases] = np.radians(np.where(np.isfinite(t_deg), t_deg, 180.0 * mv))
    held = tris[_held_triangle(sheet, tris, owner, X0)]
    adjacent = _vertex_bars(len(X0), bars)
    return BarHinge(
        sheet, X0, tris, bars, L0, k_bar, H, k_hinge, target, edge_arr, facet_arr, creases,
        held, owner, comp.thickness if comp.normalized is None else 1e-3, adjacent,
        normalized=comp.normalized is not None,
        k_face=k_face,
        alpha0=faces.corner_angles(X0, tris),
    )  # fmt: skip


def _hinges(
    tris: IntArray,
    sides: dict[tuple[int, int], list[tuple[int, int]]],
    edge_of: dict[tuple[int, int], int],
    sheet: Sheet,
) -> tuple[list[tuple[int, int, int, int]], list[int], list[bool]]:
    """Every interior side of the triangulation as a hinge (a, b, c, d), its sheet edge and
    whether it is a facet hinge."""
    hinges, edge, facet = [], [], []
    for key, owners in sorted(sides.items()):
        if len(owners) != 2:
            continue
        (t1, w1), (t2, w2) = owners
        a, b = key
        # a -> b runs counter-clockwise in the triangle on its left.
        tri = tris[t1].tolist()
        i = tri.index(a)
        if tri[(i + 1) % 3] != b:
            (t1, w1), (t2, w2) = (t2, w2), (t1, w1)
        hinges.append((a, b, w1, w2))
        e = edge_of.get(key, -1)
        edge.append(e)
        facet.append(e < 0 or sheet.assignment[e] == "F")
    return hinges, edge, facet


def _mean_heights(X: Array, H: IntArray, L: Array) -> Array:
    """(H,) mean height of a hinge's two triangles over its axis."""
    a, b, c, d = (X[H[:, k]] for k in range(4))
    h1 = np.linalg.norm(np.cross(b - a, c - a), axis=1) / L
    h2 = np.linalg.norm(np.cross(b - a, d - a), axis=1) / L
    return 0.5 * (h1 + h2)


def _held_triangle(sheet: Sheet, tris: IntArray, owner: IntArray, X0: Array) -> int:
    """The triangle held still: of the sheet's held face if it names one, else the one whose
    centroid is nearest the sheet's centre."""
    centroid = X0[tris].mean(axis=1)
    cand = np.arange(len(tris))
    if sheet.held_face is not None:
        cand = np.nonzero(owner == sheet.held_face)[0]
    d = np.linalg.norm(centroid[cand, :2] - X0[:, :2].mean(axis=0), axis=1)
    return int(cand[int(np.argmin(d))])


def _vertex_bars(n: int, bars: IntArray) -> list[IntArray]:
    at: list[list[int]] = [[] for _ in range(n)]
    for k, (a, b) in enumerate(bars.tolist()):
        at[a].append(k)
        at[b].append(k)
    return [np.array(x, dtype=np.intp) for x in at]


# -- geometry of the elements ----------------------------------------------------------------


def hinge_angles(X: Array, hinges: IntArray) -> Array:
    """(H,) fold angles [rad] of hinges (a, b, c, d) at node positions X (V, 3): the angle
    from the left triangle's normal to the right one's about a -> b, FOLD sign (valley > 0),
    the convention of :func:`origami_sim.kinematics.rigid.fold_angles_from_positions`."""
    a, b, c, d = (X[hinges[:, k]] for k in range(4))
    e = b - a
    n1 = np.cross(e, c - a)
    n2 = np.cross(a - b, d - b)
    sin = np.einsum("ij,ij->i", np.cross(n2, n1), e) / np.linalg.norm(e, axis=1)
    cos = np.einsum("ij,ij->i", n1, n2)
    return np.asarray(np.arctan2(sin, cos))


def hinge_gradients(X: Array, hinges: IntArray) -> Array:
    """(H, 4, 3) ∂θ/∂x of each hinge's nodes (a, b, c, d) [rad/m] (the classic dihedral
    gradient: wings along their face normals, the axis ends by the lever rule)."""
    a, b, c, d = (X[hinges[:, k]] for k in range(4))
    e = b - a
    le = np.linalg.norm(e, axis=1)[:, None]
    n1 = np.cross(e, c - a)
    n2 = np.cross(a - b, d - b)
    u1 = n1 / np.einsum("ij,ij->i", n1, n1)[:, None]
    u2 = n2 / np.einsum("ij,ij->i", n2, n2)[:, None]
    gc = le * u1
    gd = le * u2
    dot = lambda p, q: np.einsum("ij,ij->i", p, q)[:, None] / le  # noqa: E731
    ga = dot(c - b, e) * u1 + dot(d - b, e) * u2
    gb = -(dot(c - a, e) * u1 + dot(d - a, e) * u2)
    return np.stack([ga, gb, gc, gd], axis=1)


def vertex_face_strain(model: BarHinge, X: Array) -> Array:
    """(V,) Origami Simulator's face strain at each vertex: the mean |α − α0| / α0 of its
    corners (:func:`~origami_sim.kinematics.compliant_faces.vertex_face_strain`)."""
    return faces.vertex_face_strain(X, model.tris, model.alpha0, len(X))


def vertex_strain(model: BarHinge, X: Array) -> Array:
    """(V,) Origami Simulator's strain at each vertex: the mean |ℓ/ℓ0 − 1| of its bars."""
    L = np.linalg.norm(X[model.bars[:, 1]] - X[model.bars[:, 0]], axis=1)
    eps = np.abs(L / model.L0 - 1.0)
    return np.array([eps[k].mean() if len(k) else 0.0 for k in model._adjacent])


# -- energy ----------------------------------------------------------------------------------


def energy(model: BarHinge, X: Array, rest: Array) -> float:
    """Total elastic energy [J] at node positions X (V, 3) with hinge rest angles (H,)."""
    L = np.linalg.norm(X[model.bars[:, 1]] - X[model.bars[:, 0]], axis=1)
    dth = angle_diff(hinge_angles(X, model.hinges), rest)
    return float(
        0.5 * (model.k_bar @ (L - model.L0) ** 2) + 0.5 * (model.k_hinge @ dth**2)
        + faces.face_energy(X, model.tris, model.alpha0, model.k_face)
    )  # fmt: skip


def gradient(model: BarHinge, X: Array, rest: Array) -> Array:
    """(V, 3) ∂energy/∂X [N]."""
    g = np.zeros_like(X)
    d = X[model.bars[:, 1]] - X[model.bars[:, 0]]
    L = np.linalg.norm(d, axis=1)
    f = (model.k_bar * (L - model.L0) / L)[:, None] * d
    np.add.at(g, model.bars[:, 1], f)
    np.add.at(g, model.bars[:, 0], -f)
    dth = angle_diff(hinge_angles(X, model.hinges), rest)
    gh = (model.k_hinge * dth)[:, None, None] * hinge_gradients(X, model.hinges)
    np.add.at(g, model.hinges.reshape(-1), gh.reshape(-1, 3))
    faces.face_gradient(X, model.tris, model.alpha0, model.k_face, g)
    return g


def hessian(model: BarHinge, X: Array, rest: Array, h: float | None = None) -> sp.csr_matrix:
    """(3V, 3V) ∂²energy/∂X² (sparse): bars analytic, hinges k·∇θ∇θᵀ + k·(θ − θ_rest)·∇²θ
    with ∇²θ by central differences of the analytic gradient (step ``h`` [m], default 1e-6
    of the sheet's size), the corner springs the same way
    (:func:`~origami_sim.kinematics.compliant_faces.face_hessian`)."""
    step = h if h is not None else 1e-6 * float(np.ptp(model.X0, axis=0).max())
    # Bars: k (u uᵀ + (1 - L0/L)(I - u uᵀ)) on (b, b), -that on (a, b).
    d = X[model.bars[:, 1]] - X[model.bars[:, 0]]
    L = np.linalg.norm(d, axis=1)
    u = d / L[:, None]
    uu = u[:, :, None] * u[:, None, :]
    K = model.k_bar[:, None, None] * (uu + (1.0 - model.L0 / L)[:, None, None] * (np.eye(3) - uu))
    # Hinges.
    G = hinge_gradients(X, model.hinges).reshape(-1, 12)
    dth = angle_diff(hinge_angles(X, model.hinges), rest)
    Hh = model.k_hinge[:, None, None] * G[:, :, None] * G[:, None, :]
    D2 = np.zeros_like(Hh)
    for k in range(12):
        node, comp = divmod(k, 3)
        # Each hinge's node moved on its own: hinges share nodes, so perturb per hinge.
        plus = _local_grad(X, model.hinges, node, comp, step)
        minus = _local_grad(X, model.hinges, node, comp, -step)
        D2[:, :, k] = (plus - minus) / (2 * step)
    D2 = 0.5 * (D2 + D2.transpose(0, 2, 1))
    Hh += (model.k_hinge * dth)[:, None, None] * D2
    parts = [(model.bars, bar_blocks(K)), (model.hinges, Hh)]
    if model.k_face:
        parts.append(
            (model.tris, faces.face_hessian(X, model.tris, model.alpha0, model.k_face, step))
        )
    return assemble(model.n_dof, parts)


def _local_grad(X: Array, hinges: IntArray, node: int, comp: int, step: float) -> Array:
    """(H, 12) each hinge's gradient with its own node ``node`` moved by ``step`` along
    ``comp`` (the hinges computed on private copies of their four nodes)."""
    Y = X[hinges].copy()  # (H, 4, 3)
    Y[:, node, comp] += step
    local = np.arange(4 * len(hinges)).reshape(-1, 4)
    return hinge_gradients(Y.reshape(-1, 3), local).reshape(-1, 12)


def assemble(n_dof: int, parts: list[tuple[IntArray, Array]]) -> sp.csr_matrix:
    """(n_dof, n_dof) the sparse sum of element matrices: each part is (nodes (m, k), K (m,
    3k, 3k)), element e's matrix on its k nodes' coordinates (node-major, x y z)."""
    rows, cols, vals = [], [], []
    for nodes, K in parts:
        m, k = nodes.shape
        idx = (3 * nodes[:, :, None] + np.arange(3)).reshape(m, 3 * k)
        rows.append(np.broadcast_to(idx[:, :, None], K.shape).ravel())
        cols.append(np.broadcast_to(idx[:, None, :], K.shape).ravel())
        vals.append(K.ravel())
    return sp.csr_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n_dof, n_dof)
    )


def bar_blocks(K: Array) -> Array:
    """(B, 6, 6) a bar's element matrix on its two nodes from its (B, 3, 3) block K:
    [[K, -K], [-K, K]]."""
    s = np.array([[1.0, -1.0], [-1.0, 1.0]])
    return (s[None, :, None, :, None] * K[:, None, :, None, :]).reshape(-1, 6, 6)


# -- the quasi-static solution ---------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class StaticPath:
    """Equilibria of the bar-and-hinge model along the fold percent.

    Attributes:
        percent: (k,) fold percents solved.
        X: (k, V, 3) node positions [m].
        fold: (k, C) fold angles of the sheet's creases [rad] (``sheet.creases`` order).
        facet_fold: (k,) the largest |fold angle| of a facet hinge [rad] (how far panels bend).
        strain_max, strain_mean: (k,) largest and mean vertex strain (:func:`vertex_strain`).
        face_strain_max, face_strain_mean: (k,) largest and mean vertex face strain
            (:func:`~origami_sim.kinematics.compliant_faces.vertex_face_strain`).
        energy: (k,) total energy [J]; iterations: (k,) Newton iterations;
        residual: (k,) largest |∂energy/∂x| over the free nodes [N] at the solution.
    """

    percent: Array
    X: Array
    fold: Array
    facet_fold: Array
    strain_max: Array
    strain_mean: Array
    face_strain_max: Array
    face_strain_mean: Array
    energy: Array
    iterations: NDArray[np.int_]
    residual: Array


def flat_seed(model: BarHinge, tilt: float = math.radians(0.1)) -> Array:
    """The flat sheet nudged onto its assignment's branch: every crease's wing nodes lifted by
    sin(tilt) × their distance from the crease, up for a valley, down for a mountain."""
    X = model.X0.copy()
    H = model.hinges[model.creases]
    s = np.sign(model.target[model.creases])
    dz = np.zeros(len(X))
    for (a, b, c, d), sg in zip(H.tolist(), s.tolist(), strict=True):
        e = X[b, :2] - X[a, :2]
        for w in (c, d):
            r = abs(_cross2(e, X[w, :2] - X[a, :2])) / float(np.linalg.norm(e))
            dz[w] += sg * math.sin(tilt) * r
    X[:, 2] = dz
    X[model.held] = model.X0[model.held]
    return X


def solve(
    model: BarHinge, rest: Array, X: Array, tol: float = 1e-7, max_iter: int = 200
) -> tuple[Array, int, float]:
    """A minimum of the energy near X (V, 3) with the held nodes fixed: positions, Newton
    iterations, the final largest |gradient| [N]. Converged when that is below ``tol`` × the
    largest hinge moment scale (k_hinge·1 rad / hinge length).

    A full Newton step through stiff bars overshoots: it moves nodes along the tangents of
    their rotations and stretches the bars to second order, so the energy rises, and the next
    step pulls them back (then convergence is quadratic). Backtracking on the energy alone
    would crawl there, so a step that raises the energy is kept on watch (Chamberlain's
    watchdog): it stands if the step after it ends below where it started, else the solver
    goes back and backtracks."""
    free = free_coordinates(model)
    Lh = np.linalg.norm(model.X0[model.hinges[:, 1]] - model.X0[model.hinges[:, 0]], axis=1)
    scale = float(np.max(model.k_hinge / Lh, initial=0.0)) or float(model.k_bar.max())
    x = X.reshape(-1).copy()
    e0 = energy(model, x.reshape(-1, 3), rest)
    g = gradient(model, x.reshape(-1, 3), rest).reshape(-1)[free]
    state = _Newton(model, rest, free)
    it = 0
    while it < max_iter:
        gmax = float(np.abs(g).max(initial=0.0))
        if gmax <= tol * scale:
            return x.reshape(-1, 3), it, gmax
        dx = state.direction(x, g)
        it += 1
        x1 = x.copy()
        x1[free] += dx
        e1 = energy(model, x1.reshape(-1, 3), rest)
        # Below |dx·g| ~ 1e-13·E the energy cannot tell the step (its rounding): take it.
        floor = abs(float(dx @ g)) < 1e-13 * max(abs(e0), 1e-300)
        if floor or e1 <= e0 + 1e-4 * float(dx @ g):
            x, e0, g = x1, e1, gradient(model, x1.reshape(-1, 3), rest).reshape(-1)[free]
            continue
        # On watch: one more full step from x1.
        g1 = gradient(model, x1.reshape(-1, 3), rest).reshape(-1)[free]
        dx2 = state.direction(x1, g1)
        x2 = x1.copy()
        x2[free] += dx2
        e2 = energy(model, x2.reshape(-1, 3), rest)
        it += 1
        if e2 < e0:
            x, e0, g = x2, e2, gradient(model, x2.reshape(-1, 3), rest).reshape(-1)[free]
            continue
        x, e0, g = state.backtrack(x, e0, g, dx, gmax)
    gmax = float(np.abs(g).max(initial=0.0))
    if gmax > tol * scale:
        raise OrigamiError(
            f"the quasi-static solver did not converge in {max_iter} steps "
            f"(|gradient| {gmax:.3g} N, tolerance {tol * scale:.3g} N)"
        )
    return x.reshape(-1, 3), it, gmax


def free_coordinates(model: BarHinge) -> NDArray[np.bool_]:
    """(3V,) the coordinates the solver moves: all but the held triangle's corners' (the
    node model's free DOF too)."""
    free = np.ones(model.n_dof, dtype=bool)
    free[(3 * model.held[:, None] + np.arange(3)).ravel()] = False
    return free


#: Up to this many free coordinates the softest mode comes from a dense eigensolver (exact:
#: Origami Simulator's Huffman waterbomb has 1,311); above, from ARPACK's shift-invert about
#: 0 (the eigenvalues nearest it: a saddle just past a loss of stability is among them).
DENSE_MODES = 3000
#: How far the branch search kicks a state along its softest mode (:func:`lowest_branch`):
#: its largest node displacement, as fractions of the sheet's size. At the flat state's
#: bifurcation, MODE_KICKS, measured on Origami Simulator's hypar at 2.5 %: 0.05 and 0.1 both
#: reach the other twist (8.3° away, the one MuJoCo settles on, 4.6e-4 of the energy lower),
#: 0.01 does not, 0.02 only one way; one kick each way, as each is a Newton solve from far (a
#: 20x20 Miura-ori's first two 5 % steps, 800 triangles: 0.50 s without the search, 0.93 s
#: with one kick each way, 1.20 s with two).
#: Off a saddle, SADDLE_KICKS: the hypar's at 20 % (eigenvalue
#: -3.3 N/m, a mode that stretches bars) falls off it from 0.001 and 0.01, and from 0.05 the
#: kicked sheet is too far stretched for Newton (energy 1,000x).
MODE_KICKS = (0.05,)
SADDLE_KICKS = (1e-3, 1e-2)
#: A kicked state replaces the one it came from only below this fraction of its energy less:
#: rounding does not switch branches (the hypar's twists differ by 4.6e-4 of it).
BRANCH_GAIN = 1e-7


def _free_hessian(model: BarHinge, X: Array, rest: Array) -> sp.csc_matrix:
    """The energy's Hessian on the free coordinates at ``X``, symmetrised (its hinge part is
    central differences: asymmetric to rounding)."""
    free = free_coordinates(model)
    H = hessian(model, X, rest)[free][:, free]
    return sp.csc_matrix(0.5 * (H + H.T))


def negative_eigenvalues(model: BarHinge, X: Array, rest: Array) -> int:
    """How many negative eigenvalues the free Hessian at ``X`` has (0: a minimum), from the
    pivots of its LDLᵀ factors (Sylvester's law of inertia: SuperLU in symmetric mode, the
    diagonal as pivots): milliseconds where an eigensolver takes a second (Origami
    Simulator's Huffman waterbomb, 1,311 coordinates: 9 ms), the same count as a dense one on
    the hypar's and the waterbomb's saddles. A singular Hessian (an exactly zero pivot) is
    asked of the eigensolver instead."""
    return _negative_count(_free_hessian(model, X, rest))


def symmetric_lu(H: sp.csc_matrix, pivot: float = 0.1) -> spla.SuperLU:
    """SuperLU's factor of a symmetric matrix in its symmetric mode: the minimum-degree
    ordering of H + Hᵀ and pivots taken on the diagonal where they are at least ``pivot`` of
    their column's largest (0: always, which keeps the factor an LDLᵀ). Measured on a Miura-ori's
    Hessians against ``spsolve``'s default (COLAMD, partial pivoting): 70 -> 22 ms at 2,450
    triangles, 426 -> 203 ms at 10,082, the same solution to 2e-10. Raises RuntimeError where
    H is exactly singular."""
    return spla.splu(
        H, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=pivot, options={"SymmetricMode": True}
    )


def _negative_count(H: sp.csc_matrix) -> int:
    """:func:`negative_eigenvalues` of a free Hessian H already built."""
    try:
        lu = symmetric_lu(H, pivot=0.0)
    except RuntimeError:
        return int(_lowest(H, 6)[0] < 0)
    return int((lu.U.diagonal() < 0).sum())


def _lowest(H: sp.csc_matrix, k: int) -> tuple[float, Array]:
    """The lowest eigenpair of ``H``: dense up to DENSE_MODES, else the lowest of the ``k``
    nearest 0 (ARPACK's shift-invert, just below 0 so that a singular H factors)."""
    if H.shape[0] <= DENSE_MODES:
        w, V = sla.eigh(H.toarray(), subset_by_index=[0, 0])
        return float(w[0]), V[:, 0]
    w, V = spla.eigsh(H, k=min(k, H.shape[0] - 1), sigma=-1e-9, which="LM")
    i = int(np.argmin(w))
    return float(w[i]), V[:, i]


def softest_mode(model: BarHinge, X: Array, rest: Array) -> tuple[float, Array]:
    """The lowest eigenvalue of the energy's Hessian on the free coordinates at ``X`` (V, 3)
    [N/m] and its mode (V, 3), scaled to a largest node displacement of 1 (the held
    triangle's corners 0). A negative eigenvalue: ``X`` is a saddle, not a minimum. Above
    :data:`DENSE_MODES` coordinates, the lowest of the eigenvalues nearest 0 (as many as
    :func:`negative_eigenvalues` counts below 0, and six more)."""
    return _softest(model, _free_hessian(model, X, rest))


def _softest(model: BarHinge, H: sp.csc_matrix, negative: int | None = None) -> tuple[float, Array]:
    """:func:`softest_mode` of a free Hessian H already built (``negative``: its count of
    negative eigenvalues, where known)."""
    if H.shape[0] > DENSE_MODES:
        lam, vec = _lowest(H, (_negative_count(H) if negative is None else negative) + 6)
    else:
        lam, vec = _lowest(H, 1)
    flat = np.zeros(model.n_dof)
    flat[free_coordinates(model)] = vec
    mode = flat.reshape(-1, 3)
    return lam, mode / float(np.linalg.norm(mode, axis=1).max())


def lowest_branch(
    model: BarHinge,
    X: Array,
    rest: Array,
    tol: float = 1e-7,
    saddles_only: bool = False,
    H: sp.csc_matrix | None = None,
) -> tuple[Array, int, float, float | None]:
    """``X`` (an equilibrium) or the lowest in energy of the equilibria its softest mode
    leads to: X kicked both ways along it by each of :data:`MODE_KICKS` and solved again
    (positions, Newton iterations of the kicks, the mode's eigenvalue at X [N/m]; 0 for a
    minimum left alone with ``saddles_only``). Where a
    sheet has equilibria of the same assignment side by side (the hypar's two twists, the two
    wells of its softest mode), this picks the lower; at a saddle (a negative eigenvalue) the
    kick leaves it, as a real sheet falls off it. A kick whose solve fails is dropped. With
    ``saddles_only`` a minimum (no negative eigenvalue) is kept as it is, unkicked. A saddle
    is kicked by :data:`SADDLE_KICKS`, a minimum by :data:`MODE_KICKS`. The last
    item: the residual of the kicked solve kept [N], None where X stands. ``H``: the free
    Hessian at X (:func:`_free_hessian`), where the caller has it."""
    H = _free_hessian(model, X, rest) if H is None else H  # once: the count, the mode
    negative = _negative_count(H) if saddles_only else None
    if negative == 0:
        return X, 0, 0.0, None  # a minimum: no eigensolver needed
    lam, mode = _softest(model, H, negative)
    if saddles_only and lam >= 0:
        return X, 0, lam, None
    size = float(np.ptp(model.X0, axis=0).max())
    best, e_best, its, res_best = X, energy(model, X, rest), 0, None
    for kick in SADDLE_KICKS if lam < 0 else MODE_KICKS:
        for sign in (1.0, -1.0):
            try:
                Y, it, res = solve(model, rest, X + sign * kick * size * mode, tol)
            except OrigamiError:
                continue
            its += it
            e = energy(model, Y, rest)
            if e < e_best - BRANCH_GAIN * abs(e_best):
                best, e_best, res_best = Y, e, res
    return best, its, lam, res_best


def twin_equilibrium(
    model: BarHinge, X: Array, X_path: Array, rest: Array, tol: float = 1e-7
) -> Array | None:
    """The equilibrium of the energy at ``X`` (V, 3; another route's settled sheet, MuJoCo's)
    where it is as good a state as the path's own ``X_path`` at the same rest angles: Newton
    from X converges, to a minimum (no negative eigenvalue), no higher in energy than
    X_path's by more than :data:`BRANCH_GAIN`. None where it is not (no convergence, a
    saddle, a higher state). Where the path forks into states of equal energy (a symmetric
    pitchfork: Origami Simulator's hypar at 20 %, the two sides 2e-9 of the energy apart),
    which side a sheet takes is decided by what no model holds (rounding, imperfections):
    either side is the reference's state there, and a route on the other is checked against
    that one."""
    try:
        Y, _, _ = solve(model, rest, X, tol)
    except OrigamiError:
        return None
    if negative_eigenvalues(model, Y, rest) > 0:
        return None
    e_path = energy(model, X_path, rest)
    return Y if energy(model, Y, rest) <= e_path + BRANCH_GAIN * abs(e_path) else None


class _Newton:
    """Newton directions on the free coordinates, shifted (Levenberg-Marquardt) where the
    Hessian is not positive definite; and the backtracking fallback."""

    def __init__(self, model: BarHinge, rest: Array, free: NDArray[np.bool_]) -> None:
        self.model, self.rest, self.free = model, rest, free

    def direction(self, x: Array, g: Array) -> Array:
        Hf = hessian(self.model, x.reshape(-1, 3), self.rest)[self.free][:, self.free].tocsc()
        diag = np.abs(Hf.diagonal()) + 1e-300
        lam = 0.0
        for _ in range(40):
            A = Hf + sp.diags(lam * diag) if lam > 0 else Hf
            try:
                dx = symmetric_lu(A.tocsc()).solve(-g)
            except RuntimeError:  # exactly singular: shift it
                dx = np.full_like(g, np.nan)
            if np.isfinite(dx).all() and float(dx @ g) < 0:
                return np.asarray(dx)
            lam = max(10 * lam, 1e-8)
        return -g / diag  # pragma: no cover - a diagonal step always descends

    def backtrack(
        self, x: Array, e0: float, g: Array, dx: Array, gmax: float
    ) -> tuple[Array, float, Array]:
        alpha = 0.5
        while alpha > 1e-10:
            xt = x.copy()
            xt[self.free] += alpha * dx
            et = energy(self.model, xt.reshape(-1, 3), self.rest)
            if et <= e0 + 1e-4 * alpha * float(dx @ g):
                gt = gradient(self.model, xt.reshape(-1, 3), self.rest).reshape(-1)[self.free]
                return xt, et, gt
            alpha *= 0.5
        raise OrigamiError(f"the quasi-static solver stalled (|gradient| {gmax:.3g} N)")


#: A fold-percent step whose Newton solve does not converge is halved, at most this many times
#: (1/64 of it), from the last converged state: where the equilibrium path turns steeply (the
#: library's hypar at fold percent 0.1) a full step starts Newton too far from it.
SUBSTEP_DEPTH = 6

#: The largest fold percent of the first state [0..1], solved from the nudged flat sheet;
#: larger first percents are followed to from there. Small, so that the soft-bar solve
#: converges (Origami Simulator's Huffman waterbomb at 25 %: two solves of 200 iterations,
#: 57 s, failed before a sixteenth of it converged), and not much smaller, since the nudge
#: and the rest angles pick the branch together: from 1/256 the inextensible hypar (3 rings)
#: took another branch, 0.5° away at 2.5 %.
FIRST_PERCENT = 0.025

#: Bars stiffer than this many times the creases (:func:`bar_hinge_ratio`) are softened for
#: the first state's first solve (:func:`_first_state`).
SOFT_BARS_ABOVE = 1e3


#: The solver's grid of fold percents [0..1]: it passes through every multiple of this on
#: its way to the percents asked for. Measured, solved from one percent to the next alone:
#: Origami Simulator's Huffman waterbomb asked for 25, 50, 75 and 100 % landed 5.6-11.7° from
#: the slow fold's states at 25-75 % (other equilibria), its hypar (the sheet's stiffness)
#: asked for tenths 32-179° from the fold in twentieths, and the generator's hypar(4) 12-22°.
MAX_PERCENT_STEP = 0.05


def fold_static(
    model: BarHinge, percents: Array | list[float], tol: float = 1e-7, strict: bool = True
) -> StaticPath:
    """Equilibria at each fold percent (increasing, in (0, 1]): the first state at
    :data:`FIRST_PERCENT` (or the first percent, if smaller), then followed to each percent in
    steps (:func:`follow`). A step that does not converge raises, or with ``strict=False``
    ends the path there (the percents solved are ``percent``). The path of
    :func:`static_states`, gathered (:func:`static_path`)."""
    return static_path(model, list(static_states(model, percents, tol, strict)))


#: One solved fold percent: (percent, node positions (V, 3) [m], Newton iterations since the
#: last one, residual [N]).
StaticState = tuple[float, Array, int, float]


def static_states(
    model: BarHinge, percents: Array | list[float], tol: float = 1e-7, strict: bool = True
) -> Iterator[StaticState]:
    """:func:`fold_static`'s states one by one, as each is solved (a caller may stop early,
    or hand them on from another process: ``origami_sim.app.reference``)."""
    ps = np.asarray(percents, dtype=float)
    if ps.ndim != 1 or not len(ps) or (np.diff(ps) <= 0).any() or ps[0] <= 0 or ps[-1] > 1:
        raise OrigamiError(f"fold percents must increase within (0, 1], got {ps.tolist()}")
    p0 = min(float(ps[0]), FIRST_PERCENT)
    X, it, res = _first_state(model, p0, tol)
    last, H = p0, None
    for k, p in enumerate(ps.tolist()):
        try:
            X, more, res, H = _follow(model, X, last, p, tol, H)
        except OrigamiError:
            if strict:
                raise
            if k == 0:  # not even the first percent
                raise OrigamiError(
                    f"the quasi-static solver could not reach fold percent {p:g}"
                ) from None
            return
        yield p, X, it + more, res
        it, last = 0, p


def static_path(model: BarHinge, states: list[StaticState]) -> StaticPath:
    """The :class:`StaticPath` of solved states (:func:`static_states`), in their order."""
    out: dict[str, list[object]] = {k: [] for k in StaticPath.__dataclass_fields__}
    for p, X, it, res in states:
        _record_static(model, out, p, X, it, res)
    return StaticPath(**{k: np.array(v) for k, v in out.items()})


def follow(
    model: BarHinge, X: Array, p0: float, p1: float, tol: float = 1e-7
) -> tuple[Array, int, float]:
    """The equilibrium at fold percent ``p1`` followed from the one ``X`` (V, 3) at ``p0``:
    through every multiple of :data:`MAX_PERCENT_STEP` between them, each solved from the
    last (:func:`_reach`, halving where Newton does not converge); (positions, Newton
    iterations, residual). On that fixed grid a fold visits the same states whatever
    percents are asked for. ``p1 == p0`` returns X as it is."""
    X, its, res, _ = _follow(model, X, p0, p1, tol, None)
    return X, its, res


def _follow(
    model: BarHinge, X: Array, p0: float, p1: float, tol: float, H: sp.csc_matrix | None
) -> tuple[Array, int, float, sp.csc_matrix | None]:
    """:func:`follow`, given the free Hessian ``H`` at X where known (None: not), and
    returning the one at the state it ends on (for the next step's tangent)."""
    its, res, p = 0, 0.0, p0
    while p < p1:
        q = (math.floor(p / MAX_PERCENT_STEP + 1e-6) + 1) * MAX_PERCENT_STEP
        q = p1 if q > p1 - 1e-9 else q
        X, it, res = _reach(model, X, p, q, tol, SUBSTEP_DEPTH, H)
        # A saddle is no state a sheet rests in: where the path lost its stability, leave it.
        # (Its Hessian, built once here, is the next step's tangent's too.)
        H = _free_hessian(model, X, model.rest(q))
        X, kick_its, _, kicked = lowest_branch(model, X, model.rest(q), tol, saddles_only=True, H=H)
        its, p = its + it + kick_its, q
        res, H = (res, H) if kicked is None else (kicked, None)
    return X, its, res, H


def _first_state(model: BarHinge, p: float, tol: float) -> tuple[Array, int, float]:
    """The equilibrium at fold percent ``p`` (at most :data:`FIRST_PERCENT`) on the
    assignment's branch, from the nudged flat sheet: (positions, Newton iterations,
    residual). The nudge is not isometric (it stretches bars to second order in the tilt):
    against bars far stiffer than the hinges (a sheet's own membrane: 5e4-4e5 times, per
    :func:`bar_hinge_ratio`) that would snap the sheet back flat before the hinges pull, so
    there the state is solved first with bars a thousand times softer, which finds the
    branch, then with the model's. Bars within :data:`SOFT_BARS_ABOVE` of the hinges (Origami
    Simulator's settings: 13-53 times) are solved as they are: softened a thousandfold they
    are the softer and the sheet crumples (the Huffman waterbomb's soft solve at 2.5 %: no
    convergence in 200 iterations, 30 s; as they are: 6 iterations). Where that does not
    converge, from a first step a quarter as large (at most SUBSTEP_DEPTH times), then on
    to ``p``."""
    soften = bar_hinge_ratio(model) > SOFT_BARS_ABOVE
    soft = dataclasses.replace(model, k_bar=model.k_bar * 1e-3)
    q = p
    for attempt in range(SUBSTEP_DEPTH + 1):
        try:
            X, it0 = flat_seed(model), 0
            if soften:
                X, it0, _ = solve(soft, model.rest(q), X, tol)
            X, it1, res = solve(model, model.rest(q), X, tol)
            break
        except OrigamiError:
            if attempt == SUBSTEP_DEPTH:
                raise
            q /= 4
    it2 = 0
    if q != p:
        X, it2, res = _reach(model, X, q, p, tol, SUBSTEP_DEPTH)
    # The flat state's bifurcation: of the equilibria side by side there, the lowest.
    X, it3, _, kicked = lowest_branch(model, X, model.rest(p), tol)
    return X, it0 + it1 + it2 + it3, res if kicked is None else kicked


def bar_hinge_ratio(model: BarHinge) -> float:
    """How much stiffer the bars are than the creases: the median bar stiffness [N/m] over
    the median crease's k / L² [N/m] (its stiffness against a wing tip one crease length
    away). 1 with no creases."""
    c = model.creases
    if not len(c) or not len(model.k_bar):
        return 1.0
    H = model.hinges[c]
    L = np.linalg.norm(model.X0[H[:, 1]] - model.X0[H[:, 0]], axis=1)
    return float(np.median(model.k_bar) / np.median(model.k_hinge[c] / L**2))


def _reach(
    model: BarHinge,
    X: Array,
    p0: float,
    p1: float,
    tol: float,
    depth: int,
    H: sp.csc_matrix | None = None,
) -> tuple[Array, int, float]:
    """The equilibrium at fold percent ``p1`` from the one ``X`` at ``p0``: one Newton solve
    from the tangent's prediction (:func:`tangent`; ``H``: the free Hessian at X where
    known), or two half steps where it does not converge or lands more than
    :data:`PREDICTOR_TURN` from the prediction on some crease (``depth`` more halvings at
    most; at the last, a converged solve is taken as it is)."""
    H = _free_hessian(model, X, model.rest(p0)) if H is None else H
    T = tangent(model, X, p0, H)
    guess = X if T is None else X + (p1 - p0) * T
    try:
        X1, it, res = solve(model, model.rest(p1), guess, tol)
        h = model.hinges[model.creases]
        turn = max_angle_dist(hinge_angles(X1, h), hinge_angles(guess, h))
        if T is None or depth == 0 or turn <= PREDICTOR_TURN:
            return X1, it, res
    except OrigamiError:
        if depth == 0:
            raise
    mid = 0.5 * (p0 + p1)
    Xm, it_a, _ = _reach(model, X, p0, mid, tol, depth - 1, H)
    X1, it_b, res = _reach(model, Xm, mid, p1, tol, depth - 1)
    return X1, it_a + it_b, res


#: A fold-percent step is halved where its equilibrium lies further than this [rad] from the
#: tangent's prediction on some crease: the path turned faster than its tangent said (it
#: left for another branch, or folds steeply). Measured on Origami Simulator's library with
#: its settings: from the previous state without a prediction, its hypar's 5 % steps jumped
#: across a fork at 3.5 % onto states up to 31 % higher in energy (MuJoCo's sheet, folded
#: slowly, stays on the lower: 35-175° from that path at 10-80 %); from the prediction, in
#: 5 % steps, every percent is MuJoCo's to 0.0003° and Newton takes 6-14 iterations a step,
#: not 40-60. The Huffman waterbomb: the same states, 12.5 s to 100 % (16.3 s before); with
#: 5° it halves 4 steps (13.4 s), with 2° 18 (26.6 s).
PREDICTOR_TURN = math.radians(5.0)


def tangent(model: BarHinge, X: Array, p: float, H: sp.csc_matrix | None = None) -> Array | None:
    """(V, 3) dX/dp [m per unit fold percent]: how the equilibrium ``X`` at fold percent
    ``p`` moves as the rest angles do, from H·dX/dp = Σ k·θ_target·∇θ (the energy's Hessian H
    on the free coordinates, built here unless given; the rest angles are p × the targets).
    None where H is singular (the flat state's bifurcation) or the solve is not finite."""
    free = free_coordinates(model)
    b = np.zeros_like(X)
    w = model.k_hinge * model.rest(1.0)
    np.add.at(b, model.hinges.reshape(-1),
              (w[:, None, None] * hinge_gradients(X, model.hinges)).reshape(-1, 3))  # fmt: skip
    try:
        H = _free_hessian(model, X, model.rest(p)) if H is None else H
        dx = symmetric_lu(H).solve(b.reshape(-1)[free])
    except RuntimeError:  # SuperLU: the factor is exactly singular
        return None
    if not np.isfinite(dx).all():
        return None
    out = np.zeros(model.n_dof)
    out[free] = dx
    return out.reshape(-1, 3)


def _record_static(
    model: BarHinge, out: dict[str, list[object]], p: float, X: Array, it: int, res: float
) -> None:
    """One solved fold percent into the path's columns."""
    rest = model.rest(p)
    th = hinge_angles(X, model.hinges)
    s = vertex_strain(model, X)
    out["percent"].append(p)
    out["X"].append(X)
    out["fold"].append(th[model.creases])
    out["facet_fold"].append(float(np.abs(th[model.facet]).max(initial=0.0)))
    out["strain_max"].append(float(s.max()))
    out["strain_mean"].append(float(s.mean()))
    f = vertex_face_strain(model, X)
    out["face_strain_max"].append(float(f.max()))
    out["face_strain_mean"].append(float(f.mean()))
    out["energy"].append(energy(model, X, rest))
    out["iterations"].append(it)
    out["residual"].append(res)
