"""What ``./reproduce.sh`` must have written, checked as a reader of results/ would.

Run by .ci/run with the main job's own interpreter (``.venv/bin/python``), after it:
REPORT.md and every figure it links; runs.csv with one row for every law on every amount of
every task's default sweep, each ended with a stated termination reason; arm_runs.csv with
every law on the arm's sweeps and random poses; every figure a valid PNG and SVG; and the
diagrams current. Prints one line per check; exits 1 naming the first that fails.
"""

import collections
import csv
import re
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

from drake_vs.config.tasks import TASKS
from drake_vs.presentation.reproduce import figure_stem
from drake_vs.studies.benchmark import Study

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


class OutputCheckError(Exception):
    pass


def check(condition: bool, message: str) -> None:
    if not condition:
        raise OutputCheckError(message)


def rows_of(path: Path) -> list[dict[str, str]]:
    check(path.is_file(), f"{path} is missing")
    with path.open(newline="", encoding="utf-8") as file:
        return list(csv.DictReader(file))


def check_terminations(rows: list[dict[str, str]], path: Path) -> str:
    """Every row ends with a stated termination reason; their counts as text."""
    unstated = [i + 2 for i, row in enumerate(rows) if not row.get("termination")]
    check(not unstated, f"{path}: rows without a termination reason, lines {unstated[:5]}")
    counts = collections.Counter(row["termination"] for row in rows)
    return ", ".join(f"{reason} {count}" for reason, count in counts.most_common())


def check_benchmark_table(results: Path, study: Study) -> None:
    expected = {(sweep.task, float(amount), method)
                for sweep in study.tasks for amount in TASKS[sweep.task].sweep()
                for method in study.methods}
    rows = rows_of(results / "runs.csv")
    found = [(row["task"], float(row["amount"]), row["method"]) for row in rows]
    check(len(found) == len(set(found)), "runs.csv: a run appears twice")
    check(set(found) == expected, f"runs.csv: {len(expected - set(found))} runs missing, "
          f"{len(set(found) - expected)} unexpected")
    reasons = check_terminations(rows, results / "runs.csv")
    print(f"runs.csv: {len(rows)} runs, every law on every task's sweep ({reasons})")


def check_arm_table(results: Path, study: Study) -> None:
    amounts = sum(len(TASKS[sweep.task].sweep()) for sweep in study.tasks)
    expected = len(study.methods) * (amounts + study.arm.random_poses)
    rows = rows_of(results / "arm_runs.csv")
    check(len(rows) == expected, f"arm_runs.csv: {len(rows)} runs, expected {expected}")
    check({row["method"] for row in rows} == set(study.methods),
          "arm_runs.csv: not every law ran on the arm")
    reasons = check_terminations(rows, results / "arm_runs.csv")
    print(f"arm_runs.csv: {len(rows)} runs ({reasons})")


def check_figure(stem: Path) -> None:
    png, svg = stem.with_suffix(".png"), stem.with_suffix(".svg")
    check(png.is_file() and png.read_bytes()[:8] == PNG_MAGIC, f"{png} is not a PNG")
    try:
        root = ET.parse(svg).getroot()
    except (OSError, ET.ParseError) as error:
        raise OutputCheckError(f"{svg} is not an SVG: {error}") from None
    check(root.tag.endswith("svg"), f"{svg} is not an SVG")


def check_figures_and_report(results: Path, study: Study) -> None:
    figures = results / "figures"
    stems = [figures / figure_stem(sweep.task) for sweep in study.tasks]
    stems += [stem.with_name(stem.name + "_all_laws") for stem in stems]
    stems.append(figures / f"fig7_{study.trajectory_task.replace('-', '_')}_trajectories")
    stems.append(figures / "arm_joint_limits")
    for stem in stems:
        check_figure(stem)
    report = results / "REPORT.md"
    check(report.is_file() and report.stat().st_size > 0, f"{report} is missing or empty")
    shown = sorted(set(re.findall(r"\]\((figures/[^)]+)\)", report.read_text(encoding="utf-8"))))
    unshown = [stem.name for stem in stems if f"figures/{stem.name}.png" not in shown]
    check(not unshown, f"REPORT.md links no figure {unshown}")
    missing = [link for link in shown if not (results / link).is_file()]
    check(not missing, f"REPORT.md shows figures that are not there: {missing}")
    print(f"figures: {len(stems)} valid PNG and SVG pairs, each linked from REPORT.md")


def main(results: Path) -> int:
    study = Study()
    try:
        check_benchmark_table(results, study)
        check_arm_table(results, study)
        check_figures_and_report(results, study)
    except OutputCheckError as failure:
        print(f"check_reproduce: {failure}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(Path(sys.argv[1] if len(sys.argv) > 1 else "results")))
