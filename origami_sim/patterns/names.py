"""Names for vertices, plates and creases, from one place.

n <= 3 keeps the paper's letters: the nine-plate mechanism (Table 1) is

    row 3:          G
    row 2:        H   F
    row 1:      I   J   E
    row 0:    A   B   C   D

the four-plate one (section 2) has A, B, C on the base line, F and D above them and E on top,
and the single plate n = 1 is A, B (base) and C (apex). For n >= 4 a vertex is named "r.k":
row r from the bottom, index k from the left, both from 0. A crease is named by its two vertex
names joined by "-", a plate by its three vertex names joined by "-" (letters run together for
n <= 3, as the paper writes "ABI").
"""

from __future__ import annotations

# Paper letters per lattice size, listed row by row from the bottom, left to right.
_LETTERS: dict[int, tuple[tuple[str, ...], ...]] = {
    1: (("A", "B"), ("C",)),
    2: (("A", "B", "C"), ("F", "D"), ("E",)),
    3: (("A", "B", "C", "D"), ("I", "J", "E"), ("H", "F"), ("G",)),
}


def vertex_name(n: int, r: int, k: int) -> str:
    """Name of lattice node (r, k) of the n-lattice."""
    if n in _LETTERS:
        return _LETTERS[n][r][k]
    return f"{r}.{k}"


def crease_name(a: str, b: str) -> str:
    """Name of the crease joining vertices named ``a`` and ``b``."""
    return f"{a}-{b}"


def plate_name(vertex_names: tuple[str, str, str] | list[str]) -> str:
    """Name of a plate from its vertex names: "ABI" for letters, "0.0-0.1-1.0" otherwise."""
    if all(len(v) == 1 for v in vertex_names):
        return "".join(vertex_names)
    return "-".join(vertex_names)


# -- MuJoCo element names ----------------------------------------------------------------------
# Every body, joint, equality, actuator, sensor and camera name the builder writes comes from
# here, so the simulation, the envs and the tests look them up the same way.

CAMERAS = ("overview", "top", "side")
#: MuJoCo integrators a run may use (mjcf maps them to mjtIntegrator).
INTEGRATORS = ("rk4", "implicitfast", "implicit", "euler")
#: The compliant MuJoCo models (``--compliant-model``, the envs' ``compliant_model=``): "panels"
#: rigid triangles on spring hinges, "nodes" Origami Simulator's formulation.
COMPLIANT_MODELS = ("panels", "nodes")
#: The sheet's stiffness by name (``--stiffness``, the envs' ``stiffness=``): "sheet" from its
#: thickness and modulus, "origami-simulator" Origami Simulator's defaults in its units.
STIFFNESS = ("sheet", "origami-simulator")
HOME_KEY = "home"
FLOOR = "floor"


def body(plate: str) -> str:
    """Body of a plate."""
    return f"plate_{plate}"


def mesh(shape: str) -> str:
    """Mesh of one plate shape (plates of equal shape and orientation share it)."""
    return f"plate_mesh_{shape}"


def geom(plate: str) -> str:
    """Collision geom (the whole solid, hidden) of a plate."""
    return f"geom_{plate}"


def visual_geom(plate: str, side: str) -> str:
    """Visual geom of one side ("front" or "back") of a plate."""
    return f"visual_{plate}_{side}"


def crease_joint(crease: str) -> str:
    """Hinge joint of a crease on the spanning tree."""
    return f"crease_{crease}"


def pivot_joint(vertex: str) -> str:
    """In-plane hinge of a pivot: its coordinate is the gap's closing from flat [rad]
    (``mjcf.sheet.sheet_pivots``)."""
    return f"pivot_{vertex}"


def loop_equality(crease: str, vertex: str) -> str:
    """Connect equality closing a loop at one end of a crease off the tree."""
    return f"loop_{crease}_{vertex}"


def coupling_equality(vertex: str) -> str:
    """Joint equality holding a pivot's closing equal to the driving one (coupled pivots)."""
    return f"couple_{vertex}"


def base_carrier(plate: str) -> str:
    """Body that carries a base plate in the base plane (a crease pattern's
    ``origami_sim:base_faces``): it slides and turns in the plane, the plate welded to it."""
    return f"base_{plate}"


def base_joint(plate: str, axis: str) -> str:
    """One of a base carrier's planar joints: axis "x", "y" (slides) or "rz" (turn)."""
    return f"base_{plate}_{axis}"


def base_equality(plate: str) -> str:
    """Weld of a base plate to its carrier."""
    return f"base_{plate}"


def actuator(vertex: str | None = None) -> str:
    """Position actuator on the driving angle (symmetric: one, "drive")."""
    return "drive" if vertex is None else f"drive_{vertex}"


def sensor(joint: str) -> str:
    return f"q_{joint}"
