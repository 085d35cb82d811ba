"""The state between logged integrator steps: a cubic Hermite through the step ends.

Used to locate crossings (time to convergence, a joint reaching its limit) between steps,
never rounded to a step (Gans et al. 2003's metrics; see ``drake_vs.simulation.metrics``).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from drake_vs.plant.kinematics import camera_state_rate


def step_of(t: np.ndarray, time_s: float) -> int:
    """k such that ``time_s`` lies in the logged step [t[k-1], t[k]] (clamped to the log)."""
    return min(max(int(np.searchsorted(t, time_s)), 1), len(t) - 1)


def hermite(t: np.ndarray, x: np.ndarray, x_dot: np.ndarray, time_s: float) -> np.ndarray:
    """x at ``time_s`` between logged steps: the cubic Hermite interpolant of the step's end
    values and rates, the dense output of the integrator's own step ends. (Drake's dense
    output cannot be used here: it rejects the sub-epsilon steps that camera frames make.)
    Only rows k-1 and k of ``x`` and ``x_dot`` are read (k = ``step_of(t, time_s)``)."""
    k = step_of(t, time_s)
    t0, t1 = t[k - 1], t[k]
    h = t1 - t0
    if h <= 1e-12:
        return x[k]
    s = (time_s - t0) / h
    d0, d1 = x_dot[k - 1] * h, x_dot[k] * h
    return ((2 * s**3 - 3 * s**2 + 1) * x[k - 1] + (s**3 - 2 * s**2 + s) * d0
            + (-2 * s**3 + 3 * s**2) * x[k] + (s**3 - s**2) * d1)


def hermite_state(t: np.ndarray, state: np.ndarray, V_C: np.ndarray
                  ) -> Callable[[float], np.ndarray]:
    """The free camera's state [q_WC; p_WC] at any time: ``hermite`` on the bracketing step,
    with the rates of the logged twist at its two ends, computed once per step (a bisection
    asks for many times within one step)."""
    rates: dict[int, np.ndarray] = {}

    def state_at(time_s: float) -> np.ndarray:
        k = step_of(t, time_s)
        rows = slice(k - 1, k + 1)
        if k not in rates:
            rates[k] = np.array([camera_state_rate(x, v) for x, v in zip(
                state[rows], V_C[rows], strict=True)])
        return hermite(t[rows], state[rows], rates[k], time_s)

    return state_at
