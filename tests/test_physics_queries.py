"""The measured quantities the envs and the cross-check rely on, each against an independent
route: fold rates by finite differences of fold angles, the distance to the branch against
states known to be on or off it, the servo's inertia against the acceleration MuJoCo computes,
and the envs' divergence path."""

import math
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np
import pytest

from origami_sim.envs.fold import OrigamiFoldEnv
from origami_sim.kinematics.lattice.compare import distance_to_branch
from origami_sim.kinematics.lattice.forward import forward
from origami_sim.kinematics.lattice.reference import ClosedFormReference
from origami_sim.model.description import from_lattice
from origami_sim.model.mjcf import Physical, compile_model, constrained_inertia
from origami_sim.patterns.trilattice import lattice
from origami_sim.sim.lattice import simulate
from origami_sim.sim.plates import PlateProbe


def _moving(n: int = 3, pattern: int = 0) -> tuple[mujoco.MjModel, mujoco.MjData, PlateProbe]:
    desc = from_lattice(n, pattern)
    _, model, layout = compile_model(desc)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    data.ctrl[:] += 0.3  # pull the drive (its closing): everything moves
    mujoco.mj_step(model, data, nstep=400)
    lat = lattice(n)
    return model, data, PlateProbe(model, layout, lat.crease_pattern, lat.pivot_table, 0.1)


def _fold_rate_by_central_difference(
    model: mujoco.MjModel, data: mujoco.MjData, probe: Any, h: float = 1e-6
) -> np.ndarray:
    """(C,) d(fold)/dt of ``probe``'s measured fold angles along data.qvel, by a central
    difference of the positions ±h·qvel (data is left at its state, forward-computed)."""
    ids = probe.body_ids

    def fold() -> np.ndarray:
        mujoco.mj_kinematics(model, data)
        return np.asarray(probe.measure(data.xpos[ids], data.xmat[ids])[0])

    q0 = data.qpos.copy()
    mujoco.mj_integratePos(model, data.qpos, data.qvel, h)
    fp = fold()
    data.qpos[:] = q0
    mujoco.mj_integratePos(model, data.qpos, data.qvel, -h)
    fm = fold()
    data.qpos[:] = q0
    mujoco.mj_forward(model, data)
    return (fp - fm) / (2 * h)


def test_fold_rates_are_the_time_derivative_of_the_fold_angles() -> None:
    model, data, probe = _moving()
    ids = probe.body_ids
    mujoco.mj_forward(model, data)
    rates = probe.fold_rates(data.xpos[ids], data.xmat[ids], data.cvel[ids])
    assert np.abs(rates).max() > 0.05  # really moving
    fd = _fold_rate_by_central_difference(model, data, probe)
    assert np.abs(rates - fd).max() < 1e-5 * max(1.0, np.abs(fd).max())


def test_crease_pattern_fold_rates_are_the_time_derivative_too() -> None:
    """The crease-pattern probe's rates (one state and a batch of two) against a central
    difference of its measured fold angles, on a moving 3x3 Miura-ori."""
    from origami_sim.envs.sheet import OrigamiSheetFoldEnv
    from origami_sim.patterns.generators import miura

    env = OrigamiSheetFoldEnv(sheet=miura(3, 3), reset_noise_scale=0.0)
    env.reset(seed=0)
    for _ in range(5):
        env.step(np.full(env.action_space.shape, -1.0))
    model, data, probe = env.model, env.data, env.probe
    ids = probe.body_ids
    mujoco.mj_forward(model, data)  # poses and cvel of the current qpos, qvel
    rates = env.fold_rates()
    assert np.abs(rates).max() > 0.05
    fd = _fold_rate_by_central_difference(model, data, probe)
    assert np.abs(rates - fd).max() < 1e-5 * max(1.0, np.abs(fd).max())
    two = probe.fold_rates(
        np.stack([data.xpos[ids]] * 2),
        np.stack([data.xmat[ids]] * 2),
        np.stack([data.cvel[ids]] * 2),
    )
    assert np.array_equal(two, np.stack([rates, rates]))


def test_distance_to_branch_is_zero_on_it_and_large_off_it() -> None:
    gaps = np.radians([41.0, 43.0])
    on = forward(3, 0, gaps, "free").fold[0]
    # On the branch, even when the measured gaps are off by 0.05° (it fits the gaps).
    assert distance_to_branch(3, 0, gaps + math.radians(0.05), on) < 1e-9
    # The mirror pattern at the same gaps is far from every state of pattern 0.
    mirror = forward(3, 3, gaps, "free").fold[0]
    assert distance_to_branch(3, 0, gaps, mirror) > math.radians(30)
    # A perturbation of one crease by 1° is seen as ~1° away (not fitted away).
    bent = on.copy()
    bent[4] += math.radians(1.0)
    d = distance_to_branch(3, 0, gaps, bent)
    assert math.radians(0.3) < d <= math.radians(1.0) + 1e-9
    # Past the lock there is no state: infinite.
    assert distance_to_branch(6, 0, np.full(5, math.radians(30)), np.zeros(15)) == math.inf


