"""The layout's rules, read from the source (every import, at module level or inside a
function): no import circles; the kinematics imports neither mujoco nor gymnasium; the crease
pattern layer imports no kinematics; the generic kinematics imports nothing of the lattice."""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent / "origami_sim"

#: The crease-pattern layer: the one type, its readers and producers.
PATTERNS = {"sheet", "svg", "read", "generators", "angles", "errors", "names"}
#: The lattice's modules (the producer and its own references).
LATTICE = {
    "trilattice", "pattern", "kinematics.forward", "kinematics.branches",
    "kinematics.interference", "kinematics.nine_plate", "kinematics.constraints",
    "kinematics.continuation",
}  # fmt: skip
#: Generic kinematics: any crease pattern.
GENERIC_KINEMATICS = {"kinematics.rigid", "kinematics.compliant", "kinematics.contact"}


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


def test_the_layers_import_only_downward() -> None:
    deps, ext = _graph()
    bad = []
    for name, ds in deps.items():
        if name.startswith("kinematics"):
            bad += [f"{name} imports {x}" for x in ext[name] & {"mujoco", "gymnasium"}]
        if name in PATTERNS:
            bad += [f"{name} imports {d}" for d in ds if d.startswith("kinematics")]
            bad += [f"{name} imports {x}" for x in ext[name] & {"mujoco", "gymnasium"}]
        if name in GENERIC_KINEMATICS:
            bad += [f"{name} imports the lattice's {d}" for d in ds if d in LATTICE]
    assert not bad, "\n".join(sorted(bad))


def test_the_rules_see_an_import_inside_a_function(tmp_path: Path) -> None:
    """The scanner counts function-level imports (the circle it found was one)."""
    p = tmp_path / "m.py"
    p.write_text(
        "def f():\n    from origami_sim.kinematics.forward import forward\n    import mujoco\n"
    )
    ours, other = _imports(p, _modules())
    assert "kinematics.forward" in ours and "mujoco" in other
