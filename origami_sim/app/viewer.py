"""A live web viewer (viser): move the drive and watch the sheet fold; play simulated runs.

``origami-sim view --plates N [--pattern P]`` (or ``view RUN_FOLDER``) serves a page and prints
its URL (``--host``, ``--port``; a browser only with ``--open``), so it also works through an
SSH port forward. ``pip install -e ".[viewer]"`` brings viser.

Scene: every plate is a rigid solid (the bevelled plate of origami_sim.kinematics.solids) whose
front and back halves have the sheet's two colours, the held plate grey; mountain creases red,
valley creases blue; a floor grid. Moving the drive sets each plate's pose from the kinematic state
(the closed form of the lattice, :func:`origami_sim.kinematics.lattice.forward.forward`), clamped to
the pattern's folding range; the panel shows DOF, the range and its end, and every crease's fold
angle. "Simulate" runs MuJoCo in the background and plays the measured fold with play/pause, a
time slider and the error against the closed form. A run folder opens in that playback mode
(its ``fold.fold`` frames). "Export" writes the current state as FOLD and a PNG of the view.

A plate's pose comes from three of its vertices: with (p0, p1, p2) its flat corners and
(q0, q1, q2) the state's, R = [e1 e2 e3](q) [e1 e2 e3](p)ᵀ (e1 along the first edge, e3 the
normal), t = q_c - R p_c; exact for rigid plates.
"""

from __future__ import annotations

import json
import math
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from origami_sim.errors import OrigamiError
from origami_sim.kinematics.contact import DEFAULT_FOLD_LIMIT
from origami_sim.kinematics.lattice.forward import forward
from origami_sim.kinematics.lattice.interference import folding_range
from origami_sim.kinematics.solids import bevelled_edges, plate_halves
from origami_sim.patterns.trilattice import THETA_FLAT, check_pattern, lattice, pattern_count

Array = NDArray[np.float64]

FRONT = (204, 140, 76)
BACK = (82, 128, 173)
HELD = (140, 140, 140)
MOUNTAIN = (217, 26, 26)
VALLEY = (26, 64, 230)
#: Flags for a headless Chromium on these machines (the viewer's test and benchmark): without
#: the background-networking flags its connections are refused here; software WebGL through
#: SwiftShader.
HEADLESS_CHROMIUM_ARGS = (
    "--headless=new",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
)
#: Thickness and bevel of the drawn plates [plate sides] (the default card model's).
THICKNESS, BEVEL = 0.02, 0.1


def _frames(tri: Array) -> Array:
    """(..., 3, 3) orthonormal frames (columns e1, e2, e3) of triangles (..., 3, 3)."""
    e1 = tri[..., 1, :] - tri[..., 0, :]
    e1 = e1 / np.linalg.norm(e1, axis=-1, keepdims=True)
    e3 = np.cross(tri[..., 1, :] - tri[..., 0, :], tri[..., 2, :] - tri[..., 0, :])
    e3 = e3 / np.linalg.norm(e3, axis=-1, keepdims=True)
    e2 = np.cross(e3, e1)
    return np.stack([e1, e2, e3], axis=-1)


def plate_poses(flat: Array, folded: Array) -> tuple[Array, Array]:
    """Rotation (F, 3, 3) and translation (F, 3) taking each flat plate (F, 3, 3) to its
    folded corners (F, 3, 3): folded ≈ R @ flat + t (see the module docstring)."""
    R = _frames(folded) @ np.swapaxes(_frames(flat), -1, -2)
    t = folded.mean(axis=1) - np.einsum("fij,fj->fi", R, flat.mean(axis=1))
    return R, t


def _quat(R: Array) -> Array:
    """(F, 4) unit quaternions (w, x, y, z) of rotations (F, 3, 3)."""
    out = np.empty((R.shape[0], 4))
    for i, m in enumerate(R):
        tr = m[0, 0] + m[1, 1] + m[2, 2]
        if tr > 0:
            s = 2.0 * math.sqrt(tr + 1.0)
            q = [
                0.25 * s,
                (m[2, 1] - m[1, 2]) / s,
                (m[0, 2] - m[2, 0]) / s,
                (m[1, 0] - m[0, 1]) / s,
            ]
        else:
            k = int(np.argmax(np.diag(m)))
            j, h = (k + 1) % 3, (k + 2) % 3
            s = 2.0 * math.sqrt(1.0 + m[k, k] - m[j, j] - m[h, h])
            v = [0.0, 0.0, 0.0]
            v[k] = 0.25 * s
            v[j] = (m[j, k] + m[k, j]) / s
            v[h] = (m[h, k] + m[k, h]) / s
            q = [(m[h, j] - m[j, h]) / s, *v]
        qa = np.array(q)
        out[i] = qa / np.linalg.norm(qa)
    return out


