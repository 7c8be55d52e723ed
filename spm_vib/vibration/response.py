"""Time responses of ``M x'' + C x' + K x = F_static + F cos(Omega t)`` (Eq. 42-43).

Modal superposition treats each mode as a single-DOF oscillator ``(M_ii, C_ii, K_ii)``: it is
exact when ``Phi^T C Phi`` is diagonal (proportional damping) and an approximation otherwise
(``Modes.damping_coupling`` says how far). Each oscillator is solved exactly whether it is
under-, critically or over-damped (where Eq. 42's square root goes imaginary), so no NaN
arises. :func:`integrate_response` integrates the full matrix equation with scipy as a check.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from ..base.errors import InvalidArgumentError, ModelError, ResonanceError
from ..base.finite import finite_number, require_finite
from .modes import Modes

__all__ = ["ModalResponse", "forced_steady_state", "free_response", "integrate_response", "modal_receptances", "oscillator_free_response"]

_CRITICAL_BAND = 1e-9
#: Largest excitation frequency accepted (rad/s): its square must stay far inside the float range.
MAX_FREQUENCY = 1e12


def oscillator_free_response(m: float, c: float, k: float, x0: float, v0: float, t: np.ndarray) -> np.ndarray:
    """Exact free response of ``m x'' + c x' + k x = 0`` (Eq. 42 for ``c^2 < 4 m k``)."""
    t = np.asarray(t, dtype=float)
    sigma = c / (2.0 * m)
    discriminant = 4.0 * m * k - c * c
    if discriminant > _CRITICAL_BAND * 4.0 * m * k:  # under-damped: Eq. 42
        omega_d = np.sqrt(discriminant) / (2.0 * m)
        amplitude = np.hypot(x0, (2.0 * m * v0 + c * x0) / np.sqrt(discriminant))
        phase = np.arctan2(2.0 * m * v0 + c * x0, x0 * np.sqrt(discriminant))
        return np.exp(-sigma * t) * amplitude * np.cos(omega_d * t - phase)
    if discriminant < -_CRITICAL_BAND * 4.0 * m * k:  # over-damped: two decaying exponentials
        root = np.sqrt(-discriminant) / (2.0 * m)
        slow, fast = -sigma + root, -sigma - root  # both negative; no cosh/sinh overflow
        a_slow = (v0 - fast * x0) / (slow - fast)
        return a_slow * np.exp(slow * t) + (x0 - a_slow) * np.exp(fast * t)
    return np.exp(-sigma * t) * (x0 + (v0 + sigma * x0) * t)  # critically damped


@dataclass(frozen=True)
class ModalResponse:
    """A response sampled at ``time`` (s).

    Attributes:
        modal: modal coordinates ``p`` (n_modes x n_times), in the scaling of ``Phi``.
        coordinates: ``x = x_static + Phi p`` (n x n_times), the model's coordinates.
        static: the static offset ``K^-1 F_static``.
    """

    time: np.ndarray
    modal: np.ndarray
    coordinates: np.ndarray
    static: np.ndarray


def _static_modal(modes: Modes, static_force: np.ndarray | None) -> np.ndarray:
    if static_force is None:
        return np.zeros(modes.omega.size)
    return modes.shapes.T @ static_force / modes.modal_stiffness


def free_response(
    modes: Modes,
    t: np.ndarray,
    x0: np.ndarray,
    v0: np.ndarray | None = None,
    static_force: np.ndarray | None = None,
) -> ModalResponse:
    """Free vibration from ``x(0) = x0``, ``x'(0) = v0`` about the static equilibrium under
    ``static_force`` (gravity, clearance), by modal superposition (Eq. 42, ``p_0 = Phi^-1 x_0``)."""
    t = _times(t)
    Phi = modes.shapes
    if static_force is not None:
        require_finite("the static force", static_force, "gravity (m/s^2) times the masses, and the clearances times the stiffness")
    static_modal = _static_modal(modes, static_force)
    n = modes.omega.size
    p0 = np.linalg.solve(Phi, _vector("x0", x0, n)) - static_modal
    pdot0 = np.linalg.solve(Phi, _vector("v0", v0, n))
    modal = np.array(
        [oscillator_free_response(m, c, k, a, b, t) for m, c, k, a, b in zip(modes.modal_mass, modes.modal_damping, modes.modal_stiffness, p0, pdot0)]
    )
    result = ModalResponse(t, modal + static_modal[:, None], Phi @ (modal + static_modal[:, None]), Phi @ static_modal)
    require_finite("the free response", result.coordinates, "the initial state x0, v0 and the static force (gravity, clearance)")
    return result


def _times(t: np.ndarray) -> np.ndarray:
    """Sample times (s) as a finite float array."""
    try:
        times = np.asarray(t, dtype=float)
    except (TypeError, ValueError):
        raise InvalidArgumentError("t must be an array of sample times (s)") from None
    if not np.all(np.isfinite(times)):
        raise InvalidArgumentError("t (sample times, s) must be finite")
    return times


