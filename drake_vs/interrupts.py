"""Ctrl-C during a run: told apart from a ``KeyboardInterrupt`` that a law raises, and
passed on to a run in another thread.

Python turns SIGINT into ``KeyboardInterrupt`` in the main thread only, wherever that thread
is, often inside a law's calc. ``counting_ctrl_c`` counts the SIGINTs that arrive during a
run (it wraps Python's default handler, which still raises), so ``is_ctrl_c`` can tell the
user's Ctrl-C (re-raised: the command stops) from a law's own ``raise KeyboardInterrupt``
(the law's failure: the run ends ``law_error``). In any other thread, and where SIGINT is
ignored (a study's workers), no Ctrl-C can arrive, so every ``KeyboardInterrupt`` is a law's.

A run in the rendering thread cannot receive Ctrl-C: the main thread, waiting for it, asks
it to stop with ``request_stop``, and the run's monitor calls ``raise_if_stop_requested``
at every step, so the run ends before the program does (a program that ends while VTK
renders in another thread aborts). A study's watchdog stops a run in this process the same
way (drake_vs.studies.watchdog.watching).

What must not be cut short (a cluster's start or close, ending a pool, waiting for the
rendering thread) runs in ``ctrl_c_held``: a Ctrl-C then takes effect as the block ends, so
none is lost at any moment of a command (docs/command-line.md#exit-status-and-errors). One
that lands while the garbage collector runs a weakref callback or a ``__del__``, where
Python can only ignore its ``KeyboardInterrupt``, is sent again (``no_ctrl_c_lost``).
"""

from __future__ import annotations

import _thread
import contextlib
import os
import signal
import sys
import threading
from collections.abc import Callable, Iterator
from typing import Any

from drake_vs.errors import ConfigError

_received = 0  # SIGINTs received while counting_ctrl_c was active
_held = 0  # SIGINTs held back by ctrl_c_held blocks
_stop = threading.Event()
_stop_error: BaseException | None = None  # what raise_if_stop_requested raises (None: Ctrl-C)


def _count_then_interrupt(signum, frame) -> None:
    global _received
    _received += 1
    signal.default_int_handler(signum, frame)


def _in_main_thread() -> bool:
    return threading.current_thread() is threading.main_thread()


@contextlib.contextmanager
def counting_ctrl_c() -> Iterator[None]:
    """Count SIGINTs during the block (in the main thread, over Python's default handler;
    a program's own handler is left alone)."""
    if not _in_main_thread() or signal.getsignal(signal.SIGINT) not in (
            signal.default_int_handler, _count_then_interrupt):
        yield
        return
    previous = signal.signal(signal.SIGINT, _count_then_interrupt)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _hold(signum, frame) -> None:
    global _held
    _held += 1


@contextlib.contextmanager
def ctrl_c_held(*, starts_processes: bool = False) -> Iterator[None]:
    """A Ctrl-C during the block (in the main thread) takes effect as it ends, as a
    ``KeyboardInterrupt`` (one instead of an exception the block raises): a wait in it is not
    cut short, and no Ctrl-C is lost. SIGINT is blocked meanwhile, so the threads started in
    the block, and the processes that they or it start, begin with it blocked: never
    interrupted (a process also ignores it as soon as it can, e.g. a study's workers).

    Args:
        starts_processes: the block starts processes through multiprocessing, whose
            resource tracker is then started first (starting it unblocks SIGINT in the
            thread that starts it, and in every thread and process started from that one).
    """
    if not _in_main_thread():
        yield
        return
    if starts_processes:
        from multiprocessing import resource_tracker

        resource_tracker.ensure_running()
    previous = signal.getsignal(signal.SIGINT)
    holding = callable(previous)  # an ignored Ctrl-C stays ignored
    mask = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    if holding:  # one taken by another thread (it is blocked in this one only) is counted
        signal.signal(signal.SIGINT, _hold)
    before = _held
    try:
        yield
    except KeyboardInterrupt:
        raise
    except BaseException:
        if _held > before:
            raise KeyboardInterrupt from None  # the user's Ctrl-C wins
        raise
    finally:
        if holding:
            signal.signal(signal.SIGINT, previous)
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)  # a pending one arrives now
    if _held > before:
        raise KeyboardInterrupt


def ctrl_c_count() -> int:
    """The SIGINTs counted so far (compare two readings)."""
    return _received


def is_ctrl_c(since: int) -> bool:
    """Whether a ``KeyboardInterrupt`` caught now is the user's Ctrl-C: one arrived since the
    count was ``since``, or it cannot be told (a program's own SIGINT handler)."""
    if not _in_main_thread():
        return False
    handler = signal.getsignal(signal.SIGINT)
    if handler is _count_then_interrupt:  # installed only while counting_ctrl_c is active
        return _received > since
    return handler not in (signal.SIG_IGN, _hold)  # held: none raises in the block


def raised_by_code(error: BaseException, since: int) -> bool:
    """Whether ``error``, caught from a plug-in's code, is that code's own failure: any
    exception, an exit, or a KeyboardInterrupt that no Ctrl-C since ``since`` caused."""
    return not isinstance(error, KeyboardInterrupt) or not is_ctrl_c(since)


def call_plug_in(function: Callable[[], Any], failure: Callable[[BaseException], str]) -> Any:
    """``function()``, code from outside the package (an import, a factory): what it raises,
    its ``sys.exit`` and its own KeyboardInterrupt included, is a ConfigError with the
    message ``failure(error)``; the user's Ctrl-C goes on."""
    since = ctrl_c_count()
    with counting_ctrl_c():
        try:
            return function()
        except (Exception, SystemExit, KeyboardInterrupt) as error:
            if not raised_by_code(error, since):
                raise
            message = failure(error)
    raise ConfigError(message)


def request_stop(error: BaseException | None = None) -> None:
    """Ask the run under way, in whichever thread, to stop at its next step: it raises
    ``error`` (None: KeyboardInterrupt, for a Ctrl-C that the main thread received)."""
    global _stop_error
    _stop_error = error
    _stop.set()


def clear_stop() -> None:
    """Forget a stop that was asked for (the call it was for has ended)."""
    global _stop_error
    _stop.clear()
    _stop_error = None


def raise_if_stop_requested() -> None:
    """Raise what ``request_stop`` was given, in a run that it asked to stop."""
    if _stop.is_set():
        if _stop_error is not None:
            raise _stop_error
        raise KeyboardInterrupt("the run was stopped by a Ctrl-C in the main thread")


@contextlib.contextmanager
def no_ctrl_c_lost() -> Iterator[None]:
    """During the block, a Ctrl-C whose ``KeyboardInterrupt`` Python could only ignore (it
    came while the main thread ran a weakref callback or a ``__del__``, and would print
    "Exception ignored in ...") is sent again, from a new thread, so that it lands in the
    code that runs next and stops the command."""
    previous = sys.unraisablehook

    def hook(unraisable) -> None:
        if isinstance(unraisable.exc_value, KeyboardInterrupt) and _in_main_thread():
            # (threading's start would wait for the thread, and the Ctrl-C land in the wait.)
            _thread.start_new_thread(os.kill, (os.getpid(), signal.SIGINT))
            return
        previous(unraisable)

    sys.unraisablehook = hook
    try:
        yield
    finally:
        sys.unraisablehook = previous
