"""Parameter paths: one grammar for naming a number of a robot's description.

A path is dotted, from the spec's top: ``wrenches.NAME.FIELD`` is the ``FIELD`` (``stiffness``,
``damping`` or ``clearance``, in the spec's units) of the wrench ``NAME``, and ``*`` in place
of a name is every wrench. ``spm_vib.load_robot(robot, parameters={path: value})`` and the
command line's ``--set PATH=VALUE`` set them before the spec is read, so a value is checked as
the same value written in the file would be (its type and its plausible range, naming the
field it lands in).
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from typing import Any

from ..base.errors import UnknownKeyError

__all__ = ["WRENCH_FIELDS", "apply_parameters"]

#: The fields of a wrench a path may set.
WRENCH_FIELDS: tuple[str, ...] = ("stiffness", "damping", "clearance")
_FORMS = "wrenches.NAME.FIELD or wrenches.*.FIELD with FIELD one of " + ", ".join(WRENCH_FIELDS)


def apply_parameters(data: Any, parameters: Mapping[str, Any], source: str) -> Any:
    """A copy of the spec mapping ``data`` (as read from YAML) with every path of ``parameters``
    set to its value; ``data`` itself is not changed.

    Raises:
        UnknownKeyError: a path that is not of this grammar, or names no wrench of the spec
            (``field`` is the path; the message lists the forms or the wrenches).
    """
    data = copy.deepcopy(data)
    wrenches = data.get("wrenches") if isinstance(data, dict) else None
    for path, value in parameters.items():
        parts = str(path).split(".")
        if len(parts) != 3 or parts[0] != "wrenches" or parts[2] not in WRENCH_FIELDS:
            raise UnknownKeyError(source, str(path), f"not a parameter path; the paths are {_FORMS}", value=str(path))
        entries = [w for w in wrenches or () if isinstance(w, dict) and parts[1] in ("*", w.get("name"))]
        if not entries:
            names = ", ".join(str(w.get("name")) for w in wrenches or () if isinstance(w, dict))
            raise UnknownKeyError(source, str(path), f"no wrench named {parts[1]!r}; wrenches: {names or 'none'}", wrench=parts[1])
        for entry in entries:
            entry[parts[2]] = value
    return data
