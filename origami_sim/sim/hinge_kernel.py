"""The node model's hinge springs, compiled: one pass over the hinges per MuJoCo step.

:meth:`origami_sim.sim.compliant_nodes.NodeModel.apply_springs` needs, every step, each
hinge's dihedral angle θ, its gradient ∇θ on the hinge's four nodes, the fold rate θ̇ = ∇θ·v
and the damped spring's forces −(k·(θ − θ_rest) + c·θ̇)·∇θ scattered onto the nodes. In NumPy
that is some sixty array operations on (3, H) blocks and three bincounts: 0.45-1.1 ms a step
on Origami Simulator's Huffman waterbomb (1,157 hinges), as much as MuJoCo's own step (0.83
ms with the flex's self-collision). Numba compiles the loop below to 0.03 ms there.

The formulas are those of :func:`origami_sim.sim.compliant_nodes.hinge_terms_t` and of the
reference (:func:`origami_sim.kinematics.compliant.hinge_angles` / ``hinge_gradients``), term
for term (the tests check the forces against both and against −∇U by finite differences); the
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


@numba.njit(cache=True, nogil=True, error_model="numpy")
def hinge_forces(
    X: Array, V: Array, hinges: IntArray, k: Array, c: Array, rest: Array, F: Array, rate: Array
) -> None:  # pragma: no cover - compiled (its Python body runs under NUMBA_DISABLE_JIT)
    """Hinge springs on node positions X (N, 3) [m] and velocities V (N, 3) [m/s]: adds each
    hinge's −(k·(θ − rest) + c·θ̇)·∇θ [N] to its nodes' rows of F (N, 3), and writes θ̇
    [rad/s] into rate (H,). hinges (H, 4): the crease's two ends a, b and its wing tips c, d
    (FOLD sign: θ > 0 a valley); k (H,) [N·m/rad], c (H,) [N·m·s/rad], rest (H,) [rad]."""
    two_pi = 2.0 * math.pi
    for h in range(hinges.shape[0]):
        a, b, w1, w2 = hinges[h, 0], hinges[h, 1], hinges[h, 2], hinges[h, 3]
        ex, ey, ez = X[b, 0] - X[a, 0], X[b, 1] - X[a, 1], X[b, 2] - X[a, 2]
        cax, cay, caz = X[w1, 0] - X[a, 0], X[w1, 1] - X[a, 1], X[w1, 2] - X[a, 2]
        dbx, dby, dbz = X[w2, 0] - X[b, 0], X[w2, 1] - X[b, 1], X[w2, 2] - X[b, 2]
        # n1 = e × (c − a), n2 = (a − b) × (d − b) = −e × (d − b)
        n1x, n1y, n1z = ey * caz - ez * cay, ez * cax - ex * caz, ex * cay - ey * cax
        n2x, n2y, n2z = -(ey * dbz - ez * dby), -(ez * dbx - ex * dbz), -(ex * dby - ey * dbx)
        le = math.sqrt(ex * ex + ey * ey + ez * ez)
        inv_le = 1.0 / le  # reciprocals once: divisions dominate the loop's latency
        inv1 = 1.0 / (n1x * n1x + n1y * n1y + n1z * n1z)
        inv2 = 1.0 / (n2x * n2x + n2y * n2y + n2z * n2z)
        # sin θ·|n1||n2| = (n2 × n1)·e / |e|; cos θ·|n1||n2| = n1·n2
        sx, sy, sz = n2y * n1z - n2z * n1y, n2z * n1x - n2x * n1z, n2x * n1y - n2y * n1x
        th = math.atan2((sx * ex + sy * ey + sz * ez) * inv_le, n1x * n2x + n1y * n2y + n1z * n2z)
        u1x, u1y, u1z = n1x * inv1, n1y * inv1, n1z * inv1
        u2x, u2y, u2z = n2x * inv2, n2y * inv2, n2z * inv2
        eex, eey, eez = ex * inv_le, ey * inv_le, ez * inv_le
        # Lever arms of the wing tips along the axis.
        s_ca = cax * eex + cay * eey + caz * eez
        s_cb = (X[w1, 0] - X[b, 0]) * eex + (X[w1, 1] - X[b, 1]) * eey + (X[w1, 2] - X[b, 2]) * eez
        s_da = (X[w2, 0] - X[a, 0]) * eex + (X[w2, 1] - X[a, 1]) * eey + (X[w2, 2] - X[a, 2]) * eez
        s_db = dbx * eex + dby * eey + dbz * eez
        g0x, g0y, g0z = s_cb * u1x + s_db * u2x, s_cb * u1y + s_db * u2y, s_cb * u1z + s_db * u2z
        g1x = -(s_ca * u1x + s_da * u2x)
        g1y = -(s_ca * u1y + s_da * u2y)
        g1z = -(s_ca * u1z + s_da * u2z)
        g2x, g2y, g2z = le * u1x, le * u1y, le * u1z
        g3x, g3y, g3z = le * u2x, le * u2y, le * u2z
        r = (g0x * V[a, 0] + g0y * V[a, 1] + g0z * V[a, 2]
             + g1x * V[b, 0] + g1y * V[b, 1] + g1z * V[b, 2]
             + g2x * V[w1, 0] + g2y * V[w1, 1] + g2z * V[w1, 2]
             + g3x * V[w2, 0] + g3y * V[w2, 1] + g3z * V[w2, 2])  # fmt: skip
        rate[h] = r
        # (θ − rest) in (−π, π] (θ and rest both lie in [−π, π]: one turn at most)
        d = th - rest[h]
        if d > math.pi:
            d -= two_pi
        elif d <= -math.pi:
            d += two_pi
        tau = k[h] * d + c[h] * r
        F[a, 0] -= tau * g0x
        F[a, 1] -= tau * g0y
        F[a, 2] -= tau * g0z
        F[b, 0] -= tau * g1x
        F[b, 1] -= tau * g1y
        F[b, 2] -= tau * g1z
        F[w1, 0] -= tau * g2x
        F[w1, 1] -= tau * g2y
        F[w1, 2] -= tau * g2z
        F[w2, 0] -= tau * g3x
        F[w2, 1] -= tau * g3y
        F[w2, 2] -= tau * g3z
