"""Task sweeps: a task of Gans, Hutchinson & Corke (2003) and the amounts a study runs it at;
and the checks that every study's configuration shares (counts, names, its number of runs).
"""

import dataclasses as dc
import math
from collections.abc import Iterable
from typing import Protocol

from drake_vs.config.fields import check_fields
from drake_vs.config.scenario import Scenario, scenario_with
from drake_vs.config.tasks import TASKS, check_task
from drake_vs.errors import ConfigError, did_you_mean
from drake_vs.loop.checks import check_scenario as check_scenario_runs
from drake_vs.loop.methods import check_methods

# The most runs a study makes unless its max_runs is raised: each run is a RunSpec in memory
# (and a row of the table) before anything runs, and takes about 30 ms of a core.
MAX_RUNS = 1_000_000


@dc.dataclass
class TaskSweep:
    """One task and its amounts."""

    # The task, by name (docs/tasks.md).
    task: str = "optical-axis-rotation"
    # The amounts, in the task's unit; None for the task's default sweep.
    amounts: list[float] | None = None

    def validate(self, prefix: str = "") -> None:
        """Raise ConfigError naming the first invalid field (``prefix``: where it is)."""
        check_fields(self, prefix)
        if self.task not in TASKS:
            raise ConfigError(f"{prefix}task: unknown task {self.task!r}; choose one of: "
                              + ", ".join(TASKS) + did_you_mean(self.task, TASKS))
        if self.amounts is not None and not len(self.amounts):
            raise ConfigError(f"{prefix}amounts: {self.task} has no amounts (null for its "
                              "default sweep)")
        amounts = self.resolved_amounts()
        for amount in amounts:
            try:
                check_task(self.task, amount)
            except ValueError as error:
                raise ConfigError(f"{prefix}amounts: {error}") from None
        check_unique(amounts, f"{prefix}amounts")

    def resolved_amounts(self) -> list[float]:
        if self.amounts is None:
            return [float(a) for a in TASKS[self.task].sweep()]
        return [float(a) for a in self.amounts]


def default_sweeps() -> list[TaskSweep]:
    """Every task at its default amounts."""
    return [TaskSweep(task=task) for task in TASKS]


def check_sweeps(sweeps: list[TaskSweep], name: str) -> int:
    """Check a study's list of task sweeps (``name``: its field); the number of amounts."""
    if not sweeps:
        raise ConfigError(f"{name}: name at least one task")
    for i, sweep in enumerate(sweeps):
        sweep.validate(prefix=f"{name}[{i}].")
    check_unique([sweep.task for sweep in sweeps], name,
                 hint="give each task one sweep, with all its amounts")
    return sum(len(sweep.resolved_amounts()) for sweep in sweeps)


def yaml_texts(data, name: str = "data") -> list[str]:
    """A loader's ``data`` (YAML text, or a list of texts) as a list of texts.

    Raises:
        ConfigError: for anything else.
    """
    texts = [data] if isinstance(data, str) else data
    if texts is None:
        return []
    if not isinstance(texts, list | tuple):
        raise ConfigError(f"{name} must be YAML text or a list of YAML texts, got "
                          f"{type(data).__name__}")
    for i, text in enumerate(texts):
        if not isinstance(text, str):
            raise ConfigError(f"{name}[{i}] must be YAML text, got {type(text).__name__}")
    return list(texts)


def check_laws(names: list[str], name: str) -> None:
    """Raise ConfigError unless ``names`` (field ``name``) are laws, at least one, each once."""
    if not names:
        raise ConfigError(f"{name}: name at least one law")
    if len(names) > 1 and all(isinstance(n, str) and len(n) == 1 for n in names):
        raise ConfigError(f"{name} must be a list of laws, e.g. [{''.join(names)}]; got the "
                          f"letters {names!r}")
    try:
        check_methods(names)
    except ConfigError as error:
        raise ConfigError(f"{name}: {error}") from None
    check_unique(names, name)


def check_scenario(scenario: Scenario, name: str, **changes) -> None:
    """Validate ``scenario`` with a run's ``changes``; its errors prefixed by ``name``."""
    try:
        check_scenario_runs(scenario_with(scenario, **changes))
    except ConfigError as error:
        raise ConfigError(f"{name}: {error}") from None


def check_count(value: int, name: str, *, least: int = 1, most: int | None = None) -> None:
    """Raise ConfigError unless ``value`` (already a whole number) is in [least, most]."""
    if value < least or (most is not None and value > most):
        bound = f"in [{least}, {most}]" if most is not None else f">= {least}"
        raise ConfigError(f"{name} must be a whole number {bound}, got {value!r}")


def check_seed(value: int, name: str) -> None:
    """Raise ConfigError unless ``value`` is a seed numpy takes: 0 <= seed < 2**63."""
    check_count(value, name, least=0, most=2**63 - 1)


def check_finite(value: float, name: str) -> None:
    if not math.isfinite(value):
        raise ConfigError(f"{name} must be finite, got {value!r}")


def check_unique(values: Iterable, name: str, hint: str = "") -> None:
    """Raise ConfigError naming the first value that ``values`` holds twice."""
    seen = set()
    for value in values:
        if value in seen:
            raise ConfigError(f"{name}: {value!r} appears twice" + (f"; {hint}" if hint else ""))
        seen.add(value)


def check_runs(runs: int, cause: str, limit: int, limit_field: str) -> None:
    """Raise ConfigError when a study's ``runs`` exceed ``limit`` (its field ``limit_field``),
    before a RunSpec is built; ``cause`` says what multiplies to that many."""
    if limit < 1:
        raise ConfigError(f"{limit_field} must be a whole number >= 1, got {limit!r}")
    if runs > limit:
        raise ConfigError(f"{cause} make {runs:,} runs, more than {limit_field} = {limit:,}; "
                          f"make the study smaller or raise {limit_field}")


class Sweeps(Protocol):
    """What another study takes from a benchmark study (drake_vs.studies.benchmark.Study):
    its laws, task sweeps, set-up and worker processes."""

    methods: list[str]
    tasks: list[TaskSweep]
    scenario: Scenario
    workers: int
