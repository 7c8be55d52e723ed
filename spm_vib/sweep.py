"""Sweeps of the vibration model over many poses and over a design parameter (section 4.3).

:func:`workspace_grid` lays a grid over a robot's workspace box, :func:`sweep_poses` evaluates
the vibration model (natural frequencies, local VRI) at every target, warm-starting each
assembly from the previous successful configuration, and :func:`sweep_design` rebuilds a
benchmark robot for each value of one of its parameters and sweeps it. A pose that cannot be
evaluated (outside the workspace, unreachable, singular, unstable) is kept, marked
``ok=False`` with its reason; its numbers are NaN.

Results are :class:`SweepResult` objects: arrays per pose, the global VRI (Eq. 55) and
``.npz`` / ``.csv`` output.
"""

from __future__ import annotations

import csv
import itertools
import json
import sys
import time
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .assembly import Target
from .conventions import DIRECTION_NAMES
from .description.catalog import load_description
from .description.mechanism import Mechanism
from .kinematics import METRICS
from .errors import InvalidArgumentError, ModelError, PoseOutsideWorkspaceError, SpmVibError, check_choice
from .finite import finite_number
from .pose import COORDINATE_NAMES, Pose, pose_coordinates
from .vibration import vri as vri_module
from .vibration.model import MODEL_KINDS, vibration_model
from .vibration.modes import NORMALISATIONS
from .vibration.vri import OFFSET_MODES
from .wrench_system import ROW_KINDS

__all__ = [
    "SWEEP_METHODS",
    "DesignSweep",
    "SweepResult",
    "grid_coordinates",
    "sweep_design",
    "sweep_poses",
    "workspace_grid",
]

#: How a sweep evaluates its poses (see :func:`sweep_poses`).
SWEEP_METHODS: tuple[str, ...] = ("auto", "batched", "reference")
_BATCH = 256  # poses per batched chunk: bounds memory, and paces the progress bar
_SIX_DOF_COORDINATES: tuple[str, ...] = COORDINATE_NAMES[:6]
_GRID_AXES = 2  # a workspace grid is a map over two coordinates


# --- grids -------------------------------------------------------------------------------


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
    spec = mechanism.spec
    names = tuple(spec.independent_coordinates or _SIX_DOF_COORDINATES)
    workspace = dict(spec.workspace or {})
    fixed = {str(k): float(v) for k, v in (fixed or {}).items()}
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
    spec = mechanism.spec
    varied, held = grid_coordinates(mechanism, fixed)
    axes = {}
    for name in varied:
        lower, upper = spec.workspace[name]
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
        return json.dumps({"coordinates": {str(k): _json_number(v) for k, v in target.items()}})
    return json.dumps({"invalid": repr(target)})


