"""Fold a mechanism in MuJoCo under a driving schedule and measure it against the kinematics.

:func:`simulate` starts from the model's ``home`` keyframe, moves the drive target along a
quasi-static ramp to ``theta_end`` and, every ``sample_every`` steps, measures from the body
poses alone (not from joint coordinates):

* every crease's fold angle, tree hinges and loop-closing creases alike, from the two plates'
  normals and the crease direction (the FOLD convention of the kinematics);
* the pivot gaps actually reached (the driving angles);
* the loop-closure gap: the largest distance between two plates' copies of one vertex.

It stops (:data:`STOP_REASONS`) at the target ("target"); at the first plate-plate contact
("contact", θ reported); when the drive stalls behind its target or passes the end of its
branch ("lock"); when its servo is still closing in on the target a second after the ramp
("unsettled"); when the measured fold angles are no longer those of any state of the
branch ("left_branch"); when a crease reaches the plates' fold limit ("crease_limit": the
bevelled plates meet face to face; MuJoCo's joint limits hold the tree creases there, the loop
creases are watched here); when two plates that share only a vertex intersect away from it
("self_intersection", which MuJoCo cannot see since their solids touch at the vertex); or on
divergence ("diverged": a MuJoCo warning, a non-finite state, loops come apart). The
cross-check evaluates the closed-form kinematics at the drive angles actually reached (or,
where that is ill conditioned, at the best-fitting drive within the measurement's own
uncertainty of them: :func:`origami_sim.kinematics.lattice.compare.error_within_uncertainty`) and
reports the largest |fold-angle error| per crease.

The loop and its stop policy are :func:`origami_sim.sim.stepping.fold_loop`, shared with the
simulation of any crease pattern (:mod:`origami_sim.sim.sheet`); this module gives it the
lattice's Watch (samples, intersections, the closed-form branch check) and assembles the result.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import mujoco
import numpy as np
from numpy.typing import NDArray

from origami_sim.errors import OrigamiError
from origami_sim.kinematics.contact import VertexPairs, vertex_pair_hits
from origami_sim.kinematics.geometry import cross, dot
from origami_sim.kinematics.lattice.compare import distance_to_branch, error_within_uncertainty
from origami_sim.kinematics.lattice.forward import forward
from origami_sim.model.description import ModelDescription, from_lattice
from origami_sim.model.mjcf import Layout, Physical, compile_model, holding_ctrl, state_qpos
from origami_sim.patterns import names
from origami_sim.patterns.triangulated import CreasePattern
from origami_sim.patterns.trilattice import Drive, check_drive, check_n, check_pattern

# The loop, its stop policy and constants are shared with every simulation (stepping.py).
from origami_sim.sim.stepping import (
    CREASE_LIMIT_TOL,
    LOCK_LAG,
    LOCK_SPEED,
    LOCK_TIME,
    LOOP_DIVERGED,
    SETTLE_MAX,
    SETTLE_SPEED,
    SETTLE_TOL,
    STOP_REASONS,
    CheckSkip,
    LoopEnd,
    Ramp,
    Sample,
    StopReason,
    Timing,
    fold_loop,
    positive,
)

Array = NDArray[np.float64]
__all__ = [
    "CREASE_LIMIT_TOL",
    "LOCK_LAG",
    "LOCK_SPEED",
    "LOCK_TIME",
    "LOOP_DIVERGED",
    "SETTLE_MAX",
    "SETTLE_SPEED",
    "SETTLE_TOL",
    "STOP_REASONS",
    "Measured",
    "Probe",
    "SimResult",
    "StopReason",
    "simulate",
]

#: Samples closer than this above a lock are left out of the error maximum [rad].
LOCK_MARGIN = math.radians(0.2)
#: The cross-check passes if every crease stays within this of the closed form [rad] (the CI
#: floor; the defaults reach ~0.01° for n <= 5, see scripts/benchmark.py).
CROSS_CHECK_TOL = math.radians(0.1)
#: A sample farther than this from the closed form at its own gaps is off the branch [rad].
BRANCH_TOL = math.radians(2.0)
#: At most this many samples in a row skip the closed-form branch check (_LatticeWatch).
SKIP_MAX = 3
#: The step along the ramp over which :func:`gravity_stiffness` differentiates the hold [rad].
GRAVITY_PROBE_STEP = math.radians(0.01)
#: The default target stops this far above a lock [rad]: past it the branch does not exist,
#: and states there would contradict the pattern's assignment.
LOCK_STOP_MARGIN = math.radians(0.2)
#: ... and this far past a range end where plates meet, so the run ends at the meeting [rad].
DEFAULT_OVERSHOOT = math.radians(0.5)


@dataclass(frozen=True)
class Measured:
    """Measurements at k samples.

    Attributes:
        time: (k,) [s].
        ctrl: (k, U) actuator targets [rad].
        gaps: (k, P) pivot gaps from the body poses [rad].
        fold: (k, C) fold angles from the body poses [rad].
        loop_gap: (k,) largest vertex mismatch between plates [plate sides].
        ncontact: (k,) plate-plate contacts.
    """

    time: Array
    ctrl: Array
    gaps: Array
    fold: Array
    loop_gap: Array
    ncontact: NDArray[np.int_]


@dataclass
class SimResult:
    """A simulated fold, measured and cross-checked.

    ``analytic`` holds the closed-form fold angles at the measured gaps, ``error`` the wrapped
    difference; ``max_error_per_crease`` the largest |error| per crease [rad] over the run.
    """

    n: int
    pattern: int
    drive: Drive
    theta_start: float
    theta_end: float
    theta_target: float
    stop_reason: StopReason
    stop_detail: str
    contact_theta: float | None
    contact_plates: tuple[str, str] | None
    measured: Measured
    analytic: Array
    error: Array
    max_error_per_crease: Array
    max_loop_gap: float
    max_branch_distance: float
    steps: int
    wall_s: float
    sim_time: float
    crease_names: tuple[str, ...]
    pattern_description: CreasePattern = field(repr=False)
    mv: NDArray[np.int8] = field(repr=False)
    #: (k, V, 3) vertex positions at every sample [plate sides].
    vertex_positions: Array = field(repr=False)
    #: (F, 3, 3) every plate's corners at the end [plate sides].
    final_plate_vertices: Array = field(repr=False)
    xml: str = field(repr=False, default="")
    #: The plates' fold limit [rad] and the pattern's range end under it [rad].
    fold_limit: float = math.pi
    range_end: float = 0.0
    #: The largest shift of the gaps the cross-check used [rad] (within the measurement's own
    #: uncertainty; see origami_sim.kinematics.lattice.compare), and the largest error at the
    #: measured gaps themselves [rad].
    max_gap_shift: float = 0.0
    max_error_at_measured_gaps: float = 0.0
    #: :func:`gravity_stiffness` at home (NaN without gravity): the hold is unstable >= 1.
    gravity_stiffness: float = float("nan")

    @property
    def max_fold_angle_error(self) -> float:
        return float(self.max_error_per_crease.max()) if self.max_error_per_crease.size else 0.0

    def summary(self) -> dict[str, Any]:
        """The ``origami-sim simulate --json`` object."""
        deg = math.degrees
        return {
            "n": self.n,
            "plates": self.n * self.n,
            "pattern": self.pattern,
            "drive": self.drive,
            "theta_start_deg": deg(self.theta_start),
            "theta_end_deg": deg(self.theta_end),
            "theta_target_deg": deg(self.theta_target),
            "stop_reason": self.stop_reason,
            "stop_detail": self.stop_detail,
            "contact_theta_deg": None if self.contact_theta is None else deg(self.contact_theta),
            "contact_plates": None if self.contact_plates is None else list(self.contact_plates),
            "reference": "closed form",
            "max_fold_angle_error_deg": _finite_or_none(deg(self.max_fold_angle_error)),
            "max_fold_angle_error_per_crease_deg": {
                c: _finite_or_none(deg(float(e)))
                for c, e in zip(self.crease_names, self.max_error_per_crease, strict=True)
            },
            "max_fold_angle_error_at_measured_gaps_deg": _finite_or_none(
                deg(self.max_error_at_measured_gaps)
            ),
            "max_gap_shift_rad": self.max_gap_shift,
            "gravity_to_servo_stiffness": _finite_or_none(self.gravity_stiffness),
            "max_loop_gap": self.max_loop_gap,
            "max_branch_distance_deg": _finite_or_none(math.degrees(self.max_branch_distance)),
            "fold_limit_deg": deg(self.fold_limit),
            "range_end_deg": deg(self.range_end),
            "steps": self.steps,
            "sim_time_s": self.sim_time,
            "wall_s": self.wall_s,
            "steps_per_s": self.steps / self.wall_s if self.wall_s > 0 else None,
        }


def _finite_or_none(x: float) -> float | None:
    """JSON has no NaN or infinity: report those as null."""
    return x if math.isfinite(x) else None


class Probe:
    """Reads the measured quantities of :class:`Measured` from an MjData, by body poses."""

    def __init__(
        self, model: mujoco.MjModel, desc: ModelDescription, layout: Layout, side: float
    ) -> None:
        self.desc, self.layout, self.side = desc, layout, side
        self.body_ids = np.array([model.body(b).id for b in layout.bodies])
        cp = desc.pattern
        self.cf = cp.crease_faces
        # Crease ends (a, b) as corner indices within the left plate.
        faces = cp.faces
        self.corner = np.array(
            [
                [list(faces[f1]).index(a), list(faces[f1]).index(b)]
                for (a, b), (f1, _) in zip(cp.creases, cp.crease_faces, strict=True)
            ],
            dtype=np.intp,
        ).reshape(-1, 2)
        # Unit crease directions a -> b in their left plate's body frame (fold_rates).
        local = layout.local_vertices[self.cf[:, 0]]  # (C, 3, 3)
        c = np.arange(self.cf.shape[0])
        d = local[c, self.corner[:, 1]] - local[c, self.corner[:, 0]]
        self._crease_dir = d / np.linalg.norm(d, axis=1, keepdims=True)
        # Each vertex's copies: (plate, corner) pairs.
        copies: list[list[tuple[int, int]]] = [[] for _ in range(cp.n_vertices)]
        for f, tri in enumerate(faces.tolist()):
            for j, v in enumerate(tri):
                copies[v].append((f, j))
        pairs = [(c[0], c[i]) for c in copies for i in range(1, len(c))]
        self.copy_a = np.array([p[0] for p in pairs], dtype=np.intp).reshape(-1, 2)
        self.copy_b = np.array([p[1] for p in pairs], dtype=np.intp).reshape(-1, 2)
        piv = desc.pivots

        def corner_of(f: int, v: int) -> int:
            return list(faces[f]).index(v)

        self.vertex_pairs = VertexPairs.of(cp)
        self.piv = np.array(
            [
                [
                    p.left,
                    corner_of(p.left, p.vertex),
                    corner_of(p.left, p.a),
                    p.right,
                    corner_of(p.right, p.vertex),
                    corner_of(p.right, p.b),
                ]
                for p in piv
            ],
            dtype=np.intp,
        ).reshape(-1, 6)

    def vertices(self, xpos: Array, xmat: Array) -> Array:
        """(..., F, 3, 3) every plate's corners in the world, in plate sides."""
        R = xmat.reshape(*xmat.shape[:-1], 3, 3)
        loc = self.layout.local_vertices  # (F, 3, 3)
        return (xpos[..., None, :] + loc @ np.swapaxes(R, -1, -2)) / self.side

    def vertex_positions(self, xpos: Array, xmat: Array) -> Array:
        """(..., V, 3) vertex positions [plate sides], averaged over the plates that share one."""
        return self.vertex_mean(self.vertices(xpos, xmat))

    def vertex_mean(self, P: Array) -> Array:
        """(..., V, 3) vertex positions from plate corners P (..., F, 3, 3) [plate sides]: each
        vertex the mean of its copies."""
        return np.asarray(self._mean_of_copies @ P.reshape(*P.shape[:-3], -1, 3))

    @cached_property
    def _mean_of_copies(self) -> Array:
        """(V, 3F) the average over each vertex's copies (plate corners), as one product."""
        faces = self.desc.pattern.faces
        A = np.zeros((self.desc.pattern.n_vertices, faces.size))
        A[faces.reshape(-1), np.arange(faces.size)] = 1.0
        return A / A.sum(axis=1, keepdims=True)

    def fold_rates(self, xpos: Array, xmat: Array, cvel: Array) -> Array:
        """(..., C) fold-angle velocities [rad/s] from body poses (..., F, 3|9) and MuJoCo's
        cvel (..., F, 6).

        A crease folds at the relative angular velocity of its two plates about its axis:
        (ω_left - ω_right)·ê, with ê the crease direction a -> b.
        """
        w = cvel[..., :3]  # angular velocity, world axes
        left = xmat[..., self.cf[:, 0], :]
        R = left.reshape(*left.shape[:-1], 3, 3)  # the left plates' orientations
        e = (R @ self._crease_dir[:, :, None])[..., 0]  # unit crease directions, world axes
        return dot(w[..., self.cf[:, 0], :] - w[..., self.cf[:, 1], :], e)

    def intersecting(
        self, xpos: Array, xmat: Array, plates: Array | None = None
    ) -> list[tuple[int, int]]:
        """Plate pairs that share only a vertex and intersect away from it (mid-planes)
        (from their :meth:`vertices`, where the caller has them already)."""
        P = self.vertices(xpos, xmat) if plates is None else plates
        hits = vertex_pair_hits(P, self.vertex_pairs)
        return [tuple(p) for p in self.vertex_pairs.pairs[hits].tolist()]

    def measure(
        self, xpos: Array, xmat: Array, plates: Array | None = None
    ) -> tuple[Array, Array, Array]:
        """Fold angles (..., C), gaps (..., P), loop gap (...) from body poses (..., F, 3|9)
        (and their :meth:`vertices`, where the caller has them already)."""
        P = self.vertices(xpos, xmat) if plates is None else plates
        R = xmat.reshape(*xmat.shape[:-1], 3, 3)
        normal = R[..., :, 2]  # body z = plate normal (frames are world-parallel when flat)
        n1, n2 = normal[..., self.cf[:, 0], :], normal[..., self.cf[:, 1], :]
        left = P[..., self.cf[:, 0], :, :]
        ia = self.corner[:, 0]
        ib = self.corner[:, 1]
        c = np.arange(len(ia))
        e = left[..., c, ib, :] - left[..., c, ia, :]
        # Explicit components (geometry.cross, dot): this runs on every env step.
        sin = dot(cross(n2, n1), e)
        cos = dot(n1, n2) * np.sqrt(dot(e, e))
        fold = np.arctan2(sin, cos)
        pv = self.piv
        apex_l = P[..., pv[:, 0], pv[:, 1], :]
        u = P[..., pv[:, 0], pv[:, 2], :] - apex_l
        v = P[..., pv[:, 3], pv[:, 5], :] - P[..., pv[:, 3], pv[:, 4], :]
        uv = cross(u, v)
        gaps = np.arctan2(np.sqrt(dot(uv, uv)), dot(u, v))
        if self.copy_a.size:
            d = (
                P[..., self.copy_a[:, 0], self.copy_a[:, 1], :]
                - P[..., self.copy_b[:, 0], self.copy_b[:, 1], :]
            )
            loop = np.sqrt(dot(d, d)).max(axis=-1)
        else:
            loop = np.zeros(P.shape[:-3])
        return fold, gaps, loop


