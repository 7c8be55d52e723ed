"""spm_vib: vibration analysis of spatial parallel robots by screw theory, on Pinocchio.

Typical use::

    import spm_vib
    robot = spm_vib.load_robot("tricept")
    model = spm_vib.vibration_model(robot, {"tool_x": 0.0, "tool_y": 0.0, "tool_z": 1.2})
    model.modes().frequencies_hz, model.vri()

Conventions (SI units, twists ``[w; v]``, platform coordinates) are in
:mod:`spm_vib.base.conventions` and ``docs/conventions.md``.

The names below are imported when first used (PEP 562): ``import spm_vib`` itself imports none
of the numerics (numpy, Pinocchio, numba), so ``spm-vib --help`` answers without them.
"""

from __future__ import annotations

import importlib

#: True for type checkers (mypy and pyright read any ``TYPE_CHECKING`` so), which see the names
#: below; not :data:`typing.TYPE_CHECKING`, whose import would be this module's only real work.
TYPE_CHECKING = False
if TYPE_CHECKING:
    from .base.errors import (
        AssemblyError,
        DescriptionError,
        FileFormatError,
        ImplausibleValueError,
        InvalidArgumentError,
        ModelError,
        NonFiniteResultError,
        OutputPathError,
        PoseOutsideWorkspaceError,
        ResonanceError,
        SingularPoseError,
        SpmVibError,
        UnknownKeyError,
        UnknownRobotError,
        UnreachablePoseError,
        UnstableModelError,
        WorkerError,
        WorkloadError,
    )
    from .base.options import DIRECTION_NAMES
    from .base.pose import Pose
    from .description.builder import build_robot
    from .description.catalog import bundled_robot_names
    from .description.mechanism import Mechanism
    from .importers import import_robot
    from .mechanism.assembly import Configuration, assemble
    from .mechanism.dynamics import mass_matrix, platform_acceleration, velocity_terms
    from .mechanism.kinematics import mechanism_kinematics
    from .mechanism.loading import load_description, load_robot
    from .mechanism.wrench_derivation import derived_wrench_system, wrenches_yaml
    from .sweeps.sweep import SweepResult, sweep_design, sweep_poses, workspace_grid
    from .sweeps.worker_pool import close_workers
    from .vibration.model import StructuralModel, VibrationModel, vibration_model
    from .vibration.vri import VriOptions

__all__ = [
    "DIRECTION_NAMES",
    "AssemblyError",
    "Configuration",
    "DescriptionError",
    "FileFormatError",
    "ImplausibleValueError",
    "InvalidArgumentError",
    "Mechanism",
    "ModelError",
    "NonFiniteResultError",
    "OutputPathError",
    "Pose",
    "PoseOutsideWorkspaceError",
    "ResonanceError",
    "SingularPoseError",
    "SpmVibError",
    "StructuralModel",
    "SweepResult",
    "UnknownKeyError",
    "UnknownRobotError",
    "UnreachablePoseError",
    "UnstableModelError",
    "VibrationModel",
    "VriOptions",
    "WorkerError",
    "WorkloadError",
    "assemble",
    "build_robot",
    "bundled_robot_names",
    "close_workers",
    "derived_wrench_system",
    "import_robot",
    "load_description",
    "load_robot",
    "mass_matrix",
    "mechanism_kinematics",
    "platform_acceleration",
    "sweep_design",
    "sweep_poses",
    "velocity_terms",
    "vibration_model",
    "workspace_grid",
    "wrenches_yaml",
]

#: The public names by the module (of this package) that defines them.
_SOURCES: dict[str, tuple[str, ...]] = {
    ".base.options": ("DIRECTION_NAMES",),
    ".base.errors": (
        "AssemblyError",
        "DescriptionError",
        "FileFormatError",
        "ImplausibleValueError",
        "InvalidArgumentError",
        "ModelError",
        "NonFiniteResultError",
        "OutputPathError",
        "PoseOutsideWorkspaceError",
        "ResonanceError",
        "SingularPoseError",
        "SpmVibError",
        "UnknownKeyError",
        "UnknownRobotError",
        "UnreachablePoseError",
        "UnstableModelError",
        "WorkerError",
        "WorkloadError",
    ),
    ".base.pose": ("Pose",),
    ".description.builder": ("build_robot",),
    ".description.catalog": ("bundled_robot_names",),
    ".description.mechanism": ("Mechanism",),
    ".importers": ("import_robot",),
    ".mechanism.assembly": ("Configuration", "assemble"),
    ".mechanism.dynamics": ("mass_matrix", "platform_acceleration", "velocity_terms"),
    ".mechanism.kinematics": ("mechanism_kinematics",),
    ".mechanism.loading": ("load_description", "load_robot"),
    ".mechanism.wrench_derivation": ("derived_wrench_system", "wrenches_yaml"),
    ".sweeps.sweep": ("SweepResult", "sweep_design", "sweep_poses", "workspace_grid"),
    ".sweeps.worker_pool": ("close_workers",),
    ".vibration.model": ("StructuralModel", "VibrationModel", "vibration_model"),
    ".vibration.vri": ("VriOptions",),
}
_MODULE_OF: dict[str, str] = {name: module for module, names in _SOURCES.items() for name in names}


def __getattr__(name: str) -> object:
    """A public name, imported from its module on first use (and kept here for the next)."""
    module = _MODULE_OF.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(module, __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    """The module's names with the public ones not yet imported."""
    return sorted(set(globals()) | set(__all__))
