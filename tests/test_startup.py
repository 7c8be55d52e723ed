"""How the package and the command line start: ``import spm_vib`` and the ``spm-vib`` parser import
none of the numerics, every public name still resolves to the object its module defines, and a
Ctrl-C at any moment of ``spm-vib``'s run ends it with one line and status 130.

The references are the package's public names as they were imported before they became lazy
(:data:`DEFINED_IN`, written out here) and the modules' own attributes. The import checks run in
fresh interpreters, and the interrupts in real ``spm-vib`` processes; each has its control: a
command that runs does import the numerics, an uninterrupted run ends normally, an error that
no Ctrl-C caused is not taken for one.
"""

from __future__ import annotations

import ast
import importlib
import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import spm_vib

#: Modules that ``import spm_vib`` and the parser must not import.
HEAVY = ("numpy", "pinocchio", "numba", "scipy", "matplotlib", "yaml", "trimesh", "yourdfpy", "meshcat")
#: The public names in the order ``spm_vib.__all__`` has always had.
PUBLIC = [
    "DIRECTION_NAMES",
    "AssemblyError",
    "Configuration",
    "DescriptionError",
    "FileFormatError",
    "ImplausibleValueError",
    "InvalidArgumentError",
    "Mechanism",
    "ModelError",
    "NonFiniteResultError",
    "OutputPathError",
    "Pose",
    "PoseOutsideWorkspaceError",
    "ResonanceError",
    "SingularPoseError",
    "SpmVibError",
    "StructuralModel",
    "SweepResult",
    "UnknownKeyError",
    "UnknownRobotError",
    "UnreachablePoseError",
    "UnstableModelError",
    "VibrationModel",
    "VriOptions",
    "WorkerError",
    "WorkloadError",
    "assemble",
    "build_robot",
    "bundled_robot_names",
    "close_workers",
    "derived_wrench_system",
    "import_robot",
    "load_description",
    "load_robot",
    "mass_matrix",
    "mechanism_kinematics",
    "platform_acceleration",
    "sweep_design",
    "sweep_poses",
    "velocity_terms",
    "vibration_model",
    "workspace_grid",
    "wrenches_yaml",
]
_ERRORS = [name for name in PUBLIC if name.endswith("Error")]
#: Where each public name was imported from when ``spm_vib/__init__.py`` imported them all.
DEFINED_IN: dict[str, str] = {
    "DIRECTION_NAMES": "spm_vib.base.conventions",
    **dict.fromkeys(_ERRORS, "spm_vib.base.errors"),
    "Pose": "spm_vib.base.pose",
    "build_robot": "spm_vib.description.builder",
    "bundled_robot_names": "spm_vib.description.catalog",
    "Mechanism": "spm_vib.description.mechanism",
    "import_robot": "spm_vib.importers",
    "Configuration": "spm_vib.mechanism.assembly",
    "assemble": "spm_vib.mechanism.assembly",
    "mass_matrix": "spm_vib.mechanism.dynamics",
    "platform_acceleration": "spm_vib.mechanism.dynamics",
    "velocity_terms": "spm_vib.mechanism.dynamics",
    "mechanism_kinematics": "spm_vib.mechanism.kinematics",
    "load_description": "spm_vib.mechanism.loading",
    "load_robot": "spm_vib.mechanism.loading",
    "derived_wrench_system": "spm_vib.mechanism.wrench_derivation",
    "wrenches_yaml": "spm_vib.mechanism.wrench_derivation",
    "SweepResult": "spm_vib.sweeps.sweep",
    "sweep_design": "spm_vib.sweeps.sweep",
    "sweep_poses": "spm_vib.sweeps.sweep",
    "workspace_grid": "spm_vib.sweeps.sweep",
    "close_workers": "spm_vib.sweeps.worker_pool",
    "StructuralModel": "spm_vib.vibration.model",
    "VibrationModel": "spm_vib.vibration.model",
    "vibration_model": "spm_vib.vibration.model",
    "VriOptions": "spm_vib.vibration.vri",
}


def _python(code: str, *args: str, cwd: Path, timeout: float = 120) -> subprocess.CompletedProcess:
    """Run ``python -c code args`` in ``cwd`` (not the checkout: the installed package)."""
    return subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, cwd=cwd, timeout=timeout, check=False)


# --- the package's public names --------------------------------------------------------------


def test_all_is_unchanged_and_every_name_is_its_modules_object():
    assert spm_vib.__all__ == PUBLIC
    assert sorted(DEFINED_IN) == sorted(PUBLIC)
    for name in PUBLIC:
        assert getattr(spm_vib, name) is getattr(importlib.import_module(DEFINED_IN[name]), name), name
    assert set(PUBLIC) <= set(dir(spm_vib))


