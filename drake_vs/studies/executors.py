"""Running a study's runs into its run store: the jobs, the worker function, the process pool.

Every study turns its runs into ``RunSpec``s and calls ``run_specs``: the runs not yet in the
store become ``Job``s, grouped into batches of runs that share a set-up, a law and an
estimator (one built loop serves them all, only the start changes) and handed to an
executor — ``InProcess``, ``ProcessPool`` here or ``DaskExecutor``
(drake_vs.studies.dask_cluster) — which calls ``run_batch`` on each batch in some process
and gives back the batch's results; every result is written to the store as it arrives,
with a progress bar (tqdm: count, rate, time left; quiet when stderr is not a terminal).
"""

import contextlib
import dataclasses as dc
import os
import signal
import socket
import time
from collections.abc import Callable, Iterable
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from multiprocessing import get_context
from pathlib import Path
from typing import Protocol

import numpy as np
from tqdm import tqdm

from drake_vs.errors import ConfigError
from drake_vs.files import check_writable_folder
from drake_vs.interrupts import ctrl_c_held
from drake_vs.loop.checks import check_scenario
from drake_vs.loop.diagram import check_buildable
from drake_vs.simulation.simulate import run
from drake_vs.studies.cache_tag import check_not_in_a_cache
from drake_vs.studies.specs import RunSpec
from drake_vs.studies.store import RunStore, code_fingerprint, run_key
from drake_vs.studies.watchdog import (
    StallPolicy,
    StudyStalledError,
    StudyStoppedError,
    Watchdog,
    die_with_parent,
    each_finished,
    watching,
)

# A finished job: its key, its summary record and its trajectories (None when not kept).
Result = tuple[str, dict, dict[str, np.ndarray] | None]
# The trajectories kept for a Job with ``trajectory``.
TRAJECTORY_NAMES = ("t", "image_points", "s_star", "p_WC", "q_WC")


@dc.dataclass(frozen=True)
class Job:
    """One run to simulate and store."""

    key: str
    spec: RunSpec
    # Keep its trajectories (TRAJECTORY_NAMES) beside its record.
    trajectory: bool = False


def run_batch(jobs: list[Job]) -> list[Result]:
    """Run each job in this process, in order; (key, summary, trajectories or None) each."""
    results = []
    for job in jobs:
        try:
            result = run(scenario=job.spec.scenario())
        except StudyStalledError:  # this process's own watchdog stopped the run
            raise
        except ConfigError as error:  # e.g. a law from outside the package not importable here
            raise ConfigError(f"on {socket.gethostname()}, process {os.getpid()}: "
                              f"{error}") from None
        trajectory = ({name: getattr(result, name) for name in TRAJECTORY_NAMES}
                      if job.trajectory else None)
        results.append((job.key, result.summary(), trajectory))
    return results


def batches(jobs: Iterable[Job], size: int) -> list[list[Job]]:
    """The jobs in batches of at most ``size``, each of one set-up, law and estimator, in the
    order their groups first appear."""
    groups: dict[tuple, list[Job]] = {}
    for job in jobs:
        groups.setdefault(job.spec.grouping(), []).append(job)
    return [group[first:first + size] for group in groups.values()
            for first in range(0, len(group), size)]


class Executor(Protocol):
    """Runs batches of jobs somewhere and reports each finished batch."""

    def batch_size(self, jobs: int) -> int:
        """Runs per batch for this many jobs."""

    def run(self, work: list[list[Job]], on_batch: Callable[[list[Result]], None]) -> None:
        """Call ``run_batch`` on every batch and ``on_batch`` with each one's results."""


@dc.dataclass
class InProcess:
    """Every run in this process, one after the other, watched from a thread: a run that
    takes too long is warned of, and stopped at ``stall.stop_s``."""

    stall: StallPolicy = dc.field(default_factory=StallPolicy)

    def batch_size(self, jobs: int) -> int:
        return 1

    def run(self, work: list[list[Job]], on_batch: Callable[[list[Result]], None]) -> None:
        watchdog = Watchdog(self.stall, diagnose=lambda: (
            "the runs go on in this process (one worker): a run may be very slow, or stuck "
            "in a law's code; Ctrl-C stops the study"))
        with watching(watchdog):
            for batch in work:
                results = run_batch(batch)
                watchdog.finished()
                on_batch(results)


