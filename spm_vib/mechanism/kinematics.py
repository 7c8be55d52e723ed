"""Chain-wise kinematics (paper Eq. 5-10, docs/method.md section 2), over a stack of poses.

At an assembled configuration, every chain's unit screws are read from Pinocchio's joint
Jacobians in the world frame (converted to ``[w; v_o]``); a point closure adds three unit
revolute screws through the spherical joint's centre. ``J_i`` (6 x s) is inverted (s = 6) or
pseudo-inverted (s < 6, full column rank required), and each link's twist, angular-velocity and
mass-centre-velocity maps onto the platform coordinates ``q_dot = [w; v_c]`` follow.

One implementation serves one pose and many: :func:`kinematics_stack` computes everything for
N poses at once, as array operations over a leading pose axis, from the joint placements and
joint screws of every pose (:func:`tree_arrays`); :func:`mechanism_kinematics` is a stack of
one. A pose at which a chain is singular does not stop the stack: its
:class:`~spm_vib.base.errors.SingularPoseError` is kept in :attr:`KinematicsStack.failures` and the
pose's arrays hold finite placeholders (see :class:`KinematicsStack`).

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

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np
import pinocchio as pin

from ..base.conventions import RANK_RATIO, format_singular_value, platform_twist_map, platform_velocity_to_pinocchio, skew, twist_from_pinocchio
from ..base.errors import InvalidArgumentError, NonFiniteResultError, SingularPoseError, SpmVibError, check_choice
from ..base.options import METRICS, Metric
from ..description.mechanism import Chain, Mechanism, check_mechanism
from ..numerics import kernels
from ..numerics.screws import revolute_screw
from ..numerics.stacked_linalg import certified, full_rank_by_svd, inverses, null_space
from .assembly import Configuration
from .per_mechanism import per_mechanism
from .tree_kinematics import TreePlacements, tree_kinematics

__all__ = [
    "METRICS",
    "Body",
    "ChainKinematics",
    "ChainStack",
    "KinematicsStack",
    "MechanismKinematics",
    "body_joints",
    "kinematics_stack",
    "mechanism_kinematics",
    "point_velocity_maps",
    "tree_arrays",
]


def point_velocity_maps(twist_maps: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Velocity maps (..., 3, k) of body points ``r`` (..., 3; m) from the bodies' twist maps
    ``J`` (..., 6, k): ``rows 4-6 of J - skew(r) J_w``, i.e. ``v_r = v_o + w x r``
    (docs/method.md section 2); for the mass centres, ``J_v``."""
    twist_maps, points = np.asarray(twist_maps, dtype=float), np.asarray(points, dtype=float)
    shape = np.broadcast_shapes(twist_maps.shape[:-2], points.shape[:-1])
    k, count = twist_maps.shape[-1], math.prod(shape)
    out = np.empty(shape + (3, k))
    kernels.point_velocity_maps(
        np.ascontiguousarray(np.broadcast_to(twist_maps, shape + (6, k))).reshape(count, 6, k),
        np.ascontiguousarray(np.broadcast_to(points, shape + (3,))).reshape(count, 3),
        out.reshape(count, 3, k),
    )
    return out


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
        return point_velocity_maps(self.twist_map, self.com)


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
            chain ``J_i^-1`` or ``(W J_i)^+ W`` in the metric ``W`` of :func:`_metric_pair`; in
            general ``A^+ B P`` with ``P`` the projector below.
        projector: 6 x 6, ``P``: the twist the chain follows for a platform twist, the projection
            (orthogonal in the metric) on its twist system.
        twist_system: 6 x d, a basis of the platform twists the chain can follow.
        motions: (s + 6) x d', a basis of the chain's motions ``[theta; V]``.
        closure_matrix, closure_platform: ``A`` (6c x s) and ``B`` (6c x 6) of its closures.
        link_maps: n_joints x 6 x 6, per joint position ``k`` the map ``sum_{j in support(k)}
            $_ij e_j J_i^+`` (Eq. 9) from the platform twist to the twist of the link joint
            ``k`` carries.
    """

    chain: Chain
    screws: np.ndarray
    inverse: np.ndarray
    projector: np.ndarray
    twist_system: np.ndarray
    motions: np.ndarray
    closure_matrix: np.ndarray
    closure_platform: np.ndarray
    link_maps: np.ndarray

    def closure_error(self, twist: np.ndarray) -> float:
        """``|A J_i^+ V - B V|`` (m/s or rad/s): zero when the chain's rates close every loop for ``V``."""
        return float(np.linalg.norm(self.closure_matrix @ (self.inverse @ twist) - self.closure_platform @ twist))

    def joint_rates(self, twist: np.ndarray) -> np.ndarray:
        """Screw rates ``theta = J_i^+ V`` (rad/s or m/s) for a platform twist ``V = [w; v_o]``."""
        return self.inverse @ twist

    def follow_error(self, twist: np.ndarray) -> float:
        """``|P V - V|``: zero for a twist the chain can follow."""
        return float(np.linalg.norm(self.projector @ twist - twist))