def test_max_branch_distance_of_a_run_is_small() -> None:
    """Every sample of a nine-plate fold lies within 0.01° of the closed form's branch, and
    no farther than its error at the drive it reached."""
    r = simulate(3, 0, theta_end=math.radians(45))
    ref = ClosedFormReference(from_lattice(3, 0).mechanism.rigid)
    dist = max(ref.distance(f) for f in r.fold[:: max(1, len(r.fold) // 40)])
    assert 0 <= dist < math.radians(0.01)
    assert dist <= r.max_fold_angle_error + 1e-12


def test_constrained_inertia_predicts_the_drive_acceleration() -> None:
    """A torque τ on the drive joint, loops and couplings held, accelerates it by τ / I; the
    inertia MuJoCo's constraint solver implies (qacc with and without the torque, at rest, no
    gravity) must match constrained_inertia."""
    desc = from_lattice(3, 0)
    _, model, _ = compile_model(desc, Physical(gravity=False))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    model.actuator_gainprm[:, 0] = 0.0  # no servo force: apply the torque directly
    model.actuator_biasprm[:, :3] = 0.0
    jn = model.joint(int(model.actuator_trnid[0, 0])).name
    dof = int(model.joint(jn).dofadr[0])
    inertia = constrained_inertia(model, data.qpos.copy(), [jn])[0]
    data.qvel[:] = 0
    mujoco.mj_forward(model, data)
    a0 = float(data.qacc[dof])
    tau = 1e-4
    data.qfrc_applied[dof] = tau
    mujoco.mj_forward(model, data)
    a1 = float(data.qacc[dof])
    # Soft constraints let a little more through than hard ones: a few percent.
    assert (a1 - a0) == pytest.approx(tau / inertia, rel=0.05)
    # And it is far above the joint's own inertia (the whole sheet moves with the drive).
    assert inertia > 5.0 / float(model.actuator(0).acc0[0])


def test_env_reports_divergence_and_ends_the_episode() -> None:
    """A blown-up state (joint velocities of 1e9) ends the episode with its failure named
    and a finite, in-bounds observation."""
    env = OrigamiFoldEnv(frame_skip=4, target=math.radians(40))
    obs, _ = env.reset(seed=0)
    env.data.qvel[:] = 1e9
    ended = False
    info: dict[str, object] = {}
    for _ in range(200):
        obs, _r, term, _trunc, info = env.step(np.array([0.0]))
        if term:
            ended = True
            break
    assert ended and info["failure"] is not None
    assert np.isfinite(obs).all() and env.observation_space.contains(obs)
    env.close()


def test_env_render_headless_out_of_the_box(tmp_path: object) -> None:
    """Without MUJOCO_GL in the environment, import origami_sim picks EGL itself; a failed GL
    start is a clean RuntimeError every time, never an abort (it used to be rc 134)."""
    import os
    import subprocess
    import sys

    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "DISPLAY")}
    code = (
        "import gymnasium as gym, origami_sim\n"
        "e = gym.make('OrigamiFold-v0', render_mode='rgb_array'); e.reset(seed=0)\n"
        "print(e.render().shape)\n"
    )
    p = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert p.returncode == 0 and "(480, 480, 3)" in p.stdout, p.stderr
    broken = (
        "import mujoco\n"  # imported first, without MUJOCO_GL: GLFW, and no display
        "import gymnasium as gym, origami_sim\n"
        "e = gym.make('OrigamiFold-v0', render_mode='rgb_array'); e.reset(seed=0)\n"
        "for _ in range(2):\n"
        "    try:\n"
        "        e.render()\n"
        "    except RuntimeError as err:\n"
        "        print('clean:', 'MUJOCO_GL=egl' in str(err))\n"
    )
    p = subprocess.run([sys.executable, "-c", broken], env=env, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert p.stdout.count("clean: True") == 2


def test_registered_env_takes_physical() -> None:
    env = gym.make("OrigamiFold-v0", physical=Physical(thickness=0.004))
    assert env.unwrapped.phys.thickness == 0.004  # type: ignore[attr-defined]
    env.close()


def test_human_render_without_a_display_says_what_to_use(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    env = gym.make("OrigamiFold-v0", render_mode="human")
    assert "human" in env.metadata["render_modes"]
    env.reset(seed=0)
    with pytest.raises(RuntimeError, match=r"rgb_array.*origami-sim view"):
        env.render()
    env.close()
