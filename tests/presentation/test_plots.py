"""Per-run plots: the plotted data are the run's logs, and the files are images."""

import subprocess
import sys
import xml.etree.ElementTree as ET

import matplotlib.image
import numpy as np
import pytest
from pydrake.common.eigen_geometry import Quaternion
from pydrake.math import RigidTransform, RotationMatrix

from drake_vs import run_task
from drake_vs.config.scenario import load_scenario
from drake_vs.presentation import plots
from drake_vs.simulation import simulate


@pytest.fixture(scope="module")
def result():
    return run_task("ibvs", "general-motion", 40.0)


def test_feature_tracks_are_the_logged_image_points(result):
    axis = plots.feature_tracks(result).axes[0]
    uv = result.image_points.reshape(len(result.t), -1, 2)
    for i in range(uv.shape[1]):
        np.testing.assert_array_equal(axis.get_lines()[i].get_xydata(), uv[:, i])
    start, goal = axis.get_lines()[uv.shape[1]:uv.shape[1] + 2]
    np.testing.assert_array_equal(start.get_xydata(), uv[0])
    np.testing.assert_array_equal(goal.get_xydata(), result.s_star.reshape(-1, 2))
    border = axis.patches[0]
    assert (border.get_width(), border.get_height()) == (1024.0, 1024.0)


def test_twist_pose_and_error_are_the_logs(result):
    linear, angular = plots.twist(result).axes
    lines = linear.get_lines() + angular.get_lines()
    for k in range(6):
        np.testing.assert_array_equal(lines[k].get_xdata(), result.t)
        np.testing.assert_array_equal(lines[k].get_ydata(), result.V_C[:, k])
    assert (linear.get_ylabel(), angular.get_ylabel()) == ("v (m/s)", "ω (rad/s)")
    position, rotation = plots.camera_pose(result).axes
    # p_DC: the camera in the goal frame, by Drake's transforms (zero at the goal).
    X_DW = result.scenario.goal_pose().inverse()
    p_DC = np.array([X_DW.multiply(p) for p in result.p_WC])
    for k in range(3):
        np.testing.assert_allclose(position.get_lines()[k].get_ydata(), p_DC[:, k],
                                   atol=1e-12)
    assert np.linalg.norm(p_DC[-1]) < 0.05 * np.linalg.norm(p_DC[0])  # it ends near the goal
    assert "relative to the goal" in position.get_title()
    # θu of R_DC by Drake's angle–axis (the goal is aligned with W in the standard set-up).
    expected = np.array([(lambda a: a.angle() * a.axis())(RotationMatrix(R).ToAngleAxis())
                         for R in result.R_WC])
    for k in range(3):
        np.testing.assert_allclose(rotation.get_lines()[k].get_ydata(),
                                   np.degrees(expected[:, k]), atol=1e-9)
    error_axis = plots.pixel_error(result).axes[0]
    difference = (result.image_points - result.s_star).reshape(len(result.t), -1, 2)
    np.testing.assert_allclose(error_axis.get_lines()[0].get_ydata(),
                               np.sqrt((difference ** 2).sum(axis=2)).mean(axis=1))
    assert error_axis.get_yscale() == "log"


