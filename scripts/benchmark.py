"""Benchmarks (not timed tests): run `python scripts/benchmark.py [--json]`.

Kinematics (issue: kinematics core):
* closed-form forward kinematics throughput, nine-plate configurations per second, vectorised
  (target >= 1e6/s), both the general construction and the nine-plate closed forms;
* numerical path following for n = 10 and 20 over their whole physical range (target < 1 s);
* their ratio at equal accuracy: the closed form evaluated at the path's own drive values,
  checked to agree to <= 1e-9 rad.

Every ratio is measured within one run; absolute times depend on the (shared) machine.
"""

from __future__ import annotations

import argparse
import functools
import json
import math
import os
import platform
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _bootstrap import use_project_env

use_project_env(__file__, "mujoco", "matplotlib", "scipy")

import numpy as np

from origami_sim import lattice
from origami_sim.angles import max_angle_dist
from origami_sim.kinematics.lattice.branches import lattice_mechanism
from origami_sim.kinematics.lattice.continuation import follow
from origami_sim.kinematics.lattice.forward import forward
from origami_sim.kinematics.lattice.interference import folding_range
from origami_sim.kinematics.lattice.nine_plate import closed_form
from origami_sim.patterns.trilattice import THETA_FLAT


def best_of(fn: Callable[[], object], repeat: int = 5) -> float:
    """Smallest wall time of ``repeat`` calls [s] (the least disturbed by other load)."""
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def bench_kinematics(
    m: int = 1_000_000, paths: tuple[tuple[int, int], ...] = ((10, 1), (20, 441991))
) -> dict[str, Any]:
    theta = np.linspace(0.4, THETA_FLAT - 1e-6, m)
    t_fk = best_of(lambda: forward(3, 0, theta), 3)
    t_cf = best_of(lambda: closed_form(0, theta), 3)
    return {
        "nine_plate_forward_configs_per_s": m / t_fk,
        "nine_plate_closed_form_configs_per_s": m / t_cf,
        "paths": [_bench_path(n, p) for n, p in paths],
    }


def _bench_path(n: int, p: int) -> dict[str, Any]:
    """Numerical path following over the pattern's whole physical range, against the closed
    form at the same drives."""
    end = folding_range(n, p).end
    mech = lattice_mechanism(n, p)
    path = follow(mech, end)
    t_path = best_of(lambda: follow(mech, end), 3)
    drives = path.drives
    t_fk_same = best_of(lambda: forward(n, p, drives, "free"), 5)
    st = forward(n, p, drives, "free")
    err = max_angle_dist(st.fold, path.fold)
    return {
        "n": n,
        "pattern": p,
        "range_end_deg": math.degrees(end),
        "reached_deg": math.degrees(float(drives[:, 0].min())),
        "points": int(drives.shape[0]),
        "newton_iterations": path.newton_iterations,
        "wall_s": t_path,
        "max_fold_diff_vs_closed_form_rad": err,
        "closed_form_same_points_s": t_fk_same,
        "ratio_path_over_closed_form": t_path / t_fk_same,
    }


def _steps(model: Any, data: Any, k: int) -> None:
    """k raw MuJoCo steps in one call (no Python between them: the rawest rate)."""
    import mujoco

    mujoco.mj_step(model, data, nstep=k)


def _lattice_figures(n: int, p: int, r: Any) -> dict[str, float]:
    """θ at the end [rad], the largest distance to the closed form's branch [rad] (at up to 50
    samples spread over the run, as the job reports it) and the loop gap [plate sides] of a
    lattice run ``r`` (a SheetSimResult)."""
    from origami_sim.kinematics.lattice.reference import ClosedFormReference
    from origami_sim.kinematics.rigid import rigid_sheet
    from origami_sim.patterns.trilattice import lattice_sheet

    ref = ClosedFormReference(rigid_sheet(lattice_sheet(n, p)))
    picks = np.unique(np.linspace(0, len(r.time) - 1, min(len(r.time), 50)).astype(int))
    return {
        "theta_end": float(r.gap[-1]),
        "branch": max(ref.distance(r.fold[i]) for i in picks.tolist()),
        "loop_gap": float(r.loop_gap.max()),
    }


def bench_mujoco(sizes: tuple[int, ...] = (2, 3, 5, 10, 15, 20)) -> dict[str, Any]:
    """Build+compile time, raw mj_step rate and the cross-check error of a default fold."""
    import mujoco

    from origami_sim.model.description import from_lattice
    from origami_sim.model.mjcf import Physical, compile_model
    from origami_sim.sim.lattice import simulate

    # Pattern per size: 0 where it folds far; for n >= 10 (pattern 0 locks near flat) the one
    # of a sample with the lowest lock, found by tests of forward kinematics (see the note).
    patterns = {2: 0, 3: 0, 5: 7, 10: 3, 15: 2916, 20: 441991}
    rows = []
    for n in sizes:
        p = patterns.get(n, 0)
        desc = from_lattice(n, p)
        t_build = best_of(functools.partial(compile_model, desc), 3)
        _, model, _ = compile_model(desc)
        data = mujoco.MjData(model)
        mujoco.mj_resetDataKeyframe(model, data, 0)
        k = max(200, int(20000 / n**2))
        t_step = best_of(functools.partial(_steps, model, data, k), 3) / k
        r = simulate(n, p)
        fig = _lattice_figures(n, p, r)
        rows.append(
            {
                "n": n,
                "plates": n * n,
                "pattern": p,
                "build_compile_s": t_build,
                "steps_per_s": 1 / t_step,
                "stop_reason": r.stop_reason,
                "theta_end_deg": math.degrees(fig["theta_end"]),
                "max_fold_angle_error_deg": math.degrees(r.max_fold_angle_error),
                "max_branch_distance_deg": math.degrees(fig["branch"]),
                "max_loop_gap": fig["loop_gap"],
                "fold_wall_s": r.wall_s,
            }
        )
    # Integrator / timestep trade-off on the nine-plate fold (same run, ratios comparable).
    trade = []
    for integ in ("rk4", "implicitfast"):
        for dt in (0.00025, 0.0005, 0.001):
            r = simulate(3, 0, phys=Physical(integrator=integ, timestep=dt))
            trade.append(
                {
                    "integrator": integ,
                    "timestep": dt,
                    "stop_reason": r.stop_reason,
                    "max_fold_angle_error_deg": math.degrees(r.max_fold_angle_error),
                    "max_loop_gap": float(r.loop_gap.max()),
                    "steps_per_s": r.steps / r.wall_s,
                }
            )
    # Where the motion ends: MuJoCo's stop against the kinematic range with the plates' fold
    # limit, and against zero-thickness plates.
    contact = []
    for n, p, t in [(3, q, 0.002) for q in range(4)] + [
        (3, 0, 0.0005),
        (5, 3, 0.002),
        (5, 5, 0.002),
        (10, 1, 0.002),
        (10, 1, 0.0005),
    ]:
        phys = Physical(thickness=t)
        r = simulate(n, p, phys=phys)
        rng = folding_range(n, p, fold_limit=phys.fold_limit)
        ideal = folding_range(n, p, fold_limit=math.pi)
        contact.append(
            {
                "n": n,
                "pattern": p,
                "thickness_m": t,
                "fold_limit_deg": math.degrees(phys.fold_limit),
                "stop_reason": r.stop_reason,
                "stop_theta_deg": math.degrees(float(r.gap[-1])),
                "contact_theta_deg": None
                if r.contact_theta is None
                else math.degrees(r.contact_theta),
                "range_end_deg": math.degrees(rng.end),
                "range_end_reason": rng.end_reason,
                "zero_thickness_end_deg": math.degrees(ideal.end),
                "what_touches": r.contact_plates,
            }
        )
    return {"sizes": rows, "integrators": trade, "contact": contact}


def _env_steps(env: Any, action: Any, k: int) -> None:
    for _ in range(k):
        env.step(action)


