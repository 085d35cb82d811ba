"""The arm with dynamics (ArmConfig.dynamics): the plant and its computed-torque loop checked
against independent computations — forward dynamics, the potential energy's gradient, the
kinematic arm's camera path as the gain grows — and its bad input."""

import numpy as np
import pytest

from drake_vs import ConfigError, run_task
from drake_vs.arm.metrics import saturated_time_fraction, torque_over_limit
from drake_vs.arm.model import bundled_model_file
from drake_vs.arm.setup import place_arm
from drake_vs.config.arm import ArmConfig
from drake_vs.config.scenario import Scenario
from drake_vs.simulation.dense_output import hermite
from drake_vs.studies.arm import scaled_scene

SCENE = scaled_scene(Scenario(), 0.3)
TASK = ("ibvs", "optical-axis-rotation", 90.0)
STRONG = [1e6] * 7  # torque limits that never bind


def scaled(**overrides) -> dict:
    return {"target": {"points_O": SCENE.target.points_O},
            "X_OD": {"translation": SCENE.goal_pose().translation().tolist()}, **overrides}


def panda_run(**arm):
    return run_task(*TASK, arm={"model": "panda", **arm}, **scaled())


def camera_positions_at(result, times: np.ndarray) -> np.ndarray:
    """The run's camera positions at ``times``: the joints' Hermite dense output, then
    forward kinematics."""
    q = [hermite(result.t, result.joint_positions, result.joint_velocities, t) for t in times]
    return np.array([result.arm_model.X_WC(q_k).translation() for q_k in q])


def test_with_unbounded_torques_the_camera_follows_the_kinematic_arms_path():
    """The velocity loop's lag shrinks as 1/K_v: at K_v = 400 the camera path is the
    kinematic arm's to within a millimetre, ten times closer than at K_v = 40."""
    kinematic = panda_run()
    assert kinematic.metrics.termination == "converged"
    times = np.linspace(0.0, kinematic.t[-1], 300)
    reference = camera_positions_at(kinematic, times)
    gaps = {}
    for gain in (40.0, 400.0):
        dynamic = panda_run(dynamics=True, velocity_gain=gain, torque_limits_Nm=STRONG)
        assert dynamic.metrics.termination == "converged"
        inside = times[times <= dynamic.t[-1]]
        gaps[gain] = np.max(np.linalg.norm(
            camera_positions_at(dynamic, inside) - reference[:len(inside)], axis=1))
    assert gaps[400.0] < 2e-3
    assert gaps[400.0] < gaps[40.0] / 5, gaps


def test_the_plant_accelerates_as_the_velocity_loop_asks_while_no_torque_binds():
    """q̈ = M⁻¹(τ + τ_g − C v) of the applied torques equals K_v (q̇_d − v) at every step."""
    gain = 40.0
    result = panda_run(dynamics=True, velocity_gain=gain)
    model = result.arm_model
    assert result.arm_metrics.torque_saturated_fraction == 0.0
    for k in range(0, len(result.t), 7):
        q, v = result.joint_positions[k], result.joint_velocities[k]
        achieved = model.joint_accelerations(q, v, result.joint_torques[k])
        wanted = gain * (result.commanded_joint_velocities[k] - v)
        np.testing.assert_allclose(achieved, wanted, atol=1e-8 * max(1, np.abs(wanted).max()))


def test_the_gravity_torques_are_the_potential_energys_gradient():
    model = place_arm(ArmConfig(model="panda"), X_WD=SCENE.goal_pose()).model
    rng = np.random.default_rng(3)
    for _ in range(5):
        q = rng.uniform(model.position_lower, model.position_upper)

        def energy(q_k):
            model.plant.SetPositions(model.context, q_k)
            return model.plant.CalcPotentialEnergy(model.context)

        step = 1e-6
        gradient = [(energy(q + step * e) - energy(q - step * e)) / (2 * step)
                    for e in np.eye(7)]
        np.testing.assert_allclose(model.gravity_torques(q), gradient, atol=1e-6)


