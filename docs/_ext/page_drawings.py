"""Drawings that the pages show and no command writes, drawn from the code's own frames and
projection so that they cannot disagree with it: the frames of the standard set-up
(docs/conventions.md#frames), each task's start seen by the camera (docs/tasks.md) and stills
of a replay (docs/getting-started.md#one-replay, drawn as ``drake_vs.presentation.replay``
draws its scene)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

from drake_vs.config.scenario import Scenario
from drake_vs.config.tasks import TASKS, initial_pose
from drake_vs.plant.projection import points_in_camera, project
from drake_vs.plant.world import X_WO
from drake_vs.presentation.replay import FRUSTUM_DEPTH_M, frustum_segments
from drake_vs.presentation.replay_view import sample_at
from drake_vs.presentation.style import law_colour, law_label
from drake_vs.simulation.result import RunResult

AXIS_COLOURS = ("tab:red", "tab:green", "tab:blue")  # x, y, z
AXIS_LENGTH_M = 0.3
TARGET_COLOUR = "#d4a017"
# The start of the frames drawing: the tasks page's example, general motion 40°.
FRAMES_TASK, FRAMES_AMOUNT = "general-motion", 40.0
# One start per task for the tasks page: amounts that show what each task does.
TASK_AMOUNTS = {"optical-axis-rotation": 60.0, "optical-axis-translation": -1.0,
                "y-axis-rotation": 30.0, "feature-plane-rotation": 60.0,
                "general-motion": 60.0}


def standard_frames(task: str = FRAMES_TASK, amount: float = FRAMES_AMOUNT
                    ) -> dict[str, RigidTransform]:
    """X_W· of the frames the conventions page draws: W, O (X_WO), D (X_WO X_OD) and the
    camera C at the start of ``task`` by ``amount`` (drake_vs.config.tasks.initial_pose)."""
    X_WD = X_WO @ Scenario().goal_pose()
    return {"W": RigidTransform(), "O": X_WO, "D": X_WD,
            "C": initial_pose(task, amount, X_WD=X_WD, X_WO=X_WO)}


def _target_in_world() -> tuple[np.ndarray, np.ndarray]:
    """The standard target's points in W, and its plane's outline (closed)."""
    target = Scenario().target
    p_WP = X_WO.multiply(target.p_OP.T).T
    corners = p_WP[target.plane_point_indices]
    return p_WP, np.vstack([corners, corners[:1]])


def frames_figure():
    """W, O, D and C of ``standard_frames`` with their axes (x red, y green, z blue), the
    target's points and the frusta of D and C, in 3-D."""
    frames = standard_frames()
    figure = plt.figure(figsize=(7.5, 6.0), layout="constrained")
    axis = figure.add_subplot(projection="3d")
    p_WP, outline = _target_in_world()
    axis.scatter(*p_WP.T, color=TARGET_COLOUR, s=30, depthshade=False, label="target points")
    axis.plot(*outline.T, color=TARGET_COLOUR)
    for name in ("D", "C"):
        _frustum(axis, Scenario().camera, frames[name], 0.25, "0.55")
    offsets = {"W": (-0.12, -0.12, -0.05), "O": (0.05, 0.05, 0.1), "D": (0.05, -0.1, -0.1),
               "C": (0.05, -0.1, -0.1)}
    for name, X in frames.items():
        if name == "O":  # O = W in the standard set-up: its label shares W's triad
            continue
        origin, R = X.translation(), X.rotation().matrix()
        for k, colour in enumerate(AXIS_COLOURS):
            tip = origin + AXIS_LENGTH_M * R[:, k]
            axis.plot(*np.column_stack([origin, tip]), color=colour, linewidth=2.5,
                      label=f"{'xyz'[k]} axis" if name == "W" else None)
            axis.text(*(origin + 1.15 * AXIS_LENGTH_M * R[:, k]), "xyz"[k], color=colour,
                      fontsize=8)
        label = "W = O (target)" if name == "W" and X_WO.IsExactlyIdentity() else {
            "W": "W", "D": "D (goal)", "C": f"C ({FRAMES_TASK} {FRAMES_AMOUNT:g}°)"}[name]
        axis.text(*(origin + offsets[name]), label, fontsize=10, fontweight="bold")
    if not X_WO.IsExactlyIdentity():
        origin = X_WO.translation()
        axis.text(*(origin + offsets["O"]), "O (target)", fontsize=10, fontweight="bold")
    axis.set_xlabel("x_W (m)")
    axis.set_ylabel("y_W (m)")
    axis.set_zlabel("z_W (m)")
    _equal_limits(axis, np.vstack([p_WP, *[X.translation() for X in frames.values()]]))
    axis.view_init(elev=-150, azim=-60, vertical_axis="y")  # world y down, as in the image
    axis.legend(loc="upper left", fontsize=8)
    axis.set_title("The standard set-up's frames: the target O (= W), the goal camera D "
                   f"1.5 m in front of it\nand the camera C at the start of {FRAMES_TASK} "
                   f"{FRAMES_AMOUNT:g}° (frusta 0.25 m deep)", fontsize=10)
    return figure


