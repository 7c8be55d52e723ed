"""Importers (spm_vib.importers, ``spm-vib import``): Gepetto example-parallel-robots and MJCF.

References: each source file is written here, from the bundled robot's Pinocchio model, as the
other format would describe the same robot (the Gough-Stewart as MJCF, with its universal
joints as two hinges in one body and its legs and platform as separate root bodies; the 3-RPS
head as a Gepetto URDF cut open at two spherical joints, the platform hanging from leg 1 by a
gimbal of three revolutes, at a q = 0 that does not close the loops). With the placeholders
filled with the bundled robot's stiffnesses, the imported robot's ideal and compliant
frequencies at the bundled home pose equal the bundled robot's to 1e-9 (relative). A Gepetto
five-bar with a coaxial pair of revolutes at its cut, marker masses and no limits checks what
the importer reports.
"""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pinocchio as pin
import pytest
import yaml

import spm_vib
from spm_vib.base.errors import DescriptionError
from spm_vib.importers import import_robot

pytestmark = pytest.mark.slow  # imports robots and runs spm-vib import

TOLERANCE = 1e-9


def _v(x) -> str:
    return " ".join(repr(float(v)) for v in x)


def _fill(spec_path, stiffness_of):
    """A copy of the spec with the placeholder stiffness and damping of each wrench replaced by
    ``stiffness_of(entry)``; returns its path."""
    data = yaml.safe_load(spec_path.read_text())
    for w in data["wrenches"]:
        w["stiffness"], w["damping"] = stiffness_of(w)
    filled = spec_path.with_name(spec_path.stem + "_filled.yaml")
    filled.write_text(yaml.safe_dump(data, sort_keys=False))
    return filled


def _frequencies(robot, pose):
    model = spm_vib.vibration_model(robot, pose)
    return model.ideal().modes().frequencies_hz, model.compliant().modes().frequencies_hz


# --- MJCF: the Gough-Stewart -------------------------------------------------------------------


def _mjcf_inertial(inertia: pin.Inertia) -> str:
    I = inertia.inertia
    return f'<inertial pos="{_v(inertia.lever)}" mass="{float(inertia.mass)!r}" fullinertia="{_v([I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]])}"/>'


def _quat(R: np.ndarray) -> str:
    q = pin.Quaternion(R)
    return _v([q.w, q.x, q.y, q.z])


def _axis(model: pin.Model, joint_id: int) -> np.ndarray:
    """A revolute joint's axis in its own frame (the angular part of its motion subspace)."""
    joint = model.joints[joint_id]
    jdata = joint.createData()
    joint.calc(jdata, np.zeros(joint.nq))
    return np.asarray(jdata.S).reshape(6)[3:6]


def gough_stewart_mjcf(bundled) -> str:
    """The bundled Gough-Stewart as MJCF, defined assembled at home (MuJoCo's rule for
    ``<connect>``): each leg a root body with the two U-joint hinges (axes in the leg's home
    frame), the upper part on a slide (0 at the home length), the platform a free root body."""
    model, data = bundled.model, bundled.model.createData()
    q = bundled.home.q
    pin.forwardKinematics(model, data, q)
    pin.updateFramePlacements(model, data)
    P = bundled.platform_joint_id
    bodies = [
        (
            f'<body name="platform" pos="{_v(data.oMi[P].translation)}" quat="{_quat(data.oMi[P].rotation)}">'
            f'<freejoint name="platform_free"/>{_mjcf_inertial(model.inertias[P])}</body>'
        )
    ]
    connects, motors = [], []
    for k in range(1, 7):
        u1, u2, p = (model.getJointId(f"leg{k}_{n}") for n in ("u1", "u2", "p"))
        lower = data.oMi[u2]
        a1 = lower.rotation.T @ data.oMi[u1].rotation @ _axis(model, u1)
        length = q[model.idx_qs[p]]
        lo, hi = model.lowerPositionLimit[model.idx_qs[p]], model.upperPositionLimit[model.idx_qs[p]]
        bodies.append(
            f'<body name="leg{k}_lower" pos="{_v(lower.translation)}" quat="{_quat(lower.rotation)}">'
            f'<joint name="leg{k}_u1" type="hinge" axis="{_v(a1)}" range="-1.5707963 1.5707963"/>'
            f'<joint name="leg{k}_u2" type="hinge" axis="0 1 0" range="-1.5707963 1.5707963"/>{_mjcf_inertial(model.inertias[u2])}'
            f'<body name="leg{k}_upper" pos="0 0 {float(length)!r}"><joint name="leg{k}_p" type="slide" axis="0 0 1" '
            f'range="{float(lo - length)!r} {float(hi - length)!r}"/>{_mjcf_inertial(model.inertias[p])}</body></body>'
        )
        connects.append(f'<connect body1="leg{k}_upper" body2="platform" anchor="0 0 0"/>')
        motors.append(f'<motor joint="leg{k}_p"/>')
    return (
        f'<mujoco model="gs"><compiler angle="radian"/><worldbody>{"".join(bodies)}</worldbody>'
        f"<equality>{''.join(connects)}</equality><actuator>{''.join(motors)}</actuator></mujoco>"
    )


