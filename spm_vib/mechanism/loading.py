"""Loading a robot: read its description, assemble its home pose, check its wrenches.

This is the layer above the description (:mod:`spm_vib.description`, which only resolves
names) and the algorithms (:mod:`spm_vib.mechanism.assembly`, :mod:`spm_vib.mechanism.kinematics`,
:mod:`spm_vib.mechanism.wrench_system`): it may import both. The assembled home is cached by
:func:`spm_vib.mechanism.assembly.home_configuration` (``Mechanism.home``).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ..base.errors import InvalidArgumentError
from ..description.catalog import bundled_robot_names, robot_spec_path
from ..description.mechanism import Mechanism
from ..description.spec import parse_spec
from .assembly import home_configuration
from .kinematics import mechanism_kinematics
from .wrench_system import check_distinct_wrenches, check_wrench_reciprocity

__all__ = ["load_description", "load_robot", "validated"]


def validated(mechanism: Mechanism) -> Mechanism:
    """Assemble ``mechanism`` at home and check its wrenches there (reciprocity, no wrench
    listed twice); return it.

    Raises:
        AssemblyError: the home pose cannot be assembled.
        DescriptionError: a wrench that is not reciprocal to its chain, or listed twice.
    """
    kinematics = mechanism_kinematics(mechanism, home_configuration(mechanism))
    check_wrench_reciprocity(kinematics)
    check_distinct_wrenches(kinematics)
    return mechanism


def load_robot(name_or_path: str | Path, *, parameters: Mapping[str, Any] | None = None) -> Mechanism:
    """Load a robot (bundled name or spec path), assemble it at home and check its wrenches.

    Args:
        parameters: numbers of the description to set first, by parameter path
            (:mod:`spm_vib.description.parameter_paths`), e.g.
            ``{"wrenches.leg1_actuation.stiffness": 2e8, "wrenches.*.damping": 0.0}``.

    Raises:
        InvalidArgumentError: neither a str nor a path.
        UnknownRobotError: no bundled robot of that name and no such file.
        DescriptionError: a bad file or field (named in the message).
        AssemblyError: the home pose cannot be assembled.
    """
    if not isinstance(name_or_path, (str, os.PathLike)):
        raise InvalidArgumentError(f"a robot is a bundled name ({', '.join(bundled_robot_names())}) or a spec path, got {type(name_or_path).__name__}")
    if parameters is not None and not isinstance(parameters, Mapping):
        raise InvalidArgumentError(f"parameters must be a mapping of parameter paths to values, got {type(parameters).__name__}", field="parameters")
    return validated(Mechanism.from_spec_file(robot_spec_path(name_or_path), parameters))


def load_description(urdf_xml: str, spec_data: dict[str, Any], source: str = "<in memory>") -> Mechanism:
    """Load a robot from a URDF string and a spec mapping (e.g. from the parametric builder);
    assembled and checked as :func:`load_robot`."""
    return validated(Mechanism(parse_spec(spec_data, source), urdf_xml, f"{source} (URDF)"))
