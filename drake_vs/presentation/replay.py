"""A 3-D replay of runs with Drake's Meshcat, saved as one self-contained HTML file (issue 7).

The target (its points and its plane's outline), and for each run a camera drawn as a
frustum with its axes, the path of its centre and the straight segment from its start to the
goal, animated along the logged trajectory. Several runs of one task sit side by side in one
file, each law in its own colour, with a legend. ``Meshcat.StaticHtml()`` inlines the viewer
and every command, so the file opens offline.

A run made on an arm (issue 8, ``Scenario.arm``) also shows the arm, animated along its
logged joint trajectory: each body of the model is one Meshcat path, moved by its pose from
forward kinematics, carrying a grey cylinder to each child body's origin (a link) and, where
a joint turns it, a sphere in the run's colour at its origin (the joint); the base welded to
the world is a grey pedestal. The camera of such a run is drawn at the arm's camera frame,
the forward kinematics of the same joint positions, so the two coincide in every frame.
"""

import dataclasses as dc
import logging
import math
from pathlib import Path

import numpy as np
from pydrake.common.eigen_geometry import Quaternion
from pydrake.geometry import Cylinder, Meshcat, MeshcatAnimation, Rgba, Sphere
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.tree import RigidBody

from drake_vs.arm.model import ArmModel
from drake_vs.dense_output import step_of
from drake_vs.diagram import X_WO
from drake_vs.files import write_text_atomically
from drake_vs.simulate import RunResult

COLOURS = {"pbvs": (0.12, 0.47, 0.71), "shortest-path": (0.84, 0.15, 0.16),
           "hybrid": (1.0, 0.5, 0.05), "deguchi": (0.17, 0.63, 0.17),
           "ibvs": (0.58, 0.4, 0.74), "2.5d": (0.55, 0.34, 0.29),
           "partitioned": (0.5, 0.5, 0.5)}
TARGET_COLOUR = (0.95, 0.85, 0.1)
ARM_GREY = (0.62, 0.62, 0.62)
FRAMES_PER_SECOND = 30
# The arm's drawing, m: link cylinders, joint spheres, and the pedestal under the base frame.
LINK_RADIUS_M = 0.02
JOINT_RADIUS_M = 0.032
BASE_RADIUS_M = 0.08
BASE_HEIGHT_M = 0.06
# The logged camera pose and the arm's forward kinematics of the logged joints must agree.
ARM_CAMERA_TOLERANCE = 1e-6  # m and rad
# Meshcat's default view: a 75° vertical field of view; the width is assumed at least 4:3.
VIEW_HALF_ANGLE_RAD = math.radians(75.0 / 2)
VIEW_ASPECT = 4 / 3
VIEW_MARGIN = 1.15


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


def _bracket(t: np.ndarray, time_s: float) -> tuple[int, float]:
    """(k, s): ``time_s`` lies the fraction s of the way from logged step k - 1 to step k
    (s = 0 before the first step, 1 after the last)."""
    k = step_of(t, time_s)
    t0, t1 = t[k - 1], t[k]
    return k, 0.0 if t1 <= t0 else float(np.clip((time_s - t0) / (t1 - t0), 0.0, 1.0))


def _poses_at(result: RunResult, times: np.ndarray) -> list[RigidTransform]:
    """X_WC at each time, interpolated between logged steps (position linearly, rotation by
    normalised linear interpolation of the unit quaternions, which is smooth at 30 frames/s)."""
    poses = []
    for time_s in times:
        k, s = _bracket(result.t, time_s)
        p = (1 - s) * result.p_WC[k - 1] + s * result.p_WC[k]
        q0, q1 = result.q_WC[k - 1], result.q_WC[k]
        q = (1 - s) * q0 + s * (q1 if q0 @ q1 >= 0 else -q1)
        poses.append(RigidTransform(RotationMatrix(Quaternion(q / np.linalg.norm(q))), p))
    return poses


def joint_positions_at(result: RunResult, times: np.ndarray) -> np.ndarray:
    """q (len(times) × n) at each time, linearly interpolated between logged steps (the
    first row before the run's start, the last after its end)."""
    q = np.asarray(result.joint_positions, dtype=float)
    rows = []
    for time_s in times:
        k, s = _bracket(result.t, time_s)
        rows.append((1 - s) * q[k - 1] + s * q[k])
    return np.array(rows).reshape(len(times), q.shape[1])


