"""The live viewer's playback of a run with panels that bend (``origami-sim view RUN`` on a
``simulate --panels compliant`` folder): the sheet's triangles at every frame of its
``fold.fold``, each coloured by its nodes' mean strain (viridis, 0 .. the run's largest, as
``final.png`` and the GLB), the frame's fold percent, strain and crease angles in the panel.

The same controls as the rigid viewers (:class:`origami_sim.app.viewer._PlaybackControls`:
play, frame, Export, fast rendering); "Simulate" says where a new run comes from, since a
compliant run is replayed from its files.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from origami_sim.app.viewer import _PlaybackControls, frame_time
from origami_sim.errors import OrigamiError

Array = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class CompliantPlayback:
    """A compliant run to play: per frame the time [s], node positions (k, V, 3) [file
    units], vertex strain (k, V) and crease fold angles (k, C) [rad]."""

    time: Array
    nodes: Array
    strain: Array
    fold: Array
    #: Each frame's own faces, edges and angles as the run wrote them (the model's
    #: triangles: :func:`origami_sim.outputs.export.triangulate_frames`), for the export.
    topology: tuple[dict[str, Any], ...] = ()

    def __len__(self) -> int:
        return len(self.time)


def read_compliant_run(folder: Path) -> tuple[Any, CompliantPlayback]:
    """The pattern (frame 0 of the run's fold.fold) and its frames, or a one-line error."""
    from origami_sim.patterns.read import read_pattern

    try:
        doc = json.loads((folder / "fold.fold").read_text())
        sheet = read_pattern(folder / "fold.fold")
    except (OSError, ValueError) as e:
        raise OrigamiError(f"{folder} is not a run folder of origami-sim simulate ({e})") from None
    frames = doc.get("file_frames", [])
    if not frames or any("origami_sim:vertices_strain" not in f for f in frames):
        raise OrigamiError(f"{folder}/fold.fold has no compliant frames (vertices_strain) to play")
    crease_edges = sheet.creases
    times, nodes, strain, fold = [], [], [], []
    for k, f in enumerate(frames):
        times.append(frame_time(f, k))
        nodes.append(np.array(f["vertices_coords"], dtype=float))
        strain.append(np.array(f["origami_sim:vertices_strain"], dtype=float))
        fold.append(np.radians(np.array(f["edges_foldAngle"], dtype=float)[crease_edges]))
    from origami_sim.outputs.export import FRAME_TOPOLOGY

    topology = tuple({k: f[k] for k in FRAME_TOPOLOGY if k in f} for f in frames)
    pb = CompliantPlayback(
        np.array(times), np.array(nodes), np.array(strain), np.array(fold), topology
    )
    return sheet, pb


@dataclass
class CompliantState:
    """What the compliant viewer shows now (tests read it)."""

    frame: int = 0
    mode: str = "playback"
    playback: Any = None
    colours: Any = None  # (T, 3) uint8 each triangle's colour


class CompliantViewer(_PlaybackControls):
    """Plays a compliant run folder (module docstring)."""

    def __init__(
        self, folder: Path, host: str = "127.0.0.1", port: int = 8080, fast_render: bool = False
    ) -> None:
        from origami_sim.kinematics.compliant import triangulate

        self.sheet, pb = read_compliant_run(Path(folder))
        self.tris = triangulate(self.sheet)[0]
        X = np.column_stack([self.sheet.vertices, np.zeros(len(self.sheet.vertices))])
        e = self.sheet.edges
        self.unit = float(np.median(np.linalg.norm(X[e[:, 1]] - X[e[:, 0]], axis=1)))
        self.top = float(pb.strain.max(initial=0.0))
        self._open_server(host, port, fast_render)
        self.state = CompliantState()
        self._build_scene(pb)
        self._build_gui()
        self.load_playback(pb, frame=len(pb) - 1)  # the settled sheet first
        self.scrub.value = len(pb) - 1  # the slider with it

    def _build_scene(self, pb: CompliantPlayback) -> None:
        from origami_sim.model.mjcf import fit_camera

        sc = self.server.scene
        sc.reset()
        sc.set_up_direction("+z")
        self._apply_lighting()
        pts = pb.nodes.reshape(-1, 3) / self.unit
        size = float(np.ptp(pts[:, :2], axis=0).max())
        sc.add_grid(
            "/floor", width=2 * size, height=2 * size,
            position=(*(0.5 * (pts[:, :2].min(axis=0) + pts[:, :2].max(axis=0))).tolist(),
                      float(pts[:, 2].min()) - 0.15 * size),
        )  # fmt: skip
        cam = self.server.initial_camera
        cam.position = tuple(fit_camera(pts, np.array([-0.45, 1.0, -0.75]), fovy=50.0, aspect=1.4))
        cam.look_at = tuple(0.5 * (pts.min(axis=0) + pts.max(axis=0)))

    def _build_gui(self) -> None:
        gui = self.server.gui
        self.info = gui.add_markdown("")
        self._playback_widgets(gui)
        self.angles = gui.add_markdown("")
        self._wire_playback()

    def colours(self, strain: Array) -> NDArray[np.uint8]:
        """(T, 3) each triangle's colour: its nodes' mean strain on viridis, 0 .. the run's
        largest."""
        from matplotlib import colormaps

        s = strain[self.tris].mean(axis=1)
        rgba = colormaps["viridis"](s / self.top if self.top > 0 else np.zeros(len(s)))
        return np.round(np.asarray(rgba)[:, :3] * 255).astype(np.uint8)

    def _show_playback(self, pb: CompliantPlayback, k: int) -> None:
        import trimesh

        X = pb.nodes[k][self.tris].reshape(-1, 3) / self.unit  # a triangle's own corners
        faces = np.arange(len(X)).reshape(-1, 3)
        colours = self.colours(pb.strain[k])
        both = np.vstack([faces, faces[:, ::-1]])  # both sides drawn
        mesh = trimesh.Trimesh(
            vertices=X, faces=both, face_colors=np.vstack([colours, colours]), process=False
        )
        self.server.scene.add_mesh_trimesh("/sheet", mesh)
        self.state.colours = colours
        self._readout(k)

    def scene_vertices(self) -> Array:
        """(V, 3) the sheet's nodes as the current frame draws them [plate sides]."""
        pb = self.state.playback
        return np.asarray(pb.nodes[self.state.frame] / self.unit)

    def _readout(self, k: int) -> None:
        pb = self.state.playback
        names = [self.sheet.edge_names[int(e)] for e in self.sheet.creases]
        self.info.content = (
            f"**{self.sheet.title or 'crease pattern'}**, compliant panels  \n"
            f"{len(self.tris)} triangles, {len(names)} creases  \nplayback MuJoCo: frame "
            f"{k + 1}/{len(pb.time)}, t = {pb.time[k]:.3f} s, strain max "
            f"{float(pb.strain[k].max()):.2e} (colours 0 .. {self.top:.2e})"
        )
        rows = "\n".join(
            f"| {c} | {math.degrees(float(a)):8.3f} |"
            for c, a in list(zip(names, pb.fold[k], strict=True))[:60]
        )
        self.angles.content = "| crease | fold [deg] |\n|---|---|\n" + rows

    def simulate(self) -> Any:
        self.info.content += (
            "  \n(a compliant run is replayed from its folder: fold it again with "
            "`origami-sim simulate ... --panels compliant`)"
        )
        return None

    def export(self, folder: Path, client: Any | None = None) -> tuple[Path, Path | None]:
        """The current frame as FOLD (the pattern plus this folded frame, its strain) and a
        PNG of the client's view, if one is given."""
        from origami_sim.outputs.export import sheet_fold_document, write_fold

        folder.mkdir(parents=True, exist_ok=True)
        pb, k = self.state.playback, self.state.frame
        stem = f"{(self.sheet.title or 'sheet').split(',')[0].replace(' ', '_')}-frame{k}"
        nan = np.full(pb.fold.shape[1], np.nan)
        doc, _ = sheet_fold_document(
            self.sheet, self.sheet.creases, [pb.nodes[k]], [pb.fold[k]], [nan], [pb.time[k]]
        )
        frame = doc["file_frames"][0]
        frame["origami_sim:vertices_strain"] = pb.strain[k].tolist()
        if pb.topology:  # the run's triangles, so that the angles are the coordinates'
            frame.update(pb.topology[k])
        path = folder / f"{stem}.fold"
        write_fold(path, doc)
        return path, self._png(folder, stem, client)
