"""Path following: the branch followed along the drive to the end of its range (target,
crease limit, self-intersection, lock, a crease back at flat), the motion basis, and the
reference fold angles at measured driving values."""

from __future__ import annotations

import math

import numpy as np

from origami_sim.errors import OrigamiError
from origami_sim.kinematics.contact import (
    DEFAULT_FOLD_LIMIT,
)
from origami_sim.kinematics.rigid.branch import find_branch
from origami_sim.kinematics.rigid.drive import Seed, SheetDrive, SheetPath, _against
from origami_sim.kinematics.rigid.drives import default_drive
from origami_sim.kinematics.rigid.newton import _Follower, _PivotFollower, follower
from origami_sim.kinematics.rigid.poses import (
    DISTANT_MAX_PLATES,
    distant_intersections,
    self_intersections,
)
from origami_sim.kinematics.rigid.structure import Array, RigidSheet

#: Largest crease-angle change between two path points [rad] (samples stay dense).
MAX_STEP_ANGLE = math.radians(5.0)

END_REASONS = ("target", "crease_limit", "self_intersection", "lock", "crease_flat")


def follow(
    rs: RigidSheet,
    drive: SheetDrive | None = None,
    seed: Seed | None = None,
    fold_limit: float = DEFAULT_FOLD_LIMIT,
    t_end: float = 1.0,
    min_step: float = 1e-9,
    cross_flat: bool = False,
) -> SheetPath:
    """Follow the assignment's branch from near flat along ``drive`` (default
    :func:`default_drive`) to ``t_end`` or the end of the motion (module docstring).
    ``cross_flat``: an assigned crease may pass flat and fold on with the other sign (a
    producer whose assignment labels its branch near flat only: the n² lattice, whose
    patterns are named by their signs out of flat); else the motion ends there."""
    seed = find_branch(rs) if seed is None else seed
    drive = default_drive(rs, seed) if drive is None else drive
    seed, t = _on_the_drive(rs, drive, seed)
    fol = follower(rs, drive)
    x = fol.solve(seed.fold, drive.at(t))
    if x is None:  # pragma: no cover - the seed is on the ray
        raise OrigamiError("the path follower could not start from the branch seed")
    ts, xs = [t], [x]
    h = 0.02
    reason, detail = "target", "reached the targets"
    while t < t_end - 1e-15:
        if len(ts) >= 2 and ts[-1] > ts[-2]:
            # Secant predictor from the last two points: no factorisation (the corrector's
            # Newton iterations are where the time goes).
            tau = (xs[-1] - xs[-2]) / (ts[-1] - ts[-2])
        else:
            got = fol.tangent(x, drive.slope(t))
            if got is None:
                reason, detail = "lock", "the followers' Jacobian is singular"
                break
            tau = got[0]
        h = min(h, t_end - t, MAX_STEP_ANGLE / max(float(np.abs(tau).max()), 1e-12))
        turn = drive.corners(t + 1e-12, t + h)
        if turn.size:  # a path point at each of the drive's corners
            h = float(turn[0]) - t
        y = fol.solve(_predict(ts, xs, x, tau, t, h), drive.at(t + h))
        if y is None:
            h /= 2
            if h < min_step:
                reason = "lock"
                detail = f"the drive cannot advance past t = {t:.6f}: the branch turns back"
                break
            continue
        hit = _range_end(rs, y, fold_limit, cross_flat)
        if hit is not None:
            end = (
                _at_the_limit(rs, fol, t, x, y, fold_limit, cross_flat)
                if hit[0] == "crease_limit"
                else None
            )
            if end is None:
                end = _bisect_end(rs, fol, t, x, h, tau, fold_limit, cross_flat)
            ts.append(end[0])
            xs.append(end[1])
            reason, detail = hit
            break
        t += h
        x = y
        ts.append(t)
        xs.append(x)
        h *= 1.5
    return SheetPath(np.array(ts), np.array(xs), drive, reason, detail, seed)


