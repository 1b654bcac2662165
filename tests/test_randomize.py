"""Physics randomisation: validated ranges, drawn at reset from the env's seed (reproducible,
within range, never compounding), delay and noise as documented, own models in the vector
env, every task accepts it."""

import math

import gymnasium as gym
import numpy as np
import pytest
from conftest import assert_same_rollout, native_and_sync

import origami_sim  # noqa: F401  (registers the envs)
from origami_sim import OrigamiError
from origami_sim.envs.fold import OrigamiFoldEnv
from origami_sim.envs.randomize import Randomization
from origami_sim.patterns.generators import miura


@pytest.mark.parametrize(
    ("value", "needle"),
    [
        ({"mass": (0.5, 20.0)}, "randomize mass must be a range"),
        ({"mass": (2.0, 1.0)}, "randomize mass must be a range"),
        ({"damping": 3.0}, "randomize damping must be a range"),
        ({"servo_gain": (0.0, 1.0)}, "randomize servo_gain"),
        ({"gravity_tilt": 2.0}, "randomize gravity_tilt must be a number in"),
        ({"gravity_tilt": math.nan}, "randomize gravity_tilt"),
        ({"action_delay": (0, 1.5)}, "randomize action_delay"),
        ({"action_delay": (0, 11)}, "randomize action_delay"),
        ({"action_noise": -0.1}, "randomize action_noise"),
        ({"observation_noise": True}, "randomize observation_noise"),
        ({"friction": (0.5, 1.0)}, r"unknown randomize key\(s\) \['friction'\]; valid: mass"),
        ("standard", "randomize must be None, True, a dict"),
    ],
)
def test_bad_ranges_are_refused(value: object, needle: str) -> None:
    with pytest.raises(OrigamiError, match=needle):
        OrigamiFoldEnv(randomize=value)


def test_drawn_within_range_from_nominal_and_seeded() -> None:
    r = Randomization.standard()
    env = OrigamiFoldEnv(randomize=True)
    nominal = OrigamiFoldEnv()
    ids = env.probe.body_ids
    m0, k0 = nominal.model.body_mass[ids], nominal.model.actuator_gainprm[0, 0]
    draws = []
    for seed in range(12):
        env.reset(seed=seed)
        s = env.model.body_mass[ids] / m0
        assert np.allclose(s, s[0]) and r.mass[0] <= s[0] <= r.mass[1]  # never compounding
        g = env.model.actuator_gainprm[0, 0] / k0
        assert r.servo_gain[0] <= g <= r.servo_gain[1]
        assert env.model.actuator_biasprm[0, 1] == pytest.approx(-env.model.actuator_gainprm[0, 0])
        G = env.model.opt.gravity
        assert np.linalg.norm(G) == pytest.approx(9.81)
        assert math.acos(-G[2] / np.linalg.norm(G)) <= r.gravity_tilt + 1e-12
        assert 0 <= env._delay <= 2
        draws.append(s[0])
    assert len(set(draws)) == len(draws)  # different seeds, different physics
    env.reset(seed=3)
    a = env.model.body_mass.copy()
    env.reset(seed=3)
    assert np.array_equal(a, env.model.body_mass)
    assert np.array_equal(nominal.model.body_mass[ids], m0)  # the nominal env is untouched


def test_randomised_episodes_are_bit_identical_under_a_seed() -> None:
    def run() -> list[np.ndarray]:
        env = gym.make("OrigamiBranch-v1", randomize=True)
        obs, _ = env.reset(seed=5)
        out, rng = [obs], np.random.default_rng(0)
        for _ in range(20):
            obs, *_ = env.step(rng.uniform(-1, 1, env.action_space.shape))
            out.append(obs)
        return out

    a, b = run(), run()
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))


def test_action_delay_holds_the_drive_for_that_many_steps() -> None:
    env = OrigamiFoldEnv(randomize={"action_delay": (3, 3)}, reset_noise_scale=0.0)
    env.reset(seed=0)
    ctrl = [float(env.drive_targets()[0])]
    for _ in range(5):
        env.step(np.array([-1.0], np.float32))
        ctrl.append(float(env.drive_targets()[0]))
    step = env.max_rate * env.dt
    assert np.allclose(np.diff(ctrl), [0, 0, 0, -step, -step])


def test_observation_noise_leaves_info_true_and_obs_in_bounds() -> None:
    env = OrigamiFoldEnv(randomize={"observation_noise": 0.05})
    obs, info = env.reset(seed=1)
    C = env.crease_pattern.n_creases
    noise = obs[:C] - info["fold_angles"]
    assert 0.01 < noise.std() < 0.1
    for _ in range(5):
        obs, *_ = env.step(np.array([-1.0], np.float32))
        assert env.observation_space.contains(obs)


def test_vector_env_owns_a_model_per_env_and_matches_sync() -> None:
    kw = {"randomize": True, "analytic_info": False}
    native, sync = native_and_sync("OrigamiFold-v0", 3, **kw)
    envs = native.unwrapped.envs  # type: ignore[attr-defined]
    assert len({id(e.model) for e in envs}) == 3
    assert_same_rollout(native, sync, seed=11, steps=15, rng_seed=2)
    masses = {float(e.model.body_mass[e.probe.body_ids[0]]) for e in envs}
    assert len(masses) == 3


@pytest.mark.parametrize(
    "make",
    [
        lambda: gym.make("OrigamiCompact-v0", randomize=True),
        lambda: gym.make("OrigamiFold-v0", sheet=miura(3, 3), randomize=True),
        lambda: gym.make("OrigamiCompact-v0", sheet=miura(3, 3), randomize=True),
    ],
)
def test_every_task_accepts_it(make) -> None:  # type: ignore[no-untyped-def]
    env = make()
    env.reset(seed=0)
    g0 = env.unwrapped.model.opt.gravity.copy()
    for _ in range(3):
        env.step(env.action_space.sample())
    env.reset(seed=1)
    assert not np.array_equal(g0, env.unwrapped.model.opt.gravity)


@pytest.mark.filterwarnings("ignore:.*infinity.*:UserWarning")
@pytest.mark.parametrize(
    ("env_id", "kw"),
    [
        ("OrigamiBranch-v1", {}),
        ("OrigamiShape-v0", {}),
        ("OrigamiFold-v0", {"target_motion": 0.5}),
        ("OrigamiCompact-v0", {}),
    ],
)
def test_checker_passes_with_randomisation(env_id: str, kw: dict) -> None:
    from gymnasium.utils.env_checker import check_env

    check_env(gym.make(env_id, randomize=True, **kw).unwrapped, skip_render_check=True)