def quasi_static_rate(n: int) -> float:
    """Default ramp speed of the drive [rad/s]: 30°/s up to n = 5, then 30°/s · 5/n.

    A larger sheet is a longer chain of soft loops with lower modes; keeping rate · n fixed
    keeps the ramp slow against them (measured: n = 20 left its branch at 30°/s and folded to
    contact at ~7°/s; scripts/benchmark.py).
    """
    return math.radians(30.0) * min(1.0, 5.0 / n)


def _off_branch(
    n: int, pattern: int, fold: Array, gaps: Array, loop: float
) -> tuple[StopReason, str] | None:
    """Why a measured state is no longer on the pattern's branch ("lock": past its end;
    "left_branch": on another one), or None if it is on it."""
    return _branch_check(n, pattern, fold, gaps, loop)[0]


def _branch_check(
    n: int, pattern: int, fold: Array, gaps: Array, loop: float
) -> tuple[tuple[StopReason, str] | None, float]:
    """:func:`_off_branch` and an upper bound of the state's distance to the branch [rad]
    (inf where the closed form has no state at the measured gaps)."""
    theta = math.degrees(float(gaps.mean()))
    # Only "within BRANCH_TOL?" is asked here: the fit of the gaps stops at the first fit
    # within it, which is the closed form at the measured gaps themselves where that is close
    # enough (its first evaluation), and at n = 20 near flat, where the error there is ~3°,
    # the second of its four iterations (each P + 1 closed-form evaluations, ~10 ms at n = 20:
    # the full fit at every sample took a third of the fold loop's time).
    dist = distance_to_branch(n, pattern, gaps, fold, enough=BRANCH_TOL)
    if not np.isfinite(dist):
        if forward(n, pattern, np.array([gaps.mean()])).exists[0]:
            # Not a lock: the symmetric drive at the same mean has a state. Near flat on a
            # large lattice the branch exists only in a sliver around the symmetric drive
            # (n = 20, θ = 59.95°: margins move by ~1 per 1e-6 rad of one gap), and the
            # servos' spread puts the measured gaps outside it, so the closed form cannot
            # be compared here.
            spread = float(gaps.max() - gaps.min())
            return (
                "left_branch",
                f"the measured pivot gaps (mean θ ≈ {theta:.2f}°, spread {spread:.1e} rad) "
                "have no state on the branch though their mean is inside its range: the "
                "closed form is too ill conditioned here to cross-check (large n near flat)",
            ), dist
        return ("lock", f"the drive passed the end of the branch at θ ≈ {theta:.2f}°"), dist
    if dist > BRANCH_TOL:
        return (
            "left_branch",
            f"the mechanism left its branch at θ ≈ {theta:.2f}° (fold angles "
            f"{math.degrees(dist):.1f}° from any state of it, loop gap {float(loop):.1e})",
        ), dist
    return None, dist


