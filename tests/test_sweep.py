"""The sweep API (spm_vib.sweeps.sweep): grids, per-pose equality, failures kept, files, global VRI.

References are per-pose calls of ``vibration_model`` (the function the sweep loops over), so
these tests check the sweep's bookkeeping: warm starts, ordering, NaN rows, reasons, files.
"""

from __future__ import annotations

import copy
import csv
import json
import math

import numpy as np
import pytest
from _helpers import robot

from spm_vib import (
    DIRECTION_NAMES,
    Pose,
    PoseOutsideWorkspaceError,
    UnreachablePoseError,
    UnstableModelError,
    load_description,
    vibration_model,
)
from spm_vib.base.errors import InvalidArgumentError, SpmVibError
from spm_vib.base.pose import COORDINATE_NAMES
from spm_vib.description.builder import build_robot
from spm_vib.sweeps.sweep import DesignSweep, SweepResult, sweep_design, sweep_poses, workspace_grid

TIGHT = 1e-12


def _per_pose(mech, targets, warm=True, model="overall", **vri_options):
    """Frequencies and VRI by calling vibration_model pose by pose (warm-started as the sweep
    says it is: from the nearest pose already solved; or cold from home)."""
    frequencies, vri, solved = [], [], []
    for target in targets:
        key = np.array(list(target.values())) if isinstance(target, dict) else target.vector()
        q = solved[int(np.argmin([np.sum((k - key) ** 2) for k, _ in solved]))][1] if solved else None
        m = vibration_model(mech, target, initial_q=q if warm else None)
        solved.append((key, m.configuration.q))
        structural = m if model == "overall" else m.ideal()
        frequencies.append(structural.modes().frequencies_hz)
        values = structural.vri(**vri_options)
        vri.append([values[d] for d in DIRECTION_NAMES])
    return np.array(frequencies), np.array(vri)


@pytest.fixture(scope="module")
def tricept():
    return robot("tricept")


@pytest.fixture(scope="module")
def gough():
    return robot("gough_stewart")


@pytest.fixture(scope="module")
def tricept_grid(tricept):
    targets, axes = workspace_grid(tricept, 4)
    return targets, axes, sweep_poses(tricept, targets, progress=False)


# --- grids -------------------------------------------------------------------------------


def test_tricept_grid_covers_the_square_at_mid_height(tricept):
    targets, axes = workspace_grid(tricept, 3)
    assert list(axes) == ["tool_x", "tool_y"]
    lower, upper = tricept.spec.workspace["tool_x"]
    np.testing.assert_allclose(axes["tool_x"], [lower, 0.5 * (lower + upper), upper], atol=1e-15)
    assert upper - lower == pytest.approx(0.05)
    assert len(targets) == 9
    # row-major: first axis slowest
    assert [(t["tool_x"], t["tool_y"]) for t in targets[:3]] == [(axes["tool_x"][0], y) for y in axes["tool_y"]]
    z_lower, z_upper = tricept.spec.workspace["tool_z"]
    assert all(t["tool_z"] == pytest.approx(0.5 * (z_lower + z_upper)) == pytest.approx(1.2) for t in targets)
    assert all(set(t) == set(tricept.spec.independent_coordinates) for t in targets)


def test_grid_fixed_values_and_errors(tricept, gough):
    targets, axes = workspace_grid(tricept, 2, fixed={"tool_z": 1.17})
    assert list(axes) == ["tool_x", "tool_y"] and all(t["tool_z"] == 1.17 for t in targets)
    targets, axes = workspace_grid(tricept, 2, fixed={"tool_x": 0.01})
    assert list(axes) == ["tool_y", "tool_z"] and all(t["tool_x"] == 0.01 for t in targets)
    targets, axes = workspace_grid(gough, 3)
    assert list(axes) == ["x", "y"] and all(isinstance(t, Pose) for t in targets)
    for t in targets:
        assert t.position[2] == pytest.approx(0.8) and np.all(t.rpy == 0.0)
    assert len(workspace_grid(tricept, 1)[0]) == 1
    with pytest.raises(InvalidArgumentError):
        workspace_grid(tricept, 0)
    with pytest.raises(InvalidArgumentError, match="tool_x, tool_y, tool_z"):
        workspace_grid(tricept, 3, fixed={"yaw": 0.0})
    with pytest.raises(PoseOutsideWorkspaceError):
        workspace_grid(tricept, 3, fixed={"tool_z": 2.0})


