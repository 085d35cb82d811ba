"""Bad study input is one line: a ConfigError naming the field, from Python and from YAML, and
a study too large to build is refused (naming what makes it large and the limit) before any
RunSpec exists. Nothing here runs a simulation."""

import math

import numpy as np
import pytest

from drake_vs.cli import main
from drake_vs.config.scenario import Scenario
from drake_vs.errors import ConfigError
from drake_vs.studies.arm import ArmStudy
from drake_vs.studies.benchmark import Study, load_study
from drake_vs.studies.domain import DomainStudy
from drake_vs.studies.robustness import Condition, RobustnessStudy
from drake_vs.studies.sampling import PoseSampling
from drake_vs.studies.study_file import StudyFile, load_study_file
from drake_vs.studies.sweeps import TaskSweep

# A tiny benchmark study: one law, one task, one amount, no arm.
TINY = dict(methods=["pbvs"], paper_methods=["pbvs"],
            tasks=[TaskSweep("general-motion", [10.0])], trajectory_amount=10.0, arm=None)
TINY_YAML = ("{methods: [pbvs], paper_methods: [pbvs], trajectory_amount: 10, arm: null, "
             "tasks: [{task: general-motion, amounts: [10]}]}")
# A tiny robustness study (one law, one start).
ROBUST = dict(methods=["pbvs"], starts=[TaskSweep("general-motion", [10.0])])


def one_line(action) -> str:
    """The message of the ConfigError that ``action`` raises; it is one line."""
    with pytest.raises(ConfigError) as caught:
        action()
    message = str(caught.value)
    assert "\n" not in message and message.strip(), message
    return message


def tiny(**changes) -> Study:
    return Study(**{**TINY, **changes})


