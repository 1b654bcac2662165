"""Measured against analytic: fold-angle errors of a simulated (or any measured) fold.

Two measures, both in radians:

* **error at the measured drive**: closed-form fold angles at the pivot gaps actually reached,
  minus the measured ones (wrapped to (-π, π]). This is the cross-check the tests gate on. It
  is only as well conditioned as the map from gaps to fold angles: near the flat state of a
  large lattice that map amplifies a gap error by 1e3..1e5 (n = 10..20; measured in
  tests/test_compare.py), so a 1e-7 rad gap mismatch from the soft loops shows as degrees.
* **distance to the branch**: the smallest fold-angle error over all gaps near the measured
  ones (Gauss-Newton on the gaps), i.e. how far the measured state is from any state of the
  branch. It stays small where the first one is ill conditioned, and grows when the mechanism
  really leaves its branch.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from origami_sim.kinematics.forward import forward

Array = NDArray[np.float64]


def wrap(a: Array) -> Array:
    """Angles wrapped to (-π, π]."""
    return np.angle(np.exp(1j * a))


def error_at_gaps(n: int, pattern: int, gaps: Array, fold: Array) -> tuple[Array, Array]:
    """Closed-form fold angles at ``gaps`` (k, P) and the wrapped error (k, C) [rad].

    Rows where the branch does not exist at those gaps are NaN.
    """
    st = forward(n, pattern, gaps, "free")
    return st.fold, wrap(fold - st.fold)


def distance_to_branch(
    n: int, pattern: int, gaps: Array, fold: Array, iterations: int = 4, h: float = 1e-7
) -> float:
    """Max |fold - closed form| [rad] after fitting the gaps (P,) to the measured fold (C,)."""
    g = np.array(gaps, dtype=float)
    P = g.size
    best = np.inf
    for _ in range(iterations):
        probes = np.vstack([g, g + h * np.eye(P)])
        st = forward(n, pattern, probes, "free")
        if not st.exists.all():
            return float(best if np.isfinite(best) else np.inf)
        r = wrap(fold - st.fold[0])
        best = min(best, float(np.abs(r).max()))
        J = (st.fold[1:] - st.fold[0]).T / h  # (C, P)
        step = np.linalg.lstsq(J, r, rcond=None)[0]
        g = g + step
        if float(np.abs(step).max()) < 1e-13:
            break
    st = forward(n, pattern, g, "free")
    if st.exists[0]:
        best = min(best, float(np.abs(wrap(fold - st.fold[0])).max()))
    return best
