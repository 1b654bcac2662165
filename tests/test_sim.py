"""MuJoCo folding of the n² lattice, cross-checked against the closed-form kinematics (the CI
floors): the lattice's sheet through the one simulation (:func:`origami_sim.sim.lattice.simulate`
is ``simulate_sheet`` of ``mechanism_of(lattice_sheet(n, p))``), at the edges of its motion."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from origami_sim import OrigamiError, lattice, pattern_count
from origami_sim.angles import max_angle_dist
from origami_sim.app.cli import main
from origami_sim.kinematics.lattice.forward import forward
from origami_sim.kinematics.lattice.interference import folding_range
from origami_sim.kinematics.lattice.reference import ClosedFormReference
from origami_sim.kinematics.mechanism import mechanism_of
from origami_sim.model.description import from_sheet
from origami_sim.model.mjcf import Physical
from origami_sim.patterns.trilattice import THETA_FLAT, lattice_sheet
from origami_sim.sim.lattice import STOP_REASONS, fold_target, simulate
from origami_sim.sim.sheet import SheetProbe, _SheetWatch
from origami_sim.sim.stepping import SKIP_MAX, Sample

FLOOR = math.radians(0.1)  # the cross-check's tolerance (sim.CROSS_CHECK_TOL)
TARGET = math.radians(0.01)  # what every pattern of n = 2..5 reaches (README says so)
LOOP_FLOOR = 1e-4  # plate sides

CASES = [(n, p) for n in (2, 3, 4, 5) for p in range(pattern_count(n))]


@pytest.mark.parametrize("n,pattern", CASES)
def test_every_pattern_folds_on_its_branch(n: int, pattern: int) -> None:
    r = simulate(n, pattern)
    assert r.stop_reason in ("crease_limit", "target", "contact"), r.stop_detail
    assert r.max_fold_angle_error <= TARGET
    assert r.loop_gap.max() <= LOOP_FLOOR
    # It folded to the end of its physical range (plates meeting: here the crease limit).
    rng = folding_range(n, pattern)
    assert abs(r.gap[-1] - rng.end) < math.radians(0.5), (r.gap[-1], rng.end)
    # No crease passed the plates' fold limit (beyond the sampling's last step).
    assert np.abs(r.fold).max() <= r.fold_limit + math.radians(0.05)
    # It starts with the pattern's M/V signs and stays on its branch: every crease has the
    # sign of the closed form at the measured gaps (a crease may cross flat along a branch:
    # n = 5, pattern 7, creases 3.1-4.0 and 4.1-3.1 at θ ≈ 52°).
    assert (np.sign(r.fold[0]) == lattice(n).mv_assignment(pattern)).all()
    clear = np.abs(r.reference) > math.radians(0.5)
    assert (np.sign(r.fold)[clear] == np.sign(r.reference)[clear]).all()


def test_contact_is_found_where_the_plates_meet() -> None:
    """n = 10, pattern 1 is a pattern whose plates (not a crease limit) end the range: MuJoCo's
    first contact comes within 0.01° of the kinematic plate intersection, for thick and thin
    plates alike (they meet at their bevelled crease edges, which are knife edges)."""
    rng = folding_range(10, 1)
    assert rng.end_reason == "plates" and rng.interference is not None
    for t in (0.002, 0.0005):
        r = simulate(10, 1, phys=Physical(thickness=t))
        assert r.stop_reason == "contact" and r.contact_theta is not None, r.stop_detail
        assert abs(r.contact_theta - rng.interference) < math.radians(0.01)
        assert r.max_fold_angle_error <= FLOOR


def test_crease_limit_stops_the_fold_at_the_range_end() -> None:
    """2 mm plates: crease J-G meets its limit at 25.99°, long before the zero-thickness
    range end (F meets H at 21.79°), and the simulation stops there, whatever the target."""
    r = simulate(3, 0, theta_end=math.radians(10))
    rng = folding_range(3, 0)
    assert rng.end_reason == "crease limit" and rng.crease_limit_detail == "J-G"
    assert r.stop_reason == "crease_limit" and "J-G" in r.stop_detail
    assert abs(r.gap[-1] - rng.crease_limit) < math.radians(0.3)
    assert np.abs(r.fold).max() <= r.fold_limit + math.radians(0.05)
    thick = simulate(3, 0, phys=Physical(thickness=0.006))
    assert thick.stop_reason == "crease_limit" and thick.gap[-1] > r.gap[-1]


def test_target_near_flat_is_reached_or_refused() -> None:
    """The run starts at 58° (2° folded): targets in [0, 58] are reached on the branch to
    0.05° (or end where the motion ends); nearer flat is refused up front, naming the range."""
    for deg in (58.0, 57.5, 50.0):
        r = simulate(3, 0, theta_end=math.radians(deg))
        assert r.stop_reason == "target", r.stop_detail
        assert abs(r.gap[-1] - math.radians(deg)) < math.radians(0.05)
        assert (np.sign(r.fold) == lattice(3).mv_assignment(0)).all()  # no crossing
    for deg in (59.0, 59.9, 60.0):
        with pytest.raises(OrigamiError, match=r"theta_end must be in \[0, 58.00\] degrees"):
            simulate(3, 0, theta_end=math.radians(deg))


def test_a_target_is_checked_against_the_lattices_own_home() -> None:
    """n = 20 pattern 0 starts at 59.95° (a quarter of its 0.14° range from flat), not 58°: a
    target between 58° and that home is a fold (the job took 58° as every lattice's home and
    refused it), one nearer flat than the home is refused naming the home."""
    desc = from_sheet(mechanism_of(lattice_sheet(20, 0), Physical().fold_limit))
    home = THETA_FLAT * (1.0 - desc.home_t)
    assert math.radians(59.9) < home < THETA_FLAT
    t = fold_target(desc, math.radians(59.9))
    assert t is not None and desc.home_t < t < 1.0
    assert THETA_FLAT * (1.0 - t) == pytest.approx(math.radians(59.9), abs=1e-12)
    with pytest.raises(OrigamiError, match=r"--theta-end must be in \[0, 59.95\] degrees"):
        fold_target(desc, math.radians(59.97), "--theta-end")


def test_default_target_stops_above_a_lock() -> None:
    """n = 6 pattern 0 locks at 44.21°: the default run stops 0.2° above it, every sample on
    the branch with the pattern's signs (past the lock a crease crossed flat before)."""
    rng = folding_range(6, 0)
    assert rng.end_reason == "lock" and rng.lock is not None
    r = simulate(6, 0)
    assert r.stop_reason == "target", r.stop_detail
    assert rng.lock < r.gap[-1] < rng.lock + math.radians(0.3)
    assert (np.sign(r.fold) == lattice(6).mv_assignment(0)).all()
    assert r.max_fold_angle_error <= FLOOR


