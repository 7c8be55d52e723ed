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
from .conventions import (
    RANK_RATIO,
    platform_twist_map,
    platform_velocity_to_pinocchio,
    skew,
    twist_from_pinocchio,
)
from .description.mechanism import Chain, Closure, Mechanism
from .errors import SingularPoseError, check_choice
from .options import METRICS, Metric
from .per_mechanism import ThreadData, per_mechanism
from .screws import revolute_screw

__all__ = ["METRICS", "Body", "ChainKinematics", "MechanismKinematics", "mechanism_kinematics", "metric_weight"]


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
    metric: Metric = "mechanism"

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
    def body_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Every body of :attr:`bodies` stacked: masses (kg, b), mass-centre velocity maps
        ``J_v`` (b x 3 x 6), angular maps ``J_w`` (b x 3 x 6), world inertias (b x 3 x 3, kg m^2)."""
        bodies = self.bodies
        maps = np.array([b.twist_map for b in bodies])
        J_w = maps[:, 0:3]
        J_v = maps[:, 3:6] - skew(np.array([b.com for b in bodies])) @ J_w  # v_c = v_o + w x r_c
        return np.array([b.mass for b in bodies]), J_v, J_w, np.array([b.inertia for b in bodies])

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


class _Tables:
    """What the model fixes, read once per mechanism: frame placements on their joints, the
    massive bodies' inertias, each chain's columns and support masks; and the pin.Data this
    module owns (the assembly has its own)."""

    def __init__(self, mechanism: Mechanism) -> None:
        model = mechanism.model
        self._data = ThreadData(model)
        self.frame_parents = np.array([f.parentJoint for f in model.frames])
        self.frame_rotations = np.array([f.placement.rotation for f in model.frames])
        self.frame_translations = np.array([f.placement.translation for f in model.frames])
        self.links = [(c, k, j) for c, chain in enumerate(mechanism.chains) for k, j in enumerate(chain.joint_ids) if model.inertias[j].mass > 0.0]
        joints = [mechanism.platform_joint_id] + [j for _, _, j in self.links]
        self.body_joints = np.array(joints)
        self.mass = np.array([model.inertias[j].mass for j in joints])
        self.lever = np.array([model.inertias[j].lever for j in joints])
        self.inertia = np.array([model.inertias[j].inertia for j in joints])
        self.names = [mechanism.link_name(j) for j in joints]
        self.columns = [np.array(c.v_indices) for c in mechanism.chains]
        self.serial = [c.is_serial_with_one_closure and c.primary_closure.on_platform for c in mechanism.chains]
        # per chain: supports as a 0/1 matrix (joint position x screw), for every link's map at once
        self.support_masks = []
        for chain in mechanism.chains:
            mask = np.zeros((chain.n_joints, chain.n_joints))
            for k, support in enumerate(chain.supports):
                mask[k, list(support)] = 1.0
            self.support_masks.append(mask)

    @property
    def data(self) -> pin.Data:
        """This module's own pin.Data for the mechanism (one per thread)."""
        return self._data.get()


_tables = per_mechanism(_Tables)


def metric_weight(metric: Metric, reference_point: np.ndarray, length: float) -> np.ndarray:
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


