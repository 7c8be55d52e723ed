"""Parametric builder of the bundled robots: URDF open tree and loop-closure spec.

The four benchmark robots of the paper (``a3_head``, ``gough_stewart``, ``rps2_ups2``,
``tricept``) and five more (``upu3``: Tsai's translational 3-UPU; ``rrr3_planar``: a planar
3-RRR, overconstrained in space; ``rrr3_spherical``: an Agile-Eye-like spherical 3-RRR with all
nine constraint forces; ``ups8``: a redundantly actuated 8-UPS hexapod; ``delta``: Clavel's Delta with real
parallelograms).

The numbers come from ``benchmark_parameters.yaml`` (its header states the geometric
conventions); the output follows ``docs/robot_format.md``. All lengths are in m, angles in rad
(the yaml's angles are in degrees), masses in kg, inertias in kg m^2.

Run ``python -m spm_vib.description.builder [--out robots]`` to regenerate the bundled robots.
"""

from __future__ import annotations

import argparse
import math
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any, TypeAlias

import numpy as np
import yaml

from ..base.errors import InvalidArgumentError, shown

__all__ = [
    "ROBOT_NAMES",
    "GeneratedRobot",
    "build_robot",
    "load_parameters",
    "main",
    "write_robot",
]

ROBOT_NAMES: tuple[str, ...] = ("a3_head", "gough_stewart", "rps2_ups2", "tricept", "upu3", "rrr3_planar", "rrr3_spherical", "ups8", "delta")

_DESCRIPTIONS: dict[str, str] = {
    "a3_head": "A3-type head, 3RPS, 3 DOF (paper application III)",
    "gough_stewart": "Gough-Stewart platform, 6UPS, 6 DOF (paper application I)",
    "rps2_ups2": "2RPS+2UPS parallel mechanism, 4 DOF (paper application II)",
    "tricept": "Tricept-based prototype, 3UPS+1PU, 3 DOF (paper application IV, Table 1)",
    "upu3": "Tsai's translational 3-UPU, 3 DOF, one constraint couple per leg",
    "rrr3_planar": "planar 3-RRR, 3 DOF, overconstrained: 3 actuation + 9 constraint wrenches",
    "rrr3_spherical": "spherical 3-RRR of the Agile-Eye kind, 3 DOF, 3 actuation + 9 constraint wrenches",
    "ups8": "redundantly actuated hexapod, 8UPS, 6 DOF, 8 actuation wrenches",
    "delta": "Clavel's Delta, 3 DOF, three arms with real parallelograms (loops through the platform)",
}

_INDEPENDENT_COORDINATES: dict[str, list[str] | None] = {
    "a3_head": ["z", "roll", "pitch"],
    "gough_stewart": None,
    "rps2_ups2": ["x", "z", "roll", "pitch"],
    "tricept": ["tool_x", "tool_y", "tool_z"],
    "upu3": ["x", "y", "z"],
    "rrr3_planar": ["x", "y", "yaw"],
    "rrr3_spherical": ["roll", "pitch", "yaw"],
    "ups8": None,
    "delta": ["x", "y", "z"],
}

# Workspace half-widths (m, rad) around the home value of each coordinate; the yaml fixes a
# workspace only for the tricept.
_WORKSPACE_HALF_WIDTHS: dict[str, dict[str, float]] = {
    "a3_head": {"z": 0.05, "roll": 0.1, "pitch": 0.1},
    "gough_stewart": {"x": 0.05, "y": 0.05, "z": 0.05, "roll": 0.1, "pitch": 0.1, "yaw": 0.1},
    "rps2_ups2": {"x": 0.03, "z": 0.05, "roll": 0.1, "pitch": 0.1},
    "upu3": {"x": 0.03, "y": 0.03, "z": 0.05},
    "rrr3_planar": {"x": 0.02, "y": 0.02, "yaw": 0.1},
    "rrr3_spherical": {"roll": 0.1, "pitch": 0.1, "yaw": 0.1},
    "ups8": {"x": 0.05, "y": 0.05, "z": 0.05, "roll": 0.1, "pitch": 0.1, "yaw": 0.1},
    "delta": {"x": 0.03, "y": 0.03, "z": 0.03},
}
_TRICEPT_TOOL_Z_HALF_WIDTH = 0.05  # m, around the yaml's workspace tool_height

_REVOLUTE_LIMITS = (-math.pi / 2, math.pi / 2)  # rad
_EFFORT = 1.0e4  # N or N m; URDF requires one, the vibration model does not use it
_VELOCITY = 1.0  # m/s or rad/s; as above


@dataclass(frozen=True)
class GeneratedRobot:
    """A generated robot description.

    Attributes:
        name: robot name, one of ``ROBOT_NAMES``.
        urdf_xml: URDF of the open tree (SI units).
        spec: loop-closure and vibration spec, as described in ``docs/robot_format.md``.
    """

    name: str
    urdf_xml: str
    spec: dict

    def spec_yaml(self) -> str:
        """Return the spec as deterministic YAML text (keys in spec order)."""
        return yaml.safe_dump(self.spec, sort_keys=False, default_flow_style=None, width=100)


@dataclass(frozen=True)
class _Leg:
    """Geometry of one UPS, UPU or RPS leg at the home pose (m)."""

    index: int  # chain number, 1-based
    kind: str  # "UPS", "UPU" or "RPS"
    base_point: np.ndarray  # B, base joint centre in the world
    platform_point: np.ndarray  # S, platform joint centre in the platform frame
    home_point: np.ndarray  # S in the world at the home pose
    tangent: np.ndarray  # a1 (UPS) or a (RPS), unit, world

    @property
    def direction(self) -> np.ndarray:
        """Unit leg direction d from B to S at home."""
        return _unit(self.home_point - self.base_point)

    @property
    def length(self) -> float:
        """Leg length |S - B| at home (m): the home value of the prismatic joint."""
        return _norm(self.home_point - self.base_point)


