"""Gymnasium environments for folding-control experiments.

Registered when ``origami_sim`` is imported, and through ``gym.make("origami_sim:<id>")``:

* ``OrigamiFold-v0`` (:class:`~origami_sim.envs.fold.OrigamiFoldEnv`): fold to a target drive
  angle and hold it; with ``fold="x.fold"`` or ``sheet=Sheet`` any crease pattern
  (:class:`~origami_sim.envs.sheet.OrigamiSheetFoldEnv`);
* ``OrigamiCompact-v0`` (:class:`~origami_sim.envs.compact.OrigamiCompactEnv`): with the free
  drive, fold as compactly as possible without plates touching; with ``fold=`` or ``sheet=``
  any rigid crease pattern (:class:`~origami_sim.envs.sheet_compact.OrigamiSheetCompactEnv`).

* ``OrigamiBranch-v0`` (:class:`~origami_sim.envs.branch.OrigamiBranchEnv`): from the flat
  n² lattice, fold onto the target branch (one of 2^(n-1)) past a depth, with bias torques;
* ``OrigamiShape-v0`` (:class:`~origami_sim.envs.shape.OrigamiShapeEnv`): coordinate the
  lattice's n - 1 pivots to reach a target folded shape (vertex RMS after alignment).

Each has a native vector version (:mod:`origami_sim.envs.vector`):
``gym.make_vec(id, num_envs=N, vectorization_mode="vector_entry_point")``.
"""

from __future__ import annotations

import gymnasium as gym

FOLD_ID = "OrigamiFold-v0"
COMPACT_ID = "OrigamiCompact-v0"
BRANCH_ID = "OrigamiBranch-v0"
SHAPE_ID = "OrigamiShape-v0"


def register() -> None:
    """Register the environments (idempotent)."""
    if FOLD_ID not in gym.registry:
        gym.register(
            id=FOLD_ID,
            entry_point="origami_sim.envs.sheet:make_fold_env",
            vector_entry_point="origami_sim.envs.vector:make_fold_vector",
            max_episode_steps=300,
        )
    if COMPACT_ID not in gym.registry:
        gym.register(
            id=COMPACT_ID,
            entry_point="origami_sim.envs.compact:make_compact_env",
            vector_entry_point="origami_sim.envs.vector:make_compact_vector",
            max_episode_steps=500,
        )
    if BRANCH_ID not in gym.registry:
        gym.register(
            id=BRANCH_ID,
            entry_point="origami_sim.envs.branch:OrigamiBranchEnv",
            vector_entry_point="origami_sim.envs.vector:make_branch_vector",
            max_episode_steps=200,
        )
    if SHAPE_ID not in gym.registry:
        gym.register(
            id=SHAPE_ID,
            entry_point="origami_sim.envs.sheet_shape:make_shape_env",
            vector_entry_point="origami_sim.envs.vector:make_shape_vector",
            max_episode_steps=300,
        )


# Registered here too: importing this package first starts gymnasium's import, which cannot
# register from within this half-loaded module.
register()
