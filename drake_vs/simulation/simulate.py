"""Running a servo loop to a termination reason, and its metrics (Gans et al. 2003).

A loop is built once and run many times: ``run`` keeps the loops it built (``ServoRunner``),
keyed by everything in the scenario but its start, and runs a scenario by setting its
initial state in that loop's context and re-initialising the simulator (pydrake never frees
a diagram of Python systems: one per run would grow the process by about 650 kB a run).
"""

from __future__ import annotations

import collections
import dataclasses as dc
import time
from collections.abc import Callable

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from pydrake.systems.framework import EventStatus

from drake_vs.config.fields import plain
from drake_vs.config.keys import config_key
from drake_vs.config.scenario import ConfigError, Scenario
from drake_vs.geometry import DegenerateGeometryError, rotations_from_quaternions
from drake_vs.interrupts import counting_ctrl_c
from drake_vs.loop import plugins
from drake_vs.loop.checks import check_scenario
from drake_vs.loop.diagram import ServoLoop, Start, make_diagram
from drake_vs.plant.kinematics import pose_state
from drake_vs.plant.projection import ideal_image, points_in_cameras, project_many
from drake_vs.plant.world import X_WO
from drake_vs.rendering.scene import in_render_thread
from drake_vs.simulation import metrics
from drake_vs.simulation.arm_metrics import arm_run_metrics
from drake_vs.simulation.dense_output import hermite, hermite_state
from drake_vs.simulation.result import RunResult
from drake_vs.simulation.termination import Termination


def loop_key(scenario: Scenario) -> str:
    """What a built loop depends on: the scenario's canonical text with its start left out."""
    return config_key(dc.replace(scenario, task=Scenario.task, amount=Scenario.amount,
                                 X_DC_initial=None))


# Told the simulated time, s, at each integrator step's end (e.g. a progress bar's update).
Progress = Callable[[float], None]


class ServoRunner:
    """A servo loop built once, with its Simulator, run from many starts.

    Args:
        scenario: a validated Scenario; its start is only the loop's default.

    Raises:
        ConfigError: when the law or the arm cannot serve the scenario.
    """

    def __init__(self, scenario: Scenario) -> None:
        # A rendered loop is built and run in the process's rendering thread: VTK's EGL
        # context works only in the thread that made it.
        self._rendered = scenario.sensor.rendered
        self.loop, self.simulator = self._in_its_thread(lambda: self._build(scenario))
        self._simulator_config = scenario.simulator_config
        self._key = loop_key(scenario)

    @staticmethod
    def _build(scenario: Scenario) -> tuple[ServoLoop, Simulator]:
        loop = make_diagram(scenario=scenario)
        return loop, Simulator(loop.diagram)

    def _in_its_thread(self, function):
        return in_render_thread(function) if self._rendered else function()

    def run(self, scenario: Scenario, progress: Progress | None = None) -> RunResult:
        """Simulate ``scenario`` (the loop's, but for its start) and compute its metrics;
        ``progress`` is called with the simulated time at each step's end."""
        if loop_key(scenario) != self._key:
            raise ValueError("this ServoRunner's loop was built for another scenario")
        return self._run(scenario, progress)

    def _run(self, scenario: Scenario, progress: Progress | None = None) -> RunResult:
        return self._in_its_thread(lambda: self._simulate(scenario, progress))

    @np.errstate(over="ignore", invalid="ignore", divide="ignore")  # reasons, not warnings
    def _simulate(self, scenario: Scenario, progress: Progress | None) -> RunResult:
        wall_start = time.perf_counter()
        loop, simulator = self.loop, self.simulator
        start = loop.start_of(scenario)
        context = simulator.get_mutable_context()
        loop.diagram.SetDefaultContext(context)
        context.SetTime(0.0)
        for logger in loop.loggers.values():
            logger.FindMutableLog(context).Clear()
        loop.set_start(context, start)
        # A fresh integrator: one that has run keeps its step-size history.
        ApplySimulatorConfig(self._simulator_config, simulator)
        termination = Termination(loop, scenario)
        simulator.set_monitor(termination if progress is None
                              else _reporting(termination, progress))
        with counting_ctrl_c():  # a law's own KeyboardInterrupt is its failure
            _advance(simulator, loop, start, termination, scenario)
        wall_time_s = time.perf_counter() - wall_start
        integrator = simulator.get_integrator()
        return _result(scenario, loop, start, termination, simulator.get_context(),
                       integrator.get_num_steps_taken(),
                       integrator.get_num_derivative_evaluations(), wall_time_s)