def arm_shown(result: RunResult) -> bool:
    """Whether the replay draws the run's arm: a run on an arm with a finite joint
    trajectory (not one that could not start because the arm cannot reach its pose)."""
    q = result.joint_positions
    return (result.scenario.arm is not None and q is not None and len(q) > 0
            and bool(np.all(np.isfinite(q))))


@dc.dataclass
class _ArmDrawing:
    """The bodies of an arm model as the replay draws them."""

    model: ArmModel
    base: RigidBody  # welded to the world: drawn once, not animated
    moving: list[RigidBody]  # every other body: one animated Meshcat path each
    # (parent, child, turned by a joint) for each joint but the world-to-base weld.
    joints: list[tuple[RigidBody, RigidBody, bool]]

    @classmethod
    def of(cls, model: ArmModel) -> "_ArmDrawing":
        plant = model.plant
        world = plant.world_body().index()
        joints = [plant.get_joint(index) for index in plant.GetJointIndices()]
        base = next(j.child_body() for j in joints if j.parent_body().index() == world)
        inner = [(j.parent_body(), j.child_body(), j.num_positions() > 0)
                 for j in joints if j.parent_body().index() != world]
        return cls(model, base, [child for _, child, _ in inner], inner)

    def poses(self, q: np.ndarray) -> tuple[list[RigidTransform], RigidTransform]:
        """(X_WB of each moving body, X_WC of the camera frame) at joint positions q."""
        frames = self.model.X_WL_links(q)  # body-index order, the plant's world left out
        return ([frames[int(body.index()) - 1] for body in self.moving],
                self.model.X_WC(q))

    def X_WBase(self) -> RigidTransform:
        return self.model.X_WL_links(np.zeros(self.model.num_joints))[
            int(self.base.index()) - 1]


def _body_path(root: str, body: RigidBody) -> str:
    return f"{root}/arm/{body.name().replace('/', '_')}"


def _pose_error(X_WC: RigidTransform, p_WC: np.ndarray, q_WC: np.ndarray) -> float:
    """The larger of the position (m) and rotation (rad) differences of X_WC from a logged
    pose."""
    R = RotationMatrix(Quaternion(q_WC / np.linalg.norm(q_WC)))
    angle = X_WC.rotation().InvertAndCompose(R).ToAngleAxis().angle()
    return max(float(np.linalg.norm(X_WC.translation() - p_WC)), abs(float(angle)))


def _draw_arm(meshcat: Meshcat, root: str, result: RunResult, rgb) -> _ArmDrawing:
    """The arm's static geometry under ``root``/arm; checked against the logged camera."""
    drawing = _ArmDrawing.of(result.arm_model)
    for k, q in enumerate(result.joint_positions):
        error = _pose_error(drawing.model.X_WC(q), result.p_WC[k], result.q_WC[k])
        if not error <= ARM_CAMERA_TOLERANCE:
            raise ValueError(
                f"replay: the {result.scenario.method} run's arm does not carry its camera: "
                f"forward kinematics of the logged joint positions at t = {result.t[k]:.4g} s "
                f"is {error:.3g} from the logged camera pose (was the arm changed since the "
                "run?)")
    moving, _ = drawing.poses(result.joint_positions[0])
    X_W = {body.index(): X for body, X in zip(drawing.moving, moving, strict=True)}
    X_W[drawing.base.index()] = drawing.X_WBase()
    base_path = _body_path(root, drawing.base)
    meshcat.SetTransform(base_path, X_W[drawing.base.index()])
    meshcat.SetObject(f"{base_path}/pedestal", Cylinder(BASE_RADIUS_M, BASE_HEIGHT_M),
                      Rgba(*ARM_GREY, 1.0))
    meshcat.SetTransform(f"{base_path}/pedestal",
                         RigidTransform([0.0, 0.0, -BASE_HEIGHT_M / 2]))
    grey, colour = Rgba(*ARM_GREY, 1.0), Rgba(*rgb, 1.0)
    for parent, child, turned in drawing.joints:
        # The child's origin in the parent: fixed, as each joint's origin is in its parent.
        p_PC = X_W[parent.index()].InvertAndCompose(X_W[child.index()]).translation()
        length = float(np.linalg.norm(p_PC))
        if length > 1e-9:
            link = f"{_body_path(root, parent)}/link_to_{child.name().replace('/', '_')}"
            meshcat.SetObject(link, Cylinder(LINK_RADIUS_M, length), grey)
            meshcat.SetTransform(link, RigidTransform(RotationMatrix.MakeFromOneVector(p_PC, 2),
                                                      p_PC / 2))
        if turned:
            meshcat.SetObject(f"{_body_path(root, child)}/joint", Sphere(JOINT_RADIUS_M),
                              colour)
    return drawing