class _LatticeWatch:
    """The n² lattice for the fold loop: samples (fold angles, pivot gaps, loop gap) from body
    poses, vertex-pair intersections, and the branch check against the closed form."""

    def __init__(self, n: int, pattern: int, probe: Probe, desc: ModelDescription) -> None:
        self.n, self.pattern, self.probe = n, pattern, probe
        self.crease_names = desc.pattern.crease_names
        self.plate_names = desc.pattern.face_names
        self._skip = CheckSkip(BRANCH_TOL, SKIP_MAX)
        self._plates: tuple[Array, Array, Array] | None = None

    def sample(self, xpos: Array, xmat: Array) -> Sample:
        # The loop asks for the same state's intersections next: its plates' corners kept.
        P = self.probe.vertices(xpos, xmat)
        self._plates = (xpos, xmat, P)
        fold, gaps, loop = self.probe.measure(xpos, xmat, P)
        return Sample(fold, gaps, float(loop))

    def intersecting(self, xpos: Array, xmat: Array) -> tuple[int, int] | None:
        kept = self._plates
        if kept is not None and kept[0] is xpos and kept[1] is xmat:
            P = kept[2]
        else:
            P = self.probe.vertices(xpos, xmat)
        hit = self.probe.intersecting(xpos, xmat, P)
        return (int(hit[0][0]), int(hit[0][1])) if hit else None

    def off_branch(self, s: Sample) -> tuple[StopReason, str] | None:
        # The closed-form check waits where the distance bound allows (CheckSkip).
        if self._skip.may_wait(s.fold):
            return None
        off, dist = _branch_check(self.n, self.pattern, s.fold, s.drive, s.loop)
        self._skip.checked(s.fold, dist)
        return off

    def where(self, s: Sample) -> str:
        return f"θ ≈ {math.degrees(float(s.drive.mean())):.2f}°"


