"""The benchmark study (Gans, Hutchinson & Corke 2003): a reduced sweep end to end, the
run store, resuming after a kill, and findings computed from the table."""

import copy
import csv
import json
import os
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET

import matplotlib.image
import pytest

from drake_vs import ConfigError
from drake_vs.api import reproduce
from drake_vs.presentation.arm_report import claim_verdict
from drake_vs.presentation.findings import findings
from drake_vs.studies.benchmark import load_study
from drake_vs.studies.tables import METRIC_COLUMNS, TABLE_COLUMNS

SMALL = """
tasks:
  - {task: optical-axis-rotation, amounts: [90, 180]}
  - {task: optical-axis-translation, amounts: [-0.5, 0.5]}
  - {task: y-axis-rotation, amounts: [10, 30]}
  - {task: feature-plane-rotation, amounts: [20, 60]}
  - {task: general-motion, amounts: [30, 60]}
trajectory_amount: 60
workers: 2
arm: {random_poses: 4}
"""


@pytest.fixture(scope="module")
def small_results(tmp_path_factory):
    folder = tmp_path_factory.mktemp("results")
    return folder, reproduce(load_study(data=SMALL), folder)


def read_table(path):
    with open(path, newline="") as stream:
        return list(csv.DictReader(stream))


def test_reduced_sweep_writes_table_figures_and_report(small_results):
    _, outputs = small_results
    rows = read_table(outputs.table)
    assert len(rows) == 5 * 2 * 7  # tasks × amounts × laws
    assert list(rows[0]) == TABLE_COLUMNS
    for row in rows:
        for column in METRIC_COLUMNS:
            if column in ("time_to_convergence_s", "path_length_ratio"):
                continue  # empty when undefined (never converged, or back to the start)
            assert row[column] != "", (row["task"], row["method"], column)
        assert row["termination"] in ("converged", "diverged", "features_left_image",
                                      "point_behind_camera", "singular", "horizon")
    assert {(r["task"], r["method"]) for r in rows if r["termination"] != "converged"} == {
        ("optical-axis-rotation", "ibvs"), ("optical-axis-rotation", "partitioned")}
    names = sorted(p.name for p in outputs.figures)
    # PNG and SVG of 5 × (paper, all laws), Fig. 7 and the arm study's joint limits.
    assert len(names) == 2 * (5 * 2 + 1 + 1)
    for path in outputs.figures:
        if path.suffix == ".png":
            image = matplotlib.image.imread(path)
            assert image.shape[0] > 100 and image.shape[1] > 100
        else:
            assert ET.parse(path).getroot().tag.endswith("svg")
    report = outputs.report.read_text()
    assert "| Fig. | the paper | measured here | agrees | why not |" in report
    assert report.count("### ") == 5


def test_arm_study_table_and_report_section(small_results):
    _, outputs = small_results
    rows = read_table(outputs.arm_table)
    # The sweeps (5 tasks × 2 amounts × 7 laws), then 4 random poses × 7 laws.
    assert [r["set"] for r in rows] == ["sweep"] * 70 + ["random"] * 28
    for row in rows:
        if row["termination"] == "unreachable":
            assert row["min_joint_limit_margin"] == ""
            continue
        margin = float(row["min_joint_limit_margin"])
        assert -0.5 < margin <= 0.5
        # Reached: the margin fell to the threshold (1e-3 of the range) at a located time.
        assert (row["joint_limit_reached"] == "true") == (margin < 1e-3)
        assert (row["joint_limit_time_s"] != "") == (row["joint_limit_reached"] == "true")
        if row["termination"] == "joint_limit":
            assert margin <= 0.0
            assert float(row["joint_limit_time_s"]) <= float(row["simulated_time_s"])
    # The translation task's amounts are scaled with the scene (0.3).
    assert {r["amount"] for r in rows if r["task"] == "optical-axis-translation"} == {
        "-0.15", "0.15"}
    report = outputs.report.read_text()
    assert "## The paper's motivation, measured: joint limits on an eye-in-hand arm" in report
    assert "(figures/arm_joint_limits.png)" in report
    # The verdict follows the table: no limit for the shortest-path law and every run of
    # IBVS and partitioned at a limit agree with the paper; the reverse does not.
    typed = copy.deepcopy(outputs.arm_results.rows)
    for row in typed:
        row["joint_limit_reached"] = row["method"] in ("ibvs", "partitioned")
    assert claim_verdict(typed, ["shortest-path", "ibvs", "partitioned"])[1] == "yes"
    for row in typed:
        row["joint_limit_reached"] = row["method"] == "shortest-path"
    assert claim_verdict(typed, ["shortest-path", "ibvs", "partitioned"])[1] == "no"


