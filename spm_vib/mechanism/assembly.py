"""Closed-loop assembly: from a platform pose (or independent coordinates) to a configuration.

Every chain's joint positions, and for a robot with fewer than six DOFs the dependent platform
coordinates, are solved by a damped Gauss-Newton iteration on the closure equations (spherical
point closures: 3 equations, welds: 6, revolute: 5) plus the coordinates that fix the pose.
Placements, frame Jacobians and steps (``pin.integrate``) come from the stacked forward
kinematics of the Pinocchio tree (:mod:`spm_vib.mechanism.tree_kinematics`), so many targets are solved at
once (:func:`assemble_stack`) and one target is a stack of one (:func:`assemble`). The result is
checked: closure residual below :data:`RESIDUAL_TOLERANCE`, joints inside their URDF limits,
equations of full rank; otherwise an :class:`~spm_vib.base.errors.AssemblyError` names the pose and
the chain.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Generic, Literal, TypeVar, cast, overload

import numpy as np
import pinocchio as pin
import scipy.linalg

from ..base.conventions import RANK_RATIO, format_singular_value
from ..base.errors import AssemblyError, InvalidArgumentError, PoseOutsideWorkspaceError, SingularPoseError, UnreachablePoseError, shown
from ..base.pose import COORDINATE_NAMES, Pose, format_coordinates, pose_coordinates, trusted_pose, wrap_angle
from ..description.mechanism import Closure, Mechanism, check_mechanism
from ..numerics import kernels
from ..numerics.rotations import rotation_from_rpy
from .per_mechanism import per_mechanism
from .tree_kinematics import tree_kinematics

__all__ = [
    "LIMIT_SLACK",
    "MAX_ITERATIONS",
    "NEWTON_TOLERANCE",
    "RESIDUAL_TOLERANCE",
    "AssemblyStack",
    "CheckedTargets",
    "ClosureState",
    "ClosureSystem",
    "Configuration",
    "assemble",
    "assemble_from_neighbours",
    "assemble_stack",
    "check_target",
    "check_targets",
    "checked_targets",
    "closure_equations",
    "closure_system",
    "home_configuration",
    "initial_guess",
    "is_revolute_joint",
    "joint_indices",
    "nearest_configuration",
    "platform_configuration",
    "platform_configurations",
    "target_coordinate_names",
    "target_list",
    "warm_start",
]

#: Largest closure residual (m or rad) an assembled configuration may have.
RESIDUAL_TOLERANCE = 1e-10
#: Newton stops when every assembly equation is below this (m or rad).
NEWTON_TOLERANCE = 1e-13
#: Newton iterations before a pose is declared unreachable.
MAX_ITERATIONS = 60
#: How far (m or rad) a joint may sit outside its URDF limits (round-off).
LIMIT_SLACK = 1e-12

Target = Pose | Mapping[str, float]


@dataclass(frozen=True)
class Configuration:
    """An assembled configuration of a mechanism.

    Attributes:
        q: Pinocchio configuration of the whole tree.
        pose: platform frame in the world.
        closure_residuals: per chain, the largest closure error (m for points, m or rad for welds).
    """

    q: np.ndarray
    pose: Pose
    closure_residuals: tuple[float, ...]

    @property
    def residual(self) -> float:
        """Largest closure residual over all chains (m or rad)."""
        return max(self.closure_residuals)


def initial_guess(mechanism: Mechanism) -> np.ndarray:
    """Starting guess: the spec's ``initial_joint_positions``, else zero, clipped into the
    joint limits; platform at home. With the spec's ``assembly_mode``: the closed configuration
    at home nearest to its joint values (:func:`nearest_configuration`)."""
    model = mechanism.model
    q = pin.neutral(model)
    lower, upper = model.lowerPositionLimit, model.upperPositionLimit
    given = mechanism.spec.initial_joint_positions or {}
    for chain in mechanism.chains:
        for name, i in zip(chain.spec.joints, chain.q_indices):
            q[i] = np.clip(given.get(name, q[i]), lower[i], upper[i])
    _set_platform(mechanism, q, mechanism.spec.home_pose)
    if mechanism.spec.assembly_mode:  # the closed configuration at home nearest to the given joint values
        for chain in mechanism.chains:
            for name, i in zip(chain.spec.joints, chain.q_indices):
                q[i] = mechanism.spec.assembly_mode.get(name, q[i])
        q = nearest_configuration(mechanism, mechanism.spec.assembly_mode, target=mechanism.spec.home_pose, initial_q=q).q
    return q


def home_configuration(mechanism: Mechanism) -> Configuration:
    """The configuration at the spec's home pose (``Mechanism.home``): assembled from
    :func:`initial_guess` the first time, then cached on the mechanism."""
    if not mechanism.has_home:
        mechanism.keep_home(assemble(mechanism, mechanism.spec.home_pose))
    return mechanism.home


def warm_start(mechanism: Mechanism) -> np.ndarray:
    """A configuration to start an assembly from (a copy): home if known, else :func:`initial_guess`."""
    return (mechanism.home.q if mechanism.has_home else initial_guess(mechanism)).copy()


def platform_configuration(mechanism: Mechanism, pose: Pose) -> np.ndarray:
    """The free-flyer configuration (XYZQUAT, 7) that puts the platform frame at ``pose``
    (:func:`platform_configurations` of one)."""
    return platform_configurations(mechanism, pose.rotation[None], pose.position[None])[0]


def platform_configurations(mechanism: Mechanism, rotations: np.ndarray, positions: np.ndarray) -> np.ndarray:
    """The free-flyer configurations (N, 7; XYZQUAT) that put the platform frame at world
    placements ``(rotations (N, 3, 3), positions (N, 3))``: the joint frame ``oMi = oMf *
    frame placement^-1``, then ``oMi = jointPlacement * M(q)`` solved for ``q``."""
    frame = mechanism.model.frames[mechanism.platform_frame_id].placement
    R = rotations @ frame.rotation.T
    return tree_kinematics(mechanism).free_flyer_configuration(R, positions - R @ frame.translation)


def _set_platform(mechanism: Mechanism, q: np.ndarray, pose: Pose) -> None:
    i = mechanism.model.idx_qs[mechanism.platform_joint_id]
    q[i : i + 7] = platform_configuration(mechanism, pose)


def check_target(mechanism: Mechanism, target: Target) -> dict[str, float]:
    """Validate a target against the robot's DOFs and workspace; return its coordinates
    (:func:`check_targets` of one).

    A 6-DOF robot takes a :class:`Pose` or a mapping of some of ``x y z roll pitch yaw``. A
    robot with fewer DOFs takes a mapping of some of its independent coordinates, or a
    :class:`Pose` from which they are read (the rest of that pose is checked after assembly).
    Coordinates a mapping leaves out take their values at the home pose, so the returned
    coordinates are always the full set.

    Raises:
        InvalidArgumentError: a target that is no Pose or mapping, a coordinate the robot is
            not placed by, or a value that is not a finite number (``field`` names it).
        PoseOutsideWorkspaceError: a coordinate outside the spec's workspace box.
    """
    values, failures = check_targets(mechanism, [target])
    if failures[0] is not None:
        raise failures[0]
    return dict(zip(target_coordinate_names(mechanism), (float(v) for v in values[0])))


def target_coordinate_names(mechanism: Mechanism) -> tuple[str, ...]:
    """The coordinates a target gives: ``x y z roll pitch yaw`` for a 6-DOF robot, else the
    spec's independent coordinates."""
    return tuple(mechanism.spec.independent_coordinates or COORDINATE_NAMES[:6])


