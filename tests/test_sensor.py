"""The camera's realism options: frames, latency, pixel noise and calibration errors."""

import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantValueSource, LogVectorOutput

from drake_vs import ConfigError, run_task
from drake_vs.config.camera import PinholeCamera, Target
from drake_vs.plant.projection import CameraProjection, points_in_camera, project

X_WC = RigidTransform([0.05, -0.02, -1.5])


def sampled_images(noise_std_px, seed, period=0.1, t_final=1.0):
    builder = DiagramBuilder()
    source = builder.AddSystem(ConstantValueSource(AbstractValue.Make(X_WC)))
    projection = builder.AddSystem(CameraProjection(
        camera=PinholeCamera(), target=Target(), frame_period_s=period,
        noise_std_px=noise_std_px, noise_seed=seed))
    builder.Connect(source.get_output_port(), projection.GetInputPort("X_WC"))
    logger = LogVectorOutput(projection.GetOutputPort("image_points"), builder, 0.025)
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(t_final)
    log = logger.FindLog(simulator.get_context())
    return log.sample_times(), log.data().T


def test_noise_is_held_per_frame_seeded_and_of_the_stated_size():
    ideal = project(PinholeCamera(), points_in_camera(X_WC.inverse(), Target().p_OP)).ravel()
    t, images = sampled_images(2.0, seed=4, period=0.1, t_final=20.0)
    frames = np.floor(t / 0.1).astype(int)
    inside = np.abs(t / 0.1 - np.round(t / 0.1)) > 1e-6  # not at a frame's boundary
    for frame in np.unique(frames)[:20]:  # constant within a frame
        rows = images[(frames == frame) & inside]
        assert len(rows) == 3
        np.testing.assert_array_equal(rows, np.broadcast_to(rows[0], rows.shape))
    noise = images - ideal
    assert np.std(noise) == pytest.approx(2.0, rel=0.05)
    assert abs(np.mean(noise)) < 0.1
    _, again = sampled_images(2.0, seed=4, period=0.1, t_final=20.0)
    np.testing.assert_array_equal(again, images)
    _, other = sampled_images(2.0, seed=5, period=0.1, t_final=20.0)
    assert not np.allclose(other, images)


def test_noise_free_sampling_holds_the_ideal_image():
    ideal = project(PinholeCamera(), points_in_camera(X_WC.inverse(), Target().p_OP)).ravel()
    _, images = sampled_images(0.0, seed=0)
    np.testing.assert_allclose(images, np.broadcast_to(ideal, images.shape), atol=1e-12)


def test_noise_needs_a_frame_period():
    with pytest.raises(ValueError, match="frame period"):
        CameraProjection(camera=PinholeCamera(), target=Target(), noise_std_px=1.0)
    with pytest.raises(ConfigError, match="frame_period_s"):
        run_task("pbvs", "general-motion", 10.0, sensor={"noise_std_px": 1.0})
    with pytest.raises(ConfigError, match="noise_std_px"):
        run_task("pbvs", "general-motion", 10.0,
                 sensor={"noise_std_px": -1.0, "frame_period_s": 0.04})


@pytest.mark.parametrize("method", ["pbvs", "shortest-path", "hybrid"])
def test_closed_loop_with_noise_still_converges(method):
    """0.5 px noise at 25 frames/s: the variable-step integrator runs on (piecewise-constant
    inputs), and the true image still converges."""
    result = run_task(method, "general-motion", 40.0,
                      sensor={"noise_std_px": 0.5, "frame_period_s": 0.04, "noise_seed": 1})
    assert result.metrics.termination == "converged"
    assert result.integrator_steps < 2000
    assert not np.allclose(result.measured_image_points, result.image_points)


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
