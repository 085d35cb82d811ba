"""Redundancy resolution on the 7-joint Panda: the null-space projector against scipy, the
gradient projection and the large projection operator against their invariants, the
joint-limit task against hand-computed values, its configuration, and closed loops whose
camera does not feel the null-space motion."""

import math

import numpy as np
import pytest
import scipy.linalg
from pydrake.math import RigidTransform, RotationMatrix
from support.arm_errors import config_error

import drake_vs
from drake_vs.arm.kinematics import ArmKinematics
from drake_vs.arm.redundancy import (
    gradient_projection,
    joint_limit_task,
    large_projection,
    null_space_projector,
    twist_norm_switch,
)
from drake_vs.arm.setup import place_arm
from drake_vs.config.arm import ArmConfig
from drake_vs.config.scenario import Scenario
from drake_vs.studies.arm import scaled_scene


@pytest.fixture(scope="module")
def panda():
    return place_arm(ArmConfig(model="panda"), X_WD=RigidTransform([0.0, 0.0, 0.45])).model


def panda_jacobians(panda, rng, count=10):
    """(q, J) at random configurations within the limits, J well-conditioned."""
    found = []
    while len(found) < count:
        q = rng.uniform(panda.position_lower, panda.position_upper)
        J = panda.camera_jacobian(q)
        if np.linalg.svd(J, compute_uv=False)[-1] > 1e-2:
            found.append((q, J))
    return found


def exact_inverse(J, V):
    """The minimum-norm q̇ with J q̇ = V (numpy's least squares)."""
    return np.linalg.lstsq(J, V, rcond=None)[0]


# The projector.

def test_the_projector_is_the_orthogonal_projector_onto_the_null_space(rng):
    for _ in range(20):
        J = rng.normal(size=(6, 7))
        P = null_space_projector(J)
        np.testing.assert_allclose(P, P.T, atol=1e-12)
        np.testing.assert_allclose(P @ P, P, atol=1e-12)
        np.testing.assert_allclose(J @ P, 0.0, atol=1e-12)
        N = scipy.linalg.null_space(J)
        np.testing.assert_allclose(P, N @ N.T, atol=1e-12)
        np.testing.assert_allclose(P, np.eye(7) - np.linalg.pinv(J) @ J, atol=1e-10)


def test_the_projector_of_a_square_jacobian_is_zero(rng):
    np.testing.assert_allclose(null_space_projector(rng.normal(size=(6, 6))), 0.0, atol=1e-12)


def test_the_projector_keeps_its_rank_at_a_singularity(rng):
    """J of rank 5: I − J⁺J would have rank 2; P keeps rank n − m = 1, inside J's null space."""
    U, _, Vt = np.linalg.svd(rng.normal(size=(6, 7)))
    J = U[:, :5] @ np.diag([3.0, 2.0, 1.0, 0.5, 0.2]) @ Vt[:5]
    P = null_space_projector(J)
    assert np.trace(P) == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(J @ P, 0.0, atol=1e-12)
    np.testing.assert_allclose(P @ P, P, atol=1e-12)


# Gradient projection on the Panda's Jacobian.

def test_gradient_projection_keeps_the_camera_twist(panda, rng):
    for _q, J in panda_jacobians(panda, rng):
        V_C = rng.normal(size=6)
        z = rng.normal(size=7)
        q_dot = gradient_projection(J, exact_inverse(J, V_C), z)
        np.testing.assert_allclose(J @ q_dot, V_C, atol=1e-9)
        n = scipy.linalg.null_space(J)[:, 0]  # the Panda's one self-motion direction
        np.testing.assert_allclose(q_dot - exact_inverse(J, V_C), n * (n @ z), atol=1e-9)


# The large projection operator.

LOW, HIGH = 1e-3, 1e-2


def test_large_projection_keeps_the_progress_along_the_twist(panda, rng):
    for _q, J in panda_jacobians(panda, rng):
        z = rng.normal(size=7)
        direction = rng.normal(size=6)
        for norm in (0.5 * (LOW + HIGH), HIGH, 1.0):
            V_C = norm * direction / np.linalg.norm(direction)
            q_dot_main = exact_inverse(J, V_C)
            q_dot = large_projection(J, V_C, q_dot_main, z, switch_low=LOW, switch_high=HIGH)
            assert V_C @ J @ q_dot == pytest.approx(V_C @ J @ q_dot_main, abs=1e-9 * norm)
            # The camera gives up the sideways motion: J q̇ is no longer V_C.
            assert np.linalg.norm(J @ q_dot - V_C) > 1e-3
        # Fully switched (‖V_C‖ ≥ high): z less its component along g = Jᵀ V_C.
        g = J.T @ V_C
        np.testing.assert_allclose(q_dot - q_dot_main, z - g * (g @ z) / (g @ g), atol=1e-9)


