"""A serial arm as a one-chain mechanism: its last link becomes the platform.

The arm's URDF is kept; the inertia of its last moving link (with everything fixed to it) moves
to a new ``platform`` link on a floating joint, and the chain closes on it with a weld. Each
joint is locked by a ``joint`` actuation wrench of the given stiffness, so the vibration model is
the arm's joint-stiffness model written in platform coordinates.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Sequence
from typing import Any

import numpy as np
import pinocchio as pin

from ..base.errors import DescriptionError

__all__ = ["serial_arm_description"]

PLATFORM = "platform"


def _inertial_element(inertia: pin.Inertia) -> ET.Element:
    element = ET.Element("inertial")
    ET.SubElement(element, "origin", xyz=" ".join(repr(float(v)) for v in inertia.lever), rpy="0 0 0")
    ET.SubElement(element, "mass", value=repr(float(inertia.mass)))
    matrix = inertia.inertia
    ET.SubElement(element, "inertia", {f"i{a}{b}": repr(float(matrix["xyz".index(a), "xyz".index(b)])) for a, b in ("xx", "xy", "xz", "yy", "yz", "zz")})
    return element


def serial_arm_description(
    urdf_xml: str,
    joint_names: Sequence[str],
    joint_positions: np.ndarray,
    stiffness: Sequence[float],
    damping: Sequence[float] | None = None,
    name: str = "serial_arm",
) -> tuple[str, dict[str, Any]]:
    """URDF and spec of a 6-joint serial arm as a one-chain mechanism at ``joint_positions``.

    Args:
        joint_names: the arm's six 1-DOF joints, base to tip.
        joint_positions: their positions (rad or m) at the home pose.
        stiffness: joint stiffness per joint (N m/rad or N/m); damping likewise (default 0).

    Returns:
        ``(urdf_xml, spec)`` for :func:`spm_vib.load_description`.
    """
    if len(joint_names) != 6 or len(stiffness) != 6:
        raise DescriptionError(name, "joint_names", "a serial arm as a mechanism needs six joints and six stiffnesses")
    from .urdf_check import check_urdf

    summary = check_urdf(urdf_xml, f"{name} (URDF)")
    try:
        model = pin.buildModelFromXML(urdf_xml)
    except (RuntimeError, ValueError) as error:
        raise DescriptionError(name, "urdf_xml", f"invalid URDF ({str(error).strip().splitlines()[0]})") from None
    missing = [j for j in joint_names if not model.existJointName(j)]
    if missing:
        raise DescriptionError(name, "joint_names", f"no joint {', '.join(map(repr, missing))} in the URDF; joints: {', '.join(list(model.names)[1:])}")
    tip_joint = model.getJointId(joint_names[-1])
    q = pin.neutral(model)
    for joint, value in zip(joint_names, joint_positions):
        q[model.idx_qs[model.getJointId(joint)]] = value
    data = model.createData()
    pin.forwardKinematics(model, data, q)
    home = data.oMi[tip_joint]
    tip_links = {f.name for f in model.frames if f.type == pin.BODY and f.parentJoint == tip_joint}

    root = ET.fromstring(urdf_xml)
    base = summary.root  # the one link that is no joint's child
    tip_link = summary.joints[joint_names[-1]][1]
    for link in root.findall("link"):
        if link.get("name") in tip_links and (inertial := link.find("inertial")) is not None:
            link.remove(inertial)
    platform = ET.SubElement(root, "link", name=PLATFORM)
    platform.append(_inertial_element(model.inertias[tip_joint]))
    floating = ET.SubElement(root, "joint", name="platform_joint", type="floating")
    ET.SubElement(floating, "parent", link=base)
    ET.SubElement(floating, "child", link=PLATFORM)

    damping = [0.0] * 6 if damping is None else list(damping)
    spec = {
        "name": name,
        "urdf": f"{name}.urdf",
        "platform": PLATFORM,
        "home_pose": {"position": home.translation.tolist(), "rpy": pin.rpy.matrixToRpy(home.rotation).tolist()},
        "initial_joint_positions": {j: float(v) for j, v in zip(joint_names, joint_positions)},
        "chains": [
            {
                "name": "arm",
                "joints": list(joint_names),
                "actuated": list(joint_names),
                "closure": {"type": "weld", "chain_frame": tip_link, "platform_frame": PLATFORM},
            }
        ],
        "wrenches": [
            {"name": f"{j}_stiffness", "chain": "arm", "kind": "actuation", "type": "joint", "joint": j, "stiffness": float(k), "damping": float(c)}
            for j, k, c in zip(joint_names, stiffness, damping)
        ],
    }
    return ET.tostring(root, encoding="unicode"), spec
