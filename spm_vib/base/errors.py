"""The exception tree of spm_vib: every error a user can cause is a :class:`SpmVibError`.

Each message names what is at fault (file, field, chain, joint, wrench or pose) and, where
there is a closed set of valid values, lists them. The same facts are fields of the error
(:data:`ERROR_FIELDS`, ``None`` where they do not apply), so that a program reads
``error.field`` or ``error.pose`` instead of parsing the message; an error pickles with its
type, message and fields (sweeps return the failures of their workers so).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

__all__ = [
    "ERROR_FIELDS",
    "AssemblyError",
    "DescriptionError",
    "FileFormatError",
    "ImplausibleValueError",
    "InvalidArgumentError",
    "MissingDependencyError",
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
    "at_pose",
    "check_choice",
    "shown",
]


#: The fields every :class:`SpmVibError` carries besides its message:
#:
#: - ``file``: the file (or other origin, such as ``"<in memory>"``) of a description;
#: - ``field``: the field or argument at fault, as a dotted path (``chains[2].joints[0]``,
#:   ``normalisation``);
#: - ``pose``: the pose at fault, as a dict of coordinate names to values (m, rad);
#: - ``chain``, ``joint``, ``wrench``: names from the robot's spec;
#: - ``value``: the offending value, as given (for a value that cannot be pickled, its repr
#:   once pickled).
ERROR_FIELDS: tuple[str, ...] = ("file", "field", "pose", "chain", "joint", "wrench", "value")


class SpmVibError(Exception):
    """Root of every error raised on purpose by spm_vib.

    Args:
        message: what is wrong, for a person (``str(error)``).
        file, field, pose, chain, joint, wrench, value: what it is about (:data:`ERROR_FIELDS`).
    """

    file: str | None
    field: str | None
    pose: dict[str, float] | None
    chain: str | None
    joint: str | None
    wrench: str | None
    value: Any

    def __init__(
        self,
        message: str = "",
        *,
        file: str | None = None,
        field: str | None = None,
        pose: dict[str, float] | None = None,
        chain: str | None = None,
        joint: str | None = None,
        wrench: str | None = None,
        value: Any = None,
    ) -> None:
        super().__init__(message)
        self.file, self.field, self.chain, self.joint, self.wrench, self.value = file, field, chain, joint, wrench, value
        self.pose = None if pose is None else {str(k): float(v) for k, v in pose.items()}

    @property
    def message(self) -> str:
        """The message alone (``str(error)``)."""
        return str(self.args[0]) if self.args else ""

    @property
    def fields(self) -> dict[str, Any]:
        """The fields of :data:`ERROR_FIELDS` that are set."""
        return {name: getattr(self, name) for name in ERROR_FIELDS if getattr(self, name, None) is not None}

    @classmethod
    def rebuilt(cls, message: str, fields: Mapping[str, Any] | None = None) -> SpmVibError:
        """An error of this type with ``message`` and ``fields`` (:data:`ERROR_FIELDS`; missing
        ones ``None``), whatever this type's constructor takes: what an unpickled error and a
        saved sweep's failure (:meth:`~spm_vib.sweeps.sweep.SweepResult.error`) are made of."""
        error = cls.__new__(cls)
        Exception.__init__(error, message)
        for name in ERROR_FIELDS:
            setattr(error, name, (fields or {}).get(name))
        return error

    def __reduce__(self) -> tuple[Any, ...]:
        state = dict(self.__dict__)
        if not _plain(state.get("value")):
            state["value"] = shown(state["value"])
        return (type(self).rebuilt, (self.message,), state)


def _plain(value: object) -> bool:
    """Numbers, strings, ``None`` and tuples or lists of them: what pickles anywhere."""
    if isinstance(value, (list, tuple)):
        return all(_plain(v) for v in value)
    return value is None or isinstance(value, (bool, int, float, complex, str, bytes))


class DescriptionError(SpmVibError):
    """A robot description (URDF or spec) is missing, malformed or inconsistent.

    Args:
        source: the file (or other origin) of the description.
        field: the field at fault, as a dotted path (e.g. ``chains[2].closure.chain_frame``).
        problem: what is wrong with it.
    """

    def __init__(self, source: str, field: str, problem: str, **about: Any) -> None:
        where = f"{source}: {field}" if field else source
        super().__init__(f"{where}: {problem}", file=source, field=field or None, **about)
        self.problem = problem

    @property
    def source(self) -> str:
        """The file (or other origin) of the description: :attr:`file`."""
        return self.file or ""


