"""Several laws in one set of plots (``drake-vs plot --method a,b``): the overlaid curves are
each run's distance, rotation and error from the goal, computed here from the logged poses."""

import numpy as np
import pytest
from pydrake.common.eigen_geometry import AngleAxis, Quaternion
from pydrake.math import RotationMatrix

from drake_vs import cli, run_task
from drake_vs.presentation.comparison_plots import comparison, law_folder
from drake_vs.presentation.style import law_colour

METHODS = ("pbvs", "shortest-path", "ibvs")


@pytest.fixture(scope="module")
def results():
    return [run_task(method, "general-motion", 40.0) for method in METHODS]


def test_one_track_panel_per_law_above_four_overlays(results):
    figure = comparison(results)
    tracks, overlays = figure.axes[:len(METHODS)], figure.axes[len(METHODS):]
    assert len(overlays) == 4
    assert [axis.get_title().split(":")[0] for axis in tracks] == [
        "PBVS", "shortest path (Kyrki et al.)", "IBVS"]
    for axis in overlays:  # each law's curve in its colour, in a line style of its own
        lines = axis.get_lines()[:len(METHODS)]
        assert [line.get_color() for line in lines] == [law_colour(m) for m in METHODS]
        assert len({line.get_linestyle() for line in lines}) == len(METHODS)


def test_the_overlays_are_each_runs_distance_and_rotation_from_the_goal(results):
    _, distance, rotation, side = comparison(results).axes[len(METHODS):]
    for k, result in enumerate(results):
        p_WD, R_WD = result.p_WD, result.scenario.goal_pose()  # X_WO is the identity
        np.testing.assert_allclose(distance.get_lines()[k].get_ydata(),
                                   np.linalg.norm(result.p_WC - p_WD, axis=1), atol=1e-12)
        angles = [np.degrees(AngleAxis((R_WD.rotation().inverse() @ RotationMatrix(
            Quaternion(q / np.linalg.norm(q)))).matrix()).angle()) for q in result.q_WC]
        np.testing.assert_allclose(rotation.get_lines()[k].get_ydata(), angles, atol=1e-6)
        # The side view: x and z of the camera centre in the goal frame, which is the
        # target's frame moved 1.5 m back along z (the standard goal is fronto-parallel).
        np.testing.assert_allclose(side.get_lines()[k].get_xdata(), result.p_WC[:, 0],
                                   atol=1e-12)
        np.testing.assert_allclose(side.get_lines()[k].get_ydata(), result.p_WC[:, 2] + 1.5,
                                   atol=1e-12)


def test_a_law_from_outside_gets_a_folder_name_without_its_colon():
    assert law_folder("package.module:Name") == "package.module_Name"
    assert law_folder("shortest-path") == "shortest-path"


def test_plot_of_two_laws_writes_their_comparison_and_each_ones_plots(tmp_path, capsys):
    out = tmp_path / "plots"
    assert cli.main(["plot", "--method", "pbvs,shortest-path", "--task", "general-motion",
                     "--amount", "40", "--out", str(out)]) == 0
    written = {path.relative_to(out).as_posix() for path in out.rglob("*.png")}
    assert {"comparison.png", "pbvs/overview.png", "shortest-path/overview.png",
            "shortest-path/feature_tracks.png"} <= written
    assert cli.main(["plot", "--method", "pbvs,pbvs", "--task", "general-motion",
                     "--amount", "40", "--out", str(tmp_path / "twice")]) == 2
    assert capsys.readouterr().err.splitlines()[-1] == (
        "drake-vs: error: plot: a law named twice in --method pbvs,pbvs")
    assert not (tmp_path / "twice").exists()
