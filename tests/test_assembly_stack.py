"""Assembly of a stack of targets (spm_vib.mechanism.assembly.assemble_stack).

Each assembled configuration is checked with Pinocchio's own forward kinematics (closure
residual, requested coordinates, joint limits), for every bundled robot; a stack that mixes
good targets with bad ones (outside the workspace, not a number, unreachable, the wrong kind)
keeps each target's own error, with the message the one-target call raises, and solves the
others as if they were alone.
"""

from __future__ import annotations

import re

import numpy as np
import pinocchio as pin
import pytest
from _helpers import coordinate_error, coordinates_of, forward, robot, sample_targets

import spm_vib
from spm_vib.base.errors import AssemblyError, PoseOutsideWorkspaceError, SpmVibError
from spm_vib.base.pose import COORDINATE_NAMES, Pose, pose_coordinates
from spm_vib.mechanism.assembly import assemble, assemble_stack, check_target, check_targets, closure_system
from spm_vib.vibration.model import vibration_model_stack

RESIDUAL = 1e-10


def _bad_targets(mechanism) -> list:
    """Targets that must fail: outside the workspace, a NaN, a wrong key set, the wrong type, far away."""
    spec = mechanism.spec
    names = spec.independent_coordinates or ("x", "y", "z", "roll", "pitch", "yaw")
    home = dict(zip(("x", "y", "z", "roll", "pitch", "yaw"), spec.home_pose.vector()))
    first = names[0]
    lower, upper = spec.workspace[first]
    outside = {**{n: home.get(n, 0.5 * sum(spec.workspace[n])) for n in names}, first: upper + 0.5 * (upper - lower) + 0.01}
    for name in names:
        if name.startswith("tool"):
            outside.setdefault(name, 0.5 * sum(spec.workspace[name]))
    not_a_number = {**{n: 0.5 * sum(spec.workspace[n]) for n in names}, first: float("nan")}
    wrong_keys = {"nonsense": 1.0}
    far = Pose(spec.home_pose.position + np.array([0.0, 0.0, 50.0]), spec.home_pose.rpy)
    return [outside, not_a_number, wrong_keys, "not a pose", far]


@pytest.mark.parametrize("name", spm_vib.bundled_robot_names())
def test_stacked_configurations_close_every_loop_with_pinocchio(name):
    mechanism = robot(name)
    targets = sample_targets(mechanism, 6, seed=11)
    stack = assemble_stack(mechanism, [t for t, _ in targets])
    assert stack.ok.sum() >= 4, [str(f) for f in stack.failures if f is not None]
    model = mechanism.model
    for i, (_, requested) in enumerate(targets):
        if not stack.ok[i]:
            continue
        q = stack.q[i]
        data = forward(model, q)
        for chain in mechanism.chains:
            for closure in chain.closures:
                a, b = data.oMf[closure.chain_frame_id], data.oMf[closure.other_frame_id]
                assert np.linalg.norm(a.translation - b.translation) < RESIDUAL
                if closure.type == "weld":
                    assert np.linalg.norm(pin.log3(a.rotation @ b.rotation.T)) < RESIDUAL
                elif closure.type == "revolute":
                    assert abs(a.rotation[:, 2] @ b.rotation[:, 0]) < RESIDUAL and abs(a.rotation[:, 2] @ b.rotation[:, 1]) < RESIDUAL
            for qi in chain.q_indices:
                assert model.lowerPositionLimit[qi] - 1e-12 <= q[qi] <= model.upperPositionLimit[qi] + 1e-12
        placement = data.oMf[mechanism.platform_frame_id]
        assert coordinate_error(requested, coordinates_of(placement, mechanism.spec.tool_point)) < 1e-10
        configuration = stack.configuration(i)
        np.testing.assert_allclose(configuration.pose.position, placement.translation, atol=1e-12)
        np.testing.assert_allclose(configuration.pose.rotation, placement.rotation, atol=1e-12)
        pose = configuration.pose  # made without Pose's checks: a pose they pass, read-only as theirs
        np.testing.assert_array_equal(pose.vector(), Pose(pose.position, pose.rpy).vector())
        assert pose.position.shape == pose.rpy.shape == (3,) and not pose.position.flags.writeable and not pose.rpy.flags.writeable
        assert configuration.residual < RESIDUAL


