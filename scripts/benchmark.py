"""Benchmarks (not timed tests): run `python scripts/benchmark.py [--json]`.

Kinematics (issue: kinematics core):
* closed-form forward kinematics throughput, nine-plate configurations per second, vectorised
  (target >= 1e6/s), both the general construction and the nine-plate closed forms;
* numerical path following for n = 10 over its whole physical range (target < 1 s);
* their ratio at equal accuracy: the closed form evaluated at the path's own drive values,
  checked to agree to <= 1e-9 rad.

Every ratio is measured within one run; absolute times depend on the (shared) machine.
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from origami_sim import lattice
from origami_sim.kinematics.continuation import follow
from origami_sim.kinematics.forward import forward
from origami_sim.kinematics.interference import folding_range
from origami_sim.kinematics.nine_plate import closed_form
from origami_sim.pattern import THETA_FLAT


def best_of(fn: Callable[[], object], repeat: int = 5) -> float:
    """Smallest wall time of ``repeat`` calls [s] (the least disturbed by other load)."""
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def bench_kinematics(m: int = 1_000_000, n_path: int = 10, p_path: int = 1) -> dict[str, Any]:
    theta = np.linspace(0.4, THETA_FLAT - 1e-6, m)
    t_fk = best_of(lambda: forward(3, 0, theta), 3)
    t_cf = best_of(lambda: closed_form(0, theta), 3)
    end = folding_range(n_path, p_path).end
    mech = lattice(n_path).mechanism(p_path)
    path = follow(mech, end)
    t_path = best_of(lambda: follow(mech, end), 3)
    drives = path.drives
    t_fk_same = best_of(lambda: forward(n_path, p_path, drives, "free"), 5)
    st = forward(n_path, p_path, drives, "free")
    err = float(np.abs(np.angle(np.exp(1j * (st.fold - path.fold)))).max())
    return {
        "nine_plate_forward_configs_per_s": m / t_fk,
        "nine_plate_closed_form_configs_per_s": m / t_cf,
        "path": {
            "n": n_path,
            "pattern": p_path,
            "range_end_deg": math.degrees(end),
            "reached_deg": math.degrees(float(drives[:, 0].min())),
            "points": int(drives.shape[0]),
            "newton_iterations": path.newton_iterations,
            "wall_s": t_path,
            "max_fold_diff_vs_closed_form_rad": err,
            "closed_form_same_points_s": t_fk_same,
            "ratio_path_over_closed_form": t_path / t_fk_same,
        },
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    ap.add_argument("--configs", type=int, default=1_000_000, help="closed-form batch size")
    args = ap.parse_args()
    res = {
        "machine": {
            "python": platform.python_version(),
            "cpu": platform.processor() or "?",
            "numpy": np.__version__,
        },
        "kinematics": bench_kinematics(args.configs),
    }
    if args.json:
        print(json.dumps(res, indent=2))
        return
    k = res["kinematics"]
    p = k["path"]
    print("Kinematics")
    print(
        f"  closed-form FK, nine-plate, vectorised: {k['nine_plate_forward_configs_per_s']:.3g}"
        " configs/s (target >= 1e6)"
    )
    print(
        f"  nine-plate closed forms (angles only):  "
        f"{k['nine_plate_closed_form_configs_per_s']:.3g} configs/s"
    )
    print(
        f"  path following n = {p['n']}, pattern {p['pattern']}, flat -> "
        f"{p['reached_deg']:.2f}° (range end {p['range_end_deg']:.2f}°): {p['wall_s']:.3f} s, "
        f"{p['points']} points, {p['newton_iterations']} Newton iterations (target < 1 s)"
    )
    print(
        f"  closed form at the same {p['points']} drive values: "
        f"{p['closed_form_same_points_s'] * 1e3:.2f} ms; max |Δ fold| "
        f"{p['max_fold_diff_vs_closed_form_rad']:.1e} rad; path / closed form = "
        f"{p['ratio_path_over_closed_form']:.0f}x"
    )


if __name__ == "__main__":
    main()
