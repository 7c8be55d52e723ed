"""Platform poses and the named coordinates that fix them.

A :class:`Pose` is the platform frame in the world: a position (m) and URDF roll-pitch-yaw
angles (rad, ``R = Rz(yaw) Ry(pitch) Rx(roll)``). A robot with fewer than six DOFs is placed by
its independent coordinates, a mapping from names in :data:`COORDINATE_NAMES` to values.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from .errors import InvalidArgumentError

__all__ = ["COORDINATE_NAMES", "Pose", "format_coordinates", "pose_coordinates", "poses_from_vectors", "trusted_pose", "wrap_angle"]

#: Coordinates of a pose: the platform frame origin (m), its roll-pitch-yaw (rad) and the
#: tool point in the world (m).
COORDINATE_NAMES: tuple[str, ...] = ("x", "y", "z", "roll", "pitch", "yaw", "tool_x", "tool_y", "tool_z")
ANGLE_NAMES = frozenset({"roll", "pitch", "yaw"})


@dataclass(frozen=True)
class Pose:
    """Platform frame in the world.

    Attributes:
        position: origin of the platform frame (m), shape (3,).
        rpy: roll, pitch, yaw (rad), shape (3,).
    """

    position: np.ndarray
    rpy: np.ndarray = field(default_factory=lambda: np.zeros(3))

    def __post_init__(self) -> None:
        for name in ("position", "rpy"):
            try:
                value = np.array(getattr(self, name), dtype=float).reshape(-1)  # a copy: the caller's array may change
            except (TypeError, ValueError):
                raise InvalidArgumentError(f"Pose.{name} must be three finite numbers, got {getattr(self, name)!r}") from None
            if value.shape != (3,) or not np.all(np.isfinite(value)):
                raise InvalidArgumentError(f"Pose.{name} must be three finite numbers, got {getattr(self, name)!r}")
            value.setflags(write=False)
            object.__setattr__(self, name, value)

    @classmethod
    def from_vector(cls, values: Sequence[float] | np.ndarray) -> Pose:
        """Pose from ``[x, y, z, roll, pitch, yaw]`` (m, rad)."""
        try:
            values = np.asarray(values, dtype=float).reshape(-1)
        except (TypeError, ValueError):
            raise InvalidArgumentError(f"a pose vector has 6 numbers [x, y, z, roll, pitch, yaw], got {values!r}") from None
        if values.shape != (6,):
            raise InvalidArgumentError(f"a pose vector has 6 values [x, y, z, roll, pitch, yaw], got {values.size}")
        return cls(values[0:3], values[3:6])

    @classmethod
    def from_placement(cls, placement: pin.SE3) -> Pose:
        """Pose of a Pinocchio placement."""
        return cls(placement.translation.copy(), pin.rpy.matrixToRpy(placement.rotation))

    @property
    def rotation(self) -> np.ndarray:
        """Rotation matrix of the platform frame in the world."""
        return pin.rpy.rpyToMatrix(self.rpy)

    @property
    def placement(self) -> pin.SE3:
        """The pose as a Pinocchio ``SE3``."""
        return pin.SE3(self.rotation, self.position.copy())

    def vector(self) -> np.ndarray:
        """``[x, y, z, roll, pitch, yaw]`` (m, rad)."""
        return np.concatenate([self.position, self.rpy])

    def __reduce__(self) -> tuple[Callable[[tuple[float, ...]], Pose], tuple[tuple[float, ...]]]:
        """Pickled as its six floats (a process pool sends a sweep's targets: numpy arrays and
        the checks of ``__post_init__`` made that 20 us a pose, in the process that feeds the
        workers); restored as checked when made."""
        return (_restored_pose, ((*self.position.tolist(), *self.rpy.tolist()),))

    def __repr__(self) -> str:
        # round-off (below 1e-12 m or rad) prints as 0, so that a message does not depend on it;
        # Python floats format as numpy's do, faster
        x, y, z, r, p, yw = (0.0 if abs(v) < 1e-12 else v for v in (*self.position.tolist(), *self.rpy.tolist()))
        return f"Pose(x={x:.6g}, y={y:.6g}, z={z:.6g}, roll={r:.6g}, pitch={p:.6g}, yaw={yw:.6g})"


def trusted_pose(position: Sequence[float] | np.ndarray, rpy: Sequence[float] | np.ndarray) -> Pose:
    """The :class:`Pose` of a position and roll-pitch-yaw known to be three finite numbers each
    (computed from an assembled configuration, or a pickled pose checked when it was made):
    copied read-only as ``Pose.__post_init__`` keeps them, without its checks."""
    pose = object.__new__(Pose)
    for name, part in (("position", position), ("rpy", rpy)):
        array = np.array(part, dtype=float)
        array.setflags(write=False)
        object.__setattr__(pose, name, array)
    return pose


def poses_from_vectors(vectors: np.ndarray) -> list[Pose]:
    """The :class:`Pose` of each row ``[x, y, z, roll, pitch, yaw]`` (m, rad) of ``vectors``
    (N, 6): checked as one array and their values views of one read-only copy, three times
    faster than :func:`trusted_pose` each (as a sweep's chunk of poses travels to a worker).

    Raises:
        InvalidArgumentError: not an (N, 6) array of finite numbers.
    """
    try:
        rows = np.array(vectors, dtype=float)
    except (TypeError, ValueError):
        raise InvalidArgumentError(f"pose vectors are an (N, 6) array of numbers [x, y, z, roll, pitch, yaw], got {type(vectors).__name__}") from None
    if rows.ndim != 2 or rows.shape[1] != 6:
        raise InvalidArgumentError(f"pose vectors are an (N, 6) array [x, y, z, roll, pitch, yaw], got shape {rows.shape}")
    if not np.isfinite(rows).all():
        raise InvalidArgumentError(f"pose vectors must be finite, row {int(np.flatnonzero(~np.isfinite(rows).all(axis=1))[0])} is not")
    rows.setflags(write=False)
    poses = []
    for row in rows:
        pose = object.__new__(Pose)
        object.__setattr__(pose, "position", row[0:3])
        object.__setattr__(pose, "rpy", row[3:6])
        poses.append(pose)
    return poses


def _restored_pose(values: tuple[float, ...]) -> Pose:
    """The :class:`Pose` that :meth:`Pose.__reduce__` pickled (its values were checked when it was made)."""
    return trusted_pose(values[0:3], values[3:6])


def pose_coordinates(pose: Pose, tool_point: np.ndarray) -> dict[str, float]:
    """Every named coordinate of ``pose`` (see :data:`COORDINATE_NAMES`).

    Args:
        tool_point: tool point in the platform frame (m).
    """
    tool = pose.position + pose.rotation @ tool_point
    values = np.concatenate([pose.position, pose.rpy, tool])
    return dict(zip(COORDINATE_NAMES, (float(v) for v in values)))


def wrap_angle(angle: float | np.ndarray) -> float | np.ndarray:
    """Wrap an angle (rad) into ``[-pi, pi)``."""
    return (np.asarray(angle) + np.pi) % (2.0 * np.pi) - np.pi


def format_coordinates(values: Mapping[str, float]) -> str:
    """``name=value`` pairs for messages (round-off below 1e-12 printed as 0, as in :class:`Pose`)."""
    return ", ".join(f"{k}={0.0 if abs(v) < 1e-12 else v:.6g}" for k, v in values.items())
