"""Sweeps of the vibration model over many poses and over a design parameter (section 4.3).

:func:`workspace_grid` lays a grid over a robot's workspace box, :func:`sweep_poses` evaluates
the vibration model (natural frequencies, local VRI) at every target, a chunk of
:data:`CHUNK_SIZE` targets as one stack (:data:`CHUNK_SIZE` says where each assembly starts), and :func:`sweep_design` rebuilds a
benchmark robot for each value of one of its parameters and sweeps it. A pose that cannot be
evaluated (outside the workspace, unreachable, singular, unstable) is kept, marked
``ok=False`` with its reason; its numbers are NaN.

Results are :class:`SweepResult` objects: arrays per pose, the global VRI (Eq. 55) and
``.npz`` / ``.csv`` output.
"""

from __future__ import annotations

import csv
import inspect
import itertools
import json
import sys
import time
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from concurrent.futures.process import BrokenProcessPool
from contextlib import ExitStack
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from ..base import errors
from ..base.conventions import DIRECTION_NAMES
from ..base.errors import (
    AssemblyError,
    DescriptionError,
    InvalidArgumentError,
    ModelError,
    PoseOutsideWorkspaceError,
    SpmVibError,
    WorkerError,
    at_pose,
    check_choice,
    shown,
)
from ..base.finite import finite_number, finite_vector, require_finite
from ..base.options import Metric, ModelKind, Normalisation, Offset, Rows
from ..base.pose import COORDINATE_NAMES, Pose, pose_coordinates, trusted_pose
from ..description.mechanism import Mechanism, check_mechanism, check_unedited
from ..mechanism.assembly import (
    CheckedTargets,
    Target,
    assemble_from_neighbours,
    checked_targets,
    home_configuration,
    target_coordinate_names,
    target_list,
)
from ..mechanism.kinematics import METRICS
from ..mechanism.loading import load_description
from ..mechanism.wrench_system import ROW_KINDS
from ..numerics.rotations import rpy_from_rotation
from ..vibration.model import MODEL_KINDS, VibrationModel, vibration_model, vibration_model_stack
from ..vibration.modes import undamped_modes_stack
from ..vibration.tool_stiffness import tool_stiffness
from ..vibration.vri import VriArray, VriOptions, free_vri_stack
from .allocator import keep_freed_memory
from .transport import RobotDescription
from .worker_pool import check_workers, kept_pool, lost_worker

__all__ = [
    "CHUNK_SIZE",
    "QUANTITIES",
    "DesignSweep",
    "Executor",
    "SweepResult",
    "grid_coordinates",
    "pose_quantities",
    "sweep_design",
    "sweep_poses",
    "workspace_grid",
]

_SIX_DOF_COORDINATES: tuple[str, ...] = COORDINATE_NAMES[:6]
_GRID_AXES = 2  # a workspace grid is a map over two coordinates


# --- grids -------------------------------------------------------------------------------


#: Most poses :func:`workspace_grid` makes (each target a dict or Pose of about 0.5 kB).
MAX_GRID_POSES = 10_000_000


def _checked_fixed(fixed: object) -> dict[str, float]:
    """``fixed`` as a dict of coordinate names to finite floats (m, rad)."""
    if fixed is None:
        return {}
    if not isinstance(fixed, Mapping):
        raise InvalidArgumentError(f"fixed must be a mapping of coordinate names to values (m, rad), got {type(fixed).__name__}")
    checked = {}
    for name in fixed:
        checked[str(name)] = finite_number(f"fixed {name}", fixed[name], "m, rad")
    return checked


def grid_coordinates(mechanism: Mechanism, fixed: Mapping[str, float] | None = None) -> tuple[list[str], dict[str, float]]:
    """Which coordinates a workspace grid varies, and the values of the others.

    The varied coordinates are the first two independent coordinates of the robot (``x y z
    roll pitch yaw`` for a 6-DOF robot) that the spec's workspace bounds and ``fixed`` does
    not name. Every other independent coordinate is held at its ``fixed`` value, else at its
    home value (the midpoint of its workspace range if home lies outside it).

    Raises:
        InvalidArgumentError: no workspace, or ``fixed`` names a coordinate that is not an
            independent coordinate of the robot.
        PoseOutsideWorkspaceError: a ``fixed`` value outside the workspace.
    """
    spec = check_mechanism(mechanism).spec
    names = tuple(spec.independent_coordinates or _SIX_DOF_COORDINATES)
    workspace = dict(spec.workspace or {})
    fixed = _checked_fixed(fixed)
    unknown = sorted(set(fixed) - set(names))
    if unknown:
        raise InvalidArgumentError(f"{spec.name}: cannot fix {', '.join(unknown)}; the independent coordinates are {', '.join(names)}")
    for name, value in fixed.items():
        if name in workspace and not workspace[name][0] - 1e-12 <= value <= workspace[name][1] + 1e-12:
            lower, upper = workspace[name]
            raise PoseOutsideWorkspaceError(f"{spec.name}: fixed {name}={value:.6g} is outside the workspace [{lower:.6g}, {upper:.6g}]")
    varied = [n for n in names if n in workspace and n not in fixed][:_GRID_AXES]
    if not varied:
        raise InvalidArgumentError(
            f"{spec.name}: no coordinate to vary (workspace bounds {', '.join(workspace) or 'nothing'}; fixed {', '.join(fixed) or 'nothing'})"
        )
    home = pose_coordinates(spec.home_pose, spec.tool_point)
    held = {}
    for name in names:
        if name in varied:
            continue
        if name in fixed:
            held[name] = fixed[name]
        elif name in workspace and not workspace[name][0] <= home[name] <= workspace[name][1]:
            held[name] = 0.5 * (workspace[name][0] + workspace[name][1])
        else:
            held[name] = home[name]
    return varied, held