def task_start_images(task: str, amount: float) -> tuple[np.ndarray, np.ndarray]:
    """(start, goal): the standard target's image (N × 2, px) from the camera at the start
    of ``task`` by ``amount`` and from the goal camera D."""
    scenario = Scenario()
    X_WD = X_WO @ scenario.goal_pose()
    X_WC = initial_pose(task, amount, X_WD=X_WD, X_WO=X_WO)
    p_WP = X_WO.multiply(scenario.target.p_OP.T).T
    return (project(scenario.camera, points_in_camera(X_WC.inverse(), p_WP)),
            project(scenario.camera, points_in_camera(X_WD.inverse(), p_WP)))


def _image_panel(axis, camera, start: np.ndarray, goal: np.ndarray, plane: list[int],
                 limit: float, start_label: str = "start image") -> None:
    """The image border, the target's image at the start (●, plane outlined) and at the
    goal (○), pixels with v down."""
    width, height = camera.image_size_px
    axis.add_patch(plt.Rectangle((0, 0), width, height, fill=False, color="0.3"))
    for points, style, name in ((goal, dict(marker="o", fillstyle="none", color="green"),
                                 "goal image"),
                                (start, dict(marker="o", color="tab:purple"), start_label)):
        closed = points[plane + plane[:1]]
        axis.plot(*closed.T, linestyle="-", linewidth=1, color=style["color"])
        axis.plot(*points.T, linestyle="none", markersize=6, label=name, **style)
    axis.set_xlim(width / 2 - limit, width / 2 + limit)
    axis.set_ylim(height / 2 + limit, height / 2 - limit)
    axis.set_aspect("equal")
    axis.set_xlabel("u (px)")
    axis.set_ylabel("v (px)")


def task_starts_figure():
    """One panel per task: the image of the target from the camera at the start of the
    task (at TASK_AMOUNTS) and at the goal, with the 1024 × 1024 image's border."""
    scenario = Scenario()
    figure, axes = plt.subplots(1, len(TASK_AMOUNTS), figsize=(3.3 * len(TASK_AMOUNTS), 3.9),
                                layout="constrained")
    plane = list(scenario.target.plane_point_indices)
    for axis, (task, amount) in zip(axes, TASK_AMOUNTS.items(), strict=True):
        start, goal = task_start_images(task, amount)
        _image_panel(axis, scenario.camera, start, goal, plane, limit=720)
        spec = TASKS[task]
        plane_kind = "infinite" if spec.infinite_image_plane else "finite"
        amount_text = f"{amount:g} m" if spec.unit == "m" else f"{amount:g}°"
        axis.set_title(f"{task}\n{amount_text.replace('-', '−')} ({plane_kind} image plane)",
                       fontsize=9)
    axes[0].legend(fontsize=7, loc="lower left")
    figure.suptitle("Each task's start: the target's image from the starting camera pose and "
                    "from the goal (the box: the 1024 × 1024 image)", fontsize=10)
    return figure


