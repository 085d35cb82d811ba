"""The control laws a run can use, by their command-line names (SPEC §8)."""

from __future__ import annotations

import dataclasses as dc
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
from pydrake.systems.framework import LeafSystem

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
from drake_vs.errors import ConfigError
from drake_vs.projection import points_in_camera, project

if TYPE_CHECKING:
    from drake_vs.config import Scenario


@dc.dataclass(frozen=True)
class MethodSpec:
    """A law: how to make its controller from a Scenario, and the estimators it can run on
    (the first is the default; none for the laws that read only the image and depths). The
    builder connects the controller's inputs by name: ``X_CO`` and ``homography`` from the
    estimator, ``image_points`` and ``depths`` from the camera projection."""

    description: str
    make_controller: Callable[[Scenario], LeafSystem]
    estimators: tuple[str, ...]


def _pbvs(scenario: Scenario) -> LeafSystem:
    return PbvsController(X_OD=scenario.goal_pose(), gain=scenario.gain)


def _shortest_path(scenario: Scenario) -> LeafSystem:
    return ShortestPathController(X_OD=scenario.goal_pose(), gain=scenario.gain)


def goal_distance_estimate(scenario: Scenario) -> float:
    """d̂*: the scenario's estimate (or the exact plane distance) times its error scale."""
    estimate = scenario.goal_distance_estimate_m
    if estimate is None:
        estimate = plane_distance_from_goal(scenario.goal_pose(), scenario.target)
    return estimate * scenario.goal_distance_scale


def goal_image_px(scenario: Scenario) -> np.ndarray:
    """s*: the goal image in pixels as the true camera takes it (SPEC §3)."""
    X_DO = scenario.goal_pose().inverse()
    return project(scenario.camera, points_in_camera(X_DO, scenario.target.p_OP)).ravel()


def _hybrid(scenario: Scenario) -> LeafSystem:
    return HybridController(X_OD=scenario.goal_pose(), gain=scenario.gain,
                            target=scenario.target,
                            goal_distance_estimate_m=goal_distance_estimate(scenario))


def _image_based(controller: type, **options) -> Callable[[Scenario], LeafSystem]:
    # The law normalises pixels with the assumed intrinsics, and its goal image is the one
    # the true camera took at the goal (teaching by showing).
    def make(scenario: Scenario) -> LeafSystem:
        return controller(X_OD=scenario.goal_pose(), gain=scenario.gain,
                          camera=scenario.assumed_camera(), target=scenario.target,
                          desired_image_points_px=goal_image_px(scenario),
                          **{name: getattr(scenario, field) for name, field in options.items()})
    return make


def _two_and_half_d(scenario: Scenario) -> LeafSystem:
    return TwoAndHalfDController(X_OD=scenario.goal_pose(), gain=scenario.gain,
                                 target=scenario.target,
                                 goal_distance_estimate_m=goal_distance_estimate(scenario))


def check_methods(names) -> None:
    """Raise ConfigError unless every name is a law of METHODS (and there is one)."""
    names = list(names)
    if not names:
        raise ConfigError("methods: name at least one law")
    for name in names:
        if name not in METHODS:
            raise ConfigError(f"unknown method {name!r}; choose one of: "
                              + ", ".join(METHODS))


METHODS: dict[str, MethodSpec] = {
    "pbvs": MethodSpec("position-based visual servoing (SPEC §3 law 1)", _pbvs,
                       ("fiore", "true")),
    "shortest-path": MethodSpec("the paper's shortest-path law (SPEC §3 law 2)",
                                _shortest_path, ("fiore", "true")),
    "hybrid": MethodSpec("the paper's hybrid homography law (SPEC §3 law 3)", _hybrid,
                         ("homography",)),
    "deguchi": MethodSpec("Deguchi (1998): shortest-path translation, image-Jacobian "
                          "rotation (SPEC §3 law 4)", _image_based(DeguchiController),
                          ("fiore", "true")),
    "ibvs": MethodSpec("image-based visual servoing (SPEC §3 law 5)",
                       _image_based(IbvsController, depth_mode="ibvs_depth"), ()),
    "2.5d": MethodSpec("2.5-D visual servoing, Malis et al. 1999 (SPEC §3 law 6)",
                       _two_and_half_d, ("homography",)),
    "partitioned": MethodSpec("partitioned IBVS, Corke and Hutchinson 2001 (SPEC §3 law 7)",
                              _image_based(PartitionedController), ()),
}
