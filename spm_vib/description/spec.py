"""The loop-closure and vibration spec of a robot (docs/robot_format.md), as frozen dataclasses.

:func:`parse_spec` validates a YAML mapping field by field: names, types, counts and values
that do not need the URDF. Names that refer to the URDF (joints, frames, links) are resolved
and checked against the Pinocchio model in :mod:`spm_vib.description.mechanism`.

Keys are strict: every key of a mapping must be one the parser reads for that mapping (a key
it does not read is an :class:`~spm_vib.base.errors.UnknownKeyError` suggesting the nearest valid
key, so a typo such as ``clearence`` cannot silently leave a default in place). The accepted
keys are exactly those read: :class:`_Fields` records each key it is asked for. Stiffness and
damping must be plausible (:mod:`spm_vib.description.plausibility`). Files are read by
:mod:`spm_vib.description.yaml_loader` (size, depth, alias and duplicate-key limits).
"""

from __future__ import annotations

import difflib
import math
import reprlib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal, overload

import numpy as np

from ..base.errors import DescriptionError, UnknownKeyError
from ..base.pose import COORDINATE_NAMES, Pose
from .parameter_paths import apply_parameters
from .plausibility import check_wrench_numbers
from .yaml_loader import load_yaml_file

__all__ = [
    "SPEC_KEYS",
    "ChainSpec",
    "ClosureSpec",
    "DirectionSpec",
    "RobotSpec",
    "WrenchSpec",
    "load_spec_file",
    "parse_spec",
]

CLOSURE_TYPES = ("point", "weld", "revolute")
WRENCH_KINDS = ("actuation", "constraint")
WRENCH_TYPES = ("force", "torque", "joint")

#: Every key a spec mapping can hold, per kind of mapping (for messages and docs: which keys a
#: given mapping accepts is what the parser reads for it, e.g. ``joint`` only on actuation
#: wrenches). ``characteristic_length`` and a torque's ``point`` are read by newer parsers.
SPEC_KEYS: dict[str, tuple[str, ...]] = {
    "top level": (
        "name",
        "description",
        "urdf",
        "platform",
        "home_pose",
        "independent_coordinates",
        "tool_point",
        "workspace",
        "initial_joint_positions",
        "chains",
        "wrenches",
        "characteristic_length",
    ),
    "home_pose": ("position", "rpy"),
    "chain": ("name", "joints", "actuated", "closure", "closures"),
    "closure": ("type", "chain_frame", "platform_frame", "link_frame"),
    "wrench": ("name", "chain", "kind", "type", "joint", "direction", "point", "link", "stiffness", "damping", "clearance"),
    "direction": ("along_joint", "from", "to", "normal_to", "normal_to_plane", "vector", "frame"),
}
#: Mapping kind of a key's value (``None``: a mapping whose keys are names the user picks).
_KIND_OF: dict[str, str | None] = {
    "chains": "chain",
    "wrenches": "wrench",
    "closure": "closure",
    "closures": "closure",
    "direction": "direction",
    "home_pose": "home_pose",
    "workspace": None,
    "initial_joint_positions": None,
}
#: Longest name or text field accepted (characters).
MAX_TEXT_CHARS = 10_000

_repr = reprlib.Repr()
_repr.maxstring, _repr.maxother, _repr.maxlist, _repr.maxdict, _repr.maxlevel = 60, 60, 8, 6, 3


def _show(value: Any) -> str:
    """A short ``repr`` of a user's value for a message (long strings and lists abridged, at most
    100 characters)."""
    text = _repr.repr(value)
    return text if len(text) <= 100 else text[:97] + "..."


def _key_text(key: Any) -> str:
    text = str(key)
    return text if len(text) <= 60 else text[:57] + "..."


