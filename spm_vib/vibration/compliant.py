"""The compliant model: the virtual-joint method applied to the robot's spec (docs/method.md, section 6).

The overall model of the paper maps every chain onto the platform twist with ``J_i^+`` and
takes the wrenches' deformations as rows of ``J``. The compliant model is the physical
mechanism behind it, linearised by Pinocchio with no pseudo-inverse and no metric:

- every constraint wrench becomes a one-DOF *virtual joint* dual to it, inserted in its chain
  right after the wrench's ``link`` (between that link and the next joint, or the closure for
  the chain's last link): a prismatic joint along a constraint force's line, a revolute joint
  about a constraint couple's axis (through the wrench's ``point`` frame if it has one, else
  through the origin of the joint that follows the link, or of the closure frame);
- every actuation wrench is a spring on its actuated joint (``type: joint``), or the actuated
  joint is locked and a virtual joint along the wrench's line, right before the actuated joint
  (so the actuated link moves with the actuator's deformation), carries the spring (``force``,
  ``torque``; a couple's revolute passes through the ``point`` frame or the actuated joint);
- closures stay rigid; each virtual joint has the wrench's stiffness, damping and clearance.

About the assembled configuration (every virtual joint at zero), with ``N`` the null space of
the closure (and locked-joint) Jacobian of the extended tree, the model is
``M_c = G^T M_tree G``, ``K_c = G^T K_joints G``, ``C_c = G^T C_joints G`` (``M_tree`` from
``crba``), static forces ``G^T (-g(q))`` (``computeGeneralizedGravity``) and
``G^T (k l)`` (clearance). Its coordinates are ``x = [q; internal]``: the six platform
coordinates first, then motions of the chains with the platform held (chains with more
virtual joints than they need for full mobility), so ``basis = [I, 0]``. When the closed tree
cannot move the platform in every direction (a wrench set that leaves a chain rigid in some
direction), the coordinates are an orthonormal basis of ``N`` and ``basis`` is its platform
motion.

Nothing here depends on where the world origin is: every quantity comes from Pinocchio's
Jacobians and inertias of the extended tree.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import scipy.linalg

from ..assembly import closure_equations
from ..conventions import RANK_RATIO, platform_state_from_pinocchio
from ..description.mechanism import Chain, Closure, Mechanism
from ..errors import ModelError
from ..kinematics import MechanismKinematics
from ..wrench_system import unit_wrench

__all__ = ["VIRTUAL_JOINT_PREFIX", "CompliantTree", "Spring", "compliant_tree", "springs"]

#: Name prefix of the virtual joints in the extended Pinocchio model.
VIRTUAL_JOINT_PREFIX = "spm_vib_virtual_"


@dataclass(frozen=True)
class Spring:
    """Where one wrench's stiffness sits in the compliant model.

    Attributes:
        wrench: the wrench's name.
        kind: ``"prismatic"`` or ``"revolute"`` (a virtual joint), or ``"joint"`` (the actuated
            joint itself).
        chain: index of the wrench's chain.
        joint_id: ``"joint"``: the actuated joint (robot model id). An actuation's virtual
            joint: the joint it is inserted right before. A constraint's virtual joint: the
            joint whose link it follows (everything attached to that link beyond its body, the
            next joints and closure frames, hangs from it).
        axis: unit axis in the world (zero for ``"joint"``).
        point: a point of the axis in the world (m).
        stiffness, damping, clearance: from the wrench (SI, per its type).
        locks: the actuated joint locked by this actuation wrench (its spring is virtual), or None.
    """

    wrench: str
    kind: str
    chain: int
    joint_id: int
    axis: np.ndarray
    point: np.ndarray
    stiffness: float
    damping: float
    clearance: float
    locks: int | None = None


def _beyond_link(kinematics: MechanismKinematics, chain: Chain, position: int, data: pin.Data) -> np.ndarray:
    """Where a couple's virtual revolute sits by default: the origin of the one joint that
    follows the link, else of the first closure frame on it, else of the link's own joint."""
    model = kinematics.mechanism.model
    joint_id = chain.joint_ids[position]
    children = [j for j in chain.joint_ids if model.parents[j] == joint_id]
    if len(children) == 1:
        return data.oMi[children[0]].translation.copy()
    on_link = [c for c in chain.closures if model.frames[c.chain_frame_id].parentJoint == joint_id]
    if on_link:
        return kinematics.frame_positions[on_link[0].chain_frame_id].copy()
    return data.oMi[joint_id].translation.copy()


