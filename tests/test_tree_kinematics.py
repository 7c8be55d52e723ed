"""The stacked forward kinematics (spm_vib.mechanism.tree_kinematics, compiled loops of spm_vib.numerics.kernels) and rotation conversions
(spm_vib.numerics.rotations) against Pinocchio's own algorithms, configuration by configuration.

References: ``forwardKinematics`` / ``computeJointJacobians`` (``data.oMi``, ``data.J``),
``updateFramePlacements`` (``data.oMf``),
``pin.integrate``, ``pin.log3``, ``pin.rpy``. Tolerance 1e-12 (m, rad; the robots are about
1 m in size), round-off apart.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from _helpers import robot

import spm_vib
from spm_vib.base.conventions import twist_from_pinocchio
from spm_vib.mechanism.tree_kinematics import tree_kinematics
from spm_vib.numerics.kernels import log3
from spm_vib.numerics.rotations import (
    quaternion_from_rotation,
    rotation_from_rpy,
    rpy_from_rotation,
)

TIGHT = 1e-12


def _random_configurations(model: pin.Model, n: int, seed: int) -> np.ndarray:
    np.random.seed(seed)  # pin.randomConfiguration draws from numpy's global generator
    return np.array([pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq)) for _ in range(n)])


@pytest.mark.parametrize("name", spm_vib.bundled_robot_names())
def test_placements_screws_and_frames_match_pinocchio(name):
    mechanism = robot(name)
    model, data = mechanism.model, mechanism.model.createData()
    tree = tree_kinematics(mechanism)
    q = _random_configurations(model, 5, seed=3)
    placements = tree.placements(q)
    homogeneous = placements.homogeneous()
    frames = tree.frames(placements)
    screws = tree.joint_screws(placements)
    for n, qn in enumerate(q):
        pin.computeJointJacobians(model, data, qn)
        pin.updateFramePlacements(model, data)
        for j in range(model.njoints):
            np.testing.assert_allclose(homogeneous[n, j], data.oMi[j].homogeneous, atol=TIGHT)
        np.testing.assert_allclose(screws[n], twist_from_pinocchio(data.J), atol=TIGHT)
        for f in range(len(model.frames)):
            np.testing.assert_allclose(frames.rotations[n, f], data.oMf[f].rotation, atol=TIGHT)
            np.testing.assert_allclose(frames.positions[n, f], data.oMf[f].translation, atol=TIGHT)


@pytest.mark.parametrize("name", ["tricept", "gough_stewart", "delta"])
def test_integrate_matches_pinocchio(name):
    mechanism = robot(name)
    model = mechanism.model
    tree = tree_kinematics(mechanism)
    q = _random_configurations(model, 5, seed=5)
    rng = np.random.default_rng(8)
    dv = rng.standard_normal((5, model.nv)) * np.array([[1e-9], [1e-3], [0.3], [1.0], [3.0]])  # small to large steps
    moved = tree.integrate(q, dv)
    for n in range(5):
        reference = pin.integrate(model, q[n], dv[n])
        np.testing.assert_allclose(pin.difference(model, reference, moved[n]), 0.0, atol=TIGHT)


def test_a_subset_of_frames_is_the_full_arrays_sliced():
    mechanism = robot("tricept")
    tree = tree_kinematics(mechanism)
    placements = tree.placements(_random_configurations(mechanism.model, 3, seed=1))
    ids = np.array([mechanism.platform_frame_id, mechanism.tool_frame_id, 2])
    full, part = tree.frames(placements), tree.frames(placements, ids)
    np.testing.assert_array_equal(part.positions, full.positions[:, ids])
    np.testing.assert_array_equal(part.rotations, full.rotations[:, ids])


def _rotations(seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    out = [pin.exp3(rng.standard_normal(3) * scale) for scale in (1e-9, 1e-5, 1e-2, 0.5, 1.5) for _ in range(20)]
    for k in range(40):  # approaching a half turn
        axis = rng.standard_normal(3)
        out.append(pin.exp3(axis / np.linalg.norm(axis) * (np.pi - 10.0 ** (-k / 5))))
    out += [np.eye(3), pin.exp3(np.array([np.pi, 0.0, 0.0]))]
    return np.array(out)


def test_log3_matches_pinocchio_and_inverts_exp():
    R = _rotations(2)
    w = np.zeros((len(R), 3))
    for Rn, wn in zip(R, w):
        log3(np.ascontiguousarray(Rn), wn)
    for Rn, wn in zip(R, w):
        np.testing.assert_allclose(pin.exp3(wn), Rn, atol=1e-12)
        assert np.linalg.norm(wn) <= np.pi + 1e-12
        if np.pi - np.linalg.norm(wn) > 1e-3:  # away from a half turn, where +-w are both logs
            np.testing.assert_allclose(wn, pin.log3(Rn), atol=1e-10)


def test_quaternions_round_trip_and_match_pinocchio_up_to_sign():
    R = _rotations(4)
    quaternion = quaternion_from_rotation(R)
    for Rn, qn in zip(R, quaternion):
        np.testing.assert_allclose(pin.Quaternion(qn[3], *qn[:3]).toRotationMatrix(), Rn, atol=TIGHT)
        reference = pin.Quaternion(Rn).coeffs()
        assert min(np.abs(reference - qn).max(), np.abs(reference + qn).max()) < TIGHT


def test_rpy_conversions_match_pinocchio():
    rng = np.random.default_rng(6)
    rpy = rng.uniform([-np.pi, -1.5, -np.pi], [np.pi, 1.5, np.pi], size=(200, 3))
    R = rotation_from_rpy(rpy)
    for angles, Rn in zip(rpy, R):
        np.testing.assert_allclose(Rn, pin.rpy.rpyToMatrix(angles), atol=TIGHT)
    np.testing.assert_allclose(rpy_from_rotation(R), rpy, atol=1e-10)


def test_the_wrappers_check_shapes_before_the_unchecked_loops():
    mechanism = robot("tricept")
    tree = tree_kinematics(mechanism)
    q = _random_configurations(mechanism.model, 2, seed=4)
    for bad in (q[:, :5], q[0]):
        with pytest.raises(spm_vib.InvalidArgumentError, match=r"configurations must be an array \(N, 19\)"):
            tree.placements(bad)
    with pytest.raises(spm_vib.InvalidArgumentError, match=r"velocity steps must be an array \(N, 18\)"):
        tree.integrate(q, np.zeros((2, 3)))
