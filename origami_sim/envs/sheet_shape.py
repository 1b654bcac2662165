"""OrigamiShape-v0 on a crease pattern with more than one DOF (``fold=`` / ``sheet=``)."""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from numpy.typing import NDArray

from origami_sim.angles import angle_dist
from origami_sim.envs import batch
from origami_sim.envs.base import OrigamiEnv
from origami_sim.envs.shape import shape_reward
from origami_sim.envs.sheet import OrigamiSheetFoldEnv
from origami_sim.errors import OrigamiError
from origami_sim.kinematics import rigid
from origami_sim.kinematics.geometry import aligned_rms
from origami_sim.patterns.read import read_pattern

Array = NDArray[np.float64]


class OrigamiSheetShapeEnv(OrigamiSheetFoldEnv):
    """
    ## Description
    OrigamiShape-v0 on any rigid crease pattern with d >= 2 driving creases (a degree-5 or
    degree-6 vertex, any FOLD file whose motion has more than one DOF: give the drive with
    `drive_creases`). Each episode draws a target shape from the reachable set: driving-crease
    values scattered about a point of the followed branch (each ×0.5..1.5 of the branch's value
    at a fold parameter drawn up to what the time limit reaches), solved for the other creases
    by the path follower's Newton (kept where it closes, no crease passes its limit and no
    plates intersect). One servo per driving crease brings the sheet to that shape.

    ## Action Space
    `Box(-1, 1, (d,), float32)`: driving crease k's servo target moves by
    `action · max_rate · dt`.

    ## Observation Space
    `Box(float64)` of size 3C + d: every crease's fold angle (C) and its velocity (C), the
    driving creases' fold angles (d), and the target shape's fold angles (C) [rad, rad/s].

    ## Rewards
    As the lattice's OrigamiShape-v0, on the vertex RMS after the best rigid alignment relative
    to the flat sheet's size (`info["shape_rms"]`): `reward = (1 - min(rms / 0.25, 1)) · (1 -
    ctrl_cost_weight · mean(a²)) - contact_penalty · contact`; `is_success`: rms < 0.01.

    ## Starting State, Episode End, Arguments
    As OrigamiFold-v0 on a crease pattern (home keyframe; terminates on contact or divergence;
    300 steps); `reset(options={"target": values})` sets the driving creases' target values
    (d,) [rad] (the rest solved as above); `reset(options={"target": "shape.fold"})` takes the
    target folded form from a FOLD file of the same crease pattern (same coordinates) whose
    `edges_foldAngle` is that state (within 0.1° of the branch). `drive_creases` (required unless the pattern's own
    drive has d >= 2): {crease name: target [rad]}.

    ## Version History
    * v0: initial version.
    """

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        d, C = len(self.D), self.mech.rigid.n_creases
        if self.mech.drive.pivots is not None:
            raise OrigamiError(
                "OrigamiShape-v0 on a crease pattern drives creases, and this pattern's own "
                "drive is its pivots (the n² lattice's): name >= 2 driving creases "
                "(drive_creases={name: target, ...}), or take the lattice's own task "
                "(OrigamiShape-v0 with plates=N)"
            )
        if d < 2:
            raise OrigamiError(
                f"OrigamiShape-v0 needs a crease pattern driven by >= 2 creases (drive_creases="
                f"{{name: target, ...}}); this one has {d} driving crease: use OrigamiFold-v0"
            )
        pi = np.pi
        lo = np.concatenate(
            [np.full(C, -pi), np.full(C, -np.inf), np.full(d, -pi), np.full(C, -pi)]
        )
        self.obs_box = gym.spaces.Box(lo, -lo, dtype=np.float64)
        self.observation_space = self.obs_box
        self._copy_vertex = rigid.vertex_copies(self.mech.rigid)[1]  # (K,) each copy's vertex
        self._set_target(self.mech.path.fold[min(1, len(self.mech.path.t) - 1)].copy())

    def _set_target(self, rho: Array) -> None:
        self.target_fold = rho
        self.target_values = rho[self.D]
        self.target_vertices = rigid.positions(self.mech.rigid, rho)

    def _solve(self, values: Array) -> Array | None:
        """The branch state with the driving creases at ``values`` (Newton from the path's
        state nearest in driving values), or None where it does not close, a crease passes
        its limit or plates intersect."""
        path, rs = self.mech.path, self.mech.rigid
        near = angle_dist(path.fold[:, self.D], values).max(axis=1)
        guess = path.fold[int(np.argmin(near))]
        rho = rigid.reference_at(rs, self.mech.drive, values, guess)
        if rho is None or np.abs(rho).max() >= self._limit:
            return None
        if rigid.self_intersections(rs, rho).size:
            return None
        return rho

    def _draw_target(self) -> Array:
        hi = self._reachable_t()
        for _ in range(100):
            t = float(self.np_random.uniform(0.3, 1.0)) * hi
            values = self.mech.drive.at(t) * self.np_random.uniform(0.5, 1.5, len(self.D))
            rho = self._solve(values)
            if rho is not None:
                return rho
        raise OrigamiError("no target shape found near the branch after 100 draws")

    def _reset_task(self, opts: dict[str, Any]) -> None:
        if "target" in opts and isinstance(opts["target"], str | os.PathLike):
            self._set_target(self._target_from_fold(Path(opts["target"])))
        elif "target" in opts:
            self._set_target(self._checked_values(opts["target"]))
        else:
            self._set_target(self._draw_target())
        self._ref = self.mech.make_reference(self.desc.home_fold)

    def _reset_return(self, meas: batch.BatchMeasure) -> tuple[Array, dict[str, Any]]:
        return OrigamiEnv._reset_return(self, meas)  # the task's step code, idle

    def _target_from_fold(self, path: Path) -> Array:
        """The target state given as a FOLD (or SVG) file of the same crease pattern (the
        same vertex coordinates) whose fold angles (``edges_foldAngle``) are the folded form:
        creases matched by their ends' coordinates, then the branch state at its driving
        creases' angles, which must reproduce every file angle within 0.1°."""
        rs = self.mech.rigid
        other = rigid.rigid_sheet(read_pattern(path))

        def ends(r: rigid.RigidSheet, c: int) -> frozenset[tuple[float, ...]]:
            return frozenset(tuple(np.round(r.vertices3[v], 6)) for v in r.crease_ends[c])

        theirs = {ends(other, c): float(other.target[c]) for c in range(other.n_creases)}
        want = np.array([theirs.get(ends(rs, c), np.nan) for c in range(rs.n_creases)])
        if not np.isfinite(want).all():
            c = int(np.argmin(np.isfinite(want)))
            raise OrigamiError(
                f"target file {path} gives no fold angle for crease {self.crease_names[c]} (it "
                "must be this crease pattern, at the same coordinates, with edges_foldAngle)"
            )
        rho = self._solve(want[self.D])
        if rho is None or float(angle_dist(rho, want).max()) > math.radians(0.1):
            raise OrigamiError(
                f"target file {path}: its fold angles are not an interference-free state of "
                "this crease pattern's branch (within 0.1°)"
            )
        return rho

    def _checked_values(self, value: Any) -> Array:
        d = len(self.D)
        try:
            v = np.asarray(value, dtype=float).reshape(-1)
        except (TypeError, ValueError):
            raise OrigamiError(
                f"options['target'] must be {d} fold angles [rad], got {value!r}"
            ) from None
        if v.size != d or not np.isfinite(v).all():
            raise OrigamiError(
                f"options['target'] must be {d} finite fold angles [rad], got {value!r}"
            )
        rho = self._solve(v)
        if rho is None:
            raise OrigamiError(
                f"options['target'] {np.round(v, 4).tolist()} rad gives no interference-free "
                "state of the branch"
            )
        return rho

    @staticmethod
    def complete_batch(  # type: ignore[override]
        envs: list[OrigamiSheetShapeEnv], actions: NDArray[np.float64], meas: batch.BatchMeasure
    ) -> batch.BatchStep:
        first = envs[0]
        X = first.vertex_copies(envs)  # type: ignore[arg-type]
        vs = first._copy_vertex
        rms = (
            np.array([aligned_rms(x, e.target_vertices[vs]) for x, e in zip(X, envs, strict=True)])
            / first.flat_size
        )
        info = first._info_batch(envs, meas)  # type: ignore[arg-type]
        info.pop("fold_param_target", None)  # the target is a shape here
        info["target_values"] = np.stack([e.target_values for e in envs])
        reward = shape_reward(first, rms, actions, meas, info)
        obs = np.concatenate(
            [np.clip(meas.fold, -np.pi, np.pi), meas.rates, meas.fold[:, first.D],
             np.stack([e.target_fold for e in envs])],
            axis=1,
        )  # fmt: skip
        obs = np.where(np.isfinite(obs), obs, 0.0)
        obs = np.asarray(np.clip(obs, first.obs_box.low, first.obs_box.high), np.float64)
        return batch.BatchStep(
            batch.observed(envs, obs, first.obs_box), reward, meas.touching | meas.failed, info
        )
