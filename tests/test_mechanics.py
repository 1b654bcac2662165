"""Mechanics from the literature, from our kinematics: the Miura-ori's unit cell and its
in-plane Poisson's ratio (Schenk & Guest, PNAS 110, 3276 (2013): eqs. 1-2), followed along
the branch by the generic path follower on our generated crease pattern."""

import math

import numpy as np
import pytest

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
