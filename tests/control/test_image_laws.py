"""Deguchi, IBVS, 2.5-D and partitioned laws (docs/laws/deguchi.md, docs/laws/ibvs.md,
docs/laws/two-and-half-d.md, docs/laws/partitioned.md) at random poses, against independent
evaluations built from finite-difference image motion."""

import math

import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from support.image_motion import image_rate, measured_interaction_matrix, moved_points
from support.poses import random_camera_pose

from drake_vs.config.camera import PinholeCamera, Target
from drake_vs.control import (
    DeguchiController,
    IbvsController,
    PartitionedController,
    TwoAndHalfDController,
    deguchi_velocity,
    ibvs_velocity,
    partitioned_velocity,
)
from drake_vs.estimation import HomographyDecomposition, HomographyEstimate
from drake_vs.geometry import DegenerateGeometryError, pseudo_inverse
from drake_vs.plant.projection import points_in_camera, project

CAMERA, TARGET = PinholeCamera(), Target()
X_OD = RigidTransform([0.0, 0.0, -1.5])
P_DP = X_OD.inverse().multiply(TARGET.p_OP.T).T
XY_STAR, Z_STAR = P_DP[:, :2] / P_DP[:, 2:], P_DP[:, 2]


def view(X_CO):
    p_CP = points_in_camera(X_CO, TARGET.p_OP)
    return p_CP, p_CP[:, :2] / p_CP[:, 2:], p_CP[:, 2]


def evaluate(controller, X_CO, extra=None):
    context = controller.CreateDefaultContext()
    p_CP, _, Z = view(X_CO)
    controller.GetInputPort("image_points").FixValue(context, project(CAMERA, p_CP).ravel())
    controller.GetInputPort("depths").FixValue(context, Z)
    for name, value in (extra or {}).items():
        controller.GetInputPort(name).FixValue(context, value)
    return controller.GetOutputPort("V_C").Eval(context)


@pytest.mark.parametrize("depth_mode", ["current", "desired", "mean"])
def test_ibvs_is_the_least_squares_image_velocity(rng, depth_mode):
    """V_C = −λ L̂⁺ e: the normal equations L̂ᵀ (L̂ V_C + λ e) = 0, with L̂ measured."""
    controller = IbvsController(X_OD=X_OD, gain=0.8, depth_mode=depth_mode)
    for _ in range(20):
        X_CO = random_camera_pose(rng).inverse()
        p_CP, xy, _ = view(X_CO)
        L_now, L_goal = measured_interaction_matrix(p_CP), measured_interaction_matrix(P_DP)
        L = {"current": L_now, "desired": L_goal, "mean": 0.5 * (L_now + L_goal)}[depth_mode]
        error = (xy - XY_STAR).ravel()
        expected = -0.8 * np.linalg.lstsq(L, error, rcond=None)[0]
        np.testing.assert_allclose(evaluate(controller, X_CO), expected, atol=1e-6)


def test_deguchi_translates_like_pbvs_and_rotates_by_least_squares(rng):
    controller = DeguchiController(X_OD=X_OD, gain=1.2)
    for _ in range(20):
        X_CO = random_camera_pose(rng).inverse()
        p_CP, xy, _ = view(X_CO)
        V_C = evaluate(controller, X_CO, {"X_CO": AbstractValue.Make(X_CO)})
        p_CD = (X_CO @ X_OD).translation()
        np.testing.assert_allclose(V_C[:3], 1.2 * p_CD, atol=1e-12)
        # ω minimises ‖L_v v + L_ω ω + λ e‖ over ω: measured columns, independent lstsq.
        L = measured_interaction_matrix(p_CP)
        rhs = -1.2 * (xy - XY_STAR).ravel() - L[:, :3] @ V_C[:3]
        np.testing.assert_allclose(V_C[3:], np.linalg.lstsq(L[:, 3:], rhs, rcond=None)[0],
                                   atol=1e-6)


def exact_homography(X_CO):
    X_CD = X_CO @ X_OD
    R_CD, t = X_CD.rotation().matrix(), X_CD.translation() / 1.5
    n_D = np.array([0.0, 0.0, 1.0])
    return HomographyEstimate(R_CD + np.outer(t, n_D), HomographyDecomposition(R_CD, t, n_D))


