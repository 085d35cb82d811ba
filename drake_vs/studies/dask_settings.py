"""The Dask settings a study's LocalCluster starts with (drake_vs.studies.dask_cluster).

Its workers never spill and never pause, and they wake as seldom as their work allows: each
wake of a worker's event loop runs Python, so it needs the GIL and interrupts the run under
way. Workers of a cluster started elsewhere (``dask worker``) take the same settings from
the environment (docs/studies/domain.md).
"""

# A LocalCluster worker's memory policy: never spill (a run's result is a small record, there
# is nothing worth writing to disk), never pause (a paused worker would hold its batch), and
# its nanny restarts it only above this fraction of its memory limit, as a guard against a
# runaway run; the batch it held then runs again.
MEMORY_POLICY = {
    "distributed.worker.memory.target": False,
    "distributed.worker.memory.spill": False,
    "distributed.worker.memory.pause": False,
    "distributed.worker.memory.terminate": 0.95,
}

# Dask's defaults wake each process's event loop 50 times a second (the tick that measures
# its latency), the system monitor twice a second, and a worker's statistical profiler 100
# times a second (for a dashboard, which a study's LocalCluster does not serve). With them a
# run's simulation in one of two workers took 119–124 % of its time alone, against 106–113 %
# with these (benchmarks/bench_throughput.py).
QUIET_PROCESSES = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "1s",
    "distributed.admin.system-monitor.interval": "5s",
}

# Every setting a study's LocalCluster (its scheduler, nannies and workers) starts with.
LOCAL_CLUSTER_CONFIG = MEMORY_POLICY | QUIET_PROCESSES
