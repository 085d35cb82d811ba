"""A law of your own (docs/tutorial/your-own-law.md): PBVS on the target's position.

Chaumette and Hutchinson (Visual servo control, Part I, 2006) servo the pose in two ways.
PBVS as drake_vs has it drives the goal's position in the camera, p_CD, to zero: the
camera centre goes straight. This one drives the target's position in the camera, p_CO,
to its goal value p_DO, on a straight line in C, so the target's origin moves straight in
the image: with the twist [v; ω] in C, d p_CO/dt = p_CO × ω − v, and

    ω = λ θu(R_CD),    v = λ (p_CO − p_DO) + p_CO × ω

give d(p_CO − p_DO)/dt = −λ (p_CO − p_DO).
"""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from drake_vs.geometry import theta_u
from drake_vs.registry import LawInfo


def target_centred_velocity(X_CO: RigidTransform, X_OD: RigidTransform, gain: float
                            ) -> np.ndarray:
    """The twist [v; ω] in C (m/s, rad/s) that drives p_CO to p_DO at the rate λ."""
    R_CD = X_CO.rotation().matrix() @ X_OD.rotation().matrix()
    p_CO, p_DO = X_CO.translation(), X_OD.inverse().translation()
    w = gain * theta_u(R_CD)
    v = gain * (p_CO - p_DO) + np.cross(p_CO, w)
    return np.concatenate([v, w])


class TargetCentredPbvs(LeafSystem):
    """``X_CO`` (the estimated pose of the target in C) → ``V_C`` by
    :func:`target_centred_velocity`.

    Args:
        X_OD: the goal pose of the camera in the target frame.
        gain: λ, 1/s.
    """

    law_info = LawInfo(title="target-centred PBVS", colour="#e6a100", marker="D")

    def __init__(self, *, X_OD: RigidTransform, gain: float) -> None:
        super().__init__()
        self._X_OD, self._gain = X_OD, gain
        self._X_CO = self.DeclareAbstractInputPort(
            "X_CO", AbstractValue.Make(RigidTransform()))
        self.DeclareVectorOutputPort("V_C", 6, self._calc_V_C,
                                     prerequisites_of_calc={self._X_CO.ticket()})

    def _calc_V_C(self, context, output) -> None:
        output.SetFromVector(target_centred_velocity(self._X_CO.Eval(context), self._X_OD,
                                                     self._gain))
