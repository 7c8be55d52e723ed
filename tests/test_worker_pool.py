"""The local process pool that sweeps keep between calls (spm_vib.sweeps.worker_pool).

A kept pool is reused by the next call that asks for as many workers, replaced when it has lost a
worker or another size is asked for, ended when idle and by ``close_workers`` (after a call still
using it); a worker lost during a call is a ``WorkerError``, and the pool after it works; a call
ended by an exception ends its workers at once. A forked child starts with no kept pool, ends its
own when it returns, and a daemonic process may not start one. Workers ignore an interrupt (the
sweep's process handles it: a Ctrl-C at a terminal reaches the whole process group) and end when
the process that started them has been killed. A sweep on a kept pool forked before its robot was loaded (so
the workers build that robot from its pickle) equals one worker, bit for bit, and so does one
whose workers start by forkserver or spawn (Python 3.14's default on Linux is forkserver).
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import subprocess
import sys
import threading
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest
from _helpers import robot, sample_targets

from spm_vib.base.errors import InvalidArgumentError, SpmVibError, WorkerError
from spm_vib.base.pose import Pose
from spm_vib.sweeps import worker_pool
from spm_vib.sweeps.sweep import CHUNK_SIZE, sweep_poses, workspace_grid
from spm_vib.sweeps.worker_pool import close_workers, kept_pool

pytestmark = pytest.mark.slow  # starts, kills and waits for worker processes

#: Seconds a test waits for a process to end or a pool to notice it before it fails.
PATIENCE = 30.0


def _pid_after(seconds: float) -> int:
    time.sleep(seconds)
    return os.getpid()


def _pids(pool, n: int) -> set[int]:
    """The process ids of the ``n`` workers of ``pool``: ``n`` tasks that each keep a worker busy
    long enough for the others to take the rest."""
    return {future.result() for future in [pool.submit(_pid_after, 0.5) for _ in range(n)]}


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as stat:  # an exited child not yet reaped is a zombie, not alive
        return stat.read().rsplit(")", 1)[1].split()[0] != "Z"


def _exited(child: int) -> bool:
    """Whether this process's ``child`` has exited (every thread of it) or been reaped, without
    reaping it: its main thread shows as a zombie while its other threads are still ending."""
    try:
        return os.waitid(os.P_PID, child, os.WEXITED | os.WNOHANG | os.WNOWAIT) is not None
    except ChildProcessError:
        return True


def _wait_until(condition, what: str) -> None:
    deadline = time.monotonic() + PATIENCE
    while not condition():
        assert time.monotonic() < deadline, f"{what} within {PATIENCE} s"
        time.sleep(0.02)


@pytest.fixture(autouse=True)
def no_kept_pool():
    close_workers()
    yield
    close_workers()


def test_the_next_call_with_as_many_workers_reuses_the_pool():
    with kept_pool(2) as first:
        pids = _pids(first, 2)
    with kept_pool(2) as second:
        assert second is first and _pids(second, 2) == pids
    assert len(pids) == 2 and all(_alive(pid) for pid in pids)


def test_another_size_replaces_the_idle_pool_and_its_workers_end():
    with kept_pool(2) as two:
        pids = _pids(two, 2)
    with kept_pool(3) as three:
        assert three is not two and len(_pids(three, 3)) == 3
    _wait_until(lambda: not any(_alive(pid) for pid in pids), "the replaced pool's workers ended")


def test_a_pool_that_lost_a_worker_while_idle_is_replaced():
    with kept_pool(2) as first:
        victim = first.submit(os.getpid).result()
    os.kill(victim, signal.SIGKILL)
    _wait_until(lambda: _exited(victim), "the killed worker gone")  # the pool itself may not know yet
    with kept_pool(2) as second:
        assert second is not first
        assert second.submit(sum, [1, 2, 3]).result() == 6


def test_a_worker_lost_during_a_call_is_a_worker_error_and_the_next_call_works():
    with pytest.raises(WorkerError, match=r"^worker \d \(process \d+\) of the 2-process pool ended before it returned its poses \(exit code 3\)") as caught:
        with kept_pool(2) as pool:
            pool.submit(os._exit, 3).result()
    assert isinstance(caught.value, SpmVibError)
    with kept_pool(2) as after:
        assert after is not pool and after.submit(abs, -4).result() == 4


def test_a_worker_lost_during_a_sweep_is_named_as_the_pools():
    tricept = robot("tricept")
    targets, _ = workspace_grid(tricept, 200)  # 40,000 poses: seconds of work, so the kill comes first
    with kept_pool(2) as pool:
        victim = pool.submit(os.getpid).result()

    def kill_once_borrowed():
        _wait_until(lambda: worker_pool._kept is not None and worker_pool._kept.users > 0, "the sweep using the pool")
        os.kill(victim, signal.SIGKILL)

    killer = threading.Thread(target=kill_once_borrowed, daemon=True)
    killer.start()
    with pytest.raises(WorkerError, match=rf"^worker \d \(process {victim}\) of the 2-process pool ended before it returned its poses \(killed by SIGKILL\)"):
        sweep_poses(tricept, targets, progress=False, workers=2)
    killer.join()


def test_an_idle_pool_ends_after_its_idle_time(monkeypatch):
    monkeypatch.setattr(worker_pool, "IDLE_SECONDS", 0.2)
    with kept_pool(2) as pool:
        pids = _pids(pool, 2)
    _wait_until(lambda: not any(_alive(pid) for pid in pids), "the idle pool's workers ended")
    with kept_pool(2) as after:
        assert after is not pool


def test_close_workers_ends_the_workers():
    with kept_pool(2) as pool:
        pids = _pids(pool, 2)
    close_workers()
    assert not any(_alive(pid) for pid in pids)
    close_workers()  # nothing kept: nothing to do


def test_another_size_while_the_kept_pool_is_in_use_gets_a_pool_of_its_own():
    held, release, kept = threading.Event(), threading.Event(), {}

    def hold():
        with kept_pool(2) as pool:
            kept["pool"] = pool
            held.set()
            release.wait(PATIENCE)

    holder = threading.Thread(target=hold)
    holder.start()
    try:
        assert held.wait(PATIENCE)
        with kept_pool(1) as own:
            assert own is not kept["pool"] and own.submit(abs, -1).result() == 1
    finally:
        release.set()
        holder.join(PATIENCE)
    with kept_pool(2) as again:
        assert again is kept["pool"]  # the one kept, untouched by the other call


def test_a_robot_loaded_after_the_workers_forked_sweeps_as_in_one_process():
    """The workers forked while sweeping the Tricept receive the Gough-Stewart as a pickle and
    build it; the results equal one worker's exactly, failures and reasons included."""
    tricept = robot("tricept")
    sweep_poses(tricept, [t for t, _ in sample_targets(tricept, CHUNK_SIZE + 1, seed=3)], progress=False, workers=2)
    gough = robot("gough_stewart")
    targets = [t for t, _ in sample_targets(gough, CHUNK_SIZE + 5, seed=4)]
    targets.insert(7, Pose.from_vector([5.0, 0.0, 0.8, 0.0, 0.0, 0.0]))  # outside its workspace
    two, one = sweep_poses(gough, targets, progress=False, workers=2), sweep_poses(gough, targets, progress=False)
    assert not two.ok[7] and two.error_types[7] == "PoseOutsideWorkspaceError" and two.ok.sum() == len(targets) - 1
    assert two.reasons == one.reasons and np.array_equal(two.frequencies_hz, one.frequencies_hz, equal_nan=True)
    assert np.array_equal(two.vri, one.vri, equal_nan=True)


