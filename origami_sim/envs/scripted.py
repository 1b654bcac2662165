"""Scripted controllers: the best each task's kinematics says to do, written by hand.

They are the upper reference a learner must approach (``scripts/baselines.py`` evaluates
them beside random, zero and learned policies). Each reads only the observation (and the
env's documented constants: rates, depths, ranges), as a learned policy does.

``scripted_policy(env)`` returns ``policy(obs) -> action`` for the env's task.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from origami_sim.envs.branch import OrigamiBranchEnv
from origami_sim.envs.compact import OrigamiCompactEnv
from origami_sim.envs.fold import OrigamiFoldEnv
from origami_sim.envs.shape import OrigamiShapeEnv
from origami_sim.envs.sheet import OrigamiSheetFoldEnv
from origami_sim.envs.sheet_compact import OrigamiSheetCompactEnv
from origami_sim.envs.sheet_shape import OrigamiSheetShapeEnv
from origami_sim.errors import OrigamiError
from origami_sim.kinematics.lattice.compare import fit_gaps
from origami_sim.kinematics.lattice.reference import ClosedFormReference
from origami_sim.patterns.trilattice import THETA_FLAT

Array = NDArray[np.float64]
Policy = Callable[[Array], NDArray[np.float32]]

#: The branch controller reads a row's tent as decided past this mean diagonal fold [rad].
DECIDED = math.radians(1.0)
#: ... and as at flat while every gap is within this of flat [rad].
NEAR_FLAT = math.radians(0.5)


def scripted_policy(env: Any) -> Policy:
    """The scripted controller of ``env``'s task (a Gymnasium env, wrapped or not)."""
    e = env.unwrapped
    if isinstance(e, OrigamiBranchEnv):
        return lambda obs: scripted_branch_action(e, obs)
    if isinstance(e, OrigamiShapeEnv):
        return _ShapeController(e)
    if isinstance(e, OrigamiCompactEnv):
        return lambda obs: _compact_lattice(e, obs)
    if isinstance(e, OrigamiFoldEnv):
        return _FoldController(e)
    if isinstance(e, OrigamiSheetShapeEnv):
        return lambda obs: _shape_sheet(e, obs)
    if isinstance(e, OrigamiSheetCompactEnv):
        raise OrigamiError("OrigamiCompact-v0 on a crease pattern has no scripted controller")
    if isinstance(e, OrigamiSheetFoldEnv):
        return lambda obs: _fold_sheet(e, obs)
    raise OrigamiError(f"no scripted controller for {type(e).__name__}")


def _servo_step(goal: Array, now: Array, step: float, gain: float = 1.0) -> Array:
    """Proportional on a servo target that moves at most ``step`` a control step: ``gain`` 1
    is deadbeat (saturating at the rate limit)."""
    return np.clip(gain * (goal - now) / step, -1.0, 1.0)


class _FoldController:
    """OrigamiFold-v0: the mean measured gap to the target in the observation, plus two steps
    of the target's own motion as feed-forward (a moving target, ``target_motion``: the lead
    that measured best, 0.05° mean error against 0.28° without, at 0.8 of the rate limit)."""

    LEAD = 2.0

    def __init__(self, env: OrigamiFoldEnv) -> None:
        self.env = env
        self._last: float | None = None

    def __call__(self, obs: Array) -> NDArray[np.float32]:
        env = self.env
        C, P = env.crease_pattern.n_creases, env.n_pivots
        gaps, target = obs[2 * C : 2 * C + P], float(obs[-1])
        moved = 0.0 if self._last is None else target - self._last
        if abs(moved) > 10 * _step(env):  # a new episode's target, not motion
            moved = 0.0
        self._last = target
        goal = np.full(env.model.nu, target + self.LEAD * moved)
        return _servo_step(goal, np.full(env.model.nu, gaps.mean()), _step(env)).astype(np.float32)


def _compact_lattice(env: OrigamiCompactEnv, obs: Array) -> NDArray[np.float32]:
    """OrigamiCompact-v0: every pivot to 1° short of the pattern's folding-range end (where
    plates would meet), the most compact interference-free state on the branch."""
    C, P = env.crease_pattern.n_creases, env.n_pivots
    gaps = obs[2 * C : 2 * C + P]
    goal = env.range.end + math.radians(1.0)
    now = gaps if env.model.nu == P else np.full(env.model.nu, gaps.mean())
    return _servo_step(np.full(env.model.nu, goal), now, _step(env)).astype(np.float32)


