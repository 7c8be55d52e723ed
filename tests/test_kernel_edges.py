"""Edge cases of compiled kernels that the robot-level tests do not reach.

- The assembly's rank certificate (spm_vib.numerics.kernels ``_triangular_inverse_bound``, ``_certified``):
  the bound on ``|T^-1|_2`` of each LU factor against ``sqrt(|C^-1|_1 |C^-1|_inf)`` of numpy's
  inverse of the comparison matrix ``C`` of scipy's factor (1e-12 relative), and above the SVD's
  ``|T^-1|_2``; the certified bound ``1 / (max_b |A_b|_F max_b b(U_b) b(L_b))`` of a
  block-diagonal ``J`` against the same closed form from scipy's factors: certified for a ratio
  1e-6 below the bound, not for one 1e-6 above it (relative), never where the SVD's
  ``s_min / s_max`` is below the ratio, never for an exactly singular or non-square block; and
  the same from the factors of a nearby ``J'`` less ``|J - J'|_F`` (Weyl's inequality).
- The unit wrenches' "no direction" threshold (``|d| < 1e-12``, spm_vib.numerics.kernels
  ``unit_wrenches``): directions of length 1e-9 and 1e-7 are normalised (``[d; r x d]`` to 1e-12),
  lengths 1e-13 and 0 are flagged; and a spec wrench with no direction at the home pose is
  refused at load with the message naming it.
- Quaternions of half turns about each axis and near them (each component the largest in
  turn): Pinocchio's ``Quaternion`` up to sign, 1e-12.
- The compliant model's coordinates where ``A = P N`` is not certified (condition 6.7e8, rank 6
  by the SVD) or has internal coordinates (n = 8): ``G = N [A^+, V_int]`` with numpy's
  ``pinv`` (1e-12 of ``|A^+|``, 6.7e-7 at condition 6.7e8), ``A V_int = 0`` and ``V_int``
  orthonormal (1e-12).
"""

from __future__ import annotations

import copy

import numpy as np
import pinocchio as pin
import pytest
import scipy.linalg

from spm_vib.base.conventions import RANK_RATIO
from spm_vib.base.errors import DescriptionError
from spm_vib.description.builder import build_robot
from spm_vib.mechanism.loading import load_description
from spm_vib.numerics import kernels
from spm_vib.numerics.rotations import quaternion_from_rotation
from spm_vib.numerics.stacked_linalg import certified, inverses
from spm_vib.vibration.compliant import _coordinates

RELATIVE = 1e-12


def _comparison_bound(T: np.ndarray) -> float:
    """``sqrt(|C^-1|_1 |C^-1|_inf)`` of the comparison matrix ``C`` of a triangular ``T``."""
    C = -np.abs(T)
    np.fill_diagonal(C, np.abs(np.diag(T)))
    inverse = np.linalg.inv(C)
    return float(np.sqrt(np.abs(inverse).sum(axis=0).max() * np.abs(inverse).sum(axis=1).max()))


def _factor_bounds_from_scipy(A: np.ndarray) -> tuple[float, float, np.ndarray]:
    """``(b(L), b(U), LU)`` of scipy's ``A = P L U`` (:func:`_comparison_bound`), ``LU`` packed as getrf's."""
    _, L, U = scipy.linalg.lu(A)
    return _comparison_bound(L), _comparison_bound(U), np.tril(L, -1) + U


def _matrices(seed: int) -> list[np.ndarray]:
    """Square matrices 1 x 1 to 7 x 7, well and badly conditioned (singular values 1 .. 1e-8)."""
    rng = np.random.default_rng(seed)
    out = []
    for n in range(1, 8):
        out.append(rng.standard_normal((n, n)))
        U, _ = np.linalg.qr(rng.standard_normal((n, n)))
        V, _ = np.linalg.qr(rng.standard_normal((n, n)))
        out.append(U @ np.diag(np.logspace(0, -8, n)) @ V.T)
    return out


