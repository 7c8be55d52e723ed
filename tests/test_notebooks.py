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
import _perturbed
import ipykernel  # noqa: F401  (the kernel nbclient starts)
import jupytext
import nbclient
import nbformat
import numpy as np
import pytest
import yaml
from _helpers import read_robot
from _statics import static_deflection

import spm_vib
from spm_vib import DIRECTION_NAMES, load_description, load_robot, vibration_model
from spm_vib.description.builder import build_robot

pytestmark = [pytest.mark.slow, pytest.mark.notebook]  # executes the notebooks

NOTEBOOK_DIR = Path(__file__).resolve().parents[1] / "notebooks"
NOTEBOOKS = ("01_four_applications", "02_tricept_experiment", "03_vri_workspace", "04_your_own_robot", "05_tricept_designer")
#: The paper's applications I-IV, the robots of notebook 01.
APPLICATIONS = ("gough_stewart", "rps2_ups2", "a3_head", "tricept")
#: Published RESULTS against the script's RESULTS executed here (outputs differ across machines
#: by round-off; a stale output differs by more).
PUBLISHED_RTOL = 1e-4
#: Published numbers below this (in SI units) are round-off: compared as zero.
ROUND_OFF = 1e-12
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
        # round-off results (a closure residual of 1e-16, a VRI of 1e-28 along a locked direction)
        # change with the order of evaluation: below ROUND_OFF they compare as zero
        np.testing.assert_allclose(a, b, rtol=PUBLISHED_RTOL, atol=max(1e-9 * scale, ROUND_OFF), err_msg=where)


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_notebook_runs_and_is_well_formed(executed, name):
    nb, results = executed(name)
    first = nb.cells[0]
    assert first.cell_type == "markdown" and first.source.startswith("# ") and "**Question.**" in first.source
    assert any(c.cell_type == "markdown" and c.source.startswith("## Answer") for c in nb.cells[-3:])
    for cell in nb.cells:
        if cell.cell_type == "code":
            assert not [o for o in cell.outputs if o.output_type == "error"], f"{name}: a cell raised"
    assert any(o.output_type == "display_data" and "image/png" in o.data for c in nb.cells if c.cell_type == "code" for o in c.outputs), (
        f"{name}: no inline plot"
    )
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
UPU = {
    "base_radius": 0.45,
    "platform_radius": 0.15,
    "height": 0.40,
    "azimuths_deg": (90.0, 210.0, 330.0),
    "lower": (2.0, 0.15, (0.0153, 0.0153, 0.000625)),
    "upper": (1.2, 0.36, (0.0079, 0.0079, 0.00024)),
    "platform": (6.0, 0.02, (0.06, 0.06, 0.11)),
    "actuator": (2.0e7, 1500.0),
    "couple": (1.0e5, 800.0),
}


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
        bodies = [
            _handmade.Body(f"{n}_{part}", after, mass, B + offset * d, R @ np.diag(inertia) @ R.T)
            for part, after, (mass, offset, inertia) in (("lower", f"{n}_u2", UPU["lower"]), ("upper", f"{n}_p", UPU["upper"]))
        ]
        k, c = UPU["actuator"]
        wrenches = [
            _handmade.Wrench({"name": f"{n}_actuation", "kind": "actuation", "stiffness": k, "damping": c, "clearance": 0.0}, "P", d, P, before=f"{n}_p")
        ]
        if with_couples:
            k, c = UPU["couple"]
            wrenches.append(
                _handmade.Wrench(
                    {"name": f"{n}_couple", "kind": "constraint", "stiffness": k, "damping": c, "clearance": 0.0}, "R", np.cross(a1, a2), P, before=None
                )
            )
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
        assert entry == {
            "name": f"leg{n}_constraint_1",
            "chain": f"leg{n}",
            "kind": "constraint",
            "type": "torque",
            "direction": {"normal_to": [f"leg{n}_u1", f"leg{n}_u2"]},
            "link": f"leg{n}_tip",
        }
    # the overall model: six modes, the z translation (actuators only) as in the ideal model
    assert len(frequencies["overall"]) == 6 and min(abs(np.array(frequencies["overall"]) - ideal[-1])) < 1e-9 * ideal[-1]
    assert results["home_closure_residual"] < 1e-10
    assert results["sweep_ok"][0] == results["sweep_ok"][1] > 0


