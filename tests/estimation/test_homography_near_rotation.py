"""The homography's decomposition near a pure rotation (docs/estimators.md): with the normal
given it is exact and continuous as the translation vanishes, and the homography laws keep
converging under pixel noise, where Faugeras–Lustman's normals are undetermined."""

import itertools

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from drake_vs import run_task
from drake_vs.estimation.homography_decomposition import (
    decompose_and_select,
    decompose_with_normal,
)
from drake_vs.geometry import DegenerateGeometryError


def random_plane_homography(rng, translation_scale: float):
    R = Rotation.from_rotvec(rng.normal(0.0, 0.5, 3)).as_matrix()
    n = rng.normal(size=3)
    n /= np.linalg.norm(n)
    t = translation_scale * rng.normal(size=3)
    return R, t, n, R + np.outer(t, n)


def test_exact_with_the_plane_normal(rng):
    for _ in range(200):
        R, t, n, H = random_plane_homography(rng, 0.3)
        R_found, t_found = decompose_with_normal(H, n)
        np.testing.assert_allclose(R_found, R, atol=1e-12)
        np.testing.assert_allclose(t_found, t, atol=1e-12)


def test_continuous_as_the_translation_vanishes(rng):
    """At t = 0 it is the rotation itself, and the error in R grows linearly with a small
    error in the normal times |t|: no jump as t → 0 (where the singular vectors that
    Faugeras–Lustman's method needs are undefined)."""
    R, t, n, _ = random_plane_homography(rng, 1.0)
    wrong_n = n + 0.05 * rng.normal(size=3)
    wrong_n /= np.linalg.norm(wrong_n)
    errors = []
    for scale in (1e-1, 1e-2, 1e-3, 1e-6, 0.0):
        H = R + scale * np.outer(t, n)
        R_found, t_found = decompose_with_normal(H, wrong_n)
        errors.append(np.linalg.norm(R_found - R))
        np.testing.assert_allclose(t_found, scale * t,
                                   atol=0.2 * scale * np.linalg.norm(t) + 1e-15)
    assert errors[-1] < 1e-14
    assert all(later < earlier for earlier, later in itertools.pairwise(errors))
    assert errors[2] < 1e-2 * errors[0] * 1.5


@pytest.mark.parametrize(("law", "task", "amount", "noise", "seed"), [
    ("hybrid", "optical-axis-rotation", 90.0, 0.25, 0),
    ("hybrid", "optical-axis-rotation", 10.0, 0.25, 2),
    ("2.5d", "general-motion", 30.0, 2.0, 3),
])
def test_homography_laws_converge_under_noise(law, task, amount, noise, seed):
    """Starts where the run ended at once before ("no decomposition puts the plane in front
    of the camera", near a pure rotation)."""
    result = run_task(law, task, amount,
                      sensor={"noise_std_px": noise, "frame_period_s": 1 / 30,
                              "noise_seed": seed})
    assert result.metrics.termination == "converged", result.termination_message


def test_an_estimate_that_fails_is_the_estimators_failure_not_the_geometrys():
    # Desired-view rays m_D that no candidate normal (nor the reference) puts the plane in
    # front of: the points would have to lie on both sides of the plane.
    rng = np.random.default_rng(3)
    _, _, n, H = random_plane_homography(rng, 0.2)
    sigma, Vt = np.linalg.svd(H)[1:]
    m_D = np.array([n, -n, [1.0, 0.0, 0.0]])
    with pytest.raises(DegenerateGeometryError, match="in front") as error:
        decompose_and_select(H, sigma, Vt, m_D, n)
    assert error.value.reason == "estimator_failed"
