"""Degenerate geometry met at a trial stage of an integrator step, kept for the step's end.

A Runge–Kutta step evaluates the derivatives at trial states that the step may reject. A
law or a projection that is undefined at such a state (a point behind the camera, a singular
interaction matrix) must not end the run there: the kinematics systems return non-finite
derivatives instead, Drake's error-controlled integrators reject a step whose error estimate
is not finite and retry it smaller, and the run's termination is decided on accepted states
only (``drake_vs.simulation.termination``). What was met is kept here, so that a run that
cannot step past it (the trajectory reaches the degenerate set) ends with its reason, not as
a failure of the integrator.

An evaluation at the last accepted state itself (the first stage of every step from there,
after a new camera frame, say) is no trial: every retry would meet it again, so it raises.
"""

from __future__ import annotations

import dataclasses as dc
import math
from collections.abc import Callable

import numpy as np

from drake_vs.geometry import DegenerateGeometryError
from drake_vs.interrupts import ctrl_c_count, raised_by_code


@dc.dataclass
class StageFault:
    """Degenerate geometry met by a derivative evaluation at simulated time ``time_s``."""

    error: DegenerateGeometryError
    time_s: float

    @property
    def reason(self) -> str:
        return self.error.reason


def law_error(error: BaseException) -> DegenerateGeometryError:
    """An exception that a law raised, as the reason ``law_error`` that ends a run."""
    return DegenerateGeometryError(f"the law raised {type(error).__name__}: {error}",
                                   reason="law_error")


class TrialStages:
    """The last degeneracy met by the derivative evaluations since the last accepted step."""

    def __init__(self) -> None:
        self.fault: StageFault | None = None
        self._accepted: tuple[float, np.ndarray] | None = None
        self.ctrl_c_mark = ctrl_c_count()

    def clear(self) -> None:
        """Forget what the evaluations met, and the accepted state (a new run); a Ctrl-C
        from now on is the user's (drake_vs.interrupts)."""
        self.fault = None
        self._accepted = None
        self.ctrl_c_mark = ctrl_c_count()

    def law_raised(self, error: BaseException) -> bool:
        """Whether ``error``, caught from a law's calc, is the law's failure rather than the
        user's Ctrl-C (which must go on to stop the program)."""
        return raised_by_code(error, self.ctrl_c_mark)

    def accept(self, time_s: float, state: np.ndarray) -> None:
        """A step ended at this accepted time and (continuous) state: forget the trials."""
        self.fault = None
        self._accepted = (time_s, state)

    def _at_accepted_state(self, context, state: np.ndarray | None) -> bool:
        if self._accepted is None or context.get_time() != self._accepted[0]:
            return False
        if state is None:
            state = context.get_continuous_state_vector().CopyToVector()
        return np.array_equal(state, self._accepted[1])

    def derivatives(self, context, rate: Callable[[], np.ndarray], size: int,
                    state: np.ndarray | None = None) -> np.ndarray:
        """``rate()``, or ``size`` NaNs (which make the integrator reject the step) when it
        meets degenerate geometry or is not finite; what it met is kept in ``fault``.
        ``state``: the continuous state that ``accept`` is given (by default the context's
        own, for a system that holds it)."""
        try:
            value = rate()
            if math.isfinite(sum(value.tolist())):  # (a sum that overflows counts as not)
                return value
            fault = StageFault(DegenerateGeometryError(
                "the law's command is not finite", reason="diverged"), context.get_time())
        except DegenerateGeometryError as error:
            fault = StageFault(error, context.get_time())
        except np.linalg.LinAlgError as error:  # e.g. an SVD of a non-finite trial state
            fault = StageFault(DegenerateGeometryError(
                f"linear algebra failed: {error}", reason="singular"), context.get_time())
        # A law's own failure (one from outside the package, say); its sys.exit too, which
        # would otherwise end the program without a word, and its own KeyboardInterrupt.
        except (Exception, SystemExit, KeyboardInterrupt) as error:
            if not self.law_raised(error):
                raise
            fault = StageFault(law_error(error), context.get_time())
        if self._at_accepted_state(context, state):
            raise fault.error
        # A non-finite trial state follows from an earlier stage's fault: keep that one.
        if self.fault is None or fault.reason != "diverged":
            self.fault = fault
        return np.full(size, np.nan)
