"""Chain-wise kinematics against Pinocchio and against finite differences of the assembly."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from _helpers import (
    FD_STEP,
    FEWER_DOF_ROBOTS,
    SEEDS,
    assembled_poses,
    com_model,
    coordinate_rate_map,
    finite_differences,
    forward,
    platform_com,
    random_followable,
    read_robot,
    robot,
    swap,
    urdf_joints,
    with_floating_joint_origin,
)

from spm_vib.base.pose import Pose
from spm_vib.mechanism.assembly import assemble
from spm_vib.mechanism.kinematics import mechanism_kinematics
from spm_vib.mechanism.loading import load_description
from spm_vib.vibration.model import vibration_model

VELOCITY_TOL = 1e-9


def _rng(robot_name: str, salt: int) -> np.random.Generator:
    return np.random.default_rng(SEEDS[robot_name] + salt)


def _skew(r):
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


# --- followable basis and chain Jacobians --------------------------------------------------


def test_followable_basis_is_orthonormal_with_dof_columns(mechanism, poses):
    for case in poses:
        T = case.kin.followable_basis
        assert T.shape == (6, mechanism.spec.dof)
        np.testing.assert_allclose(T.T @ T, np.eye(T.shape[1]), rtol=0, atol=1e-12)


def test_platform_twist_map(mechanism, poses):
    """``J_p``: ``[w; v_o] = J_p [w; v_c]`` with ``v_o = v_c + c x w`` (c = mass centre)."""
    for case in poses:
        data = forward(mechanism.model, case.config.q)
        c = platform_com(mechanism, data.oMi[mechanism.platform_joint_id])
        expected = np.block([[np.eye(3), np.zeros((3, 3))], [_skew(c), np.eye(3)]])
        np.testing.assert_allclose(case.kin.J_p, expected, rtol=0, atol=1e-12)
        np.testing.assert_allclose(case.kin.platform.com, c, rtol=0, atol=1e-12)


def test_chain_screws_match_urdf_geometry(mechanism, poses):
    """Each joint screw from its URDF axis and the Pinocchio joint placement; a point closure
    adds the revolute triad (world x, y, z) through the platform frame origin."""
    joints = urdf_joints(mechanism.urdf_xml)
    for case in poses:
        data = forward(mechanism.model, case.config.q)
        for chain, ck in zip(mechanism.chains, case.kin.chains):
            columns = []
            for name in chain.spec.joints:
                joint_type, axis = joints[name]
                M = data.oMi[mechanism.model.getJointId(name)]
                a = M.rotation @ axis
                if joint_type == "prismatic":
                    columns.append(np.concatenate([np.zeros(3), a]))
                else:
                    assert joint_type == "revolute"
                    columns.append(np.concatenate([a, np.cross(M.translation, a)]))
            if chain.is_point_closure:
                s = data.oMf[chain.platform_frame_id].translation
                columns += [np.concatenate([e, np.cross(s, e)]) for e in np.eye(3)]
            np.testing.assert_allclose(ck.screws, np.column_stack(columns), rtol=0, atol=1e-12)


def test_chains_follow_followable_twists(robot_name, poses):
    """``J_i w_i = V_p`` for ``q_dot = T x``, every chain."""
    rng = _rng(robot_name, 1)
    for case in poses:
        for _ in range(3):
            q_dot = random_followable(case.kin, rng)
            V_p = case.kin.J_p @ q_dot
            for ck in case.kin.chains:
                w_i = ck.joint_rates(V_p)
                assert w_i.shape == (ck.screws.shape[1],)
                np.testing.assert_allclose(ck.screws @ w_i, V_p, rtol=0, atol=1e-10)
                assert ck.follow_error(V_p) < 1e-10


@pytest.mark.parametrize("name", FEWER_DOF_ROBOTS)
def test_non_followable_velocity_is_not_followed(name):
    """A ``q_dot`` orthogonal to ``span(T)`` breaks at least one chain (fewer-DOF robots; on a
    6-DOF robot every velocity is followable)."""
    rng = _rng(name, 2)
    for case in assembled_poses(name):
        T = case.kin.followable_basis
        q_dot = rng.standard_normal(6)
        q_dot -= T @ (T.T @ q_dot)
        V_p = case.kin.J_p @ q_dot
        worst = max(ck.follow_error(V_p) for ck in case.kin.chains)
        assert worst > 1e-3 * np.linalg.norm(V_p)


# --- bodies and link velocities against Pinocchio -----------------------------------------


def test_bodies_mass_properties(mechanism, poses):
    model, com_frames = com_model(mechanism)
    case = poses[0]
    bodies = case.kin.bodies
    assert {b.name for b in bodies} == set(com_frames), "every massive moving link is a Body"
    total = sum(model.inertias[j].mass for j in range(1, model.njoints))
    assert abs(sum(b.mass for b in bodies) - total) < 1e-12
    data = forward(model, case.config.q)
    for body in bodies:
        np.testing.assert_allclose(body.com, data.oMf[com_frames[body.name]].translation, rtol=0, atol=1e-12)
        joint_id = model.frames[model.getFrameId(body.name, pin.BODY)].parentJoint
        world = data.oMi[joint_id].act(model.inertias[joint_id])
        assert abs(body.mass - world.mass) < 1e-12
        np.testing.assert_allclose(body.inertia, world.inertia, rtol=0, atol=1e-12)


def test_link_velocities_match_pinocchio(robot_name, mechanism, poses):
    """Drive the tree with ``kin.tree_velocity(q_dot)``; every body's twist, angular velocity and
    mass-centre velocity maps agree with Pinocchio's frame velocities."""
    model, com_frames = com_model(mechanism)
    rng = _rng(robot_name, 3)
    for case in poses:
        q_dot = random_followable(case.kin, rng)
        v = case.kin.tree_velocity(q_dot)
        data = forward(model, case.config.q, v)
        for body in case.kin.bodies:
            body_frame = model.getFrameId(body.name, pin.BODY)
            twist = swap(pin.getFrameVelocity(model, data, body_frame, pin.WORLD).vector)
            np.testing.assert_allclose(body.twist_map @ q_dot, twist, rtol=0, atol=VELOCITY_TOL, err_msg=f"{body.name} pose {case.index}")
            np.testing.assert_allclose(body.angular_map @ q_dot, twist[0:3], rtol=0, atol=VELOCITY_TOL)
            v_com = pin.getFrameVelocity(model, data, com_frames[body.name], pin.LOCAL_WORLD_ALIGNED).linear
            np.testing.assert_allclose(body.com_velocity_map @ q_dot, v_com, rtol=0, atol=VELOCITY_TOL, err_msg=f"{body.name} pose {case.index}")
        # The platform moves at q_dot itself: angular velocity w, mass-centre velocity v_c.
        platform_com_frame = com_frames[mechanism.spec.platform]
        v_c = pin.getFrameVelocity(model, data, platform_com_frame, pin.LOCAL_WORLD_ALIGNED)
        np.testing.assert_allclose(v_c.angular, q_dot[0:3], rtol=0, atol=VELOCITY_TOL)
        np.testing.assert_allclose(v_c.linear, q_dot[3:6], rtol=0, atol=VELOCITY_TOL)


