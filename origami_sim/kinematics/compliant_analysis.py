"""What ``analyze`` and ``angles`` say of a pattern with panels that bend: the quasi-static
bar-and-hinge solution (:func:`origami_sim.kinematics.compliant.fold_static`) stepped through
the fold percent, without MuJoCo.

Per step: the fold percent, the fold the sheet reached (its creases' fold angles projected on
their targets, 0..1, the ``fold_reached`` of ``simulate --panels compliant``), the vertex
strain and face strain (Origami Simulator's measures), how far the panels bend (the largest
facet-hinge fold angle), the energy and Newton's iterations. A rigidly foldable pattern
reaches its percent with strain towards 0 as its panels stiffen; one that is not strains.
Contact between panels is not in this model (the MuJoCo simulation has it).

Pure NumPy/SciPy (no mujoco).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from origami_sim.angles import angle_diff
from origami_sim.errors import OrigamiError
from origami_sim.kinematics import compliant as bh
from origami_sim.patterns.sheet import Sheet

Array = NDArray[np.float64]


def reached(model: bh.BarHinge, fold: Array) -> Array:
    """(...,) the fold reached: crease fold angles (..., C) [rad] projected on the targets.

    Each angle is first read on the turn centred on half its target, (t/2 - π, t/2 + π]: a
    valley at its 180° target measured as -179.99° (the two sides of one state on the
    circle, as floating point decides) counts as 180.01°, not as folded the other way, and a
    crease folded against its target keeps its sign up to a half turn."""
    t = model.target[model.creases]
    mv = np.abs(t) > 0
    if not mv.any():
        return np.zeros(np.shape(fold)[:-1])
    f = np.asarray(fold)[..., mv]
    half = 0.5 * t[mv]
    f = half + angle_diff(f, half)
    # A product and a sum over the last axis, not ``f @ t``: BLAS sums a (m, C) @ (C,) in an
    # order that depends on m and the CPU, so one env alone and the same env in a batch of m
    # would differ in the last bit (seen on a fresh machine: 1 ulp in the vector env's reward).
    return np.asarray((f * t[mv]).sum(axis=-1) / (t[mv] @ t[mv]))


def percents(fold_end: float, steps: int) -> Array:
    """(steps,) fold percents from fold_end/steps to fold_end (checked: one-line errors)."""
    if not (isinstance(fold_end, int | float) and math.isfinite(fold_end) and 0 < fold_end <= 1):
        raise OrigamiError(f"--fold-percent must be in (0, 1], got {fold_end}")
    if isinstance(steps, bool) or not isinstance(steps, int) or not 1 <= steps <= 1000:
        raise OrigamiError(f"--fold-steps must be in 1..1000, got {steps}")
    return np.linspace(fold_end / steps, fold_end, steps)


def compliant_summary(
    sheet: Sheet, compliance: bh.Compliance, fold_end: float = 1.0, steps: int = 10
) -> dict[str, Any]:
    """JSON-ready analysis of ``sheet`` with compliant panels (``analyze --panels
    compliant --json``): the model's size and stiffness, and each fold-percent step solved
    (the path ends early where a step does not converge: ``solved_to``)."""
    model = bh.bar_and_hinge(sheet, compliance)
    path = bh.fold_static(model, percents(fold_end, steps), strict=False)
    got = reached(model, path.fold)
    k_crease = model.k_hinge[model.creases]
    k_facet = model.k_hinge[model.facet]
    return {
        "title": sheet.title,
        "panels": "compliant",
        "vertices": len(model.X0),
        "triangles": len(model.tris),
        "bars": len(model.bars),
        "creases": len(model.creases),
        "facet_hinges": int(model.facet.sum()),
        "stiffness": {
            "bar_median_N_per_m": float(np.median(model.k_bar)),
            "crease_median_Nm_per_rad": float(np.median(k_crease)) if len(k_crease) else None,
            "facet_median_Nm_per_rad": float(np.median(k_facet)) if len(k_facet) else None,
        },
        # Origami Simulator's settings are in its own normalised units: its energies too
        # (the steps' "energy_J" is in joules only with the sheet's stiffness).
        "units": "origami-simulator" if model.normalized else "SI",
        "fold_target": fold_end,
        "solved_to": float(path.percent[-1]),
        "steps": [
            {
                "fold_percent": float(p),
                "fold_reached": float(r),
                "max_strain": float(smax),
                "mean_strain": float(smean),
                "max_face_strain": float(fmax),
                "mean_face_strain": float(fmean),
                "max_facet_fold_deg": math.degrees(float(ff)),
                "energy_J": float(e),
                "iterations": int(it),
            }
            for p, r, smax, smean, fmax, fmean, ff, e, it in zip(
                path.percent,
                got,
                path.strain_max,
                path.strain_mean,
                path.face_strain_max,
                path.face_strain_mean,
                path.facet_fold,
                path.energy,
                path.iterations,
                strict=True,
            )
        ],
    }


def compliant_states(
    sheet: Sheet, compliance: bh.Compliance, at: list[float], step: float = 0.05
) -> dict[str, Any]:
    """The quasi-static states at fold percents ``at`` (``angles --panels compliant``): every
    crease's fold angle and every node's position, solved stepping from flat through a grid no
    coarser than ``step`` (each percent is reached by folding, not by a jump)."""
    if not at or not all(isinstance(p, float) and math.isfinite(p) and 0 < p <= 1 for p in at):
        raise OrigamiError(f"--fold-percent takes percents P[,P...] in (0, 1], got {at}")
    model = bh.bar_and_hinge(sheet, compliance)
    top = max(at)
    grid = np.union1d(
        np.linspace(top / max(1, math.ceil(top / step)), top, math.ceil(top / step)), at
    )
    path = bh.fold_static(model, grid, strict=False)
    names = tuple(sheet.edge_names[int(e)] for e in sheet.creases)
    states: list[dict[str, Any]] = []
    for p in at:
        k = np.nonzero(np.isclose(path.percent, p, rtol=0, atol=1e-12))[0]
        if not len(k):
            states.append({"fold_percent": p, "solved": False})
            continue
        i = int(k[0])
        states.append(
            {
                "fold_percent": p,
                "solved": True,
                "fold_reached": float(reached(model, path.fold[i])),
                "max_strain": float(path.strain_max[i]),
                "max_face_strain": float(path.face_strain_max[i]),
                "creases": {
                    n: {"fold_angle_deg": math.degrees(float(a))}
                    for n, a in zip(names, path.fold[i], strict=True)
                },
                "vertices": [[float(v) for v in x] for x in path.X[i]],
            }
        )
    return {"title": sheet.title, "panels": "compliant", "states": states}