def test_an_unknown_name_is_an_attribute_error():
    assert not hasattr(spm_vib, "no_such_name")
    try:
        spm_vib.no_such_name  # noqa: B018 - the attribute access under test
    except AttributeError as error:
        assert str(error) == "module 'spm_vib' has no attribute 'no_such_name'"
    else:
        raise AssertionError("spm_vib.no_such_name did not raise AttributeError")


@pytest.mark.slow
def test_star_import_binds_every_public_name(tmp_path):
    code = "from spm_vib import *\nimport json, spm_vib\nprint(json.dumps({n: globals()[n] is getattr(spm_vib, n) for n in spm_vib.__all__ if n in globals()}))"
    result = _python(code, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert json.loads(result.stdout) == dict.fromkeys(PUBLIC, True)


def test_type_checkers_see_every_name_from_its_module():
    """The ``if TYPE_CHECKING:`` imports of ``spm_vib/__init__.py`` name every public name, from
    the module that defines it (DIRECTION_NAMES is defined in base.options, which base.conventions
    re-exports: the same object, checked above)."""
    tree = ast.parse(Path(spm_vib.__file__).read_text(encoding="utf-8"))
    blocks = [node for node in tree.body if isinstance(node, ast.If) and isinstance(node.test, ast.Name) and node.test.id == "TYPE_CHECKING"]
    assert len(blocks) == 1
    seen = {
        alias.name: f"spm_vib{'.' + node.module if node.module else ''}" for node in blocks[0].body if isinstance(node, ast.ImportFrom) for alias in node.names
    }
    expected = DEFINED_IN | {"DIRECTION_NAMES": "spm_vib.base.options"}
    assert seen == expected


# --- what starting imports --------------------------------------------------------------------

_PROBE = """
import json, sys
HEAVY = {heavy!r}
loaded = {{}}
import pytest

import spm_vib
loaded["import spm_vib"] = [m for m in HEAVY if m in sys.modules]
from spm_vib.cli import main
loaded["import spm_vib.cli"] = [m for m in HEAVY if m in sys.modules]
for argv in sys.argv[1:]:
    status = main(json.loads(argv))
    loaded[argv] = [status, [m for m in HEAVY if m in sys.modules]]
print("\\n" + json.dumps(loaded))  # the last line, after what --help printed
"""

#: Command lines argparse answers: ``--help``, ``--version`` and a usage error of every kind.
_ANSWERED_BY_THE_PARSER = {
    '["--help"]': 0,
    '["--version"]': 0,
    '["map", "--help"]': 0,
    '["no-such-command"]': 2,
    '["modes", "tricept", "--no-such-flag"]': 2,
    '["modes", "tricept", "--model", "no-such-model"]': 2,
    '["map", "tricept", "--grid", "x"]': 2,
    '["frf", "tricept", "--input", "sideways"]': 2,
    '["response", "tricept"]': 2,
    "[]": 2,
}


def test_the_package_and_the_parser_import_no_numerics(tmp_path):
    result = _python(_PROBE.format(heavy=HEAVY), *_ANSWERED_BY_THE_PARSER, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    loaded = json.loads(result.stdout.splitlines()[-1])
    assert loaded.pop("import spm_vib") == []
    assert loaded.pop("import spm_vib.cli") == []
    assert loaded == {argv: [status, []] for argv, status in _ANSWERED_BY_THE_PARSER.items()}
    errors = [line for line in result.stderr.splitlines() if line]
    assert len(errors) == sum(status == 2 for status in _ANSWERED_BY_THE_PARSER.values())
    assert all(line.startswith("spm-vib: error: ") for line in errors), result.stderr


def test_version_is_the_installed_packages_on_stdout(tmp_path):
    from importlib.metadata import version

    result = subprocess.run([sys.executable, "-m", "spm_vib.cli", "--version"], capture_output=True, text=True, cwd=tmp_path, timeout=120, check=False)
    assert (result.returncode, result.stdout, result.stderr) == (0, f"spm-vib {version('spm_vib')}\n", "")


@pytest.mark.slow
def test_a_command_that_runs_imports_them(tmp_path):
    """The control: the probe sees the numerics once a command runs (an unknown robot: the
    command's module is imported, then the robot is looked up)."""
    result = _python(_PROBE.format(heavy=HEAVY), '["modes", "no_such_robot"]', cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    status, loaded = json.loads(result.stdout.splitlines()[-1])['["modes", "no_such_robot"]']
    assert status == 2 and {"numpy", "pinocchio", "numba", "scipy"} <= set(loaded)


# --- Ctrl-C at any moment ----------------------------------------------------------------------

#: Put before the text of pip's console script for ``spm_vib.cli:main``: an audit hook that
#: prints ``started`` as ``spm_vib/cli/__init__.py`` begins to import ``spm_vib.cli.app`` (its
#: first import, a few statements after its first line) and ``working`` as the map begins (it
#: imports ``spm_vib.sweeps.workload``, then loads the robot, times a few poses and sweeps). The
#: interrupts' delays count from one of them: not from the interpreter's start (whose own
#: imports, ``site`` and the ``.pth`` files, are not ours to guard), nor from the hook's own line
#: (a signal sent at once could land in it), and the map is reached however loaded the machine.
_MARKERS_HOOK = """
import os, sys

_MARKERS = {"spm_vib.cli.app": b"started\\n", "spm_vib.sweeps.workload": b"working\\n"}

def _marker(event, args):
    if event == "import" and args[0] in _MARKERS:
        os.write(1, _MARKERS[args[0]])

sys.addaudithook(_marker)
"""
#: Seconds from ``started`` to the interrupt: the entry module's imports, the parser, the
#: command's imports (numpy, Pinocchio, numba: a second or more).
DELAYS_FROM_START_S = (0.0, 0.002, 0.01, 0.03, 0.1, 0.3, 0.6, 1.0)
#: Seconds from ``working``: loading the robot, timing a few poses, the sweep.
DELAYS_FROM_WORK_S = (0.0, 0.05, 0.2, 0.4)


def _console_script() -> str:
    """The installed ``spm-vib`` script's text, after :data:`_MARKERS_HOOK`."""
    script = Path(sys.executable).with_name("spm-vib")
    assert script.is_file(), f"no console script {script}: the package must be installed (pip install -e .)"
    text = script.read_text(encoding="utf-8")
    assert "from spm_vib.cli import main" in text, text
    return _MARKERS_HOOK + text


def _interrupted(marker: bytes, delay: float, cwd: Path) -> tuple[int, str, bool]:
    """Start ``spm-vib map tricept --grid 41``, send SIGINT ``delay`` s after it printed
    ``marker``; its exit status, stderr, and whether it was still running when the signal went."""
    proc = subprocess.Popen(
        [sys.executable, "-c", _console_script(), "map", "tricept", "--grid", "41"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=cwd
    )
    try:
        assert proc.stdout is not None
        while (line := proc.stdout.readline()) != marker:
            assert line, f"the run ended before printing {marker!r}"
        time.sleep(delay)
        running = proc.poll() is None
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=240)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    return proc.returncode, err.decode(errors="replace"), running


@pytest.mark.slow
def test_a_ctrl_c_at_any_moment_is_one_line_and_status_130(tmp_path):
    moments = [(b"started\n", delay) for delay in DELAYS_FROM_START_S] + [(b"working\n", delay) for delay in DELAYS_FROM_WORK_S]
    outcomes = {moment: _interrupted(*moment, tmp_path) for moment in moments}
    assert all(running for _, _, running in outcomes.values()), "the map ended before an interrupt: make it longer"
    for moment, (status, err, _) in outcomes.items():
        assert "Traceback" not in err, (moment, err)
        assert err.splitlines() == ["spm-vib: interrupted"], (moment, err)
        assert status == 130, (moment, status, err)


@pytest.mark.slow
def test_without_an_interrupt_the_same_run_ends_normally(tmp_path):
    """The control: the hook and the console script's text leave the run as it is."""
    result = subprocess.run(
        [sys.executable, "-c", _console_script(), "map", "tricept", "--grid", "3"], capture_output=True, text=True, cwd=tmp_path, timeout=240, check=False
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith("started\nworking\ntricept: 9 poses on a 3 x 3 grid"), result.stdout
    assert result.stderr == ""


def _stopped_in_a_compiled_import(args: object) -> int:
    """What a Ctrl-C in a compiled module's initialisation gives: an ImportError it caused."""
    try:
        raise KeyboardInterrupt
    except KeyboardInterrupt as interrupt:
        raise ImportError("initialization failed") from interrupt


def test_an_error_a_ctrl_c_caused_is_reported_as_the_interrupt(monkeypatch, capsys):
    from spm_vib.cli import app, commands

    monkeypatch.setattr(commands, "run_check", _stopped_in_a_compiled_import)
    assert app.main(["check", "tricept"]) == 130
    assert capsys.readouterr().err == "spm-vib: interrupted\n"


def test_an_error_no_ctrl_c_caused_is_not(monkeypatch):
    """The control: the same ImportError without the interrupt is not taken for one."""
    from spm_vib.cli import app, commands

    def failed(args: object) -> int:
        raise ImportError("initialization failed")

    monkeypatch.setattr(commands, "run_check", failed)
    with pytest.raises(ImportError, match="initialization failed"):
        app.main(["check", "tricept"])
