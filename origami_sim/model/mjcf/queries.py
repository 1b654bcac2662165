"""Questions asked of a compiled model at a state: its constrained null space, the torque that
holds it, the inertia and damping the servos move through the loops."""

from __future__ import annotations

import mujoco
import numpy as np

from origami_sim.model.description import SheetDescription
from origami_sim.model.mjcf.layout import Layout
from origami_sim.model.mjcf.physical import Array
from origami_sim.model.mjcf.sheet import _sheet_state, pivot_turns


def holding_ctrl(
    model: mujoco.MjModel,
    layout: Layout,
    qpos: Array,
    basis: Array | None = None,
) -> Array:
    """(A,) position-servo targets minus joint values that hold the model still at ``qpos``
    against gravity: holding torque / kp (see :func:`holding_torque`)."""
    joints = [actuated_joint(model, a) for a in layout.actuators]
    kp = np.array([float(model.actuator(a).gainprm[0]) for a in layout.actuators])
    return holding_torque(model, qpos, joints, basis) / kp


def _null_space(model: mujoco.MjModel, qpos: Array) -> tuple[mujoco.MjData, Array]:
    """MjData at ``qpos`` (at rest) and a basis N (nv, k) of the equality Jacobian's null
    space: the motions the closed loops and couplings allow (the mechanism's DOF)."""
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_forward(model, data)
    rows = data.efc_type[: data.nefc] == mujoco.mjtConstraint.mjCNSTR_EQUALITY
    J = _efc_jacobian(model, data)[rows]
    if not J.shape[0]:
        return data, np.eye(model.nv)
    _, sv, vt = np.linalg.svd(J)
    # Relative 1e-12: the null σ come out at ~1e-16 of the largest, the smallest non-null ones
    # of the n = 20 lattice near flat at 3e-10 of it (1e-9 took two of those for motions).
    rank = int(np.sum(sv > max(1e-12 * sv[0], 1e-14)))  # rows all ~0: constraints on the axis
    return data, vt[rank:].T


def _state(model: mujoco.MjModel, qpos: Array) -> mujoco.MjData:
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_forward(model, data)
    return data


def holding_torque(
    model: mujoco.MjModel, qpos: Array, joints: list[str], basis: Array | None = None
) -> Array:
    """(A,) torques on the actuated ``joints`` that hold the mechanism still at ``qpos``.

    At rest the loops and couplings leave the motions N (:func:`_null_space`); the state is in
    equilibrium when Nᵀ(E·u - qfrc_bias) = 0, E the actuated dofs' unit columns and qfrc_bias
    gravity (velocities are zero). Solved for u in the least-squares sense (exact when the
    actuators span the DOF, as the lattice's do).
    """
    data, N = _null_space(model, qpos) if basis is None else (_state(model, qpos), basis)
    dofs = [int(model.joint(j).dofadr[0]) for j in joints]
    E = np.zeros((model.nv, len(dofs)))
    E[dofs, range(len(dofs))] = 1.0
    u, *_ = np.linalg.lstsq(N.T @ E, N.T @ np.asarray(data.qfrc_bias), rcond=None)
    return np.asarray(u, dtype=float)


def constrained_inertia(
    model: mujoco.MjModel, qpos: Array, joints: list[str], basis: Array | None = None
) -> list[float]:
    """Inertia each joint sees with the equality constraints held hard, at ``qpos``.

    With N a basis of the equality Jacobian's null space (the mechanism's DOF) and M the joint
    inertia matrix, a unit torque at dof j accelerates it by e_jᵀ N (NᵀMN)⁻¹ Nᵀ e_j: the
    inertia is the inverse of that. (MuJoCo's actuator_acc0 ignores the loops and is far
    smaller: the whole sheet moves with the drive.)

    ``basis``: N given (e.g. from the kinematics, for a sheet too large for the dense SVD of
    the constraint Jacobian); M·N is then formed column by column (mj_mulM), never M.
    """
    if basis is None:
        data, N = _null_space(model, qpos)
        M = np.zeros((model.nv, model.nv))
        mujoco.mj_fullM(model, data, M)
        MN = M @ N
    else:
        data, N = _state(model, qpos), basis
        MN = np.zeros_like(N)
        for k in range(N.shape[1]):
            col = np.zeros(model.nv)
            mujoco.mj_mulM(model, data, col, np.ascontiguousarray(N[:, k]))
            MN[:, k] = col
    Minv = np.linalg.inv(N.T @ MN)
    out = []
    for jn in joints:
        j = int(model.joint(jn).dofadr[0])
        acc = float(N[j] @ Minv @ N[j])
        out.append(1.0 / acc)
    return out


