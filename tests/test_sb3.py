"""The Stable-Baselines3 adapter over the native vector env (runs where the rl extra is
installed: scripts/check.py, and so CI, installs it on a CPU build of torch)."""

import importlib.util
import math

import numpy as np
import pytest

pytestmark = pytest.mark.skipif(
    importlib.util.find_spec("stable_baselines3") is None,
    reason="stable-baselines3 is not installed (pip install -e '.[rl]')",
)


def test_same_step_reset_with_the_terminal_observation() -> None:
    from origami_sim.envs.sb3 import sb3_vec_env

    venv = sb3_vec_env("OrigamiFold-v0", 3, seed=0, max_episode_steps=5, target=0.8)
    obs = venv.reset()
    assert obs.shape == (3, *venv.observation_space.shape)
    for k in range(5):
        venv.step_async(np.zeros((3, 1), np.float32))
        obs, rew, dones, infos = venv.step_wait()
        assert rew.dtype == np.float32 and len(infos) == 3
        assert dones.all() == (k == 4)
    for i, info in enumerate(infos):
        assert info["TimeLimit.truncated"] is True
        assert not np.array_equal(info["terminal_observation"], obs[i])
    # The returned observations are reset ones: every env back at home (θ = 58°).
    for e in venv.vec.envs:
        assert float(np.mean(e.measure()[1])) == pytest.approx(math.radians(58), abs=1e-3)
    # And the next step is an ordinary step, not a second reset.
    venv.step_async(np.zeros((3, 1), np.float32))
    _, _, dones, _ = venv.step_wait()
    assert not dones.any() and all(v == 1 for v in venv.vec._elapsed)
    venv.close()


def test_ppo_learns_on_it() -> None:
    from stable_baselines3 import PPO
    from stable_baselines3.common.logger import Logger

    from origami_sim.envs.sb3 import sb3_vec_env

    venv = sb3_vec_env("OrigamiFold-v0", 2, seed=0, analytic_info=False)
    model = PPO("MlpPolicy", venv, n_steps=64, batch_size=64, seed=0, device="cpu", verbose=0)
    model.set_logger(Logger(folder=None, output_formats=[]))  # SB3's default makes a temp dir
    model.learn(total_timesteps=256)
    assert model.num_timesteps >= 256
    venv.close()
