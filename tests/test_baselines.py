"""scripts/baselines.py on a tiny budget: the table, the raw results and the curves are
written (into a temporary folder), --json prints one object, bad input exits 2."""

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parent.parent / "scripts" / "baselines.py"
needs_sb3 = pytest.mark.skipif(
    importlib.util.find_spec("stable_baselines3") is None,
    reason="stable-baselines3 is not installed (pip install -e '.[rl]')",
)


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, str(SCRIPT), *args], capture_output=True, text=True, timeout=600
    )


@needs_sb3
def test_tiny_budget_writes_the_table_and_curves(tmp_path: Path) -> None:
    # One task (the scripted controllers' success on every task is tests/test_*env.py's).
    p = _run(
        "--task", "OrigamiFold-v0", "--policy", "scripted", "--policy", "ppo",
        "--episodes", "2", "--timesteps", "300", "--seeds", "1", "--envs", "2",
        "--out", str(tmp_path),
    )  # fmt: skip
    assert p.returncode == 0, p.stderr
    table = (tmp_path / "baselines.md").read_text()
    for row in ("| OrigamiFold-v0 | scripted |", "| OrigamiFold-v0 | ppo |"):
        assert row in table
    assert "python3 scripts/baselines.py --task OrigamiFold-v0" in table
    res = json.loads((tmp_path / "baselines.json").read_text())["results"]
    assert res["OrigamiFold-v0/scripted"]["success_rate"] == 1.0
    assert res["OrigamiFold-v0/ppo"]["runs"][0]["curve"]  # at least one rollout's episodes
    png = (tmp_path / "img" / "baselines_curves.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    assert not list(tmp_path.rglob(".*.tmp"))


def test_a_run_of_one_task_keeps_the_others_results(tmp_path: Path) -> None:
    """A second run for another task merges into the table: the first task's rows stay,
    each result with the command that made it."""
    for task in ("OrigamiFold-v0", "OrigamiBranch-v1"):
        p = _run("--task", task, "--policy", "zero", "--episodes", "1", "--out", str(tmp_path))
        assert p.returncode == 0, p.stderr
    table = (tmp_path / "baselines.md").read_text()
    assert "| OrigamiFold-v0 | zero |" in table and "| OrigamiBranch-v1 | zero |" in table
    doc = json.loads((tmp_path / "baselines.json").read_text())
    assert list(doc["results"]) == ["OrigamiFold-v0/zero", "OrigamiBranch-v1/zero"]
    assert "--task OrigamiFold-v0" in doc["commands"]["OrigamiFold-v0/zero"]
    assert "--task OrigamiBranch-v1" in doc["commands"]["OrigamiBranch-v1/zero"]
    assert table.count("`python3 scripts/baselines.py") == 2


def test_json_prints_one_object() -> None:
    p = _run("--task", "OrigamiFold-v0", "--policy", "scripted", "--episodes", "2", "--json")
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert {"return_mean", "return_std", "success_rate", "episodes"} <= set(out)
    assert out["episodes"] == 2 and out["success_rate"] == 1.0


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--episodes", "0"], "--episodes must be >= 1"),
        (["--json"], "--json evaluates one task and one policy"),
        (["--task", "OrigamiFly-v0"], "invalid choice: 'OrigamiFly-v0'"),
        (["--policy", "dqn"], "invalid choice: 'dqn'"),
    ],
)
def test_bad_input_exits_2(args: list[str], needle: str, tmp_path: Path) -> None:
    p = _run(*args, "--out", str(tmp_path))
    assert p.returncode == 2 and needle in p.stderr
    assert not list(tmp_path.iterdir())


@needs_sb3
def test_train_script_on_a_tiny_budget(tmp_path: Path) -> None:
    """scripts/train.py as the README gives it, on 256 steps: its model, evaluation and
    video; zero never touches (contact is a flag: it was counted as "not None", 100 %)."""
    train = SCRIPT.with_name("train.py")
    args = ["--timesteps", "256", "--episodes", "1", "--out", str(tmp_path)]
    p = subprocess.run(
        [sys.executable, str(train), *args], capture_output=True, text=True, timeout=600
    )
    assert p.returncode == 0, p.stderr
    ev = json.loads((tmp_path / "eval.json").read_text())
    assert ev["zero"]["contact_rate"] == 0.0 and ev["zero"]["length_mean"] == 300
    assert (tmp_path / "ppo_origami_fold.zip").stat().st_size > 0
    assert (tmp_path / "trained_episode.mp4").stat().st_size > 0


def test_reward_thresholds_are_95_percent_of_the_scripted_baseline() -> None:
    """The registered thresholds follow the committed baselines (rerun both together)."""
    import gymnasium as gym

    import origami_sim  # noqa: F401  (registers the envs)

    docs = SCRIPT.parent.parent / "docs" / "baselines.json"
    results = json.loads(docs.read_text())["results"]
    for task in ("OrigamiFold-v0", "OrigamiCompact-v0", "OrigamiBranch-v1", "OrigamiBranch-v0",
                 "OrigamiShape-v0"):  # fmt: skip
        scripted = results[f"{task}/scripted"]["return_mean"]
        assert gym.spec(task).reward_threshold == round(0.95 * scripted, 1)