def modal_receptances(modes: Modes, frequency: float, damped: bool = True) -> np.ndarray:
    """``1 / (K_ii - M_ii W^2 + i C_ii W)`` per mode (``damped=False``: without ``C_ii``, as
    Eq. 54 has it), for an excitation ``W`` (rad/s).

    Raises:
        ResonanceError: the denominator vanishes (``W`` at the natural frequency of a mode
            that has no damping in this expression).
    """
    frequency = finite_number("frequency", frequency, "rad/s", minimum=-MAX_FREQUENCY, maximum=MAX_FREQUENCY)
    denominator = modes.modal_stiffness - modes.modal_mass * frequency**2 + (1j * modes.modal_damping * frequency if damped else 0.0)
    resonant = np.abs(denominator) <= 1e-12 * modes.modal_stiffness
    if np.any(resonant):
        i = int(np.argmax(resonant))
        raise ResonanceError(
            f"excitation at {frequency:.6g} rad/s ({frequency / (2 * np.pi):.6g} Hz) is at the resonance of mode {i + 1} "
            f"({modes.omega[i]:.6g} rad/s){'' if damped else ' in the undamped Eq. 54'}: the amplitude is unbounded"
        )
    return 1.0 / denominator


def _vector(name: str, value: np.ndarray | None, size: int) -> np.ndarray:
    """``value`` as a finite float vector of ``size`` (zeros for ``None``)."""
    if value is None:
        return np.zeros(size)
    try:
        vector = np.asarray(value, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise InvalidArgumentError(f"{name} must be {size} numbers, got {value!r}") from None
    if vector.shape != (size,) or not np.all(np.isfinite(vector)):
        raise InvalidArgumentError(f"{name} must be {size} finite numbers, got {value!r}")
    return vector


def forced_steady_state(
    modes: Modes,
    t: np.ndarray,
    amplitude: np.ndarray,
    frequency: float,
    static_force: np.ndarray | None = None,
) -> ModalResponse:
    """Steady response to ``amplitude cos(frequency t)`` plus a static force (Eq. 43).

    Mode ``i`` moves as ``|F_i| / sqrt((K_ii - M_ii W^2)^2 + (C_ii W)^2) cos(W t - theta_i)``,
    ``theta_i = atan2(C_ii W, K_ii - M_ii W^2)``, about ``(Phi^T F_static)_i / K_ii``. (The
    extraction's extra ``M_ii`` factor in the numerator is not dimensionally consistent.)

    Args:
        amplitude: generalised force amplitude in the model's coordinates (N m, N).
        frequency: excitation ``Omega`` (rad/s).

    Raises:
        ResonanceError: ``Omega`` at the natural frequency of an undamped mode.
    """
    t = _times(t)
    if static_force is not None:
        require_finite("the static force", static_force, "gravity (m/s^2) times the masses, and the clearances times the stiffness")
    gains = modal_receptances(modes, frequency)
    modal_force = modes.shapes.T @ _vector("amplitude", amplitude, modes.omega.size)
    static_modal = _static_modal(modes, static_force)
    modal = np.real((gains * modal_force)[:, None] * np.exp(1j * frequency * t)[None, :]) + static_modal[:, None]
    result = ModalResponse(t, modal, modes.shapes @ modal, modes.shapes @ static_modal)
    require_finite("the forced response", result.coordinates, f"the amplitude at {float(frequency):g} rad/s and the static force (gravity, clearance)")
    return result


def integrate_response(
    M: np.ndarray,
    C: np.ndarray,
    K: np.ndarray,
    t: np.ndarray,
    x0: np.ndarray,
    v0: np.ndarray | None = None,
    static_force: np.ndarray | None = None,
    amplitude: np.ndarray | None = None,
    frequency: float = 0.0,
    rtol: float = 1e-10,
) -> np.ndarray:
    """Direct time integration (scipy DOP853) of the matrix equation; returns ``x`` (n x n_times)."""
    n = M.shape[0]
    M_inv = np.linalg.inv(M)
    static = _vector("static_force", static_force, n)
    harmonic = _vector("amplitude", amplitude, n)

    def rhs(time: float, state: np.ndarray) -> np.ndarray:
        x, v = state[:n], state[n:]
        force = static + harmonic * np.cos(frequency * time) - C @ v - K @ x
        return np.concatenate([v, M_inv @ force])

    state0 = np.concatenate([_vector("x0", x0, n), _vector("v0", v0, n)])
    # Absolute tolerance from the motion's size: the initial state or the static and dynamic
    # deflections, whichever is largest (a start from rest has no size of its own).
    deflection = np.abs(np.linalg.solve(K, static)).max() + np.abs(np.linalg.solve(K, harmonic)).max()
    scale = max(np.abs(state0).max(), deflection, np.finfo(float).tiny / rtol)
    solution = solve_ivp(rhs, (t[0], t[-1]), state0, t_eval=t, method="DOP853", rtol=rtol, atol=rtol * scale * 1e-3)
    if not solution.success:
        raise ModelError(f"time integration failed: {solution.message}")
    return solution.y[:n]
