"""Shared machinery of the test suite: cached robots and poses, and independent references.

Everything computed here as a *reference* is built from Pinocchio (forward kinematics, frame
velocities, frame placements), the URDF text, or closed-form geometry, never from the
``spm_vib`` function under test.
"""

from __future__ import annotations

import functools
import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
import yaml

from spm_vib.base.pose import Pose
from spm_vib.description.catalog import robot_spec_path
from spm_vib.description.mechanism import Mechanism
from spm_vib.mechanism.assembly import Configuration, assemble
from spm_vib.mechanism.kinematics import MechanismKinematics, mechanism_kinematics
from spm_vib.mechanism.loading import load_robot

ROBOT_NAMES: tuple[str, ...] = ("a3_head", "gough_stewart", "rps2_ups2", "tricept")
#: The bundled robots of issue 9, kept out of ROBOT_NAMES because generic tests assume what holds
#: for the paper's four only: exactly six wrenches (test_wrenches), per-robot expectation tables
#: (test_description, test_vibration), yaw a dependent coordinate of every fewer-DOF robot
#: (test_assembly), gravity doing work on the followable motions (test_references; it does none
#: on the planar 3-RRR, gravity normal to its plane, nor on the balanced spherical 3-RRR). They
#: are tested in test_more_robots.py, test_invariance.py and, with every other robot,
#: test_one_kernel.py.
MORE_ROBOT_NAMES: tuple[str, ...] = ("upu3", "rrr3_planar", "rrr3_spherical", "ups8")
#: Bundled robots with loops inside their chains (the Delta's parallelograms), tested in test_loops.py
#: against tests/_delta.py (the hand-made leg descriptions of _handmade.py are serial).
LOOP_ROBOT_NAMES: tuple[str, ...] = ("delta",)
SIX_DOF_NAMES: tuple[str, ...] = ("x", "y", "z", "roll", "pitch", "yaw")
N_POSES = 12
SEEDS = {name: 20240 + i for i, name in enumerate(ROBOT_NAMES + MORE_ROBOT_NAMES)}
#: Poses are drawn uniformly in the workspace box shrunk by this fraction of each side, so that
#: a finite-difference step of ~1e-6 never leaves the box.
WORKSPACE_MARGIN = 1e-3

# --- robots and poses ----------------------------------------------------------------------


@functools.cache
def robot(name: str) -> Mechanism:
    """Each bundled robot, loaded once per session."""
    return load_robot(name)


#: Robots with fewer than 6 DOF (independent coordinates in the spec), read from the loaded specs
#: at collection time (``robot`` caches each model, so this loads nothing twice).
FEWER_DOF_ROBOTS: tuple[str, ...] = tuple(n for n in ROBOT_NAMES if robot(n).spec.independent_coordinates)
#: Robots with at least one constraint wrench, read from the loaded specs.
ROBOTS_WITH_CONSTRAINT_WRENCHES: tuple[str, ...] = tuple(n for n in ROBOT_NAMES if any(w.spec.kind == "constraint" for w in robot(n).wrenches))
# An empty list would turn the tests parametrised over it into an "empty parameter set" skip.
assert FEWER_DOF_ROBOTS and ROBOTS_WITH_CONSTRAINT_WRENCHES, "no robot to parametrise over"


@dataclass(frozen=True)
class PoseCase:
    """One assembled pose of a robot.

    Attributes:
        target: what was passed to ``assemble`` (a Pose for 6 DOF, else a coordinate dict).
        requested: the requested coordinates by name.
        config: the assembled configuration.
        kin: its chain-wise kinematics.
    """

    index: int
    target: Any
    requested: dict[str, float]
    config: Configuration
    kin: MechanismKinematics


