"""The arm's kinematic model: a Drake MultibodyPlant loaded offline from a model file.

``ArmModel`` wraps the plant and one context of it, and gives what the servo loop needs:
forward kinematics of the camera frame C (rigidly mounted on the flange F at ``X_FC``), the
camera Jacobian in the twist convention of docs/conventions.md (V_C = [v; ω], expressed in
C), and the joint limits.

The plant's world frame is the arm's base frame B; where the base stands in the world W is
``ArmModel.X_WB``, composed onto every pose, so placing the arm needs no second model. (The
camera's twist expressed in C is the same in B and in W: B is fixed in W.)
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import (
    BodyIndex,
    FixedOffsetFrame,
    JacobianWrtVariable,
    RevoluteJoint,
)


class ArmModelError(ValueError):
    """A model file that cannot serve as the arm (the message says why, in one line)."""


def bundled_model_file(name: str = "puma560") -> Path:
    """A model shipped with drake_vs: drake_vs/models/<name>.urdf ("puma560", "panda")."""
    return Path(str(resources.files("drake_vs") / "models" / f"{name}.urdf"))


class ArmModel:
    """A fixed-base serial arm with a camera frame C at ``X_FC`` on its flange frame F.

    Args:
        model_file: a URDF or SDFormat file with one model of revolute joints.
        flange_frame: the name of the frame F that carries the camera.
        X_FC: the camera's pose in F (the camera's optical axis is C's +z).
        X_WB: the pose of the model's base frame in the world (``ArmModel.X_WB``, which may
            be changed afterwards).

    Raises:
        ArmModelError: for a file that does not exist or parse, a missing flange frame, or a
            joint that is not a single-degree-of-freedom joint.
    """

    def __init__(self, *, model_file: Path, flange_frame: str, X_FC: RigidTransform,
                 X_WB: RigidTransform | None = None) -> None:
        model_file = Path(model_file)
        if not model_file.is_file():
            raise ArmModelError(f"arm.model_file: no such file: {model_file}")
        plant = MultibodyPlant(time_step=0.0)
        try:
            (model,) = Parser(plant).AddModels(str(model_file))
        except ValueError:
            raise ArmModelError(f"arm.model_file: {model_file} holds more or fewer than one "
                                "model") from None
        except Exception as error:  # Drake's parser raises RuntimeError with a long text.
            first_line = str(error).strip().splitlines()[0] if str(error).strip() else ""
            raise ArmModelError(f"arm.model_file: {model_file} does not parse: "
                                f"{first_line}") from None
        if not plant.HasFrameNamed(flange_frame, model):
            raise ArmModelError(f"arm.flange_frame: {model_file} has no frame "
                                f"{flange_frame!r}")
        base = plant.get_body(plant.GetBodyIndices(model)[0])
        try:
            plant.WeldFrames(plant.world_frame(), base.body_frame())
        except RuntimeError:
            raise ArmModelError(f"arm.model_file: the base body {base.name()!r} of "
                                f"{model_file} is already fixed to the world") from None
        self.camera_frame = plant.AddFrame(FixedOffsetFrame(
            "camera", plant.GetFrameByName(flange_frame, model), X_FC))
        plant.Finalize()
        if plant.num_positions() == 0:
            raise ArmModelError(f"arm.model_file: {model_file} has no moving joint")
        if plant.num_positions() != plant.num_velocities():
            raise ArmModelError(f"arm.model_file: {model_file} must have revolute or "
                                "prismatic joints only")
        self.plant = plant
        self.context = plant.CreateDefaultContext()
        self.num_joints = plant.num_positions()
        joints = [plant.get_joint(index) for index in plant.GetJointIndices(model)
                  if plant.get_joint(index).num_positions() == 1]
        self.joint_names = [joint.name() for joint in joints]
        # Which joints turn (angles wrap by whole turns) rather than slide.
        self.revolute = np.array([isinstance(joint, RevoluteJoint) for joint in joints])
        if len(self.joint_names) != self.num_joints:
            raise ArmModelError(f"arm.model_file: {model_file} has a joint of more than one "
                                "degree of freedom")
        self.position_lower = plant.GetPositionLowerLimits()
        self.position_upper = plant.GetPositionUpperLimits()
        self.velocity_upper = plant.GetVelocityUpperLimits()
        # Each joint's torque limit: its actuator's effort limit (a URDF <transmission>);
        # NaN for a joint without an actuator.
        self.torque_upper = np.full(self.num_joints, np.nan)
        for index in plant.GetJointActuatorIndices():
            actuator = plant.get_joint_actuator(index)
            self.torque_upper[actuator.joint().velocity_start()] = actuator.effort_limit()
        self.model_file = model_file
        self._base_frame = plant.world_frame()  # B, in the plant (module docstring)
        self.X_WB = X_WB if X_WB is not None else RigidTransform()

    def new_plant(self) -> MultibodyPlant:
        """A second, continuous plant of the same model, its base welded, for a diagram to
        simulate (this one's context serves the kinematics)."""
        plant = MultibodyPlant(time_step=0.0)
        (model,) = Parser(plant).AddModels(str(self.model_file))
        base = plant.get_body(plant.GetBodyIndices(model)[0])
        plant.WeldFrames(plant.world_frame(), base.body_frame())
        plant.Finalize()
        return plant

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """M(q) (n × n), the joint-space inertia."""
        self.plant.SetPositions(self.context, q)
        return self.plant.CalcMassMatrix(self.context)

    def gravity_torques(self, q: np.ndarray) -> np.ndarray:
        """The joint torques that hold the arm still at q against gravity, −τ_g(q) (gravity
        along the base's −z: the arm stands upright)."""
        self.plant.SetPositions(self.context, q)
        return -self.plant.CalcGravityGeneralizedForces(self.context)

    def joint_accelerations(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray
                            ) -> np.ndarray:
        """q̈ = M(q)⁻¹ (τ + τ_g(q) − C(q, v) v): the arm's forward dynamics under torques τ."""
        self.plant.SetPositions(self.context, q)
        self.plant.SetVelocities(self.context, v)
        bias = self.plant.CalcBiasTerm(self.context)
        gravity = self.plant.CalcGravityGeneralizedForces(self.context)
        return np.linalg.solve(self.plant.CalcMassMatrix(self.context), tau + gravity - bias)

    def X_WC(self, q: np.ndarray) -> RigidTransform:
        """Forward kinematics: the camera pose at joint positions q."""
        self.plant.SetPositions(self.context, q)
        return self.X_WB @ self.camera_frame.CalcPoseInWorld(self.context)

    def X_WL_links(self, q: np.ndarray) -> list[RigidTransform]:
        """The pose in W of every body frame at q, in body-index order (the base first; the
        plant's world body is left out), for drawing the arm."""
        self.plant.SetPositions(self.context, q)
        return [self.X_WB @ self.plant.EvalBodyPoseInWorld(
                    self.context, self.plant.get_body(BodyIndex(index)))
                for index in range(1, self.plant.num_bodies())]

    def camera_jacobian(self, q: np.ndarray) -> np.ndarray:
        """J_C (6 × n): V_C = J_C q̇, with V_C = [v; ω] of C in W expressed in C."""
        self.plant.SetPositions(self.context, q)
        J = self.plant.CalcJacobianSpatialVelocity(
            self.context, JacobianWrtVariable.kV, self.camera_frame, np.zeros(3),
            self._base_frame, self.camera_frame)
        return np.vstack([J[3:], J[:3]])  # Drake's rows are [ω; v]