# Loops built so far, most recently used last: a study's runs share a few.
_RUNNERS: collections.OrderedDict[str, ServoRunner] = collections.OrderedDict()
MAX_RUNNERS = 64


def runner_for(scenario: Scenario) -> ServoRunner:
    """The built loop for ``scenario`` (built now if it is new)."""
    key = loop_key(scenario)
    runner = _RUNNERS.get(key)
    if runner is None:
        runner = _RUNNERS[key] = ServoRunner(scenario)
        if len(_RUNNERS) > MAX_RUNNERS:
            _RUNNERS.popitem(last=False)
    _RUNNERS.move_to_end(key)
    return runner


def run(*, scenario: Scenario, progress: Progress | None = None) -> RunResult:
    """Simulate one scenario to its termination and compute its metrics; ``progress``, if
    given, is called with the simulated time (s) at the end of each integrator step.

    Raises:
        ConfigError: if the scenario is invalid, or no loop can be built for it (nothing is
            simulated).
    """
    if not isinstance(scenario, Scenario):
        raise ConfigError(f"run needs a Scenario, got {type(scenario).__name__}")
    check_scenario(scenario)
    scenario = plain(scenario)  # numpy scalars as Python numbers
    plugins.check_current(scenario.method, plugins.LAW_GROUP)  # not edited since imported
    plugins.check_current(scenario.estimator, plugins.ESTIMATOR_GROUP)
    return runner_for(scenario)._run(scenario, progress)


def _reporting(termination: Termination, progress: Progress):
    """The monitor: ``termination``'s, after telling ``progress`` the step's end time."""

    def monitor(root_context) -> EventStatus:
        progress(root_context.get_time())
        return termination(root_context)

    return monitor


def _advance(simulator: Simulator, loop: ServoLoop, start: Start, termination: Termination,
             scenario: Scenario) -> None:
    """Initialize and advance to the horizon, turning every way a run can end into a reason.

    The monitor checks each step's end; the initial state is checked before the first step
    (a task may start with a point behind the camera or outside the image).
    """
    if start.failure is not None:
        termination.reason, termination.message = "unreachable", start.failure
        return
    loop.prime_sensor(simulator.get_mutable_context(), scenario)
    status = termination(simulator.get_context())
    if status.severity() == EventStatus.Severity.kReachedTermination:
        return
    try:
        simulator.Initialize()
        simulator.AdvanceTo(scenario.horizon_s)
    except DegenerateGeometryError as error:
        termination.end_by(error, simulator.get_context())
    except RuntimeError as error:  # the integrator gave up on a step; any other is a bug
        if "step" not in str(error):
            raise
        termination.end_by(error, simulator.get_context())


