"""The fold loop every simulation shares: ramp the servo targets, step MuJoCo, and stop on the
first stop reason.

:func:`fold_loop` knows a model, its actuated joints, a :class:`Ramp` of servo targets and a
:class:`Watch` of the mechanism (how to read a sample from body poses, which plates intersect,
whether a sample is still on the branch of the kinematic reference). It knows nothing of the
lattice or of crease patterns: :mod:`origami_sim.sim.lattice` (the n² lattice, closed-form
reference) and :mod:`origami_sim.sim.sheet` (any crease pattern, path-follower reference) each give
it their Watch.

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
from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal, Protocol, get_args

import mujoco
import numpy as np
from numpy.typing import NDArray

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
#: Every stop reason, in the order of the module docstring of origami_sim.sim.lattice.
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


class Watch(Protocol):
    """What :func:`fold_loop` needs to know of a mechanism."""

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


def fold_loop(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    body_ids: NDArray[np.intp],
    watch: Watch,
    ramp: Ramp,
    *,
    fold_limit: float,
    sample_every: int,
    record: Callable[[], None],
    stop_on_contact: bool = True,
) -> LoopEnd:
    """Step ``data`` along ``ramp`` until a stop reason (module docstring).

    ``record()`` is called at every sample and at the stop (the caller stores what it needs:
    poses, controls, frames); the loop reads samples itself through ``watch``.
    """
    act_jnt = [int(model.actuator(a).trnid[0]) for a in range(model.nu)]
    act_qadr = model.jnt_qposadr[act_jnt]
    act_vadr = model.jnt_dofadr[act_jnt]
    dt = float(model.opt.timestep)
    nsteps = math.ceil((ramp.ramp + ramp.settle) / dt)
    max_steps = nsteps + math.ceil(SETTLE_MAX / dt)
    limit = fold_limit - CREASE_LIMIT_TOL
    geom_body = model.geom_bodyid
    plate_of_body = {int(b): i for i, b in enumerate(body_ids)}
    rate = ramp.rate

    def at_limit(s: Sample) -> tuple[StopReason, str]:
        c = int(np.argmax(np.abs(s.fold)))
        return "crease_limit", (
            f"crease {watch.crease_names[c]} reached the plates' fold limit "
            f"±{math.degrees(fold_limit):.2f}° at {watch.where(s)}"
        )

    def poses() -> tuple[Array, Array]:
        return data.xpos[body_ids], data.xmat[body_ids]

    stop: StopReason = "target"
    detail = "reached the target"
    lag_since: float | None = None
    lag_then = 0.0
    near_limit = False
    last_peak = 0.0
    step = 0
    lag = 0.0
    speed = 0.0
    while step < max_steps:
        step += 1
        frac = min(data.time / ramp.ramp, 1.0) if ramp.ramp > 0 else 1.0
        target = ramp.targets(frac)
        data.ctrl[:] = target + ramp.hold + (ramp.hold_goal - ramp.hold) * frac
        mujoco.mj_step(model, data)
        bad = health.diverged(data)
        if bad is not None:
            return LoopEnd("diverged", bad, step)
        if data.ncon and stop_on_contact:
            c = data.contact[0]
            b1, b2 = (plate_of_body[int(geom_body[g])] for g in c.geom)
            record()
            s = watch.sample(*poses())
            if s.loop > LOOP_DIVERGED:  # plates flung apart collide: that is no real contact
                return LoopEnd(
                    "diverged", f"the loops came apart (gap {s.loop:.2g} plate sides)", step
                )
            names = watch.plate_names
            return LoopEnd(
                "contact",
                f"plates {names[b1]} and {names[b2]} touch",
                step,
                (b1, b2),
                np.array(data.qpos[act_qadr], dtype=float),
            )
        lag = float(np.abs(target - data.qpos[act_qadr]).max())
        speed = float(np.abs(data.qvel[act_vadr]).max())
        if lag > LOCK_LAG and speed < LOCK_SPEED * rate:
            if lag_since is None:
                lag_since, lag_then = data.time, lag
            elif data.time - lag_since > LOCK_TIME and lag < LOCK_CLOSING * lag_then:
                lag_since, lag_then = data.time, lag  # closing in: slow, not stuck; again
            elif data.time - lag_since > LOCK_TIME:
                record()
                return LoopEnd(
                    "lock", f"the drive stalls {math.degrees(lag):.2f}° behind its target", step
                )
        else:
            lag_since = None
        sampled = step % sample_every == 0
        if not sampled and near_limit:
            # Close to the fold limit: watch the creases every step, so that none passes it
            # by more than one step's worth (sampling alone allowed a sample's worth).
            s = watch.sample(*poses())
            if float(np.abs(s.fold).max()) >= limit:
                record()
                stop, detail = at_limit(s)
                return LoopEnd(stop, detail, step)
        if sampled:
            record()
            s = watch.sample(*poses())
            if s.loop > LOOP_DIVERGED:
                return LoopEnd(
                    "diverged", f"the loops came apart (gap {s.loop:.2g} plate sides)", step
                )
            peak = float(np.abs(s.fold).max())
            if peak >= limit:
                stop, detail = at_limit(s)
                return LoopEnd(stop, detail, step)
            # Rising towards the limit fast enough to reach it within two samples?
            near_limit = peak + 2.0 * max(peak - last_peak, 0.0) >= limit
            last_peak = peak
            hit = watch.intersecting(*poses())
            if hit is not None:
                a, b = hit
                names = watch.plate_names
                return LoopEnd(
                    "self_intersection",
                    f"plates {names[a]} and {names[b]}, which share a vertex, intersect at "
                    f"{watch.where(s)}",
                    step,
                )
            off = watch.off_branch(s)
            if off is not None:
                return LoopEnd(off[0], off[1], step)
        if step >= nsteps and (lag < SETTLE_TOL or (speed < SETTLE_SPEED and lag < LOCK_LAG)):
            if lag >= SETTLE_TOL:
                detail = f"reached the target to {math.degrees(lag):.2f}° (servo offset)"
            if step % sample_every:
                record()
            return LoopEnd(stop, detail, step)
    record()
    if speed >= SETTLE_SPEED:
        return LoopEnd(
            "unsettled",
            f"the drive was still {math.degrees(lag):.2f}° short of its target "
            f"{SETTLE_MAX:g} s after the ramp, closing in at {math.degrees(speed):.2g}°/s: "
            "its servo is too slow for this load (stiffer or less damped: --servo-hz, "
            "--servo-damping), not a lock of the mechanism",
            step,
        )
    return LoopEnd(
        "lock",
        f"the drive rests {math.degrees(lag):.2f}° short of its target {SETTLE_MAX:g} s after "
        "the ramp",
        step,
    )