@dataclass(frozen=True)
class ClosureSpec:
    """A loop closure between a frame on a chain link and a frame on the platform
    (``platform_frame``) or on another link of the same chain (``link_frame``, e.g. a
    parallelogram): ``point`` (a spherical joint: the origins coincide), ``weld`` (the frames
    coincide) or ``revolute`` (the origins and the z axes coincide)."""

    type: str
    chain_frame: str
    platform_frame: str | None = None
    link_frame: str | None = None
    field: str = "closure"  # where it was given in its chain (for messages)

    @property
    def other_frame(self) -> str:
        frame = self.platform_frame if self.platform_frame is not None else self.link_frame
        assert frame is not None, "a closure has a platform_frame or a link_frame (_parse_closure requires one)"
        return frame


@dataclass(frozen=True)
class ChainSpec:
    """A chain: a sub-mechanism from the base to the platform. Its joints form a branch of the
    URDF tree from the base (a serial chain, or a sub-tree for a chain with internal loops),
    listed parents first; its closures close it on the platform (at least one) and on itself."""

    name: str
    joints: tuple[str, ...]
    actuated: tuple[str, ...]
    closures: tuple[ClosureSpec, ...]


@dataclass(frozen=True)
class DirectionSpec:
    """A wrench direction (empty for a ``joint`` wrench), one of:

    - ``along_joint``: the axis of a revolute or prismatic joint;
    - ``from_frame``, ``to_frame``: the unit vector between two frames' origins;
    - ``normal_to``: ``unit(a1 x a2)`` of two joints' axes;
    - ``normal_to_plane``: the normal ``unit((p2 - p1) x (p3 - p1))`` of the plane through three
      frames' origins;
    - ``vector`` in ``frame``: a fixed vector given in a frame's axes (it turns with that frame).
    """

    along_joint: str | None = None
    from_frame: str | None = None
    to_frame: str | None = None
    normal_to: tuple[str, str] | None = None
    normal_to_plane: tuple[str, str, str] | None = None
    vector: tuple[float, float, float] | None = None
    frame: str | None = None


@dataclass(frozen=True)
class WrenchSpec:
    """One wrench of the overall vibration model (paper Eq. 27-38).

    Attributes:
        stiffness: N/m (force) or N m/rad (torque).
        damping: N s/m or N m s/rad.
        clearance: equivalent gap, m or rad.
        point: forces: a frame on the force's line. Torques (optional): a frame on the axis of
            the compliant model's virtual revolute joint (default: the origin of the joint
            that follows the wrench's link, or of the actuated joint).
        link: constraint wrenches: the chain link the wrench acts on; its compliance sits
            right after that link (physics, not bookkeeping: see docs/method.md).
    """

    name: str
    chain: str
    kind: str
    type: str
    direction: DirectionSpec
    stiffness: float
    damping: float
    clearance: float
    joint: str | None = None
    point: str | None = None
    link: str | None = None


@dataclass(frozen=True)
class RobotSpec:
    """A robot's spec. ``source`` is the file it came from (for messages); ``urdf_path`` is
    resolved relative to it."""

    source: str
    name: str
    urdf: str
    platform: str
    home_pose: Pose
    chains: tuple[ChainSpec, ...]
    wrenches: tuple[WrenchSpec, ...]
    independent_coordinates: tuple[str, ...] | None = None
    tool_point: np.ndarray = field(default_factory=lambda: np.zeros(3))
    workspace: Mapping[str, tuple[float, float]] | None = None
    description: str = ""
    initial_joint_positions: Mapping[str, float] | None = None
    characteristic_length: float | None = None
    assembly_mode: Mapping[str, float] | None = None

    @property
    def urdf_path(self) -> Path:
        return Path(self.source).parent / self.urdf

    @property
    def dof(self) -> int:
        """Degrees of freedom of the platform."""
        return 6 if self.independent_coordinates is None else len(self.independent_coordinates)