def test_below_the_switch_large_projection_is_the_classical_one(panda, rng):
    for _q, J in panda_jacobians(panda, rng, count=5):
        z = rng.normal(size=7)
        for norm in (0.0, 0.5 * LOW, LOW):
            direction = rng.normal(size=6)
            V_C = norm * direction / np.linalg.norm(direction)
            q_dot = large_projection(J, V_C, exact_inverse(J, V_C), z,
                                     switch_low=LOW, switch_high=HIGH)
            assert np.all(np.isfinite(q_dot))
            np.testing.assert_allclose(J @ q_dot, V_C, atol=1e-9)
            n = scipy.linalg.null_space(J)[:, 0]
            np.testing.assert_allclose(q_dot - exact_inverse(J, V_C), n * (n @ z), atol=1e-9)


def test_the_switch_is_continuous_and_monotone():
    norms = np.linspace(0.0, 2.0 * HIGH, 20001)
    lam = np.array([twist_norm_switch(v, LOW, HIGH) for v in norms])
    assert lam[norms <= LOW].max() == 0.0 and lam[norms >= HIGH].min() == 1.0
    assert np.all(np.diff(lam) >= 0.0)
    # The smooth step's slope is at most 1.5 / (high − low).
    step = norms[1] - norms[0]
    assert np.abs(np.diff(lam)).max() <= 1.5 * step / (HIGH - LOW) * (1 + 1e-9)
    assert twist_norm_switch(0.5 * (LOW + HIGH), LOW, HIGH) == pytest.approx(0.5, abs=1e-12)


def test_large_projection_is_continuous_across_the_switch(panda, rng):
    _q, J = panda_jacobians(panda, rng, count=1)[0]
    z, direction = rng.normal(size=7), rng.normal(size=6)
    direction /= np.linalg.norm(direction)
    for threshold in (LOW, HIGH):
        below, above = ((threshold + sign * 1e-9) * direction for sign in (-1, 1))
        jump = (large_projection(J, above, np.zeros(7), z, switch_low=LOW, switch_high=HIGH)
                - large_projection(J, below, np.zeros(7), z, switch_low=LOW, switch_high=HIGH))
        assert np.linalg.norm(jump) < 1e-6


def test_large_projection_with_a_twist_outside_the_jacobians_range(rng):
    """V_C in J's left null space (J singular): J_V = 0, and P alone is used."""
    U, _, Vt = np.linalg.svd(rng.normal(size=(6, 7)))
    J = U[:, :5] @ np.diag([3.0, 2.0, 1.0, 0.5, 0.2]) @ Vt[:5]
    V_C = U[:, 5]  # ‖V_C‖ = 1 ≥ high
    z, q_dot_main = rng.normal(size=7), rng.normal(size=7)
    q_dot = large_projection(J, V_C, q_dot_main, z, switch_low=LOW, switch_high=HIGH)
    assert np.all(np.isfinite(q_dot))
    np.testing.assert_allclose(q_dot, q_dot_main + null_space_projector(J) @ z, atol=1e-12)


# The joint-limit task.

LOWER, UPPER = np.array([-1.0, 0.0, -3.0]), np.array([1.0, 2.0, 1.0])


def test_the_task_is_zero_in_the_safe_band(rng):
    # Bands (ρ = 0.1): [-0.8, 0.8], [0.2, 1.8], [-2.6, 0.6].
    for _ in range(100):
        q = rng.uniform([-0.8, 0.2, -2.6], [0.8, 1.8, 0.6])
        np.testing.assert_array_equal(joint_limit_task(q, LOWER, UPPER), 0.0)


def test_the_task_at_hand_computed_points():
    # Joint 1: Δ = 2, band edge 0.8, blend width ρ₁ρΔ = 0.06. At 0.83: d = 0.03, x = 0.5,
    # s = 3/4 − 2/8 = 0.5, z = −2 · 0.03 · 0.5. At 0.95, past the blend: z = −2 · 0.15.
    # Joint 2 at 0.05: 0.15 below its band's lower edge 0.2, past the blend (0.06): +2 · 0.15.
    # Joint 3 at −2.65 (Δ = 4, edge −2.6, width 0.12): d = −0.05, x = 5/12.
    x = 0.05 / 0.12
    expected = [-0.03, 0.3, 2.0 * 0.05 * (3 * x**2 - 2 * x**3)]
    z = joint_limit_task(np.array([0.83, 0.05, -2.65]), LOWER, UPPER)
    np.testing.assert_allclose(z, expected, rtol=1e-12)
    np.testing.assert_allclose(joint_limit_task(np.array([0.95, 1.0, 0.0]), LOWER, UPPER),
                               [-0.3, 0.0, 0.0], rtol=1e-12)
    # Another ρ, ρ₁ and gain: band edge 0.6, width 0.4; at 0.7: x = 0.25.
    z = joint_limit_task(np.array([0.7, 1.0, 0.0]), LOWER, UPPER, activation=0.2,
                         smoothing=1.0, gain=5.0)
    np.testing.assert_allclose(z, [-5.0 * 0.1 * (3 / 16 - 2 / 64), 0.0, 0.0], rtol=1e-12)


