"""The HomographyEstimator system: the plane homography from the goal view to the current
one, decomposed, with its plane normal kept consistent in time (the paper's Sec. V)."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from drake_vs.config.camera import PinholeCamera, Target
from drake_vs.estimation.fiore import check_image_points
from drake_vs.estimation.homography import (
    HomographyDecomposition,
    HomographyEstimate,
    PlaneHomography,
)
from drake_vs.estimation.homography_decomposition import decompose_and_select
from drake_vs.registry import EstimatorInfo


class HomographyEstimator(LeafSystem):
    """Estimates and decomposes the homography from the desired to the current view.

    Ports:

    - input ``image_points``: vector 2N, pixels, all the target's points; the coplanar
      ones are taken by ``plane_point_indices``.
    - output ``homography``: abstract HomographyEstimate (H, R_CD, p_CD/d*, n_D).

    The candidate is chosen by its normal: the one closest to the normal chosen at the end
    of the previous integrator step (time consistency), starting from ``prior_normal_D``.

    Args:
        camera: the intrinsics K.
        desired_image_points: the goal image, pixels (2N,) for all the target's points.
        plane_point_indices: which points are coplanar (at least 4).
        prior_normal_D: an estimate of the plane normal in the goal view (the
            standard set-up's fronto-parallel (0, 0, 1)).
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
        self._homography = PlaneHomography(desired_image_points.reshape(-1, 2)[self._plane],
                                           camera)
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
        H, sigma, Vt = self._homography.estimate(uv_C)
        return HomographyEstimate(
            H, decompose_and_select(H, sigma, Vt, self._homography.m_D, n_reference))

    def _calc_homography(self, context, output) -> None:
        n_reference = context.get_abstract_state(self._normal_state).get_value()
        output.set_value(self.estimate(self._image_points.Eval(context), n_reference))

    def _remember_normal(self, context, state) -> None:
        estimate = self.get_output_port().Eval(context)
        state.get_mutable_abstract_state(self._normal_state).set_value(
            estimate.decomposition.n_D.copy()
        )


def _target_has_a_plane(target: Target) -> None:
    target.plane_points()


HomographyEstimator.estimator_info = EstimatorInfo(
    summary="the plane homography from the image points, decomposed (docs/estimators.md)",
    gives="homography",
    make=lambda scenario, s_star: HomographyEstimator(
        camera=scenario.assumed_camera(), desired_image_points=s_star,
        plane_point_indices=scenario.target.plane_points().tolist()),
    check_target=_target_has_a_plane)