def _is_real(value: object) -> bool:
    """A real number (not a bool: ``True`` is no coordinate)."""
    return isinstance(value, (int, float, np.floating, np.integer)) and not isinstance(value, (bool, np.bool_))


def _finite(value: float) -> bool:
    try:
        return math.isfinite(value)
    except OverflowError:  # an integer beyond any float
        return False


def _home_coordinates(mechanism: Mechanism, names: Sequence[str]) -> dict[str, float]:
    """The coordinates ``names`` at the spec's home pose (m, rad)."""
    home = pose_coordinates(home_configuration(mechanism).pose, mechanism.spec.tool_point)
    return {name: home[name] for name in names}


def target_list(targets: object) -> list[Target]:
    """``targets`` as a list; a single target given where a list is expected is refused."""
    if isinstance(targets, (Pose, Mapping, str, bytes)):
        raise InvalidArgumentError(f"targets must be a sequence of targets (Pose objects or mappings of coordinates), got one {type(targets).__name__}")
    if isinstance(targets, np.ndarray):  # rows of numbers, which are not targets: refused at once, not pose by pose
        raise InvalidArgumentError(
            f"targets must be a sequence of targets (Pose objects or mappings of coordinates), got a numpy array of shape {targets.shape}; "
            "for rows [x, y, z, roll, pitch, yaw] (m, rad) pass spm_vib.base.pose.poses_from_vectors(array)"
        )
    try:
        # any iterable: list() refuses the others (below); check_targets vets each entry
        return list(cast("Iterable[Target]", targets))
    except TypeError:
        raise InvalidArgumentError(f"targets must be a sequence of targets (Pose objects or mappings of coordinates), got {type(targets).__name__}") from None


def _spec_workspace_bounds(mechanism: Mechanism) -> tuple[list[str], np.ndarray, np.ndarray, list[int]]:
    """The spec's workspace box: its coordinates, their lower and upper bounds, and their
    columns in :data:`COORDINATE_NAMES`."""
    workspace = mechanism.spec.workspace
    assert workspace is not None, "read only for a spec with a workspace"
    names = list(workspace)
    lower, upper = np.array([workspace[name] for name in names]).T
    return names, lower, upper, [COORDINATE_NAMES.index(name) for name in names]


_workspace_bounds = per_mechanism(_spec_workspace_bounds)


def check_targets(mechanism: Mechanism, targets: Sequence[Target]) -> tuple[np.ndarray, list[AssemblyError | InvalidArgumentError | None]]:
    """Validate targets as :func:`check_target` does, all at once.

    Returns:
        The coordinates of :func:`target_coordinate_names` (N, k), m and rad (NaN where a
        target failed), and per target ``None`` or its error (not raised).
    """
    spec = mechanism.spec
    needed = target_coordinate_names(mechanism)
    n = len(targets)
    every = np.full((n, len(COORDINATE_NAMES)), np.nan)  # all nine coordinates where the target gives them
    failures: list[AssemblyError | InvalidArgumentError | None] = [None] * n
    posed = [(i, t) for i, t in enumerate(targets) if type(t) is Pose or (type(t) is not dict and isinstance(t, Pose))]
    if posed:
        poses = [i for i, _ in posed]
        position = np.array([t.position for _, t in posed])
        rpy = np.array([t.rpy for _, t in posed])
        tool = position + rotation_from_rpy(rpy) @ np.asarray(spec.tool_point, dtype=float)
        every[poses] = np.concatenate([position, rpy, tool], axis=1)
    columns = [COORDINATE_NAMES.index(name) for name in needed]
    needed_set = set(needed)
    mapped: list[int] = []  # the mapping targets with the needed coordinates, and those mappings
    mappings: list[Mapping[str, Any]] = []
    home: dict[str, float] | None = None  # the needed coordinates at home, read once if a mapping leaves some out
    for i, target in enumerate(targets):
        if type(target) is Pose or (type(target) is not dict and isinstance(target, Pose)):
            continue
        if type(target) is not dict and not isinstance(target, Mapping):
            failures[i] = InvalidArgumentError(
                f"{spec.name}: a pose target is a Pose or a mapping of the coordinates {', '.join(needed)}; got {type(target).__name__}"
                + (" (a vector [x, y, z, roll, pitch, yaw] is Pose.from_vector(vector))" if isinstance(target, (list, tuple, np.ndarray)) else ""),
                field="target",
                value=type(target).__name__,
            )
            continue
        values = target if target.keys() == needed_set else {str(k): target[k] for k in target}
        if values.keys() != needed_set:
            unknown = [name for name in values if name not in needed_set]
            if unknown:
                failures[i] = InvalidArgumentError(
                    f"{spec.name}: a pose is given by the coordinates {', '.join(needed)}; {', '.join(map(repr, unknown))} is none of them",
                    field=f"target.{unknown[0]}",
                    value=unknown[0],
                )
                continue
            home = _home_coordinates(mechanism, needed) if home is None else home
            values = {**home, **values}  # coordinates left out stay at home
        mapped.append(i)
        mappings.append(values)
    if mapped:
        given: list[list[Any]] | np.ndarray = [[values[name] for name in needed] for values in mappings]
        usual = set(map(type, itertools.chain.from_iterable(given))) == {float}  # floats only: the array is exact
        if usual:
            given = np.array(given)
            usual = bool(np.isfinite(given).all())
        if not usual:
            for i, values in zip(mapped, mappings):
                bad = next(
                    ((name, values[name]) for name in values if not (type(values[name]) is float or _is_real(values[name])) or not _finite(values[name])), None
                )
                if bad is not None:
                    failures[i] = InvalidArgumentError(
                        f"{spec.name}: pose coordinate {bad[0]}={shown(bad[1])} is not a finite number", field=f"target.{bad[0]}", value=bad[1]
                    )
            passed = [k for k, i in enumerate(mapped) if failures[i] is None]
            mapped, given = [mapped[k] for k in passed], [[mappings[k][name] for name in needed] for k in passed]
        if mapped:
            every[np.array(mapped)[:, None], columns] = given
    if spec.workspace:
        names, lower, upper, bounded_columns = _workspace_bounds(mechanism)
        bounded = every[:, bounded_columns]
        outside = (bounded < lower - 1e-12) | (bounded > upper + 1e-12)  # False where NaN (a failed target)
        for i, j in zip(*np.nonzero(outside)):  # per target, its coordinates in the workspace's order
            if failures[i] is None:
                requested = {k: float(every[i, COORDINATE_NAMES.index(k)]) for k in needed if not np.isnan(every[i, COORDINATE_NAMES.index(k)])}
                failures[i] = PoseOutsideWorkspaceError(
                    f"{spec.name}: pose ({format_coordinates(requested)}) is outside the workspace: {names[j]}={bounded[i, j]:.6g} not in [{lower[j]:.6g}, {upper[j]:.6g}]",
                    field=f"workspace.{names[j]}",
                    pose=requested,
                    value=float(bounded[i, j]),
                )
    coordinates = every[:, columns]
    coordinates[[f is not None for f in failures]] = np.nan
    return coordinates, failures


