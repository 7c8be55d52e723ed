"""The wrench system: unit wrenches, reciprocity, deformation rows, a singular layout."""

from __future__ import annotations

import copy

import numpy as np
import pytest
from _helpers import (
    ROBOT_NAMES,
    ROBOTS_WITH_CONSTRAINT_WRENCHES,
    assembled_poses,
    finite_differences,
    forward,
    robot,
    urdf_joints,
)

from spm_vib.base.errors import DescriptionError, InvalidArgumentError
from spm_vib.description.builder import build_robot
from spm_vib.mechanism.assembly import assemble
from spm_vib.mechanism.kinematics import mechanism_kinematics
from spm_vib.mechanism.loading import load_description
from spm_vib.mechanism.wrench_system import (
    check_wrench_reciprocity,
    deformation_jacobian,
    unit_wrenches,
)

RECIPROCITY_TOL = 1e-9
ROW_TOL = 1e-9


def _power(wrench: np.ndarray, twists: np.ndarray) -> np.ndarray:
    """Reciprocal product ``f . v_o + m_o . w`` of a wrench ``[f; m_o]`` and twists ``[w; v_o]``."""
    return wrench[0:3] @ twists[3:6] + wrench[3:6] @ twists[0:3]


def _world_axis(mechanism, data, joints, name):
    _, axis = joints[name]
    return data.oMi[mechanism.model.getJointId(name)].rotation @ axis


def _expected_direction(mechanism, data, joints, direction) -> np.ndarray:
    """A wrench's unit direction from the URDF joint axes and Pinocchio's frame placements."""
    model = mechanism.model
    frame = lambda name: data.oMf[model.getFrameId(name)]  # noqa: E731
    if direction.along_joint is not None:
        d = _world_axis(mechanism, data, joints, direction.along_joint)
    elif direction.normal_to is not None:
        d = np.cross(*(_world_axis(mechanism, data, joints, j) for j in direction.normal_to))
    elif direction.normal_to_plane is not None:
        p1, p2, p3 = (frame(name).translation for name in direction.normal_to_plane)
        d = np.cross(p2 - p1, p3 - p1)
    elif direction.vector is not None:
        d = frame(direction.frame).rotation @ np.array(direction.vector)
    else:
        d = frame(direction.to_frame).translation - frame(direction.from_frame).translation
    return d / np.linalg.norm(d)


def _check_unit_wrenches(mechanism, poses) -> set[str]:
    """Each unit wrench of each pose against its closed form; returns the direction kinds met."""
    joints = urdf_joints(mechanism.urdf_xml)
    model = mechanism.model
    kinds = set()
    for case in poses:
        data = forward(model, case.config.q)
        W = unit_wrenches(case.kin)
        assert W.shape == (6, len(mechanism.spec.wrenches))
        for n, wrench in enumerate(mechanism.spec.wrenches):
            if wrench.type == "joint":  # dual of the locked joint: W o $_k = delta_jk on the chain
                chain = mechanism.chains[mechanism.wrenches[n].chain]
                products = _power(W[:, n], case.kin.chains[chain.index].screws)
                np.testing.assert_allclose(products, np.eye(len(products))[mechanism.wrenches[n].joint_position], atol=1e-12)
                continue
            kinds |= {field for field in ("along_joint", "normal_to", "normal_to_plane", "vector", "to_frame") if getattr(wrench.direction, field) is not None}
            d = _expected_direction(mechanism, data, joints, wrench.direction)
            if wrench.type == "force":
                r = data.oMf[model.getFrameId(wrench.point)].translation
                expected = np.concatenate([d, np.cross(r, d)])
            else:
                expected = np.concatenate([np.zeros(3), d])
            np.testing.assert_allclose(W[:, n], expected, rtol=0, atol=1e-12, err_msg=f"{wrench.name}, pose {case.index}")
    return kinds


def test_unit_wrenches_match_geometry(mechanism, poses):
    """Each unit wrench from the URDF joint axes and Pinocchio frame placements."""
    _check_unit_wrenches(mechanism, poses)


@pytest.mark.parametrize("name", ["rrr3_planar", "rrr3_spherical"])
def test_unit_wrenches_fixed_in_a_frame_match_geometry(name):
    """The robots whose wrench directions are vectors fixed in a link's axes."""
    assert "vector" in _check_unit_wrenches(robot(name), assembled_poses(name))


