"""Eq. (1): branches leaving the flat state, by exhaustive and pruned search and by proof."""

import math

import numpy as np
import pytest

from origami_sim import OrigamiError, lattice
from origami_sim.kinematics.lattice.branches import (
    count_branches,
    count_branches_exhaustive,
    first_order_margins,
    near_flat_state,
    prove_branches,
)
from origami_sim.kinematics.lattice.forward import forward, place_vertices
from origami_sim.patterns.trilattice import THETA_FLAT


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


# --- the first-order proof (every n) -------------------------------------------------------


@pytest.mark.parametrize("n", [2, 3, 5, 8, 12])
def test_first_order_margins_are_the_limit_of_finite_eps(n: int) -> None:
    """q from the first-order recursion is lim margin(ε)/ε of the full construction: the
    difference shrinks like ε (checked at two ε a decade apart), on row-uniform choices and
    on random ones up to their first failing rhombus."""
    lat = lattice(n)
    rng = np.random.default_rng(n)
    uniform = [lat.tents(int(p)) for p in rng.integers(0, 2 ** (n - 1), 4)]
    rand = rng.choice(np.array([-1, 1], np.int8), (4, lat.n_rhombi))
    tents = np.r_[np.array(uniform), rand].astype(np.int8)
    q = first_order_margins(n, tents)
    errs = []
    for eps in (1e-6, 1e-7):
        _, margin = place_vertices(lat, np.full((len(tents), n - 1), THETA_FLAT - eps), tents)
        e = 0.0
        for j in range(len(tents)):
            bad = np.flatnonzero(q[j] < 0)
            upto = bad[0] + 1 if bad.size else lat.n_rhombi
            rel = np.abs(margin[j, :upto] / eps - q[j, :upto]) / np.maximum(1, np.abs(q[j, :upto]))
            e = max(e, float(rel.max()))
        errs.append(e)
    assert errs[0] < 1e-3 and errs[1] < errs[0] / 5


@pytest.mark.parametrize("n", range(1, 15))
def test_proof_agrees_with_the_enumeration(n: int) -> None:
    """Where the ε-probe is exact (n <= 14), both routes find the same 2^(n-1) branches."""
    proof = prove_branches(n)
    assert proof.proved, proof.detail
    assert proof.count == proof.formula == 2 ** (n - 1)
    if n <= 10:
        assert count_branches(n).count == proof.count
    # Every row-uniform choice closes at first order, by the per-candidate recursion too.
    lat = lattice(n)
    q = first_order_margins(n, np.array([lat.tents(p) for p in range(2 ** (n - 1))]))
    assert (q > 0).all()


@pytest.mark.parametrize("n", [15, 16, 20])
def test_proof_at_large_n(n: int) -> None:
    """Eq. (1) beyond the probe's reach (n = 16 disagreed across ε): proved, every sign decided
    by a wide margin (|q| at least a third of the size of its terms)."""
    proof = prove_branches(n)
    assert proof.proved and proof.count == 2 ** (n - 1), proof.detail
    assert proof.min_decided > 0.1
    assert proof.checks > 2 ** (n - 1)


def test_a_mismatch_fails_above_it() -> None:
    """The proof's step (2) on one choice, by the independent per-candidate recursion and at
    finite ε: row 0 of n = 5 with one flipped rhombus leaves the rhombus above it unclosable."""
    n = 5
    lat = lattice(n)
    t = lat.tents(0).copy()
    row0 = np.flatnonzero(lat.rhombus_row == 0)
    t[row0[2]] = -t[row0[2]]
    q = first_order_margins(n, t[None])[0]
    above = [
        i
        for i, (b, lft, rgt, _) in enumerate(lat.rhombi.tolist())
        if lat.rhombus_row[i] == 1 and {lft, rgt} & {int(lat.rhombi[row0[2], 3])}
    ]
    assert above and all(q[i] < 0 for i in above)
    _, margin = place_vertices(lat, np.full((1, n - 1), THETA_FLAT - 1e-6), t[None])
    assert all(margin[0, i] < 0 for i in above)


@pytest.mark.parametrize(("n", "pattern"), [(5, 3), (20, 441991)])
def test_near_flat_state_is_the_closed_form_to_first_order(n: int, pattern: int) -> None:
    """The first-order expansion (flat + δ·X1 + √δ·H, from the tents alone) against the closed
    form at θ = π/3 - δ: the difference falls as δ^1.5 (x8 per quartering of δ)."""
    devs = []
    for d in (1e-4, 2.5e-5, 6.25e-6):
        st = forward(n, pattern, np.array([math.pi / 3 - d]))
        devs.append(float(np.abs(st.positions[0] - near_flat_state(n, pattern, d)).max()))
    assert devs[0] / devs[1] == pytest.approx(8.0, rel=0.02)
    assert devs[1] / devs[2] == pytest.approx(8.0, rel=0.02)
