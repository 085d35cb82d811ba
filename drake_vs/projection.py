"""The camera's view of the target: the CameraProjection system."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from drake_vs.camera import PinholeCamera, Target
from drake_vs.geometry import normalised_image_points, transform_points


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


class CameraProjection(LeafSystem):
    """Projects the target into an ideal pinhole camera (SPEC §1–2).

    Ports:
        input  ``X_WC``: abstract RigidTransform, the camera pose in W.
        output ``image_points``: vector 2N, pixels [u₁, v₁, …, u_N, v_N]; NaN for a point
            at or behind the camera.
        output ``depths``: vector N, the points' depths Z in C, metres.

    The projection is unbounded: a feature outside the finite image keeps its (off-image)
    pixel coordinates. Whether leaving the image ends a run is ``camera.image_plane``, read by
    the simulation (SPEC §2), so the integrator never sees features vanish mid-step.

    Args:
        camera: the intrinsics.
        target: the points, in O.
        X_WO: the target's pose in W (SPEC §2: the identity).
    """

    def __init__(
        self,
        *,
        camera: PinholeCamera,
        target: Target,
        X_WO: RigidTransform | None = None,
    ) -> None:
        super().__init__()
        self._camera = camera
        self._p_OP = target.p_OP
        self._X_WO = X_WO if X_WO is not None else RigidTransform()
        n = len(self._p_OP)
        self._X_WC = self.DeclareAbstractInputPort(
            "X_WC", AbstractValue.Make(RigidTransform())
        )
        self.DeclareVectorOutputPort("image_points", 2 * n, self._calc_image_points)
        self.DeclareVectorOutputPort("depths", n, self._calc_depths)

    def _p_CP(self, context) -> np.ndarray:
        X_CO = self._X_WC.Eval(context).InvertAndCompose(self._X_WO)
        return points_in_camera(X_CO, self._p_OP)

    def _calc_image_points(self, context, output) -> None:
        output.SetFromVector(project(self._camera, self._p_CP(context)).ravel())

    def _calc_depths(self, context, output) -> None:
        output.SetFromVector(self._p_CP(context)[:, 2])