def workspace_grid(mechanism: Mechanism, n: int, fixed: Mapping[str, float] | None = None) -> tuple[list[Target], dict[str, np.ndarray]]:
    """An ``n``-per-axis grid over the robot's workspace box (see :func:`grid_coordinates`).

    For the tricept: ``tool_x``, ``tool_y`` over the 0.05 m square, ``tool_z`` at 1.2 m; for
    the Gough-Stewart platform: ``x``, ``y``, the rest at home.

    Returns:
        The targets, row-major (the first varied coordinate slowest): :class:`Pose` objects for
        a 6-DOF robot, else mappings of the independent coordinates; and the axis values
        (m, rad) of each varied coordinate, in order. ``n == 1`` gives the midpoint.

    Raises:
        InvalidArgumentError: ``n < 1`` (and see :func:`grid_coordinates`).
    """
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise InvalidArgumentError(f"n (points per axis) must be a positive integer, got {n!r}")
    spec = check_mechanism(mechanism).spec
    varied, held = grid_coordinates(mechanism, fixed)
    workspace = spec.workspace
    assert workspace is not None, "grid_coordinates refuses a robot without a workspace"
    if int(n) ** len(varied) > MAX_GRID_POSES:
        raise InvalidArgumentError(
            f"n={n}: a grid over {', '.join(varied)} would have {int(n) ** len(varied):.3g} poses, more than {MAX_GRID_POSES:,}; use a smaller n"
        )
    axes = {}
    for name in varied:
        lower, upper = workspace[name]
        axes[name] = np.linspace(lower, upper, int(n)) if n > 1 else np.array([0.5 * (lower + upper)])
    names = tuple(spec.independent_coordinates or _SIX_DOF_COORDINATES)
    targets: list[Target] = []
    for values in itertools.product(*(axes[name] for name in varied)):
        coordinates = {**held, **{name: float(v) for name, v in zip(varied, values)}}
        coordinates = {name: coordinates[name] for name in names}
        if spec.independent_coordinates is None:
            targets.append(Pose.from_vector([coordinates[k] for k in _SIX_DOF_COORDINATES]))
        else:
            targets.append(coordinates)
    return targets, axes


# --- results -----------------------------------------------------------------------------


def _target_to_json(target: Target) -> str:
    """A target as JSON; one that is neither a Pose nor a mapping (a failed pose) as its repr."""
    if isinstance(target, Pose):
        return json.dumps({"pose": [float(v) for v in target.vector()]})
    if isinstance(target, Mapping):
        return json.dumps({"coordinates": {str(k): _json_number(target[k]) for k in target}})
    return json.dumps({"invalid": shown(target)})


def _json_number(value: Any) -> float | str:
    try:
        return float(value)
    except (TypeError, ValueError, OverflowError):
        return shown(value)


def _target_from_json(text: str) -> Target | str:
    data = json.loads(text)
    if "pose" in data:
        return Pose.from_vector(data["pose"])
    return dict(data["coordinates"]) if "coordinates" in data else data["invalid"]


