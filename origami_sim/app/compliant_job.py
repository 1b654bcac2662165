"""The main job with panels that bend: ``origami-sim simulate --fold FILE --panels compliant``.

The crease-pattern job's contract (:mod:`origami_sim.app.sheet_job`): staged outputs renamed into
place when complete, nothing left by bad input, a run that fails its cross-check or diverges
kept and marked failed (exit status 1). It folds the compliant MuJoCo model
(:mod:`origami_sim.sim.compliant`) to a fold percent in steps, settling at each, and checks
every crease at every step without contact against the quasi-static reference of the same
energy (:func:`origami_sim.sim.compliant.reference_model`: the node model's energy as it is,
the panel model's with its panels stiffened in-plane as MuJoCo's are).

Outputs: ``summary.json`` (the crease-pattern summary's keys, plus ``panels``, ``max_strain``,
``mean_strain``, ``fold_reached``, ``contacts``), ``model.xml``, ``angles.csv`` (column
``fold_percent``), ``fold_angles.png``, ``final.png`` (the settled sheet, panels coloured by
strain) and ``fold.fold`` (a frame per fold percent with the
simulated fold angles, ``origami_sim:vertices_strain`` and ``origami_sim:vertices_faceStrain``
(Origami Simulator's two strains per vertex), on the model's own triangles:
:func:`origami_sim.outputs.export.triangulate_frames`), ``fold.mp4`` / ``fold.gif`` (the
panel model's panels coloured by how far their facets bend, the node model's nodes by
strain), ``final.stl`` / ``final.glb`` (every triangle at the settled state as a prism of the
sheet's thickness [m], the GLB coloured by strain).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from origami_sim.app.reference import Reference
from origami_sim.app.runs import OutputOptions, _num, in_output_folder, print_result, write_summary
from origami_sim.errors import OrigamiError
from origami_sim.kinematics.compliant_analysis import reached as fold_reached
from origami_sim.outputs.outdir import OutputFolder
from origami_sim.patterns.sheet import Sheet

Array = NDArray[np.float64]

#: What the compliant runs are checked against (the summary's ``reference``, the plot's legend).
REFERENCE_LABEL = "quasi-static solver"

#: The cross-check's limit for compliant panels [rad] (the reference's target is 0.1°).
COMPLIANT_CHECK_TOL = math.radians(0.5)


@dataclass
class CompliantJobOptions(OutputOptions):
    """What a compliant run does (validated before anything is built or written)."""

    sheet: Sheet
    fold_end: float = 1.0  # fold percent to reach, (0, 1]
    steps: int = 20  # fold-percent steps to it
    side: float = 0.1  # [m]
    thickness: float = 5e-4  # [m]
    density: float = 800.0  # [kg/m³]
    gravity: bool = False
    rigidly_foldable: bool | None = None
    #: "panels": rigid triangles on spring hinges, loops closed by equalities
    #: (:mod:`origami_sim.sim.compliant`); "nodes": Origami Simulator's formulation, nodes
    #: as bodies and bars as springs (:mod:`origami_sim.sim.compliant_nodes`).
    formulation: str = "panels"
    #: "sheet": stiffness from the thickness and modulus (``Compliance``); "origami-simulator":
    #: Origami Simulator's default axial / crease / panel settings in its normalised units.
    stiffness: str = "sheet"


#: The video's frames at most (rendered after the run from its states every 1/fps): 5 s at
#: 30 fps, a time-lapse where the sheet's slow modes take longer (Mesa renders ~0.13 s a frame).
MAX_FRAMES = 150


def run_compliant_job(opt: CompliantJobOptions) -> tuple[int, dict[str, Any]]:
    """Run it; returns (exit status, summary). Raises OrigamiError on bad input first."""
    from origami_sim.kinematics import compliant as bh
    from origami_sim.sim import compliant as cs

    if not (math.isfinite(opt.fold_end) and 0 < opt.fold_end <= 1):
        raise OrigamiError(f"--fold-percent must be in (0, 1], got {opt.fold_end}")
    if not 1 <= opt.steps <= 1000:
        raise OrigamiError(f"--fold-steps must be in 1..1000, got {opt.steps}")
    phys = cs.physics_of(opt.formulation, opt.density, opt.gravity, what="--compliant-model")
    compliance = bh.named_compliance(opt.stiffness, opt.thickness, opt.side, what="--stiffness")
    model = bh.bar_and_hinge(opt.sheet, compliance)
    percents = np.linspace(opt.fold_end / opt.steps, opt.fold_end, opt.steps)

    def body(folder: OutputFolder) -> tuple[int, dict[str, Any]]:
        t0 = time.perf_counter()
        cm = cs.build_compliant(model, phys)
        # The reference on a second core while MuJoCo folds (app/reference.py).
        reference = Reference.start(cs.reference_model(cm), percents.tolist())
        try:
            recorder = _recorder(opt, cm)
            run = cs.fold_compliant(cm, percents, stop_at_contact=True, on_sample=recorder)
            if recorder is not None:
                recorder.render_states(cm.model)
                recorder.close()
            wall = time.perf_counter() - t0
            ref = reference.path(len(run.percent))
        finally:
            reference.close()
        return _outputs(opt, cm, run, ref, folder, wall, reference, recorder)

    code, summary = in_output_folder(opt.out_dir(), body, opt.quiet, opt.json)
    print_result(summary, opt.json, None if opt.quiet else lambda: _report(summary))
    return code, summary


def _report(s: dict[str, Any]) -> None:
    print(
        f"{s['label']}: compliant panels, {s['stop_reason']} at fold percent "
        f"{s['fold_end']:.3f} (reached {s['fold_reached']:.3f}); max error "
        f"{_num(s['max_fold_angle_error_deg'])}° against the quasi-static reference; "
        f"strain max {s['max_strain']:.2e}, mean {s['mean_strain']:.2e}; "
        f"{s['status']}; outputs in {s['out']}/"
    )


def _recorder(opt: CompliantJobOptions, cm: Any) -> Any:
    """A FrameRecorder captioned with the fold reached, the panels coloured by how far their
    facets bend (0 .. 10°, viridis; the node model: its nodes by strain, 0 .. the largest
    of its frames), or None without video."""
    if not opt.video:
        return None
    import mujoco
    from matplotlib import colormaps

    from origami_sim.kinematics import compliant as bh
    from origami_sim.outputs.render import FrameRecorder
    from origami_sim.sim.compliant_nodes import NodeModel

    creases = cm.bh.creases
    if isinstance(cm, NodeModel):  # its nodes coloured by strain
        scale = [0.0]  # 0 .. the largest strain of the frames, as final.png and the viewer
        data = mujoco.MjData(cm.model)

        def strain(qpos: Array) -> float:
            data.qpos[:] = qpos
            return float(bh.vertex_strain(cm.bh, cm.nodes(data)).max(initial=0.0))

        def measure(states: list[tuple[float, Array]]) -> None:
            scale[0] = max(strain(q) for _, q in states)

        def caption(model: Any, data: Any) -> str:
            th = cm.fold_angles(data)
            p = float(fold_reached(cm.bh, th[creases]))
            cm.colour_by(bh.vertex_strain(cm.bh, cm.nodes(data)), scale[0])
            return f"fold {p:5.3f} of the targets, strain 0 .. {scale[0]:.2g} (viridis)"

        return FrameRecorder(
            opt.video_settings, label=caption, max_frames=MAX_FRAMES, before_render=measure
        )
    body_tri = {int(b): t for t, b in enumerate(cm.tri_body.tolist())}
    tri_hinges: list[list[int]] = [[] for _ in range(len(cm.bh.tris))]
    for h in np.nonzero(cm.bh.facet)[0].tolist():
        for b in (int(cm.left_body[h]), int(cm.right_body[h])):
            tri_hinges[body_tri[b]].append(h)
    geom = np.array([int(np.nonzero(cm.model.geom_bodyid == b)[0][0]) for b in cm.tri_body])
    cmap = colormaps["viridis"]

    def label(model: Any, data: Any) -> str:
        th = cm.fold_angles(data)
        bend = np.array([np.abs(th[hs]).max() if hs else 0.0 for hs in tri_hinges])
        model.geom_rgba[geom] = cmap(np.clip(np.degrees(bend) / 10.0, 0.0, 1.0))
        p = float(fold_reached(cm.bh, th[creases]))
        return f"fold {p:5.3f} of the targets, facets bent up to {np.degrees(bend.max()):4.1f}°"

    return FrameRecorder(opt.video_settings, label=label, max_frames=MAX_FRAMES)


def _outputs(
    opt: CompliantJobOptions,
    cm: Any,
    run: Any,
    ref: Any,
    folder: OutputFolder,
    wall: float,
    reference: Reference,
    recorder: Any,
) -> tuple[int, dict[str, Any]]:
    """Every output file, and the summary."""
    crease_names = tuple(opt.sheet.edge_names[int(e)] for e in opt.sheet.creases)
    ref_fold, err, worst, failures, worst_path, twins = _compare(reference.model, run, ref)
    files, off = _write_files(opt, cm, run, ref_fold, crease_names, folder.stage)
    from origami_sim.app.runs import encode_video

    video_note, encode_s = encode_video(recorder, folder.stage, opt.video_settings.fps, files)
    steps = int(run.steps.sum())
    render_s = recorder.render_s if recorder else 0.0
    summary: dict[str, Any] = {
        "pattern": opt.sheet.title or opt.name,
        "panels": "compliant",
        "compliant_model": opt.formulation,
        "stiffness": opt.stiffness,
        "plates": len(cm.bh.tris),
        "creases": len(crease_names),
        "driving_creases": list(crease_names),
        "fold_start": 0.0,
        "fold_target": opt.fold_end,
        "fold_end": float(run.percent[-1]),
        "fold_reached": float(fold_reached(cm.bh, run.fold[-1])),
        "stop_reason": run.stop_reason,
        "stop_detail": run.stop_detail,
        "contacts": int(run.contact[-1]),
        "contact_plates": None,
        "reference": REFERENCE_LABEL,
        "max_fold_angle_error_deg": math.degrees(worst),
        # Against the path as followed; differs where the run took the other side of a fork
        # of equal energy (the percents in reference_twins, checked against that side).
        "max_fold_angle_error_vs_path_deg": math.degrees(worst_path),
        "reference_twins": twins,
        "max_fold_angle_error_per_crease_deg": dict(
            zip(
                crease_names,
                np.degrees(np.nanmax(np.where(np.isfinite(err), err, -1.0), axis=0)).tolist(),
                strict=True,
            )
        ),
        "max_strain": float(run.strain_max.max()),
        "mean_strain": float(run.strain_mean[-1]),
        **_face_strain(run),
        "max_fold_angle_deg": math.degrees(float(np.abs(run.fold[-1]).max())),
        "steps": steps,
        "sim_time_s": float(run.time[-1]),
        "wall_s": wall,
        "steps_per_s": steps / wall if wall > 0 else None,
        "status": "failed" if failures else "passed",
        "failures": failures,
        "cross_check_tol_deg": math.degrees(COMPLIANT_CHECK_TOL),
        "cross_check_passed": not any(f.startswith("cross-check") for f in failures),
        "rigidly_foldable": opt.rigidly_foldable,
        "drive_source": "fold percent x targets (every crease)",
        "video": video_note,
        "frames_off_branch": off,
        "real_time_factor": float(run.time[-1]) / wall if wall > 0 else None,
        "timing_s": {
            "simulate": wall - render_s,
            "render": render_s,
            "encode": encode_s,
            "reference": reference.seconds,
            "reference_on_second_core": reference.background,
        },
        "out": str(folder.out),
        "files": {k: str(folder.out / v) for k, v in files.items()},
    }
    summary = write_summary(folder, summary, opt.sheet.title or opt.name, panels="compliant")
    return (1 if failures else 0), summary


def _face_strain(run: Any) -> dict[str, float]:
    """Origami Simulator's face strain of the settled sheets: its largest over the steps and
    vertices, and its mean over the vertices at the last step."""
    s = run.vertex_face_strain
    return {"max_face_strain": float(s.max()), "mean_face_strain": float(s[-1].mean())}


def _compare(
    model: Any, run: Any, ref: Any
) -> tuple[Array, Array, float, list[str], float, list[float]]:
    """:func:`_cross_check` against the path, then against its twins where the run is on one
    (:func:`_twin_percents`): the reference's fold angles, the error (k, C), its largest
    [rad], the failures; the largest against the path alone [rad] and the twins' percents."""
    ref_fold, err, worst, failures = _cross_check(run, ref)
    twins = _twin_percents(model, run, ref, ref_fold, err)
    worst_path = worst
    if twins:
        worst = float(np.nanmax(err)) if np.isfinite(err).any() else math.nan
        failures = _check_failures(run, ref, err, ref_fold, worst)
    return ref_fold, err, worst, failures, worst_path, twins


