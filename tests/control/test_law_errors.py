"""Each built-in law's ``error`` output (docs/laws/index.md and each law's page, "Its error"):
the task error against an independent computation at random poses, zero at the goal, decaying
as e^(−λt) in closed loop where the law promises it, and never changing ``V_C``."""

import itertools
import math

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput
from support.law_inputs import (
    CAMERA,
    LAWS,
    TARGET,
    X_OD,
    exact_homography,
    fixed_context,
    make_law,
)
from support.poses import random_camera_pose

from drake_vs.config.camera import Target
from drake_vs.control import (
    deguchi_velocity,
    hybrid_error,
    hybrid_velocity,
    ibvs_velocity,
    partitioned_error,
    partitioned_velocity,
    pbvs_velocity,
    shortest_path_error,
    shortest_path_velocity,
    two_and_half_d_error,
    two_and_half_d_velocity,
)
from drake_vs.control.two_and_half_d import reference_point_from_homography
from drake_vs.estimation import HomographyDecomposition, TruePoseEstimator
from drake_vs.estimation.homography_estimator import HomographyEstimator
from drake_vs.geometry import DegenerateGeometryError
from drake_vs.plant.kinematics import CameraKinematics
from drake_vs.plant.projection import CameraProjection, points_in_camera, project

SIZES = {"pbvs": 6, "shortest-path": 6, "hybrid": 6, "deguchi": 15, "ibvs": 12, "2.5d": 6,
         "partitioned": 14}


def view(X_WC: RigidTransform, p_OP: np.ndarray) -> np.ndarray:
    """Normalised image points (N×2), from 4×4 matrices (W = O)."""
    p_CP = (np.linalg.inv(X_WC.GetAsMatrix4()) @ np.c_[p_OP, np.ones(len(p_OP))].T)[:3].T
    return p_CP[:, :2] / p_CP[:, 2:]


def fan_area(points: np.ndarray) -> float:
    """Polygon area as a fan of triangles from the first vertex."""
    a, b = points[1:-1] - points[0], points[2:] - points[0]
    return abs(0.5 * float(np.sum(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])))


def independent_error(method: str, X_WC: RigidTransform) -> np.ndarray:
    """Each law's error as its page defines it, from matrices and Drake's angle–axis."""
    X_CD = np.linalg.inv(X_WC.GetAsMatrix4()) @ X_OD.GetAsMatrix4()
    angle_axis = RotationMatrix(X_CD[:3, :3]).ToAngleAxis()
    theta_u = angle_axis.angle() * angle_axis.axis()
    X, Y, Z = np.linalg.inv(X_WC.GetAsMatrix4())[:3, 3]  # the object origin in C
    xy, xy_star = view(X_WC, TARGET.p_OP), view(X_OD, TARGET.p_OP)
    image = (xy - xy_star).ravel()
    if method == "partitioned":
        lengths = {(i, j): np.linalg.norm(xy_star[i] - xy_star[j])
                   for i, j in itertools.combinations(range(len(xy)), 2)}
        i, j = max(lengths, key=lengths.get)
        angle = (math.atan2(xy[j, 1] - xy[i, 1], xy[j, 0] - xy[i, 0])
                 - math.atan2(xy_star[j, 1] - xy_star[i, 1], xy_star[j, 0] - xy_star[i, 0]))
        angle = (angle + math.pi) % (2 * math.pi) - math.pi
        return np.r_[image, math.log(math.sqrt(fan_area(xy_star[:4]) / fan_area(xy[:4]))),
                     angle]
    return {
        "pbvs": np.r_[X_CD[:3, 3], theta_u],
        "shortest-path": np.r_[X_CD[:3, 3], X / Z, Y / Z, theta_u[2]],
        "hybrid": np.r_[X_CD[:3, 3] / 1.5, X / Z, Y / Z, theta_u[2]],
        "deguchi": np.r_[X_CD[:3, 3], image],
        "ibvs": image,
        "2.5d": np.r_[X / Z, Y / Z, math.log(Z / 1.5), theta_u],
    }[method]


def plain_velocity(method: str, X_CO: RigidTransform, gain: float) -> np.ndarray:
    """The law's plain function at X_CO (exact data)."""
    X_CD = X_CO @ X_OD
    R_CD, p_CD = X_CD.rotation().matrix(), X_CD.translation()
    p_CP = points_in_camera(X_CO, TARGET.p_OP)
    xy = CAMERA.normalised(project(CAMERA, p_CP))
    law = make_law(method, gain)
    estimate = exact_homography(X_CO)
    if method == "pbvs":
        return pbvs_velocity(R_CD, p_CD, gain)
    if method == "shortest-path":
        return shortest_path_velocity(R_CD, p_CD, X_CO.translation(), gain)
    if method == "hybrid":
        return hybrid_velocity(estimate.H, estimate.decomposition, gain=gain,
                               goal_distance_estimate_m=1.5)
    if method == "deguchi":
        return deguchi_velocity(xy, p_CP[:, 2], law.xy_star,
                                X_CO.multiply(X_OD.translation()), gain)
    if method == "ibvs":
        return ibvs_velocity(xy, p_CP[:, 2], law.xy_star, law.Z_star, gain)
    if method == "2.5d":
        x, y, ratio = reference_point_from_homography(estimate.H, estimate.decomposition,
                                                      np.array([0.0, 0.0, 1.0]))
        return two_and_half_d_velocity(x, y, 0.0, 0.0, ratio, R_CD, 1.5, gain)
    return partitioned_velocity(xy, p_CP[:, 2], law.xy_star, gain, segment=law.segment,
                                polygon=law.polygon)


