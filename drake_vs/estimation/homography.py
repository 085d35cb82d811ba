"""Plane homography between the desired and the current view, and its decomposition (SPEC §3
law 3, the paper's Sec. V, eq. 10–11).

For points on a plane with unit normal n_D and distance d* from the goal camera D,
p_C = H p_D with the Euclidean homography H = R_CD + (p_CD / d*) n_Dᵀ. It is estimated from
pixel correspondences by the normalised DLT (Hartley), made Euclidean as H = K⁻¹ H_i K and
scaled to unit middle singular value, then decomposed by the SVD method of Faugeras and
Lustman (1988), in the form of Ma, Soatto, Košecká and Sastry (2004, §5.3), into four
candidates; the points-in-front test keeps two, a reference normal chooses one.
"""

from __future__ import annotations

import dataclasses as dc

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from drake_vs.camera import PinholeCamera
from drake_vs.estimation.fiore import check_image_points
from drake_vs.geometry import DegenerateGeometryError, skew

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


def _hartley_normalisation(points: np.ndarray) -> np.ndarray:
    """T (3×3) moving points (N×2) to zero mean and mean distance √2 from the origin."""
    mean = points.mean(axis=0)
    spread = np.mean(np.linalg.norm(points - mean, axis=1))
    if not spread > 0.0:
        raise DegenerateGeometryError("homography: the image points coincide", reason="singular")
    s = np.sqrt(2.0) / spread
    return np.array([[s, 0.0, -s * mean[0]], [0.0, s, -s * mean[1]], [0.0, 0.0, 1.0]])


def dlt_homography(uv_from: np.ndarray, uv_to: np.ndarray) -> np.ndarray:
    """The normalised-DLT homography G (3×3) with uv_to ∝ G uv_from (both N×2, N >= 4).

    Raises:
        DegenerateGeometryError: (``singular``) for fewer than 4 points, or points of which
            three or more are collinear so that G is not determined.
    """
    count = len(uv_from)
    if count < 4:
        raise DegenerateGeometryError(
            f"homography: needs at least 4 coplanar points, got {count}", reason="singular"
        )
    T_from, T_to = _hartley_normalisation(uv_from), _hartley_normalisation(uv_to)
    a = uv_from @ T_from[:2, :2].T + T_from[:2, 2]
    b = uv_to @ T_to[:2, :2].T + T_to[:2, 2]
    rows = np.zeros((2 * count, 9))
    ones = np.ones(count)
    homogeneous = np.column_stack([a, ones])
    rows[0::2, 3:6] = -homogeneous
    rows[0::2, 6:9] = b[:, 1:2] * homogeneous
    rows[1::2, 0:3] = homogeneous
    rows[1::2, 6:9] = -b[:, 0:1] * homogeneous
    _, singular_values, Vt = np.linalg.svd(rows)
    if singular_values[7] < RANK_TOLERANCE * singular_values[0]:
        raise DegenerateGeometryError(
            "homography: not determined (collinear image points)", reason="singular"
        )
    G = Vt[-1].reshape(3, 3)
    return np.linalg.solve(T_to, G @ T_from)


def euclidean_homography(
    uv_C: np.ndarray, uv_D: np.ndarray, camera: PinholeCamera
) -> np.ndarray:
    """H = K⁻¹ H_i K with m_C ∝ H m_D, scaled to unit middle singular value (SPEC §3 law 3).

    The sign makes H m_D point along m_C (positive depths), for the points given.
    """
    K = camera.K
    H = np.linalg.solve(K, dlt_homography(uv_D, uv_C) @ K)
    H /= np.linalg.svd(H, compute_uv=False)[1]
    m_D = np.column_stack([camera.normalised(uv_D), np.ones(len(uv_D))])
    m_C = np.column_stack([camera.normalised(uv_C), np.ones(len(uv_C))])
    return H if np.sum(np.einsum("ij,ij->i", m_D @ H.T, m_C)) > 0.0 else -H


def _closest_rotation(M: np.ndarray) -> np.ndarray:
    U, _, Vt = np.linalg.svd(M)
    return U @ np.diag([1.0, 1.0, np.sign(np.linalg.det(U @ Vt))]) @ Vt


