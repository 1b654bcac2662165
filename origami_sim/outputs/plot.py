"""The paper's Fig. 6 done right: every crease's angle against the drive θ.

Analytic lines (closed form on a fine grid) with the simulation's measured values as markers
over them; the lock, the geometric interference, the crease limit and the first MuJoCo
contact marked. Two quantities: the signed fold angle (FOLD convention, as in angles.csv and
fold.fold: 0 flat, valley > 0, mountain < 0; the main job's plot) or the paper's interior
dihedral angle (180° flat; the paper reproduction). Curves are labelled with the crease names
used everywhere else ("J-B"); for the nine-plate mechanism also θ1..θ9 as in the paper (equal
ones share a line).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from origami_sim.angles import angle_dist
from origami_sim.kinematics.lattice.forward import forward
from origami_sim.patterns.trilattice import THETA_FLAT, lattice

Array = NDArray[np.float64]


def _groups(n: int, curves: Array) -> list[tuple[str, list[int]]]:
    """Creases whose analytic curves (m, C) coincide, as (label, crease indices)."""
    cp = lattice(n).crease_pattern
    if n == 3:
        from origami_sim.kinematics.lattice.nine_plate import THETA_CREASES

        idx = [cp.crease_index(c) for c in THETA_CREASES]
        groups = [("θ1 = θ3 = θ4 = θ6", [0, 2, 3, 5]), ("θ2 = θ5", [1, 4]), ("θ7 = θ8", [6, 7])]
        groups.append(("θ9", [8]))
        split: list[tuple[str, list[int]]] = []
        for label, ks in groups:
            # Equal dihedral angles can differ in sign (M/V): split those for the fold angle.
            for sign in (1, -1):
                cs = [idx[k] for k in ks if np.sign(np.nanmean(curves[:, idx[k]])) in (sign, 0)]
                if cs:
                    names = ", ".join(cp.crease_names[c] for c in cs)
                    split.append((f"{label} ({names})", cs))
        return split
    out: list[tuple[str, list[int]]] = []
    used: set[int] = set()
    for c in range(cp.n_creases):
        if c in used:
            continue
        same = [
            d
            for d in range(cp.n_creases)
            if d not in used and np.nanmax(np.abs(curves[:, d] - curves[:, c])) < 1e-9
        ]
        used.update(same)
        same_names = [cp.crease_names[d] for d in same]
        label = (
            same_names[0]
            if len(same_names) == 1
            else f"{same_names[0]} (+{len(same_names) - 1} equal)"
        )
        out.append((label, same))
    return out


def fold_angles_figure(
    path: Path,
    n: int,
    pattern: int,
    theta_measured: Array,
    angles_measured: Array,
    *,
    interference: float | None,
    contact: float | None,
    lock: float | None = None,
    crease_limit: float | None = None,
    fold_limit: float | None = None,
    title: str | None = None,
    numerical: tuple[Array, Array] | None = None,
    quantity: Literal["fold", "dihedral"] = "fold",
) -> None:
    """Write the figure to ``path`` (PNG).

    Args:
        theta_measured: (k,) drive angle of each sample [rad].
        angles_measured: (k, C) measured fold angles (``quantity="fold"``) or interior
            dihedral angles ("dihedral") [rad].
        interference, contact, lock, crease_limit: drive angles to mark [rad] (None: not).
        fold_limit: the plates' fold limit [rad], drawn as ±lines on the fold-angle plot.
        numerical: optional (θ (j,), angles (j, C)) from the path follower, drawn as crosses.
        quantity: which angle the y axis shows.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # Solid down to where the physical motion ends (crease limit included); thin and dashed on
    # to where zero-thickness plates would stop (lock or interference).
    ideal = max(interference or 0.0, lock or 0.0, 0.0)
    lo = max(ideal, crease_limit or 0.0)
    grid = np.linspace(THETA_FLAT, ideal, 800)
    st = forward(n, pattern, grid)
    curves = st.fold if quantity == "fold" else st.dihedral
    fig, ax = plt.subplots(figsize=(9.5, 5.0), dpi=130)
    solid = _closed_form_curves(
        ax, grid, curves, grid >= lo, _groups(n, curves), (theta_measured, angles_measured),
        numerical,
    )  # fmt: skip
    top = 183 if quantity == "dihedral" else 178
    _drive_events(
        ax, top,
        [(interference, "interference", "k", "--", "left"),
         (contact, "first contact", "tab:red", ":", "right"),
         (lock, "lock", "tab:purple", "-.", "left"),
         (crease_limit, "crease limit", "tab:brown", "--", "left")],
    )  # fmt: skip
    if not solid:
        ax.plot([], [], "--", color="0.4", lw=0.8, label="zero-thickness plates, beyond the limit")
    ax.set_xlim(60, max(0.0, math.degrees(ideal) - 2))
    ax.set_xlabel("driving angle θ [deg] (60 = flat)")
    what = _angle_axis(ax, quantity, fold_limit)
    ax.set_title(title or f"{n * n}-plate mechanism, pattern {pattern}: {what}")
    ax.grid(alpha=0.3)
    # Beside the axes: every curve leaves the flat state at the left edge, where a legend
    # inside would sit on them.
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def _closed_form_curves(
    ax: Any,
    grid: Array,
    curves: Array,
    solid: NDArray[np.bool_],
    groups: list[tuple[str, list[int]]],
    measured: tuple[Array, Array],
    numerical: tuple[Array, Array] | None,
) -> bool:
    """The closed form's curves over the drive ``grid`` (k,) (solid where ``solid``, dashed
    beyond), the measured samples as circles (at most 30) and the path follower's as crosses,
    for the first ten crease groups; whether every curve is solid."""
    import matplotlib.pyplot as plt

    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    theta_measured, angles_measured = measured
    k = len(theta_measured)
    pick = np.unique(np.linspace(0, k - 1, min(k, 30)).astype(int))
    deg = np.degrees
    for i, (label, cs) in enumerate(groups[:10]):
        col = colors[i % len(colors)]
        ax.plot(deg(grid[solid]), deg(curves[solid, cs[0]]), color=col, lw=1.6, label=label)
        if not solid.all():
            ax.plot(deg(grid[~solid]), deg(curves[~solid, cs[0]]), color=col, lw=0.8, ls="--")
        ax.plot(
            deg(theta_measured[pick]), deg(angles_measured[pick][:, cs[0]]), "o", color=col,
            ms=3.5, mfc="none",
        )  # fmt: skip
        if numerical is not None:
            ax.plot(deg(numerical[0]), deg(numerical[1][:, cs[0]]), "x", color=col, ms=4)
    if len(groups) > 10:
        ax.plot([], [], " ", label=f"... {len(groups) - 10} more curves not drawn")
    ax.plot([], [], "o", color="0.3", mfc="none", ms=3.5, label="measured in MuJoCo")
    if numerical is not None:
        ax.plot([], [], "x", color="0.3", ms=4, label="numerical path following")
    return bool(solid.all())


