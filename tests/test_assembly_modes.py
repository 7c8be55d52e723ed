"""Assembly from joint values and assembly modes (spm_vib.mechanism.assembly_modes), on a planar five-bar
imported from a Gepetto URDF written in tests/test_importers.py.

References, closed form: with both motors held, the tip is at one of the two intersections of
the distal rods' circles about the elbows (the two assembly modes); at a fixed platform pose,
leg 1 is a 2R arm reaching the tip with its elbow on either side (two modes of the spec's
``assembly_mode``). Tolerance 1e-9 m or rad. Near a singularity: with leg 1 almost stretched
(elbow angle delta), the closure Jacobian's inverse condition number falls below the warning
threshold and is proportional to delta (first order: halving delta halves it, to 2 %).
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
import yaml
from test_importers import L1, L2, D, import_five_bar

import spm_vib
from spm_vib.checks.cross_checks import _singularity_checks
from spm_vib.mechanism.assembly_modes import (
    SINGULARITY_WARNING,
    assembly_modes,
    conditioning,
    joint_values,
    nearest_configuration,
)

TOLERANCE = 1e-9


@pytest.fixture(scope="module")
def five_bar(tmp_path_factory):
    folder = tmp_path_factory.mktemp("fb")
    report = import_five_bar(folder)
    return spm_vib.load_robot(report.spec_path), report.spec_path


def _tip(robot, configuration) -> np.ndarray:
    """The distal joint of leg 1 on the platform (end_rod): L2 along the platform link's x."""
    data = robot.model.createData()
    pin.forwardKinematics(robot.model, data, configuration.q)
    pin.updateFramePlacements(robot.model, data)
    return (data.oMf[robot.model.getFrameId("end_rod")] * pin.SE3(np.eye(3), np.array([L2, 0.0, 0.0]))).translation


def test_two_forward_assembly_modes_match_the_closed_form(five_bar):
    robot, _ = five_bar
    t1, t2 = 2.0, 1.0
    E1 = np.array([-D / 2 + L1 * math.cos(t1), L1 * math.sin(t1)])
    E2 = np.array([D / 2 + L1 * math.cos(t2), L1 * math.sin(t2)])
    half = np.linalg.norm(E2 - E1) / 2
    u = (E2 - E1) / (2 * half)
    h = math.sqrt(L2**2 - half**2)
    expected = [(E1 + E2) / 2 + s * h * np.array([-u[1], u[0]]) for s in (1.0, -1.0)]
    modes = assembly_modes(robot, seeds=24, hold={"mot1": t1, "mot2": t2})
    assert len(modes) == 2
    tips = sorted((_tip(robot, m.configuration) for m in modes), key=lambda p: -p[1])
    expected.sort(key=lambda p: -p[1])
    for tip, reference in zip(tips, expected):
        np.testing.assert_allclose(tip[:2], reference, atol=TOLERANCE, rtol=0)
        assert abs(tip[2]) < TOLERANCE


def _leg1_elbows(tip: np.ndarray) -> list[float]:
    """Closed-form motor angles of the 2R leg 1 reaching ``tip`` (both elbows)."""
    r = tip[:2] - np.array([-D / 2, 0.0])
    distance = np.linalg.norm(r)
    spread = math.acos((distance**2 + L1**2 - L2**2) / (2 * L1 * distance))
    base = math.atan2(r[1], r[0])
    return [base + spread, base - spread]


def _with_mode(spec_path, values, tag):
    data = yaml.safe_load(spec_path.read_text())
    data["assembly_mode"] = values
    path = spec_path.with_name(f"{spec_path.stem}_{tag}.yaml")
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return spm_vib.load_robot(path)


def test_the_spec_assembly_mode_picks_an_elbow(five_bar):
    robot, spec_path = five_bar
    tip = _tip(robot, robot.home)
    home = joint_values(robot, robot.home)
    for k, elbow in enumerate(_leg1_elbows(tip)):
        picked = _with_mode(spec_path, {"mot1": elbow + 0.05, "mot2": home["mot2"]}, f"elbow{k}")
        q = joint_values(picked, picked.home)
        assert math.remainder(q["mot1"] - elbow, 2 * math.pi) == pytest.approx(0.0, abs=TOLERANCE)
        np.testing.assert_allclose(_tip(picked, picked.home), tip, atol=TOLERANCE, rtol=0)


def test_check_warns_near_a_stretched_leg(five_bar):
    robot, spec_path = five_bar
    assert conditioning(robot, robot.home).closure > SINGULARITY_WARNING
    values = []
    for delta in (1e-4, 2e-4):
        near = nearest_configuration(robot, {"mot1": 1.2, "free1": delta}, hold=("mot1", "free1"))
        data = yaml.safe_load(spec_path.read_text())
        data["home_pose"] = {"position": [float(v) for v in near.pose.position], "rpy": [float(v) for v in near.pose.rpy]}
        data["assembly_mode"] = joint_values(robot, near)
        path = spec_path.with_name(f"stretched_{delta:g}.yaml")
        path.write_text(yaml.safe_dump(data, sort_keys=False))
        stretched = spm_vib.load_robot(path)
        values.append(conditioning(stretched, stretched.home).closure)
        warnings = [c for c in _singularity_checks(stretched, stretched.home) if "closure Jacobian" in c.name]
        assert warnings and not warnings[0].passed and warnings[0].warning and not warnings[0].failed
    assert values[0] < SINGULARITY_WARNING
    assert values[0] / values[1] == pytest.approx(0.5, rel=0.02)
