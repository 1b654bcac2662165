"""origami_sim: a reference simulator for rigid origami: the n²-plate mechanism and any crease
pattern.

Layers (data flows one way): patterns (:mod:`origami_sim.patterns.trilattice`, the n² lattice, with
the generic triangulated description of :mod:`origami_sim.patterns.triangulated`;
:mod:`origami_sim.patterns.sheet` and :mod:`origami_sim.patterns.generators` for any crease
pattern) -> :mod:`origami_sim.kinematics` (pure NumPy/SciPy: closed forms, path following, mobility,
folding range) -> description -> mjcf -> sim -> outputs and envs -> cli.

Importing the package imports neither mujoco nor gymnasium (the kinematics needs neither). The
Gymnasium environments are registered as soon as gymnasium is imported, before or after this
package, so ``gym.make("OrigamiFold-v0")`` and ``gym.make("origami_sim:OrigamiFold-v0")`` work
either way.
"""

import importlib.abc
import importlib.machinery
import sys
from types import ModuleType

from origami_sim.outputs.render import choose_gl_backend as _choose_gl_backend

# Before mujoco is imported (it reads MUJOCO_GL once): headless EGL/OSMesa without a display.
_choose_gl_backend()

from origami_sim import _moved  # noqa: E402
from origami_sim.errors import OrigamiError  # noqa: E402
from origami_sim.patterns.trilattice import (  # noqa: E402
    MAX_N,
    Lattice,
    lattice,
    n_from_plates,
    pattern_count,
)


def _register_envs() -> None:
    envs = sys.modules.get("origami_sim.envs")
    if envs is not None and not hasattr(envs, "register"):
        # gymnasium is being imported by origami_sim.envs itself (``import origami_sim.envs.sb3``
        # first): that module registers the envs when it has finished loading.
        return
    from origami_sim.envs import register

    register()  # OrigamiFold-v0, OrigamiCompact-v0, ...


class _RegisterOnGymnasium(_moved.NameFinder):
    """Registers the envs right after gymnasium's own import finishes."""

    def spec_for(self, name: str) -> importlib.machinery.ModuleSpec | None:
        if name != "gymnasium":
            return None
        sys.meta_path.remove(self)
        spec = importlib.machinery.PathFinder.find_spec(name)
        if spec is None or spec.loader is None:
            return None
        loader = spec.loader
        run = loader.exec_module

        def exec_module(module: ModuleType) -> None:
            run(module)
            _register_envs()

        loader.exec_module = exec_module  # type: ignore[method-assign]
        return spec


_moved.install()  # the module paths before the stage folders, for one release

if "gymnasium" in sys.modules:
    _register_envs()
elif not any(isinstance(f, _RegisterOnGymnasium) for f in sys.meta_path):
    sys.meta_path.insert(0, _RegisterOnGymnasium())

__all__ = ["MAX_N", "Lattice", "OrigamiError", "lattice", "n_from_plates", "pattern_count"]
__version__ = "0.1.0"
