"""Rigid folding of any crease pattern: fold-angle kinematics of a sheet of polygonal plates.

The unknowns are the fold angles ρ (C,) of the creases (FOLD sign: valley > 0, seen from the
sheet's +z side). Plates keep their shape by construction; a fold-angle vector is a folded
state of the sheet exactly when every interior vertex closes (Belcastro & Hull; Tachi):

    R_v(ρ) = Π_i Rx(ρ_{c_i}) · Rz(α_i) = I,

the product running counter-clockwise over the creases c_i at v (x along the crease, out from
the vertex) with α_i the sector angle to the next crease; F edges inside a plate add their sector
and no rotation. For a sheet that is a topological disc these conditions are also sufficient:
every loop of plates is a product of loops around interior vertices, so the plate poses placed
from one held plate along a spanning tree agree across every off-tree crease (the loop gap,
:func:`loop_gap`, checks it numerically). Sheets with holes need loop conditions around each
hole and are refused (:func:`rigid_sheet` says so).

* Residual: r_v = vee(R_v - R_vᵀ)/2, 3 rows per interior vertex. Its Jacobian is analytic:
  ∂R_v/∂ρ_i = [ω_i]× R_v with ω_i the crease's axis after the preceding rotations (= ω_i
  itself at a closed vertex), assembled sparse (scipy.sparse).
* DOF = C - rank J (singular values, relative tolerance RANK_RTOL). At the flat state every ω_i
  lies in the plane: the rows about the normal vanish and the flat state is singular, with
  C - 2·V_int first-order motions against C - rank J at a folded state.
* Branch choice (rigid foldability): the flat state is a bifurcation point where every branch
  meets, and first-order motions (tangents) do not tell them apart: a degree-4 vertex has a
  2-dimensional space of them but two 1-dimensional branches. The branch is found instead
  at a small but finite fold, where the exact conditions hold only on real branches: the fold
  angles are written ρ_i = ε·m_i·exp(u_i) with m_i the crease's assigned sign (U creases:
  ρ_i = ε·u_i, either sign), so every M and V crease folds strictly with its assignment, and
  Levenberg-Marquardt solves the closure conditions (the in-plane rows scaled by 1/ε, the
  rows about the normal, second order near flat, by 1/ε²) with the geometric mean of the
  assigned |ρ_i| fixed at ε. A pattern is *rigidly foldable with its assignment* when a
  solution exists with every assigned crease folded (|ρ_i| > 1e-3 of the mean); otherwise
  :class:`NotRigidlyFoldable` names the crease that would have to stay flat or the vertex
  that cannot close. The LM starts from every crease at ε, then from the flat state's
  second-order analysis: a first-order motion t = N₀·a (N₀ the null space at flat) whose
  rows about each vertex normal, Σ_{i<j} t_i t_j (ω_i × ω_j)_z / 2, vanish with every
  assigned crease of its sign (least squares in a; the n = 6 lattice's patterns 6, 12, 19
  and 25 read with their M/V assignment alone are found this way, and no other start found
  them). Where no local solve from flat finds the branch (large sheets mix fold
  angles of order δ and √δ near flat: the n = 15 lattice) and the file gives a folded state
  (``edges_foldAngle`` of every assigned crease, of its sign) that closes, the seed is
  reached from that state instead, down the drive's straight line towards flat
  (:func:`_descend`). Where a crease crosses flat on that way, the seed is reached along a
  curve on the solution set instead, every crease keeping its sign (:func:`_descend_curved`),
  and the drive runs back along that curve through waypoints to the file's state
  (:func:`curve_drive`); where no such curve is found either, the refusal says so.
* Driving: DOF driving creases D (the user's, or the pivot creases of the null space at the
  seed, preferring creases with target angles) move linearly in the fold parameter t,
  ρ_D(t) = t·ρ*_D (or along the waypoints of a curved drive), towards their targets ρ*_D
  (the file's ``edges_foldAngle``, else the seed's direction scaled so that the largest
  reaches 180°); the other creases follow from the closure conditions (Gauss-Newton on the
  sparse normal equations, SuperLU). t = 1 is the target. A producer may drive its pivots
  instead (:func:`pivot_drive`: the gaps between base plates that share a vertex close as
  δ(t) = t·δ*, coupled for the lattice's symmetric drive), and the follower then solves the
  closure and the gaps together; a producer whose M/V labels its branch near flat only (the
  lattice) lets creases pass flat along it (``follow(cross_flat=True)``).
* The range ends at the target, where a crease reaches the plates' fold limit, where two plates
  that share only a vertex meet (the exact sector test of
  :func:`~origami_sim.kinematics.contact.vertex_pair_hits`), where plates that share no
  vertex meet (:func:`distant_intersections`, on sheets of up to DISTANT_MAX_PLATES plates),
  at a lock where the drive cannot advance (the Jacobian of the followers turns singular),
  or where an assigned crease returns to flat (past it the sheet would fold that crease
  against its assignment: the motion of the assignment ends there).


The package, one module per concern (each imports only those before it):

* :mod:`.structure` -- :class:`RigidSheet`, :func:`rigid_sheet`: plates, creases, loops, tree;
* :mod:`.poses` -- plate poses, vertex positions, loop gap, plate interference;
* :mod:`.closure` -- the vertex conditions and their sparse Jacobian;
* :mod:`.mobility` -- null space and DOF;
* :mod:`.pivots` -- base plates that turn about a shared vertex, their gaps and Jacobian;
* :mod:`.drive` -- :class:`Seed`, :class:`SheetDrive`, :class:`SheetPath`, the sign tests;
* :mod:`.newton` -- the closing Gauss-Newton solve with the driving creases held;
* :mod:`.branch` -- :func:`find_branch`: the branch of the M/V assignment at flat;
* :mod:`.drives` -- choosing the drive (default, curved, the user's);
* :mod:`.follow` -- :func:`follow` to the end of the range, :func:`reference_at`.

Every public name is importable from here (``rigid.follow``, ``rigid.rigid_sheet``, ...).

Pure NumPy and SciPy: no mujoco, no gymnasium.
"""