def quat_to_matrix(q: Array) -> Array:
    """(F, 3, 3) rotation matrices of unit quaternions (F, 4) (w, x, y, z)."""
    w, x, y, z = (q[:, i] for i in range(4))
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        axis=1,
    )


@dataclass
class Playback:
    """A folding sequence to play: times [s] and vertex positions (k, V, 3) [plate sides]."""

    times: Array
    positions: Array
    error_deg: Array | None = None  # per frame: max |measured - closed form|
    label: str = ""

    def __len__(self) -> int:
        return len(self.times)


@dataclass
class ViewerState:
    """What the server shows now (tests read it)."""

    n: int
    pattern: int
    theta: float
    positions: Array
    mode: str = "kinematics"  # or "playback"
    frame: int = 0
    playback: Playback | None = None
    extra: dict[str, Any] = field(default_factory=dict)


def frame_time(frame: dict[str, Any], k: int) -> float:
    """A FOLD frame's time [s] from its title ("... t = 0.125 s ...") as our runs write it,
    else its index."""
    title = str(frame.get("frame_title", ""))
    return float(title.rsplit("t = ", 1)[1].split()[0]) if "t = " in title else float(k)


def _crease_line(scene: Any, path: str, seg: Array, sign: float) -> None:
    """A crease drawn on its plate at ``path``: the segment (1, 2, 3) in the plate's frame,
    red for a mountain (``sign`` < 0), blue for a valley."""
    colour = np.array([MOUNTAIN if sign < 0 else VALLEY], dtype=np.uint8)
    scene.add_line_segments(path, seg, np.repeat(colour[:, None, :], 2, axis=1), thickness=0.008)


class _PlaybackControls:
    """What every viewer shares: its viser server, the Simulate / play / frame / Export
    controls and their loop, and playing a run's frames (each viewer draws one with
    ``_show_playback``)."""

    server: Any
    state: Any
    lock: Any
    _playing: bool
    fast_render: bool = False

    def _open_server(self, host: str, port: int, fast_render: bool) -> Any:
        """Start the viser server (a one-line error without viser); returns viser."""
        try:
            import viser
        except ImportError:
            raise OrigamiError(
                "the viewer needs viser: pip install -e '.[viewer]' (or pip install viser)"
            ) from None
        self.fast_render = bool(fast_render)
        self.server = viser.ViserServer(host=host, port=port, verbose=False)
        self.lock = threading.RLock()
        self._playing = False
        self._syncing = False
        return viser

    @property
    def url(self) -> str:
        return f"http://{self.server.get_host()}:{self.server.get_port()}"

    def load_playback(self, pb: Any, frame: int = 0) -> None:
        """Play ``pb`` (a run's frames): the frame slider spans it, ``frame`` shown."""
        with self.lock:
            self.state.playback = pb
            self.scrub.max = max(1, len(pb) - 1)
            self.scrub.disabled = False
            self.show_frame(frame)

    def show_frame(self, k: int) -> None:
        """Show frame ``k`` of the playback (clamped to it; nothing without one)."""
        with self.lock:
            pb = self.state.playback
            if pb is None:
                return
            k = int(min(max(k, 0), len(pb) - 1))
            self.state.mode, self.state.frame = "playback", k
            self._show_playback(pb, k)

    def _frames(self) -> int:
        pb = self.state.playback
        return 0 if pb is None else len(pb)

    def _apply_lighting(self) -> None:
        """Shadows and environment reflections, or neither (``fast_render``): in software
        WebGL they cost more than half of each frame (benchmark: slider latency at n = 3 is
        about 2x lower without them)."""
        sc = self.server.scene
        sc.configure_default_lights(enabled=True, cast_shadow=not self.fast_render)
        sc.configure_environment_map(None if self.fast_render else "warehouse")

    def _playback_widgets(self, gui: Any) -> None:
        self.fast_box = gui.add_checkbox(
            "fast rendering",
            initial_value=self.fast_render,
            hint="no shadows or reflections: for a browser without GPU (software WebGL)",
        )
        self.sim_button = gui.add_button("Simulate (MuJoCo)")
        self.play = gui.add_checkbox("play", initial_value=False)
        self.scrub = gui.add_slider("frame", min=0, max=1, step=1, initial_value=0, disabled=True)
        self.export_button = gui.add_button("Export FOLD + PNG")

    def _wire_playback(self) -> None:
        @self.fast_box.on_update
        def _(_: Any) -> None:
            self.fast_render = bool(self.fast_box.value)
            self._apply_lighting()

        @self.sim_button.on_click
        def _(_: Any) -> None:
            threading.Thread(target=self.simulate, daemon=True).start()

        @self.scrub.on_update
        def _(_: Any) -> None:
            if self.state.playback is not None:
                self.show_frame(int(self.scrub.value))

        @self.play.on_update
        def _(_: Any) -> None:
            if self.play.value and not self._playing:
                threading.Thread(target=self._play, daemon=True).start()

        @self.export_button.on_click
        def _(event: Any) -> None:
            self.export(Path("exports"), event.client)

    def _play(self) -> None:
        self._playing = True
        try:
            while self.play.value and self.state.playback is not None:
                k = (self.state.frame + 1) % self._frames()
                self.scrub.value = k
                self.show_frame(k)
                time.sleep(1 / 30)
        finally:
            self._playing = False

    def stop(self) -> None:
        self.play.value = False
        self.server.stop()

    @staticmethod
    def _png(folder: Path, stem: str, client: Any | None) -> Path | None:
        """The client's view as ``folder/stem.png`` (960x720), or None without a client."""
        if client is None:
            return None
        import imageio.v3 as iio

        png = folder / f"{stem}.png"
        iio.imwrite(png, client.get_render(height=720, width=960))
        return png

    # Provided by each viewer.
    def _show_playback(self, pb: Any, k: int) -> None:
        raise NotImplementedError

    def simulate(self) -> Any:
        raise NotImplementedError

    def export(self, folder: Path, client: Any | None = None) -> tuple[Path, Path | None]:
        raise NotImplementedError


