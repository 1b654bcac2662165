"""Old module paths, kept for one release (0.2) after the package became folders by stage.

``import origami_sim.sheet`` (and every path of :data:`MOVED`) still gives the module at its
new path, with a :class:`DeprecationWarning` naming it; ``origami_sim.sim``, now the simulation
stage's folder, still answers the old lattice-simulation names (:mod:`origami_sim.sim.lattice`).
The command line, the env ids, CSV columns and FOLD fields did not move.
"""

from __future__ import annotations

import importlib
import importlib.abc
import importlib.machinery
import importlib.util
import sys
import warnings
from collections.abc import Sequence
from types import ModuleType

#: Old path (below origami_sim) -> new path, for every module that moved.
MOVED = {
    "names": "patterns.names", "sheet": "patterns.sheet", "svg": "patterns.svg",
    "read": "patterns.read", "generators": "patterns.generators",
    "trilattice": "patterns.trilattice", "pattern": "patterns.triangulated",
    "solids": "kinematics.solids", "folding": "kinematics.folding",
    "compare": "kinematics.lattice.compare", "analysis": "kinematics.lattice.analysis",
    "kinematics.forward": "kinematics.lattice.forward",
    "kinematics.branches": "kinematics.lattice.branches",
    "kinematics.interference": "kinematics.lattice.interference",
    "kinematics.nine_plate": "kinematics.lattice.nine_plate",
    "kinematics.constraints": "kinematics.lattice.constraints",
    "kinematics.continuation": "kinematics.lattice.continuation",
    "description": "model.description", "mjcf": "model.mjcf", "health": "model.health",
    "stepping": "sim.stepping", "sheet_sim": "sim.sheet", "compliant_sim": "sim.compliant",
    "summary": "outputs.summary", "outdir": "outputs.outdir", "export": "outputs.export",
    "plot": "outputs.plot", "render": "outputs.render",
    "report": "paper.report",
    "cli": "app.cli", "job": "app.job", "sheet_job": "app.sheet_job",
    "compliant_job": "app.compliant_job", "sweep": "app.sweep", "viewer": "app.viewer",
}  # fmt: skip
PACKAGE = "origami_sim"


def warn_moved(old: str, new: str, stacklevel: int = 3) -> None:
    warnings.warn(
        f"{PACKAGE}.{old} moved to {PACKAGE}.{new}; the old path goes in 0.3",
        DeprecationWarning,
        stacklevel=stacklevel,
    )


class _Alias(importlib.abc.Loader):
    """Loads an old path as the module at its new path (imported there, never twice)."""

    def __init__(self, new: str) -> None:
        self.new = new
        self.spec: importlib.machinery.ModuleSpec | None = None

    def create_module(self, spec: importlib.machinery.ModuleSpec) -> ModuleType:
        module = importlib.import_module(self.new)
        self.spec = module.__spec__
        return module

    def exec_module(self, module: ModuleType) -> None:
        # The import system has just set the old path's spec on the module: give it back its
        # own (the module is loaded already; nothing runs again).
        module.__spec__ = self.spec


class NameFinder(importlib.abc.MetaPathFinder):
    """A finder that decides on the module's full name alone (not its path or target)."""

    def find_spec(
        self,
        name: str,
        path: Sequence[str] | None,
        target: ModuleType | None = None,
    ) -> importlib.machinery.ModuleSpec | None:
        return self.spec_for(name)

    def spec_for(self, name: str) -> importlib.machinery.ModuleSpec | None:
        raise NotImplementedError


class MovedFinder(NameFinder):
    """Finds an old path of :data:`MOVED` as the module at its new path."""

    def spec_for(self, name: str) -> importlib.machinery.ModuleSpec | None:
        old = name.removeprefix(PACKAGE + ".")
        if old == name or old not in MOVED:
            return None
        warn_moved(old, MOVED[old], stacklevel=4)
        # (Never put the module into sys.modules under the old name here: the import system
        # would then load it afresh from its own spec, a second copy with classes of its own.)
        return importlib.util.spec_from_loader(name, _Alias(f"{PACKAGE}.{MOVED[old]}"))


def install() -> None:
    if not any(isinstance(f, MovedFinder) for f in sys.meta_path):
        sys.meta_path.append(MovedFinder())