def _theta_end(desc: ModelDescription, theta_end: float | None) -> float:
    """The run's target drive [rad]: the given one, checked, or by default just above a lock
    (past it there is no state of the branch), else just past where plates meet (so the run
    ends at the meeting); never nearer flat than home."""
    lo, _ = desc.gap_range
    home_theta = float(np.mean(desc.home_gaps))
    if theta_end is None:
        at_lock = desc.lock is not None and desc.lock >= lo
        # Where the whole motion is shorter than a few margins (large n locking near flat), a
        # quarter of what is left, so the run still moves.
        margin = min(LOCK_STOP_MARGIN, 0.25 * max(home_theta - lo, 0.0))
        theta_end = lo + margin if at_lock else max(lo - DEFAULT_OVERSHOOT, 0.0)
        theta_end = min(theta_end, home_theta)
    theta_end = float(theta_end)
    if not (math.isfinite(theta_end) and 0.0 <= theta_end <= home_theta + 1e-12):
        raise OrigamiError(
            f"theta_end must be in [0, {math.degrees(home_theta):.2f}] degrees (the run starts "
            f"folded at {math.degrees(home_theta):.2f}°; nearer flat the sheet is at a "
            f"bifurcation point), got {math.degrees(theta_end):g}"
        )
    return theta_end