def _is_number(value: Any) -> bool:
    """A finite real number: a Python or numpy int or float, not a bool (nor an int beyond floats)."""
    if not isinstance(value, (int, float, np.integer, np.floating)) or isinstance(value, (bool, np.bool_)):
        return False
    try:
        return math.isfinite(value)
    except OverflowError:
        return False


def _plain(value: Any) -> Any:
    """A checked override with numpy numbers made Python ones (ints stay ints), as the yaml and
    the URDF writer take them."""
    if isinstance(value, dict):
        return {key: _plain(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(item) for item in value]
    if isinstance(value, (np.integer, np.floating)):
        return value.item()
    return value


def _check_override(key: str, default: Any, value: Any) -> None:
    """An override must have the shape of the parameter it replaces: a finite number for a
    number, a list of as many numbers for a list of numbers, the same keys for a mapping."""
    if _is_number(default):
        ok = _is_number(value)
        expected = "a finite number"
    elif isinstance(default, list):
        ok = isinstance(value, (list, tuple)) and len(value) == len(default) and all(_is_number(v) for v in value)
        expected = f"a list of {len(default)} finite numbers"
    elif isinstance(default, dict):
        ok = isinstance(value, dict) and set(value) == set(default)
        if ok:
            for sub_key, sub_value in value.items():
                _check_override(f"{key}.{sub_key}", default[sub_key], sub_value)
        expected = f"a mapping with the keys {', '.join(default)}"
    else:
        ok = isinstance(value, type(default))
        expected = f"a {type(default).__name__}"
    if not ok:
        raise InvalidArgumentError(f"parameter {key!r} must be {expected}, got {shown(value)}")


def build_robot(name: str, **overrides: Any) -> GeneratedRobot:
    """Build one benchmark robot.

    Args:
        name: one of ``ROBOT_NAMES``.
        **overrides: top-level parameters of the robot in ``benchmark_parameters.yaml`` to
            replace, in the yaml's units (e.g. ``platform_radius=0.135`` in m).

    Raises:
        InvalidArgumentError: unknown robot name, unknown override key, or an override whose
            type or length differs from the parameter it replaces.
    """
    if name not in ROBOT_NAMES:
        raise InvalidArgumentError(f"unknown robot {name!r}; valid names: {', '.join(ROBOT_NAMES)}")
    params = dict(load_parameters()[name])
    unknown = sorted(set(overrides) - set(params))
    if unknown:
        raise InvalidArgumentError(f"unknown parameter(s) {', '.join(unknown)} for robot {name!r}; valid names: {', '.join(params)}")
    for key, value in overrides.items():
        _check_override(key, params[key], value)
    params.update({key: _plain(value) for key, value in overrides.items()})
    if name == "delta":
        return _delta(params)
    if "RRR" in _chain_kinds(params):
        chains = _rrr_chains(name, params)
        return GeneratedRobot(name=name, urdf_xml=_rrr_urdf(name, params, chains), spec=_rrr_spec(name, params, chains))
    legs = _legs(params)
    return GeneratedRobot(name=name, urdf_xml=_urdf(name, params, legs), spec=_spec(name, params, legs))


def write_robot(robot: GeneratedRobot, directory: Path) -> tuple[Path, Path]:
    """Write ``<directory>/<name>.urdf`` and ``<directory>/<name>.yaml``; return both paths."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    urdf_path = directory / f"{robot.name}.urdf"
    spec_path = directory / f"{robot.name}.yaml"
    urdf_path.write_text(robot.urdf_xml, encoding="utf-8")
    spec_path.write_text(robot.spec_yaml(), encoding="utf-8")
    return urdf_path, spec_path


def main(argv: Sequence[str] | None = None) -> None:
    """Regenerate every benchmark robot into ``<out>/<name>/``."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("robots"), help="output folder (default: robots)")
    args = parser.parse_args(argv)
    for name in ROBOT_NAMES:
        for path in write_robot(build_robot(name), args.out / name):
            print(path)


# --- parameters and geometry -------------------------------------------------------------


def load_parameters() -> dict[str, dict[str, Any]]:
    """Read ``benchmark_parameters.yaml``."""
    resource = resources.files("spm_vib.description") / "benchmark_parameters.yaml"
    return yaml.safe_load(resource.read_text(encoding="utf-8"))


def _chain_kinds(params: dict[str, Any]) -> list[str]:
    """Chain types in order, from ``chains`` written as a list or as ``"UPS x 6"``."""
    chains = params["chains"]
    if isinstance(chains, str):
        kind, count = (token.strip() for token in chains.split("x"))
        return [kind] * int(count)
    return list(chains)


#: A 3-vector or a list of numbers: a list, a tuple or a numpy array.
Vector: TypeAlias = Sequence[float] | np.ndarray

# The committed robot files are compared with this builder's output byte for byte, so its
# arithmetic must give the same last digit on every CPU: BLAS (numpy's dot, matmul and norm)
# picks kernels by CPU, which round differently. Dot products here are exactly rounded sums
# of Python floats instead.


def _dot(a: Vector, b: Vector) -> float:
    """``a . b``, exactly rounded (``math.fsum``): the same on every machine."""
    return math.fsum(float(x) * float(y) for x, y in zip(a, b, strict=True))


def _norm(vector: Vector) -> float:
    """Euclidean length (m or unitless), by :func:`_dot`."""
    return math.sqrt(_dot(vector, vector))


def _times(matrix: np.ndarray, operand: np.ndarray) -> np.ndarray:
    """``matrix @ operand`` (a 3-vector or a matrix) by :func:`_dot`."""
    operand = np.asarray(operand, dtype=float)
    if operand.ndim == 1:
        return np.array([_dot(row, operand) for row in matrix])
    return np.array([[_dot(row, column) for column in operand.T] for row in matrix])


def _unit(vector: np.ndarray) -> np.ndarray:
    """Return ``vector`` scaled to unit length."""
    return np.asarray(vector, dtype=float) / _norm(vector)


def _circle_point(radius: float, angle_deg: float) -> np.ndarray:
    """Point at ``radius`` (m) and ``angle_deg`` (deg from +x) in the z = 0 plane."""
    angle = math.radians(angle_deg)
    return np.array([radius * math.cos(angle), radius * math.sin(angle), 0.0])


def _tangent(angle_deg: float) -> np.ndarray:
    """Horizontal unit tangent (-sin phi, cos phi, 0) at ``angle_deg`` (deg)."""
    angle = math.radians(angle_deg)
    return np.array([-math.sin(angle), math.cos(angle), 0.0])


def _legs(params: dict[str, Any]) -> list[_Leg]:
    """Geometry of the UPS and RPS legs (the tricept PU chain is not one of them)."""
    home = np.array([0.0, 0.0, float(params["home_height"])])
    legs = []
    for index, kind in enumerate(_chain_kinds(params), start=1):
        if kind == "PU":
            continue
        platform_point = _circle_point(params["platform_radius"], params["platform_angles"][index - 1])
        base_angle = params["base_angles"][index - 1]
        legs.append(
            _Leg(
                index=index,
                kind=kind,
                base_point=_circle_point(params["base_radius"], base_angle),
                platform_point=platform_point,
                home_point=home + platform_point,
                tangent=_tangent(base_angle),
            )
        )
    return legs


def _lower_link_rotation(leg: _Leg) -> np.ndarray:
    """Rotation (columns x, y, z in the parent frame) of the link carrying the P joint.

    UPS, UPU: z = d, y = unit(d x a1) (the second U axis), x = y x z (= a1, as a1 is normal to d).
    RPS: x = a (the R axis), z = d, y = z x x.
    """
    d = leg.direction
    if leg.kind in ("UPS", "UPU"):
        y = _unit(np.cross(d, leg.tangent))
        return np.column_stack([np.cross(y, d), y, d])
    if abs(_dot(d, leg.tangent)) > 1e-9:
        raise InvalidArgumentError(f"RPS leg {leg.index}: its R axis is not perpendicular to the leg at home (check the base and platform angles)")
    return np.column_stack([leg.tangent, np.cross(d, leg.tangent), d])


def _rpy(rotation: np.ndarray) -> np.ndarray:
    """URDF roll-pitch-yaw (rad) of ``rotation`` = Rz(yaw) Ry(pitch) Rx(roll); pitch != +-pi/2."""
    return np.array(
        [
            math.atan2(rotation[2, 1], rotation[2, 2]),
            math.atan2(-rotation[2, 0], math.hypot(rotation[0, 0], rotation[1, 0])),
            math.atan2(rotation[1, 0], rotation[0, 0]),
        ]
    )


# --- URDF --------------------------------------------------------------------------------


def _fmt(value: float) -> str:
    """Exact, reproducible float text; round-off residues below 1e-15 are written as 0."""
    value = float(value)
    return repr(0.0 if abs(value) < 1e-15 else value)


def _vec(values: Vector) -> str:
    """Space-separated floats, as URDF writes vectors."""
    return " ".join(_fmt(v) for v in values)


def _add_link(robot: ET.Element, name: str, cylinder: dict[str, float] | None = None, com: Vector = (0.0, 0.0, 0.0)) -> None:
    """Add a link; with ``cylinder`` (mass kg, length m, radius m) a solid cylinder along z
    with its mass centre at ``com`` (m, link frame), otherwise a massless link."""
    link = ET.SubElement(robot, "link", name=name)
    if cylinder is None:
        return
    mass, length, radius = cylinder["mass"], cylinder["length"], cylinder["radius"]
    transverse = mass * (3.0 * radius**2 + length**2) / 12.0
    axial = mass * radius**2 / 2.0
    inertial = ET.SubElement(link, "inertial")
    ET.SubElement(inertial, "origin", xyz=_vec(com), rpy=_vec((0.0, 0.0, 0.0)))
    ET.SubElement(inertial, "mass", value=_fmt(mass))
    ET.SubElement(inertial, "inertia", ixx=_fmt(transverse), ixy=_fmt(0.0), ixz=_fmt(0.0), iyy=_fmt(transverse), iyz=_fmt(0.0), izz=_fmt(axial))


def _add_joint(
    robot: ET.Element,
    name: str,
    joint_type: str,
    parent: str,
    child: str,
    *,
    xyz: Vector = (0.0, 0.0, 0.0),
    rpy: Vector = (0.0, 0.0, 0.0),
    axis: Vector | None = None,
    limits: Vector | None = None,
) -> None:
    """Add a joint with origin ``xyz`` (m) / ``rpy`` (rad) in the parent link frame, ``axis``
    in the child frame and ``limits`` [lower, upper] (m or rad)."""
    joint = ET.SubElement(robot, "joint", name=name, type=joint_type)
    ET.SubElement(joint, "parent", link=parent)
    ET.SubElement(joint, "child", link=child)
    ET.SubElement(joint, "origin", xyz=_vec(xyz), rpy=_vec(rpy))
    if axis is not None:
        ET.SubElement(joint, "axis", xyz=_vec(axis))
    if limits is not None:
        ET.SubElement(joint, "limit", lower=_fmt(limits[0]), upper=_fmt(limits[1]), effort=_fmt(_EFFORT), velocity=_fmt(_VELOCITY))


def _add_platform(robot: ET.Element, params: dict[str, Any], legs: list[_Leg]) -> None:
    """Add the floating platform (a disc) and one massless frame per S centre (per U centre of a
    UPU leg: ``platform_u<i>``, turned as the leg's links at home, for the weld)."""
    platform = params["platform"]
    disc = {"mass": platform["mass"], "length": platform["thickness"], "radius": platform["radius"]}
    _add_link(robot, "platform", disc, com=platform["com"])
    _add_joint(robot, "platform_joint", "floating", "base", "platform")
    for leg in legs:
        if leg.kind == "UPU":
            _add_link(robot, f"platform_u{leg.index}")
            _add_joint(
                robot,
                f"platform_u{leg.index}_joint",
                "fixed",
                "platform",
                f"platform_u{leg.index}",
                xyz=leg.platform_point,
                rpy=_rpy(_lower_link_rotation(leg)),
            )
            continue
        _add_link(robot, f"platform_s{leg.index}")
        _add_joint(robot, f"platform_s{leg.index}_joint", "fixed", "platform", f"platform_s{leg.index}", xyz=leg.platform_point)


def _add_leg(robot: ET.Element, params: dict[str, Any], leg: _Leg) -> None:
    """Add a UPS (U = two revolutes and a cross) or RPS leg up to its upper link; a UPU leg
    also gets its platform U (axis a2, a massless cross, axis a1, a massless tip link)."""
    i = leg.index
    rpy = _rpy(_lower_link_rotation(leg))
    if leg.kind in ("UPS", "UPU"):
        _add_link(robot, f"leg{i}_cross")
        _add_joint(robot, f"leg{i}_u1", "revolute", "base", f"leg{i}_cross", xyz=leg.base_point, axis=leg.tangent, limits=_REVOLUTE_LIMITS)
        _add_joint(robot, f"leg{i}_u2", "revolute", f"leg{i}_cross", f"leg{i}_lower", rpy=rpy, axis=(0.0, 1.0, 0.0), limits=_REVOLUTE_LIMITS)
    else:
        _add_joint(robot, f"leg{i}_r", "revolute", "base", f"leg{i}_lower", xyz=leg.base_point, rpy=rpy, axis=(1.0, 0.0, 0.0), limits=_REVOLUTE_LIMITS)
    lower, upper = params["lower_link"], params["upper_link"]
    _add_link(robot, f"leg{i}_lower", lower, com=(0.0, 0.0, lower["com_from_base_joint"]))
    _add_joint(robot, f"leg{i}_p", "prismatic", f"leg{i}_lower", f"leg{i}_upper", axis=(0.0, 0.0, 1.0), limits=params["stroke"])
    _add_link(robot, f"leg{i}_upper", upper, com=(0.0, 0.0, -upper["com_from_platform_joint"]))
    if leg.kind == "UPU":  # leg frames: x = a1, y = a2 (docstring of _lower_link_rotation)
        _add_link(robot, f"leg{i}_cross2")
        _add_joint(robot, f"leg{i}_u3", "revolute", f"leg{i}_upper", f"leg{i}_cross2", axis=(0.0, 1.0, 0.0), limits=_REVOLUTE_LIMITS)
        _add_link(robot, f"leg{i}_tip")
        _add_joint(robot, f"leg{i}_u4", "revolute", f"leg{i}_cross2", f"leg{i}_tip", axis=(1.0, 0.0, 0.0), limits=_REVOLUTE_LIMITS)


def _add_pu_chain(robot: ET.Element, params: dict[str, Any]) -> None:
    """Add the tricept passive PU chain (leg 4): fixed guide, slider, U to the platform."""
    chain = params["passive_chain"]
    guide, slider = chain["guide_link"], chain["slider_link"]
    _add_link(robot, "leg4_guide", guide, com=(0.0, 0.0, guide["length"] / 2.0))
    _add_joint(robot, "leg4_guide_joint", "fixed", "base", "leg4_guide")
    _add_link(robot, "leg4_slider", slider, com=(0.0, 0.0, -slider["com_below_U"]))
    _add_joint(robot, "leg4_p", "prismatic", "leg4_guide", "leg4_slider", axis=(0.0, 0.0, 1.0), limits=chain["stroke"])
    _add_link(robot, "leg4_cross")
    _add_joint(robot, "leg4_u1", "revolute", "leg4_slider", "leg4_cross", axis=chain["U_axes"]["first"], limits=_REVOLUTE_LIMITS)
    _add_link(robot, "leg4_tip")
    _add_joint(robot, "leg4_u2", "revolute", "leg4_cross", "leg4_tip", axis=chain["U_axes"]["second"], limits=_REVOLUTE_LIMITS)


def _urdf(name: str, params: dict[str, Any], legs: list[_Leg]) -> str:
    """URDF text of the open tree."""
    robot = ET.Element("robot", name=name)
    _add_link(robot, "base")
    _add_platform(robot, params, legs)
    for leg in legs:
        _add_leg(robot, params, leg)
    if "PU" in _chain_kinds(params):
        _add_pu_chain(robot, params)
    ET.indent(robot)
    return '<?xml version="1.0"?>\n' + ET.tostring(robot, encoding="unicode") + "\n"


# --- spec --------------------------------------------------------------------------------


def _first_joint(leg: _Leg) -> str:
    """Name of the leg's base joint (the U's first revolute or the R)."""
    return f"leg{leg.index}_r" if leg.kind == "RPS" else f"leg{leg.index}_u1"


def _chain(leg: _Leg) -> dict[str, Any]:
    """Spec entry of a UPS, UPU or RPS chain."""
    i = leg.index
    if leg.kind == "UPU":
        return {
            "name": f"leg{i}",
            "joints": [f"leg{i}_u1", f"leg{i}_u2", f"leg{i}_p", f"leg{i}_u3", f"leg{i}_u4"],
            "actuated": [f"leg{i}_p"],
            "closure": {"type": "weld", "chain_frame": f"leg{i}_tip", "platform_frame": f"platform_u{i}"},
        }
    joints = [f"leg{i}_u1", f"leg{i}_u2"] if leg.kind == "UPS" else [f"leg{i}_r"]
    return {
        "name": f"leg{i}",
        "joints": joints + [f"leg{i}_p"],
        "actuated": [f"leg{i}_p"],
        "closure": {"type": "point", "chain_frame": f"leg{i}_upper", "platform_frame": f"platform_s{i}"},
    }


def _pu_chain() -> dict[str, Any]:
    """Spec entry of the tricept passive PU chain; ``leg4_guide`` is fixed to the base."""
    return {
        "name": "leg4",
        "joints": ["leg4_p", "leg4_u1", "leg4_u2"],
        "actuated": [],
        "closure": {"type": "weld", "chain_frame": "leg4_tip", "platform_frame": "platform"},
    }


def _gains(source: dict[str, Any], clearance: float) -> dict[str, float]:
    """Stiffness, damping and clearance of a wrench, as floats (SI)."""
    return {"stiffness": float(source["stiffness"]), "damping": float(source["damping"]), "clearance": float(clearance)}


def _actuation_wrench(leg: _Leg, gains: dict[str, float]) -> dict[str, Any]:
    """Locked-actuator force along the leg axis through the S centre."""
    i = leg.index
    return {
        "name": f"leg{i}_actuation",
        "chain": f"leg{i}",
        "kind": "actuation",
        "type": "force",
        "joint": f"leg{i}_p",
        "direction": {"from": _first_joint(leg), "to": f"leg{i}_upper"},
        "point": f"leg{i}_upper",
        **gains,
    }


def _rps_constraint_wrench(leg: _Leg, gains: dict[str, float]) -> dict[str, Any]:
    """RPS constraint force along the R axis through the S centre."""
    i = leg.index
    return {
        "name": f"leg{i}_constraint",
        "chain": f"leg{i}",
        "kind": "constraint",
        "type": "force",
        "direction": {"along_joint": f"leg{i}_r"},
        "point": f"leg{i}_upper",
        "link": f"leg{i}_upper",
        **gains,
    }


def _upu_constraint_wrench(leg: _Leg, gains: dict[str, float]) -> dict[str, Any]:
    """UPU constraint couple normal to both U axes (along the leg at home), on the tip link;
    its virtual revolute passes through the platform U centre (the closure frame)."""
    i = leg.index
    return {
        "name": f"leg{i}_couple",
        "chain": f"leg{i}",
        "kind": "constraint",
        "type": "torque",
        "direction": {"normal_to": [f"leg{i}_u1", f"leg{i}_u2"]},
        "link": f"leg{i}_tip",
        **gains,
    }


def _leg_wrenches(params: dict[str, Any], legs: list[_Leg]) -> list[dict[str, Any]]:
    """Wrenches from ``wrenches_per_leg``: actuation per leg, then constraint_R for RPS legs,
    constraint_couple for UPU legs."""
    per_leg = params["wrenches_per_leg"]
    wrenches = []
    for leg in legs:
        actuation = per_leg["actuation"]
        wrenches.append(_actuation_wrench(leg, _gains(actuation, actuation["clearance"])))
        if leg.kind == "RPS":
            constraint = per_leg["constraint_R"]
            gains = _gains(constraint, constraint["clearance"])
            wrenches.append(_rps_constraint_wrench(leg, gains))
        if leg.kind == "UPU":
            constraint = per_leg["constraint_couple"]
            wrenches.append(_upu_constraint_wrench(leg, _gains(constraint, constraint["clearance"])))
    return wrenches


def _pu_constraint_wrenches() -> list[dict[str, Any]]:
    """Tricept PU chain (leg 4) constraint wrenches k4..k6, without gains.

    Both forces pass through the U centre, the origin of joint frame ``leg4_u1``. The paper
    puts k5 along the U's second axis and k6 about the P axis; those are reciprocal to the
    chain only at home (once U1 turns, the second axis leaves the horizontal plane). The
    wrenches here equal the paper's at home and stay reciprocal everywhere: k5 is the
    horizontal force normal to P and U1, k6 the torque about the common normal of U1 and U2.
    """
    common = {"chain": "leg4", "kind": "constraint"}
    return [
        {"name": "leg4_force_u1", **common, "type": "force", "direction": {"along_joint": "leg4_u1"}, "point": "leg4_u1", "link": "leg4_slider"},
        {"name": "leg4_force_u2", **common, "type": "force", "direction": {"normal_to": ["leg4_p", "leg4_u1"]}, "point": "leg4_u1", "link": "leg4_slider"},
        {"name": "leg4_torque_p", **common, "type": "torque", "direction": {"normal_to": ["leg4_u1", "leg4_u2"]}, "link": "leg4_slider"},
    ]


def _tricept_wrenches(params: dict[str, Any], legs: list[_Leg]) -> list[dict[str, Any]]:
    """Wrenches k1..k6 from the yaml's ``wrenches`` list: actuation entries, then the PU ones
    in the yaml's order (force along U axis 1, force along U axis 2, torque about P)."""
    clearance = params["clearance_each_wrench"]
    legs_by_chain = {leg.index: leg for leg in legs}
    entries = params["wrenches"]
    wrenches = [_actuation_wrench(legs_by_chain[e["chain"]], _gains(e, clearance)) for e in entries if e["kind"] == "actuation"]
    constraints = [e for e in entries if e["kind"] != "actuation"]
    wrenches += [{**wrench, **_gains(entry, clearance)} for wrench, entry in zip(_pu_constraint_wrenches(), constraints, strict=True)]
    return wrenches


def _workspace(name: str, params: dict[str, Any]) -> dict[str, list[float]]:
    """Workspace box: coordinate name -> [lower, upper] (m, rad)."""
    if name == "tricept":
        half_side = params["workspace"]["side"] / 2.0
        height = params["workspace"]["tool_height"]
        bounds = {"tool_x": (0.0, half_side), "tool_y": (0.0, half_side), "tool_z": (height, _TRICEPT_TOOL_Z_HALF_WIDTH)}
    else:
        home = {"z": params["home_height"]} if "home_height" in params else {}
        bounds = {coordinate: (home.get(coordinate, 0.0), half_width) for coordinate, half_width in _WORKSPACE_HALF_WIDTHS[name].items()}
    # Rounded so that e.g. 0.7 - 0.05 is written as 0.65, not 0.6499999999999999.
    return {coordinate: [round(centre - half, 12), round(centre + half, 12)] for coordinate, (centre, half) in bounds.items()}


def _independent_coordinates(name: str) -> list[str] | None:
    """A fresh copy of the robot's independent coordinates (``None``: 6 DOF)."""
    coordinates = _INDEPENDENT_COORDINATES[name]
    return None if coordinates is None else list(coordinates)


def _spec(name: str, params: dict[str, Any], legs: list[_Leg]) -> dict[str, Any]:
    """Loop-closure and vibration spec (``docs/robot_format.md``)."""
    spec: dict[str, Any] = {
        "name": name,
        "description": _DESCRIPTIONS[name],
        "urdf": f"{name}.urdf",
        "platform": "platform",
        "home_pose": {"position": [0.0, 0.0, float(params["home_height"])], "rpy": [0.0, 0.0, 0.0]},
        "independent_coordinates": _independent_coordinates(name),
    }
    if "tool_point" in params:
        spec["tool_point"] = [float(v) for v in params["tool_point"]]
    spec["workspace"] = _workspace(name, params)
    chains = [_chain(leg) for leg in legs]
    if "PU" in _chain_kinds(params):
        spec["chains"] = chains + [_pu_chain()]
        spec["wrenches"] = _tricept_wrenches(params, legs)
    else:
        spec["chains"] = chains
        spec["wrenches"] = _leg_wrenches(params, legs)
    return spec


# --- 3-RRR robots (planar and spherical) ---------------------------------------------------


@dataclass(frozen=True)
class _RRRChain:
    """One RRR chain at the home pose (world, m): joint centres A (actuated, on the base), B
    (elbow), C (on the platform) and the unit joint axes a1, a2, a3."""

    index: int  # chain number, 1-based
    points: tuple[np.ndarray, np.ndarray, np.ndarray]
    axes: tuple[np.ndarray, np.ndarray, np.ndarray]


def _rrr_origin(params: dict[str, Any]) -> np.ndarray:
    """Platform frame origin at home: the plane's centre (planar) or the centre O (spherical)."""
    height = params["plane_height"] if "plane_height" in params else params["centre_height"]
    return np.array([0.0, 0.0, float(height)])


def _cube_corner_axis(angle_deg: float) -> np.ndarray:
    """``e = -z / sqrt(3) + sqrt(2/3) (cos phi, sin phi, 0)``: three of them at 120 deg apart
    are an orthonormal frame pointing down and out."""
    return np.array([0.0, 0.0, -1.0 / math.sqrt(3.0)]) + math.sqrt(2.0 / 3.0) * _circle_point(1.0, angle_deg)


def _rrr_chains(name: str, params: dict[str, Any]) -> list[_RRRChain]:
    """Geometry of the three RRR chains at home (conventions in ``benchmark_parameters.yaml``)."""
    origin = _rrr_origin(params)
    chains = []
    if name == "rrr3_planar":
        z = np.array([0.0, 0.0, 1.0])
        l1, l2 = params["proximal_length"], params["distal_length"]
        for index, (base_angle, platform_angle) in enumerate(zip(params["base_angles"], params["platform_angles"], strict=True), start=1):
            A = origin + _circle_point(params["base_radius"], base_angle)
            C = origin + _circle_point(params["platform_radius"], platform_angle)
            span = _norm(C - A)
            along = (span**2 + l1**2 - l2**2) / (2.0 * span)  # elbow: distance along A -> C
            height = math.sqrt(l1**2 - along**2)
            side = _unit(np.cross(z, C - A))  # counter-clockwise normal of A -> C
            if params["elbow"] != "counterclockwise":
                side = -side
            B = A + along * _unit(C - A) + height * side
            chains.append(_RRRChain(index, (A, B, C), (z, z, z)))
        return chains
    e = [_cube_corner_axis(angle) for angle in params["axis_angles"]]
    for k in range(3):
        u, w, v = e[k], e[(k + 1) % 3], e[(k + 2) % 3]
        points = (origin + params["motor_radius"] * u, origin - params["elbow_radius"] * w, origin - params["platform_joint_radius"] * v)
        chains.append(_RRRChain(k + 1, points, (u, w, v)))
    return chains


def _rod_frame(start: np.ndarray, end: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """Rotation of a rod link's frame: z along the rod, y the part of the joint ``axis``
    normal to it, x = y x z (a planar chain's frames then have no roll-pitch-yaw gimbal lock)."""
    z = _unit(end - start)
    y = _unit(axis - _dot(axis, z) * z)
    return np.column_stack([np.cross(y, z), y, z])


def _rrr_urdf(name: str, params: dict[str, Any], chains: list[_RRRChain]) -> str:
    """URDF of a 3-RRR: per chain a proximal rod (child of the actuated r1), a distal rod
    (child of r2) and a massless tip (child of r3, world-aligned at home, welded to the
    platform frame ``platform_c<i>``). Every joint is at zero at home."""
    robot = ET.Element("robot", name=name)
    _add_link(robot, "base")
    platform = params["platform"]
    _add_link(robot, "platform", {"mass": platform["mass"], "length": platform["thickness"], "radius": platform["radius"]}, com=platform["com"])
    _add_joint(robot, "platform_joint", "floating", "base", "platform")
    origin = _rrr_origin(params)
    for chain in chains:
        i = chain.index
        _add_link(robot, f"platform_c{i}")
        _add_joint(robot, f"platform_c{i}_joint", "fixed", "platform", f"platform_c{i}", xyz=chain.points[2] - origin)
    for chain in chains:
        i = chain.index
        A, B, C = chain.points
        frames = [_rod_frame(A, B, chain.axes[0]), _rod_frame(B, C, chain.axes[1]), np.eye(3)]
        rods = [{**params["proximal_link"], "length": _norm(B - A)}, {**params["distal_link"], "length": _norm(C - B)}, None]
        links = [f"leg{i}_proximal", f"leg{i}_distal", f"leg{i}_tip"]
        parent, parent_rotation, parent_point = "base", np.eye(3), np.zeros(3)
        for k in range(3):
            rotation, point = frames[k], chain.points[k]
            rod = rods[k]
            _add_link(robot, links[k], rod, com=(0.0, 0.0, rod["length"] / 2.0) if rod else (0.0, 0.0, 0.0))
            _add_joint(
                robot,
                f"leg{i}_r{k + 1}",
                "revolute",
                parent,
                links[k],
                xyz=_times(parent_rotation.T, point - parent_point),
                rpy=_rpy(_times(parent_rotation.T, rotation)),
                axis=_times(rotation.T, chain.axes[k]),
                limits=_REVOLUTE_LIMITS,
            )
            parent, parent_rotation, parent_point = links[k], rotation, point
    ET.indent(robot)
    return '<?xml version="1.0"?>\n' + ET.tostring(robot, encoding="unicode") + "\n"


def _rrr_wrenches(name: str, params: dict[str, Any], chain: _RRRChain) -> list[dict[str, Any]]:
    """Actuation and all constraint wrenches of one RRR chain (its reciprocal system).

    The locked motor is a spring on the actuated revolute (``type: joint``): a couple about the
    motor axis would not stay reciprocal to the chain off home, and a couple normal to the
    other two axes (reciprocal everywhere) would put the compliant model's spring about that
    normal instead of the motor axis. Planar: a force along z through C and couples along and
    across the distal link. Spherical: three forces through the centre (the platform frame
    origin) along the distal link's frame axes. Every constraint wrench acts on the distal link.
    """
    i = chain.index
    per_chain = params["wrenches_per_chain"]
    n = f"leg{i}"

    def gains(key: str) -> dict[str, float]:
        return _gains(per_chain[key], per_chain[key]["clearance"])

    constraint = {"chain": n, "kind": "constraint"}
    if name == "rrr3_planar":
        actuation = {"name": f"{n}_actuation", "chain": n, "kind": "actuation", "type": "joint", "joint": f"{n}_r1", **gains("actuation")}
        return [
            actuation,
            {
                "name": f"{n}_force_z",
                **constraint,
                "type": "force",
                "direction": {"along_joint": f"{n}_r3"},
                "point": f"{n}_r3",
                "link": f"{n}_distal",
                **gains("constraint_force_z"),
            },
            {
                "name": f"{n}_couple_along",
                **constraint,
                "type": "torque",
                "direction": {"vector": [0.0, 0.0, 1.0], "frame": f"{n}_distal"},
                "link": f"{n}_distal",
                **gains("constraint_couple_along_link"),
            },
            {
                "name": f"{n}_couple_across",
                **constraint,
                "type": "torque",
                "direction": {"vector": [1.0, 0.0, 0.0], "frame": f"{n}_distal"},
                "link": f"{n}_distal",
                **gains("constraint_couple_across_link"),
            },
        ]
    actuation = {"name": f"{n}_actuation", "chain": n, "kind": "actuation", "type": "joint", "joint": f"{n}_r1", **gains("actuation")}
    forces = [
        {
            "name": f"{n}_force_{axis}",
            **constraint,
            "type": "force",
            "direction": {"vector": vector, "frame": f"{n}_distal"},
            "point": "platform",
            "link": f"{n}_distal",
            **gains("constraint_forces"),
        }
        for axis, vector in zip("xyz", ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]))
    ]
    return [actuation, *forces]


