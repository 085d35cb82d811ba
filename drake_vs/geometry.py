"""Rigid-body and camera geometry on plain numpy arrays (docs/conventions.md).

No pydrake systems here: these functions are the mathematics that the systems in
``drake_vs`` wrap, and the tests check them directly.

Conventions (docs/conventions.md): the camera frame has +z along the optical axis, +x right,
+y down; a twist ``V_C = [v; ω]`` is the spatial velocity of the camera C in W, expressed in
C.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# The termination reasons (docs/metrics.md) that degenerate geometry, a law or the arm may
# state by raising DegenerateGeometryError; the others (converged, horizon, a feature that
# left the image or was lost, unreachable) only the run's own checks state.
DEGENERATE_REASONS = ("point_behind_camera", "singular", "estimator_failed", "diverged",
                      "joint_limit", "law_error")


class DegenerateGeometryError(ValueError):
    """A configuration where a law or a projection is undefined.

    ``reason`` is one of the termination reasons (docs/metrics.md) in DEGENERATE_REASONS
    (``"point_behind_camera"``, ``"singular"``, ``"estimator_failed"``, …), so that a
    simulation can end with it instead of a traceback. Any other reason (a law from outside
    the package that claims ``"converged"``, say) becomes ``"law_error"``, saying so.
    """

    def __init__(self, message: str, *, reason: str) -> None:
        if reason not in DEGENERATE_REASONS:
            message = (f"a law stated the termination reason {reason!r}, which only the run "
                       f"itself states (a law may state: {', '.join(DEGENERATE_REASONS)}): "
                       f"{message}")
            reason = "law_error"
        super().__init__(message)
        self.reason = reason


def skew(w: np.ndarray) -> np.ndarray:
    """The cross-product matrix [w]×, so that skew(w) @ a == np.cross(w, a)."""
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def quaternion_from_rotation(R: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) with w >= 0 of a rotation matrix (Shepperd's method)."""
    return np.array(_quaternion_tuple(R))


def _quaternion_tuple(R: np.ndarray) -> tuple[float, float, float, float]:
    # Shepperd's method on Python floats (numpy scalars are several times slower here).
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = R.tolist()
    trace = r00 + r11 + r22
    if trace >= max(r00, r11, r22):
        s = 2.0 * math.sqrt(max(1.0 + trace, 0.0))
        q = (0.25 * s, (r21 - r12) / s, (r02 - r20) / s, (r10 - r01) / s)
    elif r00 >= r11 and r00 >= r22:
        s = 2.0 * math.sqrt(max(1.0 + r00 - r11 - r22, 0.0))
        q = ((r21 - r12) / s, 0.25 * s, (r01 + r10) / s, (r02 + r20) / s)
    elif r11 >= r22:
        s = 2.0 * math.sqrt(max(1.0 + r11 - r00 - r22, 0.0))
        q = ((r02 - r20) / s, (r01 + r10) / s, 0.25 * s, (r12 + r21) / s)
    else:
        s = 2.0 * math.sqrt(max(1.0 + r22 - r00 - r11, 0.0))
        q = ((r10 - r01) / s, (r02 + r20) / s, (r12 + r21) / s, 0.25 * s)
    w, x, y, z = q
    norm = math.sqrt(w * w + x * x + y * y + z * z)
    sign = 1.0 / norm if w >= 0.0 else -1.0 / norm
    return w * sign, x * sign, y * sign, z * sign


def theta_u(R: np.ndarray) -> np.ndarray:
    """The axis–angle vector θu of a rotation matrix, θ in [0, π] (docs/conventions.md).

    Computed through the unit quaternion (w, n·sin(θ/2)), which stays well conditioned both
    near θ = 0 and near θ = π. At exactly θ = π the sign of u is arbitrary (both are valid).
    """
    w, x, y, z = _quaternion_tuple(R)
    n = math.sqrt(x * x + y * y + z * z)
    # θ = 2 atan2(n, w); θu = (θ / n) (x, y, z), whose limit as n -> 0 is 2 / w.
    scale = 2.0 * math.atan2(n, w) / n if n > 1e-12 else 2.0 / w
    return np.array([scale * x, scale * y, scale * z])


