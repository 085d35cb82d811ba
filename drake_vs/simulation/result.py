"""One run's outcome (docs/metrics.md): its metrics, trajectories and the summary row that
studies store."""

from __future__ import annotations

import dataclasses as dc
import math

import numpy as np

from drake_vs.arm.metrics import ArmMetrics
from drake_vs.arm.model import ArmModel
from drake_vs.config.scenario import Scenario
from drake_vs.geometry import rotations_from_quaternions
from drake_vs.loop.methods import resolved_estimator
from drake_vs.simulation import metrics


@dc.dataclass
class RunResult:
    """One run's outcome: its metrics (docs/metrics.md) and trajectories, one row per step."""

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
    arm_metrics: ArmMetrics | None = None
    joint_positions: np.ndarray | None = None
    joint_velocities: np.ndarray | None = None
    # With dynamics: the mapping's joint velocities, and the torques before and after the
    # clamp at the limits (n, J), rad/s and N·m.
    commanded_joint_velocities: np.ndarray | None = None
    requested_joint_torques: np.ndarray | None = None
    joint_torques: np.ndarray | None = None
    # The arm's model, its base placed (for drawing the run).
    arm_model: ArmModel | None = None

    @property
    def R_WC(self) -> np.ndarray:
        """(n, 3, 3) camera orientations."""
        return rotations_from_quaternions(self.q_WC)

    def _accuracy(self) -> dict:
        """The final pose's error and the camera's measurement error (median and 95th
        percentile over its frames' dots, px; None for a continuous camera)."""
        distance_m, angle_deg = final_pose_error(self)
        errors = frame_measurement_errors(self)
        defined = errors[np.isfinite(errors)]
        return {"final_position_error_m": distance_m, "final_rotation_error_deg": angle_deg,
                "measurement_error_median_px": float(np.median(defined)) if len(defined)
                else None,
                "measurement_error_p95_px": float(np.percentile(defined, 95)) if len(defined)
                else None}

    def summary(self) -> dict:
        """Metrics plus integrator statistics and wall time, JSON-ready (None for NaN)."""
        data = {
            "method": self.scenario.method,
            "estimator": resolved_estimator(self.scenario),
            "task": self.scenario.task,
            "amount": float(self.scenario.amount),
            **self.metrics.as_dict(),
            "termination_message": self.termination_message,
            "initial_feature_excursion_px": metrics.max_of_defined(np.linalg.norm(
                self.image_points[0].reshape(-1, 2)
                - np.asarray(self.scenario.camera.principal_point_px), axis=1)),
            "camera_path_length_m": metrics.path_length(self.p_WC),
            "simulated_time_s": float(self.t[-1]),
            "final_mean_pixel_error_px": float(
                metrics.mean_pixel_error(self.image_points[-1:], self.s_star)[0]
            ),
            **self._accuracy(),
            "integrator_steps": self.integrator_steps,
            "derivative_evaluations": self.derivative_evaluations,
            "wall_time_s": self.wall_time_s,
        }
        if self.arm_metrics is not None:
            data |= self.arm_metrics.as_dict()
        return {k: (None if isinstance(v, float) and not math.isfinite(v) else v)
                for k, v in data.items()}


def final_pose_error(result: RunResult) -> tuple[float, float]:
    """(m, deg): the final camera pose's distance from the goal and its rotation angle."""
    R_DC = result.scenario.goal_pose().rotation().matrix().T @ result.R_WC[-1]
    # The angle from atan2(|sin|, cos): exact near 0 and π, unlike arccos of the trace.
    sine = np.linalg.norm([R_DC[2, 1] - R_DC[1, 2], R_DC[0, 2] - R_DC[2, 0],
                           R_DC[1, 0] - R_DC[0, 1]]) / 2
    cosine = (np.trace(R_DC) - 1) / 2
    return (float(np.linalg.norm(result.p_WC[-1] - result.p_WD)),
            float(np.degrees(np.arctan2(sine, cosine))))


def frame_measurement_errors(result: RunResult) -> np.ndarray:
    """The distances (px) between what the camera reported for each dot and its true image
    at the time the frame was taken, over the run's frames (empty for a continuous camera).

    Steps end at every frame time kT. A sample logged inside (kT, (k+1)T) holds frame
    k − L (L: latency); one logged at kT, at the end of the step before that frame's update,
    holds frame k − 1 − L. A frame's true image is the sample logged at its time.
    """
    period = result.scenario.sensor.resolved_frame_period_s()
    if period is None or len(result.t) < 2:
        return np.zeros(0)
    latency = result.scenario.sensor.latency_frames
    frame = result.t / period
    nearest = np.round(frame)
    at_frame = np.isclose(frame, nearest, rtol=0.0, atol=1e-6)
    index_of_frame = {round(f): i for i, f in zip(np.flatnonzero(at_frame), nearest[at_frame],
                                                  strict=True)}
    held = np.where(at_frame, nearest - 1, np.floor(frame)) - latency
    errors = []
    for i, taken_frame in enumerate(held):
        taken = index_of_frame.get(round(taken_frame))
        if taken is not None:
            difference = result.measured_image_points[i] - result.image_points[taken]
            errors.append(np.linalg.norm(difference.reshape(-1, 2), axis=1))
    return np.concatenate(errors) if errors else np.zeros(0)
