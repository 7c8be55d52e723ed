"""The local process pool that sweeps share their chunks out to, kept from one sweep to the next.

Starting worker processes costs a large process more than it seems. Measured on the Tricept
(2-core AMD EPYC virtual machine, a parent of about 310 MiB): ``fork`` takes 12-15 ms, and then
each side page-faults in its own copy of every page it writes, about 6,400 faults (35-40 ms) in
a worker's first chunk and as many in the parent's next one; a worker's exit takes another
15-20 ms. That was 70-90 ms of a 20,000-pose sweep that two warm workers finish in about 0.42 s.
So, as joblib's reusable executor does, the pool is kept after a sweep, and the next sweep that
asks for as many workers reuses it with its workers warm (robot built, memory faulted in).

The pool is a :class:`WorkerPool`: ``multiprocessing.Process`` workers that this module starts
and owns, each with a pipe of its own, and a thread that hands out the work and collects the
results (``multiprocessing.connection.wait`` on the pipes and on the processes' sentinels). So
every question about a worker is asked of public objects: whether it is alive
(``Process.is_alive``), how it ended (``Process.exitcode``), and ending it now
(``Process.terminate``); and a worker that dies is known by name.

The kept pool is closed after :data:`IDLE_SECONDS` unused, when a sweep asks for another number
of workers while no sweep is using it, by :func:`close_workers`, and at interpreter exit. A kept
pool that has lost a worker (killed while idle, say) is replaced, not reused; a worker lost
during a sweep is a :class:`~spm_vib.base.errors.WorkerError` naming it. A sweep that ends in an
exception (an interrupt, say) ends the pool's workers at once: they would otherwise go on with
the runs of chunks already sent to them, and the next sweep, or the interpreter's exit, would
wait for them. A process forked from this one (a worker, or a user's own pool) starts with no
kept pool.

The workers leave an interrupt to the sweep's process: a Ctrl-C at a terminal reaches every
process of the group, and a worker that died of it mid-task would be a lost worker under the
sweep's own clean-up. A worker whose parent has gone (killed, so that nothing ended the pool)
sees it within :data:`ORPHAN_CHECK_SECONDS` and exits. A ``multiprocessing`` child that ran a
sweep ends its kept pool when it ends, as the main process does at exit (a child does not run
``atexit`` handlers, and would otherwise wait for the workers forever).
"""

from __future__ import annotations

import multiprocessing
import multiprocessing.connection
import multiprocessing.util
import os
import pickle
import signal
import threading
import time
from collections import deque
from collections.abc import Callable, Iterator
from concurrent.futures import CancelledError, Executor, Future
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..base.errors import InvalidArgumentError, WorkerError

__all__ = [
    "IDLE_SECONDS",
    "ORPHAN_CHECK_SECONDS",
    "WorkerPool",
    "check_workers",
    "close_workers",
    "kept_pool",
    "lost_worker",
    "usable_cores",
]

#: Seconds a kept pool waits unused before its workers are ended (joblib's default, 5 minutes):
#: until then its workers hold their memory, mostly pages shared with this process.
IDLE_SECONDS = 300.0
#: Seconds between a worker's checks that the process it was started from is still there.
ORPHAN_CHECK_SECONDS = 1.0


def _end_when_orphaned(parent: int) -> None:
    while os.getppid() == parent:
        time.sleep(ORPHAN_CHECK_SECONDS)
    os._exit(1)


def _serve(tasks: multiprocessing.connection.Connection) -> None:
    """A worker's life: interrupts are the sweep's process's to handle, it ends once the process
    that started it has gone, and it runs each ``(fn, args)`` it receives, answering
    ``(True, result)`` or ``(False, exception)``, until it receives ``None``."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    threading.Thread(target=_end_when_orphaned, args=(os.getppid(),), daemon=True).start()
    while True:
        try:
            task = tasks.recv()
        except EOFError:  # the pool's end of the pipe is closed
            return
        if task is None:
            return
        fn, args, kwargs = task
        try:
            answer: tuple[bool, Any] = (True, fn(*args, **kwargs))
        except BaseException as error:  # noqa: BLE001 - every failure of a task is its caller's to see
            answer = (False, error)
        try:
            tasks.send(answer)
        except Exception as error:  # noqa: BLE001 - a result or an exception that does not pickle
            tasks.send((False, RuntimeError(f"the {'result' if answer[0] else 'exception'} of a task could not be sent back: {error}")))


def _how_it_ended(exitcode: int | None) -> str:
    if exitcode is not None and exitcode < 0:
        try:
            return f"killed by {signal.Signals(-exitcode).name}"
        except ValueError:
            return f"killed by signal {-exitcode}"
    return f"exit code {exitcode}"


@dataclass
class _Worker:
    """A worker process, the pool's end of its pipe, and the task it is running (or ``None``)."""

    number: int
    process: multiprocessing.process.BaseProcess
    pipe: multiprocessing.connection.Connection
    task: Future | None = None
    told_to_stop: bool = False


