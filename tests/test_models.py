"""The committed models/: up to date, loadable, and stable under noisy control."""

import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))
import generate_models  # noqa: E402


@pytest.mark.parametrize("name,n", list(generate_models.MODELS.items()))
def test_committed_model_is_current(name: str, n: int) -> None:
    assert (ROOT / "models" / name).read_text() == generate_models.generate(n), (
        f"models/{name} is stale: run python scripts/generate_models.py"
    )


@pytest.mark.parametrize("name", list(generate_models.MODELS))
def test_loads_and_steps_under_noisy_control(name: str) -> None:
    """As menagerie does: one second from home with noisy targets, no MuJoCo warning."""
    model = mujoco.MjModel.from_xml_path(str(ROOT / "models" / name))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    rng = np.random.default_rng(0)
    lo, hi = model.actuator_ctrlrange[:, 0], model.actuator_ctrlrange[:, 1]
    home = data.ctrl.copy()
    steps = round(1.0 / model.opt.timestep)
    for i in range(steps):
        if i % 40 == 0:
            data.ctrl[:] = np.clip(home + rng.normal(0, 0.02, model.nu), lo, hi)
        mujoco.mj_step(model, data)
    assert np.isfinite(data.qpos).all()
    for w in range(len(data.warning)):
        assert data.warning[w].number == 0, mujoco.mjtWarning(w).name
