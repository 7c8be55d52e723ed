"""Chain-wise kinematics (paper Eq. 5-10, docs/method.md section 2).

At an assembled configuration, every chain's unit screws are read from Pinocchio's joint
Jacobians in the world frame (converted to ``[w; v_o]``); a point closure adds three unit
revolute screws through the spherical joint's centre. ``J_i`` (6 x s) is inverted (s = 6) or
pseudo-inverted (s < 6, full column rank required), and each link's twist, angular-velocity and
mass-centre-velocity maps onto the platform coordinates ``q_dot = [w; v_c]`` follow.

The pseudo-inverse is a least-squares solution, so it depends on a metric on twists. The paper
takes the Euclidean norm of ``[w; v_o]`` about the world origin, which mixes rad and m and moves
with the origin: the link motion it assigns to a twist the chain cannot follow then depends on
where the robot sits. :data:`METRICS`:

- ``"mechanism"`` (default): twists about the platform mass centre ``c`` with the linear part
  divided by the characteristic length ``L``, ``|V|^2 = |w|^2 + |v_c|^2 / L^2``; attached to
  the mechanism, so invariant when the whole robot is moved or turned.
- ``"world_origin"``: the paper's literal form; depends on the world origin.

On twists a chain can follow, and for chains with six screws, both give the same exact answer.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import pinocchio as pin
import scipy.linalg

from .assembly import Configuration
from .conventions import RANK_RATIO, platform_twist_map, platform_velocity_to_pinocchio, skew, twist_from_pinocchio
from .description.mechanism import Chain, Closure, Mechanism
from .errors import SingularPoseError, check_choice
from .screws import revolute_screw

__all__ = ["METRICS", "Body", "ChainKinematics", "MechanismKinematics", "mechanism_kinematics", "metric_weight"]

#: Metrics of the chain pseudo-inverse (module docstring).
METRICS: tuple[str, ...] = ("mechanism", "world_origin")


@dataclass(frozen=True)
class Body:
    """A rigid body's inertia in the world and its velocity maps onto ``q_dot``.

    Attributes:
        name: URDF link name.
        mass: kg.
        com: mass centre in the world (m).
        inertia: 3x3 inertia about the mass centre, world axes (kg m^2).
        twist_map: ``J_ik`` (6x6): body twist ``[w; v_o] = J_ik q_dot``.
        angular_map: ``J_ik^w`` (3x6).
        com_velocity_map: ``J_ik^v`` (3x6): mass-centre velocity.
        chain, position: chain index and joint position (``None`` for the platform).
    """

    name: str
    mass: float
    com: np.ndarray
    inertia: np.ndarray
    twist_map: np.ndarray
    chain: int | None = None
    position: int | None = None

    @cached_property
    def angular_map(self) -> np.ndarray:
        return self.twist_map[0:3]

    @cached_property
    def com_velocity_map(self) -> np.ndarray:
        # v_c = v_o + w x r_c (docs/method.md section 2)
        return self.twist_map[3:6] - skew(self.com) @ self.twist_map[0:3]


@dataclass(frozen=True)
class ChainKinematics:
    """One chain at one configuration.

    The chain's screws are its joints' unit screws ``[w; v_o]`` followed by the closure screws
    of its closures (a point closure's revolute triad about world x, y, z through its centre; a
    revolute closure's revolute about the common z axis). Every closure, seen as a weld once
    its closure screws are added, gives six equations ``A theta = B V`` between the screw rates
    ``theta`` and the platform twist ``V`` (``B = I`` for a closure on the platform, 0 inside
    the chain). For a serial chain closed once on the platform this is the paper's
    ``J_i theta = V``.

    Attributes:
        screws: 6 x s, the chain's screws (joints first, in the chain's order).
        inverse: s x 6, the chain-wise (pseudo-)inverse: ``theta = inverse @ V``. For a serial
            chain ``J_i^-1`` or ``(W J_i)^+ W`` in the metric ``W`` of :func:`metric_weight`; in
            general ``A^+ B P`` with ``P`` the projector below.
        projector: 6 x 6, ``P``: the twist the chain follows for a platform twist, the projection
            (orthogonal in the metric) on its twist system.
        twist_system: 6 x d, a basis of the platform twists the chain can follow.
        motions: (s + 6) x d, a basis of the chain's motions ``[theta; V]`` (one per twist of
            :attr:`twist_system`).
        closure_matrix, closure_platform: ``A`` (6c x s) and ``B`` (6c x 6) of its closures.
    """

    chain: Chain
    screws: np.ndarray
    inverse: np.ndarray
    projector: np.ndarray
    twist_system: np.ndarray
    motions: np.ndarray
    closure_matrix: np.ndarray
    closure_platform: np.ndarray

    def closure_error(self, twist: np.ndarray) -> float:
        """``|A J_i^+ V - B V|`` (m/s or rad/s): zero when the chain's rates close every loop for ``V``."""
        return float(np.linalg.norm(self.closure_matrix @ (self.inverse @ twist) - self.closure_platform @ twist))

    def joint_rates(self, twist: np.ndarray) -> np.ndarray:
        """Screw rates ``theta = J_i^+ V`` (rad/s or m/s) for a platform twist ``V = [w; v_o]``."""
        return self.inverse @ twist

    def follow_error(self, twist: np.ndarray) -> float:
        """``|P V - V|``: zero for a twist the chain can follow."""
        return float(np.linalg.norm(self.projector @ twist - twist))

    def link_twist_map(self, position: int) -> np.ndarray:
        """``sum_j $_ij e_j J_i^+`` over the joints from the base to joint ``position`` (6x6, Eq. 9):
        twist of the link it carries per platform twist."""
        support = list(self.chain.supports[position])
        return self.screws[:, support] @ self.inverse[support]


