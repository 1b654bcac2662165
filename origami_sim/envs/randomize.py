"""Physics randomisation for every origami env: documented ranges, seeded through reset.

``randomize=`` on any env (``gym.make(id, randomize=True)`` for :meth:`Randomization.standard`,
a dict of the fields below, or a :class:`Randomization`) draws new physics at every
``reset(seed=...)`` from the env's own generator, so a seeded episode is reproducible and the
native vector env's env i (seed s + i) matches a single env seeded s + i.

What is drawn, and what it scales (the nominal values are the compiled model's):

* ``mass`` (lo, hi): one factor on every plate's mass and inertia (thicker or denser paper);
* ``damping`` (lo, hi): one factor on every hinge's damping;
* ``servo_gain`` (lo, hi): one factor s on the position servos' stiffness kp, and √s on their
  damping kv (the same damping ratio on the same inertia);
* ``gravity_tilt`` [rad]: gravity turned away from -z by an angle uniform in [0, tilt], towards
  a uniform azimuth (a tilted table);
* ``action_delay`` (lo, hi) [control steps]: an action takes effect this many steps later
  (integer, uniform; zeros until the first arrives);
* ``action_noise``: Gaussian noise of this standard deviation added to each action entry
  (before clipping to [-1, 1]);
* ``observation_noise``: Gaussian noise of this standard deviation added to every observation
  entry, in its own units (rad, rad/s, ...); ``info`` keeps the true values.

Plate thickness also sets the contact meshes, which are compiled: give it per env with
``physical=Physical(thickness=...)`` (a range of envs, not of episodes).
"""

from __future__ import annotations

import copy
import math
from collections import deque
from dataclasses import dataclass, fields
from typing import Any

import mujoco
import numpy as np
from numpy.typing import NDArray

from origami_sim.errors import OrigamiError

Array = NDArray[np.float64]

#: Valid bounds of every field (a range's ends must lie inside, lo <= hi).
BOUNDS: dict[str, tuple[float, float]] = {
    "mass": (0.1, 10.0),
    "damping": (0.0, 100.0),
    "servo_gain": (0.1, 10.0),
    "gravity_tilt": (0.0, math.pi / 2),
    "action_delay": (0, 10),
    "action_noise": (0.0, 1.0),
    "observation_noise": (0.0, 1.0),
}
_RANGES = ("mass", "damping", "servo_gain", "action_delay")


@dataclass(frozen=True)
class Randomization:
    """Ranges drawn at every reset (see the module docstring); the defaults change nothing."""

    mass: tuple[float, float] = (1.0, 1.0)
    damping: tuple[float, float] = (1.0, 1.0)
    servo_gain: tuple[float, float] = (1.0, 1.0)
    gravity_tilt: float = 0.0
    action_delay: tuple[int, int] = (0, 0)
    action_noise: float = 0.0
    observation_noise: float = 0.0

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            lo, hi = BOUNDS[f.name]
            if f.name in _RANGES:
                ok = (
                    isinstance(v, tuple)
                    and len(v) == 2
                    and all(_number(x, integer=f.name == "action_delay") for x in v)
                    and lo <= v[0] <= v[1] <= hi
                )
                want = f"a range (lo, hi) with {lo} <= lo <= hi <= {hi}"
            else:
                ok = _number(v) and lo <= v <= hi
                want = f"a number in [{lo}, {hi:.4g}]"
            if not ok:
                raise OrigamiError(f"randomize {f.name} must be {want}, got {v!r}")

    @classmethod
    def standard(cls) -> Randomization:
        """The documented default set: ±25 % mass, ×0.5..2 damping, ×0.7..1.4 servo gain,
        gravity tilted up to 10°, 0-2 steps of delay, 5 % action noise, 0.01 observation
        noise."""
        return cls(
            mass=(0.8, 1.25),
            damping=(0.5, 2.0),
            servo_gain=(0.7, 1.4),
            gravity_tilt=math.radians(10.0),
            action_delay=(0, 2),
            action_noise=0.05,
            observation_noise=0.01,
        )

    @classmethod
    def from_value(cls, value: Any) -> Randomization:
        """None/False: none; True: :meth:`standard`; a dict of fields (lists taken as ranges);
        a Randomization. Anything else, or an unknown key, is an OrigamiError naming the valid
        ones."""
        if value is None or value is False:
            return cls()
        if value is True:
            return cls.standard()
        if isinstance(value, Randomization):
            return value
        if not isinstance(value, dict):
            raise OrigamiError(
                "randomize must be None, True, a dict of ranges or an "
                f"origami_sim.envs.randomize.Randomization, got {type(value).__name__}"
            )
        names = [f.name for f in fields(cls)]
        bad = sorted(set(value) - set(names))
        if bad:
            raise OrigamiError(f"unknown randomize key(s) {bad}; valid: {', '.join(names)}")
        kw: dict[str, Any] = {k: tuple(v) if isinstance(v, list) else v for k, v in value.items()}
        return cls(**kw)

    @property
    def changes_model(self) -> bool:
        """Whether a reset writes into the model (each env then owns a copy)."""
        return (
            self.mass != (1.0, 1.0)
            or self.damping != (1.0, 1.0)
            or self.servo_gain != (1.0, 1.0)
            or self.gravity_tilt > 0.0
        )


