"""The metrics (docs/metrics.md) on hand-made arrays."""

import numpy as np
import pytest
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.math import RotationMatrix

from drake_vs import run_task
from drake_vs.simulation import metrics


def test_pixel_errors_and_mean():
    s_star = np.array([0.0, 0.0, 10.0, 10.0])
    image_points = np.array([[3.0, 4.0, 10.0, 10.0], [0.0, 0.0, 16.0, 2.0]])
    np.testing.assert_allclose(metrics.pixel_errors(image_points, s_star), [[5, 0], [0, 10]])
    np.testing.assert_allclose(metrics.mean_pixel_error(image_points, s_star), [2.5, 5.0])


def test_feature_excursion_and_leaving_the_image():
    principal = np.array([512.0, 512.0])
    image_points = np.array([[512.0, 512.0, 612.0, 512.0], [512.0, 112.0, 500.0, 500.0]])
    assert metrics.max_feature_excursion_px(image_points, principal) == pytest.approx(400.0)
    size = np.array([1024.0, 1024.0])
    assert not metrics.features_left_image(image_points, size)
    assert metrics.features_left_image(np.array([[-1.0, 5.0, 5.0, 5.0]]), size)
    assert metrics.features_left_image(np.array([[5.0, 1025.0, 5.0, 5.0]]), size)
    assert metrics.features_left_image(np.array([[np.nan, 5.0, 5.0, 5.0]]), size)


def test_path_metrics_on_a_bent_path():
    p_WD = np.array([0.0, 0.0, 0.0])
    # From (2, 0, 0) up to (1, 1, 0), then to the goal: an excursion of 1 m off the segment.
    p_WC = np.array([[2.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 0.0, 0.0]])
    assert metrics.max_path_deviation_m(p_WC, p_WD) == pytest.approx(1.0)
    assert metrics.path_length_ratio(p_WC) == pytest.approx(2 * np.sqrt(2) / 2)
    assert metrics.max_camera_excursion_m(p_WC, p_WD) == pytest.approx(2.0)


def test_path_length_ratio_edge_cases():
    still = np.zeros((4, 3))
    assert metrics.path_length_ratio(still) == 1.0
    there_and_back = np.array([[0.0, 0, 0], [1.0, 0, 0], [0.0, 0, 0]])
    assert metrics.path_length_ratio(there_and_back) is None
    straight = np.array([[0.0, 0, 0], [0.3, 0, 0], [1.0, 0, 0]])
    assert metrics.path_length_ratio(straight) == pytest.approx(1.0)


def test_path_length_ratio_over_a_near_zero_distance_is_undefined():
    # A start at the goal (a pure rotation): out 1.5 m along the axis and back to 8 mm from
    # where it started, which is 8 mm from the goal. 3 m / 8 mm would read 375.
    p_WD = np.zeros(3)
    out_and_back = np.array([[0.0, 0, 0], [0.0, 0, -1.5], [0.008, 0, 0]])
    assert metrics.path_length(out_and_back) == pytest.approx(1.5 + np.hypot(1.5, 0.008))
    assert metrics.path_length_ratio(out_and_back) == pytest.approx(
        (1.5 + np.hypot(1.5, 0.008)) / 0.008)  # without the goal: the bare ratio
    assert metrics.path_length_ratio(out_and_back, p_WD) is None
    # A run that travels a metre and stops 8 mm short of the goal keeps its ratio.
    p_WD = np.array([1.008, 0.0, 0.0])
    bent = np.array([[0.0, 0, 0], [0.5, 0.5, 0], [1.0, 0, 0]])
    assert metrics.path_length_ratio(bent, p_WD) == pytest.approx(np.sqrt(2))
    # Either side of the edge: a start RATIO_SPAN times as far from the goal as the end, which
    # stops e beyond (1, 0, 0): 1 + e = RATIO_SPAN e.
    edge = 1.0 / (metrics.RATIO_SPAN - 1.0)
    p_WD = np.array([1.0 + 0.99 * edge, 0.0, 0.0])
    assert metrics.path_length_ratio(bent, p_WD) == pytest.approx(np.sqrt(2))
    p_WD = np.array([1.0 + 1.01 * edge, 0.0, 0.0])
    assert metrics.path_length_ratio(bent, p_WD) is None


@pytest.mark.parametrize("angle_deg", [0.0, 1e-7, 45.0, 179.9, 180.0])
def test_rotation_angle_against_drake(angle_deg):
    axis = np.array([1.0, -2.0, 0.5]) / np.linalg.norm([1.0, -2.0, 0.5])
    R = RotationMatrix(AngleAxis(np.radians(angle_deg), axis)).matrix()
    R_WD = RotationMatrix.MakeZRotation(0.3).matrix()
    R_WC = R_WD @ R
    assert metrics.max_camera_rotation_deg(R_WC[None], R_WD) == pytest.approx(angle_deg,
                                                                            abs=1e-9)


def test_first_crossing_is_located_between_samples():
    # e(t) = 10 exp(−t) crosses 1 at ln 10, sampled coarsely.
    t = np.arange(0.0, 5.0, 0.7)
    values = 10 * np.exp(-t)
    crossing = metrics.first_crossing_time(t, values, 1.0, lambda s: 10 * np.exp(-s))
    assert crossing == pytest.approx(np.log(10), abs=1e-6)
    assert metrics.first_crossing_time(t, values, 1e-9, lambda s: 0.0) is None
    assert metrics.first_crossing_time(t, values, 20.0, lambda s: 0.0) == 0.0


def test_max_of_defined_skips_nan_and_gives_nan_for_none():
    import math
    import warnings

    from drake_vs.simulation.metrics import max_of_defined

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # numpy's nanmax would warn on an all-NaN slice
        assert max_of_defined(np.array([1.0, np.nan, 3.0])) == 3.0
        assert math.isnan(max_of_defined(np.array([np.nan, np.nan])))


def test_ibvs_backing_away_under_a_rotation_has_a_path_length_but_no_ratio():
    # docs/metrics.md: 120° about the optical axis, IBVS backs away 1.5 m and comes back; its
    # 3 m of path over the 8 mm from its start to where it stopped would read 378.9.
    summary = run_task("ibvs", "optical-axis-rotation", 120.0).summary()
    assert summary["termination"] == "converged" and summary["path_length_ratio"] is None
    assert summary["camera_path_length_m"] == pytest.approx(2.98, abs=0.005)
    assert summary["max_camera_excursion_m"] == pytest.approx(1.50, abs=0.005)
    bare = summary["camera_path_length_m"] / summary["final_position_error_m"]  # start = goal
    assert bare == pytest.approx(378.9, abs=0.5)
