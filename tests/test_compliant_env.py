"""OrigamiFold-v0 with compliant panels: checker, the task, determinism, the native vector
env, auto panels, the reference in info, errors."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import origami_sim  # noqa: F401  (registers the envs)
from origami_sim import OrigamiError
from origami_sim.angles import angle_dist
from origami_sim.envs.base import OrigamiEnv
from origami_sim.envs.compliant import OrigamiCompliantFoldEnv
from origami_sim.kinematics import compliant as bh
from origami_sim.patterns.generators import miura, single_vertex
from origami_sim.sim.compliant_nodes import NodeModel

unbounded = pytest.mark.filterwarnings("ignore:.*infinity.*:UserWarning")


@unbounded
def test_checker_and_the_one_base() -> None:
    env = gym.make("OrigamiFold-v0", sheet=miura(2, 2), panels="compliant")
    u = env.unwrapped
    assert isinstance(u, OrigamiCompliantFoldEnv) and isinstance(u, OrigamiEnv)
    assert env.spec is not None and env.spec.max_episode_steps == 300
    check_env(u, skip_render_check=True)
    env.close()


def test_folding_to_the_target_and_holding_it() -> None:
    """Fed back on the fold reached (not the commanded percent: at rest angles p x the
    targets a Miura-ori settles a little short of p, its creases' targets are not one rigid
    state), the sheet reaches the target and holds it: the step's reward grows to ~1 and the
    episode succeeds; a rigidly foldable sheet strains next to nothing; nothing
    terminates."""
    env = OrigamiCompliantFoldEnv(sheet=miura(2, 2), target=0.3)
    obs, info = env.reset(seed=0)
    assert info["fold_reached"] == pytest.approx(0.02, abs=0.005)  # home: settled at 2 %
    rewards = []
    for _ in range(120):
        a = np.clip([20.0 * (env.target - info["fold_reached"])], -1, 1).astype(np.float32)
        obs, r, term, trunc, info = env.step(a)
        assert not term and not trunc
        rewards.append(r)
    assert info["fold_reached"] == pytest.approx(0.3, abs=0.005) and info["is_success"]
    assert info["fold_percent"] > 0.3  # commanded past the target to reach it
    assert rewards[-1] > 0.99 > 0.8 > rewards[0] and info["strain_max"] < 1e-5
    assert obs[-2] == pytest.approx(0.3) and obs[-3] == pytest.approx(info["fold_percent"])


def test_deterministic_and_the_vector_env_equals_single_envs() -> None:
    """The same seed gives the same episode; the native vector env's envs each own their
    model (a sibling's rest angles are its own) and match single envs bit for bit."""
    kw = {"sheet": miura(2, 2), "panels": "compliant"}
    acts = np.random.default_rng(1).uniform(-1, 1, (12, 2, 1)).astype(np.float32)
    venv = gym.make_vec("OrigamiFold-v0", num_envs=2, vectorization_mode="vector_entry_point", **kw)
    vobs, _ = venv.reset(seed=5)
    singles = [gym.make("OrigamiFold-v0", **kw) for _ in range(2)]
    sobs = [e.reset(seed=5 + i)[0] for i, e in enumerate(singles)]
    np.testing.assert_array_equal(vobs, np.stack(sobs))
    models = [e.model for e in venv.unwrapped.envs]  # type: ignore[attr-defined]
    assert models[0] is not models[1]
    for a in acts:
        vo, vr, _, _, _ = venv.step(a)
        so = [e.step(a[i]) for i, e in enumerate(singles)]
        np.testing.assert_array_equal(vo, np.stack([s[0] for s in so]))
        np.testing.assert_array_equal(vr, [s[1] for s in so])
    venv.close()


def test_auto_panels_pick_by_rigid_foldability_and_the_lattice_bends_too() -> None:
    """panels="auto": rigid for a rigidly foldable pattern, compliant for one that is not
    (an all-mountain vertex); plates=N with compliant panels folds the lattice's sheet."""
    from origami_sim.envs.sheet import OrigamiSheetFoldEnv

    rigid = gym.make("OrigamiFold-v0", sheet=miura(2, 2), panels="auto").unwrapped
    assert isinstance(rigid, OrigamiSheetFoldEnv)
    stuck = single_vertex([80, 100, 100, 80], "MMMM")
    bent = gym.make("OrigamiFold-v0", sheet=stuck, panels="auto").unwrapped
    assert isinstance(bent, OrigamiCompliantFoldEnv)
    lat = gym.make("OrigamiFold-v0", plates=9, pattern=1, panels="compliant").unwrapped
    assert isinstance(lat, OrigamiCompliantFoldEnv)
    assert "J-G" in lat.crease_names and len(lat.crease_names) == 9


def test_the_reference_in_info_where_the_sheet_has_settled() -> None:
    """analytic_info: against the quasi-static reference at the commanded percent, every
    crease within 0.1° once the sheet has settled there (held for 0.5 s)."""
    env = OrigamiCompliantFoldEnv(sheet=miura(2, 2), target=0.2, analytic_info=True)
    env.reset(seed=0)
    for _ in range(40):
        a = np.clip((0.2 - env.percent) / (env.max_rate * env.dt), -1, 1)
        _, _, _, _, info = env.step(np.array([a], dtype=np.float32))
    for _ in range(50):
        _, _, _, _, info = env.step(np.zeros(1, dtype=np.float32))
    assert info["fold_percent"] == pytest.approx(0.2)
    assert info["reference_error"] < math.radians(0.1)


@unbounded
def test_origami_simulators_formulation_settles_on_its_reference() -> None:
    """compliant_model="nodes" (nodes on slide joints, bars as tendon springs, Origami
    Simulator's stiffness): the checker passes; commanded to fold percent 0.2 and held, the
    sheet settles on the quasi-static reference of the same energy (solved here, not by the
    env), every crease within 0.1°; the native vector env gives each env its own model and
    matches single envs bit for bit."""
    kw = {"sheet": miura(2, 2), "compliant_model": "nodes", "stiffness": "origami-simulator"}
    env = OrigamiCompliantFoldEnv(target=0.2, **kw)
    assert isinstance(env.cm, NodeModel)
    check_env(env, skip_render_check=True)
    env.reset(seed=0)
    for _ in range(250):  # 5 s: a dozen of the sheet's slowest time constants
        a = np.clip((0.2 - env.percent) / (env.max_rate * env.dt), -1, 1)
        _, _, term, _, info = env.step(np.array([a], dtype=np.float32))
        assert not term
    assert info["fold_percent"] == pytest.approx(0.2)
    ref = bh.fold_static(env.cm.bh, [0.05, 0.1, 0.15, 0.2])
    assert angle_dist(info["fold_angles"], ref.fold[-1]).max() < math.radians(0.1)
    assert info["strain_max"] > 1e-3  # Origami Simulator's bars stretch: not rigid panels
    acts = np.random.default_rng(1).uniform(-1, 1, (6, 2, 1)).astype(np.float32)
    venv = gym.make_vec("OrigamiFold-v0", num_envs=2, vectorization_mode="vector_entry_point",
                        panels="compliant", **kw)  # fmt: skip
    singles = [gym.make("OrigamiFold-v0", panels="compliant", **kw) for _ in range(2)]
    vobs, _ = venv.reset(seed=5)
    np.testing.assert_array_equal(
        vobs, np.stack([e.reset(seed=5 + i)[0] for i, e in enumerate(singles)])
    )
    for a in acts:
        vo = venv.step(a)[0]
        np.testing.assert_array_equal(
            vo, np.stack([e.step(a[i])[0] for i, e in enumerate(singles)])
        )
    venv.close()


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"sheet": miura(2, 2), "target": 1.5}, "target must be a fold percent in"),
        ({"sheet": miura(2, 2), "camera": "front"}, "camera must be one of"),
        ({"sheet": miura(2, 2), "max_rate": 0.0}, "max_rate must be a positive rate"),
        ({}, "give one crease pattern"),
        ({"sheet": miura(2, 2), "plates": 9}, "give one crease pattern"),
        (
            {"sheet": miura(2, 2), "compliant_model": "mesh"},
            "compliant_model must be one of panels, nodes",
        ),
        (
            {"sheet": miura(2, 2), "stiffness": "soft"},
            "stiffness must be one of sheet, origami-simulator",
        ),
        ({"sheet": miura(2, 2), "crease_targets": {"nope": -90}}, "no crease named 'nope'"),
        ({"sheet": miura(2, 2), "crease_targets": [("e2", -90)]}, "crease_targets must be a dict"),
    ],
)
def test_compliant_env_errors(kwargs: dict, match: str) -> None:
    with pytest.raises(OrigamiError, match=match):
        OrigamiCompliantFoldEnv(**kwargs)