def sample_targets(mech: Mechanism, n: int, seed: int) -> list[tuple[Any, dict[str, float]]]:
    """``n`` targets uniform inside the spec's workspace box (seeded)."""
    spec = mech.spec
    rng = np.random.default_rng(seed)
    names = spec.independent_coordinates or SIX_DOF_NAMES
    workspace = spec.workspace
    assert workspace is not None and set(names) <= set(workspace), f"{spec.name}: workspace must bound every coordinate"
    targets = []
    for _ in range(n):
        values = {}
        for name in names:
            lower, upper = workspace[name]
            margin = WORKSPACE_MARGIN * (upper - lower)
            values[name] = float(rng.uniform(lower + margin, upper - margin))
        if spec.independent_coordinates is None:
            targets.append((Pose.from_vector([values[k] for k in SIX_DOF_NAMES]), values))
        else:
            targets.append((dict(values), values))
    return targets


@functools.cache
def assembled_poses(name: str) -> tuple[PoseCase, ...]:
    """:data:`N_POSES` poses of a robot, assembled warm-started one after the other."""
    mech = robot(name)
    q = mech.home.q
    cases = []
    for index, (target, requested) in enumerate(sample_targets(mech, N_POSES, SEEDS[name])):
        config = assemble(mech, target, initial_q=q)
        q = config.q
        cases.append(PoseCase(index, target, requested, config, mechanism_kinematics(mech, config)))
    return tuple(cases)


# --- independent references ----------------------------------------------------------------


def forward(model: pin.Model, q: np.ndarray, v: np.ndarray | None = None) -> pin.Data:
    """A fresh Data with joint and frame placements (and velocities if ``v``) at ``q``."""
    data = model.createData()
    if v is None:
        pin.forwardKinematics(model, data, q)
    else:
        pin.forwardKinematics(model, data, q, v)
    pin.updateFramePlacements(model, data)
    return data


def rpy_of(R: np.ndarray) -> np.ndarray:
    """URDF roll-pitch-yaw of ``R = Rz(yaw) Ry(pitch) Rx(roll)`` (closed form)."""
    return np.array(
        [
            math.atan2(R[2, 1], R[2, 2]),
            math.atan2(-R[2, 0], math.hypot(R[0, 0], R[1, 0])),
            math.atan2(R[1, 0], R[0, 0]),
        ]
    )


def coordinates_of(placement: pin.SE3, tool_point: np.ndarray) -> dict[str, float]:
    """Every named coordinate (x..yaw, tool_x..tool_z) of a platform placement."""
    p, R = placement.translation, placement.rotation
    tool = p + R @ np.asarray(tool_point, dtype=float)
    values = [*p, *rpy_of(R), *tool]
    names = (*SIX_DOF_NAMES, "tool_x", "tool_y", "tool_z")
    return {k: float(v) for k, v in zip(names, values)}


def angle_difference(a: float, b: float) -> float:
    return float((a - b + math.pi) % (2 * math.pi) - math.pi)


def coordinate_error(requested: dict[str, float], reached: dict[str, float]) -> float:
    errors = []
    for name, value in requested.items():
        diff = angle_difference(reached[name], value) if name in ("roll", "pitch", "yaw") else reached[name] - value
        errors.append(abs(diff))
    return max(errors)


def platform_placement(mech: Mechanism, q: np.ndarray) -> pin.SE3:
    data = forward(mech.model, q)
    return data.oMf[mech.platform_frame_id].copy()


def platform_com(mech: Mechanism, placement_of_joint: pin.SE3) -> np.ndarray:
    return placement_of_joint.act(mech.model.inertias[mech.platform_joint_id].lever)


def swap(motion: np.ndarray) -> np.ndarray:
    """Pinocchio ``[v; w]`` -> paper ``[w; v]``."""
    motion = np.asarray(motion)
    return np.concatenate([motion[3:6], motion[0:3]])


def random_followable(kin: MechanismKinematics, rng: np.random.Generator) -> np.ndarray:
    T = kin.followable_basis
    return T @ rng.standard_normal(T.shape[1])


