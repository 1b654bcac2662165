"""Exports other tools read: angle tables (CSV), FOLD files, and meshes of a folded state.

* CSV: time [s], drive θ [deg], then every crease's measured fold angle and its reference
  (closed-form kinematics at the measured drive angles) [deg], FOLD convention: 0 flat,
  valley > 0, mountain < 0 (column ``<crease>_fold_measured_deg`` /
  ``<crease>_fold_reference_deg``), and a ``reference_note`` saying why a row has no reference
  (past the end of the branch, where the closed form has no state).
* FOLD (https://github.com/edemaine/fold, spec 1.1): the flat crease pattern with its M/V
  assignment and fold angles, and ``file_frames`` holding the folding sequence. Each frame
  inherits the topology of frame 0 and sets everything that changes: its 3D vertex
  coordinates and its own ``edges_foldAngle`` (a FOLD reader that honours inheritance would
  otherwise give every frame the key frame's angles). A frame off the pattern's branch (past
  a lock, or a crease folded against the kinematics) lists those edges in
  ``origami_sim:off_branch``.
* Meshes (trimesh): every plate as a closed solid (bevelled prism, origami_sim.kinematics.solids)
  at a folded state. STL: one named solid per plate in one ASCII file (a slicer or CAD tool reads
  each plate as a closed body; plates touch at their seams, so one merged surface could not
  be closed). GLB: one named node per plate.
"""

from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from origami_sim import __version__
from origami_sim.kinematics.geometry import fold_angles
from origami_sim.kinematics.solids import bevelled_edges, plate_solid
from origami_sim.patterns.triangulated import CreasePattern
from origami_sim.patterns.trilattice import lattice_supports as lattice_supports  # moved there

Array = NDArray[np.float64]


#: Column of the CSV that says why a row has no reference.
REFERENCE_NOTE = "no closed-form state at these drive angles (past the end of the branch)"


def write_angles_csv(
    path: Path,
    crease_names: tuple[str, ...],
    time: Array,
    drive: Array,
    measured: Array,
    reference: Array,
    drive_column: str = "theta_deg",
    note: str = REFERENCE_NOTE,
) -> None:
    """One row per sample (see the module docstring for the columns and convention).

    Args:
        crease_names: C names, as everywhere else ("J-B").
        time: (k,) [s]; drive: (k,) θ [rad]; measured, reference: (k, C) fold angles [rad]
            (reference NaN where the kinematics has no state).
    """
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(
            ["time_s", drive_column]
            + [f"{c}_fold_measured_deg" for c in crease_names]
            + [f"{c}_fold_reference_deg" for c in crease_names]
            + ["reference_note"]
        )
        for i in range(len(time)):
            dv = math.degrees(drive[i]) if drive_column.endswith("_deg") else drive[i]
            row = [f"{time[i]:.6f}", f"{dv:.6f}"]
            row += [f"{math.degrees(v):.6f}" for v in measured[i]]
            ok = np.isfinite(reference[i])
            row += [
                f"{math.degrees(v):.6f}" if f else "" for v, f in zip(reference[i], ok, strict=True)
            ]
            row.append("" if ok.all() else note)
            w.writerow(row)


#: A crease folded less than this [rad] counts as flat (no sign to contradict).
FLAT_TOL = math.radians(0.01)