@dataclass(frozen=True)
class MechanismKinematics:
    """Chain-wise kinematics of a whole mechanism at one configuration.

    Attributes:
        platform: the platform as a :class:`Body` (``twist_map = J_p``).
        chains: one :class:`ChainKinematics` per chain.
        links: every chain link with mass, as :class:`Body`.
        tree_jacobians: Pinocchio's world joint Jacobians (6 x nv, ``[v; w]``), kept for the
            wrench geometry.
        platform_placement: the platform joint frame in the world.
        frame_positions: origin of every Pinocchio frame in the world (nframes x 3, m).
        frame_rotations: axes of every Pinocchio frame in the world (nframes x 3 x 3).
        metric: the pseudo-inverse metric, one of :data:`METRICS`.
    """

    mechanism: Mechanism
    configuration: Configuration
    platform: Body
    chains: tuple[ChainKinematics, ...]
    links: tuple[Body, ...]
    tree_jacobians: np.ndarray
    platform_placement: pin.SE3
    frame_positions: np.ndarray
    frame_rotations: np.ndarray
    metric: str = "mechanism"

    @property
    def J_p(self) -> np.ndarray:
        """Paper Eq. 5: ``V_p = J_p q_dot``."""
        return self.platform.twist_map

    @property
    def bodies(self) -> tuple[Body, ...]:
        """The platform, then every massive chain link."""
        return (self.platform, *self.links)

    def joint_rates(self, q_dot: np.ndarray) -> list[np.ndarray]:
        """Screw rates of every chain for the platform velocity ``q_dot = [w; v_c]``."""
        twist = self.J_p @ q_dot
        return [c.joint_rates(twist) for c in self.chains]

    @cached_property
    def followable_basis(self) -> np.ndarray:
        """``T`` (6 x d, orthonormal columns): platform velocities ``q_dot`` every chain can follow."""
        blocks = [(np.eye(6) - c.projector) @ self.J_p for c in self.chains]
        _, s, vt = np.linalg.svd(np.vstack(blocks))
        rank = int(np.sum(s > RANK_RATIO * max(1.0, s[0])))
        return vt[rank:].T

    def tree_velocity(self, q_dot: np.ndarray) -> np.ndarray:
        """Pinocchio tree velocity (nv) driven by a followable ``q_dot``: free-flyer plus chain joint rates."""
        mech = self.mechanism
        v = np.zeros(mech.model.nv)
        i = mech.model.idx_vs[mech.platform_joint_id]
        v[i : i + 6] = platform_velocity_to_pinocchio(self.platform_placement, self.platform.com, q_dot, mech.robot_axes)
        for chain, rates in zip(self.chains, self.joint_rates(q_dot)):
            v[list(chain.chain.v_indices)] = rates[: chain.chain.n_joints]
        return v


def _body(mechanism: Mechanism, joint_id: int, twist_map: np.ndarray, chain: int | None, position: int | None) -> Body:
    inertia = mechanism.model.inertias[joint_id]
    placement = mechanism.data.oMi[joint_id]
    R = placement.rotation
    return Body(
        name=mechanism.link_name(joint_id),
        mass=float(inertia.mass),
        com=placement.act(inertia.lever),
        inertia=R @ inertia.inertia @ R.T,
        twist_map=twist_map,
        chain=chain,
        position=position,
    )


def metric_weight(metric: str, reference_point: np.ndarray, length: float) -> np.ndarray:
    """``B`` (6x6) with ``|B V|`` the twist norm of ``metric`` for world twists ``V = [w; v_o]``.

    ``"mechanism"``: ``B V = [w; (v_o + w x c) / L]``, the twist about ``reference_point`` ``c``
    (m) with its linear part over ``length`` ``L`` (m). ``"world_origin"``: ``B = I``.
    """
    check_choice("metric", metric, METRICS)
    if metric == "world_origin":
        return np.eye(6)
    B = np.zeros((6, 6))
    B[0:3, 0:3] = np.eye(3)
    B[3:6, 0:3] = -skew(reference_point) / length
    B[3:6, 3:6] = np.eye(3) / length
    return B


