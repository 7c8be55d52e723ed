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

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ..base.errors import InvalidArgumentError, ModelError, SpmVibError, at_pose, check_choice, shown
from ..base.finite import finite_number
from ..base.options import MODEL_KINDS, ROW_KINDS, Metric, ModelKind, Normalisation, Offset, Rows
from ..description.mechanism import Mechanism, check_mechanism
from ..mechanism.assembly import AssemblyStack, Configuration, Target, assemble_stack
from ..mechanism.dynamics import GRAVITY, gravity_vector, mass_matrix
from ..mechanism.kinematics import KinematicsStack, MechanismKinematics, body_joints, kinematics_stack
from ..mechanism.per_mechanism import per_mechanism
from ..mechanism.tree_kinematics import tree_kinematics
from ..mechanism.wrench_system import deformation_jacobians, stiffness_failures
from . import response, vri
from .compliant import CompliantStack, compliant_stack
from .modes import DampedModes, Modes, damped_modes, undamped_modes
from .vri import VriArray

__all__ = ["MODEL_KINDS", "ModelStack", "StructuralModel", "StructuralStack", "VibrationModel", "vibration_model", "vibration_model_stack"]


@dataclass(frozen=True)
class StructuralModel:
    """``M x'' + C x' + K x = F`` in coordinates ``x`` with platform motion ``q = basis @ x``.

    Attributes:
        kind: ``"overall"`` (6 coordinates, ``basis = I``), ``"ideal"`` or ``"compliant"``.
        M, K, C: kg / kg m^2, N/m / N m/rad, N s/m / N m s/rad (mixed as ``q`` is).
        basis: 6 x n.
        gravity_force, clearance_force: static generalised forces (N m, N).
        label: how the modes' and the VRI's errors name the robot and pose
            (``"<robot> at <pose>"``), or ``None``.
    """

    kind: str
    M: np.ndarray
    K: np.ndarray
    C: np.ndarray
    basis: np.ndarray
    gravity_force: np.ndarray
    clearance_force: np.ndarray
    label: str | None = field(default=None, kw_only=True)

    @property
    def n(self) -> int:
        return self.M.shape[0]

    def static_force(self, *, gravity: bool = True, clearance: bool = True) -> np.ndarray:
        """Gravity and/or clearance generalised force (N m, N)."""
        return gravity * self.gravity_force + clearance * self.clearance_force

    @cached_property
    def _modes(self) -> dict[str, Modes]:
        return {}

    def modes(self, *, normalisation: Normalisation = "unit") -> Modes:
        """Undamped modes (see :mod:`spm_vib.vibration.modes`); ``normalisation`` ``"unit"`` or
        ``"mass"``. Solved once per normalisation."""
        if normalisation not in self._modes:
            try:
                self._modes[normalisation] = undamped_modes(self.M, self.K, self.C, normalisation, self.basis)
            except ModelError as error:
                raise at_pose(error, self.label) if self.label else error from None
        return self._modes[normalisation]

    def damped_modes(self) -> DampedModes:
        """Exact damped modes (state-space), aligned with :meth:`modes`."""
        return damped_modes(self.M, self.K, self.C, self.modes())

    def platform_shapes(self, *, normalisation: Normalisation = "unit") -> np.ndarray:
        """Mode shapes as platform motions ``q`` (6 x n)."""
        return self.basis @ self.modes(normalisation=normalisation).shapes

    def free_response(
        self,
        t: np.ndarray,
        x0: np.ndarray,
        v0: np.ndarray | None = None,
        *,
        gravity: bool = True,
        clearance: bool = True,
        normalisation: Normalisation = "unit",
    ) -> response.ModalResponse:
        """Free vibration by modal superposition (Eq. 42) about the static equilibrium."""
        return response.free_response(self.modes(normalisation=normalisation), t, x0, v0, self.static_force(gravity=gravity, clearance=clearance))

    def forced_response(
        self, t: np.ndarray, amplitude: np.ndarray, frequency: float, *, gravity: bool = True, clearance: bool = True, normalisation: Normalisation = "unit"
    ) -> response.ModalResponse:
        """Steady response to ``amplitude cos(frequency t)`` (rad/s) plus the static forces (Eq. 43)."""
        return response.forced_steady_state(
            self.modes(normalisation=normalisation), t, amplitude, frequency, self.static_force(gravity=gravity, clearance=clearance)
        )

    def integrate(
        self,
        t: np.ndarray,
        x0: np.ndarray,
        v0: np.ndarray | None = None,
        *,
        gravity: bool = True,
        clearance: bool = True,
        amplitude: np.ndarray | None = None,
        frequency: float = 0.0,
    ) -> np.ndarray:
        """Direct time integration of the matrix equation (check of the modal responses)."""
        return response.integrate_response(self.M, self.C, self.K, t, x0, v0, self.static_force(gravity=gravity, clearance=clearance), amplitude, frequency)

    def vri(
        self,
        *,
        normalisation: Normalisation = "unit",
        gravity: bool = True,
        clearance: bool = True,
        offset: Offset = "subtract",
        c1: float = 1.0,
        c2: float = 1.0,
    ) -> VriArray:
        """Local free-vibration VRI (Eq. 51-52) per platform direction, as a
        :class:`~spm_vib.vibration.vri.VriArray` (``about_x about_y about_z along_x along_y along_z``).

        Args:
            normalisation: of the mode shapes, ``"unit"`` or ``"mass"`` (the VRI depends on it).
            gravity, clearance: include their static offsets.
            offset: ``"subtract"`` (Eq. 51 as printed) or ``"add"``.
            c1, c2: sizes of the initial displacement (m or rad) and velocity (m/s or rad/s).
        """
        options = vri.VriOptions(c1=c1, c2=c2, gravity=gravity, clearance=clearance, offset=offset, normalisation=normalisation)
        modes = self.modes(normalisation=options.normalisation)
        try:
            return vri.named(vri.free_vri(modes, self.basis, self.static_force(gravity=options.gravity, clearance=options.clearance), options))
        except ModelError as error:
            raise at_pose(error, self.label) if self.label else error from None

    def forced_vri(
        self, amplitude: np.ndarray, frequency: float, *, gravity: bool = True, clearance: bool = True, normalisation: Normalisation = "unit"
    ) -> VriArray:
        """Local forced-vibration VRI (Eq. 54) for a generalised force amplitude at ``frequency`` (rad/s)."""
        modes = self.modes(normalisation=normalisation)
        return vri.named(vri.forced_vri(modes, self.basis, amplitude, frequency, self.static_force(gravity=gravity, clearance=clearance)))


