"""OrigamiFold-v0 with panels that bend (``panels="compliant"``): any crease pattern, rigidly
foldable or not, on the bar-and-hinge model in MuJoCo.

The physics is :mod:`origami_sim.sim.compliant`'s (rigid triangles on spring hinges, the loops
closed by equalities carrying their springs as torques, contact between triangles that share
no vertex) or, with ``compliant_model="nodes"``, Origami Simulator's formulation
(:mod:`origami_sim.sim.compliant_nodes`), on the one env base
(:class:`~origami_sim.envs.base.OrigamiEnv`): the same options, checks, stepping protocol,
native vector env and randomisation as every other env.
"""

from __future__ import annotations

import dataclasses
import math
import os
from pathlib import Path
from typing import Any, ClassVar, Unpack

import gymnasium as gym
import mujoco
import numpy as np
from numpy.typing import NDArray

from origami_sim.angles import angle_dist
from origami_sim.envs import batch
from origami_sim.envs.base import RENDER_MODES, EnvOptions, OrigamiEnv
from origami_sim.errors import OrigamiError
from origami_sim.kinematics import compliant as bh
from origami_sim.kinematics.compliant_analysis import reached as fold_reached
from origami_sim.model import health
from origami_sim.patterns.read import read_pattern
from origami_sim.patterns.sheet import Sheet
from origami_sim.sim import compliant as cs

Array = NDArray[np.float64]

#: The fold percent an episode starts from (settled there: the flat state is a bifurcation
#: point, so the sheet starts a little folded on its assignment's branch, as the rigid envs'
#: home is 2° folded).
HOME_PERCENT = 0.02
#: Success: the fold reached within this of the target percent.
PERCENT_TOL = 0.02
#: The control period the default frame_skip aims at [s].
CONTROL_DT = 0.01


