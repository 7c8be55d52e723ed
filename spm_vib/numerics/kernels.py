"""Compiled loops over a stack of configurations: the tree's forward kinematics, the
assembly's closure equations and Newton iteration, the bodies' mass centres and inertias in the
world, the chains' inverses, link maps and body twist maps, the mass matrix and gravity force
sums, and small stacked inverses (numba, ``cache=True``).

The Pinocchio model's fixed data (joint parents, placements, axes; frame placements) comes in
as arrays (:class:`~spm_vib.mechanism.tree_kinematics.TreeKinematics` reads it once per robot); each
function here loops over the configurations, and per configuration over the joints, with
3-vectors and 3x3 matrices written out. Conventions as in :mod:`spm_vib.mechanism.tree_kinematics`:
world-from-joint placements, screws ``[w; v_o]``, quaternions ``[x, y, z, w]``.

The loops index their arrays without bounds checks: call them through the wrappers that check
the shapes (:class:`~spm_vib.mechanism.tree_kinematics.TreeKinematics`, :class:`~spm_vib.mechanism.assembly.ClosureSystem`,
:mod:`spm_vib.mechanism.kinematics`, :mod:`spm_vib.mechanism.dynamics`, :mod:`spm_vib.numerics.stacked_linalg`).

The closure formulas (:func:`closure_error`, :func:`add_closure_rows`) are the one statement
of the equations of docs/method.md section 1: the assembly's kernel, the compliant model's
closure rows (:func:`closure_jacobians`) and :func:`~spm_vib.mechanism.assembly.closure_equations` (one
Pinocchio configuration, the Pinocchio reference of the compliant model) all call them.
"""

from __future__ import annotations

from typing import TypeAlias

import numpy as np
from numba import njit
from numpy.typing import NDArray

__all__ = [
    "CLOSURE_KINDS",
    "FREE_FLYER",
    "PRISMATIC",
    "REVOLUTE",
    "add_closure_rows",
    "add_closure_rows_of_frame",
    "bodies_in_world",
    "body_gravity_forces",
    "body_mass_matrices",
    "body_twist_maps",
    "closure_error",
    "closure_jacobians",
    "closure_rotation_axes",
    "closure_system",
    "frames",
    "integrate",
    "inverses",
    "joint_screws",
    "link_maps",
    "log3",
    "newton",
    "placements",
    "point_velocity_maps",
    "qr_with_inverse",
    "quaternions",
    "rpy",
    "triad_inverse",
    "unit_wrenches",
]

#: Joint kinds of the tables (index 0, the universe, has none).
FREE_FLYER, REVOLUTE, PRISMATIC = 1, 2, 3
#: Closure kinds, by the spec's names.
CLOSURE_KINDS = {"point": 0, "weld": 1, "revolute": 2}
#: How a wrench's direction is given (:func:`unit_wrenches`): a joint's axis, the normal of two
#: joints' axes, the normal of three frames' plane, a vector fixed in a frame, two frames' origins.
AXIS_OF_JOINT, NORMAL_OF_JOINTS, NORMAL_OF_PLANE, VECTOR_IN_FRAME, FROM_FRAME_TO_FRAME = 0, 1, 2, 3, 4

# Types of the arguments (numba compiles from the values; these are for readers and mypy).
Floats: TypeAlias = NDArray[np.float64]
Ints: TypeAlias = NDArray[np.int64]
Bools: TypeAlias = NDArray[np.bool_]
Three: TypeAlias = tuple[float, float, float]
Six: TypeAlias = tuple[float, float, float, float, float, float]
#: A rotation's nine entries row by row; with a translation's three.
Rotation9: TypeAlias = tuple[float, float, float, float, float, float, float, float, float]
Motion12: TypeAlias = tuple[float, float, float, float, float, float, float, float, float, float, float, float]
#: (parents, kinds, R_place, t_place, axes, idx_q, idx_v) of :class:`~spm_vib.mechanism.tree_kinematics.TreeKinematics`.
Tree: TypeAlias = tuple[Ints, Ints, Floats, Floats, Floats, Ints, Ints]
#: (joint, R_frame, t_frame) of the frames the closure equations read.
FrameTables: TypeAlias = tuple[Ints, Floats, Floats]
#: (kind, chain, first row, columns of a, count, columns of b, count) per closure.
Closures: TypeAlias = tuple[Ints, Ints, Ints, Ints, Ints, Ints, Ints]
#: (code, first row, columns moving the platform frame) of the coordinates that fix the pose.
Coordinates: TypeAlias = tuple[Ints, int, Ints]
#: (rows, row counts, columns, column counts) of the independent blocks.
Blocks: TypeAlias = tuple[Ints, Ints, Ints, Ints]
#: (LU factors, pivots, regular) of every block.
Factored: TypeAlias = tuple[Floats, Ints, Bools]
#: (matrix, one-column right-hand side) workspaces of the largest block.
BlockWork: TypeAlias = tuple[Floats, Floats]
#: (q index of each unknown's column, the free-flyer's q index, its columns among the unknowns).
Integration: TypeAlias = tuple[Ints, np.int64, Ints]
#: (iterations, Newton tolerance, residual tolerance, rank ratio).
Settings: TypeAlias = tuple[int, float, float, float]
#: Joint and frame placements, screws and a closure's error (:func:`_work`).
Work: TypeAlias = tuple[Floats, Floats, Floats, Floats, Floats, Floats]


@njit(cache=True, inline="always")
def _unit_quaternion(quaternion: Floats) -> tuple[float, float, float, float]:  # pragma: no cover - compiled
    """``quaternion`` ``[x, y, z, w]`` normalised, as four floats."""
    x, y, z, w = quaternion[0], quaternion[1], quaternion[2], quaternion[3]
    norm = np.sqrt(x * x + y * y + z * z + w * w)
    return x / norm, y / norm, z / norm, w / norm


@njit(cache=True, inline="always")
def _quaternion_matrix(x: float, y: float, z: float, w: float) -> Rotation9:  # pragma: no cover - compiled
    """The rotation of the unit quaternion ``[x, y, z, w]``, as its nine entries row by row."""
    return (
        1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
        2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
        2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y),
    )  # fmt: skip


@njit(cache=True, inline="always")
def _joint_motion(kind: int, axis: Floats, q: Floats, i: int) -> Motion12:  # pragma: no cover - compiled
    """A joint's motion at its coordinates ``q[i:]``: its rotation's nine entries row by row,
    then its translation's three (a free-flyer's ``[x y z, quaternion]``, a revolute's rotation
    by ``q[i]`` about ``axis``, a prismatic's translation by ``q[i]`` along it)."""
    if kind == FREE_FLYER:
        x, y, z, w = _unit_quaternion(q[i + 3 : i + 7])
        return _quaternion_matrix(x, y, z, w) + (q[i], q[i + 1], q[i + 2])
    if kind == REVOLUTE:
        ax, ay, az = axis[0], axis[1], axis[2]
        c, s = np.cos(q[i]), np.sin(q[i])
        v = 1.0 - c
        return (
            c + ax * ax * v, ax * ay * v - az * s, ax * az * v + ay * s,
            ay * ax * v + az * s, c + ay * ay * v, ay * az * v - ax * s,
            az * ax * v - ay * s, az * ay * v + ax * s, c + az * az * v,
            0.0, 0.0, 0.0,
        )  # fmt: skip
    return (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, axis[0] * q[i], axis[1] * q[i], axis[2] * q[i])


@njit(cache=True)
def _pose_placements(
    q: Floats, parents: Ints, kinds: Ints, R_place: Floats, t_place: Floats, axes: Floats, idx_q: Ints, R: Floats, t: Floats
) -> None:  # pragma: no cover - compiled
    """World placement of every joint of one configuration ``q`` into ``R`` (nj, 3, 3), ``t`` (nj, 3):
    the parent's placement, times the joint's placement in it, times the joint's motion."""
    for a in range(3):
        t[0, a] = 0.0
        for b in range(3):
            R[0, a, b] = 1.0 if a == b else 0.0
    for j in range(1, parents.shape[0]):
        m00, m01, m02, m10, m11, m12, m20, m21, m22, mx, my, mz = _joint_motion(kinds[j], axes[j], q, idx_q[j])
        p = parents[j]
        for a in range(3):  # row a of (R_p R_place) and of world = parent * placement * motion
            g0 = R[p, a, 0] * R_place[j, 0, 0] + R[p, a, 1] * R_place[j, 1, 0] + R[p, a, 2] * R_place[j, 2, 0]
            g1 = R[p, a, 0] * R_place[j, 0, 1] + R[p, a, 1] * R_place[j, 1, 1] + R[p, a, 2] * R_place[j, 2, 1]
            g2 = R[p, a, 0] * R_place[j, 0, 2] + R[p, a, 1] * R_place[j, 1, 2] + R[p, a, 2] * R_place[j, 2, 2]
            t[j, a] = R[p, a, 0] * t_place[j, 0] + R[p, a, 1] * t_place[j, 1] + R[p, a, 2] * t_place[j, 2] + t[p, a] + g0 * mx + g1 * my + g2 * mz
            R[j, a, 0] = g0 * m00 + g1 * m10 + g2 * m20
            R[j, a, 1] = g0 * m01 + g1 * m11 + g2 * m21
            R[j, a, 2] = g0 * m02 + g1 * m12 + g2 * m22


