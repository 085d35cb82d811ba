"""The typed configuration of the eye-in-hand arm (``Scenario.arm``)."""

import dataclasses as dc
import math
import numbers

from pydrake.common.schema import Transform

from drake_vs.config.fields import fixed_pose
from drake_vs.errors import ConfigError

MAPPINGS = ("dls", "dik")
# The secondary tasks in the camera task's null space (drake_vs/arm/redundancy.py).
SECONDARY_TASKS = ("none", "gradient-projection", "large-projection")

# The PUMA 560's goal configuration (degrees): chosen by a search over the joint space for
# the one from which the most benchmark starting poses are reachable inside the limits,
# with the wrist well away from its singularity (q5 = 0); see the README's arm section.
PUMA560_GOAL_DEG = [0.0, 10.0, -190.0, 75.0, 70.0, 90.0]
# The Panda's, chosen the same way among 150 configurations drawn around Franka's "ready"
# posture (0, −45, 0, −135, 0, 90, 45) with every joint at least 15 % of its range from its
# limits: 335 of the arm study's 405 starts are reachable from it (96 of the 105 sweeps' and
# 239 of the 300 random poses'; the ready posture: 278).
PANDA_GOAL_DEG = [44.0, -23.0, 29.0, -150.0, 23.0, 52.0, -11.0]

# The bundled models (drake_vs/models/<name>.urdf) and their goal configurations.
BUNDLED_MODELS = {"puma560": PUMA560_GOAL_DEG, "panda": PANDA_GOAL_DEG}


def default_X_FC() -> Transform:
    """The camera 5 cm out along the flange's z axis, looking along it."""
    return Transform(translation=[0.0, 0.0, 0.05])


