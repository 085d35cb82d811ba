"""A loop built once and run from many starts gives what a loop built for each run gives.

Each scenario below runs through one ``ServoRunner`` after other starts of the same loop
(including starts that end before the first step), and is compared with the same scenario
on a diagram built for it alone: every trajectory equal to 1e-12, the same integrator
statistics, metrics and termination.
"""

from pathlib import Path

import numpy as np
import pytest

from drake_vs.config.scenario import load_scenario, scenario_with
from drake_vs.loop.diagram import make_diagram
from drake_vs.simulation.simulate import ServoRunner, loop_key, run, runner_for

ARM_SCENE = Path(__file__).resolve().parents[1] / "experiments" / "arm_scene.yaml"
# (task, amount) starts run through one loop in this order; the 180° optical-axis rotation
# of IBVS diverges, and 1.4 m toward the target (0.1 m from it) starts with the features
# outside the image: that run ends at t = 0, before the first step.
STARTS = [("general-motion", 40.0), ("optical-axis-rotation", 180.0),
          ("optical-axis-translation", 1.4), ("feature-plane-rotation", 60.0),
          ("general-motion", 40.0)]
TRAJECTORIES = ("t", "p_WC", "q_WC", "image_points", "measured_image_points", "V_C",
                "joint_positions", "joint_velocities")


def assert_same_run(reused, rebuilt) -> None:
    assert reused.metrics.termination == rebuilt.metrics.termination
    assert reused.termination_message == rebuilt.termination_message
    assert reused.integrator_steps == rebuilt.integrator_steps
    assert reused.derivative_evaluations == rebuilt.derivative_evaluations
    for name in TRAJECTORIES:
        a, b = getattr(reused, name), getattr(rebuilt, name)
        if a is None or b is None:
            assert a is None and b is None, name
            continue
        assert a.shape == b.shape, name
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-12, equal_nan=True, err_msg=name)
    for key, value in rebuilt.summary().items():
        if key != "wall_time_s":
            assert reused.summary()[key] == value, key


def rebuilt_run(scenario):
    """The scenario on a diagram built for it alone."""
    return ServoRunner(scenario).run(scenario)


@pytest.mark.parametrize("method", ["pbvs", "shortest-path", "hybrid", "deguchi", "ibvs",
                                    "2.5d", "partitioned"])
def test_every_law_reused_equals_rebuilt(method):
    base = scenario_with(method=method)
    runner = ServoRunner(base)
    for task, amount in STARTS:
        scenario = scenario_with(base, task=task, amount=amount)
        assert_same_run(runner.run(scenario), rebuilt_run(scenario))


@pytest.mark.parametrize("sensor", [
    {"frame_period_s": 0.05},
    {"frame_period_s": 0.04, "latency_frames": 2},
    {"frame_period_s": 0.05, "noise_std_px": 1.0, "noise_seed": 3},
])
def test_sampled_delayed_and_noisy_cameras_reused_equal_rebuilt(sensor):
    base = scenario_with(method="hybrid", sensor=sensor)
    runner = ServoRunner(base)
    for task, amount in STARTS[:2] + STARTS[3:]:
        scenario = scenario_with(base, task=task, amount=amount)
        assert_same_run(runner.run(scenario), rebuilt_run(scenario))


@pytest.mark.parametrize("mapping", ["dls", "dik"])
def test_the_arm_reused_equals_rebuilt(mapping):
    base = scenario_with(load_scenario(filename=ARM_SCENE), method="ibvs",
                         arm={"mapping": mapping})
    runner = ServoRunner(base)
    # The last start is out of the arm's reach: "unreachable", nothing simulated.
    for task, amount in [("general-motion", 30.0), ("optical-axis-rotation", 150.0),
                         ("general-motion", 30.0), ("optical-axis-translation", -0.3)]:
        scenario = scenario_with(base, task=task, amount=amount)
        assert_same_run(runner.run(scenario), rebuilt_run(scenario))


def test_a_given_initial_pose_reused_equals_rebuilt():
    from pydrake.common.schema import Transform
    from pydrake.math import RigidTransform, RollPitchYaw

    base = scenario_with(method="shortest-path", estimator="fiore")
    runner = ServoRunner(base)
    for roll in (0.3, -0.5, 0.3):
        X_DC = RigidTransform(RollPitchYaw(roll, 0.1, 0.8), [0.2, -0.1, 0.3])
        scenario = scenario_with(base, X_DC_initial=Transform(X_DC))
        assert_same_run(runner.run(scenario), rebuilt_run(scenario))


def test_run_builds_a_loop_once_per_loop_key():
    a = scenario_with(method="pbvs", task="general-motion", amount=20.0, gain=1.25)
    b = scenario_with(a, task="y-axis-rotation", amount=30.0)
    assert loop_key(a) == loop_key(b)
    assert loop_key(scenario_with(a, gain=1.5)) != loop_key(a)
    first = run(scenario=a)
    runner = runner_for(b)
    assert runner is runner_for(a)
    assert_same_run(run(scenario=b), rebuilt_run(b))
    assert_same_run(run(scenario=a), first)


def test_a_runner_refuses_a_scenario_of_another_loop():
    runner = ServoRunner(scenario_with(method="pbvs"))
    with pytest.raises(ValueError, match="another scenario"):
        runner.run(scenario_with(method="shortest-path"))


def test_the_default_context_of_a_built_loop_starts_at_the_scenarios_start():
    """make_diagram alone (for a user's own diagram) still starts where the scenario does."""
    scenario = scenario_with(method="pbvs", task="optical-axis-rotation", amount=90.0)
    loop = make_diagram(scenario=scenario)
    context = loop.diagram.CreateDefaultContext()
    X_WC = loop.diagram.GetOutputPort("X_WC").Eval(context)
    expected = loop.start_of(scenario).X_WC_initial
    np.testing.assert_allclose(X_WC.GetAsMatrix4(), expected.GetAsMatrix4(), atol=1e-15)
    angle = np.degrees(X_WC.rotation().InvertAndCompose(loop.X_WD.rotation()).ToAngleAxis()
                       .angle())
    assert angle == pytest.approx(90.0, abs=1e-9)
