"""The PUMA 560 ArmModel against independent kinematics: standard Denavit–Hartenberg, product of
exponentials, finite differences, and the published joint limits (Corke's Robotics Toolbox)."""

import math

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix

from drake_vs.arm.ik import solve_ik
from drake_vs.arm.model import ArmModel, bundled_model_file

# The standard DH table of the PUMA 560 (Corke and Armstrong-Helouvry, ICRA 1994), typed in.
DH_D = [0.0, 0.0, 0.15005, 0.4318, 0.0, 0.0]
DH_A = [0.0, 0.4318, 0.0203, 0.0, 0.0, 0.0]
DH_ALPHA = [math.pi / 2, 0.0, -math.pi / 2, math.pi / 2, -math.pi / 2, 0.0]
# Corke's joint limits, degrees.
LIMITS_DEG = np.array([[-160, 160], [-45, 225], [-225, 45], [-110, 170], [-100, 100],
                       [-266, 266]], dtype=float)
LOWER, UPPER = np.radians(LIMITS_DEG[:, 0]), np.radians(LIMITS_DEG[:, 1])


def rot_z(theta: float) -> np.ndarray:
    T = np.eye(4)
    c, s = math.cos(theta), math.sin(theta)
    T[:2, :2] = [[c, -s], [s, c]]
    return T


def rot_x(theta: float) -> np.ndarray:
    T = np.eye(4)
    c, s = math.cos(theta), math.sin(theta)
    T[1:3, 1:3] = [[c, -s], [s, c]]
    return T


def translation(x: float, y: float, z: float) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = [x, y, z]
    return T


def dh_frames(q: np.ndarray) -> list[np.ndarray]:
    """DH frames 0..6 in the base: frame i = frame i-1 · Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i)."""
    frames = [np.eye(4)]
    for i in range(6):
        frames.append(frames[-1] @ rot_z(q[i]) @ translation(0, 0, DH_D[i])
                      @ translation(DH_A[i], 0, 0) @ rot_x(DH_ALPHA[i]))
    return frames


def dh_camera(q: np.ndarray, T_WB: np.ndarray, T_FC: np.ndarray) -> np.ndarray:
    return T_WB @ dh_frames(q)[6] @ T_FC


