"""Executors: the process pool and Dask run the same jobs into the same store, with the same
keys and records, as a run made directly; jobs are batched by what they share."""

import os
import re
import signal

import numpy as np
import psutil
import pytest

from drake_vs.config.scenario import Scenario, scenario_with
from drake_vs.errors import ConfigError
from drake_vs.simulation.simulate import run
from drake_vs.studies.benchmark import Study, execute
from drake_vs.studies.dask_cluster import DaskConfig, DaskExecutor
from drake_vs.studies.domain import DomainStudy, run_domain_study
from drake_vs.studies.executors import InProcess, Job, ProcessPool, batches, run_specs
from drake_vs.studies.sampling import PoseSampling
from drake_vs.studies.specs import RunSpec, setup_text
from drake_vs.studies.store import RunStore
from drake_vs.studies.sweeps import TaskSweep
from drake_vs.studies.watchdog import StudyStoppedError

# 2 laws × 2 amounts, and Fig. 7's trajectories of one of them.
STUDY = Study(methods=["pbvs", "ibvs"], paper_methods=["pbvs"],
              tasks=[TaskSweep("optical-axis-rotation", [30.0, 60.0])],
              trajectory_task="optical-axis-rotation", trajectory_amount=60.0, arm=None)
DOMAIN = DomainStudy(methods=["shortest-path", "ibvs"],
                     sampling=PoseSampling(poses=2, seed=5))


@pytest.fixture(scope="module")
def client(dask_client):
    return dask_client


def without_wall_time(record: dict) -> dict:
    return {k: v for k, v in record.items() if k != "wall_time_s"}


def stored(folder):
    store = RunStore(folder / "cache")
    return {path.stem: without_wall_time(store.record(path.stem))
            for path in sorted((folder / "cache").glob("*.json"))}


def test_pool_and_dask_give_the_benchmark_the_same_keys_and_records(tmp_path, client):
    pool = execute(STUDY, results_dir=tmp_path / "pool", executor=ProcessPool(workers=2))
    dask = execute(STUDY, results_dir=tmp_path / "dask",
                   executor=DaskExecutor(DaskConfig(workers=1), client))
    assert pool.ran == dask.ran == 4
    assert [r["key"] for r in pool.rows] == [r["key"] for r in dask.rows]
    assert len({r["key"] for r in pool.rows}) == 4
    assert pool.rows == dask.rows
    assert stored(tmp_path / "pool") == stored(tmp_path / "dask")
    assert sorted(p.name for p in (tmp_path / "dask" / "cache").iterdir()) == sorted(
        p.name for p in (tmp_path / "pool" / "cache").iterdir())
    # Each record is the summary of the same run made directly, without studies.
    records = stored(tmp_path / "pool")
    for row in pool.rows:
        direct = run(scenario=scenario_with(method=row["method"], task=row["task"],
                                            amount=row["amount"]))
        assert records[row["key"]] == without_wall_time(direct.summary())
        if (row["method"], row["amount"]) == ("pbvs", 60.0):
            for name in ("t", "image_points", "p_WC", "q_WC", "s_star"):
                np.testing.assert_array_equal(pool.trajectories["pbvs"][name],
                                              getattr(direct, name))
                np.testing.assert_array_equal(dask.trajectories["pbvs"][name],
                                              getattr(direct, name))


def test_pool_and_dask_give_a_domain_study_the_same_rows(tmp_path, client):
    pool = run_domain_study(DOMAIN, results_dir=tmp_path / "pool", dask=DaskConfig(),
                            executor=ProcessPool(workers=1))
    dask = run_domain_study(DOMAIN, results_dir=tmp_path / "dask", dask=DaskConfig(),
                            client=client)
    assert len(pool) == 4 and pool == dask
    assert stored(tmp_path / "pool") == stored(tmp_path / "dask")
    pose = DOMAIN.poses()[1]
    direct = run(scenario=scenario_with(DOMAIN.scenario, method="ibvs",
                                        X_DC_initial=DOMAIN.run_scenario("ibvs", pose)
                                        .X_DC_initial))
    assert pool[3]["pose"] == 1 and pool[3]["method"] == "ibvs"
    assert pool[3]["time_to_convergence_s"] == direct.metrics.time_to_convergence_s
    assert pool[3]["termination"] == direct.metrics.termination
    assert stored(tmp_path / "pool")[pool[3]["key"]] == without_wall_time(direct.summary())


def test_a_run_twice_is_run_once_and_a_stored_run_not_again(tmp_path):
    base = setup_text(scenario_with(horizon_s=0.5, stop_at_convergence=False))
    a = RunSpec.make(base, method="pbvs", task="general-motion", amount=20)
    b = RunSpec.make(base, method="ibvs", task="general-motion", amount=20)
    counts = []
    first = run_specs([a, b, a], results_dir=tmp_path, executor=InProcess(),
                      trajectory_specs=[b], on_result=counts.append)
    assert first.ran == 2 and counts == [1, 2]
    assert first.keys[0] == first.keys[2] != first.keys[1]
    assert first.records[0] == first.records[2]
    assert first.trajectories[0]["t"][-1] == pytest.approx(0.5)
    again = run_specs([b, a], results_dir=tmp_path, executor=InProcess(),
                      trajectory_specs=[a])
    # Only a's trajectories are new: it runs again to keep them.
    assert again.ran == 1 and again.keys == [first.keys[1], first.keys[0]]
    assert [without_wall_time(r) for r in again.records] == [
        without_wall_time(first.records[1]), without_wall_time(first.records[0])]
    assert len(list((tmp_path / "cache").glob("*.npz"))) == 2


