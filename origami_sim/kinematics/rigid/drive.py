"""What a drive is: a branch's seed (:class:`Seed`), the driving creases and their directions
(:class:`SheetDrive`, straight or through waypoints), a followed path (:class:`SheetPath`),
and the sign tests on fold angles that the branch search and the follower share."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from origami_sim.kinematics.rigid.pivots import Pivots, gap_closing
from origami_sim.kinematics.rigid.structure import Array, RigidSheet

#: Fold scale of the branch seed [rad] (geometric mean of the assigned |fold angles|).
SEED_EPS = 1e-2

#: A seed crease smaller than this fraction of the largest stays flat: not a fold of its sign.
SEED_FLAT = 1e-3

#: ... and no seed crease may exceed SEED_SPAN·SEED_EPS (the seed stays near flat).
SEED_SPAN = 20.0


@dataclass(frozen=True)
class Seed:
    """A state on the assignment's branch near flat.

    Attributes:
        fold: (C,) fold angles [rad].
        residual: closure error there.
        curve: (K, C) exact states from this seed to the file's folded state, where the seed
            was reached from that state along a curve (:func:`_descend_curved`), else None.
    """

    fold: Array
    residual: float
    curve: Array | None = None


def _signs_ok(rs: RigidSheet, rho: Array, eps: float) -> bool:
    """Near flat, and every assigned crease folded with its sign (not relatively flat)."""
    signed = rs.mv != 0
    peak = float(np.abs(rho).max())
    return bool(
        peak <= SEED_SPAN * eps
        and (~signed | ((np.sign(rho) == rs.mv) & (np.abs(rho) > SEED_FLAT * peak))).all()
    )


def _against(rs: RigidSheet, rho: Array) -> NDArray[np.intp]:
    """Assigned creases folded against their assignment (or flat) in ``rho``."""
    return np.nonzero((rs.mv != 0) & (np.sign(rho) != rs.mv))[0]


@dataclass(frozen=True)
class SheetDrive:
    """Driving creases and their values along the fold parameter t in [0, 1]: ρ_D(t) =
    t·targets, or, with waypoints, the polyline from flat through ``via`` at ``via_t`` to the
    targets at t = 1 (past t = 1, on along the last segment).

    A *pivot drive* (``pivots`` set, ``creases`` empty) drives pivot gaps instead of creases:
    its coordinates are how far each gap has closed from flat, δ (:mod:`.pivots`), moving as
    δ(t) = t·targets; equal targets couple the gaps (the n² lattice's symmetric drive, every
    gap at θ = 60° - δ). :meth:`read` gives any drive's coordinates of a state.

    Attributes:
        creases: (d,) crease indices (empty for a pivot drive).
        targets: (d,) target fold angles [rad], the driving creases' values at t = 1.
        source: "file" (edges_foldAngle), "user" (--drive-crease), "branch" (the seed's
            direction, the largest reaching 180°) or "pivots" (a producer's pivot drive).
        note: why this drive, where it is not the documented default (else "").
        via_t: (K,) fold parameters of the waypoints, increasing in (0, 1), or None.
        via: (K, d) the driving creases' values there [rad], or None.
        pivots: the driven pivots of a pivot drive, else None.
        coupled: a pivot drive whose gaps stay equal (equal targets: one servo in MuJoCo,
            the others coupled to it, as the lattice's symmetric drive).
    """

    creases: NDArray[np.intp]
    targets: Array
    source: str
    note: str = ""
    via_t: Array | None = None
    via: Array | None = None
    pivots: Pivots | None = None
    coupled: bool = False

    @property
    def size(self) -> int:
        """d, the number of drive coordinates."""
        return len(self.targets)

    def read(self, rs: RigidSheet, rho: Array) -> Array:
        """(d,) the drive's coordinates of the state ``rho`` (C,) [rad]: the driving creases'
        fold angles, or the pivots' gap closings δ."""
        if self.pivots is not None:
            return gap_closing(rs, rho, self.pivots)
        return np.asarray(np.asarray(rho)[self.creases])

    @property
    def n_controls(self) -> int:
        """A, the servos that move the drive: one for a coupled drive, else one per
        coordinate."""
        return 1 if self.coupled else self.size

    @property
    def control_map(self) -> Array:
        """(d, A) the drive's coordinates per unit of each control: the identity, or for a
        coupled drive the column of target ratios (the first coordinate is the control)."""
        if self.coupled:
            return np.asarray(self.targets / self.targets[0])[:, None]
        return np.eye(self.size)

    def controls(self, values: Array) -> Array:
        """(A,) the controls of drive coordinates ``values`` (d,): all of them, or the first
        of a coupled drive's."""
        v = np.asarray(values, dtype=float)
        return v[:1].copy() if self.coupled else v

    def describe(self, rs: RigidSheet, values: Array, k: int = 0) -> str:
        """Drive coordinate ``k`` of ``values`` (d,) for people: ``J-G = 34.00°`` for a
        driving crease, ``the gap at v1 = 26.00°`` for a pivot, ``θ ≈ 26.00°`` for coupled
        pivots (their mean gap: the lattice's driving angle)."""
        v = float(np.asarray(values)[k])
        if self.pivots is not None and self.coupled:
            gap = float(np.mean(self.pivots.flat - np.asarray(values, dtype=float)))
            return f"θ ≈ {math.degrees(gap):.2f}°"
        if self.pivots is not None:
            gap = float(self.pivots.flat[k]) - v
            return f"the gap at v{int(self.pivots.apex[k])} = {math.degrees(gap):.2f}°"
        return f"{rs.names[int(self.creases[k])]} = {math.degrees(v):.2f}°"

    def labels(self, rs: RigidSheet) -> tuple[str, ...]:
        """A name per drive coordinate: the driving creases', or ``pivot_v<apex>``."""
        if self.pivots is not None:
            return self.pivots.names()
        return tuple(rs.names[int(c)] for c in self.creases)

    @cached_property
    def _knots(self) -> tuple[Array, Array]:
        """(K + 2,) fold parameters and (K + 2, d) values of the polyline's corners."""
        d = self.size
        if self.via_t is None or self.via is None:
            return np.array([0.0, 1.0]), np.vstack([np.zeros(d), self.targets])
        return (
            np.concatenate([[0.0], self.via_t, [1.0]]),
            np.vstack([np.zeros(d), self.via, self.targets]),
        )

    def _segment(self, t: float) -> tuple[float, Array, Array]:
        """The segment from t on: its start's fold parameter and value, and its slope."""
        T, W = self._knots
        k = int(np.clip(np.searchsorted(T, t, side="right") - 1, 0, len(T) - 2))
        return float(T[k]), W[k], (W[k + 1] - W[k]) / (T[k + 1] - T[k])

    def at(self, t: float) -> Array:
        """(d,) the driving creases' values at fold parameter t [rad]."""
        if self.via_t is None:
            return np.asarray(t * self.targets)
        t0, w0, sl = self._segment(t)
        return np.asarray(w0 + (t - t0) * sl)

    def slope(self, t: float) -> Array:
        """(d,) dρ_D/dt on the segment from t on [rad per unit t]."""
        if self.via_t is None:
            return np.asarray(self.targets)
        return np.asarray(self._segment(t)[2])

    @property
    def first(self) -> Array:
        """(d,) direction of the drive out of flat (the first segment's slope)."""
        return self.slope(0.0)

    @property
    def speed(self) -> float:
        """The fastest driving crease's largest speed along the drive [rad per unit t]."""
        T, W = self._knots
        return float((np.abs(np.diff(W, axis=0)) / np.diff(T)[:, None]).max())

    def corners(self, lo: float, hi: float) -> Array:
        """Fold parameters in (lo, hi) where the drive turns (its waypoints)."""
        T, _ = self._knots
        return np.asarray(T[(T > lo) & (T < hi)])


def _pivots(N: Array, prefer: NDArray[np.bool_]) -> list[int]:
    """d rows of N (C, d) spanning its column space, largest first (pivoted Gram-Schmidt),
    from the preferred rows while they suffice."""
    A = N.T.copy()
    d = A.shape[0]
    picks: list[int] = []
    for _ in range(d):
        norms = np.linalg.norm(A, axis=0)
        cand = np.where(prefer, norms, -1.0)
        j = int(np.argmax(cand)) if cand.max() > 1e-6 * max(norms.max(), 1e-300) else -1
        if j < 0:
            j = int(np.argmax(norms))
        picks.append(j)
        q = A[:, j] / np.linalg.norm(A[:, j])
        A -= np.outer(q, q @ A)
    return picks


@dataclass(frozen=True)
class SheetPath:
    """A followed branch.

    Attributes:
        t: (k,) fold parameter of each point.
        fold: (k, C) fold angles [rad].
        drive: the drive.
        end_reason: one of END_REASONS.
        end_detail: a sentence.
        end_t: fold parameter where the motion ends.
        seed: the branch seed.
    """

    t: Array
    fold: Array
    drive: SheetDrive
    end_reason: str
    end_detail: str
    seed: Seed

    @property
    def end_t(self) -> float:
        return float(self.t[-1])
