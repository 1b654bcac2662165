"""Triangle intersection and folding ranges."""

import math

import numpy as np
import pytest

from origami_sim import OrigamiError, lattice
from origami_sim.kinematics import geometry
from origami_sim.kinematics.contact import (
    VertexPairs,
    _cones_apart,
    fold_limit,
    triangles_intersect,
    vertex_pair_hits,
)
from origami_sim.kinematics.lattice.analysis import mirror, ranges
from origami_sim.kinematics.lattice.forward import forward
from origami_sim.kinematics.lattice.interference import folding_range

T = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], dtype=float)


@pytest.mark.parametrize(
    "shift,hit",
    [
        ([0, 0, 0.5], False),  # parallel, above
        ([0.2, 0.2, 0], True),  # coplanar overlap
        ([2, 0, 0], False),  # coplanar apart
        ([1, 0, 0], True),  # coplanar, touching at a vertex
    ],
)
def test_translated(shift: list[float], hit: bool) -> None:
    assert bool(triangles_intersect(T, T + np.array(shift))) is hit


def test_piercing_and_near_miss() -> None:
    pierce = np.array([[0.2, 0.2, -1], [0.3, 0.2, 1], [0.2, 0.3, 1]], dtype=float)
    assert triangles_intersect(T, pierce)
    miss = pierce + np.array([1.0, 1.0, 0.0])
    assert not triangles_intersect(T, miss)


def test_four_plate_folds_all_the_way() -> None:
    """Zero-thickness plates: no lock, no interference until θ = 0, where the gaps close and F
    lands on D (as the plates around them, which share only B, fold onto each other)."""
    for p in (0, 1):
        r = folding_range(2, p, fold_limit=math.pi)
        assert r.lock is None and r.crease_limit is None
        assert r.interference == 0.0 and r.detail in ("F meets D", "D meets F")
        assert r.end == 0.0
        X = forward(2, p, 0.0).positions[0]
        F, D = lattice(2).vertex_names.index("F"), lattice(2).vertex_names.index("D")
        assert np.linalg.norm(X[F] - X[D]) < 1e-9


def test_fold_limit_formula() -> None:
    """ρ_max = π - 2·atan(t/2w): bevelled plates meet face to face there (derivation in the
    module docstring), checked against the cross-section geometry directly."""
    for t, w in ((0.002, 0.01), (0.0005, 0.02), (0.01, 0.01)):
        rho = fold_limit(t, w)
        phi = math.pi - rho  # interior angle at the limit
        # The upper bevel face of plate 1 rises at β = atan(t/2w) from its mid-plane; plate 2's
        # lower bevel face lies at φ - β: they coincide exactly when φ = 2β.
        beta = math.atan2(t / 2, w)
        assert phi == pytest.approx(2 * beta, abs=1e-12)
    assert fold_limit(0.0, 0.01) == math.pi
    with pytest.raises(OrigamiError, match="bevel"):
        fold_limit(0.002, 0.0)


def test_thick_plates_end_the_range_at_the_crease_limit() -> None:
    """With the default 2 mm / 10 mm bevel plates the four-plate sheet stops where crease B-E
    reaches ±168.58°, not at θ = 0 (its plates would overlap by most of their volume)."""
    r = folding_range(2, 0)
    assert r.end_reason == "crease limit" and r.crease_limit_detail == "B-E"
    assert r.fold_limit == pytest.approx(math.radians(168.5788), abs=1e-5)
    at = forward(2, 0, r.crease_limit).fold[0]
    assert np.abs(at).max() == pytest.approx(r.fold_limit, abs=1e-7)
    above = forward(2, 0, r.crease_limit + 1e-4).fold[0]
    assert np.abs(above).max() < r.fold_limit
    # Thinner plates fold further.
    thin = folding_range(2, 0, fold_limit=fold_limit(0.0005, 0.01))
    assert thin.end < r.end


def test_vertex_sharing_plates_are_checked_away_from_the_vertex() -> None:
    """Two triangles sharing a vertex: apart when folded away, hit when one passes through
    the other, and never flagged for touching at the shared vertex itself."""
    vp = VertexPairs(np.array([[0, 1]]), np.array([[0, 0]]))
    a = np.array([[0.0, 0, 0], [1, 0, 0], [0.5, 0.8, 0]])
    b_apart = np.array([[0.0, 0, 0], [-1, 0, 0], [-0.5, -0.8, 0]])  # coplanar, only the vertex
    assert not vertex_pair_hits(np.stack([a, b_apart]), vp)[0]
    b_through = np.array([[0.0, 0, 0], [0.6, 0.3, -0.5], [0.6, 0.3, 0.5]])  # pierces a
    assert vertex_pair_hits(np.stack([a, b_through]), vp)[0]
    # The lattice's vertex-sharing pairs are found with their shared corners.
    cp = lattice(3).crease_pattern
    pairs = VertexPairs.of(cp)
    for (i, j), (ci, cj) in zip(pairs.pairs, pairs.corners, strict=True):
        assert cp.faces[i][ci] == cp.faces[j][cj]
        assert len(set(cp.faces[i]) & set(cp.faces[j])) == 1