from __future__ import annotations

from origami_sim.kinematics.rigid.branch import CURVE_MIN_STEP, Descent, find_branch
from origami_sim.kinematics.rigid.closure import closure, closure_dense, closure_error, residual
from origami_sim.kinematics.rigid.drive import (
    SEED_EPS,
    SEED_FLAT,
    SEED_SPAN,
    Seed,
    SheetDrive,
    SheetPath,
)
from origami_sim.kinematics.rigid.drives import (
    branch_drive,
    curve_drive,
    curve_seed,
    default_drive,
    pivot_drive,
    user_drive,
)
from origami_sim.kinematics.rigid.follow import (
    END_REASONS,
    MAX_STEP_ANGLE,
    follow,
    motion_basis,
    reference_at,
)
from origami_sim.kinematics.rigid.mobility import (
    DENSE_LIMIT,
    GRAM_FLOOR,
    GRAM_RTOL,
    NULL_MEMO,
    RANK_RTOL,
    dof,
    null_space,
)
from origami_sim.kinematics.rigid.newton import CLOSE_TOL, DENSE_FOLLOW
from origami_sim.kinematics.rigid.pivots import (
    Pivots,
    gap_closing,
    gap_closing_of_poses,
    gap_jacobian,
    sheet_pivots,
)
from origami_sim.kinematics.rigid.poses import (
    DISTANT_MAX_PLATES,
    corner_pair_hits,
    distant_intersections,
    fold_angles_from_positions,
    loop_gap,
    loop_gap_of_poses,
    loop_gaps_of_poses,
    plate_poses,
    positions,
    self_intersections,
    self_intersections_of_poses,
    vertex_copies,
    vertex_copies_of_poses,
)
from origami_sim.kinematics.rigid.structure import NotRigidlyFoldable, RigidSheet, rigid_sheet

__all__ = [
    "CLOSE_TOL",
    "CURVE_MIN_STEP",
    "DENSE_FOLLOW",
    "DENSE_LIMIT",
    "DISTANT_MAX_PLATES",
    "END_REASONS",
    "GRAM_FLOOR",
    "GRAM_RTOL",
    "MAX_STEP_ANGLE",
    "NULL_MEMO",
    "RANK_RTOL",
    "SEED_EPS",
    "SEED_FLAT",
    "SEED_SPAN",
    "Descent",
    "NotRigidlyFoldable",
    "Pivots",
    "RigidSheet",
    "Seed",
    "SheetDrive",
    "SheetPath",
    "branch_drive",
    "closure",
    "closure_dense",
    "closure_error",
    "corner_pair_hits",
    "curve_drive",
    "curve_seed",
    "default_drive",
    "distant_intersections",
    "dof",
    "find_branch",
    "fold_angles_from_positions",
    "follow",
    "gap_closing",
    "gap_closing_of_poses",
    "gap_jacobian",
    "loop_gap",
    "loop_gap_of_poses",
    "loop_gaps_of_poses",
    "motion_basis",
    "null_space",
    "pivot_drive",
    "plate_poses",
    "positions",
    "reference_at",
    "residual",
    "rigid_sheet",
    "self_intersections",
    "self_intersections_of_poses",
    "sheet_pivots",
    "user_drive",
    "vertex_copies",
    "vertex_copies_of_poses",
]