@pytest.mark.parametrize(("make", "named"), [
    (lambda: tiny(workers="2"), "workers"),
    (lambda: tiny(workers=True), "workers"),
    (lambda: tiny(workers=-1), "workers"),
    (lambda: tiny(workers=10**6), "workers"),
    (lambda: tiny(methods="pbvs"), "methods"),
    (lambda: tiny(methods=[]), "methods"),
    (lambda: tiny(methods=["pbvs", "pbvs"]), "methods"),
    (lambda: tiny(methods=["ṗbvs"]), "methods"),
    (lambda: tiny(methods=[1]), "methods"),
    (lambda: tiny(paper_methods=[]), "paper_methods"),
    (lambda: tiny(paper_methods=["ibvs"]), "paper_methods"),
    (lambda: tiny(tasks=[]), "tasks"),
    (lambda: tiny(tasks=TaskSweep()), "tasks"),
    (lambda: tiny(tasks=[{"task": "general-motion"}]), "tasks"),
    (lambda: tiny(tasks=[TaskSweep("nope")]), "tasks[0].task"),
    (lambda: tiny(tasks=[TaskSweep(None)]), "tasks[0].task"),
    (lambda: tiny(tasks=[TaskSweep("general-motion", [])]), "tasks[0].amounts"),
    (lambda: tiny(tasks=[TaskSweep("general-motion", [None])]), "tasks[0].amounts"),
    (lambda: tiny(tasks=[TaskSweep("general-motion", [math.nan])]), "tasks[0].amounts"),
    (lambda: tiny(tasks=[TaskSweep("general-motion", [1e300])]), "tasks[0].amounts"),
    (lambda: tiny(tasks=[TaskSweep("general-motion", "10")]), "tasks[0].amounts"),
    (lambda: tiny(tasks=[TaskSweep("general-motion", [10.0, 10.0])]), "tasks[0].amounts"),
    (lambda: tiny(tasks=[TaskSweep("general-motion"), TaskSweep("general-motion")]), "tasks"),
    (lambda: tiny(trajectory_task=""), "trajectory_task"),
    (lambda: tiny(trajectory_amount="60"), "trajectory_amount"),
    (lambda: tiny(trajectory_amount=math.inf), "trajectory_amount"),
    (lambda: tiny(scenario=3), "scenario"),
    (lambda: tiny(scenario=Scenario(gain="2")), "scenario.gain"),
    (lambda: tiny(scenario=Scenario(gain=math.nan)), "gain"),
    (lambda: tiny(max_runs=0), "max_runs"),
    (lambda: tiny(max_runs=None), "max_runs"),
    (lambda: tiny(arm=3), "arm"),
    (lambda: tiny(arm=ArmStudy(random_poses=0)), "arm.random_poses"),
    (lambda: tiny(arm=ArmStudy(random_poses=1.5)), "arm.random_poses"),
    (lambda: tiny(arm=ArmStudy(seed=-1)), "arm.seed"),
    (lambda: tiny(arm=ArmStudy(seed=2**70)), "arm.seed"),
    (lambda: tiny(arm=ArmStudy(scene_scale=math.nan)), "arm.scene_scale"),
    (lambda: tiny(arm=ArmStudy(scene_scale=0.0)), "arm.scene_scale"),
    (lambda: tiny(arm=ArmStudy(max_runs=0)), "arm.max_runs"),
    (lambda: DomainStudy(methods=[]), "domain.methods"),
    (lambda: DomainStudy(sampling=None), "domain.sampling"),
    (lambda: DomainStudy(sampling=PoseSampling(poses=0)), "domain.sampling.poses"),
    (lambda: DomainStudy(sampling=PoseSampling(seed=-1)), "domain.sampling.seed"),
    (lambda: DomainStudy(sampling=PoseSampling(max_tries=10**12)), "domain.sampling.max_tries"),
    (lambda: DomainStudy(sampling=PoseSampling(max_roll_deg=math.nan)),
     "domain.sampling.max_roll_deg"),
    (lambda: DomainStudy(sampling=PoseSampling(translation_min_m=[-1e308, -1, -1],
                                               translation_max_m=[1e308, 1, 1])),
     "domain.sampling.translation_min_m"),
    (lambda: DomainStudy(sampling=PoseSampling(translation_min_m="abc")),
     "domain.sampling.translation_min_m"),
    (lambda: DomainStudy(map_rotation_bins=0), "domain.map_rotation_bins"),
    (lambda: DomainStudy(map_distance_bins=10**9), "domain.map_distance_bins"),
    (lambda: DomainStudy(map_distance_bins=2.0), "domain.map_distance_bins"),
    (lambda: DomainStudy(oracle_pose="no"), "domain.oracle_pose"),
    (lambda: RobustnessStudy(**ROBUST, conditions=[]), "robustness.conditions"),
    (lambda: RobustnessStudy(**ROBUST, conditions=["x"]), "robustness.conditions"),
    (lambda: RobustnessStudy(**ROBUST, conditions=[Condition("", "")]),
     "robustness.conditions[0].label"),
    (lambda: RobustnessStudy(**ROBUST, conditions=[Condition("a\nb", "")]),
     "robustness.conditions[0].label"),
    (lambda: RobustnessStudy(**ROBUST, conditions=[Condition("a", None)]),
     "robustness.conditions[0].overrides"),
    (lambda: RobustnessStudy(**ROBUST, conditions=[Condition("a"), Condition("a")]),
     "robustness.conditions' labels"),
    (lambda: RobustnessStudy(**ROBUST, conditions=[Condition("x", "method: ibvs")]),
     "robustness.condition 'x' sets method"),
    (lambda: RobustnessStudy(**ROBUST, conditions=[Condition("x", "gain: -1")]),
     "robustness.condition 'x'"),
    (lambda: RobustnessStudy(methods=["pbvs"], starts=[]), "robustness.starts"),
    (lambda: StudyFile(domain=3), "domain"),
    (lambda: StudyFile(), "names no study"),
    (lambda: StudyFile(domain=DomainStudy(), dask=None), "dask"),
])
def test_python_built_studies(make, named):
    def validate():
        made = make()
        made.validate()
    assert named in one_line(validate)


@pytest.mark.parametrize(("text", "named"), [
    ("{workers: 2.5}", "workers"),
    ("{workers: -1}", "workers"),
    ("{methods: pbvs}", "methods"),
    ("{methods: [pbvs, pbvs]}", "methods"),
    ("{methodz: [pbvs]}", "methodz"),
    ("{tasks: [{task: general-motion, amounts: [.nan]}]}", "tasks[0].amounts"),
    ("{tasks: [{task: general-motion, amounts: [.inf]}]}", "tasks[0].amounts"),
    ("{tasks: [{task: general-motion, amounts: [null]}]}", "tasks"),
    ("{tasks: [{task: general-motion, amounts: [!UniformVector {min: [0], max: [1]}]}]}",
     "tasks"),
    ("{tasks: [{task: general-motion, amount: [10]}]}", "amount"),
    ("{tasks: {task: general-motion}}", "tasks"),
    ("{scenario: {X_DC_initial: {translation: [0, 0, 0.5]}}}", "scenario.X_DC_initial"),
    ("{arm: {scene_scale: !Uniform {min: 0, max: 1}}}", "scene_scale"),
    ("{tasks: [{task: optical-axis-translation, amounts: [1]}], arm: {scene_scale: 100}}",
     "arm.scene_scale"),
    ("{arm: 3}", "arm"),
    ("[1, 2]", "study configuration"),
    ("7", "study configuration"),
])
def test_yaml_benchmark_studies(text, named):
    assert named in one_line(lambda: load_study(data=[TINY_YAML, text]))