# --- results equal per-pose models ---------------------------------------------------------


def test_sweep_equals_per_pose_models(tricept_grid, tricept):
    targets, _, result = tricept_grid
    assert result.ok.all() and result.n_poses == len(targets) == 16
    frequencies, vri = _per_pose(tricept, targets)
    np.testing.assert_allclose(result.frequencies_hz, frequencies, rtol=TIGHT, atol=0)
    np.testing.assert_allclose(result.vri, vri, rtol=TIGHT, atol=0)
    np.testing.assert_array_equal(result.first_frequency_hz, result.frequencies_hz[:, 0])
    # Cold starts converge to the same configurations to the Newton tolerance (1e-13).
    cold_frequencies, cold_vri = _per_pose(tricept, targets, warm=False)
    np.testing.assert_allclose(result.frequencies_hz, cold_frequencies, rtol=1e-10)
    np.testing.assert_allclose(result.vri, cold_vri, rtol=1e-10)
    for i, target in enumerate(targets):
        for name, value in target.items():
            assert result.coordinates[name][i] == pytest.approx(value, abs=1e-10)
    assert set(result.coordinates) == set(COORDINATE_NAMES)
    assert result.reasons == [""] * 16 and result.mode_shape_normalisation == "unit"


def test_sweep_options_are_passed_through(gough):
    targets = workspace_grid(gough, 2)[0]
    options = dict(rows="reciprocal", normalisation="mass", gravity=False, clearance=True, offset="add")
    result = sweep_poses(gough, targets, progress=False, **options)
    q, expected = None, []
    for target in targets:
        m = vibration_model(gough, target, rows="reciprocal", initial_q=q)
        q = m.configuration.q
        values = m.vri(gravity=False, clearance=True, offset="add", normalisation="mass")
        expected.append([values[d] for d in DIRECTION_NAMES])
    np.testing.assert_allclose(result.vri, expected, rtol=TIGHT)
    assert result.mode_shape_normalisation == "mass" and result.rows == "reciprocal"


def test_ideal_model_sweep(tricept):
    targets = workspace_grid(tricept, 2)[0]
    result = sweep_poses(tricept, targets, model="ideal", progress=False)
    frequencies, vri = _per_pose(tricept, targets, model="ideal")
    assert result.frequencies_hz.shape == (4, 3)
    np.testing.assert_allclose(result.frequencies_hz, frequencies, rtol=TIGHT)
    np.testing.assert_allclose(result.vri, vri, rtol=TIGHT, atol=TIGHT * np.max(vri))  # unmoved directions: round-off


def test_invalid_options(tricept):
    for options in ({"model": "rigid"}, {"rows": "other"}, {"normalisation": "max"}, {"offset": "none"}):
        with pytest.raises(InvalidArgumentError):
            sweep_poses(tricept, [], **options)


# --- failures are kept ---------------------------------------------------------------------


def test_failed_poses_are_kept_with_their_reasons(gough):
    home = gough.spec.home_pose
    near = Pose([0.01, -0.02, 0.8], [0.02, 0.0, -0.03])
    outside = Pose([0.0, 0.0, 1.3])
    result = sweep_poses(gough, [home, outside, near], progress=False)
    assert result.ok.tolist() == [True, False, True]
    assert result.error_types[1] == PoseOutsideWorkspaceError.__name__
    assert "outside the workspace" in result.reasons[1] and "z=1.3" in result.reasons[1]
    assert result.reasons[0] == result.reasons[2] == ""
    assert np.all(np.isnan(result.frequencies_hz[1])) and np.all(np.isnan(result.vri[1]))
    assert result.coordinates["z"][1] == 1.3  # a failed pose keeps its requested coordinates
    frequencies, vri = _per_pose(gough, [home, near])
    np.testing.assert_allclose(result.frequencies_hz[[0, 2]], frequencies, rtol=TIGHT)
    np.testing.assert_allclose(result.vri[[0, 2]], vri, rtol=TIGHT)
    assert result.failures() == [(1, result.reasons[1])]

    # Without a workspace, z = 1.3 is tried and found unreachable (a leg beyond its stroke).
    generated = build_robot("gough_stewart")
    spec = copy.deepcopy(generated.spec)
    del spec["workspace"]
    unbounded = load_description(generated.urdf_xml, spec, source="gough_stewart without workspace")
    result = sweep_poses(unbounded, [home, outside, near], progress=False)
    assert result.ok.tolist() == [True, False, True]
    assert result.error_types[1] == UnreachablePoseError.__name__
    assert "leg1_p" in result.reasons[1] and "outside its range" in result.reasons[1]
    np.testing.assert_allclose(result.vri[[0, 2]], vri, rtol=TIGHT)


