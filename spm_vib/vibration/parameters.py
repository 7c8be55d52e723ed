"""The three models as linear functions of the wrench stiffnesses, dampings and body masses.

Every model's matrices are linear in these parameters (at a fixed configuration):

    K = sum_n k_n K_n,   C = sum_n c_n K_n,   M = M_rest + sum_b m_b M_b,
    gravity_force = sum_b m_b g_b,   clearance_force = sum_n k_n l_n s_n

with, per model (``J_n`` the wrench's deformation row, ``T`` the ideal model's followable basis,
``G`` the compliant model's tree velocity per coordinate, ``e_s`` its spring joint's row):

- overall: ``K_n = J_n^T J_n``; ideal: ``K_n = T^T J_n^T J_n T`` for an actuation wrench, 0 for a
  (rigid) constraint wrench; compliant: ``K_n = G^T e_s^T e_s G`` (the wrench's spring).
- ``M_b = V_b^T V_b``, ``V_b`` the body's mass-centre velocity per coordinate (m/s per unit
  rate): a mass change with the mass centre and the rotational inertia about it held.
- ``g_b = V_b^T g``; ``s_n = J_n^T`` (overall), ``T^T J_n^T`` (ideal, actuation), ``G^T e_s^T``.

:class:`ParametrisedModel` holds these terms: the energy shares (:mod:`.modal_energy`) and the
sensitivities (:mod:`.sensitivity`) are built on them. Its ``strain_rows`` ``R_n`` (``K_n =
R_n^T R_n``) give a mode's spring deformation ``R_n phi``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..base.options import ModelKind
from ..mechanism.kinematics import Body
from .model import VibrationModel

__all__ = ["ParametrisedModel", "parametrised_model"]


@dataclass(frozen=True)
class ParametrisedModel:
    """One model's matrices split by parameter (module docstring).

    Attributes:
        kind: ``"overall"``, ``"ideal"`` or ``"compliant"``.
        wrench_names, stiffness, damping, clearance, rigid: per wrench; ``rigid`` True for a
            wrench the model holds rigid (the ideal model's constraints), whose ``strain_rows`` are 0.
        strain_rows: ``R_n`` (n_wrenches x n): deformation of wrench ``n`` per coordinate.
        body_names, masses: per massive body (kg).
        com_maps: ``V_b`` (n_bodies x 3 x n): mass-centre velocity per coordinate rate.
        kinetic_maps: (n_bodies x 6 x n) the body's ``[S w; sqrt(m) v_c]`` per coordinate rate
            (``S^T S`` its inertia about the mass centre), so ``|kinetic_maps[b] phi|^2`` is twice
            its kinetic energy at the rate ``phi``.
        M_rest: ``M - sum_b m_b M_b``.
        gravity: m/s^2 (world).
        basis: 6 x n platform motion per coordinate.
    """

    kind: str
    wrench_names: tuple[str, ...]
    stiffness: np.ndarray
    damping: np.ndarray
    clearance: np.ndarray
    rigid: np.ndarray
    strain_rows: np.ndarray
    body_names: tuple[str, ...]
    masses: np.ndarray
    com_maps: np.ndarray
    kinetic_maps: np.ndarray
    M_rest: np.ndarray
    gravity: np.ndarray
    basis: np.ndarray

    def matrices(
        self, stiffness: np.ndarray | None = None, damping: np.ndarray | None = None, masses: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(M, K, C)`` with the given parameters (default the model's)."""
        k = self.stiffness if stiffness is None else np.asarray(stiffness, dtype=float)
        c = self.damping if damping is None else np.asarray(damping, dtype=float)
        m = self.masses if masses is None else np.asarray(masses, dtype=float)
        R = self.strain_rows
        M = self.M_rest + np.einsum("b,bij,bik->jk", m, self.com_maps, self.com_maps)
        return M, (R.T * k) @ R, (R.T * c) @ R

    def static_forces(self, stiffness: np.ndarray | None = None, masses: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """``(gravity_force, clearance_force)`` with the given parameters (default the model's)."""
        k = self.stiffness if stiffness is None else np.asarray(stiffness, dtype=float)
        m = self.masses if masses is None else np.asarray(masses, dtype=float)
        gravity = np.einsum("b,bij,i->j", m, self.com_maps, self.gravity)
        return gravity, self.strain_rows.T @ (k * self.clearance)


def _root(inertia: np.ndarray) -> np.ndarray:
    """``S`` with ``S^T S = inertia`` (symmetric positive semi-definite, kg m^2)."""
    values, vectors = np.linalg.eigh(0.5 * (inertia + inertia.T))
    return np.sqrt(np.clip(values, 0.0, None))[:, None] * vectors.T


def parametrised_model(vibration: VibrationModel, *, model: ModelKind = "overall") -> ParametrisedModel:
    """The ``model`` (``"overall"``, ``"ideal"`` or ``"compliant"``) of ``vibration`` (a
    :class:`~spm_vib.vibration.model.VibrationModel`) split by parameter.

    Raises:
        InvalidArgumentError: unknown ``model``.
    """
    structural = vibration.structural(model)
    rigid = np.zeros(len(vibration.wrench_names), dtype=bool)
    bodies: Sequence[Body] = vibration.kinematics.bodies
    if model == "compliant":  # each body's twist per compliant coordinate
        parts = vibration.compliant_parts
        bodies = [dataclasses.replace(b, twist_map=twist_map) for b, twist_map in zip(bodies, parts.body_twist_maps[0])]
        T, rows = np.eye(structural.n), parts.strain_rows[0]
    else:
        T = np.eye(6) if model == "overall" else structural.basis
        rows = vibration.J @ T
        if model == "ideal":
            rigid = ~vibration.is_actuation
            rows = np.where(rigid[:, None], 0.0, rows)
    bodies = [b for b in bodies if b.mass > 0.0]
    names = tuple(b.name for b in bodies)
    masses = np.array([b.mass for b in bodies])
    R0 = vibration.mechanism.robot_axes
    com_maps = np.array([R0.T @ b.com_velocity_map @ T for b in bodies])
    kinetic = []
    for b in bodies:
        root = _root(b.inertia)
        kinetic.append(np.vstack([root @ b.angular_map @ T, np.sqrt(b.mass) * b.com_velocity_map @ T]))
    M_rest = structural.M - np.einsum("b,bij,bik->jk", masses, com_maps, com_maps)
    return ParametrisedModel(
        kind=model,
        wrench_names=vibration.wrench_names,
        stiffness=vibration.stiffness.copy(),
        damping=vibration.damping.copy(),
        clearance=vibration.clearance.copy(),
        rigid=rigid,
        strain_rows=rows,
        body_names=names,
        masses=masses,
        com_maps=com_maps,
        kinetic_maps=np.array(kinetic),
        M_rest=M_rest,
        gravity=vibration.mechanism.robot_axes.T @ vibration.gravity,
        basis=structural.basis,
    )
