"""The study interface (docs/architecture.md#the-study-interface): every study by name, from
the command line as from the library, writing what its older routes wrote."""

import csv
import subprocess
import sys

import pytest

from drake_vs import ConfigError
from drake_vs.api import run_study
from drake_vs.presentation.reports import REPORTS
from drake_vs.studies.kinds import STUDY_KINDS, study_kind
from drake_vs.studies.study_names import POOL_STUDIES, STUDY_NAMES
from drake_vs.studies.tables import ARM_TABLE_COLUMNS, DOMAIN_COLUMNS

# A benchmark of 2 laws × 2 amounts of one task, with an arm study of 2 random poses.
SMALL = ("{methods: [pbvs, shortest-path], paper_methods: [pbvs, shortest-path], "
         "tasks: [{task: optical-axis-rotation, amounts: [60, 120]}], "
         "trajectory_task: optical-axis-rotation, trajectory_amount: 120, workers: 1, "
         "arm: {random_poses: 2}}")
DOMAIN = "{domain: {methods: [pbvs, ibvs], sampling: {poses: 3, seed: 11}}, dask: {workers: 1}}"


def drake_vs(*args: str, cwd) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "drake_vs.cli", *args], cwd=cwd,
                          capture_output=True, text=True, check=False)


def read_rows(path) -> list[dict]:
    with open(path, newline="") as stream:
        return list(csv.DictReader(stream))


def test_every_study_has_one_name_one_kind_and_one_report():
    assert tuple(STUDY_KINDS) == STUDY_NAMES == tuple(REPORTS)
    assert set(POOL_STUDIES) < set(STUDY_NAMES)
    with pytest.raises(ConfigError, match="unknown study 'nope'; choose one of: benchmark, arm"):
        study_kind("nope")


def test_the_benchmark_by_name_writes_what_reproduce_writes(tmp_path):
    by_name = drake_vs("study", "benchmark", "--set", SMALL, "--out", "named", cwd=tmp_path)
    assert by_name.returncode == 0, by_name.stderr
    reproduced = drake_vs("reproduce", "--set", SMALL, "--out", "reproduced", cwd=tmp_path)
    assert reproduced.returncode == 0, reproduced.stderr
    for table in ("runs.csv", "arm_runs.csv"):
        named = read_rows(tmp_path / "named" / table)
        assert named == read_rows(tmp_path / "reproduced" / table)
    assert len(read_rows(tmp_path / "named" / "runs.csv")) == 2 * 2
    # The arm study: the sweep's 4 runs and 2 random poses × 2 laws.
    assert len(read_rows(tmp_path / "named" / "arm_runs.csv")) == 4 + 2 * 2
    report = (tmp_path / "named" / "REPORT.md").read_text()
    assert "arm_joint_limits.png" in report  # with the arm study's section
    printed = by_name.stdout.split()
    assert printed[:2] == ["named/runs.csv", "named/arm_runs.csv"]  # as --out names them


def test_the_arm_study_alone_by_name(tmp_path):
    paths = run_study("arm", study_kind("arm").load(data=SMALL), tmp_path)
    assert [p.name for p in paths] == ["arm_runs.csv", "arm_joint_limits.png",
                                       "arm_joint_limits.svg"]
    rows = read_rows(paths[0])
    assert list(rows[0]) == ARM_TABLE_COLUMNS and len(rows) == 4 + 2 * 2
    assert not (tmp_path / "runs.csv").exists()  # the benchmark did not run


def test_a_dask_study_by_name_is_the_study_files(tmp_path):
    """``drake-vs study domain`` and ``drake-vs study --config`` on the same file: one table."""
    (tmp_path / "study.yaml").write_text(DOMAIN)
    for args, folder in ((("study", "domain"), "named"), (("study",), "file")):
        ran = drake_vs(*args, "--config", "study.yaml", "--out", folder, cwd=tmp_path)
        assert ran.returncode == 0, ran.stderr
    named = read_rows(tmp_path / "named" / "domain" / "runs.csv")
    assert named == read_rows(tmp_path / "file" / "domain" / "runs.csv")
    assert list(named[0]) == DOMAIN_COLUMNS and len(named) == 3 * 2
    assert (tmp_path / "named" / "domain" / "REPORT.md").exists()


def test_a_dask_study_by_name_takes_its_defaults_for_its_own_section_only(tmp_path):
    kind = study_kind("robustness")
    study = kind.load(data="{domain: {sampling: {poses: 3}}}")
    assert study.robustness is not None and study.domain is None  # the other is left out
    assert study.robustness.conditions  # the default conditions


@pytest.mark.parametrize(("args", "message"), [
    (("study", "nope"), "unknown study 'nope'; choose one of: benchmark, arm, domain"),
    (("study", "benchmark", "--scheduler", "tcp://127.0.0.1:1"),
     "--scheduler: the benchmark study runs on a process pool"),
    (("study", "arm", "--set", "{arm: null}"), "the arm study needs the study's arm"),
])
def test_a_wrong_study_is_one_line(tmp_path, args, message):
    ran = drake_vs(*args, "--out", "out", cwd=tmp_path)
    assert ran.returncode == 2
    assert message in ran.stderr and len(ran.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "out" / "runs.csv").exists()