def _on_the_drive(rs: RigidSheet, drive: SheetDrive, seed: Seed) -> tuple[Seed, float]:
    """The seed moved onto the drive's first segment (where it is not on it already) and its
    fold parameter there. Refuses a drive that cannot start: a zero target on an assigned
    crease, targets whose signs the branch does not take."""
    if drive.pivots is not None:
        return _on_the_pivot_drive(rs, drive, seed)
    D, tgt = drive.creases, drive.first  # out of flat: along the first segment
    # A zero target holds an unassigned crease flat; an assigned one must fold.
    zero = tgt == 0
    if zero.all() or (rs.mv[D[zero]] != 0).any():
        c = int(D[np.nonzero(zero)[0][0]])
        raise OrigamiError(
            f"driving crease {rs.names[c]} has a zero target; pick creases that fold on this "
            "branch (--drive-crease)"
        )
    nz = ~zero
    ratios = seed.fold[D[nz]] / tgt[nz]
    held_flat = bool(np.all(np.abs(seed.fold[D[zero]]) <= 1e-12))
    # A seed already on the drive's line (a branch drive is built from it) starts as it is.
    if ratios[0] <= 0 or not held_flat or not np.allclose(ratios, ratios[0], rtol=1e-9):
        seed = find_branch(rs, ray=(D, tgt), start=seed.fold)
        ratios = seed.fold[D[nz]] / tgt[nz]
        if (ratios <= 0).any():
            raise OrigamiError(
                "the driving creases' targets have signs that the branch does not take"
            )
    return seed, float(np.mean(ratios))


def _on_the_pivot_drive(rs: RigidSheet, drive: SheetDrive, seed: Seed) -> tuple[Seed, float]:
    """A pivot drive's start: the seed's state with its gaps moved onto the drive's line at
    the seed's mean closing (a Newton solve: the seed is near flat on the branch), checked to
    keep every crease's sign."""
    tgt = drive.first
    if not (np.isfinite(tgt).all() and (tgt > 0).all()):
        raise OrigamiError(
            f"a pivot drive closes every gap: its targets must be positive, got {tgt.tolist()}"
        )
    closing = drive.read(rs, seed.fold)
    t = float(np.mean(closing / tgt))
    if t <= 0:
        raise OrigamiError("the branch seed opens the pivots' gaps: it is not on this drive")
    x = follower(rs, drive).solve(seed.fold, drive.at(t))
    if x is None or _against(rs, x).size:
        raise OrigamiError(
            "no state of the branch near its seed has the pivot drive's gaps "
            f"(closings {np.degrees(closing).round(4).tolist()}° against targets in the ratio "
            f"{(tgt / tgt.max()).round(4).tolist()})"
        )
    return Seed(x, seed.residual, seed.curve), t


def _predict(ts: list[float], xs: list[Array], x: Array, tau: Array, t: float, h: float) -> Array:
    """The corrector's starting guess at t + h: quadratic extrapolation through the last three
    path points where there are three (the corrector then needs one or two Newton steps, each a
    factorisation, instead of two or three), else the tangent step from ``x``."""
    if len(ts) >= 3 and ts[-1] > ts[-2] > ts[-3]:
        t0_, t1_, t2_ = ts[-3], ts[-2], ts[-1]
        tn = t + h
        l0 = (tn - t1_) * (tn - t2_) / ((t0_ - t1_) * (t0_ - t2_))
        l1 = (tn - t0_) * (tn - t2_) / ((t1_ - t0_) * (t1_ - t2_))
        l2 = (tn - t0_) * (tn - t1_) / ((t2_ - t0_) * (t2_ - t1_))
        return l0 * xs[-3] + l1 * xs[-2] + l2 * xs[-1]
    return x + h * tau


def _range_end(
    rs: RigidSheet, y: Array, fold_limit: float, cross_flat: bool = False
) -> tuple[str, str] | None:
    """(reason, detail) where the state ``y`` is past the end of the motion, else None."""
    back = _against(rs, y) if not cross_flat else np.zeros(0, dtype=np.intp)
    if back.size:
        c = int(back[0])
        return "crease_flat", (
            f"crease {rs.names[c]} ({'M' if rs.mv[c] < 0 else 'V'}) returns to flat: past "
            "it the sheet would fold it against its assignment"
        )
    peak = np.abs(y)
    if peak.max() >= fold_limit:
        c = int(np.argmax(peak))
        return "crease_limit", (
            f"crease {rs.names[c]} reaches the plates' fold limit ±{math.degrees(fold_limit):.2f}°"
        )
    pairs = self_intersections(rs, y)
    if len(pairs):
        a, b = (int(p) for p in pairs[0])
        return "self_intersection", f"plates p{a} and p{b}, which share a vertex, meet"
    if rs.n_plates <= DISTANT_MAX_PLATES:
        far = distant_intersections(rs, y)
        if len(far):
            a, b = (int(p) for p in far[0])
            return "self_intersection", f"plates p{a} and p{b} (no vertex in common) meet"
    return None


