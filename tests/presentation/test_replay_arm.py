"""The Meshcat replay of a run on an arm: the links follow the logged joints, checked
against an independent Denavit-Hartenberg model of the PUMA 560 (Corke and
Armstrong-Helouvry 1994); the camera is the arm's; the view frames the arms."""

import dataclasses as dc
import math
import re

import numpy as np
import pytest
from support.meshcat_html import commands

from drake_vs import run_task
from drake_vs.cli import main
from drake_vs.presentation.replay import (
    FRUSTUM_DEPTH_M,
    VIEW_HALF_ANGLE_RAD,
    VIEW_WIDTH_TO_HEIGHT,
    replay_html,
    side_by_side_offset,
    view_for,
)
from drake_vs.presentation.replay_arm import JOINT_RADIUS_M
from drake_vs.presentation.style import law_rgb

# The published standard DH parameters of the PUMA 560 (Corke and Armstrong-Helouvry, 1994):
# frame i = frame (i-1) · Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i); link_i is frame (i-1) · Rz(q_i).
DH_D = [0.0, 0.0, 0.15005, 0.4318, 0.0, 0.0]
DH_A = [0.0, 0.4318, 0.0203, 0.0, 0.0, 0.0]
DH_ALPHA = [math.pi / 2, 0.0, -math.pi / 2, math.pi / 2, -math.pi / 2, 0.0]
LINKS = [f"link{i}" for i in range(1, 7)]
ARM_ROOT = "/laws/0_pbvs"
FREE_ROOT = "/laws/1_ibvs"


