"""Numbers and files a user gives: numpy numbers in nested settings, huge waits, keys
written twice, paths relative to their configuration file, a cache that cannot be written
and an output folder inside a cache, each a working run or one line naming the problem."""

import errno
import os
from pathlib import Path

import numpy as np
import pytest
from support.own_law import drake_vs

from drake_vs import ConfigError
from drake_vs.config.scenario import load_scenario, scenario_with
from drake_vs.files import OutputPathError
from drake_vs.studies.cache_tag import TAG_NAME, TAG_SIGNATURE
from drake_vs.studies.executors import InProcess, run_specs
from drake_vs.studies.specs import RunSpec, setup_text
from drake_vs.studies.study_file import load_study_file


def test_numpy_numbers_in_nested_settings_are_plain_numbers():
    scenario = scenario_with(sensor={"frame_period_s": np.float64(0.04),
                                     "latency_frames": np.int64(2)},
                             camera={"image_size_px": np.array([640, 480])})
    assert scenario.sensor.frame_period_s == 0.04 and type(scenario.sensor.frame_period_s) is float
    assert scenario.sensor.latency_frames == 2
    assert list(scenario.camera.image_size_px) == [640, 480]


def test_a_nested_setting_yaml_cannot_write_is_one_line():
    with pytest.raises(ConfigError, match="a setting in sensor is not a YAML value: cannot "
                                          "represent an object"):
        scenario_with(sensor={"frame_period_s": object()})


@pytest.mark.parametrize(("text", "key", "lines"), [
    ("method: pbvs\nmethod: ibvs\n", "method", (1, 2)),
    ("sensor:\n  latency_frames: 1\n  latency_frames: 2\n", "latency_frames", (2, 3)),
    ("camera: {image_size_px: [640, 480], image_size_px: [320, 240]}\n", "image_size_px", (1, 1)),
])
def test_a_key_written_twice_is_refused_with_its_lines(tmp_path, text, key, lines):
    path = tmp_path / "scenario.yaml"
    path.write_text(text, encoding="utf-8")
    where = f"line {lines[0]}" if lines[0] == lines[1] else f"lines {lines[0]} and {lines[1]}"
    expected = f"the key {key!r} is written twice in one mapping ({where}); keep one"
    with pytest.raises(ConfigError, match=f"configuration file {path}: .*".replace(
            "(", r"\(").replace(")", r"\)")) as error:
        load_scenario(filename=path)
    assert str(error.value).endswith(expected)
    with pytest.raises(ConfigError) as error:
        load_scenario(data=text)
    assert str(error.value).endswith(expected)
    with pytest.raises(ConfigError, match="written twice"):  # a study file too
        load_study_file(data=["{domain: {}, domain: {}}"])


def test_the_same_key_in_two_mappings_is_not_a_duplicate():
    # translation in two mappings, and a top-level gain beside sensor's fields.
    scenario = load_scenario(data="X_OD: {translation: [0, 0, -2]}\n"
                                  "X_DC_initial: {translation: [0.1, 0, 0]}\n"
                                  "gain: 2\nsensor: {latency_frames: 1}\n")
    assert scenario.gain == 2.0 and scenario.sensor.latency_frames == 1
    assert list(scenario.X_OD.translation) == [0, 0, -2]


def test_a_relative_model_file_is_read_from_its_configuration_files_folder(tmp_path,
                                                                          monkeypatch):
    folder = tmp_path / "configs"
    folder.mkdir()
    (folder / "arm.yaml").write_text("arm: {model_file: robots/arm.urdf}\n", encoding="utf-8")
    (folder / "absolute.yaml").write_text("arm: {model_file: /models/arm.urdf}\n",
                                          encoding="utf-8")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    assert load_scenario(filename=Path("../configs/arm.yaml")).arm.model_file == str(
        Path("../configs") / "robots/arm.urdf")
    assert load_scenario(filename=folder / "absolute.yaml").arm.model_file == "/models/arm.urdf"
    # Text given on the command line is read from the working folder, as a shell path is.
    assert load_scenario(data="arm: {model_file: robots/arm.urdf}").arm.model_file == \
        "robots/arm.urdf"
    # A file that sets other fields leaves an earlier layer's path as it was.
    (folder / "gain.yaml").write_text("gain: 2.0\n", encoding="utf-8")
    earlier = load_scenario(data="arm: {model_file: robots/arm.urdf}")
    assert load_scenario(filename=folder / "gain.yaml", defaults=earlier).arm.model_file == \
        "robots/arm.urdf"


