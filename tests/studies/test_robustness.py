"""Robustness studies: the camera conditions they apply (ideal options, frame rates,
latency, calibration errors), a study end to end, and its conditions checked first."""

import numpy as np
import pytest

from drake_vs import ConfigError, run_task
from drake_vs.presentation.study_reports import run_studies
from drake_vs.studies.robustness import Condition, RobustnessStudy
from drake_vs.studies.study_file import load_study_file
from drake_vs.studies.sweeps import TaskSweep


def test_ideal_options_reproduce_the_ideal_run_exactly():
    ideal = run_task("shortest-path", "general-motion", 40.0)
    explicit = run_task("shortest-path", "general-motion", 40.0,
                        sensor={"frame_period_s": None, "noise_std_px": 0.0,
                                "latency_frames": 0},
                        calibration={"focal_scale": 1.0, "principal_point_offset_px": [0, 0]},
                        goal_distance_scale=1.0)
    np.testing.assert_array_equal(explicit.t, ideal.t)
    np.testing.assert_array_equal(explicit.p_WC, ideal.p_WC)
    np.testing.assert_array_equal(explicit.q_WC, ideal.q_WC)


def test_a_fast_camera_approaches_the_ideal_one():
    ideal = run_task("ibvs", "general-motion", 40.0)
    errors = []
    for period in (0.04, 0.004):
        sampled = run_task("ibvs", "general-motion", 40.0, sensor={"frame_period_s": period})
        assert sampled.metrics.termination == "converged"
        errors.append(abs(sampled.metrics.time_to_convergence_s
                          - ideal.metrics.time_to_convergence_s))
    assert errors[1] < errors[0] / 5 and errors[1] < 0.01


def test_frames_are_held_and_delayed_by_whole_frames():
    """Between frames the law sees the image taken at frame ⌊t/T⌋ − latency."""
    period, latency = 0.15, 2
    kwargs = {"stop_at_convergence": False, "horizon_s": 2.0}
    ideal = run_task("ibvs", "optical-axis-rotation", 60.0,
                     sensor={"frame_period_s": period}, **kwargs)
    late = run_task("ibvs", "optical-axis-rotation", 60.0,
                    sensor={"frame_period_s": period, "latency_frames": latency}, **kwargs)
    frame_times = np.round(late.t / period, 9)
    inside = np.abs(frame_times - np.round(frame_times)) > 1e-6
    assert inside.sum() > 5
    for t, measured in zip(late.t[inside], late.measured_image_points[inside], strict=True):
        taken = max(np.floor(t / period) - latency, 0) * period
        row = np.flatnonzero(np.isclose(late.t, taken, atol=1e-9))[0]
        np.testing.assert_allclose(measured, late.image_points[row], atol=1e-9)
    # The delay changes the closed loop (the law acts on old images).
    assert late.t[-1] == pytest.approx(ideal.t[-1])
    assert np.max(np.abs(late.q_WC[-1] - ideal.q_WC[-1])) > 1e-3


def test_calibration_errors_change_the_run_but_not_the_image():
    exact = run_task("ibvs", "general-motion", 40.0)
    wrong = run_task("ibvs", "general-motion", 40.0, calibration={"focal_scale": 1.1})
    np.testing.assert_allclose(wrong.image_points[0], exact.image_points[0])  # same camera
    assert not np.allclose(wrong.p_WC[-1], exact.p_WC[-1], atol=1e-4)
    # The hybrid law with d̂* twice too large goes twice as fast along the same line.
    fast = run_task("hybrid", "feature-plane-rotation", 40.0, goal_distance_scale=2.0,
                    stop_at_convergence=False, horizon_s=4.0)
    np.testing.assert_allclose(fast.p_WC, fast.p_WD + np.outer(
        np.exp(-2.0 * fast.t), fast.p_WC[0] - fast.p_WD), atol=1e-5)


def test_robustness_study_end_to_end(tmp_path):
    study = load_study_file(data=["""
robustness:
  methods: [pbvs, ibvs]
  starts: [{task: general-motion, amounts: [30]}]
  conditions:
    - {label: ideal, overrides: ""}
    - {label: noisy, overrides: "sensor: {frame_period_s: 0.04, noise_std_px: 1.0}"}
dask: {workers: 1}
"""])
    paths = run_studies(study, tmp_path)
    lines = (tmp_path / "robustness" / "runs.csv").read_text().splitlines()
    assert len(lines) == 1 + 2 * 2
    assert [line.split(",")[:4] for line in lines[1:]] == [
        ["ideal", "general-motion", "30.0", "pbvs"], ["ideal", "general-motion", "30.0", "ibvs"],
        ["noisy", "general-motion", "30.0", "pbvs"], ["noisy", "general-motion", "30.0", "ibvs"]]
    # The ideal condition's rows are the ideal runs.
    ideal = run_task("ibvs", "general-motion", 30.0)
    assert float(lines[2].split(",")[5]) == ideal.metrics.time_to_convergence_s
    assert any(p.suffix == ".png" for p in paths)
    assert "| noisy |" in (tmp_path / "robustness" / "REPORT.md").read_text()


def test_robustness_conditions_are_checked_before_running(tmp_path):
    study = RobustnessStudy(methods=["pbvs"], starts=[TaskSweep("general-motion", [10.0])],
                            conditions=[Condition("lagging", "sensor: {latency_frames: 2}")])
    with pytest.raises(ConfigError, match="latency_frames needs"):
        study.runs()
