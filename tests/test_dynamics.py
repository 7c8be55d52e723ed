"""The platform-coordinate dynamic model against Pinocchio's closed-loop tree (docs/method.md section 11)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from _helpers import ROBOT_NAMES, assembled_poses, robot

from spm_vib.checks.pinocchio_reference import ClosedLoopTree
from spm_vib.mechanism.dynamics import mass_matrix, platform_acceleration, velocity_terms

POSES_PER_ROBOT = 4


@pytest.fixture(scope="module", params=ROBOT_NAMES)
def cases(request):
    mechanism = robot(request.param)
    tree = ClosedLoopTree(mechanism)
    poses = assembled_poses(request.param)[:POSES_PER_ROBOT]
    return request.param, mechanism, tree, [(p.config, p.kin) for p in poses]


def test_mass_matrix_equals_constrained_tree_mass_matrix(cases):
    """M = G^T M_tree G on the followable twists (all twists for gough_stewart), 1e-9 relative."""
    name, _, tree, poses = cases
    for configuration, kinematics in poses:
        T, M_ref = tree.constrained_mass_matrix(configuration.q)
        M = mass_matrix(kinematics)
        assert T.shape[1] == kinematics.followable_basis.shape[1]
        # Both bases span the same followable subspace.
        assert np.linalg.norm(T - kinematics.followable_basis @ (kinematics.followable_basis.T @ T)) < 1e-9
        if name == "gough_stewart":
            assert np.linalg.norm(M - M_ref) <= 1e-9 * np.linalg.norm(M_ref)
        assert np.linalg.norm(T.T @ (M - M_ref) @ T) <= 1e-9 * np.linalg.norm(T.T @ M_ref @ T)
        assert np.allclose(M, M.T, atol=1e-12 * np.linalg.norm(M))
        assert np.linalg.eigvalsh(M)[0] > 0.0


@pytest.mark.parametrize("name", ["gough_stewart", "tricept"])
def test_forward_dynamics_match_pinocchio(name):
    """Platform accelerations from M q'' + f(q') = G g + J_act^T tau equal Pinocchio's lcaba
    (1e-6 relative) for random velocities and actuator forces. This settles the sign of
    Appendix A's platform term: f_p = [0; v_c x w] (see spm_vib.mechanism.dynamics)."""
    mechanism = robot(name)
    tree = ClosedLoopTree(mechanism)
    rng = np.random.default_rng(7)
    for case in assembled_poses(name)[:POSES_PER_ROBOT]:
        kinematics = case.kin
        T = kinematics.followable_basis
        for _ in range(3):
            q_dot = T @ rng.normal(scale=2.0, size=T.shape[1])
            forces = rng.normal(scale=200.0, size=len(mechanism.actuated_v_indices))
            ours = platform_acceleration(kinematics, q_dot, forces)
            reference = tree.platform_acceleration(case.config.q, q_dot, forces)
            assert np.linalg.norm(ours - reference) <= 1e-6 * np.linalg.norm(reference)
            # The velocity-quadratic term moves the acceleration far more than the error, so its
            # sign is really tested (the opposite sign would fail by that much).
            f = velocity_terms(kinematics, q_dot)
            assert np.linalg.norm(np.linalg.solve(mass_matrix(kinematics), f)) > 1e3 * np.linalg.norm(ours - reference)


@pytest.mark.parametrize("name", ["gough_stewart", "tricept"])
def test_forward_dynamics_with_another_gravity_match_pinocchio(name):
    """The ``gravity`` argument reaches the dynamics: with a tilted gravity (1, -2, -9) m/s^2,
    platform accelerations at rest under actuator forces equal Pinocchio's lcaba with the
    model's gravity set to it (1e-6 relative), and differ from those with the default gravity
    by far more than that."""
    mechanism = robot(name)
    tree = ClosedLoopTree(mechanism)
    case = assembled_poses(name)[0]
    tilted = np.array([1.0, -2.0, -9.0])
    forces = np.random.default_rng(3).normal(scale=200.0, size=len(mechanism.actuated_v_indices))
    saved = tree.model.gravity.copy()
    try:
        tree.model.gravity = pin.Motion(tilted, np.zeros(3))
        reference = tree.platform_acceleration(case.config.q, np.zeros(6), forces)
    finally:
        tree.model.gravity = saved
    ours = platform_acceleration(case.kin, np.zeros(6), forces, gravity=tilted)
    assert np.linalg.norm(ours - reference) <= 1e-6 * np.linalg.norm(reference)
    default = platform_acceleration(case.kin, np.zeros(6), forces)
    assert np.linalg.norm(default - reference) > 1e3 * np.linalg.norm(ours - reference)


def test_constraint_dynamics_agrees_with_lcaba_on_point_closures():
    """For gough_stewart (point anchors only, no massless tip) pin.constraintDynamics, with
    constraint datas of its own, agrees with lcaba (1e-9 relative)."""
    import pinocchio as pin

    mechanism = robot("gough_stewart")
    tree = ClosedLoopTree(mechanism)
    rng = np.random.default_rng(3)
    q = mechanism.home.q
    _, G = tree.velocity_basis(q)
    data, datas = mechanism.model.createData(), tree.new_constraint_datas()
    pin.initConstraintDynamics(mechanism.model, data, tree.rigid, datas)
    for _ in range(3):
        v = G @ rng.normal(size=6)
        tau = np.zeros(mechanism.model.nv)
        tau[list(mechanism.actuated_v_indices)] = rng.normal(scale=100.0, size=6)
        a_lcaba = tree.forward_dynamics(q, v, tau)
        a_cd = pin.constraintDynamics(mechanism.model, data, q, v, tau, tree.rigid, datas)
        assert np.linalg.norm(a_lcaba - a_cd) <= 1e-9 * np.linalg.norm(a_cd)
