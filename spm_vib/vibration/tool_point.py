"""Small motions and loads of one platform point (the tool point by default), in robot axes.

The platform coordinates ``q = [dtheta; dc]`` (rotation about x, y, z in rad; translation of
the platform mass centre in m; robot axes, docs/conventions.md) move a platform point ``p`` by

    u = [dtheta; dp] = A q,   dp = dc + dtheta x r = dc - skew(r) dtheta,   A = [[I, 0], [-skew(r), I]]

with ``r = p - c`` (robot axes). ``u`` is in the order of ``q`` and of
:data:`~spm_vib.base.conventions.DIRECTION_NAMES` (``about_x`` ... ``along_z``). The load dual to
``u`` is ``L = [m; f]``: the moment about ``p`` (N m) and the force at ``p`` (N), robot axes,
so that ``L . u`` is the work; its generalised force on ``q`` is ``Q = A^T L``. A load written
as a wrench in the project's order ``[f; m]`` is the same six numbers with the halves swapped.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from ..base.conventions import DIRECTION_NAMES, skew
from ..base.errors import InvalidArgumentError

if TYPE_CHECKING:
    from .model import VibrationModel

__all__ = ["PlatformPoint", "load_vector", "platform_point"]


@dataclass(frozen=True)
class PlatformPoint:
    """A platform point at an assembled configuration.

    Attributes:
        point: in the platform frame (m), as ``spec.tool_point`` is given.
        world: in the world (m).
        lever: ``r = p - c`` in robot axes (m), ``c`` the platform mass centre.
        A: ``u = A q`` (6 x 6, dimensionless and m).
    """

    point: np.ndarray
    world: np.ndarray
    lever: np.ndarray
    A: np.ndarray

    def generalised_force(self, load: np.ndarray) -> np.ndarray:
        """``Q = A^T L`` (N m, N) on ``q`` of a load ``L = [m; f]`` at the point."""
        return self.A.T @ np.asarray(load, dtype=float)


def platform_point(model: VibrationModel, point: np.ndarray | None = None) -> PlatformPoint:
    """The point ``point`` (platform frame, m; default the spec's tool point) of ``model``'s platform.

    Args:
        model: a :class:`~spm_vib.vibration.model.VibrationModel` (any pose).

    Raises:
        InvalidArgumentError: ``point`` is not three finite numbers.
    """
    mech = model.mechanism
    if point is None:
        point = mech.spec.tool_point
    point = np.asarray(point, dtype=float)
    if point.shape != (3,) or not np.all(np.isfinite(point)):
        raise InvalidArgumentError(f"platform point must be three finite numbers (m, platform frame), got {point!r}")
    data = mech.model.createData()
    pin.framesForwardKinematics(mech.model, data, model.configuration.q)
    world = data.oMf[mech.platform_frame_id].act(point)
    lever = mech.robot_axes.T @ (world - model.kinematics.platform.com)
    A = np.eye(6)
    A[3:6, 0:3] = -skew(lever)
    return PlatformPoint(point.copy(), world, lever, A)


def load_vector(components: Mapping[str, float]) -> np.ndarray:
    """``L = [m; f]`` from named components: ``about_x`` ... (moments, N m), ``along_x`` ... (forces, N).

    Raises:
        InvalidArgumentError: an unknown name or a value that is not a finite number.
    """
    load = np.zeros(6)
    for name, value in components.items():
        if name not in DIRECTION_NAMES:
            raise InvalidArgumentError(f"unknown load component {name!r}; components: {', '.join(DIRECTION_NAMES)}")
        try:
            number = float(value)
        except (TypeError, ValueError):
            number = float("nan")
        if not np.isfinite(number):
            raise InvalidArgumentError(f"load component {name}={value!r} is not a finite number")
        load[DIRECTION_NAMES.index(name)] = number
    return load
