"""The commands of ``spm-vib`` that :mod:`spm_vib.cli.parser` names: modes, response, map, show,
check, wrenches, import (the designer's are in :mod:`spm_vib.cli.design`). Imported only when one
of them runs: this is where the numerics come in.
"""

from __future__ import annotations

import argparse
import json
import math
import signal
import sys
import time
from types import FrameType
from typing import TYPE_CHECKING, NoReturn

import numpy as np

from ..base.conventions import DIRECTION_NAMES
from ..base.errors import InvalidArgumentError, NonFiniteResultError
from ..base.options import ModelKind, Normalisation
from ..base.pose import COORDINATE_NAMES
from ..checks.cross_checks import run_checks
from ..description.mechanism import Mechanism
from ..display.outputs import FIGURE_SUFFIXES, OutputFiles
from ..sweeps.worker_pool import check_workers
from .common import clean_number, format_pose_coordinates, independent_values, load_model, load_robot_of, pose_dict
from .parser import PROG

if TYPE_CHECKING:
    from ..vibration.model import VibrationModel

__all__ = [
    "dominant_directions",
    "metric_note",
    "modes_report",
    "run_check",
    "run_import",
    "run_map",
    "run_modes",
    "run_response",
    "run_show",
    "run_wrenches",
]

_SIX_DOF = COORDINATE_NAMES[:6]
#: Bounds of numeric options: beyond them no result is meaningful (or representable).
MAX_SAMPLES = 1_000_000
MAX_DURATION_S = 1e6
MAX_FREQUENCY_HZ = 1e9
MAX_VECTOR_ENTRY = 1e12


def _vector(text: str, option: str, size: int = 6) -> np.ndarray:
    shown = text if len(text) <= 80 else text[:77] + "..."
    try:
        values = np.array([float(v) for v in text.split(",")])
    except ValueError:
        raise InvalidArgumentError(f"bad {option} {shown!r}: expected {size} numbers separated by commas") from None
    if values.size != size or not np.all(np.isfinite(values)):
        raise InvalidArgumentError(f"bad {option} {shown!r}: expected {size} finite numbers separated by commas, got {values.size}")
    if np.max(np.abs(values)) > MAX_VECTOR_ENTRY:
        raise InvalidArgumentError(f"bad {option} {shown!r}: entries may be at most {MAX_VECTOR_ENTRY:g} in magnitude")
    return values


def _require_finite_report(report: object, what: str, culprit: str, path: str = "") -> None:
    """Raise :class:`NonFiniteResultError` at the first number of ``report`` (nested dicts and
    lists) that is not finite, naming its field, ``what`` and ``culprit``."""
    if isinstance(report, dict):
        for key, value in report.items():
            _require_finite_report(value, what, culprit, f"{path}.{key}" if path else str(key))
    elif isinstance(report, (list, tuple)):
        for value in report:
            _require_finite_report(value, what, culprit, path)
    elif isinstance(report, float) and not math.isfinite(report):
        raise NonFiniteResultError(f"{what}: {path} is {report}; it comes from {culprit}")


def dominant_directions(shapes: np.ndarray, length: float) -> list[str]:
    """Per mode (column of platform motions ``q``), the direction whose motion moves the
    platform most: a rotation counts as the displacement ``|angle| L`` of a point at the
    characteristic length ``L`` (m), so rad and m are compared as lengths. A mode that does not
    move the platform is ``"internal"`` (compliant model)."""
    scores = np.abs(shapes) * np.array([length] * 3 + [1.0] * 3)[:, None]
    largest = float(np.max(scores)) if scores.size else 0.0
    return [DIRECTION_NAMES[int(np.argmax(column))] if np.max(column) > 1e-9 * largest else "internal" for column in scores.T]


def metric_note(model: VibrationModel) -> str | None:
    """A line for outputs of the paper's world-origin metric, which depends on where the robot sits."""
    if model.metric == "world_origin":
        return "pseudo-inverse metric: world origin (the paper's literal form): this result depends on where the robot sits in the world"
    return None


# --- modes ---------------------------------------------------------------------------------


