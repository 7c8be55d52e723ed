"""The ``spm-vib`` command line, run as a real subprocess (``python -m spm_vib.cli``).

Every command and every user-error case is a separate process. Independent processes are
started together (:func:`run_many`) to keep the suite's wall time down. Every process runs in a
temporary directory (``cwd`` is required), never the repository root, so that it imports the
installed package rather than the source tree; paths passed to it are absolute.
"""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import numpy as np
import pytest
import yaml

import spm_vib
from spm_vib.base.conventions import DIRECTION_NAMES
from spm_vib.base.pose import pose_coordinates
from spm_vib.description.catalog import robot_spec_path

pytestmark = pytest.mark.slow  # every test runs spm-vib in a subprocess

COMMANDS = ("modes", "response", "map", "show", "check")
_PARALLEL = 4
_TIMEOUT = 240


def _command(args) -> list[str]:
    return [sys.executable, "-m", "spm_vib.cli", *map(str, args)]


def _env() -> dict[str, str]:
    env = dict(os.environ)
    for name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        env[name] = "1"  # many small processes at once: no thread oversubscription
    return env


def run(*args, cwd: Path, timeout: float = _TIMEOUT) -> subprocess.CompletedProcess:
    """Run ``spm-vib ARGS`` in the directory ``cwd`` and return the completed process (text output)."""
    return subprocess.run(_command(args), check=False, capture_output=True, text=True, cwd=cwd, timeout=timeout, env=_env())


def run_many(argvs: list[list], cwd: Path) -> list[subprocess.CompletedProcess]:
    """Run several ``spm-vib`` command lines in the directory ``cwd``, at most :data:`_PARALLEL` at a time."""
    results: list[subprocess.CompletedProcess | None] = [None] * len(argvs)
    pending = list(enumerate(argvs))
    running: list[tuple[int, list, subprocess.Popen]] = []
    while pending or running:
        while pending and len(running) < _PARALLEL:
            i, argv = pending.pop(0)
            proc = subprocess.Popen(_command(argv), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=cwd, env=_env())
            running.append((i, argv, proc))
        i, argv, proc = running.pop(0)
        out, err = proc.communicate(timeout=_TIMEOUT)
        results[i] = subprocess.CompletedProcess(_command(argv), proc.returncode, out, err)
    return results  # type: ignore[return-value]


def _assert_user_error(result: subprocess.CompletedProcess, *fragments: str) -> None:
    """Exit status 2, nothing on stdout, exactly one line ``spm-vib: error: ...`` on stderr."""
    assert result.returncode == 2, (result.args, result.returncode, result.stdout, result.stderr)
    lines = result.stderr.splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("spm-vib: error: "), result.stderr
    assert "Traceback" not in result.stderr
    for fragment in fragments:
        assert fragment in lines[0], f"{fragment!r} not in {lines[0]!r}"


# --- help --------------------------------------------------------------------------------


def test_help_everywhere(tmp_path):
    results = run_many([["--help"], *([c, "--help"] for c in COMMANDS)], cwd=tmp_path)
    top = results[0]
    assert top.returncode == 0 and top.stderr == ""
    for command in COMMANDS:
        assert command in top.stdout
    for command, result in zip(COMMANDS, results[1:]):
        assert result.returncode == 0, result.stderr
        assert result.stdout.startswith(f"usage: spm-vib {command}"), result.stdout[:200]
        assert "ROBOT" in result.stdout
    assert "--pose" in results[1].stdout and "--json" in results[1].stdout and "--normalisation" in results[1].stdout


# --- modes -------------------------------------------------------------------------------