def test_a_models_kinematics_made_when_read_match_pinocchio(robot_name, mechanism, poses):
    """``VibrationModel.kinematics``, made from its stack's row only when read, at poses off
    home: Pinocchio's joint Jacobians, and every body's twist and mass-centre velocity maps
    against Pinocchio's frame velocities of the tree driven by a followable ``q_dot``."""
    model_com, com_frames = com_model(mechanism)
    rng = _rng(robot_name, 5)
    for case in poses[1:4]:
        model = vibration_model(mechanism, case.target, initial_q=case.config.q)
        assert "kinematics" not in model.__dict__
        kin = model.kinematics
        assert model.kinematics is kin and kin.configuration is model.configuration
        assert kin.label == model.label == f"{mechanism.name} at {model.configuration.pose}"
        q = model.configuration.q
        data = mechanism.model.createData()
        pin.computeJointJacobians(mechanism.model, data, q)
        np.testing.assert_allclose(kin.tree_jacobians, data.J, rtol=0, atol=VELOCITY_TOL)
        q_dot = random_followable(kin, rng)
        data = forward(model_com, q, kin.tree_velocity(q_dot))
        for body in kin.bodies:
            twist = swap(pin.getFrameVelocity(model_com, data, model_com.getFrameId(body.name, pin.BODY), pin.WORLD).vector)
            np.testing.assert_allclose(body.twist_map @ q_dot, twist, rtol=0, atol=VELOCITY_TOL, err_msg=f"{body.name} pose {case.index}")
            v_com = pin.getFrameVelocity(model_com, data, com_frames[body.name], pin.LOCAL_WORLD_ALIGNED).linear
            np.testing.assert_allclose(body.com_velocity_map @ q_dot, v_com, rtol=0, atol=VELOCITY_TOL, err_msg=f"{body.name} pose {case.index}")


