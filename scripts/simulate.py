"""The main job: ``python scripts/simulate.py --plates 9`` (``--help`` for the options).

A thin entry point to ``origami-sim simulate``. Run with a Python that lacks the project's
dependencies, it first builds the project's own ``.venv`` (installing origami_sim and what it
needs) and re-runs itself there.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _bootstrap import use_project_env

if __name__ == "__main__":
    use_project_env(__file__, "imageio", "matplotlib", "mujoco", "scipy", "trimesh")
    from origami_sim.app.cli import main

    sys.exit(main(["simulate", *sys.argv[1:]]))