@dataclass(frozen=True)
class MechanismKinematics:
    """Chain-wise kinematics of a whole mechanism at one configuration.

    Attributes:
        configuration: the configuration (``None`` for a pose of a :class:`KinematicsStack`
            built without configurations).
        platform: the platform as a :class:`Body` (``twist_map = J_p``).
        chains: one :class:`ChainKinematics` per chain.
        links: every chain link with mass, as :class:`Body`.
        tree_jacobians: Pinocchio's world joint Jacobians (6 x nv, ``[v; w]``), kept for the
            wrench geometry.
        platform_placement: the platform joint frame in the world.
        frame_positions: origin of every Pinocchio frame in the world (nframes x 3, m).
        frame_rotations: axes of every Pinocchio frame in the world (nframes x 3 x 3).
        metric: the pseudo-inverse metric, one of :data:`METRICS`.
        given_label: how messages name the robot and pose, or ``None`` for :attr:`label`'s default.
    """

    mechanism: Mechanism
    configuration: Configuration | None
    platform: Body
    chains: tuple[ChainKinematics, ...]
    links: tuple[Body, ...]
    tree_jacobians: np.ndarray
    platform_placement: pin.SE3
    frame_positions: np.ndarray
    frame_rotations: np.ndarray
    metric: Metric = "mechanism"
    given_label: str | None = None

    @property
    def label(self) -> str:
        """How messages name the robot and pose: ``"<robot> at <pose>"`` unless given."""
        if self.given_label is not None:
            return self.given_label
        assert self.configuration is not None, "KinematicsStack.at labels the kinematics of a pose without a configuration"
        return f"{self.mechanism.name} at {self.configuration.pose}"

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
        coms = np.array([b.com for b in bodies])
        return np.array([b.mass for b in bodies]), point_velocity_maps(maps, coms), maps[:, 0:3], np.array([b.inertia for b in bodies])

    @cached_property
    def followable_basis(self) -> np.ndarray:
        """``T`` (6 x d, orthonormal columns): platform velocities ``q_dot`` every chain can follow."""
        basis, _ = _followable_basis(self.J_p[None], [c.projector[None] for c in self.chains])
        return basis[0]

    def tree_velocity(self, q_dot: np.ndarray) -> np.ndarray:
        """Pinocchio tree velocity (nv) driven by a followable ``q_dot``: free-flyer plus chain joint rates."""
        mech = self.mechanism
        v = np.zeros(mech.model.nv)
        i = mech.model.idx_vs[mech.platform_joint_id]
        v[i : i + 6] = platform_velocity_to_pinocchio(self.platform_placement, self.platform.com, q_dot, mech.robot_axes)
        for chain, rates in zip(self.chains, self.joint_rates(q_dot)):
            v[list(chain.chain.v_indices)] = rates[: chain.chain.n_joints]
        return v


@dataclass(frozen=True)
class ChainStack:
    """One chain at N poses: the arrays of :class:`ChainKinematics` with a leading pose axis.

    A basis whose size may change from pose to pose (the twist system and the motions of a
    chain with loops inside, at special poses) is zero padded to the largest size in the stack,
    its columns at pose ``n`` being the first ``twist_dims[n]`` (``motion_dims[n]``) ones. At a
    pose where the chain is singular the arrays hold finite placeholders: ``inverse = 0`` (so
    every link map is 0), ``projector = I``, no twist system nor motion (dims 0).

    Attributes:
        screws: N x 6 x s. inverse: N x s x 6. projector: N x 6 x 6.
        twist_system: N x 6 x d_max, twist_dims: N. motions: N x (s + 6) x d'_max, motion_dims: N.
        closure_matrix: N x 6c x s. closure_platform: 6c x 6, the same at every pose.
        link_maps: N x n_joints x 6 x 6.
    """

    chain: Chain
    screws: np.ndarray
    inverse: np.ndarray
    projector: np.ndarray
    twist_system: np.ndarray
    twist_dims: np.ndarray
    motions: np.ndarray
    motion_dims: np.ndarray
    closure_matrix: np.ndarray
    closure_platform: np.ndarray
    link_maps: np.ndarray

    def select(self, rows: np.ndarray) -> ChainStack:
        """The chain at the poses ``rows`` (indices) only, in their order."""
        return dataclasses.replace(self, **{name: getattr(self, name)[rows] for name in _PER_CHAIN_FIELDS})

    def at(self, i: int) -> ChainKinematics:
        """The chain at pose ``i`` (views of the stack's arrays)."""
        return ChainKinematics(
            chain=self.chain,
            screws=self.screws[i],
            inverse=self.inverse[i],
            projector=self.projector[i],
            twist_system=self.twist_system[i, :, : self.twist_dims[i]],
            motions=self.motions[i, :, : self.motion_dims[i]],
            closure_matrix=self.closure_matrix[i],
            closure_platform=self.closure_platform,
            link_maps=self.link_maps[i],
        )


class _Tables:
    """What the model fixes, read once per mechanism: the frames' joints, the massive bodies' inertias, each chain's columns and closure layout."""

    def __init__(self, mechanism: Mechanism) -> None:
        model = mechanism.model
        self.frame_parents = np.array([f.parentJoint for f in model.frames])
        self.links = [(c, k, j) for c, chain in enumerate(mechanism.chains) for k, j in enumerate(chain.joint_ids) if model.inertias[j].mass > 0.0]
        joints = [mechanism.platform_joint_id] + [j for _, _, j in self.links]
        self.body_joints = np.array(joints)
        self.mass = np.array([model.inertias[j].mass for j in joints])
        self.lever = np.array([model.inertias[j].lever for j in joints])
        self.inertia = np.array([model.inertias[j].inertia for j in joints])
        self.names = [mechanism.link_name(j) for j in joints]
        # chains of the same layout (the legs of a symmetric robot) are solved as one stack
        groups: dict[_Layout, list[int]] = {}
        for c, chain in enumerate(mechanism.chains):
            groups.setdefault(_layout(chain, self.frame_parents), []).append(c)
        # per group: its layout, chains, their velocity columns and closure frames, and its
        # massive links: their rows in the group's link maps of a pose (member j's joint
        # position k at j * n_joints + k) and their body indices
        self.groups = []
        for layout, members in groups.items():
            massive = [(j * layout.n_joints + k, b) for j, c in enumerate(members) for b, (c2, k, _) in enumerate(self.links, 1) if c2 == c]
            self.groups.append(
                (
                    layout,
                    members,
                    np.array([mechanism.chains[c].v_indices for c in members]),
                    np.array([[closure.chain_frame_id for closure in mechanism.chains[c].closures] for c in members], dtype=int),
                    np.array([row for row, _ in massive], dtype=int),
                    np.array([b for _, b in massive], dtype=int),
                )
            )