class WorkerPool(Executor):
    """``size`` worker processes that this pool starts (all at its first :meth:`submit`, by the
    default ``multiprocessing`` start method) and owns.

    A thread of this process sends each task to an idle worker and sets its future from the
    answer. A worker that ends before it answered breaks the pool: every future not yet done,
    and every later :meth:`submit`, raises the :class:`~spm_vib.base.errors.WorkerError` that
    names it, and the other workers are ended.
    """

    def __init__(self, size: int) -> None:
        self.size = size
        self._lock = threading.Lock()
        self._queue: deque[tuple[Future, Callable[..., Any], tuple[Any, ...], dict[str, Any]]] = deque()
        self._workers: list[_Worker] = []
        self._wake_reader, self._wake_writer = multiprocessing.Pipe(duplex=False)
        self._thread: threading.Thread | None = None
        self._failed = False  # a worker has ended untold
        self._lost: WorkerError | None = None  # the error that names it
        self._closing = False  # no more work is taken; workers stop once idle
        self._ending = False  # the workers are being ended now

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future:
        """Run ``fn(*args, **kwargs)`` on a worker; its future.

        Raises:
            WorkerError: the pool has lost a worker.
            RuntimeError: the pool was shut down.
        """
        future: Future = Future()
        with self._lock:
            if self._lost is not None:
                raise self._lost
            if self._closing:
                raise RuntimeError("cannot schedule new work after the pool was shut down")
            if self._thread is None:
                self._start()
            self._queue.append((future, fn, args, kwargs))
        self._wake()
        return future

    def intact(self) -> bool:
        """Whether every worker is still there (asked of the processes themselves:
        ``is_alive`` sees at once a worker killed while idle, which the pool's thread may not
        have seen yet). The failed flag is read last, as the pool's thread sets it before it
        reaps the worker."""
        every_alive = all(worker.process.is_alive() for worker in list(self._workers))
        return every_alive and not self._failed

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        """Take no more work; the workers stop once the work already taken (less the tasks not
        yet started, with ``cancel_futures``) is done; with ``wait``, wait for that."""
        with self._lock:
            self._closing = True
            if cancel_futures:
                self._cancel_queued()
            thread = self._thread
        if thread is None:  # never started
            self._wake_reader.close()
            self._wake_writer.close()
            return
        self._wake()
        if wait and thread is not threading.current_thread():
            thread.join()

    def end_now(self) -> None:
        """End the workers at once, without waiting for the work they hold (its futures are
        cancelled)."""
        with self._lock:
            self._closing = self._ending = True
            self._cancel_queued()
            workers = list(self._workers)
        for worker in workers:
            worker.process.terminate()
        self._wake()

    def _start(self) -> None:
        context = multiprocessing.get_context()
        for number in range(1, self.size + 1):
            ours, theirs = context.Pipe()
            process = context.Process(target=_serve, args=(theirs,), name=f"spm_vib sweep worker {number}", daemon=True)
            process.start()
            theirs.close()
            self._workers.append(_Worker(number, process, ours))
        self._thread = threading.Thread(target=self._run, name="spm_vib worker pool", daemon=True)
        self._thread.start()

    def _wake(self) -> None:
        try:
            self._wake_writer.send_bytes(b"")
        except OSError:  # the pool's thread has ended and closed it
            pass

    def _cancel_queued(self) -> None:
        while self._queue:
            self._queue.popleft()[0].cancel()

    def _run(self) -> None:
        """The pool's thread: hand out work, collect answers, and watch the workers, until
        every worker has ended."""
        try:
            while self._workers:
                self._hand_out()
                busy = {worker.pipe: worker for worker in self._workers if worker.task is not None}
                ended = {worker.process.sentinel: worker for worker in self._workers}
                ready = multiprocessing.connection.wait([self._wake_reader, *busy, *ended])
                for item in ready:
                    if item is self._wake_reader:
                        while self._wake_reader.poll():
                            self._wake_reader.recv_bytes()
                    elif item in busy:
                        self._answer(busy[item])
                for sentinel, worker in ended.items():
                    if sentinel in ready:
                        self._ended(worker)
        finally:
            with self._lock:
                self._closing = True
            for worker in self._workers:
                worker.process.terminate()
            self._fail_unfinished(self._lost or CancelledError())
            self._wake_reader.close()
            self._wake_writer.close()

    def _hand_out(self) -> None:
        for worker in self._workers:
            if worker.task is not None:
                continue
            with self._lock:
                task = self._queue.popleft() if self._queue and not self._ending else None
                stopping = task is None and self._closing
            if task is not None:
                future, fn, args, kwargs = task
                if not future.set_running_or_notify_cancel():
                    continue  # cancelled while queued
                worker.task = future
                try:
                    worker.pipe.send((fn, args, kwargs))
                except OSError:  # the worker has just ended: its sentinel tells, and fails the task
                    pass
                except Exception as error:  # noqa: BLE001 - the task does not pickle; the worker is still idle
                    worker.task = None
                    future.set_exception(error)
            elif stopping and not worker.told_to_stop:
                worker.told_to_stop = True
                try:
                    worker.pipe.send(None)
                except OSError:  # it has just ended: its sentinel tells
                    pass

    def _answer(self, worker: _Worker) -> None:
        try:
            done, value = pickle.loads(worker.pipe.recv_bytes())
        except (EOFError, OSError):  # it ended: its sentinel tells
            return
        except Exception as error:  # noqa: BLE001 - an answer that does not unpickle here
            done, value = False, error
        future, worker.task = worker.task, None
        if future is not None and not future.done():
            if done:
                future.set_result(value)
            else:
                future.set_exception(value)

    def _ended(self, worker: _Worker) -> None:
        """``worker`` has ended: as told (the pool is closing, and it was idle), or lost."""
        lost = not self._ending and (worker.task is not None or not self._closing)
        if lost:
            self._failed = True  # before the worker is reaped: see intact()
        worker.process.join()  # its exit code
        if lost:
            with self._lock:
                if self._lost is None:
                    self._lost = lost_worker(
                        f"the {self.size}-process pool", f"worker {worker.number} (process {worker.process.pid})", _how_it_ended(worker.process.exitcode)
                    )
                    self._closing = self._ending = True
                while self._queue:
                    self._queue.popleft()[0].set_exception(self._lost)
            for other in self._workers:
                other.process.terminate()
        worker.pipe.close()
        self._workers.remove(worker)
        if worker.task is not None and not worker.task.done():
            worker.task.set_exception(self._lost or CancelledError())

    def _fail_unfinished(self, error: BaseException) -> None:
        with self._lock:
            self._cancel_queued()
        for worker in self._workers:
            if worker.task is not None and not worker.task.done():
                worker.task.set_exception(error)