def test_condition_number_of_ibvs_against_a_second_formulation(result):
    values = plots.condition_number(result).axes[0].get_lines()[0].get_ydata()
    for k in (0, len(result.t) // 2, len(result.t) - 1):
        R_WC, p_WC = result.R_WC[k], result.p_WC[k]
        p_CP = (np.array(result.scenario.target.points_O) - p_WC) @ R_WC
        rows = []
        for X, Y, Z in p_CP:
            x, y = X / Z, Y / Z
            rows += [[-1 / Z, 0, x / Z, x * y, -(1 + x * x), y],
                     [0, -1 / Z, y / Z, 1 + y * y, -x * y, -x]]
        sigma = np.linalg.svd(np.array(rows), compute_uv=False)
        assert values[k] == pytest.approx(sigma[0] / sigma[-1], rel=1e-9)
    pbvs = run_task("pbvs", "general-motion", 10.0)
    assert plots.interaction_condition(pbvs) is None
    assert plots.condition_number(pbvs).axes[0].texts[0].get_text() == (
        "PBVS: no interaction matrix")
    # A law from outside the package is not drawn with some built-in law's matrix.
    from drake_vs.config.scenario import scenario_with
    from drake_vs.simulation.simulate import run

    outside = run(scenario=scenario_with(method="drake_vs_example.laws:DoubleGainPbvs",
                                         task="general-motion", amount=10.0))
    assert plots.interaction_condition(outside) is None
    assert plots.condition_number(outside).axes[0].texts[0].get_text() == (
        "drake_vs_example.laws:DoubleGainPbvs: no interaction matrix")


def test_written_plots_are_valid_images(result, tmp_path):
    paths = plots.write_plots(result, tmp_path)
    assert {p.stem for p in paths} == set(plots.PLOTS)
    for path in paths:
        if path.suffix == ".png":
            assert matplotlib.image.imread(path).shape[0] > 100
        else:
            assert ET.parse(path).getroot().tag.endswith("svg")
    assert not list(tmp_path.glob(".*"))  # no temporary files left


def drake_vs(*args):
    return subprocess.run([sys.executable, "-m", "drake_vs.cli", *args], capture_output=True,
                          text=True, timeout=600, check=False)


def test_plot_command(tmp_path):
    done = drake_vs("plot", "--method", "pbvs", "--task", "y-axis-rotation", "--amount", "20",
                    "--out", str(tmp_path))
    assert done.returncode == 0, done.stderr
    assert len(done.stdout.split()) == 2 * len(plots.PLOTS)
    for args in (["--method", "magic"], ["--method", "pbvs", "--out", "/proc/no/such"]):
        bad = drake_vs("plot", "--task", "y-axis-rotation", "--amount", "20", *args)
        assert bad.returncode == 2
        assert len(bad.stderr.strip().splitlines()) == 1


def test_overview_is_titled_with_the_law_as_the_figures_name_it(result):
    figure = plots.overview(result)
    assert figure.get_suptitle() == (
        f"IBVS, general-motion 40: {result.metrics.termination}")


def test_too_many_views_are_refused_before_simulating(capsys, tmp_path):
    from drake_vs import cli
    from drake_vs.presentation.camera_views import MAX_VIEWS

    times = ",".join(str(0.1 * i) for i in range(MAX_VIEWS + 1))
    status = cli.main(["plot", "--method", "pbvs", "--task", "general-motion", "--amount",
                       "30", "--set", "{sensor: {rendered: true}}", "--view-times", times,
                       "--out", str(tmp_path)])
    assert status == 2
    assert capsys.readouterr().err.splitlines() == [
        f"drake-vs: error: --view-times: {MAX_VIEWS + 1} times, more than the {MAX_VIEWS} "
        "views one figure shows; choose fewer"]
    assert not list(tmp_path.iterdir())


def test_each_feature_error_and_each_depth_are_the_logs(result):
    axis = plots.feature_errors(result).axes[0]
    uv = result.image_points.reshape(len(result.t), -1, 2)
    goal = result.s_star.reshape(-1, 2)
    for i in range(uv.shape[1]):
        np.testing.assert_allclose(axis.get_lines()[i].get_ydata(),
                                   np.hypot(*(uv[:, i] - goal[i]).T), rtol=1e-12)
    assert axis.get_yscale() == "log"
    axis = plots.depths(result).axes[0]
    points = np.array(result.scenario.target.points_O)
    X_OD = result.scenario.goal_pose()
    for k in (0, len(result.t) // 2, len(result.t) - 1):  # Z of p_CP, by Drake's transforms
        X_CW = RigidTransform(RotationMatrix(result.R_WC[k]), result.p_WC[k]).inverse()
        lines = [line for line in axis.get_lines() if len(line.get_ydata()) == len(result.t)]
        for i, p_OP in enumerate(points):
            assert lines[i].get_ydata()[k] == pytest.approx(X_CW.multiply(p_OP)[2], abs=1e-12)
    goal_depths = sorted({round(float(line.get_ydata()[0]), 12) for line in axis.get_lines()
                          if line.get_linestyle() == "--"})
    expected = sorted({round(float(X_OD.inverse().multiply(p)[2]), 12) for p in points})
    assert goal_depths == expected


# A start from which the target's origin is 509 px from its goal image, the image centre.
OFF_CENTRE = ("X_DC_initial: {translation: [0.3, 0.2, -0.3], "
              "rotation: !Rpy {deg: [10.0, 20.0, 30.0]}}")


@pytest.mark.parametrize("method", ["shortest-path", "hybrid", "2.5d"])
def test_a_law_that_drives_the_origins_image_shows_it_and_it_runs_straight(method):
    # These laws drive the image of the target's origin O on a straight line to its goal
    # (docs/laws/shortest-path.md): the plotted track is that point's pinhole image,
    # computed here from the logged pose, and it lies on the line from its start to its goal.
    run = simulate.run(scenario=load_scenario(data=f"{{method: {method}, {OFF_CENTRE}}}"))
    axis = plots.feature_tracks(run).axes[0]
    (track,) = [line for line in axis.get_lines() if "origin" in line.get_label()]
    p_CO = np.array([RigidTransform(RotationMatrix(Quaternion(q / np.linalg.norm(q))), p)
                     .inverse().translation() for q, p in zip(run.q_WC, run.p_WC, strict=True)])
    focal = run.scenario.camera.focal_px
    c_u, c_v = run.scenario.camera.principal_point_px
    expected = np.column_stack([focal * p_CO[:, 0] / p_CO[:, 2] + c_u,
                                focal * p_CO[:, 1] / p_CO[:, 2] + c_v])
    np.testing.assert_allclose(track.get_xydata(), expected, atol=1e-9)
    start, goal = expected[0], np.array([c_u, c_v])  # the goal looks at O along its axis
    direction = (goal - start) / np.linalg.norm(goal - start)
    off_line = (expected - start) @ np.array([-direction[1], direction[0]])
    assert np.linalg.norm(goal - start) > 20.0  # a track long enough to test
    assert np.max(np.abs(off_line)) < 0.01  # px; PBVS's is 41 px off its line from here
    assert "origin" in " ".join(text.get_text() for text in axis.get_legend().get_texts())


def test_a_law_without_an_image_point_of_its_own_shows_none(result):
    axis = plots.feature_tracks(result).axes[0]
    assert not [line for line in axis.get_lines() if "origin" in line.get_label()]


def test_a_condition_number_that_hardly_varies_is_drawn_as_the_constant_it_is():
    # The shortest-path law's L_ω is conditioned 1 to within 1e-7 on general motion: a log
    # axis would show one tick, 10⁰, and a bare linear one its rounding noise, "1e-8 + 1".
    axis = plots.condition_number(run_task("shortest-path", "general-motion", 30.0)).axes[0]
    values = axis.get_lines()[0].get_ydata()
    assert np.max(values) - np.min(values) < 1e-6 * np.max(values)
    assert axis.get_yscale() == "linear" and axis.get_ylim() == (0.0, 2.0 * np.max(values))
    axis.figure.canvas.draw()
    assert axis.yaxis.get_offset_text().get_text() == ""
    # IBVS's spans more than a decade under a large optical-axis rotation: a log axis.
    ibvs = run_task("ibvs", "optical-axis-rotation", 150.0)
    spread = plots.interaction_condition(ibvs)
    assert np.nanmax(spread) / np.nanmin(spread) >= plots.LOG_SPAN
    assert plots.condition_number(ibvs).axes[0].get_yscale() == "log"


def test_an_arm_run_with_dynamics_adds_its_joints_and_torques_against_their_limits(tmp_path):
    from drake_vs.config.scenario import Scenario
    from drake_vs.presentation import arm_plots
    from drake_vs.studies.arm import scaled_scene

    scene = scaled_scene(Scenario(), 0.3)
    result = run_task(
        "ibvs", "optical-axis-rotation", 90.0, arm={"model": "panda", "dynamics": True},
        target={"points_O": scene.target.points_O},
        X_OD={"translation": scene.goal_pose().translation().tolist()})
    paths = plots.write_plots(result, tmp_path)
    assert {"joint_positions", "joint_torques"} <= {p.stem for p in paths}
    figure = arm_plots.joint_positions(result)
    lower = np.radians([-166.0031, -101.0010, -166.0031, -176.0012, -166.0031, -1.0027,
                        -166.0031])
    upper = np.radians([166.0031, 101.0010, 166.0031, -3.9992, 166.0031, 215.0024,
                        166.0031])
    for j, line in enumerate(figure.axes[0].get_lines()[:7]):
        expected = (result.joint_positions[:, j] - lower[j]) / (upper[j] - lower[j])
        np.testing.assert_allclose(line.get_ydata(), expected, atol=1e-5)
    torques = arm_plots.joint_torques(result).axes[0].get_lines()
    applied = [line for line in torques if line.get_linestyle() == "-"]
    limits = [87.0] * 4 + [12.0] * 3
    for j, line in enumerate(applied[:7]):
        np.testing.assert_allclose(line.get_ydata(), result.joint_torques[:, j] / limits[j])
