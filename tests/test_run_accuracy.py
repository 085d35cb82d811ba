"""The accuracy columns of a run's summary (drake_vs.simulation.result): the final pose error and
the camera's measurement error over its frames."""

import numpy as np
import pytest
from pydrake.math import RotationMatrix

from drake_vs.api import run_task


@pytest.mark.parametrize("latency_frames", [0, 2])
def test_a_sampled_cameras_measurement_error_is_its_noise_whatever_the_latency(latency_frames):
    sigma = 0.7
    result = run_task("pbvs", "general-motion", 30.0, estimator="true-pose", sensor={
        "frame_period_s": 0.05, "noise_std_px": sigma, "latency_frames": latency_frames})
    summary = result.summary()
    # |n| of 2-D Gaussian noise is Rayleigh: median σ √(2 ln 2), 95th percentile σ √(2 ln 20).
    assert summary["measurement_error_median_px"] == pytest.approx(
        sigma * np.sqrt(2 * np.log(2)), rel=0.1)
    assert summary["measurement_error_p95_px"] == pytest.approx(
        sigma * np.sqrt(2 * np.log(20)), rel=0.15)


def test_a_noise_free_sampled_camera_measures_exactly_and_a_continuous_one_has_no_frames():
    sampled = run_task("pbvs", "general-motion", 30.0, estimator="true-pose",
                       sensor={"frame_period_s": 0.05, "latency_frames": 1}).summary()
    assert sampled["measurement_error_p95_px"] < 1e-6
    continuous = run_task("pbvs", "general-motion", 30.0, estimator="true-pose").summary()
    assert continuous["measurement_error_median_px"] is None


def test_the_final_pose_error_against_drakes_angle_axis():
    result = run_task("pbvs", "general-motion", 30.0, estimator="true-pose", horizon_s=0.5)
    summary = result.summary()
    R_DC = RotationMatrix(result.R_WC[-1])  # the goal's orientation is the identity
    assert summary["final_rotation_error_deg"] == pytest.approx(
        np.degrees(R_DC.ToAngleAxis().angle()), abs=1e-9)
    assert summary["final_position_error_m"] == pytest.approx(
        np.linalg.norm(result.p_WC[-1] - result.p_WD), abs=1e-12)
    assert summary["final_rotation_error_deg"] > 1.0  # stopped early: far from the goal
