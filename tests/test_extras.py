"""The optional extras: the core runs without them, and a feature that needs one names it.

The machine running the tests has every extra installed (the test extra requires them), so an
extra is made missing by pointing :data:`spm_vib.base.extras.EXTRAS` at a module that does not
exist, in a fresh interpreter where nothing of the extra was imported yet.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
import tomllib

from spm_vib.base.errors import MissingDependencyError, SpmVibError
from spm_vib.base.extras import EXTRAS, require_extra

REPOSITORY = Path(__file__).resolve().parents[1]


def test_a_missing_extra_is_one_error_naming_the_pip_command(monkeypatch):
    require_extra("plots", "drawing figures")  # installed here: no error
    monkeypatch.setitem(EXTRAS, "plots", ("matplotlib", "no_such_module_of_spm_vib"))
    with pytest.raises(MissingDependencyError) as caught:
        require_extra("plots", "drawing figures")
    assert str(caught.value) == "drawing figures needs the 'plots' extra (no_such_module_of_spm_vib not installed): pip install \"spm_vib[plots]\""
    assert isinstance(caught.value, SpmVibError) and caught.value.field == "plots"


def test_the_extras_of_pyproject_bring_the_modules_the_code_checks_for():
    """pyproject's viewer and plots extras list a distribution for every module checked, and the
    core dependencies none of them."""
    project = tomllib.loads((REPOSITORY / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    distribution = {"meshcat": "meshcat", "yourdfpy": "yourdfpy", "trimesh": "trimesh", "collada": "pycollada", "matplotlib": "matplotlib"}
    for extra, modules in EXTRAS.items():
        listed = {requirement.split(">")[0].split("[")[0] for requirement in project["optional-dependencies"][extra]}
        assert {distribution[m] for m in modules} == listed, extra
    core = {requirement.split(">")[0].split("<")[0] for requirement in project["dependencies"]}
    assert not core & set(distribution.values())


@pytest.mark.slow
def test_the_command_line_without_the_plots_extra(tmp_path):
    """With matplotlib missing, the modes still print, and --png is one error line naming the
    extra, with no figure written."""
    script = (
        "import sys, spm_vib.base.extras as extras\n"
        "extras.EXTRAS['plots'] = ('no_such_module_of_spm_vib',)\n"
        "from spm_vib.cli import main\n"
        "sys.exit(main(sys.argv[1:]))\n"
    )
    modes = subprocess.run([sys.executable, "-c", script, "modes", "tricept"], capture_output=True, text=True, cwd=tmp_path, timeout=300)
    assert modes.returncode == 0 and "Hz" in modes.stdout, modes.stderr
    frf = subprocess.run([sys.executable, "-c", script, "frf", "tricept", "--png", "bode.png"], capture_output=True, text=True, cwd=tmp_path, timeout=300)
    assert frf.returncode == 2, frf.stdout + frf.stderr  # refused with the arguments, before any computation
    assert frf.stderr.strip().splitlines() == [
        "spm-vib: error: drawing figures needs the 'plots' extra (no_such_module_of_spm_vib not installed): pip install \"spm_vib[plots]\""
    ]
    assert not (tmp_path / "bode.png").exists()
