"""Plots of an arm run: each joint's position within its limits, and with dynamics each
joint's torque against its limit (docs/metrics.md, "On an arm")."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from drake_vs.simulation.result import RunResult


def normalised_positions(result: RunResult) -> np.ndarray:
    """(n, J): (q − lower) / (upper − lower): 0 at a joint's lower limit, 1 at its upper."""
    model = result.arm_model
    return ((result.joint_positions - model.position_lower)
            / (model.position_upper - model.position_lower))


def torque_fractions(result: RunResult) -> tuple[np.ndarray, np.ndarray]:
    """(n, J) each: the applied and the requested torques over their limits, τ / τ_max."""
    limits = result.arm_model.torque_upper
    return result.joint_torques / limits, result.requested_joint_torques / limits


def joint_positions(result: RunResult, axis=None):
    """Each joint's position across its range, its limits at 0 and 1."""
    figure, axis = _figure(axis)
    values = normalised_positions(result)
    for j in range(values.shape[1]):
        axis.plot(result.t, values[:, j], lw=1, label=f"joint {j + 1}")
    for limit in (0.0, 1.0):
        axis.axhline(limit, color="black", lw=0.8, ls="--")
    axis.set_ylim(-0.05, 1.05)
    axis.set_xlabel("t (s)")
    axis.set_ylabel("(q − lower) / range")
    axis.set_title("joint positions within their limits", fontsize=9)
    axis.legend(fontsize=6, ncol=2)
    return figure


def joint_torques(result: RunResult, axis=None):
    """Each joint's applied torque over its limit (solid) and the requested one where the
    clamp cut it (dotted); the limits at ±1."""
    figure, axis = _figure(axis)
    applied, requested = torque_fractions(result)
    for j in range(applied.shape[1]):
        (line,) = axis.plot(result.t, applied[:, j], lw=1, label=f"joint {j + 1}")
        cut = np.abs(requested[:, j]) > 1
        if cut.any():
            axis.plot(result.t, np.where(cut, requested[:, j], np.nan), ls=":", lw=1,
                      color=line.get_color())
    for limit in (-1.0, 1.0):
        axis.axhline(limit, color="black", lw=0.8, ls="--")
    axis.set_xlabel("t (s)")
    axis.set_ylabel("τ / τ_max")
    axis.set_title("joint torques against their limits", fontsize=9)
    axis.legend(fontsize=6, ncol=2)
    return figure


def arm_plots(result: RunResult) -> dict:
    """The arm's plots of ``result`` by name: none for the free camera."""
    if result.arm_model is None or result.joint_positions is None:
        return {}
    plots = {"joint_positions": joint_positions}
    if result.joint_torques is not None:
        plots["joint_torques"] = joint_torques
    return plots


def _figure(axis):
    if axis is None:
        figure, axis = plt.subplots(figsize=(5, 4), layout="constrained")
        return figure, axis
    return axis.figure, axis
