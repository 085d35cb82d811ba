"""A 3-D replay of runs with Drake's Meshcat, saved as one self-contained HTML file (issue 7).

The target (its points and its plane's outline), and for each run a camera drawn as a
frustum with its axes, the path of its centre and the straight segment from its start to the
goal, animated along the logged trajectory. Several runs of one task sit side by side in one
file, each law in its own colour, with a legend. ``Meshcat.StaticHtml()`` inlines the viewer
and every command, so the file opens offline.
"""

import logging
from pathlib import Path

import numpy as np
from pydrake.common.eigen_geometry import Quaternion
from pydrake.geometry import Meshcat, MeshcatAnimation, Rgba, Sphere
from pydrake.math import RigidTransform, RotationMatrix

from drake_vs.diagram import X_WO
from drake_vs.files import write_text_atomically
from drake_vs.simulate import RunResult

COLOURS = {"pbvs": (0.12, 0.47, 0.71), "shortest-path": (0.84, 0.15, 0.16),
           "hybrid": (1.0, 0.5, 0.05), "deguchi": (0.17, 0.63, 0.17),
           "ibvs": (0.58, 0.4, 0.74), "2.5d": (0.55, 0.34, 0.29),
           "partitioned": (0.5, 0.5, 0.5)}
TARGET_COLOUR = (0.95, 0.85, 0.1)
FRAMES_PER_SECOND = 30


def _hex(rgb) -> str:
    return "#" + "".join(f"{round(255 * c):02x}" for c in rgb)


def frustum_segments(camera, depth: float = 0.15) -> tuple[np.ndarray, np.ndarray]:
    """(starts, ends) 3×8 of the camera's frustum edges in C, ``depth`` m deep."""
    width, height = camera.image_size_px
    c_u, c_v = camera.principal_point_px
    scale = depth / camera.focal_px
    corners = np.array([[(u - c_u) * scale, (v - c_v) * scale, depth]
                        for u, v in ((0, 0), (width, 0), (width, height), (0, height))])
    starts = np.vstack([np.zeros((4, 3)), corners]).T
    ends = np.vstack([corners, np.roll(corners, -1, axis=0)]).T
    return starts, ends


SPACING_M = 1.6


def side_by_side_offset(index: int, count: int) -> np.ndarray:
    """Where run ``index`` of ``count`` is drawn: spread along x, centred on the origin."""
    return np.array([(index - (count - 1) / 2) * SPACING_M, 0.0, 0.0])


def camera_path(result: RunResult) -> np.ndarray:
    """The camera centre's path, 3×n, as drawn: the logged p_WC."""
    return np.asarray(result.p_WC, dtype=float).T


def _poses_at(result: RunResult, times: np.ndarray) -> list[RigidTransform]:
    """X_WC at each time, interpolated between logged steps (position linearly, rotation by
    normalised linear interpolation of the unit quaternions, which is smooth at 30 frames/s)."""
    poses = []
    for time_s in times:
        k = int(np.clip(np.searchsorted(result.t, time_s), 1, len(result.t) - 1))
        t0, t1 = result.t[k - 1], result.t[k]
        s = 0.0 if t1 <= t0 else float(np.clip((time_s - t0) / (t1 - t0), 0.0, 1.0))
        p = (1 - s) * result.p_WC[k - 1] + s * result.p_WC[k]
        q0, q1 = result.q_WC[k - 1], result.q_WC[k]
        q = (1 - s) * q0 + s * (q1 if q0 @ q1 >= 0 else -q1)
        poses.append(RigidTransform(RotationMatrix(Quaternion(q / np.linalg.norm(q))), p))
    return poses


def _legend(results: list[RunResult]) -> str:
    items = "".join(
        f'<div><span style="display:inline-block;width:14px;height:14px;margin-right:6px;'
        f'background:{_hex(COLOURS.get(r.scenario.method, (0, 0, 0)))}"></span>'
        f"{r.scenario.method}: {r.metrics.termination}</div>" for r in results)
    task = results[0].scenario
    return (f'<div id="drake-vs-legend" style="position:fixed;top:10px;left:10px;'
            f"background:rgba(255,255,255,0.85);padding:8px;font:13px sans-serif;"
            f'z-index:10"><b>{task.task} {task.amount:g}</b>{items}'
            f'<div><span style="display:inline-block;width:14px;height:14px;margin-right:6px;'
            f'background:{_hex(TARGET_COLOUR)}"></span>target</div></div>')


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
        target = results[0].scenario.target
        p_WP = X_WO.multiply(target.p_OP.T).T
        plane = p_WP[target.plane_point_indices]
        animation = MeshcatAnimation(FRAMES_PER_SECOND)
        end = max(float(r.t[-1]) for r in results)
        times = np.arange(0.0, end + 0.5 / FRAMES_PER_SECOND, 1.0 / FRAMES_PER_SECOND)
        for index, result in enumerate(results):
            # Side by side: law i's whole scene is moved along x by its offset.
            method = result.scenario.method
            root = f"/laws/{index}_{method}"
            meshcat.SetTransform(root, RigidTransform(side_by_side_offset(index, len(results))))
            for i, point in enumerate(p_WP):
                meshcat.SetObject(f"{root}/target/point_{i}", Sphere(0.04),
                                  Rgba(*TARGET_COLOUR, 1.0))
                meshcat.SetTransform(f"{root}/target/point_{i}", RigidTransform(point))
            meshcat.SetLine(f"{root}/target/outline", np.vstack([plane, plane[:1]]).T, 4.0,
                            Rgba(*TARGET_COLOUR, 1.0))
            rgb = COLOURS.get(method, (0.0, 0.0, 0.0))
            meshcat.SetLine(f"{root}/path", camera_path(result), 6.0, Rgba(*rgb, 1.0))
            meshcat.SetLine(f"{root}/straight", np.column_stack([result.p_WC[0], result.p_WD]),
                            1.0, Rgba(*rgb, 0.4))
            starts, ends = frustum_segments(result.scenario.camera)
            meshcat.SetLineSegments(f"{root}/camera/frustum", starts, ends, 3.0,
                                    Rgba(*rgb, 1.0))
            for axis, axis_rgb in enumerate(((1, 0, 0), (0, 1, 0), (0, 0, 1))):
                tip = np.zeros((3, 1))
                tip[axis] = 0.1
                meshcat.SetLineSegments(f"{root}/camera/axes/{'xyz'[axis]}", np.zeros((3, 1)),
                                        tip, 3.0, Rgba(*axis_rgb, 1.0))
            for frame, X_WC in enumerate(_poses_at(result, times)):
                animation.SetTransform(frame, f"{root}/camera", X_WC)
        meshcat.SetAnimation(animation)
        # A view from the side of the goal, a little below the target's plane.
        meshcat.SetCameraPose([0.0, -2.2 - 1.6 * len(results), -0.9], [0.0, 0.0, -0.9])
        html = meshcat.StaticHtml()
    finally:
        del meshcat
    return html.replace("</body>", _legend(results) + "\n</body>", 1)


def write_replay(path: Path, results: list[RunResult]) -> Path:
    """Write the replay HTML atomically; the path."""
    write_text_atomically(Path(path), replay_html(results))
    return Path(path)
