"""Plane homography between the desired and the current view, and its decomposition (the
paper's Sec. V, eq. 10–11; docs/estimators.md).

For points on a plane with unit normal n_D and distance d* from the goal camera D,
p_C = H p_D with the Euclidean homography H = R_CD + (p_CD / d*) n_Dᵀ. It is estimated from
pixel correspondences by the normalised DLT (Hartley), made Euclidean as H = K⁻¹ H_i K and
scaled to unit middle singular value, then decomposed by the SVD method of Faugeras and
Lustman (1988), in the form of Ma, Soatto, Košecká and Sastry (2004, §5.3), into four
candidates; the points-in-front test keeps two, a reference normal chooses one.
"""

from __future__ import annotations

import dataclasses as dc
import math

import numpy as np

from drake_vs.camera import PinholeCamera
from drake_vs.estimation.fiore import _det3
from drake_vs.geometry import DegenerateGeometryError

# Relative singular-value level below which a point configuration has lost rank.
RANK_TOLERANCE = 1e-9
# σ₁ − σ₃ of the unit-middle-singular-value H below which it is taken as a pure rotation
# (p_CD / d* = 0), where the decomposition's singular vectors are undefined.
PURE_ROTATION_TOLERANCE = 1e-9


@dc.dataclass(frozen=True)
class HomographyDecomposition:
    """One candidate H = R_CD + t_CD nᵀ, with t_CD = p_CD / d* (unitless)."""

    R_CD: np.ndarray  # (3, 3)
    t_CD: np.ndarray  # (3,) p_CD / d*
    n_D: np.ndarray  # (3,) unit plane normal in D, with n_Dᵀ p_D = d* > 0 for plane points


@dc.dataclass(frozen=True)
class HomographyEstimate:
    """What HomographyEstimator outputs: the Euclidean H and the chosen decomposition."""

    H: np.ndarray  # (3, 3), m_C ∝ H m_D, unit middle singular value
    decomposition: HomographyDecomposition


def _hartley(points: np.ndarray) -> tuple[float, np.ndarray]:
    """(s, mean): the similarity x ↦ s (x − mean) that moves points (N×2) to zero mean and
    mean distance √2 (Hartley's normalisation)."""
    mean = points.sum(axis=0) * (1.0 / len(points))
    centred = points - mean
    spread = float(np.sqrt((centred * centred).sum(axis=1)).mean())
    if not spread > 0.0:
        raise DegenerateGeometryError("homography: the image points coincide", reason="singular")
    return np.sqrt(2.0) / spread, mean


class NormalisedDLT:
    """The normalised DLT (Hartley) from fixed points ``uv_from`` (N×2, N >= 4), prepared
    once: each ``solve(uv_to)`` then costs one small SVD.

    Raises:
        DegenerateGeometryError: (``singular``) for fewer than 4 points, or coincident ones.
    """

    def __init__(self, uv_from: np.ndarray) -> None:
        count = len(uv_from)
        if count < 4:
            raise DegenerateGeometryError(
                f"homography: needs at least 4 coplanar points, got {count}", reason="singular"
            )
        self._s_from, self._mean_from = _hartley(uv_from)
        homogeneous = np.ones((count, 3))
        homogeneous[:, :2] = self._s_from * (uv_from - self._mean_from)
        self._homogeneous = homogeneous
        # The rows' first six columns depend on the "from" points only.
        self._template = np.zeros((2 * count, 9))
        self._template[0::2, 3:6] = -homogeneous
        self._template[1::2, 0:3] = homogeneous

    def solve(self, uv_to: np.ndarray) -> np.ndarray:
        """G (3×3) with uv_to ∝ G uv_from, up to scale.

        Raises:
            DegenerateGeometryError: (``singular``) when G is not determined (three or more
                collinear points).
        """
        s_to, mean_to = _hartley(uv_to)
        b = s_to * (uv_to - mean_to)
        rows = self._template.copy()
        rows[0::2, 6:9] = b[:, 1:2] * self._homogeneous
        rows[1::2, 6:9] = -b[:, 0:1] * self._homogeneous
        _, singular_values, Vt = np.linalg.svd(rows)
        if not singular_values[7] > RANK_TOLERANCE * singular_values[0]:
            raise DegenerateGeometryError(
                "homography: not determined (collinear image points)", reason="singular"
            )
        G = Vt[-1].reshape(3, 3)
        # Undo the normalisations: G_pixels = T_to⁻¹ G T_from.
        T_from = np.array([[self._s_from, 0.0, -self._s_from * self._mean_from[0]],
                           [0.0, self._s_from, -self._s_from * self._mean_from[1]],
                           [0.0, 0.0, 1.0]])
        T_to_inverse = np.array([[1.0 / s_to, 0.0, mean_to[0]], [0.0, 1.0 / s_to, mean_to[1]],
                                 [0.0, 0.0, 1.0]])
        return T_to_inverse @ G @ T_from


def dlt_homography(uv_from: np.ndarray, uv_to: np.ndarray) -> np.ndarray:
    """The normalised-DLT homography G (3×3) with uv_to ∝ G uv_from (both N×2, N >= 4).

    Raises:
        DegenerateGeometryError: (``singular``) for fewer than 4 points, or points of which
            three or more are collinear so that G is not determined.
    """
    return NormalisedDLT(uv_from).solve(uv_to)


