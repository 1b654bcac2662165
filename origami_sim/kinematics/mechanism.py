"""One entry from a crease pattern to its mechanism, where producers plug in.

:func:`mechanism_of` builds the :class:`~origami_sim.kinematics.folding.SheetMechanism` of any
:class:`~origami_sim.patterns.sheet.Sheet` (FOLD, SVG, a generator, the n² lattice) with what
its producer hands the generic kinematics: for the lattice's sheet its own near-flat state as
the branch search's start and its closed form as the runs' independent reference. This is the
one module of the generic kinematics that may import a producer's references (the rule in
tests/test_imports.py); everything downstream asks it, never a producer by name.

Pure NumPy/SciPy (no mujoco).
"""

from __future__ import annotations

from origami_sim.kinematics.contact import DEFAULT_FOLD_LIMIT
from origami_sim.kinematics.folding import SheetMechanism
from origami_sim.kinematics.lattice.reference import (
    ClosedFormReference,
    lattice_source,
    near_flat_fold,
)
from origami_sim.patterns.sheet import Sheet


def mechanism_of(
    sheet: Sheet,
    fold_limit: float = DEFAULT_FOLD_LIMIT,
    drive_creases: dict[str, float] | None = None,
) -> SheetMechanism:
    """The mechanism of ``sheet``: model, branch, drive, path and reference (raises
    NotRigidlyFoldable, OrigamiError as :meth:`SheetMechanism.build`)."""
    if lattice_source(sheet) is not None:
        return SheetMechanism.build(
            sheet,
            fold_limit,
            drive_creases,
            start=near_flat_fold(sheet),
            independent=ClosedFormReference,
        )
    return SheetMechanism.build(sheet, fold_limit, drive_creases)
