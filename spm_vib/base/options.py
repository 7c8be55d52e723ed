"""The option strings of spm_vib, stated once: ``Literal`` types for signatures and type
checkers, and the tuples of valid values that :func:`spm_vib.base.errors.check_choice` validates
against (and that error messages list).
"""

from __future__ import annotations

from typing import Literal, get_args

__all__ = [
    "DIRECTION_NAMES",
    "FRF_KINDS",
    "METRICS",
    "MODEL_KINDS",
    "NORMALISATIONS",
    "OFFSET_MODES",
    "ROW_KINDS",
    "FrfKind",
    "Metric",
    "ModelKind",
    "Normalisation",
    "Offset",
    "Rows",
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

MODEL_KINDS: tuple[str, ...] = get_args(ModelKind)
ROW_KINDS: tuple[str, ...] = get_args(Rows)
METRICS: tuple[str, ...] = get_args(Metric)
NORMALISATIONS: tuple[str, ...] = get_args(Normalisation)
OFFSET_MODES: tuple[str, ...] = get_args(Offset)
FRF_KINDS: tuple[str, ...] = get_args(FrfKind)

#: Names of the six platform coordinates, in the order of ``q`` (paper Eq. 4); also the
#: components of a tool load and the inputs and outputs of a frequency response. Here, not in
#: :mod:`spm_vib.base.conventions` (which re-exports it), so that the command line's parser
#: offers them without importing numpy and Pinocchio.
DIRECTION_NAMES: tuple[str, ...] = ("about_x", "about_y", "about_z", "along_x", "along_y", "along_z")