def test_triangular_inverse_bound_is_that_of_the_comparison_matrix():
    for A in _matrices(3):
        lower, upper, packed = _factor_bounds_from_scipy(A)
        packed = np.ascontiguousarray(packed)
        work = np.empty(A.shape[0])
        ours = kernels._triangular_inverse_bound(packed, False, work), kernels._triangular_inverse_bound(packed, True, work)
        np.testing.assert_allclose(ours, (lower, upper), rtol=RELATIVE, atol=0)
        _, L, U = scipy.linalg.lu(A)
        for bound, T in zip(ours, (L, U)):
            assert np.linalg.norm(np.linalg.inv(T), 2) <= bound * (1.0 + RELATIVE)


def _block_diagonal(blocks: list[np.ndarray], seed: int) -> tuple[np.ndarray, tuple]:
    """``J`` with the ``blocks`` on rows and columns scattered by a random permutation, and
    the kernel's block tables (rows, row counts, columns, column counts)."""
    rng = np.random.default_rng(seed)
    sizes = [b.shape[0] for b in blocks]
    n = sum(sizes)
    rows, cols = rng.permutation(n), rng.permutation(n)
    J = np.zeros((n, n))
    width = max(sizes)
    table_rows, table_cols = np.zeros((len(blocks), width), dtype=np.int64), np.zeros((len(blocks), width), dtype=np.int64)
    start = 0
    for k, block in enumerate(blocks):
        r, c = rows[start : start + sizes[k]], cols[start : start + sizes[k]]
        J[np.ix_(r, c)] = block
        table_rows[k, : sizes[k]], table_cols[k, : sizes[k]] = r, c
        start += sizes[k]
    counts = np.array(sizes, dtype=np.int64)
    return J, (table_rows, counts, table_cols, counts.copy())


def _certified(J: np.ndarray, tables: tuple, ratio: float, factors_of: np.ndarray | None = None, change: float = 0.0) -> bool:
    """The kernel's certificate of ``J`` from the blocks' factors of ``J`` itself, or of
    ``factors_of`` with ``|J - factors_of|_F <= change``, as the Newton kernel takes it."""
    n_blocks, rows, cols = len(tables[1]), int(tables[1].max()), int(tables[3].max())
    factored = (np.empty((n_blocks, rows, cols)), np.empty((n_blocks, rows), dtype=np.int64), np.zeros(n_blocks, dtype=bool))
    kernels._factor_blocks(J if factors_of is None else factors_of, tables, factored)
    return bool(kernels._certified(J, tables, factored, change, ratio, np.empty(rows)))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_certified_bound_is_the_closed_form_of_the_lu_factors(seed):
    """Two and three blocks of different conditioning: the kernel certifies exactly up to the
    bound from scipy's factors (maxima over the blocks), which never exceeds the SVD's ratio."""
    matrices = _matrices(10 + seed)
    for picks in ((3, 8), (5, 9, 12)):
        blocks = [matrices[p] for p in picks]
        J, tables = _block_diagonal(blocks, seed)
        inverse_norm = max(lower * upper for lower, upper, _ in map(_factor_bounds_from_scipy, blocks))
        bound = 1.0 / (max(np.linalg.norm(block) for block in blocks) * inverse_norm)
        singular = np.linalg.svd(J, compute_uv=False)
        assert bound <= singular[-1] / singular[0]
        assert _certified(J, tables, bound * (1.0 - 1e-6))
        assert not _certified(J, tables, bound * (1.0 + 1e-6))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_certified_from_the_factors_of_a_nearby_jacobian(seed):
    """The last Newton iterate certified from the factors of the one before, ``|J - J'|_F``
    apart: exactly up to ``(1 / max_b |A'_b^-1|_2 - |J - J'|_F) / max_b |A_b|_F`` (scipy's
    factors of ``J'``), never above the SVD's ratio of ``J``; and never once the change
    exceeds ``s_min(J')``, whatever the ratio."""
    rng = np.random.default_rng(20 + seed)
    matrices = _matrices(30 + seed)
    blocks = [matrices[p] for p in (4, 9)]
    nearby, tables = _block_diagonal(blocks, seed)
    inverse_norm = max(lower * upper for lower, upper, _ in map(_factor_bounds_from_scipy, blocks))
    J = nearby.copy()
    for (rows, cols), count in zip(zip(tables[0], tables[2]), tables[1]):  # a change inside the blocks
        J[np.ix_(rows[:count], cols[:count])] += 1e-3 / inverse_norm * rng.standard_normal((count, count))
    change = np.linalg.norm(J - nearby)
    largest = max(np.linalg.norm(J[np.ix_(rows[:count], cols[:count])]) for (rows, cols), count in zip(zip(tables[0], tables[2]), tables[1]))
    bound = (1.0 / inverse_norm - change) / largest
    singular = np.linalg.svd(J, compute_uv=False)
    assert 0.0 < bound <= singular[-1] / singular[0]
    assert _certified(J, tables, bound * (1.0 - 1e-6), nearby, change)
    assert not _certified(J, tables, bound * (1.0 + 1e-6), nearby, change)
    assert not _certified(J, tables, 1e-300, nearby, np.linalg.svd(nearby, compute_uv=False)[-1])


