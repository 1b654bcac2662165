"""Gymnasium environments: API checks, determinism, vector envs, bad input, info, render."""

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import origami_sim  # noqa: F401  (registers the envs)
from origami_sim import OrigamiError
from origami_sim.envs.compact import OrigamiCompactEnv, hull_area
from origami_sim.envs.fold import OrigamiFoldEnv
from origami_sim.patterns.generators import miura

IDS = ["OrigamiFold-v0", "OrigamiCompact-v0", "OrigamiBranch-v1", "OrigamiShape-v0"]
# Fold-angle velocities are honestly unbounded; the checker warns about that.
unbounded = pytest.mark.filterwarnings("ignore:.*infinity.*:UserWarning")


@unbounded
@pytest.mark.parametrize("env_id", IDS)
def test_check_env(env_id: str) -> None:
    """Gymnasium's checker; its render pass makes an env per listed mode, and "human" needs a
    display (its headless error is tested in test_physics_queries): check the offscreen modes
    the same way by hand."""
    from gymnasium.utils.passive_env_checker import env_render_passive_checker

    env = gym.make(env_id)
    check_env(env.unwrapped, skip_render_check=True)
    env.close()
    for mode in ("rgb_array", "depth_array"):
        e = gym.make(env_id, render_mode=mode, width=64, height=48)
        e.reset(seed=0)
        env_render_passive_checker(e.unwrapped)
        e.close()
    env = gym.make(f"origami_sim:{env_id}")
    check_env(env.unwrapped, skip_render_check=True)
    assert env.spec is not None and env.spec.max_episode_steps in (200, 300, 500)
    env.close()


@pytest.mark.parametrize("env_id", IDS)
def test_metadata_matches_dt(env_id: str) -> None:
    env = gym.make(env_id)
    assert env.metadata["render_fps"] == round(1 / env.unwrapped.dt)  # type: ignore[attr-defined]
    env.close()


@pytest.mark.parametrize("env_id", IDS)
def test_seeded_runs_are_bit_identical(env_id: str) -> None:
    def run() -> list[np.ndarray]:
        env = gym.make(env_id)
        obs, _ = env.reset(seed=123)
        out = [obs]
        rng = np.random.default_rng(0)
        for _ in range(15):
            obs, *_ = env.step(rng.uniform(-1, 1, env.action_space.shape))
            out.append(obs)
        env.close()
        return out

    a, b = run(), run()
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))


@pytest.mark.parametrize("mode", ["sync", "async"])
def test_vector_envs(mode: str) -> None:
    envs = gym.make_vec("OrigamiFold-v0", num_envs=2, vectorization_mode=mode)
    obs, _ = envs.reset(seed=[1, 2])
    assert obs.shape == (2, 21)
    for _ in range(5):
        obs, rew, _term, _trunc, _info = envs.step(envs.action_space.sample())
    assert rew.shape == (2,) and np.isfinite(obs).all()
    envs.close()


def test_bad_actions() -> None:
    env = OrigamiFoldEnv()
    env.reset(seed=0)
    qpos = env.data.qpos.copy()
    ctrl = env.data.ctrl.copy()
    for bad in ([np.nan], [np.inf], [-np.inf]):
        with pytest.raises(ValueError, match="finite"):
            env.step(np.array(bad))
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(3))
    assert np.array_equal(env.data.qpos, qpos) and np.array_equal(env.data.ctrl, ctrl)


def test_out_of_range_actions_are_clipped() -> None:
    a, b = OrigamiFoldEnv(), OrigamiFoldEnv()
    oa, _ = a.reset(seed=5)
    ob, _ = b.reset(seed=5)
    for _ in range(5):
        oa, *_ = a.step(np.array([-7.0]))
        ob, *_ = b.step(np.array([-1.0]))
    assert np.array_equal(oa, ob)


