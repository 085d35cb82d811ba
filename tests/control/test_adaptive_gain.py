"""ViSP's adaptive gain (drake_vs.control.adaptive_gain) against ViSP's formula written here
again, its limits and slope, the system, and the claim it rests on: every built-in law's
twist is linear in its gain (docs/laws/index.md)."""

import math

import numpy as np
import pytest
from support.law_inputs import LAWS, fixed_context, make_law
from support.poses import random_camera_pose

from drake_vs.control import AdaptiveGain, adaptive_gain

# (λ₀, λ∞, λ′₀): ViSP's example vpAdaptiveGain(4, 0.4, 30), its default constructor's
# values, and the closed-loop test's.
PARAMETERS = [(4.0, 0.4, 30.0), (1.666, 0.1666, 1.666), (4.0, 1.0, 30.0), (2.0, 1.9, 0.05)]


def visp(x: float, l0: float, linf: float, slope: float) -> float:
    """vpAdaptiveGain::value_const: a e^(−b x) + c with a = λ₀ − λ∞, b = λ′₀ / a, c = λ∞."""
    a = l0 - linf
    b = slope / a
    return a * math.exp(-b * x) + linf


@pytest.mark.parametrize("parameters", PARAMETERS)
def test_is_visp_formula_at_sampled_errors(rng, parameters):
    for x in np.r_[0.0, rng.exponential(0.2, size=200), 1e-9, 10.0, 1e3]:
        assert adaptive_gain(x, *parameters) == pytest.approx(visp(x, *parameters),
                                                              rel=1e-14, abs=1e-300)


@pytest.mark.parametrize("parameters", PARAMETERS)
def test_gain_at_zero_at_infinity_and_slope(parameters):
    l0, linf, slope = parameters
    assert adaptive_gain(0.0, *parameters) == pytest.approx(l0, rel=1e-15)
    assert adaptive_gain(1e6, *parameters) == pytest.approx(linf, rel=1e-15)
    scale = (l0 - linf) / slope  # the exponential's length scale in x
    above = [adaptive_gain(k * scale, *parameters) - linf for k in (0.5, 2.0, 8.0)]
    assert above[0] > above[1] > above[2] > 0.0  # falls monotonically to λ∞
    h = 1e-6 * scale
    derivative = (adaptive_gain(h, *parameters) - adaptive_gain(-h, *parameters)) / (2 * h)
    assert derivative == pytest.approx(-slope, rel=1e-6)


def test_equal_gains_are_a_constant_gain(rng):
    for x in rng.exponential(1.0, size=50):
        assert adaptive_gain(x, 0.7, 0.7, 30.0) == 0.7
    assert adaptive_gain(0.0, 0.7, 0.7, 30.0) == 0.7


def test_the_system_scales_the_twist_by_the_gain_of_the_error_norm(rng):
    system = AdaptiveGain(error_size=12, gain_at_zero=4.0, gain_at_infinity=1.0,
                          slope_at_zero=30.0)
    assert system.GetInputPort("V_C").size() == system.GetOutputPort("V_C").size() == 6
    assert system.GetInputPort("error").size() == 12
    context = system.CreateDefaultContext()
    for _ in range(50):
        V_C, error = rng.normal(size=6), rng.normal(size=12) * rng.uniform(0.0, 0.3)
        system.GetInputPort("V_C").FixValue(context, V_C)
        system.GetInputPort("error").FixValue(context, error)
        gain = visp(math.sqrt(float(error @ error)), 4.0, 1.0, 30.0)
        np.testing.assert_allclose(system.GetOutputPort("V_C").Eval(context), gain * V_C,
                                   rtol=1e-14)
    # The defaults are ViSP's example.
    default = AdaptiveGain(error_size=6)
    assert (default.gain_at_zero, default.gain_at_infinity, default.slope_at_zero) == (
        4.0, 0.4, 30.0)


@pytest.mark.parametrize(("arguments", "field"), [
    ({"gain_at_zero": 0.5, "gain_at_infinity": 1.0}, "gain_at_zero"),
    ({"gain_at_infinity": 0.0}, "gain_at_infinity"),
    ({"gain_at_infinity": math.nan}, "gain_at_infinity"),
    ({"slope_at_zero": -1.0}, "slope_at_zero"),
    ({"gain_at_zero": math.inf}, "gain_at_zero"),
    ({"error_size": 0}, "error_size"),
    ({"error_size": 2.5}, "error_size"),
])
def test_bad_parameters_name_themselves(arguments, field):
    with pytest.raises(ValueError, match=field):
        AdaptiveGain(**{"error_size": 6, **arguments})


@pytest.mark.parametrize("method", LAWS)
def test_every_law_is_linear_in_its_gain(rng, method):
    """V_C(λ) = λ V_C(1): the law at gain 1 times λ(‖e‖) is the law at the adaptive gain."""
    unit, law = make_law(method, 1.0), make_law(method, 2.7)
    for _ in range(10):
        X_CO = random_camera_pose(rng).inverse()
        V_1 = unit.GetOutputPort("V_C").Eval(fixed_context(unit, X_CO))
        V_2 = law.GetOutputPort("V_C").Eval(fixed_context(law, X_CO))
        assert np.linalg.norm(V_1) > 1e-3
        np.testing.assert_allclose(V_2, 2.7 * V_1, rtol=1e-12, atol=1e-14)
