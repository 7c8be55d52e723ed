"""Vibration response index (Eq. 44-55, docs/method.md section 8).

``lam_i = ||row i of Phi||^2`` (platform direction ``i``), ``lam_-j = ||row j of Phi^-1||^2``.
The VRI depends on the mode-shape scaling (declare it) and on the reference point of ``q``
(the platform mass centre). With unit initial conditions (``c1 = c2 = 1``) the ``1/w_j^2`` term
is tiny, so the free-vibration VRI barely depends on stiffness.

Static offsets ``s_j = (Phi^T F_static)_j / K_jj`` (gravity and clearance): Eq. 51 as printed
subtracts ``|s_j|`` (``offset="subtract"``); the bound that is safe for any phase adds it
(``offset="add"``). The paper writes the offset as ``(l_j - G_j)/K_jj`` with its own sign for G;
here ``F_static = G g + J^T diag(k) l`` with both terms as physical generalised forces.

Where natural frequencies repeat (e.g. the symmetric Tricept at home), any basis of the
repeated eigenspace is a valid ``Phi`` and the row norms ``lam_i`` depend on the basis; the modes
fix it by a rule of the coordinates (:func:`~spm_vib.vibration.modes.canonical_repeated_basis`),
so the VRI is reproducible and does not change when the robot is moved or turned.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..base.conventions import DIRECTION_NAMES
from ..base.errors import InvalidArgumentError, SpmVibError, check_choice
from ..base.finite import finite_number, finite_vector, require_finite
from ..base.options import NORMALISATIONS, OFFSET_MODES, Normalisation, Offset
from ..numerics.stacked_linalg import inverses
from .modes import Modes, ModesStack, raised_error
from .response import modal_receptances

__all__ = [
    "MAX_INITIAL_CONDITION",
    "OFFSET_MODES",
    "VriArray",
    "VriOptions",
    "VriStack",
    "forced_vri",
    "free_vri",
    "free_vri_from_shapes",
    "free_vri_stack",
    "named",
]


#: Largest ``c1`` (m or rad) and ``c2`` (m/s or rad/s): far beyond a linear vibration, and far
#: from the overflow of their squares in Eq. 51.
MAX_INITIAL_CONDITION = 1e6


@dataclass(frozen=True)
class VriOptions:
    """The settings of the free-vibration VRI (Eq. 51-52), validated once and passed as one record.

    Attributes:
        c1: size of the initial displacement (m or rad), >= 0.
        c2: size of the initial velocity (m/s or rad/s), >= 0.
        gravity, clearance: include their static offsets.
        offset: ``"subtract"`` (Eq. 51 as printed) or ``"add"`` (the bound safe for any phase).
        normalisation: of the mode shapes the index is computed with, ``"unit"`` or ``"mass"``.
    """

    c1: float = 1.0
    c2: float = 1.0
    gravity: bool = True
    clearance: bool = True
    offset: Offset = "subtract"
    normalisation: Normalisation = "unit"

    def __post_init__(self) -> None:
        object.__setattr__(self, "c1", finite_number("c1 (initial displacement size)", self.c1, "m or rad", minimum=0.0, maximum=MAX_INITIAL_CONDITION))
        object.__setattr__(self, "c2", finite_number("c2 (initial velocity size)", self.c2, "m/s or rad/s", minimum=0.0, maximum=MAX_INITIAL_CONDITION))
        for name in ("gravity", "clearance"):
            if not isinstance(getattr(self, name), (bool, np.bool_)):
                raise InvalidArgumentError(f"{name} must be True or False (include its static offset), got {getattr(self, name)!r}")
            object.__setattr__(self, name, bool(getattr(self, name)))
        check_choice("offset", self.offset, OFFSET_MODES)
        check_choice("normalisation", self.normalisation, NORMALISATIONS)


class VriArray(np.ndarray):
    """VRI values per platform direction, the last axis in :data:`~spm_vib.base.conventions.DIRECTION_NAMES`
    order: shape (6,) at one pose, (N, 6) over a sweep's poses (dimensionless: Eq. 51-55).

    An array in every respect, whose directions also index it by name: ``vri["along_z"]`` is
    the value at one pose and the column of a sweep; :meth:`keys`, :meth:`values`,
    :meth:`items` and :meth:`as_dict` read it as a mapping of direction to value (``dict(vri)``
    works too). Iterating it iterates the array, as for any array.
    """

    directions: tuple[str, ...] = DIRECTION_NAMES

    def __new__(cls, values: Any) -> VriArray:
        array = np.asarray(values, dtype=float)
        if array.shape[-1:] != (len(DIRECTION_NAMES),):
            raise InvalidArgumentError(f"a VRI has {len(DIRECTION_NAMES)} directions on its last axis, got shape {array.shape}")
        return array.view(cls)

    def __getitem__(self, key: Any) -> Any:
        if isinstance(key, str):
            check_choice("direction", key, DIRECTION_NAMES)
            column = np.asarray(self)[..., DIRECTION_NAMES.index(key)]
            return float(column) if column.ndim == 0 else column
        return super().__getitem__(key)

    def keys(self) -> tuple[str, ...]:
        """The directions, in order."""
        return DIRECTION_NAMES

    def values(self) -> list[Any]:
        """The values in direction order: floats at one pose, columns over a sweep."""
        return [self[name] for name in DIRECTION_NAMES]

    def items(self) -> list[tuple[str, Any]]:
        """``(direction, value)`` pairs: floats at one pose, columns over a sweep."""
        return [(name, self[name]) for name in DIRECTION_NAMES]

    def as_dict(self) -> dict[str, Any]:
        """The values keyed by direction (floats at one pose; plain arrays over a sweep)."""
        return dict(self.items())


def named(values: np.ndarray) -> VriArray:
    """The six per-direction values as a :class:`VriArray`."""
    return VriArray(values)


def _direction_weights(platform_shapes: np.ndarray) -> np.ndarray:
    """``lam_i = ||row i of basis @ Phi||^2`` per platform direction (Eq. 46), for one pose or a stack."""
    return np.sum(platform_shapes**2, axis=-1)


def _static_offsets(shapes: np.ndarray, modal_stiffness: np.ndarray, static_force: np.ndarray | None) -> np.ndarray:
    """``|s_j| = |(Phi^T F_static)_j / K_jj|`` (Eq. 51) in modal coordinates, for one pose or a stack."""
    if static_force is None:
        return np.zeros(modal_stiffness.shape)
    return np.abs(np.einsum("...ij,...i->...j", shapes, static_force) / modal_stiffness)


def free_vri_from_shapes(
    platform_shapes: np.ndarray,
    shapes: np.ndarray,
    omega: np.ndarray,
    static_offsets: np.ndarray,
    c1: float,
    c2: float,
    offset: Offset,
) -> np.ndarray:
    """Eq. 51 on arrays, for one pose or a stack of poses (leading axes).

    Args:
        platform_shapes: ``basis @ Phi`` (..., 6, n); shapes: ``Phi`` (..., n, n).
        omega: natural frequencies (..., n), rad/s.
        static_offsets: ``|s_j|`` (..., n), in modal coordinates.
    """
    lam = _direction_weights(platform_shapes)
    n = shapes.shape[-1]
    inverse, invertible = inverses(shapes.reshape(-1, n, n))
    inverse[~invertible] = np.nan  # no modal basis: the pose's VRI is not finite, and reported so
    lam_inv = np.sum(inverse.reshape(shapes.shape) ** 2, axis=-1)
    dynamic = np.sqrt(c1**2 * lam_inv + c2**2 * lam_inv / omega**2)
    terms = dynamic - static_offsets if offset == "subtract" else dynamic + static_offsets
    return np.sqrt(lam * np.sum(terms**2, axis=-1, keepdims=True))


_STATIC_SOURCE = "gravity (m/s^2) times the masses, and the clearances times the stiffness"


def _check_static(static_force: np.ndarray | None) -> None:
    if static_force is not None:
        require_finite("the static force", static_force, _STATIC_SOURCE)


@dataclass(frozen=True)
class VriStack:
    """The free-vibration VRI of a stack of ``N`` poses (Eq. 51-52).

    Attributes:
        values: (N, 6), per platform direction (the units of ``q``: m, rad); NaN for a failed pose.
        failures: per pose, ``None`` or the error (not raised) that :func:`free_vri` raises for
            that pose alone, or the pose's failure of the modes.
    """

    values: np.ndarray
    failures: tuple[SpmVibError | None, ...]

    def pose(self, index: int) -> np.ndarray:
        """The six values of pose ``index``.

        Raises:
            SpmVibError: the pose's failure (see :attr:`failures`).
        """
        failure = self.failures[index]
        if failure is not None:
            raise failure.with_traceback(None)
        return self.values[index]


def free_vri_stack(modes: ModesStack, basis: np.ndarray, static_force: np.ndarray | None = None, options: VriOptions | None = None) -> VriStack:
    """Local free-vibration VRI per platform direction (Eq. 51-52) for each of ``N`` poses.

    Args:
        modes: of the ``N`` poses, in the normalisation of ``options`` (the caller solves them so).
        basis: 6 x n (or N x 6 x n) map from the model's coordinates to the platform's ``q``.
        static_force: gravity and clearance generalised force (N, n; N m, N) as ``options`` asks, or ``None``.
        options: ``c1``, ``c2`` and ``offset`` (default :class:`VriOptions`).

    Returns:
        the values and, per pose, the failure of its modes, else a
        :class:`~spm_vib.base.errors.NonFiniteResultError` for a non-finite static force or VRI.
    """
    options = options or VriOptions()
    failures = list(modes.failures)
    if static_force is not None:
        static_force = np.asarray(static_force, dtype=float)
        for i in np.flatnonzero(~np.all(np.isfinite(static_force), axis=1)):
            failures[i] = failures[i] or raised_error(_check_static, static_force[i])
    with np.errstate(over="ignore", invalid="ignore"):  # a non-finite value is a failure of its pose, reported below
        offsets = _static_offsets(modes.shapes, modes.modal_stiffness, static_force)
        values = free_vri_from_shapes(basis @ modes.shapes, modes.shapes, modes.omega, offsets, options.c1, options.c2, options.offset)
    inputs = f"c1={options.c1:g}, c2={options.c2:g} and the static force (gravity, clearance)"
    for i in np.flatnonzero(~np.all(np.isfinite(values), axis=1)):
        failures[i] = failures[i] or raised_error(require_finite, "the free-vibration VRI", values[i], inputs)
    values[[failure is not None for failure in failures]] = np.nan
    return VriStack(values=values, failures=tuple(failures))


def free_vri(modes: Modes, basis: np.ndarray, static_force: np.ndarray | None = None, options: VriOptions | None = None) -> np.ndarray:
    """Local free-vibration VRI per platform direction (Eq. 51-52): :func:`free_vri_stack` of a stack of one.

    Args:
        modes: in the normalisation of ``options`` (the caller solves them so).
        basis: 6 x n map from the model's coordinates to the platform's ``q``.
        static_force: gravity and clearance generalised force (N m, N) as ``options`` asks, or ``None``.
        options: ``c1``, ``c2`` and ``offset`` (default :class:`VriOptions`).

    Returns:
        the six values (the units of ``q``: m, rad).

    Raises:
        NonFiniteResultError: the static force or the VRI not finite.
    """
    static = None if static_force is None else np.asarray(static_force, dtype=float)[None]
    return free_vri_stack(ModesStack.of([modes]), basis, static, options).pose(0)


def forced_vri(
    modes: Modes,
    basis: np.ndarray,
    amplitude: np.ndarray,
    frequency: float,
    static_force: np.ndarray | None = None,
) -> np.ndarray:
    """Local forced-vibration VRI per platform direction (Eq. 53-54, without the extraction's
    dimensionally inconsistent ``M_ii`` factor).

    Args:
        amplitude: generalised force amplitude in the model's coordinates (N m, N).
        frequency: excitation ``Omega`` (rad/s).

    Raises:
        ResonanceError: ``Omega`` equal to a natural frequency (Eq. 54 has no damping).
    """
    amplitude = finite_vector("amplitude", amplitude, modes.omega.size, "N m, N")
    _check_static(static_force)
    lam = _direction_weights(basis @ modes.shapes)
    receptances = np.real(modal_receptances(modes, frequency, damped=False))
    terms = np.abs(modes.shapes.T @ amplitude * receptances) + _static_offsets(modes.shapes, modes.modal_stiffness, static_force)
    values = np.sqrt(lam * np.sum(terms**2))
    require_finite("the forced-vibration VRI", values, f"the amplitude (largest |F| {np.max(np.abs(amplitude)):g}) at {float(frequency):g} rad/s")
    return values
