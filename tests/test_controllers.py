"""Every law of METHODS has a system, with the ports the builder connects by name."""

import pytest

from drake_vs.config import scenario_with
from drake_vs.controllers import CONTROLLERS
from drake_vs.methods import METHODS

# What the servo loop can feed a controller: the estimators' outputs and the camera's.
SOURCES = {"X_CO", "homography", "image_points", "depths"}


def test_every_law_has_a_controller_and_nothing_else_does():
    assert set(CONTROLLERS) == set(METHODS)


@pytest.mark.parametrize("method", sorted(METHODS))
def test_each_controller_reads_known_signals_and_outputs_the_twist(method):
    controller = CONTROLLERS[method](scenario_with(method=method))
    inputs = {controller.get_input_port(i).get_name()
              for i in range(controller.num_input_ports())}
    assert inputs and inputs <= SOURCES
    assert controller.GetOutputPort("V_C").size() == 6
    # A law with no pose estimator reads no estimate.
    if not METHODS[method].estimators:
        assert inputs <= {"image_points", "depths"}
