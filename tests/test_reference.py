"""The compliant job's reference on a second core (origami_sim/app/reference.py): the same
states as the solver in the job's own process, up to where MuJoCo got, and no solver left
running after."""

from __future__ import annotations

import numpy as np
import pytest

from origami_sim import OrigamiError
from origami_sim.app.reference import Reference
from origami_sim.kinematics import compliant as bh
from origami_sim.patterns.generators import miura


def test_the_second_cores_states_are_the_solvers_own() -> None:
    m = bh.bar_and_hinge(miura(2, 2), bh.Compliance.origami_simulator())
    percents = [0.1, 0.2, 0.3, 0.4]
    here = bh.fold_static(m, percents[:2])
    ref = Reference(m, percents, background=True)
    got = ref.path(2)
    assert got.percent.tolist() == [0.1, 0.2]
    assert np.abs(got.X - here.X).max() < 1e-12
    assert np.abs(got.fold - here.fold).max() < 1e-12
    assert ref._proc is None  # stopped: it was solving 0.3 and 0.4, which nobody needs
    inline = Reference(m, percents, background=False).path(2)
    assert np.abs(inline.X - here.X).max() < 1e-12


def test_a_solver_process_that_dies_is_an_error_not_a_hang() -> None:
    m = bh.bar_and_hinge(miura(2, 2), bh.Compliance.origami_simulator())
    ref = Reference(m, list(np.linspace(0.05, 1.0, 20)), background=True)
    ref._proc.kill()
    ref._proc.join()
    with pytest.raises(OrigamiError, match="process ended"):
        ref.path(20)
