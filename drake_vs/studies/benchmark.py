"""The benchmark study: every law × the tasks and amounts of Gans, Hutchinson & Corke (2003).

A study runs every law on every task's amounts, each run a RunSpec of the study's set-up,
on a process pool (or any executor), through the run store (drake_vs.studies.store): a
second call only re-reads the runs, and a killed study resumes where it stopped. The laws
of the paper's own panels (Kyrki et al. 2004, Figs. 2–7) are a subset whose image
trajectories on one run are kept for its Fig. 7.
"""

import dataclasses as dc
import time
from collections.abc import Iterable
from pathlib import Path

import numpy as np

from drake_vs.config import Scenario, layer_yaml, scenario_with
from drake_vs.errors import ConfigError
from drake_vs.methods import METHODS, check_methods
from drake_vs.studies.arm import ArmStudy
from drake_vs.studies.executors import Executor, ProcessPool, run_specs
from drake_vs.studies.specs import RunSpec, setup_text
from drake_vs.studies.sweeps import TaskSweep, default_sweeps
from drake_vs.studies.tables import run_row
from drake_vs.tasks import TASKS

# The laws of the paper's own panels (its Figs. 2–7).
PAPER_METHODS = ["pbvs", "shortest-path", "deguchi"]


@dc.dataclass
class Study:
    """A benchmark study: which laws, which tasks and amounts, on which set-up."""

    # Every law to run (the extended panels).
    methods: list[str] = dc.field(default_factory=lambda: list(METHODS))
    # The laws of the paper's panels (a subset of methods).
    paper_methods: list[str] = dc.field(default_factory=lambda: list(PAPER_METHODS))
    tasks: list[TaskSweep] = dc.field(default_factory=default_sweeps)
    # The set-up shared by every run; its method, task and amount are set per run.
    scenario: Scenario = dc.field(default_factory=Scenario)
    # The run whose image trajectories are drawn for each paper law (the paper's Fig. 7).
    trajectory_task: str = "general-motion"
    trajectory_amount: float = 60.0
    # Worker processes; 0 for one per core.
    workers: int = 0
    # Every law on an eye-in-hand PUMA 560 (drake_vs.studies.arm); None to leave it out.
    arm: ArmStudy | None = dc.field(default_factory=ArmStudy)

    def validate(self) -> None:
        """Raise ConfigError naming the first invalid field (every run's Scenario included)."""
        check_methods([*self.methods, *self.paper_methods])
        if not set(self.paper_methods) <= set(self.methods):
            raise ConfigError("paper_methods must be among methods")
        if not self.tasks:
            raise ConfigError("tasks: a study needs at least one task")
        if not (isinstance(self.workers, int) and self.workers >= 0):
            raise ConfigError(f"workers must be a whole number >= 0, got {self.workers!r}")
        for sweep in self.tasks:
            if sweep.task not in TASKS:
                raise ConfigError(f"unknown task {sweep.task!r}; choose one of: "
                                  + ", ".join(TASKS))
            if not sweep.resolved_amounts():
                raise ConfigError(f"tasks: {sweep.task} has no amounts")
        for method, task, amount in (*self.runs(), *self.trajectory_runs()):
            scenario_with(self.scenario, method=method, task=task, amount=amount).validate()
        if self.arm is not None:
            self.arm.validate()

    def runs(self) -> list[tuple[str, str, float]]:
        """(method, task, amount) of every run, in table order: task, then amount, then law."""
        return [(method, sweep.task, amount) for sweep in self.tasks
                for amount in sweep.resolved_amounts() for method in self.methods]

    def trajectory_runs(self) -> list[tuple[str, str, float]]:
        """(method, task, amount) of the runs of the paper's Fig. 7, one per paper law."""
        return [(method, self.trajectory_task, float(self.trajectory_amount))
                for method in self.paper_methods]

    def specs(self) -> list[RunSpec]:
        """Every run's RunSpec, in table order."""
        base = setup_text(self.scenario)
        return [RunSpec.make(base, method=m, task=t, amount=a) for m, t, a in self.runs()]

    def trajectory_specs(self) -> list[RunSpec]:
        """The RunSpecs of the paper's Fig. 7, one per paper law."""
        base = setup_text(self.scenario)
        return [RunSpec.make(base, method=m, task=t, amount=a)
                for m, t, a in self.trajectory_runs()]


def load_study(*, filename: str | Path | None = None,
               data: str | Iterable[str] | None = None) -> Study:
    """A Study from defaults, then a YAML file, then YAML text(s) (``yaml_load_typed``).

    Raises:
        ConfigError: for a missing file, an unknown field or a wrong type.
    """
    texts = [data] if isinstance(data, str) else list(data or [])
    return layer_yaml(Study, Study(), filename=filename, texts=texts,
                      what="study configuration")


@dc.dataclass
class StudyResults:
    """What a study produced: table rows (dicts with the TABLE_COLUMNS) and trajectories."""

    rows: list[dict]
    trajectories: dict[str, dict[str, np.ndarray]]  # method → arrays, for Fig. 7
    ran: int  # runs simulated now (the others came from the store)
    wall_time_s: float


def execute(study: Study, *, results_dir: Path, label: str = "runs",
            executor: Executor | None = None) -> StudyResults:
    """Run every run of the study that is not in the store under ``results_dir/cache``.

    Args:
        study: the study (its arm study is run by drake_vs.studies.arm.run_arm_study).
        results_dir: its folder.
        label: the progress bar's label.
        executor: where to run (default: a ProcessPool of ``study.workers``).

    Raises:
        ConfigError: for an invalid study (before anything runs).
    """
    study.validate()
    start = time.perf_counter()
    outcome = run_specs(study.specs(), results_dir=results_dir,
                        executor=executor or ProcessPool(study.workers), label=label,
                        trajectory_specs=study.trajectory_specs())
    rows = [run_row(record, key) for key, record in zip(outcome.keys, outcome.records,
                                                          strict=True)]
    by_method = {method: trajectory for (method, _, _), trajectory
                 in zip(study.trajectory_runs(), outcome.trajectories, strict=True)}
    return StudyResults(rows, by_method, outcome.ran, time.perf_counter() - start)
