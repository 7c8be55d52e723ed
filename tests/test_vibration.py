"""Vibration model: structure of M, K, C; modes; limits; simulations; serial arm; bad input."""

from __future__ import annotations

from importlib.metadata import distribution

import numpy as np
import pinocchio as pin
import pytest
import scipy.linalg
from _helpers import ROBOT_NAMES, robot
from scipy.optimize import curve_fit

import spm_vib
from spm_vib.base.errors import InvalidArgumentError, ResonanceError, UnstableModelError
from spm_vib.checks.pinocchio_reference import ClosedLoopTree
from spm_vib.description.builder import build_robot
from spm_vib.description.serial import serial_arm_description
from spm_vib.vibration.response import oscillator_free_response

IDEAL_DOF = {"gough_stewart": 6, "a3_head": 3, "rps2_ups2": 4, "tricept": 3}


@pytest.fixture(scope="module", params=ROBOT_NAMES)
def model(request):
    return spm_vib.vibration_model(robot(request.param))


def test_matrices_structure(model):
    M, K, C = model.M, model.K, model.C
    for A in (M, K, C):
        assert np.allclose(A, A.T, rtol=0, atol=1e-12 * np.abs(A).max())
    assert np.linalg.eigvalsh(M)[0] > 0
    eigenvalues = np.linalg.eigvalsh(K)
    assert eigenvalues[0] > -1e-9 * eigenvalues[-1]
    assert np.linalg.matrix_rank(K, tol=1e-9 * eigenvalues[-1]) == 6


def test_modes_are_mass_orthogonal_and_solve_the_eigenproblem(model):
    for normalisation in ("unit", "mass"):
        modes = model.modes(normalisation=normalisation)
        Phi = modes.shapes
        assert modes.normalisation == normalisation
        modal_M = Phi.T @ model.M @ Phi
        assert np.abs(modal_M - np.diag(np.diag(modal_M))).max() <= 1e-9 * np.abs(modal_M).max()
        residual = model.K @ Phi - model.M @ Phi * modes.omega**2
        assert np.abs(residual).max() <= 1e-9 * np.abs(model.K).max()
        assert np.all(np.diff(modes.omega) >= 0)
    assert np.allclose(np.linalg.norm(model.modes(normalisation="unit").shapes, axis=0), 1.0)
    assert np.allclose(np.diag(model.modes(normalisation="mass").shapes.T @ model.M @ model.modes(normalisation="mass").shapes), 1.0)
    assert np.allclose(model.modes(normalisation="unit").omega, model.modes(normalisation="mass").omega, rtol=1e-12)


def test_damped_modes_match_state_space_determinant(model):
    """Each damped mode's eigenvalues make det(l^2 M + l C + K) vanish, and zeta, omega_n follow."""
    damped = model.damped_modes()
    for pair in damped.eigenvalues:
        for l in pair:
            s = np.linalg.svd(l * l * model.M + l * model.C + model.K, compute_uv=False)
            assert s[-1] <= 1e-8 * s[0]
    assert np.allclose(damped.omega_n, np.sqrt(np.real(damped.eigenvalues[:, 0] * damped.eigenvalues[:, 1])))
    assert not np.any(np.isnan(damped.damping_ratio))


def test_ideal_model_dimension_and_stiff_constraint_limit(model):
    """Scaling every constraint stiffness by 1e6 brings the lowest n overall frequencies to the ideal model's (0.1 %)."""
    name = model.mechanism.name
    ideal = model.ideal()
    assert ideal.n == IDEAL_DOF[name]
    stiff = spm_vib.vibration_model(model.mechanism, constraint_stiffness_scale=1e6)
    n = ideal.n
    assert np.allclose(stiff.modes().omega[:n], ideal.modes().omega, rtol=1e-3)


