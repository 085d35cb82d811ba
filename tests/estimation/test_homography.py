"""Homography estimation and decomposition (docs/estimators.md) against the true geometry."""

import numpy as np
import pytest
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource
from support.poses import random_camera_pose

from drake_vs.config.camera import PinholeCamera, Target
from drake_vs.estimation import HomographyEstimator, decompose_homography, euclidean_homography
from drake_vs.estimation.homography import dlt_homography
from drake_vs.estimation.homography_decomposition import in_front, select_decomposition
from drake_vs.geometry import DegenerateGeometryError
from drake_vs.plant.projection import points_in_camera, project

CAMERA = PinholeCamera()
CORNERS = Target().p_OP[:4]
X_OD = RigidTransform([0.0, 0.0, -1.5])


def truth(X_CO: RigidTransform):
    """(R_CD, p_CD / d*, n_D, H) from the poses: the plane z = 0 of O, seen from D."""
    X_CD = X_CO @ X_OD
    X_DO = X_OD.inverse()
    n_D = X_DO.rotation().matrix() @ np.array([0.0, 0.0, 1.0])
    d = float(n_D @ X_DO.translation())
    if d < 0:
        n_D, d = -n_D, -d
    R_CD, t = X_CD.rotation().matrix(), X_CD.translation() / d
    return R_CD, t, n_D, R_CD + np.outer(t, n_D)


def images(X_CO: RigidTransform):
    uv_C = project(CAMERA, points_in_camera(X_CO, CORNERS))
    uv_D = project(CAMERA, points_in_camera(X_OD.inverse(), CORNERS))
    return uv_C, uv_D


def desired_rays() -> np.ndarray:
    _, uv_D = images(RigidTransform())
    return np.column_stack([CAMERA.normalised(uv_D), np.ones(4)])


def test_euclidean_homography_is_R_plus_t_n(rng):
    for _ in range(100):
        X_CO = random_camera_pose(rng).inverse()
        H = euclidean_homography(*images(X_CO), CAMERA)
        H_true = truth(X_CO)[3]
        # The Euclidean homography of a real motion has unit middle singular value.
        assert np.linalg.svd(H_true, compute_uv=False)[1] == pytest.approx(1.0)
        np.testing.assert_allclose(H, H_true, atol=1e-9)


def test_dlt_maps_the_points(rng):
    uv_from = rng.uniform(0, 1000, (6, 2))
    G = np.array([[1.1, 0.1, 20.0], [-0.05, 0.9, 5.0], [1e-4, 2e-4, 1.0]])
    mapped = np.column_stack([uv_from, np.ones(6)]) @ G.T
    uv_to = mapped[:, :2] / mapped[:, 2:]
    estimate = dlt_homography(uv_from, uv_to)
    np.testing.assert_allclose(estimate / estimate[2, 2], G, rtol=1e-8, atol=1e-10)


def test_decomposition_contains_and_selects_the_truth(rng):
    m_D = desired_rays()
    for _ in range(100):
        X_CO = random_camera_pose(rng).inverse()
        R_CD, t, n_D, H = truth(X_CO)
        candidates = decompose_homography(H)
        assert len(candidates) == 4
        # The test in front of the desired view keeps the truth, and one twin of each pair
        # at most (sometimes the other solution fails it too).
        assert 1 <= sum(in_front(c, m_D) for c in candidates) <= 2
        matches = [
            c for c in candidates
            if in_front(c, m_D) and np.allclose(c.R_CD, R_CD, atol=1e-8)
            and np.allclose(c.t_CD, t, atol=1e-8) and np.allclose(c.n_D, n_D, atol=1e-8)
        ]
        assert len(matches) == 1
        for candidate in candidates:  # every candidate reproduces H
            np.testing.assert_allclose(candidate.R_CD + np.outer(candidate.t_CD, candidate.n_D),
                                       H, atol=1e-9)
        chosen = select_decomposition(candidates, m_D, np.array([0.0, 0.0, 1.0]))
        np.testing.assert_allclose(chosen.R_CD, R_CD, atol=1e-8)
        np.testing.assert_allclose(chosen.t_CD, t, atol=1e-8)


def test_pure_rotation_gives_the_rotation_and_no_translation():
    for R in (RotationMatrix.MakeZRotation(np.pi), RotationMatrix(RollPitchYaw(0.3, -0.2, 1.0))):
        X_CO = RigidTransform(R, [0.0, 0.0, 0.0]).inverse() @ X_OD.inverse()
        H = euclidean_homography(*images(X_CO), CAMERA)
        (only,) = decompose_homography(H)
        np.testing.assert_allclose(only.R_CD, truth(X_CO)[0], atol=1e-9)
        np.testing.assert_allclose(only.t_CD, 0.0, atol=1e-12)


