"""The shared shape of the laws that act on a pose estimate X_CO."""

from __future__ import annotations

import math

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem


def check_gain(gain: float) -> float:
    """Return the gain λ (1/s) as a float, or raise ValueError unless it is finite and > 0."""
    gain = float(gain)
    if not math.isfinite(gain) or gain <= 0.0:
        raise ValueError(f"gain must be a finite positive number (1/s), got {gain}")
    return gain


class PoseBasedController(LeafSystem):
    """A controller with input ``X_CO`` and outputs ``V_C`` and ``error``; subclasses give the
    law.

    Ports:

    - input ``X_CO``: abstract RigidTransform, the (estimated) pose of the target in C.
    - output ``V_C``: vector 6, the commanded camera twist [v (m/s); ω (rad/s)] in C.
    - output ``error``: vector ``error_size()`` (6 unless a law says otherwise), the law's
      task error e, zero at the goal (docs/laws/index.md). Declared when the subclass gives
      ``error``; computed only when evaluated, apart from ``V_C``.

    Args:
        X_OD: the goal pose of the camera in the target frame.
        gain: λ in 1/s.
    """

    def __init__(self, *, X_OD: RigidTransform, gain: float = 1.0) -> None:
        super().__init__()
        self._X_OD = X_OD
        self._gain = check_gain(gain)
        self._X_CO = self.DeclareAbstractInputPort("X_CO", AbstractValue.Make(RigidTransform()))
        self.DeclareVectorOutputPort(
            "V_C", 6, self._calc_V_C, prerequisites_of_calc={self._X_CO.ticket()}
        )
        if type(self).error is not PoseBasedController.error:
            self.DeclareVectorOutputPort("error", self.error_size(), self._calc_error,
                                         prerequisites_of_calc={self._X_CO.ticket()})

    @property
    def gain(self) -> float:
        return self._gain

    def _calc_V_C(self, context, output) -> None:
        X_CO = self._X_CO.Eval(context)
        output.SetFromVector(self.velocity(X_CO, X_CO.multiply(self._X_OD)))

    def _calc_error(self, context, output) -> None:
        X_CO = self._X_CO.Eval(context)
        output.SetFromVector(self.error(X_CO, X_CO.multiply(self._X_OD)))

    def velocity(self, X_CO: RigidTransform, X_CD: RigidTransform) -> np.ndarray:
        """The law's twist V_C for the target pose X_CO and the goal pose X_CD."""
        raise NotImplementedError

    def error_size(self) -> int:
        """The size of the law's error e."""
        return 6

    def error(self, X_CO: RigidTransform, X_CD: RigidTransform) -> np.ndarray:
        """The law's task error e (``error_size()``,) for X_CO and X_CD."""
        raise NotImplementedError
