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
    (:mod:`origami_sim.kinematics.compliant_faces`): an edge's far end moves the angle along
    the in-plane normal to the edge by 1 / its length, the corner takes minus their sum."""
    e1, e2, n, m = np.empty(3), np.empty(3), np.empty(3), np.empty(3)
    for t in range(tris.shape[0]):
        p0, p1, p2 = tris[t, 0], tris[t, 1], tris[t, 2]
        for j in range(3):
            e1[j], e2[j] = X[p1, j] - X[p0, j], X[p2, j] - X[p0, j]
        _cross(e1, e2, n)
        ln = math.sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2])
        if ln == 0.0:
            continue  # a collapsed triangle has no plane to turn its corners in
        for j in range(3):
            n[j] /= ln
        for c in range(3):
            pk, pj, pl = tris[t, c], tris[t, (c + 1) % 3], tris[t, (c + 2) % 3]
            uu = vv = uv = 0.0
            for j in range(3):
                e1[j], e2[j] = X[pj, j] - X[pk, j], X[pl, j] - X[pk, j]
                uu += e1[j] * e1[j]
                vv += e2[j] * e2[j]
                uv += e1[j] * e2[j]
            _cross(e1, e2, m)
            alpha = math.atan2(math.sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]), uv)
            tau = k * (alpha - alpha0[t, c])
            _cross(n, e1, m)  # ∂α/∂p_j = −(n × u)/|u|²
            for j in range(3):
                gj = -m[j] / uu
                F[pj, j] -= tau * gj
                F[pk, j] += tau * gj
            _cross(n, e2, m)  # ∂α/∂p_l = (n × v)/|v|²
            for j in range(3):
                gl = m[j] / vv
                F[pl, j] -= tau * gl
                F[pk, j] += tau * gl