def _drive_events(
    ax: Any, top: float, events: list[tuple[float | None, str, str, str, str]]
) -> None:
    """Vertical lines at events on the drive axis: (θ [rad] or None, label, colour, line
    style, text side), each labelled with its angle at height ``top``."""
    for at, what, colour, style, side in events:
        if at is None:
            continue
        ax.axvline(math.degrees(at), color=colour, ls=style, lw=1)
        ax.text(
            math.degrees(at), top, f"{what} {math.degrees(at):.2f}° ", rotation=90, va="top",
            ha=side, fontsize=8, color=colour,
        )  # fmt: skip


def _angle_axis(ax: Any, quantity: str, fold_limit: float | None) -> str:
    """The y axis for fold or dihedral angles (with the ±fold limit); what it shows."""
    if quantity == "dihedral":
        ax.set_ylim(0, 185)
        ax.set_ylabel("interior dihedral angle [deg] (180 = flat)")
        return "dihedral angles"
    ax.set_ylim(-185, 185)
    ax.set_ylabel("fold angle [deg] (FOLD: 0 flat, valley > 0, mountain < 0)")
    if fold_limit is not None:
        lim = math.degrees(fold_limit)
        for sgn in (1, -1):
            ax.axhline(sgn * lim, color="tab:brown", ls=":", lw=1)
        ax.plot([], [], ":", color="tab:brown", label=f"fold limit ±{lim:.2f}° (plate thickness)")
    return "fold angles"


