"""MuJoCo folding cross-checked against the closed-form kinematics (the CI floors)."""

import json
import math

import numpy as np
import pytest

from origami_sim import lattice, pattern_count
from origami_sim.cli import main
from origami_sim.kinematics.interference import folding_range
from origami_sim.mjcf import Physical
from origami_sim.sim import simulate

FLOOR = math.radians(0.1)  # CI floor; the target is 0.01° (see the benchmark)
LOOP_FLOOR = 1e-4  # plate sides

CASES = [(n, p) for n in (2, 3, 4, 5) for p in range(pattern_count(n))]


@pytest.mark.parametrize("n,pattern", CASES)
def test_every_pattern_folds_on_its_branch(n: int, pattern: int) -> None:
    r = simulate(n, pattern)
    assert r.stop_reason in ("contact", "target"), r.stop_detail
    assert r.max_fold_angle_error <= FLOOR
    assert r.max_loop_gap <= LOOP_FLOOR
    # It folded far: to the contact (or the end of the range for n = 2).
    rng = folding_range(n, pattern)
    assert r.theta_end < math.radians(60) - 0.5 * (math.radians(60) - rng.end)
    # It starts on the pattern's branch (its M/V signs); the error bound keeps it there.
    assert np.array_equal(np.sign(r.measured.fold[0]), lattice(n).mv_assignment(pattern))


@pytest.mark.parametrize("pattern", range(4))
def test_contact_comes_before_the_geometric_interference(pattern: int) -> None:
    """Plates 2 mm thick touch a little before their zero-thickness mid-planes would."""
    r = simulate(3, pattern)
    rng = folding_range(3, pattern)
    assert r.stop_reason == "contact" and r.contact_theta is not None
    assert rng.interference is not None
    assert 0 < r.contact_theta - rng.interference < math.radians(3)
    thin = simulate(3, pattern, phys=Physical(thickness=0.0005))
    assert thin.contact_theta is not None
    assert rng.interference < thin.contact_theta < r.contact_theta


def test_free_drive_with_unequal_gaps() -> None:
    target = np.radians([45.0, 50.0, 40.0])
    r = simulate(4, 1, "free", gaps_end=target)
    assert r.stop_reason == "target", r.stop_detail
    assert np.abs(r.measured.gaps[-1] - target).max() < math.radians(1)
    assert np.ptp(r.measured.gaps[-1]) > math.radians(5)
    assert r.max_fold_angle_error <= FLOOR and r.max_loop_gap <= LOOP_FLOOR


def test_lock_is_detected_not_pushed_through() -> None:
    lock = folding_range(6, 0).lock  # ~44.2°
    assert lock is not None
    r = simulate(6, 0, theta_end=math.radians(30))
    assert r.stop_reason == "lock", r.stop_detail
    assert abs(r.theta_end - lock) < math.radians(0.5)
    # At the lock itself fold angles go as √(θ - lock): the error at the measured drive is ill
    # conditioned there (0.5° within 0.01° of it); 0.2° above the lock the floor holds.
    theta = r.measured.gaps.mean(axis=1)
    away = theta > lock + math.radians(0.2)
    assert away.sum() > 20
    assert np.nanmax(np.abs(r.error[away])) <= FLOOR


def test_divergence_is_reported() -> None:
    r = simulate(3, 0, phys=Physical(timestep=0.05))
    assert r.stop_reason == "diverged"


def test_simulate_cli_json(capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["simulate", "--plates", "9", "--pattern", "1", "--json", "--no-video"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0
    for key in (
        "n",
        "pattern",
        "drive",
        "theta_start_deg",
        "theta_end_deg",
        "stop_reason",
        "contact_theta_deg",
        "max_fold_angle_error_deg",
        "max_loop_gap",
        "steps",
        "wall_s",
    ):
        assert key in out
    assert out["n"] == 3 and out["stop_reason"] == "contact" and out["cross_check_passed"]


@pytest.mark.parametrize(
    "args,needle",
    [
        (["--plates", "9", "--thickness", "0"], "thickness"),
        (["--plates", "9", "--density", "-1"], "density"),
        (["--plates", "9", "--side", "0"], "side"),
        (["--plates", "9", "--timestep", "0"], "timestep"),
        (["--plates", "9", "--pattern", "9"], "0..3"),
        (["--plates", "441"], "400"),
        (["--plates", "1"], "plates must be >= 4"),
        (["--plates", "9", "--theta-end", "70"], "[0, 60]"),
    ],
)
def test_simulate_bad_input(
    capsys: pytest.CaptureFixture[str], args: list[str], needle: str
) -> None:
    code = main(["simulate", *args])
    err = capsys.readouterr().err
    assert code == 2 and needle in err and err.count("\n") == 1
