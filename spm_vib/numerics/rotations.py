"""Rotation conversions over stacks: quaternions and roll-pitch-yaw.

Every function takes arrays with any leading axes (``(..., 3, 3)`` matrices). The conventions
are Pinocchio's: quaternions stored ``[x, y, z, w]`` (its XYZQUAT order); roll-pitch-yaw with
``R = Rz(yaw) Ry(pitch) Rx(roll)``, pitch in ``[-pi/2, pi/2]``. ``tests/test_tree_kinematics.py``
checks them against ``pin.Quaternion`` and ``pin.rpy``. (The compiled loops of
:mod:`spm_vib.numerics.kernels` have their own scalar quaternion and ``log3``, checked there too.)
"""

from __future__ import annotations

import numpy as np

from . import kernels

__all__ = [
    "quaternion_from_rotation",
    "rotation_from_rpy",
    "rpy_from_rotation",
]


def quaternion_from_rotation(R: np.ndarray) -> np.ndarray:
    """Unit quaternions ``[x, y, z, w]`` (..., 4) of rotation matrices (..., 3, 3), ``w >= 0``
    (:func:`spm_vib.numerics.kernels.quaternions`: each from the well-conditioned branch of the four)."""
    R = np.asarray(R, dtype=float)
    flat = np.ascontiguousarray(R.reshape(-1, 3, 3))
    out = np.empty((len(flat), 4))
    kernels.quaternions(flat, out)
    return out.reshape(R.shape[:-2] + (4,))


def rotation_from_rpy(rpy: np.ndarray) -> np.ndarray:
    """``Rz(yaw) Ry(pitch) Rx(roll)`` (..., 3, 3) of roll-pitch-yaw angles (..., 3), rad."""
    c, s = np.cos(rpy), np.sin(rpy)
    cr, cp, cy = c[..., 0], c[..., 1], c[..., 2]
    sr, sp, sy = s[..., 0], s[..., 1], s[..., 2]
    R = np.empty(rpy.shape[:-1] + (3, 3))
    R[..., 0, 0], R[..., 0, 1], R[..., 0, 2] = cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr
    R[..., 1, 0], R[..., 1, 1], R[..., 1, 2] = sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr
    R[..., 2, 0], R[..., 2, 1], R[..., 2, 2] = -sp, cp * sr, cp * cr
    return R


def rpy_from_rotation(R: np.ndarray) -> np.ndarray:
    """Roll, pitch, yaw (..., 3), rad, of rotation matrices, pitch in ``[-pi/2, pi/2]`` (roll and
    yaw are not unique at ``|pitch| = pi/2``): the compiled :func:`spm_vib.numerics.kernels.rpy`, the one
    statement the assembly's coordinates use too."""
    R = np.asarray(R, dtype=float)
    stack = np.ascontiguousarray(R.reshape(-1, 3, 3))
    out = np.empty((stack.shape[0], 3))
    kernels.rpy(stack, out)
    return out.reshape(R.shape[:-2] + (3,))
