"""Dask: a local worker keeps its memory policy through restarts, a killed worker loses no
run, and a scheduler that does not answer is an error."""

import os
import signal
import time

import dask
import pytest

from drake_vs import ConfigError
from drake_vs.api import run_studies
from drake_vs.studies.dask_cluster import DaskConfig, connect
from drake_vs.studies.domain import DomainStudy, run_domain_study
from drake_vs.studies.sampling import PoseSampling
from drake_vs.studies.study_file import load_study_file


def close(client):
    cluster = client.cluster
    client.close()
    cluster.close()


def worker_policy(dask_worker):
    """What a worker does at high memory (its memory manager) and its configuration."""
    manager = dask_worker.memory_manager
    return {"target": manager.memory_target_fraction,
            "spill": manager.memory_spill_fraction,
            "pause": manager.memory_pause_fraction,
            "config pause": dask.config.get("distributed.worker.memory.pause"),
            "pid": os.getpid()}


def nanny_terminate(dask_worker):
    return dask_worker.memory_manager.memory_terminate_fraction


def policies_of_a_new_worker(client, old_pid: int) -> list[dict]:
    """The workers' policies once a worker other than ``old_pid`` answers."""
    for _ in range(600):
        try:
            policies = list(client.run(worker_policy, on_error="return").values())
        except OSError:
            policies = []
        if policies and all(isinstance(p, dict) and p["pid"] != old_pid for p in policies):
            return policies
        time.sleep(0.1)
    raise AssertionError("the killed worker was not started again")


NEVER = {"target": False, "spill": False, "pause": False, "config pause": False}


def test_a_restarted_worker_keeps_its_memory_policy():
    client = connect(DaskConfig(workers=1))
    try:
        before = list(client.run(worker_policy).values())
        client.restart()
        after = list(client.run(worker_policy).values())
        # Killed outright, its nanny starts it again.
        os.kill(after[0]["pid"], signal.SIGKILL)
        killed = policies_of_a_new_worker(client, after[0]["pid"])
        terminate = list(client.run(nanny_terminate, nanny=True).values())
    finally:
        close(client)
    # Dask's own default would pause at 0.8 and spill at 0.7: the policy is not the default.
    assert dask.config.get("distributed.worker.memory.pause") == 0.8
    assert len({before[0]["pid"], after[0]["pid"], killed[0]["pid"]}) == 3  # new processes
    for policy in (before[0], after[0], killed[0]):
        assert {k: v for k, v in policy.items() if k != "pid"} == NEVER
    assert terminate == [0.95]


def wakes(dask_server) -> dict:
    """The periods (ms) of a Dask server's periodic callbacks, by name."""
    return {name: callback.callback_time
            for name, callback in dask_server.periodic_callbacks.items()}


def test_a_local_cluster_wakes_seldom():
    # Dask's defaults: a tick every 20 ms, the system monitor every 500 ms and, in a worker,
    # its statistical profiler every 10 ms; each wake takes the GIL from a run.
    client = connect(DaskConfig(workers=1))
    try:
        (worker,) = client.run(lambda dask_worker: wakes(dask_worker)).values()
        scheduler = client.run_on_scheduler(lambda dask_scheduler: wakes(dask_scheduler))
    finally:
        close(client)
    assert dask.config.get("distributed.worker.profile.enabled") is True  # not the default
    assert "profile" not in worker and "profile-cycle" not in worker
    for server in (worker, scheduler):
        assert server["tick"] == 1000
        assert server["monitor"] == 5000


def test_a_killed_worker_loses_no_run(tmp_path):
    config = DaskConfig(workers=2, batch_size=2)
    client = connect(config)
    try:
        pids = list(client.run(os.getpid).values())
        killed = []

        def kill_one(stored: int) -> None:
            if stored == 3 and not killed:
                os.kill(pids[0], signal.SIGKILL)
                killed.append(pids[0])

        study = DomainStudy(methods=["pbvs", "shortest-path", "ibvs"],
                            sampling=PoseSampling(poses=10, seed=11))
        rows = run_domain_study(study, results_dir=tmp_path, dask=config, client=client,
                                on_result=kill_one)
    finally:
        close(client)
    assert killed
    keys = [row["key"] for row in rows]
    assert len(rows) == 30 and len(set(keys)) == 30
    assert len(list((tmp_path / "cache").glob("*.json"))) == 30
    assert all(row["termination"] for row in rows)


def test_a_scheduler_that_does_not_answer(tmp_path):
    study = load_study_file(data=["{domain: {sampling: {poses: 2}}, "
                                  "dask: {scheduler: 'tcp://127.0.0.1:9', "
                                  "connect_timeout_s: 2}}"])
    with pytest.raises(ConfigError, match="did not answer"):
        run_studies(study, tmp_path)


@pytest.mark.parametrize("address", ["tcp://10.0.0.5:8786", "tls://scheduler.lan:8786",
                                     "10.0.0.5:8786", "tcp://[::1]:8786", "inproc://1/2/3"])
def test_a_scheduler_address_distributed_accepts(address):
    DaskConfig(scheduler=address).validate()


@pytest.mark.parametrize("address", ["garbage", "", " ", "http://10.0.0.5:8786",
                                     "tcp://10.0.0.5", "tcp://:8786", "tcp://host:port",
                                     "tcp://host:99999", "inproc://", 8786])
def test_a_scheduler_address_that_is_not_one(address):
    with pytest.raises(ConfigError, match=r"dask.scheduler: .* is not a scheduler address; "
                                          r"expected tcp://host:port"):
        DaskConfig(scheduler=address).validate()


@pytest.mark.parametrize(("field", "text"), [
    ("connect_timeout_s", ".inf"), ("connect_timeout_s", ".nan"), ("connect_timeout_s", "0"),
    ("connect_timeout_s", "true"), ("connect_timeout_s", "1e12"), ("stall_warning_s", ".inf"),
    ("stall_warning_s", "604801"), ("stall_stop_s", "-1"), ("stall_stop_s", "1e300"),
    ("workers", "true"), ("workers", "-1"), ("batch_size", "2.5"), ("batch_size", "0"),
    ("batch_size", "false")])
def test_a_dask_field_that_is_not_a_number_of_its_kind(field, text):
    with pytest.raises(ConfigError, match=field):
        load_study_file(data=[f"{{domain: {{}}, dask: {{{field}: {text}}}}}"]).dask.validate()


def test_no_stall_warning_and_no_stop_are_allowed():
    config = load_study_file(data=["{domain: {}, dask: {stall_warning_s: null}}"]).dask
    config.validate()
    assert config.stall().warn_s is None and config.stall().stop_s is None


@pytest.mark.parametrize("address", ["tls://127.0.0.1:9"])
def test_an_address_distributed_cannot_connect_to_is_one_error(address):
    # No TLS certificates are configured: distributed raises a TypeError.
    with pytest.raises(ConfigError, match=f"dask.scheduler '{address}': ") as error:
        connect(DaskConfig(scheduler=address, connect_timeout_s=2))
    assert "\n" not in str(error.value)


def test_more_local_workers_than_the_machine_can_hold_are_refused():
    from drake_vs.studies.dask_cluster import MAX_LOCAL_WORKERS

    DaskConfig(workers=MAX_LOCAL_WORKERS).validate()
    with pytest.raises(ConfigError, match="workers must be at most"):
        DaskConfig(workers=MAX_LOCAL_WORKERS + 1).validate()
