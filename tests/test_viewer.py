"""The live viewer, in a real headless browser (Debian's chromium through playwright): the page
connects and draws the sheet; the page's own θ control moves the server's state and the
scene's plates to the kinematics at the new drive (to 1e-9); a run folder plays."""

import contextlib
import importlib.util
import math
import shutil
import socket
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from conftest import QUICK_LATTICE, fold_library_frames

from origami_sim.kinematics.lattice.forward import forward

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
MISSING = [m for m in ("viser", "playwright") if importlib.util.find_spec(m) is None]
pytestmark = pytest.mark.skipif(
    bool(MISSING) or CHROMIUM is None,
    reason=f"no browser test: missing {', '.join(MISSING) or 'chromium'} "
    "(.ci/run installs viser, playwright and Debian's chromium)",
)


@contextlib.contextmanager
def _connected_page(url: str) -> Iterator[object]:
    """A headless Chromium page on ``url``, once viser says Connected (closed after)."""
    from playwright.sync_api import sync_playwright

    from origami_sim.app.viewer import HEADLESS_CHROMIUM_ARGS

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=list(HEADLESS_CHROMIUM_ARGS))
        # The machine's default locale makes viser's client throw "Invalid language tag".
        ctx = browser.new_context(locale="en-US", viewport={"width": 1100, "height": 750})
        pg = ctx.new_page()
        pg.goto(url)
        pg.get_by_text("Connected").wait_for(timeout=30000)
        try:
            yield pg
        finally:
            browser.close()


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture
def viewer() -> Iterator[object]:
    from origami_sim.app.viewer import Viewer

    v = Viewer(3, 0, port=_free_port())
    yield v
    v.stop()


@pytest.fixture
def page(viewer: object) -> Iterator[object]:
    with _connected_page(viewer.url) as pg:  # type: ignore[attr-defined]
        pg.get_by_text("9-plate mechanism, pattern 0").wait_for(timeout=30000)  # type: ignore[attr-defined]
        yield pg


def _wait(pred, timeout: float = 20.0) -> bool:  # type: ignore[no-untyped-def]
    end = time.time() + timeout
    while time.time() < end:
        if pred():
            return True
        time.sleep(0.05)
    return False


def _shot_until(pg, pred, timeout: float = 30.0) -> bytes:  # type: ignore[no-untyped-def]
    """A screenshot of the page once ``pred(png)`` holds, or the last one after ``timeout``
    [s]: software WebGL draws late when the machine is busy (a fixed 1.5 s wait saw a
    quarter of the sheet with the suite's other worker running)."""
    end = time.time() + timeout
    while True:
        shot = pg.screenshot()
        if pred(shot) or time.time() > end:
            return bytes(shot)
        pg.wait_for_timeout(250)


def _sheet_pixels(png: bytes) -> int:
    import io

    import imageio.v3 as iio

    from origami_sim.app.viewer import FRONT

    img = iio.imread(io.BytesIO(png)).astype(float)[..., :3]
    # Lit plates: hue of the front colour (orange), far from the white/grey background.
    r, g, b = img[..., 0], img[..., 1], img[..., 2]
    orange = (r > 120) & (r > g + 25) & (g > b + 15)
    assert FRONT[0] > FRONT[1] > FRONT[2]
    return int(orange.sum())


def test_page_draws_the_sheet_and_the_slider_drives_it(viewer: object, page: object) -> None:
    v, pg = viewer, page
    before = _shot_until(pg, lambda png: _sheet_pixels(png) > 3000)
    assert _sheet_pixels(before) > 3000
    # The θ control's number box shows the current drive; type a new one as a user would.
    box = pg.locator("input[type=text]").first  # type: ignore[attr-defined]
    assert float(box.input_value()) == pytest.approx(math.degrees(v.state.theta), abs=0.01)  # type: ignore[attr-defined]
    box.fill("40")
    box.press("Enter")
    assert _wait(lambda: abs(math.degrees(v.state.theta) - 40.0) < 1e-9)  # type: ignore[attr-defined]
    cp = v.lat.crease_pattern  # type: ignore[attr-defined]
    X = forward(3, 0, math.radians(40.0)).positions[0]
    assert np.abs(v.scene_vertices() - X[cp.faces]).max() < 1e-9  # type: ignore[attr-defined]
    assert np.abs(v.state.positions - X).max() < 1e-12  # type: ignore[attr-defined]
    pg.get_by_text("θ = 40.00°").wait_for(timeout=10000)  # type: ignore[attr-defined]
    after = _shot_until(pg, lambda png: png != before and _sheet_pixels(png) > 3000)
    assert _sheet_pixels(after) > 3000 and after != before
    # Clamped to the pattern's range: below its end the sheet stops at the end.
    box.fill("10")
    box.press("Enter")
    assert _wait(lambda: abs(v.state.theta - v.range.end) < 1e-9)  # type: ignore[attr-defined]


