"""What the command-line modules share: pose arguments, loading a robot at a pose, printing
coordinates, figure paths. :mod:`spm_vib.cli` and :mod:`spm_vib.cli.design` both import it (so
neither imports the other).
"""

from __future__ import annotations

import argparse
import math

from ..base.errors import InvalidArgumentError
from ..base.pose import COORDINATE_NAMES, pose_coordinates
from ..description.mechanism import Mechanism
from ..mechanism.loading import load_robot
from ..vibration.model import VibrationModel, vibration_model

__all__ = [
    "clean_number",
    "format_pose_coordinates",
    "independent_values",
    "load_model",
    "load_robot_of",
    "parameter_settings",
    "parse_pose",
    "pose_dict",
    "pose_target",
]

_SIX_DOF = COORDINATE_NAMES[:6]


# --- pose arguments ------------------------------------------------------------------------


def _number(text: str) -> float:
    """``float(text)``, or NaN for a text that is no number (its caller names the argument)."""
    try:
        return float(text)
    except ValueError:
        return math.nan


def parse_pose(text: str) -> dict[str, float]:
    """``"x=0.01,y=0,z=0.8"`` -> ``{"x": 0.01, "y": 0.0, "z": 0.8}`` (names of :data:`COORDINATE_NAMES`).

    Raises:
        InvalidArgumentError: a malformed item, an unknown or repeated name, a value that is not
            a finite number.
    """
    values: dict[str, float] = {}
    items = [item.strip() for item in text.split(",")]
    text = text if len(text) <= 80 else text[:77] + "..."  # as the messages quote it
    if not text.strip() or any(not item for item in items):
        raise InvalidArgumentError(f"bad --pose {text!r}: expected name=value pairs separated by commas, e.g. x=0.01,z=0.8")
    for item in items:
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep:
            raise InvalidArgumentError(f"bad --pose {text!r}: {item[:40]!r} is not name=value")
        if name not in COORDINATE_NAMES:
            raise InvalidArgumentError(f"bad --pose {text!r}: unknown coordinate {name[:40]!r}; coordinates: {', '.join(COORDINATE_NAMES)}")
        if name in values:
            raise InvalidArgumentError(f"bad --pose {text!r}: {name} is given twice")
        number = _number(value)
        if not math.isfinite(number):
            raise InvalidArgumentError(f"bad --pose {text!r}: {name}={value.strip()[:40]!r} is not a finite number")
        values[name] = number
    return values


def pose_target(mechanism: Mechanism, values: dict[str, float] | None) -> dict[str, float] | None:
    """The assembly target of ``--pose`` values: the coordinates given (the assembly takes the
    home values of those left out, as the API does). ``None`` (no ``--pose``) is the home pose.

    Raises:
        InvalidArgumentError: a coordinate the robot is not placed by (named in ``--pose``'s terms).
    """
    if values is None:
        return None
    spec = mechanism.spec
    if spec.independent_coordinates is None:
        allowed, what = _SIX_DOF, "a 6-DOF robot: --pose takes"
    else:
        allowed, what = tuple(spec.independent_coordinates), f"a {len(spec.independent_coordinates)}-DOF robot: --pose takes its independent coordinates"
    extra = [name for name in values if name not in allowed]
    if extra:
        raise InvalidArgumentError(f"{spec.name} is {what} {', '.join(allowed)}; got {', '.join(extra)}", field="--pose", value=extra[0])
    return values


def clean_number(value: float) -> float:
    """Round-off (|v| < 1e-12, and -0) printed as 0."""
    return 0.0 if abs(value) < 1e-12 else float(value)


def format_pose_coordinates(values: dict[str, float]) -> str:
    """``name=value, ...`` with round-off printed as 0 (m, rad)."""
    return ", ".join(f"{k}={clean_number(v):.6g}" for k, v in values.items())


def pose_dict(mechanism: Mechanism, model: VibrationModel) -> dict[str, float]:
    """Every pose coordinate of ``model``'s configuration (platform and tool point; m, rad)."""
    return pose_coordinates(model.configuration.pose, mechanism.spec.tool_point)


def independent_values(mechanism: Mechanism, pose: dict[str, float]) -> dict[str, float]:
    """The coordinates of ``pose`` that place ``mechanism`` (its independent ones, or the six)."""
    names = mechanism.spec.independent_coordinates or _SIX_DOF
    return {name: pose[name] for name in names}


def parameter_settings(items: list[str] | None) -> dict[str, float] | None:
    """The ``--set PATH=VALUE`` arguments as ``load_robot``'s ``parameters`` (``None`` if none).

    Raises:
        InvalidArgumentError: an item that is not ``PATH=VALUE`` with a finite number.
    """
    if not items:
        return None
    settings = {}
    for item in items:
        path, equals, text = item.partition("=")
        value = _number(text)
        if not equals or not path.strip() or not math.isfinite(value):
            raise InvalidArgumentError(
                f"bad --set {item!r}: give PATH=VALUE with a finite number, e.g. wrenches.leg1_actuation.stiffness=2e8", field="--set", value=item
            )
        settings[path.strip()] = value
    return settings


def load_robot_of(args: argparse.Namespace) -> Mechanism:
    """The robot of ``ROBOT``, with the ``--set`` parameters set."""
    return load_robot(args.robot, parameters=parameter_settings(getattr(args, "parameters", None)))


def load_model(args: argparse.Namespace) -> tuple[Mechanism, VibrationModel]:
    """The robot of ``ROBOT`` and its overall model at ``--pose`` (``--rows``, ``--metric``)."""
    values = parse_pose(args.pose) if args.pose is not None else None
    mechanism = load_robot_of(args)
    target = pose_target(mechanism, values)
    model = vibration_model(mechanism, target, rows=getattr(args, "rows", "paper"), metric=getattr(args, "metric", "mechanism"))
    return mechanism, model