def test_tree_velocity_satisfies_closure(robot_name, mechanism, poses):
    """Chain frame and platform frame move together: at the point (point closure), 6D (weld)."""
    model = mechanism.model
    rng = _rng(robot_name, 4)
    for case in poses:
        q_dot = random_followable(case.kin, rng)
        data = forward(model, case.config.q, case.kin.tree_velocity(q_dot))
        for chain in mechanism.chains:
            v_chain = pin.getFrameVelocity(model, data, chain.chain_frame_id, pin.LOCAL_WORLD_ALIGNED)
            v_platform = pin.getFrameVelocity(model, data, chain.platform_frame_id, pin.LOCAL_WORLD_ALIGNED)
            n = 3 if chain.is_point_closure else 6
            np.testing.assert_allclose(v_chain.vector[:n], v_platform.vector[:n], rtol=0, atol=VELOCITY_TOL, err_msg=chain.name)


@pytest.mark.parametrize("name", ["gough_stewart", "a3_head"])
def test_tree_velocity_with_offset_floating_joint(name):
    """The free-flyer velocity is right when the floating joint has a URDF origin: the platform
    mass centre moves at v_c and the platform turns at w; the chains stay closed."""
    urdf, spec = read_robot(name)
    mech = load_description(with_floating_joint_origin(urdf), spec)
    target = Pose.from_vector([0.01, -0.02, 0.8, 0.03, 0.0, -0.02]) if name == "gough_stewart" else {"z": 0.72, "roll": 0.05, "pitch": -0.03}
    config = assemble(mech, target)
    kin = mechanism_kinematics(mech, config)
    q_dot = random_followable(kin, np.random.default_rng(5))
    model = pin.Model(mech.model)
    joint = mech.platform_joint_id
    com_frame = model.addFrame(pin.Frame("test_com", joint, mech.platform_frame_id, pin.SE3(np.eye(3), model.inertias[joint].lever), pin.OP_FRAME))
    data = forward(model, config.q, kin.tree_velocity(q_dot))
    v = pin.getFrameVelocity(model, data, com_frame, pin.LOCAL_WORLD_ALIGNED)
    np.testing.assert_allclose(v.angular, q_dot[0:3], rtol=0, atol=VELOCITY_TOL)
    np.testing.assert_allclose(v.linear, q_dot[3:6], rtol=0, atol=VELOCITY_TOL)
    for chain in mech.chains:
        a = pin.getFrameVelocity(model, data, chain.chain_frame_id, pin.LOCAL_WORLD_ALIGNED).linear
        b = pin.getFrameVelocity(model, data, chain.platform_frame_id, pin.LOCAL_WORLD_ALIGNED).linear
        np.testing.assert_allclose(a, b, rtol=0, atol=VELOCITY_TOL)


# --- finite differences of the assembly ---------------------------------------------------


def test_tree_velocity_matches_finite_difference(robot_name):
    """Re-assemble at the platform displaced by ``+-h q_dot`` (h = 1e-6); the central difference
    of the configuration equals ``kin.tree_velocity(q_dot)`` to 1e-6 relative."""
    for fd in finite_differences(robot_name):
        # The re-assembled platform is the displaced one (for fewer DOFs: the dependent
        # coordinates follow), to second order in h.
        assert fd.placement_error < 1e-9
        v = fd.case.kin.tree_velocity(fd.q_dot)
        error = np.linalg.norm(fd.v_fd - v) / np.linalg.norm(v)
        assert error < 1e-6, f"pose {fd.case.index}: relative error {error:.3g}"


