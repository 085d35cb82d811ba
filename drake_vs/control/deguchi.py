"""Deguchi's decoupled law (docs/laws/deguchi.md; Deguchi 1998): translation on the shortest
path, rotation by the image Jacobian, v = λ p_CD, ω = L_ω⁺ (−λ (s − s*) − L_v v), with L
stacked over all points at their true depths (as the paper evaluates it).

Its task error is e = (p_CD, s − s*) (3 + 2N): the translation it drives straight, as PBVS,
and the normalised image error that the rotation reduces in the least-squares sense
(``deguchi_error``). The law is linear in λ, V_C(λ) = λ V_C(1): v = λ p_CD, and ω = L_ω⁺ b
with b linear in λ and v.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform

from drake_vs.config.camera import PinholeCamera, Target
from drake_vs.control.goal import image_law_arguments
from drake_vs.control.image_based import ImageBasedController
from drake_vs.geometry import (
    compiled_interaction_matrix,
    compiled_least_squares,
    full_rank_solution,
    stacked_interaction_matrix,
)
from drake_vs.registry import LawInfo


def deguchi_velocity(xy: np.ndarray, Z: np.ndarray, xy_star: np.ndarray, p_CD: np.ndarray,
                     gain: float) -> np.ndarray:
    """V_C of Deguchi's law (docs/laws/deguchi.md).

    Args:
        xy, xy_star: current and desired normalised image points (N×2).
        Z: the current depths (N,), metres.
        p_CD: the goal's position in C (from a pose estimate), metres.
        gain: λ, 1/s.

    Raises:
        DegenerateGeometryError: (``singular``) when L_ω (2N×3) loses rank.
    """
    rank, V_C = _deguchi_velocity(
        np.ascontiguousarray(xy, dtype=float), np.ascontiguousarray(Z, dtype=float),
        np.ascontiguousarray(xy_star, dtype=float), np.ascontiguousarray(p_CD, dtype=float),
        float(gain))
    full_rank_solution(rank, V_C[3:], what="Deguchi's rotation Jacobian L_ω")
    return V_C


@njit(cache=True)
def _deguchi_velocity(xy: np.ndarray, Z: np.ndarray, xy_star: np.ndarray, p_CD: np.ndarray,
                      gain: float) -> tuple[int, np.ndarray]:
    """(rank of L_ω, V_C) of deguchi_velocity (compiled): v = λ p_CD, then ω by least squares
    on the image error's rate −λ (s − s*) − L_v v."""
    L = compiled_interaction_matrix(xy, Z)
    v = gain * p_CD
    target_rate = -gain * (xy - xy_star).ravel() - np.ascontiguousarray(L[:, :3]) @ v
    rank, w = compiled_least_squares(np.ascontiguousarray(L[:, 3:]), target_rate)
    return rank, np.concatenate((v, w))


def deguchi_error(xy: np.ndarray, xy_star: np.ndarray, p_CD: np.ndarray) -> np.ndarray:
    """Deguchi's task error e = (p_CD, s − s*) (3 + 2N,): metres, then the normalised image
    error [x₁ − x₁*, y₁ − y₁*, …] (docs/laws/deguchi.md)."""
    return np.concatenate([np.asarray(p_CD, dtype=float),
                           (np.asarray(xy, dtype=float) - xy_star).ravel()])


class DeguchiController(ImageBasedController):
    """Deguchi's law: ``image_points`` + ``depths`` + ``X_CO`` → ``V_C``, and ``error``
    (3 + 2N) by :func:`deguchi_error`.

    Ports: those of ImageBasedController (its ``error`` of size 3 + 2N), and

    - input ``X_CO``: abstract RigidTransform, the pose estimate that gives p_CD.

    Args:
        X_OD: the goal pose (gives s* and, with X_CO, p_CD = X_CO X_OD).
        gain: λ in 1/s.
        camera, target: the intrinsics and the target.
    """

    def __init__(self, *, X_OD: RigidTransform, gain: float = 1.0,
                 camera: PinholeCamera | None = None, target: Target | None = None,
                 desired_image_points_px: np.ndarray | None = None) -> None:
        super().__init__(X_OD=X_OD, gain=gain, camera=camera, target=target,
                         desired_image_points_px=desired_image_points_px)
        self._X_CO = self.DeclareAbstractInputPort("X_CO", AbstractValue.Make(RigidTransform()))

    def velocity(self, context, xy: np.ndarray, Z: np.ndarray) -> np.ndarray:
        p_CD = self._X_CO.Eval(context).multiply(self.X_OD.translation())
        return deguchi_velocity(xy, Z, self.xy_star, p_CD, self.gain)

    def error_size(self) -> int:
        return 3 + 2 * self.count

    def error(self, context, xy: np.ndarray, Z: np.ndarray) -> np.ndarray:
        p_CD = self._X_CO.Eval(context).multiply(self.X_OD.translation())
        return deguchi_error(xy, self.xy_star, p_CD)


def _rotation_matrix(scenario, xy: np.ndarray, Z: np.ndarray, x: float, y: float
                     ) -> np.ndarray:
    """L_ω: the rotation columns of the stacked interaction matrix."""
    return stacked_interaction_matrix(xy, Z)[:, 3:]


DeguchiController.law_info = LawInfo(
    title="Deguchi",
    summary="Deguchi (1998): shortest-path translation, image-Jacobian rotation "
            "(docs/laws/deguchi.md)",
    make=lambda scenario: DeguchiController(**image_law_arguments(scenario)),
    estimators=("fiore", "true-pose", "refined"),
    colour="#2ca02c", marker="^",  # tab:green
    interaction_matrix=_rotation_matrix)