@njit(cache=True)
def placements(
    q: Floats, parents: Ints, kinds: Ints, R_place: Floats, t_place: Floats, axes: Floats, idx_q: Ints, R: Floats, t: Floats
) -> None:  # pragma: no cover - compiled
    """World placement of every joint of each configuration of ``q`` (N, nq) into ``R``
    (N, nj, 3, 3) and ``t`` (N, nj, 3): Pinocchio's ``data.oMi``."""
    for k in range(q.shape[0]):
        _pose_placements(q[k], parents, kinds, R_place, t_place, axes, idx_q, R[k], t[k])


@njit(cache=True)
def _pose_screws(R: Floats, t: Floats, kinds: Ints, axes: Floats, idx_v: Ints, S: Floats) -> None:  # pragma: no cover - compiled
    """Every velocity column's world unit screw ``[w; v_o]`` of one configuration into ``S`` (6, nv)."""
    for j in range(1, kinds.shape[0]):
        i = idx_v[j]
        if kinds[j] == FREE_FLYER:  # local [v; w] basis: translations, then rotations about the joint origin
            for k in range(3):
                for a in range(3):
                    S[a, i + k] = 0.0
                    S[3 + a, i + k] = R[j, a, k]
                    S[a, i + 3 + k] = R[j, a, k]
                wx, wy, wz = R[j, 0, k], R[j, 1, k], R[j, 2, k]
                S[3, i + 3 + k] = t[j, 1] * wz - t[j, 2] * wy
                S[4, i + 3 + k] = t[j, 2] * wx - t[j, 0] * wz
                S[5, i + 3 + k] = t[j, 0] * wy - t[j, 1] * wx
            continue
        wx = R[j, 0, 0] * axes[j, 0] + R[j, 0, 1] * axes[j, 1] + R[j, 0, 2] * axes[j, 2]
        wy = R[j, 1, 0] * axes[j, 0] + R[j, 1, 1] * axes[j, 1] + R[j, 1, 2] * axes[j, 2]
        wz = R[j, 2, 0] * axes[j, 0] + R[j, 2, 1] * axes[j, 1] + R[j, 2, 2] * axes[j, 2]
        if kinds[j] == REVOLUTE:
            S[0, i], S[1, i], S[2, i] = wx, wy, wz
            S[3, i] = t[j, 1] * wz - t[j, 2] * wy
            S[4, i] = t[j, 2] * wx - t[j, 0] * wz
            S[5, i] = t[j, 0] * wy - t[j, 1] * wx
        else:
            S[0, i] = S[1, i] = S[2, i] = 0.0
            S[3, i], S[4, i], S[5, i] = wx, wy, wz


@njit(cache=True)
def joint_screws(R: Floats, t: Floats, kinds: Ints, axes: Floats, idx_v: Ints, S: Floats) -> None:  # pragma: no cover - compiled
    """Every velocity column's world unit screw of each configuration into ``S`` (N, 6, nv),
    from the placements ``R`` (N, nj, 3, 3), ``t`` (N, nj, 3): Pinocchio's ``data.J``, ``[w; v]``."""
    for k in range(R.shape[0]):
        _pose_screws(R[k], t[k], kinds, axes, idx_v, S[k])


@njit(cache=True)
def log3(R: Floats, out: Floats) -> None:  # pragma: no cover - compiled
    """``out = log3(R)`` (rad, Pinocchio's ``log3``), ``|out| <= pi``; the axis from the symmetric part near a half turn."""
    sx, sy, sz = R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]
    cos = (R[0, 0] + R[1, 1] + R[2, 2] - 1.0) / 2.0
    theta = np.arctan2(0.5 * np.sqrt(sx * sx + sy * sy + sz * sz), cos)
    if theta < 1e-4:
        factor = 0.5 + theta * theta / 12.0
    else:
        factor = theta / (2.0 * np.sin(theta))
    out[0], out[1], out[2] = factor * sx, factor * sy, factor * sz
    if theta > np.pi - 1e-3:
        c = min(max(cos, -1.0), 1.0)
        axis = np.empty(3)
        for a in range(3):
            axis[a] = np.sqrt(max((R[a, a] - c) / (1.0 - c), 0.0))
        largest = 0
        for a in range(1, 3):
            if axis[a] > axis[largest]:
                largest = a
        for a in range(3):  # a_l a_j (1 - cos) = (R + R^T)_lj / 2 off the diagonal
            if a != largest and R[largest, a] + R[a, largest] < 0.0:
                axis[a] = -axis[a]
        if axis[0] * sx + axis[1] * sy + axis[2] * sz < 0.0:
            for a in range(3):
                axis[a] = -axis[a]
        for a in range(3):
            out[a] = theta * axis[a]


@njit(cache=True, inline="always")
def closure_error(kind: int, R_a: Floats, p_a: Floats, R_b: Floats, p_b: Floats, out: Floats) -> None:  # pragma: no cover - compiled
    """Residual (m, rad) of a closure of ``kind`` (:data:`CLOSURE_KINDS`) between its frame
    ``a`` (on the chain) at ``(R_a, p_a)`` and ``b`` at ``(R_b, p_b)``, into ``out``.

    ``point``: ``p_a - p_b``; ``weld``: and ``log3(R_a R_b^T)``; ``revolute``: ``p_a - p_b`` and
    ``z_a . x_b``, ``z_a . y_b`` (the z axes aligned).
    """
    for a in range(3):
        out[a] = p_a[a] - p_b[a]
    if kind == 1:
        relative = np.empty((3, 3))
        for a in range(3):
            for b in range(3):
                relative[a, b] = R_a[a, 0] * R_b[b, 0] + R_a[a, 1] * R_b[b, 1] + R_a[a, 2] * R_b[b, 2]
        log3(relative, out[3:6])
    elif kind == 2:
        out[3] = R_a[0, 2] * R_b[0, 0] + R_a[1, 2] * R_b[1, 0] + R_a[2, 2] * R_b[2, 0]
        out[4] = R_a[0, 2] * R_b[0, 1] + R_a[1, 2] * R_b[1, 1] + R_a[2, 2] * R_b[2, 1]


@njit(cache=True, inline="always")
def closure_rotation_axes(kind: int, R_a: Floats, R_b: Floats) -> Six:  # pragma: no cover - compiled
    """The axes whose dot products with a column's angular velocity are the rotation rows of a
    revolute closure (``z_a x x_b`` and ``z_a x y_b``, six floats); zeros for other kinds."""
    if kind != 2:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    zx, zy, zz = R_a[0, 2], R_a[1, 2], R_a[2, 2]
    ux, uy, uz, vx, vy, vz = R_b[0, 0], R_b[1, 0], R_b[2, 0], R_b[0, 1], R_b[1, 1], R_b[2, 1]
    return zy * uz - zz * uy, zz * ux - zx * uz, zx * uy - zy * ux, zy * vz - zz * vy, zz * vx - zx * vz, zx * vy - zy * vx


@njit(cache=True, inline="always")
def add_closure_rows(kind: int, axes: Six, w: Three, v: Three, sign: float, out: Floats, column: int) -> None:  # pragma: no cover - compiled
    """Add ``sign`` times one velocity column's rows of :func:`closure_error` to column
    ``column`` of ``out`` (n_equations, columns), for the column's angular velocity ``w`` and
    velocity ``v`` of the frame's origin (3-tuples; ``sign`` +1 for frame ``a``, -1 for ``b``).

    A weld's rotation rows are ``w`` (the rate of ``log3`` at the closed configuration); a
    revolute's are ``(z_a x x_b) . w`` and ``(z_a x y_b) . w`` (``axes``, :func:`closure_rotation_axes`).
    Floats rather than array views cross these inlined calls: numba compiled the views 3-8 times slower.
    """
    out[0, column] += sign * v[0]
    out[1, column] += sign * v[1]
    out[2, column] += sign * v[2]
    if kind == 1:
        out[3, column] += sign * w[0]
        out[4, column] += sign * w[1]
        out[5, column] += sign * w[2]
    elif kind == 2:
        out[3, column] += sign * (axes[0] * w[0] + axes[1] * w[1] + axes[2] * w[2])
        out[4, column] += sign * (axes[3] * w[0] + axes[4] * w[1] + axes[5] * w[2])