class FileFormatError(DescriptionError):
    """A description file that cannot be read as what it claims to be: not a regular file, too
    large, not UTF-8, not well-formed YAML or XML, nested too deep, or too many YAML aliases."""


class UnknownKeyError(DescriptionError):
    """A spec mapping holds a key spm_vib does not read (or a key given twice); the message
    suggests the nearest valid key."""


class ImplausibleValueError(DescriptionError):
    """A number of a description (mass, inertia, stiffness, damping, clearance, origin) that is
    not finite or lies outside its physically sane range (stated in the message)."""


class UnknownRobotError(DescriptionError):
    """A robot name that is neither a bundled robot nor a path to a spec file."""

    def __init__(self, name: str, valid_names: tuple[str, ...]) -> None:
        super().__init__(
            name if len(name) <= 120 else name[:117] + "...",
            "",
            "not a bundled robot nor an existing spec file; bundled robots: " + ", ".join(valid_names),
            value=name,
        )


class AssemblyError(SpmVibError):
    """A pose at which the mechanism cannot be (or must not be) assembled."""


class PoseOutsideWorkspaceError(AssemblyError):
    """A requested pose lies outside the robot's declared workspace."""


class UnreachablePoseError(AssemblyError):
    """No configuration closes every chain at the pose, or one needs a joint out of its range."""


class SingularPoseError(AssemblyError):
    """The pose is singular: a chain Jacobian or the closure equations lose rank."""


class ModelError(SpmVibError):
    """The dynamic or vibration model cannot give a meaningful answer for this input."""


class UnstableModelError(ModelError):
    """The stiffness matrix leaves a platform motion without stiffness (rank deficient)."""


class ResonanceError(ModelError):
    """An excitation frequency equals a natural frequency of an undamped mode."""


class NonFiniteResultError(ModelError):
    """A computed result (modes, damped modes, VRI, response) that is not finite; the message
    names the input that produced it."""


def at_pose(error: ModelError, label: str, pose: dict[str, float] | None = None) -> ModelError:
    """``error`` (of the modes or the VRI, which see only matrices) with the robot and pose
    ``label`` names (``"<robot> at <pose>"``) in front of its message, of the same type and
    with the same fields, and ``pose`` (coordinate name -> m or rad) if given."""
    return type(error)(f"{label}: {error}", **{**error.fields, **({"pose": pose} if pose is not None else {})})


class InvalidArgumentError(SpmVibError, ValueError):
    """An argument of an API call outside its valid set."""


class WorkloadError(InvalidArgumentError):
    """A request whose estimated run time or memory is unreasonable; the message gives the
    estimate and the option that allows it."""


class WorkerError(SpmVibError):
    """A worker process of a sweep's local pool or of its client (a process pool, a Dask cluster)
    ended before it returned its chunks (killed, say by the system when memory ran out); the
    sweep returns nothing rather than part of its poses."""


class MissingDependencyError(SpmVibError):
    """A feature needs a package of one of spm_vib's optional extras that is not installed; the
    message names the extra (``pip install "spm_vib[viewer]"``)."""


class OutputPathError(SpmVibError):
    """A requested output file cannot be written (missing or unwritable directory, a directory
    in its place, the same path requested twice); checked before any computation."""


def shown(value: object) -> str:
    """``repr(value)`` for a message, never raising: an int too long for ``repr`` (over 4,300
    digits) is shown by its size."""
    try:
        return repr(value)
    except ValueError:
        return f"an int of {value.bit_length()} bits" if isinstance(value, int) else f"a {type(value).__name__}"


def check_choice(name: str, value: str, valid: tuple[str, ...]) -> str:
    """Return ``value`` if it is one of ``valid``, else raise :class:`InvalidArgumentError`."""
    if value not in valid:
        raise InvalidArgumentError(f"{name} must be one of {', '.join(valid)}, got {shown(value)}", field=name, value=value)
    return value
