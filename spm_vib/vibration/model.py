"""The standard vibration model of a parallel robot at a pose (Eq. 27-38), and its ideal model.

``vibration_model(mechanism, pose)`` assembles the robot, forms the platform mass matrix
``M`` (Eq. 21-26), the deformation Jacobian ``J`` (m x 6) of the m wrenches, ``K = J^T diag(k) J``,
``C = J^T diag(c) J`` (Eq. 33) and the static forces of gravity and clearance, in the platform
coordinates ``q = [rotations about x, y, z; mass-centre translations]`` (rad, m):

    M q'' + C q' + K q = G g + J^T diag(k) l_cle + J_p^T F_load

:meth:`VibrationModel.ideal` gives the ideal model with fewer DOFs (rigid constraints,
actuation stiffness only): ``T^T M T``, ``T^T K_act T``, ``T^T C_act T``.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from ..assembly import Configuration, Target, assemble
from ..description.mechanism import Mechanism
from ..dynamics import GRAVITY, gravity_vector, mass_matrix
from ..errors import InvalidArgumentError, UnstableModelError, check_choice
from ..kinematics import MechanismKinematics, mechanism_kinematics
from ..options import MODEL_KINDS, Metric, ModelKind, Normalisation, Rows
from ..wrench_system import deformation_jacobian, missing_stiffness
from . import response, vri
from .compliant import compliant_tree, linearise, springs
from .modes import DampedModes, Modes, damped_modes, undamped_modes

__all__ = ["MODEL_KINDS", "StructuralModel", "VibrationModel", "vibration_model"]


@dataclass(frozen=True)
class StructuralModel:
    """``M x'' + C x' + K x = F`` in coordinates ``x`` with platform motion ``q = basis @ x``.

    Attributes:
        kind: ``"overall"`` (6 coordinates, ``basis = I``), ``"ideal"`` or ``"compliant"``.
        M, K, C: kg / kg m^2, N/m / N m/rad, N s/m / N m s/rad (mixed as ``q`` is).
        basis: 6 x n.
        gravity_force, clearance_force: static generalised forces (N m, N).
    """

    kind: str
    M: np.ndarray
    K: np.ndarray
    C: np.ndarray
    basis: np.ndarray
    gravity_force: np.ndarray
    clearance_force: np.ndarray

    @property
    def n(self) -> int:
        return self.M.shape[0]

    def static_force(self, gravity: bool = True, clearance: bool = True) -> np.ndarray:
        """Gravity and/or clearance generalised force."""
        return gravity * self.gravity_force + clearance * self.clearance_force

    @cached_property
    def _modes(self) -> dict[str, Modes]:
        return {}

    def modes(self, normalisation: Normalisation = "unit") -> Modes:
        """Undamped modes (see :mod:`spm_vib.vibration.modes`); ``normalisation`` ``"unit"`` or
        ``"mass"``. Solved once per normalisation."""
        if normalisation not in self._modes:
            self._modes[normalisation] = undamped_modes(self.M, self.K, self.C, normalisation, self.basis)
        return self._modes[normalisation]

    def damped_modes(self) -> DampedModes:
        """Exact damped modes (state-space), aligned with :meth:`modes`."""
        return damped_modes(self.M, self.K, self.C, self.modes())

    def platform_shapes(self, normalisation: Normalisation = "unit") -> np.ndarray:
        """Mode shapes as platform motions ``q`` (6 x n)."""
        return self.basis @ self.modes(normalisation).shapes

    def free_response(
        self, t: np.ndarray, x0: np.ndarray, v0: np.ndarray | None = None, gravity: bool = True, clearance: bool = True, normalisation: Normalisation = "unit"
    ) -> response.ModalResponse:
        """Free vibration by modal superposition (Eq. 42) about the static equilibrium."""
        return response.free_response(self.modes(normalisation), t, x0, v0, self.static_force(gravity, clearance))

    def forced_response(
        self, t: np.ndarray, amplitude: np.ndarray, frequency: float, gravity: bool = True, clearance: bool = True, normalisation: Normalisation = "unit"
    ) -> response.ModalResponse:
        """Steady response to ``amplitude cos(frequency t)`` (rad/s) plus the static forces (Eq. 43)."""
        return response.forced_steady_state(self.modes(normalisation), t, amplitude, frequency, self.static_force(gravity, clearance))

    def integrate(
        self,
        t: np.ndarray,
        x0: np.ndarray,
        v0: np.ndarray | None = None,
        gravity: bool = True,
        clearance: bool = True,
        amplitude: np.ndarray | None = None,
        frequency: float = 0.0,
    ) -> np.ndarray:
        """Direct time integration of the matrix equation (check of the modal responses)."""
        return response.integrate_response(self.M, self.C, self.K, t, x0, v0, self.static_force(gravity, clearance), amplitude, frequency)

    def vri(self, options: vri.VriOptions | None = None, **settings: Any) -> dict[str, float]:
        """Local free-vibration VRI (Eq. 51-52) per platform direction, named
        ``about_x about_y about_z along_x along_y along_z``.

        Args:
            options: the VRI settings (:class:`~spm_vib.vibration.vri.VriOptions`); default all defaults.
            settings: fields of :class:`~spm_vib.vibration.vri.VriOptions` to change
                (``c1``, ``c2``, ``gravity``, ``clearance``, ``offset``, ``normalisation``).
        """
        options = dataclasses.replace(options or vri.VriOptions(), **settings)
        return vri.named(vri.free_vri(self.modes(options.normalisation), self.basis, self.static_force(options.gravity, options.clearance), options))

    def forced_vri(
        self, amplitude: np.ndarray, frequency: float, gravity: bool = True, clearance: bool = True, normalisation: Normalisation = "unit"
    ) -> dict[str, float]:
        """Local forced-vibration VRI (Eq. 54) for a generalised force amplitude at ``frequency`` (rad/s)."""
        modes = self.modes(normalisation)
        return vri.named(vri.forced_vri(modes, self.basis, amplitude, frequency, self.static_force(gravity, clearance)))


@dataclass(frozen=True)
class VibrationModel(StructuralModel):
    """The overall vibration model at one pose, with what it was built from.

    Attributes:
        J: deformation Jacobian (6 x 6), rows as in ``rows``.
        stiffness, damping, clearance: per wrench, in the spec's order.
        is_actuation: per wrench, True for actuation wrenches.
        gravity: the gravity acceleration the model was built with (m/s^2, world).
    """

    mechanism: Mechanism | None = None
    configuration: Configuration | None = None
    kinematics: MechanismKinematics | None = None
    rows: Rows = "paper"
    metric: Metric = "mechanism"
    J: np.ndarray | None = None
    stiffness: np.ndarray | None = None
    damping: np.ndarray | None = None
    clearance: np.ndarray | None = None
    is_actuation: np.ndarray | None = None
    gravity: np.ndarray | None = None

    @property
    def wrench_names(self) -> tuple[str, ...]:
        return tuple(w.name for w in self.mechanism.wrenches)

    def structural(self, kind: ModelKind) -> StructuralModel:
        """The ``"overall"`` model (this one), the ``"ideal"`` one (:meth:`ideal`) or the
        ``"compliant"`` one (:meth:`compliant`)."""
        check_choice("model", kind, MODEL_KINDS)
        return {"overall": lambda: self, "ideal": self.ideal, "compliant": self.compliant}[kind]()

    def compliant(self) -> StructuralModel:
        """The compliant (virtual-joint) model of the same spec at the same configuration
        (:mod:`spm_vib.vibration.compliant`): coordinates ``[q; internal]``, built once."""
        if "compliant" not in self._derived_models:
            tree = compliant_tree(self.kinematics, springs(self.kinematics, self.stiffness, self.damping, self.clearance))
            lin = linearise(tree, self.gravity)
            self._derived_models["compliant"] = StructuralModel("compliant", lin.M, lin.K, lin.C, lin.basis, lin.gravity_force, lin.clearance_force)
        return self._derived_models["compliant"]

    @cached_property
    def _derived_models(self) -> dict[str, StructuralModel]:
        return {}

    def ideal(self) -> StructuralModel:
        """Ideal model with fewer DOFs: rigid constraints, actuation stiffness only (section 3)."""
        T = self.kinematics.followable_basis
        J_act = self.J[self.is_actuation]
        K_act = J_act.T @ np.diag(self.stiffness[self.is_actuation]) @ J_act
        C_act = J_act.T @ np.diag(self.damping[self.is_actuation]) @ J_act
        clearance_act = J_act.T @ (self.stiffness[self.is_actuation] * self.clearance[self.is_actuation])
        return StructuralModel("ideal", T.T @ self.M @ T, T.T @ K_act @ T, T.T @ C_act @ T, T, T.T @ self.gravity_force, T.T @ clearance_act)


#: Largest gravity acceleration (m/s^2) a model accepts: 100 g, beyond any robot's test rig.
MAX_GRAVITY = 981.0


def vibration_model(
    mechanism: Mechanism,
    pose: Target | None = None,
    rows: Rows = "paper",
    gravity: np.ndarray = GRAVITY,
    initial_q: np.ndarray | None = None,
    constraint_stiffness_scale: float = 1.0,
    configuration: Configuration | None = None,
    metric: Metric = "mechanism",
) -> VibrationModel:
    """Assemble ``mechanism`` at ``pose`` (default home) and form its overall vibration model.

    Args:
        rows: ``"paper"`` or ``"reciprocal"`` deformation rows (:mod:`spm_vib.wrench_system`).
        gravity: m/s^2 (zero to switch gravity off).
        initial_q: warm start for the assembly.
        constraint_stiffness_scale: factor on every constraint wrench's stiffness (a large
            value approaches the ideal model).
        configuration: an already assembled configuration (skips the assembly).
        metric: the chain pseudo-inverse metric, ``"mechanism"`` (default, invariant) or
            ``"world_origin"`` (the paper's literal form, which depends on where the robot sits;
            see :mod:`spm_vib.kinematics`).

    Raises:
        AssemblyError: the pose cannot be assembled.
        UnstableModelError: the wrenches leave a platform motion without stiffness (the
            message names the motion and whether the wrench set or the pose is at fault).
    """
    gravity = np.asarray(gravity, dtype=float)
    if gravity.shape != (3,) or not np.all(np.isfinite(gravity)):
        raise InvalidArgumentError(f"gravity must be three finite numbers (m/s^2), got {gravity!r}")
    largest = float(np.max(np.abs(gravity)))
    size = largest * float(np.linalg.norm(gravity / largest)) if largest > 0.0 else 0.0  # |g| without overflow
    if size > MAX_GRAVITY:
        raise InvalidArgumentError(f"gravity of {size:.3g} m/s^2 is implausible (at most {MAX_GRAVITY:g} m/s^2, 100 g)")
    if not (np.isfinite(constraint_stiffness_scale) and constraint_stiffness_scale > 0.0):
        raise InvalidArgumentError(f"constraint_stiffness_scale must be a finite positive number, got {constraint_stiffness_scale!r}")
    if configuration is None:
        configuration = assemble(mechanism, pose, initial_q)
    kinematics = mechanism_kinematics(mechanism, configuration, metric)
    J = deformation_jacobian(kinematics, rows)
    specs = [w.spec for w in mechanism.wrenches]
    is_actuation = np.array([s.kind == "actuation" for s in specs])
    stiffness = np.array([s.stiffness for s in specs]) * np.where(is_actuation, 1.0, constraint_stiffness_scale)
    damping = np.array([s.damping for s in specs])
    clearance = np.array([s.clearance for s in specs])
    problem = missing_stiffness(kinematics, J)
    if problem is not None:
        raise UnstableModelError(problem)
    return VibrationModel(
        kind="overall",
        M=mass_matrix(kinematics),
        K=J.T @ np.diag(stiffness) @ J,
        C=J.T @ np.diag(damping) @ J,
        basis=np.eye(6),
        gravity_force=gravity_vector(kinematics, gravity),
        clearance_force=J.T @ (stiffness * clearance),
        mechanism=mechanism,
        configuration=configuration,
        kinematics=kinematics,
        rows=rows,
        metric=metric,
        J=J,
        stiffness=stiffness,
        damping=damping,
        clearance=clearance,
        is_actuation=is_actuation,
        gravity=gravity,
    )
