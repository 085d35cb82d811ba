"""Scenario configs: YAML layering, overrides and validation (docs/configuration.md)."""

import pytest

from drake_vs import ConfigError, Scenario, load_scenario, run_task
from drake_vs.config.scenario import scenario_with
from drake_vs.loop.checks import check_scenario
from drake_vs.loop.diagram import check_buildable

YAML = """
method: pbvs
task: y-axis-rotation
amount: 20
gain: 2.0
camera: {focal_px: 500}
X_OD:
  translation: [0, 0, -2.0]
simulator_config: {accuracy: 1.0e-6}
"""


def test_yaml_layers_over_defaults(tmp_path):
    path = tmp_path / "scenario.yaml"
    path.write_text(YAML)
    scenario = load_scenario(filename=path, data="{amount: 30, gain: 0.5}")
    assert (scenario.method, scenario.task, scenario.amount) == ("pbvs", "y-axis-rotation", 30)
    assert scenario.gain == 0.5
    assert scenario.camera.focal_px == 500
    assert scenario.camera.image_size_px == [1024.0, 1024.0]  # untouched default
    assert scenario.goal_pose().translation()[2] == -2.0
    assert scenario.simulator_config.accuracy == 1e-6
    assert scenario.simulator_config.integration_scheme == "runge_kutta5"
    scenario.validate()


def test_defaults_are_not_shared():
    first, second = Scenario(), Scenario()
    first.camera.principal_point_px[0] = 0.0
    first.target.points_O.append([1.0, 1.0, 1.0])
    assert second.camera.principal_point_px[0] == 512.0
    assert len(second.target.points_O) == 6


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("{nonsense: 1}", "nonsense"),
        ("{gain: [1, 2]}", "gain"),
        ("camera: {focal: 1}", "focal"),
        ("{gain: [1", "configuration"),
    ],
)
def test_bad_yaml_is_a_config_error(text, message):
    with pytest.raises(ConfigError, match=message):
        load_scenario(data=text)


def test_missing_file_is_a_config_error(tmp_path):
    with pytest.raises(ConfigError, match="no such"):
        load_scenario(filename=tmp_path / "absent.yaml")


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        ({"method": "visual-magic"}, "unknown method"),
        ({"task": "juggling"}, "unknown task"),
        ({"amount": float("nan")}, "finite"),
        ({"amount": 200.0}, "out of range"),
        ({"gain": 0.0}, "gain"),
        ({"horizon_s": -1.0}, "horizon_s"),
        ({"camera": {"image_plane": "round"}}, "image_plane"),
        ({"X_OD": {"translation": [0.0, float("nan"), -1.5]}}, "finite"),
        ({"camera": {"focal_px": -5.0}}, "focal_px"),
        ({"target": {"points_O": [[0.0, 0.0, float("nan")]]}}, "finite"),
        ({"X_OD": {"translation": [0.0, 0.0, 1.5]}}, "in front"),
        ({"simulator_config": {"accuracy": 0.0}}, "accuracy"),
        ({"target": {"points_O": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]}}, "at least 4"),
        ({"method": "hybrid", "target": {"plane_point_indices": [0, 1, 2, 4]}}, "coplanar"),
        ({"method": "hybrid", "target": {"plane_point_indices": [0, 1, 2]}}, "at least 4"),
        ({"method": "hybrid", "estimator": "true-pose"}, "does not serve hybrid"),
        ({"method": "pbvs", "estimator": "homography"}, "does not serve pbvs"),
        ({"goal_distance_estimate_m": 0.0}, "goal_distance_estimate_m"),
        ({"sensor": {"frame_period_s": -0.1}}, "frame_period_s"),
        ({"method": "partitioned", "target": {"points_O": [[0, 0, 0], [1, 0, 0], [2, 0, 0]],
                                               "plane_point_indices": [0, 1, 2]}}, "area"),
        ({"method": "ibvs", "ibvs_depth": "guess"}, "ibvs_depth"),
        ({"method": "ibvs", "estimator": "fiore"}, "does not serve ibvs"),
    ],
)
def test_invalid_scenarios_are_rejected(overrides, message):
    """Each is refused by its field checks or, for what needs the built law, where the loop
    is built; run_task refuses it with the same message before simulating."""
    with pytest.raises(ConfigError, match=message) as checked:
        scenario = scenario_with(**overrides)
        check_scenario(scenario)
        check_buildable(scenario)
    with pytest.raises(ConfigError) as ran:
        run_task(**({"method": "pbvs", "task": "general-motion", "amount": 10.0} | overrides))
    assert str(ran.value) == str(checked.value)


@pytest.mark.parametrize("how", ["yaml", "python"])
def test_a_renamed_field_names_its_new_spelling(how):
    with pytest.raises(ConfigError, match="initial_pose_D was renamed X_DC_initial"):
        if how == "yaml":
            load_scenario(data="{initial_pose_D: {translation: [0, 0, 0.1]}}")
        else:
            scenario_with(initial_pose_D=None)


def test_unknown_override_names_the_valid_ones():
    with pytest.raises(ConfigError, match=r"unknown setting.*warp.*valid:.*gain"):
        run_task("pbvs", "general-motion", 10.0, warp=9)


def test_gain_scales_time():
    """With λ doubled every closed-loop law runs twice as fast (they are homogeneous in λ)."""
    slow = run_task("shortest-path", "general-motion", 30.0)
    fast = run_task("shortest-path", "general-motion", 30.0, gain=2.0)
    assert fast.metrics.time_to_convergence_s == pytest.approx(
        slow.metrics.time_to_convergence_s / 2, rel=1e-3)
