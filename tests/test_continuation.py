"""Numerical path following against the closed-form kinematics."""

import numpy as np
import pytest

from origami_sim import OrigamiError, lattice, pattern_count
from origami_sim.angles import max_angle_dist
from origami_sim.kinematics.lattice.branches import lattice_mechanism
from origami_sim.kinematics.lattice.continuation import follow
from origami_sim.kinematics.lattice.forward import forward
from origami_sim.kinematics.lattice.interference import folding_range


def _compare(n: int, p: int, path_drives: np.ndarray, fold: np.ndarray, end: float) -> float:
    keep = path_drives.min(axis=1) >= end
    st = forward(n, p, path_drives[keep], "free")
    assert st.exists.all()
    # Compared on the circle: a fold of exactly ±π may come out as either sign.
    return max_angle_dist(st.fold, fold[keep])


@pytest.mark.parametrize(
    "n,p",
    [(2, 0), (2, 1)]
    + [(3, p) for p in range(4)]
    + [(4, p) for p in range(8)]
    + [(5, 0), (5, 3), (5, 6), (6, 5)],
)
def test_path_following_matches_closed_form(n: int, p: int) -> None:
    """Over the whole physical range (down to the lock or first interference)."""
    end = folding_range(n, p).end
    path = follow(lattice_mechanism(n, p), 0.0)
    # It gets there (a lock or a vertex coincidence is a singular point: it may stop just short
    # of it, or pass a coincidence on the analytic branch).
    assert path.drives[:, 0].min() <= end + 1e-6
    assert _compare(n, p, path.drives, path.fold, end) <= 1e-9
    assert path.residual.max() < 1e-12


def test_path_following_free_drive() -> None:
    n = 4
    target = np.radians([40.0, 50.0, 45.0])
    path = follow(lattice_mechanism(n, 3, "free"), target)
    assert path.stop_reason == "target"
    assert np.abs(path.drives[-1] - target).max() < 1e-12
    gaps = path.drives
    assert np.ptp(gaps[-1]) > 0.1  # really unequal
    assert _compare(n, 3, gaps, path.fold, 0.0) <= 1e-9


def test_path_stalls_at_a_lock() -> None:
    """n = 6, pattern 0 locks at ~44.2°: the follower stops there instead of jumping."""
    lock = folding_range(6, 0).lock
    assert lock is not None
    path = follow(lattice_mechanism(6, 0), 0.0)
    assert path.stop_reason == "stalled"
    assert abs(path.drives[-1, 0] - lock) < 1e-4


def test_every_pattern_starts_on_its_branch() -> None:
    lat = lattice(5)
    for p in range(pattern_count(5)):
        path = follow(lattice_mechanism(lat.n, p), 1.0, max_points=3)
        assert np.array_equal(np.sign(path.fold[-1]), lat.mv_assignment(p))


def test_target_at_flat_is_an_error() -> None:
    with pytest.raises(OrigamiError, match="nothing to follow"):
        follow(lattice_mechanism(3, 0), np.pi / 3)


@pytest.mark.parametrize(("n", "p", "target_deg"), [(15, 2916, 54.5), (20, 441991, 56.5)])
def test_path_following_on_large_lattices(n: int, p: int, target_deg: float) -> None:
    """From the lattice's first-order state near flat (a height field fitted to the signs
    made Newton diverge here), the follower reaches a drive deep in the range of a far-folding
    pattern and stays on the closed form; the benchmark times it (n = 20: ~0.3 s)."""
    target = np.radians(target_deg)
    path = follow(lattice_mechanism(n, p), target)
    assert path.stop_reason == "target"
    assert abs(path.drives[-1, 0] - target) < 1e-12
    assert _compare(n, p, path.drives, path.fold, target) <= 1e-7
    assert path.residual.max() < 1e-12


def test_a_near_flat_large_branch_starts_despite_a_singular_jacobian() -> None:
    """n = 20 pattern 1 spans 0.23° from flat: at the start Newton steps wander by 1e-7 along
    the near-singular directions at a 1e-13 residual; the state is accepted as it is."""
    path = follow(lattice_mechanism(20, 1), np.radians(59.8))
    assert path.residual.max() < 1e-12
    assert _compare(20, 1, path.drives, path.fold, np.radians(59.8)) <= np.radians(0.01)