def test_a_run_folder_plays(tmp_path: Path) -> None:
    from origami_sim.app.cli import main
    from origami_sim.app.viewer import Viewer

    run = tmp_path / "run"
    assert main([*QUICK_LATTICE, "--out", str(run)]) == 0
    n, pattern, pb = Viewer.run_playback(run)
    assert (n, pattern) == (2, 0) and len(pb.times) > 5
    v = Viewer(n, pattern, port=_free_port())
    try:
        v.load_playback(pb)
        assert v.state.mode == "playback"
        cp = v.lat.crease_pattern
        last = len(pb.times) - 1
        v.show_frame(last)
        # The scene shows the frame's vertices (FOLD coordinates rounded to 1e-9 m).
        assert np.abs(v.scene_vertices() - pb.positions[last][cp.faces]).max() < 1e-6
        v.play.value = True  # type: ignore[misc]
        start = v.state.frame
        assert _wait(lambda: v.state.frame != start, 10.0)
        v.play.value = False  # type: ignore[misc]
    finally:
        v.stop()


def test_simulate_plays_the_one_pipelines_run() -> None:
    """Simulate in the lattice's viewer runs what `simulate --plates N` runs (the lattice's
    sheet through the generic simulation) and plays its measured vertices: the scene shows
    the last frame, and the frames' fold angles are the run's, within the cross-check."""
    from origami_sim.app.viewer import Viewer
    from origami_sim.kinematics.geometry import fold_angles

    v = Viewer(2, 0, port=_free_port())
    try:
        pb = v.simulate()
        assert v.state.mode == "playback" and pb.error_deg is not None
        assert float(np.max(pb.error_deg)) < 0.1 and len(pb.times) > 5
        cp = v.lat.crease_pattern
        last = len(pb.times) - 1
        v.show_frame(last)
        assert np.abs(v.scene_vertices() - pb.positions[last][cp.faces]).max() < 1e-9
        # The frame's own fold angles: the lattice's crease order, folded well away from flat.
        assert np.abs(fold_angles(cp, pb.positions[last])).max() > math.radians(60)
    finally:
        v.stop()


def test_export_writes_a_fold_file(viewer: object, tmp_path: Path) -> None:
    import json

    fold, png = viewer.export(tmp_path)  # type: ignore[attr-defined]
    doc = json.loads(fold.read_text())
    assert png is None and len(doc["file_frames"]) == 1
    assert len(doc["file_frames"][0]["edges_foldAngle"]) == len(doc["edges_vertices"])


def test_free_drive_gaps(viewer: object) -> None:
    gaps = np.radians([45.0, 52.0])
    assert viewer.set_gaps(gaps)  # type: ignore[attr-defined]
    X = forward(3, 0, gaps[None, :], "free").positions[0]
    cp = viewer.lat.crease_pattern  # type: ignore[attr-defined]
    assert np.abs(viewer.scene_vertices() - X[cp.faces]).max() < 1e-9  # type: ignore[attr-defined]
    from origami_sim.app.viewer import Viewer

    six = Viewer(6, 0, port=_free_port())
    try:  # n = 6, pattern 0 locks at 44.21°: no state at 30°, and the scene stays as it was
        shown = six.scene_vertices().copy()
        assert not six.set_gaps(np.radians([30.0] * 5))
        assert np.array_equal(six.scene_vertices(), shown)
    finally:
        six.stop()


def test_a_crease_pattern_folds_in_the_browser(tmp_path: Path) -> None:
    """origami-sim view --fold: the page draws a Miura-ori, its fold slider moves the server's
    state and the scene's plates to the path follower's state (to 1e-9), clamped to the
    motion's range; Simulate plays MuJoCo's fold; Export writes a FOLD file we read back."""

    from origami_sim.app.viewer import SheetViewer
    from origami_sim.kinematics import rigid
    from origami_sim.patterns.generators import miura
    from origami_sim.patterns.sheet import read_fold

    v = SheetViewer(miura(3, 3), port=_free_port())
    try:
        with _connected_page(v.url) as pg:
            pg.get_by_text("rigidly foldable with its M/V assignment").wait_for(timeout=30000)
            before = _shot_until(pg, lambda png: _sheet_pixels(png) > 3000)
            box = pg.locator("input[type=text]").first
            assert float(box.input_value()) == pytest.approx(v.state.fold, abs=1e-4)
            box.fill("0.3")
            box.press("Enter")
            assert _wait(lambda: abs(v.state.fold - 0.3) < 1e-12)
            X = rigid.positions(v.mech.rigid, v.mech.at(0.3)) / v.unit
            assert np.abs(v.scene_vertices() - X).max() < 1e-9
            pg.get_by_text("fold = 0.3000").wait_for(timeout=10000)
            after = _shot_until(pg, lambda png: png != before)
            assert after != before
            box.fill("5")
            box.press("Enter")
            assert _wait(lambda: abs(v.state.fold - v.mech.path.end_t) < 1e-12)
        res = v.simulate()
        assert v.state.mode == "playback" and res.max_fold_angle_error < math.radians(0.1)
        v.show_frame(len(res.time) - 1)
        fold_path, _ = v.export(tmp_path)
        back = read_fold(fold_path)
        assert back.assignment == v.sheet.assignment
    finally:
        v.stop()


