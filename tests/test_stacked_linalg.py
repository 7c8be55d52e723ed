"""The compiled stacked eigen-solver, inverse and triangular inverse of spm_vib.numerics.stacked_linalg.

References, independent of ``spm_vib``: ``scipy.linalg.eigh`` per matrix (LAPACK),
``numpy.linalg.inv`` and ``scipy.linalg.solve_triangular``, and the defining identities ``A V = V diag(w)``,
``V^T V = I``, ``L^-1 L = I``. Tolerances are stated in units of the float64 round-off ``EPS``
times the size and the norm: LAPACK's own accuracy, which the Jacobi sweeps' stopping rule
(``||offdiag||_F <= EPS ||A||_F``) is meant to reach. Where an answer is exact (diagonal input,
the zero matrix, power-of-two scalings, a matrix alone or in a stack) it is compared bit for bit.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from spm_vib.base.errors import InvalidArgumentError
from spm_vib.numerics.stacked_linalg import JACOBI_MAX_SWEEPS, inverses, lower_inverse, symmetric_eigen

EPS = np.finfo(float).eps


def _symmetric(rng: np.random.Generator, N: int, n: int) -> np.ndarray:
    A = rng.normal(size=(N, n, n))
    return 0.5 * (A + np.swapaxes(A, 1, 2))


def _with_spectrum(rng: np.random.Generator, values: list[float]) -> tuple[np.ndarray, np.ndarray]:
    """``Q diag(values) Q^T`` (symmetrised) and the random orthogonal ``Q``."""
    Q = np.linalg.qr(rng.normal(size=(len(values), len(values))))[0]
    A = Q @ np.diag(values) @ Q.T
    return 0.5 * (A + A.T), Q


def _check_identities(A: np.ndarray, w: np.ndarray, V: np.ndarray, factor: float = 20.0) -> None:
    """Per matrix: ``w`` ascending and within ``factor n EPS ||A||_F`` of scipy's eigenvalues;
    ``||A V - V diag(w)||_max`` and ``||V^T V - I||_max`` within ``factor n EPS`` (times ``||A||_F``)."""
    n = A.shape[-1]
    for matrix, values, vectors in zip(A, w, V):
        norm = np.linalg.norm(matrix)
        tolerance = factor * n * EPS
        assert np.all(np.diff(values) >= 0.0)
        np.testing.assert_allclose(values, scipy.linalg.eigh(matrix, eigvals_only=True), rtol=0, atol=tolerance * norm)
        assert np.max(np.abs(matrix @ vectors - vectors * values), initial=0.0) <= tolerance * norm
        assert np.max(np.abs(vectors.T @ vectors - np.eye(n)), initial=0.0) <= tolerance


@pytest.mark.parametrize("n", [1, 2, 3, 4, 5, 6, 7, 9, 12, 20])
def test_random_symmetric_matrices_match_scipy_and_the_identities(n):
    """Seeded random symmetric stacks (N = 150: more than two of the kernel's 64-matrix blocks,
    the last one partial): eigenvalues against ``scipy.linalg.eigh`` and the identities, to
    ``20 n EPS ||A||_F``; every matrix converged."""
    A = _symmetric(np.random.default_rng(100 + n), 150, n)
    w, V, converged = symmetric_eigen(A)
    assert w.shape == (150, n) and V.shape == (150, n, n) and converged.all()
    _check_identities(A, w, V)


def test_eigenvectors_of_distinct_eigenvalues_are_scipys_up_to_sign():
    """Spectrum 1..6 (gaps 1, so an eigenvector is determined to ``EPS ||A|| / gap``): each column
    equals scipy's eigenvector times +-1 to ``100 EPS``."""
    rng = np.random.default_rng(3)
    for _ in range(20):
        A, _ = _with_spectrum(rng, [6.0, 1.0, 4.0, 2.0, 5.0, 3.0])
        w, V, _ = symmetric_eigen(A[None])
        reference = scipy.linalg.eigh(A)[1]
        signs = np.sign(np.sum(V[0] * reference, axis=0))
        np.testing.assert_allclose(V[0], reference * signs, rtol=0, atol=100 * EPS)
        np.testing.assert_allclose(w[0], np.arange(1.0, 7.0), rtol=0, atol=100 * EPS)


