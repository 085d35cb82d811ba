"""The paper's motivation, measured: every law on an eye-in-hand PUMA 560.

Kyrki et al. (2004) argue (abstract, Secs. I and VII) that image-based and partitioned laws
drive the camera on Cartesian paths that take a robot to its joint limits, while the
shortest-path law "avoids the limits in most cases". This study runs every law, on the
benchmark's task sweeps and on random starting poses, with the camera on the flange of a
PUMA 560 whose joint velocities come from the law's twist by damped least squares (limits
not enforced: a run that crosses one ends as ``joint_limit``), and counts the runs that
reach a limit.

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

from pydrake.common.schema import Transform
from pydrake.math import RigidTransform

from drake_vs.config.arm import ArmConfig
from drake_vs.config.fields import check_fields
from drake_vs.config.scenario import Scenario, scenario_with
from drake_vs.config.tasks import TASKS, check_task
from drake_vs.errors import ConfigError
from drake_vs.studies.executors import Executor, ProcessPool, run_specs
from drake_vs.studies.sampling import PoseSampling, StartPose, sample_poses
from drake_vs.studies.specs import RunSpec, setup_text
from drake_vs.studies.statistics import wilson_interval
from drake_vs.studies.sweeps import (
    MAX_RUNS,
    Sweeps,
    check_count,
    check_runs,
    check_scenario,
    check_seed,
)
from drake_vs.studies.tables import run_row

# The scene scales an arm study may use: from a millimetre-sized scene to a 150 m goal
# distance.
SCENE_SCALES = (1e-3, 100.0)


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

    # The scene (target, goal distance and translation amounts) scaled by this, from 0.001
    # to 100, so that the camera's paths fit the arm's reach; the images do not change.
    scene_scale: float = 0.3
    # The arm that carries the camera; by default the bundled PUMA 560, mapped by DLS.
    arm: ArmConfig = dc.field(default_factory=ArmConfig)
    # How many random starting poses, from the domain study's default distribution (its
    # translation box scaled with the scene), on the finite image plane.
    random_poses: int = 300
    # The seed of the random poses: the same seed gives the same poses.
    seed: int = 2004

    # The most runs the arm study may make (its laws × the sweeps' amounts and the random
    # poses); raise it to run a larger study.
    max_runs: int = MAX_RUNS

    def validate(self, study: Sweeps | None = None, prefix: str = "arm.") -> None:
        """Raise ConfigError naming the first invalid field; with the benchmark ``study``
        (already valid) its runs too: their number, scaled amounts and set-ups."""
        check_fields(self, prefix)
        if not (SCENE_SCALES[0] <= self.scene_scale <= SCENE_SCALES[1]):
            raise ConfigError(f"{prefix}scene_scale must be in [{SCENE_SCALES[0]:g}, "
                              f"{SCENE_SCALES[1]:g}], got {self.scene_scale!r}")
        check_count(self.random_poses, f"{prefix}random_poses")
        check_seed(self.seed, f"{prefix}seed")
        check_count(self.max_runs, f"{prefix}max_runs")
        self.sampling().validate(prefix=f"{prefix}random poses' sampling.")
        try:
            self.arm.validate()
        except ValueError as error:
            raise ConfigError(str(error)) from None
        if study is None:
            return
        amounts = sum(len(sweep.resolved_amounts()) for sweep in study.tasks)
        check_runs((amounts + self.random_poses) * len(study.methods),
                   f"({amounts} amounts in tasks + {prefix}random_poses = "
                   f"{self.random_poses}) × {len(study.methods)} methods",
                   self.max_runs, f"{prefix}max_runs")
        base = self.base(study)
        for sweep in study.tasks:
            for amount in sweep.resolved_amounts():
                try:
                    check_task(sweep.task, scaled_amount(sweep.task, amount, self.scene_scale))
                except ValueError as error:
                    raise ConfigError(f"{prefix}scene_scale = {self.scene_scale:g}: {error}"
                                      ) from None
            for method in study.methods:  # the task and amount change nothing else
                check_scenario(base, f"{prefix[:-1]}: its scenario", method=method,
                               task=sweep.task, amount=scaled_amount(
                                   sweep.task, sweep.resolved_amounts()[0], self.scene_scale))
        random_base = self.random_base(study)
        for method in study.methods:
            check_scenario(random_base, f"{prefix[:-1]}: its scenario", method=method)

    def sampling(self) -> PoseSampling:
        """The random poses' PoseSampling, its box scaled with the scene."""
        default = PoseSampling()
        return PoseSampling(
            poses=self.random_poses, seed=self.seed,
            translation_min_m=[self.scene_scale * v for v in default.translation_min_m],
            translation_max_m=[self.scene_scale * v for v in default.translation_max_m])

    def base(self, study: Sweeps) -> Scenario:
        """The benchmark study's set-up, scaled, on the arm."""
        return dc.replace(scaled_scene(study.scenario, self.scene_scale), arm=self.arm)

    def random_base(self, study: Sweeps) -> Scenario:
        """The set-up of the random poses: ``base`` on the finite image plane."""
        return scenario_with(self.base(study), camera={"image_plane": "finite"})

    def poses(self, study: Sweeps) -> list[StartPose]:
        """The random starting poses."""
        return sample_poses(self.sampling(), self.random_base(study),
                            "arm (random_poses, scene_scale)")

    def sweep_specs(self, study: Sweeps) -> list[RunSpec]:
        """The task sweeps' runs, in the benchmark table's order: task, amount, law."""
        base = setup_text(self.base(study))
        return [RunSpec.make(base, method=method, task=sweep.task,
                             amount=scaled_amount(sweep.task, amount, self.scene_scale))
                for sweep in study.tasks for amount in sweep.resolved_amounts()
                for method in study.methods]

    def pose_specs(self, study: Sweeps, poses: list[StartPose]) -> list[RunSpec]:
        """The random poses' runs: each pose, then each law."""
        base = setup_text(self.random_base(study))
        return [RunSpec.make(base, method=method, X_DC_initial=pose.X_DC)
                for pose in poses for method in study.methods]


