"""Choosing the drive: the default pivots of the null space at the seed, a curved drive back to
the file's state, the user's driving creases."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from origami_sim.errors import OrigamiError
from origami_sim.kinematics.rigid.branch import _descend_curved, _known_fold
from origami_sim.kinematics.rigid.closure import closure_dense, closure_error
from origami_sim.kinematics.rigid.drive import SEED_EPS, Seed, SheetDrive, _pivots
from origami_sim.kinematics.rigid.mobility import RANK_RTOL, null_space
from origami_sim.kinematics.rigid.pivots import sheet_pivots
from origami_sim.kinematics.rigid.structure import Array, RigidSheet


def default_drive(rs: RigidSheet, seed: Seed) -> SheetDrive:
    """The documented default drive (module docstring): DOF pivot creases of the null space
    at the seed, preferring creases with targets; targets from the file, else the branch."""
    N = null_space(rs, seed.fold)
    has_t = np.isfinite(rs.target)
    # Prefer creases with targets; else creases that move at the seed (a crease the branch
    # leaves flat there would get no target of its own along the seed's direction).
    moving = np.abs(seed.fold) > 1e-3 * float(np.abs(seed.fold).max())
    D = np.array(sorted(_pivots(N, has_t if has_t.any() else moving)), dtype=np.intp)
    if has_t[D].all():
        return SheetDrive(D, rs.target[D], "file")
    return branch_drive(seed, D)


def curve_drive(rs: RigidSheet, seed: Seed) -> SheetDrive | None:
    """A drive through the states of ``seed.curve`` (the rigid motion found from the file's
    folded state back to the seed) to the file's folded state at t = 1, or None where no
    choice of driving creases fixes the sheet all along it.

    The driving creases are the set, among the DOF pivot creases of the null space at each
    state of the curve (preferring creases with targets), that fixes the motion best all
    along it: the largest smallest singular value of the null-space rows N[D] over the
    curve's states (those that do not fix it at every state are out). How well they fix it
    matters in MuJoCo, whose servos lag: on the n = 6 lattice's export, pattern 13, the
    pivots at the folded state (0.08 by that measure) let the sheet cross a singularity of
    the followers 0.3 s into the ramp and leave its branch by 2°, and the best set (0.27)
    reaches the target 0.0002° from the path follower. The waypoints are the curve's states,
    at fold parameters proportional to the driving creases' distance travelled (flat at 0,
    the seed at the first waypoint)."""
    curve = seed.curve
    if curve is None or len(curve) < 2:
        return None
    has_t = np.isfinite(rs.target)
    Ns = [null_space(rs, x) for x in curve]
    if any(N.shape[1] != Ns[0].shape[1] or N.shape[1] == 0 for N in Ns):
        return None
    cands = {tuple(sorted(_pivots(N, has_t))) for N in Ns}

    def worst(D: tuple[int, ...]) -> float:
        return min(float(np.linalg.svd(N[list(D)], compute_uv=False)[-1]) for N in Ns)

    ranked = sorted(cands, key=worst, reverse=True)
    D = next(
        (
            np.array(c, dtype=np.intp)
            for c in ranked
            if all(_fixes(rs, x, np.array(c)) for x in curve)
        ),
        None,
    )
    if D is None:
        return None
    W = curve[:, D].copy()
    # The last waypoint is the file's state: its own values, where it gives them (the curve
    # ends at the closed state nearest the file's, which its rounding may move slightly).
    W[-1] = np.where(has_t[D], rs.target[D], W[-1])
    legs = np.concatenate([[np.linalg.norm(W[0])], np.linalg.norm(np.diff(W, axis=0), axis=1)])
    T = np.cumsum(legs) / legs.sum()
    return SheetDrive(
        D,
        W[-1].copy(),
        "file",
        f"no straight drive from flat to the pattern's folded state (its target fold angles, "
        f"a FOLD file's edges_foldAngle) keeps every crease's sign; the drive follows, through "
        f"{len(W) - 1} waypoints, a rigid motion with every sign found from that state back "
        "to flat",
        T[:-1].copy(),
        W[:-1].copy(),
    )


def curve_seed(rs: RigidSheet, eps: float = SEED_EPS) -> Seed | None:
    """A seed reached from the file's folded state along a curve (:func:`_descend_curved`),
    with that curve, or None (no folded state in the file, or no such curve)."""
    known = _known_fold(rs)
    curve = _descend_curved(rs, known, eps) if known is not None else None
    if curve is None:
        return None
    return Seed(curve[0], closure_error(rs, curve[0]), curve)


def _fixes(rs: RigidSheet, rho: Array, D: NDArray[np.intp]) -> bool:
    """Whether holding the creases D fixes the sheet's motion at ``rho``: the followers'
    Jacobian has full column rank, at the rank tolerance that counts the DOF (near flat the
    n = 20 lattice's smallest such σ are ~3e-8 of the largest, and still fix it)."""
    _, J = closure_dense(rs, rho)
    others = np.setdiff1d(np.arange(rs.n_creases), D)
    sv = np.linalg.svd(J[:, others], compute_uv=False)
    return bool(sv.size == len(others) and sv[-1] > RANK_RTOL * max(float(sv[0]), 1e-300))


def branch_drive(seed: Seed, D: NDArray[np.intp], note: str = "") -> SheetDrive:
    """Driving creases D along the seed's own direction, the largest reaching 180° at t = 1
    (the seed is on this drive's line by construction)."""
    scale = math.pi / float(np.abs(seed.fold[D]).max())
    return SheetDrive(D, seed.fold[D] * scale, "branch", note)


def user_drive(rs: RigidSheet, seed: Seed, spec: dict[str, float]) -> SheetDrive:
    """Driving creases named by the user {name: target [rad]}: as many as the DOF, independent,
    and with targets of the branch's signs."""
    N = null_space(rs, seed.fold)
    d = N.shape[1]
    D = np.array([rs.crease_index(k) for k in spec], dtype=np.intp)
    names_ = ", ".join(spec)
    if len(D) != d:
        raise OrigamiError(
            f"the pattern has {d} DOF on this branch: give {d} driving crease(s), got "
            f"{len(D)} ({names_})"
        )
    s = np.linalg.svd(N[D], compute_uv=False)
    if s.min() < 1e-6 * max(s.max(), 1e-300):
        raise OrigamiError(
            f"driving creases {names_} are dependent: fixing them does not fix the sheet's "
            "motion (pick creases that move independently)"
        )
    targets = np.array(list(spec.values()), dtype=float)
    if d == 1:
        c = int(D[0])
        if targets[0] * seed.fold[c] <= 0:
            kind = "valley (> 0)" if seed.fold[c] > 0 else "mountain (< 0)"
            raise OrigamiError(
                f"crease {rs.names[c]} folds {kind} on this branch; its target "
                f"{math.degrees(targets[0]):g}° has the other sign"
            )
    return SheetDrive(D, targets, "user")


def pivot_drive(
    rs: RigidSheet, targets: Array | None = None, source: str = "pivots", note: str = ""
) -> SheetDrive:
    """The sheet's pivots (:func:`~.pivots.sheet_pivots`) as its drive: each gap closing by
    ``targets`` (P,) [rad] at t = 1, or, by default, every gap closing together to zero (the
    symmetric drive: gaps coupled, equal targets = their flat gaps, which must be equal)."""
    piv = sheet_pivots(rs)
    if not len(piv):
        raise OrigamiError("the sheet declares no pivots (base plates sharing one vertex)")
    if targets is None:
        if np.ptp(piv.flat) > 1e-9:
            raise OrigamiError(
                "a coupled pivot drive needs equal gaps at flat, got "
                f"{np.degrees(piv.flat).round(6).tolist()}°"
            )
        note = note or (
            "the pivots' gaps close together from flat (coupled: one servo drives them all; "
            "targets are gap closings, each gap = its flat angle minus the closing)"
        )
        return SheetDrive(
            np.zeros(0, dtype=np.intp), piv.flat.copy(), source, note, pivots=piv, coupled=True
        )
    tgt = np.asarray(targets, dtype=float)
    if tgt.shape != (len(piv),) or not (np.isfinite(tgt).all() and (tgt > 0).all()):
        raise OrigamiError(
            f"a pivot drive takes {len(piv)} positive gap closings, got {np.shape(tgt)}"
        )
    return SheetDrive(np.zeros(0, dtype=np.intp), tgt, source, note, pivots=piv)
