"""The shortest-path law (docs/laws/shortest-path.md) at random poses, against independent
evaluations.

The interaction matrix used here is measured by finite differences of the projection, not
taken from drake_vs, and the task Jacobian J is assembled from it in the test.
"""

import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from support.poses import random_camera_pose

from drake_vs.control import ShortestPathController, shortest_path_velocity
from drake_vs.geometry import DegenerateGeometryError

X_OD = RigidTransform([0.0, 0.0, -1.5])


def image_of(p_CO: np.ndarray) -> np.ndarray:
    return p_CO[:2] / p_CO[2]


def measured_interaction_matrix(p_CO: np.ndarray) -> np.ndarray:
    """d(x, y)/dV_C by central differences: the camera moves by exp of a small twist."""
    columns = []
    h = 1e-6
    for axis in range(6):
        images = []
        for sign in (1.0, -1.0):
            V = np.zeros(6)
            V[axis] = sign * h
            # Camera displaced by the twist: p_C'O = R(ω)ᵀ (p_CO − v), exactly for one axis.
            R = RotationMatrix.MakeXRotation(V[3]) @ RotationMatrix.MakeYRotation(V[4]) \
                @ RotationMatrix.MakeZRotation(V[5])
            images.append(image_of(R.matrix().T @ (p_CO - V[:3])))
        columns.append((images[0] - images[1]) / (2 * h))
    return np.column_stack(columns)


def task_error(X_CO: RigidTransform) -> np.ndarray:
    X_CD = X_CO @ X_OD
    angle_axis = X_CD.rotation().ToAngleAxis()
    theta_u_z = (angle_axis.angle() * angle_axis.axis())[2]
    return np.concatenate([X_CD.translation(), image_of(X_CO.translation()), [theta_u_z]])


def task_jacobian(X_CO: RigidTransform) -> np.ndarray:
    """ė = J V_C for e = (p_CD, x_o, y_o, θu_z), with the translation rows as −I and the last
    row as −e_z (the law's decoupling), and the image rows the measured L."""
    J = np.zeros((6, 6))
    J[:3, :3] = -np.eye(3)
    J[3:5, :] = measured_interaction_matrix(X_CO.translation())
    J[5, 5] = -1.0
    return J


def test_law_is_minus_gain_J_inverse_e(rng):
    gain = 1.3
    controller = ShortestPathController(X_OD=X_OD, gain=gain)
    context = controller.CreateDefaultContext()
    for _ in range(50):
        X_CO = random_camera_pose(rng).inverse()
        controller.GetInputPort("X_CO").FixValue(context, AbstractValue.Make(X_CO))
        V_C = controller.GetOutputPort("V_C").Eval(context)
        J = task_jacobian(X_CO)
        expected = -gain * np.linalg.solve(J, task_error(X_CO))
        np.testing.assert_allclose(V_C, expected, atol=1e-6)
        np.testing.assert_allclose(J @ np.linalg.inv(J), np.eye(6), atol=1e-9)


def test_jacobian_determinant_is_never_zero(rng):
    """det J = 1 + x² + y² (docs/laws/shortest-path.md), measured."""
    for _ in range(20):
        X_CO = random_camera_pose(rng).inverse()
        x, y = image_of(X_CO.translation())
        assert np.linalg.det(task_jacobian(X_CO)) == pytest.approx(1 + x * x + y * y, rel=1e-6)


def test_origin_image_moves_straight_to_the_centre(rng):
    """With the law's twist, d(x_o, y_o)/dt = −λ (x_o, y_o), checked by finite differences."""
    gain = 0.8
    for _ in range(20):
        X_CO = random_camera_pose(rng).inverse()
        X_CD = X_CO @ X_OD
        V_C = shortest_path_velocity(X_CD.rotation().matrix(), X_CD.translation(),
                                     X_CO.translation(), gain)
        image_rate = measured_interaction_matrix(X_CO.translation()) @ V_C
        np.testing.assert_allclose(image_rate, -gain * image_of(X_CO.translation()), atol=1e-6)
        # Translation and optical-axis rotation are PBVS's.
        np.testing.assert_allclose(V_C[:3], gain * X_CD.translation(), atol=1e-12)
        assert V_C[5] == pytest.approx(gain * task_error(X_CO)[5], abs=1e-12)


def test_origin_in_the_image_plane_is_singular():
    with pytest.raises(DegenerateGeometryError, match="image plane") as error:
        shortest_path_velocity(np.eye(3), np.zeros(3), np.array([0.3, 0.0, 0.0]), 1.0)
    assert error.value.reason == "singular"


@pytest.mark.parametrize("gain", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_gain_is_rejected(gain):
    with pytest.raises(ValueError, match="gain"):
        ShortestPathController(X_OD=X_OD, gain=gain)