def _goal(
    desc: ModelDescription, drive: Drive, theta_end: float, gaps_end: Array | None, nu: int
) -> Array:
    """(nu,) the servo targets at the end of the ramp [rad]: θ_end, or the free drive's gaps."""
    if drive == "symmetric" or gaps_end is None:
        return np.full(nu, theta_end)
    goal = np.asarray(gaps_end, float)
    if goal.shape != (nu,) or not np.isfinite(goal).all():
        raise OrigamiError(
            f"gaps_end needs {nu} finite values for n = {nu + 1}, got {goal.tolist()}"
        )
    if ((goal < 0) | (goal > desc.home_gaps + 1e-12)).any():
        raise OrigamiError(
            "gaps_end values must be in [0, home gap] = [0, "
            f"{math.degrees(float(desc.home_gaps.min())):.2f}] degrees"
        )
    return goal


def gravity_stiffness(
    model: mujoco.MjModel,
    layout: Layout,
    desc: ModelDescription,
    n: int,
    pattern: int,
    drive: Drive,
    start: Array,
    goal: Array,
    hold: Array,
) -> float:
    """How much faster the sheet's weight loads the drive than the servos resist, at home:
    max over the actuators of -d(hold)/dq along the ramp's first step (dimensionless).

    The servo holds q against gravity with the offset h(q) = τ(q)/kp (τ the torque the
    weight needs there). A small move δ from the hold leaves the servo's torque kp·(h - δ)
    against the kp·(h + h'·δ) the weight then needs: the net restoring torque is
    -kp·(1 + h')·δ, so the hold is stable only if -h'(q) < 1. Near flat on a large lattice
    the plates' heights go as √(π/3 - θ), the weight's torque on θ grows steeply towards
    flat, and kp is capped by the timestep (SERVO_STEP_CAP): there -h' reaches 2 (n = 10,
    pattern 0) to 13 (n = 12) and the sheet falls flat or stalls (tests/test_sim.py). NaN
    where no step is possible.
    """
    u = goal - start
    span = float(np.abs(u).max(initial=0.0))
    if span <= 0:
        return float("nan")
    home = float(np.mean(desc.home_gaps))
    lo = float(desc.gap_range[0])
    step = min(GRAVITY_PROBE_STEP, 0.05 * max(home - lo, 0.0), span)
    if step <= 0:
        return float("nan")
    q = start + u * (step / span)
    st = forward(n, pattern, q[None, :] if drive == "free" else q[:1], drive)
    if not st.exists[0]:
        return float("nan")
    h = holding_ctrl(model, layout, state_qpos(model, layout, desc, st.positions[0], st.gaps[0]))
    moved = np.abs(q - start) > 0.5 * step
    if not moved.any():
        return float("nan")
    return float(np.max(-(h - hold)[moved] / (q - start)[moved]))


