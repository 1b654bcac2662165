"""The n² lattice through the one simulation, under the names its own simulation had.

The lattice is one crease pattern among others: :func:`simulate` folds its sheet
(:func:`origami_sim.patterns.trilattice.lattice_sheet`) through
:func:`~origami_sim.kinematics.mechanism.mechanism_of` (its pivots as the drive, coupled for the
symmetric drive; its closed form as the reference) and
:func:`origami_sim.sim.sheet.simulate_sheet`, as ``origami-sim simulate --plates`` does, and
returns that run's :class:`~origami_sim.sim.sheet.SheetSimResult` (θ along it: ``gap``). The
lattice's own model builder and simulation, which folded the same mechanism a second way, are
gone (0.2); this module keeps the old entry point and constants for a release.
"""

from __future__ import annotations

import math
from typing import Any

from origami_sim.errors import OrigamiError
from origami_sim.kinematics.mechanism import lattice_mechanism_of
from origami_sim.model.description import from_sheet
from origami_sim.model.mjcf import Physical
from origami_sim.patterns.trilattice import (
    THETA_FLAT,
    Drive,
    check_drive,
    check_n,
    check_pattern,
)
from origami_sim.sim.sheet import SheetSimResult, simulate_sheet
from origami_sim.sim.stepping import (
    BRANCH_TOL,
    CREASE_LIMIT_TOL,
    CROSS_CHECK_TOL,
    GRAVITY_PROBE_STEP,
    LOCK_LAG,
    LOCK_SPEED,
    LOCK_TIME,
    LOOP_DIVERGED,
    SETTLE_MAX,
    SETTLE_SPEED,
    SETTLE_TOL,
    SKIP_MAX,
    STOP_REASONS,
    StopReason,
    unstable_hold,
)

__all__ = [
    "BRANCH_TOL", "CREASE_LIMIT_TOL", "CROSS_CHECK_TOL", "GRAVITY_PROBE_STEP",
    "LOCK_LAG", "LOCK_SPEED", "LOCK_TIME", "LOOP_DIVERGED", "SETTLE_MAX", "SETTLE_SPEED",
    "SETTLE_TOL", "SKIP_MAX", "STOP_REASONS", "StopReason", "fold_target", "simulate",
    "unstable_hold",
]  # fmt: skip


def simulate(
    n: int,
    pattern: int = 0,
    drive: Drive = "symmetric",
    theta_end: float | None = None,
    *,
    phys: Physical | None = None,
    **kw: Any,
) -> SheetSimResult:
    """Fold the n² lattice's ``pattern`` from home (θ = 58°) to the driving angle
    ``theta_end`` [rad] (default: the end of its folding range, as the job's) with ``drive``
    ("symmetric": one servo, the gaps coupled; "free": a servo per pivot, equal targets), in
    the one simulation; ``kw`` as :func:`~origami_sim.sim.sheet.simulate_sheet` takes them
    (rate, duration, settle, sample_dt, stop_on_contact, on_sample, qvel_noise, rng)."""
    n = check_n(n)
    pattern = check_pattern(n, pattern)
    drive = check_drive(drive)
    if phys is not None and not isinstance(phys, Physical):
        raise OrigamiError(f"phys must be a Physical, got {type(phys).__name__}")
    phys = (phys or Physical()).resolve(n * n)
    mech = lattice_mechanism_of(n, pattern, phys.fold_limit, drive)
    desc = from_sheet(mech)
    t_end = fold_target(desc, theta_end)
    return simulate_sheet(mech, t_end=t_end, phys=phys, desc=desc, **kw)


def fold_target(desc: Any, theta_end: float | None, what: str = "theta_end") -> float | None:
    """The fold parameter t at the driving angle ``theta_end`` [rad] (θ = 60° − t · 60°, the
    pivots' mean gap), checked against the lattice's own home (``desc``: its model's
    SheetDescription; the home lies nearer flat than 58° where the range is short, n ≥ 15);
    None stays None (the run's default end). ``what`` names the value in the error."""
    if theta_end is None:
        return None
    home = THETA_FLAT * (1.0 - desc.home_t)
    if not (math.isfinite(theta_end) and 0.0 <= theta_end <= home + 1e-9):
        raise OrigamiError(
            f"{what} must be in [0, {math.degrees(home):.2f}] degrees (the run starts folded at "
            f"{math.degrees(home):.2f}°; nearer flat the sheet is at a bifurcation point), got "
            f"{math.degrees(theta_end):g}"
        )
    return 1.0 - theta_end / THETA_FLAT