def test_per_crease_targets_move_the_rest_angles() -> None:
    """``crease_targets`` sets a crease's own target in place of the file's: its rest angle
    is the fold percent times it; the other creases keep theirs. Refused with rigid panels."""
    sheet = single_vertex([90, 90, 90, 90], "MMMV")
    plain = OrigamiCompliantFoldEnv(sheet=sheet)
    env = gym.make("OrigamiFold-v0", sheet=sheet, panels="compliant", crease_targets={"c0": -90})
    own = env.unwrapped
    c = list(own.crease_names).index("c0")
    assert math.degrees(own.cm.bh.target[own.cm.bh.creases][c]) == pytest.approx(-90.0)
    assert math.degrees(plain.cm.bh.target[plain.cm.bh.creases][c]) == pytest.approx(-180.0)
    others = [k for k in range(len(own.crease_names)) if k != c]
    np.testing.assert_array_equal(
        own.cm.bh.target[own.cm.bh.creases][others], plain.cm.bh.target[plain.cm.bh.creases][others]
    )
    with pytest.raises(OrigamiError, match=r"crease_targets: options of compliant panels only"):
        gym.make("OrigamiFold-v0", sheet=miura(2, 2), crease_targets={"e2": -90})


def test_tasks_without_compliant_panels_say_so() -> None:
    with pytest.raises(OrigamiError, match="panels must be one of rigid, compliant, auto"):
        gym.make("OrigamiFold-v0", sheet=miura(2, 2), panels="soft")
    with pytest.raises(
        OrigamiError, match=r"compliant_model: options of compliant panels only \(panels='rigid'\)"
    ):
        gym.make("OrigamiFold-v0", sheet=miura(2, 2), compliant_model="nodes")
    with pytest.raises(
        OrigamiError, match=r"stiffness: options of compliant panels only .*folds rigidly"
    ):
        gym.make("OrigamiFold-v0", sheet=miura(2, 2), panels="auto", stiffness="sheet")
    with pytest.raises(OrigamiError, match="OrigamiBranch-v1 has rigid panels only"):
        gym.make("OrigamiBranch-v1", plates=9, panels="compliant")
    env = OrigamiCompliantFoldEnv(sheet=miura(2, 2))
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"unknown reset option.*'goal'; valid: target"):
        env.reset(options={"goal": 0.3})