def _frustum(axis, camera, X_WC: RigidTransform, depth: float, colour: str) -> None:
    """The camera's frustum, ``depth`` deep, at X_WC (its edges as the replay draws them)."""
    starts, ends = frustum_segments(camera, depth=depth)
    for a, b in zip(X_WC.multiply(starts).T, X_WC.multiply(ends).T, strict=True):
        axis.plot(*np.column_stack([a, b]), color=colour, linewidth=0.8)


def _equal_limits(axis, points: np.ndarray, margin: float = 0.2) -> None:
    """Equal scales on a 3-D axis's three axes, framing ``points`` (k × 3)."""
    centre = (points.min(axis=0) + points.max(axis=0)) / 2
    half = (points.max(axis=0) - points.min(axis=0)).max() / 2 + margin
    for set_limits, c in zip((axis.set_xlim, axis.set_ylim, axis.set_zlim), centre,
                             strict=True):
        set_limits(c - half, c + half)
    axis.set_box_aspect((1, 1, 1))
    axis.tick_params(labelsize=7)


def _replay_scene(axis, result: RunResult, indices: np.ndarray) -> None:
    """One run's scene as the replay draws it: the target, the camera centre's path, the
    straight segment from its start to the goal, and its frustum at the logged ``indices``."""
    p_WP, outline = _target_in_world()
    axis.scatter(*p_WP.T, color=TARGET_COLOUR, s=20, depthshade=False)
    axis.plot(*outline.T, color=TARGET_COLOUR, label="target")
    colour = law_colour(result.scenario.method)
    axis.plot(*result.p_WC.T, color=colour, linewidth=2, label="camera centre's path")
    axis.plot(*np.column_stack([result.p_WC[0], result.p_WD]), color="0.4", linewidth=0.8,
              linestyle="--", label="straight segment to the goal")
    for i in indices:
        _frustum(axis, result.scenario.camera,
                 RigidTransform(RotationMatrix(result.R_WC[i]), result.p_WC[i]),
                 FRUSTUM_DEPTH_M, colour)
    _equal_limits(axis, np.vstack([p_WP, result.p_WC]), margin=0.1)
    axis.view_init(elev=-150, azim=-60, vertical_axis="y")
    axis.set_xlabel("x_W (m)")
    axis.set_ylabel("y_W (m)")
    axis.set_zlabel("z_W (m)")
    axis.legend(fontsize=7, loc="upper left")
    axis.set_title(f"{law_label(result.scenario.method)}: {result.metrics.termination} at "
                   f"t = {result.t[-1]:.2f} s", fontsize=9)


def replay_frames_figure(results: list[RunResult], times: list[float]):
    """Stills of ``drake-vs replay``: each run's scene in 3-D (the target, the camera's path,
    the straight segment to the goal and its frustum at ``times`` and at its end) beside
    the others, above its camera's view at those times (the measured points and the goal
    image, as the replay's panel shows them)."""
    columns = len(times) + 1
    figure = plt.figure(figsize=(2.9 * columns, 4.2 + 2.9 * len(results)),
                        layout="constrained")
    grid = figure.add_gridspec(1 + len(results), columns,
                               height_ratios=[4.2 / 2.9] + [1.0] * len(results))
    top = grid[0, :].subgridspec(1, len(results))
    plane = list(results[0].scenario.target.plane_point_indices)
    for row, result in enumerate(results):
        indices = sample_at(result, np.asarray([*times, result.t[-1]]))
        _replay_scene(figure.add_subplot(top[0, row], projection="3d"), result, indices)
        goal = result.s_star.reshape(-1, 2)
        for column, i in enumerate(indices):
            axis = figure.add_subplot(grid[1 + row, column])
            measured = result.measured_image_points[i].reshape(-1, 2)
            _image_panel(axis, result.scenario.camera, measured, goal, plane, limit=560,
                         start_label="measured")
            axis.set_title(f"{law_label(result.scenario.method)}, t = {result.t[i]:.2f} s",
                           fontsize=8)
            if column:
                axis.set_ylabel("")
    first = results[0].scenario
    figure.suptitle(f"{first.task} {first.amount:g}°, as drake-vs replay shows it: each "
                    "camera's frustum at the times of the views below it", fontsize=10)
    return figure
