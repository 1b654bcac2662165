"""The main job: ``python scripts/simulate.py --plates 9`` (``--help`` for the options).

A thin entry point to ``origami-sim simulate``. Run with a Python that lacks the project's
dependencies, it first builds the project's own ``.venv`` (installing origami_sim and what it
needs) and re-runs itself there.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))


def _ready() -> bool:
    """Whether this python has what the job needs (found without importing: mujoco must not
    be imported before the CLI picks its headless GL backend)."""
    import importlib.util

    need = ("imageio", "matplotlib", "mujoco", "trimesh", "origami_sim")
    return all(importlib.util.find_spec(m) is not None for m in need)


if __name__ == "__main__":
    if not _ready():
        from _bootstrap import reexec_in_env

        reexec_in_env(__file__, sys.argv[1:])
    from origami_sim.cli import main

    sys.exit(main(["simulate", *sys.argv[1:]]))
