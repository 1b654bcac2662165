"""Which class runs a task: the n² lattice's, or a crease pattern's (``fold=`` / ``sheet=``).

One table serves every entry point Gymnasium loads: ``gym.make(id, ...)`` builds
``task_class(id, kwargs)(**kwargs)`` and ``gym.make_vec(id, N, vectorization_mode=
"vector_entry_point", ...)`` the native vector env over that class. The entry points are the
objects below (``origami_sim.envs.tasks:fold``, ...), registered by :func:`origami_sim.envs.
register`, and loaded (with mujoco) only when an env is made.
"""

from __future__ import annotations

import importlib
from typing import Any

from origami_sim.envs import BRANCH_ID, BRANCH_V0_ID, COMPACT_ID, FOLD_ID, SHAPE_ID
from origami_sim.envs.base import RENDER_MODES
from origami_sim.errors import OrigamiError

#: id: (the lattice's class, the crease pattern's class or None), as "module:Class" in envs.
CLASSES: dict[str, tuple[str, str | None]] = {
    FOLD_ID: ("fold:OrigamiFoldEnv", "sheet:OrigamiSheetFoldEnv"),
    COMPACT_ID: ("compact:OrigamiCompactEnv", "sheet_compact:OrigamiSheetCompactEnv"),
    BRANCH_ID: ("branch:OrigamiBranchEnv", None),
    BRANCH_V0_ID: ("branch:OrigamiBranchEnv", None),
    SHAPE_ID: ("shape:OrigamiShapeEnv", "sheet_shape:OrigamiSheetShapeEnv"),
}


#: Every task's class with compliant panels (``panels="compliant"``), where it has one.
COMPLIANT: dict[str, str] = {FOLD_ID: "compliant:OrigamiCompliantFoldEnv"}
PANELS = ("rigid", "compliant", "auto")
#: The options only compliant panels take (refused, in one line, where the panels are rigid).
COMPLIANT_OPTIONS = ("compliant_model", "stiffness", "crease_targets")


def task_class(env_id: str, kwargs: dict[str, Any]) -> Any:
    """The env class of ``env_id`` for these keyword arguments: the crease pattern's with
    ``fold=`` or ``sheet=``, else the lattice's; with ``panels="compliant"`` (or "auto" and a
    pattern that does not fold rigidly) the compliant panels' (an OrigamiError where the task
    has no such version). ``panels`` is taken out of ``kwargs``."""
    panels = kwargs.pop("panels", "rigid")
    if panels not in PANELS:
        raise OrigamiError(f"panels must be one of {', '.join(PANELS)}, got {panels!r}")
    asked = panels
    if panels == "auto":
        panels = "compliant" if _not_rigid(kwargs) else "rigid"
    given = [k for k in COMPLIANT_OPTIONS if k in kwargs]
    if panels == "rigid" and given:
        why = (
            "panels='auto' chose rigid ones: the pattern folds rigidly"
            if asked == "auto"
            else f"panels={asked!r}"
        )
        raise OrigamiError(f"{', '.join(given)}: options of compliant panels only ({why})")
    if panels == "compliant":
        if env_id not in COMPLIANT:
            raise OrigamiError(
                f"{env_id} has rigid panels only; compliant panels: {', '.join(COMPLIANT)}"
            )
        return _load(COMPLIANT[env_id])
    lattice, sheet = CLASSES[env_id]
    path = lattice
    if "fold" in kwargs or "sheet" in kwargs:
        if sheet is None:
            raise OrigamiError(
                f"{env_id} is the n² lattice's task: it takes plates=..., not fold= or sheet="
            )
        path = sheet
    return _load(path)


def _load(path: str) -> Any:
    module, name = path.split(":")
    return getattr(importlib.import_module(f"origami_sim.envs.{module}"), name)


def _not_rigid(kwargs: dict[str, Any]) -> bool:
    """Whether the crease pattern of ``kwargs`` has no rigid motion of its assignment (the
    lattice's always has)."""
    from pathlib import Path

    from origami_sim.kinematics.mechanism import mechanism_of
    from origami_sim.kinematics.rigid import NotRigidlyFoldable
    from origami_sim.patterns.read import read_pattern

    sheet = kwargs.get("sheet")
    if sheet is None and kwargs.get("fold") is not None:
        sheet = read_pattern(Path(kwargs["fold"]))
    if sheet is None:
        return False
    try:
        mechanism_of(sheet)
    except NotRigidlyFoldable:
        return True
    return False


class Entry:
    """``gym.make``'s entry point of one task (``metadata``: what Gymnasium checks
    ``render_mode`` against before making the env)."""

    metadata: dict[str, Any] = {"render_modes": RENDER_MODES, "render_fps": 25}  # noqa: RUF012

    def __init__(self, env_id: str) -> None:
        self.env_id = env_id

    def __call__(self, **kwargs: Any) -> Any:
        kwargs = dict(kwargs)
        return task_class(self.env_id, kwargs)(**kwargs)


class VectorEntry:
    """``gym.make_vec``'s vector entry point of one task: the native vector env."""

    def __init__(self, env_id: str) -> None:
        self.env_id = env_id

    def __call__(self, num_envs: int, **kwargs: Any) -> Any:
        from origami_sim.envs.vector import OrigamiVectorEnv

        kwargs = dict(kwargs)
        return OrigamiVectorEnv(task_class(self.env_id, kwargs), num_envs, **kwargs)


fold, fold_vector = Entry(FOLD_ID), VectorEntry(FOLD_ID)
compact, compact_vector = Entry(COMPACT_ID), VectorEntry(COMPACT_ID)
branch, branch_vector = Entry(BRANCH_ID), VectorEntry(BRANCH_ID)
branch_v0, branch_v0_vector = Entry(BRANCH_V0_ID), VectorEntry(BRANCH_V0_ID)
shape, shape_vector = Entry(SHAPE_ID), VectorEntry(SHAPE_ID)
