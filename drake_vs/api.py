"""The one-call entry point of SPEC §8: ``run_task(method, task, amount, **overrides)``."""

from __future__ import annotations

import dataclasses as dc
from typing import Any

from pydrake.common.yaml import yaml_dump

from drake_vs.config import ConfigError, Scenario, load_scenario
from drake_vs.simulate import RunResult, run


def scenario_with(base: Scenario | None = None, **overrides: Any) -> Scenario:
    """A Scenario with fields replaced; a dict value for a nested config is merged into it.

    Raises:
        ConfigError: for a field the Scenario does not have, or a value of the wrong type.
    """
    scenario = base if base is not None else Scenario()
    fields = {field.name for field in dc.fields(Scenario)}
    unknown = sorted(set(overrides) - fields)
    if unknown:
        raise ConfigError(
            f"unknown setting(s) {', '.join(unknown)}; valid: {', '.join(sorted(fields))}"
        )
    nested = {key: value for key, value in overrides.items() if isinstance(value, dict)}
    direct = {key: value for key, value in overrides.items() if key not in nested}
    scenario = dc.replace(scenario, **direct)
    if nested:
        scenario = load_scenario(data=yaml_dump(nested), defaults=scenario)
    return scenario


def run_task(method: str, task: str, amount: float, **overrides: Any) -> RunResult:
    """Run one law on one task (SPEC §6) and return its metrics and trajectories.

    Args:
        method: a law's name, e.g. ``"pbvs"`` or ``"shortest-path"``.
        task: a task's name, e.g. ``"optical-axis-rotation"``.
        amount: the task's amount, degrees or metres.
        **overrides: any other Scenario field, e.g. ``gain=2.0`` or
            ``simulator_config={"accuracy": 1e-8}``.

    Raises:
        ConfigError: for an unknown name, an invalid value or an unknown setting.
    """
    scenario = scenario_with(method=method, task=task, amount=amount, **overrides)
    return run(scenario=scenario)