#: Run in a new interpreter: a Tricept grid swept on one worker and on a kept pool of two whose
#: workers start by the method given, which build the robot from its pickle.
_SWEEP_WITH_START_METHOD = """
import multiprocessing, sys
import numpy as np
if __name__ == "__main__":
    multiprocessing.set_start_method(sys.argv[1])
    import spm_vib
    from spm_vib.sweeps.sweep import sweep_poses, workspace_grid
    tricept = spm_vib.load_robot("tricept")
    targets, _ = workspace_grid(tricept, 33)
    one, two = sweep_poses(tricept, targets, progress=False), sweep_poses(tricept, targets, progress=False, workers=2)
    same = two.reasons == one.reasons and np.array_equal(two.frequencies_hz, one.frequencies_hz, equal_nan=True)
    sys.exit(0 if same and np.array_equal(two.vri, one.vri, equal_nan=True) and one.n_ok > 1000 else 1)
"""


@pytest.mark.parametrize("method", ["forkserver", "spawn"])
def test_workers_started_without_fork_sweep_as_in_one_process(method, tmp_path):
    script = tmp_path / "sweep.py"
    script.write_text(_SWEEP_WITH_START_METHOD)
    done = subprocess.run([sys.executable, str(script), method], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]


def test_a_call_ended_by_an_interrupt_ends_its_workers_at_once():
    """Without that, the workers would go on with the minute of work they were sent, and the next
    call (or the interpreter's exit) would wait for it."""
    with pytest.raises(KeyboardInterrupt):
        with kept_pool(2) as pool:
            pids = _pids(pool, 2)
            for _ in range(4):
                pool.submit(time.sleep, 60.0)
            raise KeyboardInterrupt
    _wait_until(lambda: not any(_alive(pid) for pid in pids), "the interrupted call's workers ended")
    with kept_pool(2) as after:
        assert after is not pool and after.submit(abs, -5).result() == 5