def test_modal_superposition_equals_time_integration_with_proportional_damping():
    """With C proportional to K, modal superposition (Eq. 42) equals integration of the matrix equation."""
    model = spm_vib.vibration_model(robot("gough_stewart"))
    assert model.modes().damping_coupling < 1e-9  # c/k is the same on every wrench
    t = np.linspace(0.0, 0.03, 301)
    x0 = np.array([1e-4, -2e-4, 1e-4, 1e-5, 2e-5, -1e-5])
    v0 = np.array([0.01, 0.0, -0.02, 0.001, 0.0, 0.002])
    modal = model.free_response(t, x0, v0).coordinates
    direct = model.integrate(t, x0, v0)
    assert np.abs(modal - direct).max() <= 1e-7 * np.abs(direct).max()
    amplitude = np.array([1.0, 0.5, 0.0, 100.0, 0.0, 50.0])
    frequency = 2 * np.pi * 50.0
    steady = model.forced_response(t, amplitude, frequency)
    start = steady.coordinates[:, 0]
    start_rate = (
        model.forced_response(np.array([1e-7]), amplitude, frequency).coordinates[:, 0]
        - model.forced_response(np.array([-1e-7]), amplitude, frequency).coordinates[:, 0]
    ) / 2e-7
    direct_forced = model.integrate(t, start, start_rate, amplitude=amplitude, frequency=frequency)
    assert np.abs(steady.coordinates - direct_forced).max() <= 1e-6 * np.abs(direct_forced).max()


def test_oscillator_free_response_all_damping_regimes():
    """The single-DOF solution satisfies m x'' + c x' + k x = 0 and its initial conditions (finite differences)."""
    t = np.linspace(0.0, 0.2, 2001)
    h = t[1] - t[0]
    for c in (2.0, 20.0, 200.0):  # under-, critically, over-damped for m = 1, k = 100
        x = oscillator_free_response(1.0, c, 100.0, 0.3, -1.0, t)
        assert abs(x[0] - 0.3) < 1e-12
        assert abs((x[1] - x[0]) / h - (-1.0)) < 0.2
        x_dd = (x[2:] - 2 * x[1:-1] + x[:-2]) / h**2
        x_d = (x[2:] - x[:-2]) / (2 * h)
        assert np.abs(x_dd + c * x_d + 100.0 * x[1:-1]).max() < 1e-3 * (100.0 * 0.3)


def test_tricept_torsion_mode_is_overdamped_and_its_response_finite():
    """Table 1's damping 2000 on every wrench over-damps the twist about z (Eq. 42's root is imaginary)."""
    model = spm_vib.vibration_model(robot("tricept"))
    damped = model.damped_modes()
    modes = model.modes()
    torsion = int(np.argmax(np.abs(modes.shapes[2])))  # the mode dominated by rotation about z
    assert damped.overdamped[torsion] and damped.damping_ratio[torsion] > 1.0
    assert np.sum(damped.overdamped) == 1
    t = np.linspace(0.0, 0.01, 201)
    x0 = 1e-5 * modes.shapes[:, torsion]
    response = model.free_response(t, x0, gravity=False, clearance=False)
    assert np.all(np.isfinite(response.coordinates))
    p = response.modal[torsion]
    assert np.all(np.diff(np.sign(p[np.abs(p) > 1e-15])) == 0)  # no oscillation: never changes sign
    assert np.abs(response.coordinates - model.integrate(t, x0, gravity=False, clearance=False)).max() < 1e-3 * 1e-5
    # Long after the start the over-damped solution must still be finite (no cosh/sinh overflow).
    late = model.free_response(np.array([0.0, 1.0, 10.0]), x0, gravity=False, clearance=False)
    assert np.all(np.isfinite(late.coordinates)) and np.abs(late.coordinates[:, 1:]).max() < 1e-12


