"""Undamped modes and free-vibration VRI over a stack of poses (Eq. 39-41, 51-52).

References, independent of ``spm_vib``: ``scipy.linalg.eigh(K, M)`` per pose (LAPACK's
generalised solver, not the Cholesky-and-``eigh`` route under test), the residual and the
M-orthonormality of the modes, the repeated-eigenspace rule worked by hand (nested null spaces,
scipy), the VRI's closed form looped in numpy, and error messages written out from numbers the
test computes itself. Every test states its tolerance.
"""

from __future__ import annotations

import re

import numpy as np
import pytest
import scipy.linalg

from spm_vib.base.errors import InvalidArgumentError, ModelError, NonFiniteResultError, UnstableModelError
from spm_vib.vibration.modes import Modes, ModesStack, undamped_modes, undamped_modes_stack
from spm_vib.vibration.vri import VriOptions, free_vri, free_vri_stack


def _spd(rng: np.random.Generator, N: int, n: int, spread: float = 1.0) -> np.ndarray:
    """``N`` random symmetric positive-definite n x n matrices, eigenvalues spread over ``spread`` decades."""
    Q = np.linalg.qr(rng.normal(size=(N, n, n)))[0]
    values = 10.0 ** rng.uniform(0.0, spread, size=(N, n))
    A = np.einsum("pij,pj,pkj->pik", Q, values, Q)
    return 0.5 * (A + np.swapaxes(A, 1, 2))


def _oriented(shapes: np.ndarray) -> np.ndarray:
    """Columns flipped so that their largest-magnitude entry is positive (the documented sign rule), by hand."""
    out = shapes.copy()
    for j in range(out.shape[1]):
        if out[np.argmax(np.abs(out[:, j])), j] < 0:
            out[:, j] = -out[:, j]
    return out


