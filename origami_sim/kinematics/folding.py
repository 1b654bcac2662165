"""A crease pattern as a mechanism: its branch, drive and path, and the analysis of
``origami-sim analyze --fold``.

:class:`SheetMechanism` bundles what every consumer of a non-lattice pattern needs, computed
once: the rigid-folding model (:mod:`origami_sim.kinematics.rigid`), the branch of its M/V
assignment, the drive (the default, or driving creases the user names) and the path along it
to the end of the motion. It is also the kinematic reference of the simulation:
:meth:`SheetMechanism.reference` gives every crease's fold angle at measured driving-crease
angles (Newton on the closure conditions from the nearest path point), and
:meth:`SheetMechanism.at` the state at a fold parameter.

Pure NumPy/SciPy (no mujoco).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray

from origami_sim.angles import max_angle_dist
from origami_sim.errors import OrigamiError
from origami_sim.kinematics import rigid as kin
from origami_sim.kinematics.contact import DEFAULT_FOLD_LIMIT
from origami_sim.kinematics.reference import FoldReference
from origami_sim.patterns.sheet import Sheet

#: Runs start this folded from flat [rad]: the largest crease's fold at a crease pattern's
#: home, the pivot gaps' fold from flat at the n² lattice's (or less where the motion is
#: shorter). A producer may declare its own home (:attr:`SheetMechanism.home_peak`).
HOME_FOLD = math.radians(2.0)

Array = NDArray[np.float64]


def parse_drive_creases(text: str) -> dict[str, float]:
    """``NAME=DEG,NAME=DEG`` -> {name: target [rad]} (one-line errors; a target of 0 is no
    drive)."""
    return {k: math.radians(v) for k, v in parse_named_angles(text, "--drive-crease").items()}


def parse_named_angles(text: str, option: str, zero: bool = False) -> dict[str, float]:
    """``NAME=DEG,NAME=DEG`` -> {name: angle [deg]} in [-180, 180] (0 too where ``zero``),
    or a one-line error naming ``option``."""
    out: dict[str, float] = {}
    for part in text.split(","):
        name, eq, value = part.strip().partition("=")
        if not eq or not name:
            raise OrigamiError(
                f"{option} takes NAME=DEG[,NAME=DEG...], e.g. e12=90; got {part.strip()!r}"
            )
        try:
            deg = float(value)
        except ValueError:
            raise OrigamiError(f"{option} {name}: {value!r} is not a number") from None
        if not (math.isfinite(deg) and abs(deg) <= 180 and (zero or deg != 0)):
            raise OrigamiError(
                f"{option} {name}: target must be in [-180, 180] degrees"
                + ("" if zero else " and not 0")
                + f", got {value}"
            )
        if name in out:
            raise OrigamiError(f"{option} names {name} twice")
        out[name] = deg
    return out


@dataclass(eq=False)
class SheetMechanism:
    """A crease pattern on the branch of its assignment, with a drive and its path.

    Attributes:
        sheet: the crease pattern.
        rigid: its rigid-folding model.
        seed: the branch state near flat.
        drive: driving creases and targets.
        path: the followed branch (fold parameter t, fold angles).
        fold_limit: the plates' crease limit [rad].
        independent: the producer's own reference (the lattice's closed form), made for a
            run from the rigid model; None: runs are checked against the path follower.
        home_peak: the producer's home as the largest |fold angle| there [rad] (the
            lattice's own home); None: :data:`HOME_FOLD`.
    """

    sheet: Sheet
    rigid: kin.RigidSheet
    seed: kin.Seed
    drive: kin.SheetDrive
    path: kin.SheetPath
    fold_limit: float
    independent: Callable[[kin.RigidSheet], FoldReference] | None = field(default=None, repr=False)
    home_peak: float | None = None
    _dof: dict[str, int | None] = field(default_factory=dict, repr=False)

    @classmethod
    def build(
        cls,
        sheet: Sheet,
        fold_limit: float = DEFAULT_FOLD_LIMIT,
        drive_creases: dict[str, float] | None = None,
        *,
        start: Array | None = None,
        independent: Callable[[kin.RigidSheet], FoldReference] | None = None,
        drive: Callable[[kin.RigidSheet], kin.SheetDrive] | None = None,
        cross_flat: bool = False,
    ) -> SheetMechanism:
        """Model, branch, drive and path (raises NotRigidlyFoldable, OrigamiError).

        ``start``: (C,) a state near flat that the producer hands the branch search (its
        magnitudes and signs; the lattice's own), tried first. ``independent``: the
        producer's reference (:attr:`independent`). ``drive``: the producer's own drive of
        its rigid model (the lattice's coupled pivots), taken where the user names no
        driving creases. ``cross_flat``: creases may pass flat along the branch
        (:func:`~origami_sim.kinematics.rigid.follow`)."""
        if drive is not None and drive_creases is None:
            mech = cls._build_driven(sheet, fold_limit, drive, start, cross_flat)
        else:
            mech = cls._build(sheet, fold_limit, drive_creases, start)
        mech.independent = independent
        return mech

    @classmethod
    def _build_driven(
        cls,
        sheet: Sheet,
        fold_limit: float,
        drive: Callable[[kin.RigidSheet], kin.SheetDrive],
        start: Array | None,
        cross_flat: bool,
    ) -> SheetMechanism:
        """The mechanism on a producer's drive: its branch from ``start`` and its path."""
        rs = kin.rigid_sheet(sheet)
        seed = kin.find_branch(rs, start=start)
        dr = drive(rs)
        path = kin.follow(rs, drive=dr, seed=seed, fold_limit=fold_limit, cross_flat=cross_flat)
        return cls(sheet, rs, path.seed, dr, path, fold_limit)

    def make_reference(self, home: Array | None = None) -> FoldReference:
        """A fresh reference for one run: the producer's own where it has one, else the path
        follower (its first solve starting from ``home``, (C,) [rad])."""
        if self.independent is not None:
            return self.independent(self.rigid)
        return PathReference(self, home)

    @classmethod
    def _build(
        cls,
        sheet: Sheet,
        fold_limit: float,
        drive_creases: dict[str, float] | None,
        start: Array | None,
    ) -> SheetMechanism:
        rs = kin.rigid_sheet(sheet)
        seed = kin.find_branch(rs, start=start)
        # A seed reached from the file's folded state along a curve (no straight drive keeps
        # every sign there) is driven back along that curve to the file's state.
        curved = kin.curve_drive(rs, seed) if drive_creases is None else None
        if curved is not None:
            path = kin.follow(rs, drive=curved, seed=seed, fold_limit=fold_limit)
            return cls(sheet, rs, path.seed, curved, path, fold_limit)
        drive = (
            kin.default_drive(rs, seed)
            if drive_creases is None
            else kin.user_drive(rs, seed, drive_creases)
        )
        try:
            path = kin.follow(rs, drive=drive, seed=seed, fold_limit=fold_limit)
        except kin.NotRigidlyFoldable:
            if drive.source != "file":
                raise
            # The seed folds every crease with its sign, but no state near flat lies on the
            # straight line of driving creases to the file's targets with those signs (a
            # multi-DOF sheet whose motion to its folded state curves in the driving creases:
            # the n = 6 lattice, patterns 13 and 18). Drive along a curve from the file's
            # state back to flat, where one keeps every sign; else the branch's own direction.
            back = kin.curve_seed(rs) if seed.curve is None else None  # else: tried above
            curved = kin.curve_drive(rs, back) if back is not None else None
            if curved is not None and back is not None:
                path = kin.follow(rs, drive=curved, seed=back, fold_limit=fold_limit)
                return cls(sheet, rs, path.seed, curved, path, fold_limit)
            drive = kin.branch_drive(
                seed,
                drive.creases,
                "no state near flat on the driving creases' straight line to the file's "
                "targets (edges_foldAngle) folds every crease with its sign; the drive follows "
                "the branch's own direction instead, which need not reach the file's state",
            )
            path = kin.follow(rs, drive=drive, seed=seed, fold_limit=fold_limit)
        return cls(sheet, rs, path.seed, drive, path, fold_limit)

    @property
    def names(self) -> tuple[str, ...]:
        return self.rigid.names

    @property
    def driving_names(self) -> tuple[str, ...]:
        """A name per drive coordinate: the driving creases', or the pivots'."""
        return self.drive.labels(self.rigid)

    @cached_property
    def path_drive(self) -> Array:
        """(k, d) the drive's coordinates at every path point [rad]."""
        return np.array([self.drive.read(self.rigid, x) for x in self.path.fold])

    def producer_keys(self) -> dict[str, Any]:
        """What the summaries say of the producer where one made the sheet (the n² lattice's
        ``n`` and folding-pattern index ``pattern``:
        :meth:`~origami_sim.patterns.sheet.PatternSource.summary_keys`) and, for a pivot
        drive, ``drive``: "symmetric" (coupled gaps, the lattice's) or "free"."""
        out = {} if self.sheet.source is None else dict(self.sheet.source.summary_keys())
        if self.drive.pivots is not None:
            out["drive"] = "symmetric" if self.drive.coupled else "free"
        return out

    def dof(self) -> dict[str, int | None]:
        """DOF at the flat state and at the path's middle (a folded state)."""
        if not self._dof:
            C = self.rigid.n_creases
            flat = kin.dof(self.rigid, np.zeros(C))
            mid = self.path.fold[len(self.path.t) // 2]
            folded = kin.dof(self.rigid, mid) if len(self.path.t) > 1 else None
            self._dof.update(flat=flat, folded=folded)
        return self._dof

    def at(self, t: float) -> Array:
        """(C,) fold angles [rad] at fold parameter t in [t_seed, end]."""
        ts = self.path.t
        if not (0.0 <= t <= ts[-1] + 1e-12):
            raise OrigamiError(f"fold parameter {t:g} is outside the motion [0, {ts[-1]:.4g}]")
        if t == 0.0:
            return np.zeros(self.rigid.n_creases)
        if t < ts[0]:  # between flat and the seed: the branch scaled down is close to it
            guess = self.path.fold[0] * (t / ts[0])
        else:
            k = int(np.clip(np.searchsorted(ts, t), 1, len(ts) - 1))
            w = (t - ts[k - 1]) / max(ts[k] - ts[k - 1], 1e-300)
            guess = (1 - w) * self.path.fold[k - 1] + w * self.path.fold[k]
        x = kin.reference_at(self.rigid, self.drive, self.drive.at(t), guess)
        if x is None:  # pragma: no cover - the path holds it
            raise OrigamiError(f"no state of the branch at fold parameter {t:g}")
        return x

    def reference(self, driving: Array, guess: Array | None = None) -> Array | None:
        """(C,) the branch's fold angles with the drive's coordinates at ``driving`` (d,)
        [rad] (the driving creases', or a pivot drive's gap closings), or None where the
        branch has no such state."""
        driving = np.asarray(driving, dtype=float)
        if guess is None:
            # The nearest path point in the drive's coordinates.
            d = np.linalg.norm(self.path_drive - driving, axis=1)
            guess = self.path.fold[int(np.argmin(d))]
        return kin.reference_at(self.rigid, self.drive, driving, guess)

    def summary(self) -> dict[str, Any]:
        """JSON-ready analysis (``origami-sim analyze --fold F --json``)."""
        rs = self.rigid
        d = self.dof()
        p = self.path
        return {
            "title": self.sheet.title,
            "vertices": len(self.sheet.vertices),
            "interior_vertices": len(rs.interior),
            "faces": len(self.sheet.faces),
            "plates": rs.n_plates,
            "creases": rs.n_creases,
            "dof": {"flat": d["flat"], "folded": d["folded"]},
            "flat_singular": d["folded"] is not None and d["flat"] != d["folded"],
            "rigidly_foldable": True,
            "drive": {
                "kind": "creases" if self.drive.pivots is None else "pivots",
                "coupled": self.drive.coupled,
                "creases": list(self.driving_names),
                "targets_deg": [math.degrees(float(v)) for v in self.drive.targets],
                "source": self.drive.source,
                "note": self.drive.note or None,
                # A curved drive's corners: fold parameter and the driving creases' values.
                "waypoints": None
                if self.drive.via_t is None or self.drive.via is None
                else [
                    {"fold": float(t), "deg": [math.degrees(float(v)) for v in w]}
                    for t, w in zip(self.drive.via_t, self.drive.via, strict=True)
                ],
            },
            "range": {
                "end_reason": p.end_reason,
                "end_fold": p.end_t,
                "end_detail": p.end_detail,
                "max_fold_angle_deg": math.degrees(float(np.abs(p.fold[-1]).max())),
            },
            "fold_limit_deg": math.degrees(self.fold_limit),
            "closure_error": max(
                kin.closure_error(rs, x) for x in p.fold[:: max(1, len(p.t) // 8)]
            ),
        }


class PathReference:
    """The path follower as a reference: Newton on the vertex closure conditions with the
    driving creases at their measured angles (:meth:`SheetMechanism.reference`), each solve
    started from the secant of the last two answers (samples are dense: one Newton step then
    closes the vertices, against two or three from the last answer alone)."""

    label = "path follower"
    #: Each solve starts from the last: asked sample by sample, during the run.
    batched = False

    def __init__(self, mech: SheetMechanism, home: Array | None = None) -> None:
        self.mech = mech
        self.drive, self.rs = mech.drive, mech.rigid
        self._last: Array | None = home
        self._before: Array | None = None  # the answer before the last
        self._cache: tuple[bytes, Array | None] | None = None

    def at(self, fold: Array) -> Array | None:
        drive = self.drive.read(self.rs, np.asarray(fold, dtype=float))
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
        drive's step, else the last answer. (An answer holds the drive at its measured
        values: its drive coordinates are the measured ones.)"""
        last, before = self._last, self._before
        if before is None or last is None:
            return last
        at_last = self.drive.read(self.rs, last)
        step = at_last - self.drive.read(self.rs, before)
        norm = float(step @ step)
        if norm <= 0.0:
            return last
        return last + float((drive - at_last) @ step) / norm * (last - before)

    def distance(self, fold: Array) -> float:
        ref = self.at(fold)
        return np.inf if ref is None else max_angle_dist(fold, ref)

    def at_all(self, fold: Array) -> Array:
        # In order: each solve starts from the secant of the last two answers.
        rows = [self.at(f) for f in np.asarray(fold, dtype=float)]
        return np.array(
            [np.full(len(f), np.nan) if r is None else r for f, r in zip(fold, rows, strict=True)]
        ).reshape(np.shape(fold))

    def refit(self, fold: Array, loop: Array) -> tuple[Array, Array]:
        # The driving creases are read from the fold angles themselves: no uncertainty.
        return np.full(np.shape(fold), np.nan), np.zeros(len(fold))


def not_foldable_summary(sheet: Sheet, err: kin.NotRigidlyFoldable) -> dict[str, Any]:
    """What ``analyze --json`` reports for a pattern with no rigid motion of its assignment."""
    rs = kin.rigid_sheet(sheet)
    return {
        "title": sheet.title,
        "vertices": len(sheet.vertices),
        "interior_vertices": len(rs.interior),
        "faces": len(sheet.faces),
        "plates": rs.n_plates,
        "creases": rs.n_creases,
        "dof": {"flat": kin.dof(rs, np.zeros(rs.n_creases)), "folded": None},
        "flat_singular": None,
        "rigidly_foldable": False,
        "reason": str(err),
        "drive": None,
        "range": {"end_reason": None, "end_fold": None},
    }
