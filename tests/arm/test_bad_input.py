"""Bad arm input ends in a one-line ConfigError or a stated termination reason, never a
traceback: unloadable models, unreachable goals, singular or out-of-limit starts, invalid
fields, and the command line."""

import math

import numpy as np
import pytest
from support.arm_errors import config_error

import drake_vs
import drake_vs.cli
from drake_vs import ConfigError
from drake_vs.config.scenario import scenario_with

# The run of config_error (support.arm_errors).
METHOD, TASK, AMOUNT = "pbvs", "optical-axis-rotation", 30
GOAL_DEG = [0.0, 10.0, -190.0, 75.0, 70.0, 90.0]  # the PUMA 560's default goal
# Corke's PUMA 560 limits, degrees.
LIMITS_DEG = [[-160, 160], [-45, 225], [-225, 45], [-110, 170], [-100, 100], [-266, 266]]


def scenario(**arm):
    return scenario_with(method=METHOD, task=TASK, amount=AMOUNT, arm=arm)


@pytest.mark.parametrize("text", ["<robot name='r'><link name=", "not a model at all <<<", ""])
def test_a_model_file_that_does_not_parse(tmp_path, text):
    path = tmp_path / "garbage.urdf"
    path.write_text(text)
    message = config_error(model_file=str(path))
    assert str(path) in message and "arm.model_file" in message


def test_a_model_file_of_an_unknown_type(tmp_path):
    path = tmp_path / "arm.txt"
    path.write_text("joint1 0 0 0.4318\n")
    message = config_error(model_file=str(path))
    assert str(path) in message and "arm.model_file" in message


def test_a_missing_model_file(tmp_path):
    path = tmp_path / "nowhere" / "puma.urdf"
    message = config_error(model_file=str(path))
    assert str(path) in message and "no such file" in message


def test_a_missing_flange_frame():
    message = config_error(flange_frame="nope")
    assert "arm.flange_frame" in message and "'nope'" in message


def test_a_model_without_joints(tmp_path):
    path = tmp_path / "rigid.urdf"
    path.write_text('<robot name="r"><link name="base_link"/><link name="flange"/>'
                    '<joint name="j" type="fixed"><parent link="base_link"/>'
                    '<child link="flange"/></joint></robot>')
    assert str(path) in config_error(model_file=str(path))


def test_a_goal_the_arm_cannot_reach():
    message = config_error(X_WB={"translation": [5.0, 0.0, 0.0]})
    assert "not reachable" in message and "goal" in message


@pytest.mark.parametrize(
    ("arm", "field"),
    [
        ({"mapping": "bogus"}, "arm.mapping"),
        ({"dls_max_damping": -0.1}, "arm.dls_max_damping"),
        ({"dls_singular_value_threshold": -1.0}, "arm.dls_singular_value_threshold"),
        ({"dik_time_step_s": 0.0}, "arm.dik_time_step_s"),
        ({"goal_joint_positions_deg": [0.0, 10.0, -190.0]}, "arm.goal_joint_positions_deg"),
        ({"initial_joint_positions_deg": [0.0] * 7}, "arm.initial_joint_positions_deg"),
        ({"velocity_limits_deg_s": [180.0] * 5}, "arm.velocity_limits_deg_s"),
        ({"velocity_limits_deg_s": [180.0] * 5 + [0.0]}, "arm.velocity_limits_deg_s"),
        ({"position_limits_deg": [[-90, 90]]}, "arm.position_limits_deg"),
        ({"position_limits_deg": [*LIMITS_DEG[:5], [10, -10]]}, "arm.position_limits_deg[5]"),
    ],
)
def test_invalid_fields_are_named(arm, field):
    assert field in config_error(**arm)


def test_a_goal_configuration_outside_the_limits():
    goal = [*GOAL_DEG[:4], 120.0, GOAL_DEG[5]]
    message = config_error(goal_joint_positions_deg=goal)
    assert "joint5" in message and "goal" in message


def test_an_unknown_arm_setting():
    with pytest.raises(ConfigError) as raised:
        scenario(mapping="dls", gain_of_the_arm=3.0)
    assert "gain_of_the_arm" in str(raised.value) and "\n" not in str(raised.value)


# A goal with the wrist bent by 20°, and a start with it straight (q5 = 0, the PUMA's wrist
# singularity: the axes of joints 4 and 6 coincide) and the camera still seeing the target.
# (From ArmConfig's default goal, q5 = 0 swings the target out of the image at t = 0.)
BENT_GOAL_DEG = [0.0, 10.0, -190.0, 75.0, 20.0, 90.0]
SINGULAR_START_DEG = [0.0, 10.0, -190.0, 75.0, 0.0, 90.0]


