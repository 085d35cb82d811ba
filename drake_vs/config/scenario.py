"""The typed configuration of one run: the ``Scenario`` dataclass and its YAML loader.

Defaults are the standard set-up (docs/setup.md). Layering follows Drake's idiom: defaults, then
a YAML file, then YAML override text, each through ``pydrake.common.yaml.yaml_load_typed``.
"""

import dataclasses as dc
import math
from pathlib import Path
from typing import Any

from pydrake.common.schema import Transform
from pydrake.common.yaml import yaml_dump
from pydrake.math import RigidTransform
from pydrake.systems.analysis import SimulatorConfig

from drake_vs.config.arm import ArmConfig
from drake_vs.config.camera import PinholeCamera, Target
from drake_vs.config.command_shaping import AdaptiveGainConfig, VelocityLimits
from drake_vs.config.cost import Limits, check_cost, estimate_cost
from drake_vs.config.fields import check_fields, fixed_pose, plain
from drake_vs.config.sensor import Calibration, Sensor
from drake_vs.config.simulator import check_simulator_config, default_simulator_config
from drake_vs.config.tasks import TASKS, check_task
from drake_vs.config.yaml_layers import layer_yaml, renamed_field_error
from drake_vs.errors import ConfigError

# The depths at which IBVS's interaction matrix is taken (drake_vs.control.ibvs).
IBVS_DEPTH_MODES = ("current", "desired", "mean")

def default_X_OD() -> Transform:
    """The standard goal (docs/setup.md): fronto-parallel, 1.5 m from the target, its optical
    axis through the target's origin."""
    return Transform(translation=[0.0, 0.0, -1.5])


