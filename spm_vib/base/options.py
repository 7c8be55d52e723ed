"""The options of spm_vib, stated once: ``Literal`` types for signatures and type checkers, the
tuples of valid values that :func:`spm_vib.base.errors.check_choice` validates against (and that
error messages list), and :data:`OPTIONS`, the one table of every option's API keyword, CLI
flag, default and meaning (the command line's help and the docs' table of options come from it).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, get_args

__all__ = [
    "DIRECTION_NAMES",
    "FRF_KINDS",
    "METRICS",
    "MODEL_KINDS",
    "NORMALISATIONS",
    "OFFSET_MODES",
    "OPTIONS",
    "ROW_KINDS",
    "FrfKind",
    "Metric",
    "ModelKind",
    "Normalisation",
    "Offset",
    "Option",
    "Rows",
    "option",
    "options_markdown",
]

#: The models of a pose: the overall (6-coordinate) model of the paper, the ideal one with
#: fewer DOFs (rigid constraints), the compliant (virtual-joint) model.
ModelKind = Literal["overall", "ideal", "compliant"]
#: Deformation rows of ``J``: the paper's, or the reciprocal products ``W o V_p``.
Rows = Literal["paper", "reciprocal"]
#: Metric of the chain pseudo-inverse (docs/method.md section 9).
Metric = Literal["mechanism", "world_origin"]
#: Mode-shape normalisation: unit 2-norm columns, or ``Phi^T M Phi = I``.
Normalisation = Literal["unit", "mass"]
#: What a frequency response gives per unit load: displacement (receptance) or acceleration.
FrfKind = Literal["receptance", "accelerance"]
#: How Eq. 51 combines the static offset with the free-vibration amplitude.
Offset = Literal["subtract", "add"]

MODEL_KINDS: tuple[ModelKind, ...] = get_args(ModelKind)
ROW_KINDS: tuple[Rows, ...] = get_args(Rows)
METRICS: tuple[Metric, ...] = get_args(Metric)
NORMALISATIONS: tuple[Normalisation, ...] = get_args(Normalisation)
OFFSET_MODES: tuple[Offset, ...] = get_args(Offset)
FRF_KINDS: tuple[FrfKind, ...] = get_args(FrfKind)

#: Names of the six platform coordinates, in the order of ``q`` (paper Eq. 4); also the
#: components of a tool load and the inputs and outputs of a frequency response. Here, not in
#: :mod:`spm_vib.base.conventions` (which re-exports it), so that the command line's parser
#: offers them without importing numpy and Pinocchio.
DIRECTION_NAMES: tuple[str, ...] = ("about_x", "about_y", "about_z", "along_x", "along_y", "along_z")


@dataclass(frozen=True)
class Option:
    """One option of spm_vib: the same keyword in every API entry point that takes it and the
    same flag in every command that offers it, with one default and one meaning.

    Attributes:
        keyword: the API keyword (keyword-only wherever it is taken).
        flag: the command-line flag, or ``None`` for an option of the API alone.
        default: the default on both sides.
        meaning: what it does, with its units; the command line's help is this sentence.
        choices: the valid values of a choice, or ``None``.
        api: the entry points that take it (dotted paths below ``spm_vib``).
        commands: the ``spm-vib`` commands that offer it.
    """

    keyword: str
    flag: str | None
    default: object
    meaning: str
    choices: tuple[str, ...] | None = None
    api: tuple[str, ...] = ()
    commands: tuple[str, ...] = ()

    def help(self) -> str:
        """The command line's help text: the meaning and the default (if it has one)."""
        return self.meaning if self.default is None else f"{self.meaning} (default {self.default})"


_SWEEPS = ("sweeps.sweep.sweep_poses",)  # sweep_design passes its **sweep_kwargs on to sweep_poses
_DESIGNER = (
    "vibration.tool_stiffness.tool_stiffness",
    "vibration.frf.frequency_response",
    "vibration.modal_energy.modal_energy",
    "vibration.sensitivity.sensitivity",
)
_VRI = ("vibration.model.StructuralModel.vri", *_SWEEPS)

