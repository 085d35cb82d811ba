"""The five task generators (docs/tasks.md), checked by the geometry each task promises."""

import numpy as np
import pytest
from pydrake.math import RigidTransform

from drake_vs.config.tasks import TASKS, check_task, initial_pose

X_WD = RigidTransform([0.0, 0.0, -1.5])
X_WO = RigidTransform()


def pose(task, amount):
    return initial_pose(task, amount, X_WD=X_WD, X_WO=X_WO)


def angle_deg(R) -> float:
    return np.degrees(R.ToAngleAxis().angle())


@pytest.mark.parametrize("amount", [0.0, 30.0, 180.0])
def test_optical_axis_rotation_turns_about_the_axis_in_place(amount):
    X_WC = pose("optical-axis-rotation", amount)
    np.testing.assert_allclose(X_WC.translation(), X_WD.translation(), atol=1e-12)
    R_DC = X_WD.rotation().inverse() @ X_WC.rotation()
    assert angle_deg(R_DC) == pytest.approx(amount, abs=1e-9)
    np.testing.assert_allclose(R_DC.matrix()[:, 2], [0, 0, 1], atol=1e-12)


def test_optical_axis_translation_moves_toward_the_target():
    X_WC = pose("optical-axis-translation", 0.5)
    np.testing.assert_allclose(X_WC.translation(), [0, 0, -1.0], atol=1e-12)
    np.testing.assert_allclose(X_WC.rotation().matrix(), np.eye(3), atol=1e-12)


def test_y_axis_rotation_keeps_the_centre_and_turns_about_camera_y():
    X_WC = pose("y-axis-rotation", 20.0)
    np.testing.assert_allclose(X_WC.translation(), X_WD.translation(), atol=1e-12)
    np.testing.assert_allclose(X_WC.rotation().matrix()[:, 1], [0, 1, 0], atol=1e-12)
    assert angle_deg(X_WC.rotation()) == pytest.approx(20.0)


@pytest.mark.parametrize("task", ["feature-plane-rotation", "general-motion"])
def test_rotations_about_the_target_keep_distance_and_aim(task):
    X_WC = pose(task, 40.0)
    # Still 1.5 m from the object origin, which stays on the optical axis.
    p_CO = X_WC.inverse().translation()
    np.testing.assert_allclose(p_CO, [0, 0, 1.5], atol=1e-12)
    assert angle_deg(X_WC.rotation()) > 39.0


def test_general_motion_is_axis_rotation_then_plane_rotation():
    combined = pose("general-motion", 30.0)
    plane = pose("feature-plane-rotation", 30.0)
    axis = pose("optical-axis-rotation", 30.0)
    # general = plane ∘ (D⁻¹ axis): rotate about the optical axis first.
    expected = plane @ X_WD.inverse() @ axis
    np.testing.assert_allclose(combined.GetAsMatrix4(), expected.GetAsMatrix4(), atol=1e-12)


@pytest.mark.parametrize(
    ("task", "amount", "message"),
    [
        ("spin", 1.0, "unknown task"),
        ("y-axis-rotation", 90.0, "out of range"),
        ("optical-axis-rotation", 181.0, "out of range"),
        ("optical-axis-translation", 1.5, "out of range"),
        ("general-motion", float("nan"), "finite"),
        ("general-motion", float("inf"), "finite"),
    ],
)
def test_bad_task_or_amount(task, amount, message):
    with pytest.raises(ValueError, match=message):
        check_task(task, amount)


def test_default_sweeps_are_those_of_the_spec():
    assert TASKS["optical-axis-rotation"].sweep()[[0, -1]].tolist() == [0, 180]
    assert len(TASKS["optical-axis-translation"].sweep()) == 21
    assert TASKS["general-motion"].sweep()[-1] == 80