@pytest.fixture(scope="module")
def gough_stewart(tmp_path_factory):
    bundled = spm_vib.load_robot("gough_stewart")
    folder = tmp_path_factory.mktemp("gs")
    source = folder / "gs.xml"
    source.write_text(gough_stewart_mjcf(bundled))
    report = import_robot("mjcf", source, folder / "gs_imported")
    return bundled, report


def test_mjcf_gough_stewart_matches_the_bundled_robot(gough_stewart):
    bundled, report = gough_stewart
    by_joint = {w.spec.joint: w.spec for w in bundled.wrenches}
    imported = spm_vib.load_robot(_fill(report.spec_path, lambda w: (by_joint[w["joint"]].stiffness, by_joint[w["joint"]].damping)))
    assert len(imported.chains) == 6 and imported.spec.independent_coordinates is None
    for ours, reference in zip(_frequencies(imported, bundled.home.pose), _frequencies(bundled, bundled.home.pose)):
        np.testing.assert_allclose(ours, reference, rtol=TOLERANCE, atol=0)


def test_mjcf_every_joint_arrives_and_placeholders_are_listed(gough_stewart):
    _, report = gough_stewart
    imported = spm_vib.load_robot(report.spec_path)
    names = set(imported.model.names)
    assert {f"leg{k}_{n}" for k in range(1, 7) for n in ("u1", "u2", "p")} <= names  # composite split back
    text = report.spec_path.read_text()
    assert text.count("# PLACEHOLDER stiffness") == 6 and any("PLACEHOLDERS" in t for t in report.todo)


def test_mjcf_several_root_bodies_are_kept(tmp_path):
    """Two root bodies, joints in both: Pinocchio alone keeps the first (checked), the importer all."""
    xml = (
        '<mujoco><compiler angle="radian"/><worldbody>'
        '<body name="a"><joint name="ja" type="hinge" axis="0 0 1"/><inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/></body>'
        '<body name="b" pos="1 0 0"><joint name="jb" type="hinge" axis="0 0 1"/><inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/></body>'
        "</worldbody></mujoco>"
    )
    path = tmp_path / "two.xml"
    path.write_text(xml)
    alone = pin.buildModelAndConstraintsFromMJCF(str(path))[0]
    assert "jb" not in list(alone.names)  # the Pinocchio 4.1 behaviour the importer works around
    from spm_vib.importers.mjcf import read_mjcf

    graph = read_mjcf(path)
    assert {e.name for e in graph.edges} == {"ja", "jb"}


# --- Gepetto: the 3-RPS head -----------------------------------------------------------------


def _urdf_inertial(inertia: pin.Inertia) -> str:
    I = inertia.inertia
    return (
        f'<inertial><origin xyz="{_v(inertia.lever)}" rpy="0 0 0"/><mass value="{float(inertia.mass)!r}"/>'
        f'<inertia ixx="{float(I[0, 0])!r}" ixy="{float(I[0, 1])!r}" ixz="{float(I[0, 2])!r}" iyy="{float(I[1, 1])!r}" '
        f'iyz="{float(I[1, 2])!r}" izz="{float(I[2, 2])!r}"/></inertial>'
    )


def _origin(M: pin.SE3) -> str:
    return f'<origin xyz="{_v(M.translation)}" rpy="{_v(pin.rpy.matrixToRpy(M.rotation))}"/>'


