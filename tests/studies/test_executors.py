"""Studies on Dask (issue 6): camera realism, determinism across workers, a killed worker,
and bad configurations."""

import os
import signal
import time

import numpy as np
import pytest

from drake_vs import ConfigError, run_task
from drake_vs.presentation.study_reports import run_studies
from drake_vs.simulate import run
from drake_vs.studies.dask_cluster import DaskConfig, connect
from drake_vs.studies.domain import DomainStudy, run_domain_study
from drake_vs.studies.robustness import Condition, RobustnessStudy
from drake_vs.studies.sampling import PoseSampling, sample_pose
from drake_vs.studies.study_file import load_study_file
from drake_vs.studies.sweeps import TaskSweep


def test_ideal_options_reproduce_the_ideal_run_exactly():
    ideal = run_task("shortest-path", "general-motion", 40.0)
    explicit = run_task("shortest-path", "general-motion", 40.0,
                        sensor={"frame_period_s": None, "noise_std_px": 0.0,
                                "latency_frames": 0},
                        calibration={"focal_scale": 1.0, "principal_point_offset_px": [0, 0]},
                        goal_distance_scale=1.0)
    np.testing.assert_array_equal(explicit.t, ideal.t)
    np.testing.assert_array_equal(explicit.p_WC, ideal.p_WC)
    np.testing.assert_array_equal(explicit.q_WC, ideal.q_WC)


def test_a_fast_camera_approaches_the_ideal_one():
    ideal = run_task("ibvs", "general-motion", 40.0)
    errors = []
    for period in (0.04, 0.004):
        sampled = run_task("ibvs", "general-motion", 40.0, sensor={"frame_period_s": period})
        assert sampled.metrics.termination == "converged"
        errors.append(abs(sampled.metrics.time_to_convergence_s
                          - ideal.metrics.time_to_convergence_s))
    assert errors[1] < errors[0] / 5 and errors[1] < 0.01


def test_frames_are_held_and_delayed_by_whole_frames():
    """Between frames the law sees the image taken at frame ⌊t/T⌋ − latency."""
    period, latency = 0.15, 2
    kwargs = {"stop_at_convergence": False, "horizon_s": 2.0}
    ideal = run_task("ibvs", "optical-axis-rotation", 60.0,
                     sensor={"frame_period_s": period}, **kwargs)
    late = run_task("ibvs", "optical-axis-rotation", 60.0,
                    sensor={"frame_period_s": period, "latency_frames": latency}, **kwargs)
    frame_times = np.round(late.t / period, 9)
    inside = np.abs(frame_times - np.round(frame_times)) > 1e-6
    assert inside.sum() > 5
    for t, measured in zip(late.t[inside], late.measured_image_points[inside], strict=True):
        taken = max(np.floor(t / period) - latency, 0) * period
        row = np.flatnonzero(np.isclose(late.t, taken, atol=1e-9))[0]
        np.testing.assert_allclose(measured, late.image_points[row], atol=1e-9)
    # The delay changes the closed loop (the law acts on old images).
    assert late.t[-1] == pytest.approx(ideal.t[-1])
    assert np.max(np.abs(late.q_WC[-1] - ideal.q_WC[-1])) > 1e-3


def test_calibration_errors_change_the_run_but_not_the_image():
    exact = run_task("ibvs", "general-motion", 40.0)
    wrong = run_task("ibvs", "general-motion", 40.0, calibration={"focal_scale": 1.1})
    np.testing.assert_allclose(wrong.image_points[0], exact.image_points[0])  # same camera
    assert not np.allclose(wrong.p_WC[-1], exact.p_WC[-1], atol=1e-4)
    # The hybrid law with d̂* twice too large goes twice as fast along the same line.
    fast = run_task("hybrid", "feature-plane-rotation", 40.0, goal_distance_scale=2.0,
                    stop_at_convergence=False, horizon_s=4.0)
    np.testing.assert_allclose(fast.p_WC, fast.p_WD + np.outer(
        np.exp(-2.0 * fast.t), fast.p_WC[0] - fast.p_WD), atol=1e-5)


