"""The compliant model: the virtual-joint method applied to the robot's spec (docs/method.md,
section 6), at a stack of poses.

The overall model of the paper maps every chain onto the platform twist with ``J_i^+`` and
takes the wrenches' deformations as rows of ``J``. The compliant model is the physical
mechanism behind it, with no pseudo-inverse and no metric:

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

No tree is built. At every virtual joint zero the extended tree's bodies and frames sit where
the robot's do, so its velocity columns are the robot tree's world joint screws
(:attr:`KinematicsStack.screws <spm_vib.mechanism.kinematics.KinematicsStack>`) followed by one column per
virtual joint, a prismatic's ``[0; a]`` or a revolute's ``[a; p x a]``; and which columns move
which body and frame is fixed by the topology (:class:`_Topology`, once per mechanism). Then, for
all poses at once: the rigid closures' rows (the assembly's closure formulas,
:func:`spm_vib.numerics.kernels.closure_jacobians`) and the locked actuated joints' rows, their null space
``N``, ``A = P N`` (``P``: platform ``q_dot`` per tree velocity) and

- if ``A`` has rank 6: ``G = [N A^+, N V_int]`` (``V_int`` spans the null space of ``A``),
  coordinates ``x = [q; internal]`` (internal: chain motions with the platform held), ``basis =
  [I, 0]``; otherwise ``G = N`` and ``basis = A``;
- each body's twist per coordinate ``T_b = S diag(columns of b) G``, ``M_c`` and the gravity
  force from them (:func:`~spm_vib.mechanism.dynamics.body_mass_matrix`,
  :func:`~spm_vib.mechanism.dynamics.body_gravity_force`: the platform model's formulas);
- the springs' deformation per coordinate ``R = G[spring columns]``: ``K_c = R^T diag(k) R``,
  ``C_c = R^T diag(c) R``, clearance force ``R^T (k l)``.

The extended tree needs no closure check: its bodies and frames are the robot's, whose closures
the assembly (or :meth:`AssemblyStack.of <spm_vib.mechanism.assembly.AssemblyStack.of>`) checked. Nothing
here depends on where the world origin is. ``spm_vib.checks.pinocchio_reference`` builds the
same model as a Pinocchio tree, pose by pose (the test's reference).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..base.conventions import RANK_RATIO
from ..base.errors import ModelError, SpmVibError
from ..description.mechanism import Mechanism, ResolvedWrench
from ..mechanism.assembly import home_configuration
from ..mechanism.dynamics import body_gravity_force, body_mass_matrix
from ..mechanism.kinematics import KinematicsStack, body_joints, kinematics_stack, point_velocity_maps
from ..mechanism.per_mechanism import per_mechanism
from ..mechanism.tree_kinematics import tree_kinematics
from ..mechanism.wrench_system import unit_wrench_stack
from ..numerics import kernels
from ..numerics.screws import revolute_screw
from ..numerics.stacked_linalg import certified, inverses, row_null_space

__all__ = ["CompliantStack", "compliant_stack"]


@dataclass(frozen=True)
class CompliantStack:
    """The compliant model at N poses (module docstring), every array with a leading pose axis;
    a failed pose holds NaN and its error in ``failures``.

    Attributes:
        M, K, C: N x n x n (kg, N/m, N s/m and their rotational kin, mixed as ``x`` is).
        basis: N x 6 x n, platform ``q`` per coordinate.
        gravity_force, clearance_force: N x n (N, N m).
        strain_rows: N x m x n, each wrench's spring deformation per coordinate (m or rad).
        body_twist_maps: N x b x 6 x n, each body's world twist ``[w; v_o]`` per coordinate
            rate (the bodies of :attr:`KinematicsStack.masses <spm_vib.mechanism.kinematics.KinematicsStack>`).
    """

    M: np.ndarray
    K: np.ndarray
    C: np.ndarray
    basis: np.ndarray
    gravity_force: np.ndarray
    clearance_force: np.ndarray
    strain_rows: np.ndarray
    body_twist_maps: np.ndarray
    failures: tuple[SpmVibError | None, ...]

    @classmethod
    def empty(cls, n_wrenches: int, n_bodies: int) -> CompliantStack:
        """A stack of no pose (and no coordinate)."""
        shapes = {"M": (0, 0), "K": (0, 0), "C": (0, 0), "basis": (6, 0), "gravity_force": (0,), "clearance_force": (0,)}
        shapes.update(strain_rows=(n_wrenches, 0), body_twist_maps=(n_bodies, 6, 0))
        return cls(**{name: np.zeros((0,) + shape) for name, shape in shapes.items()}, failures=())

    def spread(self, rows: np.ndarray, failures: Sequence[SpmVibError | None]) -> CompliantStack:
        """A stack of ``len(failures)`` poses with ``failures``: this stack's poses at ``rows``
        (indices), NaN at the others."""
        if len(rows) == len(failures) and np.array_equal(rows, np.arange(len(failures))):
            return dataclasses.replace(self, failures=tuple(failures))  # every pose: the same arrays
        arrays = {}
        for field in dataclasses.fields(self):
            if field.name != "failures":
                values = getattr(self, field.name)
                arrays[field.name] = np.full((len(failures),) + values.shape[1:], np.nan)
                arrays[field.name][rows] = values
        return CompliantStack(**arrays, failures=tuple(failures))


class _Topology:
    """What the mechanism fixes, read once: the virtual joints, which velocity columns of the
    extended tree (the robot's ``nv``, then one per virtual joint) move each body and closure
    frame, the closures' rows and the locked columns.

    A constraint wrench's virtual joint, inserted after the link of joint ``j``, moves what hangs
    from that link beyond its body: the subtrees of ``j``'s child joints and the closure frames
    on the link. An actuation wrench's, inserted before the actuated joint ``j`` (then locked),
    moves ``j``, its body and everything beyond.
    """

    def __init__(self, mechanism: Mechanism) -> None:
        model, tree = mechanism.model, tree_kinematics(mechanism)
        nv = model.nv
        virtual = [n for n, w in enumerate(mechanism.wrenches) if w.spec.type != "joint"]
        self.n_columns = nv + len(virtual)
        #: per virtual joint: its wrench (index and object), whether it is revolute, and the
        #: point of a revolute's axis (:meth:`_axis_point`)
        self.virtual = np.array(virtual, dtype=int)
        self.virtual_wrenches = tuple(mechanism.wrenches[n] for n in virtual)
        self.revolute = np.array([not w.is_force for w in self.virtual_wrenches], dtype=bool)
        self.axis_point = np.array([self._axis_point(mechanism, w) for w in self.virtual_wrenches], dtype=int).reshape(-1)
        descendants = tree.supports[:, tree.idx_v]  # [k, j]: joint j moves joint k (k = j included)
        joint_columns = np.zeros((model.njoints, self.n_columns), dtype=bool)
        joint_columns[:, :nv] = tree.supports
        frame_joint_columns = np.zeros((model.njoints, self.n_columns), dtype=bool)  # frames on a link only
        spring_columns, locked = [], []
        for n, wrench in enumerate(mechanism.wrenches):
            chain = mechanism.chains[wrench.chain]
            if wrench.spec.type == "joint":
                assert wrench.joint_position is not None, "a joint wrench has its joint's place in the chain"
                spring_columns.append(model.idx_vs[chain.joint_ids[wrench.joint_position]])
                continue
            column = nv + virtual.index(n)
            spring_columns.append(column)
            if wrench.spec.kind == "actuation":
                assert wrench.joint_position is not None, "an actuation wrench has its joint's place in the chain"
                j = chain.joint_ids[wrench.joint_position]
                joint_columns[descendants[:, j], column] = True
                locked.append(model.idx_vs[j])
            else:
                assert wrench.link_position is not None, "a constraint wrench has its link's place in the chain"
                j = chain.joint_ids[wrench.link_position]
                joint_columns[descendants[:, j] & (np.arange(model.njoints) != j), column] = True
                frame_joint_columns[j, column] = True
        self.spring_columns = np.array(spring_columns, dtype=int)
        self.free_columns = np.setdiff1d(np.arange(self.n_columns), locked)  # the columns not locked
        self.body_columns = joint_columns[body_joints(mechanism)].astype(float)
        frame_columns = joint_columns | frame_joint_columns
        closures = [c for chain in mechanism.chains for c in chain.closures]
        self.closure_frames = np.array([f for c in closures for f in (c.chain_frame_id, c.other_frame_id)], dtype=np.int64)
        sides = [np.flatnonzero(frame_columns[tree.frame_parents[f]]) for f in self.closure_frames]
        width = max((s.size for s in sides), default=0)
        columns = np.zeros((len(sides), width), dtype=np.int64)
        for k, side in enumerate(sides):
            columns[k, : side.size] = side
        counts = np.array([s.size for s in sides], dtype=np.int64)
        sizes = np.array([c.n_equations for c in closures], dtype=np.int64)
        self.n_closure_rows = int(sizes.sum())
        self.closure_tables = (
            np.array([kernels.CLOSURE_KINDS[c.type] for c in closures], dtype=np.int64),
            sizes,
            np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(np.int64),
            np.arange(0, 2 * len(closures), 2, dtype=np.int64),  # frame a among the closure frames
            np.arange(1, 2 * len(closures), 2, dtype=np.int64),  # frame b
            np.ascontiguousarray(columns[0::2]),
            counts[0::2].copy(),
            np.ascontiguousarray(columns[1::2]),
            counts[1::2].copy(),
        )
        self.platform_columns = np.arange(tree.ff_v, tree.ff_v + 6)
        self.n_frames = tree.nframes
        self._home_size: int | None = None

    @staticmethod
    def _axis_point(mechanism: Mechanism, wrench: ResolvedWrench) -> int:
        """Where a couple's virtual revolute passes (an index into the frames' origins, then the
        joints' origins): the wrench's ``point`` frame; else for an actuation the actuated
        joint's origin; for a constraint the origin of the one joint that follows the link, else
        of the first closure frame on it, else of the link's own joint. A force's prismatic has
        no point (0, unused)."""
        if wrench.is_force:
            return 0
        if wrench.point_frame_id is not None:
            return wrench.point_frame_id
        model, chain = mechanism.model, mechanism.chains[wrench.chain]
        n_frames = len(model.frames)
        if wrench.spec.kind == "actuation":
            assert wrench.joint_position is not None, "an actuation wrench has its joint's place in the chain"
            return n_frames + chain.joint_ids[wrench.joint_position]
        assert wrench.link_position is not None, "a constraint wrench has its link's place in the chain"
        joint = chain.joint_ids[wrench.link_position]
        children = [j for j in chain.joint_ids if model.parents[j] == joint]
        if len(children) == 1:
            return n_frames + children[0]
        on_link = [c.chain_frame_id for c in chain.closures if model.frames[c.chain_frame_id].parentJoint == joint]
        return on_link[0] if on_link else n_frames + joint

    def home_size(self, mechanism: Mechanism) -> int:
        """Coordinates of the compliant model at the home pose (the null space's dimension there)."""
        if self._home_size is None:
            tree = tree_kinematics(mechanism)
            configuration = home_configuration(mechanism)
            placements = tree.placements(configuration.q[None])
            home = kinematics_stack(mechanism, placements, tree.joint_screws(placements), configurations=(configuration,))
            self._home_size = int(self.null_spaces(home, self.screws(home))[1][0])
        return self._home_size

    def screws(self, kinematics: KinematicsStack) -> np.ndarray:
        """N x 6 x n_columns: the extended tree's velocity columns at every pose, the robot's
        world joint screws then each virtual joint's ``[0; a]`` (prismatic) or ``[a; p x a]``
        (revolute), ``a`` the wrench's direction and ``p`` its axis point (m)."""
        n_poses, nv = kinematics.n_poses, kinematics.screws.shape[2]
        S = np.zeros((n_poses, 6, self.n_columns))
        S[:, :, :nv] = kinematics.screws
        if not self.virtual_wrenches:
            return S
        W = unit_wrench_stack(kinematics)[:, self.virtual]  # N x v x 6, [f; m_o]
        revolute = self.revolute[:, None]
        axes = np.where(revolute, W[..., 3:6], W[..., 0:3])  # a couple's axis, a force's line
        points = np.concatenate([kinematics.frame_positions, kinematics.joint_translations], axis=1)[:, self.axis_point]  # N x v x 3
        prismatic = np.concatenate([np.zeros_like(axes), axes], axis=-1)
        S[:, :, nv:] = np.where(revolute, revolute_screw(axes, points), prismatic).transpose(0, 2, 1)
        return S

    def null_spaces(self, kinematics: KinematicsStack, S: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(N, dims)``: N x n_columns x k, an orthonormal basis of the extended tree's velocities
        that keep the closures rigid and the locked joints still (zero padded beyond ``dims``).

        The closures' rows (:func:`spm_vib.numerics.kernels.closure_jacobians`: the closure formulas of
        docs/method.md section 1 on the frames' LOCAL_WORLD_ALIGNED velocities) are formed on
        the columns that are not locked (a locked joint's rate is zero, its row of ``N`` too), and
        their null space is :func:`~spm_vib.numerics.stacked_linalg.row_null_space` (rank threshold
        :data:`~spm_vib.base.conventions.RANK_RATIO`)."""
        rows = np.zeros((len(S), self.n_closure_rows, self.n_columns))
        frames = self.closure_frames
        R = np.ascontiguousarray(kinematics.frame_rotations[:, frames])
        p = np.ascontiguousarray(kinematics.frame_positions[:, frames])
        kernels.closure_jacobians(*self.closure_tables, R, p, np.ascontiguousarray(S), rows)
        free, dims = row_null_space(rows[:, :, self.free_columns], RANK_RATIO)
        N = np.zeros((len(S), self.n_columns, free.shape[2]))
        N[:, self.free_columns] = free
        return N, dims


_topology = per_mechanism(_Topology)


def _platform_map(robot_axes: np.ndarray, platform_screws: np.ndarray, mass_centre: np.ndarray) -> np.ndarray:
    """``P`` on the platform's columns (N x 6 x 6): ``q_dot = [R0^T w; R0^T v_c]``
    (docs/conventions.md) of the platform twist ``[w; v_o]`` that its free-flyer's screws
    ``platform_screws`` (N x 6 x 6) give, ``v_c = v_o + w x c`` at its mass centre ``c`` (N x 3, m)."""
    R0t = robot_axes.T
    return np.concatenate([R0t @ platform_screws[:, 0:3], R0t @ point_velocity_maps(platform_screws, mass_centre)], axis=1)


def _coordinates(N: np.ndarray, A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(G, basis)`` (docs/method.md section 6) from the null spaces ``N`` (P x c x n) and their
    platform motions ``A = P N`` (P x 6 x n): where ``A`` has rank 6, ``G = [N A^+, N V_int]``
    and ``basis = [I, 0]``; elsewhere ``G = N``, ``basis = A``.

    With n = 6 the rank is first certified for every pose by the bound of
    :func:`~spm_vib.numerics.stacked_linalg.certified` (``A^+ = A^-1`` there); the SVD decides the other
    poses (threshold :data:`~spm_vib.base.conventions.RANK_RATIO`)."""
    n_poses, _, size = N.shape
    G, basis = N.copy(), A.copy()
    if size < 6:
        return G, basis
    pending = np.arange(n_poses)
    if size == 6:
        inverse, invertible = inverses(A)
        sure = certified(A, inverse, invertible)
        G[sure], basis[sure] = N[sure] @ inverse[sure], np.eye(6)
        pending = np.flatnonzero(~sure)
    if pending.size:
        U, s, Vt = np.linalg.svd(A[pending])
        rank_six = (s[:, 0] > 0) & (np.sum(s > RANK_RATIO * s[:, :1], axis=1) == 6)
        full, V = pending[rank_six], Vt[rank_six].transpose(0, 2, 1)
        pseudo_inverse = V[:, :, :6] @ (U[rank_six].transpose(0, 2, 1) / s[rank_six][:, :, None])
        G[full] = N[full] @ np.concatenate([pseudo_inverse, V[:, :, 6:]], axis=2)
        basis[full] = np.eye(6, size)
    return G, basis


def compliant_stack(
    kinematics: KinematicsStack,
    stiffness: np.ndarray,
    damping: np.ndarray,
    clearance: np.ndarray,
    gravity: np.ndarray,
    failures: Sequence[SpmVibError | None] | None = None,
) -> CompliantStack:
    """The compliant model at every pose of ``kinematics`` (module docstring), as array
    operations over the poses.

    Args:
        stiffness, damping, clearance: per wrench (as the overall model uses them).
        gravity: m/s^2 (world).
        failures: per pose, a failure found before (default the stack's): those poses are skipped.

    Returns:
        the stack; a pose fails with a :class:`~spm_vib.base.errors.ModelError` where the closures
        and locked joints leave no motion, or where they leave another number of coordinates
        than at home. The other poses are unaffected.
    """
    mechanism = kinematics.mechanism
    topology = _topology(mechanism)
    failures = list(kinematics.failures if failures is None else failures)
    todo = np.flatnonzero([f is None for f in failures])
    size = topology.home_size(mechanism) if todo.size else 0
    part = kinematics.select(todo) if todo.size < kinematics.n_poses else kinematics
    S = topology.screws(part)
    N, dims = topology.null_spaces(part, S)
    for k in np.flatnonzero(dims == 0):
        failures[todo[k]] = ModelError(f"{kinematics.label(int(todo[k]))}: the compliant model has no motion (the closures and locked joints leave none)")
    for k in np.flatnonzero((dims != size) & (dims > 0)):
        failures[todo[k]] = ModelError(f"{kinematics.label(int(todo[k]))}: the compliant model has {int(dims[k])} coordinates here, not {size} as at home")
    kept = (dims == size) & (dims > 0)
    rows = todo[kept]
    S, N, masses = S[kept], N[kept, :, :size], kinematics.masses
    columns = topology.platform_columns
    A = _platform_map(mechanism.robot_axes, S[:, :, columns], kinematics.coms[rows, 0]) @ N[:, columns]
    G, basis = _coordinates(N, A)
    body_maps = (S[:, None] * topology.body_columns[None, :, None, :]) @ G[:, None]
    J_v = point_velocity_maps(body_maps, kinematics.coms[rows])
    R = G[:, topology.spring_columns]
    Rt = R.transpose(0, 2, 1)
    kept_stack = CompliantStack(
        M=body_mass_matrix(masses, J_v, body_maps[:, :, 0:3], kinematics.inertias[rows]),
        K=Rt @ (stiffness[:, None] * R),
        C=Rt @ (damping[:, None] * R),
        basis=basis,
        gravity_force=body_gravity_force(masses, J_v, gravity),
        clearance_force=Rt @ (stiffness * clearance),
        strain_rows=R,
        body_twist_maps=body_maps,
        failures=(None,) * len(rows),
    )
    return kept_stack.spread(rows, failures)