@pytest.mark.parametrize(
    "values", [[1.0, 1.0, 2.0, 3.0, 3.0, 3.0], [2.0, 2.0, 2.0, 2.0, 2.0, 7.0], [-1.0, 0.0, 0.0, 1.0, 1.0], [5.0, 5.0, 5.0, 5.0, 5.0, 5.0, 5.0]]
)
def test_repeated_eigenvalues_give_an_orthonormal_basis_of_each_eigenspace(values):
    """``Q diag(values) Q^T`` with repeated values: the eigenvalues are ``values`` sorted (to
    ``20 n EPS ||A||_F``), the identities hold, and each cluster's columns span the eigenspace:
    ``V_c V_c^T = Q_c Q_c^T`` (the projector, basis-free) to ``1e3 EPS``."""
    rng = np.random.default_rng(len(values) + int(sum(values)))
    A, Q = _with_spectrum(rng, values)
    w, V, converged = symmetric_eigen(A[None])
    assert converged[0]
    _check_identities(A[None], w, V)
    np.testing.assert_allclose(w[0], np.sort(values), rtol=0, atol=20 * len(values) * EPS * np.linalg.norm(A))
    for value in set(values):
        cluster, exact = V[0][:, np.isclose(np.sort(values), value)], Q[:, np.isclose(values, value)]
        np.testing.assert_allclose(cluster @ cluster.T, exact @ exact.T, rtol=0, atol=1e3 * EPS)


def test_diagonal_input_is_returned_sorted_exactly():
    """An already diagonal matrix needs no rotation: ``w`` is its diagonal sorted ascending and
    ``V`` the matching permutation, bit for bit; equal entries keep their order (stable)."""
    diagonal = np.array([3.0, -1.0, 2.0, -1.0, 0.0, 2.5])
    w, V, converged = symmetric_eigen(np.diag(diagonal)[None])
    order = np.argsort(diagonal, kind="stable")
    assert converged[0]
    np.testing.assert_array_equal(w[0], diagonal[order])
    np.testing.assert_array_equal(V[0], np.eye(6)[:, order])


def test_zero_matrix_and_empty_stack():
    """The zero matrix: ``w = 0`` and ``V = I`` exactly. An empty stack gives empty results."""
    w, V, converged = symmetric_eigen(np.zeros((2, 4, 4)))
    np.testing.assert_array_equal(w, np.zeros((2, 4)))
    np.testing.assert_array_equal(V, np.broadcast_to(np.eye(4), (2, 4, 4)))
    assert converged.all()
    w, V, converged = symmetric_eigen(np.zeros((0, 6, 6)))
    assert w.shape == (0, 6) and V.shape == (0, 6, 6) and converged.shape == (0,)


@pytest.mark.parametrize("scale", [1e-300, 1e-150, 1e150, 1e300])
def test_huge_and_tiny_scales(scale):
    """``scale A`` for a random symmetric ``A`` of norm ~ 2: the squares of the entries of
    ``1e300 A`` overflow and those of ``1e-300 A`` underflow, so the solver must scale first.
    Eigenvalues are ``scale`` times those of ``A`` from scipy to ``20 n EPS ||scale A||_F``, the
    identities hold (checked on ``A`` with the vectors found for ``scale A``), and a power-of-two
    scale changes nothing but the eigenvalues' exponent (bit for bit)."""
    A = _symmetric(np.random.default_rng(11), 10, 6)
    w, V, converged = symmetric_eigen(scale * A)
    assert converged.all()
    for matrix, values in zip(A, w):
        reference = scale * scipy.linalg.eigh(matrix, eigvals_only=True)
        np.testing.assert_allclose(values, reference, rtol=0, atol=20 * 6 * EPS * scale * np.linalg.norm(matrix))
    _check_identities(A, w / scale, V)
    exponent = int(np.round(np.log2(scale)))
    w2, V2, _ = symmetric_eigen(np.ldexp(A, exponent))
    w1, V1, _ = symmetric_eigen(A)
    np.testing.assert_array_equal(w2, np.ldexp(w1, exponent))
    np.testing.assert_array_equal(V2, V1)


