"""Partitioned IBVS of Corke and Hutchinson (2001) (docs/laws/partitioned.md).

The optical-axis rotation and translation are taken out of the image Jacobian and driven by
two image features: ω_z by the angle θ of the longest segment between two feature points
(θ̇ = −ω_z for any image, so ω_z = λ wrap(θ − θ*)), and v_z by σ, the square root of the
area of the target's image polygon (σ ∝ 1/Z for a plane, so v_z = λ Z̄ ln(σ*/σ) with Z̄ the
mean depth makes ln Z decay as e^(−λt) for a fronto-parallel plane; Corke and Hutchinson
used the linear σ* − σ with a tuned gain). The other four axes are IBVS with the z-axis
motion compensated: (v_x, v_y, ω_x, ω_y) = L_xy⁺ (−λ (s − s*) − L_z (v_z, ω_z)). Their
repulsive potential at the image border is not part of the law here.

Its task error is e = (s − s*, ln(σ*/σ), wrap(θ − θ*)) (2N + 2, ``partitioned_error``): the
image error that the four-axis IBVS reduces, then the two features of the z axes. The law is
linear in λ, V_C(λ) = λ V_C(1): v_z and ω_z are λ times image functions, and the four other
axes solve a least-squares problem whose right-hand side is linear in λ, v_z and ω_z.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from pydrake.math import RigidTransform

from drake_vs.config.camera import PinholeCamera, Target
from drake_vs.control.goal import image_law_arguments
from drake_vs.control.image_based import ImageBasedController
from drake_vs.geometry import (
    DegenerateGeometryError,
    compiled_interaction_matrix,
    compiled_least_squares,
    full_rank_solution,
    stacked_interaction_matrix,
)
from drake_vs.registry import LawInfo

XY_COLUMNS = (0, 1, 3, 4)  # v_x, v_y, ω_x, ω_y
Z_COLUMNS = (2, 5)  # v_z, ω_z


def polygon_area(xy: np.ndarray) -> float:
    """Signed area of the polygon with vertices xy (K×2) in order (shoelace formula)."""
    x, y = xy[:, 0], xy[:, 1]
    return 0.5 * float(x[:-1] @ y[1:] - y[:-1] @ x[1:] + x[-1] * y[0] - y[-1] * x[0])


def segment_angle(xy: np.ndarray, segment: tuple[int, int]) -> float:
    """Angle in the image of the segment from point segment[0] to point segment[1]."""
    i, j = segment
    return math.atan2(xy[j, 1] - xy[i, 1], xy[j, 0] - xy[i, 0])


def longest_segment(xy: np.ndarray) -> tuple[int, int]:
    """The pair of points farthest apart in an image (N×2)."""
    distances = np.linalg.norm(xy[:, None, :] - xy[None, :, :], axis=2)
    i, j = np.unravel_index(int(np.argmax(distances)), distances.shape)
    return (int(min(i, j)), int(max(i, j)))


def partitioned_error(xy: np.ndarray, xy_star: np.ndarray, *, segment: tuple[int, int],
                      polygon: np.ndarray) -> np.ndarray:
    """The partitioned law's task error (2N + 2,) (Corke and Hutchinson 2001, see the module
    docstring): [x₁ − x₁*, y₁ − y₁*, …, ln(σ*/σ), wrap(θ − θ*)], σ the square root of the
    polygon's image area and θ the segment's angle, wrapped to [−π, π].

    Raises:
        DegenerateGeometryError: (``singular``) when the image polygon has no area.
    """
    area, area_star = abs(polygon_area(xy[polygon])), abs(polygon_area(xy_star[polygon]))
    if not (area > 0.0 and area_star > 0.0):
        raise DegenerateGeometryError("partitioned law: the image polygon has no area",
                                      reason="singular")
    angle_error = segment_angle(xy, segment) - segment_angle(xy_star, segment)
    return np.concatenate([(xy - xy_star).ravel(),
                           [0.5 * math.log(area_star / area),
                            math.remainder(angle_error, 2.0 * math.pi)]])


def partitioned_velocity(xy: np.ndarray, Z: np.ndarray, xy_star: np.ndarray, gain: float, *,
                         segment: tuple[int, int], polygon: np.ndarray) -> np.ndarray:
    """V_C of the partitioned law (Corke and Hutchinson 2001), see the module docstring.

    Args:
        xy, xy_star: current and desired normalised image points (N×2).
        Z: the current depths (N,), metres.
        gain: λ, 1/s.
        segment: the two points whose segment angle drives ω_z.
        polygon: indices of the points whose polygon's area drives v_z, in order.

    Raises:
        DegenerateGeometryError: (``singular``) when the image polygon degenerates or the
            four-axis Jacobian loses rank.
    """
    area, area_star = abs(polygon_area(xy[polygon])), abs(polygon_area(xy_star[polygon]))
    if not (area > 0.0 and area_star > 0.0):
        raise DegenerateGeometryError("partitioned law: the image polygon has no area",
                                      reason="singular")
    angle_error = segment_angle(xy, segment) - segment_angle(xy_star, segment)
    angle_error = math.remainder(angle_error, 2.0 * math.pi)  # wrapped to [−π, π]
    w_z = gain * angle_error
    v_z = gain * float(np.mean(Z)) * 0.5 * math.log(area_star / area)  # ln(σ*/σ)
    rank, V_C = _xy_axes(np.ascontiguousarray(xy, dtype=float),
                         np.ascontiguousarray(Z, dtype=float),
                         np.ascontiguousarray(xy_star, dtype=float), gain, v_z, w_z)
    full_rank_solution(rank, V_C[list(XY_COLUMNS)],
                       what="the partitioned law's four-axis Jacobian")
    return V_C


@njit(cache=True)
def _xy_axes(xy: np.ndarray, Z: np.ndarray, xy_star: np.ndarray, gain: float, v_z: float,
             w_z: float) -> tuple[int, np.ndarray]:
    """(rank of the four-axis Jacobian, V_C) given v_z and ω_z (compiled): v_x, v_y, ω_x, ω_y
    by least squares on the image error's rate −λ (s − s*) − L_z (v_z, ω_z)."""
    L = compiled_interaction_matrix(xy, Z)
    L_xy, L_z = np.empty((len(L), 4)), np.empty((len(L), 2))
    for k, column in enumerate(XY_COLUMNS):
        L_xy[:, k] = L[:, column]
    for k, column in enumerate(Z_COLUMNS):
        L_z[:, k] = L[:, column]
    rate = -gain * (xy - xy_star).ravel() - L_z @ np.array([v_z, w_z])
    rank, axes = compiled_least_squares(L_xy, rate)
    V_C = np.empty(6)
    for k, column in enumerate(XY_COLUMNS):
        V_C[column] = axes[k]
    V_C[Z_COLUMNS[0]], V_C[Z_COLUMNS[1]] = v_z, w_z
    return rank, V_C


