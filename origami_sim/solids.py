"""Plates as solids: triangular prisms of thickness t, bevelled along their creases.

A plate is its flat triangle (the mid-plane) thickened by t/2 to each side. Along every edge that
is a crease, both faces are bevelled over a width w: the plate is a knife edge on the crease
line and reaches its full thickness w from it (see :mod:`origami_sim.kinematics.interference`
for why: two such plates fold up to ±(π - 2·atan(t/2w)) without their solids overlapping).
Boundary edges are square. Each solid is convex and closed, with outward-facing triangles, so
MuJoCo computes its mass and inertia and a slicer or CAD tool reads it as one closed body.

Pure NumPy (the MJCF builder and the mesh exports both use it).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from origami_sim.errors import OrigamiError
from origami_sim.pattern import CreasePattern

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