def _unstable_hold(detail: str, stiff: float, home: float, now: float) -> str:
    """The stop's sentence where gravity out-stiffs the servo at home (gravity_stiffness >= 1):
    why, and what to change."""
    deg = math.degrees
    fell = None
    if now > home + math.radians(0.01):  # it went back towards flat, against the drive
        fell = f"θ {deg(home):.2f}° -> {deg(now):.2f}°"
    return unstable_hold(detail, stiff, fell)


def unstable_hold(
    detail: str,
    stiff: float,
    fell_back: str | None,
    remedies: str = "--no-gravity, lighter plates or a pattern that starts farther from flat",
) -> str:
    """The stop's sentence where gravity out-stiffs the servos at home (a gravity stiffness
    >= 1): why, and what to change; ``fell_back``: how the drive went back towards flat, if it
    did ("θ 58.00° -> 59.90°")."""
    if fell_back is not None:
        detail = f"the sheet fell back towards flat ({fell_back})"
    return (
        f"{detail}; under gravity the hold near home is unstable: the sheet's weight loads "
        f"the drive {stiff:.1f}x faster per radian than the servo's stiffness resists (the "
        f"servo is capped by the timestep): try {remedies}"
    )


def _cross_check(
    n: int, pattern: int, desc: ModelDescription, gaps: Array, fold: Array, loop: Array
) -> tuple[Array, Array, Array, float, float, float]:
    """The closed form at the measured gaps, within their uncertainty (k, C), the error (k,
    C), its largest |value| per crease (C,), the largest distance to the branch, the largest
    gap shift used and the largest error at the measured gaps themselves [rad]."""
    analytic, err, shift, at_measured = error_within_uncertainty(
        n, pattern, gaps, fold, loop, refit_above=0.1 * CROSS_CHECK_TOL
    )
    ok = np.isfinite(analytic).all(axis=1)
    # At a lock fold angles go as √(θ - lock): within LOCK_MARGIN of it the error at the
    # measured drive is ill conditioned (0.5° within 0.01°, n = 6), so the maximum leaves
    # those samples out; they stay in `error` for whoever wants them.
    if desc.lock is not None:
        ok &= gaps.min(axis=1) > desc.lock + LOCK_MARGIN
    per_crease = np.abs(err[ok]).max(axis=0) if ok.any() else np.full(fold.shape[1], np.nan)
    centre = float(at_measured[ok].max()) if ok.any() else float("nan")
    # Distance to the branch at up to 50 samples spread over the run (it costs n FK calls).
    k = len(gaps)
    picks = np.unique(np.linspace(0, k - 1, min(k, 50)).astype(int))
    branch = max(distance_to_branch(n, pattern, gaps[i], fold[i]) for i in picks)
    return analytic, err, per_crease, float(branch), float(shift[ok].max(initial=0.0)), centre