@njit(cache=True)
def add_closure_rows_of_frame(kind: int, R_a: Floats, R_b: Floats, J: Floats, sign: float, out: Floats) -> None:  # pragma: no cover - compiled
    """:func:`add_closure_rows` for every column of a frame Jacobian ``J`` (6, nv) in Pinocchio's
    ``LOCAL_WORLD_ALIGNED`` order ``[v; w]``, into ``out`` (n_equations, nv)."""
    axes = closure_rotation_axes(kind, R_a, R_b)
    for column in range(J.shape[1]):
        v = (J[0, column], J[1, column], J[2, column])
        w = (J[3, column], J[4, column], J[5, column])
        add_closure_rows(kind, axes, w, v, sign, out, column)


@njit(cache=True, inline="always")
def _frame(R: Floats, t: Floats, joint: int, R_frame: Floats, t_frame: Floats, R_out: Floats, p_out: Floats) -> None:  # pragma: no cover - compiled
    for a in range(3):
        p_out[a] = t[joint, a]
        for b in range(3):
            p_out[a] += R[joint, a, b] * t_frame[b]
            R_out[a, b] = R[joint, a, 0] * R_frame[0, b] + R[joint, a, 1] * R_frame[1, b] + R[joint, a, 2] * R_frame[2, b]


@njit(cache=True, inline="always")
def _rpy(R: Floats) -> Three:  # pragma: no cover - compiled
    """Roll, pitch, yaw (rad) of ``R = Rz(yaw) Ry(pitch) Rx(roll)``, pitch in ``[-pi/2, pi/2]``
    (roll and yaw are not unique at ``|pitch| = pi/2``)."""
    pitch = np.arctan2(-R[2, 0], np.sqrt(R[0, 0] * R[0, 0] + R[1, 0] * R[1, 0]))
    return np.arctan2(R[2, 1], R[2, 2]), pitch, np.arctan2(R[1, 0], R[0, 0])


@njit(cache=True)
def quaternions(R: Floats, out: Floats) -> None:  # pragma: no cover - compiled
    """Unit quaternions ``[x, y, z, w]``, ``w >= 0``, of every rotation of ``R`` (N, 3, 3) into
    ``out`` (N, 4): each from the largest of ``1 + trace`` and ``1 + 2 R_kk - trace`` (``4 w^2``
    and ``4 x_k^2``, the well-conditioned branch of the four)."""
    q = np.empty(4)
    for n in range(R.shape[0]):
        M = R[n]
        trace = M[0, 0] + M[1, 1] + M[2, 2]
        branch, largest = 3, 1.0 + trace
        for k in range(3):
            if 1.0 + 2.0 * M[k, k] - trace > largest:
                branch, largest = k, 1.0 + 2.0 * M[k, k] - trace
        root = np.sqrt(max(largest, 0.0))  # 2 |component|
        s = 0.5 / root
        if branch == 0:
            q[0], q[1], q[2], q[3] = 0.5 * root, (M[0, 1] + M[1, 0]) * s, (M[0, 2] + M[2, 0]) * s, (M[2, 1] - M[1, 2]) * s
        elif branch == 1:
            q[0], q[1], q[2], q[3] = (M[0, 1] + M[1, 0]) * s, 0.5 * root, (M[1, 2] + M[2, 1]) * s, (M[0, 2] - M[2, 0]) * s
        elif branch == 2:
            q[0], q[1], q[2], q[3] = (M[0, 2] + M[2, 0]) * s, (M[1, 2] + M[2, 1]) * s, 0.5 * root, (M[1, 0] - M[0, 1]) * s
        else:
            q[0], q[1], q[2], q[3] = (M[2, 1] - M[1, 2]) * s, (M[0, 2] - M[2, 0]) * s, (M[1, 0] - M[0, 1]) * s, 0.5 * root
        scale = np.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
        if q[3] < 0.0:
            scale = -scale
        for a in range(4):
            out[n, a] = q[a] / scale


@njit(cache=True)
def rpy(R: Floats, out: Floats) -> None:  # pragma: no cover - compiled
    """Roll, pitch, yaw (rad) of every rotation of ``R`` (N, 3, 3) into ``out`` (N, 3) (:func:`_rpy`)."""
    for n in range(R.shape[0]):
        out[n, 0], out[n, 1], out[n, 2] = _rpy(R[n])


@njit(cache=True)
def frames(R: Floats, t: Floats, frame_joint: Ints, R_frame: Floats, t_frame: Floats, R_out: Floats, p_out: Floats) -> None:  # pragma: no cover - compiled
    """World placement of frames (each on joint ``frame_joint[f]`` at ``(R_frame[f], t_frame[f])``)
    for every configuration's joint placements ``R`` (N, nj, 3, 3), ``t`` (N, nj, 3), into
    ``R_out`` (N, k, 3, 3) and ``p_out`` (N, k, 3): Pinocchio's ``data.oMf``."""
    for n in range(R.shape[0]):
        for f in range(frame_joint.shape[0]):
            _frame(R[n], t[n], frame_joint[f], R_frame[f], t_frame[f], R_out[n, f], p_out[n, f])


@njit(cache=True, inline="always")
def _point_velocity(S: Floats, column: int, p: Three) -> tuple[Three, Three]:  # pragma: no cover - compiled
    """The angular velocity and the velocity of point ``p`` (3-tuples) of screw column ``column`` of ``S``."""
    wx, wy, wz = S[0, column], S[1, column], S[2, column]
    return (wx, wy, wz), (S[3, column] + wy * p[2] - wz * p[1], S[4, column] + wz * p[0] - wx * p[2], S[5, column] + wx * p[1] - wy * p[0])


@njit(cache=True, inline="always")
def _add_frame_columns(
    kind: int, axes: Six, p: Three, columns: Ints, count: int, sign: float, S: Floats, screw_of: Ints, out: Floats
) -> None:  # pragma: no cover - compiled
    """:func:`add_closure_rows` of the columns ``columns[:count]`` that move one frame of a closure
    (at ``p``, a 3-tuple; ``sign`` +1 for frame ``a``, -1 for ``b``) by the screws ``S[:, screw_of[column]]``."""
    for m in range(count):
        column = columns[m]
        w, v = _point_velocity(S, screw_of[column], p)
        add_closure_rows(kind, axes, w, v, sign, out, column)


@njit(cache=True, inline="always")
def _add_closure_jacobian(
    kind: int, R_a: Floats, R_b: Floats, p_a: Floats, p_b: Floats, cols_a: Ints, n_a: int, cols_b: Ints, n_b: int, S: Floats, screw_of: Ints, out: Floats
) -> None:  # pragma: no cover - compiled
    """Add one closure's rows of :func:`add_closure_rows` into ``out`` (its rows, c): column
    ``cols_a[m]`` (``m < n_a``) moves its frame ``a`` at ``p_a`` by the screw
    ``S[:, screw_of[cols_a[m]]]``, column ``cols_b[m]`` (``m < n_b``) its frame ``b`` at ``p_b``."""
    axes = closure_rotation_axes(kind, R_a, R_b)
    _add_frame_columns(kind, axes, (p_a[0], p_a[1], p_a[2]), cols_a, n_a, 1.0, S, screw_of, out)
    _add_frame_columns(kind, axes, (p_b[0], p_b[1], p_b[2]), cols_b, n_b, -1.0, S, screw_of, out)


@njit(cache=True)
def closure_jacobians(
    kinds: Ints,
    sizes: Ints,
    first: Ints,
    frame_a: Ints,
    frame_b: Ints,
    columns_a: Ints,
    count_a: Ints,
    columns_b: Ints,
    count_b: Ints,
    R: Floats,
    p: Floats,
    S: Floats,
    out: Floats,
) -> None:  # pragma: no cover - compiled
    """The closure rows of :func:`add_closure_rows` of every pose, added into ``out`` (N, r, c)
    (zero on entry): closure ``k`` of kind ``kinds[k]`` has ``sizes[k]`` rows from row ``first[k]``,
    between frames ``frame_a[k]`` and ``frame_b[k]`` (world placements ``R`` (N, f, 3, 3), ``p``
    (N, f, 3)); the columns ``columns_a[k, :count_a[k]]`` of the screws ``S`` (N, 6, c) move its
    frame ``a``, ``columns_b[k, :count_b[k]]`` its frame ``b``."""
    every_column = np.arange(S.shape[2])  # out's columns are the screws' own
    for n in range(S.shape[0]):
        for k in range(kinds.shape[0]):
            a, b = frame_a[k], frame_b[k]
            _add_closure_jacobian(
                kinds[k], R[n, a], R[n, b], p[n, a], p[n, b], columns_a[k], count_a[k], columns_b[k], count_b[k], S[n], every_column,
                out[n, first[k] : first[k] + sizes[k]],
            )  # fmt: skip


