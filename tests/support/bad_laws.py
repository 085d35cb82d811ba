"""Laws from outside the package that are wrong in one way each (docs/own-law.md), named in
the tests as ``support.bad_laws:Name``: objects that are no law, systems without the ports a
law must have, and laws that become undefined, non-finite or fail part-way through a run."""

import math
import multiprocessing
import os
import sys
import time

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import BasicVector, LeafSystem

from drake_vs.control import PbvsController
from drake_vs.geometry import DegenerateGeometryError

# Neither a LeafSystem class nor a factory of one.
NOT_A_LAW = 3

# The angle of the camera's rotation from the goal below which the mid-run laws fail: on a
# 90° optical-axis rotation under PBVS at λ = 1/s, θ(t) = (π/2) e^(−t) reaches it at t = ln 2.
FAILS_BELOW_RAD = math.pi / 4


def returns_a_number(*, gain: float) -> float:
    """A factory that gives something other than a system."""
    return gain


def exits(*, gain: float) -> LeafSystem:
    """A factory that ends the process (as a careless plug-in's ``sys.exit`` would)."""
    sys.exit(3)


class InterruptsWhenMade(LeafSystem):
    """A law whose constructor raises ``KeyboardInterrupt`` itself (no Ctrl-C)."""

    def __init__(self) -> None:
        super().__init__()
        raise KeyboardInterrupt("raised by the law's constructor")


class ExitsWhenMade(LeafSystem):
    """A law whose constructor calls ``sys.exit(0)``."""

    def __init__(self) -> None:
        super().__init__()
        sys.exit(0)


def raises(*, X_OD: RigidTransform) -> LeafSystem:
    """A factory that fails as it makes the law."""
    raise RuntimeError("this law cannot be made")


class NoTwist(LeafSystem):
    """A system whose output is not named V_C."""

    def __init__(self) -> None:
        super().__init__()
        self.DeclareAbstractInputPort("X_CO", AbstractValue.Make(RigidTransform()))
        self.DeclareVectorOutputPort("twist", 6, lambda context, output: None)


class ShortTwist(LeafSystem):
    """A system whose V_C has 3 entries, not 6."""

    def __init__(self) -> None:
        super().__init__()
        self.DeclareVectorOutputPort("V_C", 3, lambda context, output: None)


class WrongInputs(LeafSystem):
    """A law whose inputs have the right names but the wrong kinds or sizes: ``kind`` picks
    which (``X_CO`` a vector of 16, ``image_points`` a vector of 8, ``depths`` a string)."""

    def __init__(self, kind: str) -> None:
        super().__init__()
        if kind == "X_CO":
            self.DeclareVectorInputPort("X_CO", 16)
            return_early = True
        else:  # the pose as it should be, beside the wrong input
            self.DeclareAbstractInputPort("X_CO", AbstractValue.Make(RigidTransform()))
            return_early = False
        if not return_early and kind == "image_points":
            self.DeclareVectorInputPort("image_points", 8)
        elif not return_early:
            self.DeclareAbstractInputPort("depths", AbstractValue.Make("no depths"))
        self.DeclareVectorOutputPort("V_C", 6, lambda context, output: output.SetZero())


def pose_as_a_vector() -> LeafSystem:
    return WrongInputs("X_CO")


def short_image() -> LeafSystem:
    return WrongInputs("image_points")


def depths_as_text() -> LeafSystem:
    return WrongInputs("depths")


class WrongError(PbvsController):
    """PBVS whose ``error`` output is not a vector of at least 1 (``kind``: ``text``, or
    ``empty`` for a vector of 0)."""

    def __init__(self, *, X_OD: RigidTransform, gain: float, kind: str = "text") -> None:
        LeafSystem.__init__(self)
        self._law = PbvsController(X_OD=X_OD, gain=gain)
        self.DeclareAbstractInputPort("X_CO", AbstractValue.Make(RigidTransform()))
        self.DeclareVectorOutputPort("V_C", 6, lambda context, output: output.SetZero())
        if kind == "text":
            self.DeclareAbstractOutputPort("error", lambda: AbstractValue.Make("far"),
                                           lambda context, output: None)
        else:
            self.DeclareVectorOutputPort("error", 0, lambda context, output: None)


def empty_error(*, X_OD: RigidTransform, gain: float) -> LeafSystem:
    return WrongError(X_OD=X_OD, gain=gain, kind="empty")


class UnknownInput(LeafSystem):
    """A law with an input the builder cannot feed."""

    def __init__(self) -> None:
        super().__init__()
        self.DeclareAbstractInputPort("X_CO", AbstractValue.Make(RigidTransform()))
        self.DeclareVectorInputPort("wrench", 6)
        self.DeclareVectorOutputPort("V_C", 6, lambda context, output: None)


def _rotation_angle(X_CD: RigidTransform) -> float:
    return float(np.linalg.norm(X_CD.rotation().ToAngleAxis().angle()))


class SingularNearTheGoal(PbvsController):
    """PBVS, undefined (DegenerateGeometryError, ``singular``) within FAILS_BELOW_RAD of the
    goal's rotation."""

    def velocity(self, X_CO: RigidTransform, X_CD: RigidTransform) -> np.ndarray:
        if _rotation_angle(X_CD) < FAILS_BELOW_RAD:
            raise DegenerateGeometryError("undefined this near the goal", reason="singular")
        return super().velocity(X_CO, X_CD)