def test_continuous_as_the_pose_approaches_the_goal():
    """Along X_CD(s) = (exp(s θu₀), s p₀), s from 1 down to 1e-10, the chosen decomposition
    tracks the truth: no jump where the singular values merge."""
    theta_u0, p0 = np.array([0.2, -0.3, 0.5]), np.array([0.3, 0.2, -0.4])
    m_D = desired_rays()
    for s in np.geomspace(1.0, 1e-10, 60):
        angle = np.linalg.norm(s * theta_u0)
        axis = theta_u0 / np.linalg.norm(theta_u0)
        X_CD = RigidTransform(RotationMatrix(AngleAxis(angle, axis)), s * p0)
        X_CO = X_CD @ X_OD.inverse()
        R_CD, t, _, _ = truth(X_CO)
        H = euclidean_homography(*images(X_CO), CAMERA)
        chosen = select_decomposition(decompose_homography(H), m_D, np.array([0.0, 0.0, 1.0]))
        np.testing.assert_allclose(chosen.R_CD, R_CD, atol=1e-7)
        np.testing.assert_allclose(chosen.t_CD, t, atol=1e-7)


def test_estimator_system_and_degenerate_images():
    s_star = project(CAMERA, points_in_camera(X_OD.inverse(), Target().p_OP)).ravel()
    estimator = HomographyEstimator(camera=CAMERA, desired_image_points=s_star,
                                    plane_point_indices=[0, 1, 2, 3])
    context = estimator.CreateDefaultContext()
    X_CO = RigidTransform(RollPitchYaw(0.1, 0.2, 0.3), [0.1, -0.1, 1.8])
    uv = project(CAMERA, points_in_camera(X_CO, Target().p_OP)).ravel()
    estimator.GetInputPort("image_points").FixValue(context, uv)
    estimate = estimator.GetOutputPort("homography").Eval(context)
    R_CD, t, _, H = truth(X_CO)
    np.testing.assert_allclose(estimate.H, H, atol=1e-9)
    np.testing.assert_allclose(estimate.decomposition.R_CD, R_CD, atol=1e-9)
    np.testing.assert_allclose(estimate.decomposition.t_CD, t, atol=1e-9)
    bad = uv.copy()
    bad[0] = np.inf
    estimator.GetInputPort("image_points").FixValue(context, bad)
    with pytest.raises(DegenerateGeometryError, match="not finite"):
        estimator.GetOutputPort("homography").Eval(context)
    with pytest.raises(ValueError, match="at least 4"):
        HomographyEstimator(camera=CAMERA, desired_image_points=s_star,
                            plane_point_indices=[0, 1, 2])


def test_collinear_points_give_no_homography():
    uv = np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [3.0, 3.0]])
    with pytest.raises(DegenerateGeometryError, match=r"coincide|collinear") as error:
        dlt_homography(uv, uv + 5.0)
    assert error.value.reason == "singular"
    three_in_a_row = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [0.0, 1.0]])
    with pytest.raises(DegenerateGeometryError, match="collinear"):
        dlt_homography(three_in_a_row, three_in_a_row * 2)
    with pytest.raises(DegenerateGeometryError, match="at least 4"):
        dlt_homography(uv[:3], uv[:3])


def test_choice_follows_the_previous_normal():
    """The reference normal picks among the valid candidates, and the estimator remembers the
    normal it chose at each step's end (time consistency)."""
    s_star = project(CAMERA, points_in_camera(X_OD.inverse(), Target().p_OP)).ravel()
    estimator = HomographyEstimator(camera=CAMERA, desired_image_points=s_star,
                                    plane_point_indices=[0, 1, 2, 3])
    X_CO = RigidTransform(RollPitchYaw(0.2, 0.3, 0.1), [0.3, -0.2, 1.4])
    uv = project(CAMERA, points_in_camera(X_CO, Target().p_OP)).ravel()
    truth_choice = estimator.estimate(uv, np.array([0.0, 0.0, 1.0])).decomposition
    H = truth(X_CO)[3]
    valid = [c for c in decompose_homography(H) if in_front(c, desired_rays())]
    assert len(valid) == 2
    other = next(c for c in valid if not np.allclose(c.n_D, truth_choice.n_D))
    assert np.allclose(estimator.estimate(uv, other.n_D).decomposition.n_D, other.n_D)

    builder = DiagramBuilder()
    source = builder.AddSystem(ConstantVectorSource(uv))
    builder.AddSystem(estimator)
    builder.Connect(source.get_output_port(), estimator.GetInputPort("image_points"))
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(0.5)
    context = estimator.GetMyContextFromRoot(simulator.get_context())
    np.testing.assert_allclose(context.get_abstract_state(0).get_value(), truth_choice.n_D,
                               atol=1e-12)
