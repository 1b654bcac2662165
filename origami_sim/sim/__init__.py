"""Simulation: the fold loop every run shares (:mod:`.stepping`: ramp the servos, step MuJoCo,
stop on the first stop reason), its watch of the n² lattice against the closed form
(:mod:`.lattice`), of any rigid crease pattern against the path follower (:mod:`.sheet`), and
compliant panels against the quasi-static bar-and-hinge solver (:mod:`.compliant`).

Imports: model, kinematics and crease patterns below it.
"""

from typing import Any


def __getattr__(name: str) -> Any:
    """``origami_sim.sim.simulate`` and the rest of the old lattice-simulation module's names
    (now :mod:`origami_sim.sim.lattice`), for one release."""
    if name.startswith("__"):
        raise AttributeError(name)
    import importlib
    import importlib.util

    from origami_sim._moved import warn_moved

    if importlib.util.find_spec(f"{__name__}.{name}") is not None:
        return importlib.import_module(f"{__name__}.{name}")  # a submodule not imported yet
    lattice = importlib.import_module("origami_sim.sim.lattice")
    if not hasattr(lattice, name):
        raise AttributeError(f"module 'origami_sim.sim' has no attribute {name!r}")
    warn_moved(f"sim.{name}", f"sim.lattice.{name}")
    return getattr(lattice, name)