def _trajectories(loop: ServoLoop, start: Start, root_context
                  ) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Sample times and logged signals; the initial sample alone if nothing was logged."""
    logs = {name: log.FindLog(root_context) for name, log in loop.loggers.items()}
    count = min(log.num_samples() for log in logs.values())
    if count > 0:
        return (logs["state"].sample_times()[:count],
                {name: log.data()[:, :count].T for name, log in logs.items()})
    # The run ended before its first step: record the initial state (no twist was computed).
    signals = {
        "state": pose_state(start.X_WC_initial),
        "image_points": np.full(len(loop.s_star), np.nan),
        "V_C": np.full(6, np.nan),
    }
    if loop.arm is not None:
        n = loop.arm.model.num_joints
        q = start.q_initial if start.q_initial is not None else np.full(n, np.nan)
        signals |= {"joint_positions": np.asarray(q, float),
                    "joint_velocities": np.full(n, np.nan)}
        if "joint_torques" in loop.loggers:
            signals |= dict.fromkeys(("commanded_joint_velocities", "requested_joint_torques",
                                      "joint_torques"), np.full(n, np.nan))
    return np.array([root_context.get_time()]), {k: v[None, :] for k, v in signals.items()}


def _result(scenario: Scenario, loop: ServoLoop, start: Start, termination: Termination,
            root_context, steps: int, evaluations: int, wall_time_s: float) -> RunResult:
    """The run's trajectories from its logs, and its metrics."""
    t, logs = _trajectories(loop, start, root_context)
    state = logs["state"]
    q_WC = state[:, :4] / np.linalg.norm(state[:, :4], axis=1, keepdims=True)
    p_WC = state[:, 4:7]
    R_WC = rotations_from_quaternions(q_WC)
    camera, s_star = scenario.camera, loop.s_star
    p_WP = X_WO.multiply(scenario.target.p_OP.T).T
    image_points = project_many(camera, points_in_cameras(R_WC, p_WC, p_WP))

    if loop.arm is None:
        state_at = hermite_state(t, state, logs["V_C"])
    else:
        model = loop.arm.model

        def state_at(time_s: float) -> np.ndarray:
            q = hermite(t, logs["joint_positions"], logs["joint_velocities"], time_s)
            return pose_state(model.X_WC(q))

    def mean_error_at(time_s: float) -> float:
        uv, _ = ideal_image(state_at(time_s), camera, p_WP)
        return float(metrics.mean_pixel_error(uv[None, :], s_star)[0])

    p_WD = loop.X_WD.translation()
    run_metrics = metrics.Metrics(
        time_to_convergence_s=metrics.first_crossing_time(
            t, metrics.mean_pixel_error(image_points, s_star), scenario.convergence_px,
            mean_error_at,
        ),
        max_feature_excursion_px=metrics.max_feature_excursion_px(
            image_points, np.asarray(camera.principal_point_px)
        ),
        max_camera_excursion_m=metrics.max_camera_excursion_m(p_WC, p_WD),
        max_camera_rotation_deg=metrics.max_camera_rotation_deg(
            R_WC, loop.X_WD.rotation().matrix()
        ),
        path_length_ratio=metrics.path_length_ratio(p_WC, p_WD),
        max_path_deviation_m=metrics.max_path_deviation_m(p_WC, p_WD),
        features_left_image=metrics.features_left_image(
            image_points, np.asarray(camera.image_size_px)
        ),
        termination=termination.reason,
    )
    if run_metrics.termination == "converged" and run_metrics.time_to_convergence_s is not None:
        termination.message = (
            f"the mean pixel error fell below {scenario.convergence_px:g} px at "
            f"t = {run_metrics.time_to_convergence_s:.4f} s"
        )
    found_arm_metrics = None
    if loop.arm is not None and start.q_initial is not None:
        found_arm_metrics = arm_run_metrics(
            loop.arm.model, scenario.arm.limit_reached_margin, t, logs,
            settle_s=5.0 / scenario.arm.velocity_gain if scenario.arm.dynamics else 0.0)
        crossed_at = found_arm_metrics.joint_limit_time_s
        if termination.reason == "joint_limit" and crossed_at is not None:
            joint = loop.arm.model.joint_names[found_arm_metrics.limiting_joint - 1]
            termination.message = (f"{joint} reached its limit at t = {crossed_at:.4f} s "
                                   f"(stopped at the step's end: {termination.message})")
    return RunResult(
        scenario=scenario,
        metrics=run_metrics,
        termination_message=termination.message,
        t=t,
        p_WC=p_WC,
        q_WC=q_WC,
        image_points=image_points,
        measured_image_points=logs["image_points"],
        V_C=logs["V_C"],
        s_star=s_star,
        p_WD=p_WD,
        integrator_steps=steps,
        derivative_evaluations=evaluations,
        wall_time_s=wall_time_s,
        arm_metrics=found_arm_metrics,
        joint_positions=logs.get("joint_positions"),
        joint_velocities=logs.get("joint_velocities"),
        commanded_joint_velocities=logs.get("commanded_joint_velocities"),
        requested_joint_torques=logs.get("requested_joint_torques"),
        joint_torques=logs.get("joint_torques"),
        arm_model=None if loop.arm is None else loop.arm.model,
    )
