"""The tutorial notebooks run end to end, their key numbers are right, and the published ones are in sync.

The notebooks are the percent-format scripts ``notebooks/NN_*.py`` (jupytext). Each script is
executed once here (read with jupytext, run by nbclient on a Python 3 kernel in a temporary
working directory). Its last cell prints a JSON dict ``RESULTS`` on its last line; every number
checked here is recomputed independently in this file (straight ``vibration_model`` calls, the
builder, the paper's experiment input from ``benchmark_parameters.yaml``, robots rebuilt with
one number changed, models built joint by joint in Pinocchio), never copied from a notebook's
output. Paper constants a notebook merely echoes for display are not asserted: such an echo
cannot meaningfully fail.

The published ``notebooks/NN_*.ipynb`` (written by ``notebooks/publish.py``, with outputs) must
hold exactly the script's cells, every code cell executed without error, at least one figure,
and the ``RESULTS`` of the script as executed here (to 1e-4: a republish is needed when a change
to the library moves a notebook's numbers).
"""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path

# nbformat, nbclient, ipykernel and jupytext are in the [test] extra: a missing one fails the run;
# _handmade is tests/_handmade.py (robots built joint by joint in Pinocchio).
import _handmade
import ipykernel  # noqa: F401  (the kernel nbclient starts)
import jupytext
import nbclient
import nbformat
import numpy as np
import pytest
import yaml

import spm_vib
from spm_vib import DIRECTION_NAMES, load_description, load_robot, vibration_model
from spm_vib.description.builder import build_robot

NOTEBOOK_DIR = Path(__file__).resolve().parents[1] / "notebooks"
NOTEBOOKS = ("01_four_applications", "02_tricept_experiment", "03_vri_workspace", "04_your_own_robot")
#: The paper's applications I-IV, the robots of notebook 01.
APPLICATIONS = ("gough_stewart", "rps2_ups2", "a3_head", "tricept")
#: Published RESULTS against the script's RESULTS executed here (outputs differ across machines
#: by round-off; a stale output differs by more).
PUBLISHED_RTOL = 1e-4
#: The VRI is not smooth where natural frequencies repeat (the tricept's home pose, in the
#: workspace grid): the mode shapes there depend on the eigen-solver's basis, so a sweep
#: (warm-started) and a cold per-pose loop agree only to ~1e-7 at that pose.
REPEATED_MODE_RTOL = 1e-6


def _paper() -> dict:
    text = (resources.files("spm_vib.description") / "benchmark_parameters.yaml").read_text(encoding="utf-8")
    return yaml.safe_load(text)["tricept"]["paper_results"]


@pytest.fixture(scope="module")
def executed(tmp_path_factory):
    """Run each notebook at most once per session: name -> (notebook, RESULTS)."""
    cache: dict[str, tuple] = {}

    def run(name: str):
        if name not in cache:
            nb = jupytext.read(NOTEBOOK_DIR / f"{name}.py", fmt="py:percent")
            workdir = tmp_path_factory.mktemp(name)
            nbclient.NotebookClient(nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(workdir)}}).execute()
            cache[name] = (nb, _printed_results(nb))
        return cache[name]

    return run


def _printed_results(nb) -> dict:
    """The JSON dict printed on the last line of the last cell."""
    last = nb.cells[-1]
    assert last.cell_type == "code"
    text = "".join(o.get("text", "") for o in last.outputs if o.output_type == "stream" and o.name == "stdout")
    return json.loads(text.strip().splitlines()[-1])


def _assert_close(published, executed, where: str = "RESULTS") -> None:
    """Same keys and strings; numbers to PUBLISHED_RTOL (a list: relative to its largest entry)."""
    if isinstance(executed, dict):
        assert isinstance(published, dict) and set(published) == set(executed), where
        for key in executed:
            _assert_close(published[key], executed[key], f"{where}[{key!r}]")
    elif isinstance(executed, str) or executed is None or isinstance(executed, bool):
        assert published == executed, where
    elif isinstance(executed, list) and not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in executed):
        assert isinstance(published, list) and len(published) == len(executed), where
        for i, (a, b) in enumerate(zip(published, executed)):
            _assert_close(a, b, f"{where}[{i}]")
    else:
        a, b = np.asarray(published, dtype=float), np.asarray(executed, dtype=float)
        assert a.shape == b.shape, where
        scale = float(np.max(np.abs(b))) if b.size else 0.0
        np.testing.assert_allclose(a, b, rtol=PUBLISHED_RTOL, atol=1e-9 * scale, err_msg=where)


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_notebook_runs_and_is_well_formed(executed, name):
    nb, results = executed(name)
    first = nb.cells[0]
    assert first.cell_type == "markdown" and first.source.startswith("# ") and "**Question.**" in first.source
    assert any(c.cell_type == "markdown" and c.source.startswith("## Answer") for c in nb.cells[-3:])
    for cell in nb.cells:
        if cell.cell_type == "code":
            assert not [o for o in cell.outputs if o.output_type == "error"], f"{name}: a cell raised"
    assert any(o.output_type == "display_data" and "image/png" in o.data for c in nb.cells if c.cell_type == "code" for o in c.outputs), f"{name}: no inline plot"
    assert isinstance(results, dict) and results