def test_a_step_that_overflows_mujocos_memory_ends_the_episode_as_diverged() -> None:
    """A MuJoCo error inside a step (its arena overflowing: a crumpled sheet's thousands of
    contacts) terminates the episode with the reason in info["failure"], not a traceback
    in the agent's loop; the next reset starts clean."""
    import dataclasses

    import mujoco

    env = OrigamiCompliantFoldEnv(sheet=miura(3, 3), compliant_model="nodes",
                                  stiffness="origami-simulator")  # fmt: skip
    small = mujoco.MjModel.from_xml_string(
        env.cm.xml.replace("<option", '<size memory="30K"/><option', 1)
    )
    for f in ("dof_damping", "flex_solref"):
        getattr(small, f)[:] = getattr(env.model, f)
    small.opt.timestep = env.model.opt.timestep
    env.model, env.data = small, mujoco.MjData(small)
    env.cm = dataclasses.replace(env.cm, model=small)
    env.reset(seed=0)
    env.percent = 0.9  # far from where the sheet is: it folds hard, and its layers meet
    for _ in range(200):
        obs, _, term, trunc, info = env.step(np.array([1.0], dtype=np.float32))
        if term or trunc:
            break
    assert term and "MuJoCo error with" in info["failure"], info["failure"]
    assert "out of memory" in info["failure"] and np.isfinite(obs).all()
    env.reset(seed=1)
    _, _, term, _, info = env.step(np.array([0.0], dtype=np.float32))
    assert not term and info["failure"] is None
