"""How a sweep's robot and targets travel to a worker process (a local pool's or a cluster's).

A worker must evaluate exactly what this process would. The robot goes as a
:class:`RobotTicket`, which a worker turns into the robot once and then reuses for every later
task (a forked worker takes the very robot the sweep shared, its tables built). A chunk of
targets goes as a :class:`ChunkTargets`: Poses as one (N, 6) array, anything else target by
target as :func:`sendable` makes it, so that every target that is a pose here is the same pose
there and every target that fails here fails there with the same words, and nothing a user may
pass as a target fails to pickle (a lock, a lambda) or to unpickle (a class defined in a script
that a spawned worker does not import).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import cache
from itertools import chain
from typing import Any

import numpy as np

from ..base.errors import shown
from ..base.pose import Pose, poses_from_vectors
from ..description.mechanism import Mechanism, rebuilt_mechanism
from ..description.spec import RobotSpec

__all__ = ["ChunkTargets", "RobotTicket", "sendable", "share_with_forked_workers"]

#: Robots this process took from tickets (or shared with the workers it forks), by the
#: fingerprint each was built with (:func:`~spm_vib.description.mechanism.robot_fingerprint`):
#: a worker that receives the same robot with every task builds it once.
_KNOWN: dict[bytes, Mechanism] = {}
_KNOWN_MAX = 8


def _remember(key: bytes, mechanism: Mechanism) -> None:
    if len(_KNOWN) >= _KNOWN_MAX:
        _KNOWN.pop(next(iter(_KNOWN)))
    _KNOWN[key] = mechanism


def share_with_forked_workers(mechanism: Mechanism) -> None:
    """Let worker processes forked from this one after the call take ``mechanism`` itself (its
    Pinocchio model and every table already built for it) for its tickets, rather than build it
    again from its URDF. Only a forked worker gains (Linux's default start method up to Python
    3.13); nothing else changes: a robot pickled or copied is still a new one, here and there."""
    _remember(mechanism._built_fingerprint, mechanism)


@dataclass(frozen=True)
class RobotTicket:
    """A sweep's robot on its way to a worker: its spec, URDF and cached home, the fingerprint it
    was built with (a sweep's robot is unedited, so this names it), and, in this process only,
    the robot itself (a client running tasks in this process, a thread pool say, gets the very
    robot)."""

    spec: RobotSpec
    urdf_xml: str
    urdf_source: str
    home: Any
    fingerprint: bytes
    here: Mechanism | None = field(default=None, compare=False)

    @classmethod
    def of(cls, mechanism: Mechanism) -> RobotTicket:
        return cls(mechanism.spec, mechanism.urdf_xml, mechanism._urdf_source, mechanism._home, mechanism._built_fingerprint, mechanism)

    def __reduce__(self) -> tuple[Callable[..., RobotTicket], tuple[Any, ...]]:
        return RobotTicket, (self.spec, self.urdf_xml, self.urdf_source, self.home, self.fingerprint)

    def mechanism(self) -> Mechanism:
        """The robot: the one this ticket was made of (in its process), the one this process
        took from the same robot's tickets before (or was shared, forked), else built anew."""
        if self.here is not None:
            return self.here
        mechanism = _KNOWN.get(self.fingerprint)
        if mechanism is None:
            mechanism = rebuilt_mechanism(self.spec, self.urdf_xml, self.urdf_source, self.home)
            _remember(self.fingerprint, mechanism)
        return mechanism


class ChunkTargets(list):
    """A chunk's targets on their way to a worker. Poses pickle as one (N, 6) array rather than N
    objects: a pickled Pose costs 3.4 us to restore, 8 % of a Gough-Stewart pose's work, where
    :func:`~spm_vib.base.pose.poses_from_vectors` restores a chunk's at about 1 us each. A chunk of
    plain dicts pickles as it is; any other as the list of its :func:`sendable` targets.
    Restored, it is a plain list."""

    def __reduce__(self) -> tuple[Callable[..., list], tuple[Any, ...]]:
        if self and all(type(target) is Pose for target in self):
            return poses_from_vectors, (np.concatenate([[target.position for target in self], [target.rpy for target in self]], axis=1),)
        if _plain_dicts(self):
            return list, (list(self),)
        return list, ([sendable(target) for target in self],)


_PLAIN_VALUES = frozenset({float, int})


def _plain_dicts(targets: list) -> bool:
    """Whether every target is a dict of ``str`` to ``float`` or ``int``, which travel as they
    are (checked with whole-chunk set operations: 0.1 us a target, not 1)."""
    if set(map(type, targets)) != {dict}:
        return False
    return set(map(type, chain.from_iterable(targets))) == {str} and set(map(type, chain.from_iterable(map(dict.values, targets)))) <= _PLAIN_VALUES


def sendable(target: Any) -> Any:
    """``target`` in a form that pickles and unpickles anywhere and that the assembly
    (:func:`spm_vib.mechanism.assembly.check_targets`) and a sweep's record of the requested coordinates
    read as they read ``target``:

    - a Pose as itself, a subclass's as a Pose printed as it prints;
    - a mapping as a dict of its keys and values (read as ``target[key]``): a ``str`` key of
      another class as a :class:`_Key` (equal to it, printed as it prints), another key as its
      ``str``; a number as itself (a subclass's as the same number, printed as it prints), any other value
      (which the assembly rejects, quoting its repr) as a :class:`_Value` with that repr and its
      ``float``;
    - anything else (rejected for its type, with a hint for a list, tuple or array) as an empty
      object of a class with the same name, a list if ``target`` was one of those.
    """
    if type(target) is Pose:
        return target
    if isinstance(target, Pose):  # a subclass: its class may not travel; its values and repr do
        return _ShownPose(target.position, target.rpy, shown(target))
    if isinstance(target, Mapping):
        return {_sent_key(key): _sent_value(target[key]) for key in target}
    return _stand_in_class(type(target).__name__, isinstance(target, (list, tuple, np.ndarray)))()


def _sent_key(key: object) -> object:
    if type(key) is str:
        return key
    return _Key(key) if isinstance(key, str) else str(key)


def _sent_value(value: object) -> object:
    kind = type(value)
    if kind in _PLAIN_VALUES or kind is bool or kind.__module__ == "numpy":
        return value
    if isinstance(value, (float, np.floating)):  # a subclass: its class may not travel; its number and repr do
        return _ShownFloat(value)
    if isinstance(value, (int, np.integer)) and not isinstance(value, bool):
        return _ShownInt(value)
    return _Value(value)


@dataclass(frozen=True, repr=False)
class _ShownPose(Pose):
    """A target of a :class:`Pose` subclass: the same pose, printed as the original prints."""

    printed: str = ""

    def __repr__(self) -> str:
        return self.printed

    def __reduce__(self) -> tuple[Callable[..., _ShownPose], tuple[Any, ...]]:
        return _ShownPose, (self.position, self.rpy, self.printed)


class _Printed:
    """A coordinate of a ``float`` or ``int`` subclass: the same number (of :attr:`_number`, the
    base class), printed as the original prints."""

    _number: type

    def __new__(cls, value: Any, printed: str | None = None) -> Any:
        made = super().__new__(cls, cls._number(value))
        made.printed = shown(value) if printed is None else printed
        return made

    def __repr__(self) -> str:
        return self.printed

    def __reduce__(self) -> tuple[Callable[..., Any], tuple[Any, str]]:
        return type(self), (self._number(self), self.printed)


class _ShownFloat(_Printed, float):
    _number = float


class _ShownInt(_Printed, int):
    _number = int


class _Key(str):
    """A mapping's ``str`` key of another class (a ``str`` enum, say): equal to its string, and
    printed as the original prints."""

    def __new__(cls, key: str, printed: str | None = None) -> _Key:
        made = super().__new__(cls, str.__str__(key))
        made.printed = str(key) if printed is None else printed
        return made

    def __str__(self) -> str:
        return self.printed

    def __reduce__(self) -> tuple[Callable[..., _Key], tuple[str, str]]:
        return _Key, (str.__str__(self), self.printed)


class _Value:
    """A mapping's value that is no coordinate: what the assembly's message shows of it (its
    repr) and what a sweep records of it (its ``float``, or NaN)."""

    def __init__(self, value: object) -> None:
        self._repr = shown(value)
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
    return type(name, (_StandIn, list) if sequence else (_StandIn,), {} if sequence else {"__slots__": ()})
