"""drake_vs: visual servo control as Drake block diagrams.

Implements the shortest-path visual servoing laws of Kyrki, Kragic and Christensen
(IROS 2004) beside PBVS, on the benchmark tasks of Gans, Hutchinson and Corke (2003).

The names below load on first use (PEP 562), so that ``import drake_vs.cli`` and
``drake-vs --help`` start without pydrake.
"""

import importlib

# Public name → the module that defines it.
_EXPORTS = {
    "ConfigError": "drake_vs.errors",
    "RunResult": "drake_vs.simulation.simulate",
    "Scenario": "drake_vs.config.scenario",
    "load_scenario": "drake_vs.config.scenario",
    "run": "drake_vs.simulation.simulate",
    "reproduce": "drake_vs.api",
    "run_study": "drake_vs.api",
    "run_task": "drake_vs.api",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> object:
    if name not in _EXPORTS:
        raise AttributeError(f"module 'drake_vs' has no attribute {name!r}")
    value = getattr(importlib.import_module(_EXPORTS[name]), name)
    globals()[name] = value  # once loaded, an ordinary attribute
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *_EXPORTS})
