"""Speed of one servo run per law, estimator and task, against a plain-numpy/scipy loop.

Run:  python benchmarks/bench_runs.py [--repeats 7]

For each law, estimator and task it reports the median wall time of ``run_task`` (diagram
build, simulation, metrics), of the simulation alone, the integrator's steps and derivative
evaluations, µs per derivative evaluation, and the ratio to ``tests/support/reference_laws.py``
(the same closed loop on the true pose in plain numpy, solved by scipy's RK45 with the same
tolerances) timed in the same process. The hybrid and 2.5-D laws are compared with the plain
loop of the shortest-path law, which the hybrid law equals on exact data. For ratios that a
drifting machine does not bias, use ``bench_speed.py`` (paired runs).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from support import reference_laws

from drake_vs import run_task

CASES = [
    ("optical-axis-rotation", 180.0),
    ("optical-axis-translation", -1.0),
    ("y-axis-rotation", 30.0),
    ("feature-plane-rotation", 60.0),
    ("general-motion", 60.0),
]
# (law, estimator, the reference loop's law)
VARIANTS = [
    ("pbvs", "true-pose", "pbvs"),
    ("pbvs", "fiore", "pbvs"),
    ("shortest-path", "true-pose", "shortest-path"),
    ("shortest-path", "fiore", "shortest-path"),
    ("hybrid", "homography", "shortest-path"),
    ("deguchi", "fiore", "deguchi"),
    ("ibvs", "none", "ibvs"),
    ("2.5d", "homography", "shortest-path"),
    ("partitioned", "none", "partitioned"),
]


def median_time(function, *args, repeats: int, **kwargs) -> tuple[float, object]:
    """Median wall time of ``function(*args, **kwargs)`` over ``repeats`` calls, and its last
    value."""
    times, value = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        value = function(*args, **kwargs)
        times.append(time.perf_counter() - start)
    return statistics.median(times), value


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    run_task("pbvs", "general-motion", 10.0)  # warm-up: imports and first-call costs
    header = ("| method | estimator | task | amount | run_task ms | simulate ms | steps "
              "| derivative evals | µs / eval | scipy loop ms | scipy evals | ratio to scipy "
              "| termination |")
    print(header)
    print("|---" * 13 + "|")
    for method, estimator, reference_law in VARIANTS:
        for task, amount in CASES:
            drake_s, result = median_time(run_task, method, task, amount, repeats=args.repeats,
                                          estimator=estimator)
            sim_s = statistics.median(
                run_task(method, task, amount, estimator=estimator).wall_time_s
                for _ in range(args.repeats)
            )
            evals = result.derivative_evaluations
            scipy_s, reference = median_time(
                reference_laws.simulate, reference_law, task, amount, repeats=args.repeats
            )
            print(
                f"| {method} | {estimator} | {task} | {amount:g} | {drake_s * 1e3:.1f} "
                f"| {sim_s * 1e3:.1f} | {result.integrator_steps} | {evals} "
                f"| {sim_s / evals * 1e6:.0f} | {scipy_s * 1e3:.1f} | {reference['nfev']} "
                f"| {drake_s / scipy_s:.2f} | "
                f"{result.metrics.termination} |"
            )


if __name__ == "__main__":
    main()