def decompose_homography(
    H: np.ndarray, *, normal_if_rotation: np.ndarray | None = None
) -> list[HomographyDecomposition]:
    """All decompositions H = R + t nᵀ of a unit-middle-singular-value H (Faugeras–Lustman).

    Returns four candidates (two (R, t, n) and their (R, −t, −n) twins). When H is a pure
    rotation within ``PURE_ROTATION_TOLERANCE`` (at the goal, or under a rotation about the
    camera centre) the normal is undetermined: the one candidate is (closest rotation to H,
    t = 0, ``normal_if_rotation`` or (0, 0, 1)), so the result stays continuous there.
    """
    _, sigma, Vt = np.linalg.svd(H)
    if sigma[0] - sigma[2] < PURE_ROTATION_TOLERANCE:
        n = np.array([0.0, 0.0, 1.0]) if normal_if_rotation is None else normal_if_rotation
        return [HomographyDecomposition(_closest_rotation(H), np.zeros(3), n)]
    if np.linalg.det(Vt) < 0.0:
        Vt = -Vt  # V ∈ SO(3), so that the frames built below are rotations
    v1, v2, v3 = Vt
    s1, s3 = sigma[0] ** 2, sigma[2] ** 2
    a, b = np.sqrt(max(1.0 - s3, 0.0)), np.sqrt(max(s1 - 1.0, 0.0))
    norm = np.sqrt(s1 - s3)
    candidates = []
    for u in ((a * v1 + b * v3) / norm, (a * v1 - b * v3) / norm):
        U = np.column_stack([v2, u, skew(v2) @ u])
        Hv2, Hu = H @ v2, H @ u
        W = np.column_stack([Hv2, Hu, skew(Hv2) @ Hu])
        R = W @ U.T
        n = skew(v2) @ u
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
    valid = [c for c in candidates if in_front(c, m_D)]
    if not valid:
        raise DegenerateGeometryError(
            "homography: no decomposition puts the plane in front of the camera",
            reason="point_behind_camera",
        )
    return max(valid, key=lambda c: float(c.n_D @ n_reference))


class HomographyEstimator(LeafSystem):
    """Estimates and decomposes the homography from the desired to the current view.

    Ports:
        input  ``image_points``: vector 2N, pixels, all the target's points; the coplanar
            ones are taken by ``plane_point_indices``.
        output ``homography``: abstract HomographyEstimate (H, R_CD, p_CD/d*, n_D).

    The candidate is chosen by its normal: the one closest to the normal chosen at the end
    of the previous integrator step (time consistency), starting from ``prior_normal_D``.

    Args:
        camera: the intrinsics K.
        desired_image_points: the goal image, pixels (2N,) for all the target's points.
        plane_point_indices: which points are coplanar (at least 4).
        prior_normal_D: an estimate of the plane normal in the goal view (SPEC §2: the
            fronto-parallel (0, 0, 1)).
    """

    def __init__(
        self,
        *,
        camera: PinholeCamera,
        desired_image_points: np.ndarray,
        plane_point_indices: list[int],
        prior_normal_D: np.ndarray | None = None,
    ) -> None:
        super().__init__()
        self._camera = camera
        self._count = len(desired_image_points) // 2
        self._plane = np.asarray(plane_point_indices, dtype=int)
        if len(self._plane) < 4:
            raise ValueError("homography: needs at least 4 coplanar points")
        self._uv_D = desired_image_points.reshape(-1, 2)[self._plane]
        self._m_D = np.column_stack([camera.normalised(self._uv_D), np.ones(len(self._plane))])
        prior = np.array([0.0, 0.0, 1.0]) if prior_normal_D is None else prior_normal_D
        self._prior = np.asarray(prior, dtype=float) / np.linalg.norm(prior)
        self._image_points = self.DeclareVectorInputPort("image_points", 2 * self._count)
        self._normal_state = self.DeclareAbstractState(AbstractValue.Make(self._prior.copy()))
        self.DeclareAbstractOutputPort(
            "homography",
            lambda: AbstractValue.Make(
                HomographyEstimate(np.eye(3), HomographyDecomposition(np.eye(3), np.zeros(3),
                                                                      self._prior))
            ),
            self._calc_homography,
            prerequisites_of_calc={self._image_points.ticket(),
                                   self.abstract_state_ticket(self._normal_state)},
        )
        self.DeclarePerStepUnrestrictedUpdateEvent(self._remember_normal)

    def estimate(self, image_points: np.ndarray, n_reference: np.ndarray) -> HomographyEstimate:
        """The estimate for one image (2N,), choosing the normal closest to n_reference."""
        uv_C = check_image_points(image_points, self._count)[self._plane]
        H = euclidean_homography(uv_C, self._uv_D, self._camera)
        candidates = decompose_homography(H, normal_if_rotation=n_reference)
        return HomographyEstimate(H, select_decomposition(candidates, self._m_D, n_reference))

    def _calc_homography(self, context, output) -> None:
        n_reference = context.get_abstract_state(self._normal_state).get_value()
        output.set_value(self.estimate(self._image_points.Eval(context), n_reference))

    def _remember_normal(self, context, state) -> None:
        estimate = self.get_output_port().Eval(context)
        state.get_mutable_abstract_state(self._normal_state).set_value(
            estimate.decomposition.n_D.copy()
        )