def _rrr_spec(name: str, params: dict[str, Any], chains: list[_RRRChain]) -> dict[str, Any]:
    """Spec of a 3-RRR: weld closures of the tips on the platform, 12 wrenches."""
    origin = _rrr_origin(params)
    spec: dict[str, Any] = {
        "name": name,
        "description": _DESCRIPTIONS[name],
        "urdf": f"{name}.urdf",
        "platform": "platform",
        "home_pose": {"position": [float(v) for v in origin], "rpy": [0.0, 0.0, 0.0]},
        "independent_coordinates": _independent_coordinates(name),
        "workspace": _workspace(name, params),
        "chains": [
            {
                "name": f"leg{c.index}",
                "joints": [f"leg{c.index}_r{k}" for k in (1, 2, 3)],
                "actuated": [f"leg{c.index}_r1"],
                "closure": {"type": "weld", "chain_frame": f"leg{c.index}_tip", "platform_frame": f"platform_c{c.index}"},
            }
            for c in chains
        ],
        "wrenches": [w for c in chains for w in _rrr_wrenches(name, params, c)],
    }
    return spec


# --- Delta (parallelograms closing through the platform) -----------------------------------


def _add_mass_link(robot: ET.Element, name: str, mass: float, com: Vector, inertia: np.ndarray) -> None:
    """A link with mass ``mass`` at ``com`` (link frame) and ``inertia`` about it (link axes)."""
    link = ET.SubElement(robot, "link", name=name)
    inertial = ET.SubElement(link, "inertial")
    ET.SubElement(inertial, "origin", xyz=_vec(com), rpy=_vec((0.0, 0.0, 0.0)))
    ET.SubElement(inertial, "mass", value=_fmt(mass))
    ET.SubElement(
        inertial,
        "inertia",
        ixx=_fmt(inertia[0, 0]),
        ixy=_fmt(inertia[0, 1]),
        ixz=_fmt(inertia[0, 2]),
        iyy=_fmt(inertia[1, 1]),
        iyz=_fmt(inertia[1, 2]),
        izz=_fmt(inertia[2, 2]),
    )


