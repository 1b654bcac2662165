"""The n²-plate lattice and its folding patterns: one producer of crease patterns.

The mechanism is cut from an equilateral triangle of side n made of unit triangles. Lattice node
(r, k) sits in row r = 0..n from the bottom at index k = 0..n-r from the left; flat, it is at

    x = k + r/2 - n/2,   y = r·√3/2,   z = 0,

so the bottom row is centred on x = 0 (for n = 3 this is the paper's Table 1: B = (-0.5, 0, 0)).

Plates:
  * the n bottom up-triangles (0,k), (0,k+1), (1,k), which stay in the base plane and turn about
    the pivots (0,k), k = 1..n-1, that consecutive bottom plates share;
  * every vertical rhombus above them -- a down-triangle of row r together with the up-triangle
    above it, nodes bottom (r,k+1), left (r+1,k), right (r+1,k+1), top (r+2,k) -- split along its
    long vertical diagonal bottom-top into two 30-30-120 plates.
n bottom plates and n(n-1)/2 rhombi make n² plates; each rhombus brings three creases (its
diagonal and its two lower edges), 3n(n-1)/2 in all.

Folding pattern p in [0, 2^(n-1)): bit r is the mountain (0) / valley (1) assignment of the long
diagonals of rhombus row r, in the FOLD sign convention seen from +z (valley > 0). Which rhombus
tent choices leave the flat state at all is a result, not an assumption: see
:func:`origami_sim.kinematics.lattice.branches.count_branches`.

The lattice produces a :class:`~.sheet.Sheet` in memory (:func:`lattice_sheet`), the crease
pattern type that FOLD files, SVG drawings and the generators give everything downstream: its
creases first, in the closed form's order and with its names, then the boundary; the M/V
assignment of the pattern; the bottom plates as base faces; and a :class:`LatticeSource`
(size and pattern index) for the lattice's own references. It also produces the generic
triangulated description of
:mod:`origami_sim.patterns.triangulated` (:class:`~.triangulated.CreasePattern`,
:class:`~.triangulated.Mechanism`); a *folding pattern* here is the lattice's index p in
[0, 2^(n-1)), not a crease pattern (those are :class:`~.sheet.Sheet` or
:class:`~.triangulated.CreasePattern`).
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from functools import cached_property
from typing import Any, Literal, TypedDict

import numpy as np
from numpy.typing import NDArray

from origami_sim.errors import OrigamiError
from origami_sim.patterns import names
from origami_sim.patterns.sheet import PatternSource, Sheet
from origami_sim.patterns.triangulated import AngleDrive, CreasePattern, LinearCondition

#: Largest lattice size the package supports (400 plates).
MAX_N = 20

#: Flat gap angle at every pivot [rad]; the drive θ decreases from here as the sheet folds.
THETA_FLAT = math.pi / 3

Drive = Literal["symmetric", "free"]
DRIVES: tuple[Drive, ...] = ("symmetric", "free")

MOUNTAIN = -1
VALLEY = 1
FLAT = 0


def check_n(n: object) -> int:
    """Validate a lattice size n (n² plates) and return it as an int."""
    if isinstance(n, bool) or not isinstance(n, numbers.Integral):
        raise OrigamiError(
            f"lattice size n must be an integer in 1..{MAX_N} (n² plates), got {n!r}"
        )
    if not 1 <= int(n) <= MAX_N:
        raise OrigamiError(f"lattice size n must be in 1..{MAX_N} (n² plates), got {n}")
    return int(n)


def n_from_plates(plates: object, min_n: int = 1) -> int:
    """Lattice size n for a plate count n² (min_n², ..., MAX_N²).

    A string must be plain ASCII digits ("16"; not "1_6", "٩" or "16.0"). ``min_n`` = 2 for
    what needs a drive (a single plate has none).
    """
    squares = ", ".join(str(k * k) for k in range(min_n, min_n + 3))
    valid = f"a perfect square n² with n in {min_n}..{MAX_N}: {squares}, ..., {MAX_N**2}"
    if isinstance(plates, str):
        text = plates.strip()
        if not (text.isascii() and text.isdigit()):
            raise OrigamiError(f"plate count must be {valid}; got {plates!r}")
        plates = int(text)
    if isinstance(plates, float) and plates.is_integer():
        plates = int(plates)
    if isinstance(plates, bool) or not isinstance(plates, numbers.Integral):
        raise OrigamiError(f"plate count must be {valid}; got {plates!r}")
    plates = int(plates)
    n = math.isqrt(plates) if plates >= 0 else -1
    if plates < 1 or n * n != plates:
        raise OrigamiError(f"plate count must be {valid}; {plates} is not a perfect square")
    if n < min_n:
        raise OrigamiError(
            f"plate count must be {valid}; {plates} has no drive to simulate"
            if min_n == 2
            else f"plate count must be {valid}; got {plates}"
        )
    if n > MAX_N:
        raise OrigamiError(
            f"plate count must be {valid}; {plates} is over the supported limit of {MAX_N**2}"
        )
    return n


def pattern_count(n: int) -> int:
    """Number of folding patterns by eq. (1) of the paper: 2^(n-1)."""
    return 2 ** (check_n(n) - 1)


def check_pattern(n: int, pattern: object) -> int:
    """Validate a folding-pattern index for the n-lattice and return it."""
    count = pattern_count(n)
    if (
        isinstance(pattern, bool)
        or not isinstance(pattern, numbers.Integral)
        or not 0 <= int(pattern) < count
    ):
        raise OrigamiError(
            f"pattern must be an integer in 0..{count - 1} for n = {n} "
            f"(2^(n-1) = {count} patterns), got {pattern!r}"
        )
    return int(pattern)


def check_drive(drive: object) -> Drive:
    """Validate a drive name."""
    if drive not in DRIVES:
        raise OrigamiError(f"drive must be one of {', '.join(DRIVES)}; got {drive!r}")
    return "symmetric" if drive == "symmetric" else "free"


# ----------------------------------------------------------------------------------------------
# The n² lattice
# ----------------------------------------------------------------------------------------------


class Lattice:
    """The n²-plate mechanism's topology and flat geometry.

    Attributes:
        n: lattice size.
        nodes: list of (r, k) per vertex index.
        flat: (V, 3) flat vertex positions [plate sides].
        plates: (n², 3) vertex indices, counter-clockwise from +z; bottom plates first
            (plate k is bottom plate k), then for each rhombus its left and right half.
        rhombi: (R, 4) vertex indices bottom, left, right, top; rows bottom up, left to right.
        rhombus_row: (R,) row of each rhombus.
        pivots: (n-1,) vertex index of pivot k+1 = node (0, k+1) between bottom plates k, k+1.
    """

    def __init__(self, n: int) -> None:
        self.n = n = check_n(n)
        self.nodes: list[tuple[int, int]] = [(r, k) for r in range(n + 1) for k in range(n - r + 1)]
        self._index = {rk: i for i, rk in enumerate(self.nodes)}
        s3 = math.sqrt(3.0)
        self.flat = np.array(
            [[k + r / 2 - n / 2, r * s3 / 2, 0.0] for r, k in self.nodes], dtype=float
        )
        self.vertex_names = tuple(names.vertex_name(n, r, k) for r, k in self.nodes)
        nid = self.node
        plates = [(nid(0, k), nid(0, k + 1), nid(1, k)) for k in range(n)]
        rhombi, rows = [], []
        for r in range(n - 1):
            for k in range(n - r - 1):
                b, lft, rgt, top = nid(r, k + 1), nid(r + 1, k), nid(r + 1, k + 1), nid(r + 2, k)
                rhombi.append((b, lft, rgt, top))
                rows.append(r)
                plates.append((b, top, lft))  # left half, counter-clockwise
                plates.append((b, rgt, top))  # right half
        self.plates = np.array(plates, dtype=np.intp).reshape(-1, 3)
        self.rhombi = np.array(rhombi, dtype=np.intp).reshape(-1, 4)
        self.rhombus_row = np.array(rows, dtype=np.intp)
        self.pivots = np.array([nid(0, k) for k in range(1, n)], dtype=np.intp)
        self._tents: dict[int, NDArray[np.int8]] = {}

    def node(self, r: int, k: int) -> int:
        """Vertex index of lattice node (r, k)."""
        return self._index[(r, k)]

    @property
    def n_rhombi(self) -> int:
        return int(self.rhombi.shape[0])

    @cached_property
    def pivot_table(self) -> NDArray[np.intp]:
        """(n-1, 5) per pivot k+1: its vertex, the bottom plates k (left) and k+1 (right),
        and the vertices (1, k) and (1, k+1) whose edges from it span its gap θ."""
        nid = self.node
        return np.array(
            [[self.pivots[k - 1], k - 1, k, nid(1, k - 1), nid(1, k)] for k in range(1, self.n)],
            dtype=np.intp,
        ).reshape(-1, 5)

    @cached_property
    def crease_pattern(self) -> CreasePattern:
        vn = self.vertex_names
        return CreasePattern(
            vertices=self.flat,
            faces=self.plates,
            vertex_names=vn,
            face_names=tuple(names.plate_name([vn[i] for i in p]) for p in self.plates),
        )

    @property
    def fixed_plate(self) -> int | None:
        """The bottom plate held still (odd n), or None (even n: the middle pivot is held)."""
        return (self.n - 1) // 2 if self.n % 2 else None

    def tents(self, pattern: int) -> NDArray[np.int8]:
        """(R,) diagonal assignment per rhombus for pattern p: -1 mountain, +1 valley
        (read-only: one array per pattern, kept, as every closed-form evaluation asks)."""
        got = self._tents.get(pattern) if type(pattern) is int else None
        if got is None:
            p = check_pattern(self.n, pattern)
            bits = (p >> self.rhombus_row) & 1
            got = np.where(bits == 1, VALLEY, MOUNTAIN).astype(np.int8)
            got.setflags(write=False)
            self._tents[p] = got
        return got

    @cached_property
    def crease_rhombus(self) -> tuple[NDArray[np.intp], NDArray[np.bool_]]:
        """Per crease of :attr:`crease_pattern`: its rhombus and whether it is the diagonal.

        Every crease is the diagonal or a lower edge of exactly one rhombus (a rhombus's upper
        edges are the lower edges of the row above, or the sheet's boundary).
        """
        where: dict[frozenset[int], tuple[int, bool]] = {}
        for i, (b, lft, rgt, top) in enumerate(self.rhombi.tolist()):
            where[frozenset((b, top))] = (i, True)
            where[frozenset((b, lft))] = (i, False)
            where[frozenset((b, rgt))] = (i, False)
        info = [where[frozenset(c)] for c in self.crease_pattern.creases.tolist()]
        return (
            np.array([i for i, _ in info], dtype=np.intp),
            np.array([d for _, d in info], dtype=bool),
        )

    def mv_assignment(self, pattern: int) -> NDArray[np.int8]:
        """(C,) mountain (-1) / valley (+1) of every crease of ``pattern``.

        Rule: a rhombus's diagonal takes its row's bit and its two lower edges the opposite
        sign (the tent: a mountain ridge between two valleys, or the reverse). The closed-form
        kinematics confirms it for every pattern up to n = 8 (tests/test_pattern.py).
        """
        tents = self.tents(pattern)
        rh, diag = self.crease_rhombus
        return np.where(diag, tents[rh], -tents[rh]).astype(np.int8)

    def boundary_conditions(self) -> tuple[LinearCondition, ...]:
        """Supports of the driven lattice: bottom plates in z = 0, one plate or pivot held.

        Odd n: the middle bottom plate is held (x, y of its left base node, y of its right one).
        Even n: the middle pivot is held (x, y) and the gauge y(0, m-1) = y(0, m+1) fixes the
        overall rotation symmetrically. For n = 3 these are the paper's eq. (4) except that
        eq. (4) couples ABI and CDE by y_A = y_D where the symmetric drive here equates the two
        gap angles (see :meth:`mechanism`).
        """
        n, nid, vn = self.n, self.node, self.vertex_names
        conds: list[LinearCondition] = []
        if n == 1:
            a, b = nid(0, 0), nid(0, 1)
            conds += [
                LinearCondition(((a, 0, 1.0),), self.flat[a, 0], f"x_{vn[a]}"),
                LinearCondition(((a, 1, 1.0),), 0.0, f"y_{vn[a]}"),
                LinearCondition(((b, 1, 1.0),), 0.0, f"y_{vn[b]}"),
            ]
        elif n % 2:
            m = (n - 1) // 2
            a, b = nid(0, m), nid(0, m + 1)
            conds += [
                LinearCondition(((a, 0, 1.0),), self.flat[a, 0], f"x_{vn[a]}"),
                LinearCondition(((a, 1, 1.0),), 0.0, f"y_{vn[a]}"),
                LinearCondition(((b, 1, 1.0),), 0.0, f"y_{vn[b]}"),
            ]
        else:
            m = n // 2
            p, a, b = nid(0, m), nid(0, m - 1), nid(0, m + 1)
            conds += [
                LinearCondition(((p, 0, 1.0),), 0.0, f"x_{vn[p]}"),
                LinearCondition(((p, 1, 1.0),), 0.0, f"y_{vn[p]}"),
                LinearCondition(((a, 1, 1.0), (b, 1, -1.0)), 0.0, f"y_{vn[a]} - y_{vn[b]}"),
            ]
        in_plane = [nid(0, k) for k in range(n + 1)] + [nid(1, k) for k in range(n)]
        conds += [LinearCondition(((v, 2, 1.0),), 0.0, f"z_{vn[v]}") for v in in_plane]
        return tuple(conds)

    def drives(self) -> tuple[AngleDrive, ...]:
        """The n-1 pivot gap angles ∠((1,k-1), (0,k), (1,k)), π/3 flat."""
        vn = self.vertex_names
        out = []
        for k in range(1, self.n):
            p, a, b = self.node(0, k), self.node(1, k - 1), self.node(1, k)
            out.append(AngleDrive(p, a, b, f"gap_{vn[p]}"))
        return tuple(out)


@dataclass(frozen=True)
class LatticeSource(PatternSource):
    """The producer's data of a lattice sheet: its size and folding pattern index (its pivots,
    tents and closed form follow from them: :func:`lattice`, :mod:`origami_sim.kinematics.lattice`).
    """

    kind: str = "lattice"
    n: int = 0
    pattern: int = 0

    def to_json(self) -> dict[str, Any]:
        return {"kind": self.kind, "n": self.n, "pattern": self.pattern}

    def summary_keys(self) -> dict[str, Any]:
        """``n`` and the folding-pattern index ``pattern``, as the lattice's own runs say."""
        return {"n": self.n, "pattern": self.pattern}


