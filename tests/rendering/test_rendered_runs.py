"""Servo runs that see rendered pixels (``sensor: {rendered: true}``): convergence, a dot that
leaves the image, and the errors of what cannot be rendered."""

import threading

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix

from drake_vs import cli
from drake_vs.api import run_task
from drake_vs.config.scenario import ConfigError
from drake_vs.config.sensor import DEFAULT_RENDERED_FRAME_PERIOD_S
from drake_vs.presentation.camera_views import camera_views
from drake_vs.presentation.plots import write_plots
from drake_vs.rendering import scene
from drake_vs.rendering.sphere_image import sphere_image

RENDERED = {"rendered": True}
# A quarter of the standard camera's pixels, for the tests that need no standard image.
SMALL_CAMERA = {"image_size_px": [512.0, 512.0], "principal_point_px": [256.0, 256.0],
                "focal_px": 400.0}


def final_pose_error(result) -> tuple[float, float]:
    """(m, deg) between the final camera pose and the goal."""
    R_DC = RotationMatrix(result.R_WC[-1]).inverse()  # the goal's orientation is the identity
    angle = np.degrees(R_DC.ToAngleAxis().angle())
    return float(np.linalg.norm(result.p_WC[-1] - result.p_WD)), float(angle)


@pytest.mark.parametrize("estimator, noise_std_px", [("fiore", 0.0), ("refined", 0.5)])
def test_shortest_path_converges_on_rendered_images(estimator, noise_std_px):
    # Past the 1 px of convergence (about 1 cm along the optical axis here) to the horizon.
    result = run_task("shortest-path", "general-motion", 30.0, estimator=estimator,
                      sensor={**RENDERED, "noise_std_px": noise_std_px},
                      stop_at_convergence=False, horizon_s=8.0)
    assert result.metrics.termination == "horizon", result.termination_message
    assert result.metrics.time_to_convergence_s < 8.0
    distance_m, angle_deg = final_pose_error(result)
    assert distance_m < 5e-3 and angle_deg < 0.5
    # What the loop measured is the tracked dots: off the true image by a fraction of a
    # pixel (the perspective bias and the pixels), plus the noise.
    summary = result.summary()
    assert summary["measurement_error_median_px"] < 0.3 + 1.18 * noise_std_px
    assert summary["final_position_error_m"] == pytest.approx(distance_m)


# The goal 0.35 m from the target: its corners' dots are outside the image there, so a
# camera that approaches along the optical axis pushes them out on the way.
NEAR_GOAL = {"X_OD": {"translation": [0.0, 0.0, -0.35]}, "estimator": "true-pose",
             "camera": {**SMALL_CAMERA, "image_plane": "infinite"}}


def test_a_dot_pushed_out_of_the_image_ends_the_run_when_it_left():
    result = run_task("pbvs", "optical-axis-translation", -1.0, sensor=RENDERED, **NEAR_GOAL)
    assert result.metrics.termination == "features_lost"
    message = result.termination_message
    dot = int(message.split()[1])
    assert message.startswith(f"dot {dot} left the image at t = ")
    reported_s = float(message.split("t = ")[1].split()[0])
    # When its image first reached the border: the ellipse that is the sphere's image, from
    # the true trajectory.
    scenario = result.scenario
    camera, radius = scenario.camera, scenario.sensor.dot_radius_m
    touched = []
    for p_WC, R_WC in zip(result.p_WC, result.R_WC, strict=True):
        ellipse = sphere_image((scenario.target.p_OP[dot] - p_WC) @ R_WC, radius, camera)
        low = ellipse.centre[0] - ellipse.half_extent()[0]
        high = ellipse.centre[0] + ellipse.half_extent()[0]
        touched.append(low.min() <= 0.0 or np.any(high >= camera.image_size_px))
    first = result.t[np.argmax(touched)]
    assert any(touched)
    period = DEFAULT_RENDERED_FRAME_PERIOD_S
    assert first - 0.25 * period <= reported_s <= first + period
    # The run ends within a frame of the loss, on the measurement held before it.
    assert result.t[-1] <= reported_s + period + 1e-9


def test_a_dot_too_small_at_the_start_ends_the_run_at_once():
    result = run_task("pbvs", "optical-axis-translation", -6.0, estimator="true-pose",
                      sensor={**RENDERED, "dot_radius_m": 0.005}, divergence_factor=10.0)
    assert result.metrics.termination == "features_lost"
    assert "too small to detect" in result.termination_message
    assert result.t[-1] <= DEFAULT_RENDERED_FRAME_PERIOD_S + 1e-9


