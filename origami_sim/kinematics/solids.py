"""Plates as solids: triangular prisms of thickness t, bevelled along their creases.

A plate is its flat triangle (the mid-plane) thickened by t/2 to each side. Along every edge that
is a crease, both faces are bevelled over a width w: the plate is a knife edge on the crease
line and reaches its full thickness w from it (see
:mod:`origami_sim.kinematics.lattice.interference` for why: two such plates fold up to ±(π -
2·atan(t/2w)) without their solids overlapping). Boundary edges are square. Each solid is convex
and closed, with outward-facing triangles, so MuJoCo computes its mass and inertia and a slicer or
CAD tool reads it as one closed body.

Pure NumPy (the MJCF builder and the mesh exports both use it).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from origami_sim.errors import OrigamiError
from origami_sim.patterns.triangulated import CreasePattern

Array = NDArray[np.float64]

# Vertex layout of a solid: 0-2 mid-plane corners M, 3-5 top corners T (+normal side),
# 6-8 bottom corners B. Faces as (index triples), oriented outward afterwards.
_M, _T, _B = 0, 3, 6
_FACES = [[_T + 0, _T + 1, _T + 2], [_B + 0, _B + 2, _B + 1]]
for _i in range(3):
    _j = (_i + 1) % 3
    _FACES += [
        [_T + _i, _T + _j, _M + _j],
        [_T + _i, _M + _j, _M + _i],
        [_M + _i, _M + _j, _B + _j],
        [_M + _i, _B + _j, _B + _i],
    ]
SOLID_FACES = np.array(_FACES, dtype=np.intp)
#: Faces of the half above the mid-plane (front side) and below it (back side): each closed.
_TOP = [[_T + 0, _T + 1, _T + 2], [_M + 0, _M + 2, _M + 1]]
_BOT = [[_B + 0, _B + 2, _B + 1], [_M + 0, _M + 1, _M + 2]]
for _i in range(3):
    _j = (_i + 1) % 3
    _TOP += [[_T + _i, _T + _j, _M + _j], [_T + _i, _M + _j, _M + _i]]
    _BOT += [[_M + _i, _M + _j, _B + _j], [_M + _i, _B + _j, _B + _i]]
HALF_FACES = (np.array(_TOP, dtype=np.intp), np.array(_BOT, dtype=np.intp))


def bevelled_edges(pattern: CreasePattern) -> NDArray[np.bool_]:
    """(F, 3) whether edge i (corner i -> i+1) of each plate is a crease (and so bevelled)."""
    creases = {frozenset(c) for c in pattern.creases.tolist()}
    f = pattern.faces
    return np.array(
        [[frozenset((t[i], t[(i + 1) % 3])) in creases for i in range(3)] for t in f.tolist()],
        dtype=bool,
    ).reshape(-1, 3)


def inradius(tri: Array) -> float:
    """Radius of the triangle's inscribed circle [its length unit]."""
    a, b, c = (float(np.linalg.norm(tri[(i + 1) % 3] - tri[i])) for i in range(3))
    area = 0.5 * float(np.linalg.norm(np.cross(tri[1] - tri[0], tri[2] - tri[0])))
    return 2.0 * area / (a + b + c)


def plate_solid(
    tri: Array, thickness: float, bevel: float, bevelled: NDArray[np.bool_]
) -> tuple[Array, NDArray[np.intp]]:
    """The plate ``tri`` as a closed convex solid.

    Args:
        tri: (3, 3) the plate's corners (the mid-plane), counter-clockwise seen from its front.
        thickness: t, [length].
        bevel: w, the bevel width along crease edges [length]; below the plate's inradius.
        bevelled: (3,) whether edge i (corner i -> i+1) is a crease.

    Returns:
        (9, 3) vertices (mid-plane, top, bottom corners) and (14, 3) outward triangles.
    """
    tri = np.asarray(tri, dtype=float)
    nrm = np.cross(tri[1] - tri[0], tri[2] - tri[0])
    nrm /= np.linalg.norm(nrm)
    if np.any(bevelled) and bevel >= inradius(tri):
        raise OrigamiError(
            f"bevel width {bevel:g} must be below the plate's inradius {inradius(tri):g} "
            "(the bevels of its creases would meet)"
        )
    d = np.where(np.asarray(bevelled, dtype=bool), bevel, 0.0)  # inset of edge i
    inset = np.empty((3, 3))
    for j in range(3):
        u_next = tri[(j + 1) % 3] - tri[j]
        u_prev = tri[(j - 1) % 3] - tri[j]
        u_next /= np.linalg.norm(u_next)
        u_prev /= np.linalg.norm(u_prev)
        sin = float(np.linalg.norm(np.cross(u_next, u_prev)))
        # Offset lines of edge j-1 (along u_prev) and edge j (along u_next) meet here.
        inset[j] = tri[j] + (d[(j - 1) % 3] * u_next + d[j] * u_prev) / sin
    half = 0.5 * thickness * nrm
    verts = np.vstack([tri, inset + half, inset - half])
    return verts, _outward(verts, SOLID_FACES)


