"""Kinematic references: what a simulated fold is checked against, behind one protocol.

A simulation measures every crease's fold angle from the plates' poses; a reference answers
with the fold angles of its branch at the drive those measurements reached (its own reading
of the drive: the path follower's driving creases, the lattice's pivot gaps) and how far the
measured state is from the branch. The simulation (:mod:`origami_sim.sim.sheet`) asks only
this protocol, so a producer plugs its own independent reference in (the n² lattice's closed
form: :class:`origami_sim.kinematics.lattice.reference.ClosedFormReference`) and every other
pattern is checked against the path follower (:class:`PathReference`).

Pure NumPy/SciPy (no mujoco).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol

import numpy as np
from numpy.typing import NDArray

from origami_sim.angles import max_angle_dist

if TYPE_CHECKING:  # typing only: folding imports this module
    from origami_sim.kinematics.folding import SheetMechanism

Array = NDArray[np.float64]


class FoldReference(Protocol):
    """An independent kinematic solution of a sheet's branch, asked sample by sample.

    Attributes:
        label: what it is, for summaries and messages ("path follower", "closed form").
    """

    label: str

    def at(self, fold: Array) -> Array | None:
        """(C,) the branch's fold angles [rad] at the drive the measured fold angles ``fold``
        (C,) [rad] reached, in the sheet's crease order, or None where the branch has no
        state there. Called with successive samples of one run (a reference may start each
        solve from the last)."""
        ...

    def distance(self, fold: Array) -> float:
        """An upper bound of the measured state's distance to the branch [rad] (max over
        creases; inf where there is no state to compare with)."""
        ...


class PathReference:
    """The path follower as a reference: Newton on the vertex closure conditions with the
    driving creases at their measured angles (:meth:`SheetMechanism.reference`), each solve
    started from the secant of the last two answers (samples are dense: one Newton step then
    closes the vertices, against two or three from the last answer alone)."""

    label = "path follower"

    def __init__(self, mech: SheetMechanism, home: Array | None = None) -> None:
        self.mech = mech
        self.D = mech.drive.creases
        self._last: Array | None = home
        self._before: Array | None = None  # the answer before the last
        self._cache: tuple[bytes, Array | None] | None = None

    def at(self, fold: Array) -> Array | None:
        drive = np.asarray(fold, dtype=float)[self.D]
        key = drive.tobytes()
        if self._cache is not None and self._cache[0] == key:
            return self._cache[1]
        ref = self.mech.reference(drive, self._guess(drive))
        if ref is None and self._last is not None:
            ref = self.mech.reference(drive)  # from the nearest path point instead
        self._before = None if ref is None else self._last
        self._last = ref
        self._cache = (key, ref)
        return ref

    def _guess(self, drive: Array) -> Array | None:
        """Newton's start: the secant through the last two answers, projected onto the
        drive's step, else the last answer. (An answer holds its driving creases at their
        measured values: its drive is ref[D].)"""
        last, before = self._last, self._before
        if before is None or last is None:
            return last
        step = last[self.D] - before[self.D]
        norm = float(step @ step)
        if norm <= 0.0:
            return last
        return last + float((drive - last[self.D]) @ step) / norm * (last - before)

    def distance(self, fold: Array) -> float:
        ref = self.at(fold)
        return np.inf if ref is None else max_angle_dist(fold, ref)
