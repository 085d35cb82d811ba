"""The run store: the code fingerprint covers the simulating code only, keys follow it, and
records and trajectories are written whole."""

import json
import os
import shutil
import subprocess
import time

import numpy as np
import pytest

from drake_vs.files import LEFTOVER_AGE_S, host_name
from drake_vs.studies.specs import RunSpec
from drake_vs.studies.store import PACKAGE_ROOT, RunStore, code_fingerprint, run_key

RUN = RunSpec.make("method: pbvs\n", method="ibvs", task="general-motion", amount=30)


@pytest.fixture
def package(tmp_path):
    """A copy of the drake_vs package folder, to edit."""
    copy = tmp_path / "drake_vs"
    shutil.copytree(PACKAGE_ROOT, copy, ignore=shutil.ignore_patterns("__pycache__"))
    return copy


def append(path, text):
    path.write_text(path.read_text(encoding="utf-8") + text, encoding="utf-8")


def test_a_copy_of_the_package_has_its_fingerprint(package):
    assert code_fingerprint(root=package) == code_fingerprint()


@pytest.mark.parametrize("edit", [
    lambda root: append(root / "presentation" / "style.py", "\n# a restyled figure\n"),
    lambda root: (root / "presentation" / "new_figure.py").write_text("X = 1\n"),
    lambda root: append(root / "cli" / "commands.py", "\n# a new command\n"),
    lambda root: append(root / "api.py", "\n# a new entry point\n"),
    lambda root: (root / "control" / "__pycache__").mkdir(),
    lambda root: (root / "control" / "pbvs.cpython-311.pyc").write_bytes(b"\x00"),
    lambda root: (root / "presentation" / "colours.yaml").write_text("pbvs: red\n"),
])
def test_presenting_code_keeps_the_cache_valid(package, tmp_path, edit):
    store = RunStore(tmp_path / "cache")
    before = run_key(RUN, code_fingerprint(root=package))
    store.write(before, {"termination": "converged"})
    edit(package)
    after = run_key(RUN, code_fingerprint(root=package))
    assert after == before
    assert store.has(after)


@pytest.mark.parametrize("edit", [
    lambda root: append(root / "control" / "pbvs.py", "\n# a changed law\n"),
    lambda root: append(root / "simulation" / "simulate.py", "\n"),
    lambda root: append(root / "models" / "puma560.urdf", "\n<!-- a changed arm -->\n"),
    lambda root: (root / "control" / "new_law.py").write_text("X = 1\n"),
    lambda root: (root / "models" / "gains.yaml").write_text("gain: 2.0\n"),
    lambda root: (root / "arm" / "table.csv").write_text("q1,q2\n0,1\n"),
    lambda root: (root / "py.typed").write_text(""),
    lambda root: (root / "control" / "pbvs.py").rename(root / "control" / "pbvs_law.py"),
])
def test_simulating_code_makes_the_cache_stale(package, tmp_path, edit):
    store = RunStore(tmp_path / "cache")
    before = run_key(RUN, code_fingerprint(root=package))
    store.write(before, {"termination": "converged"})
    edit(package)
    after = run_key(RUN, code_fingerprint(root=package))
    assert after != before
    assert not store.has(after)


def test_the_key_covers_the_set_up_and_every_change():
    fingerprint = code_fingerprint()
    keys = {run_key(spec, fingerprint) for spec in [
        RUN,
        RunSpec.make("method: pbvs\ngain: 2.0\n", method="ibvs", task="general-motion",
                     amount=30),
        RunSpec.make("method: pbvs\n", method="pbvs", task="general-motion", amount=30),
        RunSpec.make("method: pbvs\n", method="ibvs", task="general-motion", amount=31),
        RunSpec.make("method: pbvs\n", method="ibvs", task="general-motion", amount=30,
                     estimator="true-pose"),
        RunSpec.make("method: pbvs\n", method="ibvs", task="general-motion", amount=30,
                     X_DC_initial=np.eye(4)),
    ]}
    assert len(keys) == 6
    # The same run written another way is the same spec: the key does not see the order
    # of the changes, nor an amount given as a whole number.
    same = RunSpec.make("method: pbvs\n", amount=30.0, task="general-motion", method="ibvs")
    assert run_key(same, fingerprint) == run_key(RUN, fingerprint)
    assert run_key(RUN, fingerprint) != run_key(RUN, "another fingerprint")


def test_records_and_trajectories_round_trip(tmp_path):
    store = RunStore(tmp_path / "cache")
    summary = {"termination": "converged", "time_to_convergence_s": 1.25, "x": None}
    arrays = {"t": np.linspace(0.0, 1.0, 5), "p_WC": np.arange(15.0).reshape(5, 3)}
    store.write("k1", summary)
    store.write("k2", summary, arrays)
    assert store.has("k1") and not store.has("k1", trajectory=True)
    assert store.has("k2", trajectory=True)
    assert not store.has("k3")
    assert store.record("k1") == summary
    on_disk = json.loads((tmp_path / "cache" / "k2.json").read_text())
    assert on_disk["summary"] == summary and on_disk["key"] == "k2"
    loaded = store.trajectory("k2")
    assert sorted(loaded) == ["p_WC", "t"]
    for name, values in arrays.items():
        np.testing.assert_array_equal(loaded[name], values)
    assert sorted(p.name for p in (tmp_path / "cache").iterdir()) == [
        "CACHEDIR.TAG", "k1.json", "k2.json", "k2.npz"]  # tagged with the first record


def test_clean_removes_only_the_leftovers_of_killed_writes(tmp_path):
    """Dead writers' temporary files go; a live one's, a young unmarked one and a user's
    dot-file stay (concurrent writers: tests/studies/test_store_faults.py)."""
    store = RunStore(tmp_path / "cache")
    store.write("k1", {"termination": "horizon"})
    dead = subprocess.Popen(["true"])
    dead.wait()
    cache = tmp_path / "cache"
    (cache / f".k2.json~{host_name()}~{dead.pid}~abc123").write_text('{"termin')
    (cache / f".k3.npz~{host_name()}~{dead.pid}~def456").write_bytes(b"PK")
    old = cache / ".k5.json.abcd1234"  # the earlier unmarked name, from hours ago
    old.write_text("{")
    os.utime(old, (time.time() - 2 * LEFTOVER_AGE_S,) * 2)
    (cache / ".k6.json.abcd1234").write_text("{")  # unmarked and young: perhaps live
    (cache / f".k7.json~{host_name()}~{os.getpid()}~xyz").write_text("{")  # this process
    (cache / ".nfs000001").write_text("")  # not ours
    assert store.clean() == 3
    assert sorted(p.name for p in cache.iterdir()) == sorted([
        f".k7.json~{host_name()}~{os.getpid()}~xyz", ".k6.json.abcd1234", ".nfs000001",
        "CACHEDIR.TAG", "k1.json"])
    assert not store.has("k2")
    with pytest.raises(ValueError):
        store.write("k4", {"time_to_convergence_s": float("nan")})  # NaN is not JSON
    assert not store.has("k4")
    assert not (cache / "k4.npz").exists()