def plate_halves(
    tri: Array, thickness: float, bevel: float, bevelled: NDArray[np.bool_]
) -> tuple[tuple[Array, NDArray[np.intp]], tuple[Array, NDArray[np.intp]]]:
    """The front (above the mid-plane) and back halves of :func:`plate_solid`, each closed:
    the two sides of the sheet, to be coloured apart."""
    verts, _ = plate_solid(tri, thickness, bevel, bevelled)
    top = verts[[0, 1, 2, 3, 4, 5]]
    bot = verts[[0, 1, 2, 6, 7, 8]]
    remap_top = {0: 0, 1: 1, 2: 2, 3: 3, 4: 4, 5: 5}
    remap_bot = {0: 0, 1: 1, 2: 2, 6: 3, 7: 4, 8: 5}
    ft = np.vectorize(remap_top.get)(HALF_FACES[0])
    fb = np.vectorize(remap_bot.get)(HALF_FACES[1])
    return (top, _outward(top, ft)), (bot, _outward(bot, fb))


def _outward(verts: Array, faces: NDArray[np.intp]) -> NDArray[np.intp]:
    """``faces`` with each triangle turned to face away from the (convex) solid's centre."""
    c = verts.mean(axis=0)
    a, b, d = verts[faces[:, 0]], verts[faces[:, 1]], verts[faces[:, 2]]
    out = np.einsum("ij,ij->i", np.cross(b - a, d - a), (a + b + d) / 3 - c) >= 0
    return np.where(out[:, None], faces, faces[:, [0, 2, 1]]).astype(np.intp)


def _inset_polygon(poly: Array, d: Array) -> Array:
    """Corners of the convex polygon ``poly`` (k, 3) with edge i (corner i -> i+1) moved
    inward by d[i]."""
    k = len(poly)
    out = np.empty_like(poly)
    for j in range(k):
        u_next = poly[(j + 1) % k] - poly[j]
        u_prev = poly[(j - 1) % k] - poly[j]
        u_next /= np.linalg.norm(u_next)
        u_prev /= np.linalg.norm(u_prev)
        sin = float(np.linalg.norm(np.cross(u_next, u_prev)))
        out[j] = poly[j] + (d[(j - 1) % k] * u_next + d[j] * u_prev) / sin
    return out


def _drop_straight_corners(
    poly: Array, bevelled: NDArray[np.bool_]
) -> tuple[Array, NDArray[np.bool_]]:
    """Merge the two edges at every straight (180°) corner, a vertex where another crease
    ends on this plate's side: the merged edge is bevelled if either was."""
    pts, flags = list(poly), [bool(b) for b in bevelled]
    changed = True
    while changed and len(pts) > 3:
        changed = False
        k = len(pts)
        for j in range(k):
            a, b, c = pts[j - 1], pts[j], pts[(j + 1) % k]
            u, v = b - a, c - b
            if np.linalg.norm(np.cross(u, v)) <= 1e-9 * np.linalg.norm(u) * np.linalg.norm(v):
                flags[j - 1] = flags[j - 1] or flags[j]
                del pts[j], flags[j]
                changed = True
                break
    return np.array(pts), np.array(flags, dtype=bool)