def test_batches_group_runs_that_share_a_loop():
    base, other = setup_text(Scenario()), setup_text(scenario_with(gain=2.0))
    specs = [RunSpec.make(base, method="pbvs", amount=a) for a in range(5)]
    specs += [RunSpec.make(base, method="ibvs", amount=0),
              RunSpec.make(other, method="pbvs", amount=0),
              RunSpec.make(base, method="pbvs", amount=9, estimator="true-pose")]
    jobs = [Job(str(i), spec) for i, spec in enumerate(specs)]
    shuffled = [jobs[i] for i in (0, 5, 1, 6, 2, 7, 3, 4)]
    assert [[job.key for job in batch] for batch in batches(shuffled, 2)] == [
        ["0", "1"], ["2", "3"], ["4"], ["5"], ["6"], ["7"]]
    assert sum(len(batch) for batch in batches(jobs, 3)) == len(jobs)


def test_pool_batches_keep_every_worker_busy():
    pool = ProcessPool(workers=2, max_batch=16)
    assert pool.batch_size(735) == 16
    assert pool.batch_size(40) == 5
    assert pool.batch_size(3) == 1


def test_a_loop_that_cannot_be_built_stops_the_study_before_any_run(tmp_path):
    # The goal camera, turned 60° about y, sees the target's left edge from behind: IBVS's
    # goal image does not exist, PBVS's goal pose does.
    base = setup_text(scenario_with(
        target={"points_O": [[1, 0.1, 0], [-1, 0.1, 0], [-1, -0.1, 0], [1, -0.1, 0]]},
        X_OD={"translation": [0.0, 0.0, -1.5],
              "rotation": {"_tag": "!Rpy", "deg": [0.0, 60.0, 0.0]}}))
    specs = [RunSpec.make(base, method="pbvs"), RunSpec.make(base, method="ibvs")]
    with pytest.raises(ConfigError, match="ibvs: the goal pose must see every target point"):
        run_specs(specs, results_dir=tmp_path, executor=InProcess())
    assert not list((tmp_path / "cache").iterdir())


def test_a_pool_worker_killed_is_one_error_and_keeps_the_stored_runs(tmp_path):
    base = setup_text(scenario_with(horizon_s=0.5, stop_at_convergence=False))
    specs = [RunSpec.make(base, method="pbvs", task="general-motion", amount=a)
             for a in range(1, 7)]
    stored, before = [], {c.pid for c in psutil.Process().children()}  # Dask's, say

    def kill_a_worker(count: int) -> None:
        stored.append(count)
        if count == 1:
            (worker, *_) = [c for c in psutil.Process().children() if c.pid not in before
                            and "multiprocessing.spawn" in " ".join(c.cmdline())]
            os.kill(worker.pid, signal.SIGKILL)

    with pytest.raises(StudyStoppedError, match="a worker process was killed by SIGKILL "
                       r"while running \(out of memory, or killed from outside\?\)"):
        run_specs(specs, results_dir=tmp_path, executor=ProcessPool(workers=2),
                  on_result=kill_a_worker)
    assert len(list((tmp_path / "cache").glob("*.json"))) == len(stored) >= 1


def test_a_law_that_ends_its_worker_is_named_so(tmp_path):
    base = setup_text(scenario_with(horizon_s=0.5, stop_at_convergence=False))
    specs = [RunSpec.make(base, method="support.bad_laws:ExitsInAWorker",
                          task="general-motion", amount=a) for a in range(1, 5)]
    with pytest.raises(StudyStoppedError) as error:
        run_specs(specs, results_dir=tmp_path, executor=ProcessPool(workers=2))
    assert str(error.value) == (
        "a worker process ended by itself with status 7 while running (a law's or "
        "estimator's own code called os._exit or sys.exit?); the runs stored so far are kept "
        "and a new start resumes")


@pytest.mark.parametrize("rendered", [False, True], ids=["projected", "rendered"])
def test_runs_in_this_process_are_watched_warned_of_and_stopped(tmp_path, monkeypatch,
                                                                capsys, rendered):
    # A law that takes 50 ms per twist over a 60 s horizon: minutes for the first run, far
    # beyond the stop time, however fast the machine. The watchdog's thread warns while the
    # run goes on, and its stop ends the run at its next step (the rendered one in the
    # rendering thread), as one error.
    from drake_vs.studies.watchdog import StallPolicy, StudyStalledError

    monkeypatch.setenv("DRAKE_VS_TEST_DELAY_S", "0.05")
    base = setup_text(scenario_with(horizon_s=60.0, stop_at_convergence=False,
                                    sensor={"rendered": rendered}))
    specs = [RunSpec.make(base, method="support.bad_laws:Slow", task="general-motion",
                          amount=a) for a in (10.0, 20.0)]
    executor = ProcessPool(workers=1, stall=StallPolicy(warn_s=0.2, factor=1.0, stop_s=1.0))
    with pytest.raises(StudyStalledError, match=r"no batch of runs finished in \d+ s \(the "
                       r"stop time\): the runs go on in this process \(one worker\)"):
        run_specs(specs, results_dir=tmp_path, executor=executor)
    assert re.search(r"drake-vs: warning: no batch of runs has finished for \d+ s \(none has "
                     r"finished yet\); the runs go on in this process", capsys.readouterr().err)
    assert not list((tmp_path / "cache").glob("*.json"))
    # The stop is forgotten: the next study in this process runs.
    monkeypatch.setenv("DRAKE_VS_TEST_DELAY_S", "0")
    quick = [RunSpec.make(setup_text(scenario_with()), method="support.bad_laws:Slow",
                          task="general-motion", amount=10.0)]
    assert run_specs(quick, results_dir=tmp_path, executor=InProcess()).ran == 1
