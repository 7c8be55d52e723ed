"""The local process pool that sweeps share their chunks out to, kept from one sweep to the next.

Starting worker processes costs a large process more than it seems. Measured on the Tricept
(2-core AMD EPYC virtual machine, a parent of about 310 MiB): ``fork`` takes 12-15 ms, and then
each side page-faults in its own copy of every page it writes, about 6,400 faults (35-40 ms) in
a worker's first chunk and as many in the parent's next one; a worker's exit takes another
15-20 ms. That was 70-90 ms of a 20,000-pose sweep that two warm workers finish in about 0.42 s.
So, as joblib's reusable executor does, the pool is kept after a sweep, and the next sweep that
asks for as many workers reuses it with its workers warm (robot built, memory faulted in).

The kept pool is closed after :data:`IDLE_SECONDS` unused, when a sweep asks for another number
of workers while no sweep is using it, by :func:`close_workers`, and at interpreter exit. A kept
pool that has lost a worker (killed while idle, say) is replaced, not reused; a worker lost
during a sweep is a :class:`~spm_vib.errors.WorkerError`.
"""

from __future__ import annotations

import threading
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from dataclasses import dataclass

from .errors import WorkerError

__all__ = ["IDLE_SECONDS", "close_workers", "kept_pool"]

#: Seconds a kept pool waits unused before its workers are ended (joblib's default, 5 minutes):
#: until then its workers hold their memory, mostly pages shared with this process.
IDLE_SECONDS = 300.0


@dataclass
class _Kept:
    pool: ProcessPoolExecutor
    workers: int
    users: int = 0


_lock = threading.Lock()
_kept: _Kept | None = None
_idle_timer: threading.Timer | None = None


def _answer() -> bool:
    return True


def _has_every_worker(pool: ProcessPoolExecutor) -> bool:
    """Whether ``pool`` still takes work: a pool that lost a worker refuses every submission."""
    try:
        return pool.submit(_answer).result()
    except BrokenProcessPool:
        return False


def _stop_idle_timer() -> None:
    global _idle_timer
    if _idle_timer is not None:
        _idle_timer.cancel()
        _idle_timer = None


def _close_if_idle(kept: _Kept) -> None:
    global _kept
    with _lock:
        if _kept is not kept or kept.users:
            return
        _kept = None
    kept.pool.shutdown(wait=True)


def _borrow(workers: int) -> tuple[_Kept, bool]:
    """The kept pool if it has ``workers`` processes (or can be replaced by one that has), else a
    pool for this call alone (``True``: close it after the call)."""
    global _kept
    with _lock:
        _stop_idle_timer()
        if _kept is not None and not _kept.users and (_kept.workers != workers or not _has_every_worker(_kept.pool)):
            _kept.pool.shutdown(wait=False, cancel_futures=True)
            _kept = None
        if _kept is None:
            _kept = _Kept(ProcessPoolExecutor(max_workers=workers), workers)
        if _kept.workers != workers:  # in use by another thread's sweep, with another size
            return _Kept(ProcessPoolExecutor(max_workers=workers), workers, 1), True
        _kept.users += 1
        return _kept, False


def _give_back(kept: _Kept, alone: bool) -> None:
    global _idle_timer
    if alone:
        kept.pool.shutdown(wait=False, cancel_futures=True)
        return
    with _lock:
        kept.users -= 1
        if _kept is kept and not kept.users:  # (one no longer kept was closed by close_workers)
            _stop_idle_timer()
            _idle_timer = threading.Timer(IDLE_SECONDS, _close_if_idle, args=(kept,))
            _idle_timer.daemon = True  # never keeps the interpreter from exiting
            _idle_timer.start()


@contextmanager
def kept_pool(workers: int) -> Iterator[ProcessPoolExecutor]:
    """A pool of ``workers`` processes for the ``with`` block: the kept one when it has that many
    (a new one, then kept, otherwise). Its workers are forked when the block first submits work.

    Raises:
        WorkerError: a worker process ended before it returned its work (the next call finds
            the pool broken and starts a new one).
    """
    kept, alone = _borrow(workers)
    try:
        yield kept.pool
    except BrokenProcessPool:
        raise WorkerError(
            f"a worker process of the {workers}-process pool ended before it returned its poses "
            "(killed, e.g. by the system when memory ran out); nothing of the sweep is returned"
        ) from None
    finally:
        _give_back(kept, alone)


def close_workers() -> None:
    """End the kept pool's worker processes now (a sweep still running on it finishes first);
    the next sweep with ``workers`` > 1 starts a new pool."""
    global _kept
    with _lock:
        _stop_idle_timer()
        kept, _kept = _kept, None
    if kept is not None:
        kept.pool.shutdown(wait=True)
