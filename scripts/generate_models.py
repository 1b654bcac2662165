"""Write models/*.xml: the four-, nine- and sixteen-plate mechanisms (pattern 0, symmetric).

    python scripts/generate_models.py [--check]

With --check nothing is written; the exit status is 1 if a committed model differs from what
the code generates now (tests/test_models.py runs the same comparison).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _bootstrap import use_project_env

use_project_env(__file__, "mujoco", "scipy")

from origami_sim.model.description import from_lattice
from origami_sim.model.mjcf import compile_model

MODELS = {"four_plate.xml": 2, "nine_plate.xml": 3, "sixteen_plate.xml": 4}
OUT = Path(__file__).resolve().parent.parent / "models"


def generate(n: int) -> str:
    """The MJCF text of the n²-plate mechanism, pattern 0, symmetric drive, default physics."""
    spec, _, _ = compile_model(from_lattice(n, 0, "symmetric"))
    return str(spec.to_xml())


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="compare instead of writing")
    args = ap.parse_args()
    stale = []
    for name, n in MODELS.items():
        text = generate(n)
        path = OUT / name
        if args.check:
            if not path.exists() or path.read_text() != text:
                stale.append(name)
        else:
            tmp = path.with_suffix(".xml.tmp")
            tmp.write_text(text)
            tmp.replace(path)  # no half-written model on disk
            print(f"wrote {path.relative_to(OUT.parent)}")
    if stale:
        print(f"stale: {', '.join(stale)} (run scripts/generate_models.py)", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
