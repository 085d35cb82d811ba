"""The servo loop on the arm: the same camera motion as the free camera when the
limits are far and the mapping exact; a constructed path that must cross a joint limit."""

import math

import numpy as np
import pytest
from pydrake.math import RotationMatrix

from drake_vs import run_task
from drake_vs.config.scenario import Scenario
from drake_vs.studies.arm import scaled_scene

SCALE = 0.3  # the scene the arm study uses: everything below is inside the PUMA's reach
TIGHT = {"accuracy": 1e-10}
FAR_AND_EXACT = {"position_limits_deg": [[-1e4, 1e4]] * 6, "dls_max_damping": 0.0,
                 "dls_singular_value_threshold": 0.0}


def scaled(**overrides) -> dict:
    scene = scaled_scene(Scenario(), SCALE)
    return {"target": {"points_O": scene.target.points_O},
            "X_OD": {"translation": scene.goal_pose().translation().tolist()}, **overrides}


@pytest.mark.parametrize(("method", "task", "amount"), [
    ("pbvs", "optical-axis-rotation", 120.0),
    ("shortest-path", "general-motion", 40.0),
    ("ibvs", "feature-plane-rotation", 40.0),
    ("2.5d", "y-axis-rotation", 30.0),
    ("partitioned", "optical-axis-translation", -0.2),
])
@pytest.mark.parametrize("horizon_s", [0.7, 2.0])
def test_arm_with_far_limits_moves_the_camera_as_the_free_camera(method, task, amount,
                                                                  horizon_s):
    common = scaled(simulator_config=TIGHT, horizon_s=horizon_s, stop_at_convergence=False)
    free = run_task(method, task, amount, **common)
    arm = run_task(method, task, amount, arm=FAR_AND_EXACT, **common)
    assert free.metrics.termination == arm.metrics.termination == "horizon"
    assert arm.t[-1] == pytest.approx(horizon_s, abs=1e-12)
    np.testing.assert_allclose(arm.p_WC[0], free.p_WC[0], atol=1e-9)
    np.testing.assert_allclose(arm.p_WC[-1], free.p_WC[-1], atol=1e-6)
    R_free_arm = free.R_WC[-1].T @ arm.R_WC[-1]
    assert RotationMatrix(R_free_arm).ToAngleAxis().angle() < 1e-6
    # The camera followed the law's twist: J q̇ = V_C at every step.
    assert arm.arm_metrics.max_tracking_error_linear_mps < 1e-9
    assert arm.arm_metrics.max_tracking_error_angular_radps < 1e-9


def test_arm_converges_when_the_free_camera_does_at_the_same_time():
    free = run_task("shortest-path", "general-motion", 40.0, **scaled(simulator_config=TIGHT))
    arm = run_task("shortest-path", "general-motion", 40.0, arm=FAR_AND_EXACT,
                   **scaled(simulator_config=TIGHT))
    assert free.metrics.termination == arm.metrics.termination == "converged"
    assert arm.metrics.time_to_convergence_s == pytest.approx(
        free.metrics.time_to_convergence_s, abs=1e-6)


# The constructed case. The camera (on joint 6's axis, looking along it) starts turned by
# 240° about its optical axis from the goal, with joint 6 at 90° + 240° = 330°; its upper
# limit is 345°. The law turns the camera the short way, by 120° the other way round, so
# under PBVS q6(t) = 330° + 120°(1 − e^(−t)) with every other joint still: it crosses 345° at
# t = ln(8/7). Staying inside would need the long way (−240°) to the goal at 90°.
GOAL_DEG = [0.0, 10.0, -190.0, 75.0, 70.0, 90.0]
START_DEG = [*GOAL_DEG[:5], 330.0]
LIMITS_DEG = [[-160, 160], [-45, 225], [-225, 45], [-110, 170], [-100, 100], [-10, 345]]
CROSSING_S = math.log(8.0 / 7.0)


