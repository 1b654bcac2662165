"""OrigamiFold-v0 on a crease pattern: checker, determinism, the reference in info, errors."""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import gymnasium as gym
import mujoco
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import origami_sim  # noqa: F401  (registers the envs)
from origami_sim import OrigamiError
from origami_sim.envs.sheet import OrigamiSheetFoldEnv
from origami_sim.patterns.generators import miura, single_vertex

unbounded = pytest.mark.filterwarnings("ignore:.*infinity.*:UserWarning")


@pytest.fixture(scope="module")
def miura_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    f = tmp_path_factory.mktemp("env") / "m.fold"
    miura(2, 3, angle=55.0).write(f)
    return f


@unbounded
def test_check_env_with_a_fold_file(miura_file: Path) -> None:
    from gymnasium.utils.passive_env_checker import env_render_passive_checker

    env = gym.make("OrigamiFold-v0", fold=str(miura_file))
    assert isinstance(env.unwrapped, OrigamiSheetFoldEnv)
    check_env(env.unwrapped, skip_render_check=True)
    assert env.spec is not None and env.spec.max_episode_steps == 300
    env.close()
    for mode in ("rgb_array", "depth_array"):
        e = gym.make("OrigamiFold-v0", fold=str(miura_file), render_mode=mode, width=64, height=48)
        e.reset(seed=0)
        env_render_passive_checker(e.unwrapped)
        e.close()


def test_deterministic_and_checked_against_the_path_follower() -> None:
    def run(seed: int) -> tuple[np.ndarray, list[float], list[float]]:
        env = gym.make("OrigamiFold-v0", sheet=single_vertex([60, 70, 80, 70, 80]))
        obs, info = env.reset(seed=seed)
        act = np.sign(env.unwrapped.mech.drive.targets).astype(np.float32)  # type: ignore[attr-defined]
        rewards, errs = [], []
        for _ in range(60):
            obs, r, term, _trunc, info = env.step(act)
            rewards.append(r)
            errs.append(info["reference_error"])
            assert not term
        env.close()
        return obs, rewards, errs

    a, ra, ea = run(3)
    b, rb, _ = run(3)
    np.testing.assert_array_equal(a, b)
    assert ra == rb
    # Two driving creases folded by 18° each: every crease on the branch to 0.01°.
    assert max(ea) < math.radians(0.01)


def test_sheet_env_errors(miura_file: Path) -> None:
    with pytest.raises(OrigamiError, match="fold=PATH or sheet=Sheet"):
        OrigamiSheetFoldEnv()
    with pytest.raises(OrigamiError, match="target must be a fold parameter"):
        OrigamiSheetFoldEnv(fold=str(miura_file), target=2.0)
    with pytest.raises(OrigamiError, match="not rigidly foldable"):
        OrigamiSheetFoldEnv(sheet=single_vertex([80, 100, 100, 80], "MMMM"))
    env = OrigamiSheetFoldEnv(fold=str(miura_file))
    env.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([np.nan], dtype=np.float32))
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(3, dtype=np.float32))
    env.close()
    venv = gym.make_vec(
        "OrigamiFold-v0", num_envs=2, vectorization_mode="sync", fold=str(miura_file)
    )
    obs, _ = venv.reset(seed=0)
    assert obs.shape[0] == 2
    venv.close()


