"""The nine-plate mechanism (n = 3): derived closed forms, the paper's printed ones, Table 2.

Notation (paper): θ is the driving gap ∠IBJ = ∠JCE (π/3 flat); θ1..θ9 are the interior dihedral
angles (π flat) of the creases

    θ1 BJ, θ2 BH, θ3 BI   (chain BCJ -> BJH -> BHI -> ABI)
    θ4 CJ, θ5 CF, θ6 CE   (chain BCJ -> CJF -> CFE -> CDE)
    θ7 JF (CJF -> JFG),   θ8 JH (BJH -> JHG),   θ9 JG (closes the loop).

Derivation of the closed forms (symmetric drive, B, C, J fixed, z up; pattern bits t0, t1 for
the rhombus rows, -1 mountain / +1 valley):

* Row 0 tent at B. BI and BJ lie in z = 0 with gap θ; BH (length √3) makes 30° with both, so
  its elevation φ above the plane obeys cos φ = cos 30° / cos(θ/2). H = B + √3(cos φ·b̂ + σ sin φ·ẑ)
  with b̂ the in-plane bisector at angle π/3 + θ/2 and σ = -t0 (mountain: H up).
* θ2 = θ5: I and J are 1/2 from BH with feet at its midpoint, so |IJ| = 2 sin(θ/2) = sin(θ2/2):
  **θ2 = 2 arcsin(2 sin(θ/2))**.
* θ1 = θ3 = θ4 = θ6: H is √3/2 from BJ; its height √3 sin φ and its in-plane distance from the
  line BJ, √3 cos φ sin(θ/2), give the fold α of BJ: **θ1 = π - atan2(sin φ, cos φ sin(θ/2))**.
* θ9: H and F are 1/2 from JG with feet at its midpoint, so |HF| = sin(θ9/2). By symmetry
  |HF| = -2 x_H = 1 - 3 cos(π/3 + θ/2)/cos(θ/2): **θ9 = 2 arcsin(1 - 3 cos(π/3 + θ/2)/cos(θ/2))**
  (signed: it passes 0 where H meets F and is continued analytically below).
* θ7 = θ8: in plane x = 0 put d = y_H - √3/2, z = z_H, e² = d² + z² = 1 - x_H²; the top
  G = J + (3/(2e))·(d, z)/e + s·e·sin ψ·(-z, d)/e with cos ψ = 3/(2e²) - 1 and s = -t1. B's
  and G's feet on JH are 2 apart and both √3/2 from it, so |BG|² = 11/2 - (3/2) cos θ8, and
  |BG|² = 4 + √3 (G - J)_y: **θ8 = arccos(1 - (2/√3)(G - J)_y)**.

The fold-angle signs follow the M/V rule of :meth:`Lattice.mv_assignment`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from origami_sim.patterns.triangulated import LinearCondition, Mechanism
from origami_sim.patterns.trilattice import check_pattern, lattice

Array = NDArray[np.float64]
S3 = math.sqrt(3.0)

#: Crease of each of the paper's θ1..θ9.
THETA_CREASES: tuple[str, ...] = ("B-J", "B-H", "B-I", "C-J", "C-F", "C-E", "J-F", "J-H", "J-G")


def _tents(pattern: int) -> tuple[int, int]:
    p = check_pattern(3, pattern)
    return (1 if p & 1 else -1), (1 if p & 2 else -1)


@dataclass(frozen=True)
class NinePlateAngles:
    """Closed-form angles for m drive values (each array (m, 9), columns θ1..θ9).

    Attributes:
        interior: interior dihedral angles θ1..θ9 [rad], π flat; θ9 signed (negative once H
            has passed F, the analytic continuation the paper plots).
        fold: signed fold angles of the same creases [rad], FOLD convention.
    """

    interior: Array
    fold: Array


def closed_form(pattern: int, theta: ArrayLike) -> NinePlateAngles:
    """Derived closed forms θ1..θ9 of the nine-plate mechanism under the symmetric drive.

    Args:
        pattern: folding pattern 0..3 (bit 0: row-0 diagonals BH, CF; bit 1: JG; 1 = valley).
        theta: (m,) or scalar driving angle θ [rad], in [0, π/3].
    """
    t0, t1 = _tents(pattern)
    th = np.atleast_1d(np.asarray(theta, dtype=float))
    h = th / 2
    cphi = (S3 / 2) / np.cos(h)
    # sin²φ = (cos²(θ/2) - cos²(π/6))/cos²(θ/2), the difference written as a product so that
    # it stays accurate near the flat state instead of cancelling.
    sphi = np.sqrt(np.clip(np.sin(np.pi / 6 - h) * np.sin(np.pi / 6 + h), 0.0, None)) / np.cos(h)
    # θ1 = θ3 = θ4 = θ6 (tent sides) and θ2 = θ5 (tent ridge).
    alpha = np.arctan2(sphi, cphi * np.sin(h))
    th1 = np.pi - alpha
    th2 = 2 * np.arcsin(np.clip(2 * np.sin(h), -1.0, 1.0))
    # Row 1: H in closed form, then G.
    beta = np.pi / 3 + h
    x_h = -0.5 + S3 * cphi * np.cos(beta)
    d = S3 * cphi * np.sin(beta) - S3 / 2
    z = -t0 * S3 * sphi
    hf = -2 * x_h  # signed |HF| (= 1 - 3 cos(π/3 + θ/2)/cos(θ/2))
    th9 = 2 * np.arcsin(np.clip(hf, -1.0, 1.0))
    e2 = d * d + z * z
    cpsi = 1.5 / e2 - 1.0
    spsi = np.sqrt(np.clip(1.0 - cpsi**2, 0.0, None))
    s = -t1
    gy = 1.5 * d / e2 - s * spsi * z  # (G - J)_y
    th8 = np.arccos(np.clip(1.0 - (2 / S3) * gy, -1.0, 1.0))
    interior = np.stack([th1, th2, th1, th1, th2, th1, th8, th8, th9], axis=1)
    # M/V: diagonals take their row's sign, the lower edges the opposite one.
    sign = np.array([-t0, t0, -t0, -t0, t0, -t0, -t1, -t1, t1], dtype=float)
    fold = sign * (np.pi - interior)
    return NinePlateAngles(interior=interior, fold=fold)


def eq13_as_printed(theta: ArrayLike) -> Array:
    """Eq. (13) literally: θ2 = 2 arcsin(2 arcsin(θ/2)); NaN where the outer arcsin is undefined."""
    th = np.asarray(theta, dtype=float)
    inner = 2 * np.arcsin(th / 2)
    with np.errstate(invalid="ignore"):
        return np.where(np.abs(inner) <= 1, 2 * np.arcsin(np.clip(inner, -1, 1)), np.nan)


def eq13_as_read(theta: ArrayLike) -> Array:
    """Eq. (13) read with the extraction error undone: θ2 = 2 arcsin(2 sin(θ/2)).

    The inner "arcsin" of the printed text is read as "sin": it makes the formula the chord
    relation |IJ| = 2 sin(θ/2) = sin(θ2/2), defined on all of [0, π/3] and π at the flat state.
    """
    th = np.asarray(theta, dtype=float)
    return 2 * np.arcsin(np.clip(2 * np.sin(th / 2), -1, 1))


def eq15_as_printed(theta: ArrayLike) -> Array:
    """Eq. (15) as printed: θ9 = -2 arcsin[2√3 cos(θ/2 + π/3) - 1]."""
    th = np.asarray(theta, dtype=float)
    return -2 * np.arcsin(np.clip(2 * S3 * np.cos(th / 2 + np.pi / 3) - 1, -1, 1))


# ----------------------------------------------------------------------------------------------
# The paper's transform chain (Table 2, eq. 8-10)
# ----------------------------------------------------------------------------------------------

#: Table 2 as printed: (child, parent) -> (α [rad], b, c). Columns a and γ are 0 throughout.
TABLE2_PRINTED: dict[tuple[int, int], tuple[float, float, float]] = {
    (1, 0): (-math.pi / 6, 0.0, -1.00),
    (2, 1): (math.pi / 6, 0.0, 0.0),
    (3, 2): (math.pi / 6, 0.0, 0.0),
    (4, 0): (math.pi / 6, 0.0, -1.00),
    (5, 4): (-math.pi / 6, 0.0, 0.0),
    (6, 5): (-math.pi / 6, 0.0, 0.0),
    (7, 4): (-math.pi / 3, -0.87, 0.50),
    (8, 1): (math.pi / 3, 0.87, 0.50),
}

#: Frame i: (its plate, the crease its Z axis runs along as (origin, towards)). Frame 0 is the
#: fixed plate BCJ with its origin at J, X = +z (the plate normal), Y = +x, Z = +y.
FRAMES: dict[int, tuple[str, tuple[str, str]]] = {
    1: ("BJH", ("B", "J")),
    2: ("BHI", ("B", "H")),
    3: ("ABI", ("B", "I")),
    4: ("CJF", ("C", "J")),
    5: ("CFE", ("C", "F")),
    6: ("CDE", ("C", "E")),
    7: ("JFG", ("J", "F")),
    8: ("JHG", ("J", "H")),
}
#: Which θ_i turns frame i about its Z axis (the crease), i.e. Table 2's θ column.
FRAME_THETA = {1: 1, 2: 2, 3: 3, 4: 4, 5: 5, 6: 6, 7: 7, 8: 8}
PARENT = {1: 0, 2: 1, 3: 2, 4: 0, 5: 4, 6: 5, 7: 4, 8: 1}


def transform(alpha: float, b: float, theta: ArrayLike, c: float) -> Array:
    """Eq. (8): R(X, α)·Trans(0, b, 0)·R(Z, θ)·Trans(0, 0, c), shape (m, 4, 4)."""
    th = np.atleast_1d(np.asarray(theta, dtype=float))
    ct, st = np.cos(th), np.sin(th)
    ca, sa = math.cos(alpha), math.sin(alpha)
    T = np.zeros((th.size, 4, 4))
    T[:, 0, 0], T[:, 0, 1] = ct, -st
    T[:, 1, 0], T[:, 1, 1], T[:, 1, 2] = ca * st, ca * ct, -sa
    T[:, 2, 0], T[:, 2, 1], T[:, 2, 2] = sa * st, sa * ct, ca
    T[:, 1, 3] = b * ca - c * sa
    T[:, 2, 3] = c * ca + b * sa
    T[:, 3, 3] = 1.0
    return T


@dataclass(frozen=True)
class TransformChain:
    """Table 2 reconstructed from the flat geometry.

    Attributes:
        table: (child, parent) -> (α, b, c) exact, derived from :data:`FRAMES`.
        sigma: frame -> q_i / fold_i, the joint angle per unit fold angle: R(Z, q) turns +Y
            towards -X (eq. 8), so a plate on the frame's +Y side at the flat state goes down
            (mountain) for q > 0: σ = -1; a plate on the -Y side goes up: σ = +1.
        local: frame -> (3, 3) its plate's vertices in frame coordinates (rows: vertices).
        plate_vertices: frame -> the plate's vertex indices.
        world0: (4, 4) frame 0 in the world.
        residual: largest |a|, |γ| and off-axis offset met while fitting the table (0 if the
            form R(X, α)·Trans(b)·R(Z, θ)·Trans(c) fits every frame pair).
    """

    table: dict[tuple[int, int], tuple[float, float, float]]
    sigma: dict[int, int]
    local: dict[int, Array]
    plate_vertices: dict[int, tuple[int, int, int]]
    world0: Array
    residual: float


def build_chain() -> TransformChain:
    """Reconstruct the frames of Table 2 from the flat nine-plate sheet."""
    lat = lattice(3)
    idx = {name: i for i, name in enumerate(lat.vertex_names)}
    P = lat.flat
    # Frames at the flat state, as (origin, X, Y, Z) in the world.
    frames: dict[int, Array] = {}
    w0 = np.eye(4)
    w0[:3, 0], w0[:3, 1], w0[:3, 2], w0[:3, 3] = [0, 0, 1], [1, 0, 0], [0, 1, 0], P[idx["J"]]
    frames[0] = w0
    for i, (_, (o, t)) in FRAMES.items():
        z = P[idx[t]] - P[idx[o]]
        z /= np.linalg.norm(z)
        x = np.array([0.0, 0.0, 1.0])
        F = np.eye(4)
        F[:3, 0], F[:3, 1], F[:3, 2], F[:3, 3] = x, np.cross(z, x), z, P[idx[o]]
        frames[i] = F
    table, residual = {}, 0.0
    for i, j in PARENT.items():
        rel = np.linalg.solve(frames[j], frames[i])  # child pose in the parent frame, θ = 0
        alpha = math.atan2(rel[2, 1], rel[1, 1])
        # Translation R_X(α)·(0, b, c): undo R_X(α) to read b and c.
        ca, sa = math.cos(alpha), math.sin(alpha)
        ty, tz = rel[1, 3], rel[2, 3]
        b = ca * ty + sa * tz
        c = -sa * ty + ca * tz
        fit = transform(alpha, b, 0.0, c)[0]
        residual = max(residual, float(np.abs(fit - rel).max()))
        table[(i, j)] = (alpha, b, c)
    sigma: dict[int, int] = {}
    local: dict[int, Array] = {}
    plates: dict[int, tuple[int, int, int]] = {}
    for i, (plate, (o, t)) in FRAMES.items():
        verts = (idx[plate[0]], idx[plate[1]], idx[plate[2]])
        apex = next(v for v in verts if v not in (idx[o], idx[t]))
        loc = np.linalg.solve(frames[i], np.c_[P[list(verts)], np.ones(3)].T).T[:, :3]
        local[i] = loc
        sigma[i] = -1 if loc[verts.index(apex), 1] > 0 else 1
        plates[i] = verts
    local[0] = np.linalg.solve(w0, np.c_[P[[idx["B"], idx["C"], idx["J"]]], np.ones(3)].T).T[:, :3]
    plates[0] = (idx["B"], idx["C"], idx["J"])
    return TransformChain(table, sigma, local, plates, w0, residual)


def chain_positions(
    chain: TransformChain, joint_angles: dict[int, Array]
) -> tuple[Array, dict[int, Array]]:
    """Vertex positions from the chain.

    Args:
        chain: the reconstructed chain.
        joint_angles: frame -> (m,) rotation about its Z axis [rad] (Table 2's θ column; 0 flat).

    Returns:
        (m, 10, 3) positions (G taken from frame 7) and frame -> (m, 3, 3) every plate's
        vertices, so the loop closure (G from frames 7 and 8) can be checked.
    """
    m = next(iter(joint_angles.values())).shape[0]
    pose: dict[int, Array] = {0: np.broadcast_to(chain.world0, (m, 4, 4))}
    for i in sorted(PARENT):
        a, b, c = chain.table[(i, PARENT[i])]
        pose[i] = pose[PARENT[i]] @ transform(a, b, joint_angles[i], c)
    plates: dict[int, Array] = {}
    X = np.full((m, 10, 3), np.nan)
    for i, loc in chain.local.items():
        hom = np.c_[loc, np.ones(3)]
        plates[i] = np.einsum("mij,vj->mvi", pose[i], hom)[..., :3]
        for v, row in zip(chain.plate_vertices[i], np.moveaxis(plates[i], 1, 0), strict=True):
            if np.isnan(X[0, v, 0]):
                X[:, v] = row
    return X, plates


def joint_angles_from_theta(
    chain: TransformChain, pattern: int, interior: Array
) -> dict[int, Array]:
    """Table 2's joint angles from the paper's interior dihedral angles θ1..θ8.

    q_i = σ_i · m_i · (π - θ_i), with m_i the crease's M/V sign (the fold angle is
    m_i (π - θ_i)) and σ_i the side of frame i's Y axis its plate lies on.
    """
    lat = lattice(3)
    mv = lat.mv_assignment(pattern)
    cp = lat.crease_pattern
    m_sign = [int(mv[cp.crease_index(name)]) for name in THETA_CREASES]
    return {
        i: chain.sigma[i] * m_sign[FRAME_THETA[i] - 1] * (np.pi - interior[:, FRAME_THETA[i] - 1])
        for i in FRAMES
    }


#: Table 1 as printed: vertex -> (x, y, z), two decimals.
TABLE1_PRINTED: dict[str, tuple[float, float, float]] = {
    "A": (-1.50, 0, 0),
    "B": (-0.50, 0, 0),
    "C": (0.50, 0, 0),
    "D": (1.50, 0, 0),
    "E": (1.00, 0.87, 0),
    "F": (0.50, 1.73, 0),
    "G": (0, 2.60, 0),
    "H": (-0.50, 1.73, 0),
    "I": (-1.00, 0.87, 0),
    "J": (0, 0.87, 0),
}


def paper_mechanism() -> Mechanism:
    """The nine-plate mechanism with exactly the paper's boundary conditions, eq. (4).

    x_B = -0.5; y_B = z_B = y_C = z_C = z_J = 0; z_A = z_I = z_D = z_E = 0; y_A - y_D = 0:
    11 conditions which, with the 18 bar lengths of eq. (2), make the 29×30 Jacobian.
    """
    lat = lattice(3)
    v = {name: i for i, name in enumerate(lat.vertex_names)}
    X, Y, Z = 0, 1, 2

    def one(name: str, axis: int, value: float = 0.0) -> LinearCondition:
        return LinearCondition(((v[name], axis, 1.0),), value, f"{'xyz'[axis]}_{name}")

    conds = (
        one("B", X, -0.5),
        one("B", Y),
        one("B", Z),
        one("C", Y),
        one("C", Z),
        one("J", Z),
        one("A", Z),
        one("I", Z),
        one("D", Z),
        one("E", Z),
        LinearCondition(((v["A"], Y, 1.0), (v["D"], Y, -1.0)), 0.0, "y_A - y_D"),
    )
    return Mechanism(
        pattern=lat.crease_pattern,
        conditions=conds,
        drives=lat.drives(),
        coupled=False,
        mv=lat.mv_assignment(0),
    )
