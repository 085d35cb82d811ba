"""A 3-D replay of runs with Drake's Meshcat, saved as one self-contained HTML file.

The target (its points and its plane's outline), and for each run a camera drawn as a
frustum with its axes and, on the frustum's image plane, its view (the points it measured
and the goal image), the path of its centre and the straight segment from its start to the
goal, animated along the logged trajectory; beside the scene, a panel of each camera's view
(``replay_view``). The view opens framed on the scenes. Several runs of one task sit side by
side in one file, each law in its colour (``presentation.style``), with a legend. A run made
on an arm also shows the arm, animated along its logged joint trajectory (``replay_arm``).
``Meshcat.StaticHtml()`` inlines the viewer and every command, so the file opens offline.
"""

import html
import logging
import math
import re
from pathlib import Path

import numpy as np
from pydrake.common.eigen_geometry import Quaternion
from pydrake.geometry import Meshcat, MeshcatAnimation, Rgba, Sphere
from pydrake.math import RigidTransform, RotationMatrix

from drake_vs.config.camera import PinholeCamera
from drake_vs.files import write_text_atomically
from drake_vs.plant.world import X_WO
from drake_vs.presentation.replay_arm import arm_path, arm_shown, draw_arm
from drake_vs.presentation.replay_view import camera_view_panel, measured_at
from drake_vs.presentation.style import law_colour, law_name, law_rgb
from drake_vs.simulation.dense_output import step_of
from drake_vs.simulation.simulate import RunResult

TARGET_COLOUR = (0.95, 0.85, 0.1)
FRAMES_PER_SECOND = 30
SPACING_M = 1.6  # between the runs drawn side by side
# Meshcat's default view: a 75° vertical field of view; the width is assumed at least 4:3.
VIEW_HALF_ANGLE_RAD = math.radians(75.0 / 2)
VIEW_WIDTH_TO_HEIGHT = 4 / 3
VIEW_MARGIN = 1.15
# The view is never nearer than this to the front of what it frames, m; it frames what lies
# within this many goal distances of the target.
MIN_VIEW_DISTANCE_M = 1.0
FRAMED_RADIUS = 2.0
# How deep the camera's frustum is drawn, m: its far face is the camera's image plane, where
# the camera's view is drawn.
FRUSTUM_DEPTH_M = 0.15


def frustum_segments(camera: PinholeCamera, depth: float = FRUSTUM_DEPTH_M
                     ) -> tuple[np.ndarray, np.ndarray]:
    """(starts, ends) 3×8 of the camera's frustum edges in C, ``depth`` m deep."""
    width, height = camera.image_size_px
    c_u, c_v = camera.principal_point_px
    scale = depth / camera.focal_px
    corners = np.array([[(u - c_u) * scale, (v - c_v) * scale, depth]
                        for u, v in ((0, 0), (width, 0), (width, height), (0, height))])
    starts = np.vstack([np.zeros((4, 3)), corners]).T
    ends = np.vstack([corners, np.roll(corners, -1, axis=0)]).T
    return starts, ends


def side_by_side_offset(index: int, count: int) -> np.ndarray:
    """Where run ``index`` of ``count`` is drawn: spread along x, centred on the origin."""
    return np.array([(index - (count - 1) / 2) * SPACING_M, 0.0, 0.0])


def camera_path(result: RunResult) -> np.ndarray:
    """The camera centre's path, 3×n, as drawn: the logged p_WC."""
    return np.asarray(result.p_WC, dtype=float).T


def _bracket(t: np.ndarray, time_s: float) -> tuple[int, float]:
    """(k, s): ``time_s`` lies the fraction s of the way from logged step k - 1 to step k
    (s = 0 before the first step, 1 after the last)."""
    k = step_of(t, time_s)
    t0, t1 = t[k - 1], t[k]
    return k, 0.0 if t1 <= t0 else float(np.clip((time_s - t0) / (t1 - t0), 0.0, 1.0))


def _camera_poses_at(result: RunResult, times: np.ndarray) -> list[RigidTransform]:
    """X_WC at each time, interpolated between logged steps (position linearly, rotation by
    normalised linear interpolation of the unit quaternions, which is smooth at 30 frames/s)."""
    X_WC = []
    for time_s in times:
        k, s = _bracket(result.t, time_s)
        p_WC = (1 - s) * result.p_WC[k - 1] + s * result.p_WC[k]
        q0, q1 = result.q_WC[k - 1], result.q_WC[k]
        q_WC = (1 - s) * q0 + s * (q1 if q0 @ q1 >= 0 else -q1)
        X_WC.append(RigidTransform(RotationMatrix(Quaternion(q_WC / np.linalg.norm(q_WC))),
                                   p_WC))
    return X_WC


