"""Image motion measured by finite differences, independent of drake_vs's interaction matrix."""

import numpy as np
from pydrake.math import RotationMatrix


def moved_points(p_CP: np.ndarray, V_C: np.ndarray, dt: float) -> np.ndarray:
    """Points fixed in W, seen from the camera after it moves with twist V_C for dt (exact
    for a screw motion to second order: rotation about x, y, z composed)."""
    w = V_C[3:] * dt
    R = (RotationMatrix.MakeXRotation(w[0]) @ RotationMatrix.MakeYRotation(w[1])
         @ RotationMatrix.MakeZRotation(w[2])).matrix()
    return (p_CP - V_C[:3] * dt) @ R


def image_rate(p_CP: np.ndarray, V_C: np.ndarray, h: float = 1e-6) -> np.ndarray:
    """d(x, y)/dt (N×2) of points p_CP (N×3) under twist V_C, by central differences."""
    ahead, behind = moved_points(p_CP, V_C, h), moved_points(p_CP, V_C, -h)
    return (ahead[:, :2] / ahead[:, 2:] - behind[:, :2] / behind[:, 2:]) / (2 * h)


def measured_interaction_matrix(p_CP: np.ndarray) -> np.ndarray:
    """The stacked 2N×6 interaction matrix, column by column from image_rate."""
    return np.column_stack([image_rate(p_CP, np.eye(6)[k]).ravel() for k in range(6)])
