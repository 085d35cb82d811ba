"""Running one servo loop to a termination reason, and its metrics (SPEC §2, §5)."""

from __future__ import annotations

import dataclasses as dc
import math
import time

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from pydrake.systems.framework import EventStatus

from drake_vs import metrics
from drake_vs.arm import metrics as arm_metrics
from drake_vs.arm.setup import outside_limits
from drake_vs.camera import PinholeCamera
from drake_vs.config import Scenario
from drake_vs.diagram import X_WO, ServoLoop, make_diagram
from drake_vs.geometry import (
    DegenerateGeometryError,
    rotation_from_quaternion,
    rotations_from_quaternions,
)
from drake_vs.kinematics import camera_state_rate, pose_state
from drake_vs.projection import points_in_cameras, project, project_many


@dc.dataclass
class RunResult:
    """The outcome of one run: SPEC §5 metrics and the trajectories, one row per step."""

    scenario: Scenario
    metrics: metrics.Metrics
    # Why the run ended, in words (the reason itself is metrics.termination).
    termination_message: str
    t: np.ndarray  # (n,) s
    p_WC: np.ndarray  # (n, 3) m
    q_WC: np.ndarray  # (n, 4) unit quaternions (w, x, y, z)
    image_points: np.ndarray  # (n, 2N) px, the true image (NaN: behind the camera)
    measured_image_points: np.ndarray  # (n, 2N) px, what the camera reported (noise, frames)
    V_C: np.ndarray  # (n, 6) m/s, rad/s
    s_star: np.ndarray  # (2N,) px, the goal features
    p_WD: np.ndarray  # (3,) m
    integrator_steps: int
    derivative_evaluations: int
    wall_time_s: float
    # On an arm (Scenario.arm): its metrics and joint trajectories (n, J), rad and rad/s.
    arm_metrics: arm_metrics.ArmMetrics | None = None
    joint_positions: np.ndarray | None = None
    joint_velocities: np.ndarray | None = None

    @property
    def R_WC(self) -> np.ndarray:
        """(n, 3, 3) camera orientations."""
        return rotations_from_quaternions(self.q_WC)

    def summary(self) -> dict:
        """Metrics plus integrator statistics and wall time, JSON-ready (None for NaN)."""
        data = {
            "method": self.scenario.method,
            "estimator": self.scenario.resolved_estimator(),
            "task": self.scenario.task,
            "amount": float(self.scenario.amount),
            **self.metrics.as_dict(),
            "termination_message": self.termination_message,
            "initial_feature_excursion_px": float(np.nanmax(np.linalg.norm(
                self.image_points[0].reshape(-1, 2)
                - np.asarray(self.scenario.camera.principal_point_px), axis=1))),
            "simulated_time_s": float(self.t[-1]),
            "final_mean_pixel_error_px": float(
                metrics.mean_pixel_error(self.image_points[-1:], self.s_star)[0]
            ),
            "integrator_steps": self.integrator_steps,
            "derivative_evaluations": self.derivative_evaluations,
            "wall_time_s": self.wall_time_s,
        }
        if self.arm_metrics is not None:
            data |= self.arm_metrics.as_dict()
        return {k: (None if isinstance(v, float) and not math.isfinite(v) else v)
                for k, v in data.items()}


