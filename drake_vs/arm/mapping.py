"""From the law's camera twist V_C to joint velocities q̇: the mathematics, on numpy arrays.

- Damped least squares (Wampler 1986; Nakamura and Hanafusa 1986) with the singular-value
  dependent damping of Maciejewski and Klein (1988) / Chiaverini (1997):
  q̇ = Σᵢ σᵢ / (σᵢ² + μ²) (uᵢᵀ V_C) vᵢ over the SVD J = Σᵢ σᵢ uᵢ vᵢᵀ, with
  μ² = μ_max² (1 − (σ_min/σ₀)²) when σ_min < σ₀ and μ = 0 otherwise. Far from singularities
  it is the exact inverse, so the camera follows V_C.
- Drake's ``DoDifferentialInverseKinematics``: the largest α ∈ [0, 1] and q̇ with J q̇ = α V_C
  under joint position limits (q + q̇ Δt within them) and velocity limits.
"""

from __future__ import annotations

import numpy as np
from pydrake.multibody.inverse_kinematics import (
    DifferentialInverseKinematicsParameters,
    DifferentialInverseKinematicsStatus,
    DoDifferentialInverseKinematics,
)

from drake_vs.geometry import DegenerateGeometryError


def manipulability(J: np.ndarray) -> float:
    """Yoshikawa's manipulability √det(J Jᵀ), as the product of J's singular values (exact
    near a singularity, where the determinant loses its digits)."""
    return float(np.prod(np.linalg.svd(J, compute_uv=False)))


def adaptive_damping(sigma_min: float, threshold: float, max_damping: float) -> float:
    """μ: zero while σ_min ≥ σ₀, rising to μ_max as σ_min → 0 (module docstring)."""
    if sigma_min >= threshold or max_damping == 0.0:
        return 0.0
    return max_damping * float(np.sqrt(1.0 - (sigma_min / threshold) ** 2))


def damped_least_squares(J: np.ndarray, V_C: np.ndarray, *, max_damping: float,
                         threshold: float, singular_tolerance: float = 1e-9,
                         svd: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
                         ) -> np.ndarray:
    """q̇ from V_C by damped least squares with adaptive damping (module docstring).

    ``svd``: J's thin SVD (U, σ, Vᵀ), when the caller has it already.

    Raises:
        DegenerateGeometryError: ("singular") when there is no damping and σ_min of J is
            below ``singular_tolerance``: the exact inverse is undefined.
    """
    U, sigma, Vt = svd if svd is not None else np.linalg.svd(J, full_matrices=False)
    sigma_min = float(sigma[-1])
    damping = adaptive_damping(sigma_min, threshold, max_damping)
    if damping == 0.0 and sigma_min < singular_tolerance:
        raise DegenerateGeometryError(
            f"the arm's Jacobian is singular (smallest singular value {sigma_min:.3g}) and "
            "the mapping has no damping", reason="singular")
    gains = sigma / (sigma**2 + damping**2)
    return Vt.T @ (gains * (U.T @ V_C))


def dik_parameters(*, lower: np.ndarray, upper: np.ndarray, velocity_limit: np.ndarray,
                   time_step_s: float) -> DifferentialInverseKinematicsParameters:
    """Drake's differential-IK parameters with the arm's position and velocity limits."""
    n = len(lower)
    parameters = DifferentialInverseKinematicsParameters(num_positions=n, num_velocities=n)
    parameters.set_time_step(time_step_s)
    parameters.set_joint_position_limits((lower, upper))
    parameters.set_joint_velocity_limits((-velocity_limit, velocity_limit))
    parameters.set_joint_centering_gain(np.zeros((n, n)))
    return parameters


def differential_ik(q: np.ndarray, J: np.ndarray, V_C: np.ndarray,
                    parameters: DifferentialInverseKinematicsParameters) -> np.ndarray:
    """q̇ from Drake's DoDifferentialInverseKinematics: J q̇ = α V_C within the limits.

    Raises:
        DegenerateGeometryError: ("joint_limit") when the program has no solution.
    """
    # The integrator's trial stages may sit a hair beyond a limit, where the program's
    # position constraint has no solution: pose it at the nearest configuration inside.
    lower, upper = parameters.get_joint_position_limits()
    result = DoDifferentialInverseKinematics(np.clip(q, lower, upper), np.zeros(len(q)), V_C,
                                             J, parameters)
    if (result.status == DifferentialInverseKinematicsStatus.kNoSolutionFound
            or result.joint_velocities is None):
        raise DegenerateGeometryError(
            "differential IK found no joint velocity within the joint limits",
            reason="joint_limit")
    return np.asarray(result.joint_velocities, dtype=float).reshape(-1)
