"""What an algorithm keeps per mechanism: the tables it computes once.

Each algorithm (the assembly, the kinematics) owns its tables, so that none reads another's.
:func:`per_mechanism` caches a factory's result per :class:`~spm_vib.description.mechanism.Mechanism`
(weakly: the cache goes with the mechanism).
"""

from __future__ import annotations

import weakref
from collections.abc import Callable
from typing import TypeVar

__all__ = ["per_mechanism"]

Tables = TypeVar("Tables")
#: The mechanism type a factory reads (weakly referenceable: a cache key).
Key = TypeVar("Key")


def per_mechanism(factory: Callable[[Key], Tables]) -> Callable[[Key], Tables]:
    """``factory(mechanism)``, computed once per mechanism and kept as long as it lives."""
    cache: weakref.WeakKeyDictionary[Key, Tables] = weakref.WeakKeyDictionary()

    def get(mechanism: Key) -> Tables:
        tables = cache.get(mechanism)
        if tables is None:
            tables = cache[mechanism] = factory(mechanism)
        return tables

    return get
