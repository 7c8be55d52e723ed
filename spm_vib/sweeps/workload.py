"""How much work a workspace map is, before it starts.

``spm-vib map ROBOT --grid N`` evaluates ``N ** d`` poses (``d`` varied coordinates, see
:func:`spm_vib.sweeps.sweep.grid_coordinates`). :func:`plan_grid_sweep` counts them without building
the grid, times a small probe sweep (a grid of about 256 poses of the same robot, after a sweep of
a few of them that builds what a robot's first sweep builds) for the per-pose cost, divides it
among the workers the cores can run at once, and refuses a grid that would take longer than :data:`MAX_SECONDS` unless the caller allows long
work, or that has more than :data:`MAX_POSES` poses (memory) in any case.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

from ..base.errors import WorkloadError
from ..description.mechanism import Mechanism
from .worker_pool import usable_cores

__all__ = ["MAX_POSES", "MAX_SECONDS", "PROGRESS_SECONDS", "GridPlan", "plan_grid_sweep"]

#: Longest estimated run time accepted without an explicit allowance (s).
MAX_SECONDS = 300.0
#: Most poses of one grid, allowed or not (each pose keeps its target, reason and numbers).
MAX_POSES = 1_000_000
#: Estimated run time from which progress is shown on stderr (s).
PROGRESS_SECONDS = 5.0
#: Grids of at most this many poses are not probed (they take a few seconds at worst).
_UNPROBED_POSES = 1024
#: Poses of the probe sweep (about; a grid of the same dimension).
_PROBE_POSES = 256


@dataclass(frozen=True)
class GridPlan:
    """A grid sweep's size and estimated cost.

    Attributes:
        n_poses: poses of the grid.
        seconds_per_pose: measured on the probe sweep, one worker (0 when not probed).
        estimated_seconds: ``n_poses * seconds_per_pose`` shared among the workers that the
            cores run at once (an estimate: two workers run 1.5-1.9 times one on this project's
            2-core machine, not 2).
    """

    n_poses: int
    seconds_per_pose: float
    estimated_seconds: float

    @property
    def show_progress(self) -> bool:
        return self.estimated_seconds >= PROGRESS_SECONDS


def _duration(seconds: float) -> str:
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.0f} min"
    if seconds < 172800:
        return f"{seconds / 3600:.1f} h"
    return f"{seconds / 86400:.3g} days"


def plan_grid_sweep(
    mechanism: Mechanism,
    n: int,
    allow_long: bool = False,
    option: str = "--grid",
    allow_option: str = "--allow-long",
    workers: int = 1,
    **sweep_options: Any,
) -> GridPlan:
    """Count and time an ``n``-per-axis grid sweep of ``mechanism``.

    Args:
        option, allow_option: the command-line names of the grid size and of the allowance,
            for the messages.
        workers: the processes the sweep will run on.
        sweep_options: passed to :func:`spm_vib.sweeps.sweep.sweep_poses` for the probe (one worker).

    Raises:
        WorkloadError: more than :data:`MAX_POSES` poses, or (without ``allow_long``) an
            estimate above :data:`MAX_SECONDS`; the message gives the estimate.
    """
    from . import sweep

    varied, _ = sweep.grid_coordinates(mechanism)
    n_poses = int(n) ** len(varied)
    if n_poses > MAX_POSES:
        raise WorkloadError(
            f"{option} {n}: {mechanism.name} would be evaluated at {n_poses:.3g} poses ({n}^{len(varied)}, over {', '.join(varied)}); "
            f"at most {MAX_POSES} poses fit in memory"
        )
    if n_poses <= _UNPROBED_POSES:
        return GridPlan(n_poses, 0.0, 0.0)
    targets, _ = sweep.workspace_grid(mechanism, max(2, round(_PROBE_POSES ** (1.0 / max(1, len(varied))))))
    sweep.sweep_poses(mechanism, targets[:8], progress=False, **sweep_options)  # tables built, not timed
    start = time.perf_counter()
    sweep.sweep_poses(mechanism, targets, progress=False, **sweep_options)
    per_pose = (time.perf_counter() - start) / len(targets)
    at_once = max(1, min(workers, usable_cores()))
    estimate = per_pose * n_poses / at_once
    if estimate > MAX_SECONDS and not allow_long:
        on = f" on {at_once} workers" if at_once > 1 else ""
        raise WorkloadError(
            f"{option} {n}: {n_poses} poses of {mechanism.name} would take about {_duration(estimate)}{on} "
            f"({per_pose * 1e3:.2g} ms per pose, timed on {len(targets)} poses); the limit is {_duration(MAX_SECONDS)}: "
            f"use a smaller {option} or pass {allow_option}"
        )
    return GridPlan(n_poses, per_pose, estimate)