class _Fields:
    """Reads typed fields of one YAML mapping, raising a DescriptionError naming the field.

    Every key asked for is recorded in ``read``; :meth:`check_keys` then rejects the keys of the
    mapping that were never asked for. ``kind`` is a key of :data:`SPEC_KEYS`, or ``None`` for a
    mapping of user-chosen names (never checked). Mappings made by :meth:`sub` and :meth:`item`
    share ``registry`` with their parent, so the top level can check them all.
    """

    def __init__(self, source: str, path: str, data: Any, kind: str | None = "top level", registry: list[_Fields] | None = None) -> None:
        if not isinstance(data, Mapping):
            raise DescriptionError(source, path or "<top level>", f"must be a mapping, got {type(data).__name__}")
        self.source, self.path, self.data, self.kind = source, path, data, kind
        self.read: set[Any] = set()
        self.registry = registry if registry is not None else []
        self.registry.append(self)

    def where(self, key: Any) -> str:
        key = _key_text(key)
        return f"{self.path}.{key}" if self.path else key

    def _unread(self) -> list[Any]:
        return [key for key in self.data if key not in self.read]

    def check_keys(self) -> None:
        """Raise :class:`UnknownKeyError` for the first key of the mapping never read."""
        if self.kind is None:
            return
        family = SPEC_KEYS[self.kind]
        for key in self._unread():
            if key in family:
                used = ", ".join(str(k) for k in self.data if k in self.read) or "none"
                raise UnknownKeyError(
                    self.source, self.where(key), f"is not used in this {self.kind} (its other keys: {used}); remove it or check the {self.kind}'s type"
                )
            close = difflib.get_close_matches(str(key), family, n=1, cutoff=0.6)
            hint = f"did you mean {close[0]!r}? " if close else ""
            raise UnknownKeyError(self.source, self.where(key), f"unknown key; {hint}valid keys of a {self.kind}: {', '.join(family)}")

    def has(self, key: str) -> bool:
        self.read.add(key)
        return self.data.get(key) is not None

    def fail(self, key: str, problem: str) -> DescriptionError:
        """An error at ``key``; if the key is absent and the mapping holds a key no mapping of
        this kind reads that looks like it, the message names that key as a likely typo."""
        if key not in self.data:
            valid = SPEC_KEYS.get(self.kind, ()) if self.kind is not None else ()
            strangers = [str(k) for k in self._unread() if k not in valid]
            typo = difflib.get_close_matches(str(key), strangers, n=1, cutoff=0.6)
            if typo:
                problem += f" (the mapping has {typo[0]!r}: a typo?)"
        return DescriptionError(self.source, self.where(key), problem)

    def raw(self, key: str) -> Any:
        self.read.add(key)
        if key not in self.data:
            raise self.fail(key, "is missing")
        return self.data[key]

    @overload
    def text(self, key: str, optional: Literal[False] = False) -> str: ...
    @overload
    def text(self, key: str, optional: bool) -> str | None: ...
    def text(self, key: str, optional: bool = False) -> str | None:
        if optional and not self.has(key):
            return None
        value = self.raw(key)
        if not isinstance(value, str) or not value:
            raise self.fail(key, f"must be a non-empty string, got {_show(value)}")
        _check_text(self, key, value)
        return value

    def number(self, key: str, minimum: float | None = None, strict: bool = False, default: float | None = None) -> float:
        if default is not None and not self.has(key):
            return default
        value = self.raw(key)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.fail(key, f"must be a number, got {_show(value)}")
        try:
            value = float(value)
        except OverflowError:  # a YAML integer beyond the float range
            raise self.fail(key, f"must be finite, got an integer of {len(str(abs(value)))} digits") from None
        if not math.isfinite(value):
            raise self.fail(key, f"must be finite, got {value!r}")
        if minimum is not None and (value <= minimum if strict else value < minimum):
            relation = ">" if strict else ">="
            raise self.fail(key, f"must be {relation} {minimum:g}, got {value:g}")
        return value

    def vector(self, key: str, size: int, default: np.ndarray | None = None) -> np.ndarray:
        if default is not None and not self.has(key):
            return default
        value = self.raw(key)
        if not isinstance(value, (list, tuple, np.ndarray)) or len(value) != size:
            raise self.fail(key, f"must be a list of {size} numbers, got {_show(value)}")
        try:
            array = np.asarray(value)
            if array.dtype.kind not in "iuf":
                raise TypeError
            array = array.astype(float)
        except (TypeError, ValueError, OverflowError):
            raise self.fail(key, f"must be a list of {size} finite numbers, got {_show(value)}") from None
        if array.shape != (size,) or not np.all(np.isfinite(array)):
            raise self.fail(key, f"must be a list of {size} finite numbers, got {_show(value)}")
        return array

    @overload
    def names(self, key: str, optional: Literal[False] = False) -> tuple[str, ...]: ...
    @overload
    def names(self, key: str, optional: bool) -> tuple[str, ...] | None: ...
    def names(self, key: str, optional: bool = False) -> tuple[str, ...] | None:
        if optional and not self.has(key):
            return None
        value = self.raw(key)
        if value is None:
            value = []
        if not isinstance(value, list) or not all(isinstance(v, str) and v for v in value):
            raise self.fail(key, f"must be a list of names, got {_show(value)}")
        for name in value:
            _check_text(self, key, name)
        return tuple(value)

    def choice(self, key: str, valid: tuple[str, ...]) -> str:
        value = self.raw(key)
        if not isinstance(value, str) or value not in valid:
            raise self.fail(key, f"must be one of {', '.join(valid)}, got {_show(value)}")
        return value

    def items(self, key: str) -> list[Any]:
        value = self.raw(key)
        if not isinstance(value, list) or not value:
            raise self.fail(key, "must be a non-empty list")
        return value

    def sub(self, key: str) -> _Fields:
        return _Fields(self.source, self.where(key), self.raw(key), _KIND_OF.get(key), self.registry)

    def item(self, key: str, index: int) -> _Fields:
        return _Fields(self.source, f"{self.where(key)}[{index}]", self.data[key][index], _KIND_OF.get(key), self.registry)