def wound_up(mapping: str, **overrides):
    arm = {"initial_joint_positions_deg": START_DEG, "goal_joint_positions_deg": GOAL_DEG,
           "position_limits_deg": LIMITS_DEG, "mapping": mapping,
           "limit_reached_margin": 1e-9}
    return run_task("pbvs", "optical-axis-rotation", 0.0, arm=arm, estimator="true-pose",
                    **scaled(simulator_config=TIGHT, **overrides))


def test_a_path_that_must_cross_a_joint_limit_ends_there():
    result = wound_up("dls")
    assert result.metrics.termination == "joint_limit"
    # The camera started 120° (the short way) from the goal.
    assert result.metrics.max_camera_rotation_deg == pytest.approx(120.0, abs=1e-6)
    q = np.degrees(result.joint_positions)
    np.testing.assert_allclose(q[:, :5], np.tile(GOAL_DEG[:5], (len(q), 1)), atol=1e-7)
    expected = 330.0 + 120.0 * (1.0 - np.exp(-result.t))
    inside = result.t <= CROSSING_S
    np.testing.assert_allclose(q[inside, 5], expected[inside], atol=1e-6)
    metrics = result.arm_metrics
    assert metrics.joint_limit_reached
    assert metrics.limiting_joint == 6
    assert metrics.joint_limit_time_s == pytest.approx(CROSSING_S, abs=1e-6)
    # The run stopped at the end of the step that crossed: a little past the limit.
    overshoot_deg = -metrics.min_joint_limit_margin * 355.0
    assert 0.0 < overshoot_deg == pytest.approx(q[-1, 5] - 345.0, abs=1e-9)
    assert "joint6 reached its limit at t = 0.1335 s" in result.termination_message


def test_differential_ik_holds_the_limit_and_the_camera_stops_following():
    result = wound_up("dik", horizon_s=3.0)
    assert result.metrics.termination == "horizon"  # stuck at the limit, never converges
    q = np.degrees(result.joint_positions)
    assert q[:, 5].max() <= 345.0 + 1e-6
    assert q[-1, 5] == pytest.approx(345.0, abs=1e-3)
    metrics = result.arm_metrics
    assert metrics.joint_limit_reached and metrics.limiting_joint == 6
    # DIK slows joint 6 only near the limit (q + q̇Δt ≤ 345°, Δt = 0.01 s), then closes in
    # as e^(−t/Δt): the margin reaches 1e-9 of the range within ~20 Δt of the free crossing.
    assert CROSSING_S - 1e-3 < metrics.joint_limit_time_s < CROSSING_S + 20 * 0.01
    assert metrics.max_joint_speed_fraction <= 1.0 + 1e-9  # the velocity limit holds too
    # Held at the limit while the law still asks to turn: the twist is not followed.
    assert metrics.max_tracking_error_angular_radps > 0.1


def test_the_arm_scene_file_is_the_arm_studys_scaled_scene():
    from pathlib import Path

    from drake_vs.config.scenario import load_scenario

    path = Path(__file__).resolve().parents[1] / "experiments" / "arm_scene.yaml"
    scenario = load_scenario(filename=path)
    # Independently: the standard target (docs/setup.md) and goal distance times 0.3.
    standard = [[0.25, 0.25, 0.0], [-0.25, 0.25, 0.0], [-0.25, -0.25, 0.0],
                [0.25, -0.25, 0.0], [0.125, 0.0, 0.05], [-0.125, 0.125, -0.05]]
    np.testing.assert_allclose(scenario.target.points_O, 0.3 * np.array(standard),
                               atol=1e-15)
    np.testing.assert_allclose(scenario.goal_pose().translation(), [0, 0, -0.45])
    assert scenario.arm is not None
    np.testing.assert_allclose(scenario.target.p_OP,
                               scaled_scene(Scenario(), SCALE).target.p_OP, atol=1e-15)