def a3_head_gepetto(bundled) -> tuple[str, str]:
    """The bundled 3-RPS as a Gepetto robot: the platform hangs from leg 1's upper link by a gimbal
    (revolutes about x, y, z through the sphere centre; zero at the home orientation), legs 2 and
    3 are cut at their spheres (``3d`` pairs); at q = 0 the legs stand at their lower limit
    rotated to zero: the loops are open."""
    model, data = bundled.model, bundled.model.createData()
    pin.forwardKinematics(model, data, bundled.home.q)
    pin.updateFramePlacements(model, data)
    links = ['<link name="frame0"/>']
    joints = []
    for k in (1, 2, 3):
        r, p = model.getJointId(f"leg{k}_r"), model.getJointId(f"leg{k}_p")
        links += [
            f'<link name="leg{k}_lower">{_urdf_inertial(model.inertias[r])}</link>',
            f'<link name="leg{k}_upper">{_urdf_inertial(model.inertias[p])}</link>',
        ]
        joints.append(
            f'<joint name="leg{k}_r" type="revolute"><parent link="frame0"/><child link="leg{k}_lower"/>{_origin(model.jointPlacements[r])}'
            '<axis xyz="1 0 0"/><limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="1" velocity="1"/></joint>'
        )
        joints.append(
            f'<joint name="leg{k}_p" type="prismatic"><parent link="leg{k}_lower"/><child link="leg{k}_upper"/>{_origin(pin.SE3.Identity())}'
            '<axis xyz="0 0 1"/><limit lower="0.55" upper="0.95" effort="1" velocity="1"/></joint>'
        )
    upper = data.oMf[model.getFrameId("leg1_upper")]
    platform = data.oMf[bundled.platform_frame_id]
    parent = "leg1_upper"
    for axis, name in zip(("1 0 0", "0 1 0", "0 0 1"), ("leg1_s1", "leg1_s2", "leg1_s3")):
        links.append(f'<link name="{name}_link"/>')
        joints.append(
            f'<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{name}_link"/>{_origin(pin.SE3.Identity())}'
            f'<axis xyz="{axis}"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>'
        )
        parent = f"{name}_link"
    P = bundled.platform_joint_id
    links.append(f'<link name="platform">{_urdf_inertial(model.inertias[P])}</link>')
    joints.append(f'<joint name="platform_fix" type="fixed"><parent link="{parent}"/><child link="platform"/>{_origin(upper.inverse() * platform)}</joint>')
    for k in (1, 2, 3):
        frame = model.frames[model.getFrameId(f"platform_s{k}")]
        links.append(f'<link name="platform_s{k}"/>')
        joints.append(f'<joint name="platform_s{k}_fix" type="fixed"><parent link="platform"/><child link="platform_s{k}"/>{_origin(frame.placement)}</joint>')
    urdf = '<?xml version="1.0"?>\n<robot name="a3">' + "".join(links + joints) + "</robot>"
    robot_yaml = "closed_loop: [['leg2_upper', 'platform_s2'], ['leg3_upper', 'platform_s3']]\ntype: ['3d', '3d']\nname_mot: ['leg1_p', 'leg2_p', 'leg3_p']\n"
    return urdf, robot_yaml


@pytest.fixture(scope="module")
def a3_head(tmp_path_factory):
    bundled = spm_vib.load_robot("a3_head")
    folder = tmp_path_factory.mktemp("a3")
    urdf, robot_yaml = a3_head_gepetto(bundled)
    (folder / "robot.urdf").write_text(urdf)
    (folder / "robot.yaml").write_text(robot_yaml)
    report = import_robot("gepetto", folder, folder / "a3_imported", platform="platform")
    return bundled, report


def test_gepetto_a3_head_matches_the_bundled_robot(a3_head):
    bundled, report = a3_head
    by = {(w.spec.chain[-1], w.spec.kind): w.spec for w in bundled.wrenches}  # leg number and kind

    def stiffness(w):
        leg = w["joint"][3] if w["kind"] == "actuation" else w["chain"].split("_")[1][3]
        spec = by[(leg, w["kind"])]
        return spec.stiffness, spec.damping

    imported = spm_vib.load_robot(_fill(report.spec_path, stiffness))
    assert imported.spec.platform == "platform" and imported.spec.dof == 3
    for ours, reference in zip(_frequencies(imported, bundled.home.pose), _frequencies(bundled, bundled.home.pose)):
        np.testing.assert_allclose(ours, reference, rtol=TOLERANCE, atol=0)


def test_gepetto_home_is_closed_and_nearest_to_q0(a3_head):
    _, report = a3_head
    imported = spm_vib.load_robot(report.spec_path)
    assert imported.home.residual < 1e-10
    assert all(v in (0.0, 0.55) for v in imported.spec.assembly_mode.values())  # q = 0 clipped into the limits


# --- Gepetto: a five-bar with a coaxial cut, marker masses, no limits --------------------------

L1, L2, D = 0.25, 0.35, 0.2