def test_tricept_pu_wrenches_are_the_papers_at_home():
    """k4, k5: forces through the U centre along the U axes; k6: torque about the P axis (at home;
    away from home k5, k6 are the reciprocal normals)."""
    mech = robot("tricept")
    kin = mechanism_kinematics(mech, mech.home)
    data = forward(mech.model, mech.home.q)
    joints = urdf_joints(mech.urdf_xml)
    W = unit_wrenches(kin)
    names = [w.name for w in mech.wrenches]
    centre = data.oMi[mech.model.getJointId("leg4_u1")].translation
    for wrench, joint in (("leg4_force_u1", "leg4_u1"), ("leg4_force_u2", "leg4_u2")):
        a = _world_axis(mech, data, joints, joint)
        w = W[:, names.index(wrench)]
        assert abs(abs(w[0:3] @ a) - 1.0) < 1e-12
        np.testing.assert_allclose(w[3:6], np.cross(centre, w[0:3]), atol=1e-12)
    t = W[:, names.index("leg4_torque_p")]
    np.testing.assert_allclose(t[0:3], 0.0, atol=1e-15)
    assert abs(abs(t[3:6] @ _world_axis(mech, data, joints, "leg4_p")) - 1.0) < 1e-12


def test_actuation_wrenches_reciprocal_to_passive_screws(mechanism, poses):
    for case in poses:
        W = unit_wrenches(case.kin)
        for n, wrench in enumerate(mechanism.wrenches):
            if wrench.spec.kind != "actuation":
                continue
            products = _power(W[:, n], case.kin.chains[wrench.chain].screws)
            locked = wrench.joint_position
            assert abs(products[locked]) > 1e-3, f"{wrench.name} does no work on its own joint"
            others = np.delete(products, locked)
            assert np.max(np.abs(others)) < RECIPROCITY_TOL, f"{wrench.name}, pose {case.index}: {others}"


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_constraint_wrenches_reciprocal_to_every_chain_screw(name):
    mech = robot(name)
    for case in assembled_poses(name):
        W = unit_wrenches(case.kin)
        for n, wrench in enumerate(mech.wrenches):
            if wrench.spec.kind != "constraint":
                continue
            products = _power(W[:, n], case.kin.chains[wrench.chain].screws)
            assert np.max(np.abs(products)) < RECIPROCITY_TOL, f"{wrench.name}, pose {case.index}: {products}"


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_check_wrench_reciprocity_passes_at_every_pose(name):
    for case in assembled_poses(name):
        check_wrench_reciprocity(case.kin)


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_paper_rows_equal_reciprocal_rows_on_followable_motions(name):
    for case in assembled_poses(name):
        T = case.kin.followable_basis
        paper = deformation_jacobian(case.kin, rows="paper")
        reciprocal = deformation_jacobian(case.kin, rows="reciprocal")
        np.testing.assert_allclose(paper @ T, reciprocal @ T, rtol=0, atol=ROW_TOL, err_msg=f"pose {case.index}")


@pytest.mark.parametrize("name", ROBOT_NAMES)
def test_constraint_rows_equal_for_every_velocity(name):
    mech = robot(name)
    constraint = [n for n, w in enumerate(mech.wrenches) if w.spec.kind == "constraint"]
    for case in assembled_poses(name):
        paper = deformation_jacobian(case.kin, rows="paper")
        reciprocal = deformation_jacobian(case.kin, rows="reciprocal")
        np.testing.assert_allclose(paper[constraint], reciprocal[constraint], rtol=0, atol=ROW_TOL, err_msg=f"pose {case.index}")


def test_reciprocal_rows_are_wrench_power_on_platform_twist(mechanism, poses):
    """``reciprocal`` row n times ``q_dot`` = ``W_n o (J_p q_dot)``."""
    rng = np.random.default_rng(7)
    for case in poses:
        W = unit_wrenches(case.kin)
        q_dot = rng.standard_normal(6)
        twist = case.kin.J_p @ q_dot
        expected = np.array([_power(W[:, n], twist) for n in range(6)])
        np.testing.assert_allclose(deformation_jacobian(case.kin, rows="reciprocal") @ q_dot, expected, rtol=0, atol=1e-12)


