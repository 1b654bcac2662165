"""The bar-and-hinge model and its quasi-static solver: the fold-angle convention against the
rigid kinematics, gradients and Hessian against finite differences at seeded random states,
the triangulation, and the mechanics: a rigidly foldable pattern converges to the rigid path
follower as its creases weaken against its panels (strain towards 0), a non-rigid one must
strain to fold."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import assert_energy_derivatives

from origami_sim import OrigamiError
from origami_sim.angles import max_angle_dist
from origami_sim.kinematics import compliant as bh
from origami_sim.kinematics import rigid
from origami_sim.kinematics.folding import SheetMechanism
from origami_sim.patterns.generators import hypar, miura, single_vertex, waterbomb
from origami_sim.patterns.sheet import Sheet, sheet_from_graph


def test_fold_angle_convention_is_the_rigid_kinematics() -> None:
    """On a rigidly folded Miura-ori (vertex positions from the rigid kinematics), every crease
    hinge reads the rigid fold angle, valley > 0 included; facet diagonals read 0."""
    s = miura(3, 2)
    mech = SheetMechanism.build(s)
    m = bh.bar_and_hinge(s)
    fold = mech.at(0.6 * mech.path.end_t)
    X = rigid.positions(mech.rigid, fold)
    th = bh.hinge_angles(X, m.hinges)
    assert np.abs(th[m.creases] - fold).max() < 1e-9
    assert np.abs(th[m.facet]).max() < 1e-9
    assert (np.sign(th[m.creases]) == mech.rigid.mv).all()


def test_gradients_and_hessian_match_finite_differences() -> None:
    rng = np.random.default_rng(7)
    m = bh.bar_and_hinge(waterbomb(1, 1))
    X = m.X0 + 2e-3 * rng.standard_normal(m.X0.shape)
    rest = m.rest(0.4)
    # Hinge angles: ∂θ/∂x against central differences.
    G = bh.hinge_gradients(X, m.hinges)
    h = 1e-7
    for k in rng.choice(len(m.hinges), 5, replace=False):
        for node in range(4):
            for comp in range(3):
                Xp, Xm = X.copy(), X.copy()
                i = m.hinges[k, node]
                Xp[i, comp] += h
                Xm[i, comp] -= h
                fd = (
                    bh.hinge_angles(Xp, m.hinges[k : k + 1])
                    - bh.hinge_angles(Xm, m.hinges[k : k + 1])
                ) / (2 * h)
                assert G[k, node, comp] == pytest.approx(float(fd[0]), rel=1e-5, abs=1e-4)
    # Energy gradient and Hessian.
    assert_energy_derivatives(m, X, rest, [(1, 2), (4, 0), (6, 1)], 1e-8, 1e-5, 1e-6)


def test_triangulation_follows_origami_simulator() -> None:
    """Triangles as they are, quads along the shorter diagonal, larger polygons by earcut:
    counter-clockwise, covering each face exactly."""
    s = sheet_from_graph(
        "shapes",
        np.array([[0, 0], [3, 0], [3, 1], [0, 1], [4, 0.5], [3, 2], [1.5, 2.5], [0, 2]], float),
        np.array([[0, 1], [1, 2], [2, 3], [3, 0], [1, 4], [4, 2], [2, 5], [5, 6], [6, 7], [7, 3]]),
        ["B", "M", "V", "B", "B", "B", "B", "B", "B", "B"],
        np.array([math.nan, -90, 90] + [math.nan] * 7),
    )
    tris, owner = bh.triangulate(s)
    P = s.vertices
    area = 0.5 * np.cross(P[tris[:, 1]] - P[tris[:, 0]], P[tris[:, 2]] - P[tris[:, 0]])
    assert (area > 0).all()
    for f, cyc in enumerate(s.faces):
        Q = P[list(cyc)]
        full = 0.5 * abs(float(Q[:, 0] @ np.roll(Q[:, 1], -1) - Q[:, 1] @ np.roll(Q[:, 0], -1)))
        assert area[owner == f].sum() == pytest.approx(full)
        assert (owner == f).sum() == len(cyc) - 2
    quad = next(f for f, c in enumerate(s.faces) if len(c) == 4)
    used = {
        tuple(sorted(e))
        for t in tris[owner == quad]
        for e in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0]))
    }
    # The 3 x 1 rectangle's diagonals are equal: either is the shorter; the split is one of them.
    assert {(0, 2), (1, 3)} & used


def test_a_rigidly_foldable_pattern_converges_to_the_rigid_path() -> None:
    """Miura-ori 3x3: as the creases weaken against the panels (facet/crease stiffness 4, 40,
    400), the quasi-static fold approaches the rigid path follower's state at the same driving
    crease: errors fall about tenfold each time, to under 0.1°, and the strain falls with them."""
    s = miura(3, 3)
    mech = SheetMechanism.build(s)
    errs, strains = [], []
    for cf in (1e-2, 1e-3, 1e-4):
        m = bh.bar_and_hinge(s, bh.Compliance(crease_factor=cf))
        path = bh.fold_static(m, np.linspace(0.05, 0.9, 12))
        assert (np.sign(path.fold[0]) == mech.rigid.mv).all()  # the assignment's branch
        err = 0.0
        for f in path.fold:
            ref = mech.reference(f[mech.drive.creases])
            assert ref is not None
            err = max(err, max_angle_dist(f, ref))
        errs.append(err)
        strains.append(float(path.strain_max.max()))
    assert math.degrees(errs[-1]) < 0.1
    assert errs[0] > 5 * errs[1] > 25 * errs[2]
    assert strains[0] > 5 * strains[1] > 25 * strains[2] and strains[2] < 1e-6


def test_a_non_rigid_pattern_must_strain_to_fold() -> None:
    """The hypar has no rigid motion with its assignment: weaken its creases against the
    panels as for the Miura-ori and its strain per radian of fold stays of order 1e-3 (the
    Miura-ori's falls with the crease stiffness, to 5e-8 at the weakest)."""

    def strain_per_fold(s: Sheet, cf: float) -> float:
        m = bh.bar_and_hinge(s, bh.Compliance(crease_factor=cf))
        p = bh.fold_static(m, np.linspace(0.05, 0.5, 10))
        return float(p.strain_max[-1] / np.abs(p.fold[-1]).max())

    with pytest.raises(rigid.NotRigidlyFoldable):
        SheetMechanism.build(hypar())
    hyp = [strain_per_fold(hypar(), cf) for cf in (1e-3, 1e-4)]
    mi = [strain_per_fold(miura(3, 3), cf) for cf in (1e-3, 1e-4)]
    assert min(hyp) > 5e-4
    assert mi[1] < 1e-7 and mi[0] > 5 * mi[1]
    assert hyp[1] > 1000 * mi[1]


def test_stiffness_from_the_sheet_and_from_origami_simulator() -> None:
    s = miura(2, 2)
    comp = bh.Compliance(
        thickness=1e-3, modulus=2e9, poisson=0.3, crease_width=2e-3, crease_factor=0.01, side=0.2
    )
    m = bh.bar_and_hinge(s, comp)
    D = 2e9 * 1e-9 / (12 * (1 - 0.09))
    assert comp.bending_rigidity == pytest.approx(D)
    L = np.linalg.norm(m.X0[m.hinges[:, 1]] - m.X0[m.hinges[:, 0]], axis=1)
    crease = m.creases[s.assignment[s.creases[0]] in "MV"]
    assert m.k_hinge[crease] == pytest.approx(0.01 * D * L[crease] / 2e-3)
    assert float(np.ptp(m.X0[:, :2], axis=0).max()) == pytest.approx(0.2)
    assert (m.k_hinge[m.facet] > m.k_hinge[m.creases].max()).all()
    os_m = bh.bar_and_hinge(s, bh.Compliance.origami_simulator())
    assert np.linalg.norm(os_m.X0, axis=1).max() == pytest.approx(1.0)  # bounding radius 1
    assert np.allclose(os_m.k_bar, 20.0 / os_m.L0)
    Los = np.linalg.norm(os_m.X0[os_m.hinges[:, 1]] - os_m.X0[os_m.hinges[:, 0]], axis=1)
    assert np.allclose(os_m.k_hinge, 0.7 * Los)


def test_bad_settings_and_patterns_are_one_line_errors() -> None:
    for kw, needle in (
        ({"thickness": 0.0}, "thickness must be in"),
        ({"poisson": 0.6}, "poisson must be in"),
        ({"side": math.nan}, "side must be in"),
    ):
        with pytest.raises(OrigamiError, match=needle):
            bh.Compliance(**kw)  # type: ignore[arg-type]
    with pytest.raises(OrigamiError, match="positive"):
        bh.Compliance.origami_simulator(axial=-1)
    m = bh.bar_and_hinge(single_vertex([90, 90, 90, 90], "MMMV"))
    with pytest.raises(OrigamiError, match="fold percents must increase"):
        bh.fold_static(m, [0.5, 0.2])
    cut = sheet_from_graph(
        "cut", np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float),
        np.array([[0, 1], [1, 2], [2, 3], [3, 0], [0, 2]]), ["B", "B", "B", "B", "C"],
        np.full(5, math.nan),
    )  # fmt: skip
    with pytest.raises(OrigamiError, match="does not take cuts"):
        bh.bar_and_hinge(cut)


