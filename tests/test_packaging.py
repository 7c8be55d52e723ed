"""The wheel holds what users and distributors look for: every module, the robots, the license,
the citation and the ``py.typed`` marker, with the license declared in its metadata.

The wheel is built from this checkout by pip with the test environment's setuptools (no build
isolation, so no download), then read as the zip archive it is.
"""

from __future__ import annotations

import subprocess
import sys
import zipfile
from email.parser import Parser
from pathlib import Path

import pytest
import yaml

REPOSITORY = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.slow  # builds a wheel: about 10 s


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> zipfile.ZipFile:
    out = tmp_path_factory.mktemp("wheel")
    command = [sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "--no-build-isolation", "--wheel-dir", str(out), str(REPOSITORY)]
    subprocess.run(command, check=True, capture_output=True, timeout=600, cwd=out)
    (built,) = out.glob("spm_vib-*.whl")
    return zipfile.ZipFile(built)


def _dist_info(wheel: zipfile.ZipFile, name: str) -> str:
    (path,) = [n for n in wheel.namelist() if n.split("/")[0].endswith(".dist-info") and n.endswith(name)]
    return wheel.read(path).decode("utf-8")


def test_the_wheel_holds_every_module_and_robot(wheel):
    names = set(wheel.namelist())
    modules = {p.relative_to(REPOSITORY).as_posix() for p in (REPOSITORY / "spm_vib").rglob("*.py")}
    assert modules <= names, f"modules missing from the wheel: {sorted(modules - names)}"
    robots = {
        f"spm_vib/robots/{p.relative_to(REPOSITORY / 'robots').as_posix()}" for p in (REPOSITORY / "robots").glob("*/*.*") if p.suffix in {".urdf", ".yaml"}
    }
    assert robots and robots <= names, f"robot files missing from the wheel: {sorted(robots - names)}"
    assert "spm_vib/py.typed" in names
    assert "spm_vib/description/benchmark_parameters.yaml" in names


def test_the_wheel_declares_and_carries_its_license_and_citation(wheel):
    metadata = Parser().parsestr(_dist_info(wheel, "METADATA"))
    assert metadata["License-Expression"] == "BSD-3-Clause"
    assert "BSD 3-Clause License" in _dist_info(wheel, "licenses/LICENSE")
    citation = yaml.safe_load(_dist_info(wheel, "licenses/CITATION.cff"))
    assert citation["cff-version"] == "1.2.0" and citation["license"] == "BSD-3-Clause"
    (paper,) = citation["references"]
    assert paper["doi"] == "10.1016/j.apm.2022.09.031" and paper["journal"] == "Applied Mathematical Modelling"
