"""``ctrl_c_held``: a Ctrl-C in the block is raised as it ends, never lost, and the
processes started in it never see one (drake_vs.interrupts)."""

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from drake_vs.interrupts import ctrl_c_held


@pytest.fixture(autouse=True)
def ctrl_c_raises():
    """Python's own Ctrl-C handler in each test, whatever the test runner (started in the
    background) or an earlier interrupted ``main`` (which ignores a second one) left."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def ctrl_c_to_this_thread() -> None:
    """A SIGINT to this (the main) thread, as a terminal's Ctrl-C reaches a program whose only
    thread it is. (One sent to the process may be taken by another thread the test runner
    has, and its Python handler then runs a moment later, after the block: the same Ctrl-C,
    raised where the test no longer looks.)"""
    signal.pthread_kill(threading.main_thread().ident, signal.SIGINT)


def test_a_ctrl_c_in_the_block_is_raised_as_it_ends():
    after_the_signal = []
    with pytest.raises(KeyboardInterrupt), ctrl_c_held():
        ctrl_c_to_this_thread()
        after_the_signal.append(sum(range(10_000)))  # the block goes on
    assert after_the_signal == [sum(range(10_000))]
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    assert signal.SIGINT not in signal.pthread_sigmask(signal.SIG_BLOCK, [])


def test_a_ctrl_c_that_another_thread_takes_is_counted_and_raised_as_the_block_ends():
    # A thread started before the block does not block SIGINT, so a Ctrl-C sent to the
    # process may be delivered to it: the block's handler counts it in the main thread.
    from drake_vs import interrupts

    release = threading.Event()
    other = threading.Thread(target=release.wait)
    other.start()
    try:
        with pytest.raises(KeyboardInterrupt), ctrl_c_held():
            before = interrupts._held
            signal.pthread_kill(other.ident, signal.SIGINT)
            deadline = time.monotonic() + 600  # a guard: the wait ends when it is counted
            while interrupts._held == before and time.monotonic() < deadline:
                time.sleep(0.001)
            assert interrupts._held == before + 1
    finally:
        release.set()
        other.join()


def test_a_ctrl_c_wins_over_an_error_of_the_block():
    with pytest.raises(KeyboardInterrupt) as raised, ctrl_c_held():
        ctrl_c_to_this_thread()
        raise ValueError("a clean-up that failed")
    assert isinstance(raised.value.__context__, ValueError)


def test_a_block_without_ctrl_c_raises_nothing():
    with ctrl_c_held():
        value = 1
    assert value == 1


def test_an_ignored_ctrl_c_stays_ignored():
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        with ctrl_c_held():
            os.kill(os.getpid(), signal.SIGINT)
        assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN
    finally:
        signal.signal(signal.SIGINT, previous)


def blocked_in(pid: int) -> bool:
    """Whether process ``pid`` blocks SIGINT (its SigBlk mask in /proc)."""
    status = dict(line.split(":\t", 1) for line in
                  Path(f"/proc/{pid}/status").read_text().splitlines() if ":\t" in line)
    return bool(int(status["SigBlk"], 16) & (1 << (signal.SIGINT - 1)))


def test_a_process_started_in_the_block_blocks_ctrl_c():
    with ctrl_c_held():
        child = subprocess.Popen([sys.executable, "-c", "input()"], stdin=subprocess.PIPE)
    try:
        assert blocked_in(child.pid)
        assert not blocked_in(os.getpid())
    finally:
        child.communicate(b"\n", timeout=600)


# In a fresh interpreter (multiprocessing's resource tracker not yet running), a spawned
# process started in the block; prints whether it blocks SIGINT.
SPAWNED = """
import multiprocessing, sys, time
sys.path.insert(0, sys.argv[1])
from test_interrupts import blocked_in
from drake_vs.interrupts import ctrl_c_held
if __name__ == "__main__":
    with ctrl_c_held(starts_processes=True):
        worker = multiprocessing.get_context("spawn").Process(target=time.sleep, args=(600,))
        worker.start()
    print(blocked_in(worker.pid))
    worker.kill()
"""


def test_a_spawned_process_blocks_ctrl_c_though_it_starts_the_resource_tracker():
    spawned = subprocess.run([sys.executable, "-c", SPAWNED, os.path.dirname(__file__)],
                             capture_output=True, text=True, timeout=600, check=True)
    assert spawned.stdout.strip() == "True"