def modes_report(mechanism: Mechanism, model: VibrationModel, model_kind: ModelKind = "overall", normalisation: Normalisation = "unit") -> dict:
    """Everything ``spm-vib modes`` prints, as JSON-ready data."""
    structural = model.structural(model_kind)
    modes = structural.modes(normalisation=normalisation)
    damped = structural.damped_modes()
    shapes = structural.basis @ modes.shapes
    dominant = dominant_directions(shapes, mechanism.characteristic_length)
    pose = pose_dict(mechanism, model)
    report = {
        "robot": mechanism.name,
        "model": model_kind,
        "rows": model.rows,
        "metric": model.metric,
        "metric_note": metric_note(model),
        "characteristic_length_m": mechanism.characteristic_length,
        "coordinate_axes": "robot axes: the platform frame's axes at the home pose",
        "pose": pose,
        "independent_coordinates": independent_values(mechanism, pose),
        "coordinates": list(DIRECTION_NAMES),
        "frequencies_hz": modes.frequencies_hz.tolist(),
        "damped_frequencies_hz": damped.damped_frequencies_hz.tolist(),
        "damping_ratios": damped.damping_ratio.tolist(),
        "overdamped": [bool(v) for v in damped.overdamped],
        "dominant_directions": dominant,
        "mode_shapes": shapes.tolist(),
        "mode_shape_normalisation": normalisation,
        "vri": structural.vri(normalisation=normalisation).as_dict(),
        "mass_matrix": structural.M.tolist(),
        "stiffness_matrix": structural.K.tolist(),
        "damping_matrix": structural.C.tolist(),
        "matrix_coordinates": {"overall": "platform q", "ideal": "ideal x, q = basis @ x", "compliant": "compliant x = [q; internal], q = basis @ x"}[
            model_kind
        ],
    }
    if model_kind != "overall":
        report["basis"] = structural.basis.tolist()
    return report


def _print_modes(report: dict) -> None:
    norm = {"unit": "unit 2-norm columns", "mass": "mass-normalised, Phi^T M Phi = I"}[report["mode_shape_normalisation"]]
    rows = f"{report['rows']} deformation rows, " if report["model"] != "compliant" else ""
    print(f"{report['robot']}: {report['model']} model ({rows}{report['metric']} metric), {len(report['frequencies_hz'])} modes")
    if report["metric_note"]:
        print(f"note: {report['metric_note']}")
    print(f"pose: {format_pose_coordinates({k: report['pose'][k] for k in _SIX_DOF})}")
    tool = {k: report["pose"][k] for k in COORDINATE_NAMES[6:]}
    print(f"      {format_pose_coordinates(tool)}  (independent: {', '.join(report['independent_coordinates'])})")
    print(f"mode shapes: {norm}; platform coordinates [rotation about x, y, z (rad); mass-centre translation along x, y, z (m)], robot axes")
    print(f"dominant direction: largest platform displacement, rotations counted at L = {report['characteristic_length_m']:.4g} m")
    print()
    print(f"{'mode':>4}  {'frequency (Hz)':>14}  {'damped (Hz)':>12}  {'damping ratio':>13}  {'over-damped':>11}  dominant direction")
    for k, f in enumerate(report["frequencies_hz"]):
        print(
            f"{k + 1:>4}  {f:>14.4f}  {report['damped_frequencies_hz'][k]:>12.4f}  {report['damping_ratios'][k]:>13.6f}  "
            f"{'yes' if report['overdamped'][k] else 'no':>11}  {report['dominant_directions'][k]}"
        )
    print()
    print("mode shapes (columns = modes):")
    shapes = np.array(report["mode_shapes"])
    for name, row in zip(DIRECTION_NAMES, shapes):
        unit = report["mode_shape_normalisation"] == "unit"
        print(f"  {name:<8}" + "".join(f"{(0.0 if abs(v) < 5e-6 else v):>12.5f}" if unit else f"{clean_number(v):>12.4e}" for v in row))
    print()
    print("local VRI (free vibration, Eq. 51-52):")
    for name, value in report["vri"].items():
        print(f"  {name:<8}  {value:.6e}")


def run_modes(args: argparse.Namespace) -> int:
    """``spm-vib modes``."""
    mechanism, model = load_model(args)
    report = modes_report(mechanism, model, args.model, args.normalisation)
    if getattr(args, "energy", False):
        from .design import energy_report

        report["energy"] = energy_report(model, args.model)
    _require_finite_report(report, f"{mechanism.name} modes", f"the spec {mechanism.spec.source} (its wrenches) and URDF")
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        _print_modes(report)
        if "energy" in report:
            from .design import print_energy

            print_energy(report["energy"])
    return 0


