"""The camera's view of the target: the CameraProjection system."""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from drake_vs.config.camera import PinholeCamera, Target
from drake_vs.geometry import rotation_of_unit_quaternion, transform_points

# Frames of noise drawn at a time; block b comes from the generator seeded by (seed, b), so a
# frame's noise depends only on the seed and the frame's index.
_NOISE_BLOCK_FRAMES = 256


def points_in_camera(X_CO: RigidTransform, p_OP: np.ndarray) -> np.ndarray:
    """p_CP (N×3) of the target points p_OP (N×3), given the pose of O in C."""
    return transform_points(X_CO.rotation().matrix(), X_CO.translation(), p_OP)


def project(camera: PinholeCamera, p_CP: np.ndarray) -> np.ndarray:
    """Pixel coordinates (N×2) of points p_CP (N×3) in the camera frame (docs/conventions.md).

    Points at or behind the camera (Z <= 0) have no image; their rows are NaN, and callers
    treat them as the ``point_behind_camera`` termination.
    """
    uv, _ = pixels_and_depths(np.ascontiguousarray(p_CP, dtype=float),
                              *camera.pinhole_parameters())
    return uv.reshape(-1, 2)


@njit(cache=True)
def pixels_and_depths(p_CP: np.ndarray, focal: float, c_u: float, c_v: float
                      ) -> tuple[np.ndarray, np.ndarray]:
    """(pixels [u₁, v₁, …] (2N,), depths Z (N,)) of points p_CP (N×3) in the camera frame:
    u = f X/Z + c_u, v = f Y/Z + c_v, NaN at or behind the camera (compiled; ``project``)."""
    count = len(p_CP)
    uv, Z = np.empty(2 * count), p_CP[:, 2].copy()
    for i in range(count):
        if Z[i] > 0.0:
            uv[2 * i] = p_CP[i, 0] / Z[i] * focal + c_u
            uv[2 * i + 1] = p_CP[i, 1] / Z[i] * focal + c_v
        else:
            uv[2 * i], uv[2 * i + 1] = np.nan, np.nan
    return uv, Z


def points_in_cameras(R_WC: np.ndarray, p_WC: np.ndarray, p_WP: np.ndarray) -> np.ndarray:
    """p_CP (n, N, 3) for n camera poses (R_WC (n, 3, 3), p_WC (n, 3)) and N points p_WP."""
    return np.einsum("nji,nkj->nki", R_WC, p_WP[None, :, :] - p_WC[:, None, :])


def project_many(camera: PinholeCamera, p_CP: np.ndarray) -> np.ndarray:
    """Pixels (n, 2N) of points p_CP (n, N, 3); NaN for points at or behind the camera."""
    with np.errstate(divide="ignore", invalid="ignore"):
        uv = camera.pixels(p_CP[..., :2] / p_CP[..., 2:3])
    uv[p_CP[..., 2] <= 0.0] = np.nan
    return uv.reshape(len(p_CP), -1)


@njit(cache=True)
def _image_and_depths(R_CO: np.ndarray, p_CO: np.ndarray, p_OP: np.ndarray, focal: float,
                      c_u: float, c_v: float) -> tuple[np.ndarray, np.ndarray]:
    """``pixels_and_depths`` of the points p_OP seen from a camera at X_CO (compiled)."""
    p_CP = np.empty((len(p_OP), 3))
    for i in range(len(p_OP)):
        a, b, c = p_OP[i, 0], p_OP[i, 1], p_OP[i, 2]
        for j in range(3):
            p_CP[i, j] = R_CO[j, 0] * a + R_CO[j, 1] * b + R_CO[j, 2] * c + p_CO[j]
    return pixels_and_depths(p_CP, focal, c_u, c_v)


