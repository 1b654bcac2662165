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

from origami_sim.envs import BRANCH_ID, COMPACT_ID, FOLD_ID, SHAPE_ID
from origami_sim.envs.base import RENDER_MODES
from origami_sim.errors import OrigamiError

#: id: (the lattice's class, the crease pattern's class or None), as "module:Class" in envs.
CLASSES: dict[str, tuple[str, str | None]] = {
    FOLD_ID: ("fold:OrigamiFoldEnv", "sheet:OrigamiSheetFoldEnv"),
    COMPACT_ID: ("compact:OrigamiCompactEnv", "sheet_compact:OrigamiSheetCompactEnv"),
    BRANCH_ID: ("branch:OrigamiBranchEnv", None),
    SHAPE_ID: ("shape:OrigamiShapeEnv", "sheet_shape:OrigamiSheetShapeEnv"),
}


def task_class(env_id: str, kwargs: dict[str, Any]) -> Any:
    """The env class of ``env_id`` for these keyword arguments: the crease pattern's with
    ``fold=`` or ``sheet=``, else the lattice's (an OrigamiError where the task has no
    crease-pattern version)."""
    lattice, sheet = CLASSES[env_id]
    path = lattice
    if "fold" in kwargs or "sheet" in kwargs:
        if sheet is None:
            raise OrigamiError(
                f"{env_id} is the n² lattice's task: it takes plates=..., not fold= or sheet="
            )
        path = sheet
    module, name = path.split(":")
    return getattr(importlib.import_module(f"origami_sim.envs.{module}"), name)


class Entry:
    """``gym.make``'s entry point of one task (``metadata``: what Gymnasium checks
    ``render_mode`` against before making the env)."""

    metadata: dict[str, Any] = {"render_modes": RENDER_MODES, "render_fps": 25}  # noqa: RUF012

    def __init__(self, env_id: str) -> None:
        self.env_id = env_id

    def __call__(self, **kwargs: Any) -> Any:
        return task_class(self.env_id, kwargs)(**kwargs)


class VectorEntry:
    """``gym.make_vec``'s vector entry point of one task: the native vector env."""

    def __init__(self, env_id: str) -> None:
        self.env_id = env_id

    def __call__(self, num_envs: int, **kwargs: Any) -> Any:
        from origami_sim.envs.vector import OrigamiVectorEnv

        return OrigamiVectorEnv(task_class(self.env_id, kwargs), num_envs, **kwargs)


fold, fold_vector = Entry(FOLD_ID), VectorEntry(FOLD_ID)
compact, compact_vector = Entry(COMPACT_ID), VectorEntry(COMPACT_ID)
branch, branch_vector = Entry(BRANCH_ID), VectorEntry(BRANCH_ID)
shape, shape_vector = Entry(SHAPE_ID), VectorEntry(SHAPE_ID)