def springs(kinematics: MechanismKinematics, stiffness: np.ndarray, damping: np.ndarray, clearance: np.ndarray) -> tuple[Spring, ...]:
    """The springs of the compliant model, one per wrench (in the spec's order), at the kinematics' configuration.

    Args:
        stiffness, damping, clearance: per wrench (as the overall model uses them).
    """
    mech = kinematics.mechanism
    data = mech.model.createData()
    pin.forwardKinematics(mech.model, data, kinematics.configuration.q)
    result = []
    for n, wrench in enumerate(mech.wrenches):
        chain = mech.chains[wrench.chain]
        numbers = dict(chain=wrench.chain, stiffness=float(stiffness[n]), damping=float(damping[n]), clearance=float(clearance[n]))
        if wrench.spec.kind == "actuation":
            joint_id = chain.joint_ids[wrench.joint_position]
            default_point = data.oMi[joint_id].translation.copy()
            if wrench.spec.type == "joint":
                result.append(Spring(wrench.name, "joint", joint_id=joint_id, axis=np.zeros(3), point=default_point, **numbers))
                continue
            before, locks = joint_id, joint_id
        else:
            before = chain.joint_ids[wrench.link_position]
            default_point, locks = _beyond_link(kinematics, chain, wrench.link_position, data), None
        W = unit_wrench(kinematics, wrench)
        if wrench.is_force:
            point = kinematics.frame_positions[wrench.point_frame_id].copy()
            result.append(Spring(wrench.name, "prismatic", joint_id=before, axis=W[0:3].copy(), point=point, locks=locks, **numbers))
        else:
            point = kinematics.frame_positions[wrench.point_frame_id].copy() if wrench.point_frame_id is not None else default_point
            result.append(Spring(wrench.name, "revolute", joint_id=before, axis=W[3:6].copy(), point=point, locks=locks, **numbers))
    return tuple(result)


@dataclass(frozen=True)
class CompliantTree:
    """The robot's tree with the virtual joints inserted, at the assembled configuration.

    Attributes:
        model: the extended Pinocchio model (virtual joints named ``spm_vib_virtual_<wrench>``).
        q: its configuration (the robot's, every virtual joint at zero).
        spring_v_indices: per spring (wrench order), the velocity index of its joint.
        locked_v_indices: actuated joints locked because a virtual joint carries their spring.
        closures: every closure of the robot with its frames re-attached in ``model``.
        platform_joint_id: the platform's free-flyer in ``model``.
    """

    mechanism: Mechanism
    model: pin.Model
    q: np.ndarray
    springs: tuple[Spring, ...]
    spring_v_indices: tuple[int, ...]
    locked_v_indices: tuple[int, ...]
    closures: tuple[Closure, ...]
    platform_joint_id: int

    def closure_residual(self, data: pin.Data) -> float:
        """Largest closure error at ``data``'s frame placements (m or rad)."""
        return max(float(np.max(np.abs(closure_equations(c, data)[0]))) for c in self.closures)

    def constraint_jacobian(self, data: pin.Data) -> np.ndarray:
        """Rows of the rigid closures (``assembly.closure_equations``) and of the locked joints (n_c x nv)."""
        jacobian = lambda frame: pin.getFrameJacobian(self.model, data, frame, pin.LOCAL_WORLD_ALIGNED)  # noqa: E731
        rows = [closure_equations(c, data, jacobian)[1] for c in self.closures]
        for index in self.locked_v_indices:
            row = np.zeros((1, self.model.nv))
            row[0, index] = 1.0
            rows.append(row)
        return np.vstack(rows)

    def platform_velocity_map(self, data: pin.Data) -> np.ndarray:
        """``P`` (6 x nv): platform ``q_dot`` (robot axes, mass centre) of a tree velocity."""
        joint = self.platform_joint_id
        placement = data.oMi[joint]
        r_com = placement.act(self.model.inertias[joint].lever)
        start = self.model.idx_vs[joint]
        P = np.zeros((6, self.model.nv))
        for k, unit in enumerate(np.eye(6)):
            P[:, start + k] = platform_state_from_pinocchio(placement, r_com, unit, np.zeros(6), self.mechanism.robot_axes)[0]
        return P