class Viewer(_PlaybackControls):
    """The viser scene and panel for the n²-plate mechanism (see the module docstring)."""

    def __init__(
        self,
        n: int,
        pattern: int = 0,
        host: str = "127.0.0.1",
        port: int = 8080,
        fast_render: bool = False,
    ) -> None:
        if n < 2:
            raise OrigamiError("plates must be >= 4 to view a fold (a single plate has no drive)")
        self.viser = self._open_server(host, port, fast_render)
        self._set_mechanism(n, check_pattern(n, pattern), first=True)

    # -- mechanism and scene --------------------------------------------------------------

    def _set_mechanism(self, n: int, pattern: int, first: bool = False) -> None:
        with self.lock:
            self.lat = lattice(n)
            cp = self.lat.crease_pattern
            self.range = folding_range(n, pattern, fold_limit=DEFAULT_FOLD_LIMIT)
            self.flat = cp.vertices[cp.faces]  # (F, 3, 3)
            self.state_pattern = pattern
            self.mv = self.lat.mv_assignment(pattern)
            theta = max(THETA_FLAT - math.radians(10), self.range.end)
            self.state = ViewerState(n, pattern, theta, forward(n, pattern, theta).positions[0])
            self._build_scene()
            if first:
                self._build_gui()
            self.set_theta(theta)

    def _build_scene(self) -> None:
        sc = self.server.scene
        sc.reset()
        cp = self.lat.crease_pattern
        size = float(np.ptp(cp.vertices[:, :2], axis=0).max())
        sc.add_grid("/floor", width=2 * size, height=2 * size, position=(0.0, size / 3, -0.3))
        sc.set_up_direction("+z")
        self._apply_lighting()
        # A camera that frames the whole motion (as the MJCF's overview camera does).
        motion = forward(self.lat.n, self.state_pattern, np.linspace(THETA_FLAT, self.range.end, 9))
        pts = motion.positions[np.isfinite(motion.positions).all(axis=(1, 2))].reshape(-1, 3)
        from origami_sim.model.mjcf import fit_camera

        cam = self.server.initial_camera
        direction = np.array([-0.45, 1.0, -0.75])
        eye = fit_camera(pts, direction, fovy=50.0, aspect=1.4)
        cam.position = tuple(eye)
        cam.look_at = tuple(0.5 * (pts.min(axis=0) + pts.max(axis=0)))
        bev = bevelled_edges(cp)
        held = self.lat.fixed_plate
        self.plates = []
        for f, name in enumerate(cp.face_names):
            tri = self.flat[f]
            c = tri.mean(axis=0)
            (fv, ff), (bv, bf) = plate_halves(tri - c, THICKNESS, BEVEL, bev[f])
            node = sc.add_frame(f"/sheet/{name}", show_axes=False)
            sc.add_mesh_simple(
                f"/sheet/{name}/front", fv, ff, color=HELD if f == held else FRONT, side="double"
            )
            sc.add_mesh_simple(
                f"/sheet/{name}/back", bv, bf, color=HELD if f == held else BACK, side="double"
            )
            self.plates.append(node)
        self._local_centres = self.flat.mean(axis=1)
        # Each crease line rides on the plate left of it, in that plate's frame: moving the
        # drive then only moves the plates (no geometry is sent again).
        for c, (a, b) in enumerate(cp.creases.tolist()):
            f = int(cp.crease_faces[c, 0])
            seg = (cp.vertices[[a, b]] - self._local_centres[f])[None, :, :]
            _crease_line(
                sc, f"/sheet/{cp.face_names[f]}/crease_{cp.crease_names[c]}", seg, self.mv[c]
            )

    def _build_gui(self) -> None:
        gui = self.server.gui
        n, p = self.state.n, self.state.pattern
        self.info = gui.add_markdown("")
        self.pattern_menu = gui.add_dropdown(
            "pattern",
            tuple(str(k) for k in range(min(pattern_count(n), 256))),
            initial_value=str(p),
        )
        self.slider = gui.add_slider(
            "θ [deg]",
            min=round(math.degrees(self.range.end), 2),
            max=60.0,
            step=0.01,
            initial_value=round(math.degrees(self.state.theta), 2),
        )
        with gui.add_folder("free drive: one gap per pivot", expand_by_default=False):
            self.gap_sliders = [
                gui.add_slider(
                    f"gap {k + 1} [deg]",
                    min=0.0,
                    max=60.0,
                    step=0.01,
                    initial_value=round(math.degrees(self.state.theta), 2),
                )
                for k in range(n - 1)
            ]
        self._playback_widgets(gui)
        self.angles = gui.add_markdown("")

        @self.slider.on_update
        def _(_: Any) -> None:
            if not self._syncing:
                self.set_theta(math.radians(float(self.slider.value)))

        for gs in self.gap_sliders:

            @gs.on_update
            def _(_: Any) -> None:
                self.set_gaps(np.radians([float(g.value) for g in self.gap_sliders]))

        @self.pattern_menu.on_update
        def _(_: Any) -> None:
            self._set_mechanism(self.state.n, int(self.pattern_menu.value))
            self.slider.min = round(math.degrees(self.range.end), 2)

        self._wire_playback()

    # -- state updates ----------------------------------------------------------------------

    def set_theta(self, theta: float) -> None:
        """Show the kinematic state at drive θ [rad], clamped to the pattern's range."""
        with self.lock:
            theta = min(max(theta, self.range.end), THETA_FLAT)
            st = forward(self.state.n, self.state.pattern, theta)
            if not st.exists[0]:  # pragma: no cover - the clamp keeps it inside the range
                return
            self.state.theta = theta
            self.state.mode = "kinematics"
            self._show(st.positions[0])
            self._readout(st.fold[0])
            shown = round(math.degrees(theta), 2)
            if hasattr(self, "slider") and abs(float(self.slider.value) - shown) > 0.005:
                self._syncing = True  # the slider's own callback must not move the state
                try:
                    self.slider.value = shown
                finally:
                    self._syncing = False

    def set_gaps(self, gaps: Array) -> bool:
        """Show the free-drive state at pivot gaps (n-1,) [rad]; False (and a note) where the
        pattern's branch has no state there."""
        with self.lock:
            gaps = np.clip(np.asarray(gaps, dtype=float), 0.0, THETA_FLAT)
            st = forward(self.state.n, self.state.pattern, gaps[None, :], "free")
            if not st.exists[0]:
                self.info.content += "  \n*no state of this branch at these gaps (locked)*"
                return False
            self.state.theta = float(gaps.mean())
            self.state.mode = "kinematics"
            self.state.extra["gaps"] = gaps
            self._show(st.positions[0])
            self._readout(st.fold[0])
            return True

    def _show(self, X: Array) -> None:
        """Pose every plate (and so its crease lines) for vertex positions X (V, 3)."""
        cp = self.lat.crease_pattern
        R, t = plate_poses(self.flat, X[cp.faces])
        q = _quat(R)
        # Each plate node sits at its flat centroid c: world = R (x + c) + t = R x + (R c + t).
        pos = np.einsum("fij,fj->fi", R, self._local_centres) + t
        with self.server.atomic():
            for node, qi, pi in zip(self.plates, q, pos, strict=True):
                node.wxyz = tuple(qi)
                node.position = tuple(pi)
        self.state.positions = X.copy()

    def scene_vertices(self) -> Array:
        """(F, 3, 3) every plate's corners as the scene holds them (from the nodes' poses)."""
        q = np.array([n.wxyz for n in self.plates], dtype=float)
        pos = np.array([n.position for n in self.plates], dtype=float)
        R = quat_to_matrix(q)
        local = self.flat - self._local_centres[:, None, :]
        return np.asarray(np.einsum("fij,fvj->fvi", R, local) + pos[:, None, :])

    def _readout(self, fold: Array | None) -> None:
        r = self.range
        head = (
            f"**{self.state.n**2}-plate mechanism, pattern {self.state.pattern}**  \n"
            f"DOF: 1 (symmetric drive, folded), {self.lat.n_rhombi} at flat (singular)  \n"
            f"range: 60° → {math.degrees(r.end):.2f}° ({r.end_reason}: {r.end_detail})  \n"
            f"θ = {math.degrees(self.state.theta):.2f}°"
        )
        if self.state.mode == "playback" and self.state.playback is not None:
            pb = self.state.playback
            k = self.state.frame
            err = "" if pb.error_deg is None else f", error {pb.error_deg[k]:.2e}°"
            head += f"  \nplayback {pb.label}: t = {pb.times[k]:.3f} s{err}"
        self.info.content = head
        if fold is not None:
            names = self.lat.crease_pattern.crease_names
            rows = "\n".join(
                f"| {c} | {math.degrees(float(a)):8.3f} |" for c, a in zip(names, fold, strict=True)
            )
            self.angles.content = "| crease | fold [deg] |\n|---|---|\n" + rows

    # -- playback -----------------------------------------------------------------------------

    def _show_playback(self, pb: Playback, k: int) -> None:
        from origami_sim.kinematics.geometry import fold_angles

        X = pb.positions[k]
        self._show(X)
        self._readout(fold_angles(self.lat.crease_pattern, X))

    def simulate(self) -> Playback:
        """Run MuJoCo on the current pattern (no video) and switch to playing it."""
        from origami_sim.kinematics.mechanism import lattice_mechanism_of
        from origami_sim.model.mjcf import Physical
        from origami_sim.sim.sheet import sample_vertices, simulate_sheet

        # The one pipeline, as `simulate --plates N` runs it (its pivots coupled).
        n = self.state.n
        phys = Physical().resolve(n * n)
        mech = lattice_mechanism_of(n, self.state.pattern, phys.fold_limit)
        r = simulate_sheet(mech, phys=phys)
        err = np.degrees(np.nanmax(np.abs(r.error), axis=1))
        X = np.array([sample_vertices(mech.rigid, r, k) for k in range(len(r.time))])
        pb = Playback(r.time, X, err, "MuJoCo")
        self.load_playback(pb)
        return pb

    @staticmethod
    def run_playback(folder: Path) -> tuple[int, int, Playback]:
        """(n, pattern, playback) of a run folder (its summary.json and fold.fold frames)."""
        try:
            s = json.loads((folder / "summary.json").read_text())
            doc = json.loads((folder / "fold.fold").read_text())
        except (OSError, ValueError) as e:
            raise OrigamiError(
                f"{folder} is not a run folder of origami-sim simulate ({e})"
            ) from None
        side = float(doc.get("origami_sim:side", 0.0)) or _side(doc)
        frames = doc.get("file_frames", [])
        X = np.array([f["vertices_coords"] for f in frames], dtype=float) / side
        times = [frame_time(f, k) for k, f in enumerate(frames)]
        return int(s["n"]), int(s["pattern"]), Playback(np.array(times), X, None, folder.name)

    def export(self, folder: Path, client: Any | None = None) -> tuple[Path, Path | None]:
        """Write the current state as FOLD (and a PNG of the client's view, if one is given)."""
        from origami_sim.outputs.export import fold_document, write_fold

        folder.mkdir(parents=True, exist_ok=True)
        stem = f"{self.state.n**2}-p{self.state.pattern}-{math.degrees(self.state.theta):.2f}"
        doc, _ = fold_document(self.lat.crease_pattern, self.mv, [self.state.positions], title=stem)
        fold_path = folder / f"{stem}.fold"
        write_fold(fold_path, doc)
        return fold_path, self._png(folder, stem, client)


