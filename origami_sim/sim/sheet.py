"""Fold any crease pattern in MuJoCo and check every measured fold angle against the path
follower.

:func:`simulate_sheet` starts at the model's ``home`` keyframe (a small fold on the branch of
the pattern's assignment), moves the driving creases' servo targets along the drive,
ρ_D(t) = t·targets, from home to ``t_end`` at a quasi-static rate, and every ``sample_dt``
measures from the plate bodies' poses alone: every crease's fold angle (tree hinges and
loop-closing creases alike, from the two plates' normals about the crease), the loop gap
(the largest distance between two plates' copies of one vertex) and plates that share only a
vertex intersecting. The kinematic reference at each sample is the branch state at the drive the
measurement reached (:meth:`SheetMechanism.make_reference`, a
:class:`~origami_sim.kinematics.reference.FoldReference`: the path follower with the driving
creases at their *measured* angles, or a producer's own, the n² lattice's closed form at the
measured pivot gaps), so the error is the physics' own, not the servo's lag.

Stop reasons (:data:`origami_sim.sim.stepping.STOP_REASONS`): "target", "contact",
"lock" (the drive stalls, or the branch has no state at the measured drive), "unsettled" (the
servo still closing in a second after the ramp), "left_branch"
(the measured angles are more than BRANCH_TOL from the branch's), "crease_limit",
"self_intersection", "diverged".
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import mujoco
import numpy as np
from numpy.typing import NDArray

from origami_sim.angles import angle_diff, max_angle_dist
from origami_sim.errors import OrigamiError
from origami_sim.kinematics import rigid
from origami_sim.kinematics.folding import SheetMechanism
from origami_sim.kinematics.geometry import crease_rates
from origami_sim.kinematics.reference import FoldReference
from origami_sim.model.description import SheetDescription, from_sheet
from origami_sim.model.mjcf import (
    Layout,
    Physical,
    compile_model,
    holding_ctrl,
    sheet_basis,
    sheet_qpos,
)
from origami_sim.patterns import names
from origami_sim.sim.stepping import (
    BRANCH_TOL,
    CROSS_CHECK_TOL,
    GRAVITY_PROBE_STEP,
    SKIP_MAX,
    CheckSkip,
    FoldLoop,
    LoopEnd,
    Ramp,
    Sample,
    StopReason,
    Timing,
    unstable_hold,
)

Array = NDArray[np.float64]

#: The default run stops this far (in the driving creases [rad]) before a lock and past a
#: range end where plates meet, as the lattice's does.
LOCK_STOP_MARGIN = math.radians(0.2)
DEFAULT_OVERSHOOT = math.radians(0.5)
#: The default ramp lasts at least this long [s]: a servo capped by the step cannot follow a
#: shorter one near a lock (the 81-plate lattice's default, 2.0° from home in 0.12 s at the
#: quasi-static rate, ran on past its target and 0.3° past the lock; over 1 s it stops at the
#: target, 0.010° from the closed form).
MIN_RAMP = 1.0


def quasi_static_rate(plates: int) -> float:
    """Default speed of the fastest driving crease [rad/s]: 30°/s up to 25 plates, then
    30°/s · 5/√plates (the lattice's rule with n = √plates)."""
    return math.radians(30.0) * min(1.0, 5.0 / math.sqrt(plates))


class SheetProbe:
    """Plate poses, fold angles, loop gap and intersections from body poses."""

    def __init__(
        self, model: mujoco.MjModel, desc: SheetDescription, layout: Layout, side: float
    ) -> None:
        self.rs = desc.mechanism.rigid
        self.body_ids = np.array([model.body(b).id for b in layout.bodies])
        self.unit = desc.unit
        self.side = side
        self.centres = layout.centres * desc.unit  # [file units]

    def poses(self, xpos: Array, xmat: Array) -> tuple[Array, Array]:
        """Plate poses (R (..., P, 3, 3), t (..., P, 3) [file units]) from body poses
        (..., P, 3), (..., P, 9)."""
        R = xmat.reshape(*xmat.shape[:-1], 3, 3)
        t = xpos * (self.unit / self.side) - np.einsum("...pij,pj->...pi", R, self.centres)
        return R, t

    def measure(self, xpos: Array, xmat: Array) -> tuple[Array, float]:
        """Fold angles (C,) [rad] and loop gap [plate sides]."""
        fold, loop = self.measure_many(xpos, xmat)
        return fold, float(loop)

    def measure_many(self, xpos: Array, xmat: Array) -> tuple[Array, Array]:
        """Fold angles (..., C) [rad] and loop gaps (...) [plate sides] from body poses
        (..., P, 3), (..., P, 9)."""
        R, t = self.poses(xpos, xmat)
        fold = rigid.fold_angles_from_positions(self.rs, R)
        return fold, rigid.loop_gaps_of_poses(self.rs, R, t) / self.unit

    def fold_rates(self, xpos: Array, xmat: Array, cvel: Array) -> Array:
        """(..., C) fold-angle velocities [rad/s] from body poses and MuJoCo's cvel
        (..., P, 6) (:func:`~origami_sim.kinematics.geometry.crease_rates`)."""
        left, right = self.rs.crease_plates[:, 0], self.rs.crease_plates[:, 1]
        return crease_rates(xmat, cvel, left, right, self._crease_dir)

    @cached_property
    def _crease_dir(self) -> Array:
        """(C, 3) unit crease directions a -> b in the flat sheet (plate frames at home)."""
        X = self.rs.vertices3
        e = X[self.rs.crease_ends[:, 1]] - X[self.rs.crease_ends[:, 0]]
        return np.asarray(e / np.linalg.norm(e, axis=1, keepdims=True))

    def intersecting(self, xpos: Array, xmat: Array) -> NDArray[np.intp]:
        return rigid.self_intersections_of_poses(self.rs, *self.poses(xpos, xmat))


@dataclass
class SheetSimResult:
    """A simulated fold of a crease pattern, measured and cross-checked.

    Attributes:
        time: (k,) sample times [s].
        fold: (k, C) measured fold angles [rad].
        reference: (k, C) the branch's fold angles at the measured drive [rad] (NaN where the
            branch has no state there), from the reference named ``reference_label``.
        loop_gap: (k,) [plate sides].
        ncontact: (k,) contacts.
        fold_param: (k,) the drive's fold parameter commanded.
        plate_poses: (k, P, 3, 3), (k, P, 3) measured plate poses [file units].
    """

    label: str
    crease_names: tuple[str, ...]
    driving: tuple[str, ...]
    stop_reason: StopReason
    stop_detail: str
    time: Array
    fold: Array
    reference: Array
    loop_gap: Array
    ncontact: NDArray[np.int_]
    fold_param: Array
    t_start: float
    t_target: float
    steps: int
    wall_s: float
    sim_time: float
    fold_limit: float
    range_end: float
    range_end_reason: str
    plates: int
    contact_plates: tuple[str, str] | None = None
    xml: str = field(repr=False, default="")
    poses_R: Array = field(repr=False, default_factory=lambda: np.zeros((0, 0, 3, 3)))
    poses_t: Array = field(repr=False, default_factory=lambda: np.zeros((0, 0, 3)))
    #: :func:`sheet_gravity_stiffness` at home (NaN without gravity): unstable >= 1.
    gravity_stiffness: float = float("nan")
    #: What ``reference`` is ("path follower", "closed form").
    reference_label: str = "path follower"
    #: A pivot drive's gaps: (k,) their mean at every sample, and at the fold parameter
    #: commanded last [rad] (the lattice's θ); empty / NaN for a crease drive.
    gap: Array = field(repr=False, default_factory=lambda: np.zeros(0))
    gap_target: float = float("nan")
    #: The producer's own keys for the summary (the lattice's ``n``, ``pattern``, ``drive``).
    producer: dict[str, Any] = field(default_factory=dict)
    #: (k,) the drive shift each sample's reference was refitted by within the measurement's
    #: uncertainty [rad] (0: at the measured drive; FoldReference.refit), and (k,) the largest
    #: |error| at the measured drive itself [rad] (inf where the reference has no state there).
    drive_shift: Array = field(repr=False, default_factory=lambda: np.zeros(0))
    error_at_measured: Array = field(repr=False, default_factory=lambda: np.zeros(0))

    @property
    def contact_theta(self) -> float | None:
        """A pivot drive's mean gap at the first sample with a contact [rad] (the lattice's
        θ there), or None (no contact, or a crease drive)."""
        hit = np.nonzero(self.ncontact > 0)[0]
        return float(self.gap[hit[0]]) if hit.size and self.gap.size else None

    @property
    def error(self) -> Array:
        """(k, C) measured - reference [rad]."""
        return angle_diff(self.fold, self.reference)

    @property
    def max_error_per_crease(self) -> Array:
        err = np.abs(self.error)
        ok = np.isfinite(err).all(axis=1)
        return err[ok].max(axis=0) if ok.any() else np.full(err.shape[1], np.nan)

    @property
    def max_fold_angle_error(self) -> float:
        e = self.max_error_per_crease
        return float(np.nanmax(e)) if np.isfinite(e).any() else math.nan

    def summary(self) -> dict[str, Any]:
        """The ``origami-sim simulate --fold F --json`` object (the lattice's keys where they
        apply)."""
        deg = math.degrees

        def fin(x: float) -> float | None:
            return x if math.isfinite(x) else None

        has_state = np.isfinite(self.error_at_measured)
        gaps = (
            {
                "theta_start_deg": deg(float(self.gap[0])),
                "theta_end_deg": deg(float(self.gap[-1])),
                "theta_target_deg": fin(deg(self.gap_target)),
            }
            if self.gap.size
            else {}
        )
        return {
            "pattern": self.label,
            **self.producer,
            **gaps,
            "plates": self.plates,
            "creases": len(self.crease_names),
            "driving_creases": list(self.driving),
            "fold_start": self.t_start,
            "fold_target": self.t_target,
            "fold_end": float(self.fold_param[-1]),
            "stop_reason": self.stop_reason,
            "stop_detail": self.stop_detail,
            "contact_plates": None if self.contact_plates is None else list(self.contact_plates),
            "reference": self.reference_label,
            "max_fold_angle_error_deg": fin(deg(self.max_fold_angle_error)),
            "max_fold_angle_error_per_crease_deg": {
                c: fin(deg(float(e)))
                for c, e in zip(self.crease_names, self.max_error_per_crease, strict=True)
            },
            "max_loop_gap": float(self.loop_gap.max()),
            "max_fold_angle_deg": deg(float(np.abs(self.fold[-1]).max())),
            "fold_limit_deg": deg(self.fold_limit),
            "range_end_fold": self.range_end,
            "range_end_reason": self.range_end_reason,
            "steps": self.steps,
            "sim_time_s": self.sim_time,
            "wall_s": self.wall_s,
            "steps_per_s": self.steps / self.wall_s if self.wall_s > 0 else None,
            "gravity_to_servo_stiffness": fin(self.gravity_stiffness),
            "max_fold_angle_error_at_measured_gaps_deg": fin(
                deg(float(np.max(self.error_at_measured, initial=0.0, where=has_state)))
            ),
            "max_gap_shift_rad": float(np.max(self.drive_shift, initial=0.0)),
        }


class _SheetWatch:
    """A crease pattern for the fold loop: samples from body poses (the drive = the driving
    creases' fold angles), vertex-pair intersections, and the branch check against the
    mechanism's reference (:meth:`SheetMechanism.make_reference`: the producer's own, the
    lattice's closed form, else the path follower at the measured driving creases)."""

    def __init__(self, mech: SheetMechanism, probe: SheetProbe, home: Array) -> None:
        self.mech, self.probe = mech, probe
        self.ref = mech.make_reference(home)
        self.crease_names = mech.names
        self.plate_names = tuple(f"p{p}" for p in range(mech.rigid.n_plates))
        self.drive, self.rs = mech.drive, mech.rigid
        self._cache: tuple[bytes, Array] | None = None
        self._sampled: tuple[bytes, Sample] | None = None
        # A reference that batches (the closed form) is asked for every sample after the
        # run, and in the loop only where the branch check needs it (CheckSkip, the
        # lattice's own loop's rule); the path follower at every sample, in order.
        self.batched = self.ref.batched
        self._skip = CheckSkip(BRANCH_TOL, SKIP_MAX)

    def reference(self, fold: Array) -> Array:
        """(C,) the reference's fold angles at the drive ``fold`` reached (NaN: none)."""
        key = fold.tobytes()
        if self._cache is not None and self._cache[0] == key:
            return self._cache[1]
        ref = self.ref.at(fold)
        out = np.full(len(fold), np.nan) if ref is None else ref
        self._cache = (key, out)
        return out

    def sample(self, xpos: Array, xmat: Array) -> Sample:
        # The loop samples right after the caller's record() of the same state: measure once.
        key = xpos.tobytes() + xmat.tobytes()
        if self._sampled is not None and self._sampled[0] == key:
            return self._sampled[1]
        fold, loop = self.probe.measure(xpos, xmat)
        piv = self.drive.pivots
        if piv is None:
            drive = self.drive.read(self.rs, fold)
        else:  # the gaps of the measured poses, not placed again from the fold angles
            drive = rigid.gap_closing_of_poses(self.rs, *self.probe.poses(xpos, xmat), piv)
        out = Sample(fold, drive, loop)
        self._sampled = (key, out)
        return out

    def intersecting(self, xpos: Array, xmat: Array) -> tuple[int, int] | None:
        hit = self.probe.intersecting(xpos, xmat)
        return (int(hit[0][0]), int(hit[0][1])) if len(hit) else None

    def record_reference(self, fold: Array) -> Array | None:
        """The reference a sample keeps: now, or None where it is asked after the run."""
        return None if self.batched else self.reference(fold)

    def references(self, folds: Array, kept: list[Array | None]) -> Array:
        """(k, C) every sample's reference: those kept, the others in one batch."""
        if not self.batched:
            return np.array(kept).reshape(folds.shape)
        return np.asarray(self.ref.at_all(folds)).reshape(folds.shape)

    def off_branch(self, s: Sample) -> tuple[StopReason, str] | None:
        if self.batched and self._skip.may_wait(s.fold):
            return None
        off, dist = self._check(s)
        self._skip.checked(s.fold, dist)
        return off

    def _check(self, s: Sample) -> tuple[tuple[StopReason, str] | None, float]:
        """The branch check at a sample and the state's distance to the branch [rad]."""
        ref = self.reference(s.fold)
        if not np.isfinite(ref).all():
            return ("lock", f"the drive passed the end of the branch at {self.where(s)}"), math.inf
        dist = max_angle_dist(s.fold, ref)
        if dist > BRANCH_TOL:
            # Far at the measured drive: is it off the branch, or is the drive's reading
            # ill conditioned here (the reference's own distance, which may refit the drive)?
            dist = self.ref.distance(s.fold)
        if dist > BRANCH_TOL:
            return (
                "left_branch",
                f"the sheet left its branch at {self.where(s)} (fold angles "
                f"{math.degrees(dist):.1f}° from the branch's at the measured drive, loop gap "
                f"{s.loop:.1e})",
            ), dist
        return None, dist

    def where(self, s: Sample) -> str:
        return self.drive.describe(self.rs, s.drive)


def sheet_gravity_stiffness(
    model: mujoco.MjModel,
    layout: Layout,
    desc: SheetDescription,
    start: Array,
    hold: Array,
) -> float:
    """How much faster the sheet's weight loads its driving creases than their servos resist,
    at home (dimensionless; the hold is unstable >= 1). NaN where the branch has no state a
    probe step away.

    Servo i pushes kp_i·(q*_i + h_i - q_i), h the offset holding the home state against the
    weight; a small move δ of the driving creases leaves the restoring torques
    -diag(kp)·(I + H)·δ with H = ∂h/∂q, the hold's Jacobian (its columns from the branch's
    states one GRAVITY_PROBE_STEP along each driving crease). diag(kp)·H is the weight's
    stiffness, symmetric, so the hold is stable exactly when every eigenvalue of -H is below 1:
    the largest is returned. (With several drives the unstable motion need not be the
    ramp's: the n = 5 lattice read back from FOLD raises two driving creases and lowers two.)
    """
    mech = desc.mechanism
    drive = mech.drive
    home = desc.home_fold
    u0 = drive.controls(drive.read(mech.rigid, home))
    A = len(u0)
    H = np.zeros((A, A))
    for i in range(A):
        for step in (GRAVITY_PROBE_STEP, -GRAVITY_PROBE_STEP):
            u = u0.copy()
            u[i] += step
            st = mech.reference(drive.control_map @ u, home)  # coupled: in their ratio
            if st is not None:
                break
        else:
            return float("nan")
        h = holding_ctrl(
            model,
            layout,
            sheet_qpos(model, layout, st, mech.rigid),
            sheet_basis(model, layout, desc, st),
        )
        H[:, i] = (h - hold) / step
    return float(np.linalg.eigvals(-H).real.max())


def _fold_end(mech: SheetMechanism, home_t: float, t_end: float | None) -> float:
    """The fold parameter to reach: the caller's, checked, else just before a lock, at a
    target or where a crease returns to flat, else just past the range end (plates meet)."""
    path, speed_per_t = mech.path, mech.drive.speed
    if t_end is None:
        if path.end_reason == "lock":
            # Before the lock by the margin, or by a quarter of the way from home where the
            # lock is nearer than that (the n = 20 lattice: 0.14° from its home).
            margin = min(LOCK_STOP_MARGIN / speed_per_t, 0.25 * max(path.end_t - home_t, 0.0))
            t_end = path.end_t - margin
        elif path.end_reason in ("target", "crease_flat"):
            # Nothing physical stops the sheet where a crease returns to flat: stop there.
            t_end = path.end_t
        else:
            t_end = path.end_t + DEFAULT_OVERSHOOT / speed_per_t
    t_end = float(t_end)
    if home_t - 1e-9 <= t_end < home_t:  # home itself, through a conversion's rounding
        t_end = home_t
    # Up to the drive's targets (t = 1) or just past the end of the motion, whichever is
    # farther: a drive commanded past a lock or where plates meet stalls there, and the run
    # says so (the lattice's lock test).
    hi = max(path.end_t + 2 * DEFAULT_OVERSHOOT / speed_per_t, 1.0)
    if not (math.isfinite(t_end) and home_t <= t_end <= hi):
        raise OrigamiError(
            f"the fold parameter to reach must be in [{home_t:.4f}, {hi:.4f}] (from home "
            f"to the drive's targets or just past the end of the motion), got {t_end:g}"
        )
    return t_end


class _SheetRecord:
    """What a crease-pattern run keeps at each sample: time, fold angles and their reference,
    loop gap, contacts, fold parameter and the plates' poses."""

    def __init__(self) -> None:
        self.ts: list[float] = []
        self.folds: list[Array] = []
        self.refs: list[Array | None] = []
        self.gaps: list[float] = []
        self.ncons: list[int] = []
        self.params: list[float] = []
        self.Rs: list[Array] = []
        self.tvecs: list[Array] = []
        self.drives: list[Array] = []  # the drive as measured (a pivot's from the poses)

    def add(
        self,
        time: float,
        s: Sample,
        ref: Array | None,
        ncon: int,
        param: float,
        pose: tuple[Array, Array],
    ) -> None:
        self.ts.append(time)
        self.folds.append(s.fold)
        self.refs.append(ref)
        self.gaps.append(s.loop)
        self.ncons.append(ncon)
        self.params.append(param)
        self.Rs.append(pose[0].copy())
        self.tvecs.append(pose[1].copy())
        self.drives.append(s.drive)


def _sheet_ramp(
    mech: SheetMechanism,
    desc: SheetDescription,
    model: mujoco.MjModel,
    layout: Layout,
    data: mujoco.MjData,
    t_end: float,
    rate: float,
    duration: float | None,
    settle: float,
    phys: Physical,
) -> Ramp:
    """The servo targets from home (``data`` at its home key) to the drive at ``t_end``, with
    the gravity hold moving from home's to the goal's; through the waypoints of a curved
    drive, t uniform in time."""
    drive = mech.drive
    act_jnt = [int(model.actuator(a).trnid[0]) for a in layout.actuators]
    start = np.array(data.qpos[model.jnt_qposadr[act_jnt]], dtype=float)
    hold = np.array(data.ctrl, dtype=float) - start
    goal = drive.controls(drive.at(t_end))
    # The gravity hold at the goal, where the branch has a state there.
    goal_state = mech.at(min(t_end, mech.path.end_t))
    hold_goal = holding_ctrl(
        model,
        layout,
        sheet_qpos(model, layout, goal_state, mech.rigid),
        sheet_basis(model, layout, desc, goal_state),
    )
    via = None
    if drive.via_t is None:
        span = float(np.abs(goal - start).max())
    else:
        # A curved drive (waypoints): the targets follow it, t uniform in time, so that its
        # fastest segment moves at the rate; home's servo offset fades out along the ramp.
        span = (t_end - desc.home_t) * drive.speed
        offset = start - drive.controls(drive.at(desc.home_t))
        t_home, t_span = desc.home_t, t_end - desc.home_t

        def via(frac: float) -> Array:
            return drive.controls(drive.at(t_home + t_span * frac)) + offset * (1.0 - frac)

    ramp = duration if duration is not None else max(span / rate, MIN_RAMP)
    return Ramp(start, goal, hold, hold_goal, ramp, settle, via, span / ramp if ramp > 0 else 0.0)


def _fell_detail(mech: SheetMechanism, drives: list[Array], detail: str, stiff: float) -> str:
    """A stop's sentence where the sheet's weight beats its servos' hold (``stiff`` >= 1):
    which driving crease (or pivot) fell back, from the drive measured at the first and last
    samples (``drives``), and what to change."""
    first, last = drives[0], drives[-1]
    back = np.abs(last) < np.abs(first) - math.radians(0.01)
    fell = None
    if back.any():
        k = int(np.argmax(back))
        fell = (
            f"{mech.driving_names[k]} {math.degrees(first[k]):.2f}° -> {math.degrees(last[k]):.2f}°"
        )
    return unstable_hold(
        detail, stiff, fell, "--no-gravity or lighter plates (--density, --thickness)"
    )


def simulate_sheet(
    mech: SheetMechanism,
    *,
    t_end: float | None = None,
    rate: float | None = None,
    duration: float | None = None,
    settle: float = 0.1,
    phys: Physical | None = None,
    sample_dt: float = 0.005,
    stop_on_contact: bool = True,
    on_sample: Callable[[mujoco.MjModel, mujoco.MjData], None] | None = None,
    qvel_noise: float = 0.0,
    rng: np.random.Generator | None = None,
    desc: SheetDescription | None = None,
) -> SheetSimResult:
    """Fold ``mech`` from home to fold parameter ``t_end`` and cross-check every crease.

    Args:
        mech: the pattern, its branch and drive (its fold limit should be ``phys``'s).
        t_end: fold parameter to reach (default: just before a lock, just past a range end
            where plates meet, else the target 1); at least the home state's.
        rate: speed of the fastest driving crease's target [rad/s] (default
            :func:`quasi_static_rate`).
        duration: ramp time [s] (overrides ``rate``).
        settle: time held at the target [s].
        phys: physical parameters.
        sample_dt: measure every this much simulated time [s].
        stop_on_contact: stop at the first plate-plate contact.
        on_sample: called with (model, data) at each sample.
        qvel_noise: std of a Gaussian perturbation of the initial joint velocities [rad/s,
            m/s] (reset noise) >= 0, drawn from ``rng`` (default: seed 0); 0 starts at rest.
        desc: ``mech``'s model description, where the caller has built it already
            (default: :func:`from_sheet` of ``mech``).
    """
    if phys is not None and not isinstance(phys, Physical):
        raise OrigamiError(f"phys must be a Physical, got {type(phys).__name__}")
    rs = mech.rigid
    phys = (phys or Physical()).resolve(rs.n_plates)
    timing = Timing.checked(rate, duration, settle, sample_dt)
    if not (math.isfinite(qvel_noise) and qvel_noise >= 0):
        raise OrigamiError(f"qvel_noise must be a number >= 0 [rad/s], got {qvel_noise}")
    if desc is None:
        desc = from_sheet(mech)
    elif desc.mechanism is not mech:
        raise OrigamiError("desc must be the description of mech (from_sheet(mech))")
    t_end = _fold_end(mech, desc.home_t, t_end)
    spec, model, layout = compile_model(desc, phys)
    data = _home_data(model, qvel_noise, rng)
    probe = SheetProbe(model, desc, layout, phys.side)
    speed = quasi_static_rate(rs.n_plates) if timing.rate is None else timing.rate
    ramp = _sheet_ramp(
        mech, desc, model, layout, data, t_end, speed, timing.duration, timing.settle, phys
    )
    watch = _SheetWatch(mech, probe, desc.home_fold)
    stiff = (
        sheet_gravity_stiffness(model, layout, desc, ramp.start, ramp.hold)
        if phys.gravity
        else math.nan
    )
    rec = _SheetRecord()
    span = (desc.home_t, t_end)

    def record() -> None:
        xp, xm = data.xpos[probe.body_ids], data.xmat[probe.body_ids]
        s = watch.sample(xp, xm)  # measured once: the loop's own sample of this state reuses it
        frac = min(data.time / ramp.ramp, 1.0) if ramp.ramp > 0 else 1.0
        param = span[0] + (span[1] - span[0]) * frac
        ref = watch.record_reference(s.fold)
        rec.add(float(data.time), s, ref, int(data.ncon), param, probe.poses(xp, xm))
        if on_sample is not None:
            on_sample(model, data)

    loop = FoldLoop(
        model, data, probe.body_ids, watch, ramp, fold_limit=phys.fold_limit, record=record
    )
    end = loop.run(timing.sample_dt, stop_on_contact)
    return _sheet_result(mech, desc, phys, rec, end, span, stiff, spec, watch, float(data.time))


def _home_data(
    model: mujoco.MjModel, qvel_noise: float, rng: np.random.Generator | None
) -> mujoco.MjData:
    """The model's data at its home keyframe, its joint velocities drawn with std
    ``qvel_noise`` from ``rng`` (default: seed 0; none at 0), forwarded."""
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(names.HOME_KEY).id)
    if qvel_noise > 0:
        gen = rng if rng is not None else np.random.default_rng(0)
        data.qvel[:] = gen.normal(0.0, qvel_noise, model.nv)
    mujoco.mj_forward(model, data)
    return data


