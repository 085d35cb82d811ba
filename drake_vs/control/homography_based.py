"""The shared shape of the laws that act on a homography estimate (no 3-D model)."""

from __future__ import annotations

import math

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from drake_vs.config.camera import Target
from drake_vs.control.pose_based import check_gain
from drake_vs.estimation.homography import HomographyDecomposition, HomographyEstimate

# The plane point seen at the principal point in the goal view: its ray (0, 0, 1).
PRINCIPAL_RAY = np.array([0.0, 0.0, 1.0])


def plane_distance_from_goal(X_OD: RigidTransform, target: Target) -> float:
    """d*: the distance from the goal camera centre to the plane of the target's coplanar
    points (the oracle value of d̂*)."""
    p_DP = X_OD.inverse().multiply(target.p_OP[target.plane_points()].T).T
    centroid = p_DP.mean(axis=0)
    _, _, Vt = np.linalg.svd(p_DP - centroid)
    return float(abs(Vt[-1] @ centroid))


class HomographyBasedController(LeafSystem):
    """A controller with input ``homography`` and outputs ``V_C`` and ``error``; subclasses
    give the law.

    Ports:

    - input ``homography``: abstract HomographyEstimate, from a HomographyEstimator.
    - output ``V_C``: vector 6, the camera twist [v (m/s); ω (rad/s)] in C.
    - output ``error``: vector ``error_size()`` (6 unless a law says otherwise), the law's
      task error e, zero at the goal (docs/laws/index.md). Declared when the subclass gives
      ``error``; computed only when evaluated, apart from ``V_C``.

    Args:
        X_OD: the goal pose; with ``target`` it gives the default d̂* (the true d*).
        gain: λ in 1/s.
        target: the target, whose coplanar points define the plane (default: the standard
            target).
        goal_distance_estimate_m: d̂*, metres; None for the true d*.
    """

    def __init__(self, *, X_OD: RigidTransform, gain: float = 1.0,
                 target: Target | None = None,
                 goal_distance_estimate_m: float | None = None) -> None:
        super().__init__()
        self.gain = check_gain(gain)
        if goal_distance_estimate_m is None:
            goal_distance_estimate_m = plane_distance_from_goal(X_OD, target or Target())
        if not (math.isfinite(goal_distance_estimate_m) and goal_distance_estimate_m > 0):
            raise ValueError("goal_distance_estimate_m must be a finite positive distance, "
                             f"got {goal_distance_estimate_m}")
        self.goal_distance_estimate_m = float(goal_distance_estimate_m)
        self._homography = self.DeclareAbstractInputPort(
            "homography",
            AbstractValue.Make(HomographyEstimate(np.eye(3), HomographyDecomposition(
                np.eye(3), np.zeros(3), PRINCIPAL_RAY))),
        )
        self.DeclareVectorOutputPort("V_C", 6, self._calc_V_C,
                                     prerequisites_of_calc={self._homography.ticket()})
        if type(self).error is not HomographyBasedController.error:
            self.DeclareVectorOutputPort("error", self.error_size(), self._calc_error,
                                         prerequisites_of_calc={self._homography.ticket()})

    def _calc_V_C(self, context, output) -> None:
        output.SetFromVector(self.velocity(self._homography.Eval(context)))

    def _calc_error(self, context, output) -> None:
        output.SetFromVector(self.error(self._homography.Eval(context)))

    def velocity(self, estimate: HomographyEstimate) -> np.ndarray:
        """The law's twist V_C for one homography estimate."""
        raise NotImplementedError

    def error_size(self) -> int:
        """The size of the law's error e."""
        return 6

    def error(self, estimate: HomographyEstimate) -> np.ndarray:
        """The law's task error e (``error_size()``,) for one homography estimate."""
        raise NotImplementedError
