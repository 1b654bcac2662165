"""Mechanics from the literature, from our kinematics: the Miura-ori's unit cell and its
in-plane Poisson's ratio (Schenk & Guest, PNAS 110, 3276 (2013): eqs. 1-2), followed along
the branch by the generic path follower on our generated crease pattern."""

import functools
import math

import numpy as np
import pytest

from origami_sim.kinematics import compliant as bh
from origami_sim.kinematics import rigid
from origami_sim.kinematics.folding import SheetMechanism
from origami_sim.patterns.generators import miura


def _cell(mech: SheetMechanism, cols: int, k: int) -> tuple[float, float]:
    """Half the unit cell's in-plane periods (L along the straight creases, S across them)
    at path point k, from vertices two cells apart in the sheet's interior."""
    X = rigid.positions(mech.rigid, mech.path.fold[k])

    def vid(i: int, j: int) -> int:
        return j * (cols + 1) + i

    L = float(np.linalg.norm(X[vid(3, 2)] - X[vid(1, 2)])) / 2
    S = float(np.linalg.norm(X[vid(2, 3)] - X[vid(2, 1)])) / 2
    return L, S


@pytest.mark.parametrize(("angle", "a", "b"), [(60.0, 1.0, 1.0), (45.0, 1.0, 0.7)])
def test_miura_cell_and_in_plane_poisson_ratio(angle: float, a: float, b: float) -> None:
    cols = 4
    mech = SheetMechanism.build(miura(cols, 4, angle, a, b))
    al = math.radians(angle)
    cells = [_cell(mech, cols, k) for k in range(len(mech.path.t))]
    L, S = np.array(cells).T
    # θ (facets against the plane) from L = a √(1 - sin²θ sin²α); then S must follow eq. 1.
    theta = np.arcsin(np.sqrt(np.clip(1 - (L / a) ** 2, 0, None)) / math.sin(al))
    tan2 = math.tan(al) ** 2
    S_sg = b * np.cos(theta) * math.tan(al) / np.sqrt(1 + np.cos(theta) ** 2 * tan2)
    assert np.abs(S - S_sg).max() < 1e-9
    assert theta[-1] > 1.2  # the path folds far (to the crease limit)
    # ν_LS = -(dL/L)/(dS/S) = -tan²α cos²θ (eq. 2): negative, the Miura-ori is auxetic.
    # Central differences along the followed path against the closed form at its midpoints.
    lnL, lnS = np.log(L), np.log(S)
    k = np.arange(2, len(L) - 1)
    k = k[theta[k] < 1.25]  # where the path's spacing resolves the derivative
    nu = -(lnL[k + 1] - lnL[k - 1]) / (lnS[k + 1] - lnS[k - 1])
    nu_sg = -tan2 * np.cos(theta[k]) ** 2
    assert len(k) > 10 and np.all(nu < 0)
    assert np.abs(nu / nu_sg - 1).max() < 0.01


def _stable(m: bh.BarHinge, X: np.ndarray, rest: np.ndarray) -> float:
    """The smallest eigenvalue of the energy's Hessian over the free coordinates [N/m]."""
    free = np.ones(m.n_dof, dtype=bool)
    free[(3 * m.held[:, None] + np.arange(3)).ravel()] = False
    H = bh.hessian(m, X, rest)[free][:, free].toarray()
    return float(np.linalg.eigvalsh(0.5 * (H + H.T))[0])