def _closure_screws(closure: Closure, placement: pin.SE3) -> list[np.ndarray]:
    point = placement.translation
    if closure.type == "point":
        return [revolute_screw(axis, point) for axis in np.eye(3)]
    if closure.type == "revolute":
        return [revolute_screw(placement.rotation[:, 2], point)]
    return []


def _chain_kinematics(chain: Chain, jacobians: np.ndarray, placements: list[pin.SE3], frame_joints: list[int], weight: np.ndarray, label: str) -> ChainKinematics:
    columns = [twist_from_pinocchio(jacobians[:, i]) for i in chain.v_indices]
    blocks: list[tuple[list[int], list[int], int]] = []  # per closure: (its screws, other side's joints, on platform)
    for closure in chain.closures:
        own = list(range(len(columns), len(columns) + closure.n_screws))
        columns += _closure_screws(closure, placements[closure.chain_frame_id])
        a = list(chain.supports[chain.joint_ids.index(frame_joints[closure.chain_frame_id])]) + own
        b = [] if closure.on_platform else list(chain.supports[chain.joint_ids.index(frame_joints[closure.other_frame_id])])
        blocks.append((a, b, closure.on_platform))
    screws = np.column_stack(columns)
    s = screws.shape[1]
    A, B = np.zeros((6 * len(blocks), s)), np.zeros((6 * len(blocks), 6))
    for k, (a, b, on_platform) in enumerate(blocks):
        rows = slice(6 * k, 6 * k + 6)
        A[rows, a] += screws[:, a]
        A[rows, b] -= screws[:, b]
        if on_platform:
            B[rows] = np.eye(6)
    weights = np.kron(np.eye(len(blocks)), weight)
    singular = np.linalg.svd(weights @ A, compute_uv=False)
    if singular[-1] < RANK_RATIO * singular[0]:
        raise SingularPoseError(f"{label}: chain {chain.name!r} is singular (its screws lose rank; smallest singular value {singular[-1]:.3g})")
    if len(blocks) == 1:  # J_i theta = V: every theta is a motion
        motions = np.vstack([np.eye(s), screws])
    else:
        motions = scipy.linalg.null_space(np.hstack([A, -B]), rcond=RANK_RATIO)
    twists = motions[s:]
    basis, sv, _ = np.linalg.svd(weight @ twists, full_matrices=False)
    basis = basis[:, sv > RANK_RATIO * sv[0]]
    projector = np.linalg.solve(weight, basis @ basis.T @ weight)
    if len(blocks) == 1:
        inverse = np.linalg.inv(screws) if s == 6 else np.linalg.solve((weight @ screws).T @ (weight @ screws), (weight @ screws).T @ weight)
    else:
        inverse = np.linalg.lstsq(A, B @ projector, rcond=None)[0]
    return ChainKinematics(
        chain=chain, screws=screws, inverse=inverse, projector=projector, twist_system=np.linalg.solve(weight, basis), motions=motions,
        closure_matrix=A, closure_platform=B,
    )


def mechanism_kinematics(mechanism: Mechanism, configuration: Configuration, metric: str = "mechanism") -> MechanismKinematics:
    """Chain-wise kinematics of ``mechanism`` at an assembled ``configuration``.

    Args:
        metric: the pseudo-inverse metric, one of :data:`METRICS` (module docstring).

    Raises:
        SingularPoseError: a chain Jacobian ``J_i`` loses rank (naming the chain and pose).
    """
    model, data = mechanism.model, mechanism.data
    pin.computeJointJacobians(model, data, configuration.q)
    pin.updateFramePlacements(model, data)
    jacobians = data.J.copy()
    platform_inertia = model.inertias[mechanism.platform_joint_id]
    r_p = data.oMi[mechanism.platform_joint_id].act(platform_inertia.lever)
    J_p = platform_twist_map(r_p, mechanism.robot_axes)
    platform = _body(mechanism, mechanism.platform_joint_id, J_p, None, None)
    label = f"{mechanism.name} at {configuration.pose}"
    weight = metric_weight(metric, r_p, mechanism.characteristic_length)
    frame_joints = [f.parentJoint for f in model.frames]
    chains = tuple(_chain_kinematics(c, jacobians, data.oMf, frame_joints, weight, label) for c in mechanism.chains)
    links = tuple(
        _body(mechanism, joint_id, ck.link_twist_map(k) @ J_p, ck.chain.index, k)
        for ck in chains
        for k, joint_id in enumerate(ck.chain.joint_ids)
        if model.inertias[joint_id].mass > 0.0
    )
    placement = data.oMi[mechanism.platform_joint_id].copy()
    frame_positions = np.array([f.translation for f in data.oMf])
    frame_rotations = np.array([f.rotation for f in data.oMf])
    return MechanismKinematics(mechanism, configuration, platform, chains, links, jacobians, placement, frame_positions, frame_rotations, metric)
