"""Speed of one servo run per law and task, against the plain-numpy/scipy loop (issue 2).

Run:  python benchmarks/bench_runs.py [--repeats 7]

For each law and task it reports the median wall time of ``run_task`` (diagram build,
simulation, metrics), of the simulation alone, the integrator's steps and derivative
evaluations, µs per derivative evaluation, and the ratio to ``tests/reference_loop.py``
(the same closed loop in plain numpy, solved by scipy's RK45 with the same tolerances) timed
in the same process.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

import reference_loop

from drake_vs import run_task

CASES = [
    ("optical-axis-rotation", 180.0),
    ("optical-axis-translation", -1.0),
    ("y-axis-rotation", 30.0),
    ("feature-plane-rotation", 60.0),
    ("general-motion", 60.0),
]
METHODS = ["pbvs", "shortest-path"]


def median_time(function, *args, repeats: int) -> tuple[float, object]:
    """Median wall time of ``function(*args)`` over ``repeats`` calls, and its last value."""
    times, value = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        value = function(*args)
        times.append(time.perf_counter() - start)
    return statistics.median(times), value


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    run_task("pbvs", "general-motion", 10.0)  # warm-up: imports and first-call costs
    header = ("| method | task | amount | run_task ms | simulate ms | steps | derivative evals "
              "| µs / eval | scipy loop ms | scipy evals | ratio run_task / scipy |")
    print(header)
    print("|---" * 11 + "|")
    for method in METHODS:
        for task, amount in CASES:
            drake_s, result = median_time(run_task, method, task, amount, repeats=args.repeats)
            sim_s = statistics.median(
                run_task(method, task, amount).wall_time_s for _ in range(args.repeats)
            )
            scipy_s, reference = median_time(
                reference_loop.simulate, method, task, amount, repeats=args.repeats
            )
            evals = result.derivative_evaluations
            print(
                f"| {method} | {task} | {amount:g} | {drake_s * 1e3:.1f} | {sim_s * 1e3:.1f} "
                f"| {result.integrator_steps} | {evals} | {sim_s / evals * 1e6:.0f} "
                f"| {scipy_s * 1e3:.1f} | {reference['nfev']} | {drake_s / scipy_s:.2f} |"
            )


if __name__ == "__main__":
    main()