def test_the_square_twist_is_bistable() -> None:
    """The square twist is not rigidly foldable: its panels must bend to twist it flat, so
    with every crease's rest angle at the same fold percent it has two stable states (Silverberg
    et al., Nature Materials 14, 389 (2015)). The quasi-static solver finds both: folded from
    flat it stays near flat (panels stiff, creases soft: the default compliance); from the
    state a sheet of stiffer creases folds to (it snaps through, panels bending up to ~100°,
    then flat-folds with no strain) it stays folded. Both are minima (positive-definite
    Hessian), at 40 %, 70 % and 100 %; with the rest angles flat only the flat one is left."""
    from origami_sim.kinematics.compliant_analysis import reached
    from origami_sim.patterns.generators import square_twist

    sheet = square_twist(30.0, 3.0)
    stiff_creases = bh.bar_and_hinge(sheet, bh.Compliance(crease_factor=0.1))
    snap = bh.fold_static(stiff_creases, np.linspace(0.05, 1.0, 20))
    assert np.degrees(snap.facet_fold.max()) > 60 and np.degrees(snap.facet_fold[-1]) < 1e-3
    folded = snap.X[-1]
    model = bh.bar_and_hinge(sheet)
    path = bh.fold_static(model, np.linspace(0.05, 1.0, 20))
    for p in (0.4, 0.7, 1.0):
        rest = model.rest(p)
        k = int(np.argmin(np.abs(path.percent - p)))
        near, _, _ = bh.solve(model, rest, path.X[k])
        far, _, _ = bh.solve(model, rest, folded)
        r_near = float(reached(model, bh.hinge_angles(near, model.hinges)[model.creases]))
        r_far = float(reached(model, bh.hinge_angles(far, model.hinges)[model.creases]))
        assert r_near < 0.3 and r_far > 0.9, (p, r_near, r_far)
        assert _stable(model, near, rest) > 0 and _stable(model, far, rest) > 0, p
    flat, _, _ = bh.solve(model, model.rest(0.0), folded)
    assert abs(float(reached(model, bh.hinge_angles(flat, model.hinges)[model.creases]))) < 1e-6