@dc.dataclass
class ArmConfig:
    """An eye-in-hand arm carrying the camera. All angles in degrees."""

    # The bundled model that carries the camera: "puma560" (6 joints) or "panda" (the
    # Franka Emika Panda, 7 joints), drake_vs/models/<model>.urdf; ignored when model_file
    # is given.
    model: str = "puma560"
    # A URDF or SDFormat file of one fixed-base serial model, instead of a bundled one.
    model_file: str | None = None
    # The name of the model's frame F that carries the camera.
    flange_frame: str = "flange"
    # The camera's pose X_FC in F; by default 5 cm out along F's z axis, looking along it.
    X_FC: Transform = dc.field(default_factory=default_X_FC)
    # The configuration at the goal pose; None: the bundled model's (PUMA560_GOAL_DEG,
    # PANDA_GOAL_DEG). A model_file needs it.
    goal_joint_positions_deg: list[float] | None = None
    # The pose of the model's base in the world (W = O, the target). None: placed so that
    # the goal configuration puts the camera exactly at the goal pose.
    X_WB: Transform | None = None
    # The initial configuration; None: inverse kinematics of the task's initial camera pose,
    # started from the goal configuration.
    initial_joint_positions_deg: list[float] | None = None
    # Override of the model's position limits: [lower, upper] per joint; None: the model's.
    position_limits_deg: list[list[float]] | None = None
    # Override of the model's velocity limits: the largest speed of each joint, either way,
    # deg/s; None: the model's. DIK keeps to them; under DLS they are only reported.
    velocity_limits_deg_s: list[float] | None = None
    # "dls": damped least squares (adaptive damping, limits not enforced: crossing one ends
    # the run as joint_limit); "dik": Drake's DoDifferentialInverseKinematics with the
    # position and velocity limits as constraints.
    mapping: str = "dls"
    # DLS: the largest damping μ_max, reached as the Jacobian's smallest singular value σ_min
    # falls to 0 (0: no damping, the exact inverse).
    dls_max_damping: float = 0.05
    # DLS: the singular value σ₀ below which damping starts: μ = μ_max √(1 − (σ_min/σ₀)²)
    # while σ_min < σ₀, else 0 (0: no damping, the exact inverse).
    dls_singular_value_threshold: float = 0.05
    # DIK: the time step Δt of its position-limit constraint q + q̇ Δt ∈ limits, s.
    dik_time_step_s: float = 0.01
    # A joint counts as having reached its limit when its margin (a fraction of its range)
    # falls to this.
    limit_reached_margin: float = 1e-3
    # True: the arm is a continuous MultibodyPlant under gravity (the model needs inertias),
    # its joint velocities tracked by computed torque, the torques clamped at their limits
    # (drake_vs.arm.dynamics); False: the joints follow the mapping's velocities exactly.
    dynamics: bool = False
    # Dynamics: the velocity loop's gain K_v, 1/s (the velocity error decays as e^(−K_v t)).
    velocity_gain: float = 40.0
    # Dynamics: override of the model's torque limits (its actuators' effort limits), N·m
    # per joint; None: the model's.
    torque_limits_Nm: list[float] | None = None
    # A joint-limit avoidance in the null space of the camera's task, on a redundant arm
    # (more than 6 joints) under DLS: "none"; "gradient-projection" (Liégeois 1977: the
    # camera does not feel it); "large-projection" (Marey and Chaumette 2010: only the
    # progress along the law's twist V_C is kept, which leaves the task more room).
    secondary_task: str = "none"
    # The joint-limit task's safe band: ρ of each joint's range in from either limit, in
    # (0, 0.5); beyond it the task pushes the joint back.
    joint_limit_activation: float = 0.1
    # The joint-limit task's blend: it reaches its full rate ρ₁ ρ of the range beyond the
    # band, ρ₁ in (0, 1].
    joint_limit_smoothing: float = 0.3
    # The joint-limit task's gain: the joint speed per radian beyond the band, 1/s.
    secondary_task_gain: float = 2.0
    # Large projection: the norms of V_C (its mixed units, m/s and rad/s) between which it
    # hands over to the classical projector [low, high]: fully classical at or below low.
    large_projection_switch: list[float] = dc.field(default_factory=lambda: [1e-3, 1e-2])

    def resolved_goal_deg(self) -> list[float] | None:
        """The goal configuration: the given one, else the bundled model's (None for a
        model_file without one, which ``validate`` refuses)."""
        if self.goal_joint_positions_deg is not None:
            return list(self.goal_joint_positions_deg)
        if self.model_file:
            return None
        return list(BUNDLED_MODELS.get(self.model, PUMA560_GOAL_DEG))

    def validate(self, num_joints: int | None = None) -> None:
        """Raise ConfigError naming the first invalid field (joint counts once known)."""
        if not self.model_file and self.model not in BUNDLED_MODELS:
            raise ConfigError(f"unknown arm.model {self.model!r}; choose one of: "
                              + ", ".join(BUNDLED_MODELS) + " (or give arm.model_file)")
        if (self.model_file and self.goal_joint_positions_deg is None
                and num_joints is not None):  # the model loads first: its faults come first
            raise ConfigError(f"arm.goal_joint_positions_deg: a model_file needs its goal "
                              f"configuration ({num_joints} angles, one per joint, degrees)")
        fixed_pose(self.X_FC, "arm.X_FC")
        if self.X_WB is not None:
            fixed_pose(self.X_WB, "arm.X_WB")
        if self.mapping not in MAPPINGS:
            raise ConfigError(f"unknown arm.mapping {self.mapping!r}; choose one of: "
                             + ", ".join(MAPPINGS))
        for name in ("dls_max_damping", "dls_singular_value_threshold"):
            value = getattr(self, name)
            if not (isinstance(value, numbers.Real) and math.isfinite(value) and value >= 0):
                raise ConfigError(f"arm.{name} must be a finite number >= 0, got {value!r}")
        if not isinstance(self.dynamics, bool):
            raise ConfigError(f"arm.dynamics must be true or false, got {self.dynamics!r}")
        for name in ("dik_time_step_s", "limit_reached_margin", "velocity_gain"):
            value = getattr(self, name)
            if not (isinstance(value, numbers.Real) and math.isfinite(value) and value > 0):
                raise ConfigError(f"arm.{name} must be a finite positive number, got {value!r}")
        self._validate_secondary_task(num_joints)
        lists = {"goal_joint_positions_deg": self.resolved_goal_deg(),
                 "initial_joint_positions_deg": self.initial_joint_positions_deg,
                 "velocity_limits_deg_s": self.velocity_limits_deg_s,
                 "torque_limits_Nm": self.torque_limits_Nm}
        for name, values in lists.items():
            if values is None:
                continue
            if not all(isinstance(v, numbers.Real) and math.isfinite(v) for v in values):
                raise ConfigError(f"arm.{name} must hold finite numbers")
            if num_joints is not None and len(values) != num_joints:
                raise ConfigError(f"arm.{name} needs {num_joints} values (one per joint), "
                                 f"got {len(values)}")
        for name in ("velocity_limits_deg_s", "torque_limits_Nm"):
            values = getattr(self, name)
            if values is not None and min(values, default=1.0) <= 0:
                raise ConfigError(f"arm.{name} must be positive")
        if self.position_limits_deg is not None:
            limits = self.position_limits_deg
            if num_joints is not None and len(limits) != num_joints:
                raise ConfigError(f"arm.position_limits_deg needs {num_joints} [lower, upper] "
                                 f"pairs, got {len(limits)}")
            for i, pair in enumerate(limits):
                if (len(pair) != 2 or not all(math.isfinite(v) for v in pair)
                        or not pair[0] < pair[1]):
                    raise ConfigError(f"arm.position_limits_deg[{i}] must be finite "
                                     f"[lower, upper] with lower < upper, got {pair}")

    def _validate_secondary_task(self, num_joints: int | None) -> None:
        """The secondary task's fields; on an arm of num_joints joints once known."""
        if self.secondary_task not in SECONDARY_TASKS:
            raise ConfigError(f"unknown arm.secondary_task {self.secondary_task!r}; choose "
                              "one of: " + ", ".join(SECONDARY_TASKS))
        ranges = {"joint_limit_activation": ("in (0, 0.5)", lambda v: 0.0 < v < 0.5),
                  "joint_limit_smoothing": ("in (0, 1]", lambda v: 0.0 < v <= 1.0),
                  "secondary_task_gain": ("> 0", lambda v: v > 0.0)}
        for name, (words, inside) in ranges.items():
            value = getattr(self, name)
            if not (isinstance(value, numbers.Real) and math.isfinite(value) and inside(value)):
                raise ConfigError(f"arm.{name} must be a finite number {words}, got {value!r}")
        switch = self.large_projection_switch
        if not (len(switch) == 2
                and all(isinstance(v, numbers.Real) and math.isfinite(v) for v in switch)
                and 0.0 <= switch[0] < switch[1]):
            raise ConfigError("arm.large_projection_switch must be finite [low, high] with "
                              f"0 <= low < high, got {switch}")
        if self.secondary_task == "none":
            return
        if self.mapping == "dik":
            raise ConfigError(f"arm.secondary_task {self.secondary_task!r} needs mapping: dls "
                              "(Drake's differential IK takes its own joint-centering cost, "
                              "not a null-space task)")
        if num_joints is not None and num_joints <= 6:
            raise ConfigError(f"arm.secondary_task {self.secondary_task!r} needs a redundant "
                              f"arm: this one has {num_joints} joints, so the camera's 6 "
                              "degrees of freedom leave no null space and the task would do "
                              "nothing")
