"""Nothing that users see cites the project's internal specification ("SPEC"): the package,
the README, the experiments, benchmarks and examples, the docs, every help text and the
generated reports cite the project's docs (docs/) or the paper instead."""

import argparse
import re
from pathlib import Path

from support.report_rows import row

from drake_vs.cli import parser
from drake_vs.config.tasks import TASKS
from drake_vs.presentation.findings import findings
from drake_vs.presentation.report import report_markdown
from drake_vs.presentation.study_reports import domain_report, robustness_report
from drake_vs.studies.benchmark import Study
from drake_vs.studies.domain import DomainStudy
from drake_vs.studies.robustness import RobustnessStudy
from drake_vs.studies.sweeps import TaskSweep

ROOT = Path(__file__).resolve().parents[2]
# "SPEC" as a word (SPEC §2, SPEC.md), not inside a name such as SPECS or ASPECT.
CITATION = re.compile(r"(?<![A-Za-z_])SPEC(?![A-Za-z_])")


def user_files() -> list[Path]:
    files = [ROOT / "README.md"]
    for folder in ("drake_vs", "experiments", "benchmarks", "docs", "examples"):
        files += [p for p in (ROOT / folder).rglob("*") if p.is_file()
                  and p.suffix in {".py", ".md", ".yaml", ".txt", ".toml"}
                  and not {"_build", "_generated", "__pycache__"} & set(p.parts)
                  and not any(part.endswith(".egg-info") for part in p.parts)]
    return files


def citations(text: str) -> list[str]:
    return [line.strip() for line in text.splitlines() if CITATION.search(line)]


def test_the_pattern_finds_a_citation_and_ignores_names():
    assert citations("the goal (SPEC §2)\nsee SPEC.md\nSPECS = []\nASPECT = 1") == [
        "the goal (SPEC §2)", "see SPEC.md"]


def test_no_file_that_users_read_cites_spec():
    files = user_files()
    assert len(files) > 50
    found = {str(p.relative_to(ROOT)): citations(p.read_text(encoding="utf-8"))
             for p in files}
    assert {name: lines for name, lines in found.items() if lines} == {}


def all_help_texts() -> list[str]:
    texts, pending = [], [parser()]
    while pending:
        current = pending.pop()
        texts.append(current.format_help())
        for action in current._actions:
            if isinstance(action, argparse._SubParsersAction):
                pending += list(action.choices.values())
    return texts


def test_no_help_text_cites_spec():
    texts = all_help_texts()
    assert len(texts) >= 9  # drake-vs and each of its commands
    assert [citations(text) for text in texts if citations(text)] == []


def test_no_generated_report_cites_spec():
    paper = ["pbvs", "shortest-path", "deguchi"]
    sweeps = [TaskSweep(task, [10.0, 20.0, 30.0]) for task in TASKS]
    study = Study(methods=paper, paper_methods=paper, tasks=sweeps, arm=None)
    rows = [row(m, True, task=s.task, amount=a) for s in sweeps for a in s.amounts
            for m in paper]
    reports = [report_markdown(study, rows, findings(rows), figures=[], wall_time_s=1.0,
                               ran=len(rows))]
    domain = DomainStudy(methods=paper)
    reports.append(domain_report(domain, [row(m, True, pose=p) for p in range(4)
                                          for m in paper], []))
    robustness = RobustnessStudy(methods=paper)
    reports.append(robustness_report(robustness, [row(m, True, condition=c.label)
                                                  for c in robustness.conditions
                                                  for m in paper], []))
    assert all("## " in report for report in reports)
    assert [citations(report) for report in reports if citations(report)] == []
