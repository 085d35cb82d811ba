"""The study file: a bad configuration is an error naming its field, before anything runs."""

import pytest

from drake_vs import ConfigError
from drake_vs.api import run_studies
from drake_vs.studies.study_file import load_study_file


@pytest.mark.parametrize(("text", "message"), [
    ("{robustness: {conditions: [{label: bad, overrides: 'sensor: {noise_std_px: -1, "
     "frame_period_s: 0.04}'}]}}", "noise_std_px"),
    ("{domain: {sampling: {translation_min_m: [0, 0, 0], translation_max_m: [-1, 1, 1]}}}",
     "empty translation box"),
    ("{domain: {sampling: {poses: 0}}}", "poses"),
    ("{domain: {methods: [telepathy]}}", "unknown method"),
    ("{}", "names no study"),
    ("{domain: {sampling: {pose: 3}}}", "pose"),
    ("{domain: {}, dask: {worker_memory_limit: 100MiB}}", "at least 512MiB"),
    ("{domain: {}, dask: {worker_memory_limit: lots}}", "not a size"),
    ("{domain: {}, dask: {batch_size: 0}}", "batch_size"),
])
def test_bad_study_configurations(text, message, tmp_path):
    with pytest.raises(ConfigError, match=message):
        run_studies(load_study_file(data=[text]), tmp_path)
    assert not list(tmp_path.rglob("*.json"))  # nothing ran


def test_a_file_then_overrides(tmp_path):
    path = tmp_path / "study.yaml"
    path.write_text("domain: {methods: [pbvs], sampling: {poses: 3}}\n"
                    "dask: {workers: 2, worker_memory_limit: 1GiB}\n")
    study = load_study_file(filename=path, data=["{dask: {workers: 1}}"])
    assert study.domain.methods == ["pbvs"] and study.domain.sampling.poses == 3
    assert (study.dask.workers, study.dask.worker_memory_limit) == (1, "1GiB")
    assert study.robustness is None