def _number(x: Any, integer: bool = False) -> bool:
    if isinstance(x, bool):
        return False
    if integer:
        return isinstance(x, int | np.integer)
    return isinstance(x, int | float | np.integer | np.floating) and math.isfinite(float(x))


class RandomizedPhysics:
    """The randomisation an env applies (mixed into both env bases): call
    :meth:`_setup_randomization` once the model exists, :meth:`_randomize_physics` at each
    reset, :meth:`_actuation` on each action, :meth:`_observe` on each observation."""

    model: mujoco.MjModel
    data: mujoco.MjData
    np_random: np.random.Generator
    randomization: Randomization = Randomization()
    _pending: deque[NDArray[np.float64]]
    _delay: int = 0

    def _setup_randomization(self, value: Any) -> None:
        self.randomization = Randomization.from_value(value)
        self._pending = deque()
        self._delay = 0
        if self.randomization.changes_model:
            self._own_model()

    def _own_model(self) -> None:
        """A private copy of the model (and new data for it), with the nominal values kept:
        envs that randomise never share a model, the native vector env's included."""
        m = copy.deepcopy(self.model)
        self.model = m
        self.data = mujoco.MjData(m)
        self._nominal = {
            "mass": m.body_mass.copy(),
            "inertia": m.body_inertia.copy(),
            "damping": m.dof_damping.copy(),
            "kp": m.actuator_gainprm[:, 0].copy(),
            "bias": m.actuator_biasprm[:, :3].copy(),
            "gravity": m.opt.gravity.copy(),
        }

    def _randomize_physics(self) -> None:
        """Draw this episode's physics (before the state is reset)."""
        r, rng = self.randomization, self.np_random
        self._pending.clear()
        lo, hi = r.action_delay
        self._delay = int(rng.integers(lo, hi + 1)) if hi > 0 else 0
        if not r.changes_model:
            return
        m, nom = self.model, self._nominal
        s = rng.uniform(*r.mass)
        m.body_mass[:] = nom["mass"] * s
        m.body_inertia[:] = nom["inertia"] * s
        m.dof_damping[:] = nom["damping"] * rng.uniform(*r.damping)
        g = rng.uniform(*r.servo_gain)
        m.actuator_gainprm[:, 0] = nom["kp"] * g
        m.actuator_biasprm[:, 1] = nom["bias"][:, 1] * g
        m.actuator_biasprm[:, 2] = nom["bias"][:, 2] * math.sqrt(g)
        tilt = rng.uniform(0.0, r.gravity_tilt) if r.gravity_tilt > 0 else 0.0
        az = rng.uniform(0.0, 2 * math.pi) if r.gravity_tilt > 0 else 0.0
        G = float(np.linalg.norm(nom["gravity"]))
        m.opt.gravity[:] = G * np.array(
            [math.sin(tilt) * math.cos(az), math.sin(tilt) * math.sin(az), -math.cos(tilt)]
        )

    def _actuation(self, action: NDArray[np.float64]) -> NDArray[np.float64]:
        """The action that acts now: noisy, clipped, and ``delay`` steps old (zeros first)."""
        r = self.randomization
        a = action
        if r.action_noise > 0:
            a = np.clip(a + r.action_noise * self.np_random.standard_normal(a.shape), -1.0, 1.0)
        if self._delay == 0:
            return a
        self._pending.append(a)
        if len(self._pending) > self._delay:
            return self._pending.popleft()
        return np.zeros_like(a)

    def _observe(self, obs: Array) -> Array:
        """``obs`` (D,) with this env's observation noise (none: the same array)."""
        sigma = self.randomization.observation_noise
        if sigma <= 0:
            return obs
        return obs + sigma * self.np_random.standard_normal(obs.shape)

    def _fresh_copy(self) -> None:
        """After a shallow copy (the native vector env's siblings): own the delay queue, and
        the model where the physics is randomised."""
        self._pending = deque()
        if self.randomization.changes_model:
            nominal = self._nominal
            self._own_model()
            self._nominal = nominal