def test_the_task_pushes_each_joint_back(rng):
    for _ in range(100):
        q = rng.uniform(LOWER, UPPER)
        z = joint_limit_task(q, LOWER, UPPER)
        margin = 0.1 * (UPPER - LOWER)
        assert np.all(z[q > UPPER - margin] < 0.0)
        assert np.all(z[q < LOWER + margin] > 0.0)


@pytest.mark.parametrize("edge", [0.8, 0.86, -0.8, -0.86])  # the band's and the blend's
def test_the_task_is_continuous_at_its_edges(edge):
    """Differences across each edge shrink with the step h, within the task's largest slope:
    in the blend dz/dq = −gain (9x² − 8x³), at most 27/16 gain (x = 3/4); beyond it, gain."""
    for h in (1e-4, 1e-6, 1e-8):
        below, above = (joint_limit_task(np.array([edge + s * h, 1.0, 0.0]), LOWER, UPPER)[0]
                        for s in (-1, 1))
        assert abs(above - below) <= 27 / 16 * 2.0 * 2 * h * (1 + 1e-6)


# The system.

def test_arm_kinematics_adds_the_projected_task(panda, rng):
    """ArmKinematics's q̇: DLS alone with "none"; with gradient projection, the exact inverse
    plus the null-space component of the joint-limit task, computed here with scipy; with the
    large projection, the exact inverse plus the task less its component along Jᵀ V_C."""
    q = np.radians([0.0, -45.0, 0.0, -135.0, 0.0, 200.0, 150.0])  # joints 6 and 7 beyond
    V_C = rng.normal(size=6)
    J = panda.camera_jacobian(q)
    assert np.linalg.svd(J, compute_uv=False)[-1] > 0.05  # DLS undamped: the exact inverse
    z = joint_limit_task(q, panda.position_lower, panda.position_upper)
    assert np.count_nonzero(z) == 2
    n = scipy.linalg.null_space(J)[:, 0]
    g = J.T @ V_C  # ‖V_C‖ > 1e-2: the large projection fully switched, z less its g part
    expected = {"none": exact_inverse(J, V_C),
                "gradient-projection": exact_inverse(J, V_C) + n * (n @ z),
                "large-projection": exact_inverse(J, V_C) + z - g * (g @ z) / (g @ g)}
    for task, q_dot in expected.items():
        system = ArmKinematics(model=panda, q_initial=q, secondary_task=task)
        context = system.CreateDefaultContext()
        system.GetInputPort("V_C").FixValue(context, V_C)
        found = system.GetOutputPort("joint_velocities").Eval(context)
        np.testing.assert_allclose(found, q_dot, atol=1e-9)


# Configuration.





@pytest.mark.parametrize(("arm", "field"), [
    ({"secondary_task": "bogus"}, "arm.secondary_task"),
    *[({"joint_limit_activation": v}, "arm.joint_limit_activation")
      for v in (0.0, 0.5, -0.1, math.inf, math.nan)],
    *[({"joint_limit_smoothing": v}, "arm.joint_limit_smoothing")
      for v in (0.0, 1.01, -1.0, math.nan)],
    *[({"secondary_task_gain": v}, "arm.secondary_task_gain")
      for v in (0.0, -2.0, math.inf, math.nan)],
    *[({"large_projection_switch": v}, "arm.large_projection_switch")
      for v in ([1e-2, 1e-3], [1e-3, 1e-3], [-1e-3, 1e-2], [0.0, math.inf], [0.0, math.nan],
                [1e-3], [1e-3, 1e-2, 1e-1])],
])
def test_invalid_secondary_task_fields_are_named(arm, field):
    assert field in config_error(model="panda", **arm)


@pytest.mark.parametrize("task", ["gradient-projection", "large-projection"])
def test_a_secondary_task_on_a_six_joint_arm_is_refused(task):
    message = config_error(secondary_task=task)  # the default PUMA 560
    assert "arm.secondary_task" in message and "6 joints" in message
    assert "null space" in message


def test_a_secondary_task_under_differential_ik_is_refused():
    message = config_error(model="panda", mapping="dik", secondary_task="gradient-projection")
    assert "arm.secondary_task" in message and "differential IK" in message


