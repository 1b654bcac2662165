"""What the frames show: shading without clipping, the sheet's two sides, M/V crease lines,
the caption, and a camera that keeps the sheet in the frame (n = 2, 3, 4, 6)."""

import math

import mujoco
import numpy as np
import pytest

from origami_sim.model.description import from_lattice
from origami_sim.model.mjcf import BACK_RGBA, FRONT_RGBA, MOUNTAIN_RGBA, VALLEY_RGBA, compile_model
from origami_sim.outputs.render import CreaseLines, FrameRecorder, VideoSettings, caption
from origami_sim.patterns import names

W, H = 640, 480


def _near(img: np.ndarray, rgba: tuple[float, ...], tol: float = 60) -> np.ndarray:
    return np.asarray(np.abs(img.astype(float) - 255 * np.array(rgba[:3])).sum(axis=-1) < tol)


def _frame_and_sheet(
    n: int, state: str, lines: bool = True
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    desc = from_lattice(n, 0)
    _, model, layout = compile_model(desc)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    if state == "end":  # the last state of the motion: joints from the kinematics
        from origami_sim.kinematics.lattice.forward import forward
        from origami_sim.kinematics.lattice.interference import folding_range
        from origami_sim.model.mjcf import sheet_qpos

        st = forward(n, 0, folding_range(n, 0, fold_limit=desc.fold_limit).end + 1e-6)
        data.qpos[:] = sheet_qpos(model, layout, st.fold[0], desc.mechanism.rigid)
    mujoco.mj_forward(model, data)
    rec = FrameRecorder(
        VideoSettings(W, H, 30, "overview"),
        creases=CreaseLines.of_sheet(desc, 0.1, 0.002) if lines else None,
    )
    rec(model, data)
    rec.close()
    assert rec.error is None and len(rec.frames) == 1
    r = mujoco.Renderer(model, H, W)
    r.enable_segmentation_rendering()
    r.update_scene(data, camera="overview")
    seg = r.render()
    r.close()
    visual = [i for i in range(model.ngeom) if model.geom(i).name.startswith("visual_")]
    sheet = np.isin(seg[..., 0], visual) & (seg[..., 1] == int(mujoco.mjtObj.mjOBJ_GEOM))
    return rec.frames[0], sheet, seg


@pytest.mark.parametrize("n", [2, 3, 4, 6])
@pytest.mark.parametrize("state", ["home", "end"])
def test_frames_are_readable(n: int, state: str) -> None:
    plain, sheet, _ = _frame_and_sheet(n, state, lines=False)
    assert sheet.sum() > 0.05 * W * H
    # Shading visible on the plates: at most 1 % of the sheet's pixels clipped in any
    # channel, and the faces differ.
    clipped = (plain.max(axis=-1) >= 250) & sheet
    assert clipped.sum() <= 0.01 * sheet.sum()
    assert plain[sheet].std(axis=0).max() > 5
    img, _, _ = _frame_and_sheet(n, state)
    assert img.shape == (H, W, 3)
    # The sheet never touches the frame's border (the camera is fitted to the motion).
    ys, xs = np.nonzero(sheet)
    assert ys.min() > 0 and xs.min() > 0 and ys.max() < H - 1 and xs.max() < W - 1
    # Mountain (red) and valley (blue) creases are drawn (lines are lit: judge by hue).
    c = img.astype(float)
    red = (c[..., 0] > 150) & (c[..., 0] > 2.5 * c[..., 1]) & (c[..., 0] > 2.5 * c[..., 2])
    blue = (c[..., 2] > 150) & (c[..., 2] > 1.8 * c[..., 0]) & (c[..., 2] > 1.3 * c[..., 1])
    assert red.sum() > 50 and blue.sum() > 50
    assert MOUNTAIN_RGBA[0] > 2.5 * MOUNTAIN_RGBA[1] and VALLEY_RGBA[2] > 1.8 * VALLEY_RGBA[0]
    # The caption: a light band in the top-left corner with dark text in it.
    band = img[4:24, 4:120].astype(float)
    assert band.mean() > 150 and (band.min(axis=-1) < 80).any()


def test_the_sheet_has_two_colours() -> None:
    """Pattern 0 of n = 6 shows its back (blue) where plates turn over, its front elsewhere."""
    img, sheet, _ = _frame_and_sheet(6, "end")
    front = _near(img, FRONT_RGBA, 160) & sheet
    back = _near(img, BACK_RGBA, 160) & sheet
    assert front.sum() > 500 and back.sum() > 200


def test_caption_writes_theta() -> None:
    blank = np.zeros((120, 200, 3), np.uint8)
    out = caption(blank, "θ = 42.00°   t = 1.00 s")
    assert out.shape == blank.shape and out[:30, :150].mean() > 60
    assert math.isclose(float(out[60:, :].mean()), 0.0)


def test_floor_and_shadow() -> None:
    desc = from_lattice(3, 0)
    _, model, _ = compile_model(desc)
    floor = model.geom(names.FLOOR)
    assert floor.contype[0] == 0 and floor.conaffinity[0] == 0  # visual only
    assert floor.pos[2] < desc.motion.reshape(-1, 3)[:, 2].min() * 0.1  # type: ignore[union-attr]
    assert model.light_castshadow[0] == 1


def test_a_long_run_becomes_a_time_lapse_of_at_most_max_frames() -> None:
    """max_frames: the recorder keeps the states (every 1/fps of simulated time) and renders
    at most max_frames of them after the run, evenly spaced from the first to the last."""
    desc = from_lattice(2, 0)
    _, model, _ = compile_model(desc)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    times: list[float] = []
    rec = FrameRecorder(
        VideoSettings(64, 48, 10, "overview"), max_frames=7,
        label=lambda m, d: times.append(float(d.time)) or "",
        before_render=lambda states: times.append(-len(states)),
    )  # fmt: skip
    for _ in range(int(3.0 / model.opt.timestep)):  # 3 s: 31 states at 10 fps, 0 .. 3 s
        mujoco.mj_step(model, data)
        rec(model, data)
    assert not rec.frames and not times  # nothing rendered while the run goes
    rec.render_states(model)
    rec.close()
    assert rec.error is None and len(rec.frames) == 7 and times[0] == -7
    t = np.array(times[1:])
    assert t[0] < 0.01 and t[-1] == pytest.approx(3.0, abs=0.01)  # the first and last
    assert np.diff(t) == pytest.approx(np.full(6, np.diff(t).mean()), abs=0.06)


def test_the_fold_plot_leaves_out_the_percents_where_panels_touch(
    tmp_path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The compliant path compares nothing where panels touch (its reference has no contact):
    the error panel draws no error there, and both panels shade those percents, so a figure
    never shows a contact percent's difference as the cross-check's error."""
    import matplotlib.pyplot as plt

    from origami_sim.outputs.plot import sheet_fold_figure

    figs = []
    close = plt.close
    monkeypatch.setattr(plt, "close", lambda fig=None: figs.append(fig))
    p = np.linspace(0.0, 1.0, 11)
    ref = np.outer(p, [1.0, -2.0])
    meas = ref + 1e-5
    meas[-2:] += 0.05  # where the panels touch, the states differ
    touch = p > 0.85
    sheet_fold_figure(tmp_path / "f.png", p, meas, ref, ("a", "b"), (), unchecked=touch)
    assert (tmp_path / "f.png").stat().st_size > 0
    ax, ax2 = figs[0].axes[:2]
    err = ax2.get_lines()[0].get_ydata()
    assert np.isnan(err[touch]).all() and np.isfinite(err[~touch]).all()
    assert err[~touch].max() < 1e-3  # degrees: only the checked samples' 1e-5 rad
    for a in (ax, ax2):
        (span,) = a.patches  # one run of touching percents: one span
        lo = span.get_x()
        assert 0.8 < lo < 0.9 and lo + span.get_width() == pytest.approx(1.0)
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "panels touch: not compared" in labels
    for f in figs:
        close(f)
