"""Camera and target descriptions (docs/setup.md), as typed configs with their pixel maths.

Both dataclasses load from YAML through ``pydrake.common.yaml.yaml_load_typed``.
"""

import dataclasses as dc

import numpy as np

from drake_vs.errors import ConfigError

IMAGE_PLANES = ("task", "finite", "infinite")


def _standard_target_points() -> list[list[float]]:
    # The standard target (docs/setup.md): the corners of a 0.5 m square in z = 0, and two
    # points out of that plane.
    return [
        [0.25, 0.25, 0.0],
        [-0.25, 0.25, 0.0],
        [-0.25, -0.25, 0.0],
        [0.25, -0.25, 0.0],
        [0.125, 0.0, 0.05],
        [-0.125, 0.125, -0.05],
    ]


@dc.dataclass
class PinholeCamera:
    """Pinhole intrinsics, by default the standard camera (docs/setup.md): f = 8 mm with 10 µm
    pixels, 1024 × 1024 image."""

    # Focal length in pixels (f / pixel pitch).
    focal_px: float = 800.0
    # Principal point (c_u, c_v) in pixels.
    principal_point_px: list[float] = dc.field(default_factory=lambda: [512.0, 512.0])
    # Image size (width, height) in pixels; the finite image is [0, width] × [0, height].
    image_size_px: list[float] = dc.field(default_factory=lambda: [1024.0, 1024.0])
    # Whether a feature leaving [0, w] × [0, h] ends a run: "finite", "infinite", or "task"
    # for the task's own choice (docs/tasks.md). Either way the projection itself is unbounded.
    image_plane: str = "task"

    def validate(self) -> None:
        """Raise ConfigError naming the first invalid field."""
        values = [self.focal_px, *self.principal_point_px, *self.image_size_px]
        if len(self.principal_point_px) != 2 or len(self.image_size_px) != 2:
            raise ConfigError("camera: principal_point_px and image_size_px need 2 values each")
        if not np.all(np.isfinite(values)):
            raise ConfigError("camera: every intrinsic must be finite")
        if self.focal_px <= 0 or min(self.image_size_px) <= 0:
            raise ConfigError("camera: focal_px and image_size_px must be positive")
        if self.image_plane not in IMAGE_PLANES:
            raise ConfigError(f"camera: unknown image_plane {self.image_plane!r}; choose one of: "
                             + ", ".join(IMAGE_PLANES))

    def pinhole_parameters(self) -> tuple[float, float, float]:
        """(f, c_u, c_v) as floats: what the compiled kernels take for the intrinsics."""
        c_u, c_v = self.principal_point_px
        return float(self.focal_px), float(c_u), float(c_v)

    @property
    def K(self) -> np.ndarray:
        """The 3×3 camera matrix."""
        c_u, c_v = self.principal_point_px
        return np.array([[self.focal_px, 0.0, c_u], [0.0, self.focal_px, c_v], [0.0, 0.0, 1.0]])

    def pixels(self, xy: np.ndarray) -> np.ndarray:
        """u = f·x + c_u, v = f·y + c_v of normalised points, N×2 → N×2 (docs/conventions.md)."""
        return xy * self.focal_px + np.asarray(self.principal_point_px)

    def normalised(self, uv: np.ndarray) -> np.ndarray:
        """Inverse of ``pixels``."""
        c_u, c_v = self.principal_point_px
        return (uv - (c_u, c_v)) * (1.0 / self.focal_px)

    def inside_image(self, uv: np.ndarray) -> bool:
        """Whether every pixel point (N×2) lies in the finite image [0, w] × [0, h]."""
        width, height = self.image_size_px
        u, v = uv[:, 0], uv[:, 1]
        return bool(np.all((u >= 0.0) & (u <= width) & (v >= 0.0) & (v <= height)))


@dc.dataclass
class Target:
    """The observed points, in the object frame O, in metres (the standard target of docs/setup.md
    by default)."""

    # The target's points p_OP in O, metres, one [x, y, z] each; by default the standard
    # target (docs/setup.md): the corners of a 0.5 m square in z = 0, then two points out of
    # that plane.
    points_O: list[list[float]] = dc.field(default_factory=_standard_target_points)
    # Indices into points_O (from 0) of at least 4 coplanar points, for the homography
    # estimator; by default the standard target's four corners.
    plane_point_indices: list[int] = dc.field(default_factory=lambda: [0, 1, 2, 3])

    def validate(self) -> None:
        """Raise ConfigError unless there is at least one finite 3-D point."""
        points = np.asarray(self.points_O, dtype=float)
        if points.ndim != 2 or points.shape[1] != 3 or len(points) == 0:
            raise ConfigError("target: points_O must be a non-empty list of [x, y, z] points")
        if not np.all(np.isfinite(points)):
            raise ConfigError("target: every point coordinate must be finite")


    @property
    def p_OP(self) -> np.ndarray:
        """The points as an N×3 array."""
        return np.asarray(self.points_O, dtype=float)

    def plane_points(self) -> np.ndarray:
        """The indices of the coplanar points, checked: at least 4 distinct, coplanar.

        Raises:
            ConfigError: naming what is wrong.
        """
        indices = np.asarray(self.plane_point_indices, dtype=int)
        count = len(self.points_O)
        if len(indices) < 4 or len(set(indices.tolist())) != len(indices):
            raise ConfigError("target: plane_point_indices must name at least 4 distinct points")
        if np.any((indices < 0) | (indices >= count)):
            raise ConfigError(f"target: plane_point_indices must be in 0..{count - 1}")
        points = self.p_OP[indices]
        singular_values = np.linalg.svd(points - points.mean(axis=0), compute_uv=False)
        if singular_values[2] > 1e-9 * singular_values[0]:
            raise ConfigError("target: the points of plane_point_indices are not coplanar")
        if singular_values[1] <= 1e-9 * singular_values[0]:
            raise ConfigError("target: the points of plane_point_indices are collinear")
        return indices