@dataclass(frozen=True)
class CheckedTargets:
    """Targets that :func:`check_targets` passed, as plain numbers (what a sweep sends to its
    workers: each is assembled as the target it was made of).

    Attributes:
        values: (N, k) the coordinates of :func:`target_coordinate_names` (m, rad).
        poses: (N, 6) ``x y z roll pitch yaw`` (m, rad) of each target given as a :class:`Pose`;
            NaN rows for those given as mappings.
    """

    values: np.ndarray
    poses: np.ndarray

    def __len__(self) -> int:
        return len(self.values)

    def take(self, index: np.ndarray | Sequence[int]) -> CheckedTargets:
        """The targets at ``index``, in its order."""
        index = np.asarray(index, dtype=int)
        return CheckedTargets(self.values[index], self.poses[index])


def checked_targets(mechanism: Mechanism, targets: Sequence[Target]) -> tuple[CheckedTargets, list[AssemblyError | InvalidArgumentError | None]]:
    """:func:`check_targets`, with the pose of every target given as a :class:`Pose`: every
    target as plain numbers (NaN where it failed), and per target ``None`` or its error."""
    values, failures = check_targets(mechanism, targets)
    poses = np.full((len(targets), 6), np.nan)
    posed = [(i, target) for i, (target, failure) in enumerate(zip(targets, failures)) if failure is None and isinstance(target, Pose)]
    if posed:  # as one array: a copy per target would cost a sweep's caller 1 us a pose
        poses[[i for i, _ in posed]] = np.concatenate([[t.position for _, t in posed], [t.rpy for _, t in posed]], axis=1)
    return CheckedTargets(values, poses), failures


def _checked(mechanism: Mechanism, targets: Sequence[Target] | CheckedTargets) -> tuple[CheckedTargets, list[AssemblyError | InvalidArgumentError | None]]:
    if isinstance(targets, CheckedTargets):
        return targets, [None] * len(targets)
    return checked_targets(mechanism, target_list(targets))


@overload
def closure_equations(closure: Closure, data: pin.Data, frame_jacobian: None = None) -> tuple[np.ndarray, None]: ...


@overload
def closure_equations(closure: Closure, data: pin.Data, frame_jacobian: Callable[[int], np.ndarray]) -> tuple[np.ndarray, np.ndarray]: ...


def closure_equations(closure: Closure, data: pin.Data, frame_jacobian: Callable[[int], np.ndarray] | None = None) -> tuple[np.ndarray, np.ndarray | None]:
    """Residual (m, rad) of one closure at ``data``'s frame placements (a Pinocchio tree of one
    configuration, e.g. the compliant model's), and its Jacobian rows from
    ``frame_jacobian(frame_id)`` (6 x nv, ``LOCAL_WORLD_ALIGNED``) if given: the formulas of
    :func:`spm_vib.numerics.kernels.closure_error` and :func:`spm_vib.numerics.kernels.add_closure_rows`.

    ``point``: ``p_a - p_b``; ``weld``: and ``log3(R_a R_b^T)``; ``revolute``: ``p_a - p_b`` and
    ``z_a . x_b``, ``z_a . y_b`` (the z axes aligned).
    """
    kind = kernels.CLOSURE_KINDS[closure.type]
    a, b = data.oMf[closure.chain_frame_id], data.oMf[closure.other_frame_id]
    error = np.zeros(6)
    kernels.closure_error(kind, a.rotation, a.translation, b.rotation, b.translation, error)
    error = error[: closure.n_equations]
    if frame_jacobian is None:
        return error, None
    rows = None
    for frame, sign in ((closure.chain_frame_id, 1.0), (closure.other_frame_id, -1.0)):
        J = np.ascontiguousarray(frame_jacobian(frame))  # [v; w] per column
        rows = np.zeros((closure.n_equations, J.shape[1])) if rows is None else rows
        kernels.add_closure_rows_of_frame(kind, a.rotation, b.rotation, J, sign, rows)
    return error, rows


class _AssemblyTables:
    """What the model fixes for the limit checks, read once per mechanism: the chain joints'
    configuration indices and limits."""

    def __init__(self, mechanism: Mechanism) -> None:
        model = mechanism.model
        self.limit_joints = [(chain, joint_id, i) for chain in mechanism.chains for joint_id, i in zip(chain.joint_ids, chain.q_indices)]
        self.q_indices = np.array([i for _, _, i in self.limit_joints], dtype=int)
        self.lower = model.lowerPositionLimit[self.q_indices] - LIMIT_SLACK
        self.upper = model.upperPositionLimit[self.q_indices] + LIMIT_SLACK


_tables = per_mechanism(_AssemblyTables)


#: The Jacobian of a :class:`ClosureState`: an array where it was asked for, else ``None``.
_Jacobian = TypeVar("_Jacobian", bound="np.ndarray | None", covariant=True)


@dataclass(frozen=True)
class ClosureState(Generic[_Jacobian]):
    """The assembly equations of N configurations.

    Attributes:
        residual: (N, r), m or rad; jacobian: (N, r, c) over :attr:`ClosureSystem.columns`, or ``None``.
        chain_errors: (N, chains), the largest closure error of each chain.
        platform_rotation, platform_position: the platform frame in the world (N, 3, 3), (N, 3).
    """

    residual: np.ndarray
    jacobian: _Jacobian
    chain_errors: np.ndarray
    platform_rotation: np.ndarray
    platform_position: np.ndarray