@njit(cache=True)
def _evaluate_pose(  # pragma: no cover - compiled
    q: Floats,
    targets: Floats,
    tree: Tree,
    frames: FrameTables,
    columns: Ints,
    closures: Closures,
    coordinates: Coordinates,
    with_jacobian: bool,
    work: Work,
    residual: Floats,
    jacobian: Floats,
    chain_errors: Floats,
    platform_R: Floats,
    platform_p: Floats,
) -> None:
    """The assembly equations of one configuration (see :func:`closure_system`): residual (r,),
    jacobian (r, c) (written when ``with_jacobian``), chain_errors (chains,), the platform frame."""
    parents, kinds, R_place, t_place, axes, idx_q, idx_v = tree
    frame_joint, R_frame, t_frame = frames
    kind, chain, first, cols_a, n_a, cols_b, n_b = closures
    codes, coordinate_row, platform_cols = coordinates
    R, t, RF, pF, S, error = work
    _pose_placements(q, parents, kinds, R_place, t_place, axes, idx_q, R, t)
    for f in range(frame_joint.shape[0]):
        _frame(R, t, frame_joint[f], R_frame[f], t_frame[f], RF[f], pF[f])
    if with_jacobian:
        _pose_screws(R, t, kinds, axes, idx_v, S)
        jacobian[:, :] = 0.0
    chain_errors[:] = 0.0
    for k in range(kind.shape[0]):
        a, b = 2 + 2 * k, 3 + 2 * k
        closure_error(kind[k], RF[a], pF[a], RF[b], pF[b], error)
        size = 3 if kind[k] == 0 else (6 if kind[k] == 1 else 5)
        for e in range(size):
            residual[first[k] + e] = error[e]
            if abs(error[e]) > chain_errors[chain[k]]:
                chain_errors[chain[k]] = abs(error[e])
        if not with_jacobian:
            continue
        _add_closure_jacobian(kind[k], RF[a], RF[b], pF[a], pF[b], cols_a[k], n_a[k], cols_b[k], n_b[k], S, columns, jacobian[first[k] : first[k] + size])
    if codes.shape[0]:
        _coordinates(targets, codes, coordinate_row, platform_cols, columns, S, RF, pF, with_jacobian, residual, jacobian)
    platform_p[:] = pF[0]
    platform_R[:, :] = RF[0]


@njit(cache=True)
def _work(nj: int, nf: int, nv: int) -> Work:  # pragma: no cover - compiled
    """Workspaces of :func:`_evaluate_pose`: joint and frame placements, screws and a closure's error (6)."""
    return np.empty((nj, 3, 3)), np.empty((nj, 3)), np.empty((nf, 3, 3)), np.empty((nf, 3)), np.zeros((6, nv)), np.empty(6)


@njit(cache=True)
def closure_system(  # pragma: no cover - compiled
    q: Floats,
    nv: int,
    targets: Floats,
    tree: Tree,
    frames: FrameTables,
    columns: Ints,
    closures: Closures,
    coordinates: Coordinates,
    with_jacobian: bool,
    residual: Floats,
    jacobian: Floats,
    chain_errors: Floats,
    platform_R: Floats,
    platform_p: Floats,
) -> None:
    """The assembly equations of every configuration of ``q`` (N, nq) (see
    :class:`~spm_vib.mechanism.assembly.ClosureSystem`, which builds the tables and documents them).

    Args:
        nv: the tree's velocity size.
        targets: (N, k) coordinate targets.
        tree: (parents, kinds, R_place, t_place, axes, idx_q, idx_v).
        frames: (joint, R_frame, t_frame) of the frames the equations read: the platform's, the
            tool's, then frames a and b of every closure.
        columns: the unknowns' velocity columns (c,).
        closures: (kind, chain, first row, columns of a (padded), count, columns of b, count).
        coordinates: (code, first row, columns moving the platform frame): code 0-2 platform
            x y z, 3-5 roll pitch yaw, 6-8 tool x y z.
    Writes residual (N, r), jacobian (N, r, c) (a (1, 1, 1) placeholder without the Jacobian),
    chain_errors (N, chains), platform_R (N, 3, 3), platform_p (N, 3).
    """
    work = _work(tree[0].shape[0], frames[0].shape[0], nv)
    for n in range(q.shape[0]):
        _evaluate_pose(
            q[n],
            targets[n],
            tree,
            frames,
            columns,
            closures,
            coordinates,
            with_jacobian,
            work,
            residual[n],
            jacobian[n if with_jacobian else 0],
            chain_errors[n],
            platform_R[n],
            platform_p[n],
        )


@njit(cache=True)
def _coordinates(
    targets: Floats,
    codes: Ints,
    coordinate_row: int,
    platform_cols: Ints,
    columns: Ints,
    S: Floats,
    RF: Floats,
    pF: Floats,
    with_jacobian: bool,
    residual: Floats,
    jacobian: Floats,
) -> None:  # pragma: no cover - compiled
    """The coordinates that fix the pose: values ``coordinate - target`` (angles wrapped) and rows."""
    R = RF[0]
    rpy = _rpy(R)
    cp, sp, cy, sy = np.cos(rpy[1]), np.sin(rpy[1]), np.cos(rpy[2]), np.sin(rpy[2])
    for k in range(codes.shape[0]):
        code = codes[k]
        row = coordinate_row + k
        if code < 3:
            residual[row] = pF[0, code] - targets[k]
        elif code < 6:
            angle = rpy[code - 3] - targets[k]
            residual[row] = (angle + np.pi) % (2.0 * np.pi) - np.pi
        else:
            residual[row] = pF[1, code - 6] - targets[k]
        if not with_jacobian:
            continue
        for m in range(platform_cols.shape[0]):
            col = platform_cols[m]
            frame = 1 if code >= 6 else 0
            w, v = _point_velocity(S, columns[col], (pF[frame, 0], pF[frame, 1], pF[frame, 2]))
            if code < 3:
                value = v[code]
            elif code >= 6:
                value = v[code - 6]
            elif code == 3:  # rows of computeRpyJacobianInverse(rpy, WORLD)
                value = (cy * w[0] + sy * w[1]) / cp
            elif code == 4:
                value = -sy * w[0] + cy * w[1]
            else:
                value = (cy * w[0] + sy * w[1]) * sp / cp + w[2]
            jacobian[row, col] = value


@njit(cache=True, inline="always")
def _equal(a: Floats, b: Floats) -> bool:  # pragma: no cover - compiled
    """``a == b`` entry by entry (False where either holds a NaN)."""
    for k in range(a.shape[0]):
        if a[k] != b[k]:
            return False
    return True


@njit(cache=True, inline="always")
def _norm(x: Floats) -> float:  # pragma: no cover - compiled
    """``|x|_2`` of a vector."""
    total = 0.0
    for value in x:
        total += value * value
    return np.sqrt(total)


@njit(cache=True, inline="always")
def _distance(A: Floats, B: Floats) -> float:  # pragma: no cover - compiled
    """``|A - B|_F`` of two matrices of one shape."""
    total = 0.0
    for i in range(A.shape[0]):
        for j in range(A.shape[1]):
            total += (A[i, j] - B[i, j]) ** 2
    return np.sqrt(total)


@njit(cache=True, inline="always")
def _max_abs(x: Floats) -> float:  # pragma: no cover - compiled
    """``max |x|``, infinite where ``x`` holds a NaN (so that NaN never passes a tolerance)."""
    largest = 0.0
    for value in x:
        if not abs(value) <= largest:  # also true for NaN
            largest = abs(value) if value == value else np.inf
    return largest


@njit(cache=True, inline="always")
def _lu_factor(A: Floats, pivots: Ints) -> bool:  # pragma: no cover - compiled
    """``A = P L U`` in place (Gaussian elimination with partial pivoting, row swaps in
    ``pivots``); False where a pivot is exactly zero (``A`` singular), as LAPACK's ``getrf``."""
    n = A.shape[0]
    for k in range(n):
        pivot = k
        for i in range(k + 1, n):
            if abs(A[i, k]) > abs(A[pivot, k]):
                pivot = i
        pivots[k] = pivot
        if A[pivot, k] == 0.0:
            return False
        if pivot != k:
            for j in range(n):
                A[k, j], A[pivot, j] = A[pivot, j], A[k, j]
        for i in range(k + 1, n):
            A[i, k] /= A[k, k]
            factor = A[i, k]
            if factor != 0.0:
                for j in range(k + 1, n):
                    A[i, j] -= factor * A[k, j]
    return True


