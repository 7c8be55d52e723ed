"""How the package and the command line start: ``import spm_vib`` and the ``spm-vib`` parser import
none of the numerics, and every public name still resolves to the object its module defines.

The references are the package's public names as they were imported before they became lazy
(:data:`DEFINED_IN`, written out here) and the modules' own attributes. The import checks run in
fresh interpreters, with their control: a command that runs does import the numerics.
"""

from __future__ import annotations

import ast
import importlib
import json
import subprocess
import sys
from pathlib import Path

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

#: Command lines argparse answers: ``--help``, and a usage error of every kind.
_ANSWERED_BY_THE_PARSER = {
    '["--help"]': 0,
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


def test_a_command_that_runs_imports_them(tmp_path):
    """The control: the probe sees the numerics once a command runs (an unknown robot: the
    command's module is imported, then the robot is looked up)."""
    result = _python(_PROBE.format(heavy=HEAVY), '["modes", "no_such_robot"]', cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    status, loaded = json.loads(result.stdout.splitlines()[-1])['["modes", "no_such_robot"]']
    assert status == 2 and {"numpy", "pinocchio", "numba", "scipy"} <= set(loaded)
