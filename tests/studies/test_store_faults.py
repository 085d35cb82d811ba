"""The run store under faults: a bad record or trajectory file is set aside and its run redone
(the study gives the same records as from a clean store), a key follows the content of the
arm model file, and a store's cleaning never removes another live writer's temporary file."""

import json
import os
import shutil
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

from drake_vs.arm.model import bundled_model_file
from drake_vs.config.arm import ArmConfig
from drake_vs.config.scenario import Scenario
from drake_vs.errors import ConfigError
from drake_vs.studies import store as store_module
from drake_vs.studies.executors import InProcess, run_specs
from drake_vs.studies.specs import RunSpec, setup_text
from drake_vs.studies.store import (
    QUARANTINE,
    RunStore,
    StoreRecordError,
    StoreWarning,
    code_fingerprint,
    run_key,
)

BASE = setup_text(Scenario(horizon_s=3.0))
SPECS = [RunSpec.make(BASE, method=method, task="optical-axis-rotation", amount=amount)
         for method, amount in [("pbvs", 20.0), ("ibvs", 20.0), ("pbvs", 40.0)]]
TRAJECTORY = SPECS[0]
SUMMARY = {"termination": "converged", "time_to_convergence_s": 1.5}


def without_wall_time(records: list[dict]) -> list[dict]:
    return [{k: v for k, v in r.items() if k != "wall_time_s"} for r in records]


def study(results_dir: Path):
    return run_specs(SPECS, results_dir=results_dir, executor=InProcess(),
                     trajectory_specs=[TRAJECTORY])


@pytest.fixture(scope="module")
def clean_study(tmp_path_factory):
    """A study run into a clean store: its folder and outcome."""
    folder = tmp_path_factory.mktemp("clean")
    return folder, study(folder)


def keys() -> list[str]:
    return [run_key(spec, code_fingerprint()) for spec in SPECS]