def _sheet_result(
    mech: SheetMechanism,
    desc: SheetDescription,
    phys: Physical,
    rec: _SheetRecord,
    end: LoopEnd,
    span: tuple[float, float],
    stiff: float,
    spec: mujoco.MjSpec,
    watch: _SheetWatch,
    sim_time: float,
) -> SheetSimResult:
    """The run as recorded, with the stop explained where gravity out-stiffs the servos."""
    detail = end.detail
    if stiff >= 1.0 and end.stop in ("lock", "unsettled", "left_branch"):
        detail = _fell_detail(mech, rec.drives, detail, stiff)
    rs, path = mech.rigid, mech.path
    gap, gap_target = _gaps(mech, rec.drives, span[1])
    refs, shift, at_measured = _refit(watch, rec)
    return SheetSimResult(
        label=desc.label,
        crease_names=rs.names,
        driving=mech.driving_names,
        stop_reason=end.stop,
        stop_detail=detail,
        time=np.array(rec.ts),
        fold=np.array(rec.folds),
        reference=refs,
        loop_gap=np.array(rec.gaps),
        ncontact=np.array(rec.ncons),
        fold_param=np.array(rec.params),
        t_start=span[0],
        t_target=span[1],
        steps=end.steps,
        wall_s=end.wall_s,
        sim_time=sim_time,
        fold_limit=phys.fold_limit,
        range_end=path.end_t,
        range_end_reason=path.end_reason,
        plates=rs.n_plates,
        contact_plates=end.contact_names(watch.plate_names),
        xml=spec.to_xml(),
        poses_R=np.array(rec.Rs),
        poses_t=np.array(rec.tvecs),
        gravity_stiffness=stiff,
        reference_label=watch.ref.label,
        gap=gap,
        gap_target=gap_target,
        producer=mech.producer_keys(),
        drive_shift=shift,
        error_at_measured=at_measured,
    )


