"""OrigamiBranch-v1 (and v0): choose the folding branch at the flat state (the n² lattice)."""

from __future__ import annotations

import functools
import math
from typing import Any, Unpack

import gymnasium as gym
import mujoco
import numpy as np
from numpy.typing import NDArray

from origami_sim.envs import batch
from origami_sim.envs.base import EnvOptions, OrigamiBaseEnv, lattice_observation
from origami_sim.errors import OrigamiError, finite_float
from origami_sim.kinematics.contact import DEFAULT_FOLD_LIMIT
from origami_sim.kinematics.lattice.compare import branch_distances
from origami_sim.kinematics.lattice.interference import folding_range
from origami_sim.patterns.trilattice import THETA_FLAT, Drive, lattice, n_from_plates, pattern_count

Array = NDArray[np.float64]

#: Where the shallowest folding pattern's range ends [rad of drive θ], per n (n² plates), for
#: plates of the default fold limit (DEFAULT_FOLD_LIMIT, 168.6°): the branch whose plates meet
#: first (by :func:`origami_sim.kinematics.lattice.interference.folding_range` over every pattern,
#: 0.3-4.7 s for n = 3..5, so kept here; tests/test_branch_env.py checks it for n <= 4).
#: Other fold limits (thicker plates) are computed: :func:`shallowest_end`.
SHALLOWEST_END = {
    2: math.radians(5.70),
    3: math.radians(25.99),
    4: math.radians(39.84),
    5: math.radians(44.16),
}
#: Default success depth: the drive folded this far from flat [rad].
DEFAULT_DEPTH = math.radians(10.0)
#: On a branch: every crease within this of the branch's closed form at the measured gaps [rad].
BRANCH_TOL = math.radians(1.0)
#: The bias torque's default, in units of a plate's weight times its side (m̄·g·s).
BIAS_WEIGHTS = 10.0
#: v1's default bias ramp [s]: after the first step the applied bias swings from -1 to +1
#: in this time at most. Set at once each step (v0), bang-bang biases thrashed the sheet
#: (joint speeds up to 212 rad/s) and 7 of 200 episodes of random ±1 actions diverged;
#: ramped over 0.1 s, 0 of 200 (at most 96 rad/s). The first step's bias is set at once, from
#: rest: ramped from 0 too, gravity tented the 16-plate sheet's first row the wrong way
#: before the bias arrived, and the scripted controller missed target 0 (14 of 16 episodes);
#: set at once, 16 of 16, and its return on the evaluation episodes 189.3 as v0's.
BIAS_RAMP = 0.1


