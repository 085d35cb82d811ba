"""Each law's run against a plain numpy + scipy loop, in paired runs, with the speed targets.

Run:  python benchmarks/bench_speed.py [--pairs 9] [--all-tasks]

A pair is one run of ``run_task`` (the loop built once beforehand, the metrics included) and,
straight after it, one run of the same law in the plain loop (``tests/support``: numpy, the
true pose, scipy's RK45 at the same tolerances). Because this machine's speed drifts, the
figure is the median over the pairs of the ratio within a pair, not a ratio of two medians.
The hybrid and 2.5-D laws are compared with the shortest-path plain loop (which the hybrid
law equals on exact data). Targets: every law with its default estimator at most 1.0 times
its plain loop; IBVS and the partitioned law at most 0.7; hybrid and 2.5-D at most 1.5 times
the shortest-path plain loop.
"""

import argparse
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from support import reference_laws

from drake_vs import run_task
from drake_vs.loop.methods import resolved_estimator

# (law, task, amount, the plain loop's law, the target ratio)
CASES = [
    ("pbvs", "optical-axis-rotation", 180.0, "pbvs", 1.0),
    ("shortest-path", "general-motion", 40.0, "shortest-path", 1.0),
    ("deguchi", "general-motion", 40.0, "deguchi", 1.0),
    ("ibvs", "optical-axis-rotation", 90.0, "ibvs", 0.7),
    ("partitioned", "optical-axis-rotation", 90.0, "partitioned", 0.7),
    ("hybrid", "general-motion", 40.0, "shortest-path", 1.5),
    ("2.5d", "general-motion", 40.0, "shortest-path", 1.5),
]
TASKS = [("optical-axis-rotation", 90.0), ("optical-axis-translation", -1.0),
         ("y-axis-rotation", 30.0), ("feature-plane-rotation", 60.0),
         ("general-motion", 40.0)]


def timed(function, *args, **kwargs) -> tuple[float, object]:
    start = time.perf_counter()
    value = function(*args, **kwargs)
    return time.perf_counter() - start, value


def paired(law: str, task: str, amount: float, plain_law: str, pairs: int) -> dict:
    """Median times and the median within-pair ratio of ``pairs`` back-to-back pairs."""
    run_task(law, task, amount)  # build the loop and warm it
    reference_laws.simulate(plain_law, task, amount)
    ours, plain, ratios = [], [], []
    result = reference = None
    for _ in range(pairs):
        ours_s, result = timed(run_task, law, task, amount)
        plain_s, reference = timed(reference_laws.simulate, plain_law, task, amount)
        ours.append(ours_s)
        plain.append(plain_s)
        ratios.append(ours_s / plain_s)
    return {"ours_ms": 1e3 * statistics.median(ours),
            "plain_ms": 1e3 * statistics.median(plain),
            "ratio": statistics.median(ratios),
            "evaluations": result.derivative_evaluations, "plain_evaluations": reference["nfev"],
            "estimator": resolved_estimator(result.scenario),
            "termination": result.metrics.termination}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pairs", type=int, default=9)
    parser.add_argument("--all-tasks", action="store_true",
                        help="every law on each of the five tasks, not one task a law")
    args = parser.parse_args()
    cases = CASES
    if args.all_tasks:
        cases = [(law, task, amount, plain, target) for law, _, _, plain, target in CASES
                 for task, amount in TASKS]
    print("| law | estimator | task | amount | drake_vs ms | plain loop | plain ms "
          "| evaluations (plain) | ratio (median of pairs) | target | met | termination |")
    print("|---" * 12 + "|")
    for law, task, amount, plain_law, target in cases:
        row = paired(law, task, amount, plain_law, args.pairs)
        print(f"| {law} | {row['estimator']} | {task} | {amount:g} | {row['ours_ms']:.1f} "
              f"| {plain_law} | {row['plain_ms']:.1f} "
              f"| {row['evaluations']} ({row['plain_evaluations']}) | {row['ratio']:.2f} "
              f"| {target:.1f} | {'yes' if row['ratio'] <= target else 'no'} "
              f"| {row['termination']} |", flush=True)


if __name__ == "__main__":
    main()
