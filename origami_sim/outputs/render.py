"""Offscreen rendering of MuJoCo frames and video/GIF encoding (imageio).

Headless by default: :func:`choose_gl_backend` picks ``MUJOCO_GL`` before mujoco is imported
(EGL when libEGL loads, else OSMesa when libOSMesa loads); with neither, rendering fails with
a reason and the run goes on without video. The envs call it on import too, so
``env.render()`` works on a machine without a display.

Frames show the sheet's two sides in two colours (the model's materials), mountain and valley
creases as lines (M red, V blue: :class:`CreaseLines`), and the drive angle and time written
in a corner.
"""

from __future__ import annotations

import ctypes.util
import functools
import math
import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from origami_sim.errors import OrigamiError

Frame = NDArray[np.uint8]


def choose_gl_backend() -> str | None:
    """Set MUJOCO_GL if unset and there is no display (egl, else osmesa); return the backend
    (None: none found, or a display's default GLFW).

    Must run before ``import mujoco`` (which reads MUJOCO_GL once): ``import origami_sim``
    runs it first thing.
    """
    chosen = os.environ.get("MUJOCO_GL")
    if chosen:
        return chosen
    if os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"):
        return None  # a desktop: MuJoCo's default (GLFW) works
    for backend, lib in (("egl", "EGL"), ("osmesa", "OSMesa")):
        if ctypes.util.find_library(lib):
            os.environ["MUJOCO_GL"] = backend
            return backend
    return None


@dataclass
class VideoSettings:
    """Frame size [px], frame rate [1/s] and camera name."""

    width: int = 640
    height: int = 480
    fps: int = 30
    camera: str = "overview"

    def __post_init__(self) -> None:
        for what in ("width", "height", "fps"):
            v = getattr(self, what)
            if isinstance(v, bool) or not isinstance(v, int) or v <= 0:
                raise OrigamiError(f"--{what} must be a positive integer, got {v!r}")
        # H.264 (yuv420p) needs even frame sizes; below 16 px nothing can be seen.
        for what, lim in (("width", 1280), ("height", 960)):
            v = getattr(self, what)
            if v % 2 or not 16 <= v <= lim:
                raise OrigamiError(
                    f"--{what} must be an even number of pixels in 16..{lim}, got {v}"
                )
        from origami_sim.patterns.names import CAMERAS

        if self.camera not in CAMERAS:
            raise OrigamiError(f"--camera must be one of {', '.join(CAMERAS)}, got {self.camera!r}")
        if self.width > 1280 or self.height > 960:
            raise OrigamiError(
                f"frame size must be at most 1280x960 (the models' offscreen buffer), got "
                f"{self.width}x{self.height}"
            )


