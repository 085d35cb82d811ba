"""The errors that end a command with one line, shared by every layer."""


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
