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
during a sweep is a :class:`~spm_vib.base.errors.WorkerError`. A sweep that ends in an exception (an
interrupt, say) ends the pool's workers at once: they would otherwise go on with the runs of
chunks already sent to them, and the next sweep, or the interpreter's exit, would wait for them.
A process forked from this one (a worker, or a user's own pool) starts with no kept pool.

The workers leave an interrupt to the sweep's process: a Ctrl-C at a terminal reaches every
process of the group, and a worker that died of it mid-task would break the pool under the
sweep's own clean-up (on Python 3.11 the pool's manager thread then failed on the futures
already cancelled, and the interpreter hung at exit on a chunk it could no longer send). A
worker whose parent has gone (killed, so that nothing ended the pool) sees it within
:data:`ORPHAN_CHECK_SECONDS` and exits. A ``multiprocessing`` child that ran a sweep ends its kept pool
when it ends, as the main process does at exit (a child does not run ``atexit`` handlers, and
would otherwise wait for the workers forever).
"""

from __future__ import annotations

import multiprocessing
import multiprocessing.util
import os
import signal
import threading
import time
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np

from ..base.errors import InvalidArgumentError, WorkerError

__all__ = ["IDLE_SECONDS", "ORPHAN_CHECK_SECONDS", "check_workers", "close_workers", "kept_pool", "lost_worker", "usable_cores"]

#: Seconds a kept pool waits unused before its workers are ended (joblib's default, 5 minutes):
#: until then its workers hold their memory, mostly pages shared with this process.
IDLE_SECONDS = 300.0
#: Seconds between a worker's checks that the process it was started from is still there.
ORPHAN_CHECK_SECONDS = 1.0


@dataclass
class _Pool:
    """A process pool and the calls using it; kept (``_kept``) for the next call, or not."""

    executor: ProcessPoolExecutor
    workers: int
    users: int = 0


_lock = threading.Lock()
_kept: _Pool | None = None
_idle_timer: threading.Timer | None = None
_ends_at_exit_in: int | None = None  # the process whose exit ends its kept pool


def _end_when_orphaned(parent: int) -> None:
    while os.getppid() == parent:
        time.sleep(ORPHAN_CHECK_SECONDS)
    os._exit(1)


def _start_worker() -> None:
    """A worker's start: interrupts are the sweep's process's to handle, and the worker ends
    once the process that started it has gone."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    threading.Thread(target=_end_when_orphaned, args=(os.getppid(),), daemon=True).start()


def _new_executor(workers: int) -> ProcessPoolExecutor:
    global _ends_at_exit_in
    if _ends_at_exit_in != os.getpid():
        # A child's exit runs multiprocessing's finalizers, then joins the child's children. Above
        # the pool's queues' own (priority 10, which stop their feeder threads), so that the
        # workers' stop signals still go out.
        multiprocessing.util.Finalize(None, close_workers, exitpriority=100)
        _ends_at_exit_in = os.getpid()
    return ProcessPoolExecutor(max_workers=workers, initializer=_start_worker)


def _forget_in_child() -> None:
    """After a fork, in the child: the parent's pool is not the child's (its manager thread and
    its workers' pipes are the parent's), nor its lock, which another thread may have held."""
    global _lock, _kept, _idle_timer, _ends_at_exit_in
    _lock, _kept, _idle_timer, _ends_at_exit_in = threading.Lock(), None, None, None


if hasattr(os, "register_at_fork"):  # POSIX
    os.register_at_fork(after_in_child=_forget_in_child)


