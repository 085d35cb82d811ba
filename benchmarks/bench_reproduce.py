"""Wall time of the full default reproduction (issue 5), from an empty cache, with 1 and 2
worker processes, and of a second call that only re-plots.

Run:  python benchmarks/bench_reproduce.py [--workers 1 2]
"""

import argparse
import tempfile
import time
from pathlib import Path

from drake_vs.reproduce import reproduce
from drake_vs.study import Study


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    args = parser.parse_args()
    print("| workers | runs | wall time s (empty cache) | runs/s | re-plot only s |")
    print("|---|---|---|---|---|")
    for workers in args.workers:
        with tempfile.TemporaryDirectory() as folder:
            start = time.perf_counter()
            outputs = reproduce(Study(workers=workers), Path(folder))
            cold = time.perf_counter() - start
            start = time.perf_counter()
            reproduce(Study(workers=workers), Path(folder))
            warm = time.perf_counter() - start
        runs = outputs.results.ran
        print(f"| {workers} | {runs} | {cold:.1f} | {runs / cold:.1f} | {warm:.1f} |")


if __name__ == "__main__":
    main()
