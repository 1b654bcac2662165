"""OrigamiShape-v0 on a crease pattern with two DOF (a degree-5 vertex): Gymnasium's checker,
targets that close, the scripted controller reaching them, the native vector env, bad input."""

import gymnasium as gym
import numpy as np
import pytest
from conftest import assert_same_rollout, native_and_sync
from gymnasium.utils.env_checker import check_env

import origami_sim  # noqa: F401  (registers the envs)
from origami_sim import OrigamiError
from origami_sim.envs.scripted import scripted_policy
from origami_sim.envs.sheet_shape import OrigamiSheetShapeEnv
from origami_sim.kinematics import rigid
from origami_sim.patterns.generators import miura, single_vertex

VERTEX = single_vertex([70, 60, 80, 50, 100], "MVMVV")  # degree 5: two DOF


@pytest.mark.filterwarnings("ignore:.*infinity.*:UserWarning")
def test_checker_and_targets_close() -> None:
    env = gym.make("OrigamiShape-v0", sheet=VERTEX)
    e = env.unwrapped
    assert isinstance(e, OrigamiSheetShapeEnv) and env.action_space.shape == (2,)
    check_env(e, skip_render_check=True)
    for seed in range(3):
        obs, info = env.reset(seed=seed)
        C = e.mech.rigid.n_creases
        assert rigid.closure_error(e.mech.rigid, obs[-C:]) < 1e-9
        assert np.allclose(obs[-C:][e.D], info["target_values"])


def test_scripted_reaches_the_shape_and_zero_does_not() -> None:
    env = gym.make("OrigamiShape-v0", sheet=VERTEX)
    policy = scripted_policy(env)
    zero = np.zeros(2, np.float32)
    for seed in range(3):
        for act in (policy, lambda obs: zero):
            obs, info = env.reset(seed=seed)
            for _ in range(300):
                obs, _, term, _, info = env.step(act(obs))
                assert not term
            assert info["is_success"] == (act is policy), info["shape_rms"]


def test_vector_env_matches_sync() -> None:
    kw = {"sheet": VERTEX, "analytic_info": False}
    native, sync = native_and_sync("OrigamiShape-v0", 2, **kw)
    assert_same_rollout(native, sync, seed=3, steps=10)


def test_one_dof_and_bad_targets_are_refused() -> None:
    with pytest.raises(OrigamiError, match=r"needs a crease pattern driven by >= 2 creases"):
        OrigamiSheetShapeEnv(sheet=miura(3, 3))
    env = OrigamiSheetShapeEnv(sheet=VERTEX)
    with pytest.raises(OrigamiError, match=r"options\['target'\] must be 2 finite fold angles"):
        env.reset(options={"target": [0.1]})
    with pytest.raises(OrigamiError, match="gives no interference-free state"):
        env.reset(options={"target": [3.1, -3.1]})


def test_target_from_a_fold_file_of_the_folded_form(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """A target given as FOLD (the same pattern, edges_foldAngle the folded form): the env
    takes that state, the scripted controller reaches it; a file of another pattern, or an
    angle off the branch, is refused by name."""
    import dataclasses
    import math

    env = OrigamiSheetShapeEnv(sheet=VERTEX)
    _, info = env.reset(seed=4)
    rho = env.target_fold.copy()
    deg = np.full(len(VERTEX.edges), np.nan)
    deg[env.mech.rigid.crease_edge] = np.degrees(rho)
    good = tmp_path / "shape.fold"
    dataclasses.replace(VERTEX, fold_angle=deg).write(good)
    obs, info = env.reset(seed=0, options={"target": str(good)})
    assert np.abs(env.target_fold - rho).max() < math.radians(1e-4)
    policy = scripted_policy(env)
    for _ in range(300):
        obs, _, _, _, info = env.step(policy(obs))
    assert info["is_success"]
    off = deg.copy()
    off[env.mech.rigid.crease_edge[0]] += 5.0  # no longer a state of the branch
    bad = tmp_path / "off.fold"
    dataclasses.replace(VERTEX, fold_angle=off).write(bad)
    with pytest.raises(OrigamiError, match="not an interference-free state"):
        env.reset(options={"target": str(bad)})
    other = tmp_path / "miura.fold"
    miura(2, 2).write(other)
    with pytest.raises(OrigamiError, match="gives no fold angle for crease"):
        env.reset(options={"target": str(other)})
