"""Native vector environments: N copies of one task on one compiled model, physics in threads.

``gym.make_vec("OrigamiFold-v0", num_envs=N, vectorization_mode="vector_entry_point")`` (and
the same for OrigamiCompact-v0, and OrigamiFold-v0 with ``fold=``/``sheet=`` for any crease
pattern) builds an :class:`OrigamiVectorEnv`: one MuJoCo model, N ``MjData``. A step
validates and applies the N actions, steps the N physics in a persistent pool of native
threads (``mj_step`` releases the GIL; each worker steps a fixed slice of the envs for the
whole control period), then runs the task's batched code once for all of them:
``measure_batch`` (fold angles, rates, loop gaps and the plates' contact tests on stacked
body poses: :meth:`origami_sim.sim.lattice.Probe.measure`, :meth:`origami_sim.sim.sheet.SheetProbe.
measure_many`) and
``complete_batch`` (rewards, observations and info columns, in NumPy over the batch). A single
env's ``step`` is that same code on a batch of one, so the task is defined in one place; the
info columns become Gymnasium's vector infos (each key with its ``_key`` mask) directly.

Gymnasium 1.x semantics: ``metadata["autoreset_mode"]`` is NEXT_STEP (an env that ended is
reset by the next ``step``, whose action for it is ignored, returning its first observation,
reward 0 and no termination); episodes are truncated at ``max_episode_steps`` (the registered
value, as the TimeLimit wrapper of ``gym.make`` does); ``reset(seed=s)`` seeds env i with
s + i; ``render()`` returns the first env's frame, or a tuple of all with
``render_envs="all"``. With the same seeds and actions the trajectories are bit-identical to
``gym.make_vec(..., vectorization_mode="sync")``: threading changes nothing in the arithmetic
(tests/test_vector.py).
"""

from __future__ import annotations

import copy
import os
import time
from concurrent.futures import ThreadPoolExecutor
from typing import TYPE_CHECKING, Any, TypeAlias

import mujoco
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space
from numpy.typing import NDArray

from origami_sim.envs import batch
from origami_sim.envs.base import OrigamiBaseEnv
from origami_sim.errors import OrigamiError

if TYPE_CHECKING:
    from origami_sim.envs.sheet import OrigamiSheetFoldEnv

Array = NDArray[np.float64]
#: A single env the vector env can hold: the lattice's tasks or a crease pattern's.
TaskEnv: TypeAlias = "OrigamiBaseEnv | OrigamiSheetFoldEnv"


