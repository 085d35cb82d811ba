"""The sampled, noisy camera option of CameraProjection."""

import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantValueSource, LogVectorOutput

from drake_vs import ConfigError, run_task
from drake_vs.camera import PinholeCamera, Target
from drake_vs.projection import CameraProjection, points_in_camera, project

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