@dataclass(frozen=True, kw_only=True)
class VibrationModel(StructuralModel):
    """The overall vibration model at one pose, with what it was built from
    (:meth:`ModelStack.at` makes it; its own fields are keyword-only).

    Attributes:
        mechanism, configuration: the robot and its assembled configuration at the pose.
        J: deformation Jacobian (6 x 6), rows as in ``rows``.
        stiffness, damping, clearance: per wrench, in the spec's order.
        is_actuation: per wrench, True for actuation wrenches.
        gravity: the gravity acceleration the model was built with (m/s^2, world).
        kinematics_source: the stack of poses :attr:`kinematics` is a row of, and the row (the
            compliant model is computed on that stack of one).
    """

    mechanism: Mechanism
    configuration: Configuration
    rows: Rows = "paper"
    metric: Metric = "mechanism"
    J: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    clearance: np.ndarray
    is_actuation: np.ndarray
    gravity: np.ndarray
    kinematics_source: tuple[KinematicsStack, int]

    @property
    def wrench_names(self) -> tuple[str, ...]:
        return tuple(w.name for w in self.mechanism.wrenches)

    @cached_property
    def kinematics(self) -> MechanismKinematics:
        """The chain kinematics at this pose: row ``kinematics_source[1]`` of its stack, made
        when first read (most callers read only the matrices)."""
        stack, row = self.kinematics_source
        return stack.at(row)

    def structural(self, model: ModelKind) -> StructuralModel:
        """The ``"overall"`` model (this one), the ``"ideal"`` one (:meth:`ideal`) or the
        ``"compliant"`` one (:meth:`compliant`)."""
        check_choice("model", model, MODEL_KINDS)
        return {"overall": lambda: self, "ideal": self.ideal, "compliant": self.compliant}[model]()

    def compliant(self) -> StructuralModel:
        """The compliant (virtual-joint) model of the same spec at the same configuration
        (:mod:`spm_vib.vibration.compliant`): coordinates ``[q; internal]``, built once.

        Raises:
            ModelError: the closures and locked joints leave no motion, or another number of
                coordinates than at home.
        """
        parts = self.compliant_parts
        if "compliant" not in self._derived_models:
            self._derived_models["compliant"] = StructuralModel(
                "compliant", parts.M[0], parts.K[0], parts.C[0], parts.basis[0], parts.gravity_force[0], parts.clearance_force[0], label=self.label
            )
        return self._derived_models["compliant"]

    @cached_property
    def compliant_parts(self) -> CompliantStack:
        """The compliant model at this pose as a stack of one (:func:`~spm_vib.vibration.compliant.compliant_stack`),
        with its strain rows and body twist maps.

        Raises:
            ModelError: as :meth:`compliant`.
        """
        stack, row = self.kinematics_source
        parts = compliant_stack(stack.select(np.array([row])), self.stiffness, self.damping, self.clearance, self.gravity)
        if parts.failures[0] is not None:
            raise parts.failures[0]
        return parts

    @cached_property
    def _derived_models(self) -> dict[str, StructuralModel]:
        return {}

    def ideal(self) -> StructuralModel:
        """Ideal model with fewer DOFs: rigid constraints, actuation stiffness only (section 3)."""
        parts = _ideal_parts(
            self.kinematics.followable_basis, self.M, self.J, self.stiffness, self.damping, self.clearance, self.is_actuation, self.gravity_force
        )
        return StructuralModel("ideal", *parts, label=self.label)


