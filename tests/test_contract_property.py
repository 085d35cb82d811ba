"""The contract for every input, drawn by Hypothesis from the whole Scenario schema: either a
one-line ConfigError, or a run that ends with a stated reason and finite, JSON-ready metrics.

Numbers include extremes and non-finite values, and fields get values of the wrong type, in
YAML (the command line's path) and in Python (``scenario_with``). Each run is bounded by a
small ``limits.max_steps``, so that CI stays within its time. On a failure Hypothesis prints
the falsifying example and the blob that reproduces it (``@reproduce_failure``).
"""

import json
import math
import sys
import types

import numpy as np
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from pydrake.common.yaml import yaml_dump

from drake_vs.config.scenario import ConfigError, load_scenario, scenario_with
from drake_vs.config.tasks import TASKS
from drake_vs.loop.methods import METHODS
from drake_vs.simulation.metrics import TERMINATIONS
from drake_vs.simulation.simulate import run

CONTRACT = settings(max_examples=80, deadline=None, database=None, print_blob=True,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])

EXTREMES = st.sampled_from([0.0, -1.0, 1e-300, 1e300, -1e300, math.inf, -math.inf, math.nan])
WRONG = st.sampled_from(["", "no", "abc", [], [1, 2], {}, {"a": 1}, None, True])


def mostly(sensible: st.SearchStrategy, *others: st.SearchStrategy) -> st.SearchStrategy:
    """``sensible`` about four times in five, else one of ``others``."""
    return st.one_of(*[sensible] * (4 * len(others)), *others)


def numbers(low: float, high: float) -> st.SearchStrategy:
    """Mostly values in [low, high], sometimes extremes, sometimes wrong types."""
    return mostly(st.floats(low, high), EXTREMES, WRONG)


def counts(low: int, high: int) -> st.SearchStrategy:
    return mostly(st.integers(low, high), st.sampled_from([-1, 10**12, 2**64, 2.5]), WRONG)


def names(valid) -> st.SearchStrategy:
    return mostly(st.sampled_from(list(valid)), st.sampled_from(["", "nope", "PBVS"]), WRONG)


def vectors(size: int, low: float, high: float) -> st.SearchStrategy:
    right = st.lists(st.floats(low, high), min_size=size, max_size=size)
    wrong = st.lists(st.one_of(st.floats(low, high), EXTREMES), min_size=0, max_size=size + 1)
    return mostly(right, wrong, WRONG)


def poses(low_z: float, high_z: float) -> st.SearchStrategy:
    translation = st.one_of(st.tuples(st.floats(-0.5, 0.5), st.floats(-0.5, 0.5),
                                      st.floats(low_z, high_z)).map(list),
                            vectors(3, -3.0, 3.0))
    rpy = st.fixed_dictionaries({"_tag": st.just("!Rpy"), "deg": vectors(3, -200.0, 200.0)})
    return st.fixed_dictionaries({}, optional={"translation": translation, "rotation": rpy})


POINTS = st.one_of(
    st.lists(st.tuples(st.floats(-0.3, 0.3), st.floats(-0.3, 0.3),
                       st.sampled_from([0.0, 0.0, -0.1, 0.1])).map(list),
             min_size=1, max_size=8),
    st.just([[0, 0, 0], [0.1, 0, 0], [0.2, 0, 0], [0.3, 0, 0]]),  # collinear
    st.just([[0, 0, 0]] * 4),  # coincident
    WRONG,
)