def test_a_step_that_does_not_converge_is_halved(monkeypatch: pytest.MonkeyPatch) -> None:
    """Where Newton does not converge over a fold-percent step (the library's hypar at 0.1),
    the step is halved from the last converged state, and the first step from flat is made
    smaller: here a solver that refuses steps of more than 0.02 (below the solver's own
    largest step, MAX_PERCENT_STEP) still reaches 0.4, at the state of a path in fine steps;
    without halving it cannot."""
    m = bh.bar_and_hinge(miura(2, 2))
    fine = bh.fold_static(m, np.linspace(0.05, 0.4, 8))
    real = bh.solve
    tmax = float(np.abs(m.target).max())
    last = {"p": 0.0}

    def picky(model: bh.BarHinge, rest: np.ndarray, X: np.ndarray, tol: float = 1e-7,
              max_iter: int = 200) -> tuple[np.ndarray, int, float]:  # fmt: skip
        p = float(np.abs(rest).max()) / tmax
        stiff = model.k_bar is m.k_bar
        if stiff and p - last["p"] > 0.02 + 1e-12:
            raise OrigamiError("the quasi-static solver did not converge (test)")
        out = real(model, rest, X, tol, max_iter)
        if stiff:
            last["p"] = p
        return out

    monkeypatch.setattr(bh, "solve", picky)
    got = bh.fold_static(m, [0.4])
    assert got.percent.tolist() == [0.4]
    assert max_angle_dist(got.fold[-1], fine.fold[-1]) < 1e-6
    last["p"] = 0.0
    monkeypatch.setattr(bh, "SUBSTEP_DEPTH", 0)
    with pytest.raises(OrigamiError, match="did not converge"):
        bh.fold_static(m, [0.4])


