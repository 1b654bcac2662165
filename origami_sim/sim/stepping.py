"""The fold loop every simulation shares: ramp the servo targets, step MuJoCo, and stop on the
first stop reason.

:class:`FoldLoop` knows a model, its actuated joints, a :class:`Ramp` of servo targets and a
:class:`Watch` of the mechanism (how to read a sample from body poses, which plates intersect,
whether a sample is still on the branch of the kinematic reference). It knows nothing of the
lattice or of crease patterns: :mod:`origami_sim.sim.sheet` gives it the Watch of any crease
pattern (the n² lattice's sheet among them, checked against its closed form; others against the
path follower).

Stop policy, in the order it is checked at each step (reasons of :data:`STOP_REASONS`):

* "diverged": a MuJoCo warning or a non-finite state (:func:`origami_sim.model.health.diverged`,
  the counters compared as dm_control's ``check_invalid_state`` does), or loops more than
  LOOP_DIVERGED open;
* "contact": the first plate-plate contact (unless ``stop_on_contact`` is off);
* "lock": the drive lags its target by more than LOCK_LAG while moving slower than LOCK_SPEED
  times the ramp rate for LOCK_TIME without closing in on it, or it rests short of it at the
  end; "unsettled": still moving towards its target SETTLE_MAX after the ramp (a servo too
  weak or too damped for its load: no lock of the mechanism);
* at each sample (and every step once a crease is within two samples of the limit):
  "crease_limit", "self_intersection", then the Watch's branch check ("lock" past the end of
  the branch, "left_branch").
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Literal, Protocol, get_args

import mujoco
import numpy as np
from numpy.typing import NDArray

from origami_sim.angles import angle_diff
from origami_sim.errors import OrigamiError
from origami_sim.model import health

Array = NDArray[np.float64]
StopReason = Literal[
    "target",
    "contact",
    "lock",
    "unsettled",
    "left_branch",
    "crease_limit",
    "self_intersection",
    "diverged",
]
#: Every stop reason, in the order of the module docstring of origami_sim.sim.sheet.
STOP_REASONS: tuple[StopReason, ...] = get_args(StopReason)

#: The drive "stalls" (lock) when it lags its target by more than this [rad] while moving
#: slower than LOCK_SPEED times the ramp rate, for LOCK_TIME [s], and its lag has not shrunk
#: below LOCK_CLOSING of what it was then. (A servo following a ramp lags too, but keeps
#: moving; a slow servo after the ramp is slow, but closes in.)
LOCK_LAG = math.radians(1.0)
LOCK_SPEED = 0.1
LOCK_TIME = 0.1
LOCK_CLOSING = 0.98
#: After the ramp, hold until the drive is this close to its target [rad] ...
SETTLE_TOL = math.radians(0.05)
#: ... or until it rests (slower than this [rad/s]) within LOCK_LAG of it, the servo's own
#: steady offset under load, for at most SETTLE_MAX [s]; else it is stuck ("lock": at rest)
#: or slow ("unsettled": still moving).
SETTLE_SPEED = 1e-3
SETTLE_MAX = 1.0
#: Loops more open than this [plate sides] have come apart: the simulation diverged.
LOOP_DIVERGED = 0.05
#: A crease this close to the fold limit [rad] has reached it (the joint limit is soft).
CREASE_LIMIT_TOL = math.radians(0.05)
#: The cross-check passes if every crease stays within this of the reference [rad] (the CI
#: floor; the defaults reach ~0.01° for the lattice at n <= 5, see scripts/benchmark.py).
CROSS_CHECK_TOL = math.radians(0.1)
#: A sample farther than this from the reference at its own drive is off the branch [rad].
BRANCH_TOL = math.radians(2.0)
#: At most this many samples in a row skip the branch check (:class:`CheckSkip`).
SKIP_MAX = 3
#: The step along the drive over which the gravity hold is differentiated [rad].
GRAVITY_PROBE_STEP = math.radians(0.01)


def unstable_hold(
    detail: str,
    stiff: float,
    fell_back: str | None,
    remedies: str = "--no-gravity, lighter plates or a pattern that starts farther from flat",
) -> str:
    """The stop's sentence where gravity out-stiffs the servos at home (a gravity stiffness
    >= 1): why, and what to change; ``fell_back``: how the drive went back towards flat, if it
    did ("pivot_v1 2.00° -> 0.10°")."""
    if fell_back is not None:
        detail = f"the sheet fell back towards flat ({fell_back})"
    return (
        f"{detail}; under gravity the hold near home is unstable: the sheet's weight loads "
        f"the drive {stiff:.1f}x faster per radian than the servo's stiffness resists (the "
        f"servo is capped by the timestep): try {remedies}"
    )


@dataclass(frozen=True)
class Timing:
    """A fold's timing options, checked (every simulation takes them).

    Attributes:
        rate: the fastest drive's speed [rad/s] > 0, or None (the simulation's default).
        duration: ramp time [s] > 0 (overrides rate), or None.
        settle: time held at the target [s] >= 0.
        sample_dt: measure every this much simulated time [s] > 0.
    """

    rate: float | None
    duration: float | None
    settle: float
    sample_dt: float

    @classmethod
    def checked(cls, rate: object, duration: object, settle: object, sample_dt: object) -> Timing:
        return cls(
            None if rate is None else positive("rate", rate),
            None if duration is None else positive("duration", duration),
            positive("settle", settle, allow_zero=True),
            positive("sample_dt", sample_dt),
        )


def positive(what: str, v: object, allow_zero: bool = False) -> float:
    """``v`` as a finite float > 0 (>= 0 with allow_zero), else an OrigamiError naming it."""
    bound = ">= 0" if allow_zero else "> 0"
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise OrigamiError(f"{what} must be a finite number {bound}, got {v!r}")
    if v < 0 or (v == 0 and not allow_zero):
        raise OrigamiError(f"{what} must be a finite number {bound}, got {v!r}")
    return float(v)


@dataclass(frozen=True)
class Sample:
    """What the loop reads of the mechanism at one instant (from body poses).

    Attributes:
        fold: (C,) every crease's fold angle [rad].
        drive: (k,) the drive coordinates as the mechanism defines them (pivot gaps, driving
            creases) [rad].
        loop: the loop gap [plate sides].
    """

    fold: Array
    drive: Array
    loop: float


class CheckSkip:
    """When a watch's branch check may wait (the check is most of a sample's cost): a
    distance to a set moves no faster than the state, d(now) <= d(checked) + the largest fold
    change since (max norm), so while that bound stays below half the tolerance ``tol`` [rad]
    the sample cannot have left the branch; at most ``most`` samples in a row wait (a lock is
    then found within them; near one the fold angles move fast, and the bound runs out
    sooner)."""

    def __init__(self, tol: float, most: int) -> None:
        self.tol, self.most = tol, most
        self._last: Array | None = None  # the fold angles at the last sample
        self._bound = math.inf  # upper bound of their distance to the branch [rad]
        self._skipped = 0

    def may_wait(self, fold: Array) -> bool:
        """Whether the check at the sample with fold angles ``fold`` (C,) may wait."""
        if self._last is None or self._skipped >= self.most:
            return False
        self._bound += float(np.abs(angle_diff(fold, self._last)).max())
        self._last = fold
        if self._bound < 0.5 * self.tol:
            self._skipped += 1
            return True
        return False

    def checked(self, fold: Array, distance: float) -> None:
        """The check ran at ``fold``: the state's distance to the branch there [rad]."""
        self._last, self._bound, self._skipped = fold, distance, 0