def _side(doc: dict[str, Any]) -> float:
    """The plate side [m] of a FOLD file we wrote: its first crease pattern edge's length."""
    P = np.array(doc["vertices_coords"], dtype=float)
    lengths = [float(np.linalg.norm(P[a] - P[b])) for a, b in doc["edges_vertices"]]
    return min(lengths) if lengths else 1.0


@dataclass(frozen=True, eq=False)
class SheetPlayback:
    """A crease-pattern run to play: per frame the time [s], plate poses R (k, P, 3, 3) and
    t (k, P, 3) [file units], fold angles (k, C) and their error (k, C) [rad] (what the
    viewer reads of a simulation result)."""

    time: Array
    poses_R: Array
    poses_t: Array
    fold: Array
    error: Array

    def __len__(self) -> int:
        return len(self.time)


def _fit_plates(rs: Any, X: Array) -> tuple[Array, Array]:
    """Each rigid plate's pose (R (P, 3, 3), t (P, 3)) that best maps its flat vertices onto
    their positions X (V, 3) (Kabsch: the rotation from the SVD of the cross-covariance)."""
    P = rs.n_plates
    R, t = np.zeros((P, 3, 3)), np.zeros((P, 3))
    for p in range(P):
        vs = rs.plate_vertices(p)
        A, B = rs.vertices3[vs], X[vs]
        ca, cb = A.mean(axis=0), B.mean(axis=0)
        U, _, Vt = np.linalg.svd((A - ca).T @ (B - cb))
        d = np.sign(np.linalg.det(Vt.T @ U.T))
        R[p] = Vt.T @ np.diag([1.0, 1.0, d]) @ U.T
        t[p] = cb - R[p] @ ca
    return R, t