class OrigamiVectorEnv(VectorEnv[Array, Array, NDArray[Any]]):
    """N environments of one task class on one model (see the module docstring).

    Args:
        env_class: the single-env class (OrigamiFoldEnv, OrigamiCompactEnv or
            OrigamiSheetFoldEnv).
        num_envs: N >= 1.
        max_episode_steps: truncation after this many steps per episode (None: never).
        threads: threads stepping the physics, the calling one included (default: min(N, CPU
            count)).
        render_envs: "first" (default) or "all".
        **kwargs: the single env's arguments (plates, pattern, physical, ...).
    """

    metadata: dict[str, Any] = {  # noqa: RUF012
        "autoreset_mode": AutoresetMode.NEXT_STEP,
        "render_modes": ["rgb_array", "depth_array"],
    }

    def __init__(
        self,
        env_class: type[TaskEnv],
        num_envs: int,
        max_episode_steps: int | None = None,
        threads: int | None = None,
        render_envs: str = "first",
        **kwargs: Any,
    ) -> None:
        if isinstance(num_envs, bool) or not isinstance(num_envs, int) or num_envs < 1:
            raise OrigamiError(f"num_envs must be a positive integer, got {num_envs!r}")
        if max_episode_steps is not None and (
            isinstance(max_episode_steps, bool)
            or not isinstance(max_episode_steps, int)
            or max_episode_steps < 1
        ):
            raise OrigamiError(
                f"max_episode_steps must be a positive integer or None, got {max_episode_steps!r}"
            )
        if render_envs not in ("first", "all"):
            raise OrigamiError(f"render_envs must be 'first' or 'all', got {render_envs!r}")
        first = env_class(**kwargs)
        # One compiled model, N MjData: the other envs are copies of the first that share its
        # (read-only) model, description and probe and own their data and random generator.
        self.envs: list[TaskEnv] = [first] + [_sibling(first) for _ in range(num_envs - 1)]
        self.num_envs = num_envs
        self.max_episode_steps = max_episode_steps
        self.render_envs = render_envs
        self.render_mode = first.render_mode
        self.single_observation_space = first.observation_space
        self.single_action_space = first.action_space
        self.observation_space = batch_space(first.observation_space, num_envs)
        self.action_space = batch_space(first.action_space, num_envs)
        self.metadata = {**self.metadata, "render_fps": first.metadata["render_fps"]}
        self.spec = None
        n_threads = threads if threads is not None else min(num_envs, os.cpu_count() or 1)
        if isinstance(n_threads, bool) or not isinstance(n_threads, int) or n_threads < 1:
            raise OrigamiError(f"threads must be a positive integer, got {threads!r}")
        self._threads = n_threads
        # Each worker steps a fixed, contiguous slice of the envs.
        self._slices = [s for s in np.array_split(np.arange(num_envs), n_threads) if s.size]
        # The calling thread steps one slice (see _run_physics): the pool holds the others.
        self._pool = (
            ThreadPoolExecutor(max_workers=len(self._slices) - 1) if len(self._slices) > 1 else None
        )
        self._elapsed = np.zeros(num_envs, dtype=np.int64)
        self._autoreset = np.zeros(num_envs, dtype=bool)
        self._closed = False
        #: Wall seconds spent stepping the physics (the part that runs in threads).
        self.physics_s = 0.0

    # -- Gymnasium API ------------------------------------------------------------------------

    def reset(
        self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[Array, dict[str, Any]]:
        seeds = _seeds(seed, self.num_envs)
        obs: list[Array] = []
        infos: dict[str, Any] = {}
        for i, (env, s) in enumerate(zip(self.envs, seeds, strict=True)):
            o, info = env.reset(seed=s, options=options)
            obs.append(o)
            infos = self._add_info(infos, info, i)
        self._elapsed[:] = 0
        self._autoreset[:] = False
        return np.stack(obs), infos

    def step(
        self, actions: Any
    ) -> tuple[Array, NDArray[Any], NDArray[Any], NDArray[Any], dict[str, Any]]:
        acts = np.asarray(actions, dtype=np.float64)
        if acts.shape != self.action_space.shape:
            raise ValueError(f"actions must have shape {self.action_space.shape}, got {acts.shape}")
        stepping = ~self._autoreset
        idx: list[int] = np.nonzero(stepping)[0].tolist()
        checked = batch.checked_actions(acts, idx)  # ValueError: nothing changed
        for k, i in enumerate(idx):
            self.envs[i]._set_ctrl(checked[k])
        t0 = time.perf_counter()
        self._run_physics(stepping)
        self.physics_s += time.perf_counter() - t0
        obs = np.empty((self.num_envs, *first_shape(self.single_observation_space)))
        rewards = np.zeros(self.num_envs)
        terms = np.zeros(self.num_envs, dtype=bool)
        truncs = np.zeros(self.num_envs, dtype=bool)
        infos: dict[str, Any] = {}
        if idx:
            # The task's own batched code (a single env runs it as a batch of one), once.
            task: Any = type(self.envs[0])  # every env is of one class
            envs = [self.envs[i] for i in idx]
            out = task.complete_batch(envs, checked, task.measure_batch(envs))
            obs[idx], rewards[idx], terms[idx] = out.obs, out.reward, out.terminated
            self._elapsed[idx] += 1
            if self.max_episode_steps is not None:
                truncs[idx] = self._elapsed[idx] >= self.max_episode_steps
            infos = self._columns(out.info, idx)
        for i in np.nonzero(self._autoreset)[0].tolist():
            o, info = self.envs[i].reset()
            self._elapsed[i] = 0
            obs[i] = o
            infos = self._add_info(infos, info, i)
        self._autoreset = terms | truncs
        return obs, rewards, terms, truncs, infos

    def _columns(self, info: dict[str, NDArray[Any]], idx: list[int]) -> dict[str, Any]:
        """Info columns of the envs ``idx`` as Gymnasium's vector infos: each key an (N, ...)
        array with the ``_key`` mask of the envs that have it (what ``_add_info`` builds env by
        env, with the same dtypes: numbers, arrays, objects)."""
        mask = np.zeros(self.num_envs, dtype=bool)
        mask[idx] = True
        out: dict[str, Any] = {}
        every = len(idx) == self.num_envs  # the columns are whole (and fresh): no copy
        for key, col in info.items():
            if every:
                out[key] = col
                out[f"_{key}"] = mask.copy()
                continue
            if col.dtype == object:
                full = np.full(self.num_envs, None, dtype=object)
            else:
                full = np.zeros((self.num_envs, *col.shape[1:]), dtype=col.dtype)
            full[idx] = col
            out[key] = full
            out[f"_{key}"] = mask.copy()
        return out

    def render(self) -> Any:
        if self.render_envs == "first":
            return self.envs[0].render()
        frames = [e.render() for e in self.envs]
        return tuple(f for f in frames if f is not None)

    def close_extras(self, **kwargs: Any) -> None:
        if self._closed:
            return
        self._closed = True
        if self._pool is not None:
            self._pool.shutdown(wait=True)
        for e in self.envs:
            e.close()

    # -- physics ------------------------------------------------------------------------------

    def _run_physics(self, mask: NDArray[np.bool_]) -> None:
        def work(sl: NDArray[np.intp]) -> None:
            for i in sl:
                if mask[i]:
                    self.envs[i]._physics()

        if self._pool is None:
            work(np.arange(self.num_envs))
            return
        # The calling thread steps the last slice itself: one thread hand-off less per step,
        # and it comes back to the measurement with its caches warm.
        futures = [self._pool.submit(work, sl) for sl in self._slices[:-1]]
        try:
            work(self._slices[-1])
        finally:
            for f in futures:
                f.result()  # re-raises a worker's exception here


def first_shape(space: Any) -> tuple[int, ...]:
    """The shape of a Box space's samples."""
    return tuple(int(d) for d in space.shape)


def _sibling(env: TaskEnv) -> TaskEnv:
    """A copy of ``env`` sharing its model, description and probe, with its own MjData."""
    other = copy.copy(env)
    other.data = mujoco.MjData(env.model)
    other._renderer = None
    other._render_error = None
    other._np_random = None
    other._np_random_seed = None
    other._diverged = None
    other.metadata = dict(env.metadata)
    other._fresh_copy()  # its own delay queue; its own model where the physics is randomised
    return other


def _seeds(seed: int | list[int | None] | None, n: int) -> list[int | None]:
    if seed is None:
        return [None] * n
    if isinstance(seed, int) and not isinstance(seed, bool):
        return [seed + i for i in range(n)]
    if not isinstance(seed, list):
        raise ValueError(f"reset(seed=...) takes an int, a list of {n} seeds or None")
    seeds = list(seed)
    if len(seeds) != n:
        raise ValueError(f"reset(seed=...) needs {n} seeds, got {len(seeds)}")
    return seeds


__all__ = ["OrigamiVectorEnv"]