class PlaneHomography:
    """Euclidean homographies from the desired image of a plane to current images.

    H = K⁻¹ H_i K with m_C ∝ H m_D, scaled to unit middle singular value, its sign making
    H m_D point along m_C (positive depths) (paper eq. 10).

    Args:
        uv_D: the plane points in the desired image, pixels (N×2).
        camera: the intrinsics K.
    """

    def __init__(self, uv_D: np.ndarray, camera: PinholeCamera) -> None:
        self._dlt = NormalisedDLT(uv_D)
        self._K = camera.K
        self._K_inverse = np.linalg.inv(self._K)
        self._camera = camera
        self.m_D = np.ones((len(uv_D), 3))
        self.m_D[:, :2] = camera.normalised(uv_D)

    def estimate(self, uv_C: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(H, σ, Vᵀ): the Euclidean homography and its singular values and right vectors."""
        H = self._K_inverse @ self._dlt.solve(uv_C) @ self._K
        _, sigma, Vt = np.linalg.svd(H)
        scale = 1.0 / sigma[1]
        m_C = np.ones((len(uv_C), 3))
        m_C[:, :2] = self._camera.normalised(uv_C)
        if float(((self.m_D @ H.T) * m_C).sum()) < 0.0:
            scale = -scale
        return H * scale, sigma * abs(scale), Vt


def euclidean_homography(
    uv_C: np.ndarray, uv_D: np.ndarray, camera: PinholeCamera
) -> np.ndarray:
    """H = K⁻¹ H_i K with m_C ∝ H m_D, scaled to unit middle singular value (docs/estimators.md).

    The sign makes H m_D point along m_C (positive depths), for the points given.
    """
    return PlaneHomography(uv_D, camera).estimate(uv_C)[0]


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    # np.cross costs several microseconds on 3-vectors; this is the same product.
    (a1, a2, a3), (b1, b2, b3) = a.tolist(), b.tolist()
    return np.array([a2 * b3 - a3 * b2, a3 * b1 - a1 * b3, a1 * b2 - a2 * b1])


def _closest_rotation(M: np.ndarray) -> np.ndarray:
    U, _, Vt = np.linalg.svd(M)
    return U @ np.diag([1.0, 1.0, np.sign(np.linalg.det(U @ Vt))]) @ Vt


def decompose_homography(
    H: np.ndarray,
    *,
    normal_if_rotation: np.ndarray | None = None,
    singular_values_and_Vt: tuple[np.ndarray, np.ndarray] | None = None,
) -> list[HomographyDecomposition]:
    """All decompositions H = R + t nᵀ of a unit-middle-singular-value H (Faugeras–Lustman).

    Returns four candidates (two (R, t, n) and their (R, −t, −n) twins). When H is a pure
    rotation within ``PURE_ROTATION_TOLERANCE`` (at the goal, or under a rotation about the
    camera centre) the normal is undetermined: the one candidate is (closest rotation to H,
    t = 0, ``normal_if_rotation`` or (0, 0, 1)), so the result stays continuous there.
    ``singular_values_and_Vt`` may pass H's SVD when it is already known.
    """
    if singular_values_and_Vt is None:
        _, sigma, Vt = np.linalg.svd(H)
    else:
        sigma, Vt = singular_values_and_Vt
    sigma_1, _, sigma_3 = sigma.tolist()
    if sigma_1 - sigma_3 < PURE_ROTATION_TOLERANCE:
        n = np.array([0.0, 0.0, 1.0]) if normal_if_rotation is None else normal_if_rotation
        return [HomographyDecomposition(_closest_rotation(H), np.zeros(3), n)]
    if _det3(Vt) < 0.0:
        Vt = -Vt  # V ∈ SO(3), so that the frames built below are rotations
    v1, v2, v3 = Vt
    s1, s3 = sigma_1 * sigma_1, sigma_3 * sigma_3
    norm = math.sqrt(s1 - s3)
    a, b = math.sqrt(max(1.0 - s3, 0.0)) / norm, math.sqrt(max(s1 - 1.0, 0.0)) / norm
    candidates = []
    Hv2 = H @ v2
    for u in (a * v1 + b * v3, a * v1 - b * v3):
        # R maps the orthonormal frame (v2, u, v2 × u) onto (Hv2, Hu, Hv2 × Hu).
        Hu = H @ u
        n = _cross(v2, u)
        U = np.array([v2, u, n])
        W = np.array([Hv2, Hu, _cross(Hv2, Hu)]).T
        R = W @ U
        t = (H - R) @ n
        candidates.append(HomographyDecomposition(R, t, n))
        candidates.append(HomographyDecomposition(R, -t, -n))
    return candidates


def in_front(candidate: HomographyDecomposition, m_D: np.ndarray) -> bool:
    """The points-in-front test: n_Dᵀ m_D > 0 for every desired image ray m_D (N×3)."""
    return bool(np.all(m_D @ candidate.n_D > 0.0))


def select_decomposition(
    candidates: list[HomographyDecomposition], m_D: np.ndarray, n_reference: np.ndarray
) -> HomographyDecomposition:
    """The candidate in front of the desired view whose normal is closest to n_reference.

    Raises:
        DegenerateGeometryError: (``point_behind_camera``) when no candidate passes the test.
    """
    normals = np.array([c.n_D for c in candidates])
    valid = [c for c, ok in zip(candidates, np.all(m_D @ normals.T > 0.0, axis=0), strict=True)
             if ok]
    if not valid:
        raise DegenerateGeometryError(
            "homography: no decomposition puts the plane in front of the camera",
            reason="point_behind_camera",
        )
    return max(valid, key=lambda c: float(c.n_D @ n_reference))
