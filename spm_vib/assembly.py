"""Closed-loop assembly: from a platform pose (or independent coordinates) to a configuration.

Every chain's joint positions, and for a robot with fewer than six DOFs the dependent platform
coordinates, are solved by a damped Gauss-Newton iteration on the closure equations (spherical
point closures: 3 equations, welds: 6) plus the coordinates that fix the pose. Jacobians are
Pinocchio frame Jacobians; steps go through ``pin.integrate``. The result is checked: closure
residual below :data:`RESIDUAL_TOLERANCE`, joints inside their URDF limits, equations of full
rank; otherwise an :class:`~spm_vib.errors.AssemblyError` names the pose and the chain.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import scipy.linalg

from .conventions import RANK_RATIO
from .description.mechanism import ASSEMBLY_HOOKS, Closure, Mechanism
from .errors import (
    AssemblyError,
    PoseOutsideWorkspaceError,
    SingularPoseError,
    UnreachablePoseError,
)
from .per_mechanism import ThreadData, per_mechanism
from .pose import (
    ANGLE_NAMES,
    COORDINATE_NAMES,
    Pose,
    format_coordinates,
    pose_coordinates,
    wrap_angle,
)

__all__ = [
    "LIMIT_SLACK",
    "MAX_ITERATIONS",
    "NEWTON_TOLERANCE",
    "RESIDUAL_TOLERANCE",
    "Configuration",
    "assemble",
    "check_target",
    "closure_equations",
    "home_configuration",
    "initial_guess",
    "nearest_configuration",
    "platform_configuration",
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
    if mechanism._home is None:
        mechanism._home = assemble(mechanism, mechanism.spec.home_pose)
    return mechanism._home


def warm_start(mechanism: Mechanism) -> np.ndarray:
    """A configuration to start an assembly from (a copy): home if known, else :func:`initial_guess`."""
    return (mechanism._home.q if mechanism._home is not None else initial_guess(mechanism)).copy()


ASSEMBLY_HOOKS.update(home=home_configuration, warm_start=warm_start)


def platform_configuration(mechanism: Mechanism, pose: Pose) -> np.ndarray:
    """The free-flyer configuration (XYZQUAT, 7) that puts the platform frame at ``pose``
    (``oMf = jointPlacement * M(q) * frame placement``)."""
    model = mechanism.model
    joint_placement = model.jointPlacements[mechanism.platform_joint_id]
    frame_placement = model.frames[mechanism.platform_frame_id].placement
    return pin.SE3ToXYZQUAT(joint_placement.inverse() * pose.placement * frame_placement.inverse())


def _set_platform(mechanism: Mechanism, q: np.ndarray, pose: Pose) -> None:
    i = mechanism.model.idx_qs[mechanism.platform_joint_id]
    q[i : i + 7] = platform_configuration(mechanism, pose)


def check_target(mechanism: Mechanism, target: Target) -> dict[str, float]:
    """Validate a target against the robot's DOFs and workspace; return its coordinates.

    A 6-DOF robot takes a :class:`Pose` or a mapping of ``x y z roll pitch yaw``. A robot with
    fewer DOFs takes a mapping of exactly its independent coordinates, or a :class:`Pose` from
    which they are read (the rest of that pose is checked after assembly).

    Raises:
        AssemblyError: wrong coordinates or a value that is not finite.
        PoseOutsideWorkspaceError: a coordinate outside the spec's workspace box.
    """
    spec = mechanism.spec
    needed = spec.independent_coordinates or COORDINATE_NAMES[:6]
    if isinstance(target, Pose):
        values = pose_coordinates(target, spec.tool_point)
    elif not isinstance(target, Mapping):
        raise AssemblyError(f"{spec.name}: a pose target is a Pose or a mapping of the coordinates {', '.join(needed)}; got {type(target).__name__}")
    else:
        values = {str(k): v for k, v in target.items()}
        if set(values) != set(needed):
            raise AssemblyError(f"{spec.name}: a pose is given by the coordinates {', '.join(needed)}; got {', '.join(values) or 'none'}")
        for name, value in values.items():
            if not isinstance(value, (int, float, np.floating, np.integer)) or not np.isfinite(value):
                raise AssemblyError(f"{spec.name}: pose coordinate {name}={value!r} is not a finite number")
    for name, (lower, upper) in (spec.workspace or {}).items():
        if name in values and not lower - 1e-12 <= values[name] <= upper + 1e-12:
            raise PoseOutsideWorkspaceError(
                f"{spec.name}: pose ({format_coordinates({k: values[k] for k in needed if k in values})}) is outside the workspace: "
                f"{name}={values[name]:.6g} not in [{lower:.6g}, {upper:.6g}]"
            )
    return {name: float(values[name]) for name in needed}


def closure_equations(closure: Closure, data: pin.Data, frame_jacobian=None) -> tuple[np.ndarray, np.ndarray | None]:
    """Residual (m, rad) of one closure at ``data``'s frame placements, and its Jacobian rows
    from ``frame_jacobian(frame_id)`` (6 x nv, LOCAL_WORLD_ALIGNED) if given.

    ``point``: ``p_a - p_b``; ``weld``: and ``log3(R_a R_b^T)``; ``revolute``: ``p_a - p_b`` and
    ``z_a . x_b``, ``z_a . y_b`` (the z axes aligned), whose rates are ``(z_a x x_b) . (w_a - w_b)``
    and ``(z_a x y_b) . (w_a - w_b)``.
    """
    a, b = data.oMf[closure.chain_frame_id], data.oMf[closure.other_frame_id]
    error = a.translation - b.translation
    if closure.type == "weld":
        error = np.concatenate([error, pin.log3(a.rotation @ b.rotation.T)])
    elif closure.type == "revolute":
        z, x, y = a.rotation[:, 2], b.rotation[:, 0], b.rotation[:, 1]
        error = np.concatenate([error, [z @ x, z @ y]])
    if frame_jacobian is None:
        return error, None
    J = frame_jacobian(closure.chain_frame_id) - frame_jacobian(closure.other_frame_id)
    if closure.type == "point":
        return error, J[:3]
    if closure.type == "weld":
        return error, J
    return error, np.vstack([J[:3], np.cross(z, x) @ J[3:6], np.cross(z, y) @ J[3:6]])


class _AssemblyTables:
    """What the model fixes for the assembly, read once per mechanism: the pin.Data this module
    owns (the kinematics has its own), the chain joints' configuration indices and limits."""

    def __init__(self, mechanism: Mechanism) -> None:
        model = mechanism.model
        self._data = ThreadData(model)
        self.limit_joints = [(chain, joint_id, i) for chain in mechanism.chains for joint_id, i in zip(chain.joint_ids, chain.q_indices)]
        self.q_indices = np.array([i for _, _, i in self.limit_joints], dtype=int)
        self.lower = model.lowerPositionLimit[self.q_indices] - LIMIT_SLACK
        self.upper = model.upperPositionLimit[self.q_indices] + LIMIT_SLACK

    @property
    def data(self) -> pin.Data:
        """This module's own pin.Data for the mechanism (one per thread)."""
        return self._data.get()


