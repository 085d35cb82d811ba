"""Fiore's (2001) linear exterior orientation (docs/estimators.md), as the paper uses.

Model points p_OP (N×3) and their normalised image rays m_i are related by ζᵢ mᵢ = R_CO p_OPᵢ +
p_CO with unknown depths ζᵢ. Writing M = [p_OP; 1] (4×N, rank r = 4 for a non-planar target,
3 for a planar one) and V₂ its null space (N×(N−r)), the depths satisfy Σᵢ ζᵢ mᵢ V₂[i, k] = 0
for every k, i.e. (V₂ᵀ ⊗ I₃)·D·ζ = 0 with D the block diagonal of the mᵢ. That fixes ζ up to
scale for N >= 6 non-planar or N >= 4 coplanar points; absolute orientation with scale
(Umeyama 1991) between ζᵢmᵢ and p_OPᵢ then gives R_CO and p_CO. Non-iterative, and exact on
noise-free data.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import LeafSystem

from drake_vs.config.camera import PinholeCamera, Target
from drake_vs.geometry import DegenerateGeometryError, normalised_pixels
from drake_vs.registry import EstimatorInfo

# Relative singular-value level below which a matrix is taken to have lost rank.
RANK_TOLERANCE = 1e-9


def model_null_space(p_OP: np.ndarray) -> tuple[np.ndarray, int]:
    """V₂ (N×(N−r)), the null space of M = [p_OPᵀ; 1ᵀ], and r = rank M (4 or 3).

    Raises:
        ValueError: for collinear or coincident points, or too few points for the rank
            (6 non-coplanar or 4 coplanar).
    """
    count = len(p_OP)
    if count < 4:
        raise ValueError(f"Fiore pose estimation needs at least 4 points, got {count}")
    M = np.vstack([p_OP.T, np.ones(count)])
    _, singular_values, Vt = np.linalg.svd(M)
    rank = int(np.sum(singular_values > RANK_TOLERANCE * singular_values[0]))
    if rank < 3:
        raise ValueError("Fiore pose estimation: the target points are collinear")
    if rank == 4 and count < 6:
        raise ValueError(
            f"Fiore pose estimation needs 6 non-coplanar points (or 4 coplanar), got {count}"
        )
    return Vt[rank:].T, rank


def absolute_orientation(P: np.ndarray, Q: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """Least-squares c, R, t with Qᵢ ≈ c R Pᵢ + t (Umeyama 1991); P, Q are N×3.

    Works for coplanar P (rank 2 after centring), thanks to the determinant correction.
    """
    P, Q = np.ascontiguousarray(P, dtype=float), np.ascontiguousarray(Q, dtype=float)
    return _align(P, P - P.mean(axis=0), Q)


@njit(cache=True)
def _align(P: np.ndarray, P0: np.ndarray, Q: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    # Umeyama's closed form, with the model's centred points P0 given. As Σ P0ᵢ = 0, the
    # cross-covariance Σ (Qᵢ − Q̄) P0ᵢᵀ needs no centring of Q.
    U, D, Vt = np.linalg.svd(Q.T @ P0)
    R = U @ Vt
    trace_DS = D[0] + D[1] + D[2]
    if np.linalg.det(R) < 0.0:  # a reflection: flip the axis of least variance
        U[:, 2] = -U[:, 2]
        R = U @ Vt
        trace_DS -= 2.0 * D[2]
    c = trace_DS / np.sum(P0 * P0)
    count = 1.0 / len(P)
    return c, R, Q.sum(axis=0) * count - c * (R @ (P.sum(axis=0) * count))


# What _fiore_pose found: a pose, undetermined depths, or depths of mixed signs.
_POSE, _SINGULAR, _BEHIND = 0, 1, 2


@njit(cache=True)
def _fiore_pose(V2T: np.ndarray, p_OP: np.ndarray, P0: np.ndarray, rays_C: np.ndarray
                ) -> tuple[int, np.ndarray, np.ndarray]:
    """(what it found, R_CO, p_CO): Fiore's depths, then absolute orientation (compiled)."""
    count, blocks = rays_C.shape[0], V2T.shape[0]
    # A[3k + j, i] = V₂[i, k] mᵢ[j], so that A ζ = Σᵢ ζᵢ mᵢ V₂[i, k] stacked over k.
    A = np.empty((3 * blocks, count))
    for k in range(blocks):
        for i in range(count):
            for j in range(3):
                A[3 * k + j, i] = V2T[k, i] * rays_C[i, j]
    _, singular_values, Vt = np.linalg.svd(A)
    if len(singular_values) < count - 1 or not (
        singular_values[count - 2] >= RANK_TOLERANCE * singular_values[0]
    ):
        return _SINGULAR, np.zeros((3, 3)), np.zeros(3)
    depths = Vt[count - 1].copy()
    if depths.sum() < 0.0:
        depths = -depths
    if depths.min() <= 0.0:
        return _BEHIND, np.zeros((3, 3)), np.zeros(3)
    scale, R_CO, scaled_p_CO = _align(p_OP, P0, depths.reshape(-1, 1) * rays_C)
    return _POSE, R_CO, scaled_p_CO * (1.0 / scale)


