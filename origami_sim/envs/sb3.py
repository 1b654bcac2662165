"""Stable-Baselines3 on the native vector env: a small adapter to SB3's ``VecEnv``.

SB3 takes its own ``VecEnv`` interface, not a Gymnasium ``VectorEnv``, and resets an env in the
same step that ends it: the step returns the reset observation, with the final one in
``infos[i]["terminal_observation"]`` and ``infos[i]["TimeLimit.truncated"]`` for a time limit.
:func:`sb3_vec_env` wraps an :class:`~origami_sim.envs.vector.OrigamiVectorEnv` that way
(physics still in its thread pool): ``PPO("MlpPolicy", sb3_vec_env("OrigamiFold-v0", 8))``.
Needs the ``rl`` extra (stable-baselines3).
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from origami_sim.envs.vector import OrigamiVectorEnv
from origami_sim.errors import OrigamiError


def sb3_vec_env(env_id: str, num_envs: int, seed: int | None = None, **kwargs: Any) -> Any:
    """A Stable-Baselines3 ``VecEnv`` over ``gym.make_vec(env_id, num_envs,
    vectorization_mode="vector_entry_point", **kwargs)``."""
    try:
        from stable_baselines3.common.vec_env.base_vec_env import VecEnv
    except ImportError:
        raise OrigamiError(
            "the SB3 adapter needs stable-baselines3: pip install -e '.[rl]'"
        ) from None

    class OrigamiSB3VecEnv(VecEnv):
        """SB3 semantics (same-step reset) over the native vector env."""

        def __init__(self) -> None:
            vec = gym.make_vec(
                env_id, num_envs=num_envs, vectorization_mode="vector_entry_point", **kwargs
            )
            self.vec: OrigamiVectorEnv = vec.unwrapped  # type: ignore[assignment]
            super().__init__(
                num_envs, self.vec.single_observation_space, self.vec.single_action_space
            )
            self._actions: np.ndarray | None = None
            self._seed = seed

        def reset(self) -> np.ndarray:
            obs, _ = self.vec.reset(seed=self._seed)
            self._seed = None  # later resets continue each env's random stream
            return obs

        def step_async(self, actions: np.ndarray) -> None:
            self._actions = np.asarray(actions, dtype=np.float64).reshape(
                self.vec.action_space.shape
            )

        def step_wait(self) -> Any:
            assert self._actions is not None
            obs, rew, term, trunc, info = self.vec.step(self._actions)
            dones = term | trunc
            infos: list[dict[str, Any]] = []
            for i in range(self.num_envs):
                d = {k: v[i] for k, v in info.items() if not k.startswith("_")}
                if dones[i]:
                    d["terminal_observation"] = obs[i].copy()
                    d["TimeLimit.truncated"] = bool(trunc[i] and not term[i])
                    # Same-step reset, as SB3 expects (and so no next-step reset is left).
                    obs[i], _ = self.vec.envs[i].reset()
                    self.vec._autoreset[i] = False
                    self.vec._elapsed[i] = 0
                infos.append(d)
            return obs, rew.astype(np.float32), dones, infos

        def close(self) -> None:
            self.vec.close()

        def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
            return [getattr(self.vec.envs[i], attr_name) for i in self._get_indices(indices)]

        def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
            for i in self._get_indices(indices):
                setattr(self.vec.envs[i], attr_name, value)

        def env_method(
            self, method_name: str, *args: Any, indices: Any = None, **kw: Any
        ) -> list[Any]:
            return [
                getattr(self.vec.envs[i], method_name)(*args, **kw)
                for i in self._get_indices(indices)
            ]

        def env_is_wrapped(self, wrapper_class: Any, indices: Any = None) -> list[bool]:
            return [False for _ in self._get_indices(indices)]

        def get_images(self) -> list[Any]:
            return [e.render() for e in self.vec.envs]

    return OrigamiSB3VecEnv()
