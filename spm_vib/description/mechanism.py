"""A robot's Pinocchio model with its chains, closures and wrenches resolved to ids.

:class:`Mechanism` is the description of a parallel robot: the open tree as a Pinocchio model
(the platform on a free-flyer, each chain a branch from the base), plus the spec. Every name the
spec uses is checked against the model here; an error names the spec field and lists what the
model offers.
"""

from __future__ import annotations

import hashlib
import pickle
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from ..base.errors import DescriptionError, InvalidArgumentError, ModelError
from .parser_output import captured_output
from .plausibility import check_clearances
from .spec import ChainSpec, ClosureSpec, RobotSpec, WrenchSpec
from .urdf_check import MAX_URDF_BYTES, check_urdf, tree_extent
from .yaml_loader import decode_utf8, read_limited

__all__ = [
    "CLOSURE_EQUATIONS",
    "CLOSURE_SCREWS",
    "TOOL_FRAME",
    "Chain",
    "Closure",
    "Mechanism",
    "ResolvedWrench",
    "check_mechanism",
    "check_unedited",
    "model_fingerprint",
    "rebuilt_mechanism",
    "robot_fingerprint",
]


def rebuilt_mechanism(spec: RobotSpec, urdf_xml: str, urdf_source: str, home: Any) -> Mechanism:
    """The robot :meth:`Mechanism.__reduce__` pickled: built anew from its spec and URDF, with
    its cached home."""
    mechanism = Mechanism(spec, urdf_xml, urdf_source)
    mechanism._home = home
    return mechanism


def model_fingerprint(model: pin.Model) -> bytes:
    """A digest of what spm_vib reads of a Pinocchio model: every inertia, joint placement,
    frame placement and position limit (about 0.1 ms)."""
    digest = hashlib.sha256()
    for inertia in model.inertias:
        digest.update(inertia.toDynamicParameters().tobytes())
    for placement in model.jointPlacements:
        digest.update(placement.homogeneous.tobytes())
    for frame in model.frames:
        digest.update(frame.placement.homogeneous.tobytes())
    digest.update(model.lowerPositionLimit.tobytes())
    digest.update(model.upperPositionLimit.tobytes())
    return digest.digest()


def robot_fingerprint(mechanism: Mechanism) -> bytes:
    """:func:`model_fingerprint` of the robot's model and a digest of its spec and URDF text."""
    return model_fingerprint(mechanism.model) + hashlib.sha256(pickle.dumps((mechanism.spec, mechanism.urdf_xml))).digest()


def check_unedited(mechanism: Mechanism) -> None:
    """Refuse a robot whose Pinocchio model, spec or URDF was changed after it was built.

    A robot is its spec and URDF: worker processes and clusters rebuild it from them, and the
    tables the algorithms keep per robot are read from it once. An edit made to
    ``mechanism.model`` (or to the spec's mutable parts, or to ``urdf_xml``) would reach some of
    them and not others.

    Raises:
        InvalidArgumentError: the model's inertias, placements or limits, the spec or the URDF
            differ from those it was built with.
    """
    if robot_fingerprint(mechanism) != mechanism._built_fingerprint:
        raise InvalidArgumentError(
            f"{mechanism.name}: its Pinocchio model, spec or URDF was changed after it was built; "
            "a robot is read from its spec and URDF: change those instead "
            "(spm_vib.build_robot(name, parameter=value), or spm_vib.load_description(urdf_xml, spec))"
        )


def check_mechanism(mechanism: object) -> Mechanism:
    """``mechanism`` if it is a :class:`Mechanism`, else :class:`InvalidArgumentError` saying how
    to get one (a name or a path is loaded by ``spm_vib.load_robot``)."""
    if isinstance(mechanism, Mechanism):
        return mechanism
    given = f"{type(mechanism).__name__} {mechanism!r}" if isinstance(mechanism, (str, Path)) else type(mechanism).__name__
    raise InvalidArgumentError(f"mechanism must be a Mechanism (spm_vib.load_robot(name or spec path) loads one), got {given}")


#: Name of the frame spm_vib adds to the platform at the spec's tool point.
TOOL_FRAME = "spm_vib_tool"
ONE_DOF_JOINTS = ("JointModelR", "JointModelP")


