"""Conventions shared by every module, and the one boundary to Pinocchio's conventions.

- Units: SI throughout (m, rad, s, kg, N).
- Twists are in the paper's order, angular first: ``V = [w; v_o]`` with ``v_o`` the velocity of
  the body point at the world origin (docs/method.md section 1). Wrenches are ``W = [f; m_o]``.
- Pinocchio's spatial motions are ``[v; w]``: :func:`twist_from_pinocchio` (its own inverse)
  is the only place where the halves are swapped, and :func:`platform_velocity_to_pinocchio` /
  :func:`platform_state_from_pinocchio` the only conversions of the platform's free-flyer state.
- A matrix whose smallest singular value is below :data:`RANK_RATIO` times its largest is
  treated as rank deficient (singular pose, unstable model).
- Generalised coordinates of the platform (paper Eq. 4): ``q = [rotation about x, y, z;
  translation of the platform mass centre along x, y, z]``, in the *robot axes*: the axes of
  the platform frame at the spec's home pose (``Mechanism.robot_axes``; the world axes for a
  robot whose home pose is not rotated, as every bundled robot). So ``q_dot = [w; v_c]`` with
  ``w_world = R0 w`` and ``v_c,world = R0 v_c``, and turning the whole robot in the world turns
  these axes with it.
- Metric of the chain pseudo-inverse: twists about the platform mass centre, linear part
  divided by the robot's characteristic length ``L`` (``Mechanism.characteristic_length``):
  ``|V|^2 = |w|^2 + |v_c|^2 / L^2``. See :mod:`spm_vib.mechanism.kinematics`.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from .options import DIRECTION_NAMES

__all__ = [
    "DIRECTION_NAMES",
    "RANK_RATIO",
    "format_singular_value",
    "platform_state_from_pinocchio",
    "platform_twist_map",
    "platform_velocity_to_pinocchio",
    "skew",
    "twist_from_pinocchio",
]

#: Relative singular-value threshold of a rank drop.
RANK_RATIO = 1e-9
_SWAPPED_HALVES = np.array([3, 4, 5, 0, 1, 2])


def format_singular_value(smallest: float, largest: float = 1.0) -> str:
    """A smallest singular value for a message: ``"0 (round-off)"`` below 1e-12 of ``largest``
    (its digits there are noise, and differ from one evaluation order to another)."""
    return "0 (round-off)" if abs(smallest) < 1e-12 * abs(largest) else f"{smallest:.3g}"


def skew(r: np.ndarray) -> np.ndarray:
    """Return the 3x3 matrix with ``skew(r) @ x == cross(r, x)``; stacked for ``r`` of shape (..., 3)."""
    r = np.asarray(r, dtype=float)
    S = np.zeros(r.shape[:-1] + (3, 3))
    S[..., 0, 1], S[..., 0, 2], S[..., 1, 2] = -r[..., 2], r[..., 1], -r[..., 0]
    S[..., 1, 0], S[..., 2, 0], S[..., 2, 1] = r[..., 2], -r[..., 1], r[..., 0]
    return S


def twist_from_pinocchio(motion: np.ndarray, axis: int = 0) -> np.ndarray:
    """Swap Pinocchio's ``[v; w]`` into ``[w; v]`` along ``axis`` (a vector, the rows of a
    6 x n matrix, or a stack). The swap is its own inverse, so it also converts back."""
    return np.take(motion, _SWAPPED_HALVES, axis=axis)


def platform_twist_map(r_com: np.ndarray, robot_axes: np.ndarray) -> np.ndarray:
    """``J_p`` of paper Eq. 5: world platform twist ``[w; v_o] = J_p q_dot``.

    Args:
        r_com: platform mass centre in the world (m), or a stack (..., 3) giving (..., 6, 6).
        robot_axes: ``R0``, the robot axes in the world (3x3); ``q_dot = [w; v_c]`` in them.
    """
    r_com = np.asarray(r_com, dtype=float)
    J_p = np.zeros(r_com.shape[:-1] + (6, 6))
    J_p[..., 0:3, 0:3] = J_p[..., 3:6, 3:6] = robot_axes
    J_p[..., 3:6, 0:3] = skew(r_com) @ robot_axes
    return J_p


def platform_velocity_to_pinocchio(placement: pin.SE3, r_com: np.ndarray, q_dot: np.ndarray, robot_axes: np.ndarray) -> np.ndarray:
    """Free-flyer velocity (Pinocchio LOCAL ``[v; w]``) of the platform moving at ``q_dot``.

    Args:
        placement: platform joint frame in the world.
        r_com: platform mass centre in the world (m).
        q_dot: ``[w; v_c]`` in the robot axes (rad/s, m/s).
        robot_axes: ``R0`` (3x3), the robot axes in the world.
    """
    w, v_c = robot_axes @ q_dot[0:3], robot_axes @ q_dot[3:6]
    v_origin = v_c + np.cross(w, placement.translation - r_com)
    R = placement.rotation
    return np.concatenate([R.T @ v_origin, R.T @ w])


def platform_state_from_pinocchio(
    placement: pin.SE3, r_com: np.ndarray, v_local: np.ndarray, a_local: np.ndarray, robot_axes: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """``(q_dot, q_ddot)`` of the platform from its free-flyer velocity and acceleration.

    ``q_ddot = [alpha; a_c]``: angular acceleration and classical acceleration of the mass
    centre, in the robot axes ``robot_axes`` (3x3, world from robot). ``v_local``, ``a_local``
    are Pinocchio's LOCAL spatial velocity and (spatial) acceleration of the platform joint.
    """
    R = placement.rotation
    v_o, w = R @ v_local[0:3], R @ v_local[3:6]
    dv_o, alpha = R @ a_local[0:3], R @ a_local[3:6]
    a_origin = dv_o + np.cross(w, v_o)  # classical acceleration of the joint origin
    lever = r_com - placement.translation
    v_c = v_o + np.cross(w, lever)
    a_c = a_origin + np.cross(alpha, lever) + np.cross(w, np.cross(w, lever))
    to_robot = robot_axes.T
    return np.concatenate([to_robot @ w, to_robot @ v_c]), np.concatenate([to_robot @ alpha, to_robot @ a_c])
