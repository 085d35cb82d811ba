"""The errors that end a command with one line, shared by every layer."""

import difflib
from collections.abc import Iterable


class ConfigError(ValueError):
    """A configuration that cannot be run; the message names the offending field."""


class RenderError(RuntimeError):
    """Graphviz is missing or failed."""


def raised_while_interrupted(error: BaseException) -> bool:
    """Whether a Ctrl-C is among the exceptions that ``error`` was raised while handling."""
    seen = set()
    while error is not None and id(error) not in seen:
        if isinstance(error, KeyboardInterrupt):
            return True
        seen.add(id(error))
        error = error.__context__
    return False


def did_you_mean(name: object, choices: Iterable[str]) -> str:
    """``"; did you mean 'x'?"`` for the choice closest to a misspelled name (difflib's
    similarity of at least 0.6), to end a one-line error with; "" when none is close."""
    if not isinstance(name, str):
        return ""
    close = difflib.get_close_matches(name, [str(choice) for choice in choices], n=1)
    return f"; did you mean {close[0]!r}?" if close else ""
