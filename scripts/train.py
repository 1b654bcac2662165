"""PPO (Stable-Baselines3) on OrigamiFold-v0 for a short budget, against random and zero
policies on the same seeds, and a video of one trained episode.

    pip install -e ".[rl]"      # stable-baselines3 and torch (see the README on its size)
    python scripts/train.py [--timesteps 30000] [--episodes 20] [--envs N] [--out runs/train]

Writes <out>/ppo_origami_fold.zip, <out>/eval.json and <out>/trained_episode.mp4.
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

use_project_env(__file__, "mujoco", "stable_baselines3", extras="rl")

os.environ.setdefault("MUJOCO_GL", "egl")

import gymnasium as gym
import numpy as np

import origami_sim  # noqa: F401  (registers the envs)
from origami_sim.outputs.render import write_mp4

ENV_ID = "OrigamiFold-v0"


def evaluate(policy: Any, seeds: list[int]) -> dict[str, Any]:
    """``policy(obs) -> action`` on one episode per seed: each episode's undiscounted return,
    length [steps], how it ended (the contact kind, or None) and whether it ended in success
    (``is_success`` on its last step), with their means."""
    episodes: list[dict[str, Any]] = []
    env = gym.make(ENV_ID, analytic_info=False)
    for s in seeds:
        obs, _ = env.reset(seed=s)
        total, steps, done = 0.0, 0, False
        info: dict[str, Any] = {}
        while not done:
            obs, r, term, trunc, info = env.step(policy(obs))
            total += float(r)
            steps += 1
            done = term or trunc
        episodes.append(
            {"seed": s, "return": total, "length": steps, "contact": bool(info.get("contact")),
             "success": bool(info.get("is_success", False))}
        )  # fmt: skip
    env.close()
    returns = [float(e["return"]) for e in episodes]
    return {
        "episodes": episodes,
        "return_mean": float(np.mean(returns)),
        "return_std": float(np.std(returns)),
        "length_mean": float(np.mean([e["length"] for e in episodes])),
        "contact_rate": float(np.mean([e["contact"] for e in episodes])),
        "success_rate": float(np.mean([e["success"] for e in episodes])),
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--timesteps", type=int, default=30_000)
    ap.add_argument("--episodes", type=int, default=20, help="evaluation episodes per policy")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument(
        "--envs", type=int, default=1, help="parallel envs (> 1: the native vector env)"
    )
    ap.add_argument("--out", default="runs/train")
    args = ap.parse_args()
    try:
        import torch
        from stable_baselines3 import PPO
        from stable_baselines3.common.logger import Logger
    except ImportError:
        print(
            "train.py needs the 'rl' extra: pip install -e '.[rl]' (stable-baselines3, torch)",
            file=sys.stderr,
        )
        return 2
    torch.set_num_threads(2)
    if args.envs < 1:  # before anything is written
        print(f"train.py: --envs must be >= 1, got {args.envs}", file=sys.stderr)
        return 2
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if args.envs > 1:
        from origami_sim.envs.sb3 import sb3_vec_env

        env: Any = sb3_vec_env(ENV_ID, args.envs, seed=args.seed, analytic_info=False)
    else:
        env = gym.make(ENV_ID, analytic_info=False)
    model = PPO(
        "MlpPolicy",
        env,
        seed=args.seed,
        n_steps=max(64, 1024 // args.envs),
        batch_size=128,
        learning_rate=1e-3,
        gamma=0.98,
        verbose=0,
        device="cpu",
    )
    # No log outputs: SB3's default logger makes an empty folder in the temp directory.
    model.set_logger(Logger(folder=None, output_formats=[]))
    t0 = time.perf_counter()
    model.learn(total_timesteps=args.timesteps)
    train_s = time.perf_counter() - t0
    model.save(out / "ppo_origami_fold")
    env.close()

    seeds = [1000 + k for k in range(args.episodes)]
    rng = np.random.default_rng(args.seed)
    nu = 1  # the symmetric drive has one actuator
    results = {
        "trained": evaluate(lambda o: model.predict(o, deterministic=True)[0], seeds),
        "random": evaluate(lambda o: rng.uniform(-1, 1, nu).astype(np.float32), seeds),
        "zero": evaluate(lambda o: np.zeros(nu, np.float32), seeds),
    }
    summary = {"timesteps": args.timesteps, "train_s": train_s, "seeds": seeds, **results}
    (out / "eval.json").write_text(json.dumps(summary, indent=1))
    for k, v in results.items():
        print(
            f"{k:>8}: return {v['return_mean']:8.2f} ± {v['return_std']:.2f}, length "
            f"{v['length_mean']:.0f}, contact in {v['contact_rate']:.0%}, success "
            f"{v['success_rate']:.0%} over {len(seeds)} episodes"
        )

    # One trained episode on video.
    venv = gym.make(ENV_ID, render_mode="rgb_array", width=480, height=360)
    obs, _ = venv.reset(seed=seeds[0])
    frames: list[np.ndarray] = []
    done = False
    while not done:
        img = venv.render()
        if isinstance(img, np.ndarray):
            frames.append(img)
        obs, _, term, trunc, _ = venv.step(model.predict(obs, deterministic=True)[0])
        done = term or trunc
    fps = venv.metadata["render_fps"]
    write_mp4(out / "trained_episode.mp4", frames[::4], max(1, round(fps / 4)))
    venv.close()
    print(f"trained in {train_s:.0f} s; wrote {out}/eval.json and {out}/trained_episode.mp4")
    return 0


if __name__ == "__main__":
    sys.exit(main())