def _lattice_ramp(
    mech: tuple[int, int, Drive],
    desc: ModelDescription,
    model: mujoco.MjModel,
    layout: Layout,
    data: mujoco.MjData,
    theta_end: float,
    gaps_end: Array | None,
    rate: float | None,
    duration: float | None,
    settle: float,
) -> Ramp:
    """The servo targets from home (``data`` at its home key) to the goal gaps; the control adds
    the home key's gravity-holding offset, moving to the goal state's where the closed form has
    one, so that the servo lags only by what the load changes on the way."""
    n, pattern, drive = mech
    act_jnt = [int(model.actuator(a).trnid[0]) for a in layout.actuators]
    start = np.array(data.qpos[model.jnt_qposadr[act_jnt]], dtype=float)
    hold = np.array(data.ctrl, dtype=float) - start
    goal = _goal(desc, drive, theta_end, gaps_end, model.nu)
    hold_goal = hold
    st_goal = forward(n, pattern, goal[None, :] if drive == "free" else goal[:1], drive)
    if st_goal.exists[0]:
        q_goal = state_qpos(model, layout, desc, st_goal.positions[0], st_goal.gaps[0])
        hold_goal = holding_ctrl(model, layout, q_goal)
    span = float(np.abs(goal - start).max())
    rate = quasi_static_rate(n) if rate is None else rate
    dt = float(model.opt.timestep)
    ramp = duration if duration is not None else max(span / rate, 10 * dt)
    return Ramp(start, goal, hold, hold_goal, ramp, settle)


def simulate(
    n: int,
    pattern: int = 0,
    drive: Drive = "symmetric",
    *,
    theta_end: float | None = None,
    gaps_end: Array | None = None,
    rate: float | None = None,
    duration: float | None = None,
    settle: float = 0.1,
    phys: Physical | None = None,
    sample_dt: float = 0.005,
    stop_on_contact: bool = True,
    qvel_noise: float = 0.0,
    rng: np.random.Generator | None = None,
    on_sample: Callable[[mujoco.MjModel, mujoco.MjData], None] | None = None,
) -> SimResult:
    """Fold the n²-plate mechanism from home towards ``theta_end`` and cross-check it.

    Args:
        n, pattern, drive: the mechanism.
        theta_end: target drive angle [rad] in [0, θ_home] (symmetric; default: 0.5° past the
            pattern's range end, so the run ends where the plates meet, or 0.2° above it where
            the range ends at a lock). The run starts at
            home, θ_home = 58° (2° folded): targets nearer the flat state, a bifurcation
            point, are refused. Below the range end it stops where the motion ends.
        gaps_end: (n-1,) target gaps [rad] for the free drive (default all ``theta_end``).
        rate: ramp speed of the drive target [rad/s] > 0; default :func:`quasi_static_rate`.
        duration: ramp time [s] > 0 (overrides ``rate``).
        settle: time held at the target at the end [s] >= 0.
        phys: physical parameters.
        sample_dt: measure (and check the branch) every this much simulated time [s] > 0.
        stop_on_contact: stop at the first plate-plate contact.
        qvel_noise: std of a Gaussian perturbation of the initial joint velocities [rad/s]
            (reset noise) >= 0, drawn from ``rng``; 0 (default) starts exactly at rest.
        rng: random generator for ``qvel_noise`` (default: seed 0).
        on_sample: called with (model, data) at each sample (rendering hooks in here).
    """
    n = check_n(n)
    pattern = check_pattern(n, pattern)
    drive = check_drive(drive)
    if n < 2:
        raise OrigamiError("a single plate (n = 1) has no drive to simulate; plates must be >= 4")
    timing = Timing.checked(rate, duration, settle, sample_dt)
    qvel_noise = positive("qvel_noise", qvel_noise, allow_zero=True)
    if phys is not None and not isinstance(phys, Physical):
        raise OrigamiError(f"phys must be a Physical, got {type(phys).__name__}")
    phys = (phys or Physical()).resolve(n * n)
    desc = from_lattice(n, pattern, drive, fold_limit=phys.fold_limit)
    theta_end = _theta_end(desc, theta_end)
    # The servo must be able to command the requested end even below the range (a lock test).
    spec, model, layout = compile_model(desc, phys, ctrl_min=theta_end)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key(names.HOME_KEY).id)
    if qvel_noise > 0:
        gen = rng if rng is not None else np.random.default_rng(0)
        data.qvel[:] = gen.normal(0.0, qvel_noise, model.nv)
    mujoco.mj_forward(model, data)
    probe = Probe(model, desc, layout, phys.side)
    ramp = _lattice_ramp(
        (n, pattern, drive), desc, model, layout, data, theta_end, gaps_end, timing.rate,
        timing.duration, timing.settle,
    )  # fmt: skip
    stiff = (
        gravity_stiffness(model, layout, desc, n, pattern, drive, ramp.start, ramp.goal, ramp.hold)
        if phys.gravity
        else float("nan")
    )
    rec = _LatticeRecord(model, data, probe.body_ids, on_sample)
    end = fold_loop(
        model, data, probe.body_ids, _LatticeWatch(n, pattern, probe, desc), ramp,
        fold_limit=phys.fold_limit, sample_dt=timing.sample_dt, record=rec.add,
        stop_on_contact=stop_on_contact,
    )  # fmt: skip
    return _lattice_result((n, pattern, drive), desc, phys, probe, rec, end, ramp, stiff, spec)


