"""Natural frequencies, mode shapes and damped modes of ``M x'' + C x' + K x = F`` (Eq. 39-41).

The undamped modes are solved for a stack of poses at once (:func:`undamped_modes_stack`,
batched linear algebra, each pose's failure kept as its error); one pose
(:func:`undamped_modes`) is a stack of one. Mode shapes are the columns of ``Phi``; their
scaling is declared by ``normalisation``:
``"unit"`` (unit 2-norm columns, the default) or ``"mass"`` (``Phi^T M Phi = I``). Each column's
sign is fixed so that its largest-magnitude entry is positive.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from ..base.errors import InvalidArgumentError, ModelError, SpmVibError, UnstableModelError, check_choice
from ..base.finite import require_finite
from ..base.options import NORMALISATIONS, Normalisation
from ..numerics.stacked_linalg import lower_inverse, symmetric_eigen

__all__ = [
    "NORMALISATIONS",
    "REPEATED_TOLERANCE",
    "DampedModes",
    "Modes",
    "ModesStack",
    "canonical_repeated_basis",
    "damped_modes",
    "orient_columns",
    "raised_error",
    "undamped_modes",
    "undamped_modes_stack",
]


@dataclass(frozen=True)
class Modes:
    """Undamped modes, ascending.

    Attributes:
        omega: natural frequencies (rad/s).
        shapes: ``Phi``, one mode per column.
        normalisation: ``"unit"`` or ``"mass"``.
        modal_mass, modal_stiffness, modal_damping: diagonals of ``Phi^T M Phi``,
            ``Phi^T K Phi``, ``Phi^T C Phi``.
        damping_coupling: ``||offdiag(Phi^T C Phi)||_F / ||diag(Phi^T C Phi)||`` (0 when ``C``
            is diagonalised by the modes, as for proportional damping), mass-normalised ``Phi``.
    """

    omega: np.ndarray
    shapes: np.ndarray
    normalisation: Normalisation
    modal_mass: np.ndarray
    modal_stiffness: np.ndarray
    modal_damping: np.ndarray
    damping_coupling: float

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Natural frequencies (Hz)."""
        return self.omega / (2.0 * np.pi)


@dataclass(frozen=True)
class DampedModes:
    """Exact damped modes from the state-space eigenproblem, aligned with the undamped modes.

    Attributes:
        omega_n: undamped natural frequency of each damped mode (rad/s), ``sqrt(l1 l2)``.
        damping_ratio: ``zeta`` (>= 1 for a critically or over-damped mode).
        omega_d: damped frequency (rad/s); 0 for an over-damped mode.
        eigenvalues: the two state-space eigenvalues of each mode (1/s), shape (n, 2).
        overdamped: True where both eigenvalues are real.
    """

    omega_n: np.ndarray
    damping_ratio: np.ndarray
    omega_d: np.ndarray
    eigenvalues: np.ndarray
    overdamped: np.ndarray

    @property
    def damped_frequencies_hz(self) -> np.ndarray:
        return self.omega_d / (2.0 * np.pi)


def orient_columns(shapes: np.ndarray) -> np.ndarray:
    """Flip each column (of a matrix or a stack of them) so its largest-magnitude entry is positive."""
    largest = np.take_along_axis(shapes, np.argmax(np.abs(shapes), axis=-2)[..., None, :], axis=-2)
    return shapes * np.sign(largest)


#: Natural frequencies closer than this (relative, on ``w^2``) form one repeated eigenspace.
REPEATED_TOLERANCE = 1e-6


