"""Checking a configuration's values against its dataclasses' field types, one line per error.

YAML loading (``yaml_load_typed``) checks types itself; a configuration built in Python
(``Scenario(gain="2")``, ``scenario_with(camera=3)``) is checked here, so that the Python API
raises the same ``ConfigError`` as the command line. numpy's scalars count as the Python
numbers they stand for; a boolean is only ``True`` or ``False`` (never the text ``"no"``).
"""

from __future__ import annotations

import dataclasses as dc
import functools
import numbers
import types
import typing
from typing import Any

import numpy as np
from pydrake.common.schema import Transform
from pydrake.math import RigidTransform

from drake_vs.errors import ConfigError

_NONE = type(None)


@functools.cache
def _hints(cls: type) -> dict[str, Any]:
    return typing.get_type_hints(cls)


def _describe(hint: Any) -> str:
    """A type hint in words."""
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if origin in (typing.Union, types.UnionType):
        words = [_describe(a) for a in args if a is not _NONE]
        text = " or ".join(words)
        return f"{text} or null" if _NONE in args else text
    if origin is list:
        return f"a list of ({_describe(args[0])})" if args else "a list"
    return {bool: "true or false", int: "a whole number", float: "a number",
            str: "a text"}.get(hint, _article(getattr(hint, '__name__', str(hint))))


def _article(name: str) -> str:
    return f"{'an' if name[:1] in 'AEIOUaeiou' else 'a'} {name}"


def _matches(value: Any, hint: Any) -> bool:
    """Whether ``value`` has the type ``hint`` (elements of lists included)."""
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if hint is Any:
        return True
    if origin in (typing.Union, types.UnionType):
        return any(_matches(value, a) for a in args)
    if hint is _NONE:
        return value is None
    if hint is bool:
        return isinstance(value, bool | np.bool_)
    if hint is int:
        return isinstance(value, numbers.Integral) and not isinstance(value, bool | np.bool_)
    if hint is float:
        return isinstance(value, numbers.Real) and not isinstance(value, bool | np.bool_)
    if origin is list:
        if not isinstance(value, list | tuple | np.ndarray):
            return False
        return not args or all(_matches(v, args[0]) for v in value)
    return isinstance(value, origin or hint)


def check_fields(config: Any, prefix: str = "") -> None:
    """Raise ConfigError naming the first field of the dataclass ``config`` (and of the
    dataclasses in it) whose value does not have the field's type."""
    for field in dc.fields(config):
        name, value = f"{prefix}{field.name}", getattr(config, field.name)
        hint = _hints(type(config))[field.name]
        if not _matches(value, hint):
            shown = repr(value)
            shown = shown if len(shown) <= 60 else shown[:57] + "..."
            raise ConfigError(f"{name} must be {_describe(hint)}, got {shown}")
        if dc.is_dataclass(value):
            check_fields(value, prefix=f"{name}.")


def fixed_pose(transform: Transform, name: str) -> RigidTransform:
    """The RigidTransform of a fixed (deterministic, finite) schema Transform.

    Raises:
        ConfigError: naming ``name`` for a random transform (``!UniformVector``, ``!Uniform``,
            ``!Gaussian``), a frame other than the default, or values that are not finite.
    """
    try:
        deterministic = transform.IsDeterministic()
    except (Exception, SystemExit) as error:  # Drake's failed checks may exit
        raise ConfigError(f"{name}: {str(error).strip().splitlines()[0]}") from None
    if not deterministic:
        raise ConfigError(f"{name} must be a fixed pose, not a random one (no !Uniform, "
                          "!UniformVector or !Gaussian)")
    if transform.base_frame not in (None, "", "world"):
        raise ConfigError(f"{name}: base_frame is not supported (got {transform.base_frame!r})")
    try:
        X = transform.GetDeterministicValue()
    except (Exception, SystemExit) as error:
        raise ConfigError(f"{name}: {str(error).strip().splitlines()[0]}") from None
    if not np.all(np.isfinite(X.GetAsMatrix4())):
        raise ConfigError(f"{name} must be finite")
    return X


def plain(config: Any) -> Any:
    """A dataclass configuration (or a dict of settings) with numpy scalars made Python
    numbers: ``config`` itself when it holds none, else a copy."""
    if dc.is_dataclass(config) and not isinstance(config, type):
        changed = {}
        for field in dc.fields(config):
            value = getattr(config, field.name)
            if field.init and (new := plain(value)) is not value:
                changed[field.name] = new
        return dc.replace(config, **changed) if changed else config
    if isinstance(config, np.bool_):
        return bool(config)
    if isinstance(config, np.integer):
        return int(config)
    if isinstance(config, np.floating):
        return float(config)
    if isinstance(config, np.ndarray):
        return [plain(v) for v in config]
    if isinstance(config, list | tuple):
        values = [plain(v) for v in config]
        unchanged = all(a is b for a, b in zip(values, config, strict=True))
        return config if unchanged else values
    if isinstance(config, dict):
        items = {key: plain(value) for key, value in config.items()}
        unchanged = all(items[key] is value for key, value in config.items())
        return config if unchanged else items
    return config