@dataclass(frozen=True, eq=False)
class CreaseLines:
    """Every crease as a line segment in the rendered scene, coloured by its assignment.

    Each crease is drawn on both faces of the sheet (its ends lifted by ``lift`` along the
    left plate's normal, to each side), so it shows from the front and from the back.

    Attributes:
        bodies: (C,) name of the body (the plate left of the crease) each segment rides on.
        local: (C, 2, 3) the crease's ends in that body's frame [m].
        rgba: (C, 4) colour per crease (mountain red, valley blue).
        lift: offset off the mid-plane [m] (half the plate thickness and a little).
    """

    bodies: tuple[str, ...]
    local: NDArray[np.float64]
    rgba: NDArray[np.float32]
    lift: float = 0.0

    @staticmethod
    def of_sheet(desc: Any, side: float, thickness: float = 0.0) -> CreaseLines:
        """From a model's description (a ``SheetDescription``: its plates, flat, in plate
        sides, and the branch's signs at its end), the plate side and thickness [m].

        Body frames sit at the plate centroids, parallel to the world in the flat sheet
        (origami_sim.model.mjcf), so a crease's ends in its left plate's frame are fixed.
        """
        from origami_sim.model.mjcf import MOUNTAIN_RGBA, VALLEY_RGBA, plate_name
        from origami_sim.patterns import names

        mech = desc.mechanism
        rs = mech.rigid
        X = desc.vertices * side
        centres = np.array([X[rs.plate_vertices(p)].mean(axis=0) for p in range(rs.n_plates)])
        left = rs.crease_plates[:, 0]
        local = X[rs.crease_ends] - centres[left][:, None, :]
        sign = np.sign(mech.path.fold[-1])
        rgba = np.array([MOUNTAIN_RGBA if m < 0 else VALLEY_RGBA for m in sign], dtype=np.float32)
        bodies = tuple(names.body(plate_name(int(p))) for p in left)
        return CreaseLines(bodies, local, rgba.reshape(-1, 4), 0.6 * thickness)

    def add_to(self, model: Any, data: Any, scene: Any, width: float = 3.0) -> None:
        """Append the segments at the current poses to ``scene`` (an MjvScene), as lines
        ``width`` px wide, as far as the scene has room."""
        import mujoco

        ids = [model.body(b).id for b in self.bodies]
        R = data.xmat[ids].reshape(-1, 3, 3)
        ends = data.xpos[ids][:, None, :] + np.einsum("cij,ckj->cki", R, self.local)
        normal = R[:, :, 2]  # body z: the plate normal
        for sign in (1.0, -1.0):
            lifted = ends + sign * self.lift * normal[:, None, :]
            for (a, b), rgba in zip(lifted, self.rgba, strict=True):
                if scene.ngeom >= scene.maxgeom:
                    return
                g = scene.geoms[scene.ngeom]
                mujoco.mjv_initGeom(
                    g, mujoco.mjtGeom.mjGEOM_LINE, np.zeros(3), np.zeros(3), np.zeros(9), rgba
                )
                mujoco.mjv_connector(g, mujoco.mjtGeom.mjGEOM_LINE, width, a, b)
                scene.ngeom += 1


def drive_angle(model: Any, data: Any) -> float:
    """Mean joint coordinate of the actuated joints: the drive angle θ [rad]."""
    if model.nu == 0:
        return float("nan")
    qadr = model.jnt_qposadr[model.actuator_trnid[:, 0]]
    return float(np.mean(data.qpos[qadr]))


@functools.cache
def _font(size: int) -> Any:
    """DejaVu Sans (shipped with matplotlib; it has θ and °), else PIL's default font."""
    from PIL import ImageFont

    try:
        from matplotlib import font_manager

        return ImageFont.truetype(font_manager.findfont("DejaVu Sans"), size)
    except (ImportError, OSError, ValueError):
        return ImageFont.load_default(size=size)


def caption(frame: Frame, text: str) -> Frame:
    """``frame`` with ``text`` written in its top-left corner on a translucent band."""
    from PIL import Image, ImageDraw

    img = Image.fromarray(frame)
    size = max(10, round(img.height / 26))
    font = _font(size)
    draw = ImageDraw.Draw(img, "RGBA")
    x0, y0, x1, y1 = draw.textbbox((8, 6), text, font=font)
    draw.rectangle((x0 - 5, y0 - 4, x1 + 5, y1 + 4), fill=(255, 255, 255, 170))
    draw.text((8, 6), text, fill=(20, 20, 20, 255), font=font)
    return np.asarray(img)


