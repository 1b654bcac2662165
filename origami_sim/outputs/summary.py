"""One summary schema for every run: the lattice, any rigid crease pattern, compliant panels.

``origami-sim simulate --json`` and ``summary.json`` carry every key of :data:`KEYS` in every
run, in this order, so that tables of runs (sweeps, a user's own) have the same columns for
every pattern: a key that does not apply to a run is null (a crease pattern driven by
creases has no pivot gap θ, rigid panels no strain). What each run adds beyond it stays
after them. ``pattern`` stays what it was (the lattice's folding-pattern index, a crease
pattern's title); ``label`` is the human-readable name of every run.
"""

from __future__ import annotations

from typing import Any

#: Every summary's keys, in order.
KEYS: tuple[str, ...] = (
    "status", "failures", "label", "panels", "pattern", "n", "plates", "creases",
    "driving_creases", "drive", "drive_source", "dof", "rigidly_foldable", "seed",
    "stop_reason", "stop_detail",
    "theta_start_deg", "theta_target_deg", "theta_end_deg",
    "fold_start", "fold_target", "fold_end", "fold_reached",
    "contact_theta_deg", "contact_plates", "contacts", "lock_deg", "interference_deg",
    "crease_limit_deg", "range_end_deg", "range_end_fold", "range_end_reason",
    "fold_limit_deg", "max_fold_angle_deg", "reference",
    "max_fold_angle_error_deg", "max_fold_angle_error_per_crease_deg",
    "max_fold_angle_error_vs_path_deg", "reference_twins",
    "max_fold_angle_error_at_measured_gaps_deg", "max_branch_distance_deg", "max_gap_shift_rad",
    "cross_check_tol_deg", "cross_check_passed",
    "max_loop_gap", "max_strain", "mean_strain", "max_face_strain", "mean_face_strain",
    "gravity_to_servo_stiffness",
    "steps", "sim_time_s", "wall_s", "steps_per_s", "real_time_factor", "timing_s",
    "frames_off_branch", "video", "out", "files",
)  # fmt: skip


def complete(summary: dict[str, Any], label: str, panels: str = "rigid") -> dict[str, Any]:
    """``summary`` with every key of :data:`KEYS` (null where the run has none), in order,
    then its own further keys; ``label`` and ``panels`` set."""
    out: dict[str, Any] = {k: summary.get(k) for k in KEYS}
    out["label"], out["panels"] = label, panels
    out.update({k: v for k, v in summary.items() if k not in out})
    return out
