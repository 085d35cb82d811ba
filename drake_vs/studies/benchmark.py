"""Sweeps of laws × tasks × amounts: typed study configs, a process pool, a resumable cache.

A study runs every law on every task's amounts (SPEC §6), each run a Scenario. A run's result
is cached as a JSON file named by a hash of its Scenario and of this package's source, so a
second call only re-reads it, and a killed study resumes where it stopped. Every file is
written atomically (a temporary file in the same folder, then a rename).
"""

import csv
import dataclasses as dc
import hashlib
import io
import json
import math
import os
import sys
import time
from collections.abc import Iterable
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from multiprocessing import get_context
from pathlib import Path

import numpy as np
from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed

from drake_vs.config import ConfigError, Scenario, layer_yaml, scenario_with
from drake_vs.files import write_bytes_atomically, write_text_atomically
from drake_vs.methods import METHODS, check_methods
from drake_vs.studies.arm import ArmStudy
from drake_vs.tasks import TASKS

# The laws of the paper's own panels (its Figs. 2–7).
PAPER_METHODS = ["pbvs", "shortest-path", "deguchi"]


@dc.dataclass
class TaskSweep:
    """One task and its amounts."""

    task: str = "optical-axis-rotation"
    # The amounts, in the task's unit; None for SPEC §6's default sweep.
    amounts: list[float] | None = None

    def resolved_amounts(self) -> list[float]:
        if self.amounts is None:
            return [float(a) for a in TASKS[self.task].sweep()]
        return [float(a) for a in self.amounts]


def _default_sweeps() -> list[TaskSweep]:
    return [TaskSweep(task=task) for task in TASKS]


@dc.dataclass
class Study:
    """A benchmark study: which laws, which tasks and amounts, on which set-up."""

    # Every law to run (the extended panels).
    methods: list[str] = dc.field(default_factory=lambda: list(METHODS))
    # The laws of the paper's panels (a subset of methods).
    paper_methods: list[str] = dc.field(default_factory=lambda: list(PAPER_METHODS))
    tasks: list[TaskSweep] = dc.field(default_factory=_default_sweeps)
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
        for scenario in (*self.scenarios(), *self.trajectory_scenarios()):
            scenario.validate()
        if self.arm is not None:
            self.arm.validate()

    def scenarios(self) -> list[Scenario]:
        """Every run of the study, in table order: task, then amount, then law."""
        return [
            scenario_with(self.scenario, method=method, task=sweep.task, amount=amount)
            for sweep in self.tasks
            for amount in sweep.resolved_amounts()
            for method in self.methods
        ]

    def trajectory_scenarios(self) -> list[Scenario]:
        """The runs of the paper's Fig. 7, one per paper law."""
        return [
            scenario_with(self.scenario, method=method, task=self.trajectory_task,
                          amount=self.trajectory_amount)
            for method in self.paper_methods
        ]


def load_study(*, filename: str | Path | None = None,
               data: str | Iterable[str] | None = None) -> Study:
    """A Study from defaults, then a YAML file, then YAML text(s) (``yaml_load_typed``).

    Raises:
        ConfigError: for a missing file, an unknown field or a wrong type.
    """
    texts = [data] if isinstance(data, str) else list(data or [])
    return layer_yaml(Study, Study(), filename=filename, texts=texts,
                      what="study configuration")


# What only presents results or takes commands: editing it does not invalidate cached runs.
NOT_SIMULATING = {"presentation", "cli.py"}


