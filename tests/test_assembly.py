"""Closed-loop assembly: closure, requested coordinates, joint limits (Pinocchio as reference)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from _helpers import (
    FEWER_DOF_ROBOTS,
    N_POSES,
    assembled_poses,
    coordinate_error,
    coordinates_of,
    forward,
    read_robot,
    robot,
    with_floating_joint_origin,
)

from spm_vib.base.errors import UnreachablePoseError
from spm_vib.base.pose import Pose
from spm_vib.mechanism.assembly import assemble
from spm_vib.mechanism.loading import load_description

RESIDUAL = 1e-10


def test_enough_poses(poses):
    assert len(poses) == N_POSES >= 10


def test_closure_residuals(poses):
    for case in poses:
        assert len(case.config.closure_residuals) == len(case.kin.mechanism.chains)
        assert case.config.residual < RESIDUAL, f"pose {case.index}: {case.config.closure_residuals}"


def test_closure_recomputed_with_pinocchio(mechanism, poses):
    """Point closure: chain frame origin on platform frame origin; weld: also the rotation."""
    for case in poses:
        data = forward(mechanism.model, case.config.q)
        for chain in mechanism.chains:
            M_chain = data.oMf[chain.chain_frame_id]
            M_platform = data.oMf[chain.platform_frame_id]
            distance = np.linalg.norm(M_chain.translation - M_platform.translation)
            assert distance < RESIDUAL, f"pose {case.index}, chain {chain.name}: {distance:.3g} m"
            if not chain.is_point_closure:
                angle = np.linalg.norm(pin.log3(M_chain.rotation.T @ M_platform.rotation))
                assert angle < RESIDUAL, f"pose {case.index}, chain {chain.name}: {angle:.3g} rad"


def test_assembled_pose_reproduces_requested_coordinates(mechanism, poses):
    for case in poses:
        placement = forward(mechanism.model, case.config.q).oMf[mechanism.platform_frame_id]
        reached = coordinates_of(placement, mechanism.spec.tool_point)
        assert coordinate_error(case.requested, reached) < 1e-10, f"pose {case.index}"
        # Configuration.pose is the platform frame of config.q.
        np.testing.assert_allclose(case.config.pose.position, placement.translation, rtol=0, atol=1e-12)
        np.testing.assert_allclose(case.config.pose.rotation, placement.rotation, rtol=0, atol=1e-12)


def test_joints_inside_their_limits(mechanism, poses):
    model = mechanism.model
    for case in poses:
        for chain in mechanism.chains:
            for i in chain.q_indices:
                assert model.lowerPositionLimit[i] - 1e-12 <= case.config.q[i] <= model.upperPositionLimit[i] + 1e-12


def test_quaternion_is_normalised(mechanism, poses):
    i = mechanism.model.idx_qs[mechanism.platform_joint_id]
    for case in poses:
        assert abs(np.linalg.norm(case.config.q[i + 3 : i + 7]) - 1.0) < 1e-12


def test_home_pose(mechanism):
    config = assemble(mechanism)
    placement = forward(mechanism.model, config.q).oMf[mechanism.platform_frame_id]
    home = mechanism.spec.home_pose
    np.testing.assert_allclose(placement.translation, home.position, rtol=0, atol=1e-10)
    np.testing.assert_allclose(placement.rotation, home.rotation, rtol=0, atol=1e-10)


def test_cold_and_warm_start_agree(mechanism, poses):
    """The same target from the home configuration and from the previous pose: same q."""
    for case in poses[:3]:
        cold = assemble(mechanism, case.target)
        diff = pin.difference(mechanism.model, cold.q, case.config.q)
        assert np.max(np.abs(diff)) < 1e-9


@pytest.mark.parametrize("name", FEWER_DOF_ROBOTS)
def test_pose_target_for_fewer_dof_robot(name):
    """A fewer-DOF robot also takes a full Pose (its reached pose), and rejects a Pose whose
    dependent coordinates it cannot reach."""
    mechanism = robot(name)
    case = assembled_poses(name)[0]
    again = assemble(mechanism, case.config.pose, initial_q=case.config.q)
    assert np.max(np.abs(pin.difference(mechanism.model, again.q, case.config.q))) < 1e-9
    assert "yaw" not in mechanism.spec.independent_coordinates  # yaw is dependent on every bundled one
    wrong = Pose(case.config.pose.position, case.config.pose.rpy + np.array([0.0, 0.0, 0.05]))
    with pytest.raises(UnreachablePoseError, match=name):
        assemble(mechanism, wrong, initial_q=case.config.q)


def test_six_dof_pose_with_offset_floating_joint():
    """A floating joint with a URDF origin (translation and rotation): the platform frame still
    lands on the requested pose (regression: the origin used to be ignored)."""
    urdf, spec = read_robot("gough_stewart")
    mech = load_description(with_floating_joint_origin(urdf), spec)
    assert not mech.model.jointPlacements[mech.platform_joint_id].isIdentity()
    for target in (mech.spec.home_pose, Pose.from_vector([0.01, -0.02, 0.8, 0.03, 0.0, -0.02])):
        config = assemble(mech, target)
        placement = forward(mech.model, config.q).oMf[mech.platform_frame_id]
        np.testing.assert_allclose(placement.translation, target.position, rtol=0, atol=1e-10)
        np.testing.assert_allclose(placement.rotation, target.rotation, rtol=0, atol=1e-10)
        assert config.residual < RESIDUAL