class ClosureSystem:
    """Residual and Jacobian of the assembly equations (closures, then the coordinates that fix
    the pose) over a stack of configurations.

    Each closure's rows involve only the columns that move its two frames, so they are formed
    on those columns alone; equations and unknowns that share no column form independent
    blocks (:attr:`block_groups`; with the platform placed, one per chain), solved and
    rank-checked apart. The equations are evaluated by compiled loops
    (:func:`spm_vib.numerics.kernels.closure_system`, :func:`spm_vib.numerics.kernels.newton`) on the tables built here.

    Args:
        coordinates: names of the coordinates the equations fix (:data:`~spm_vib.base.pose.COORDINATE_NAMES`),
            in order; their target values are given to :meth:`evaluate`.
        platform_fixed: the platform is placed, so its free-flyer is not an unknown.

    Attributes:
        columns: the velocity columns of the unknowns (chain joints, and the free-flyer if not fixed).
        block_groups: per shape, ``(rows (g, r), columns (g, c))`` index arrays (into the residual
            and :attr:`columns`) of the independent sub-systems of that shape.
    """

    def __init__(self, mechanism: Mechanism, coordinates: Sequence[str], platform_fixed: bool) -> None:
        self.mechanism = mechanism
        self.coordinates = tuple(coordinates)
        self.tree = tree = tree_kinematics(mechanism)
        model = mechanism.model
        chain_columns = [i for c in mechanism.chains for i in c.v_indices]
        start = model.idx_vs[mechanism.platform_joint_id]
        self.columns = np.array(chain_columns if platform_fixed else list(range(start, start + 6)) + chain_columns)
        self.closures = [closure for chain in mechanism.chains for closure in chain.closures]
        self.closure_chain = np.array([c for c, chain in enumerate(mechanism.chains) for _ in chain.closures])
        frames = [mechanism.platform_frame_id, mechanism.tool_frame_id]
        for closure in self.closures:
            frames += [closure.chain_frame_id, closure.other_frame_id]
        self.frame_ids = np.array(frames)  # platform, tool, then a and b of every closure
        supports = tree.frame_supports[:, self.columns]
        # per closure: its rows, and the columns (positions in self.columns) moving its frame a and its frame b
        layout = []
        row = 0
        for closure in self.closures:
            a, b = np.flatnonzero(supports[closure.chain_frame_id]), np.flatnonzero(supports[closure.other_frame_id])
            layout.append((np.arange(row, row + closure.n_equations), a, b))
            row += closure.n_equations
        platform_cols = np.flatnonzero(supports[mechanism.platform_frame_id] | supports[mechanism.tool_frame_id])
        self.coordinate_layout = (np.arange(row, row + len(self.coordinates)), platform_cols)
        self.n_rows = row + len(self.coordinates)
        closure_columns = [(rows, np.union1d(a, b)) for rows, a, b in layout]  # per closure: its rows, the columns moving it
        self.block_groups = self._block_groups(closure_columns)
        self._kernel_tables = self._tables(layout, platform_cols)
        rows_of_column = np.zeros(self.columns.size, dtype=int)  # the number of equations each unknown enters
        for rows, cols in closure_columns:
            rows_of_column[cols] += rows.size
        rows_of_column[platform_cols] += len(self.coordinates)
        self.newton_tables = self._newton_tables(rows_of_column)

    def _tables(self, layout: list[tuple[np.ndarray, np.ndarray, np.ndarray]], platform_cols: np.ndarray) -> tuple:
        """The arrays :func:`spm_vib.numerics.kernels.closure_system` reads."""
        tree, n = self.tree, len(self.closures)
        frames = (
            tree.frame_parents[self.frame_ids].astype(np.int64),
            np.ascontiguousarray(tree.frame_rotations[self.frame_ids]),
            np.ascontiguousarray(tree.frame_translations[self.frame_ids]),
        )
        width = max([1] + [max(a.size, b.size) for _, a, b in layout])
        cols_a, cols_b = np.zeros((n, width), dtype=np.int64), np.zeros((n, width), dtype=np.int64)
        for k, (_, a, b) in enumerate(layout):
            cols_a[k, : a.size], cols_b[k, : b.size] = a, b
        closures = (
            np.array([kernels.CLOSURE_KINDS[c.type] for c in self.closures], dtype=np.int64),
            self.closure_chain.astype(np.int64).reshape(n),
            np.array([rows[0] for rows, _, _ in layout], dtype=np.int64).reshape(n),
            cols_a,
            np.array([a.size for _, a, _ in layout], dtype=np.int64).reshape(n),
            cols_b,
            np.array([b.size for _, _, b in layout], dtype=np.int64).reshape(n),
        )
        codes = np.array([COORDINATE_NAMES.index(name) for name in self.coordinates], dtype=np.int64)
        coordinates = (codes, int(self.n_rows - len(self.coordinates)), platform_cols.astype(np.int64))
        return frames, self.columns.astype(np.int64), closures, coordinates

    def _newton_tables(self, rows_of_column: np.ndarray) -> tuple:
        """The blocks and the integration tables :func:`spm_vib.numerics.kernels.newton` reads.

        A block's columns are ordered by the number of equations they enter, fewest first, so
        that Gaussian elimination takes a chain's own joints before the platform's free-flyer,
        which enters every equation: each chain's joints are then eliminated within the chain's
        rows, with no fill outside them (an "arrow" matrix; a fifth of the dense work on the
        Tricept). Partial pivoting keeps its stability in any column order."""
        flat = [(r, c[np.argsort(rows_of_column[c], kind="stable")]) for rows, cols in self.block_groups for r, c in zip(rows, cols)]
        width_r, width_c = max(r.size for r, _ in flat), max(c.size for _, c in flat)
        rows, cols = np.zeros((len(flat), width_r), dtype=np.int64), np.zeros((len(flat), width_c), dtype=np.int64)
        for b, (r, c) in enumerate(flat):
            rows[b, : r.size], cols[b, : c.size] = r, c
        blocks = (rows, np.array([r.size for r, _ in flat], dtype=np.int64), cols, np.array([c.size for _, c in flat], dtype=np.int64))
        tree = self.tree
        q_of_v = {int(tree.idx_v[j]): int(tree.idx_q[j]) for j in tree.one_dof}
        column_q = np.array([q_of_v.get(int(v), -1) for v in self.columns], dtype=np.int64)
        ff_pos = np.full(6, -1, dtype=np.int64)
        for k in range(6):
            where = np.flatnonzero(self.columns == tree.ff_v + k)
            if where.size:
                ff_pos[k] = where[0]
        return blocks, (column_q, np.int64(tree.ff_q), ff_pos)

    def _block_groups(self, closure_layout: list[tuple[np.ndarray, np.ndarray]]) -> list[tuple[np.ndarray, np.ndarray]]:
        """The independent sub-systems (connected components of the rows and columns that share
        a nonzero), those of one shape stacked: ``(rows (g, r), columns (g, c))`` per shape."""
        groups = list(closure_layout)
        if self.coordinates:
            groups.append(self.coordinate_layout)
        blocks: list[tuple[set[int], set[int]]] = []
        for group_rows, group_cols in groups:
            rows, cols = set(group_rows.tolist()), set(group_cols.tolist())
            for block in [b for b in blocks if b[1] & cols]:
                blocks.remove(block)
                rows |= block[0]
                cols |= block[1]
            blocks.append((rows, cols))
        used = set().union(*(b[1] for b in blocks)) if blocks else set()
        if len(used) < self.columns.size:  # unknowns no equation moves: one block with all, so the rank check sees them
            blocks = [(set(range(self.n_rows)), set(range(self.columns.size)))]
        shapes: dict[tuple[int, int], list] = {}
        for rows, cols in blocks:
            shapes.setdefault((len(rows), len(cols)), []).append((sorted(rows), sorted(cols)))
        return [(np.array([r for r, _ in members]), np.array([c for _, c in members])) for members in shapes.values()]

    @overload
    def evaluate(self, q: np.ndarray, targets: np.ndarray | None = None, with_jacobian: Literal[True] = True) -> ClosureState[np.ndarray]: ...

    @overload
    def evaluate(self, q: np.ndarray, targets: np.ndarray | None = None, *, with_jacobian: Literal[False]) -> ClosureState[None]: ...

    @overload
    def evaluate(self, q: np.ndarray, targets: np.ndarray | None = None, with_jacobian: bool = True) -> ClosureState[np.ndarray | None]: ...

    def evaluate(self, q: np.ndarray, targets: np.ndarray | None = None, with_jacobian: bool = True) -> ClosureState[np.ndarray | None]:
        """The equations at configurations ``q`` (N, nq) for coordinate targets (N, len(coordinates)),
        by the compiled loop :func:`spm_vib.numerics.kernels.closure_system`."""
        q = self.tree._configurations(q)
        n = q.shape[0]
        targets = np.zeros((n, 0)) if targets is None else np.ascontiguousarray(targets, dtype=float)
        if targets.ndim != 2 or targets.shape[0] != n or targets.shape[1] < len(self.coordinates):
            raise InvalidArgumentError(f"coordinate targets must be an array ({n}, {len(self.coordinates)}), got shape {targets.shape}")
        residual = np.empty((n, self.n_rows))
        jacobian = np.zeros((n, self.n_rows, self.columns.size) if with_jacobian else (1, 1, 1))
        chain_errors = np.empty((n, len(self.mechanism.chains)))
        rotation, position = np.empty((n, 3, 3)), np.empty((n, 3))
        frames, columns, closures, coordinates = self._kernel_tables
        kernels.closure_system(
            q,
            self.tree.nv,
            targets,
            self.tree.tables,
            frames,
            columns,
            closures,
            coordinates,
            with_jacobian,
            residual,
            jacobian,
            chain_errors,
            rotation,
            position,
        )
        return ClosureState(residual, jacobian if with_jacobian else None, chain_errors, rotation, position)


