"""A pose estimator from outside drake-vs: Fiore's (2001) linear exterior orientation, as
drake-vs's own ``fiore`` estimator computes it (docs/estimators.md), so that its answer is
known: the same pose, and the same runs (docs/own-law.md).

The pattern to copy: the estimate as a plain function of the image, and a thin
``LeafSystem`` with the one input ``image_points`` and the output ``X_CO`` (or
``homography``).
"""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import LeafSystem

from drake_vs.config.camera import PinholeCamera, Target
from drake_vs.estimation.fiore import FioreModel, check_image_points, image_rays


def example_fiore_pose(image_points: np.ndarray, camera: PinholeCamera,
                       model: FioreModel) -> RigidTransform:
    """X_CO, the target's pose in the camera, from its image by Fiore's method.

    Args:
        image_points: pixels [u₁, v₁, …, u_N, v_N] (2N,).
        camera: the intrinsics that normalise the pixels.
        model: the target's N model points, prepared for Fiore's method.

    Raises:
        DegenerateGeometryError: for a non-finite image point, or a view that does not
            determine the pose; a run ends with its reason (docs/metrics.md).
    """
    uv = check_image_points(image_points, len(model.p_OP))
    R_CO, p_CO = model.pose(image_rays(uv, camera))
    return RigidTransform(RotationMatrix(R_CO), p_CO)


class ExampleFiore(LeafSystem):
    """``image_points`` → ``X_CO`` by :func:`example_fiore_pose`.

    Ports:

    - input ``image_points``: vector 2N, pixels.
    - output ``X_CO``: abstract RigidTransform, the estimated pose of the target in C.

    Args:
        camera: the intrinsics the estimator believes in (drake-vs passes the scenario's,
            calibration errors included).
        target: the target's model points (6 or more non-coplanar, or 4 or more coplanar).

    Raises:
        ValueError: for a target that cannot determine a pose.
    """

    def __init__(self, *, camera: PinholeCamera, target: Target) -> None:
        super().__init__()
        self._camera = camera
        self._model = FioreModel(target.p_OP)
        self._image_points = self.DeclareVectorInputPort("image_points", 2 * len(target.p_OP))
        self.DeclareAbstractOutputPort(
            "X_CO", lambda: AbstractValue.Make(RigidTransform()), self._calc_X_CO,
            prerequisites_of_calc={self._image_points.ticket()})

    def _calc_X_CO(self, context, output) -> None:
        output.set_value(example_fiore_pose(self._image_points.Eval(context), self._camera,
                                            self._model))
