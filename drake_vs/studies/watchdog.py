"""A study that waits says why: a warning when no batch of runs finishes for much longer than
batches take, an optional stop, and worker processes that end with the study.

An executor waits for its batches through a ``Watchdog``: it calls ``finished`` on each
finished batch and ``check`` whenever a wait of ``timeout()`` seconds ends with none. The
first warning comes after ``StallPolicy.stall_s`` (at least ``warn_s``, at least ``factor``
times the longest wait for a batch so far), the next ones after twice as long each time; the
warning names what the executor can see of its workers (``diagnose``) and what to do.
"""

import contextlib
import ctypes
import dataclasses as dc
import math
import os
import queue
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterable, Iterator

from drake_vs.errors import ConfigError
from drake_vs.interrupts import clear_stop, request_stop

# The stall warning's floor, seconds: the default of StallPolicy.warn_s and
# DaskConfig.stall_warning_s.
STALL_WARNING_S = 60.0
# Linux's prctl option that sends a signal to a process when its parent thread ends.
PR_SET_PDEATHSIG = 1


class StudyStalledError(ConfigError):
    """No batch finished within the stop time; the runs stored so far are kept."""


class StudyStoppedError(ConfigError):
    """The workers cannot go on (one died); the runs stored so far are kept."""


@dc.dataclass(frozen=True)
class StallPolicy:
    """When a study that waits warns, and when it stops."""

    # Seconds without a finished batch before the first warning, at least; None: no warning.
    warn_s: float | None = STALL_WARNING_S
    # The warning also waits this many times the longest wait for a batch so far.
    factor: float = 5.0
    # Seconds without a finished batch after which the study stops with an error (the runs
    # stored so far are kept; a new start resumes); None: wait on.
    stop_s: float | None = None


def seconds(value: float) -> str:
    """``value`` seconds, as a person would read them."""
    return f"{value:.0f} s" if value < 120 else f"{value / 60:.1f} min"


def warn_line(message: str) -> None:
    """One line on stderr, above the progress bar."""
    from tqdm import tqdm

    tqdm.write(message, file=sys.stderr)


class Watchdog:
    """Times the waits for batches; warns, or stops the study, when one lasts too long."""

    def __init__(self, policy: StallPolicy, *, diagnose: Callable[[], str],
                 warn: Callable[[str], None] = warn_line,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self.policy, self.diagnose, self.warn, self.clock = policy, diagnose, warn, clock
        self.last = clock()
        self.longest = 0.0  # the longest wait for a batch so far, seconds
        self.warnings = 0  # warnings given since the last finished batch

    def finished(self) -> None:
        """A batch finished."""
        now = self.clock()
        self.longest = max(self.longest, now - self.last)
        self.last, self.warnings = now, 0

    def stall_s(self) -> float | None:
        """Seconds without a finished batch before the first warning; None: never."""
        if self.policy.warn_s is None:
            return None
        return max(self.policy.warn_s, self.policy.factor * self.longest)

    def _next_s(self) -> float:
        """Seconds after the last finished batch at which ``check`` has something to do."""
        stall = self.stall_s()
        times = [stall * 2**self.warnings] if stall is not None else []
        if self.policy.stop_s is not None:
            times.append(self.policy.stop_s)
        return min(times, default=math.inf)

    def timeout(self) -> float | None:
        """How long to wait for the next batch before calling ``check``; None: for ever."""
        due = self._next_s()
        return None if math.isinf(due) else max(0.05, due - (self.clock() - self.last))

    def check(self) -> None:
        """Warn, or stop, if the wait has lasted long enough.

        Raises:
            StudyStalledError: after ``stop_s`` without a finished batch.
        """
        waited = self.clock() - self.last
        stop = self.policy.stop_s
        if stop is not None and waited >= stop:
            raise StudyStalledError(f"no batch of runs finished in {seconds(waited)} (the stop "
                               f"time): {self.diagnose()}; the runs stored so far are kept "
                               "and a new start resumes")
        if self.policy.warn_s is not None and waited >= self._next_s():
            self.warnings += 1
            so_far = (f"the longest wait for one so far: {seconds(self.longest)}"
                      if self.longest else "none has finished yet")
            self.warn(f"drake-vs: warning: no batch of runs has finished for "
                      f"{seconds(waited)} ({so_far}); {self.diagnose()}")


def each_finished(futures: Iterable, watchdog: Watchdog) -> Iterator:
    """``futures`` (of ``concurrent.futures`` or Dask), each once, as they finish, telling
    ``watchdog`` of each; ``watchdog.check`` whenever a wait of its ``timeout()`` ends with
    none. Each future reports itself to a queue when it finishes, so a wait costs the same
    however many batches are pending (a ``wait`` on the pending set is linear in it)."""
    futures = list(futures)
    finished: queue.SimpleQueue = queue.SimpleQueue()
    for future in futures:
        future.add_done_callback(finished.put)
    for _ in futures:
        while True:
            try:
                future = finished.get(timeout=watchdog.timeout())
                break
            except queue.Empty:
                watchdog.check()
        watchdog.finished()
        yield future


@contextlib.contextmanager
def watching(watchdog: Watchdog) -> Iterator[None]:
    """Check ``watchdog`` from a thread of its own while the block runs the batches in this
    thread (which calls ``watchdog.finished``): its warnings come while a run goes on, and
    its stop ends the run under way at its next step (drake_vs.interrupts.request_stop), as
    a StudyStalledError."""
    ended = threading.Event()

    def watch() -> None:
        while not ended.wait(watchdog.timeout()):
            try:
                watchdog.check()
            except StudyStalledError as error:
                request_stop(error)
                return

    thread = threading.Thread(target=watch, name="drake_vs_watchdog", daemon=True)
    thread.start()
    try:
        yield
    finally:
        ended.set()
        thread.join()
        clear_stop()


def die_with_parent(parent: int) -> None:
    """A worker process's initializer: end when ``parent`` ends (Linux), ignore Ctrl-C (the
    study ends its workers itself)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if sys.platform.startswith("linux"):
        with contextlib.suppress(OSError, AttributeError):
            ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGTERM)
    if os.getppid() != parent:  # the parent ended before the signal was asked for
        os._exit(1)