class FioreModel:
    """A target prepared for Fiore's method: its null space V₂ and centred points, computed
    once, so that each image costs two small SVDs (in one compiled call).

    Raises:
        ValueError: for a target that cannot determine a pose (see ``model_null_space``).
    """

    def __init__(self, p_OP: np.ndarray) -> None:
        self.p_OP = np.ascontiguousarray(p_OP, dtype=float)
        self.V2, self.rank = model_null_space(self.p_OP)
        self._V2T = np.ascontiguousarray(self.V2.T)
        self._P0 = self.p_OP - self.p_OP.mean(axis=0)

    def align(self, Q: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
        """c, R, t with Qᵢ ≈ c R p_OPᵢ + t (Umeyama)."""
        return _align(self.p_OP, self._P0, np.ascontiguousarray(Q, dtype=float))

    def pose(self, rays_C: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """R_CO (3×3) and p_CO (3,) from the points' image rays (N×3).

        Raises:
            DegenerateGeometryError: when the depths are not determined (reason
                ``singular``), or come out with mixed signs (``estimator_failed``: the
                image is inconsistent with the model, e.g. under noise).
        """
        found, R_CO, p_CO = _fiore_pose(self._V2T, self.p_OP, self._P0,
                                        np.ascontiguousarray(rays_C, dtype=float))
        if found == _SINGULAR:
            raise DegenerateGeometryError(
                "Fiore pose estimation: the point depths are not determined by this view",
                reason="singular",
            )
        if found == _BEHIND:
            raise DegenerateGeometryError(
                "Fiore pose estimation: the points cannot all be in front of the camera",
                reason="estimator_failed",
            )
        return R_CO, p_CO


def image_rays(uv: np.ndarray, camera: PinholeCamera) -> np.ndarray:
    """Rays (x, y, 1) (N×3) in C of pixel points (N×2): normalised image coordinates."""
    rays = np.ones((len(uv), 3))
    rays[:, :2] = camera.normalised(uv)
    return rays


def fiore_pose(p_OP: np.ndarray, rays_C: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """R_CO (3×3) and p_CO (3,) from model points p_OP (N×3) and their image rays in C (N×3,
    any non-zero length), by Fiore's method (docs/estimators.md). See ``FioreModel.pose``."""
    return FioreModel(p_OP).pose(rays_C)


def check_image_points(image_points: np.ndarray, count: int) -> np.ndarray:
    """The image points as N×2, or DegenerateGeometryError naming a non-finite one."""
    uv = np.asarray(image_points, dtype=float).reshape(count, 2)
    if np.isfinite(uv).all():
        return uv
    bad = int(np.flatnonzero(~np.all(np.isfinite(uv), axis=1))[0])
    raise DegenerateGeometryError(
        f"image point {bad} is not finite (behind the camera or not measured)",
        reason="point_behind_camera",
    )


class FiorePoseEstimator(LeafSystem):
    """Estimates X_CO from the image of a known target by Fiore's method (docs/estimators.md).

    Ports:

    - input ``image_points``: vector 2N, pixels [u₁, v₁, …, u_N, v_N].
    - output ``X_CO``: abstract RigidTransform, the estimated pose of the target in C.

    Args:
        camera: the intrinsics used to normalise the pixels.
        target: the model points (≥ 6 non-coplanar, or ≥ 4 coplanar).

    Raises:
        ValueError: at construction, for a target that cannot determine a pose.
    """

    def __init__(self, *, camera: PinholeCamera, target: Target) -> None:
        super().__init__()
        self._camera = camera
        self._model = FioreModel(target.p_OP)
        self._count = len(target.p_OP)
        self._intrinsics = camera.pinhole_parameters()
        self._image_points = self.DeclareVectorInputPort("image_points", 2 * self._count)
        self.DeclareAbstractOutputPort(
            "X_CO",
            lambda: AbstractValue.Make(RigidTransform()),
            self._calc_X_CO,
            prerequisites_of_calc={self._image_points.ticket()},
        )

    def _calc_X_CO(self, context, output) -> None:
        image_points = self._image_points.Eval(context)
        rays = _image_rays(image_points, *self._intrinsics)
        if rays is None:
            check_image_points(image_points, self._count)  # raises, naming the point
        R_CO, p_CO = self._model.pose(rays)
        output.set_value(RigidTransform(RotationMatrix(R_CO), p_CO))


@njit(cache=True)
def _image_rays(image_points: np.ndarray, focal: float, c_u: float, c_v: float
                ) -> np.ndarray | None:
    """``image_rays`` of pixels [u₁, v₁, …] (2N,), or None when one is not finite
    (compiled)."""
    xy = normalised_pixels(image_points, focal, c_u, c_v)
    if xy is None:
        return None
    rays = np.ones((len(xy), 3))
    rays[:, :2] = xy
    return rays


def target_has_a_model(target: Target) -> None:
    """Raise ValueError unless Fiore's model can be made of the target's points."""
    model_null_space(target.p_OP)


FiorePoseEstimator.estimator_info = EstimatorInfo(
    summary="Fiore's linear pose from the image points (docs/estimators.md)", gives="X_CO",
    make=lambda scenario, s_star: FiorePoseEstimator(camera=scenario.assumed_camera(),
                                                     target=scenario.target),
    check_target=target_has_a_model)
