"""Fiore's pose refined on the reprojection error (docs/estimators.md): exact on exact data,
a lower reprojection error than Fiore's under noise, and at least as good as OpenCV's EPnP."""

import cv2
import numpy as np
import pytest
from support.poses import random_pose_with_points_in_front

from drake_vs import run_task
from drake_vs.config.camera import PinholeCamera, Target
from drake_vs.estimation import RefinedPoseEstimator, refined_pose
from drake_vs.estimation.fiore import FioreModel, image_rays
from drake_vs.geometry import DegenerateGeometryError
from drake_vs.plant.projection import points_in_camera, project

CAMERA = PinholeCamera()
STANDARD = Target().p_OP


def reprojection_error(R, p, points, uv):
    """Sum of squared pixel residuals of the pose (R, p)."""
    p_CP = points @ R.T + p
    return float(np.sum((project(CAMERA, p_CP) - uv) ** 2))


def noisy_views(seed: int, count: int):
    """(X_CO, noisy pixels) of the standard target, 0.5 px Gaussian noise."""
    rng = np.random.default_rng(seed)
    for _ in range(count):
        X_CO = random_pose_with_points_in_front(rng, STANDARD)
        uv = project(CAMERA, points_in_camera(X_CO, STANDARD))
        yield X_CO, uv + rng.normal(0.0, 0.5, uv.shape)


@pytest.mark.parametrize("points", [STANDARD, STANDARD[:4]], ids=["six", "four-planar"])
def test_exact_on_noise_free_data(rng, points):
    for _ in range(100):
        X_CO = random_pose_with_points_in_front(rng, points)
        uv = project(CAMERA, points_in_camera(X_CO, points))
        R, p = refined_pose(points, uv, CAMERA)
        np.testing.assert_allclose(R, X_CO.rotation().matrix(), atol=1e-9)
        np.testing.assert_allclose(p, X_CO.translation(), atol=1e-9)


def test_lowers_the_reprojection_error_to_a_stationary_point():
    """Never above Fiore's error, and at a minimum: no small perturbation of the result (in
    rotation or translation) lowers the error."""
    model = FioreModel(STANDARD)
    rng = np.random.default_rng(7)
    for _, uv in noisy_views(11, 60):
        R0, p0 = model.pose(image_rays(uv, CAMERA))
        R, p = refined_pose(STANDARD, uv, CAMERA, model)
        cost = reprojection_error(R, p, STANDARD, uv)
        assert cost <= reprojection_error(R0, p0, STANDARD, uv) * (1 + 1e-12)
        np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
        for _ in range(4):
            w, dp = rng.normal(0, 1e-5, 3), rng.normal(0, 1e-6, 3)
            K = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
            R_moved = (np.eye(3) + K + K @ K / 2) @ R
            assert reprojection_error(R_moved, p + dp, STANDARD, uv) >= cost * (1 - 1e-9)


def test_translation_error_at_least_as_good_as_epnp_and_better_than_fiore():
    """Median over random poses with 0.5 px noise: refined ≤ OpenCV's EPnP < Fiore's."""
    model = FioreModel(STANDARD)
    errors = {"fiore": [], "refined": [], "epnp": []}
    for X_CO, uv in noisy_views(2004, 300):
        truth = X_CO.translation()
        try:
            _, p_fiore = model.pose(image_rays(uv, CAMERA))
            _, p_refined = refined_pose(STANDARD, uv, CAMERA, model)
        except DegenerateGeometryError:
            continue
        found, _, t_epnp = cv2.solvePnP(STANDARD, uv, CAMERA.K, None, flags=cv2.SOLVEPNP_EPNP)
        assert found
        errors["fiore"].append(np.linalg.norm(p_fiore - truth))
        errors["refined"].append(np.linalg.norm(p_refined - truth))
        errors["epnp"].append(np.linalg.norm(t_epnp.ravel() - truth))
    assert len(errors["refined"]) >= 290
    median = {name: float(np.median(values)) for name, values in errors.items()}
    print(median)
    assert median["refined"] <= median["epnp"]
    assert median["refined"] < 0.6 * median["fiore"]


def test_system_and_its_errors():
    estimator = RefinedPoseEstimator(camera=CAMERA, target=Target())
    context = estimator.CreateDefaultContext()
    X_CO = random_pose_with_points_in_front(np.random.default_rng(3), STANDARD)
    uv = project(CAMERA, points_in_camera(X_CO, STANDARD)).ravel()
    estimator.get_input_port().FixValue(context, uv)
    found = estimator.get_output_port().Eval(context)
    np.testing.assert_allclose(found.GetAsMatrix34(), X_CO.GetAsMatrix34(), atol=1e-9)
    uv[3] = np.nan
    estimator.get_input_port().FixValue(context, uv)
    with pytest.raises(DegenerateGeometryError, match="image point 1 is not finite"):
        estimator.get_output_port().Eval(context)


def test_a_run_on_it_equals_one_on_fiore_without_noise_and_converges_with_it():
    exact = run_task("shortest-path", "general-motion", 30.0, estimator="refined")
    fiore = run_task("shortest-path", "general-motion", 30.0, estimator="fiore")
    assert exact.metrics.termination == "converged"
    assert exact.metrics.time_to_convergence_s == pytest.approx(
        fiore.metrics.time_to_convergence_s, rel=1e-9)
    noisy = run_task("shortest-path", "general-motion", 30.0, estimator="refined",
                     sensor={"noise_std_px": 0.5, "frame_period_s": 1 / 30})
    assert noisy.metrics.termination == "converged"
