"""Linear algebra over stacks of matrices (a leading axis of poses) that never fails for the
whole stack because one matrix is singular.

numpy's batched ``inv`` and ``solve`` raise ``LinAlgError`` for the whole stack when one matrix
is exactly singular; its batched SVD does not (on finite input), and :func:`inverses` flags
the singular matrices alone. A rank decision is made in
two steps: the certified bound ``s_min / s_max >= 1 / (|A|_F |A^-1|_F)`` for every matrix at
once (:func:`certified`), then the SVD (:func:`full_rank_by_svd`) only for the matrices it does
not certify. The threshold is :data:`~spm_vib.base.conventions.RANK_RATIO` (docs/conventions.md).

The symmetric eigenproblems of small matrices (:func:`symmetric_eigen`, the modes' 6 x 6
``L^-1 K L^-T``) are solved by compiled cyclic Jacobi rotations, many matrices side by side:
LAPACK's ``eigh`` spends most of its time on such a matrix in per-call overhead.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ..base.conventions import RANK_RATIO
from ..base.errors import InvalidArgumentError
from . import kernels
from .kernels import Bools, Floats

__all__ = ["JACOBI_MAX_SWEEPS", "certified", "full_rank_by_svd", "inverses", "lower_inverse", "null_space", "row_null_space", "symmetric_eigen"]

#: Sweeps after which :func:`symmetric_eigen` gives up on a matrix (NaN out, flagged). Jacobi
#: converges quadratically: a random 6 x 6 matrix takes 5 or 6 sweeps to round-off.
JACOBI_MAX_SWEEPS = 50
#: Matrices solved side by side by :func:`symmetric_eigen`'s kernel: the innermost loops run
#: over them, so they are long and contiguous (vectorised) whatever the matrices' size.
_LANES = 64


def inverses(matrices: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Inverses of a stack of square matrices (N x n x n) and which exist (N, bool): Gaussian
    elimination with partial pivoting, compiled (:func:`spm_vib.numerics.kernels.inverses`; numpy's
    batched ``inv`` costs about 1 us per 6 x 6 matrix in LAPACK's per-call overhead, and
    raises for the whole stack if one matrix is singular). An exactly singular matrix (a zero
    pivot) is left zero and flagged."""
    matrices = np.ascontiguousarray(matrices, dtype=float)
    result, invertible = np.empty_like(matrices), np.empty(len(matrices), dtype=bool)
    kernels.inverses(matrices, result, invertible)
    return result, invertible


def certified(matrices: np.ndarray, inverse: np.ndarray, invertible: np.ndarray) -> np.ndarray:
    """Per matrix (N, bool): the bound ``s_min / s_max >= 1 / (|A|_F |A^-1|_F)`` is at least
    :data:`RANK_RATIO`, so the SVD's rank test would pass too. ``inverse`` (N x n x n) is the
    inverse of ``matrices`` (or of a matrix with the same singular values) where ``invertible``.
    False says nothing: the caller then decides by the SVD."""
    product = np.sqrt(np.einsum("...ij,...ij->...", matrices, matrices) * np.einsum("...ij,...ij->...", inverse, inverse))  # 1 / bound
    return invertible & (product > 0.0) & (product <= 1.0 / RANK_RATIO)  # False for NaN and inf


def full_rank_by_svd(singular: np.ndarray) -> np.ndarray:
    """Full rank (N, bool) from singular values (N x k, descending): the smallest is at least
    :data:`RANK_RATIO` times the largest, and not zero."""
    return (singular[:, -1] >= RANK_RATIO * singular[:, 0]) & (singular[:, -1] > 0.0)