def _cross_check(run: Any, ref: Any) -> tuple[Array, Array, float, list[str]]:
    """The reference's fold angles at the run's percents (k, C; NaN past where it
    converged), the error (k, C; NaN where panels touch: the reference has no contact, so
    the check is made wherever no contact acts, as the rigid path's at the crease limit), its
    largest [rad] and the failures it makes."""
    from origami_sim.angles import angle_dist

    ref_fold = np.full_like(run.fold, np.nan)
    ref_fold[: len(ref.percent)] = ref.fold
    err = angle_dist(run.fold, ref_fold)
    err[run.contact > 0] = np.nan
    worst = float(np.nanmax(err)) if np.isfinite(err).any() else math.nan
    return ref_fold, err, worst, _check_failures(run, ref, err, ref_fold, worst)


def _twin_percents(model: Any, run: Any, ref: Any, ref_fold: Array, err: Array) -> list[float]:
    """The percents where the run is off the path but on its twin: an equilibrium of the
    same energy as good as the path's (:func:`~origami_sim.kinematics.compliant.
    twin_equilibrium`, Newton from the run's sheet), within the check's limit of the run's
    sheet (where Newton from it goes elsewhere, the run is on no equilibrium of the
    reference's: it stays compared with the path). There ``ref_fold`` and ``err`` (k, C) are
    set to that twin's, in place; the others stay the path's."""
    from origami_sim.angles import angle_dist
    from origami_sim.kinematics import compliant as bh

    twins = []
    for k in range(min(len(ref.percent), len(run.percent))):
        row = err[k]
        if not np.isfinite(row).any() or np.nanmax(row) <= COMPLIANT_CHECK_TOL:
            continue
        rest = model.rest(float(run.percent[k]))
        Y = bh.twin_equilibrium(model, run.nodes[k], ref.X[k], rest)
        if Y is None:
            continue
        twin = bh.hinge_angles(Y, model.hinges)[model.creases]
        off = angle_dist(run.fold[k], twin)
        if not np.nanmax(off) <= COMPLIANT_CHECK_TOL:
            continue  # Newton went elsewhere from the run's sheet: not the run's state
        ref_fold[k], err[k] = twin, off
        twins.append(float(run.percent[k]))
    return twins


