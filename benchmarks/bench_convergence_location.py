"""Locating the time to convergence: dense output (what drake_vs does) against a witness.

Run:  python benchmarks/bench_convergence_location.py [--repeats 7]

The metrics (docs/metrics.md) locate the first time the mean pixel error falls below 1 px to
better than 1 ms.
drake_vs bisects a dense output of the integrator's steps (the cubic Hermite interpolant of
the logged step-end states and rates) inside the step where the crossing happened, after the
run. The alternative is a Drake witness function, which makes the integrator isolate
the crossing with extra steps. Both are compared here with the closed form of PBVS under a
pure optical-axis rotation (θ(t) = θ₀ e^(−λt), each point's error 2 rᵢ sin(θ/2)).
"""

import argparse
import statistics
import time

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from pydrake.systems.framework import (
    DiagramBuilder,
    LeafSystem,
    PublishEvent,
    WitnessFunctionDirection,
)

from drake_vs import Scenario, run_task
from drake_vs.loop.diagram import make_diagram
from drake_vs.simulation import metrics


def closed_form_time(amount_deg: float) -> float:
    scenario = Scenario(method="pbvs", task="optical-axis-rotation", amount=amount_deg)
    s_star = make_diagram(scenario=scenario).s_star.reshape(-1, 2)
    radius = np.mean(np.linalg.norm(s_star - scenario.camera.principal_point_px, axis=1))
    return float(np.log(np.radians(amount_deg) / (2 * np.arcsin(1 / (2 * radius)))))


class ConvergenceWitness(LeafSystem):
    """A witness on 1 px − mean pixel error; records the isolated time, then stops the run."""

    def __init__(self, s_star: np.ndarray) -> None:
        super().__init__()
        self._s_star = s_star
        self._points = self.DeclareVectorInputPort("image_points", len(s_star))
        self.crossing_time: float | None = None
        self._witness = self.MakeWitnessFunction(
            "converged",
            WitnessFunctionDirection.kNegativeThenNonNegative,
            self._margin,
            PublishEvent(self._record),
        )

    def _margin(self, context) -> float:
        points = self._points.Eval(context)[None, :]
        return 1.0 - float(metrics.mean_pixel_error(points, self._s_star)[0])

    def _record(self, context, event) -> None:
        if self.crossing_time is None:
            self.crossing_time = context.get_time()

    def DoGetWitnessFunctions(self, context):
        return [self._witness]


def witness_run(amount_deg: float) -> tuple[float, int, int]:
    """(crossing time, steps, derivative evaluations) with a witness in the loop."""
    scenario = Scenario(method="pbvs", task="optical-axis-rotation", amount=amount_deg)
    loop = make_diagram(scenario=scenario)
    builder = DiagramBuilder()
    servo = builder.AddSystem(loop.diagram)
    witness = builder.AddSystem(ConvergenceWitness(loop.s_star))
    builder.Connect(servo.GetOutputPort("image_points"), witness.get_input_port())
    diagram = builder.Build()
    simulator = Simulator(diagram)
    ApplySimulatorConfig(scenario.simulator_config, simulator)
    simulator.get_mutable_context().SetAccuracy(scenario.simulator_config.accuracy)
    simulator.Initialize()
    while witness.crossing_time is None and simulator.get_context().get_time() < 30.0:
        simulator.AdvanceTo(simulator.get_context().get_time() + 0.1)
    integrator = simulator.get_integrator()
    return (witness.crossing_time, integrator.get_num_steps_taken(),
            integrator.get_num_derivative_evaluations())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    print("| amount deg | closed form s | dense: error ms | steps | ms "
          "| witness: error ms | steps | ms |")
    print("|---" * 8 + "|")
    for amount in (30.0, 90.0, 170.0):
        expected = closed_form_time(amount)
        dense_times, witness_times = [], []
        for _ in range(args.repeats):
            start = time.perf_counter()
            dense = run_task("pbvs", "optical-axis-rotation", amount)
            dense_times.append(time.perf_counter() - start)
            start = time.perf_counter()
            crossing, steps, _ = witness_run(amount)
            witness_times.append(time.perf_counter() - start)
        print(f"| {amount:g} | {expected:.6f} "
              f"| {(dense.metrics.time_to_convergence_s - expected) * 1e3:+.2e} "
              f"| {dense.integrator_steps} | {statistics.median(dense_times) * 1e3:.1f} "
              f"| {(crossing - expected) * 1e3:+.2e} | {steps} "
              f"| {statistics.median(witness_times) * 1e3:.1f} |")


if __name__ == "__main__":
    main()