def test_native_vector_env_on_a_crease_pattern(
    miura_file: Path, same_infos: Callable[..., None]
) -> None:
    """gym.make_vec(vector_entry_point, fold=...) holds N sheet envs on one model, and equals
    the sync vector env bit for bit (same seeds and actions) through the time limit and the
    next-step autoreset; the reference in info too."""
    from origami_sim.envs.vector import OrigamiVectorEnv

    kw = {"fold": str(miura_file), "max_episode_steps": 40}
    native = gym.make_vec(
        "OrigamiFold-v0", num_envs=3, vectorization_mode="vector_entry_point", **kw
    )
    sync = gym.make_vec("OrigamiFold-v0", num_envs=3, vectorization_mode="sync", **kw)
    assert isinstance(native.unwrapped, OrigamiVectorEnv)
    assert len({id(e.model) for e in native.unwrapped.envs}) == 1  # type: ignore[attr-defined]
    assert native.single_observation_space == sync.single_observation_space
    a_obs, _ = native.reset(seed=3)
    b_obs, _ = sync.reset(seed=3)
    assert np.array_equal(a_obs, b_obs)
    rng = np.random.default_rng(0)
    truncated = 0
    for _ in range(85):
        act = rng.uniform(-1, 1, native.action_space.shape).astype(np.float32)
        a, b = native.step(act), sync.step(act)
        for x, y in zip(a[:4], b[:4], strict=True):
            assert np.array_equal(x, y)
        same_infos(a[4], b[4])  # the reference and its error too
        truncated += int(a[3].sum())
    assert truncated == 6  # each env truncated at step 40 and 81, reset after each
    with pytest.raises(ValueError, match="finite"):
        native.step(np.full(native.action_space.shape, np.nan, dtype=np.float32))
    native.close()
    sync.close()


def test_a_diverged_env_in_a_batch_ends_alone(miura_file: Path) -> None:
    """The batched step of two sheet envs, one reported diverged (as health.diverged reports
    a MuJoCo warning) with a blown-up state: it gets its failure and no contact test, its
    episode ends with a finite, in-bounds observation; the healthy one's goes on."""
    from origami_sim.envs.vector import OrigamiVectorEnv

    v = OrigamiVectorEnv(OrigamiSheetFoldEnv, 2, fold=str(miura_file))
    v.reset(seed=0)
    bad, ok = v.envs
    bad._diverged = "MuJoCo warning mjWARN_BADQACC"
    bad.data.qpos[:] = np.nan  # what a blown-up state looks like before MuJoCo resets it
    mujoco.mj_kinematics(bad.model, bad.data)
    meas = OrigamiSheetFoldEnv.measure_batch([bad, ok])
    assert meas.failure == ["MuJoCo warning mjWARN_BADQACC", None]
    assert meas.contact == [None, None] and np.isfinite(meas.fold[1]).all()
    out = OrigamiSheetFoldEnv.complete_batch([bad, ok], np.zeros((2, len(ok.D))), meas)
    assert out.terminated.tolist() == [True, False]
    assert np.isfinite(out.obs).all()
    assert all(v.single_observation_space.contains(o) for o in out.obs)
    assert out.info["failure"].tolist() == ["MuJoCo warning mjWARN_BADQACC", None]
    v.close()


@unbounded
def test_a_curved_drive_sets_the_envs_targets_on_its_polyline(tmp_path: Path) -> None:
    """The n = 6 lattice's FOLD export, pattern 4, read as a plain crease pattern (its
    producer's tag removed: the lattice drives its pivots) drives through waypoints: the
    env's goal for the driving creases (observed, and what the reward tracks) is the
    polyline's value at the target fold parameter, not the targets scaled; the env passes
    the checker."""
    from origami_sim.kinematics.lattice.interference import folding_range
    from origami_sim.outputs.export import lattice_fold_document, write_fold

    n, pattern = 6, 4
    end = folding_range(n, pattern).end
    thetas = np.linspace(math.radians(58.0), end + math.radians(1.0), 4)
    f = tmp_path / "lattice.fold"
    doc = lattice_fold_document(n, pattern, thetas)
    del doc["origami_sim:source"]
    write_fold(f, doc)
    env = gym.make("OrigamiFold-v0", fold=str(f), target=0.3)
    u = env.unwrapped
    drive = u.mech.drive  # type: ignore[attr-defined]
    assert drive.via_t is not None
    obs, _ = env.reset(seed=0)
    d = len(drive.creases)
    np.testing.assert_allclose(obs[-d:], drive.at(0.3), rtol=0, atol=1e-12)
    assert np.abs(drive.at(0.3) - 0.3 * drive.targets).max() > math.radians(0.1)
    check_env(u, skip_render_check=True)
    env.close()