def displaced_placement(M: pin.SE3, com: np.ndarray, q_dot: np.ndarray, s: float) -> pin.SE3:
    """Platform placement after moving at ``q_dot = [w; v_c]`` for time ``s``: rotation
    ``exp3(w s)`` about world axes through the mass centre, mass-centre translation ``v_c s``."""
    w, v_c = q_dot[0:3], q_dot[3:6]
    dR = pin.exp3(w * s)
    R_new = dR @ M.rotation
    com_new = com + v_c * s
    origin_new = com_new + dR @ (M.translation - com)
    return pin.SE3(R_new, origin_new)


def target_for_placement(mech: Mechanism, placement: pin.SE3) -> Any:
    """What to pass to ``assemble`` to reach ``placement``: a Pose (6 DOF) or the independent
    coordinates read from it."""
    if mech.spec.independent_coordinates is None:
        return Pose(placement.translation.copy(), rpy_of(placement.rotation))
    coordinates = coordinates_of(placement, mech.spec.tool_point)
    return {k: coordinates[k] for k in mech.spec.independent_coordinates}


def com_model(mech: Mechanism) -> tuple[pin.Model, dict[str, int]]:
    """A copy of the model with an extra frame at every massive body's mass centre."""
    return _com_model(mech.name)


@functools.cache
def _com_model(name: str) -> tuple[pin.Model, dict[str, int]]:
    mech = robot(name)
    model = pin.Model(mech.model)
    frames = {}
    for joint_id in range(1, model.njoints):
        inertia = model.inertias[joint_id]
        if inertia.mass <= 0.0:
            continue
        body_frame = next(i for i, f in enumerate(model.frames) if f.type == pin.BODY and f.parentJoint == joint_id)
        link = model.frames[body_frame].name
        frames[link] = model.addFrame(pin.Frame(f"{link}__test_com", joint_id, body_frame, pin.SE3(np.eye(3), inertia.lever.copy()), pin.OP_FRAME))
    return model, frames


# --- URDF and files ------------------------------------------------------------------------


def urdf_joints(urdf_xml: str) -> dict[str, tuple[str, np.ndarray]]:
    """URDF joint name -> (type, unit axis in the joint frame)."""
    joints = {}
    for joint in ET.fromstring(urdf_xml).iter("joint"):
        axis = joint.find("axis")
        values = np.array([float(v) for v in axis.get("xyz").split()]) if axis is not None else np.array([1.0, 0.0, 0.0])
        joints[joint.get("name")] = (joint.get("type"), values / np.linalg.norm(values))
    return joints


def robot_files(name: str) -> tuple[Path, Path]:
    """(URDF, spec) files of a bundled robot in the repository."""
    spec_path = Path(robot_spec_path(name))
    spec = yaml.safe_load(spec_path.read_text())
    return spec_path.parent / spec["urdf"], spec_path


def read_robot(name: str) -> tuple[str, dict]:
    """A bundled robot's URDF text and spec mapping (a fresh copy)."""
    urdf_path, spec_path = robot_files(name)
    return urdf_path.read_text(), yaml.safe_load(spec_path.read_text())


def with_floating_joint_origin(urdf_xml: str, xyz: str = "0.02 -0.01 0.1", rpy: str = "0.1 -0.05 0.3") -> str:
    """The URDF with an origin on the platform's floating joint."""
    start = urdf_xml.index('<joint name="platform_joint" type="floating">')
    origin = urdf_xml.index("<origin", start)
    end = urdf_xml.index("/>", origin)
    return urdf_xml[:origin] + f'<origin xyz="{xyz}" rpy="{rpy}" ' + urdf_xml[end:]


