"""A law that never converges is said in words in every report, never as nan or None."""

import re

from support.report_rows import row

from drake_vs.config.tasks import TASKS
from drake_vs.presentation.findings import findings
from drake_vs.presentation.report import report_markdown
from drake_vs.presentation.study_reports import domain_report, robustness_report
from drake_vs.studies.benchmark import Study
from drake_vs.studies.domain import DomainStudy
from drake_vs.studies.robustness import RobustnessStudy
from drake_vs.studies.sweeps import TaskSweep

PAPER = ["pbvs", "shortest-path", "deguchi"]
# nan and inf in any case, and Python's None.
NOT_A_NUMBER = re.compile(r"(?i:\bnan\b|\binf\b)|\bNone\b")


def words(text: str) -> list[str]:
    return NOT_A_NUMBER.findall(text)


def test_the_benchmark_report_says_which_law_never_converged():
    sweeps = [TaskSweep(task, [10.0, 20.0, 30.0]) for task in TASKS]
    study = Study(methods=PAPER, paper_methods=PAPER, tasks=sweeps, arm=None)
    rows = [row(m, m != "deguchi", task=s.task, amount=a) for s in sweeps
            for a in s.amounts for m in PAPER]
    found = findings(rows)
    text = report_markdown(study, rows, found, figures=[], wall_time_s=1.0, ran=len(rows))
    assert words(text) == []
    assert "no Deguchi run converged" in text
    assert "Deguchi no fit (fewer than 3 converged runs)" in text


def test_the_domain_report_says_no_run_converged():
    study = DomainStudy(methods=["pbvs", "ibvs"])
    rows = [row(m, m == "pbvs", pose=p) for p in range(4) for m in study.methods]
    text = domain_report(study, rows, [])
    assert words(text) == []
    (ibvs,) = [line for line in text.splitlines() if line.startswith("| IBVS")]
    assert "| no run converged | no run converged |" in ibvs


def test_the_robustness_report_of_a_law_that_never_converged():
    study = RobustnessStudy(methods=["pbvs", "ibvs"])
    rows = [row(m, m == "pbvs", condition=c.label) for c in study.conditions
            for m in study.methods]
    text = robustness_report(study, rows, [])
    assert words(text) == []
    assert ", 0/1, —" not in text and "| 0/1, —" in text