def test_pose_sampling_is_seeded_per_pose_and_in_view():
    study = DomainStudy(sampling=PoseSampling(poses=20, seed=3))
    poses = study.poses()
    again = DomainStudy(sampling=PoseSampling(poses=5, seed=3)).poses()
    for a, b in zip(poses, again, strict=False):  # pose i does not depend on the count
        np.testing.assert_array_equal(a.X_DC.GetAsMatrix4(), b.X_DC.GetAsMatrix4())
    for pose in poses:
        low, high = np.array(study.sampling.translation_min_m), np.array(
            study.sampling.translation_max_m)
        assert np.all(low <= pose.translation_m)
        assert np.all(np.array(pose.translation_m) <= high)
        # In view at the start: the shortest-path law converges from it.
        assert run(scenario=study.run_scenario("shortest-path", pose)).metrics.termination \
            == "converged"


def read(path):
    return path.read_text().splitlines()


def test_same_seeds_same_table_with_one_and_two_workers(tmp_path):
    tables = []
    for workers in (1, 2):
        text = ("{domain: {methods: [pbvs, ibvs], sampling: {poses: 8, seed: 7}}, "
                "dask: {workers: WORKERS, batch_size: 3}}").replace("WORKERS", str(workers))
        study = load_study_file(data=[text])
        run_studies(study, tmp_path / f"w{workers}")
        tables.append(read(tmp_path / f"w{workers}" / "domain" / "runs.csv"))
    assert len(tables[0]) == 1 + 8 * 2
    assert tables[0] == tables[1]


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
        cluster = client.cluster
        client.close()
        cluster.close()
    assert killed
    keys = [row["key"] for row in rows]
    assert len(rows) == 30 and len(set(keys)) == 30
    assert len(list((tmp_path / "cache").glob("*.json"))) == 30
    assert all(row["termination"] for row in rows)


def test_robustness_study_end_to_end(tmp_path):
    study = load_study_file(data=["""
robustness:
  methods: [pbvs, ibvs]
  starts: [{task: general-motion, amounts: [30]}]
  conditions:
    - {label: ideal, overrides: ""}
    - {label: noisy, overrides: "sensor: {frame_period_s: 0.04, noise_std_px: 1.0}"}
dask: {workers: 1}
"""])
    paths = run_studies(study, tmp_path)
    rows = read(tmp_path / "robustness" / "runs.csv")
    assert len(rows) == 1 + 2 * 2
    assert any(p.suffix == ".png" for p in paths)
    assert "| noisy |" in (tmp_path / "robustness" / "REPORT.md").read_text()


@pytest.mark.parametrize(("text", "message"), [
    ("{robustness: {conditions: [{label: bad, overrides: 'sensor: {noise_std_px: -1, "
     "frame_period_s: 0.04}'}]}}", "noise_std_px"),
    ("{domain: {sampling: {translation_min_m: [0, 0, 0], translation_max_m: [-1, 1, 1]}}}",
     "empty translation box"),
    ("{domain: {sampling: {poses: 0}}}", "poses"),
    ("{domain: {methods: [telepathy]}}", "unknown method"),
    ("{}", "names no study"),
    ("{domain: {sampling: {pose: 3}}}", "pose"),
])
def test_bad_study_configurations(text, message, tmp_path):
    start = time.monotonic()
    with pytest.raises(ConfigError, match=message):
        run_studies(load_study_file(data=[text]), tmp_path)
    assert time.monotonic() - start < 5.0


def test_a_region_with_no_view_of_the_target_is_an_error():
    inside = PoseSampling(poses=1, translation_min_m=[-0.05, -0.05, 1.49],
                          translation_max_m=[0.05, 0.05, 1.51], max_tries=200)
    start = time.monotonic()
    with pytest.raises(ConfigError, match="empty of valid starting poses"):
        sample_pose(inside, 0, DomainStudy().scenario)
    assert time.monotonic() - start < 5.0


def test_a_scheduler_that_does_not_answer(tmp_path):
    study = load_study_file(data=["{domain: {sampling: {poses: 2}}, "
                                  "dask: {scheduler: 'tcp://127.0.0.1:9', "
                                  "connect_timeout_s: 2}}"])
    start = time.monotonic()
    with pytest.raises(ConfigError, match="did not answer"):
        run_studies(study, tmp_path)
    assert time.monotonic() - start < 10.0


def test_robustness_conditions_are_checked_before_running():
    study = RobustnessStudy(methods=["pbvs"], starts=[TaskSweep("general-motion", [10.0])],
                            conditions=[Condition("lagging", "sensor: {latency_frames: 2}")])
    with pytest.raises(ConfigError, match="latency_frames needs"):
        study.runs()
