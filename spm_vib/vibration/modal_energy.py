"""Which part limits a mode: modal strain-energy shares of the springs, kinetic-energy shares of the bodies.

For mode ``phi`` (any scaling) of a model split by parameter (:mod:`.parameters`):

    strain share of wrench n   e_n = k_n (R_n phi)^2 / (phi^T K phi)        (sum_n e_n = 1)
    kinetic share of body b    t_b = |S_b w_b|^2 + m_b |v_b|^2 / (phi^T M phi)   (sum_b t_b = 1)

``R_n`` is the wrench's deformation row: ``J_n`` (overall), ``J_n T`` (ideal, actuation wrenches;
a constraint wrench is rigid there and has no share), or the tree velocity of the wrench's
virtual joint or actuated joint (compliant). ``w_b, v_b`` are the body's angular and
mass-centre velocities for the rate ``phi``. They are also the logarithmic derivatives of the
mode's ``w^2``: ``e_n = d ln w^2 / d ln k_n`` and ``t_b = -d ln w^2 / d ln rho_b`` for a density
change of body ``b`` (its mass and inertia scaled together). In a repeated eigenspace the shares
of each mode depend on the basis chosen (:func:`~spm_vib.vibration.modes.canonical_repeated_basis`);
their sum over the eigenspace does not.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..base.options import ModelKind
from .model import VibrationModel
from .parameters import ParametrisedModel, parametrised_model

__all__ = ["ModalEnergy", "modal_energy"]


@dataclass(frozen=True)
class ModalEnergy:
    """Energy shares of one model's modes.

    Attributes:
        model: ``"overall"``, ``"ideal"`` or ``"compliant"``.
        frequencies_hz: natural frequencies (Hz), ascending.
        wrench_names: the springs (one per wrench); rigid: True where the model holds it rigid.
        strain: strain-energy shares (n_wrenches x n_modes), each column sums to 1.
        body_names: the massive bodies.
        kinetic: kinetic-energy shares (n_bodies x n_modes), each column sums to 1.
    """

    model: str
    frequencies_hz: np.ndarray
    wrench_names: tuple[str, ...]
    rigid: np.ndarray
    strain: np.ndarray
    body_names: tuple[str, ...]
    kinetic: np.ndarray


def shares(parts: ParametrisedModel, shapes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(strain, kinetic)`` shares of the mode shapes ``shapes`` (n x n_modes)."""
    M, K, _ = parts.matrices()
    strain = parts.stiffness[:, None] * (parts.strain_rows @ shapes) ** 2
    strain /= np.einsum("ij,ik,kj->j", shapes, K, shapes)
    kinetic = np.sum((parts.kinetic_maps @ shapes) ** 2, axis=1)
    kinetic /= np.einsum("ij,ik,kj->j", shapes, M, shapes)
    return strain, kinetic


def modal_energy(vibration: VibrationModel, *, model: ModelKind = "overall") -> ModalEnergy:
    """Energy shares of every mode of ``vibration.structural(model)`` (module docstring).

    Raises:
        InvalidArgumentError: unknown ``model``.
    """
    parts = parametrised_model(vibration, model=model)
    modes = vibration.structural(model).modes()
    strain, kinetic = shares(parts, modes.shapes)
    return ModalEnergy(model, modes.frequencies_hz, parts.wrench_names, parts.rigid, strain, parts.body_names, kinetic)
