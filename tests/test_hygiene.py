"""The user's tree and terminal: MuJoCo's log, scripts run with plain python3, FOLD frames off
the branch flagged, nothing written outside temporary folders."""

import logging
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest

from origami_sim import lattice
from origami_sim.kinematics.lattice.forward import forward
from origami_sim.outputs.export import fold_document

ROOT = Path(__file__).resolve().parent.parent


def test_mujoco_warnings_go_to_logging_not_to_a_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, caplog: pytest.LogCaptureFixture
) -> None:
    import origami_sim.model.health  # noqa: F401  (installs the handler)

    monkeypatch.chdir(tmp_path)
    m = mujoco.MjModel.from_xml_string(
        "<mujoco><worldbody><body><joint/><geom size='.1'/></body></worldbody></mujoco>"
    )
    d = mujoco.MjData(m)
    d.qvel[:] = 1e300  # MuJoCo warns "Nan, Inf or huge value in QVEL"
    with caplog.at_level(logging.WARNING, logger="origami_sim.mujoco"):
        mujoco.mj_step(m, d)
    assert d.warning[mujoco.mjtWarning.mjWARN_BADQVEL].number > 0
    assert any("QVEL" in r.getMessage() for r in caplog.records)
    assert list(tmp_path.iterdir()) == []  # no MUJOCO_LOG.TXT


def test_no_mujoco_log_is_tracked() -> None:
    assert (
        not (ROOT / "MUJOCO_LOG.TXT").exists()
        or "MUJOCO_LOG.TXT" in (ROOT / ".gitignore").read_text()
    )
    assert "MUJOCO_LOG.TXT" in (ROOT / ".gitignore").read_text().splitlines()


@pytest.mark.parametrize(
    "script", ["generate_models.py --check", "reproduce_paper.py --check", "simulate.py --help"]
)
def test_documented_scripts_run_with_plain_python3(script: str) -> None:
    """As the README writes them: python3 from PATH, which may lack the project's packages
    (the scripts then re-run themselves in the project's .venv)."""
    py = shutil.which("python3") or sys.executable
    env = {k: v for k, v in os.environ.items() if k != "ORIGAMI_SIM_BOOTSTRAPPED"}
    p = subprocess.run(
        [py, str(ROOT / "scripts" / script.split()[0]), *script.split()[1:]],
        capture_output=True,
        text=True,
        cwd=ROOT,
        env=env,
        timeout=600,
        check=False,
    )
    assert p.returncode == 0, p.stderr[-2000:]
    assert "ModuleNotFoundError" not in p.stderr


def test_fold_frames_off_the_branch_are_flagged() -> None:
    """A frame with no state of the branch at its drive (past a lock) or with a crease folded
    against the kinematics is listed in origami_sim:off_branch; frames on it are not."""
    lat = lattice(3)
    cp = lat.crease_pattern
    on = forward(3, 0, math.radians(40)).positions[0]
    ref = forward(3, 0, math.radians(40)).fold[0]
    flipped = ref.copy()
    flipped[0] *= -1
    doc, off = fold_document(
        cp,
        lat.mv_assignment(0),
        [on, on, on],
        reference=[ref, np.full_like(ref, np.nan), flipped],
    )
    frames = doc["file_frames"]
    assert off == 2
    assert "origami_sim:off_branch" not in frames[0]
    assert len(frames[1]["origami_sim:off_branch"]) == cp.n_creases
    assert len(frames[2]["origami_sim:off_branch"]) == 1
    # Every frame carries its own fold angles.
    assert all(len(f["edges_foldAngle"]) == len(doc["edges_vertices"]) for f in frames)
