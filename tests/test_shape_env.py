"""OrigamiShape-v0: targets from the reachable set, the shape distance, the scripted
controller (inverse kinematics, then servos) reaching them, zero failing, bad input."""

import math

import numpy as np
import pytest

import origami_sim  # noqa: F401  (registers the envs)
from origami_sim import OrigamiError
from origami_sim.envs.scripted import scripted_policy
from origami_sim.envs.shape import SHAPE_TOL, OrigamiShapeEnv
from origami_sim.kinematics.geometry import aligned_rms
from origami_sim.kinematics.lattice.forward import forward


def test_aligned_rms_ignores_rigid_motions() -> None:
    from scipy.spatial.transform import Rotation

    Y = np.random.default_rng(0).normal(size=(12, 3))
    X = Rotation.from_euler("xyz", [0.3, -1.0, 2.0]).apply(Y) + np.array([1.0, -2.0, 0.5])
    assert aligned_rms(X, Y) < 1e-12
    assert aligned_rms(X * 1.1, Y) > 0.01
    assert aligned_rms(np.full_like(X, np.nan), Y) == math.inf


def test_targets_are_reachable_interference_free_states() -> None:
    env = OrigamiShapeEnv(plates=16)
    lo, hi = env.gap_bounds()
    for seed in range(5):
        obs, info = env.reset(seed=seed)
        g = info["target_gaps"]
        assert np.all((lo <= g) & (g <= hi))
        st = forward(4, 0, g[None], "free")
        assert st.exists[0]
        C = env.crease_pattern.n_creases
        assert np.allclose(obs[-C:], st.fold[0])
        assert np.abs(st.fold[0]).max() < env.phys.fold_limit


def test_home_target_is_reached_at_once() -> None:
    env = OrigamiShapeEnv(plates=9, reset_noise_scale=0.0)
    _, info = env.reset(seed=0, options={"target": env.home_gaps})
    assert info["shape_rms"] < 1e-5 and info["is_success"]


@pytest.mark.parametrize("n", [3, 4])
def test_scripted_reaches_the_shape_and_zero_does_not(n: int) -> None:
    env = OrigamiShapeEnv(plates=n * n)
    policy = scripted_policy(env)
    for seed in range(3):
        obs, info = env.reset(seed=seed)
        zero_rms = info["shape_rms"]
        for _ in range(300):
            obs, _, term, _, info = env.step(policy(obs))
            assert not term
        assert info["is_success"] and info["shape_rms"] < SHAPE_TOL
        assert zero_rms > SHAPE_TOL  # where zero stays (home), the target is not


@pytest.mark.parametrize(
    ("options", "needle"),
    [
        ({"target": [0.9]}, "must be 2 finite gaps"),
        ({"target": [0.9, 2.0]}, "must be 2 finite gaps in"),
        ({"target": "wide"}, "must be 2 gaps"),
        ({"target": [0.05, 0.05]}, "no interference-free state"),
        ({"shape": 1}, "unknown reset option"),
    ],
)
def test_bad_reset_options(options: dict, needle: str) -> None:
    env = OrigamiShapeEnv(plates=9)
    with pytest.raises((OrigamiError, ValueError), match=needle):
        env.reset(seed=0, options=options)


def test_one_pivot_is_refused() -> None:
    with pytest.raises(OrigamiError, match="n = 2 has one: use OrigamiFold-v0"):
        OrigamiShapeEnv(plates=4)
