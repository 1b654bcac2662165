"""OrigamiBranch-v1: the scripted controller chooses every branch from flat; zero, random and
unbiased policies do not; the branch is judged by the kinematics; bad input is refused."""

import math

import numpy as np
import pytest

import origami_sim  # noqa: F401  (registers the envs)
from origami_sim import OrigamiError
from origami_sim.envs.branch import SHALLOWEST_END, OrigamiBranchEnv
from origami_sim.envs.scripted import scripted_branch_action
from origami_sim.kinematics.lattice.interference import folding_range
from origami_sim.patterns.trilattice import THETA_FLAT


def _episode(env: OrigamiBranchEnv, target: int, seed: int, policy: str) -> dict:
    obs, info = env.reset(seed=seed, options={"target": target})
    rng = np.random.default_rng(seed)
    for _ in range(200):
        if policy == "scripted":
            a = scripted_branch_action(env, obs)
        elif policy == "drive_only":  # the scripted drive, no bias: gravity chooses
            a = scripted_branch_action(env, obs)
            a[env.model.nu :] = 0.0
        elif policy == "zero":
            a = np.zeros(env.action_space.shape, np.float32)
        else:
            a = rng.uniform(-1, 1, env.action_space.shape).astype(np.float32)
        obs, _, term, _, info = env.step(a)
        if term:
            break
    return info


@pytest.mark.parametrize("n", [3, 4])
def test_scripted_controller_reaches_every_branch(n: int) -> None:
    env = OrigamiBranchEnv(plates=n * n)
    K = env.n_branches
    seeds = 2 if n == 3 else 1
    results = [_episode(env, p, 100 * p + s, "scripted") for p in range(K) for s in range(seeds)]
    success = [bool(r["is_success"]) for r in results]
    assert np.mean(success) >= 0.9, success
    for r in results:
        if r["is_success"]:
            assert r["branch"] == r["target"] and not r["contact"]
            assert r["branch_distance"] < math.radians(1.0) and r["depth"] == 1.0


def test_zero_random_and_unbiased_policies_fail() -> None:
    env = OrigamiBranchEnv(plates=9)
    for policy in ("zero", "random"):
        assert not any(_episode(env, p, p, policy)["is_success"] for p in range(4))
    # Without a bias the drive alone folds the sheet onto one branch, whatever the target:
    # gravity breaks the flat state's symmetry (pattern 1 for -z gravity).
    reached = {int(_episode(env, p, p, "drive_only")["branch"]) for p in range(4)}
    assert len(reached) == 1


def test_flat_start_is_no_success_and_is_on_every_branch() -> None:
    env = OrigamiBranchEnv(plates=16)
    obs, info = env.reset(seed=0)
    assert info["depth"] == 0.0 and not info["is_success"]
    assert np.allclose(info["drive_angles"], THETA_FLAT)
    C = env.crease_pattern.n_creases
    assert np.abs(obs[:C]).max() < 1e-9  # flat
    assert info["analytic_error"] < 1e-9  # every branch passes through flat
    signs = obs[2 * C + env.n_pivots : 2 * C + env.n_pivots + 3]  # then the applied bias
    assert set(signs.tolist()) <= {-1.0, 1.0}
    assert np.array_equal(signs, env.target_signs())


def test_bias_toward_valley_folds_its_row_valley() -> None:
    """The couple's sign: a valley bias on row 0 alone, drive held, folds row 0's diagonals
    positive (FOLD: valley > 0), and a mountain bias negative."""
    env = OrigamiBranchEnv(plates=9, reset_noise_scale=0.0)
    for sign in (1.0, -1.0):
        env.reset(seed=0)
        a = np.zeros(env.action_space.shape, np.float32)
        a[0], a[1] = -1.0, sign  # fold a little, bias row 0
        for _ in range(15):
            obs, *_ = env.step(a)
        row0 = env.bias_creases[env.bias_rows == 0]
        assert np.all(np.sign(obs[row0]) == sign)


def test_shallowest_end_table() -> None:
    for n in (2, 3, 4):
        ends = [folding_range(n, p).end for p in range(2 ** (n - 1))]
        assert math.degrees(max(ends)) == pytest.approx(math.degrees(SHALLOWEST_END[n]), abs=0.01)


@pytest.mark.parametrize(
    ("kw", "needle"),
    [
        ({"plates": 36}, "n in 2..5"),
        ({"plates": 10}, "perfect square"),
        ({"depth": -0.1}, "depth must be in"),
        ({"depth": math.radians(40)}, "depth must be in"),
        ({"depth": "deep"}, "depth must be a number"),
        ({"target": 4}, "target must be a folding pattern in 0..3"),
        ({"target": True}, "target must be a folding pattern"),
        ({"bias_torque": -1.0}, "bias_torque must be >= 0"),
        ({"bias_torque": math.inf}, "bias_torque must be finite"),
        ({"bias_ramp": -0.1}, "bias_ramp must be >= 0"),
        ({"bias_ramp": math.nan}, "bias_ramp must be finite"),
    ],
)
def test_bad_arguments(kw: dict[str, object], needle: str) -> None:
    with pytest.raises(OrigamiError, match=needle):
        OrigamiBranchEnv(**kw)  # type: ignore[arg-type]


