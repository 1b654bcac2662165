"""OrigamiCompact-v0: fold as compactly as possible without plates touching (free drive)."""

from __future__ import annotations

import math
from typing import Any, Unpack

import gymnasium as gym
import numpy as np
from numpy.typing import NDArray

from origami_sim.envs import batch
from origami_sim.envs.base import EnvOptions, OrigamiBaseEnv, hull_area, lattice_observation
from origami_sim.patterns.trilattice import THETA_FLAT, Drive

Array = NDArray[np.float64]


class OrigamiCompactEnv(OrigamiBaseEnv):
    """
    ## Description
    The paper's closing claim as a control problem: folding "curls" the mechanism and makes it
    "more compact". With the free drive (one servo per pivot, n - 1 in all) the agent folds the
    n²-plate mechanism so that its footprint (the area of the vertices' convex hull on the base
    plane) and its height are as small as possible, without any two plates touching.

    ## Action Space
    `Box(-1, 1, (U,), float32)`, U = n - 1 with the free drive (1 with the symmetric one): each
    entry moves its pivot's servo target by `action · max_rate · dt` (default 0.3° per step),
    clipped to the actuator range. Out-of-range actions are clipped; NaN or inf raise
    `ValueError` and leave the state untouched.

    | Num | Action | Min | Max | Name (MJCF) | Joint | Unit |
    |-----|--------|-----|-----|-------------|-------|------|
    | k | change of pivot k's gap target | -1 | 1 | `drive_pivot_v<k>` | `pivot_v<k>` (its closing, flat - θ) | rad per max_rate·dt |

    ## Observation Space
    `Box(float64)` of size 2C + P + 2:

    | Num | Observation | Min | Max | Name (MJCF) | Unit |
    |-----|-------------|-----|-----|-------------|------|
    | 0 .. C-1 | fold angle of every crease, from body poses | -π | π | `crease_*` / `loop_*` | rad |
    | C .. 2C-1 | fold-angle velocity of every crease | -inf | inf | same | rad/s |
    | 2C .. 2C+P-1 | pivot gaps | 0 | π/3 | `pivot_<vertex>` | rad |
    | 2C+P | footprint / flat footprint | 0 | inf | - | 1 |
    | 2C+P+1 | height (z extent) / sheet height n·√3/2 | 0 | inf | - | 1 |

    ## Rewards
    `reward = c · (1 - ctrl_cost_weight · mean(a²)) - contact_penalty · contact` with
    `c = clip(((1 - A) + height_weight · (1 - H)) / (1 + height_weight), 0, 1)`,
    A = footprint / flat footprint, H = height / (n√3/2) (so flat earns 1/3 a step),
    `height_weight = 0.5`, `ctrl_cost_weight = 0.01`, `contact_penalty = 1`. A step earns
    [0, 1] until plates touch, which ends the episode with the penalty: ending early never
    pays. Every term is in `info` (`reward_compact`, `reward_ctrl`, `reward_contact`).
    `reset(options=...)` takes no options (any key is a ValueError).

    ## Starting State
    The `home` keyframe (2° folded on the pattern's branch) with joint velocities perturbed
    by N(0, reset_noise_scale²) rad/s.

    ## Episode End
    Terminates when two plates touch (a MuJoCo contact, a crease whose bevelled plates meet
    face to face at the fold limit, or plates that share a vertex intersecting; `info`
    `contact`) or the simulation diverges; truncated at
    `max_episode_steps` (500 steps = 5 s by default).

    ## Arguments
    `gym.make("OrigamiCompact-v0", plates=9, pattern=0, drive="free", frame_skip=40,
    reset_noise_scale=1e-3, max_rate=0.5236, height_weight=0.5, ctrl_cost_weight=0.01,
    contact_penalty=1.0, render_mode=None, width=480, height=480, camera="overview",
    analytic_info=True, randomize=None)`. `randomize`: physics randomisation
    (`origami_sim.envs.randomize`: mass, damping, servo gain, gravity tilt, delay, noise).

    ## Version History
    * v0: initial version; rewards made non-negative per step (ending early never pays) (MuJoCo >= 4.0.1, Gymnasium >= 1.4).
    """

    def __init__(
        self,
        plates: int = 9,
        pattern: int = 0,
        drive: Drive = "free",
        height_weight: float = 0.5,
        ctrl_cost_weight: float = 0.01,
        contact_penalty: float = 1.0,
        **options: Unpack[EnvOptions],
    ) -> None:
        super().__init__(plates=plates, pattern=pattern, drive=drive, **options)
        self.height_weight = batch.checked_weight("height_weight", height_weight)
        self._setup_task(ctrl_cost_weight, contact_penalty)
        self.flat_area = hull_area(self.crease_pattern.vertices[:, :2])
        self.sheet_height = self.n * math.sqrt(3) / 2
        C = self.crease_pattern.n_creases
        P = self.n_pivots
        lo = np.concatenate([np.full(C, -np.pi), np.full(C, -np.inf), np.zeros(P), [0.0, 0.0]])
        hi = np.concatenate(
            [np.full(C, np.pi), np.full(C, np.inf), np.full(P, THETA_FLAT), [np.inf, np.inf]]
        )
        self.obs_box = gym.spaces.Box(lo, hi, dtype=np.float64)
        self.observation_space = self.obs_box

    @staticmethod
    def _shape_batch(
        envs: list[OrigamiCompactEnv], meas: batch.BatchMeasure
    ) -> tuple[Array, Array]:
        """(m,) footprints and heights, each relative to the flat sheet's (1, 0 where the
        simulation diverged: a blown-up state has no shape to reward)."""
        first = envs[0]
        assert meas.plates is not None
        ok = ~meas.failed
        X = first.probe.vertex_mean(meas.plates[ok])  # (m', V, 3)
        area, height = np.ones(ok.size), np.zeros(ok.size)
        area[ok] = [hull_area(x[:, :2]) / first.flat_area for x in X]
        height[ok] = np.ptp(X[..., 2], axis=-1) / first.sheet_height
        return area, height

    @staticmethod
    def _obs_batch(meas: batch.BatchMeasure, area: Array, height: Array) -> Array:
        """(m, 2C + P + 2) observations (see the manual)."""
        return lattice_observation(meas, area[:, None], height[:, None])

    def _reset_return(self, meas: batch.BatchMeasure) -> tuple[Array, dict[str, Any]]:
        area, height = self._shape_batch([self], meas)
        info = {**self._info_batch([self], meas), "footprint": area, "height": height}
        return self._first(self._obs_batch(meas, area, height), info, meas)

    @staticmethod
    def complete_batch(
        envs: list[OrigamiCompactEnv], actions: NDArray[np.float64], meas: batch.BatchMeasure
    ) -> batch.BatchStep:
        first = envs[0]
        area, height = OrigamiCompactEnv._shape_batch(envs, meas)
        # The footprint and height terms mapped affinely onto [0, 1] (flat: hw / (1 + hw)),
        # so every step earns >= 0 and ending early never pays.
        hw = first.height_weight
        compact = np.clip(((1.0 - area) + hw * (1.0 - height)) / (1.0 + hw), 0.0, 1.0)
        penalty = np.where(meas.touching, first.contact_penalty, 0.0)
        reward, ctrl = batch.shaped_reward(compact, actions, first.ctrl_cost_weight, penalty)
        info = first._info_batch(envs, meas)
        info.update(
            footprint=area,
            height=height,
            reward_compact=compact,
            reward_ctrl=ctrl,
            reward_contact=-penalty,
            failure=batch.object_column(meas.failure),
        )
        obs = OrigamiCompactEnv._obs_batch(meas, area, height)
        return batch.finish_batch(obs, reward, meas, info, first.obs_box, envs)