class PartitionedController(ImageBasedController):
    """The partitioned law: ``image_points`` + ``depths`` → ``V_C``, and ``error`` (2N + 2)
    by :func:`partitioned_error` (ports as ImageBasedController).

    Args:
        X_OD: the goal pose (gives s*).
        gain: λ in 1/s.
        camera, target: the intrinsics and the target; the polygon is the target's
            ``plane_point_indices`` in order, and the segment is the longest in the goal
            image, fixed so that ω_z never switches between segments.
    """

    def __init__(self, *, X_OD: RigidTransform, gain: float = 1.0,
                 camera: PinholeCamera | None = None, target: Target | None = None,
                 desired_image_points_px: np.ndarray | None = None) -> None:
        target = target if target is not None else Target()
        super().__init__(X_OD=X_OD, gain=gain, camera=camera, target=target,
                         desired_image_points_px=desired_image_points_px)
        self.polygon = np.asarray(target.plane_point_indices, dtype=int)
        if len(self.polygon) < 3 or np.any(self.polygon >= self.count) or not abs(
            polygon_area(self.xy_star[self.polygon])
        ) > 0.0:
            raise ValueError("partitioned law: plane_point_indices must name >= 3 points "
                             "whose goal image encloses an area")
        self.segment = longest_segment(self.xy_star)

    def velocity(self, context, xy: np.ndarray, Z: np.ndarray) -> np.ndarray:
        return partitioned_velocity(xy, Z, self.xy_star, self.gain, segment=self.segment,
                                    polygon=self.polygon)

    def error_size(self) -> int:
        return 2 * self.count + 2

    def error(self, context, xy: np.ndarray, Z: np.ndarray) -> np.ndarray:
        return partitioned_error(xy, self.xy_star, segment=self.segment, polygon=self.polygon)


def _four_axis_matrix(scenario, xy: np.ndarray, Z: np.ndarray, x: float, y: float
                      ) -> np.ndarray:
    """L_xy: the columns of v_x, v_y, ω_x, ω_y of the stacked interaction matrix."""
    return stacked_interaction_matrix(xy, Z)[:, [0, 1, 3, 4]]


PartitionedController.law_info = LawInfo(
    title="partitioned",
    summary="partitioned IBVS, Corke and Hutchinson 2001 (docs/laws/partitioned.md)",
    make=lambda scenario: PartitionedController(**image_law_arguments(scenario)),
    colour="#7f7f7f", marker="P",  # tab:gray
    interaction_matrix=_four_axis_matrix, camera_path="image")