@njit(cache=True, inline="always")
def _lu_solve(LU: Floats, pivots: Ints, X: Floats) -> None:  # pragma: no cover - compiled
    """``X <- A^-1 X`` in place (``X`` n x k) from :func:`_lu_factor`'s factors: the rows
    swapped as the pivots were, then solved by ``L`` and by ``U`` row by row."""
    n, k = X.shape
    for i in range(n):
        p = pivots[i]
        if p != i:
            for j in range(k):
                X[i, j], X[p, j] = X[p, j], X[i, j]
    for i in range(n):  # L Y = P^T X
        for m in range(i):
            factor = LU[i, m]
            for j in range(k):
                X[i, j] -= factor * X[m, j]
    for i in range(n - 1, -1, -1):  # U X = Y
        for m in range(i + 1, n):
            factor = LU[i, m]
            for j in range(k):
                X[i, j] -= factor * X[m, j]
        for j in range(k):
            X[i, j] /= LU[i, i]


@njit(cache=True)
def inverses(A: Floats, out: Floats, invertible: Bools) -> None:  # pragma: no cover - compiled
    """``out[k] = A[k]^-1`` for each square matrix of ``A`` (N, n, n): :func:`_lu_factor`, then
    :func:`_lu_solve` of the identity; ``invertible[k]`` False (and ``out[k]`` zero) where a
    pivot is exactly zero, as LAPACK's ``getrf`` reports a singular matrix."""
    n = A.shape[1]
    LU, pivots = np.empty((n, n)), np.empty(n, dtype=np.int64)
    for k in range(A.shape[0]):
        LU[:, :] = A[k]
        X = out[k]
        invertible[k] = _lu_factor(LU, pivots)
        X[:, :] = 0.0
        if not invertible[k]:
            continue
        for i in range(n):
            X[i, i] = 1.0
        _lu_solve(LU, pivots, X)


@njit(cache=True, inline="always")
def _block(J: Floats, rows: Ints, n_rows: Ints, cols: Ints, n_cols: Ints, b: int, A: Floats) -> Floats:  # pragma: no cover - compiled
    """Block ``b`` of ``J`` into the leading part of ``A``; returns that view."""
    A = A[: n_rows[b], : n_cols[b]]
    for i in range(n_rows[b]):
        for j in range(n_cols[b]):
            A[i, j] = J[rows[b, i], cols[b, j]]
    return A


@njit(cache=True)
def _factor_blocks(J: Floats, blocks: Blocks, factored: Factored) -> None:  # pragma: no cover - compiled
    """The LU factors (:func:`_lu_factor`) of every block of ``J``: ``factored`` = (factors (B,
    r_max, c_max), pivots (B, r_max), regular (B,)), ``regular[b]`` False where block ``b`` is
    not square or a pivot is zero (its factors are then not to be used)."""
    rows, n_rows, cols, n_cols = blocks
    factors, pivots, regular = factored
    for b in range(n_rows.shape[0]):
        A = _block(J, rows, n_rows, cols, n_cols, b, factors[b])
        regular[b] = n_rows[b] == n_cols[b] and _lu_factor(A, pivots[b])


@njit(cache=True)
def _solve_blocks(J: Floats, r: Floats, blocks: Blocks, factored: Factored, step: Floats, work: BlockWork) -> None:  # pragma: no cover - compiled
    """The Gauss-Newton step ``-J^+ r`` block by independent block: from the LU factors of
    :func:`_factor_blocks` where a block is square and regular, the least-squares
    (minimum-norm) solution otherwise. ``work``: (matrix, one-column right-hand side)
    workspaces of the largest block."""
    rows, n_rows, cols, n_cols = blocks
    factors, pivots, regular = factored
    work_A, work_r = work
    for b in range(n_rows.shape[0]):
        rhs = work_r[: n_rows[b]]
        for i in range(n_rows[b]):
            rhs[i, 0] = r[rows[b, i]]
        if regular[b]:
            _lu_solve(factors[b, : n_rows[b], : n_cols[b]], pivots[b], rhs)
            for j in range(n_cols[b]):
                step[cols[b, j]] = -rhs[j, 0]
        else:
            A = _block(J, rows, n_rows, cols, n_cols, b, work_A)
            x = np.linalg.lstsq(A.copy(), rhs[:, 0].copy(), rcond=np.finfo(np.float64).eps * max(n_rows[b], n_cols[b]))[0]
            for j in range(n_cols[b]):
                step[cols[b, j]] = -x[j]


@njit(cache=True, inline="always")
def _upper_inverse_column(U: Floats, j: int, column: Floats) -> None:  # pragma: no cover - compiled
    """Column ``j`` of ``U^-1`` (``U`` upper triangular with a non-zero diagonal, read from the
    upper triangle) into ``column[: j + 1]`` by back substitution; its entries below ``j`` are zero."""
    column[j] = 1.0 / U[j, j]
    for i in range(j - 1, -1, -1):
        total = 0.0
        for k in range(i + 1, j + 1):
            total -= U[i, k] * column[k]
        column[i] = total / U[i, i]


@njit(cache=True, inline="always")
def _triangular_inverse_bound(LU: Floats, upper: bool, x: Floats) -> float:  # pragma: no cover - compiled
    """An upper bound on ``|T^-1|_2`` for a factor ``T`` of :func:`_lu_factor` (``upper``:
    ``U``, read from the upper triangle; otherwise the unit lower ``L`` below it), in ``n^2``
    multiply-adds: ``T``'s comparison matrix ``C`` (``|t_ii|`` on the diagonal, ``-|t_ij|`` off
    it) has ``|T^-1| <= C^-1`` entry by entry and ``C^-1 >= 0``, so ``|T^-1|_inf <= max(C^-1 e)``
    and ``|T^-1|_1 <= max(C^-T e)``, and ``|T^-1|_2 <= sqrt(|T^-1|_1 |T^-1|_inf)``. ``x``: a
    workspace of ``n``."""
    n = LU.shape[0]
    product = 1.0
    for transposed in range(2):
        backward = upper != (transposed == 1)  # C x = e runs from the last row up when C is upper
        largest = 0.0
        for step in range(n):
            i = n - 1 - step if backward else step
            first, last = (i + 1, n) if backward else (0, i)
            total = 1.0
            for j in range(first, last):
                total += abs(LU[j, i] if transposed == 1 else LU[i, j]) * x[j]
            x[i] = total / abs(LU[i, i]) if upper else total
            if x[i] > largest or x[i] != x[i]:  # a NaN (from a NaN factor) stays: no bound
                largest = x[i]
        product *= largest
    return np.sqrt(product)


@njit(cache=True)
def _certified(J: Floats, blocks: Blocks, factored: Factored, change: float, ratio: float, x: Floats) -> bool:  # pragma: no cover - compiled
    """True when ``J`` certainly has ``s_min >= ratio s_max``. ``J`` is block diagonal (the
    blocks of :func:`_solve_blocks`), so its singular values are its blocks': ``s_max <=
    max_b |A_b|_F`` and ``s_min >= 1 / max_b |A_b^-1|_2``, with ``|A^-1|_2 <= |U^-1|_2
    |L^-1|_2`` for ``A = P L U`` (:func:`_triangular_inverse_bound`).

    ``factored``: the factors (:func:`_factor_blocks`) of the blocks of ``J``, or of a matrix
    ``J'`` with ``|J - J'|_F <= change``: then ``s_min(J) >= s_min(J') - change`` (Weyl), so
    that the Newton kernel can certify its last iterate from the factors of the one before.
    ``x``: a workspace of the largest block's size. False says nothing."""
    rows, n_rows, cols, n_cols = blocks
    factors, _, regular = factored
    largest, inverse_norm = 0.0, 0.0
    for b in range(n_rows.shape[0]):
        if not regular[b]:
            return False
        norm = 0.0
        for i in range(n_rows[b]):
            for j in range(n_cols[b]):
                norm += J[rows[b, i], cols[b, j]] ** 2
        LU, y = factors[b, : n_rows[b], : n_cols[b]], x[: n_rows[b]]
        block_inverse = _triangular_inverse_bound(LU, True, y) * _triangular_inverse_bound(LU, False, y)
        if not (np.isfinite(norm) and np.isfinite(block_inverse)):  # (max would drop a NaN)
            return False
        largest, inverse_norm = max(largest, norm), max(inverse_norm, block_inverse)
    bound = (1.0 / inverse_norm - change) / np.sqrt(largest)
    return np.isfinite(bound) and bound >= ratio