class FrameNoise:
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
    """Projects the target into a pinhole camera (docs/conventions.md), with optional pixel noise.

    Ports:

    - input ``X_WC``: abstract RigidTransform, the camera pose in W.
    - output ``image_points``: vector 2N, pixels [u₁, v₁, …, u_N, v_N]; NaN for a point
      at or behind the camera; plus, with noise, the noise of the current frame.
    - output ``depths``: vector N, the points' true depths Z in C, metres.

    The projection is unbounded: a feature outside the finite image keeps its (off-image)
    pixel coordinates. Whether leaving the image ends a run is ``camera.image_plane``, read by
    the simulation (docs/setup.md), so the integrator never sees features vanish mid-step.

    Noise is a function of the frame index k = ⌊t / T⌋ and the seed: constant within a
    frame and the same on every run. The servo loop samples this output with a
    ZeroOrderHold of period T, so noise is drawn once per frame, never per derivative
    evaluation of the variable-step integrator.

    Args:
        camera: the (true) intrinsics.
        target: the points, in O.
        X_WO: the target's pose in W (the identity in the standard set-up).
        noise_std_px: standard deviation of Gaussian noise on each pixel coordinate.
        frame_period_s: T, needed when there is noise.
        noise_seed: the seed.
    """

    def __init__(
        self,
        *,
        camera: PinholeCamera,
        target: Target,
        X_WO: RigidTransform | None = None,
        noise_std_px: float = 0.0,
        frame_period_s: float | None = None,
        noise_seed: int = 0,
    ) -> None:
        super().__init__()
        self._camera = camera
        self._p_OP = np.ascontiguousarray(target.p_OP, dtype=float)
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
        self._period = frame_period_s
        self._intrinsics = camera.pinhole_parameters()
        self._last_key: bytes | None = None
        self._last_image = (np.zeros(2 * n), np.zeros(n))
        self._noise = FrameNoise(noise_std_px, noise_seed, 2 * n) if noise_std_px else None
        self._X_WC = self.DeclareAbstractInputPort(
            "X_WC", AbstractValue.Make(RigidTransform())
        )
        self.DeclareVectorOutputPort("image_points", 2 * n, self._calc_image_points)
        self.DeclareVectorOutputPort("depths", n, self._calc_depths)

    def _image(self, context) -> tuple[np.ndarray, np.ndarray]:
        # Both outputs need p_CP: the image and the depths are kept for the last camera pose
        # seen, a pure function of the input, so that evaluating both costs one projection.
        X_WC = self._X_WC.Eval(context)
        key = X_WC.GetAsMatrix34().tobytes()
        if key != self._last_key:
            self._last_key = key
            X_CO = X_WC.InvertAndCompose(self._X_WO)
            self._last_image = _image_and_depths(X_CO.rotation().matrix(), X_CO.translation(),
                                                 self._p_OP, *self._intrinsics)
        return self._last_image

    def frame_index(self, t: float) -> int:
        """k = ⌊t / T⌋, robust to the rounding of sample times k T."""
        return math.floor(t / self._period + 1e-9)

    def _calc_image_points(self, context, output) -> None:
        uv = self._image(context)[0]
        if self._noise is not None:
            uv = uv + self._noise(self.frame_index(context.get_time()))
        output.SetFromVector(uv)

    def _calc_depths(self, context, output) -> None:
        output.SetFromVector(self._image(context)[1])


def ideal_image(state: np.ndarray, camera: PinholeCamera, p_WP: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
    """(pixels (2N,), depths (N,)) of points p_WP seen from a camera state [q_WC, p_WC]."""
    return state_image(np.ascontiguousarray(state, dtype=float),
                        np.ascontiguousarray(p_WP, dtype=float), *camera.pinhole_parameters())


@njit(cache=True)
def state_image(state: np.ndarray, p_WP: np.ndarray, focal: float, c_u: float, c_v: float
                ) -> tuple[np.ndarray, np.ndarray]:
    """``ideal_image`` compiled, on the pinhole parameters: for compiled callers."""
    w, x, y, z = state[0], state[1], state[2], state[3]
    scale = 1.0 / np.sqrt(w * w + x * x + y * y + z * z)
    R_WC = rotation_of_unit_quaternion(w * scale, x * scale, y * scale, z * scale)
    return pixels_and_depths((p_WP - state[4:7]) @ R_WC, focal, c_u, c_v)
