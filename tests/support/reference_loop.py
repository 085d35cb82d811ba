"""Independent plain-numpy/scipy reference of the visual-servoing closed loop.

Used by tests and benchmarks to cross-check the Drake implementation in ``drake_vs``.
It shares no code with that package on purpose: it uses only numpy and scipy, a rotation
matrix state (not a quaternion) and ``scipy.integrate.solve_ivp`` (RK45, Dormand-Prince).

What it follows, from the project's docs:

- the conventions (docs/conventions.md): monogram notation, camera frame (+z optical axis,
  +x right, +y down), pinhole projection, twist V_C = [v; w] expressed in C with
  pdot_WC = R_WC v and Rdot_WC = R_WC [w]x, and the point interaction matrix L;
- the standard set-up (docs/setup.md): 800 px focal length, 1024 x 1024 image, principal
  point (512, 512), the six target points, W = O, goal X_OD = (I, (0, 0, -1.5));
- the PBVS and shortest-path position-based laws (docs/laws/pbvs.md,
  docs/laws/shortest-path.md), using the true pose;
- ``time_to_convergence_s`` (docs/metrics.md): located by a terminal event function (witness)
  on the mean pixel error, never rounded to a step;
- the initial poses of the five tasks (docs/tasks.md).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

FOCAL_PX = 800.0
PRINCIPAL_POINT = np.array([512.0, 512.0])
IMAGE_SIZE = (1024, 1024)

#: Target points in O (= W), metres, one per row (docs/setup.md).
TARGET_POINTS_O = np.array(
    [
        [-0.25, -0.25, 0.0],
        [0.25, -0.25, 0.0],
        [0.25, 0.25, 0.0],
        [-0.25, 0.25, 0.0],
        [0.125, 0.0, 0.05],
        [-0.125, 0.125, -0.05],
    ]
)

#: Goal camera pose in O (= W): fronto-parallel, 1.5 m in front of the target.
X_OD = np.eye(4)
X_OD[:3, 3] = [0.0, 0.0, -1.5]
X_WD = X_OD.copy()

TASKS = (
    "optical-axis-rotation",
    "optical-axis-translation",
    "y-axis-rotation",
    "feature-plane-rotation",
    "general-motion",
)
METHODS = ("pbvs", "shortest-path")


# --------------------------------------------------------------------------- geometry
def rot_z(deg: float) -> np.ndarray:
    """Homogeneous rotation about z by ``deg`` degrees (counter-clockwise positive)."""
    a = np.deg2rad(deg)
    c, s = np.cos(a), np.sin(a)
    X = np.eye(4)
    X[:3, :3] = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
    return X


def rot_y(deg: float) -> np.ndarray:
    """Homogeneous rotation about y by ``deg`` degrees (counter-clockwise positive)."""
    a = np.deg2rad(deg)
    c, s = np.cos(a), np.sin(a)
    X = np.eye(4)
    X[:3, :3] = [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
    return X


def trans(x: float, y: float, z: float) -> np.ndarray:
    """Homogeneous pure translation."""
    X = np.eye(4)
    X[:3, 3] = [x, y, z]
    return X


def inv_pose(X: np.ndarray) -> np.ndarray:
    """Inverse of a rigid homogeneous transform."""
    R, p = X[:3, :3], X[:3, 3]
    Xi = np.eye(4)
    Xi[:3, :3] = R.T
    Xi[:3, 3] = -R.T @ p
    return Xi


def make_pose(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Assemble a 4x4 homogeneous transform from R and p."""
    X = np.eye(4)
    X[:3, :3] = R
    X[:3, 3] = p
    return X


def skew(w: np.ndarray) -> np.ndarray:
    """Cross-product matrix [w]x."""
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def orthonormalize(R: np.ndarray) -> np.ndarray:
    """Nearest rotation matrix (SVD projection onto SO(3))."""
    U, _, Vt = np.linalg.svd(R)
    D = np.diag([1.0, 1.0, np.sign(np.linalg.det(U @ Vt))])
    return U @ D @ Vt


def theta_u(R: np.ndarray) -> np.ndarray:
    """Axis-angle vector theta*u of a rotation matrix (theta in [0, pi])."""
    return Rotation.from_matrix(R).as_rotvec()


def project_px(X_WC: np.ndarray) -> np.ndarray:
    """Pixel image [u1, v1, ..., u6, v6] of the target seen from X_WC (W = O)."""
    X_CO = inv_pose(X_WC)
    p_CP = TARGET_POINTS_O @ X_CO[:3, :3].T + X_CO[:3, 3]
    uv = FOCAL_PX * p_CP[:, :2] / p_CP[:, 2:3] + PRINCIPAL_POINT
    return uv.reshape(-1)


#: Desired image features s* (projection at the goal pose), pixels.
S_STAR_PX = project_px(X_WD)


def mean_pixel_error(image_points: np.ndarray) -> float:
    """Mean over the points of ||s_i - s_i*|| in pixels."""
    d = (np.asarray(image_points) - S_STAR_PX).reshape(-1, 2)
    return float(np.mean(np.linalg.norm(d, axis=1)))


# ------------------------------------------------------------------------------ tasks
def initial_pose(task: str, amount: float) -> np.ndarray:
    """Initial camera pose X_WC(0) for a task of docs/tasks.md (degrees or metres)."""
    if task == "optical-axis-rotation":
        return X_WD @ rot_z(amount)
    if task == "optical-axis-translation":
        return X_WD @ trans(0.0, 0.0, amount)
    if task == "y-axis-rotation":
        return X_WD @ rot_y(amount)
    if task == "feature-plane-rotation":
        return rot_y(amount) @ X_WD
    if task == "general-motion":
        return rot_y(amount) @ X_WD @ rot_z(amount)
    raise ValueError(f"unknown task {task!r}; valid: {', '.join(TASKS)}")


