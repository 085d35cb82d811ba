"""The rendered-camera study (docs/studies/rendered.md): every law from a sweep of each task,
with the analytic camera and with the rendered one at the same frame rate, to show what
seeing pixels — a tracker's centroids, their perspective bias, lost dots — does to each law.
It is a robustness study with two conditions."""

import dataclasses as dc

from drake_vs.studies.robustness import Condition, RobustnessStudy
from drake_vs.studies.sweeps import TaskSweep

FRAME_RATE_HZ = 30


def _default_conditions() -> list[Condition]:
    return [Condition(f"analytic @ {FRAME_RATE_HZ} Hz",
                      f"sensor: {{frame_period_s: {1 / FRAME_RATE_HZ!r}}}"),
            Condition(f"rendered @ {FRAME_RATE_HZ} Hz",
                      f"sensor: {{rendered: true, frame_period_s: {1 / FRAME_RATE_HZ!r}}}")]


def _default_starts() -> list[TaskSweep]:
    return [TaskSweep("optical-axis-rotation", [60.0, 120.0]),
            TaskSweep("optical-axis-translation", [-0.8, 0.4]),
            TaskSweep("y-axis-rotation", [15.0, 30.0]),
            TaskSweep("feature-plane-rotation", [30.0, 60.0]),
            TaskSweep("general-motion", [20.0, 40.0])]


@dc.dataclass
class RenderedStudy(RobustnessStudy):
    """Every law × every start × the analytic and the rendered camera."""

    # The starting poses, as tasks and their amounts; by default two amounts of each task.
    starts: list[TaskSweep] = dc.field(default_factory=_default_starts)
    # The camera conditions; by default the analytic camera and the rendered one, both at
    # 30 frames per second.
    conditions: list[Condition] = dc.field(default_factory=_default_conditions)

    def validate(self, prefix: str = "rendered.") -> None:
        """Raise ConfigError naming the first invalid field, condition or set-up."""
        super().validate(prefix)