def _p_controller(env: OrigamiSheetFoldEnv, obs: np.ndarray) -> np.ndarray:
    """Move each driving crease's servo target towards its goal at the full rate."""
    C, d = env.mech.rigid.n_creases, len(env.D)
    now, goal = obs[2 * C : 2 * C + d], obs[2 * C + d :]
    return np.clip((goal - now) / (env.max_rate * env.dt), -1.0, 1.0).astype(np.float32)


def test_every_drawn_target_is_reachable_in_an_episode() -> None:
    """On a 3x3 Miura-ori (driving crease range -2° .. -165°, 0.3° a step) random targets
    lie within what the time limit reaches: the seeds that needed 424-532 steps before, and
    a P-controller then succeeds (within 1°) in every one of them."""
    env = gym.make("OrigamiFold-v0", sheet=miura(3, 3))
    u: OrigamiSheetFoldEnv = env.unwrapped  # type: ignore[assignment]
    reach = 0.75 * u.max_rate * u.dt * 300
    for seed in range(3000, 3012):
        obs, _ = env.reset(seed=seed)
        home = u._drive_grid[0]
        assert np.abs(u._targets() - home).max() <= reach + 1e-9
        if seed in (3000, 3005, 3007, 3008):
            info: dict = {}
            for _ in range(300):
                obs, _r, term, trunc, info = env.step(_p_controller(u, obs))
                if term or trunc:
                    break
            assert info["is_success"], (seed, u.target)
    # Without a time limit the whole range is drawn from (that is what left 45 % unsolvable).
    free = OrigamiSheetFoldEnv(sheet=miura(3, 3), time_limit=None)
    far = []
    for seed in range(3000, 3012):
        free.reset(seed=seed)
        far.append(float(np.abs(free._targets() - free._drive_grid[0]).max()))
    assert max(far) > reach
    env.close()


def test_reset_options_target_and_bad_options(miura_file: Path) -> None:
    env = gym.make("OrigamiFold-v0", fold=str(miura_file))
    u: OrigamiSheetFoldEnv = env.unwrapped  # type: ignore[assignment]
    _, info = env.reset(seed=0, options={"target": 0.3})
    assert u.target == 0.3 and info["fold_param_target"] == pytest.approx(0.3)
    with pytest.raises(ValueError, match=r"unknown reset option.*'goal'.*valid: target"):
        env.reset(options={"goal": 0.3})
    with pytest.raises(OrigamiError, match="fold parameter in"):
        env.reset(options={"target": 7.0})
    env.close()


@unbounded
def test_compact_on_a_crease_pattern() -> None:
    """OrigamiCompact-v0 on a Miura-ori: Gymnasium's checker; folding at the full rate shrinks
    the footprint, and once folded a step earns more than the flat sheet's 1/3 (on the way
    the height grows first: holding flat is the local optimum a learner must leave); the
    native vector env gives the single env's steps bit for bit."""
    from origami_sim.envs.sheet_compact import OrigamiSheetCompactEnv

    env = gym.make("OrigamiCompact-v0", sheet=miura(3, 3))
    assert isinstance(env.unwrapped, OrigamiSheetCompactEnv)
    check_env(env.unwrapped, skip_render_check=True)
    fold = np.sign(env.unwrapped.mech.drive.targets).astype(np.float32)  # type: ignore[attr-defined]
    last = []
    for a in (np.zeros_like(fold), fold):
        env.reset(seed=0)
        r, info = 0.0, {}
        for _ in range(400):
            _, r, term, _trunc, info = env.step(a)
            assert 0.0 <= r <= 1.0 and not term
        last.append(r)
    assert info["footprint"] < 0.6
    # Home is 2° folded: a little above flat. Measured: 0.325 holding, 0.471 folded.
    assert last[0] == pytest.approx(1 / 3, abs=0.02) and last[1] > last[0] + 0.1
    with pytest.raises(ValueError, match="valid: none"):
        env.reset(options={"target": 0.5})
    v = gym.make_vec(
        "OrigamiCompact-v0", num_envs=2, vectorization_mode="vector_entry_point", sheet=miura(3, 3)
    )
    o, _ = v.reset(seed=[5, 6])
    single = [gym.make("OrigamiCompact-v0", sheet=miura(3, 3)) for _ in range(2)]
    s0 = [e.reset(seed=s)[0] for e, s in zip(single, (5, 6), strict=True)]
    assert np.array_equal(o, np.stack(s0))
    for _ in range(5):
        o, r, _te, _tr, _ = v.step(np.stack([fold, -fold]))
        outs = [e.step(a) for e, a in zip(single, (fold, -fold), strict=True)]
        assert np.array_equal(o, np.stack([x[0] for x in outs]))
        assert np.array_equal(r, np.array([x[1] for x in outs]))
    env.close()
    v.close()


