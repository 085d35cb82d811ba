"""Bad input through the Python API, YAML and the command line: one-line ConfigErrors, never
a traceback, and nothing that runs without bound."""

import numpy as np
import pytest

from drake_vs import cli
from drake_vs.config.scenario import ConfigError, Scenario, load_scenario, scenario_with
from drake_vs.loop.checks import check_scenario
from drake_vs.simulation.simulate import run


def _one_line_error(make) -> str:
    with pytest.raises(ConfigError) as raised:
        make()
    message = str(raised.value)
    assert message and "\n" not in message
    return message


@pytest.mark.parametrize(("fields", "named"), [
    ({"amount": "forty"}, "amount"),
    ({"amount": None}, "amount"),
    ({"gain": "2"}, "gain"),
    ({"camera": 3}, "camera"),
    ({"target": "six points"}, "target"),
    ({"stop_at_convergence": "no"}, "stop_at_convergence"),
    ({"horizon_s": True}, "horizon_s"),
    ({"X_OD": [0, 0, -1.5]}, "X_OD"),
    ({"gain": 1e7}, "gain"),
    ({"gain": float("nan")}, "gain"),
])
def test_the_python_api_names_the_field_of_a_wrong_value(fields, named):
    def validate():
        scenario_with(**fields).validate()
    assert named in _one_line_error(validate)


def test_nested_fields_are_checked_in_python_too():
    scenario = Scenario()
    scenario.sensor.latency_frames = 2.5
    assert "sensor.latency_frames" in _one_line_error(scenario.validate)
    scenario = Scenario()
    scenario.camera.focal_px = "800"
    assert "camera.focal_px" in _one_line_error(scenario.validate)


def test_numpy_numbers_stand_for_python_numbers():
    scenario = scenario_with(method="pbvs", gain=np.float32(2.0), amount=np.int64(40),
                             stop_at_convergence=np.bool_(True))
    result = run(scenario=scenario)
    assert result.metrics.termination == "converged"
    assert type(scenario.gain) is float and type(scenario.amount) is int
    reference = run(scenario=scenario_with(method="pbvs", gain=2.0, amount=40))
    assert result.metrics.time_to_convergence_s == reference.metrics.time_to_convergence_s


@pytest.mark.parametrize(("text", "named"), [
    ("{simulator_config: {integration_scheme: nonsense}}", "integration_scheme"),
    ("{simulator_config: {integration_scheme: cenic}}", "integration_scheme"),
    ("{simulator_config: {start_time: 1.0}}", "start_time"),
    ("{sensor: {frame_period_s: 0.1, noise_seed: -1}}", "noise_seed"),
    ("{X_OD: {translation: !UniformVector {min: [0, 0, -2], max: [0, 0, -1]}}}",
     "fixed pose"),
    ("{X_DC_initial: {rotation: !Uniform {}}}", "fixed pose"),
    ("{arm: {X_FC: {translation: !GaussianVector {mean: [0, 0, 0.05], stddev: [0.01]}}}}",
     "arm.X_FC"),
])
def test_yaml_that_cannot_run_is_one_line(text, named):
    assert named in _one_line_error(lambda: load_scenario(data=text).validate())


def test_a_cost_without_bound_is_refused_naming_the_field_and_the_limit():
    huge_latency = load_scenario(data="{sensor: {frame_period_s: 0.1, latency_frames: 100000000}}")
    message = _one_line_error(huge_latency.validate)
    assert "sensor.latency_frames" in message and "limits.max_memory_mib" in message
    nanosecond_frames = load_scenario(data="{sensor: {frame_period_s: 1.0e-9}}")
    message = _one_line_error(nanosecond_frames.validate)
    assert "sensor.frame_period_s" in message and "limits.max_steps" in message
    tiny_steps = load_scenario(data="{simulator_config: {max_step_size: 1.0e-9}}")
    assert "simulator_config.max_step_size" in _one_line_error(tiny_steps.validate)
    long_horizon = scenario_with(horizon_s=1e12)
    assert "horizon_s" in _one_line_error(long_horizon.validate)
    # An explicit limit lets it through (it is not run here).
    load_scenario(data="{sensor: {frame_period_s: 1.0e-5}, limits: {max_steps: 10000000}}",
                  defaults=Scenario()).validate()