@njit(cache=True)
def _integrate(q: Floats, step: Floats, scale: float, integration: Integration, out: Floats) -> None:  # pragma: no cover - compiled
    """``out = pin.integrate(q, dv)`` for the unknowns' step ``scale * step``: 1-DOF joints add,
    the free-flyer (if an unknown) moves by ``exp6`` of its local ``[v; w]``."""
    column_q, ff_q, ff_pos = integration
    out[:] = q
    for m in range(column_q.shape[0]):
        if column_q[m] >= 0:
            out[column_q[m]] += scale * step[m]
    if ff_pos[0] < 0:
        return
    vx, vy, vz = scale * step[ff_pos[0]], scale * step[ff_pos[1]], scale * step[ff_pos[2]]
    wx, wy, wz = scale * step[ff_pos[3]], scale * step[ff_pos[4]], scale * step[ff_pos[5]]
    x, y, z, qw = _unit_quaternion(q[ff_q + 3 : ff_q + 7])
    theta = np.sqrt(wx * wx + wy * wy + wz * wz)
    if theta < 1e-6:
        b, c, half_sinc = 0.5 - theta * theta / 24.0, 1.0 / 6.0 - theta * theta / 120.0, 0.5 - theta * theta / 48.0
    else:
        b, c, half_sinc = (1.0 - np.cos(theta)) / theta**2, (theta - np.sin(theta)) / theta**3, np.sin(0.5 * theta) / theta
    # V v = v + b (w x v) + c (w x (w x v)): the origin's move in the joint frame, then in the world
    ux, uy, uz = wy * vz - wz * vy, wz * vx - wx * vz, wx * vy - wy * vx
    lx = vx + b * ux + c * (wy * uz - wz * uy)
    ly = vy + b * uy + c * (wz * ux - wx * uz)
    lz = vz + b * uz + c * (wx * uy - wy * ux)
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = _quaternion_matrix(x, y, z, qw)
    out[ff_q] = q[ff_q] + r00 * lx + r01 * ly + r02 * lz
    out[ff_q + 1] = q[ff_q + 1] + r10 * lx + r11 * ly + r12 * lz
    out[ff_q + 2] = q[ff_q + 2] + r20 * lx + r21 * ly + r22 * lz
    ex, ey, ez, ew = half_sinc * wx, half_sinc * wy, half_sinc * wz, np.cos(0.5 * theta)  # exp(w) as a quaternion
    px = qw * ex + ew * x + (y * ez - z * ey)
    py = qw * ey + ew * y + (z * ex - x * ez)
    pz = qw * ez + ew * z + (x * ey - y * ex)
    pw = qw * ew - (x * ex + y * ey + z * ez)
    norm = np.sqrt(px * px + py * py + pz * pz + pw * pw)
    out[ff_q + 3], out[ff_q + 4], out[ff_q + 5], out[ff_q + 6] = px / norm, py / norm, pz / norm, pw / norm


@njit(cache=True)
def integrate(q: Floats, dv: Floats, integration: Integration, out: Floats) -> None:  # pragma: no cover - compiled
    """``out[k] = pin.integrate(q[k], dv[k])`` for every row: ``integration`` as in :func:`newton`
    with every velocity column an unknown."""
    for k in range(q.shape[0]):
        _integrate(q[k], dv[k], 1.0, integration, out[k])


@njit(cache=True)
def newton(  # pragma: no cover - compiled
    q: Floats,
    nv: int,
    targets: Floats,
    tree: Tree,
    frames: FrameTables,
    columns: Ints,
    closures: Closures,
    coordinates: Coordinates,
    blocks: Blocks,
    integration: Integration,
    settings: Settings,
    residual: Floats,
    jacobian: Floats,
    chain_errors: Floats,
    platform_R: Floats,
    platform_p: Floats,
    converged: Bools,
    certified: Bools,
) -> None:
    """The damped Gauss-Newton iteration of :func:`spm_vib.mechanism.assembly.assemble_stack` for every
    configuration of ``q`` (N, nq), in place: full steps, halved (down to 1e-6) until the
    residual norm decreases.

    Args:
        blocks: (rows (B, r_max), row counts, columns (B, c_max), column counts) of the
            independent sub-systems.
        integration: (q index of each unknown's column, -1 for the free-flyer's; the free-flyer's
            q index; the positions of its six columns among the unknowns, -1 if it is placed).
        settings: (iterations, Newton tolerance, residual tolerance, rank ratio).
    Writes the last state of each configuration (as :func:`closure_system`), ``converged``
    (residual below the Newton tolerance, or stalled below the residual tolerance) and
    ``certified`` (its Jacobian certainly of full rank, see :func:`_certified`).
    """
    iterations, tolerance, residual_tolerance, ratio = settings
    work = _work(tree[0].shape[0], frames[0].shape[0], nv)
    r, c = residual.shape[1], jacobian.shape[2]
    trial_residual, trial_jacobian = np.empty(r), np.empty((r, c))
    trial_errors = np.empty(chain_errors.shape[1])
    trial_R, trial_p = np.empty((3, 3)), np.empty(3)
    step = np.zeros(c)
    q_trial = np.empty(q.shape[1])
    r_max, c_max, n_blocks = max(blocks[1].max(), 1), max(blocks[3].max(), 1), blocks[1].shape[0]
    solve_work, bound_work = (np.empty((r_max, c_max)), np.empty((r_max, 1))), np.empty(r_max)
    factored = (np.empty((n_blocks, r_max, c_max)), np.empty((n_blocks, r_max), dtype=np.int64), np.zeros(n_blocks, dtype=np.bool_))
    # The equations at the last start evaluated: a pose that starts from the same configuration
    # (e.g. every pose of a robot with fewer DOFs starts from home) differs only in its
    # coordinate rows' targets, so only those are evaluated again (the same numbers, bit for
    # bit), and its Jacobian's factors are those of the start.
    start_work = _work(tree[0].shape[0], frames[0].shape[0], nv)
    start_q = np.full(q.shape[1], np.nan)
    start_residual, start_jacobian, start_errors = np.empty(r), np.empty((r, c)), np.empty(chain_errors.shape[1])
    start_factored = (np.empty_like(factored[0]), np.empty_like(factored[1]), np.zeros(n_blocks, dtype=np.bool_))
    start_factors_known = False
    codes, coordinate_row, platform_cols = coordinates
    last_factored = factored  # the factors of the last Jacobian factored, ...
    for n in range(q.shape[0]):
        change = -1.0  # ... which differs from the current one by this much (|.|_F; none yet for this pose)
        at_start = _equal(q[n], start_q)
        if at_start:
            residual[n], jacobian[n], chain_errors[n] = start_residual, start_jacobian, start_errors
            platform_R[n], platform_p[n] = start_work[2][0], start_work[3][0]
            if codes.shape[0]:
                _, _, RF, pF, S, _ = start_work
                _coordinates(targets[n], codes, coordinate_row, platform_cols, columns, S, RF, pF, True, residual[n], jacobian[n])
        else:
            _evaluate_pose(
                q[n],
                targets[n],
                tree,
                frames,
                columns,
                closures,
                coordinates,
                True,
                start_work,
                residual[n],
                jacobian[n],
                chain_errors[n],
                platform_R[n],
                platform_p[n],
            )
            start_q[:], start_residual[:], start_jacobian[:], start_errors[:] = q[n], residual[n], jacobian[n], chain_errors[n]
            start_factors_known = False
        for iteration in range(iterations):
            if _max_abs(residual[n]) < tolerance:
                break
            if iteration == 0 and at_start and start_factors_known:
                last_factored = start_factored
            else:
                _factor_blocks(jacobian[n], blocks, factored)
                if iteration == 0:  # the start's factors, for the next pose that starts here
                    start_factored[0][:], start_factored[1][:], start_factored[2][:] = factored
                    start_factors_known = True
                last_factored = factored
            change = 0.0  # the factors are the current Jacobian's
            _solve_blocks(jacobian[n], residual[n], blocks, last_factored, step, solve_work)
            norm = _norm(residual[n])
            scale, accepted = 1.0, False
            while scale > 1e-6:
                _integrate(q[n], step, scale, integration, q_trial)
                _evaluate_pose(
                    q_trial,
                    targets[n],
                    tree,
                    frames,
                    columns,
                    closures,
                    coordinates,
                    True,
                    work,
                    trial_residual,
                    trial_jacobian,
                    trial_errors,
                    trial_R,
                    trial_p,
                )
                if _norm(trial_residual) < norm or _max_abs(trial_residual) < tolerance:
                    change = _distance(trial_jacobian, jacobian[n])
                    q[n], residual[n], jacobian[n], chain_errors[n] = q_trial, trial_residual, trial_jacobian, trial_errors
                    platform_R[n], platform_p[n] = trial_R, trial_p
                    accepted = True
                    break
                scale *= 0.5
            if not accepted:
                break
        largest = _max_abs(residual[n])
        converged[n] = largest < tolerance or (_max_abs(chain_errors[n]) < residual_tolerance and largest < residual_tolerance)
        if converged[n]:  # certified from the last step's factors if they suffice, else from the last iterate's own
            certified[n] = change >= 0.0 and _certified(jacobian[n], blocks, last_factored, change, ratio, bound_work)
            if not certified[n]:
                _factor_blocks(jacobian[n], blocks, factored)
                certified[n] = _certified(jacobian[n], blocks, factored, 0.0, ratio, bound_work)