class OrigamiCompliantFoldEnv(OrigamiEnv):
    """
    ## Description
    Any crease pattern (a FOLD or SVG file, a :class:`~origami_sim.patterns.sheet.Sheet`, or
    the n² lattice's sheet with ``plates=``) with panels that bend: the bar-and-hinge model
    of :mod:`origami_sim.sim.compliant` in MuJoCo. The agent moves the fold percent (every
    crease's rest angle is percent × its target, Origami Simulator's slider) and must bring
    the fold the sheet reaches to a target p* and hold it there (the sheet settles short of
    the commanded percent where its creases' targets are not one rigid state, as a
    Miura-ori's ±180° are not: the controller has to find how far to command). Patterns that are not rigidly
    foldable (bases, birds, the hypar) fold too: their panels bend.

    ## Action Space
    `Box(-1, 1, (1,), float32)`: the fold percent moves by `action · max_rate · dt` (default
    max_rate = 0.5 per second), kept in [0, 1].

    ## Observation Space
    `Box(float64)` of size 2C + 3 (C creases, in ``sheet.creases`` order):

    | Num | Observation | Min | Max | Unit |
    |-----|-------------|-----|-----|------|
    | 0 .. C-1 | fold angle of every crease, from the triangles' poses | -π | π | rad |
    | C .. 2C-1 | their velocities | -inf | inf | rad/s |
    | 2C | the fold percent commanded | 0 | 1 | |
    | 2C+1 | the target p* | 0 | 1 | |
    | 2C+2 | the largest vertex strain (Origami Simulator's measure) | 0 | inf | |

    ## Rewards
    `reward = (1 - |reached - p*|) · (1 - ctrl_cost_weight · a²)`, ``reached`` the fold the
    sheet reached (its creases' fold angles projected on their targets, 0..1, as
    ``simulate --panels compliant`` reports ``fold_reached``). Each step earns [0, 1].
    `info`: the terms, ``fold_reached``, ``fold_percent``, ``strain_max``,
    ``strain_mean``, ``contacts`` (layers touching stop each other: MuJoCo contact, not an
    end), and ``is_success`` (within 0.02 of p*).

    ## Starting State
    The sheet settled at fold percent 0.02 on its assignment's branch (from the nudged flat
    state of :func:`origami_sim.kinematics.compliant.flat_seed`), joint velocities perturbed by
    N(0, reset_noise_scale²). p* is drawn uniformly in [0.05, 0.9], within what 75 % of the
    time limit reaches at max_rate, unless ``target`` is given; ``reset(options={"target":
    p})`` sets one episode's.

    ## Episode End
    Terminates on divergence (a MuJoCo warning, a non-finite state); truncated at
    ``max_episode_steps`` (300).

    ## Arguments
    `gym.make("OrigamiFold-v0", panels="compliant", fold=... | sheet=... | plates=N,
    pattern=0, compliant_model="panels", stiffness="sheet", crease_targets=None, target=None,
    frame_skip=None, max_rate=0.5, reset_noise_scale=1e-3,
    ctrl_cost_weight=0.01, physical=None, analytic_info=False, render_mode=None, width=480,
    height=480, camera="overview", time_limit=300, randomize=None)`. ``physical``: the
    sheet's side, thickness and density (:class:`~origami_sim.model.mjcf.Physical`; the
    compliant model runs without gravity, as its reference). ``frame_skip`` None: the
    control period nearest 10 ms (the model's step is set by its stiffest hinge).
    ``compliant_model="nodes"``: Origami Simulator's own formulation
    (:mod:`origami_sim.sim.compliant_nodes`: nodes on slide joints, bars as tendon springs,
    the hinges applied each step), whose cost per step grows linearly with the sheet; its
    bars are explicit springs, so it suits ``stiffness="origami-simulator"`` (Origami
    Simulator's default axial / crease / panel stiffness; "sheet": from the thickness and
    modulus, whose stiff bars need a step of microseconds). ``crease_targets``: {crease
    name: target fold angle [deg]} in place of the file's, as ``--crease-target``
    (:meth:`~origami_sim.patterns.sheet.Sheet.with_fold_angles`).
    ``analytic_info=True`` adds ``reference_error``: every crease against the quasi-static
    reference at the commanded percent (a Newton solve each step, from the last: ~50 ms on
    a 3x3 Miura-ori; it measures the equilibrium, so it is small only where the sheet has
    settled).
    """

    metadata: dict[str, Any] = {"render_modes": RENDER_MODES, "render_fps": 100}  # noqa: RUF012
    #: The step follows the model's stiffest hinge (frame_skip None: the control period
    #: nearest CONTROL_DT), the rate is the fold percent's [1/s], the reference costs a solve.
    default_options: ClassVar[EnvOptions] = {
        **OrigamiEnv.default_options,
        "frame_skip": None,  # type: ignore[typeddict-item]
        "max_rate": 0.5,
        "analytic_info": False,
    }

    def __init__(
        self,
        fold: str | os.PathLike[str] | None = None,
        sheet: Sheet | None = None,
        plates: int | None = None,
        pattern: int = 0,
        panels: str = "compliant",
        compliant_model: str = "panels",
        stiffness: str = "sheet",
        crease_targets: dict[str, float] | None = None,
        target: float | None = None,
        ctrl_cost_weight: float = 0.01,
        time_limit: int | None = batch.DEFAULT_TIME_LIMIT,
        **options: Unpack[EnvOptions],
    ) -> None:
        opt = self._options(dict(options))
        if panels != "compliant":
            raise OrigamiError(
                f"this env is the compliant panels' (panels='compliant'), got {panels!r}"
            )
        self.sheet = _the_sheet(fold, sheet, plates, pattern)
        if crease_targets is not None:
            if not isinstance(crease_targets, dict):
                raise OrigamiError(
                    "crease_targets must be a dict {crease name: target [deg]}, got "
                    f"{type(crease_targets).__name__}"
                )
            self.sheet = self.sheet.with_fold_angles(crease_targets)
        phys = self._physical(opt["physical"], len(self.sheet.plates()))
        model = bh.bar_and_hinge(
            self.sheet, bh.named_compliance(stiffness, phys.thickness, phys.side)
        )
        cm = cs.build_compliant(model, cs.physics_of(compliant_model, phys.density))
        self.compliant_model, self.stiffness = compliant_model, stiffness
        # Home first: the fold loop leaves the model on the step it runs on from its second
        # fold percent (the panel model's facet armature), which frame_skip is measured in.
        home_qpos = cs.fold_compliant(cm, [HOME_PERCENT]).qpos[-1].copy()
        step = float(cm.model.opt.timestep)
        if opt["frame_skip"] is None:
            opt["frame_skip"] = max(1, round(CONTROL_DT / step))
        self._setup_options(opt)
        self.phys, self.cm, self.mj_spec = phys, cm, None
        self.model, self.data = cm.model, mujoco.MjData(cm.model)
        self._diverged: str | None = None
        self._renderer, self._render_error, self._human = None, None, None
        self.crease_names = tuple(self.sheet.edge_names[int(e)] for e in self.sheet.creases)
        C = len(cm.bh.creases)
        self.home_qpos = home_qpos
        self._setup_randomization(opt["randomize"])
        self._setup_task(ctrl_cost_weight, 0.0, time_limit)
        self.fixed_target = None if target is None else _checked_percent(target, "target")
        self.target = self.fixed_target if self.fixed_target is not None else 0.5
        self.percent = HOME_PERCENT
        self.metadata = {"render_modes": RENDER_MODES, "render_fps": round(1.0 / self.dt)}
        self.action_space = gym.spaces.Box(-1.0, 1.0, (1,), dtype=np.float32)
        lo = np.concatenate([np.full(C, -np.pi), np.full(C, -np.inf), [0.0, 0.0, 0.0]])
        hi = np.concatenate([np.full(C, np.pi), np.full(C, np.inf), [1.0, 1.0, np.inf]])
        self.obs_box = gym.spaces.Box(lo, hi, dtype=np.float64)
        self.observation_space = self.obs_box
        self._ref_model = cs.reference_model(cm) if self.analytic_info else None
        self._ref_X: Array | None = None

    # -- the model's own copy (its rest angles are model parameters) ---------------------------

    def _own_model(self) -> None:
        super()._own_model()
        self.cm = dataclasses.replace(self.cm, model=self.model)

    def _fresh_copy(self) -> None:
        """A native vector env's sibling: always its own model (each env moves its own rest
        angles, and they live in the model)."""
        shared = not self.randomization.changes_model
        super()._fresh_copy()
        if shared:
            self._own_model()

    # -- physics ------------------------------------------------------------------------------

    def _apply_action(self, action: NDArray[np.float64]) -> None:
        """Move the fold percent by at most max_rate·dt, in [0, 1]."""
        self.percent = float(np.clip(self.percent + action[0] * self.max_rate * self.dt, 0, 1))
        self.cm.set_percent(self.percent)

    def _physics(self) -> None:
        """frame_skip MuJoCo steps, the forces MuJoCo does not apply itself before each: the
        panel model's loop springs (torques from the poses: MuJoCo has no spring on an
        equality-closed hinge), the node model's hinges (from the node positions)."""
        cm, m, d = self.cm, self.model, self.data
        try:
            if isinstance(cm, cs.CompliantModel) and not len(cm.loop_hinge):
                mujoco.mj_step(m, d, nstep=self.frame_skip)
            else:
                for _ in range(self.frame_skip):
                    cm.apply_springs(d)
                    mujoco.mj_step(m, d)
        except mujoco.FatalError as e:  # a crumpled sheet's contacts overflow MuJoCo's arena
            self._diverged = health.fatal(e, d)
            return
        self._diverged = health.diverged(d)

    def _reset_sim(self) -> None:
        self._randomize_physics()
        mujoco.mj_resetData(self.model, self.data)
        self.data.qpos[:] = self.home_qpos
        self.data.qvel[:] = self.reset_noise_scale * self.np_random.standard_normal(self.model.nv)
        self.percent = HOME_PERCENT
        self.cm.set_percent(self.percent)
        mujoco.mj_forward(self.model, self.data)
        self._diverged = None
        self._ref_X = None

    def reached(self, fold: Array) -> Array:
        """(...,) the fold reached: fold angles (..., C) projected on the targets (0..1)."""
        return fold_reached(self.cm.bh, fold)

    @staticmethod
    def measure_batch(envs: list[OrigamiCompliantFoldEnv]) -> batch.BatchMeasure:
        """Fold angles and rates of every crease, the vertex strain (the loops' opening: the
        triangles are rigid; its largest is the loop gap's column), divergence and contacts,
        for m envs."""
        creases = envs[0].cm.bh.creases
        fold = np.stack([e.cm.fold_angles(e.data, creases) for e in envs])
        rates = np.stack([e.cm.fold_rates(e.data, creases) for e in envs])
        strain = np.stack([bh.vertex_strain(e.cm.bh, e.cm.nodes(e.data)) for e in envs])
        failure = [e._diverged for e in envs]
        contact = ["contact" if e.data.ncon > 0 else None for e in envs]
        gaps = np.zeros((len(envs), 0))
        return batch.BatchMeasure(
            fold, rates, strain.max(axis=1), failure, contact, gaps, strain=strain
        )

    @staticmethod
    def complete_batch(
        envs: list[OrigamiCompliantFoldEnv], actions: NDArray[np.float64], meas: batch.BatchMeasure
    ) -> batch.BatchStep:
        first = envs[0]
        targets = np.array([e.target for e in envs])
        reached = first.reached(meas.fold)
        miss = np.minimum(np.abs(reached - targets), 1.0)
        reward, ctrl = batch.shaped_reward(
            1.0 - miss, actions, first.ctrl_cost_weight, np.zeros(len(envs))
        )
        percent = np.array([e.percent for e in envs])
        obs = np.concatenate(
            [np.clip(meas.fold, -np.pi, np.pi), meas.rates, percent[:, None], targets[:, None],
             meas.loop[:, None]], axis=1,
        )  # fmt: skip
        obs = np.where(np.isfinite(obs), obs, 0.0)
        obs = batch.observed(
            envs, np.clip(obs, first.obs_box.low, first.obs_box.high), first.obs_box
        )
        info: dict[str, Any] = {
            **batch.common_info(envs, meas, percent[:, None]),
            "fold_reached": reached,
            "fold_percent": percent,
            "target": targets,
            "strain_max": meas.loop,
            "strain_mean": meas.strain.mean(axis=1) if meas.strain is not None else meas.loop,
            "reward_tracking": 1.0 - miss,
            "reward_ctrl": ctrl,
            "is_success": (miss < PERCENT_TOL) & ~meas.failed,
            "failure": batch.object_column(meas.failure),
        }
        if first.analytic_info:
            info["reference_error"] = np.array(
                [e._reference_error(f) for e, f in zip(envs, meas.fold, strict=True)]
            )
        return batch.BatchStep(obs, reward, meas.failed, info)

    def _reference_error(self, fold: Array) -> float:
        """Every crease against the quasi-static reference at the commanded percent [rad]
        (the reference solved from its last state; NaN where it does not converge)."""
        assert self._ref_model is not None
        model = self._ref_model
        X = self._ref_X if self._ref_X is not None else bh.flat_seed(model)
        try:
            X, _, _ = bh.solve(model, model.rest(max(self.percent, 1e-3)), X)
        except OrigamiError:
            return math.nan
        self._ref_X = X
        ref = bh.hinge_angles(X, model.hinges)[model.creases]
        return float(angle_dist(fold, ref).max(initial=0.0))

    reset_keys: tuple[str, ...] = ("target",)

    def _reset_task(self, opts: dict[str, Any]) -> None:
        if "target" in opts:
            self.target = _checked_percent(opts["target"], "options['target']")
        elif self.fixed_target is None:
            reach = batch.reach_limit(self.max_rate, self.dt, self.time_limit)
            hi = max(0.05, min(0.9, HOME_PERCENT + reach))
            self.target = float(self.np_random.uniform(0.05, hi))