_tables = per_mechanism(_AssemblyTables)


class _ClosureSystem:
    """Residual and Jacobian of the assembly equations at a configuration."""

    def __init__(self, mechanism: Mechanism, coordinates: Mapping[str, float], platform_fixed: bool) -> None:
        self.mechanism = mechanism
        self.coordinates = coordinates
        self.data = _tables(mechanism).data
        model = mechanism.model
        chain_columns = [i for c in mechanism.chains for i in c.v_indices]
        if platform_fixed:
            self.columns = np.array(chain_columns)
        else:
            start = model.idx_vs[mechanism.platform_joint_id]
            self.columns = np.array(list(range(start, start + 6)) + chain_columns)

    def evaluate(self, q: np.ndarray, with_jacobian: bool = True) -> tuple[np.ndarray, np.ndarray | None, list[float]]:
        mech = self.mechanism
        model, data = mech.model, self.data
        if with_jacobian:
            pin.computeJointJacobians(model, data, q)
        else:
            pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        rows, jac_rows, chain_errors = [], [], []
        frame_jacobian = (lambda f: pin.getFrameJacobian(model, data, f, pin.LOCAL_WORLD_ALIGNED)) if with_jacobian else None
        for chain in mech.chains:
            worst = 0.0
            for closure in chain.closures:
                error, jac = closure_equations(closure, data, frame_jacobian)
                rows.append(error)
                worst = max(worst, float(np.max(np.abs(error))))
                if with_jacobian:
                    jac_rows.append(jac)
            chain_errors.append(worst)
        if self.coordinates:
            values, jacobian = self._coordinates(q, with_jacobian, frame_jacobian)
            rows.append(values)
            jac_rows.append(jacobian)
        residual = np.concatenate(rows)
        jacobian = np.vstack(jac_rows)[:, self.columns] if with_jacobian else None
        return residual, jacobian, chain_errors

    def _coordinates(self, q, with_jacobian, frame_jacobian) -> tuple[np.ndarray, np.ndarray | None]:
        mech = self.mechanism
        platform = self.data.oMf[mech.platform_frame_id]
        rpy = pin.rpy.matrixToRpy(platform.rotation)
        values, rows = [], []
        J_platform = frame_jacobian(mech.platform_frame_id) if with_jacobian else None
        J_tool = frame_jacobian(mech.tool_frame_id) if with_jacobian and any(n.startswith("tool") for n in self.coordinates) else None
        rpy_rates = pin.rpy.computeRpyJacobianInverse(rpy, pin.WORLD) if with_jacobian else None
        for name, target in self.coordinates.items():
            if name in ("x", "y", "z"):
                axis = "xyz".index(name)
                values.append(platform.translation[axis] - target)
                rows.append(J_platform[axis] if with_jacobian else None)
            elif name in ANGLE_NAMES:
                axis = ("roll", "pitch", "yaw").index(name)
                values.append(wrap_angle(rpy[axis] - target))
                rows.append(rpy_rates[axis] @ J_platform[3:6] if with_jacobian else None)
            else:
                axis = "xyz".index(name[-1])
                values.append(self.data.oMf[mech.tool_frame_id].translation[axis] - target)
                rows.append(J_tool[axis] if with_jacobian else None)
        return np.array(values, dtype=float), (np.vstack(rows) if with_jacobian else None)


