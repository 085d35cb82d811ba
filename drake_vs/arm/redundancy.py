"""Redundancy resolution: a joint-limit avoidance in the null space of the camera's task, on
numpy arrays (a 7-joint arm has one joint velocity the camera's 6 degrees of freedom leave
free).

- Gradient projection (Liégeois 1977): q̇ = q̇_main + P z, with P the projector onto the null
  space of the camera Jacobian J, so that J q̇ = J q̇_main: the camera does not feel z.
- The large projection operator (Marey and Chaumette 2010, IROS, "New strategies for
  avoiding robot joint limits"), applied to the norm of the commanded twist V_C
  (the arm's mapping does not see the law's error e; V_C is its task): only the progress
  along V_C is kept, which leaves n − 1 directions to z instead of n − 6.
- The secondary task z: a joint-limit avoidance in the spirit of Marey and Chaumette
  (Sec. IV), zero inside a safe band of each joint's range and pushing back beyond it.
"""

from __future__ import annotations

import numpy as np


def smooth_step(x: np.ndarray | float) -> np.ndarray:
    """s(x) = 3x² − 2x³ on [0, 1], 0 below and 1 above: C¹, from 0 to 1."""
    x = np.clip(np.asarray(x, dtype=float), 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def null_space_projector(J: np.ndarray) -> np.ndarray:
    """P = I − V₁V₁ᵀ (n × n), V₁ the right singular vectors of J's m = rows(J) largest
    singular values.

    With J of full row rank P is the orthogonal projector onto J's null space (J P = 0,
    P = Pᵀ = P²). Unlike I − J⁺J it keeps rank n − m through a singularity, where J⁺ drops a
    direction. For n ≤ m it is zero.

    Args:
        J: (m, n) the Jacobian.
    """
    return row_space_complement(np.linalg.svd(J, full_matrices=False)[2])


def row_space_complement(Vt: np.ndarray) -> np.ndarray:
    """I − V₁V₁ᵀ from V₁ᵀ = ``Vt``, the rows of a thin SVD's right factor (k × n, k =
    min(m, n)): ``null_space_projector`` from an SVD already computed."""
    return np.eye(Vt.shape[1]) - Vt.T @ Vt


def joint_limit_task(q: np.ndarray, lower: np.ndarray, upper: np.ndarray, *,
                     activation: float = 0.1, smoothing: float = 0.3,
                     gain: float = 2.0) -> np.ndarray:
    """The secondary joint velocity z (n,), rad/s, of a joint-limit avoidance.

    Per joint, with range Δᵢ = upperᵢ − lowerᵢ, the safe band is
    [lowerᵢ + ρΔᵢ, upperᵢ − ρΔᵢ] (ρ = ``activation``); dᵢ is how far qᵢ lies beyond it
    (signed: positive above, negative below, 0 inside), and

        zᵢ = −gain · dᵢ · s(abs(dᵢ) / (ρ₁ ρ Δᵢ))

    with s the smooth step (``smooth_step``) and ρ₁ = ``smoothing``: z is continuous, zero in
    the band, and pushes each joint back towards it, at the full rate gain · dᵢ once the joint
    is ρ₁ρΔᵢ beyond the band.

    Args:
        q, lower, upper: (n,) joint positions and limits, rad.
        activation: ρ ∈ (0, 0.5), the band's margin as a fraction of the range.
        smoothing: ρ₁ ∈ (0, 1], the width of the blend as a fraction of that margin.
        gain: 1/s.
    """
    q, lower, upper = (np.asarray(v, dtype=float) for v in (q, lower, upper))
    margin = activation * (upper - lower)
    beyond = (np.maximum(q - (upper - margin), 0.0)
              + np.minimum(q - (lower + margin), 0.0))
    return -gain * beyond * smooth_step(np.abs(beyond) / (smoothing * margin))


def gradient_projection(J: np.ndarray, q_dot_main: np.ndarray, z: np.ndarray, *,
                        P: np.ndarray | None = None) -> np.ndarray:
    """q̇ = q̇_main + P z (Liégeois 1977), P = ``null_space_projector(J)``: with J of full
    row rank, J q̇ = J q̇_main exactly.

    Args:
        J: (m, n) the camera Jacobian.
        q_dot_main: (n,) the main task's joint velocity (rad/s).
        z: (n,) the secondary task's joint velocity (rad/s).
        P: J's null-space projector, when the caller has it already.
    """
    return q_dot_main + (null_space_projector(J) if P is None else P) @ z


def twist_norm_switch(norm: float, low: float, high: float) -> float:
    """λ(‖V_C‖): 0 at or below ``low``, 1 at or above ``high``, the smooth step between."""
    return float(smooth_step((norm - low) / (high - low)))


def large_projection(J: np.ndarray, V_C: np.ndarray, q_dot_main: np.ndarray,
                     z: np.ndarray, *, switch_low: float = 1e-3,
                     switch_high: float = 1e-2, P: np.ndarray | None = None) -> np.ndarray:
    """q̇ = q̇_main + P_lambda z, Marey and Chaumette's large projection operator on ‖V_C‖.

    With J_V = V_Cᵀ J / ‖V_C‖ (1 × n), the projector P_V = I − J_Vᵀ J_V / (J_V J_Vᵀ) (rank
    n − 1) keeps ‖V_C‖'s rate: V_Cᵀ J P_V = 0. It is undefined at V_C = 0, so near
    convergence it gives way to the classical P (``null_space_projector``), as Marey and
    Chaumette do:

        P_lambda = λ P_V + (1 − λ) P,   λ = ``twist_norm_switch(‖V_C‖, switch_low, switch_high)``.

    Then V_Cᵀ J q̇ = V_Cᵀ J q̇_main (the progress along the commanded twist is kept; the
    camera gives up the sideways motion), and at or below ``switch_low`` J q̇ = J q̇_main.
    At V_C = 0, or where V_C is orthogonal to J's range (J_V = 0), P alone is used.

    Args:
        J: (6, n) the camera Jacobian.
        V_C: (6,) the commanded camera twist [v; ω], in C.
        q_dot_main, z: (n,) the main and secondary joint velocities (rad/s).
        switch_low, switch_high: the thresholds of ‖V_C‖ (mixed units, as V_C's norm).
        P: J's null-space projector, when the caller has it already.
    """
    P = null_space_projector(J) if P is None else P
    norm = float(np.linalg.norm(V_C))
    lam = twist_norm_switch(norm, switch_low, switch_high) if norm > 0.0 else 0.0
    if lam == 0.0:
        return q_dot_main + P @ z
    J_V = (V_C @ J) / norm
    J_V_squared = float(J_V @ J_V)
    if not J_V_squared > 1e-24:
        return q_dot_main + P @ z
    P_V = np.eye(len(J_V)) - np.outer(J_V, J_V) / J_V_squared
    return q_dot_main + (lam * P_V + (1.0 - lam) * P) @ z
