"""Eq. (1): branches leaving the flat state, by exhaustive and by pruned search."""

import pytest

from origami_sim import OrigamiError, lattice
from origami_sim.kinematics.branches import count_branches, count_branches_exhaustive


@pytest.mark.parametrize("n", range(1, 7))
def test_exhaustive_equals_pruned(n: int) -> None:
    a, b = count_branches_exhaustive(n), count_branches(n)
    assert a.count == b.count
    assert {tuple(t) for t in a.tents.tolist()} == {tuple(t) for t in b.tents.tolist()}


@pytest.mark.parametrize("n", range(1, 11))
def test_eq1_holds(n: int) -> None:
    b = count_branches(n)
    assert b.count == b.formula == 2 ** (n - 1)
    assert b.row_uniform
    lat = lattice(n)
    assert {tuple(t) for t in b.tents.tolist()} == {
        tuple(lat.tents(p).tolist()) for p in range(2 ** (n - 1))
    }


def test_exhaustive_cap() -> None:
    with pytest.raises(OrigamiError, match="n <= 6"):
        count_branches_exhaustive(7)