@pytest.mark.parametrize("name", ["tricept", "gough_stewart", "delta", "rrr3_planar"])
def test_a_mixed_stack_keeps_each_targets_own_error_and_solves_the_rest(name):
    mechanism = robot(name)
    good = [t for t, _ in sample_targets(mechanism, 3, seed=4)]
    bad = _bad_targets(mechanism)
    targets = [good[0], *bad[:2], good[1], *bad[2:], good[2]]
    stack = assemble_stack(mechanism, targets)
    for i, target in enumerate(targets):
        try:
            alone = assemble(mechanism, target)
        except SpmVibError as error:
            failure = stack.failures[i]
            assert type(failure) is type(error) and str(failure) == str(error), (i, failure, error)
            with pytest.raises(type(error)):
                stack.configuration(i)
            continue
        assert stack.failures[i] is None
        np.testing.assert_allclose(stack.q[i], alone.q, atol=1e-12)
    assert isinstance(stack.failures[1], PoseOutsideWorkspaceError) and isinstance(stack.failures[6], AssemblyError)
    assert all(isinstance(stack.failures[k], spm_vib.InvalidArgumentError) for k in (2, 4, 5))  # bad arguments, not poses


def test_check_targets_errors_name_the_coordinate_and_the_workspace():
    mechanism = robot("tricept")
    values, failures = check_targets(mechanism, _bad_targets(mechanism))
    outside = failures[0]
    assert "outside the workspace: tool_x=" in str(outside)
    lower, upper = mechanism.spec.workspace["tool_x"]
    assert outside.field == "workspace.tool_x" and outside.value == pytest.approx(upper + 0.5 * (upper - lower) + 0.01, abs=1e-15)
    assert outside.pose["tool_x"] == outside.value
    assert "tool_x=nan is not a finite number" in str(failures[1]) and failures[1].field == "target.tool_x"
    assert "'nonsense' is none of them" in str(failures[2]) and failures[2].field == "target.nonsense"
    assert "got str" in str(failures[3]) and failures[3].field == "target" and failures[3].value == "str"
    assert np.all(np.isnan(values[:4]))


@pytest.mark.parametrize("name", ["tricept", "gough_stewart"])
def test_coordinates_left_out_stay_at_home(name):
    """A mapping may give some coordinates only: the others keep their home values, and the
    assembled platform is where the full set puts it (checked against the home pose's own
    coordinates, moved in one coordinate)."""
    mechanism = robot(name)
    names = mechanism.spec.independent_coordinates or ("x", "y", "z", "roll", "pitch", "yaw")
    home = pose_coordinates(mechanism.home.pose, mechanism.spec.tool_point)
    moved = names[-1]
    lower, upper = mechanism.spec.workspace.get(moved, (home[moved] - 0.1, home[moved] + 0.1))
    target = 0.5 * (home[moved] + upper)
    partial = assemble(mechanism, {moved: target})
    reached = pose_coordinates(partial.pose, mechanism.spec.tool_point)
    expected = {**{n: home[n] for n in names}, moved: target}
    assert {n: reached[n] for n in names} == pytest.approx(expected, abs=1e-9)
    assert check_target(mechanism, {moved: target}) == pytest.approx(expected, abs=0)


def test_an_empty_stack_is_empty():
    stack = assemble_stack(robot("gough_stewart"), [])
    assert stack.q.shape == (0, robot("gough_stewart").model.nq) and stack.failures == ()


@pytest.mark.parametrize(
    ("start", "message"),
    [
        (np.zeros(3), "initial_q must have 25 values (a Pinocchio configuration) per target, got shape (3,)"),
        ("abc", "initial_q must be 25 numbers (a Pinocchio configuration), got str"),
        (np.full(25, np.nan), "initial_q holds values that are not finite"),
    ],
)
def test_a_bad_start_is_refused_with_one_clear_error(start, message):
    mechanism = robot("gough_stewart")
    with pytest.raises(spm_vib.InvalidArgumentError, match=re.escape(message)):
        assemble(mechanism, mechanism.spec.home_pose, initial_q=start)


def test_a_start_far_off_fails_as_unreachable_not_as_nan():
    """A start whose residual overflows must not pass the tolerance (NaN compares false)."""
    mechanism = robot("gough_stewart")
    with pytest.raises(spm_vib.UnreachablePoseError, match="cannot be closed"):
        assemble(mechanism, mechanism.spec.home_pose, initial_q=np.full(mechanism.model.nq, 1e300))


def test_hostile_targets_fail_alone_and_a_single_target_is_not_a_list():
    mechanism = robot("tricept")
    good = {"tool_x": 0.0, "tool_y": 0.0, "tool_z": 1.2}
    stack = assemble_stack(mechanism, [good, {**good, "tool_x": 10**400}, {**good, "tool_x": True}, {**good, "tool_x": np.True_}])
    assert stack.ok.tolist() == [True, False, False, False]
    for failure in stack.failures[1:]:
        assert isinstance(failure, spm_vib.InvalidArgumentError) and "is not a finite number" in str(failure) and failure.field == "target.tool_x"
    for single in (good, Pose(np.zeros(3))):
        with pytest.raises(spm_vib.InvalidArgumentError, match="must be a sequence of targets"):
            assemble_stack(mechanism, single)
    assert assemble_stack(mechanism, (t for t in [good])).ok.tolist() == [True]  # any iterable