def view_for(points: np.ndarray | None, count: int) -> tuple[np.ndarray, np.ndarray]:
    """(camera, target) of the replay's view, looking along +y from in front of the runs.

    Without ``points`` (no arm shown) the fixed view of the free cameras; with them (k × 3,
    everything drawn), centred on their bounding box and far enough back that it fits in
    Meshcat's field of view, never nearer than that fixed view.
    """
    fixed = 2.2 + 1.6 * count
    if points is None:
        return np.array([0.0, -fixed, -0.9]), np.array([0.0, 0.0, -0.9])
    points = points[np.all(np.isfinite(points), axis=1)]  # a diverged run's last steps
    low, high = np.min(points, axis=0), np.max(points, axis=0)
    centre, half = (low + high) / 2, (high - low) / 2
    tangent = math.tan(VIEW_HALF_ANGLE_RAD)
    distance = half[1] + VIEW_MARGIN * max(half[2] / tangent,
                                           half[0] / (tangent * VIEW_ASPECT))
    return centre - np.array([0.0, max(distance, fixed), 0.0]), centre


def _legend(results: list[RunResult]) -> str:
    items = "".join(
        f'<div><span style="display:inline-block;width:14px;height:14px;margin-right:6px;'
        f'background:{_hex(COLOURS.get(r.scenario.method, (0, 0, 0)))}"></span>'
        f"{r.scenario.method}{' (arm)' if r.scenario.arm is not None else ''}: "
        f"{r.metrics.termination}</div>" for r in results)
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
        drawn = []  # with an arm: every point drawn, for the view
        for index, result in enumerate(results):
            # Side by side: law i's whole scene is moved along x by its offset.
            method = result.scenario.method
            root = f"/laws/{index}_{method}"
            offset = side_by_side_offset(index, len(results))
            meshcat.SetTransform(root, RigidTransform(offset))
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
            drawn += [p_WP + offset, result.p_WC + offset]
            if not arm_shown(result):
                for frame, X_WC in enumerate(_poses_at(result, times)):
                    animation.SetTransform(frame, f"{root}/camera", X_WC)
                continue
            drawing = _draw_arm(meshcat, root, result, rgb)
            drawn.append(drawing.X_WBase().translation()[None, :] + offset)
            paths = [_body_path(root, body) for body in drawing.moving]
            for frame, q in enumerate(joint_positions_at(result, times)):
                poses, X_WC = drawing.poses(q)
                for path, X_WB in zip(paths, poses, strict=True):
                    animation.SetTransform(frame, path, X_WB)
                    drawn.append(X_WB.translation()[None, :] + offset)
                animation.SetTransform(frame, f"{root}/camera", X_WC)
        meshcat.SetAnimation(animation)
        # A view from the side of the goal, a little below the target's plane; with an arm,
        # one that frames the arms too.
        shown = any(arm_shown(r) for r in results)
        meshcat.SetCameraPose(*view_for(np.vstack(drawn) if shown else None, len(results)))
        html = meshcat.StaticHtml()
    finally:
        del meshcat
    return html.replace("</body>", _legend(results) + "\n</body>", 1)


def write_replay(path: Path, results: list[RunResult]) -> Path:
    """Write the replay HTML atomically; the path."""
    write_text_atomically(Path(path), replay_html(results))
    return Path(path)
