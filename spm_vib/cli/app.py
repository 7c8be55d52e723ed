"""The ``spm-vib`` command line: modes, responses, workspace maps, the meshcat viewer and checks.

::

    spm-vib modes ROBOT [--pose x=0.01,z=0.8] [--model overall|ideal|compliant] [--metric mechanism|world_origin] [--rows paper|reciprocal]
                        [--normalise unit|mass] [--json]
    spm-vib response ROBOT [--pose ...] (--free X0 | --force F --frequency HZ)
                           [--duration S] [--samples N] [--csv FILE] [--png FILE]
    spm-vib map ROBOT [--grid N] [--workers N] [--allow-long] [--out FILE.npz|FILE.csv] [--png FILE]
    spm-vib show ROBOT [--mode K] [--amplitude A] [--model KIND] [--html FILE] [--simple-shapes] [--pose ...]
    spm-vib check ROBOT
    spm-vib import gepetto|mjcf SOURCE --out DIR [--platform LINK]

ROBOT is a bundled robot name or the path of a spec file. Platform coordinates are
``q = [rotation about x, y, z (rad); mass-centre translation along x, y, z (m)]``, in the robot
axes (the platform frame's axes at the home pose; the world axes for every bundled robot).
A user error (unknown robot, bad pose, unreachable pose, bad spec file, bad option, a result
that is not finite, an output file that cannot be written) prints one line
``spm-vib: error: ...`` on stderr and exits with status 2; ``check`` exits with 1 if a check
fails. Output files are checked before any computation and written atomically
(:mod:`spm_vib.display.outputs`): a failing command leaves none of them.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import os
import signal
import sys
import time
import warnings
from collections.abc import Sequence

import numpy as np

from ..base.conventions import DIRECTION_NAMES
from ..base.errors import InvalidArgumentError, NonFiniteResultError, SpmVibError
from ..base.pose import COORDINATE_NAMES
from ..checks.cross_checks import run_checks
from ..description.catalog import bundled_robot_names
from ..description.mechanism import Mechanism
from ..display.outputs import FIGURE_SUFFIXES, OutputFiles
from ..mechanism.kinematics import METRICS
from ..mechanism.loading import load_robot
from ..mechanism.wrench_system import ROW_KINDS
from ..sweeps.worker_pool import check_workers
from ..vibration.model import MODEL_KINDS
from ..vibration.modes import NORMALISATIONS
from .common import _clean, _fmt_coordinates, _independent, _load, _pose_dict, parse_pose, pose_target

__all__ = ["main", "parse_pose", "pose_target"]

PROG = "spm-vib"
_SIX_DOF = COORDINATE_NAMES[:6]
#: Bounds of numeric options: beyond them no result is meaningful (or representable).
MAX_SAMPLES = 1_000_000
MAX_DURATION_S = 1e6
MAX_FREQUENCY_HZ = 1e9
MAX_VECTOR_ENTRY = 1e12
#: Longest error message printed (characters).
MAX_MESSAGE_CHARS = 500


class UsageError(SpmVibError):
    """A command line that argparse rejects."""


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line (``spm-vib: error: ...``), exit status 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        if message.endswith("expected one argument"):  # e.g. "--free -1e-4,0,...": the value looks like an option
            message += "; for a value starting with '-', write the option as --name=VALUE (e.g. --free=-1e-4,0,0,0,0,0)"
        raise UsageError(f"{message} (see '{self.prog} --help')")


# --- pose arguments: spm_vib.cli.common ------------------------------------------------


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


def metric_note(model) -> str | None:
    """A line for outputs of the paper's world-origin metric, which depends on where the robot sits."""
    if model.metric == "world_origin":
        return "pseudo-inverse metric: world origin (the paper's literal form): this result depends on where the robot sits in the world"
    return None


# --- modes ---------------------------------------------------------------------------------