@unbounded
def test_the_lattice_sheet_on_its_pivots_in_the_compact_task_and_the_vector_env() -> None:
    """The lattice's sheet in the crease-pattern tasks drives its coupled pivots: the
    Compact task passes Gymnasium's checker with one action, observes the pivots' closing
    (the servo's joint), folding shrinks the footprint, and the native vector env gives the
    single env's steps bit for bit."""
    from origami_sim.patterns.trilattice import lattice_sheet

    sheet = lattice_sheet(3, 0)
    env = gym.make("OrigamiCompact-v0", sheet=sheet)
    u = env.unwrapped
    check_env(u, skip_render_check=True)
    assert env.action_space.shape == (1,)
    obs, _ = env.reset(seed=0)
    C = u.mech.rigid.n_creases  # type: ignore[attr-defined]
    closing = obs[2 * C]  # the driving coordinate: the first pivot's gap closing [rad]
    assert closing == pytest.approx(math.radians(2.0), abs=1e-3)  # home: θ = 58°
    info: dict = {}
    for _ in range(150):
        obs, _r, term, _t, info = env.step(np.ones(1, dtype=np.float32))
        if term:
            break
    assert obs[2 * C] > closing + math.radians(10.0) and info["footprint"] < 0.95
    v = gym.make_vec(
        "OrigamiCompact-v0", num_envs=2, vectorization_mode="vector_entry_point", sheet=sheet
    )
    o, _ = v.reset(seed=[1, 2])
    single = [gym.make("OrigamiCompact-v0", sheet=sheet) for _ in range(2)]
    s0 = [e.reset(seed=s)[0] for e, s in zip(single, (1, 2), strict=True)]
    assert np.array_equal(o, np.stack(s0))
    acts = np.array([[1.0], [-0.5]], dtype=np.float32)
    for _ in range(5):
        o, r, _te, _tr, _ = v.step(acts)
        outs = [e.step(a) for e, a in zip(single, acts, strict=True)]
        assert np.array_equal(o, np.stack([x[0] for x in outs]))
        assert np.array_equal(r, np.array([x[1] for x in outs]))
    for e in (env, v, *single):
        e.close()


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"frame_skip": 0}, "frame_skip must be a positive integer"),
        ({"max_rate": -1.0}, "max_rate must be a positive rate"),
        ({"reset_noise_scale": float("nan")}, "reset_noise_scale must be >= 0"),
        ({"render_mode": "video"}, "render_mode must be one of human, rgb_array"),
        ({"camera": "front"}, "camera must be one of overview, top, side"),
        ({"width": 0}, "width must be a positive number of pixels"),
        ({"physical": {"side": 0.1}}, "physical must be an origami_sim.model.mjcf.Physical"),
    ],
)
@pytest.mark.parametrize("which", ["lattice", "crease pattern", "crease-pattern compact"])
def test_every_env_takes_its_common_options_through_one_base(
    which: str, kwargs: dict, match: str
) -> None:
    """Every env, the lattice's and any crease pattern's, every task, is an OrigamiEnv: the
    same options refused with the same line (the crease-pattern envs took a bad camera, rate
    or noise before and failed later, or not at all)."""
    from origami_sim.envs.base import OrigamiEnv
    from origami_sim.envs.compact import OrigamiCompactEnv
    from origami_sim.envs.sheet_compact import OrigamiSheetCompactEnv

    make: Callable[..., OrigamiEnv] = {
        "lattice": lambda **k: OrigamiCompactEnv(plates=4, **k),
        "crease pattern": lambda **k: OrigamiSheetFoldEnv(sheet=miura(2, 2), **k),
        "crease-pattern compact": lambda **k: OrigamiSheetCompactEnv(sheet=miura(2, 2), **k),
    }[which]
    assert isinstance(make(), OrigamiEnv)
    with pytest.raises(OrigamiError, match=match):
        make(**kwargs)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"ctrl_cost_weight": -0.01}, "ctrl_cost_weight must be a finite number >= 0, got -0.01"),
        ({"ctrl_cost_weight": "0.01"}, "ctrl_cost_weight must be a finite number >= 0"),
        ({"contact_penalty": float("nan")}, "contact_penalty must be a finite number >= 0"),
        ({"time_limit": 0}, "time_limit must be a positive number of steps or None"),
    ],
)
@pytest.mark.parametrize(
    "env_id,base",
    [
        ("OrigamiFold-v0", {"plates": 4}),
        ("OrigamiShape-v0", {"plates": 9}),
        ("OrigamiFold-v0", {"sheet": "miura"}),
        ("OrigamiFold-v0", {"sheet": "miura", "panels": "compliant"}),
        ("OrigamiCompact-v0", {"plates": 4}),
        ("OrigamiBranch-v1", {"plates": 4}),
    ],
)
def test_every_task_checks_its_reward_weights_in_one_place(
    env_id: str, base: dict, kwargs: dict, match: str
) -> None:
    """The reward's weights and the episode length targets are drawn for, checked by the one
    base (OrigamiEnv._setup_task) for every task that takes them: a negative control cost or
    a NaN penalty was taken before and paid for thrashing or poisoned every reward."""
    if "sheet" in base:
        base = {**base, "sheet": miura(2, 2)}
    if "contact_penalty" in kwargs and base.get("panels") == "compliant":
        pytest.skip("the compliant env has no contact penalty (contact is physics there)")
    if "time_limit" in kwargs and env_id in ("OrigamiCompact-v0", "OrigamiBranch-v1"):
        pytest.skip("Compact and Branch draw no targets: they take no time_limit")
    with pytest.raises(OrigamiError, match=match):
        gym.make(env_id, **base, **kwargs)


def test_the_lattice_sheet_in_the_crease_pattern_env_reports_the_closed_form() -> None:
    """`sheet=lattice_sheet(n, p)`: the lattice as one crease pattern among others in the
    crease-pattern env, on its own drive (one action: the coupled pivots, the paper's θ,
    as `plates=9`); its info's reference is the closed form at the measured pivot gaps,
    which the folded sheet stays on."""
    from origami_sim.patterns.trilattice import lattice_sheet

    env = gym.make("OrigamiFold-v0", sheet=lattice_sheet(3, 1), target=0.3)
    _, info = env.reset(seed=0)
    u = env.unwrapped
    assert type(u._ref).__name__ == "ClosedFormReference"  # type: ignore[attr-defined]
    assert env.action_space.shape == (1,)
    act = np.ones(1, dtype=np.float32)  # close the gaps
    for _ in range(30):
        _, _, term, _, info = env.step(act)
        assert not term
    assert 0.0 < info["reference_error"] < math.radians(0.05)
    assert np.abs(info["driving"]).max() > math.radians(10.0)
    env.close()