def _spring_matrix(J: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """``J^T diag(w) J`` for ``J`` (..., m, 6) and per-wrench weights ``w`` (m,): K or C (Eq. 33)."""
    return np.swapaxes(J, -1, -2) @ (weights[:, None] * J)


def _ideal_parts(
    T: np.ndarray,
    M: np.ndarray,
    J: np.ndarray,
    stiffness: np.ndarray,
    damping: np.ndarray,
    clearance: np.ndarray,
    is_actuation: np.ndarray,
    gravity_force: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The ideal model on the followable basis ``T`` (..., 6, d): ``T^T M T``, ``T^T K_act T``,
    ``T^T C_act T``, ``T``, ``T^T G g`` and ``T^T J_act^T diag(k) l`` (the actuation wrenches only)."""
    J_act = J[..., is_actuation, :]
    k, c, l = stiffness[is_actuation], damping[is_actuation], clearance[is_actuation]
    Tt = np.swapaxes(T, -1, -2)
    clearance_act = np.einsum("...mi,m->...i", J_act, k * l)
    return (
        Tt @ M @ T,
        Tt @ _spring_matrix(J_act, k) @ T,
        Tt @ _spring_matrix(J_act, c) @ T,
        T,
        (Tt @ gravity_force[..., None])[..., 0],
        (Tt @ clearance_act[..., None])[..., 0],
    )


@dataclass(frozen=True)
class StructuralStack:
    """One kind of structural model (:class:`StructuralModel`) at N poses, every array with a
    leading pose axis; a failed pose holds NaN and its error in ``failures``."""

    kind: str
    M: np.ndarray
    K: np.ndarray
    C: np.ndarray
    basis: np.ndarray
    gravity_force: np.ndarray
    clearance_force: np.ndarray
    failures: tuple[SpmVibError | None, ...]

    def static_force(self, gravity: bool = True, clearance: bool = True) -> np.ndarray:
        """Gravity and/or clearance generalised force (N, n)."""
        return gravity * self.gravity_force + clearance * self.clearance_force


@dataclass(frozen=True)
class ModelStack:
    """The overall vibration model (:func:`vibration_model`) at N poses, every array with a
    leading pose axis.

    Attributes:
        assembly: the configurations (:class:`~spm_vib.mechanism.assembly.AssemblyStack`).
        kinematics: the chain kinematics of the assembled poses (``kinematics_index`` maps a
            pose to its row there, -1 where the assembly failed); ``None`` if none assembled.
        M, K, C: (N, 6, 6); gravity_force, clearance_force: (N, 6); J: (N, m, 6). NaN where a pose failed.
        stiffness, damping, clearance, is_actuation: per wrench (m,), as in :class:`VibrationModel`.
        failures: per pose ``None`` or the error (not raised) that :func:`vibration_model` raises there.
    """

    mechanism: Mechanism
    assembly: AssemblyStack
    kinematics: KinematicsStack | None
    kinematics_index: np.ndarray
    rows: Rows
    metric: Metric
    M: np.ndarray
    K: np.ndarray
    C: np.ndarray
    gravity_force: np.ndarray
    clearance_force: np.ndarray
    J: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    clearance: np.ndarray
    is_actuation: np.ndarray
    gravity: np.ndarray
    failures: tuple[SpmVibError | None, ...]

    def __len__(self) -> int:
        return len(self.failures)

    @property
    def _kinematics(self) -> KinematicsStack:
        """:attr:`kinematics`, read where a pose has assembled (the caller has checked)."""
        assert self.kinematics is not None, "a stack with an assembled pose has the kinematics of its assembled poses"
        return self.kinematics

    @property
    def ok(self) -> np.ndarray:
        return np.array([f is None for f in self.failures], dtype=bool)

    def at(self, i: int) -> VibrationModel:
        """The :class:`VibrationModel` of pose ``i`` (raises its failure if it has one)."""
        failure = self.failures[i]
        if failure is not None:
            raise failure
        row = int(self.kinematics_index[i])
        return VibrationModel(
            kind="overall",
            M=self.M[i],
            K=self.K[i],
            C=self.C[i],
            basis=np.eye(6),
            gravity_force=self.gravity_force[i],
            clearance_force=self.clearance_force[i],
            mechanism=self.mechanism,
            configuration=self.assembly.configuration(i),
            rows=self.rows,
            metric=self.metric,
            J=self.J[i],
            stiffness=self.stiffness,
            damping=self.damping,
            clearance=self.clearance,
            is_actuation=self.is_actuation,
            gravity=self.gravity,
            kinematics_source=(self._kinematics, row),
            label=self._kinematics.label(row),
        )

    def structural(self, kind: ModelKind) -> StructuralStack:
        """The ``"overall"``, ``"ideal"`` or ``"compliant"`` model at every pose.

        The ideal model has the robot's DOFs as coordinates; a pose where the followable twists
        have another dimension (a singular pose) fails with a :class:`~spm_vib.base.errors.ModelError`.
        The compliant model (:func:`~spm_vib.vibration.compliant.compliant_stack`) has the
        coordinates it has at home; a pose where its closures leave another number fails
        likewise.
        """
        check_choice("model", kind, MODEL_KINDS)
        n = len(self)
        if kind == "overall":
            return StructuralStack(
                "overall", self.M, self.K, self.C, np.broadcast_to(np.eye(6), (n, 6, 6)), self.gravity_force, self.clearance_force, self.failures
            )
        failures = list(self.failures)
        if kind == "ideal":
            dof = self.mechanism.spec.dof
            T = np.full((n, 6, dof), np.nan)
            done = self.kinematics_index >= 0
            basis, d = self._kinematics.followable if done.any() else (np.zeros((0, 6, dof)), np.zeros(0, dtype=int))
            rows = self.kinematics_index[done]
            T[done] = basis[rows, :, :dof] if basis.shape[2] >= dof else np.nan
            for i in np.flatnonzero(done):
                if failures[i] is None and d[self.kinematics_index[i]] != dof:
                    failures[i] = ModelError(
                        f"{self._kinematics.label(int(self.kinematics_index[i]))}: the ideal model has {int(d[self.kinematics_index[i]])} coordinates here, not {dof} as at home"
                    )
            ideal = _ideal_parts(T, self.M, self.J, self.stiffness, self.damping, self.clearance, self.is_actuation, self.gravity_force)
            return StructuralStack("ideal", *ideal, tuple(failures))
        parts = self.compliant_parts
        return StructuralStack("compliant", parts.M, parts.K, parts.C, parts.basis, parts.gravity_force, parts.clearance_force, parts.failures)

    @cached_property
    def compliant_parts(self) -> CompliantStack:
        """The compliant model at every pose (:func:`~spm_vib.vibration.compliant.compliant_stack`
        on the stack's kinematics), with its strain rows and body twist maps, computed once; a
        pose that failed before keeps its failure."""
        done = np.flatnonzero(self.kinematics_index >= 0)
        if not done.size:
            return CompliantStack.empty(len(self.mechanism.wrenches), body_joints(self.mechanism).size).spread(done, self.failures)
        parts = compliant_stack(self._kinematics, self.stiffness, self.damping, self.clearance, self.gravity, [self.failures[i] for i in done])
        failures = list(self.failures)
        for k, i in enumerate(done):
            failures[i] = parts.failures[k]
        return parts.spread(done, failures)


#: Largest gravity acceleration (m/s^2) a model accepts: 100 g, beyond any robot's test rig.
MAX_GRAVITY = 981.0
#: Bounds of ``constraint_stiffness_scale``: beyond them the spring matrices reach round-off
#: against each other (or overflow), and the modes would blame the pose.
MIN_STIFFNESS_SCALE, MAX_STIFFNESS_SCALE = 1e-12, 1e12


def vibration_model(
    mechanism: Mechanism,
    pose: Target | None = None,
    *,
    rows: Rows = "paper",
    metric: Metric = "mechanism",
    gravity: bool | np.ndarray = True,
    initial_q: np.ndarray | None = None,
    constraint_stiffness_scale: float = 1.0,
    configuration: Configuration | None = None,
) -> VibrationModel:
    """Assemble ``mechanism`` at ``pose`` (default home) and form its overall vibration model.

    Args:
        pose: a :class:`~spm_vib.base.pose.Pose` or a mapping of some of the robot's
            coordinates; those left out keep their home values (:func:`~spm_vib.mechanism.assembly.check_target`).
        rows: ``"paper"`` or ``"reciprocal"`` deformation rows (:mod:`spm_vib.mechanism.wrench_system`).
        gravity: the gravity the robot feels: ``True`` (:data:`~spm_vib.mechanism.dynamics.GRAVITY`,
            9.81 m/s^2 along the world's -z), ``False`` (none) or a world vector (m/s^2).
        initial_q: warm start for the assembly.
        constraint_stiffness_scale: factor on every constraint wrench's stiffness (a large
            value approaches the ideal model).
        configuration: an already assembled configuration (skips the assembly).
        metric: the chain pseudo-inverse metric, ``"mechanism"`` (default, invariant) or
            ``"world_origin"`` (the paper's literal form, which depends on where the robot sits;
            see :mod:`spm_vib.mechanism.kinematics`).

    Raises:
        AssemblyError: the pose cannot be assembled.
        UnstableModelError: the wrenches leave a platform motion without stiffness (the
            message names the motion and whether the wrench set or the pose is at fault).
    """
    check_mechanism(mechanism)
    _checked_arguments(gravity, constraint_stiffness_scale, rows)
    if configuration is not None:
        assembly = AssemblyStack.of(mechanism, [configuration])
    else:
        assembly = assemble_stack(mechanism, [mechanism.spec.home_pose if pose is None else pose], initial_q)
    return vibration_model_stack(mechanism, assembly, rows=rows, gravity=gravity, constraint_stiffness_scale=constraint_stiffness_scale, metric=metric).at(0)


def _spec_wrench_parameters(mechanism: Mechanism) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Per wrench (m,), as the spec gives them: whether it is an actuation wrench, its stiffness,
    damping and clearance."""
    specs = [w.spec for w in mechanism.wrenches]
    is_actuation = np.array([s.kind == "actuation" for s in specs], dtype=bool)
    return is_actuation, np.array([s.stiffness for s in specs]), np.array([s.damping for s in specs]), np.array([s.clearance for s in specs])


_wrench_parameters = per_mechanism(_spec_wrench_parameters)


def _checked_arguments(gravity: bool | np.ndarray, constraint_stiffness_scale: float, rows: Rows) -> np.ndarray:
    """Gravity (3,) as an array (``True``: :data:`GRAVITY`, ``False``: zero), after checking it
    and the other whole-model arguments.

    Raises:
        InvalidArgumentError: gravity not a bool nor three finite numbers, or above
            :data:`MAX_GRAVITY`; a stiffness scale that is not a finite positive number; unknown rows.
    """
    if isinstance(gravity, (bool, np.bool_)):
        gravity = GRAVITY.copy() if gravity else np.zeros(3)
    try:
        gravity = np.asarray(gravity, dtype=float)
    except (TypeError, ValueError):
        raise InvalidArgumentError(
            f"gravity must be True, False or three finite numbers (m/s^2), got {shown(gravity)}", field="gravity", value=gravity
        ) from None
    if gravity.shape != (3,) or not np.all(np.isfinite(gravity)):
        raise InvalidArgumentError(f"gravity must be True, False or three finite numbers (m/s^2), got {shown(gravity)}", field="gravity", value=gravity)
    size = math.hypot(*gravity.tolist())  # |g|, without overflow
    if size > MAX_GRAVITY:
        raise InvalidArgumentError(f"gravity of {size:.3g} m/s^2 is implausible (at most {MAX_GRAVITY:g} m/s^2, 100 g)")
    finite_number("constraint_stiffness_scale", constraint_stiffness_scale, minimum=MIN_STIFFNESS_SCALE, maximum=MAX_STIFFNESS_SCALE)
    check_choice("rows", rows, ROW_KINDS)
    return gravity


def vibration_model_stack(
    mechanism: Mechanism,
    assembly: AssemblyStack,
    rows: Rows = "paper",
    gravity: bool | np.ndarray = GRAVITY,
    constraint_stiffness_scale: float = 1.0,
    metric: Metric = "mechanism",
) -> ModelStack:
    """The overall vibration model at every assembled pose of ``assembly``, all at once:
    what :func:`vibration_model` forms at one pose (its arguments), as array operations over the
    poses. A pose that fails keeps the error :func:`vibration_model` raises there.

    Raises:
        InvalidArgumentError: gravity or the stiffness scale out of range (for the whole stack).
    """
    gravity = _checked_arguments(gravity, constraint_stiffness_scale, rows)
    if assembly.mechanism is not mechanism:
        raise InvalidArgumentError(f"the assembly is of {assembly.mechanism.name!r}, not of {mechanism.name!r} (the mechanism the model is asked of)")
    n = len(assembly.failures)
    done = np.flatnonzero(assembly.ok)
    m = len(mechanism.wrenches)
    kinematics = None
    failures_done: tuple[SpmVibError | None, ...] = ()
    J_done, M_done, G_done = np.zeros((0, m, 6)), np.zeros((0, 6, 6)), np.zeros((0, 6))
    if done.size:
        tree = tree_kinematics(mechanism)
        placements = tree.placements(assembly.q[done])
        kinematics = kinematics_stack(mechanism, placements, tree.joint_screws(placements), metric, configurations=assembly.configurations(done.tolist()))
        J_done, failures_done = deformation_jacobians(kinematics, rows)
        failures_done = stiffness_failures(kinematics, J_done, failures_done)
        M_done, G_done = mass_matrix(kinematics), gravity_vector(kinematics, gravity)
    is_actuation, stiffness, damping, clearance = _wrench_parameters(mechanism)
    stiffness = stiffness * np.where(is_actuation, 1.0, constraint_stiffness_scale)
    is_actuation, damping, clearance = is_actuation.copy(), damping.copy(), clearance.copy()  # the model's own, not the cache's

    def spread(values: np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
        full = np.full((n,) + shape, np.nan)
        full[done] = values
        return full

    J = spread(J_done, (m, 6))
    failures: list[SpmVibError | None] = list(assembly.failures)
    for k, pose in enumerate(done):
        failures[pose] = failures_done[k]
    index = np.full(n, -1)
    index[done] = np.arange(done.size)
    for i in range(n):
        if failures[i] is not None:
            J[i] = np.nan
    return ModelStack(
        mechanism=mechanism,
        assembly=assembly,
        kinematics=kinematics,
        kinematics_index=index,
        rows=rows,
        metric=metric,
        M=spread(M_done, (6, 6)),
        K=_spring_matrix(J, stiffness),
        C=_spring_matrix(J, damping),
        gravity_force=spread(G_done, (6,)),
        clearance_force=np.einsum("nmi,m->ni", J, stiffness * clearance),
        J=J,
        stiffness=stiffness,
        damping=damping,
        clearance=clearance,
        is_actuation=is_actuation,
        gravity=gravity,
        failures=tuple(failures),
    )