class _ShapeController:
    """OrigamiShape-v0: the target's gaps by inverse kinematics (Gauss-Newton on the closed
    form from the target fold angles in the observation, once per target), then each pivot
    to its gap."""

    #: A quarter of the deadbeat gain: each pivot's servo drives its base plate alone (the
    #: one model's free drive), and the deadbeat gain held n = 4 in a limit cycle ±0.9° about
    #: its target (6 of 12 episodes short of the shape; a quarter: 12 of 12, rms < 0.005).
    GAIN = 0.25

    def __init__(self, env: OrigamiShapeEnv) -> None:
        self.env = env
        self._key: bytes = b""
        self._goal = np.zeros(env.model.nu)
        self._placed = ClosedFormReference(env.mech.rigid)

    def __call__(self, obs: Array) -> NDArray[np.float32]:
        env = self.env
        C, P = env.crease_pattern.n_creases, env.n_pivots
        gaps, target = obs[2 * C : 2 * C + P], obs[2 * C + P :]
        if target.tobytes() != self._key:
            self._goal = self._inverse(target)
            self._key = target.tobytes()
        return _servo_step(self._goal, gaps, _step(env), self.GAIN).astype(np.float32)

    def _inverse(self, target: Array) -> Array:
        """Gauss-Newton from the gaps the target's fold angles place (the plates laid out
        crease by crease from the held one: exact where the target is a state of the
        branch), then from the middle of the target range and the corners of a 3^P grid over
        it, until a fit within 1e-9 rad (the best fit otherwise). (From the middle alone it
        found a neighbouring minimum 2.2° from one n = 4 target's gaps.)"""
        env = self.env
        P = env.n_pivots
        lo, hi = env.gap_bounds()
        grid = np.linspace(lo, hi, 3)
        starts = [self._placed.gaps(target), np.full(P, 0.5 * (lo + hi))]
        starts += [np.array(c) for c in itertools.islice(itertools.product(grid, repeat=P), 81)]
        best, best_err = starts[0], np.inf
        for s in starts:
            g, err = fit_gaps(env.n, env.pattern, s, target, iterations=20)
            if err < best_err:
                best, best_err = g, err
            if best_err < 1e-9:
                break
        return best


def _fold_sheet(env: OrigamiSheetFoldEnv, obs: Array) -> NDArray[np.float32]:
    """OrigamiFold-v0 on a crease pattern: each driving crease to its target (both in the
    observation)."""
    C, d = env.mech.rigid.n_creases, env.mech.drive.n_controls
    now, target = obs[2 * C : 2 * C + d], obs[2 * C + d : 2 * C + 2 * d]
    return _servo_step(target, now, _step(env)).astype(np.float32)


def _shape_sheet(env: OrigamiSheetShapeEnv, obs: Array) -> NDArray[np.float32]:
    """OrigamiShape-v0 on a crease pattern: the target shape's fold angles include the
    driving creases' (its DOF), so each driving crease goes to its own."""
    C, d = env.mech.rigid.n_creases, len(env.D)
    now, target = obs[2 * C : 2 * C + d], obs[2 * C + d :][env.D]
    return _servo_step(target, now, _step(env)).astype(np.float32)


def _step(env: Any) -> float:
    return float(env.max_rate * env.dt)


def scripted_branch_action(env: OrigamiBranchEnv, obs: Array) -> NDArray[np.float32]:
    """The scripted controller of OrigamiBranch-v1 and v0 (what the kinematics says to do).

    The full bias toward the target's diagonals. The drive reads each row's tent from
    the mean fold of its diagonals: while every row is decided (past 1°) the target's way it
    folds to 1° past the success depth and holds there (proportional, a quarter of the
    deadbeat gain, saturating at the rate limit); while a row is undecided, or wrong at flat,
    it holds, letting the bias tent the sheet; while a row has tented the wrong way folded, it
    unfolds towards flat, the only state through which branches connect, with every bias
    against its row's tent (gravity tents a flat sheet within one control step: 0.6° in 10 ms
    for nine plates, so a delayed first action finds it on gravity's branch)."""
    U = env.model.nu
    C, P = env.crease_pattern.n_creases, env.n_pivots
    gaps = obs[2 * C : 2 * C + P]
    signs = obs[2 * C + P : 2 * C + P + env.n - 1]  # (v1 then observes the applied bias)
    tent = np.zeros(env.n - 1)
    np.add.at(tent, env.bias_rows, obs[env.bias_creases])
    tent /= np.bincount(env.bias_rows, minlength=env.n - 1)
    bias = signs
    folded = gaps.mean() < THETA_FLAT - NEAR_FLAT
    if np.any(tent * signs < -DECIDED) and folded:
        # A wrong tent: back to flat, every row's bias against its tent (a bias along it
        # and gravity together hold the sheet folded against the servo).
        drive, bias = np.ones(U), -np.sign(tent)
    elif np.any(tent * signs < DECIDED):
        drive = np.zeros(U)  # undecided, or wrong but at flat: let the bias act
    else:
        goal = np.full(U, THETA_FLAT - env.depth_target - math.radians(1.0))
        # Symmetric drive: one servo on the mean gap; free drive: one per pivot.
        now = gaps if U == P else np.full(U, gaps.mean())
        # A quarter of the deadbeat gain: stable with a few steps of actuation delay.
        drive = _servo_step(goal, now, _step(env), gain=0.25)
    return np.concatenate([drive, bias]).astype(np.float32)