def test_only_the_lower_triangle_is_read():
    """As ``np.linalg.eigh`` (``UPLO='L'``): the upper triangle may hold anything, NaN included,
    and the result is that of the symmetric matrix of the lower triangle, bit for bit."""
    A = _symmetric(np.random.default_rng(5), 4, 6)
    garbage = A.copy()
    upper = np.triu_indices(6, 1)
    garbage[:, upper[0], upper[1]] = np.nan
    garbage[1, 0, 5] = 1e300
    for got, expected in zip(symmetric_eigen(garbage), symmetric_eigen(A)):
        np.testing.assert_array_equal(got, expected)


def test_non_finite_matrices_are_flagged_with_nan_and_leave_the_others_alone():
    """A NaN or an inf in the lower triangle: that matrix gets NaN in ``w`` and ``V`` and
    ``converged`` False (the call returns: no sweep runs on it); the other matrices of the stack
    are exactly what they are alone (each matrix is solved on its own, in any stack)."""
    A = _symmetric(np.random.default_rng(8), 130, 6)
    A[3, 4, 1] = np.nan
    A[70, 2, 2] = np.inf
    A[129, 5, 0] = -np.inf
    w, V, converged = symmetric_eigen(A)
    bad = [3, 70, 129]
    assert np.flatnonzero(~converged).tolist() == bad
    assert np.all(np.isnan(w[bad])) and np.all(np.isnan(V[bad]))
    good = np.setdiff1d(np.arange(130), bad)
    _check_identities(A[good], w[good], V[good])
    for i in (0, 64, 128):
        alone = symmetric_eigen(A[i : i + 1])
        np.testing.assert_array_equal(alone[0][0], w[i])
        np.testing.assert_array_equal(alone[1][0], V[i])


def test_a_matrix_is_solved_alike_alone_and_beside_slower_ones():
    """A nearly diagonal matrix converges in two sweeps, a random one takes five or more: in one
    stack (one block of the kernel) the first is not rotated further, so both get bit for bit
    what they get alone, as the sweep's one-pose and stacked paths must."""
    rng = np.random.default_rng(12)
    fast = np.diag(np.arange(1.0, 7.0)) + 1e-9 * _symmetric(rng, 1, 6)[0]
    slow = _symmetric(rng, 1, 6)[0]
    w, V, converged = symmetric_eigen(np.stack([fast, slow]))
    assert converged.all()
    for i, matrix in enumerate((fast, slow)):
        alone = symmetric_eigen(matrix[None])
        np.testing.assert_array_equal(alone[0][0], w[i])
        np.testing.assert_array_equal(alone[1][0], V[i])


def test_a_matrix_not_converged_in_max_sweeps_is_flagged():
    """One sweep cannot bring a random 6 x 6 matrix to round-off: NaN and False. A diagonal
    matrix needs none (converged with ``max_sweeps = 0``); the default limit is generous for
    random matrices (every one of 200 converged above in far fewer)."""
    A = _symmetric(np.random.default_rng(9), 3, 6)
    w, V, converged = symmetric_eigen(A, max_sweeps=1)
    assert not converged.any() and np.all(np.isnan(w)) and np.all(np.isnan(V))
    w, V, converged = symmetric_eigen(np.diag([2.0, 1.0])[None], max_sweeps=0)
    assert converged[0]
    np.testing.assert_array_equal(w[0], [1.0, 2.0])
    assert JACOBI_MAX_SWEEPS >= 20
    assert symmetric_eigen(_symmetric(np.random.default_rng(10), 200, 6), max_sweeps=10)[2].all()


def test_shapes_are_checked():
    for bad in (np.zeros((3, 3)), np.zeros((2, 3, 4))):
        with pytest.raises(InvalidArgumentError, match="stack of square matrices"):
            symmetric_eigen(bad)
        with pytest.raises(InvalidArgumentError, match="stack of square matrices"):
            lower_inverse(bad)
    with pytest.raises(InvalidArgumentError, match="max_sweeps must be >= 0, got -1"):
        symmetric_eigen(np.eye(2)[None], max_sweeps=-1)