def _check_failures(run: Any, ref: Any, err: Array, ref_fold: Array, worst: float) -> list[str]:
    """What the comparison (``err``, ``ref_fold`` (k, C), its largest ``worst`` [rad]) and
    the run's end make failures."""
    k = len(run.percent)
    failures = []
    # Where panels touch there is nothing to compare (the reference has no contact), so a
    # reference that stops short only leaves the check incomplete at a percent without it.
    short = (np.arange(k) >= len(ref.percent)) & (run.contact == 0)
    if short.any():
        failures.append(
            f"cross-check incomplete: the quasi-static reference did not converge past fold "
            f"percent {ref.percent[-1]:.3f}, and the run reached {run.percent[short][0]:.3f} "
            "without contact"
        )
    if not short.any() and (run.contact > 0).all():
        failures.append(
            "cross-check incomplete: panels touch at every fold percent the run settled, so "
            "none was compared with the quasi-static reference (which has no contact); fold "
            "in more steps (--fold-steps) to check the percents before they touch"
        )
    if run.stop_reason == "diverged":
        failures.append(f"the simulation diverged: {run.stop_detail}")
    if not worst <= COMPLIANT_CHECK_TOL and math.isfinite(worst):
        failures.append(
            f"cross-check failed: {_num(math.degrees(worst))}° > "
            f"{math.degrees(COMPLIANT_CHECK_TOL):g}° from the quasi-static reference"
            + _unsettled_note(run, err)
            + _snap_note(run.percent, run.fold, ref_fold, err)
        )
    return failures


