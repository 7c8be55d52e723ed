"""A Ctrl-C that lands in code catching BaseException (as trimesh's imports do) is raised once
that code is done (spm_vib.base.interrupts); outside such code nothing changes."""

from __future__ import annotations

import os
import signal
import threading
import time

import pytest

from spm_vib.base.interrupts import interrupt_held


def _swallowing_block(ran: list[str]) -> None:
    """What trimesh's optional imports do with an interrupt: take it for a failed import."""
    try:
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.05)  # the handler runs at the next bytecode boundary, inside this try
        ran.append("no interrupt seen")
    except BaseException:  # noqa: BLE001 - the behaviour being guarded against
        ran.append("swallowed")


def test_an_interrupt_swallowed_inside_is_raised_after():
    ran: list[str] = []
    with pytest.raises(KeyboardInterrupt):
        with interrupt_held():
            _swallowing_block(ran)
            ran.append("block went on")
    assert ran == ["no interrupt seen", "block went on"]
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_without_it_the_interrupt_is_swallowed():
    """The reference: the same block unguarded loses the interrupt."""
    ran: list[str] = []
    _swallowing_block(ran)
    assert ran == ["swallowed"]


def test_no_interrupt_no_change_and_other_threads_run_as_they_are():
    with interrupt_held():
        assert signal.getsignal(signal.SIGINT) is not signal.default_int_handler
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    seen = []

    def in_a_thread():
        with interrupt_held():
            seen.append(signal.getsignal(signal.SIGINT))

    thread = threading.Thread(target=in_a_thread)
    thread.start()
    thread.join()
    assert seen == [signal.default_int_handler]


def test_a_handler_of_the_callers_gets_the_held_interrupt():
    calls = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: calls.append(signum))
    try:
        with interrupt_held():
            _swallowing_block([])
            assert calls == []
        assert calls == [signal.SIGINT]
    finally:
        signal.signal(signal.SIGINT, previous)
