"""The control laws a run can use, by their command-line names (SPEC §8)."""

from __future__ import annotations

import dataclasses as dc
from collections.abc import Callable

from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from drake_vs.camera import PinholeCamera, Target
from drake_vs.control import PbvsController, ShortestPathController


@dc.dataclass(frozen=True)
class MethodSpec:
    """How to make a method's controller; ``make_controller(X_OD=, gain=, camera=, target=)``."""

    description: str
    make_controller: Callable[..., LeafSystem]


def _pbvs(*, X_OD: RigidTransform, gain: float, camera: PinholeCamera, target: Target
          ) -> LeafSystem:
    return PbvsController(X_OD=X_OD, gain=gain)


def _shortest_path(*, X_OD: RigidTransform, gain: float, camera: PinholeCamera, target: Target
                   ) -> LeafSystem:
    return ShortestPathController(X_OD=X_OD, gain=gain)


METHODS: dict[str, MethodSpec] = {
    "pbvs": MethodSpec("position-based visual servoing (SPEC §3 law 1)", _pbvs),
    "shortest-path": MethodSpec("the paper's shortest-path law (SPEC §3 law 2)", _shortest_path),
}
