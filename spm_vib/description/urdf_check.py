"""Our own pass over a URDF before any parser sees it.

Pinocchio's URDF parser (urdfdom) crashes the process on some malformed trees (a link with two
parents ends in SIGSEGV), silently drops a ``nan`` mass, and accepts inertias no body can have.
:func:`check_urdf` therefore checks, on the text alone:

- size (at most :data:`MAX_URDF_BYTES` bytes), UTF-8, no NUL byte, no DTD (``<!DOCTYPE``/
  ``<!ENTITY``: a URDF needs none, and entities can expand without bound);
- well-formed XML with a ``<robot>`` root;
- links and joints named, each name unique; every joint has a ``parent`` and a ``child`` that
  are links of the file;
- the tree: each link the child of at most one joint, no cycle, exactly one root link;
- numbers: each ``origin`` ``xyz``/``rpy`` and ``axis`` three finite numbers (an axis not zero),
  joint ``limit`` attributes finite with ``lower <= upper``; in each ``inertial``, a mass that
  is finite and > 0 (at most 1e9 kg) and an inertia matrix (kg m^2) that is finite, positive
  definite and satisfies the triangle inequality of principal moments (``I1 + I2 >= I3``, a
  tolerance of :data:`TRIANGLE_TOLERANCE` relative). An all-zero inertia is accepted as a point
  mass, and with mass 0 as a massless link written out (as in some published URDFs).

:func:`tree_extent` gives a length of the robot (m) for plausibility checks.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np

from ..base.errors import FileFormatError, ImplausibleValueError
from .yaml_loader import decode_utf8

__all__ = ["MAX_URDF_BYTES", "TRIANGLE_TOLERANCE", "UrdfSummary", "check_urdf", "tree_extent"]

#: Largest URDF accepted (bytes).
MAX_URDF_BYTES = 10_000_000
#: Relative slack of the triangle inequality ``I1 + I2 >= (1 - tol) I3`` (a thin rod or flat
#: plate sits exactly on it).
TRIANGLE_TOLERANCE = 1e-6


@dataclass(frozen=True)
class UrdfSummary:
    """What :func:`check_urdf` learnt: the root link, and each joint's (parent, child, origin xyz)."""

    root: str
    joints: dict[str, tuple[str, str, np.ndarray]]


def _numbers(text: str | None, count: int, source: str, where: str, default: str | None = None) -> np.ndarray:
    """``count`` finite numbers from an attribute value (``None``: ``default``)."""
    if text is None:
        if default is None:
            raise FileFormatError(source, where, "is missing")
        text = default
    parts = text.split()
    wanted = "a number" if count == 1 else f"{count} numbers"
    try:
        values = np.array([float(p) for p in parts])
    except ValueError:
        raise ImplausibleValueError(source, where, f"must be {wanted}, got {_short(text)!r}") from None
    if values.size != count:
        raise ImplausibleValueError(source, where, f"must be {wanted}, got {values.size} ({_short(text)!r})")
    if not np.all(np.isfinite(values)):
        raise ImplausibleValueError(source, where, f"must be finite, got {_short(text)!r}")
    return values