#: The x axis of a crease pattern's plot driven by its fold parameter.
FOLD_PARAMETER_LABEL = "fold parameter (0 flat, 1 at the drive's targets)"

#: A crease-pattern plot draws at most this many creases (the driving ones first, then those
#: with the most distinct motions).
SHEET_CURVES = 12


def sheet_fold_figure(
    path: Path,
    fold_param: Array,
    measured: Array,
    reference: Array,
    crease_names: tuple[str, ...],
    driving: tuple[str, ...],
    *,
    fold_limit: float | None = None,
    title: str = "",
    reference_label: str = "path follower",
    x_label: str = FOLD_PARAMETER_LABEL,
    unchecked: NDArray[np.bool_] | None = None,
    unchecked_label: str = "panels touch: not compared",
) -> None:
    """Fold angles of a simulated crease pattern against the fold parameter: the reference
    (``reference_label``: the path follower, the closed form, the quasi-static solver) as
    lines, MuJoCo's measured values as markers, and below them every sample's largest
    |measured - reference| (PNG).

    Args:
        fold_param: (k,) the drive at each sample (``x_label`` says which: the fold
            parameter commanded, a pivot drive's mean gap [deg]; one that runs down is drawn
            with its axis reversed).
        measured, reference: (k, C) fold angles [rad] (reference NaN where none).
        crease_names, driving: every crease's name and the drive's (driving creases, or
            pivots, which have no curve here).
        unchecked: (k,) samples the cross-check leaves out (the compliant path's percents
            where panels touch: its reference has no contact). They are shaded and labelled
            ``unchecked_label``, and the error panel draws no error there.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    shown, distinct = _distinct_curves(measured, reference, crease_names, driving)
    fig, (ax, ax2) = plt.subplots(
        2, 1, figsize=(9.5, 6.4), sharex=True, gridspec_kw={"height_ratios": [3, 1]}
    )
    cmap = plt.get_cmap("tab10")
    for i, c in enumerate(shown):
        col = cmap(i % 10)
        tag = " (drive)" if crease_names[c] in driving else ""
        ax.plot(fold_param, np.degrees(reference[:, c]), "-", color=col, lw=1.2)
        ax.plot(
            fold_param[:: max(1, len(fold_param) // 40)],
            np.degrees(measured[:: max(1, len(fold_param) // 40), c]),
            "o",
            ms=3,
            color=col,
            label=f"{crease_names[c]}{tag}",
        )
    ax.plot([], [], "-", color="0.3", label=f"{reference_label} (reference)")
    ax.plot([], [], "o", ms=3, color="0.3", label="MuJoCo (measured)")
    if fold_limit is not None:
        for sgn in (1, -1):
            ax.axhline(sgn * math.degrees(fold_limit), color="tab:brown", ls=":", lw=1)
    ax.set_ylim(-185, 185)
    if len(fold_param) > 1 and fold_param[-1] < fold_param[0]:
        ax.invert_xaxis()  # a drive that runs down (a gap closing): folding still runs right
    ax.set_ylabel("fold angle [deg] (FOLD: valley > 0)")
    extra = f" ({len(shown)} of {distinct} distinct motions)" if distinct > len(shown) else ""
    ax.set_title((title or "crease pattern") + extra, fontsize=10)
    ax.grid(alpha=0.3)
    if unchecked is not None and unchecked.any():
        _shade(fold_param, unchecked, (ax, ax2), unchecked_label)
    # Beside the axes: every curve starts at 0 on the left, where a legend inside would sit.
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    _error_panel(ax2, fold_param, angle_dist(measured, reference), x_label, unchecked)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def _distinct_curves(
    measured: Array, reference: Array, crease_names: tuple[str, ...], driving: tuple[str, ...]
) -> tuple[list[int], int]:
    """The creases to draw, at most SHEET_CURVES: the driving ones first, then one per group
    of (nearly) equal reference curves (0.1° at 8 samples); and how many groups there are."""
    ref = np.where(np.isfinite(reference), reference, measured)
    keys: dict[tuple[float, ...], int] = {}
    for c in range(measured.shape[1]):
        keys.setdefault(tuple(np.round(np.degrees(ref[:: max(1, len(ref) // 8), c]), 1)), c)
    order = [crease_names.index(d) for d in driving if d in crease_names]  # pivots: no curve
    order += [c for c in keys.values() if c not in order]
    return order[:SHEET_CURVES], len(keys)


def _error_panel(
    ax: Any, x: Array, diff: Array, x_label: str, unchecked: NDArray[np.bool_] | None
) -> None:
    """Every sample's largest |measured - reference| [deg] on a log axis; ``diff`` (k, C)
    [rad], NaN where there is no reference; none drawn where ``unchecked`` (k,) holds (a gap
    in the line: nothing was compared there)."""
    err = np.maximum(np.degrees(np.where(np.isfinite(diff), diff, 0.0).max(axis=1)), 1e-9)
    if unchecked is not None:
        err = np.where(unchecked, np.nan, err)
    ax.semilogy(x, err, ".-", color="tab:red", lw=1, ms=3)
    ax.set_ylabel("max |error| [deg]")
    ax.set_xlabel(x_label)
    ax.grid(alpha=0.3, which="both")


def _shade(x: Array, mask: NDArray[np.bool_], axes: tuple[Any, ...], label: str) -> None:
    """Shade every run of samples where ``mask`` holds on each of ``axes``, from half way to
    the sample before to half way to the one after; ``label`` on the first axes' first."""
    edges = np.concatenate(([x[0]], 0.5 * (x[1:] + x[:-1]), [x[-1]]))
    step = np.diff(np.concatenate(([0], mask.astype(np.int8), [0])))
    for n, (s, e) in enumerate(
        zip(np.flatnonzero(step == 1), np.flatnonzero(step == -1), strict=True)
    ):
        lo, hi = edges[s], edges[e]
        if hi == lo:  # a single sample at the end: give it a visible width
            lo = lo - 0.01 * float(np.ptp(x) or 1.0)
        for j, a in enumerate(axes):
            a.axvspan(lo, hi, color="0.6", alpha=0.25, lw=0,
                      label=label if j == 0 and n == 0 else None)  # fmt: skip