def _closure_screws(closure: Closure, position: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    """The closure screws (6 x n) of a closure whose chain-side frame is at ``position`` with
    axes ``rotation`` in the world: a point closure's revolute triad about world x, y, z
    (``[e_k; p x e_k]``), a revolute closure's revolute about the frame's z axis."""
    if closure.type == "point":
        return np.vstack([np.eye(3), skew(position)])
    if closure.type == "revolute":
        return revolute_screw(rotation[:, 2], position)[:, None]
    return np.zeros((6, 0))


def _well_conditioned(matrix: np.ndarray, inverse: np.ndarray) -> bool:
    """A certified bound: ``s_min / s_max >= 1 / (|A|_F |A^-1|_F)``; True when that bound is
    at least :data:`RANK_RATIO` (so the SVD's rank test would pass too). False says nothing:
    the caller then decides by the SVD."""
    bound = 1.0 / (np.linalg.norm(matrix) * np.linalg.norm(inverse))
    return bool(np.isfinite(bound) and bound >= RANK_RATIO)


def _singular(label: str, chain: Chain, singular: np.ndarray) -> SingularPoseError:
    return SingularPoseError(f"{label}: chain {chain.name!r} is singular (its screws lose rank; smallest singular value {singular[-1]:.3g})")


def _serial_chain(chain: Chain, screws: np.ndarray, weight: np.ndarray, weight_inverse: np.ndarray, label: str) -> ChainKinematics:
    """A serial chain closed once on the platform: ``J_i theta = V``, ``J_i = screws``."""
    s = screws.shape[1]
    motions = np.vstack([np.eye(s), screws])
    weighted = weight @ screws
    if s == 6:
        try:
            inverse = np.linalg.inv(screws)
        except np.linalg.LinAlgError:
            inverse = None
        if inverse is not None and _well_conditioned(weighted, inverse @ weight_inverse):
            # full rank, certified without an SVD: the chain follows every twist
            return ChainKinematics(
                chain=chain,
                screws=screws,
                inverse=inverse,
                projector=np.eye(6),
                twist_system=weight_inverse,
                motions=motions,
                closure_matrix=screws,
                closure_platform=np.eye(6),
            )
    basis, singular, _ = np.linalg.svd(weighted, full_matrices=False)
    if singular[-1] < RANK_RATIO * singular[0]:
        raise _singular(label, chain, singular)
    projector = weight_inverse @ basis @ basis.T @ weight
    if s == 6:
        inverse = np.linalg.inv(screws)
    else:
        inverse = np.linalg.solve(weighted.T @ weighted, weighted.T @ weight)
    return ChainKinematics(
        chain=chain,
        screws=screws,
        inverse=inverse,
        projector=projector,
        twist_system=weight_inverse @ basis,
        motions=motions,
        closure_matrix=screws,
        closure_platform=np.eye(6),
    )


def _chain_kinematics(
    chain: Chain,
    screws: np.ndarray,
    positions: np.ndarray,
    rotations: np.ndarray,
    frame_joints: np.ndarray,
    weight: np.ndarray,
    weight_inverse: np.ndarray,
    label: str,
) -> ChainKinematics:
    """Any chain: every closure, seen as a weld once its closure screws are added, gives six
    equations ``A theta = B V`` (``B = I`` for a closure on the platform, 0 inside the chain)."""
    columns = [screws]
    blocks: list[tuple[list[int], list[int], int]] = []  # per closure: (its screws, other side's joints, on platform)
    s = screws.shape[1]
    for closure in chain.closures:
        own = list(range(s, s + closure.n_screws))
        columns.append(_closure_screws(closure, positions[closure.chain_frame_id], rotations[closure.chain_frame_id]))
        s += closure.n_screws
        a = list(chain.supports[chain.joint_ids.index(frame_joints[closure.chain_frame_id])]) + own
        b = [] if closure.on_platform else list(chain.supports[chain.joint_ids.index(frame_joints[closure.other_frame_id])])
        blocks.append((a, b, closure.on_platform))
    screws = np.hstack(columns)
    if len(blocks) == 1 and blocks[0][2] and len(blocks[0][0]) == s:
        return _serial_chain(chain, screws, weight, weight_inverse, label)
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
        raise _singular(label, chain, singular)
    motions = scipy.linalg.null_space(np.hstack([A, -B]), rcond=RANK_RATIO)
    twists = motions[s:]
    basis, sv, _ = np.linalg.svd(weight @ twists, full_matrices=False)
    basis = basis[:, sv > RANK_RATIO * sv[0]]
    projector = weight_inverse @ basis @ basis.T @ weight
    inverse = np.linalg.lstsq(A, B @ projector, rcond=None)[0]
    return ChainKinematics(
        chain=chain,
        screws=screws,
        inverse=inverse,
        projector=projector,
        twist_system=weight_inverse @ basis,
        motions=motions,
        closure_matrix=A,
        closure_platform=B,
    )


def _metric_inverse(metric: str, reference_point: np.ndarray, length: float) -> np.ndarray:
    """``B^-1`` of :func:`metric_weight` in closed form: ``[[I, 0], [skew(c), L I]]``."""
    if metric == "world_origin":
        return np.eye(6)
    inverse = np.zeros((6, 6))
    inverse[0:3, 0:3] = np.eye(3)
    inverse[3:6, 0:3] = skew(reference_point)
    inverse[3:6, 3:6] = length * np.eye(3)
    return inverse


def mechanism_kinematics(mechanism: Mechanism, configuration: Configuration, metric: Metric = "mechanism") -> MechanismKinematics:
    """Chain-wise kinematics of ``mechanism`` at an assembled ``configuration``.

    One ``computeJointJacobians`` call; the joint placements are read once and every frame
    placement, screw, inertia and link map follows from them and from the tables the model
    fixes (joint placements of the frames, inertias, supports), read once per mechanism.

    Args:
        metric: the pseudo-inverse metric, one of :data:`METRICS` (module docstring).

    Raises:
        SingularPoseError: a chain Jacobian ``J_i`` loses rank (naming the chain and pose).
    """
    tables = _tables(mechanism)
    model, data = mechanism.model, tables.data
    pin.computeJointJacobians(model, data, configuration.q)
    jacobians = data.J.copy()
    placements = np.array([m.homogeneous for m in data.oMi])  # (njoints, 4, 4)
    joint_rotations, joint_positions = placements[:, 0:3, 0:3], placements[:, 0:3, 3]
    parents = tables.frame_parents
    frame_rotations = joint_rotations[parents] @ tables.frame_rotations
    frame_positions = np.einsum("fij,fj->fi", joint_rotations[parents], tables.frame_translations) + joint_positions[parents]
    # bodies: mass centres and inertias in the world
    body_rotations = joint_rotations[tables.body_joints]
    coms = np.einsum("bij,bj->bi", body_rotations, tables.lever) + joint_positions[tables.body_joints]
    inertias = body_rotations @ tables.inertia @ body_rotations.transpose(0, 2, 1)
    r_p = coms[0]
    J_p = platform_twist_map(r_p, mechanism.robot_axes)
    label = f"{mechanism.name} at {configuration.pose}"
    weight = metric_weight(metric, r_p, mechanism.characteristic_length)
    weight_inverse = _metric_inverse(metric, r_p, mechanism.characteristic_length)
    screws = twist_from_pinocchio(jacobians)  # every joint's unit screw [w; v_o], world
    chains = tuple(
        _chain_kinematics(c, screws[:, columns], frame_positions, frame_rotations, parents, weight, weight_inverse, label)
        for c, columns in zip(mechanism.chains, tables.columns)
    )
    # every link's twist map at once, chain by chain: sum over its supports of $_j e_j J_i^+
    link_maps = [np.einsum("ij,kj,jl->kil", ck.screws[:, : mask.shape[1]], mask, ck.inverse[: mask.shape[1]]) for ck, mask in zip(chains, tables.support_masks)]
    platform = Body(name=tables.names[0], mass=float(tables.mass[0]), com=r_p, inertia=inertias[0], twist_map=J_p)
    links = tuple(
        Body(name=tables.names[b], mass=float(tables.mass[b]), com=coms[b], inertia=inertias[b], twist_map=link_maps[c][k] @ J_p, chain=c, position=k)
        for b, (c, k, _) in enumerate(tables.links, start=1)
    )
    placement = data.oMi[mechanism.platform_joint_id].copy()
    return MechanismKinematics(mechanism, configuration, platform, chains, links, jacobians, placement, frame_positions, frame_rotations, metric)