@dc.dataclass
class Scenario:
    """Everything that defines one servoing run (docs/setup.md, docs/tasks.md,
    docs/metrics.md)."""

    # The control law, by name (docs/laws/index.md): pbvs, shortest-path, hybrid, deguchi,
    # ibvs, 2.5d or partitioned.
    method: str = "shortest-path"
    # The task, by name (docs/tasks.md): optical-axis-rotation, optical-axis-translation,
    # y-axis-rotation, feature-plane-rotation or general-motion.
    task: str = "general-motion"
    # The task's amount, in its unit: metres for optical-axis-translation (positive: toward
    # the target), degrees for the others; each task has its valid range (docs/tasks.md).
    amount: float = 40.0
    # λ, 1/s, for every axis of the law.
    gain: float = 1.0
    # Pose estimator: "auto" (Fiore's for the position-based laws and Deguchi's, as the
    # paper; the homography for the hybrid and 2.5-D laws; none for IBVS and partitioned),
    # or "true-pose" (the exact pose; formerly "true"), "fiore", "refined" (Fiore's pose
    # refined on the reprojection error), "homography", "none" (docs/laws/index.md).
    estimator: str = "auto"
    # The hybrid and 2.5-D laws' estimate d̂* of the plane's distance from the goal, m;
    # None: exact.
    goal_distance_estimate_m: float | None = None
    # d̂* is that estimate (or the exact value) times this: an error of the estimate.
    goal_distance_scale: float = 1.0
    # IBVS's interaction matrix: at the "current" (true) depths, the "desired" ones, or "mean".
    ibvs_depth: str = "current"
    # How the camera measures: frame period, latency and pixel noise (docs/camera-realism.md);
    # by default continuous and ideal, as in the paper.
    sensor: Sensor = dc.field(default_factory=Sensor)
    # Errors of the intrinsics that the estimators and laws assume (docs/camera-realism.md);
    # none by default.
    calibration: Calibration = dc.field(default_factory=Calibration)
    # The camera's true intrinsics and its image plane; by default the standard camera
    # (docs/setup.md).
    camera: PinholeCamera = dc.field(default_factory=PinholeCamera)
    # The observed points; by default the standard target (docs/setup.md).
    target: Target = dc.field(default_factory=Target)
    # The goal pose X_OD of the camera in the target frame O (W = O); by default
    # fronto-parallel, 1.5 m from the target, its optical axis through the target's origin.
    X_OD: Transform = dc.field(default_factory=default_X_OD)
    # The initial camera pose X_DC(0) in the goal frame D; None for the task's initial pose
    # at its amount (docs/tasks.md). When given, task and amount only label the run (and
    # the task still chooses the image plane when camera.image_plane is "task").
    X_DC_initial: Transform | None = None
    # Simulated horizon, s.
    horizon_s: float = 30.0
    # Convergence: mean pixel distance to the goal features below this, px.
    convergence_px: float = 1.0
    # End the run when it converges (convergence_px); False runs on to the horizon.
    stop_at_convergence: bool = True
    # "diverged" once the camera is farther from the target than this × the goal distance.
    divergence_factor: float = 100.0
    # The integrator (Drake's SimulatorConfig); by default runge_kutta5, max step 0.1 s,
    # accuracy 1e-4 (docs/setup.md).
    simulator_config: SimulatorConfig = dc.field(default_factory=default_simulator_config)
    # None: the camera is a free body driven by V_C (the paper). Otherwise the camera rides
    # on the flange of this arm: V_C is mapped to joint velocities.
    arm: ArmConfig | None = None
    # The most this run may cost (integrator steps, memory); a scenario that could cost more
    # is refused before it runs (drake_vs.config.cost).
    limits: Limits = dc.field(default_factory=Limits)
    # Speed limits on the law's twist, which scale the whole twist to keep its direction
    # (docs/command-shaping.md); null: none.
    saturation: VelocityLimits | None = None
    # ViSP's adaptive gain λ(‖e‖) in place of the constant gain, e the law's error
    # (docs/command-shaping.md); null: the constant gain.
    adaptive_gain: AdaptiveGainConfig | None = None

    def goal_pose(self) -> RigidTransform:
        """X_OD as a RigidTransform."""
        return self.X_OD.GetDeterministicValue()

    def assumed_camera(self) -> PinholeCamera:
        """The intrinsics that the estimators and laws use (calibration errors applied)."""
        return self.calibration.assumed(self.camera)

    def law_arguments(self) -> dict:
        """The keyword arguments that a law from outside the package may take
        (docs/own-law.md): the goal, the gain, and the assumed camera and target."""
        return {"X_OD": self.goal_pose(), "gain": self.law_gain(),
                "camera": self.assumed_camera(), "target": self.target}

    def law_gain(self) -> float:
        """The gain the law is built with: 1 under the adaptive gain, which scales its twist
        (every law's twist is linear in its gain), else ``gain``."""
        return 1.0 if self.adaptive_gain is not None else self.gain

    def infinite_image_plane(self) -> bool:
        """Whether leaving the finite image is allowed to continue the run."""
        if self.camera.image_plane == "task":
            return TASKS[self.task].infinite_image_plane
        return self.camera.image_plane == "infinite"

    def validate(self) -> None:
        """Raise ConfigError naming the first invalid field: each part checks its own fields.

        What needs the laws, estimators and renderer (the method's name, the estimator that
        serves it, the rendered goal) is checked by ``drake_vs.loop.checks.check_scenario``;
        what needs a built system (the law's demands on the target and goal, the arm's
        model and reach) where the loop is built (``drake_vs.loop.diagram``)."""
        check_fields(self)
        self.check_values()

    def check_values(self) -> None:
        """``validate`` after the fields' types are checked (``check_fields``): each part's
        values, then the Scenario's own."""
        check_task(self.task, float(self.amount))
        self.camera.validate()
        self.target.validate()
        self.sensor.validate()
        self.calibration.validate()
        self._check_own_numbers()
        check_simulator_config(self.simulator_config)
        if self.X_DC_initial is not None:
            fixed_pose(self.X_DC_initial, "X_DC_initial")
        if not fixed_pose(self.X_OD, "X_OD").inverse().translation()[2] > 0.0:
            raise ConfigError("X_OD: the target origin must be in front of the goal camera")
        if self.arm is not None:  # its fields (the model and its reach: where it is built)
            self.arm.validate()
        if self.saturation is not None:
            self.saturation.validate()
        if self.adaptive_gain is not None:
            self.adaptive_gain.validate()
            if self.adaptive_gain.gain_at_zero > MAX_GAIN:
                raise ConfigError(f"adaptive_gain.gain_at_zero must be at most {MAX_GAIN:g} "
                                  f"1/s, got {self.adaptive_gain.gain_at_zero:g}")
        self._check_cost()

    def _check_own_numbers(self) -> None:
        """Raise ConfigError for a field of the Scenario itself out of its range."""
        if self.ibvs_depth not in IBVS_DEPTH_MODES:
            raise ConfigError(f"unknown ibvs_depth {self.ibvs_depth!r}; choose one of: "
                              + ", ".join(IBVS_DEPTH_MODES))
        if not (math.isfinite(self.goal_distance_scale) and self.goal_distance_scale > 0):
            raise ConfigError(f"goal_distance_scale must be > 0, got {self.goal_distance_scale}")
        if self.goal_distance_estimate_m is not None and not (
            math.isfinite(self.goal_distance_estimate_m) and self.goal_distance_estimate_m > 0
        ):
            raise ConfigError("goal_distance_estimate_m must be a finite positive distance, "
                              f"got {self.goal_distance_estimate_m!r}")
        positive = {
            "gain": self.gain,
            "horizon_s": self.horizon_s,
            "convergence_px": self.convergence_px,
            "divergence_factor": self.divergence_factor,
            "simulator_config.max_step_size": self.simulator_config.max_step_size,
            "simulator_config.accuracy": self.simulator_config.accuracy,
        }
        for name, value in positive.items():
            if not (math.isfinite(value) and value > 0):
                raise ConfigError(f"{name} must be a finite positive number, got {value!r}")
        if self.gain > MAX_GAIN:
            raise ConfigError(f"gain must be at most {MAX_GAIN:g} 1/s (a time constant of "
                              f"{1 / MAX_GAIN:g} s), got {self.gain:g}")

    def _check_cost(self) -> None:
        """Refuse a run that could cost more than ``limits`` (drake_vs.config.cost)."""
        self.limits.validate()
        sensor = self.sensor
        joints = 0 if self.arm is None else len(self.arm.resolved_goal_deg() or [])
        check_cost(estimate_cost(horizon_s=self.horizon_s,
                                 max_step_size_s=self.simulator_config.max_step_size,
                                 frame_period_s=sensor.resolved_frame_period_s(),
                                 latency_frames=sensor.latency_frames,
                                 points=len(self.target.points_O), joints=joints,
                                 image_size_px=(tuple(self.camera.image_size_px)
                                                if sensor.rendered else None)),
                   self.limits)