def fold_document(
    pattern: CreasePattern,
    mv: NDArray[np.int8],
    frames: list[Array],
    *,
    reference: list[Array] | None = None,
    times: list[float] | None = None,
    side: float = 1.0,
    title: str = "",
    base_faces: tuple[int, ...] = (),
    held_face: int | None = None,
    source: dict[str, Any] | None = None,
) -> tuple[dict[str, Any], int]:
    """A FOLD 1.1 document: crease pattern (frame 0) and folded frames (3D coordinates).

    Args:
        pattern: the crease pattern (flat, plate sides).
        mv: (C,) -1 mountain / +1 valley per crease as the pattern leaves the flat state.
        frames: list of (V, 3) folded vertex positions [plate sides].
        reference: per frame, the (C,) kinematic fold angles at that frame's drive [rad]
            (NaN: no state of the branch there), to flag frames that are off the branch.
        times: the simulated time of each frame [s] (in its title), optional.
        side: plate side [m]: coordinates are written in metres.
        title: file title.
        base_faces, held_face: plates held in the base plane and the one welded to the world
            (``origami_sim:base_faces`` / ``origami_sim:held_face``: with them the reader
            rebuilds the lattice's supports, so the file reads back as the same mechanism).
        source: the producer's tag (``origami_sim:source``: the lattice's size and pattern,
            by which the reader knows it for the lattice where its crease pattern is that).

    The crease pattern's assignment is the sign of each crease at the last frame (its fold
    target, ``edges_foldAngle`` of frame 0), which is ``mv`` unless the crease crossed flat
    along the branch. A frame that is off the branch (no reference state, or a crease folded
    against the reference's sign) carries ``origami_sim:off_branch`` with those edges. Returns
    the document and the number of frames off the branch.
    """
    cp = pattern
    edges = cp.edges.tolist()
    crease_of = {frozenset(e): i for i, e in enumerate(cp.creases.tolist())}
    edge_crease = [crease_of.get(frozenset(e)) for e in edges]
    folds = [fold_angles(cp, X) for X in frames]
    assignment = _assignment(edge_crease, mv, folds, reference)

    def edge_angles(fold: Array) -> list[float]:
        # FOLD: degrees, valley > 0; boundary edges 0.
        return [0 if c is None else round(math.degrees(float(fold[c])), 6) for c in edge_crease]

    file_frames = [
        _folded_frame(k, X, edge_angles(fold), side, None if times is None else times[k])
        for k, (X, fold) in enumerate(zip(frames, folds, strict=True))
    ]
    refs = reference if reference is not None else [None] * len(folds)
    for frame, fold, ref in zip(file_frames, folds, refs, strict=True):
        if ref is not None and (against := _against(edge_crease, fold, ref)):
            frame["origami_sim:off_branch"] = against
    off = sum("origami_sim:off_branch" in f for f in file_frames)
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
            [round(float(x) * side, 15), round(float(y) * side, 15)] for x, y, _ in cp.vertices
        ],
        "edges_vertices": edges,
        "edges_assignment": assignment,
        # The crease pattern's fold angles are the targets: the last frame's.
        "edges_foldAngle": edge_angles(folds[-1]) if folds else [0] * len(edges),
        "faces_vertices": cp.faces.tolist(),
        "file_frames": file_frames,
    }
    extra = {"base_faces": list(base_faces) or None, "held_face": held_face, "source": source}
    doc.update({f"origami_sim:{k}": v for k, v in extra.items() if v is not None})
    return doc, off


def _assignment(
    edge_crease: list[int | None],
    mv: NDArray[np.int8],
    folds: list[Array],
    reference: list[Array] | None,
) -> list[str]:
    """Each edge's FOLD assignment: B off the creases; a crease's sign at the last frame (the
    reference's where it has one), or ``mv``'s where it is flat there."""
    final = np.array(mv, dtype=float)
    if folds:
        last = folds[-1] if reference is None else reference[-1]
        last = np.where(np.isfinite(last), last, folds[-1])
        final = np.where(np.abs(last) > FLAT_TOL, np.sign(last), final)
    return [
        "B" if c is None else "V" if final[c] > 0 else "M" if final[c] < 0 else "F"
        for c in edge_crease
    ]


