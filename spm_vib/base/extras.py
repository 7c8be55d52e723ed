"""The optional extras of spm_vib and the check that one is installed before a feature uses it.

The computing core (models, modes, sweeps, the command line's text and JSON outputs) needs only
Pinocchio, numpy, numba, scipy and PyYAML. What draws needs more, in extras of the package:

- ``viewer``: meshcat, yourdfpy, trimesh and pycollada, for ``spm-vib show`` and the meshcat
  animation of mode shapes with the robot's meshes;
- ``plots``: matplotlib, for every ``--png`` figure and :mod:`spm_vib.display.plots`.
"""

from __future__ import annotations

import importlib.util

from .errors import MissingDependencyError

__all__ = ["EXTRAS", "require_extra"]

#: The modules each extra brings (import names).
EXTRAS: dict[str, tuple[str, ...]] = {
    "viewer": ("meshcat", "yourdfpy", "trimesh", "collada"),
    "plots": ("matplotlib",),
}


def require_extra(extra: str, for_what: str) -> None:
    """Return if every module of ``extra`` can be imported, else name the extra to install.

    Raises:
        MissingDependencyError: naming ``for_what``, the missing modules and the pip command.
    """
    missing = [name for name in EXTRAS[extra] if importlib.util.find_spec(name) is None]
    if missing:
        raise MissingDependencyError(f'{for_what} needs the {extra!r} extra ({", ".join(missing)} not installed): pip install "spm_vib[{extra}]"', field=extra)
