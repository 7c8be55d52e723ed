"""Import a MuJoCo MJCF file whose loops are ``<equality><connect|weld>``, through
``pin.buildModelAndConstraintsFromMJCF``.

Pinocchio 4.1 facts handled here:

- with several bodies directly under ``<worldbody>`` it keeps only the first root body and
  drops the others without a word: they are wrapped in one body first, and every MJCF joint is
  checked to have arrived;
- two or more joints in one MJCF body become one composite joint named ``Composite_<first>``:
  it is split back into its joints, with massless links between them, under their MJCF names;
- joint ranges are read from the MJCF itself (``range``, in degrees for hinges unless
  ``<compiler angle="radian">``), since the parser's limits are not those of the file (free
  joints get +-1.01; a slide range is read as degrees);
- ``<connect>`` is a point closure, ``<weld>`` a weld; joints named in ``<actuator>`` are actuated.

Not supported: ``<default>`` classes and ``childclass`` for joint attributes, tendons, joint
equalities, ``<include>``.
"""

from __future__ import annotations

import math
import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

import pinocchio as pin

from ..base.errors import DescriptionError
from .graph import Edge, Graph, graph_from_pinocchio

__all__ = ["WRAPPER_BODY", "read_mjcf"]

#: Name of the body that wraps several root bodies of ``<worldbody>``.
WRAPPER_BODY = "spm_vib_world"
_JOINT_TAGS = ("joint", "freejoint")


def _joints_by_body(worldbody: ET.Element) -> list[tuple[str, list[ET.Element]]]:
    result = []
    for body in worldbody.iter("body"):
        joints = [child for child in body if child.tag in _JOINT_TAGS]
        if joints:
            result.append((body.get("name", ""), joints))
    return result


def read_mjcf(source: str | Path) -> Graph:
    """The mechanism graph of an MJCF file.

    Raises:
        DescriptionError: an unreadable file, a joint that Pinocchio dropped, an unnamed joint,
            an unsupported joint type.
    """
    path = Path(source)
    where = str(path)
    try:
        root = ET.fromstring(path.read_text())
    except OSError as error:
        raise DescriptionError(where, "", f"cannot read the MJCF file ({error.strerror})") from None
    except ET.ParseError as error:
        raise DescriptionError(where, "", f"is not valid XML ({error})") from None
    worldbody = root.find("worldbody")
    if root.tag != "mujoco" or worldbody is None:
        raise DescriptionError(where, "", "not an MJCF file (a <mujoco> element with a <worldbody>)")
    compiler = root.find("compiler")
    degrees = compiler is None or compiler.get("angle", "degree") != "radian"
    roots = [child for child in worldbody if child.tag == "body"]
    if len(roots) > 1:  # Pinocchio 4.1 would keep only the first
        wrapper = ET.Element("body", {"name": WRAPPER_BODY})
        for body in roots:
            worldbody.remove(body)
            wrapper.append(body)
        worldbody.append(wrapper)
    expected: list[str] = []
    limits: dict[str, tuple[float, float] | None] = {}
    for body_name, joints in _joints_by_body(worldbody):
        for k, joint in enumerate(joints):
            name = joint.get("name")
            if not name:
                raise DescriptionError(where, f"body {body_name!r}", f"joint {k + 1} has no name: name every joint (the spec refers to joints by name)")
            expected.append(name)
            kind = "free" if joint.tag == "freejoint" else joint.get("type", "hinge")
            if kind not in ("hinge", "slide", "ball", "free"):
                raise DescriptionError(where, f"joint {name!r}", f"type {kind!r} is not supported (hinge, slide, ball, free)")
            text = joint.get("range")
            limited = joint.get("limited", "auto")
            if text and limited != "false" and kind in ("hinge", "slide"):
                lower, upper = (float(v) for v in text.split())
                scale = math.pi / 180.0 if kind == "hinge" and degrees else 1.0
                limits[name] = (lower * scale, upper * scale)
            else:
                limits[name] = None
    actuator = root.find("actuator")
    actuated = {joint_name for joint_name in (a.get("joint") for a in (actuator if actuator is not None else [])) if joint_name}
    with tempfile.TemporaryDirectory() as folder:
        wrapped = Path(folder) / path.name
        wrapped.write_text(ET.tostring(root, encoding="unicode"))
        try:
            model, *constraint_lists = pin.buildModelAndConstraintsFromMJCF(str(wrapped))
        except (ValueError, RuntimeError) as error:
            raise DescriptionError(where, "", f"Pinocchio cannot parse it ({str(error).strip().splitlines()[0]})") from None
    joint_names: dict[int, list[str]] = {}
    arrived: list[str] = []
    # every joint has a name (checked above)
    by_first = {joints[0].attrib["name"]: [j.attrib["name"] for j in joints] for _, joints in _joints_by_body(worldbody)}
    for j in range(1, model.njoints):
        name = model.names[j]
        if model.joints[j].shortname() == "JointModelComposite":
            first = name.removeprefix("Composite_")
            joint_names[j] = by_first.get(first, [])
            arrived += joint_names[j]
        else:
            arrived.append(name)
    missing = [n for n in expected if n not in arrived]
    if missing or len(arrived) != len(expected):
        raise DescriptionError(where, "worldbody", f"joints missing from Pinocchio's model: {', '.join(missing) or 'a composite joint could not be matched'}")
    graph, body_of_joint = graph_from_pinocchio(model, where, joint_names=joint_names, actuated=actuated, limits=limits)
    graph.bodies[0].frames.pop(WRAPPER_BODY, None)
    k = 0
    for constraints in constraint_lists:
        for c in constraints:
            k += 1
            kind = "spherical" if type(c).__name__.startswith("Point") else "weld"
            name = c.name if getattr(c, "name", "") else f"{'connect' if kind == 'spherical' else 'weld'}{k}"
            graph.edges.append(
                Edge(name, kind, body_of_joint[c.joint1_id], body_of_joint[c.joint2_id], pin.SE3(c.joint1_placement), pin.SE3(c.joint2_placement))
            )
    return graph