def five_bar_gepetto(marker_mass: float = 1.0e-3) -> tuple[str, str]:
    """A planar five-bar as Gepetto writes it: the distal rods end in marker spheres on coaxial
    revolutes (closedloop1_A, closedloop1_B) welded by a 6d pair; revolute limits absent."""

    def inertial(m, x):
        return _urdf_inertial(pin.Inertia(m, np.array([x, 0.0, 0.0]), np.diag([1e-4, 1e-3, 1e-3])))

    links = [
        '<link name="built"/>',
        f'<link name="rod">{inertial(1.0, L1 / 2)}</link>',
        f'<link name="rod_2">{inertial(1.2, L2 / 2)}</link>',
        f'<link name="rod_3">{inertial(1.0, L1 / 2)}</link>',
        f'<link name="end_rod">{inertial(1.4, L2 / 2)}</link>',
        f'<link name="sphere">{inertial(marker_mass, 0.0)}</link>',
        f'<link name="sphere_2">{inertial(marker_mass, 0.0)}</link>',
        '<link name="effector"/>',
    ]

    def revolute(name, parent, child, xyz):
        return (
            f'<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/><origin xyz="{_v(xyz)}" rpy="0 0 0"/>'
            '<axis xyz="0 0 1"/><limit effort="1" velocity="20"/></joint>'
        )

    joints = [
        revolute("mot1", "built", "rod", (-D / 2, 0, 0)),
        revolute("free1", "rod", "rod_2", (L1, 0, 0)),
        revolute("closedloop1_A", "rod_2", "sphere", (L2, 0, 0)),
        revolute("mot2", "built", "rod_3", (D / 2, 0, 0)),
        revolute("free2", "rod_3", "end_rod", (L1, 0, 0)),
        revolute("closedloop1_B", "end_rod", "sphere_2", (L2, 0, 0)),
        '<joint name="effector_frame" type="fixed"><parent link="end_rod"/><child link="effector"/><origin xyz="0.4 0 0" rpy="0 0 0"/></joint>',
    ]
    urdf = '<?xml version="1.0"?>\n<robot name="onshape">' + "".join(links + joints) + "</robot>"
    return urdf, "closed_loop: [['closedloop1_A', 'closedloop1_B']]\ntype: ['6d']\nname_mot: ['mot1', 'mot2']\n"


def import_five_bar(folder, marker_mass: float = 1.0e-3):
    urdf, robot_yaml = five_bar_gepetto(marker_mass)
    source = folder / "source"
    source.mkdir(exist_ok=True)
    (source / "robot.urdf").write_text(urdf)
    (source / "robot.yaml").write_text(robot_yaml)
    return import_robot("gepetto", source, folder / "five_bar")


def test_gepetto_five_bar_report(tmp_path):
    report = import_five_bar(tmp_path, marker_mass=6.5e5)
    notes, todo = "\n".join(report.notes), "\n".join(report.todo)
    assert "redundant cut joints" in notes and "'closedloop1_A' and 'closedloop1_B'" in notes
    assert "platform: 'end_rod'" in notes  # two joints each; end_rod carries the effector
    assert "'sphere'" in todo and "marker link" in todo
    assert "joint 'mot1': no limits" in todo
    robot = spm_vib.load_robot(report.spec_path)
    assert robot.spec.dof == 2
    lower, upper = robot.model.lowerPositionLimit, robot.model.upperPositionLimit
    i = robot.model.idx_qs[robot.model.getJointId("mot1")]
    assert (lower[i], upper[i]) == (-2 * math.pi, 2 * math.pi)


def test_import_errors_name_the_file_and_field(tmp_path):
    urdf, _ = five_bar_gepetto()
    (tmp_path / "robot.urdf").write_text(urdf)
    (tmp_path / "robot.yaml").write_text("closed_loop: [['closedloop1_A', 'nowhere']]\ntype: ['6d']\nname_mot: ['mot1']\n")
    with pytest.raises(DescriptionError) as caught:
        import_robot("gepetto", tmp_path, tmp_path / "out")
    assert caught.value.field == "closed_loop[0]" and "'nowhere'" in str(caught.value) and "robot.yaml" in caught.value.source
    (tmp_path / "robot.yaml").write_text("closed_loop: [['closedloop1_A', 'closedloop1_B']]\ntype: ['2d']\n")
    with pytest.raises(DescriptionError) as caught:
        import_robot("gepetto", tmp_path, tmp_path / "out")
    assert caught.value.field == "type[0]"


def test_cli_import(tmp_path):
    urdf, robot_yaml = five_bar_gepetto()
    (tmp_path / "robot.urdf").write_text(urdf)
    (tmp_path / "robot.yaml").write_text(robot_yaml)
    result = subprocess.run(
        [sys.executable, "-m", "spm_vib.cli", "import", "gepetto", str(tmp_path), "--out", str(tmp_path / "fb")],
        check=False,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert result.returncode == 0, result.stderr
    assert "what you must fill in" in result.stdout and "PLACEHOLDERS" in result.stdout
    assert (tmp_path / "fb" / "fb.yaml").is_file()