def test_a_start_is_normalised_and_a_zero_quaternion_refused():
    mechanism = robot("rrr3_spherical")  # fewer DOFs: the platform's quaternion is an unknown
    target = {"roll": 0.05, "pitch": -0.07, "yaw": 0.08}
    closed = assemble(mechanism, target)
    i = mechanism.model.idx_qs[mechanism.platform_joint_id]
    start = closed.q.copy()
    start[i + 3 : i + 7] *= 3.0
    again = assemble(mechanism, target, start)
    assert abs(np.linalg.norm(again.q[i + 3 : i + 7]) - 1.0) < 1e-12
    data = forward(mechanism.model, again.q)
    for chain in mechanism.chains:
        for closure in chain.closures:
            assert np.linalg.norm(data.oMf[closure.chain_frame_id].translation - data.oMf[closure.other_frame_id].translation) < RESIDUAL
    start[i + 3 : i + 7] = 0.0
    with pytest.raises(spm_vib.InvalidArgumentError, match="quaternion .* is zero"):
        assemble(mechanism, target, start)


def test_a_model_refuses_another_robots_assembly_and_an_open_configuration():
    tricept, gough = robot("tricept"), robot("gough_stewart")
    with pytest.raises(spm_vib.InvalidArgumentError, match="the assembly is of 'gough_stewart'"):
        vibration_model_stack(tricept, assemble_stack(gough, [gough.spec.home_pose]))
    with pytest.raises(spm_vib.InvalidArgumentError, match="not 19 finite values"):
        spm_vib.vibration_model(tricept, configuration=gough.home)
    opened = spm_vib.Configuration(q=tricept.home.q + 0.1, pose=tricept.home.pose, closure_residuals=tricept.home.closure_residuals)
    with pytest.raises(spm_vib.AssemblyError, match="does not close its chains"):
        spm_vib.vibration_model(tricept, configuration=opened)


@pytest.mark.parametrize("name", spm_vib.bundled_robot_names())
def test_the_assembly_jacobian_is_the_derivative_of_its_equations(name):
    """Every row of the closure system (closures of each kind, and the six platform coordinates,
    roll-pitch-yaw rates included) against central differences along ``pin.integrate`` at an
    assembled configuration (where a weld's ``log3`` rate is ``w_a - w_b``), to 1e-6."""
    mechanism = robot(name)
    system = closure_system(mechanism, COORDINATE_NAMES[:6], platform_fixed=False)
    q = assemble(mechanism, sample_targets(mechanism, 1, seed=2)[0][0]).q
    targets = np.zeros((1, 6))
    J = system.evaluate(q[None], targets).jacobian[0]
    rng = np.random.default_rng(5)
    h = 1e-6
    for _ in range(3):
        dv = np.zeros(mechanism.model.nv)
        dv[system.columns] = rng.standard_normal(system.columns.size)
        plus = system.evaluate(pin.integrate(mechanism.model, q, h * dv)[None], targets, with_jacobian=False).residual[0]
        minus = system.evaluate(pin.integrate(mechanism.model, q, -h * dv)[None], targets, with_jacobian=False).residual[0]
        np.testing.assert_allclose(J @ dv[system.columns], (plus - minus) / (2 * h), atol=1e-6)


@pytest.mark.parametrize("name", ["tricept", "gough_stewart"])
def test_closure_equations_that_lose_rank_name_the_chain_of_the_lost_motion(name):
    """The rank decision after Newton (assembly._rank_failures): the closure Jacobian at home
    with one column of chain 'leg2' copied onto another of that chain has the null vector
    e_a - e_b, so its smallest singular value is 0 and the lost motion lies in 'leg2'; the
    Jacobian at home itself, certified or not, is of full rank and passes."""
    from spm_vib.base.errors import SingularPoseError
    from spm_vib.mechanism.assembly import _rank_failures, target_coordinate_names

    mechanism = robot(name)
    six_dof = mechanism.spec.independent_coordinates is None
    system = closure_system(mechanism, () if six_dof else target_coordinate_names(mechanism), platform_fixed=six_dof)
    home = assemble_stack(mechanism, [mechanism.spec.home_pose])
    J = system.evaluate(home.q, home.coordinates).jacobian
    chain = next(c for c in mechanism.chains if c.name == "leg2")
    a, b = (int(np.flatnonzero(system.columns == v)[0]) for v in chain.v_indices[:2])
    singular = J.copy()
    singular[0, :, b] = singular[0, :, a]

    def label(k: int) -> str:
        return f"{name} at home"

    assert _rank_failures(mechanism, system, J, np.array([False]), label) == {}
    failures = _rank_failures(mechanism, system, singular, np.array([False]), label)
    assert list(failures) == [0] and isinstance(failures[0], SingularPoseError)
    assert re.fullmatch(
        rf"{name} at home: singular configuration \(closure equations lose rank, smallest singular value 0 \(round-off\)\); the lost motion is mostly in chain 'leg2'",
        str(failures[0]),
    )