@pytest.mark.parametrize(
    "kw,needle",
    [
        ({"plates": 8}, "perfect square"),
        ({"plates": 1}, ">= 4"),
        ({"pattern": 4}, "0..3"),
        ({"drive": "sideways"}, "symmetric, free"),
        ({"frame_skip": 0}, "frame_skip"),
        ({"render_mode": "ascii"}, "human, rgb_array, depth_array"),
        ({"camera": "front"}, "overview"),
        ({"target": 2.0}, "target"),
        ({"reset_noise_scale": -1.0}, "reset_noise_scale"),
    ],
)
def test_bad_arguments(kw: dict[str, object], needle: str) -> None:
    with pytest.raises(OrigamiError, match=needle):
        OrigamiFoldEnv(**kw)  # type: ignore[arg-type]


@pytest.mark.parametrize("kw", [{}, {"fold": "miura"}, {"fold": "miura", "panels": "compliant"}])
def test_an_unknown_option_is_named_with_every_env_option(kw: dict[str, object], tmp_path) -> None:  # type: ignore[no-untyped-def]
    """Every env family takes the same options, checked in one place: a misspelt one is a
    TypeError (as a keyword the signature lacks) that names it and lists the options."""
    if "fold" in kw:
        miura(2, 2).write(tmp_path / "m.fold")
        kw = {**kw, "fold": str(tmp_path / "m.fold")}
    with pytest.raises(TypeError, match=r"unknown option\(s\) frameskip: .*frame_skip, max_rate"):
        gym.make("OrigamiFold-v0", frameskip=10, **kw)


def test_info_and_episode_end_on_contact() -> None:
    env = gym.make("OrigamiFold-v0", target=math.radians(40))
    _, info = env.reset(seed=0)
    for key in ("drive_angles", "fold_angles", "loop_gap", "contact", "analytic_error"):
        assert key in info
    assert info["target"] == pytest.approx(math.radians(40))
    assert info["analytic_error"] < math.radians(0.01)
    terminated = truncated = False
    steps = 0
    while not (terminated or truncated):
        _obs, _r, terminated, truncated, info = env.step(np.array([-1.0]))
        steps += 1
    # Folding at full rate ends where plates meet (for 2 mm plates: crease J-G's bevels meet
    # face to face at the fold limit, at the end of the range), before the time limit.
    assert terminated and info["contact"] and steps < 300
    assert info["reward_contact"] == -1.0
    end = env.unwrapped.range.end
    assert env.unwrapped.range.end_reason == "crease limit"
    assert env.unwrapped.contact_kind() == "crease_limit"
    assert info["drive_angles"][0] == pytest.approx(end, abs=math.radians(0.5))
    assert np.abs(info["fold_angles"]).max() <= env.unwrapped.phys.fold_limit + 1e-3
    assert info["analytic_error"] < math.radians(0.1) and info["loop_gap"] < 1e-4
    env.close()


def test_holding_the_target_pays() -> None:
    """Tracking the target scores better than doing nothing (sanity of the reward's sign)."""
    env = OrigamiFoldEnv(target=math.radians(45))
    env.reset(seed=0)
    still = sum(env.step(np.zeros(1))[1] for _ in range(60))
    env.reset(seed=0)
    track = 0.0
    for _ in range(60):
        err = float(np.mean(env.measure()[1])) - env.target
        track += env.step(np.array([np.clip(-err / (env.max_rate * env.dt), -1, 1)]))[1]
    assert track > still


def test_compact_rewards_folding() -> None:
    env = OrigamiCompactEnv()
    env.reset(seed=0)
    r0 = env.step(np.zeros(2))[1]
    for _ in range(60):
        *_, info = env.step(-np.ones(2))
    assert info["footprint"] < 0.9 and env.step(np.zeros(2))[1] > r0


def test_hull_area() -> None:
    sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5]], dtype=float)
    assert hull_area(sq) == pytest.approx(1.0)
    tri = np.array([[0, 0], [3, 0], [0, 4]], dtype=float)
    assert hull_area(tri) == pytest.approx(6.0)