def test_the_estimate_counts_what_a_run_logs():
    # 30 s at 1 ms frames: 30,000 steps; a latency just under and just over the memory limit.
    from drake_vs.config.cost import BYTES_PER_VALUE
    points = len(Scenario().target.points_O)
    per_frame = 3 * points * BYTES_PER_VALUE
    per_step = (1 + 7 + 2 * points + 6) * BYTES_PER_VALUE
    budget = 10 * 2**20 - 30_000 * per_step  # 10 MiB in all
    fits = budget // per_frame
    base = ("{sensor: {frame_period_s: 0.001, latency_frames: %d}, "
            "limits: {max_memory_mib: 10.0}}")
    load_scenario(data=base % fits).validate()
    _one_line_error(lambda: load_scenario(data=base % (fits + 1)).validate())


def test_replay_with_no_law_and_bad_output_paths_exit_2(tmp_path, capsys):
    common = ["--task", "general-motion", "--amount", "10"]
    assert cli.main(["replay", "--method", ",", *common, "--html",
                     str(tmp_path / "r.html")]) == 2
    assert "at least one law" in capsys.readouterr().err
    for path in (tmp_path / "missing" / "r.html", tmp_path, "/dev/null"):
        assert cli.main(["replay", "--method", "pbvs", *common, "--html", str(path)]) == 2
        error = capsys.readouterr().err
        assert error.startswith("drake-vs: error: cannot write results to")
        assert error.count("\n") == 1
    assert not (tmp_path / "missing").exists()


def test_a_bad_integration_scheme_on_the_command_line_exits_2(capsys):
    status = cli.main(["run", "--method", "pbvs", "--task", "general-motion", "--amount",
                       "10", "--set", "{simulator_config: {integration_scheme: rk45}}"])
    assert status == 2
    error = capsys.readouterr().err
    assert "integration_scheme" in error and error.count("\n") == 1


def test_configuration_files_that_are_not_yaml_text_are_one_line(tmp_path, capsys):
    binary = tmp_path / "binary.yaml"
    binary.write_bytes(b"\x00\x01\xff")
    listed = tmp_path / "list.yaml"
    listed.write_text("[1, 2]\n")
    common = ["run", "--method", "pbvs", "--task", "general-motion", "--amount", "10"]
    for config, expected in ((tmp_path, "not a regular file"), (binary, "not UTF-8 text"),
                             (listed, "should have been a dict")):
        assert cli.main([*common, "--config", str(config)]) == 2
        error = capsys.readouterr().err
        assert expected in error and error.count("\n") == 1
    assert cli.main([*common, "--set", "{sensor: {latency_frames: abc}}"]) == 2
    assert "sensor.latency_frames" in capsys.readouterr().err
    assert cli.main(["plot", "--method", "pbvs", "--task", "general-motion", "--amount",
                     "10", "--out", str(binary)]) == 2
    assert "is not a folder" in capsys.readouterr().err


def test_a_rendered_camera_counts_its_renders_and_their_memory():
    # The default rendered run: 30 s of frames every 1/30 s, 900 frames of 1024 × 1024.
    renders = 30 * 30 * 1024 * 1024
    base = "{sensor: {rendered: true}, limits: {max_rendered_pixels: %r}}"
    load_scenario(data=base % (renders * (1 + 1e-9))).validate()
    message = _one_line_error(lambda: load_scenario(data=base % (renders * (1 - 1e-6)))
                              .validate())
    assert "limits.max_rendered_pixels" in message and "1024 × 1024" in message
    fast = load_scenario(data="{sensor: {rendered: true, frame_period_s: 1.0e-4}}")
    assert "sensor.frame_period_s" in _one_line_error(fast.validate)
    # 4000 × 4000 pixels at 72 B each hold 1,099 MiB, over the default 1,024, for any horizon.
    large = ("{sensor: {rendered: true}, horizon_s: 0.1, camera: {image_size_px: [4000, 4000], "
             "principal_point_px: [2000, 2000]}%s}")
    message = _one_line_error(lambda: load_scenario(data=large % "").validate())
    assert "camera.image_size_px = [4000, 4000]" in message
    assert "limits.max_memory_mib" in message
    load_scenario(data=large % ", limits: {max_memory_mib: 1200}").validate()


@pytest.mark.parametrize(("camera", "named"), [
    ("{image_size_px: [640, 480]}", "v coordinate 512 must lie inside the rendered image, "
     "in (0, 480)"),
    ("{image_size_px: [1024, 1]}", "in (0, 1)"),
    ("{principal_point_px: [-3, 512]}", "u coordinate -3"),
    ("{principal_point_px: [1024, 512]}", "u coordinate 1024"),
])
def test_a_rendered_principal_point_outside_the_image_is_one_line(camera, named):
    scenario = load_scenario(data=f"{{sensor: {{rendered: true}}, camera: {camera}}}")
    message = _one_line_error(lambda: check_scenario(scenario))
    assert named in message and "camera.principal_point_px" in message
