"""The paper's motivation, measured: every law on an eye-in-hand PUMA 560 (issue 8).

The paper argues (abstract, Secs. I and VII) that image-based and partitioned laws drive the
camera on Cartesian paths that take a robot to its joint limits, while the shortest-path law
"avoids the limits in most cases". This study runs every law, on the benchmark's task
sweeps and on random starting poses, with the camera on the flange of a PUMA 560 whose
joint velocities come from the law's twist by damped least squares (limits not enforced:
a run that crosses one ends as ``joint_limit``), and counts the runs that reach a limit.

The scene is the standard set-up scaled by ``scene_scale`` (target, goal distance and the
translation task's amounts): a pinhole image is unchanged when the whole scene scales, and
every law here is scale-equivariant, so the free-camera benchmark carries over exactly,
while the camera's paths fit the PUMA's 0.9 m reach. A start the arm cannot reach within
its limits ends as ``unreachable`` (nothing simulated) and is left out of the fractions.
"""

import dataclasses as dc
import math
import time
from pathlib import Path
from typing import TYPE_CHECKING

from pydrake.common.schema import Transform
from pydrake.math import RigidTransform

from drake_vs.arm.config import ArmConfig
from drake_vs.config import ConfigError, Scenario, scenario_with
from drake_vs.tasks import TASKS

# drake_vs.studies.benchmark holds a Study's ArmStudy: its imports of it come late.
if TYPE_CHECKING:
    from drake_vs.studies.benchmark import Study

ARM_COLUMNS = [
    "min_joint_limit_margin", "limiting_joint", "joint_limit_reached", "joint_limit_time_s",
    "min_manipulability", "joint_path_length_rad", "max_joint_speed_fraction",
    "max_tracking_error_linear_mps", "max_tracking_error_angular_radps",
]
SET_COLUMNS = ["set", "pose", "rotation_deg", "distance_m"]


def arm_table_columns() -> list[str]:
    """The columns of arm_runs.csv: which set, the benchmark's columns, the arm's metrics."""
    from drake_vs.studies.benchmark import TABLE_COLUMNS

    return SET_COLUMNS + TABLE_COLUMNS + ARM_COLUMNS


def scaled_scene(scenario: Scenario, scale: float) -> Scenario:
    """The scenario with its target and goal distance scaled by ``scale`` (images unchanged).
    """
    X_OD = scenario.goal_pose()
    return dc.replace(
        scenario,
        target=dc.replace(scenario.target, points_O=[[scale * v for v in point]
                                                     for point in scenario.target.points_O]),
        X_OD=Transform(RigidTransform(X_OD.rotation(), scale * X_OD.translation())))


def scaled_amount(task: str, amount: float, scale: float) -> float:
    """A task's amount in the scaled scene: metres scale, degrees do not."""
    return amount * scale if TASKS[task].unit == "m" else amount


@dc.dataclass
class ArmStudy:
    """Every law of the benchmark study on the arm: its task sweeps and random poses."""

    # The standard scene scaled by this (module docstring).
    scene_scale: float = 0.3
    arm: ArmConfig = dc.field(default_factory=ArmConfig)
    # Random starting poses: drake_vs.studies.domain's default distribution (its translation box
    # scaled with the scene), this many, from this seed; on the finite image plane.
    random_poses: int = 300
    seed: int = 2004

    def validate(self) -> None:
        if not (math.isfinite(self.scene_scale) and self.scene_scale > 0):
            raise ConfigError(f"arm.scene_scale must be > 0, got {self.scene_scale!r}")
        self.sampling().validate()
        try:
            self.arm.validate()
        except ValueError as error:
            raise ConfigError(str(error)) from None

    def sampling(self):
        """The random poses' PoseSampling, its box scaled with the scene."""
        from drake_vs.studies.domain import PoseSampling

        default = PoseSampling()
        return PoseSampling(
            poses=self.random_poses, seed=self.seed,
            translation_min_m=[self.scene_scale * v for v in default.translation_min_m],
            translation_max_m=[self.scene_scale * v for v in default.translation_max_m])

    def base(self, study: "Study") -> Scenario:
        """The benchmark study's set-up, scaled, on the arm."""
        return dc.replace(scaled_scene(study.scenario, self.scene_scale), arm=self.arm)

    def sweep_scenarios(self, study: "Study") -> list[Scenario]:
        base = self.base(study)
        return [scenario_with(base, method=method, task=sweep.task,
                              amount=scaled_amount(sweep.task, amount, self.scene_scale))
                for sweep in study.tasks for amount in sweep.resolved_amounts()
                for method in study.methods]

    def poses(self, study: "Study") -> list:
        """The random starting poses (drake_vs.studies.domain.StartPose)."""
        from drake_vs.studies.domain import sample_pose

        base = self._finite(self.base(study))
        return [sample_pose(self.sampling(), i, base) for i in range(self.random_poses)]

    def _finite(self, scenario: Scenario) -> Scenario:
        return scenario_with(scenario, camera={"image_plane": "finite"})

    def pose_scenarios(self, study: "Study", poses: list) -> list[Scenario]:
        base = self._finite(self.base(study))
        return [scenario_with(base, method=method, X_DC_initial=Transform(pose.X_DC))
                for pose in poses for method in study.methods]


