"""The configurations of the stages between a law and the camera (docs/command-shaping.md):
ViSP's adaptive gain and a velocity saturation that keeps the twist's direction. Both are off
by default, and both load from YAML (``pydrake.common.yaml.yaml_load_typed``); the stages
themselves are added by ``drake_vs.loop.command_stages``."""

import dataclasses as dc
import math

from drake_vs.config.fields import check_fields
from drake_vs.errors import ConfigError


def _check_positive(value: float, name: str) -> None:
    if not (math.isfinite(value) and value > 0):
        raise ConfigError(f"{name} must be a finite positive number, got {value!r}")


@dc.dataclass
class VelocityLimits:
    """Speed limits on the commanded twist: when one is exceeded the whole twist is scaled
    down, keeping its direction (drake_vs.control.saturation)."""

    # The largest linear speed ‖v‖ of the camera, m/s; null: no limit.
    max_linear_mps: float | None = None
    # The largest angular speed ‖ω‖ of the camera, rad/s; null: no limit.
    max_angular_radps: float | None = None

    def validate(self, prefix: str = "saturation.") -> None:
        """Raise ConfigError naming the first field that is given but not finite and > 0."""
        check_fields(self, prefix)
        for name in ("max_linear_mps", "max_angular_radps"):
            value = getattr(self, name)
            if value is not None:
                _check_positive(value, f"{prefix}{name}")


@dc.dataclass
class AdaptiveGainConfig:
    """ViSP's adaptive gain λ(x) = (λ₀ − λ∞) exp(−λ′₀ x / (λ₀ − λ∞)) + λ∞ of the norm x of
    the law's error (drake_vs.control.adaptive_gain); it replaces the scenario's constant
    gain. The defaults are ViSP's example vpAdaptiveGain(4, 0.4, 30)."""

    # λ₀, the gain at the goal (zero error), 1/s; at least gain_at_infinity.
    gain_at_zero: float = 4.0
    # λ∞, the gain far from the goal (the limit as the error's norm grows), 1/s.
    gain_at_infinity: float = 0.4
    # λ′₀, how fast the gain falls from λ₀ as the error grows: the slope −dλ/dx at zero
    # error, 1/s per unit of the error's norm.
    slope_at_zero: float = 30.0

    def validate(self, prefix: str = "adaptive_gain.") -> None:
        """Raise ConfigError naming the first field that is not finite and > 0, or a gain at
        zero below the gain at infinity."""
        check_fields(self, prefix)
        for name in ("gain_at_zero", "gain_at_infinity", "slope_at_zero"):
            _check_positive(getattr(self, name), f"{prefix}{name}")
        if self.gain_at_zero < self.gain_at_infinity:
            raise ConfigError(f"{prefix}gain_at_zero ({self.gain_at_zero!r}) must be at least "
                              f"{prefix}gain_at_infinity ({self.gain_at_infinity!r})")
