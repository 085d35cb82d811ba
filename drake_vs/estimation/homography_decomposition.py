"""The decomposition of a Euclidean plane homography H = R_CD + (p_CD / d*) n_Dᵀ (the
paper's Sec. V, eq. 11; docs/estimators.md): the SVD method of Faugeras and Lustman (1988),
in the form of Ma, Soatto, Košecká and Sastry (2004, §5.3), gives four candidates; the
points-in-front test keeps two, a reference normal chooses one.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from drake_vs.estimation.homography import HomographyDecomposition
from drake_vs.geometry import DegenerateGeometryError

# σ₁ − σ₃ of the unit-middle-singular-value H below which it is taken as a pure rotation
# (p_CD / d* = 0), where the decomposition's singular vectors are undefined.
PURE_ROTATION_TOLERANCE = 1e-9


@njit(cache=True)
def _closest_rotation(M: np.ndarray) -> np.ndarray:
    U, _, Vt = np.linalg.svd(M)
    D = np.eye(3)
    D[2, 2] = np.sign(np.linalg.det(U @ Vt))
    return U @ D @ Vt


@njit(cache=True)
def _decompose(H: np.ndarray, sigma: np.ndarray, Vt: np.ndarray
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(R (k, 3, 3), t (k, 3), n (k, 3)) of decompose_homography's candidates (compiled);
    k = 1 for a pure rotation, with a zero normal for the caller to fill."""
    sigma_1, sigma_3 = sigma[0], sigma[2]
    if sigma_1 - sigma_3 < PURE_ROTATION_TOLERANCE:
        return (_closest_rotation(H).reshape(1, 3, 3), np.zeros((1, 3)), np.zeros((1, 3)))
    V = np.ascontiguousarray(Vt) if np.linalg.det(Vt) >= 0.0 else -Vt
    # (V ∈ SO(3) now, so that the frames built below are rotations.)
    v1, v2, v3 = V[0].copy(), V[1].copy(), V[2].copy()
    s1, s3 = sigma_1 * sigma_1, sigma_3 * sigma_3
    norm = np.sqrt(s1 - s3)
    a, b = np.sqrt(max(1.0 - s3, 0.0)) / norm, np.sqrt(max(s1 - 1.0, 0.0)) / norm
    Rs, ts, ns = np.empty((4, 3, 3)), np.empty((4, 3)), np.empty((4, 3))
    Hv2 = H @ v2
    for k in range(2):
        u = a * v1 + b * v3 if k == 0 else a * v1 - b * v3
        # R maps the orthonormal frame (v2, u, v2 × u) onto (Hv2, Hu, Hv2 × Hu).
        Hu = H @ u
        n = np.cross(v2, u)
        U = np.empty((3, 3))
        U[0], U[1], U[2] = v2, u, n
        W = np.empty((3, 3))
        W[:, 0], W[:, 1], W[:, 2] = Hv2, Hu, np.cross(Hv2, Hu)
        R = W @ U
        t = (H - R) @ n
        Rs[2 * k], ts[2 * k], ns[2 * k] = R, t, n
        Rs[2 * k + 1], ts[2 * k + 1], ns[2 * k + 1] = R, -t, -n
    return Rs, ts, ns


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
    H = np.ascontiguousarray(H, dtype=float)
    if singular_values_and_Vt is None:
        _, sigma, Vt = np.linalg.svd(H)
    else:
        sigma, Vt = singular_values_and_Vt
    Rs, ts, ns = _decompose(H, np.ascontiguousarray(sigma, dtype=float),
                            np.ascontiguousarray(Vt, dtype=float))
    if len(Rs) == 1:
        n = np.array([0.0, 0.0, 1.0]) if normal_if_rotation is None else normal_if_rotation
        return [HomographyDecomposition(Rs[0], ts[0], n)]
    return [HomographyDecomposition(R, t, n) for R, t, n in zip(Rs, ts, ns, strict=True)]


def in_front(candidate: HomographyDecomposition, m_D: np.ndarray) -> bool:
    """The points-in-front test: n_Dᵀ m_D > 0 for every desired image ray m_D (N×3)."""
    return bool(np.all(m_D @ candidate.n_D > 0.0))


@njit(cache=True)
def _choose(n_D: np.ndarray, m_D: np.ndarray, n_reference: np.ndarray) -> int:
    """The index of the normal (rows of n_D) in front of every ray m_D whose dot product with
    n_reference is largest (the first of equals), or −1 when none is in front (compiled)."""
    chosen, best = -1, -np.inf
    for k in range(len(n_D)):
        if np.all(m_D @ n_D[k] > 0.0):
            closeness = n_D[k] @ n_reference
            if closeness > best:
                chosen, best = k, closeness
    return chosen


def _none_in_front() -> DegenerateGeometryError:
    return DegenerateGeometryError(
        "homography: no decomposition puts the plane in front of the camera",
        reason="estimator_failed",
    )


def select_decomposition(
    candidates: list[HomographyDecomposition], m_D: np.ndarray, n_reference: np.ndarray
) -> HomographyDecomposition:
    """The candidate in front of the desired view whose normal is closest to n_reference.

    Raises:
        DegenerateGeometryError: (``estimator_failed``) when no candidate passes the test.
    """
    chosen = _choose(np.array([c.n_D for c in candidates], dtype=float),
                     np.ascontiguousarray(m_D, dtype=float),
                     np.ascontiguousarray(n_reference, dtype=float))
    if chosen < 0:
        raise _none_in_front()
    return candidates[chosen]


@njit(cache=True)
def decompose_with_normal(H: np.ndarray, n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(R, t) of H ≈ R + t nᵀ for a given unit normal n: R ∈ SO(3) the closest rotation to
    H (I − n nᵀ) on the plane's directions (Procrustes), and t = (H − R) n (compiled).

    Exact when n is the plane's normal, and continuous as t → 0, where it gives the rotation
    H itself: the decomposition to fall back on when Faugeras–Lustman's candidates, whose
    normals come from H's singular vectors, are undetermined (H near a rotation under noise).
    """
    P = np.eye(3) - np.outer(n, n)
    R = _closest_rotation(H @ P)
    return R, (H - R) @ n


def decompose_and_select(H: np.ndarray, sigma: np.ndarray, Vt: np.ndarray, m_D: np.ndarray,
                         n_reference: np.ndarray) -> HomographyDecomposition:
    """``select_decomposition(decompose_homography(H, normal_if_rotation=n_reference,
    singular_values_and_Vt=(σ, Vᵀ)), m_D, n_reference)``, in compiled steps; when no
    candidate puts the plane in front (near a pure rotation under noise), the decomposition
    with the normal n_reference (``decompose_with_normal``).

    Raises:
        DegenerateGeometryError: (``estimator_failed``) when n_reference itself does not put
            the plane in front.
    """
    Rs, ts, ns = _decompose(H, sigma, Vt)
    if len(Rs) == 1:
        ns = n_reference.reshape(1, 3)
    chosen = _choose(ns, m_D, n_reference)
    if chosen >= 0:
        return HomographyDecomposition(Rs[chosen], ts[chosen], ns[chosen].copy())
    if not np.all(m_D @ n_reference > 0.0):
        raise _none_in_front()
    R, t = decompose_with_normal(np.ascontiguousarray(H, dtype=float), n_reference)
    return HomographyDecomposition(R, t, n_reference.copy())
