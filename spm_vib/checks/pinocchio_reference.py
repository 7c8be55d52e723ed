"""Independent references from Pinocchio's own closed-loop dynamics and trees (docs/method.md section 11).

The whole mechanism is one Pinocchio tree (platform on a free-flyer, chains as branches) with
each closure as a Pinocchio constraint (``PointAnchorConstraintModel`` for a spherical joint,
``FrameAnchorConstraintModel`` for a weld). Nothing here uses the chain-wise screws: the
platform-coordinate model of :mod:`spm_vib.mechanism.dynamics` and :mod:`spm_vib.vibration` is checked
against these references in the tests and by ``spm-vib check``.

Forward dynamics use ``pin.lcaba`` (Pinocchio 4's constrained ABA): ``constraintDynamics``
returns NaN when a weld closes a chain whose tip link is massless (the Tricept's PU chain).
Two Pinocchio 4.1 facts shape this module:

- ``lcaba`` stops its proximal iterations once the constraint residual is small, so a tiny
  proximal ``mu`` returns a poorly converged answer; ``mu = 1e-3`` converges to round-off in a
  few iterations.
- ``lcaba`` writes its internal right-hand side into the constraint datas'
  ``contact_acceleration_desired``, which ``constraintDynamics`` then reads as a desired
  acceleration: never share constraint datas between the two (``constraint_dynamics_datas``).

The compliant model's reference (:func:`springs`, :func:`compliant_tree`, :func:`linearise`)
builds, pose by pose, the Pinocchio model :mod:`spm_vib.vibration.compliant` describes: the
robot's tree with a virtual joint per wrench inserted (``pin.Model.addJoint``), linearised with
``crba``, ``computeGeneralizedGravity`` and the null space of its closure Jacobian. The stacked
compliant model builds no tree; ``tests/test_compliant_reference.py`` checks it against this one
on every bundled robot.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import TypedDict

import numpy as np
import pinocchio as pin
import scipy.linalg

from ..base.conventions import RANK_RATIO, platform_state_from_pinocchio
from ..base.errors import ModelError
from ..description.mechanism import Chain, Closure, Mechanism
from ..mechanism.assembly import Configuration, closure_equations
from ..mechanism.kinematics import MechanismKinematics
from ..mechanism.wrench_system import unit_wrench

__all__ = [
    "VIRTUAL_JOINT_PREFIX",
    "ClosedLoopTree",
    "CompliantTree",
    "LinearisedTree",
    "SimulationResult",
    "Spring",
    "compliant_tree",
    "linearise",
    "springs",
]

_PROXIMAL = (1e-13, 1e-3, 200)
#: A revolute closure is two point anchors: the frames' origins, and points this far (m) along their z axes.
REVOLUTE_AXIS_POINT = 0.1  # accuracy, mu, max iterations of lcaba's proximal solver


@dataclass(frozen=True)
class SimulationResult:
    """A simulated motion: ``time`` (s) and platform displacement ``q`` (n_times x 6) from the start pose."""

    time: np.ndarray
    displacement: np.ndarray
    closure_residual: float


class ClosedLoopTree:
    """The mechanism as a Pinocchio tree with its loop closures as Pinocchio constraints."""

    def __init__(self, mechanism: Mechanism) -> None:
        self.mechanism = mechanism
        self.model = model = mechanism.model
        self.data = model.createData()
        self.constraints = []
        for closure in (c for chain in mechanism.chains for c in chain.closures):
            f1, f2 = model.frames[closure.chain_frame_id], model.frames[closure.other_frame_id]
            if closure.type == "weld":
                self.constraints.append(pin.FrameAnchorConstraintModel(model, f1.parentJoint, f1.placement, f2.parentJoint, f2.placement))
                continue
            self.constraints.append(pin.PointAnchorConstraintModel(model, f1.parentJoint, f1.placement, f2.parentJoint, f2.placement))
            if closure.type == "revolute":  # a second point on the common z axis: origins and z axes coincide
                along = pin.SE3(np.eye(3), np.array([0.0, 0.0, REVOLUTE_AXIS_POINT]))
                self.constraints.append(pin.PointAnchorConstraintModel(model, f1.parentJoint, f1.placement * along, f2.parentJoint, f2.placement * along))
        self.constraint_datas = [c.createData() for c in self.constraints]
        self.rigid = pin.StdVec_RigidConstraintModel()
        for constraint in self.constraints:
            self.rigid.append(pin.convertToRigidConstraintModel(model, constraint))
        self.rigid_datas = self.new_constraint_datas()
        pin.initConstraintDynamics(model, self.data, self.rigid, self.rigid_datas)
        pin.computeJointMinimalOrdering(model, self.data, self.rigid)
        self.platform_v = model.idx_vs[mechanism.platform_joint_id]

    def new_constraint_datas(self) -> pin.StdVec_RigidConstraintData:
        """Fresh constraint datas for the rigid closures (one set per algorithm, see the module docstring)."""
        datas = pin.StdVec_RigidConstraintData()
        for rigid in self.rigid:
            datas.append(rigid.createData())
        return datas

    def constraint_jacobian(self, q: np.ndarray) -> np.ndarray:
        """Stacked closure Jacobians (n_c x nv) from Pinocchio's constraint models."""
        pin.computeJointJacobians(self.model, self.data, q)
        rows = []
        for constraint, cdata in zip(self.constraints, self.constraint_datas):
            constraint.calc(self.model, self.data, cdata)
            rows.append(constraint.jacobian(self.model, self.data, cdata))
        return np.vstack(rows)

    def _platform(self, q: np.ndarray) -> tuple[pin.SE3, np.ndarray]:
        pin.forwardKinematics(self.model, self.data, q)
        joint = self.mechanism.platform_joint_id
        placement = self.data.oMi[joint].copy()
        return placement, placement.act(self.model.inertias[joint].lever)

    def platform_velocity_map(self, q: np.ndarray) -> np.ndarray:
        """``P`` (6 x nv): ``q_dot = [w; v_c] = P v`` for a tree velocity ``v`` (the linear map of
        :func:`~spm_vib.base.conventions.platform_state_from_pinocchio`)."""
        placement, r_com = self._platform(q)
        P = np.zeros((6, self.model.nv))
        zero = np.zeros(6)
        for k, unit in enumerate(np.eye(6)):
            P[:, self.platform_v + k] = platform_state_from_pinocchio(placement, r_com, unit, zero, self.mechanism.robot_axes)[0]
        return P

    def velocity_basis(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(T, G)``: ``T`` (6 x d) spans the platform velocities the closed tree allows,
        ``G`` (nv x 6) maps such a ``q_dot`` to the tree velocity (``G = N (P N)^+``,
        ``N`` = null space of the closure Jacobian)."""
        N = scipy.linalg.null_space(self.constraint_jacobian(q), rcond=1e-10)
        PN = self.platform_velocity_map(q) @ N
        U, s, _ = np.linalg.svd(PN, full_matrices=False)
        return U[:, s > 1e-10 * s[0]], N @ np.linalg.pinv(PN, rcond=1e-10)

    def constrained_mass_matrix(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(T, G^T M_tree G)`` in the paper's platform coordinates (``crba`` of the tree)."""
        T, G = self.velocity_basis(q)
        M_tree = pin.crba(self.model, self.data, q)
        M_tree = np.triu(M_tree) + np.triu(M_tree, 1).T
        return T, G.T @ M_tree @ G

    def forward_dynamics(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Tree acceleration under the closures (``pin.lcaba``), gravity as in the model."""
        settings = pin.ProximalSettings(*_PROXIMAL)
        return pin.lcaba(self.model, self.data, q, v, tau, self.rigid, self.rigid_datas, settings).copy()

    def platform_acceleration(self, q: np.ndarray, q_dot: np.ndarray, actuator_forces: np.ndarray | None = None) -> np.ndarray:
        """``q_ddot = [alpha; a_c]`` of the platform moving at a followable ``q_dot`` under actuator forces (N or N m)."""
        _, G = self.velocity_basis(q)
        v = G @ q_dot
        tau = np.zeros(self.model.nv)
        if actuator_forces is not None:
            tau[list(self.mechanism.actuated_v_indices)] = actuator_forces
        a = self.forward_dynamics(q, v, tau)
        placement, r_com = self._platform(q)
        i = self.platform_v
        return platform_state_from_pinocchio(placement, r_com, v[i : i + 6], a[i : i + 6], self.mechanism.robot_axes)[1]

    def simulate_locked_actuators(
        self,
        configuration: Configuration,
        q_dot0: np.ndarray,
        duration: float,
        dt: float,
        stiffness: np.ndarray,
        damping: np.ndarray,
    ) -> SimulationResult:
        """Time simulation (RK4 on the configuration manifold) with rigid closures and every
        actuated joint a linear spring-damper about its position in ``configuration``.

        Args:
            q_dot0: initial platform velocity ``[w; v_c]`` (followable).
            stiffness, damping: per actuated joint (N/m, N s/m or N m/rad, N m s/rad).
        """
        model = self.model
        actuated = list(self.mechanism.actuated_v_indices)
        rest = configuration.q.copy()
        _, G = self.velocity_basis(rest)
        placement0, r_com0 = self._platform(rest)
        R0 = self.mechanism.robot_axes

        def acceleration(q: np.ndarray, v: np.ndarray) -> np.ndarray:
            displacement = pin.difference(model, rest, q)[actuated]
            tau = np.zeros(model.nv)
            tau[actuated] = -stiffness * displacement - damping * v[actuated]
            return self.forward_dynamics(q, v, tau)

        q, v = rest.copy(), G @ q_dot0
        steps = int(round(duration / dt))
        time = np.arange(steps + 1) * dt
        history = np.zeros((steps + 1, 6))
        for step in range(1, steps + 1):
            k1v, k1a = v, acceleration(q, v)
            q2, v2 = pin.integrate(model, q, k1v * dt / 2), v + k1a * dt / 2
            k2v, k2a = v2, acceleration(q2, v2)
            q3, v3 = pin.integrate(model, q, k2v * dt / 2), v + k2a * dt / 2
            k3v, k3a = v3, acceleration(q3, v3)
            q4, v4 = pin.integrate(model, q, k3v * dt), v + k3a * dt
            k4v, k4a = v4, acceleration(q4, v4)
            q = pin.integrate(model, q, (k1v + 2 * k2v + 2 * k3v + k4v) * dt / 6)
            v = v + (k1a + 2 * k2a + 2 * k3a + k4a) * dt / 6
            placement, r_com = self._platform(q)
            world = np.concatenate([pin.log3(placement.rotation @ placement0.rotation.T), r_com - r_com0])
            history[step] = np.concatenate([R0.T @ world[0:3], R0.T @ world[3:6]])
        residual = float(np.max(np.abs(self.constraint_residuals(q))))
        return SimulationResult(time, history, residual)

    def constraint_residuals(self, q: np.ndarray) -> np.ndarray:
        """Closure errors at ``q`` (Pinocchio's constraint models), m or rad."""
        pin.forwardKinematics(self.model, self.data, q)
        errors = []
        for constraint, cdata in zip(self.constraints, self.constraint_datas):
            constraint.calc(self.model, self.data, cdata)
            errors.append(np.asarray(cdata.constraint_position_error).reshape(-1))
        return np.concatenate(errors)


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


class _SpringNumbers(TypedDict):
    """The fields of a :class:`Spring` taken from its wrench."""

    chain: int
    stiffness: float
    damping: float
    clearance: float


def _configuration(kinematics: MechanismKinematics) -> Configuration:
    """The configuration of kinematics made from one (as the compliant model's always are)."""
    assert kinematics.configuration is not None, "the compliant model is built from kinematics at a configuration"
    return kinematics.configuration


def springs(kinematics: MechanismKinematics, stiffness: np.ndarray, damping: np.ndarray, clearance: np.ndarray) -> tuple[Spring, ...]:
    """The springs of the compliant model, one per wrench (in the spec's order), at the kinematics' configuration.

    Args:
        stiffness, damping, clearance: per wrench (as the overall model uses them).
    """
    mech = kinematics.mechanism
    data = mech.model.createData()
    pin.forwardKinematics(mech.model, data, _configuration(kinematics).q)
    result = []
    for n, wrench in enumerate(mech.wrenches):
        chain = mech.chains[wrench.chain]
        numbers = _SpringNumbers(chain=wrench.chain, stiffness=float(stiffness[n]), damping=float(damping[n]), clearance=float(clearance[n]))
        if wrench.spec.kind == "actuation":
            assert wrench.joint_position is not None, "an actuation wrench has its joint's place in the chain"
            joint_id = chain.joint_ids[wrench.joint_position]
            default_point = data.oMi[joint_id].translation.copy()
            if wrench.spec.type == "joint":
                result.append(Spring(wrench.name, "joint", joint_id=joint_id, axis=np.zeros(3), point=default_point, **numbers))
                continue
            before, locks = joint_id, joint_id
        else:
            assert wrench.link_position is not None, "a constraint wrench has its link's place in the chain"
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
        rows: list[np.ndarray] = []
        for c in self.closures:
            _, closure_rows = closure_equations(c, data, jacobian)
            rows.append(closure_rows)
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
    q = _configuration(kinematics).q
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
    """``M_c, K_c, C_c`` and the static forces of the compliant model: ``G^T M_tree G`` (``crba``),
    ``G^T diag(k) G``, ``G^T diag(c) G``, ``G^T (-g(q))`` (``computeGeneralizedGravity``) and
    ``G^T (k l)`` on the spring joints, with ``G`` and ``basis`` as docs/method.md section 6 chooses them.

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
    """Linearise the extended tree about its configuration on the null space of its closures
    (``scipy.linalg.null_space`` of the closure and locked-joint Jacobian).

    Raises:
        ModelError: the extended tree does not close at the configuration (its construction
            moved a closure frame: a check of :func:`compliant_tree`), or leaves no motion at all.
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
