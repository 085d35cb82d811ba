"""The arm in the loop: joint positions integrated under the law's twist (ArmKinematics)."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import BasicVector, ContinuousStateIndex, LeafSystem

from drake_vs.arm.mapping import damped_least_squares, differential_ik, dik_parameters
from drake_vs.arm.model import ArmModel
from drake_vs.arm.redundancy import (
    gradient_projection,
    joint_limit_task,
    large_projection,
    row_space_complement,
)
from drake_vs.config.arm import SECONDARY_TASKS, ArmConfig
from drake_vs.plant.kinematics import pose_state, state_prerequisites
from drake_vs.plant.trial_stages import TrialStages


class JointVelocityMapping:
    """q̇(q, V_C): the law's twist mapped to joint velocities by DLS or Drake's differential
    IK (drake_vs.arm.mapping), the arm's Jacobian from its model; under DLS optionally with a
    joint-limit avoidance in the task's null space (drake_vs.arm.redundancy)."""

    def __init__(self, *, model: ArmModel, mapping: str = "dls", dls_max_damping: float = 0.05,
                 dls_singular_value_threshold: float = 0.05,
                 dik_time_step_s: float = 0.01, secondary_task: str = "none",
                 joint_limit_activation: float = 0.1, joint_limit_smoothing: float = 0.3,
                 secondary_task_gain: float = 2.0,
                 large_projection_switch: tuple[float, float] = (1e-3, 1e-2)) -> None:
        self._model = model
        self._dls = {"max_damping": dls_max_damping,
                     "threshold": dls_singular_value_threshold}
        if secondary_task not in SECONDARY_TASKS:
            raise ValueError(f"unknown secondary task {secondary_task!r}")
        if secondary_task != "none" and mapping != "dls":
            raise ValueError("a secondary task needs the DLS mapping")
        self._secondary_task = secondary_task
        self._joint_limit_task = {"activation": joint_limit_activation,
                                  "smoothing": joint_limit_smoothing,
                                  "gain": secondary_task_gain}
        self._switch = {"switch_low": large_projection_switch[0],
                        "switch_high": large_projection_switch[1]}
        self._dik = (dik_parameters(lower=model.position_lower, upper=model.position_upper,
                                    velocity_limit=model.velocity_upper,
                                    time_step_s=dik_time_step_s)
                     if mapping == "dik" else None)

    def __call__(self, q: np.ndarray, V_C: np.ndarray) -> np.ndarray:
        J = self._model.camera_jacobian(q)
        if self._dik is not None:
            return differential_ik(q, J, V_C, self._dik)
        if self._secondary_task == "none":
            return damped_least_squares(J, V_C, **self._dls)
        svd = np.linalg.svd(J, full_matrices=False)  # one SVD for DLS and the projector
        q_dot = damped_least_squares(J, V_C, svd=svd, **self._dls)
        P = row_space_complement(svd[2])
        z = joint_limit_task(q, self._model.position_lower, self._model.position_upper,
                             **self._joint_limit_task)
        if self._secondary_task == "gradient-projection":
            return gradient_projection(J, q_dot, z, P=P)
        return large_projection(J, V_C, q_dot, z, P=P, **self._switch)


def mapping_arguments(config: ArmConfig) -> dict:
    """JointVelocityMapping's (and ArmKinematics's) keyword arguments from an ArmConfig."""
    return {"mapping": config.mapping, "dls_max_damping": config.dls_max_damping,
            "dls_singular_value_threshold": config.dls_singular_value_threshold,
            "dik_time_step_s": config.dik_time_step_s, "secondary_task": config.secondary_task,
            "joint_limit_activation": config.joint_limit_activation,
            "joint_limit_smoothing": config.joint_limit_smoothing,
            "secondary_task_gain": config.secondary_task_gain,
            "large_projection_switch": tuple(config.large_projection_switch)}


