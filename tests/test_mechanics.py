"""Mechanics from the literature, from our kinematics: the Miura-ori's unit cell and its
in-plane Poisson's ratio (Schenk & Guest, PNAS 110, 3276 (2013): eqs. 1-2), followed along
the branch by the generic path follower on our generated crease pattern."""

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