@njit(cache=True)
def triad_inverse(screws: Floats, centre: Floats, inverse: Floats, invertible: Bools) -> None:  # pragma: no cover - compiled
    """``J_i^-1`` of each chain ``J_i = [a, T]`` (``screws`` N x 6 x 6) whose last three screws
    are a point closure's triad ``T = [I; skew(p)]`` about ``centre`` ``p`` (N x 3, m), into
    ``inverse`` (N x 6 x 6), and whether it exists into ``invertible`` (N, bool).

    ``J_i^-1 = [[-X skew(p), X], [I + a_w X skew(p), -a_w X]]`` with ``X = S^-1``,
    ``S = a_v - skew(p) a_w`` (columns ``s_k = v_k + w_k x p``); ``X`` has the rows
    ``s_1 x s_2``, ``s_2 x s_0``, ``s_0 x s_1`` over ``det S``, and is zero where ``det S`` is
    zero or not finite (the chain is then not invertible).
    """
    s = np.empty((3, 3))  # s[k]: s_k
    X = np.empty((3, 3))
    for n in range(screws.shape[0]):
        p0, p1, p2 = centre[n, 0], centre[n, 1], centre[n, 2]
        for k in range(3):
            w0, w1, w2 = screws[n, 0, k], screws[n, 1, k], screws[n, 2, k]
            s[k, 0] = screws[n, 3, k] + (w1 * p2 - w2 * p1)
            s[k, 1] = screws[n, 4, k] + (w2 * p0 - w0 * p2)
            s[k, 2] = screws[n, 5, k] + (w0 * p1 - w1 * p0)
        for r in range(3):
            a, b = s[(r + 1) % 3], s[(r + 2) % 3]
            X[r, 0] = a[1] * b[2] - a[2] * b[1]
            X[r, 1] = a[2] * b[0] - a[0] * b[2]
            X[r, 2] = a[0] * b[1] - a[1] * b[0]
        det = s[0, 0] * X[0, 0] + s[0, 1] * X[0, 1] + s[0, 2] * X[0, 2]
        invertible[n] = np.isfinite(det) and det != 0.0
        divisor = det if invertible[n] else np.inf
        for r in range(3):
            for c in range(3):
                X[r, c] /= divisor
        for r in range(3):
            x0, x1, x2 = X[r, 0], X[r, 1], X[r, 2]
            inverse[n, r, 0] = p1 * x2 - p2 * x1  # rows of -X skew(p): p x x_r
            inverse[n, r, 1] = p2 * x0 - p0 * x2
            inverse[n, r, 2] = p0 * x1 - p1 * x0
            inverse[n, r, 3], inverse[n, r, 4], inverse[n, r, 5] = x0, x1, x2
            w0, w1, w2 = screws[n, r, 0], screws[n, r, 1], screws[n, r, 2]  # row r of a_w
            y0 = w0 * X[0, 0] + w1 * X[1, 0] + w2 * X[2, 0]  # row r of a_w X
            y1 = w0 * X[0, 1] + w1 * X[1, 1] + w2 * X[2, 1]
            y2 = w0 * X[0, 2] + w1 * X[1, 2] + w2 * X[2, 2]
            inverse[n, 3 + r, 0] = y1 * p2 - y2 * p1  # rows of I + a_w X skew(p)
            inverse[n, 3 + r, 1] = y2 * p0 - y0 * p2
            inverse[n, 3 + r, 2] = y0 * p1 - y1 * p0
            inverse[n, 3 + r, r] += 1.0
            inverse[n, 3 + r, 3], inverse[n, 3 + r, 4], inverse[n, 3 + r, 5] = -y0, -y1, -y2


@njit(cache=True)
def link_maps(screws: Floats, inverse: Floats, supports: Floats, out: Floats) -> None:  # pragma: no cover - compiled
    """Every link's twist map of each chain into ``out`` (N x n x 6 x 6), paper Eq. 9:
    ``sum_{j in supports(k)} $_j e_j J_i^+``, the screws ``$_j`` (``screws`` N x 6 x >= n, the
    chain's joints first) times the rows ``j`` of ``J_i^+`` (``inverse`` N x >= n x 6) over the
    joints supporting link ``k``; ``supports`` (n x n, 0/1) has a 1 at ``[k, j]`` for each."""
    n_joints = supports.shape[0]
    for n in range(screws.shape[0]):
        for k in range(n_joints):
            link = out[n, k]
            link[:, :] = 0.0
            for j in range(n_joints):
                if supports[k, j] != 0.0:
                    for a in range(6):
                        screw = screws[n, a, j]
                        for b in range(6):
                            link[a, b] += screw * inverse[n, j, b]


@njit(cache=True)
def body_twist_maps(link_maps: Floats, rows: Ints, platform_map: Floats, bodies: Ints, out: Floats) -> None:  # pragma: no cover - compiled
    """``out[n, bodies[i]] = link_maps[n, rows[i]] @ platform_map[n]`` (6 x 6 each): the twist
    maps of massive links from their chains' link maps (``link_maps`` N x k x 6 x 6) and the
    platform twist map ``J_p`` (N x 6 x 6), paper Eq. 9 times Eq. 5."""
    for n in range(link_maps.shape[0]):
        J = platform_map[n]
        for i in range(rows.shape[0]):
            L, T = link_maps[n, rows[i]], out[n, bodies[i]]
            for a in range(6):
                for b in range(6):
                    T[a, b] = L[a, 0] * J[0, b] + L[a, 1] * J[1, b] + L[a, 2] * J[2, b] + L[a, 3] * J[3, b] + L[a, 4] * J[4, b] + L[a, 5] * J[5, b]


@njit(cache=True)
def point_velocity_maps(twist_maps: Floats, points: Floats, out: Floats) -> None:  # pragma: no cover - compiled
    """``out[i] = J_v - r x J_w`` (3 x k) of each twist map ``twist_maps[i]`` (6 x k, rows
    ``[w; v_o]``) and point ``points[i]`` (3,): the velocity of the point, ``v_o + w x r``."""
    for i in range(twist_maps.shape[0]):
        point = (points[i, 0], points[i, 1], points[i, 2])
        for k in range(twist_maps.shape[2]):
            _, v = _point_velocity(twist_maps[i], k, point)  # a twist map's columns are screws [w; v_o]
            out[i, 0, k], out[i, 1, k], out[i, 2, k] = v


@njit(cache=True)
def body_mass_matrices(mass: Floats, J_v: Floats, J_w: Floats, inertia: Floats, out: Floats) -> None:  # pragma: no cover - compiled
    """``out[i] = sum_b m_b J_v^T J_v + J_w^T I_b J_w`` for each stack entry ``i`` of the bodies'
    velocity maps ``J_v``, ``J_w`` (N, b, 3, n) and world inertias (N, b, 3, 3), masses (b,):
    the upper triangle summed body by body, then mirrored (exactly symmetric)."""
    n = J_v.shape[3]
    IJ = np.empty((3, n))
    for i in range(J_v.shape[0]):
        M = out[i]
        M[:, :] = 0.0
        for b in range(mass.shape[0]):
            V, W, I, m = J_v[i, b], J_w[i, b], inertia[i, b], mass[b]
            for a in range(3):
                for k in range(n):
                    IJ[a, k] = I[a, 0] * W[0, k] + I[a, 1] * W[1, k] + I[a, 2] * W[2, k]
            for r in range(n):
                for c in range(r, n):
                    M[r, c] += m * (V[0, r] * V[0, c] + V[1, r] * V[1, c] + V[2, r] * V[2, c]) + (W[0, r] * IJ[0, c] + W[1, r] * IJ[1, c] + W[2, r] * IJ[2, c])
        for r in range(n):
            for c in range(r):
                M[r, c] = M[c, r]


@njit(cache=True)
def body_gravity_forces(mass: Floats, J_v: Floats, gravity: Floats, out: Floats) -> None:  # pragma: no cover - compiled
    """``out[i] = sum_b m_b J_v^T g`` for each stack entry ``i`` of the mass-centre velocity maps
    ``J_v`` (N, b, 3, n), masses (b,) and gravity ``g`` (3,)."""
    gx, gy, gz = gravity[0], gravity[1], gravity[2]
    for i in range(J_v.shape[0]):
        for k in range(J_v.shape[3]):
            total = 0.0
            for b in range(mass.shape[0]):
                V = J_v[i, b]
                total += mass[b] * (V[0, k] * gx + V[1, k] * gy + V[2, k] * gz)
            out[i, k] = total


