"""The bar-and-hinge model's face-angle term: each triangle resists the change of its corners.

Origami Simulator adds to the bars and hinges a spring on every corner angle of every
triangle, energy ½·k_face·(α − α0)² with α0 the flat sheet's angle (its ``faceStiffness``,
0.2 by default, in its normalised units of energy; its shader applies −k_face·(α − α0)·∇α to
the triangle's three nodes). Bars alone hold a triangle's shape only as stiffly as they are
stiff in their own length, and Origami Simulator's bars are soft (axial 20 / ℓ0): a sliver
triangle can collapse through itself under its hinges' moments (its hypar's slivers shrank to
0.03 of their area by 27.5 %, where the reference stalled). The corner springs resist that
shearing and collapse, at a stiffness that does not depend on the triangle's size.

With the sheet's own (physical) stiffness the bars already carry its membrane stiffness, as
in SWOMPS and MERLIN2, and the term is off (k_face = 0).

Pure NumPy: shapes (T, 3) for the corners of T triangles, (T, 3, 3, 3) for their gradients
(triangle, corner, node of the triangle, coordinate).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]
IntArray = NDArray[np.intp]

#: Each corner k of a triangle (p0, p1, p2) as (k, j, m): the angle at node k between the
#: edges to nodes j and m, in the triangle's own order.
CORNERS = ((0, 1, 2), (1, 2, 0), (2, 0, 1))


def corner_angles(X: Array, tris: IntArray) -> Array:
    """(T, 3) the corner angles [rad] of triangles ``tris`` (T, 3) at node positions X (V, 3),
    each in [0, π], the k-th at the triangle's k-th node."""
    P = X[tris]  # (T, 3, 3)
    out = np.empty(tris.shape, dtype=float)
    for k, j, m in CORNERS:
        u = P[:, j] - P[:, k]
        v = P[:, m] - P[:, k]
        sin = np.linalg.norm(np.cross(u, v), axis=1)
        out[:, k] = np.arctan2(sin, np.einsum("ij,ij->i", u, v))
    return out


def corner_gradients(X: Array, tris: IntArray) -> Array:
    """(T, 3, 3, 3) ∂α/∂x [rad/m]: for each triangle, corner k and node of the triangle, the
    gradient of the corner's angle. Each edge's far end moves the angle along the in-plane
    normal to the edge, away from the other edge, by 1 / its length; the corner's own node
    takes minus their sum (the angle is unchanged by a translation)."""
    P = X[tris]
    n = np.cross(P[:, 1] - P[:, 0], P[:, 2] - P[:, 0])
    n /= np.linalg.norm(n, axis=1, keepdims=True)  # the triangle's unit normal
    G = np.zeros((*tris.shape, 3, 3))
    for k, j, m in CORNERS:
        u = P[:, j] - P[:, k]
        v = P[:, m] - P[:, k]
        uu = np.einsum("ij,ij->i", u, u)[:, None]
        vv = np.einsum("ij,ij->i", v, v)[:, None]
        # (n × u)/|u|² points from u towards v in the plane (for the triangle's orientation),
        # which closes the angle when j moves along it.
        G[:, k, j] = -np.cross(n, u) / uu
        G[:, k, m] = np.cross(n, v) / vv
        G[:, k, k] = -(G[:, k, j] + G[:, k, m])
    return G


def face_energy(X: Array, tris: IntArray, alpha0: Array, k_face: float) -> float:
    """½·k_face·Σ(α − α0)² [J] over every corner (alpha0 (T, 3) [rad])."""
    if not k_face:
        return 0.0
    return float(0.5 * k_face * ((corner_angles(X, tris) - alpha0) ** 2).sum())


def face_gradient(X: Array, tris: IntArray, alpha0: Array, k_face: float, g: Array) -> None:
    """Adds the term's ∂energy/∂X (V, 3) [N] into ``g``."""
    if not k_face:
        return
    d = corner_angles(X, tris) - alpha0  # (T, 3)
    G = corner_gradients(X, tris)  # (T, corner, node, 3)
    per_node = k_face * np.einsum("tc,tcnj->tnj", d, G)
    np.add.at(g, tris.reshape(-1), per_node.reshape(-1, 3))


def gauss_newton(X: Array, tris: IntArray, k_face: float) -> Array:
    """(T, 9, 9) each triangle's k·Σ ∇α∇αᵀ on its three nodes [N/m]: the term's Hessian
    at its rest angles (where α = α0), its Gauss-Newton part elsewhere."""
    G = corner_gradients(X, tris).reshape(len(tris), 3, 9)
    return k_face * np.einsum("tci,tcj->tij", G, G)


def face_hessian(X: Array, tris: IntArray, alpha0: Array, k_face: float, step: float) -> Array:
    """(T, 9, 9) each triangle's block of the term's Hessian [N/m] on its three nodes:
    k·Σ ∇α∇αᵀ + k·Σ (α − α0)·∇²α, the second by central differences of the analytic
    gradient with each triangle's node moved on its own by ``step`` [m]; symmetrised."""
    T = len(tris)
    d = corner_angles(X, tris) - alpha0
    K = gauss_newton(X, tris, k_face)
    Y = X[tris]  # (T, 3, 3): private copies of each triangle's nodes
    local = np.arange(3 * T).reshape(T, 3)
    for col in range(9):
        node, comp = divmod(col, 3)
        Yp, Ym = Y.copy(), Y.copy()
        Yp[:, node, comp] += step
        Ym[:, node, comp] -= step
        dG = corner_gradients(Yp.reshape(-1, 3), local) - corner_gradients(Ym.reshape(-1, 3), local)
        K[:, :, col] += k_face * np.einsum("tc,tci->ti", d, dG.reshape(T, 3, 9)) / (2 * step)
    return 0.5 * (K + K.transpose(0, 2, 1))


def vertex_face_strain(X: Array, tris: IntArray, alpha0: Array, n_vertices: int) -> Array:
    """(V,) Origami Simulator's face strain at each vertex (its ``calcFaceStrain``): the
    mean over the vertex's corners of |α − α0| / α0, the relative change of the triangles'
    angles there (0 at a vertex on no triangle)."""
    rel = np.abs(corner_angles(X, tris) - alpha0) / alpha0
    total = np.bincount(tris.ravel(), weights=rel.ravel(), minlength=n_vertices)
    count = np.bincount(tris.ravel(), minlength=n_vertices)
    return np.divide(total, count, out=np.zeros(n_vertices), where=count > 0)