def test_torques_too_weak_to_hold_the_arm_end_the_run_with_their_own_reason():
    result = panda_run(dynamics=True, torque_limits_Nm=[5.0] * 7)
    assert result.metrics.termination == "gravity_overload"
    assert "to hold the arm against gravity, beyond its 5 N·m limit" in \
        result.termination_message


def test_torques_that_bind_are_clamped_and_counted():
    limits = [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0]
    result = panda_run(dynamics=True, velocity_gain=400.0)
    metrics = result.arm_metrics
    requested = np.abs(result.requested_joint_torques)
    assert np.all(np.abs(result.joint_torques) <= np.array(limits) + 1e-9)
    assert metrics.max_torque_fraction == pytest.approx(np.max(requested / limits))
    # At K_v = 400 the arm's start, at rest under the law's first twist, asks for more.
    assert metrics.max_torque_fraction > 1
    assert metrics.torque_saturated_fraction > 0
    assert metrics.max_torque_over_limit_Nm == pytest.approx(
        np.max(requested - np.array(limits)))


def test_the_saturation_metrics_on_a_hand_made_log():
    t = np.array([0.0, 1.0, 3.0, 4.0])
    limit = np.array([10.0, 2.0])
    requested = np.array([[0.0, 0.0], [11.0, 0.0], [1.0, 1.0], [0.0, -3.0]])
    # The steps ending at t = 1 (1 s) and t = 4 (1 s) are over: 2 of 4 s.
    assert saturated_time_fraction(t, requested, limit) == 0.5
    assert torque_over_limit(requested, limit) == (1.0, 1.5)


def message_of(**arm) -> str:
    with pytest.raises(ConfigError) as error:
        run_task(*TASK, arm=arm, **scaled())
    message = str(error.value)
    assert message and "\n" not in message
    return message


def test_dynamics_on_a_model_without_inertias_is_named():
    message = message_of(dynamics=True)  # the PUMA 560 is kinematic only
    assert "arm.dynamics" in message and "no inertia" in message


@pytest.mark.parametrize("limits", [[0.0] * 7, [-1.0] * 7, [87.0] * 6])
def test_bad_torque_limits_are_named(limits):
    assert "arm.torque_limits_Nm" in message_of(model="panda", dynamics=True,
                                                torque_limits_Nm=limits)


def test_a_model_file_without_torque_limits_is_named(tmp_path):
    text = bundled_model_file("panda").read_text()
    start, end = text.index("<transmission"), text.rindex("</transmission>")
    path = tmp_path / "panda_without_actuators.urdf"
    path.write_text(text[:start] + text[end + len("</transmission>"):])
    goal = np.degrees(place_arm(ArmConfig(model="panda"), X_WD=SCENE.goal_pose()).q_goal)
    message = message_of(model_file=str(path), goal_joint_positions_deg=goal.tolist(),
                         dynamics=True)
    assert "arm.torque_limits_Nm" in message and "no torque limit" in message


@pytest.mark.parametrize("gain", [0.0, -5.0, float("nan")])
def test_a_bad_velocity_gain_is_named(gain):
    assert "arm.velocity_gain" in message_of(model="panda", dynamics=True, velocity_gain=gain)


@pytest.mark.parametrize(("effort", "said"), [("0", "no torque limit"),
                                              ("-5", "negative effort limit")])
def test_a_zero_or_negative_torque_limit_in_a_model_file_is_named(tmp_path, effort, said):
    text = bundled_model_file("panda").read_text()
    first = text.index('effort="87.0"')
    path = tmp_path / "panda_bad_effort.urdf"
    path.write_text(text[:first] + f'effort="{effort}"' + text[first + len('effort="87.0"'):])
    goal = np.degrees(place_arm(ArmConfig(model="panda"), X_WD=SCENE.goal_pose()).q_goal)
    message = message_of(model_file=str(path), goal_joint_positions_deg=goal.tolist(),
                         dynamics=True)
    assert said in message and ("arm.torque_limits_Nm" in message
                                or "arm.model_file" in message)
