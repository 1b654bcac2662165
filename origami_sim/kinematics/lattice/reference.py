"""The n² lattice in the one pipeline: its closed form as a reference for the generic
kinematics and simulation, and its own near-flat state as the generic branch search's start.

The lattice's sheet (:func:`origami_sim.patterns.trilattice.lattice_sheet`) lists its creases
in the closed form's order, so fold-angle vectors pass between the generic model and the
closed form unchanged. The closed form is driven by the pivot gaps; at a measured state they
are read from the vertex positions that the measured fold angles place (the plates' tree:
its loop gap is the measurement's own), and the closed form is evaluated there (free drive):
a reference independent of the path follower, which drives the generic model by creases.

Pure NumPy (no mujoco).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from origami_sim.errors import OrigamiError
from origami_sim.kinematics import rigid
from origami_sim.kinematics.geometry import fold_angles
from origami_sim.kinematics.lattice.branches import near_flat_state
from origami_sim.kinematics.lattice.compare import (
    GAP_UNCERTAINTY,
    distance_to_branch,
    fit_gaps_many,
)
from origami_sim.kinematics.lattice.forward import forward
from origami_sim.kinematics.lattice.interference import home_theta
from origami_sim.patterns.sheet import Sheet
from origami_sim.patterns.trilattice import LatticeSource, lattice

Array = NDArray[np.float64]

#: The drive of the start handed to the branch search: θ = π/3 - NEAR_FLAT [rad] (fold
#: angles ~√NEAR_FLAT, the search's own scale).
NEAR_FLAT = 1e-4


def lattice_source(sheet: Sheet) -> LatticeSource | None:
    """The sheet's lattice producer data, if the lattice made it."""
    src = sheet.source
    return src if isinstance(src, LatticeSource) else None


def _source(sheet: Sheet) -> LatticeSource:
    src = lattice_source(sheet)
    if src is None:
        raise OrigamiError(f"{sheet.title or 'the sheet'} is not an n² lattice's sheet")
    return src


def near_flat_fold(sheet: Sheet) -> Array:
    """(C,) the lattice's own state near flat, θ = π/3 - NEAR_FLAT on the symmetric drive, as
    fold angles in the sheet's crease order [rad]: the closed form's, else (where its
    construction fails so near flat) the first-order state (:func:`near_flat_state`). The
    start the producer hands the generic branch search, which from the assignment alone
    does not find the n = 20 lattice's branches (their sliver near flat is too thin)."""
    src = _source(sheet)
    st = forward(src.n, src.pattern, np.array([math.pi / 3 - NEAR_FLAT]))
    if st.exists[0]:
        return np.asarray(st.fold[0])
    X = near_flat_state(src.n, src.pattern, NEAR_FLAT)
    return np.asarray(fold_angles(lattice(src.n).crease_pattern, X))


def home_peak(rs: rigid.RigidSheet, end_fold: Array, home_fold: float) -> float | None:
    """The lattice's own home as the generic route asks for it: the largest |fold angle|
    [rad] of the closed form's state at the lattice's home drive (``home_fold`` [rad] of pivot
    gap from flat, or a quarter of the range down to the path's end state ``end_fold`` (C,):
    :func:`~origami_sim.kinematics.lattice.interference.home_theta`); None where the branch
    has no state there. The nine-plate home, θ = 58°, has its largest crease 39.85° folded,
    where a crease pattern's home would be 2° folded: nearer flat the closed form is ill
    conditioned, and the start of the ramp showed as a 100x larger error there."""
    ref = ClosedFormReference(rs)
    theta = home_theta(float(ref.gaps(end_fold).mean()), home_fold)
    st = forward(ref.n, ref.pattern, np.array([theta]))
    return float(np.abs(st.fold[0]).max()) if st.exists[0] else None


class ClosedFormReference:
    """The lattice's closed form behind :class:`~origami_sim.kinematics.reference.FoldReference`:
    fold angles at the measured pivot gaps (free drive), and the distance to the branch after
    fitting the gaps (:func:`~origami_sim.kinematics.lattice.compare.distance_to_branch`)."""

    label = "closed form"
    #: at_all is one closed-form call: the simulation asks it after the run.
    batched = True

    def __init__(self, rs: rigid.RigidSheet) -> None:
        src = _source(rs.sheet)
        self.n, self.pattern, self.rs = src.n, src.pattern, rs
        lat = lattice(src.n)
        self._pab = np.array([(d.apex, d.a, d.b) for d in lat.drives()], dtype=np.intp)
        self._gaps: dict[bytes, Array] = {}
        if rs.names != lat.crease_pattern.crease_names:
            raise OrigamiError("the lattice sheet's creases are not in the closed form's order")

    def gaps(self, fold: Array) -> Array:
        """(P,) the pivot gaps [rad] of the state that ``fold`` (C,) places (kept for the
        run's samples: the refit after the run asks for the same ones again)."""
        fold = np.asarray(fold, dtype=float)
        key = fold.tobytes()
        got = self._gaps.get(key)
        if got is None:
            got = self._gaps[key] = self._place_gaps(fold)
        return got

    def _place_gaps(self, fold: Array) -> Array:
        X = rigid.positions(self.rs, fold)
        p, a, b = self._pab.T
        u, v = X[a] - X[p], X[b] - X[p]
        cos = np.einsum("ij,ij->i", u, v) / (np.linalg.norm(u, axis=1) * np.linalg.norm(v, axis=1))
        return np.asarray(np.arccos(np.clip(cos, -1.0, 1.0)))

    def at(self, fold: Array) -> Array | None:
        st = forward(self.n, self.pattern, self.gaps(fold)[None, :], "free")
        return np.asarray(st.fold[0]) if st.exists[0] else None

    def at_all(self, fold: Array) -> Array:
        """:meth:`at` of k samples in one closed-form call (the gaps placed per sample)."""
        fold = np.asarray(fold, dtype=float).reshape(-1, len(self.rs.names))
        if not len(fold):
            return fold.copy()
        g = np.array([self.gaps(f) for f in fold])
        return np.asarray(forward(self.n, self.pattern, g, "free").fold)

    def distance(self, fold: Array) -> float:
        return float(distance_to_branch(self.n, self.pattern, self.gaps(fold), fold))

    def refit(self, fold: Array, loop: Array) -> tuple[Array, Array]:
        """The closed form (k, C) at the gaps that fit each sample's ``fold`` (k, C) best,
        where they lie within GAP_UNCERTAINTY x its ``loop`` (k,) [plate sides] of those its
        fold angles place (NaN rows elsewhere), and their shifts (k,) [rad]
        (:func:`~origami_sim.kinematics.lattice.compare.error_within_uncertainty`'s rule for
        the lattice's own runs), all samples in one batched fit."""
        fold = np.asarray(fold, dtype=float).reshape(-1, len(self.rs.names))
        g0 = np.array([self.gaps(f) for f in fold]).reshape(len(fold), -1)
        g, err = fit_gaps_many(self.n, self.pattern, g0, fold)
        shift = np.abs(g - g0).max(axis=1, initial=0.0)
        ok = np.isfinite(err) & (shift <= GAP_UNCERTAINTY * np.asarray(loop, dtype=float))
        out = np.full(fold.shape, np.nan)
        if ok.any():
            st = forward(self.n, self.pattern, g[ok], "free")
            out[ok] = st.fold
        return out, np.where(ok, shift, 0.0)