def _watch(n: int, pattern: int) -> _SheetWatch:
    """The one simulation's watch of the lattice's sheet (its closed form as the reference);
    samples given by hand, so no probe."""
    mech = mechanism_of(lattice_sheet(n, pattern), Physical().resolve(n * n).fold_limit)
    return _SheetWatch(mech, None, mech.at(0.05))  # type: ignore[arg-type]


def _sample(fold: np.ndarray, gaps: np.ndarray) -> Sample:
    """A sample of a pivot drive: its drive is the gaps' closings."""
    return Sample(fold, THETA_FLAT - gaps, 0.0)


def test_leaving_the_branch_is_its_own_stop_reason() -> None:
    """A state on the mirror branch at the same gaps is "left_branch"; gaps past the lock are
    "lock"; a state of the branch itself is neither."""
    gaps = np.full(2, math.radians(40.0))
    on = forward(3, 0, gaps, "free").fold[0]
    assert _watch(3, 0)._check(_sample(on, gaps))[0] is None
    mirror = forward(3, 3, gaps, "free").fold[0]
    off = _watch(3, 0)._check(_sample(mirror, gaps))[0]
    assert off is not None and off[0] == "left_branch"
    # A state whose gaps lie past pattern 0's lock (44.2°): another pattern's at 40°.
    past = np.full(5, math.radians(40.0))
    st = forward(6, 1, past, "free")
    assert st.exists[0]
    locked = _watch(6, 0)._check(_sample(st.fold[0], past))[0]
    assert locked is not None and locked[0] == "lock"
    assert set(STOP_REASONS) >= {"left_branch", "crease_limit", "self_intersection"}


