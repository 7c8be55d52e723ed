"""The batched fast path (spm_vib.batched) against the per-pose reference path, robot by robot.

Both paths must give the same poses ok, the same reasons for the others, and the same numbers:
frequencies, coordinates and the VRI to 1e-9 relative, also where natural frequencies repeat
(the symmetric robots at untilted poses), since both paths fix the basis of a repeated
eigenspace by the same rule (spm_vib.vibration.modes.canonical_repeated_basis).
"""

from __future__ import annotations

import re

import numpy as np
import pytest

import spm_vib
from _helpers import ROBOT_NAMES, read_robot, robot, sample_targets
from spm_vib.description.builder import build_robot
from spm_vib.errors import InvalidArgumentError
from spm_vib.pose import COORDINATE_NAMES, Pose
from spm_vib.sweep import sweep_poses

TIGHT = 1e-9


def _without_round_off(reason: str) -> str:
    """A reason with its round-off-sized numbers (|x| < 1e-9) written as 0: the two paths start
    their assemblies from different configurations, so those digits differ."""
    tiny_as_zero = re.sub(r"-?\d+(\.\d+)?e-(\d+)", lambda m: "0" if int(m.group(2)) >= 9 else m.group(0), reason)
    return re.sub(r"-0(?![.\d])", "0", tiny_as_zero)  # and a negative zero


def _compare(reference, fast) -> None:
    assert np.array_equal(reference.ok, fast.ok)
    assert reference.error_types == fast.error_types
    assert [_without_round_off(r) for r in reference.reasons] == [_without_round_off(r) for r in fast.reasons]
    ok = reference.ok
    f_ref, f_fast = reference.frequencies_hz[ok], fast.frequencies_hz[ok]
    np.testing.assert_allclose(f_fast, f_ref, rtol=TIGHT, atol=0)
    np.testing.assert_allclose(fast.vri[ok], reference.vri[ok], rtol=TIGHT, atol=0)
    for name in COORDINATE_NAMES:
        np.testing.assert_allclose(fast.coordinates[name][ok], reference.coordinates[name][ok], rtol=0, atol=TIGHT)


def _bad_targets(mechanism) -> list:
    """A pose outside the workspace and, for fewer-DOF robots, a full Pose it cannot reach."""
    spec = mechanism.spec
    name, (lower, upper) = next(iter(spec.workspace.items()))
    if spec.independent_coordinates is None:
        outside = Pose(spec.home_pose.position + np.array([0.0, 0.0, 1.0]))
        return [outside]
    home = {k: v for k, v in sample_targets(mechanism, 1, 0)[0][1].items()}
    outside = dict(home, **{name: upper + 1.0}) if name in home else None
    unreachable = Pose(spec.home_pose.position + np.array([0.0, 0.003, 0.0]), np.array([0.0, 0.0, 0.02]))
    return [t for t in (outside, unreachable) if t is not None]


@pytest.mark.parametrize("name", ROBOT_NAMES)
@pytest.mark.parametrize("options", [{}, {"normalisation": "mass", "offset": "add", "gravity": False, "c1": 0.5, "c2": 2.0}])
def test_batched_equals_reference(name, options):
    mechanism = robot(name)
    targets = [t for t, _ in sample_targets(mechanism, 12, seed=5)] + _bad_targets(mechanism)
    reference = sweep_poses(mechanism, targets, method="reference", progress=False, **options)
    fast = sweep_poses(mechanism, targets, method="batched", progress=False, **options)
    assert reference.ok[:12].all() and not reference.ok[-1]  # good poses, and the bad ones flagged
    _compare(reference, fast)


def test_batched_unreachable_and_singular_poses_keep_their_reasons(tmp_path):
    """A pose beyond a leg's stroke (spec without workspace) and an actuation-singular layout."""
    urdf, spec = read_robot("gough_stewart")
    del spec["workspace"]
    free = spm_vib.load_description(urdf, spec)
    targets = [spec_pose for spec_pose in (Pose([0.0, 0.0, 0.8]), Pose([0.0, 0.0, 1.3]), Pose([0.01, 0.0, 0.8]))]
    reference = sweep_poses(free, targets, method="reference", progress=False)
    fast = sweep_poses(free, targets, method="batched", progress=False)
    assert fast.error_types == ["", "UnreachablePoseError", ""]
    _compare(reference, fast)
    singular = build_robot("rps2_ups2", platform_angles=[0, 90, 180, 270])
    mechanism = spm_vib.load_description(singular.urdf_xml, singular.spec)
    targets = [{"x": 0.0, "z": z, "roll": 0.0, "pitch": 0.0} for z in (0.68, 0.7)] + [{"x": 0.0, "z": 0.7, "roll": 0.05, "pitch": 0.0}]
    reference = sweep_poses(mechanism, targets, method="reference", progress=False)
    fast = sweep_poses(mechanism, targets, method="batched", progress=False)
    assert fast.error_types[:2] == ["UnstableModelError"] * 2
    _compare(reference, fast)


def test_batched_refuses_options_it_does_not_cover():
    mechanism = robot("tricept")
    with pytest.raises(InvalidArgumentError, match="overall model"):
        sweep_poses(mechanism, [], model="ideal", method="batched")
    with pytest.raises(InvalidArgumentError, match="paper"):
        sweep_poses(mechanism, [], rows="reciprocal", method="batched")