@dataclass(frozen=True, eq=False)
class SweepResult:
    """The vibration model evaluated at many poses.

    Attributes:
        targets: what was requested at each pose (as passed to :func:`sweep_poses`).
        coordinates: every named coordinate (``x y z roll pitch yaw tool_x tool_y tool_z``,
            m and rad) per pose: the assembled pose where ``ok``, else the requested values
            (NaN for those the target does not give).
        ok: per pose, True if the model was evaluated.
        reasons: per pose, the error message ('' if ok).
        error_types: per pose, the class name of the error ('' if ok).
        quantities: the designer outputs asked for (``quantities=`` of :func:`sweep_poses`), per
            name an array over the poses in the unit of :data:`QUANTITIES` (NaN where not ok).
        error_fields: per pose, the error's fields (:data:`~spm_vib.base.errors.ERROR_FIELDS`
            that are set; ``{}`` if ok); :meth:`error` rebuilds the error itself.
        frequencies_hz: natural frequencies (n_poses x n_modes, Hz, ascending); NaN rows
            where not ok: always select with ``ok``.
        vri: local free-vibration VRI per direction, a :class:`~spm_vib.vibration.vri.VriArray` (n_poses x 6, columns in
            :data:`~spm_vib.base.conventions.DIRECTION_NAMES` order); NaN rows where not ok.
        mode_shape_normalisation: ``"unit"`` or ``"mass"`` (the VRI depends on it).
        robot, model, rows, gravity, clearance, offset: how the sweep was run.
    """

    targets: list
    coordinates: dict[str, np.ndarray]
    ok: np.ndarray
    reasons: list[str]
    frequencies_hz: np.ndarray
    vri: VriArray
    mode_shape_normalisation: str
    error_types: list[str] = field(default_factory=list)
    error_fields: list[dict[str, Any]] = field(default_factory=list)
    quantities: dict[str, np.ndarray] = field(default_factory=dict)
    robot: str = ""
    model: str = "overall"
    rows: str = "paper"
    metric: str = "mechanism"
    gravity: bool = True
    clearance: bool = True
    offset: str = "subtract"

    def __post_init__(self) -> None:
        object.__setattr__(self, "vri", VriArray(self.vri))  # as one pose's VRI is: indexed by direction name too
        if not self.error_types:
            object.__setattr__(self, "error_types", ["" if ok else "SpmVibError" for ok in self.ok])
        if not self.error_fields:
            object.__setattr__(self, "error_fields", [{} for _ in self.ok])

    @property
    def n_poses(self) -> int:
        return len(self.targets)

    @property
    def first_frequency_hz(self) -> np.ndarray:
        """Lowest natural frequency per pose (Hz; NaN where not ok)."""
        return self.frequencies_hz[:, 0]

    @property
    def n_ok(self) -> int:
        return int(np.count_nonzero(self.ok))

    def vri_of(self, direction: str) -> np.ndarray:
        """The VRI column of one direction (``about_x`` ... ``along_z``)."""
        check_choice("direction", direction, DIRECTION_NAMES)
        return self.vri[:, DIRECTION_NAMES.index(direction)]

    def global_vri(self) -> dict[str, tuple[float, int]]:
        """Global VRI (Eq. 55): per direction, the largest local VRI over the ok poses and the
        index of the pose where it occurs; ``(nan, -1)`` if no pose is ok."""
        result = {}
        ok = np.flatnonzero(self.ok)
        for column, name in enumerate(DIRECTION_NAMES):
            if ok.size == 0:
                result[name] = (float("nan"), -1)
                continue
            best = int(ok[np.argmax(self.vri[ok, column])])
            result[name] = (float(self.vri[best, column]), best)
        return result

    def error(self, i: int) -> SpmVibError | None:
        """The error of pose ``i`` (``None`` if it is ok): its type, message and fields, as the
        one-pose API raises it."""
        if self.ok[i]:
            return None
        cls = getattr(errors, self.error_types[i], None)
        cls = cls if isinstance(cls, type) and issubclass(cls, SpmVibError) else SpmVibError
        return cls.rebuilt(self.reasons[i], self.error_fields[i])

    def failures(self) -> list[tuple[int, str]]:
        """``(pose index, reason)`` of every pose that is not ok."""
        return [(i, self.reasons[i]) for i in np.flatnonzero(~self.ok).tolist()]

    # --- files ---

    def save(self, path: str | Path) -> Path:
        """Write the result to ``path``: ``.npz`` (every field, see :meth:`load_npz`) or ``.csv``
        (one row per pose: coordinates, ok, reason, error type, frequencies, VRI).

        Raises:
            InvalidArgumentError: another suffix.
        """
        path = Path(path)
        suffix = check_choice("file suffix", path.suffix.lower(), (".npz", ".csv"))
        path.parent.mkdir(parents=True, exist_ok=True)
        if suffix == ".npz":
            self._save_npz(path)
        else:
            self._save_csv(path)
        return path

    def _save_npz(self, path: Path) -> None:
        metadata = {
            "robot": self.robot,
            "model": self.model,
            "rows": self.rows,
            "metric": self.metric,
            "gravity": bool(self.gravity),
            "clearance": bool(self.clearance),
            "offset": self.offset,
            "mode_shape_normalisation": self.mode_shape_normalisation,
            "coordinate_names": list(self.coordinates),
            "direction_names": list(DIRECTION_NAMES),
        }
        with path.open("wb") as handle:  # np.savez would append .npz to a name without it
            np.savez(
                handle,
                metadata=np.array(json.dumps(metadata)),
                targets=np.array([_target_to_json(t) for t in self.targets], dtype=str),
                coordinates=np.column_stack([self.coordinates[k] for k in self.coordinates]) if self.coordinates else np.zeros((self.n_poses, 0)),
                ok=np.asarray(self.ok, dtype=bool),
                reasons=np.array(self.reasons, dtype=str),
                error_types=np.array(self.error_types, dtype=str),
                error_fields=np.array([json.dumps(f) for f in self.error_fields], dtype=str),
                frequencies_hz=self.frequencies_hz,
                vri=self.vri,
                **{f"quantity_{name}": values for name, values in self.quantities.items()},  # type: ignore[arg-type]  # numpy's stub types **kwds by its allow_pickle
            )

    def _save_csv(self, path: Path) -> None:
        n_modes = self.frequencies_hz.shape[1]
        header = [
            *self.coordinates,
            "ok",
            "reason",
            "error_type",
            *(f"f{i + 1}_hz" for i in range(n_modes)),
            *(f"vri_{d}" for d in DIRECTION_NAMES),
            *(f"{name}_{QUANTITIES[name].replace('/', '_per_')}" for name in self.quantities),
        ]
        with path.open("w", newline="", encoding="utf-8") as handle:
            writer = csv.writer(handle)
            writer.writerow(header)
            for i in range(self.n_poses):
                writer.writerow(
                    [
                        *(repr(float(self.coordinates[k][i])) for k in self.coordinates),
                        int(bool(self.ok[i])),
                        self.reasons[i],
                        self.error_types[i],
                        *(repr(float(v)) for v in self.frequencies_hz[i]),
                        *(repr(float(v)) for v in self.vri[i]),
                        *(repr(float(values[i])) for values in self.quantities.values()),
                    ]
                )

    @classmethod
    def load_npz(cls, path: str | Path) -> SweepResult:
        """Read a result written by :meth:`save` to a ``.npz`` file.

        Raises:
            InvalidArgumentError: the file is missing or is not a saved sweep.
        """
        try:
            return cls._from_npz(Path(path))
        except (OSError, KeyError, ValueError) as error:
            raise InvalidArgumentError(f"{path}: not a readable spm_vib sweep result ({error})") from None

    @classmethod
    def _from_npz(cls, path: Path) -> SweepResult:
        with np.load(path, allow_pickle=False) as data:
            metadata = json.loads(str(data["metadata"]))
            coordinates = data["coordinates"]
            n = data["ok"].shape[0]
            return cls(
                targets=[_target_from_json(str(t)) for t in data["targets"]],
                coordinates={name: coordinates[:, k].copy() for k, name in enumerate(metadata["coordinate_names"])},
                ok=data["ok"].astype(bool),
                reasons=[str(r) for r in data["reasons"]] if n else [],
                error_types=[str(r) for r in data["error_types"]] if n else [],
                error_fields=[json.loads(str(f)) for f in data["error_fields"]] if n and "error_fields" in data else [],
                frequencies_hz=data["frequencies_hz"].copy(),
                vri=data["vri"].copy(),
                quantities={key.removeprefix("quantity_"): data[key].copy() for key in data.files if key.startswith("quantity_")},
                mode_shape_normalisation=metadata["mode_shape_normalisation"],
                robot=metadata["robot"],
                model=metadata["model"],
                rows=metadata["rows"],
                metric=metadata.get("metric", "mechanism"),
                gravity=metadata["gravity"],
                clearance=metadata["clearance"],
                offset=metadata["offset"],
            )


# --- sweeping ----------------------------------------------------------------------------


