"""An arm run's metrics from its logs (joint-limit margins, manipulability, tracking)."""

from __future__ import annotations

import numpy as np

from drake_vs.arm.metrics import (
    ArmMetrics,
    joint_limit_margins,
    joint_path_length,
    max_speed_fraction,
    min_manipulability,
    saturated_time_fraction,
    settled_tracking_error_fraction,
    torque_over_limit,
    tracking_errors,
)
from drake_vs.arm.model import ArmModel
from drake_vs.simulation import metrics
from drake_vs.simulation.dense_output import hermite


def arm_run_metrics(model: ArmModel, limit_reached_margin: float, t: np.ndarray,
                    logs: dict[str, np.ndarray], settle_s: float = 0.0) -> ArmMetrics:
    """The arm's metrics from its logged joint trajectories: ``joint_positions``,
    ``joint_velocities`` and ``V_C``, one row per step at times ``t``; with dynamics also
    ``requested_joint_torques`` and ``joint_torques``, and ``settle_s`` the velocity loop's
    settling time (5 / K_v)."""
    q, q_dot, V_C = logs["joint_positions"], logs["joint_velocities"], logs["V_C"]
    margins = joint_limit_margins(q, model.position_lower, model.position_upper)
    k, joint = np.unravel_index(int(np.argmin(margins)), margins.shape)
    reached_at = limit_reached_margin
    jacobians = np.array([model.camera_jacobian(row) for row in q])
    moved = np.all(np.isfinite(q_dot), axis=1)  # the initial-only record has no q̇

    def margin_at(time_s: float) -> float:
        q_t = hermite(t, q, q_dot, time_s)
        return float(np.min(joint_limit_margins(
            q_t, model.position_lower, model.position_upper)))

    linear, angular = (tracking_errors(jacobians[moved], q_dot[moved], V_C[moved])
                       if moved.any() else (np.zeros(1), np.zeros(1)))
    dynamics = {}
    if moved.any():
        dynamics["max_settled_tracking_error_fraction"] = settled_tracking_error_fraction(
            t[moved], np.hypot(linear, angular), V_C[moved], settle_s)
    if "joint_torques" in logs and moved.any():
        requested, applied = logs["requested_joint_torques"], logs["joint_torques"]
        over, fraction = torque_over_limit(requested[moved], model.torque_upper)
        accelerations = [model.joint_accelerations(q_k, v_k, tau_k) for q_k, v_k, tau_k
                         in zip(q[moved], q_dot[moved], applied[moved], strict=True)]
        dynamics |= {
            "torque_saturated_fraction": saturated_time_fraction(
                t[moved], requested[moved], model.torque_upper),
            "max_torque_over_limit_Nm": over, "max_torque_fraction": fraction,
            "max_joint_acceleration_radps2": float(np.max(np.abs(accelerations)))}
    elif "joint_torques" in logs:  # ended before its first step
        dynamics = dict.fromkeys(("torque_saturated_fraction", "max_torque_over_limit_Nm",
                                  "max_torque_fraction", "max_joint_acceleration_radps2"), 0.0)
    return ArmMetrics(
        min_joint_limit_margin=float(margins[k, joint]),
        limiting_joint=int(joint) + 1,
        joint_limit_reached=bool(margins[k, joint] < reached_at),
        joint_limit_time_s=(metrics.first_crossing_time(
            t, np.min(margins, axis=1), reached_at, margin_at) if moved.any()
            else (float(t[0]) if margins[k, joint] < reached_at else None)),
        min_manipulability=min_manipulability(jacobians),
        joint_path_length_rad=joint_path_length(q),
        max_joint_speed_fraction=(max_speed_fraction(
            q_dot[moved], model.velocity_upper) if moved.any() else 0.0),
        max_tracking_error_linear_mps=float(np.max(linear)),
        max_tracking_error_angular_radps=float(np.max(angular)),
        **dynamics,
    )