def _fit_damped_cosine(t: np.ndarray, x: np.ndarray, omega_guess: float, zeta_guess: float) -> tuple[float, float]:
    def damped(t, a, sigma, omega, phase):
        return a * np.exp(-sigma * t) * np.cos(omega * t + phase)

    scale = np.abs(x).max()
    params, _ = curve_fit(damped, t, x / scale, p0=[1.0, zeta_guess * omega_guess, omega_guess, -np.pi / 2], maxfev=20000)
    sigma, omega_d = params[1], abs(params[2])
    omega_n = np.hypot(omega_d, sigma)
    return omega_d, sigma / omega_n


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_pinocchio_simulation_oscillates_at_the_ideal_first_frequency(name):
    """Pinocchio's closed-loop simulation, locked actuators as linear spring-dampers, gravity off,
    oscillates at the ideal model's lowest damped frequency (0.5 %) with its damping ratio (5 %)."""
    mechanism = robot(name)
    model = spm_vib.vibration_model(mechanism, gravity=np.zeros(3))
    ideal = model.ideal()
    damped = ideal.damped_modes()
    shape = ideal.basis @ ideal.modes().shapes[:, 0]
    omega_d, zeta = damped.omega_d[0], damped.damping_ratio[0]
    period = 2 * np.pi / omega_d
    tree = ClosedLoopTree(mechanism)
    actuation = [w for w in mechanism.wrenches if w.spec.kind == "actuation"]
    stiffness = np.array([w.spec.stiffness for w in actuation])
    damping = np.array([w.spec.damping for w in actuation])
    original_gravity = mechanism.model.gravity.copy()
    mechanism.model.gravity.setZero()
    try:
        result = tree.simulate_locked_actuators(model.configuration, 1e-4 * omega_d * shape, 6 * period, period / 200, stiffness, damping)
    finally:
        mechanism.model.gravity = original_gravity
    signal = result.displacement @ (model.M @ shape)
    measured_omega, measured_zeta = _fit_damped_cosine(result.time, signal, omega_d, zeta)
    assert result.closure_residual < 1e-9
    assert abs(measured_omega / omega_d - 1) < 5e-3
    assert abs(measured_zeta / zeta - 1) < 5e-2


def test_serial_arm_matches_joint_space_modes():
    """UR5 as a one-chain mechanism: same natural frequencies as eig(K_theta, crba(q)) (1e-8 relative)."""
    path = distribution("example-robot-data").locate_file("cmeel.prefix/share/example-robot-data/robots/ur_description/urdf/ur5_robot.urdf")
    urdf = open(path).read()
    joints = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"]
    q_arm = np.array([0.3, -1.0, 1.4, -0.8, 1.2, 0.5])
    k = np.array([2e5, 3e5, 1.5e5, 5e4, 4e4, 3e4])
    arm_urdf, spec = serial_arm_description(urdf, joints, q_arm, k)
    ours = spm_vib.vibration_model(spm_vib.load_description(arm_urdf, spec)).modes().omega
    arm = pin.buildModelFromXML(urdf)
    q = pin.neutral(arm)
    for joint, value in zip(joints, q_arm):
        q[arm.idx_qs[arm.getJointId(joint)]] = value
    M_theta = pin.crba(arm, arm.createData(), q)
    M_theta = np.triu(M_theta) + np.triu(M_theta, 1).T
    reference = np.sqrt(scipy.linalg.eigh(np.diag(k), M_theta, eigvals_only=True))
    assert np.allclose(ours, reference, rtol=1e-8, atol=0)


def test_actuation_singular_layout_is_reported():
    """rps2_ups2 with a half-turn symmetric layout leaves one platform twist without stiffness."""
    generated = build_robot("rps2_ups2", platform_angles=[0, 90, 180, 270])
    mechanism = spm_vib.load_description(generated.urdf_xml, generated.spec)
    with pytest.raises(UnstableModelError, match="without stiffness"):
        spm_vib.vibration_model(mechanism)


