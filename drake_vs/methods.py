"""The control laws a run can use, by their command-line names (SPEC §8)."""

from __future__ import annotations

import dataclasses as dc
from collections.abc import Callable
from typing import TYPE_CHECKING

from pydrake.systems.framework import LeafSystem

from drake_vs.control import HybridController, PbvsController, ShortestPathController

if TYPE_CHECKING:
    from drake_vs.config import Scenario


@dc.dataclass(frozen=True)
class MethodSpec:
    """A law: how to make its controller from a Scenario, the estimators it can run on (the
    first is the default), and the name of the controller's input port."""

    description: str
    make_controller: Callable[[Scenario], LeafSystem]
    estimators: tuple[str, ...]
    input_port: str


def _pbvs(scenario: Scenario) -> LeafSystem:
    return PbvsController(X_OD=scenario.goal_pose(), gain=scenario.gain)


def _shortest_path(scenario: Scenario) -> LeafSystem:
    return ShortestPathController(X_OD=scenario.goal_pose(), gain=scenario.gain)


def _hybrid(scenario: Scenario) -> LeafSystem:
    return HybridController(X_OD=scenario.goal_pose(), gain=scenario.gain,
                            target=scenario.target,
                            goal_distance_estimate_m=scenario.goal_distance_estimate_m)


METHODS: dict[str, MethodSpec] = {
    "pbvs": MethodSpec("position-based visual servoing (SPEC §3 law 1)", _pbvs,
                       ("fiore", "true"), "X_CO"),
    "shortest-path": MethodSpec("the paper's shortest-path law (SPEC §3 law 2)",
                                _shortest_path, ("fiore", "true"), "X_CO"),
    "hybrid": MethodSpec("the paper's hybrid homography law (SPEC §3 law 3)", _hybrid,
                         ("homography",), "homography"),
}
