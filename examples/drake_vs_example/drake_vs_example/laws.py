"""A control law from outside drake-vs: PBVS at twice the gain it is given (docs/own-law.md).

The pattern to copy: the law's mathematics as a plain numpy function, and beside it a thin
Drake ``LeafSystem`` that reads the ports the builder feeds (here ``X_CO``, the estimated
pose of the target in the camera) and gives ``V_C``, the camera twist [v; ω] in C, and
``error``, the law's task error. PBVS (docs/laws/pbvs.md; Kyrki et al. 2004, eq. 2) is
V_C = λ e with e = (p_CD, θu(R_CD)); this law is V_C = 2λ e, so on the ideal closed loop
its error decays as e^(−2λt) and it converges in half of PBVS's time.
"""

import math

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from drake_vs.control import pbvs_error


def double_gain_pbvs_velocity(R_CD: np.ndarray, p_CD: np.ndarray, gain: float) -> np.ndarray:
    """V_C = 2λ (p_CD, θu(R_CD)): PBVS (docs/laws/pbvs.md) at twice the gain λ.

    Args:
        R_CD: rotation of the goal frame D in the current camera frame C (3×3).
        p_CD: position of D's origin in C, metres (3,).
        gain: λ, 1/s.

    Returns:
        The twist [v; ω] (6,), m/s and rad/s, in C.
    """
    return 2.0 * gain * pbvs_error(R_CD, p_CD)


class DoubleGainPbvs(LeafSystem):
    """PBVS at twice the gain: ``X_CO`` → ``V_C`` by :func:`double_gain_pbvs_velocity`, and
    ``error`` = (p_CD, θu(R_CD)).

    drake-vs makes it with those of its keyword arguments that it names (of ``X_OD``,
    ``gain``, ``camera`` and ``target``) and connects its inputs by name.

    Ports:

    - input ``X_CO``: abstract RigidTransform, the estimated pose of the target in C.
    - output ``V_C``: vector 6, the camera twist [v (m/s); ω (rad/s)] in C.
    - output ``error``: vector 6, the task error (p_CD (m), θu(R_CD) (rad)), zero at the goal.

    Args:
        X_OD: the goal pose of the camera in the target frame.
        gain: λ in 1/s (the law uses 2λ).

    Raises:
        ValueError: for a gain that is not a finite number > 0.
    """

    def __init__(self, *, X_OD: RigidTransform, gain: float = 1.0) -> None:
        super().__init__()
        if not (math.isfinite(gain) and gain > 0.0):
            raise ValueError(f"gain must be a finite number > 0 (1/s), got {gain}")
        self._X_OD = X_OD
        self._gain = float(gain)
        self._X_CO = self.DeclareAbstractInputPort("X_CO", AbstractValue.Make(RigidTransform()))
        # Both outputs depend on X_CO alone: saying so lets Drake keep them cached while
        # only time or the state changes.
        self.DeclareVectorOutputPort("V_C", 6, self._calc_V_C,
                                     prerequisites_of_calc={self._X_CO.ticket()})
        self.DeclareVectorOutputPort("error", 6, self._calc_error,
                                     prerequisites_of_calc={self._X_CO.ticket()})

    def _X_CD(self, context) -> RigidTransform:
        """The goal pose in the current camera frame, X_CD = X_CO X_OD."""
        return self._X_CO.Eval(context).multiply(self._X_OD)

    def _calc_V_C(self, context, output) -> None:
        X_CD = self._X_CD(context)
        output.SetFromVector(double_gain_pbvs_velocity(
            X_CD.rotation().matrix(), X_CD.translation(), self._gain))

    def _calc_error(self, context, output) -> None:
        X_CD = self._X_CD(context)
        output.SetFromVector(pbvs_error(X_CD.rotation().matrix(), X_CD.translation()))