@pytest.mark.parametrize("mode,shape", [("rgb_array", (96, 128, 3)), ("depth_array", (96, 128))])
def test_render(mode: str, shape: tuple[int, ...]) -> None:
    env = OrigamiFoldEnv(render_mode=mode, width=128, height=96)
    env.reset(seed=0)
    img = env.render()
    assert img is not None and img.shape == shape
    env.close()


@pytest.mark.parametrize("kwargs", [{"plates": 9}, {"sheet": "miura"}])
def test_env_frames_draw_the_creases_as_the_video_does(kwargs: dict) -> None:
    """An env's rgb_array frame carries the creases coloured by assignment (mountain red,
    valley blue), as the job's video does; without the lines no pixel has those colours (the
    plates are orange, the floor grey)."""
    from origami_sim.patterns.generators import miura

    if "sheet" in kwargs:
        kwargs = {"sheet": miura(3, 3)}
    env = gym.make("OrigamiFold-v0", render_mode="rgb_array", width=240, height=240, **kwargs)
    env.reset(seed=0)
    u = env.unwrapped
    assert u.crease_lines is not None and len(u.crease_lines.bodies) == len(u.crease_names)

    def coloured(img: np.ndarray) -> tuple[int, int]:
        r, g, b = (img[..., k].astype(int) for k in range(3))
        return int(((r > 150) & (g < 80) & (b < 80)).sum()), int(((b > 150) & (r < 80)).sum())

    red, blue = coloured(env.render())
    assert red > 50 and blue > 50, (red, blue)
    u.crease_lines = None
    assert coloured(env.render()) == (0, 0)
    env.close()


@pytest.mark.parametrize("make", ["fold", "compact", "sheet"])
def test_a_step_earns_between_0_and_1_until_contact(make: str) -> None:
    """Ending early never pays: every step before plates touch earns a reward in [0, 1], the
    step that ends on contact carries the penalty, and the info terms add up to the reward."""
    env: gym.Env = {  # type: ignore[type-arg]
        "fold": lambda: gym.make("OrigamiFold-v0"),
        "compact": lambda: gym.make("OrigamiCompact-v0"),
        "sheet": lambda: gym.make("OrigamiFold-v0", sheet=miura(2, 2), max_rate=math.radians(90)),
    }[make]()
    env.reset(seed=1)
    env.action_space.seed(1)
    ended = False
    for k in range(400):
        # Random actions biased to fold, so that the episode reaches contact.
        a = np.clip(env.action_space.sample() - 0.6 * (make != "sheet"), -1, 1)
        if make == "sheet":
            a = np.clip(a + np.sign(env.unwrapped.mech.drive.targets), -1, 1)  # type: ignore[attr-defined]
        _, r, term, trunc, info = env.step(a)
        task = info.get("reward_tracking", info.get("reward_compact"))
        assert r == pytest.approx(task + info["reward_ctrl"] + info["reward_contact"])
        if term:
            assert info["contact"] and r < 0, (k, r, info["contact"])
            ended = True
            break
        assert 0.0 <= r <= 1.0
        if trunc:
            break
    assert ended or make == "compact", "no contact: the test no longer reaches the edge"
    env.close()


def test_reset_options_target_and_success() -> None:
    env = gym.make("OrigamiFold-v0")
    obs, info = env.reset(seed=0, options={"target": math.radians(45)})
    assert info["target"] == pytest.approx(math.radians(45)) and obs[-1] == pytest.approx(
        math.radians(45)
    )
    u = env.unwrapped
    for _ in range(120):
        err = float(np.mean(u.measure()[1])) - u.target  # type: ignore[attr-defined]
        a = np.array([np.clip(-err / (u.max_rate * u.dt), -1, 1)])  # type: ignore[attr-defined]
        *_, info = env.step(a)
    assert info["is_success"]
    with pytest.raises(ValueError, match="unknown reset option"):
        env.reset(options={"targets": 1.0})
    with pytest.raises(OrigamiError, match="drive angle in"):
        env.reset(options={"target": 2.0})
    compact = gym.make("OrigamiCompact-v0")
    with pytest.raises(ValueError, match="valid: none"):
        compact.reset(options={"target": 1.0})
    env.close()
    compact.close()