@dc.dataclass
class ArmResults:
    rows: list[dict]  # tables.ARM_TABLE_COLUMNS; "set" is "sweep" or "random"
    ran: int
    wall_time_s: float


def run_arm_study(arm_study: ArmStudy, study: Sweeps, *, results_dir: Path,
                  executor: Executor | None = None) -> ArmResults:
    """Run (or read from the store) the sweeps and the random poses on the arm.

    Args:
        arm_study: the arm study.
        study: the benchmark study whose laws, sweeps and set-up it takes.
        results_dir: its folder; runs are stored in ``cache`` below it.
        executor: where to run (default: a ProcessPool of ``study.workers``).

    Raises:
        ConfigError: for an invalid study, before anything runs.
    """
    start = time.perf_counter()
    if callable(getattr(study, "validate", None)):
        study.validate()
    arm_study.validate(study)
    sweeps = arm_study.sweep_specs(study)
    poses = arm_study.poses(study)
    randoms = arm_study.pose_specs(study, poses)
    outcome = run_specs(sweeps + randoms, results_dir=results_dir,
                        executor=executor or ProcessPool(study.workers), label="arm runs")
    labels = [{"set": "sweep", "pose": None, "rotation_deg": None, "distance_m": None}
              for _ in sweeps]
    labels += [{"set": "random", "pose": pose.index, "rotation_deg": pose.rotation_deg,
                "distance_m": pose.distance_m} for pose in poses for _ in study.methods]
    rows = [run_row(record, key, label)
            for label, key, record in zip(labels, outcome.keys, outcome.records, strict=True)]
    return ArmResults(rows, outcome.ran, time.perf_counter() - start)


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
            wilson_interval(len(reached), len(reachable)),
            sum(r["termination"] == "converged" for r in reachable),
            margins[len(margins) // 2] if margins else None, dict(sorted(joints.items()))))
    return summaries