def test_every_script_is_tested_and_published():
    scripts = sorted(p.stem for p in NOTEBOOK_DIR.glob("[0-9][0-9]_*.py"))
    assert scripts == sorted(NOTEBOOKS)
    assert sorted(p.stem for p in NOTEBOOK_DIR.glob("*.ipynb")) == scripts


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_published_notebook_holds_the_script_cells_and_their_outputs(executed, name):
    """The committed .ipynb: the script's cells (type and source, in order), all executed
    without error, with figures, and the RESULTS the script gives when run here."""
    script = jupytext.read(NOTEBOOK_DIR / f"{name}.py", fmt="py:percent")
    published = nbformat.read(NOTEBOOK_DIR / f"{name}.ipynb", as_version=4)
    nbformat.validate(published)
    expected = [(c.cell_type, c.source) for c in script.cells]
    assert [(c.cell_type, c.source) for c in published.cells] == expected, f"{name}.ipynb is stale: run python notebooks/publish.py {name}"
    code = [c for c in published.cells if c.cell_type == "code"]
    assert all(c.execution_count is not None for c in code), f"{name}.ipynb: a code cell was not executed"
    assert not [o for c in code for o in c.outputs if o.output_type == "error"], f"{name}.ipynb: a cell raised"
    assert any(o.output_type == "display_data" and "image/png" in o.data for c in code for o in c.outputs), f"{name}.ipynb: no figure"
    _assert_close(_printed_results(published), executed(name)[1])


def test_four_applications(executed):
    _, results = executed("01_four_applications")
    assert set(results) == set(APPLICATIONS) and set(APPLICATIONS) <= set(spm_vib.bundled_robot_names())
    for name, values in results.items():
        model = vibration_model(load_robot(name))
        np.testing.assert_allclose(values["frequencies_hz"], model.modes().frequencies_hz, rtol=1e-9)
        np.testing.assert_allclose(values["ideal_frequencies_hz"], model.ideal().modes().frequencies_hz, rtol=1e-9)
        for key, matrix in (("M_diagonal", model.M), ("K_diagonal", model.K), ("C_diagonal", model.C)):
            np.testing.assert_allclose(values[key], np.diag(matrix), rtol=1e-9)


def test_tricept_experiment(executed):
    _, results = executed("02_tricept_experiment")
    # the paper's initial displacement (the input of the released-at-rest check below)
    displacement = _paper()["experiment_initial_displacement_m"]
    q0 = np.array([0.0, 0.0, 0.0, displacement["x"], displacement["y"], 0.0])

    model = vibration_model(load_robot("tricept"))
    modes, damped = model.modes(), model.damped_modes()
    assert results["first_frequency_hz"] == pytest.approx(modes.frequencies_hz[0], rel=1e-9)
    assert results["first_damped_frequency_hz"] == pytest.approx(damped.damped_frequencies_hz[0], rel=1e-9)
    assert results["first_damping_ratio"] == pytest.approx(damped.damping_ratio[0], rel=1e-9)
    # the acceleration spectrum peaks at the first damped frequency (to its resolution)
    assert abs(results["spectrum_peak_hz"] - damped.damped_frequencies_hz[0]) <= 4 * results["spectrum_resolution_hz"]
    # released at rest: M a(0) = -K q0
    np.testing.assert_allclose(results["initial_acceleration"], -np.linalg.solve(model.M, model.K @ q0), rtol=1e-9, atol=1e-9)
    assert results["modal_vs_exact_acceleration"] < 0.05
    # strain energy of the first (repeated) mode pair in the PU chain's lateral forces k4, k5
    pair = modes.shapes[:, :2]
    energy = (model.stiffness[:, None] * (model.J @ pair) ** 2).sum(axis=1)
    lateral = [model.wrench_names.index(n) for n in ("leg4_force_u1", "leg4_force_u2")]
    assert results["lateral_pu_energy_share_mode_1_2"] == pytest.approx(energy[lateral].sum() / energy.sum(), rel=1e-6)


