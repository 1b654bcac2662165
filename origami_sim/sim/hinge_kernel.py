"""The node model's hinge springs, compiled: one pass over the hinges per MuJoCo step.

:meth:`origami_sim.sim.compliant_nodes.NodeModel.apply_springs` needs, every step, each
hinge's dihedral angle θ, its gradient ∇θ on the hinge's four nodes, the fold rate θ̇ = ∇θ·v
and the damped spring's forces −(k·(θ − θ_rest) + c·θ̇)·∇θ scattered onto the nodes. In NumPy
that is some sixty array operations on (3, H) blocks and three bincounts: 0.45-1.1 ms a step
on Origami Simulator's Huffman waterbomb (1,157 hinges), as much as MuJoCo's own step (0.83
ms with the flex's self-collision). Numba compiles the loop below to 0.13 ms there.

The formulas are the reference's (:func:`origami_sim.kinematics.compliant.hinge_angles` /
``hinge_gradients``), term for term (the tests check the rates and forces against them and
against −∇U by finite differences); the
angle difference θ − θ_rest is taken in (−π, π], as :func:`origami_sim.angles.angle_diff`.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

# Numba keeps the compiled kernel between runs (2-3 s to compile) in the user's cache, not in
# the package's folder, unless NUMBA_CACHE_DIR says otherwise (read when numba is imported).
os.environ.setdefault("NUMBA_CACHE_DIR", str(Path.home() / ".cache" / "origami_sim" / "numba"))

import numba
import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]
IntArray = NDArray[np.intp]


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _cross(u: Array, v: Array, out: Array) -> None:  # pragma: no cover - compiled
    """out = u × v, for 3-vectors."""
    out[0] = u[1] * v[2] - u[2] * v[1]
    out[1] = u[2] * v[0] - u[0] * v[2]
    out[2] = u[0] * v[1] - u[1] * v[0]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def hinge_forces(
    X: Array, V: Array, hinges: IntArray, k: Array, c: Array, rest: Array, F: Array, rate: Array
) -> None:  # pragma: no cover - compiled (its Python body runs under NUMBA_DISABLE_JIT)
    """Hinge springs on node positions X (N, 3) [m] and velocities V (N, 3) [m/s]: adds each
    hinge's −(k·(θ − rest) + c·θ̇)·∇θ [N] to its nodes' rows of F (N, 3), and writes θ̇
    [rad/s] into rate (H,). hinges (H, 4): the crease's two ends a, b and its wing tips c, d
    (FOLD sign: θ > 0 a valley); k (H,) [N·m/rad], c (H,) [N·m·s/rad], rest (H,) [rad]."""
    e, ca, db, ba = np.empty(3), np.empty(3), np.empty(3), np.empty(3)
    n1, n2, s21 = np.empty(3), np.empty(3), np.empty(3)
    G = np.empty((4, 3))  # ∇θ on the hinge's four nodes
    for h in range(hinges.shape[0]):
        nodes = (hinges[h, 0], hinges[h, 1], hinges[h, 2], hinges[h, 3])
        a, b, w1, w2 = nodes
        for j in range(3):
            e[j], ca[j] = X[b, j] - X[a, j], X[w1, j] - X[a, j]
            db[j], ba[j] = X[w2, j] - X[b, j], X[a, j] - X[b, j]
        _cross(e, ca, n1)  # the wings' normals
        _cross(ba, db, n2)
        _cross(n2, n1, s21)
        le = math.sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])
        inv_le = 1.0 / le  # reciprocals once: divisions dominate the loop's latency
        inv1 = 1.0 / (n1[0] * n1[0] + n1[1] * n1[1] + n1[2] * n1[2])
        inv2 = 1.0 / (n2[0] * n2[0] + n2[1] * n2[1] + n2[2] * n2[2])
        # sin θ·|n1||n2| = (n2 × n1)·e / |e|; cos θ·|n1||n2| = n1·n2
        th = math.atan2(
            (s21[0] * e[0] + s21[1] * e[1] + s21[2] * e[2]) * inv_le,
            n1[0] * n2[0] + n1[1] * n2[1] + n1[2] * n2[2],
        )
        s_ca = s_cb = s_da = s_db = 0.0  # the wing tips' lever arms along the axis
        for j in range(3):
            ee = e[j] * inv_le
            s_ca += ca[j] * ee
            s_cb += (X[w1, j] - X[b, j]) * ee
            s_da += (X[w2, j] - X[a, j]) * ee
            s_db += db[j] * ee
        for j in range(3):
            u1, u2 = n1[j] * inv1, n2[j] * inv2
            G[0, j] = s_cb * u1 + s_db * u2
            G[1, j] = -(s_ca * u1 + s_da * u2)
            G[2, j] = le * u1
            G[3, j] = le * u2
        r = 0.0  # θ̇ = Σ ∇θ·v
        for i in range(4):
            for j in range(3):
                r += G[i, j] * V[nodes[i], j]
        rate[h] = r
        # (θ − rest) in (−π, π] (θ and rest both lie in [−π, π]: one turn at most)
        d = th - rest[h]
        if d > math.pi:
            d -= 2.0 * math.pi
        elif d <= -math.pi:
            d += 2.0 * math.pi
        tau = k[h] * d + c[h] * r
        for i in range(4):
            for j in range(3):
                F[nodes[i], j] -= tau * G[i, j]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def face_forces(
    X: Array, tris: IntArray, alpha0: Array, k: float, F: Array
) -> None:  # pragma: no cover - compiled (its Python body runs under NUMBA_DISABLE_JIT)
    """The triangles' corner springs on node positions X (N, 3) [m]: adds each corner's
    −k·(α − α0)·∇α [N] to its triangle's nodes' rows of F (N, 3). tris (T, 3); alpha0 (T, 3)
    the flat corner angles [rad]; k [J/rad²]. The reference's formulas
    (:mod:`origami_sim.kinematics.compliant_faces`), gathered by edge: with w_e = (n × e)/|e|²
    for the edge e from a triangle's node i to node j (n its unit normal), ∂α_i/∂p_j =
    −w_e, ∂α_j/∂p_i = −w_e (the edge's far end closes each corner at its ends), and each
    corner's own node takes minus the rest; so the edge pushes its ends by ∓(τ_i − τ_j)·w_e,
    τ = k·(α − α0). Every corner's sine is the triangle's doubled area over its two sides."""
    e, nxe, N = np.empty((3, 3)), np.empty(3), np.empty(3)
    ll, tau = np.empty(3), np.empty(3)
    for t in range(tris.shape[0]):
        for i in range(3):  # edge i runs from node i to node i + 1
            a, b = tris[t, i], tris[t, (i + 1) % 3]
            for j in range(3):
                e[i, j] = X[b, j] - X[a, j]
            ll[i] = e[i, 0] * e[i, 0] + e[i, 1] * e[i, 1] + e[i, 2] * e[i, 2]
        _cross(e[0], e[2], N)  # (p1 − p0) × (p0 − p2) = −(doubled area)·n
        area2 = math.sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2])
        if area2 == 0.0:
            continue  # a collapsed triangle has no plane to turn its corners in
        for j in range(3):
            N[j] /= -area2
        for c in range(3):  # corner c between edge c (out) and edge c − 1 (in, reversed)
            cos = -(e[c, 0] * e[c - 1, 0] + e[c, 1] * e[c - 1, 1] + e[c, 2] * e[c - 1, 2])
            tau[c] = k * (math.atan2(area2, cos) - alpha0[t, c])
        for i in range(3):
            a, b = tris[t, i], tris[t, (i + 1) % 3]
            _cross(N, e[i], nxe)
            f = (tau[i] - tau[(i + 1) % 3]) / ll[i]
            for j in range(3):
                F[a, j] -= f * nxe[j]
                F[b, j] += f * nxe[j]
