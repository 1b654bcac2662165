"""Kinematic references: what a simulated fold is checked against, behind one protocol.

A simulation measures every crease's fold angle from the plates' poses; a reference answers
with the fold angles of its branch at the drive those measurements reached (its own reading
of the drive: the path follower's driving creases, the lattice's pivot gaps) and how far the
measured state is from the branch. The simulation (:mod:`origami_sim.sim.sheet`) asks only
this protocol, so a producer plugs its own independent reference in (the n² lattice's closed
form: :class:`origami_sim.kinematics.lattice.reference.ClosedFormReference`) and every other
pattern is checked against the path follower
(:class:`origami_sim.kinematics.folding.PathReference`).

Pure NumPy/SciPy (no mujoco).
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


class FoldReference(Protocol):
    """An independent kinematic solution of a sheet's branch, asked sample by sample.

    Attributes:
        label: what it is, for summaries and messages ("path follower", "closed form").
        batched: see below.
    """

    label: str
    #: Whether :meth:`at_all` is cheaper than :meth:`at` sample by sample: the simulation
    #: then asks it after the run, and in the loop only where its branch check needs it.
    batched: bool

    def at(self, fold: Array) -> Array | None:
        """(C,) the branch's fold angles [rad] at the drive the measured fold angles ``fold``
        (C,) [rad] reached, in the sheet's crease order, or None where the branch has no
        state there. Called with successive samples of one run (a reference may start each
        solve from the last)."""
        ...

    def at_all(self, fold: Array) -> Array:
        """(k, C) :meth:`at` of k samples' fold angles ``fold`` (k, C) [rad], NaN rows where
        the branch has no state (asked once after a run: a reference may batch them)."""
        ...

    def distance(self, fold: Array) -> float:
        """An upper bound of the measured state's distance to the branch [rad] (max over
        creases; inf where there is no state to compare with)."""
        ...

    def refit(self, fold: Array, loop: Array) -> tuple[Array, Array]:
        """The branch's fold angles (k, C) [rad] at the drive, within the measurement's own
        uncertainty (a multiple of its loop gap ``loop`` (k,) [plate sides]) of the one each
        sample's fold angles ``fold`` (k, C) reached, that fits them best, and how far that
        drive is from the measured one (k,) [rad]; NaN rows where the reference does not
        refit (its reading of the drive is exact) or no drive within the uncertainty has a
        state. The simulation asks it after the run for the samples whose error at the
        measured drive is large against the cross-check's tolerance: where the drive is ill
        conditioned (the n² lattice near flat at large n), that error is the drive's
        conditioning, not the physics'."""
        ...