def test_the_path_does_not_depend_on_the_percents_asked_for(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A fold asked for in quarters visits the same states as one in twentieths: the solver
    passes through the same grid of fold percents (MAX_PERCENT_STEP) from the same first
    state (FIRST_PERCENT). Solved from one asked-for percent to the next alone, a 4-ring
    hypar's quarters landed 12-22° from its twentieths (other equilibria)."""
    m = bh.bar_and_hinge(hypar(4))
    steps: list[tuple[float, float]] = []
    real = bh._reach

    def reach(model: bh.BarHinge, X: np.ndarray, p0: float, p1: float, tol: float,
              depth: int, H: object = None) -> tuple[np.ndarray, int, float]:  # fmt: skip
        steps.append((p0, p1))
        return real(model, X, p0, p1, tol, depth, H)

    monkeypatch.setattr(bh, "_reach", reach)
    quarters = bh.fold_static(m, [0.25, 0.5, 0.75, 1.0])
    assert max(b - a for a, b in steps) <= bh.MAX_PERCENT_STEP + 1e-12
    assert steps[0][0] == bh.FIRST_PERCENT
    fine = bh.fold_static(m, np.linspace(0.05, 1.0, 20))
    for k, p in enumerate(quarters.percent):
        j = int(np.argmin(np.abs(fine.percent - p)))
        assert max_angle_dist(quarters.fold[k], fine.fold[j]) < 1e-6, p
    assert np.abs(quarters.fold[-1]).max() > math.radians(15), "the hypar did not fold"


def test_only_bars_far_stiffer_than_the_creases_are_softened_for_the_first_state(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The first state's soft-bar solve is for a sheet's own membrane (bars 1e5 times the
    creases); Origami Simulator's bars (about 30 times) softened a thousandfold are softer
    than the creases and, with nothing else holding the triangles (its corner springs off),
    the sheet crumples: on a 2x2 waterbomb that solve ends with its bars 20 % stretched at
    2.5 % (or does not converge: SuperLU's ordering decides), while the model's own bars give
    the state in a few iterations, stretched 0.1 %."""
    sheet = waterbomb(2, 2)
    own = bh.bar_and_hinge(sheet)
    os_units = bh.bar_and_hinge(sheet, bh.Compliance.origami_simulator())
    assert bh.bar_hinge_ratio(own) > 1e4 and bh.bar_hinge_ratio(os_units) < 100
    calls: list[tuple[float, float]] = []
    real = bh.solve

    def solve(model: bh.BarHinge, rest: np.ndarray, X: np.ndarray, tol: float = 1e-7,
              max_iter: int = 200) -> tuple[np.ndarray, int, float]:  # fmt: skip
        calls.append((float(model.k_bar.max()), float(np.abs(rest).max())))
        return real(model, rest, X, tol, max_iter)

    monkeypatch.setattr(bh, "solve", solve)
    # (the branch search's kicks after the first state are its own test's)
    monkeypatch.setattr(bh, "lowest_branch", lambda m, X, rest, tol=1e-7, **k: (X, 0, 0.0, None))
    _, it, _ = bh._first_state(os_units, bh.FIRST_PERCENT, 1e-7)
    assert [k for k, _ in calls] == [float(os_units.k_bar.max())]  # one solve, its own bars
    assert it < 20
    calls.clear()
    bh._first_state(own, bh.FIRST_PERCENT, 1e-7)
    assert calls[0][0] == pytest.approx(1e-3 * float(own.k_bar.max()))  # softened first
    soft = bh.BarHinge(**{**os_units.__dict__, "k_bar": 1e-3 * os_units.k_bar, "k_face": 0.0})
    own_X, _, _ = real(os_units, os_units.rest(bh.FIRST_PERCENT), bh.flat_seed(os_units), 1e-7)

    def strain(X: np.ndarray) -> float:
        L = np.linalg.norm(X[soft.bars[:, 1]] - X[soft.bars[:, 0]], axis=1)
        return float(np.abs(L / soft.L0 - 1.0).max())

    try:  # crumpled: no convergence (200 iterations), or bars 20 % stretched (73)
        crumpled, _, _ = real(soft, os_units.rest(bh.FIRST_PERCENT), bh.flat_seed(os_units), 1e-7)
    except OrigamiError as e:
        assert "did not converge" in str(e) or "stalled" in str(e)
    else:
        assert strain(crumpled) > 0.1 > 50 * strain(own_X), (strain(crumpled), strain(own_X))


def _unsearched_first_state(model: bh.BarHinge, monkeypatch: pytest.MonkeyPatch) -> np.ndarray:
    """The first state as Newton finds it from the nudged flat sheet, without the search."""
    with monkeypatch.context() as mp:
        mp.setattr(bh, "lowest_branch", lambda m, X, rest, tol=1e-7, **k: (X, 0, 0.0, None))
        X, _, _ = bh._first_state(model, bh.FIRST_PERCENT, 1e-7)
    return X


def test_the_first_state_is_the_lower_of_the_minima_side_by_side(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """At the flat state's bifurcation Newton from the nudge may stop in a higher well: the
    2-ring hypar (its sheet's stiffness) at 2.5 % has a minimum 2.4° from Newton's along
    its softest mode, 5.7 % lower in energy. The first state is now that one (a minimum too);
    Origami Simulator's hypar had MuJoCo settle on such a neighbour, 8.3° from the path."""
    m = bh.bar_and_hinge(hypar(2))
    rest = m.rest(bh.FIRST_PERCENT)
    newton = _unsearched_first_state(m, monkeypatch)
    first, _, _ = bh._first_state(m, bh.FIRST_PERCENT, 1e-7)
    assert bh.softest_mode(m, newton, rest)[0] > 0 and bh.softest_mode(m, first, rest)[0] > 0
    e_newton, e_first = bh.energy(m, newton, rest), bh.energy(m, first, rest)
    assert e_first < 0.97 * e_newton
    moved = np.abs(bh.hinge_angles(first, m.hinges) - bh.hinge_angles(newton, m.hinges))
    assert math.radians(1.0) < moved[m.creases].max() < math.radians(5.0)


def _unpredicted(mp: pytest.MonkeyPatch) -> None:
    """Fold-percent steps solved from the last state as it is (no tangent predictor)."""
    mp.setattr(bh, "tangent", lambda model, X, p, H=None: None)


def test_the_path_rests_on_no_saddle(monkeypatch: pytest.MonkeyPatch) -> None:
    """Newton converges to saddles too: followed from each state as it is (no predictor) and
    without the check, the 2x2 waterbomb (its sheet's stiffness) reached one (eigenvalue
    -0.15 N/m) that no sheet rests in. With the check every state is a minimum, followed
    that way or from the tangent's predictions (the default)."""
    m = bh.bar_and_hinge(waterbomb(2, 2))
    ps = np.linspace(0.05, 1.0, 20)

    def lowest(path: bh.StaticPath) -> float:
        return min(bh.softest_mode(m, X, m.rest(p))[0] for p, X in zip(path.percent, path.X,
                                                                        strict=True))  # fmt: skip

    with monkeypatch.context() as mp:
        _unpredicted(mp)
        mp.setattr(bh, "lowest_branch", lambda m, X, rest, tol=1e-7, **k: (X, 0, 0.0, None))
        assert lowest(bh.fold_static(m, ps)) < 0  # the test can fail: the unchecked one's saddle
    with monkeypatch.context() as mp:
        _unpredicted(mp)
        checked = bh.fold_static(m, ps)
    assert lowest(checked) >= 0 and checked.percent[-1] == pytest.approx(1.0)
    path = bh.fold_static(m, ps)
    assert lowest(path) >= 0 and path.percent[-1] == pytest.approx(1.0)


def test_a_twin_is_an_equilibrium_as_low_as_the_paths(monkeypatch: pytest.MonkeyPatch) -> None:
    """twin_equilibrium, the check of another route's sheet off the path: a minimum as low as
    the path's state (or lower) is one, a higher minimum or a saddle is not."""
    m = bh.bar_and_hinge(hypar(2))
    rest = m.rest(bh.FIRST_PERCENT)
    high = _unsearched_first_state(m, monkeypatch)
    low, _, _ = bh._first_state(m, bh.FIRST_PERCENT, 1e-7)
    twin = bh.twin_equilibrium(m, low, high, rest)
    assert twin is not None and np.abs(twin - low).max() < 1e-6
    assert bh.twin_equilibrium(m, high, low, rest) is None  # 5.7 % higher: another state
    wb = bh.bar_and_hinge(waterbomb(2, 2))
    with monkeypatch.context() as mp:
        _unpredicted(mp)
        mp.setattr(bh, "lowest_branch", lambda m, X, rest, tol=1e-7, **k: (X, 0, 0.0, None))
        old = bh.fold_static(wb, np.linspace(0.05, 1.0, 20))
    k = int(
        np.argmin(
            [bh.softest_mode(wb, X, wb.rest(p))[0] for p, X in zip(old.percent, old.X, strict=True)]
        )
    )
    saddle, rest_k = old.X[k], wb.rest(float(old.percent[k]))
    assert bh.softest_mode(wb, saddle, rest_k)[0] < 0
    assert bh.twin_equilibrium(wb, saddle, saddle, rest_k) is None


def test_the_tangent_is_the_equilibriums_derivative() -> None:
    """tangent(): dX/dp from the Hessian, against central differences of equilibria solved at
    p ± 1e-4 from the state at p (fold angles' rates, Origami Simulator's triangulated hypar
    in its units, at 20 %)."""
    m = bh.bar_and_hinge(hypar(4, triangulated=True), bh.Compliance.origami_simulator())
    p = 0.2
    X = bh.fold_static(m, [p]).X[-1]
    T = bh.tangent(m, X, p)
    assert T is not None
    G = bh.hinge_gradients(X, m.hinges)[m.creases]  # (C, 4, 3)
    rate = np.einsum("ckj,ckj->c", G, T[m.hinges[m.creases]])
    dp = 1e-4
    Xp, _, _ = bh.solve(m, m.rest(p + dp), X, 1e-10)
    Xm, _, _ = bh.solve(m, m.rest(p - dp), X, 1e-10)
    fd = (bh.hinge_angles(Xp, m.hinges) - bh.hinge_angles(Xm, m.hinges))[m.creases] / (2 * dp)
    assert np.abs(fd).max() > 1.0  # the creases do fold with p
    assert np.abs(rate - fd).max() < 1e-4 * np.abs(fd).max()


def test_the_path_follows_the_slow_fold_across_a_fork(monkeypatch: pytest.MonkeyPatch) -> None:
    """Each fold-percent step starts Newton from the tangent's prediction. Solved from the
    last state as it is, the triangulated hypar's 5 % steps (Origami Simulator's units) jump
    onto another branch from 20 % (67-179° from the slow fold, its path in 1 % steps); from
    the prediction they stay with the slow fold (as MuJoCo's slowly folded sheet of Origami
    Simulator's hypar does)."""
    m = bh.bar_and_hinge(hypar(4, triangulated=True), bh.Compliance.origami_simulator())
    ps = [0.1, 0.2, 0.4, 0.6]
    with monkeypatch.context() as mp:
        _unpredicted(mp)
        mp.setattr(bh, "MAX_PERCENT_STEP", 0.01)
        slow = bh.fold_static(m, ps)
        mp.setattr(bh, "MAX_PERCENT_STEP", 0.05)
        jumped = bh.fold_static(m, ps)
    assert max_angle_dist(jumped.fold[1:], slow.fold[1:]) > math.radians(30)  # it can fail
    path = bh.fold_static(m, ps)
    assert max_angle_dist(path.fold, slow.fold) < math.radians(1e-3)
