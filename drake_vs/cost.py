"""What a run may cost before it runs: integrator steps and memory, against stated limits.

One number in a scenario can make a run cost without bound: a frame period of a nanosecond
forces 3·10¹⁰ integrator steps over a 30 s horizon, a latency of 10⁸ frames a delay line of
gigabytes. ``check_cost`` estimates both from the scenario's fields and refuses, naming the
field and the limit, what no run within ``Limits`` could do; raise a limit to run it anyway.
"""

import dataclasses as dc
import math

from drake_vs.errors import ConfigError

BYTES_PER_VALUE = 8  # float64


@dc.dataclass
class Limits:
    """The most one run may cost; a scenario that could cost more is refused before it runs."""

    # Integrator steps that the horizon forces at the shortest of the largest step and the
    # frame period (each step is logged; a run that converges takes fewer).
    max_steps: int = 1_000_000
    # Memory of the run's logs at that many steps and of the sensor's delay line, MiB.
    max_memory_mib: float = 1024.0

    def validate(self) -> None:
        if not self.max_steps >= 1:
            raise ConfigError(f"limits.max_steps must be >= 1, got {self.max_steps!r}")
        if not (math.isfinite(self.max_memory_mib) and self.max_memory_mib > 0):
            raise ConfigError("limits.max_memory_mib must be a finite positive number, got "
                              f"{self.max_memory_mib!r}")


@dc.dataclass(frozen=True)
class Cost:
    """A run's estimated cost, and the settings that make it."""

    steps: float  # forced integrator steps
    memory_mib: float  # logs at those steps, plus the delay line
    step_field: str  # the field whose period bounds the steps
    step_s: float  # its value
    horizon_s: float
    latency_frames: int


def estimate_cost(*, horizon_s: float, max_step_size_s: float, frame_period_s: float | None,
                  latency_frames: int, points: int, joints: int) -> Cost:
    """The steps and memory of a run that goes to its horizon.

    Each step logs the camera state (7), the image (2N), the twist (6), the time and, on an
    arm, q and q̇ (2J); the delay line holds ``latency_frames`` images and depths (3N).
    """
    step_field, step_s = "simulator_config.max_step_size", max_step_size_s
    if frame_period_s is not None and frame_period_s < max_step_size_s:
        step_field, step_s = "sensor.frame_period_s", frame_period_s
    steps = horizon_s / step_s
    per_step = BYTES_PER_VALUE * (1 + 7 + 2 * points + 6 + 2 * joints)
    delay_line = BYTES_PER_VALUE * 3 * points * latency_frames
    return Cost(steps=steps, memory_mib=(steps * per_step + delay_line) / 2**20,
                step_field=step_field, step_s=step_s, horizon_s=horizon_s,
                latency_frames=latency_frames)


def check_cost(cost: Cost, limits: Limits) -> None:
    """Raise ConfigError naming the field that makes ``cost`` exceed ``limits``."""
    if cost.steps > limits.max_steps:
        raise ConfigError(
            f"{cost.step_field} = {cost.step_s:g} s over horizon_s = {cost.horizon_s:g} s "
            f"forces {cost.steps:.3g} integrator steps, more than limits.max_steps = "
            f"{limits.max_steps}; lengthen {cost.step_field}, shorten horizon_s, or raise "
            "limits.max_steps")
    if cost.memory_mib > limits.max_memory_mib:
        cause = (f"sensor.latency_frames = {cost.latency_frames}" if cost.latency_frames
                 else f"{cost.steps:.3g} logged steps")
        raise ConfigError(
            f"{cause} needs about {cost.memory_mib:.4g} MiB, more than "
            f"limits.max_memory_mib = {limits.max_memory_mib:g}; reduce it or raise "
            "limits.max_memory_mib")