def rotation_from_quaternion(q: np.ndarray) -> np.ndarray:
    """Rotation matrix of a quaternion (w, x, y, z), normalised first (any non-zero norm)."""
    w, x, y, z = q.tolist()
    scale = 1.0 / math.sqrt(w * w + x * x + y * y + z * z)
    return rotation_of_unit_quaternion(w * scale, x * scale, y * scale, z * scale)


@njit(cache=True)
def rotation_of_unit_quaternion(w: float, x: float, y: float, z: float) -> np.ndarray:
    """The rotation matrix of a unit quaternion (w, x, y, z) (compiled; for kernels)."""
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def rotations_from_quaternions(q: np.ndarray) -> np.ndarray:
    """Rotation matrices (n, 3, 3) of quaternions given as rows (n, 4), each normalised."""
    w, x, y, z = (q / np.linalg.norm(q, axis=1, keepdims=True)).T
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        axis=1,
    )


@njit(cache=True)
def quaternion_rate(q: np.ndarray, w_C: np.ndarray) -> np.ndarray:
    """q̇ = ½ q ⊗ (0, ω) for a body-frame angular velocity ω (Ṙ_WC = R_WC [ω]×) (compiled)."""
    qw, qx, qy, qz = q[0], q[1], q[2], q[3]
    wx, wy, wz = w_C[0], w_C[1], w_C[2]
    return 0.5 * np.array([
        -qx * wx - qy * wy - qz * wz,
        qw * wx + qy * wz - qz * wy,
        qw * wy - qx * wz + qz * wx,
        qw * wz + qx * wy - qy * wx,
    ])


def interaction_matrix(x: float, y: float, Z: float) -> np.ndarray:
    """The 2×6 point interaction matrix L(x, y, Z) (docs/conventions.md; paper eq. 4).

    d(x, y)/dt = L · V_C for a point fixed in W, with normalised image coordinates (x, y)
    and depth Z in the camera frame.
    """
    return np.array(
        [
            [-1.0 / Z, 0.0, x / Z, x * y, -(1.0 + x * x), y],
            [0.0, -1.0 / Z, y / Z, 1.0 + y * y, -x * y, -x],
        ]
    )


def normalised_image_points(p_CP: np.ndarray) -> np.ndarray:
    """Pinhole projection x = X/Z, y = Y/Z of points p_CP (N×3) → (N×2) (docs/conventions.md)."""
    return p_CP[:, :2] / p_CP[:, 2:3]


@njit(cache=True)
def normalised_pixels(image_points: np.ndarray, focal: float, c_u: float, c_v: float
                      ) -> np.ndarray | None:
    """Normalised image points (N×2) of pixels [u₁, v₁, …] (2N,): x = (u − c_u) / f,
    y = (v − c_v) / f (docs/conventions.md), or None when one is not finite (compiled)."""
    count = len(image_points) // 2
    xy = np.empty((count, 2))
    for i in range(count):
        u, v = image_points[2 * i], image_points[2 * i + 1]
        if not (np.isfinite(u) and np.isfinite(v)):
            return None
        xy[i, 0], xy[i, 1] = (u - c_u) * (1.0 / focal), (v - c_v) * (1.0 / focal)
    return xy


def transform_points(R_AB: np.ndarray, p_AB: np.ndarray, p_BP: np.ndarray) -> np.ndarray:
    """p_AP = R_AB p_BP + p_AB for N points given as rows (N×3)."""
    return p_BP @ R_AB.T + p_AB


def stacked_interaction_matrix(xy: np.ndarray, Z: np.ndarray) -> np.ndarray:
    """L (2N×6) of N points (xy N×2 normalised, depths Z (N,)), rows [L₁; L₂; …]."""
    return compiled_interaction_matrix(np.ascontiguousarray(xy, dtype=float),
                                       np.ascontiguousarray(Z, dtype=float))


