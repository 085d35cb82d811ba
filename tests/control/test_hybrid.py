"""The hybrid law (docs/laws/hybrid.md): the shortest-path law with exact data and d̂* = d*."""

import numpy as np
import pytest
from pydrake.math import RigidTransform
from support.poses import random_camera_pose

from drake_vs import run_task
from drake_vs.config.camera import Target
from drake_vs.control import HybridController, hybrid_velocity, shortest_path_velocity
from drake_vs.control.homography_based import plane_distance_from_goal
from drake_vs.estimation import HomographyDecomposition
from drake_vs.geometry import DegenerateGeometryError

X_OD = RigidTransform([0.0, 0.0, -1.5])
D_STAR = 1.5
N_D = np.array([0.0, 0.0, 1.0])


def exact_decomposition(X_CO):
    """The true H and (R_CD, p_CD/d*, n_D) for the standard plane z = 0 of O."""
    X_CD = X_CO @ X_OD
    R_CD, t = X_CD.rotation().matrix(), X_CD.translation() / D_STAR
    return R_CD + np.outer(t, N_D), HomographyDecomposition(R_CD, t, N_D), X_CD


def test_exact_hybrid_equals_shortest_path(rng):
    for _ in range(100):
        X_CO = random_camera_pose(rng).inverse()
        H, decomposition, X_CD = exact_decomposition(X_CO)
        hybrid = hybrid_velocity(H, decomposition, gain=0.9, goal_distance_estimate_m=D_STAR)
        expected = shortest_path_velocity(X_CD.rotation().matrix(), X_CD.translation(),
                                          X_CO.translation(), 0.9)
        np.testing.assert_allclose(hybrid, expected, atol=1e-10)


def test_wrong_goal_distance_scales_only_the_translation(rng):
    X_CO = random_camera_pose(rng).inverse()
    H, decomposition, _ = exact_decomposition(X_CO)
    exact = hybrid_velocity(H, decomposition, gain=1.0, goal_distance_estimate_m=D_STAR)
    scaled = hybrid_velocity(H, decomposition, gain=1.0, goal_distance_estimate_m=2 * D_STAR)
    np.testing.assert_allclose(scaled[:3], 2 * exact[:3], atol=1e-12)
    assert scaled[5] == pytest.approx(exact[5])


def test_default_goal_distance_is_the_plane_distance():
    assert plane_distance_from_goal(X_OD, Target()) == pytest.approx(1.5)
    assert HybridController(X_OD=X_OD).goal_distance_estimate_m == pytest.approx(1.5)
    assert HybridController(X_OD=X_OD, goal_distance_estimate_m=3.0).goal_distance_estimate_m == 3
    with pytest.raises(ValueError, match="goal_distance_estimate_m"):
        HybridController(X_OD=X_OD, goal_distance_estimate_m=-1.0)


def test_control_point_in_the_image_plane_is_singular():
    decomposition = HomographyDecomposition(np.eye(3), np.zeros(3), N_D)
    H = np.array([[1.0, 0, 0], [0, 1.0, 0], [0, 0, 0.0]])
    with pytest.raises(DegenerateGeometryError) as error:
        hybrid_velocity(H, decomposition, gain=1.0, goal_distance_estimate_m=1.5)
    assert error.value.reason == "singular"


@pytest.mark.parametrize(("task", "amount"), [("general-motion", 50.0), ("y-axis-rotation", 30.0),
                                              ("feature-plane-rotation", 60.0),
                                              ("optical-axis-rotation", 170.0)])
def test_closed_loop_hybrid_is_the_shortest_path_trajectory(task, amount):
    hybrid = run_task("hybrid", task, amount)
    shortest = run_task("shortest-path", task, amount, estimator="true-pose")
    assert hybrid.metrics.termination == "converged"
    np.testing.assert_array_equal(hybrid.t, shortest.t)
    np.testing.assert_allclose(hybrid.p_WC, shortest.p_WC, atol=1e-6)
    np.testing.assert_allclose(hybrid.q_WC, shortest.q_WC, atol=1e-6)
    assert hybrid.metrics.time_to_convergence_s == pytest.approx(
        shortest.metrics.time_to_convergence_s, abs=1e-6)


@pytest.mark.parametrize("k", [0.5, 2.0])
def test_wrong_goal_distance_keeps_the_path_straight(k):
    """d̂* = k d*: v = k λ p_CD, so p_WC(t) − p_WD = (p_WC(0) − p_WD) e^(−kλt), straight."""
    result = run_task("hybrid", "feature-plane-rotation", 40.0, goal_distance_estimate_m=k * 1.5,
                      stop_at_convergence=False, horizon_s=6.0)
    assert result.metrics.max_path_deviation_m < 1e-6
    expected = result.p_WD + np.outer(np.exp(-k * result.t), result.p_WC[0] - result.p_WD)
    np.testing.assert_allclose(result.p_WC, expected, atol=1e-5)
