"""Speed of the arm with dynamics against the kinematic arm: paired runs, back to back.

Run:  python benchmarks/bench_arm_dynamics.py [--pairs 7]

Per law and task on the Panda (the arm study's scene, scaled by 0.3), ``--pairs`` times: a
kinematic run, then the same run with ``arm: {dynamics: true}`` (the loop built once each,
so the times are the runs'), and the median of the pairs' ratios — the machine's speed
drifts, and a paired ratio cancels it. The target: a dynamic run within 3× of the kinematic.
"""

import argparse
import statistics
import time

from drake_vs.config.scenario import Scenario, scenario_with
from drake_vs.simulation.simulate import run
from drake_vs.studies.arm import scaled_amount, scaled_scene

CASES = [
    ("pbvs", "optical-axis-rotation", 120.0),
    ("shortest-path", "general-motion", 40.0),
    ("ibvs", "optical-axis-rotation", 90.0),
    ("partitioned", "y-axis-rotation", 30.0),
    ("2.5d", "optical-axis-translation", -1.0),
]


def scenario(method: str, task: str, amount: float, dynamics: bool) -> Scenario:
    scene = scaled_scene(Scenario(), 0.3)
    return scenario_with(scene, method=method, task=task,
                         amount=scaled_amount(task, amount, 0.3),
                         arm={"model": "panda", "dynamics": dynamics})


def timed(scenario_: Scenario):
    start = time.perf_counter()
    result = run(scenario=scenario_)
    return time.perf_counter() - start, result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pairs", type=int, default=7)
    args = parser.parse_args()
    print(f"{'law':14s} {'task':26s} {'kin ms':>7s} {'dyn ms':>7s} {'ratio':>6s} "
          f"{'steps kin/dyn':>14s}  ends (kinematic, dynamic)")
    ratios = []
    for case in CASES:
        kinematic, dynamic = scenario(*case, False), scenario(*case, True)
        timed(kinematic), timed(dynamic)  # build both loops
        pairs = [(timed(kinematic), timed(dynamic)) for _ in range(args.pairs)]
        ratio = statistics.median(d[0] / k[0] for k, d in pairs)
        ratios.append(ratio)
        (_, k_run), (_, d_run) = pairs[-1]
        k_ms = 1e3 * statistics.median(k[0] for k, _ in pairs)
        d_ms = 1e3 * statistics.median(d[0] for _, d in pairs)
        print(f"{case[0]:14s} {case[1]:26s} {k_ms:7.1f} {d_ms:7.1f} {ratio:6.2f} "
              f"{k_run.integrator_steps:6d}/{d_run.integrator_steps:<7d}  "
              f"{k_run.metrics.termination}, {d_run.metrics.termination}")
    print(f"median paired ratio over the cases: {statistics.median(ratios):.2f} "
          f"(largest {max(ratios):.2f}; target ≤ 3)")


if __name__ == "__main__":
    main()
