"""The one error a bad configuration raises, shared by every layer."""


class ConfigError(ValueError):
    """A configuration that cannot be run; the message names the offending field."""
