"""What the MJCF builder needs to know about a mechanism: :class:`SheetDescription`, from any
crease pattern's :class:`~origami_sim.kinematics.folding.SheetMechanism` (:func:`from_sheet`).

The n² lattice is one producer among others: :func:`from_lattice` is its sheet through
:func:`~origami_sim.kinematics.mechanism.mechanism_of` (its pivots as the drive, its own home)
and :func:`from_sheet`, the description every lattice run and env builds. (The lattice's own
``ModelDescription`` and builder, a second route to the same mechanism, are gone in 0.2.)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from origami_sim.kinematics.contact import DEFAULT_FOLD_LIMIT
from origami_sim.kinematics.folding import HOME_FOLD, SheetMechanism
from origami_sim.kinematics.mechanism import lattice_mechanism_of
from origami_sim.patterns.trilattice import (
    Drive,
)

Array = NDArray[np.float64]


def from_lattice(
    n: int, pattern: int = 0, drive: Drive = "symmetric", fold_limit: float = DEFAULT_FOLD_LIMIT
) -> SheetDescription:
    """The n²-plate mechanism on the branch of ``pattern``, as the one model builder takes it:
    the lattice's sheet driven by its pivots (``drive`` "symmetric": coupled, one servo;
    "free": one servo per pivot), the plates' crease limit ``fold_limit`` [rad], at the
    lattice's home (θ = 58°)."""
    return from_sheet(lattice_mechanism_of(n, pattern, fold_limit, drive))


@dataclass(frozen=True, eq=False)
class SheetDescription:
    """What the MJCF builder needs for a crease pattern of polygonal plates (any sheet).

    Attributes:
        mechanism: the pattern with its branch, drive and path (kinematic reference).
        unit: file length units per plate side (the median crease length): the model is built
            in plate sides, times ``Physical.side`` in metres.
        vertices: (V, 3) flat vertex positions [plate sides], z = 0.
        home_t: fold parameter of the home state.
        home_fold: (C,) fold angles at home [rad].
        motion: (k, V, 3) states along the path from home to its end [plate sides].
        label: human name of the model.
        fold_limit: the plates' crease limit [rad].
    """

    mechanism: SheetMechanism
    unit: float
    vertices: Array
    home_t: float
    home_fold: Array
    motion: Array
    label: str
    fold_limit: float = DEFAULT_FOLD_LIMIT

    @property
    def fixed_plate(self) -> int:
        return self.mechanism.rigid.root

    @property
    def n_plates(self) -> int:
        return self.mechanism.rigid.n_plates


def from_sheet(mech: SheetMechanism, home_fold: float | None = None) -> SheetDescription:
    """The description of a crease pattern at home: its largest fold ``home_fold`` [rad]
    (default: the producer's home, :attr:`SheetMechanism.home_peak`, else HOME_FOLD; or a
    quarter of the motion, if that ends sooner)."""
    if home_fold is None:
        home_fold = HOME_FOLD if mech.home_peak is None else mech.home_peak
    from origami_sim.kinematics import rigid

    rs = mech.rigid
    X = rs.vertices3
    lengths = np.linalg.norm(X[rs.crease_ends[:, 1]] - X[rs.crease_ends[:, 0]], axis=1)
    unit = float(np.median(lengths))
    path = mech.path
    peak = np.abs(path.fold).max(axis=1)
    # The fold parameter where the largest crease reaches home_fold (the path is monotone
    # in the driving creases: interpolated, then refined on the branch).
    t_end = path.end_t
    if peak[-1] > home_fold:
        t_home, fold = _home_on_path(mech, peak, home_fold)
    else:
        t_home = 0.25 * t_end
        fold = mech.at(t_home)
    ts = np.linspace(t_home, t_end, 13)
    motion = np.array([rigid.positions(rs, mech.at(float(t))) for t in ts]) / unit
    return SheetDescription(
        mechanism=mech,
        unit=unit,
        vertices=X / unit,
        home_t=t_home,
        home_fold=fold,
        motion=motion,
        label=mech.sheet.title or "crease pattern",
        fold_limit=mech.fold_limit,
    )


def _home_on_path(mech: SheetMechanism, peak: Array, home_fold: float) -> tuple[float, Array]:
    """(t, state) where the branch's largest |fold angle| is ``home_fold`` [rad]: the path's
    interpolation, refined by secant steps on exact states (the lattice's home is then
    θ = 58.000°, not the 57.994° a linear interpolation between path points gave)."""
    path = mech.path
    t = float(np.interp(home_fold, peak, path.t))
    k = int(np.clip(np.searchsorted(path.t, t), 1, len(path.t) - 1))
    ta, fa = float(path.t[k - 1]), float(peak[k - 1]) - home_fold
    fold = mech.at(t)
    for _ in range(4):
        f = float(np.abs(fold).max()) - home_fold
        if abs(f) < 1e-12 or f == fa:
            break
        t, ta, fa = t - f * (t - ta) / (f - fa), t, f
        fold = mech.at(t)
    return t, fold
