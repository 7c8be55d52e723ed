"""Robot descriptions: the bundled robots load, and the builder reproduces them."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from _helpers import LOOP_ROBOT_NAMES, MORE_ROBOT_NAMES, ROBOT_NAMES, forward, robot_files

from spm_vib.base.errors import InvalidArgumentError, ModelError
from spm_vib.description.builder import build_robot
from spm_vib.description.catalog import bundled_robot_names
from spm_vib.description.mechanism import Mechanism
from spm_vib.mechanism.assembly import assemble, home_configuration
from spm_vib.mechanism.kinematics import mechanism_kinematics
from spm_vib.mechanism.loading import load_description, load_robot

EXPECTED_DOF = {"a3_head": 3, "gough_stewart": 6, "rps2_ups2": 4, "tricept": 3}
EXPECTED_CHAINS = {"a3_head": 3, "gough_stewart": 6, "rps2_ups2": 4, "tricept": 4}


def test_bundled_robot_names():
    assert bundled_robot_names() == tuple(sorted(ROBOT_NAMES + MORE_ROBOT_NAMES + LOOP_ROBOT_NAMES))


def test_every_bundled_robot_loads(robot_name, mechanism):
    assert isinstance(mechanism, Mechanism)
    assert mechanism.name == robot_name
    assert mechanism.spec.dof == EXPECTED_DOF[robot_name]
    assert len(mechanism.chains) == EXPECTED_CHAINS[robot_name]
    assert len(mechanism.wrenches) == 6
    # The home configuration is closed (checked independently with Pinocchio).
    data = forward(mechanism.model, mechanism.home.q)
    for chain in mechanism.chains:
        gap = data.oMf[chain.chain_frame_id].translation - data.oMf[chain.platform_frame_id].translation
        assert np.linalg.norm(gap) < 1e-10


def test_load_by_spec_path_equals_load_by_name(robot_name, mechanism):
    _, spec_path = robot_files(robot_name)
    by_path = load_robot(spec_path)
    assert by_path.spec.chains == mechanism.spec.chains
    assert by_path.spec.wrenches == mechanism.spec.wrenches
    np.testing.assert_allclose(by_path.home.q, mechanism.home.q, rtol=0, atol=1e-12)


# --- builder -------------------------------------------------------------------------------


@pytest.mark.parametrize("name", ROBOT_NAMES + MORE_ROBOT_NAMES + LOOP_ROBOT_NAMES)
def test_builder_reproduces_committed_files_byte_for_byte(name):
    generated = build_robot(name)
    urdf_path, spec_path = robot_files(name)
    assert generated.urdf_xml.encode("utf-8") == urdf_path.read_bytes()
    assert generated.spec_yaml().encode("utf-8") == spec_path.read_bytes()


@pytest.mark.parametrize("name", ROBOT_NAMES + MORE_ROBOT_NAMES + LOOP_ROBOT_NAMES)
def test_builder_output_loads_like_the_bundled_robot(name):
    generated = build_robot(name)
    mech = load_description(generated.urdf_xml, generated.spec)
    np.testing.assert_allclose(mech.home.q, load_robot(name).home.q, rtol=0, atol=1e-12)


def test_builder_rejects_unknown_names():
    with pytest.raises(ValueError, match="tricept"):
        build_robot("no_such_robot")
    with pytest.raises(ValueError, match="platform_radius"):
        build_robot("tricept", no_such_parameter=1.0)


def test_a_mechanism_built_directly_is_assembled_at_home_on_request():
    """The description layer never assembles: a Mechanism made from its spec and URDF has no
    home until the assembly makes it (loading does), and says how to get one."""
    mech = Mechanism.from_spec_file(robot_files("tricept")[1])
    assert not mech.has_home
    with pytest.raises(ModelError, match=r"'tricept' has not been assembled at home: load it with spm_vib.load_robot"):
        _ = mech.home
    home = home_configuration(mech)
    assert mech.has_home and mech.home is home
    # the platform frame sits where the spec's home pose puts it, and every chain is closed
    np.testing.assert_allclose(home.pose.position, mech.spec.home_pose.position, rtol=0, atol=1e-12)
    np.testing.assert_allclose(home.pose.rotation, mech.spec.home_pose.rotation, rtol=0, atol=1e-12)
    assert home.residual < 1e-10


def test_builder_refuses_massive_delta_rods_before_writing_any_link():
    """The delta builder models massless rods only: a rod mass is refused as an argument error."""
    with pytest.raises(InvalidArgumentError, match=r"massive rods .*rods.mass must be 0"):
        build_robot("delta", rods={"mass": 0.1})
    assert build_robot("delta", rods={"mass": 0.0}).spec["name"] == "delta"


def test_tricept_with_larger_platform_radius():
    radius = 0.135
    generated = build_robot("tricept", platform_radius=radius)
    mech = load_description(generated.urdf_xml, generated.spec)
    model = mech.model
    targets = [mech.spec.home_pose, {"tool_x": 0.02, "tool_y": -0.015, "tool_z": 1.17}]
    for target in targets:
        config = assemble(mech, target)
        assert config.residual < 1e-10
        mechanism_kinematics(mech, config)  # not singular
        data = forward(model, config.q)
        platform = data.oMf[mech.platform_frame_id]
        for i, angle in zip((1, 2, 3), (90.0, 210.0, 330.0)):
            s_id = model.getFrameId(f"platform_s{i}")
            # S centre in the platform frame: on the circle of radius 0.135, at its angle.
            local = model.frames[s_id].placement.translation
            expected = radius * np.array([np.cos(np.radians(angle)), np.sin(np.radians(angle)), 0.0])
            np.testing.assert_allclose(local, expected, rtol=0, atol=1e-12)
            in_platform = platform.actInv(data.oMf[s_id].translation)
            assert abs(np.hypot(in_platform[0], in_platform[1]) - radius) < 1e-12
            assert abs(in_platform[2]) < 1e-12
            # The leg's upper link really closes at that S centre.
            upper = data.oMf[model.getFrameId(f"leg{i}_upper", pin.BODY)].translation
            assert np.linalg.norm(upper - data.oMf[s_id].translation) < 1e-10
    # The default tricept is different (0.128): the override took effect.
    default = build_robot("tricept")
    assert default.urdf_xml != generated.urdf_xml