class Watch(Protocol):
    """What :class:`FoldLoop` needs to know of a mechanism."""

    crease_names: tuple[str, ...]
    plate_names: tuple[str, ...]

    def sample(self, xpos: Array, xmat: Array) -> Sample:
        """A :class:`Sample` from the plate bodies' poses (P, 3), (P, 9)."""
        ...

    def intersecting(self, xpos: Array, xmat: Array) -> tuple[int, int] | None:
        """Two plates that share only a vertex and intersect beyond it, or None."""
        ...

    def off_branch(self, s: Sample) -> tuple[StopReason, str] | None:
        """Why ``s`` is no longer on the branch ("lock" past its end, "left_branch"), or None."""
        ...

    def where(self, s: Sample) -> str:
        """Where the mechanism is, for a stop's sentence ("θ ≈ 40.00°")."""
        ...


@dataclass(frozen=True)
class Ramp:
    """Servo targets from ``start`` to ``goal`` in ``ramp`` seconds, then ``settle`` held; the
    control adds a gravity-holding offset moving from ``hold`` to ``hold_goal`` alike.

    ``via`` (a curved drive): the targets at each fraction of the ramp in [0, 1] instead of
    the straight line (via(0) = start, via(1) = goal), its fastest target moving at
    ``via_rate`` [rad/s]."""

    start: Array
    goal: Array
    hold: Array
    hold_goal: Array
    ramp: float
    settle: float
    via: Callable[[float], Array] | None = None
    via_rate: float = 0.0

    @property
    def rate(self) -> float:
        """Speed of the fastest target [rad/s]."""
        if self.via is not None:
            return self.via_rate
        span = float(np.abs(self.goal - self.start).max()) if self.goal.size else 0.0
        return span / self.ramp if self.ramp > 0 else 0.0

    def targets(self, frac: float) -> Array:
        """The servo targets at fraction ``frac`` of the ramp [rad]."""
        if self.via is not None:
            return self.via(frac)
        return self.start + (self.goal - self.start) * frac


