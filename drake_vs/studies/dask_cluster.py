"""Studies on Dask (``dask.distributed``): a cluster as an executor of ``run_specs``.

With no scheduler address a ``LocalCluster`` of worker processes starts on this machine
(loopback only, no dashboard); with an address the same code runs on that cluster. Batches
of runs go to the workers as Dask tasks; each finished run is written to the study's run
store as its batch arrives, so a lost worker costs only its batch, which Dask runs again
elsewhere, and a stopped study resumes where it was. A study whose batches stop finishing
says so (drake_vs.studies.watchdog), naming what the scheduler reports of its workers.
"""

import dataclasses as dc
import logging
import math
import os
import signal
import threading
from collections.abc import Callable
from concurrent.futures import CancelledError

import dask
from dask.distributed import Client, LocalCluster, WorkerPlugin
from dask.utils import parse_bytes
from distributed.comm import registry
from distributed.comm.addressing import parse_host_port
from distributed.scheduler import KilledWorker

from drake_vs.errors import ConfigError
from drake_vs.interrupts import ctrl_c_held
from drake_vs.studies.dask_logs import quiet_cancel_race, quiet_closed_scheduler
from drake_vs.studies.dask_settings import LOCAL_CLUSTER_CONFIG
from drake_vs.studies.executors import Job, Result, run_batch
from drake_vs.studies.watchdog import (
    STALL_WARNING_S,
    StallPolicy,
    StudyStoppedError,
    Watchdog,
    each_finished,
)

ADDRESS_FORMS = "tcp://host:port, tls://host:port, host:port or inproc://..."


def check_address(address: object) -> None:
    """Raise ConfigError unless ``address`` is a scheduler address distributed accepts."""
    bad = f"dask.scheduler: {address!r} is not a scheduler address; expected {ADDRESS_FORMS}"
    if not isinstance(address, str) or not address.strip() or address != address.strip():
        raise ConfigError(bad)
    scheme, sep, location = address.rpartition("://")
    if sep and scheme not in registry.backends:
        raise ConfigError(f"{bad} (no scheme {scheme!r}; Dask knows "
                          f"{', '.join(sorted(registry.backends))})")
    if scheme == "inproc":
        if not location:
            raise ConfigError(bad)
        return
    try:
        host, port = parse_host_port(location)
    except (ValueError, TypeError):
        raise ConfigError(bad) from None
    if not host or not 0 < port < 65536 or "/" in host:
        raise ConfigError(bad)


# The longest wait a study's settings may ask for (asyncio's timers overflow near 9e9 s).
MAX_WAIT_S = 7 * 24 * 3600.0


def check_seconds(name: str, value: object, *, optional: bool = False) -> None:
    """Raise ConfigError unless ``value`` is a number of seconds in (0, MAX_WAIT_S] (or None)."""
    if value is None and optional:
        return
    if isinstance(value, bool) or not isinstance(value, int | float) or not (
            math.isfinite(value) and 0 < value <= MAX_WAIT_S):
        raise ConfigError(f"dask.{name} must be a number of seconds > 0 and at most "
                          f"{MAX_WAIT_S:g} (a week)" + (" or null" if optional else "")
                          + f", got {value!r}")


