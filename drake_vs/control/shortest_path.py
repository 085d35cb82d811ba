"""The shortest-path position-based law (the paper's Sec. IV; docs/laws/shortest-path.md).

Task e = (p_CD, x_o, y_o, θu_z): the camera centre goes straight to the goal (v = λ p_CD),
the optical-axis rotation is PBVS's (ω_z = λ θu_z), and ω_x, ω_y make the image of the
object origin obey d(x_o, y_o)/dt = −λ (x_o, y_o), a straight line to the principal point.
The paper's printed closed form (eq. 7–8) has sign errors; this follows the form derived from
the interaction matrix L (docs/laws/shortest-path.md, docs/conventions.md).

The law is linear in λ, V_C(λ) = λ V_C(1): v and ω_z are λ times functions of the pose, and
(ω_x, ω_y) solve a 2×2 system whose right-hand side is linear in λ, v and ω_z
(``rotation_for_image_point``).
"""

from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform

from drake_vs.control.goal import goal_rotation_matrix
from drake_vs.control.pose_based import PoseBasedController
from drake_vs.geometry import DegenerateGeometryError, theta_u
from drake_vs.registry import LawInfo

# |Z| below this many metres puts the object origin in the camera's image plane.
MIN_ORIGIN_DEPTH_M = 1e-9


def rotation_for_image_point(
    x: float, y: float, Z: float, v: np.ndarray, w_z: float, gain: float
) -> tuple[float, float]:
    """(ω_x, ω_y) = L_ωxy⁻¹ (−λ (x, y) − L_v v − L_ωz ω_z) (paper eq. 15).

    The point (x, y) at depth Z then moves as d(x, y)/dt = −λ (x, y). det L_ωxy = 1 + x² + y²,
    so the 2×2 inverse is written out; only Z = 0 is degenerate.
    """
    # Right-hand side b = −λ s − L_v v − L_ωz ω_z, with L_v = [[-1/Z, 0, x/Z], [0, -1/Z, y/Z]]
    # and L_ωz = (y, −x). (Python floats: numpy scalars are several times slower here.)
    v_x, v_y, v_z = v.tolist()
    b_x = -gain * x - (-v_x + x * v_z) / Z - y * w_z
    b_y = -gain * y - (-v_y + y * v_z) / Z + x * w_z
    # L_ωxy = [[x y, −(1 + x²)], [1 + y², −x y]]; its inverse is adj / det.
    det = 1.0 + x * x + y * y
    w_x = (-x * y * b_x + (1.0 + x * x) * b_y) / det
    w_y = (-(1.0 + y * y) * b_x + x * y * b_y) / det
    return w_x, w_y


def shortest_path_velocity(
    R_CD: np.ndarray, p_CD: np.ndarray, p_CO: np.ndarray, gain: float
) -> np.ndarray:
    """V_C of the shortest-path law (docs/laws/shortest-path.md).

    Args:
        R_CD: rotation of the goal frame D in C (3×3).
        p_CD: position of D's origin in C, metres (3,).
        p_CO: position of the object origin in C, metres (3,); its image is the control point.
        gain: λ, 1/s.

    Returns:
        The twist [v; ω] (6,) in C.

    Raises:
        DegenerateGeometryError: (reason ``singular``) when the object origin lies in the
            camera's image plane, Z = 0, where the law is undefined.
    """
    X, Y, Z = p_CO.tolist()
    if not abs(Z) > MIN_ORIGIN_DEPTH_M:
        raise DegenerateGeometryError(
            f"shortest-path law: object origin depth Z = {Z:.3g} m lies in the image plane",
            reason="singular",
        )
    v = gain * np.asarray(p_CD, dtype=float)
    w_z = gain * float(theta_u(R_CD)[2])
    w_x, w_y = rotation_for_image_point(X / Z, Y / Z, Z, v, w_z, gain)
    return np.array([*v.tolist(), w_x, w_y, w_z])


def shortest_path_error(R_CD: np.ndarray, p_CD: np.ndarray, p_CO: np.ndarray) -> np.ndarray:
    """The shortest-path law's task error e = (p_CD, x_o, y_o, θu_z(R_CD)) (6,): metres, the
    normalised image of the object origin, radians (docs/laws/shortest-path.md).

    In the ideal loop ‖p_CD‖ and (x_o, y_o) decay as e^(−λt) exactly; θu_z, which the law
    feeds back as ω_z = λ θu_z, only nearly so (ω_x and ω_y change it too).

    Raises:
        DegenerateGeometryError: (``singular``) when the object origin lies in the camera's
            image plane, where (x_o, y_o) and the law are undefined.
    """
    X, Y, Z = np.asarray(p_CO, dtype=float).tolist()
    if not abs(Z) > MIN_ORIGIN_DEPTH_M:
        raise DegenerateGeometryError(
            f"shortest-path law: object origin depth Z = {Z:.3g} m lies in the image plane",
            reason="singular",
        )
    return np.array([*np.asarray(p_CD, dtype=float).tolist(), X / Z, Y / Z,
                     float(theta_u(R_CD)[2])])


class ShortestPathController(PoseBasedController):
    """The shortest-path law: ``X_CO`` → ``V_C``, and ``error`` (6) by
    :func:`shortest_path_error` (ports as PoseBasedController).

    Args:
        X_OD: the goal pose of the camera in the target frame (its optical axis should pass
            through the object origin, as in the standard set-up, for the law to reach it exactly).
        gain: λ in 1/s.
    """

    def velocity(self, X_CO: RigidTransform, X_CD: RigidTransform) -> np.ndarray:
        return shortest_path_velocity(
            X_CD.rotation().matrix(), X_CD.translation(), X_CO.translation(), self.gain
        )

    def error(self, X_CO: RigidTransform, X_CD: RigidTransform) -> np.ndarray:
        return shortest_path_error(X_CD.rotation().matrix(), X_CD.translation(),
                                   X_CO.translation())


def _for_scenario(scenario) -> ShortestPathController:
    return ShortestPathController(X_OD=scenario.goal_pose(), gain=scenario.law_gain())


ShortestPathController.law_info = LawInfo(
    title="shortest path (Kyrki et al.)",
    summary="the paper's shortest-path law (docs/laws/shortest-path.md)",
    make=_for_scenario, estimators=("fiore", "true-pose", "refined"),
    colour="#d62728", marker="s",  # tab:red
    interaction_matrix=goal_rotation_matrix, camera_path="straight",
    image_point="origin")
