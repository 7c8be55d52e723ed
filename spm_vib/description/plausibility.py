"""Physical plausibility of a spec's numbers: ranges a real robot's wrenches lie in.

A number can be finite and of the right sign yet make the model meaningless: a stiffness of
1e300 N/m overflows ``K``, one of 1e-300 makes every motion look stiffness-free (and the pose
look singular), a clearance of 1e300 m puts the static offset far beyond the robot. These checks
run at the boundary, so the error names the file and the field instead of blaming a pose.

Limits (SI units; forces N/m, N s/m, m; torques N m/rad, N m s/rad, rad):

- stiffness in [:data:`MIN_STIFFNESS`, :data:`MAX_STIFFNESS`], and the stiffest wrench at most
  :data:`MAX_STIFFNESS_SPREAD` times the softest (beyond that ``K``'s eigenvalues drown in
  round-off);
- damping in [0, :data:`MAX_DAMPING`] and ``damping / stiffness`` at most
  :data:`MAX_DAMPING_TIME` s (the time constant of the wrench's spring-damper pair);
- clearance of a force at most :data:`MAX_CLEARANCE_FRACTION` of the robot's size (m), of a
  torque at most :data:`MAX_ANGULAR_CLEARANCE` rad.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

from ..base.errors import ImplausibleValueError

__all__ = [
    "MAX_ANGULAR_CLEARANCE",
    "MAX_CLEARANCE_FRACTION",
    "MAX_DAMPING",
    "MAX_DAMPING_TIME",
    "MAX_STIFFNESS",
    "MAX_STIFFNESS_SPREAD",
    "MIN_STIFFNESS",
    "WrenchNumbers",
    "check_clearances",
    "check_wrench_numbers",
]

MIN_STIFFNESS = 1e-3
MAX_STIFFNESS = 1e15
MAX_STIFFNESS_SPREAD = 1e10
MAX_DAMPING = 1e15
MAX_DAMPING_TIME = 10.0
MAX_CLEARANCE_FRACTION = 0.05
MAX_ANGULAR_CLEARANCE = 0.1


class WrenchNumbers(Protocol):
    """What these checks read of a wrench (a :class:`~spm_vib.description.spec.WrenchSpec` has it)."""

    @property
    def name(self) -> str: ...
    @property
    def type(self) -> str: ...  # "force", "torque" or a joint wrench
    @property
    def stiffness(self) -> float: ...
    @property
    def damping(self) -> float: ...
    @property
    def clearance(self) -> float: ...


def _units(wrench: WrenchNumbers) -> tuple[str, str]:
    """(stiffness unit, damping unit) of a wrench."""
    if wrench.type == "torque":
        return "N m/rad", "N m s/rad"
    if wrench.type == "force":
        return "N/m", "N s/m"
    return "joint units", "joint units"


def check_wrench_numbers(source: str, wrenches: Sequence[WrenchNumbers]) -> None:
    """Stiffness and damping of every wrench within the module's ranges.

    Raises:
        ImplausibleValueError: naming ``source`` and ``wrenches[i].stiffness`` (or damping).
    """
    for i, w in enumerate(wrenches):
        k_unit, c_unit = _units(w)
        if not MIN_STIFFNESS <= w.stiffness <= MAX_STIFFNESS:
            raise ImplausibleValueError(
                source,
                f"wrenches[{i}].stiffness",
                f"{w.stiffness:g} {k_unit} (wrench {w.name!r}) is outside the sane range {MIN_STIFFNESS:g} .. {MAX_STIFFNESS:g}",
            )
        if w.damping > MAX_DAMPING:
            raise ImplausibleValueError(source, f"wrenches[{i}].damping", f"{w.damping:g} {c_unit} (wrench {w.name!r}) exceeds the sane limit {MAX_DAMPING:g}")
        if w.damping > MAX_DAMPING_TIME * w.stiffness:
            raise ImplausibleValueError(
                source,
                f"wrenches[{i}].damping",
                f"{w.damping:g} {c_unit} is {w.damping / w.stiffness:.3g} s times the stiffness {w.stiffness:g} {k_unit} "
                f"(wrench {w.name!r}); damping / stiffness may be at most {MAX_DAMPING_TIME:g} s",
            )
    if wrenches:
        softest = min(range(len(wrenches)), key=lambda i: wrenches[i].stiffness)
        stiffest = max(range(len(wrenches)), key=lambda i: wrenches[i].stiffness)
        ratio = wrenches[stiffest].stiffness / wrenches[softest].stiffness
        if ratio > MAX_STIFFNESS_SPREAD:
            raise ImplausibleValueError(
                source,
                f"wrenches[{stiffest}].stiffness",
                f"{wrenches[stiffest].stiffness:g} is {ratio:.3g} times wrenches[{softest}].stiffness {wrenches[softest].stiffness:g}; "
                f"the stiffest wrench may be at most {MAX_STIFFNESS_SPREAD:g} times the softest",
            )


def check_clearances(source: str, wrenches: Sequence[WrenchNumbers], robot_size: float) -> None:
    """Every clearance small against the robot: forces at most
    :data:`MAX_CLEARANCE_FRACTION` x ``robot_size`` (m), torques at most
    :data:`MAX_ANGULAR_CLEARANCE` rad.

    Args:
        robot_size: a length of the robot (m), e.g. :func:`spm_vib.description.urdf_check.tree_extent`.

    Raises:
        ImplausibleValueError: naming ``source`` and ``wrenches[i].clearance``.
    """
    for i, w in enumerate(wrenches):
        if w.type == "torque":
            limit, unit, what = MAX_ANGULAR_CLEARANCE, "rad", f"{MAX_ANGULAR_CLEARANCE:g} rad"
        elif w.type == "force":
            limit, unit = MAX_CLEARANCE_FRACTION * robot_size, "m"
            what = f"{MAX_CLEARANCE_FRACTION:g} x the robot's size {robot_size:.3g} m = {limit:.3g} m"
        else:
            limit, unit, what = MAX_ANGULAR_CLEARANCE, "joint units", f"{MAX_ANGULAR_CLEARANCE:g}"
        if w.clearance > limit:
            raise ImplausibleValueError(source, f"wrenches[{i}].clearance", f"{w.clearance:g} {unit} (wrench {w.name!r}) is not small: at most {what}")
