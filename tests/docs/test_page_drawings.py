"""The pages' drawings (docs/_ext/page_drawings.py) agree with the set-up they claim to show,
computed here without them."""

import sys
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix

DOCS = Path(__file__).resolve().parents[2] / "docs"
sys.path.insert(0, str(DOCS / "_ext"))

import page_drawings  # noqa: E402

# The standard set-up (docs/setup.md): the target frame is the world, the goal camera is
# 1.5 m in front of it, looking along +z.
X_WD = RigidTransform([0.0, 0.0, -1.5])


def _general_motion(degrees: float) -> RigidTransform:
    """docs/tasks.md: X_WC(0) = X_WO R_y(a) X_WO⁻¹ X_WD R_z(a), with X_WO the identity."""
    a = np.radians(degrees)
    return (RigidTransform(RotationMatrix.MakeYRotation(a), np.zeros(3)) @ X_WD
            @ RigidTransform(RotationMatrix.MakeZRotation(a), np.zeros(3)))


def _segments(axis) -> list[tuple[np.ndarray, np.ndarray, str]]:
    """(start, end, colour) of every two-point line of a 3-D axis."""
    found = []
    for line in axis.get_lines():
        xyz = np.array(line.get_data_3d()).T
        if len(xyz) == 2:
            found.append((xyz[0], xyz[1], line.get_color()))
    return found


@pytest.mark.parametrize("name, X_WF", [("W", RigidTransform()), ("D", X_WD),
                                        ("C", _general_motion(40.0))])
def test_the_frames_drawing_draws_each_frames_axes(name: str, X_WF: RigidTransform):
    figure = page_drawings.frames_figure()
    segments = _segments(figure.axes[0])
    plt.close(figure)
    origin, R = X_WF.translation(), X_WF.rotation().matrix()
    for k, colour in enumerate(page_drawings.AXIS_COLOURS):
        tip = origin + page_drawings.AXIS_LENGTH_M * R[:, k]
        drawn = [(a, b) for a, b, c in segments if c == colour
                 and np.allclose(a, origin, atol=1e-12)]
        assert any(np.allclose(b, tip, atol=1e-12) for _, b in drawn), (name, "xyz"[k])


def test_the_frames_drawing_has_no_other_axis_triad():
    figure = page_drawings.frames_figure()
    coloured = [s for s in _segments(figure.axes[0]) if s[2] in page_drawings.AXIS_COLOURS]
    plt.close(figure)
    assert len(coloured) == 3 * 3  # W (= O), D and C


def test_an_optical_axis_rotation_turns_the_goal_image_the_other_way():
    # Turning the camera by +60° about its optical axis turns the image by -60° about the
    # principal point (512, 512).
    start, goal = page_drawings.task_start_images("optical-axis-rotation", 60.0)
    a = np.radians(-60.0)
    turn = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    np.testing.assert_allclose(start, (goal - 512.0) @ turn.T + 512.0, atol=1e-9)


def test_the_goal_image_is_the_standard_one():
    _, goal = page_drawings.task_start_images("general-motion", 60.0)
    corner = 800.0 * 0.25 / 1.5  # f × half the 0.5 m square / the goal distance
    np.testing.assert_allclose(goal[:4], 512.0 + corner * np.array(
        [[1, 1], [-1, 1], [-1, -1], [1, -1]]), atol=1e-9)
