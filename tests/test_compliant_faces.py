"""The triangles' corner springs (Origami Simulator's face stiffness): the angles and their
gradients against central differences, the energy's gradient and Hessian with the term on,
Origami Simulator's own force expression (its shader's, written out here independently), and
what the term is for: it keeps a sheet's triangles from collapsing where soft bars let them."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import assert_energy_derivatives

from origami_sim import OrigamiError
from origami_sim.kinematics import compliant as bh
from origami_sim.kinematics import compliant_faces as faces
from origami_sim.patterns.generators import waterbomb


def _state(seed: int = 3) -> tuple[bh.BarHinge, np.ndarray]:
    m = bh.bar_and_hinge(waterbomb(1, 1), bh.Compliance.origami_simulator())
    rng = np.random.default_rng(seed)
    return m, m.X0 + 0.05 * rng.standard_normal(m.X0.shape)


def test_corner_angles_sum_to_pi_and_their_gradients_are_the_derivatives() -> None:
    m, X = _state()
    A = faces.corner_angles(X, m.tris)
    assert np.allclose(A.sum(axis=1), np.pi)
    assert np.allclose(faces.corner_angles(m.X0, m.tris), m.alpha0)
    G = faces.corner_gradients(X, m.tris)
    h = 1e-7
    for t in (0, 3, len(m.tris) - 1):
        for node in range(3):
            for comp in range(3):
                Xp, Xm = X.copy(), X.copy()
                Xp[m.tris[t, node], comp] += h
                Xm[m.tris[t, node], comp] -= h
                fd = (faces.corner_angles(Xp, m.tris[t : t + 1])
                      - faces.corner_angles(Xm, m.tris[t : t + 1]))[0] / (2 * h)  # fmt: skip
                assert np.allclose(G[t, :, node, comp], fd, rtol=1e-5, atol=1e-6)


def test_the_energy_with_corner_springs_has_its_gradient_and_hessian() -> None:
    m, X = _state(5)
    assert m.k_face == pytest.approx(0.2)
    rest = m.rest(0.3)
    off = bh.BarHinge(**{**m.__dict__, "k_face": 0.0})
    e_faces = bh.energy(m, X, rest) - bh.energy(off, X, rest)
    d = faces.corner_angles(X, m.tris) - m.alpha0
    assert e_faces == pytest.approx(0.5 * 0.2 * float((d**2).sum()), rel=1e-12)
    Hs = assert_energy_derivatives(m, X, rest, [(1, 2), (4, 0), (6, 1), (5, 2)], 1e-7, 1e-6, 1e-8)
    # The corner springs' own part is there: without it the Hessian differs.
    assert np.abs(Hs - bh.hessian(off, X, rest).toarray()).max() > 1e-3 * np.abs(Hs).max()


def _shader_forces(X: np.ndarray, tris: np.ndarray, alpha0: np.ndarray, k: float) -> np.ndarray:
    """Origami Simulator's face forces as its velocity shader writes them, node by node:
    a = node 0, b = node 1, c = node 2, normal (b − a) × (c − a), anglesDiff = k(α0 − α)."""
    F = np.zeros_like(X)
    for t, (ia, ib, ic) in enumerate(tris.tolist()):
        a, b, c = X[ia], X[ib], X[ic]
        ab, ac, bc = b - a, c - a, c - b
        lab, lac, lbc = (np.linalg.norm(v) for v in (ab, ac, bc))
        ab, ac, bc = ab / lab, ac / lac, bc / lbc
        ang = np.array([np.arccos(ab @ ac), np.arccos(-ab @ bc), np.arccos(ac @ bc)])
        n = np.cross(b - a, c - a)
        n /= np.linalg.norm(n)
        dd = k * (alpha0[t] - ang)
        nab, nac, nbc = np.cross(n, ab) / lab, np.cross(n, ac) / lac, np.cross(n, bc) / lbc
        F[ia] += -dd[0] * (nac - nab) - dd[1] * nab + dd[2] * nac
        F[ib] += -dd[0] * nab + dd[1] * (nab + nbc) - dd[2] * nbc
        F[ic] += dd[0] * nac - dd[1] * nbc + dd[2] * (nbc - nac)
    return F


def test_the_forces_are_origami_simulators() -> None:
    m, X = _state(11)
    g = np.zeros_like(X)
    faces.face_gradient(X, m.tris, m.alpha0, m.k_face, g)
    assert np.abs(-g - _shader_forces(X, m.tris, m.alpha0, m.k_face)).max() < 1e-12
    assert np.abs(g).max() > 1e-3


def test_the_physical_sheet_has_no_corner_springs_and_face_is_checked() -> None:
    m = bh.bar_and_hinge(waterbomb(1, 1))
    assert m.k_face == 0.0
    assert bh.bar_and_hinge(
        waterbomb(1, 1), bh.Compliance.origami_simulator(face=0.0)
    ).k_face == 0.0  # fmt: skip
    with pytest.raises(OrigamiError, match="face: positive or 0"):
        bh.Compliance.origami_simulator(face=-1.0)
    with pytest.raises(OrigamiError, match="face: positive or 0"):
        bh.Compliance.origami_simulator(face=float("nan"))


def test_face_strain_is_origami_simulators_relative_corner_change() -> None:
    """vertex_face_strain: a right isosceles triangle sheared so its right angle closes to
    80° (the two others open to 50°): each corner's |α − α0| / α0 at its own vertex; a vertex
    on two triangles takes the mean of its corners; a vertex on none 0."""
    X0 = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [5, 5, 0]])
    tris = np.array([[0, 1, 2]])
    alpha0 = faces.corner_angles(X0, tris)
    a = np.radians(80.0)
    X = X0.copy()
    X[2] = [np.cos(a), np.sin(a), 0.0]  # |02| = 1: the isosceles corners 50° each
    s = faces.vertex_face_strain(X, tris, alpha0, 4)
    assert s[0] == pytest.approx(10 / 90) and s[1] == pytest.approx(5 / 45)
    assert s[2] == pytest.approx(5 / 45) and s[3] == 0.0
    both = np.array([[0, 1, 2], [0, 2, 1]])
    s2 = faces.vertex_face_strain(X, both, faces.corner_angles(X0, both), 4)
    assert s2[0] == pytest.approx(10 / 90)  # the same corner twice: its mean