SCENARIO_FIELDS = {
    "method": names(METHODS),
    "task": names(TASKS),
    "amount": numbers(-200.0, 200.0),
    "gain": numbers(0.01, 20.0),
    "estimator": names(["auto", "true-pose", "fiore", "homography", "none"]),
    "goal_distance_estimate_m": st.none() | numbers(0.1, 5.0),
    "goal_distance_scale": numbers(0.1, 3.0),
    "ibvs_depth": names(["current", "desired", "mean"]),
    "horizon_s": numbers(0.05, 3.0),
    "convergence_px": numbers(0.01, 50.0),
    "stop_at_convergence": st.booleans() | WRONG,
    "divergence_factor": numbers(1.0, 200.0),
    "sensor": st.fixed_dictionaries({}, optional={
        "frame_period_s": st.none() | numbers(0.001, 0.5),
        "latency_frames": counts(0, 4),
        "noise_std_px": numbers(0.0, 3.0),
        "noise_seed": counts(0, 10),
    }),
    "calibration": st.fixed_dictionaries({}, optional={
        "focal_scale": numbers(0.5, 2.0),
        "principal_point_offset_px": vectors(2, -50.0, 50.0),
    }),
    "camera": st.fixed_dictionaries({}, optional={
        "focal_px": numbers(100.0, 3000.0),
        "principal_point_px": vectors(2, 0.0, 1024.0),
        "image_size_px": vectors(2, 1.0, 2048.0),
        "image_plane": names(["finite", "infinite", "task"]),
    }),
    "target": st.fixed_dictionaries({}, optional={
        "points_O": POINTS,
        "plane_point_indices": st.lists(st.integers(-1, 8), max_size=6) | WRONG,
    }),
    "X_OD": poses(-3.0, 1.0),
    "X_DC_initial": st.none() | poses(-1.0, 1.0),
    "simulator_config": st.fixed_dictionaries({}, optional={
        "integration_scheme": names(["runge_kutta5", "runge_kutta3", "explicit_euler",
                                     "radau3", "cenic"]),
        "max_step_size": numbers(1e-3, 40.0),
        "accuracy": numbers(1e-8, 1.0),
        "use_error_control": st.booleans() | WRONG,
    }),
    "arm": st.none() | st.fixed_dictionaries({}, optional={
        "mapping": names(["dls", "dik"]),
        "dls_max_damping": numbers(0.0, 0.2),
        "initial_joint_positions_deg": st.none() | vectors(6, -180.0, 180.0),
        "goal_joint_positions_deg": vectors(6, -180.0, 180.0),
        "velocity_limits_deg_s": st.none() | vectors(6, -10.0, 400.0),
    }),
}

# Each run is short: its steps are bounded, whatever the drawn horizon and step.
BOUNDED = {"limits": {"max_steps": 3000}}


def _holds_the_contract(make_scenario) -> None:
    try:
        result = run(scenario=make_scenario())
    except ConfigError as error:
        message = str(error)
        assert message and "\n" not in message, repr(message)
        event("refused")
        return
    event(f"ran: {result.metrics.termination}")
    assert result.metrics.termination in TERMINATIONS
    message = result.termination_message
    assert message and "\n" not in message, repr(message)
    summary = result.summary()
    json.dumps(summary, allow_nan=False)  # every number finite (None where undefined)
    for key, value in summary.items():
        if isinstance(value, float):
            assert math.isfinite(value), key


def scenario_fields(names: list[str]) -> st.SearchStrategy:
    """A few of the Scenario's fields (at most four), each drawn from its strategy."""
    return st.lists(st.sampled_from(names), max_size=4, unique=True).flatmap(
        lambda chosen: st.fixed_dictionaries({n: SCENARIO_FIELDS[n] for n in chosen}))


@CONTRACT
@given(scenario_fields(list(SCENARIO_FIELDS)))
def test_every_yaml_scenario_is_an_error_or_a_run_with_a_reason(fields):
    text = yaml_dump({**fields, **BOUNDED})  # Drake's: tags such as !Rpy as "_tag" keys
    _holds_the_contract(lambda: load_scenario(data=text))


@CONTRACT
@given(scenario_fields([n for n in SCENARIO_FIELDS if n not in ("X_OD", "X_DC_initial")]))
def test_every_python_scenario_is_an_error_or_a_run_with_a_reason(fields):
    _holds_the_contract(lambda: scenario_with(**fields, **BOUNDED))


