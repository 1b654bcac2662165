"""Baselines for every control task: scripted, random, zero and learned (PPO, SAC) policies.

    python3 scripts/baselines.py                 # the table in docs/baselines.md (+ curves)
    python3 scripts/baselines.py --task OrigamiBranch-v1 --policy scripted --episodes 20 --json

Every policy is evaluated on the same seeded episodes (seeds 1000, 1001, ...): the return
(undiscounted, mean ± std over episodes), the task's measure (Fold, Branch, Shape: the success rate,
``info["is_success"]`` on the last step; Compact: the last step's compactness
``reward_compact``), episode length and how often episodes end in contact. PPO and SAC (from
Stable-Baselines3, the ``rl`` extra) train on the native vector env (``--envs`` copies,
physics in threads) for ``--timesteps`` steps per seed, ``--seeds`` seeds, and are evaluated
deterministically; their learning curves (after each rollout, the mean return of the last 100
training episodes, SB3's ``ep_rew_mean``, against env steps and wall-clock time) go to a PNG.

Without ``--json`` it runs every task and policy (or those given by ``--task`` / ``--policy``)
and writes ``<out>/baselines.md`` (the table, the commands, the budget and the throughput),
``<out>/baselines.json`` and ``<out>/img/baselines_curves.png`` (each written whole, or not at
all). Results already in ``<out>/baselines.json`` that this run did not redo are kept, each
with the command that made it. With ``--json`` it
evaluates one task and policy and prints one JSON object (``return_mean``, ``return_std``,
``success_rate``, ``episodes``, ...), writing nothing.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _bootstrap import use_project_env

use_project_env(__file__, "mujoco", "matplotlib", extras="rl")
os.environ.setdefault("MUJOCO_GL", "egl")

import gymnasium as gym
import numpy as np

import origami_sim  # noqa: F401  (registers the envs)
from origami_sim.errors import OrigamiError

#: The tasks, their arguments, and the measure reported beside the return.
TASKS: dict[str, dict[str, Any]] = {
    "OrigamiFold-v0": {"kwargs": {"analytic_info": False}, "measure": "success"},
    "OrigamiCompact-v0": {"kwargs": {"analytic_info": False}, "measure": "compactness"},
    "OrigamiBranch-v1": {"kwargs": {"analytic_info": False}, "measure": "success"},
    "OrigamiBranch-v0": {"kwargs": {"analytic_info": False}, "measure": "success"},
    "OrigamiShape-v0": {"kwargs": {"analytic_info": False}, "measure": "success"},
}
POLICIES = ("scripted", "random", "zero", "ppo", "sac")
LEARNED = ("ppo", "sac")
EVAL_SEED = 1000


def evaluate(task: str, policy: Any, episodes: int, seed: int = 0) -> dict[str, Any]:
    """``policy(env) -> (obs -> action)`` on ``episodes`` seeded episodes of ``task``."""
    env = gym.make(task, **TASKS[task]["kwargs"])
    act = policy(env)
    rows = []
    for k in range(episodes):
        obs, _ = env.reset(seed=EVAL_SEED + k)
        total, steps, done = 0.0, 0, False
        info: dict[str, Any] = {}
        while not done:
            obs, r, term, trunc, info = env.step(act(obs))
            total, steps, done = total + float(r), steps + 1, term or trunc
        rows.append(
            {
                "seed": EVAL_SEED + k,
                "return": total,
                "length": steps,
                "contact": bool(info.get("contact", False)),
                "success": bool(info.get("is_success", False)),
                "compactness": float(info.get("reward_compact", np.nan)),
            }
        )
    env.close()
    return summarize(task, rows)


def summarize(task: str, rows: list[dict[str, Any]]) -> dict[str, Any]:
    """The evaluation's numbers from its episodes (means and standard deviations)."""
    ret = np.array([r["return"] for r in rows])
    key = TASKS[task]["measure"]
    measure = np.array([float(r[key]) for r in rows])
    success = np.array([r["success"] for r in rows], dtype=float)
    return {
        "task": task,
        "episodes": len(rows),
        "return_mean": float(ret.mean()),
        "return_std": float(ret.std()),
        "success_rate": float(success.mean()) if key == "success" else None,
        "measure": key,
        "measure_mean": float(measure.mean()),
        "measure_std": float(measure.std()),
        "length_mean": float(np.mean([r["length"] for r in rows])),
        "contact_rate": float(np.mean([r["contact"] for r in rows])),
        "rows": rows,
    }


