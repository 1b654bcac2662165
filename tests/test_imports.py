"""The layout's rules, read from the source (every import, at module level or inside a
function): the package is folders by stage, and a module imports only from its own stage or
from stages below it (:data:`FLOORS`); no import circles; the kinematics imports neither mujoco
nor gymnasium; the crease patterns import no kinematics; the generic kinematics imports nothing
of the lattice."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent / "origami_sim"

#: The stages, bottom to top: a module may import its own stage and any lower one. envs and
#: paper share a floor and must not import each other; the package's __init__ (the GL backend
#: and the env registration hook) and __main__ stand above all.
FLOORS = {
    "errors": 0, "angles": 0, "_moved": 0,
    "patterns": 1,
    "kinematics": 2,
    "model": 3,
    "sim": 4,
    "outputs": 5,
    "envs": 6, "paper": 6,
    "app": 7,
}  # fmt: skip
#: The lattice's own modules: its producer and its references.
LATTICE_PREFIXES = ("patterns.trilattice", "kinematics.lattice")
#: The one generic kinematics module where producers' references plug in (mechanism_of).
PLUG = "kinematics.mechanism"


def _stage(module: str) -> str:
    return module.split(".")[0]


def _is_lattice(module: str) -> bool:
    return module.startswith(LATTICE_PREFIXES)


def _modules() -> dict[str, Path]:
    out = {}
    for p in ROOT.rglob("*.py"):
        name = ".".join(p.relative_to(ROOT).with_suffix("").parts).removesuffix("__init__")
        out[name.rstrip(".")] = p
    return out


def _imports(path: Path, modules: dict[str, Path]) -> tuple[set[str], set[str]]:
    """(origami_sim modules, other top-level packages) that ``path`` imports anywhere."""
    ours, other = set(), set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module:
            if node.module.startswith("origami_sim"):
                base = node.module.removeprefix("origami_sim").lstrip(".")
                for a in node.names:
                    full = f"{base}.{a.name}".lstrip(".")
                    ours.add(full if full in modules else base)
            elif node.level == 0:
                other.add(node.module.split(".")[0])
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.name.startswith("origami_sim"):
                    ours.add(a.name.removeprefix("origami_sim").lstrip("."))
                else:
                    other.add(a.name.split(".")[0])
    ours.discard("")
    return ours, other


def _graph() -> tuple[dict[str, set[str]], dict[str, set[str]]]:
    mods = _modules()
    deps, ext = {}, {}
    for name, path in mods.items():
        ours, other = _imports(path, mods)
        deps[name] = {d for d in ours if d in mods and d != name and d != ""}
        ext[name] = other
    deps.pop("", None)
    return deps, ext


def test_no_import_circles() -> None:
    deps, _ = _graph()
    state: dict[str, int] = {}
    cycle: list[str] = []

    def visit(v: str, path: list[str]) -> bool:
        state[v] = 1
        for w in sorted(deps.get(v, ())):
            if state.get(w) == 1:
                cycle.extend([*path[path.index(w) :], w] if w in path else [v, w])
                return True
            if state.get(w) is None and visit(w, [*path, w]):
                return True
        state[v] = 2
        return False

    for v in sorted(deps):
        if state.get(v) is None and visit(v, [v]):
            break
    assert not cycle, "import circle: " + " -> ".join(cycle)


def test_every_module_sits_in_a_stage() -> None:
    stray = [m for m in _modules() if m not in ("", "__main__") and _stage(m) not in FLOORS]
    assert not stray, f"modules outside the stages {sorted(FLOORS)}: {sorted(stray)}"


def _violations(deps: dict[str, set[str]], ext: dict[str, set[str]]) -> list[str]:
    bad = []
    for name, ds in deps.items():
        if name in ("", "__main__"):
            continue
        stage = _stage(name)
        for d in ds:
            if _stage(d) != stage and FLOORS[_stage(d)] >= FLOORS[stage]:
                bad.append(
                    f"{name} (floor {FLOORS[stage]}) imports {d} (floor {FLOORS[_stage(d)]})"
                )
        if stage in ("kinematics", "patterns", "errors", "angles"):
            bad += [f"{name} imports {x}" for x in ext[name] & {"mujoco", "gymnasium"}]
        if stage == "kinematics" and not _is_lattice(name) and name != PLUG:
            bad += [f"{name} imports the lattice's {d}" for d in ds if _is_lattice(d)]
    return sorted(bad)


def test_the_layers_import_only_downward() -> None:
    bad = _violations(*_graph())
    assert not bad, "\n".join(bad)


def test_the_rules_catch_what_they_forbid() -> None:
    """Each rule fires on a graph that breaks it (upward, sideways, mujoco in the kinematics,
    the lattice in the generic kinematics)."""
    deps = {
        "kinematics.rigid": {"model.mjcf", "kinematics.lattice.forward"},
        "envs.fold": {"paper.report", "sim.lattice"},
        "model.mjcf": set(), "paper.report": set(), "sim.lattice": set(),
        "kinematics.lattice.forward": set(),
    }  # fmt: skip
    ext = {m: set() for m in deps} | {"kinematics.rigid": {"mujoco"}}
    bad = "\n".join(_violations(deps, ext))
    assert "kinematics.rigid (floor 2) imports model.mjcf (floor 3)" in bad
    assert "envs.fold (floor 6) imports paper.report (floor 6)" in bad
    assert "kinematics.rigid imports mujoco" in bad
    assert "kinematics.rigid imports the lattice's kinematics.lattice.forward" in bad
    assert "sim.lattice" not in bad


def test_the_rules_see_an_import_inside_a_function(tmp_path: Path) -> None:
    """The scanner counts function-level imports (the circle it found was one)."""
    p = tmp_path / "m.py"
    p.write_text(
        "def f():\n    from origami_sim.kinematics.lattice.forward import forward\n"
        "    import mujoco\n"
    )
    ours, other = _imports(p, _modules())
    assert "kinematics.lattice.forward" in ours and "mujoco" in other


def test_old_module_paths_still_work_for_a_release() -> None:
    """Every moved module answers at its old path (the same module object), with a
    DeprecationWarning that names the new path; origami_sim.sim still answers simulate."""
    import subprocess
    import sys

    from origami_sim._moved import MOVED

    code = (
        "import importlib, sys, warnings\n"
        "from origami_sim._moved import MOVED\n"
        "import origami_sim.sim as sim_pkg\n"
        "assert 'origami_sim.sim.stepping' not in sys.modules\n"
        "assert sim_pkg.stepping.__name__ == 'origami_sim.sim.stepping'  # a submodule\n"
        "loaded = {}\n"
        "for new in list(MOVED.values())[::2]:  # half of them loaded at the new path first\n"
        "    loaded[new] = importlib.import_module('origami_sim.' + new)\n"
        "for old, new in MOVED.items():\n"
        "    with warnings.catch_warnings(record=True) as w:\n"
        "        warnings.simplefilter('always')\n"
        "        m = importlib.import_module('origami_sim.' + old)\n"
        "    assert m is importlib.import_module('origami_sim.' + new), old\n"
        "    assert m is sys.modules['origami_sim.' + new] is loaded.get(new, m), old\n"
        "    assert m.__spec__.name == 'origami_sim.' + new, old\n"
        "    assert any(('origami_sim.' + new) in str(x.message) for x in w), old\n"
        "with warnings.catch_warnings(record=True) as w:\n"
        "    warnings.simplefilter('always')\n"
        "    from origami_sim.sim import simulate\n"
        "import origami_sim.sim.lattice as lat\n"
        "assert simulate is lat.simulate and 'sim.lattice.simulate' in str(w[0].message)\n"
        "print(len(MOVED))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert int(out.stdout) == len(MOVED)
    for new in MOVED.values():
        path = ROOT / new.replace(".", "/")
        assert path.with_suffix(".py").exists() or (path / "__init__.py").exists(), new


def test_the_jobs_old_shared_names_still_answer() -> None:
    """The names every job shares moved to app.runs; app.job still answers each (the same
    object) for a release, and an unknown name is still an AttributeError."""
    from origami_sim.app import job, runs

    for name in job._FROM_RUNS:
        assert getattr(job, name) is getattr(runs, name), name
        assert name in job.__all__
    from origami_sim.app.job import in_output_folder  # the import form a user wrote

    assert in_output_folder is runs.in_output_folder
    with pytest.raises(AttributeError, match="no attribute 'nothing_here'"):
        _ = job.nothing_here  # type: ignore[attr-defined]


#: The house rule's longest function [lines, signature and docstring included].
MAX_FUNCTION_LINES = 80


def test_no_function_runs_past_80_lines() -> None:
    """One concern a function: none in the package runs past MAX_FUNCTION_LINES (the issue's
    rule; 15 did before the split by stage)."""
    long = []
    for path in sorted(ROOT.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                size = (node.end_lineno or node.lineno) - node.lineno + 1
                if size > MAX_FUNCTION_LINES:
                    long.append(f"{path.relative_to(ROOT)}:{node.lineno} {node.name} ({size})")
    assert not long, long
