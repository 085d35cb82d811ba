"""The ``drake-vs`` command line: a thin front end over the library (docs/command-line.md).

``main`` parses the arguments (``drake_vs.cli.arguments``), runs the command
(``drake_vs.cli.commands``) and turns an error into one line and an exit status;
``command_line``, the program, also ends the process so that a Ctrl-C at its very end is
one too. Importing this module loads no other module of the package (a few of Python's
own), so that a Ctrl-C as the program starts finds ``main`` already catching it.
"""

from __future__ import annotations

import atexit
import contextlib
import os
import signal
import sys
import threading
import warnings
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # argparse is imported where the arguments are parsed
    import argparse
    from collections.abc import Callable, Iterator
    from typing import NoReturn

__all__ = ["command_line", "main", "parser"]

INTERRUPTED = "drake-vs: interrupted"


def _command(name: str) -> Callable[[argparse.Namespace], int]:
    def command(args: argparse.Namespace) -> int:
        from drake_vs.interrupts import ctrl_c_held

        with ctrl_c_held():  # a Ctrl-C in pydrake's C++ start-up would print a traceback
            import pydrake.common  # noqa: F401 (every command needs it)
        from drake_vs.cli import commands

        return getattr(commands, f"{name}_command")(args)
    return command


# Each command's name → the function that runs it (its exit status).
COMMANDS = {name: _command(name) for name in (
    "run", "diagrams", "showcase", "reproduce", "experiment", "study", "plot", "replay",
    "laws")}


def parser() -> argparse.ArgumentParser:
    """The argument parser (drake_vs.cli.arguments.parser)."""
    from drake_vs.cli.arguments import parser as make

    return make()


@contextlib.contextmanager
def one_line_warnings() -> Iterator[None]:
    """drake_vs's own warnings printed as one line each, ``drake-vs: warning: …`` (and a
    renamed name's, a ``FutureWarning``, as ``drake-vs: notice: …``); others as Python does."""
    shown = warnings.showwarning

    def show(message, category, filename, lineno, file=None, line=None):
        if not category.__module__.startswith("drake_vs"):
            return shown(message, category, filename, lineno, file, line)
        word = "notice" if issubclass(category, FutureWarning) else "warning"
        print(f"drake-vs: {word}: {message}", file=sys.stderr if file is None else file)

    warnings.showwarning = show
    try:
        yield
    finally:
        warnings.showwarning = shown


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit status (2 for bad input, 130 for Ctrl-C)."""
    from drake_vs.interrupts import no_ctrl_c_lost

    with one_line_warnings(), no_ctrl_c_lost():
        return _main(argv)


def _main(argv: list[str] | None) -> int:
    try:
        from drake_vs.errors import ConfigError, RenderError, raised_while_interrupted

        args = parser().parse_args(argv)
        command = COMMANDS[args.command]
        try:
            return command(args)
        except Exception as error:
            if raised_while_interrupted(error):  # e.g. a clean-up that failed after Ctrl-C
                raise KeyboardInterrupt from None
            if isinstance(error, BrokenPipeError):  # the reader has gone (drake-vs laws | head)
                os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
                return 1
            if isinstance(error, ConfigError | RenderError | OSError):
                print(f"drake-vs: error: {error}", file=sys.stderr)
                return 2
            raise
    except KeyboardInterrupt:  # every file is written atomically: nothing is half-written
        signal.signal(signal.SIGINT, signal.SIG_IGN)  # a second Ctrl-C while this ends
        print(INTERRUPTED, file=sys.stderr)
        return 130


def command_line() -> NoReturn:
    """The ``drake-vs`` program: ``main``, then the end of the process as Python's would
    (its threads joined, its exit functions run, its output flushed), a Ctrl-C meanwhile
    counted, and ``os._exit``: past the point where Python's own end would leave Ctrl-C to
    kill the process (or print a traceback), a Ctrl-C still ends it as interrupted."""
    received = []
    try:
        status = main()
        if callable(signal.getsignal(signal.SIGINT)):  # not ignored (as it is after one)
            signal.signal(signal.SIGINT, lambda *_: received.append(True))
    except KeyboardInterrupt:  # one that came as main returned
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        print(INTERRUPTED, file=sys.stderr)
        status = 130
    except SystemExit as exiting:  # argparse's: --help, --version, a bad argument
        status = exiting.code if isinstance(exiting.code, int) else int(exiting.code is not None)
    threading._shutdown()  # as Python's end does first: wait for the threads not daemons
    atexit._run_exitfuncs()
    signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})  # none counted after this
    if received and status != 130:
        print(INTERRUPTED, file=sys.stderr)
        status = 130
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(OSError, ValueError):  # a reader gone, a stream closed
            stream.flush()
    os._exit(status)