def test_close_workers_during_another_threads_call_lets_it_finish():
    held, closed, answers = threading.Event(), threading.Event(), []

    def hold():
        with kept_pool(2) as pool:
            answers.append(_pids(pool, 2))
            held.set()
            closed.wait(PATIENCE)
            answers.append(pool.submit(abs, -3).result())  # still takes work

    holder = threading.Thread(target=hold)
    holder.start()
    assert held.wait(PATIENCE)
    close_workers()  # returns at once: the call keeps the pool until it ends
    closed.set()
    holder.join(PATIENCE)
    pids, answer = answers
    assert answer == 3
    _wait_until(lambda: not any(_alive(pid) for pid in pids), "the let-go pool's workers ended after the call")


def _use_a_pool_of_two() -> None:
    with kept_pool(2) as pool:
        sys.exit(0 if pool.submit(abs, -2).result() == 2 else 1)


def _start_a_pool_of_two_and_report() -> None:
    try:
        with kept_pool(2):
            pass
    except InvalidArgumentError as error:
        sys.exit(0 if "daemonic" in str(error) else 2)
    sys.exit(1)


@pytest.mark.parametrize(("target", "daemon"), [(_use_a_pool_of_two, False), (_start_a_pool_of_two_and_report, True)], ids=["forked child", "daemonic child"])
def test_a_forked_child_has_a_pool_of_its_own_and_a_daemonic_one_none(target, daemon):
    """A child forked after this process's pool started (the pool's manager thread is not in it)
    starts its own; a daemonic child, which may not have children, is told so."""
    with kept_pool(2) as pool:
        _pids(pool, 2)
    child = multiprocessing.get_context("fork").Process(target=target, daemon=daemon)
    child.start()
    child.join(PATIENCE)
    if child.exitcode is None:
        child.kill()
    assert child.exitcode == 0


def _sweep_on_two_workers() -> None:
    tricept = robot("tricept")
    sweep_poses(tricept, [t for t, _ in sample_targets(tricept, CHUNK_SIZE + 1, seed=6)], progress=False, workers=2)


def test_a_child_that_swept_on_a_kept_pool_ends_when_it_returns():
    """A ``multiprocessing`` child runs no ``atexit`` handlers and joins its children before it
    ends: its kept pool's idle workers must be told to stop, or it waits on them for ever."""
    child = multiprocessing.get_context("fork").Process(target=_sweep_on_two_workers)
    child.start()
    child.join(PATIENCE)
    if child.exitcode is None:
        child.kill()
    assert child.exitcode == 0


def test_workers_ignore_an_interrupt():
    with kept_pool(2) as pool:
        handlers = {pool.submit(signal.getsignal, signal.SIGINT).result() for _ in range(4)}
    assert handlers == {signal.SIG_IGN}
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler  # this process's own is untouched


_KEEP_A_POOL_AND_WAIT = """
import os, sys, time
from spm_vib.sweeps.worker_pool import kept_pool
with kept_pool(2) as pool:
    pids = {pool.submit(time.sleep, 0.3) and pool.submit(os.getpid).result() for _ in range(8)}
print(" ".join(map(str, sorted(pids))), flush=True)
time.sleep(600)
"""


def test_workers_end_when_the_process_that_started_them_is_killed():
    process = subprocess.Popen([sys.executable, "-c", _KEEP_A_POOL_AND_WAIT], stdout=subprocess.PIPE, text=True)
    try:
        pids = [int(pid) for pid in process.stdout.readline().split()]
        assert pids and all(_alive(pid) for pid in pids)
    finally:
        process.kill()
        process.wait()
    _wait_until(lambda: not any(_alive(pid) for pid in pids), "the workers of a killed process gone")


def test_a_client_pool_that_loses_a_worker_is_a_worker_error():
    client = ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context("fork"))
    try:
        victim = client.submit(os.getpid).result()
        os.kill(victim, signal.SIGKILL)
        _wait_until(lambda: not _alive(victim), "the killed worker gone")
        tricept = robot("tricept")
        with pytest.raises(WorkerError, match="of the client \\(ProcessPoolExecutor\\) ended before it returned"):
            sweep_poses(tricept, [t for t, _ in sample_targets(tricept, 3, seed=5)], progress=False, client=client)
    finally:
        client.shutdown(wait=False)