def test_the_defaults_are_off_and_valid():
    config = ArmConfig(model="panda")
    assert config.secondary_task == "none"
    config.validate(7)
    ArmConfig().validate(6)  # "none" is fine on the PUMA


# Closed loops, in the arm study's scene, the Panda's goal at Franka's "ready" posture. PBVS
# turns the camera 120° about its optical axis; the start puts the Panda's joint 7 at 146.5°,
# beyond its safe band (≤ 132.8°).

TIGHT = {"accuracy": 1e-10}
READY_DEG = [0.0, -45.0, 0.0, -135.0, 0.0, 90.0, 45.0]


def panda_run(secondary_task: str, **overrides):
    scene = scaled_scene(Scenario(), 0.3)
    return drake_vs.run_task(
        "pbvs", "optical-axis-rotation", 120.0,
        arm={"model": "panda", "goal_joint_positions_deg": READY_DEG,
             "secondary_task": secondary_task},
        target={"points_O": scene.target.points_O},
        X_OD={"translation": scene.goal_pose().translation().tolist()},
        simulator_config=TIGHT, **overrides)


def test_gradient_projection_converges_as_the_arm_without_it():
    plain, projected = panda_run("none"), panda_run("gradient-projection")
    assert plain.metrics.termination == projected.metrics.termination == "converged"
    assert projected.metrics.time_to_convergence_s == pytest.approx(
        plain.metrics.time_to_convergence_s, abs=1e-6)
    assert projected.arm_metrics.max_tracking_error_linear_mps < 1e-9
    assert projected.arm_metrics.max_tracking_error_angular_radps < 1e-9
    # The joints took another path: joint 7 left its limit faster, at the same camera pose.
    start = np.radians(146.5)
    assert abs(plain.joint_positions[0, 6] - start) < np.radians(0.1)
    np.testing.assert_allclose(projected.joint_positions[0], plain.joint_positions[0])
    t = 0.2
    joint_7 = [np.interp(t, run.t, run.joint_positions[:, 6]) for run in (plain, projected)]
    assert joint_7[1] < joint_7[0] - np.radians(0.1)
    assert np.abs(projected.joint_positions[-1] - plain.joint_positions[-1]).max() > 1e-3


@pytest.mark.parametrize("horizon_s", [0.3, 1.5])
def test_the_camera_does_not_feel_the_null_space_motion(horizon_s):
    """At the same times the camera poses agree to integrator accuracy; the joints do not."""
    plain, projected = (panda_run(task, horizon_s=horizon_s, stop_at_convergence=False)
                        for task in ("none", "gradient-projection"))
    assert plain.metrics.termination == projected.metrics.termination == "horizon"
    assert plain.t[-1] == projected.t[-1] == pytest.approx(horizon_s, abs=1e-12)
    np.testing.assert_allclose(projected.p_WC[-1], plain.p_WC[-1], atol=1e-8)
    R = plain.R_WC[-1].T @ projected.R_WC[-1]
    assert RotationMatrix(R).ToAngleAxis().angle() < 1e-7
    # The camera did turn (by 120° (1 − e^(−λt)), λ = 1), the joints took different paths.
    turned = RotationMatrix(plain.R_WC[0].T @ plain.R_WC[-1]).ToAngleAxis().angle()
    assert turned == pytest.approx(np.radians(120.0) * (1 - math.exp(-horizon_s)), abs=1e-6)
    assert np.abs(projected.joint_positions[-1] - plain.joint_positions[-1]).max() > 1e-3


def test_large_projection_converges_and_gives_up_some_sideways_motion():
    result = panda_run("large-projection")
    assert result.metrics.termination == "converged", result.termination_message
    assert result.arm_metrics.max_tracking_error_angular_radps > 1e-3


def test_where_ibvs_takes_the_panda_to_a_limit_the_large_projection_converges():
    """IBVS from the 60° general motion (the arm study's scene and Panda goal) drives joint 2
    to its limit; with the joint-limit task in the large projection operator's room the run
    converges, every joint inside its limits throughout."""
    scene = scaled_scene(Scenario(), 0.3)
    common = {"target": {"points_O": scene.target.points_O},
              "X_OD": {"translation": scene.goal_pose().translation().tolist()}}
    plain = drake_vs.run_task("ibvs", "general-motion", 60.0, arm={"model": "panda"}, **common)
    assert plain.metrics.termination == "joint_limit"
    assert plain.termination_message.startswith("joint2 reached its limit")
    rescued = drake_vs.run_task("ibvs", "general-motion", 60.0,
                                arm={"model": "panda", "secondary_task": "large-projection"},
                                **common)
    assert rescued.metrics.termination == "converged", rescued.termination_message
    assert not rescued.arm_metrics.joint_limit_reached
    assert rescued.arm_metrics.min_joint_limit_margin > 0.0
