"""Where a run's time goes: cProfile of repeated runs of one law through one built loop.

Run:  python benchmarks/profile_runs.py pbvs optical-axis-rotation 180 [--estimator fiore]
          [--runs 20] [--top 25] [--sort tottime]

The loop is built and run once before profiling (imports, first-call costs), then ``--runs``
runs are profiled; the table lists the functions with the most time, and the run's derivative
evaluations so that a function's calls per evaluation can be read off. cProfile roughly
doubles the time of Python-level calls: use the shares, not the absolute times.
"""

import argparse
import cProfile
import pstats

from drake_vs import run_task
from drake_vs.loop.methods import resolved_estimator


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("method")
    parser.add_argument("task")
    parser.add_argument("amount", type=float)
    parser.add_argument("--estimator", default=None, help="default: the law's own")
    parser.add_argument("--runs", type=int, default=20)
    parser.add_argument("--top", type=int, default=25)
    parser.add_argument("--sort", default="tottime", choices=["tottime", "cumulative"])
    args = parser.parse_args()
    overrides = {} if args.estimator is None else {"estimator": args.estimator}
    result = run_task(args.method, args.task, args.amount, **overrides)
    print(f"{args.method} / {resolved_estimator(result.scenario)} on {args.task} "
          f"{args.amount:g}: {result.derivative_evaluations} derivative evaluations, "
          f"{result.integrator_steps} steps a run; {args.runs} runs profiled "
          f"({result.metrics.termination})")
    profiler = cProfile.Profile()
    profiler.enable()
    for _ in range(args.runs):
        run_task(args.method, args.task, args.amount, **overrides)
    profiler.disable()
    pstats.Stats(profiler).sort_stats(args.sort).print_stats(args.top)


if __name__ == "__main__":
    main()
