"""The stacked compliant model against Pinocchio's extended tree, pose by pose.

``ModelStack.structural("compliant")`` builds no tree: it stacks the robot's joint screws and the
virtual joints' screws over the poses (spm_vib.vibration.compliant). The reference
(spm_vib.checks.pinocchio_reference: ``springs``, ``compliant_tree``, ``linearise``) inserts the virtual
joints into a Pinocchio model with ``addJoint`` at each pose and linearises it with ``crba``,
``computeGeneralizedGravity`` and the null space of its closure Jacobian. On every bundled robot,
at several poses of one stack with a failing pose among them: M, K, C, basis, gravity and
clearance forces and frequencies equal to 1e-9 relative (matrices: of their largest entry), and
the failing pose keeps the error the one-pose path raises.

Every bundled robot's compliant model has the six platform coordinates (``basis = I``: the
closures leave no internal motion), so ``G = N (P N)^-1`` is unique and the coordinates of both
are the same; with internal coordinates they would be equal only up to an orthogonal change of
the internal basis.
"""

from __future__ import annotations

import numpy as np
import pytest
from _helpers import LOOP_ROBOT_NAMES, MORE_ROBOT_NAMES, ROBOT_NAMES, robot, sample_targets

import spm_vib
from spm_vib.base.errors import SpmVibError
from spm_vib.base.pose import Pose
from spm_vib.checks.pinocchio_reference import compliant_tree, linearise, springs
from spm_vib.mechanism.assembly import assemble_stack
from spm_vib.vibration.model import vibration_model_stack
from spm_vib.vibration.modes import undamped_modes

TOLERANCE = 1e-9
ALL_ROBOTS = ROBOT_NAMES + MORE_ROBOT_NAMES + LOOP_ROBOT_NAMES


def _outside(mechanism) -> object:
    """A target the assembly refuses (beyond the workspace box)."""
    spec = mechanism.spec
    if spec.independent_coordinates is None:
        return Pose(spec.home_pose.position + np.array([0.0, 0.0, 1.0]))
    name, (_, upper) = next(iter(spec.workspace.items()))
    return dict(sample_targets(mechanism, 1, 0)[0][1], **{name: upper + 1.0})


def _close(ours: np.ndarray, theirs: np.ndarray, what: str) -> None:
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=TOLERANCE * max(np.abs(theirs).max(), 1e-300), err_msg=what)


@pytest.mark.parametrize("name", ALL_ROBOTS)
def test_stacked_compliant_model_equals_pinocchio_extended_tree(name):
    mechanism = robot(name)
    targets = [t for t, _ in sample_targets(mechanism, 4, seed=13)]
    targets.insert(2, _outside(mechanism))
    models = vibration_model_stack(mechanism, assemble_stack(mechanism, targets), constraint_stiffness_scale=3.0)
    stack = models.structural("compliant")
    with pytest.raises(SpmVibError) as raised:
        spm_vib.vibration_model(mechanism, targets[2])
    failure = stack.failures[2]
    assert type(failure) is type(raised.value) and str(failure) == str(raised.value)
    assert np.isnan(stack.M[2]).all()
    for i in (0, 1, 3, 4):
        assert stack.failures[i] is None
        model = models.at(i)
        kinematics = model.kinematics
        reference = linearise(compliant_tree(kinematics, springs(kinematics, model.stiffness, model.damping, model.clearance)), model.gravity)
        assert stack.M.shape[1] == reference.M.shape[0] == 6
        np.testing.assert_allclose(reference.basis, np.eye(6), atol=0)
        for field in ("M", "K", "C", "basis", "gravity_force", "clearance_force"):
            _close(getattr(stack, field)[i], getattr(reference, field), f"{name} pose {i}: {field}")
        ours = undamped_modes(stack.M[i], stack.K[i], stack.C[i], "unit", stack.basis[i]).frequencies_hz
        theirs = undamped_modes(reference.M, reference.K, reference.C, "unit", reference.basis).frequencies_hz
        np.testing.assert_allclose(ours, theirs, rtol=TOLERANCE, atol=0)
        one = model.compliant()  # the per-pose API: the stack of one
        for field in ("M", "K", "C", "basis", "gravity_force", "clearance_force"):
            _close(getattr(one, field), getattr(stack, field)[i], f"{name} pose {i}: {field} (one pose)")
