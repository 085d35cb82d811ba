"""The redundant-arm study (drake_vs.studies.redundant_arm): its default arms, its counts
against hand counts, its answers in words, and a small study end to end on Dask."""

import csv

import pytest

from drake_vs import ConfigError, run_task
from drake_vs.api import run_studies
from drake_vs.presentation.redundancy_report import keeps_its_advantage, rescues
from drake_vs.studies.redundant_arm import (
    ArmSummary,
    Count,
    RedundantArmStudy,
    summarise_arms,
)
from drake_vs.studies.study_file import load_study_file


def test_the_defaults_are_the_puma_and_the_panda_kinematic_and_dynamic_with_each_task():
    study = RedundantArmStudy()
    study.validate()
    labels = [c.label for c in study.conditions]
    assert labels == ["PUMA 560", "Panda", "Panda, gradient projection",
                      "Panda, large projection", "Panda, dynamics",
                      "Panda, dynamics, gradient projection",
                      "Panda, dynamics, large projection"]
    assert len(study.runs()) == 7 * 25 * 7
    # The scene is the arm study's: the standard set-up scaled by 0.3.
    assert study.scenario.goal_pose().translation()[2] == pytest.approx(-0.45)
    assert study.plain_arms() == ["PUMA 560", "Panda", "Panda, dynamics"]
    assert study.secondary_task_variants() == [
        ("Panda", ["Panda, gradient projection", "Panda, large projection"]),
        ("Panda, dynamics", ["Panda, dynamics, gradient projection",
                             "Panda, dynamics, large projection"])]


def row(condition, method, termination="converged", limit=False, saturated=None,
        settled=0.0):
    return {"condition": condition, "method": method, "termination": termination,
            "joint_limit_reached": limit, "torque_saturated_fraction": saturated,
            "max_settled_tracking_error_fraction": settled}


def test_the_counts_are_over_the_reachable_runs():
    rows = [row("a", "ibvs", "joint_limit", limit=True),
            row("a", "ibvs", "unreachable"),
            row("a", "ibvs", saturated=0.2, settled=0.5),
            row("a", "ibvs", "horizon", limit=True, saturated=0.0, settled=0.1),
            row("b", "ibvs")]
    (a,) = summarise_arms(rows, ["a"], ["ibvs"])
    assert (a.runs, a.reachable) == (4, 3)
    assert (a.reached_limit.count, a.saturated.count, a.lost_track.count,
            a.converged.count) == (2, 1, 1, 1)
    assert a.reached_limit.runs == 3
    low, high = a.reached_limit.interval  # Wilson, 2 of 3, computed by hand
    assert (low, high) == pytest.approx((0.2077, 0.9385), abs=1e-4)


def summary(condition, method, limits, runs=20, converged=20):
    return ArmSummary(condition, method, runs, runs, Count(limits, runs), Count(0, runs),
                      Count(0, runs), Count(converged, runs))


@pytest.mark.parametrize(("own", "ibvs", "partitioned", "verdict"), [
    (0, 12, 14, "yes: its 95 % interval lies below theirs"),
    (2, 5, 6, "fewer, but the intervals overlap"),
    (3, 3, 8, "no: as often as IBVS"),
    (9, 3, 12, "no: more often than IBVS"),
])
def test_the_advantage_is_judged_from_the_intervals(own, ibvs, partitioned, verdict):
    summaries = [summary("arm", "shortest-path", own), summary("arm", "ibvs", ibvs),
                 summary("arm", "partitioned", partitioned)]
    text = keeps_its_advantage(summaries, "arm", ["shortest-path", "ibvs", "partitioned"])
    assert text.endswith(verdict), text
    assert f"in {own}/20 runs" in text


def test_without_the_laws_to_compare_it_says_so():
    text = keeps_its_advantage([summary("arm", "pbvs", 1)], "arm", ["pbvs"])
    assert "not judged" in text


def test_the_rescue_compares_each_arm_with_its_tasks():
    study = RedundantArmStudy(methods=["ibvs"])
    summaries = [summary("Panda", "ibvs", 8, converged=12),
                 summary("Panda, gradient projection", "ibvs", 7, converged=13),
                 summary("Panda, large projection", "ibvs", 1, converged=19)]
    (line,) = [line for line in rescues(summaries, study) if "— Panda:" in line]
    assert "converged 12/20, limit 8" in line
    assert "Panda, large projection: converged 19/20, limit 1" in line


def test_a_small_study_end_to_end_on_a_dask_worker(tmp_path):
    study = load_study_file(data=["""
redundancy:
  methods: [ibvs]
  starts: [{task: general-motion, amounts: [60]}]
  conditions:
    - {label: Panda, overrides: "arm: {model: panda}"}
    - label: Panda with the task
      overrides: "arm: {model: panda, secondary_task: large-projection}"
    - {label: Panda with dynamics, overrides: "arm: {model: panda, dynamics: true}"}
dask: {workers: 1}
"""])
    paths = run_studies(study, tmp_path)
    with open(tmp_path / "redundancy" / "runs.csv", newline="") as file:
        rows = {r["condition"]: r for r in csv.DictReader(file)}
    # The rows are the runs themselves: IBVS takes the Panda to joint 2's limit, the task
    # rescues it (tests/arm/test_redundancy.py), and dynamics adds its torque metrics.
    assert rows["Panda"]["termination"] == "joint_limit"
    assert rows["Panda with the task"]["termination"] == "converged"
    assert rows["Panda"]["torque_saturated_fraction"] == ""
    assert float(rows["Panda with dynamics"]["max_torque_fraction"]) > 0
    scene = RedundantArmStudy().scenario
    alone = run_task("ibvs", "general-motion", 60.0, arm={"model": "panda"},
                     target={"points_O": scene.target.points_O},
                     X_OD={"translation": scene.goal_pose().translation().tolist()})
    assert float(rows["Panda"]["joint_limit_time_s"]) == alone.arm_metrics.joint_limit_time_s
    report = (tmp_path / "redundancy" / "REPORT.md").read_text()
    assert "| Panda | IBVS | 1/1 | 1/1 (" in report
    assert "- IBVS — Panda: converged 0/1, limit 1; Panda with the task: converged 1/1, " \
           "limit 0" in report
    assert any(p.suffix == ".png" for p in paths)


def test_its_arms_are_checked_before_running(tmp_path):
    with pytest.raises(ConfigError, match=r"redundancy\.condition 'bad'.*arm\.secondary_task"):
        load_study_file(data="""
redundancy:
  conditions: [{label: bad, overrides: "arm: {secondary_task: gradient-projection}"}]
""")
    with pytest.raises(ConfigError, match=r"redundancy\.methods"):
        load_study_file(data="{redundancy: {methods: [nonsense]}}")
