"""The stages between a law and the camera: ViSP's adaptive gain and a velocity saturation
that keeps the twist's direction (docs/laws/index.md: what every law outputs).

Both are off by default, so that a run is the law alone. Their configurations load from
YAML (``pydrake.common.yaml.yaml_load_typed``), and ``add_command_stages`` adds the stages
that a configuration asks for behind a law in a ``DiagramBuilder``::

    law ``V_C`` (at gain 1) ──► AdaptiveGain ◄── law ``error``
                                    │ λ(‖e‖) V_C
                                    ▼
                              TwistSaturation ──► the twist that drives the camera
"""

import dataclasses as dc
import math

from pydrake.systems.framework import DiagramBuilder, LeafSystem, OutputPort, PortDataType

from drake_vs.config.fields import check_fields
from drake_vs.control.adaptive_gain import AdaptiveGain
from drake_vs.control.saturation import TwistSaturation
from drake_vs.errors import ConfigError
from drake_vs.loop.port_fit import describe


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


def check_adaptive_gain(controller: LeafSystem, law: str) -> None:
    """Raise ConfigError unless the law ``law`` gives its error, which the adaptive gain
    needs."""
    if not controller.HasOutputPort("error"):
        raise ConfigError(f'law {law!r}: the adaptive gain needs the law\'s error (an output '
                          'port named "error")')
    error = controller.GetOutputPort("error")
    if error.get_data_type() != PortDataType.kVectorValued or error.size() < 1:
        raise ConfigError(f"law {law!r}: the adaptive gain needs the law's error as a vector "
                          f"of at least 1 value; its output 'error' is {describe(error)}")


def add_command_stages(builder: DiagramBuilder, controller: LeafSystem, *,
                       saturation: VelocityLimits | None,
                       adaptive_gain: AdaptiveGainConfig | None,
                       law: str | None = None) -> OutputPort:
    """Add the adaptive gain, then the saturation, behind ``controller`` in ``builder``.

    With ``adaptive_gain`` the law must have been built with gain 1 (its twist is linear in
    its gain, docs/laws/index.md), and its ``error`` output feeds the gain. The systems are
    named ``adaptive_gain`` and ``twist_saturation``.

    Args:
        builder: the builder that holds ``controller``.
        controller: the law, with output ``V_C`` (and ``error`` for the adaptive gain).
        saturation: the speed limits; None for no saturation.
        adaptive_gain: the adaptive gain; None for the law's own constant gain.
        law: the law's name, for errors (default: its class name).

    Returns:
        The output port of the twist that drives the camera (the controller's own ``V_C``
        when both are None).

    Raises:
        ConfigError: for an invalid configuration, or a law without an ``error`` output
            under the adaptive gain.
    """
    port = controller.GetOutputPort("V_C")
    if adaptive_gain is not None:
        adaptive_gain.validate()
        check_adaptive_gain(controller, law or type(controller).__name__)
        error = controller.GetOutputPort("error")
        stage = builder.AddNamedSystem("adaptive_gain", AdaptiveGain(
            error_size=error.size(), gain_at_zero=adaptive_gain.gain_at_zero,
            gain_at_infinity=adaptive_gain.gain_at_infinity,
            slope_at_zero=adaptive_gain.slope_at_zero))
        builder.Connect(port, stage.GetInputPort("V_C"))
        builder.Connect(error, stage.GetInputPort("error"))
        port = stage.GetOutputPort("V_C")
    if saturation is not None:
        saturation.validate()
        stage = builder.AddNamedSystem("twist_saturation", TwistSaturation(
            max_linear_mps=saturation.max_linear_mps,
            max_angular_radps=saturation.max_angular_radps))
        builder.Connect(port, stage.GetInputPort("V_C"))
        port = stage.GetOutputPort("V_C")
    return port
