"""RunSpec: a set-up's text and the per-run fields rebuild the run's Scenario exactly."""

import numpy as np
import pytest
from pydrake.common.schema import Transform
from pydrake.common.yaml import yaml_dump_typed
from pydrake.math import RigidTransform, RollPitchYaw

from drake_vs.config.scenario import Scenario, scenario_with
from drake_vs.studies.specs import RunSpec, parse_setup, setup_text


def set_up() -> Scenario:
    return scenario_with(gain=0.7, horizon_s=12.0, camera={"image_plane": "finite"},
                         sensor={"noise_std_px": 0.5, "frame_period_s": 0.04})


def test_the_scenario_is_the_set_up_with_the_changes():
    base = set_up()
    spec = RunSpec.make(setup_text(base), method="ibvs", task="y-axis-rotation", amount=25,
                        estimator="none")
    expected = scenario_with(base, method="ibvs", task="y-axis-rotation", amount=25.0,
                             estimator="none")
    assert yaml_dump_typed(spec.scenario()) == yaml_dump_typed(expected)


def test_a_starting_pose_travels_as_its_matrix():
    X_DC = RigidTransform(RollPitchYaw(0.3, -0.2, 2.5), [0.1, -0.25, 0.4])
    spec = RunSpec.make(setup_text(set_up()), method="pbvs", X_DC_initial=X_DC)
    scenario = spec.scenario()
    np.testing.assert_allclose(scenario.X_DC_initial.GetDeterministicValue().GetAsMatrix4(),
                               X_DC.GetAsMatrix4(), atol=1e-12)
    # As the same pose put in directly and written to YAML would be.
    direct = scenario_with(set_up(), method="pbvs", X_DC_initial=Transform(X_DC))
    assert yaml_dump_typed(scenario) == yaml_dump_typed(direct)
    # From nested lists too, and None leaves the set-up's.
    listed = RunSpec.make(spec.base, method="pbvs", X_DC_initial=X_DC.GetAsMatrix4().tolist())
    assert listed == spec
    assert RunSpec.make(spec.base, X_DC_initial=None).scenario().X_DC_initial is None


def test_only_per_run_fields_change():
    with pytest.raises(ValueError, match="gain"):
        RunSpec.make(setup_text(Scenario()), gain=2.0)


def test_the_set_up_is_parsed_once_and_each_run_gets_its_own_copy():
    text = setup_text(scenario_with(gain=0.55))
    parse_setup.cache_clear()
    first = RunSpec.make(text, method="pbvs").scenario()
    first.camera.image_plane = "finite"  # a run that changes its own scenario
    first.sensor.noise_std_px = 3.0
    second = RunSpec.make(text, method="ibvs").scenario()
    assert parse_setup.cache_info().misses == 1 and parse_setup.cache_info().hits == 1
    assert second.camera.image_plane == Scenario().camera.image_plane
    assert second.sensor.noise_std_px == 0.0
    assert (second.method, second.gain) == ("ibvs", 0.55)


def test_grouping_is_set_up_law_and_estimator():
    text = setup_text(Scenario())
    a = RunSpec.make(text, method="pbvs", task="general-motion", amount=10)
    b = RunSpec.make(text, method="pbvs", task="y-axis-rotation", amount=20,
                     X_DC_initial=np.eye(4))
    c = RunSpec.make(text, method="pbvs", estimator="true-pose")
    assert a.grouping() == b.grouping() == (text, "pbvs", None)
    assert c.grouping() == (text, "pbvs", "true-pose")
