"""Studies on Dask (``dask.distributed``): a cluster as an executor of ``run_specs``.

With no scheduler address a ``LocalCluster`` of worker processes starts on this machine
(loopback only, no dashboard); with an address the same code runs on that cluster. Batches
of runs go to the workers as Dask tasks; each finished run is written to the study's run
store as its batch arrives, so a lost worker costs only its batch, which Dask runs again
elsewhere, and a stopped study resumes where it was.
"""

import dataclasses as dc
import logging
import os
from collections.abc import Callable

import dask
from dask.distributed import Client, LocalCluster, as_completed
from dask.utils import parse_bytes

from drake_vs.errors import ConfigError
from drake_vs.studies.executors import Job, Result, run_batch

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


@dc.dataclass
class DaskConfig:
    """Where and how a study runs."""

    # A scheduler address (e.g. tcp://10.0.0.5:8786); None: a LocalCluster on this machine.
    scheduler: str | None = None
    # LocalCluster worker processes; 0 for one per core.
    workers: int = 0
    # Runs per Dask task.
    batch_size: int = 20
    # Seconds to wait for the scheduler (and the local cluster) to answer.
    connect_timeout_s: float = 10.0
    # Memory of each LocalCluster worker; its nanny restarts a worker that goes above 95 %
    # of it (its batch then runs again). A worker's memory no longer grows from run to run
    # (each loop is built once and reused; about 160 MB with pydrake loaded), so the limit
    # only stops a runaway run.
    worker_memory_limit: str = "2GiB"

    def validate(self) -> None:
        if not (isinstance(self.workers, int) and self.workers >= 0):
            raise ConfigError(f"dask.workers must be a whole number >= 0, got {self.workers!r}")
        if not (isinstance(self.batch_size, int) and self.batch_size >= 1):
            raise ConfigError(f"dask.batch_size must be >= 1, got {self.batch_size!r}")
        if not self.connect_timeout_s > 0:
            raise ConfigError("dask.connect_timeout_s must be > 0")
        try:
            limit = parse_bytes(self.worker_memory_limit)
        except (ValueError, TypeError):
            raise ConfigError(f"dask.worker_memory_limit: not a size: "
                              f"{self.worker_memory_limit!r}") from None
        if limit < 512 * 2**20:  # a worker with pydrake loaded needs about 250 MB
            raise ConfigError("dask.worker_memory_limit must be at least 512MiB")


def connect(config: DaskConfig) -> Client:
    """A Dask client: to ``config.scheduler``, or to a new LocalCluster (MEMORY_POLICY).

    Raises:
        ConfigError: when the scheduler does not answer within the timeout.
    """
    timeout = f"{config.connect_timeout_s}s"
    if config.scheduler is None:
        # Each nanny reads its terminate fraction once, when it is made (here); each worker
        # process applies ``config`` at every start, restarts included. (A bare
        # dask.config.set would not last: a nanny's copy of the configuration shares its
        # nested dicts with this process's, which the set restores on leaving.)
        with dask.config.set(MEMORY_POLICY):
            cluster = LocalCluster(n_workers=config.workers or os.cpu_count() or 1,
                                   threads_per_worker=1, processes=True, host="127.0.0.1",
                                   dashboard_address=None, silence_logs=logging.ERROR,
                                   memory_limit=config.worker_memory_limit,
                                   config=dict(MEMORY_POLICY))
        return Client(cluster, timeout=timeout)
    try:
        return Client(config.scheduler, timeout=timeout)
    except (OSError, TimeoutError) as error:
        raise ConfigError(f"the Dask scheduler at {config.scheduler} did not answer within "
                          f"{config.connect_timeout_s:g} s ({type(error).__name__})") from None


@dc.dataclass
class DaskExecutor:
    """Runs batches as Dask tasks: on ``client``, or on a cluster of ``config`` connected
    for the job list and closed after it."""

    config: DaskConfig = dc.field(default_factory=DaskConfig)
    client: Client | None = None

    def batch_size(self, jobs: int) -> int:
        return self.config.batch_size

    def run(self, work: list[list[Job]], on_batch: Callable[[list[Result]], None]) -> None:
        client = self.client or connect(self.config)
        try:
            for future in as_completed(client.map(run_batch, work, pure=False)):
                on_batch(future.result())
        finally:
            if self.client is None:
                cluster = getattr(client, "cluster", None)
                client.close()
                if cluster is not None:
                    cluster.close()