class _Progress:
    """A progress bar: tqdm if installed, else a carriage-return line on stderr."""

    def __init__(self, total: int, label: str, enabled: bool) -> None:
        self.total, self.label, self.enabled = total, label, enabled
        self.count, self.failed, self._bar, self._last = 0, 0, None, 0.0
        if enabled:
            try:
                from tqdm import tqdm
            except ImportError:
                self._bar = None
            else:
                self._bar = tqdm(total=total, desc=label, unit="pose", file=sys.stderr)

    def update(self, ok: np.ndarray) -> None:
        """Count a run of poses done (``ok``: which of them succeeded)."""
        self.count += len(ok)
        self.failed += int(np.count_nonzero(~ok))
        if not self.enabled:
            return
        if self._bar is not None:
            self._bar.update(len(ok))
            return
        now = time.monotonic()
        if now - self._last > 0.2 or self.count == self.total:
            self._last = now
            sys.stderr.write(f"\r{self.label}: {self.count}/{self.total} poses ({self.failed} failed)")
            sys.stderr.flush()

    def close(self) -> None:
        if not self.enabled:
            return
        if self._bar is not None:
            self._bar.close()
        elif self._last:  # a line was written
            sys.stderr.write("\n")
            sys.stderr.flush()


def _requested_coordinates(mechanism: Mechanism, target: Target) -> dict[str, float]:
    """The coordinates a target that failed its check asks for (NaN for a value that is not a
    number; none for a target that is neither a Pose nor a mapping)."""
    if isinstance(target, Pose):
        return pose_coordinates(target, mechanism.spec.tool_point)
    if not isinstance(target, Mapping):
        return {}
    values = {}
    for name in target:
        try:
            values[str(name)] = float(target[name])
        except (TypeError, ValueError, OverflowError):
            values[str(name)] = float("nan")
    return values


@dataclass
class _SweepArrays:
    """The per-pose outputs of a sweep (or of one chunk of it)."""

    coordinates: dict[str, np.ndarray]
    ok: np.ndarray
    reasons: list[str]
    error_types: list[str]
    error_fields: list[dict[str, Any]]
    frequencies: np.ndarray
    vri: np.ndarray
    quantities: dict[str, np.ndarray]

    @classmethod
    def empty(cls, n_poses: int, n_modes: int, quantities: Sequence[str] = ()) -> _SweepArrays:
        return cls(
            coordinates={name: np.full(n_poses, np.nan) for name in COORDINATE_NAMES},
            ok=np.zeros(n_poses, dtype=bool),
            reasons=[""] * n_poses,
            error_types=[""] * n_poses,
            error_fields=[{} for _ in range(n_poses)],
            frequencies=np.full((n_poses, n_modes), np.nan),
            vri=np.full((n_poses, len(DIRECTION_NAMES)), np.nan),
            quantities={name: np.full(n_poses, np.nan) for name in quantities},
        )

    def put(self, index: np.ndarray, chunk: _SweepArrays) -> None:
        """Copy ``chunk`` into poses ``index`` (in order)."""
        for name, values in chunk.coordinates.items():
            self.coordinates[name][index] = values
        self.ok[index] = chunk.ok
        for i, reason, error_type, fields in zip(index.tolist(), chunk.reasons, chunk.error_types, chunk.error_fields):
            self.reasons[i], self.error_types[i], self.error_fields[i] = reason, error_type, fields
        self.frequencies[index] = chunk.frequencies
        self.vri[index] = chunk.vri
        for name, values in chunk.quantities.items():
            self.quantities[name][index] = values

    def fail(self, i: int, failure: Exception, requested: Mapping[str, float]) -> None:
        """Record pose ``i`` as not evaluated: why, and the ``requested`` coordinates."""
        self.reasons[i] = str(failure) or type(failure).__name__
        self.error_types[i] = type(failure).__name__
        self.error_fields[i] = _plain_fields(failure)
        for name, value in requested.items():
            if name in self.coordinates:
                self.coordinates[name][i] = value


#: Poses per chunk: the unit of work of a sweep, the targets of a chunk that pass their check
#: (in the caller, :func:`_job`) evaluated as one stack. Every assembly of a
#: chunk starts from home, and a pose unreachable from there from the nearest pose of the chunk
#: that assembled (:func:`~spm_vib.mechanism.assembly.assemble_from_neighbours`), so the results do not
#: depend on how many workers share the chunks (they are bit-identical for any ``workers``).
#: A chunk's Python and numpy calls cost about 1 ms whatever its size: 1,024 poses make that
#: about 1 us per pose (256 made it 4), and a chunk's arrays stay within tens of MiB.
CHUNK_SIZE = 1024

#: The designer outputs a sweep can evaluate at every pose (``quantities=``), with their units.
QUANTITIES: dict[str, str] = {"min_translational_stiffness": "N/m", "tool_deflection": "m"}


