"""Equivalent stiffness, damping and clearance of members in series or in parallel (Eq. 28-29, 35-36)."""

from __future__ import annotations

from collections.abc import Sequence

from ..base.errors import InvalidArgumentError

__all__ = ["parallel_clearance", "parallel_damping", "parallel_stiffness", "series_clearance", "series_damping", "series_stiffness"]


def _positive(values: Sequence[float], what: str) -> list[float]:
    values = [float(v) for v in values]
    if not values or any(not v > 0.0 for v in values):
        raise InvalidArgumentError(f"{what} must be a non-empty list of positive numbers, got {values}")
    return values


def series_stiffness(stiffnesses: Sequence[float]) -> float:
    """``1/k = sum 1/k_j`` (N/m or N m/rad)."""
    return 1.0 / sum(1.0 / k for k in _positive(stiffnesses, "stiffnesses"))


def parallel_stiffness(stiffnesses: Sequence[float]) -> float:
    """``k = sum k_j``."""
    return sum(_positive(stiffnesses, "stiffnesses"))


def series_damping(dampings: Sequence[float]) -> float:
    """``1/c = sum 1/c_j`` (N s/m or N m s/rad)."""
    return 1.0 / sum(1.0 / c for c in _positive(dampings, "dampings"))


def parallel_damping(dampings: Sequence[float]) -> float:
    """``c = sum c_j``."""
    return sum(_positive(dampings, "dampings"))


def _gaps(gaps: Sequence[float]) -> list[float]:
    gaps = [float(g) for g in gaps]
    if not gaps or any(not g >= 0.0 for g in gaps):
        raise InvalidArgumentError(f"gaps must be a non-empty list of non-negative numbers, got {gaps}")
    return gaps


def series_clearance(gaps: Sequence[float]) -> float:
    """Gaps of members in series add (m or rad)."""
    return sum(_gaps(gaps))


def parallel_clearance(gaps: Sequence[float]) -> float:
    """Members in parallel close at the smallest gap (m or rad)."""
    return min(_gaps(gaps))