def test_vri_workspace(executed):
    _, results = executed("03_vri_workspace")
    robot = load_robot("tricept")
    workspace = robot.spec.workspace
    n = results["grid_n"]
    assert n >= 11 and results["n_ok"] == n * n
    tool_z = 0.5 * sum(workspace["tool_z"])
    assert results["tool_z"] == pytest.approx(tool_z)

    # global VRI (Eq. 55): a cold per-pose loop over the same grid
    xs, ys = np.linspace(*workspace["tool_x"], n), np.linspace(*workspace["tool_y"], n)
    vri = [vibration_model(robot, {"tool_x": x, "tool_y": y, "tool_z": tool_z}).vri() for x in xs for y in ys]
    local = np.array([[v[d] for d in DIRECTION_NAMES] for v in vri])
    expected = dict(zip(DIRECTION_NAMES, local.max(axis=0)))
    for name, entry in results["global_vri"].items():
        assert entry["value"] == pytest.approx(expected[name], rel=REPEATED_MODE_RTOL)
        at = vibration_model(robot, {"tool_x": entry["tool_x"], "tool_y": entry["tool_y"], "tool_z": tool_z}).vri()[name]
        assert at == pytest.approx(expected[name], rel=REPEATED_MODE_RTOL)

    # gravity and clearance along the trajectory
    start, end, steps = results["trajectory"]["start"], results["trajectory"]["end"], results["trajectory"]["steps"]
    assert (start["tool_x"], start["tool_y"]) == (workspace["tool_x"][0], workspace["tool_y"][0])
    assert (end["tool_x"], end["tool_y"]) == (workspace["tool_x"][1], workspace["tool_y"][1])
    effect = 0.0
    for s in np.linspace(0.0, 1.0, steps):
        target = {k: start[k] + s * (end[k] - start[k]) for k in start}
        model = vibration_model(robot, target)
        with_both, neither = model.vri(), model.vri(gravity=False, clearance=False)
        effect = max(effect, max(abs(with_both[d] - neither[d]) / neither[d] for d in DIRECTION_NAMES))
    assert results["gravity_clearance_max_relative_effect"] == pytest.approx(effect, rel=1e-3)

    # platform radius sensitivity at step 0, by rebuilding the robot
    sensitivity = results["radius_sensitivity"]
    radii = sensitivity["radii_m"]
    assert radii[0] == 0.125 and radii[-1] == 0.135
    values = {}
    for radius in (radii[0], radii[-1]):
        generated = build_robot("tricept", platform_radius=radius)
        model = vibration_model(load_description(generated.urdf_xml, generated.spec), start)
        values[radius] = (model.modes().frequencies_hz[0], model.vri()["about_x"], model.vri()["along_x"])
    for k, key in enumerate(("first_frequency_change_percent", "vri_about_x_change_percent", "vri_along_x_change_percent")):
        percent = 100.0 * (values[0.135][k] - values[0.125][k]) / values[0.125][k]
        assert sensitivity[key] == pytest.approx(percent, rel=1e-6, abs=1e-9)
    assert sensitivity["first_frequency_hz_step0"][0] == pytest.approx(values[0.125][0], rel=1e-9)


#: Notebook 04's 3-UPU, as its design table states it (this file's own copy of the numbers).
UPU = {"base_radius": 0.45, "platform_radius": 0.15, "height": 0.40, "azimuths_deg": (90.0, 210.0, 330.0),
       "lower": (2.0, 0.15, (0.0153, 0.0153, 0.000625)), "upper": (1.2, 0.36, (0.0079, 0.0079, 0.00024)),
       "platform": (6.0, 0.02, (0.06, 0.06, 0.11)), "actuator": (2.0e7, 1500.0), "couple": (1.0e5, 800.0)}


