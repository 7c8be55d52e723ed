"""Natural frequencies, mode shapes and damped modes of ``M x'' + C x' + K x = F`` (Eq. 39-41).

Mode shapes are the columns of ``Phi``; their scaling is declared by ``normalisation``:
``"unit"`` (unit 2-norm columns, the default) or ``"mass"`` (``Phi^T M Phi = I``). Each column's
sign is fixed so that its largest-magnitude entry is positive.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.linalg.lapack
from scipy.optimize import linear_sum_assignment

from ..errors import ModelError, UnstableModelError, check_choice
from ..finite import require_finite
from ..options import NORMALISATIONS, Normalisation

__all__ = ["NORMALISATIONS", "REPEATED_TOLERANCE", "DampedModes", "Modes", "canonical_repeated_basis", "damped_modes", "orient_columns", "undamped_modes"]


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


def _generalised_eigh(K: np.ndarray, M: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``K u = w^2 M u`` by LAPACK's ``dsygvd``: the routine ``scipy.linalg.eigh(K, M)`` calls,
    without its argument checks (the same numbers, bit for bit)."""
    K, M = np.asarray(K, dtype=float), np.asarray(M, dtype=float)
    if K.shape != M.shape or not (np.all(np.isfinite(K)) and np.all(np.isfinite(M))):
        return scipy.linalg.eigh(K, M)  # its errors for bad input
    eigenvalues, shapes, info = _DSYGVD(K, M, itype=1, jobz="V", uplo="L")
    if info != 0:
        return scipy.linalg.eigh(K, M)  # its error (M not positive definite, no convergence)
    return eigenvalues, shapes


_DSYGVD = scipy.linalg.lapack.dsygvd


def undamped_modes(M: np.ndarray, K: np.ndarray, C: np.ndarray, normalisation: Normalisation = "unit", platform_map: np.ndarray | None = None) -> Modes:
    """Solve ``K u = w^2 M u``; repeated eigenspaces get the basis of :func:`canonical_repeated_basis`.

    Args:
        platform_map: the model's ``basis`` (6 x n, platform motion of each coordinate), used
            to fix the basis of repeated eigenspaces; default the identity.

    Raises:
        UnstableModelError: ``K`` is not positive definite on the coordinates (a motion with
            no stiffness), naming the weakest direction.
    """
    check_choice("normalisation", normalisation, NORMALISATIONS)
    for label, matrix, source in (("M", M, "the URDF's masses and inertias"), ("K", K, "the wrenches' stiffness"), ("C", C, "the wrenches' damping")):
        require_finite(f"the matrix {label}", matrix, source)
    try:
        eigenvalues, shapes = _generalised_eigh(K, M)
    except np.linalg.LinAlgError:
        smallest = float(np.linalg.eigvalsh(0.5 * (M + M.T))[0])
        raise ModelError(
            f"the mass matrix is not positive definite (smallest eigenvalue {smallest:.3g}): a motion of the model moves no mass, "
            "or the inertias are not physical"
        ) from None
    scale = max(1.0, float(np.max(np.abs(eigenvalues))))
    if eigenvalues[0] <= 1e-12 * scale:
        raise UnstableModelError(
            f"the stiffness matrix leaves a motion without stiffness (K u = {eigenvalues[0]:.3g} M u along "
            f"u = {np.array2string(shapes[:, 0] / np.linalg.norm(shapes[:, 0]), precision=3)}); the pose is singular"
        )
    n = M.shape[0]
    rows = np.vstack([np.eye(n) if platform_map is None else platform_map, np.eye(n)])
    shapes = canonical_repeated_basis(eigenvalues, shapes, rows)
    modal_C = shapes.T @ C @ shapes
    diagonal = np.linalg.norm(np.diag(modal_C))
    coupling = float(np.linalg.norm(modal_C - np.diag(np.diag(modal_C))) / diagonal) if diagonal > 0 else 0.0
    if normalisation == "unit":
        shapes = shapes / np.linalg.norm(shapes, axis=0)
    shapes = orient_columns(shapes)
    result = Modes(
        omega=np.sqrt(eigenvalues),
        shapes=shapes,
        normalisation=normalisation,
        modal_mass=np.einsum("ij,ik,kj->j", shapes, M, shapes),
        modal_stiffness=np.einsum("ij,ik,kj->j", shapes, K, shapes),
        modal_damping=np.einsum("ij,ik,kj->j", shapes, C, shapes),
        damping_coupling=coupling,
    )
    for name in ("omega", "shapes", "modal_mass", "modal_stiffness", "modal_damping", "damping_coupling"):
        require_finite(f"the undamped modes ({name})", getattr(result, name), "the mass, stiffness and damping of the robot (URDF inertias, spec wrenches)")
    return result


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
        assigned: dict[int, list[complex]] = {int(m): [] for m in free_modes}
        for r, slot in zip(slot_index, real_index):
            assigned[int(slots[slot])].append(eigenvalues[real[r]].real)
        for mode, values in assigned.items():
            pairs[mode] = sorted(values)
    product = np.real(pairs[:, 0] * pairs[:, 1])
    omega_n = np.sqrt(product)
    zeta = -np.real(pairs.sum(axis=1)) / (2.0 * omega_n)
    overdamped = np.all(np.abs(pairs.imag) == 0.0, axis=1)
    omega_d = np.abs(pairs.imag).max(axis=1)
    for name, values in (("omega_n", omega_n), ("damping_ratio", zeta), ("omega_d", omega_d), ("eigenvalues", pairs)):
        require_finite(f"the damped modes ({name})", values, "the damping and stiffness of the spec's wrenches")
    return DampedModes(omega_n=omega_n, damping_ratio=zeta, omega_d=omega_d, eigenvalues=pairs, overdamped=overdamped)