def canonical_repeated_basis(eigenvalues: np.ndarray, shapes: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """Fix the basis of every repeated eigenspace (mass-normalised ``shapes``, one mode per column).

    Any M-orthonormal basis of a repeated eigenspace is a valid set of modes, and the solver's
    choice follows round-off, so the VRI (which depends on the basis) would too. Here each
    cluster of c modes is turned (orthogonally, so still M-orthonormal) so that on the first c
    independent rows of ``rows @ shapes`` taken in order (``rows`` puts the platform
    coordinates first) it is lower triangular: only the cluster's first mode moves the first
    pivot coordinate, only the first two move the second, and so on. The rule depends only on
    the coordinates, so the same robot moved or turned in the world gets the same modes.
    """
    shapes = shapes.copy()
    start = 0
    while start < eigenvalues.size:
        end = start + 1
        while end < eigenvalues.size and eigenvalues[end] - eigenvalues[start] <= REPEATED_TOLERANCE * abs(eigenvalues[end]):
            end += 1
        if end - start > 1:
            cluster = shapes[:, start:end]
            projected = rows @ cluster
            pivots: list[int] = []
            scale = np.max(np.linalg.norm(projected, axis=1))
            for i in range(projected.shape[0]):
                trial = projected[pivots + [i]]
                if np.linalg.svd(trial, compute_uv=False)[-1] > 1e-6 * scale:
                    pivots.append(i)
                if len(pivots) == end - start:
                    break
            Q, _ = np.linalg.qr(projected[pivots].T)
            shapes[:, start:end] = cluster @ Q
        start = end
    return shapes


@dataclass(frozen=True)
class ModesStack:
    """Undamped modes of a stack of ``N`` poses (Eq. 39-41), ascending per pose.

    Attributes:
        omega: natural frequencies (N, n), rad/s.
        shapes: ``Phi`` per pose (N, n, n), one mode per column.
        normalisation: ``"unit"`` or ``"mass"``.
        modal_mass, modal_stiffness, modal_damping: diagonals of ``Phi^T M Phi`` (kg, kg m^2),
            ``Phi^T K Phi`` (N/m, N m/rad), ``Phi^T C Phi`` (N s/m, N m s/rad), (N, n).
        damping_coupling: per pose (N,), as :attr:`Modes.damping_coupling`.
        failures: per pose, ``None`` or the error (not raised) that :func:`undamped_modes`
            raises for that pose alone; every entry of a failed pose is NaN.
    """

    omega: np.ndarray
    shapes: np.ndarray
    normalisation: Normalisation
    modal_mass: np.ndarray
    modal_stiffness: np.ndarray
    modal_damping: np.ndarray
    damping_coupling: np.ndarray
    failures: tuple[SpmVibError | None, ...]

    def __len__(self) -> int:
        return len(self.failures)

    @property
    def ok(self) -> np.ndarray:
        """True (N,) for the poses whose modes were solved."""
        return np.array([failure is None for failure in self.failures], dtype=bool)

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Natural frequencies (N, n), Hz."""
        return self.omega / (2.0 * np.pi)

    def pose(self, index: int) -> Modes:
        """The modes of pose ``index``.

        Raises:
            SpmVibError: the pose's failure (see :attr:`failures`).
        """
        failure = self.failures[index]
        if failure is not None:
            raise failure.with_traceback(None)
        return Modes(
            omega=self.omega[index],
            shapes=self.shapes[index],
            normalisation=self.normalisation,
            modal_mass=self.modal_mass[index],
            modal_stiffness=self.modal_stiffness[index],
            modal_damping=self.modal_damping[index],
            damping_coupling=float(self.damping_coupling[index]),
        )

    @classmethod
    def of(cls, modes: Sequence[Modes]) -> ModesStack:
        """The stack of already solved modes (of one normalisation), none failed."""
        normalisations = {m.normalisation for m in modes}
        if len(normalisations) != 1:
            raise InvalidArgumentError(f"a stack of modes needs one normalisation, got {sorted(normalisations) or 'no modes'}")
        return cls(
            omega=np.stack([m.omega for m in modes]),
            shapes=np.stack([m.shapes for m in modes]),
            normalisation=modes[0].normalisation,
            modal_mass=np.stack([m.modal_mass for m in modes]),
            modal_stiffness=np.stack([m.modal_stiffness for m in modes]),
            modal_damping=np.stack([m.modal_damping for m in modes]),
            damping_coupling=np.array([m.damping_coupling for m in modes], dtype=float),
            failures=(None,) * len(modes),
        )


def raised_error(check: Callable[..., object], *args: object) -> SpmVibError | None:
    """The error ``check(*args)`` raises, or ``None``."""
    try:
        check(*args)
    except SpmVibError as error:
        return error
    return None


def _inverse_cholesky(M: np.ndarray, failures: list[SpmVibError | None]) -> np.ndarray:
    """``L^-1`` (N, n, n) with ``M = L L^T`` (read from the lower triangles); a pose whose ``M``
    is not positive definite gets its :class:`ModelError` in ``failures``, and the identity."""
    eye = np.eye(M.shape[-1])
    try:
        L = np.linalg.cholesky(M)
    except np.linalg.LinAlgError:  # some pose's M is not positive definite: find which, one by one
        L = np.empty_like(M)
        for i, matrix in enumerate(M):
            try:
                L[i] = np.linalg.cholesky(matrix)
            except np.linalg.LinAlgError:
                smallest = float(np.linalg.eigvalsh(0.5 * (matrix + matrix.T))[0])
                failures[i] = ModelError(
                    f"the mass matrix is not positive definite (smallest eigenvalue {smallest:.3g}): a motion of the model moves no mass, "
                    "or the inertias are not physical"
                )
                L[i] = eye
    return lower_inverse(L)


def _repeated(eigenvalues: np.ndarray) -> np.ndarray:
    """True (N,) for the poses with a repeated eigenspace in the sense of :func:`canonical_repeated_basis`
    (two neighbouring ``w^2`` within :data:`REPEATED_TOLERANCE`)."""
    return np.any(np.diff(eigenvalues, axis=-1) <= REPEATED_TOLERANCE * np.abs(eigenvalues[..., 1:]), axis=-1)


_MODES_SOURCE = "the mass, stiffness and damping of the robot (URDF inertias, spec wrenches)"


def undamped_modes_stack(
    M: np.ndarray, K: np.ndarray, C: np.ndarray, normalisation: Normalisation = "unit", platform_map: np.ndarray | None = None
) -> ModesStack:
    """Solve ``K u = w^2 M u`` (Eq. 39-41) for each of ``N`` poses; a pose that fails gets NaN and its error.

    ``M = L L^T`` (Cholesky), ``A = L^-1 K L^-T`` is symmetric with the eigenvalues ``w^2`` and
    the eigenvectors ``v``, and ``u = L^-T v`` are the mass-normalised modes, all batched over
    the stack (``L^-1`` by :func:`~spm_vib.numerics.stacked_linalg.lower_inverse`, ``w^2`` and ``v`` by
    the Jacobi solver :func:`~spm_vib.numerics.stacked_linalg.symmetric_eigen`). Repeated eigenspaces get the basis of :func:`canonical_repeated_basis`, then the
    columns are scaled (``normalisation``) and oriented (:func:`orient_columns`). ``M``, ``K``
    and ``C`` are symmetric (``M`` is read from its lower triangle).

    Args:
        M, K, C: mass (kg, kg m^2), stiffness (N/m, N m/rad) and damping (N s/m, N m s/rad)
            matrices, (N, n, n).
        platform_map: the model's ``basis`` (6 x n, or N x 6 x n: the platform motion of each
            coordinate), used to fix the basis of repeated eigenspaces; default the identity.

    Returns:
        the modes; ``failures[i]`` is the error of pose ``i``, in the order the checks run:
        :class:`~spm_vib.base.errors.NonFiniteResultError` for a non-finite ``M``, ``K`` or ``C``
        (then for non-finite modes), :class:`~spm_vib.base.errors.ModelError` for an ``M`` that is
        not positive definite, :class:`~spm_vib.base.errors.UnstableModelError` for a ``K`` that
        leaves a motion without stiffness (naming it, oriented as the modes are).

    Raises:
        InvalidArgumentError: ``normalisation`` unknown, or the matrices not one stack of square matrices.
    """
    check_choice("normalisation", normalisation, NORMALISATIONS)
    M, K, C = (np.asarray(matrix, dtype=float) for matrix in (M, K, C))
    if M.ndim != 3 or M.shape[1] != M.shape[2] or K.shape != M.shape or C.shape != M.shape:
        raise InvalidArgumentError(f"M, K and C must be stacks of square matrices of one shape (N, n, n), got {M.shape}, {K.shape} and {C.shape}")
    N, n = M.shape[:2]
    failures: list[SpmVibError | None] = [None] * N
    inputs = (("M", M, "the URDF's masses and inertias"), ("K", K, "the wrenches' stiffness"), ("C", C, "the wrenches' damping"))
    finite = [np.isfinite(matrix).all(axis=(1, 2)) for _, matrix, _ in inputs]
    if not np.all(finite):
        for (label, matrix, source), ok in zip(inputs, finite):
            for i in np.flatnonzero(~ok):
                failures[i] = failures[i] or raised_error(require_finite, f"the matrix {label}", matrix[i], source)
        bad = ~np.logical_and.reduce(finite)
        M, K, C = (np.where(bad[:, None, None], np.eye(n), matrix) for matrix in (M, K, C))  # solved, then NaN
    L_inv = _inverse_cholesky(M, failures)
    with np.errstate(over="ignore", invalid="ignore"):  # an overflow is a failure of its pose, reported below
        A = L_inv @ K @ np.swapaxes(L_inv, 1, 2)
    solvable = np.array([failure is None for failure in failures]) & np.isfinite(A).all(axis=(1, 2))
    A[~solvable] = np.eye(n)
    eigenvalues, vectors, _ = symmetric_eigen(A)  # NaN where not converged: reported below as non-finite modes
    shapes = np.swapaxes(L_inv, 1, 2) @ vectors  # mass-normalised: Phi^T M Phi = I
    eigenvalues[~solvable] = np.nan  # failed, or A overflowed: the modes are not finite (reported below)
    scale = np.maximum(1.0, np.max(np.abs(eigenvalues), axis=1))
    for i in np.flatnonzero(solvable & (eigenvalues[:, 0] <= 1e-12 * scale)):
        direction = orient_columns(shapes[i, :, :1] / np.linalg.norm(shapes[i, :, 0]))[:, 0]
        failures[i] = UnstableModelError(
            f"the stiffness matrix leaves a motion without stiffness (K u = {eigenvalues[i, 0]:.3g} M u along "
            f"u = {np.array2string(direction, precision=3)}); the pose is singular"
        )
        eigenvalues[i] = np.nan
    shapes[np.isnan(eigenvalues[:, 0])] = np.nan
    for i in np.flatnonzero(_repeated(eigenvalues)):
        platform = np.eye(n) if platform_map is None else np.asarray(platform_map, dtype=float)
        rows = np.vstack([platform if platform.ndim == 2 else platform[i], np.eye(n)])
        shapes[i] = canonical_repeated_basis(eigenvalues[i], shapes[i], rows)
    modal_C = np.swapaxes(shapes, 1, 2) @ C @ shapes
    diagonal = np.linalg.norm(np.diagonal(modal_C, axis1=1, axis2=2), axis=1)
    off_diagonal = np.linalg.norm(modal_C * (1.0 - np.eye(n)), axis=(1, 2))
    coupling = np.where(diagonal > 0, off_diagonal / np.where(diagonal > 0, diagonal, 1.0), 0.0)
    if normalisation == "unit":
        shapes = shapes / np.linalg.norm(shapes, axis=1, keepdims=True)
    shapes = orient_columns(shapes)
    fields = {
        "omega": np.sqrt(eigenvalues),
        "shapes": shapes,
        "modal_mass": np.sum(shapes * (M @ shapes), axis=1),
        "modal_stiffness": np.sum(shapes * (K @ shapes), axis=1),
        "modal_damping": np.sum(shapes * (C @ shapes), axis=1),
        "damping_coupling": coupling,
    }
    failed = np.array([failure is not None for failure in failures])
    finite = [np.isfinite(values.reshape(N, -1)).all(axis=1) for values in fields.values()]
    if not np.all(failed | np.logical_and.reduce(finite)):
        for (name, values), ok in zip(fields.items(), finite):
            for i in np.flatnonzero(~failed & ~ok):
                failures[i] = failures[i] or raised_error(require_finite, f"the undamped modes ({name})", values[i], _MODES_SOURCE)
        failed = np.array([failure is not None for failure in failures])
    for values in fields.values():
        values[failed] = np.nan
    return ModesStack(normalisation=normalisation, failures=tuple(failures), **fields)


def undamped_modes(M: np.ndarray, K: np.ndarray, C: np.ndarray, normalisation: Normalisation = "unit", platform_map: np.ndarray | None = None) -> Modes:
    """Solve ``K u = w^2 M u`` (Eq. 39-41) for one pose: :func:`undamped_modes_stack` of a stack of one.

    Args:
        M, K, C: mass (kg, kg m^2), stiffness (N/m, N m/rad), damping (N s/m, N m s/rad), n x n.
        platform_map: the model's ``basis`` (6 x n, platform motion of each coordinate), used
            to fix the basis of repeated eigenspaces; default the identity.

    Raises:
        NonFiniteResultError: ``M``, ``K`` or ``C`` (or the modes) not finite.
        ModelError: ``M`` is not positive definite, naming its smallest eigenvalue.
        UnstableModelError: ``K`` is not positive definite on the coordinates (a motion with
            no stiffness), naming the weakest direction.
    """
    stack = undamped_modes_stack(
        np.asarray(M, dtype=float)[None], np.asarray(K, dtype=float)[None], np.asarray(C, dtype=float)[None], normalisation, platform_map
    )
    return stack.pose(0)


def damped_modes(M: np.ndarray, K: np.ndarray, C: np.ndarray, modes: Modes) -> DampedModes:
    """Eigenvalues of ``[[0, I], [-M^-1 K, -M^-1 C]]``, two per undamped mode.

    A complex pair ``-zeta w_n +- i w_d`` is one under-damped mode; two real eigenvalues are one
    critically or over-damped mode. The complex pairs are matched to the undamped modes first,
    then the real eigenvalues to the remaining modes, two each; both matchings maximise the
    total projection of the eigenvectors' displacement parts on the modes (mass metric), by an
    optimal assignment.
    """
    n = M.shape[0]
    state = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    eigenvalues, vectors = np.linalg.eig(state)
    phi = modes.shapes / np.sqrt(modes.modal_mass)  # mass-normalised
    affinity = np.abs(phi.T @ M @ vectors[:n]) / np.linalg.norm(vectors[:n], axis=0)  # (modes, eigenvalues)
    is_real = np.abs(eigenvalues.imag) <= 1e-9 * np.abs(eigenvalues)
    upper = np.flatnonzero(~is_real & (eigenvalues.imag > 0))  # one of each conjugate pair
    real = np.flatnonzero(is_real)
    pairs = np.zeros((n, 2), dtype=complex)
    free_modes = np.arange(n)
    if upper.size:
        mode_index, pair_index = linear_sum_assignment(-affinity[:, upper])
        for mode, k in zip(mode_index, pair_index):
            pairs[mode] = [np.conj(eigenvalues[upper[k]]), eigenvalues[upper[k]]]
        free_modes = np.setdiff1d(free_modes, mode_index)
    if real.size != 2 * free_modes.size:
        raise ModelError(f"the damped eigenproblem has {real.size} real eigenvalues for {free_modes.size} non-oscillating modes")
    if real.size:
        slots = np.repeat(free_modes, 2)
        slot_index, real_index = linear_sum_assignment(-affinity[np.ix_(slots, real)].T)
        assigned: dict[int, list[float]] = {int(m): [] for m in free_modes}
        for r, slot in zip(slot_index, real_index):
            assigned[int(slots[slot])].append(eigenvalues[real[r]].real)
        for mode, reals in assigned.items():
            pairs[mode] = sorted(reals)
    product = np.real(pairs[:, 0] * pairs[:, 1])
    omega_n = np.sqrt(product)
    zeta = -np.real(pairs.sum(axis=1)) / (2.0 * omega_n)
    overdamped = np.all(np.abs(pairs.imag) == 0.0, axis=1)
    omega_d = np.abs(pairs.imag).max(axis=1)
    for name, values in (("omega_n", omega_n), ("damping_ratio", zeta), ("omega_d", omega_d), ("eigenvalues", pairs)):
        require_finite(f"the damped modes ({name})", values, "the damping and stiffness of the spec's wrenches")
    return DampedModes(omega_n=omega_n, damping_ratio=zeta, omega_d=omega_d, eigenvalues=pairs, overdamped=overdamped)
