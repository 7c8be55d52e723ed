"""Independent references from Pinocchio's own closed-loop dynamics (docs/method.md section 11).

The whole mechanism is one Pinocchio tree (platform on a free-flyer, chains as branches) with
each closure as a Pinocchio constraint (``PointAnchorConstraintModel`` for a spherical joint,
``FrameAnchorConstraintModel`` for a weld). Nothing here uses the chain-wise screws: the
platform-coordinate model of :mod:`spm_vib.dynamics` and :mod:`spm_vib.vibration` is checked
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
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import scipy.linalg

from .assembly import Configuration
from .conventions import platform_state_from_pinocchio
from .description.mechanism import Mechanism

__all__ = ["ClosedLoopTree", "SimulationResult"]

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
        :func:`~spm_vib.conventions.platform_state_from_pinocchio`)."""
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
