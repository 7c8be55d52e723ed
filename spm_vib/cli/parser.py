"""The ``spm-vib`` argument parser: one function per command, each adding that command's arguments.

It imports no numerics (numpy, Pinocchio, numba, scipy, matplotlib): the choices it offers come
from :mod:`spm_vib.base.options`, and each command names the function that runs it
(``module:function`` of this package, :class:`CommandFunction`), imported only when it runs.
So ``--help`` and a usage error are answered before any of them is imported.
"""

from __future__ import annotations

import argparse
from typing import NamedTuple

from ..base.errors import SpmVibError
from ..base.options import DIRECTION_NAMES, option
from ..description.catalog import bundled_robot_names

__all__ = ["MAP_QUANTITIES", "PROG", "CommandFunction", "UsageError", "build_parser"]

PROG = "spm-vib"
#: What ``spm-vib map --quantity`` can map; the first two are the original map (both printed).
MAP_QUANTITIES: tuple[str, ...] = ("first_frequency", "vri", "min_translational_stiffness", "tool_deflection")
DEFAULT_LOAD = "along_z=-100"
_POSE_HELP = (
    "the pose, name=value pairs separated by commas: x y z roll pitch yaw (m, rad) for a 6-DOF robot, "
    "else the robot's independent coordinates (e.g. tool_x,tool_y,tool_z); missing ones take their home values "
    "(default: home), e.g. x=0.01,y=0,z=0.8,roll=0,pitch=0,yaw=0"
)


class CommandFunction(NamedTuple):
    """The function that runs a command: ``function`` of the module ``spm_vib.cli.<module>``."""

    module: str
    function: str


class UsageError(SpmVibError):
    """A command line that argparse rejects."""


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line (``spm-vib: error: ...``), exit status 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        if message.endswith("expected one argument"):  # e.g. "--free -1e-4,0,...": the value looks like an option
            message += "; for a value starting with '-', write the option as --name=VALUE (e.g. --free=-1e-4,0,0,0,0,0)"
        raise UsageError(f"{message} (see '{self.prog} --help')")


class _Version(argparse.Action):
    """``--version``: the installed package's version, looked up only when asked for
    (:mod:`importlib.metadata` alone takes longer to import than the rest of the parser)."""

    def __init__(self, option_strings: list[str], dest: str = argparse.SUPPRESS, default: str = argparse.SUPPRESS, help: str | None = None) -> None:
        super().__init__(option_strings, dest, nargs=0, default=default, help=help or "show program's version number and exit")

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace, values: object, option_string: str | None = None) -> None:
        from importlib.metadata import PackageNotFoundError, version

        try:
            text = f"{parser.prog} {version('spm_vib')}"
        except PackageNotFoundError:  # pragma: no cover - run from a checkout that is not installed
            text = f"{parser.prog}: version unknown (spm_vib is not installed)"
        print(text)  # on stdout, as argparse's own version action prints it
        parser.exit()


def build_parser() -> argparse.ArgumentParser:
    """The ``spm-vib`` argument parser."""
    parser = _Parser(
        prog=PROG,
        description="Vibration analysis of spatial parallel robots (Fan et al. 2023) on Pinocchio.",
        epilog=f"bundled robots: {', '.join(bundled_robot_names())}. Run '{PROG} COMMAND --help' for a command's options.",
    )
    parser.add_argument("--version", action=_Version)
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for add in (_add_modes, _add_response, _add_map, _add_show, _add_check, _add_wrenches, _add_import, _add_stiffness, _add_frf, _add_sensitivity):
        add(commands)
    return parser


# --- arguments several commands share ------------------------------------------------------


def _robot(sub: argparse.ArgumentParser, pose: bool = True) -> None:
    """``ROBOT`` and, unless ``pose`` is false, ``--pose``."""
    sub.add_argument("robot", metavar="ROBOT", help=f"a bundled robot ({', '.join(bundled_robot_names())}) or the path of a spec file")
    o = option("parameters")
    assert o.flag is not None
    sub.add_argument(o.flag, dest=o.keyword, action="append", default=o.default, metavar="PATH=VALUE", help=o.help())
    if pose:
        sub.add_argument("--pose", default=None, metavar="NAME=VALUE,...", help=_POSE_HELP)


