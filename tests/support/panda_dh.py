"""Franka Emika's published modified Denavit–Hartenberg table of the Panda, and the chain it
gives (Craig's convention), computed here independently of drake_vs's model file."""

import math

import numpy as np

# (a_{i-1}, d_i, alpha_{i-1}) of joints 1–7; then the flange, d = 0.107 m along joint 7.
DH = [(0.0, 0.333, 0.0), (0.0, 0.0, -math.pi / 2), (0.0, 0.316, math.pi / 2),
      (0.0825, 0.0, math.pi / 2), (-0.0825, 0.384, -math.pi / 2), (0.0, 0.0, math.pi / 2),
      (0.088, 0.0, math.pi / 2)]
FLANGE_D = 0.107


def craig(a: float, d: float, alpha: float, theta: float) -> np.ndarray:
    """Rx(alpha) Tx(a) Rz(theta) Tz(d), the modified DH link transform (Craig, eq. 3.6)."""
    ca, sa, ct, st = math.cos(alpha), math.sin(alpha), math.cos(theta), math.sin(theta)
    return np.array([[ct, -st, 0.0, a],
                     [st * ca, ct * ca, -sa, -sa * d],
                     [st * sa, ct * sa, ca, ca * d],
                     [0.0, 0.0, 0.0, 1.0]])


def link_poses(X_WB: np.ndarray, q: np.ndarray) -> list[np.ndarray]:
    """The poses in W of link frames 1–7 (frame i on joint i's axis, turned by q_i) and of
    the flange, for the base at X_WB."""
    poses, T = [], np.asarray(X_WB, dtype=float)
    for (a, d, alpha), theta in zip(DH, q, strict=True):
        T = T @ craig(a, d, alpha, theta)
        poses.append(T)
    return [*poses, T @ craig(0.0, FLANGE_D, 0.0, 0.0)]


def flange_by_dh(q: np.ndarray) -> np.ndarray:
    """The flange's pose in the base frame at q."""
    return link_poses(np.eye(4), q)[-1]