@dc.dataclass
class ArmResults:
    rows: list[dict]  # ARM_TABLE_COLUMNS; "set" is "sweep" or "random"
    ran: int
    wall_time_s: float


def run_arm_study(arm_study: ArmStudy, study: "Study", *, results_dir: Path) -> ArmResults:
    """Run (or read from the cache) the sweeps and the random poses on the arm.

    Raises:
        ConfigError: for an invalid study, before anything runs.
    """
    from drake_vs.studies.benchmark import TABLE_COLUMNS, run_scenarios

    start = time.perf_counter()
    arm_study.validate()
    sweeps = arm_study.sweep_scenarios(study)
    poses = arm_study.poses(study)
    randoms = arm_study.pose_scenarios(study, poses)
    for scenario in {s.method: s for s in sweeps}.values():
        scenario.validate()
    records, _, ran = run_scenarios(sweeps + randoms, results_dir=results_dir,
                                    workers=study.workers, label="arm runs")
    rows = []
    pose_of_run = [pose for pose in poses for _ in study.methods]
    for index, record in enumerate(records):
        row = {column: record.get(column) for column in TABLE_COLUMNS + ARM_COLUMNS}
        if index < len(sweeps):  # the sweeps first, in the benchmark table's order
            row |= {"set": "sweep", "pose": None, "rotation_deg": None, "distance_m": None}
        else:
            pose = pose_of_run[index - len(sweeps)]
            row |= {"set": "random", "pose": pose.index, "rotation_deg": pose.rotation_deg,
                    "distance_m": pose.distance_m}
        rows.append(row)
    return ArmResults(rows, ran, time.perf_counter() - start)


@dc.dataclass(frozen=True)
class LimitSummary:
    """One law on one set of runs: how often it reached a joint limit."""

    method: str
    runs: int
    reachable: int  # starts the arm could reach (the denominator)
    reached_limit: int
    interval: tuple[float, float]  # 95 % Wilson interval of reached_limit / reachable
    converged: int
    median_min_margin: float | None
    limiting_joints: dict[int, int]  # joint (1-based) → runs that reached its limit

    @property
    def fraction(self) -> float:
        return self.reached_limit / self.reachable if self.reachable else math.nan


def summarise_limits(rows: list[dict], methods: list[str], set_name: str | None = None
                     ) -> list[LimitSummary]:
    """Per law: reachable runs, runs that reached a joint limit, converged runs."""
    from drake_vs.studies.domain import wilson_interval

    summaries = []
    for method in methods:
        mine = [r for r in rows if r["method"] == method
                and (set_name is None or r["set"] == set_name)]
        reachable = [r for r in mine if r["termination"] != "unreachable"]
        reached = [r for r in reachable if r["joint_limit_reached"]]
        margins = sorted(r["min_joint_limit_margin"] for r in reachable)
        joints: dict[int, int] = {}
        for r in reached:
            joints[r["limiting_joint"]] = joints.get(r["limiting_joint"], 0) + 1
        summaries.append(LimitSummary(
            method, len(mine), len(reachable), len(reached),
            wilson_interval(len(reached), len(reachable)) if reachable else (math.nan,) * 2,
            sum(r["termination"] == "converged" for r in reachable),
            margins[len(margins) // 2] if margins else None, dict(sorted(joints.items()))))
    return summaries