class ClaimsConvergedNearTheGoal(PbvsController):
    """PBVS, which claims the run converged (DegenerateGeometryError, ``converged``) within
    FAILS_BELOW_RAD of the goal's rotation: a reason only the run itself may state."""

    def velocity(self, X_CO: RigidTransform, X_CD: RigidTransform) -> np.ndarray:
        if _rotation_angle(X_CD) < FAILS_BELOW_RAD:
            raise DegenerateGeometryError("close enough", reason="converged")
        return super().velocity(X_CO, X_CD)


class Chatty(PbvsController):
    """PBVS, which prints at every evaluation."""

    def velocity(self, X_CO: RigidTransform, X_CD: RigidTransform) -> np.ndarray:
        print("chatty law: computing a twist")
        return super().velocity(X_CO, X_CD)


class ExitsInAWorker(PbvsController):
    """PBVS, which ends its process with ``os._exit(7)`` when it runs in a worker process
    (never in the test's own)."""

    def velocity(self, X_CO: RigidTransform, X_CD: RigidTransform) -> np.ndarray:
        if multiprocessing.parent_process() is not None:
            os._exit(7)
        return super().velocity(X_CO, X_CD)


class ExitsNearTheGoal(PbvsController):
    """PBVS, which calls ``sys.exit(3)`` within FAILS_BELOW_RAD of the goal's rotation."""

    def velocity(self, X_CO: RigidTransform, X_CD: RigidTransform) -> np.ndarray:
        if _rotation_angle(X_CD) < FAILS_BELOW_RAD:
            sys.exit(3)
        return super().velocity(X_CO, X_CD)


class InterruptsNearTheGoal(PbvsController):
    """PBVS, which raises ``KeyboardInterrupt`` itself (no Ctrl-C was pressed) within
    FAILS_BELOW_RAD of the goal's rotation."""

    def velocity(self, X_CO: RigidTransform, X_CD: RigidTransform) -> np.ndarray:
        if _rotation_angle(X_CD) < FAILS_BELOW_RAD:
            raise KeyboardInterrupt("raised by the law")
        return super().velocity(X_CO, X_CD)


class Slow(PbvsController):
    """PBVS that takes ``DRAKE_VS_TEST_DELAY_S`` (default 20 ms) per twist and, at its
    first, makes the file that ``DRAKE_VS_TEST_STARTED`` names: a run to interrupt once it
    is under way."""

    def velocity(self, X_CO: RigidTransform, X_CD: RigidTransform) -> np.ndarray:
        started = os.environ.get("DRAKE_VS_TEST_STARTED")
        if started and not os.path.exists(started):
            open(started, "w").close()
        time.sleep(float(os.environ.get("DRAKE_VS_TEST_DELAY_S", "0.02")))
        return super().velocity(X_CO, X_CD)


class Stiff(PbvsController):
    """PBVS beside a state of its own that oscillates at 1,000 rad/s: the integrator's error
    control takes tens of steps per period, about 10⁵ steps over the horizon."""

    def __init__(self, *, X_OD: RigidTransform, gain: float) -> None:
        super().__init__(X_OD=X_OD, gain=gain)
        self.DeclareContinuousState(BasicVector([1.0, 0.0]), 1, 1, 0)  # x, ẋ: 1, 0

    def DoCalcTimeDerivatives(self, context, derivatives) -> None:
        x, v = context.get_continuous_state_vector().CopyToVector()
        derivatives.get_mutable_vector().SetFromVector([v, -1e6 * x])


class NonFiniteNearTheGoal(PbvsController):
    """PBVS, whose twist is NaN within FAILS_BELOW_RAD of the goal's rotation."""

    def velocity(self, X_CO: RigidTransform, X_CD: RigidTransform) -> np.ndarray:
        if _rotation_angle(X_CD) < FAILS_BELOW_RAD:
            return np.full(6, np.nan)
        return super().velocity(X_CO, X_CD)


class RaisesNearTheGoal(PbvsController):
    """PBVS, which raises an exception of its own within FAILS_BELOW_RAD of the goal's
    rotation."""

    def velocity(self, X_CO: RigidTransform, X_CD: RigidTransform) -> np.ndarray:
        if _rotation_angle(X_CD) < FAILS_BELOW_RAD:
            raise KeyError("no twist this near the goal")
        return super().velocity(X_CO, X_CD)


class NoError(LeafSystem):
    """PBVS without an ``error`` output (so not for the adaptive gain)."""

    def __init__(self, *, X_OD: RigidTransform, gain: float) -> None:
        super().__init__()
        self._law = PbvsController(X_OD=X_OD, gain=gain)
        self._X_OD = X_OD
        self._X_CO = self.DeclareAbstractInputPort("X_CO", AbstractValue.Make(RigidTransform()))
        self.DeclareVectorOutputPort("V_C", 6, self._calc_V_C)

    def _calc_V_C(self, context, output) -> None:
        X_CO = self._X_CO.Eval(context)
        output.SetFromVector(self._law.velocity(X_CO, X_CO.multiply(self._X_OD)))
