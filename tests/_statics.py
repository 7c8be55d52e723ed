"""Reference: the static equilibrium of the assembled compliant mechanism under a tool load.

The robot's tree with its springs (the virtual joints of :mod:`spm_vib.vibration.compliant` as
Pinocchio's extended tree, :func:`spm_vib.checks.pinocchio_reference.compliant_tree`, whose
linearisation tests/test_compliant.py checks against independent Pinocchio models) is
solved for the *nonlinear* equilibrium under a load at a platform point, gravity off:

    J_point(q)^T W + tau_spring(q) + J_c(q)^T lambda = 0,   closures(q) = 0,   locked(q) = q0

with ``tau_spring = -k s`` (``s`` each spring joint's displacement from the assembled
configuration), closure gaps from Pinocchio frame placements, by Newton iterations on
Pinocchio's configuration manifold. The point's rotation ``log3(R0^T R)`` and translation are
then read from Pinocchio's frame placements. Nothing here uses the linearised matrices.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from spm_vib.checks.pinocchio_reference import compliant_tree, springs


def static_deflection(model, load: np.ndarray, point: np.ndarray, rigid_constraints: bool = False, iterations: int = 60) -> np.ndarray:
    """Deflection ``[dtheta; dp]`` (robot axes) of the platform point ``point`` (platform
    frame) under the load ``[m; f]`` (N m about the point, N; robot axes).

    Args:
        rigid_constraints: lock the virtual joint of every constraint wrench (the ideal model's
            rigid constraints) instead of giving it its spring.
    """
    tree = compliant_tree(model.kinematics, springs(model.kinematics, model.stiffness, model.damping, model.clearance))
    mech, ext = model.mechanism, tree.model
    R0 = mech.robot_axes
    platform_joint = tree.platform_joint_id
    body_frame = mech.model.frames[mech.platform_frame_id]
    frame = ext.addFrame(pin.Frame("test_point", platform_joint, 0, body_frame.placement * pin.SE3(np.eye(3), np.asarray(point, float)), pin.OP_FRAME))
    data = ext.createData()
    q0 = tree.q.copy()
    wrench_world = np.concatenate([R0 @ load[3:6], R0 @ load[0:3]])  # Pinocchio [f; m]
    k = np.zeros(ext.nv)
    spring_q = []
    locked_v = list(tree.locked_v_indices)
    for index, spring, actuation in zip(tree.spring_v_indices, tree.springs, model.is_actuation):
        if rigid_constraints and not actuation:
            locked_v.append(index)
            continue
        k[index] += spring.stiffness
        joint = next(j for j in range(1, ext.njoints) if ext.idx_vs[j] == index)
        spring_q.append((index, ext.idx_qs[joint]))
    locked_q = [next(ext.idx_qs[j] for j in range(1, ext.njoints) if ext.idx_vs[j] == index) for index in locked_v]
    extra_rows = np.eye(ext.nv)[[v for v in locked_v if v not in tree.locked_v_indices]]

    def residual(q: np.ndarray, lam: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        pin.computeJointJacobians(ext, data, q)
        pin.updateFramePlacements(ext, data)
        Jc = np.vstack([tree.constraint_jacobian(data), extra_rows])
        gaps = []
        for closure in tree.closures:
            a, b = closure.chain_frame_id, closure.other_frame_id
            assert closure.type in ("point", "weld"), "the static reference knows point and weld closures"
            gap = np.concatenate([data.oMf[a].translation - data.oMf[b].translation, pin.log3(data.oMf[b].rotation.T @ data.oMf[a].rotation)])
            gaps.append(gap[:3] if closure.type == "point" else gap)
        gaps.extend([q[i] - q0[i]] for i in locked_q)
        tau = pin.getFrameJacobian(ext, data, frame, pin.LOCAL_WORLD_ALIGNED).T @ wrench_world
        for v_index, q_index in spring_q:
            tau[v_index] -= k[v_index] * (q[q_index] - q0[q_index])
        return tau + Jc.T @ lam, np.concatenate(gaps), Jc

    q = q0.copy()
    pin.computeJointJacobians(ext, data, q)
    pin.updateFramePlacements(ext, data)
    lam = np.zeros(tree.constraint_jacobian(data).shape[0] + extra_rows.shape[0])
    tangent = -np.diag(k)  # d(force)/dq without the geometric terms: Newton converges linearly
    for _ in range(iterations):
        force, gap, Jc = residual(q, lam)
        n_c = Jc.shape[0]
        system = np.block([[tangent, Jc.T], [Jc, np.zeros((n_c, n_c))]])
        step = np.linalg.lstsq(system, -np.concatenate([force, gap]), rcond=None)[0]
        q = pin.integrate(ext, q, step[: ext.nv])
        lam = lam + step[ext.nv :]
        if np.linalg.norm(step[: ext.nv]) < 1e-17:
            break
    pin.framesForwardKinematics(ext, data, q)
    moved = data.oMf[frame].copy()
    pin.framesForwardKinematics(ext, data, q0)
    home = data.oMf[frame]
    rotation = R0.T @ pin.log3(moved.rotation @ home.rotation.T)
    return np.concatenate([rotation, R0.T @ (moved.translation - home.translation)])
