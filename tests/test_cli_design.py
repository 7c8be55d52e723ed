"""The designer's commands (stiffness, frf, sensitivity, modes --energy, map --quantity) as subprocesses.

Each is run like tests/test_cli.py runs the others (installed package, temporary cwd) and its
numbers are checked against references computed here: the tool compliance against the
nonlinear static equilibrium (tests/_statics.py, 1e-6 of the deflection), the FRF CSV against
the direct harmonic solve written here (1e-9 relative), the energy shares against the strain
energy written here from J, k and the overall model's modes (1e-9), the sensitivity of the
first frequency to a stiffness against a central difference of reloaded robots (1e-5).
"""

from __future__ import annotations

import csv
import json

import numpy as np
import pinocchio as pin
import pytest
from _perturbed import perturbed_model
from _statics import static_deflection
from test_cli import _assert_user_error, run_many

import spm_vib

pytestmark = pytest.mark.slow  # runs spm-vib in subprocesses


def test_design_commands(tmp_path):
    argvs = [
        ["stiffness", "tricept", "--json"],
        ["stiffness", "tricept", "--model", "ideal", "--json"],
        ["frf", "gough_stewart", "--input", "along_z", "--output", "about_x", "--csv", tmp_path / "frf.csv", "--png", tmp_path / "frf.png", "--points", "50"],
        ["modes", "tricept", "--energy", "--json"],
        ["modes", "tricept", "--energy"],
        ["modes", "tricept"],
        ["sensitivity", "a3_head", "--json", "--parameter", "platform_radius"],
        [
            "map",
            "tricept",
            "--grid",
            "2",
            "--quantity",
            "tool_deflection",
            "--load",
            "along_x=50",
            "--out",
            tmp_path / "map.csv",
            "--png",
            tmp_path / "map.png",
        ],
        ["frf", "tricept", "--input", "sideways"],
        ["map", "tricept", "--quantity", "tool_deflection", "--load", "along_q=1"],
    ]
    results = run_many(argvs, tmp_path)
    for result in results[:8]:
        assert result.returncode == 0, (result.args, result.stderr)
    stiffness, ideal, _frf, energy_json, energy_text, plain, sens, _map = results[:8]
    _assert_user_error(results[8], "--input")
    _assert_user_error(results[9], "along_q")

    # stiffness: compliance against the static equilibrium of the springs
    model = spm_vib.vibration_model(spm_vib.load_robot("tricept"), gravity=np.zeros(3))
    report = json.loads(stiffness.stdout)
    load = np.array([0.5, -0.3, 0.2, 8.0, -5.0, 3.0])
    reference = 0.5 * (static_deflection(model, load, model.mechanism.spec.tool_point) - static_deflection(model, -load, model.mechanism.spec.tool_point))
    np.testing.assert_allclose(np.array(report["compliance"]) @ load, reference, rtol=0, atol=1e-6 * np.max(np.abs(reference)))
    assert report["order"] == list(spm_vib.DIRECTION_NAMES) and report["rank"] == 6
    ideal_report = json.loads(ideal.stdout)
    assert ideal_report["rank"] == 3 and ideal_report["rotational_principal"]["stiffness"][-1] is None  # null: rigid

    # frf CSV against the direct solve at the tool point
    gs = spm_vib.vibration_model(spm_vib.load_robot("gough_stewart"))
    data = gs.mechanism.model.createData()
    pin.framesForwardKinematics(gs.mechanism.model, data, gs.configuration.q)
    r = data.oMf[gs.mechanism.tool_frame_id].translation - gs.kinematics.platform.com
    A = np.eye(6)
    A[3:6, 0:3] = -pin.skew(r)
    with (tmp_path / "frf.csv").open() as handle:
        rows = list(csv.reader(handle))[1:]
    for row in rows[::10]:
        w = 2 * np.pi * float(row[0])
        response = A @ np.linalg.solve(gs.K - w * w * gs.M + 1j * w * gs.C, A.T[:, 5])
        # the entry is a cross term, tiny against the direct one: round-off is relative to the largest
        assert abs(complex(float(row[3]), float(row[4])) - response[0]) < 1e-9 * np.max(np.abs(response))
    assert (tmp_path / "frf.png").stat().st_size > 10_000

    # modes --energy: strain shares from J, k and the mode shapes; default output unchanged
    tricept = spm_vib.vibration_model(spm_vib.load_robot("tricept"))
    data = json.loads(energy_json.stdout)
    phi = np.array(data["mode_shapes"])
    expected = tricept.stiffness[:, None] * (tricept.J @ phi) ** 2 / np.einsum("ij,ik,kj->j", phi, tricept.K, phi)
    np.testing.assert_allclose(np.array(data["energy"]["strain_energy_share"]), expected, atol=1e-9)
    assert energy_text.stdout.startswith(plain.stdout)
    assert "modal strain energy share" in energy_text.stdout and "modal strain energy share" not in plain.stdout

    # sensitivity: d f1 / d k against reloaded robots
    sensitivity = json.loads(sens.stdout)
    names = [p["name"] for p in sensitivity["parameters"]]
    row = names.index("stiffness:leg1_actuation")
    k = sensitivity["parameters"][row]["value"]
    f = [perturbed_model("a3_head", "home", wrench="leg1_actuation", factor=s).modes().frequencies_hz for s in (1 + 1e-6, 1 - 1e-6)]
    central = (f[0] - f[1]) / (2e-6 * k)
    distinct = [i for i in range(central.size) if not any(i in c for c in sensitivity["repeated_modes"])]
    assert distinct  # a3_head at home: modes 2-3 and 4-5 repeat (central differences give their mean)
    np.testing.assert_allclose(np.array(sensitivity["d_frequency_hz_per_unit"][row])[distinct], central[distinct], atol=1e-5 * np.max(np.abs(central)))
    assert "builder:platform_radius" in names

    # map --quantity tool_deflection: |dp| under 50 N along x at each pose
    with (tmp_path / "map.csv").open() as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 4 and all(r["ok"] == "1" for r in rows)
    first = rows[0]
    target = {k: float(first[k]) for k in ("tool_x", "tool_y", "tool_z")}
    at = spm_vib.vibration_model(spm_vib.load_robot("tricept"), target, gravity=np.zeros(3))
    u = 0.5 * (
        static_deflection(at, np.array([0, 0, 0, 50.0, 0, 0]), at.mechanism.spec.tool_point)
        - static_deflection(at, np.array([0, 0, 0, -50.0, 0, 0]), at.mechanism.spec.tool_point)
    )
    assert float(first["tool_deflection_m"]) == np.float64(np.linalg.norm(u[3:6])) or abs(
        float(first["tool_deflection_m"]) - np.linalg.norm(u[3:6])
    ) < 1e-6 * np.linalg.norm(u[3:6])
    assert (tmp_path / "map.png").stat().st_size > 10_000
