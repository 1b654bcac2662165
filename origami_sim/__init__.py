"""origami_sim: a reference simulator for the n²-plate rigid origami mechanism.

Layers (data flows one way): :mod:`origami_sim.pattern` (lattice, folding patterns, generic
crease-pattern description) -> :mod:`origami_sim.kinematics` (pure NumPy: closed form,
numerical path following, the paper's transform chain, mobility, folding range).
"""

from origami_sim.render import choose_gl_backend as _choose_gl_backend

# Before mujoco is imported (it reads MUJOCO_GL once): headless EGL/OSMesa without a display.
_choose_gl_backend()

from origami_sim.envs import register as _register_envs  # noqa: E402
from origami_sim.errors import OrigamiError  # noqa: E402
from origami_sim.pattern import MAX_N, Lattice, lattice, n_from_plates, pattern_count  # noqa: E402

_register_envs()  # OrigamiFold-v0, OrigamiCompact-v0

__all__ = ["MAX_N", "Lattice", "OrigamiError", "lattice", "n_from_plates", "pattern_count"]
__version__ = "0.1.0"
