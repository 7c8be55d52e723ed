"""Linear algebra over stacks of matrices (a leading axis of poses) that never fails for the
whole stack because one matrix is singular.

numpy's batched ``inv`` and ``solve`` raise ``LinAlgError`` for the whole stack when one matrix
is exactly singular; its batched SVD does not (on finite input). So a rank decision is made in
two steps: the certified bound ``s_min / s_max >= 1 / (|A|_F |A^-1|_F)`` for every matrix at
once (:func:`certified`), then the SVD (:func:`full_rank_by_svd`) only for the matrices it does
not certify. The threshold is :data:`~spm_vib.conventions.RANK_RATIO` (docs/conventions.md).
"""

from __future__ import annotations

import numpy as np

from .conventions import RANK_RATIO

__all__ = ["certified", "full_rank_by_svd", "inverses", "null_space", "row_null_space"]


def inverses(matrices: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Inverses of a stack of square matrices (N x n x n) and which exist (N, bool).

    Only when some matrix is exactly singular (numpy then raises for the whole stack) are the
    matrices inverted one by one, the singular ones left zero.
    """
    try:
        return np.linalg.inv(matrices), np.ones(len(matrices), dtype=bool)
    except np.linalg.LinAlgError:
        result, invertible = np.zeros_like(matrices), np.zeros(len(matrices), dtype=bool)
        for i, matrix in enumerate(matrices):  # the rare case: find the singular ones
            try:
                result[i], invertible[i] = np.linalg.inv(matrix), True
            except np.linalg.LinAlgError:
                pass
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
