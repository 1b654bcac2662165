"""The native vector envs: Gymnasium's checks, bit-identical to the sync vector env built from
N separate envs (same seeds, same actions, through truncation and autoreset), bad actions."""

import math
from collections.abc import Callable

import gymnasium as gym
import numpy as np
import pytest
from conftest import assert_same_rollout, native_and_sync
from gymnasium.vector import AutoresetMode

import origami_sim  # noqa: F401  (registers the envs)
from origami_sim import OrigamiError
from origami_sim.envs.fold import OrigamiFoldEnv
from origami_sim.envs.vector import OrigamiVectorEnv

IDS = ["OrigamiFold-v0", "OrigamiCompact-v0", "OrigamiBranch-v1", "OrigamiShape-v0"]


@pytest.mark.parametrize("env_id", IDS)
def test_spaces_and_metadata(env_id: str) -> None:
    v = gym.make_vec(env_id, num_envs=3, vectorization_mode="vector_entry_point")
    single = gym.make(env_id)
    assert isinstance(v.unwrapped, OrigamiVectorEnv)
    assert v.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    assert v.single_observation_space == single.observation_space
    assert v.single_action_space == single.action_space
    assert v.observation_space.shape == (3, *single.observation_space.shape)
    assert v.action_space.shape == (3, *single.action_space.shape)
    obs, info = v.reset(seed=0)
    assert obs.shape == v.observation_space.shape and v.observation_space.contains(obs)
    assert "fold_angles" in info and info["_fold_angles"].all()
    v.close()
    single.close()


@pytest.mark.parametrize("env_id", IDS)
def test_bit_identical_to_separate_envs(env_id: str, same_infos: Callable[..., None]) -> None:
    """Same seeds and actions as gym.make_vec(sync) over N separate envs: every observation,
    reward, termination and truncation equal bit for bit, across the time limit (so through
    truncation and the next-step autoreset too)."""
    spec = gym.spec(env_id)
    assert spec.max_episode_steps is not None
    n, steps = 3, spec.max_episode_steps + 20
    kw = {"analytic_info": False}
    native, sync = native_and_sync(env_id, n, **kw)
    truncated = assert_same_rollout(native, sync, seed=7, steps=steps, rng_seed=1, infos=same_infos)
    assert truncated == n  # every env hit the time limit once and was reset after it
    native.close()
    sync.close()


def test_terminated_env_resets_on_the_next_step() -> None:
    """Folding at full rate ends each episode where the plates meet; the next step returns
    that env's reset observation with reward 0 and no termination, ignoring its action."""
    v = gym.make_vec(
        "OrigamiFold-v0", num_envs=2, vectorization_mode="vector_entry_point", target=0.8
    )
    v.reset(seed=0)
    ended = None
    for _ in range(300):
        _, _, term, _, info = v.step(np.full((2, 1), -1.0, dtype=np.float32))
        if term.any():
            ended = int(np.argmax(term))
            break
    assert ended is not None and info["contact"][ended]
    _, rew2, term2, trunc2, _ = v.step(np.full((2, 1), -1.0, dtype=np.float32))
    assert rew2[ended] == 0.0 and not term2[ended] and not trunc2[ended]
    # The reset observation: back at home (the drive at 58°).
    env = v.unwrapped.envs[ended]  # type: ignore[attr-defined]
    assert float(np.mean(env.measure()[1])) == pytest.approx(
        math.radians(58), abs=math.radians(0.1)
    )
    v.close()


def test_bad_actions_change_nothing() -> None:
    v = OrigamiVectorEnv(OrigamiFoldEnv, 2, max_episode_steps=10)
    v.reset(seed=0)
    before = [e.data.qpos.copy() for e in v.envs]
    with pytest.raises(ValueError, match="shape"):
        v.step(np.zeros((3, 1)))
    bad = np.zeros((2, 1))
    bad[1, 0] = np.nan
    with pytest.raises(ValueError, match="finite"):
        v.step(bad)
    for e, q in zip(v.envs, before, strict=True):
        assert np.array_equal(e.data.qpos, q) and e.data.time == 0.0
    v.close()


