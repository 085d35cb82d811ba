"""Position-based visual servoing (docs/laws/pbvs.md; paper eq. 2)."""

from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform

from drake_vs.control.pose_based import PoseBasedController
from drake_vs.geometry import theta_u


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


class PbvsController(PoseBasedController):
    """PBVS: ``X_CO`` → ``V_C`` by :func:`pbvs_velocity` (ports as PoseBasedController).

    Args:
        X_OD: the goal pose of the camera in the target frame.
        gain: λ in 1/s.
    """

    def velocity(self, X_CO: RigidTransform, X_CD: RigidTransform) -> np.ndarray:
        return pbvs_velocity(X_CD.rotation().matrix(), X_CD.translation(), self.gain)