def test_bad_reset_options() -> None:
    env = OrigamiBranchEnv(plates=9)
    with pytest.raises(OrigamiError, match=r"options\['target'\] must be a folding pattern"):
        env.reset(options={"target": 7})
    with pytest.raises(ValueError, match="unknown reset option"):
        env.reset(options={"branch": 1})


def test_no_crease_pattern_version_is_refused_by_name() -> None:
    import gymnasium as gym

    from origami_sim.patterns.generators import miura

    for make in (gym.make, lambda i, **kw: gym.make_vec(i, 2, "vector_entry_point", **kw)):
        with pytest.raises(OrigamiError, match="OrigamiBranch-v1 is the n² lattice's task"):
            make("OrigamiBranch-v1", sheet=miura(3, 3))


def test_thick_plates_shorten_the_depth_and_still_succeed() -> None:
    """Plates 0.02 m thick on 0.1 m sides (fold limit 90°) meet 49.8° from flat on the
    shallowest branch of n = 3: the default depth shrinks to that range less 3°, and the
    scripted controller still reaches every branch without contact (at 10° it hit contact)."""
    from origami_sim.model.mjcf import Physical

    env = OrigamiBranchEnv(plates=9, physical=Physical(thickness=0.02))
    end = max(folding_range(3, p, fold_limit=env.phys.fold_limit).end for p in range(4))
    assert env.depth_target == pytest.approx(THETA_FLAT - end - math.radians(3.0))
    assert env.depth_target < math.radians(10.0)
    results = [_episode(env, p, p, "scripted") for p in range(4)]
    assert all(r["is_success"] and not r["contact"] for r in results)
    with pytest.raises(OrigamiError, match="depth must be in"):
        OrigamiBranchEnv(plates=9, physical=Physical(thickness=0.02), depth=math.radians(10))


def test_the_bias_ramps_and_is_observed() -> None:
    """v1: the applied bias is set at the first step, then follows the commanded one at most
    2·dt/bias_ramp a step (a swing from +1 to -1 takes bias_ramp = 0.1 s, 10 steps), and ends
    the observation; v0 (its spec's bias_ramp=0) sets it at once and observes only the
    targets."""
    import gymnasium as gym

    env = OrigamiBranchEnv(plates=9)
    obs, _ = env.reset(seed=0)
    rows = env.n - 1
    assert env.observation_space.shape == (obs.size,) and np.all(obs[-rows:] == 0.0)
    a = np.zeros(env.action_space.shape, np.float32)
    a[env.model.nu :] = 1.0
    obs, *_ = env.step(a)
    np.testing.assert_allclose(obs[-rows:], 1.0)  # from rest: at once
    a[env.model.nu :] = -1.0
    seen = []
    for _ in range(12):
        obs, *_ = env.step(a)
        seen.append(obs[-rows:].copy())
    step = 2 * env.dt / 0.1
    np.testing.assert_allclose(seen[0], 1.0 - step)
    np.testing.assert_allclose(seen[3], 1.0 - 4 * step)
    np.testing.assert_allclose(seen[-1], -1.0)  # saturated at the command
    v0 = gym.make("OrigamiBranch-v0").unwrapped
    o0, _ = v0.reset(seed=0)
    assert v0.bias_ramp == 0.0 and o0.size == obs.size - rows
    v0.step(-a)
    v0.step(a)
    np.testing.assert_allclose(v0.bias_now, -1.0)


def test_bang_bang_biases_no_longer_diverge() -> None:
    """Random ±1 actions on every entry (seed s: reset(seed=s), actions from
    default_rng(s)): v0, the bias set at once, diverged in 7 of seeds 0..199 (measured), 90,
    143 and 157 within 20 steps; v1 runs the same seeds' actions to the end without failure
    (0 of 200 episodes of another random sequence diverged, against 2 of 60 with v0)."""
    import gymnasium as gym

    def run(env_id: str, seed: int) -> tuple[int, object]:
        env = gym.make(env_id)
        env.reset(seed=seed)
        rng = np.random.default_rng(seed)
        info: dict = {}
        steps = 0
        while steps < 200:
            _, _, term, trunc, info = env.step(rng.choice([-1.0, 1.0], env.action_space.shape))
            steps += 1
            if term or trunc:
                break
        return steps, info.get("failure")

    for seed in (90, 143, 157):
        steps, failure = run("OrigamiBranch-v0", seed)
        assert failure and steps <= 25, (seed, steps, failure)  # the test can fail
        steps, failure = run("OrigamiBranch-v1", seed)
        assert steps == 200 and not failure, (seed, steps, failure)
