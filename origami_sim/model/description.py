"""What the MJCF builder needs to know about a mechanism, independent of the n² lattice.

A :class:`ModelDescription` is plain data (pure NumPy, no mujoco): the crease pattern, which
plate is welded to the world, the in-plane pivots (hinges about the plane normal at a vertex
between two plates), which pivot hangs from the world when no plate is held, the driven pivots
and their coupling, the M/V assignment, and a folded "home" state that closes every loop. The
n²-plate mechanism is one producer (:func:`from_lattice`); crease patterns read from FOLD files
can be another.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from origami_sim.errors import OrigamiError
from origami_sim.kinematics.contact import DEFAULT_FOLD_LIMIT
from origami_sim.kinematics.folding import HOME_FOLD, SheetMechanism
from origami_sim.kinematics.lattice.forward import forward
from origami_sim.kinematics.lattice.interference import folding_range, home_theta
from origami_sim.patterns.triangulated import CreasePattern
from origami_sim.patterns.trilattice import THETA_FLAT, Drive, check_drive, lattice

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Pivot:
    """An in-plane hinge about +z at ``vertex`` between plates ``left`` and ``right``.

    Its coordinate is the gap angle ∠(a, vertex, b) between the left plate's edge to ``a`` and
    the right plate's edge to ``b`` (``flat_gap`` in the flat sheet); closing the gap turns the
    right plate counter-clockwise relative to the left one by flat_gap - gap.
    """

    vertex: int
    left: int
    right: int
    a: int
    b: int
    flat_gap: float
    name: str


@dataclass(frozen=True, eq=False)
class ModelDescription:
    """Everything the MJCF builder needs.

    Attributes:
        pattern: vertices, plates and creases (flat, plate sides).
        fixed_plate: plate welded to the world, or None (then ``root_pivot`` hangs from it).
        pivots: in-plane hinges.
        root_pivot: index into ``pivots`` of the pivot held in the world when no plate is.
        driven: indices into ``pivots`` of the actuated pivots.
        coupled: True: one actuator on ``driven[0]``, every other pivot equal to it
            (symmetric drive); False: one actuator per driven pivot.
        mv: (C,) mountain (-1) / valley (+1) assignment.
        home_positions: (V, 3) a folded state on the branch that closes every loop.
        home_gaps: (P,) pivot gaps at home [rad].
        gap_range: (lo, hi) range of the driving angle [rad].
        lock: drive angle at which the branch locks [rad], if it does (symmetric drive).
        label: human name of the mechanism.
        fold_limit: largest |fold angle| the plates allow [rad], which ``gap_range`` respects.
        motion: (k, V, 3) states along the branch from home to the range end [plate sides]
            (the cameras and the floor are fitted to them).
    """

    pattern: CreasePattern
    fixed_plate: int | None
    pivots: tuple[Pivot, ...]
    root_pivot: int | None
    driven: tuple[int, ...]
    coupled: bool
    mv: NDArray[np.int8]
    home_positions: Array
    home_gaps: Array
    gap_range: tuple[float, float]
    lock: float | None
    label: str
    fold_limit: float = DEFAULT_FOLD_LIMIT
    motion: Array | None = None


def from_lattice(
    n: int,
    pattern: int = 0,
    drive: Drive = "symmetric",
    home_fold: float = HOME_FOLD,
    fold_limit: float = DEFAULT_FOLD_LIMIT,
) -> ModelDescription:
    """The n²-plate mechanism on the branch of ``pattern``, ready for the MJCF builder.

    ``fold_limit`` [rad] is the plates' crease limit (``Physical.fold_limit``): the folding
    range, and so the drive's range, ends where a crease reaches it.
    """
    lat = lattice(n)
    drive = check_drive(drive)
    cp = lat.crease_pattern
    pivots = tuple(
        Pivot(
            vertex=int(lat.pivots[k - 1]),
            left=k - 1,
            right=k,
            a=lat.node(1, k - 1),
            b=lat.node(1, k),
            flat_gap=THETA_FLAT,
            name=lat.vertex_names[int(lat.pivots[k - 1])],
        )
        for k in range(1, n)
    )
    rng = folding_range(n, pattern, fold_limit=fold_limit) if n > 1 else None
    end = rng.end if rng is not None else 0.0
    theta = home_theta(end, home_fold) if n > 1 else THETA_FLAT
    state = forward(n, pattern, theta)
    if not state.exists[0]:  # pragma: no cover - the range check above prevents it
        raise OrigamiError(f"no home state for n = {n}, pattern {pattern}")
    motion = forward(n, pattern, np.linspace(theta, end, 13)).positions if n > 1 else None
    if motion is not None:
        motion = motion[np.isfinite(motion).all(axis=(1, 2))]
    return ModelDescription(
        pattern=cp,
        fixed_plate=lat.fixed_plate,
        pivots=pivots,
        root_pivot=None if n % 2 else n // 2 - 1,
        driven=(0,) if drive == "symmetric" else tuple(range(n - 1)),
        coupled=drive == "symmetric",
        mv=lat.mv_assignment(pattern),
        home_positions=state.positions[0],
        home_gaps=state.gaps[0],
        gap_range=(end, THETA_FLAT),
        lock=None if rng is None else rng.lock,
        label=f"{n * n}-plate mechanism, pattern {pattern}, {drive} drive",
        fold_limit=fold_limit,
        motion=motion,
    )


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