#: Relative freedoms a closure leaves between its two frames, as unit screws at the chain-side
#: frame (its "closure screws"): a point closure is a spherical joint (3 revolutes), a revolute
#: closure one revolute about the common z axis, a weld none.
CLOSURE_SCREWS = {"point": 3, "revolute": 1, "weld": 0}
#: Constraint equations of each closure type (6 minus its freedoms).
CLOSURE_EQUATIONS = {kind: 6 - n for kind, n in CLOSURE_SCREWS.items()}


@dataclass(frozen=True)
class Closure:
    """A loop closure resolved to Pinocchio frame ids.

    Attributes:
        chain_frame_id: the frame on a link of the chain.
        other_frame_id: the frame on the platform (``on_platform``) or on another link of the
            same chain.
    """

    spec: ClosureSpec
    chain_frame_id: int
    other_frame_id: int
    on_platform: bool

    @property
    def type(self) -> str:
        return self.spec.type

    @property
    def n_screws(self) -> int:
        return CLOSURE_SCREWS[self.spec.type]

    @property
    def n_equations(self) -> int:
        return CLOSURE_EQUATIONS[self.spec.type]


@dataclass(frozen=True)
class Chain:
    """A chain of the mechanism (a sub-mechanism from the base to the platform), resolved to Pinocchio ids.

    Attributes:
        joint_ids: Pinocchio joint ids, parents first (a serial chain: base to platform).
        v_indices, q_indices: their indices in the tree velocity and configuration vectors.
        actuated: positions (in ``joint_ids``) of the actuated joints.
        closures: the chain's closures, those on the platform and those inside the chain.
        supports: per joint position, the positions of the joints from the base to it (its
            ancestors in the chain and itself): the joints whose motion moves its link.
    """

    spec: ChainSpec
    index: int
    joint_ids: tuple[int, ...]
    v_indices: tuple[int, ...]
    q_indices: tuple[int, ...]
    actuated: tuple[int, ...]
    closures: tuple[Closure, ...]
    supports: tuple[tuple[int, ...], ...]

    @property
    def name(self) -> str:
        return self.spec.name

    @property
    def n_joints(self) -> int:
        return len(self.joint_ids)

    @property
    def n_screws(self) -> int:
        """Columns of the chain Jacobian: one per joint, plus every closure's closure screws."""
        return self.n_joints + sum(c.n_screws for c in self.closures)

    @property
    def is_serial_with_one_closure(self) -> bool:
        """A serial branch closed on the platform by one closure: the chains the paper draws."""
        return len(self.closures) == 1 and all(s == tuple(range(k + 1)) for k, s in enumerate(self.supports))

    @property
    def primary_closure(self) -> Closure:
        """The chain's first closure on the platform."""
        return next(c for c in self.closures if c.on_platform)

    @property
    def chain_frame_id(self) -> int:
        """Chain-side frame of :attr:`primary_closure`."""
        return self.primary_closure.chain_frame_id

    @property
    def platform_frame_id(self) -> int:
        """Platform-side frame of :attr:`primary_closure`."""
        return self.primary_closure.other_frame_id

    @property
    def is_point_closure(self) -> bool:
        return self.primary_closure.type == "point"


@dataclass(frozen=True)
class ResolvedWrench:
    """A wrench of the spec with its frames and joints resolved.

    Attributes:
        chain: index of its chain in ``Mechanism.chains``.
        joint_position: actuation wrenches: position of the locked joint in the chain.
        link_position: constraint wrenches: position (in the chain) of the joint whose child
            is the link the wrench acts on.
        axis_joint_id: the joint whose axis gives the direction, or ``None``.
        normal_joint_ids: two joints whose axes' cross product gives the direction, or ``None``.
        from_frame_id, to_frame_id: frames whose origins give the direction, or ``None``.
        plane_frame_ids: three frames whose origins' plane normal gives the direction, or ``None``.
        vector_frame_id, vector: a fixed vector (in that frame's axes) giving the direction, or ``None``.
        point_frame_id: forces: the frame whose origin the force line passes through.
    """

    spec: WrenchSpec
    chain: int
    joint_position: int | None
    link_position: int | None
    axis_joint_id: int | None
    normal_joint_ids: tuple[int, int] | None
    from_frame_id: int | None
    to_frame_id: int | None
    point_frame_id: int | None
    plane_frame_ids: tuple[int, int, int] | None = None
    vector_frame_id: int | None = None
    vector: np.ndarray | None = None

    @property
    def name(self) -> str:
        return self.spec.name

    @property
    def is_force(self) -> bool:
        return self.spec.type == "force"


