"""Loading robots: bundled ones by name, a user's by the path of its spec file.

The bundled robots live in the package ``spm_vib.robots`` (the source tree's ``robots/``
folder), so they resolve from an installed package as well as from a checkout.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path
from typing import Any

from ..errors import UnknownRobotError
from .mechanism import Mechanism
from .spec import parse_spec

__all__ = ["bundled_robot_names", "load_description", "load_robot", "robot_spec_path"]


def _robots_root() -> Path:
    try:
        return Path(str(resources.files("spm_vib.robots")))
    except ModuleNotFoundError:  # imported from a source checkout that is not installed
        return Path(__file__).resolve().parents[2] / "robots"


def bundled_robot_names() -> tuple[str, ...]:
    """Names of the robots shipped with spm_vib, sorted."""
    root = _robots_root()
    return tuple(sorted(p.name for p in root.iterdir() if (p / f"{p.name}.yaml").is_file()))


def robot_spec_path(name_or_path: str | Path) -> Path:
    """The spec file of a bundled robot name, or ``name_or_path`` itself if it is a file.

    Raises:
        UnknownRobotError: listing the bundled robots.
    """
    candidate = _robots_root() / str(name_or_path) / f"{name_or_path}.yaml"
    if _is_file(candidate):
        return candidate
    path = Path(name_or_path)
    if _is_file(path):
        return path
    raise UnknownRobotError(str(name_or_path), bundled_robot_names())


def _is_file(path: Path) -> bool:
    """``path.is_file()``, False for a name the OS rejects (too long, a NUL byte)."""
    try:
        return path.is_file()
    except (OSError, ValueError):
        return False


def _validated(mechanism: Mechanism) -> Mechanism:
    from ..kinematics import mechanism_kinematics
    from ..wrench_system import check_distinct_wrenches, check_wrench_reciprocity

    kinematics = mechanism_kinematics(mechanism, mechanism.home)
    check_wrench_reciprocity(kinematics)
    check_distinct_wrenches(kinematics)
    return mechanism


def load_robot(name_or_path: str | Path) -> Mechanism:
    """Load a robot (bundled name or spec path), assemble it at home and check its wrenches.

    Raises:
        DescriptionError: a bad file or field (named in the message).
        AssemblyError: the home pose cannot be assembled.
    """
    return _validated(Mechanism.from_spec_file(robot_spec_path(name_or_path)))


def load_description(urdf_xml: str, spec_data: dict[str, Any], source: str = "<in memory>") -> Mechanism:
    """Load a robot from a URDF string and a spec mapping (e.g. from the parametric builder)."""
    return _validated(Mechanism(parse_spec(spec_data, source), urdf_xml, f"{source} (URDF)"))