@pytest.mark.parametrize("method", LAWS)
def test_error_port_has_the_documented_size(method):
    assert make_law(method).GetOutputPort("error").size() == SIZES[method]
    five = Target(points_O=TARGET.points_O[:5])
    if method in ("deguchi", "ibvs", "partitioned"):
        law = LAWS[method](X_OD=X_OD, target=five)
        assert law.GetOutputPort("error").size() == SIZES[method] - 2


@pytest.mark.parametrize("method", LAWS)
def test_error_is_the_independent_task_error(rng, method):
    law = make_law(method, gain=0.7)
    for _ in range(20):
        X_WC = random_camera_pose(rng)
        error = law.GetOutputPort("error").Eval(fixed_context(law, X_WC.inverse()))
        np.testing.assert_allclose(error, independent_error(method, X_WC), atol=1e-9)


@pytest.mark.parametrize("method", LAWS)
def test_error_is_zero_at_the_goal(method):
    law = make_law(method)
    error = law.GetOutputPort("error").Eval(fixed_context(law, X_OD.inverse()))
    assert error.shape == (SIZES[method],)
    np.testing.assert_allclose(error, 0.0, atol=1e-12)


@pytest.mark.parametrize("method", LAWS)
def test_V_C_is_the_plain_function_and_never_computes_the_error(rng, method):
    law = make_law(method, gain=0.8)
    calls = []
    error_of = law.error
    law.error = lambda *args: calls.append(1) or error_of(*args)
    for _ in range(10):
        X_CO = random_camera_pose(rng).inverse()
        context = fixed_context(law, X_CO)
        V_C = law.GetOutputPort("V_C").Eval(context).copy()
        assert calls == []  # V_C alone never evaluates the error
        np.testing.assert_array_equal(V_C, plain_velocity(method, X_CO, 0.8))
        law.GetOutputPort("error").Eval(context)
        assert calls == [1]
        calls.clear()
        np.testing.assert_array_equal(law.GetOutputPort("V_C").Eval(fixed_context(law, X_CO)),
                                      V_C)


def test_undefined_errors_are_singular():
    with pytest.raises(DegenerateGeometryError) as error:
        shortest_path_error(np.eye(3), np.zeros(3), np.array([0.1, 0.0, 0.0]))
    assert error.value.reason == "singular"
    with pytest.raises(DegenerateGeometryError):
        two_and_half_d_error(0.0, 0.0, 0.0, 0.0, -0.5, np.eye(3))
    with pytest.raises(DegenerateGeometryError):
        hybrid_error(np.diag([1.0, 1.0, 0.0]),
                     HomographyDecomposition(np.eye(3), np.zeros(3), np.array([0, 0, 1.0])))
    square = np.array([[0.1, 0.1], [-0.1, 0.1], [-0.1, -0.1], [0.1, -0.1]])
    with pytest.raises(DegenerateGeometryError, match="no area"):
        partitioned_error(np.zeros((4, 2)), square, segment=(0, 2), polygon=np.arange(4))


THREE_POINTS = Target(points_O=[[0.25, 0.25, 0.0], [-0.25, 0.2, 0.0], [0.05, -0.25, 0.0]],
                      plane_point_indices=[0, 1, 2])
START = X_OD @ RigidTransform(RotationMatrix.MakeYRotation(0.3)
                              @ RotationMatrix.MakeZRotation(0.8),
                              [0.2, -0.1, -0.3])


