"""Shared machinery of the origami environments: model, physics queries, stepping, rendering.

Physics queries live here (dm_control style: ``fold_angles()``, ``gaps()``, ``loop_gap()``,
``in_contact()``), task logic in the env classes. The MuJoCo model is the one the simulator
uses (:func:`origami_sim.mjcf.compile_model`), so an env and ``origami-sim simulate`` fold the
same mechanism.
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np
from numpy.typing import NDArray

from origami_sim import health, names
from origami_sim.compare import error_at_gaps
from origami_sim.description import ModelDescription, from_lattice
from origami_sim.errors import OrigamiError
from origami_sim.kinematics.interference import folding_range, vertex_pair_hits
from origami_sim.mjcf import Physical, compile_model
from origami_sim.sim import CREASE_LIMIT_TOL, LOOP_DIVERGED, Probe
from origami_sim.trilattice import THETA_FLAT, Drive, check_drive, check_pattern, n_from_plates

Array = NDArray[np.float64]

RENDER_MODES = ["human", "rgb_array", "depth_array"]
#: What "human" needs: a display for MuJoCo's passive viewer (GLFW).
HEADLESS_HUMAN = (
    "render_mode='human' opens MuJoCo's viewer window and needs a display (DISPLAY or "
    "WAYLAND_DISPLAY); here there is none: use render_mode='rgb_array' for frames, or "
    "'origami-sim view' for a live web viewer you can open over SSH"
)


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
    return [
        "contact" if c > 0 else "crease_limit" if lim else "self_intersection" if x else None
        for c, lim, x in zip(ncon.tolist(), at_limit.tolist(), crossed.tolist(), strict=True)
    ]


def checked_action(
    action: Any, shape: tuple[int, ...] | None, *, flatten: bool = False
) -> NDArray[np.float64]:
    """``action`` as float64 of ``shape`` (after ``reshape(-1)`` with ``flatten``), finite,
    clipped to [-1, 1] (documented in the envs' manuals); else a ValueError naming why."""
    a = np.asarray(action, dtype=np.float64)
    if flatten:
        a = a.reshape(-1)
    if a.shape != shape:
        raise ValueError(f"action must have shape {shape}, got {a.shape}")
    if not np.isfinite(a).all():
        raise ValueError(f"action must be finite (no NaN or inf), got {a.tolist()}")
    return np.clip(a, -1.0, 1.0)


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


class OrigamiBaseEnv(MujocoRendering, gym.Env[NDArray[np.float64], NDArray[np.float32]]):
    """Common base of :class:`OrigamiFoldEnv` and :class:`OrigamiCompactEnv` (not registered)."""

    metadata: dict[str, Any] = {"render_modes": RENDER_MODES, "render_fps": 100}  # noqa: RUF012

    def __init__(
        self,
        plates: int = 9,
        pattern: int = 0,
        drive: Drive = "symmetric",
        frame_skip: int = 40,
        max_rate: float = math.radians(30.0),
        reset_noise_scale: float = 1e-3,
        render_mode: str | None = None,
        width: int = 480,
        height: int = 480,
        camera: str = "overview",
        physical: Physical | None = None,
        analytic_info: bool = True,
    ) -> None:
        self.analytic_info = bool(analytic_info)
        self.n = n_from_plates(plates)
        if self.n < 2:
            raise OrigamiError("plates must be >= 4: a single plate has no drive")
        self.pattern = check_pattern(self.n, pattern)
        self.drive = check_drive(drive)
        if isinstance(frame_skip, bool) or not isinstance(frame_skip, int) or frame_skip < 1:
            raise OrigamiError(f"frame_skip must be a positive integer, got {frame_skip!r}")
        if not (math.isfinite(max_rate) and max_rate > 0):
            raise OrigamiError(f"max_rate must be a positive rate [rad/s], got {max_rate!r}")
        if not (math.isfinite(reset_noise_scale) and reset_noise_scale >= 0):
            raise OrigamiError(f"reset_noise_scale must be >= 0, got {reset_noise_scale!r}")
        if render_mode is not None and render_mode not in RENDER_MODES:
            raise OrigamiError(
                f"render_mode must be one of {', '.join(RENDER_MODES)} or None, got {render_mode!r}"
            )
        if camera not in names.CAMERAS:
            raise OrigamiError(f"camera must be one of {', '.join(names.CAMERAS)}, got {camera!r}")
        self.frame_skip = frame_skip
        self.max_rate = float(max_rate)
        self.reset_noise_scale = float(reset_noise_scale)
        self.render_mode = render_mode
        self.width, self.height, self.camera = width, height, camera
        if physical is not None and not isinstance(physical, Physical):
            raise OrigamiError(f"physical must be an origami_sim.mjcf.Physical, got {physical!r}")
        self.phys = (physical or Physical()).resolve(self.n * self.n)
        self.desc: ModelDescription = from_lattice(
            self.n, self.pattern, self.drive, fold_limit=self.phys.fold_limit
        )
        _, self.model, self.layout = compile_model(self.desc, self.phys)
        self.data = mujoco.MjData(self.model)
        self.probe = Probe(self.model, self.desc, self.layout, self.phys.side)
        self._home = self.model.key(names.HOME_KEY).id
        jnt = self.model.actuator_trnid[:, 0]
        self._act_qadr = self.model.jnt_qposadr[jnt]
        self.ctrl_lo = self.model.actuator_ctrlrange[:, 0].copy()
        self.ctrl_hi = self.model.actuator_ctrlrange[:, 1].copy()
        self.range = folding_range(self.n, self.pattern, fold_limit=self.phys.fold_limit)
        self._limit = self.phys.fold_limit - CREASE_LIMIT_TOL
        # Gymnasium wants render_fps == round(1/dt) on the instance.
        self.metadata = {"render_modes": RENDER_MODES, "render_fps": round(1.0 / self.dt)}
        self.action_space = gym.spaces.Box(-1.0, 1.0, (self.model.nu,), dtype=np.float32)
        self._renderer: mujoco.Renderer | None = None
        self._render_error: str | None = None
        self._human: Any = None
        self.obs_box: Any = None  # the task's observation Box, set by each task
        self._diverged: str | None = None

    # -- physics queries ------------------------------------------------------------------------

    @property
    def dt(self) -> float:
        """Control period [s]: frame_skip MuJoCo steps."""
        return float(self.model.opt.timestep * self.frame_skip)

    def _poses(self) -> tuple[Array, Array]:
        ids = self.probe.body_ids
        return self.data.xpos[ids], self.data.xmat[ids]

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
        """Actuated drive angles [rad] (joint coordinates of the driven pivots)."""
        return np.array(self.data.qpos[self._act_qadr], dtype=np.float64)

    # -- stepping -------------------------------------------------------------------------------

    def _check_action(self, action: Any) -> NDArray[np.float64]:
        return checked_action(action, self.action_space.shape)

    def _set_ctrl(self, action: NDArray[np.float64]) -> None:
        """Move the drive targets by at most max_rate·dt (clipped to the actuator range)."""
        ctrl = self.data.ctrl + action * self.max_rate * self.dt
        self.data.ctrl[:] = np.clip(ctrl, self.ctrl_lo, self.ctrl_hi)

    def _physics(self) -> None:
        """Step frame_skip times (MuJoCo only: safe to run in a thread, mj_step drops the GIL).

        One call of frame_skip steps, as Gymnasium's MuJoCo envs step: a Python loop of single
        steps (to stop at the first contact) cost the vector env a fifth of its physics time
        in GIL hand-offs. A step that makes contact ends the episode either way."""
        mujoco.mj_step(self.model, self.data, nstep=self.frame_skip)
        # MuJoCo counts its warnings (and resets a blown-up state itself): checking once per
        # control step sees every one of them.
        self._diverged = health.diverged(self.data)

    def _advance(self, action: NDArray[np.float64]) -> None:
        """Move the drive targets by at most max_rate·dt and step frame_skip times."""
        self._set_ctrl(action)
        self._physics()

    def step(self, action: Any) -> tuple[Array, float, bool, bool, dict[str, Any]]:
        a = self._check_action(action)
        self._advance(a)
        fold, gaps, loop = self.measure()
        return self._complete(a, (fold, gaps, loop, self.in_contact(fold)))

    @staticmethod
    def measure_batch(envs: list[OrigamiBaseEnv]) -> list[tuple[Array, Array, float, bool]]:
        """What :meth:`step` measures, for envs of one model in one batched NumPy call (the
        native vector env's hook): per env fold angles, gaps, loop gap, whether plates touch."""
        if not envs:
            return []
        first = envs[0]
        ids = first.probe.body_ids
        xpos = np.stack([e.data.xpos[ids] for e in envs])
        xmat = np.stack([e.data.xmat[ids] for e in envs])
        plates = first.probe.vertices(xpos, xmat)
        fold, gaps, loop = first.probe.measure(xpos, xmat, plates)
        ncon = np.array([e.data.ncon for e in envs])
        kinds = contact_kinds(ncon, fold, plates, first)
        return [(fold[k], gaps[k], float(loop[k]), kinds[k] is not None) for k in range(len(envs))]

    def _complete(
        self, a: NDArray[np.float64], measured: tuple[Array, Array, float, bool]
    ) -> tuple[Array, float, bool, bool, dict[str, Any]]:
        """The step's return from the action taken and the state measured after it: fold
        angles, gaps, loop gap and whether plates touch (the task's part; the vector env
        measures all its envs at once and calls this)."""
        raise NotImplementedError

    def _reset_sim(self) -> None:
        mujoco.mj_resetDataKeyframe(self.model, self.data, self._home)
        noise = self.reset_noise_scale * self.np_random.standard_normal(self.model.nv)
        # Velocities only: perturbing positions would open the loops.
        self.data.qvel[:] = noise
        mujoco.mj_forward(self.model, self.data)

    def _common_info(
        self, fold: Array, gaps: Array, loop: float, contact: bool | None = None
    ) -> dict[str, Any]:
        error = float("nan")
        if self.analytic_info:  # closed form at the measured gaps (~0.2 ms for nine plates)
            analytic, err = error_at_gaps(self.n, self.pattern, gaps[None, :], fold[None, :])
            if np.isfinite(analytic).all():
                error = float(np.abs(err).max())
        return {
            "drive_angles": gaps.copy(),
            "fold_angles": fold.copy(),
            "loop_gap": loop,
            "contact": self.in_contact(fold) if contact is None else contact,
            "analytic_error": error,
            "diverged": self._diverged,
        }

    def _failure(self, loop: float) -> str | None:
        if self._diverged is not None:
            return self._diverged
        if loop > LOOP_DIVERGED:
            return f"loops came apart (gap {loop:.2g})"
        return None

    def _finish(
        self, obs: Array, reward: float, contact: bool, failure: str | None, info: dict[str, Any]
    ) -> tuple[Array, float, bool, bool, dict[str, Any]]:
        """The step's return: terminated on contact or failure (then the observation is made
        finite and in bounds); truncation is left to the TimeLimit wrapper."""
        if failure is not None:
            obs = self.sanitize(obs, self.obs_box)
        return obs, float(reward), bool(contact or failure is not None), False, info

    @staticmethod
    def sanitize(obs: Array, box: gym.spaces.Box) -> Array:
        """A diverged state's observation made finite and in bounds (the episode ends on it).

        (np.nan_to_num is avoided on the hot path: it builds an np.finfo per call, ~0.2 ms.)
        """
        obs = np.where(np.isfinite(obs), obs, 0.0)
        return np.asarray(np.clip(obs, box.low, box.high), dtype=np.float64)

    # -- helpers --------------------------------------------------------------------------------

    def target_range(self, margin: float = math.radians(2.0)) -> tuple[float, float]:
        """Drive targets the pattern reaches without interference (θ, [rad])."""
        lo = self.range.end + margin
        hi = THETA_FLAT - margin
        if lo >= hi:
            lo = hi = 0.5 * (self.range.end + THETA_FLAT)
        return lo, hi
