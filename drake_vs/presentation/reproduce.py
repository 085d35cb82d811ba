"""The main job: run a study and write its table, figures and report.

``reproduce(study, results_dir)`` writes, atomically, into ``results_dir``:
``runs.csv`` (one row per run), ``figures/fig<N>_<task>.{png,svg}`` (the paper's laws) and
``figures/fig<N>_<task>_all_laws.{png,svg}``, ``figures/fig7_<task>_trajectories.{png,svg}``,
and ``REPORT.md``; runs come from ``results_dir/cache`` when they are there.
"""

import dataclasses as dc
from pathlib import Path

from drake_vs.config.scenario import ConfigError
from drake_vs.files import write_text_atomically
from drake_vs.presentation.arm_report import arm_figure, arm_section
from drake_vs.presentation.experiments import EXPERIMENTS
from drake_vs.presentation.figures import FIGURES, task_figure, trajectory_figure
from drake_vs.presentation.findings import findings
from drake_vs.presentation.report import report_markdown
from drake_vs.studies.arm import ArmResults, run_arm_study
from drake_vs.studies.benchmark import Study, StudyResults, execute
from drake_vs.studies.sweeps import TaskSweep
from drake_vs.studies.tables import ARM_TABLE_COLUMNS, columns_csv, table_csv


@dc.dataclass
class Outputs:
    """The files a reproduction wrote, and its study's results."""

    table: Path
    report: Path
    figures: list[Path]
    results: StudyResults
    arm_table: Path | None = None
    arm_results: ArmResults | None = None


def figure_stem(task: str) -> str:
    return f"fig{FIGURES[task][0]}_{task.replace('-', '_')}"


def write_figures(study: Study, results: StudyResults, folder: Path) -> list[Path]:
    """The paper's panels and the all-laws panels for every task, and Fig. 7."""
    paths = []
    for sweep in study.tasks:
        stem = folder / figure_stem(sweep.task)
        paths += task_figure(results.rows, sweep.task, study.paper_methods, stem)
        paths += task_figure(results.rows, sweep.task, study.methods,
                             stem.with_name(stem.name + "_all_laws"))
    if results.trajectories:
        title = (f"Fig. 7: image trajectories, {study.trajectory_task.replace('-', ' ')} "
                 f"{study.trajectory_amount:g}")
        paths += trajectory_figure(
            results.trajectories, study.paper_methods, study.scenario.camera, title,
            folder / f"fig7_{study.trajectory_task.replace('-', '_')}_trajectories")
    return paths


def reproduce(study: Study, results_dir: Path) -> Outputs:
    """Run (or read from the cache) every run of ``study``; write table, figures, report.

    Raises:
        ConfigError: for an invalid study, before anything runs.
    """
    results_dir = Path(results_dir)
    results = execute(study, results_dir=results_dir)
    table = results_dir / "runs.csv"
    write_text_atomically(table, table_csv(results.rows))
    figures = write_figures(study, results, results_dir / "figures")
    found = findings(results.rows, results.trajectories)
    extra: list[str] = []
    arm_table = arm_results = None
    if study.arm is not None:
        arm_results, arm_table, arm_figures = write_arm_study(study, results_dir)
        figures += arm_figures
        extra = arm_section(study.arm, arm_results.rows, study.methods,
                            arm_figures[0].name, arm_results.wall_time_s, arm_results.ran)
    report = results_dir / "REPORT.md"
    write_text_atomically(report, report_markdown(
        study, results.rows, found, figures=[p.name for p in figures if p.suffix == ".png"],
        wall_time_s=results.wall_time_s, ran=results.ran, extra_sections=extra))
    return Outputs(table, report, figures, results, arm_table, arm_results)


def write_arm_study(study: Study, results_dir: Path
                    ) -> tuple[ArmResults, Path, list[Path]]:
    """Run (or read from the cache) the study's arm study; write ``arm_runs.csv`` and
    ``figures/arm_joint_limits``; (its results, the table, the figures)."""
    arm_results = run_arm_study(study.arm, study, results_dir=results_dir)
    table = results_dir / "arm_runs.csv"
    write_text_atomically(table, columns_csv(arm_results.rows, ARM_TABLE_COLUMNS))
    return arm_results, table, arm_figure(arm_results.rows, study.methods,
                                          results_dir / "figures" / "arm_joint_limits")


def figure_study(study: Study, task: str) -> Study:
    """The study restricted to one task (what an experiments/ script runs)."""
    sweeps = [s for s in study.tasks if s.task == task] or [TaskSweep(task=task)]
    return dc.replace(study, tasks=sweeps)


def experiment(study: Study, name: str, results_dir: Path) -> list[Path]:
    """Run one experiments/ script's sweep (cached) and write its figures; the paths."""
    task = EXPERIMENTS[name]
    if task == "arm":
        if study.arm is None:
            raise ConfigError("the arm_joint_limits experiment needs the study's arm: "
                              "it is null")
        _, table, figures = write_arm_study(study, Path(results_dir))
        return [table, *figures]
    if task is None:  # only the trajectory runs
        study = dc.replace(study, tasks=[TaskSweep(task=study.trajectory_task,
                                                   amounts=[study.trajectory_amount])])
        results = execute(study, results_dir=results_dir)
        title = (f"Fig. 7: image trajectories, {study.trajectory_task.replace('-', ' ')} "
                 f"{study.trajectory_amount:g}")
        return trajectory_figure(
            results.trajectories, study.paper_methods, study.scenario.camera, title,
            results_dir / "figures" / name)
    study = figure_study(study, task)
    results = execute(study, results_dir=results_dir)
    stem = results_dir / "figures" / figure_stem(task)
    return (task_figure(results.rows, task, study.paper_methods, stem)
            + task_figure(results.rows, task, study.methods,
                          stem.with_name(stem.name + "_all_laws")))