#: Every option of the API and the command line: the one source of their names, defaults and
#: meanings (the docs' table of options is generated from it, and tests/test_options.py holds
#: every entry point and command to it).
OPTIONS: tuple[Option, ...] = (
    Option(
        "parameters",
        "--set",
        None,
        "numbers of the description to set before it is read, by parameter path: wrenches.NAME.stiffness, .damping or .clearance "
        "(spec units), wrenches.*.FIELD for every wrench; --set PATH=VALUE, repeatable (the API takes a mapping)",
        api=("mechanism.loading.load_robot",),
        commands=("modes", "response", "map", "show", "check", "wrenches", "stiffness", "frf", "sensitivity"),
    ),
    Option(
        "model",
        "--model",
        "overall",
        "the vibration model: overall (the paper's, six platform coordinates), ideal (rigid constraints, one coordinate per DOF) "
        "or compliant (each wrench a spring on a virtual joint in its chain: no pseudo-inverse, no metric)",
        MODEL_KINDS,
        api=(*_SWEEPS, *_DESIGNER),
        commands=("modes", "map", "show", "stiffness", "frf", "sensitivity"),
    ),
    Option(
        "rows",
        "--rows",
        "paper",
        "rows of the deformation Jacobian J: the paper's (Eq. 28-31) or the reciprocal products of the wrenches and the platform twist",
        ROW_KINDS,
        api=("vibration.model.vibration_model", *_SWEEPS),
        commands=("modes", "map"),
    ),
    Option(
        "metric",
        "--metric",
        "mechanism",
        "metric of the chain pseudo-inverse: twists about the platform mass centre over the characteristic length (frame invariant), "
        "or world_origin (the paper's literal form, which depends on where the robot sits)",
        METRICS,
        api=("vibration.model.vibration_model", *_SWEEPS),
        commands=("modes", "map", "show", "stiffness", "frf", "sensitivity"),
    ),
    Option(
        "normalisation",
        "--normalisation",
        "unit",
        "mode-shape normalisation, which the VRI depends on: unit 2-norm columns or mass (Phi^T M Phi = I)",
        NORMALISATIONS,
        api=_VRI,
        commands=("modes", "map"),
    ),
    Option(
        "gravity",
        None,
        True,
        "whether gravity acts, 9.81 m/s^2 along the world's -z (its static offset enters the VRI and the responses); "
        "vibration_model also takes a world vector (m/s^2)",
        api=("vibration.model.vibration_model", *_VRI),
    ),
    Option("clearance", None, True, "whether the joint clearances' static offset enters the VRI and the responses", api=_VRI),
    Option(
        "offset",
        None,
        "subtract",
        "how Eq. 51 combines the static offset with the free vibration: subtract (as printed) or add (the bound safe for any phase)",
        OFFSET_MODES,
        api=_VRI,
    ),
    Option("c1", None, 1.0, "size of the VRI's initial displacement (m or rad)", api=_VRI),
    Option("c2", None, 1.0, "size of the VRI's initial velocity (m/s or rad/s)", api=_VRI),
    Option("workers", "--workers", 1, "processes sharing the poses (the result is the same for any number)", api=_SWEEPS, commands=("map",)),
    Option(
        "frf_kind",
        "--frf-kind",
        "receptance",
        "what the FRF gives per unit load: displacement (receptance) or acceleration (accelerance)",
        FRF_KINDS,
        api=("vibration.frf.frequency_response",),
        commands=("frf",),
    ),
)


def option(keyword: str) -> Option:
    """The :class:`Option` of ``keyword``."""
    for candidate in OPTIONS:
        if candidate.keyword == keyword:
            return candidate
    raise KeyError(keyword)


def options_markdown() -> str:
    """The table of :data:`OPTIONS` as Markdown (the docs' page of options)."""
    rows = ["| API keyword | CLI flag | default | meaning | taken by |", "| --- | --- | --- | --- | --- |"]
    for o in OPTIONS:
        flag = f"`{o.flag}`" if o.flag else "(API only)"
        choices = f" One of {', '.join(f'`{c}`' for c in o.choices)}." if o.choices else ""
        where = ", ".join(
            [*(f"`{a.rsplit('.', 1)[-1] if '.vri' not in a else 'StructuralModel.vri'}`" for a in o.api), *(f"`spm-vib {c}`" for c in o.commands)]
        )
        rows.append(f"| `{o.keyword}=` | {flag} | `{o.default!r}` | {o.meaning}.{choices} | {where} |")
    return "\n".join(rows)
