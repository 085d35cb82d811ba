"""Position-based visual servoing (docs/laws/pbvs.md; paper eq. 2).

The task error is the goal's pose in the camera frame, e = (p_CD, θu(R_CD)), and the law is
V_C = λ e: linear in λ, so V_C(λ) = λ V_C(1). Along the ideal closed loop ‖p_CD‖ and θ both
fall as e^(−λt) (ṗ_CD = −v − ω × p_CD is −λ p_CD plus a part normal to p_CD, and the rotation
keeps its axis), so ‖e(t)‖ = ‖e(0)‖ e^(−λt).
"""

from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform

from drake_vs.control.pose_based import PoseBasedController
from drake_vs.geometry import theta_u
from drake_vs.registry import LawInfo


def pbvs_velocity(R_CD: np.ndarray, p_CD: np.ndarray, gain: float) -> np.ndarray:
    """V_C = λ [p_CD; θu(R_CD)] (paper eq. 2).

    Args:
        R_CD: rotation of the goal frame D in the current camera frame C (3×3).
        p_CD: position of D's origin in C, metres (3,).
        gain: λ, 1/s.

    Returns:
        The twist [v; ω] (6,), m/s and rad/s, in C. The camera centre moves on the straight
        line to the goal, ṗ_WC = λ (p_WD − p_WC).
    """
    return gain * np.concatenate([p_CD, theta_u(R_CD)])


def pbvs_error(R_CD: np.ndarray, p_CD: np.ndarray) -> np.ndarray:
    """PBVS's task error e = (p_CD, θu(R_CD)) (6,), metres and radians (docs/laws/pbvs.md):
    zero at the goal, and V_C = λ e."""
    return np.concatenate([np.asarray(p_CD, dtype=float), theta_u(R_CD)])


class PbvsController(PoseBasedController):
    """PBVS: ``X_CO`` → ``V_C`` by :func:`pbvs_velocity`, and ``error`` (6) by
    :func:`pbvs_error` (ports as PoseBasedController).

    Args:
        X_OD: the goal pose of the camera in the target frame.
        gain: λ in 1/s.
    """

    def velocity(self, X_CO: RigidTransform, X_CD: RigidTransform) -> np.ndarray:
        return pbvs_velocity(X_CD.rotation().matrix(), X_CD.translation(), self.gain)

    def error(self, X_CO: RigidTransform, X_CD: RigidTransform) -> np.ndarray:
        return pbvs_error(X_CD.rotation().matrix(), X_CD.translation())


def _for_scenario(scenario) -> PbvsController:
    return PbvsController(X_OD=scenario.goal_pose(), gain=scenario.law_gain())


PbvsController.law_info = LawInfo(
    title="PBVS", summary="position-based visual servoing (docs/laws/pbvs.md)",
    make=_for_scenario, estimators=("fiore", "true-pose", "refined"),
    colour="#1f77b4", marker="o")  # tab:blue
