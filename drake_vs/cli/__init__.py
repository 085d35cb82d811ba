"""The ``drake-vs`` command line: a thin front end over the library (docs/command-line.md).

``main`` parses the arguments (``drake_vs.cli.arguments``), runs the command
(``drake_vs.cli.commands``) and turns an error into one line and an exit status.
"""

from __future__ import annotations

import contextlib
import os
import sys
import warnings
from collections.abc import Iterator

from drake_vs.cli import commands
from drake_vs.cli.arguments import parser
from drake_vs.errors import ConfigError, RenderError, raised_while_interrupted

__all__ = ["main", "parser"]

# Each command's name → the function that runs it (its exit status).
COMMANDS = {name: getattr(commands, f"{name}_command") for name in (
    "run", "diagrams", "showcase", "reproduce", "experiment", "study", "plot", "replay",
    "laws")}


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
    with one_line_warnings():
        return _main(argv)


def _main(argv: list[str] | None) -> int:
    try:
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
        import signal

        signal.signal(signal.SIGINT, signal.SIG_IGN)  # a second Ctrl-C while this ends
        print("drake-vs: interrupted", file=sys.stderr)
        return 130

