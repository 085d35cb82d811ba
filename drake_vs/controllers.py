"""Each law's system made from a Scenario (the laws of ``drake_vs.methods``).

The builder connects a controller's inputs by name: ``X_CO`` and ``homography`` from the
estimator, ``image_points`` and ``depths`` from the camera projection.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from pydrake.systems.framework import LeafSystem

from drake_vs.config import Scenario
from drake_vs.control import (
    DeguchiController,
    HybridController,
    IbvsController,
    PartitionedController,
    PbvsController,
    ShortestPathController,
    TwoAndHalfDController,
)
from drake_vs.control.homography_based import plane_distance_from_goal
from drake_vs.projection import points_in_camera, project


def _pbvs(scenario: Scenario) -> LeafSystem:
    return PbvsController(X_OD=scenario.goal_pose(), gain=scenario.law_gain())


def _shortest_path(scenario: Scenario) -> LeafSystem:
    return ShortestPathController(X_OD=scenario.goal_pose(), gain=scenario.law_gain())


def goal_distance_estimate(scenario: Scenario) -> float:
    """d̂*: the scenario's estimate (or the exact plane distance) times its error scale."""
    estimate = scenario.goal_distance_estimate_m
    if estimate is None:
        estimate = plane_distance_from_goal(scenario.goal_pose(), scenario.target)
    return estimate * scenario.goal_distance_scale


def goal_image_px(scenario: Scenario) -> np.ndarray:
    """s*: the goal image in pixels as the true camera takes it."""
    X_DO = scenario.goal_pose().inverse()
    return project(scenario.camera, points_in_camera(X_DO, scenario.target.p_OP)).ravel()


def _hybrid(scenario: Scenario) -> LeafSystem:
    return HybridController(X_OD=scenario.goal_pose(), gain=scenario.law_gain(),
                            target=scenario.target,
                            goal_distance_estimate_m=goal_distance_estimate(scenario))


def _image_based(controller: type, **options: str) -> Callable[[Scenario], LeafSystem]:
    # The law normalises pixels with the assumed intrinsics, and its goal image is the one
    # the true camera took at the goal (teaching by showing).
    def make(scenario: Scenario) -> LeafSystem:
        return controller(X_OD=scenario.goal_pose(), gain=scenario.law_gain(),
                          camera=scenario.assumed_camera(), target=scenario.target,
                          desired_image_points_px=goal_image_px(scenario),
                          **{name: getattr(scenario, field) for name, field in options.items()})
    return make


def _two_and_half_d(scenario: Scenario) -> LeafSystem:
    return TwoAndHalfDController(X_OD=scenario.goal_pose(), gain=scenario.law_gain(),
                                 target=scenario.target,
                                 goal_distance_estimate_m=goal_distance_estimate(scenario))


CONTROLLERS: dict[str, Callable[[Scenario], LeafSystem]] = {
    "pbvs": _pbvs,
    "shortest-path": _shortest_path,
    "hybrid": _hybrid,
    "deguchi": _image_based(DeguchiController),
    "ibvs": _image_based(IbvsController, depth_mode="ibvs_depth"),
    "2.5d": _two_and_half_d,
    "partitioned": _image_based(PartitionedController),
}