def test_a_singular_start_without_damping_ends_as_singular():
    result = drake_vs.run_task(METHOD, TASK, AMOUNT, arm={
        "goal_joint_positions_deg": BENT_GOAL_DEG,
        "initial_joint_positions_deg": SINGULAR_START_DEG,
        "dls_max_damping": 0.0, "dls_singular_value_threshold": 0.0})
    assert result.metrics.termination == "singular"
    assert "singular" in result.termination_message
    assert "\n" not in result.termination_message
    assert result.t[-1] == 0.0  # stopped at the first derivative, before any step
    np.testing.assert_allclose(result.joint_positions[-1], np.radians(SINGULAR_START_DEG))
    assert result.arm_metrics.min_manipulability < 1e-7


@pytest.mark.parametrize("mapping", ["dls", "dik"])
def test_a_singular_start_with_the_default_mapping_settings_converges(mapping):
    """Default damping (or differential IK) moves the wrist out of the singularity and on to
    the goal configuration."""
    result = drake_vs.run_task(METHOD, TASK, AMOUNT, arm={
        "goal_joint_positions_deg": BENT_GOAL_DEG,
        "initial_joint_positions_deg": SINGULAR_START_DEG, "mapping": mapping})
    assert result.metrics.termination == "converged", result.termination_message
    np.testing.assert_allclose(np.degrees(result.joint_positions[0]), SINGULAR_START_DEG,
                               atol=1e-9)
    np.testing.assert_allclose(np.degrees(result.joint_positions[-1]), BENT_GOAL_DEG, atol=1.0)
    assert result.arm_metrics.min_manipulability < 1e-7  # it did start at the singularity
    assert not result.arm_metrics.joint_limit_reached


@pytest.mark.parametrize(("joint", "value"), [(4, 120.0), (1, -60.0), (5, 300.0)])
def test_an_initial_configuration_outside_the_limits_is_unreachable(joint, value):
    start = list(GOAL_DEG)
    start[joint] = value
    result = drake_vs.run_task(METHOD, TASK, AMOUNT, arm={"initial_joint_positions_deg": start})
    assert result.metrics.termination == "unreachable"
    message = result.termination_message
    assert f"joint{joint + 1}" in message and "outside its limits" in message
    assert "\n" not in message
    lower, upper = LIMITS_DEG[joint]
    assert f"{lower:.1f}" in message and f"{upper:.1f}" in message
    assert len(result.t) == 1  # nothing was simulated


def test_an_initial_camera_pose_the_arm_cannot_reach():
    """A far initial camera pose (given in the goal frame, 3 m back) is unreachable."""
    result = drake_vs.run_task(METHOD, TASK, AMOUNT,
                               X_DC_initial={"translation": [0.0, 0.0, -3.0]}, arm={})
    assert result.metrics.termination == "unreachable"
    assert "cannot reach the initial camera pose" in result.termination_message


def test_the_command_line_reports_a_bad_mapping_on_one_line(capsys):
    status = drake_vs.cli.main(["run", "--method", METHOD, "--task", TASK, "--amount", "30",
                                "--set", "{arm: {mapping: bogus}}"])
    assert status == 2
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1, captured.err
    assert "arm.mapping" in lines[0] and "bogus" in lines[0]
    assert "Traceback" not in captured.err


def test_the_command_line_reports_an_unparsable_model_on_one_line(capsys, tmp_path):
    path = tmp_path / "garbage.urdf"
    path.write_text("<robot")
    status = drake_vs.cli.main(["run", "--method", METHOD, "--task", TASK, "--amount", "30",
                                "--set", f"{{arm: {{model_file: '{path}'}}}}"])
    assert status == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and str(path) in lines[0]


def test_the_bundled_arm_runs():
    """The control case of this file: the default arm converges on the task."""
    result = drake_vs.run_task(METHOD, TASK, 120, arm={})
    assert result.metrics.termination == "converged", result.termination_message
    assert result.joint_positions.shape[1] == 6
    assert math.isfinite(result.arm_metrics.min_manipulability)


def test_an_unknown_bundled_model_is_named():
    message = config_error(model="puma600")
    assert "arm.model" in message and "'puma600'" in message and "panda" in message


def test_a_model_file_without_a_goal_configuration_is_named(tmp_path):
    from drake_vs.arm.model import bundled_model_file

    message = config_error(model_file=str(bundled_model_file("panda")))
    assert "arm.goal_joint_positions_deg" in message and "7 angles" in message


def test_a_model_with_fewer_than_six_joints_is_named(tmp_path):
    joints = "".join(
        f'<link name="l{i}"/><joint name="j{i}" type="revolute"><parent link="l{i - 1}"/>'
        f'<child link="l{i}"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>'
        '<limit lower="-1" upper="1" velocity="1" effort="1"/></joint>' for i in range(1, 4))
    path = tmp_path / "three_joints.urdf"
    path.write_text(f'<robot name="r"><link name="l0"/>{joints}<link name="flange"/>'
                    '<joint name="f" type="fixed"><parent link="l3"/><child link="flange"/>'
                    '</joint></robot>')
    message = config_error(model_file=str(path), goal_joint_positions_deg=[0.0] * 3)
    assert "arm.model_file" in message and "has 3 joints" in message
    assert "at least 6" in message
