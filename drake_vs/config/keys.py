"""An exact, canonical text of a typed configuration: equal texts for equal values.

It walks dataclasses and Drake's serialisable types (those with ``__fields__``, such as
``SimulatorConfig`` and ``schema.Transform``) field by field, naming each type (so that a
variant such as ``Rotation.Rpy`` differs from ``Rotation.AngleAxis``) and writing floats by
``repr`` (which round-trips exactly). It costs tens of µs where ``yaml_dump_typed`` costs
milliseconds, which matters once per run.
"""

from __future__ import annotations

import dataclasses as dc
import json
from typing import Any

import numpy as np


def _plain(value: Any) -> Any:
    """``value`` as JSON-ready lists, dicts and strings."""
    if value is None or isinstance(value, bool | int | str):
        return value
    if isinstance(value, float | np.floating):
        return repr(float(value))
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.ndarray):
        return [_plain(v) for v in value.tolist()]
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if dc.is_dataclass(value):
        names = [field.name for field in dc.fields(value)]
    else:
        fields = getattr(type(value), "__fields__", None)
        if fields is None:
            raise TypeError(f"no canonical form for a {type(value).__qualname__}")
        names = [field.name for field in fields]
    return [type(value).__qualname__, {name: _plain(getattr(value, name)) for name in names}]


def config_key(value: Any) -> str:
    """The canonical text of ``value`` (a dataclass of Drake-serialisable fields)."""
    return json.dumps(_plain(value), separators=(",", ":"), ensure_ascii=False)