def test_fast_rendering_checkbox(viewer: object, page: object) -> None:
    """The page's "fast rendering" checkbox switches shadows and reflections off on the
    server (what the slider latency benchmark measures), and the sheet is still drawn."""
    v, pg = viewer, page
    assert v.fast_render is False  # type: ignore[attr-defined]
    pg.get_by_text("fast rendering").click()  # type: ignore[attr-defined]
    assert _wait(lambda: v.fast_render is True)  # type: ignore[attr-defined]
    assert _sheet_pixels(_shot_until(pg, lambda png: _sheet_pixels(png) > 3000)) > 3000
    pg.get_by_text("fast rendering").click()  # type: ignore[attr-defined]
    assert _wait(lambda: v.fast_render is False)  # type: ignore[attr-defined]


def test_a_crease_pattern_run_folder_plays(tmp_path: Path) -> None:
    """origami-sim view RUN on a Miura-ori run: the pattern read back from the run's fold.fold,
    each frame's plates fitted to its vertices, the error against the path follower."""
    import json

    from origami_sim.app.cli import _sheet_run, main
    from origami_sim.app.viewer import SheetViewer
    from origami_sim.patterns.read import read_pattern

    run = tmp_path / "run"
    assert main(["simulate", "--miura", "3x2", "--no-video", "--quiet", "--out", str(run)]) == 0
    assert _sheet_run(run)
    v = SheetViewer(read_pattern(run / "fold.fold"), port=_free_port())
    try:
        pb = SheetViewer.run_playback(run, v.mech)
        doc = json.loads((run / "fold.fold").read_text())
        assert len(pb.time) == len(doc["file_frames"]) > 5
        assert np.nanmax(pb.error) < np.radians(0.01)  # as the run's own cross-check
        v.load_playback(pb)
        last = len(pb.time) - 1
        v.show_frame(last)
        X = np.array(doc["file_frames"][last]["vertices_coords"]) / v.unit
        assert v.state.mode == "playback"
        assert np.abs(v.scene_vertices() / v.unit - X).max() < 1e-6
    finally:
        v.stop()


def test_a_compliant_run_plays_with_strain_colours(tmp_path: Path) -> None:
    """origami-sim view RUN on a run with compliant panels (a vertex that must bend): the
    page draws the frames' triangles coloured by strain (viridis: the most strained panel
    the brightest, the least the darkest), the frame slider moves through the run, the scene
    holds each frame's nodes, and Export writes the frame with its strain."""
    import io
    import json

    import imageio.v3 as iio

    from origami_sim.app.cli import _compliant_run, _sheet_run, main
    from origami_sim.app.compliant_viewer import CompliantViewer
    from origami_sim.patterns.sheet import read_fold

    run = tmp_path / "run"
    args = ["--vertex", "90,90,90,90", "--assign", "MMMV", "--panels", "compliant"]
    assert main(["simulate", *args, "--fold-percent", "0.5", "--fold-steps", "5",
                 "--no-video", "--quiet", "--out", str(run)]) == 0  # fmt: skip
    assert _sheet_run(run) and _compliant_run(run)
    v = CompliantViewer(run, port=_free_port())
    try:
        doc = json.loads((run / "fold.fold").read_text())
        last = len(doc["file_frames"]) - 1
        assert v.state.frame == last == v.scrub.value
        X = np.array(doc["file_frames"][last]["vertices_coords"]) / v.unit
        assert np.abs(v.scene_vertices() - X).max() < 1e-12
        strain = np.array(doc["file_frames"][last]["origami_sim:vertices_strain"])
        tri = strain[v.tris].mean(axis=1)
        lum = v.state.colours.astype(float) @ [0.3, 0.6, 0.1]  # viridis brightens with strain
        assert np.argmax(lum) == np.argmax(tri) and np.argmin(lum) == np.argmin(tri)
        with _connected_page(v.url) as pg:
            pg.get_by_text("compliant panels").first.wait_for(timeout=30000)

            def coloured(png: bytes) -> int:
                img = iio.imread(io.BytesIO(png)).astype(float)[..., :3]
                # Viridis' purples to greens: blue above red, away from the grey background.
                mask = (img[..., 2] > img[..., 0] + 30) | (img[..., 1] > img[..., 0] + 40)
                return int(mask.sum())

            assert coloured(_shot_until(pg, lambda png: coloured(png) > 2000)) > 2000
        v.show_frame(0)
        assert v.state.frame == 0
        X0 = np.array(doc["file_frames"][0]["vertices_coords"]) / v.unit
        assert np.abs(v.scene_vertices() - X0).max() < 1e-12
        path, _ = v.export(tmp_path / "exp")
        back = json.loads(path.read_text())
        assert "origami_sim:vertices_strain" in back["file_frames"][0]
        assert read_fold(path).assignment == v.sheet.assignment
        # The exported frame keeps the run's triangles: its angles are its coordinates'.
        assert back["file_frames"][0]["faces_vertices"] == doc["file_frames"][0]["faces_vertices"]
        assert fold_library_frames(path)["max_error_deg"] < 1e-4
    finally:
        v.stop()
