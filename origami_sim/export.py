"""Exports other tools read: angle tables (CSV), FOLD files, and meshes of a folded state.

* CSV: time, drive angle, every crease's measured and analytic fold angle [deg].
* FOLD (https://github.com/edemaine/fold, spec 1.1): the flat crease pattern with its M/V
  assignment and fold angles, and ``file_frames`` holding the folding sequence (3D vertex
  coordinates, each frame inheriting the topology of frame 0). Origami Simulator and the FOLD
  tools read this layout.
* Meshes (trimesh): every plate as a thin solid at a folded state, STL and GLB.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from origami_sim import __version__
from origami_sim.kinematics.geometry import fold_angles
from origami_sim.pattern import CreasePattern

Array = NDArray[np.float64]


def write_angles_csv(
    path: Path,
    crease_names: tuple[str, ...],
    time: Array,
    drive: Array,
    measured: Array,
    analytic: Array,
) -> None:
    """One row per sample: time [s], drive θ [deg], then measured/analytic fold angle per crease
    [deg] (FOLD convention: valley > 0)."""
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(
            ["time_s", "theta_deg"]
            + [f"{c}_measured_deg" for c in crease_names]
            + [f"{c}_analytic_deg" for c in crease_names]
        )
        for i in range(len(time)):
            row = [f"{time[i]:.6f}", f"{math.degrees(drive[i]):.6f}"]
            row += [f"{math.degrees(v):.6f}" for v in measured[i]]
            row += ["" if not np.isfinite(v) else f"{math.degrees(v):.6f}" for v in analytic[i]]
            w.writerow(row)


def fold_document(
    pattern: CreasePattern,
    mv: NDArray[np.int8],
    frames: list[Array],
    *,
    side: float = 1.0,
    title: str = "",
) -> dict[str, Any]:
    """A FOLD 1.1 document: crease pattern (frame 0) and folded frames (3D coordinates).

    Args:
        pattern: the crease pattern (flat, plate sides).
        mv: (C,) -1 mountain / +1 valley per crease.
        frames: list of (V, 3) folded vertex positions [plate sides].
        side: plate side [m]: coordinates are written in metres.
        title: file title.
    """
    cp = pattern
    edges = cp.edges.tolist()
    crease_of = {frozenset(e): i for i, e in enumerate(cp.creases.tolist())}
    assignment: list[str] = []
    angle: list[float] = []
    fold_last = None
    if frames:
        fold_last = fold_angles(cp, frames[-1])
    for a, b in edges:
        c = crease_of.get(frozenset((a, b)))
        if c is None:
            assignment.append("B")
            angle.append(0)
        else:
            assignment.append("V" if mv[c] > 0 else "M" if mv[c] < 0 else "F")
            # FOLD: degrees, valley > 0; the target of the fold is the last frame's angle.
            angle.append(
                round(math.degrees(float(fold_last[c])), 6) if fold_last is not None else 0
            )
    doc: dict[str, Any] = {
        "file_spec": 1.1,
        "file_creator": f"origami_sim {__version__}",
        "file_title": title,
        "file_classes": ["singleModel", "animation"] if frames else ["singleModel"],
        "frame_title": "crease pattern",
        "frame_classes": ["creasePattern"],
        "frame_attributes": ["2D", "manifold", "orientable"],
        "frame_unit": "m",
        "vertices_coords": [
            [round(float(x) * side, 9), round(float(y) * side, 9)] for x, y, _ in cp.vertices
        ],
        "edges_vertices": edges,
        "edges_assignment": assignment,
        "edges_foldAngle": angle,
        "faces_vertices": cp.faces.tolist(),
        "file_frames": [
            {
                "frame_title": f"folded state {k}",
                "frame_classes": ["foldedForm"],
                "frame_attributes": ["3D"],
                "frame_parent": 0,
                "frame_inherit": True,
                "vertices_coords": [[round(float(c) * side, 9) for c in v] for v in X],
            }
            for k, X in enumerate(frames)
        ],
    }
    return doc


def write_fold(path: Path, doc: dict[str, Any]) -> None:
    path.write_text(json.dumps(doc, indent=1))


def plates_mesh(plate_vertices: Array, thickness: float) -> Any:
    """One trimesh.Trimesh of every plate as a thin prism.

    Args:
        plate_vertices: (F, 3, 3) each plate's corners in the world [m].
        thickness: plate thickness [m].
    """
    import trimesh

    parts = []
    for tri in plate_vertices:
        n = np.cross(tri[1] - tri[0], tri[2] - tri[0])
        n = n / np.linalg.norm(n) * (thickness / 2)
        v = np.vstack([tri + n, tri - n])
        faces = [
            [0, 1, 2],
            [3, 5, 4],
            [0, 3, 4],
            [0, 4, 1],
            [1, 4, 5],
            [1, 5, 2],
            [2, 5, 3],
            [2, 3, 0],
        ]
        parts.append(trimesh.Trimesh(vertices=v, faces=faces, process=False))
    return trimesh.util.concatenate(parts)