def cut_short(path: Path) -> None:
    path.write_bytes(path.read_bytes()[: path.stat().st_size // 2])


def tamper(path: Path) -> None:
    record = json.loads(path.read_text())
    record["summary"]["termination"] = "diverged"  # the checksum is left as it was
    path.write_text(json.dumps(record))


PRECIOUS = b"a user's file outside the cache"


def link_outside(path: Path, *, dangling: bool = False) -> None:
    """``path`` made a symbolic link to a file outside the cache: ``precious.txt``, or
    (``dangling``) ``nothing-here.txt``, which does not exist."""
    outside = path.parents[2] / ("nothing-here.txt" if dangling else "precious.txt")
    if not dangling:
        outside.write_bytes(PRECIOUS)
    path.unlink()
    path.symlink_to(outside)


def replaced(path: Path, how) -> None:
    path.unlink()
    how(path)


def too_large(path: Path, limit: int) -> None:
    path.write_bytes(b"")
    os.truncate(path, limit + 1)  # sparse: no disk used


# Each fault: (which file of the first run it breaks, how).
FAULTS = {
    "a link outside the cache": ("json", lambda path, other: link_outside(path)),
    "a dangling link outside the cache": ("json", lambda path, other: link_outside(
        path, dangling=True)),
    "a link to /dev/zero": ("json", lambda path, other: replaced(
        path, lambda p: p.symlink_to("/dev/zero"))),
    "a FIFO": ("json", lambda path, other: replaced(path, os.mkfifo)),
    "larger than a record can be": ("json", lambda path, other: too_large(
        path, store_module.MAX_RECORD_BYTES)),
    "trajectories linked outside the cache": ("npz", lambda path, other: link_outside(path)),
    "trajectories a dangling link": ("npz", lambda path, other: link_outside(
        path, dangling=True)),
    "trajectories a link to /dev/zero": ("npz", lambda path, other: replaced(
        path, lambda p: p.symlink_to("/dev/zero"))),
    "trajectories a FIFO": ("npz", lambda path, other: replaced(path, os.mkfifo)),
    "trajectories too large": ("npz", lambda path, other: too_large(
        path, store_module.MAX_TRAJECTORY_BYTES)),
    "garbage": ("json", lambda path, other: path.write_bytes(b"\x00\xffnot a record")),
    "cut short": ("json", lambda path, other: cut_short(path)),
    "empty": ("json", lambda path, other: path.write_bytes(b"")),
    "another run's record": ("json", lambda path, other: shutil.copy(other, path)),
    "JSON, not a summary": ("json", lambda path, other: path.write_text('["a", 1]')),
    "a summary of the earlier format": (
        "json", lambda path, other: path.write_text(json.dumps(
            json.loads(path.read_text())["summary"]))),
    "tampered": ("json", lambda path, other: tamper(path)),
    "a folder": ("json", lambda path, other: (path.unlink(), path.mkdir())),
    "trajectories cut short": ("npz", lambda path, other: cut_short(path)),
    "other trajectories": ("npz", lambda path, other: np.savez(path, t=np.zeros(3))),
}


@pytest.mark.parametrize("fault", FAULTS)
def test_a_bad_file_is_set_aside_and_its_run_redone(clean_study, tmp_path, fault):
    folder, clean = clean_study
    shutil.copytree(folder, tmp_path / "study")
    cache = tmp_path / "study" / "cache"
    key, other = keys()[0], keys()[1]
    suffix, breaks = FAULTS[fault]
    broken = cache / f"{key}.{suffix}"
    breaks(broken, cache / f"{other}.json")
    with pytest.warns(StoreWarning) as warned:
        again = study(tmp_path / "study")
    (warning,) = [w for w in warned if issubclass(w.category, StoreWarning)]
    message = str(warning.message)
    assert "\n" not in message and str(broken) in message and "redone" in message
    assert [p.name.split(".")[:2] for p in (cache / QUARANTINE).iterdir()] == [
        [key, suffix]]  # set aside, not deleted
    assert again.ran == 1
    assert again.keys == clean.keys
    assert without_wall_time(again.records) == without_wall_time(clean.records)
    for name, values in clean.trajectories[0].items():
        np.testing.assert_array_equal(again.trajectories[0][name], values)
    assert study(tmp_path / "study").ran == 0  # redone for good
    # Nothing was written where a link pointed, and the redone run's files are the store's.
    outside = tmp_path / "precious.txt"
    assert not outside.exists() or outside.read_bytes() == PRECIOUS
    assert not (tmp_path / "nothing-here.txt").exists()
    assert broken.is_file() and not broken.is_symlink()


def test_a_whole_cache_of_the_earlier_format_warns_once(tmp_path):
    cache = tmp_path / "cache"
    cache.mkdir()
    for key in ("k1", "k2", "k3"):
        (cache / f"{key}.json").write_text(json.dumps(SUMMARY))
    store = RunStore(cache)
    with pytest.warns(StoreWarning) as warned:
        assert not any(store.has(key) for key in ("k1", "k2", "k3"))
    assert len(warned) == 1 and "earlier format" in str(warned[0].message)
    assert len(list((cache / QUARANTINE).iterdir())) == 3


def test_a_file_gone_bad_after_has_is_never_returned(tmp_path):
    store = RunStore(tmp_path / "cache")
    store.write("k1", SUMMARY, {"t": np.linspace(0.0, 1.0, 4)})
    assert store.has("k1", trajectory=True)
    cut_short(store.trajectory_path("k1"))
    with pytest.warns(StoreWarning), pytest.raises(StoreRecordError) as error:
        store.trajectory("k1")
    assert "\n" not in str(error.value) and "k1" in str(error.value)
    assert store.record("k1") == SUMMARY  # the record itself is intact
    store.record_path("k1").write_text('{"format": "drake_vs.run-record/2", "key": "k1"')
    with pytest.warns(StoreWarning), pytest.raises(StoreRecordError, match="no intact record"):
        store.record("k1")
    assert isinstance(error.value, OSError)  # the command line prints it in one line


# --- the key follows the content of the files a run reads ---

def arm_spec(model_file: Path) -> RunSpec:
    scenario = Scenario(arm=ArmConfig(model_file=str(model_file)))
    return RunSpec.make(setup_text(scenario), method="pbvs", task="general-motion", amount=30)


def test_an_edited_arm_model_makes_a_new_key(tmp_path):
    model = tmp_path / "arm.urdf"
    shutil.copy(bundled_model_file(), model)
    spec = arm_spec(model)
    fingerprint = code_fingerprint()
    original = run_key(spec, fingerprint)
    assert run_key(spec, fingerprint) == original
    text = model.read_text()
    model.write_text(text.replace("<robot", "<robot ", 1))  # one more byte
    grown = run_key(spec, fingerprint)
    model.write_text(text.replace('name="', 'name="_', 1)[:-1] + " ")  # the same size
    assert model.stat().st_size == len(text.encode()) + 1
    same_size = run_key(spec, fingerprint)
    model.write_text(text)  # back as it was: the same content, the same key
    assert len({original, grown, same_size}) == 3
    assert run_key(spec, fingerprint) == original


def test_a_model_file_is_read_once_for_many_keys(tmp_path):
    model = tmp_path / "arm.urdf"
    shutil.copy(bundled_model_file(), model)
    os.utime(model, (time.time() - 60,) * 2)  # settled: its hash may be kept
    store_module._digest_of.cache_clear()
    base = arm_spec(model).base
    fingerprint = code_fingerprint()
    keys = {run_key(RunSpec.make(base, amount=a), fingerprint) for a in range(1000)}
    assert len(keys) == 1000
    assert store_module._digest_of.cache_info().misses == 1
    # A file modified just now may change again within the same clock tick, with the same
    # size and times: its hash is not kept (here its time is ahead, so it stays "just now").
    os.utime(model, (time.time() + 3600,) * 2)
    store_module._digest_of.cache_clear()
    for amount in range(3):
        run_key(RunSpec.make(base, amount=amount), fingerprint)
    assert store_module._digest_of.cache_info().currsize == 0


def test_a_missing_model_file_is_reported_by_validation_not_by_the_key(tmp_path):
    spec = arm_spec(tmp_path / "nowhere.urdf")
    assert len(run_key(spec, code_fingerprint())) == 24
    with pytest.raises(ConfigError, match=r"nowhere\.urdf"):
        run_specs([spec], results_dir=tmp_path / "study", executor=InProcess())


# --- concurrent writers ---

WRITER = textwrap.dedent("""
    import os, sys, time
    from pathlib import Path
    from drake_vs.studies.store import RunStore
    folder, ready, go = (Path(a) for a in sys.argv[1:])
    real = os.replace
    def replace(source, destination):  # hold the temporary file until told to go on
        ready.with_suffix(".part").write_text(source)
        real(ready.with_suffix(".part"), ready)
        while not go.exists():
            time.sleep(0.01)
        real(source, destination)
    os.replace = replace
    RunStore(folder).write("k1", {"termination": "converged"})
""")


def start_writer(tmp_path: Path) -> tuple[subprocess.Popen, Path, Path]:
    """Another process writing run k1 into tmp_path/cache, paused at its temporary file."""
    ready, go = tmp_path / "ready", tmp_path / "go"
    writer = subprocess.Popen([sys.executable, "-c", WRITER, str(tmp_path / "cache"),
                               str(ready), str(go)])
    deadline = time.monotonic() + 600
    while not ready.exists() and writer.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    assert ready.exists(), "the writer did not start"
    return writer, Path(ready.read_text()), go


def test_cleaning_keeps_a_live_writers_temporary_file(tmp_path):
    RunStore(tmp_path / "cache").write("k0", SUMMARY)
    writer, temporary, go = start_writer(tmp_path)
    try:
        assert temporary.exists()
        assert RunStore(tmp_path / "cache").clean() == 0  # a second store, as a second study
        assert temporary.exists()
    finally:
        go.write_text("")
    assert writer.wait(timeout=600) == 0
    store = RunStore(tmp_path / "cache")
    assert store.record("k1") == {"termination": "converged"}
    assert store.record("k0") == SUMMARY


def test_cleaning_removes_a_killed_writers_temporary_file(tmp_path):
    writer, temporary, _ = start_writer(tmp_path)
    writer.kill()
    writer.wait(timeout=600)
    assert temporary.exists()
    store = RunStore(tmp_path / "cache")
    assert store.clean() == 1
    assert not temporary.exists() and not store.has("k1")
    assert sorted(p.name for p in (tmp_path / "cache").iterdir()) == []
