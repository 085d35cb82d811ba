"""Plots of one run, from the logs it keeps, in the manner of Corke's Machine Vision Toolbox
(plot_p, plot_vel, plot_pose, plot_error, plot_jcond). Each returns its matplotlib Figure and
never shows it."""

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from drake_vs.geometry import rotations_from_quaternions
from drake_vs.loop.methods import law_info_of
from drake_vs.plant.projection import points_in_cameras, project_many
from drake_vs.plant.world import X_WO
from drake_vs.presentation.style import law_label, save_figure
from drake_vs.simulation import metrics
from drake_vs.simulation.simulate import RunResult

TWIST_LABELS = ["v_x", "v_y", "v_z", "ω_x", "ω_y", "ω_z"]
# Below this ratio of its largest to smallest value a positive curve is drawn on a linear
# axis: a log axis over less than a decade shows one tick, 10⁰, everywhere.
LOG_SPAN = 10.0
# Below this spread, relative to its largest value, a curve is drawn as the constant it is
# (on an axis from 0), not as its rounding noise blown up to the panel's height.
FLAT_SPAN = 1e-3


def _title(result: RunResult) -> str:
    s = result.scenario
    return f"{law_label(s.method)}, {s.task} {s.amount:g}: {result.metrics.termination}"


def origin_track(result: RunResult) -> tuple[np.ndarray, np.ndarray]:
    """The image of the target frame's origin O (pixels, n×2; NaN behind the camera) at each
    logged step, and at the goal (2,): the point that the shortest-path, hybrid and 2.5-D
    laws drive on a straight line (``LawInfo.image_point``)."""
    camera = result.scenario.camera
    p_WO = X_WO.translation()[None, :]
    p_CO = points_in_cameras(rotations_from_quaternions(result.q_WC), result.p_WC, p_WO)
    X_WD = X_WO @ result.scenario.goal_pose()
    p_DO = points_in_cameras(X_WD.rotation().matrix()[None], X_WD.translation()[None], p_WO)
    return project_many(camera, p_CO), project_many(camera, p_DO)[0]


def feature_tracks(result: RunResult, axis=None):
    """Image-plane tracks of every feature, with the image border, start (o) and goal (*);
    for a law that drives an image point of its own (``LawInfo.image_point``), its track."""
    figure, axis = _figure(axis)
    uv = result.image_points.reshape(len(result.t), -1, 2)
    for i in range(uv.shape[1]):
        axis.plot(uv[:, i, 0], uv[:, i, 1], linewidth=1.0, label=f"point {i}")
    (start,) = axis.plot(uv[0, :, 0], uv[0, :, 1], "ko", markersize=4, label="start")
    goal = result.s_star.reshape(-1, 2)
    (goal_marks,) = axis.plot(goal[:, 0], goal[:, 1], "k*", markersize=7, label="goal")
    handles = [start, goal_marks]
    info = law_info_of(result.scenario.method)
    if info is not None and info.image_point == "origin":
        track, at_goal = origin_track(result)
        (origin,) = axis.plot(track[:, 0], track[:, 1], "k--", linewidth=1.0,
                              label="image of the origin O (the law's own feature)")
        axis.plot([track[0, 0], at_goal[0]], [track[0, 1], at_goal[1]], "kx", markersize=6)
        handles.append(origin)
    axis.legend(handles=handles, fontsize=6, loc="best")
    width, height = result.scenario.camera.image_size_px
    axis.add_patch(plt.Rectangle((0, 0), width, height, fill=False, color="black"))
    u, v = uv[..., 0], uv[..., 1]
    axis.set_xlim(min(-20.0, np.nanmin(u) - 20), max(width + 20, np.nanmax(u) + 20))
    axis.set_ylim(max(height + 20, np.nanmax(v) + 20), min(-20.0, np.nanmin(v) - 20))
    axis.set_aspect("equal")
    axis.set_xlabel("u (px)")
    axis.set_ylabel("v (px)")
    axis.set_title("feature tracks", fontsize=9)
    return figure


def twist(result: RunResult, axes=None):
    """The commanded camera twist V_C against time: its linear part (m/s) above its angular
    part (rad/s), each on its own axis."""
    return _stacked(result.t, [(result.V_C[:, :3], TWIST_LABELS[:3], "v (m/s)"),
                               (result.V_C[:, 3:], TWIST_LABELS[3:], "ω (rad/s)")],
                    "camera twist V_C", axes)


