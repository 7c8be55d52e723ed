"""Assembly from joint values, assembly modes, and how far a configuration is from a singularity.

- :func:`nearest_configuration`: a mechanism described by joint values (e.g. a URDF at q = 0,
  cut open at its loops) -> the closed configuration nearest to them: least squares over the
  given joints, subject to every closure (and, if given, the target pose or independent
  coordinates, and joints held at their values). Solved by projected Gauss-Newton: each step
  closes the loops to first order (minimum-norm correction) and moves the given joints towards
  their values inside the closure null space; the result is a stationary point of the distance
  on the closed configurations, the nearest one for a seed in its basin.
- :func:`assembly_modes`: the distinct closed configurations reached from a set of seeds
  (random joint values inside the limits, or given ones): the assembly modes at a pose, or with
  joints held (``hold``: e.g. the actuators, the forward-kinematics assembly modes).
- :func:`conditioning`: the inverse condition numbers of the closure Jacobian and of the
  deformation Jacobian, dimensionless (lengths over the characteristic length ``L``), which
  ``spm-vib check`` compares with :data:`SINGULARITY_WARNING`.

The spec's ``assembly_mode`` (docs/robot_format.md) picks the home configuration this way: the
closed configuration at ``home_pose`` nearest to the given joint values.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..base.errors import AssemblyError
from ..description.mechanism import Mechanism
from .assembly import Configuration, Target, check_target, closure_system, is_revolute_joint, joint_indices, nearest_configuration

if TYPE_CHECKING:
    from .kinematics import MechanismKinematics

__all__ = [
    "MODE_TOLERANCE",
    "SINGULARITY_WARNING",
    "AssemblyMode",
    "Conditioning",
    "assembly_modes",
    "conditioning",
    "nearest_configuration",
]

#: Two closed configurations whose joint values differ by less than this (m or rad, revolute
#: angles compared modulo 2 pi) are the same assembly mode.
MODE_TOLERANCE = 1e-6
#: ``spm-vib check`` warns when an inverse condition number (smallest over largest singular
#: value, lengths over ``L``) of the closure or deformation Jacobian at home is below this.
SINGULARITY_WARNING = 1e-3


@dataclass(frozen=True)
class AssemblyMode:
    """One assembly mode: a closed configuration, its joint values by name, and how many seeds reached it."""

    configuration: Configuration
    joint_values: dict[str, float]
    seeds: int = 1


def joint_values(mechanism: Mechanism, configuration: Configuration) -> dict[str, float]:
    """Chain joint name -> value of a configuration."""
    return {name: float(configuration.q[qi]) for name, (qi, _) in joint_indices(mechanism).items()}


def _distance(mechanism: Mechanism, a: dict[str, float], b: dict[str, float]) -> float:
    gaps = []
    for name, value in a.items():
        d = value - b[name]
        if is_revolute_joint(mechanism, name):
            d = math.remainder(d, 2 * math.pi)
        gaps.append(abs(d))
    return max(gaps, default=0.0)


def assembly_modes(
    mechanism: Mechanism,
    target: Target | None = None,
    seeds: int | Sequence[Mapping[str, float]] = 32,
    hold: Mapping[str, float] | None = None,
    random_seed: int = 0,
) -> list[AssemblyMode]:
    """The distinct assembly modes reached from ``seeds``, in the order first reached.

    Args:
        target: the platform pose or independent coordinates (``None``: the platform is free).
        seeds: a number of random seeds (joint values uniform in the joint limits, infinite
            limits read as +-pi or +-1 m) or a list of joint-value mappings.
        hold: joints kept at these values (e.g. the actuators: the forward-kinematics modes).

    Each seed goes to its nearest closed configuration (:func:`nearest_configuration`); seeds
    that close nothing are skipped. Two results are one mode when their joint values differ
    by less than :data:`MODE_TOLERANCE` (revolute angles modulo 2 pi).
    """
    model = mechanism.model
    hold = dict(hold or {})
    if isinstance(seeds, int):
        rng = np.random.default_rng(random_seed)
        seed_list = []
        for _ in range(seeds):
            values = {}
            for name, (qi, _) in joint_indices(mechanism).items():
                lower, upper = model.lowerPositionLimit[qi], model.upperPositionLimit[qi]
                span = math.pi if is_revolute_joint(mechanism, name) else 1.0
                values[name] = float(rng.uniform(max(lower, -span), min(upper, span)))
            seed_list.append(values)
    else:
        seed_list = [dict(s) for s in seeds]
    modes: list[AssemblyMode] = []
    for seed in seed_list:
        seed = {**seed, **hold}
        try:
            configuration = nearest_configuration(mechanism, seed, target=target, hold=tuple(hold))
        except AssemblyError:
            continue
        values = joint_values(mechanism, configuration)
        for k, mode in enumerate(modes):
            if _distance(mechanism, values, mode.joint_values) < MODE_TOLERANCE:
                modes[k] = AssemblyMode(mode.configuration, mode.joint_values, mode.seeds + 1)
                break
        else:
            modes.append(AssemblyMode(configuration, values))
    return modes


@dataclass(frozen=True)
class Conditioning:
    """Inverse condition numbers (smallest / largest singular value, lengths over ``L``).

    Attributes:
        closure: of the assembly equations' Jacobian at the configuration (closures plus the
            independent coordinates, over the chain joints and the dependent platform motion):
            near 0, the configuration is near a singularity of the closed chains.
        deformation: of the deformation Jacobian ``J`` (wrench deformation rates per platform
            velocity, paper Eq. 32): near 0, a platform motion is almost without stiffness.
    """

    closure: float
    deformation: float


def _inverse_condition(matrix: np.ndarray) -> float:
    s = np.linalg.svd(matrix, compute_uv=False)
    if matrix.shape[0] < matrix.shape[1] or s[0] == 0.0:
        return 0.0
    return float(s[-1] / s[0])


def conditioning(mechanism: Mechanism, configuration: Configuration, kinematics: MechanismKinematics | None = None) -> Conditioning:
    """:class:`Conditioning` of ``mechanism`` at ``configuration``."""
    from .kinematics import mechanism_kinematics
    from .wrench_system import deformation_jacobian

    spec = mechanism.spec
    L = mechanism.characteristic_length
    six_dof = spec.independent_coordinates is None
    coordinates = {} if six_dof else check_target(mechanism, configuration.pose)
    system = closure_system(mechanism, tuple(coordinates), platform_fixed=six_dof)
    J = system.evaluate(configuration.q[None], np.array([list(coordinates.values())], dtype=float), with_jacobian=True).jacobian[0]
    row_scale = []
    for chain in mechanism.chains:
        for closure in chain.closures:
            row_scale += [1.0 / L] * 3 + [1.0] * (closure.n_equations - 3)
    row_scale += [1.0 if name in ("roll", "pitch", "yaw") else 1.0 / L for name in coordinates]
    column_scale = []
    model = mechanism.model
    start = model.idx_vs[mechanism.platform_joint_id]
    for v in system.columns:
        if start <= v < start + 3:
            column_scale.append(L)  # platform translation (m)
        elif start + 3 <= v < start + 6:
            column_scale.append(1.0)
        else:
            joint = next(j for j in range(1, model.njoints) if model.idx_vs[j] <= v < model.idx_vs[j] + model.nvs[j])
            column_scale.append(L if model.joints[joint].shortname().startswith("JointModelP") else 1.0)
    closure_condition = _inverse_condition(np.diag(row_scale) @ J @ np.diag(column_scale))
    kinematics = kinematics if kinematics is not None else mechanism_kinematics(mechanism, configuration)
    D = deformation_jacobian(kinematics)
    rows = []
    for wrench in mechanism.wrenches:
        if wrench.spec.type == "force":
            rows.append(1.0 / L)
        elif wrench.spec.type == "joint":
            chain = mechanism.chains[wrench.chain]
            assert wrench.joint_position is not None, "a joint wrench has its joint's place in the chain"
            prismatic = model.joints[chain.joint_ids[wrench.joint_position]].shortname().startswith("JointModelP")
            rows.append(1.0 / L if prismatic else 1.0)
        else:
            rows.append(1.0)
    deformation = _inverse_condition(np.diag(rows) @ D @ np.diag([1.0, 1.0, 1.0, L, L, L]))
    return Conditioning(closure=closure_condition, deformation=deformation)
