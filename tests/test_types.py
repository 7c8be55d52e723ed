"""The package type-checks: ``python -m mypy`` from the repository root, with the ``[tool.mypy]``
configuration of pyproject.toml (every function annotated; issue 26 item 7), exits with 0.

mypy comes with the ``test`` extra (with the stubs the configuration relies on). A cold run
takes about half a minute on two cores; later runs read ``.mypy_cache`` and take seconds.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

REPOSITORY = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_mypy_passes_on_the_package() -> None:
    result = subprocess.run([sys.executable, "-m", "mypy"], cwd=REPOSITORY, capture_output=True, text=True, timeout=900)
    assert result.returncode == 0, f"mypy exited with {result.returncode}:\n{result.stdout}{result.stderr}"
