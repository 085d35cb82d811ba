"""Degenerate geometry at a trial stage of a step: the step is rejected, never the run
(drake_vs.plant.trial_stages), and a state-only output never keeps a rejected trial's value."""

import contextlib
import math
import signal

import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.framework import DiagramBuilder, LeafSystem

from drake_vs.config.scenario import load_scenario, scenario_with
from drake_vs.geometry import DegenerateGeometryError
from drake_vs.plant.kinematics import CameraKinematics, pose_from_state
from drake_vs.plant.trial_stages import TrialStages
from drake_vs.simulation.simulate import ServoRunner, run


class _ApproachPlane(LeafSystem):
    """v_z = −λ (z − z_goal) for a camera moving along W's z, which is undefined (raises)
    below ``undefined_below``: ż = −λ (z − z_goal), so z(t) = z_goal + (z₀ − z_goal) e^{−λt}."""

    def __init__(self, z_goal: float, undefined_below: float) -> None:
        super().__init__()
        self._z_goal, self._undefined_below = z_goal, undefined_below
        self.evaluations = 0
        self._X_WC = self.DeclareAbstractInputPort("X_WC",
                                                   AbstractValue.Make(RigidTransform()))
        self.DeclareVectorOutputPort("V_C", 6, self._calc)

    def _calc(self, context, output) -> None:
        # A stale X_WC after a rejected step would give NaN at every retry, without end.
        self.evaluations += 1
        assert self.evaluations < 10**4, "the integrator stalled"
        z = self._X_WC.Eval(context).translation()[2]
        if z < self._undefined_below:
            raise DegenerateGeometryError(f"undefined at z = {z:.3g}", reason="singular")
        output.SetFromVector([0, 0, -(z - self._z_goal), 0, 0, 0])


def _simulate(z_goal: float, undefined_below: float, horizon_s: float, **config):
    builder = DiagramBuilder()
    kinematics = builder.AddSystem(CameraKinematics(
        X_WC_initial=RigidTransform([0.0, 0.0, 1.0])))
    law = builder.AddSystem(_ApproachPlane(z_goal, undefined_below))
    builder.Connect(kinematics.GetOutputPort("X_WC"), law.get_input_port())
    builder.Connect(law.get_output_port(), kinematics.GetInputPort("V_C"))
    simulator = Simulator(builder.Build())
    ApplySimulatorConfig(SimulatorConfig(integration_scheme="runge_kutta5", **config),
                         simulator)
    simulator.Initialize()
    simulator.AdvanceTo(horizon_s)
    context = kinematics.GetMyContextFromRoot(simulator.get_context())
    return simulator, context.get_continuous_state_vector().CopyToVector()


def test_a_trial_stage_past_the_degenerate_set_shrinks_the_step():
    # z → 0 from 1; a 30 s trial step overshoots below −0.5, where the law is undefined.
    simulator, state = _simulate(0.0, -0.5, 8.0, max_step_size=30.0, accuracy=1e-6)
    assert simulator.get_context().get_time() == 8.0
    assert simulator.get_integrator().get_num_step_shrinkages_from_error_control() > 0
    assert state[6] == pytest.approx(math.exp(-8.0), abs=1e-6)
    assert state[6] > -0.5


def _runner_undefined_near_the_goal(scenario, radius: float) -> ServoRunner:
    """A PBVS loop whose law is undefined (singular) within ``radius`` of the goal."""
    runner = ServoRunner(scenario)
    controller = runner.loop.controller
    law = controller.velocity

    def undefined_near_the_goal(X_CO, X_CD):
        if np.linalg.norm(X_CD.translation()) < radius:
            raise DegenerateGeometryError("undefined near the goal", reason="singular")
        return law(X_CO, X_CD)

    controller.velocity = undefined_near_the_goal
    return runner


def test_a_trajectory_that_reaches_degenerate_geometry_ends_with_its_reason():
    # PBVS moves the camera centre straight to the goal, its distance d(t) = d₀ e^{−λt}; a
    # law made undefined within r of the goal ends the run where d = r: t = ln(d₀ / r) / λ.
    scenario = scenario_with(PBVS, stop_at_convergence=False)
    radius = 0.1
    runner = _runner_undefined_near_the_goal(scenario, radius)
    result = runner.run(scenario)
    distance = np.linalg.norm(result.p_WC[0] - result.p_WD)
    assert result.metrics.termination == "singular", result.termination_message
    assert "no step past it" in result.termination_message
    assert result.t[-1] == pytest.approx(math.log(distance / radius), abs=1e-5)