def _folded_frame(
    k: int, X: Array, angles: list[float], side: float, t: float | None
) -> dict[str, Any]:
    """FOLD frame ``k``: the folded vertices X (V, 3) [plate sides] in metres, its edges'
    fold angles [deg], the time [s] in its title."""
    when = "" if t is None else f" at t = {t:.3f} s"
    return {
        "frame_title": f"folded state {k}{when}",
        "frame_classes": ["foldedForm"],
        "frame_attributes": ["3D"],
        "frame_parent": 0,
        "frame_inherit": True,
        "vertices_coords": [[round(float(c) * side, 9) for c in v] for v in X],
        "edges_foldAngle": angles,
    }


def _against(edge_crease: list[int | None], fold: Array, ref: Array) -> list[int]:
    """The edges whose crease has no reference state (NaN) or is folded against the
    reference's sign (fold (C,), ref (C,) [rad]): a frame off the branch."""
    return [
        e
        for e, c in enumerate(edge_crease)
        if c is not None
        and (not np.isfinite(ref[c]) or (abs(ref[c]) > FLAT_TOL and fold[c] * ref[c] < 0))
    ]


def lattice_fold_document(n: int, pattern: int, thetas: Array) -> dict[str, Any]:
    """The n² lattice's FOLD document with its kinematic states at drive angles ``thetas``
    [rad] (the closed form, symmetric drive; every one must exist) as its frames: what
    ``origami-sim simulate`` writes, without the simulation."""
    from origami_sim.kinematics.lattice.forward import forward
    from origami_sim.patterns.trilattice import lattice

    st = forward(n, pattern, np.asarray(thetas, dtype=float))
    if not st.exists.all():
        raise ValueError(f"no state of pattern {pattern} at some of the drive angles {thetas}")
    lat = lattice(n)
    doc, _ = fold_document(
        lat.crease_pattern,
        lat.mv_assignment(pattern),
        list(st.positions),
        title=f"{n * n}-plate mechanism, pattern {pattern}",
        **lattice_supports(n),
        source={"kind": "lattice", "n": n, "pattern": pattern},
    )
    return doc


def write_fold(path: Path, doc: dict[str, Any]) -> None:
    path.write_text(json.dumps(doc, indent=1))


@dataclass(frozen=True)
class PlateSolids:
    """Every plate as a closed solid (a trimesh.Trimesh each), by name."""

    names: tuple[str, ...]
    meshes: tuple[Any, ...]

    def write_stl(self, path: Path) -> None:
        """ASCII STL with one ``solid <plate>`` block per plate."""
        from trimesh.exchange.stl import export_stl_ascii

        parts = []
        for name, m in zip(self.names, self.meshes, strict=True):
            text = export_stl_ascii(m)
            lines = text.splitlines()
            lines[0], lines[-1] = f"solid {name}", f"endsolid {name}"
            parts.append("\n".join(lines))
        path.write_text("\n".join(parts) + "\n")

    def write_glb(self, path: Path) -> None:
        """glTF binary with one node (and mesh) per plate, named after it."""
        import trimesh

        scene = trimesh.Scene()
        for name, m in zip(self.names, self.meshes, strict=True):
            scene.add_geometry(m, node_name=name, geom_name=name)
        path.write_bytes(scene.export(file_type="glb"))


def plates_solids(
    pattern: CreasePattern, plate_vertices: Array, thickness: float, bevel: float
) -> PlateSolids:
    """The plates at a folded state as closed bevelled solids.

    Args:
        pattern: the crease pattern (which edges are creases, plate names).
        plate_vertices: (F, 3, 3) each plate's corners in the world [m].
        thickness: plate thickness [m]; bevel: bevel width along creases [m].
    """
    import trimesh

    flags = bevelled_edges(pattern)
    meshes = []
    for tri, fl in zip(plate_vertices, flags, strict=True):
        v, f = plate_solid(tri, thickness, bevel, fl)
        meshes.append(trimesh.Trimesh(vertices=v, faces=f, process=False))
    return PlateSolids(pattern.face_names, tuple(meshes))