# Laws from outside the package with drawn ports: each input and output a name (one a law
# may have, or another), a kind (a vector of a drawn size, a RigidTransform, a str) and, for
# a vector output, what it gives (zeros, a small twist, NaN).
PORT_NAMES = ["X_CO", "homography", "image_points", "depths", "V_C", "error", "twist", ""]
PORT_KINDS = st.one_of(st.tuples(st.just("vector"), st.integers(0, 20)),
                       st.just(("pose", None)), st.just(("text", None)))
ANY_PORT = st.tuples(st.sampled_from(PORT_NAMES), PORT_KINDS)
# The ports the standard set-up's law may have (six points), mostly drawn.
LAW_INPUT = st.sampled_from([("X_CO", ("pose", None)), ("image_points", ("vector", 12)),
                             ("depths", ("vector", 6))])
# Mostly distinct names (Drake refuses a second port of a name: that is drawn too).
INPUTS = st.tuples(st.lists(mostly(LAW_INPUT, ANY_PORT), max_size=3), st.integers(0, 9)).map(
    lambda drawn: drawn[0] if drawn[1] == 0 else list({n: (n, k) for n, k in drawn[0]}.values()))
OUTPUTS = st.tuples(st.integers(0, 9).map(lambda i: [] if i == 0 else [("V_C", ("vector", 6))]),
                    st.lists(mostly(st.tuples(st.just("error"), st.tuples(
                        st.just("vector"), st.integers(1, 12))), ANY_PORT), max_size=2,
                             unique_by=lambda port: port[0])
                    ).map(lambda parts: parts[0] + parts[1])
OUTPUT_VALUES = st.sampled_from([0.0, 0.01, math.nan])
_OUTSIDE = types.ModuleType("contract_outside_laws")
sys.modules[_OUTSIDE.__name__] = _OUTSIDE


def outside_law(inputs: list, outputs: list, value: float) -> str:
    """A LeafSystem class with these ports, put in a module of its own; its method path."""
    from pydrake.common.value import AbstractValue
    from pydrake.math import RigidTransform
    from pydrake.systems.framework import LeafSystem

    def declare(system: LeafSystem, ports: list, output: bool) -> None:
        for index, (name, (kind, size)) in enumerate(ports):
            name = name or f"port{index}"  # Drake names an unnamed port itself
            if output and kind == "vector":
                system.DeclareVectorOutputPort(
                    name, size, lambda context, out: out.SetFromVector(
                        np.full(out.size(), value)))
            elif output:
                model = AbstractValue.Make(RigidTransform() if kind == "pose" else "")
                system.DeclareAbstractOutputPort(name, model.Clone, lambda context, out: None)
            elif kind == "vector":
                system.DeclareVectorInputPort(name, size)
            else:
                system.DeclareAbstractInputPort(
                    name, AbstractValue.Make(RigidTransform() if kind == "pose" else ""))

    class Law(LeafSystem):
        def __init__(self) -> None:
            super().__init__()
            declare(self, inputs, output=False)
            declare(self, outputs, output=True)

    name = f"Law{len(vars(_OUTSIDE))}"
    setattr(_OUTSIDE, name, Law)
    return f"{_OUTSIDE.__name__}:{name}"


@CONTRACT
@given(INPUTS, OUTPUTS, OUTPUT_VALUES,
       mostly(st.just("auto"), st.sampled_from(["true-pose", "homography", "none"])),
       mostly(st.just(False), st.just(True)))
def test_every_outside_law_is_an_error_or_a_run_with_a_reason(inputs, outputs, value,
                                                              estimator, adaptive):
    method = outside_law(inputs, outputs, value)
    extra = {"adaptive_gain": {}} if adaptive else {}
    _holds_the_contract(lambda: scenario_with(
        method=method, estimator=estimator, task="general-motion", amount=20.0,
        horizon_s=0.5, **extra, **BOUNDED))
