"""Robustness studies: a study end to end, and its conditions checked first (the camera
conditions themselves are tested in tests/test_sensor.py)."""

import pytest

from drake_vs import ConfigError, run_task
from drake_vs.api import run_studies
from drake_vs.studies.robustness import Condition, RobustnessStudy
from drake_vs.studies.study_file import load_study_file
from drake_vs.studies.sweeps import TaskSweep


def test_robustness_study_end_to_end(tmp_path):
    study = load_study_file(data=["""
robustness:
  methods: [pbvs, ibvs]
  starts: [{task: general-motion, amounts: [30]}]
  conditions:
    - {label: ideal, overrides: ""}
    - label: 'noisy <b>$\\frac$</b> | 25 Hz'
      overrides: "sensor: {frame_period_s: 0.04, noise_std_px: 1.0}"
dask: {workers: 1}
"""])
    paths = run_studies(study, tmp_path)
    lines = (tmp_path / "robustness" / "runs.csv").read_text().splitlines()
    assert len(lines) == 1 + 2 * 2
    noisy = "noisy <b>$\\frac$</b> | 25 Hz"  # markup and mathtext: shown as written
    assert [line.split(",")[:4] for line in lines[1:]] == [
        ["ideal", "general-motion", "30.0", "pbvs"], ["ideal", "general-motion", "30.0", "ibvs"],
        [noisy, "general-motion", "30.0", "pbvs"], [noisy, "general-motion", "30.0", "ibvs"]]
    # The ideal condition's rows are the ideal runs.
    ideal = run_task("ibvs", "general-motion", 30.0)
    assert float(lines[2].split(",")[5]) == ideal.metrics.time_to_convergence_s
    assert any(p.suffix == ".png" for p in paths)
    report = (tmp_path / "robustness" / "REPORT.md").read_text()
    assert r"| noisy &lt;b&gt;$\\frac$&lt;/b&gt; \| 25 Hz |" in report
    assert "<b>" not in report


def test_robustness_conditions_are_checked_before_running(tmp_path):
    study = RobustnessStudy(methods=["pbvs"], starts=[TaskSweep("general-motion", [10.0])],
                            conditions=[Condition("lagging", "sensor: {latency_frames: 2}")])
    with pytest.raises(ConfigError, match="latency_frames needs"):
        study.runs()