class OrigamiBranchEnv(OrigamiBaseEnv):
    """
    ## Description
    The flat n²-plate mechanism is a bifurcation point: 2^(n-1) folding patterns (branches)
    leave it, one mountain/valley choice per row of rhombi (the paper's eq. (1), confirmed by
    :func:`origami_sim.kinematics.lattice.branches.count_branches`). Driving the pivots alone does
    not say which branch the sheet takes: at flat every branch is tangent to the others, and
    what tips it is whatever acts first — gravity (from flat with no bias the nine-plate sheet
    takes pattern 1 every time under -z gravity), the reset's velocity noise, or the agent's
    bias torques. The agent must fold the sheet, from flat, onto the target branch given in
    its observation, past a stated depth, and hold it there without plates touching.

    The branch is judged by the kinematics, not by signs: the measured fold angles are
    compared with every pattern's closed form at the measured pivot gaps, and the sheet is on
    the target branch when that branch is the nearest and every crease is within 1° of it.

    ## Action Space
    `Box(-1, 1, (U + n - 1,), float32)`: U = 1 (symmetric drive) or n - 1 (free drive).

    | Num | Action | Min | Max | Name (MJCF) | Unit |
    |-----|--------|-----|-----|-------------|------|
    | 0 .. U-1 | change of the drive target θ (free: pivot k's) | -1 | 1 | `drive` / `drive_<pivot>` | rad per max_rate·dt |
    | U + r | bias torque on every long diagonal of rhombus row r (> 0 toward valley) | -1 | 1 | `crease_<a>-<b>` / `loop_<a>-<b>_*` | bias_torque |

    The drive moves its servo target by `action · max_rate · dt` (0.3° per step by default).
    The bias part commands each row's bias; the applied bias `b` is set at the first step
    and then follows it at most `2 · dt / bias_ramp` a step (from -1 to +1 in `bias_ramp`,
    0.1 s by default; v0 sets it at once every step), and applies the couple
    `b · bias_torque` about each diagonal of its row (equal
    and opposite on the diagonal's two plates, held over the control period), by default 10
    plate weights times a plate side (0.049 N·m for 0.1 m plates). Out-of-range actions are
    clipped; NaN or inf raise `ValueError`.

    ## Observation Space
    `Box(float64)` of size 2C + P + 2(n - 1) (v0: 2C + P + n - 1, without the applied bias):

    | Num | Observation | Min | Max | Unit |
    |-----|-------------|-----|-----|------|
    | 0 .. C-1 | fold angle of every crease (valley > 0) | -π | π | rad |
    | C .. 2C-1 | fold-angle velocity of every crease | -inf | inf | rad/s |
    | 2C .. 2C+P-1 | pivot gaps | 0 | π/3 | rad |
    | 2C+P+r | target branch's long diagonals in row r: -1 mountain, +1 valley | -1 | 1 | 1 |
    | 2C+P+n-1+r | the bias applied to row r now (with a ramp) | -1 | 1 | bias_torque |

    ## Rewards
    `reward = depth · on_target · (1 - ctrl_cost_weight · mean(a²)) - contact_penalty ·
    contact`, with depth = clip((π/3 - θ̄) / depth_target, 0, 1) (θ̄ the mean gap) and
    on_target 1 while the nearest branch is the target (else 0). A step earns [0, 1] until
    plates touch, which ends the episode with the penalty. `info["is_success"]`: folded past
    the depth, on the target branch within 1°, no contact. The episode does not end on
    success: holding the branch keeps earning.

    ## Starting State
    Flat (every crease at 0, gaps at 60°, servo targets at 60°), joint velocities perturbed by
    N(0, reset_noise_scale²) rad/s. The target branch is drawn uniformly from the 2^(n-1)
    patterns at each reset unless `target` is given; `reset(options={"target": p})` sets one
    episode's.

    ## Episode End
    Terminates when plates touch or the simulation diverges (as OrigamiFold-v0); truncated at
    `max_episode_steps` (200 steps = 2 s).

    ## Arguments
    `gym.make("OrigamiBranch-v1", plates=9, drive="symmetric", target=None, depth=10°,
    bias_torque=None, bias_ramp=0.1, frame_skip=40, max_rate=0.5236, reset_noise_scale=1e-3,
    ctrl_cost_weight=0.01, contact_penalty=1.0, render_mode=None, ...)`. `plates`: n² with
    n = 2..5. (For n = 6 the scripted controller reached 17 of 32 targets: some runs end in
    states no branch's closed form matches, or go unstable; n = 7's shallowest branch ends
    7.8° from flat; and every step compares 2^(n-1) branches.) `depth` [rad]: in (0, the
    shallowest branch's range less 3°], 10° by default, or less where that range is shorter:
    thick plates (`physical=Physical(thickness=...)`) meet sooner (at a 90° fold limit the
    range of n = 3 ends at 49.8°, so the default depth is 7.2°). `bias_torque` [N·m]: the full bias (default 10 m̄·g·s); smaller is
    harder (gravity then picks the branch for some targets). `bias_ramp` [s]: how long the
    applied bias takes to swing from -1 to +1 (0: set at once, as v0). `analytic_info` is accepted and
    ignored (the branch distances are the reward's). `randomize`: physics
    randomisation (`origami_sim.envs.randomize`); an actuation delay is the hard part: gravity
    tents the flat sheet before the first bias arrives, and the sheet must be unfolded through
    flat to change branch.

    ## Version History
    * v1: the applied bias ramps (`bias_ramp`, 0.1 s from -1 to +1) and is observed. Set at
      once, bang-bang biases made the sheet diverge in 7 of 200 random-action episodes.
    * v0: initial version (`bias_ramp=0`: the bias set at once each step); kept for its
      published baselines.
    """

    def __init__(
        self,
        plates: int = 9,
        drive: Drive = "symmetric",
        target: int | None = None,
        depth: float | None = None,
        bias_torque: float | None = None,
        bias_ramp: float = BIAS_RAMP,
        ctrl_cost_weight: float = 0.01,
        contact_penalty: float = 1.0,
        **options: Unpack[EnvOptions],
    ) -> None:
        # analytic_info is accepted as every task accepts it; the branch distances it would
        # switch off are the reward's own, so they are always computed.
        options.pop("analytic_info", None)
        n = n_from_plates(plates)
        if n not in SHALLOWEST_END:
            raise OrigamiError(
                f"OrigamiBranch takes plates = n² with n in 2..5 (4, 9, 16, 25), got {plates!r}"
            )
        super().__init__(plates=plates, pattern=0, drive=drive, **options)
        self.depth_target = self._checked_depth(depth)
        self.n_branches = pattern_count(self.n)
        self.fixed_target = None if target is None else self._checked_branch(target, "target")
        self.target = 0 if self.fixed_target is None else self.fixed_target
        self._setup_task(ctrl_cost_weight, contact_penalty)
        self.bias_torque = self._checked_bias(bias_torque)
        self.bias_ramp = finite_float(bias_ramp, "bias_ramp")
        if not self.bias_ramp >= 0.0:
            raise OrigamiError(f"bias_ramp must be >= 0 [s] (0: set at once), got {bias_ramp!r}")
        self._bias_setup()
        U = self.model.nu
        self.action_space = gym.spaces.Box(-1.0, 1.0, (U + self.n - 1,), dtype=np.float32)
        C, P = self.crease_pattern.n_creases, self.n_pivots
        rows = (self.n - 1) * (2 if self.bias_ramp > 0 else 1)  # the targets, the bias applied
        lo = np.concatenate([np.full(C, -np.pi), np.full(C, -np.inf), np.zeros(P), -np.ones(rows)])
        hi = np.concatenate(
            [np.full(C, np.pi), np.full(C, np.inf), np.full(P, THETA_FLAT), np.ones(rows)]
        )
        self.obs_box = gym.spaces.Box(lo, hi, dtype=np.float64)
        self.observation_space = self.obs_box

    # -- arguments ------------------------------------------------------------------------------

    def _checked_depth(self, depth: Any) -> float:
        end = shallowest_end(self.n, self.phys.fold_limit)
        most = THETA_FLAT - end - math.radians(3.0)
        if most <= 0.0:
            raise OrigamiError(
                f"plates with a fold limit of {math.degrees(self.phys.fold_limit):.1f}° (this "
                f"thickness) end the shallowest branch of n = {self.n} at "
                f"{math.degrees(end):.2f}°, within 3° of flat: no depth to fold to"
            )
        d = min(DEFAULT_DEPTH, most) if depth is None else finite_float(depth, "depth")
        if not 0.0 < d <= most:
            raise OrigamiError(
                f"depth must be in (0, {math.degrees(most):.2f}°] of drive for n = {self.n} "
                f"(the shallowest branch's range less 3°), got {depth!r} rad"
            )
        return d

    def _checked_branch(self, p: Any, what: str) -> int:
        if (
            isinstance(p, bool)
            or not isinstance(p, int | np.integer)
            or not 0 <= p < self.n_branches
        ):
            raise OrigamiError(
                f"{what} must be a folding pattern in 0..{self.n_branches - 1} for n = {self.n}, "
                f"got {p!r}"
            )
        return int(p)

    def _checked_bias(self, torque: Any) -> float:
        if torque is None:
            m = float(self.model.body_mass[self.probe.body_ids].mean())
            g = float(np.linalg.norm(self.model.opt.gravity)) or 9.81
            return BIAS_WEIGHTS * m * g * self.phys.side
        t = finite_float(torque, "bias_torque")
        if not t >= 0.0:
            raise OrigamiError(f"bias_torque must be >= 0 [N·m], got {torque!r}")
        return t

    def _bias_setup(self) -> None:
        """The long diagonals (every one; their rows) that the bias acts on."""
        lat = lattice(self.n)
        rh, diag = lat.crease_rhombus
        self.bias_creases = np.nonzero(diag)[0]
        self.bias_rows = lat.rhombus_row[rh[self.bias_creases]]
        self.bias_now = np.zeros(self.n - 1)  # the bias applied to each row now

    def target_signs(self, pattern: int | None = None) -> Array:
        """(n-1,) the long diagonals' assignment per rhombus row: -1 mountain, +1 valley."""
        p = self.target if pattern is None else pattern
        return np.array([1.0 if (p >> r) & 1 else -1.0 for r in range(self.n - 1)])

    # -- stepping -------------------------------------------------------------------------------

    def _apply_action(self, action: NDArray[np.float64]) -> None:
        """The drive part moves the servo targets; the bias part moves the applied bias
        towards it (at most 2·dt/bias_ramp) and sets the diagonals' couples about their
        current axes (in world coordinates, on their two plates' bodies)."""
        U = self.model.nu
        super()._apply_action(action[:U])
        want = np.asarray(action[U:], dtype=float)
        # v0 sets it at once; v1 too at an episode's first step (no time has passed since the
        # reset), from rest before gravity tents the sheet, and ramps it from there.
        if self.bias_ramp > 0 and self.data.time > 0:
            step = 2.0 * self.dt / self.bias_ramp
            self.bias_now = self.bias_now + np.clip(want - self.bias_now, -step, step)
        else:
            self.bias_now = want.copy()
        ids = self.probe.body_ids
        P = self.probe.vertices(self.data.xpos[ids], self.data.xmat[ids])  # (F, 3, 3)
        c = self.bias_creases
        f1, f2 = self.probe.cf[c, 0], self.probe.cf[c, 1]
        e = P[f1, self.probe.corner[c, 1]] - P[f1, self.probe.corner[c, 0]]
        e /= np.linalg.norm(e, axis=1, keepdims=True)
        # The fold angle grows when the left plate turns about e relative to the right one
        # (origami_sim.sim.lattice.Probe.measure): +t·e on the left and -t·e on the right is valley.
        t = (self.bias_torque * self.bias_now[self.bias_rows])[:, None] * e
        torque = np.zeros((self.model.nbody, 3))
        np.add.at(torque, ids[f1], t)
        np.add.at(torque, ids[f2], -t)
        self.data.xfrc_applied[:, 3:] = torque

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[Array, dict[str, Any]]:
        gym.Env.reset(self, seed=seed)
        opts = batch.reset_options(options, ("target",))
        if "target" in opts:
            self.target = self._checked_branch(opts["target"], "options['target']")
        elif self.fixed_target is None:
            self.target = int(self.np_random.integers(self.n_branches))
        self._randomize_physics()
        mujoco.mj_resetData(self.model, self.data)  # qpos0: the flat sheet
        self.data.ctrl[:] = self.ctrl_lo  # the gaps closed by nothing: flat
        self.bias_now = np.zeros(self.n - 1)  # no bias yet
        self.data.qvel[:] = self.reset_noise_scale * self.np_random.standard_normal(self.model.nv)
        mujoco.mj_forward(self.model, self.data)
        self._diverged = None
        meas = self.measure_batch([self])
        idle = np.zeros((1, self.model.nu + self.n - 1))
        out = self.complete_batch([self], idle, meas)
        return out.obs[0], batch.info_row(out.info, 0)

    @staticmethod
    def complete_batch(
        envs: list[OrigamiBranchEnv], actions: NDArray[np.float64], meas: batch.BatchMeasure
    ) -> batch.BatchStep:
        first = envs[0]
        target = np.array([e.target for e in envs])
        dist = branch_distances(first.n, meas.gaps, meas.fold)  # (m, K)
        nearest = dist.argmin(axis=1)
        to_target = dist[np.arange(len(envs)), target]
        on_target = (nearest == target) & np.isfinite(to_target)
        depth = np.clip((THETA_FLAT - meas.gaps.mean(axis=1)) / first.depth_target, 0.0, 1.0)
        penalty = np.where(meas.touching, first.contact_penalty, 0.0)
        reward, ctrl = batch.shaped_reward(
            depth * on_target, actions, first.ctrl_cost_weight, penalty
        )
        ok = ~meas.touching & ~meas.failed
        info = {
            **batch.common_info(envs, meas, meas.gaps),
            "reference_error": dist.min(axis=1),  # to the nearest branch
            "drive_angles": meas.gaps,  # the older name of "driving"
            "loop_gap": meas.loop,
            "contact": meas.touching,
            "analytic_error": dist.min(axis=1),  # the older name of "reference_error"
            "target": target,
            "branch": nearest,
            "branch_distance": to_target,
            "depth": depth,
            "reward_branch": depth * on_target,
            "reward_ctrl": ctrl,
            "reward_contact": -penalty,
            "is_success": (depth >= 1.0) & on_target & (to_target < BRANCH_TOL) & ok,
            "failure": batch.object_column(meas.failure),
        }
        signs = np.stack([e.target_signs() for e in envs])
        applied = [np.stack([e.bias_now for e in envs])] if first.bias_ramp > 0 else []
        obs = lattice_observation(meas, signs, *applied)
        return batch.finish_batch(obs, reward, meas, info, first.obs_box, envs)


@functools.lru_cache(maxsize=32)
def shallowest_end(n: int, fold_limit: float) -> float:
    """Where the shallowest folding pattern's range ends [rad of drive θ] for plates of this
    fold limit [rad]: :data:`SHALLOWEST_END` at the default limit, else every pattern's
    folding range (thicker plates meet sooner: 49.8° for n = 3 at a 90° limit)."""
    if fold_limit == DEFAULT_FOLD_LIMIT:
        return SHALLOWEST_END[n]
    return max(folding_range(n, p, fold_limit=fold_limit).end for p in range(pattern_count(n)))
