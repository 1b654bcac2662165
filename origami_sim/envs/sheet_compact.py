"""OrigamiCompact-v0 on any crease pattern: fold as compactly as possible, plates apart."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from numpy.typing import NDArray

from origami_sim.envs import batch
from origami_sim.envs.base import hull_area
from origami_sim.envs.sheet import OrigamiSheetFoldEnv

Array = NDArray[np.float64]


class OrigamiSheetCompactEnv(OrigamiSheetFoldEnv):
    """
    ## Description
    The Compact task of :class:`~origami_sim.envs.compact.OrigamiCompactEnv` on any rigid
    crease pattern (``fold=`` a FOLD or SVG file, or ``sheet=``): one servo per driving crease;
    fold the sheet so that its footprint (the area of the vertices' convex hull on the base
    plane) and its height are as small as possible, without plates touching.

    ## Action Space
    As OrigamiFold-v0 on a crease pattern: `Box(-1, 1, (d,), float32)`, each entry moving its
    driving crease's servo target by `action · max_rate · dt`.

    ## Observation Space
    `Box(float64)` of size 2C + d + 2: every crease's fold angle [rad] and rate [rad/s], the
    driving creases' fold angles [rad], the footprint / the flat sheet's, the height (z
    extent) / the flat sheet's larger side.

    ## Rewards
    `reward = c · (1 - ctrl_cost_weight · mean(a²)) - contact_penalty · contact`,
    `c = clip(((1 - A) + height_weight · (1 - H)) / (1 + height_weight), 0, 1)` with A, H the
    batch.observed footprint and height ratios (`height_weight = 0.5`): [0, 1] a step until plates
    touch, which ends the episode (ending early never pays). `info`: every term, `footprint`,
    `height`.

    ## Starting State, Episode End, Arguments
    As OrigamiFold-v0 on a crease pattern (no target: `target` and `reset(options=...)` take
    none), plus `height_weight`. Truncated at `max_episode_steps` (500).

    ## Version History
    * v0: the Compact task on any crease pattern.
    """

    def __init__(self, height_weight: float = 0.5, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.height_weight = batch.checked_weight("height_weight", height_weight)
        C, d = self.mech.rigid.n_creases, len(self._act_qadr)
        lo = np.concatenate([np.full(C, -np.pi), np.full(C, -np.inf), np.full(d, -np.pi), [0, 0]])
        hi = np.concatenate([np.full(C, np.pi), np.full(C, np.inf), np.full(d, np.pi), [2, 2]])
        self.obs_box = gym.spaces.Box(lo, hi, dtype=np.float64)
        self.observation_space = self.obs_box
        self.flat_area = hull_area(self.mech.rigid.vertices3[:, :2])

    reset_keys: tuple[str, ...] = ()

    @staticmethod
    def _shape_batch(envs: list[OrigamiSheetCompactEnv]) -> tuple[Array, Array]:
        """(m,) footprints and heights relative to the flat sheet's (1, 0 where a state is
        not finite)."""
        first = envs[0]
        X = first.vertex_copies(envs)  # type: ignore[arg-type]
        area, height = np.ones(len(envs)), np.zeros(len(envs))
        for k in range(len(envs)):
            if np.isfinite(X[k]).all():
                area[k] = hull_area(X[k][:, :2]) / first.flat_area
                height[k] = float(np.ptp(X[k][:, 2])) / first.flat_size
        return area, height

    @staticmethod
    def _obs_batch(envs: list[OrigamiSheetFoldEnv], meas: batch.BatchMeasure) -> Array:
        first: Any = envs[0]
        area, height = OrigamiSheetCompactEnv._shape_batch(envs)  # type: ignore[arg-type]
        obs = np.concatenate(
            [np.clip(meas.fold, -np.pi, np.pi), meas.rates, first.driving_batch(envs),
             area[:, None], height[:, None]],
            axis=1,
        )  # fmt: skip
        obs = np.where(np.isfinite(obs), obs, 0.0)
        return np.asarray(np.clip(obs, first.obs_box.low, first.obs_box.high), np.float64)

    @staticmethod
    def complete_batch(  # type: ignore[override]
        envs: list[OrigamiSheetCompactEnv], actions: NDArray[np.float64], meas: batch.BatchMeasure
    ) -> batch.BatchStep:
        first = envs[0]
        obs = OrigamiSheetCompactEnv._obs_batch(envs, meas)  # type: ignore[arg-type]
        area, height = obs[:, -2], obs[:, -1]
        hw = first.height_weight
        compact = np.clip(((1.0 - area) + hw * (1.0 - height)) / (1.0 + hw), 0.0, 1.0)
        penalty = np.where(meas.touching, first.contact_penalty, 0.0)
        reward, ctrl = batch.shaped_reward(compact, actions, first.ctrl_cost_weight, penalty)
        info = first._info_batch(envs, meas)  # type: ignore[arg-type]
        info.pop("fold_param_target", None)  # no target in this task
        info.update(
            footprint=area, height=height, reward_compact=compact, reward_ctrl=ctrl,
            reward_contact=-penalty, failure=batch.object_column(meas.failure),
        )  # fmt: skip
        obs = batch.observed(envs, obs, first.obs_box)
        return batch.BatchStep(obs, reward, meas.touching | meas.failed, info)