#: Per mechanism, its closure systems by (coordinates, platform_fixed).
_closure_systems: Callable[[Mechanism], dict[tuple[tuple[str, ...], bool], ClosureSystem]] = per_mechanism(lambda mechanism: {})


def closure_system(mechanism: Mechanism, coordinates: Sequence[str], platform_fixed: bool) -> ClosureSystem:
    """The :class:`ClosureSystem` of ``mechanism`` for these unknowns, built once and kept."""
    key = (tuple(coordinates), bool(platform_fixed))
    systems = _closure_systems(mechanism)
    if key not in systems:
        systems[key] = ClosureSystem(mechanism, coordinates, platform_fixed)
    return systems[key]


@dataclass(frozen=True)
class AssemblyStack:
    """The assembly of N targets, as arrays.

    Attributes:
        mechanism: the mechanism assembled.
        coordinates: (N, k) the coordinates each target asks for (:func:`target_coordinate_names`;
            m, rad; NaN where a target is not valid).
        q: (N, nq) configurations (rows of failed targets: where their solve stopped).
        platform_rotations, platform_positions: the platform frame in the world, (N, 3, 3), (N, 3) m.
        closure_residuals: (N, chains), each chain's largest closure error (m or rad).
        failures: per target ``None``, or the error (not raised) that :func:`assemble` raises
            for it: an :class:`~spm_vib.base.errors.AssemblyError`, or the
            :class:`~spm_vib.base.errors.InvalidArgumentError` of a target refused as given.
    """

    mechanism: Mechanism
    coordinates: np.ndarray
    q: np.ndarray
    platform_rotations: np.ndarray
    platform_positions: np.ndarray
    closure_residuals: np.ndarray
    failures: tuple[AssemblyError | InvalidArgumentError | None, ...]
    _made: dict[int, Configuration] = field(default_factory=dict, init=False, repr=False, compare=False)

    @property
    def ok(self) -> np.ndarray:
        """(N,) True where the target assembled."""
        return np.array([f is None for f in self.failures], dtype=bool)

    @classmethod
    def of(cls, mechanism: Mechanism, configurations: Sequence[Configuration]) -> AssemblyStack:
        """The stack of configurations already assembled (each checked: ``mechanism``'s size of
        ``q`` and its closures closed to :data:`RESIDUAL_TOLERANCE`).

        Raises:
            InvalidArgumentError: an entry that is not a :class:`Configuration` of this mechanism.
            AssemblyError: a configuration whose chains are not closed.
        """
        configurations = list(configurations)
        nq = mechanism.model.nq
        for k, c in enumerate(configurations):
            if not isinstance(c, Configuration):
                raise InvalidArgumentError(f"{mechanism.name}: configuration {k} is a {type(c).__name__}, not a Configuration")
            if np.shape(c.q) != (nq,) or not np.all(np.isfinite(c.q)):
                raise InvalidArgumentError(
                    f"{mechanism.name}: configuration {k} has q of shape {np.shape(c.q)}, not {nq} finite values (is it another robot's?)"
                )
        q = np.array([c.q for c in configurations], dtype=float).reshape(len(configurations), nq)
        # closure errors and the platform frame recomputed from q, not taken on trust
        state = closure_system(mechanism, (), platform_fixed=False).evaluate(q, None, with_jacobian=False)
        residuals, rotations, positions = state.chain_errors, state.platform_rotation, state.platform_position
        worst = np.max(residuals, axis=1, initial=0.0)
        for k in np.flatnonzero(~(worst <= RESIDUAL_TOLERANCE)).tolist():
            raise AssemblyError(f"{mechanism.name}: configuration {k} does not close its chains (closure error {worst[k]:.3g}; assemble it first)")
        poses = [Pose(p.copy(), pin.rpy.matrixToRpy(R)) for R, p in zip(rotations, positions)]
        names = target_coordinate_names(mechanism)
        values = np.array([[pose_coordinates(pose, mechanism.spec.tool_point)[name] for name in names] for pose in poses]).reshape(len(poses), len(names))
        return cls(mechanism, values, q, rotations, positions, residuals, (None,) * len(configurations))

    def configurations(self, index: Sequence[int]) -> Sequence[Configuration]:
        """The configurations of targets ``index`` as a sequence made on demand (each one when read)."""
        return _Configurations(self, np.asarray(index, dtype=int))

    def configuration(self, i: int) -> Configuration:
        """The :class:`Configuration` of target ``i`` (raises its failure if it has one), made
        once: the model, its kinematics and the caller read the same object."""
        failure = self.failures[i]
        if failure is not None:
            raise failure
        if i not in self._made:
            pose = trusted_pose(self.platform_positions[i], pin.rpy.matrixToRpy(self.platform_rotations[i]))  # finite: from an assembled q
            self._made[i] = Configuration(q=self.q[i].copy(), pose=pose, closure_residuals=tuple(self.closure_residuals[i].tolist()))
        return self._made[i]