def test_excitation_at_resonance_is_an_error():
    model = spm_vib.vibration_model(robot("gough_stewart"))
    undamped = spm_vib.StructuralModel("overall", model.M, model.K, np.zeros((6, 6)), np.eye(6), model.gravity_force, model.clearance_force)
    omega = undamped.modes().omega[2]
    with pytest.raises(ResonanceError):
        undamped.forced_response(np.linspace(0, 0.01, 5), np.ones(6), omega)
    with pytest.raises(ResonanceError):
        undamped.forced_vri(np.ones(6), omega)
    damped = model.forced_response(np.linspace(0, 0.01, 5), np.ones(6), model.modes().omega[2])
    assert np.all(np.isfinite(damped.coordinates))


def test_vri_closed_form_on_a_diagonal_system():
    """Eq. 51 worked by hand on a system whose modes are its coordinates: with M = diag(m),
    K = diag(k) and unit mode shapes, Phi = I, lam_i = lam_-j = 1, w_j^2 = k_j / m_j, the static
    offsets are |F_j| / k_j, so VRI_i = sqrt(sum_j (sqrt(c1^2 + c2^2 m_j / k_j) -/+ |F_j| / k_j)^2)."""
    m = np.array([2.0, 3.0, 5.0, 7.0, 11.0, 13.0])
    k = np.array([1e4, 4e4, 9e4, 1.6e5, 2.5e5, 3.6e5])
    F = np.array([10.0, -20.0, 0.0, 5.0, 0.0, -40.0])
    model = spm_vib.StructuralModel("overall", np.diag(m), np.diag(k), np.diag(0.01 * k), np.eye(6), F, np.zeros(6))
    c1, c2 = 0.5, 2.0
    dynamic = np.sqrt(c1**2 + c2**2 * m / k)
    for offset, sign in (("subtract", -1.0), ("add", 1.0)):
        expected = np.sqrt(np.sum((dynamic + sign * np.abs(F) / k) ** 2))
        np.testing.assert_allclose(list(model.vri(c1=c1, c2=c2, offset=offset).values()), expected, rtol=1e-12)
    assert list(model.vri().keys()) == list(spm_vib.DIRECTION_NAMES)
    # Forced VRI (Eq. 54): sum_j (|F_j / (k_j - m_j W^2)| + |s_j|)^2 with the same diagonal modes.
    amplitude = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    W = 30.0
    expected = np.sqrt(np.sum((np.abs(amplitude / (k - m * W**2)) + np.abs(F) / k) ** 2))
    np.testing.assert_allclose(list(model.forced_vri(amplitude, W).values()), expected, rtol=1e-12)


def test_integration_from_rest_under_a_static_load_reaches_the_static_deflection():
    """Starting from rest, the damped response under a constant force settles at K^-1 F."""
    model = spm_vib.vibration_model(robot("gough_stewart"))
    t = np.linspace(0.0, 0.5, 501)
    x = model.integrate(t, np.zeros(6))
    assert x.shape == (6, t.size) and np.all(np.isfinite(x))
    static = np.linalg.solve(model.K, model.static_force())
    np.testing.assert_allclose(x[:, -1], static, rtol=1e-3, atol=1e-3 * np.abs(static).max())
    modal = model.free_response(t, np.zeros(6)).coordinates
    np.testing.assert_allclose(modal, x, rtol=0, atol=1e-6 * np.abs(static).max())


def test_response_inputs_are_validated():
    model = spm_vib.vibration_model(robot("gough_stewart"))
    with pytest.raises(InvalidArgumentError, match="x0"):
        model.free_response(np.linspace(0, 1e-3, 3), [0.0, np.nan, 0, 0, 0, 0])
    with pytest.raises(InvalidArgumentError, match="amplitude"):
        model.forced_response(np.linspace(0, 1e-3, 3), np.ones(5), 10.0)
    with pytest.raises(InvalidArgumentError, match="gravity"):
        spm_vib.vibration_model(robot("gough_stewart"), gravity=[0.0, np.nan, -9.81])
    with pytest.raises(InvalidArgumentError, match="constraint_stiffness_scale"):
        spm_vib.vibration_model(robot("tricept"), constraint_stiffness_scale=0.0)