def _options(sub: argparse.ArgumentParser, *keywords: str) -> None:
    """The flags of the options ``keywords`` (:data:`~spm_vib.base.options.OPTIONS`): the flag,
    default, choices and meaning the table gives, stored under the API keyword."""
    for keyword in keywords:
        o = option(keyword)
        assert o.flag is not None, f"{keyword} is an option of the API alone"
        if o.choices is not None:
            sub.add_argument(o.flag, dest=o.keyword, choices=o.choices, default=o.default, help=o.help())
        else:
            sub.add_argument(o.flag, dest=o.keyword, type=type(o.default), default=o.default, metavar="N", help=o.help())


def _model(sub: argparse.ArgumentParser, rows_and_normalisation: bool = True) -> None:
    """``--model``, ``--metric`` and, unless ``rows_and_normalisation`` is false, ``--rows`` and ``--normalisation``."""
    _options(sub, "model", "metric")
    if rows_and_normalisation:
        _options(sub, "rows", "normalisation")


# --- the commands --------------------------------------------------------------------------


def _add_modes(commands: argparse._SubParsersAction) -> None:
    sub = commands.add_parser(
        "modes", help="natural frequencies, damping, mode shapes and local VRI at a pose", description="Print the modes of the vibration model at a pose."
    )
    _robot(sub)
    _model(sub)
    sub.add_argument("--json", action="store_true", help="print one JSON object (frequencies, damping, shapes, VRI, M, K, C)")
    sub.add_argument(
        "--energy", action="store_true", help="also the modal strain-energy share of every wrench spring and the kinetic-energy share of every body"
    )
    sub.set_defaults(run=CommandFunction("commands", "run_modes"))


def _add_response(commands: argparse._SubParsersAction) -> None:
    sub = commands.add_parser(
        "response",
        help="free or forced response of the platform",
        description="Free vibration from an initial displacement, or steady response to a harmonic generalised force, "
        "of the overall model (gravity and clearance offsets included), by modal superposition.",
    )
    _robot(sub)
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
    sub.set_defaults(run=CommandFunction("commands", "run_response"), rows="paper")


def _add_map(commands: argparse._SubParsersAction) -> None:
    sub = commands.add_parser(
        "map",
        help="first frequency and VRI over a grid of the workspace",
        description="Sweep the vibration model over an N x N grid of the workspace (two coordinates varied, the others at home); "
        "print the global VRI and where it occurs.",
    )
    _robot(sub, pose=False)
    sub.add_argument(
        "--grid", type=int, default=5, metavar="N", help="points per grid axis (default 5); a grid whose estimated run time exceeds 5 min is refused"
    )
    sub.add_argument("--allow-long", action="store_true", help="run a grid even if its estimated run time exceeds 5 min (progress is shown on stderr)")
    _model(sub)
    sub.add_argument("--out", metavar="FILE", help="save the sweep to FILE.npz or FILE.csv")
    sub.add_argument("--png", metavar="FILE", help="heat maps of the first frequency and the VRI (PNG or .svg)")
    _options(sub, "workers")
    sub.add_argument(
        "--quantity",
        choices=MAP_QUANTITIES,
        default="first_frequency",
        help="what to map: first_frequency or vri (the default map: both, as before), min_translational_stiffness (N/m) or tool_deflection (m, under --load)",
    )
    sub.add_argument(
        "--load",
        default=DEFAULT_LOAD,
        metavar="NAME=VALUE,...",
        help=f"tool load of tool_deflection: along_* forces (N), about_* moments (N m), robot axes (default {DEFAULT_LOAD})",
    )
    sub.set_defaults(run=CommandFunction("commands", "run_map"))


def _add_show(commands: argparse._SubParsersAction) -> None:
    sub = commands.add_parser(
        "show",
        help="animate a mode shape in meshcat (live, or a static HTML file)",
        description="Animate mode K: the platform moving along the mode shape, every chain following. Links are drawn from the "
        "URDF's visual geometry (boxes, cylinders, spheres, meshes) where they have some, with simple shapes elsewhere. Without "
        "--html, start a meshcat server, print its URL and animate until Ctrl-C; with --html, write a self-contained HTML file.",
    )
    _robot(sub)
    sub.add_argument("--mode", type=int, default=1, metavar="K", help="mode index, 1 = lowest frequency (default 1)")
    sub.add_argument("--amplitude", type=float, metavar="A", help="largest displacement of a platform point (m); default 10%% of the platform radius")
    _model(sub, rows_and_normalisation=False)
    sub.add_argument("--html", metavar="FILE", help="write a static HTML page with the animation (and its caption; meshes embedded) instead of serving it")
    sub.add_argument(
        "--simple-shapes",
        action="store_true",
        help="ignore the URDF's visual geometry: draw every link with spm_vib's simple shapes (cylinders, spheres, a disc platform)",
    )
    sub.set_defaults(run=CommandFunction("commands", "run_show"), rows="paper")