def assemble(mechanism: Mechanism, target: Target | None = None, initial_q: np.ndarray | None = None) -> Configuration:
    """Assemble ``mechanism`` at ``target`` (default: its home pose).

    Args:
        target: a :class:`Pose` or the independent coordinates (see :func:`check_target`).
        initial_q: warm start, e.g. the configuration of a nearby pose; default the home
            configuration (or, before home is known, :func:`initial_guess`).

    Raises:
        PoseOutsideWorkspaceError, UnreachablePoseError, SingularPoseError: naming the pose and,
        where one is at fault, the chain and joint.
    """
    spec = mechanism.spec
    target = spec.home_pose if target is None else target
    coordinates = check_target(mechanism, target)
    label = f"{spec.name} at ({format_coordinates(coordinates)})"
    q = np.array(initial_q if initial_q is not None else mechanism.warm_start(), dtype=float)
    six_dof = spec.independent_coordinates is None
    if six_dof:
        _set_platform(mechanism, q, Pose.from_vector([coordinates[n] for n in COORDINATE_NAMES[:6]]))
    system = _ClosureSystem(mechanism, {} if six_dof else coordinates, platform_fixed=six_dof)
    q, jacobian, chain_errors = _newton(mechanism, system, q, label)
    _check_rank(mechanism, system, jacobian, label)
    _check_limits(mechanism, q, label)
    configuration = Configuration(q=q, pose=Pose.from_placement(system.data.oMf[mechanism.platform_frame_id]), closure_residuals=tuple(chain_errors))
    if isinstance(target, Pose) and not six_dof:
        _check_dependent_coordinates(mechanism, target, configuration, label)
    return configuration


def _newton(mechanism: Mechanism, system: _ClosureSystem, q: np.ndarray, label: str) -> tuple[np.ndarray, np.ndarray, list[float]]:
    model = mechanism.model
    dv = np.zeros(model.nv)
    residual, jacobian, chain_errors = system.evaluate(q)
    for _ in range(MAX_ITERATIONS):
        if np.max(np.abs(residual)) < NEWTON_TOLERANCE:
            return q, jacobian, chain_errors
        if jacobian.shape[0] == jacobian.shape[1]:
            try:
                step = np.linalg.solve(jacobian, -residual)
            except np.linalg.LinAlgError:
                step = np.linalg.lstsq(jacobian, -residual, rcond=None)[0]
        else:
            step = np.linalg.lstsq(jacobian, -residual, rcond=None)[0]
        norm, scale = np.linalg.norm(residual), 1.0
        while scale > 1e-6:
            dv[:] = 0.0
            dv[system.columns] = scale * step
            q_trial = pin.integrate(model, q, dv)
            trial = system.evaluate(q_trial)  # with its Jacobian: the next iteration's, if accepted
            if np.linalg.norm(trial[0]) < norm or np.max(np.abs(trial[0])) < NEWTON_TOLERANCE:
                break
            scale *= 0.5
        else:
            break
        q = q_trial
        residual, jacobian, chain_errors = trial
    worst = int(np.argmax(chain_errors))
    if max(chain_errors) < RESIDUAL_TOLERANCE and np.max(np.abs(residual)) < RESIDUAL_TOLERANCE:
        return q, jacobian, chain_errors
    raise UnreachablePoseError(
        f"{label}: the chains cannot be closed (no solution found; chain {mechanism.chains[worst].name!r} "
        f"left with a closure error of {chain_errors[worst]:.3g})"
    )


