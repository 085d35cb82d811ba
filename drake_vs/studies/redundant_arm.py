"""The paper's claim on a redundant arm with dynamics (docs/studies/redundancy.md): every law
from five starts of each task, with the camera on the PUMA 560 and on the Franka Emika
Panda, kinematic and with dynamics, without and with a joint-limit task in the null space.

It is a robustness study whose conditions are arms: each is YAML text of ``arm`` fields over
the arm study's scene (the standard set-up scaled by 0.3, drake_vs.studies.arm). Its
summaries count, per arm and law, the runs that reach a joint limit, saturate a torque, lose
track of the law's twist, and converge, each with its 95 % Wilson interval; a start the arm
cannot reach is left out.
"""

import dataclasses as dc

from drake_vs.config.scenario import Scenario
from drake_vs.studies.arm import scaled_scene
from drake_vs.studies.robustness import Condition, RobustnessStudy
from drake_vs.studies.specs import setup_text
from drake_vs.studies.statistics import wilson_interval
from drake_vs.studies.sweeps import TaskSweep

SCENE_SCALE = 0.3
# A run lost track of the law's twist when, once the velocity loop had settled, the camera's
# twist fell this far from it (a fraction of the run's largest ‖V_C‖).
LOST_TRACK_FRACTION = 0.1

_PANDA_ARMS = [("", ""), (", gradient projection", ", secondary_task: gradient-projection"),
               (", large projection", ", secondary_task: large-projection")]


def _default_conditions() -> list[Condition]:
    conditions = [Condition("PUMA 560", "arm: {}")]
    for dynamics in (False, True):
        for label, fields in _PANDA_ARMS:
            conditions.append(Condition(
                "Panda" + (", dynamics" if dynamics else "") + label,
                "arm: {model: panda" + (", dynamics: true" if dynamics else "") + fields + "}"))
    return conditions


def _default_starts() -> list[TaskSweep]:
    return [TaskSweep("optical-axis-rotation", [60.0, 90.0, 120.0, 150.0, 175.0]),
            TaskSweep("optical-axis-translation",
                      [round(SCENE_SCALE * v, 6) for v in (-0.9, -0.6, -0.3, 0.3, 0.6)]),
            TaskSweep("y-axis-rotation", [20.0, 30.0, 40.0, 50.0, 60.0]),
            TaskSweep("feature-plane-rotation", [20.0, 35.0, 50.0, 65.0, 80.0]),
            TaskSweep("general-motion", [20.0, 35.0, 50.0, 65.0, 80.0])]


def _default_scenario() -> Scenario:
    return scaled_scene(Scenario(), SCENE_SCALE)


@dc.dataclass
class RedundantArmStudy(RobustnessStudy):
    """Every law × every start × every arm."""

    # The set-up shared by every run: by default the arm study's scene (the standard set-up
    # scaled by 0.3: target, goal distance); each arm is layered on it.
    scenario: Scenario = dc.field(default_factory=_default_scenario)
    # The starting poses, as tasks and their amounts (metres in the scaled scene); by default
    # five of each task, across its benchmark sweep.
    starts: list[TaskSweep] = dc.field(default_factory=_default_starts)
    # The arms, as YAML text of Scenario fields (an ``arm:``); by default the PUMA 560 and
    # the Panda, kinematic and with dynamics, without a secondary task, with gradient
    # projection and with the large projection operator.
    conditions: list[Condition] = dc.field(default_factory=_default_conditions)

    def validate(self, prefix: str = "redundancy.") -> None:
        """Raise ConfigError naming the first invalid field, arm or set-up."""
        super().validate(prefix)

    def secondary_task_variants(self) -> list[tuple[str, list[str]]]:
        """(the label of each arm without a secondary task, the labels of the same arm with
        one), for the arms whose secondary tasks the study compares."""
        bases = self._bases()
        def plain_text(scenario: Scenario) -> str:
            return setup_text(dc.replace(scenario, arm=dc.replace(
                scenario.arm, secondary_task="none")))
        found = []
        for condition, base in bases:
            if base.arm is None or base.arm.secondary_task != "none":
                continue
            text = plain_text(base)
            found.append((condition.label, [
                other.label for other, scenario in bases if scenario.arm is not None
                and scenario.arm.secondary_task != "none" and plain_text(scenario) == text]))
        return [(label, tasked) for label, tasked in found if tasked]

    def plain_arms(self) -> list[str]:
        """The labels of the arms without a secondary task."""
        return [condition.label for condition, base in self._bases()
                if base.arm is not None and base.arm.secondary_task == "none"]


@dc.dataclass(frozen=True)
class Count:
    """How many of the reachable runs did something, with the 95 % Wilson interval."""

    count: int
    runs: int

    @property
    def interval(self) -> tuple[float, float]:
        return wilson_interval(self.count, self.runs)

    @property
    def fraction(self) -> float:
        return self.count / self.runs if self.runs else float("nan")


@dc.dataclass(frozen=True)
class ArmSummary:
    """One law on one arm."""

    condition: str
    method: str
    runs: int
    reachable: int
    reached_limit: Count
    saturated: Count  # some torque was clamped (dynamics only; else 0)
    lost_track: Count
    converged: Count


def lost_track(row: dict) -> bool:
    """The camera's twist fell more than LOST_TRACK_FRACTION from the law's after settling."""
    value = row.get("max_settled_tracking_error_fraction")
    return value is not None and value > LOST_TRACK_FRACTION


def summarise_arms(rows: list[dict], conditions: list[str], methods: list[str]
                   ) -> list[ArmSummary]:
    """Per arm (condition label) and law: the counts over the reachable runs."""
    summaries = []
    for condition in conditions:
        for method in methods:
            mine = [r for r in rows if r["condition"] == condition and r["method"] == method]
            reachable = [r for r in mine if r["termination"] != "unreachable"]
            n = len(reachable)
            summaries.append(ArmSummary(
                condition, method, len(mine), n,
                Count(sum(bool(r["joint_limit_reached"]) or r["termination"] == "joint_limit"
                          for r in reachable), n),
                Count(sum((r.get("torque_saturated_fraction") or 0.0) > 0.0
                          for r in reachable), n),
                Count(sum(lost_track(r) for r in reachable), n),
                Count(sum(r["termination"] == "converged" for r in reachable), n)))
    return summaries