def _json_number(value: Any) -> float | str:
    try:
        return float(value)
    except (TypeError, ValueError):
        return repr(value)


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
        frequencies_hz: natural frequencies (n_poses x n_modes, Hz, ascending); NaN rows
            where not ok: always select with ``ok``.
        vri: local free-vibration VRI per direction (n_poses x 6, columns in
            :data:`~spm_vib.conventions.DIRECTION_NAMES` order); NaN rows where not ok.
        mode_shape_normalisation: ``"unit"`` or ``"mass"`` (the VRI depends on it).
        robot, model, rows, gravity, clearance, offset: how the sweep was run.
    """

    targets: list
    coordinates: dict[str, np.ndarray]
    ok: np.ndarray
    reasons: list[str]
    frequencies_hz: np.ndarray
    vri: np.ndarray
    mode_shape_normalisation: str
    error_types: list[str] = field(default_factory=list)
    robot: str = ""
    model: str = "overall"
    rows: str = "paper"
    metric: str = "mechanism"
    gravity: bool = True
    clearance: bool = True
    offset: str = "subtract"

    def __post_init__(self) -> None:
        if not self.error_types:
            object.__setattr__(self, "error_types", ["" if ok else "SpmVibError" for ok in self.ok])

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

    def failures(self) -> list[tuple[int, str]]:
        """``(pose index, reason)`` of every pose that is not ok."""
        return [(i, self.reasons[i]) for i in np.flatnonzero(~self.ok)]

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
            "robot": self.robot, "model": self.model, "rows": self.rows, "metric": self.metric, "gravity": bool(self.gravity),
            "clearance": bool(self.clearance), "offset": self.offset, "mode_shape_normalisation": self.mode_shape_normalisation,
            "coordinate_names": list(self.coordinates), "direction_names": list(DIRECTION_NAMES),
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
                frequencies_hz=self.frequencies_hz,
                vri=self.vri,
            )

    def _save_csv(self, path: Path) -> None:
        n_modes = self.frequencies_hz.shape[1]
        header = [*self.coordinates, "ok", "reason", "error_type", *(f"f{i + 1}_hz" for i in range(n_modes)), *(f"vri_{d}" for d in DIRECTION_NAMES)]
        with path.open("w", newline="", encoding="utf-8") as handle:
            writer = csv.writer(handle)
            writer.writerow(header)
            for i in range(self.n_poses):
                writer.writerow([
                    *(repr(float(self.coordinates[k][i])) for k in self.coordinates),
                    int(bool(self.ok[i])),
                    self.reasons[i],
                    self.error_types[i],
                    *(repr(float(v)) for v in self.frequencies_hz[i]),
                    *(repr(float(v)) for v in self.vri[i]),
                ])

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
                frequencies_hz=data["frequencies_hz"].copy(),
                vri=data["vri"].copy(),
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

    def update(self, ok: bool) -> None:
        self.count += 1
        self.failed += not ok
        if not self.enabled:
            return
        if self._bar is not None:
            self._bar.update(1)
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
        else:
            sys.stderr.write("\n")
            sys.stderr.flush()


def _requested_coordinates(mechanism: Mechanism, target: Target) -> dict[str, float]:
    """The coordinates a target asks for (NaN for a value that is not a number; none for a
    target that is neither a Pose nor a mapping, which the assembly then rejects)."""
    if isinstance(target, Pose):
        return pose_coordinates(target, mechanism.spec.tool_point)
    if not isinstance(target, Mapping):
        return {}
    values = {}
    for name, value in target.items():
        try:
            values[str(name)] = float(value)
        except (TypeError, ValueError):
            values[str(name)] = float("nan")
    return values


@dataclass
class _SweepArrays:
    """The per-pose outputs of a sweep, filled in place by the reference and batched paths."""

    coordinates: dict[str, np.ndarray]
    ok: np.ndarray
    reasons: list[str]
    error_types: list[str]
    frequencies: np.ndarray
    vri: np.ndarray


def _sweep_reference(mechanism: Mechanism, targets: Sequence[Target], indices: Iterable[int], out: _SweepArrays, bar: _Progress, *, model: str, rows: str, metric: str, normalisation: str, gravity: bool, clearance: bool, offset: str, c1: float, c2: float) -> None:
    """The per-pose path at ``indices``, each assembly warm-started from the previous success."""
    n_modes = out.frequencies.shape[1]
    initial_q = None
    for i in indices:
        target = targets[i]
        for name, value in _requested_coordinates(mechanism, target).items():
            if name in out.coordinates:
                out.coordinates[name][i] = value
        try:
            overall = vibration_model(mechanism, target, rows=rows, initial_q=initial_q, metric=metric)
            structural = overall.structural(model)
            if structural.n != n_modes:
                raise ModelError(f"{mechanism.name} at {overall.configuration.pose}: the {model} model has {structural.n} coordinates here, not {n_modes} as at home")
            modes = structural.modes(normalisation)
            local_vri = vri_module.free_vri(modes, structural.basis, c1, c2, structural.static_force(gravity, clearance), offset)
        except SpmVibError as error:
            out.reasons[i] = str(error) or type(error).__name__
            out.error_types[i] = type(error).__name__
            bar.update(False)
            continue
        initial_q = overall.configuration.q
        out.ok[i] = True
        out.frequencies[i] = modes.frequencies_hz
        out.vri[i] = local_vri
        for name, value in pose_coordinates(overall.configuration.pose, mechanism.spec.tool_point).items():
            out.coordinates[name][i] = value
        bar.update(True)


def _sweep_batched(mechanism: Mechanism, targets: Sequence[Target], out: _SweepArrays, bar: _Progress, **options: Any) -> None:
    """The batched path in chunks of :data:`_BATCH`; flagged poses go through the reference path."""
    from .batched import BatchedPipeline

    pipeline = BatchedPipeline(mechanism)
    flagged: list[int] = []
    for start in range(0, len(targets), _BATCH):
        chunk = np.arange(start, min(start + _BATCH, len(targets)))
        q, assembled = pipeline.assemble([targets[i] for i in chunk])
        good = np.zeros(chunk.size, dtype=bool)
        evaluated = np.zeros(int(np.sum(assembled)), dtype=bool)
        if evaluated.size:
            try:
                frequencies, vri, evaluated = pipeline.evaluate(q[assembled], options["normalisation"], options["gravity"], options["clearance"], options["offset"], options["c1"], options["c2"])
                # a non-finite number goes through the reference path, which names its cause
                evaluated = evaluated & np.all(np.isfinite(frequencies), axis=1) & np.all(np.isfinite(vri), axis=1)
            except np.linalg.LinAlgError:
                pass  # an exactly singular pose in the batch: all of it to the reference path
        if np.any(evaluated):
            good[np.flatnonzero(assembled)[evaluated]] = True
            done = chunk[good]
            out.frequencies[done], out.vri[done] = frequencies[evaluated], vri[evaluated]
            for name, values in pipeline.pose_coordinates(q[good]).items():
                out.coordinates[name][done] = values
            out.ok[done] = True
            for _ in done:
                bar.update(True)
        flagged.extend(chunk[~good].tolist())
    _sweep_reference(mechanism, targets, flagged, out, bar, **options)


def sweep_poses(
    mechanism: Mechanism,
    targets: Iterable[Target],
    *,
    model: str = "overall",
    rows: str = "paper",
    metric: str = "mechanism",
    normalisation: str = "unit",
    gravity: bool = True,
    clearance: bool = True,
    offset: str = "subtract",
    c1: float = 1.0,
    c2: float = 1.0,
    progress: bool | None = None,
    method: str = "auto",
) -> SweepResult:
    """Evaluate the vibration model at every target.

    At each pose: :func:`~spm_vib.vibration.model.vibration_model` (overall model) or its
    :meth:`~spm_vib.vibration.model.VibrationModel.ideal` model, its modes and its local
    free-vibration VRI (Eq. 51-52).

    Args:
        targets: :class:`Pose` objects or mappings of the independent coordinates (as
            :func:`~spm_vib.assembly.assemble` takes them), e.g. from :func:`workspace_grid`.
        model: ``"overall"``, ``"ideal"`` or ``"compliant"``.
        rows: deformation rows, ``"paper"`` or ``"reciprocal"``.
        metric: pseudo-inverse metric, ``"mechanism"`` or ``"world_origin"`` (:mod:`spm_vib.kinematics`).
        normalisation: mode shapes ``"unit"`` or ``"mass"``.
        gravity, clearance: include the static offset of gravity / clearance in the VRI.
        offset: ``"subtract"`` (Eq. 51 as printed) or ``"add"``.
        c1, c2: sizes of the initial displacement and velocity in the VRI.
        progress: show a progress bar; ``None``: only if stderr is a terminal.
        method: ``"reference"``: pose by pose, each assembly warm-started from the previous
            successful configuration; ``"batched"``: all poses at once
            (:mod:`spm_vib.batched`, the overall model with paper rows; every pose assembled
            from home; a pose it flags goes through the reference path); ``"auto"``: batched
            where it applies, else reference. Both give the same poses ok, the same reasons and
            the same numbers to 1e-9 (tests/test_batched.py).

    A pose raising :class:`~spm_vib.errors.SpmVibError` is kept with ``ok=False``, its reason
    and NaN numbers; no pose is dropped.

    Raises:
        InvalidArgumentError: an option outside its valid set, or ``method="batched"`` with
            options it does not cover.
    """
    from .batched import unsupported_reason

    check_choice("model", model, MODEL_KINDS)
    check_choice("rows", rows, ROW_KINDS)
    check_choice("normalisation", normalisation, NORMALISATIONS)
    check_choice("offset", offset, OFFSET_MODES)
    check_choice("method", method, SWEEP_METHODS)
    c1 = finite_number("c1 (initial displacement size)", c1, "m or rad", minimum=0.0)
    c2 = finite_number("c2 (initial velocity size)", c2, "m/s or rad/s", minimum=0.0)
    check_choice("metric", metric, METRICS)
    not_batched = unsupported_reason(model, rows, metric, mechanism)
    if method == "batched" and not_batched:
        raise InvalidArgumentError(f"method 'batched': {not_batched}")
    targets = list(targets)
    n_poses = len(targets)
    n_modes = {"overall": 6, "ideal": mechanism.spec.dof}.get(model) or vibration_model(mechanism, configuration=mechanism.home).compliant().n
    arrays = _SweepArrays(
        coordinates={name: np.full(n_poses, np.nan) for name in COORDINATE_NAMES},
        ok=np.zeros(n_poses, dtype=bool),
        reasons=[""] * n_poses,
        error_types=[""] * n_poses,
        frequencies=np.full((n_poses, n_modes), np.nan),
        vri=np.full((n_poses, len(DIRECTION_NAMES)), np.nan),
    )
    options = dict(model=model, rows=rows, metric=metric, normalisation=normalisation, gravity=gravity, clearance=clearance, offset=offset, c1=c1, c2=c2)
    bar = _Progress(n_poses, f"{mechanism.name} sweep", sys.stderr.isatty() if progress is None else bool(progress))
    try:
        if method == "reference" or not_batched:
            _sweep_reference(mechanism, targets, range(n_poses), arrays, bar, **options)
        else:
            _sweep_batched(mechanism, targets, arrays, bar, **options)
    finally:
        bar.close()
    return SweepResult(
        targets=targets,
        coordinates=arrays.coordinates,
        ok=arrays.ok,
        reasons=arrays.reasons,
        error_types=arrays.error_types,
        frequencies_hz=arrays.frequencies,
        vri=arrays.vri,
        mode_shape_normalisation=normalisation,
        robot=mechanism.name,
        model=model,
        rows=rows,
        metric=metric,
        gravity=bool(gravity),
        clearance=bool(clearance),
        offset=offset,
    )


# --- design sweeps -----------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class DesignSweep:
    """One :class:`SweepResult` per value of a design parameter.

    Iterating, ``len`` and indexing go over ``results``.

    Attributes:
        robot: benchmark robot name.
        parameter: the builder parameter varied (e.g. ``platform_radius``).
        values: its values, in the builder's units.
        results: the sweep at each value.
        mechanisms: the rebuilt robot at each value.
    """

    robot: str
    parameter: str
    values: list
    results: list[SweepResult]
    mechanisms: list[Mechanism] = field(repr=False, default_factory=list)

    def __len__(self) -> int:
        return len(self.results)

    def __iter__(self) -> Iterator[SweepResult]:
        return iter(self.results)

    def __getitem__(self, index: int) -> SweepResult:
        return self.results[index]

    def global_vri(self) -> list[dict[str, tuple[float, int]]]:
        """:meth:`SweepResult.global_vri` at each value."""
        return [r.global_vri() for r in self.results]


def _rebuilt(name: str, parameter: str, value: Any) -> Mechanism:
    from .description.builder import build_robot

    robot = build_robot(name, **{parameter: value})
    return load_description(robot.urdf_xml, robot.spec, source=f"{name} ({parameter}={value!r})")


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
        **sweep_kwargs: passed to :func:`sweep_poses`.

    Raises:
        InvalidArgumentError: unknown robot or parameter.
        DescriptionError, AssemblyError: a value that gives an invalid robot (as
            :func:`spm_vib.load_description` raises them).
    """
    targets_fn = targets_fn or (lambda mechanism: workspace_grid(mechanism, 11)[0])
    values = list(values)
    mechanisms = [_rebuilt(name, parameter, value) for value in values]
    results = [sweep_poses(mechanism, targets_fn(mechanism), **sweep_kwargs) for mechanism in mechanisms]
    return DesignSweep(robot=name, parameter=parameter, values=values, results=results, mechanisms=mechanisms)