def logged_error(law, start: RigidTransform = START, target: Target = TARGET,
                 horizon_s: float = 5.0) -> tuple[np.ndarray, np.ndarray]:
    """(t, e(t)) of ``law`` in its ideal loop: the exact pose, the exact image and depths, or
    the homography of the exact image; accuracy 1e-9."""
    builder = DiagramBuilder()
    camera = builder.AddSystem(CameraKinematics(X_WC_initial=start))
    law = builder.AddSystem(law)
    names = [law.get_input_port(i).get_name() for i in range(law.num_input_ports())]
    if "X_CO" in names:
        estimator = builder.AddSystem(TruePoseEstimator())
        builder.Connect(camera.GetOutputPort("X_WC"), estimator.GetInputPort("X_WC"))
        builder.Connect(estimator.GetOutputPort("X_CO"), law.GetInputPort("X_CO"))
    projection = builder.AddSystem(CameraProjection(camera=CAMERA, target=target))
    builder.Connect(camera.GetOutputPort("X_WC"), projection.GetInputPort("X_WC"))
    if "homography" in names:
        s_star = project(CAMERA, points_in_camera(X_OD.inverse(), target.p_OP)).ravel()
        homography = builder.AddSystem(HomographyEstimator(
            camera=CAMERA, desired_image_points=s_star,
            plane_point_indices=target.plane_point_indices))
        builder.Connect(projection.GetOutputPort("image_points"),
                        homography.GetInputPort("image_points"))
        builder.Connect(homography.GetOutputPort("homography"), law.GetInputPort("homography"))
    for name in ("image_points", "depths"):
        if name in names:
            builder.Connect(projection.GetOutputPort(name), law.GetInputPort(name))
    builder.Connect(law.GetOutputPort("V_C"), camera.GetInputPort("V_C"))
    log = LogVectorOutput(law.GetOutputPort("error"), builder)
    simulator = Simulator(builder.Build())
    ApplySimulatorConfig(SimulatorConfig(integration_scheme="runge_kutta5", accuracy=1e-9,
                                         max_step_size=0.05), simulator)
    simulator.AdvanceTo(horizon_s)
    data = log.FindLog(simulator.get_context())
    return data.sample_times(), data.data().T


def decay_ratio(t: np.ndarray, e: np.ndarray, gain: float) -> np.ndarray:
    """‖e(t)‖ / (‖e(0)‖ e^(−λt)): 1 throughout for an exact exponential decay."""
    norm = np.linalg.norm(e, axis=1)
    return norm / (norm[0] * np.exp(-gain * t))


GAIN = 0.8


def test_pbvs_error_norm_decays_exactly_exponentially():
    t, e = logged_error(make_law("pbvs", GAIN))
    assert t[-1] == pytest.approx(5.0) and len(t) > 50
    assert np.linalg.norm(e[0]) > 0.5  # a real start, not the goal
    np.testing.assert_allclose(decay_ratio(t, e, GAIN), 1.0, atol=1e-6)


def test_ibvs_error_decays_exactly_with_three_points_and_nearly_with_six():
    # Three points: L is 6×6 and invertible, ė = −λ L L⁻¹ e = −λ e, component by component.
    law = LAWS["ibvs"](X_OD=X_OD, gain=GAIN, target=THREE_POINTS)
    start = X_OD @ RigidTransform(RotationMatrix.MakeYRotation(0.1)
                                  @ RotationMatrix.MakeZRotation(0.3), [0.05, -0.05, -0.1])
    t, e = logged_error(law, start, THREE_POINTS)
    np.testing.assert_allclose(e, e[0] * np.exp(-GAIN * t)[:, None], atol=1e-7)
    # Six points: ė = −λ L L⁺ e decays e's part in the range of L only.
    t, e = logged_error(make_law("ibvs", GAIN))
    np.testing.assert_allclose(decay_ratio(t, e, GAIN), 1.0, atol=1e-3)


def test_two_and_half_d_error_decays_exactly_component_by_component():
    t, e = logged_error(make_law("2.5d", GAIN))
    assert np.all(np.abs(e[0]) > 1e-3)
    np.testing.assert_allclose(e, e[0] * np.exp(-GAIN * t)[:, None], atol=1e-8)


@pytest.mark.parametrize("method", ["shortest-path", "hybrid", "deguchi"])
def test_the_straight_parts_decay_exactly(method):
    """‖p_CD‖ (shortest path, hybrid: p_CD/d*, Deguchi) and the control point's image
    (shortest path, hybrid) decay as e^(−λt); the rest of e within a few per cent."""
    t, e = logged_error(make_law(method, GAIN))
    np.testing.assert_allclose(decay_ratio(t, e[:, :3], GAIN), 1.0, atol=1e-6)
    if method != "deguchi":
        np.testing.assert_allclose(e[:, 3:5], e[0, 3:5] * np.exp(-GAIN * t)[:, None],
                                   atol=1e-8)
    ratio = decay_ratio(t, e, GAIN)
    assert np.all(np.abs(ratio - 1.0) < 0.05) and not np.allclose(ratio, 1.0, atol=1e-4)


@pytest.mark.parametrize("method", LAWS)
def test_every_error_falls_steadily_to_the_goal(method):
    t, e = logged_error(make_law(method, GAIN))
    norm = np.linalg.norm(e, axis=1)
    assert np.all(np.diff(norm) < 0.0)
    assert np.all(np.abs(decay_ratio(t, e, GAIN) - 1.0) < 0.05)
    assert norm[-1] < 0.03 * norm[0]  # e^(−4) = 0.018 after 5 s at λ = 0.8