def test_self_intersection_stops_the_run(monkeypatch: pytest.MonkeyPatch) -> None:
    """When plates that share a vertex are found intersecting (here: made to be, after 0.2 s)
    the run stops with that reason and names them."""
    real = SheetProbe.intersecting
    calls = {"n": 0}

    def late(self: SheetProbe, xpos: np.ndarray, xmat: np.ndarray) -> np.ndarray:
        calls["n"] += 1
        return np.array([[0, 1]]) if calls["n"] > 40 else real(self, xpos, xmat)

    monkeypatch.setattr(SheetProbe, "intersecting", late)
    r = simulate(3, 0)
    assert r.stop_reason == "self_intersection" and "share a vertex" in r.stop_detail


def test_free_drive_servo_per_pivot() -> None:
    """The free drive: a servo on each pivot, equal targets, every gap there (the free closed
    form as reference); unequal gaps are the Shape task's (tests/test_shape_env.py)."""
    r = simulate(4, 1, "free", theta_end=math.radians(45.0))
    assert r.stop_reason == "target", r.stop_detail
    gaps = ClosedFormReference(mechanism_of(lattice_sheet(4, 1)).rigid).gaps(r.fold[-1])
    assert max_angle_dist(gaps, np.full(3, math.radians(45.0))) < math.radians(0.1)
    assert r.max_fold_angle_error <= FLOOR and r.loop_gap.max() <= LOOP_FLOOR


def test_a_slow_servo_is_unsettled_not_a_lock() -> None:
    """An overdamped servo (damping ratio 12) closes in on its target too slowly to settle in
    the second after the ramp. That is "unsettled", with its speed and what to change, and
    not the mechanism's "lock" (which it was reported as: its lag shrinks, a stalled drive's
    does not). The same fold with the default servo reaches the target."""
    r = simulate(3, 0, theta_end=math.radians(50), duration=0.2, phys=Physical(servo_damping=12))
    assert r.stop_reason == "unsettled", r.stop_detail
    assert "closing in" in r.stop_detail and "--servo-damping" in r.stop_detail
    assert r.gap[-1] > math.radians(50) and r.max_fold_angle_error < math.radians(0.1)
    ok = simulate(3, 0, theta_end=math.radians(50), duration=0.2)
    assert ok.stop_reason == "target", ok.stop_detail


def test_lock_is_detected_not_pushed_through() -> None:
    lock = folding_range(6, 0).lock  # ~44.2°
    assert lock is not None
    r = simulate(6, 0, theta_end=math.radians(30))
    assert r.stop_reason == "lock", r.stop_detail
    assert abs(r.gap[-1] - lock) < math.radians(0.5)
    # At the lock itself fold angles go as √(θ - lock): the error at the measured drive is ill
    # conditioned there (0.5° within 0.01° of it); 0.2° above the lock the floor holds.
    theta = r.gap
    away = theta > lock + math.radians(0.2)
    assert away.sum() > 20
    assert np.nanmax(np.abs(r.error[away])) <= FLOOR


def test_divergence_is_reported() -> None:
    """A state blown up at the start (joint velocities of 1e9 rad/s) is "diverged". (The 10 ms
    step that blew up the lattice's own model folds the one model to its crease limit.)"""
    r = simulate(3, 0, qvel_noise=1e9)
    assert r.stop_reason == "diverged", r.stop_detail
    assert simulate(3, 0, phys=Physical(timestep=0.01)).stop_reason == "crease_limit"


