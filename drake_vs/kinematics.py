"""The camera as a free rigid body driven by its twist: the CameraKinematics system."""

from __future__ import annotations

import math

import numpy as np
from pydrake.common.eigen_geometry import Quaternion
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import BasicVector, ContinuousStateIndex, LeafSystem

from drake_vs.geometry import DegenerateGeometryError, quaternion_rate, rotation_from_quaternion
from drake_vs.trial_stages import TrialStages


def pose_state(X_WC: RigidTransform) -> np.ndarray:
    """The 7-vector state [q_WC (w, x, y, z), p_WC] of a camera pose."""
    return np.concatenate([X_WC.rotation().ToQuaternion().wxyz(), X_WC.translation()])


def pose_from_state(state: np.ndarray) -> RigidTransform:
    """The camera pose of a state [q_WC, p_WC]; the quaternion is normalised first.

    Raises:
        DegenerateGeometryError: (``diverged``) for a state that is not finite or whose
            quaternion cannot be normalised.
    """
    values = state.tolist()
    norm = math.hypot(*values[:4])  # without overflow
    if not (0.0 < norm < math.inf and math.isfinite(sum(values[4:7]))):
        raise DegenerateGeometryError("the camera state is not finite", reason="diverged")
    return RigidTransform(RotationMatrix(Quaternion(state[:4] / norm)), state[4:7])


def camera_state_rate(state: np.ndarray, V_C: np.ndarray) -> np.ndarray:
    """d/dt [q_WC, p_WC] under the twist V_C = [v; ω] (docs/conventions.md).

    ṗ_WC = R_WC v and q̇_WC = ½ q_WC ⊗ (0, ω), the quaternion form of Ṙ_WC = R_WC [ω]×.
    The quaternion rate preserves ‖q‖ exactly, so the integrator only sees its own error.
    """
    q = state[:4]
    rate = np.empty(7)
    rate[:4] = quaternion_rate(q, V_C[3:6])
    rate[4:7] = rotation_from_quaternion(q) @ V_C[:3]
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
    rejected) and is kept in ``trial_stages`` (drake_vs.trial_stages).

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
        rate = self.trial_stages.derivatives(
            context, lambda: camera_state_rate(state, self._V_C.Eval(context)), 7)
        derivatives.get_mutable_vector().SetFromVector(rate)