@dc.dataclass
class ProcessPool:
    """A pool of worker processes (spawned, so no state is inherited) for the whole job
    list; one worker runs in this process instead. The workers end with the study: on an
    error or Ctrl-C at once (the batches they held are lost, every stored run is kept), and
    on Linux when this process is killed."""

    # Worker processes; 0 for one per core.
    workers: int = 0
    # Most runs per batch (fewer when there are few jobs, to keep every worker busy).
    max_batch: int = 16
    # When a pool that finishes no batch warns, and when it stops (drake_vs.studies.watchdog).
    stall: StallPolicy = dc.field(default_factory=StallPolicy)

    def processes(self) -> int:
        return self.workers or os.cpu_count() or 1

    def batch_size(self, jobs: int) -> int:
        if self.processes() == 1:  # in this process: every run stored as it ends
            return 1
        return max(1, min(self.max_batch, jobs // (4 * self.processes())))

    def run(self, work: list[list[Job]], on_batch: Callable[[list[Result]], None]) -> None:
        if self.processes() == 1:
            InProcess(self.stall).run(work, on_batch)
            return
        pool = ProcessPoolExecutor(max_workers=self.processes(), mp_context=get_context("spawn"),
                                   initializer=die_with_parent, initargs=(os.getpid(),))
        watchdog = Watchdog(self.stall, diagnose=lambda: pool_diagnosis(pool))
        try:
            with ctrl_c_held(starts_processes=True):  # workers never see Ctrl-C
                futures = [pool.submit(run_batch, batch) for batch in work]
            workers = list((getattr(pool, "_processes", None) or {}).values())
            for future in each_finished(futures, watchdog):
                on_batch(future.result())
            pool.shutdown()  # a Ctrl-C while the workers end ends them at once
        except BrokenProcessPool:
            end_pool(pool)
            raise StudyStoppedError(f"{how_a_worker_ended(workers)}; the runs stored so far "
                                    "are kept and a new start resumes") from None
        except BaseException:  # a failed run, a stop or an interrupt: end the workers now
            with contextlib.suppress(Exception):  # the error being raised is the one to report
                end_pool(pool)
            raise


def how_a_worker_ended(workers: list) -> str:
    """Why a pool broke, from its worker processes' exit codes: one ended by itself (a law's
    or estimator's own code called os._exit or sys.exit), or was killed by a signal (out of
    memory, or from outside). The pool ends the others with SIGTERM: that one says least."""
    # A worker that has just closed its pipes may not have an exit status yet; the broken
    # pool ends every worker, so wait (briefly) for all of them.
    deadline = time.monotonic() + 5.0
    while time.monotonic() < deadline and any(w.exitcode is None for w in workers):
        time.sleep(0.01)
    codes = [worker.exitcode for worker in workers if worker.exitcode is not None]
    by_itself = [code for code in codes if code >= 0]
    if by_itself:
        return (f"a worker process ended by itself with status {by_itself[0]} while running "
                "(a law's or estimator's own code called os._exit or sys.exit?)")
    signals = sorted({-code for code in codes}, key=lambda number: number == signal.SIGTERM)
    if signals:
        return (f"a worker process was killed by {signal.Signals(signals[0]).name} while "
                "running (out of memory, or killed from outside?)")
    return "a worker process ended while running (killed, or out of memory?)"


def end_pool(pool: ProcessPoolExecutor) -> None:
    """Drop the batches not begun and kill the workers, without waiting for them."""
    with ctrl_c_held():
        processes = list((getattr(pool, "_processes", None) or {}).values())
        pool.shutdown(wait=False, cancel_futures=True)
        for process in processes:
            if process.is_alive():
                process.kill()


def pool_diagnosis(pool: ProcessPoolExecutor) -> str:
    """What a pool's workers are doing, and what to do, in words."""
    import psutil

    processes = list((getattr(pool, "_processes", None) or {}).values())
    alive = [p for p in processes if p.is_alive()]
    sizes = []
    for process in alive:
        try:
            sizes.append(f"pid {process.pid}: "
                         f"{psutil.Process(process.pid).memory_info().rss / 2**20:.0f} MiB")
        except psutil.Error:
            sizes.append(f"pid {process.pid}")
    seen = f"{len(alive)} of {pool._max_workers} worker processes alive"
    seen += f" ({', '.join(sizes)})" if sizes else ""
    if not alive:
        return f"{seen}: they were ended from outside; stop with Ctrl-C and start again"
    return (f"{seen}: a run may be stuck, or a worker stopped (kill -STOP?); stop with "
            "Ctrl-C (the runs stored so far are kept, a new start resumes)")


@dc.dataclass
class Outcome:
    """What ``run_specs`` gives back."""

    keys: list[str]  # of each spec, in order
    records: list[dict]  # each spec's stored summary, in order
    trajectories: list[dict[str, np.ndarray]]  # of each trajectory spec, in order
    ran: int  # runs simulated now (the others were in the store)


def run_specs(specs: list[RunSpec], *, results_dir: Path, executor: Executor,
              label: str = "runs", trajectory_specs: Iterable[RunSpec] = (),
              on_result: Callable[[int], None] | None = None) -> Outcome:
    """Run every spec not in the store ``results_dir/cache`` on ``executor``; their records.

    Every loop the missing runs need (a set-up, law and estimator) is checked, its fields
    and what building it needs (drake_vs.loop.diagram.check_buildable), before any of them runs.

    Args:
        specs: the runs (a run given twice is run once).
        results_dir: the study's folder; its runs are stored in ``cache`` below it.
        executor: where the runs not yet stored are simulated.
        label: the progress bar's label.
        trajectory_specs: runs whose trajectories are kept too (they need not be in specs).
        on_result: called with the number of runs stored so far, after each one.

    Raises:
        ConfigError: when a loop is invalid or cannot be built, or the cache cannot be
            written (nothing runs); OutputPathError (a ConfigError) when a record cannot be
            written (a full disk: the runs stored before it are kept).
    """
    check_not_in_a_cache(results_dir, "the results folder")
    store = RunStore(Path(results_dir) / "cache")
    store.clean()
    fingerprint = code_fingerprint()
    trajectory_specs = list(trajectory_specs)
    jobs: dict[str, Job] = {}
    keys = [run_key(spec, fingerprint) for spec in specs]
    for key, spec in zip(keys, specs, strict=True):
        jobs.setdefault(key, Job(key, spec))
    for spec in trajectory_specs:
        key = run_key(spec, fingerprint)
        jobs[key] = Job(key, spec, trajectory=True)
    missing = [job for job in jobs.values() if not store.has(job.key, trajectory=job.trajectory)]
    for group in batches(missing, 1 + len(missing)):  # each loop to build, before any runs
        scenario = group[0].spec.scenario()
        check_scenario(scenario)
        check_buildable(scenario)
    if missing:  # a read-only cache is named now, not after the first batch
        check_writable_folder(store.folder)
    stored = 0
    with tqdm(total=len(jobs), initial=len(jobs) - len(missing), desc=label, unit="run",
              disable=None, dynamic_ncols=True) as progress:

        def keep(results: list[Result]) -> None:
            nonlocal stored
            for key, summary, trajectory in results:
                store.write(key, summary, trajectory)
                stored += 1
                progress.update()
                if on_result is not None:
                    on_result(stored)

        if missing:
            executor.run(batches(missing, executor.batch_size(len(missing))), keep)
    return Outcome(keys, [store.record(key) for key in keys],
                   [store.trajectory(run_key(spec, fingerprint)) for spec in trajectory_specs],
                   len(missing))
