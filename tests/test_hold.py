"""Every generated model, held at its home control under gravity, stays on its branch.

The home keyframe's control holds its own pose against gravity (mjcf.holding_torque): with a
plain position target at the home angle the servo sagged and near the flat state the sheet
could fall onto the mirror branch (the four-plate model did within 3 s). Ten seconds held,
every pattern of n = 2 and 3, every other of n = 4 (4 of 8) and every third of n = 5 (6 of
16): the suite's time (every pattern held in earlier runs), batched through mujoco.rollout on
two threads.
"""

import math

import mujoco
import numpy as np
import pytest
from mujoco import rollout

from origami_sim import pattern_count
from origami_sim.angles import angle_dist
from origami_sim.model.description import from_lattice
from origami_sim.model.mjcf import compile_model

HOLD_S = 10.0
TOL = math.radians(0.5)  # every hinge within this of its home value
STATE = mujoco.mjtState.mjSTATE_FULLPHYSICS


@pytest.mark.slow
@pytest.mark.parametrize("n", [2, 3, 4, 5])
def test_held_at_home_for_ten_seconds_under_gravity(n: int) -> None:
    patterns = range(0, pattern_count(n), {4: 2, 5: 3}.get(n, 1))
    models = [compile_model(from_lattice(n, p))[1] for p in patterns]
    assert all(m.opt.gravity[2] < 0 for m in models)
    x0 = []
    for m in models:
        d = mujoco.MjData(m)
        mujoco.mj_resetDataKeyframe(m, d, m.key("home").id)
        s = np.empty(mujoco.mj_stateSize(m, STATE))
        mujoco.mj_getState(m, d, s, STATE)
        x0.append(s)
    x = np.array(x0)
    ctrl = np.array([m.key_ctrl[0] for m in models])
    steps = round(HOLD_S / models[0].opt.timestep)
    chunk = 2000
    nq = models[0].nq
    datas = [mujoco.MjData(models[0]) for _ in range(2)]
    worst = np.zeros(len(models))
    with rollout.Rollout(nthread=2) as r:
        for _ in range(steps // chunk):
            st, _ = r.rollout(models, datas, x, np.repeat(ctrl[:, None, :], chunk, 1), nstep=chunk)
            assert np.isfinite(st).all()
            q = st[:, :, 1 : 1 + nq]  # state = time, qpos, ...
            worst = np.maximum(
                worst, angle_dist(q, np.array(x0)[:, None, 1 : 1 + nq]).max(axis=(1, 2))
            )
            x = st[:, -1, :]
    bad = {p: math.degrees(w) for p, w in zip(patterns, worst, strict=True) if w > TOL}
    assert not bad, f"n = {n}: patterns drifted off home by [deg] {bad}"


def test_holding_ctrl_is_what_holds_it() -> None:
    """Without the gravity offset (control = the home angle itself) the same model sags: the
    offset is doing the work, not the damping."""
    _, m, _ = compile_model(from_lattice(3, 0))
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    q0 = d.qpos.copy()
    qadr = m.jnt_qposadr[m.actuator_trnid[:, 0]]
    assert abs(d.ctrl[0] - q0[qadr[0]]) > 1e-4  # an offset is there
    d.ctrl[:] = q0[qadr]
    mujoco.mj_step(m, d, nstep=round(2.0 / m.opt.timestep))
    assert np.abs(d.qpos - q0).max() > math.radians(0.5)
