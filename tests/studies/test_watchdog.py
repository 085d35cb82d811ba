"""A study that waits says why: the stall time grows with the batches seen, warnings come at
growing intervals, a paused Dask worker is named, and a stuck pool stops with every stored
run kept."""

import functools
import os
import signal
import time
from concurrent.futures import Future

import psutil
import pytest
from distributed.core import Status

from drake_vs.config.scenario import scenario_with
from drake_vs.studies import executors
from drake_vs.studies.dask_cluster import DaskConfig, DaskExecutor, connect
from drake_vs.studies.executors import ProcessPool, run_specs
from drake_vs.studies.specs import RunSpec, setup_text
from drake_vs.studies.watchdog import StallPolicy, StudyStalledError, Watchdog, each_finished

BASE = setup_text(scenario_with(horizon_s=0.5, stop_at_convergence=False))


def specs(count: int) -> list[RunSpec]:
    return [RunSpec.make(BASE, method="pbvs", task="general-motion", amount=amount)
            for amount in range(1, count + 1)]


class Clock:
    def __init__(self) -> None:
        self.now = 100.0

    def __call__(self) -> float:
        return self.now


def test_warnings_come_after_the_stall_time_then_at_growing_intervals():
    clock, messages = Clock(), []
    watchdog = Watchdog(StallPolicy(warn_s=60.0, factor=5.0, stop_s=1000.0),
                        diagnose=lambda: "what the workers do", warn=messages.append,
                        clock=clock)
    assert watchdog.stall_s() == 60.0  # no batch yet: the floor
    clock.now += 20.0
    watchdog.finished()
    assert watchdog.stall_s() == 100.0  # 5 × the longest wait, 20 s
    assert watchdog.timeout() == pytest.approx(100.0)
    seen = []
    for _ in range(900):
        clock.now += 1.0
        watchdog.check()
        seen.append(len(messages))
    # At 100, 200 and 400 s after the last batch; 800 s would be the fourth.
    assert [seen.index(n) + 1 for n in (1, 2, 3, 4)] == [100, 200, 400, 800]
    assert "no batch of runs has finished for 100 s" in messages[0]
    assert messages[0].endswith("; what the workers do")
    clock.now += 200.0
    stop = r"18.3 min \(the stop time\): what the workers do; .* kept"
    with pytest.raises(StudyStalledError, match=stop):
        watchdog.check()
    watchdog.finished()  # a batch at last: the count starts again
    assert watchdog.warnings == 0 and watchdog.stall_s() == 5 * 1100.0


def test_no_warning_and_no_stop_wait_for_ever():
    watchdog = Watchdog(StallPolicy(warn_s=None, stop_s=None), diagnose=lambda: "")
    assert watchdog.stall_s() is None and watchdog.timeout() is None


def set_status(dask_worker, status: str) -> str:
    dask_worker.status = Status[status]
    return str(dask_worker.status)


def test_each_future_comes_once_as_it_finishes_and_a_wait_with_none_checks():
    futures = [Future() for _ in range(4)]
    checks = []

    class Counting(Watchdog):
        def check(self) -> None:
            checks.append(len(seen))
            if len(checks) == 2:  # a wait with none finished: the others finish now
                for index in (1, 0):
                    futures[index].set_result(index)

    watchdog = Counting(StallPolicy(warn_s=None, stop_s=0.05), diagnose=str)
    futures[3].set_result(3)  # finished before the wait begins
    seen = []
    finishing = iter((2,))
    for future in each_finished(futures, watchdog):
        seen.append(future.result())
        for index in finishing:  # one more finishes while the first is handled
            futures[index].set_result(index)
    assert seen == [3, 2, 1, 0]
    assert checks == [2, 2]  # two waits of the timeout ended with none
    assert watchdog.longest > 0


def test_a_paused_dask_worker_is_named_then_the_study_goes_on(tmp_path):
    config = DaskConfig(workers=1, batch_size=2, stall_warning_s=2.0)
    client = connect(config)
    messages = []

    def warn(message: str) -> None:
        messages.append(message)
        client.run(set_status, status="running")  # as if its memory fell again

    try:
        (address,) = client.run(set_status, status="paused")
        executor = DaskExecutor(config, client, warn=warn)
        outcome = run_specs(specs(3), results_dir=tmp_path, executor=executor)
    finally:
        cluster = client.cluster
        client.close()
        cluster.close()
    # The first warning names the paused worker (a busy machine may give more later, while
    # the resumed worker catches up: only the first is about the pause).
    assert len(messages) >= 1
    assert "no batch of runs has finished for 2 s (none has finished yet)" in messages[0]
    assert f"1 worker ({address} paused, " in messages[0]
    assert "1 paused by Dask's memory manager" in messages[0]
    assert messages[0].endswith("raise dask.worker_memory_limit")
    assert outcome.ran == 3 and all(r["termination"] for r in outcome.records)


class HeldClock:
    """``time.monotonic`` from the moment ``start`` is called; until then, still. A watchdog
    on it counts its stop time from that event, however long a busy machine took to get
    there (starting the workers, the first batch)."""

    def __init__(self) -> None:
        self.started = None

    def start(self) -> None:
        self.started = time.monotonic()

    def __call__(self) -> float:
        return 0.0 if self.started is None else time.monotonic() - self.started


def test_a_stuck_pool_stops_and_keeps_every_stored_run(tmp_path, monkeypatch):
    stored, stopped, before = [], [], {c.pid for c in psutil.Process().children()}
    clock = HeldClock()
    monkeypatch.setattr(executors, "Watchdog", functools.partial(Watchdog, clock=clock))

    def pool_workers() -> list[psutil.Process]:
        return [c for c in psutil.Process().children() if c.pid not in before
                and "multiprocessing.spawn" in " ".join(c.cmdline())]

    def stop_the_workers(count: int) -> None:
        stored.append(count)
        if count == 1:
            for worker in pool_workers():
                os.kill(worker.pid, signal.SIGSTOP)
                stopped.append(worker)
            clock.start()  # the stall counts from here

    pool = ProcessPool(workers=2, stall=StallPolicy(warn_s=None, stop_s=3.0))
    with pytest.raises(StudyStalledError) as error:
        run_specs(specs(6), results_dir=tmp_path, executor=pool, on_result=stop_the_workers)
    assert "no batch of runs finished in 3 s" in str(error.value)
    assert "2 of 2 worker processes alive (pid " in str(error.value)
    assert "the runs stored so far are kept" in str(error.value)
    assert len(list((tmp_path / "cache").glob("*.json"))) == len(stored) >= 1
    # The stopped workers were killed, not waited for. (Checked without reaping them: a
    # worker reaped here would look alive to the pool's manager thread for ever.)
    assert len(stopped) == 2 and all(_ends(worker) for worker in stopped)


def _ends(process: psutil.Process, timeout_s: float = 120.0) -> bool:
    """Whether ``process`` is dead or a zombie within ``timeout_s`` (never reaping it)."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        try:
            if process.status() == psutil.STATUS_ZOMBIE:
                return True
        except psutil.NoSuchProcess:
            return True
        time.sleep(0.05)
    return False