def _at_the_limit(
    rs: RigidSheet,
    fol: _Follower | _PivotFollower,
    t: float,
    x: Array,
    y: Array,
    fold_limit: float,
    cross_flat: bool = False,
) -> tuple[float, Array] | None:
    """(t, state) where the crease that passed the fold limit in ``y`` reaches it exactly:
    Newton on t along the path from ``x`` at ``t`` (few solves); None where that does not
    land on the limit with nothing else ended (the bisection then finds the end)."""
    c = int(np.argmax(np.abs(y)))
    tc, xc = t, x
    for _ in range(6):
        got = fol.tangent(xc, fol.drive.slope(tc))
        if got is None:
            break
        dt = (fold_limit - abs(xc[c])) / max(abs(got[0][c]), 1e-12)
        z = fol.solve(xc + dt * got[0], fol.drive.at(tc + dt))
        if z is None:
            break
        tc, xc = tc + dt, z
        if abs(abs(xc[c]) - fold_limit) < 1e-12:
            break
    on_limit = abs(abs(xc[c]) - fold_limit) < 1e-9
    if (_range_end(rs, xc, fold_limit, cross_flat) is None or on_limit) and float(
        np.abs(xc).max()
    ) <= fold_limit + 1e-9:
        return tc, xc
    return None


def _bisect_end(
    rs: RigidSheet,
    fol: _Follower | _PivotFollower,
    t: float,
    x: Array,
    h: float,
    tau: Array,
    fold_limit: float,
    cross_flat: bool = False,
) -> tuple[float, Array]:
    """(t, state) of the last state before the end of the motion in (t, t + h], by bisection
    to 1e-9 in t."""
    lo, hi, xlo = t, t + h, x
    while hi - lo > 1e-9 * max(1.0, hi):
        mid = 0.5 * (lo + hi)
        z = fol.solve(xlo + (mid - lo) * tau, fol.drive.at(mid))
        if z is None:
            break
        if _range_end(rs, z, fold_limit, cross_flat) is None:
            lo, xlo = mid, z
        else:
            hi = mid
    return lo, xlo


def motion_basis(rs: RigidSheet, drive: SheetDrive, rho: Array) -> Array:
    """(C, d) how every crease moves per unit of each drive coordinate at ``rho``, a basis of
    the first-order motions: ∂ρ/∂ρ_D (identity rows on the driving creases), or ∂ρ/∂δ for a
    pivot drive."""
    fol = follower(rs, drive)
    if isinstance(fol, _PivotFollower):
        B = fol.basis(np.asarray(rho, dtype=float))
        if B is None:
            raise OrigamiError("the pivots' gaps do not fix the sheet's motion here (singular)")
        return B
    f = fol.factor(np.asarray(rho, dtype=float))
    if f is None:
        raise OrigamiError("the driving creases do not fix the sheet's motion here (singular)")
    lu, Jo, Jd = f
    d = len(drive.creases)
    T = np.zeros((rs.n_creases, d))
    T[drive.creases, np.arange(d)] = 1.0
    rhs = -np.asarray(Jo.T @ Jd if fol.dense else (Jo.T @ Jd).toarray())
    T[fol.others] = lu.solve(rhs) if d > 1 else lu.solve(rhs[:, 0])[:, None]
    return T


def reference_at(rs: RigidSheet, drive: SheetDrive, values: Array, guess: Array) -> Array | None:
    """The branch state with the drive's coordinates at ``values`` [rad] (the driving
    creases' fold angles, or a pivot drive's gap closings), from ``guess`` (a state of the
    branch): Newton directly, else along a straight line of drive values from the guess's
    (in more and more steps), or None where the branch has no such state."""
    fol = follower(rs, drive)
    guess = np.asarray(guess, float)
    values = np.asarray(values, float)
    x = fol.solve(guess, values)
    if x is not None:
        return x
    g0 = drive.read(rs, guess)
    for k in (4, 16, 64):
        y: Array | None = guess
        for s in np.linspace(0.0, 1.0, k + 1)[1:]:
            assert y is not None
            y = fol.solve(y, g0 + s * (values - g0))
            if y is None:
                break
        if y is not None:
            return y
    return None
