"""Task sweeps: a task of Gans, Hutchinson & Corke (2003) and the amounts a study runs it at."""

import dataclasses as dc
from typing import Protocol

from drake_vs.config import Scenario
from drake_vs.tasks import TASKS


@dc.dataclass
class TaskSweep:
    """One task and its amounts."""

    task: str = "optical-axis-rotation"
    # The amounts, in the task's unit; None for the task's default sweep.
    amounts: list[float] | None = None

    def resolved_amounts(self) -> list[float]:
        if self.amounts is None:
            return [float(a) for a in TASKS[self.task].sweep()]
        return [float(a) for a in self.amounts]


def default_sweeps() -> list[TaskSweep]:
    """Every task at its default amounts."""
    return [TaskSweep(task=task) for task in TASKS]


class Sweeps(Protocol):
    """What another study takes from a benchmark study (drake_vs.studies.benchmark.Study):
    its laws, task sweeps, set-up and worker processes."""

    methods: list[str]
    tasks: list[TaskSweep]
    scenario: Scenario
    workers: int
