"""Large studies on Dask (``dask.distributed``): batches of runs into the resumable store.

With no scheduler address a ``LocalCluster`` of worker processes starts on this machine
(loopback only, no dashboard); with an address the same code runs on that cluster. Runs are
sent in batches; each finished run is written to the study's cache as it arrives (atomic
JSON files named by the run's hash, as in the benchmark), so a lost worker costs only its
batch, which Dask runs again elsewhere, and a stopped study resumes where it was.
"""

import dataclasses as dc
import functools
import hashlib
import json
import logging
import os
from collections.abc import Callable
from pathlib import Path

import numpy as np
from pydrake.common.schema import Transform
from pydrake.common.yaml import yaml_load_typed
from pydrake.math import RigidTransform

from drake_vs.config import ConfigError, Scenario
from drake_vs.studies.benchmark import Progress, code_fingerprint, record_path, store


@dc.dataclass(frozen=True)
class RunSpec:
    """One run as a shared set-up (Scenario YAML) and the few fields that change per run,
    as plain JSON values: cheap to send, hash and rebuild, thousands of times."""

    base: str
    # method, task, amount, estimator, and X_DC_initial as a 4×4 matrix (nested lists).
    changes: str  # JSON, keys sorted

    @staticmethod
    def make(base: str, **changes) -> "RunSpec":
        return RunSpec(base, json.dumps(changes, sort_keys=True))

    def key(self, fingerprint: str) -> str:
        digest = hashlib.sha256(f"{fingerprint}\n{self.base}\n{self.changes}".encode())
        return "s" + digest.hexdigest()[:23]

    def scenario(self) -> Scenario:
        changes = json.loads(self.changes)
        pose = changes.pop("X_DC_initial", None)
        if pose is not None:
            changes["X_DC_initial"] = Transform(RigidTransform(np.asarray(pose)))
        return dc.replace(_parse_base(self.base), **changes)


@functools.lru_cache(maxsize=64)
def _parse_base(text: str) -> Scenario:
    return yaml_load_typed(schema=Scenario, data=text, defaults=Scenario())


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
    # Memory of each LocalCluster worker before its nanny restarts it (its batch in flight
    # runs again). pydrake cannot free LeafSystems written in Python (RobotLocomotion/drake
    # issues 22515 and 24162), about 0.6 MB per run, so long studies need the restarts.
    worker_memory_limit: str = "2GiB"

    def validate(self) -> None:
        if not (isinstance(self.workers, int) and self.workers >= 0):
            raise ConfigError(f"dask.workers must be a whole number >= 0, got {self.workers!r}")
        if not (isinstance(self.batch_size, int) and self.batch_size >= 1):
            raise ConfigError(f"dask.batch_size must be >= 1, got {self.batch_size!r}")
        if not self.connect_timeout_s > 0:
            raise ConfigError("dask.connect_timeout_s must be > 0")
        from dask.utils import parse_bytes

        try:
            limit = parse_bytes(self.worker_memory_limit)
        except (ValueError, TypeError):
            raise ConfigError(f"dask.worker_memory_limit: not a size: "
                              f"{self.worker_memory_limit!r}") from None
        if limit < 512 * 2**20:  # a worker with pydrake loaded needs about 250 MB
            raise ConfigError("dask.worker_memory_limit must be at least 512MiB")


def run_batch(batch: list[tuple[str, RunSpec]]) -> list[tuple[str, dict]]:
    """A Dask task: run each (key, RunSpec); their summaries."""
    from drake_vs.studies.benchmark import summarise_run

    return [(key, summarise_run(spec.scenario())) for key, spec in batch]


def connect(config: DaskConfig):
    """A Dask client: to ``config.scheduler``, or to a new LocalCluster.

    Raises:
        ConfigError: when the scheduler does not answer within the timeout.
    """
    import dask
    from dask.distributed import Client, LocalCluster

    timeout = f"{config.connect_timeout_s}s"
    if config.scheduler is None:
        # Restart a worker at the memory limit, never pause or spill it: the memory is
        # leaked systems, not data that spilling could free.
        with dask.config.set({"distributed.worker.memory.target": False,
                              "distributed.worker.memory.spill": False,
                              "distributed.worker.memory.pause": False,
                              "distributed.worker.memory.terminate": 0.95}):
            cluster = LocalCluster(n_workers=config.workers or os.cpu_count() or 1,
                                   threads_per_worker=1, processes=True, host="127.0.0.1",
                                   dashboard_address=None, silence_logs=logging.ERROR,
                                   memory_limit=config.worker_memory_limit)
        return Client(cluster, timeout=timeout)
    try:
        return Client(config.scheduler, timeout=timeout)
    except (OSError, TimeoutError) as error:
        raise ConfigError(f"the Dask scheduler at {config.scheduler} did not answer within "
                          f"{config.connect_timeout_s:g} s ({type(error).__name__})") from None


def run_campaign(specs: list[RunSpec], *, results_dir: Path, config: DaskConfig,
                 label: str = "runs", client=None,
                 on_result: Callable[[int], None] | None = None) -> dict[str, dict]:
    """Run every RunSpec not yet in ``results_dir/cache`` on Dask; every record, by key.

    Args:
        specs: the runs (duplicates are run once).
        results_dir: the study's folder; records go to its ``cache``.
        config: where to run.
        label: the progress bar's label.
        client: an existing Dask client to use instead of connecting.
        on_result: called with the number of runs stored so far, after each one.
    """
    from dask.distributed import as_completed

    cache = Path(results_dir) / "cache"
    cache.mkdir(parents=True, exist_ok=True)
    for leftover in cache.glob(".*"):  # temporary files of a write that was stopped
        leftover.unlink(missing_ok=True)
    fingerprint = code_fingerprint()
    keys = {}
    for spec in specs:
        keys.setdefault(spec.key(fingerprint), spec)
    missing = [(key, spec) for key, spec in keys.items()
               if not record_path(cache, key).exists()]
    progress = Progress(len(keys), len(keys) - len(missing), label)
    if missing:
        own_client = client is None
        client = client or connect(config)
        try:
            size = config.batch_size
            batches = [missing[i:i + size] for i in range(0, len(missing), size)]
            futures = client.map(run_batch, batches, pure=False)
            stored = 0
            for future in as_completed(futures):
                for key, summary in future.result():
                    store(cache, key, summary, None)
                    stored += 1
                    progress.advance()
                    if on_result is not None:
                        on_result(stored)
        finally:
            if own_client:
                cluster = getattr(client, "cluster", None)
                client.close()
                if cluster is not None:
                    cluster.close()
    return {key: json.loads(record_path(cache, key).read_text(encoding="utf-8"))
            for key in keys}
