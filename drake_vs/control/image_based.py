"""The shared shape of the laws that act on image points (and their depths)."""

from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from drake_vs.config.camera import PinholeCamera, Target
from drake_vs.control.pose_based import check_gain
from drake_vs.estimation.fiore import check_image_points
from drake_vs.geometry import normalised_pixels


def desired_view(X_OD: RigidTransform, target: Target) -> tuple[np.ndarray, np.ndarray]:
    """(xy* (N×2) normalised, Z* (N,) depths) of the target seen from the goal pose."""
    p_DP = X_OD.inverse().multiply(target.p_OP.T).T
    if np.any(p_DP[:, 2] <= 0.0):
        raise ValueError("the goal pose must see every target point in front of the camera")
    return p_DP[:, :2] / p_DP[:, 2:3], p_DP[:, 2]


class ImageBasedController(LeafSystem):
    """A controller with inputs ``image_points`` and ``depths`` and outputs ``V_C`` and
    ``error``.

    Ports:

    - input ``image_points``: vector 2N, pixels [u₁, v₁, …, u_N, v_N].
    - input ``depths``: vector N, the points' depths in C, metres (the true depths, as
      Gans et al. 2003 and the paper use for the image Jacobian).
    - output ``V_C``: vector 6, the commanded twist [v (m/s); ω (rad/s)] in C.
    - output ``error``: vector ``error_size()`` (2N unless a law says otherwise), the law's
      task error e, zero at the goal (docs/laws/index.md). Declared when the subclass gives
      ``error``; computed only when evaluated, apart from ``V_C``.

    Subclasses give the law in ``velocity(context, xy, Z)`` and its error in
    ``error(context, xy, Z)``, with xy the normalised image points (N×2) and Z the depths
    (N,); ``self.xy_star`` and ``self.Z_star`` hold the goal view.

    Args:
        X_OD: the goal pose of the camera in the target frame (gives the desired image).
        gain: λ in 1/s.
        camera: the intrinsics that normalise the pixels (the assumed ones).
        target: the target points, in O.
        desired_image_points_px: the goal image in pixels (2N,), as the camera took it; by
            default the exact projection at X_OD.
    """

    def __init__(self, *, X_OD: RigidTransform, gain: float = 1.0,
                 camera: PinholeCamera | None = None, target: Target | None = None,
                 desired_image_points_px: np.ndarray | None = None) -> None:
        super().__init__()
        self._camera = camera if camera is not None else PinholeCamera()
        target = target if target is not None else Target()
        self.gain = check_gain(gain)
        self.X_OD = X_OD
        self.xy_star, self.Z_star = desired_view(X_OD, target)
        if desired_image_points_px is not None:  # the goal image as taken, then normalised
            self.xy_star = self._camera.normalised(
                np.asarray(desired_image_points_px, dtype=float).reshape(-1, 2))
        self.count = len(self.Z_star)
        self._intrinsics = self._camera.pinhole_parameters()
        self._image_points = self.DeclareVectorInputPort("image_points", 2 * self.count)
        self._depths = self.DeclareVectorInputPort("depths", self.count)
        self.DeclareVectorOutputPort("V_C", 6, self._calc_V_C,
                                     prerequisites_of_calc={self.all_input_ports_ticket()})
        if type(self).error is not ImageBasedController.error:
            self.DeclareVectorOutputPort("error", self.error_size(), self._calc_error,
                                         prerequisites_of_calc={self.all_input_ports_ticket()})

    def _normalised_points(self, context) -> np.ndarray:
        image_points = self._image_points.Eval(context)
        xy = normalised_pixels(image_points, *self._intrinsics)
        if xy is None:
            check_image_points(image_points, self.count)  # raises, naming the point
        return xy

    def _calc_V_C(self, context, output) -> None:
        xy = self._normalised_points(context)
        output.SetFromVector(self.velocity(context, xy, self._depths.Eval(context)))

    def _calc_error(self, context, output) -> None:
        xy = self._normalised_points(context)
        output.SetFromVector(self.error(context, xy, self._depths.Eval(context)))

    def velocity(self, context, xy: np.ndarray, Z: np.ndarray) -> np.ndarray:
        """The law's twist V_C (6,) for normalised image points xy (N×2) at depths Z (N,)."""
        raise NotImplementedError

    def error_size(self) -> int:
        """The size of the law's error e (``self.count`` is N)."""
        return 2 * self.count

    def error(self, context, xy: np.ndarray, Z: np.ndarray) -> np.ndarray:
        """The law's task error e (``error_size()``,) for normalised image points xy (N×2) at
        depths Z (N,)."""
        raise NotImplementedError
