"""Frequency response functions from a force or moment at a platform point to its motion there.

For a model ``M x'' + C x' + K x = F`` with ``q = B x`` (``B`` its ``basis``) and a platform point
with ``u = A q`` (:mod:`.tool_point`, robot axes, order :data:`~spm_vib.base.conventions.DIRECTION_NAMES`),
a harmonic load ``L e^{i w t}`` (``L = [m; f]`` at the input point) gives ``u = H(w) L e^{i w t}``:

    receptance   H(w) = A_out B (K - w^2 M + i w C)^-1 B^T A_in^T      (m/N, rad/(N m), ...)
    accelerance  -w^2 H(w)                                              (m/s^2/N, ...)

The input ``about_x`` is a moment about x (N m), ``along_x`` a force along x (N); the output
``about_x`` is the rotation (rad), ``along_x`` the translation of the output point (m). Magnitude
and phase (rad, ``angle(H)``, in ``(-pi, pi]``) are given; frequencies in Hz. The default
frequency axis is log-spaced and refined near each damped natural frequency (:func:`frequency_axis`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..base.conventions import DIRECTION_NAMES
from ..base.errors import InvalidArgumentError, check_choice
from ..base.options import FRF_KINDS, ModelKind
from .model import VibrationModel
from .modes import DampedModes
from .tool_point import platform_point

__all__ = ["FRF_KINDS", "FrequencyResponse", "frequency_axis", "frequency_response"]


@dataclass(frozen=True)
class FrequencyResponse:
    """One FRF.

    Attributes:
        frequency_hz: the frequencies (Hz), ascending.
        values: complex ``H`` (receptance) or ``-w^2 H`` (accelerance) per frequency.
        kind, input, output, model: what it is.
        input_point, output_point: in the platform frame (m).
        unit: of ``values``.
        natural_frequencies_hz, damped_frequencies_hz: of the model.
    """

    frequency_hz: np.ndarray
    values: np.ndarray
    kind: str
    input: str
    output: str
    model: str
    input_point: np.ndarray
    output_point: np.ndarray
    unit: str
    natural_frequencies_hz: np.ndarray
    damped_frequencies_hz: np.ndarray

    @property
    def magnitude(self) -> np.ndarray:
        return np.abs(self.values)

    @property
    def phase(self) -> np.ndarray:
        """Phase (rad) of ``values``."""
        return np.angle(self.values)


def frequency_axis(damped_modes: DampedModes, f_min: float | None = None, f_max: float | None = None, n: int = 400, refine: int = 41) -> np.ndarray:
    """Frequencies (Hz): ``n`` log-spaced points from ``f_min`` (default a tenth of the lowest
    natural frequency) to ``f_max`` (default twice the highest), plus ``refine`` points over
    ``f_d (1 +- 3 zeta)`` around each under-damped mode's damped frequency ``f_d`` (the
    half-power band is ``+- zeta``), and ``f_d`` itself.

    Raises:
        InvalidArgumentError: ``f_min`` or ``f_max`` not positive, or ``f_min >= f_max``.
    """
    natural = damped_modes.omega_n / (2 * np.pi)
    f_min = 0.1 * float(np.min(natural)) if f_min is None else float(f_min)
    f_max = 2.0 * float(np.max(natural)) if f_max is None else float(f_max)
    if not (np.isfinite(f_min) and np.isfinite(f_max) and 0 < f_min < f_max):
        raise InvalidArgumentError(f"the frequency range must satisfy 0 < f_min < f_max (Hz), got {f_min!r} .. {f_max!r}")
    if n < 2:
        raise InvalidArgumentError(f"the number of frequencies must be at least 2, got {n}")
    points = [np.geomspace(f_min, f_max, int(n))]
    for f_d, zeta, over in zip(damped_modes.damped_frequencies_hz, damped_modes.damping_ratio, damped_modes.overdamped):
        if over or not f_min <= f_d <= f_max:
            continue
        band = f_d * (1.0 + 3.0 * min(zeta, 0.3) * np.linspace(-1.0, 1.0, refine))
        points.append(np.append(band[(band >= f_min) & (band <= f_max)], f_d))
    return np.unique(np.concatenate(points))


def _unit(kind: str, direction_in: str, direction_out: str) -> str:
    out = "rad" if direction_out.startswith("about") else "m"
    if kind == "accelerance":
        out += "/s^2"
    return f"{out}/(N m)" if direction_in.startswith("about") else f"{out}/N"


def frequency_response(
    vibration: VibrationModel,
    *,
    input: str = "along_x",
    output: str = "along_x",
    frf_kind: str = "receptance",
    model: ModelKind = "overall",
    frequency_hz: np.ndarray | None = None,
    input_point: np.ndarray | None = None,
    output_point: np.ndarray | None = None,
) -> FrequencyResponse:
    """The FRF of ``vibration.structural(model)`` from ``input`` at ``input_point`` to
    ``output`` at ``output_point`` (platform frame, m; default both the tool point).

    Args:
        input, output: one of :data:`DIRECTION_NAMES`.
        frf_kind: ``"receptance"`` or ``"accelerance"``.
        model: ``"overall"``, ``"ideal"`` or ``"compliant"``.
        frequency_hz: the frequencies (Hz); default :func:`frequency_axis`.

    Raises:
        InvalidArgumentError: an unknown direction, kind or model, bad points or frequencies.
    """
    check_choice("input", input, DIRECTION_NAMES)
    check_choice("output", output, DIRECTION_NAMES)
    check_choice("frf_kind", frf_kind, FRF_KINDS)
    structural = vibration.structural(model)
    damped = structural.damped_modes()
    if frequency_hz is None:
        frequency_hz = frequency_axis(damped)
    frequency_hz = np.asarray(frequency_hz, dtype=float).reshape(-1)
    if frequency_hz.size == 0 or not np.all(np.isfinite(frequency_hz)) or np.any(frequency_hz < 0):
        raise InvalidArgumentError("frequencies must be finite and non-negative (Hz)")
    source, target = platform_point(vibration, input_point), platform_point(vibration, output_point)
    B = structural.basis
    force = B.T @ source.A.T[:, DIRECTION_NAMES.index(input)]
    pick = target.A[DIRECTION_NAMES.index(output)] @ B
    omega = 2 * np.pi * frequency_hz
    values = np.array([pick @ np.linalg.solve(structural.K - w * w * structural.M + 1j * w * structural.C, force) for w in omega])
    if frf_kind == "accelerance":
        values = -(omega**2) * values
    return FrequencyResponse(
        frequency_hz=frequency_hz,
        values=values,
        kind=frf_kind,
        input=input,
        output=output,
        model=model,
        input_point=source.point,
        output_point=target.point,
        unit=_unit(frf_kind, input, output),
        natural_frequencies_hz=structural.modes().frequencies_hz,
        damped_frequencies_hz=damped.damped_frequencies_hz,
    )
