"""Closed-loop behaviours that the literature reports for the comparison laws, on
the standard set-up (docs/setup.md)."""

import numpy as np
import pytest

from drake_vs import run_task
from drake_vs.geometry import rotations_from_quaternions

# The four coplanar corners alone: the symmetric square target of Gans et al. (2003).
SQUARE = {"points_O": [[0.25, 0.25, 0.0], [-0.25, 0.25, 0.0], [-0.25, -0.25, 0.0],
                       [0.25, -0.25, 0.0]]}


def test_ibvs_retreats_more_the_larger_the_optical_axis_rotation():
    excursions = [run_task("ibvs", "optical-axis-rotation", a).metrics.max_camera_excursion_m
                  for a in (30.0, 90.0, 150.0, 170.0)]
    assert np.all(np.diff(excursions) > 0)
    assert excursions[-1] > 10.0  # 170°: the camera backs off more than 10 m


def test_ibvs_diverges_at_ln2_under_a_half_turn():
    """s(t) = s(0)(2e^(−λt) − 1) needs infinite depth at t = ln 2: the run ends there as
    diverged (the camera passes 100 × the goal distance just before), never 'converged'."""
    for kwargs in ({}, {"target": SQUARE}):
        result = run_task("ibvs", "optical-axis-rotation", 180.0, **kwargs)
        assert result.metrics.termination == "diverged"
        assert result.t[-1] == pytest.approx(np.log(2), abs=0.02)
    # On the symmetric square the retreat is straight back along the optical axis.
    np.testing.assert_allclose(result.p_WC[:, :2], 0.0, atol=1e-6)


def test_deguchi_slows_sharply_toward_a_half_turn():
    times = {a: run_task("deguchi", "optical-axis-rotation", a).metrics.time_to_convergence_s
             for a in (90.0, 150.0, 170.0, 180.0)}
    assert times[90.0] < times[150.0] < times[170.0] < times[180.0]
    assert times[180.0] > 2.5 * times[90.0]


def test_deguchi_at_a_half_turn_needs_an_asymmetric_target():
    """At exactly 180° every image point must pass through the centre: the error is radial,
    orthogonal to what ω_z moves, so L_ωᵀ e has no z part. On the symmetric square its x and
    y parts vanish too, ω = 0 and the camera never moves (the paper's 'never converges'). The
    standard target's two displaced points break the symmetry: the camera tilts first, then
    turns, and converges late."""
    square = run_task("deguchi", "optical-axis-rotation", 180.0, target=SQUARE)
    assert square.metrics.termination == "horizon"
    # Only rounding errors move it (the half turn is an unstable equilibrium).
    assert np.max(np.abs(square.V_C[: len(square.t) // 2])) < 1e-9
    assert square.summary()["final_mean_pixel_error_px"] > 300.0
    standard = run_task("deguchi", "optical-axis-rotation", 180.0)
    assert standard.metrics.termination == "converged"
    assert np.max(np.abs(standard.V_C[:, 3:5])) > 1e-3  # rotations off the optical axis


def test_two_and_half_d_moves_its_reference_point_straight_in_the_image():
    result = run_task("2.5d", "y-axis-rotation", 30.0, stop_at_convergence=False,
                      horizon_s=8.0)
    R_WC = rotations_from_quaternions(result.q_WC)
    p_CO = np.einsum("nji,nj->ni", R_WC, -result.p_WC)  # the object origin is the reference
    xy = p_CO[:, :2] / p_CO[:, 2:]
    np.testing.assert_allclose(xy, np.outer(np.exp(-result.t), xy[0]), atol=1e-5)
    assert np.linalg.norm(xy[0]) > 0.5


@pytest.mark.parametrize("kwargs", [{"target": SQUARE}, {"camera": {"image_plane": "infinite"}}],
                         ids=["square-target", "standard-target-infinite-image"])
def test_partitioned_handles_a_half_turn_without_retreat(kwargs):
    result = run_task("partitioned", "optical-axis-rotation", 180.0, **kwargs)
    assert result.metrics.termination == "converged"
    distance = np.linalg.norm(result.p_WC, axis=1)
    assert np.max(distance) < 1.5 * 1.01  # never more than 1 % farther than at the start
    ibvs = run_task("ibvs", "optical-axis-rotation", 180.0, **kwargs)
    assert ibvs.metrics.termination == "diverged"


def test_partitioned_at_a_half_turn_on_the_standard_target_swings_into_it():
    # README and docs/laws/index.md: no retreat, but a sideways swing of 1.31 m and then
    # forward to 1.5 cm in front of the target's plane (z = 0), where the features leave
    # the finite image at 1.60 s.
    result = run_task("partitioned", "optical-axis-rotation", 180.0)
    assert result.metrics.termination == "features_left_image"
    assert result.t[-1] == pytest.approx(1.60, abs=0.005)
    assert np.max(np.linalg.norm(result.p_WC, axis=1)) < 1.5 * 1.001  # it does not back away
    assert np.max(np.linalg.norm(result.p_WC[:, :2], axis=1)) == pytest.approx(1.31, abs=0.005)
    assert -result.p_WC[-1, 2] == pytest.approx(0.015, abs=0.0005)


def test_deguchi_pbvs_and_shortest_path_agree_under_optical_axis_translation():
    """The paper's Fig. 3: along the optical axis the three are essentially one law. PBVS and
    the shortest-path law are exactly the same; Deguchi's image-Jacobian rotation answers the
    radial image error of the standard target's two displaced points with a rotation below
    a degree, and converges within 1 % of the same time."""
    for amount in (-1.0, -0.4, 0.5, 1.0):
        pbvs, shortest, deguchi = (run_task(m, "optical-axis-translation", amount)
                                   for m in ("pbvs", "shortest-path", "deguchi"))
        np.testing.assert_allclose(shortest.p_WC, pbvs.p_WC, atol=1e-9)
        np.testing.assert_allclose(shortest.q_WC, pbvs.q_WC, atol=1e-9)
        for result in (shortest, deguchi):
            assert result.metrics.time_to_convergence_s == pytest.approx(
                pbvs.metrics.time_to_convergence_s, rel=0.01)
            assert result.metrics.max_path_deviation_m < 1e-6
        assert deguchi.metrics.max_camera_rotation_deg < 1.0


@pytest.mark.parametrize(("method", "points"), [
    ("ibvs", [[0.2, 0.0, 0.0], [-0.2, 0.1, 0.0]]),  # 4 equations for 6 axes
    ("deguchi", [[0.2, 0.0, 0.0]]),  # 2 equations for 3 rotation axes
])
def test_rank_loss_ends_the_run_as_singular(method, points):
    result = run_task(method, "general-motion", 20.0, target={"points_O": points},
                      **({"estimator": "true-pose"} if method == "deguchi" else {}))
    assert result.metrics.termination == "singular"
    assert "lost rank" in result.termination_message
    assert np.all(np.isfinite(result.p_WC))