def test_second_reproduce_only_replots(small_results, tmp_path):
    folder, first = small_results
    table = first.table.read_bytes()
    again = reproduce(load_study(data=SMALL), folder)
    assert again.results.ran == 0
    assert again.table.read_bytes() == table


def test_killed_sweep_resumes_to_the_same_table(small_results, tmp_path):
    _, uninterrupted = small_results
    config = tmp_path / "study.yaml"
    config.write_text(SMALL.replace("workers: 2", "workers: 1")
                      .replace("arm: {random_poses: 4}", "arm: null"))
    command = [sys.executable, "-m", "drake_vs.cli", "reproduce", "--config", str(config),
               "--out", str(tmp_path / "out")]
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                               start_new_session=True)
    cache = tmp_path / "out" / "cache"
    deadline = time.monotonic() + 600
    while time.monotonic() < deadline and len(list(cache.glob("*.json"))) < 15:
        time.sleep(0.05)
    os.killpg(process.pid, signal.SIGKILL)
    process.wait()
    done = list(cache.glob("*.json"))
    # 70 runs (the trajectory runs of Fig. 7 are among them): the kill lands part-way.
    assert 15 <= len(done) < 70
    assert not (tmp_path / "out" / "runs.csv").exists()
    for path in done:  # no half-written record
        json.loads(path.read_text())
    resumed = subprocess.run(command, capture_output=True, text=True, timeout=600)
    assert resumed.returncode == 0, resumed.stderr
    assert f"(70 runs, {70 - len(done)} simulated now)" in resumed.stdout
    assert not list(cache.glob(".*"))
    assert (tmp_path / "out" / "runs.csv").read_bytes() == uninterrupted.table.read_bytes()


def test_agreement_follows_the_table(small_results):
    _, outputs = small_results
    rows = outputs.results.rows
    base = {(f.figure, f.claim): f.agrees for f in findings(rows, outputs.results.trajectories)}
    assert base[next(k for k in base if "identically to PBVS" in k[1])] == "yes"
    # Make the shortest-path law slower than PBVS under optical-axis rotation: disagreement.
    changed = copy.deepcopy(rows)
    for row in changed:
        if row["task"] == "optical-axis-rotation" and row["method"] == "shortest-path":
            row["time_to_convergence_s"] += 0.5
    after = {(f.figure, f.claim): f.agrees for f in findings(changed)}
    assert after[next(k for k in after if "identically to PBVS" in k[1])] == "no"
    # Let PBVS lose a feature at 60° of general motion: the paper's claim then holds.
    claim = next(k for k in base if "leave the image after" in k[1])
    assert base[claim] != "yes"
    for row in changed:
        if (row["task"], row["method"], row["amount"]) == ("general-motion", "pbvs", 60.0):
            row["features_left_image"] = True
    assert {(f.figure, f.claim): f.agrees for f in findings(changed)}[claim] != base[claim]


@pytest.mark.parametrize(("text", "message"), [
    ("{methods: [pbvs, telepathy]}", "unknown method"),
    ("{tasks: []}", "at least one task"),
    ("{tasks: [{task: spin}]}", "unknown task"),
    ("{tasks: [{task: y-axis-rotation, amounts: [100]}]}", "out of range"),
    ("{scenario: {gain: -1}}", "gain"),
    ("{wokers: 2}", "wokers"),
    ("{workers: -1}", "workers"),
])
def test_bad_studies_are_config_errors(text, message):
    with pytest.raises(ConfigError, match=message):
        load_study(data=text).validate()
