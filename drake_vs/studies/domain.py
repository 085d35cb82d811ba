"""Convergence-domain studies: every law from many random starting poses (issue 6).

Starting poses X_DC(0), relative to the goal D, come from a documented distribution:

- the camera centre uniform in the box [translation_min_m, translation_max_m] of D (x right,
  y down, z toward the target);
- its orientation: first aimed so that its optical axis passes through the object origin
  (with D's y axis as "down"), then turned about that axis by a roll uniform in
  [−max_roll_deg, max_roll_deg], then tilted about an axis uniform in the image plane by an
  angle uniform in [0, max_tilt_deg];
- a draw is kept only when every target point is in front of the camera and inside the
  finite image (the target in view at the start).

Each pose is drawn from its own generator seeded by (seed, index), so pose i is the same
whatever the number of poses or of workers. Runs use the finite image plane.
"""

import dataclasses as dc
import math
from pathlib import Path

import numpy as np
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.common.schema import Transform
from pydrake.math import RigidTransform, RotationMatrix

from drake_vs.config import ConfigError, Scenario, scenario_with
from drake_vs.methods import METHODS, check_methods
from drake_vs.projection import points_in_camera, project
from drake_vs.studies.executors import DaskConfig, RunSpec, run_campaign

OUTCOMES = ("converged", "horizon", "features_left_image", "point_behind_camera", "singular",
            "diverged")


def _finite_image_scenario() -> Scenario:
    scenario = Scenario()
    scenario.camera.image_plane = "finite"
    return scenario


@dc.dataclass
class PoseSampling:
    """The distribution of starting poses (see the module docstring)."""

    poses: int = 1500
    seed: int = 2004
    max_roll_deg: float = 180.0
    max_tilt_deg: float = 20.0
    translation_min_m: list[float] = dc.field(default_factory=lambda: [-1.0, -1.0, -1.5])
    translation_max_m: list[float] = dc.field(default_factory=lambda: [1.0, 1.0, 0.9])
    # Draws per pose before the region counts as empty (the target never in view).
    max_tries: int = 500

    def validate(self) -> None:
        if not (isinstance(self.poses, int) and self.poses >= 1):
            raise ConfigError(f"sampling.poses must be >= 1, got {self.poses!r}")
        for name in ("max_roll_deg", "max_tilt_deg"):
            value = getattr(self, name)
            if not (math.isfinite(value) and 0 <= value <= 180):
                raise ConfigError(f"sampling.{name} must be in [0, 180], got {value!r}")
        low, high = np.asarray(self.translation_min_m), np.asarray(self.translation_max_m)
        if low.shape != (3,) or high.shape != (3,) or not np.all(np.isfinite([low, high])):
            raise ConfigError("sampling.translation_min_m and translation_max_m need 3 finite "
                              "values each")
        if np.any(low > high):
            raise ConfigError("sampling: empty translation box (translation_min_m > "
                              "translation_max_m on some axis)")
        if not (isinstance(self.max_tries, int) and self.max_tries >= 1):
            raise ConfigError("sampling.max_tries must be >= 1")


@dc.dataclass(frozen=True)
class StartPose:
    """One drawn starting pose and the parameters it was drawn from."""

    index: int
    X_DC: RigidTransform
    rotation_deg: float  # the angle of R_DC: how far the start is turned from the goal
    axis: tuple[float, float, float]  # the axis of R_DC
    translation_m: tuple[float, float, float]
    distance_m: float  # from the camera centre to the object origin


def aim_at(direction_D: np.ndarray) -> RotationMatrix | None:
    """R_DC whose z axis points along ``direction_D``, with x perpendicular to D's y axis
    (no roll relative to the goal); None when the direction is along D's y axis."""
    z = direction_D / np.linalg.norm(direction_D)
    x = np.cross([0.0, 1.0, 0.0], z)
    if np.linalg.norm(x) < 1e-9:
        return None
    x /= np.linalg.norm(x)
    return RotationMatrix(np.column_stack([x, np.cross(z, x), z]))


def sample_pose(sampling: PoseSampling, index: int, scenario: Scenario) -> StartPose:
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
    raise ConfigError(f"sampling: no draw in {sampling.max_tries} put the whole target in view "
                      "(the sampling region is empty of valid starting poses)")


@dc.dataclass
class DomainStudy:
    """Every law from ``sampling.poses`` random starting poses."""

    methods: list[str] = dc.field(default_factory=lambda: list(METHODS))
    # The set-up shared by every run (the finite image plane by default).
    scenario: Scenario = dc.field(default_factory=_finite_image_scenario)
    sampling: PoseSampling = dc.field(default_factory=PoseSampling)
    # Run the pose-based laws on the true pose (Fiore's estimate is exact on noise-free data
    # and three times as costly); False keeps the scenario's estimator.
    oracle_pose: bool = True
    # Bins of the success maps: rotation angle (deg) and distance to the target (m).
    map_rotation_bins: int = 6
    map_distance_bins: int = 6

    def validate(self) -> None:
        check_methods(self.methods)
        self.sampling.validate()
        self.scenario.validate()

    def poses(self) -> list[StartPose]:
        return [sample_pose(self.sampling, i, self.scenario)
                for i in range(self.sampling.poses)]

    def estimator_for(self, method: str) -> str:
        if self.oracle_pose and "true" in METHODS[method].estimators:
            return "true"
        return self.scenario.estimator

    def run_scenario(self, method: str, pose: StartPose) -> Scenario:
        """The Scenario of one run (what ``RunSpec.scenario`` rebuilds on a worker)."""
        return scenario_with(self.scenario, method=method,
                             estimator=self.estimator_for(method),
                             X_DC_initial=Transform(pose.X_DC))