def test_a_rank_deficient_or_non_square_block_is_never_certified():
    """A block of rank 3 in round-off (``s_min / s_max`` about 1e-16) is not certified at
    RANK_RATIO, one with an exactly zero column at no ratio (a zero pivot); nor a 3 x 2 block."""
    rng = np.random.default_rng(4)
    good = rng.standard_normal((3, 3))
    dependent = rng.standard_normal((4, 4))
    dependent[:, 3] = dependent[:, 0] - 2.0 * dependent[:, 1]
    J, tables = _block_diagonal([good, dependent], 5)
    singular = np.linalg.svd(J, compute_uv=False)
    assert singular[-1] < RANK_RATIO * singular[0] and not _certified(J, tables, RANK_RATIO)
    zero_column = dependent.copy()
    zero_column[:, 3] = 0.0
    J, tables = _block_diagonal([good, zero_column], 5)
    assert not _certified(J, tables, 1e-300)
    J, tables = _block_diagonal([good, good], 6)
    assert _certified(J, tables, RANK_RATIO)
    rows, counts, cols, _ = tables
    assert not _certified(J, (rows, counts, cols, counts - np.array([0, 1])), 1e-300)  # a 3 x 2 block


def _unit_wrench(direction_from: np.ndarray, direction_to: np.ndarray, point: np.ndarray) -> tuple[np.ndarray, bool]:
    """The kernel's unit force along ``to - from`` (FROM_FRAME_TO_FRAME) through ``point``."""
    positions = np.array([[direction_from, direction_to, point]])
    table = np.array([[1, kernels.FROM_FRAME_TO_FRAME, 0, 1, 0, 0, 0, 2]], dtype=np.int64)
    out, zero = np.empty((1, 1, 6)), np.empty((1, 1), dtype=bool)
    kernels.unit_wrenches(np.zeros((1, 6, 1)), positions, np.zeros((1, 1, 3, 3)), table, np.zeros((1, 3)), out, zero)
    return out[0, 0], bool(zero[0, 0])


def test_unit_wrench_directions_down_to_the_threshold_are_normalised():
    """``|d| = 1e-9, 1e-7`` m (two frames that close): ``[d; r x d]`` of the unit ``d``;
    ``|d| = 1e-13`` and 0 are below 1e-12 and flagged, with the finite placeholder along x."""
    d = np.array([2.0, -1.0, 2.0]) / 3.0
    r = np.array([0.1, 0.4, -0.7])
    for length in (1e-9, 1e-7, 1.0):
        wrench, zero = _unit_wrench(np.zeros(3), length * d, r)
        assert not zero
        np.testing.assert_allclose(wrench, np.concatenate([d, np.cross(r, d)]), rtol=0, atol=RELATIVE)
    for length in (1e-13, 0.0):
        wrench, zero = _unit_wrench(np.zeros(3), length * d, r)
        assert zero
        np.testing.assert_array_equal(wrench, np.concatenate([[1.0, 0.0, 0.0], np.cross(r, [1.0, 0.0, 0.0])]))


