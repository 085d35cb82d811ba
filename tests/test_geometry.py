"""drake_vs.geometry against independent computations (Drake's own maths, finite differences)."""

import numpy as np
import pytest
from pydrake.common.eigen_geometry import AngleAxis, Quaternion
from pydrake.math import RotationMatrix

from drake_vs import geometry


def random_rotations(rng, count):
    for _ in range(count):
        q = rng.normal(size=4)
        yield RotationMatrix(Quaternion(q / np.linalg.norm(q)))


def drake_theta_u(R: RotationMatrix) -> np.ndarray:
    angle_axis = R.ToAngleAxis()
    return angle_axis.angle() * angle_axis.axis()


def test_theta_u_matches_drake_angle_axis(rng):
    for R in random_rotations(rng, 200):
        np.testing.assert_allclose(geometry.theta_u(R.matrix()), drake_theta_u(R), atol=1e-12)


@pytest.mark.parametrize("angle", [0.0, 1e-14, 1e-8, 1e-3, np.pi / 2, np.pi - 1e-6, np.pi])
def test_theta_u_near_zero_and_pi(rng, angle):
    for _ in range(20):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        R = RotationMatrix(AngleAxis(angle, axis)).matrix()
        result = geometry.theta_u(R)
        assert np.linalg.norm(result) == pytest.approx(angle, abs=1e-9)
        # At θ = π the axis sign is arbitrary: compare up to sign there.
        expected = angle * axis
        if angle > np.pi - 1e-3:
            expected = expected * np.sign(expected @ result)
        np.testing.assert_allclose(result, expected, atol=2e-8)


def test_theta_u_of_transpose_is_negated(rng):
    for R in random_rotations(rng, 50):
        if R.ToAngleAxis().angle() < np.pi - 1e-6:
            np.testing.assert_allclose(
                geometry.theta_u(R.matrix().T), -geometry.theta_u(R.matrix()), atol=1e-12
            )


def test_quaternion_round_trip_matches_drake(rng):
    for R in random_rotations(rng, 100):
        q = geometry.quaternion_from_rotation(R.matrix())
        drake_q = R.ToQuaternion().wxyz()
        np.testing.assert_allclose(q, drake_q * np.sign(drake_q[0]), atol=1e-12)
        np.testing.assert_allclose(geometry.rotation_from_quaternion(3.0 * q), R.matrix(),
                                   atol=1e-12)


def test_batched_rotations_equal_single(rng):
    q = rng.normal(size=(7, 4))
    expected = np.stack([RotationMatrix(Quaternion(r / np.linalg.norm(r))).matrix() for r in q])
    np.testing.assert_allclose(geometry.rotations_from_quaternions(q), expected, atol=1e-12)


def test_quaternion_rate_is_body_angular_velocity(rng):
    """q̇ = ½ q ⊗ (0, ω) must give Ṙ = R [ω]× (finite difference of R over a small step)."""
    for R in random_rotations(rng, 20):
        q = R.ToQuaternion().wxyz()
        w = rng.normal(size=3)
        dt = 1e-7
        R_next = geometry.rotation_from_quaternion(q + dt * geometry.quaternion_rate(q, w))
        R_dot = (R_next - R.matrix()) / dt
        np.testing.assert_allclose(R_dot, R.matrix() @ geometry.skew(w), atol=1e-5)


def test_skew_is_cross_product(rng):
    a, b = rng.normal(size=(2, 3))
    np.testing.assert_allclose(geometry.skew(a) @ b, np.cross(a, b), atol=1e-15)


def test_interaction_matrix_matches_finite_differences(rng):
    """d(x, y)/dt = L V_C for a point fixed in W while the camera moves with twist V_C."""
    for _ in range(20):
        p_CP = np.array([rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0.5, 3)])
        V_C = rng.normal(size=6)
        v, w = V_C[:3], V_C[3:]
        dt = 1e-7
        # The point in the moved camera frame: p' = R(−ω dt)(p − v dt), to first order.
        p_next = (np.eye(3) - dt * geometry.skew(w)) @ (p_CP - v * dt)
        xy = geometry.normalised_image_points(p_CP[None, :])[0]
        xy_next = geometry.normalised_image_points(p_next[None, :])[0]
        L = geometry.interaction_matrix(xy[0], xy[1], p_CP[2])
        np.testing.assert_allclose((xy_next - xy) / dt, L @ V_C, rtol=1e-5, atol=1e-5)