# The most LocalCluster worker processes a study may start on this machine.
MAX_LOCAL_WORKERS = 4 * (os.cpu_count() or 1)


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
    # Seconds without a finished batch before a warning naming each worker's state (paused,
    # its memory) and what to do, at least; the wait is also at least 5 × the longest wait
    # for a batch so far, and each further warning waits twice as long. None: no warning.
    stall_warning_s: float | None = STALL_WARNING_S
    # Seconds without a finished batch after which the study stops with an error (every run
    # stored so far is kept; a new start resumes); None: wait on.
    stall_stop_s: float | None = None

    def validate(self) -> None:
        if self.scheduler is not None:
            check_address(self.scheduler)
        for name in ("workers", "batch_size"):
            value, least = getattr(self, name), int(name == "batch_size")
            if isinstance(value, bool) or not isinstance(value, int) or value < least:
                raise ConfigError(f"dask.{name} must be a whole number >= {least}, "
                                  f"got {value!r}")
        most = MAX_LOCAL_WORKERS
        if self.workers > most:  # each LocalCluster worker is a process with pydrake loaded
            raise ConfigError(f"dask.workers must be at most {most} (4 per core here), "
                              f"got {self.workers}")
        check_seconds("connect_timeout_s", self.connect_timeout_s)
        check_seconds("stall_warning_s", self.stall_warning_s, optional=True)
        check_seconds("stall_stop_s", self.stall_stop_s, optional=True)
        try:
            limit = parse_bytes(self.worker_memory_limit)
        except (ValueError, TypeError):
            raise ConfigError(f"dask.worker_memory_limit: not a size: "
                              f"{self.worker_memory_limit!r}") from None
        if limit < 512 * 2**20:  # a worker with pydrake loaded needs about 250 MB
            raise ConfigError("dask.worker_memory_limit must be at least 512MiB")

    def stall(self) -> StallPolicy:
        return StallPolicy(warn_s=self.stall_warning_s, stop_s=self.stall_stop_s)


class IgnoreInterrupts(WorkerPlugin):
    """A local worker ignores Ctrl-C, restarted ones too: the study closes its cluster (and
    the worker does not log the scheduler's going first, drake_vs.studies.dask_logs)."""

    def setup(self, worker) -> None:
        if threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGINT, signal.SIG_IGN)
        quiet_closed_scheduler()


def connect(config: DaskConfig) -> Client:
    """A Dask client: to ``config.scheduler``, or to a new LocalCluster
    (LOCAL_CLUSTER_CONFIG) whose processes never see Ctrl-C (the study closes the cluster on
    one; one during the cluster's start takes effect once it has started, and closes it).

    Raises:
        ConfigError: for an invalid config, or a scheduler that does not answer in time.
    """
    config.validate()
    quiet_cancel_race()
    timeout = f"{config.connect_timeout_s}s"
    if config.scheduler is None:
        return _local_client(config, timeout)
    try:
        return Client(config.scheduler, timeout=timeout)
    except (OSError, TimeoutError) as error:
        raise ConfigError(f"the Dask scheduler at {config.scheduler} did not answer within "
                          f"{config.connect_timeout_s:g} s ({type(error).__name__})") from None
    except Exception as error:  # distributed refused the address (its scheme, TLS, ...)
        detail = " ".join(str(error).split()) or type(error).__name__
        raise ConfigError(f"dask.scheduler {config.scheduler!r}: {detail}") from None


def _local_client(config: DaskConfig, timeout: str) -> Client:
    """A client of a new LocalCluster; on an error or Ctrl-C as it starts, none is left."""
    cluster = client = None
    try:
        # Each nanny reads its terminate fraction once, when it is made (here); each worker
        # process applies ``config`` at every start, restarts included. (A bare
        # dask.config.set would not last: a nanny's copy of the configuration shares its
        # nested dicts with this process's, which the set restores on leaving.) The HTTP
        # server takes a free port: a busy 8787 would add a warning on stderr.
        with dask.config.set(LOCAL_CLUSTER_CONFIG), ctrl_c_held(starts_processes=True):
            cluster = LocalCluster(n_workers=config.workers or os.cpu_count() or 1,
                                   threads_per_worker=1, processes=True, host="127.0.0.1",
                                   dashboard_address=None, silence_logs=logging.ERROR,
                                   memory_limit=config.worker_memory_limit,
                                   config=dict(LOCAL_CLUSTER_CONFIG),
                                   scheduler_kwargs={"dashboard_address": "127.0.0.1:0"})
            client = Client(cluster, timeout=timeout)
            client.register_plugin(IgnoreInterrupts())
    except BaseException:
        close(client, cluster)
        raise
    return client