@pytest.mark.parametrize("n", [1, 2, 3, 6, 9])
def test_lower_inverse_matches_scipy_solve_triangular(n):
    """Random lower triangular matrices (diagonal in [0.5, 2], so well conditioned) with NaN
    above the diagonal (not read): ``L^-1`` equals ``scipy.linalg.solve_triangular(L, I,
    lower=True)`` to ``100 n EPS`` of its largest entry, ``L^-1 L = I`` to ``100 n EPS``, and it
    is exactly zero above the diagonal."""
    rng = np.random.default_rng(40 + n)
    L = np.tril(rng.normal(size=(30, n, n)), -1) + np.einsum("pi,ij->pij", rng.uniform(0.5, 2.0, size=(30, n)), np.eye(n))
    with_garbage = L + np.triu(np.full((n, n), np.nan), 1)
    inverse = lower_inverse(with_garbage)
    for matrix, got in zip(L, inverse):
        reference = scipy.linalg.solve_triangular(matrix, np.eye(n), lower=True)
        np.testing.assert_allclose(got, reference, rtol=0, atol=100 * n * EPS * np.max(np.abs(reference)))
        np.testing.assert_allclose(got @ matrix, np.eye(n), rtol=0, atol=100 * n * EPS * np.max(np.abs(reference)))
        assert np.all(np.triu(got, 1) == 0.0)


def test_lower_inverse_of_a_zero_pivot_is_not_finite_in_that_matrix_only():
    """A zero on the diagonal makes that matrix's inverse non-finite (no error); the others are
    exact: ``diag(2, 4)^-1 = diag(0.5, 0.25)``."""
    L = np.array([[[2.0, 0.0], [1.0, 0.0]], [[2.0, 0.0], [0.0, 4.0]]])
    inverse = lower_inverse(L)
    assert not np.isfinite(inverse[0]).all()
    np.testing.assert_array_equal(inverse[1], np.diag([0.5, 0.25]))


@pytest.mark.parametrize("n", [1, 2, 3, 6, 9])
def test_inverses_match_numpy(n):
    """Random matrices of conditions 1 to 1e6: ``inverses`` (compiled LU with partial pivoting)
    equals ``np.linalg.inv`` to ``100 n EPS cond`` of its largest entry, and ``A A^-1 = I`` to
    ``100 n EPS cond``; all flagged invertible."""
    rng = np.random.default_rng(60 + n)
    U, _ = np.linalg.qr(rng.normal(size=(40, n, n)))
    V, _ = np.linalg.qr(rng.normal(size=(40, n, n)))
    conditions = np.logspace(0, 6, 40)
    A = U @ (np.logspace(0, -1, n)[None, :, None] ** np.log10(conditions)[:, None, None] * np.swapaxes(V, 1, 2))
    inverse, invertible = inverses(A)
    assert invertible.all()
    for matrix, got, condition in zip(A, inverse, np.linalg.cond(A)):
        reference = np.linalg.inv(matrix)
        np.testing.assert_allclose(got, reference, rtol=0, atol=100 * n * EPS * condition * np.max(np.abs(reference)))
        np.testing.assert_allclose(matrix @ got, np.eye(n), rtol=0, atol=100 * n * EPS * condition)


def test_inverses_of_a_non_finite_matrix_stay_in_that_matrix():
    """A NaN entry gives a non-finite inverse for that matrix (numpy's too); an infinite pivot
    gives numpy's limit ``[[0, 0], [0, 1]]``; the others are exact: ``diag(2, 4)^-1 = diag(0.5,
    0.25)``."""
    A = np.array([[[np.nan, 1.0], [0.0, 1.0]], [[2.0, 0.0], [0.0, 4.0]], [[np.inf, 1.0], [1.0, 1.0]]])
    inverse, _ = inverses(A)
    assert not np.isfinite(inverse[0]).all()
    np.testing.assert_array_equal(inverse[1], np.diag([0.5, 0.25]))
    np.testing.assert_array_equal(inverse[2], np.linalg.inv(A[2]))
