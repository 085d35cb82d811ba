"""The canonical text of a configuration tells equal configurations from different ones."""

import json
import math

import pytest
from pydrake.common.schema import Transform
from pydrake.common.yaml import yaml_dump_typed
from pydrake.math import RigidTransform, RollPitchYaw

from drake_vs.config.keys import config_key
from drake_vs.config.scenario import Scenario, load_scenario, scenario_with

CHANGES = [
    {"gain": 1.0 + 1e-15},
    {"method": "pbvs"},
    {"sensor": {"noise_seed": 1}},
    {"camera": {"principal_point_px": [512.0, 512.5]}},
    {"target": {"points_O": [[0.25, 0.25, 0.0], [-0.25, 0.25, 0.0], [-0.25, -0.25, 0.0],
                             [0.25, -0.25, 0.0]]}},
    {"X_OD": {"translation": [0.0, 0.0, -1.5],
              "rotation": {"_tag": "!Rpy", "deg": [0.0, 0.0, 1e-9]}}},
    {"X_OD": {"translation": [0.0, 0.0, -1.5],
              "rotation": {"_tag": "!AngleAxis", "angle_deg": 0.0, "axis": [0, 0, 1]}}},
    {"simulator_config": {"accuracy": 1e-5}},
    {"arm": {}},
    {"arm": {"mapping": "dik"}},
]


def test_equal_configurations_have_equal_keys():
    """A Scenario and its YAML round trip, built apart, give the same text."""
    scenario = scenario_with(gain=2.0, arm={"mapping": "dik"},
                             X_DC_initial=Transform(RigidTransform(RollPitchYaw(0.1, 0.2, 0.3),
                                                                   [0.1, 0.2, 0.3])))
    again = load_scenario(data=yaml_dump_typed(scenario))
    assert config_key(again) == config_key(scenario)
    assert config_key(Scenario()) == config_key(Scenario())


@pytest.mark.parametrize("change", CHANGES)
def test_every_change_changes_the_key(change):
    changed = load_scenario(data=json.dumps(change))
    assert config_key(changed) != config_key(Scenario())


def test_floats_are_exact():
    assert config_key(scenario_with(gain=0.1 + 0.2)) != config_key(scenario_with(gain=0.3))
    assert config_key(scenario_with(gain=math.nextafter(1.0, 2.0))) != config_key(Scenario())


def test_an_unknown_type_is_refused():
    with pytest.raises(TypeError, match="canonical"):
        config_key(scenario_with(method=object()))
