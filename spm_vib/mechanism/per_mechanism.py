"""What an algorithm keeps per mechanism: tables it computes once, and a pin.Data of its own.

Each algorithm (the assembly, the kinematics) owns its Pinocchio data, so that none reads
another's stale results, and one per thread, since a sweep may run its chunks in threads.
:func:`per_mechanism` caches a factory's result per :class:`~spm_vib.description.mechanism.Mechanism`
(weakly: the cache goes with the mechanism).
"""

from __future__ import annotations

import threading
import weakref
from collections.abc import Callable
from typing import TypeVar

import pinocchio as pin

__all__ = ["ThreadData", "per_mechanism"]

Tables = TypeVar("Tables")


class ThreadData:
    """A ``pin.Data`` of ``model`` for each thread that asks, created on first use."""

    def __init__(self, model: pin.Model) -> None:
        self._model = model
        self._local = threading.local()

    def get(self) -> pin.Data:
        data = getattr(self._local, "data", None)
        if data is None:
            data = self._local.data = self._model.createData()
        return data


def per_mechanism(factory: Callable[[object], Tables]) -> Callable[[object], Tables]:
    """``factory(mechanism)``, computed once per mechanism and kept as long as it lives."""
    cache: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()

    def get(mechanism: object) -> Tables:
        tables = cache.get(mechanism)
        if tables is None:
            tables = cache[mechanism] = factory(mechanism)
        return tables

    return get