@pytest.mark.parametrize("sensor, camera, message", [
    ({"dot_radius_m": 0.001}, {}, "too small to detect"),
    ({"dot_radius_m": 0.0}, {}, "sensor.dot_radius_m must be > 0"),
    ({"frame_period_s": 0.0}, {}, "sensor.frame_period_s must be > 0"),
    ({"frame_period_s": -0.1}, {}, "sensor.frame_period_s must be > 0"),
    ({}, {"image_size_px": [0.0, 1024.0]}, "image_size_px must be positive"),
    ({}, {"image_size_px": [640.5, 480.0]}, "whole pixels"),
])
def test_what_cannot_be_rendered_is_one_clear_error(sensor, camera, message):
    with pytest.raises(ConfigError, match=message):
        run_task("pbvs", "general-motion", 30.0, sensor={**RENDERED, **sensor}, camera=camera)


def test_no_egl_is_one_line_that_names_the_package(monkeypatch, capsys):
    def no_library(name, *args, **kwargs):
        raise OSError(f"{name}: cannot open shared object file")
    monkeypatch.setattr(scene.ctypes, "CDLL", no_library)
    assert cli.main(["run", "--method", "pbvs", "--task", "general-motion", "--amount", "30",
                     "--set", "{sensor: {rendered: true, frame_period_s: 0.1}, "
                     "estimator: true-pose}"]) == 2
    (line,) = capsys.readouterr().err.splitlines()
    assert line.startswith("drake-vs: error: ") and "libegl1" in line


def test_a_rendered_camera_at_640_by_480():
    camera = {"image_size_px": [640.0, 480.0], "principal_point_px": [320.0, 240.0],
              "focal_px": 500.0}
    result = run_task("pbvs", "optical-axis-rotation", 30.0, estimator="refined",
                      sensor=RENDERED, camera=camera)
    assert result.metrics.termination == "converged", result.termination_message
    assert final_pose_error(result)[0] < 5e-3


def test_the_plate_lies_behind_the_dots_whichever_side_the_goal_is_on():
    # The plate sits behind the dots seen from the goal, whichever side the goal is on.
    behind = scene.plate_behind(scene.Target(), RigidTransform([0.0, 0.0, -1.5]), 0.02)
    front = scene.plate_behind(scene.Target(), RigidTransform([0.0, 0.0, 1.5]), 0.02)
    assert behind.X_OP.translation()[2] > 0.05 + 0.02
    assert front.X_OP.translation()[2] < -0.05 - 0.02


def test_a_dot_outside_the_image_at_the_start_ends_the_run_at_once():
    # The paper's y-axis rotation of 30° on its infinite image plane starts with three
    # points off the 1024-pixel image: a camera that sees pixels cannot start.
    result = run_task("pbvs", "y-axis-rotation", 30.0, sensor=RENDERED)
    assert result.metrics.termination == "features_lost"
    assert result.termination_message == "dot 1 is outside the image at the start at t = 0 s"


def test_runs_in_other_threads_render_in_one_and_agree(capfd):
    # A Dask worker may run successive tasks in different threads; VTK's EGL context is
    # current in one thread only.
    found = []
    for _ in range(2):
        thread = threading.Thread(target=lambda: found.append(run_task(
            "pbvs", "optical-axis-rotation", 20.0, sensor=RENDERED, horizon_s=0.5,
            camera=SMALL_CAMERA).summary()))
        thread.start()
        thread.join()
    assert found[0]["termination"] == "horizon" and found[0]["measurement_error_p95_px"] < 0.5
    assert {k: v for k, v in found[0].items() if k != "wall_time_s"} == {
        k: v for k, v in found[1].items() if k != "wall_time_s"}
    assert "eglMakeCurrent" not in capfd.readouterr().err


def test_plot_draws_the_rendered_views_at_the_chosen_times(tmp_path):
    result = run_task("pbvs", "optical-axis-rotation", 20.0, sensor=RENDERED, horizon_s=1.5)
    figure = camera_views(result, [0.0, 1.0, 99.0])
    titles = [axis.get_title() for axis in figure.axes]
    # Each view is the last logged sample at or before its time (the end for a later one).
    held = [result.t[np.searchsorted(result.t, time_s, side="right") - 1]
            for time_s in (0.0, 1.0, result.t[-1])]
    assert titles == [f"t = {time_s:.2f} s" for time_s in held]
    image = figure.axes[0].get_images()[0].get_array()
    assert image.shape[:2] == (1024, 1024)
    # The tracked points are drawn where the camera measured them.
    tracked = next(line for line in figure.axes[1].get_lines() if line.get_label() == "tracked")
    i = int(np.searchsorted(result.t, 1.0, side="right")) - 1
    assert np.column_stack(tracked.get_data()) == pytest.approx(
        result.measured_image_points[i].reshape(-1, 2))
    names = [path.name for path in write_plots(result, tmp_path, view_times=[0.5])]
    assert "camera_views.png" in names and "camera_views.svg" in names
