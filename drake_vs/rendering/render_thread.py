"""The one thread of a process in which every rendered loop and view is built, initialised
and run (docs/camera-realism.md#rendered-images)."""

import queue
import threading
from collections.abc import Callable
from typing import Any

from drake_vs.interrupts import clear_stop, ctrl_c_held, request_stop


class _RenderThread:
    """One daemon thread that runs what it is given, one call at a time: VTK's EGL context
    is current in the thread that made it and fails (EGL_BAD_ACCESS) in any other, and a
    Dask worker, for one, may run successive tasks in different threads. A daemon, so that
    an interrupted program does not wait for it."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._calls: queue.SimpleQueue = queue.SimpleQueue()
        self._thread: threading.Thread | None = None

    def run(self, function: Callable[[], Any]) -> Any:
        """``function()`` in the thread (the caller waits); its result or its exception."""
        if threading.current_thread() is self._thread:
            return function()
        with self._lock:
            if self._thread is None:
                self._thread = threading.Thread(target=self._serve, name="drake_vs_render",
                                                daemon=True)
                self._thread.start()
        done: queue.SimpleQueue = queue.SimpleQueue()
        ended = threading.Event()
        self._calls.put((function, done, ended))
        try:
            ok, value = done.get()
        except KeyboardInterrupt:  # Ctrl-C: the call ends first (a run at its next step)
            _wait_for_the_call(ended)
            raise
        if not ok:
            raise value
        return value

    def _serve(self) -> None:
        while True:
            function, done, ended = self._calls.get()
            try:
                done.put((True, function()))
            except BaseException as error:  # handed to the caller, who raises it
                done.put((False, error))
            finally:
                ended.set()


def _wait_for_the_call(ended: threading.Event) -> None:
    """Stop the call in the rendering thread and wait for it to end, further Ctrl-Cs
    held: a program that ends while VTK renders in another thread aborts. (An event, not
    the result queue: the Ctrl-C may have come just after the result was taken.)"""
    with ctrl_c_held():
        request_stop()
        try:
            ended.wait()
        finally:
            clear_stop()


_RENDER_THREAD = _RenderThread()


def in_render_thread(function: Callable[[], Any]) -> Any:
    """``function()`` in the process's one rendering thread, where every rendered loop and
    view is built, initialised and run (the caller waits)."""
    return _RENDER_THREAD.run(function)