def modes_report(mechanism: Mechanism, model, model_kind: str = "overall", normalisation: str = "unit") -> dict:
    """Everything ``spm-vib modes`` prints, as JSON-ready data."""
    structural = model.structural(model_kind)
    modes = structural.modes(normalisation=normalisation)
    damped = structural.damped_modes()
    shapes = structural.basis @ modes.shapes
    dominant = dominant_directions(shapes, mechanism.characteristic_length)
    pose = _pose_dict(mechanism, model)
    report = {
        "robot": mechanism.name,
        "model": model_kind,
        "rows": model.rows,
        "metric": model.metric,
        "metric_note": metric_note(model),
        "characteristic_length_m": mechanism.characteristic_length,
        "coordinate_axes": "robot axes: the platform frame's axes at the home pose",
        "pose": pose,
        "independent_coordinates": _independent(mechanism, pose),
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
    print(f"pose: {_fmt_coordinates({k: report['pose'][k] for k in _SIX_DOF})}")
    tool = {k: report["pose"][k] for k in COORDINATE_NAMES[6:]}
    print(f"      {_fmt_coordinates(tool)}  (independent: {', '.join(report['independent_coordinates'])})")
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
        print(f"  {name:<8}" + "".join(f"{(0.0 if abs(v) < 5e-6 else v):>12.5f}" if unit else f"{_clean(v):>12.4e}" for v in row))
    print()
    print("local VRI (free vibration, Eq. 51-52):")
    for name, value in report["vri"].items():
        print(f"  {name:<8}  {value:.6e}")


def _cmd_modes(args) -> int:
    mechanism, model = _load(args)
    report = modes_report(mechanism, model, args.model, args.normalise)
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


def _cmd_response(args) -> int:
    with OutputFiles() as outputs:
        return _response(args, outputs)


def _response(args, outputs: OutputFiles) -> int:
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
    mechanism, model = _load(args)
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
    pose = _pose_dict(mechanism, model)
    if args.csv or args.png:
        print(f"{title}; pose {_fmt_coordinates(_independent(mechanism, pose))}; {duration:.6g} s")
        print("peak |q|: " + ", ".join(f"{d}={np.max(np.abs(q[k])):.6g}" for k, d in enumerate(DIRECTION_NAMES)))
        return 0
    print(f"# {title}")
    print(
        f"# pose {_fmt_coordinates(_independent(mechanism, pose))}; platform displacement q (rad, m; robot axes) from the assembled pose, static offset included"
    )
    print("".join(f"{h:>16}" for h in header))
    for i in range(t.size):
        print(f"{t[i]:>16.8e}" + "".join(f"{v:>16.8e}" for v in q[:, i]))
    return 0


# --- map -----------------------------------------------------------------------------------


def _cmd_map(args) -> int:
    with OutputFiles() as outputs:
        return _map(args, outputs)


def _map(args, outputs: OutputFiles) -> int:
    from ..sweeps import sweep
    from ..sweeps.workload import plan_grid_sweep

    out_target = outputs.request("--out", args.out, (".npz", ".csv")) if args.out is not None else None
    png_target = outputs.request("--png", args.png, FIGURE_SUFFIXES) if args.png is not None else None
    if args.grid < 1:
        raise InvalidArgumentError(f"--grid (points per axis) must be a positive integer, got {args.grid}")
    check_workers(args.workers, "--workers (processes)")
    mechanism = load_robot(args.robot)
    options = {"model": args.model, "rows": args.rows, "metric": args.metric, "normalisation": args.normalise}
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
        where = _fmt_coordinates({n: float(result.coordinates[n][index]) for n in names})
        print(f"  {direction:<8}  {value:.6e}  at {where}")
    for target in (out_target, png_target):
        if target is not None:
            print(f"wrote {target}")
    return 0


# --- show ----------------------------------------------------------------------------------


def _cmd_show(args) -> int:
    with OutputFiles() as outputs:
        return _show(args, outputs)


def _show(args, outputs: OutputFiles) -> int:
    from ..display import viewer

    html_target = outputs.request("--html", args.html, (".html", ".htm")) if args.html is not None else None
    if args.amplitude is not None and not (math.isfinite(args.amplitude) and args.amplitude > 0):
        raise InvalidArgumentError(f"--amplitude must be a positive length (m), got {args.amplitude}")
    mechanism, model = _load(args)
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

    def stop(signum, frame):  # SIGTERM like Ctrl-C: the meshcat server (own session) must not outlive us
        raise KeyboardInterrupt

    try:
        previous = signal.signal(signal.SIGTERM, stop)
    except ValueError:  # not the main thread
        previous = None
    try:
        return _serve(viewer, mechanism, model, args)
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def _serve(viewer, mechanism: Mechanism, model, args) -> int:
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


def _cmd_check(args) -> int:
    mechanism = load_robot(args.robot)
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


def _cmd_wrenches(args) -> int:
    with OutputFiles() as outputs:
        return _wrenches(args, outputs)


def _wrenches(args, outputs: OutputFiles) -> int:
    from ..mechanism.wrench_derivation import derived_wrench_system, wrenches_yaml

    yaml_target = outputs.request("--yaml", args.yaml, (".yaml", ".yml")) if args.yaml is not None else None
    mechanism = load_robot(args.robot)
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


# --- parser --------------------------------------------------------------------------------


def _cmd_import(args) -> int:
    from ..importers import import_robot

    print(import_robot(args.format, args.source, args.out, platform=args.platform).text())
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The ``spm-vib`` argument parser."""
    parser = _Parser(
        prog=PROG,
        description="Vibration analysis of spatial parallel robots (Fan et al. 2023) on Pinocchio.",
        epilog=f"bundled robots: {', '.join(bundled_robot_names())}. Run '{PROG} COMMAND --help' for a command's options.",
    )
    from importlib.metadata import PackageNotFoundError, version

    with contextlib.suppress(PackageNotFoundError):  # pragma: no cover - not installed
        parser.add_argument("--version", action="version", version=f"{PROG} {version('spm_vib')}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    robot_help = f"a bundled robot ({', '.join(bundled_robot_names())}) or the path of a spec file"
    pose_help = (
        "the pose, name=value pairs separated by commas: x y z roll pitch yaw (m, rad) for a 6-DOF robot, "
        "else the robot's independent coordinates (e.g. tool_x,tool_y,tool_z); missing ones take their home values "
        "(default: home), e.g. x=0.01,y=0,z=0.8,roll=0,pitch=0,yaw=0"
    )

    def common(sub: argparse.ArgumentParser, pose: bool = True) -> None:
        sub.add_argument("robot", metavar="ROBOT", help=robot_help)
        if pose:
            sub.add_argument("--pose", default=None, metavar="NAME=VALUE,...", help=pose_help)

    def model_options(sub: argparse.ArgumentParser, rows_and_normalisation: bool = True) -> None:
        """``--model`` and, unless ``rows_and_normalisation`` is false, ``--rows`` and ``--normalise``."""
        sub.add_argument(
            "--model",
            choices=MODEL_KINDS,
            default="overall",
            help="overall model of the paper (6 modes, default), ideal model (rigid constraints, one mode per DOF) or compliant model (virtual joints, Pinocchio)",
        )
        sub.add_argument(
            "--metric",
            choices=METRICS,
            default="mechanism",
            help="metric of the chain pseudo-inverse: mechanism (mass centre and characteristic length, default) or world_origin (the paper's literal form, which depends on where the robot sits)",
        )
        if rows_and_normalisation:
            sub.add_argument("--rows", choices=ROW_KINDS, default="paper", help="deformation Jacobian rows (default paper)")
            sub.add_argument(
                "--normalise", choices=NORMALISATIONS, default="unit", help="mode-shape normalisation, also of the VRI: unit 2-norm (default) or mass"
            )

    sub = commands.add_parser(
        "modes", help="natural frequencies, damping, mode shapes and local VRI at a pose", description="Print the modes of the vibration model at a pose."
    )
    common(sub)
    model_options(sub)
    sub.add_argument("--json", action="store_true", help="print one JSON object (frequencies, damping, shapes, VRI, M, K, C)")
    sub.add_argument(
        "--energy", action="store_true", help="also the modal strain-energy share of every wrench spring and the kinetic-energy share of every body"
    )
    sub.set_defaults(run=_cmd_modes)

    sub = commands.add_parser(
        "response",
        help="free or forced response of the platform",
        description="Free vibration from an initial displacement, or steady response to a harmonic generalised force, "
        "of the overall model (gravity and clearance offsets included), by modal superposition.",
    )
    common(sub)
    kind = sub.add_mutually_exclusive_group(required=True)
    kind.add_argument(
        "--free",
        metavar="X0",
        help="initial platform displacement q(0): rotation about x, y, z (rad), then mass-centre translation along x, y, z (m), robot axes; six comma-separated values",
    )
    kind.add_argument(
        "--force",
        metavar="F",
        help="generalised force amplitude, in the order of q: moments about x, y, z through the platform mass centre (N m), then forces along x, y, z (N), robot axes; six comma-separated values, applied as F cos(2 pi f t)",
    )
    sub.add_argument("--frequency", type=float, metavar="HZ", help="excitation frequency of --force (Hz)")
    sub.add_argument("--duration", type=float, metavar="S", help="time span (s); default 10 periods of the first mode (forced: at least 5 excitation periods)")
    sub.add_argument("--samples", type=int, default=201, metavar="N", help="number of time samples (default 201)")
    sub.add_argument("--csv", metavar="FILE", help="write time and the six coordinates to a CSV file")
    sub.add_argument("--png", metavar="FILE", help="plot the response to a PNG (or .svg) file")
    sub.set_defaults(run=_cmd_response, rows="paper")

    sub = commands.add_parser(
        "map",
        help="first frequency and VRI over a grid of the workspace",
        description="Sweep the vibration model over an N x N grid of the workspace (two coordinates varied, the others at home); "
        "print the global VRI and where it occurs.",
    )
    common(sub, pose=False)
    sub.add_argument(
        "--grid", type=int, default=5, metavar="N", help="points per grid axis (default 5); a grid whose estimated run time exceeds 5 min is refused"
    )
    sub.add_argument("--allow-long", action="store_true", help="run a grid even if its estimated run time exceeds 5 min (progress is shown on stderr)")
    model_options(sub)
    sub.add_argument("--out", metavar="FILE", help="save the sweep to FILE.npz or FILE.csv")
    sub.add_argument("--png", metavar="FILE", help="heat maps of the first frequency and the VRI (PNG or .svg)")
    sub.add_argument("--workers", type=int, default=1, metavar="N", help="processes sharing the poses (default 1; the map is the same for any N)")
    from .design import add_map_options

    add_map_options(sub)
    sub.set_defaults(run=_cmd_map)

    sub = commands.add_parser(
        "show",
        help="animate a mode shape in meshcat (live, or a static HTML file)",
        description="Animate mode K: the platform moving along the mode shape, every chain following. Links are drawn from the "
        "URDF's visual geometry (boxes, cylinders, spheres, meshes) where they have some, with simple shapes elsewhere. Without "
        "--html, start a meshcat server, print its URL and animate until Ctrl-C; with --html, write a self-contained HTML file.",
    )
    common(sub)
    sub.add_argument("--mode", type=int, default=1, metavar="K", help="mode index, 1 = lowest frequency (default 1)")
    sub.add_argument("--amplitude", type=float, metavar="A", help="largest displacement of a platform point (m); default 10%% of the platform radius")
    model_options(sub, rows_and_normalisation=False)
    sub.add_argument("--html", metavar="FILE", help="write a static HTML page with the animation (and its caption; meshes embedded) instead of serving it")
    sub.add_argument(
        "--simple-shapes",
        action="store_true",
        help="ignore the URDF's visual geometry: draw every link with spm_vib's simple shapes (cylinders, spheres, a disc platform)",
    )
    sub.set_defaults(run=_cmd_show, rows="paper")

    sub = commands.add_parser(
        "check",
        help="run the cross-checks for a robot",
        description="Cross-checks at the home pose (closure, chain Jacobians, M, K, modes, Pinocchio references); exit status 1 if one fails.",
    )
    common(sub, pose=False)
    sub.set_defaults(run=_cmd_check)

    sub = commands.add_parser(
        "wrenches",
        help="derive each chain's constraint-wrench system and actuation wrenches",
        description="Per chain at the home pose: its twist system's rank, a basis of its constraint wrenches (forces with their "
        "lines, couples with their axes, in the robot's frame names where a direction form fits, checked at a nearby pose) and the "
        "actuation wrench of each actuated joint; then a ready wrenches: block with placeholder stiffness and damping.",
    )
    common(sub, pose=False)
    sub.add_argument("--yaml", metavar="FILE", help="write the wrenches: block to FILE instead of printing it")
    sub.set_defaults(run=_cmd_wrenches)

    sub = commands.add_parser(
        "import",
        help="import a robot from another format into a robot folder (URDF + spec)",
        description="Write DIR/<name>.urdf and DIR/<name>.yaml from a Gepetto example-parallel-robots folder (robot.urdf + "
        "robot.yaml) or an MJCF file, with stiffness and damping as marked placeholders; print what must be filled in "
        "(docs/import_gepetto.md, docs/import_mjcf.md).",
    )
    sub.add_argument("format", choices=("gepetto", "mjcf"), help="source format")
    sub.add_argument("source", help="the Gepetto robot folder or the MJCF file")
    sub.add_argument("--out", required=True, metavar="DIR", help="robot folder to write (its name is the robot's name)")
    sub.add_argument("--platform", metavar="LINK", help="the link to make the platform (default: chosen by rule)")
    sub.set_defaults(run=_cmd_import)

    from .design import add_design_commands

    add_design_commands(commands, common, model_options)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``spm-vib`` with ``argv`` (default ``sys.argv[1:]``); return the exit status."""
    parser = build_parser()
    try:
        args = parser.parse_args(list(sys.argv[1:] if argv is None else argv))
        with warnings.catch_warnings():  # overflow warnings: every result is checked finite instead
            warnings.simplefilter("ignore", RuntimeWarning)
            return int(args.run(args))
    except SystemExit as stop:  # --help, --version
        return stop.code if isinstance(stop.code, int) else 0
    except SpmVibError as error:
        message = " ".join(str(error).split()) or type(error).__name__
        if len(message) > MAX_MESSAGE_CHARS:  # a safety net: messages abridge the values they quote
            message = message[: MAX_MESSAGE_CHARS - 3] + "..."
        print(f"{PROG}: error: {message}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # e.g. `spm-vib modes ... | head`
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 1
    except OSError as error:
        where = f" {str(error.filename)[:200]}" if error.filename else ""
        print(f"{PROG}: error: cannot use{where}: {error.strerror or error}", file=sys.stderr)
        return 2
    except (MemoryError, RecursionError) as error:  # a safety net: the input limits should prevent these
        print(f"{PROG}: error: the input is too large to process ({type(error).__name__})", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