@njit(cache=True)
def compiled_interaction_matrix(xy: np.ndarray, Z: np.ndarray) -> np.ndarray:
    """stacked_interaction_matrix of C-contiguous float arrays (compiled; for kernels)."""
    L = np.empty((2 * len(xy), 6))
    for i in range(len(xy)):
        x, y, inverse_Z = xy[i, 0], xy[i, 1], 1.0 / Z[i]
        L[2 * i, 0], L[2 * i, 1], L[2 * i, 2] = -inverse_Z, 0.0, x * inverse_Z
        L[2 * i, 3], L[2 * i, 4], L[2 * i, 5] = x * y, -(1.0 + x * x), y
        L[2 * i + 1, 0], L[2 * i + 1, 1], L[2 * i + 1, 2] = 0.0, -inverse_Z, y * inverse_Z
        L[2 * i + 1, 3], L[2 * i + 1, 4], L[2 * i + 1, 5] = 1.0 + y * y, -x * y, -x
    return L


# Relative singular value below which a Jacobian is rank-deficient (a singular configuration).
SINGULAR_TOLERANCE = 1e-9


def pseudo_inverse(A: np.ndarray) -> tuple[np.ndarray, int]:
    """(A⁺, rank A): the Moore–Penrose pseudo-inverse by SVD, defined at rank loss.

    Singular values below SINGULAR_TOLERANCE × the largest count as zero and are dropped, so
    A⁺ stays finite when A loses rank; the rank tells the caller that it did.
    """
    U, sigma, Vt = np.linalg.svd(A, full_matrices=False)
    keep = sigma > SINGULAR_TOLERANCE * sigma[0] if sigma[0] > 0.0 else np.zeros(len(sigma), bool)
    inverse_sigma = np.zeros_like(sigma)
    inverse_sigma[keep] = 1.0 / sigma[keep]
    return (Vt.T * inverse_sigma) @ U.T, int(np.count_nonzero(keep))


def solve_least_squares(A: np.ndarray, b: np.ndarray, *, what: str) -> np.ndarray:
    """x = A⁺ b for an m×n Jacobian that a law needs at full column rank n (by SVD).

    Raises:
        DegenerateGeometryError: (``singular``) naming ``what`` when A is not finite or has
            rank below n: the run then ends as ``singular`` instead of integrating NaNs.
    """
    rank, x = compiled_least_squares(np.ascontiguousarray(A, dtype=float),
                                   np.ascontiguousarray(b, dtype=float))
    return full_rank_solution(rank, x, what=what)


def full_rank_solution(rank: int, x: np.ndarray, *, what: str) -> np.ndarray:
    """x, the solution that a compiled least squares (``compiled_least_squares``) found for a
    Jacobian of len(x) columns at ``rank``; raises as ``solve_least_squares`` does."""
    if rank < 0:
        raise DegenerateGeometryError(f"{what} is not finite", reason="singular")
    if rank < len(x):
        raise DegenerateGeometryError(f"{what} lost rank ({rank} < {len(x)})",
                                      reason="singular")
    return x


@njit(cache=True)
def compiled_least_squares(A: np.ndarray, b: np.ndarray) -> tuple[int, np.ndarray]:
    """(rank of A, or −1 when A is not finite; A⁺ b when the rank is full) (compiled)."""
    if not np.all(np.isfinite(A)):
        return -1, np.zeros(A.shape[1])
    U, sigma, Vt = np.linalg.svd(A, full_matrices=False)
    if len(sigma) < A.shape[1] or not sigma[-1] > SINGULAR_TOLERANCE * sigma[0]:
        return int(np.count_nonzero(sigma > SINGULAR_TOLERANCE * sigma[0])), np.zeros(A.shape[1])
    return A.shape[1], Vt.T @ ((U.T @ b) / sigma)
