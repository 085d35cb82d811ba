"""The one-line error of a bad arm configuration, as the checks and a run both give it."""

import pytest

import drake_vs
from drake_vs import ConfigError
from drake_vs.config.scenario import scenario_with
from drake_vs.loop.checks import check_scenario
from drake_vs.loop.diagram import check_buildable

METHOD, TASK, AMOUNT = "pbvs", "optical-axis-rotation", 30


def config_error(**arm) -> str:
    """The message of the ConfigError that both checking the scenario (its fields, then what
    building its loop needs) and run_task raise, for a run on the arm ``arm``."""
    with pytest.raises(ConfigError) as from_validate:
        checked = scenario_with(method=METHOD, task=TASK, amount=AMOUNT, arm=arm)
        check_scenario(checked)
        check_buildable(checked)
    with pytest.raises(ConfigError) as from_run:
        drake_vs.run_task(METHOD, TASK, AMOUNT, arm=arm)
    message = str(from_validate.value)
    assert str(from_run.value) == message
    assert message and "\n" not in message and "Traceback" not in message
    return message
