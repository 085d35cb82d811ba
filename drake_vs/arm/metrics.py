"""Metrics of an arm run, as pure functions of the logged joint trajectories.

``q`` and ``q_dot`` are (n, J): one row per logged step, one column per joint.
"""

from __future__ import annotations

import dataclasses as dc

import numpy as np

from drake_vs.arm.mapping import manipulability


@dc.dataclass
class ArmMetrics:
    """How the arm moved: joint-limit margins, manipulability, joint path, tracking."""

    # min over time and joints of the distance to the nearer limit / the joint's range
    # (0.5 at mid-range, 0 at a limit, negative beyond), and the joint where it occurs.
    min_joint_limit_margin: float
    limiting_joint: int
    joint_limit_reached: bool  # that margin fell below ArmConfig.limit_reached_margin
    # First time a joint reached its limit, located between steps; None if never.
    joint_limit_time_s: float | None
    min_manipulability: float  # Yoshikawa's √det(J Jᵀ), min over time
    joint_path_length_rad: float  # Σ ‖Δq‖ over the steps
    # Max over time of |q̇ᵢ| / its velocity limit (> 1: faster than the limit allows).
    max_joint_speed_fraction: float
    # Max over time of ‖J q̇ − V_C‖: how far the camera's twist fell from the law's command
    # (0 when the mapping is exact), its linear (m/s) and angular (rad/s) parts.
    max_tracking_error_linear_mps: float
    max_tracking_error_angular_radps: float
    # With dynamics (ArmConfig.dynamics; None without): the fraction of the run's time in
    # which some joint's requested torque exceeded its limit (so it was clamped), the
    # largest excess, N·m, and the largest |requested τᵢ| / τ_max,i; the largest |q̈ᵢ|, rad/s².
    torque_saturated_fraction: float | None = None
    max_torque_over_limit_Nm: float | None = None
    max_torque_fraction: float | None = None
    max_joint_acceleration_radps2: float | None = None
    # The largest ‖J q̇ − V_C‖ once the velocity loop's start has settled (t ≥ 5 / K_v; from
    # the start without dynamics), as a fraction of the run's largest ‖V_C‖: how far the
    # camera lost track of the law's command (0: it followed it).
    max_settled_tracking_error_fraction: float | None = None

    def as_dict(self) -> dict:
        return dc.asdict(self)


def joint_limit_margins(q: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """(n, J): min(q − lower, upper − q) / (upper − lower) per sample and joint."""
    return np.minimum(q - lower, upper - q) / (upper - lower)


def joint_path_length(q: np.ndarray) -> float:
    """Σ ‖q(k+1) − q(k)‖ over the logged steps, rad."""
    return float(np.sum(np.linalg.norm(np.diff(q, axis=0), axis=1)))


def tracking_errors(jacobians: np.ndarray, q_dot: np.ndarray, V_C: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray]:
    """(n,), (n,): ‖(J q̇ − V_C)_v‖ and ‖(J q̇ − V_C)_ω‖ per sample."""
    error = np.einsum("kij,kj->ki", jacobians, q_dot) - V_C
    return np.linalg.norm(error[:, :3], axis=1), np.linalg.norm(error[:, 3:], axis=1)


def min_manipulability(jacobians: np.ndarray) -> float:
    return float(min(manipulability(J) for J in jacobians))


def max_speed_fraction(q_dot: np.ndarray, velocity_limit: np.ndarray) -> float:
    return float(np.max(np.abs(q_dot) / velocity_limit))


def saturated_time_fraction(t: np.ndarray, requested: np.ndarray, limit: np.ndarray) -> float:
    """The fraction of [t₀, t_end] in which some abs(requested τᵢ) > τ_max,i, each step counted
    by the state at its end (the logged sample), over the steps taken."""
    if len(t) < 2 or t[-1] <= t[0]:
        return 0.0
    over = np.any(np.abs(requested[1:]) > limit, axis=1)
    return float(np.sum(np.diff(t)[over]) / (t[-1] - t[0]))


def torque_over_limit(requested: np.ndarray, limit: np.ndarray) -> tuple[float, float]:
    """(N·m, 1): the largest abs(τᵢ) − τ_max,i (0 if none exceeds) and max abs(τᵢ) / τ_max,i."""
    excess = np.abs(requested) - limit
    return float(max(0.0, np.max(excess))), float(np.max(np.abs(requested) / limit))


def settled_tracking_error_fraction(t: np.ndarray, errors: np.ndarray, V_C: np.ndarray,
                                    settle_s: float) -> float:
    """max over t ≥ settle_s of ‖J q̇ − V_C‖ (``errors``, per sample) / max over t of ‖V_C‖."""
    largest = float(np.max(np.linalg.norm(V_C, axis=1)))
    settled = t >= t[0] + settle_s
    if largest == 0.0 or not settled.any():
        return 0.0
    return float(np.max(errors[settled]) / largest)
