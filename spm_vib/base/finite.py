"""Finite-number checks for API arguments and computed results.

Arguments (:func:`finite_number`, :func:`finite_vector`) are checked where they enter, with an
:class:`~spm_vib.base.errors.InvalidArgumentError` naming the argument; results
(:func:`require_finite`) are checked before they are returned, with a
:class:`~spm_vib.base.errors.NonFiniteResultError` naming the result and the inputs that produced
it. No NaN or infinity leaves spm_vib as if it were a number (a sweep's failed poses keep NaN
by design, with their reason).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .errors import InvalidArgumentError, NonFiniteResultError, shown

__all__ = ["finite_number", "finite_vector", "require_finite"]


def _short(value: Any) -> str:
    text = shown(value)
    return text if len(text) <= 80 else text[:77] + "..."


def finite_number(name: str, value: Any, unit: str = "", minimum: float | None = None, maximum: float | None = None) -> float:
    """``value`` as a finite float within ``[minimum, maximum]`` (either bound optional).

    Args:
        name: the argument's name, for the message; unit: its unit (e.g. ``"rad/s"``).

    Raises:
        InvalidArgumentError: not a real number, not finite, or out of the bounds.
    """
    unit_text = f" ({unit})" if unit else ""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise InvalidArgumentError(f"{name} must be a finite number{unit_text}, got {_short(value)}")
    try:
        number = float(value)
    except OverflowError:
        number = math.inf
    if not math.isfinite(number):
        raise InvalidArgumentError(f"{name} must be a finite number{unit_text}, got {_short(value)}")
    if minimum is not None and number < minimum:
        raise InvalidArgumentError(f"{name} must be >= {minimum:g}{unit_text}, got {number:g}")
    if maximum is not None and number > maximum:
        raise InvalidArgumentError(f"{name} must be <= {maximum:g}{unit_text}, got {number:g}")
    return number


def finite_vector(name: str, value: Any, size: int, unit: str = "", bound: float | None = None) -> np.ndarray:
    """``value`` as ``size`` finite floats, each of magnitude at most ``bound`` (if given).

    Raises:
        InvalidArgumentError: wrong size, not numbers, not finite, or beyond ``bound``.
    """
    unit_text = f" ({unit})" if unit else ""
    try:
        vector = np.asarray(value, dtype=float).reshape(-1)
    except (TypeError, ValueError, OverflowError):
        raise InvalidArgumentError(f"{name} must be {size} finite numbers{unit_text}, got {_short(value)}") from None
    if vector.shape != (size,) or not np.all(np.isfinite(vector)):
        raise InvalidArgumentError(f"{name} must be {size} finite numbers{unit_text}, got {_short(value)}")
    if bound is not None and np.max(np.abs(vector)) > bound:
        raise InvalidArgumentError(f"{name} must have entries of magnitude at most {bound:g}{unit_text}, got {np.max(np.abs(vector)):g}")
    return vector


def require_finite(what: str, values: Any, inputs: str) -> None:
    """Raise :class:`NonFiniteResultError` unless every entry of ``values`` is finite.

    Args:
        what: the result (e.g. ``"the damped modes"``).
        inputs: the inputs that produced it, named for the user (e.g. ``"the damping matrix C"``).
    """
    array = np.asarray(values)
    if array.dtype.kind in "fc" and not np.all(np.isfinite(array)):
        bad = int(np.size(array) - np.count_nonzero(np.isfinite(array)))
        raise NonFiniteResultError(f"{what}: {bad} of {array.size} values are not finite; they come from {inputs}")
