"""A Ctrl-C held over code that would swallow it, and raised when that code is done.

trimesh (which yourdfpy imports) imports its optional modules inside ``except BaseException``:
a Ctrl-C that lands there is taken for a missing module, and the program goes on as if it had
never been pressed (a grid sweep then ran to its end). Imports of such libraries go in
:func:`interrupt_held`.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from types import FrameType

__all__ = ["interrupt_held"]


@contextmanager
def interrupt_held() -> Iterator[None]:
    """Run the block with SIGINT held: one that arrives meanwhile is handed to the handler that
    was in place (Python's raises ``KeyboardInterrupt``) once the block has ended. Outside the
    main thread, or where SIGINT is ignored or left to the system, the block runs as it is:
    only the main thread runs Python's signal handlers."""
    previous = signal.getsignal(signal.SIGINT)
    if threading.current_thread() is not threading.main_thread() or not callable(previous):
        yield
        return
    held: list[tuple[int, FrameType | None]] = []
    signal.signal(signal.SIGINT, lambda signum, frame: held.append((signum, frame)))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        if held:
            previous(*held[0])
