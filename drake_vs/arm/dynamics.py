"""The arm with dynamics: a continuous MultibodyPlant under gravity, driven by computed torque.

``ArmDynamics`` is a drop-in for ``ArmKinematics`` (the same ports, and more): the law's twist
V_C is mapped to joint velocities q̇_d as there, and a velocity loop tracks them by inverse
dynamics (computed torque),

    τ = M(q) K_v (q̇_d − v) + C(q, v) v − τ_g(q),         then clamped to abs(τᵢ) ≤ τ_max,i,

Drake's ``InverseDynamics`` computing τ from the desired acceleration K_v (q̇_d − v) and
Drake's ``Saturation`` clamping it, into the plant's applied generalized forces. The velocity
error decays as e^{−K_v t} while no torque saturates. There is no position loop: the visual
loop is the arm's position loop (Drake's ``InverseDynamicsController`` would need a desired
joint trajectory, which a servo law does not give).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.controllers import InverseDynamics
from pydrake.systems.framework import BasicVector, Diagram, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import Saturation

from drake_vs.arm.model import ArmModel
from drake_vs.plant.kinematics import pose_state
from drake_vs.plant.trial_stages import TrialStages

# q̇_d(q, V_C): the kinematic arm's mapping of the law's twist to joint velocities.
JointMapping = Callable[[np.ndarray, np.ndarray], np.ndarray]


class VelocityCommand(LeafSystem):
    """From the law's twist and the arm's state to the velocity loop's desired acceleration.

    Ports:

    - input ``V_C``: vector 6, the commanded camera twist.
    - input ``arm_state``: vector 2n, the plant's [q; v].
    - output ``X_WC``, ``camera_state``: the camera's pose (forward kinematics of q).
    - output ``joint_positions`` q, ``joint_velocities`` v (the plant's).
    - output ``commanded_joint_velocities``: q̇_d, the mapping of V_C at q (raises what the
      mapping meets).
    - output ``desired_acceleration``: K_v (q̇_d − v); NaN where q̇_d cannot be had at a trial
      stage (drake_vs.plant.trial_stages), so that the integrator rejects the step.
    """

    def __init__(self, *, model: ArmModel, joint_velocities: JointMapping,
                 velocity_gain: float, trial_stages: TrialStages) -> None:
        super().__init__()
        self._model = model
        self._map = joint_velocities
        self._gain = float(velocity_gain)
        self._trial_stages = trial_stages
        n = self._n = model.num_joints
        self._V_C = self.DeclareVectorInputPort("V_C", 6)
        self._state = self.DeclareVectorInputPort("arm_state", 2 * n)
        state_only = {self._state.ticket(), self.time_ticket()}
        self.DeclareAbstractOutputPort(
            "X_WC", lambda: AbstractValue.Make(RigidTransform()), self._calc_X_WC,
            prerequisites_of_calc=state_only)
        self.DeclareVectorOutputPort("camera_state", 7, self._calc_camera_state,
                                     prerequisites_of_calc=state_only)
        self.DeclareVectorOutputPort("joint_positions", n, self._calc_q,
                                     prerequisites_of_calc=state_only)
        self.DeclareVectorOutputPort("joint_velocities", n, self._calc_v,
                                     prerequisites_of_calc=state_only)
        self._commanded = self.DeclareVectorOutputPort(
            "commanded_joint_velocities", n, self._calc_commanded)
        self.DeclareVectorOutputPort("desired_acceleration", BasicVector(n),
                                     self._calc_desired_acceleration)

    def _x(self, context) -> np.ndarray:
        return self._state.Eval(context)

    def _calc_X_WC(self, context, output) -> None:
        output.set_value(self._model.X_WC(self._x(context)[:self._n]))

    def _calc_camera_state(self, context, output) -> None:
        output.SetFromVector(pose_state(self._model.X_WC(self._x(context)[:self._n])))

    def _calc_q(self, context, output) -> None:
        output.SetFromVector(self._x(context)[:self._n])

    def _calc_v(self, context, output) -> None:
        output.SetFromVector(self._x(context)[self._n:])

    def _calc_commanded(self, context, output) -> None:
        output.SetFromVector(self._map(self._x(context)[:self._n], self._V_C.Eval(context)))

    def _calc_desired_acceleration(self, context, output) -> None:
        x = self._x(context)
        q_dot = self._trial_stages.derivatives(
            context, lambda: self._commanded.Eval(context), self._n, state=x)
        output.SetFromVector(self._gain * (q_dot - x[self._n:]))


class ArmDynamics(Diagram):
    """The arm as a MultibodyPlant in a computed-torque velocity loop (module docstring).

    The same ports as ArmKinematics (input ``V_C``; outputs ``X_WC``, ``camera_state``,
    ``joint_positions``, ``joint_velocities`` — here the plant's v), and
    ``commanded_joint_velocities`` (q̇_d), ``requested_joint_torques`` (τ before the clamp)
    and ``joint_torques`` (τ applied). Its continuous state is the plant's [q; v].

    Args:
        model: the arm's model (its plant computes the torques; a second plant of the same
            file is simulated).
        joint_velocities: the mapping q̇_d(q, V_C) of ArmKinematics.
        torque_limits: τ_max per joint, N·m.
        velocity_gain: K_v, 1/s.
        q_initial: the default initial joint positions (the arm starts at rest).
    """

    def __init__(self, *, model: ArmModel, joint_velocities: JointMapping,
                 torque_limits: np.ndarray, velocity_gain: float,
                 q_initial: np.ndarray) -> None:
        super().__init__()
        self.trial_stages = TrialStages()
        self.model = model
        builder = DiagramBuilder()
        plant = self.plant = builder.AddNamedSystem("arm_plant", model.new_plant())
        plant.SetDefaultPositions(np.asarray(q_initial, dtype=float))
        command = builder.AddNamedSystem("velocity_command", VelocityCommand(
            model=model, joint_velocities=joint_velocities, velocity_gain=velocity_gain,
            trial_stages=self.trial_stages))
        inverse_dynamics = builder.AddNamedSystem("inverse_dynamics", InverseDynamics(
            model.plant, InverseDynamics.InverseDynamicsMode.kInverseDynamics))
        limits = np.asarray(torque_limits, dtype=float)
        clamp = builder.AddNamedSystem("torque_limits", Saturation(-limits, limits))
        builder.Connect(plant.get_state_output_port(), command.GetInputPort("arm_state"))
        builder.Connect(plant.get_state_output_port(),
                        inverse_dynamics.GetInputPort("estimated_state"))
        builder.Connect(command.GetOutputPort("desired_acceleration"),
                        inverse_dynamics.GetInputPort("desired_acceleration"))
        builder.Connect(inverse_dynamics.get_output_port(), clamp.get_input_port())
        builder.Connect(clamp.get_output_port(),
                        plant.get_applied_generalized_force_input_port())
        builder.ExportInput(command.GetInputPort("V_C"), "V_C")
        for name in ("X_WC", "camera_state", "joint_positions", "joint_velocities",
                     "commanded_joint_velocities"):
            builder.ExportOutput(command.GetOutputPort(name), name)
        builder.ExportOutput(inverse_dynamics.get_output_port(), "requested_joint_torques")
        builder.ExportOutput(clamp.get_output_port(), "joint_torques")
        builder.BuildInto(self)

    def set_joint_state(self, context, q: np.ndarray, v: np.ndarray | None = None) -> None:
        """Put the plant at q, v (default at rest) in this diagram's ``context``."""
        plant_context = self.GetMutableSubsystemContext(self.plant, context)
        self.plant.SetPositions(plant_context, q)
        self.plant.SetVelocities(plant_context, np.zeros(len(q)) if v is None else v)
