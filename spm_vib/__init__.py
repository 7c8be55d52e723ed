"""spm_vib: vibration analysis of spatial parallel robots by screw theory, on Pinocchio.

Typical use::

    import spm_vib
    robot = spm_vib.load_robot("tricept")
    model = spm_vib.vibration_model(robot, {"tool_x": 0.0, "tool_y": 0.0, "tool_z": 1.2})
    model.modes().frequencies_hz, model.vri()

Conventions (SI units, twists ``[w; v]``, platform coordinates) are in
:mod:`spm_vib.conventions` and ``docs/conventions.md``.
"""

from .assembly import Configuration, assemble
from .conventions import DIRECTION_NAMES
from .description.builder import build_robot
from .description.catalog import bundled_robot_names
from .description.mechanism import Mechanism
from .dynamics import mass_matrix, platform_acceleration, velocity_terms
from .errors import (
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
from .importers import import_robot
from .kinematics import mechanism_kinematics
from .loading import load_description, load_robot
from .pose import Pose
from .sweep import SweepResult, sweep_design, sweep_poses, workspace_grid
from .vibration.model import StructuralModel, VibrationModel, vibration_model
from .vibration.vri import VriOptions
from .worker_pool import close_workers
from .wrench_derivation import derived_wrench_system, wrenches_yaml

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