def _virtual_chain(
    extended: pin.Model, parent: int, oMp: pin.SE3, spring_set: tuple[Spring, ...], numbers: list[int], virtual_id: dict[int, int]
) -> tuple[int, pin.SE3]:
    """Hang the virtual joints ``numbers`` of ``spring_set`` in series from joint ``parent`` of
    ``extended`` (world placement ``oMp``); return the last one and its frame in the parent's."""
    last, frame = parent, pin.SE3.Identity()
    for n in numbers:
        spring = spring_set[n]
        axis = oMp.rotation.T @ spring.axis
        if spring.kind == "revolute":
            joint_frame = pin.SE3(np.eye(3), oMp.rotation.T @ (spring.point - oMp.translation))
            joint_model = pin.JointModelRevoluteUnaligned(axis)
        else:
            joint_frame, joint_model = frame, pin.JointModelPrismaticUnaligned(axis)
        last = extended.addJoint(last, joint_model, frame.inverse() * joint_frame, VIRTUAL_JOINT_PREFIX + spring.wrench)
        frame = joint_frame
        virtual_id[n] = last
    return last, frame


def compliant_tree(kinematics: MechanismKinematics, spring_set: tuple[Spring, ...]) -> CompliantTree:
    """Insert the virtual joints of ``spring_set`` into the robot's tree (depth-first, as
    Pinocchio requires), keeping every body, joint placement and closure frame in place."""
    mech = kinematics.mechanism
    model = mech.model
    data = model.createData()
    q = kinematics.configuration.q
    pin.forwardKinematics(model, data, q)
    before: dict[int, list[int]] = {}
    after: dict[int, list[int]] = {}
    for n, spring in enumerate(spring_set):
        if spring.kind != "joint":
            (before if spring.locks is not None else after).setdefault(spring.joint_id, []).append(n)

    extended = pin.Model()
    extended.name = f"{mech.name} (compliant)"
    new_id: dict[int, int] = {0: 0}
    tail: dict[int, tuple[int, pin.SE3]] = {0: (0, pin.SE3.Identity())}  # joint -> what its children hang from, and its frame
    virtual_id: dict[int, int] = {}
    for j in range(1, model.njoints):
        parent = model.parents[j]
        base, base_frame = tail[parent]
        last, frame = _virtual_chain(extended, base, data.oMi[parent] * base_frame, spring_set, before.get(j, []), virtual_id)
        new_id[j] = extended.addJoint(last, model.joints[j], (base_frame * frame).inverse() * model.jointPlacements[j], model.names[j])
        extended.appendBodyToJoint(new_id[j], model.inertias[j], pin.SE3.Identity())
        tail[j] = _virtual_chain(extended, new_id[j], data.oMi[j], spring_set, after.get(j, []), virtual_id)

    def reattached(frame_id: int, label: str) -> int:
        source = model.frames[frame_id]
        host, host_frame = tail[source.parentJoint]
        return extended.addFrame(pin.Frame(f"spm_vib_closure_{label}", host, 0, host_frame.inverse() * source.placement, pin.OP_FRAME))

    closures = tuple(
        dataclasses.replace(
            c, chain_frame_id=reattached(c.chain_frame_id, f"{chain.name}_{k}_a"), other_frame_id=reattached(c.other_frame_id, f"{chain.name}_{k}_b")
        )
        for chain in mech.chains
        for k, c in enumerate(chain.closures)
    )
    q_extended = pin.neutral(extended)
    for old in range(1, model.njoints):
        a, b = model.idx_qs[old], extended.idx_qs[new_id[old]]
        q_extended[b : b + model.nqs[old]] = q[a : a + model.nqs[old]]
    spring_v = tuple(extended.idx_vs[new_id[spring.joint_id] if spring.kind == "joint" else virtual_id[n]] for n, spring in enumerate(spring_set))
    locked = tuple(extended.idx_vs[new_id[s.locks]] for s in spring_set if s.locks is not None)
    return CompliantTree(mech, extended, q_extended, spring_set, spring_v, locked, closures, new_id[mech.platform_joint_id])