# ----------------------------------------------------------------------- control laws
def pbvs_twist(X_WC: np.ndarray, *, gain: float = 1.0) -> np.ndarray:
    """PBVS (docs/laws/pbvs.md): v = gain p_CD, w = gain theta*u(R_CD)."""
    X_CD = inv_pose(X_WC) @ X_OD
    return gain * np.concatenate([X_CD[:3, 3], theta_u(X_CD[:3, :3])])


def shortest_path_twist(X_WC: np.ndarray, *, gain: float = 1.0) -> np.ndarray:
    """The shortest-path law (docs/laws/shortest-path.md): straight camera path and straight
    object-origin image path."""
    X_CO = inv_pose(X_WC)
    X_CD = X_CO @ X_OD
    X, Y, Z = X_CO[:3, 3]
    if Z == 0.0:
        raise ValueError("shortest-path law singular: object origin at depth Z = 0")
    x, y = X / Z, Y / Z
    v = gain * X_CD[:3, 3]
    w_z = gain * theta_u(X_CD[:3, :3])[2]
    L_v = np.array([[-1.0 / Z, 0.0, x / Z], [0.0, -1.0 / Z, y / Z]])
    L_wxy = np.array([[x * y, -(1.0 + x * x)], [1.0 + y * y, -x * y]])
    L_wz = np.array([y, -x])
    rhs = -gain * np.array([x, y]) - L_v @ v - L_wz * w_z
    w_xy = np.linalg.solve(L_wxy, rhs)
    return np.concatenate([v, w_xy, [w_z]])


LAWS: dict[str, Callable[..., np.ndarray]] = {
    "pbvs": pbvs_twist,
    "shortest-path": shortest_path_twist,
}


# -------------------------------------------------------------------------- the loop
def state_from_pose(X_WC: np.ndarray) -> np.ndarray:
    """12-vector state [p_WC, R_WC row-major]."""
    return np.concatenate([X_WC[:3, 3], X_WC[:3, :3].reshape(-1)])


def pose_from_state(x: np.ndarray) -> np.ndarray:
    """4x4 X_WC from the state, re-orthonormalising R_WC."""
    return make_pose(orthonormalize(np.reshape(x[3:12], (3, 3))), x[:3])


def closed_loop_rhs(law: Callable[..., np.ndarray], gain: float) -> Callable:
    """State derivative f(t, x): pdot = R v, Rdot = R [w]x, with V_C = law(X_WC)."""

    def rhs(_t: float, x: np.ndarray) -> np.ndarray:
        X_WC = pose_from_state(x)
        R = X_WC[:3, :3]
        V = law(X_WC, gain=gain)
        return np.concatenate([R @ V[:3], (R @ skew(V[3:])).reshape(-1)])

    return rhs


def convergence_event(convergence_px: float, terminal: bool) -> Callable:
    """Witness g(t, x) = mean pixel error - convergence_px, crossing downwards."""

    def g(_t: float, x: np.ndarray) -> float:
        return mean_pixel_error(project_px(pose_from_state(x))) - convergence_px

    g.terminal = terminal  # type: ignore[attr-defined]
    g.direction = -1.0  # type: ignore[attr-defined]
    return g


def simulate(
    method: str,
    task: str,
    amount: float,
    *,
    gain: float = 1.0,
    horizon: float = 30.0,
    rtol: float = 1e-4,
    atol: float = 1e-6,
    max_step: float = 0.1,
    convergence_px: float = 1.0,
    stop_at_convergence: bool = True,
    dense: bool = False,
    law: Callable[..., np.ndarray] | None = None,
) -> dict[str, Any]:
    """Integrate the closed loop of ``method`` on ``task``/``amount`` with RK45.

    ``law``, if given, is the twist function ``law(X_WC, gain=...)`` to use instead of
    ``LAWS[method]`` (``method`` then only names it); tests/support/reference_laws.py passes
    its image-based laws so.
    """
    if law is None:
        if method not in LAWS:
            raise ValueError(f"unknown method {method!r}; valid: {', '.join(METHODS)}")
        law = LAWS[method]
    X0 = initial_pose(task, amount)
    event = convergence_event(convergence_px, stop_at_convergence)
    already = mean_pixel_error(project_px(X0)) < convergence_px
    sol = solve_ivp(
        closed_loop_rhs(law, gain),
        (0.0, horizon),
        state_from_pose(X0),
        method="RK45",
        rtol=rtol,
        atol=atol,
        max_step=max_step,
        events=None if already else event,
        dense_output=dense,
    )
    poses = [pose_from_state(x) for x in sol.y.T]
    t_conv: float | None = 0.0 if already else None
    if not already and sol.t_events[0].size:
        t_conv = float(sol.t_events[0][0])
    return {
        "t": sol.t,
        "p_WC": np.array([X[:3, 3] for X in poses]),
        "R_WC": np.array([X[:3, :3] for X in poses]),
        "image_points": np.array([project_px(X) for X in poses]),
        "time_to_convergence_s": t_conv,
        "t_end": float(sol.t[-1]),
        "X_WC_end": poses[-1],
        "nfev": int(sol.nfev),
        "sol": sol,
    }