@pytest.mark.parametrize(
    "kw,needle",
    [
        ({"settle": -5}, "settle must be a finite number >= 0"),
        ({"rate": 0}, "rate must be a finite number > 0"),
        ({"duration": float("nan")}, "duration must be a finite number > 0"),
        ({"sample_dt": 0.0}, "sample_dt"),
        ({"qvel_noise": -1.0}, "qvel_noise"),
        ({"phys": "thick"}, "phys must be a Physical"),
        ({"theta_end": float("inf")}, "theta_end must be in"),
    ],
)
def test_simulate_validates_its_arguments(kw: dict[str, object], needle: str) -> None:
    with pytest.raises(OrigamiError, match=needle):
        simulate(3, 0, **kw)  # type: ignore[arg-type]


def test_simulate_cli_json(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out = tmp_path / "run"
    code = main(
        ["simulate", "--plates", "9", "--pattern", "1", "--json", "--no-video", "--out", str(out)]
    )
    summary = json.loads(capsys.readouterr().out)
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
        assert key in summary
    out = summary
    assert out["n"] == 3 and out["stop_reason"] == "crease_limit" and out["cross_check_passed"]
    assert out["status"] == "passed" and out["stop_reason"] in STOP_REASONS
    assert list(tmp_path.iterdir()) == [tmp_path / "run"]


@pytest.mark.parametrize(
    "args,needle",
    [
        (["--plates", "9", "--thickness", "0"], "thickness"),
        (["--plates", "9", "--density", "-1"], "density"),
        (["--plates", "9", "--side", "0"], "side"),
        (["--plates", "9", "--timestep", "0"], "timestep"),
        (["--plates", "9", "--pattern", "9"], "0..3"),
        (["--plates", "441"], "400"),
        (["--plates", "1"], "n in 2..20: 4, 9, 16, ..., 400; 1 has no drive"),
        (["--plates", "9", "--theta-end", "70"], "[0, 60]"),
        (["--plates", "9", "--theta-end", "59"], "[0, 58.00] degrees"),
        (["--plates", "1_6"], "perfect square"),
        (["--plates", "٩"], "perfect square"),
        (["--plates", "9", "--seed=-1"], "--seed must be an integer >= 0"),
        (["--plates", "9", "--width", "641", "--height", "481"], "--width must be an even"),
        (["--plates", "9", "--width", "1", "--height", "1"], "16..1280"),
        (["--plates", "9", "--density", "1e-30"], "density must be in [1, 25000]"),
        (["--plates", "9", "--side", "1e-9", "--thickness", "1e-12"], "side must be in"),
        (["--plates", "9", "--side", "1e-4", "--thickness", "1e-6"], "side must be in"),
    ],
)
def test_simulate_bad_input(
    capsys: pytest.CaptureFixture[str],
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    args: list[str],
    needle: str,
) -> None:
    monkeypatch.chdir(tmp_path)
    code = main(["simulate", *args, "--no-video"])
    err = capsys.readouterr().err
    assert code == 2 and needle in err and err.count("\n") == 1, err
    assert list(tmp_path.iterdir()) == []  # no runs/ or anything else left behind


def test_n20_near_flat_says_why_it_cannot_be_cross_checked() -> None:
    """n = 20, pattern 0 moves only 0.14° (home 59.95°, lock 59.81°): the default target lies
    inside that motion, but under gravity the hold there is unstable (the weight out-stiffs
    the step-capped servo ~250x) and the sheet leaves its branch; the stop says both."""
    r = simulate(20, 0)
    lock = folding_range(20, 0, fold_limit=Physical().fold_limit).lock
    assert lock is not None and lock < r.gap_target < r.gap[0]
    assert r.stop_reason == "left_branch" and "left its branch" in r.stop_detail
    assert "unstable" in r.stop_detail and r.gravity_stiffness > 100


def test_cross_check_fits_the_gaps_within_their_own_uncertainty() -> None:
    """Near flat on n = 10 a 1e-6 rad gap error moves the closed form by 0.16°: the state of
    the branch at gaps g, measured with gaps g + δ (|δ| <= 1e-6), matches the closed form
    within a box of twice a loop gap of 1e-6 (the fitted shift stays inside it), and not
    within a box of 2e-7, where the error at the measured gaps stands."""
    from origami_sim.kinematics.lattice.compare import (
        GAP_UNCERTAINTY,
        error_at_gaps,
        error_within_uncertainty,
    )

    n = 10
    st = forward(n, 0, np.array([math.radians(59.5)]))
    g, fold = st.gaps[0], st.fold[0]
    meas = g + np.random.default_rng(1).uniform(-1e-6, 1e-6, g.size)
    _, centre = error_at_gaps(n, 0, meas[None], fold[None])
    assert np.abs(centre).max() > math.radians(0.1)
    _, err, shift, _ = error_within_uncertainty(n, 0, meas[None], fold[None], np.array([1e-6]), 0.0)
    assert np.abs(err).max() < math.radians(1e-6)
    assert 0 < shift[0] <= GAP_UNCERTAINTY * 1e-6
    _, err, shift, at = error_within_uncertainty(
        n, 0, meas[None], fold[None], np.array([1e-7]), 0.0
    )
    assert np.array_equal(err, centre) and shift[0] == 0
    assert at[0] == np.abs(centre).max()


def test_n9_default_fold_passes_the_cross_check_within_the_drive_uncertainty() -> None:
    """The 81-plate default fold stops at its target (0.2° above the lock) within 0.1° of the
    closed form (0.010° measured; 0.029° at the measured gaps themselves, where the lattice's
    own model was 0.3° off), refitted only within twice the loop gap of the measured gaps."""
    r = simulate(9)
    assert r.stop_reason == "target", r.stop_detail
    assert r.max_fold_angle_error < math.radians(0.1)
    at_measured = r.summary()["max_fold_angle_error_at_measured_gaps_deg"]
    assert at_measured >= math.degrees(r.max_fold_angle_error) - 1e-12
    assert r.drive_shift.max() <= 2 * r.loop_gap.max()


def test_gravity_out_stiffing_the_servo_is_named() -> None:
    """n = 10, pattern 0, under gravity: near flat the weight's torque on the drive grows
    2.2x faster than the (timestep-capped) servo resists, the hold is unstable and the drive
    stalls; the stop says why and what to change. n = 9 (0.77x) holds and folds; without
    gravity there is nothing to compare."""
    r = simulate(10)
    assert r.stop_reason in ("lock", "left_branch")
    assert r.gravity_stiffness > 1.5
    assert "unstable" in r.stop_detail and "--no-gravity" in r.stop_detail
    assert r.summary()["gravity_to_servo_stiffness"] == pytest.approx(r.gravity_stiffness)
    assert 0.3 < simulate(9).gravity_stiffness < 1.0
    free = simulate(10, phys=Physical(gravity=False), theta_end=math.radians(59.4))
    assert math.isnan(free.gravity_stiffness)
    assert free.summary()["gravity_to_servo_stiffness"] is None


def test_the_branch_check_waits_only_where_the_sample_cannot_have_left(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The watch of the lattice (a batched reference) skips the closed-form branch check while
    the distance it last found plus every fold change since stays below half the tolerance (a
    distance to a set moves no faster than the state), never more than SKIP_MAX samples in a
    row; a jump onto the mirror branch is checked, and caught, at the very sample it happens."""
    calls: list[float] = []
    real = _SheetWatch._check

    def counted(self: _SheetWatch, s: Sample) -> object:
        calls.append(1.0)
        return real(self, s)

    monkeypatch.setattr(_SheetWatch, "_check", counted)
    watch = _watch(3, 0)
    assert watch.batched
    gaps = np.radians(np.linspace(50.0, 49.0, 40))  # slow: 0.025° of drive a sample
    for g in gaps:
        st = forward(3, 0, np.full(2, g), "free")
        assert watch.off_branch(_sample(st.fold[0], st.gaps[0])) is None
    assert len(calls) < len(gaps) / 2  # most samples waited
    assert len(calls) >= len(gaps) / (SKIP_MAX + 1)  # never more than SKIP_MAX in a row
    n_before = len(calls)
    g = np.full(2, gaps[-1])
    mirror = forward(3, 3, g, "free").fold[0]
    off = watch.off_branch(_sample(mirror, g))
    assert len(calls) == n_before + 1 and off is not None and off[0] == "left_branch"