def _delta_geometry(params: dict[str, Any]) -> tuple[list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]], np.ndarray]:
    """Per leg (a, B, E, P, r) at home, world: motor axis, motor point, elbow, platform pair
    centre, unit rod direction; and the platform origin (below the base)."""
    angle = math.radians(params["arm_angle_deg"])
    c, s = math.cos(angle), math.sin(angle)
    arm, rod = params["arm_length"], params["rod_length"]
    reach = params["platform_radius"] - params["base_radius"] - arm * c
    origin = np.array([0.0, 0.0, arm * s - math.sqrt(rod**2 - reach**2)])
    legs = []
    for leg_angle in params["leg_angles"]:
        radial = _circle_point(1.0, leg_angle)
        B = params["base_radius"] * radial
        E = B + arm * (c * radial + s * np.array([0.0, 0.0, 1.0]))
        P = origin + params["platform_radius"] * radial
        legs.append((_tangent(leg_angle), B, E, P, _unit(P - E)))
    return legs, origin


def _delta(params: dict[str, Any]) -> GeneratedRobot:
    """Clavel's Delta: per leg the motor revolute and arm, then two rods (U at the elbow, S at
    the platform: two point closures). Wrenches: the motor (``type: joint``) and the couple
    along the U's second axis on the arm (the chain's constraint-wrench system)."""
    legs, origin = _delta_geometry(params)
    robot = ET.Element("robot", name="delta")
    _add_link(robot, "base")
    plate = params["platform"]
    _add_mass_link(robot, "platform", plate["mass"], plate["com"], np.diag(plate["inertia_diagonal"]))
    _add_joint(robot, "platform_joint", "floating", "base", "platform")
    half = params["bar_width"] / 2.0
    arm_numbers = params["arm"]
    if params["rods"]["mass"] > 0:
        raise InvalidArgumentError("delta: massive rods are not supported by the builder yet (rods.mass must be 0)")
    chains, wrenches = [], []
    per_leg = params["wrenches_per_leg"]
    for i, (a, B, E, P, r) in enumerate(legs, start=1):
        n = f"leg{i}"
        b = _unit(np.cross(a, r))
        aa = np.outer(a, a)
        inertia = arm_numbers["inertia_about_motor_axis"] * (aa + arm_numbers["transverse_inertia_ratio"] * (np.eye(3) - aa))
        _add_mass_link(robot, f"{n}_arm", arm_numbers["elbow_mass"], E - B, inertia)
        _add_joint(robot, f"{n}_r", "revolute", "base", f"{n}_arm", xyz=B, axis=a, limits=_REVOLUTE_LIMITS)
        _add_link(robot, f"{n}_elbow")
        _add_joint(robot, f"{n}_elbow_joint", "fixed", f"{n}_arm", f"{n}_elbow", xyz=E - B)
        joints, closures = [f"{n}_r"], []
        for side, sign in (("a", 1.0), ("b", -1.0)):
            Es, Ps = E + sign * half * a, P + sign * half * a
            _add_link(robot, f"{n}_{side}_cross")
            _add_joint(robot, f"{n}_{side}_u1", "revolute", f"{n}_arm", f"{n}_{side}_cross", xyz=Es - B, axis=a, limits=_REVOLUTE_LIMITS)
            _add_link(robot, f"{n}_rod_{side}")
            _add_joint(robot, f"{n}_{side}_u2", "revolute", f"{n}_{side}_cross", f"{n}_rod_{side}", axis=b, limits=_REVOLUTE_LIMITS)
            _add_link(robot, f"{n}_{side}_s")
            _add_joint(robot, f"{n}_{side}_s_joint", "fixed", f"{n}_rod_{side}", f"{n}_{side}_s", xyz=Ps - Es)
            _add_link(robot, f"platform_{n}_{side}")
            _add_joint(robot, f"platform_{n}_{side}_joint", "fixed", "platform", f"platform_{n}_{side}", xyz=Ps - origin)
            joints += [f"{n}_{side}_u1", f"{n}_{side}_u2"]
            closures.append({"type": "point", "chain_frame": f"{n}_{side}_s", "platform_frame": f"platform_{n}_{side}"})
        chains.append({"name": n, "joints": joints, "actuated": [f"{n}_r"], "closures": closures})
        actuation, couple = per_leg["actuation"], per_leg["constraint_couple"]
        wrenches.append(
            {"name": f"{n}_motor", "chain": n, "kind": "actuation", "type": "joint", "joint": f"{n}_r", **_gains(actuation, actuation["clearance"])}
        )
        wrenches.append(
            {
                "name": f"{n}_couple_b",
                "chain": n,
                "kind": "constraint",
                "type": "torque",
                "direction": {"along_joint": f"{n}_a_u2"},
                "point": f"{n}_elbow",
                "link": f"{n}_arm",
                **_gains(couple, couple["clearance"]),
            }
        )
    ET.indent(robot)
    urdf = '<?xml version="1.0"?>\n' + ET.tostring(robot, encoding="unicode") + "\n"
    home = {"x": 0.0, "y": 0.0, "z": float(origin[2])}
    workspace = {k: [round(home[k] - h, 12), round(home[k] + h, 12)] for k, h in _WORKSPACE_HALF_WIDTHS["delta"].items()}
    spec = {
        "name": "delta",
        "description": _DESCRIPTIONS["delta"],
        "urdf": "delta.urdf",
        "platform": "platform",
        "home_pose": {"position": [float(v) for v in origin], "rpy": [0.0, 0.0, 0.0]},
        "independent_coordinates": _independent_coordinates("delta"),
        "workspace": workspace,
        "chains": chains,
        "wrenches": wrenches,
    }
    return GeneratedRobot(name="delta", urdf_xml=urdf, spec=spec)


if __name__ == "__main__":
    main()