def _unsettled_note(run: Any, err: Array) -> str:
    """Where the largest error is at a fold percent MuJoCo's sheet had not settled at, say
    so (a sheet near a limit point barely stops: the slowest mode there loses its stiffness;
    measured on Origami Simulator's box pleat "cross" at 37.5 %, 1.6° while still moving,
    before it snaps at 40 %), and the error where it had; else ''."""
    worst_at = np.where(np.isfinite(err), err, -1.0).max(axis=1)  # -1: nothing compared
    k = int(np.argmax(worst_at))
    if bool(run.settled[k]):
        return ""
    ok = run.settled.astype(bool) & (worst_at >= 0)
    before = (
        f"; where it settled, {_num(math.degrees(float(worst_at[ok].max())))}°" if ok.any() else ""
    )
    return (
        f" at fold percent {run.percent[k]:.3f}, where MuJoCo's sheet had not settled (still "
        f"moving: near a limit point the slowest mode loses its stiffness){before}"
    )


#: A crease turning more than this in one fold-percent step, where the other route's turns
#: less than half as much, marks a snap one route takes and the other does not [rad].
SNAP_TURN = math.radians(20.0)


def _snap_note(percent: Array, fold: Array, ref: Array, err: Array) -> str:
    """Where the disagreement starts with a snap (a limit point or a loss of stability) that
    one route takes and the other does not, say so, and the error before it; else ''.
    ``percent`` (k,); ``fold``, ``ref``, ``err`` (k, C) [rad]."""
    from origami_sim.angles import angle_dist

    run_turn = angle_dist(fold[1:], fold[:-1]).max(axis=1)
    # (the reference has no state past where it stopped converging: no turn there)
    ref_turn = np.nan_to_num(angle_dist(ref[1:], ref[:-1]), nan=0.0).max(axis=1)
    for i in range(len(run_turn)):
        for who, turn, other in (("reference", ref_turn, run_turn), ("MuJoCo", run_turn, ref_turn)):
            if turn[i] > SNAP_TURN and other[i] < 0.5 * turn[i]:
                before = err[: i + 1]
                best = float(np.nanmax(before)) if np.isfinite(before).any() else math.nan
                return (
                    f" (it starts where the {who} snaps: a crease turns "
                    f"{math.degrees(turn[i]):.0f}° from fold percent {percent[i]:.3f} to "
                    f"{percent[i + 1]:.3f}, the other route's {math.degrees(other[i]):.1f}°: a "
                    "limit point or a loss of stability that one model passes and the other "
                    f"does not; up to {percent[i]:.3f} the error is {_num(math.degrees(best))}°)"
                )
    return ""


