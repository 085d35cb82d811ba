"""Wall time of the full default reproduction, from an empty cache, with 1 and 2
worker processes, and of a second call that only re-plots.

Run:  python benchmarks/bench_reproduce.py [--workers 1 2] [--with-arm]

Without ``--with-arm`` the benchmark's own 735 runs (``Study.arm`` = None); with it, the
whole default ``drake-vs reproduce``, the arm study's 2,835 runs included.
"""

import argparse
import tempfile
import time
from pathlib import Path

from drake_vs.api import reproduce
from drake_vs.studies.benchmark import Study


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--with-arm", action="store_true")
    args = parser.parse_args()

    def study(workers: int) -> Study:
        return Study(workers=workers) if args.with_arm else Study(workers=workers, arm=None)

    print("| workers | runs | wall time s (empty cache) | runs/s | re-plot only s |")
    print("|---|---|---|---|---|")
    for workers in args.workers:
        with tempfile.TemporaryDirectory() as folder:
            start = time.perf_counter()
            outputs = reproduce(study(workers), Path(folder))
            cold = time.perf_counter() - start
            start = time.perf_counter()
            reproduce(study(workers), Path(folder))
            warm = time.perf_counter() - start
        runs = outputs.results.ran + (outputs.arm_results.ran if outputs.arm_results else 0)
        print(f"| {workers} | {runs} | {cold:.1f} | {runs / cold:.1f} | {warm:.1f} |")


if __name__ == "__main__":
    main()
