"""Image-based visual servoing (docs/laws/ibvs.md; Hutchinson, Hager and Corke 1996;
Chaumette 1998): V_C = −λ L̂⁺ (s − s*), s the normalised image points.

Its task error is e = s − s* (2N), and the law is linear in λ, V_C(λ) = λ V_C(1). The error
obeys ė = L V_C = −λ L L̂⁺ e: with L̂ = L at the true current depths and three points (L square
and invertible) e(t) = e(0) e^(−λt) exactly; with more points only e's part in the range of L
decays so.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from pydrake.math import RigidTransform

from drake_vs.config.camera import PinholeCamera, Target
from drake_vs.config.scenario import IBVS_DEPTH_MODES
from drake_vs.control.goal import image_law_arguments
from drake_vs.control.image_based import ImageBasedController, desired_view
from drake_vs.geometry import (
    compiled_interaction_matrix,
    compiled_least_squares,
    full_rank_solution,
)
from drake_vs.registry import LawInfo

# The depth modes, as a scenario names them (ibvs_depth).
DEPTH_MODES = IBVS_DEPTH_MODES


def ibvs_interaction_matrix(xy: np.ndarray, Z: np.ndarray, xy_star: np.ndarray,
                            Z_star: np.ndarray, depth_mode: str) -> np.ndarray:
    """L̂ (2N×6): at the current points and depths ("current"), at the goal's ("desired"),
    or the mean of the two, ½ (L(s, Z) + L(s*, Z*)) ("mean", Malis 2004)."""
    return _interaction_matrix(
        np.ascontiguousarray(xy, dtype=float), np.ascontiguousarray(Z, dtype=float),
        np.ascontiguousarray(xy_star, dtype=float), np.ascontiguousarray(Z_star, dtype=float),
        _mode(depth_mode))


def _mode(depth_mode: str) -> int:
    if depth_mode not in DEPTH_MODES:
        raise ValueError(f"unknown depth mode {depth_mode!r}; choose one of: "
                         + ", ".join(DEPTH_MODES))
    return DEPTH_MODES.index(depth_mode)


@njit(cache=True)
def _interaction_matrix(xy: np.ndarray, Z: np.ndarray, xy_star: np.ndarray,
                        Z_star: np.ndarray, mode: int) -> np.ndarray:
    """ibvs_interaction_matrix, the depth mode given by its index in DEPTH_MODES."""
    if mode == 0:
        return compiled_interaction_matrix(xy, Z)
    if mode == 1:
        return compiled_interaction_matrix(xy_star, Z_star)
    return 0.5 * (compiled_interaction_matrix(xy, Z)
                  + compiled_interaction_matrix(xy_star, Z_star))


@njit(cache=True)
def _ibvs_velocity(xy: np.ndarray, Z: np.ndarray, xy_star: np.ndarray, Z_star: np.ndarray,
                   gain: float, mode: int) -> tuple[int, np.ndarray]:
    """(rank of L̂, V_C = −λ L̂⁺ (s − s*)) (compiled; see ibvs_velocity)."""
    L = _interaction_matrix(xy, Z, xy_star, Z_star, mode)
    rank, V_C = compiled_least_squares(L, (xy - xy_star).ravel())
    return rank, -gain * V_C


def ibvs_velocity(xy: np.ndarray, Z: np.ndarray, xy_star: np.ndarray, Z_star: np.ndarray,
                  gain: float, depth_mode: str = "current") -> np.ndarray:
    """V_C = −λ L̂⁺ (s − s*) (docs/laws/ibvs.md).

    Args:
        xy, xy_star: current and desired normalised image points (N×2).
        Z, Z_star: their depths (N,), metres.
        gain: λ, 1/s.
        depth_mode: which interaction matrix, see ``ibvs_interaction_matrix``.

    Raises:
        DegenerateGeometryError: (``singular``) when L̂ loses rank (e.g. collinear points).
    """
    rank, V_C = _ibvs_velocity(
        np.ascontiguousarray(xy, dtype=float), np.ascontiguousarray(Z, dtype=float),
        np.ascontiguousarray(xy_star, dtype=float), np.ascontiguousarray(Z_star, dtype=float),
        float(gain), _mode(depth_mode))
    return full_rank_solution(rank, V_C, what="the IBVS interaction matrix")


def ibvs_error(xy: np.ndarray, xy_star: np.ndarray) -> np.ndarray:
    """IBVS's task error e = s − s* (2N,), the normalised image points (N×2 each) stacked as
    [x₁ − x₁*, y₁ − y₁*, …] (docs/laws/ibvs.md)."""
    return (np.asarray(xy, dtype=float) - xy_star).ravel()


class IbvsController(ImageBasedController):
    """IBVS: ``image_points`` + ``depths`` → ``V_C``, and ``error`` (2N) by
    :func:`ibvs_error` (ports as ImageBasedController).

    Args:
        X_OD: the goal pose (gives s* and Z*).
        gain: λ in 1/s.
        camera, target: the intrinsics and the target.
        depth_mode: "current" (the true current depths), "desired" or "mean".
    """

    def __init__(self, *, X_OD: RigidTransform, gain: float = 1.0,
                 camera: PinholeCamera | None = None, target: Target | None = None,
                 desired_image_points_px: np.ndarray | None = None,
                 depth_mode: str = "current") -> None:
        _mode(depth_mode)  # refuses an unknown one
        super().__init__(X_OD=X_OD, gain=gain, camera=camera, target=target,
                         desired_image_points_px=desired_image_points_px)
        self.depth_mode = depth_mode

    def velocity(self, context, xy: np.ndarray, Z: np.ndarray) -> np.ndarray:
        return ibvs_velocity(xy, Z, self.xy_star, self.Z_star, self.gain, self.depth_mode)

    def error(self, context, xy: np.ndarray, Z: np.ndarray) -> np.ndarray:
        return ibvs_error(xy, self.xy_star)


def _for_scenario(scenario) -> IbvsController:
    return IbvsController(**image_law_arguments(scenario), depth_mode=scenario.ibvs_depth)


def _stacked_matrix(scenario, xy: np.ndarray, Z: np.ndarray, x: float, y: float
                    ) -> np.ndarray:
    """The stacked L of the scenario's depth mode."""
    xy_star, Z_star = desired_view(scenario.goal_pose(), scenario.target)
    return ibvs_interaction_matrix(xy, Z, xy_star, Z_star, scenario.ibvs_depth)


IbvsController.law_info = LawInfo(
    title="IBVS", summary="image-based visual servoing (docs/laws/ibvs.md)",
    make=_for_scenario, colour="#9467bd", marker="v",  # tab:purple
    interaction_matrix=_stacked_matrix, camera_path="image")
