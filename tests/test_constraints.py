"""Constraint equations, analytic Jacobian and mobility."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from origami_sim import lattice
from origami_sim.kinematics.lattice.analysis import dof_table, paper_jacobian
from origami_sim.kinematics.lattice.branches import lattice_mechanism
from origami_sim.kinematics.lattice.constraints import (
    constraint_system,
    mobility,
    numerical_jacobian,
)
from origami_sim.kinematics.lattice.forward import forward
from origami_sim.kinematics.lattice.nine_plate import paper_mechanism


@given(
    n=st.integers(1, 5),
    drive=st.sampled_from(["symmetric", "free"]),
    seed=st.integers(0, 2**31 - 1),
)
def test_jacobian_matches_finite_differences(n: int, drive: str, seed: int) -> None:
    """At seeded random (not necessarily feasible) points, as mink does for its Jacobians."""
    lat = lattice(n)
    system = constraint_system(lattice_mechanism(lat.n, 0, drive))  # type: ignore[arg-type]
    rng = np.random.default_rng(seed)
    x = lat.flat.ravel() + 0.2 * rng.standard_normal(system.n_vars)
    J = system.jacobian(x)
    assert np.abs(J - numerical_jacobian(system, x)).max() < 1e-7


def test_residual_vanishes_on_the_closed_form() -> None:
    for n in (2, 3, 5):
        lat = lattice(n)
        system = constraint_system(lattice_mechanism(lat.n, 1))
        X = forward(n, 1, 0.95).positions[0]
        assert np.abs(system.residual(X.ravel())).max() < 1e-12


def test_paper_jacobian() -> None:
    system = constraint_system(paper_mechanism())
    assert (system.n_equations, system.n_vars) == (29, 30)
    assert system.labels.count("y_A - y_D") == 1
    res = paper_jacobian()
    assert res["shape"] == [29, 30]
    assert res["null_dim_folded"] == 1
    assert res["null_dim_flat"] == 3  # z of H, F, G; the drive itself is second order there


def test_paper_conditions_agree_with_symmetric_drive() -> None:
    """Eq. (4)'s y_A = y_D and the drive coupling (equal gaps) give the same folded null space."""
    X = forward(3, 2, math.radians(35)).positions[0].ravel()
    a = mobility(constraint_system(paper_mechanism()).jacobian(X))
    b = mobility(constraint_system(lattice_mechanism(3, 2)).jacobian(X))
    assert a.null_dim == b.null_dim == 1


@pytest.mark.parametrize("n", range(1, 8))
def test_dof_table(n: int) -> None:
    rows = {(d.drive, d.state): d for d in dof_table(n)}
    assert rows[("symmetric", "folded")].null_dim == min(1, n - 1)
    assert rows[("free", "folded")].null_dim == n - 1
    # Flat: first order, only the rhombus tops can move (out of plane); the drives cannot.
    flat = n * (n - 1) // 2
    assert rows[("symmetric", "flat")].null_dim == flat
    assert rows[("free", "flat")].null_dim == flat
    for d in rows.values():
        assert d.smallest_nonzero > 1e-6  # the rank is clear of the tolerance