def _add_check(commands: argparse._SubParsersAction) -> None:
    sub = commands.add_parser(
        "check",
        help="run the cross-checks for a robot",
        description="Cross-checks at the home pose (closure, chain Jacobians, M, K, modes, Pinocchio references); exit status 1 if one fails.",
    )
    _robot(sub, pose=False)
    sub.set_defaults(run=CommandFunction("commands", "run_check"))


def _add_wrenches(commands: argparse._SubParsersAction) -> None:
    sub = commands.add_parser(
        "wrenches",
        help="derive each chain's constraint-wrench system and actuation wrenches",
        description="Per chain at the home pose: its twist system's rank, a basis of its constraint wrenches (forces with their "
        "lines, couples with their axes, in the robot's frame names where a direction form fits, checked at a nearby pose) and the "
        "actuation wrench of each actuated joint; then a ready wrenches: block with placeholder stiffness and damping.",
    )
    _robot(sub, pose=False)
    sub.add_argument("--yaml", metavar="FILE", help="write the wrenches: block to FILE instead of printing it")
    sub.set_defaults(run=CommandFunction("commands", "run_wrenches"))


def _add_import(commands: argparse._SubParsersAction) -> None:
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
    sub.set_defaults(run=CommandFunction("commands", "run_import"))


def _add_stiffness(commands: argparse._SubParsersAction) -> None:
    sub = commands.add_parser(
        "stiffness",
        help="6x6 stiffness and compliance at the tool point, principal stiffnesses",
        description="Static stiffness and compliance at the tool point (robot axes, order about_x .. along_z; "
        "deflection [rotation; translation], load [moment; force]) and the principal stiffnesses under a pure force or moment.",
    )
    _robot(sub)
    _model(sub, rows_and_normalisation=False)
    sub.add_argument("--json", action="store_true", help="print one JSON object (null stiffness = infinite)")
    sub.set_defaults(run=CommandFunction("design", "run_stiffness"), rows="paper")


def _add_frf(commands: argparse._SubParsersAction) -> None:
    sub = commands.add_parser(
        "frf",
        help="frequency response at the tool point (Bode plot, CSV)",
        description="Receptance or accelerance from a force (along_*) or moment (about_*) at the tool point to the tool point's "
        "translation (along_*) or rotation (about_*), over log-spaced frequencies refined at the damped natural frequencies.",
    )
    _robot(sub)
    sub.add_argument("--input", choices=DIRECTION_NAMES, default="along_x", help="load: force along_* (N) or moment about_* (N m) (default along_x)")
    sub.add_argument(
        "--output", choices=DIRECTION_NAMES, default="along_x", help="response: translation along_* (m) or rotation about_* (rad) (default along_x)"
    )
    _options(sub, "frf_kind")
    _model(sub, rows_and_normalisation=False)
    sub.add_argument("--fmin", type=float, metavar="HZ", help="lowest frequency (default a tenth of the first natural frequency)")
    sub.add_argument("--fmax", type=float, metavar="HZ", help="highest frequency (default twice the highest natural frequency)")
    sub.add_argument("--points", type=int, default=400, metavar="N", help="log-spaced points before refinement (default 400)")
    sub.add_argument("--csv", metavar="FILE", help="write frequency, magnitude, phase, real and imaginary parts")
    sub.add_argument("--png", metavar="FILE", help="Bode plot (PNG or .svg)")
    sub.set_defaults(run=CommandFunction("design", "run_frf"), rows="paper")


def _add_sensitivity(commands: argparse._SubParsersAction) -> None:
    sub = commands.add_parser(
        "sensitivity",
        help="derivatives of the frequencies and the VRI w.r.t. stiffness, damping, mass, design",
        description="Analytic frequency derivatives w.r.t. every wrench stiffness and damping and every body mass; VRI derivatives by "
        "central differences; builder parameters of a bundled robot by central differences through the builder.",
    )
    _robot(sub)
    _model(sub, rows_and_normalisation=False)
    sub.add_argument(
        "--parameter",
        action="append",
        metavar="NAME",
        help="builder parameter (top-level or group.leaf, e.g. platform.mass); repeatable; default every top-level number",
    )
    sub.add_argument("--no-builder", action="store_true", help="skip the builder parameters")
    sub.add_argument("--json", action="store_true", help="print one JSON object")
    sub.set_defaults(run=CommandFunction("design", "run_sensitivity"), rows="paper")