def constrained_damping(
    model: mujoco.MjModel, qpos: Array, joints: list[str], basis: Array | None = None
) -> list[float]:
    """Passive joint damping each joint sees through the loops with the other joints held,
    at ``qpos``: c_k = b_kᵀ·diag(dof_damping)·b_k, b_k the motion per unit of joint k with
    the others fixed (B = N·N[J]⁻¹, N the mechanism's motions). Zeros where the joints do not
    fix the motion (fewer or more than its DOF)."""
    if basis is None:
        _, N = _null_space(model, qpos)
    else:
        N = basis
    J = [int(model.joint(jn).dofadr[0]) for jn in joints]
    if N.shape[1] != len(J):
        return [0.0] * len(J)
    try:
        B = N @ np.linalg.inv(N[J])
    except np.linalg.LinAlgError:  # pragma: no cover - the drive fixes the motion
        return [0.0] * len(J)
    C = np.asarray(model.dof_damping, dtype=float)
    return [float(b @ (C * b)) for b in B.T]


def _efc_jacobian(model: mujoco.MjModel, data: mujoco.MjData) -> Array:
    """(nefc, nv) constraint Jacobian, dense whether MuJoCo stored it dense or sparse."""
    nefc, nv = data.nefc, model.nv
    if not mujoco.mj_isSparse(model):
        return np.array(data.efc_J[: nefc * nv]).reshape(nefc, nv)
    J = np.zeros((nefc, nv))
    for r in range(nefc):
        a, k = data.efc_J_rowadr[r], data.efc_J_rownnz[r]
        J[r, data.efc_J_colind[a : a + k]] = data.efc_J[a : a + k]
    return J


def actuated_joint(model: mujoco.MjModel, actuator: str) -> str:
    """The name of the joint that ``actuator`` drives."""
    jid = int(model.actuator(actuator).trnid[0])
    return str(model.joint(jid).name)


def sheet_basis(
    model: mujoco.MjModel, layout: Layout, desc: SheetDescription, fold: Array
) -> Array:
    """(nv, A) the sheet's motions at fold angles ``fold`` in joint velocities, one per servo,
    from the kinematics (∂ρ/∂ρ_D of :func:`origami_sim.kinematics.rigid.motion_basis` on the
    tree hinges; a coupled pivot drive's gaps moving together, as its joint equalities hold
    them): the null space of the loop constraints without a dense SVD of their Jacobian."""
    from origami_sim.kinematics.rigid import motion_basis

    drive = desc.mechanism.drive
    T = motion_basis(desc.mechanism.rigid, drive, fold) @ drive.control_map
    N = np.zeros((model.nv, T.shape[1]))
    for c, jn in layout.tree_creases.items():
        N[int(model.joint(jn).dofadr[0])] = T[c]
    for p, rates in _pivot_rates(layout, desc, fold, T).items():
        N[int(model.joint(layout.pivots[p]).dofadr[0])] = rates
    if layout.carriers:
        # Each carrier moves with its plate: the plate body's in-plane velocity at its origin
        # (where the carrier's is) and its turn rate, from the tree's Jacobian.
        _, data = _sheet_state(model, layout, fold, desc.mechanism.rigid)
        mujoco.mj_comPos(model, data)
        jacp = np.zeros((3, model.nv))
        jacr = np.zeros((3, model.nv))
        for p, joints in layout.carriers.items():
            b = model.body(layout.bodies[p]).id
            mujoco.mj_jac(model, data, jacp, jacr, data.xpos[b], b)
            rows = (jacp[0] @ N, jacp[1] @ N, jacr[2] @ N)
            for jn, row in zip(joints, rows, strict=True):
                N[int(model.joint(jn).dofadr[0])] = row
    return N


def _pivot_rates(
    layout: Layout, desc: SheetDescription, fold: Array, T: Array, h: float = 1e-6
) -> dict[int, Array]:
    """Each pivot's turn rate along the motions T (C, d) [rad per unit of each], by central
    differences of :func:`pivot_turns`."""
    if not layout.pivots:
        return {}
    rs = desc.mechanism.rigid
    cols = [
        (pivot_turns(layout, rs, fold + h * T[:, k]) - pivot_turns(layout, rs, fold - h * T[:, k]))
        / (2 * h)
        for k in range(T.shape[1])
    ]
    D = np.array(cols).T.reshape(len(layout.pivots), T.shape[1])
    return {p: D[i] for i, p in enumerate(layout.pivots)}
