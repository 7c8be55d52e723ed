"""The wrench system of the overall vibration model: geometry, checks and deformation rows.

Each wrench (paper Eq. 27-38; any number, at least six independent ones for the overall model:
redundant actuation and overconstrained chains simply add rows) is an actuation wrench (a locked
actuator) or a constraint wrench of one chain. Here each becomes a unit wrench ``W = [f; m_o]`` at the current
configuration, is checked for reciprocity with its chain's screws, and gives its row of the
deformation Jacobian ``J`` (docs/method.md section 5):

- ``"paper"`` rows (default, Eq. 58/64/69/74): the locked joint's rate ``e_j J_i^+ J_p``;
  the relative velocity at the force's point between the platform and the chain link it acts on,
  along the force; the relative angular velocity about a torque's axis.
- ``"reciprocal"`` rows: ``W o V_p`` with ``V_p = J_p q_dot``; frame- and unit-independent. The
  two agree for constraint wrenches; for actuation wrenches of chains with fewer than six screws
  they agree only on the twists the chain can follow.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import cast

import numpy as np
import pinocchio as pin
import scipy.linalg

from ..base.conventions import RANK_RATIO, twist_from_pinocchio
from ..base.errors import DescriptionError, SpmVibError, UnstableModelError, check_choice
from ..base.options import ROW_KINDS, Rows
from ..description.mechanism import Mechanism, ResolvedWrench
from ..numerics import kernels
from ..numerics.screws import reciprocal_product, wrench_row
from ..numerics.stacked_linalg import certified, full_rank_by_svd, inverses
from .assembly import home_configuration
from .kinematics import KinematicsStack, MechanismKinematics, mechanism_kinematics
from .per_mechanism import per_mechanism

__all__ = [
    "ROW_KINDS",
    "check_distinct_wrenches",
    "check_wrench_reciprocity",
    "deformation_jacobian",
    "deformation_jacobians",
    "full_rank",
    "joint_axis",
    "missing_stiffness",
    "stiffness_failures",
    "unit_wrench",
    "unit_wrench_stack",
    "unit_wrenches",
]

RECIPROCITY_TOLERANCE = 1e-9

#: One pose (:class:`MechanismKinematics`) or N (:class:`KinematicsStack`): the private row
#: functions read the same attributes of both, with a leading pose axis for the stack.
Kinematics = MechanismKinematics | KinematicsStack


def joint_axis(model: pin.Model, jacobians: np.ndarray, joint_id: int) -> np.ndarray:
    """World axis of a 1-DOF joint from Pinocchio's world joint Jacobians (6 x nv, or a stack
    (..., 6, nv)): the angular part of its screw (revolute) or the linear part (prismatic)."""
    screw = twist_from_pinocchio(jacobians[..., model.idx_vs[joint_id]], axis=-1)
    return screw[..., 3:6] if model.joints[joint_id].shortname().startswith("JointModelP") else screw[..., 0:3]


@dataclass(frozen=True)
class _WrenchTables:
    """The wrench geometry as :func:`spm_vib.numerics.kernels.unit_wrenches` reads it, fixed by the spec.

    Attributes:
        directed: per wrench, whether it is a force or a torque (its direction from the
            geometry); a ``joint`` wrench is a row of its chain's ``J_i^+``.
        table, vectors: the kernel's rows of the directed wrenches.
        vector_frames: the frames whose axes ``VECTOR_IN_FRAME`` directions read.
    """

    directed: np.ndarray
    table: np.ndarray
    vectors: np.ndarray
    vector_frames: np.ndarray


def _build_wrench_tables(mechanism: Mechanism) -> _WrenchTables:
    model = mechanism.model

    def joint(joint_id: int) -> tuple[int, int]:
        return model.idx_vs[joint_id], int(model.joints[joint_id].shortname().startswith("JointModelP"))

    rows: list[tuple[int, ...]] = []
    vectors: list[np.ndarray] = []
    vector_frames: list[int] = []
    for wrench in mechanism.wrenches:
        if wrench.spec.type == "joint":
            continue
        vector = np.zeros(3)
        if wrench.axis_joint_id is not None:
            (a, prismatic_a), (b, prismatic_b) = joint(wrench.axis_joint_id), (0, 0)
            how, c = kernels.AXIS_OF_JOINT, 0
        elif wrench.normal_joint_ids is not None:
            (a, prismatic_a), (b, prismatic_b) = (joint(j) for j in wrench.normal_joint_ids)
            how, c = kernels.NORMAL_OF_JOINTS, 0
        elif wrench.plane_frame_ids is not None:
            (a, b, c), prismatic_a, prismatic_b = wrench.plane_frame_ids, 0, 0
            how = kernels.NORMAL_OF_PLANE
        elif wrench.vector_frame_id is not None:
            a, b, c, prismatic_a, prismatic_b = 0, 0, len(vector_frames), 0, 0
            assert wrench.vector is not None, "a wrench with a vector_frame_id has its vector"
            how, vector = kernels.VECTOR_IN_FRAME, wrench.vector
            vector_frames.append(wrench.vector_frame_id)
        else:
            assert wrench.from_frame_id is not None and wrench.to_frame_id is not None, "a direction from a frame to a frame (the only form left)"
            a, b, c, prismatic_a, prismatic_b = wrench.from_frame_id, wrench.to_frame_id, 0, 0, 0
            how = kernels.FROM_FRAME_TO_FRAME
        point = wrench.point_frame_id if wrench.is_force else 0
        assert point is not None, "a force has the frame its line passes through (the spec requires one)"
        rows.append((int(wrench.is_force), how, a, b, c, prismatic_a, prismatic_b, point))
        vectors.append(vector)
    return _WrenchTables(
        directed=np.array([w.spec.type != "joint" for w in mechanism.wrenches], dtype=bool),
        table=np.array(rows, dtype=np.int64).reshape(-1, 8),
        vectors=np.array(vectors, dtype=float).reshape(-1, 3),
        vector_frames=np.array(vector_frames, dtype=np.int64),
    )


_wrench_tables = per_mechanism(_build_wrench_tables)


def _unit_wrenches(kinematics: Kinematics) -> tuple[np.ndarray, np.ndarray]:
    """Every spec wrench's unit wrench ``[f; m_o]`` (..., m, 6) at the pose(s) of
    ``kinematics``, and where it has no direction (a zero-length vector; ..., m, bool; the
    wrench there is a finite placeholder along x).

    A force or torque follows from the geometry (:func:`spm_vib.numerics.kernels.unit_wrenches`); a
    ``joint`` wrench is row ``j`` of ``J_i^+`` read as a wrench (``W o V = e_j J_i^+ V``).
    """
    mech = kinematics.mechanism
    tables = _wrench_tables(mech)
    one_pose = isinstance(kinematics, MechanismKinematics)
    if isinstance(kinematics, MechanismKinematics):
        screws, positions = twist_from_pinocchio(kinematics.tree_jacobians)[None], kinematics.frame_positions[None]
    else:
        screws, positions = kinematics.screws, kinematics.frame_positions
    n_poses = len(screws)
    W = np.empty((n_poses, len(mech.wrenches), 6))
    zero = np.zeros((n_poses, len(mech.wrenches)), dtype=bool)
    if tables.table.size:
        rotations = np.zeros((n_poses, 1, 3, 3))
        if tables.vector_frames.size:  # every frame's axes, computed on first use
            rotations = (kinematics.frame_rotations[None] if one_pose else kinematics.frame_rotations)[:, tables.vector_frames]
        directed_W, directed_zero = np.empty((n_poses, len(tables.table), 6)), np.empty((n_poses, len(tables.table)), dtype=bool)
        kernels.unit_wrenches(
            np.ascontiguousarray(screws),
            np.ascontiguousarray(positions),
            np.ascontiguousarray(rotations),
            tables.table,
            tables.vectors,
            directed_W,
            directed_zero,
        )
        W[:, tables.directed], zero[:, tables.directed] = directed_W, directed_zero
    for k in np.flatnonzero(~tables.directed):
        wrench = mech.wrenches[k]
        W[:, k] = wrench_row(kinematics.chains[wrench.chain].inverse[..., wrench.joint_position, :])  # wrench_row is its own inverse
    return (W[0], zero[0]) if one_pose else (W, zero)


def _no_direction(mechanism: Mechanism, wrench: ResolvedWrench, where: str) -> DescriptionError:
    """The error of a wrench without direction at the pose ``where`` names (e.g. ``"tricept at Pose(...)"``)."""
    return DescriptionError(
        mechanism.spec.source,
        f"wrenches[{mechanism.wrenches.index(wrench)}].direction",
        f"wrench {wrench.name!r} has no direction (zero-length vector) at {where.removeprefix(mechanism.name + ' at ')}",
        wrench=wrench.name,
        chain=mechanism.chains[wrench.chain].name,
    )


def unit_wrench(kinematics: MechanismKinematics, wrench: ResolvedWrench) -> np.ndarray:
    """The unit wrench ``[f; m_o]`` (world, paper order) of one spec wrench at this configuration.

    A ``joint`` wrench is row ``j`` of ``J_i^+`` read as a wrench (``W o V = e_j J_i^+ V``).

    Raises:
        DescriptionError: the wrench's direction vector has zero length here.
    """
    W, zero = _unit_wrenches(kinematics)
    k = kinematics.mechanism.wrenches.index(wrench)
    if zero[k]:
        raise _no_direction(kinematics.mechanism, wrench, kinematics.label)
    return W[k]


def unit_wrench_stack(stack: KinematicsStack) -> np.ndarray:
    """Every spec wrench's unit wrench at every pose of ``stack`` (N x m x 6, ``[f; m_o]``).
    Where a wrench has no direction (a pose :func:`deformation_jacobians` fails with a
    :class:`~spm_vib.base.errors.DescriptionError`) it holds a finite placeholder."""
    return _unit_wrenches(stack)[0]


def unit_wrenches(kinematics: MechanismKinematics) -> np.ndarray:
    """All unit wrenches as columns (6 x m).

    Raises:
        DescriptionError: a wrench's direction vector has zero length here (the first such).
    """
    W, zero = _unit_wrenches(kinematics)
    if zero.any():
        raise _no_direction(kinematics.mechanism, kinematics.mechanism.wrenches[int(np.argmax(zero))], kinematics.label)
    return W.T


def _screw_names(mechanism: Mechanism, chain_index: int) -> list[str]:
    chain = mechanism.chains[chain_index]
    names = [f"joint {j!r}" for j in chain.spec.joints]
    for closure in chain.closures:
        where = closure.spec.other_frame
        if closure.type == "point":
            names += [f"the spherical closure at {where!r} (axis {a})" for a in "xyz"]
        elif closure.type == "revolute":
            names.append(f"the revolute closure at {where!r}")
    return names


def check_wrench_reciprocity(kinematics: MechanismKinematics) -> None:
    """Check every wrench against its chain's motions (:attr:`ChainKinematics.motions`).

    A constraint wrench must do no work on any motion of its chain (reciprocal to its twist
    system: for a serial chain, to every screw); an actuation wrench must do no work on the
    motions with its joint locked, and work on the motion its joint drives.

    Raises:
        DescriptionError: naming the wrench and the joint (screw) it is not reciprocal to.
    """
    mech = kinematics.mechanism
    unit, zero = _unit_wrenches(kinematics)
    for index, wrench in enumerate(mech.wrenches):
        chain = kinematics.chains[wrench.chain]
        s = chain.screws.shape[1]
        theta, twists = chain.motions[:s], chain.motions[s:]
        if zero[index]:
            raise _no_direction(mech, wrench, kinematics.label)
        W = unit[index]
        names = _screw_names(mech, wrench.chain)
        field = f"wrenches[{index}]"
        if wrench.joint_position is not None:
            row = theta[wrench.joint_position]
            drive = row / (row @ row) if row @ row > 0 else row
            work = float(reciprocal_product(W, twists @ drive))
            if abs(work) < 1e-6:
                name = names[wrench.joint_position]
                raise DescriptionError(
                    mech.spec.source,
                    field,
                    f"actuation wrench {wrench.name!r} does no work on its locked {name} (reciprocal product {work:.3g})",
                    wrench=wrench.name,
                    chain=chain.chain.name,
                    value=work,
                )
            locked = scipy.linalg.null_space(row[None, :]) if theta.shape[1] > 1 else np.zeros((theta.shape[1], 0))
            theta, twists = theta @ locked, twists @ locked
        products = reciprocal_product(W, twists)
        for k, product in enumerate(products):
            if abs(product) > RECIPROCITY_TOLERANCE:
                culprit = names[int(np.argmax(np.abs(theta[:, k])))]
                raise DescriptionError(
                    mech.spec.source,
                    field,
                    f"wrench {wrench.name!r} is not reciprocal to {culprit} of chain {chain.chain.name!r} (reciprocal product {product:.3g})",
                    wrench=wrench.name,
                    chain=chain.chain.name,
                    value=float(product),
                )


def check_distinct_wrenches(kinematics: MechanismKinematics) -> None:
    """No wrench may be listed twice: two wrenches on one line with one pitch (the same unit
    screw up to sign) are one member; combine them (``spm_vib.vibration.equivalent``).

    Raises:
        DescriptionError: naming both wrenches.
    """
    mech = kinematics.mechanism
    names = [w.name for w in mech.wrenches]
    for a, b in _duplicates(unit_wrenches(kinematics), names):
        raise DescriptionError(
            mech.spec.source,
            f"wrenches[{names.index(b)}]",
            f"wrench {b!r} is the same wrench as {a!r} (same line and pitch): list it once, with the members combined in series or in parallel",
            wrench=b,
        )


def _times(row: np.ndarray, matrix: np.ndarray) -> np.ndarray:
    """``row @ matrix`` pose by pose: (..., k) and (..., k, 6) give (..., 6)."""
    return (row[..., None, :] @ matrix)[..., 0, :]


def _deformation_rows(kinematics: Kinematics, rows: Rows) -> tuple[np.ndarray, np.ndarray]:
    """The deformation Jacobian (..., m, 6) at the pose(s) of ``kinematics`` and, per wrench,
    where it has no direction (..., m).

    Every row is ``u J_p`` (docs/method.md section 5): ``"reciprocal"`` rows have
    ``u = [m_o, f]`` (``W o V_p``). ``"paper"`` rows have ``u = e_j J_i^+`` for an actuation
    wrench (the locked joint's rate, Eq. 58/64) and, for a constraint wrench,
    ``u = [m_o, f] (I - L)`` with ``L`` the map of the link it acts on (Eq. 69/74): the rate
    along the force of the point of its line, or about the torque's axis, of the platform
    relative to that link, ``W o (V_p - V_link)``, for ``W = [f; r x f]`` through the point.
    """
    check_choice("rows", rows, ROW_KINDS)
    W, zero = _unit_wrenches(kinematics)
    u = wrench_row(W)
    if rows == "paper":
        for k, wrench in enumerate(kinematics.mechanism.wrenches):
            chain = kinematics.chains[wrench.chain]
            if wrench.spec.kind == "actuation":
                u[..., k, :] = chain.inverse[..., wrench.joint_position, :]
            else:
                u[..., k, :] -= _times(u[..., k, :], chain.link_maps[..., wrench.link_position, :, :])
    return u @ kinematics.J_p, zero


def deformation_jacobian(kinematics: MechanismKinematics, rows: Rows = "paper") -> np.ndarray:
    """The deformation Jacobian ``J`` (m x 6): wrench deformation rates per ``q_dot`` (Eq. 32).

    Row ``n`` gives the rate (m/s or rad/s) of the deformation of wrench ``n`` per platform
    velocity ``q_dot = [w; v_c]``.

    Args:
        rows: ``"paper"`` or ``"reciprocal"`` (see the module docstring).

    Raises:
        DescriptionError: a wrench's direction vector has zero length here.
    """
    J, zero = _deformation_rows(kinematics, rows)
    if zero.any():
        raise _no_direction(kinematics.mechanism, kinematics.mechanism.wrenches[int(np.argmax(zero))], kinematics.label)
    return J


def deformation_jacobians(stack: KinematicsStack, rows: Rows = "paper") -> tuple[np.ndarray, tuple[SpmVibError | None, ...]]:
    """:func:`deformation_jacobian` at every pose of ``stack`` (Eq. 32).

    Returns:
        ``(J, failures)``: J (N x m x 6; m/s or rad/s per ``q_dot``), and per pose the stack's
        failure, else the :class:`~spm_vib.base.errors.DescriptionError` the one-pose path raises
        for the first wrench without direction there, else ``None``. Failed poses' rows are
        finite placeholders.
    """
    J, zero = _deformation_rows(stack, rows)
    failures = list(stack.failures)
    for n in np.flatnonzero(zero.any(axis=1)):  # poses with a wrench without direction only
        if failures[n] is None:
            failures[n] = _no_direction(stack.mechanism, stack.mechanism.wrenches[int(np.argmax(zero[n]))], stack.label(int(n)))
    return J, tuple(failures)


def _rank(matrix: np.ndarray) -> int:
    s = np.linalg.svd(matrix, compute_uv=False)
    return int(np.sum(s > RANK_RATIO * s[0])) if s.size and s[0] > 0 else 0


def full_rank(J: np.ndarray) -> np.ndarray:
    """Per pose (N, bool): ``J`` (N x m x 6) has rank 6, ``s_min >= RANK_RATIO s_max``.

    Certified for every pose at once by the bound of :func:`~spm_vib.numerics.stacked_linalg.certified` on the
    triangular factor ``R`` of ``J = Q R`` (the same singular values; ``R = J`` for a square
    ``J``); the SVD decides only the poses it does not certify.
    """
    n_poses, m, _ = J.shape
    if m < 6:
        return np.zeros(n_poses, dtype=bool)
    R = J if m == 6 else cast(np.ndarray, np.linalg.qr(J, mode="r"))  # numpy's stubs say QRResult for every mode; "r" returns R alone
    result = certified(R, *inverses(R))
    pending = np.flatnonzero(~result)
    if pending.size:
        result[pending] = full_rank_by_svd(np.linalg.svd(J[pending], compute_uv=False))
    return result


def _duplicates(wrenches: np.ndarray, names: list[str]) -> list[tuple[str, str]]:
    unit = wrenches / np.linalg.norm(wrenches, axis=0)
    cosines = np.abs(unit.T @ unit)
    return [(names[a], names[b]) for a in range(len(names)) for b in range(a + 1, len(names)) if cosines[a, b] > 1.0 - 1e-9]


def missing_stiffness(kinematics: MechanismKinematics, J: np.ndarray) -> str | None:
    """Why the wrenches leave a platform motion without stiffness, or ``None`` if ``J`` has rank 6.

    The message names the motion (``q`` and its dominant direction, rotations counted at the
    characteristic length) and the cause: a wrench listed twice, fewer than six wrenches, a
    wrench set deficient at the home pose too (a description error: a wrench is missing), or a
    set of full rank at home (the pose is singular).
    """
    from ..base.conventions import DIRECTION_NAMES

    if full_rank(J[None])[0]:
        return None
    mech = kinematics.mechanism
    motion = np.linalg.svd(J)[2][-1]
    scores = np.abs(motion) * np.array([mech.characteristic_length] * 3 + [1.0] * 3)
    head = (
        f"{kinematics.label}: the {J.shape[0]} wrenches leave the platform motion q = [{', '.join(f'{v:.3g}' for v in motion)}] "
        f"(mostly {DIRECTION_NAMES[int(np.argmax(scores))]}) without stiffness"
    )
    names = [w.name for w in mech.wrenches]
    duplicates = _duplicates(unit_wrenches(kinematics), names)
    if duplicates:
        pairs = "; ".join(f"{a!r} and {b!r}" for a, b in duplicates)
        return f"{head}: these wrenches are the same wrench (listed twice?): {pairs}"
    if J.shape[0] < 6:
        return f"{head}: only {J.shape[0]} wrenches, the overall model needs a wrench system of rank 6"
    home = home_configuration(mech)
    at_home = kinematics if kinematics.configuration is home else mechanism_kinematics(mech, home, kinematics.metric)
    rank_home = _rank(unit_wrenches(at_home))
    if rank_home < 6:
        return (
            f"{head}: the wrench set has rank {rank_home} < 6 at the home pose too (a wrench missing from {mech.spec.source}, "
            "or a design that is singular at every pose)"
        )
    return f"{head}: the wrench set has full rank at home, so this pose is singular"


def stiffness_failures(stack: KinematicsStack, J: np.ndarray, failures: Sequence[SpmVibError | None] | None = None) -> tuple[SpmVibError | None, ...]:
    """:func:`missing_stiffness` at every pose of ``stack`` where ``J`` (N x m x 6) is not of
    rank 6 (:func:`full_rank`: certified for all poses at once, the SVD for the others).

    Args:
        failures: per pose, a failure found before (default the stack's), kept as it is.

    Returns:
        per pose the earlier failure, else :class:`~spm_vib.base.errors.UnstableModelError` with the
        message of :func:`missing_stiffness` where ``J`` lacks rank 6, else ``None``.
    """
    result = list(stack.failures if failures is None else failures)
    for n in np.flatnonzero(~full_rank(J)):  # the rank-deficient poses only: their messages
        if result[n] is None:
            message = missing_stiffness(stack.at(int(n)), J[n])
            assert message is not None, "full_rank found J[n] short of rank 6, so missing_stiffness says why"
            result[n] = UnstableModelError(message)
    return tuple(result)