def joint_positions_at(result: RunResult, times: np.ndarray) -> np.ndarray:
    """q (len(times) × n) at each time, linearly interpolated between logged steps (the
    first row before the run's start, the last after its end)."""
    q = np.asarray(result.joint_positions, dtype=float)
    q_at = []
    for time_s in times:
        k, s = _bracket(result.t, time_s)
        q_at.append((1 - s) * q[k - 1] + s * q[k])
    return np.array(q_at).reshape(len(times), q.shape[1])


def view_for(points: np.ndarray, count: int) -> tuple[np.ndarray, np.ndarray]:
    """(camera, target) of the replay's view, looking along +y from in front of the runs,
    centred on the bounding box of ``points`` (k × 3, what is to be seen) and just far enough
    back that they fit in Meshcat's field of view, with a margin (at least
    MIN_VIEW_DISTANCE_M from the box's front; ``count`` runs are side by side)."""
    points = points[np.all(np.isfinite(points), axis=1)]  # a diverged run's last steps
    if not len(points):
        points = np.zeros((1, 3))
    low, high = np.min(points, axis=0), np.max(points, axis=0)
    centre, half = (low + high) / 2, (high - low) / 2
    tangent = math.tan(VIEW_HALF_ANGLE_RAD)
    distance = half[1] + VIEW_MARGIN * max(half[2] / tangent,
                                           half[0] / (tangent * VIEW_WIDTH_TO_HEIGHT))
    return centre - np.array([0.0, max(distance, half[1] + MIN_VIEW_DISTANCE_M), 0.0]), centre


def near_the_scene(points: np.ndarray, result: RunResult) -> np.ndarray:
    """The points within FRAMED_RADIUS goal distances of the target's origin: what the view
    frames (a run that diverged would otherwise shrink every scene to a dot)."""
    p_WO = X_WO.translation()
    radius = FRAMED_RADIUS * np.linalg.norm(result.p_WD - p_WO)
    return points[np.linalg.norm(points - p_WO, axis=1) <= radius]


def _draw_camera_view(meshcat: Meshcat, animation: MeshcatAnimation, root: str,
                      result: RunResult, times: np.ndarray) -> None:
    """The camera's view on its frustum's image plane: the goal image (fixed rings) and the
    points it measured (animated), FRUSTUM_DEPTH_M in front of its centre."""
    camera = result.scenario.camera

    def on_image_plane(uv: np.ndarray) -> np.ndarray:
        return FRUSTUM_DEPTH_M * np.append(camera.normalised(uv[None])[0], 1.0)

    for k, uv in enumerate(result.s_star.reshape(-1, 2)):
        meshcat.SetObject(f"{root}/camera/view/goal_{k}", Sphere(0.004), Rgba(0, 0.6, 0, 0.5))
        meshcat.SetTransform(f"{root}/camera/view/goal_{k}", RigidTransform(on_image_plane(uv)))
    measured = measured_at(result, times)
    for k in range(measured.shape[1]):
        meshcat.SetObject(f"{root}/camera/view/point_{k}", Sphere(0.003), Rgba(0.8, 0, 0, 1))
    for frame, points in enumerate(measured):
        for k, uv in enumerate(points):
            if np.all(np.isfinite(uv)):
                animation.SetTransform(frame, f"{root}/camera/view/point_{k}",
                                       RigidTransform(on_image_plane(uv)))


def _hex(rgb) -> str:
    return "#" + "".join(f"{round(255 * c):02x}" for c in rgb)


def _legend(results: list[RunResult]) -> str:
    swatch = "display:inline-block;width:14px;height:14px;margin-right:6px"
    items = "".join(
        f'<div><span style="{swatch};background:{law_colour(r.scenario.method)}"></span>'
        f"{html.escape(law_name(r.scenario.method))}"
        f"{' (arm)' if r.scenario.arm is not None else ''}: "
        f"{html.escape(r.metrics.termination)}</div>" for r in results)
    scenario = results[0].scenario
    return (f'<div id="drake-vs-legend" style="position:fixed;top:10px;left:10px;'
            f"background:rgba(255,255,255,0.85);padding:8px;font:13px sans-serif;"
            f'z-index:10"><b>{html.escape(scenario.task)} {scenario.amount:g}</b>{items}'
            f'<div><span style="{swatch};background:{_hex(TARGET_COLOUR)}"></span>target'
            "</div></div>")