def test_a_wrench_without_direction_at_home_is_refused_by_name():
    """An RPS constraint force from a frame to itself has no direction: loading names it."""
    generated = build_robot("a3_head")
    spec = copy.deepcopy(generated.spec)
    index = next(i for i, w in enumerate(spec["wrenches"]) if w["name"] == "leg1_constraint")
    spec["wrenches"][index]["direction"] = {"from": "leg1_r", "to": "leg1_r"}
    with pytest.raises(DescriptionError, match=r"wrench 'leg1_constraint' has no direction \(zero-length vector\)") as excinfo:
        load_description(generated.urdf_xml, spec)
    assert excinfo.value.field == f"wrenches[{index}].direction"


def test_quaternions_of_half_turns_about_each_axis():
    rng = np.random.default_rng(9)
    rotations = []
    for axis in np.eye(3):
        for offset in (0.0, 1e-9, 1e-5, 1e-2):
            tilt = rng.standard_normal(3) * offset
            direction = (axis + tilt) / np.linalg.norm(axis + tilt)
            rotations += [pin.exp3(direction * np.pi), pin.exp3(direction * (np.pi - offset))]
    quaternion = quaternion_from_rotation(np.array(rotations))
    for Rn, qn in zip(rotations, quaternion):
        reference = pin.Quaternion(Rn).coeffs()
        assert qn[3] >= 0.0
        assert min(np.abs(reference - qn).max(), np.abs(reference + qn).max()) < RELATIVE


def test_compliant_coordinates_where_the_platform_map_is_not_certified():
    """Singular values ``[1, 1, 1, s, s, s]``: ``s = 1.5e-9`` passes the SVD's rank test
    (``s >= RANK_RATIO``) but not the certified bound (``1 / (|A|_F |A^-1|_F) = s / 3``)."""
    rng = np.random.default_rng(11)
    cases = []
    for size, smallest in ((6, 1.5e-9), (8, 1.0), (8, 1.5e-9)):
        basis, _ = np.linalg.qr(rng.standard_normal((14, size)))
        U, _ = np.linalg.qr(rng.standard_normal((6, 6)))
        V, _ = np.linalg.qr(rng.standard_normal((size, size)))
        cases.append((basis, U @ np.diag([1.0, 1.0, 1.0, smallest, smallest, smallest]) @ V[:, :6].T, smallest))
    assert not certified(cases[0][1][None], *inverses(cases[0][1][None]))[0]
    for picked in ([0], [1, 2]):
        G, basis = _coordinates(np.array([cases[i][0] for i in picked]), np.array([cases[i][1] for i in picked]))
        for n, i in enumerate(picked):
            N, A, smallest = cases[i]
            size = N.shape[1]
            np.testing.assert_array_equal(basis[n], np.eye(6, size))
            X = N.T @ G[n]  # [A^+, V_int] (N orthonormal)
            pseudo_inverse = np.linalg.pinv(A, rcond=1e-12)
            tolerance = max(RELATIVE, 1e-15 / smallest)  # round-off: the condition number times eps
            np.testing.assert_allclose(X[:, :6], pseudo_inverse, rtol=0, atol=tolerance * np.abs(pseudo_inverse).max())
            internal = X[:, 6:]
            np.testing.assert_allclose(A @ internal, 0.0, rtol=0, atol=RELATIVE)
            np.testing.assert_allclose(internal.T @ internal, np.eye(size - 6), rtol=0, atol=RELATIVE)


def test_a_jacobian_with_a_nan_is_never_certified():
    """A NaN in one block (its own factors, or a nearby Jacobian's factors) is not certified
    at any ratio: numba's ``max`` would drop the NaN, the certificate must not."""
    rng = np.random.default_rng(7)
    J, tables = _block_diagonal([rng.standard_normal((2, 2)), rng.standard_normal((2, 2))], 8)
    assert _certified(J, tables, 1e-300)
    broken = J.copy()
    rows, _, cols, _ = tables
    broken[rows[1, 0], cols[1, 1]] = np.nan
    assert not _certified(broken, tables, 1e-300)
    assert not _certified(J, tables, 1e-300, broken, 0.0)
    assert not _certified(broken, tables, 1e-300, J, 0.0)
