"""OrigamiShape-v0: coordinate the n² lattice's free drive to reach a target folded shape."""

from __future__ import annotations

import math
from typing import Any, Unpack

import gymnasium as gym
import numpy as np
from numpy.typing import NDArray

from origami_sim.envs import batch
from origami_sim.envs.base import EnvOptions, OrigamiBaseEnv, contact_kinds, lattice_observation
from origami_sim.errors import OrigamiError
from origami_sim.kinematics.geometry import aligned_rms
from origami_sim.kinematics.lattice.forward import forward
from origami_sim.model.description import HOME_FOLD
from origami_sim.patterns.trilattice import THETA_FLAT, lattice

Array = NDArray[np.float64]

#: A shape within this vertex RMS of the target (after alignment) succeeds [plate sides].
SHAPE_TOL = 0.01
#: The vertex RMS at which the shape reward reaches 0 [plate sides].
SHAPE_SCALE = 0.25
#: Targets keep this margin from flat and from the folding range's end [rad].
TARGET_MARGIN = math.radians(2.0)


def shape_reward(
    first: Any, rms: Array, actions: NDArray[np.float64], meas: batch.BatchMeasure, info: dict
) -> Array:
    """The shape tasks' reward (m,) from the vertex RMS (m,) (in units of SHAPE_SCALE's), its
    terms and ``is_success`` added to ``info`` (both tasks, lattice and crease pattern)."""
    rms = np.where(np.isfinite(rms), rms, np.inf)
    task = 1.0 - np.minimum(rms / SHAPE_SCALE, 1.0)
    penalty = np.where(meas.touching, first.contact_penalty, 0.0)
    reward, ctrl = batch.shaped_reward(task, actions, first.ctrl_cost_weight, penalty)
    info.update(
        shape_rms=rms,
        reward_shape=task,
        reward_ctrl=ctrl,
        reward_contact=-penalty,
        is_success=(rms < SHAPE_TOL) & ~meas.touching & ~meas.failed,
        failure=batch.object_column(meas.failure),
    )
    return reward