def _sweep_chunk(mechanism: Mechanism, targets: CheckedTargets, n_modes: int, options: dict[str, Any], bar: _Progress | None = None) -> _SweepArrays:
    """The vibration model, modes and free-vibration VRI at every target of one chunk (checked
    already), as one stack (:func:`~spm_vib.vibration.model.vibration_model_stack`,
    :func:`~spm_vib.vibration.modes.undamped_modes_stack`, :func:`~spm_vib.vibration.vri.free_vri_stack`).
    Each pose's reason is the first failure on its way (assembly, model, modes, VRI)."""
    keep_freed_memory()  # in every process that runs chunks: their arrays are reused, not page-faulted in again
    out = _SweepArrays.empty(len(targets), n_modes, options["quantities"])
    settings: VriOptions = options["vri"]
    assembly = assemble_from_neighbours(mechanism, targets)
    models = vibration_model_stack(mechanism, assembly, rows=options["rows"], metric=options["metric"])
    structural = models.structural(options["model"])
    failures = list(structural.failures)
    if structural.M.shape[1] != n_modes:
        for i, failure in enumerate(failures):
            if failure is None:
                failures[i] = ModelError(
                    f"{mechanism.name} at {assembly.configuration(i).pose}: the {options['model']} model has {structural.M.shape[1]} coordinates here, not {n_modes} as at home"
                )
    else:
        modes = undamped_modes_stack(structural.M, structural.K, structural.C, settings.normalisation, structural.basis)
        local_vri = free_vri_stack(modes, structural.basis, structural.static_force(settings.gravity, settings.clearance), settings)
        failures = [f if f is not None else g if g is not None else h for f, g, h in zip(failures, modes.failures, local_vri.failures)]
        for i, (failure, structural_failure) in enumerate(zip(failures, structural.failures)):
            if failure is not None and structural_failure is None:  # the modes' or the VRI's: name the pose, as the one-pose API does
                assert isinstance(failure, ModelError) and models.kinematics is not None, "the modes and the VRI fail with ModelErrors of assembled poses"
                failures[i] = at_pose(failure, models.kinematics.label(int(models.kinematics_index[i])))
        for i in np.flatnonzero([f is None for f in failures]).tolist() if options["quantities"] else ():
            try:
                for name, value in pose_quantities(models.at(int(i)), options["model"], options["quantities"], options["load"]).items():
                    out.quantities[name][i] = value
            except SpmVibError as error:
                failures[i] = error
        ok = np.array([f is None for f in failures], dtype=bool)
        out.ok[:] = ok
        out.frequencies[ok] = modes.frequencies_hz[ok]
        out.vri[ok] = local_vri.values[ok]
        reached = _reached_coordinates(mechanism, assembly.platform_rotations[ok], assembly.platform_positions[ok])
        for k, name in enumerate(COORDINATE_NAMES):
            out.coordinates[name][ok] = reached[:, k]
    for i, failure in enumerate(failures):
        if failure is not None:
            out.fail(i, failure, _checked_coordinates(mechanism, targets, i))
    if bar is not None:
        bar.update(out.ok)
    return out


def pose_quantities(vibration: VibrationModel, model: ModelKind, quantities: Sequence[str], load: np.ndarray | None) -> dict[str, float]:
    """The designer outputs ``quantities`` (:data:`QUANTITIES`) of ``vibration.structural(model)``
    at one pose, each a finite number in its unit.

    Raises:
        NonFiniteResultError: a quantity that is not finite (a rigid direction under the load).
    """
    stiffness = tool_stiffness(vibration, model=model)
    values = {}
    for name in quantities:
        if name == "min_translational_stiffness":
            value = stiffness.min_translational_stiffness
        else:
            assert load is not None, "checked by _options"
            value = float(np.linalg.norm(stiffness.deflection(load)[3:6]))
        require_finite(f"the {name}", value, "the load and the robot's stiffness")
        values[name] = value
    return values


def _plain_fields(failure: Exception) -> dict[str, Any]:
    """The fields of ``failure`` as JSON-ready values (a value that is not one, by its repr)."""
    if not isinstance(failure, SpmVibError):
        return {}
    plain = {}
    for name, value in failure.fields.items():
        try:
            json.dumps(value)
        except (TypeError, ValueError):
            value = shown(value)
        plain[name] = value
    return plain


def _checked_coordinates(mechanism: Mechanism, targets: CheckedTargets, i: int) -> dict[str, float]:
    """The coordinates target ``i`` (checked) asks for: those of its pose if it was a Pose, else
    its independent coordinates."""
    pose = targets.poses[i]
    if not np.isnan(pose[0]):
        return pose_coordinates(trusted_pose(pose[:3], pose[3:]), mechanism.spec.tool_point)
    return dict(zip(target_coordinate_names(mechanism), targets.values[i].tolist()))


def _reached_coordinates(mechanism: Mechanism, rotations: np.ndarray, positions: np.ndarray) -> np.ndarray:
    """Every coordinate of :data:`~spm_vib.base.pose.COORDINATE_NAMES` (N, 9) of the platform frames
    at ``(rotations, positions)``, as :func:`~spm_vib.base.pose.pose_coordinates` gives them."""
    tool = positions + rotations @ np.asarray(mechanism.spec.tool_point, dtype=float)
    return np.concatenate([positions, rpy_from_rotation(rotations), tool], axis=1)


class Executor(Protocol):
    """What a sweep needs to farm out its chunks: ``submit(fn, *args)`` returning a future with
    ``result()``. :class:`concurrent.futures.ProcessPoolExecutor` and a
    ``dask.distributed.Client`` both satisfy it."""

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Any: ...


def _shows_progress(progress: Any) -> bool:
    """Whether to show a progress bar: ``progress``, or for ``None`` whether stderr is a terminal."""
    if progress is None:
        return sys.stderr.isatty()
    if not isinstance(progress, (bool, np.bool_)):
        raise InvalidArgumentError(f"progress must be True, False or None (a bar only if stderr is a terminal), got {progress!r}")
    return bool(progress)


def _check_workers(workers: Any, client: Any) -> int:
    workers = check_workers(workers)
    if client is not None and not callable(getattr(client, "submit", None)):
        raise InvalidArgumentError(f"client must have a submit(fn, *args) method (an Executor or a dask.distributed.Client), got {type(client).__name__}")
    if client is not None and workers != 1:
        raise InvalidArgumentError("give workers= or client=, not both (the client's cluster decides the number of workers)")
    return workers


@dataclass
class _Job:
    """One robot's sweep: its robot's description, its targets (as given, and checked) and
    options, and the arrays its chunks fill in pose order (the targets that failed their check
    filled in already)."""

    mechanism: Mechanism
    robot: RobotDescription
    targets: list
    checked: CheckedTargets
    valid: np.ndarray
    n_modes: int
    options: dict[str, Any]
    out: _SweepArrays

    @property
    def starts(self) -> list[int]:
        """The first pose of each chunk that has a target to evaluate."""
        return [start for start in range(0, len(self.targets), CHUNK_SIZE) if self.valid[start : start + CHUNK_SIZE].any()]

    def chunk(self, start: int) -> tuple[np.ndarray, CheckedTargets]:
        """The poses of the chunk at ``start`` to evaluate, and their targets."""
        index = start + np.flatnonzero(self.valid[start : start + CHUNK_SIZE])
        return index, self.checked.take(index)

    def result(self) -> SweepResult:
        settings: VriOptions = self.options["vri"]
        return SweepResult(
            targets=self.targets,
            coordinates=self.out.coordinates,
            ok=self.out.ok,
            reasons=self.out.reasons,
            error_types=self.out.error_types,
            error_fields=self.out.error_fields,
            quantities=self.out.quantities,
            frequencies_hz=self.out.frequencies,
            vri=VriArray(self.out.vri),
            mode_shape_normalisation=settings.normalisation,
            robot=self.mechanism.name,
            model=self.options["model"],
            rows=self.options["rows"],
            metric=self.options["metric"],
            gravity=settings.gravity,
            clearance=settings.clearance,
            offset=settings.offset,
        )


