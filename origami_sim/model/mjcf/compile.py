"""Compiling a built spec once: the home keyframe, servo gains written into the compiled model
as into the spec, the checks that the home state closes its loops."""

from __future__ import annotations

import math
from collections.abc import Sequence

import mujoco
import numpy as np

from origami_sim.errors import OrigamiError
from origami_sim.model.description import SheetDescription
from origami_sim.model.mjcf.layout import Layout
from origami_sim.model.mjcf.physical import SERVO_STEP_CAP, Physical
from origami_sim.model.mjcf.queries import (
    actuated_joint,
    constrained_damping,
    constrained_inertia,
    holding_torque,
    sheet_basis,
)
from origami_sim.model.mjcf.sheet import build_sheet_spec, sheet_qpos
from origami_sim.patterns import names


def compile_model(
    desc: SheetDescription,
    phys: Physical | None = None,
    ctrl_min: float | None = None,
) -> tuple[mujoco.MjSpec, mujoco.MjModel, Layout]:
    """Build, compile, and add the ``home`` keyframe (qpos and ctrl at the home state).

    The home control holds the home pose against gravity (:func:`holding_ctrl`), so a model
    left at its home control stays there. ``ctrl_min`` [rad] lowers the actuators' range below
    the mechanism's (to command a drive past a lock and see it stall).
    """
    if not isinstance(desc, SheetDescription):
        raise OrigamiError(
            f"compile_model takes a SheetDescription (from_sheet of a mechanism), got "
            f"{type(desc).__name__}"
        )
    phys = (phys or Physical()).resolve(desc.n_plates)
    spec, layout = build_sheet_spec(desc, phys)
    if ctrl_min is not None:
        for a in layout.actuators:
            act = spec.actuator(a)
            act.ctrlrange = [min(float(act.ctrlrange[0]), ctrl_min), float(act.ctrlrange[1])]
    # The home keyframe, filled in below: the one compile then holds it (the gains and the
    # keyframe are written into the compiled model as into the spec; a second compile took a
    # fifth of a 5626-body sheet's build).
    key = spec.add_key(name=names.HOME_KEY)
    try:
        model = spec.compile()
    except ValueError as e:  # pragma: no cover - Physical's ranges keep MuJoCo content
        raise OrigamiError(f"MuJoCo refused the model: {e}") from None
    # Servo gains from the drive joint's inertia through the loops: kp = ω²·I, kv = 2ζω·I.
    qpos = sheet_qpos(model, layout, desc.home_fold, desc.mechanism.rigid)  # carriers too
    joints = [actuated_joint(model, a) for a in layout.actuators]
    basis = sheet_basis(model, layout, desc, desc.home_fold)
    inertias = constrained_inertia(model, qpos, joints, basis)
    dampings = constrained_damping(model, qpos, joints, basis)
    kps = _set_servo_gains(spec, model, layout.actuators, inertias, dampings, phys)
    # The home control holds against gravity: holding torque / kp (holding_ctrl; the torque
    # does not depend on the gains, so the first compile serves).
    torque = holding_torque(model, qpos, joints, basis)
    ctrl = np.array([layout.home_qpos[j] for j in joints]) + torque / np.array(kps)
    key.qpos, key.ctrl = qpos.tolist(), ctrl.tolist()
    k = model.key(names.HOME_KEY).id
    model.key_qpos[k], model.key_ctrl[k] = qpos, ctrl
    return spec, model, layout


def _set_servo_gains(
    spec: mujoco.MjSpec,
    model: mujoco.MjModel,
    actuators: Sequence[str],
    inertias: list[float],
    dampings: list[float],
    phys: Physical,
) -> list[float]:
    """Each servo's gains from its drive's inertia through the loops [kg m²] and the hinge
    damping it moves [N m s]: kp = ω²·I, kv = 2ζω·I less that damping, within the explicit
    step's cap; written into the spec and the compiled model alike. Returns the kps."""
    w = 2 * math.pi * phys.servo_hz
    zeta = phys.servo_damping
    kps = []
    for a, inertia, c in zip(actuators, inertias, dampings, strict=True):
        # Near the flat state (large n lock soon after it) the loops make the drive's inertia
        # huge; the servo must still not outrun the explicit step on the joint's own inertia.
        # kp <= SERVO_STEP_CAP·I_own/dt², i.e. ω_own·dt <= √SERVO_STEP_CAP.
        own = 1.0 / float(model.actuator(a).acc0[0])
        kp_max = SERVO_STEP_CAP * own / phys.dt**2
        inertia = min(inertia, kp_max / w**2)
        kp, kv = w * w * inertia, 2 * zeta * w * inertia
        # The hinges' damping that the drive moves through the loops is damping of the servo
        # too: the servo's own kv makes up the rest of the critical damping, and where the
        # hinges alone exceed it (multi-DOF sheets: 2.5-7x, which left the servos creeping
        # with 0.1-0.2 s time constants), kp rises until they are critical (up to the cap).
        if c >= kv:
            kp, kv = min(max(kp, (c / (2 * zeta)) ** 2 / inertia), kp_max), 0.0
        else:
            kv -= c
        act = spec.actuator(a)
        act.set_to_position(kp=kp, kv=kv)
        i = model.actuator(a).id
        model.actuator_gainprm[i] = act.gainprm
        model.actuator_biasprm[i] = act.biasprm
        kps.append(kp)
    return kps
