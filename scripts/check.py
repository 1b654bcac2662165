"""Run the whole test suite in the project's own virtual environment, installing it first.

    python3 scripts/check.py            # lint, format check, type check, tests
    python3 scripts/check.py -- -k cli  # extra arguments go to pytest

Creates ``.venv`` beside the project (or reuses it), installs the package with its ``test``,
``dev``, ``cluster``, ``viewer`` and ``rl`` extras, then runs ``ruff check``, ``ruff format
--check``, ``mypy`` and ``pytest`` (on one worker per core, at most 4: pytest-xdist). Exits
non-zero if any of them fails. Needs only Python >= 3.11 with its ``venv`` module (on Debian
and Ubuntu: the ``python3-venv`` package).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _bootstrap import ROOT, ensure_env


def run(*cmd: str | os.PathLike[str], env: dict[str, str] | None = None) -> int:
    print("+", " ".join(str(c) for c in cmd), flush=True)
    return subprocess.call([str(c) for c in cmd], cwd=ROOT, env=env)


def _workers(argv: list[str]) -> list[str]:
    """pytest-xdist's options for one worker per core (at most 4), a test file to a worker
    (its module fixtures built once), unless the arguments choose for themselves (``-n``,
    ``-p no:xdist``). Most tests are one MuJoCo or NumPy thread, so two cores run the suite
    in about half the time (measured: 660 s against 1,250 s on 2 cores)."""
    if any(a.startswith(("-n", "--numprocesses")) or a == "no:xdist" for a in argv):
        return []
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    n = min(cores or 1, 4)
    return ["-n", str(n), "--dist", "loadfile"] if n > 1 else []


def main(argv: list[str]) -> int:
    # cluster: Ray, for the sweep engine's test; viewer: viser, for the browser test; rl:
    # Stable-Baselines3 (on a CPU build of torch), for the SB3 adapter's and baselines' tests.
    py = ensure_env("test,dev,cluster,viewer,rl")
    env = dict(os.environ)
    env.setdefault("MUJOCO_GL", "egl")  # headless rendering (Mesa's EGL)
    steps: list[tuple[str | os.PathLike[str], ...]] = [
        (py, "-m", "ruff", "check", "."),
        (py, "-m", "ruff", "format", "--check", "."),
        (py, "-m", "mypy"),
        (py, "-m", "pytest", *_workers(argv), *argv),
    ]
    failed = [" ".join(str(c) for c in s[1:4]) for s in steps if run(*s, env=env) != 0]
    if failed:
        print(f"check.py: FAILED: {', '.join(failed)}", file=sys.stderr)
        return 1
    print("check.py: all checks passed")
    return 0


if __name__ == "__main__":
    args = sys.argv[1:]
    if args[:1] == ["--"]:
        args = args[1:]
    sys.exit(main(args))