def test_singular_robot_fails_every_pose_and_keeps_going():
    generated = build_robot("rps2_ups2", platform_angles=[0, 90, 180, 270])
    singular = load_description(generated.urdf_xml, generated.spec, source="symmetric rps2_ups2")
    targets = [{"x": 0.0, "z": z, "roll": 0.0, "pitch": 0.0} for z in (0.68, 0.7, 0.72)]
    targets.insert(1, {"x": 0.5, "z": 0.7, "roll": 0.0, "pitch": 0.0})  # outside the workspace
    result = sweep_poses(singular, targets, progress=False)
    assert result.n_poses == 4 and not result.ok.any()
    assert result.error_types == ["UnstableModelError", "PoseOutsideWorkspaceError", "UnstableModelError", "UnstableModelError"]
    assert all("without stiffness" in result.reasons[i] and "rank 5 < 6 at the home pose too" in result.reasons[i] for i in (0, 2, 3))
    assert np.all(np.isnan(result.vri)) and np.all(np.isnan(result.frequencies_hz))
    assert all(math.isnan(value) and index == -1 for value, index in result.global_vri().values())
    with pytest.raises(UnstableModelError):
        vibration_model(singular, targets[0])


# --- global VRI and files ------------------------------------------------------------------


def test_global_vri_is_the_max_over_ok_poses(tricept_grid, tricept):
    targets, _, result = tricept_grid
    _, vri = _per_pose(tricept, targets)
    for column, (name, (value, index)) in enumerate(result.global_vri().items()):
        assert name == DIRECTION_NAMES[column]
        assert value == pytest.approx(vri[:, column].max(), rel=TIGHT)
        assert result.vri[index, column] == value
    # failed poses are ignored even if their (NaN) row would win
    mixed = sweep_poses(tricept, [targets[0], {"tool_x": 1.0, "tool_y": 0.0, "tool_z": 1.2}, targets[5]], progress=False)
    expected = np.nanmax(mixed.vri, axis=0)
    assert [v for v, _ in mixed.global_vri().values()] == pytest.approx(expected.tolist(), rel=TIGHT)
    assert all(i in (0, 2) for _, i in mixed.global_vri().values())