def camera_pose(result: RunResult, axes=None):
    """The camera's pose relative to the goal against time: its position p_DC in the goal
    frame D (m) and its rotation θu(R_DC) (deg); both reach zero at the goal."""
    return _stacked(result.t, [
        (position_from_goal(result), [f"p_DC {name}" for name in "xyz"], "p_DC (m)"),
        (np.degrees(rotation_from_goal(result)), [f"θu {name}" for name in "xyz"],
         "θu(R_DC) (deg)")], "camera pose relative to the goal", axes)


def _stacked(t: np.ndarray, panels: list, title: str, axes=None):
    """Panels one above the other, sharing the time axis: each (values n×k, the k curves'
    labels, its y label)."""
    if axes is None:
        figure, axes = plt.subplots(len(panels), 1, figsize=(5, 5), layout="constrained",
                                    sharex=True)
    else:
        figure = axes[0].figure
    for axis, (values, labels, ylabel) in zip(axes, panels, strict=True):
        for k, label in enumerate(labels):
            axis.plot(t, values[:, k], label=label)
        axis.set_ylabel(ylabel)
        axis.legend(fontsize=6)
    axes[-1].set_xlabel("t (s)")
    axes[0].set_title(title, fontsize=9)
    return figure


def position_from_goal(result: RunResult) -> np.ndarray:
    """p_DC(t) (n×3, m): the camera's position in the goal frame D."""
    X_WD = X_WO @ result.scenario.goal_pose()
    return (result.p_WC - X_WD.translation()) @ X_WD.rotation().matrix()


def rotation_from_goal(result: RunResult) -> np.ndarray:
    """θu(R_DC(t)) (n×3, rad): the camera's rotation relative to the goal."""
    from drake_vs.geometry import theta_u

    R_WD = (X_WO @ result.scenario.goal_pose()).rotation().matrix()
    return np.array([theta_u(R_WD.T @ R) for R in rotations_from_quaternions(result.q_WC)])


def pixel_error(result: RunResult, axis=None):
    """The mean pixel error, on a log scale, with the convergence threshold."""
    figure, axis = _figure(axis)
    axis.semilogy(result.t, metrics.mean_pixel_error(result.image_points, result.s_star),
                  label="mean pixel error")
    axis.axhline(result.scenario.convergence_px, color="gray", linestyle="--",
                 label="convergence threshold")
    axis.set_xlabel("t (s)")
    axis.set_ylabel("mean pixel error (px)")
    axis.set_title("mean pixel error", fontsize=9)
    axis.legend(fontsize=6)
    return figure


def feature_errors(result: RunResult, axis=None):
    """Each feature's pixel error ‖s_i − s_i*‖ against time (ViSP's vpPlot of the error,
    Corke's plot_error), on a log scale, with the convergence threshold."""
    figure, axis = _figure(axis)
    errors = metrics.pixel_errors(result.image_points, result.s_star)
    for i in range(errors.shape[1]):
        axis.semilogy(result.t, errors[:, i], linewidth=1.0, label=f"point {i}")
    axis.axhline(result.scenario.convergence_px, color="gray", linestyle="--",
                 label="convergence threshold")
    axis.set_xlabel("t (s)")
    axis.set_ylabel("pixel error (px)")
    axis.set_title("each feature's error", fontsize=9)
    axis.legend(fontsize=6, ncol=2)
    return figure


def point_depths(result: RunResult) -> np.ndarray:
    """Z_i(t) (n×N, m): each target point's depth in the camera frame."""
    R_WC = rotations_from_quaternions(result.q_WC)
    p_WP = X_WO.multiply(result.scenario.target.p_OP.T).T
    return points_in_cameras(R_WC, result.p_WC, p_WP)[..., 2]


def depths(result: RunResult, axis=None):
    """Each target point's depth Z_i in the camera frame against time (Corke's plot_z), with
    the goal's depths dashed."""
    figure, axis = _figure(axis)
    Z = point_depths(result)
    X_WD = X_WO @ result.scenario.goal_pose()
    p_WP = X_WO.multiply(result.scenario.target.p_OP.T).T
    Z_goal = ((p_WP - X_WD.translation()) @ X_WD.rotation().matrix())[:, 2]
    for i in range(Z.shape[1]):
        (line,) = axis.plot(result.t, Z[:, i], linewidth=1.0, label=f"point {i}")
        axis.axhline(Z_goal[i], color=line.get_color(), linestyle="--", linewidth=0.6)
    axis.axhline(0.0, color="black", linewidth=0.6)  # the camera's plane
    axis.set_xlabel("t (s)")
    axis.set_ylabel("depth Z (m)")
    axis.set_title("depths of the points (goal dashed)", fontsize=9)
    axis.legend(fontsize=6, ncol=2)
    return figure


