"""The batched step protocol every origami task speaks, the lattice's and any crease
pattern's, single env or native vector env: what a step measures in m states
(:class:`BatchMeasure`), what it returns (:class:`BatchStep`), and the pieces every task builds
its step from (the action checks, the shaped reward, the info columns every env gives, the
episode length targets are drawn for, the observation's noise and a diverged state's
sanitising). Pure NumPy on what the envs measured: no model, no env class.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np
from numpy.typing import NDArray

from origami_sim.errors import OrigamiError

Array = NDArray[np.float64]


def touch_kinds(
    ncon: NDArray[np.int_], at_limit: NDArray[np.bool_], crossed: NDArray[np.bool_]
) -> list[str | None]:
    """Per state "contact" (MuJoCo contacts: ncon > 0), else "crease_limit" (at_limit), else
    "self_intersection" (crossed), else None: the order every env reports them in."""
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


def checked_actions(actions: NDArray[np.float64], which: list[int]) -> NDArray[np.float64]:
    """The vector env's rows ``which`` of ``actions`` (N, ...), finite (else a ValueError
    naming the first env whose action is not), clipped to [-1, 1]."""
    a = actions[which]
    finite = np.isfinite(a).all(axis=tuple(range(1, a.ndim)))
    if not finite.all():
        k = int(np.argmin(finite))
        raise ValueError(
            f"action of env {which[k]} must be finite (no NaN or inf), got {a[k].tolist()}"
        )
    return np.clip(a, -1.0, 1.0)


#: A Fold task succeeds while its drive is within this of the target [rad].
SUCCESS_TOL = math.radians(1.0)
#: Targets are drawn within what this fraction of the time limit reaches at the full rate.
REACH_FRACTION = 0.75


def shaped_reward(
    task: Array, actions: NDArray[np.float64], ctrl_cost_weight: float, penalty: Array
) -> tuple[Array, Array]:
    """Per-step reward ``task · (1 - ctrl_cost_weight · mean(a²)) - penalty`` and its control
    term. ``task`` in [0, 1] and the control factor in [0, 1] (mean over the action's entries,
    each in [-1, 1]) keep a step's reward non-negative until the contact penalty, which comes
    with termination: ending an episode early never pays (the steps it gives up earn >= 0).

    Args: task (m,), actions (m, U), penalty (m,). Returns reward (m,), control term (m,)
    (the reward minus it minus the penalty is ``task``)."""
    small = 1.0 - ctrl_cost_weight * (actions * actions).mean(axis=1)
    small = np.clip(small, 0.0, 1.0)
    task = np.clip(task, 0.0, 1.0)
    return task * small - penalty, task * (small - 1.0)


#: The episode length [steps] targets are drawn for by default (the registered time limit).
DEFAULT_TIME_LIMIT = 300


def reach_limit(rate: float, dt: float, steps: int | None) -> float:
    """How far [rad] a servo target moved at ``rate`` [rad/s] every ``dt`` [s] travels in
    REACH_FRACTION of ``steps`` (inf for None): a target beyond it cannot be reached and held
    within an episode of that length. (The env cannot see the TimeLimit wrapped around it, so
    it is told the length: the envs' ``time_limit`` argument.)"""
    return math.inf if steps is None else REACH_FRACTION * rate * dt * float(steps)


def checked_time_limit(steps: Any) -> int | None:
    """The envs' ``time_limit`` argument: a positive int or None, else an OrigamiError."""
    if steps is None:
        return None
    if isinstance(steps, bool) or not isinstance(steps, int) or steps < 1:
        raise OrigamiError(f"time_limit must be a positive number of steps or None, got {steps!r}")
    return steps


def checked_weight(name: str, value: Any) -> float:
    """A task's reward weight or penalty ``name``: a finite number >= 0, else an OrigamiError
    (a negative control cost would pay for thrashing, a NaN poison every reward)."""
    ok = isinstance(value, (int, float)) and not isinstance(value, bool)
    if not (ok and math.isfinite(value) and value >= 0):
        raise OrigamiError(f"{name} must be a finite number >= 0, got {value!r}")
    return float(value)


def reset_options(options: dict[str, Any] | None, valid: tuple[str, ...]) -> dict[str, Any]:
    """``reset(options=...)`` checked: a dict with keys among ``valid`` (else a ValueError
    that lists them)."""
    if options is None:
        return {}
    if not isinstance(options, dict):
        raise ValueError(f"options must be a dict, got {type(options).__name__}")
    bad = sorted(set(options) - set(valid))
    if bad:
        raise ValueError(
            f"unknown reset option(s) {', '.join(map(repr, bad))}; valid: "
            + (", ".join(valid) if valid else "none")
        )
    return dict(options)


def object_column(values: list[Any]) -> NDArray[Any]:
    """(m,) object array of ``values`` (strings or None), as Gymnasium's vector infos hold
    them."""
    out = np.empty(len(values), dtype=object)
    out[:] = values
    return out


#: The info keys every env of every family gives at every reset and step, with one meaning:
#: ``fold_angles`` (C,) every crease's fold angle [rad] (FOLD sign); ``driving`` (d,) what
#: drives the fold as measured (the lattice's pivot gaps [rad], a crease pattern's driving
#: creases [rad], a compliant sheet's fold percent); ``contacts`` MuJoCo's contact count;
#: ``failure`` why the simulation failed, or None; ``diverged`` MuJoCo's divergence, or None.
#: With ``analytic_info`` every family adds ``reference_error``, the largest |fold-angle
#: error| against its reference [rad] (NaN where the reference has no state there; the
#: Branch task's is its distance to the nearest branch, always given); the goal tasks (Fold,
#: Branch, Shape) add ``is_success`` at every step. (A NaN where no reference was asked for
#: would make Gymnasium's checker find two equal steps unequal.) A family's own keys come
#: beside these (the lattice's ``drive_angles`` and ``analytic_error`` are its older names of
#: ``driving`` and ``reference_error``).
COMMON_INFO = ("fold_angles", "driving", "contacts", "failure", "diverged")


def common_info(envs: list[Any], meas: BatchMeasure, driving: Array) -> dict[str, Any]:
    """The columns of :data:`COMMON_INFO` that come from the measurement, for m envs:
    ``driving`` (m, d); the task adds ``failure``."""
    return {
        "fold_angles": meas.fold,
        "driving": driving,
        "contacts": np.array([e.data.ncon for e in envs]),
        "diverged": object_column([e._diverged for e in envs]),
    }


@dataclass(frozen=True, eq=False)
class BatchMeasure:
    """What a step measures in m states of one model, in one batch (m = 1 for a single env;
    the native vector env measures all its envs at once).

    Attributes:
        fold: (m, C) fold angles [rad].
        rates: (m, C) fold-angle velocities [rad/s].
        loop: (m,) loop gaps [plate sides].
        failure: m reasons the simulation diverged, or None.
        contact: m ways plates touch (:func:`contact_kinds`), or None.
        gaps: (m, P) pivot gaps [rad] (the lattice; (m, 0) for a crease pattern).
        plates: (m, F, 3, 3) plate corners [plate sides] (the lattice; None otherwise).
        strain: (m, V) vertex strain (compliant panels; None otherwise).
    """

    fold: Array
    rates: Array
    loop: Array
    failure: list[str | None]
    contact: list[str | None]
    gaps: Array
    plates: Array | None = None
    strain: Array | None = None

    @property
    def touching(self) -> NDArray[np.bool_]:
        """(m,) whether plates touch."""
        return np.array([c is not None for c in self.contact], dtype=bool)

    @property
    def failed(self) -> NDArray[np.bool_]:
        """(m,) whether the simulation diverged."""
        return np.array([f is not None for f in self.failure], dtype=bool)


@dataclass(frozen=True, eq=False)
class BatchStep:
    """A step's return for m envs: observations (m, D), rewards (m,), terminations (m,) and
    the info as columns {key: (m, ...)} (numbers, arrays, or object arrays of str / None)."""

    obs: Array
    reward: Array
    terminated: NDArray[np.bool_]
    info: dict[str, NDArray[Any]]

    def row(self, k: int) -> tuple[Array, float, bool, bool, dict[str, Any]]:
        """Env k's ``step`` return (truncation is the caller's)."""
        info = info_row(self.info, k)
        return self.obs[k], float(self.reward[k]), bool(self.terminated[k]), False, info


def info_row(info: dict[str, NDArray[Any]], k: int) -> dict[str, Any]:
    """Env k's info from info columns, as a single env returns it (Python numbers and bools,
    arrays, str or None)."""
    out: dict[str, Any] = {}
    for key, col in info.items():
        v = col[k]
        out[key] = v if col.dtype == object or col.ndim > 1 else v.item()
    return out


def finish_batch(
    obs: Array,
    reward: Array,
    meas: BatchMeasure,
    info: dict[str, NDArray[Any]],
    box: Any,
    envs: list[Any],
) -> BatchStep:
    """Terminated on contact or failure; a failed env's observation made finite and in
    ``box``'s bounds (its episode ends on it); each env's observation noise added."""
    failed = meas.failed
    if failed.any():
        obs = obs.copy()
        obs[failed] = sanitize(obs[failed], box)
    return BatchStep(observed(envs, obs, box), reward, meas.touching | failed, info)


def observed(envs: list[Any], obs: Array, box: Any) -> Array:
    """(m, D) observations with each env's observation noise (``randomize``), kept in
    ``box``; the same array where no env adds noise."""
    if all(e.randomization.observation_noise <= 0 for e in envs):
        return obs
    noisy = np.stack([e._observe(o) for e, o in zip(envs, obs, strict=True)])
    return np.asarray(np.clip(noisy, box.low, box.high), dtype=np.float64)


def sanitize(obs: Array, box: gym.spaces.Box) -> Array:
    """A diverged state's observation made finite and in bounds (the episode ends on it).

    (np.nan_to_num is avoided on the hot path: it builds an np.finfo per call, ~0.2 ms.)
    """
    obs = np.where(np.isfinite(obs), obs, 0.0)
    return np.asarray(np.clip(obs, box.low, box.high), dtype=np.float64)