def one_spec() -> list[RunSpec]:
    return [RunSpec.make(setup_text(scenario_with(horizon_s=0.2, stop_at_convergence=False)),
                         method="pbvs", task="general-motion", amount=a) for a in (5.0, 10.0)]


def test_a_cache_that_cannot_be_written_is_named_before_any_run(tmp_path, monkeypatch):
    import tempfile

    cache = tmp_path / "cache"
    cache.mkdir()
    real = tempfile.mkstemp

    def read_only(*args, dir=None, **kwargs):  # as on a read-only file system (and as root)
        if dir is not None and Path(dir) == cache:
            raise OSError(errno.EROFS, os.strerror(errno.EROFS))
        return real(*args, dir=dir, **kwargs)

    monkeypatch.setattr(tempfile, "mkstemp", read_only)
    ran = []
    with pytest.raises(OutputPathError) as error:
        run_specs(one_spec(), results_dir=tmp_path, executor=InProcess(),
                  on_result=ran.append)
    assert str(error.value) == (f"cannot write results to the folder {cache}: Read-only file "
                                "system")
    assert ran == []


def test_a_full_disk_names_the_record_and_keeps_the_runs_stored(tmp_path, monkeypatch):
    import drake_vs.files

    real, records = os.fdopen, []

    def fills_up(descriptor, mode="r", *args, **kwargs):
        stream = real(descriptor, mode, *args, **kwargs)
        if ".json~" in os.readlink(f"/proc/self/fd/{descriptor}"):  # a record's temporary
            if records:  # the first record fits, the next does not
                def no_space(data):
                    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
                stream.write = no_space
            records.append(descriptor)
        return stream

    monkeypatch.setattr(drake_vs.files.os, "fdopen", fills_up)
    with pytest.raises(OutputPathError, match=r"cannot write results to \S+/cache/[0-9a-f]+"
                                              r"\.json: No space left on device$"):
        run_specs(one_spec(), results_dir=tmp_path, executor=InProcess())
    monkeypatch.undo()
    files = sorted(path.name for path in (tmp_path / "cache").iterdir())
    assert len([name for name in files if name.endswith(".json")]) == 1
    assert not [name for name in files if name.startswith(".")]  # no temporary left


def test_a_run_store_is_tagged_and_no_output_goes_inside_one(tmp_path, capsys):
    run_specs(one_spec()[:1], results_dir=tmp_path / "study", executor=InProcess())
    tag = tmp_path / "study" / "cache" / TAG_NAME
    assert tag.read_text().startswith(TAG_SIGNATURE)
    inside = tmp_path / "study" / "cache" / "results"
    with pytest.raises(ConfigError, match=r"the results folder .* lies inside the run store "):
        run_specs(one_spec()[:1], results_dir=inside, executor=InProcess())
    for command in (["reproduce"], ["study"], ["plot", "--method", "pbvs", "--task",
                                                 "general-motion", "--amount", "5"],
                    ["diagrams"]):
        status, _, err = drake_vs(capsys, *command, "--out", str(inside))
        assert status == 2, command
        assert err.splitlines() == [f"drake-vs: error: --out {inside} lies inside the run "
                                    f"store {tmp_path / 'study' / 'cache'} (it has a "
                                    "CACHEDIR.TAG): choose a folder outside it"]
    assert not inside.exists()
