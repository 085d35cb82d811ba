"""PBVS (docs/laws/pbvs.md) at random poses, against an independent evaluation."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from support.poses import random_camera_pose

from drake_vs.control import PbvsController, pbvs_velocity

X_OD = RigidTransform([0.0, 0.0, -1.5])


def expected_twist(X_WC: RigidTransform, gain: float) -> np.ndarray:
    # X_CD = X_CO X_OD with W = O, from 4×4 matrices; θu from Drake's angle–axis.
    X_CD = np.linalg.inv(X_WC.GetAsMatrix4()) @ X_OD.GetAsMatrix4()
    angle_axis = RotationMatrix(X_CD[:3, :3]).ToAngleAxis()
    return gain * np.concatenate([X_CD[:3, 3], angle_axis.angle() * angle_axis.axis()])


def test_pbvs_controller_at_random_poses(rng):
    controller = PbvsController(X_OD=X_OD, gain=0.7)
    context = controller.CreateDefaultContext()
    for _ in range(50):
        X_WC = random_camera_pose(rng)
        controller.GetInputPort("X_CO").FixValue(context, AbstractValue.Make(X_WC.inverse()))
        np.testing.assert_allclose(
            controller.GetOutputPort("V_C").Eval(context), expected_twist(X_WC, 0.7), atol=1e-10
        )


def test_pbvs_translation_points_at_the_goal_in_world(rng):
    """ṗ_WC = R_WC v = λ (p_WD − p_WC): the camera centre heads straight for the goal."""
    for _ in range(20):
        X_WC = random_camera_pose(rng)
        X_CD = X_WC.inverse() @ X_OD
        V_C = pbvs_velocity(X_CD.rotation().matrix(), X_CD.translation(), 2.0)
        np.testing.assert_allclose(
            X_WC.rotation().matrix() @ V_C[:3],
            2.0 * (X_OD.translation() - X_WC.translation()),
            atol=1e-12,
        )