def _check_rank(mechanism: Mechanism, system: _ClosureSystem, jacobian: np.ndarray, label: str) -> None:
    """The closure equations keep full rank (smallest singular value at least
    :data:`RANK_RATIO` times the largest). A square Jacobian is first certified by the bound
    ``s_min / s_max >= 1 / (|J|_F |J^-1|_F)``; the SVD decides only where that bound does not."""
    if jacobian.shape[0] == jacobian.shape[1]:
        try:
            bound = 1.0 / (np.linalg.norm(jacobian) * np.linalg.norm(np.linalg.inv(jacobian)))
        except np.linalg.LinAlgError:
            bound = 0.0
        if np.isfinite(bound) and bound >= RANK_RATIO:
            return
    singular_values = np.linalg.svd(jacobian, compute_uv=False)
    if singular_values[-1] < RANK_RATIO * singular_values[0] or jacobian.shape[0] < jacobian.shape[1]:
        # Name the chain whose joints carry the lost direction.
        _, _, vt = np.linalg.svd(jacobian)
        lost = np.zeros(mechanism.model.nv)
        lost[system.columns] = vt[-1]
        chain = max(mechanism.chains, key=lambda c: np.linalg.norm(lost[list(c.v_indices)]))
        raise SingularPoseError(
            f"{label}: singular configuration (closure equations lose rank, smallest singular value "
            f"{singular_values[-1]:.3g}); the lost motion is mostly in chain {chain.name!r}"
        )


def _check_limits(mechanism: Mechanism, q: np.ndarray, label: str) -> None:
    tables = _tables(mechanism)
    values = q[tables.q_indices]
    outside = np.flatnonzero(~((tables.lower <= values) & (values <= tables.upper)))
    if outside.size:
        chain, joint_id, i = tables.limit_joints[int(outside[0])]
        lower, upper = mechanism.model.lowerPositionLimit[i], mechanism.model.upperPositionLimit[i]
        raise UnreachablePoseError(
            f"{label}: chain {chain.name!r} needs joint {mechanism.joint_name(joint_id)!r} at {q[i]:.6g}, outside its range [{lower:.6g}, {upper:.6g}]"
        )


def _check_dependent_coordinates(mechanism: Mechanism, target: Pose, configuration: Configuration, label: str) -> None:
    requested, reached = target.vector(), configuration.pose.vector()
    error = np.abs(np.concatenate([requested[:3] - reached[:3], wrap_angle(requested[3:] - reached[3:])]))
    if np.max(error) > 1e-9:
        raise UnreachablePoseError(
            f"{label}: the requested pose {target} is not reachable; its independent coordinates "
            f"{', '.join(mechanism.spec.independent_coordinates)} give {configuration.pose}"
        )


#: Gauss-Newton steps of :func:`nearest_configuration` before it gives up.
_MAX_STEPS = 200


def _joint_columns(mechanism: Mechanism) -> dict[str, tuple[int, int]]:
    """Joint name -> (q index, v index) of every chain joint."""
    return {name: (qi, vi) for c in mechanism.chains for name, qi, vi in zip(c.spec.joints, c.q_indices, c.v_indices)}


def _is_revolute(mechanism: Mechanism, name: str) -> bool:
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
        target: a platform pose or the independent coordinates (as for :func:`~spm_vib.assembly.assemble`);
            ``None``: the platform is free too.
        hold: names of joints kept exactly at their ``joint_values`` (e.g. the actuators).
        initial_q: where to start (default: the neutral configuration with the named joints
            at their values and the platform at home).

    Raises:
        AssemblyError: an unknown joint name, or no closed configuration found
            (:class:`~spm_vib.errors.UnreachablePoseError`).
    """
    spec = mechanism.spec
    model = mechanism.model
    columns = _joint_columns(mechanism)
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
    system = _ClosureSystem(mechanism, coordinates, platform_fixed=platform_fixed)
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
        residual, J, chain_errors = system.evaluate(q)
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
        q = pin.integrate(model, q, dv)
        if largest < 1e-12 and np.max(np.abs(residual)) < NEWTON_TOLERANCE:
            break
    residual, _, chain_errors = system.evaluate(q, with_jacobian=False)
    if np.max(np.abs(residual)) > RESIDUAL_TOLERANCE:
        worst = int(np.argmax(chain_errors))
        raise UnreachablePoseError(
            f"{label}: the chains cannot be closed (chain {mechanism.chains[worst].name!r} left with a closure error of {chain_errors[worst]:.3g})"
        )
    for name, (qi, _) in columns.items():
        lower, upper = model.lowerPositionLimit[qi], model.upperPositionLimit[qi]
        if not lower - LIMIT_SLACK <= q[qi] <= upper + LIMIT_SLACK:
            raise UnreachablePoseError(
                f"{label}: the nearest closed configuration needs joint {name!r} at {q[qi]:.6g}, outside its range [{lower:.6g}, {upper:.6g}]"
            )
    # the last evaluation placed the frames at q in the assembly's own data
    return Configuration(q=q, pose=Pose.from_placement(system.data.oMf[mechanism.platform_frame_id]), closure_residuals=tuple(chain_errors))
