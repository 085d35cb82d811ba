"""The command stages behind a law (drake_vs.loop.command_stages): their YAML configurations, the
stages that ``add_command_stages`` wires, and a closed loop of the systems wired by hand
(the camera, the exact pose, PBVS at gain 1, the adaptive gain, the saturation)."""

import dataclasses as dc
import math

import numpy as np
import pytest
from pydrake.common.eigen_geometry import Quaternion
from pydrake.common.value import AbstractValue
from pydrake.common.yaml import yaml_load_typed
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import LogVectorOutput
from support.law_inputs import X_OD

from drake_vs.config.command_shaping import AdaptiveGainConfig, VelocityLimits
from drake_vs.control import AdaptiveGain, PbvsController, TwistSaturation
from drake_vs.errors import ConfigError
from drake_vs.estimation import TruePoseEstimator
from drake_vs.loop.command_stages import add_command_stages
from drake_vs.plant.kinematics import CameraKinematics
from drake_vs.presentation.config_reference import field_comments


def test_configurations_load_from_yaml_with_commented_fields():
    limits = yaml_load_typed(schema=VelocityLimits, data="max_linear_mps: 0.25")
    assert limits == VelocityLimits(max_linear_mps=0.25, max_angular_radps=None)
    gain = yaml_load_typed(schema=AdaptiveGainConfig, data="gain_at_infinity: 1.0")
    assert gain == AdaptiveGainConfig(4.0, 1.0, 30.0)  # ViSP's example, one field changed
    for cls in (VelocityLimits, AdaptiveGainConfig):
        assert all(not isinstance(f.type, str) for f in dc.fields(cls))  # real annotations
        comments = field_comments(cls)
        assert set(comments) == {f.name for f in dc.fields(cls)}
        assert all(comments.values())
    VelocityLimits().validate()
    AdaptiveGainConfig().validate()
    AdaptiveGainConfig(1.0, 1.0, 5.0).validate()  # λ₀ = λ∞: a constant gain


@pytest.mark.parametrize(("config", "field"), [
    (VelocityLimits(max_linear_mps=0.0), "saturation.max_linear_mps"),
    (VelocityLimits(max_angular_radps=-1.0), "saturation.max_angular_radps"),
    (VelocityLimits(max_linear_mps=math.inf), "saturation.max_linear_mps"),
    (VelocityLimits(max_angular_radps=math.nan), "saturation.max_angular_radps"),
    (VelocityLimits(max_linear_mps="fast"), "saturation.max_linear_mps"),
    (AdaptiveGainConfig(gain_at_zero=0.3), "adaptive_gain.gain_at_zero"),
    (AdaptiveGainConfig(gain_at_infinity=0.0), "adaptive_gain.gain_at_infinity"),
    (AdaptiveGainConfig(gain_at_infinity=math.nan), "adaptive_gain.gain_at_infinity"),
    (AdaptiveGainConfig(slope_at_zero=0.0), "adaptive_gain.slope_at_zero"),
    (AdaptiveGainConfig(gain_at_zero=math.inf), "adaptive_gain.gain_at_zero"),
])
def test_invalid_configurations_name_the_field(config, field):
    with pytest.raises(ConfigError, match=field.replace(".", r"\.")):
        config.validate()


def evaluate(port, builder, law, X_CO):
    """The value of ``port`` with the law's X_CO fixed."""
    builder.ExportInput(law.GetInputPort("X_CO"), "X_CO")
    builder.ExportOutput(port, "out")
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    diagram.GetInputPort("X_CO").FixValue(context, AbstractValue.Make(X_CO))
    return diagram.GetOutputPort("out").Eval(context)


def test_no_stage_is_the_law_itself():
    builder = DiagramBuilder()
    law = builder.AddNamedSystem("controller", PbvsController(X_OD=X_OD))
    port = add_command_stages(builder, law, saturation=None, adaptive_gain=None)
    assert len(builder.GetSystems()) == 1
    assert port.get_system().get_name() == "controller" and port.get_name() == "V_C"


def test_the_gain_then_the_saturation(rng):
    X_CO = RigidTransform(RotationMatrix.MakeXRotation(0.4), [0.3, -0.2, 2.5])
    builder = DiagramBuilder()
    law = builder.AddNamedSystem("controller", PbvsController(X_OD=X_OD, gain=1.0))
    port = add_command_stages(builder, law, saturation=VelocityLimits(0.05, 0.1),
                              adaptive_gain=AdaptiveGainConfig(4.0, 1.0, 30.0))
    names = [system.get_name() for system in builder.GetSystems()]
    assert names == ["controller", "adaptive_gain", "twist_saturation"]
    assert port.get_system().get_name() == "twist_saturation"
    X_CD = X_CO @ X_OD
    angle_axis = X_CD.rotation().ToAngleAxis()
    e = np.r_[X_CD.translation(), angle_axis.angle() * angle_axis.axis()]
    twist = (3.0 * math.exp(-10.0 * np.linalg.norm(e)) + 1.0) * e  # λ(‖e‖) e
    twist /= max(1.0, np.linalg.norm(twist[:3]) / 0.05, np.linalg.norm(twist[3:]) / 0.1)
    np.testing.assert_allclose(evaluate(port, builder, law, X_CO), twist, rtol=1e-12)


