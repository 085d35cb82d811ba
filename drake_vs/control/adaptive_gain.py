"""ViSP's adaptive gain (vpAdaptiveGain; docs/laws/index.md: every law's twist is λ times its
twist at unit gain).

The gain is a function of the size x of the law's error,

    λ(x) = (λ₀ − λ∞) exp(−λ′₀ x / (λ₀ − λ∞)) + λ∞,

with λ₀ = λ(0) the gain at the goal, λ∞ = lim λ(x) for x → ∞ far from it, and λ′₀ = −dλ/dx
at x = 0 the rate at which it falls (ViSP's ``vpAdaptiveGain(λ₀, λ∞, λ′₀)``; when λ₀ = λ∞ the
gain is the constant λ∞, as ViSP's ``initStandard`` makes it). A large gain near the goal
shortens the slow exponential tail of a constant gain, a small one far away keeps the first
twists moderate.

Every built-in law's twist is linear in its gain: V_C(λ) = λ V_C(1) (each law's module says
why). So the law built with gain 1, times λ(‖e‖), is the law with the adaptive gain. Here x is
the Euclidean norm ‖e‖ of the law's error (its ``error`` output, docs/laws/index.md). ViSP's
vpAdaptiveGain documents x as either the Euclidean or the infinity norm of the task error;
its ``vpServo::computeControlLaw`` evaluates it at ‖J⁺e‖_∞, the infinity norm of the unit-gain
twist.
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.systems.framework import LeafSystem

# |λ₀ − λ∞| at or below which the gain is constant (ViSP's test against the double epsilon).
CONSTANT_GAIN_TOLERANCE = 2.220446049250313e-16


def adaptive_gain(x: float, gain_at_zero: float, gain_at_infinity: float,
                  slope_at_zero: float) -> float:
    """λ(x) = (λ₀ − λ∞) exp(−λ′₀ x / (λ₀ − λ∞)) + λ∞ (ViSP's vpAdaptiveGain).

    Args:
        x: the size of the law's error (≥ 0), in the error's own units.
        gain_at_zero: λ₀ = λ(0), 1/s.
        gain_at_infinity: λ∞, the limit of λ(x) as x → ∞, 1/s.
        slope_at_zero: λ′₀ = −dλ/dx at x = 0, 1/s per unit of x.

    Returns:
        λ(x), 1/s; λ∞ for every x when λ₀ = λ∞.
    """
    span = gain_at_zero - gain_at_infinity
    if abs(span) <= CONSTANT_GAIN_TOLERANCE:
        return float(gain_at_infinity)
    return span * math.exp(-slope_at_zero * x / span) + gain_at_infinity


def check_adaptive_gain(gain_at_zero: float, gain_at_infinity: float,
                        slope_at_zero: float) -> tuple[float, float, float]:
    """(λ₀, λ∞, λ′₀) as floats, or ValueError naming the first that is not finite with
    λ₀ ≥ λ∞ > 0 and λ′₀ > 0."""
    values = {"gain_at_zero": float(gain_at_zero), "gain_at_infinity": float(gain_at_infinity),
              "slope_at_zero": float(slope_at_zero)}
    for name, value in values.items():
        if not (math.isfinite(value) and value > 0.0):
            raise ValueError(f"{name} must be a finite positive number, got {value}")
    if values["gain_at_zero"] < values["gain_at_infinity"]:
        raise ValueError(f"gain_at_zero ({values['gain_at_zero']}) must be at least "
                         f"gain_at_infinity ({values['gain_at_infinity']})")
    return values["gain_at_zero"], values["gain_at_infinity"], values["slope_at_zero"]


class AdaptiveGain(LeafSystem):
    """The law's twist at unit gain times λ(‖e‖): ``V_C`` + ``error`` → ``V_C``.

    Ports:

    - input ``V_C``: vector 6, the law's twist [v (m/s); ω (rad/s)] in C at gain λ = 1.
    - input ``error``: vector ``error_size``, the law's error e (its ``error`` output).
    - output ``V_C``: vector 6, λ(‖e‖) times the input twist (:func:`adaptive_gain`).

    Args:
        error_size: the size of the law's error.
        gain_at_zero: λ₀, 1/s (ViSP's example: 4).
        gain_at_infinity: λ∞, 1/s (ViSP's example: 0.4).
        slope_at_zero: λ′₀, 1/s per unit of ‖e‖ (ViSP's example: 30).
    """

    def __init__(self, *, error_size: int, gain_at_zero: float = 4.0,
                 gain_at_infinity: float = 0.4, slope_at_zero: float = 30.0) -> None:
        super().__init__()
        if not (isinstance(error_size, int | np.integer) and error_size >= 1):
            raise ValueError(f"error_size must be a whole number >= 1, got {error_size!r}")
        self.gain_at_zero, self.gain_at_infinity, self.slope_at_zero = check_adaptive_gain(
            gain_at_zero, gain_at_infinity, slope_at_zero)
        self._V_C = self.DeclareVectorInputPort("V_C", 6)
        self._error = self.DeclareVectorInputPort("error", int(error_size))
        self.DeclareVectorOutputPort("V_C", 6, self._calc_V_C,
                                     prerequisites_of_calc={self._V_C.ticket(),
                                                            self._error.ticket()})

    def gain(self, error: np.ndarray) -> float:
        """λ(‖e‖) for the law's error e."""
        return adaptive_gain(float(np.linalg.norm(error)), self.gain_at_zero,
                             self.gain_at_infinity, self.slope_at_zero)

    def _calc_V_C(self, context, output) -> None:
        output.SetFromVector(self.gain(self._error.Eval(context)) * self._V_C.Eval(context))