def strain_figure(
    path: Path, X: Array, tris: NDArray[np.intp], strain: Array, title: str = ""
) -> None:
    """A folded sheet in 3-D, each triangle coloured by the strain at its corners (PNG).

    Args:
        X: (V, 3) node positions [m]; tris: (T, 3) triangles; strain: (V,) vertex strain
            (Origami Simulator's |ℓ/ℓ0 − 1| averaged at each vertex, dimensionless).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import cm, colors
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    fig = plt.figure(figsize=(6.4, 5.2), dpi=110)
    ax = fig.add_subplot(projection="3d")
    face = strain[tris].mean(axis=1)
    top = float(face.max()) if face.size and face.max() > 0 else 1.0
    norm = colors.Normalize(vmin=0.0, vmax=top)
    poly = Poly3DCollection(
        X[tris], facecolors=cm.viridis(norm(face)), edgecolors=(0, 0, 0, 0.25), linewidths=0.3
    )
    ax.add_collection3d(poly)
    lo, hi = X.min(axis=0), X.max(axis=0)
    c, r = 0.5 * (lo + hi), 0.5 * float((hi - lo).max())
    ax.set(xlim=(c[0] - r, c[0] + r), ylim=(c[1] - r, c[1] + r), zlim=(c[2] - r, c[2] + r))
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(elev=28, azim=-60)
    ax.set_axis_off()
    bar = fig.colorbar(cm.ScalarMappable(norm=norm, cmap="viridis"), ax=ax, shrink=0.6, pad=0.02)
    bar.set_label("strain |ℓ/ℓ0 − 1| (vertex mean)")
    ax.set_title(title, fontsize=9)
    fig.savefig(path, bbox_inches="tight")
    plt.close(fig)
