"""CameraProjection on fixed camera poses, against hand computation."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix

from drake_vs.config.camera import PinholeCamera, Target
from drake_vs.plant.projection import CameraProjection


def evaluate(X_WC, target=None):
    system = CameraProjection(camera=PinholeCamera(), target=target or Target())
    context = system.CreateDefaultContext()
    system.GetInputPort("X_WC").FixValue(context, AbstractValue.Make(X_WC))
    return (system.GetOutputPort("image_points").Eval(context).reshape(-1, 2),
            system.GetOutputPort("depths").Eval(context))


def test_goal_view_by_hand():
    # The goal camera: 1.5 m in front of the target, axes aligned with O.
    uv, depths = evaluate(RigidTransform([0.0, 0.0, -1.5]))
    # Corner (0.25, 0.25, 0) at depth 1.5: u = 800 · 0.25 / 1.5 + 512 = 645.333…
    np.testing.assert_allclose(uv[0], [512 + 800 * 0.25 / 1.5] * 2, atol=1e-9)
    np.testing.assert_allclose(uv[2], [512 - 800 * 0.25 / 1.5] * 2, atol=1e-9)
    # (0.125, 0, 0.05) at depth 1.55; (-0.125, 0.125, -0.05) at depth 1.45.
    np.testing.assert_allclose(uv[4], [512 + 800 * 0.125 / 1.55, 512], atol=1e-9)
    np.testing.assert_allclose(uv[5], [512 - 800 * 0.125 / 1.45, 512 + 800 * 0.125 / 1.45],
                               atol=1e-9)
    np.testing.assert_allclose(depths, [1.5, 1.5, 1.5, 1.5, 1.55, 1.45], atol=1e-12)


def test_rotated_camera_by_hand():
    # Rolled 90° about its optical axis: camera x = world y, camera y = −world x.
    X_WC = RigidTransform(RotationMatrix.MakeZRotation(np.pi / 2), [0.0, 0.0, -2.0])
    uv, depths = evaluate(X_WC, Target(points_O=[[0.5, 0.0, 0.0], [0.0, 0.2, 0.0]]))
    np.testing.assert_allclose(uv[0], [512.0, 512.0 - 800 * 0.5 / 2.0], atol=1e-9)
    np.testing.assert_allclose(uv[1], [512.0 + 800 * 0.2 / 2.0, 512.0], atol=1e-9)
    np.testing.assert_allclose(depths, [2.0, 2.0], atol=1e-12)


def test_point_behind_camera_has_no_image():
    uv, depths = evaluate(RigidTransform([0.0, 0.0, 0.02]))
    assert np.all(depths[:4] < 0)
    assert np.all(np.isnan(uv[:4]))
    assert np.all(np.isfinite(uv[4]))  # the point at z = 0.05 is still in front
