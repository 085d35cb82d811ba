"""The example law (examples/drake_vs_example) through ``drake-vs run``: by its entry-point
name and by its path, with the built-in and the example estimator, on the free camera and on
the arm (docs/own-law.md)."""

from pathlib import Path

import pytest
from support.own_law import ESTIMATOR, ESTIMATOR_PATH, LAW, LAW_PATH, run_json

from drake_vs.config.scenario import scenario_with
from drake_vs.simulation.simulate import run

ARM_SCENE = Path(__file__).resolve().parents[2] / "experiments" / "arm_scene.yaml"
ROTATION = ("--task", "optical-axis-rotation", "--amount", "90")


@pytest.fixture(scope="module")
def pbvs() -> dict:
    """PBVS's metrics on a 90° optical-axis rotation."""
    return run(scenario=scenario_with(method="pbvs", task="optical-axis-rotation",
                                      amount=90.0)).summary()


@pytest.mark.parametrize("method", [LAW, LAW_PATH])
@pytest.mark.parametrize("estimator", [None, ESTIMATOR, ESTIMATOR_PATH])
def test_twice_the_gain_converges_in_half_the_time(capsys, pbvs, method, estimator):
    # PBVS's closed loop is V_C = λ e(x): twice the gain runs the same path in half the time.
    chosen = ("--estimator", estimator) if estimator else ()
    metrics = run_json(capsys, "--method", method, *ROTATION, *chosen)
    assert metrics["method"] == method
    assert metrics["estimator"] == (estimator or "fiore")
    assert metrics["termination"] == pbvs["termination"] == "converged"
    assert metrics["time_to_convergence_s"] == pytest.approx(
        pbvs["time_to_convergence_s"] / 2.0, rel=1e-3)
    assert metrics["max_feature_excursion_px"] == pytest.approx(
        pbvs["max_feature_excursion_px"], rel=1e-6)
    assert metrics["max_camera_rotation_deg"] == pytest.approx(90.0, rel=1e-9)


def test_the_example_estimator_gives_fiores_runs(capsys):
    fiore = run_json(capsys, "--method", "pbvs", "--task", "general-motion", "--amount", "60")
    example = run_json(capsys, "--method", "pbvs", "--task", "general-motion", "--amount", "60",
                       "--estimator", ESTIMATOR)
    assert example["estimator"] == ESTIMATOR
    for name in ("time_to_convergence_s", "max_feature_excursion_px", "path_length_ratio",
                 "integrator_steps", "termination"):
        assert example[name] == fiore[name], name


def test_on_the_arm_the_law_runs_and_converges(capsys):
    on_the_arm = ("--task", "general-motion", "--amount", "60", "--config", str(ARM_SCENE))
    metrics = run_json(capsys, "--method", LAW, *on_the_arm)
    pbvs = run_json(capsys, "--method", "pbvs", *on_the_arm)
    assert metrics["termination"] == "converged", metrics["termination_message"]
    # The arm follows V_C exactly away from its singularities (damped least squares).
    assert metrics["time_to_convergence_s"] == pytest.approx(
        pbvs["time_to_convergence_s"] / 2.0, rel=1e-3)
    assert metrics["joint_limit_reached"] is False
    assert metrics["min_joint_limit_margin"] > 0.0
    # A straight camera path, as PBVS's: on the arm too, the camera centre goes straight.
    assert metrics["path_length_ratio"] == pytest.approx(1.0, abs=1e-6)
