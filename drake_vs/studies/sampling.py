"""Random starting poses for convergence-domain studies, from a documented distribution.

Starting poses X_DC(0), relative to the goal D, come from:

- the camera centre uniform in the box [translation_min_m, translation_max_m] of D (x right,
  y down, z toward the target);
- its orientation: first aimed so that its optical axis passes through the object origin
  (with D's y axis as "down"), then turned about that axis by a roll uniform in
  [−max_roll_deg, max_roll_deg], then tilted about an axis uniform in the image plane by an
  angle uniform in [0, max_tilt_deg];
- a draw is kept only when every target point is in front of the camera and inside the
  finite image (the target in view at the start).

Each pose is drawn from its own generator seeded by (seed, index), so pose i is the same
whatever the number of poses or of workers.
"""

import dataclasses as dc
import math

import numpy as np
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.math import RigidTransform, RotationMatrix

from drake_vs.config.fields import check_fields
from drake_vs.config.scenario import Scenario
from drake_vs.errors import ConfigError
from drake_vs.plant.projection import points_in_camera, project
from drake_vs.studies.sweeps import check_count, check_seed


@dc.dataclass
class PoseSampling:
    """The distribution of starting poses (see the module docstring)."""

    # How many starting poses to draw.
    poses: int = 1500
    # The seed: pose i comes from its own generator seeded by (seed, i), so it is the same
    # whatever the number of poses or of workers.
    seed: int = 2004
    # The camera, aimed at the object origin, is turned about its optical axis by a roll
    # uniform in [−max_roll_deg, max_roll_deg], degrees (at most 180).
    max_roll_deg: float = 180.0
    # Then tilted, about an axis uniform in the image plane, by an angle uniform in
    # [0, max_tilt_deg], degrees (at most 180).
    max_tilt_deg: float = 20.0
    # The lower corner [x, y, z] of the box, in the goal frame D (x right, y down, z toward
    # the target), in which the camera centre is uniform, m.
    translation_min_m: list[float] = dc.field(default_factory=lambda: [-1.0, -1.0, -1.5])
    # The upper corner [x, y, z] of that box, m.
    translation_max_m: list[float] = dc.field(default_factory=lambda: [1.0, 1.0, 0.9])
    # Draws per pose before the region counts as empty (the target never in view).
    max_tries: int = 500

    def validate(self, prefix: str = "sampling.") -> None:
        """Raise ConfigError naming the first invalid field (``prefix``: where it is)."""
        check_fields(self, prefix)
        check_count(self.poses, f"{prefix}poses")
        check_seed(self.seed, f"{prefix}seed")
        for name in ("max_roll_deg", "max_tilt_deg"):
            value = getattr(self, name)
            if not (math.isfinite(value) and 0 <= value <= 180):
                raise ConfigError(f"{prefix}{name} must be in [0, 180], got {value!r}")
        for name in ("translation_min_m", "translation_max_m"):
            values = getattr(self, name)
            if len(values) != 3 or not all(math.isfinite(v) and abs(v) <= MAX_TRANSLATION_M
                                           for v in values):
                raise ConfigError(f"{prefix}{name} needs 3 finite values of at most "
                                  f"{MAX_TRANSLATION_M:g} m each, got {list(values)!r}")
        if any(lo > hi for lo, hi in zip(self.translation_min_m, self.translation_max_m,
                                         strict=True)):
            raise ConfigError(f"{prefix}translation_min_m > translation_max_m on some axis: "
                              "an empty translation box")
        check_count(self.max_tries, f"{prefix}max_tries", most=MAX_TRIES)


# The largest camera offset from the goal a sampling box may reach, m, and the most draws per
# pose (an empty region costs max_tries draws, about 30 µs each, before it is reported).
MAX_TRANSLATION_M = 1e4
MAX_TRIES = 100_000


@dc.dataclass(frozen=True)
class StartPose:
    """One drawn starting pose and the parameters it was drawn from."""

    index: int
    X_DC: RigidTransform
    rotation_deg: float  # the angle of R_DC: how far the start is turned from the goal
    axis: tuple[float, float, float]  # the axis of R_DC
    translation_m: tuple[float, float, float]
    distance_m: float  # from the camera centre to the object origin

    def labels(self) -> dict:
        """The pose's values in a table row (drake_vs.studies.tables.POSE_COLUMNS)."""
        return {"pose": self.index, "rotation_deg": self.rotation_deg,
                "distance_m": self.distance_m, "axis_x": self.axis[0],
                "axis_y": self.axis[1], "axis_z": self.axis[2],
                "translation_x_m": self.translation_m[0],
                "translation_y_m": self.translation_m[1],
                "translation_z_m": self.translation_m[2]}


def aim_at(direction_D: np.ndarray) -> RotationMatrix | None:
    """R_DC whose z axis points along ``direction_D``, with x perpendicular to D's y axis
    (no roll relative to the goal); None when the direction is along D's y axis."""
    z = direction_D / np.linalg.norm(direction_D)
    x = np.cross([0.0, 1.0, 0.0], z)
    if np.linalg.norm(x) < 1e-9:
        return None
    x /= np.linalg.norm(x)
    return RotationMatrix(np.column_stack([x, np.cross(z, x), z]))


def sample_pose(sampling: PoseSampling, index: int, scenario: Scenario,
                name: str = "sampling") -> StartPose:
    """Pose ``index`` of the distribution, with the target fully in view at the start.

    Raises:
        ConfigError: when ``max_tries`` draws never see the whole target (an empty region).
    """
    generator = np.random.default_rng([sampling.seed, index])
    X_OD = scenario.goal_pose()
    low, high = np.asarray(sampling.translation_min_m), np.asarray(sampling.translation_max_m)
    camera, p_OP = scenario.camera, scenario.target.p_OP
    p_DO = X_OD.inverse().translation()
    for _ in range(sampling.max_tries):
        translation = generator.uniform(low, high)
        roll = math.radians(generator.uniform(-sampling.max_roll_deg, sampling.max_roll_deg))
        tilt_direction = generator.uniform(0.0, 2.0 * math.pi)
        tilt = math.radians(generator.uniform(0.0, sampling.max_tilt_deg))
        aim = aim_at(p_DO - translation)
        if aim is None:
            continue
        R_DC = (aim @ RotationMatrix.MakeZRotation(roll)
                @ RotationMatrix(AngleAxis(tilt, [math.cos(tilt_direction),
                                                  math.sin(tilt_direction), 0.0])))
        X_DC = RigidTransform(R_DC, translation)
        X_CO = (X_OD @ X_DC).inverse()
        p_CP = points_in_camera(X_CO, p_OP)
        if np.all(p_CP[:, 2] > 0.0) and camera.inside_image(project(camera, p_CP)):
            angle_axis = R_DC.ToAngleAxis()
            return StartPose(index, X_DC, math.degrees(angle_axis.angle()),
                             tuple(angle_axis.axis().tolist()), tuple(translation.tolist()),
                             float(np.linalg.norm(X_CO.translation())))
    raise ConfigError(f"{name}: no draw in {sampling.max_tries} (max_tries) put the whole "
                      "target in view (the sampling region is empty of valid starting poses)")


def sample_poses(sampling: PoseSampling, scenario: Scenario, name: str = "sampling"
                 ) -> list[StartPose]:
    """Poses 0 … ``sampling.poses`` − 1 of the distribution, on ``scenario``'s set-up
    (``name``: the sampling's field, for the error of an empty region)."""
    return [sample_pose(sampling, index, scenario, name) for index in range(sampling.poses)]