def hat(w: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def screw_exp(omega: np.ndarray, v: np.ndarray, theta: float) -> np.ndarray:
    """exp([S] θ) for a unit-rotation screw S = (ω, v), closed form (Lynch and Park, 3.88)."""
    W = hat(omega)
    T = np.eye(4)
    T[:3, :3] = np.eye(3) + math.sin(theta) * W + (1 - math.cos(theta)) * W @ W
    T[:3, 3] = (np.eye(3) * theta + (1 - math.cos(theta)) * W
                + (theta - math.sin(theta)) * W @ W) @ v
    return T


def poe_camera(q: np.ndarray, T_WB: np.ndarray, T_FC: np.ndarray) -> np.ndarray:
    """Product of exponentials with space screws read off the DH zero configuration."""
    zero = dh_frames(np.zeros(6))
    T = T_WB.copy()
    for i in range(6):
        omega, point = zero[i][:3, 2], zero[i][:3, 3]
        T = T @ screw_exp(omega, -np.cross(omega, point), q[i])
    return T @ zero[6] @ T_FC


def random_transform(rng: np.random.Generator, scale: float = 1.0) -> np.ndarray:
    quaternion = rng.normal(size=4)
    w, x, y, z = quaternion / np.linalg.norm(quaternion)
    T = np.eye(4)
    T[:3, :3] = [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                 [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                 [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]
    T[:3, 3] = rng.uniform(-scale, scale, 3)
    return T


def as_rigid_transform(T: np.ndarray) -> RigidTransform:
    return RigidTransform(RotationMatrix(T[:3, :3]), T[:3, 3])


def make_model(T_WB: np.ndarray, T_FC: np.ndarray) -> ArmModel:
    return ArmModel(model_file=bundled_model_file(), flange_frame="flange",
                    X_FC=as_rigid_transform(T_FC), X_WB=as_rigid_transform(T_WB))


def random_configurations(rng: np.random.Generator, count: int) -> np.ndarray:
    return rng.uniform(-1.2 * math.pi, 1.2 * math.pi, size=(count, 6))


@pytest.mark.parametrize("base", ["identity", "random"])
def test_forward_kinematics_matches_denavit_hartenberg(rng, base):
    T_WB = np.eye(4) if base == "identity" else random_transform(rng, 2.0)
    T_FC = random_transform(rng, 0.2)
    model = make_model(T_WB, T_FC)
    for q in random_configurations(rng, 50):
        np.testing.assert_allclose(model.X_WC(q).GetAsMatrix4(), dh_camera(q, T_WB, T_FC),
                                   rtol=0, atol=1e-12)


def test_product_of_exponentials_agrees_with_denavit_hartenberg(rng):
    T_WB, T_FC = random_transform(rng, 2.0), random_transform(rng, 0.2)
    for q in random_configurations(rng, 50):
        np.testing.assert_allclose(poe_camera(q, T_WB, T_FC), dh_camera(q, T_WB, T_FC),
                                   rtol=0, atol=1e-12)


def test_body_frames_are_the_dh_frames_turned_by_their_joint(rng):
    """link_i is DH frame i-1 turned by q_i about its z; the flange is DH frame 6."""
    T_WB = random_transform(rng, 1.0)
    model = make_model(T_WB, np.eye(4))
    for q in random_configurations(rng, 10):
        frames = dh_frames(q)
        expected = ([T_WB] + [T_WB @ frames[i] @ rot_z(q[i]) for i in range(6)]
                    + [T_WB @ frames[6]])
        found = model.X_WL_links(q)
        assert len(found) == len(expected)
        for X, T in zip(found, expected, strict=True):
            np.testing.assert_allclose(X.GetAsMatrix4(), T, rtol=0, atol=1e-12)


def test_joint_limits_are_corkes():
    model = make_model(np.eye(4), np.eye(4))
    assert model.num_joints == 6
    assert model.joint_names == [f"joint{i}" for i in range(1, 7)]
    np.testing.assert_allclose(np.degrees(model.position_lower), LIMITS_DEG[:, 0], atol=1e-6)
    np.testing.assert_allclose(np.degrees(model.position_upper), LIMITS_DEG[:, 1], atol=1e-6)
    # 180 deg/s on every joint: the model file's stated assumption.
    np.testing.assert_allclose(np.degrees(model.velocity_upper), 180.0, atol=1e-5)


def camera_twist_by_finite_differences(q, dq, T_WB, T_FC, h=1e-6):
    """V_C = [R_WCᵀ ṗ_WC; vee(R_WCᵀ Ṙ_WC)] along q̇ = dq, by central differences of DH FK."""
    T = dh_camera(q, T_WB, T_FC)
    T_dot = (dh_camera(q + h * dq, T_WB, T_FC) - dh_camera(q - h * dq, T_WB, T_FC)) / (2 * h)
    R = T[:3, :3]
    v = R.T @ T_dot[:3, 3]
    W = R.T @ T_dot[:3, :3]
    np.testing.assert_allclose(W, -W.T, atol=1e-7)  # a rotation rate: skew-symmetric
    return np.concatenate([v, [W[2, 1], W[0, 2], W[1, 0]]])


def test_camera_jacobian_matches_finite_differences(rng):
    T_WB, T_FC = random_transform(rng, 1.0), random_transform(rng, 0.2)
    model = make_model(T_WB, T_FC)
    for q in random_configurations(rng, 20):
        J = model.camera_jacobian(q)
        assert J.shape == (6, 6)
        for j in range(6):  # column j: the twist for q̇ = e_j
            e = np.zeros(6)
            e[j] = 1.0
            np.testing.assert_allclose(
                J[:, j], camera_twist_by_finite_differences(q, e, T_WB, T_FC),
                rtol=0, atol=1e-6)
        dq = rng.normal(size=6)  # and a general direction
        np.testing.assert_allclose(
            J @ dq, camera_twist_by_finite_differences(q, dq, T_WB, T_FC), rtol=0, atol=1e-6)


def test_wrist_singularity_at_q5_zero(rng):
    """At q5 = 0 the axes of joints 4 and 6 coincide (DH): the Jacobian loses a rank."""
    model = make_model(np.eye(4), np.array(RigidTransform([0, 0, 0.05]).GetAsMatrix4()))
    q = rng.uniform(-1.0, 1.0, 6)
    q[4] = 0.0
    frames = dh_frames(q)
    np.testing.assert_allclose(frames[3][:3, 2], frames[5][:3, 2], atol=1e-12)
    np.testing.assert_allclose(np.cross(frames[3][:3, 2], frames[5][:3, 3] - frames[3][:3, 3]),
                               0.0, atol=1e-12)
    sigma = np.linalg.svd(model.camera_jacobian(q), compute_uv=False)
    assert sigma[-1] < 1e-12 and sigma[-2] > 1e-3


def test_ik_round_trip(rng):
    T_FC = np.array(RigidTransform([0, 0, 0.05]).GetAsMatrix4())
    T_WB = random_transform(rng, 1.0)
    model = make_model(T_WB, T_FC)
    margin = np.radians(3.0)
    for _ in range(20):
        q_true = rng.uniform(LOWER + margin, UPPER - margin)
        seed = q_true + rng.normal(scale=0.05, size=6)
        T_goal = dh_camera(q_true, T_WB, T_FC)
        solution = solve_ik(model, as_rigid_transform(T_goal), seed)
        assert solution.q is not None, solution
        assert solution.within_limits
        np.testing.assert_allclose(dh_camera(solution.q, T_WB, T_FC), T_goal, rtol=0,
                                   atol=1e-9)
        assert np.all(solution.q >= LOWER - 1e-9) and np.all(solution.q <= UPPER + 1e-9)
        assert solution.position_error_m < 1e-9 and solution.rotation_error_rad < 1e-9


def test_ik_of_an_unreachable_pose_gives_none():
    """The wrist centre is at most |(a2 + |(a3, d4)|, d3)| ≈ 0.88 m from the shoulder and the
    camera 0.05 m from it: a pose 2 m away is left more than 1 m away."""
    T_FC = np.array(RigidTransform([0, 0, 0.05]).GetAsMatrix4())
    model = make_model(np.eye(4), T_FC)
    reach = math.hypot(DH_A[1] + math.hypot(DH_A[2], DH_D[3]), DH_D[2]) + 0.05
    for goal in (RigidTransform([2.0, 0.0, 0.0]),
                 RigidTransform(RotationMatrix.MakeXRotation(1.0), [0.0, 1.2, 1.6])):
        solution = solve_ik(model, goal, np.radians([0.0, 10.0, -190.0, 75.0, 70.0, 90.0]))
        assert solution.q is None
        assert solution.position_error_m >= 2.0 - reach - 1e-9


SLIDER_URDF = """<?xml version="1.0"?>
<robot name="slider">
  <link name="base_link"/>
  <link name="carriage"/>
  <joint name="slide" type="prismatic">
    <parent link="base_link"/>
    <child link="carriage"/>
    <axis xyz="1 0 0"/>
    <limit lower="-10" upper="10" velocity="1" effort="1"/>
  </joint>
</robot>
"""


def test_ik_does_not_wrap_a_prismatic_joint(tmp_path):
    """ArmModel accepts prismatic joints; a slide out of its limits is unreachable, and any
    q that solve_ik returns must reach the pose."""
    path = tmp_path / "slider.urdf"
    path.write_text(SLIDER_URDF)
    model = ArmModel(model_file=path, flange_frame="carriage", X_FC=RigidTransform(),
                     X_WB=RigidTransform())
    solution = solve_ik(model, RigidTransform([12.0, 0.0, 0.0]), np.array([11.0]))
    if solution.q is not None:
        np.testing.assert_allclose(model.X_WC(solution.q).translation(), [12.0, 0.0, 0.0],
                                   atol=1e-9)
    assert solution.q is None
