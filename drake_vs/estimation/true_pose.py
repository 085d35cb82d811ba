"""The oracle pose estimator (docs/estimators.md, "True pose")."""

from __future__ import annotations

from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from drake_vs.plant.world import X_WO
from drake_vs.registry import EstimatorInfo


class TruePoseEstimator(LeafSystem):
    """Outputs the exact X_CO = X_WC⁻¹ · X_WO from the camera pose.

    Ports:

    - input ``X_WC``: abstract RigidTransform, the camera pose in W.
    - output ``X_CO``: abstract RigidTransform, the target's pose in C.

    Args:
        X_WO: the target's pose in W (the identity in the standard set-up).
    """

    def __init__(self, *, X_WO: RigidTransform | None = None) -> None:
        super().__init__()
        self._X_WO = X_WO if X_WO is not None else RigidTransform()
        self._X_WC = self.DeclareAbstractInputPort(
            "X_WC", AbstractValue.Make(RigidTransform())
        )
        self.DeclareAbstractOutputPort(
            "X_CO",
            lambda: AbstractValue.Make(RigidTransform()),
            self._calc_X_CO,
            prerequisites_of_calc={self._X_WC.ticket()},
        )

    def _calc_X_CO(self, context, output) -> None:
        output.set_value(self._X_WC.Eval(context).InvertAndCompose(self._X_WO))


TruePoseEstimator.estimator_info = EstimatorInfo(
    summary="the exact pose, from the simulated camera (docs/estimators.md)", gives="X_CO",
    make=lambda scenario, s_star: TruePoseEstimator(X_WO=X_WO), reads="X_WC")