def _handmade_upu(with_couples: bool = True) -> _handmade.Robot:
    """Notebook 04's robot in world coordinates for tests/_handmade.py, from the design table:
    per leg the rotation ``R = Rz(azimuth) Ry(tilt)`` of its frame, universal-joint axes ``R y``,
    ``R x``, the leg ``R z``; the locked prismatic joint a spring joint, each constraint couple
    a virtual revolute about ``u1 x u2`` at the platform joint before the weld (its ``link`` is
    the leg's last link). ``with_couples=False``: rigid constraints (the ideal model)."""
    rb, rp, h = UPU["base_radius"], UPU["platform_radius"], UPU["height"]
    tilt = np.arctan2(rp - rb, h)
    length = np.hypot(rb - rp, h)
    origin = np.array([0.0, 0.0, h])
    Ry = np.array([[np.cos(tilt), 0.0, np.sin(tilt)], [0.0, 1.0, 0.0], [-np.sin(tilt), 0.0, np.cos(tilt)]])
    legs = []
    for i, degrees in enumerate(UPU["azimuths_deg"]):
        yaw = np.radians(degrees)
        Rz = np.array([[np.cos(yaw), -np.sin(yaw), 0.0], [np.sin(yaw), np.cos(yaw), 0.0], [0.0, 0.0, 1.0]])
        R = Rz @ Ry
        a1, a2, d = R[:, 1], R[:, 0], R[:, 2]
        B = rb * np.array([np.cos(yaw), np.sin(yaw), 0.0])
        P = origin + rp * np.array([np.cos(yaw), np.sin(yaw), 0.0])
        np.testing.assert_allclose(B + length * d, P, atol=1e-15)
        n = f"leg{i + 1}"
        J = _handmade.Joint
        joints = [J(f"{n}_u1", "R", a1, B), J(f"{n}_u2", "R", a2, B), J(f"{n}_p", "P", d, B), J(f"{n}_u3", "R", a2, P), J(f"{n}_u4", "R", a1, P)]
        bodies = [_handmade.Body(f"{n}_{part}", after, mass, B + offset * d, R @ np.diag(inertia) @ R.T)
                  for part, after, (mass, offset, inertia) in (("lower", f"{n}_u2", UPU["lower"]), ("upper", f"{n}_p", UPU["upper"]))]
        k, c = UPU["actuator"]
        wrenches = [_handmade.Wrench({"name": f"{n}_actuation", "kind": "actuation", "stiffness": k, "damping": c, "clearance": 0.0}, "P", d, P, before=f"{n}_p")]
        if with_couples:
            k, c = UPU["couple"]
            wrenches.append(_handmade.Wrench({"name": f"{n}_couple", "kind": "constraint", "stiffness": k, "damping": c, "clearance": 0.0},
                                             "R", np.cross(a1, a2), P, before=None))
        legs.append(_handmade.Leg(n, joints, bodies, "weld", P, f"{n}_p", wrenches))
    mass, lift, inertia = UPU["platform"]
    return _handmade.Robot("upu_notebook", legs, origin, mass, origin + np.array([0.0, 0.0, lift]), np.diag(inertia))


def test_your_own_robot(executed):
    """The hand-written 3-UPU against the same robot built joint by joint in Pinocchio
    (tests/_handmade.py): compliant and ideal frequencies to 1e-9; the derived couples are the
    couples normal to each leg's universal-joint axes; the pasted block is the derived one."""
    _, results = executed("04_your_own_robot")
    frequencies = results["frequencies_hz"]
    compliant = _handmade.reference(_handmade_upu()).frequencies_hz
    ideal = _handmade.reference(_handmade_upu(with_couples=False)).frequencies_hz
    assert compliant.size == 6 and ideal.size == 3
    np.testing.assert_allclose(frequencies["compliant"], compliant, rtol=1e-9, atol=0)
    np.testing.assert_allclose(frequencies["ideal"], ideal, rtol=1e-9, atol=0)
    # the constraint couples span the rotations: rank 5 per leg, one couple about u1 x u2 (either sign)
    assert results["twist_ranks"] == [5, 5, 5]
    for leg in _handmade_upu().legs:
        axis = np.array(results["derived_couple_axes"][f"{leg.name}_constraint_1"])
        expected = np.cross(leg.joints[0].axis, leg.joints[1].axis)
        assert abs(abs(axis @ expected) - 1.0) < 1e-9 and np.linalg.norm(np.cross(axis, expected)) < 1e-9
    for n, entry in enumerate(results["derived_constraint_entries"], start=1):
        assert entry == {"name": f"leg{n}_constraint_1", "chain": f"leg{n}", "kind": "constraint", "type": "torque",
                         "direction": {"normal_to": [f"leg{n}_u1", f"leg{n}_u2"]}, "link": f"leg{n}_tip"}
    # the overall model: six modes, the z translation (actuators only) as in the ideal model
    assert len(frequencies["overall"]) == 6 and min(abs(np.array(frequencies["overall"]) - ideal[-1])) < 1e-9 * ideal[-1]
    assert results["home_closure_residual"] < 1e-10
    assert results["sweep_ok"][0] == results["sweep_ok"][1] > 0
