"""The camera as a free rigid body driven by its twist: the CameraKinematics system."""

from __future__ import annotations

import numpy as np
from numba import njit
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import BasicVector, ContinuousStateIndex, LeafSystem

from drake_vs.geometry import (
    DegenerateGeometryError,
    quaternion_rate,
    rotation_of_unit_quaternion,
)
from drake_vs.plant.trial_stages import TrialStages


def pose_state(X_WC: RigidTransform) -> np.ndarray:
    """The 7-vector state [q_WC (w, x, y, z), p_WC] of a camera pose."""
    return np.concatenate([X_WC.rotation().ToQuaternion().wxyz(), X_WC.translation()])


def pose_from_state(state: np.ndarray) -> RigidTransform:
    """The camera pose of a state [q_WC, p_WC]; the quaternion is normalised first.

    Raises:
        DegenerateGeometryError: (``diverged``) for a state that is not finite or whose
            quaternion cannot be normalised.
    """
    R_WC = _rotation_of_state(np.ascontiguousarray(state, dtype=float))
    if R_WC is None:
        raise DegenerateGeometryError("the camera state is not finite", reason="diverged")
    return RigidTransform(RotationMatrix(R_WC), state[4:7])


@njit(cache=True)
def _rotation_of_state(state: np.ndarray) -> np.ndarray | None:
    """R_WC of a state [q_WC, p_WC] (``rotation_from_quaternion``), or None when the state is
    not finite or its quaternion cannot be normalised (compiled)."""
    if not np.all(np.isfinite(state[:7])):
        return None
    largest = np.max(np.abs(state[:4]))  # scaled by it first, the norm cannot overflow
    if not largest > 0.0:
        return None
    w, x, y, z = state[0], state[1], state[2], state[3]
    norm = np.sqrt(w * w + x * x + y * y + z * z)
    if not norm < np.inf:
        w, x, y, z = w / largest, x / largest, y / largest, z / largest
        norm = np.sqrt(w * w + x * x + y * y + z * z)
    return rotation_of_unit_quaternion(w / norm, x / norm, y / norm, z / norm)


def camera_state_rate(state: np.ndarray, V_C: np.ndarray) -> np.ndarray:
    """d/dt [q_WC, p_WC] under the twist V_C = [v; ω] (docs/conventions.md).

    ṗ_WC = R_WC v and q̇_WC = ½ q_WC ⊗ (0, ω), the quaternion form of Ṙ_WC = R_WC [ω]×.
    The quaternion rate preserves ‖q‖ exactly, so the integrator only sees its own error.
    """
    return _camera_state_rate(np.ascontiguousarray(state, dtype=float),
                              np.ascontiguousarray(V_C, dtype=float))


@njit(cache=True)
def _camera_state_rate(state: np.ndarray, V_C: np.ndarray) -> np.ndarray:
    qw, qx, qy, qz = state[0], state[1], state[2], state[3]
    scale = 1.0 / np.sqrt(qw * qw + qx * qx + qy * qy + qz * qz)
    rate = np.empty(7)
    rate[:4] = quaternion_rate(state[:4], V_C[3:6])
    rate[4:7] = rotation_of_unit_quaternion(qw * scale, qx * scale, qy * scale,
                                            qz * scale) @ V_C[:3]
    return rate


def state_prerequisites(system: LeafSystem) -> set:
    """The prerequisites of an output computed from the continuous state alone: the state,
    and time as well. When Drake's error-controlled integrator rejects a step it restores
    the state through a reference that notifies no change, but it does reset the time; an
    output that depends on the state alone would keep its value from the rejected trial."""
    return {system.xc_ticket(), system.time_ticket()}


class CameraKinematics(LeafSystem):
    """Integrates the camera pose X_WC under a commanded twist (docs/conventions.md).

    Ports:

    - input ``V_C``: vector 6, [v (m/s); ω (rad/s)], the twist of C in W expressed in C.
    - output ``X_WC``: abstract RigidTransform, the camera pose in W. Computed from the state
      alone (no direct feedthrough), so it may close a loop through a controller (see
      ``state_prerequisites``).
    - output ``state``: vector 7, [q_WC (w, x, y, z); p_WC (m)], the raw continuous state,
      for logging (the quaternion is not normalised).

    Degenerate geometry met while evaluating V_C gives non-finite derivatives (the step is
    rejected) and is kept in ``trial_stages`` (drake_vs.plant.trial_stages).

    Args:
        X_WC_initial: the default initial pose.
    """

    def __init__(self, *, X_WC_initial: RigidTransform | None = None) -> None:
        super().__init__()
        self.trial_stages = TrialStages()
        initial = pose_state(X_WC_initial if X_WC_initial is not None else RigidTransform())
        state_index = self.DeclareContinuousState(BasicVector(initial))
        self._V_C = self.DeclareVectorInputPort("V_C", 6)
        self.DeclareAbstractOutputPort(
            "X_WC",
            lambda: AbstractValue.Make(RigidTransform()),
            self._calc_X_WC,
            prerequisites_of_calc=state_prerequisites(self),
        )
        self.DeclareStateOutputPort("state", ContinuousStateIndex(state_index))

    def set_pose(self, context, X_WC: RigidTransform) -> None:
        """Set the camera pose in this system's context."""
        context.SetContinuousState(pose_state(X_WC))

    def _calc_X_WC(self, context, output) -> None:
        state = context.get_continuous_state_vector().CopyToVector()
        output.set_value(pose_from_state(state))

    def DoCalcTimeDerivatives(self, context, derivatives) -> None:
        state = context.get_continuous_state_vector().CopyToVector()
        # (The compiled rate directly: both vectors come from Drake as float64 arrays.)
        rate = self.trial_stages.derivatives(
            context, lambda: _camera_state_rate(state, self._V_C.Eval(context)), 7)
        derivatives.get_mutable_vector().SetFromVector(rate)