def _stack(rng: np.random.Generator, N: int, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    M = _spd(rng, N, n, spread=3.0)
    K = _spd(rng, N, n, spread=4.0) * 1e5
    C = _spd(rng, N, n, spread=2.0)
    return M, K, C


@pytest.mark.slow
@pytest.mark.parametrize("n", [1, 6, 11])
def test_stack_matches_scipy_generalised_eigh_per_pose(n):
    """Reference: ``scipy.linalg.eigh(K_i, M_i)`` per pose of a seeded random SPD stack.
    Frequencies 1e-10 relative; mass-normalised shapes equal scipy's (oriented by hand) to 1e-8
    relative, are M-orthonormal (1e-10) and solve ``K phi = w^2 M phi`` (residual 1e-10 of
    ``||K|| ||phi||``); unit shapes are the same columns scaled to unit 2-norm; the modal
    quantities and the damping coupling are the closed forms of the scipy modes (1e-9)."""
    rng = np.random.default_rng(20240611 + n)
    N = 40
    M, K, C = _stack(rng, N, n)
    mass = undamped_modes_stack(M, K, C, "mass")
    unit = undamped_modes_stack(M, K, C, "unit")
    assert mass.failures == (None,) * N and unit.failures == (None,) * N and len(mass) == N
    for i in range(N):
        w2, vectors = scipy.linalg.eigh(K[i], M[i])
        assert n == 1 or np.min(np.diff(w2) / w2[1:]) > 1e-3  # distinct: the modes are unique up to sign
        np.testing.assert_allclose(mass.omega[i], np.sqrt(w2), rtol=1e-10, atol=0)
        np.testing.assert_allclose(unit.omega[i], np.sqrt(w2), rtol=1e-10, atol=0)
        phi = mass.shapes[i]
        np.testing.assert_allclose(phi, _oriented(vectors), rtol=0, atol=1e-8 * np.max(np.abs(vectors)))
        np.testing.assert_allclose(phi.T @ M[i] @ phi, np.eye(n), rtol=0, atol=1e-10)
        residual = K[i] @ phi - M[i] @ phi * w2
        assert np.max(np.abs(residual)) <= 1e-10 * np.linalg.norm(K[i], 2) * np.max(np.abs(phi))
        reference_unit = _oriented(vectors / np.linalg.norm(vectors, axis=0))
        np.testing.assert_allclose(unit.shapes[i], reference_unit, rtol=0, atol=1e-9)
        np.testing.assert_allclose(unit.modal_mass[i], np.diag(reference_unit.T @ M[i] @ reference_unit), rtol=1e-9)
        np.testing.assert_allclose(unit.modal_stiffness[i], np.diag(reference_unit.T @ K[i] @ reference_unit), rtol=1e-9)
        np.testing.assert_allclose(unit.modal_damping[i], np.diag(reference_unit.T @ C[i] @ reference_unit), rtol=1e-9)
        np.testing.assert_allclose(mass.modal_mass[i], np.ones(n), rtol=1e-10)
        modal_C = vectors.T @ C[i] @ vectors
        coupling = np.linalg.norm(modal_C - np.diag(np.diag(modal_C))) / np.linalg.norm(np.diag(modal_C))
        np.testing.assert_allclose([mass.damping_coupling[i], unit.damping_coupling[i]], [coupling, coupling], rtol=1e-9, atol=1e-14)
        np.testing.assert_allclose(unit.frequencies_hz[i], np.sqrt(w2) / (2 * np.pi), rtol=1e-10)


def test_proportional_damping_has_no_coupling():
    """Reference: ``C = a M + b K`` is diagonalised by the modes, so the coupling is 0 (to 1e-12,
    round-off, not the square root of it)."""
    rng = np.random.default_rng(7)
    M, K, _ = _stack(rng, 8, 6)
    modes = undamped_modes_stack(M, K, 0.3 * M + 2e-4 * K)
    assert np.all(modes.damping_coupling < 1e-12)


def _repeated_system(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """5 x 5 ``M``, ``K`` with ``w^2`` = 4, 4, 4, 16, 16 (two repeated eigenspaces): ``M = S^-T S^-1``, ``K = S^-T diag(w^2) S^-1``."""
    S_inv = np.linalg.inv(rng.normal(size=(5, 5)))
    w2 = np.array([4.0, 4.0, 4.0, 16.0, 16.0])
    M = S_inv.T @ S_inv
    K = S_inv.T @ np.diag(w2) @ S_inv
    return 0.5 * (M + M.T), 0.5 * (K + K.T), w2


def _canonical_by_hand(vectors: np.ndarray, w2: np.ndarray, rows: np.ndarray, M: np.ndarray) -> np.ndarray:
    """The repeated-eigenspace rule, worked independently: in each cluster of c equal ``w^2``, take
    the first c rows of ``rows`` that are independent on the eigenspace (pivots, in order); pivot
    row r is moved only by the cluster's modes 1..r+1, so modes k+1..c span the eigenvectors
    that vanish on pivots 1..k, and mode k is the M-unit vector of that span for k-1 pivots
    M-orthogonal to modes k+1..c (nested null spaces, scipy.linalg.null_space, built from the last mode)."""
    out = vectors.copy()
    clusters = [np.flatnonzero(np.isclose(w2, value)) for value in np.unique(np.round(w2, 8))]
    for members in clusters:
        c = members.size
        if c == 1:
            continue
        space = vectors[:, members]  # M-orthonormal basis of the eigenspace
        pivots: list[int] = []
        for r in range(rows.shape[0]):
            if np.linalg.matrix_rank(rows[pivots + [r]] @ space, tol=1e-8) == len(pivots) + 1:
                pivots.append(r)
            if len(pivots) == c:
                break
        modes: list[np.ndarray] = []
        for k in reversed(range(c)):
            coefficients = scipy.linalg.null_space(rows[pivots[:k]] @ space) if k else np.eye(c)
            candidates = space @ coefficients  # the eigenvectors vanishing on pivots 0..k-1, dimension c-k
            for mode in modes:
                candidates = candidates - np.outer(mode, mode @ M @ candidates)
            new = np.linalg.svd(candidates)[0][:, 0]  # what is left is one direction
            modes.insert(0, new / np.sqrt(new @ M @ new))
        out[:, members] = np.column_stack(modes)
    return out


def test_repeated_eigenspaces_in_a_stack_get_the_rule_worked_by_hand():
    """Reference: :func:`_canonical_by_hand` on scipy's eigenvectors, oriented by hand. Three poses
    with repeated frequencies (one with a platform map whose second row repeats the first, so a
    pivot is skipped), between two generic poses, with a per-pose (N x 6 x n) platform map; the
    stacked modes equal the hand-made ones to 1e-8 and are lower triangular on the pivots
    (1e-10); the generic poses equal scipy's modes."""
    rng = np.random.default_rng(31)
    systems = [_repeated_system(rng) for _ in range(3)]
    M_good, K_good, C_good = _stack(rng, 2, 5)
    M = np.stack([M_good[0], systems[0][0], systems[1][0], systems[2][0], M_good[1]])
    K = np.stack([K_good[0], systems[0][1], systems[1][1], systems[2][1], K_good[1]])
    C = np.stack([C_good[0], *(np.zeros((5, 5)),) * 3, C_good[1]])
    platform = rng.normal(size=(5, 6, 5))
    platform[2, 1] = platform[2, 0]  # row 1 depends on row 0: not a pivot
    modes = undamped_modes_stack(M, K, C, "mass", platform)
    assert modes.failures == (None,) * 5
    for i in range(5):
        w2, vectors = scipy.linalg.eigh(K[i], M[i])
        np.testing.assert_allclose(modes.omega[i], np.sqrt(w2), rtol=1e-10)
        rows = np.vstack([platform[i], np.eye(5)])
        expected = _oriented(_canonical_by_hand(vectors, w2, rows, M[i]) if i in (1, 2, 3) else vectors)
        np.testing.assert_allclose(modes.shapes[i], expected, rtol=0, atol=1e-8 * np.max(np.abs(expected)))
    projected = np.vstack([platform[2], np.eye(5)]) @ modes.shapes[2]
    pivots = [0, 2, 3]  # row 1 skipped
    np.testing.assert_allclose([projected[0, 1], projected[0, 2], projected[2, 2]], 0.0, atol=1e-10)
    assert min(abs(projected[0, 0]), abs(projected[2, 1]), abs(projected[3, 2])) > 1e-3
    assert abs(projected[pivots[0], 4]) < 1e-10  # the second cluster (modes 3, 4) on pivots 0, 2
    # the one-pose call gives the same modes as its pose in the stack (and a shared 6 x n map broadcasts)
    alone = undamped_modes(M[2], K[2], C[2], "mass", platform[2])
    np.testing.assert_allclose(alone.shapes, modes.shapes[2], rtol=0, atol=1e-12)
    shared = undamped_modes_stack(M, K, C, "mass", platform[2])
    np.testing.assert_allclose(shared.shapes[2], modes.shapes[2], rtol=0, atol=1e-12)


def _mixed_stack() -> tuple[np.ndarray, np.ndarray, np.ndarray, dict[str, int]]:
    rng = np.random.default_rng(5)
    n = 6
    M, K, C = _stack(rng, 8, n)
    where = {"non_pd_m": 1, "non_pd_k": 2, "nan": 3, "repeated": 4, "overflow": 6}
    M[1] = np.diag([1.0, -2.0, 3.0, 4.0, 5.0, 6.0])
    Q = np.linalg.qr(rng.normal(size=(n, n)))[0]
    K[2] = Q @ np.diag([0.0, 1.0, 2.0, 3.0, 4.0, 5.0]) @ Q.T  # no stiffness along Q[:, 0]
    K[2] = 0.5 * (K[2] + K[2].T)
    K[3, 2, 4] = np.nan
    C[3, 0, 0] = np.inf  # checked after K: the pose's error names K
    M[4] = np.eye(n)
    K[4] = np.diag([9.0, 9.0, 16.0, 25.0, 36.0, 49.0])
    M[6] = 1e-200 * np.eye(n)
    K[6] = 1e200 * np.eye(n)  # w^2 = 1e400 overflows
    return M, K, C, where


def test_failing_poses_carry_the_one_pose_error_and_leave_the_others_alone():
    """A stack mixing good poses with a non-positive-definite M, a K with a motion without
    stiffness, a NaN entry, a repeated frequency and an overflowing w^2. Reference for each
    failure: the message written from numbers computed here (the smallest eigenvalue of M; the
    null direction of K from scipy, oriented by hand, printed to 3 digits; the count of
    non-finite entries) and the type and message of the one-pose call. The good and repeated
    poses equal a stack of them alone (bit for bit: each matrix is solved on its own) and
    scipy's frequencies (1e-10); every entry of a failed pose is NaN."""
    M, K, C, where = _mixed_stack()
    modes = undamped_modes_stack(M, K, C, "unit")
    expected = {
        where["non_pd_m"]: (
            ModelError,
            "the mass matrix is not positive definite (smallest eigenvalue -2): a motion of the model moves no mass, or the inertias are not physical",
        ),
        where["nan"]: (NonFiniteResultError, "the matrix K: 1 of 36 values are not finite; they come from the wrenches' stiffness"),
        where["overflow"]: (
            NonFiniteResultError,
            "the undamped modes (omega): 6 of 6 values are not finite; they come from the mass, stiffness and damping of the robot (URDF inertias, spec wrenches)",
        ),
    }
    w2, vectors = scipy.linalg.eigh(K[where["non_pd_k"]], M[where["non_pd_k"]])
    null = _oriented(vectors[:, :1] / np.linalg.norm(vectors[:, 0]))[:, 0]
    unstable = str(modes.failures[where["non_pd_k"]])
    assert type(modes.failures[where["non_pd_k"]]) is UnstableModelError and abs(w2[0]) < 1e-12
    assert unstable.startswith("the stiffness matrix leaves a motion without stiffness (K u = ") and unstable.endswith("); the pose is singular")
    assert f"along u = {np.array2string(null, precision=3)})" in unstable
    for i, failure in enumerate(modes.failures):
        if i in expected:
            kind, message = expected[i]
            assert type(failure) is kind and str(failure) == message
        if failure is None:
            continue
        with pytest.raises(type(failure)) as caught:
            undamped_modes(M[i], K[i], C[i], "unit")
        assert type(caught.value) is type(failure) and str(caught.value) == str(failure)
        with pytest.raises(type(failure), match="^" + re.escape(str(failure)) + "$"):
            modes.pose(i)
        for values in (modes.omega[i], modes.shapes[i], modes.modal_mass[i], modes.modal_stiffness[i], modes.modal_damping[i], modes.damping_coupling[i]):
            assert np.all(np.isnan(values))
    good = [i for i, failure in enumerate(modes.failures) if failure is None]
    assert good == [0, where["repeated"], 5, 7]
    assert modes.ok.tolist() == [i in good for i in range(8)]
    alone = undamped_modes_stack(M[good], K[good], C[good], "unit")
    for name in ("omega", "shapes", "modal_mass", "modal_stiffness", "modal_damping", "damping_coupling"):
        np.testing.assert_array_equal(getattr(modes, name)[good], getattr(alone, name))
    for i in good:
        np.testing.assert_allclose(modes.omega[i], np.sqrt(scipy.linalg.eigh(K[i], M[i], eigvals_only=True)), rtol=1e-10)
        one = modes.pose(i)
        assert isinstance(one, Modes) and one.normalisation == "unit"
        np.testing.assert_array_equal(one.shapes, modes.shapes[i])
    np.testing.assert_allclose(modes.omega[where["repeated"]], [3.0, 3.0, 4.0, 5.0, 6.0, 7.0], rtol=1e-12)


def test_stack_arguments_are_checked():
    """A bad normalisation or stacks of different shapes are argument errors, raised (not per pose)."""
    M = np.eye(3)[None]
    with pytest.raises(InvalidArgumentError, match="normalisation must be one of unit, mass"):
        undamped_modes_stack(M, M, M, "modal")
    with pytest.raises(InvalidArgumentError, match=r"got \(1, 3, 3\), \(1, 2, 2\) and \(1, 3, 3\)"):
        undamped_modes_stack(M, np.eye(2)[None], M)
    with pytest.raises(InvalidArgumentError, match="one normalisation"):
        ModesStack.of([undamped_modes(np.eye(2), np.eye(2), np.eye(2), "unit"), undamped_modes(np.eye(2), np.eye(2), np.eye(2), "mass")])


def _vri_by_hand(M, K, basis, static_force, c1, c2, offset):
    """Eq. 51-52 looped in numpy on scipy's modes (unit columns, oriented by hand):
    ``VRI_i = sqrt(lam_i sum_j (sqrt(c1^2 lam_-j + c2^2 lam_-j / w_j^2) -+ |s_j|)^2)`` with
    ``lam_i = sum_j (B Phi)_ij^2``, ``lam_-j = sum_k (Phi^-1)_jk^2``, ``s_j = (Phi^T F)_j / (Phi^T K Phi)_jj``."""
    w2, vectors = scipy.linalg.eigh(K, M)
    phi = _oriented(vectors / np.linalg.norm(vectors, axis=0))
    n = phi.shape[0]
    phi_inv = np.linalg.inv(phi)
    values = np.zeros(6)
    for i in range(6):
        lam_i = sum((basis[i] @ phi[:, j]) ** 2 for j in range(n))
        total = 0.0
        for j in range(n):
            lam_minus = sum(phi_inv[j, k] ** 2 for k in range(n))
            s_j = 0.0 if static_force is None else abs(phi[:, j] @ static_force / (phi[:, j] @ K @ phi[:, j]))
            dynamic = np.sqrt(c1**2 * lam_minus + c2**2 * lam_minus / w2[j])
            total += (dynamic - s_j if offset == "subtract" else dynamic + s_j) ** 2
        values[i] = np.sqrt(lam_i * total)
    return values


@pytest.mark.parametrize("offset", ["subtract", "add"])
def test_vri_stack_against_the_closed_form_by_hand(offset):
    """Reference: :func:`_vri_by_hand` per pose of a non-orthogonal system (generic M, so Phi is
    not orthogonal and ``lam_-j`` differs from the row norms of Phi^T), per-pose basis, with and
    without a static force; 1e-10 relative. The one-pose ``free_vri`` equals its pose."""
    rng = np.random.default_rng(11)
    N, n = 12, 6
    M, K, C = _stack(rng, N, n)
    K = K * 1e-4  # w ~ 1..30 rad/s, so the c2 / w term matters
    basis = rng.normal(size=(N, 6, n))
    force = rng.normal(size=(N, n)) * 50.0
    options = VriOptions(c1=0.7, c2=1.3, offset=offset)
    modes = undamped_modes_stack(M, K, C, "unit")
    phi = modes.shapes[0]
    assert np.max(np.abs(phi.T @ phi - np.eye(n))) > 1e-2  # not orthogonal
    for static in (force, None):
        result = free_vri_stack(modes, basis, static, options)
        assert result.failures == (None,) * N and result.values.shape == (N, 6)
        for i in range(N):
            expected = _vri_by_hand(M[i], K[i], basis[i], None if static is None else static[i], 0.7, 1.3, offset)
            np.testing.assert_allclose(result.values[i], expected, rtol=1e-10)
            np.testing.assert_array_equal(free_vri(modes.pose(i), basis[i], None if static is None else static[i], options), result.pose(i))


def test_vri_stack_failures():
    """Poses whose modes failed keep that failure; a non-finite static force and an overflowing
    VRI (finite force 1e308) get the one-pose ``free_vri`` error, whose message is written out
    here; the other poses equal the closed form by hand (1e-10) and the failed ones are NaN."""
    M, K, C, where = _mixed_stack()
    modes = undamped_modes_stack(M, K, C, "unit")
    rng = np.random.default_rng(3)
    force = rng.normal(size=(8, 6))
    force[0, 1] = np.inf
    force[5, 2] = 1e308
    force[where["nan"]] = np.nan  # the modes' failure comes first
    basis = rng.normal(size=(6, 6))
    result = free_vri_stack(modes, basis, force, VriOptions())
    assert result.failures[0] is not None and str(result.failures[0]) == (
        "the static force: 1 of 6 values are not finite; they come from gravity (m/s^2) times the masses, and the clearances times the stiffness"
    )
    assert str(result.failures[5]) == (
        "the free-vibration VRI: 6 of 6 values are not finite; they come from c1=1, c2=1 and the static force (gravity, clearance)"
    )
    for i in (0, 5):
        assert type(result.failures[i]) is NonFiniteResultError
        with pytest.raises(NonFiniteResultError) as caught:
            free_vri(undamped_modes(M[i], K[i], C[i]), basis, force[i])
        assert str(caught.value) == str(result.failures[i])
    for i, failure in enumerate(modes.failures):
        if failure is not None:
            assert result.failures[i] is failure
    for i, failure in enumerate(result.failures):
        if failure is None:
            np.testing.assert_allclose(result.values[i], _vri_by_hand(M[i], K[i], basis, force[i], 1.0, 1.0, "subtract"), rtol=1e-10)
        else:
            assert np.all(np.isnan(result.values[i]))
            with pytest.raises(type(failure)):
                result.pose(i)
    assert [i for i, failure in enumerate(result.failures) if failure is None] == [where["repeated"], 7]


def test_vri_of_a_singular_modal_basis_is_a_reported_failure():
    """Mode shapes with two equal columns (no inverse) make that pose's VRI a non-finite
    result, reported for that pose (numpy's inv raised for the whole stack); the other poses
    equal the closed form by hand (1e-10)."""
    import dataclasses

    rng = np.random.default_rng(12)
    M, K, C = _stack(rng, 3, 6)
    modes = undamped_modes_stack(M, K, C, "unit")
    shapes = modes.shapes.copy()
    shapes[1, :, 5] = shapes[1, :, 4]
    broken = dataclasses.replace(modes, shapes=shapes)
    basis = np.eye(6)
    result = free_vri_stack(broken, basis, None, VriOptions())
    assert type(result.failures[1]) is NonFiniteResultError and np.isnan(result.values[1]).all()
    for i in (0, 2):
        assert result.failures[i] is None
        np.testing.assert_allclose(result.values[i], _vri_by_hand(M[i], K[i], basis, None, 1.0, 1.0, "subtract"), rtol=1e-10)


def test_modes_of_an_eigenproblem_not_solved_are_a_reported_failure(monkeypatch):
    """A symmetric eigenproblem that the Jacobi sweeps do not solve (here: no sweep allowed)
    gives its pose a non-finite-modes failure, and a diagonal one (solved with no sweep) its
    exact modes: ``omega^2 = K_ii / M_ii``."""
    from spm_vib.numerics.stacked_linalg import symmetric_eigen
    from spm_vib.vibration import modes as modes_module

    monkeypatch.setattr(modes_module, "symmetric_eigen", lambda A: symmetric_eigen(A, max_sweeps=0))
    rng = np.random.default_rng(13)
    M, K, C = _stack(rng, 2, 6)
    M[1], K[1] = np.diag([1.0, 2.0, 3.0, 4.0, 5.0, 6.0]), np.diag([6.0, 10.0, 12.0, 12.0, 10.0, 6.0])
    result = undamped_modes_stack(M, K, C, "unit")
    assert type(result.failures[0]) is NonFiniteResultError
    assert result.failures[1] is None
    np.testing.assert_allclose(np.sort(result.omega[1] ** 2), np.sort(np.diag(K[1]) / np.diag(M[1])), rtol=1e-14)