# --- response ------------------------------------------------------------------------------


def run_response(args: argparse.Namespace) -> int:
    """``spm-vib response``."""
    with OutputFiles() as outputs:
        return _response(args, outputs)


def _response(args: argparse.Namespace, outputs: OutputFiles) -> int:
    if args.frequency is not None and args.force is None:
        raise InvalidArgumentError("--frequency is only for a forced response (--force F --frequency HZ)")
    if args.force is not None and args.frequency is None:
        raise InvalidArgumentError("--force needs --frequency HZ")
    if not 2 <= args.samples <= MAX_SAMPLES:
        raise InvalidArgumentError(f"--samples must be from 2 to {MAX_SAMPLES}, got {args.samples}")
    if args.duration is not None and not (math.isfinite(args.duration) and 0 < args.duration <= MAX_DURATION_S):
        raise InvalidArgumentError(f"--duration must be a positive time of at most {MAX_DURATION_S:g} s, got {args.duration}")
    if args.frequency is not None and not (math.isfinite(args.frequency) and 0 <= args.frequency <= MAX_FREQUENCY_HZ):
        raise InvalidArgumentError(f"--frequency must be a non-negative frequency of at most {MAX_FREQUENCY_HZ:g} Hz, got {args.frequency}")
    x0 = _vector(args.free, "--free") if args.free is not None else None
    force = _vector(args.force, "--force") if args.force is not None else None
    csv_target = outputs.request("--csv", args.csv) if args.csv else None
    png_target = outputs.request("--png", args.png, FIGURE_SUFFIXES) if args.png else None
    mechanism, model = load_model(args)
    f1 = float(model.modes().frequencies_hz[0])
    if args.duration is not None:
        duration = args.duration
    elif args.force is not None and args.frequency > 0:
        duration = max(10.0 / f1, 5.0 / args.frequency)  # 5 excitation periods at least
    else:
        duration = 10.0 / f1
    t = np.linspace(0.0, duration, args.samples)
    option = "--free" if x0 is not None else "--force/--frequency"
    try:
        if x0 is not None:
            result = model.free_response(t, x0)
            title = f"{mechanism.name}: free response from x0 = [{', '.join(f'{v:.3g}' for v in x0)}]"
        else:
            assert force is not None, "--free and --force are a required pair of exclusive options"
            result = model.forced_response(t, force, 2.0 * math.pi * args.frequency)
            title = f"{mechanism.name}: steady response to F = [{', '.join(f'{v:.3g}' for v in force)}] cos(2 pi {args.frequency:g} Hz t)"
    except NonFiniteResultError as error:
        raise NonFiniteResultError(f"{mechanism.name} response to {option}: {error}") from None
    q = result.coordinates
    header = ["time_s", *(f"{d}_{'rad' if d.startswith('about') else 'm'}" for d in DIRECTION_NAMES)]
    if csv_target is not None:
        with outputs.stage(csv_target).open("w", encoding="utf-8") as handle:
            handle.write(",".join(header) + "\n")
            for i in range(t.size):
                handle.write(",".join(repr(float(v)) for v in (t[i], *q[:, i])) + "\n")
    if png_target is not None:
        from ..display.plots import save_response

        save_response(outputs.stage(png_target), t, q, title)
    outputs.commit()
    if csv_target is not None:
        print(f"wrote {csv_target} ({t.size} samples)")
    if png_target is not None:
        print(f"wrote {png_target}")
    pose = pose_dict(mechanism, model)
    if args.csv or args.png:
        print(f"{title}; pose {format_pose_coordinates(independent_values(mechanism, pose))}; {duration:.6g} s")
        print("peak |q|: " + ", ".join(f"{d}={np.max(np.abs(q[k])):.6g}" for k, d in enumerate(DIRECTION_NAMES)))
        return 0
    print(f"# {title}")
    print(
        f"# pose {format_pose_coordinates(independent_values(mechanism, pose))}; platform displacement q (rad, m; robot axes) from the assembled pose, static offset included"
    )
    print("".join(f"{h:>16}" for h in header))
    for i in range(t.size):
        print(f"{t[i]:>16.8e}" + "".join(f"{v:>16.8e}" for v in q[:, i]))
    return 0


# --- map -----------------------------------------------------------------------------------


