"""What a run may cost before it runs: integrator steps and memory, against stated limits.

One number in a scenario can make a run cost without bound: a frame period of a nanosecond
forces 3·10¹⁰ integrator steps over a 30 s horizon, a latency of 10⁸ frames a delay line of
gigabytes, a rendered image of 20000 × 20000 pixels gigabytes per frame, a rendered frame
every 0.1 ms hours of rendering. ``check_cost`` estimates them from the scenario's fields
and refuses, naming the field and the limit, what no run within ``Limits`` could do; raise a
limit to run it anyway.
"""

import dataclasses as dc
import math

from drake_vs.errors import ConfigError

BYTES_PER_VALUE = 8  # float64
# Memory of a rendered camera per pixel of its image: the renderer's buffers, the RGBA image
# and the tracker's grey copy and labels (measured: peak RSS of one rendered run at 2048² and
# 4096² pixels, 71 B a pixel between them).
RENDERED_BYTES_PER_PIXEL = 72


@dc.dataclass
class Limits:
    """The most one run may cost; a scenario that could cost more is refused before it runs."""

    # Integrator steps that the horizon forces at the shortest of the largest step and the
    # frame period (each step is logged; a run that converges takes fewer).
    max_steps: int = 1_000_000
    # Memory of the run's logs at that many steps, of the sensor's delay line and of a
    # rendered camera's images, MiB.
    max_memory_mib: float = 1024.0
    # Pixels a rendered camera may render over the horizon (frames × pixels a frame): the
    # default rendered run renders 9.4·10⁸ (900 frames of 1024 × 1024), about 45 s here.
    max_rendered_pixels: float = 1e10

    def validate(self) -> None:
        if not self.max_steps >= 1:
            raise ConfigError(f"limits.max_steps must be >= 1, got {self.max_steps!r}")
        for name in ("max_memory_mib", "max_rendered_pixels"):
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
                raise ConfigError(f"limits.{name} must be a finite positive number, got "
                                  f"{value!r}")


@dc.dataclass(frozen=True)
class Cost:
    """A run's estimated cost, and the settings that make it."""

    steps: float  # forced integrator steps
    memory_mib: float  # logs at those steps, plus the delay line
    step_field: str  # the field whose period bounds the steps
    step_s: float  # its value
    horizon_s: float
    latency_frames: int
    image_size_px: tuple[int, int] | None = None  # of a rendered camera
    frame_period_s: float | None = None
    rendered_pixels: float = 0.0  # frames × pixels a frame
    image_memory_mib: float = 0.0  # of a rendered camera, within memory_mib


def estimate_cost(*, horizon_s: float, max_step_size_s: float, frame_period_s: float | None,
                  latency_frames: int, points: int, joints: int,
                  image_size_px: tuple[int, int] | None = None) -> Cost:
    """The steps, memory and renders of a run that goes to its horizon.

    Each step logs the camera state (7), the image (2N), the twist (6), the time and, on an
    arm, q and q̇ (2J); the delay line holds ``latency_frames`` images and depths (3N); a
    rendered camera (``image_size_px`` given) renders a frame every ``frame_period_s`` and
    holds ``RENDERED_BYTES_PER_PIXEL`` per pixel.
    """
    step_field, step_s = "simulator_config.max_step_size", max_step_size_s
    if frame_period_s is not None and frame_period_s < max_step_size_s:
        step_field, step_s = "sensor.frame_period_s", frame_period_s
    steps = horizon_s / step_s
    per_step = BYTES_PER_VALUE * (1 + 7 + 2 * points + 6 + 2 * joints)
    delay_line = BYTES_PER_VALUE * 3 * points * latency_frames
    pixels = 0.0 if image_size_px is None else float(image_size_px[0]) * image_size_px[1]
    frames = 0.0 if image_size_px is None or not frame_period_s else horizon_s / frame_period_s
    image_memory = pixels * RENDERED_BYTES_PER_PIXEL / 2**20
    return Cost(steps=steps, memory_mib=(steps * per_step + delay_line) / 2**20 + image_memory,
                step_field=step_field, step_s=step_s, horizon_s=horizon_s,
                latency_frames=latency_frames, image_size_px=image_size_px,
                frame_period_s=frame_period_s,
                rendered_pixels=frames * pixels, image_memory_mib=image_memory)


def check_cost(cost: Cost, limits: Limits) -> None:
    """Raise ConfigError naming the field that makes ``cost`` exceed ``limits``."""
    if cost.steps > limits.max_steps:
        raise ConfigError(
            f"{cost.step_field} = {cost.step_s:g} s over horizon_s = {cost.horizon_s:g} s "
            f"forces {cost.steps:.3g} integrator steps, more than limits.max_steps = "
            f"{limits.max_steps}; lengthen {cost.step_field}, shorten horizon_s, or raise "
            "limits.max_steps")
    size = cost.image_size_px
    if cost.rendered_pixels > limits.max_rendered_pixels:
        raise ConfigError(
            f"a rendered camera of {size[0]:g} × {size[1]:g} pixels every "
            f"{cost.frame_period_s:g} s (sensor.frame_period_s) over horizon_s = "
            f"{cost.horizon_s:g} s renders "
            f"{cost.rendered_pixels:.3g} pixels, more than limits.max_rendered_pixels = "
            f"{limits.max_rendered_pixels:g}; shrink camera.image_size_px, lengthen "
            "sensor.frame_period_s, shorten horizon_s, or raise limits.max_rendered_pixels")
    if cost.memory_mib > limits.max_memory_mib:
        if cost.image_memory_mib > cost.memory_mib / 2:
            cause = f"camera.image_size_px = [{size[0]:g}, {size[1]:g}], rendered,"
        elif cost.latency_frames:
            cause = f"sensor.latency_frames = {cost.latency_frames}"
        else:
            cause = f"{cost.steps:.3g} logged steps"
        raise ConfigError(
            f"{cause} needs about {cost.memory_mib:.4g} MiB, more than "
            f"limits.max_memory_mib = {limits.max_memory_mib:g}; reduce it or raise "
            "limits.max_memory_mib")