@functools.cache
def _miura_states(cols: int, angle: float) -> list[tuple[float, np.ndarray, float, float]]:
    """(θ [rad], X [m] in the bar-and-hinge model's scale, ν_in measured, ν_in of Schenk &
    Guest) at three states of a cols x cols Miura-ori's followed path (its second point,
    2.4° from flat at 60°, the middle and θ ≈ 1.2 rad): ν_in = -ε_y/ε_x (x along the rows)
    by central differences along the path, and 1/ν_LS of eq. 2."""
    sheet = miura(cols, cols, angle)
    mech = SheetMechanism.build(sheet)
    P = np.asarray(sheet.vertices, dtype=float)
    scale = bh.Compliance().side / float(np.ptp(P, axis=0).max())
    al = math.radians(angle)
    L, S = np.array([_cell(mech, cols, k) for k in range(len(mech.path.t))]).T
    theta = np.arcsin(np.sqrt(np.clip(1 - L**2, 0, None)) / math.sin(al))
    last = int(np.searchsorted(theta, 1.2))
    out = []
    for k in (1, last // 2, last):
        nu = -(math.log(S[k + 1] / S[k - 1])) / math.log(L[k + 1] / L[k - 1])
        nu_sg = -1.0 / (math.tan(al) ** 2 * math.cos(theta[k]) ** 2)
        X = rigid.positions(mech.rigid, mech.path.fold[k]) * scale
        out.append((float(theta[k]), X, nu, nu_sg))
    return out


@pytest.mark.parametrize(("cols", "angle"), [(32, 60.0), (24, 45.0)])
def test_a_bent_miura_ori_is_a_saddle_with_the_opposite_poisson_ratio(
    cols: int, angle: float
) -> None:
    """Schenk & Guest (PNAS 2013) and Wei et al. (PRL 2013): bent along one direction, a
    Miura-ori sheet curves the other way across it, ν_b = -κ_across/κ_along = -ν_in, for
    panels that bend and do not stretch. Bent by a pure moment along its rows and along its
    zigzags, from 2.4° off flat to θ ≈ 1.2 rad, the bar-and-hinge model with bars 10⁶x
    stiffer (panels that do not stretch) is a saddle with ν_b within 1.5% of -ν_in from the
    kinematics in both directions (0.07-0.99% measured, the rest edge effects: 16 x 16 cells
    give 2-3%), without twist."""
    from origami_sim.kinematics.compliant_mechanics import pure_bending

    model = bh.inextensible(bh.bar_and_hinge(miura(cols, cols, angle)), 1e6)
    for theta, X, nu_in, nu_sg in _miura_states(cols, angle):
        assert abs(nu_in / nu_sg - 1) < 0.01, theta  # the kinematics against eq. 2
        along_x, along_y = pure_bending(model, X, 0), pure_bending(model, X, 1)
        for b, nu in ((along_x, nu_in), (along_y, 1.0 / nu_in)):
            assert b.poisson > 0 and nu < 0  # a saddle; the sheet is auxetic in its plane
            assert abs(b.poisson / -nu - 1) < 0.015, (theta, b, nu)
            assert abs(b.twist) < 1e-2 * abs(b.along) and b.fit_residual < 0.05


def test_the_saddle_needs_panels_that_do_not_stretch() -> None:
    """The equality is the isometric limit, and near flat the limit asks for stiffer
    membranes. 2.4° from flat, bent along its zigzags, the 32 x 32 Miura-ori's ν_b is 2.48
    against -ν_in = 2.99 with bars 10³x stiffer than a 0.5 mm sheet's (17% short, measured)
    and 2.984 at 10⁶x (0.2%); with the sheet's own membrane (0.5 mm panels on 3 mm cells)
    it is 0.011: the bend is nearly cylindrical."""
    from origami_sim.kinematics.compliant_mechanics import pure_bending

    theta, X, nu_in, _ = _miura_states(32, 60.0)[0]
    own = bh.bar_and_hinge(miura(32, 32, 60.0))
    errs = [
        abs(pure_bending(bh.inextensible(own, k), X, 1).poisson * -nu_in - 1)
        for k in (1.0, 1e3, 1e6)
    ]
    assert theta < math.radians(3)
    assert errs[0] > errs[1] > 0.1 > 0.015 > errs[2], errs


def test_the_bending_fit_does_not_hang_on_the_last_bits() -> None:
    """Which nodes carry the moment, which are fitted and which side of the mean plane each
    lies on must not hang on rounding, or the figures change from machine to machine (a
    24 x 24 Miura-ori's test failed on one by its fit's residual). A 12 x 12 Miura-ori has a
    line of nodes on the fitted middle's edge, and its nodes sit at two heights, 91 and 78 of
    them. Under 1e-15 m of noise on every node ν_b moves by the stiff solve's rounding only
    (1e-4, measured; 0.4 % when the edge's line went in or out by its last bits), and a node
    in the middle moved within its level's rounding onto the heights' median (where the split
    was once taken, giving it no side) changes nothing (the residual once went from 0.038 to
    0.118)."""
    from origami_sim.kinematics.compliant_mechanics import pure_bending, sheet_frame

    model = bh.inextensible(bh.bar_and_hinge(miura(12, 12, 45.0)), 1e6)
    _, X, _, _ = _miura_states(12, 45.0)[1]
    F = sheet_frame(model, X)
    Y = (X - X.mean(axis=0)) @ F.T
    z = Y[:, 2]
    upper = z > 0
    assert int(upper.sum()) != int((~upper).sum())  # two levels, their counts differ
    big = upper if upper.sum() > (~upper).sum() else ~upper
    mid = np.linalg.norm(Y[:, :2], axis=1)
    i = int(np.flatnonzero(big)[np.argmin(mid[big])])  # that level's node nearest the middle
    Y2 = Y.copy()
    Y2[i, 2] = np.median(z)
    assert np.median(Y2[:, 2]) == Y2[i, 2] and abs(Y2[i, 2] - z[i]) < 1e-12 * float(np.ptp(z))
    noisy = X + 1e-15 * np.random.default_rng(0).normal(size=X.shape)
    for axis in (0, 1):
        a = pure_bending(model, X, axis)
        for other in (Y2 @ F + X.mean(axis=0), noisy):
            b = pure_bending(model, other, axis)
            assert b.nodes == a.nodes
            assert b.poisson == pytest.approx(a.poisson, rel=1e-3)
            assert b.fit_residual == pytest.approx(a.fit_residual, rel=0.02)


def test_bending_refuses_what_it_cannot_measure() -> None:
    from origami_sim.errors import OrigamiError
    from origami_sim.kinematics.compliant_mechanics import linear_response, pure_bending

    model = bh.bar_and_hinge(miura(4, 4, 60.0))
    with pytest.raises(OrigamiError, match="axis must be 0"):
        pure_bending(model, model.X0, 2)
    with pytest.raises(OrigamiError, match="margin must be in"):
        pure_bending(model, model.X0, 0, margin=0.5)
    with pytest.raises(OrigamiError, match="end is flat"):
        pure_bending(model, model.X0, 0)  # a flat sheet: no corrugation to carry a moment
    push = np.zeros_like(model.X0)
    push[0, 2] = 1.0
    with pytest.raises(OrigamiError, match="not self-equilibrated"):
        linear_response(model, model.X0, push)