class OrigamiShapeEnv(OrigamiBaseEnv):
    """
    ## Description
    With the free drive the n²-plate mechanism has n - 1 degrees of freedom (one gap per
    pivot), and a folded shape is reached only by coordinating them. Each episode draws a
    target shape from the reachable set (the closed form at pivot gaps drawn independently,
    kept where no crease passes its limit and no plates touch); the agent drives one servo per
    pivot to bring the sheet to that shape and hold it, without plates touching.

    ## Action Space
    `Box(-1, 1, (n - 1,), float32)`: pivot k's servo target moves by `action · max_rate · dt`
    (0.3° per step by default). Out-of-range actions are clipped; NaN or inf raise
    `ValueError`.

    ## Observation Space
    `Box(float64)` of size 3C + P:

    | Num | Observation | Min | Max | Unit |
    |-----|-------------|-----|-----|------|
    | 0 .. C-1 | fold angle of every crease (valley > 0) | -π | π | rad |
    | C .. 2C-1 | fold-angle velocity of every crease | -inf | inf | rad/s |
    | 2C .. 2C+P-1 | pivot gaps | 0 | π/3 | rad |
    | 2C+P .. 3C+P-1 | the target shape's fold angles | -π | π | rad |

    The target is given by its fold angles (what defines a shape up to a rigid motion); the
    gaps that make it are for the agent to find.

    ## Rewards
    `reward = (1 - min(rms / 0.25, 1)) · (1 - ctrl_cost_weight · mean(a²)) -
    contact_penalty · contact`, rms the vertex RMS distance [plate sides] between the sheet
    and the target after the best rigid alignment (Kabsch). A step earns [0, 1] until plates
    touch, which ends the episode with the penalty. `info["is_success"]`: rms < 0.01 plate
    sides with no contact; `info["shape_rms"]` is the distance.

    ## Starting State
    The `home` keyframe (every gap at 58°, on the pattern's branch), velocities perturbed by
    N(0, reset_noise_scale²) rad/s. The target's gaps are drawn uniformly per pivot from the
    pattern's range (its folding-range end + 2° up to 58°, and within what 75 % of the time
    limit reaches at max_rate), until one has no crease past its limit and no plates
    touching; `reset(options={"target": gaps})` sets one episode's target gaps (P,) [rad].

    ## Episode End
    Terminates when plates touch or the simulation diverges (as OrigamiFold-v0); truncated at
    `max_episode_steps` (300 steps = 3 s).

    ## Arguments
    `gym.make("OrigamiShape-v0", plates=9, pattern=0, frame_skip=40, max_rate=0.5236,
    reset_noise_scale=1e-3, ctrl_cost_weight=0.01, contact_penalty=1.0, time_limit=300,
    randomize=None, render_mode=None, ...)`. `plates`: n² with n >= 3 (n = 2 has one pivot:
    OrigamiFold-v0). The drive is always free.

    ## Version History
    * v0: initial version.
    """

    def __init__(
        self,
        plates: int = 9,
        pattern: int = 0,
        ctrl_cost_weight: float = 0.01,
        contact_penalty: float = 1.0,
        time_limit: int | None = batch.DEFAULT_TIME_LIMIT,
        **options: Unpack[EnvOptions],
    ) -> None:
        super().__init__(plates=plates, pattern=pattern, drive="free", **options)
        if self.n < 3:
            raise OrigamiError(
                "OrigamiShape-v0 needs plates >= 9 (n - 1 >= 2 pivots to coordinate); "
                "n = 2 has one: use OrigamiFold-v0"
            )
        self._setup_task(ctrl_cost_weight, contact_penalty, time_limit)
        C, P = self.crease_pattern.n_creases, self.n_pivots
        lo = np.concatenate(
            [np.full(C, -np.pi), np.full(C, -np.inf), np.zeros(P), np.full(C, -np.pi)]
        )
        hi = np.concatenate(
            [np.full(C, np.pi), np.full(C, np.inf), np.full(P, THETA_FLAT), np.full(C, np.pi)]
        )
        self.obs_box = gym.spaces.Box(lo, hi, dtype=np.float64)
        self.observation_space = self.obs_box
        self._set_target(self.home_gaps.copy())

    # -- the target -----------------------------------------------------------------------------

    def gap_bounds(self) -> tuple[float, float]:
        """Where target gaps are drawn per pivot [rad]: the range less its margins, and what
        the time limit reaches from home."""
        lo = self.range.end + TARGET_MARGIN
        hi = THETA_FLAT - TARGET_MARGIN
        reach = batch.reach_limit(self.max_rate, self.dt, self.time_limit)
        return max(lo, min(hi, THETA_FLAT - HOME_FOLD - reach)), hi

    def _target_state(self, gaps: Array) -> tuple[Array, Array] | None:
        """The closed form at ``gaps`` (P,): (fold (C,), vertices (V, 3)), or None where the
        branch has no state there, a crease passes its limit, or plates touch."""
        st = forward(self.n, self.pattern, gaps[None], "free")
        if not st.exists[0]:
            return None
        fold, X = st.fold[0], st.positions[0]
        plates = X[lattice(self.n).plates][None]  # (1, F, 3, 3)
        if contact_kinds(np.zeros(1, np.int_), fold[None], plates, self)[0] is not None:
            return None
        return fold, X

    def _set_target(self, gaps: Array) -> None:
        state = self._target_state(gaps)
        if state is None:
            raise OrigamiError(
                f"target gaps {np.round(gaps, 4).tolist()} rad give no interference-free state "
                f"of pattern {self.pattern}"
            )
        self.target_gaps = gaps
        self.target_fold, self.target_vertices = state

    def _draw_target(self) -> Array:
        lo, hi = self.gap_bounds()
        P = self.n_pivots
        for _ in range(200):
            g = self.np_random.uniform(lo, hi, P)
            if self._target_state(g) is not None:
                return g
        raise OrigamiError(  # pragma: no cover - the home neighbourhood is always reachable
            f"no interference-free target found in [{lo:.3f}, {hi:.3f}] rad after 200 draws"
        )

    def _checked_gaps(self, value: Any) -> Array:
        P = self.n_pivots
        try:
            g = np.asarray(value, dtype=float).reshape(-1)
        except (TypeError, ValueError):
            raise OrigamiError(f"options['target'] must be {P} gaps [rad], got {value!r}") from None
        if g.size != P or not np.isfinite(g).all() or g.min() < 0 or g.max() > THETA_FLAT:
            raise OrigamiError(
                f"options['target'] must be {P} finite gaps in [0, π/3] rad, got {value!r}"
            )
        return g

    # -- Gymnasium API --------------------------------------------------------------------------

    reset_keys: tuple[str, ...] = ("target",)

    def _reset_task(self, opts: dict[str, Any]) -> None:
        gaps = self._checked_gaps(opts["target"]) if "target" in opts else self._draw_target()
        self._set_target(gaps)

    @staticmethod
    def complete_batch(
        envs: list[OrigamiShapeEnv], actions: NDArray[np.float64], meas: batch.BatchMeasure
    ) -> batch.BatchStep:
        first = envs[0]
        assert meas.plates is not None
        X = first.probe.vertex_mean(meas.plates)  # (m, V, 3) [plate sides]
        rms = np.array([aligned_rms(x, e.target_vertices) for x, e in zip(X, envs, strict=True)])
        info = first._info_batch(envs, meas)
        info["target_gaps"] = np.stack([e.target_gaps for e in envs])
        reward = shape_reward(first, rms, actions, meas, info)
        target = np.stack([e.target_fold for e in envs])
        obs = lattice_observation(meas, target)
        return batch.finish_batch(obs, reward, meas, info, first.obs_box, envs)
