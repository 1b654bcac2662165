"""Shared machinery of the origami environments: model, physics queries, stepping, rendering.

Physics queries live here (dm_control style: ``fold_angles()``, ``gaps()``, ``loop_gap()``,
``in_contact()``), task logic in the env classes. The MuJoCo model is the one the simulator
uses (:func:`origami_sim.model.mjcf.compile_model`), so an env and ``origami-sim simulate`` fold the
same mechanism.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, fields
from typing import Any, ClassVar, TypedDict, Unpack

import gymnasium as gym
import mujoco
import numpy as np
from numpy.typing import NDArray

from origami_sim.envs.batch import (
    BatchMeasure,
    BatchStep,
    checked_action,
    checked_time_limit,
    checked_weight,
    common_info,
    info_row,
    object_column,
    observed,
    reset_options,
    sanitize,
    touch_kinds,
)
from origami_sim.envs.randomize import RandomizedPhysics
from origami_sim.errors import OrigamiError
from origami_sim.kinematics.contact import vertex_pair_hits
from origami_sim.kinematics.lattice.compare import error_at_gaps
from origami_sim.kinematics.lattice.interference import folding_range
from origami_sim.kinematics.lattice.reference import ClosedFormReference
from origami_sim.kinematics.mechanism import lattice_mechanism_of
from origami_sim.model import health
from origami_sim.model.description import SheetDescription, from_sheet
from origami_sim.model.mjcf import Physical, compile_model
from origami_sim.outputs.render import CreaseLines
from origami_sim.patterns import names
from origami_sim.patterns.trilattice import (
    THETA_FLAT,
    Drive,
    check_drive,
    check_pattern,
    lattice,
    n_from_plates,
)
from origami_sim.sim.plates import PlateProbe
from origami_sim.sim.stepping import CREASE_LIMIT_TOL, LOOP_DIVERGED

Array = NDArray[np.float64]

RENDER_MODES = ["human", "rgb_array", "depth_array"]
#: What "human" needs: a display for MuJoCo's passive viewer (GLFW).
HEADLESS_HUMAN = (
    "render_mode='human' opens MuJoCo's viewer window and needs a display (DISPLAY or "
    "WAYLAND_DISPLAY); here there is none: use render_mode='rgb_array' for frames, or "
    "'origami-sim view' for a live web viewer you can open over SSH"
)


def hull_area(points: Array) -> float:
    """Area of the convex hull of 2-D points (Andrew's monotone chain, then the shoelace)."""
    pts = sorted(set(map(tuple, np.round(points, 12).tolist())))
    if len(pts) < 3:
        return 0.0

    def half(seq: list[tuple[float, float]]) -> list[tuple[float, float]]:
        out: list[tuple[float, float]] = []
        for p in seq:
            while (
                len(out) >= 2
                and (
                    (out[-1][0] - out[-2][0]) * (p[1] - out[-2][1])
                    - (out[-1][1] - out[-2][1]) * (p[0] - out[-2][0])
                )
                <= 0
            ):
                out.pop()
            out.append(p)
        return out

    lower, upper = half(pts), half(pts[::-1])
    hull = np.array(lower[:-1] + upper[:-1])
    x, y = hull[:, 0], hull[:, 1]
    return float(0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


def contact_kinds(
    ncon: NDArray[np.int_], fold: Array, plates: Array, env: OrigamiBaseEnv
) -> list[str | None]:
    """How plates touch in m states, or None per state: "contact" (a MuJoCo contact),
    "crease_limit" (the bevels of a crease meet face to face), "self_intersection" (plates
    that share only a vertex intersect away from it: MuJoCo cannot see those).

    Args:
        ncon: (m,) MuJoCo contact counts; fold: (m, C) fold angles [rad];
        plates: (m, F, 3, 3) plate corners [plate sides]; env: whose limit and pairs apply.
    """
    at_limit: NDArray[np.bool_] = np.asarray(np.abs(fold).max(axis=1, initial=0.0) >= env._limit)
    crossed: NDArray[np.bool_] = np.asarray(
        vertex_pair_hits(plates, env.probe.vertex_pairs).any(axis=1)
    )
    return touch_kinds(ncon, at_limit, crossed)


def lattice_observation(meas: BatchMeasure, *task: Array) -> Array:
    """(m, 2C + P + ...) the lattice tasks' observation: fold angles (clipped to ±π), their
    rates, pivot gaps (clipped to [0, 60°]), then the task's own columns ``task`` (m, ·)."""
    return np.concatenate(
        [np.clip(meas.fold, -np.pi, np.pi), meas.rates, np.clip(meas.gaps, 0.0, THETA_FLAT), *task],
        axis=1,
    )


class MujocoRendering:
    """render() and close() of an env with ``model``, ``data``, ``render_mode``, ``width``,
    ``height`` and ``camera``: offscreen "rgb_array" / "depth_array" through mujoco.Renderer
    (a failed GL context is never retried), "human" through MuJoCo's passive viewer where there
    is a display (else a RuntimeError naming rgb_array and origami-sim view)."""

    model: mujoco.MjModel
    data: mujoco.MjData
    render_mode: str | None
    width: int
    height: int
    camera: str
    _renderer: mujoco.Renderer | None = None
    _render_error: str | None = None
    _human: Any = None
    #: The creases drawn on the plates in "rgb_array" frames, coloured by assignment, as the
    #: job's video draws them (None: none; the compliant panels colour by strain instead).
    crease_lines: CreaseLines | None = None

    def render(self) -> NDArray[Any] | None:
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode=...")
            return None
        if self.render_mode == "human":
            self._render_human()
            return None
        if self._render_error is not None:
            # Never retry a GL context that failed: a second attempt can abort the process.
            raise RuntimeError(self._render_error)
        if self._renderer is None:
            try:
                self._renderer = mujoco.Renderer(self.model, self.height, self.width)
            except Exception as e:
                self._render_error = (
                    f"offscreen rendering is unavailable ({type(e).__name__}: {e}); on a "
                    "machine without a display set MUJOCO_GL=egl (or osmesa) before importing "
                    "mujoco, or import origami_sim first, which does it"
                )
                raise RuntimeError(self._render_error) from None
        r = self._renderer
        if self.render_mode == "depth_array":
            r.enable_depth_rendering()
        r.update_scene(self.data, camera=self.camera)
        if self.crease_lines is not None and self.render_mode == "rgb_array":
            self.crease_lines.add_to(self.model, self.data, r.scene)
        out = r.render().copy()
        if self.render_mode == "depth_array":
            r.disable_depth_rendering()
        return out

    def _render_human(self) -> None:
        """MuJoCo's passive viewer on this env's model and data, synced at each call."""
        import os

        if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
            raise RuntimeError(HEADLESS_HUMAN)
        if self._human is None:
            import mujoco.viewer

            self._human = mujoco.viewer.launch_passive(self.model, self.data)
        self._human.sync()

    def close(self) -> None:
        if getattr(self, "_human", None) is not None:
            self._human.close()
            self._human = None
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


class EnvOptions(TypedDict, total=False):
    """The keyword options every origami env takes, with the same meaning in each, checked in
    one place (:meth:`OrigamiEnv._setup_options`; defaults :attr:`OrigamiEnv.default_options`,
    which a class may change: the compliant env's).

    Attributes:
        frame_skip: MuJoCo steps per env step (40 x 0.25 ms: a 10 ms control step).
        max_rate: the drive's largest speed an action asks for [rad/s].
        reset_noise_scale: std of the reset's joint velocities [rad/s].
        render_mode, width, height, camera: Gymnasium's rendering options (offscreen
            "rgb_array" / "depth_array", or "human").
        physical: an :class:`~origami_sim.model.mjcf.Physical` (plate size, thickness,
            density, timestep).
        analytic_info: the kinematic cross-check in ``info`` (False: NaN there, faster).
        randomize: physics randomisation (True, a dict of ranges or a
            :class:`~origami_sim.envs.randomize.Randomization`).
    """

    frame_skip: int
    max_rate: float
    reset_noise_scale: float
    render_mode: str | None
    width: int
    height: int
    camera: str
    physical: Physical | None
    analytic_info: bool
    randomize: Any


class OrigamiEnv(
    RandomizedPhysics, MujocoRendering, gym.Env[NDArray[np.float64], NDArray[np.float32]]
):
    """The one base of every origami env, the lattice's and any crease pattern's, every task:
    the options' checks (:class:`EnvOptions`), the compiled model and its data, the stepping
    protocol the native vector env drives (:meth:`_check_action`, :meth:`_set_ctrl`,
    :meth:`_physics`, then the class's ``measure_batch`` and ``complete_batch``), the reset of
    the physics and rendering. A mechanism's base (:class:`OrigamiBaseEnv`, the lattice;
    :class:`~origami_sim.envs.sheet.OrigamiSheetFoldEnv`, any crease pattern) adds its probe
    and measurements, a task its rewards (not registered)."""

    metadata: dict[str, Any] = {"render_modes": RENDER_MODES, "render_fps": 25}  # noqa: RUF012
    #: The mechanism's probe of body poses (its ``body_ids`` are the plates'), set by its base.
    probe: Any

    #: The options' defaults (a class may change some: the compliant env's step and rate).
    default_options: ClassVar[EnvOptions] = {
        "frame_skip": 40,
        "max_rate": math.radians(30.0),
        "reset_noise_scale": 1e-3,
        "render_mode": None,
        "width": 480,
        "height": 480,
        "camera": "overview",
        "physical": None,
        "analytic_info": True,
        "randomize": None,
    }

    def _options(self, given: dict[str, Any]) -> dict[str, Any]:
        """The options given over the class's defaults; an unknown one is a TypeError, as a
        keyword the signature lacks would be."""
        unknown = sorted(set(given) - set(self.default_options))
        if unknown:
            raise TypeError(
                f"{type(self).__name__} got unknown option(s) {', '.join(unknown)}: the options "
                f"every env takes are {', '.join(self.default_options)}"
            )
        return {**self.default_options, **given}

    def _setup_options(self, opt: dict[str, Any]) -> None:
        """Check and keep the options every env takes (one-line errors naming the valid ones):
        ``opt`` from :meth:`_options`."""
        frame_skip, max_rate, noise = opt["frame_skip"], opt["max_rate"], opt["reset_noise_scale"]
        render_mode, width, height, camera = (
            opt[k] for k in ("render_mode", "width", "height", "camera")
        )
        if isinstance(frame_skip, bool) or not isinstance(frame_skip, int) or frame_skip < 1:
            raise OrigamiError(f"frame_skip must be a positive integer, got {frame_skip!r}")
        if not (isinstance(max_rate, (int, float)) and math.isfinite(max_rate) and max_rate > 0):
            raise OrigamiError(f"max_rate must be a positive rate [rad/s], got {max_rate!r}")
        if not (isinstance(noise, (int, float)) and math.isfinite(noise) and noise >= 0):
            raise OrigamiError(f"reset_noise_scale must be >= 0, got {noise!r}")
        if render_mode is not None and render_mode not in RENDER_MODES:
            raise OrigamiError(
                f"render_mode must be one of {', '.join(RENDER_MODES)} or None, got {render_mode!r}"
            )
        if camera not in names.CAMERAS:
            raise OrigamiError(f"camera must be one of {', '.join(names.CAMERAS)}, got {camera!r}")
        for what, v in (("width", width), ("height", height)):
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise OrigamiError(f"{what} must be a positive number of pixels, got {v!r}")
        self.frame_skip = frame_skip
        self.max_rate = float(max_rate)
        self.reset_noise_scale = float(noise)
        self.render_mode = render_mode
        self.width, self.height, self.camera = width, height, camera
        self.analytic_info = bool(opt["analytic_info"])

    @staticmethod
    def _physical(physical: Any, plates: int) -> Physical:
        """``physical`` (default :class:`Physical`) checked and resolved for ``plates``."""
        if physical is not None and not isinstance(physical, Physical):
            raise OrigamiError(
                f"physical must be an origami_sim.model.mjcf.Physical, got {physical!r}"
            )
        return (physical if physical is not None else Physical()).resolve(plates)

    def _setup_model(self, desc: Any, phys: Physical, randomize: Any) -> None:
        """Compile ``desc`` with ``phys`` (resolved), make its data and randomisation, and the
        action space (one entry per actuator)."""
        self.phys = phys
        # Not "spec": Gymnasium keeps the EnvSpec there (gym.make sets it, wrappers copy it).
        self.mj_spec, self.model, self.layout = compile_model(desc, phys)
        self.data = mujoco.MjData(self.model)
        self._setup_randomization(randomize)
        self._home = self.model.key(names.HOME_KEY).id
        self.crease_lines = CreaseLines.of_sheet(desc, phys.side, phys.thickness)
        self._act_qadr = self.model.jnt_qposadr[self.model.actuator_trnid[:, 0]]
        self.ctrl_lo = self.model.actuator_ctrlrange[:, 0].copy()
        self.ctrl_hi = self.model.actuator_ctrlrange[:, 1].copy()
        self._limit = phys.fold_limit - CREASE_LIMIT_TOL
        # Gymnasium wants render_fps == round(1/dt) on the instance.
        self.metadata = {"render_modes": RENDER_MODES, "render_fps": round(1.0 / self.dt)}
        self.action_space = gym.spaces.Box(-1.0, 1.0, (self.model.nu,), dtype=np.float32)
        self._renderer: mujoco.Renderer | None = None
        self._render_error: str | None = None
        self._human: Any = None
        self._diverged: str | None = None

    @property
    def dt(self) -> float:
        """Control period [s]: frame_skip MuJoCo steps."""
        return float(self.model.opt.timestep * self.frame_skip)

    def _poses(self) -> tuple[Array, Array]:
        ids = self.probe.body_ids
        return self.data.xpos[ids], self.data.xmat[ids]

    def _check_action(self, action: Any) -> NDArray[np.float64]:
        return checked_action(action, self.action_space.shape, flatten=True)

    def _set_ctrl(self, action: NDArray[np.float64]) -> None:
        """Apply an action (through the randomisation's noise and delay)."""
        self._apply_action(self._actuation(action))

    def _apply_action(self, action: NDArray[np.float64]) -> None:
        """Move the servo targets by at most max_rate·dt (clipped to the actuator range)."""
        ctrl = self.data.ctrl + action * self.max_rate * self.dt
        self.data.ctrl[:] = np.clip(ctrl, self.ctrl_lo, self.ctrl_hi)

    def _physics(self) -> None:
        """Step frame_skip times (MuJoCo only: safe to run in a thread, mj_step drops the GIL).

        One call of frame_skip steps, as Gymnasium's MuJoCo envs step: a Python loop of single
        steps (to stop at the first contact) cost the vector env a fifth of its physics time
        in GIL hand-offs. A step that makes contact ends the episode either way."""
        try:
            mujoco.mj_step(self.model, self.data, nstep=self.frame_skip)
        except mujoco.FatalError as e:  # an error, not a warning (its arena overflowing)
            self._diverged = health.fatal(e, self.data)
            return
        # MuJoCo counts its warnings (and resets a blown-up state itself): checking once per
        # control step sees every one of them.
        self._diverged = health.diverged(self.data)

    def step(self, action: Any) -> tuple[Array, float, bool, bool, dict[str, Any]]:
        a = self._check_action(action)
        self._set_ctrl(a)
        self._physics()
        cls = type(self)
        out = cls.complete_batch([self], a[None], cls.measure_batch([self])).row(0)
        if self.render_mode == "human":
            self.render()
        return out

    @staticmethod
    def measure_batch(envs: list[Any]) -> BatchMeasure:
        """What a step measures, for envs of one model, batched (the mechanism's base)."""
        raise NotImplementedError

    @staticmethod
    def complete_batch(
        envs: list[Any], actions: NDArray[np.float64], meas: BatchMeasure
    ) -> BatchStep:
        """The task's part of a step for envs of one class: rewards, observations and info
        from the actions taken (m, U) and the states measured after them, batched."""
        raise NotImplementedError

    #: The keys ``reset(options=...)`` takes (a ValueError names the valid ones).
    reset_keys: tuple[str, ...] = ()
    #: The task's observation Box (each task sets it before its first reset).
    obs_box: Any

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[Array, dict[str, Any]]:
        """Gymnasium's reset, the same steps in every env: seed, check the options, the
        physics (:meth:`_reset_sim`), the task's own part (:meth:`_reset_task`: its target),
        then the first observation and info (:meth:`_reset_return`)."""
        super().reset(seed=seed)
        opts = reset_options(options, self.reset_keys)
        self._reset_sim()
        self._reset_task(opts)
        return self._reset_return(type(self).measure_batch([self]))

    def _reset_task(self, opts: dict[str, Any]) -> None:
        """The task's part of a reset, after the physics' (its target from ``opts``, else
        drawn from the env's generator)."""

    def _reset_return(self, meas: BatchMeasure) -> tuple[Array, dict[str, Any]]:
        """The first observation and info: the task's step code with an idle action."""
        idle = np.zeros((1, *(self.action_space.shape or ())))
        out = type(self).complete_batch([self], idle, meas)
        return out.obs[0], info_row(out.info, 0)

    def _first(
        self, obs: Array, info: dict[str, NDArray[Any]], meas: BatchMeasure
    ) -> tuple[Array, dict[str, Any]]:
        """A one-env batch's observations (1, D) with this env's observation noise, and its
        info columns, as reset returns them, with the measurement's ``failure``
        (:data:`COMMON_INFO`)."""
        info = {"failure": object_column(meas.failure), **info}
        return observed([self], obs, self.obs_box)[0], info_row(info, 0)

    def _reset_sim(self) -> None:
        """This episode's physics (randomised), the home keyframe, joint velocities perturbed
        by N(0, reset_noise_scale²) (velocities only: perturbing positions would open the
        loops)."""
        self._randomize_physics()
        mujoco.mj_resetDataKeyframe(self.model, self.data, self._home)
        noise = self.reset_noise_scale * self.np_random.standard_normal(self.model.nv)
        self.data.qvel[:] = noise
        mujoco.mj_forward(self.model, self.data)
        self._diverged = None  # a new episode: the last one's divergence is not this one's

    def _failure(self, loop: float) -> str | None:
        """Why the state is no good (MuJoCo's warning, loops apart), or None."""
        if self._diverged is not None:
            return self._diverged
        if loop > LOOP_DIVERGED:
            return f"the loops came apart (gap {loop:.2g} plate sides)"
        return None

    def _setup_task(
        self, ctrl_cost_weight: Any, contact_penalty: Any = 0.0, time_limit: Any = None
    ) -> None:
        """Check and keep what every task's reward and targets take (one-line errors): the
        control cost's weight and the contact penalty (finite numbers >= 0), and the episode
        length [steps] its random targets are drawn for (a positive int or None: no limit;
        :func:`.batch.reach_limit`)."""
        self.ctrl_cost_weight = checked_weight("ctrl_cost_weight", ctrl_cost_weight)
        self.contact_penalty = checked_weight("contact_penalty", contact_penalty)
        self.time_limit = checked_time_limit(time_limit)

    #: A diverged state's observation made finite and in bounds (:func:`.batch.sanitize`).
    sanitize = staticmethod(sanitize)


@dataclass(frozen=True, eq=False)
class LatticeEnvDescription(SheetDescription):
    """``env.desc`` of the lattice's envs: the model's SheetDescription, which still answers
    the names of the lattice's own model description (gone in 0.2) for a release, each with a
    DeprecationWarning: ``pattern`` (now ``env.crease_pattern``) and ``home_gaps`` (now
    ``env.home_gaps``)."""

    old_pattern: Any = None
    old_home_gaps: Any = None

    @classmethod
    def of(cls, desc: SheetDescription, pattern: Any, home_gaps: Array) -> LatticeEnvDescription:
        own = {f.name: getattr(desc, f.name) for f in fields(SheetDescription)}
        return cls(**own, old_pattern=pattern, old_home_gaps=home_gaps)

    @property
    def pattern(self) -> Any:
        _renamed("desc.pattern", "crease_pattern")
        return self.old_pattern

    @property
    def home_gaps(self) -> Array:
        _renamed("desc.home_gaps", "home_gaps")
        return np.asarray(self.old_home_gaps)


def _renamed(old: str, new: str) -> None:
    warnings.warn(
        f"env.{old} is env.{new} since 0.2 (env.desc is the model's SheetDescription); the "
        "old name goes in 0.3",
        DeprecationWarning,
        stacklevel=3,
    )


class OrigamiBaseEnv(OrigamiEnv):
    """The n² lattice's env base, under :class:`OrigamiFoldEnv`, :class:`OrigamiCompactEnv`
    and the Branch and Shape tasks (not registered).

    The model is the one pipeline's (the lattice's sheet through
    :func:`~origami_sim.kinematics.mechanism.mechanism_of` and
    :func:`~origami_sim.model.description.from_sheet`, as ``origami-sim simulate --plates``
    folds it); the tasks speak the lattice's terms on it: its crease order, its pivots' gaps θ
    (the servos' coordinates are the gaps' closings, flat - θ: an action moves θ's target, as
    it did on the lattice's own model) and its plates' corners (:class:`PlateProbe`)."""

    def __init__(
        self,
        plates: int = 9,
        pattern: int = 0,
        drive: Drive = "symmetric",
        **options: Unpack[EnvOptions],
    ) -> None:
        opt = self._options(dict(options))
        self.n = n_from_plates(plates)
        if self.n < 2:
            raise OrigamiError("plates must be >= 4: a single plate has no drive")
        self.pattern = check_pattern(self.n, pattern)
        self.drive = check_drive(drive)
        self._setup_options(opt)
        phys = self._physical(opt["physical"], self.n * self.n)
        self.lattice = lattice(self.n)
        self.mech = lattice_mechanism_of(self.n, self.pattern, phys.fold_limit, self.drive)
        desc = from_sheet(self.mech)
        self._setup_model(desc, phys, opt["randomize"])
        self.crease_pattern = self.lattice.crease_pattern
        self.crease_names = self.crease_pattern.crease_names
        self.n_pivots = self.n - 1
        self.probe = PlateProbe(
            self.model, self.layout, self.crease_pattern, self.lattice.pivot_table, phys.side,
            desc.unit,
        )  # fmt: skip
        self.range = folding_range(self.n, self.pattern, fold_limit=phys.fold_limit)
        # The servos move the gaps' closings (flat - θ), within the folding range.
        piv = self.mech.drive.pivots
        assert piv is not None  # the lattice's drive is its pivots
        self._flat_gap = float(piv.flat.mean())
        self.ctrl_lo[:] = self._flat_gap - THETA_FLAT
        self.ctrl_hi[:] = self._flat_gap - self.range.end
        #: (P,) the pivot gaps at home [rad] (the gaps the home state's fold angles place).
        self.home_gaps = ClosedFormReference(self.mech.rigid).gaps(desc.home_fold)
        self.desc = LatticeEnvDescription.of(desc, self.crease_pattern, self.home_gaps)
        self.obs_box = None  # the task's observation Box, set by each task

    def _apply_action(self, action: NDArray[np.float64]) -> None:
        """Move θ's servo targets by at most max_rate·dt: their closings the other way."""
        super()._apply_action(-action)

    # -- physics queries ------------------------------------------------------------------------

    def measure(self) -> tuple[Array, Array, float]:
        """Fold angles (C,) [rad], pivot gaps (P,) [rad], loop gap [plate sides]."""
        fold, gaps, loop = self.probe.measure(*self._poses())
        return fold, gaps, float(loop)

    def fold_rates(self) -> Array:
        return self.probe.fold_rates(*self._poses(), self.data.cvel[self.probe.body_ids])

    def vertex_positions(self) -> Array:
        """(V, 3) vertex positions [plate sides]."""
        return self.probe.vertex_positions(*self._poses())

    def contact_kind(self, fold: Array | None = None) -> str | None:
        """How plates touch now, or None (see :func:`contact_kinds`)."""
        if fold is None:
            fold = self.measure()[0]
        xpos, xmat = self._poses()
        P = self.probe.vertices(xpos, xmat)[None]
        return contact_kinds(np.array([self.data.ncon]), fold[None], P, self)[0]

    def in_contact(self, fold: Array | None = None) -> bool:
        """Whether any two plates touch (see :meth:`contact_kind`)."""
        return self.contact_kind(fold) is not None

    def drive_angles(self) -> Array:
        """Actuated drive angles θ [rad] (the driven pivots' gaps, from their joints'
        closings)."""
        return self._flat_gap - np.array(self.data.qpos[self._act_qadr], dtype=np.float64)

    def drive_targets(self) -> Array:
        """The servos' targets as drive angles θ [rad] (their controls are the closings)."""
        return self._flat_gap - np.array(self.data.ctrl, dtype=np.float64)

    @staticmethod
    def measure_batch(envs: list[OrigamiBaseEnv]) -> BatchMeasure:
        """What a step measures, for envs of one model, in one batched NumPy call (a single
        env's step is the batch of one; the native vector env measures all its envs)."""
        first = envs[0]
        ids = first.probe.body_ids
        xpos = np.stack([e.data.xpos[ids] for e in envs])
        xmat = np.stack([e.data.xmat[ids] for e in envs])
        cvel = np.stack([e.data.cvel[ids] for e in envs])
        plates = first.probe.vertices(xpos, xmat)
        fold, gaps, loop = first.probe.measure(xpos, xmat, plates)
        rates = first.probe.fold_rates(xpos, xmat, cvel)
        ncon = np.array([e.data.ncon for e in envs])
        kinds = contact_kinds(ncon, fold, plates, first)
        failure = [e._failure(x) for e, x in zip(envs, loop.tolist(), strict=True)]
        return BatchMeasure(fold, rates, loop, failure, kinds, gaps, plates)

    @staticmethod
    def _info_batch(envs: list[Any], meas: BatchMeasure) -> dict[str, NDArray[Any]]:
        """The info columns every lattice task shares (see the envs' manuals)."""
        first = envs[0]
        error = np.full(len(envs), np.nan)
        if first.analytic_info:  # closed form at the measured gaps (~0.2 ms for nine plates)
            analytic, err = error_at_gaps(first.n, first.pattern, meas.gaps, meas.fold)
            ok = np.isfinite(analytic).all(axis=1)
            error[ok] = np.abs(err[ok]).max(axis=1)
        info = {
            **common_info(envs, meas, meas.gaps),
            "drive_angles": meas.gaps,  # the older name of "driving"
            "loop_gap": meas.loop,
            "contact": meas.touching,
            "analytic_error": error,  # the older name of "reference_error" (NaN without it)
        }
        if first.analytic_info:
            info["reference_error"] = error
        return info

    # -- helpers --------------------------------------------------------------------------------

    def target_range(self, margin: float = math.radians(2.0)) -> tuple[float, float]:
        """Drive targets the pattern reaches without interference (θ, [rad])."""
        lo = self.range.end + margin
        hi = THETA_FLAT - margin
        if lo >= hi:
            lo = hi = 0.5 * (self.range.end + THETA_FLAT)
        return lo, hi