class _Configurations(Sequence[Configuration]):
    """Configurations of an :class:`AssemblyStack`, each made when it is read."""

    def __init__(self, stack: AssemblyStack, index: np.ndarray) -> None:
        self._stack, self._index = stack, index

    def __len__(self) -> int:
        return self._index.size

    @overload
    def __getitem__(self, k: int) -> Configuration: ...

    @overload
    def __getitem__(self, k: slice) -> list[Configuration]: ...

    def __getitem__(self, k: int | slice) -> Configuration | list[Configuration]:
        if isinstance(k, slice):
            return [self[j] for j in range(*k.indices(len(self)))]
        return self._stack.configuration(int(self._index[k]))


def assemble(mechanism: Mechanism, target: Target | None = None, initial_q: np.ndarray | None = None) -> Configuration:
    """Assemble ``mechanism`` at ``target`` (default: its home pose): :func:`assemble_stack` of one.

    Args:
        target: a :class:`Pose` or the independent coordinates (see :func:`check_target`).
        initial_q: warm start, e.g. the configuration of a nearby pose; default the home
            configuration (or, before home is known, :func:`initial_guess`).

    Raises:
        InvalidArgumentError: a target that is no pose, names a coordinate the robot is not
            placed by, or gives a value that is no finite number (``field`` names it).
        PoseOutsideWorkspaceError, UnreachablePoseError, SingularPoseError: naming the pose and,
            where one is at fault, the chain and joint (the ``pose``, ``chain``, ``joint`` fields).
    """
    check_mechanism(mechanism)
    target = mechanism.spec.home_pose if target is None else target
    return assemble_stack(mechanism, [target], initial_q).configuration(0)


def assemble_stack(mechanism: Mechanism, targets: Sequence[Target] | CheckedTargets, initial_q: np.ndarray | None = None) -> AssemblyStack:
    """Assemble ``mechanism`` at every target at once (the Newton iterations of all targets as
    array operations).

    Each target is solved exactly as :func:`assemble` documents; a target that fails keeps its
    error (naming the pose and, where one is at fault, the chain and joint) and does not stop
    the others.

    Args:
        targets: :class:`Pose` objects or mappings of the independent coordinates, or
            :class:`CheckedTargets` (already checked, as a sweep's workers receive them).
        initial_q: (N, nq) starting configurations; default the home configuration (or, before
            home is known, :func:`initial_guess`) for all.
    """
    check_mechanism(mechanism)
    return _assemble(mechanism, *_checked(mechanism, targets), initial_q)


def _assemble(
    mechanism: Mechanism, checked: CheckedTargets, failures: list[AssemblyError | InvalidArgumentError | None], initial_q: np.ndarray | None
) -> AssemblyStack:
    """:func:`assemble_stack` of targets already checked (``failures``: those that failed, which
    are not assembled)."""
    spec = mechanism.spec
    n = len(checked)
    values = checked.values
    names = target_coordinate_names(mechanism)
    six_dof = spec.independent_coordinates is None
    q = np.empty((n, mechanism.model.nq))
    q[:] = warm_start(mechanism) if initial_q is None else _checked_start(mechanism, initial_q, n)
    tree = tree_kinematics(mechanism)
    active = np.array([f is None for f in failures], dtype=bool)
    index = np.flatnonzero(active)
    if six_dof and index.size:
        q[index, tree.ff_q : tree.ff_q + 7] = platform_configurations(mechanism, rotation_from_rpy(values[index, 3:6]), values[index, 0:3])
    system = closure_system(mechanism, () if six_dof else names, platform_fixed=six_dof)
    q_active, state, converged, certified = _newton(system, q[index], values[index])
    q[index] = q_active
    rotations, positions = np.full((n, 3, 3), np.nan), np.full((n, 3), np.nan)
    residuals = np.full((n, len(mechanism.chains)), np.nan)
    rotations[index], positions[index], residuals[index] = state.platform_rotation, state.platform_position, state.chain_errors

    def where(k: int) -> dict[str, float]:
        return dict(zip(names, values[index[k]]))

    def label(k: int) -> str:
        return f"{spec.name} at ({format_coordinates(where(k))})"

    for k in np.flatnonzero(~converged).tolist():
        errors = state.chain_errors[k]
        worst = int(np.argmax(errors))
        failures[index[k]] = UnreachablePoseError(
            f"{label(k)}: the chains cannot be closed (no solution found; chain {mechanism.chains[worst].name!r} left with a closure error of {errors[worst]:.3g})",
            chain=mechanism.chains[worst].name,
        )
    singular = _rank_failures(mechanism, system, state.jacobian, certified | ~converged, label)
    for k, error in singular.items():
        failures[index[k]] = error
    good = np.flatnonzero(converged)
    if singular:
        good = good[[k not in singular for k in good]]
    for k, limit_error in _limit_failures(mechanism, q_active[good], lambda k: label(good[k])).items():
        failures[index[good[k]]] = limit_error
    if not six_dof:
        for k in good.tolist():
            i = index[k]
            if failures[i] is None and not np.isnan(checked.poses[i, 0]):
                requested = trusted_pose(checked.poses[i, :3], checked.poses[i, 3:])
                failures[i] = _dependent_coordinates_failure(mechanism, requested, rotations[i], positions[i], label(k))
    for k in range(len(index)):  # every failure of a solved pose names it as requested
        failure = failures[index[k]]
        if failure is not None and failure.pose is None:
            failure.pose = where(k)
    return AssemblyStack(mechanism, values, q, rotations, positions, residuals, tuple(failures))


def _checked_start(mechanism: Mechanism, initial_q: object, n: int) -> np.ndarray:
    """``initial_q`` as finite numbers of shape (nq,) or (N, nq).

    Raises:
        InvalidArgumentError: naming the shape expected, or the value that is not finite.
    """
    nq = mechanism.model.nq
    try:
        q = np.asarray(initial_q, dtype=float)
    except (TypeError, ValueError):
        raise InvalidArgumentError(f"{mechanism.name}: initial_q must be {nq} numbers (a Pinocchio configuration), got {type(initial_q).__name__}") from None
    if q.shape not in ((nq,), (n, nq), (1, nq)):
        raise InvalidArgumentError(f"{mechanism.name}: initial_q must have {nq} values (a Pinocchio configuration) per target, got shape {q.shape}")
    if not np.all(np.isfinite(q)):
        raise InvalidArgumentError(f"{mechanism.name}: initial_q holds values that are not finite")
    i = mechanism.model.idx_qs[mechanism.platform_joint_id]
    quaternion = q[..., i + 3 : i + 7]
    largest = np.max(np.abs(quaternion), axis=-1, keepdims=True)
    if np.any(largest == 0.0):
        raise InvalidArgumentError(f"{mechanism.name}: initial_q's platform quaternion (entries {i + 3}-{i + 6}) is zero")
    scaled = quaternion / largest  # normalised without overflow or underflow
    q = q.copy()
    q[..., i + 3 : i + 7] = scaled / np.linalg.norm(scaled, axis=-1, keepdims=True)
    return q