_tables = per_mechanism(_Tables)


def body_joints(mechanism: Mechanism) -> np.ndarray:
    """The Pinocchio joint that carries each body of the kinematics (b: the platform, then every
    massive chain link; the order of :attr:`KinematicsStack.masses`)."""
    return _tables(mechanism).body_joints


def _metric_pair(metric: str, reference_point: np.ndarray, length: float) -> tuple[np.ndarray, np.ndarray]:
    """The metric weight ``B`` (6x6) and ``B^-1`` in closed form, ``[[I, 0], [skew(c), L I]]``,
    stacked like ``reference_point`` (..., 3).

    ``|B V|`` is the twist norm of ``metric`` for world twists ``V = [w; v_o]``:
    ``"mechanism"``: ``B V = [w; (v_o + w x c) / L]``, the twist about ``reference_point`` ``c``
    (m) with its linear part over ``length`` ``L`` (m); ``"world_origin"``: ``B = I``."""
    diagonals = _metric_diagonals(metric, length)
    B, inverse = np.empty(reference_point.shape[:-1] + (6, 6)), np.empty(reference_point.shape[:-1] + (6, 6))
    B[...], inverse[...] = diagonals
    if metric != "world_origin":
        S = skew(reference_point)
        B[..., 3:6, 0:3], inverse[..., 3:6, 0:3] = -S / length, S
    return B, inverse


@lru_cache(maxsize=64)
def _metric_diagonals(metric: str, length: float) -> tuple[np.ndarray, np.ndarray]:
    """The block-diagonal parts (6x6, read-only) of ``B`` and ``B^-1``: ``diag(I, I / L)`` and
    ``diag(I, L I)`` (``I`` for ``"world_origin"``), fixed by the metric and length."""
    B, inverse = np.eye(6), np.eye(6)
    if metric != "world_origin":
        B[3:6, 3:6], inverse[3:6, 3:6] = np.eye(3) / length, length * np.eye(3)
    B.setflags(write=False)
    inverse.setflags(write=False)
    return B, inverse


