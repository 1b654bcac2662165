"""Write docs/paper_reproduction.md and docs/img/fig6.png from the code.

    python scripts/reproduce_paper.py [--check]

With --check nothing is written; exit status 1 if the committed report differs.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _bootstrap import use_project_env

use_project_env(__file__, "mujoco", "matplotlib", "scipy")

ROOT = Path(__file__).resolve().parent.parent
REPORT = ROOT / "docs" / "paper_reproduction.md"
FIGURE = ROOT / "docs" / "img" / "fig6.png"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="compare instead of writing")
    args = ap.parse_args()
    os.environ.setdefault("MUJOCO_GL", "egl")
    from origami_sim.paper.report import build_report

    if args.check:
        if REPORT.read_text() != build_report():
            print(f"{REPORT} is stale: run python scripts/reproduce_paper.py", file=sys.stderr)
            return 1
        return 0
    FIGURE.parent.mkdir(parents=True, exist_ok=True)
    text = build_report(FIGURE)
    REPORT.write_text(text)
    print(f"wrote {REPORT.relative_to(ROOT)} and {FIGURE.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
