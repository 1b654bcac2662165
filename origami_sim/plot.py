"""The paper's Fig. 6 done right: every dihedral angle against the drive θ.

Analytic lines (closed form on a fine grid) with the simulation's measured values as markers
over them, the geometric interference angle and the first MuJoCo contact marked. For the
nine-plate mechanism the curves are labelled θ1..θ9 as in the paper (equal ones share a line).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from origami_sim.kinematics.forward import forward
from origami_sim.pattern import THETA_FLAT, lattice

Array = NDArray[np.float64]


def _groups(n: int, dihedral: Array) -> list[tuple[str, list[int]]]:
    """Creases whose analytic curves coincide, as (label, crease indices)."""
    cp = lattice(n).crease_pattern
    if n == 3:
        from origami_sim.kinematics.nine_plate import THETA_CREASES

        idx = [cp.crease_index(c) for c in THETA_CREASES]
        return [
            ("θ1 = θ3 = θ4 = θ6 (BJ, BI, CJ, CE)", [idx[0], idx[2], idx[3], idx[5]]),
            ("θ2 = θ5 (BH, CF)", [idx[1], idx[4]]),
            ("θ7 = θ8 (JF, JH)", [idx[6], idx[7]]),
            ("θ9 (JG)", [idx[8]]),
        ]
    out: list[tuple[str, list[int]]] = []
    used: set[int] = set()
    for c in range(cp.n_creases):
        if c in used:
            continue
        same = [
            d
            for d in range(cp.n_creases)
            if d not in used and np.nanmax(np.abs(dihedral[:, d] - dihedral[:, c])) < 1e-9
        ]
        used.update(same)
        names = [cp.crease_names[d] for d in same]
        label = names[0] if len(names) == 1 else f"{names[0]} (+{len(names) - 1} equal)"
        out.append((label, same))
    return out


def fold_angles_figure(
    path: Path,
    n: int,
    pattern: int,
    theta_measured: Array,
    dihedral_measured: Array,
    *,
    interference: float | None,
    contact: float | None,
    lock: float | None = None,
    title: str | None = None,
    numerical: tuple[Array, Array] | None = None,
) -> None:
    """Write the figure to ``path`` (PNG).

    Args:
        theta_measured: (k,) drive angle of each sample [rad].
        dihedral_measured: (k, C) measured interior dihedral angles [rad].
        interference, contact, lock: angles to mark [rad] (None: not marked).
        numerical: optional (θ (j,), dihedral (j, C)) from the path follower, drawn as crosses.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    lo = max(interference or 0.0, lock or 0.0, 0.0)
    grid = np.linspace(THETA_FLAT, lo, 600)
    st = forward(n, pattern, grid)
    groups = _groups(n, st.dihedral)
    fig, ax = plt.subplots(figsize=(7.5, 5.0), dpi=130)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    k = len(theta_measured)
    pick = np.unique(np.linspace(0, k - 1, min(k, 30)).astype(int))
    for i, (label, cs) in enumerate(groups[:10]):
        col = colors[i % len(colors)]
        ax.plot(np.degrees(grid), np.degrees(st.dihedral[:, cs[0]]), color=col, lw=1.6, label=label)
        ax.plot(
            np.degrees(theta_measured[pick]),
            np.degrees(dihedral_measured[pick][:, cs[0]]),
            "o",
            color=col,
            ms=3.5,
            mfc="none",
        )
        if numerical is not None:
            ax.plot(
                np.degrees(numerical[0]), np.degrees(numerical[1][:, cs[0]]), "x", color=col, ms=4
            )
    if len(groups) > 10:
        ax.plot([], [], " ", label=f"... {len(groups) - 10} more curves not drawn")
    ax.plot([], [], "o", color="0.3", mfc="none", ms=3.5, label="measured in MuJoCo")
    if numerical is not None:
        ax.plot([], [], "x", color="0.3", ms=4, label="numerical path following")
    if interference is not None:
        ax.axvline(math.degrees(interference), color="k", ls="--", lw=1)
        ax.text(
            math.degrees(interference),
            183,
            f"interference {math.degrees(interference):.2f}° ",
            rotation=90,
            va="top",
            ha="left",
            fontsize=8,
        )
    if contact is not None:
        ax.axvline(math.degrees(contact), color="tab:red", ls=":", lw=1.2)
        ax.text(
            math.degrees(contact),
            183,
            f"first contact {math.degrees(contact):.2f}° ",
            rotation=90,
            va="top",
            ha="right",
            fontsize=8,
            color="tab:red",
        )
    if lock is not None:
        ax.axvline(math.degrees(lock), color="tab:purple", ls="-.", lw=1)
    ax.set_xlim(60, max(0.0, math.degrees(lo) - 2))
    ax.set_ylim(0, 185)
    ax.set_xlabel("driving angle θ [deg] (60 = flat)")
    ax.set_ylabel("interior dihedral angle [deg] (180 = flat)")
    ax.set_title(title or f"{n * n}-plate mechanism, pattern {pattern}: dihedral angles")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7.5, loc="lower left")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