def sheet_fold_document(
    sheet: Any,
    crease_edge: NDArray[np.intp],
    frames: list[Array],
    folds: list[Array],
    references: list[Array],
    times: list[float],
    title: str = "",
) -> tuple[dict[str, Any], int]:
    """A FOLD 1.1 document of a simulated crease pattern: the pattern itself as frame 0 (its
    own vertices, edges, assignments, faces and edge names, so that reading it back gives the
    same mechanism) and one folded frame per sample.

    Args:
        sheet: the crease pattern (origami_sim.patterns.sheet.Sheet), coordinates in its own units.
        crease_edge: (C,) edge index of each crease.
        frames: per frame, (V, 3) vertex positions [the sheet's units].
        folds: per frame, (C,) measured fold angles [rad].
        references: per frame, (C,) the branch's fold angles [rad] (NaN: none there).
        times: per frame, simulated time [s].

    Returns:
        The document and the number of frames off the branch (``origami_sim:off_branch``
        lists the edges folded against the branch's sign or with no branch state).
    """
    doc = sheet.to_fold(title=title or sheet.title)
    doc["file_creator"] = f"origami_sim {__version__}"
    doc["frame_title"] = "crease pattern"
    doc["origami_sim:edges_name"] = list(sheet.edge_names)
    E = len(sheet.edges)

    def edge_angles(fold: Array) -> list[float]:
        out = [0.0] * E
        for c, e in enumerate(crease_edge.tolist()):
            out[e] = round(math.degrees(float(fold[c])), 6)
        return out

    file_frames = []
    off = 0
    for k, (X, fold, ref) in enumerate(zip(frames, folds, references, strict=True)):
        against = [
            int(crease_edge[c])
            for c in range(len(crease_edge))
            if not np.isfinite(ref[c]) or (abs(ref[c]) > FLAT_TOL and fold[c] * ref[c] < 0)
        ]
        frame: dict[str, Any] = {
            "frame_title": f"folded state {k} at t = {times[k]:.3f} s",
            "frame_classes": ["foldedForm"],
            "frame_attributes": ["3D"],
            "frame_parent": 0,
            "frame_inherit": True,
            "vertices_coords": [[round(float(c), 9) for c in v] for v in X],
            "edges_foldAngle": edge_angles(fold),
        }
        if against:
            frame["origami_sim:off_branch"] = sorted(against)
            off += 1
        file_frames.append(frame)
    if file_frames:
        doc["file_classes"] = ["singleModel", "animation"]
        doc["file_frames"] = file_frames
    return doc, off


#: What :func:`triangulate_frames` gives each folded frame of its own.
FRAME_TOPOLOGY = (
    "edges_vertices",
    "edges_assignment",
    "edges_foldAngle",
    "faces_vertices",
    "origami_sim:edges_name",
)


def triangulate_frames(
    doc: dict[str, Any],
    tris: NDArray[np.intp],
    hinges: NDArray[np.intp],
    hinge_edge: NDArray[np.intp],
    hinge_angles: Array,
) -> None:
    """Give every folded frame of ``doc`` (:func:`sheet_fold_document`) the faces of the
    model that bent: its triangles, the diagonals it added as ``F`` edges after the sheet's
    own, and every hinge's fold angle, so that a frame's angles are its coordinates' (a bent
    panel is no planar polygon: its own normal is an average, off by degrees). Frame 0 stays
    the crease pattern as drawn, so the file reads back as the same pattern. A facet's edge
    keeps its fold angle (how far the panel bends there), though the FOLD spec gives an ``F``
    edge of a crease pattern 0: it is the folded state's angle, not the pattern's.

    Args:
        tris: (T, 3) triangles over the sheet's vertices, counter-clockwise in the flat sheet.
        hinges: (H, 2+) each hinge's axis nodes first; hinge_edge: (H,) its sheet edge (-1: a
            diagonal).
        hinge_angles: (k, H) every hinge's fold angle per folded frame [rad].
    """
    E = len(doc["edges_vertices"])
    diagonal = np.nonzero(hinge_edge < 0)[0]
    edge_of_hinge = np.where(hinge_edge < 0, 0, hinge_edge)
    edge_of_hinge[diagonal] = E + np.arange(len(diagonal))
    edges = [*doc["edges_vertices"], *hinges[diagonal, :2].tolist()]
    assignment = [*doc["edges_assignment"], *["F"] * len(diagonal)]
    names = [*doc["origami_sim:edges_name"], *(f"d{k}" for k in range(len(diagonal)))]
    faces = tris.tolist()
    frames = doc.get("file_frames", [])
    if len(frames) != len(hinge_angles):
        raise ValueError(f"{len(frames)} frames but hinge angles for {len(hinge_angles)}")
    for frame, th in zip(frames, hinge_angles, strict=True):
        angles = [0.0] * len(edges)
        for e, a in zip(edge_of_hinge.tolist(), np.degrees(th).tolist(), strict=True):
            angles[e] = round(a, 6)
        values = (edges, assignment, angles, faces, names)
        frame.update(dict(zip(FRAME_TOPOLOGY, values, strict=True)))


