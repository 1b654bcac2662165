"""Gymnasium environments for folding-control experiments.

Registered when ``origami_sim`` is imported, and through ``gym.make("origami_sim:<id>")``:

* ``OrigamiFold-v0`` (:class:`~origami_sim.envs.fold.OrigamiFoldEnv`): fold to a target drive
  angle and hold it; with ``fold="x.fold"`` or ``sheet=Sheet`` any crease pattern
  (:class:`~origami_sim.envs.sheet.OrigamiSheetFoldEnv`);
* ``OrigamiCompact-v0`` (:class:`~origami_sim.envs.compact.OrigamiCompactEnv`): with the free
  drive, fold as compactly as possible without plates touching; with ``fold=`` or ``sheet=``
  any rigid crease pattern (:class:`~origami_sim.envs.sheet_compact.OrigamiSheetCompactEnv`).

* ``OrigamiBranch-v1`` (:class:`~origami_sim.envs.branch.OrigamiBranchEnv`): from the flat
  n² lattice, fold onto the target branch (one of 2^(n-1)) past a depth, with bias torques
  (ramped; ``OrigamiBranch-v0``: set at once, kept for its published baselines);
* ``OrigamiShape-v0`` (:class:`~origami_sim.envs.shape.OrigamiShapeEnv`): coordinate the
  lattice's n - 1 pivots to reach a target folded shape (vertex RMS after alignment).

Each has a native vector version (:mod:`origami_sim.envs.vector`):
``gym.make_vec(id, num_envs=N, vectorization_mode="vector_entry_point")``.
"""

from __future__ import annotations

import gymnasium as gym

FOLD_ID = "OrigamiFold-v0"
COMPACT_ID = "OrigamiCompact-v0"
BRANCH_ID = "OrigamiBranch-v1"
BRANCH_V0_ID = "OrigamiBranch-v0"
SHAPE_ID = "OrigamiShape-v0"


#: id: (entry points in :mod:`origami_sim.envs.tasks`, time limit [steps], reward threshold;
#: which class runs the task is :data:`origami_sim.envs.tasks.CLASSES`). The threshold
#: (Gymnasium's "solved") is 95 % of the scripted controller's mean return on the baselines'
#: evaluation episodes of the default task (nine plates; docs/baselines.md, kept equal by
#: tests/test_baselines.py).
SPECS: dict[str, tuple[str, int, float | None]] = {
    FOLD_ID: ("fold", 300, 277.2),
    COMPACT_ID: ("compact", 500, 176.0),
    BRANCH_ID: ("branch", 200, 179.8),
    BRANCH_V0_ID: ("branch_v0", 200, 179.8),
    SHAPE_ID: ("shape", 300, 257.9),
}
#: id: the spec's own keyword arguments (an earlier version's defaults).
SPEC_KWARGS: dict[str, dict[str, object]] = {BRANCH_V0_ID: {"bias_ramp": 0.0}}


def register() -> None:
    """Register the environments (idempotent)."""
    for env_id, (entry, steps, threshold) in SPECS.items():
        if env_id not in gym.registry:
            gym.register(
                id=env_id,
                entry_point=f"origami_sim.envs.tasks:{entry}",
                vector_entry_point=f"origami_sim.envs.tasks:{entry}_vector",
                max_episode_steps=steps,
                reward_threshold=threshold,
                kwargs=SPEC_KWARGS.get(env_id, {}),
            )


# Registered here too: importing this package first starts gymnasium's import, which cannot
# register from within this half-loaded module.
register()
