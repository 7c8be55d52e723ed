"""The cross-checks of ``spm-vib check``: a robot's models against Pinocchio and against physics.

:func:`run_checks` returns one :class:`Check` per test, at the home pose:

- chain kinematics: ``J_i w_i = V_p`` on the followable twists;
- the overall model: symmetry, definiteness and rank of ``M`` and ``K``, orthogonality of the modes;
- Pinocchio references (:mod:`spm_vib.checks.pinocchio_reference`): closure residual, ``M`` against
  ``G^T M_tree G``, platform accelerations against ``lcaba``;
- frame invariance: the robot moved and turned by a seeded random placement
  (:mod:`spm_vib.description.relocation`) gives the same frequencies and VRI in every model;
- nearness to a singularity: the inverse condition numbers of the closure and deformation
  Jacobians at home (a warning below :data:`spm_vib.mechanism.assembly_modes.SINGULARITY_WARNING`);
- the overall model against the compliant one, mode by mode (a warning above
  :data:`COMPLIANT_GAP_WARNING`: the paper's pseudo-inverse motion of a chain along a twist it
  cannot follow is not the motion of the compliant chain).

A model that cannot be built is a failed check, not an exception.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from ..base.conventions import RANK_RATIO
from ..base.errors import SpmVibError
from ..description.mechanism import Mechanism
from ..description.relocation import moved_mechanism, moved_pose, random_placement
from ..mechanism.assembly import Configuration, home_configuration
from ..mechanism.dynamics import GRAVITY, mass_matrix, platform_acceleration
from ..mechanism.kinematics import mechanism_kinematics
from ..vibration.model import MODEL_KINDS, StructuralModel, VibrationModel, vibration_model
from .pinocchio_reference import ClosedLoopTree

__all__ = ["COMPLIANT_GAP_WARNING", "INVARIANCE_TOLERANCE", "Check", "compliant_gaps", "run_checks"]

#: Relative tolerance of the frame-invariance checks.
INVARIANCE_TOLERANCE = 1e-9
#: Relative gap between an overall and a compliant frequency above which ``check`` warns.
COMPLIANT_GAP_WARNING = 0.05


@dataclass(frozen=True)
class Check:
    """One cross-check: ``value`` compared with ``bound`` by ``relation`` (``<=``, ``>``, ``==``).

    ``warning``: a failed check of this kind is reported as ``WARN`` and does not fail ``check``.
    ``applicable``: False for a check that does not apply to this robot (``note`` says why): it
    is reported as ``N/A``, neither passed nor failed.
    """

    name: str
    value: float
    bound: float
    relation: str = "<="
    warning: bool = False
    applicable: bool = True
    note: str = ""

    @property
    def passed(self) -> bool:
        if not self.applicable or not math.isfinite(self.value):
            return False
        if self.relation == "<=":
            return self.value <= self.bound
        if self.relation == ">":
            return self.value > self.bound
        return self.value == self.bound

    @property
    def failed(self) -> bool:
        """True for a failed check that is not a warning."""
        return self.applicable and not self.passed and not self.warning

    def line(self) -> str:
        if not self.applicable:
            return f"N/A   {self.name}: {self.note}"
        word = {"<=": "error", ">": "value", "==": "value"}[self.relation]
        what = {"<=": "tolerance", ">": "must be >", "==": "must be"}[self.relation]
        status = "PASS" if self.passed else "WARN" if self.warning else "FAIL"
        return f"{status}  {self.name}: {word} {self.value:.3g} ({what} {self.bound:.3g})"


def _failed(name: str, error: SpmVibError, bound: float = 0.0) -> Check:
    """A check that could not be computed: a FAIL line naming ``error``."""
    return Check(f"{name} ({' '.join(str(error).split()) or type(error).__name__})", math.nan, bound)


def _kinematics_checks(mechanism: Mechanism, home: Configuration) -> list[Check]:
    kinematics = mechanism_kinematics(mechanism, home)
    T = kinematics.followable_basis
    twists = kinematics.J_p @ T
    follow = max(c.closure_error(twists[:, k]) / max(1.0, float(np.linalg.norm(twists[:, k]))) for c in kinematics.chains for k in range(T.shape[1]))
    return [Check(f"J_i w_i = V_p (every closure of every chain) on the {T.shape[1]} followable twists (relative)", follow, 1e-10)]


def _model_checks(model: StructuralModel) -> list[Check]:
    """Symmetry, definiteness and rank of ``M`` and ``K``, orthogonality of the modes."""
    checks = []
    for label, matrix in (("M", model.M), ("K", model.K)):
        checks.append(Check(f"{label} symmetric (relative asymmetry)", float(np.linalg.norm(matrix - matrix.T) / np.linalg.norm(matrix)), 1e-12))
    eig_M = np.linalg.eigvalsh(0.5 * (model.M + model.M.T))
    checks.append(Check("M positive definite (smallest / largest eigenvalue)", float(eig_M[0] / eig_M[-1]), 0.0, ">"))
    eig_K = np.linalg.eigvalsh(0.5 * (model.K + model.K.T))
    checks.append(Check("K positive semi-definite (negative part of smallest / largest eigenvalue)", float(max(0.0, -eig_K[0] / eig_K[-1])), 1e-12))
    checks.append(Check(f"K rank (eigenvalues above {RANK_RATIO:g} x largest)", float(np.sum(eig_K > RANK_RATIO * eig_K[-1])), float(model.n), "=="))
    try:
        modes = model.modes(normalisation="mass")
    except SpmVibError as error:
        return [*checks, _failed("modes", error, 1e-9)]
    Phi = modes.shapes
    checks.append(Check("modes M-orthogonal: max |Phi^T M Phi - I| (mass-normalised)", float(np.max(np.abs(Phi.T @ model.M @ Phi - np.eye(model.n)))), 1e-9))
    checks.append(
        Check(
            "modes K-orthogonal: max |Phi^T K Phi - diag(w^2)| / max w^2",
            float(np.max(np.abs(Phi.T @ model.K @ Phi - np.diag(modes.omega**2))) / np.max(modes.omega**2)),
            1e-9,
        )
    )
    return checks


def _pinocchio_checks(mechanism: Mechanism, home: Configuration, seed: int) -> list[Check]:
    rng = np.random.default_rng(seed)
    kinematics = mechanism_kinematics(mechanism, home)
    tree = ClosedLoopTree(mechanism)
    T, M_ref = tree.constrained_mass_matrix(home.q)
    M = mass_matrix(kinematics)
    M_error = np.linalg.norm(T.T @ (M - M_ref) @ T) / np.linalg.norm(T.T @ M_ref @ T)
    checks = [
        Check("Pinocchio reference: closure residual at home (m or rad)", home.residual, 1e-10),
        Check("Pinocchio reference: mass matrix vs G^T M_tree G (relative)", float(M_error), 1e-9),
    ]
    loops = [c.name for c in mechanism.chains if not c.is_serial_with_one_closure]
    if loops:
        reason = f"the velocity terms follow serial chains; {', '.join(loops)} have loops or several closures"
        return [*checks, Check("Pinocchio reference: platform acceleration vs lcaba", math.nan, 1e-6, applicable=False, note=reason)]
    q_dot = T @ rng.normal(size=T.shape[1])
    forces = rng.normal(scale=50.0, size=len(mechanism.actuated_v_indices))
    a_ours = platform_acceleration(kinematics, q_dot, forces)
    a_ref = tree.platform_acceleration(home.q, q_dot, forces)
    return [
        *checks,
        Check("Pinocchio reference: platform acceleration vs lcaba (relative)", float(np.linalg.norm(a_ours - a_ref) / np.linalg.norm(a_ref)), 1e-6),
    ]


def _relative(a: np.ndarray, b: np.ndarray) -> float:
    """Largest difference over the largest value (directions with no motion have a VRI at round-off)."""
    return float(np.max(np.abs(a - b)) / max(float(np.max(np.abs(a))), np.finfo(float).tiny))


def _invariance_checks(mechanism: Mechanism, model: VibrationModel, seed: int) -> list[Check]:
    placement = random_placement(np.random.default_rng(seed), distance=1.0)
    moved = moved_mechanism(mechanism, placement)
    home = model.configuration
    assert home is not None, "vibration_model() gives a model its configuration"
    configuration = Configuration(q=home.q, pose=moved_pose(home.pose, placement), closure_residuals=home.closure_residuals)
    moved_model = vibration_model(moved, configuration=configuration, gravity=placement.rotation @ model.gravity, rows=model.rows, metric=model.metric)
    where = f"moved {np.linalg.norm(placement.translation):.3g} m and turned {np.degrees(_angle(placement.rotation)):.3g} deg"
    checks = []
    for kind in MODEL_KINDS:
        try:
            a, b = model.structural(kind), moved_model.structural(kind)
            frequencies = _relative(a.modes().omega, b.modes().omega)
            vri = _relative(np.array(list(a.vri().values())), np.array(list(b.vri().values())))
        except SpmVibError as error:
            checks.append(_failed(f"frame invariance of the {kind} model", error, INVARIANCE_TOLERANCE))
            continue
        checks.append(Check(f"frame invariance, {kind} model, {where}: frequencies (relative to the largest)", frequencies, INVARIANCE_TOLERANCE))
        checks.append(Check(f"frame invariance, {kind} model, {where}: VRI (relative to the largest)", vri, INVARIANCE_TOLERANCE))
    return checks


def _angle(rotation: np.ndarray) -> float:
    """Rotation angle (rad) of a rotation matrix."""
    return float(np.arccos(np.clip((np.trace(rotation) - 1.0) / 2.0, -1.0, 1.0)))


def compliant_gaps(model: VibrationModel) -> list[tuple[int, float, float]]:
    """``(mode, f_overall, f_compliant)`` (Hz) per overall mode, each matched to the compliant
    mode whose platform motion is most alike (largest modal assurance criterion)."""
    overall, compliant = model.modes(), model.compliant().modes()
    a = model.platform_shapes()
    b = model.compliant().platform_shapes()
    norms = np.linalg.norm(a, axis=0)[:, None] * np.maximum(np.linalg.norm(b, axis=0), np.finfo(float).tiny)[None, :]
    mac = (a.T @ b) ** 2 / norms**2
    rows, cols = linear_sum_assignment(-mac)
    return [(int(r) + 1, float(overall.frequencies_hz[r]), float(compliant.frequencies_hz[c])) for r, c in zip(rows, cols)]


def _compliant_checks(model: VibrationModel) -> list[Check]:
    try:
        gaps = compliant_gaps(model)
    except SpmVibError as error:
        return [_failed("overall vs compliant model", error, COMPLIANT_GAP_WARNING)]
    return [
        Check(
            f"overall vs compliant model, mode {mode}: {f_overall:.6g} Hz vs {f_compliant:.6g} Hz (relative gap)",
            abs(f_overall - f_compliant) / f_compliant,
            COMPLIANT_GAP_WARNING,
            warning=True,
        )
        for mode, f_overall, f_compliant in gaps
    ]


def _singularity_checks(mechanism: Mechanism, home: Configuration) -> list[Check]:
    """Warnings near a singularity: the inverse condition numbers of the closure and the
    deformation Jacobians at home (:func:`spm_vib.mechanism.assembly_modes.conditioning`) against
    :data:`~spm_vib.mechanism.assembly_modes.SINGULARITY_WARNING`."""
    from ..mechanism.assembly_modes import SINGULARITY_WARNING, conditioning

    try:
        c = conditioning(mechanism, home)
    except SpmVibError as error:
        return [_failed("conditioning at home", error, SINGULARITY_WARNING)]
    L = f"lengths over L = {mechanism.characteristic_length:.3g} m"
    return [
        Check(f"near a singularity? closure Jacobian at home: inverse condition number ({L})", c.closure, SINGULARITY_WARNING, ">", warning=True),
        Check(f"near a singularity? deformation Jacobian at home: inverse condition number ({L})", c.deformation, SINGULARITY_WARNING, ">", warning=True),
    ]


def run_checks(mechanism: Mechanism, seed: int = 0, gravity: np.ndarray = GRAVITY) -> list[Check]:
    """Every cross-check of the module docstring, at the home pose of ``mechanism``."""
    home = home_configuration(mechanism)
    checks: list[Check] = []
    try:
        checks += _kinematics_checks(mechanism, home)
    except SpmVibError as error:
        checks.append(_failed("chain kinematics at home", error))
    checks += _singularity_checks(mechanism, home)
    try:
        model = vibration_model(mechanism, configuration=home, gravity=gravity)
    except SpmVibError as error:
        checks.append(_failed("vibration model at home", error))
        model = None
    if model is not None:
        checks += _model_checks(model)
    try:
        checks += _pinocchio_checks(mechanism, home, seed)
    except SpmVibError as error:
        checks.append(_failed("Pinocchio references", error))
    if model is not None:
        try:
            checks += _invariance_checks(mechanism, model, seed)
        except SpmVibError as error:
            checks.append(_failed("frame invariance (the moved robot)", error, INVARIANCE_TOLERANCE))
        checks += _compliant_checks(model)
    return checks