@contextlib.contextmanager
def _at_most(seconds: int):
    """Fail, rather than hang, when the block takes longer than ``seconds``."""
    def expire(signum, frame):
        raise TimeoutError(f"still running after {seconds} s")
    previous = signal.signal(signal.SIGALRM, expire)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


def test_a_frame_that_makes_the_law_undefined_ends_the_run_at_the_frame():
    # With a frame period the law reads a held image: once a frame makes it undefined, it is
    # undefined at the first stage of every step from that frame's time, the accepted state
    # itself, so no retry can help; the run ends at that frame (it used to retry for ever).
    period = 0.1
    scenario = scenario_with(PBVS, stop_at_convergence=False, sensor={"frame_period_s": period})
    radius = 0.1
    runner = _runner_undefined_near_the_goal(scenario, radius)
    with _at_most(60):
        result = runner.run(scenario)
    assert result.metrics.termination == "singular", result.termination_message
    frames = result.t[-1] / period
    assert frames == pytest.approx(round(frames), abs=1e-9)  # at a frame's time
    distances = np.linalg.norm(result.p_WC - result.p_WD, axis=1)
    assert distances[-1] < radius < distances[-2]  # the first frame within the radius


def test_trial_stages_keep_the_first_cause_over_a_non_finite_consequence():
    stages = TrialStages()

    class _Context:
        def __init__(self, t):
            self.t = t

        def get_time(self):
            return self.t

    def raising(reason):
        def rate():
            raise DegenerateGeometryError(reason, reason=reason)
        return rate

    out = stages.derivatives(_Context(1.0), raising("point_behind_camera"), 3)
    assert np.all(np.isnan(out)) and out.shape == (3,)
    stages.derivatives(_Context(2.0), raising("diverged"), 3)
    assert stages.fault.reason == "point_behind_camera" and stages.fault.time_s == 1.0

    def singular_svd():
        return np.linalg.svd(np.full((3, 3), np.nan))
    stages.clear()
    stages.derivatives(_Context(0.5), singular_svd, 3)
    assert stages.fault.reason == "singular"


def test_pose_from_state_refuses_a_state_that_is_not_finite():
    with pytest.raises(DegenerateGeometryError) as raised:
        pose_from_state(np.array([np.nan, 0, 0, 0, 0, 0, 1.0]))
    assert raised.value.reason == "diverged"
    with pytest.raises(DegenerateGeometryError):
        pose_from_state(np.array([0, 0, 0, 0, 0, 0, 1.0]))
    # A huge but finite quaternion is a rotation: normalised without overflow.
    X = pose_from_state(np.array([1e300, 1e300, 0, 0, 1.0, 2.0, 3.0]))
    expected = np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]], dtype=float)
    np.testing.assert_allclose(X.rotation().matrix(), expected, atol=1e-12)


PBVS = scenario_with(method="pbvs", task="general-motion", amount=40.0)


@pytest.fixture(scope="module")
def fine_step_pbvs():
    """PBVS on general motion 40° with steps of at most 1 ms: the reference."""
    return run(scenario=load_scenario(
        data="{simulator_config: {max_step_size: 0.001}}", defaults=PBVS))


@pytest.mark.parametrize("override", ["{simulator_config: {max_step_size: 30.0}}",
                                      "{simulator_config: {max_step_size: 5.0}}"])
def test_a_large_step_gives_the_fine_step_answer(fine_step_pbvs, override):
    result = run(scenario=load_scenario(data=override, defaults=PBVS))
    assert fine_step_pbvs.metrics.termination == "converged"
    assert result.metrics.termination == "converged", result.termination_message
    assert result.metrics.time_to_convergence_s == pytest.approx(
        fine_step_pbvs.metrics.time_to_convergence_s, rel=1e-3)


def test_a_high_gain_gives_the_fine_step_answer_scaled(fine_step_pbvs):
    # PBVS's closed loop is linear in λ t: λ = 1000 converges 1000 times sooner.
    result = run(scenario=scenario_with(PBVS, gain=1000.0))
    assert result.metrics.termination == "converged", result.termination_message
    assert result.metrics.time_to_convergence_s == pytest.approx(
        fine_step_pbvs.metrics.time_to_convergence_s / 1000.0, rel=1e-3)


def test_a_fixed_step_through_degenerate_geometry_ends_as_diverged():
    result = run(scenario=load_scenario(
        data="{simulator_config: {use_error_control: false, max_step_size: 3.0}}",
        defaults=PBVS))
    assert result.metrics.termination == "diverged"
    assert "without error control" in result.termination_message
    assert "\n" not in result.termination_message