def _check_text(fields: _Fields, key: str, value: str) -> None:
    """A name or text without NUL or other control characters (tab and newline allowed in a
    description), at most :data:`MAX_TEXT_CHARS` characters."""
    if len(value) > MAX_TEXT_CHARS:
        raise fields.fail(key, f"is {len(value)} characters long; at most {MAX_TEXT_CHARS}")
    bad = next((c for c in value if (ord(c) < 32 and c not in "\t\n\r") or ord(c) == 127), None)
    if bad is not None:
        raise fields.fail(key, f"contains the control character U+{ord(bad):04X} (e.g. a NUL byte)")


def _parse_chain(fields: _Fields) -> ChainSpec:
    name = fields.text("name")
    joints = fields.names("joints")
    if not joints:
        raise fields.fail("joints", "must list at least one joint")
    actuated = fields.names("actuated")
    for joint in actuated:
        if joint not in joints:
            raise fields.fail("actuated", f"joint {joint!r} is not in the chain's joints {list(joints)}")
    if fields.has("closure") == fields.has("closures"):
        raise fields.fail("closure", "give either closure: {...} (one closure on the platform) or closures: [...]")
    closures: tuple[ClosureSpec, ...]
    if fields.has("closure"):
        closures = (_parse_closure(fields.sub("closure"), "closure"),)
    else:
        closures = tuple(_parse_closure(fields.item("closures", i), f"closures[{i}]") for i in range(len(fields.items("closures"))))
    if not any(c.platform_frame is not None for c in closures):
        raise fields.fail("closures", "a chain must close on the platform: give at least one closure with a platform_frame")
    return ChainSpec(name=name, joints=joints, actuated=actuated, closures=closures)