@pytest.mark.parametrize("bad", [-0.1, 1.0, True, "fast"])
def test_target_motion_is_validated(bad: object) -> None:
    with pytest.raises(
        OrigamiError, match=r"target_motion must be a fraction of max_rate in \[0, 1\)"
    ):
        OrigamiFoldEnv(target_motion=bad)  # type: ignore[arg-type]


def test_moving_target_stays_in_range_at_its_speed_and_is_tracked() -> None:
    from origami_sim.envs.scripted import scripted_policy

    env = OrigamiFoldEnv(target_motion=0.8, analytic_info=False)
    policy = scripted_policy(env)
    lo, hi = env.target_range()
    success = []
    for seed in range(4):
        obs, info = env.reset(seed=seed)
        targets = [info["target"]]
        for _ in range(300):
            obs, _, term, _, info = env.step(policy(obs))
            targets.append(info["target"])
            assert not term
        t = np.array(targets)
        assert lo - 1e-12 <= t.min() and t.max() <= hi + 1e-12
        speed = np.abs(np.diff(t)).max() / env.dt
        assert 0.5 * 0.8 * env.max_rate < speed <= 0.8 * env.max_rate + 1e-9
        success.append(info["is_success"])
    assert all(success)


@pytest.mark.parametrize("kw", [{"plates": 4}, {"sheet": miura(2, 2)}], ids=["lattice", "sheet"])
def test_a_mujoco_error_in_a_step_ends_the_episode_as_diverged(
    kw: dict, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A MuJoCo error inside a step (mj_step raising, as when its arena overflows: a real
    overflow is tests/test_compliant_env.py's) terminates the episode with the reason in
    info, not a traceback in the agent's loop; the next reset starts clean."""
    import mujoco

    env = gym.make("OrigamiFold-v0", **kw)
    env.reset(seed=0)
    step = mujoco.mj_step

    def overflow(*args: object, **kwargs: object) -> None:
        raise mujoco.FatalError("mj_stackAlloc: out of memory, stack overflow\n  max = 1")

    monkeypatch.setattr(mujoco, "mj_step", overflow)
    obs, _, term, _, info = env.step(env.action_space.sample())
    why = info["failure"]  # every env family's key (the lattice's "diverged" as well)
    assert term and why.startswith("MuJoCo error with") and "\n" not in why, why
    assert np.isfinite(obs).all()
    monkeypatch.setattr(mujoco, "mj_step", step)
    env.reset(seed=1)
    _, _, term, _, info = env.step(np.zeros(env.action_space.shape, dtype=np.float32))
    assert not term


def test_the_mujoco_spec_leaves_gymnasiums_spec_alone() -> None:
    """The model's MjSpec is ``mj_spec``: ``spec`` is Gymnasium's EnvSpec, which gym.make
    sets and wrappers copy (with the MjSpec there, a wrapper's ``spec`` warned that it
    cannot pickle it, and gym.make threw the MjSpec away)."""
    import mujoco

    made = gym.make("OrigamiFold-v0", plates=4)
    assert made.spec is not None and made.spec.id == "OrigamiFold-v0"
    assert isinstance(made.unwrapped.mj_spec, mujoco.MjSpec)  # type: ignore[attr-defined]
    direct = OrigamiFoldEnv(plates=4)
    assert direct.spec is None and gym.wrappers.TimeLimit(direct, 10).spec is None


@pytest.mark.parametrize(
    ("env_id", "kwargs"),
    [
        ("OrigamiFold-v0", {"plates": 4}),
        ("OrigamiCompact-v0", {"plates": 4}),
        ("OrigamiBranch-v1", {"plates": 4}),
        ("OrigamiShape-v0", {"plates": 9}),
        ("OrigamiFold-v0", {"sheet": "miura"}),
        ("OrigamiCompact-v0", {"sheet": "miura"}),
        ("OrigamiShape-v0", {"sheet": "vertex"}),
        ("OrigamiFold-v0", {"sheet": "miura", "panels": "compliant"}),
    ],
    ids=[
        "fold",
        "compact",
        "branch",
        "shape",
        "sheet-fold",
        "sheet-compact",
        "sheet-shape",
        "compliant",
    ],
)
def test_every_env_family_gives_the_common_info_keys(env_id: str, kwargs: dict) -> None:
    """The lattice's, any crease pattern's and the compliant sheet's envs all give
    base.COMMON_INFO at reset and at every step, with the same meaning: (C,) fold angles, the
    measured drive, MuJoCo's contact count, the failure and divergence (None here); with
    analytic_info the reference error, and the goal tasks' steps is_success. The lattice
    keeps its older names (drive_angles, analytic_error) as aliases."""
    from origami_sim.envs.batch import COMMON_INFO
    from origami_sim.patterns.generators import miura, single_vertex

    sheets = {"miura": miura(2, 2), "vertex": single_vertex([70, 60, 80, 50, 100], "MVMVV")}
    if "sheet" in kwargs:
        kwargs = {**kwargs, "sheet": sheets[kwargs["sheet"]]}
    env = gym.make(env_id, **kwargs)
    _, info = env.reset(seed=0)
    infos = [info]
    for _ in range(3):
        infos.append(env.step(env.action_space.sample())[4])
    for k, info in enumerate(infos):
        assert set(COMMON_INFO) <= set(info), sorted(set(COMMON_INFO) - set(info))
        if k and "Compact" not in env_id:  # a goal task's step
            assert isinstance(info["is_success"], bool | np.bool_)
        base = env.unwrapped
        assert np.shape(info["fold_angles"]) == np.shape(infos[0]["fold_angles"])
        assert np.ndim(info["fold_angles"]) == 1 and len(info["fold_angles"]) >= 3
        assert np.ndim(info["driving"]) == 1 and len(info["driving"]) >= 1
        assert int(info["contacts"]) == base.data.ncon
        assert info["failure"] is None and info["diverged"] is None
        if base.analytic_info or "Branch" in env_id:
            assert np.ndim(info["reference_error"]) == 0
        if "analytic_error" in info:  # the lattice's older names
            assert np.array_equal(info["drive_angles"], info["driving"])
            if "reference_error" in info:
                assert np.array_equal(info["analytic_error"], info["reference_error"])
    env.close()


def test_the_lattice_envs_desc_keeps_its_old_names_for_a_release() -> None:
    """env.desc became the model's SheetDescription (0.2); the lattice's own description's
    ``pattern`` and ``home_gaps`` still answer, each with a DeprecationWarning naming the new
    name, and the description still builds the env's model."""
    from origami_sim.model.description import SheetDescription
    from origami_sim.model.mjcf import compile_model

    env = gym.make("OrigamiFold-v0", plates=9).unwrapped
    assert isinstance(env.desc, SheetDescription)
    with pytest.warns(DeprecationWarning, match=r"env\.desc\.pattern is env\.crease_pattern"):
        assert env.desc.pattern is env.crease_pattern
    with pytest.warns(DeprecationWarning, match=r"env\.desc\.home_gaps is env\.home_gaps"):
        assert np.array_equal(env.desc.home_gaps, env.home_gaps)
    _, model, _ = compile_model(env.desc, env.phys)
    assert model.nbody == env.model.nbody and model.nu == env.model.nu
    env.close()