def assemble_from_neighbours(mechanism: Mechanism, targets: Sequence[Target] | CheckedTargets) -> AssemblyStack:
    """:func:`assemble_stack` from home, then continuation: a target that is unreachable from
    home is started again from the configuration of the nearest target already assembled (in
    the requested coordinates, m and rad alike), as long as that assembles more of them. A
    target that stays unreachable keeps the error of its start from home.

    For a grid or a trajectory this closes poses that a start from home misses (a far corner
    of the workspace), and gives the same configuration where both starts reach one.
    """
    check_mechanism(mechanism)
    checked, failures = _checked(mechanism, targets)
    stack = _assemble(mechanism, checked, failures, None)
    keys = stack.coordinates
    q, failures = stack.q.copy(), list(stack.failures)
    rotations, positions, residuals = stack.platform_rotations.copy(), stack.platform_positions.copy(), stack.closure_residuals.copy()
    while True:
        solved = np.array([f is None for f in failures])
        retry = np.array([isinstance(f, UnreachablePoseError) for f in failures])
        if not solved.any() or not retry.any():
            break
        solved_index, retry_index = np.flatnonzero(solved), np.flatnonzero(retry)
        distances = np.sum((keys[retry_index, None, :] - keys[None, solved_index, :]) ** 2, axis=2)
        starts = q[solved_index[np.argmin(distances, axis=1)]]
        again = _assemble(mechanism, checked.take(retry_index), [None] * len(retry_index), starts)
        closed = np.flatnonzero(again.ok)
        if not closed.size:
            break
        for k in closed:
            i = retry_index[k]
            q[i], rotations[i], positions[i], residuals[i], failures[i] = (
                again.q[k],
                again.platform_rotations[k],
                again.platform_positions[k],
                again.closure_residuals[k],
                None,
            )
    return AssemblyStack(mechanism, keys, q, rotations, positions, residuals, tuple(failures))


def _newton(system: ClosureSystem, q: np.ndarray, targets: np.ndarray) -> tuple[np.ndarray, ClosureState, np.ndarray, np.ndarray]:
    """Damped Gauss-Newton on every configuration of the stack (:func:`spm_vib.numerics.kernels.newton`):
    full steps, halved (down to 1e-6) until the residual norm decreases. Returns the
    configurations, their last state, whether each converged (residual below
    :data:`NEWTON_TOLERANCE`, or stalled below :data:`RESIDUAL_TOLERANCE`) and whether its
    closure equations are certainly of full rank (the bound of :func:`spm_vib.numerics.kernels._certified`)."""
    q = np.array(q, dtype=float)
    n, r, c = q.shape[0], system.n_rows, system.columns.size
    targets = np.ascontiguousarray(targets, dtype=float)
    residual, jacobian = np.empty((n, r)), np.zeros((n, r, c))
    chain_errors = np.empty((n, len(system.mechanism.chains)))
    rotation, position = np.empty((n, 3, 3)), np.empty((n, 3))
    converged, certified = np.zeros(n, dtype=bool), np.zeros(n, dtype=bool)
    frames, columns, closures, coordinates = system._kernel_tables
    blocks, integration = system.newton_tables
    settings = (MAX_ITERATIONS, NEWTON_TOLERANCE, RESIDUAL_TOLERANCE, RANK_RATIO)
    kernels.newton(
        q, system.tree.nv, targets, system.tree.tables, frames, columns, closures, coordinates, blocks, integration, settings,
        residual, jacobian, chain_errors, rotation, position, converged, certified,
    )  # fmt: skip
    return q, ClosureState(residual, jacobian, chain_errors, rotation, position), converged, certified


def _rank_failures(
    mechanism: Mechanism, system: ClosureSystem, jacobians: np.ndarray, skipped: np.ndarray, label: Callable[[int], str]
) -> dict[int, SingularPoseError]:
    """The poses whose closure equations lose rank (smallest singular value below
    :data:`RANK_RATIO` times the largest), each with its error naming the chain that carries
    the lost motion. The Newton kernel certified the ones it could by a bound on
    ``s_min / s_max`` from the LU factors of their blocks (:func:`spm_vib.numerics.kernels._certified`);
    the SVD decides only for the others (those not ``skipped``: certified, or not to be
    checked). ``label(k)``: the name of pose ``k`` in messages."""
    failures = {}
    for k in np.flatnonzero(~skipped).tolist():
        singular_values = np.linalg.svd(jacobians[k], compute_uv=False)
        if singular_values[-1] < RANK_RATIO * singular_values[0] or jacobians.shape[1] < jacobians.shape[2]:
            _, _, vt = np.linalg.svd(jacobians[k])
            lost = np.zeros(mechanism.model.nv)
            lost[system.columns] = vt[-1]
            chain = max(mechanism.chains, key=lambda ch: np.linalg.norm(lost[list(ch.v_indices)]))
            failures[k] = SingularPoseError(
                f"{label(k)}: singular configuration (closure equations lose rank, smallest singular value "
                f"{format_singular_value(singular_values[-1], singular_values[0])}); the lost motion is mostly in chain {chain.name!r}",
                chain=chain.name,
            )
    return failures


def _limit_failures(mechanism: Mechanism, q: np.ndarray, label: Callable[[int], str]) -> dict[int, UnreachablePoseError]:
    """The poses with a chain joint outside its URDF range (beyond :data:`LIMIT_SLACK`), each
    with its error naming the first such joint (and the pose, by ``label(k)``)."""
    tables = _tables(mechanism)
    values = q[:, tables.q_indices] if len(q) else np.zeros((0, tables.q_indices.size))
    outside = ~((tables.lower <= values) & (values <= tables.upper))
    failures = {}
    for k in np.flatnonzero(np.any(outside, axis=1)).tolist():
        chain, joint_id, i = tables.limit_joints[int(np.argmax(outside[k]))]
        lower, upper = mechanism.model.lowerPositionLimit[i], mechanism.model.upperPositionLimit[i]
        failures[k] = UnreachablePoseError(
            f"{label(k)}: chain {chain.name!r} needs joint {mechanism.joint_name(joint_id)!r} at {q[k, i]:.6g}, outside its range [{lower:.6g}, {upper:.6g}]",
            chain=chain.name,
            joint=mechanism.joint_name(joint_id),
            value=float(q[k, i]),
        )
    return failures