@dataclass
class FrameRecorder:
    """Renders a frame every 1/fps of simulated time (plug into ``simulate(on_sample=...)``).

    ``creases`` draws the crease lines; every frame carries the drive angle and time.
    ``error`` says why there is no video when rendering could not start. With
    ``max_frames`` the run keeps only its states (qpos, every 1/fps) and
    :meth:`render_states` renders at most that many of them, evenly spaced, after it: a
    time-lapse where the run is long (a compliant sheet's slow modes can take minutes of
    simulated time), at a bounded cost.
    """

    settings: VideoSettings
    creases: CreaseLines | None = None
    #: The caption's drive reading (default: θ, the mean actuated joint angle).
    label: Any = None
    frames: list[Frame] = field(default_factory=list)
    render_s: float = 0.0
    error: str | None = None
    max_frames: int | None = None
    #: Called with the (time, qpos) states to render before the first is (max_frames): a
    #: label's scale over the whole run, say.
    before_render: Any = None
    _renderer: Any = None
    _next: float = 0.0
    _states: list[tuple[float, Any]] = field(default_factory=list)

    def __call__(self, model: Any, data: Any) -> None:
        if self.error is not None or data.time + 1e-12 < self._next:
            return
        self._next += 1.0 / self.settings.fps
        if self.max_frames is not None:
            self._states.append((float(data.time), data.qpos.copy()))
            return
        self._render(model, data)

    def render_states(self, model: Any) -> None:
        """Render the kept states (``max_frames``): at most max_frames, evenly spaced."""
        import mujoco

        if not self._states or self.max_frames is None:
            return
        n = len(self._states)
        pick = np.unique(np.round(np.linspace(0, n - 1, min(n, self.max_frames))).astype(int))
        if self.before_render is not None:
            self.before_render([self._states[k] for k in pick.tolist()])
        data = mujoco.MjData(model)
        for k in pick.tolist():
            data.time, data.qpos[:] = self._states[k]
            mujoco.mj_forward(model, data)
            self._render(model, data)
            if self.error is not None:
                break
        self._states.clear()

    def _render(self, model: Any, data: Any) -> None:
        import time

        t0 = time.perf_counter()
        if self._renderer is None:
            try:
                import mujoco

                self._renderer = mujoco.Renderer(model, self.settings.height, self.settings.width)
                model.camera(self.settings.camera)  # raises KeyError for an unknown camera
            except KeyError:
                self.error = f"no camera named {self.settings.camera!r}"
                return
            except Exception as e:  # no GL context: run on without video
                self.error = f"offscreen rendering unavailable ({type(e).__name__}: {e})"
                return
        # The caption first: a label may colour the model (geom_rgba, texture coordinates),
        # which update_scene then copies into this frame, not the next.
        if self.label is not None:
            text = f"{self.label(model, data)}   t = {data.time:5.2f} s"
        else:
            theta = math.degrees(drive_angle(model, data))
            text = f"θ = {theta:6.2f}°   t = {data.time:5.2f} s"
        self._renderer.update_scene(data, camera=self.settings.camera)
        if self.creases is not None:
            self.creases.add_to(model, data, self._renderer.scene)
        self.frames.append(caption(self._renderer.render(), text))
        self.render_s += time.perf_counter() - t0

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


def write_mp4(path: Path, frames: Sequence[Frame], fps: int) -> None:
    """H.264 MP4 through imageio-ffmpeg (its writer closed before returning)."""
    import imageio_ffmpeg

    h, w = frames[0].shape[:2]
    writer = imageio_ffmpeg.write_frames(
        str(path), (w, h), fps=fps, codec="libx264", macro_block_size=1
    )
    writer.send(None)  # start the encoder
    try:
        for f in frames:
            writer.send(np.ascontiguousarray(f))
    finally:
        writer.close()


def write_gif(path: Path, frames: Sequence[Frame], fps: int, max_width: int = 256) -> None:
    """A small looping GIF: downscaled to ``max_width`` and at most ~10 frames per second."""
    import imageio.v3 as iio
    from PIL import Image

    step = max(1, round(fps / 10))
    small = []
    for f in frames[::step]:
        img = Image.fromarray(f)
        if img.width > max_width:
            img = img.resize(
                (max_width, round(img.height * max_width / img.width)), Image.Resampling.LANCZOS
            )
        small.append(np.asarray(img))
    iio.imwrite(path, np.stack(small), duration=1000 * step / fps, loop=0)
