"""Closed-loop behaviour of PBVS and the shortest-path law (docs/laws/pbvs.md,
docs/laws/shortest-path.md, docs/studies/benchmark.md), and agreement with an independent
plain-numpy loop solved by scipy (tests/support/reference_loop.py)."""

import numpy as np
import pytest
from support import reference_loop

from drake_vs import run_task
from drake_vs.config.camera import PinholeCamera
from drake_vs.geometry import rotations_from_quaternions

LAWS = ["pbvs", "shortest-path"]
TIGHT = {"simulator_config": {"accuracy": 1e-9}}


@pytest.mark.parametrize("law", LAWS)
@pytest.mark.parametrize(
    ("task", "amount"),
    [("general-motion", 40.0), ("feature-plane-rotation", 60.0),
     ("optical-axis-translation", -0.8), ("optical-axis-translation", 0.8)],
)
def test_camera_centre_moves_on_a_straight_line(law, task, amount):
    result = run_task(law, task, amount)
    assert result.metrics.termination == "converged"
    assert result.metrics.max_path_deviation_m < 1e-6
    assert result.metrics.path_length_ratio == pytest.approx(1.0, abs=1e-6)


def origin_image(result) -> np.ndarray:
    """Normalised image (x_o, y_o) of the object origin at each logged step (W = O)."""
    R_WC = rotations_from_quaternions(result.q_WC)
    p_CO = np.einsum("nji,nj->ni", R_WC, -result.p_WC)
    return p_CO[:, :2] / p_CO[:, 2:3]


@pytest.mark.parametrize(("task", "amount"), [("y-axis-rotation", 25.0),
                                              ("y-axis-rotation", -40.0)])
def test_shortest_path_origin_image_runs_straight_to_the_centre(task, amount):
    result = run_task("shortest-path", task, amount, stop_at_convergence=False, horizon_s=8.0)
    xy = origin_image(result)
    start = xy[0]
    assert np.linalg.norm(start) > 0.3
    # Straight toward the principal point: the component off the line through the start and
    # the origin stays 0, and (docs/laws/shortest-path.md) its size decays as exp(−λ t).
    direction = start / np.linalg.norm(start)
    off_line = xy @ np.array([-direction[1], direction[0]])
    assert np.max(np.abs(off_line)) < 1e-6
    np.testing.assert_allclose(xy @ direction, np.linalg.norm(start) * np.exp(-result.t),
                               atol=1e-5)


def test_pbvs_origin_image_does_not_run_straight():
    """The previous test can fail: PBVS's origin image leaves the exponential path."""
    result = run_task("pbvs", "y-axis-rotation", 25.0, stop_at_convergence=False, horizon_s=8.0)
    xy = origin_image(result)
    deviation = xy @ (xy[0] / np.linalg.norm(xy[0])) - np.linalg.norm(xy[0]) * np.exp(-result.t)
    assert np.max(np.abs(deviation)) > 1e-3


@pytest.mark.parametrize("amount", [30.0, 120.0, 180.0])
def test_optical_axis_rotation_same_for_both_laws_and_only_about_the_axis(amount):
    runs = [run_task(law, "optical-axis-rotation", amount) for law in LAWS]
    np.testing.assert_array_equal(runs[0].t, runs[1].t)
    np.testing.assert_allclose(runs[0].q_WC, runs[1].q_WC, atol=1e-12)
    for result in runs:
        assert result.metrics.termination == "converged"
        assert np.max(np.abs(result.p_WC - result.p_WD)) < 1e-12
        assert np.max(np.abs(result.V_C[:, :5])) < 1e-12
        # The optical axis stays the goal's: R_WC e_z = e_z throughout.
        R_WC = rotations_from_quaternions(result.q_WC)
        np.testing.assert_allclose(R_WC[:, :, 2], np.tile([0, 0, 1.0], (len(R_WC), 1)),
                                   atol=1e-12)


@pytest.mark.parametrize("amount", [10.0, 90.0, 170.0])
def test_time_to_convergence_matches_the_closed_form(amount):
    """PBVS under optical-axis rotation: θ(t) = θ₀ e^(−λt); each point's pixel error is
    2 rᵢ sin(θ/2), rᵢ its distance from the principal point in the goal image."""
    gain = 1.0
    camera = PinholeCamera()
    s_star = reference_loop.S_STAR_PX.reshape(-1, 2)
    radius = np.mean(np.linalg.norm(s_star - np.asarray(camera.principal_point_px), axis=1))
    theta_converged = 2 * np.arcsin(1.0 / (2 * radius))
    expected = np.log(np.radians(amount) / theta_converged) / gain
    result = run_task("pbvs", "optical-axis-rotation", amount)  # default integrator settings
    assert result.metrics.time_to_convergence_s == pytest.approx(expected, abs=1e-3)
    assert result.t[-1] > result.metrics.time_to_convergence_s  # not the step's end


@pytest.mark.parametrize("law", LAWS)
@pytest.mark.parametrize(
    ("task", "amount"),
    [("general-motion", 50.0), ("y-axis-rotation", 30.0), ("optical-axis-translation", -0.6),
     ("feature-plane-rotation", 45.0), ("optical-axis-rotation", 150.0)],
)
def test_agrees_with_independent_scipy_loop(law, task, amount):
    default = run_task(law, task, amount)
    reference = reference_loop.simulate(law, task, amount)
    assert default.metrics.time_to_convergence_s == pytest.approx(
        reference["time_to_convergence_s"], rel=0.01
    )
    # Final pose at a common horizon, both integrated tightly.
    tight = run_task(law, task, amount, stop_at_convergence=False, horizon_s=8.0, **TIGHT)
    tight_reference = reference_loop.simulate(law, task, amount, stop_at_convergence=False,
                                              horizon=8.0, rtol=1e-10, atol=1e-12)
    assert tight.t[-1] == pytest.approx(8.0)
    X_WC_end = tight_reference["X_WC_end"]
    np.testing.assert_allclose(tight.p_WC[-1], X_WC_end[:3, 3], atol=1e-6)
    np.testing.assert_allclose(rotations_from_quaternions(tight.q_WC[-1:])[0], X_WC_end[:3, :3],
                               atol=1e-6)
    assert tight.metrics.time_to_convergence_s == pytest.approx(
        tight_reference["time_to_convergence_s"], abs=1e-4
    )
