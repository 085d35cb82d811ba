"""The one-call entry point: ``run_task(method, task, amount, **overrides)``."""

from __future__ import annotations

from typing import Any

from drake_vs.config.scenario import scenario_with
from drake_vs.simulation.simulate import RunResult, run


def run_task(method: str, task: str, amount: float, **overrides: Any) -> RunResult:
    """Run one law on one task (docs/tasks.md) and return its metrics and trajectories.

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
