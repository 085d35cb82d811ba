"""The image of a sphere, an ellipse, in closed form (docs/camera-realism.md#rendered-images):
where a rendered dot's centroid falls, off the projection of its centre."""

import dataclasses as dc

import numpy as np

from drake_vs.config.camera import PinholeCamera


def dot_diameters_px(focal_px: float, radius_m: float, depths: np.ndarray) -> np.ndarray:
    """Each sphere's diameter in the image, px, at these depths: 2 f R / Z (its minor axis,
    to first order in R / Z)."""
    return 2.0 * focal_px * radius_m / np.asarray(depths, dtype=float)


@dc.dataclass(frozen=True)
class SphereImage:
    """The ellipse that is a sphere's image: centres (N×2 px), semi-axes along the radial
    direction and across it (N, px) and the radial unit directions (N×2)."""

    centre: np.ndarray
    semi_major: np.ndarray
    semi_minor: np.ndarray
    direction: np.ndarray

    def half_extent(self) -> np.ndarray:
        """Half the ellipse's width in u and its height in v (N×2, px)."""
        d_u, d_v = self.direction[:, 0], self.direction[:, 1]
        a2, b2 = self.semi_major ** 2, self.semi_minor ** 2
        return np.sqrt(np.column_stack([a2 * d_u ** 2 + b2 * d_v ** 2,
                                        a2 * d_v ** 2 + b2 * d_u ** 2]))


def sphere_image(p_CS: np.ndarray, radius_m: float, camera: PinholeCamera) -> SphereImage:
    """The images of spheres of radius R centred at p_CS (N×3, in C, in front of it).

    A sphere's silhouette is a cone about the ray to its centre with half-angle
    α = asin(R/d); the plane z = 1 cuts it in an ellipse whose major axis lies on the radial
    line, from tan(θ−α) to tan(θ+α) (θ: the ray's angle to the optical axis). So its centre
    is at (tan(θ+α) + tan(θ−α))/2 = sin 2θ / (cos 2θ + cos 2α), not at tan θ where the
    sphere's centre projects (the perspective bias of a dot's centroid), and its semi-axes are
    sin α cos α / (cos²θ − sin²α) and sin α / √(cos²θ − sin²α), in normalised units.
    """
    p_CS = np.atleast_2d(np.asarray(p_CS, dtype=float))
    distance = np.linalg.norm(p_CS, axis=1)
    radial = np.linalg.norm(p_CS[:, :2], axis=1)
    theta = np.arctan2(radial, p_CS[:, 2])
    alpha = np.arcsin(np.clip(radius_m / distance, 0.0, 1.0))
    centre = np.sin(2 * theta) / (np.cos(2 * theta) + np.cos(2 * alpha))
    direction = np.divide(p_CS[:, :2], radial[:, None], out=np.tile([1.0, 0.0], (len(p_CS), 1)),
                          where=radial[:, None] > 0)
    spread = np.cos(theta) ** 2 - np.sin(alpha) ** 2
    return SphereImage(camera.pixels(centre[:, None] * direction),
                       camera.focal_px * np.sin(alpha) * np.cos(alpha) / spread,
                       camera.focal_px * np.sin(alpha) / np.sqrt(spread), direction)


def sphere_image_centre(p_CS: np.ndarray, radius_m: float, camera: PinholeCamera) -> np.ndarray:
    """The centre (u, v) px of each sphere's image (N×3 centres p_CS → N×2; see
    ``sphere_image``)."""
    return sphere_image(p_CS, radius_m, camera).centre
