"""spm_vib: vibration analysis of spatial parallel robots by screw theory, on Pinocchio.

Typical use::

    import spm_vib
    robot = spm_vib.load_robot("tricept")
    model = spm_vib.vibration_model(robot, {"tool_x": 0.0, "tool_y": 0.0, "tool_z": 1.2})
    model.modes().frequencies_hz, model.vri()

Conventions (SI units, twists ``[w; v]``, platform coordinates) are in
:mod:`spm_vib.base.conventions` and ``docs/conventions.md``.
"""

from .base.conventions import DIRECTION_NAMES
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
