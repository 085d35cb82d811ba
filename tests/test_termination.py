"""Each termination reason (docs/metrics.md), from a run built to end that way."""

import numpy as np
import pytest

from drake_vs import run_task

# A camera that retreats from 2.5 m to the goal at 1.5 m passes a point placed at z = −1.7 m:
# it goes behind the camera when p_WC,z = −1.5 − e^(−t) = −1.7, at t = ln 5.
PASSED_POINT = {"points_O": [[0.25, 0.25, 0.0], [-0.25, 0.25, 0.0], [0.0, 0.0, -1.7]]}
# Seen by a camera turned 90° about its y axis at the goal: only points with x > 0 are in
# front, while the object origin lies in its image plane.
SIDEWAYS = {"points_O": [[1.0, 0.1, 0.0], [1.0, -0.1, 0.0], [1.2, 0.0, 0.1]]}
# Targets this small have no Fiore pose: these tests use the true pose.
TRUE_POSE = {"estimator": "true-pose"}


def test_point_behind_camera_mid_run():
    result = run_task("pbvs", "optical-axis-translation", -1.0, target=PASSED_POINT, **TRUE_POSE,
                      camera={"image_plane": "infinite"})
    assert result.metrics.termination == "point_behind_camera"
    assert "target point 2" in result.termination_message
    # Detected at the end of the integrator step in which it happened.
    assert np.log(5) <= result.t[-1] < np.log(5) + 0.1 + 1e-9


def test_point_behind_camera_at_start():
    result = run_task("pbvs", "optical-axis-translation", 0.0,
                      target={"points_O": [[0.0, 0.0, -2.0], [0.1, 0.0, 0.0]]}, **TRUE_POSE)
    assert result.metrics.termination == "point_behind_camera"
    assert len(result.t) == 1 and result.t[0] == 0.0


def test_features_leave_the_finite_image_but_not_the_infinite_one():
    # 1.4 m toward the target the corners are 800 · 0.25 / 0.1 = 2000 px from the centre.
    finite = run_task("pbvs", "optical-axis-translation", 1.4)
    assert finite.metrics.termination == "features_left_image"
    assert finite.metrics.features_left_image
    infinite = run_task("pbvs", "optical-axis-translation", 1.4,
                        camera={"image_plane": "infinite"})
    assert infinite.metrics.termination == "converged"
    assert infinite.metrics.features_left_image  # recorded even on an infinite image plane


def test_singular_shortest_path_law():
    result = run_task("shortest-path", "y-axis-rotation", 89.9999999999, target=SIDEWAYS,
                      **TRUE_POSE,
                      camera={"image_plane": "infinite"})
    assert result.metrics.termination == "singular"
    assert "image plane" in result.termination_message
    # PBVS has no such singularity on the same start.
    assert run_task("pbvs", "y-axis-rotation", 89.9999999999, target=SIDEWAYS, **TRUE_POSE,
                    camera={"image_plane": "infinite"}).metrics.termination == "converged"


def test_diverged_when_too_far():
    result = run_task("pbvs", "optical-axis-translation", -1.0, divergence_factor=1.5)
    assert result.metrics.termination == "diverged"


def test_horizon_and_running_past_convergence():
    short = run_task("pbvs", "optical-axis-translation", -1.0, horizon_s=1.0)
    assert short.metrics.termination == "horizon"
    assert short.t[-1] == pytest.approx(1.0)
    assert short.metrics.time_to_convergence_s is None
    full = run_task("pbvs", "optical-axis-translation", -1.0, stop_at_convergence=False,
                    horizon_s=10.0)
    assert full.metrics.termination == "horizon"
    converged = run_task("pbvs", "optical-axis-translation", -1.0)
    assert full.metrics.time_to_convergence_s == pytest.approx(
        converged.metrics.time_to_convergence_s, abs=1e-6)


def test_already_converged_at_start():
    result = run_task("shortest-path", "optical-axis-rotation", 0.0)
    assert result.metrics.termination == "converged"
    assert result.metrics.time_to_convergence_s == 0.0