def test_lock_n4() -> None:
    r = folding_range(4, 0)
    assert r.lock is not None
    assert forward(4, 0, r.lock + 1e-8).exists[0]
    assert not forward(4, 0, r.lock - 1e-8).exists[0]


def test_no_interference_above_the_reported_angle() -> None:
    """Scan finely above the reported interference: nothing touches there."""
    from origami_sim.kinematics.lattice.interference import _plate_hits

    r = folding_range(5, 1)
    # 4.0 meets 4.1 as plates 2.1-4.0-3.0 and 2.2-4.1-3.1 touch: one event, named by the
    # vertices; the plate scan must agree that nothing touches above it.
    assert r.interference is not None and r.interference_kind == "vertices"
    th = np.linspace(r.interference + 1e-6, math.pi / 3, 400)
    assert not _plate_hits(5, forward(5, 1, th).positions).any()
    assert _plate_hits(5, forward(5, 1, r.interference - 1e-6).positions).any()


def test_mirror_patterns_share_a_range() -> None:
    """A pattern and its mirror (every M/V flipped) fold alike, upside down: computed
    independently, both give the same lock, interference and crease limit; ranges() (which
    computes one of each pair) agrees with the direct computation."""
    got = {r.pattern: r for r in ranges(4)}
    for p in range(8):
        q = mirror(4, p)
        assert q != p
        rp, rq = folding_range(4, p), folding_range(4, q)
        for a, b in ((rp.lock, rq.lock), (rp.interference, rq.interference)):
            assert (a is None) == (b is None)
            if a is not None:
                assert a == pytest.approx(b, abs=1e-8)
        assert rp.end == pytest.approx(rq.end, abs=1e-8)
        # The fold angles of the mirror are those of the pattern, negated.
        assert np.allclose(forward(4, p, 0.8).fold, -forward(4, q, 0.8).fold, atol=1e-12)
        assert got[p].end == pytest.approx(rp.end, abs=1e-12)


@pytest.mark.parametrize(
    "kw,needle",
    [
        ({"step": -1}, "step must be a grid step"),
        ({"step": 0.0}, "step must be a grid step"),
        ({"step": float("nan")}, "step must be a grid step"),
        ({"chunk": 0}, "chunk must be a positive integer"),
        ({"fold_limit": 0.0}, "fold_limit must be in"),
        ({"fold_limit": 4.0}, "fold_limit must be in"),
    ],
)
def test_folding_range_validates(kw: dict[str, float], needle: str) -> None:
    with pytest.raises(OrigamiError, match=needle):
        folding_range(3, 0, **kw)  # type: ignore[arg-type]


def test_vertex_pair_test_agrees_with_the_separating_axis_test() -> None:
    """The sector criterion against the SAT on the two triangles with 1e-3 of their shared
    corner cut off, over states of every pattern of n = 2..4 (flat to θ = 0): the same
    verdict for every pair, with hits among them."""
    cut = 1e-3

    def quad(T: np.ndarray, c: int) -> list[np.ndarray]:
        p, q, r = T[c], T[(c + 1) % 3], T[(c + 2) % 3]
        a = p + cut * (q - p) / np.linalg.norm(q - p)
        b = p + cut * (r - p) / np.linalg.norm(r - p)
        return [np.array([a, q, r]), np.array([a, r, b])]

    hits = total = 0
    for n in (2, 3, 4):
        cp = lattice(n).crease_pattern
        vp = VertexPairs.of(cp)
        for p in range(2 ** (n - 1)):
            for th in np.linspace(0.0, math.pi / 3, 9):
                st = forward(n, p, th)
                if not st.exists[0]:
                    continue
                P = st.positions[0][cp.faces]
                got = vertex_pair_hits(P, vp)
                for k, ((i, j), (ci, cj)) in enumerate(zip(vp.pairs, vp.corners, strict=True)):
                    sat = any(
                        bool(triangles_intersect(x, y))
                        for x in quad(P[i], int(ci))
                        for y in quad(P[j], int(cj))
                    )
                    assert got[k] == sat, (n, p, th, k)
                hits += int(got.sum())
                total += got.size
    assert hits > 10 and total > 1000