def run_map(args: argparse.Namespace) -> int:
    """``spm-vib map``."""
    with OutputFiles() as outputs:
        return _map(args, outputs)


def _map(args: argparse.Namespace, outputs: OutputFiles) -> int:
    from ..sweeps import sweep
    from ..sweeps.workload import plan_grid_sweep

    out_target = outputs.request("--out", args.out, (".npz", ".csv")) if args.out is not None else None
    png_target = outputs.request("--png", args.png, FIGURE_SUFFIXES) if args.png is not None else None
    if args.grid < 1:
        raise InvalidArgumentError(f"--grid (points per axis) must be a positive integer, got {args.grid}")
    check_workers(args.workers, "--workers (processes)")
    mechanism = load_robot_of(args)
    options = {"model": args.model, "rows": args.rows, "metric": args.metric, "normalisation": args.normalisation}
    plan = plan_grid_sweep(mechanism, args.grid, allow_long=args.allow_long, workers=args.workers, **options)
    targets, axes = sweep.workspace_grid(mechanism, args.grid)
    if getattr(args, "quantity", "first_frequency") not in ("first_frequency", "vri"):
        from .design import run_quantity_map

        return run_quantity_map(args, mechanism, targets, axes, outputs)
    result = sweep.sweep_poses(mechanism, targets, progress=True if plan.show_progress else None, workers=args.workers, **options)
    names = list(mechanism.spec.independent_coordinates or _SIX_DOF)
    shape = " x ".join(str(a.size) for a in axes.values())
    failures = result.failures()
    if result.n_ok == 0:
        first = failures[0][1] if failures else "no pose"
        raise NonFiniteResultError(
            f"{mechanism.name}: none of the {result.n_poses} poses of the --grid {args.grid} map could be evaluated (pose 0: {' '.join(first.split())[:200]})"
        )
    finite = result.first_frequency_hz[result.ok]
    _require_finite_report(
        {"frequencies": result.frequencies_hz[result.ok].tolist(), "vri": result.vri[result.ok].tolist()},
        f"{mechanism.name} map",
        f"the spec {mechanism.spec.source}",
    )
    if out_target is not None:
        result.save(outputs.stage(out_target))
    if png_target is not None:
        from ..display.plots import save_heat_maps

        title = (
            f"{mechanism.name}: {args.model} model over the workspace ({', '.join(f'{k}={v:.4g}' for k, v in sweep.grid_coordinates(mechanism)[1].items())})"
        )
        save_heat_maps(outputs.stage(png_target), axes, result.first_frequency_hz, result.vri, title)
    outputs.commit()
    print(
        f"{mechanism.name}: {result.n_poses} poses on a {shape} grid over {', '.join(axes)} ({args.model} model, {args.metric} metric); {len(failures)} failed"
    )
    for index, reason in failures[:5]:
        print(f"  failed pose {index}: {reason}")
    if len(failures) > 5:
        print(f"  ... and {len(failures) - 5} more")
    print(f"first natural frequency: {np.min(finite):.4f} .. {np.max(finite):.4f} Hz")
    print("global VRI (Eq. 55): largest local VRI over the workspace, and its pose")
    for direction, (value, index) in result.global_vri().items():
        where = format_pose_coordinates({n: float(result.coordinates[n][index]) for n in names})
        print(f"  {direction:<8}  {value:.6e}  at {where}")
    for target in (out_target, png_target):
        if target is not None:
            print(f"wrote {target}")
    return 0


# --- show ----------------------------------------------------------------------------------


def run_show(args: argparse.Namespace) -> int:
    """``spm-vib show``."""
    with OutputFiles() as outputs:
        return _show(args, outputs)