def ideal_image(state: np.ndarray, camera: PinholeCamera, p_WP: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
    """(pixels (2N,), depths (N,)) of points p_WP seen from a camera state [q_WC, p_WC]."""
    R_WC = rotation_from_quaternion(state[:4])
    p_CP = (p_WP - state[4:7]) @ R_WC
    return project(camera, p_CP).ravel(), p_CP[:, 2]


class _Termination:
    """The per-step monitor: checks SPEC §5's termination reasons at each step's end, on the
    true camera state (never on a noisy or sampled measurement)."""

    def __init__(self, loop: ServoLoop, scenario: Scenario) -> None:
        self._state_port = loop.kinematics.GetOutputPort(loop.camera_state_port)
        self._arm = loop.arm
        # Joint limits end a run only under an unconstrained mapping (DLS); differential IK
        # keeps q within them up to the integrator's error.
        self._q_port = (loop.kinematics.GetOutputPort("joint_positions")
                        if loop.arm is not None and scenario.arm.mapping == "dls" else None)
        self._kinematics = loop.kinematics
        self._diagram = loop.diagram
        self._s_star = loop.s_star
        self._finite_image = not scenario.infinite_image_plane()
        self._stop_at_convergence = scenario.stop_at_convergence
        self._convergence_px = scenario.convergence_px
        self._camera = scenario.camera
        self._p_WP = X_WO.multiply(scenario.target.p_OP.T).T
        self._p_WO = X_WO.translation()
        self._max_distance = scenario.divergence_factor * np.linalg.norm(
            loop.X_WD.translation() - self._p_WO
        )
        self.reason = "horizon"
        self.message = f"reached the horizon of {scenario.horizon_s:g} s"

    def check(self, state: np.ndarray, t: float, q: np.ndarray | None = None
              ) -> tuple[str, str] | None:
        """The termination reason and message for a camera state (and the arm's joint
        positions q) at time t, if any."""
        if not np.all(np.isfinite(state)):
            return "diverged", f"the camera state became non-finite at t = {t:.4g} s"
        if q is not None:
            problem = outside_limits(self._arm.model, q)
            if problem is not None:
                return "joint_limit", f"{problem} at t = {t:.4g} s"
        distance = np.linalg.norm(state[4:7] - self._p_WO)
        if distance > self._max_distance:
            return "diverged", f"the camera is {distance:.3g} m from the target at t = {t:.4g} s"
        image_points, depths = ideal_image(state, self._camera, self._p_WP)
        if np.min(depths) <= 0.0:
            i = int(np.argmin(depths))
            return ("point_behind_camera",
                    f"target point {i} is at depth {depths[i]:.3g} m at t = {t:.4g} s")
        if self._finite_image and not self._camera.inside_image(image_points.reshape(-1, 2)):
            return "features_left_image", f"a feature left the image at t = {t:.4g} s"
        if self._stop_at_convergence and (
            metrics.mean_pixel_error(image_points[None, :], self._s_star)[0]
            < self._convergence_px
        ):
            return "converged", f"converged by the step ending at t = {t:.4g} s"
        return None

    def __call__(self, root_context) -> EventStatus:
        context = self._kinematics.GetMyContextFromRoot(root_context)
        state = self._state_port.Eval(context)
        q = self._q_port.Eval(context) if self._q_port is not None else None
        found = self.check(state, root_context.get_time(), q)
        if found is None:
            return EventStatus.Succeeded()
        self.reason, self.message = found
        return EventStatus.ReachedTermination(self._diagram, self.message)


def step_of(t: np.ndarray, time_s: float) -> int:
    """k such that ``time_s`` lies in the logged step [t[k-1], t[k]] (clamped to the log)."""
    return int(np.clip(np.searchsorted(t, time_s), 1, len(t) - 1))


def hermite(t: np.ndarray, x: np.ndarray, x_dot: np.ndarray, time_s: float) -> np.ndarray:
    """x at ``time_s`` between logged steps: the cubic Hermite interpolant of the step's end
    values and rates, the dense output of the integrator's own step ends. (Drake's dense
    output cannot be used here: it rejects the sub-epsilon steps that camera frames make.)
    Only rows k-1 and k of ``x`` and ``x_dot`` are read (k = ``step_of(t, time_s)``)."""
    k = step_of(t, time_s)
    t0, t1 = t[k - 1], t[k]
    h = t1 - t0
    if h <= 1e-12:
        return x[k]
    s = (time_s - t0) / h
    d0, d1 = x_dot[k - 1] * h, x_dot[k] * h
    return ((2 * s**3 - 3 * s**2 + 1) * x[k - 1] + (s**3 - 2 * s**2 + s) * d0
            + (-2 * s**3 + 3 * s**2) * x[k] + (s**3 - s**2) * d1)


def hermite_state(t: np.ndarray, state: np.ndarray, V_C: np.ndarray, time_s: float
                  ) -> np.ndarray:
    """The free camera's state [q_WC; p_WC] at ``time_s``: ``hermite`` on the bracketing
    step, with the rates of the logged twist at its two ends."""
    k = step_of(t, time_s)
    rows = slice(k - 1, k + 1)
    rates = np.array([camera_state_rate(x, v) for x, v in zip(state[rows], V_C[rows],
                                                                strict=True)])
    return hermite(t[rows], state[rows], rates, time_s)


def _advance(simulator: Simulator, loop: ServoLoop, termination: _Termination,
             horizon_s: float) -> None:
    """Initialize and advance to the horizon, turning every way a run can end into a reason.

    The monitor checks each step's end; the initial state is checked before the first step
    (a task may start with a point behind the camera or outside the image).
    """
    if loop.start_failure is not None:
        termination.reason, termination.message = "unreachable", loop.start_failure
        return
    status = termination(simulator.get_context())
    if status.severity() == EventStatus.Severity.kReachedTermination:
        return
    loop.prime_sensor(simulator.get_mutable_context())
    try:
        simulator.Initialize()
        simulator.AdvanceTo(horizon_s)
    except DegenerateGeometryError as error:
        termination.reason, termination.message = error.reason, str(error)
    except RuntimeError as error:
        # The integrator gives up (a step below its minimum size) when the state runs away
        # faster than it can resolve: the run diverged. Any other error is a bug: re-raise.
        if "step" not in str(error):
            raise
        first_line = str(error).strip().splitlines()[0]
        termination.reason, termination.message = "diverged", f"integrator failed: {first_line}"


def _trajectories(loop: ServoLoop, root_context) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Sample times and logged signals; the initial sample alone if nothing was logged."""
    logs = {name: log.FindLog(root_context) for name, log in loop.loggers.items()}
    count = min(log.num_samples() for log in logs.values())
    if count > 0:
        return (logs["state"].sample_times()[:count],
                {name: log.data()[:, :count].T for name, log in logs.items()})
    # The run ended before its first step: record the initial state (no twist was computed).
    signals = {
        "state": pose_state(loop.X_WC_initial),
        "image_points": np.full(len(loop.s_star), np.nan),
        "V_C": np.full(6, np.nan),
    }
    if loop.arm is not None:
        n = loop.arm.model.num_joints
        q = loop.arm.q_initial if loop.arm.q_initial is not None else np.full(n, np.nan)
        signals |= {"joint_positions": np.asarray(q, float),
                    "joint_velocities": np.full(n, np.nan)}
    return np.array([root_context.get_time()]), {k: v[None, :] for k, v in signals.items()}


def run(*, scenario: Scenario) -> RunResult:
    """Simulate one scenario to its termination and compute its metrics.

    Raises:
        ConfigError: if the scenario is invalid (nothing is simulated).
    """
    scenario.validate()
    wall_start = time.perf_counter()
    loop = make_diagram(scenario=scenario)
    simulator = Simulator(loop.diagram)
    ApplySimulatorConfig(scenario.simulator_config, simulator)
    termination = _Termination(loop, scenario)
    simulator.set_monitor(termination)
    integrator = simulator.get_mutable_integrator()
    _advance(simulator, loop, termination, scenario.horizon_s)
    wall_time_s = time.perf_counter() - wall_start

    t, logs = _trajectories(loop, simulator.get_context())
    state = logs["state"]
    q_WC = state[:, :4] / np.linalg.norm(state[:, :4], axis=1, keepdims=True)
    p_WC = state[:, 4:7]
    R_WC = rotations_from_quaternions(q_WC)
    camera, s_star = scenario.camera, loop.s_star
    p_WP = X_WO.multiply(scenario.target.p_OP.T).T
    image_points = project_many(camera, points_in_cameras(R_WC, p_WC, p_WP))

    if loop.arm is None:
        def state_at(time_s: float) -> np.ndarray:
            return hermite_state(t, state, logs["V_C"], time_s)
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
        path_length_ratio=metrics.path_length_ratio(p_WC),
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
    if loop.arm is not None and loop.arm.q_initial is not None:
        found_arm_metrics = _arm_metrics(loop, scenario, t, logs)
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
        integrator_steps=integrator.get_num_steps_taken(),
        derivative_evaluations=integrator.get_num_derivative_evaluations(),
        wall_time_s=wall_time_s,
        arm_metrics=found_arm_metrics,
        joint_positions=logs.get("joint_positions"),
        joint_velocities=logs.get("joint_velocities"),
    )


def _arm_metrics(loop: ServoLoop, scenario: Scenario, t: np.ndarray,
                 logs: dict[str, np.ndarray]) -> arm_metrics.ArmMetrics:
    """The arm's metrics from its logged joint trajectories (issue 8)."""
    model = loop.arm.model
    q, q_dot, V_C = logs["joint_positions"], logs["joint_velocities"], logs["V_C"]
    margins = arm_metrics.joint_limit_margins(q, model.position_lower, model.position_upper)
    k, joint = np.unravel_index(int(np.argmin(margins)), margins.shape)
    reached_at = scenario.arm.limit_reached_margin
    jacobians = np.array([model.camera_jacobian(row) for row in q])
    moved = np.all(np.isfinite(q_dot), axis=1)  # the initial-only record has no q̇

    def margin_at(time_s: float) -> float:
        q_t = hermite(t, q, q_dot, time_s)
        return float(np.min(arm_metrics.joint_limit_margins(
            q_t, model.position_lower, model.position_upper)))

    linear, angular = (arm_metrics.tracking_errors(jacobians[moved], q_dot[moved], V_C[moved])
                       if moved.any() else (np.zeros(1), np.zeros(1)))
    return arm_metrics.ArmMetrics(
        min_joint_limit_margin=float(margins[k, joint]),
        limiting_joint=int(joint) + 1,
        joint_limit_reached=bool(margins[k, joint] < reached_at),
        joint_limit_time_s=(metrics.first_crossing_time(
            t, np.min(margins, axis=1), reached_at, margin_at) if moved.any()
            else (float(t[0]) if margins[k, joint] < reached_at else None)),
        min_manipulability=arm_metrics.min_manipulability(jacobians),
        joint_path_length_rad=arm_metrics.joint_path_length(q),
        max_joint_speed_fraction=(arm_metrics.max_speed_fraction(
            q_dot[moved], model.velocity_upper) if moved.any() else 0.0),
        max_tracking_error_linear_mps=float(np.max(linear)),
        max_tracking_error_angular_radps=float(np.max(angular)),
    )
