"""Plain-numpy references of the image-based comparison laws: IBVS, the partitioned law and
Deguchi's, for the closed loop of tests/support/reference_loop.py.

Like that module it shares no code with ``drake_vs``: each law is written out again from its
page, on the true camera pose X_WC (W = O) of the standard set-up (docs/setup.md), with the
point interaction matrix L of docs/conventions.md:

- IBVS (docs/laws/ibvs.md), V_C = -gain L^+ (s - s*), with L at the current image and the
  points' true current depths (the default ``depth_mode`` "current");
- the partitioned law (docs/laws/partitioned.md): w_z from the angle of the segment between
  the two points farthest apart in the goal image, v_z from the square root of the area of
  the image of the target's four coplanar corners, the other four axes by least squares;
- Deguchi's law (docs/laws/deguchi.md): v = gain p_CD from the true X_CD, w by least squares
  on the rotational block of L at the true current depths.

The image features are the normalised coordinates of the pixel image ``project_px``, against
the goal image ``S_STAR_PX``. A least-squares solve that loses rank raises ``ValueError``.

``simulate(method, task, amount, ...)`` integrates any of the five laws of ``ALL_LAWS`` (the
two position-based ones of reference_loop and these three) with reference_loop's RK45 loop.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from . import reference_loop
from .reference_loop import (
    FOCAL_PX,
    PRINCIPAL_POINT,
    S_STAR_PX,
    TARGET_POINTS_O,
    X_OD,
    inv_pose,
    project_px,
)

#: Rows of the target's coplanar corners, in order around the square (docs/setup.md).
PLANE_POINTS = (0, 1, 2, 3)
#: A least-squares Jacobian is rank-deficient below this relative singular value.
RANK_TOLERANCE = 1e-9


# ----------------------------------------------------------------------------- image
def normalised(image_px: np.ndarray) -> np.ndarray:
    """Normalised image points (N x 2) of a pixel image [u1, v1, ..., uN, vN]."""
    return (np.reshape(image_px, (-1, 2)) - PRINCIPAL_POINT) / FOCAL_PX


def depths(X_WC: np.ndarray) -> np.ndarray:
    """The target points' true depths Z (N,) in the camera at X_WC, metres."""
    X_CO = inv_pose(X_WC)
    return TARGET_POINTS_O @ X_CO[2, :3] + X_CO[2, 3]


#: The goal image s*, normalised (N x 2).
XY_STAR = normalised(S_STAR_PX)


def interaction_matrix(xy: np.ndarray, Z: np.ndarray) -> np.ndarray:
    """The stacked 2N x 6 point interaction matrix L (docs/conventions.md), rows point by
    point: L_i = [[-1/Z, 0, x/Z, x y, -(1 + x^2), y], [0, -1/Z, y/Z, 1 + y^2, -x y, -x]]."""
    rows = []
    for (x, y), z in zip(xy, Z, strict=True):
        rows.append([-1.0 / z, 0.0, x / z, x * y, -(1.0 + x * x), y])
        rows.append([0.0, -1.0 / z, y / z, 1.0 + y * y, -x * y, -x])
    return np.array(rows)


def least_squares(A: np.ndarray, b: np.ndarray, what: str) -> np.ndarray:
    """A^+ b, the minimum-norm least-squares solution by SVD; ValueError when A has rank below
    its column count (a relative singular value below RANK_TOLERANCE)."""
    x, _, rank, _ = np.linalg.lstsq(A, b, rcond=RANK_TOLERANCE)
    if rank < A.shape[1]:
        raise ValueError(f"{what} lost rank ({rank} < {A.shape[1]})")
    return x


# ------------------------------------------------------------------------------ laws
def ibvs_twist(X_WC: np.ndarray, *, gain: float = 1.0) -> np.ndarray:
    """IBVS (docs/laws/ibvs.md): V_C = -gain L^+ (s - s*), L at the current image and true
    current depths."""
    xy = normalised(project_px(X_WC))
    L = interaction_matrix(xy, depths(X_WC))
    return -gain * least_squares(L, (xy - XY_STAR).reshape(-1), "IBVS's L")