def test_modes_json_matches_python_api(tmp_path):
    result = run("modes", "gough_stewart", "--json", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)
    robot = spm_vib.load_robot("gough_stewart")
    model = spm_vib.vibration_model(robot)
    modes = model.modes()
    for key in (
        "robot",
        "model",
        "pose",
        "frequencies_hz",
        "damping_ratios",
        "mode_shapes",
        "mode_shape_normalisation",
        "vri",
        "mass_matrix",
        "stiffness_matrix",
        "damping_matrix",
    ):
        assert key in data, key
    assert data["robot"] == "gough_stewart" and data["model"] == "overall" and data["mode_shape_normalisation"] == "unit"
    frequencies = np.array(data["frequencies_hz"])
    assert np.all(np.diff(frequencies) >= 0)
    np.testing.assert_allclose(frequencies, modes.frequencies_hz, rtol=1e-9, atol=0)
    np.testing.assert_allclose(np.array(data["mode_shapes"]), modes.shapes, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(np.array(data["damping_ratios"]), model.damped_modes().damping_ratio, rtol=1e-9)
    np.testing.assert_allclose(np.array(data["mass_matrix"]), model.M, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(np.array(data["stiffness_matrix"]), model.K, rtol=1e-12, atol=1e-6)
    np.testing.assert_allclose(np.array(data["damping_matrix"]), model.C, rtol=1e-12, atol=1e-12)
    assert set(data["vri"]) == set(DIRECTION_NAMES)
    for name, value in model.vri().items():
        assert data["vri"][name] == pytest.approx(value, rel=1e-9)
    home = pose_coordinates(robot.spec.home_pose, robot.spec.tool_point)
    for name in ("x", "y", "z", "roll", "pitch", "yaw"):
        assert data["pose"][name] == pytest.approx(home[name], abs=1e-12)


def test_modes_variants_against_python_api(tmp_path):
    results = run_many(
        [
            ["modes", "tricept"],
            ["modes", "tricept", "--pose", "tool_x=0.01,tool_z=1.21", "--model", "ideal", "--normalisation", "mass", "--json"],
            ["modes", "gough_stewart", "--pose", "x=0.01,yaw=0.05", "--rows", "reciprocal", "--json"],
        ],
        cwd=tmp_path,
    )
    human, ideal, reciprocal = results
    # Human table: every frequency, the VRI and the pose are printed.
    assert human.returncode == 0, human.stderr
    robot = spm_vib.load_robot("tricept")
    model = spm_vib.vibration_model(robot)
    for f in model.modes().frequencies_hz:
        assert f"{f:.4f}" in human.stdout
    for name in DIRECTION_NAMES:
        assert name in human.stdout
    assert "tool_z=1.2" in human.stdout and "unit 2-norm" in human.stdout
    rows = [line.split() for line in human.stdout.splitlines() if line.strip()[:1].isdigit() and len(line.split()) == 6]
    assert [r[0] for r in rows] == ["1", "2", "3", "4", "5", "6"]
    shapes = model.modes().shapes
    for k, r in enumerate(rows):
        assert r[5] == DIRECTION_NAMES[int(np.argmax(np.abs(shapes[:, k])))]
        assert r[4] in ("yes", "no")
    # Ideal model, mass-normalised, at a pose given by two of the three independent coordinates.
    assert ideal.returncode == 0, ideal.stderr
    data = json.loads(ideal.stdout)
    target = {"tool_x": 0.01, "tool_y": pose_coordinates(robot.home.pose, robot.spec.tool_point)["tool_y"], "tool_z": 1.21}
    structural = spm_vib.vibration_model(robot, target).ideal()
    np.testing.assert_allclose(data["frequencies_hz"], structural.modes(normalisation="mass").frequencies_hz, rtol=1e-9)
    np.testing.assert_allclose(np.array(data["mode_shapes"]), structural.basis @ structural.modes(normalisation="mass").shapes, rtol=1e-8, atol=1e-12)
    assert data["model"] == "ideal" and data["mode_shape_normalisation"] == "mass" and len(data["frequencies_hz"]) == 3
    assert np.array(data["mode_shapes"]).shape == (6, 3)
    assert data["pose"]["tool_x"] == pytest.approx(0.01, abs=1e-10) and data["pose"]["tool_z"] == pytest.approx(1.21, abs=1e-10)
    # Reciprocal rows at a 6-DOF pose with missing names at home.
    assert reciprocal.returncode == 0, reciprocal.stderr
    data = json.loads(reciprocal.stdout)
    gough = spm_vib.load_robot("gough_stewart")
    expected = spm_vib.vibration_model(gough, spm_vib.Pose([0.01, 0.0, 0.8], [0.0, 0.0, 0.05]), rows="reciprocal")
    np.testing.assert_allclose(data["frequencies_hz"], expected.modes().frequencies_hz, rtol=1e-9)
    assert data["pose"]["x"] == pytest.approx(0.01) and data["pose"]["yaw"] == pytest.approx(0.05) and data["pose"]["z"] == pytest.approx(0.8)


# --- response ----------------------------------------------------------------------------


def test_response_free_table_and_forced_files(tmp_path):
    csv_path, png_path, svg_path = tmp_path / "forced.csv", tmp_path / "forced.png", tmp_path / "free.svg"
    free, forced, free_svg = run_many(
        [
            ["response", "gough_stewart", "--free", "0,0,0,0,0,1e-4", "--samples", "7", "--duration", "0.01"],
            ["response", "tricept", "--force", "0,0,0,0,0,100", "--frequency", "50", "--samples", "50", "--csv", csv_path, "--png", png_path],
            ["response", "a3_head", "--free", "0,0,0,0,0,1e-5", "--png", svg_path],
        ],
        cwd=tmp_path,
    )
    assert free.returncode == 0, free.stderr
    lines = [line for line in free.stdout.splitlines() if not line.startswith("#")]
    assert lines[0].split() == ["time_s", *(f"{d}_{'rad' if d.startswith('about') else 'm'}" for d in DIRECTION_NAMES)]
    table = np.array([[float(v) for v in line.split()] for line in lines[1:]])
    model = spm_vib.vibration_model(spm_vib.load_robot("gough_stewart"))
    t = np.linspace(0.0, 0.01, 7)
    expected = model.free_response(t, np.array([0, 0, 0, 0, 0, 1e-4])).coordinates
    np.testing.assert_allclose(table[:, 0], t, rtol=1e-7)
    np.testing.assert_allclose(table[:, 1:].T, expected, rtol=1e-6, atol=1e-14)

    assert forced.returncode == 0, forced.stderr
    with csv_path.open() as handle:
        rows = list(csv.reader(handle))
    assert rows[0][0] == "time_s" and len(rows) == 51
    data = np.array(rows[1:], dtype=float)
    tricept = spm_vib.vibration_model(spm_vib.load_robot("tricept"))
    expected = tricept.forced_response(data[:, 0], np.array([0, 0, 0, 0, 0, 100.0]), 2 * np.pi * 50).coordinates
    np.testing.assert_allclose(data[:, 1:].T, expected, rtol=1e-12, atol=1e-18)
    assert data[-1, 0] == pytest.approx(5 / 50)  # default duration: five excitation periods
    assert png_path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png_path.stat().st_size > 10_000
    assert free_svg.returncode == 0, free_svg.stderr
    assert b"<svg" in svg_path.read_bytes()[:2000]


# --- map ---------------------------------------------------------------------------------


def test_map_prints_global_vri_and_writes_files(tmp_path):
    from spm_vib.sweeps.sweep import SweepResult, sweep_poses, workspace_grid

    npz, csv_path, png = tmp_path / "map.npz", tmp_path / "map.csv", tmp_path / "map.png"
    result_npz, result_csv = run_many(
        [
            ["map", "tricept", "--grid", "3", "--out", npz, "--png", png],
            ["map", "gough_stewart", "--grid", "2", "--out", csv_path],
        ],
        cwd=tmp_path,
    )
    assert result_npz.returncode == 0, result_npz.stderr
    out = result_npz.stdout
    assert "9 poses" in out and "0 failed" in out
    robot = spm_vib.load_robot("tricept")
    targets, _ = workspace_grid(robot, 3)
    expected = sweep_poses(robot, targets, progress=False)
    for direction, (value, index) in expected.global_vri().items():
        line = next(line for line in out.splitlines() if line.strip().startswith(direction))
        assert f"{value:.6e}" in line
        for name in ("tool_x", "tool_y", "tool_z"):
            v = float(expected.coordinates[name][index])
            assert f"{name}={0.0 if abs(v) < 1e-12 else v:.6g}" in line, (name, line)
    saved = SweepResult.load_npz(npz)
    np.testing.assert_allclose(saved.first_frequency_hz, expected.first_frequency_hz, rtol=1e-9)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert result_csv.returncode == 0, result_csv.stderr
    assert "4 poses" in result_csv.stdout
    with csv_path.open() as handle:
        assert len(list(csv.reader(handle))) == 5


# --- show --------------------------------------------------------------------------------


def test_show_writes_static_html(tmp_path):
    html = tmp_path / "mode.html"
    result = run("show", "gough_stewart", "--mode", "2", "--amplitude", "0.02", "--pose", "z=0.82", "--html", html, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert "mode 2" in result.stdout and "0.02 m" in result.stdout
    text = html.read_text()
    assert "MeshCat.Viewer" in text
    assert text.count("handle_command_bytearray") > 20
    assert '<script type="text/javascript" src=' not in text  # self-contained: the viewer's JS is inlined


def test_show_live_server_until_interrupted(tmp_path):
    proc = subprocess.Popen(_command(["show", "tricept", "--mode", "3"]), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=tmp_path, env=_env())
    try:
        line = proc.stdout.readline()
        assert line.startswith("meshcat: http://"), (line, proc.stderr.read() if proc.poll() is not None else "")
        url = line.split()[-1]
        assert "press Ctrl-C" in proc.stdout.readline()
        with urllib.request.urlopen(url, timeout=10) as response:
            page = response.read().decode()
        assert "MeshCat" in page and "main.min.js" in page
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:  # stop it as a user would, so that it stops its meshcat server
            proc.send_signal(signal.SIGINT)
            try:
                proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
    assert proc.returncode == 0, err
    assert "server stopped" in out and "Traceback" not in err
    deadline = time.monotonic() + 10
    while True:  # the meshcat server process is gone: its port refuses connections
        try:
            urllib.request.urlopen(url, timeout=2).close()
        except (urllib.error.URLError, ConnectionError):
            break
        assert time.monotonic() < deadline, f"meshcat server still serving {url} after spm-vib exited"
        time.sleep(0.2)


# --- check -------------------------------------------------------------------------------


def test_check_passes_for_bundled_robots(tmp_path):
    names = ("gough_stewart", "tricept")
    for _name, result in zip(names, run_many([["check", n] for n in names], cwd=tmp_path)):
        assert result.returncode == 0, result.stdout + result.stderr
        lines = [line.strip() for line in result.stdout.splitlines() if line.strip().startswith(("PASS", "FAIL"))]
        assert len(lines) >= 9 and all(line.startswith("PASS") for line in lines)
        for fragment in ("closure residual", "J_i w_i = V_p", "M symmetric", "M positive definite", "K rank", "M-orthogonal"):
            assert any(fragment in line for line in lines), fragment
        assert "tolerance" in result.stdout


def test_check_fails_with_status_1(tmp_path):
    """A robot whose check fails (a leg's stiffness so low K is nearly rank deficient): exit 1, FAIL printed."""
    folder = tmp_path / "soft"
    folder.mkdir()
    source = robot_spec_path("gough_stewart")
    spec = yaml.safe_load(source.read_text())
    (folder / spec["urdf"]).write_text((source.parent / spec["urdf"]).read_text())
    # K's smallest eigenvalue < 1e-9 x largest, so the rank check fails; still inside the sane
    # ranges of spm_vib.description.plausibility (spread 2e9 <= 1e10, no damping)
    spec["wrenches"][0]["stiffness"] = 1e-2
    spec["wrenches"][0]["damping"] = 0.0
    (folder / "gough_stewart.yaml").write_text(yaml.safe_dump(spec))
    result = run("check", folder / "gough_stewart.yaml", cwd=tmp_path)
    assert result.returncode == 1, result.stdout + result.stderr
    assert "FAIL" in result.stdout and "K rank" in result.stdout


def test_check_reports_a_model_that_cannot_be_built(monkeypatch, capsys):
    """An SpmVibError building the model at home is a FAIL line with its message, exit 1 (not 2)."""
    from spm_vib.base.errors import UnstableModelError
    from spm_vib.checks import cross_checks as checks
    from spm_vib.cli import app as cli

    def unstable(*args, **kwargs):
        raise UnstableModelError("the six wrenches leave a platform motion without stiffness")

    monkeypatch.setattr(checks, "vibration_model", unstable)
    status = cli.main(["check", "tricept"])
    captured = capsys.readouterr()
    assert status == 1, captured.out + captured.err
    assert captured.err == ""
    fails = [line.strip() for line in captured.out.splitlines() if line.strip().startswith("FAIL")]
    assert len(fails) == 1 and "vibration model at home" in fails[0] and "without stiffness" in fails[0], captured.out
    lines = [line.strip() for line in captured.out.splitlines() if line.strip().startswith("PASS")]
    for fragment in ("closure residual", "J_i w_i = V_p", "Pinocchio reference"):  # the other checks still run
        assert any(fragment in line for line in lines), fragment
    assert sum("closure residual" in line for line in captured.out.splitlines()) == 1  # printed once


# --- user errors -------------------------------------------------------------------------


#: Every user-error case run as a process: ``{name: (argv, fragments of the error line)}``;
#: ``{tmp}`` in an argument is the fixture's temporary directory (see :func:`error_cases`).
SUBPROCESS_ERROR_CASES = {
    "unknown robot": (["modes", "no_such_robot"], ["no_such_robot", "gough_stewart", "tricept"]),
    "unknown robot (check)": (["check", "no_such_robot"], ["no_such_robot"]),
    "bad pose value": (["modes", "gough_stewart", "--pose", "x=abc"], ["--pose", "x="]),
    "unknown pose name": (["modes", "gough_stewart", "--pose", "q=1"], ["'q'", "roll"]),
    "wrong coordinates for a 6-DOF robot": (["modes", "gough_stewart", "--pose", "tool_x=0"], ["6-DOF", "tool_x"]),
    "wrong coordinates for a 3-DOF robot": (["modes", "tricept", "--pose", "x=0"], ["tool_x, tool_y, tool_z"]),
    "pose outside the workspace": (["modes", "gough_stewart", "--pose", "x=0.3"], ["outside the workspace", "x=0.3"]),
    "unreachable pose": (["modes", "{tmp}/unbounded/gough_stewart.yaml", "--pose", "z=3"], ["leg1_p", "outside its range"]),
    "bad spec file": (["modes", "{tmp}/bad.yaml"], ["bad.yaml", "YAML"]),
    "spec file without its URDF": (["check", "{tmp}/no_urdf.yaml"], ["missing.urdf"]),
    "no command": ([], ["COMMAND"]),
    "unknown command": (["bogus"], ["bogus"]),
    "response without a kind": (["response", "gough_stewart"], ["--free", "--force"]),
    "response with both kinds": (["response", "gough_stewart", "--free", "0,0,0,0,0,0", "--force", "0,0,0,0,0,1"], ["not allowed"]),
    "force without frequency": (["response", "gough_stewart", "--force", "0,0,0,0,0,1"], ["--frequency"]),
    "frequency without force": (["response", "gough_stewart", "--free", "0,0,0,0,0,0", "--frequency", "5"], ["--frequency"]),
    "bad figure suffix": (["response", "gough_stewart", "--free", "0,0,0,0,0,0", "--png", "{tmp}/x.jpg"], [".png"]),
    "unwritable csv": (["response", "gough_stewart", "--free", "0,0,0,0,0,0", "--csv", "{tmp}/no/dir/x.csv"], ["x.csv"]),
    "bad grid": (["map", "tricept", "--grid", "0"], ["positive integer"]),
    "bad map output": (["map", "tricept", "--grid", "2", "--out", "{tmp}/x.txt"], [".npz", ".csv"]),
    "mode out of range": (["show", "gough_stewart", "--mode", "9", "--html", "{tmp}/x.html"], ["1 to 6"]),
    "bad amplitude": (["show", "gough_stewart", "--amplitude", "-1", "--html", "{tmp}/x.html"], ["--amplitude"]),
}


@pytest.fixture(scope="module")
def error_cases(tmp_path_factory) -> dict[str, subprocess.CompletedProcess]:
    """Every case of :data:`SUBPROCESS_ERROR_CASES`, run together (in a temporary directory,
    which holds the spec files the cases use); ``{name: CompletedProcess}``."""
    tmp = tmp_path_factory.mktemp("cli_errors")
    source = robot_spec_path("gough_stewart")
    spec = yaml.safe_load(source.read_text())
    unbounded = tmp / "unbounded"
    unbounded.mkdir()
    (unbounded / spec["urdf"]).write_text((source.parent / spec["urdf"]).read_text())
    spec.pop("workspace")
    (unbounded / "gough_stewart.yaml").write_text(yaml.safe_dump(spec))
    (tmp / "bad.yaml").write_text("name: [unclosed\n")
    (tmp / "no_urdf.yaml").write_text(yaml.safe_dump({**spec, "urdf": "missing.urdf"}))
    argvs = [[a.format(tmp=tmp) for a in argv] for argv, _ in SUBPROCESS_ERROR_CASES.values()]
    return dict(zip(SUBPROCESS_ERROR_CASES, run_many(argvs, cwd=tmp)))


@pytest.mark.parametrize("case", list(SUBPROCESS_ERROR_CASES))
def test_user_error_is_one_line_exit_2(error_cases, case):
    result = error_cases[case]
    _assert_user_error(result, *SUBPROCESS_ERROR_CASES[case][1])
    assert result.stdout == ""


# --- more user errors, through main() in-process (same code path, no process start-up) -------


@pytest.fixture(scope="module")
def unbounded_gough(tmp_path_factory) -> Path:
    """A copy of the Gough-Stewart spec without its workspace box (so z=3 reaches the assembly)."""
    folder = tmp_path_factory.mktemp("unbounded")
    source = robot_spec_path("gough_stewart")
    spec = yaml.safe_load(source.read_text())
    (folder / spec["urdf"]).write_text((source.parent / spec["urdf"]).read_text())
    spec.pop("workspace")
    (folder / "gough_stewart.yaml").write_text(yaml.safe_dump(spec))
    return folder / "gough_stewart.yaml"


IN_PROCESS_ERROR_CASES = {
    "unknown robot (map)": (["map", "no_such_robot"], ["no_such_robot"]),
    "bad pose item": (["modes", "gough_stewart", "--pose", "x"], ["--pose", "name=value"]),
    "empty pose": (["modes", "gough_stewart", "--pose", ""], ["--pose"]),
    "repeated pose name": (["modes", "gough_stewart", "--pose", "x=0,x=0.01"], ["twice"]),
    "infinite pose value": (["modes", "gough_stewart", "--pose", "x=inf"], ["finite"]),
    "unreachable pose (show)": (["show", "{unbounded}", "--pose", "z=3", "--html", "{tmp}/x.html"], ["outside its range"]),
    "unreachable pose (response)": (["response", "{unbounded}", "--pose", "z=0.3", "--free", "0,0,0,0,0,0"], ["outside its range"]),
    "missing robot": (["modes"], ["ROBOT"]),
    "bad choice": (["modes", "gough_stewart", "--model", "foo"], ["--model", "foo"]),
    "bad normalisation": (["modes", "gough_stewart", "--normalisation", "l2"], ["--normalisation"]),
    "short vector": (["response", "gough_stewart", "--free", "1,2"], ["--free", "6"]),
    "not a vector": (["response", "gough_stewart", "--force", "a,b,c,d,e,f", "--frequency", "1"], ["--force"]),
    "bad samples": (["response", "gough_stewart", "--free", "0,0,0,0,0,0", "--samples", "1"], ["--samples"]),
    "bad duration": (["response", "gough_stewart", "--free", "0,0,0,0,0,0", "--duration", "-1"], ["--duration"]),
    "negative frequency": (["response", "gough_stewart", "--force", "0,0,0,0,0,1", "--frequency", "-1"], ["--frequency"]),
    "ideal mode out of range": (["show", "tricept", "--model", "ideal", "--mode", "4", "--html", "{tmp}/x.html"], ["1 to 3"]),
    "mode zero": (["show", "tricept", "--mode", "0", "--html", "{tmp}/x.html"], ["1 to 6"]),
    "bad html suffix": (["show", "gough_stewart", "--html", "{tmp}/x.png"], [".html"]),
    "bad heat-map suffix": (["map", "tricept", "--png", "{tmp}/x.gif"], [".png"]),
}


@pytest.mark.parametrize("case", list(IN_PROCESS_ERROR_CASES))
def test_user_error_in_process(case, capsys, tmp_path, unbounded_gough):
    from spm_vib.cli.app import main

    argv, fragments = IN_PROCESS_ERROR_CASES[case]
    argv = [a.format(tmp=tmp_path, unbounded=unbounded_gough) for a in argv]
    status = main(argv)
    captured = capsys.readouterr()
    _assert_user_error(subprocess.CompletedProcess(argv, status, captured.out, captured.err), *fragments)
    assert captured.out == ""


def test_parse_pose_and_targets():
    from spm_vib.cli.app import parse_pose, pose_target

    assert parse_pose("x=0.01, y=0 ,z=0.8,roll=0,pitch=0,yaw=-0.05") == {"x": 0.01, "y": 0.0, "z": 0.8, "roll": 0.0, "pitch": 0.0, "yaw": -0.05}
    gough, tricept = spm_vib.load_robot("gough_stewart"), spm_vib.load_robot("tricept")
    from spm_vib.mechanism.assembly import assemble

    # the coordinates left out stay at home (the Gough-Stewart's home is z = 0.8 m, level)
    reached = assemble(gough, pose_target(gough, {"x": 0.01, "yaw": 0.02})).pose
    np.testing.assert_allclose(reached.vector(), [0.01, 0.0, 0.8, 0.0, 0.0, 0.02], rtol=0, atol=1e-9)
    assert pose_target(gough, None) is None
    home_tool = pose_coordinates(tricept.home.pose, tricept.spec.tool_point)
    tool = pose_coordinates(assemble(tricept, pose_target(tricept, {"tool_z": 1.22})).pose, tricept.spec.tool_point)
    assert {k: tool[k] for k in ("tool_x", "tool_y", "tool_z")} == pytest.approx(
        {"tool_x": home_tool["tool_x"], "tool_y": home_tool["tool_y"], "tool_z": 1.22}, abs=1e-9
    )
    with pytest.raises(spm_vib.InvalidArgumentError, match="6-DOF robot: --pose takes x, y, z, roll, pitch, yaw; got tool_z") as caught:
        pose_target(gough, {"tool_z": 1.0})
    assert caught.value.field == "--pose" and caught.value.value == "tool_z"


def test_main_returns_status_for_help(capsys):
    from spm_vib.cli.app import main

    assert main(["--help"]) == 0
    assert "usage: spm-vib" in capsys.readouterr().out
