"""OrigamiFold-v0: fold the mechanism to a target drive angle and hold it."""

from __future__ import annotations

import math
from typing import Any, Unpack

import gymnasium as gym
import numpy as np
from numpy.typing import NDArray

from origami_sim.angles import angle_dist
from origami_sim.envs import batch
from origami_sim.envs.base import EnvOptions, OrigamiBaseEnv, lattice_observation
from origami_sim.errors import OrigamiError
from origami_sim.model.description import HOME_FOLD
from origami_sim.patterns.trilattice import THETA_FLAT, Drive

Array = NDArray[np.float64]


class OrigamiFoldEnv(OrigamiBaseEnv):
    """
    ## Description
    The n²-plate rigid origami mechanism of *A New Rigid Origami Mechanism and Motion Analysis*
    (default: nine plates), simulated in MuJoCo with its closed loops held by equality
    constraints. The bottom plates turn in their plane about the pivots; the driving angle θ
    is the gap at a pivot (60° flat, smaller as it folds). The agent moves the target of the
    position servo(s) on θ and must fold the sheet to a target angle and hold it there,
    without any two plates touching.

    ## Action Space
    `Box(-1, 1, (U,), float32)`: U = 1 (symmetric drive) or n - 1 (free drive). Each entry
    moves its servo target by `action · max_rate · dt` (default max_rate = 30°/s, dt = 10 ms,
    so at most 0.3° per step), clipped to the actuator range. Actions outside [-1, 1] are
    clipped; NaN or inf raise `ValueError` and leave the state untouched.

    | Num | Action | Min | Max | Name (MJCF) | Joint | Unit |
    |-----|--------|-----|-----|-------------|-------|------|
    | 0 | change of the drive target θ | -1 | 1 | `drive_pivots` (free: `drive_pivot_v<k>`) | `pivot_v<k>` (its closing, flat - θ) | rad per max_rate·dt |

    ## Observation Space
    `Box(float64)` of size 2C + P + 1 (C creases, P = n - 1 pivots; nine plates: 9 + 9 + 2 + 1):

    | Num | Observation | Min | Max | Name (MJCF) | Unit |
    |-----|-------------|-----|-----|-------------|------|
    | 0 .. C-1 | fold angle of every crease (FOLD: valley > 0), from body poses | -π | π | `crease_<a>-<b>` / `loop_<a>-<b>_*` | rad |
    | C .. 2C-1 | fold-angle velocity of every crease | -inf | inf | same | rad/s |
    | 2C .. 2C+P-1 | pivot gap (drive angle) measured from body poses | 0 | π/3 | `pivot_<vertex>` | rad |
    | 2C+P | target drive angle | 0 | π/3 | - | rad |

    Crease order is `env.unwrapped.crease_names` (the lattice's, `crease_pattern.crease_names`).

    ## Rewards
    `reward = (1 - |θ - θ*| / (π/3)) · (1 - ctrl_cost_weight · mean(a²)) - contact_penalty ·
    contact`, with θ the mean measured gap, θ* the target, `ctrl_cost_weight = 0.01`,
    `contact_penalty = 1`. A step earns [0, 1] until plates touch, which ends the episode with
    the penalty: ending early never pays (a return is at most the episode's length). `info`
    carries every term (`reward_tracking`, `reward_ctrl`, `reward_contact`, summing to the
    reward) and `is_success`: |θ - θ*| < 1° with no contact.

    ## Starting State
    The model's `home` keyframe (2° folded on the chosen pattern's branch, every loop closed)
    with joint velocities perturbed by N(0, reset_noise_scale²) rad/s (positions are not
    perturbed: that would open the loops). The target is drawn uniformly at each reset from
    the pattern's interference-free range (its folding-range end + 2° up to 58°), within what
    75 % of the time limit reaches at max_rate from home, unless `target` is given;
    `reset(options={"target": θ*})` sets one episode's target [rad] (other keys: ValueError).

    ## Episode End
    Terminates when two plates touch (a MuJoCo contact, a crease whose bevelled plates meet
    face to face at the fold limit, or plates that share a vertex intersecting; `info`
    `contact`) or the simulation diverges (a MuJoCo warning, a
    non-finite state, or loops more than 0.05 plate sides open). Truncated at
    `max_episode_steps` (300 steps = 3 s by default).

    ## Arguments
    `gym.make("OrigamiFold-v0", plates=9, pattern=0, drive="symmetric", frame_skip=40,
    target=None, reset_noise_scale=1e-3, max_rate=0.5236, ctrl_cost_weight=0.01,
    contact_penalty=1.0, render_mode=None, width=480, height=480, camera="overview")`.
    `render_mode`: "rgb_array" or "depth_array" (offscreen), or "human" (MuJoCo's viewer
    window; it needs a display, and without one `render()` raises a RuntimeError that names
    "rgb_array" and `origami-sim view`, the web viewer). `physical`: an
    `origami_sim.model.mjcf.Physical` for plate size, thickness, density and timestep.
    `analytic_info=False` skips the closed-form check in `info` (NaN there; ~0.2 ms a step
    saved for nine plates). `time_limit`: the episode length [steps] random targets are drawn
    for (default 300, the registered `max_episode_steps`; None: any target in the range).
    `target_motion` (difficulty): 0 (default) a fixed target; in (0, 1) the target moves on
    a sine about the drawn one (amplitude 2°..8°, kept in the range, random phase) whose peak
    speed is that fraction of max_rate; the observation holds the current target only, so a
    controller must infer its motion (a proportional one lags it: docs/baselines.md).
    `randomize`: physics randomisation (`origami_sim.envs.randomize`).

    ## Version History
    * v0: initial version (MuJoCo >= 4.0.1, Gymnasium >= 1.4); rewards made non-negative per
      step (ending early never pays), `is_success`, `reset(options={"target": ...})`,
      `target_motion`, `randomize`. The model became the one pipeline's (the lattice's
      sheet through `from_sheet`, as `origami-sim simulate --plates` folds it): the servos
      move the gaps' closings (an action still moves θ's target, `drive_targets()`), each
      base plate hangs on its pivot's hinge, and `desc` is its `SheetDescription` (the
      lattice's crease pattern is `crease_pattern`, its home gaps `home_gaps`;
      `desc.pattern` and `desc.home_gaps` still answer until 0.3, with a
      DeprecationWarning). Returns of the scripted controller moved by < 1.5 %
      (docs/baselines.md).
    """

    def __init__(
        self,
        plates: int = 9,
        pattern: int = 0,
        drive: Drive = "symmetric",
        target: float | None = None,
        ctrl_cost_weight: float = 0.01,
        contact_penalty: float = 1.0,
        time_limit: int | None = batch.DEFAULT_TIME_LIMIT,
        target_motion: float = 0.0,
        **options: Unpack[EnvOptions],
    ) -> None:
        super().__init__(plates=plates, pattern=pattern, drive=drive, **options)
        self.fixed_target = None if target is None else self._checked_target(target, "target")
        self.target_motion = _checked_motion(target_motion)
        self._wave = (0.0, 0.0, 1.0, 0.0)  # centre, amplitude [rad], period [s], phase
        self._t = 0.0
        self._setup_task(ctrl_cost_weight, contact_penalty, time_limit)
        C = self.crease_pattern.n_creases
        P = self.n_pivots
        lo = np.concatenate([np.full(C, -np.pi), np.full(C, -np.inf), np.zeros(P), [0.0]])
        hi = np.concatenate(
            [np.full(C, np.pi), np.full(C, np.inf), np.full(P, THETA_FLAT), [THETA_FLAT]]
        )
        self.obs_box = gym.spaces.Box(lo, hi, dtype=np.float64)
        self.observation_space = self.obs_box
        self.target = self.fixed_target if self.fixed_target is not None else THETA_FLAT

    @staticmethod
    def _checked_target(target: Any, what: str) -> float:
        try:
            t = float(target)
        except (TypeError, ValueError):
            raise OrigamiError(f"{what} must be a drive angle [rad], got {target!r}") from None
        if not 0.0 <= t <= THETA_FLAT:
            raise OrigamiError(f"{what} must be a drive angle in [0, π/3] rad, got {target!r}")
        return t

    def _start_motion(self) -> None:
        """A moving target (``target_motion`` > 0): a sine about this episode's target,
        amplitude 2°..8° (kept in the range), period set so its peak speed is
        target_motion · max_rate, random phase."""
        self._t = 0.0
        if self.target_motion == 0.0:
            return
        lo, hi = self.target_range()
        amp = float(self.np_random.uniform(math.radians(2.0), math.radians(8.0)))
        amp = min(amp, 0.5 * (hi - lo))
        centre = float(np.clip(self.target, lo + amp, hi - amp))
        period = 2 * math.pi * amp / (self.target_motion * self.max_rate)
        self._wave = (centre, amp, period, float(self.np_random.uniform(0, 2 * math.pi)))
        self.target = self._target_at(0.0)

    def _target_at(self, t: float) -> float:
        c, a, period, phase = self._wave
        return c + a * math.sin(2 * math.pi * t / period + phase)

    def _apply_action(self, action: NDArray[np.float64]) -> None:
        super()._apply_action(action)
        if self.target_motion > 0.0:  # the target this step is scored against
            self._t += self.dt
            self.target = self._target_at(self._t)

    @staticmethod
    def _obs_batch(envs: list[OrigamiFoldEnv], meas: batch.BatchMeasure) -> Array:
        """(m, 2C + P + 1) observations (see the manual)."""
        target = np.array([e.target for e in envs])[:, None]
        return lattice_observation(meas, target)

    reset_keys: tuple[str, ...] = ("target",)

    def _reset_task(self, opts: dict[str, Any]) -> None:
        if "target" in opts:
            self.target = self._checked_target(opts["target"], "options['target']")
        elif self.fixed_target is None:
            lo, hi = self.target_range()
            # Only what the time limit reaches at the full rate from home (58°).
            lo = max(
                lo,
                min(
                    hi,
                    THETA_FLAT
                    - HOME_FOLD
                    - batch.reach_limit(self.max_rate, self.dt, self.time_limit),
                ),
            )
            self.target = float(self.np_random.uniform(lo, hi))
        else:
            self.target = self.fixed_target
        self._start_motion()

    def _reset_return(self, meas: batch.BatchMeasure) -> tuple[Array, dict[str, Any]]:
        info = {**self._info_batch([self], meas), "target": np.array([self.target])}
        return self._first(self._obs_batch([self], meas), info, meas)

    @staticmethod
    def complete_batch(
        envs: list[OrigamiFoldEnv], actions: NDArray[np.float64], meas: batch.BatchMeasure
    ) -> batch.BatchStep:
        first = envs[0]
        target = np.array([e.target for e in envs])
        err = angle_dist(meas.gaps.mean(axis=1), target)
        penalty = np.where(meas.touching, first.contact_penalty, 0.0)
        reward, ctrl = batch.shaped_reward(
            1.0 - err / THETA_FLAT, actions, first.ctrl_cost_weight, penalty
        )
        info = first._info_batch(envs, meas)
        info.update(
            target=target,
            reward_tracking=np.clip(1.0 - err / THETA_FLAT, 0.0, 1.0),
            reward_ctrl=ctrl,
            reward_contact=-penalty,
            is_success=(err < batch.SUCCESS_TOL) & ~meas.touching & ~meas.failed,
            failure=batch.object_column(meas.failure),
        )
        obs = OrigamiFoldEnv._obs_batch(envs, meas)
        return batch.finish_batch(obs, reward, meas, info, first.obs_box, envs)


def _checked_motion(v: Any) -> float:
    """``target_motion``: the moving target's peak speed as a fraction of max_rate, in [0, 1)."""
    ok = isinstance(v, int | float) and not isinstance(v, bool) and 0.0 <= float(v) < 1.0
    if not ok:
        raise OrigamiError(
            f"target_motion must be a fraction of max_rate in [0, 1) (0: a fixed target), got {v!r}"
        )
    return float(v)