def test_two_and_half_d_makes_its_task_decay_exponentially(rng):
    """The reference point (the object origin here) moves as d(x, y)/dt = −λ (x, y), its
    depth as d ln Z/dt = −λ ln(Z/Z*), and ω = λ θu(R_CD)."""
    gain = 0.7
    controller = TwoAndHalfDController(X_OD=X_OD, gain=gain)
    context = controller.CreateDefaultContext()
    for _ in range(20):
        X_CO = random_camera_pose(rng).inverse()
        controller.GetInputPort("homography").FixValue(
            context, AbstractValue.Make(exact_homography(X_CO)))
        V_C = controller.GetOutputPort("V_C").Eval(context)
        p_CO = X_CO.translation()[None, :]
        np.testing.assert_allclose(image_rate(p_CO, V_C)[0], -gain * p_CO[0, :2] / p_CO[0, 2],
                                   atol=1e-6)
        h = 1e-6
        log_depth_rate = (np.log(moved_points(p_CO, V_C, h)[0, 2])
                          - np.log(moved_points(p_CO, V_C, -h)[0, 2])) / (2 * h)
        assert log_depth_rate == pytest.approx(-gain * np.log(p_CO[0, 2] / 1.5), abs=1e-6)
        angle_axis = (X_CO @ X_OD).rotation().ToAngleAxis()
        np.testing.assert_allclose(V_C[3:], gain * angle_axis.angle() * angle_axis.axis(),
                                   atol=1e-9)


def shoelace_by_triangles(points):
    """Polygon area as a fan of triangles (a second formula for the test)."""
    area = 0.0
    for k in range(1, len(points) - 1):
        a, b = points[k] - points[0], points[k + 1] - points[0]
        area += 0.5 * (a[0] * b[1] - a[1] * b[0])
    return abs(area)


def test_partitioned_axes(rng):
    controller = PartitionedController(X_OD=X_OD, gain=0.9)
    i, j = controller.segment
    # The longest segment of the goal image: checked against every pair.
    lengths = {(a, b): np.linalg.norm(XY_STAR[a] - XY_STAR[b]) for a in range(6)
               for b in range(a + 1, 6)}
    assert lengths[(i, j)] == max(lengths.values())
    for _ in range(20):
        X_CO = random_camera_pose(rng).inverse()
        p_CP, xy, Z = view(X_CO)
        V_C = evaluate(controller, X_CO)
        angle = math.atan2(*(xy[j] - xy[i])[::-1]) - math.atan2(*(XY_STAR[j] - XY_STAR[i])[::-1])
        angle = (angle + math.pi) % (2 * math.pi) - math.pi
        assert V_C[5] == pytest.approx(0.9 * angle, abs=1e-9)
        sigma = math.sqrt(shoelace_by_triangles(xy[:4]))
        sigma_star = math.sqrt(shoelace_by_triangles(XY_STAR[:4]))
        assert V_C[2] == pytest.approx(0.9 * np.mean(Z) * math.log(sigma_star / sigma), abs=1e-9)
        L = measured_interaction_matrix(p_CP)
        rhs = -0.9 * (xy - XY_STAR).ravel() - L[:, [2, 5]] @ V_C[[2, 5]]
        np.testing.assert_allclose(V_C[[0, 1, 3, 4]],
                                   np.linalg.lstsq(L[:, [0, 1, 3, 4]], rhs, rcond=None)[0],
                                   atol=1e-6)


def test_pseudo_inverse_stays_defined_at_rank_loss():
    A = np.array([[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [1.0, 0.0, 1.0], [0.0, 0.0, 0.0]])
    A_pinv, rank = pseudo_inverse(A)
    assert rank == 2
    assert np.all(np.isfinite(A_pinv))
    np.testing.assert_allclose(A_pinv, np.linalg.pinv(A), atol=1e-12)
    np.testing.assert_allclose(A @ A_pinv @ A, A, atol=1e-12)  # a Moore–Penrose identity
    zero_pinv, zero_rank = pseudo_inverse(np.zeros((4, 3)))
    assert zero_rank == 0 and np.all(zero_pinv == 0)


def test_rank_loss_is_singular_not_nan():
    xy = np.array([[0.1, 0.1], [-0.1, 0.2]])  # two points cannot fix six axes
    with pytest.raises(DegenerateGeometryError, match="lost rank") as error:
        ibvs_velocity(xy, np.ones(2), xy * 0.5, np.ones(2), 1.0)
    assert error.value.reason == "singular"
    with pytest.raises(DegenerateGeometryError, match="lost rank"):
        deguchi_velocity(xy[:1], np.ones(1), xy[:1], np.zeros(3), 1.0)
    square = np.array([[0.1, 0.1], [-0.1, 0.1], [-0.1, -0.1], [0.1, -0.1]])
    with pytest.raises(DegenerateGeometryError, match="no area"):
        partitioned_velocity(np.zeros((4, 2)), np.ones(4), square, 1.0, segment=(0, 2),
                             polygon=np.arange(4))