@dataclass(frozen=True)
class LinearisedTree:
    """``M_c, K_c, C_c`` and the static forces of the compliant model (module docstring).

    Attributes:
        G: nv x n, tree velocity per model coordinate.
        basis: 6 x n, platform ``q`` per model coordinate.
    """

    M: np.ndarray
    K: np.ndarray
    C: np.ndarray
    G: np.ndarray
    basis: np.ndarray
    gravity_force: np.ndarray
    clearance_force: np.ndarray


def linearise(tree: CompliantTree, gravity: np.ndarray) -> LinearisedTree:
    """Linearise the extended tree about its configuration on the null space of its closures.

    Raises:
        ModelError: the extended tree does not close at the configuration (a spec whose
            virtual joints would move a closure), or leaves no motion at all.
    """
    model = tree.model
    data = model.createData()
    pin.computeJointJacobians(model, data, tree.q)
    pin.updateFramePlacements(model, data)
    gap = tree.closure_residual(data)
    if gap > 1e-8:
        raise ModelError(f"{tree.mechanism.name}: the compliant tree does not close (largest closure error {gap:.3g})")
    N = scipy.linalg.null_space(tree.constraint_jacobian(data), rcond=RANK_RATIO)
    if N.shape[1] == 0:
        raise ModelError(f"{tree.mechanism.name}: the compliant model has no motion (the closures and locked joints leave none)")
    A = tree.platform_velocity_map(data) @ N
    U, s, Vt = np.linalg.svd(A)
    rank = int(np.sum(s > RANK_RATIO * s[0])) if s.size and s[0] > 0 else 0
    if rank == 6:
        G = np.hstack([N @ np.linalg.pinv(A), N @ Vt[6:].T])
        basis = np.hstack([np.eye(6), np.zeros((6, N.shape[1] - 6))])
    else:
        G, basis = N, A
    M_tree = pin.crba(model, data, tree.q)
    M_tree = np.triu(M_tree) + np.triu(M_tree, 1).T
    k = np.zeros(model.nv)
    c = np.zeros(model.nv)
    preload = np.zeros(model.nv)
    for index, spring in zip(tree.spring_v_indices, tree.springs):
        k[index] += spring.stiffness
        c[index] += spring.damping
        preload[index] += spring.stiffness * spring.clearance
    model.gravity = pin.Motion(np.asarray(gravity, dtype=float), np.zeros(3))
    holding = pin.computeGeneralizedGravity(model, data, tree.q)  # torques that hold the tree against gravity
    return LinearisedTree(
        M=G.T @ M_tree @ G,
        K=(G.T * k) @ G,
        C=(G.T * c) @ G,
        G=G,
        basis=basis,
        gravity_force=G.T @ -holding,
        clearance_force=G.T @ preload,
    )