# The largest gain λ a scenario may set, 1/s: beyond it a run's time constant falls towards
# the integrator's smallest steps.
MAX_GAIN = 1e6


def load_scenario(
    *,
    filename: str | Path | None = None,
    data: str | None = None,
    defaults: Scenario | None = None,
) -> Scenario:
    """Layer a YAML file, then YAML text, over ``defaults`` (a fresh Scenario if None).

    Raises:
        ConfigError: for an unreadable file, an unknown field or a value of the wrong type.
    """
    return layer_yaml(Scenario, defaults if defaults is not None else Scenario(),
                      filename=filename, texts=() if data is None else (data,))


def scenario_with(base: Scenario | None = None, **overrides: Any) -> Scenario:
    """A Scenario with fields replaced; a dict value for a nested config is merged into it.

    Raises:
        ConfigError: for a field the Scenario does not have, or a value of the wrong type.
    """
    scenario = base if base is not None else Scenario()
    fields = {field.name for field in dc.fields(Scenario)}
    unknown = sorted(set(overrides) - fields)
    renamed = renamed_field_error(unknown)
    if renamed is not None:
        raise renamed
    if unknown:
        raise ConfigError(
            f"unknown setting(s) {', '.join(unknown)}; valid: {', '.join(sorted(fields))}"
        )
    nested = {key: plain(value) for key, value in overrides.items() if isinstance(value, dict)}
    direct = {key: value for key, value in overrides.items() if key not in nested}
    scenario = plain(dc.replace(scenario, **direct))
    if nested:
        try:
            text = yaml_dump(nested)
        except Exception as error:  # PyYAML's RepresenterError: an object, a set ...
            detail = next((str(arg) for arg in error.args if isinstance(arg, str)),
                          type(error).__name__)
            raise ConfigError(f"a setting in {', '.join(sorted(nested))} is not a YAML "
                              f"value: {detail}") from None
        scenario = load_scenario(data=text, defaults=scenario)
    return scenario