def close(client: Client | None, cluster: LocalCluster | None) -> None:
    """Close a client and the cluster it was made for (a Ctrl-C meanwhile held)."""
    with ctrl_c_held():
        for closing in (client, cluster):
            if closing is not None:
                closing.close()


def gib(size: float) -> str:
    return f"{size / 2**30:.1f} GiB"


def dask_diagnosis(client: Client, config: DaskConfig) -> str:
    """What the scheduler reports of its workers, and what to do, in words."""
    where = (f"the scheduler at {config.scheduler}" if config.scheduler
             else "the local cluster")
    try:
        workers = client.scheduler_info(n_workers=-1)["workers"]
    except Exception as error:  # the scheduler is lost: say so, never raise from a warning
        return (f"{where} does not answer ({type(error).__name__}): check it, or stop with "
                "Ctrl-C (the runs stored so far are kept, a new start resumes)")
    if not workers:
        return (f"{where} has no worker: " + (
            f"start some (dask worker {config.scheduler}) or check the scheduler"
            if config.scheduler else "its workers did not start (out of memory?)"))
    states, paused, full = [], 0, 0
    for address, info in workers.items():
        status, limit = str(info.get("status", "?")), info.get("memory_limit") or 0
        memory = (info.get("metrics") or {}).get("memory") or 0
        paused += status == "paused"
        full += bool(limit) and memory >= 0.9 * limit and status != "paused"
        states.append(f"{address} {status}, {gib(memory)}"
                      + (f" of {gib(limit)}" if limit else ""))
    shown = "; ".join(states[:4]) + (f"; and {len(states) - 4} more" if len(states) > 4 else "")
    seen = f"{len(workers)} worker{'s' * (len(workers) > 1)} ({shown})"
    more_memory = ("raise dask.worker_memory_limit" if config.scheduler is None
                   else "give the workers more memory (dask worker --memory-limit)")
    if paused:
        return (f"{seen}: {paused} paused by Dask's memory manager (a paused worker runs "
                f"nothing until its memory falls): {more_memory}")
    if full:
        return f"{seen}: {full} near the memory limit: {more_memory}"
    return (f"{seen}: every worker is running, a run may be stuck: check {where} (its "
            "dashboard), or stop with Ctrl-C (the runs stored so far are kept, a new start "
            "resumes)")


@dc.dataclass
class DaskExecutor:
    """Runs batches as Dask tasks: on ``client``, or on a cluster of ``config`` connected
    for the job list and closed after it (at once on Ctrl-C)."""

    config: DaskConfig = dc.field(default_factory=DaskConfig)
    client: Client | None = None
    # Where a stall warning goes (default: a line on stderr).
    warn: Callable[[str], None] | None = None

    def batch_size(self, jobs: int) -> int:
        return self.config.batch_size

    def run(self, work: list[list[Job]], on_batch: Callable[[list[Result]], None]) -> None:
        client, futures = self.client, []
        try:  # from the cluster's start: a Ctrl-C at any moment closes it
            client = client or connect(self.config)
            watchdog = Watchdog(self.config.stall(), diagnose=lambda: dask_diagnosis(
                client, self.config), **({"warn": self.warn} if self.warn else {}))
            futures = client.map(run_batch, work, pure=False)
            for future in each_finished(futures, watchdog):
                on_batch(result(future))
        except BaseException:
            if self.client is not None:  # the batches not finished are dropped
                with ctrl_c_held():
                    client.cancel(futures)
            raise
        finally:
            if self.client is None and client is not None:
                close(client, getattr(client, "cluster", None))


def result(future) -> list[Result]:
    """A batch's results; ``StudyStoppedError`` when Dask gave the batch up."""
    kept = "the runs stored so far are kept and a new start resumes"
    try:
        return future.result()
    except KilledWorker:
        raise StudyStoppedError("a batch of runs ended every worker that ran it (out of "
                                f"memory?): raise dask.worker_memory_limit; {kept}") from None
    except CancelledError:
        raise StudyStoppedError("the scheduler dropped the study's batches (restarted or "
                                f"lost); {kept}") from None