def segment_angle(xy: np.ndarray, segment: tuple[int, int]) -> float:
    """Image angle of the segment from point segment[0] to point segment[1], radians."""
    i, j = segment
    return math.atan2(xy[j, 1] - xy[i, 1], xy[j, 0] - xy[i, 0])


def farthest_pair(xy: np.ndarray) -> tuple[int, int]:
    """The two points farthest apart in an image (i < j); of equally far pairs, the first in
    the order (0, 1), (0, 2), ..., (1, 2), ..."""
    best, pair = -1.0, (0, 1)
    for i in range(len(xy)):
        for j in range(i + 1, len(xy)):
            d = math.hypot(*(xy[j] - xy[i]))
            if d > best:
                best, pair = d, (i, j)
    return pair


def shoelace_area(xy: np.ndarray) -> float:
    """Unsigned area of the polygon with vertices xy (K x 2) in order."""
    x, y = xy[:, 0], xy[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


#: The segment that drives w_z: the pair farthest apart in the goal image (two opposite
#: corners), fixed once.
SEGMENT = farthest_pair(XY_STAR)
SIGMA_STAR = math.sqrt(shoelace_area(XY_STAR[list(PLANE_POINTS)]))


def partitioned_twist(X_WC: np.ndarray, *, gain: float = 1.0) -> np.ndarray:
    """The partitioned law (docs/laws/partitioned.md): w_z = gain wrap(theta - theta*),
    v_z = gain mean(Z) ln(sigma*/sigma), and (v_x, v_y, w_x, w_y) = L_xy^+ (-gain (s - s*)
    - L_z (v_z, w_z)), at the true current depths."""
    xy, Z = normalised(project_px(X_WC)), depths(X_WC)
    sigma = math.sqrt(shoelace_area(xy[list(PLANE_POINTS)]))
    if not (sigma > 0.0):
        raise ValueError("partitioned law: the image polygon has no area")
    angle = segment_angle(xy, SEGMENT) - segment_angle(XY_STAR, SEGMENT)
    w_z = gain * math.remainder(angle, 2.0 * math.pi)  # wrapped into [-pi, pi]
    v_z = gain * float(np.mean(Z)) * math.log(SIGMA_STAR / sigma)
    L = interaction_matrix(xy, Z)
    rhs = -gain * (xy - XY_STAR).reshape(-1) - L[:, [2, 5]] @ np.array([v_z, w_z])
    v_x, v_y, w_x, w_y = least_squares(L[:, [0, 1, 3, 4]], rhs, "the four-axis L_xy")
    return np.array([v_x, v_y, v_z, w_x, w_y, w_z])


def deguchi_twist(X_WC: np.ndarray, *, gain: float = 1.0) -> np.ndarray:
    """Deguchi's law (docs/laws/deguchi.md): v = gain p_CD (true X_CD = X_CO X_OD) and
    w = L_w^+ (-gain (s - s*) - L_v v), L at the true current depths."""
    p_CD = (inv_pose(X_WC) @ X_OD)[:3, 3]
    xy = normalised(project_px(X_WC))
    L = interaction_matrix(xy, depths(X_WC))
    v = gain * p_CD
    rhs = -gain * (xy - XY_STAR).reshape(-1) - L[:, :3] @ v
    return np.concatenate([v, least_squares(L[:, 3:], rhs, "Deguchi's L_w")])


IMAGE_LAWS: dict[str, Callable[..., np.ndarray]] = {
    "ibvs": ibvs_twist,
    "partitioned": partitioned_twist,
    "deguchi": deguchi_twist,
}
ALL_LAWS: dict[str, Callable[..., np.ndarray]] = {**reference_loop.LAWS, **IMAGE_LAWS}


def simulate(method: str, task: str, amount: float, **options: Any) -> dict[str, Any]:
    """reference_loop.simulate for any law of ALL_LAWS (same options and result), e.g.
    ``simulate("ibvs", "optical-axis-rotation", 90.0)``."""
    if method not in ALL_LAWS:
        raise ValueError(f"unknown method {method!r}; valid: {', '.join(ALL_LAWS)}")
    return reference_loop.simulate(method, task, amount, law=ALL_LAWS[method], **options)