def null_space(matrices: np.ndarray, rcond: float, floor: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Orthonormal null spaces of a stack (N x m x n): the right singular vectors of the
    singular values at most ``rcond * max(floor, s_max)`` (``floor = 0``: as
    :func:`scipy.linalg.null_space`).

    Returns:
        ``(basis, dims)``: basis N x n x k, the first ``dims[i]`` columns of matrix ``i`` its
        null space (in the order ``scipy.linalg.null_space`` gives), then zero columns up to
        ``k = max(dims)``.
    """
    n_matrices, _, n = matrices.shape
    _, singular, vt = np.linalg.svd(matrices, full_matrices=True)
    largest = singular[:, 0] if singular.shape[1] else np.zeros(n_matrices)
    rank = np.sum(singular > rcond * np.maximum(floor, largest)[:, None], axis=1)
    dims = n - rank
    width = int(dims.max()) if n_matrices else 0
    index = rank[:, None] + np.arange(width)
    rows = np.take_along_axis(vt, np.minimum(index, n - 1)[:, :, None], axis=1)
    return (rows * (index < n)[:, :, None]).transpose(0, 2, 1), dims


def row_null_space(matrices: np.ndarray, rcond: float) -> tuple[np.ndarray, np.ndarray]:
    """Orthonormal null spaces of a stack (N x m x n) as :func:`null_space` (``floor = 0``) gives
    them, the same spaces in another orthonormal basis where the rows are independent.

    ``A^T = Q R`` (complete QR): where the bound of :func:`certified` on ``R`` (m x m, the
    singular values of ``A``) certifies rank m, the null space is the last n - m columns of
    ``Q``, four times cheaper than the SVD on the poses' small matrices. The matrices it does
    not certify (and every matrix if m > n) go to :func:`null_space`.

    Returns:
        ``(basis, dims)`` as :func:`null_space`: basis N x n x k, zero padded beyond ``dims[i]``.
    """
    n_matrices, m, n = matrices.shape
    if m > n or m == 0:
        return null_space(matrices, rcond)
    Q, R = np.linalg.qr(matrices.transpose(0, 2, 1), mode="complete")
    R = R[:, :m]
    sure = certified(R, *inverses(R))
    pending = np.flatnonzero(~sure)
    if not pending.size:
        return Q[:, :, m:], np.full(n_matrices, n - m)
    basis, dims = null_space(matrices[pending], rcond)
    width = max(n - m, basis.shape[2])
    result = np.zeros((n_matrices, n, width))
    result[sure, :, : n - m] = Q[sure, :, m:]
    result[pending, :, : basis.shape[2]] = basis
    all_dims = np.full(n_matrices, n - m)
    all_dims[pending] = dims
    return result, all_dims


@njit(cache=True)
def _rotate(x: Floats, y: Floats, c: Floats, s: Floats, lanes: int) -> None:  # pragma: no cover - compiled
    """``[x, y] <- [c x - s y, s x + c y]`` in each of the first ``lanes`` lanes."""
    for lane in range(lanes):
        x_, y_ = x[lane], y[lane]
        x[lane] = c[lane] * x_ - s[lane] * y_
        y[lane] = s[lane] * x_ + c[lane] * y_


@njit(cache=True, error_model="numpy")  # float division by zero gives inf or NaN (selected away), as numpy does
def _jacobi_sweep(a: Floats, vt: Floats, active: Bools, c: Floats, s: Floats, lanes: int) -> None:  # pragma: no cover - compiled
    """One cyclic sweep of Jacobi rotations, row by row over the pairs ``p < q``, on the upper
    triangles ``a`` (n, n, lanes) and the transposed eigenvectors ``vt``. A lane not ``active``
    gets ``c = 1, s = 0``: its diagonal and eigenvectors stay exactly as they are."""
    n = a.shape[0]
    for p in range(n - 1):
        for q in range(p + 1, n):
            a_pp, a_qq, a_pq = a[p, p], a[q, q], a[p, q]
            for lane in range(lanes):
                # t = tan(angle) that zeroes a_pq: the smaller root of t^2 + 2 theta t - 1 = 0. With the
                # entries at most 1, theta^2 overflows only for |a_pq| < 1e-154, where t = 0 is right to round-off.
                theta = (a_qq[lane] - a_pp[lane]) / (2.0 * a_pq[lane])
                t = 1.0 / (abs(theta) + np.sqrt(theta * theta + 1.0))
                t = t if theta >= 0.0 else -t
                t = t if active[lane] and a_pq[lane] != 0.0 else 0.0
                c[lane] = 1.0 / np.sqrt(t * t + 1.0)
                s[lane] = t * c[lane]
                a_pp[lane] -= t * a_pq[lane]
                a_qq[lane] += t * a_pq[lane]
                a_pq[lane] = 0.0
            for k in range(p):
                _rotate(a[k, p], a[k, q], c, s, lanes)
            for k in range(p + 1, q):
                _rotate(a[p, k], a[k, q], c, s, lanes)
            for k in range(q + 1, n):
                _rotate(a[p, k], a[q, k], c, s, lanes)
            for k in range(n):
                _rotate(vt[p, k], vt[q, k], c, s, lanes)


@njit(cache=True)
def _jacobi_eigen(A: Floats, max_sweeps: int, w: Floats, V: Floats, converged: Bools) -> None:  # pragma: no cover - compiled
    """Cyclic Jacobi on each matrix of ``A`` (N, n, n; its lower triangle read) into ``w`` (N, n),
    ``V`` (N, n, n) and ``converged`` (N,), as :func:`symmetric_eigen` documents.

    The matrices go in blocks of :data:`_LANES`, stored (n, n, lanes). Each lane stops being
    rotated (exactly unchanged) from the sweep at which its own off-diagonal norm is small
    enough, so every matrix gets the same numbers alone as in any stack."""
    N, n = A.shape[0], A.shape[1]
    eps = np.finfo(np.float64).eps
    a = np.empty((n, n, _LANES))
    vt = np.empty((n, n, _LANES))
    exponent = np.zeros(_LANES, dtype=np.int64)
    tolerance2 = np.empty(_LANES)
    finite = np.empty(_LANES, dtype=np.bool_)
    active = np.empty(_LANES, dtype=np.bool_)
    c = np.empty(_LANES)
    s = np.empty(_LANES)
    order = np.empty(n, dtype=np.int64)
    for start in range(0, N, _LANES):
        lanes = min(_LANES, N - start)
        for lane in range(lanes):
            m = start + lane
            largest = 0.0
            finite[lane] = True
            for i in range(n):
                for j in range(i + 1):
                    finite[lane] = finite[lane] and np.isfinite(A[m, i, j])
                    largest = max(largest, abs(A[m, i, j]))
            # scaled by a power of two (exact) that brings the largest entry into [0.5, 1): the squares of the
            # entries that matter neither overflow nor underflow
            exponent[lane] = math.frexp(largest)[1] if finite[lane] and largest > 0.0 else 0
            norm2 = 0.0
            for i in range(n):
                for j in range(i + 1):
                    a[j, i, lane] = math.ldexp(A[m, i, j], -exponent[lane]) if finite[lane] else 0.0
                    norm2 += a[j, i, lane] * a[j, i, lane] * (1.0 if i == j else 2.0)
                for j in range(n):
                    vt[i, j, lane] = 1.0 if i == j else 0.0
            # converged at ||offdiag||_F <= eps ||A||_F; the rotations keep ||A||_F
            tolerance2[lane] = eps * eps * norm2
        for sweep in range(max_sweeps + 1):
            busy = False
            for lane in range(lanes):
                off2 = 0.0
                for p in range(n - 1):
                    for q in range(p + 1, n):
                        off2 += 2.0 * a[p, q, lane] * a[p, q, lane]
                active[lane] = off2 > tolerance2[lane]
                busy = busy or active[lane]
            if not busy or sweep == max_sweeps:
                break
            _jacobi_sweep(a, vt, active, c, s, lanes)
        for lane in range(lanes):
            m = start + lane
            converged[m] = finite[lane] and not active[lane]
            if not converged[m]:
                w[m, :] = np.nan
                V[m, :, :] = np.nan
                continue
            for j in range(n):  # the eigenvalues' order, ascending (insertion sort, stable)
                i = j
                while i > 0 and a[order[i - 1], order[i - 1], lane] > a[j, j, lane]:
                    order[i] = order[i - 1]
                    i -= 1
                order[i] = j
            for j in range(n):
                w[m, j] = math.ldexp(a[order[j], order[j], lane], exponent[lane])
                for i in range(n):
                    V[m, i, j] = vt[order[j], i, lane]


def symmetric_eigen(A: np.ndarray, max_sweeps: int = JACOBI_MAX_SWEEPS) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eigenvalues and eigenvectors of a stack of small symmetric matrices: ``A V = V diag(w)``,
    ``V^T V = I``, ``w`` ascending; the contract of ``np.linalg.eigh``, whose lower triangle it
    reads too.

    Cyclic Jacobi rotations (compiled), on each matrix scaled by a power of two so that its
    largest entry is near 1, until ``||offdiag||_F <= eps ||A||_F`` (``eps`` the float64
    round-off): the eigenvalues are then within about ``eps ||A||_F`` of the exact ones, as
    LAPACK's are. A sweep costs ``O(n^3)``: this is for n up to a few tens (the modes' n = 6,
    where it is about four times faster than ``np.linalg.eigh`` on a stack).

    Args:
        A: symmetric matrices (N, n, n), any units; only the lower triangle is read.
        max_sweeps: sweeps after which a matrix counts as not converged.

    Returns:
        ``(w, V, converged)``: eigenvalues (N, n), ascending, in the units of ``A``; orthonormal
        eigenvectors (N, n, n), one per column in the order of ``w``; and (N, bool) True where
        the matrix was solved. A matrix with a non-finite entry in its lower triangle, or not
        converged in ``max_sweeps`` sweeps, gets NaN in ``w`` and ``V`` and False.
    """
    A = np.ascontiguousarray(A, dtype=float)
    if A.ndim != 3 or A.shape[1] != A.shape[2]:
        raise InvalidArgumentError(f"symmetric_eigen needs a stack of square matrices (N, n, n), got shape {A.shape}")
    if max_sweeps < 0:
        raise InvalidArgumentError(f"max_sweeps must be >= 0, got {max_sweeps}")
    N, n = A.shape[:2]
    w, V, converged = np.empty((N, n)), np.empty((N, n, n)), np.empty(N, dtype=bool)
    _jacobi_eigen(A, max_sweeps, w, V, converged)
    return w, V, converged


@njit(cache=True, error_model="numpy")
def _lower_inverse(L: Floats, out: Floats) -> None:  # pragma: no cover - compiled
    """``out[m] = L[m]^-1`` by forward substitution, column by column, for each lower triangular ``L[m]``."""
    n = L.shape[1]
    for m in range(L.shape[0]):
        for j in range(n):
            for i in range(j):
                out[m, i, j] = 0.0
            out[m, j, j] = 1.0 / L[m, j, j]
            for i in range(j + 1, n):
                total = 0.0
                for k in range(j, i):
                    total += L[m, i, k] * out[m, k, j]
                out[m, i, j] = -total / L[m, i, i]


def lower_inverse(L: np.ndarray) -> np.ndarray:
    """Inverses (N, n, n) of a stack of lower triangular matrices ``L`` (N, n, n; the upper
    triangle is not read), by forward substitution: ``L^-1 L = I``, lower triangular, zero above
    the diagonal exactly. A zero diagonal entry gives inf or NaN (no error), in that matrix only."""
    L = np.ascontiguousarray(L, dtype=float)
    if L.ndim != 3 or L.shape[1] != L.shape[2]:
        raise InvalidArgumentError(f"lower_inverse needs a stack of square matrices (N, n, n), got shape {L.shape}")
    out = np.empty_like(L)
    _lower_inverse(L, out)
    return out
