"""Closed-form forward kinematics: rigidity, symmetry, existence, sign convention."""

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from origami_sim import lattice, pattern_count
from origami_sim.kinematics.geometry import edge_lengths, fold_angles
from origami_sim.kinematics.lattice.forward import forward
from origami_sim.patterns.triangulated import CreasePattern
from origami_sim.patterns.trilattice import THETA_FLAT


@given(
    n=st.integers(1, 12),
    data=st.data(),
    theta=st.floats(0.01, THETA_FLAT),
)
def test_rigidity(n: int, data: st.DataObject, theta: float) -> None:
    p = data.draw(st.integers(0, pattern_count(n) - 1))
    s = forward(n, p, theta)
    if not s.exists[0]:
        assert np.isnan(s.positions).all()
        return
    cp = lattice(n).crease_pattern
    L0 = edge_lengths(cp, cp.vertices)
    assert np.abs(edge_lengths(cp, s.positions) - L0).max() < 1e-12
    # The bottom plates stay in z = 0.
    bottom = lattice(n).plates[:n].ravel()
    assert np.abs(s.positions[0, bottom, 2]).max() == 0.0


@given(n=st.integers(2, 8), data=st.data())
def test_free_drive_rigidity(n: int, data: st.DataObject) -> None:
    gaps = np.array(
        data.draw(st.lists(st.floats(0.85, THETA_FLAT), min_size=n - 1, max_size=n - 1))
    )
    p = data.draw(st.integers(0, pattern_count(n) - 1))
    s = forward(n, p, gaps, "free")
    if not s.exists[0]:
        # No state there (a lock): said so, with no numbers that could be mistaken for one.
        assert np.isnan(s.positions[0]).all() and np.isnan(s.fold[0]).all()
        assert s.margin[0] < 0
    assume(s.exists[0])  # hypothesis draws again; too many misses fail its health check
    cp = lattice(n).crease_pattern
    L0 = edge_lengths(cp, cp.vertices)
    assert np.abs(edge_lengths(cp, s.positions) - L0).max() < 1e-12


def test_vectorised_equals_one_by_one() -> None:
    th = np.linspace(0.5, THETA_FLAT, 7)
    many = forward(5, 9, th)
    for i, t in enumerate(th):
        one = forward(5, 9, t)
        assert np.array_equal(one.positions[0], many.positions[i], equal_nan=True)


def test_flat_state() -> None:
    for n in range(1, 7):
        s = forward(n, 0, THETA_FLAT)
        assert s.exists[0]
        assert np.allclose(s.positions[0], lattice(n).flat, atol=1e-7)


@pytest.mark.parametrize("n", [3, 4, 5, 6])
def test_symmetric_drive_keeps_mirror_symmetry(n: int) -> None:
    """x -> -x maps the symmetric-drive state onto itself (the patterns are row-uniform)."""
    lat = lattice(n)
    mirror = [lat.node(r, n - r - k) for r, k in lat.nodes]
    s = forward(n, 1, np.linspace(0.9, 1.0, 5))
    X = s.positions
    Xm = X[:, mirror] * np.array([-1.0, 1.0, 1.0])
    ok = s.exists
    assert ok.any()
    assert np.abs(X[ok] - Xm[ok]).max() < 1e-12


def test_lock_is_flagged() -> None:
    """n = 4, pattern 0 locks near 12.44°: below it the branch does not exist."""
    s = forward(4, 0, np.radians([20.0, 12.5, 12.3, 5.0]))
    assert s.exists.tolist() == [True, True, False, False]
    assert np.isnan(s.positions[2:]).all() and np.isnan(s.fold[2:]).all()


def test_out_of_range_drive_is_flagged() -> None:
    s = forward(3, 0, [-0.1, THETA_FLAT + 0.01])
    assert not s.exists.any()


def test_fold_sign_convention() -> None:
    """A valley (both plates rising towards +z) is positive, a mountain negative."""
    v = np.array([[0, 0, 0], [1, 0, 0], [0.5, 1, 0], [0.5, -1, 0]], dtype=float)
    cp = CreasePattern(v, np.array([[0, 1, 2], [1, 0, 3]]), ("a", "b", "c", "d"), ("P", "Q"))
    a = math.radians(30)
    up = v.copy()
    up[2] = [0.5, math.cos(a), math.sin(a)]
    up[3] = [0.5, -math.cos(a), math.sin(a)]
    assert fold_angles(cp, up)[0] == pytest.approx(2 * a)
    up[2, 2] = up[3, 2] = -math.sin(a)
    assert fold_angles(cp, up)[0] == pytest.approx(-2 * a)


def test_pattern_zero_mountain_diagonals() -> None:
    """Pattern 0: every long diagonal mountain; pattern with bit r = 1: row r valley."""
    lat = lattice(4)
    cp = lat.crease_pattern
    rh, diag = lat.crease_rhombus
    for p in range(8):
        f = forward(4, p, math.radians(55)).fold[0]
        for c in np.nonzero(diag)[0]:
            row = lat.rhombus_row[rh[c]]
            assert np.sign(f[c]) == (1 if (p >> row) & 1 else -1), (p, cp.crease_names[c])