@dataclass
class LoopEnd:
    """How the loop ended.

    Attributes:
        stop, detail: the stop reason and its sentence.
        steps: steps taken.
        contact_plates: the touching plates' indices, for "contact".
        contact_drive: the actuated joints' values at the contact [rad].
    """

    stop: StopReason
    detail: str
    steps: int
    contact_plates: tuple[int, int] | None = None
    contact_drive: Array | None = None
    #: The loop's wall time [s], the start's record included.
    wall_s: float = 0.0

    def contact_names(self, plate_names: Sequence[str]) -> tuple[str, str] | None:
        """The touching plates by name, for "contact"."""
        if self.contact_plates is None:
            return None
        return plate_names[self.contact_plates[0]], plate_names[self.contact_plates[1]]


class FoldLoop:
    """One fold's stepping loop and its stop tests: build it, then :meth:`run` it."""

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        body_ids: NDArray[np.intp],
        watch: Watch,
        ramp: Ramp,
        *,
        fold_limit: float,
        record: Callable[[], None],
    ) -> None:
        self.model, self.data, self.body_ids = model, data, body_ids
        self.watch, self.ramp, self.record = watch, ramp, record
        act_jnt = [int(model.actuator(a).trnid[0]) for a in range(model.nu)]
        self.act_qadr = model.jnt_qposadr[act_jnt]
        self.act_vadr = model.jnt_dofadr[act_jnt]
        self.dt = float(model.opt.timestep)
        self.fold_limit = fold_limit
        self.limit = fold_limit - CREASE_LIMIT_TOL
        self.plate_of_body = {int(b): i for i, b in enumerate(body_ids)}
        self.rate = ramp.rate
        # ctrl = target + hold offset, both affine in the ramp's fraction on a straight ramp.
        self.c0 = ramp.start + ramp.hold
        self.c1 = ramp.goal - ramp.start + ramp.hold_goal - ramp.hold
        self.dhold = ramp.hold_goal - ramp.hold
        self.ctrl = data.ctrl  # a view into MjData, written in place at every step
        self.buf = np.empty_like(self.c0)
        self.frac = 0.0
        self.lag_since: float | None = None
        self.lag_then = 0.0
        self.lag = 0.0
        self.speed = 0.0
        self.near_limit = False
        self.last_peak = 0.0

    def run(self, sample_dt: float, stop_on_contact: bool = True) -> LoopEnd:
        """Step the data along the ramp until a stop reason (module docstring), sampling every
        ``sample_dt`` [s] of simulated time.

        ``record()`` is called at the start, at every sample and at the stop (the caller stores
        what it needs: poses, controls, frames); the loop reads samples itself through the
        watch.
        The end carries the loop's wall time.

        What runs at every step is kept to what must: the servo targets, ``mj_step`` and the
        contact count. The health check (MuJoCo's warnings, a non-finite state) and the drive's lag
        (the lock test: a lock must last LOCK_TIME, many samples) are read at each sample during
        the ramp, before a contact, and at every step after the ramp (the settle test ends the
        hold on the step it is met)."""
        t0 = time.perf_counter()
        self.record()
        sample_every = max(1, round(sample_dt / self.dt))
        end = self._steps(sample_every, stop_on_contact)
        end.wall_s = time.perf_counter() - t0
        return end

    def _steps(self, sample_every: int, stop_on_contact: bool) -> LoopEnd:
        """The loop itself: step, and stop on the first stop reason."""
        model, data, ramp, record = self.model, self.data, self.ramp, self.record
        nsteps = math.ceil((ramp.ramp + ramp.settle) / self.dt)
        max_steps = nsteps + math.ceil(SETTLE_MAX / self.dt)
        step = 0
        while step < max_steps:
            step += 1
            frac = min(data.time / ramp.ramp, 1.0) if ramp.ramp > 0 else 1.0
            target = self.control(frac)
            mujoco.mj_step(model, data)
            sampled = step % sample_every == 0
            settling = step >= nsteps
            # MuJoCo resets a blown-up state itself and keeps the warning counted: asking at each
            # sample, before a contact and at the end finds it (a reset sheet lies flat and still).
            if sampled or settling or (data.ncon and stop_on_contact):
                bad = health.diverged(data)
                if bad is not None:
                    return LoopEnd("diverged", bad, step)
            if data.ncon and stop_on_contact:
                return self.contact(step)
            if sampled or settling:
                end = self.lagging(target, step)
                if end is not None:
                    return end
            if not sampled and self.near_limit:
                end = self.limit_check(step)
                if end is not None:
                    return end
            if sampled:
                end = self.at_sample(step)
                if end is not None:
                    return end
            if settling and self.settled():
                if step % sample_every:
                    record()
                return LoopEnd("target", self.settled_detail(), step)
        record()
        return self.not_settled(step)

    def control(self, frac: float) -> Array | None:
        """Set the servos for ``frac`` of the ramp; the targets (None: read them lazily)."""
        if self.ramp.via is not None:
            target = self.ramp.via(frac)
            self.data.ctrl[:] = target + self.ramp.hold + self.dhold * frac
            return target
        np.multiply(self.c1, frac, out=self.buf)
        np.add(self.buf, self.c0, out=self.ctrl)
        self.frac = frac
        return None

    def _target(self, target: Array | None) -> Array:
        return self.ramp.targets(self.frac) if target is None else target

    def poses(self) -> tuple[Array, Array]:
        return self.data.xpos[self.body_ids], self.data.xmat[self.body_ids]

    def contact(self, step: int) -> LoopEnd:
        c = self.data.contact[0]
        geom_body = self.model.geom_bodyid
        b1, b2 = (self.plate_of_body[int(geom_body[g])] for g in c.geom)
        self.record()
        s = self.watch.sample(*self.poses())
        if s.loop > LOOP_DIVERGED:  # plates flung apart collide: that is no real contact
            return LoopEnd("diverged", f"the loops came apart (gap {s.loop:.2g} plate sides)", step)
        names = self.watch.plate_names
        return LoopEnd(
            "contact",
            f"plates {names[b1]} and {names[b2]} touch",
            step,
            (b1, b2),
            np.array(self.data.qpos[self.act_qadr], dtype=float),
        )

    def lagging(self, target: Array | None, step: int) -> LoopEnd | None:
        """The lock test on the drive's lag behind its targets (module docstring)."""
        data = self.data
        self.lag = float(np.abs(self._target(target) - data.qpos[self.act_qadr]).max())
        self.speed = float(np.abs(data.qvel[self.act_vadr]).max())
        if not (self.lag > LOCK_LAG and self.speed < LOCK_SPEED * self.rate):
            self.lag_since = None
        elif self.lag_since is None:
            self.lag_since, self.lag_then = data.time, self.lag
        elif data.time - self.lag_since > LOCK_TIME and self.lag < LOCK_CLOSING * self.lag_then:
            self.lag_since, self.lag_then = data.time, self.lag  # closing in: slow, not stuck
        elif data.time - self.lag_since > LOCK_TIME:
            self.record()
            why = f"the drive stalls {math.degrees(self.lag):.2f}° behind its target"
            return LoopEnd("lock", why, step)
        return None

    def _at_limit(self, s: Sample, step: int) -> LoopEnd:
        c = int(np.argmax(np.abs(s.fold)))
        return LoopEnd(
            "crease_limit",
            f"crease {self.watch.crease_names[c]} reached the plates' fold limit "
            f"±{math.degrees(self.fold_limit):.2f}° at {self.watch.where(s)}",
            step,
        )

    def limit_check(self, step: int) -> LoopEnd | None:
        """Close to the fold limit: the creases watched every step, so that none passes it by
        more than one step's worth (sampling alone allowed a sample's worth)."""
        s = self.watch.sample(*self.poses())
        if float(np.abs(s.fold).max()) >= self.limit:
            self.record()
            return self._at_limit(s, step)
        return None

    def at_sample(self, step: int) -> LoopEnd | None:
        """Record the sample; the loop gap, fold limit, interference and branch tests."""
        self.record()
        poses = self.poses()
        s = self.watch.sample(*poses)
        if s.loop > LOOP_DIVERGED:
            return LoopEnd("diverged", f"the loops came apart (gap {s.loop:.2g} plate sides)", step)
        peak = float(np.abs(s.fold).max())
        if peak >= self.limit:
            return self._at_limit(s, step)
        # Rising towards the limit fast enough to reach it within two samples?
        self.near_limit = peak + 2.0 * max(peak - self.last_peak, 0.0) >= self.limit
        self.last_peak = peak
        hit = self.watch.intersecting(*poses)
        if hit is not None:
            names = self.watch.plate_names
            return LoopEnd(
                "self_intersection",
                f"plates {names[hit[0]]} and {names[hit[1]]}, which share a vertex, intersect "
                f"at {self.watch.where(s)}",
                step,
            )
        off = self.watch.off_branch(s)
        return None if off is None else LoopEnd(off[0], off[1], step)

    def settled(self) -> bool:
        """At the target, or resting within LOCK_LAG of it (the servo's steady offset)."""
        return self.lag < SETTLE_TOL or (self.speed < SETTLE_SPEED and self.lag < LOCK_LAG)

    def settled_detail(self) -> str:
        if self.lag >= SETTLE_TOL:
            return f"reached the target to {math.degrees(self.lag):.2f}° (servo offset)"
        return "reached the target"

    def not_settled(self, step: int) -> LoopEnd:
        """SETTLE_MAX after the ramp without settling: still moving, or stuck short."""
        lag, speed = math.degrees(self.lag), math.degrees(self.speed)
        if self.speed >= SETTLE_SPEED:
            return LoopEnd(
                "unsettled",
                f"the drive was still {lag:.2f}° short of its target {SETTLE_MAX:g} s after "
                f"the ramp, closing in at {speed:.2g}°/s: its servo is too slow for this load "
                "(stiffer or less damped: --servo-hz, --servo-damping), not a lock of the "
                "mechanism",
                step,
            )
        why = f"the drive rests {lag:.2f}° short of its target {SETTLE_MAX:g} s after the ramp"
        return LoopEnd("lock", why, step)
