"""The velocity saturation (drake_vs.control.saturation): the whole twist scaled by
s = min(1, v_max/‖v‖, ω_max/‖ω‖), on random twists, against a second formulation."""

import math

import numpy as np
import pytest

from drake_vs.control import TwistSaturation, saturate_twist


def cosine(a: np.ndarray, b: np.ndarray) -> float:
    return float(a @ b / (np.linalg.norm(a) * np.linalg.norm(b)))


def expected(V_C: np.ndarray, v_max: float | None, w_max: float | None) -> np.ndarray:
    """The twist divided by the largest of 1 and its speeds in units of their limits."""
    excess = [1.0]
    if v_max is not None:
        excess.append(math.hypot(*V_C[:3]) / v_max)
    if w_max is not None:
        excess.append(math.hypot(*V_C[3:]) / w_max)
    return V_C / max(excess)


def random_twists(rng: np.random.Generator, count: int) -> np.ndarray:
    # Speeds over five decades, so that either part, both or neither exceed the limits.
    return rng.normal(size=(count, 6)) * 10.0 ** rng.uniform(-2, 3, size=(count, 1))


def test_keeps_the_direction_and_both_limits(rng):
    saturated = 0
    for V_C in random_twists(rng, 2000):
        v_max, w_max = rng.uniform(0.05, 2.0), rng.uniform(0.05, 2.0)
        out = saturate_twist(V_C, v_max, w_max)
        assert cosine(out, V_C) == pytest.approx(1.0, abs=1e-12)
        assert np.linalg.norm(out[:3]) <= v_max * (1 + 1e-12)
        assert np.linalg.norm(out[3:]) <= w_max * (1 + 1e-12)
        np.testing.assert_allclose(out, expected(V_C, v_max, w_max), rtol=1e-12, atol=0.0)
        if np.linalg.norm(V_C[:3]) > v_max or np.linalg.norm(V_C[3:]) > w_max:
            saturated += 1
            # The binding limit is met exactly: no more slowing than needed.
            reach = max(np.linalg.norm(out[:3]) / v_max, np.linalg.norm(out[3:]) / w_max)
            assert reach == pytest.approx(1.0, rel=1e-12)
    assert 500 < saturated < 1900  # both cases were drawn


def test_is_the_identity_under_the_limits(rng):
    for V_C in random_twists(rng, 500):
        v_max = np.linalg.norm(V_C[:3]) * rng.uniform(1.0, 3.0)
        w_max = np.linalg.norm(V_C[3:]) * rng.uniform(1.0, 3.0)
        np.testing.assert_array_equal(saturate_twist(V_C, v_max, w_max), V_C)
        np.testing.assert_array_equal(saturate_twist(V_C, None, None), V_C)
    np.testing.assert_array_equal(saturate_twist(np.zeros(6), 0.1, 0.1), np.zeros(6))


def test_an_absent_limit_imposes_nothing(rng):
    for V_C in random_twists(rng, 200):
        out = saturate_twist(V_C, None, 0.2)
        np.testing.assert_allclose(out, expected(V_C, None, 0.2), rtol=1e-12)
        assert np.linalg.norm(out[3:]) <= 0.2 * (1 + 1e-12)
        out = saturate_twist(V_C, 0.3, None)
        np.testing.assert_allclose(out, expected(V_C, 0.3, None), rtol=1e-12)
    # A pure rotation under a linear limit only, and the reverse: untouched.
    spin = np.array([0.0, 0.0, 0.0, 5.0, -3.0, 1.0])
    np.testing.assert_array_equal(saturate_twist(spin, 0.1, None), spin)
    np.testing.assert_allclose(saturate_twist(spin, None, 1.0), spin / np.linalg.norm(spin[3:]))


def test_per_axis_clipping_would_turn_the_twist():
    """Why the whole twist is scaled: clipping each component turns it off its direction."""
    V_C = np.array([1.0, 0.1, 0.0, 0.0, 0.0, 0.0])
    clipped = np.clip(V_C, -0.2, 0.2)
    assert cosine(clipped, V_C) < 0.95
    assert cosine(saturate_twist(V_C, 0.2, None), V_C) == pytest.approx(1.0, abs=1e-15)


def test_the_system_saturates_its_input(rng):
    system = TwistSaturation(max_linear_mps=0.25, max_angular_radps=0.5)
    assert [system.get_input_port(i).get_name() for i in range(system.num_input_ports())] == [
        "V_C"]
    assert system.GetInputPort("V_C").size() == system.GetOutputPort("V_C").size() == 6
    context = system.CreateDefaultContext()
    for V_C in random_twists(rng, 50):
        system.GetInputPort("V_C").FixValue(context, V_C)
        np.testing.assert_allclose(system.GetOutputPort("V_C").Eval(context),
                                   expected(V_C, 0.25, 0.5), rtol=1e-12)
    free = TwistSaturation()
    context = free.CreateDefaultContext()
    free.GetInputPort("V_C").FixValue(context, 1e6 * np.ones(6))
    np.testing.assert_array_equal(free.GetOutputPort("V_C").Eval(context), 1e6 * np.ones(6))


@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, math.inf])
def test_a_limit_must_be_a_finite_positive_speed(bad):
    with pytest.raises(ValueError, match="max_linear_mps"):
        TwistSaturation(max_linear_mps=bad)
    with pytest.raises(ValueError, match="max_angular_radps"):
        TwistSaturation(max_angular_radps=bad)
    with pytest.raises(ValueError, match="6 components"):
        saturate_twist(np.ones(3), 1.0, 1.0)