@pytest.mark.parametrize("robot_name", FEWER_DOF_ROBOTS)
def test_parasitic_motion_is_followable(robot_name):
    """Displace one independent coordinate by +-h and read the platform motion (dependent
    coordinates included): that ``q_dot`` lies in ``span(T)``, and is the followable velocity
    whose independent-coordinate rates are that unit vector."""
    mech = robot(robot_name)
    h = FD_STEP
    names = mech.spec.independent_coordinates
    for case in assembled_poses(robot_name):
        T = case.kin.followable_basis
        data = forward(mech.model, case.config.q)
        C = coordinate_rate_map(mech, data.oMf[mech.platform_frame_id], platform_com(mech, data.oMi[mech.platform_joint_id]))
        predicted = T @ np.linalg.solve(C @ T, np.eye(len(names)))  # columns: per unit coordinate rate
        measured = []
        for k, name in enumerate(names):
            ends = []
            for sign in (+1.0, -1.0):
                target = dict(case.requested)
                target[name] += sign * h
                q = assemble(mech, target, initial_q=case.config.q).q
                d = forward(mech.model, q)
                ends.append((d.oMf[mech.platform_frame_id].rotation.copy(), platform_com(mech, d.oMi[mech.platform_joint_id])))
            (R_plus, c_plus), (R_minus, c_minus) = ends
            q_dot = np.concatenate([pin.log3(R_plus @ R_minus.T), c_plus - c_minus]) / (2 * h)
            residual = np.linalg.norm(q_dot - T @ (T.T @ q_dot)) / np.linalg.norm(q_dot)
            assert residual < 1e-6, f"pose {case.index}, {name}: out of span(T) by {residual:.3g}"
            np.testing.assert_allclose(q_dot, predicted[:, k], rtol=0, atol=1e-6 * np.linalg.norm(q_dot))
            measured.append(q_dot)
        # The independent coordinates span every followable motion.
        assert np.linalg.matrix_rank(np.column_stack(measured), tol=1e-6) == T.shape[1]


def test_a3_head_has_parasitic_motions():
    """a3_head (independent z, roll, pitch): every followable motion that changes them also moves
    the dependent x, y, yaw, as the closure dictates (checked against the FD above)."""
    mech = robot("a3_head")
    for case in assembled_poses("a3_head"):
        data = forward(mech.model, case.config.q)
        M = data.oMf[mech.platform_frame_id]
        c = platform_com(mech, data.oMi[mech.platform_joint_id])
        T = case.kin.followable_basis
        dependent_rates = coordinate_rate_map(mech, M, c, ("x", "y", "yaw")) @ T
        assert np.max(np.abs(dependent_rates)) > 1e-3, f"pose {case.index}"


# --- rank threshold of a chain Jacobian (mutation testing, issue 8) -------------------------


def _chain_with_singular_values(singular_values: list[float], seed: int) -> tuple[object, np.ndarray]:
    """A 6-screw weld chain whose screws ``U diag(s) V^T`` have the given singular values
    (random orthogonal ``U``, ``V``): the reference is the construction itself."""
    from types import SimpleNamespace

    rng = np.random.default_rng(seed)
    U, _ = np.linalg.qr(rng.standard_normal((6, 6)))
    V, _ = np.linalg.qr(rng.standard_normal((6, 6)))
    weld = SimpleNamespace(type="weld", n_screws=0, chain_frame_id=0, other_frame_id=1, on_platform=True)
    chain = SimpleNamespace(
        name="crafted",
        v_indices=tuple(range(6)),
        joint_ids=tuple(range(1, 7)),
        closures=(weld,),
        supports=tuple(tuple(range(k + 1)) for k in range(6)),
    )
    return chain, U @ np.diag(singular_values) @ V.T


#: Frame placements and parent joints for the crafted chain: its weld's chain-side frame is on its last joint.
_CRAFTED_FRAMES = (np.zeros((2, 3)), np.array([np.eye(3), np.eye(3)]), np.array([6, 0]))


@pytest.mark.parametrize("largest, second", [(10.0, 1.0), (1.0, 1.0), (0.1, 0.05)])
def test_chain_rank_threshold_is_the_smallest_over_the_largest_singular_value(largest, second):
    """docs/conventions.md: a matrix is rank deficient when its smallest singular value is
    below RANK_RATIO (1e-9) times its largest. Chains built with known singular values (closed
    form) just below (0.5 RANK_RATIO) and above (2 RANK_RATIO) the threshold: the first is a
    SingularPoseError naming the chain, the second is inverted (``J J^-1 = I`` to 1e-6, the
    condition number being 5e8)."""
    from spm_vib.base.conventions import RANK_RATIO
    from spm_vib.base.errors import SingularPoseError
    from spm_vib.mechanism.kinematics import _chain_kinematics

    middle = [second, second, second, second]
    chain, jacobians = _chain_with_singular_values([largest, *middle, 0.5 * RANK_RATIO * largest], seed=1)
    with pytest.raises(SingularPoseError, match="'crafted' is singular"):
        _chain_kinematics(chain, jacobians, *_CRAFTED_FRAMES, np.eye(6), np.eye(6), "test")
    chain, jacobians = _chain_with_singular_values([largest, *middle, 2.0 * RANK_RATIO * largest], seed=2)
    kinematics = _chain_kinematics(chain, jacobians, *_CRAFTED_FRAMES, np.eye(6), np.eye(6), "test")
    assert np.allclose(kinematics.screws @ kinematics.inverse, np.eye(6), atol=1e-6)