def _parse_closure(fields: _Fields, field: str) -> ClosureSpec:
    if fields.has("platform_frame") == fields.has("link_frame"):
        raise DescriptionError(fields.source, fields.path, "a closure joins its chain_frame to one platform_frame or one link_frame (on the same chain)")
    return ClosureSpec(
        type=fields.choice("type", CLOSURE_TYPES),
        chain_frame=fields.text("chain_frame"),
        platform_frame=fields.text("platform_frame", optional=True),
        link_frame=fields.text("link_frame", optional=True),
        field=field,
    )


def _parse_direction(fields: _Fields) -> DirectionSpec:
    if fields.has("along_joint"):
        return DirectionSpec(along_joint=fields.text("along_joint"))
    if fields.has("from") and fields.has("to"):
        return DirectionSpec(from_frame=fields.text("from"), to_frame=fields.text("to"))
    if fields.has("normal_to"):
        joints = fields.names("normal_to")
        if len(joints) != 2:
            raise fields.fail("normal_to", f"must name two joints, got {list(joints)}")
        return DirectionSpec(normal_to=joints)
    if fields.has("normal_to_plane"):
        frames = fields.names("normal_to_plane")
        if len(frames) != 3:
            raise fields.fail("normal_to_plane", f"must name three frames, got {list(frames)}")
        return DirectionSpec(normal_to_plane=frames)
    if fields.has("vector") and fields.has("frame"):
        vector = fields.vector("vector", 3)
        if not np.any(vector):  # any other finite vector gives a direction (it is scaled to unit length)
            raise fields.fail("vector", "must not be zero")
        x, y, z = (float(v) for v in vector)
        return DirectionSpec(vector=(x, y, z), frame=fields.text("frame"))
    raise DescriptionError(
        fields.source,
        fields.path,
        "must be {along_joint: JOINT}, {from: FRAME, to: FRAME}, {normal_to: [JOINT, JOINT]}, "
        "{normal_to_plane: [FRAME, FRAME, FRAME]} or {vector: [X, Y, Z], frame: FRAME}",
    )


def _parse_wrench(fields: _Fields, chains: Mapping[str, ChainSpec]) -> WrenchSpec:
    name = fields.text("name")
    chain = fields.text("chain")
    if chain not in chains:
        raise fields.fail("chain", f"unknown chain {chain!r}; chains: {', '.join(chains)}")
    kind = fields.choice("kind", WRENCH_KINDS)
    wrench_type = fields.choice("type", WRENCH_TYPES)
    if wrench_type == "joint" and kind != "actuation":
        raise fields.fail("type", "type 'joint' (the wrench dual to a locked joint) is for actuation wrenches only")
    joint = fields.text("joint") if kind == "actuation" else None
    if joint is not None and joint not in chains[chain].actuated:
        raise fields.fail("joint", f"{joint!r} is not an actuated joint of chain {chain!r}; actuated: {list(chains[chain].actuated)}")
    return WrenchSpec(
        name=name,
        chain=chain,
        kind=kind,
        type=wrench_type,
        direction=_parse_direction(fields.sub("direction")) if wrench_type != "joint" else DirectionSpec(),
        stiffness=fields.number("stiffness", minimum=0.0, strict=True),
        damping=fields.number("damping", minimum=0.0),
        clearance=fields.number("clearance", minimum=0.0, default=0.0),
        joint=joint,
        point=fields.text("point") if wrench_type == "force" else fields.text("point", optional=True) if wrench_type == "torque" else None,
        link=fields.text("link") if kind == "constraint" else None,
    )


def _parse_pose(fields: _Fields) -> Pose:
    return Pose(fields.vector("position", 3), fields.vector("rpy", 3, default=np.zeros(3)))


