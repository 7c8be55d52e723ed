"""The designer's commands of ``spm-vib``: tool stiffness, FRFs, modal energy, sensitivities, stiffness maps.

::

    spm-vib stiffness ROBOT [--pose ...] [--model overall|ideal|compliant] [--json]
    spm-vib frf ROBOT --input along_x --output along_x [--frf-kind receptance|accelerance] [--model ...]
                      [--fmin HZ] [--fmax HZ] [--points N] [--png FILE] [--csv FILE]
    spm-vib sensitivity ROBOT [--pose ...] [--model ...] [--parameter NAME ...] [--json]
    spm-vib modes ROBOT --energy                     (strain- and kinetic-energy shares)
    spm-vib map ROBOT --quantity min_translational_stiffness|tool_deflection [--load along_z=-100]

Tool-point quantities are in robot axes at the tool point, in the order ``about_x ... along_z``
(docs/conventions.md, "Tool point"). Their arguments are in :mod:`spm_vib.cli.parser`.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, cast

import numpy as np

from ..base.conventions import DIRECTION_NAMES
from ..base.errors import InvalidArgumentError
from ..base.options import ModelKind
from ..vibration.frf import frequency_axis, frequency_response
from ..vibration.modal_energy import modal_energy
from ..vibration.sensitivity import sensitivity
from ..vibration.tool_point import load_vector
from ..vibration.tool_stiffness import tool_stiffness

if TYPE_CHECKING:
    from ..description.mechanism import Mechanism
    from ..display.outputs import OutputFiles
    from ..mechanism.assembly import Target
    from ..vibration.model import VibrationModel
    from ..vibration.tool_stiffness import PrincipalStiffness

__all__ = [
    "energy_report",
    "parse_load",
    "print_energy",
    "run_frf",
    "run_quantity_map",
    "run_sensitivity",
    "run_stiffness",
    "stiffness_report",
]


def _json_number(value: float) -> float | None:
    """JSON has no infinity: ``None`` (null) stands for an infinite (rigid) stiffness."""
    return None if not math.isfinite(value) else float(value)


def parse_load(text: str) -> np.ndarray:
    """``"along_z=-100,about_x=2"`` -> ``L = [m; f]`` (N m, N) at the tool point.

    Raises:
        InvalidArgumentError: malformed text, unknown component.
    """
    components: dict[str, str] = {}
    for item in text.split(","):
        name, sep, value = item.strip().partition("=")
        if not sep:
            raise InvalidArgumentError(f"bad --load {text!r}: expected name=value pairs, e.g. along_z=-100,about_x=2")
        components[name.strip()] = value.strip()
    # load_vector parses each value with float() and reports one that is not a number itself;
    # its annotation (Mapping[str, float]) does not say it takes the strings of the command line.
    return load_vector(cast("Mapping[str, float]", components))


# --- stiffness ---------------------------------------------------------------------------


def stiffness_report(mechanism: Mechanism, model: VibrationModel, kind: ModelKind) -> dict:
    """Everything ``spm-vib stiffness`` prints, JSON-ready (``null`` = infinite stiffness)."""
    from .common import independent_values, pose_dict

    result = tool_stiffness(model, model=kind)
    pose = pose_dict(mechanism, model)

    def principal(p: PrincipalStiffness) -> dict[str, list]:
        return {"stiffness": [_json_number(v) for v in p.values], "directions": p.directions.T.tolist()}

    return {
        "robot": mechanism.name,
        "model": kind,
        "pose": pose,
        "independent_coordinates": independent_values(mechanism, pose),
        "frame": "robot axes at the tool point",
        "tool_point_platform_frame_m": result.point.point.tolist(),
        "tool_point_world_m": result.point.world.tolist(),
        "order": list(DIRECTION_NAMES),
        "deflection": "[rotation (rad); tool-point translation (m)]",
        "load": "[moment about the tool point (N m); force (N)]",
        "compliance": result.compliance.tolist(),
        "stiffness": result.stiffness.tolist(),
        "rank": result.rank,
        "stiffness_note": "full inverse"
        if result.rank == 6
        else f"pseudo-inverse on the {result.rank}-dimensional mobility subspace; infinite against any deflection outside it",
        "mobility": result.mobility.T.tolist(),
        "translational_principal": principal(result.translational),
        "rotational_principal": principal(result.rotational),
        "min_translational_stiffness_n_per_m": _json_number(result.min_translational_stiffness),
    }


def _fmt_stiffness(value: float | None, unit: str) -> str:
    return f"{'inf (rigid)':>14}" if value is None else f"{value:>14.6e} {unit}"


def run_stiffness(args: argparse.Namespace) -> int:
    """``spm-vib stiffness``."""
    from .common import format_pose_coordinates, load_model

    mechanism, model = load_model(args)
    report = stiffness_report(mechanism, model, args.model)
    if args.json:
        print(json.dumps(report, indent=2))
        return 0
    print(
        f"{report['robot']}: {report['model']} model, stiffness at the tool point {np.round(report['tool_point_platform_frame_m'], 6).tolist()} m (platform frame)"
    )
    print(f"pose: {format_pose_coordinates(report['independent_coordinates'])}")
    print("frame: robot axes at the tool point; order about_x about_y about_z along_x along_y along_z")
    print("deflection u = [rotation (rad); translation (m)], load L = [moment (N m); force (N)], u = C L, L = K u")
    if report["rank"] < 6:
        print(f"rank {report['rank']}: {report['stiffness_note']}")
    for title, key in (("compliance C", "compliance"), ("stiffness K", "stiffness")):
        print(f"\n{title}:")
        for name, row in zip(DIRECTION_NAMES, report[key]):
            print(f"  {name:<8}" + "".join(f"{v:>13.4e}" for v in row))
    for title, key, unit in (("translational (pure force)", "translational_principal", "N/m"), ("rotational (pure moment)", "rotational_principal", "N m/rad")):
        print(f"\nprincipal {title}, softest first:")
        for value, direction in zip(report[key]["stiffness"], report[key]["directions"]):
            print(f"  {_fmt_stiffness(value, unit)}  along [{', '.join(f'{v:+.4f}' for v in direction)}]")
    return 0


# --- frf -----------------------------------------------------------------------------------


def run_frf(args: argparse.Namespace) -> int:
    """``spm-vib frf``."""
    from ..display.outputs import OutputFiles

    with OutputFiles() as outputs:
        return _frf(args, outputs)


def _frf(args: argparse.Namespace, outputs: OutputFiles) -> int:
    """``spm-vib frf``; its files go through ``outputs`` (checked first, written atomically)."""
    from ..base.finite import require_finite
    from ..display.outputs import FIGURE_SUFFIXES
    from .common import load_model

    csv_target = outputs.request("--csv", args.csv) if args.csv else None
    png_target = outputs.request("--png", args.png, FIGURE_SUFFIXES) if args.png else None
    if args.points < 2:
        raise InvalidArgumentError(f"--points must be at least 2, got {args.points}")
    mechanism, model = load_model(args)
    structural = model.structural(args.model)
    frequencies = frequency_axis(structural.damped_modes(), args.fmin, args.fmax, args.points)
    response = frequency_response(model, input=args.input, output=args.output, frf_kind=args.frf_kind, model=args.model, frequency_hz=frequencies)
    title = f"{mechanism.name}: {args.frf_kind} {args.output} / {args.input} at the tool point ({args.model} model)"
    require_finite(f"{mechanism.name} frequency response", response.values, f"the spec {mechanism.spec.source} (stiffness, damping) and --fmin/--fmax")
    peak = int(np.argmax(response.magnitude))
    print(title)
    print(
        f"{response.frequency_hz.size} frequencies {response.frequency_hz[0]:.4g} .. {response.frequency_hz[-1]:.4g} Hz (log-spaced, refined at the damped natural frequencies)"
    )
    print(f"damped natural frequencies (Hz): {', '.join(f'{f:.4f}' for f in response.damped_frequencies_hz)}")
    print(f"peak |H| = {response.magnitude[peak]:.6e} {response.unit} at {response.frequency_hz[peak]:.4f} Hz")
    if csv_target is not None:
        with outputs.stage(csv_target).open("w", newline="", encoding="utf-8") as handle:
            writer = csv.writer(handle)
            writer.writerow(["frequency_hz", f"magnitude_{response.unit}", "phase_rad", "real", "imag"])
            for f, h in zip(response.frequency_hz, response.values):
                writer.writerow([repr(float(f)), repr(float(abs(h))), repr(float(np.angle(h))), repr(float(h.real)), repr(float(h.imag))])
    if png_target is not None:
        from ..display.plots import save_bode

        save_bode(outputs.stage(png_target), response, title)
    outputs.commit()
    if csv_target is not None:
        print(f"wrote {csv_target} ({response.frequency_hz.size} frequencies)")
    if png_target is not None:
        print(f"wrote {png_target}")
    return 0


# --- energy (modes --energy) -----------------------------------------------------------------


def energy_report(model: VibrationModel, kind: ModelKind) -> dict:
    """Strain- and kinetic-energy shares per mode, JSON-ready."""
    energy = modal_energy(model, model=kind)
    return {
        "frequencies_hz": energy.frequencies_hz.tolist(),
        "wrenches": list(energy.wrench_names),
        "rigid_wrenches": [n for n, r in zip(energy.wrench_names, energy.rigid) if r],
        "strain_energy_share": energy.strain.tolist(),
        "bodies": list(energy.body_names),
        "kinetic_energy_share": energy.kinetic.tolist(),
    }


def print_energy(report: dict) -> None:
    """The energy tables (rows: springs or bodies; columns: modes; percent)."""
    n = len(report["frequencies_hz"])
    header = "".join(f"{f'mode {k + 1}':>10}" for k in range(n))
    print("\nmodal strain energy share per wrench spring (%, columns = modes; e_n = k_n (R_n phi)^2 / phi^T K phi):")
    print(f"  {'wrench':<18}{header}")
    for name, row in zip(report["wrenches"], report["strain_energy_share"]):
        rigid = "  (rigid in this model)" if name in report["rigid_wrenches"] else ""
        print(f"  {name:<18}" + "".join(f"{100 * v:>10.2f}" for v in row) + rigid)
    print("\nkinetic energy share per body (%, columns = modes):")
    print(f"  {'body':<18}{header}")
    for name, row in zip(report["bodies"], report["kinetic_energy_share"]):
        print(f"  {name:<18}" + "".join(f"{100 * v:>10.2f}" for v in row))


# --- sensitivity -----------------------------------------------------------------------------


def run_sensitivity(args: argparse.Namespace) -> int:
    """``spm-vib sensitivity``."""
    from ..description.builder import ROBOT_NAMES
    from .common import format_pose_coordinates, independent_values, load_model, pose_dict

    mechanism, model = load_model(args)
    bundled = args.robot in ROBOT_NAMES
    if args.parameter and not bundled:
        raise InvalidArgumentError(f"--parameter needs a bundled robot ({', '.join(ROBOT_NAMES)}), got {args.robot!r}")
    result = sensitivity(model, model=args.model, builder=args.robot if bundled and not args.no_builder else None, builder_parameters=args.parameter or None)
    pose = independent_values(mechanism, pose_dict(mechanism, model))
    if args.json:
        print(
            json.dumps(
                {
                    "robot": mechanism.name,
                    "model": args.model,
                    "pose": pose,
                    "frequencies_hz": result.frequencies_hz.tolist(),
                    "vri": dict(zip(DIRECTION_NAMES, result.vri.tolist())),
                    "parameters": [{"name": p.name, "kind": p.kind, "value": p.value, "unit": p.unit, "method": p.method} for p in result.parameters],
                    "d_frequency_hz_per_unit": result.d_frequency_hz.tolist(),
                    "relative_frequency_sensitivity": result.relative_frequency.tolist(),
                    "d_vri_per_unit": [[_json_number(v) for v in row] for row in result.d_vri],
                    "repeated_modes": [list(c) for c in result.repeated],
                    "splits_repeated_modes": list(result.splits),
                    "note": "d_vri null: not defined (the parameter splits a repeated eigenspace and the VRI's mode basis jumps)",
                },
                indent=2,
            )
        )
        return 0
    n = result.frequencies_hz.size
    print(f"{mechanism.name}: {args.model} model, pose {format_pose_coordinates(pose)}")
    print(f"frequencies (Hz): {', '.join(f'{f:.4f}' for f in result.frequencies_hz)}")
    if result.repeated:
        print(f"repeated modes: {', '.join('-'.join(str(i + 1) for i in c) for c in result.repeated)} (one-sided derivatives for an increase)")
    print("\nrelative frequency sensitivity (p/f) df/dp (columns = modes):")
    print(f"  {'parameter':<34}{'value':>12}" + "".join(f"{f'mode {k + 1}':>10}" for k in range(n)) + "  method")
    for p, row in zip(result.parameters, result.relative_frequency):
        print(f"  {p.name:<34}{p.value:>12.4g}" + "".join(f"{_tidy(v):>10.4f}" for v in row) + f"  {p.method}")
    print("\nVRI sensitivity dVRI/dp per parameter unit (central differences; nan: not defined, splits repeated modes):")
    print(f"  {'parameter':<34}" + "".join(f"{d:>12}" for d in DIRECTION_NAMES))
    for p, row in zip(result.parameters, result.d_vri):
        print(f"  {p.name:<34}" + "".join(f"{_tidy(v):>12.4e}" for v in row))
    return 0


def _tidy(value: float) -> float:
    return 0.0 if math.isfinite(value) and abs(value) < 1e-12 else value


# --- map --quantity --------------------------------------------------------------------------


def run_quantity_map(args: argparse.Namespace, mechanism: Mechanism, targets: list[Target], axes: dict[str, np.ndarray], outputs: OutputFiles) -> int:
    """``spm-vib map --quantity min_translational_stiffness|tool_deflection``: the sweep of
    :func:`~spm_vib.sweeps.sweep.sweep_poses` with that quantity (``--workers`` shared, a failed
    pose kept with its reason), printed and written by the sweep's own writers; ``outputs`` (an
    :class:`~spm_vib.display.outputs.OutputFiles` whose ``--out``/``--png`` the caller has
    requested) writes the files atomically."""
    from ..sweeps.sweep import QUANTITIES, sweep_poses
    from .common import format_pose_coordinates

    load = parse_load(args.load)
    result = sweep_poses(
        mechanism, targets, model=args.model, rows=args.rows, metric=args.metric, quantities=(args.quantity,), load=load.tolist(), workers=args.workers
    )
    values, unit = result.quantities[args.quantity], QUANTITIES[args.quantity]
    names = list(mechanism.spec.independent_coordinates or ("x", "y", "z", "roll", "pitch", "yaw"))
    if args.quantity == "min_translational_stiffness":
        label = "smallest principal translational stiffness at the tool"
    else:
        label = f"tool deflection |dp| under L = {_load_text(load)}"
    print(
        f"{mechanism.name}: {label} ({args.model} model) on {' x '.join(str(a.size) for a in axes.values())} poses over {', '.join(axes)}; "
        f"{result.n_poses - result.n_ok} failed"
    )
    for i, reason in result.failures()[:5]:
        print(f"  failed pose {i}: {reason}")
    ok = np.flatnonzero(result.ok)
    if ok.size:
        low, high = ok[np.argmin(values[ok])], ok[np.argmax(values[ok])]
        print(f"  smallest {values[low]:.6e} {unit} at {format_pose_coordinates({n: result.coordinates[n][low] for n in names})}")
        print(f"  largest  {values[high]:.6e} {unit} at {format_pose_coordinates({n: result.coordinates[n][high] for n in names})}")
    written = []
    if args.out:
        result.save(outputs.stage(Path(args.out)))
        written.append(Path(args.out))
    if args.png:
        from ..display.plots import save_quantity_map

        save_quantity_map(outputs.stage(Path(args.png)), axes, values, label, unit, f"{mechanism.name}: {args.model} model")
        written.append(Path(args.png))
    outputs.commit()
    for path in written:
        print(f"wrote {path}")
    return 0


def _load_text(load: np.ndarray) -> str:
    parts = [f"{name}={value:g}" for name, value in zip(DIRECTION_NAMES, load) if value != 0.0]
    return ", ".join(parts) or "0"