def _write_files(
    opt: CompliantJobOptions,
    cm: Any,
    run: Any,
    ref_fold: Array,
    crease_names: tuple[str, ...],
    stage: Path,
) -> tuple[dict[str, str], int]:
    """model.xml, angles.csv, fold_angles.png, final.png, fold.fold and the meshes into
    ``stage``: {key: file name} and the FOLD frames off the branch."""
    from origami_sim.outputs import export
    from origami_sim.outputs.plot import sheet_fold_figure, strain_figure

    sheet = opt.sheet
    title = sheet.title or "crease pattern"
    strain_figure(
        stage / "final.png", run.nodes[-1], cm.bh.tris, run.vertex_strain[-1],
        title=f"{title}, compliant panels in MuJoCo at fold percent {run.percent[-1]:.2f}",
    )  # fmt: skip
    (stage / "model.xml").write_text(cm.xml)
    export.write_angles_csv(
        stage / "angles.csv", crease_names, run.time, run.percent, run.fold, ref_fold,
        drive_column="fold_percent", note="the quasi-static reference did not converge here",
    )  # fmt: skip
    sheet_fold_figure(
        stage / "fold_angles.png", run.percent, run.fold, ref_fold, crease_names, (),
        fold_limit=math.pi, title=f"{title}: compliant panels",
        reference_label=REFERENCE_LABEL,
        x_label="fold percent (every crease's rest angle = percent × its target)",
        unchecked=run.contact > 0,
    )  # fmt: skip
    scale = float(np.ptp(sheet.vertices, axis=0).max()) / float(np.ptp(cm.bh.X0, axis=0).max())
    centre = np.append(sheet.vertices.mean(axis=0), 0.0)
    doc, off = export.sheet_fold_document(
        sheet, sheet.creases, [x * scale + centre for x in run.nodes], list(run.fold),
        list(ref_fold), run.time.tolist(),
    )  # fmt: skip
    from origami_sim.kinematics.compliant import hinge_angles

    export.triangulate_frames(
        doc, cm.bh.tris, cm.bh.hinges, cm.bh.edge,
        np.array([hinge_angles(x, cm.bh.hinges) for x in run.nodes]),
    )  # fmt: skip
    strains = zip(doc.get("file_frames", []), run.vertex_strain, run.vertex_face_strain,
                  strict=True)  # fmt: skip
    for frame, s, face in strains:
        frame["origami_sim:vertices_strain"] = [round(float(v), 9) for v in s]
        frame["origami_sim:vertices_faceStrain"] = [round(float(v), 9) for v in face]
    export.write_fold(stage / "fold.fold", doc)
    files = {
        "model": "model.xml", "angles": "angles.csv", "plot": "fold_angles.png",
        "fold": "fold.fold", "picture": "final.png",
    }  # fmt: skip
    files.update(_write_meshes(cm, run, stage))
    return files, off