class Supports(TypedDict):
    """Plates held in the base plane and the one welded to the world (face indices)."""

    base_faces: tuple[int, ...]
    held_face: int


def lattice_supports(n: int) -> Supports:
    """How the n² lattice is held: the bottom plates stay in the base plane, free to turn about
    the pivots (``base_faces``), and the middle one (left of the middle for even n) is the
    plate welded to the world (``held_face``)."""
    return {"base_faces": tuple(range(n)), "held_face": n // 2 if n % 2 else n // 2 - 1}


def lattice_sheet(n: int, pattern: int = 0) -> Sheet:
    """The n² lattice's folding pattern ``pattern`` as a :class:`~.sheet.Sheet` (no file).

    Edges: the creases in :attr:`Lattice.crease_pattern`'s order (so a generic model's crease
    i is the closed form's crease i), named as there ("J-G"), then the boundary edges; the
    assignment is :meth:`Lattice.mv_assignment`, no target fold angles (the branch is the
    assignment's); faces the plates (counter-clockwise); the bottom plates are base faces and
    :func:`lattice_supports`' plate is held.
    """
    lat = lattice(n)
    pattern = check_pattern(lat.n, pattern)
    cp = lat.crease_pattern
    vn = lat.vertex_names
    creases = cp.creases
    inner = {frozenset(e) for e in creases.tolist()}
    boundary = [e for e in cp.edges.tolist() if frozenset(e) not in inner]
    edges = np.array([*creases.tolist(), *boundary], dtype=np.intp).reshape(-1, 2)
    mv = lat.mv_assignment(pattern)
    return Sheet(
        vertices=lat.flat[:, :2].copy(),
        edges=edges,
        assignment=tuple("V" if m > 0 else "M" for m in mv) + ("B",) * len(boundary),
        fold_angle=np.full(len(edges), np.nan),
        faces=tuple(tuple(int(v) for v in f) for f in cp.faces.tolist()),
        edge_names=cp.crease_names + tuple(names.crease_name(vn[a], vn[b]) for a, b in boundary),
        title=f"{lat.n * lat.n}-plate lattice, pattern {pattern}",
        source=LatticeSource(n=lat.n, pattern=pattern),
        **lattice_supports(lat.n),
    )


def recognised_lattice(sheet: Sheet, tag: Any) -> Sheet | None:
    """The lattice's sheet that a file tagged ``origami_sim:source`` = ``tag`` holds, or None
    where the tag is not the lattice's or the pattern is not that lattice's (a file edited
    elsewhere is read as what it is): the same vertices (in plate sides, any scale), edges and
    M/V assignment as :func:`lattice_sheet`. The lattice's sheet is returned (its crease order
    and names), with the file's target fold angles and title."""
    if not (isinstance(tag, dict) and tag.get("kind") == "lattice"):
        return None
    n, pattern = tag.get("n"), tag.get("pattern")
    if not all(isinstance(v, int) and not isinstance(v, bool) for v in (n, pattern)):
        return None
    try:
        ref = lattice_sheet(check_n(n), check_pattern(check_n(n), pattern))
    except OrigamiError:
        return None
    if sheet.vertices.shape != ref.vertices.shape:
        return None
    e = sheet.edges
    side = float(
        np.median(np.linalg.norm(sheet.vertices[e[:, 1]] - sheet.vertices[e[:, 0]], axis=1))
    )
    if not np.allclose(sheet.vertices / side, ref.vertices, atol=1e-6):
        return None
    theirs = {frozenset(x): k for k, x in enumerate(sheet.edges.tolist())}
    order = [theirs.get(frozenset(x)) for x in ref.edges.tolist()]
    if None in order or len(theirs) != len(order):
        return None
    idx = np.array(order, dtype=np.intp)
    if tuple(sheet.assignment[k] for k in idx) != ref.assignment:
        return None
    return Sheet(
        vertices=ref.vertices, edges=ref.edges, assignment=ref.assignment,
        fold_angle=np.asarray(sheet.fold_angle, dtype=float)[idx], faces=ref.faces,
        edge_names=ref.edge_names, title=sheet.title or ref.title, base_faces=ref.base_faces,
        held_face=ref.held_face, source=ref.source,
    )  # fmt: skip


_CACHE: dict[int, Lattice] = {}


def lattice(n: int) -> Lattice:
    """The n-lattice (cached: lattices are immutable)."""
    n = check_n(n)
    if n not in _CACHE:
        _CACHE[n] = Lattice(n)
    return _CACHE[n]