def usable_cores() -> int:
    """The CPU cores this process may run on (its affinity where the system tells it)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def check_workers(workers: object, name: str = "workers") -> int:
    """``workers`` as an int: a positive integer, and no more than the usable cores (two at least,
    so that any machine can run a sweep on two workers): more processes than cores only share
    the cores, each holding a copy of the robot, and the results are the same for any number.

    Raises:
        InvalidArgumentError: not a positive integer, or more than that (``name`` says whose).
    """
    if isinstance(workers, bool) or not isinstance(workers, (int, np.integer)) or workers < 1:
        raise InvalidArgumentError(f"{name} must be a positive integer, got {workers!r}")
    most = max(2, usable_cores())
    if workers > most:
        raise InvalidArgumentError(
            f"{name}={workers} is more processes than the {usable_cores()} cores this process may use (at most {most}); "
            "for more, run the sweep on a cluster (client=, README 'Sweeps on a cluster')"
        )
    return int(workers)


def lost_worker(where: str) -> WorkerError:
    """The error for a worker process that ended before it returned its work (``where``: whose)."""
    return WorkerError(
        f"a worker process of {where} ended before it returned its poses (killed, e.g. by the system when memory ran out); nothing of the sweep is returned"
    )


def _has_every_worker(executor: ProcessPoolExecutor) -> bool:
    """Whether an idle ``executor`` still has all its workers. Asked of the processes themselves
    (``is_alive`` reaps a dead one at once): the executor's own thread may not yet have seen a
    worker that was killed while idle, and would then take work it can never return. The broken
    flag is read last, as that thread sets it before it reaps the workers."""
    processes = executor._processes
    every_alive = processes is not None and all(process.is_alive() for process in list(processes.values()))
    return every_alive and not getattr(executor, "_broken", False)


def _end_now(executor: ProcessPoolExecutor) -> None:
    """End ``executor``'s workers without waiting for the work they hold (Python 3.14 has
    ``terminate_workers``; before it, the executor's own process table is the only handle)."""
    terminate = getattr(executor, "terminate_workers", None)
    if terminate is not None:
        terminate()
        return
    processes = list((executor._processes or {}).values())
    executor.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        process.terminate()  # the executor's manager thread then reaps them


def _stop_idle_timer() -> None:
    global _idle_timer
    if _idle_timer is not None:
        _idle_timer.cancel()
        _idle_timer = None


def _close_if_idle(pool: _Pool) -> None:
    global _kept
    with _lock:
        if _kept is not pool or pool.users:
            return
        _kept = None
    pool.executor.shutdown(wait=True)


def _borrow(workers: int) -> _Pool:
    """The kept pool if it has ``workers`` processes (or can be replaced by one that has), else a
    pool for this call alone (not kept)."""
    global _kept
    if multiprocessing.current_process().daemon:
        raise InvalidArgumentError(
            f"workers={workers}: this process is a daemonic worker (of a Dask cluster or a multiprocessing pool), "
            "which may not start processes of its own; use workers=1 in it"
        )
    with _lock:
        _stop_idle_timer()
        if _kept is not None and not _kept.users and (_kept.workers != workers or not _has_every_worker(_kept.executor)):
            _kept.executor.shutdown(wait=False, cancel_futures=True)
            _kept = None
        if _kept is None:
            _kept = _Pool(_new_executor(workers), workers)
        if _kept.workers != workers:  # in use by another thread's sweep, with another size
            return _Pool(_new_executor(workers), workers, users=1)
        _kept.users += 1
        return _kept


def _give_back(pool: _Pool, finished: bool) -> None:
    """The end of a call on ``pool``: kept for the next (timed) if it is the kept one and the call
    ``finished``; else, when its last call is over, shut down, or ended now after an exception."""
    global _kept, _idle_timer
    with _lock:
        pool.users -= 1
        if pool.users:  # another thread's sweep still runs on it
            return
        if _kept is pool and finished:
            _stop_idle_timer()
            _idle_timer = threading.Timer(IDLE_SECONDS, _close_if_idle, args=(pool,))
            _idle_timer.daemon = True  # never keeps the interpreter from exiting
            _idle_timer.start()
            return
        if _kept is pool:
            _kept = None
    if finished:  # a pool of its own, or one close_workers() let go of while in use
        pool.executor.shutdown(wait=False, cancel_futures=True)
    else:
        _end_now(pool.executor)


@contextmanager
def kept_pool(workers: int) -> Iterator[ProcessPoolExecutor]:
    """A pool of ``workers`` processes for the ``with`` block: the kept one when it has that many
    (a new one, then kept, otherwise). Its workers are forked when the block first submits work.
    If the block ends in an exception, the workers are ended at once.

    Raises:
        InvalidArgumentError: this process is daemonic (a pool's or a cluster's worker).
        WorkerError: a worker process ended before it returned its work.
    """
    pool = _borrow(workers)
    finished = False
    try:
        yield pool.executor
        finished = True
    except BrokenProcessPool:
        raise lost_worker(f"the {workers}-process pool") from None
    finally:
        _give_back(pool, finished)


def close_workers() -> None:
    """End the kept pool's worker processes (after the sweeps still running on it, which keep
    it until they finish); the next sweep with ``workers`` > 1 starts a new pool."""
    global _kept
    with _lock:
        _stop_idle_timer()
        pool, _kept = _kept, None
        idle = pool is not None and not pool.users
    if idle:
        pool.executor.shutdown(wait=True)