def _rz(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def _rx(angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def _translation(x, y, z):
    T = np.eye(4)
    T[:3, 3] = x, y, z
    return T


def dh_poses(X_WB: np.ndarray, q: np.ndarray) -> list[np.ndarray]:
    """4×4 poses of link1 … link6 and of the flange (DH frame 6), base at X_WB."""
    poses, T = [], X_WB
    for i in range(6):
        poses.append(T @ _rz(q[i]))
        T = poses[-1] @ _translation(0, 0, DH_D[i]) @ _translation(DH_A[i], 0, 0) @ _rx(
            DH_ALPHA[i])
    return [*poses, T]


def dh_base(scenario) -> np.ndarray:
    """The base pose the arm's set-up must find: the goal configuration puts the camera
    (at X_FC on the flange) exactly at the goal pose (the target frame is the world)."""
    X_FC = scenario.arm.X_FC.GetDeterministicValue().GetAsMatrix4()
    q_goal = np.radians(scenario.arm.resolved_goal_deg())
    X_BC = dh_poses(np.eye(4), q_goal)[-1] @ X_FC
    return scenario.goal_pose().GetAsMatrix4() @ np.linalg.inv(X_BC)


def _matrix(position, xyzw) -> np.ndarray:
    x, y, z, w = xyzw
    T = np.eye(4)
    T[:3, :3] = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                 [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                 [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    T[:3, 3] = position
    return T


def animated_poses(found: list[dict]) -> dict[str, dict[int, np.ndarray]]:
    """Each animated path's 4×4 pose at each frame, from the set_animation command."""
    animation = next(c for c in found if c["type"] == "set_animation")
    poses = {}
    for entry in animation["animations"]:
        tracks = {t["name"]: {k["time"]: k["value"] for k in t["keys"]}
                  for t in entry["clip"]["tracks"]}
        poses[entry["path"]] = {frame: _matrix(tracks[".position"][frame], xyzw)
                                for frame, xyzw in tracks[".quaternion"].items()}
    return poses


def static_transforms(found: list[dict]) -> dict[str, np.ndarray]:
    return {c["path"]: np.array(c["matrix"]).reshape(4, 4).T
            for c in found if c["type"] == "set_transform"}


def objects(found: list[dict]) -> dict[str, dict]:
    return {c["path"]: c["object"] for c in found if c["type"] == "set_object"}


def _uuid_free(command: dict) -> str:
    return re.sub(r"[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{12}", "",
                  repr(command))


@pytest.fixture(scope="module")
def arm_runs():
    """A run on the arm and a free-camera run of the same task, side by side."""
    return [run_task("pbvs", "optical-axis-rotation", 120.0, arm={}),
            run_task("ibvs", "optical-axis-rotation", 120.0)]


@pytest.fixture(scope="module")
def arm_commands(arm_runs):
    return commands(replay_html(arm_runs))


def test_arm_links_follow_the_logged_joints(arm_commands, arm_runs):
    arm = arm_runs[0]
    assert arm.metrics.termination == "converged" and len(arm.t) > 10
    poses = animated_poses(arm_commands)
    X_WB = dh_base(arm.scenario)
    np.testing.assert_allclose(static_transforms(arm_commands)[f"{ARM_ROOT}/arm/base_link"],
                               X_WB, atol=1e-9)
    frames = sorted(poses[f"{ARM_ROOT}/arm/link1"])
    assert frames == list(range(len(frames)))
    assert len(frames) == math.floor(arm.t[-1] * 30 + 0.5) + 1  # 30 frames/s to the end
    between = 0
    for frame in frames:
        time_s = frame / 30
        between += not np.any(np.isclose(arm.t, time_s))
        # Linear interpolation of the logged joint positions, held after the run's end.
        q = np.array([np.interp(time_s, arm.t, arm.joint_positions[:, j]) for j in range(6)])
        expected = dh_poses(X_WB, q)
        for name, X in zip([*LINKS, "flange"], expected, strict=True):
            np.testing.assert_allclose(poses[f"{ARM_ROOT}/arm/{name}"][frame], X, atol=1e-9,
                                       err_msg=f"{name} at frame {frame}")
        # The camera drawn is the arm's camera frame: the flange · X_FC.
        X_FC = arm.scenario.arm.X_FC.GetDeterministicValue().GetAsMatrix4()
        np.testing.assert_allclose(poses[f"{ARM_ROOT}/camera"][frame], expected[-1] @ X_FC,
                                   atol=1e-9, err_msg=f"camera at frame {frame}")
    assert between > len(frames) // 2  # most frames fall between logged steps
    # Only the moving bodies and the cameras are animated
    # (and, on each camera's image plane, the points it measured).
    views = {f"{root}/camera/view/point_{k}" for root in (ARM_ROOT, FREE_ROOT)
             for k in range(len(arm.scenario.target.points_O))}
    assert set(poses) == ({f"{ARM_ROOT}/arm/{name}" for name in [*LINKS, "flange"]}
                          | {f"{ARM_ROOT}/camera", f"{FREE_ROOT}/camera"} | views)


def test_arm_camera_is_the_logged_camera(arm_commands, arm_runs):
    arm = arm_runs[0]
    camera = animated_poses(arm_commands)[f"{ARM_ROOT}/camera"]
    for frame, k in ((0, 0), (max(camera), -1)):
        np.testing.assert_allclose(camera[frame][:3, 3], arm.p_WC[k], atol=1e-9)
        w, x, y, z = arm.q_WC[k]
        np.testing.assert_allclose(camera[frame][:3, :3], _matrix([0, 0, 0], [x, y, z, w])[:3, :3],
                                   atol=1e-9)


def test_arm_geometry_is_fixed_in_each_link(arm_commands, arm_runs):
    found = objects(arm_commands)
    transforms = static_transforms(arm_commands)
    links = {path: obj for path, obj in found.items() if "/link_to_" in path}
    # A cylinder from each link's origin to its child's, there (a_i, 0, d_i) (DH), for the
    # three links whose child is not at their origin.
    expected = {"link2": (DH_A[1], 0, DH_D[1]), "link3": (DH_A[2], 0, DH_D[2]),
                "link4": (DH_A[3], 0, DH_D[3])}
    assert sorted(links) == [f"{ARM_ROOT}/arm/link{i}/link_to_link{i + 1}" for i in (2, 3, 4)]
    for name, p_child in expected.items():
        path = f"{ARM_ROOT}/arm/{name}/link_to_link{int(name[-1]) + 1}"
        (geometry,) = links[path]["geometries"]
        assert geometry["type"] == "CylinderGeometry"
        height = geometry["height"]
        np.testing.assert_allclose(height, np.linalg.norm(p_child), rtol=1e-12)
        # Meshcat's cylinder runs along its y; Drake's along z, turned onto y by the object.
        X_LG = transforms[path] @ np.array(links[path]["object"]["matrix"]).reshape(4, 4).T
        ends = X_LG @ np.array([[0, -height / 2, 0, 1], [0, height / 2, 0, 1]]).T
        np.testing.assert_allclose(sorted(ends[:3].T.tolist(), key=np.linalg.norm),
                                   [[0, 0, 0], list(p_child)], atol=1e-12)
    joints = {path for path in found if path.endswith("/joint")}
    assert joints == {f"{ARM_ROOT}/arm/{name}/joint" for name in LINKS}
    for path in joints:
        assert found[path]["geometries"][0]["radius"] == JOINT_RADIUS_M
        colour = found[path]["materials"][0]["color"]
        rgb = [(colour >> shift & 0xFF) / 255 for shift in (16, 8, 0)]
        np.testing.assert_allclose(rgb, law_rgb("pbvs"), atol=1e-12)  # in the run's colour
    assert f"{ARM_ROOT}/arm/base_link/pedestal" in found
    assert not [path for path in found if path.startswith(f"{FREE_ROOT}/arm")]


def _camera_view(found: list[dict]) -> tuple[np.ndarray, np.ndarray]:
    """(camera, target) of the view in Drake's world (Meshcat's viewer is y-up)."""
    position = next(c["value"] for c in found if c["type"] == "set_property"
                    and c["path"] == "/Cameras/default/rotated/<object>"
                    and c["property"] == "position")
    target = next(c["value"] for c in found if c["type"] == "set_target")

    def drake(v):
        return np.array([v[0], -v[2], v[1]])
    return drake(position), drake(target)


def _in_view(camera, target, points) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Each point's depth and its horizontal and vertical place in a 75° (vertical) by 4:3
    view from camera towards target, as fractions of the half-width and half-height."""
    forward = (target - camera) / np.linalg.norm(target - camera)
    right = np.cross(forward, [0, 0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    relative = points - camera
    depth = relative @ forward
    tangent = math.tan(VIEW_HALF_ANGLE_RAD)
    return (depth, (relative @ right) / (tangent * VIEW_WIDTH_TO_HEIGHT * depth),
            (relative @ up) / (tangent * depth))


def _outside_view(camera, target, points) -> np.ndarray:
    """The points outside a 75° (vertical) by 4:3 view from camera towards target."""
    depth, horizontal, vertical = _in_view(camera, target, points)
    inside = (depth > 0) & (np.abs(horizontal) < 1) & (np.abs(vertical) < 1)
    return points[~inside]


def test_view_frames_the_arms(arm_commands, arm_runs):
    camera, target = _camera_view(arm_commands)
    arm = arm_runs[0]
    offset = np.array([-0.8, 0.0, 0.0])  # the first of two runs side by side
    X_WB = dh_base(arm.scenario)
    points = [X_WB[:3, 3]]
    for q in arm.joint_positions:
        points += [X[:3, 3] for X in dh_poses(X_WB, q)]
    assert not len(_outside_view(camera, target, np.array(points) + offset))
    # Far-away things are framed too.
    far = np.array([[0.0, 0.0, 0.0], [0.0, 0.5, -6.0], [3.0, -1.0, 2.0], [-4.0, 2.0, 0.5]])
    assert not len(_outside_view(*view_for(far, 2), far))


def test_free_run_beside_an_arm_is_drawn_as_before(arm_commands, arm_runs):
    free_pbvs = run_task("pbvs", "optical-axis-rotation", 120.0)
    reference = commands(replay_html([free_pbvs, arm_runs[1]]))

    def of_free_run(found):
        drawn = [_uuid_free(c) for c in found if str(c.get("path", "")).startswith(FREE_ROOT)]
        animation = next(c for c in found if c["type"] == "set_animation")
        return drawn, [a for a in animation["animations"] if a["path"].startswith(FREE_ROOT)]
    assert of_free_run(arm_commands) == of_free_run(reference)


def test_arm_that_does_not_carry_the_logged_camera_is_refused(arm_runs):
    arm = arm_runs[0]
    # The logged camera 2 cm off the arm's camera frame at every step, then at one step only.
    shifted = arm.p_WC + np.array([0.02, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"forward kinematics .* at t = 0 s is 0\.02 from"):
        replay_html([dc.replace(arm, p_WC=shifted)])
    one_step = arm.p_WC.copy()
    one_step[-1, 2] += 1e-5
    with pytest.raises(ValueError, match=re.escape(f"at t = {arm.t[-1]:.4g} s is 1e-05 from")):
        replay_html([dc.replace(arm, p_WC=one_step)])


def test_arm_that_could_not_start_shows_the_camera_only():
    stuck = run_task("pbvs", "general-motion", 50.0, arm={})
    assert stuck.metrics.termination == "unreachable"
    found = commands(replay_html([stuck]))
    assert not [c for c in found if "/arm" in str(c.get("path", ""))]
    camera = animated_poses(found)["/laws/0_pbvs/camera"]
    np.testing.assert_allclose(camera[0][:3, 3], stuck.p_WC[0], atol=1e-9)


def test_replay_command_takes_an_arm(tmp_path, capsys):
    page = tmp_path / "arm.html"
    assert main(["replay", "--method", "pbvs", "--task", "optical-axis-rotation",
                 "--amount", "120", "--html", str(page), "--set", "{arm: {}}"]) == 0
    assert capsys.readouterr().out.strip() == str(page)
    text = page.read_text()
    assert "PBVS (arm): converged" in text
    poses = animated_poses(commands(text))
    assert {f"{ARM_ROOT}/arm/{name}" for name in LINKS} <= set(poses)
    # A bad arm is refused in one line, and nothing is written.
    assert main(["replay", "--method", "pbvs", "--task", "optical-axis-rotation", "--amount",
                 "120", "--html", str(tmp_path / "bad.html"), "--set",
                 "{arm: {mapping: x}}"]) == 2
    assert capsys.readouterr().err.strip() == (
        "drake-vs: error: unknown arm.mapping 'x'; choose one of: dls, dik")
    assert not (tmp_path / "bad.html").exists()


def _filled(camera, target, points) -> float:
    """How much of the view's height or width (the larger share) the points span."""
    _, horizontal, vertical = _in_view(camera, target, points)
    return max(np.ptp(horizontal), np.ptp(vertical)) / 2


def test_side_by_side_free_runs_open_framed_on_their_scenes():
    runs = [run_task(method, "general-motion", 30.0) for method in ("pbvs", "shortest-path",
                                                                     "ibvs")]
    camera, target = _camera_view(commands(replay_html(runs)))
    scenes = np.vstack([np.vstack([run.p_WC, run.scenario.target.p_OP])
                        + side_by_side_offset(i, len(runs)) for i, run in enumerate(runs)])
    assert not len(_outside_view(camera, target, scenes))
    # The scenes fill most of the view, not a strip in its middle (with the fixed view of
    # before, 7 m back, they spanned under a third of its width).
    assert _filled(camera, target, scenes) > 0.6


def test_the_camera_view_rides_on_the_frustums_image_plane():
    run = run_task("pbvs", "general-motion", 30.0, sensor={"frame_period_s": 0.1})
    found = commands(replay_html([run]))
    poses = animated_poses(found)
    camera = run.scenario.camera
    point = next(path for path in poses if path.endswith("/camera/view/point_0"))
    checked = 0
    for frame, X_CP in poses[point].items():
        time_s = frame / 30
        if np.any(np.isclose(run.t, time_s, rtol=0.0, atol=1e-6)):
            continue  # at a logged step's end the measurement changes: either is right
        checked += 1
        i = int(np.searchsorted(run.t, time_s)) - 1  # the last logged sample before
        expected = camera.normalised(run.measured_image_points[i, :2][None])[0]
        assert X_CP[:3, 3] / X_CP[2, 3] == pytest.approx([*expected, 1.0], abs=1e-9)
        assert X_CP[2, 3] == pytest.approx(FRUSTUM_DEPTH_M)
    assert checked > len(poses[point]) // 2


def test_the_replay_draws_the_panda_where_its_dh_table_puts_its_links():
    from support.panda_dh import link_poses

    from drake_vs.config.scenario import Scenario
    from drake_vs.studies.arm import scaled_scene

    scene = scaled_scene(Scenario(), 0.3)
    run = run_task("shortest-path", "general-motion", 40.0, arm={"model": "panda"},
                   target={"points_O": scene.target.points_O},
                   X_OD={"translation": scene.goal_pose().translation().tolist()})
    found = commands(replay_html([run]))
    root = "/laws/0_shortest-path/arm"
    X_WB = static_transforms(found)[f"{root}/base_link"]
    # The base the set-up must find: the goal configuration puts the camera at the goal.
    X_FC = run.scenario.arm.X_FC.GetDeterministicValue().GetAsMatrix4()
    X_BC = link_poses(np.eye(4), np.radians(run.scenario.arm.resolved_goal_deg()))[-1] @ X_FC
    np.testing.assert_allclose(
        X_WB, run.scenario.goal_pose().GetAsMatrix4() @ np.linalg.inv(X_BC), atol=1e-9)
    poses = animated_poses(found)
    names = [*(f"link{i}" for i in range(1, 8)), "flange"]
    for frame in (0, 15, 45):
        q = np.array([np.interp(frame / 30, run.t, run.joint_positions[:, j])
                      for j in range(7)])
        for name, X in zip(names, link_poses(X_WB, q), strict=True):
            np.testing.assert_allclose(poses[f"{root}/{name}"][frame], X, atol=1e-9,
                                       err_msg=f"{name} at frame {frame}")
