"""Velocity saturation that keeps the twist's direction (docs/laws/index.md: what every law
outputs).

A law's twist V_C = [v; ω] is scaled as a whole, s·V_C with

    s = min(1, v_max / ‖v‖, ω_max / ‖ω‖),

so that neither the linear speed ‖v‖ nor the angular speed ‖ω‖ exceeds its limit while the
direction of the 6-vector, and so the path the law asks for, is kept. Either limit may be
absent. This is the saturation that users of ViSP and of Corke's Machine Vision Toolbox expect:
ViSP's ``vpRobot::saturateVelocities`` (which its simulated and real robots apply to every
commanded twist) also scales the whole vector by one factor, though with a limit on each
component ``|v_i|``, ``|ω_i|`` rather than on the norm of each part; Corke's toolboxes bound the
commanded speed by a ``vmax``. Saturating each axis on its own would turn the twist, and with
it the camera's path.
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.systems.framework import LeafSystem


def check_limit(limit: float | None, what: str) -> float | None:
    """Return a speed limit as a float (None: no limit), or raise ValueError naming ``what``
    unless it is finite and > 0."""
    if limit is None:
        return None
    limit = float(limit)
    if not (math.isfinite(limit) and limit > 0.0):
        raise ValueError(f"{what} must be a finite positive speed, got {limit}")
    return limit


def saturation_scale(V_C: np.ndarray, max_linear_mps: float | None,
                     max_angular_radps: float | None) -> float:
    """s = min(1, v_max/‖v‖, ω_max/‖ω‖) of a twist [v; ω]; an absent limit (None), or a
    part that is zero, imposes nothing."""
    scale = 1.0
    for part, limit in ((V_C[:3], max_linear_mps), (V_C[3:6], max_angular_radps)):
        if limit is not None:
            speed = math.sqrt(float(part @ part))
            if speed > limit:
                scale = min(scale, limit / speed)
    return scale


def saturate_twist(V_C: np.ndarray, max_linear_mps: float | None,
                   max_angular_radps: float | None) -> np.ndarray:
    """The twist scaled as a whole so that ‖v‖ ≤ v_max and ‖ω‖ ≤ ω_max (module docstring).

    Args:
        V_C: the twist [v (m/s); ω (rad/s)] (6,).
        max_linear_mps: v_max, m/s; None for no limit on ‖v‖.
        max_angular_radps: ω_max, rad/s; None for no limit on ‖ω‖.

    Returns:
        s·V_C (6,), a new array; V_C itself (as a copy) when both speeds are within their
        limits.
    """
    V_C = np.asarray(V_C, dtype=float)
    if V_C.shape != (6,):
        raise ValueError(f"a twist has 6 components, got shape {V_C.shape}")
    return saturation_scale(V_C, max_linear_mps, max_angular_radps) * V_C


class TwistSaturation(LeafSystem):
    """Saturates a twist, keeping its direction: ``V_C`` → ``V_C`` (:func:`saturate_twist`).

    Ports:

    - input ``V_C``: vector 6, the commanded twist [v (m/s); ω (rad/s)] in C.
    - output ``V_C``: vector 6, the same twist scaled by s = min(1, v_max/‖v‖, ω_max/‖ω‖).

    Args:
        max_linear_mps: v_max, m/s; None for no limit on the linear speed.
        max_angular_radps: ω_max, rad/s; None for no limit on the angular speed.
    """

    def __init__(self, *, max_linear_mps: float | None = None,
                 max_angular_radps: float | None = None) -> None:
        super().__init__()
        self.max_linear_mps = check_limit(max_linear_mps, "max_linear_mps")
        self.max_angular_radps = check_limit(max_angular_radps, "max_angular_radps")
        self._V_C = self.DeclareVectorInputPort("V_C", 6)
        self.DeclareVectorOutputPort("V_C", 6, self._calc_V_C,
                                     prerequisites_of_calc={self._V_C.ticket()})

    def _calc_V_C(self, context, output) -> None:
        output.SetFromVector(saturate_twist(self._V_C.Eval(context), self.max_linear_mps,
                                            self.max_angular_radps))
