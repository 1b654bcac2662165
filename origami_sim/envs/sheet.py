"""OrigamiFold-v0 on any crease pattern: ``gym.make("OrigamiFold-v0", fold="x.fold")``."""

from __future__ import annotations

import os
from functools import cached_property
from pathlib import Path
from typing import Any, Unpack

import gymnasium as gym
import numpy as np
from numpy.typing import NDArray

from origami_sim.angles import angle_dist
from origami_sim.envs import batch
from origami_sim.envs.base import RENDER_MODES, EnvOptions, OrigamiEnv
from origami_sim.errors import OrigamiError
from origami_sim.kinematics import rigid
from origami_sim.kinematics.mechanism import mechanism_of
from origami_sim.model.description import from_sheet
from origami_sim.patterns.read import read_pattern
from origami_sim.patterns.sheet import Sheet
from origami_sim.sim.sheet import SheetProbe

Array = NDArray[np.float64]


class OrigamiSheetFoldEnv(OrigamiEnv):
    """
    ## Description
    Any rigid crease pattern (a FOLD file, or a :class:`~origami_sim.patterns.sheet.Sheet` from the
    generators) simulated in MuJoCo: one body per plate, hinges on a spanning tree, every other
    crease closed by equality constraints, a position servo on each of the pattern's d driving
    creases (:mod:`origami_sim.kinematics.rigid`: d = the DOF of its branch). The agent moves
    the servo targets and must fold the sheet to a target fold parameter t* (the driving
    creases at ρ_D(t*): the drive's targets scaled, or on its waypoints) and hold it there,
    without plates touching.

    ## Action Space
    `Box(-1, 1, (d,), float32)`: each entry moves its driving crease's servo target by
    `action · max_rate · dt` (default max_rate = 30°/s, dt = 10 ms), clipped to ±180°.
    Actions outside [-1, 1] are clipped; NaN or inf raise `ValueError`.

    | Num | Action | Min | Max | Name (MJCF) | Joint | Unit |
    |-----|--------|-----|-----|-------------|-------|------|
    | 0 .. d-1 | change of a driving crease's target | -1 | 1 | `drive_<crease>` | `crease_<crease>` | rad per max_rate·dt |

    ## Observation Space
    `Box(float64)` of size 2C + 2d (C creases):

    | Num | Observation | Min | Max | Unit |
    |-----|-------------|-----|-----|------|
    | 0 .. C-1 | fold angle of every crease (FOLD: valley > 0), from body poses | -π | π | rad |
    | C .. 2C-1 | fold-angle velocity of every crease | -inf | inf | rad/s |
    | 2C .. 2C+d-1 | driving creases' fold angles | -π | π | rad |
    | 2C+d .. 2C+2d-1 | their targets ρ_D(t*) | -π | π | rad |

    Crease order is `env.unwrapped.crease_names` (the file's names, else `e<edge index>`).

    ## Rewards
    `reward = (1 - mean|ρ_D - ρ_D(t*)| / π) · (1 - ctrl_cost_weight · mean(a²)) -
    contact_penalty · contact`. A step earns [0, 1] until plates touch, which ends the episode
    with the penalty: ending early never pays. `info`: every term, and `is_success` (every
    driving crease within 1° of its target, no contact).

    ## Starting State
    The model's `home` keyframe (2° folded on the assignment's branch) with joint velocities
    perturbed by N(0, reset_noise_scale²) rad/s. t* is drawn uniformly from the motion's range
    (from home to 98 % of its end), within what 75 % of the time limit reaches (every driving
    crease's target moving at max_rate), unless `target` is given;
    `reset(options={"target": t*})` sets one episode's fold parameter (other keys: ValueError).

    ## Episode End
    Terminates at a contact (MuJoCo contact, a crease at the plates' fold limit, plates sharing
    a vertex intersecting) or on divergence (a MuJoCo warning, a non-finite state, loops more
    than 0.05 plate sides open). Truncated at `max_episode_steps` (300).

    ## Arguments
    `gym.make("OrigamiFold-v0", fold="x.fold" | sheet=Sheet, drive_creases=None,
    frame_skip=40, target=None, reset_noise_scale=1e-3, max_rate=0.5236,
    ctrl_cost_weight=0.01, contact_penalty=1.0, render_mode=None, width=480, height=480,
    camera="overview", physical=None, analytic_info=True)`. `drive_creases`: {name: target
    [rad]} as for `--drive-crease`. `analytic_info=True` puts the reference's fold angles at the
    measured drive and the largest error into `info` (`reference`, `reference_error`): the
    path follower at the measured driving creases, or the pattern's own reference (the n²
    lattice's sheet, `sheet=lattice_sheet(n, p)`: its closed form at the measured pivot gaps).
    `time_limit`: the episode length [steps] random targets are drawn for (default 300, the
    registered `max_episode_steps`; None: any target in the range). `randomize`: physics
    randomisation (`origami_sim.envs.randomize`).

    ## Version History
    * v0: crease patterns accepted (the lattice's parameters stay as they were); rewards made
      non-negative per step, reachable targets, `is_success`, `reset(options=...)`.
    """

    metadata: dict[str, Any] = {"render_modes": RENDER_MODES, "render_fps": 25}  # noqa: RUF012

    def __init__(
        self,
        fold: str | os.PathLike[str] | None = None,
        sheet: Sheet | None = None,
        drive_creases: dict[str, float] | None = None,
        target: float | None = None,
        ctrl_cost_weight: float = 0.01,
        contact_penalty: float = 1.0,
        time_limit: int | None = batch.DEFAULT_TIME_LIMIT,
        **options: Unpack[EnvOptions],
    ) -> None:
        opt = self._options(dict(options))
        if (fold is None) == (sheet is None):
            raise OrigamiError("give a crease pattern as fold=PATH or sheet=Sheet (one of them)")
        if sheet is not None and not isinstance(sheet, Sheet):
            raise OrigamiError(
                f"sheet must be an origami_sim.patterns.sheet.Sheet, got {type(sheet).__name__}"
            )
        self._setup_options(opt)
        self.sheet = read_pattern(Path(fold)) if fold is not None else sheet
        assert self.sheet is not None
        phys = self._physical(opt["physical"], len(self.sheet.plates()))
        self.mech = mechanism_of(self.sheet, phys.fold_limit, drive_creases)
        self.desc = from_sheet(self.mech)
        self._setup_model(self.desc, phys, opt["randomize"])
        self.probe = SheetProbe(self.model, self.desc, self.layout, phys.side)
        self._setup_task(ctrl_cost_weight, contact_penalty, time_limit)
        self.crease_names = self.mech.names
        self.D = self.mech.drive.creases  # the driving creases (none for a pivot drive)
        # The servos' joints: the drive's controls are their coordinates (a driving crease's
        # fold angle, a pivot's gap closing; one for a coupled drive).
        m = self.model
        self._act_qadr = np.asarray(m.jnt_qposadr[m.actuator_trnid[:, 0]], dtype=np.intp)
        d, C = len(self._act_qadr), self.mech.rigid.n_creases
        t_hi = self.mech.path.end_t
        self.fixed_target = None if target is None else self._checked_target(target, "target")
        self.target = self.fixed_target if self.fixed_target is not None else 0.5 * t_hi
        # The drive's values along its range, to find what an episode can reach.
        self._t_grid = np.linspace(self.desc.home_t, 0.98 * t_hi, 200)
        drive = self.mech.drive
        self._drive_grid = np.stack([drive.controls(drive.at(t)) for t in self._t_grid])
        lo = np.concatenate([np.full(C, -np.pi), np.full(C, -np.inf), np.full(2 * d, -np.pi)])
        hi = -lo
        self.obs_box = gym.spaces.Box(lo, hi, dtype=np.float64)
        self.observation_space = self.obs_box
        self._ref = self.mech.make_reference(self.desc.home_fold)

    # -- physics queries ---------------------------------------------------------------------

    def fold_angles(self) -> Array:
        """(C,) measured fold angles [rad]."""
        return self.probe.measure(*self._poses())[0]

    def loop_gap(self) -> float:
        return self.probe.measure(*self._poses())[1]

    def fold_rates(self) -> Array:
        """(C,) fold-angle velocities [rad/s]: (ω_left - ω_right)·ê from MuJoCo's cvel."""
        return self.probe.fold_rates(*self._poses(), self.data.cvel[self.probe.body_ids])

    @cached_property
    def flat_size(self) -> float:
        """The flat sheet's largest extent [file units] (the shape tasks' length scale)."""
        return float(np.ptp(self.mech.rigid.vertices3, axis=0).max())

    @staticmethod
    def vertex_copies(envs: list[OrigamiSheetFoldEnv]) -> Array:
        """(m, K, 3) every plate's copy of its vertices in m envs' states [file units] (the
        vertex of copy k is ``rigid.vertex_copies(rs)[1][k]``)."""
        probe, ids = envs[0].probe, envs[0].probe.body_ids
        xpos = np.stack([e.data.xpos[ids] for e in envs])
        R, t = probe.poses(xpos, np.stack([e.data.xmat[ids] for e in envs]))
        return rigid.vertex_copies_of_poses(envs[0].mech.rigid, R, t)

    def contact_kind(self) -> str | None:
        """How plates touch now ("contact", "crease_limit", "self_intersection"), or None
        (also where the simulation diverged: see :meth:`measure_batch`)."""
        return self.measure_batch([self]).contact[0]

    # -- the MDP -------------------------------------------------------------------------------

    def _checked_target(self, target: Any, what: str) -> float:
        t_hi = self.mech.path.end_t
        try:
            t = float(target)
        except (TypeError, ValueError):
            raise OrigamiError(f"{what} must be a fold parameter, got {target!r}") from None
        if not 0.0 <= t <= t_hi:
            raise OrigamiError(
                f"{what} must be a fold parameter in [0, {t_hi:.4f}] (the end of the motion), "
                f"got {target!r}"
            )
        return t

    def _reachable_t(self) -> float:
        """The largest fold parameter (up to 98 % of the range) whose driving-crease targets
        lie within :func:`batch.reach_limit` of home's, each crease's servo moving at max_rate."""
        reach = batch.reach_limit(self.max_rate, self.dt, self.time_limit)
        far = np.abs(self._drive_grid - self._drive_grid[0]).max(axis=1)
        within = np.nonzero(far <= reach)[0]
        return float(self._t_grid[within[-1]])

    def _targets(self) -> Array:
        """(A,) the controls' goals: the drive's at the target fold parameter."""
        drive = self.mech.drive
        return np.asarray(drive.controls(drive.at(self.target)), dtype=float)

    @staticmethod
    def driving_batch(envs: list[OrigamiSheetFoldEnv]) -> Array:
        """(m, A) the drive's controls now, env by env: the servos' joint coordinates."""
        qadr = envs[0]._act_qadr
        return np.stack([e.data.qpos[qadr] for e in envs])

    @staticmethod
    def _obs_batch(envs: list[OrigamiSheetFoldEnv], meas: batch.BatchMeasure) -> Array:
        """(m, 2C + 2d) observations (see the manual), finite and in bounds."""
        first = envs[0]
        targets = np.stack([e._targets() for e in envs])
        obs = np.concatenate(
            [np.clip(meas.fold, -np.pi, np.pi), meas.rates, first.driving_batch(envs), targets],
            axis=1,
        )
        obs = np.where(np.isfinite(obs), obs, 0.0)
        return np.asarray(np.clip(obs, first.obs_box.low, first.obs_box.high), np.float64)

    @staticmethod
    def _info_batch(envs: list[OrigamiSheetFoldEnv], meas: batch.BatchMeasure) -> dict[str, Any]:
        """The info columns (see the manual); the reference env by env (a path follower's
        Newton solve each, warm-started from its last, or the closed form)."""
        first = envs[0]
        info: dict[str, Any] = {
            **batch.common_info(envs, meas, first.driving_batch(envs)),
            "fold_param_target": np.array([e.target for e in envs]),
            "loop_gap": meas.loop,
            "contact": batch.object_column(meas.contact),
        }
        if first.analytic_info:
            ref = np.full_like(meas.fold, np.nan)  # NaN where the branch has no state there
            for k, e in enumerate(envs):
                r = e._ref.at(meas.fold[k])
                if r is not None:
                    ref[k] = r
            info["reference"] = ref
            with np.errstate(invalid="ignore"):
                info["reference_error"] = angle_dist(meas.fold, ref).max(axis=1)
        return info

    reset_keys: tuple[str, ...] = ("target",)

    def _reset_task(self, opts: dict[str, Any]) -> None:
        if "target" in opts:
            self.target = self._checked_target(opts["target"], "options['target']")
        elif self.fixed_target is None:
            lo, hi = self.desc.home_t, self._reachable_t()
            self.target = float(self.np_random.uniform(lo, max(lo, hi)))
        self._ref = self.mech.make_reference(self.desc.home_fold)

    def _reset_return(self, meas: batch.BatchMeasure) -> tuple[Array, dict[str, Any]]:
        return self._first(self._obs_batch([self], meas), self._info_batch([self], meas), meas)

    # -- stepping (the base's protocol: check, set, physics, then these two batched) --------

    @staticmethod
    def measure_batch(envs: list[OrigamiSheetFoldEnv]) -> batch.BatchMeasure:
        """What a step measures in envs of one model, batched (a single env's step is the
        batch of one; the native vector env measures all its envs): fold angles, their rates,
        loop gaps, divergence, and how plates touch (a MuJoCo contact, a crease at the fold
        limit, plates sharing a vertex intersecting; not looked for where the state diverged).
        """
        first = envs[0]
        probe, ids = first.probe, first.probe.body_ids
        xpos = np.stack([e.data.xpos[ids] for e in envs])
        xmat = np.stack([e.data.xmat[ids] for e in envs])
        cvel = np.stack([e.data.cvel[ids] for e in envs])
        fold, loop = probe.measure_many(xpos, xmat)
        failure = [e._failure(gap) for e, gap in zip(envs, loop.tolist(), strict=True)]
        ok = np.array([f is None for f in failure])
        at_limit = np.zeros(len(envs), dtype=bool)
        crossed = np.zeros(len(envs), dtype=bool)
        if ok.any():
            at_limit[ok] = np.abs(fold[ok]).max(axis=1, initial=0.0) >= first._limit
            R, t = probe.poses(xpos[ok], xmat[ok])
            crossed[ok] = rigid.corner_pair_hits(first.mech.rigid, R, t).any(axis=-1)
        ncon = np.array([e.data.ncon for e in envs])
        kinds = batch.touch_kinds(ncon, at_limit, crossed)
        contact = [k if bad is None else None for k, bad in zip(kinds, failure, strict=True)]
        rates = probe.fold_rates(xpos, xmat, cvel)
        return batch.BatchMeasure(fold, rates, loop, failure, contact, np.zeros((len(envs), 0)))

    @staticmethod
    def complete_batch(
        envs: list[OrigamiSheetFoldEnv], actions: NDArray[np.float64], meas: batch.BatchMeasure
    ) -> batch.BatchStep:
        """The task's part of a step, batched: rewards, observations, info."""
        first = envs[0]
        targets = np.stack([e._targets() for e in envs])
        err = angle_dist(first.driving_batch(envs), targets)
        track = err.mean(axis=1) / np.pi
        penalty = np.where(meas.touching, first.contact_penalty, 0.0)
        reward, ctrl = batch.shaped_reward(1.0 - track, actions, first.ctrl_cost_weight, penalty)
        info = first._info_batch(envs, meas)
        info.update(
            reward_tracking=1.0 - track,
            reward_ctrl=ctrl,
            reward_contact=-penalty,
            is_success=(err.max(axis=1) < batch.SUCCESS_TOL) & ~meas.touching & ~meas.failed,
            failure=batch.object_column(meas.failure),
        )
        obs = first._obs_batch(envs, meas)  # always finite and in bounds
        obs = batch.observed(envs, obs, first.obs_box)
        return batch.BatchStep(obs, reward, meas.touching | meas.failed, info)
