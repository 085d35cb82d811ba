"""The stages between a law and the camera: ViSP's adaptive gain and a velocity saturation
that keeps the twist's direction (docs/laws/index.md: what every law outputs).

Both are off by default, so that a run is the law alone. Their configurations
(``drake_vs.config.command_shaping``) load from YAML, and ``add_command_stages`` adds the
stages that a configuration asks for behind a law in a ``DiagramBuilder``::

    law ``V_C`` (at gain 1) ──► AdaptiveGain ◄── law ``error``
                                    │ λ(‖e‖) V_C
                                    ▼
                              TwistSaturation ──► the twist that drives the camera
"""

from pydrake.systems.framework import DiagramBuilder, LeafSystem, OutputPort, PortDataType

from drake_vs.config.command_shaping import AdaptiveGainConfig, VelocityLimits
from drake_vs.control.adaptive_gain import AdaptiveGain
from drake_vs.control.saturation import TwistSaturation
from drake_vs.errors import ConfigError
from drake_vs.loop.port_fit import describe


def check_law_gives_error(controller: LeafSystem, law: str) -> None:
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
        check_law_gives_error(controller, law or type(controller).__name__)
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