POSE_COLUMNS = ["pose", "rotation_deg", "distance_m", "axis_x", "axis_y", "axis_z",
                "translation_x_m", "translation_y_m", "translation_z_m"]


def run_domain_study(study: DomainStudy, *, results_dir: Path, dask: DaskConfig,
                     client=None, on_result=None) -> list[dict]:
    """Run the study (cached, resumable) and return one row per (pose, law).

    Raises:
        ConfigError: for an invalid study, before anything runs.
    """
    from pydrake.common.yaml import yaml_dump_typed

    from drake_vs.studies.benchmark import TABLE_COLUMNS, code_fingerprint

    study.validate()
    dask.validate()
    for method in study.methods:  # every law can run on this set-up
        scenario_with(study.scenario, method=method,
                      estimator=study.estimator_for(method)).validate()
    poses = study.poses()
    base = yaml_dump_typed(study.scenario)
    runs = [(pose, method, RunSpec.make(base, method=method,
                                        estimator=study.estimator_for(method),
                                        X_DC_initial=pose.X_DC.GetAsMatrix4().tolist()))
            for pose in poses for method in study.methods]
    records = run_campaign([spec for _, _, spec in runs], results_dir=results_dir,
                           config=dask, label="domain", client=client, on_result=on_result)
    fingerprint = code_fingerprint()
    rows = []
    for pose, method, spec in runs:
        key = spec.key(fingerprint)
        record = records[key]
        row = {"pose": pose.index, "rotation_deg": pose.rotation_deg,
               "distance_m": pose.distance_m, "axis_x": pose.axis[0], "axis_y": pose.axis[1],
               "axis_z": pose.axis[2], "translation_x_m": pose.translation_m[0],
               "translation_y_m": pose.translation_m[1],
               "translation_z_m": pose.translation_m[2]}
        row |= {column: record.get(column) for column in TABLE_COLUMNS if column != "key"}
        row["method"], row["key"] = method, key
        rows.append(row)
    return rows


def wilson_interval(successes: int, trials: int, z: float = 1.959964) -> tuple[float, float]:
    """The 95 % Wilson score interval of a success rate."""
    if trials == 0:
        return (math.nan, math.nan)
    p = successes / trials
    denominator = 1 + z * z / trials
    centre = (p + z * z / (2 * trials)) / denominator
    half = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / denominator
    return (max(0.0, centre - half), min(1.0, centre + half))


@dc.dataclass
class LawSummary:
    """One law's outcome over the poses."""

    method: str
    runs: int
    successes: int
    rate: float
    interval: tuple[float, float]
    time_quantiles: tuple[float, float, float]  # 10 %, 50 %, 90 % of converged runs, s
    path_ratio_quantiles: tuple[float, float, float]
    outcomes: dict[str, int]


def summarise(rows: list[dict], methods: list[str]) -> list[LawSummary]:
    """Success rate with its 95 % interval, distributions and failure reasons, per law."""
    summaries = []
    for method in methods:
        mine = [r for r in rows if r["method"] == method]
        converged = [r for r in mine if r["termination"] == "converged"]
        times = [r["time_to_convergence_s"] for r in converged
                 if r["time_to_convergence_s"] is not None]
        ratios = [r["path_length_ratio"] for r in converged if r["path_length_ratio"] is not None]

        def quantiles(values):
            return tuple(float(np.quantile(values, q)) for q in (0.1, 0.5, 0.9)) \
                if values else (math.nan,) * 3

        summaries.append(LawSummary(
            method, len(mine), len(converged), len(converged) / len(mine) if mine else math.nan,
            wilson_interval(len(converged), len(mine)), quantiles(times), quantiles(ratios),
            {outcome: sum(r["termination"] == outcome for r in mine) for outcome in OUTCOMES}))
    return summaries


def success_map(rows: list[dict], method: str, rotation_edges: np.ndarray,
                distance_edges: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(success fraction, counts) per (rotation bin, distance bin); NaN for an empty bin."""
    mine = [r for r in rows if r["method"] == method]
    rotation = np.array([r["rotation_deg"] for r in mine])
    distance = np.array([r["distance_m"] for r in mine])
    success = np.array([r["termination"] == "converged" for r in mine], dtype=float)
    counts, _, _ = np.histogram2d(rotation, distance, [rotation_edges, distance_edges])
    hits, _, _ = np.histogram2d(rotation, distance, [rotation_edges, distance_edges],
                                weights=success)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(counts > 0, hits / counts, np.nan), counts
