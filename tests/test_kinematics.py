"""CameraKinematics against the closed-form exponential map of a constant twist."""

import numpy as np
import pytest
import scipy.linalg
from pydrake.common.eigen_geometry import Quaternion
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from drake_vs.geometry import skew
from drake_vs.plant.kinematics import CameraKinematics


def se3_exp(V_C: np.ndarray, t: float) -> np.ndarray:
    """exp(t ξ^) of a body twist [v; ω] (4×4), by the matrix exponential."""
    xi = np.zeros((4, 4))
    xi[:3, :3] = skew(V_C[3:])
    xi[:3, 3] = V_C[:3]
    return scipy.linalg.expm(t * xi)


@pytest.mark.parametrize("seed", range(4))
def test_constant_twist_follows_exponential_map(seed):
    rng = np.random.default_rng(seed)
    X_WC0 = RigidTransform(RollPitchYaw(rng.uniform(-3, 3, size=3)), rng.normal(size=3))
    V_C = rng.normal(size=6)
    builder = DiagramBuilder()
    kinematics = builder.AddSystem(CameraKinematics(X_WC_initial=X_WC0))
    twist = builder.AddSystem(ConstantVectorSource(V_C))
    builder.Connect(twist.get_output_port(), kinematics.GetInputPort("V_C"))
    diagram = builder.Build()
    simulator = Simulator(diagram)
    ApplySimulatorConfig(
        SimulatorConfig(integration_scheme="runge_kutta5", max_step_size=0.1, accuracy=1e-10),
        simulator,
    )
    t_final = 2.0
    simulator.AdvanceTo(t_final)
    X_WC = kinematics.GetOutputPort("X_WC").Eval(
        kinematics.GetMyContextFromRoot(simulator.get_context())
    )
    expected = X_WC0.GetAsMatrix4() @ se3_exp(V_C, t_final)
    np.testing.assert_allclose(X_WC.GetAsMatrix4(), expected, atol=1e-6)


def test_output_does_not_feed_through_and_state_is_logged():
    kinematics = CameraKinematics(X_WC_initial=RigidTransform([1.0, 2.0, 3.0]))
    assert not kinematics.HasAnyDirectFeedthrough()
    context = kinematics.CreateDefaultContext()
    np.testing.assert_allclose(
        kinematics.GetOutputPort("state").Eval(context), [1, 0, 0, 0, 1, 2, 3]
    )


def test_derivatives_on_fixed_input():
    """ṗ_WC = R_WC v and the quaternion rate, checked at one fixed value (docs/conventions.md)."""
    X_WC = RigidTransform(RollPitchYaw(0.3, -0.2, 1.1), [0.5, -0.1, -1.0])
    kinematics = CameraKinematics(X_WC_initial=X_WC)
    context = kinematics.CreateDefaultContext()
    V_C = np.array([0.1, -0.2, 0.3, 0.4, -0.5, 0.6])
    kinematics.GetInputPort("V_C").FixValue(context, V_C)
    rate = kinematics.EvalTimeDerivatives(context).CopyToVector()
    np.testing.assert_allclose(rate[4:], X_WC.rotation().matrix() @ V_C[:3], atol=1e-12)
    # Ṙ = R [ω]×, from the quaternion rate by the chain rule of a small step.
    q = X_WC.rotation().ToQuaternion().wxyz()
    dt = 1e-7
    q_next = q + dt * rate[:4]
    R_next = RotationMatrix(Quaternion(q_next / np.linalg.norm(q_next))).matrix()
    np.testing.assert_allclose(
        (R_next - X_WC.rotation().matrix()) / dt,
        X_WC.rotation().matrix() @ skew(V_C[3:]),
        atol=1e-5,
    )


def test_set_pose_writes_the_state():
    kinematics = CameraKinematics()
    context = kinematics.CreateDefaultContext()
    X_WC = RigidTransform(RollPitchYaw(0.4, -0.1, 2.0), [1.0, -2.0, 0.5])
    kinematics.set_pose(context, X_WC)
    np.testing.assert_allclose(kinematics.GetOutputPort("X_WC").Eval(context).GetAsMatrix4(),
                               X_WC.GetAsMatrix4(), atol=1e-12)
