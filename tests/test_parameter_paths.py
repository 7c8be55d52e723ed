"""Parameter paths (``load_robot(robot, parameters=...)``, ``--set PATH=VALUE``): setting a path
gives the robot whose spec file says that value. The reference is that file, written out with
the value edited by hand, loaded as any robot is."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from _helpers import read_robot, write_robot_copy

import spm_vib
from spm_vib.base.errors import ImplausibleValueError, InvalidArgumentError, UnknownKeyError


def _edited(tmp_path, name: str, edit) -> spm_vib.Mechanism:
    urdf, spec = read_robot(name)
    edit(spec)
    return spm_vib.load_robot(write_robot_copy(tmp_path / name, name, spec, urdf))


def test_a_wrench_path_gives_the_robot_of_the_edited_file(tmp_path):
    def edit(spec):
        next(w for w in spec["wrenches"] if w["name"] == "leg1_actuation")["stiffness"] = 3.0e8

    reference = spm_vib.vibration_model(_edited(tmp_path, "gough_stewart", edit))
    given = spm_vib.vibration_model(spm_vib.load_robot("gough_stewart", parameters={"wrenches.leg1_actuation.stiffness": 3.0e8}))
    np.testing.assert_array_equal(given.K, reference.K)
    np.testing.assert_array_equal(given.modes().frequencies_hz, reference.modes().frequencies_hz)
    assert not np.array_equal(given.K, spm_vib.vibration_model(spm_vib.load_robot("gough_stewart")).K)


def test_a_star_sets_every_wrench(tmp_path):
    def edit(spec):
        for wrench in spec["wrenches"]:
            wrench["damping"] = 0.0

    robot = spm_vib.load_robot("tricept", parameters={"wrenches.*.damping": 0.0})
    assert all(w.spec.damping == 0.0 for w in robot.wrenches)
    model = spm_vib.vibration_model(robot)
    np.testing.assert_array_equal(model.C, np.zeros((6, 6)))
    np.testing.assert_array_equal(model.C, spm_vib.vibration_model(_edited(tmp_path, "tricept", edit)).C)


def test_a_bad_path_or_value_is_one_error_naming_it():
    with pytest.raises(UnknownKeyError, match=r"not a parameter path; the paths are wrenches.NAME.FIELD") as caught:
        spm_vib.load_robot("tricept", parameters={"links.platform.mass": 20.0})
    assert caught.value.field == "links.platform.mass"
    with pytest.raises(UnknownKeyError, match=r"no wrench named 'leg9_actuation'; wrenches: ") as caught:
        spm_vib.load_robot("tricept", parameters={"wrenches.leg9_actuation.stiffness": 1e8})
    assert caught.value.wrench == "leg9_actuation" and "tricept.yaml" in caught.value.file
    with pytest.raises(ImplausibleValueError) as caught:
        spm_vib.load_robot("tricept", parameters={"wrenches.*.stiffness": 1e300})
    assert caught.value.field == "wrenches[0].stiffness"
    with pytest.raises(InvalidArgumentError, match="parameters must be a mapping"):
        spm_vib.load_robot("tricept", parameters=[("wrenches.*.damping", 0.0)])


@pytest.mark.slow  # runs spm-vib
def test_set_on_the_command_line_is_the_api_s_parameters():
    import json

    run = [
        sys.executable,
        "-m",
        "spm_vib.cli",
        "modes",
        "gough_stewart",
        "--json",
        "--set",
        "wrenches.*.stiffness=2e8",
        "--set",
        "wrenches.leg2_actuation.damping=10",
    ]
    printed = json.loads(subprocess.run(run, capture_output=True, text=True, check=True, timeout=300).stdout)
    robot = spm_vib.load_robot("gough_stewart", parameters={"wrenches.*.stiffness": 2e8, "wrenches.leg2_actuation.damping": 10.0})
    np.testing.assert_allclose(printed["frequencies_hz"], spm_vib.vibration_model(robot).modes().frequencies_hz, rtol=1e-12)
    bad = subprocess.run(
        [sys.executable, "-m", "spm_vib.cli", "modes", "tricept", "--set", "wrenches.*.stiffness"], capture_output=True, text=True, timeout=300
    )
    assert bad.returncode == 2 and bad.stderr.strip().splitlines() == [
        "spm-vib: error: bad --set 'wrenches.*.stiffness': give PATH=VALUE with a finite number, e.g. wrenches.leg1_actuation.stiffness=2e8"
    ]
