"""A law, named ``support.waits_at_the_end:WaitsAtTheEnd``, whose command waits at its very
end for a Ctrl-C: made in the command's own process (the leader of its session), it adds an
exit function that makes the file ``DRAKE_VS_TEST_ENDING`` names, then waits until the file
``DRAKE_VS_TEST_SENT`` names exists (the test has sent the signal). Exit functions run after
``drake_vs.cli.main`` has returned, where Python's own end would let Ctrl-C kill the process
or print a traceback."""

import atexit
import os
import time

from pydrake.math import RigidTransform

from drake_vs.control import PbvsController

_waiting: list[bool] = []  # the exit function is added once per process


def _wait_for_the_signal() -> None:
    open(os.environ["DRAKE_VS_TEST_ENDING"], "w").close()
    deadline = time.monotonic() + 600  # a guard: the wait ends when the test has signalled
    while not os.path.exists(os.environ["DRAKE_VS_TEST_SENT"]):
        if time.monotonic() > deadline:
            raise TimeoutError("no Ctrl-C was sent")
        time.sleep(0.01)


class WaitsAtTheEnd(PbvsController):
    """PBVS, whose command waits at its end (see the module)."""

    def __init__(self, *, X_OD: RigidTransform, gain: float) -> None:
        super().__init__(X_OD=X_OD, gain=gain)
        if "DRAKE_VS_TEST_ENDING" in os.environ and os.getpid() == os.getsid(0) and not _waiting:
            _waiting.append(True)
            atexit.register(_wait_for_the_signal)
