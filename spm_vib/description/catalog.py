"""Where robots are: bundled ones by name, a user's by the path of its spec file.

Loading them (assembling the home pose and checking the wrenches, which needs the algorithms
above this layer) is :mod:`spm_vib.mechanism.loading`. The bundled robots live in the package ``spm_vib.robots`` (the source tree's ``robots/``
folder), so they resolve from an installed package as well as from a checkout.
"""

from __future__ import annotations

from importlib.util import find_spec
from pathlib import Path

from ..base.errors import UnknownRobotError

__all__ = ["bundled_robot_names", "robot_spec_path"]


def _robots_root() -> Path:
    """The folder of the package ``spm_vib.robots``, found as the import system finds it (not by
    :mod:`importlib.resources`, whose import, 20-30 ms of zipfile, tempfile and more, would be a
    large part of what ``spm-vib --help`` takes)."""
    spec = find_spec("spm_vib.robots")
    if spec is None or not spec.submodule_search_locations:  # imported from a source checkout that is not installed
        return Path(__file__).resolve().parents[2] / "robots"
    return Path(next(iter(spec.submodule_search_locations)))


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
