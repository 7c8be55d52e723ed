"""Fixtures: every bundled robot loaded once per session, and assembled poses inside its workspace.

``robot_name`` is parametrised over the four bundled robots; ``mechanism`` and ``poses`` are
cached in :mod:`_helpers` (``functools.lru_cache``), so each robot is loaded and its poses
assembled exactly once per session even if pytest revisits a parameter.
"""

from __future__ import annotations

import pytest
from _helpers import ROBOT_NAMES, PoseCase, assembled_poses, robot

from spm_vib.description.mechanism import Mechanism


@pytest.fixture(scope="session", params=ROBOT_NAMES)
def robot_name(request: pytest.FixtureRequest) -> str:
    return request.param


@pytest.fixture(scope="session")
def mechanism(robot_name: str) -> Mechanism:
    """The bundled robot ``robot_name``, loaded with ``load_robot`` (once)."""
    return robot(robot_name)


@pytest.fixture(scope="session")
def poses(robot_name: str) -> tuple[PoseCase, ...]:
    """>= 10 seeded poses uniform in the workspace box, assembled warm-started in sequence."""
    return assembled_poses(robot_name)
