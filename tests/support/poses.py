"""Random camera poses for the tests."""

import numpy as np
from pydrake.common.eigen_geometry import Quaternion
from pydrake.math import RigidTransform, RotationMatrix

from drake_vs.config.camera import Target


def random_camera_pose(rng: np.random.Generator, *, max_tilt_deg: float = 35.0
                       ) -> RigidTransform:
    """X_WC 0.5–4 m from the target (W = O), looking near it, every target point in front.

    The camera sits on the goal's side of the target plane (z < 0), its optical axis within
    ``max_tilt_deg`` of the line to the object origin, with any roll about that axis.
    """
    while True:
        direction = rng.normal(size=3)
        direction[2] = -abs(direction[2]) - 1.0
        p_WC = rng.uniform(0.5, 4.0) * direction / np.linalg.norm(direction)
        z_axis = -p_WC / np.linalg.norm(p_WC)
        x_axis = np.cross([0.0, 1.0, 0.0], z_axis)
        x_axis /= np.linalg.norm(x_axis)
        R_look = RotationMatrix(np.column_stack([x_axis, np.cross(z_axis, x_axis), z_axis]))
        half_tilt = np.radians(max_tilt_deg / 2)
        R_WC = (
            R_look
            @ RotationMatrix.MakeXRotation(rng.uniform(-half_tilt, half_tilt))
            @ RotationMatrix.MakeYRotation(rng.uniform(-half_tilt, half_tilt))
            @ RotationMatrix.MakeZRotation(rng.uniform(-np.pi, np.pi))
        )
        X_WC = RigidTransform(R_WC, p_WC)
        p_CP = X_WC.inverse().multiply(Target().p_OP.T).T
        if np.all(p_CP[:, 2] > 0.1):
            return X_WC


def random_pose_with_points_in_front(rng: np.random.Generator, p_OP: np.ndarray, *,
                                     min_depth_m: float = 0.05) -> RigidTransform:
    """X_CO with the camera 0.5–4 m from the object origin, any orientation, every point at
    least ``min_depth_m`` in front of the camera (rejection sampling)."""
    while True:
        q = rng.normal(size=4)
        R_CO = RotationMatrix(Quaternion(q / np.linalg.norm(q)))
        # The object origin along a random direction in the camera's forward half-space.
        direction = rng.normal(size=3)
        direction[2] = abs(direction[2])
        p_CO = rng.uniform(0.5, 4.0) * direction / np.linalg.norm(direction)
        X_CO = RigidTransform(R_CO, p_CO)
        if np.all(X_CO.multiply(p_OP.T)[2] > min_depth_m):
            return X_CO