class ArmKinematics(LeafSystem):
    """Joint positions q as continuous state, q̇ from V_C by DLS or Drake's differential IK
    (under DLS, on a redundant arm, optionally with a joint-limit avoidance in the task's null
    space), the camera pose by forward kinematics. A drop-in for CameraKinematics.

    Ports:

    - input ``V_C``: vector 6, the commanded camera twist [v; ω] (docs/conventions.md).
    - output ``X_WC``: abstract RigidTransform, forward kinematics of q (state only).
    - output ``camera_state``: vector 7, [q_WC (w, x, y, z); p_WC] of that pose.
    - output ``joint_positions``: vector n, q (rad).
    - output ``joint_velocities``: vector n, q̇ (rad/s), the mapping of V_C at q.

    Args:
        model: the arm's kinematic model (its internal context is this system's scratch).
        q_initial: the default initial joint positions.
        mapping: JointVelocityMapping's keyword arguments: ``mapping`` ("dls" or "dik", see
            drake_vs.arm.mapping); ``dls_max_damping`` and ``dls_singular_value_threshold``
            (the DLS damping μ_max, σ₀); ``dik_time_step_s`` (the DIK position-limit time
            step); ``secondary_task`` ("none", "gradient-projection" or "large-projection",
            DLS only, drake_vs.arm.redundancy) with ``joint_limit_activation``,
            ``joint_limit_smoothing``, ``secondary_task_gain`` (the joint-limit task's ρ, ρ₁
            and gain, 1/s) and ``large_projection_switch`` (the [low, high] norms of V_C of
            the large projection's hand-over to the classical projector).
    """

    def __init__(self, *, model: ArmModel, q_initial: np.ndarray, **mapping) -> None:
        super().__init__()
        self.trial_stages = TrialStages()  # as CameraKinematics's
        self._model = model
        n = model.num_joints
        self._mapping = JointVelocityMapping(model=model, **mapping)
        state_index = self.DeclareContinuousState(BasicVector(np.asarray(q_initial, float)))
        self._V_C = self.DeclareVectorInputPort("V_C", 6)
        self.DeclareAbstractOutputPort(
            "X_WC", lambda: AbstractValue.Make(RigidTransform()), self._calc_X_WC,
            prerequisites_of_calc=state_prerequisites(self))
        self.DeclareVectorOutputPort("camera_state", 7, self._calc_camera_state,
                                     prerequisites_of_calc=state_prerequisites(self))
        self.DeclareStateOutputPort("joint_positions", ContinuousStateIndex(state_index))
        self._joint_velocities = self.DeclareVectorOutputPort(
            "joint_velocities", n, self._calc_joint_velocities,
            prerequisites_of_calc=state_prerequisites(self) | {self._V_C.ticket()})

    @property
    def model(self) -> ArmModel:
        return self._model

    def joint_velocities(self, q: np.ndarray, V_C: np.ndarray) -> np.ndarray:
        """q̇ for the twist V_C at q (the mapping this system integrates)."""
        return self._mapping(q, V_C)

    def set_joint_state(self, context, q: np.ndarray) -> None:
        """Put the joints at q in this system's ``context``."""
        context.SetContinuousState(q)

    def _q(self, context) -> np.ndarray:
        return context.get_continuous_state_vector().CopyToVector()

    def _calc_X_WC(self, context, output) -> None:
        output.set_value(self._model.X_WC(self._q(context)))

    def _calc_camera_state(self, context, output) -> None:
        output.SetFromVector(pose_state(self._model.X_WC(self._q(context))))

    def _calc_joint_velocities(self, context, output) -> None:
        output.SetFromVector(self.joint_velocities(self._q(context), self._V_C.Eval(context)))

    def DoCalcTimeDerivatives(self, context, derivatives) -> None:
        rate = self.trial_stages.derivatives(
            context, lambda: self._joint_velocities.Eval(context), self._model.num_joints)
        derivatives.get_mutable_vector().SetFromVector(rate)