@pytest.mark.parametrize(("text", "named"), [
    ("{domain: {sampling: {poses: -1}}}", "domain.sampling.poses"),
    ("{domain: {sampling: {seed: -1}}}", "domain.sampling.seed"),
    ("{domain: {map_rotation_bins: 0}}", "domain.map_rotation_bins"),
    ("{domain: {sampling: 5}}", "domain.sampling"),
    ("{domain: [1]}", "domain"),
    ("{robustness: {conditions: [{label: a}, {label: a}]}}", "labels"),
    ("{robustness: {conditions: [{label: x, overrides: {gain: 2}}]}}", "overrides"),
    ("{robustness: {conditions: [{label: x, overrides: '[1'}]}}", "condition 'x'"),
    ("{robustness: {starts: [{task: general-motion, amounts: [200]}]}}",
     "robustness.starts[0].amounts"),
])
def test_yaml_study_files(text, named):
    assert named in one_line(lambda: load_study_file(data=text))


@pytest.mark.parametrize("data", [5, [None], b"{workers: 1}"])
def test_loader_data_that_is_not_text(data):
    assert "data" in one_line(lambda: load_study(data=data))
    assert "data" in one_line(lambda: load_study_file(data=data))


def test_too_many_runs_are_refused_before_they_are_built_and_accepted_when_raised():
    huge = DomainStudy(sampling=PoseSampling(poses=10**9))
    message = one_line(huge.validate)
    assert "domain.sampling.poses" in message and "domain.max_runs = 1,000,000" in message
    DomainStudy(sampling=PoseSampling(poses=10**9), max_runs=10**10).validate()  # not run

    amounts = [float(a) for a in np.linspace(-89, 89, 2000)]
    big = tiny(methods=["pbvs", "ibvs"], tasks=[TaskSweep("general-motion", amounts)],
               max_runs=1000)
    message = one_line(big.validate)
    assert "2000 amounts in tasks × 2 methods" in message and "raise max_runs" in message
    big.max_runs = 4000
    big.validate()

    arm = tiny(arm=ArmStudy(random_poses=10**9))
    assert "arm.random_poses" in one_line(arm.validate)
    tiny(arm=ArmStudy(random_poses=10**9, max_runs=10**10)).validate()

    conditions = [Condition(f"c{i}", "") for i in range(50)]
    robust = RobustnessStudy(methods=["pbvs", "ibvs"], conditions=conditions,
                             starts=[TaskSweep("general-motion", [10.0, 20.0])], max_runs=100)
    assert "robustness.max_runs = 100" in one_line(robust.validate)
    robust.max_runs = 200
    robust.validate()


def test_numpy_numbers_and_sequences_are_accepted():
    tiny(workers=np.int64(1), trajectory_amount=np.float32(10),
         tasks=[TaskSweep("general-motion", np.array([10.0, 20.0]))]).validate()
    DomainStudy(sampling=PoseSampling(poses=np.int64(3), seed=np.int32(1))).validate()


@pytest.mark.parametrize(("argv", "named"), [
    (["reproduce", "--set", "{workers: 1000000}"], "workers"),
    (["reproduce", "--set", "{arm: {random_poses: 1000000000}}"], "arm.max_runs"),
    (["reproduce", "--set", "{tasks: [{task: general-motion, amounts: [10, 10]}]}"],
     "tasks[0].amounts"),
    (["experiment", "fig2_optical_axis_rotation", "--set", "{methods: pbvs}"], "methods"),
    (["study", "--set", "{domain: {sampling: {poses: 1000000000}}}"], "domain.max_runs"),
    (["study", "--set", "{robustness: {conditions: [{label: ''}]}}"], "label"),
    (["study", "--config", "/nonexistent/study.yaml"], "study.yaml"),
])
def test_command_line(argv, named, capsys, tmp_path):
    assert main([*argv, "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("drake-vs: error: ") and named in err
    assert not (tmp_path / "out").exists()


def test_command_line_config_files(capsys, tmp_path):
    for name, content in {"list.yaml": "- a\n", "binary.yaml": b"\x00\xff\xfe",
                          "scalar.yaml": "42\n"}.items():
        path = tmp_path / name
        path.write_bytes(content if isinstance(content, bytes) else content.encode())
        for command in (["reproduce"], ["study"]):
            assert main([*command, "--config", str(path), "--out", str(tmp_path)]) == 2
            assert capsys.readouterr().err.count("\n") == 1
    assert main(["study", "--config", str(tmp_path), "--out", str(tmp_path / "o")]) == 2
    assert capsys.readouterr().err.count("\n") == 1
