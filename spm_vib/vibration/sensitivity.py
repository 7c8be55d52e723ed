"""Sensitivities of the natural frequencies and the VRI to stiffness, damping, mass and design.

Parameters, each with its unit:

- ``stiffness:<wrench>`` (N/m or N m/rad), ``damping:<wrench>`` (N s/m or N m s/rad);
- ``mass:<body>`` (kg): the body's mass with its mass centre and its rotational inertia about
  the mass centre held (a density change of the body is the kinetic-energy share of
  :mod:`.modal_energy` instead);
- ``builder:<parameter>``: a parameter of a bundled robot in ``benchmark_parameters.yaml`` (its
  units), a top-level number or ``group.leaf`` (e.g. ``platform.mass``).

Natural frequencies (analytic, exact for the linear model at a fixed configuration; the
matrices are linear in k, c, m, :mod:`.parameters`): for a mass-normalised mode ``phi``,

    d(w^2)/dp = phi^T (dK/dp - w^2 dM/dp) phi,   dw/dp = d(w^2)/dp / (2 w)

so ``d(w^2)/dk_n = (R_n phi)^2``, ``d(w^2)/dm_b = -w^2 |V_b phi|^2`` and ``dw/dc_n = 0`` (the
undamped frequency does not depend on damping). In a repeated eigenspace (frequencies closer
than :data:`~spm_vib.vibration.modes.REPEATED_TOLERANCE` on ``w^2``) with mass-normalised basis
``Phi_c`` the derivatives are the eigenvalues of ``Phi_c^T (dK - w^2 dM) Phi_c``, ascending,
given to the eigenspace's modes in order: the one-sided derivatives for an *increase* of the
parameter (a decrease swaps them).

Builder parameters: central finite differences of the rebuilt robot at the same pose (step
:data:`BUILDER_STEP` relative), the frequencies sorted; in a repeated eigenspace that the
parameter splits, this gives the mean of the one-sided derivatives.

VRI: central finite differences (step :data:`STEP` relative for k, c, m through the linear
matrices, :data:`BUILDER_STEP` through the builder) of the local free-vibration VRI with the
defaults of :meth:`~spm_vib.vibration.model.StructuralModel.vri`. Where a parameter splits a
repeated eigenspace, the VRI's mode basis jumps (it is defined only up to that basis) and its
derivative is not defined: NaN, and the parameter is listed in ``splits``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..base.errors import InvalidArgumentError
from ..base.options import ModelKind
from ..mechanism.assembly import Target
from .model import VibrationModel
from .modes import REPEATED_TOLERANCE, undamped_modes
from .parameters import ParametrisedModel, parametrised_model
from .vri import free_vri

__all__ = ["BUILDER_STEP", "STEP", "Parameter", "Sensitivity", "builder_parameter_names", "sensitivity"]

#: Relative step of the VRI's central differences in k, c, m.
STEP = 1e-6
#: Relative step of the central differences through the builder.
BUILDER_STEP = 1e-4


@dataclass(frozen=True)
class Parameter:
    """One parameter: ``name`` (``kind:what``), its ``value`` and ``unit``, how its frequency
    derivatives were obtained (``"analytic"`` or ``"central difference"``)."""

    name: str
    kind: str
    value: float
    unit: str
    method: str


@dataclass(frozen=True)
class Sensitivity:
    """Derivatives of one model's frequencies and VRI at one pose.

    Attributes:
        model: ``"overall"``, ``"ideal"`` or ``"compliant"``.
        frequencies_hz: natural frequencies (Hz), ascending; vri: local VRI per direction.
        parameters: the parameters, rows of the arrays.
        d_frequency_hz: Hz per parameter unit (n_parameters x n_modes).
        d_vri: VRI per parameter unit (n_parameters x 6); NaN where not defined.
        repeated: the repeated eigenspaces, as tuples of 0-based mode indices.
        splits: parameters that split a repeated eigenspace (their VRI derivative is NaN).
    """

    model: str
    frequencies_hz: np.ndarray
    vri: np.ndarray
    parameters: tuple[Parameter, ...]
    d_frequency_hz: np.ndarray
    d_vri: np.ndarray
    repeated: tuple[tuple[int, ...], ...]
    splits: tuple[str, ...]

    @property
    def relative_frequency(self) -> np.ndarray:
        """``(p / f) df/dp`` (dimensionless): relative frequency change per relative parameter change."""
        values = np.array([p.value for p in self.parameters])
        return values[:, None] * self.d_frequency_hz / self.frequencies_hz[None, :]

    def row(self, name: str) -> int:
        """Index of the parameter ``name``.

        Raises:
            InvalidArgumentError: no such parameter.
        """
        for i, p in enumerate(self.parameters):
            if p.name == name:
                return i
        raise InvalidArgumentError(f"no parameter {name!r}; parameters: {', '.join(p.name for p in self.parameters)}")


def _clusters(eigenvalues: np.ndarray) -> list[list[int]]:
    clusters, start = [], 0
    while start < eigenvalues.size:
        end = start + 1
        while end < eigenvalues.size and eigenvalues[end] - eigenvalues[start] <= REPEATED_TOLERANCE * abs(eigenvalues[end]):
            end += 1
        clusters.append(list(range(start, end)))
        start = end
    return clusters


def _eigenvalue_derivatives(phi: np.ndarray, w2: np.ndarray, dK: np.ndarray, dM: np.ndarray, clusters: list[list[int]]) -> tuple[np.ndarray, bool]:
    """``d(w^2)`` per mode for the matrix derivatives ``dK, dM``; and whether a repeated eigenspace splits."""
    result = np.zeros(w2.size)
    splits = False
    for cluster in clusters:
        Phi = phi[:, cluster]
        D = Phi.T @ (dK - w2[cluster[0]] * dM) @ Phi
        mu = np.linalg.eigvalsh(0.5 * (D + D.T))
        result[cluster] = mu
        if len(cluster) > 1 and mu[-1] - mu[0] > 1e-6 * max(np.max(np.abs(mu)), 1e-300) and mu[-1] - mu[0] > 1e-12 * w2[cluster[0]]:
            splits = True
    return result, splits


def _vri(parts: ParametrisedModel, stiffness: np.ndarray | None = None, damping: np.ndarray | None = None, masses: np.ndarray | None = None) -> np.ndarray:
    M, K, C = parts.matrices(stiffness, damping, masses)
    gravity, clearance = parts.static_forces(stiffness, masses)
    return free_vri(undamped_modes(M, K, C, "unit", parts.basis), parts.basis, static_force=gravity + clearance)


def _perturbed(values: np.ndarray, index: int, delta: float) -> np.ndarray:
    values = values.copy()
    values[index] += delta
    return values


def builder_parameter_names(name: str) -> tuple[str, ...]:
    """The default builder parameters of bundled robot ``name``: its top-level numbers."""
    from ..description.builder import load_parameters

    params = load_parameters()[name]
    return tuple(k for k, v in params.items() if isinstance(v, (int, float)) and not isinstance(v, bool))


def _override(name: str, parameter: str, delta: float) -> tuple[dict, float]:
    from ..description.builder import load_parameters

    params = load_parameters()[name]
    head, _, leaf = parameter.partition(".")
    if head not in params or (leaf and not (isinstance(params[head], dict) and leaf in params[head])):
        raise InvalidArgumentError(f"unknown builder parameter {parameter!r} of {name!r}; top-level: {', '.join(params)}")
    value = params[head][leaf] if leaf else params[head]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InvalidArgumentError(f"builder parameter {parameter!r} of {name!r} is not a number ({value!r})")
    if leaf:
        return {head: {**params[head], leaf: float(value) + delta}}, float(value)
    return {head: float(value) + delta}, float(value)


def _rebuilt_model(model: VibrationModel, robot: str, overrides: dict[str, Any]) -> VibrationModel:
    from ..base.pose import pose_coordinates
    from ..description.builder import build_robot
    from ..mechanism.loading import load_description
    from .model import vibration_model

    built = build_robot(robot, **overrides)
    mech = load_description(built.urdf_xml, built.spec, source=f"{robot} ({overrides})")
    spec = model.mechanism.spec
    pose = model.configuration.pose
    target: Target
    if spec.independent_coordinates is None:
        target = pose
    else:
        coordinates = pose_coordinates(pose, spec.tool_point)
        target = {k: coordinates[k] for k in spec.independent_coordinates}
    return vibration_model(mech, target, rows=model.rows, gravity=model.gravity, metric=model.metric)


def sensitivity(
    vibration: VibrationModel, *, model: ModelKind = "overall", builder: str | None = None, builder_parameters: Sequence[str] | None = None
) -> Sensitivity:
    """Derivatives of the frequencies and the VRI of ``vibration.structural(model)`` (module docstring).

    Args:
        vibration: a :class:`~spm_vib.vibration.model.VibrationModel`.
        builder: the bundled robot to rebuild for builder parameters (``None``: none).
        builder_parameters: the builder parameters to differentiate by (default every one of
            ``builder``, :func:`builder_parameter_names`).

    Raises:
        InvalidArgumentError: unknown ``model``, builder robot or parameter.
    """
    parts = parametrised_model(vibration, model=model)
    structural = vibration.structural(model)
    modes = structural.modes(normalisation="mass")
    w2 = modes.omega**2
    phi = modes.shapes
    clusters = _clusters(w2)
    n = w2.size
    zero = np.zeros_like(parts.M_rest)
    base_vri = _vri(parts)
    rows: list[Parameter] = []
    d_w2: list[np.ndarray] = []
    d_vri: list[np.ndarray] = []
    splits: list[str] = []
    units = {"force": ("N/m", "N s/m"), "torque": ("N m/rad", "N m s/rad")}
    for i, wrench in enumerate(vibration.mechanism.wrenches):
        k_unit, c_unit = units["force" if wrench.is_force else "torque"]
        R = parts.strain_rows[i]
        derivative, split = _eigenvalue_derivatives(phi, w2, np.outer(R, R), zero, clusters)
        h = STEP * parts.stiffness[i]
        vri = (_vri(parts, stiffness=_perturbed(parts.stiffness, i, h)) - _vri(parts, stiffness=_perturbed(parts.stiffness, i, -h))) / (2 * h)
        name = f"stiffness:{wrench.name}"
        rows.append(Parameter(name, "stiffness", float(parts.stiffness[i]), k_unit, "analytic"))
        d_w2.append(derivative)
        d_vri.append(np.full(6, np.nan) if split else vri)
        splits += [name] if split else []
    for i, wrench in enumerate(vibration.mechanism.wrenches):
        _, c_unit = units["force" if wrench.is_force else "torque"]
        h = STEP * max(parts.damping[i], 1.0)
        vri = (_vri(parts, damping=_perturbed(parts.damping, i, h)) - _vri(parts, damping=_perturbed(parts.damping, i, -h))) / (2 * h)
        rows.append(Parameter(f"damping:{wrench.name}", "damping", float(parts.damping[i]), c_unit, "analytic"))
        d_w2.append(np.zeros(n))
        d_vri.append(vri)
    for b, body in enumerate(parts.body_names):
        V = parts.com_maps[b]
        derivative, split = _eigenvalue_derivatives(phi, w2, zero, V.T @ V, clusters)
        h = STEP * parts.masses[b]
        vri = (_vri(parts, masses=_perturbed(parts.masses, b, h)) - _vri(parts, masses=_perturbed(parts.masses, b, -h))) / (2 * h)
        name = f"mass:{body}"
        rows.append(Parameter(name, "mass", float(parts.masses[b]), "kg", "analytic"))
        d_w2.append(derivative)
        d_vri.append(np.full(6, np.nan) if split else vri)
        splits += [name] if split else []
    d_frequency = [d / (2.0 * modes.omega) / (2.0 * np.pi) for d in d_w2]
    if builder is not None:
        for parameter in builder_parameters if builder_parameters is not None else builder_parameter_names(builder):
            _, value = _override(builder, parameter, 0.0)
            h = BUILDER_STEP * abs(value) if value != 0.0 else BUILDER_STEP
            sides = [_rebuilt_model(vibration, builder, _override(builder, parameter, s * h)[0]).structural(model) for s in (1.0, -1.0)]
            if any(s.n != n for s in sides):
                raise InvalidArgumentError(f"builder parameter {parameter!r} changes the number of modes of the {model} model")
            f = [s.modes().frequencies_hz for s in sides]
            split = any(len(c) > 1 and np.ptp(fs[c] ** 2) > REPEATED_TOLERANCE * np.max(fs[c] ** 2) for c in clusters for fs in f)
            name = f"builder:{parameter}"
            rows.append(Parameter(name, "builder", value, "builder units", "central difference"))
            d_frequency.append((f[0] - f[1]) / (2 * h))
            d_vri.append(np.full(6, np.nan) if split else (np.array(list(sides[0].vri().values())) - np.array(list(sides[1].vri().values()))) / (2 * h))
            splits += [name] if split else []
    return Sensitivity(
        model=model,
        frequencies_hz=modes.frequencies_hz,
        vri=base_vri,
        parameters=tuple(rows),
        d_frequency_hz=np.array(d_frequency),
        d_vri=np.array(d_vri),
        repeated=tuple(tuple(c) for c in clusters if len(c) > 1),
        splits=tuple(splits),
    )
