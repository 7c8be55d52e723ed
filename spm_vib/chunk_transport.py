"""How a chunk of a sweep's targets travels to a worker process (a local pool's or a cluster's).

A worker must evaluate exactly what this process would: every target that is a pose there is the
same pose, and every target that fails there fails with the same words. A chunk of Poses travels
as one (N, 6) array; any other chunk target by target, as :func:`sendable` makes it. Nothing a
user may pass as a target can then fail to pickle (a lock, a lambda, a mapping proxy) or to
unpickle in the worker (a class defined in a script that a spawned worker does not import).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from functools import cache
from itertools import chain
from typing import Any

import numpy as np

from .pose import Pose, poses_from_vectors

__all__ = ["ChunkTargets", "sendable"]


class ChunkTargets(list):
    """A chunk's targets on their way to a worker. Poses pickle as one (N, 6) array rather than N
    objects: a pickled Pose costs 3.4 us to restore, 8 % of a Gough-Stewart pose's work, where
    :func:`~spm_vib.pose.poses_from_vectors` restores a chunk's at about 1 us each. Any other
    chunk pickles as the list of its :func:`sendable` targets. Restored, it is a plain list."""

    def __reduce__(self) -> tuple[Callable[..., list], tuple[Any, ...]]:
        if self and all(type(target) is Pose for target in self):
            return poses_from_vectors, (np.concatenate([[target.position for target in self], [target.rpy for target in self]], axis=1),)
        if _plain_dicts(self):
            return list, (list(self),)
        return list, ([sendable(target) for target in self],)


def _plain_dicts(targets: list) -> bool:
    """Whether every target is a dict of ``str`` to ``float`` or ``int``, which travel as they
    are (checked with whole-chunk set operations: 0.1 us a target, not 1)."""
    if set(map(type, targets)) != {dict}:
        return False
    return set(map(type, chain.from_iterable(targets))) == {str} and set(map(type, chain.from_iterable(map(dict.values, targets)))) <= {float, int}


def sendable(target: Any) -> Any:
    """``target`` in a form that pickles and unpickles anywhere and that the assembly
    (:func:`spm_vib.assembly.check_targets`) and a sweep's record of the requested coordinates
    read as they read ``target``:

    - a Pose as itself;
    - a mapping as a dict of its items, any value that is not a real number (which the assembly
      rejects, quoting its repr) as a :class:`_Value` with that repr and its ``float``;
    - anything else (rejected for its type, with a hint for a list, tuple or array) as an empty
      object of a class with the same name, a list if ``target`` was a sequence of numbers.
    """
    if isinstance(target, Pose):
        return target
    if type(target) is dict and all(type(key) is str and _is_real(value) for key, value in target.items()):
        return target  # the usual mapping, as it is
    if isinstance(target, Mapping):
        return {key if type(key) is str else str(key): value if _is_real(value) else _Value(value) for key, value in target.items()}
    return _stand_in_class(type(target).__name__, isinstance(target, (list, tuple, np.ndarray)))()


def _is_real(value: object) -> bool:
    """A value the assembly may take as a coordinate (or rejects for being a bool), sent as it is."""
    return isinstance(value, (int, float, np.floating, np.integer))


class _Value:
    """A mapping's value that is no coordinate: what the assembly's message shows of it (its
    repr) and what a sweep records of it (its ``float``, or NaN)."""

    def __init__(self, value: object) -> None:
        self._repr = repr(value)
        try:
            self._float: float | None = float(value)
        except (TypeError, ValueError, OverflowError):
            self._float = None

    def __repr__(self) -> str:
        return self._repr

    def __float__(self) -> float:
        if self._float is None:
            raise TypeError(f"{self._repr} is not a number")
        return self._float


class _StandIn:
    """A target that is neither a Pose nor a mapping, as the worker needs it: its type's name."""

    def __reduce__(self) -> tuple[Callable[..., Any], tuple[Any, ...]]:
        kind = type(self)
        return _stand_in, (kind.__name__, issubclass(kind, list))


def _stand_in(name: str, sequence: bool) -> _StandIn:
    return _stand_in_class(name, sequence)()


@cache
def _stand_in_class(name: str, sequence: bool) -> type:
    return type(name, (_StandIn, list) if sequence else (_StandIn,), {"__slots__": ()} if not sequence else {})