def _the_sheet(
    fold: str | os.PathLike[str] | None, sheet: Sheet | None, plates: int | None, pattern: int
) -> Sheet:
    """The one crease pattern the arguments give: a file, a Sheet, or the lattice's sheet."""
    given = [k for k, v in (("fold", fold), ("sheet", sheet), ("plates", plates)) if v is not None]
    if len(given) != 1:
        raise OrigamiError(
            "give one crease pattern: fold=PATH, sheet=Sheet or plates=N (the lattice), "
            f"got {', '.join(given) or 'none'}"
        )
    if sheet is not None:
        if not isinstance(sheet, Sheet):
            raise OrigamiError(
                f"sheet must be an origami_sim.patterns.sheet.Sheet, got {type(sheet).__name__}"
            )
        return sheet
    if fold is not None:
        return read_pattern(Path(fold))
    from origami_sim.patterns.trilattice import check_pattern, lattice_sheet, n_from_plates

    n = n_from_plates(plates, min_n=2)
    return lattice_sheet(n, check_pattern(n, pattern))


def _checked_percent(value: Any, what: str) -> float:
    try:
        p = float(value)
    except (TypeError, ValueError):
        raise OrigamiError(f"{what} must be a fold percent in [0, 1], got {value!r}") from None
    if not (math.isfinite(p) and 0.0 <= p <= 1.0):
        raise OrigamiError(f"{what} must be a fold percent in [0, 1], got {value!r}")
    return p
