"""The main job's figures and report, from the benchmark study's results.

``benchmark_report`` writes, atomically: ``figures/fig<N>_<task>.{png,svg}`` (the paper's
laws) and ``figures/fig<N>_<task>_all_laws.{png,svg}``,
``figures/fig7_<task>_trajectories.{png,svg}``, the arm study's figure, and ``REPORT.md``.
The runs and the tables are the study's (``drake_vs.api.reproduce``).
"""

from pathlib import Path

from drake_vs.files import write_text_atomically
from drake_vs.presentation.arm_report import arm_figure, arm_section
from drake_vs.presentation.experiments import EXPERIMENTS
from drake_vs.presentation.figures import FIGURES, task_figure, trajectory_figure
from drake_vs.presentation.findings import findings
from drake_vs.presentation.report import report_markdown
from drake_vs.studies.arm import ArmResults
from drake_vs.studies.benchmark import Study, StudyResults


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


def benchmark_report(study: Study, results: StudyResults, arm_results: ArmResults | None,
                     folder: Path) -> list[Path]:
    """Write the benchmark's figures and ``REPORT.md`` (with the arm study's section when it
    ran) into ``folder``; the report's path, then the figures'."""
    folder = Path(folder)
    figures = write_figures(study, results, folder / "figures")
    found = findings(results.rows, results.trajectories)
    extra: list[str] = []
    if arm_results is not None:
        arm_figures = arm_report_figures(study, arm_results, folder)
        figures += arm_figures
        extra = arm_section(study.arm, arm_results.rows, study.methods,
                            arm_figures[0].name, arm_results.wall_time_s, arm_results.ran)
    report = folder / "REPORT.md"
    write_text_atomically(report, report_markdown(
        study, results.rows, found, figures=[p.name for p in figures if p.suffix == ".png"],
        wall_time_s=results.wall_time_s, ran=results.ran, extra_sections=extra))
    return [report, *figures]


def arm_report_figures(study: Study, arm_results: ArmResults, folder: Path) -> list[Path]:
    """The arm study's figure, ``figures/arm_joint_limits``."""
    return arm_figure(arm_results.rows, study.methods,
                      Path(folder) / "figures" / "arm_joint_limits")


def experiment_figures(study: Study, name: str, results: StudyResults, folder: Path
                       ) -> list[Path]:
    """The figures of one experiments/ script (not the arm's) from its study's results
    (``drake_vs.studies.benchmark.experiment_study``)."""
    task = EXPERIMENTS[name]
    if task is None:  # only the trajectory runs
        title = (f"Fig. 7: image trajectories, {study.trajectory_task.replace('-', ' ')} "
                 f"{study.trajectory_amount:g}")
        return trajectory_figure(
            results.trajectories, study.paper_methods, study.scenario.camera, title,
            Path(folder) / "figures" / name)
    stem = Path(folder) / "figures" / figure_stem(task)
    return (task_figure(results.rows, task, study.paper_methods, stem)
            + task_figure(results.rows, task, study.methods,
                          stem.with_name(stem.name + "_all_laws")))