def code_fingerprint() -> str:
    """A hash of the source that simulates: a cached run is reused only by the same code."""
    digest = hashlib.sha256()
    package = Path(__file__).resolve().parents[1]
    for path in sorted(package.rglob("*.py")):
        if NOT_SIMULATING & {path.relative_to(package).parts[0]}:
            continue
        digest.update(path.relative_to(package).as_posix().encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def run_key(scenario: Scenario, fingerprint: str) -> str:
    """The cache key of a run: its whole configuration and the code that runs it."""
    text = yaml_dump_typed(scenario)
    return hashlib.sha256(f"{fingerprint}\n{text}".encode()).hexdigest()[:24]


# Columns of the table: configuration, then SPEC §5 metrics, then run statistics. Wall time
# is kept in each cached record but not in the table, which is then the same on every run.
CONFIG_COLUMNS = ["task", "amount", "method", "estimator"]
METRIC_COLUMNS = [
    "time_to_convergence_s", "max_feature_excursion_px", "max_camera_excursion_m",
    "max_camera_rotation_deg", "path_length_ratio", "max_path_deviation_m",
    "features_left_image", "termination",
]
EXTRA_COLUMNS = [
    "initial_feature_excursion_px", "final_mean_pixel_error_px", "simulated_time_s",
    "integrator_steps", "derivative_evaluations", "key",
]
TABLE_COLUMNS = CONFIG_COLUMNS + METRIC_COLUMNS + EXTRA_COLUMNS


def summarise_run(scenario: Scenario) -> dict:
    """Run one Scenario; its summary record (what the cache keeps)."""
    return _summary(_simulate(scenario), scenario)


def _simulate(scenario: Scenario):
    from drake_vs.simulate import run

    return run(scenario=scenario)


def _summary(result, scenario: Scenario) -> dict:
    return result.summary()


def run_one(scenario_yaml: str, with_trajectory: bool) -> tuple[dict, dict | None]:
    """Worker: run one Scenario given as YAML; its summary, and its trajectories if asked."""
    scenario = yaml_load_typed(schema=Scenario, data=scenario_yaml, defaults=Scenario())
    result = _simulate(scenario)
    summary = _summary(result, scenario)
    trajectory = None
    if with_trajectory:
        trajectory = {"t": result.t, "image_points": result.image_points,
                      "s_star": result.s_star, "p_WC": result.p_WC, "q_WC": result.q_WC}
    return summary, trajectory


class Progress:
    """A one-line progress bar on stderr (a line per tenth when stderr is not a terminal)."""

    def __init__(self, total: int, done: int, label: str) -> None:
        self.total, self.done, self.label = total, done, label
        self._tty = sys.stderr.isatty()
        self._last_tenth = -1
        self._start = time.perf_counter()
        self.show()

    def advance(self) -> None:
        self.done += 1
        self.show()

    def show(self) -> None:
        fraction = self.done / self.total if self.total else 1.0
        tenth = int(fraction * 10)
        if not self._tty and tenth == self._last_tenth and self.done != self.total:
            return
        self._last_tenth = tenth
        bar = "#" * int(fraction * 30)
        elapsed = time.perf_counter() - self._start
        line = f"{self.label} [{bar:<30s}] {self.done}/{self.total} runs, {elapsed:.1f} s"
        end = "\r" if self._tty and self.done < self.total else "\n"
        print(line, end=end, file=sys.stderr, flush=True)


@dc.dataclass
class StudyResults:
    """What a study produced: table rows (dicts with TABLE_COLUMNS) and trajectories."""

    rows: list[dict]
    trajectories: dict[str, dict[str, np.ndarray]]  # method → arrays, for Fig. 7
    ran: int  # runs simulated now (the others came from the cache)
    wall_time_s: float


def record_path(cache: Path, key: str) -> Path:
    return cache / f"{key}.json"


def _trajectory_path(cache: Path, key: str) -> Path:
    return cache / f"{key}.npz"


def _write_trajectory(path: Path, arrays: dict[str, np.ndarray]) -> None:
    import io

    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    write_bytes_atomically(path, buffer.getvalue())


def run_scenarios(scenarios: list[Scenario], *, results_dir: Path, workers: int,
                  label: str = "runs", trajectory_scenarios: Iterable[Scenario] = ()
                  ) -> tuple[list[dict], list[dict[str, np.ndarray]], int]:
    """Run every scenario not cached under ``results_dir/cache``; (the record of each
    scenario with its ``key``, the trajectories of ``trajectory_scenarios``, runs simulated).
    """
    cache = results_dir / "cache"
    cache.mkdir(parents=True, exist_ok=True)
    for leftover in cache.glob(".*"):  # temporary files of a write that was killed
        leftover.unlink(missing_ok=True)
    fingerprint = code_fingerprint()
    trajectory_scenarios = list(trajectory_scenarios)
    jobs: dict[str, tuple[Scenario, bool]] = {}
    for scenario in scenarios:
        jobs.setdefault(run_key(scenario, fingerprint), (scenario, False))
    for scenario in trajectory_scenarios:
        jobs[run_key(scenario, fingerprint)] = (scenario, True)
    missing = {
        key: job for key, job in jobs.items()
        if not record_path(cache, key).exists()
        or (job[1] and not _trajectory_path(cache, key).exists())
    }
    progress = Progress(len(jobs), len(jobs) - len(missing), label)
    if missing:
        _run_in_pool(missing, workers or os.cpu_count() or 1, cache, progress)
    records = []
    for scenario in scenarios:
        key = run_key(scenario, fingerprint)
        records.append(json.loads(record_path(cache, key).read_text(encoding="utf-8"))
                       | {"key": key})
    trajectories = []
    for scenario in trajectory_scenarios:
        with np.load(_trajectory_path(cache, run_key(scenario, fingerprint))) as data:
            trajectories.append({name: data[name] for name in data.files})
    return records, trajectories, len(missing)


def execute(study: Study, *, results_dir: Path, label: str = "runs") -> StudyResults:
    """Run every run of the study that is not cached under ``results_dir/cache``.

    Raises:
        ConfigError: for an invalid study (before anything runs).
    """
    study.validate()
    start = time.perf_counter()
    records, trajectories, ran = run_scenarios(
        study.scenarios(), results_dir=results_dir, workers=study.workers, label=label,
        trajectory_scenarios=study.trajectory_scenarios())
    rows = [{column: record.get(column) for column in TABLE_COLUMNS} for record in records]
    by_method = {scenario.method: trajectory for scenario, trajectory
                 in zip(study.trajectory_scenarios(), trajectories, strict=True)}
    return StudyResults(rows, by_method, ran, time.perf_counter() - start)


def store(cache: Path, key: str, summary: dict, trajectory: dict | None) -> None:
    if trajectory is not None:  # the trajectory first: a record means the run is complete
        _write_trajectory(_trajectory_path(cache, key), trajectory)
    write_text_atomically(record_path(cache, key), json.dumps(summary, allow_nan=False))


# Each run leaves ~0.7 MB (free camera) to ~1.1 MB (arm) behind in pydrake's Python systems,
# which only a new process frees: a pool serves at most this many runs per worker, then a
# fresh pool takes the rest. (``max_tasks_per_child`` would do it, but deadlocks the pool on
# Python 3.11.)
RUNS_PER_WORKER = 400


def _run_in_pool(jobs: dict[str, tuple[Scenario, bool]], workers: int, cache: Path,
                 progress: Progress) -> None:
    items = [(key, yaml_dump_typed(scenario), trajectory)
             for key, (scenario, trajectory) in jobs.items()]
    if workers == 1 and len(items) <= RUNS_PER_WORKER:  # in this process
        for key, text, trajectory in items:
            store(cache, key, *run_one(text, trajectory))
            progress.advance()
        return
    batch = workers * RUNS_PER_WORKER
    for first in range(0, len(items), batch):
        with ProcessPoolExecutor(max_workers=workers,
                                 mp_context=get_context("spawn")) as pool:
            pending = {pool.submit(run_one, text, trajectory): key
                       for key, text, trajectory in items[first:first + batch]}
            while pending:
                done, _ = wait(pending, return_when=FIRST_COMPLETED)
                for future in done:
                    key = pending.pop(future)
                    store(cache, key, *future.result())
                    progress.advance()


def format_cell(value) -> str:
    """CSV text of a table value: empty for None, repr-exact for floats."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else ""
    return str(value)


def columns_csv(rows: Iterable[dict], columns: list[str]) -> str:
    """A tidy CSV of ``columns``, one line per row (``format_cell``; quoted where needed)."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(columns)
    for row in rows:
        writer.writerow([format_cell(row.get(column)) for column in columns])
    return buffer.getvalue()


def table_csv(rows: Iterable[dict]) -> str:
    """The tidy table: one row per run, TABLE_COLUMNS."""
    return columns_csv(rows, TABLE_COLUMNS)