def fixed_policy(name: str, seed: int) -> Any:
    """scripted / random / zero as ``env -> (obs -> action)``."""
    if name == "scripted":
        from origami_sim.envs.scripted import scripted_policy

        return scripted_policy

    def make(env: Any) -> Any:
        space = env.action_space
        rng = np.random.default_rng(seed)
        if name == "random":
            return lambda obs: rng.uniform(-1.0, 1.0, space.shape).astype(np.float32)
        return lambda obs: np.zeros(space.shape, np.float32)

    return make


def train(task: str, algo: str, seed: int, timesteps: int, envs: int) -> tuple[Any, dict]:
    """Train ``algo`` on ``envs`` native vector envs; the model and its learning curve
    (env steps, wall seconds, mean return of the episodes that ended) and timing."""
    import torch
    from stable_baselines3 import PPO, SAC
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.logger import Logger
    from stable_baselines3.common.vec_env import VecMonitor

    from origami_sim.envs.sb3 import sb3_vec_env

    torch.set_num_threads(max(1, min(2, os.cpu_count() or 1)))
    venv = VecMonitor(sb3_vec_env(task, envs, seed=seed, **TASKS[task]["kwargs"]))
    curve: list[tuple[int, float, float]] = []
    t0 = time.perf_counter()
    rollout = {"s": 0.0, "start": 0.0}

    class Curve(BaseCallback):
        def _on_rollout_start(self) -> None:
            rollout["start"] = time.perf_counter()

        def _on_rollout_end(self) -> None:
            rollout["s"] += time.perf_counter() - rollout["start"]
            done = [e["r"] for e in self.model.ep_info_buffer or ()]
            if done:
                curve.append((self.num_timesteps, time.perf_counter() - t0, float(np.mean(done))))

        def _on_step(self) -> bool:
            return True

    if algo == "ppo":
        model: Any = PPO(
            "MlpPolicy", venv, seed=seed, n_steps=max(64, 1024 // envs), batch_size=128,
            learning_rate=1e-3, gamma=0.98, verbose=0, device="cpu",
        )  # fmt: skip
    else:
        model = SAC(
            "MlpPolicy", venv, seed=seed, learning_starts=min(1000, timesteps // 4),
            gamma=0.98, verbose=0, device="cpu", train_freq=envs, gradient_steps=1,
        )  # fmt: skip
    # A logger with no outputs: SB3's default makes an empty folder in the system's temp
    # directory on every learn().
    model.set_logger(Logger(folder=None, output_formats=[]))
    model.learn(total_timesteps=timesteps, callback=Curve())
    wall = time.perf_counter() - t0
    adapter: Any = venv.venv  # VecMonitor -> the SB3 adapter -> the native vector env
    physics = float(adapter.vec.physics_s)
    venv.close()
    timing = {
        "train_s": wall,
        "rollout_s": rollout["s"],
        "physics_s": physics,
        "steps_per_s": timesteps / wall,
    }
    return model, {"curve": curve, **timing}


def run_learned(
    task: str, algo: str, seeds: int, timesteps: int, envs: int, episodes: int
) -> dict[str, Any]:
    """Train and evaluate ``algo`` over ``seeds`` seeds: episodes pooled over seeds."""
    rows: list[dict[str, Any]] = []
    runs = []
    for s in range(seeds):
        model, log = train(task, algo, s, timesteps, envs)
        ev = evaluate(task, lambda env, m=model: lambda o: m.predict(o, deterministic=True)[0],
                      episodes)  # fmt: skip
        rows += ev["rows"]
        runs.append({"seed": s, **log, "return_mean": ev["return_mean"]})
    out = summarize(task, rows)
    out.update(timesteps=timesteps, seeds=seeds, envs=envs, runs=runs)
    return out


def run(task: str, policy: str, args: argparse.Namespace) -> dict[str, Any]:
    if policy in LEARNED:
        return run_learned(task, policy, args.seeds, args.timesteps, args.envs, args.episodes)
    return evaluate(task, fixed_policy(policy, 0), args.episodes)


def _cell(r: dict[str, Any]) -> str:
    m = f"{r['measure_mean']:.2f} ± {r['measure_std']:.2f}"
    if r["measure"] == "success":
        m = f"{100 * r['measure_mean']:.0f} %"
    return (
        f"{r['return_mean']:.1f} ± {r['return_std']:.1f} | {m} | {r['length_mean']:.0f} | "
        f"{100 * r['contact_rate']:.0f} %"
    )


def _merged(
    results: dict[str, dict[str, Any]], out: Path, cmd: str
) -> tuple[dict[str, dict[str, Any]], dict[str, str]]:
    """This run's results over those already in ``out/baselines.json`` (kept where not
    redone), in the tasks' order, and the command that made each."""
    old: dict[str, Any] = {}
    if (out / "baselines.json").is_file():
        old = json.loads((out / "baselines.json").read_text())
    prior = old.get("results", {})
    commands = {k: old.get("commands", {}).get(k, old.get("command", "?")) for k in prior}
    commands.update(dict.fromkeys(results, cmd))
    merged = {**prior, **results}
    order = [f"{t}/{p}" for t in TASKS for p in POLICIES]
    keys = sorted(merged, key=lambda k: order.index(k) if k in order else len(order))
    return {k: merged[k] for k in keys}, {k: commands[k] for k in keys}


def write_outputs(results: dict[str, dict[str, Any]], args: argparse.Namespace, cmd: str) -> None:
    """docs: the table (markdown), the raw results (JSON), the learning curves (PNG), each
    written to a temporary name first and renamed into place; results already there that
    this run did not redo are kept (:func:`_merged`)."""
    out = Path(args.out)
    (out / "img").mkdir(parents=True, exist_ok=True)
    results, commands = _merged(results, out, cmd)
    made = "; ".join(
        f"`{c}` ({', '.join(sorted({k.split('/')[0] for k, v in commands.items() if v == c}))})"
        for c in dict.fromkeys(commands.values())
    )
    lines = [
        "# Baselines",
        "",
        f"Made by {made}, on {os.cpu_count()} CPU cores. Every policy is evaluated on the same "
        f"{args.episodes} seeded episodes (seeds {EVAL_SEED}..{EVAL_SEED + args.episodes - 1}); "
        f"learned policies: {args.seeds} training seeds × {args.timesteps} env steps on "
        f"{args.envs} native vector envs, evaluated deterministically, episodes pooled over "
        "seeds. Measure: the success rate (Fold, Branch, Shape), the final compactness (Compact).",
        "",
        "| task | policy | return | measure | length | contact |",
        "|---|---|---|---|---|---|",
    ]
    for key, r in results.items():
        task, policy = key.split("/")
        lines.append(f"| {task} | {policy} | {_cell(r)} |")
    learned = [(k, r) for k, r in results.items() if "runs" in r]
    if learned:
        lines += ["", "Training throughput (env steps/s, wall time per seed):", ""]
        for k, r in learned:
            sps = np.mean([x["steps_per_s"] for x in r["runs"]])
            roll = np.mean([x["rollout_s"] / x["train_s"] for x in r["runs"]])
            phys = np.mean([x["physics_s"] / x["train_s"] for x in r["runs"]])
            wall = np.mean([x["train_s"] for x in r["runs"]])
            lines.append(
                f"- {k}: {sps:.0f} steps/s, {wall:.0f} s a seed; collecting rollouts "
                f"{100 * roll:.0f} % of it, stepping the physics (in threads) {100 * phys:.0f} %; "
                f"16 cores: {_projection(wall, phys, args.envs)}"
            )
        lines += ["", "![learning curves](img/baselines_curves.png)"]
    _atomic(out / "baselines.md", "\n".join(lines) + "\n")
    _atomic(
        out / "baselines.json",
        json.dumps({"command": cmd, "commands": commands, "results": results}, indent=1),
    )
    if learned:
        _curves(learned, out / "img" / "baselines_curves.png")


def _projection(wall: float, phys: float, envs: int) -> str:
    """The same run's wall time on 16 cores, from the measured parallel part (the physics,
    one thread per env up to the cores) and the rest taken as serial (policy, task code,
    learner: torch on 2 threads), Amdahl's law; and with 16 envs for the same steps
    (conservative: the serial part per step shrinks with more envs a step, taken here as
    unchanged)."""
    here = min(envs, os.cpu_count() or 1)
    same = wall * ((1 - phys) + phys * here / min(envs, 16))
    wide = wall * ((1 - phys) + phys * here / 16)
    return f"{same:.0f} s with {envs} envs, {wide:.0f} s with 16 (projected)"


def _curves(learned: list[tuple[str, dict[str, Any]]], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(learned), 2, figsize=(10, 3 * len(learned)), squeeze=False)
    for row, (key, r) in zip(axes, learned, strict=True):
        for run in r["runs"]:
            c = np.array(run["curve"]).reshape(-1, 3)
            row[0].plot(c[:, 0], c[:, 2], label=f"seed {run['seed']}")
            row[1].plot(c[:, 1], c[:, 2])
        row[0].set(xlabel="env steps", ylabel="episode return", title=key)
        row[1].set(xlabel="wall-clock [s]", title=key)
        row[0].legend(fontsize=7)
    fig.tight_layout()
    tmp = path.with_name(f".{path.name}.tmp")
    fig.savefig(tmp, dpi=90, format="png")
    plt.close(fig)
    os.replace(tmp, path)


def _atomic(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def parse(argv: list[str]) -> argparse.Namespace:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--task", action="append", choices=list(TASKS),
                    help="a task (repeatable; default: every task)")  # fmt: skip
    ap.add_argument("--policy", action="append", choices=POLICIES,
                    help="a policy (repeatable; default: scripted, random, zero, ppo)")  # fmt: skip
    ap.add_argument("--episodes", type=int, default=20, help="evaluation episodes per policy")
    ap.add_argument("--timesteps", type=int, default=50_000, help="training budget per seed")
    ap.add_argument("--seeds", type=int, default=3, help="training seeds per learned policy")
    ap.add_argument("--envs", type=int, default=4, help="native vector envs for training")
    ap.add_argument("--out", default=str(Path(__file__).resolve().parent.parent / "docs"))
    ap.add_argument("--json", action="store_true", help="one task and policy: print JSON")
    args = ap.parse_args(argv)
    for name in ("episodes", "timesteps", "seeds", "envs"):
        if getattr(args, name) < 1:
            ap.error(f"--{name} must be >= 1, got {getattr(args, name)}")
    args.task = args.task or list(TASKS)
    args.policy = args.policy or ["scripted", "random", "zero", "ppo"]
    if args.json and (len(args.task) != 1 or len(args.policy) != 1):
        ap.error("--json evaluates one task and one policy: give --task ID --policy P once each")
    return args


def main(argv: list[str]) -> int:
    args = parse(argv)
    if any(p in LEARNED for p in args.policy):
        try:
            import stable_baselines3  # noqa: F401
        except ImportError:
            print("baselines.py: ppo/sac need the 'rl' extra: pip install -e '.[rl]'",
                  file=sys.stderr)  # fmt: skip
            return 2
    results: dict[str, dict[str, Any]] = {}
    try:
        for task in args.task:
            for policy in args.policy:
                results[f"{task}/{policy}"] = r = run(task, policy, args)
                if not args.json:
                    print(f"{task:18} {policy:8} {_cell(r)}", flush=True)
    except OrigamiError as e:
        print(f"baselines.py: {e}", file=sys.stderr)
        return 2
    if args.json:
        (r,) = results.values()
        print(json.dumps({k: v for k, v in r.items() if k != "rows"}))
        return 0
    cmd = "python3 scripts/baselines.py " + " ".join(argv)
    write_outputs(results, args, cmd.strip())
    print(f"wrote {args.out}/baselines.md, baselines.json and img/baselines_curves.png")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
