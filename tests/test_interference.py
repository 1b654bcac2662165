"""Triangle intersection and folding ranges."""

import math

import numpy as np
import pytest

from origami_sim.analysis import mirror, ranges
from origami_sim.kinematics.forward import forward
from origami_sim.kinematics.interference import folding_range, triangles_intersect

T = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], dtype=float)


@pytest.mark.parametrize(
    "shift,hit",
    [
        ([0, 0, 0.5], False),  # parallel, above
        ([0.2, 0.2, 0], True),  # coplanar overlap
        ([2, 0, 0], False),  # coplanar apart
        ([1, 0, 0], True),  # coplanar, touching at a vertex
    ],
)
def test_translated(shift: list[float], hit: bool) -> None:
    assert bool(triangles_intersect(T, T + np.array(shift))) is hit


def test_piercing_and_near_miss() -> None:
    pierce = np.array([[0.2, 0.2, -1], [0.3, 0.2, 1], [0.2, 0.3, 1]], dtype=float)
    assert triangles_intersect(T, pierce)
    miss = pierce + np.array([1.0, 1.0, 0.0])
    assert not triangles_intersect(T, miss)


def test_four_plate_folds_all_the_way() -> None:
    """No lock, no interference until θ = 0, where the gap closes and F lands on D."""
    for p in (0, 1):
        r = folding_range(2, p)
        assert r.lock is None
        assert r.interference == 0.0 and r.detail in ("F meets D", "D meets F")


def test_lock_n4() -> None:
    r = folding_range(4, 0)
    assert r.lock is not None
    assert forward(4, 0, r.lock + 1e-8).exists[0]
    assert not forward(4, 0, r.lock - 1e-8).exists[0]


def test_no_interference_above_the_reported_angle() -> None:
    """Scan finely above the reported interference: nothing touches there."""
    from origami_sim.kinematics.interference import _plate_hits

    r = folding_range(5, 1)
    assert r.interference is not None and r.interference_kind == "plates"
    th = np.linspace(r.interference + 1e-6, math.pi / 3, 400)
    assert not _plate_hits(5, forward(5, 1, th).positions).any()
    assert _plate_hits(5, forward(5, 1, r.interference - 1e-6).positions).any()


def test_mirror_patterns_share_a_range() -> None:
    got = {r.pattern: r for r in ranges(4)}
    for p in range(8):
        q = mirror(4, p)
        direct = folding_range(4, p)
        assert got[p].lock == got[q].lock
        assert direct.interference == pytest.approx(got[p].interference, abs=1e-8)