def convex_pieces(poly2: Array) -> list[list[int]]:
    """Split a simple polygon (k, 2), counter-clockwise, into convex pieces (corner index
    lists): the polygon itself when convex, else its ear-clipping triangles (collision
    geometry must be convex; MuJoCo would take a non-convex mesh's hull)."""
    k = len(poly2)

    def cross(o: int, a: int, b: int) -> float:
        p, q, r = poly2[o], poly2[a], poly2[b]
        return float((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]))

    scale = float(np.ptp(poly2, axis=0).max()) ** 2
    # Straight corners (cross = 0) are convex here: polygon_solid merges their edges.
    if all(cross(i, (i + 1) % k, (i + 2) % k) > -1e-12 * scale for i in range(k)):
        return [list(range(k))]
    idx = list(range(k))
    tris: list[list[int]] = []
    guard = 0
    while len(idx) > 3 and guard < 10 * k * k:
        guard += 1
        m = len(idx)
        for i in range(m):
            a, b, c = idx[(i - 1) % m], idx[i], idx[(i + 1) % m]
            if cross(a, b, c) <= 1e-12 * scale:
                continue  # reflex (or straight) corner: not an ear
            inside = False
            for j in idx:
                if j in (a, b, c):
                    continue
                if cross(a, b, j) >= 0 and cross(b, c, j) >= 0 and cross(c, a, j) >= 0:
                    inside = True
                    break
            if not inside:
                tris.append([a, b, c])
                idx.pop(i)
                break
        else:  # pragma: no cover - a simple polygon always has an ear
            raise OrigamiError("a plate outline is not a simple polygon")
    tris.append(idx)
    return tris


def polygon_solid(
    poly: Array, thickness: float, bevel: float, bevelled: NDArray[np.bool_]
) -> tuple[Array, NDArray[np.intp]]:
    """A convex polygonal plate as a closed convex solid, bevelled along its creases like
    :func:`plate_solid` (which is the triangle case).

    Args:
        poly: (k, 3) corners (the mid-plane), counter-clockwise seen from the front.
        thickness, bevel: t and w [length].
        bevelled: (k,) whether edge i (corner i -> i+1) is a crease.

    Returns:
        (3k, 3) vertices (mid-plane, top, bottom corners) and outward triangles.
    """
    poly, bevelled = _drop_straight_corners(np.asarray(poly, dtype=float), bevelled)
    k = len(poly)
    nrm = np.cross(poly[1] - poly[0], poly[2] - poly[0])
    nrm /= np.linalg.norm(nrm)
    d = np.where(np.asarray(bevelled, dtype=bool), bevel, 0.0)
    inset = _inset_polygon(poly, d)
    # The bevels of two creases must not meet: every inset corner stays inside the polygon.
    for j in range(k):
        a, b = inset[j] - poly[j], inset[(j + 1) % k] - inset[j]
        e = poly[(j + 1) % k] - poly[j]
        if np.dot(np.cross(e, b), nrm) < -1e-12 or np.dot(b, e) <= 0 or not np.isfinite(a).all():
            raise OrigamiError(
                f"bevel width {bevel:g} is too wide for a plate of this size (the bevels of "
                "its creases would meet); lower --bevel"
            )
    half = 0.5 * thickness * nrm
    verts = np.vstack([poly, inset + half, inset - half])
    M, T, B = 0, k, 2 * k
    faces = [[T, T + j, T + j + 1] for j in range(1, k - 1)]
    faces += [[B, B + j + 1, B + j] for j in range(1, k - 1)]
    for i in range(k):
        j = (i + 1) % k
        faces += [
            [T + i, T + j, M + j],
            [T + i, M + j, M + i],
            [M + i, M + j, B + j],
            [M + i, B + j, B + i],
        ]
    return verts, _outward(verts, np.array(faces, dtype=np.intp))


def polygon_halves(
    poly: Array, thickness: float, bevel: float, bevelled: NDArray[np.bool_]
) -> tuple[tuple[Array, NDArray[np.intp]], tuple[Array, NDArray[np.intp]]]:
    """Front and back halves of :func:`polygon_solid`, each closed (the sheet's two sides)."""
    verts, _ = polygon_solid(poly, thickness, bevel, bevelled)
    k = len(_drop_straight_corners(np.asarray(poly, dtype=float), bevelled)[0])
    out = []
    for side in (1, 2):
        v = np.vstack([verts[:k], verts[side * k : (side + 1) * k]])
        f = [[k, k + j, k + j + 1] for j in range(1, k - 1)]
        f += [[0, j + 1, j] for j in range(1, k - 1)]
        for i in range(k):
            j = (i + 1) % k
            f += [[k + i, k + j, j], [k + i, j, i]]
        out.append((v, _outward(v, np.array(f, dtype=np.intp))))
    return out[0], out[1]
