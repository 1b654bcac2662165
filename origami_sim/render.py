"""Offscreen rendering of MuJoCo frames and video/GIF encoding (imageio).

Headless by default: :func:`choose_gl_backend` picks ``MUJOCO_GL`` before mujoco is imported
(EGL when libEGL loads, else OSMesa when libOSMesa loads); with neither, rendering fails with
a reason and the run goes on without video.
"""

from __future__ import annotations

import ctypes.util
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
    """Set MUJOCO_GL if unset (egl, else osmesa); return the backend, or None if there is none.

    Must run before ``import mujoco``.
    """
    chosen = os.environ.get("MUJOCO_GL")
    if chosen:
        return chosen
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
        from origami_sim.names import CAMERAS

        if self.camera not in CAMERAS:
            raise OrigamiError(f"--camera must be one of {', '.join(CAMERAS)}, got {self.camera!r}")
        if self.width > 1280 or self.height > 960:
            raise OrigamiError(
                f"frame size must be at most 1280x960 (the models' offscreen buffer), got "
                f"{self.width}x{self.height}"
            )


@dataclass
class FrameRecorder:
    """Renders a frame every 1/fps of simulated time (plug into ``simulate(on_sample=...)``).

    ``error`` says why there is no video when rendering could not start.
    """

    settings: VideoSettings
    frames: list[Frame] = field(default_factory=list)
    render_s: float = 0.0
    error: str | None = None
    _renderer: Any = None
    _next: float = 0.0

    def __call__(self, model: Any, data: Any) -> None:
        import time

        if self.error is not None or data.time + 1e-12 < self._next:
            return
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
        self._renderer.update_scene(data, camera=self.settings.camera)
        self.frames.append(self._renderer.render().copy())
        self._next += 1.0 / self.settings.fps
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