def _dependent_coordinates_failure(mechanism: Mechanism, target: Pose, rotation: np.ndarray, position: np.ndarray, label: str) -> UnreachablePoseError | None:
    """For a robot with fewer than six DOFs given a whole :class:`Pose`: the error if the
    assembled platform (from the independent coordinates) is not at that pose."""
    reached = Pose(position.copy(), pin.rpy.matrixToRpy(rotation))
    requested = target.vector()
    error = np.abs(np.concatenate([requested[:3] - reached.position, wrap_angle(requested[3:] - reached.rpy)]))
    if np.max(error) <= 1e-9:
        return None
    return UnreachablePoseError(
        f"{label}: the requested pose {target} is not reachable; its independent coordinates {', '.join(target_coordinate_names(mechanism))} give {reached}"
    )


#: Gauss-Newton steps of :func:`nearest_configuration` before it gives up.
_MAX_STEPS = 200


def joint_indices(mechanism: Mechanism) -> dict[str, tuple[int, int]]:
    """Joint name -> (q index, v index) of every chain joint."""
    return {name: (qi, vi) for c in mechanism.chains for name, qi, vi in zip(c.spec.joints, c.q_indices, c.v_indices)}


def is_revolute_joint(mechanism: Mechanism, name: str) -> bool:
    return mechanism.model.joints[mechanism.model.getJointId(name)].shortname().startswith("JointModelR")


def nearest_configuration(
    mechanism: Mechanism,
    joint_values: Mapping[str, float],
    target: Target | None = None,
    hold: Sequence[str] = (),
    initial_q: np.ndarray | None = None,
) -> Configuration:
    """The closed configuration nearest to ``joint_values`` (least squares over the named joints).

    Args:
        joint_values: joint name -> value (rad or m); joints not named are free.
        target: a platform pose or the independent coordinates (as for :func:`~spm_vib.mechanism.assembly.assemble`);
            ``None``: the platform is free too.
        hold: names of joints kept exactly at their ``joint_values`` (e.g. the actuators).
        initial_q: where to start (default: the neutral configuration with the named joints
            at their values and the platform at home).

    Raises:
        AssemblyError: an unknown joint name, or no closed configuration found
            (:class:`~spm_vib.base.errors.UnreachablePoseError`).
    """
    spec = mechanism.spec
    model = mechanism.model
    columns = joint_indices(mechanism)
    for name in (*joint_values, *hold):
        if name not in columns:
            raise AssemblyError(f"{spec.name}: no chain joint {name!r}; joints: {', '.join(columns)}")
    for name in hold:
        if name not in joint_values:
            raise AssemblyError(f"{spec.name}: held joint {name!r} needs a value in joint_values")
    q = np.array(initial_q, dtype=float) if initial_q is not None else pin.neutral(model)
    if initial_q is None:
        _set_platform(mechanism, q, spec.home_pose)
        for name, value in joint_values.items():
            q[columns[name][0]] = value
    coordinates: dict[str, float] = {}
    platform_fixed = False
    if target is not None:
        coordinates = check_target(mechanism, target)
        if spec.independent_coordinates is None:
            _set_platform(mechanism, q, Pose.from_vector([coordinates[n] for n in COORDINATE_NAMES[:6]]))
            coordinates, platform_fixed = {}, True
    system = closure_system(mechanism, tuple(coordinates), platform_fixed=platform_fixed)
    targets = np.array([list(coordinates.values())], dtype=float)
    position = {int(v): k for k, v in enumerate(system.columns)}
    wanted = [(columns[n][0], position[columns[n][1]], float(v)) for n, v in joint_values.items()]
    held = [position[columns[n][1]] for n in hold]
    W = np.zeros((len(wanted), len(system.columns)))
    for row, (_, col, _) in enumerate(wanted):
        W[row, col] = 1.0
    H = np.zeros((len(held), len(system.columns)))
    for row, col in enumerate(held):
        H[row, col] = 1.0
    held_rows = [k for k, (_, col, _) in enumerate(wanted) if col in held]
    label = f"{spec.name} near the joint values ({format_coordinates(dict(joint_values))})"
    dv = np.zeros(model.nv)
    rng = np.random.default_rng(0)
    for _ in range(_MAX_STEPS):
        state = system.evaluate(q[None], targets)
        residual, J = state.residual[0], state.jacobian[0]
        gap = np.array([value - q[qi] for qi, _, value in wanted])
        residual = np.concatenate([residual, -gap[held_rows]]) if held else residual
        J = np.vstack([J, H]) if held else J
        correction = -np.linalg.lstsq(J, residual, rcond=None)[0]
        N = scipy.linalg.null_space(J, rcond=1e-10)
        step = correction
        if N.shape[1] and len(wanted):
            z = np.linalg.lstsq(W @ N, gap - W @ correction, rcond=None)[0]
            step = correction + N @ z
        largest = float(np.max(np.abs(step))) if step.size else 0.0
        if largest > 0.5:  # keep far seeds from jumping over modes
            step *= 0.5 / largest
        if largest < 1e-9 and np.max(np.abs(residual)) > RESIDUAL_TOLERANCE:
            # stuck where the closure error has no first-order cure (e.g. every link in line at
            # a URDF's q = 0): leave the singular configuration by a small seeded move
            step = 1e-2 * rng.standard_normal(len(step))
            step[held] = 0.0
        dv[:] = 0.0
        dv[system.columns] = step
        q = system.tree.integrate(q[None], dv[None])[0]
        if largest < 1e-12 and np.max(np.abs(residual)) < NEWTON_TOLERANCE:
            break
    final = system.evaluate(q[None], targets, with_jacobian=False)
    residual, chain_errors = final.residual[0], final.chain_errors[0]
    if np.max(np.abs(residual)) > RESIDUAL_TOLERANCE:
        worst = int(np.argmax(chain_errors))
        raise UnreachablePoseError(
            f"{label}: the chains cannot be closed (chain {mechanism.chains[worst].name!r} left with a closure error of {chain_errors[worst]:.3g})",
            chain=mechanism.chains[worst].name,
        )
    for name, (qi, _) in columns.items():
        lower, upper = model.lowerPositionLimit[qi], model.upperPositionLimit[qi]
        if not lower - LIMIT_SLACK <= q[qi] <= upper + LIMIT_SLACK:
            raise UnreachablePoseError(
                f"{label}: the nearest closed configuration needs joint {name!r} at {q[qi]:.6g}, outside its range [{lower:.6g}, {upper:.6g}]",
                joint=name,
                value=float(q[qi]),
            )
    pose = Pose(final.platform_position[0].copy(), pin.rpy.matrixToRpy(final.platform_rotation[0]))
    return Configuration(q=q, pose=pose, closure_residuals=tuple(float(e) for e in chain_errors))