@dataclass
class SheetState:
    """What the crease-pattern viewer shows now (tests read it)."""

    fold: float  # fold parameter
    angles: Array  # (C,) fold angles [rad]
    R: Array  # (P, 3, 3) plate rotations
    t: Array  # (P, 3) plate translations [plate sides]
    mode: str = "kinematics"  # or "playback"
    frame: int = 0
    playback: Any = None


class SheetViewer(_PlaybackControls):
    """The viewer for any crease pattern: one slider on the drive's fold parameter (the path
    follower's state, clamped to the motion's range), the DOF, rigid foldability, range and
    every crease's fold angle in the panel, "Simulate" (MuJoCo, played back with the error
    against the path follower) and "Export"."""

    def __init__(
        self,
        sheet: Any,
        drive_creases: dict[str, float] | None = None,
        host: str = "127.0.0.1",
        port: int = 8080,
        fast_render: bool = False,
    ) -> None:
        from origami_sim.kinematics.mechanism import mechanism_of

        self.sheet = sheet
        self.mech = mechanism_of(sheet, DEFAULT_FOLD_LIMIT, drive_creases)
        rs = self.mech.rigid
        X = rs.vertices3
        lengths = np.linalg.norm(X[rs.crease_ends[:, 1]] - X[rs.crease_ends[:, 0]], axis=1)
        self.unit = float(np.median(lengths))  # file units per plate side
        self._open_server(host, port, fast_render)
        t0 = 0.5 * self.mech.path.end_t
        self.state = SheetState(t0, np.zeros(rs.n_creases), np.zeros((0, 3, 3)), np.zeros((0, 3)))
        self._build_scene()
        self._build_gui()
        self.set_fold(t0)

    def _build_scene(self) -> None:
        from origami_sim.kinematics import rigid
        from origami_sim.kinematics.solids import convex_pieces, polygon_halves

        sc = self.server.scene
        sc.reset()
        sc.set_up_direction("+z")
        self._apply_lighting()
        rs = self.mech.rigid
        X = rs.vertices3 / self.unit
        size = float(np.ptp(X[:, :2], axis=0).max())
        path = self.mech.path
        pts = np.vstack(
            [rigid.positions(rs, path.fold[k]) / self.unit for k in range(0, len(path.t), 4)] + [X]
        )
        lo = pts.min(axis=0)
        sc.add_grid(
            "/floor",
            width=2 * size,
            height=2 * size,
            position=(
                float(0.5 * (pts[:, 0].min() + pts[:, 0].max())),
                float(0.5 * (pts[:, 1].min() + pts[:, 1].max())),
                float(lo[2]) - 0.15 * size,
            ),
        )
        from origami_sim.model.mjcf import fit_camera

        cam = self.server.initial_camera
        eye = fit_camera(pts, np.array([-0.45, 1.0, -0.75]), fovy=50.0, aspect=1.4)
        cam.position = tuple(eye)
        cam.look_at = tuple(0.5 * (pts.min(axis=0) + pts.max(axis=0)))
        creases = {frozenset(rs.crease_ends[c].tolist()) for c in range(rs.n_creases)}
        self.plates = []
        for p in range(rs.n_plates):
            node = sc.add_frame(f"/sheet/p{p}", show_axes=False)
            colour_f = HELD if p == rs.root else FRONT
            colour_b = HELD if p == rs.root else BACK
            k = 0
            for f in rs.plate_faces[p]:
                cyc = list(self.sheet.faces[f])
                for piece in convex_pieces(X[cyc, :2]):
                    vs = [cyc[i] for i in piece]
                    bev = np.array(
                        [
                            frozenset((vs[i], vs[(i + 1) % len(vs)])) in creases
                            for i in range(len(vs))
                        ]
                    )
                    (fv, ff), (bv, bf) = polygon_halves(X[vs], THICKNESS, BEVEL, bev)
                    sc.add_mesh_simple(
                        f"/sheet/p{p}/front{k}", fv, ff, color=colour_f, side="double"
                    )
                    sc.add_mesh_simple(
                        f"/sheet/p{p}/back{k}", bv, bf, color=colour_b, side="double"
                    )
                    k += 1
            self.plates.append(node)
        # Crease lines ride on their left plate (in its flat frame: node pose = plate pose).
        sign = np.sign(self.mech.path.fold[-1])
        for c in range(rs.n_creases):
            p = int(rs.crease_plates[c, 0])
            seg = X[rs.crease_ends[c]][None, :, :]
            _crease_line(sc, f"/sheet/p{p}/crease_{rs.names[c]}", seg, sign[c])

    def _build_gui(self) -> None:
        gui = self.server.gui
        self.info = gui.add_markdown("")
        self.slider = gui.add_slider(
            "fold",
            min=0.0,
            max=round(self.mech.path.end_t, 4),
            step=0.0001,
            initial_value=round(self.state.fold, 4),
        )
        self._playback_widgets(gui)
        self.angles = gui.add_markdown("")

        @self.slider.on_update
        def _(_: Any) -> None:
            if not self._syncing:
                self.set_fold(float(self.slider.value))

        self._wire_playback()

    def set_fold(self, t: float) -> None:
        """Show the branch state at fold parameter t, clamped to [0, the motion's end]."""
        from origami_sim.kinematics import rigid

        with self.lock:
            t = min(max(float(t), 0.0), self.mech.path.end_t)
            rho = self.mech.at(t)
            R, tr = rigid.plate_poses(self.mech.rigid, rho)
            self.state.fold, self.state.mode = t, "kinematics"
            self._show(R, tr / self.unit, rho)
            shown = round(t, 4)
            if abs(float(self.slider.value) - shown) > 5e-5:
                self._syncing = True
                try:
                    self.slider.value = shown
                finally:
                    self._syncing = False

    def _show(self, R: Array, t: Array, rho: Array) -> None:
        q = _quat(R)
        with self.server.atomic():
            for node, qi, pi in zip(self.plates, q, t, strict=True):
                node.wxyz = tuple(qi)
                node.position = tuple(pi)
        self.state.R, self.state.t, self.state.angles = R.copy(), t.copy(), rho.copy()
        self._readout()

    def scene_vertices(self) -> Array:
        """(V, 3) every vertex as the scene holds it (each from its first plate's node)."""
        from origami_sim.kinematics.rigid import vertex_copies

        rs = self.mech.rigid
        q = np.array([n.wxyz for n in self.plates], dtype=float)
        pos = np.array([n.position for n in self.plates], dtype=float)
        R = quat_to_matrix(q)
        pl, vs = vertex_copies(rs)
        Xc = np.einsum("kij,kj->ki", R[pl], rs.vertices3[vs] / self.unit) + pos[pl]
        out = np.zeros_like(rs.vertices3)
        first = np.unique(vs, return_index=True)[1]
        out[vs[first]] = Xc[first]
        return out

    def _readout(self) -> None:
        m, d = self.mech, self.mech.dof()
        p = m.path
        head = (
            f"**{self.sheet.title or 'crease pattern'}**  \n"
            f"{m.rigid.n_plates} plates, {m.rigid.n_creases} creases; DOF {d['folded']} folded, "
            f"{d['flat']} at flat  \nrigidly foldable with its M/V assignment  \n"
            f"drive ({m.drive.source}): {', '.join(m.driving_names)}  \n"
            f"range: fold 0 → {p.end_t:.4f} ({p.end_reason}: {p.end_detail})  \n"
            f"fold = {self.state.fold:.4f}"
        )
        pb = self.state.playback
        if self.state.mode == "playback" and pb is not None:
            k = self.state.frame
            err = np.abs(pb.error[k])
            worst = math.degrees(float(err[np.isfinite(err)].max(initial=0.0)))
            head += f"  \nplayback MuJoCo: t = {pb.time[k]:.3f} s, error {worst:.2e}°"
        self.info.content = head
        rows = "\n".join(
            f"| {c} | {math.degrees(float(a)):8.3f} |"
            for c, a in list(zip(m.names, self.state.angles, strict=True))[:60]
        )
        more = f"\n\n({m.rigid.n_creases - 60} more)" if m.rigid.n_creases > 60 else ""
        self.angles.content = "| crease | fold [deg] |\n|---|---|\n" + rows + more

    def simulate(self) -> Any:
        """Run MuJoCo on the pattern and switch to playing the measured fold."""
        from origami_sim.sim.sheet import simulate_sheet

        res = simulate_sheet(self.mech)
        self.load_playback(
            SheetPlayback(res.time, res.poses_R, res.poses_t, res.fold, np.asarray(res.error))
        )
        return res

    @staticmethod
    def run_playback(folder: Path, mech: Any) -> SheetPlayback:
        """A crease-pattern run folder of ``simulate --fold`` (its fold.fold frames: vertex
        positions and the simulated fold angles) as a playback of ``mech``'s plates: each
        plate's pose fitted to its vertices (Kabsch), the error against the path follower at
        the frame's driving creases."""
        from origami_sim.angles import angle_dist

        try:
            doc = json.loads((folder / "fold.fold").read_text())
        except (OSError, ValueError) as e:
            raise OrigamiError(
                f"{folder} is not a run folder of origami-sim simulate ({e})"
            ) from None
        rs = mech.rigid
        frames = doc.get("file_frames", [])
        if not frames:
            raise OrigamiError(f"{folder}/fold.fold has no folded frames to play")
        Rs, ts, folds, errs, times = [], [], [], [], []
        for k, f in enumerate(frames):
            X = np.array(f["vertices_coords"], dtype=float)
            R, t = _fit_plates(rs, X)
            fold = np.radians(np.array(f["edges_foldAngle"], dtype=float)[rs.crease_edge])
            ref = mech.reference(mech.drive.read(rs, fold))
            err = angle_dist(fold, ref) if ref is not None else np.full(len(fold), np.nan)
            Rs.append(R)
            ts.append(t)
            folds.append(fold)
            errs.append(err)
            times.append(frame_time(f, k))
        return SheetPlayback(np.array(times), np.array(Rs), np.array(ts), np.array(folds),
                             np.array(errs))  # fmt: skip

    def _show_playback(self, pb: SheetPlayback, k: int) -> None:
        self._show(pb.poses_R[k], pb.poses_t[k] / self.unit, pb.fold[k])

    def export(self, folder: Path, client: Any | None = None) -> tuple[Path, Path | None]:
        """The current state as FOLD (the pattern plus one folded frame) and a PNG of the
        client's view, if one is given."""
        from origami_sim.outputs.export import sheet_fold_document, write_fold

        folder.mkdir(parents=True, exist_ok=True)
        stem = (
            f"{(self.sheet.title or 'sheet').split(',')[0].replace(' ', '_')}-{self.state.fold:.4f}"
        )
        X = self.scene_vertices() * self.unit
        ref = (
            self.mech.reference(self.mech.drive.read(self.mech.rigid, self.state.angles))
            if self.state.mode == "playback"
            else self.state.angles
        )
        ref_arr = np.full(self.mech.rigid.n_creases, np.nan) if ref is None else ref
        doc, _ = sheet_fold_document(
            self.sheet, self.mech.rigid.crease_edge, [X], [self.state.angles], [ref_arr], [0.0]
        )
        path = folder / f"{stem}.fold"
        write_fold(path, doc)
        return path, self._png(folder, stem, client)