def write_robot_copy(directory: Path, name: str, spec: dict, urdf_xml: str | None) -> Path:
    """Write ``spec`` (and ``urdf_xml`` unless None) into ``directory``; return the spec path."""
    directory.mkdir(parents=True, exist_ok=True)
    if urdf_xml is not None:
        (directory / spec["urdf"]).write_text(urdf_xml)
    spec_path = directory / f"{name}.yaml"
    spec_path.write_text(yaml.safe_dump(spec, sort_keys=False))
    return spec_path


# --- finite differences --------------------------------------------------------------------

FD_STEP = 1e-6


@dataclass(frozen=True)
class FiniteDifference:
    """Central difference of the assembly along a followable platform velocity.

    Attributes:
        q_dot: the followable platform velocity ``[w; v_c]``.
        v_fd: ``pin.difference(q-, q+) / 2h`` (tree velocity, Pinocchio layout).
        placement_error: largest distance (m or rad) between a re-assembled platform and the
            displaced placement it was asked for (dependent coordinates included).
    """

    case: PoseCase
    q_dot: np.ndarray
    v_fd: np.ndarray
    placement_error: float


@functools.cache
def finite_differences(name: str) -> tuple[FiniteDifference, ...]:
    """One :class:`FiniteDifference` per assembled pose of ``name`` (random followable direction)."""
    mech = robot(name)
    model = mech.model
    rng = np.random.default_rng(SEEDS[name] + 1000)
    result = []
    for case in assembled_poses(name):
        q_dot = random_followable(case.kin, rng)
        data = forward(model, case.config.q)
        M = data.oMf[mech.platform_frame_id].copy()
        com = platform_com(mech, data.oMi[mech.platform_joint_id])
        qs, error = [], 0.0
        for sign in (+1.0, -1.0):
            wanted = displaced_placement(M, com, q_dot, sign * FD_STEP)
            config = assemble(mech, target_for_placement(mech, wanted), initial_q=case.config.q)
            reached = platform_placement(mech, config.q)
            error = max(
                error, float(np.linalg.norm(reached.translation - wanted.translation)), float(np.linalg.norm(pin.log3(reached.rotation.T @ wanted.rotation)))
            )
            qs.append(config.q)
        v_fd = pin.difference(model, qs[1], qs[0]) / (2.0 * FD_STEP)
        result.append(FiniteDifference(case, q_dot, v_fd, error))
    return tuple(result)


def rpy_rate_matrix(rpy: np.ndarray) -> np.ndarray:
    """``E`` with world angular velocity ``w = E @ rpy_dot`` for ``R = Rz(y) Ry(p) Rx(r)``."""
    _, p, y = rpy
    return np.column_stack(
        [
            [math.cos(y) * math.cos(p), math.sin(y) * math.cos(p), -math.sin(p)],
            [-math.sin(y), math.cos(y), 0.0],
            [0.0, 0.0, 1.0],
        ]
    )


def coordinate_rate_map(mech: Mechanism, placement: pin.SE3, com: np.ndarray, names: tuple[str, ...] | None = None) -> np.ndarray:
    """Rates of the named coordinates (default: the independent ones) per ``q_dot = [w; v_c]``
    (d x 6), closed form."""
    p, R = placement.translation, placement.rotation
    E_inv = np.linalg.inv(rpy_rate_matrix(rpy_of(R)))
    tool = p + R @ mech.spec.tool_point
    rows = []
    for name in names or mech.spec.independent_coordinates:
        if name in ("x", "y", "z") or name.startswith("tool_"):
            point = p if len(name) == 1 else tool
            axis = "xyz".index(name[-1])
            # v_point = v_c + w x (point - c) = v_c - skew(point - c) w
            lever = point - com
            row = np.zeros(6)
            row[0:3] = np.cross(lever, np.eye(3)[axis])  # e . (w x lever) = w . (lever x e)
            row[3 + axis] = 1.0
        else:
            row = np.concatenate([E_inv[("roll", "pitch", "yaw").index(name)], np.zeros(3)])
        rows.append(row)
    return np.vstack(rows)