@njit(cache=True)
def bodies_in_world(R: Floats, t: Floats, joints: Ints, lever: Floats, inertia: Floats, coms: Floats, inertias: Floats) -> None:  # pragma: no cover - compiled
    """Mass centres ``c = R_j l + t_j`` (m) into ``coms`` (N x b x 3) and world inertias
    ``R_j I R_j^T`` (kg m^2) into ``inertias`` (N x b x 3 x 3) of the bodies on the joints
    ``joints`` (b), from the joint placements ``R`` (N x nj x 3 x 3), ``t`` (N x nj x 3) and the
    bodies' levers ``l`` (b x 3) and inertias ``I`` about their mass centres in their joint's axes (b x 3 x 3)."""
    RI = np.empty((3, 3))
    for n in range(R.shape[0]):
        for b in range(joints.shape[0]):
            j = joints[b]
            for a in range(3):
                coms[n, b, a] = R[n, j, a, 0] * lever[b, 0] + R[n, j, a, 1] * lever[b, 1] + R[n, j, a, 2] * lever[b, 2] + t[n, j, a]
                for c in range(3):
                    RI[a, c] = R[n, j, a, 0] * inertia[b, 0, c] + R[n, j, a, 1] * inertia[b, 1, c] + R[n, j, a, 2] * inertia[b, 2, c]
            for a in range(3):
                for c in range(3):
                    inertias[n, b, a, c] = RI[a, 0] * R[n, j, c, 0] + RI[a, 1] * R[n, j, c, 1] + RI[a, 2] * R[n, j, c, 2]


@njit(cache=True, inline="always")
def _joint_axis(S: Floats, column: int, prismatic: bool, out: Floats) -> None:  # pragma: no cover - compiled
    """A 1-DOF joint's world axis from its screw column: the angular part, or the linear part of a prismatic."""
    for a in range(3):
        out[a] = S[3 + a, column] if prismatic else S[a, column]


@njit(cache=True)
def unit_wrenches(
    screws: Floats, positions: Floats, rotations: Floats, table: Ints, vectors: Floats, out: Floats, zero: Bools
) -> None:  # pragma: no cover - compiled
    """The unit wrenches ``[f; m_o]`` of force and torque wrenches at each pose, into ``out``
    (N, m, 6), and whether each has no direction there (zero-length vector) into ``zero`` (N, m).

    Args:
        screws: (N, 6, nv) world joint screws ``[w; v_o]``.
        positions: (N, nf, 3) frame origins (m). rotations: (N, k, 3, 3) axes of the frames of
            ``VECTOR_IN_FRAME`` wrenches (a placeholder without such wrenches).
        table: (m, 8) per wrench: is a force (1) or a torque (0); how its direction is given
            (``AXIS_OF_JOINT`` ...); the direction's operands ``a, b, c`` (screw columns for
            joints, frame indices for origins, the rotation index of ``VECTOR_IN_FRAME``);
            whether joints ``a`` and ``b`` are prismatic; the frame its force line passes through.
        vectors: (m, 3) the fixed vectors of ``VECTOR_IN_FRAME`` wrenches, in their frame's axes.

    A direction is normalised; where its vector is shorter than 1e-12 the pose's wrench is
    flagged and a finite placeholder (along x) written. A force through point ``r`` is
    ``[d; r x d]``, a torque ``[0; d]``.
    """
    axis = np.empty(3)
    u = np.empty(3)
    for n in range(screws.shape[0]):
        for k in range(table.shape[0]):
            force, how, a, b, c, prismatic_a, prismatic_b, point = table[k]
            if how == AXIS_OF_JOINT:
                _joint_axis(screws[n], a, prismatic_a, axis)
            elif how == NORMAL_OF_JOINTS:
                _joint_axis(screws[n], a, prismatic_a, u)
                _joint_axis(screws[n], b, prismatic_b, axis)
                axis[0], axis[1], axis[2] = u[1] * axis[2] - u[2] * axis[1], u[2] * axis[0] - u[0] * axis[2], u[0] * axis[1] - u[1] * axis[0]
            elif how == NORMAL_OF_PLANE:
                for e in range(3):
                    u[e] = positions[n, b, e] - positions[n, a, e]
                    axis[e] = positions[n, c, e] - positions[n, a, e]
                axis[0], axis[1], axis[2] = u[1] * axis[2] - u[2] * axis[1], u[2] * axis[0] - u[0] * axis[2], u[0] * axis[1] - u[1] * axis[0]
            elif how == VECTOR_IN_FRAME:
                for e in range(3):
                    axis[e] = rotations[n, c, e, 0] * vectors[k, 0] + rotations[n, c, e, 1] * vectors[k, 1] + rotations[n, c, e, 2] * vectors[k, 2]
            else:
                for e in range(3):
                    axis[e] = positions[n, b, e] - positions[n, a, e]
            norm = np.sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2])
            zero[n, k] = norm < 1e-12
            if zero[n, k]:
                axis[0], axis[1], axis[2], norm = 1.0, 0.0, 0.0, 1.0
            for e in range(3):
                axis[e] /= norm
            if force:
                r = positions[n, point]
                out[n, k, 0], out[n, k, 1], out[n, k, 2] = axis[0], axis[1], axis[2]
                out[n, k, 3] = r[1] * axis[2] - r[2] * axis[1]
                out[n, k, 4] = r[2] * axis[0] - r[0] * axis[2]
                out[n, k, 5] = r[0] * axis[1] - r[1] * axis[0]
            else:
                out[n, k, 0] = out[n, k, 1] = out[n, k, 2] = 0.0
                out[n, k, 3], out[n, k, 4], out[n, k, 5] = axis[0], axis[1], axis[2]


@njit(cache=True)
def qr_with_inverse(A: Floats, Q: Floats, R: Floats, R_inverse: Floats, invertible: Bools) -> None:  # pragma: no cover - compiled
    """Thin QR ``A = Q R`` of each matrix of ``A`` (N, m, n), ``m >= n``, by Householder
    reflections, into ``Q`` (N, m, n, orthonormal columns) and ``R`` (N, n, n, upper
    triangular), with ``R^-1`` into ``R_inverse`` (N, n, n) where ``R`` has no zero (or
    non-finite) diagonal entry, as ``invertible`` (N,) says; ``R_inverse`` is zero elsewhere.
    The signs of ``R``'s diagonal are those of the reflections (LAPACK's may differ): ``Q R``,
    ``R^-1 Q^T`` and ``Q Q^T`` do not depend on them."""
    m, n = A.shape[1], A.shape[2]
    work = np.empty((m, n))
    column = np.empty(n)
    reflectors = np.zeros((n, m))
    lengths = np.zeros(n)  # |v_k|^2, zero where no reflection was needed
    for p in range(A.shape[0]):
        work[:, :] = A[p]
        for k in range(n):
            norm = 0.0
            for i in range(k, m):
                norm += work[i, k] * work[i, k]
            norm = np.sqrt(norm)
            alpha = -norm if work[k, k] >= 0.0 else norm
            v = reflectors[k]
            v[:k] = 0.0
            for i in range(k, m):
                v[i] = work[i, k]
            v[k] -= alpha
            length = 0.0
            for i in range(k, m):
                length += v[i] * v[i]
            lengths[k] = length
            if length == 0.0:  # the column is zero below the diagonal already
                continue
            for j in range(k, n):  # work <- (I - 2 v v^T / |v|^2) work
                dot = 0.0
                for i in range(k, m):
                    dot += v[i] * work[i, j]
                factor = 2.0 * dot / length
                for i in range(k, m):
                    work[i, j] -= factor * v[i]
        for i in range(m):  # Q = H_0 ... H_{n-1} I[:, :n], the reflections applied last first
            for j in range(n):
                Q[p, i, j] = 1.0 if i == j else 0.0
        for k in range(n - 1, -1, -1):
            if lengths[k] == 0.0:
                continue
            v = reflectors[k]
            for j in range(n):
                dot = 0.0
                for i in range(k, m):
                    dot += v[i] * Q[p, i, j]
                factor = 2.0 * dot / lengths[k]
                for i in range(k, m):
                    Q[p, i, j] -= factor * v[i]
        regular = True
        for i in range(n):
            for j in range(n):
                R[p, i, j] = work[i, j] if j >= i else 0.0
                R_inverse[p, i, j] = 0.0
            if not (np.isfinite(R[p, i, i]) and R[p, i, i] != 0.0):
                regular = False
        invertible[p] = regular
        if not regular:
            continue
        for j in range(n):
            _upper_inverse_column(R[p], j, column)
            for i in range(j + 1):
                R_inverse[p, i, j] = column[i]