class _LatticeRecord:
    """What a lattice run keeps at each sample: time, servo targets, the plates' body poses
    and contacts (measured from the poses after the loop, in one batch)."""

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        body_ids: NDArray[np.intp],
        on_sample: Callable[[mujoco.MjModel, mujoco.MjData], None] | None,
    ) -> None:
        self.model, self.data, self.ids, self.on_sample = model, data, body_ids, on_sample
        self.ts: list[float] = []
        self.ctrls: list[Array] = []
        self.xposs: list[Array] = []
        self.xmats: list[Array] = []
        self.ncons: list[int] = []

    def add(self) -> None:
        d = self.data
        self.ts.append(float(d.time))
        self.ctrls.append(d.ctrl.copy())
        self.xposs.append(d.xpos[self.ids].copy())
        self.xmats.append(d.xmat[self.ids].copy())
        self.ncons.append(int(d.ncon))
        if self.on_sample is not None:
            self.on_sample(self.model, d)


def _lattice_result(
    mech: tuple[int, int, Drive],
    desc: ModelDescription,
    phys: Physical,
    probe: Probe,
    rec: _LatticeRecord,
    end: LoopEnd,
    ramp: Ramp,
    stiff: float,
    spec: mujoco.MjSpec,
) -> SimResult:
    """The run measured from its recorded poses and cross-checked against the closed form."""
    n, pattern, drive = mech
    detail = end.detail
    xpos, xmat = np.array(rec.xposs), np.array(rec.xmats)
    fold, gaps, loop = probe.measure(xpos, xmat)
    if stiff >= 1.0 and end.stop in ("lock", "unsettled", "left_branch"):
        detail = _unstable_hold(detail, stiff, float(gaps[0].mean()), float(gaps[-1].mean()))
    meas = Measured(
        time=np.array(rec.ts), ctrl=np.array(rec.ctrls), gaps=gaps, fold=fold, loop_gap=loop,
        ncontact=np.array(rec.ncons),
    )  # fmt: skip
    analytic, err, per_crease, branch, shift, centre = _cross_check(
        n, pattern, desc, gaps, fold, loop
    )
    return SimResult(
        n=n,
        pattern=pattern,
        drive=drive,
        theta_start=float(gaps[0].mean()),
        theta_end=float(gaps[-1].mean()),
        theta_target=float(ramp.goal.mean()),
        stop_reason=end.stop,
        stop_detail=detail,
        contact_theta=None if end.contact_drive is None else float(np.mean(end.contact_drive)),
        contact_plates=end.contact_names(desc.pattern.face_names),
        measured=meas,
        analytic=analytic,
        error=err,
        max_error_per_crease=per_crease,
        max_loop_gap=float(loop.max()),
        max_branch_distance=float(branch),
        steps=end.steps,
        wall_s=end.wall_s,
        sim_time=float(rec.data.time),
        crease_names=desc.pattern.crease_names,
        xml=spec.to_xml(),
        pattern_description=desc.pattern,
        mv=desc.mv,
        vertex_positions=probe.vertex_positions(xpos, xmat),
        final_plate_vertices=probe.vertices(xpos[-1], xmat[-1]),
        fold_limit=phys.fold_limit,
        range_end=desc.gap_range[0],
        max_gap_shift=shift,
        max_error_at_measured_gaps=centre,
        gravity_stiffness=stiff,
    )