def test_the_adaptive_gain_needs_the_error():
    class NoError(LeafSystem):
        def __init__(self):
            super().__init__()
            self.DeclareVectorOutputPort("V_C", 6, lambda context, out: out.SetZero())

    builder = DiagramBuilder()
    law = builder.AddSystem(NoError())
    with pytest.raises(ConfigError, match=r"law 'NoError': the adaptive gain needs the law's "
                                          r'error \(an output port named "error"\)'):
        add_command_stages(builder, law, saturation=None, adaptive_gain=AdaptiveGainConfig())
    add_command_stages(builder, law, saturation=VelocityLimits(1.0), adaptive_gain=None)
    builder = DiagramBuilder()
    law = builder.AddSystem(PbvsController(X_OD=X_OD, gain=1.0))
    with pytest.raises(ConfigError, match=r"adaptive_gain\.slope_at_zero"):
        add_command_stages(builder, law, saturation=None,
                           adaptive_gain=AdaptiveGainConfig(slope_at_zero=-1.0))


V_MAX, W_MAX = 0.15, 0.3  # m/s, rad/s: both bind at the start
START = X_OD @ RigidTransform(RotationMatrix.MakeYRotation(0.5)
                              @ RotationMatrix.MakeZRotation(1.0),
                              [0.3, -0.2, -0.4])


def servo(adaptive: bool, horizon_s: float = 12.0):
    """The loop wired by hand; logs of the commanded twist, the law's unit-gain twist, the
    error and the camera state."""
    builder = DiagramBuilder()
    camera = builder.AddSystem(CameraKinematics(X_WC_initial=START))
    estimator = builder.AddSystem(TruePoseEstimator())
    law = builder.AddSystem(PbvsController(X_OD=X_OD, gain=1.0))
    saturation = builder.AddSystem(TwistSaturation(max_linear_mps=V_MAX,
                                                   max_angular_radps=W_MAX))
    builder.Connect(camera.GetOutputPort("X_WC"), estimator.GetInputPort("X_WC"))
    builder.Connect(estimator.GetOutputPort("X_CO"), law.GetInputPort("X_CO"))
    twist = law.GetOutputPort("V_C")
    if adaptive:
        gain = builder.AddSystem(AdaptiveGain(error_size=6, gain_at_zero=4.0,
                                              gain_at_infinity=1.0, slope_at_zero=30.0))
        builder.Connect(twist, gain.GetInputPort("V_C"))
        builder.Connect(law.GetOutputPort("error"), gain.GetInputPort("error"))
        twist = gain.GetOutputPort("V_C")
    builder.Connect(twist, saturation.GetInputPort("V_C"))
    builder.Connect(saturation.GetOutputPort("V_C"), camera.GetInputPort("V_C"))
    logs = [LogVectorOutput(port, builder) for port in (
        saturation.GetOutputPort("V_C"), law.GetOutputPort("V_C"), law.GetOutputPort("error"),
        camera.GetOutputPort("state"))]
    simulator = Simulator(builder.Build())
    ApplySimulatorConfig(SimulatorConfig(integration_scheme="runge_kutta5", accuracy=1e-8,
                                         max_step_size=0.02), simulator)
    simulator.AdvanceTo(horizon_s)
    context = simulator.get_context()
    return logs[0].FindLog(context).sample_times(), [log.FindLog(context).data().T
                                                     for log in logs]


def settling_time(t: np.ndarray, error: np.ndarray, fraction: float) -> float:
    """The first logged time at which ‖e‖ falls below ``fraction`` of ‖e(0)‖."""
    norm = np.linalg.norm(error, axis=1)
    return float(t[np.argmax(norm < fraction * norm[0])])


def test_closed_loop_keeps_the_limits_and_the_direction_and_converges_faster():
    t, (V_C, unit, error, state) = servo(adaptive=True)
    assert len(t) > 100
    assert np.all(np.linalg.norm(V_C[:, :3], axis=1) <= V_MAX * (1 + 1e-12))
    assert np.all(np.linalg.norm(V_C[:, 3:], axis=1) <= W_MAX * (1 + 1e-12))
    assert np.linalg.norm(unit[0, :3]) > 2 * V_MAX  # the saturation bound at the start
    # The direction is PBVS's: (p_CD, θu(R_CD)) from each logged camera pose, independently.
    for V, x in zip(V_C, state, strict=True):
        X_WC = RigidTransform(RotationMatrix(Quaternion(x[:4] / np.linalg.norm(x[:4]))),
                              x[4:])
        X_CD = X_WC.inverse() @ X_OD
        angle_axis = X_CD.rotation().ToAngleAxis()
        direction = np.r_[X_CD.translation(), angle_axis.angle() * angle_axis.axis()]
        if np.linalg.norm(direction) > 1e-9:
            cosine = V @ direction / (np.linalg.norm(V) * np.linalg.norm(direction))
            assert cosine == pytest.approx(1.0, abs=1e-9)
    # Each twist is the saturated λ(‖e‖) times the unit-gain twist (ViSP's formula here).
    gains = 3.0 * np.exp(-10.0 * np.linalg.norm(error, axis=1)) + 1.0
    scaled = gains[:, None] * unit
    scale = np.maximum.reduce([np.ones(len(t)), np.linalg.norm(scaled[:, :3], axis=1) / V_MAX,
                               np.linalg.norm(scaled[:, 3:], axis=1) / W_MAX])
    np.testing.assert_allclose(V_C, scaled / scale[:, None], rtol=1e-9, atol=1e-15)
    # Faster than the constant gain λ = λ∞ = 1 under the same limits.
    t_constant, (_, _, error_constant, _) = servo(adaptive=False)
    for fraction in (1e-1, 1e-2, 1e-3):
        adaptive_time = settling_time(t, error, fraction)
        constant_time = settling_time(t_constant, error_constant, fraction)
        assert 0.0 < adaptive_time < constant_time
    assert settling_time(t, error, 1e-3) < 0.7 * settling_time(t_constant, error_constant, 1e-3)
