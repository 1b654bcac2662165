"""The physical settings of every model (:class:`Physical`: plate side, thickness, density,
bevel, timestep, integrator, servo gains, hinge damping, gravity, carriers), each validated
with its range and unit, and the defaults that depend on the mechanism's size."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import mujoco
import numpy as np
from numpy.typing import NDArray

from origami_sim.errors import OrigamiError
from origami_sim.kinematics.contact import DEFAULT_BEVEL, fold_limit
from origami_sim.model import health  # noqa: F401  (health: MuJoCo warnings to logging)
from origami_sim.patterns import names

Array = NDArray[np.float64]


def default_integrator(plates: int) -> str:
    """Default MuJoCo integrator for a sheet of ``plates`` plates.

    RK4 up to 144 plates: it keeps the soft loop constraints tightest at the 0.25 ms step
    (nine plates: loop gap 2e-8 against 1.5e-6 for Euler and 9e-6 for implicitfast). Above,
    at the 0.1 ms step, MuJoCo's semi-implicit Euler closes the loops as tightly as RK4 and
    folds to the same fold angles at about 3x its speed (measured on the default far folds:
    n = 15 pattern 2916: 0.011° both, loop gap 2.2e-7 both, 1161 against 365 steps/s; n = 20
    pattern 441991: the same errors, 494 against 150 steps/s; scripts/benchmark.py --only
    large), where implicitfast opens the loops 30x wider.
    """
    return "rk4" if plates <= 144 else "euler"


def default_timestep(plates: int) -> float:
    """Default MuJoCo step [s] for a sheet of ``plates`` plates.

    0.25 ms up to 144 plates (n = 12); 0.1 ms above: the longer chains of soft loops of a
    large sheet need the stiffer closure (solref = 2·dt) to stay on their branch near the flat
    state (measured: n = 20 left its branch 0.2° after home at 0.25 ms and folded to contact
    at 0.1 ms; scripts/benchmark.py).
    """
    return 0.00025 if plates <= 144 else 0.0001


#: Largest servo stiffness per joint inertia, in units of 1/dt² (see compile_model).
SERVO_STEP_CAP = 1.0

#: A base carrier's mass as a fraction of a plate's. MuJoCo's soft weld is only as stiff as the
#: lighter body lets it be (the constraint's regularisation scales with its inverse mass): at
#: 1% the n = 5 lattice read back from FOLD drifted at rest 10x faster than at 30% (|qacc| 538
#: against 56 rad/s²), and at 100% the n = 6 one stalled short of its target. The carrier adds
#: that much inertia to the base plate's in-plane motion, which a quasi-static fold does not
#: feel.
CARRIER_MASS_FRACTION = 0.3

#: Valid ranges of the physical parameters (MuJoCo refuses meshes, masses and inertias far
#: below these; above them the defaults of the servo and the timestep no longer apply).
SIDE_RANGE = (1e-3, 10.0)  # [m]

DENSITY_RANGE = (1.0, 25000.0)  # [kg/m³]: foam .. tungsten

#: thickness / side
THICKNESS_RATIO_RANGE = (1e-4, 0.2)

TIMESTEP_RANGE = (1e-6, 0.01)  # [s]


def _number(what: str, v: object, lo: float, hi: float, unit: str) -> float:
    """``v`` as a float in [lo, hi], or an OrigamiError naming ``what`` and the range."""
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise OrigamiError(f"{what} must be a number in [{lo:g}, {hi:g}] {unit}, got {v!r}")
    if not lo <= v <= hi:
        raise OrigamiError(f"{what} must be in [{lo:g}, {hi:g}] {unit}, got {v:g}")
    return float(v)


@dataclass(frozen=True)
class Physical:
    """Physical parameters of the model (SI units).

    Defaults look like a card model: 0.1 m plates, 2 mm thick, 700 kg/m³, creases bevelled
    over 10 mm (so they fold to ±168.58°, :attr:`fold_limit`).
    """

    side: float = 0.1
    thickness: float = 0.002
    density: float = 700.0
    #: Bevel width along each crease [m] (see origami_sim.kinematics.solids); None: a tenth of the
    #: side.
    bevel: float | None = None
    #: MuJoCo step [s]; None picks :func:`default_timestep` for the sheet's size.
    timestep: float | None = None
    gravity: bool = True
    #: Drive servo natural frequency [Hz] and damping ratio, against the inertia the drive
    #: joint sees through the closed loops at home (see :func:`constrained_inertia`).
    servo_hz: float = 10.0
    servo_damping: float = 1.0
    #: MuJoCo integrator (names.INTEGRATORS); None picks :func:`default_integrator` for the
    #: sheet's size (RK4 up to 144 plates, semi-implicit Euler above).
    integrator: str | None = None
    #: Equality softness: solref time constant in timesteps (MuJoCo clamps below 2).
    eq_timeconst_steps: float = 2.0
    eq_solimp: tuple[float, float, float, float, float] = (0.9999, 0.9999, 0.001, 0.5, 2.0)

    def resolve(self, plates: int) -> Physical:
        """This, with the timestep and integrator (for a sheet of ``plates`` plates) and the
        bevel filled in."""
        out = self
        if out.timestep is None:
            out = replace(out, timestep=default_timestep(plates))
        if out.integrator is None:
            out = replace(out, integrator=default_integrator(plates))
        if out.bevel is None:
            out = replace(out, bevel=DEFAULT_BEVEL * out.side)
        return out

    @property
    def dt(self) -> float:
        """The timestep [s] (resolve() first when it was left to the default)."""
        if self.timestep is None:
            raise OrigamiError("timestep not resolved: call Physical.resolve(plates) first")
        return self.timestep

    @property
    def mj_integrator(self) -> mujoco.mjtIntegrator:
        """MuJoCo's integrator (resolve() first when it was left to the default)."""
        if self.integrator is None:
            raise OrigamiError("integrator not resolved: call Physical.resolve(plates) first")
        return _INTEGRATORS[self.integrator]

    @property
    def bevel_width(self) -> float:
        """The bevel width [m] (a tenth of the side unless set)."""
        return DEFAULT_BEVEL * self.side if self.bevel is None else self.bevel

    @property
    def fold_limit(self) -> float:
        """Largest |fold angle| of a crease [rad]: π - 2·atan(t / 2w)."""
        return fold_limit(self.thickness, self.bevel_width)

    def __post_init__(self) -> None:
        side = _number("side", self.side, *SIDE_RANGE, "m")
        lo, hi = THICKNESS_RATIO_RANGE
        _number("thickness", self.thickness, lo * side, hi * side, f"m for a {side:g} m side")
        _number("density", self.density, *DENSITY_RANGE, "kg/m³")
        if self.timestep is not None:
            _number("timestep", self.timestep, *TIMESTEP_RANGE, "s")
        if self.bevel is not None:
            # Below the smallest inradius of the lattice's plates (0.232 sides, 30-30-120).
            _number("bevel", self.bevel, 0.01 * side, 0.2 * side, f"m for a {side:g} m side")
        if not isinstance(self.gravity, bool):
            raise OrigamiError(f"gravity must be True or False, got {self.gravity!r}")
        _number("servo_hz", self.servo_hz, 0.1, 1000.0, "Hz")
        _number("servo_damping", self.servo_damping, 0.01, 100.0, "(damping ratio)")
        _number("eq_timeconst_steps", self.eq_timeconst_steps, 2.0, 1000.0, "timesteps")
        if self.integrator is not None and self.integrator not in _INTEGRATORS:
            raise OrigamiError(
                f"integrator must be one of {', '.join(_INTEGRATORS)}, got {self.integrator!r}"
            )


_INTEGRATORS = {
    name: getattr(mujoco.mjtIntegrator, f"mjINT_{name.upper()}") for name in names.INTEGRATORS
}