def _options(
    model: str, rows: str, metric: str, settings: VriOptions, quantities: Sequence[str] = (), load: Sequence[float] | np.ndarray | None = None
) -> dict[str, Any]:
    """A sweep's model options, checked (:func:`sweep_poses` gives their meaning)."""
    check_choice("model", model, MODEL_KINDS)
    check_choice("rows", rows, ROW_KINDS)
    check_choice("metric", metric, METRICS)
    if isinstance(quantities, str) or not all(isinstance(q, str) for q in quantities):
        raise InvalidArgumentError(f"quantities must be a sequence of names ({', '.join(QUANTITIES)}), got {shown(quantities)}", field="quantities")
    for quantity in quantities:
        check_choice("quantity", quantity, tuple(QUANTITIES))
    if "tool_deflection" in quantities and load is None:
        raise InvalidArgumentError(
            "the tool_deflection quantity needs load= (six numbers: moments about x, y, z in N m, forces along x, y, z in N)", field="load"
        )
    vector = None if load is None else finite_vector("load", load, 6, "N m and N")
    return {"model": model, "rows": rows, "metric": metric, "vri": settings, "quantities": tuple(quantities), "load": vector}


def _job(mechanism: Mechanism, targets: Iterable[Target], options: dict[str, Any]) -> _Job:
    """The sweep of ``targets`` with :func:`_options` ``options``: every target checked here,
    once, and those that fail recorded with their reasons, so that what goes to a worker is
    plain numbers and the robot's immutable description."""
    check_unedited(check_mechanism(mechanism))
    robot = RobotDescription.of(mechanism)
    targets = target_list(targets)
    model = options["model"]
    home = home_configuration(mechanism)  # every chunk's assemblies start from it, here as on the workers, which assemble it too
    n_modes = {"overall": 6, "ideal": mechanism.spec.dof}.get(model) or vibration_model(mechanism, configuration=home).compliant().n
    checked, failures = checked_targets(mechanism, targets)
    out = _SweepArrays.empty(len(targets), n_modes, options["quantities"])
    for i, failure in enumerate(failures):
        if failure is not None:
            out.fail(i, failure, _requested_coordinates(mechanism, targets[i]))
    valid = np.array([failure is None for failure in failures], dtype=bool)
    return _Job(mechanism, robot, targets, checked, valid, n_modes, options, out)


def _runs_of_chunks(jobs: Sequence[_Job], n_runs: int | None) -> list[tuple[_Job, Sequence[int]]]:
    """The jobs' chunks as runs of a job's consecutive chunks, the unit of work sent out: one
    run per chunk (``n_runs=None``), or about ``n_runs`` in all, shared among the jobs in
    proportion to their chunks, each job's runs as even as they can be (no worker then waits
    on a longer last one)."""
    total = sum(len(job.starts) for job in jobs)
    runs: list[tuple[_Job, Sequence[int]]] = []
    for job in jobs:
        starts = job.starts
        if not starts:
            continue
        n = len(starts) if n_runs is None else min(len(starts), max(1, round(n_runs * len(starts) / total)))
        size, extra = divmod(len(starts), n)
        bounds = [k * size + min(k, extra) for k in range(n + 1)]
        runs += [(job, starts[bounds[k] : bounds[k + 1]]) for k in range(n)]
    return runs


def _is_lost_worker(error: Exception) -> bool:
    """Whether a client reports a worker process that died under its work: ``concurrent.futures``
    by ``BrokenProcessPool``, Dask by ``KilledWorker`` once a task's retries are spent (known by
    name, as ``distributed`` is an optional dependency)."""
    kind = type(error)
    return isinstance(error, BrokenProcessPool) or (kind.__name__ == "KilledWorker" and kind.__module__.startswith("distributed"))


def _lost_client_worker(client: Executor, error: Exception) -> WorkerError:
    """The error for ``client``'s lost worker, named where the client names it (Dask's
    ``KilledWorker.last_worker``; a ``concurrent.futures`` pool does not say which it was)."""
    address = getattr(getattr(error, "last_worker", None), "address", None)
    return lost_worker(f"the client ({type(client).__name__})", f"worker {address}" if isinstance(address, str) else "a worker process")


def _run_jobs(jobs: Sequence[_Job], bar: _Progress, workers: int, client: Executor | None) -> None:
    """Evaluate every chunk of every job, here (one worker), in the kept process pool of
    ``workers`` (:mod:`spm_vib.sweeps.worker_pool`) or on ``client``; results are written in pose
    order whatever order the chunks finish in."""
    for job in jobs:
        bar.update(np.zeros(np.count_nonzero(~job.valid), dtype=bool))  # the targets that failed their check
    if client is None and (workers == 1 or sum(len(job.starts) for job in jobs) <= 1):
        for job in jobs:
            for start in job.starts:
                index, targets = job.chunk(start)
                job.out.put(index, _sweep_chunk(job.mechanism, targets, job.n_modes, job.options, bar))
        return
    with ExitStack() as stack:
        n_runs, local = None, client is None  # a client's cluster balances chunk by chunk
        if client is None:
            client = stack.enter_context(kept_pool(workers))
            n_runs = TASKS_PER_WORKER * workers
        runs = _runs_of_chunks(jobs, n_runs)
        futures = []
        try:
            for job, run in runs:
                futures.append(_submitted(client, local, job, run))
            for (job, run), future in zip(runs, futures):
                for start, chunk in zip(run, future.result()):
                    job.out.put(job.chunk(start)[0], chunk)
                    bar.update(chunk.ok)
        except Exception as error:
            if not local and _is_lost_worker(error):  # the kept pool makes its own a WorkerError
                raise _lost_client_worker(client, error) from None
            raise
        finally:
            if not local:  # after a failure or an interrupt the rest is not wanted (the kept
                for future in futures:  # pool ends its own workers at once)
                    future.cancel()