def _show(args: argparse.Namespace, outputs: OutputFiles) -> int:
    from ..display import viewer

    html_target = outputs.request("--html", args.html, (".html", ".htm")) if args.html is not None else None
    if args.amplitude is not None and not (math.isfinite(args.amplitude) and args.amplitude > 0):
        raise InvalidArgumentError(f"--amplitude must be a positive length (m), got {args.amplitude}")
    mechanism, model = load_model(args)
    if args.amplitude is not None and args.amplitude > mechanism.size:
        raise InvalidArgumentError(f"--amplitude {args.amplitude:g} m is larger than {mechanism.name} itself (size {mechanism.size:.3g} m)")
    if html_target is not None:
        animation = viewer.write_static_html(outputs.stage(html_target), model, args.mode, args.amplitude, args.model, not args.simple_shapes)
        outputs.commit()
        print(
            f"wrote {args.html}: {mechanism.name}, mode {animation.mode} of the {animation.model_kind} model "
            f"({animation.frequency_hz:.4f} Hz), largest platform-point displacement {animation.amplitude:.4g} m"
        )
        return 0

    def stop(signum: int, frame: FrameType | None) -> NoReturn:  # SIGTERM like Ctrl-C: the meshcat server (own session) must not outlive us
        raise KeyboardInterrupt

    try:
        previous = signal.signal(signal.SIGTERM, stop)
    except ValueError:  # not the main thread
        previous = None
    try:
        return _serve(mechanism, model, args)
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def _serve(mechanism: Mechanism, model: VibrationModel, args: argparse.Namespace) -> int:
    from ..display import viewer  # imported already by _show

    with viewer.MeshcatSession() as session:
        animation = viewer.show_mode(session, model, args.mode, args.amplitude, args.model, not args.simple_shapes)
        print(f"meshcat: {session.url}", flush=True)
        print(
            f"animating {mechanism.name}, mode {animation.mode} of the {animation.model_kind} model "
            f"({animation.frequency_hz:.4f} Hz, slowed down); press Ctrl-C to stop",
            flush=True,
        )
        print(animation.caption, flush=True)
        try:
            while session.server_process is None or session.server_process.poll() is None:
                time.sleep(0.2)
        except KeyboardInterrupt:
            pass
        else:
            print(f"{PROG}: the meshcat server exited unexpectedly (status {session.server_process.returncode})", file=sys.stderr)
            return 1
    print("meshcat server stopped", flush=True)
    return 0


# --- check ---------------------------------------------------------------------------------


def run_check(args: argparse.Namespace) -> int:
    """``spm-vib check``."""
    mechanism = load_robot_of(args)
    checks = run_checks(mechanism)
    print(f"{mechanism.name}: cross-checks at the home pose")
    for check in checks:
        print("  " + check.line())
    failed = sum(c.failed for c in checks)
    warned = sum(c.applicable and not c.passed and c.warning for c in checks)
    skipped = sum(not c.applicable for c in checks)
    print(f"{sum(c.passed for c in checks)} passed, {warned} warnings, {failed} failed" + (f", {skipped} not applicable" if skipped else ""))
    return 1 if failed else 0


# --- wrenches ------------------------------------------------------------------------------


def run_wrenches(args: argparse.Namespace) -> int:
    """``spm-vib wrenches``."""
    with OutputFiles() as outputs:
        return _wrenches(args, outputs)


def _wrenches(args: argparse.Namespace, outputs: OutputFiles) -> int:
    from ..mechanism.wrench_derivation import derived_wrench_system, wrenches_yaml

    yaml_target = outputs.request("--yaml", args.yaml, (".yaml", ".yml")) if args.yaml is not None else None
    mechanism = load_robot_of(args)
    derived = derived_wrench_system(mechanism)
    print(f"{mechanism.name}: wrench systems at the home pose (unit wrenches [f; m] about the world origin)")
    for chain in derived:
        print(f"chain {chain.chain}: twist system of rank {chain.twist_rank}; {len(chain.constraint)} constraint wrenches")
        for wrench in chain.constraint:
            flag = "" if wrench.named else "  (no direction form fits: a fixed vector in a link frame)"
            print(f"  constraint  {wrench.entry['name']}: {wrench.describe()}{flag}")
        for wrench in chain.actuation:
            print(f"  actuation   {wrench.entry['name']}: {wrench.describe()}")
    block = wrenches_yaml(derived)
    print("every stiffness and damping below is a placeholder; a constraint wrench's link (where its compliance sits) is the chain's last link: edit both")
    if yaml_target is not None:
        outputs.stage(yaml_target).write_text(block, encoding="utf-8")
        outputs.commit()
        print(f"wrote {yaml_target}")
    else:
        print()
        print(block, end="")
    return 0


# --- import --------------------------------------------------------------------------------


def run_import(args: argparse.Namespace) -> int:
    """``spm-vib import``."""
    from ..importers import import_robot

    print(import_robot(args.format, args.source, args.out, platform=args.platform).text())
    return 0