def test_damped_modes_with_non_proportional_damping_keep_conjugate_pairs_together():
    """Random, strongly non-proportional wrench dampings: every mode gets a conjugate pair or two
    real eigenvalues, together they are exactly the state-space eigenvalues (numpy eigvals)."""
    base = spm_vib.vibration_model(robot("gough_stewart"))
    rng = np.random.default_rng(11)
    for _ in range(200):
        c = 10.0 ** rng.uniform(2.0, 5.5, size=6)
        C = base.J.T @ np.diag(c) @ base.J
        model = spm_vib.StructuralModel("overall", base.M, base.K, C, np.eye(6), base.gravity_force, base.clearance_force)
        damped = model.damped_modes()
        pairs = damped.eigenvalues
        conjugate = np.isclose(pairs[:, 0], np.conj(pairs[:, 1]), rtol=1e-9) & (np.abs(pairs[:, 0].imag) > 0)
        both_real = np.all(pairs.imag == 0.0, axis=1)
        assert np.all(conjugate | both_real)
        assert np.array_equal(both_real, damped.overdamped)
        n = 6
        state = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(base.M, base.K), -np.linalg.solve(base.M, C)]])
        reference = np.sort_complex(np.linalg.eigvals(state))
        np.testing.assert_allclose(np.sort_complex(pairs.ravel()), reference, rtol=1e-8)
        assert np.all(np.isfinite(damped.damping_ratio)) and np.all(damped.omega_n > 0)


def _repeated_system(seed: int):
    """``M``, ``K`` (5 x 5) with natural frequencies 3, 3, 3, 5, 5 rad/s (two repeated
    eigenspaces) and a known mass-normalised modal matrix ``S``: ``M = S^-T S^-1``,
    ``K = S^-T diag(w^2) S^-1``."""
    rng = np.random.default_rng(seed)
    S = rng.normal(size=(5, 5))
    S_inv = np.linalg.inv(S)
    w2 = np.array([9.0, 9.0, 9.0, 25.0, 25.0])
    return S_inv.T @ S_inv, S_inv.T @ np.diag(w2) @ S_inv, S, w2


def test_canonical_basis_of_repeated_eigenspaces_ignores_the_solver_basis():
    """Reference: the canonical form itself. Any M-orthonormal basis of each repeated
    eigenspace (the solver's, or one turned by a random orthogonal matrix) gives the same modes
    (1e-10); within each cluster, row i of the first independent coordinate rows is zero beyond
    column i (lower triangular); the modes stay M-orthonormal eigenvectors."""
    from spm_vib.vibration.modes import canonical_repeated_basis

    M, K, S, w2 = _repeated_system(4)
    rows = np.eye(5)
    rng = np.random.default_rng(9)
    results = []
    for turn in range(3):
        basis = S.copy()
        if turn:  # another valid eigenbasis: each cluster turned by a random orthogonal matrix
            for start, end in ((0, 3), (3, 5)):
                Q = np.linalg.qr(rng.normal(size=(end - start, end - start)))[0]
                basis[:, start:end] = basis[:, start:end] @ Q
        results.append(canonical_repeated_basis(w2, basis, rows))
    for other in results[1:]:
        np.testing.assert_allclose(np.abs(other), np.abs(results[0]), rtol=0, atol=1e-10)
        np.testing.assert_allclose(other * np.sign(np.sum(other * results[0], axis=0)), results[0], rtol=0, atol=1e-10)
    shapes = results[0]
    np.testing.assert_allclose(shapes.T @ M @ shapes, np.eye(5), atol=1e-10)
    np.testing.assert_allclose(K @ shapes, M @ shapes * w2, atol=1e-9)
    # the first cluster on coordinates 0..2, the second on 0..1 (generic: the first rows are independent)
    assert abs(shapes[0, 1]) < 1e-10 and abs(shapes[0, 2]) < 1e-10 and abs(shapes[1, 2]) < 1e-10
    assert abs(shapes[0, 4]) < 1e-10
    assert min(abs(shapes[0, 0]), abs(shapes[1, 1]), abs(shapes[2, 2]), abs(shapes[0, 3]), abs(shapes[1, 4])) > 1e-3