def test_actuation_rows_are_locked_joint_rates(robot_name, mechanism):
    """On a followable motion, an actuation row gives the rate of its locked joint, measured by
    finite differences of the assembly (paper and reciprocal rows alike)."""
    for fd in finite_differences(robot_name):
        scale = np.linalg.norm(fd.v_fd)
        for rows in ("paper", "reciprocal"):
            J = deformation_jacobian(fd.case.kin, rows=rows)
            for n, wrench in enumerate(mechanism.wrenches):
                if wrench.spec.kind != "actuation":
                    continue
                chain = mechanism.chains[wrench.chain]
                rate = fd.v_fd[chain.v_indices[wrench.joint_position]]
                assert abs(J[n] @ fd.q_dot - rate) < 1e-6 * scale, f"{rows} row {wrench.name}, pose {fd.case.index}"


@pytest.mark.parametrize("name", ROBOTS_WITH_CONSTRAINT_WRENCHES)
def test_paper_constraint_rows_vanish_on_followable_motions(name):
    """A followable motion does not deform a constraint wrench (platform and link move alike)."""
    constraint = [n for n, w in enumerate(robot(name).wrenches) if w.spec.kind == "constraint"]
    assert constraint
    for case in assembled_poses(name):
        J = deformation_jacobian(case.kin, rows="paper")
        np.testing.assert_allclose(J[constraint] @ case.kin.followable_basis, 0.0, rtol=0, atol=ROW_TOL)


def test_deformation_jacobian_rejects_unknown_rows(poses):
    with pytest.raises(InvalidArgumentError, match="paper, reciprocal"):
        deformation_jacobian(poses[0].kin, rows="bogus")


def test_non_reciprocal_constraint_wrench_is_rejected():
    """An RPS constraint force turned along the leg does work on the leg's prismatic joint."""
    generated = build_robot("a3_head")
    spec = copy.deepcopy(generated.spec)
    index = next(i for i, w in enumerate(spec["wrenches"]) if w["name"] == "leg1_constraint")
    spec["wrenches"][index]["direction"] = {"from": "leg1_r", "to": "leg1_upper"}
    with pytest.raises(DescriptionError) as excinfo:
        load_description(generated.urdf_xml, spec)
    error = excinfo.value
    assert type(error) is DescriptionError
    assert error.field == f"wrenches[{index}]"
    assert "'leg1_constraint'" in str(error)
    assert "'leg1_p'" in str(error)
    assert "not reciprocal" in str(error)
    assert error.wrench == "leg1_constraint" and error.chain == "leg1" and abs(error.value) > 1e-6  # the fields name it too


def test_actuation_wrench_doing_no_work_is_rejected():
    """An actuation force along the R axis does no work on its locked prismatic joint."""
    generated = build_robot("a3_head")
    spec = copy.deepcopy(generated.spec)
    index = next(i for i, w in enumerate(spec["wrenches"]) if w["name"] == "leg2_actuation")
    spec["wrenches"][index]["direction"] = {"along_joint": "leg2_r"}
    with pytest.raises(DescriptionError) as excinfo:
        load_description(generated.urdf_xml, spec)
    assert excinfo.value.field == f"wrenches[{index}]"
    assert "'leg2_actuation'" in str(excinfo.value) and "'leg2_p'" in str(excinfo.value)


# --- a singular layout ------------------------------------------------------------------------


def test_half_turn_symmetric_rps2_ups2_is_actuation_singular():
    """platform_angles [0, 90, 180, 270]: documented as actuation-singular at every height.

    Loading and the kinematics raise nothing; the singularity shows in the deformation
    Jacobian: rank 5, and the lost direction is a followable motion (a motion with no
    stiffness)."""
    generated = build_robot("rps2_ups2", platform_angles=[0, 90, 180, 270])
    mech = load_description(generated.urdf_xml, generated.spec)
    kins = [mechanism_kinematics(mech, mech.home)]
    for z in (0.66, 0.70, 0.74):
        for x in (0.0, 0.02):
            kins.append(mechanism_kinematics(mech, assemble(mech, {"x": x, "z": z, "roll": 0.0, "pitch": 0.0})))
    for kin in kins:
        T = kin.followable_basis
        assert T.shape[1] == 4
        for rows in ("paper", "reciprocal"):
            J = deformation_jacobian(kin, rows=rows)
            assert np.linalg.matrix_rank(J) == 5
            # The motion without stiffness is one the chains allow.
            assert np.linalg.matrix_rank(J @ T) == 3
    # The bundled layout ([0, 60, 180, 300]) is not singular there.
    bundled = robot("rps2_ups2")
    for case in assembled_poses("rps2_ups2"):
        assert np.linalg.matrix_rank(deformation_jacobian(case.kin)) == 6
    assert np.linalg.matrix_rank(deformation_jacobian(mechanism_kinematics(bundled, bundled.home))) == 6
