"""The camera's view of the target: the CameraProjection system."""

from __future__ import annotations

import math

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import BasicVector, LeafSystem

from drake_vs.camera import PinholeCamera, Target
from drake_vs.geometry import normalised_image_points, transform_points

# Frames of noise drawn at a time; block b comes from the generator seeded by (seed, b), so a
# frame's noise depends only on the seed and the frame's index.
_NOISE_BLOCK_FRAMES = 256


def points_in_camera(X_CO: RigidTransform, p_OP: np.ndarray) -> np.ndarray:
    """p_CP (N×3) of the target points p_OP (N×3), given the pose of O in C."""
    return transform_points(X_CO.rotation().matrix(), X_CO.translation(), p_OP)


def project(camera: PinholeCamera, p_CP: np.ndarray) -> np.ndarray:
    """Pixel coordinates (N×2) of points p_CP (N×3) in the camera frame (SPEC §1).

    Points at or behind the camera (Z <= 0) have no image; their rows are NaN, and callers
    treat them as the ``point_behind_camera`` termination.
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        uv = camera.pixels(normalised_image_points(p_CP))
    uv[p_CP[:, 2] <= 0.0] = np.nan
    return uv


def points_in_cameras(R_WC: np.ndarray, p_WC: np.ndarray, p_WP: np.ndarray) -> np.ndarray:
    """p_CP (n, N, 3) for n camera poses (R_WC (n, 3, 3), p_WC (n, 3)) and N points p_WP."""
    return np.einsum("nji,nkj->nki", R_WC, p_WP[None, :, :] - p_WC[:, None, :])


def project_many(camera: PinholeCamera, p_CP: np.ndarray) -> np.ndarray:
    """Pixels (n, 2N) of points p_CP (n, N, 3); NaN for points at or behind the camera."""
    with np.errstate(divide="ignore", invalid="ignore"):
        uv = camera.pixels(p_CP[..., :2] / p_CP[..., 2:3])
    uv[p_CP[..., 2] <= 0.0] = np.nan
    return uv.reshape(len(p_CP), -1)


class _FrameNoise:
    """Seeded Gaussian pixel noise, a deterministic function of (seed, frame index)."""

    def __init__(self, std_px: float, seed: int, size: int) -> None:
        self._std, self._seed, self._size = std_px, seed, size
        self._blocks: dict[int, np.ndarray] = {}

    def __call__(self, frame: int) -> np.ndarray:
        if self._std == 0.0:
            return np.zeros(self._size)
        block, row = divmod(frame, _NOISE_BLOCK_FRAMES)
        if block not in self._blocks:
            generator = np.random.default_rng([self._seed, block])
            self._blocks[block] = generator.normal(0.0, self._std,
                                                   (_NOISE_BLOCK_FRAMES, self._size))
        return self._blocks[block][row]


class CameraProjection(LeafSystem):
    """Projects the target into a pinhole camera (SPEC §1–2), ideal or sampled and noisy.

    Ports:
        input  ``X_WC``: abstract RigidTransform, the camera pose in W.
        output ``image_points``: vector 2N, pixels [u₁, v₁, …, u_N, v_N]; NaN for a point
            at or behind the camera. With a frame period, the image taken at the last frame
            (sample and hold), plus the frame's noise.
        output ``depths``: vector N, the points' true depths Z in C, metres (continuous).

    The projection is unbounded: a feature outside the finite image keeps its (off-image)
    pixel coordinates. Whether leaving the image ends a run is ``camera.image_plane``, read by
    the simulation (SPEC §2), so the integrator never sees features vanish mid-step.

    Args:
        camera: the intrinsics.
        target: the points, in O.
        X_WO: the target's pose in W (SPEC §2: the identity).
        frame_period_s: None for a continuous ideal camera; otherwise the image is taken at
            t = 0, T, 2T, … and held, so that noise is drawn once per frame, never per
            derivative evaluation of the variable-step integrator.
        noise_std_px: standard deviation of Gaussian noise on each pixel coordinate; needs a
            frame period when non-zero.
        noise_seed: the seed; the same seed gives the same noise on every run.
    """

    def __init__(
        self,
        *,
        camera: PinholeCamera,
        target: Target,
        X_WO: RigidTransform | None = None,
        frame_period_s: float | None = None,
        noise_std_px: float = 0.0,
        noise_seed: int = 0,
    ) -> None:
        super().__init__()
        self._camera = camera
        self._p_OP = target.p_OP
        self._X_WO = X_WO if X_WO is not None else RigidTransform()
        n = len(self._p_OP)
        if not (math.isfinite(noise_std_px) and noise_std_px >= 0.0):
            raise ValueError(f"noise_std_px must be finite and >= 0, got {noise_std_px}")
        if frame_period_s is not None and not (
            math.isfinite(frame_period_s) and frame_period_s > 0.0
        ):
            raise ValueError(f"frame_period_s must be finite and > 0, got {frame_period_s}")
        if noise_std_px > 0.0 and frame_period_s is None:
            raise ValueError("pixel noise needs a frame period (frame_period_s): noise drawn "
                             "at every derivative evaluation would stall the integrator")
        self._X_WC = self.DeclareAbstractInputPort(
            "X_WC", AbstractValue.Make(RigidTransform())
        )
        if frame_period_s is None:
            self.DeclareVectorOutputPort("image_points", 2 * n, self._calc_image_points)
        else:
            self._period = frame_period_s
            self._noise = _FrameNoise(noise_std_px, noise_seed, 2 * n)
            self._frame = self.DeclareDiscreteState(BasicVector(np.zeros(2 * n)))
            self.DeclareInitializationDiscreteUpdateEvent(self._take_frame)
            self.DeclarePeriodicDiscreteUpdateEvent(frame_period_s, 0.0, self._take_frame)
            self.DeclareStateOutputPort("image_points", self._frame)
        self.DeclareVectorOutputPort("depths", n, self._calc_depths)

    def _p_CP(self, context) -> np.ndarray:
        X_CO = self._X_WC.Eval(context).InvertAndCompose(self._X_WO)
        return points_in_camera(X_CO, self._p_OP)

    def _ideal_image(self, context) -> np.ndarray:
        return project(self._camera, self._p_CP(context)).ravel()

    def _calc_image_points(self, context, output) -> None:
        output.SetFromVector(self._ideal_image(context))

    def _take_frame(self, context, discrete_state) -> None:
        frame = round(context.get_time() / self._period)
        discrete_state.get_mutable_vector(self._frame).SetFromVector(
            self._ideal_image(context) + self._noise(frame)
        )

    def _calc_depths(self, context, output) -> None:
        output.SetFromVector(self._p_CP(context)[:, 2])