def test_save_and_load_round_trip(tmp_path, gough):
    targets = [gough.spec.home_pose, Pose([0.0, 0.0, 1.3]), Pose([0.02, 0.01, 0.79], [0.0, 0.05, 0.0])]
    result = sweep_poses(gough, targets, progress=False)
    loaded = SweepResult.load_npz(result.save(tmp_path / "gough.npz"))
    assert [t.vector().tolist() for t in loaded.targets] == [t.vector().tolist() for t in targets]
    np.testing.assert_array_equal(loaded.ok, result.ok)
    np.testing.assert_array_equal(loaded.frequencies_hz, result.frequencies_hz)
    np.testing.assert_array_equal(loaded.vri, result.vri)
    assert loaded.reasons == result.reasons and loaded.error_types == result.error_types
    assert list(loaded.coordinates) == list(result.coordinates)
    for name in result.coordinates:
        np.testing.assert_array_equal(loaded.coordinates[name], result.coordinates[name])
    assert (loaded.robot, loaded.model, loaded.mode_shape_normalisation) == ("gough_stewart", "overall", "unit")
    assert loaded.global_vri() == result.global_vri()

    tricept = robot("tricept")
    coordinate_targets = [{"tool_x": 0.01, "tool_y": -0.02, "tool_z": 1.2}]
    loaded = SweepResult.load_npz(sweep_poses(tricept, coordinate_targets, progress=False).save(tmp_path / "t.npz"))
    assert loaded.targets == coordinate_targets
    beyond = [{"tool_x": 10**400, "tool_y": 0.0, "tool_z": 1.2}]  # an int no float holds: a failed pose, saved as its repr
    failed = sweep_poses(tricept, beyond, progress=False)
    loaded = SweepResult.load_npz(failed.save(tmp_path / "beyond.npz"))
    assert not loaded.ok[0] and loaded.reasons == failed.reasons and "is not a finite number" in loaded.reasons[0]
    assert loaded.targets == [{"tool_x": repr(10**400), "tool_y": 0.0, "tool_z": 1.2}]

    with open(result.save(tmp_path / "gough.csv"), newline="", encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 3
    for i, row in enumerate(rows):
        assert row["ok"] == str(int(result.ok[i])) and row["reason"] == result.reasons[i]
        for name in COORDINATE_NAMES:
            assert float(row[name]) == result.coordinates[name][i]
        for k in range(6):
            np.testing.assert_array_equal(float(row[f"f{k + 1}_hz"]), result.frequencies_hz[i, k])
            np.testing.assert_array_equal(float(row[f"vri_{DIRECTION_NAMES[k]}"]), result.vri[i, k])
    with pytest.raises(InvalidArgumentError):
        result.save(tmp_path / "gough.txt")


def test_progress_output(capsys, tricept):
    target = [{"tool_x": 0.0, "tool_y": 0.0, "tool_z": 1.2}]
    sweep_poses(tricept, target, progress=False)
    assert capsys.readouterr().err == ""
    sweep_poses(tricept, target, progress=True)
    assert "1/1" in capsys.readouterr().err


# --- design sweeps -------------------------------------------------------------------------


def test_design_sweep_rebuilds_the_robot():
    home = {"tool_x": 0.0, "tool_y": 0.01, "tool_z": 1.2}
    design = sweep_design("tricept", "platform_radius", [0.125, 0.135], targets_fn=lambda m: [home], progress=False)
    assert isinstance(design, DesignSweep) and len(design) == 2 and design.values == [0.125, 0.135]
    for value, result in zip(design.values, design):
        generated = build_robot("tricept", platform_radius=value)
        mech = load_description(generated.urdf_xml, generated.spec)
        m = vibration_model(mech, home)
        np.testing.assert_allclose(result.frequencies_hz[0], m.modes().frequencies_hz, rtol=TIGHT)
        np.testing.assert_allclose(result.vri[0], list(m.vri().values()), rtol=TIGHT)
        # the rebuilt platform's joint centres are at the new radius
        s1 = mech.model.frames[mech.model.getFrameId("platform_s1")].placement.translation
        assert np.linalg.norm(s1[:2]) == pytest.approx(value)
    assert design[0].first_frequency_hz[0] != design[1].first_frequency_hz[0]
    with pytest.raises(InvalidArgumentError, match="platform_radius"):
        sweep_design("tricept", "platform_radiu", [0.1])


def test_design_sweep_goes_past_a_value_that_gives_no_robot():
    """A platform radius of 2 m cannot assemble at home (its legs would need 1.86 m of stroke,
    0.61-0.9 m in the URDF): that value is recorded with its reason naming it, the others are
    swept as they are alone."""
    home = {"tool_x": 0.0, "tool_y": 0.01, "tool_z": 1.2}
    design = sweep_design("tricept", "platform_radius", [0.125, 2.0, 0.135], targets_fn=lambda m: [home], progress=False)
    assert design.results[1] is None and design.mechanisms[1] is None and design.global_vri()[1] is None
    assert isinstance(design.failures[1], UnreachablePoseError)
    assert str(design.failures[1]).startswith("tricept (platform_radius=2.0): ") and "outside its range" in str(design.failures[1])
    assert design.failures[0] is None and design.failures[2] is None
    alone = sweep_design("tricept", "platform_radius", [0.135], targets_fn=lambda m: [home], progress=False)
    np.testing.assert_array_equal(design[2].frequencies_hz, alone[0].frequencies_hz)


def test_design_sweep_options_are_checked_before_any_robot_is_built(monkeypatch):
    import spm_vib.sweeps.sweep as sweep_module

    def never(*args):
        raise AssertionError("a robot was built before the options were checked")

    monkeypatch.setattr(sweep_module, "_design_robot", never)
    for kwargs, fragment in (
        ({"model": "bogus"}, "model.*overall"),
        ({"workers": 0}, "workers must be a positive integer"),
        ({"normalisation": "max"}, "normalisation"),
        ({"modle": "ideal"}, "unknown option modle of sweep_design; valid: model, rows, metric"),
        ({"targets": [{}]}, "give targets_fn="),
        ({"progress": "no"}, "^progress must be True, False or None .*, got 'no'$"),
        ({"targets_fn": 3}, "^targets_fn must be a function of the rebuilt robot returning its targets, got int$"),
        ({"targets_fn": []}, "^targets_fn must be a function .*, got list$"),
        ({"targets_fn": np.zeros(2)}, "^targets_fn must be a function .*, got ndarray$"),
    ):
        with pytest.raises(InvalidArgumentError, match=fragment):
            sweep_design("tricept", "platform_radius", [-1.0], **kwargs)
    for values in (0.13, "0.13", None):
        with pytest.raises(InvalidArgumentError, match="values must be a sequence of platform_radius values"):
            sweep_design("tricept", "platform_radius", values)


def test_numpy_numbers_are_design_values():
    """np.linspace's floats, numpy ints and float32 build the robot their value builds."""
    home = [{"tool_x": 0.0, "tool_y": 0.0, "tool_z": 1.2}]
    numpy_values = sweep_design("tricept", "platform_radius", [np.float32(0.125), np.int64(1), np.float64(0.135)], targets_fn=lambda m: home, progress=False)
    plain = sweep_design("tricept", "platform_radius", [float(np.float32(0.125)), 1, 0.135], targets_fn=lambda m: home, progress=False)
    for a, b in zip(numpy_values.results, plain.results):
        assert (a is None) == (b is None)
        if a is not None:
            np.testing.assert_array_equal(a.frequencies_hz, b.frequencies_hz)
    assert numpy_values.results[0] is not None and numpy_values.results[1] is None and "outside its range" in str(numpy_values.failures[1])
    with pytest.raises(InvalidArgumentError, match=r"^parameter 'platform_radius' must be a finite number, got 1000000000000"):
        sweep_design("tricept", "platform_radius", [10**400])  # an int no float holds


def test_bad_grid_design_and_robot_arguments_are_invalid_argument_errors(tricept):
    import spm_vib

    for fixed, message in (
        ({"tool_z": "a"}, r"^fixed tool_z must be a finite number \(m, rad\), got 'a'$"),
        ({"tool_z": 10**400}, r"^fixed tool_z must be a finite number \(m, rad\), got 1000+\.\.\.$"),
        ({"tool_z": float("nan")}, r"^fixed tool_z must be a finite number \(m, rad\), got nan$"),
        ([1], r"^fixed must be a mapping of coordinate names to values \(m, rad\), got list$"),
    ):
        with pytest.raises(InvalidArgumentError, match=message):
            workspace_grid(tricept, 3, fixed=fixed)
    assert len(workspace_grid(tricept, 3, fixed={"tool_z": np.float32(1.2)})[0]) == 9
    with pytest.raises(InvalidArgumentError, match=r"^n=10000: a grid over tool_x, tool_y would have 1e\+08 poses, more than 10,000,000"):
        workspace_grid(tricept, 10**4)
    with pytest.raises(InvalidArgumentError, match=r"^parameter must be the name of a robot parameter \(a str\), got NoneType$"):
        sweep_design("gough_stewart", None, [0.3])
    for given in (None, 3):
        with pytest.raises(InvalidArgumentError, match=r"^a robot is a bundled name \(.*tricept.*\) or a spec path, got "):
            spm_vib.load_robot(given)


def test_api_calls_given_no_mechanism_say_how_to_load_one():
    import spm_vib
    from spm_vib.sweeps.sweep import grid_coordinates
    from spm_vib.sweeps.workload import plan_grid_sweep

    message = r"^mechanism must be a Mechanism \(spm_vib.load_robot\(name or spec path\) loads one\), got "
    for call in (
        lambda: spm_vib.sweep_poses("tricept", []),
        lambda: spm_vib.vibration_model("tricept"),
        lambda: spm_vib.assemble("tricept"),
        lambda: spm_vib.workspace_grid("tricept", 3),
        lambda: spm_vib.derived_wrench_system("tricept"),
        lambda: grid_coordinates("tricept"),
        lambda: plan_grid_sweep("tricept", 3),
    ):
        with pytest.raises(InvalidArgumentError, match=message + "str 'tricept'$"):
            call()
    with pytest.raises(InvalidArgumentError, match=message + "NoneType$"):
        spm_vib.mechanism_kinematics(None, None)


@pytest.mark.slow  # starts two worker processes
def test_a_sweep_keeps_each_failures_type_and_fields_on_any_number_of_workers(tmp_path):
    """Each failed pose's error, rebuilt by SweepResult.error, is the one-pose API's: same type,
    message and fields, from this process, from two workers and from a saved file."""
    from spm_vib.mechanism.assembly import assemble

    mechanism = robot("tricept")
    targets = [{"tool_z": 9.0}, {"tool_x": 0.0, "tool_y": 0.0, "tool_z": 1.2}, {"bogus": 1.0}, {"tool_x": float("nan")}]
    expected = {}
    for i, target in enumerate(targets):
        try:
            assemble(mechanism, target)
        except SpmVibError as error:
            expected[i] = error
    assert sorted(expected) == [0, 2, 3]
    here = sweep_poses(mechanism, targets, progress=False)
    for result in (here, sweep_poses(mechanism, targets, progress=False, workers=2), SweepResult.load_npz(here.save(tmp_path / "sweep.npz"))):
        for i, error in expected.items():
            got = result.error(i)
            assert type(got) is type(error) and str(got) == str(error), (i, got, error)
            # as JSON, where a NaN value equals itself
            assert got.fields and json.dumps(got.fields, sort_keys=True) == json.dumps(error.fields, sort_keys=True), (i, got.fields, error.fields)
        assert result.error(1) is None


def test_sweep_quantities_equal_the_statics_of_pinocchio_s_compliant_tree():
    """A sweep's tool_deflection and min_translational_stiffness at a pose equal the static
    deflections of the independent compliant Pinocchio tree (tests/_statics.py) under forces at
    the tool: central differences of +-50 N along x, y and z (the Tricept, whose overall model
    is its compliant one here, as the CLI's map test states). Relative 1e-6."""
    from _statics import static_deflection

    mechanism = robot("tricept")
    targets, _ = workspace_grid(mechanism, 2)
    load = np.array([0.0, 0.0, 0.0, 50.0, 0.0, 0.0])
    result = sweep_poses(mechanism, targets[:2], quantities=("min_translational_stiffness", "tool_deflection"), load=load, progress=False)
    assert result.ok.all() and set(result.quantities) == {"min_translational_stiffness", "tool_deflection"}
    for i in range(2):
        model = vibration_model(mechanism, targets[i], gravity=False)
        tool = mechanism.spec.tool_point
        compliance = np.empty((3, 3))
        for k in range(3):
            force = np.zeros(6)
            force[3 + k] = 50.0
            compliance[:, k] = 0.5 * (static_deflection(model, force, tool) - static_deflection(model, -force, tool))[3:6] / 50.0
        compliance = 0.5 * (compliance + compliance.T)
        assert result.quantities["tool_deflection"][i] == pytest.approx(np.linalg.norm(compliance @ load[3:6]), rel=1e-6)
        assert result.quantities["min_translational_stiffness"][i] == pytest.approx(1.0 / np.linalg.eigvalsh(compliance).max(), rel=1e-6)


def test_sweep_quantities_are_checked_and_travel_with_the_result(tmp_path):
    mechanism = robot("tricept")
    targets, _ = workspace_grid(mechanism, 2)
    with pytest.raises(InvalidArgumentError, match="tool_deflection quantity needs load="):
        sweep_poses(mechanism, targets, quantities=("tool_deflection",), progress=False)
    with pytest.raises(InvalidArgumentError, match="quantity must be one of min_translational_stiffness, tool_deflection, got 'stiffness'"):
        sweep_poses(mechanism, targets, quantities=("stiffness",), progress=False)
    with pytest.raises(InvalidArgumentError, match="quantities must be a sequence of names"):
        sweep_poses(mechanism, targets, quantities="tool_deflection", load=[0, 0, 0, 1, 0, 0], progress=False)
    result = sweep_poses(mechanism, [*targets, {"tool_z": 9.0}], quantities=("tool_deflection",), load=[0, 0, 0, 0, 0, -100.0], progress=False)
    assert np.isnan(result.quantities["tool_deflection"][-1]) and not result.ok[-1]
    back = SweepResult.load_npz(result.save(tmp_path / "sweep.npz"))
    np.testing.assert_array_equal(back.quantities["tool_deflection"], result.quantities["tool_deflection"])


@pytest.mark.slow  # starts two worker processes
def test_sweep_quantities_are_the_same_on_two_workers():
    mechanism = robot("gough_stewart")
    targets, _ = workspace_grid(mechanism, 3)
    options = dict(quantities=("min_translational_stiffness", "tool_deflection"), load=[1.0, 0.0, 0.0, 0.0, 20.0, -100.0], progress=False)
    one, two = sweep_poses(mechanism, targets, **options), sweep_poses(mechanism, targets, workers=2, **options)
    for name in options["quantities"]:
        np.testing.assert_array_equal(two.quantities[name], one.quantities[name])
    assert one.ok.all()
