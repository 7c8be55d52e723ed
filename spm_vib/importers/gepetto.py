"""Import a robot of Gepetto's ``example-parallel-robots``: a URDF cut open at each loop plus ``robot.yaml``.

``robot.yaml`` holds ``closed_loop`` (pairs of frame names that coincide when the loop is closed),
``type`` (per pair: ``6d``, the frames coincide: a weld; ``3d``, their origins coincide: a point
closure), ``name_mot`` (the actuated joints) and optionally ``joint_name``/``joint_type``
(``SPHERICAL`` turns a joint into a spherical joint; other types are not supported). The frames
are Pinocchio frame names of the URDF (links, joints). The rest is the shared layout and writer
(:mod:`spm_vib.importers.graph`, :mod:`spm_vib.importers.writer`).
"""

from __future__ import annotations

from pathlib import Path

import pinocchio as pin
import yaml

from ..base.errors import DescriptionError
from .graph import Edge, Graph, graph_from_pinocchio

__all__ = ["read_gepetto"]

_TYPES = {"6d": "weld", "3d": "spherical"}


def _read_yaml(path: Path) -> dict:
    try:
        data = yaml.safe_load(path.read_text())
    except OSError as error:
        raise DescriptionError(str(path), "", f"cannot read the robot.yaml file ({error.strerror})") from None
    except yaml.YAMLError as error:
        raise DescriptionError(str(path), "", f"is not valid YAML ({error})") from None
    if not isinstance(data, dict):
        raise DescriptionError(str(path), "", "must be a mapping with closed_loop, type and name_mot")
    return data


def read_gepetto(source: str | Path, urdf_name: str = "robot.urdf", yaml_name: str = "robot.yaml") -> Graph:
    """The mechanism graph of a Gepetto robot folder (``robot.urdf`` + ``robot.yaml``).

    Raises:
        DescriptionError: a missing file, a bad field (named), a frame that is not in the URDF.
    """
    folder = Path(source)
    urdf_path, yaml_path = folder / urdf_name, folder / yaml_name
    if not urdf_path.is_file():
        raise DescriptionError(str(urdf_path), "", "no such URDF file (a Gepetto robot folder holds robot.urdf and robot.yaml)")
    data = _read_yaml(yaml_path)
    ys = str(yaml_path)
    pairs = data.get("closed_loop") or []
    types = data.get("type") or []
    motors = data.get("name_mot") or []
    if not isinstance(pairs, list) or not all(isinstance(p, list) and len(p) == 2 and all(isinstance(n, str) for n in p) for p in pairs):
        raise DescriptionError(ys, "closed_loop", f"must be a list of [frame, frame] pairs, got {pairs!r}")
    if not isinstance(types, list) or len(types) != len(pairs):
        raise DescriptionError(ys, "type", f"must list one type per closed_loop pair ({len(pairs)}), got {types!r}")
    for k, t in enumerate(types):
        if t not in _TYPES:
            raise DescriptionError(ys, f"type[{k}]", f"must be 3d or 6d, got {t!r}")
    if not isinstance(motors, list) or not all(isinstance(m, str) for m in motors):
        raise DescriptionError(ys, "name_mot", f"must be a list of joint names, got {motors!r}")
    try:
        model = pin.buildModelFromUrdf(str(urdf_path))
    except (ValueError, RuntimeError) as error:  # what the URDF parser raises
        raise DescriptionError(str(urdf_path), "", f"invalid URDF ({str(error).strip().splitlines()[0]})") from None
    for k, motor in enumerate(motors):
        if not model.existJointName(motor):
            raise DescriptionError(ys, f"name_mot[{k}]", f"no joint {motor!r} in {urdf_path.name}; joints: {', '.join(list(model.names)[1:])}")
    graph, body_of_joint = graph_from_pinocchio(model, str(urdf_path), actuated=set(motors))
    graph.source = ys
    special = dict(zip(data.get("joint_name") or [], data.get("joint_type") or []))
    for joint, kind in special.items():
        if kind != "SPHERICAL":
            raise DescriptionError(ys, "joint_type", f"joint {joint!r}: type {kind!r} is not supported by the importer (only SPHERICAL)")
        edge = next((e for e in graph.edges if e.name == joint), None)
        if edge is None:
            raise DescriptionError(ys, "joint_name", f"no joint {joint!r} in {urdf_path.name}")
        edge.kind, edge.axis, edge.limits = "spherical", None, None
        if joint in graph.missing_limits:
            graph.missing_limits.remove(joint)
    for k, ((first, second), kind) in enumerate(zip(pairs, types)):
        ends = []
        for name in (first, second):
            if not model.existFrame(name):
                raise DescriptionError(ys, f"closed_loop[{k}]", f"no frame {name!r} in {urdf_path.name}")
            frame = model.frames[model.getFrameId(name)]
            ends.append((body_of_joint[frame.parentJoint], frame.placement))
        (a, Ea), (b, Eb) = ends
        if a == b:
            raise DescriptionError(ys, f"closed_loop[{k}]", f"frames {first!r} and {second!r} are on the same body")
        graph.edges.append(Edge(f"loop{k + 1}", _TYPES[kind], a, b, Ea, Eb))
    return graph
