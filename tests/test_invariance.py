"""Physics does not care where the world origin is, nor what the frames are called.

Every bundled robot (the paper's four and the four of issue 9) and three robots written in the
tests (tests/_handmade.py: a 3-UPU and a 3-RPS; tests/_delta.py: a Delta whose parallelograms
are loops) are moved and turned in the world by seeded random placements (every joint from the
URDF's root link and the home pose, with gravity turned along), and renamed. Reference: the
same robot in place. Every model (overall, ideal, compliant) must give the same frequencies
(1e-9 relative), the same mode shapes as platform motions in the robot axes (1e-9, up to sign)
and the same VRI (1e-9 relative to the largest). The move itself is checked with Pinocchio's
forward kinematics of the moved URDF.
"""

from __future__ import annotations

import dataclasses
import re
import xml.etree.ElementTree as ET

import _delta
import _handmade
import numpy as np
import pinocchio as pin
import pytest
import yaml
from _helpers import LOOP_ROBOT_NAMES, MORE_ROBOT_NAMES, ROBOT_NAMES, read_robot, robot, write_robot_copy

import spm_vib
from spm_vib.base.pose import Pose
from spm_vib.description.relocation import moved_mechanism, moved_pose, random_placement
from spm_vib.mechanism.assembly import Configuration, assemble
from spm_vib.vibration.model import MODEL_KINDS

TOLERANCE = 1e-9
SEEDS = (11, 12)


@pytest.fixture(scope="module")
def robots(tmp_path_factory) -> dict[str, spm_vib.Mechanism]:
    root = tmp_path_factory.mktemp("invariance")
    loaded = {name: robot(name) for name in ROBOT_NAMES + MORE_ROBOT_NAMES + LOOP_ROBOT_NAMES}
    for make in (_handmade.upu3, _handmade.rps3):
        description = make()
        loaded[description.name] = spm_vib.load_robot(_handmade.write(description, root / description.name))
    urdf, spec = _delta.urdf_and_spec(dataclasses.replace(_delta.Delta(), rod_mass=0.08))
    (root / spec["urdf"]).write_text(urdf)
    (root / "delta.yaml").write_text(yaml.safe_dump(spec))
    loaded["delta_handmade"] = spm_vib.load_robot(root / "delta.yaml")
    return loaded


def _same_shapes(a: np.ndarray, b: np.ndarray) -> None:
    signs = np.sign(np.sum(a * b, axis=0))
    np.testing.assert_allclose(b * signs, a, rtol=0, atol=TOLERANCE)


def _compare(reference: spm_vib.VibrationModel, other: spm_vib.VibrationModel) -> None:
    for kind in MODEL_KINDS:
        a, b = reference.structural(kind), other.structural(kind)
        np.testing.assert_allclose(b.modes().frequencies_hz, a.modes().frequencies_hz, rtol=TOLERANCE, atol=0, err_msg=kind)
        _same_shapes(a.platform_shapes(), b.platform_shapes())
        vri_a, vri_b = np.array(list(a.vri().values())), np.array(list(b.vri().values()))
        np.testing.assert_allclose(vri_b, vri_a, rtol=0, atol=TOLERANCE * np.max(vri_a), err_msg=kind)


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("name", [*ROBOT_NAMES, *MORE_ROBOT_NAMES, *LOOP_ROBOT_NAMES, "upu3_handmade", "rps3_handmade", "delta_handmade"])
def test_moving_and_turning_the_robot_changes_no_model(robots, name, seed):
    mechanism = robots[name]
    placement = random_placement(np.random.default_rng(seed), distance=1.5)
    moved = moved_mechanism(mechanism, placement)
    home = mechanism.home
    # the moved URDF really is the robot moved: every joint of the tree at placement * old
    data_old, data_new = mechanism.model.createData(), moved.model.createData()
    pin.forwardKinematics(mechanism.model, data_old, home.q)
    pin.forwardKinematics(moved.model, data_new, home.q)
    for j in range(1, mechanism.model.njoints):
        assert (placement * data_old.oMi[j]).isApprox(data_new.oMi[j], 1e-12)
    configuration = Configuration(q=home.q, pose=moved_pose(home.pose, placement), closure_residuals=home.closure_residuals)
    reference = spm_vib.vibration_model(mechanism, configuration=home)
    other = spm_vib.vibration_model(moved, configuration=configuration, gravity=placement.rotation @ reference.gravity)
    _compare(reference, other)


def test_a_moved_six_dof_robot_assembles_to_the_same_model():
    """End to end through the assembly: the Gough-Stewart moved, assembled at the moved pose."""
    mechanism = robot("gough_stewart")
    placement = random_placement(np.random.default_rng(5), distance=2.0)
    moved = moved_mechanism(mechanism, placement)
    pose = Pose.from_vector([0.02, -0.01, 0.82, 0.03, -0.02, 0.05])
    reference = spm_vib.vibration_model(mechanism, assemble(mechanism, pose).pose)
    other = spm_vib.vibration_model(moved, moved_pose(pose, placement), gravity=placement.rotation @ reference.gravity)
    _compare(reference, other)


def test_the_world_origin_metric_is_not_invariant():
    """The paper's literal pseudo-inverse (world-origin metric) is kept as an option; moving the
    Tricept 1 m along x changes its overall frequencies by more than 1 %, as the docs say."""
    mechanism = robot("tricept")
    placement = pin.SE3(np.eye(3), np.array([1.0, 0.0, 0.0]))
    moved = moved_mechanism(mechanism, placement)
    configuration = Configuration(q=mechanism.home.q, pose=moved_pose(mechanism.home.pose, placement), closure_residuals=(0.0,))
    before = spm_vib.vibration_model(mechanism, configuration=mechanism.home, metric="world_origin").modes().frequencies_hz
    after = spm_vib.vibration_model(moved, configuration=configuration, metric="world_origin").modes().frequencies_hz
    assert np.max(np.abs(after - before) / before) > 0.01


def _renamed(urdf: str, spec: dict, names: set[str]) -> tuple[str, dict]:
    """Every link and joint name prefixed, in the URDF and in every string value of the spec."""
    pattern = re.compile(r"\b(" + "|".join(sorted(map(re.escape, names), key=len, reverse=True)) + r")\b")

    def rename(value):
        if isinstance(value, str):
            return pattern.sub(lambda m: "renamed_" + m.group(1), value)
        if isinstance(value, dict):
            return {key: rename(item) for key, item in value.items()}
        if isinstance(value, list):
            return [rename(item) for item in value]
        return value

    return rename(urdf), rename(spec)


def test_renaming_every_frame_changes_no_model(tmp_path):
    urdf, spec = read_robot("tricept")
    root = ET.fromstring(urdf)
    names = {e.get("name") for e in root.iter() if e.tag in ("link", "joint")}
    new_urdf, new_spec = _renamed(urdf, spec, names)
    spec_path = write_robot_copy(tmp_path / "renamed", "tricept", new_spec, new_urdf)
    renamed = spm_vib.load_robot(spec_path)
    assert "renamed_leg1_u1" in list(renamed.model.names)
    reference = spm_vib.vibration_model(robot("tricept"))
    _compare(reference, spm_vib.vibration_model(renamed))