def test_undamped_modes_fix_the_basis_of_repeated_frequencies():
    """``undamped_modes`` returns the canonical basis whatever the input's eigen-decomposition:
    the same system written in coordinates turned inside the repeated eigenspaces by an
    M-orthogonal change of basis that leaves M and K unchanged gives the same modes (1e-9)."""
    from spm_vib.vibration.modes import undamped_modes

    M, K, S, w2 = _repeated_system(6)
    reference = undamped_modes(M, K, np.zeros((5, 5)), "mass")
    np.testing.assert_allclose(reference.omega, np.sqrt(w2), rtol=1e-12)
    # the same physical system through a mass-preserving change that mixes the repeated modes
    Q = np.eye(5)
    Q[:3, :3] = np.linalg.qr(np.random.default_rng(2).normal(size=(3, 3)))[0]
    T = S @ Q @ np.linalg.inv(S)  # maps eigenvectors onto eigenvectors of the same value
    np.testing.assert_allclose(T.T @ M @ T, M, atol=1e-9)
    np.testing.assert_allclose(T.T @ K @ T, K, atol=1e-8)
    turned = undamped_modes(T.T @ M @ T, T.T @ K @ T, np.zeros((5, 5)), "mass")
    np.testing.assert_allclose(np.abs(turned.shapes), np.abs(reference.shapes), atol=1e-8)


def test_a_mass_matrix_that_is_not_positive_definite_names_its_eigenvalue():
    from spm_vib.base.errors import ModelError
    from spm_vib.vibration.modes import undamped_modes

    M = np.diag([1.0, -2.0, 3.0])
    with pytest.raises(ModelError, match=r"not positive definite \(smallest eigenvalue -2\)"):
        undamped_modes(M, np.eye(3), np.zeros((3, 3)))


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        ({"gravity": "abc"}, "gravity must be True, False or three finite numbers"),
        ({"constraint_stiffness_scale": "x"}, "constraint_stiffness_scale must be a finite number"),
        ({"constraint_stiffness_scale": True}, "constraint_stiffness_scale must be a finite number"),
        ({"constraint_stiffness_scale": 1e300}, "constraint_stiffness_scale must be <= 1e\\+12"),
        ({"constraint_stiffness_scale": 1e-300}, "constraint_stiffness_scale must be >= 1e-12"),
    ],
)
def test_model_arguments_of_the_wrong_kind_are_one_clear_error(arguments, message):
    with pytest.raises(InvalidArgumentError, match=message):
        spm_vib.vibration_model(robot("tricept"), **arguments)


def test_a_modes_failure_names_the_robot_and_pose():
    """The modes see only matrices; the one-pose model's errors name where they come from. With
    the Tricept's constraint springs 1e-12 as stiff, K u = 9.6e-6 M u along a tilt: a motion
    without stiffness at home, named as such by its modes and by its VRI."""
    mechanism = spm_vib.load_robot("tricept")
    model = spm_vib.vibration_model(mechanism, constraint_stiffness_scale=1e-12)
    with pytest.raises(UnstableModelError, match=r"^tricept at Pose\(x=0, y=0, z=0\.888, roll=0, pitch=0, yaw=0\): the stiffness matrix leaves a motion"):
        model.modes()
    with pytest.raises(UnstableModelError, match=r"^tricept at Pose\(x=0, y=0, z=0\.888"):
        model.vri()
