"""Nine-plate closed forms, the paper's printed formulas and its Table 2 transform chain."""

import math

import numpy as np
import pytest

from origami_sim import lattice
from origami_sim.angles import max_angle_dist
from origami_sim.kinematics.lattice import nine_plate as npl
from origami_sim.kinematics.lattice.forward import forward
from origami_sim.kinematics.lattice.interference import folding_range

CP = lattice(3).crease_pattern
IDX = [CP.crease_index(c) for c in npl.THETA_CREASES]
#: H meets F where 3 cos(π/3 + θ/2) = cos(θ/2), i.e. tan(θ/2) = 1/(3√3).
THETA_HF = 2 * math.atan(1 / (3 * math.sqrt(3)))
# Flat is a square-root branch point (fold ~ √(π/3 - θ)): an input rounding δ there shows as
# √δ ~ 1e-8 in the angles, so the 1e-12 comparisons stop 1e-6 rad short of it.
GRID = np.linspace(THETA_HF, math.pi / 3 - 1e-6, 4001)


@pytest.mark.parametrize("pattern", range(4))
def test_closed_form_equals_forward(pattern: int) -> None:
    st = forward(3, pattern, GRID)
    cf = npl.closed_form(pattern, GRID)
    assert st.exists.all()
    assert max_angle_dist(st.fold[:, IDX], cf.fold) < 1e-12
    assert max_angle_dist(st.dihedral[:, IDX], cf.interior) < 1e-12


@pytest.mark.parametrize("pattern", range(4))
def test_symmetry_relations(pattern: int) -> None:
    st = forward(3, pattern, GRID)
    t = st.dihedral[:, IDX]  # θ1..θ9
    for a, b in [(0, 2), (0, 3), (0, 5), (1, 4), (6, 7)]:
        assert np.abs(t[:, a] - t[:, b]).max() < 1e-12, (a, b)


def test_flat_values() -> None:
    cf = npl.closed_form(0, math.pi / 3)
    assert np.allclose(cf.interior, math.pi, atol=1e-7)


def test_h_meets_f_where_theta9_vanishes() -> None:
    cf = npl.closed_form(0, [THETA_HF])
    assert abs(cf.interior[0, 8]) < 1e-12
    r = folding_range(3, 0)
    assert r.interference_kind == "vertices" and r.detail == "H meets F"
    assert r.interference == pytest.approx(THETA_HF, abs=1e-8)


def test_eq13() -> None:
    th = np.linspace(0, math.pi / 3, 601)
    derived = npl.closed_form(0, th).interior[:, 1]
    assert np.abs(npl.eq13_as_read(th) - derived).max() < 1e-12
    printed = npl.eq13_as_printed(th)
    # As printed it is undefined where 2 arcsin(θ/2) > 1, i.e. θ > 2 sin(1/2) ≈ 0.959 rad.
    assert np.isnan(printed[th > 2 * math.sin(0.5) + 1e-9]).all()
    assert np.isfinite(printed[th < 2 * math.sin(0.5) - 1e-9]).all()


def test_eq15_is_wrong_away_from_flat() -> None:
    """Eq. (15) equals the derived θ9 only at the flat state (it freezes cos(θ/2) at √3/2)."""
    th = np.linspace(THETA_HF, math.pi / 3, 601)
    derived = npl.closed_form(0, th).interior[:, 8]
    diff = np.abs(npl.eq15_as_printed(th) - derived)
    assert diff[-1] < 1e-7
    assert math.degrees(diff.max()) > 10.0
    # Its zero (where it puts H on F) is at 2·arccos(1/(2√3)) - 2π/3, not at THETA_HF.
    zero = 2 * math.acos(1 / (2 * math.sqrt(3))) - 2 * math.pi / 3
    assert abs(npl.eq15_as_printed(zero)) < 1e-12
    assert math.degrees(zero - THETA_HF) > 4.0


def test_table2_reconstructed() -> None:
    chain = npl.build_chain()
    assert chain.residual < 1e-12  # the form R(X,α)·Trans(b)·R(Z,θ)·Trans(c) fits every pair
    for key, (a, b, c) in npl.TABLE2_PRINTED.items():
        ra, rb, rc = chain.table[key]
        assert ra == pytest.approx(a, abs=1e-12)
        assert rb == pytest.approx(b, abs=0.005)  # printed to two decimals
        assert rc == pytest.approx(c, abs=0.005)


@pytest.mark.parametrize("pattern", range(4))
def test_chain_reproduces_forward(pattern: int) -> None:
    chain = npl.build_chain()
    cf = npl.closed_form(pattern, GRID)
    q = npl.joint_angles_from_theta(chain, pattern, cf.interior)
    X, plates = npl.chain_positions(chain, q)
    st = forward(3, pattern, GRID)
    assert np.abs(X - st.positions).max() < 1e-12
    # G reached through JFG (θ7) and through JHG (θ8) is the same point: θ9 closes the loop.
    g = lattice(3).vertex_names.index("G")
    g7 = plates[7][:, chain.plate_vertices[7].index(g)]
    g8 = plates[8][:, chain.plate_vertices[8].index(g)]
    assert np.abs(g7 - g8).max() < 1e-12