def _short(text: str, limit: int = 60) -> str:
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _check_inertial(inertial: ET.Element, source: str, link: str) -> None:
    where = f"link {link!r} inertial"
    mass_element = inertial.find("mass")
    if mass_element is None:
        raise FileFormatError(source, where, "has no <mass value=...>")
    mass = float(_numbers(mass_element.get("value"), 1, source, f"{where} mass value")[0])
    if mass < 0.0:
        raise ImplausibleValueError(source, f"{where} mass", f"must be > 0 kg, got {mass:g} (omit <inertial> for a massless link)")
    if mass > 1e9:
        raise ImplausibleValueError(source, f"{where} mass", f"{mass:g} kg is beyond the sane limit 1e9 kg")
    origin = inertial.find("origin")
    if origin is not None:
        _numbers(origin.get("xyz"), 3, source, f"{where} origin xyz", "0 0 0")
        _numbers(origin.get("rpy"), 3, source, f"{where} origin rpy", "0 0 0")
    element = inertial.find("inertia")
    if element is None:
        raise FileFormatError(source, where, "has no <inertia .../>")
    values = {}
    for name in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz"):
        values[name] = float(_numbers(element.get(name), 1, source, f"{where} inertia {name}", "0")[0])
    matrix = np.array(
        [
            [values["ixx"], values["ixy"], values["ixz"]],
            [values["ixy"], values["iyy"], values["iyz"]],
            [values["ixz"], values["iyz"], values["izz"]],
        ]
    )
    scale = float(np.max(np.abs(matrix)))
    if not math.isfinite(scale) or scale > 1e12:
        raise ImplausibleValueError(source, f"{where} inertia", f"entries up to {scale:g} kg m^2 are beyond the sane limit 1e12")
    if scale == 0.0:  # a point mass, or (mass 0) a massless link written out
        return
    if mass == 0.0:
        raise ImplausibleValueError(source, f"{where} mass", "is 0 kg with a non-zero inertia; a body with inertia has a mass > 0")
    principal = np.linalg.eigvalsh(matrix)
    if principal[0] <= 0.0:
        raise ImplausibleValueError(
            source,
            f"{where} inertia",
            f"must be positive definite; principal moments {', '.join(f'{v:.4g}' for v in principal)} kg m^2",
        )
    if principal[0] + principal[1] < (1.0 - TRIANGLE_TOLERANCE) * principal[2]:
        raise ImplausibleValueError(
            source,
            f"{where} inertia",
            f"violates the triangle inequality I1 + I2 >= I3 of a rigid body: principal moments {', '.join(f'{v:.4g}' for v in principal)} kg m^2",
        )


def _check_joint_numbers(joint: ET.Element, source: str, name: str) -> np.ndarray:
    where = f"joint {name!r}"
    origin = joint.find("origin")
    xyz = np.zeros(3)
    if origin is not None:
        xyz = _numbers(origin.get("xyz"), 3, source, f"{where} origin xyz", "0 0 0")
        _numbers(origin.get("rpy"), 3, source, f"{where} origin rpy", "0 0 0")
    axis = joint.find("axis")
    if axis is not None:
        values = _numbers(axis.get("xyz"), 3, source, f"{where} axis xyz", "1 0 0")
        if not np.any(values):
            raise ImplausibleValueError(source, f"{where} axis xyz", "must not be the zero vector")
    limit = joint.find("limit")
    if limit is not None:
        bounds = {}
        for attribute in ("lower", "upper", "effort", "velocity"):
            if limit.get(attribute) is not None:
                bounds[attribute] = float(_numbers(limit.get(attribute), 1, source, f"{where} limit {attribute}")[0])
        if "lower" in bounds and "upper" in bounds and bounds["lower"] > bounds["upper"]:
            raise ImplausibleValueError(source, f"{where} limit", f"lower {bounds['lower']:g} exceeds upper {bounds['upper']:g}")
    return xyz


