"""Throughput of a convergence-domain study on Dask: runs per second with 1 and 2
LocalCluster workers, from an empty cache (cluster start-up included).

Run:  python benchmarks/bench_study.py [--poses 100] [--workers 1 2]
"""

import argparse
import tempfile
import time
from pathlib import Path

from drake_vs.api import run_studies
from drake_vs.studies.study_file import load_study_file


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--poses", type=int, default=100)
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    args = parser.parse_args()
    print("| workers | runs | wall time s | runs/s |")
    print("|---|---|---|---|")
    for workers in args.workers:
        study = load_study_file(data=[
            f"{{domain: {{sampling: {{poses: {args.poses}}}}}, dask: {{workers: {workers}}}}}"])
        runs = args.poses * len(study.domain.methods)
        with tempfile.TemporaryDirectory() as folder:
            start = time.perf_counter()
            run_studies(study, Path(folder))
            wall = time.perf_counter() - start
        print(f"| {workers} | {runs} | {wall:.1f} | {runs / wall:.1f} |")


if __name__ == "__main__":
    main()