def _draw_run(meshcat: Meshcat, animation: MeshcatAnimation, root: str, result: RunResult,
              times: np.ndarray) -> list[np.ndarray]:
    """One run under ``root``: the target, the camera's path and its straight segment to
    the goal, and the camera animated at ``times`` (carried by its arm if one is shown).
    Returns the points drawn (k × 3 arrays, in ``root``'s frame), for framing the view."""
    target = result.scenario.target
    p_WP = X_WO.multiply(target.p_OP.T).T
    corners = p_WP[target.plane_point_indices]
    for i, p_WPi in enumerate(p_WP):
        meshcat.SetObject(f"{root}/target/point_{i}", Sphere(0.04), Rgba(*TARGET_COLOUR, 1.0))
        meshcat.SetTransform(f"{root}/target/point_{i}", RigidTransform(p_WPi))
    meshcat.SetLine(f"{root}/target/outline", np.vstack([corners, corners[:1]]).T, 4.0,
                    Rgba(*TARGET_COLOUR, 1.0))
    rgb = law_rgb(result.scenario.method)
    meshcat.SetLine(f"{root}/path", camera_path(result), 6.0, Rgba(*rgb, 1.0))
    meshcat.SetLine(f"{root}/straight", np.column_stack([result.p_WC[0], result.p_WD]), 1.0,
                    Rgba(*rgb, 0.4))
    starts, ends = frustum_segments(result.scenario.camera)
    meshcat.SetLineSegments(f"{root}/camera/frustum", starts, ends, 3.0, Rgba(*rgb, 1.0))
    for axis, axis_rgb in enumerate(((1, 0, 0), (0, 1, 0), (0, 0, 1))):
        tip = np.zeros((3, 1))
        tip[axis] = 0.1
        meshcat.SetLineSegments(f"{root}/camera/axes/{'xyz'[axis]}", np.zeros((3, 1)), tip,
                                3.0, Rgba(*axis_rgb, 1.0))
    _draw_camera_view(meshcat, animation, root, result, times)
    drawn = [p_WP, result.p_WD[None, :], near_the_scene(result.p_WC, result)]
    if not arm_shown(result):
        for frame, X_WC in enumerate(_camera_poses_at(result, times)):
            animation.SetTransform(frame, f"{root}/camera", X_WC)
        return drawn
    drawing = draw_arm(meshcat, root, result, rgb)
    drawn.append(drawing.model.X_WB.translation()[None, :])
    for frame, q in enumerate(joint_positions_at(result, times)):
        X_WL = drawing.X_WL(q)
        for link in drawing.moving:
            animation.SetTransform(frame, arm_path(root, link), X_WL[link.index()])
            drawn.append(X_WL[link.index()].translation()[None, :])
        animation.SetTransform(frame, f"{root}/camera", drawing.model.X_WC(q))
    return drawn


def replay_html(results: list[RunResult]) -> str:
    """The self-contained HTML replay of one or more runs of the same task."""
    if not results:
        raise ValueError("replay: no runs to show")
    logger = logging.getLogger("drake")  # not Meshcat's "listening at" line every call
    previous = logger.level
    logger.setLevel(logging.WARNING)
    try:
        meshcat = Meshcat()
    finally:
        logger.setLevel(previous)
    try:
        meshcat.Delete()
        meshcat.SetProperty("/Grid", "visible", False)
        animation = MeshcatAnimation(FRAMES_PER_SECOND)
        end = max(float(r.t[-1]) for r in results)
        times = np.arange(0.0, end + 0.5 / FRAMES_PER_SECOND, 1.0 / FRAMES_PER_SECOND)
        drawn = []  # every point drawn, in W, to frame the view when an arm is shown
        for index, result in enumerate(results):
            # Side by side: run i's whole scene is moved along x by its offset.
            # (A law's name may hold any character: the path keeps only safe ones.)
            root = f"/laws/{index}_{re.sub(r'[^A-Za-z0-9_.-]', '_', result.scenario.method)}"
            offset = side_by_side_offset(index, len(results))
            meshcat.SetTransform(root, RigidTransform(offset))
            drawn += [points + offset
                      for points in _draw_run(meshcat, animation, root, result, times)]
        meshcat.SetAnimation(animation)
        # A view from the side of the goal that frames every scene (and arm) drawn.
        meshcat.SetCameraPose(*view_for(np.vstack(drawn), len(results)))
        page = meshcat.StaticHtml()
    finally:
        del meshcat
    overlay = _legend(results) + camera_view_panel(results, times, FRAMES_PER_SECOND)
    return page.replace("</body>", overlay + "\n</body>", 1)


def write_replay(path: Path, results: list[RunResult]) -> Path:
    """Write the replay HTML atomically; the path."""
    write_text_atomically(Path(path), replay_html(results), create_parents=False)
    return Path(path)
