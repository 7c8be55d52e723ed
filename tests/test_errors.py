"""Error cases: each raises one error of the right class naming the file / field / pose at fault.

Modified copies of a bundled robot's URDF and spec are written to ``tmp_path`` and loaded by path.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from _helpers import ROBOT_NAMES, read_robot, robot, write_robot_copy

from spm_vib.base.errors import (
    AssemblyError,
    DescriptionError,
    InvalidArgumentError,
    PoseOutsideWorkspaceError,
    SpmVibError,
    UnknownRobotError,
    UnreachablePoseError,
    UnstableModelError,
)
from spm_vib.base.pose import Pose
from spm_vib.mechanism.assembly import assemble
from spm_vib.mechanism.loading import load_robot


def _load_modified(tmp_path, name, mutate=None, urdf=...):
    """Write a copy of robot ``name`` with ``mutate(spec)`` applied (and ``urdf`` text, or none
    if ``urdf is None``) and load it by path; return (spec path, the raised error)."""
    urdf_xml, spec = read_robot(name)
    if mutate is not None:
        mutate(spec)
    spec_path = write_robot_copy(tmp_path / name, name, spec, urdf_xml if urdf is ... else urdf)
    with pytest.raises(SpmVibError) as excinfo:
        load_robot(spec_path)
    return spec_path, excinfo.value


def _expect_description_error(error, spec_path, field, *fragments):
    assert type(error) is DescriptionError, repr(error)
    assert error.source == str(spec_path)
    assert error.field == field
    message = str(error)
    assert str(spec_path) in message and field in message
    for fragment in fragments:
        assert fragment in message, f"{fragment!r} not in {message!r}"


# --- files -----------------------------------------------------------------------------------


def test_missing_urdf_file(tmp_path):
    spec_path, error = _load_modified(tmp_path, "a3_head", urdf=None)
    _expect_description_error(error, spec_path, "urdf", str(tmp_path / "a3_head" / "a3_head.urdf"))


def test_missing_spec_file(tmp_path):
    missing = tmp_path / "nowhere.yaml"
    with pytest.raises(UnknownRobotError) as excinfo:  # a path that is no file is no robot either
        load_robot(missing)
    assert str(missing) in str(excinfo.value)


@pytest.mark.parametrize("fraction", [0.5, 0.9])
def test_truncated_urdf(tmp_path, fraction):
    urdf_xml, _ = read_robot("gough_stewart")
    truncated = urdf_xml[: int(len(urdf_xml) * fraction)]
    spec_path, error = _load_modified(tmp_path, "gough_stewart", urdf=truncated)
    assert isinstance(error, DescriptionError)
    urdf_path = spec_path.parent / "gough_stewart.urdf"
    assert error.source == str(urdf_path)
    assert str(urdf_path) in str(error) and "invalid URDF" in str(error)


def test_spec_that_is_not_yaml(tmp_path):
    urdf_xml, spec = read_robot("a3_head")
    spec_path = write_robot_copy(tmp_path, "a3_head", spec, urdf_xml)
    spec_path.write_text("name: [unclosed\n")
    with pytest.raises(DescriptionError) as excinfo:
        load_robot(spec_path)
    assert excinfo.value.source == str(spec_path) and "YAML" in str(excinfo.value)


# --- names the URDF does not have --------------------------------------------------------------


@pytest.mark.parametrize("key", ["chain_frame", "platform_frame"])
def test_closure_frame_that_does_not_exist(tmp_path, key):
    def mutate(spec):
        spec["chains"][1]["closure"][key] = "no_such_frame"

    spec_path, error = _load_modified(tmp_path, "a3_head", mutate)
    _expect_description_error(error, spec_path, f"chains[1].closure.{key}", "'no_such_frame'", "leg2_upper")


def test_joint_that_does_not_exist(tmp_path):
    def mutate(spec):
        spec["chains"][2]["joints"][0] = "no_such_joint"

    spec_path, error = _load_modified(tmp_path, "rps2_ups2", mutate)
    # The message lists the joints the URDF has.
    _expect_description_error(error, spec_path, "chains[2].joints[0]", "'no_such_joint'", "leg3_r, leg3_p")
    assert error.joint == "no_such_joint" and error.file == str(spec_path)


def test_chain_that_is_not_a_branch_of_the_tree(tmp_path):
    def mutate(spec):
        spec["chains"][0]["joints"] = ["leg1_u2", "leg1_u1", "leg1_p"]

    spec_path, error = _load_modified(tmp_path, "gough_stewart", mutate)
    _expect_description_error(error, spec_path, "chains[0].joints[0]", "not a branch", "'leg1_u2'", "'leg1_u1'")


def test_chain_skipping_a_joint(tmp_path):
    def mutate(spec):
        spec["chains"][0]["joints"] = ["leg1_u1", "leg1_p"]

    spec_path, error = _load_modified(tmp_path, "gough_stewart", mutate)
    _expect_description_error(error, spec_path, "chains[0].joints[1]", "not a branch", "'leg1_p'")


def test_wrench_direction_frame_that_does_not_exist(tmp_path):
    def mutate(spec):
        spec["wrenches"][0]["direction"] = {"from": "leg1_u1", "to": "no_such_frame"}

    spec_path, error = _load_modified(tmp_path, "tricept", mutate)
    _expect_description_error(error, spec_path, "wrenches[0].direction.to", "'no_such_frame'")


# --- counts and values ---------------------------------------------------------------------------


def test_an_actuated_joint_without_an_actuation_wrench(tmp_path):
    """An actuated joint whose wrench is missing is an error, never a silently free joint."""

    def mutate(spec):
        del spec["wrenches"][5]

    spec_path, error = _load_modified(tmp_path, "gough_stewart", mutate)
    _expect_description_error(error, spec_path, "chains[5].actuated", "'leg6_p'", "no actuation wrench")
    assert (error.chain, error.joint) == ("leg6", "leg6_p")


def test_a_duplicated_wrench(tmp_path):
    """A wrench listed twice (another name, same line): an error naming both."""

    def mutate(spec):
        spec["wrenches"].append({**spec["wrenches"][0], "name": "leg1_again"})

    spec_path, error = _load_modified(tmp_path, "gough_stewart", mutate)
    _expect_description_error(error, spec_path, "wrenches[6]", "'leg1_again'", "'leg1_actuation'", "same wrench")
    assert error.wrench == "leg1_again"


def test_a_wrench_set_of_rank_five_names_the_free_motion(tmp_path):
    """Five wrenches (one leg left passive): the model names the platform motion left without
    stiffness and the wrench count, and does not blame the pose. The free motion is checked
    against the five legs' lines (through both joint centres, from Pinocchio's frame placements):
    none of them does work on it."""
    import spm_vib

    urdf_xml, spec = read_robot("gough_stewart")
    spec["chains"][5]["actuated"] = []
    del spec["wrenches"][5]
    mechanism = load_robot(write_robot_copy(tmp_path / "five", "gough_stewart", spec, urdf_xml))
    with pytest.raises(UnstableModelError) as caught:
        spm_vib.vibration_model(mechanism)
    message = str(caught.value)
    assert "5 wrenches" in message and "without stiffness" in message and "singular" not in message
    motion = np.array([float(v) for v in message.split("q = [")[1].split("]")[0].split(",")])
    data = mechanism.model.createData()
    pin.framesForwardKinematics(mechanism.model, data, mechanism.home.q)
    com = data.oMi[mechanism.platform_joint_id].act(mechanism.model.inertias[mechanism.platform_joint_id].lever)
    works = []
    for k in range(1, 6):
        a = data.oMf[mechanism.model.getFrameId(f"leg{k}_u1")].translation
        b = data.oMf[mechanism.model.getFrameId(f"leg{k}_upper")].translation
        u = (b - a) / np.linalg.norm(b - a)
        # power of a unit force along the leg through b on q_dot = [w; v_c]: u . (v_c + w x (b - c))
        works.append(np.concatenate([np.cross(b - com, u), u]))
    works = np.array(works)
    scale = np.linalg.norm(works) * np.linalg.norm(motion)
    assert np.linalg.norm(works @ motion) < 1e-2 * scale  # the message prints 3 significant digits
    assert np.linalg.norm(works @ np.ones(6)) > 1e-1 * np.linalg.norm(works) * np.sqrt(6)  # not any motion


@pytest.mark.parametrize("stiffness", [0.0, -2.0e7])
def test_stiffness_not_positive(tmp_path, stiffness):
    def mutate(spec):
        spec["wrenches"][3]["stiffness"] = stiffness

    spec_path, error = _load_modified(tmp_path, "a3_head", mutate)
    _expect_description_error(error, spec_path, "wrenches[3].stiffness", "> 0")


def test_nan_stiffness(tmp_path):
    def mutate(spec):
        spec["wrenches"][2]["stiffness"] = math.nan

    spec_path, error = _load_modified(tmp_path, "tricept", mutate)
    assert "stiffness: .nan" in spec_path.read_text()  # really a YAML .nan
    _expect_description_error(error, spec_path, "wrenches[2].stiffness", "finite")


def test_nan_in_home_pose(tmp_path):
    def mutate(spec):
        spec["home_pose"]["position"][2] = math.nan

    spec_path, error = _load_modified(tmp_path, "gough_stewart", mutate)
    assert ".nan" in spec_path.read_text()
    _expect_description_error(error, spec_path, "home_pose.position", "finite")


def test_negative_damping(tmp_path):
    def mutate(spec):
        spec["wrenches"][0]["damping"] = -1.0

    spec_path, error = _load_modified(tmp_path, "rps2_ups2", mutate)
    _expect_description_error(error, spec_path, "wrenches[0].damping", ">= 0")


# --- poses -----------------------------------------------------------------------------------------


def test_pose_outside_workspace_six_dof():
    mech = robot("gough_stewart")
    with pytest.raises(PoseOutsideWorkspaceError) as excinfo:
        assemble(mech, Pose.from_vector([0.0, 0.0, 0.9, 0.0, 0.0, 0.0]))
    message = str(excinfo.value)
    assert type(excinfo.value) is PoseOutsideWorkspaceError
    assert "gough_stewart" in message and "z=0.9" in message and "0.75" in message and "0.85" in message


def test_pose_outside_workspace_fewer_dof():
    mech = robot("tricept")
    with pytest.raises(PoseOutsideWorkspaceError) as excinfo:
        assemble(mech, {"tool_x": 0.0, "tool_y": 0.03, "tool_z": 1.2})
    assert "tricept" in str(excinfo.value) and "tool_y=0.03" in str(excinfo.value)


def test_unreachable_pose(tmp_path):
    """A Gough-Stewart pose needing legs beyond their stroke (workspace check removed)."""
    urdf_xml, spec = read_robot("gough_stewart")
    del spec["workspace"]
    mech = load_robot(write_robot_copy(tmp_path, "gough_stewart", spec, urdf_xml))
    with pytest.raises(UnreachablePoseError) as excinfo:
        assemble(mech, Pose.from_vector([0.0, 0.0, 1.2, 0.0, 0.0, 0.0]))
    message = str(excinfo.value)
    assert type(excinfo.value) is UnreachablePoseError
    assert "z=1.2" in message
    assert "chain 'leg" in message and "joint 'leg" in message and "_p'" in message
    assert "1.05" in message  # the stroke's upper end


def test_unknown_robot_name():
    with pytest.raises(UnknownRobotError) as excinfo:
        load_robot("no_such_robot")
    message = str(excinfo.value)
    assert "no_such_robot" in message
    for name in ROBOT_NAMES:
        assert name in message


@pytest.mark.parametrize(
    "name, target",
    [
        ("a3_head", {"z": math.nan, "roll": 0.0, "pitch": 0.0}),
        ("tricept", {"tool_x": 0.0, "tool_y": math.inf, "tool_z": 1.2}),
        ("gough_stewart", {"x": 0.0, "y": 0.0, "z": math.nan, "roll": 0.0, "pitch": 0.0, "yaw": 0.0}),
    ],
)
def test_nan_pose_coordinate(name, target):
    """A coordinate that is no finite number is a bad argument, naming the coordinate."""
    with pytest.raises(InvalidArgumentError) as excinfo:
        assemble(robot(name), target)
    assert not isinstance(excinfo.value, AssemblyError)
    bad = next(k for k, v in target.items() if not np.isfinite(v))
    assert name in str(excinfo.value) and f"{bad}=" in str(excinfo.value)
    assert excinfo.value.field == f"target.{bad}" and not np.isfinite(excinfo.value.value)


def test_wrong_coordinates_for_robot():
    """A coordinate the robot is not placed by is refused, listing the ones it is placed by."""
    with pytest.raises(InvalidArgumentError) as excinfo:
        assemble(robot("a3_head"), {"z": 0.7, "x": 0.0})
    assert "z, roll, pitch" in str(excinfo.value) and "'x' is none of them" in str(excinfo.value)
    assert excinfo.value.field == "target.x" and excinfo.value.value == "x"


def test_nan_in_pose_object_is_an_spm_vib_error():
    with pytest.raises(SpmVibError):
        Pose.from_vector([0.0, 0.0, math.nan, 0.0, 0.0, 0.0])


def test_a_pose_keeps_its_own_copy_of_the_callers_array():
    values = np.array([0.1, 0.2, 1.2])
    pose = Pose(values, np.zeros(3))
    values[0] = math.nan  # checked when made: a later change of the caller's array is not the pose's
    assert pose.position.tolist() == [0.1, 0.2, 1.2]


def test_pose_vectors_are_checked_as_one_array():
    from spm_vib.base.errors import InvalidArgumentError
    from spm_vib.base.pose import poses_from_vectors

    rows = np.random.default_rng(3).uniform(-1.0, 1.0, size=(4, 6))
    assert [p.vector().tolist() for p in poses_from_vectors(rows)] == rows.tolist()
    assert poses_from_vectors(np.empty((0, 6))) == []
    bad = rows.copy()
    bad[2, 4] = math.nan
    for vectors, fragment in ((bad, "row 2 is not"), (rows[:, :4], r"shape \(4, 4\)"), (rows[0], r"shape \(6,\)"), ([["a"] * 6], "array of numbers")):
        with pytest.raises(InvalidArgumentError, match=fragment):
            poses_from_vectors(vectors)


def test_an_array_of_pose_vectors_as_targets_is_refused_at_once():
    """Rows of numbers are not targets: an array is one error naming ``poses_from_vectors``; a
    single list of six numbers among the targets fails as that pose, with the same hint."""
    from spm_vib.base.errors import InvalidArgumentError
    from spm_vib.base.pose import poses_from_vectors
    from spm_vib.sweeps.sweep import sweep_poses

    gough = robot("gough_stewart")
    rows = np.zeros((3, 6)) + [0.0, 0.0, 0.8, 0.0, 0.0, 0.0]
    with pytest.raises(InvalidArgumentError, match=r"numpy array of shape \(3, 6\).*poses_from_vectors\(array\)"):
        sweep_poses(gough, rows, progress=False)
    result = sweep_poses(gough, [*poses_from_vectors(rows[:2]), rows[2].tolist()], progress=False)
    assert result.ok.tolist() == [True, True, False]
    assert result.reasons[2].endswith("got list (a vector [x, y, z, roll, pitch, yaw] is Pose.from_vector(vector))")


# --- inputs to the builder, the serial-arm description, sweeps and the equivalent members ------


def test_builder_rejects_overrides_of_the_wrong_shape():
    from spm_vib.base.errors import InvalidArgumentError
    from spm_vib.description.builder import build_robot

    with pytest.raises(InvalidArgumentError, match="platform_radius.*finite number"):
        build_robot("tricept", platform_radius="wide")
    with pytest.raises(InvalidArgumentError, match="base_angles.*list of 3"):
        build_robot("a3_head", base_angles=[90, 210])
    with pytest.raises(InvalidArgumentError, match="unknown robot"):
        build_robot("hexapod")


def test_serial_arm_with_unknown_joint_or_bad_urdf():
    from spm_vib.base.errors import DescriptionError
    from spm_vib.description.serial import serial_arm_description

    urdf, _ = read_robot("gough_stewart")
    with pytest.raises(DescriptionError, match="no joint 'elbow'"):
        serial_arm_description(urdf, ["leg1_u1", "leg1_u2", "leg1_p", "leg2_u1", "leg2_u2", "elbow"], np.zeros(6), np.ones(6))
    with pytest.raises(DescriptionError, match="invalid URDF"):
        serial_arm_description("<robot name='x'><link name='a'/>", ["a"] * 6, np.zeros(6), np.ones(6))


def test_chain_with_more_than_six_screws_is_rejected():
    """Six joints and a point closure: 9 screws against 6 closure equations, an internal motion."""
    from spm_vib.base.errors import DescriptionError
    from spm_vib.mechanism.loading import load_description

    urdf, spec = read_robot("gough_stewart")
    extra = "".join(
        f'<link name="leg1_extra{k}"/><joint name="leg1_extra{k}_joint" type="revolute">'
        f'<parent link="{parent}"/><child link="leg1_extra{k}"/><axis xyz="1 0 0"/>'
        f'<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
        for k, parent in enumerate(["leg1_upper", "leg1_extra0", "leg1_extra1"])
    )
    urdf = urdf.replace("</robot>", extra + "</robot>")
    spec["chains"][0]["joints"] = spec["chains"][0]["joints"] + ["leg1_extra0_joint", "leg1_extra1_joint", "leg1_extra2_joint"]
    spec["chains"][0]["closure"]["chain_frame"] = "leg1_extra2"
    with pytest.raises(DescriptionError, match="internal motion: 6 joints against 3 closure equations"):
        load_description(urdf, spec)


def test_targets_of_the_wrong_type_are_errors_and_sweeps_keep_them():
    from spm_vib.base.errors import InvalidArgumentError
    from spm_vib.sweeps.sweep import sweep_poses

    with pytest.raises(InvalidArgumentError, match="Pose or a mapping"):
        assemble(robot("tricept"), [0.0, 0.0, 1.2])
    with pytest.raises(InvalidArgumentError, match="position"):
        Pose("abc")
    result = sweep_poses(robot("tricept"), [[0.0, 0.0, 1.2], {"tool_x": 0.0, "tool_y": 0.0, "tool_z": 1.2}], progress=False)
    assert list(result.ok) == [False, True] and result.error_types[0] == "InvalidArgumentError"


def test_sweep_with_an_invalid_target_saves_and_loads(tmp_path):
    from spm_vib.sweeps.sweep import SweepResult, sweep_poses

    result = sweep_poses(robot("tricept"), [[0.0, 0.0, 1.2], {"tool_x": 0.0, "tool_y": 0.0, "tool_z": 1.2}], progress=False)
    loaded = SweepResult.load_npz(result.save(tmp_path / "sweep.npz"))
    assert loaded.targets[0] == "[0.0, 0.0, 1.2]" and loaded.targets[1] == {"tool_x": 0.0, "tool_y": 0.0, "tool_z": 1.2}
    assert list(loaded.ok) == [False, True] and loaded.reasons == result.reasons


def test_unreadable_sweep_file(tmp_path):
    from spm_vib.base.errors import InvalidArgumentError
    from spm_vib.sweeps.sweep import SweepResult

    with pytest.raises(InvalidArgumentError, match="not a readable"):
        SweepResult.load_npz(tmp_path / "missing.npz")
    (tmp_path / "bad.npz").write_bytes(b"not a zip file")
    with pytest.raises(InvalidArgumentError, match="not a readable"):
        SweepResult.load_npz(tmp_path / "bad.npz")


def test_equivalent_members_closed_forms_and_bad_input():
    """Series springs: 1/k = sum 1/k_j; parallel: sum; gaps add in series, the smallest closes in parallel."""
    from spm_vib.base.errors import InvalidArgumentError
    from spm_vib.vibration import equivalent

    assert equivalent.series_stiffness([2.0e7, 2.0e7]) == pytest.approx(1.0e7, rel=1e-15)
    assert equivalent.series_stiffness([1.0, 2.0, 3.0]) == pytest.approx(6.0 / 11.0, rel=1e-15)
    assert equivalent.parallel_stiffness([1.0, 2.0, 3.0]) == pytest.approx(6.0, rel=1e-15)
    assert equivalent.series_damping([4.0, 4.0]) == pytest.approx(2.0, rel=1e-15)
    assert equivalent.parallel_damping([4.0, 4.0]) == pytest.approx(8.0, rel=1e-15)
    assert equivalent.series_clearance([1e-5, 2e-5]) == pytest.approx(3e-5, rel=1e-15)
    assert equivalent.parallel_clearance([1e-5, 2e-5]) == 1e-5
    for bad in ([], [1.0, 0.0], [1.0, -2.0]):
        with pytest.raises(InvalidArgumentError):
            equivalent.series_stiffness(bad)
    with pytest.raises(InvalidArgumentError):
        equivalent.parallel_clearance([])


@pytest.mark.parametrize("gravity", [[0.0, 0.0, 1e308], [0.0, 2000.0, 0.0]])
def test_implausible_gravity_is_refused(gravity):
    """A gravity beyond 100 g (981 m/s^2) is refused with the value and the bound, not carried
    into infinite static forces."""
    from spm_vib.base.errors import InvalidArgumentError
    from spm_vib.vibration.model import vibration_model

    with pytest.raises(InvalidArgumentError, match=r"gravity of .* m/s\^2 is implausible \(at most 981 m/s\^2"):
        vibration_model(robot("tricept"), gravity=gravity)


def test_errors_carry_their_fields_through_pickle_and_at_pose():
    """The fields travel with the error (sweeps' workers send failures so); a value that cannot
    be pickled travels as its repr; at_pose keeps the fields and adds the pose."""
    import pickle
    import threading

    from spm_vib.base.errors import ERROR_FIELDS, NonFiniteResultError, at_pose

    description = DescriptionError("robot.yaml", "chains[1].joints[0]", "no joint 'j9' in the URDF", chain="leg1", joint="j9")
    back = pickle.loads(pickle.dumps(description))
    assert type(back) is DescriptionError and str(back) == "robot.yaml: chains[1].joints[0]: no joint 'j9' in the URDF"
    assert back.fields == {"file": "robot.yaml", "field": "chains[1].joints[0]", "chain": "leg1", "joint": "j9"}
    assert back.source == "robot.yaml" and back.problem == "no joint 'j9' in the URDF"
    unknown = pickle.loads(pickle.dumps(UnknownRobotError("no_such", ("tricept",))))
    assert type(unknown) is UnknownRobotError and unknown.value == "no_such" and "bundled robots: tricept" in str(unknown)
    lock = threading.Lock()
    argument = pickle.loads(pickle.dumps(InvalidArgumentError("bad target", field="target", value=lock)))
    assert argument.field == "target" and argument.value == repr(lock)
    located = at_pose(NonFiniteResultError("the VRI is not finite", field="vri"), "tricept at (tool_z=1.2)", {"tool_z": 1.2})
    assert type(located) is NonFiniteResultError and str(located) == "tricept at (tool_z=1.2): the VRI is not finite"
    assert located.fields == {"field": "vri", "pose": {"tool_z": 1.2}}
    assert set(located.fields) <= set(ERROR_FIELDS)