def _submitted(client: Executor, local: bool, job: _Job, run: Sequence[int]) -> Any:
    """The future of ``run`` of ``job``'s chunks on ``client``; a client that refuses work (shut
    down, closed) or returns no future is an :class:`InvalidArgumentError` naming it, one that
    has lost a worker a :class:`~spm_vib.base.errors.WorkerError`."""
    task = (_sweep_task, job.robot, [job.chunk(start)[1] for start in run], job.n_modes, job.options)
    if local:
        return client.submit(*task)
    try:
        future = client.submit(*task)
    except Exception as error:  # concurrent.futures' RuntimeError once shut down, Dask's ClosedClientError, ...
        if _is_lost_worker(error):  # a process pool that lost a worker before this sweep
            raise _lost_client_worker(client, error) from None
        raise InvalidArgumentError(f"the client ({type(client).__name__}) takes no work: {type(error).__name__}: {error}") from error
    if not (callable(getattr(future, "result", None)) and callable(getattr(future, "cancel", None))):
        raise InvalidArgumentError(f"the client's submit must return a future (with result() and cancel()), got {type(future).__name__}")
    return future


#: Tasks per worker of a local process pool: each task is a run of chunks, so the robot and the
#: call travel a few times per worker rather than once per chunk, and the workers still share
#: the load evenly (the last runs, of one chunk where there are few, end together).
TASKS_PER_WORKER = 8


def _sweep_task(robot: RobotDescription, chunks: Sequence[CheckedTargets], n_modes: int, options: dict[str, Any]) -> list[_SweepArrays]:
    """:func:`_sweep_chunk` of each chunk of a run, in order (the unit of work sent to a worker)."""
    mechanism = robot.mechanism()
    return [_sweep_chunk(mechanism, chunk, n_modes, options) for chunk in chunks]


def sweep_poses(
    mechanism: Mechanism,
    targets: Iterable[Target],
    *,
    model: ModelKind = "overall",
    rows: Rows = "paper",
    metric: Metric = "mechanism",
    normalisation: Normalisation = "unit",
    gravity: bool = True,
    clearance: bool = True,
    offset: Offset = "subtract",
    c1: float = 1.0,
    c2: float = 1.0,
    quantities: Sequence[str] = (),
    load: Sequence[float] | np.ndarray | None = None,
    progress: bool | None = None,
    workers: int = 1,
    client: Executor | None = None,
) -> SweepResult:
    """Evaluate the vibration model at every target.

    At each pose: :func:`~spm_vib.vibration.model.vibration_model` (overall model) or its
    ideal or compliant model (:meth:`~spm_vib.vibration.model.VibrationModel.structural`), its
    modes and its local free-vibration VRI (Eq. 51-52): the same per-pose functions a single
    call uses, nothing else. The poses go in chunks of :data:`CHUNK_SIZE`; each chunk's first
    assembly starts from home and every later one from the nearest pose of the chunk already
    solved, so the results are the same, bit for bit, for any ``workers`` or ``client``.

    Args:
        targets: :class:`Pose` objects or mappings of the independent coordinates (as
            :func:`~spm_vib.mechanism.assembly.assemble` takes them), e.g. from :func:`workspace_grid`.
        model: ``"overall"``, ``"ideal"`` or ``"compliant"``.
        rows: deformation rows, ``"paper"`` or ``"reciprocal"``.
        metric: pseudo-inverse metric, ``"mechanism"`` or ``"world_origin"`` (:mod:`spm_vib.mechanism.kinematics`).
        normalisation: mode shapes ``"unit"`` or ``"mass"``.
        gravity, clearance: include the static offset of gravity / clearance in the VRI.
        offset: ``"subtract"`` (Eq. 51 as printed) or ``"add"``.
        c1, c2: sizes of the initial displacement and velocity in the VRI.
        quantities: designer outputs to evaluate at every pose too, names of :data:`QUANTITIES`
            (``SweepResult.quantities``): ``"min_translational_stiffness"`` (N/m, the smallest
            principal translational stiffness at the tool, :func:`~spm_vib.vibration.tool_stiffness.tool_stiffness`)
            and ``"tool_deflection"`` (m, ``|dp|`` of the tool under ``load``).
        load: the tool load of ``"tool_deflection"``: moments about x, y, z (N m) and forces
            along x, y, z (N) at the tool point, robot axes.
        progress: show a progress bar; ``None``: only if stderr is a terminal.
        workers: processes to share the chunks (1: this process). The local pool is kept for
            the next sweep and ends after five idle minutes or at
            :func:`~spm_vib.sweeps.worker_pool.close_workers` (:mod:`spm_vib.sweeps.worker_pool`).
        client: an :class:`Executor` to run the chunks on instead, e.g. a
            ``dask.distributed.Client`` of a cluster (README, "Sweeps on a cluster").

    A pose raising :class:`~spm_vib.base.errors.SpmVibError` is kept with ``ok=False``, its reason
    and NaN numbers; no pose is dropped.

    Raises:
        InvalidArgumentError: no :class:`Mechanism`, an option outside its valid set, ``workers``
            more than the cores or > 1 in a daemonic process, or a client that takes no work
            (shut down, closed) or returns no future.
        WorkerError: a worker process of the local pool or of a client (a ``concurrent.futures``
            process pool, a Dask cluster) ended before it returned its poses.
    """
    workers = _check_workers(workers, client)
    show_bar = _shows_progress(progress)
    settings = VriOptions(c1=c1, c2=c2, gravity=gravity, clearance=clearance, offset=offset, normalisation=normalisation)
    job = _job(mechanism, targets, _options(model, rows, metric, settings, quantities, load))
    bar = _Progress(len(job.targets), f"{mechanism.name} sweep", show_bar)
    try:
        _run_jobs([job], bar, workers, client)
    finally:
        bar.close()
    return job.result()


