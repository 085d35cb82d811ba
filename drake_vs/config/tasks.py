"""The five benchmark tasks of Gans et al. (2003) as initial-pose generators (docs/tasks.md)."""

from __future__ import annotations

import dataclasses as dc
import math
from typing import TYPE_CHECKING

import numpy as np

from drake_vs.errors import ConfigError, did_you_mean

if TYPE_CHECKING:  # pydrake is imported where it is used: drake-vs --help starts without it
    from pydrake.math import RigidTransform


@dc.dataclass(frozen=True)
class TaskSpec:
    """What a task's amount means, where it is valid, and its default sweep."""

    description: str
    unit: str
    # Valid amounts: lower <= amount <= upper, or strictly inside when ``open_interval``.
    lower: float
    upper: float
    open_interval: bool
    default_sweep: tuple[float, float, float]  # (first, last, step)
    infinite_image_plane: bool

    def contains(self, amount: float) -> bool:
        if self.open_interval:
            return self.lower < amount < self.upper
        return self.lower <= amount <= self.upper

    def range_text(self) -> str:
        brackets = "()" if self.open_interval else "[]"
        return f"{brackets[0]}{self.lower:g}, {self.upper:g}{brackets[1]} {self.unit}"

    def sweep(self) -> np.ndarray:
        """The task's default sweep of amounts (docs/tasks.md)."""
        first, last, step = self.default_sweep
        return np.round(np.arange(first, last + step / 2, step), 10)


TASKS: dict[str, TaskSpec] = {
    "optical-axis-rotation": TaskSpec(
        "X_WD rotated about its own z axis", "deg", -180.0, 180.0, False, (0, 180, 5), False
    ),
    "optical-axis-translation": TaskSpec(
        "X_WD moved along its own z axis, positive toward the target",
        "m", -10.0, 1.4, False, (-1, 1, 0.1), False,
    ),
    "y-axis-rotation": TaskSpec(
        "X_WD rotated about its own y axis", "deg", -90.0, 90.0, True, (0, 60, 5), True
    ),
    "feature-plane-rotation": TaskSpec(
        "X_WD rotated about the target's y axis through the object origin",
        "deg", -90.0, 90.0, True, (0, 80, 5), False,
    ),
    "general-motion": TaskSpec(
        "X_WD rotated about its own z axis, then about the target's y axis, by the amount",
        "deg", -90.0, 90.0, True, (0, 80, 5), True,
    ),
}


def check_task(task: str, amount: float) -> TaskSpec:
    """Return the task's spec, or raise ConfigError naming what is wrong."""
    if task not in TASKS:
        raise ConfigError(f"unknown task {task!r}; choose one of: {', '.join(TASKS)}"
                          + did_you_mean(task, TASKS))
    spec = TASKS[task]
    if not math.isfinite(amount):
        raise ConfigError(f"amount must be finite, got {amount}")
    if not spec.contains(amount):
        raise ConfigError(
            f"amount {amount:g} is out of range for {task}: valid {spec.range_text()}"
        )
    return spec


def initial_pose(task: str, amount: float, *, X_WD: RigidTransform, X_WO: RigidTransform
                 ) -> RigidTransform:
    """X_WC(0) for a task and amount (degrees or metres; docs/tasks.md).

    Args:
        task: a name in ``TASKS``.
        amount: the task's amount, in the task's unit.
        X_WD: the goal pose of the camera in W.
        X_WO: the target's pose in W (rotations "about the target's y axis" turn about the
            target frame's y axis through its origin).
    """
    from pydrake.math import RigidTransform, RotationMatrix

    check_task(task, amount)
    angle = math.radians(amount)
    if task == "optical-axis-rotation":
        return X_WD @ RigidTransform(RotationMatrix.MakeZRotation(angle), np.zeros(3))
    if task == "optical-axis-translation":
        return X_WD @ RigidTransform([0.0, 0.0, amount])
    if task == "y-axis-rotation":
        return X_WD @ RigidTransform(RotationMatrix.MakeYRotation(angle), np.zeros(3))
    about_target_y = X_WO @ RigidTransform(RotationMatrix.MakeYRotation(angle), np.zeros(3)) \
        @ X_WO.inverse()
    if task == "feature-plane-rotation":
        return about_target_y @ X_WD
    # general-motion: first about the camera's own optical axis, then about the target's y.
    return about_target_y @ X_WD @ RigidTransform(RotationMatrix.MakeZRotation(angle),
                                                  np.zeros(3))