def _write_meshes(cm: Any, run: Any, stage: Path) -> dict[str, str]:
    """``final.stl`` and ``final.glb``: every triangle at the settled state (its body's pose)
    as a prism of the sheet's thickness [m], coloured in the GLB by its nodes' mean strain."""
    import mujoco

    from origami_sim.outputs.export import triangle_solids
    from origami_sim.sim.compliant_nodes import NodeModel

    tris = cm.bh.tris
    if not isinstance(cm, NodeModel):
        data = mujoco.MjData(cm.model)
        data.qpos[:] = run.qpos[-1]
        mujoco.mj_kinematics(cm.model, data)
        flat = cm.bh.X0[tris] - cm.bh.X0[tris].mean(axis=1, keepdims=True)  # body frames
        R = data.xmat[cm.tri_body].reshape(-1, 3, 3)
        corners = data.xpos[cm.tri_body][:, None, :] + np.einsum("tij,tkj->tki", R, flat)
    else:  # the node model: the triangles are its nodes
        corners = run.nodes[-1][tris]
    solids = triangle_solids(corners, cm.bh.thickness, run.vertex_strain[-1][tris].mean(axis=1))
    solids.write_stl(stage / "final.stl")
    solids.write_glb(stage / "final.glb")
    return {"stl": "final.stl", "glb": "final.glb"}