def _followable_basis(J_p: np.ndarray, projectors: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """``T`` (N x 6 x d_max) and ``d`` (N): the null space of the stacked ``(I - P_i) J_p`` over
    every chain (docs/method.md section 2), zero padded as :func:`null_space` pads."""
    blocks = np.concatenate([(np.eye(6) - P) @ J_p for P in projectors], axis=-2)
    return null_space(blocks, RANK_RATIO, floor=1.0)


def _singular(label: str, chain: Chain, smallest: float) -> SingularPoseError:
    return SingularPoseError(
        f"{label}: chain {chain.name!r} is singular (its screws lose rank; smallest singular value {format_singular_value(smallest)})",
        chain=chain.name,
        value=float(smallest),
    )


@dataclass
class _Solved:
    """A chain's inverse, projector and twist system at N poses, and per pose the smallest
    singular value where the chain is singular (NaN where it is regular)."""

    inverse: np.ndarray
    projector: np.ndarray
    twist_system: np.ndarray
    twist_dims: np.ndarray
    smallest: np.ndarray


def _triad_inverse(screws: np.ndarray, centre: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``J_i^-1`` (N x 6 x 6) of chains ``J_i = [a, T]`` whose last three screws are a point
    closure's triad ``T = [I; skew(p)]`` about ``centre`` ``p`` (N x 3, m), and which exist (N, bool).

    ``J_i [t_a; t_T] = [w; v_o]`` gives ``t_T = w - a_w t_a`` and ``S t_a = v_o - p x w`` with
    ``S = a_v - skew(p) a_w`` (3 x 3: the first three screws' velocities at ``p``), so
    ``J_i^-1 = [[-X skew(p), X], [I + a_w X skew(p), -a_w X]]``, ``X = S^-1`` in closed form
    (rows ``s_1 x s_2``, ``s_2 x s_0``, ``s_0 x s_1`` over ``det S``, ``s_k`` the columns of
    ``S``): the compiled loop :func:`spm_vib.numerics.kernels.triad_inverse`. Where ``det S = 0`` (or is
    not finite) the inverse is left zero.
    """
    screws, centre = np.ascontiguousarray(screws, dtype=float), np.ascontiguousarray(centre, dtype=float)  # the loop's one layout
    inverse, invertible = np.empty(screws.shape), np.empty(len(screws), dtype=bool)
    kernels.triad_inverse(screws, centre, inverse, invertible)
    return inverse, invertible


def _thin_qr(matrices: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(Q, R, R^-1, invertible)`` of the thin QR of each matrix (N x 6 x s, s < 6), by the
    compiled loop :func:`spm_vib.numerics.kernels.qr_with_inverse` (``R^-1`` zero where ``R`` is singular)."""
    matrices = np.ascontiguousarray(matrices, dtype=float)
    n, m, s = matrices.shape
    Q, R, R_inverse, invertible = np.empty((n, m, s)), np.empty((n, s, s)), np.empty((n, s, s)), np.empty(n, dtype=bool)
    kernels.qr_with_inverse(matrices, Q, R, R_inverse, invertible)
    return Q, R, R_inverse, invertible


def _serial_chain(screws: np.ndarray, weight: np.ndarray, weight_inverse: np.ndarray, centre: np.ndarray | None) -> _Solved:
    """A serial chain closed once on the platform: ``J_i theta = V``, ``J_i = screws`` (N x 6 x s);
    ``centre`` (N x 3) when the closure is a point closure (its triad the last three screws).

    Where the certified bound of :func:`~spm_vib.numerics.stacked_linalg.certified` holds: for ``s = 6``,
    ``J_i^-1`` (the chain follows every twist; by :func:`_triad_inverse` for a point closure);
    for ``s < 6``, from ``W J_i = Q R``, ``J_i^+ = R^-1 Q^T W`` and ``P = W^-1 Q Q^T W``.
    Elsewhere the SVD ``W J_i = U S V^T`` decides the rank and gives ``J_i^+ = V S^-1 U^T W``,
    ``P = W^-1 U U^T W`` (docs/method.md section 2).
    """
    n_poses, _, s = screws.shape
    weighted = weight @ screws
    if s == 6:
        inverse, invertible = inverses(screws) if centre is None else _triad_inverse(screws, centre)
        sure = certified(weighted, inverse @ weight_inverse, invertible)
        projector, twist_system = np.repeat(np.eye(6)[None], n_poses, axis=0), weight_inverse
    else:
        basis, R, R_inverse, invertible = _thin_qr(weighted)
        sure = certified(R, R_inverse, invertible)  # R has the singular values of W J_i
        spread = basis.transpose(0, 2, 1) @ weight
        inverse, projector, twist_system = R_inverse @ spread, weight_inverse @ basis @ spread, weight_inverse @ basis
    solved = _Solved(inverse, projector, twist_system, np.full(n_poses, twist_system.shape[2]), np.full(n_poses, np.nan))
    if sure.all():  # the usual case
        return solved
    solved.twist_system = twist_system.copy()  # not the caller's weight_inverse
    poses = np.flatnonzero(~sure)
    basis, singular, vt = np.linalg.svd(weighted[poses], full_matrices=False)
    regular = full_rank_by_svd(singular)
    failed = poses[~regular]
    solved.smallest[failed] = singular[~regular, -1]
    solved.inverse[failed], solved.projector[failed], solved.twist_system[failed], solved.twist_dims[failed] = 0.0, np.eye(6), 0.0, 0
    poses, basis, singular, vt = poses[regular], basis[regular], singular[regular], vt[regular]
    W, W_inverse = weight[poses], weight_inverse[poses]
    spread = basis.transpose(0, 2, 1) @ W
    solved.projector[poses] = W_inverse @ basis @ spread
    solved.inverse[poses] = vt.transpose(0, 2, 1) @ (spread / singular[:, :, None])
    solved.twist_system[poses] = W_inverse @ basis
    return solved


def _general_chain(A: np.ndarray, B: np.ndarray, weight: np.ndarray, weight_inverse: np.ndarray, n_closures: int) -> tuple[_Solved, np.ndarray, np.ndarray]:
    """Any chain from its closure equations ``A theta = B V`` (A: N x 6c x s, B: 6c x 6): the
    rank of ``diag(W) A`` decides; the motions are the null space of ``[A, -B]``, the twist
    system the span of their twists, ``P`` its projector in the metric ``W``, and
    ``theta = A^+ B P V`` (docs/method.md section 2, chains with loops inside).

    Returns:
        the solved chain, the motions (N x (s + 6) x d'_max, padded) and their dims.
    """
    n_poses, _, s = A.shape
    weights = np.zeros((n_poses, 6 * n_closures, 6 * n_closures))
    for k in range(n_closures):
        weights[:, 6 * k : 6 * k + 6, 6 * k : 6 * k + 6] = weight
    singular = np.linalg.svd(weights @ A, compute_uv=False)
    regular = full_rank_by_svd(singular)
    smallest = np.where(regular, np.nan, singular[:, -1])
    motions, motion_dims = null_space(np.concatenate([A, np.broadcast_to(-B, (n_poses, *B.shape))], axis=2), RANK_RATIO)
    twists = weight @ motions[:, s:]
    if twists.shape[2]:
        basis, singular, _ = np.linalg.svd(twists, full_matrices=False)
        kept = singular > RANK_RATIO * singular[:, :1]
        twist_dims = np.sum(kept, axis=1)
        basis = (basis * kept[:, None, :])[:, :, : int(twist_dims.max()) if n_poses else 0]
    else:
        basis, twist_dims = np.zeros((n_poses, 6, 0)), np.zeros(n_poses, dtype=int)
    projector = weight_inverse @ basis @ basis.transpose(0, 2, 1) @ weight
    Q, R = np.linalg.qr(A)
    R[~regular] = np.eye(s)  # placeholders: a singular chain's R may not be invertible
    inverse = np.linalg.solve(R, Q.transpose(0, 2, 1) @ (B @ projector))  # A^+ B P, A of full column rank
    inverse[~regular] = 0.0
    projector[~regular] = np.eye(6)
    twist_system = weight_inverse @ basis
    twist_system[~regular], twist_dims[~regular], motion_dims[~regular] = 0.0, 0, 0
    return _Solved(inverse, projector, twist_system, twist_dims, smallest), motions, motion_dims


@dataclass(frozen=True)
class _Layout:
    """What a chain's closure equations look like, fixed by the model (docs/method.md section 2);
    chains with equal layouts are solved as one stack.

    Attributes:
        n_joints: the chain's joints.
        closure_types: per closure, ``"point"``, ``"revolute"`` or ``"weld"``.
        blocks: per closure, the chain screws in its chain-side rows (the supports of its
            chain-side frame's joint, then its own closure screws), the joints of its other
            side's link (none on the platform), and whether it closes on the platform.
        serial: one closure, on the platform, using every screw: ``A = J_i``, ``B = I``.
        supports: per joint position, the joint positions from the base to it.
    """

    n_joints: int
    closure_types: tuple[str, ...]
    blocks: tuple[tuple[tuple[int, ...], tuple[int, ...], bool], ...]
    serial: bool
    supports: tuple[tuple[int, ...], ...]

    @cached_property
    def B(self) -> np.ndarray:
        """``B`` (6c x 6): ``I`` in the rows of a closure on the platform."""
        B = np.zeros((6 * len(self.blocks), 6))
        for k, (_, _, on_platform) in enumerate(self.blocks):
            if on_platform:
                B[6 * k : 6 * k + 6] = np.eye(6)
        return B

    @cached_property
    def mask(self) -> np.ndarray:
        """The supports as a 0/1 matrix (joint position x joint), for every link's map at once."""
        mask = np.zeros((self.n_joints, self.n_joints))
        for k, support in enumerate(self.supports):
            mask[k, list(support)] = 1.0
        return mask


def _layout(chain: Chain, frame_joints: np.ndarray) -> _Layout:
    """The :class:`_Layout` of ``chain``; ``frame_joints``: every frame's parent joint."""
    blocks = []
    s = len(chain.joint_ids)
    for closure in chain.closures:
        own = tuple(range(s, s + closure.n_screws))
        s += closure.n_screws
        a = tuple(chain.supports[chain.joint_ids.index(frame_joints[closure.chain_frame_id])]) + own
        b = () if closure.on_platform else tuple(chain.supports[chain.joint_ids.index(frame_joints[closure.other_frame_id])])
        blocks.append((a, b, bool(closure.on_platform)))
    serial = len(blocks) == 1 and blocks[0][2] and len(blocks[0][0]) == s
    supports = tuple(tuple(int(j) for j in support) for support in chain.supports)
    return _Layout(len(chain.joint_ids), tuple(c.type for c in chain.closures), tuple(blocks), serial, supports)


def _closure_screws(kind: str, positions: np.ndarray, rotations: np.ndarray | None) -> np.ndarray:
    """The closure screws (M x 6 x n) of a closure of type ``kind`` whose chain-side frame is at
    ``positions`` (M x 3) with axes ``rotations`` (M x 3 x 3; read by a revolute closure only) in the world: a point closure's
    revolute triad about world x, y, z (``[e_k; p x e_k]``), a revolute closure's revolute about
    the frame's z axis, none for a weld."""
    if kind == "point":
        screws = np.zeros((len(positions), 6, 3))
        screws[:, 0:3] = np.eye(3)
        screws[:, 3:6] = skew(positions)
        return screws
    if kind == "revolute":
        assert rotations is not None, "the rotations are given for a revolute closure"
        return revolute_screw(rotations[:, :, 2], positions)[:, :, None]
    return np.zeros((len(positions), 6, 0))


def _chain_stack(
    chain: Chain,
    layout: _Layout,
    screws: np.ndarray,
    closure_positions: np.ndarray,
    closure_rotations: np.ndarray | None,
    weight: np.ndarray,
    weight_inverse: np.ndarray,
) -> tuple[ChainStack, np.ndarray]:
    """M chains of one layout (M = poses x chains) from their joint screws (M x 6 x n_joints),
    their closures' chain-side frames (M x c x 3, and M x c x 3 x 3 or ``None`` without a
    revolute closure) and the metric (M x 6 x 6).
    Every closure, seen as a weld once its closure screws are added, gives six equations
    ``A theta = B V`` (``B = I`` for a closure on the platform, 0 inside the chain).

    Returns:
        the chains (as one :class:`ChainStack` of M, named after ``chain``, one chain of the layout:
        :func:`_members` names each), and per chain the smallest
        singular value where it is singular (NaN elsewhere).
    """
    n = len(screws)
    closure_screws = [
        _closure_screws(kind, closure_positions[:, k], None if closure_rotations is None else closure_rotations[:, k])
        for k, kind in enumerate(layout.closure_types)
    ]
    screws = np.concatenate([screws, *closure_screws], axis=2)
    s, B = screws.shape[2], layout.B
    if layout.serial:
        solved = _serial_chain(screws, weight, weight_inverse, closure_positions[:, 0] if layout.closure_types == ("point",) else None)
        A = screws
        motions, motion_dims = np.zeros((n, s + 6, s)), np.full(n, s)
        motions[:, :s], motions[:, s:] = np.eye(s), screws
        motion_dims[np.isfinite(solved.smallest)] = 0
    else:
        A = np.zeros((n, len(B), s))
        for k, (a, b, _) in enumerate(layout.blocks):
            rows = slice(6 * k, 6 * k + 6)
            A[:, rows, list(a)] += screws[:, :, list(a)]
            A[:, rows, list(b)] -= screws[:, :, list(b)]
        solved, motions, motion_dims = _general_chain(A, B, weight, weight_inverse, len(layout.blocks))
    joints = layout.n_joints
    # every link's map at once: sum over its supports of $_j e_j J_i^+ (Eq. 9)
    link_maps = np.empty((n, joints, 6, 6))
    kernels.link_maps(np.ascontiguousarray(screws), np.ascontiguousarray(solved.inverse), layout.mask, link_maps)
    stack = ChainStack(
        chain=chain,
        screws=screws,
        inverse=solved.inverse,
        projector=solved.projector,
        twist_system=solved.twist_system,
        twist_dims=solved.twist_dims,
        motions=motions,
        motion_dims=motion_dims,
        closure_matrix=A,
        closure_platform=B,
        link_maps=link_maps,
    )
    return stack, solved.smallest


def _members(group: ChainStack, chains: Sequence[Chain]) -> list[ChainStack]:
    """Each chain of a group solved as one stack (poses major, chains minor): views."""
    size = len(chains)
    arrays = {name: getattr(group, name) for name in _PER_CHAIN_FIELDS}
    if size == 1:
        return [ChainStack(chain=chains[0], closure_platform=group.closure_platform, **arrays)]
    # chain j at pose n is row n * size + j: the rows j, j + size, ...
    return [
        ChainStack(chain=chain, closure_platform=group.closure_platform, **{name: array[j::size] for name, array in arrays.items()})
        for j, chain in enumerate(chains)
    ]


#: The arrays of a :class:`ChainStack` with one entry per pose and chain.
_PER_CHAIN_FIELDS = tuple(f.name for f in dataclasses.fields(ChainStack) if f.name not in ("chain", "closure_platform"))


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
    """One chain at one pose: :func:`_chain_stack` on a stack of one.

    Raises:
        SingularPoseError: the chain loses rank (naming it and ``label``).
    """
    frames = [c.chain_frame_id for c in chain.closures]
    stack, smallest = _chain_stack(
        chain, _layout(chain, frame_joints), screws[None], positions[None, frames], rotations[None, frames], weight[None], weight_inverse[None]
    )
    if np.isfinite(smallest[0]):
        raise _singular(label, chain, smallest[0])
    return stack.at(0)


@dataclass(frozen=True)
class KinematicsStack:
    """Chain-wise kinematics of a mechanism at N poses, every array with a leading pose axis.

    Failed poses (:attr:`failures`) hold finite placeholders, so that every later stage runs on
    the whole stack without raising: a singular chain has ``inverse = 0`` (its links' maps are
    0), ``projector = I`` and no twist system; a pose with non-finite input is computed from
    identity placements and zero screws. Their values mean nothing: read :attr:`failures`.

    Attributes:
        labels: per pose, how messages name the robot and pose, or ``None``: from the
            configurations, on demand (:meth:`label`).
        configurations: per pose, the configuration, or ``None``.
        joint_rotations: N x njoints x 3 x 3, joint_translations: N x njoints x 3 (m): every
            Pinocchio joint's placement in the world (``data.oMi``).
        screws: N x 6 x nv, every tree joint's unit screw ``[w; v_o]`` (world).
        frame_positions: N x nframes x 3 (m). :attr:`frame_rotations` (on demand).
        masses: b (kg), the platform then every massive chain link (the order of
            :attr:`MechanismKinematics.bodies`).
        coms: N x b x 3 (m). inertias: N x b x 3 x 3 (kg m^2, about the mass centres, world axes).
        twist_maps: N x b x 6 x 6, body twist per ``q_dot`` (``twist_maps[:, 0] = J_p``, Eq. 5, 9).
        chains: one :class:`ChainStack` per chain.
        failures: per pose ``None``, or the error the one-pose path raises
            (:class:`~spm_vib.base.errors.SingularPoseError`, or
            :class:`~spm_vib.base.errors.NonFiniteResultError` for non-finite input).
    """

    mechanism: Mechanism
    metric: Metric
    labels: tuple[str, ...] | None
    configurations: Sequence[Configuration | None]
    joint_rotations: np.ndarray
    joint_translations: np.ndarray
    screws: np.ndarray
    frame_positions: np.ndarray
    masses: np.ndarray
    coms: np.ndarray
    inertias: np.ndarray
    twist_maps: np.ndarray
    chains: tuple[ChainStack, ...]
    failures: tuple[SpmVibError | None, ...]

    @property
    def n_poses(self) -> int:
        return len(self.joint_rotations)

    @cached_property
    def frame_rotations(self) -> np.ndarray:
        """N x nframes x 3 x 3, the axes of every Pinocchio frame in the world."""
        return tree_kinematics(self.mechanism).frames(TreePlacements(self.joint_rotations, self.joint_translations)).rotations

    def label(self, i: int) -> str:
        """How messages name the robot and pose ``i``: ``"<robot> at <pose>"`` (``"<robot> at pose <i>"`` without configuration)."""
        return _label(self.mechanism, self.labels, self.configurations, i)

    @property
    def ok(self) -> np.ndarray:
        """Per pose (N, bool): no failure."""
        return np.array([f is None for f in self.failures], dtype=bool)

    @property
    def J_p(self) -> np.ndarray:
        """N x 6 x 6, paper Eq. 5: ``V_p = J_p q_dot``."""
        return self.twist_maps[:, 0]

    @cached_property
    def tree_jacobians(self) -> np.ndarray:
        """N x 6 x nv, Pinocchio's world joint Jacobians ``[v; w]`` (for the wrench geometry)."""
        return twist_from_pinocchio(self.screws, axis=1)

    @cached_property
    def body_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """As :attr:`MechanismKinematics.body_arrays`, stacked: masses (b), ``J_v`` (N x b x 3 x 6),
        ``J_w`` (N x b x 3 x 6), inertias (N x b x 3 x 3)."""
        return self.masses, point_velocity_maps(self.twist_maps, self.coms), self.twist_maps[:, :, 0:3], self.inertias

    @cached_property
    def followable(self) -> tuple[np.ndarray, np.ndarray]:
        """``(T, d)``: :attr:`MechanismKinematics.followable_basis` at every pose, T (N x 6 x
        d_max) zero padded beyond the ``d[i]`` columns of pose ``i`` (d may differ from pose to
        pose only where the degrees of freedom change, at singular poses)."""
        return _followable_basis(self.J_p, [c.projector for c in self.chains])

    def select(self, rows: np.ndarray) -> KinematicsStack:
        """The stack of the poses ``rows`` (indices) only, in their order: what
        :func:`kinematics_stack` gives for those poses alone."""
        rows = np.asarray(rows, dtype=int)
        per_pose = ("joint_rotations", "joint_translations", "screws", "frame_positions", "coms", "inertias", "twist_maps")
        return dataclasses.replace(
            self,
            labels=None if self.labels is None else tuple(self.labels[i] for i in rows),
            configurations=tuple(self.configurations[i] for i in rows),
            chains=tuple(c.select(rows) for c in self.chains),
            failures=tuple(self.failures[i] for i in rows),
            **{name: getattr(self, name)[rows] for name in per_pose},
        )

    def at(self, i: int) -> MechanismKinematics:
        """The kinematics at pose ``i`` (views of the stack's arrays).

        Raises:
            SpmVibError: the pose's failure, if it failed.
        """
        failure = self.failures[i]
        if failure is not None:
            raise failure
        mech, tables = self.mechanism, _tables(self.mechanism)
        names, masses = tables.names, self.masses
        platform = Body(name=names[0], mass=float(masses[0]), com=self.coms[i, 0], inertia=self.inertias[i, 0], twist_map=self.twist_maps[i, 0])
        links = tuple(
            Body(name=names[b], mass=float(masses[b]), com=self.coms[i, b], inertia=self.inertias[i, b], twist_map=self.twist_maps[i, b], chain=c, position=k)
            for b, (c, k, _) in enumerate(tables.links, start=1)
        )
        joint = mech.platform_joint_id
        return MechanismKinematics(
            mechanism=mech,
            configuration=self.configurations[i],
            platform=platform,
            chains=tuple(c.at(i) for c in self.chains),
            links=links,
            tree_jacobians=twist_from_pinocchio(self.screws[i]),
            platform_placement=pin.SE3(self.joint_rotations[i, joint].copy(), self.joint_translations[i, joint].copy()),
            frame_positions=self.frame_positions[i],
            frame_rotations=self.frame_rotations[i],
            metric=self.metric,
            given_label=None if self.labels is None and self.configurations[i] is not None else self.label(i),
        )


def _label(mechanism: Mechanism, labels: tuple[str, ...] | None, configurations: Sequence[Configuration | None], i: int) -> str:
    if labels is not None:
        return labels[i]
    configuration = configurations[i]
    return f"{mechanism.name} at {configuration.pose}" if configuration is not None else f"{mechanism.name} at pose {i}"


def tree_arrays(mechanism: Mechanism, q_stack: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Every joint's world placement and unit screw at each configuration of ``q_stack`` (N x nq),
    from the stacked forward kinematics of the tree (:mod:`spm_vib.mechanism.tree_kinematics`).

    Returns:
        ``(placements, screws)``: N x njoints x 4 x 4 (Pinocchio's ``data.oMi``) and N x 6 x nv
        (``twist_from_pinocchio(data.J)``, unit screws ``[w; v_o]`` in the world), the input of
        :func:`kinematics_stack`.
    """
    tree = tree_kinematics(mechanism)
    placements = tree.placements(np.atleast_2d(np.asarray(q_stack, dtype=float)))
    return placements.homogeneous(), tree.joint_screws(placements)


def kinematics_stack(
    mechanism: Mechanism,
    placements: np.ndarray | TreePlacements,
    screws: np.ndarray,
    metric: Metric = "mechanism",
    labels: Sequence[str] | None = None,
    configurations: Sequence[Configuration] | None = None,
) -> KinematicsStack:
    """Chain-wise kinematics of ``mechanism`` at N assembled poses, all at once.

    Every frame placement, inertia, chain inverse and link map follows from the joint
    placements and screws of each pose and from the tables the model fixes (joint placements of
    the frames, inertias, supports), read once per mechanism: array operations over the poses,
    Python loops only over chains, closures and bodies.

    Args:
        placements: world placement of every Pinocchio joint (``data.oMi``), N x njoints x 4 x 4
            or as the rotations and translations of :meth:`TreeKinematics.placements
            <spm_vib.mechanism.tree_kinematics.TreeKinematics.placements>` (no 4 x 4 matrices then); kept
            by the stack, not copied (as ``screws``): do not write into them afterwards.
        screws: N x 6 x nv, every joint's world unit screw ``[w; v_o]``
            (``twist_from_pinocchio(data.J)``); see :func:`tree_arrays`.
        metric: the pseudo-inverse metric, one of :data:`METRICS` (module docstring).
        labels: per pose, how messages name it (default ``"<robot> at <pose>"`` from
            ``configurations``, else ``"<robot> at pose <n>"``), made only for failing poses.
        configurations: per pose, the assembled configuration (kept for :meth:`KinematicsStack.at`).

    Returns:
        the stack; a pose where a chain Jacobian loses rank has its
        :class:`~spm_vib.base.errors.SingularPoseError` in ``failures`` (the message the one-pose
        path raises), the other poses are unaffected.
    """
    check_choice("metric", metric, METRICS)
    tables = _tables(mechanism)
    model = mechanism.model
    screws = np.asarray(screws, dtype=float)
    given: tuple[np.ndarray, ...]
    shape: tuple[object, ...]
    expected: tuple[object, ...]
    if isinstance(placements, TreePlacements):
        given, shape = (placements.rotations, placements.translations), (placements.rotations.shape, placements.translations.shape)
        expected = ((len(screws), model.njoints, 3, 3), (len(screws), model.njoints, 3))
    else:
        placements = np.asarray(placements, dtype=float)
        given, shape, expected = (placements,), placements.shape, (len(placements), model.njoints, 4, 4)
    n_poses = len(given[0])
    if shape != expected or screws.shape != (n_poses, 6, model.nv):
        form = f"rotations N x {model.njoints} x 3 x 3 and translations N x {model.njoints} x 3" if len(given) == 2 else f"N x {model.njoints} x 4 x 4"
        raise InvalidArgumentError(f"{mechanism.name}: placements must be {form} and screws N x 6 x {model.nv}, got {shape} and {screws.shape}")
    # a sequence; each read on demand
    pose_configurations: Sequence[Configuration | None] = configurations if configurations is not None else (None,) * n_poses
    labels = tuple(labels) if labels is not None else None
    if len(pose_configurations) != n_poses or (labels is not None and len(labels) != n_poses):
        raise InvalidArgumentError(f"{mechanism.name}: {n_poses} poses but {len(pose_configurations)} configurations and {len(labels or ())} labels")
    failures: list[SpmVibError | None] = [None] * n_poses
    finite = np.isfinite(screws).all(axis=(1, 2))
    for array in given:
        finite &= np.isfinite(array).all(axis=tuple(range(1, array.ndim)))
    rotations, translations = (given[0][..., 0:3, 0:3], given[0][..., 0:3, 3]) if len(given) == 1 else given
    if not finite.all():
        for n in np.flatnonzero(~finite):
            failures[n] = NonFiniteResultError(
                f"{_label(mechanism, labels, pose_configurations, int(n))}: non-finite joint placements or screws (was the pose assembled?)"
            )
        rotations, translations, screws = rotations.copy(), translations.copy(), screws.copy()  # not the caller's
        rotations[~finite], translations[~finite], screws[~finite] = np.eye(3), 0.0, 0.0
    tree = tree_kinematics(mechanism)
    frame_positions = tree.frames(TreePlacements(rotations, translations)).positions
    # bodies: mass centres and inertias in the world
    n_bodies = len(tables.body_joints)
    coms, inertias = np.empty((n_poses, n_bodies, 3)), np.empty((n_poses, n_bodies, 3, 3))
    kernels.bodies_in_world(
        np.ascontiguousarray(rotations), np.ascontiguousarray(translations), tables.body_joints, tables.lever, tables.inertia, coms, inertias
    )
    r_p = coms[:, 0]
    J_p = platform_twist_map(r_p, mechanism.robot_axes)
    weight, weight_inverse = _metric_pair(metric, r_p, mechanism.characteristic_length)
    chains: dict[int, ChainStack] = {}  # by chain index, filled group by group
    smallest = np.empty((len(mechanism.chains), n_poses))
    twist_maps = np.empty((n_poses, len(tables.mass), 6, 6))
    twist_maps[:, 0] = J_p
    for layout, members, columns, frames, link_rows, bodies in tables.groups:
        c = len(members)
        group, group_smallest = _chain_stack(
            mechanism.chains[members[0]],
            layout,
            screws[:, :, columns].transpose(0, 2, 1, 3).reshape(n_poses * c, 6, columns.shape[1]),
            frame_positions[:, frames].reshape(n_poses * c, frames.shape[1], 3),
            tree.frames(TreePlacements(rotations, translations), frames.ravel()).rotations.reshape(n_poses * c, frames.shape[1], 3, 3)
            if "revolute" in layout.closure_types
            else None,
            np.repeat(weight, c, axis=0) if c > 1 else weight,
            np.repeat(weight_inverse, c, axis=0) if c > 1 else weight_inverse,
        )
        for j, (member, stack) in enumerate(zip(members, _members(group, [mechanism.chains[m] for m in members]))):
            chains[member] = stack
            smallest[member] = group_smallest[j::c]
        kernels.body_twist_maps(group.link_maps.reshape(n_poses, c * layout.n_joints, 6, 6), link_rows, J_p, bodies, twist_maps)
    singular = np.isfinite(smallest)  # chains x poses
    for c, n in zip(*np.nonzero(singular)):  # the singular poses only, in chain order as the one-pose path raises
        if failures[n] is None:
            failures[n] = _singular(_label(mechanism, labels, pose_configurations, int(n)), mechanism.chains[c], smallest[c, n])
    return KinematicsStack(
        mechanism=mechanism,
        metric=metric,
        labels=labels,
        configurations=pose_configurations,
        joint_rotations=rotations,
        joint_translations=translations,
        screws=screws,
        frame_positions=frame_positions,
        masses=tables.mass,
        coms=coms,
        inertias=inertias,
        twist_maps=twist_maps,
        chains=tuple(chains[c] for c in range(len(mechanism.chains))),
        failures=tuple(failures),
    )


def mechanism_kinematics(mechanism: Mechanism, configuration: Configuration, metric: Metric = "mechanism") -> MechanismKinematics:
    """Chain-wise kinematics of ``mechanism`` at an assembled ``configuration``: one
    evaluation of the compiled tree placements (:meth:`TreeKinematics.placements
    <spm_vib.mechanism.tree_kinematics.TreeKinematics.placements>` of a stack of one), then
    :func:`kinematics_stack` on a stack of one.

    Args:
        metric: the pseudo-inverse metric, one of :data:`METRICS` (module docstring).

    Raises:
        SingularPoseError: a chain Jacobian ``J_i`` loses rank (naming the chain and pose).
    """
    tree = tree_kinematics(check_mechanism(mechanism))
    placements = tree.placements(configuration.q[None])
    stack = kinematics_stack(mechanism, placements, tree.joint_screws(placements), metric, configurations=(configuration,))
    return stack.at(0)