def _refit(watch: _SheetWatch, rec: _SheetRecord) -> tuple[Array, Array, Array]:
    """The references (k, C) [rad], each refitted (:meth:`FoldReference.refit`) where its
    error at the measured drive exceeds a tenth of the cross-check's tolerance and the refit
    fits better; the drive shifts used (k,) and the errors at the measured drive (k,) [rad]."""
    fold = np.array(rec.folds)
    refs = watch.references(fold, rec.refs)
    ref: FoldReference = watch.ref
    k = len(fold)
    err = np.abs(angle_diff(fold, refs)).reshape(k, -1)
    at_measured = np.where(np.isfinite(err).all(axis=1), err.max(axis=1, initial=0.0), np.inf)
    shift = np.zeros(k)
    ask = np.nonzero(at_measured > 0.1 * CROSS_CHECK_TOL)[0]
    if ask.size:
        got, moved = ref.refit(fold[ask], np.asarray(rec.gaps)[ask])
        e = np.abs(angle_diff(fold[ask], got)).max(axis=1, initial=0.0)
        better = np.isfinite(e) & (e < at_measured[ask])
        refs[ask[better]], shift[ask[better]] = got[better], moved[better]
    return refs, shift, at_measured


def sample_vertices(rs: rigid.RigidSheet, res: SheetSimResult, i: int) -> Array:
    """(V, 3) every vertex at sample ``i`` of ``res`` [file units] from the measured plate
    poses (any plate's copy: they agree to the loop gap)."""
    _, vs = rigid.vertex_copies(rs)
    out = np.zeros_like(rs.vertices3)
    out[vs] = rigid.vertex_copies_of_poses(rs, res.poses_R[i], res.poses_t[i])
    return out


def _gaps(mech: SheetMechanism, drives: list[Array], t_target: float) -> tuple[Array, float]:
    """A pivot drive's mean gap at every sample [rad] (from the closings measured on the
    poses, ``drives`` (k,) of (P,)) and at the target fold parameter (empty, NaN for a crease
    drive)."""
    piv = mech.drive.pivots
    if piv is None:
        return np.zeros(0), math.nan
    closing = np.array(drives)
    target = mech.drive.at(t_target)
    return piv.flat.mean() - closing.mean(axis=1), float(np.mean(piv.flat - target))