def interaction_condition(result: RunResult) -> np.ndarray | None:
    """The condition number of the law's interaction matrix at each logged step (true
    depths), or None for a law that declares none (PBVS; a law from outside the package
    whose ``law_info`` declares none, or that has no ``law_info``).

    The matrix is the law's ``LawInfo.interaction_matrix`` (drake_vs.registry): IBVS the
    stacked L of its depth mode, Deguchi L_ω, partitioned its four-axis L_xy, shortest-path
    and hybrid L_ωxy of the control point (the object origin), 2.5-D the translation block
    L_v of its reference point.
    """
    scenario = result.scenario
    method = scenario.method
    info = law_info_of(method)
    matrix_of = info.interaction_matrix if info is not None else None
    if matrix_of is None:
        return None
    R_WC = rotations_from_quaternions(result.q_WC)
    p_CP = points_in_cameras(R_WC, result.p_WC, X_WO.multiply(scenario.target.p_OP.T).T)
    p_CO = points_in_cameras(R_WC, result.p_WC, X_WO.translation()[None, :])[:, 0]
    values = []
    for k in range(len(result.t)):
        xy, Z = p_CP[k, :, :2] / p_CP[k, :, 2:], p_CP[k, :, 2]
        x, y = p_CO[k, :2] / p_CO[k, 2]
        matrix = matrix_of(scenario, xy, Z, x, y)
        values.append(np.linalg.cond(matrix) if np.all(np.isfinite(matrix)) else np.nan)
    return np.array(values)


def condition_number(result: RunResult, axis=None):
    """The condition number of the law's interaction matrix against time (see
    ``interaction_condition``); an empty panel saying so for a law without one."""
    figure, axis = _figure(axis)
    values = interaction_condition(result)
    if values is None:
        axis.text(0.5, 0.5, f"{law_label(result.scenario.method)}: no interaction matrix",
                  ha="center", va="center", transform=axis.transAxes)
    else:
        axis.plot(result.t, values, label="condition number")
        finite = values[np.isfinite(values)]
        if finite.size and finite.min() > 0 and finite.max() / finite.min() >= LOG_SPAN:
            axis.set_yscale("log")
        elif finite.size and finite.max() - finite.min() < FLAT_SPAN * finite.max():
            axis.set_ylim(0.0, 2.0 * finite.max())  # a constant, not its rounding noise
        if axis.get_yscale() == "linear":
            axis.ticklabel_format(axis="y", useOffset=False)  # values, not 1e-8 + 1
        axis.set_ylabel("cond(L)")
        axis.legend(fontsize=6)
    axis.set_xlabel("t (s)")
    axis.set_title("interaction matrix conditioning", fontsize=9)
    return figure


def overview(result: RunResult):
    """All the plots of one run in one figure."""
    figure = plt.figure(figsize=(14, 8), layout="constrained")
    grid = figure.add_gridspec(2, 4)
    feature_tracks(result, figure.add_subplot(grid[:, 0:2]))
    twist_grid = grid[0, 2].subgridspec(2, 1)
    twist(result, [figure.add_subplot(twist_grid[0]), figure.add_subplot(twist_grid[1])])
    pixel_error(result, figure.add_subplot(grid[0, 3]))
    pose_grid = grid[1, 2].subgridspec(2, 1)
    camera_pose(result, [figure.add_subplot(pose_grid[0]), figure.add_subplot(pose_grid[1])])
    condition_number(result, figure.add_subplot(grid[1, 3]))
    figure.suptitle(_title(result), fontsize=10)
    return figure


PLOTS = {"overview": overview, "feature_tracks": feature_tracks, "twist": twist,
         "camera_pose": camera_pose, "pixel_error": pixel_error,
         "feature_errors": feature_errors, "depths": depths,
         "condition_number": condition_number}


def _figure(axis):
    if axis is None:
        figure, axis = plt.subplots(figsize=(5, 4), layout="constrained")
        return figure, axis
    return axis.figure, axis


def write_plots(result: RunResult, folder: Path, *, view_times: list[float] | None = None
                ) -> list[Path]:
    """Every plot of the run as PNG and SVG in ``folder`` (atomic writes), on an arm its
    joints' (drake_vs.presentation.arm_plots), and for a rendered camera its views at
    ``view_times`` (drake_vs.presentation.camera_views); the paths."""
    from drake_vs.presentation.arm_plots import arm_plots
    from drake_vs.presentation.camera_views import camera_views

    paths = []
    for name, function in {**PLOTS, **arm_plots(result)}.items():
        paths += save_figure(function(result), Path(folder) / name, dpi=110)
    if result.scenario.sensor.rendered:
        paths += save_figure(camera_views(result, view_times), Path(folder) / "camera_views",
                             dpi=110)
    return paths
