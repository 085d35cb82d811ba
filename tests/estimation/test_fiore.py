"""Fiore's linear exterior orientation (docs/estimators.md) against the true pose."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw
from support.poses import random_pose_with_points_in_front

from drake_vs import run_task
from drake_vs.config.camera import PinholeCamera, Target
from drake_vs.estimation import FiorePoseEstimator
from drake_vs.estimation.fiore import FioreModel, absolute_orientation, image_rays
from drake_vs.geometry import DegenerateGeometryError
from drake_vs.plant.projection import points_in_camera, project

CAMERA = PinholeCamera()
STANDARD = Target().p_OP
PLANAR = STANDARD[:4]


def pose_errors(R, p, X_CO):
    """(rotation angle error in degrees, translation error in metres)."""
    cos = (np.trace(R.T @ X_CO.rotation().matrix()) - 1) / 2
    return np.degrees(np.arccos(np.clip(cos, -1, 1))), np.linalg.norm(p - X_CO.translation())


@pytest.mark.parametrize("points", [STANDARD, PLANAR], ids=["six-non-planar", "four-planar"])
def test_exact_on_noise_free_data(rng, points):
    model = FioreModel(points)
    for _ in range(300):
        X_CO = random_pose_with_points_in_front(rng, points)
        uv = project(CAMERA, points_in_camera(X_CO, points))
        R, p = model.pose(image_rays(uv, CAMERA))
        np.testing.assert_allclose(R, X_CO.rotation().matrix(), atol=1e-9)
        np.testing.assert_allclose(p, X_CO.translation(), atol=1e-9)


@pytest.mark.parametrize("points", [STANDARD, PLANAR], ids=["six-non-planar", "four-planar"])
def test_error_statistics_with_half_pixel_noise(points):
    """0.5 px Gaussian noise, fixed seed, 400 random poses 0.5–4 m, any orientation. Fiore's
    method is linear, so oblique far views are noise-sensitive: the bounds are statistical."""
    rng = np.random.default_rng(2001)
    model = FioreModel(points)
    rotation_deg, relative_translation = [], []
    for _ in range(400):
        X_CO = random_pose_with_points_in_front(rng, points)
        noise = rng.normal(0, 0.5, (len(points), 2))
        uv = project(CAMERA, points_in_camera(X_CO, points)) + noise
        try:
            R, p = model.pose(image_rays(uv, CAMERA))
        except DegenerateGeometryError:
            rotation_deg.append(180.0)
            relative_translation.append(1.0)
            continue
        angle, distance = pose_errors(R, p, X_CO)
        rotation_deg.append(angle)
        relative_translation.append(distance / np.linalg.norm(X_CO.translation()))
    translation_95 = np.percentile(relative_translation, 95)
    print(f"rotation error deg: median {np.median(rotation_deg):.3f}, "
          f"95 % {np.percentile(rotation_deg, 95):.2f}; relative translation error: median "
          f"{np.median(relative_translation):.4f}, 95 % {translation_95:.3f}")
    assert np.median(rotation_deg) < 1.5
    assert np.percentile(rotation_deg, 95) < 10.0
    assert np.median(relative_translation) < 0.01
    assert np.percentile(relative_translation, 95) < 0.15


def test_small_errors_near_the_goal_with_noise():
    """At the standard goal (1.5 m, fronto-parallel) 0.5 px noise costs about a degree of
    tilt (a nearly planar target seen face-on hides its tilt) and a few millimetres."""
    rng = np.random.default_rng(3)
    model = FioreModel(STANDARD)
    X_CO = RigidTransform([0.0, 0.0, 1.5])
    errors = []
    for _ in range(200):
        uv = project(CAMERA, points_in_camera(X_CO, STANDARD)) + rng.normal(0, 0.5, (6, 2))
        errors.append(pose_errors(*model.pose(image_rays(uv, CAMERA)), X_CO))
    errors = np.array(errors)
    assert np.median(errors[:, 0]) < 1.5
    assert np.percentile(errors[:, 0], 95) < 3.0
    assert np.percentile(errors[:, 1], 95) < 0.01


def test_absolute_orientation_recovers_a_similarity(rng):
    P = rng.normal(size=(8, 3))
    R = RollPitchYaw(rng.uniform(-3, 3, 3)).ToRotationMatrix().matrix()
    Q = 2.5 * P @ R.T + np.array([0.3, -1.0, 2.0])
    c, R_fit, t = absolute_orientation(P, Q)
    assert c == pytest.approx(2.5)
    np.testing.assert_allclose(R_fit, R, atol=1e-12)
    np.testing.assert_allclose(t, [0.3, -1.0, 2.0], atol=1e-12)


def test_system_outputs_the_pose():
    estimator = FiorePoseEstimator(camera=CAMERA, target=Target())
    context = estimator.CreateDefaultContext()
    X_CO = RigidTransform(RollPitchYaw(0.2, -0.3, 2.0), [0.1, -0.2, 1.7])
    estimator.GetInputPort("image_points").FixValue(
        context, project(CAMERA, points_in_camera(X_CO, STANDARD)).ravel())
    X_CO_estimate = estimator.GetOutputPort("X_CO").Eval(context)
    np.testing.assert_allclose(X_CO_estimate.GetAsMatrix4(), X_CO.GetAsMatrix4(), atol=1e-10)


@pytest.mark.parametrize(
    ("points", "message"),
    [
        (STANDARD[:3], "at least 4"),
        (STANDARD[:5], "6 non-coplanar"),
        (np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0]], dtype=float), "collinear"),
    ],
)
def test_targets_that_cannot_give_a_pose(points, message):
    with pytest.raises(ValueError, match=message):
        FiorePoseEstimator(camera=CAMERA, target=Target(points_O=points.tolist()))


def test_non_finite_pixels_and_points_behind_the_camera():
    model = FioreModel(STANDARD)
    estimator = FiorePoseEstimator(camera=CAMERA, target=Target())
    context = estimator.CreateDefaultContext()
    uv = project(CAMERA, points_in_camera(RigidTransform([0, 0, 1.5]), STANDARD)).ravel()
    uv[3] = np.nan
    estimator.GetInputPort("image_points").FixValue(context, uv)
    with pytest.raises(DegenerateGeometryError, match="image point 1") as error:
        estimator.GetOutputPort("X_CO").Eval(context)
    assert error.value.reason == "point_behind_camera"
    # Rays of points of which some lie behind the camera: no consistent set of depths.
    X_CO = RigidTransform([0.0, 0.0, 0.01])
    p_CP = points_in_camera(X_CO, STANDARD)
    assert np.any(p_CP[:, 2] < 0) and np.any(p_CP[:, 2] > 0)
    with pytest.raises(DegenerateGeometryError, match="in front") as error:
        model.pose(p_CP / p_CP[:, 2:3])
    assert error.value.reason == "estimator_failed"


@pytest.mark.parametrize("law", ["pbvs", "shortest-path"])
def test_closed_loop_on_fiore_equals_closed_loop_on_the_true_pose(law):
    fiore = run_task(law, "general-motion", 50.0, estimator="fiore")
    true = run_task(law, "general-motion", 50.0, estimator="true-pose")
    np.testing.assert_array_equal(fiore.t, true.t)
    np.testing.assert_allclose(fiore.p_WC, true.p_WC, atol=1e-9)
    np.testing.assert_allclose(fiore.q_WC, true.q_WC, atol=1e-9)