def test_the_cone_screen_never_changes_the_answer() -> None:
    """vertex_pair_hits with and without its bounding-cone screen, over random triangle pairs
    sharing a vertex: in general position, and with one rotated about the shared vertex to
    within ±1e-9..1e-2 rad of touching the other's sector (coplanar and not). The screen
    clears a share of them (else it would be dead code) and never a pair that hits."""
    rng = np.random.default_rng(11)
    vp = VertexPairs(np.array([[0, 1]]), np.array([[0, 0]]))
    states = []
    for _ in range(400):
        a = np.vstack([np.zeros(3), rng.standard_normal((2, 3))])
        b = np.vstack([np.zeros(3), rng.standard_normal((2, 3))])
        states.append(np.stack([a, b]))
    # Edge to edge in one plane: b's first side at an angle g from a's first side, on the
    # far side from a's second side, so the sectors are apart by g (touch at g = 0).
    for g in (-1e-2, -1e-6, -1e-9, 0.0, 1e-9, 1e-7, 1e-6, 1e-5, 1e-2):
        for _ in range(10):
            phi_a, phi_b = rng.uniform(0.2, 2.5, 2)
            start = -g  # b spans [-g - phi_b, -g], a spans [0, phi_a]
            a = np.array([[0, 0, 0], [1, 0, 0], [np.cos(phi_a), np.sin(phi_a), 0]])
            b = np.array(
                [
                    [0, 0, 0],
                    [np.cos(start), np.sin(start), 0],
                    [np.cos(start - phi_b), np.sin(start - phi_b), 0],
                ]
            )
            tilt = rng.uniform(-1e-3, 1e-3)  # b's far corner slightly off the plane
            b[2, 2] = tilt * (rng.random() < 0.5)
            R = np.linalg.qr(rng.standard_normal((3, 3)))[0]
            states.append(np.stack([a @ R.T, b @ R.T]) * rng.uniform(0.1, 10))
    P = np.stack(states)[:, :, :, :]  # (m, 2 plates, 3, 3)
    exact = vertex_pair_hits(P, vp, screen=False)
    one_by_one = np.array([vertex_pair_hits(x, vp)[0] for x in P])
    assert np.array_equal(one_by_one, exact[:, 0])
    assert np.array_equal(vertex_pair_hits(P, vp), exact)  # screened as a batch too
    S = P[:, :, 1:, :] - P[:, :, :1, :]
    cleared = _cones_apart(S[:, None], (S * S).sum(-1)[:, None])[:, 0]
    assert not (cleared & exact[:, 0]).any()
    assert 50 < int(cleared.sum()) < len(P) - 50 and int(exact.sum()) > 50


def test_the_rotation_screen_is_the_world_screen() -> None:
    """RigidConeScreen (the corner pairs' screen from the plates' rotations alone, the fold
    loop's per-sample test) clears exactly the pairs the world screen clears, away from its
    margin, over random rotations of random triangles sharing a vertex; and the rigid
    sheet's intersection test gives the same answer with it on every state of the nine-plate
    lattice's fold and of random plate poses."""
    from origami_sim.kinematics.contact import RigidConeScreen
    from origami_sim.kinematics.mechanism import mechanism_of
    from origami_sim.kinematics.rigid import poses
    from origami_sim.patterns.trilattice import lattice_sheet

    rng = np.random.default_rng(5)
    vp = VertexPairs(np.array([[0, 1]]), np.array([[0, 0]]))
    tri = np.stack([np.vstack([np.zeros(3), rng.standard_normal((2, 3))]) for _ in range(2)])
    screen = RigidConeScreen.of(tri, vp, np.array([0, 1]))
    R = np.linalg.qr(rng.standard_normal((3000, 2, 3, 3)))[0]  # (m, 2 bodies, 3, 3)
    world = np.einsum("mbij,bkj->mbki", R, tri)
    S = world[:, :, 1:, :] - world[:, :, :1, :]
    by_world = _cones_apart(S[:, None], (S * S).sum(-1)[:, None])[:, 0]
    by_rotation = screen.apart(R)[:, 0]
    assert 100 < int(by_world.sum()) < 2900  # both answers occur
    assert np.array_equal(by_world, by_rotation), (by_world != by_rotation).sum()
    rs = mechanism_of(lattice_sheet(3, 0), math.radians(168.0)).rigid
    folds = (
        np.linspace(0.0, 1.0, 40)[:, None]
        * mechanism_of(lattice_sheet(3, 0), math.radians(168.0)).path.fold[-1]
    )
    for fold in folds:
        Rp, tp = poses.plate_poses(rs, fold)
        fast = poses.corner_pair_hits(rs, Rp, tp)
        Xc = np.einsum("kij,kmj->kmi", Rp[poses._corner_plate(rs)], rs.vertices3[rs.corner_tris])
        Xc += tp[poses._corner_plate(rs)][:, None, :]
        assert np.array_equal(fast, vertex_pair_hits(Xc, rs.corner_pairs, screen=False))


def test_cross_and_dot_are_numpys_arithmetic() -> None:
    """The per-step helpers give np.cross's and the component sum's bits, broadcasting."""
    rng = np.random.default_rng(3)
    a, b = rng.standard_normal((4, 1, 5, 3)), rng.standard_normal((6, 1, 3))
    assert np.array_equal(geometry.cross(a, b), np.cross(a, b))
    assert np.array_equal(geometry.dot(a, b), (a * b).sum(axis=-1))
