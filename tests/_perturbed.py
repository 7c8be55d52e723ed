"""Robots with one spec or URDF number changed, reloaded through the public path, for finite differences.

A wrench's ``stiffness`` / ``damping`` is changed in the spec mapping, a body's mass (and, for a
density change, its inertia) in the URDF text; the robot is reloaded with
``spm_vib.load_description`` and assembled at the same target. Nothing here uses the
derivative code under test.
"""

from __future__ import annotations

import functools
import xml.etree.ElementTree as ET

import numpy as np
from _helpers import assembled_poses, read_robot

import spm_vib

INERTIA_KEYS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")


def target(name: str, where: str):
    """``None`` (home) or the first sampled workspace pose's target."""
    return None if where == "home" else assembled_poses(name)[0].target


@functools.cache
def perturbed_model(
    name: str, where: str, wrench: str | None = None, field: str = "stiffness", body: str | None = None, factor: float = 1.0, density: bool = False
):
    """The vibration model with ``wrench``'s ``field`` or ``body``'s mass (with its inertia if
    ``density``) multiplied by ``factor``."""
    urdf, spec = read_robot(name)
    if wrench is not None:
        entry = next(w for w in spec["wrenches"] if w["name"] == wrench)
        entry[field] = float(entry[field]) * factor
    if body is not None:
        root = ET.fromstring(urdf)
        inertial = next(link for link in root.iter("link") if link.get("name") == body).find("inertial")
        mass = inertial.find("mass")
        mass.set("value", repr(float(mass.get("value")) * factor))
        if density:
            inertia = inertial.find("inertia")
            for key in INERTIA_KEYS:
                inertia.set(key, repr(float(inertia.get(key)) * factor))
        urdf = ET.tostring(root, encoding="unicode")
    mechanism = spm_vib.load_description(urdf, spec, source=f"{name} ({wrench or body} x {factor})")
    return spm_vib.vibration_model(mechanism, target(name, where))


def omega2(name: str, where: str, kind: str, **change) -> np.ndarray:
    return perturbed_model(name, where, **change).structural(kind).modes().omega ** 2