def _unit_vector(vector: tuple[float, ...]) -> np.ndarray:
    """A direction vector scaled to unit length: first by its largest entry, so that neither
    huge nor tiny entries overflow or underflow in the norm (a fixed direction has no scale)."""
    v = np.array(vector, dtype=float)
    v = v / np.max(np.abs(v))
    return v / np.linalg.norm(v)


def _load_urdf(urdf_xml: str, source: str) -> pin.Model:
    """Pinocchio's model of a URDF already checked by :func:`~.urdf_check.check_urdf`; what the
    parsers print is captured and, on failure, folded into the one-line message."""
    failure = None
    with captured_output() as output:
        try:
            model = pin.buildModelFromXML(urdf_xml)
        except Exception as error:  # noqa: BLE001 - the parsers raise bare ValueError, RuntimeError, XMLSyntaxError, KeyError...
            failure = error
    if failure is not None:
        lines = str(failure).strip().splitlines()
        reason = lines[0][:200] if lines else type(failure).__name__
        note = output.note()
        raise DescriptionError(source, "", f"invalid URDF ({reason}{'; the parser said: ' + note if note else ''})")
    return model


class Mechanism:
    """A parallel robot: Pinocchio model and data of its open tree, and its resolved spec.

    Use :func:`spm_vib.load_robot` to get one with its home pose assembled and its wrenches
    checked; the constructor only resolves names.

    Args:
        spec: the validated spec.
        urdf_xml: the URDF text of the open tree.
        urdf_source: where the URDF came from (for messages).

    Attributes:
        robot_axes: ``R0`` (3x3), the axes of the platform frame at the home pose in the world:
            the axes of the platform coordinates ``q`` (docs/conventions.md).
        characteristic_length: ``L`` (m) of the pseudo-inverse metric and of the dimensionless
            mode directions (:meth:`_characteristic_length`).
    """

    def __init__(self, spec: RobotSpec, urdf_xml: str, urdf_source: str) -> None:
        self.spec = spec
        self.urdf_xml = urdf_xml
        summary = check_urdf(urdf_xml, urdf_source)
        self.model = _load_urdf(urdf_xml, urdf_source)
        self._source = spec.source
        #: A length of the robot (m): the longer of its URDF tree's reach and the home position.
        self.size = max(tree_extent(summary), float(np.linalg.norm(spec.home_pose.position)))
        check_clearances(spec.source, spec.wrenches, self.size)
        self.platform_frame_id = self._frame(spec.platform, "platform", pin.BODY)
        self.platform_joint_id = self.model.frames[self.platform_frame_id].parentJoint
        if self.model.joints[self.platform_joint_id].shortname() != "JointModelFreeFlyer":
            raise DescriptionError(spec.source, "platform", f"link {spec.platform!r} must be attached to the base by a floating joint")
        self.tool_frame_id = self._add_tool_frame()
        self.chains = tuple(self._resolve_chain(i, c) for i, c in enumerate(spec.chains))
        self._check_chains_disjoint()
        self.wrenches = tuple(self._resolve_wrench(i, w) for i, w in enumerate(spec.wrenches))
        self._check_every_joint_in_a_chain()
        self._check_every_actuator_has_a_wrench()
        self.robot_axes = spec.home_pose.rotation
        self.characteristic_length = self._characteristic_length()
        for name in spec.initial_joint_positions or {}:
            self._joint(name, f"initial_joint_positions.{name}")
        for name in spec.assembly_mode or {}:
            self._joint(name, f"assembly_mode.{name}")
        self.data = self.model.createData()  # for callers' own use: spm_vib's algorithms each own their pin.Data
        self._urdf_source = urdf_source
        self._link_names = {}
        for frame in reversed(self.model.frames):  # the first BODY frame of a joint is its link
            if frame.type == pin.BODY:
                self._link_names[frame.parentJoint] = frame.name
        self._home: Any = None  # the assembled home, kept by keep_home
        self._built_fingerprint = robot_fingerprint(self)  # see check_unedited

    @property
    def home(self) -> Any:
        """The configuration at the spec's home pose (a
        :class:`~spm_vib.mechanism.assembly.Configuration`), assembled when the robot was loaded
        (:func:`spm_vib.load_robot`, :func:`spm_vib.load_description`).

        Raises:
            ModelError: a mechanism built directly from its spec and URDF, never assembled
                (:func:`spm_vib.mechanism.assembly.home_configuration` assembles it).
        """
        if self._home is None:
            raise ModelError(
                f"robot {self.spec.name!r} has not been assembled at home: load it with spm_vib.load_robot or spm_vib.load_description "
                "(or call spm_vib.mechanism.assembly.home_configuration on it)"
            )
        return self._home

    @property
    def has_home(self) -> bool:
        """Whether :attr:`home` has been assembled."""
        return self._home is not None

    def keep_home(self, configuration: Any) -> None:
        """Keep ``configuration`` as :attr:`home`: the assembly's
        :func:`~spm_vib.mechanism.assembly.home_configuration` calls it once it has assembled the
        spec's home pose (the description layer itself never assembles)."""
        self._home = configuration

    def __reduce__(self) -> tuple[Callable[[RobotSpec, str, str, Any], Mechanism], tuple[RobotSpec, str, str, Any]]:
        """Pickled as its spec, URDF and cached home (for process pools and clusters); the
        Pinocchio model is rebuilt from the URDF on the other side, so a copy (``pickle``,
        ``copy.deepcopy``) is a new robot. Sweeps send a robot to their workers by
        :class:`spm_vib.sweeps.transport.RobotDescription`, which a worker builds once."""
        return (rebuilt_mechanism, (self.spec, self.urdf_xml, self._urdf_source, self._home))

    @classmethod
    def from_spec_file(cls, spec_path: str | Path, parameters: Mapping[str, Any] | None = None) -> Mechanism:
        """Read the spec and its URDF (names resolved, nothing assembled), with the
        ``parameters`` (:mod:`~spm_vib.description.parameter_paths`) set in the spec first."""
        from .spec import load_spec_file

        spec = load_spec_file(spec_path, parameters)
        data = read_limited(spec.urdf_path, MAX_URDF_BYTES, spec.source, "urdf", what="URDF")
        return cls(spec, decode_utf8(data, str(spec.urdf_path), what="URDF"), str(spec.urdf_path))

    @property
    def name(self) -> str:
        return self.spec.name

    @property
    def actuated_v_indices(self) -> tuple[int, ...]:
        """Tree velocity indices of every actuated joint, chain by chain."""
        return tuple(c.v_indices[k] for c in self.chains for k in c.actuated)

    def joint_name(self, joint_id: int) -> str:
        return self.model.names[joint_id]

    def link_name(self, joint_id: int) -> str:
        """URDF link carried by a joint."""
        return self._link_names[joint_id]

    def _valid_frames(self, frame_type: pin.FrameType | None) -> list[str]:
        return [f.name for f in self.model.frames if frame_type is None or f.type == frame_type]

    def _frame(self, name: str, field: str, frame_type: pin.FrameType | None = None) -> int:
        candidates = [i for i, f in enumerate(self.model.frames) if f.name == name and (frame_type is None or f.type == frame_type)]
        if not candidates:
            raise DescriptionError(self._source, field, f"no frame {name!r} in the URDF; frames: {', '.join(self._valid_frames(frame_type))}")
        return candidates[0]

    def _joint(self, name: str, field: str) -> int:
        if not self.model.existJointName(name):
            raise DescriptionError(self._source, field, f"no joint {name!r} in the URDF; joints: {', '.join(list(self.model.names)[1:])}", joint=name)
        joint_id = self.model.getJointId(name)
        joint = self.model.joints[joint_id]
        if joint.nq != 1 or joint.nv != 1 or not joint.shortname().startswith(ONE_DOF_JOINTS):
            raise DescriptionError(self._source, field, f"joint {name!r} must be a revolute or prismatic joint, it is {joint.shortname()}", joint=name)
        return joint_id

    def _add_tool_frame(self) -> int:
        body = self.model.frames[self.platform_frame_id]
        placement = body.placement * pin.SE3(np.eye(3), np.asarray(self.spec.tool_point, dtype=float))
        return self.model.addFrame(pin.Frame(TOOL_FRAME, body.parentJoint, self.platform_frame_id, placement, pin.OP_FRAME))

    def _resolve_chain(self, index: int, spec: ChainSpec) -> Chain:
        field = f"chains[{index}]"
        joint_ids: list[int] = []
        for k, joint_name in enumerate(spec.joints):
            joint_id = self._joint(joint_name, f"{field}.joints[{k}]")
            parent = self.model.parents[joint_id]
            if parent != 0 and parent not in joint_ids:
                listed = f"joint {self.joint_name(parent)!r}"
                raise DescriptionError(
                    self._source,
                    f"{field}.joints[{k}]",
                    f"chain {spec.name!r} is not a branch of the tree from the base: joint {joint_name!r} hangs from {listed}, "
                    "which is not listed before it in the chain",
                    chain=spec.name,
                    joint=joint_name,
                )
            joint_ids.append(joint_id)
        if sum(self.model.parents[j] == 0 for j in joint_ids) != 1:
            roots = [self.joint_name(j) for j in joint_ids if self.model.parents[j] == 0]
            raise DescriptionError(
                self._source,
                f"{field}.joints",
                f"chain {spec.name!r} must leave the base through one joint, it has {len(roots)}: {', '.join(roots)}",
                chain=spec.name,
            )
        supports = []
        for joint_id in joint_ids:
            path, j = [], joint_id
            while j != 0:
                path.append(joint_ids.index(j))
                j = self.model.parents[j]
            supports.append(tuple(sorted(path)))
        closures = tuple(self._resolve_closure(f"{field}.{c.field}", c, spec, joint_ids) for c in spec.closures)
        chain = Chain(
            spec=spec,
            index=index,
            joint_ids=tuple(joint_ids),
            v_indices=tuple(self.model.idx_vs[j] for j in joint_ids),
            q_indices=tuple(self.model.idx_qs[j] for j in joint_ids),
            actuated=tuple(spec.joints.index(j) for j in spec.actuated),
            closures=closures,
            supports=tuple(supports),
        )
        equations = sum(c.n_equations for c in closures)
        if chain.n_joints + sum(c.n_screws for c in closures) > 6 * len(closures):
            raise DescriptionError(
                self._source,
                f"{field}.joints",
                f"chain {spec.name!r} has an internal motion: {chain.n_joints} joints against {equations} closure equations leave it moving "
                "with the platform held (e.g. a rod spinning between two spherical joints); replace a spherical joint by a universal joint",
                chain=spec.name,
            )
        return chain

    def _resolve_closure(self, field: str, spec: ClosureSpec, chain: ChainSpec, joint_ids: list[int]) -> Closure:
        chain_frame = self._frame(spec.chain_frame, f"{field}.chain_frame")
        if self.model.frames[chain_frame].parentJoint not in joint_ids:
            raise DescriptionError(
                self._source, f"{field}.chain_frame", f"frame {spec.chain_frame!r} is not on a link of chain {chain.name!r}", chain=chain.name
            )
        if spec.platform_frame is not None:
            other = self._frame(spec.platform_frame, f"{field}.platform_frame")
            if self.model.frames[other].parentJoint != self.platform_joint_id:
                raise DescriptionError(self._source, f"{field}.platform_frame", f"frame {spec.platform_frame!r} is not on the platform {self.spec.platform!r}")
        else:
            other = self._frame(spec.other_frame, f"{field}.link_frame")  # the link_frame, as platform_frame is None
            host = self.model.frames[other].parentJoint
            if host not in joint_ids:
                owner = next((c.name for c in self.spec.chains if self.model.existJointName(self.joint_name(host)) and self.joint_name(host) in c.joints), None)
                hint = f" (it is on chain {owner!r}: closures between chains are not supported; list both branches as one chain)" if owner else ""
                raise DescriptionError(
                    self._source, f"{field}.link_frame", f"frame {spec.link_frame!r} is not on a link of chain {chain.name!r}{hint}", chain=chain.name
                )
            if host == self.model.frames[chain_frame].parentJoint:
                raise DescriptionError(self._source, f"{field}.link_frame", f"frames {spec.chain_frame!r} and {spec.link_frame!r} are on the same link")
        return Closure(spec=spec, chain_frame_id=chain_frame, other_frame_id=other, on_platform=spec.platform_frame is not None)

    def _check_chains_disjoint(self) -> None:
        seen: dict[int, str] = {}
        for chain in self.chains:
            for joint_id in chain.joint_ids:
                if joint_id in seen:
                    raise DescriptionError(
                        self._source,
                        f"chains[{chain.index}].joints",
                        f"joint {self.joint_name(joint_id)!r} is also in chain {seen[joint_id]!r}",
                        chain=chain.name,
                        joint=self.joint_name(joint_id),
                    )
                seen[joint_id] = chain.name

    def _check_every_joint_in_a_chain(self) -> None:
        in_chains = {j for c in self.chains for j in c.joint_ids} | {self.platform_joint_id}
        for joint_id in range(1, self.model.njoints):
            if joint_id not in in_chains:
                raise DescriptionError(
                    self._source, "chains", f"moving joint {self.joint_name(joint_id)!r} of the URDF is in no chain", joint=self.joint_name(joint_id)
                )

    def _check_every_actuator_has_a_wrench(self) -> None:
        for chain in self.chains:
            for joint in chain.spec.actuated:
                if not any(w.spec.kind == "actuation" and w.spec.chain == chain.name and w.spec.joint == joint for w in self.wrenches):
                    raise DescriptionError(
                        self._source,
                        f"chains[{chain.index}].actuated",
                        f"actuated joint {joint!r} of chain {chain.name!r} has no actuation wrench (a locked actuator needs its stiffness); "
                        "add a wrench with kind: actuation, joint: " + joint,
                        chain=chain.name,
                        joint=joint,
                    )

    def _characteristic_length(self) -> float:
        """``L`` (m): the spec's ``characteristic_length``, else the largest distance from the
        platform mass centre to a closure frame on the platform or to the tool point, else 1 m."""
        if self.spec.characteristic_length is not None:
            return float(self.spec.characteristic_length)
        lever = self.model.inertias[self.platform_joint_id].lever
        points = [self.model.frames[c.platform_frame_id].placement.translation for c in self.chains]
        points.append(self.model.frames[self.tool_frame_id].placement.translation)
        length = max(float(np.linalg.norm(p - lever)) for p in points)
        return length if length > 1e-9 else 1.0

    def _resolve_wrench(self, index: int, spec: WrenchSpec) -> ResolvedWrench:
        field = f"wrenches[{index}]"
        chain_index = next(c.index for c in self.chains if c.name == spec.chain)
        chain = self.chains[chain_index]
        link_position = None
        if spec.link is not None:
            link_frame = self._frame(spec.link, f"{field}.link", pin.BODY)
            parent = self.model.frames[link_frame].parentJoint
            if parent not in chain.joint_ids:
                raise DescriptionError(
                    self._source, f"{field}.link", f"link {spec.link!r} is not a link of chain {spec.chain!r}", chain=spec.chain, wrench=spec.name
                )
            link_position = chain.joint_ids.index(parent)
        direction = spec.direction
        normal_to, normal_to_plane = direction.normal_to, direction.normal_to_plane
        normal_field, plane_field = f"{field}.direction.normal_to", f"{field}.direction.normal_to_plane"
        return ResolvedWrench(
            spec=spec,
            chain=chain_index,
            joint_position=chain.spec.joints.index(spec.joint) if spec.joint is not None else None,
            link_position=link_position,
            axis_joint_id=self._joint(direction.along_joint, f"{field}.direction.along_joint") if direction.along_joint else None,
            normal_joint_ids=(self._joint(normal_to[0], normal_field), self._joint(normal_to[1], normal_field)) if normal_to else None,
            from_frame_id=self._frame(direction.from_frame, f"{field}.direction.from") if direction.from_frame else None,
            to_frame_id=self._frame(direction.to_frame, f"{field}.direction.to") if direction.to_frame else None,
            point_frame_id=self._frame(spec.point, f"{field}.point") if spec.point else None,
            plane_frame_ids=(
                self._frame(normal_to_plane[0], plane_field),
                self._frame(normal_to_plane[1], plane_field),
                self._frame(normal_to_plane[2], plane_field),
            )
            if normal_to_plane
            else None,
            vector_frame_id=self._frame(direction.frame, f"{field}.direction.frame") if direction.frame else None,
            vector=_unit_vector(direction.vector) if direction.vector is not None else None,
        )
