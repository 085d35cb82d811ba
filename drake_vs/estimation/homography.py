"""Plane homography between the desired and the current view, and its decomposition (the
paper's Sec. V, eq. 10–11; docs/estimators.md).

For points on a plane with unit normal n_D and distance d* from the goal camera D,
p_C = H p_D with the Euclidean homography H = R_CD + (p_CD / d*) n_Dᵀ. It is estimated from
pixel correspondences by the normalised DLT (Hartley), made Euclidean as H = K⁻¹ H_i K and
scaled to unit middle singular value, then decomposed
(drake_vs.estimation.homography_decomposition).
"""

from __future__ import annotations

import dataclasses as dc

import numpy as np
from numba import njit

from drake_vs.config.camera import PinholeCamera
from drake_vs.geometry import DegenerateGeometryError

# Relative singular-value level below which a point configuration has lost rank.
RANK_TOLERANCE = 1e-9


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


@njit(cache=True)
def _hartley(points: np.ndarray) -> tuple[float, np.ndarray]:
    """(s, mean): the similarity x ↦ s (x − mean) that moves points (N×2) to zero mean and
    mean distance √2 (Hartley's normalisation); s = 0 when the points coincide (compiled)."""
    mean = points.sum(axis=0) * (1.0 / len(points))
    centred = points - mean
    spread = np.sqrt((centred * centred).sum(axis=1)).mean()
    if not spread > 0.0:
        return 0.0, mean
    return np.sqrt(2.0) / spread, mean


# What _dlt_solve found: G, coincident points, or a G not determined (collinear points).
_SOLVED, _COINCIDENT, _UNDETERMINED = 0, 1, 2


@njit(cache=True)
def _dlt_solve(template: np.ndarray, homogeneous: np.ndarray, T_from: np.ndarray,
               uv_to: np.ndarray) -> tuple[int, np.ndarray]:
    """(what it found, G in pixels): the normalised DLT's rows for ``uv_to``, their null
    vector, and the normalisations undone (compiled; see NormalisedDLT)."""
    count = len(uv_to)
    s_to, mean = _hartley(uv_to)
    if s_to == 0.0:
        return _COINCIDENT, np.eye(3)
    b = s_to * (uv_to - mean)
    rows = template.copy()
    for i in range(count):
        for j in range(3):
            rows[2 * i, 6 + j] = b[i, 1] * homogeneous[i, j]
            rows[2 * i + 1, 6 + j] = -b[i, 0] * homogeneous[i, j]
    _, singular_values, Vt = np.linalg.svd(rows)
    if not singular_values[7] > RANK_TOLERANCE * singular_values[0]:
        return _UNDETERMINED, np.eye(3)
    G = Vt[-1].copy().reshape(3, 3)
    # Undo the normalisations: G_pixels = T_to⁻¹ G T_from.
    T_to_inverse = np.array([[1.0 / s_to, 0.0, mean[0]], [0.0, 1.0 / s_to, mean[1]],
                             [0.0, 0.0, 1.0]])
    return _SOLVED, T_to_inverse @ G @ T_from


def _solved(found: int, G: np.ndarray) -> np.ndarray:
    """G, or the DegenerateGeometryError (``singular``) that ``found`` names."""
    if found == _COINCIDENT:
        raise DegenerateGeometryError("homography: the image points coincide", reason="singular")
    if found == _UNDETERMINED:
        raise DegenerateGeometryError(
            "homography: not determined (collinear image points)", reason="singular"
        )
    return G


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
        s_from, mean_from = _hartley(np.ascontiguousarray(uv_from, dtype=float))
        if s_from == 0.0:
            _solved(_COINCIDENT, np.eye(3))  # raises
        homogeneous = np.ones((count, 3))
        homogeneous[:, :2] = s_from * (uv_from - mean_from)
        self._homogeneous = homogeneous
        # The rows' first six columns depend on the "from" points only.
        self._template = np.zeros((2 * count, 9))
        self._template[0::2, 3:6] = -homogeneous
        self._template[1::2, 0:3] = homogeneous
        self._T_from = np.array([[s_from, 0.0, -s_from * mean_from[0]],
                                 [0.0, s_from, -s_from * mean_from[1]], [0.0, 0.0, 1.0]])

    def solve(self, uv_to: np.ndarray) -> np.ndarray:
        """G (3×3) with uv_to ∝ G uv_from, up to scale.

        Raises:
            DegenerateGeometryError: (``singular``) when G is not determined (three or more
                collinear points).
        """
        return _solved(*_dlt_solve(self._template, self._homogeneous, self._T_from,
                                   np.ascontiguousarray(uv_to, dtype=float)))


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
        dlt = self._dlt
        found, H, sigma, Vt = _euclidean_estimate(
            dlt._template, dlt._homogeneous, dlt._T_from, self._K, self._K_inverse, self.m_D,
            np.ascontiguousarray(uv_C, dtype=float))
        _solved(found, H)
        return H, sigma, Vt


@njit(cache=True)
def _euclidean_estimate(template: np.ndarray, homogeneous: np.ndarray, T_from: np.ndarray,
                        K: np.ndarray, K_inverse: np.ndarray, m_D: np.ndarray, uv_C: np.ndarray
                        ) -> tuple[int, np.ndarray, np.ndarray, np.ndarray]:
    """(what the DLT found, H, σ, Vᵀ) of PlaneHomography.estimate (compiled)."""
    found, G = _dlt_solve(template, homogeneous, T_from, uv_C)
    if found != _SOLVED:
        return found, G, np.zeros(3), np.eye(3)
    H = K_inverse @ G @ K
    _, sigma, Vt = np.linalg.svd(H)
    scale = 1.0 / sigma[1]
    # The sign that makes H m_D point along m_C: Σᵢ (H m_Dᵢ) · m_Cᵢ > 0.
    focal, c_u, c_v = K[0, 0], K[0, 2], K[1, 2]
    alignment = 0.0
    for i in range(len(uv_C)):
        m_C = ((uv_C[i, 0] - c_u) * (1.0 / focal), (uv_C[i, 1] - c_v) * (1.0 / focal), 1.0)
        for j in range(3):
            alignment += (H[j, 0] * m_D[i, 0] + H[j, 1] * m_D[i, 1] + H[j, 2] * m_D[i, 2]
                          ) * m_C[j]
    if alignment < 0.0:
        scale = -scale
    return _SOLVED, H * scale, sigma * abs(scale), Vt


def euclidean_homography(
    uv_C: np.ndarray, uv_D: np.ndarray, camera: PinholeCamera
) -> np.ndarray:
    """H = K⁻¹ H_i K with m_C ∝ H m_D, scaled to unit middle singular value (docs/estimators.md).

    The sign makes H m_D point along m_C (positive depths), for the points given.
    """
    return PlaneHomography(uv_D, camera).estimate(uv_C)[0]