def _tricept_with(factors: dict[str, float]):
    """The bundled Tricept reloaded from its files with the named wrenches' stiffness scaled."""
    urdf, spec = read_robot("tricept")
    for wrench in spec["wrenches"]:
        wrench["stiffness"] = float(wrench["stiffness"]) * factors.get(wrench["name"], 1.0)
    return vibration_model(load_description(urdf, spec, source=f"tricept {factors}"))


def test_tricept_designer(executed):
    """Notebook 05 against independent references: the tool compliance against the central
    difference of the nonlinear static equilibrium of the springs under tool loads
    (tests/_statics.py); energy shares and frequency derivatives against central differences
    of robots reloaded with one stiffness changed (tests/_perturbed.py; in the repeated pair
    the pair's sums, and the one-sided derivatives against forward differences); the combined
    lateral derivative and the mode crossing through reloaded robots; the FRF against the
    direct harmonic solve with the tool map written here."""
    _, results = executed("05_tricept_designer")
    model = vibration_model(load_robot("tricept"))
    f = model.modes().frequencies_hz
    np.testing.assert_allclose(results["frequencies_hz"], f, rtol=1e-9)
    names = list(model.wrench_names)
    stiffness = dict(zip(names, model.stiffness))

    # 1. tool compliance: columns from the static equilibrium under loads of about 1e-6 m or rad
    tool = results["tool"]
    mech = model.mechanism
    point = mech.spec.tool_point
    np.testing.assert_allclose(tool["point"], point)
    length = mech.characteristic_length
    statics_model = vibration_model(mech, gravity=np.zeros(3))
    columns = []
    for j in range(6):
        load = np.zeros(6)
        load[j] = 1.0 if j < 3 else 10.0
        reference = 0.5 * (static_deflection(statics_model, load, point) - static_deflection(statics_model, -load, point))
        columns.append(reference / load[j])
    compliance = np.array(columns).T
    weight = np.array([length] * 3 + [1.0] * 3)
    scale = np.max(np.abs(compliance * weight[:, None] * weight[None, :]))
    error = np.max(np.abs((np.array(tool["compliance"]) - compliance) * weight[:, None] * weight[None, :]))
    assert error < 1e-7 * scale
    np.testing.assert_allclose(
        tool["deflection"], compliance @ np.array(tool["load"]), rtol=0, atol=1e-7 * np.max(np.abs(compliance @ np.array(tool["load"]))) * length
    )
    translational = np.sort(1.0 / np.linalg.eigvalsh(0.5 * (compliance[3:6, 3:6] + compliance[3:6, 3:6].T)))
    rotational = np.sort(1.0 / np.linalg.eigvalsh(0.5 * (compliance[0:3, 0:3] + compliance[0:3, 0:3].T)))
    np.testing.assert_allclose(tool["translational_stiffness"], translational, rtol=1e-6)
    np.testing.assert_allclose(tool["rotational_stiffness"], rotational, rtol=1e-6)
    assert abs(abs(tool["stiffest_translational_direction"][2]) - 1.0) < 1e-9  # along z
    # the static strain shares of the notebook's tool load: k_n (J_n q)^2 / (q^T K q)
    q = np.linalg.solve(model.K, _tool_map(model).T @ np.array(tool["load"]))
    share = model.stiffness * (model.J @ q) ** 2 / (q @ model.K @ q)
    np.testing.assert_allclose(tool["static_strain_share"], share, rtol=0, atol=1e-9)

    # 2. energy shares = log derivatives of w^2 (the pair: of w1^2 + w2^2), reloaded robots
    energy = results["energy"]
    assert energy["wrench_names"] == names
    eps = 1e-6
    for n, name in enumerate(names):
        plus = _perturbed.omega2("tricept", "home", "overall", wrench=name, factor=1 + eps)
        minus = _perturbed.omega2("tricept", "home", "overall", wrench=name, factor=1 - eps)
        log_derivative = (plus - minus) / (2 * eps)  # d w^2 / d ln k
        w2 = (2 * np.pi * f) ** 2
        assert energy["strain_mode_1_2_sum"][n] == pytest.approx((log_derivative[0] + log_derivative[1]) / w2[0], abs=2e-6)
        assert energy["strain_mode_3"][n] == pytest.approx(log_derivative[2] / w2[2], abs=2e-6)
        assert energy["strain_mode_4"][n] == pytest.approx(log_derivative[3] / w2[3], abs=2e-6)
    lateral = [names.index("leg4_force_u1"), names.index("leg4_force_u2")]
    assert energy["lateral_share_modes_1_2"] == pytest.approx(sum(energy["strain_mode_1_2_sum"][i] for i in lateral) / 2, rel=1e-12)
    assert energy["lateral_share_modes_1_2"] > 0.95

    # 3. frequency derivatives (Hz per stiffness unit): central differences of reloaded robots;
    #    in the repeated pair the sum, and each one-sided derivative against a forward difference
    sens = results["sensitivity"]
    assert sens["repeated"] == [[0, 1], [4, 5]]
    for name in names:
        k = stiffness[name]
        plus = _perturbed.perturbed_model("tricept", "home", wrench=name, factor=1 + eps).modes().frequencies_hz
        minus = _perturbed.perturbed_model("tricept", "home", wrench=name, factor=1 - eps).modes().frequencies_hz
        central = (plus - minus) / (2 * eps * k)
        forward = (plus - f) / (eps * k)
        row = np.array(sens["d_frequency_hz_per_stiffness"][name])
        size = max(np.max(np.abs(central)), 1e-12)
        np.testing.assert_allclose(row[2:4], central[2:4], rtol=0, atol=1e-5 * size, err_msg=name)
        for pair in ((0, 1), (4, 5)):
            assert row[list(pair)].sum() == pytest.approx(central[list(pair)].sum(), abs=1e-5 * size)
            np.testing.assert_allclose(row[list(pair)], forward[list(pair)], rtol=0, atol=1e-4 * size, err_msg=name)
    both = {"leg4_force_u1": 1 + 1e-5, "leg4_force_u2": 1 + 1e-5}
    up = _tricept_with(both).modes().frequencies_hz
    down = _tricept_with({n: 2 - s for n, s in both.items()}).modes().frequencies_hz
    k_lat = stiffness["leg4_force_u1"]
    expected = (up[0] - down[0]) / (2e-5 * k_lat)
    assert sens["d_f1_both_lateral"] == pytest.approx(expected, rel=1e-6)
    assert sens["d_f1_both_lateral_central_difference"] == pytest.approx(expected, rel=1e-6)
    np.testing.assert_allclose(
        sens["leg4_force_u2_forward_difference_modes_1_2"],
        ((_perturbed.perturbed_model("tricept", "home", wrench="leg4_force_u2", factor=1 + 1e-5).modes().frequencies_hz - f) / (1e-5 * k_lat))[0:2],
        rtol=0,
        atol=1e-9 * expected,
    )
    # at the crossing the lateral pair meets the z mode (which the lateral springs do not move)
    s = sens["lateral_scale_where_the_z_mode_takes_over"]
    crossed = _tricept_with({"leg4_force_u1": s, "leg4_force_u2": s}).modes().frequencies_hz
    np.testing.assert_allclose(crossed[0:3], f[2], rtol=1e-8)
    assert 1.0 < s < 2.0

    # 4. FRF along x at the tool: the direct harmonic solve with the tool map A written here
    frf = results["frf"]
    A = _tool_map(model)
    force, pick = A.T[:, 3], A[3]

    def direct(hz: float) -> complex:
        w = 2 * np.pi * hz
        return pick @ np.linalg.solve(model.K - w**2 * model.M + 1j * w * model.C, force)

    samples = np.array([direct(hz) for hz in frf["samples_hz"]])
    np.testing.assert_allclose(np.array(frf["samples_real"]) + 1j * np.array(frf["samples_imag"]), samples, rtol=1e-10)
    assert frf["static"] == pytest.approx(compliance[3, 3], rel=1e-7)
    dense = np.linspace(1.0, 2.0 * f[-1], 20001)
    magnitude = np.abs([direct(hz) for hz in dense])
    assert frf["peak_hz"] == pytest.approx(dense[np.argmax(magnitude)], rel=5e-3)


def _tool_map(model) -> np.ndarray:
    """``u = A q`` at the tool point: ``[dtheta; dc + dtheta x r]``, ``r`` from the platform mass
    centre to the tool point (robot axes; the Tricept's platform is level at home)."""
    mech = model.mechanism
    r = np.asarray(mech.spec.tool_point, dtype=float) - mech.model.inertias[mech.platform_joint_id].lever
    skew = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
    return np.block([[np.eye(3), np.zeros((3, 3))], [skew.T, np.eye(3)]])
