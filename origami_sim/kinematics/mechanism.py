"""One entry from a crease pattern to its mechanism, where producers plug in.

:func:`mechanism_of` builds the :class:`~origami_sim.kinematics.folding.SheetMechanism` of any
:class:`~origami_sim.patterns.sheet.Sheet` (FOLD, SVG, a generator, the n² lattice) with what
its producer hands the generic kinematics: for the lattice's sheet its own drive (the pivots,
coupled: the paper's driving angle θ), its closed form as the runs' independent reference, its
own home (where the lattice's runs start) and its own near-flat state as the branch search's
start. This is the one module of the generic kinematics that may import a
producer's references (the rule in tests/test_imports.py); everything downstream asks it,
never a producer by name.

Pure NumPy/SciPy (no mujoco).
"""

from __future__ import annotations

import numpy as np

from origami_sim.kinematics.contact import DEFAULT_FOLD_LIMIT
from origami_sim.kinematics.folding import HOME_FOLD, SheetMechanism
from origami_sim.kinematics.lattice.reference import (
    ClosedFormReference,
    home_peak,
    lattice_source,
    near_flat_fold,
)
from origami_sim.kinematics.rigid import RigidSheet, SheetDrive, pivot_drive, sheet_pivots
from origami_sim.patterns.sheet import Sheet
from origami_sim.patterns.trilattice import (
    Drive,
    check_drive,
    check_n,
    check_pattern,
    lattice_sheet,
)


def mechanism_of(
    sheet: Sheet,
    fold_limit: float = DEFAULT_FOLD_LIMIT,
    drive_creases: dict[str, float] | None = None,
    coupled: bool = True,
) -> SheetMechanism:
    """The mechanism of ``sheet``: model, branch, drive, path and reference (raises
    NotRigidlyFoldable, OrigamiError as :meth:`SheetMechanism.build`). A producer that
    declares pivots (the lattice) is driven by them, ``coupled`` (one control: the symmetric
    drive) or not (one servo per pivot, equal targets: the lattice's free drive)."""
    if lattice_source(sheet) is not None:
        if drive_creases is None:
            # The lattice's own drive: its pivots, coupled (the paper's θ), from its own state
            # near flat, along its branch whatever a crease's sign does past flat (its
            # pattern is named by the signs out of flat): the closed form's motion exactly.
            mech = SheetMechanism.build(
                sheet,
                fold_limit,
                start=near_flat_fold(sheet),
                independent=ClosedFormReference,
                drive=pivot_drive if coupled else _free_pivots,
                cross_flat=True,
            )
        else:
            # Driving creases named by the user: a file with the folded state's angles keeps
            # the generic route to it (down from that state, along a curve where no straight
            # drive keeps the signs); without them the producer's own near-flat state is the
            # start (the n = 20 lattice's branches are not found from the assignment alone).
            own = bool(np.isfinite(sheet.fold_angle[sheet.creases]).all())
            mech = SheetMechanism.build(
                sheet,
                fold_limit,
                drive_creases,
                start=None if own else near_flat_fold(sheet),
                independent=ClosedFormReference,
            )
        # The lattice's home, by its own rule on the path's end (no second range search).
        mech.home_peak = home_peak(mech.rigid, mech.path.fold[-1], HOME_FOLD)
        return mech
    return SheetMechanism.build(sheet, fold_limit, drive_creases)


def lattice_mechanism_of(
    n: int, pattern: int = 0, fold_limit: float = DEFAULT_FOLD_LIMIT, drive: Drive = "symmetric"
) -> SheetMechanism:
    """The n² lattice's sheet as the one pipeline folds it (``simulate --plates``, the envs'
    ``plates=``, ``from_lattice``): its pivots as the drive, coupled for the "symmetric" drive
    (one servo, the paper's θ), one servo each for the "free" one; n, pattern and drive
    checked (one-line errors)."""
    n = check_n(n)
    sheet = lattice_sheet(n, check_pattern(n, pattern))
    return mechanism_of(sheet, fold_limit, coupled=check_drive(drive) == "symmetric")


def _free_pivots(rs: RigidSheet) -> SheetDrive:
    """Every pivot its own control, each gap closing to zero at t = 1 (the lattice's free
    drive with equal targets)."""
    return pivot_drive(rs, sheet_pivots(rs).flat.copy(), note="free pivots: one servo each")
