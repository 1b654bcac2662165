"""A folded sheet's linear mechanics in the bar-and-hinge model: its response to loads about a
folded state, and the bending it shows under a pure moment (the Miura-ori's saddle).

Schenk & Guest (PNAS 110, 3276 (2013)) and Wei et al. (PRL 110, 215501 (2013)) show that a
Miura-ori sheet bent along one direction curves the opposite way across it (a saddle), with a
bending Poisson's ratio ν_b = -κ_across/κ_along equal in magnitude and opposite in sign to its
in-plane ν = -ε_across/ε_along, which the rigid kinematics gives. That holds for panels that
bend but do not stretch (the isometric limit of thin panels); :func:`pure_bending` measures
ν_b on any sheet so that the claim can be checked (``tests/test_mechanics.py``).

The state is taken as made: every hinge's rest angle is its angle there (no prestress), so
the state is an equilibrium and the response to small loads is H u = f with H the energy's
Hessian (:func:`origami_sim.kinematics.compliant.hessian`), the six rigid motions removed by
Lagrange multipliers (a self-equilibrated load needs no supports, which would stiffen the
sheet's edges).

Pure NumPy/SciPy (no mujoco).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spl
from numpy.typing import NDArray

from origami_sim.errors import OrigamiError
from origami_sim.kinematics import compliant as bh

Array = NDArray[np.float64]


def sheet_frame(model: bh.BarHinge, X: Array) -> Array:
    """(3, 3) rows e_x, e_y, e_n: the folded sheet's mean plane, its axes the images of the
    flat sheet's x and y under the least-squares linear map from the flat nodes to ``X`` (V, 3)
    (a Miura-ori's rows stay along e_x however far it folds), e_n = e_x × e_y."""
    P = model.X0[:, :2] - model.X0[:, :2].mean(axis=0)
    A, *_ = np.linalg.lstsq(P, X - X.mean(axis=0), rcond=None)  # (2, 3): P @ A ≈ X
    ex = A[0] / np.linalg.norm(A[0])
    ey = A[1] - ex * (A[1] @ ex)
    ey /= np.linalg.norm(ey)
    return np.array([ex, ey, np.cross(ex, ey)])


def rigid_modes(X: Array) -> Array:
    """(3V, 6) the rigid motions of the nodes ``X`` (V, 3): three translations, three
    rotations about the centroid."""
    c = X - X.mean(axis=0)
    modes = []
    for d in range(3):
        t = np.zeros_like(X)
        t[:, d] = 1.0
        modes.append(t.ravel())
    for d in range(3):
        w = np.zeros(3)
        w[d] = 1.0
        modes.append(np.cross(w, c).ravel())
    return np.array(modes).T


def linear_response(model: bh.BarHinge, X: Array, f: Array) -> Array:
    """(V, 3) the displacement [m] of the sheet made at state ``X`` (V, 3) under the small
    self-equilibrated nodal load ``f`` (V, 3) [N], orthogonal to the rigid motions (raises
    OrigamiError where the load has a net force or moment, which no free sheet resists)."""
    R = rigid_modes(X)
    net = R.T @ f.ravel()
    size = float(np.ptp(X, axis=0).max())
    scale = 1e-9 * max(float(np.abs(f).sum()), 1e-300)
    if np.abs(net[:3]).max() > scale or np.abs(net[3:]).max() > scale * size:
        raise OrigamiError("the load is not self-equilibrated (a net force or moment)")
    H = bh.hessian(model, X, bh.hinge_angles(X, model.hinges))
    Rs = sp.csr_matrix(R)
    K = sp.bmat([[H, Rs], [Rs.T, None]], format="csc")
    u = spl.spsolve(K, np.concatenate([f.ravel(), np.zeros(6)]))[: model.n_dof]
    return np.asarray(u).reshape(-1, 3)


@dataclass(frozen=True)
class Bending:
    """The sheet's bending under a pure moment, fitted over its middle.

    Attributes:
        axis: 0 or 1: the moment bends the sheet along its e_x or e_y (:func:`sheet_frame`).
        along, across: the mean-plane curvatures [1/m] along ``axis`` and across it.
        twist: the twist curvature [1/m] (0 for a load and sheet symmetric about the axes).
        poisson: the bending Poisson's ratio -across/along (> 0: a saddle).
        fit_residual: the quadratic fit's largest residual over the largest normal
            displacement of the fitted nodes.
        nodes: how many nodes the fit used.
    """

    axis: int
    along: float
    across: float
    twist: float
    poisson: float
    fit_residual: float
    nodes: int


def pure_bending(model: bh.BarHinge, X: Array, axis: int, margin: float = 0.25) -> Bending:
    """Bend the sheet made at state ``X`` (V, 3) [m] along its ``axis`` (0: e_x, 1: e_y of
    :func:`sheet_frame`) by a unit moment [N·m] and fit its middle.

    The moment acts at the sheet's two ends along ``axis`` (the nodes within one node
    spacing of each end, as many lines of nodes as it takes to span the corrugation's
    height): forces along ``axis`` proportional to each node's height over its end's mean
    (a linear stress profile through the corrugation, :func:`_end_forces`), opposite at the
    two ends. The normal
    displacement of the nodes at least ``margin`` of the sheet's extent from every edge is
    fitted by c + a·x + b·y + κ_x x²/2 + κ_y y²/2 + κ_xy xy + δ·s, s = ±1 on either side of
    the mean plane (a uniform change of the corrugation's height)."""
    if axis not in (0, 1):
        raise OrigamiError(f"axis must be 0 (the sheet's x) or 1 (its y), got {axis!r}")
    if not 0.0 <= margin < 0.5:
        raise OrigamiError(f"margin must be in [0, 0.5), got {margin!r}")
    F = sheet_frame(model, X)
    Y = (X - X.mean(axis=0)) @ F.T  # the sheet's frame: x, y in plane, z normal
    c = Y[:, axis]
    lo, hi = float(c.min()), float(c.max())
    f = np.zeros_like(Y)
    reach = _end_reach(Y, axis)
    for end, sign in ((c < lo + reach, -1.0), (c > hi - reach, 1.0)):
        f[end, axis] = sign * _end_forces(Y[end, 2], Y[end, 1 - axis], hi - lo)
    u = linear_response(model, Y, f) @ np.eye(3)  # in the sheet's frame already
    keep = np.ones(len(Y), dtype=bool)
    for d in (0, 1):
        # A line of nodes may lie on the margin itself (a Miura-ori of 4k cells at 25 %):
        # it is taken in by a tolerance far above rounding, so which nodes are fitted does
        # not hang on the last bits (measured: ν_b moved 0.4 % under 1e-15 m of noise).
        a, b = float(Y[:, d].min()), float(Y[:, d].max())
        tol = 1e-9 * (b - a)
        keep &= (Y[:, d] > a + margin * (b - a) - tol) & (Y[:, d] < b - margin * (b - a) + tol)
    x, y, w = Y[keep, 0], Y[keep, 1], u[keep, 2]
    # Either side of the mean plane (Y is centred on the nodes' mean). Not the median: a
    # corrugation's nodes sit at two heights, the median on one of them when their counts
    # differ, and its nodes' signs were then rounding noise (measured: a 24x24 Miura-ori at
    # 45 deg, 313 nodes on the upper level split 312/1 by the last bits: the fit's residual
    # 0.057 on one machine, under 0.02 on another).
    s = np.sign(Y[keep, 2])
    A = np.column_stack([np.ones_like(x), x, y, x * x / 2, y * y / 2, x * y, s])
    if keep.sum() < 2 * A.shape[1]:
        raise OrigamiError(f"only {int(keep.sum())} nodes in the sheet's middle: too few to fit")
    coef, *_ = np.linalg.lstsq(A, w, rcond=None)
    kx, ky, kxy = (float(v) for v in coef[3:6])
    along, across = (kx, ky) if axis == 0 else (ky, kx)
    resid = float(np.abs(A @ coef - w).max() / np.abs(w).max())
    return Bending(axis, along, across, kxy, -across / along, resid, int(keep.sum()))


def _end_reach(Y: Array, axis: int) -> float:
    """How far in from each end [m] the moment's nodes reach: the smallest reach that takes
    in nodes of different heights at both ends (one node line where the end zigzags up and
    down, two where each line keeps one height)."""
    c, z = Y[:, axis], Y[:, 2]
    lines = np.unique(np.round((c - c.min()) / (np.ptp(c) or 1.0), 6))
    step = float(np.diff(lines).min()) * float(np.ptp(c)) if len(lines) > 1 else float(np.ptp(c))
    tol = 1e-9 * float(np.ptp(Y[:, :2]))
    for k in range(1, len(lines)):
        reach = (k - 0.5) * step
        lo, hi = c < c.min() + reach, c > c.max() - reach
        if np.ptp(z[lo]) > tol and np.ptp(z[hi]) > tol:
            return reach
    return float(np.ptp(c)) / 2


def _end_forces(z: Array, y: Array, extent: float) -> Array:
    """(k,) the forces [N] along the bending axis on one end's k nodes at heights ``z`` and
    cross positions ``y`` [m] that carry a unit moment [N·m] about the cross axis and no net
    force or moment about the normal: the least-squares (smallest) such forces, a linear
    stress profile through the corrugation's height."""
    B = np.array([np.ones_like(z), z - z.mean(), y - y.mean()])
    if np.ptp(z) <= 1e-12 * extent:
        raise OrigamiError("the sheet's end is flat: a moment needs its corrugation's height")
    return np.asarray(B.T @ np.linalg.solve(B @ B.T, np.array([0.0, 1.0, 0.0])))
