"""Throughput of the convergence-domain study's own runs: runs per second per worker with the
runner alone in this process, and through the run store on each executor (in this process,
the process pool, a Dask LocalCluster as studies start it, and one with Dask's default
settings), each from an empty results folder, in one sitting; and where a run's time goes.

Run:  python benchmarks/bench_throughput.py [--poses 60] [--workers 2] [--rounds 2]

The runs are the default domain study's first ``--poses`` starting poses × its laws. The
runner alone is the rate a worker could reach; an executor's rate per worker over it is the
share its overhead leaves (a study should keep at least 90 % of it). Each row also gives a
run's mean simulation time as its workers measured it (``wall_time_s`` of its records)
against the runner alone's, and the share of the workers' time spent simulating: a run
slowed inside a worker shows in the first, time lost around the runs (start-up, batches
waiting, the store) in the second. Warm-up: every loop is built and its numba kernels loaded
before anything is timed. The rows are measured ``--rounds`` times, in turn, and the median
of each is shown; the machine's speed drifts, so compare rows of one invocation.
"""

import argparse
import contextlib
import statistics
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

from drake_vs.simulation.simulate import run, runner_for
from drake_vs.studies import dask_cluster, dask_settings
from drake_vs.studies.dask_cluster import DaskConfig, DaskExecutor
from drake_vs.studies.domain import DomainStudy
from drake_vs.studies.executors import InProcess, ProcessPool, run_specs
from drake_vs.studies.sampling import PoseSampling


def domain_specs(poses: int) -> list:
    study = DomainStudy(sampling=PoseSampling(poses=poses))
    return [spec for _, spec in study.specs(study.poses())]


def runner_alone(specs: list) -> dict[str, float]:
    """Runs/s and seconds per run by part of the runs in this process, no store."""
    parts = {"scenario from spec": 0.0, "simulate": 0.0, "checks and metrics": 0.0, "summary": 0.0}
    began = time.perf_counter()
    for spec in specs:
        t0 = time.perf_counter()
        scenario = spec.scenario()
        t1 = time.perf_counter()
        result = run(scenario=scenario)
        t2 = time.perf_counter()
        result.summary()
        t3 = time.perf_counter()
        parts["scenario from spec"] += t1 - t0
        parts["simulate"] += result.wall_time_s
        parts["checks and metrics"] += t2 - t1 - result.wall_time_s
        parts["summary"] += t3 - t2
    wall = time.perf_counter() - began
    return {"runs/s": len(specs) / wall} | {name: total / len(specs)
                                           for name, total in parts.items()}


@contextlib.contextmanager
def dask_defaults() -> Iterator[None]:
    """LocalClusters started meanwhile keep Dask's own wakes (the study's memory policy only)."""
    quiet = dask_cluster.LOCAL_CLUSTER_CONFIG
    dask_cluster.LOCAL_CLUSTER_CONFIG = dict(dask_settings.MEMORY_POLICY)
    try:
        yield
    finally:
        dask_cluster.LOCAL_CLUSTER_CONFIG = quiet


def through_the_store(specs: list, executor, workers: int) -> dict[str, float]:
    """Runs/s of ``run_specs`` on ``executor`` into an empty folder (start-up included), a
    run's mean simulation time in its workers, and their share of time simulating."""
    with tempfile.TemporaryDirectory() as folder:
        began = time.perf_counter()
        outcome = run_specs(specs, results_dir=Path(folder), executor=executor,
                            label="throughput")
        wall = time.perf_counter() - began
    simulating = sum(record["wall_time_s"] for record in outcome.records)
    return {"runs/s": len(specs) / wall, "simulate": simulating / len(specs),
            "simulating": simulating / (workers * wall)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--poses", type=int, default=60)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--rounds", type=int, default=2)
    args = parser.parse_args()
    specs = domain_specs(args.poses)
    for spec in {spec.grouping(): spec for spec in specs}.values():  # warm: loops, kernels
        runner_for(spec.scenario())
        run(scenario=spec.scenario())
    rows = {
        "in this process": (1, InProcess, contextlib.nullcontext),
        "process pool": (args.workers, lambda: ProcessPool(workers=args.workers),
                         contextlib.nullcontext),
        "Dask LocalCluster": (args.workers,
                              lambda: DaskExecutor(DaskConfig(workers=args.workers)),
                              contextlib.nullcontext),
        "Dask LocalCluster, Dask's default wakes": (
            args.workers, lambda: DaskExecutor(DaskConfig(workers=args.workers)),
            dask_defaults),
    }
    alone: list[dict] = []
    seen: dict[str, list[dict]] = {name: [] for name in rows}
    for _ in range(args.rounds):
        alone.append(runner_alone(specs))
        for name, (workers, executor, setting) in rows.items():
            with setting():
                seen[name].append(through_the_store(specs, executor(), workers))

    def median(values: list[dict], key: str) -> float:
        return statistics.median(value[key] for value in values)

    rate, simulate = median(alone, "runs/s"), median(alone, "simulate")
    print(f"{len(specs)} runs, {args.rounds} rounds; the runner alone: {rate:.1f} runs/s; "
          "per run: " + ", ".join(f"{name} {1e3 * median(alone, name):.2f} ms"
                                  for name in alone[0] if name != "runs/s"))
    print("| executor | workers | runs/s | per worker | of the runner alone | a run simulating "
          "| of the runner alone's | workers' time simulating |")
    print("|---|---|---|---|---|---|---|---|")
    for name, (workers, _, _) in rows.items():
        found = median(seen[name], "runs/s")
        run_s = median(seen[name], "simulate")
        print(f"| {name} | {workers} | {found:.1f} | {found / workers:.1f} | "
              f"{found / workers / rate:.0%} | {1e3 * run_s:.1f} ms | {run_s / simulate:.0%} | "
              f"{median(seen[name], 'simulating'):.0%} |")


if __name__ == "__main__":
    main()