def bench_envs(k: int = 300) -> dict[str, Any]:
    """Env steps/s against raw mj_step x frame_skip in the same run; vectorised throughput."""
    import gymnasium as gym

    from origami_sim.envs.fold import OrigamiFoldEnv

    rows = []
    for n in (3, 5):
        for analytic in (True, False):
            env = OrigamiFoldEnv(plates=n * n, analytic_info=analytic, target=0.9)
            env.reset(seed=0)
            t_env = best_of(functools.partial(_env_steps, env, np.zeros(env.model.nu), k), 3)
            env.reset(seed=0)
            m, d, fs = env.model, env.data, env.frame_skip
            t_raw = best_of(functools.partial(_steps, m, d, k * fs), 3)
            rows.append(
                {
                    "n": n,
                    "analytic_info": analytic,
                    "env_steps_per_s": k / t_env,
                    "raw_steps_per_s": k / t_raw,
                    "overhead": t_env / t_raw - 1,
                }
            )
            env.close()
    vec = []
    for mode in ("sync", "async"):
        envs = gym.make_vec(
            "OrigamiFold-v0", num_envs=2, vectorization_mode=mode, analytic_info=False
        )
        envs.reset(seed=0)
        acts = np.zeros((2, 1), dtype=np.float32)
        t = best_of(functools.partial(_env_steps, envs, acts, k // 2), 2)
        vec.append({"mode": mode, "num_envs": 2, "env_steps_per_s": 2 * (k // 2) / t})
        envs.close()
    return {"single": rows, "vector": vec}


def bench_vector(
    sizes: tuple[int, ...] = (1, 2, 4, 8, 32), k: int = 100, rounds: int = 9
) -> dict[str, Any]:
    """Native vector env (gym.make_vec vector_entry_point) against the single env and raw
    physics, nine plates, analytic info off: env steps per second (all N envs), in one run;
    and the same on a crease pattern (a 3 x 3 Miura-ori) at N = 2, 4, 8."""
    from origami_sim.patterns.generators import miura

    out = _vector_rows({"analytic_info": False, "target": 0.8}, sizes, k, rounds)
    sheet = _vector_rows({"sheet": miura(3, 3), "analytic_info": False}, (2, 4, 8), k, rounds)
    # The envs' default: the closed-form check in info, which the vector env batches.
    checked = _vector_rows({"target": 0.8}, (2, 8), k, max(3, rounds // 2))
    return {
        **out,
        "projection": _projection(out),
        "sheet": {"pattern": "miura 3x3", **sheet},
        "analytic_info": checked,
    }


def _projection(
    vec: dict[str, Any], sizes: tuple[int, ...] = (2, 8, 32, 128), cores: tuple[int, ...] = (16, 64)
) -> dict[str, Any]:
    """What the measured rates project to on a machine with more cores (a model, not a
    measurement): the physics spreads over the cores at this machine's raw rate per core, and
    the rest of a vector step (the task's NumPy code, under the GIL) stays serial.

    The serial part is timed here alone, the vector env stepping with its physics stubbed out,
    at N = ``sizes``, and fitted as t0 + t1·N; on P cores a step of N envs then takes
    ceil(N / P)·(one env's physics) + t0 + t1·N. Alone, the task code runs with warm caches,
    faster than after the physics (in the rows above it cost ~1.5x more at N = 2), so this
    projection is an upper bound.
    """
    import gymnasium as gym

    n, serial = [], []
    for m in sizes:
        v = gym.make_vec(
            "OrigamiFold-v0",
            num_envs=m,
            vectorization_mode="vector_entry_point",
            analytic_info=False,
            target=0.8,
        )
        v.reset(seed=0)
        v.unwrapped._run_physics = lambda mask: None  # type: ignore[attr-defined]
        act = np.zeros(v.action_space.shape or (m, 1), dtype=np.float32)
        reps = max(20, 2000 // m)
        serial.append(best_of(functools.partial(_env_steps, v, act, reps), 5) / reps)
        n.append(m)
        v.close()
    t1, t0 = (float(x) for x in np.polyfit(n, serial, 1))
    phys = 1.0 / vec["raw_control_steps_per_s"]
    single = vec["single_env_steps_per_s"]
    out: dict[str, Any] = {
        "serial_s": dict(zip(n, serial, strict=True)),
        "serial_fixed_s": t0,
        "serial_per_env_s": t1,
        "machines": [],
    }
    for p in cores:
        rate, m = max(
            (k / (math.ceil(k / p) * phys + t0 + t1 * k), k) for k in (p, 2 * p, 4 * p, 8 * p)
        )
        out["machines"].append(
            {"cores": p, "num_envs": m, "env_steps_per_s": rate, "vs_single": rate / single}
        )
    out["ceiling_env_steps_per_s"] = 1.0 / t1  # infinitely many cores: the serial code alone
    out["ceiling_vs_single"] = 1.0 / t1 / single
    return out


def _vector_rows(
    kwargs: dict[str, Any], sizes: tuple[int, ...], k: int, rounds: int
) -> dict[str, Any]:
    """OrigamiFold-v0 with ``kwargs``: the single env, raw mj_step, the vector env and the
    vector env's physics alone at each N.

    This VM's speed drifts by tens of percent within a minute, so for each N the four are
    timed in ``rounds`` interleaved rounds and each keeps its best: a ratio compares runs
    seconds apart. The vector env's physics alone (its thread pool stepping MuJoCo, no Python
    task code) is the ceiling of any vector env on this machine.
    """
    import gymnasium as gym
    import mujoco

    env = gym.make("OrigamiFold-v0", **kwargs)
    env.reset(seed=0)
    zero = np.zeros(env.action_space.shape or (1,), dtype=np.float32)
    u = env.unwrapped
    model, data = u.model, mujoco.MjData(u.model)  # type: ignore[attr-defined]
    mujoco.mj_resetDataKeyframe(model, data, 0)
    fs = u.frame_skip  # type: ignore[attr-defined]
    single_fn = functools.partial(_env_steps, env, zero, k)
    raw_fn = functools.partial(_steps, model, data, k * fs)
    rows = []
    singles, raws = [], []
    for n in sizes:
        v = gym.make_vec(
            "OrigamiFold-v0", num_envs=n, vectorization_mode="vector_entry_point", **kwargs
        )
        v.reset(seed=0)
        act = np.zeros(v.action_space.shape or (n, 1), dtype=np.float32)
        kk = max(10, k // n)
        everyone = np.ones(n, dtype=bool)
        vec_fn = functools.partial(_env_steps, v, act, kk)

        def pool_fn(v: Any = v, kk: int = kk, everyone: Any = everyone) -> None:
            for _ in range(kk):
                v.unwrapped._run_physics(everyone)

        rollout_fn = _rollout_physics(v.unwrapped, kk)
        best = {k: math.inf for k in ("single", "raw", "vector", "pool", "rollout")}
        for _ in range(rounds):
            for name, fn in (
                ("single", single_fn),
                ("raw", raw_fn),
                ("vector", vec_fn),
                ("pool", pool_fn),
                ("rollout", rollout_fn),
            ):
                best[name] = min(best[name], best_of(fn, 1))
        v.close()
        single, raw = k / best["single"], k / best["raw"]
        rate, pool = n * kk / best["vector"], n * kk / best["pool"]
        rollout = n * kk / best["rollout"]
        singles.append(single)
        raws.append(raw)
        rows.append(
            {
                "num_envs": n,
                "env_steps_per_s": rate,
                "single_env_steps_per_s": single,
                "vs_single": rate / single,
                "physics_steps_per_s": pool,
                # The ceiling here: the same threads stepping the same N physics, no task code.
                "physics_vs_single_physics": pool / raw,
                "overhead_vs_physics": pool / rate - 1,
                # The alternative the env could step with: MuJoCo's own persistent pool.
                "rollout_physics_steps_per_s": rollout,
                "rollout_vs_pool": rollout / pool,
                # Ideal on this machine: raw physics on every core (2 here) in parallel.
                "overhead_vs_ideal": raw * min(n, os.cpu_count() or 1) / rate - 1,
            }
        )
    env.close()
    return {
        "single_env_steps_per_s": max(singles),
        "raw_control_steps_per_s": max(raws),
        "rows": rows,
    }


def bench_viewer(sizes: tuple[int, ...] = (3, 6), moves: int = 15) -> dict[str, Any]:
    """Slider-to-scene latency of origami-sim view in headless chromium: from typing a new θ
    into the page's own control (Enter) to the page showing the state at it (the readout is
    updated in the same server callback, after the plates' poses are sent)."""
    import shutil
    import socket

    chromium = shutil.which("chromium")
    try:
        from playwright.sync_api import sync_playwright

        from origami_sim.app.viewer import HEADLESS_CHROMIUM_ARGS, Viewer
    except ImportError as e:
        return {"skipped": f"missing {e.name}"}
    if chromium is None:
        return {"skipped": "no chromium"}
    from origami_sim.app.viewer import SheetViewer
    from origami_sim.patterns.generators import miura

    args = list(HEADLESS_CHROMIUM_ARGS)
    rows = []
    cases: list[Any] = [*sizes, "miura 20x20"]
    for n, fast in [(n, f) for n in cases for f in (False, True)]:
        with socket.socket() as sk:
            sk.bind(("127.0.0.1", 0))
            port = int(sk.getsockname()[1])
        sheet = isinstance(n, str)
        v: Any = (
            SheetViewer(miura(20, 20), port=port, fast_render=fast)
            if sheet
            else Viewer(n, 0, port=port, fast_render=fast)
        )
        lat = []
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=chromium, args=args)
            page = browser.new_context(
                locale="en-US", viewport={"width": 960, "height": 640}
            ).new_page()
            page.goto(v.url)
            page.get_by_text("Connected").wait_for(timeout=30000)
            # Timed in the page: from the Enter keydown to the DOM showing the new state
            # (polled every 5 ms in the page).
            page.evaluate(
                "window.addEventListener('keydown', e => {"
                " if (e.key === 'Enter') window.__t0 = performance.now(); }, true)"
            )
            box = page.locator("input[type=text]").first
            if sheet:  # the fold parameter, 0.05 .. 0.9 of the motion
                end = v.mech.path.end_t
                values = [
                    round(end * (0.05 + 0.85 * ((k * 7) % moves) / moves), 4) for k in range(moves)
                ]
                shown = [f"fold = {x:.4f}" for x in values]
            else:
                lo = math.degrees(v.range.end) + 0.5
                values = [
                    round(lo + (59.0 - lo) * ((k * 7) % moves) / moves, 2) for k in range(moves)
                ]
                shown = [f"θ = {x:.2f}°" for x in values]
            for x, text in zip(values, shown, strict=True):
                box.fill(f"{x}")
                box.press("Enter")
                h = page.wait_for_function(
                    "w => document.body.innerText.includes(w) ? performance.now() - window.__t0"
                    " : false",
                    arg=text,
                    polling=5,
                    timeout=30000,
                )
                lat.append(float(h.json_value()) / 1e3)
            browser.close()
        v.stop()
        lat_ms = np.array(lat[1:]) * 1e3
        rows.append(
            {
                "n": n,
                "plates": v.mech.rigid.n_plates if sheet else n * n,
                "fast_render": fast,
                "median_ms": float(np.median(lat_ms)),
                "max_ms": float(lat_ms.max()),
            }
        )
    return {"rows": rows}


def _peak_rss(cmd: list[str], cwd: str) -> dict[str, Any]:
    """Run ``cmd``; its wall time [s], exit status and peak resident memory [MB] (wait4)."""
    import subprocess

    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    err = proc.stderr.read().decode(errors="replace").strip() if proc.stderr else ""
    return {
        "cmd": " ".join(cmd[1:]),
        "exit": os.waitstatus_to_exitcode(status),
        "wall_s": wall,
        "peak_rss_mb": usage.ru_maxrss / 1024,  # Linux: kilobytes
        "stderr_tail": err.splitlines()[-1] if err else "",
    }


#: MuJoCo options tried at n = 20 (bench_large): label, integrator, timestep [s] (None: the
#: default), and mjOption fields set on the compiled model.
LARGE_OPTIONS: list[tuple[str, str, float | None, dict[str, Any]]] = [
    ("euler (the default above 144 plates), Newton, sparse", "euler", None, {}),
    ("rk4 (the default up to 144 plates)", "rk4", None, {}),
    ("implicitfast", "implicitfast", None, {}),
    ("implicit", "implicit", None, {}),
    ("implicitfast, CG solver", "implicitfast", None, {"solver": 1}),
    ("implicitfast, dense Jacobian", "implicitfast", None, {"jacobian": 0}),
    (
        "implicitfast, tolerance 1e-12, 1000 iterations",
        "implicitfast",
        None,
        {"tolerance": 1e-12, "iterations": 1000},
    ),
    ("implicitfast, dt 0.05 ms", "implicitfast", 5e-5, {}),
    ("rk4, dt 0.05 ms", "rk4", 5e-5, {}),
]


def bench_large(n: int = 20, pattern: int = 441991, end_deg: float = 58.55) -> dict[str, Any]:
    """MuJoCo at n = 20 under each of LARGE_OPTIONS, in one run: raw mj_step rate, the fold
    loop's rate (sampling and branch checks included), and the fold's errors (within the
    drive's uncertainty, at the measured gaps, distance to the branch) and loop gap, on the
    pattern's fold from home (59.04°) to ``end_deg``.

    The solver options are set on the model simulate compiles (this script swaps
    origami_sim.sim.sheet.compile_model for the run; nothing else changes)."""
    import mujoco

    import origami_sim.sim.sheet as sim_mod
    from origami_sim.model.description import from_lattice
    from origami_sim.model.mjcf import Physical, compile_model
    from origami_sim.sim.lattice import simulate

    rows = []
    desc = from_lattice(n, pattern)
    for label, integ, dt, opt in LARGE_OPTIONS:
        phys = Physical(integrator=integ, timestep=dt)

        def compiled(*a: Any, _opt: dict[str, Any] = opt, **k: Any) -> Any:
            spec, model, layout = compile_model(*a, **k)
            for key, value in _opt.items():
                setattr(model.opt, key, value)
            return spec, model, layout

        _, model, _ = compiled(desc, phys)
        data = mujoco.MjData(model)
        mujoco.mj_resetDataKeyframe(model, data, 0)
        raw = 150 / best_of(functools.partial(_steps, model, data, 150), 3)
        sim_mod.compile_model = compiled
        try:
            r = simulate(n, pattern, theta_end=math.radians(end_deg), phys=phys)
        finally:
            sim_mod.compile_model = compile_model
        fig = _lattice_figures(n, pattern, r)
        rows.append(
            {
                "option": label,
                "raw_steps_per_s": raw,
                "loop_steps_per_s": r.steps / r.wall_s,
                "stop_reason": r.stop_reason,
                "max_fold_angle_error_deg": math.degrees(r.max_fold_angle_error),
                "error_at_measured_gaps_deg": (
                    r.summary()["max_fold_angle_error_at_measured_gaps_deg"] or math.nan
                ),
                "max_branch_distance_deg": math.degrees(fig["branch"]),
                "max_loop_gap": fig["loop_gap"],
            }
        )
    return {"n": n, "pattern": pattern, "end_deg": end_deg, "rows": rows}


def print_large(lg: dict[str, Any]) -> None:
    print(
        f"\nMuJoCo at n = {lg['n']} (pattern {lg['pattern']}, home -> {lg['end_deg']}°), "
        "target >= 500 steps/s within 0.1°:"
    )
    print(
        f"  {'option':<54} {'raw/s':>6} {'loop/s':>6} {'stop':<12} {'error':>8} {'@gaps':>8} "
        f"{'branch':>8} {'loop gap':>9}"
    )
    for r in lg["rows"]:
        print(
            f"  {r['option']:<54} {r['raw_steps_per_s']:6.0f} {r['loop_steps_per_s']:6.0f} "
            f"{r['stop_reason']:<12} {r['max_fold_angle_error_deg']:7.3f}° "
            f"{r['error_at_measured_gaps_deg']:7.3f}° {r['max_branch_distance_deg']:7.3f}° "
            f"{r['max_loop_gap']:9.1e}"
        )


def bench_memory(plates: int = 400) -> dict[str, Any]:
    """Peak resident memory of analyze, simulate and env construction at n = 20, each in its
    own process (target <= 1 GB each; analyze <= 30 s)."""
    import tempfile

    py = sys.executable
    env_code = (
        "import gymnasium as gym, numpy as np, origami_sim; "
        f"e = gym.make('OrigamiFold-v0', plates={plates}); e.reset(seed=0); "
        "[e.step(e.action_space.sample()) for _ in range(10)]; e.close()"
    )
    with tempfile.TemporaryDirectory() as tmp:
        rows = [
            _peak_rss([py, "-m", "origami_sim", "analyze", "--plates", str(plates), "--json"], tmp),
            _peak_rss(
                [
                    py,
                    "-m",
                    "origami_sim",
                    "simulate",
                    "--plates",
                    str(plates),
                    "--no-video",
                    "--quiet",
                    "--out",
                    os.path.join(tmp, "run"),
                ],
                tmp,
            ),
            _peak_rss([py, "-c", env_code], tmp),
        ]
    rows[-1]["cmd"] = f"gym.make('OrigamiFold-v0', plates={plates}), reset, 10 steps"
    return {"plates": plates, "target_mb": 1024, "rows": rows}


def _rollout_physics(vec: Any, kk: int) -> Callable[[], None]:
    """kk control steps of the vector env's N physics through ``mujoco.rollout``'s persistent
    thread pool instead of the env's threads: each env's state, warm start and controls in,
    frame_skip steps, the end state back into its MjData and its kinematics (what the
    measurement reads).

    The env cannot step this way and stay bit-identical to N single envs: rollout returns no
    warm start, so the next control step's solver would start elsewhere. This measures what
    the switch would buy."""
    import mujoco
    from mujoco import rollout

    envs = vec.envs
    m, fs, n = envs[0].model, envs[0].frame_skip, len(envs)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state0 = np.empty((n, mujoco.mj_stateSize(m, spec)))
    warm = np.empty((n, m.nv))
    ctrl = np.empty((n, fs, m.nu))
    out = np.empty((n, fs, state0.shape[1]))
    threads = vec._threads
    scratch = [mujoco.MjData(m) for _ in range(threads)]
    pool = rollout.Rollout(nthread=threads)

    def run() -> None:
        for _ in range(kk):
            for i, e in enumerate(envs):
                mujoco.mj_getState(m, e.data, state0[i], spec)
                warm[i] = e.data.qacc_warmstart
                ctrl[i] = e.data.ctrl
            pool.rollout(
                [m] * n,
                scratch,
                state0,
                ctrl,
                nstep=fs,
                initial_warmstart=warm,
                state=out,
                skip_checks=True,
            )
            for i, e in enumerate(envs):
                mujoco.mj_setState(m, e.data, out[i, -1], spec)
                mujoco.mj_kinematics(m, e.data)

    return run


def print_vector(vec: dict[str, Any]) -> None:
    print(
        f"\nNative vector env (make_vec vector_entry_point, nine plates, analytic info off): "
        f"single env {vec['single_env_steps_per_s']:.0f} steps/s, raw physics "
        f"{vec['raw_control_steps_per_s']:.0f} control steps/s per core"
    )
    for r in vec["rows"]:
        print(
            f"  N = {r['num_envs']:>2}: {r['env_steps_per_s']:6.0f} env steps/s = "
            f"{r['vs_single']:.2f}x the single env (target >= 1.8x at N >= 2); its physics "
            f"alone {r['physics_vs_single_physics']:.2f}x one env's, "
            f"{100 * r['overhead_vs_physics']:.0f}% faster than the env (target <= 15%); "
            f"mujoco.rollout's pool on the same states {r['rollout_vs_pool']:.2f}x the env's "
            "threads"
        )
    pj = vec["projection"]
    print(
        f"  projected (physics over P cores; the task code serial, alone "
        f"{1e6 * pj['serial_fixed_s']:.0f} us + {1e6 * pj['serial_per_env_s']:.1f} us per env a "
        "step, an upper bound): "
        + ", ".join(
            f"{m['cores']} cores at N = {m['num_envs']}: {m['env_steps_per_s']:.0f} env steps/s "
            f"({m['vs_single']:.1f}x one env)"
            for m in pj["machines"]
        )
        + f"; ceiling {pj['ceiling_env_steps_per_s']:.0f}/s ({pj['ceiling_vs_single']:.0f}x)"
    )
    print_sheet_vector(vec["sheet"])
    ai = vec["analytic_info"]
    print(
        f"  with the closed-form check in info (the default): single env "
        f"{ai['single_env_steps_per_s']:.0f} steps/s; "
        + ", ".join(
            f"N = {r['num_envs']}: {r['env_steps_per_s']:.0f} ({r['vs_single']:.2f}x)"
            for r in ai["rows"]
        )
    )


def print_sheet_vector(sv: dict[str, Any]) -> None:
    print(
        f"  crease pattern ({sv['pattern']}): single env {sv['single_env_steps_per_s']:.0f} "
        "steps/s; "
        + ", ".join(
            f"N = {r['num_envs']}: {r['env_steps_per_s']:.0f} ({r['vs_single']:.2f}x; "
            f"physics alone {r['physics_vs_single_physics']:.2f}x)"
            for r in sv["rows"]
        )
    )


def print_memory(mem: dict[str, Any]) -> None:
    print(f"\nMemory at {mem['plates']} plates (peak resident, own process; target <= 1 GB):")
    for r in mem["rows"]:
        note = "" if r["exit"] == 0 else f"  [exit {r['exit']}: {r['stderr_tail'][:90]}]"
        print(f"  {r['peak_rss_mb']:7.0f} MB {r['wall_s']:7.1f} s  {r['cmd']}{note}")


def bench_job() -> dict[str, Any]:
    """The default main job (nine-plate, with video) end to end, and where the time goes."""
    import tempfile
    from pathlib import Path

    from origami_sim.outputs.render import choose_gl_backend

    choose_gl_backend()
    from origami_sim.app.job import JobOptions, run_job

    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        code, summary = run_job(JobOptions(n=3, out=Path(tmp) / "run", quiet=True))
        wall = time.perf_counter() - t0
    return {
        "exit": code,
        "wall_s": wall,
        "timing_s": summary["timing_s"],
        "video": summary["video"],
    }


def print_job(j: dict[str, Any]) -> None:
    t = j["timing_s"]
    print(
        f"\nDefault job (python scripts/simulate.py --plates 9): {j['wall_s']:.2f} s end to end "
        f"(target <= 15 s): simulate {t['simulate']:.2f} + render {t['render']:.2f} + encode "
        f"{t['encode']:.2f} + export {t['export']:.2f} s; {j['video']}"
    )


def _triangulated_miura(cols: int, rows: int) -> Any:
    """A Miura-ori whose quads are split along a diagonal into two triangular plates, the
    diagonal an unassigned crease (2·cols·rows plates)."""
    from origami_sim.patterns.generators import miura
    from origami_sim.patterns.sheet import sheet_from_graph

    m = miura(cols, rows)
    edges = [tuple(e) for e in m.edges.tolist()]
    asg = list(m.assignment)
    faces: list[tuple[int, ...]] = []
    for a, b, c, d in m.faces:
        faces += [(a, b, c), (a, c, d)]
        edges.append((a, c))
        asg.append("U")
    title = f"triangulated Miura-ori {cols}x{rows}"
    fold = np.full(len(edges), np.nan)  # the reader's checks too: the same faces, checked
    return sheet_from_graph(title, m.vertices, np.array(edges), asg, fold, faces=faces, title=title)


def bench_patterns(big: int = 75, mid: int = 20) -> dict[str, Any]:
    """Any crease pattern (issue: any rigid crease pattern): the rigid-folding kinematics of
    Miura-ori sheets (one solve at a new drive value, the whole path, read + analyse), the
    MJCF build of a sheet, a triangulated sheet of 2·mid² plates, and MuJoCo on a sheet
    against raw mj_step of the same model."""
    import tempfile

    import mujoco

    from origami_sim.kinematics import rigid
    from origami_sim.kinematics.contact import DEFAULT_FOLD_LIMIT
    from origami_sim.kinematics.folding import SheetMechanism
    from origami_sim.model.description import from_sheet
    from origami_sim.model.mjcf import Physical, compile_model
    from origami_sim.patterns.generators import miura
    from origami_sim.patterns.sheet import read_fold
    from origami_sim.sim.sheet import simulate_sheet

    out: dict[str, Any] = {}
    # 1. The large Miura-ori: model, seed, path; then one solve at a new drive value.
    t0 = time.perf_counter()
    rs = rigid.rigid_sheet(miura(big, big))
    t1 = time.perf_counter()
    seed = rigid.find_branch(rs)
    t2 = time.perf_counter()
    path = rigid.follow(rs, seed=seed)
    t3 = time.perf_counter()
    k = len(path.t) // 2
    new_value = 0.5 * (path.t[k] + path.t[k + 1]) * path.drive.targets
    solve = best_of(lambda: rigid.reference_at(rs, path.drive, new_value, path.fold[k]), 3)
    x = rigid.reference_at(rs, path.drive, new_value, path.fold[k])
    out["miura_big"] = {
        "cells": f"{big}x{big}",
        "plates": rs.n_plates,
        "creases": rs.n_creases,
        "unknowns_and_equations": [rs.n_creases, 3 * len(rs.interior)],
        "model_s": t1 - t0,
        "seed_s": t2 - t1,
        "path_s": t3 - t2,
        "path_points": len(path.t),
        "end_reason": path.end_reason,
        "one_solve_s": solve,
        "one_solve_closure": rigid.closure_error(rs, x) if x is not None else None,
    }
    # 2. Read + analyse a mid x mid Miura-ori from its FOLD file (DOF flat and folded, branch,
    #    path to the end of its range), and build + compile its MuJoCo model.
    with tempfile.TemporaryDirectory() as tmp:
        f = Path(tmp) / "m.fold"
        miura(mid, mid).write(f)
        t0 = time.perf_counter()
        mech = SheetMechanism.build(read_fold(f))
        dofs = mech.dof()
        t1 = time.perf_counter()
    t2 = time.perf_counter()
    desc = from_sheet(mech)
    compile_model(desc)
    t3 = time.perf_counter()
    out["miura_mid"] = {
        "cells": f"{mid}x{mid}",
        "plates": mech.rigid.n_plates,
        "read_analyse_s": t1 - t0,
        "dof": dofs,
        "end_reason": mech.path.end_reason,
        "mjcf_build_compile_s": t3 - t2,
    }
    # MJCF of the big one too.
    mech_big = SheetMechanism(rs.sheet, rs, path.seed, path.drive, path, DEFAULT_FOLD_LIMIT)
    t0 = time.perf_counter()
    _, model_big, _ = compile_model(from_sheet(mech_big))
    out["miura_big"]["mjcf_build_compile_s"] = time.perf_counter() - t0
    out["miura_big"]["mujoco_bodies"] = int(model_big.nbody)
    # 3. A triangulated sheet of 2·mid² plates through the same steps.
    tri = _triangulated_miura(mid, mid)
    t0 = time.perf_counter()
    mech_tri = SheetMechanism.build(tri)
    dof_tri = mech_tri.dof()
    t1 = time.perf_counter()
    compile_model(from_sheet(mech_tri))
    t2 = time.perf_counter()
    out["triangulated"] = {
        "plates": mech_tri.rigid.n_plates,
        "creases": mech_tri.rigid.n_creases,
        "analyse_s": t1 - t0,
        "dof": dof_tri,
        "driving_creases": len(mech_tri.drive.creases),
        "end_reason": mech_tri.path.end_reason,
        "mjcf_build_compile_s": t2 - t1,
    }
    # 4. MuJoCo on sheets: the simulation's steps/s against raw mj_step of the same model.
    rows = []
    for sheet in (miura(3, 3), miura(6, 6), miura(10, 10)):
        phys = Physical()
        m = SheetMechanism.build(sheet, fold_limit=phys.fold_limit)
        res = simulate_sheet(m, phys=phys)
        _, mm, _ = compile_model(from_sheet(m), phys)
        d = mujoco.MjData(mm)
        mujoco.mj_resetDataKeyframe(mm, d, 0)
        nraw = 2000

        def raw_steps(mm: Any = mm, d: Any = d, k: int = nraw) -> None:
            mujoco.mj_step(mm, d, nstep=k)

        raw = nraw / best_of(raw_steps, 3)
        s = res.summary()
        rows.append(
            {
                "pattern": sheet.title,
                "plates": m.rigid.n_plates,
                "stop_reason": s["stop_reason"],
                "max_fold_angle_error_deg": s["max_fold_angle_error_deg"],
                "max_loop_gap": s["max_loop_gap"],
                "steps_per_s": s["steps_per_s"],
                "raw_steps_per_s": raw,
                "overhead": raw / s["steps_per_s"] - 1 if s["steps_per_s"] else None,
            }
        )
    out["mujoco"] = rows
    out["lattice_fold"] = [
        _bench_lattice_fold(n, p) for n, p in ((4, 2), (6, 7), (15, 2916), (20, 441991))
    ]
    return out


def _bench_lattice_fold(n: int, pattern: int) -> dict[str, Any]:
    """The n² lattice written as FOLD (base plates included) and read back as a generic crease
    pattern: analyse (branch, drive, path), the path's largest difference from the closed form
    at the file's own frames, and (up to 36 plates) MuJoCo without gravity against the path
    follower."""
    import tempfile

    from origami_sim.kinematics.folding import SheetMechanism
    from origami_sim.model.mjcf import Physical
    from origami_sim.outputs.export import lattice_fold_document, write_fold
    from origami_sim.patterns.sheet import read_fold
    from origami_sim.sim.sheet import simulate_sheet

    lat = lattice(n)
    end = folding_range(n, pattern).end
    thetas = np.linspace(math.radians(58.0), end + math.radians(1.0), 4)
    st = forward(n, pattern, thetas)
    with tempfile.TemporaryDirectory() as tmp:
        f = Path(tmp) / "lattice.fold"
        write_fold(f, lattice_fold_document(n, pattern, thetas))
        sheet = read_fold(f)
    t0 = time.perf_counter()
    mech = SheetMechanism.build(sheet)
    t_build = time.perf_counter() - t0
    rs = mech.rigid
    gen = {frozenset(rs.crease_ends[c].tolist()): c for c in range(rs.n_creases)}
    to_gen = np.array([gen[frozenset(e)] for e in lat.crease_pattern.creases.tolist()])
    diff = 0.0
    compared = 0
    for k in range(len(thetas)):
        exact = np.zeros(rs.n_creases)
        exact[to_gen] = st.fold[k]
        signed = rs.mv != 0
        if (np.sign(exact[signed]) != rs.mv[signed]).any():
            continue  # a frame where creases have crossed flat: not on the file's-signs branch
        got = mech.reference(exact[mech.drive.creases])  # from the nearest path point
        diff = max(diff, float(np.abs(got - exact).max()) if got is not None else math.inf)
        compared += 1
    row: dict[str, Any] = {
        "n": n,
        "pattern": pattern,
        "creases": rs.n_creases,
        "dof": mech.dof()["folded"],
        "analyse_s": t_build,
        "end_reason": mech.path.end_reason,
        "max_diff_vs_closed_form_rad": diff,
        "frames_compared": f"{compared}/{len(thetas)}",
    }
    if n * n <= 36:
        phys = Physical(gravity=False)
        mech = SheetMechanism.build(sheet, fold_limit=phys.fold_limit)
        res = simulate_sheet(mech, phys=phys)
        row.update(
            mujoco_stop=res.stop_reason,
            mujoco_max_error_deg=math.degrees(res.max_fold_angle_error),
            mujoco_loop_gap=float(res.loop_gap.max()),
        )
    return row


def bench_fold_sweep(sizes: tuple[int, ...] = (6, 7)) -> dict[str, Any]:
    """Every pattern of the n² lattice written as FOLD (its kinematic states from 58° to past
    its range end) and read back as a crease pattern: which the FOLD route analyses (branch,
    drive, path) and which it refuses, and whether the pattern's creases cross flat along
    the lattice's own motion (then the file's assignment, its folded state's signs, is not the
    motion's)."""
    import tempfile

    from origami_sim.kinematics.folding import SheetMechanism
    from origami_sim.kinematics.rigid import NotRigidlyFoldable
    from origami_sim.outputs.export import lattice_fold_document, write_fold
    from origami_sim.patterns.sheet import read_fold

    out = []
    for n in sizes:
        lat = lattice(n)
        rows: dict[str, list[int]] = {}
        for p in range(2 ** (n - 1)):
            end = folding_range(n, p).end
            thetas = np.linspace(math.radians(58.0), end + 0.3 * (math.radians(58.0) - end), 4)
            st = forward(n, p, thetas)
            crosses = bool((np.sign(st.fold[-1]) != lat.mv_assignment(p)).any())
            with tempfile.TemporaryDirectory() as tmp:
                f = Path(tmp) / "lattice.fold"
                write_fold(f, lattice_fold_document(n, p, thetas))
                sheet = read_fold(f)
            try:
                mech = SheetMechanism.build(sheet)
                via = " through waypoints" if mech.drive.via_t is not None else ""
                key = (
                    f"analysed, drive from the {mech.drive.source}{via}, range ends at "
                    f"{mech.path.end_reason}"
                )
            except NotRigidlyFoldable:
                key = "refused"
            key += ", creases cross flat" if crosses else ""
            rows.setdefault(key, []).append(p)
        out.append({"n": n, "patterns": 2 ** (n - 1), "outcomes": rows})
    return {"sizes": out}


def print_fold_sweep(res: dict[str, Any]) -> None:
    print("\nThe n² lattice's FOLD export of every pattern, read back as a crease pattern")
    for r in res["sizes"]:
        done = sum(len(v) for k, v in r["outcomes"].items() if k.startswith("analysed"))
        print(f"  n = {r['n']}: {done} of {r['patterns']} analysed")
        for k, v in sorted(r["outcomes"].items()):
            shown = ", ".join(str(p) for p in v[:12]) + (", ..." if len(v) > 12 else "")
            print(f"    {k}: {len(v)} ({shown})")


def print_patterns(pt: dict[str, Any]) -> None:
    b, m, tr = pt["miura_big"], pt["miura_mid"], pt["triangulated"]
    print("\nAny crease pattern (rigid-folding kinematics, sparse Jacobian, SuperLU)")
    print(
        f"  Miura-ori {b['cells']} ({b['plates']} plates, {b['creases']} creases, "
        f"{b['unknowns_and_equations'][1]} equations): model {b['model_s']:.2f} s, seed "
        f"{b['seed_s']:.2f} s, whole path {b['path_s']:.2f} s ({b['path_points']} points, "
        f"{b['end_reason']}; target <= 5 s); one solve at a new drive value "
        f"{b['one_solve_s']:.3f} s (target <= 0.2 s); MJCF build + compile "
        f"{b['mjcf_build_compile_s']:.2f} s ({b['mujoco_bodies']} bodies)"
    )
    print(
        f"  Miura-ori {m['cells']}: read + analyse {m['read_analyse_s']:.2f} s (target <= 1 s; "
        f"DOF {m['dof']['folded']} folded / {m['dof']['flat']} flat, {m['end_reason']}); MJCF "
        f"build + compile {m['mjcf_build_compile_s']:.2f} s (target <= 1 s)"
    )
    print(
        f"  triangulated, {tr['plates']} plates / {tr['creases']} creases: analyse "
        f"{tr['analyse_s']:.2f} s (DOF {tr['dof']['folded']} folded / {tr['dof']['flat']} flat, "
        f"{tr['driving_creases']} driving creases, {tr['end_reason']}); MJCF build + compile "
        f"{tr['mjcf_build_compile_s']:.2f} s"
    )
    print("  MuJoCo, default physics, folded to the end of the range:")
    for r in pt["mujoco"]:
        print(
            f"    {r['pattern']:<34} {r['plates']:>4} plates: {r['steps_per_s']:.0f} steps/s "
            f"vs raw mj_step {r['raw_steps_per_s']:.0f}/s (overhead {100 * r['overhead']:.0f}%); "
            f"max err {r['max_fold_angle_error_deg']:.2e}°, loop gap {r['max_loop_gap']:.1e} "
            f"({r['stop_reason']})"
        )
    print("  the n² lattice written as FOLD and read back as a crease pattern:")
    for r in pt["lattice_fold"]:
        line = (
            f"    n = {r['n']:>2}, pattern {r['pattern']}: {r['creases']} creases, "
            f"{r['dof']} DOF, analyse {r['analyse_s']:.2f} s ({r['end_reason']}); path vs "
            f"closed form at the file's frames of its signs ({r['frames_compared']}) "
            f"{r['max_diff_vs_closed_form_rad']:.1e} rad"
        )
        if "mujoco_stop" in r:
            line += (
                f"; MuJoCo (no gravity) {r['mujoco_max_error_deg']:.2e}° from the path follower, "
                f"loop gap {r['mujoco_loop_gap']:.1e} ({r['mujoco_stop']})"
            )
        print(line)


def bench_compliant(
    sizes: tuple[int, ...] = (3, 6, 10, 20),
    steps: int = 2000,
    reference_sizes: tuple[int, ...] = (35, 50, 71),
) -> dict[str, Any]:
    """Panels that bend: the compliant MuJoCo model's loop (its loop springs applied, then
    mj_step) against its mj_step calls alone in that loop (:func:`_loop_and_raw`); and the
    quasi-static
    reference's cost per fold-percent step, on Miura-ori sheets of growing size (the
    reference alone on ``reference_sizes``: up to 10,082 triangles, the size of a 75x75 box
    pleat's 11,250), with the power law its cost grows by."""

    from origami_sim.kinematics import compliant as bh
    from origami_sim.patterns.generators import miura
    from origami_sim.sim import compliant as cs

    rows = []
    for n in sizes:
        m = bh.bar_and_hinge(miura(n, n))
        cm = cs.build_compliant(m, cs.CompliantPhysics(contact=False))
        k = max(50, steps // max(1, len(m.tris) // 50))
        t_loop, t_raw = _loop_and_raw(cm, k)
        t0 = time.perf_counter()
        p = bh.fold_static(m, np.linspace(0.05, 0.3, 6))
        ref_s = (time.perf_counter() - t0) / 6
        rows.append(
            {
                "cells": f"{n}x{n}",
                "triangles": len(m.tris),
                "loop_hinges": len(cm.loop_hinge),
                "timestep_s": float(cm.model.opt.timestep),
                "loop_steps_per_s": k / t_loop,
                "raw_steps_per_s": k / t_raw,
                "ratio": t_raw / t_loop,
                "reference_s_per_fold_step": ref_s,
                "reference_newton_iterations": p.iterations.tolist(),
            }
        )
    big = []
    for n in reference_sizes:
        m = bh.bar_and_hinge(miura(n, n))
        t0 = time.perf_counter()
        p = bh.fold_static(m, np.linspace(0.05, 0.15, 3))
        big.append(
            {
                "cells": f"{n}x{n}",
                "triangles": len(m.tris),
                "reference_s_per_fold_step": (time.perf_counter() - t0) / 3,
                "reference_newton_iterations": p.iterations.tolist(),
            }
        )
    nodes = [_bench_nodes(n, steps) for n in sizes]
    every = rows + big
    tri = np.log([r["triangles"] for r in every])
    cost = np.log([r["reference_s_per_fold_step"] for r in every])
    exponent = float(np.polyfit(tri[-4:], cost[-4:], 1)[0])  # the largest four sizes
    return {"rows": rows, "reference_rows": big, "reference_exponent": exponent, "node_rows": nodes}


def _loop_and_raw(cm: Any, steps: int) -> tuple[float, float]:
    """Best-of-three wall times [s] of ``steps`` steps of a compliant model's loop (the forces
    MuJoCo does not apply itself, then mj_step) and of its mj_step calls alone in that same
    loop, from its nudged flat state at fold percent 0.2 (each run from that state). Raw
    mj_step on its own would step another sheet: without the loop's forces, or with stale
    ones, the sheet folds elsewhere (under held forces a 20x20 node sheet crumpled into its
    self-collision's candidates at 34 steps/s, against 1,194 in the loop)."""
    import mujoco

    d = mujoco.MjData(cm.model)
    d.qpos[:] = cm.seed()
    mujoco.mj_forward(cm.model, d)
    cm.set_percent(0.2)
    start = (d.qpos.copy(), d.qvel.copy())
    best_loop = best_step = math.inf
    for _ in range(3):
        d.qpos[:], d.qvel[:] = start
        mujoco.mj_forward(cm.model, d)
        in_step = 0.0
        t0 = time.perf_counter()
        for _ in range(steps):
            cm.apply_springs(d)
            t1 = time.perf_counter()
            mujoco.mj_step(cm.model, d)
            in_step += time.perf_counter() - t1
        best_loop = min(best_loop, time.perf_counter() - t0)
        best_step = min(best_step, in_step)
    return best_loop, best_step


def _bench_nodes(n: int, steps: int) -> dict[str, Any]:
    """The node model (Origami Simulator's formulation and stiffness) on an n x n Miura-ori:
    its loop (the compiled hinges, then mj_step) against raw mj_step of the same
    model (best of three each), with and without the flex's self-collision."""

    from origami_sim.kinematics import compliant as bh
    from origami_sim.patterns.generators import miura
    from origami_sim.sim import compliant as cs

    m = bh.bar_and_hinge(miura(n, n), bh.Compliance.origami_simulator())
    row: dict[str, Any] = {"cells": f"{n}x{n}", "triangles": len(m.tris)}
    for contact in (True, False):
        nm = cs.build_compliant(m, cs.NodePhysics(contact=contact))
        t_loop, t_raw = _loop_and_raw(nm, steps)
        key = "contact" if contact else "no_contact"
        row[f"loop_steps_per_s_{key}"] = steps / t_loop
        row[f"raw_steps_per_s_{key}"] = steps / t_raw
        row[f"ratio_{key}"] = t_raw / t_loop
        row["timestep_s"] = float(nm.model.opt.timestep)
    return row


def _print_rows(title: str, rows: list[dict[str, Any]], line: Callable[[Any], str]) -> None:
    """A table's title line, then ``line(row)`` for each row."""
    print(title)
    for r in rows:
        print(line(r))


def print_compliant(res: dict[str, Any]) -> None:
    _print_rows(
        "\nPanels that bend (bar-and-hinge), Miura-ori n x n:",
        res["rows"],
        lambda r: (
            f"  {r['cells']:>5} ({r['triangles']:>4} triangles, {r['loop_hinges']:>3} loop "
            f"hinges, dt {r['timestep_s']:.1e} s): MuJoCo loop {r['loop_steps_per_s']:.0f} "
            f"steps/s vs its mj_step alone {r['raw_steps_per_s']:.0f} ({r['ratio']:.2f}x); "
            f"reference {r['reference_s_per_fold_step'] * 1e3:.0f} ms per fold-percent step"
        ),
    )
    for r in res.get("reference_rows", []):
        print(
            f"  {r['cells']:>5} ({r['triangles']:>5} triangles): reference "
            f"{r['reference_s_per_fold_step']:.1f} s per fold-percent step (Newton iterations "
            f"{r['reference_newton_iterations']})"
        )
    if res.get("node_rows"):
        print("  the node model (Origami Simulator's formulation and stiffness):")
    for r in res.get("node_rows", []):
        print(
            f"  {r['cells']:>5} ({r['triangles']:>4} triangles, dt {r['timestep_s']:.1e} s): "
            f"loop {r['loop_steps_per_s_contact']:.0f} steps/s vs its mj_step alone "
            f"{r['raw_steps_per_s_contact']:.0f} ({r['ratio_contact']:.2f}x); without "
            f"self-collision {r['loop_steps_per_s_no_contact']:.0f} vs "
            f"{r['raw_steps_per_s_no_contact']:.0f} ({r['ratio_no_contact']:.2f}x)"
        )
    if "reference_exponent" in res:
        print(
            f"  the reference's cost grows as triangles^{res['reference_exponent']:.2f} "
            "(the largest four sizes)"
        )


def bench_loop(repeat: int = 3) -> dict[str, Any]:
    """The fold loop against raw ``mj_step`` on the same model, interleaved, best of
    ``repeat``: nine plates (the lattice's sheet, its coupled pivots, the closed form as
    reference, batched after the run and asked in the loop only where the branch check needs
    it) and a 3x3 Miura-ori (the path follower's reference at each sample). The loop's rate is
    steps / wall time of the simulation's loop."""
    import mujoco

    from origami_sim.kinematics.folding import SheetMechanism
    from origami_sim.model.description import from_lattice, from_sheet
    from origami_sim.model.mjcf import compile_model
    from origami_sim.patterns.generators import miura
    from origami_sim.sim.lattice import simulate
    from origami_sim.sim.sheet import simulate_sheet

    mech = SheetMechanism.build(miura(3, 3))
    runs: dict[str, tuple[Callable[[], Any], Any]] = {
        "nine plates": (lambda: simulate(3, 0), compile_model(from_lattice(3, 0))[1]),
        "Miura-ori 3x3": (lambda: simulate_sheet(mech), compile_model(from_sheet(mech, 0.05))[1]),
    }
    rows = []
    for name, (run, model) in runs.items():
        data = mujoco.MjData(model)
        loop = raw = 0.0
        for _ in range(repeat):
            r = run()
            loop = max(loop, r.steps / r.wall_s)
            mujoco.mj_resetDataKeyframe(model, data, 0)
            raw = max(raw, 4000 / best_of(functools.partial(_steps, model, data, 4000), 1))
        rows.append(
            {"mechanism": name, "steps": r.steps, "loop_steps_per_s": loop,
             "raw_steps_per_s": raw, "ratio": loop / raw}
        )  # fmt: skip
    return {"rows": rows}


def print_loop(res: dict[str, Any]) -> None:
    _print_rows(
        "\nFold loop against raw mj_step (same model, best of 3, interleaved)",
        res["rows"],
        lambda r: (
            f"  {r['mechanism']:>14}: loop {r['loop_steps_per_s']:.0f} steps/s, raw "
            f"{r['raw_steps_per_s']:.0f} steps/s: {r['ratio']:.2f} of raw ({r['steps']} steps)"
        ),
    )


def bench_verdict(
    sizes: tuple[int, ...] = (10, 40, 75), search: tuple[int, ...] = (4, 10)
) -> dict[str, Any]:
    """How fast a big non-rigid sheet is called not rigidly foldable: the n x n map fold
    (every vertex two straight creases crossing), through find_branch as it stands (the
    degree-4 vertex verdict first), and for the small ones also the sheet-wide search alone
    (the vertex verdict switched off): seconds, one run each."""
    from origami_sim.kinematics import rigid
    from origami_sim.kinematics.rigid import branch
    from origami_sim.patterns.generators import map_fold

    def verdict(n: int) -> float:
        rs = rigid.rigid_sheet(map_fold(n, n))
        t0 = time.perf_counter()
        try:
            branch.find_branch(rs)
        except rigid.NotRigidlyFoldable:
            return time.perf_counter() - t0
        raise AssertionError(f"the {n}x{n} map fold was found rigidly foldable")

    rows = []
    for n in sizes:
        t0 = time.perf_counter()
        rigid.rigid_sheet(map_fold(n, n))
        build = time.perf_counter() - t0
        row: dict[str, Any] = {"n": n, "model_s": build, "verdict_s": verdict(n)}
        if n in search:
            saved = branch.degree4_refusal
            branch.degree4_refusal = lambda rs: None
            try:
                row["search_alone_s"] = verdict(n)
            finally:
                branch.degree4_refusal = saved
        rows.append(row)
    return {"rows": rows}


def print_verdict(res: dict[str, Any]) -> None:
    print("\nNot rigidly foldable: the n x n map fold's verdict (find_branch)")
    for r in res["rows"]:
        alone = r.get("search_alone_s")
        extra = "" if alone is None else f"; the search alone {alone:.2f} s"
        print(
            f"  {r['n']:>3} x {r['n']:<3}: verdict {r['verdict_s'] * 1e3:.1f} ms (the rigid "
            f"model {r['model_s']:.2f} s){extra}"
        )


def main() -> None:
    from origami_sim.outputs.render import choose_gl_backend

    choose_gl_backend()  # before anything imports mujoco
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    ap.add_argument("--configs", type=int, default=1_000_000, help="closed-form batch size")
    ap.add_argument(
        "--only",
        choices=(
            "patterns",
            "foldsweep",
            "viewer",
            "memory",
            "vector",
            "large",
            "compliant",
            "loop",
            "verdict",
            "job",
        ),
        default=None,
        help="run one section only (patterns: any crease pattern; foldsweep: every lattice "
        "pattern read back from FOLD)",
    )
    args = ap.parse_args()
    if args.only is not None:
        # One section: its measurement and its printout (the viewer's is its JSON).
        sections: dict[str, tuple[Callable[[], dict[str, Any]], Any]] = {
            "vector": (bench_vector, print_vector),
            "large": (bench_large, print_large),
            "memory": (bench_memory, print_memory),
            "patterns": (bench_patterns, print_patterns),
            "foldsweep": (bench_fold_sweep, print_fold_sweep),
            "viewer": (bench_viewer, None),
            "compliant": (bench_compliant, print_compliant),
            "loop": (bench_loop, print_loop),
            "verdict": (bench_verdict, print_verdict),
            "job": (bench_job, print_job),
        }
        run, show = sections[args.only]
        out = run()
        if args.json or show is None:
            print(json.dumps(out, indent=2))
        else:
            show(out)
        return
    res = {
        "machine": {
            "python": platform.python_version(),
            "cpu": platform.processor() or "?",
            "numpy": np.__version__,
        },
        "kinematics": bench_kinematics(args.configs),
        "mujoco": bench_mujoco(),
        "job": bench_job(),
        "envs": bench_envs(),
        "vector": bench_vector(),
        "large": bench_large(),
        "viewer": bench_viewer(),
        "patterns": bench_patterns(),
        "memory": bench_memory(),
        "compliant": bench_compliant(),
        "loop": bench_loop(),
        "verdict": bench_verdict(),
    }
    if args.json:
        print(json.dumps(res, indent=2))
        return
    k = res["kinematics"]
    print("Kinematics")
    print(
        f"  closed-form FK, nine-plate, vectorised: {k['nine_plate_forward_configs_per_s']:.3g}"
        " configs/s (target >= 1e6)"
    )
    print(
        f"  nine-plate closed forms (angles only):  "
        f"{k['nine_plate_closed_form_configs_per_s']:.3g} configs/s"
    )
    for p in k["paths"]:
        print(
            f"  path following n = {p['n']}, pattern {p['pattern']}, flat -> "
            f"{p['reached_deg']:.2f}° (range end {p['range_end_deg']:.2f}°): "
            f"{p['wall_s']:.3f} s, {p['points']} points, {p['newton_iterations']} Newton "
            "iterations (target < 1 s)"
        )
        print(
            f"    closed form at the same {p['points']} drive values: "
            f"{p['closed_form_same_points_s'] * 1e3:.2f} ms; max |Δ fold| "
            f"{p['max_fold_diff_vs_closed_form_rad']:.1e} rad; path / closed form = "
            f"{p['ratio_path_over_closed_form']:.0f}x"
        )

    mj = res["mujoco"]
    print("\nMuJoCo (default physics: RK4, dt = 0.25 ms; 0.1 ms above 144 plates)")
    print(
        f"  {'n':>3} {'plates':>6} {'pattern':>7} {'build+compile':>13} {'steps/s':>9} "
        f"{'stop':>8} {'θ end':>7} {'max err':>9} {'branch':>9} {'loop gap':>9} {'fold s':>7}"
    )
    for r in mj["sizes"]:
        print(
            f"  {r['n']:>3} {r['plates']:>6} {r['pattern']:>7} {r['build_compile_s']:>12.3f}s "
            f"{r['steps_per_s']:>9.0f} {r['stop_reason']:>8} {r['theta_end_deg']:>6.2f}° "
            f"{r['max_fold_angle_error_deg']:>8.4f}° {r['max_branch_distance_deg']:>8.4f}° "
            f"{r['max_loop_gap']:>9.1e} {r['fold_wall_s']:>7.2f}"
        )
    print("\n  nine-plate fold, integrator and timestep:")
    for r in mj["integrators"]:
        print(
            f"    {r['integrator']:>12} dt {r['timestep'] * 1e3:.2f} ms: max err "
            f"{r['max_fold_angle_error_deg']:.4f}°, loop gap {r['max_loop_gap']:.1e}, "
            f"{r['steps_per_s']:.0f} steps/s ({r['stop_reason']})"
        )
    print("\n  where the motion ends: MuJoCo vs the kinematic range (with the fold limit) vs")
    print("  zero-thickness plates:")
    for r in mj["contact"]:
        print(
            f"    n = {r['n']}, pattern {r['pattern']}, {r['thickness_m'] * 1e3:.1f} mm "
            f"(limit ±{r['fold_limit_deg']:.2f}°): MuJoCo {r['stop_reason']} at "
            f"{r['stop_theta_deg']:.3f}°; range end {r['range_end_deg']:.3f}° "
            f"({r['range_end_reason']}); zero thickness {r['zero_thickness_end_deg']:.2f}°"
        )

    print_job(res["job"])

    ev = res["envs"]
    print("\nGymnasium (OrigamiFold-v0, frame_skip 40 = 10 ms control period)")
    for r in ev["single"]:
        print(
            f"  n = {r['n']}, analytic info {'on ' if r['analytic_info'] else 'off'}: "
            f"{r['env_steps_per_s']:.0f} env steps/s vs raw mj_step x 40 "
            f"{r['raw_steps_per_s']:.0f}/s: overhead {100 * r['overhead']:.0f}% (target <= 15%)"
        )
    for r in ev["vector"]:
        print(f"  make_vec {r['mode']:>5}, 2 envs: {r['env_steps_per_s']:.0f} env steps/s")
    vw = res["viewer"]
    print("\nViewer (origami-sim view in headless chromium): slider-to-scene latency")
    if "skipped" in vw:
        print(f"  skipped: {vw['skipped']}")
    for r in vw.get("rows", []):
        print(
            f"  {r['n'] if isinstance(r['n'], str) else 'n = ' + str(r['n'])} ({r['plates']} "
            f"plates, {'fast rendering' if r['fast_render'] else 'shadows + reflections'}): "
            f"median {r['median_ms']:.0f} ms, max {r['max_ms']:.0f} ms (target <= 100 ms for n = 3)"
        )
    print_vector(res["vector"])
    print_patterns(res["patterns"])
    print_memory(res["memory"])
    print_large(res["large"])
    print_compliant(res["compliant"])
    print_loop(res["loop"])
    print_verdict(res["verdict"])


if __name__ == "__main__":
    main()