def sheet_solids(
    rs: Any, R: Array, t: Array, scale: float, thickness: float, bevel: float
) -> PlateSolids:
    """The plates of a crease pattern at poses R (P, 3, 3), t (P, 3) [sheet units] as closed
    bevelled solids in metres (``scale``: metres per sheet unit), one mesh per plate (its
    faces' convex pieces)."""
    import trimesh

    from origami_sim.kinematics.solids import convex_pieces, polygon_solid

    X = rs.vertices3
    creases = {frozenset(rs.crease_ends[c].tolist()) for c in range(rs.n_creases)}
    meshes, plate_names = [], []
    for p in range(rs.n_plates):
        parts = []
        for f in rs.plate_faces[p]:
            cyc = list(rs.sheet.faces[f])
            for piece in convex_pieces(X[cyc, :2]):
                vs = [cyc[i] for i in piece]
                poly = (X[vs] @ R[p].T + t[p]) * scale
                bev = np.array(
                    [frozenset((vs[i], vs[(i + 1) % len(vs)])) in creases for i in range(len(vs))]
                )
                v, fc = polygon_solid(poly, thickness, bevel, bev)
                parts.append(trimesh.Trimesh(vertices=v, faces=fc, process=False))
        meshes.append(parts[0] if len(parts) == 1 else trimesh.util.concatenate(parts))
        plate_names.append(f"p{p}")
    return PlateSolids(tuple(plate_names), tuple(meshes))


def triangle_solids(corners: Array, thickness: float, strain: Array | None = None) -> PlateSolids:
    """Compliant panels' triangles as closed prisms of ``thickness`` [m], named t0, t1, ...:
    ``corners`` (T, 3, 3) each triangle's corners [m] (counter-clockwise in the flat sheet);
    with ``strain`` (T,) each coloured by it (viridis, 0 .. the largest), which the GLB keeps
    (STL has no colour)."""
    import trimesh
    from matplotlib import colormaps

    from origami_sim.kinematics.solids import polygon_solid

    colours = None
    if strain is not None:
        top = float(np.max(strain, initial=0.0))
        rgba = colormaps["viridis"](np.asarray(strain) / top if top > 0 else np.zeros(len(corners)))
        colours = np.round(np.asarray(rgba) * 255).astype(np.uint8)
    meshes = []
    for t, tri in enumerate(corners):
        v, f = polygon_solid(tri, thickness, 0.0, np.zeros(3, dtype=bool))
        fc = None if colours is None else np.repeat(colours[t][None, :], len(f), axis=0)
        meshes.append(trimesh.Trimesh(vertices=v, faces=f, face_colors=fc, process=False))
    return PlateSolids(tuple(f"t{t}" for t in range(len(corners))), tuple(meshes))