def _parse_workspace(fields: _Fields) -> dict[str, tuple[float, float]]:
    box = {}
    for key in fields.data:
        if key not in COORDINATE_NAMES:
            close = difflib.get_close_matches(str(key), COORDINATE_NAMES, n=1, cutoff=0.6)
            hint = f"did you mean {close[0]!r}? " if close else ""
            raise fields.fail(str(key), f"unknown coordinate; {hint}valid: {', '.join(COORDINATE_NAMES)}")
        lower, upper = fields.vector(key, 2)
        if lower > upper:
            raise fields.fail(key, f"lower bound {lower:g} exceeds upper bound {upper:g}")
        box[key] = (float(lower), float(upper))
    return box


def _parse_joint_positions(fields: _Fields) -> dict[str, float]:
    for name in fields.data:
        if not isinstance(name, str):
            raise fields.fail(name, "must be a joint name (a string)")
        _check_text(fields, name, name)
    return {str(name): fields.number(name) for name in fields.data}


def parse_spec(data: Any, source: str) -> RobotSpec:
    """Validate a spec mapping (as read from YAML) and return it as a :class:`RobotSpec`.

    Raises:
        DescriptionError: naming ``source`` and the field at fault (an
            :class:`~spm_vib.base.errors.UnknownKeyError` for a key the parser does not read, an
            :class:`~spm_vib.base.errors.ImplausibleValueError` for a stiffness or damping out of
            its sane range).
    """
    top = _Fields(source, "", data)
    chains = tuple(_parse_chain(top.item("chains", i)) for i in range(len(top.items("chains"))))
    by_name = {c.name: c for c in chains}
    if len(by_name) != len(chains):
        raise top.fail("chains", "chain names must be unique")
    wrench_items = top.items("wrenches")
    wrenches = tuple(_parse_wrench(top.item("wrenches", i), by_name) for i in range(len(wrench_items)))
    if len({w.name for w in wrenches}) != len(wrenches):
        raise top.fail("wrenches", "wrench names must be unique")
    independent = top.names("independent_coordinates", optional=True)
    if independent is not None:
        for name in independent:
            if name not in COORDINATE_NAMES:
                raise top.fail("independent_coordinates", f"unknown coordinate {name!r}; valid: {', '.join(COORDINATE_NAMES)}")
        if not 0 < len(independent) < 6:
            raise top.fail("independent_coordinates", "must list 1 to 5 coordinates (omit it for a 6-DOF robot)")
    spec = RobotSpec(
        source=source,
        name=top.text("name"),
        urdf=top.text("urdf"),
        platform=top.text("platform"),
        home_pose=_parse_pose(top.sub("home_pose")),
        chains=chains,
        wrenches=wrenches,
        independent_coordinates=independent,
        tool_point=top.vector("tool_point", 3, default=np.zeros(3)),
        workspace=_parse_workspace(top.sub("workspace")) if top.has("workspace") else None,
        description=top.text("description", optional=True) or "",
        initial_joint_positions=_parse_joint_positions(top.sub("initial_joint_positions")) if top.has("initial_joint_positions") else None,
        characteristic_length=top.number("characteristic_length", minimum=0.0, strict=True) if top.has("characteristic_length") else None,
        assembly_mode=_parse_joint_positions(top.sub("assembly_mode")) if top.has("assembly_mode") else None,
    )
    for fields in top.registry:
        fields.check_keys()
    check_wrench_numbers(source, spec.wrenches)
    return spec


def load_spec_file(path: str | Path, parameters: Mapping[str, Any] | None = None) -> RobotSpec:
    """Read and validate a spec YAML file, with the ``parameters``
    (:mod:`~spm_vib.description.parameter_paths`) set in it first.

    Raises:
        DescriptionError: the file is missing, too large, not UTF-8, not strict YAML (see
            :mod:`spm_vib.description.yaml_loader`), or a field is invalid.
    """
    data = load_yaml_file(path)
    return parse_spec(apply_parameters(data, parameters, str(path)) if parameters else data, str(path))