def check_urdf(urdf: str | bytes, source: str) -> UrdfSummary:
    """Check a URDF (text or bytes) as the module docstring says.

    Args:
        source: the file (or origin) named in every message.

    Raises:
        FileFormatError: not UTF-8, too large, a DTD, not well-formed, a broken tree.
        ImplausibleValueError: a number out of its range (mass, inertia, origin, axis, limit).
    """
    size = len(urdf)
    if size > MAX_URDF_BYTES:
        raise FileFormatError(source, "", f"is {size} bytes; a URDF may be at most {MAX_URDF_BYTES} bytes")
    text = decode_utf8(urdf, source, what="URDF") if isinstance(urdf, bytes) else urdf
    if "\x00" in text:
        raise FileFormatError(source, "", f"the URDF contains a NUL character (offset {text.index(chr(0))})")
    if "<!DOCTYPE" in text or "<!ENTITY" in text:
        raise FileFormatError(source, "", "the URDF has a DTD (<!DOCTYPE or <!ENTITY); a URDF needs none")
    try:
        root = ET.fromstring(text)
    except ET.ParseError as error:
        line, column = error.position
        reason = str(error).split(":")[0]
        raise FileFormatError(source, "", f"invalid URDF: not well-formed XML ({reason} at line {line}, column {column + 1})") from None
    if root.tag != "robot":
        raise FileFormatError(source, "", f"the root element must be <robot>, got <{_short(root.tag)}>")
    links: list[str] = []
    for element in root.findall("link"):
        name = element.get("name")
        if not name:
            raise FileFormatError(source, "link", "a <link> has no name")
        if name in links:
            raise FileFormatError(source, f"link {name!r}", "is defined twice")
        links.append(name)
        inertial = element.find("inertial")
        if inertial is not None:
            _check_inertial(inertial, source, name)
    if not links:
        raise FileFormatError(source, "", "the URDF has no <link>")
    link_set = set(links)
    joints: dict[str, tuple[str, str, np.ndarray]] = {}
    parent_joint: dict[str, str] = {}
    for element in root.findall("joint"):
        name = element.get("name")
        if not name:
            raise FileFormatError(source, "joint", "a <joint> has no name")
        if name in joints:
            raise FileFormatError(source, f"joint {name!r}", "is defined twice")
        ends = {}
        for end in ("parent", "child"):
            tag = element.find(end)
            link = tag.get("link") if tag is not None else None
            if not link:
                raise FileFormatError(source, f"joint {name!r}", f"has no <{end} link=...>")
            if link not in link_set:
                raise FileFormatError(source, f"joint {name!r} {end}", f"names link {_short(link)!r}, which the URDF does not define")
            ends[end] = link
        if ends["parent"] == ends["child"]:
            raise FileFormatError(source, f"joint {name!r}", f"joins link {ends['child']!r} to itself")
        if ends["child"] in parent_joint:
            raise FileFormatError(
                source,
                f"joint {name!r}",
                f"link {ends['child']!r} has two parents (joints {parent_joint[ends['child']]!r} and {name!r}); a URDF must be a tree "
                "(close loops in the spec's closures instead)",
            )
        parent_joint[ends["child"]] = name
        joints[name] = (ends["parent"], ends["child"], _check_joint_numbers(element, source, name))
    roots = [link for link in links if link not in parent_joint]
    if not roots:
        raise FileFormatError(source, "", "the joints form a cycle: every link has a parent, so there is no root link")
    if len(roots) > 1:
        raise FileFormatError(source, "", f"{len(roots)} root links ({', '.join(map(repr, roots[:5]))}); a URDF tree has exactly one")
    # every link must hang from the root; a link that does not lies on a cycle
    children: dict[str, list[str]] = {}
    for parent, child, _ in joints.values():
        children.setdefault(parent, []).append(child)
    reached, stack = {roots[0]}, [roots[0]]
    while stack:
        for child in children.get(stack.pop(), []):
            if child not in reached:
                reached.add(child)
                stack.append(child)
    unreached = [link for link in links if link not in reached]
    if unreached:
        link = unreached[0]
        raise FileFormatError(source, f"joint {parent_joint[link]!r}", f"closes a cycle: link {link!r} is not reachable from the root link {roots[0]!r}")
    return UrdfSummary(roots[0], joints)


def tree_extent(summary: UrdfSummary) -> float:
    """The longest path from the root link to any joint, summing joint-origin offsets (m): an
    upper bound of the robot's reach at its zero configuration, used as its size."""
    by_child = {child: (parent, xyz) for parent, child, xyz in summary.joints.values()}
    depth: dict[str, float] = {summary.root: 0.0}

    def reach(link: str) -> float:
        chain = []
        while link not in depth:
            chain.append(link)
            link = by_child[link][0]
        total = depth[link]
        for name in reversed(chain):
            total += float(np.linalg.norm(by_child[name][1]))
            depth[name] = total
        return total

    return max((reach(child) for child in by_child), default=0.0)