@pytest.mark.parametrize(
    "kw,needle",
    [
        ({"num_envs": 0}, "num_envs"),
        ({"num_envs": 2, "threads": 0}, "threads"),
        ({"num_envs": 2, "max_episode_steps": 0}, "max_episode_steps"),
        ({"num_envs": 2, "render_envs": "some"}, "render_envs"),
        ({"num_envs": 2, "plates": 10}, "perfect square"),
    ],
)
def test_bad_arguments(kw: dict[str, object], needle: str) -> None:
    with pytest.raises(OrigamiError, match=needle):
        OrigamiVectorEnv(OrigamiFoldEnv, **kw)  # type: ignore[arg-type]


def test_render_first_or_all() -> None:
    v = OrigamiVectorEnv(
        OrigamiFoldEnv, 2, render_mode="rgb_array", width=64, height=48, render_envs="all"
    )
    v.reset(seed=0)
    frames = v.render()
    assert isinstance(frames, tuple) and len(frames) == 2 and frames[0].shape == (48, 64, 3)
    v.close()
    w = OrigamiVectorEnv(OrigamiFoldEnv, 2, render_mode="rgb_array", width=64, height=48)
    w.reset(seed=0)
    assert w.render().shape == (48, 64, 3)
    w.close()


def test_one_model_shared() -> None:
    v = OrigamiVectorEnv(OrigamiFoldEnv, 4)
    assert len({id(e.model) for e in v.envs}) == 1
    assert len({id(e.data) for e in v.envs}) == 4
    v.close()


def test_gymnasium_vector_wrappers_see_every_episode() -> None:
    """Gymnasium's own vector wrappers on the native env: RecordEpisodeStatistics reports
    each episode's return and length as the rewards and steps summed here (through contact
    terminations and the next-step autoreset), under observation normalisation."""
    from gymnasium.wrappers.vector import NormalizeObservation, RecordEpisodeStatistics

    n = 3
    base = gym.make_vec(
        "OrigamiFold-v0", num_envs=n, vectorization_mode="vector_entry_point", target=0.8
    )
    v = NormalizeObservation(RecordEpisodeStatistics(base))
    v.reset(seed=0)
    ret, length, seen = np.zeros(n), np.zeros(n, dtype=int), 0
    resetting = np.zeros(n, dtype=bool)
    for _ in range(250):
        _, r, term, trunc, info = v.step(np.full((n, 1), -1.0, dtype=np.float32))
        ret[~resetting] += r[~resetting]
        length[~resetting] += 1
        ended = term | trunc
        if ended.any():
            assert np.array_equal(info["_episode"], ended)
            assert np.allclose(info["episode"]["r"][ended], ret[ended])
            assert np.array_equal(info["episode"]["l"][ended], length[ended])
            seen += int(ended.sum())
        ret[ended], length[ended] = 0.0, 0
        resetting = ended
    assert seen >= n  # folding at full rate: every env's plates met at least once
    v.close()


def test_one_env_diverging_ends_only_its_episode(same_infos: Callable[..., None]) -> None:
    """One env's state blown up (joint velocities of 1e9, as a bad step leaves them) while the
    other holds: the batched step ends that env's episode with its failure and a finite,
    in-bounds observation, the other goes on, and both match the sync vector env bit for bit
    through it. (A 10 ms step blew up the lattice's own model folding at full rate; the one
    model's servo gains follow the step, and it folds to the range end and holds.)"""
    kw = {"frame_skip": 4, "target": math.radians(40)}
    native = gym.make_vec(
        "OrigamiFold-v0", num_envs=2, vectorization_mode="vector_entry_point", **kw
    )
    sync = gym.make_vec("OrigamiFold-v0", num_envs=2, vectorization_mode="sync", **kw)
    native.reset(seed=0)
    sync.reset(seed=0)
    for v in (native, sync):
        v.unwrapped.envs[0].unwrapped.data.qvel[:] = 1e9
    act = np.array([[-1.0], [0.0]], dtype=np.float32)
    failed = None
    for _ in range(200):
        a, b = native.step(act), sync.step(act)
        for x, y in zip(a[:4], b[:4], strict=True):
            assert np.array_equal(x, y)
        same_infos(a[4], b[4])
        if a[2][0]:
            failed = a
            break
    assert failed is not None, "the blown-up env did not end its episode"
    obs, _, term, _, info = failed
    assert info["failure"][0] is not None and info["failure"][1] is None and not term[1]
    assert np.isfinite(obs).all() and native.observation_space.contains(obs)
    native.close()
    sync.close()