@dataclass(frozen=True, eq=False)
class DesignSweep:
    """One :class:`SweepResult` per value of a design parameter.

    Iterating, ``len`` and indexing go over ``results``.

    Attributes:
        robot: benchmark robot name.
        parameter: the builder parameter varied (e.g. ``platform_radius``).
        values: its values, in the builder's units.
        results: the sweep at each value, ``None`` for a value that gives no robot.
        mechanisms: the rebuilt robot at each value (``None`` likewise).
        failures: per value ``None``, or why it gives no robot (the error of
            :func:`spm_vib.load_description`, its message naming the value).
    """

    robot: str
    parameter: str
    values: list
    results: list[SweepResult | None]
    mechanisms: list[Mechanism | None] = field(repr=False, default_factory=list)
    failures: list[SpmVibError | None] = field(default_factory=list)

    def __len__(self) -> int:
        return len(self.results)

    def __iter__(self) -> Iterator[SweepResult | None]:
        return iter(self.results)

    def __getitem__(self, index: int) -> SweepResult | None:
        return self.results[index]

    def global_vri(self) -> list[dict[str, tuple[float, int]] | None]:
        """:meth:`SweepResult.global_vri` at each value (``None`` where the value failed)."""
        return [r.global_vri() if r is not None else None for r in self.results]


def _design_robot(name: str, parameter: str, value: Any) -> Mechanism | SpmVibError:
    """The robot rebuilt with ``parameter = value``, or why that value gives none (a
    description or assembly error, its message naming the value)."""
    from ..description.builder import build_robot

    robot = build_robot(name, **{parameter: value})
    label = f"{name} ({parameter}={shown(value)})"
    try:
        return load_description(robot.urdf_xml, robot.spec, source=label)
    except DescriptionError as error:
        return error  # its source is the label
    except AssemblyError as error:  # home does not assemble
        return type(error)(f"{label}: {error}")


def sweep_design(
    name: str,
    parameter: str,
    values: Sequence[Any],
    targets_fn: Callable[[Mechanism], Iterable[Target]] | None = None,
    **sweep_kwargs: Any,
) -> DesignSweep:
    """Rebuild benchmark robot ``name`` with each value of ``parameter`` and sweep it.

    Args:
        name: a robot of :func:`spm_vib.description.builder.build_robot`.
        parameter: a top-level parameter of ``benchmark_parameters.yaml`` (e.g.
            ``platform_radius`` in m).
        values: the parameter values.
        targets_fn: the targets for a rebuilt robot; default its 11 x 11
            :func:`workspace_grid`.
        **sweep_kwargs: the options of :func:`sweep_poses`, e.g. ``model=``, ``workers=2`` or
            ``client=``. The chunks of every value's poses are shared out together, so that
            many small sweeps keep every worker busy; the results are the same as with one
            worker.

    A value that gives an invalid robot (a description or assembly error of
    :func:`spm_vib.load_description`) does not stop the others: its result is ``None`` and its
    error, naming the value, is in :attr:`DesignSweep.failures`.

    Raises:
        InvalidArgumentError: unknown robot, parameter or option, an option outside its valid
            set (before any robot is built), or a value of the wrong kind.
        WorkerError: a worker process of the local pool or of the client ended before it
            returned its poses.
    """
    if targets_fn is None:
        targets_fn = lambda mechanism: workspace_grid(mechanism, 11)[0]  # noqa: E731 - the documented default
    if not isinstance(parameter, str):
        raise InvalidArgumentError(f"parameter must be the name of a robot parameter (a str), got {type(parameter).__name__}")
    if isinstance(values, (str, bytes)) or not isinstance(values, Iterable):
        raise InvalidArgumentError(f"values must be a sequence of {parameter} values, got {values!r}")
    values = list(values)
    options_given = {key: value for key, value in sweep_kwargs.items() if key not in ("mechanism", "targets")}
    if len(options_given) < len(sweep_kwargs):
        raise InvalidArgumentError("sweep_design builds each robot and its targets itself: give targets_fn=, not mechanism= or targets=")
    valid = [name for name in inspect.signature(sweep_poses).parameters if name not in ("mechanism", "targets")]
    if unknown := sorted(set(options_given) - set(valid)):
        raise InvalidArgumentError(f"unknown option {', '.join(unknown)} of sweep_design; valid: {', '.join(valid)}")
    bound = inspect.signature(sweep_poses).bind(None, (), **options_given)
    bound.apply_defaults()
    given = dict(bound.arguments)
    workers = _check_workers(given.pop("workers"), client := given.pop("client"))
    show_bar = _shows_progress(given["progress"])
    if not callable(targets_fn):
        raise InvalidArgumentError(f"targets_fn must be a function of the rebuilt robot returning its targets, got {type(targets_fn).__name__}")
    settings = VriOptions(**{key: given.pop(key) for key in ("c1", "c2", "gravity", "clearance", "offset", "normalisation")})
    options = _options(given["model"], given["rows"], given["metric"], settings, given["quantities"], given["load"])
    built = [_design_robot(name, parameter, value) for value in values]
    mechanisms = [m if isinstance(m, Mechanism) else None for m in built]
    failures = [None if isinstance(m, Mechanism) else m for m in built]
    jobs = [_job(m, targets_fn(m), options) if m is not None else None for m in mechanisms]
    label = f"{name} design sweep" + (f" ({jobs.count(None)} of {len(values)} values give no robot)" if None in jobs else "")
    bar = _Progress(sum(len(job.targets) for job in jobs if job), label, show_bar)
    try:
        _run_jobs([job for job in jobs if job], bar, workers, client)
    finally:
        bar.close()
    results = [job.result() if job else None for job in jobs]
    return DesignSweep(robot=name, parameter=parameter, values=values, results=results, mechanisms=mechanisms, failures=failures)
