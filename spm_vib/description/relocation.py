"""The same robot placed elsewhere in the world: every joint from the URDF's root link and the
home pose moved by one rigid placement.

Physics does not care where the world origin is, so a moved robot must give the same
frequencies, modes (as platform motions in the robot axes) and VRI. ``spm-vib check`` and the
tests use this to prove it. Joint values are unchanged by the move, so a configuration of the
robot is also a configuration of the moved robot (the free-flyer's coordinates are relative to
the floating joint's origin, which moves with the rest).
"""

from __future__ import annotations

import dataclasses
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin

from ..base.errors import DescriptionError
from ..base.pose import Pose
from .mechanism import Mechanism

__all__ = ["moved_mechanism", "moved_pose", "random_placement"]


def _numbers(text: str | None) -> np.ndarray:
    return np.array([float(v) for v in (text or "0 0 0").split()])


def _end(joint: ET.Element, end: str) -> str:
    """The link that a joint's ``<parent>`` or ``<child>`` names: there is one, and every link has
    a name, in a mechanism's URDF (:func:`~.urdf_check.check_urdf` made sure of it)."""
    tag = joint.find(end)
    assert tag is not None, f"check_urdf: every joint has a <{end}>"
    return tag.attrib["link"]


def _root_link(root: ET.Element, source: str) -> str:
    links = {link.attrib["name"] for link in root.findall("link")}
    children = {_end(joint, "child") for joint in root.findall("joint")}
    roots = sorted(links - children)
    if len(roots) != 1:
        raise DescriptionError(source, "", f"the URDF must have one root link to be moved, it has {len(roots)}: {', '.join(roots)}")
    return roots[0]


def moved_pose(pose: Pose, placement: pin.SE3) -> Pose:
    """``placement * pose``."""
    return Pose.from_placement(placement * pose.placement)


def moved_mechanism(mechanism: Mechanism, placement: pin.SE3) -> Mechanism:
    """``mechanism`` with the whole robot moved by ``placement`` (world from old world).

    The URDF's joints from its root link, and the root link's own visual and collision
    geometry, get ``placement * origin``; the home pose becomes
    ``placement * home``; the workspace box (world coordinates) is dropped. Names, joint
    values, inertias and wrench definitions are unchanged.
    """
    root = ET.fromstring(mechanism.urdf_xml)
    base = _root_link(root, mechanism.spec.source)
    moved = [j for j in root.findall("joint") if _end(j, "parent") == base]
    base_link = next(link for link in root.findall("link") if link.get("name") == base)
    moved += base_link.findall("visual") + base_link.findall("collision")  # the base's own geometry
    for element in moved:
        origin = element.find("origin")
        if origin is None:
            origin = ET.SubElement(element, "origin")
        old = pin.SE3(pin.rpy.rpyToMatrix(_numbers(origin.get("rpy"))), _numbers(origin.get("xyz")))
        new = placement * old
        origin.set("xyz", " ".join(repr(float(v)) for v in new.translation))
        origin.set("rpy", " ".join(repr(float(v)) for v in pin.rpy.matrixToRpy(new.rotation)))
    spec = dataclasses.replace(mechanism.spec, home_pose=moved_pose(mechanism.spec.home_pose, placement), workspace=None)
    return Mechanism(spec, ET.tostring(root, encoding="unicode"), f"{mechanism.spec.source} (moved)")


def random_placement(rng: np.random.Generator, distance: float = 1.0) -> pin.SE3:
    """A rigid placement with a uniformly random rotation and a translation of ``distance`` (m)
    in a random direction."""
    quaternion = rng.normal(size=4)
    rotation = pin.Quaternion(*(quaternion / np.linalg.norm(quaternion))).toRotationMatrix()
    direction = rng.normal(size=3)
    return pin.SE3(rotation, distance * direction / np.linalg.norm(direction))
