"""Placing the arm for a servo loop: its base and goal configuration, and each run's
initial configuration."""

from __future__ import annotations

import dataclasses as dc
import math
from pathlib import Path

import numpy as np
from pydrake.math import RigidTransform

from drake_vs.arm.ik import solve_ik
from drake_vs.arm.model import ArmModel, ArmModelError, bundled_model_file
from drake_vs.config.arm import ArmConfig


class ArmSetupError(ValueError):
    """An arm that cannot serve the scenario (unparsable model, unreachable goal, ...)."""


@dc.dataclass
class ArmPlacement:
    """The arm of a servo loop: its model with the base placed for the goal, and the goal
    configuration. Placed once per loop; each run finds its own initial configuration."""

    model: ArmModel
    q_goal: np.ndarray
    config: ArmConfig

    def initial_configuration(self, X_WC_initial: RigidTransform
                              ) -> tuple[np.ndarray | None, str | None]:
        """(q_initial, None) that puts the camera at ``X_WC_initial`` within the limits, or
        (None, why not): the configured initial joints, else inverse kinematics from the
        goal configuration (which keeps the arm's branch)."""
        model, config = self.model, self.config
        if config.initial_joint_positions_deg is not None:
            q_initial = np.radians(np.asarray(config.initial_joint_positions_deg, dtype=float))
            problem = outside_limits(model, q_initial)
            if problem is not None:
                return None, f"the initial configuration: {problem}"
            return q_initial, None
        solution = solve_ik(model, X_WC_initial, self.q_goal)
        if solution.q is None:
            why = ("only outside the joint limits" if solution.position_error_m < 1e-6
                   and solution.rotation_error_rad < 1e-6 else
                   f"inverse kinematics stopped {solution.position_error_m:.3g} m, "
                   f"{math.degrees(solution.rotation_error_rad):.3g}° from it")
            return None, f"the arm cannot reach the initial camera pose ({why})"
        return solution.q, None


def _model(config: ArmConfig) -> ArmModel:
    """The configured model, its limits overridden as asked, its base not yet placed."""
    model_file = (Path(config.model_file) if config.model_file
                  else bundled_model_file(config.model))
    try:
        model = ArmModel(model_file=model_file, flange_frame=config.flange_frame,
                         X_FC=config.X_FC.GetDeterministicValue())
    except ArmModelError as error:
        raise ArmSetupError(str(error)) from None
    if model.num_joints < 6:
        raise ArmSetupError(
            f"arm.model_file: {model_file} has {model.num_joints} joint"
            f"{'s' if model.num_joints > 1 else ''}; the camera's 6 degrees of freedom need "
            "at least 6")
    try:
        config.validate(model.num_joints)
    except ValueError as error:
        raise ArmSetupError(str(error)) from None
    if config.position_limits_deg is not None:
        limits = np.radians(np.asarray(config.position_limits_deg, dtype=float))
        model.position_lower, model.position_upper = limits[:, 0], limits[:, 1]
    if config.velocity_limits_deg_s is not None:
        model.velocity_upper = np.radians(np.asarray(config.velocity_limits_deg_s, float))
    if not (np.all(np.isfinite(model.position_lower))
            and np.all(np.isfinite(model.position_upper))):
        raise ArmSetupError("arm: every joint needs finite position limits (in the model or "
                            "in arm.position_limits_deg)")
    if not np.all(np.isfinite(model.velocity_upper)):
        raise ArmSetupError("arm: every joint needs a finite velocity limit (in the model or "
                            "in arm.velocity_limits_deg_s)")
    if config.torque_limits_Nm is not None:
        model.torque_upper = np.asarray(config.torque_limits_Nm, dtype=float)
    if config.dynamics:
        check_dynamics(model)
    return model


def check_dynamics(model: ArmModel) -> None:
    """Refuse a model that cannot be simulated with dynamics: links without inertia (a
    singular mass matrix), or a joint without a finite positive torque limit."""
    q_mid = (model.position_lower + model.position_upper) / 2
    smallest = float(np.min(np.linalg.eigvalsh(model.mass_matrix(q_mid))))
    if not smallest > 1e-9:
        raise ArmSetupError(
            f"arm.dynamics: {model.model_file.name} has no inertia for its joints (the mass "
            f"matrix's smallest eigenvalue is {smallest:.3g}): a kinematic model; give a "
            "model with link masses and inertias, or set arm.dynamics to false")
    for i, name in enumerate(model.joint_names):
        limit = model.torque_upper[i]
        if np.isnan(limit):
            raise ArmSetupError(
                f"arm.torque_limits_Nm: {model.model_file.name} gives {name} no torque limit "
                "(no actuator, or an effort limit of 0); give arm.torque_limits_Nm")
        if not (np.isfinite(limit) and limit > 0):
            raise ArmSetupError(
                f"arm.torque_limits_Nm: {name}'s torque limit in {model.model_file.name} is "
                f"{limit:g} N·m; it must be finite and positive (or give "
                "arm.torque_limits_Nm)")


def outside_limits(model: ArmModel, q: np.ndarray) -> str | None:
    """Which joint of q is outside its limits, in words; None if none is."""
    for i, name in enumerate(model.joint_names):
        if not model.position_lower[i] <= q[i] <= model.position_upper[i]:
            return (f"{name} at {math.degrees(q[i]):.2f}° is outside its limits "
                    f"[{math.degrees(model.position_lower[i]):.1f}°, "
                    f"{math.degrees(model.position_upper[i]):.1f}°]")
    return None


def gravity_overload(model: ArmModel, q: np.ndarray) -> str | None:
    """Which joint cannot hold the arm still at q against gravity within its torque limit, in
    words; None if every joint can."""
    needed = np.abs(model.gravity_torques(q))
    over = np.flatnonzero(needed > model.torque_upper)
    if len(over) == 0:
        return None
    i = over[0]
    return (f"{model.joint_names[i]} needs {needed[i]:.3g} N·m to hold the arm against "
            f"gravity, beyond its {model.torque_upper[i]:.3g} N·m limit")


def place_arm(config: ArmConfig, *, X_WD: RigidTransform) -> ArmPlacement:
    """The arm placed for a loop whose goal is X_WD.

    Raises:
        ArmSetupError: for a model that does not load, a goal configuration outside the
            limits, or (with a given base pose) a goal pose the arm cannot reach.
    """
    model = _model(config)  # its validation checked the goal's length
    q_goal = np.radians(np.asarray(config.resolved_goal_deg(), dtype=float))
    if config.X_WB is None:
        model.X_WB = X_WD @ model.X_WC(q_goal).inverse()
    else:
        model.X_WB = config.X_WB.GetDeterministicValue()
        solution = solve_ik(model, X_WD, q_goal)
        if solution.q is None:
            raise ArmSetupError(
                "arm: the goal pose is not reachable within the joint limits from the given "
                f"base pose (left {solution.position_error_m:.3g} m, "
                f"{math.degrees(solution.rotation_error_rad):.3g}° from it)")
        q_goal = solution.q
    problem = outside_limits(model, q_goal)
    if problem is not None:
        raise ArmSetupError(f"arm: the goal configuration is not allowed: {problem}")
    return ArmPlacement(model, q_goal, config)
