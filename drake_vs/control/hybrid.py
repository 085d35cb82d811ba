"""The paper's hybrid law (SPEC §3 law 3; Sec. V, eq. 12–15): no 3-D model, a homography.

From the decomposition H = R_CD + (p_CD/d*) n_Dᵀ the law steers the camera centre straight to
the goal, v = λ d̂* (p_CD/d*) (eq. 13, so an error in d̂* only scales the speed), turns about
the optical axis by ω_z = λ θu_z(R_CD) (eq. 14), and moves one plane point's image straight to
the principal point with (ω_x, ω_y) as in law 2 (eq. 15), its depth from eq. 12:
1/Z = nᵀm / (d̂* (1 + nᵀ p_CD/d*)), n = R_CD n_D. With exact data and d̂* = d* it is the
shortest-path law.
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from drake_vs.camera import Target
from drake_vs.control.pose_based import check_gain
from drake_vs.control.shortest_path import MIN_ORIGIN_DEPTH_M, rotation_for_image_point
from drake_vs.estimation.homography import HomographyDecomposition, HomographyEstimate
from drake_vs.geometry import DegenerateGeometryError, theta_u

# The default control point: the plane point seen at the principal point in the goal view.
PRINCIPAL_RAY = np.array([0.0, 0.0, 1.0])


def hybrid_velocity(
    H: np.ndarray,
    decomposition: HomographyDecomposition,
    *,
    gain: float,
    goal_distance_estimate_m: float,
    control_ray_D: np.ndarray = PRINCIPAL_RAY,
) -> np.ndarray:
    """V_C of the hybrid law (paper eq. 13–15, SPEC §3 law 3).

    Args:
        H: the Euclidean homography, m_C ∝ H m_D.
        decomposition: (R_CD, p_CD/d*, n_D) of H.
        gain: λ, 1/s.
        goal_distance_estimate_m: d̂*, the estimated distance of the plane from the goal.
        control_ray_D: the control point's ray (x*, y*, 1) in the goal view.

    Raises:
        DegenerateGeometryError: (``singular``) when the control point's depth is undefined
            (its ray parallel to the plane, or the plane through the camera centre).
    """
    R_CD, t_CD, n_D = decomposition.R_CD, decomposition.t_CD, decomposition.n_D
    v = gain * goal_distance_estimate_m * t_CD
    w_z = gain * float(theta_u(R_CD)[2])
    m_x, m_y, m_z = (H @ control_ray_D).tolist()
    if not abs(m_z) > 1e-12:
        raise DegenerateGeometryError("hybrid law: the control point lies in the image plane",
                                      reason="singular")
    x, y = m_x / m_z, m_y / m_z
    n_x, n_y, n_z = (R_CD @ n_D).tolist()
    denominator = goal_distance_estimate_m * (1.0 + n_x * t_CD[0] + n_y * t_CD[1]
                                              + n_z * t_CD[2])
    inverse_depth = (n_x * x + n_y * y + n_z) / denominator
    if not abs(inverse_depth) * MIN_ORIGIN_DEPTH_M < 1.0 or not math.isfinite(inverse_depth):
        raise DegenerateGeometryError("hybrid law: the control point's depth is undefined",
                                      reason="singular")
    w_x, w_y = rotation_for_image_point(x, y, 1.0 / inverse_depth, v, w_z, gain)
    return np.array([*v.tolist(), w_x, w_y, w_z])


def plane_distance_from_goal(X_OD: RigidTransform, target: Target) -> float:
    """d*: the distance from the goal camera centre to the plane of the target's coplanar
    points (the oracle value of d̂*)."""
    p_DP = X_OD.inverse().multiply(target.p_OP[target.plane_points()].T).T
    centroid = p_DP.mean(axis=0)
    _, _, Vt = np.linalg.svd(p_DP - centroid)
    return float(abs(Vt[-1] @ centroid))


class HybridController(LeafSystem):
    """The hybrid law: ``homography`` → ``V_C`` (SPEC §3 law 3).

    Ports:
        input  ``homography``: abstract HomographyEstimate, from a HomographyEstimator.
        output ``V_C``: vector 6, the camera twist [v (m/s); ω (rad/s)] in C.

    Args:
        X_OD: the goal pose; with ``target``, it gives the default d̂* (the true d*).
        gain: λ in 1/s.
        target: the target, whose coplanar points define the plane (default: SPEC §2's).
        goal_distance_estimate_m: d̂*, metres; None for the true d*.
    """

    def __init__(
        self,
        *,
        X_OD: RigidTransform,
        gain: float = 1.0,
        target: Target | None = None,
        goal_distance_estimate_m: float | None = None,
    ) -> None:
        super().__init__()
        self._gain = check_gain(gain)
        if goal_distance_estimate_m is None:
            goal_distance_estimate_m = plane_distance_from_goal(X_OD, target or Target())
        if not (math.isfinite(goal_distance_estimate_m) and goal_distance_estimate_m > 0):
            raise ValueError("goal_distance_estimate_m must be a finite positive distance, "
                             f"got {goal_distance_estimate_m}")
        self._goal_distance = float(goal_distance_estimate_m)
        self._homography = self.DeclareAbstractInputPort(
            "homography",
            AbstractValue.Make(HomographyEstimate(np.eye(3), HomographyDecomposition(
                np.eye(3), np.zeros(3), PRINCIPAL_RAY))),
        )
        self.DeclareVectorOutputPort("V_C", 6, self._calc_V_C,
                                     prerequisites_of_calc={self._homography.ticket()})

    @property
    def goal_distance_estimate_m(self) -> float:
        return self._goal_distance

    def _calc_V_C(self, context, output) -> None:
        estimate = self._homography.Eval(context)
        output.SetFromVector(hybrid_velocity(
            estimate.H, estimate.decomposition, gain=self._gain,
            goal_distance_estimate_m=self._goal_distance,
        ))
