"""Fiore's pose refined on the reprojection error (docs/estimators.md): what OpenCV's
``solvePnPRefineLM`` and ViSP's virtual-visual-servoing pose do.

Fiore's linear solution minimises an algebraic error, which weights the points unequally
under pixel noise. Starting from it, Levenberg–Marquardt minimises the sum of squared pixel
residuals r = π(R_CO p_OPᵢ + p_CO) − uvᵢ over the pose, with the rotation updated on the
left, R ← exp([δθ]×) R, so that ∂(R p)/∂δθ = −[R p]×, and ∂p_C/∂p_CO = I. On exact data
the residual is zero from the start and the refinement returns Fiore's pose.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from pydrake.math import RigidTransform, RotationMatrix

from drake_vs.config.camera import PinholeCamera
from drake_vs.estimation.fiore import (
    FioreModel,
    FiorePoseEstimator,
    _image_rays,
    check_image_points,
    target_has_a_model,
)
from drake_vs.geometry import DegenerateGeometryError
from drake_vs.registry import EstimatorInfo

# Levenberg–Marquardt: at most this many iterations, stopping when a step changes the pose
# by less than STEP_TOLERANCE (radians and metres) or the squared error by less than
# COST_TOLERANCE relative.
MAX_ITERATIONS = 20
STEP_TOLERANCE = 1e-12
COST_TOLERANCE = 1e-15


@njit(cache=True)
def _residuals(R: np.ndarray, p: np.ndarray, p_OP: np.ndarray, uv: np.ndarray, focal: float,
               c_u: float, c_v: float) -> tuple[np.ndarray, np.ndarray, bool]:
    """(pixel residuals (2N,), their Jacobian (2N×6) in (δθ, δp), all points in front)."""
    count = len(p_OP)
    r, J = np.empty(2 * count), np.empty((2 * count, 6))
    in_front = True
    for i in range(count):
        a = R @ p_OP[i]
        X, Y, Z = a[0] + p[0], a[1] + p[1], a[2] + p[2]
        if not Z > 0.0:
            in_front = False
            Z = 1e-12
        r[2 * i] = focal * X / Z + c_u - uv[i, 0]
        r[2 * i + 1] = focal * Y / Z + c_v - uv[i, 1]
        # ∂uv/∂p_C, then ∂p_C/∂δθ = −[a]× and ∂p_C/∂δp = I.
        du = np.array([focal / Z, 0.0, -focal * X / (Z * Z)])
        dv = np.array([0.0, focal / Z, -focal * Y / (Z * Z)])
        minus_a_cross = np.array([[0.0, a[2], -a[1]], [-a[2], 0.0, a[0]], [a[1], -a[0], 0.0]])
        J[2 * i, :3], J[2 * i, 3:] = du @ minus_a_cross, du
        J[2 * i + 1, :3], J[2 * i + 1, 3:] = dv @ minus_a_cross, dv
    return r, J, in_front


@njit(cache=True)
def _rotation_of_vector(w: np.ndarray) -> np.ndarray:
    """exp([w]×), Rodrigues' formula (its series near w = 0)."""
    angle = np.sqrt(w @ w)
    K = np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])
    if angle < 1e-8:
        return np.eye(3) + K + 0.5 * (K @ K)
    return (np.eye(3) + (np.sin(angle) / angle) * K
            + ((1.0 - np.cos(angle)) / (angle * angle)) * (K @ K))


@njit(cache=True)
def _refine(R: np.ndarray, p: np.ndarray, p_OP: np.ndarray, uv: np.ndarray, focal: float,
            c_u: float, c_v: float) -> tuple[np.ndarray, np.ndarray, int]:
    """(R_CO, p_CO, iterations) minimising the squared pixel residuals from (R, p) by
    Levenberg–Marquardt (compiled); −1 iterations when a point is behind the camera at the
    start."""
    r, J, in_front = _residuals(R, p, p_OP, uv, focal, c_u, c_v)
    if not in_front:
        return R, p, -1
    cost = r @ r
    damping = 1e-3
    for iteration in range(MAX_ITERATIONS):
        if cost == 0.0:
            return R, p, iteration
        JtJ, Jtr = J.T @ J, J.T @ r
        while True:
            A = JtJ.copy()
            for k in range(6):
                A[k, k] += damping * max(JtJ[k, k], 1e-12)
            step = -np.linalg.solve(A, Jtr)
            R_new = _rotation_of_vector(step[:3]) @ R
            p_new = p + step[3:]
            r_new, J_new, in_front = _residuals(R_new, p_new, p_OP, uv, focal, c_u, c_v)
            cost_new = r_new @ r_new
            if in_front and cost_new <= cost:
                break
            damping *= 10.0
            if damping > 1e12:
                return R, p, iteration
        R, p, r, J = R_new, p_new, r_new, J_new
        decrease = cost - cost_new
        cost = cost_new
        damping = max(damping * 0.1, 1e-12)
        if np.sqrt(step @ step) < STEP_TOLERANCE or decrease <= COST_TOLERANCE * cost:
            return R, p, iteration + 1
    return R, p, MAX_ITERATIONS


def refined_pose(p_OP: np.ndarray, uv: np.ndarray, camera: PinholeCamera,
                 model: FioreModel | None = None) -> tuple[np.ndarray, np.ndarray]:
    """R_CO (3×3) and p_CO (3,) from pixels uv (N×2) of model points p_OP (N×3): Fiore's
    solution refined on the reprojection error (docs/estimators.md).

    Raises:
        DegenerateGeometryError: as Fiore's method (``singular``, ``estimator_failed``),
            or for a non-finite pixel.
    """
    p_OP = np.ascontiguousarray(p_OP, dtype=float)
    model = model if model is not None else FioreModel(p_OP)
    image_points = np.ascontiguousarray(uv, dtype=float).reshape(-1)
    intrinsics = camera.pinhole_parameters()
    rays = _image_rays(image_points, *intrinsics)
    if rays is None:
        check_image_points(image_points, len(p_OP))  # raises, naming the point
    R0, p0 = model.pose(rays)
    R, p, iterations = _refine(np.ascontiguousarray(R0), p0, p_OP,
                               image_points.reshape(-1, 2), *intrinsics)
    if iterations < 0:
        raise DegenerateGeometryError(
            "refined pose: Fiore's pose puts a point behind the camera",
            reason="estimator_failed")
    return R, p


class RefinedPoseEstimator(FiorePoseEstimator):
    """Estimates X_CO by Fiore's method refined on the reprojection error (docs/estimators.md).

    Ports, arguments and errors as FiorePoseEstimator's (its ``camera``: the assumed
    intrinsics, which map the pose to pixels here).
    """

    def _calc_X_CO(self, context, output) -> None:
        R_CO, p_CO = refined_pose(self._model.p_OP, self._image_points.Eval(context),
                                  self._camera, self._model)
        output.set_value(RigidTransform(RotationMatrix(R_CO), p_CO))


RefinedPoseEstimator.estimator_info = EstimatorInfo(
    summary="Fiore's pose refined on the reprojection error (docs/estimators.md)",
    gives="X_CO",
    make=lambda scenario, s_star: RefinedPoseEstimator(camera=scenario.assumed_camera(),
                                                       target=scenario.target),
    check_target=target_has_a_model)