@dataclass
class _Pool:
    """A process pool and the calls using it; kept (``_kept``) for the next call, or not."""

    executor: WorkerPool
    workers: int
    users: int = 0


_lock = threading.Lock()
_kept: _Pool | None = None
_idle_timer: threading.Timer | None = None
_ends_at_exit_in: int | None = None  # the process whose exit ends its kept pool


def _new_executor(workers: int) -> WorkerPool:
    global _ends_at_exit_in
    if _ends_at_exit_in != os.getpid():
        # A child's exit runs multiprocessing's finalizers, then joins the child's children:
        # at a high priority, so that the workers are told to stop before that.
        multiprocessing.util.Finalize(None, close_workers, exitpriority=100)
        _ends_at_exit_in = os.getpid()
    return WorkerPool(workers)


def _forget_in_child() -> None:
    """After a fork, in the child: the parent's pool is not the child's (its thread and its
    workers' pipes are the parent's), nor its lock, which another thread may have held."""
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


def lost_worker(where: str, worker: str = "a worker process", how: str = "killed, e.g. by the system when memory ran out") -> WorkerError:
    """The error for a worker process of ``where`` that ended before it returned its work:
    ``worker`` says which and ``how`` how it ended, where known."""
    return WorkerError(f"{worker} of {where} ended before it returned its poses ({how}); nothing of the sweep is returned")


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
        if _kept is not None and not _kept.users and (_kept.workers != workers or not _kept.executor.intact()):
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
        pool.executor.end_now()


@contextmanager
def kept_pool(workers: int) -> Iterator[WorkerPool]:
    """A pool of ``workers`` processes for the ``with`` block: the kept one when it has that many
    (a new one, then kept, otherwise). Its workers are started when the block first submits
    work. If the block ends in an exception, the workers are ended at once.

    Raises:
        InvalidArgumentError: this process is daemonic (a pool's or a cluster's worker).
        WorkerError: (from a future's ``result``) a worker process ended before it returned
            its work.
    """
    pool = _borrow(workers)
    finished = False
    try:
        yield pool.executor
        finished = True
    finally:
        _give_back(pool, finished)


def close_workers() -> None:
    """End the kept pool's worker processes (after the sweeps still running on it, which keep
    it until they finish); the next sweep with ``workers`` > 1 starts a new pool."""
    global _kept
    with _lock:
        _stop_idle_timer()
        pool, _kept = _kept, None
        idle = pool if pool is not None and not pool.users else None
    if idle is not None:
        idle.executor.shutdown(wait=True)
