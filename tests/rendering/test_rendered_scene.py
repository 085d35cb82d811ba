"""The rendered target (drake_vs.rendering.scene): where its dots' centroids fall against the
analytic projection, and the perspective bias of a sphere's image against a ray-cast
silhouette."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix

from drake_vs.config.camera import PinholeCamera, Target
from drake_vs.config.scenario import Scenario
from drake_vs.config.tasks import initial_pose
from drake_vs.rendering.dots import detect_blobs
from drake_vs.rendering.scene import TargetView
from drake_vs.rendering.sphere_image import sphere_image, sphere_image_centre

CAMERA, TARGET = PinholeCamera(), Target()
X_OD = Scenario().goal_pose()
RADIUS = 0.02


def ray_cast_ellipse(p_CS: np.ndarray, radius: float, cells: int = 1500
                     ) -> tuple[np.ndarray, np.ndarray]:
    """The area centroid and half the width and height, in normalised image coordinates, of
    the rays (x, y, 1) that hit a sphere, on a fine grid (cells × cells) around its
    projected centre."""
    x0, y0 = p_CS[:2] / p_CS[2]
    half = 2.5 * radius / p_CS[2]
    step = 2 * half / cells
    x, y = np.meshgrid(np.arange(x0 - half, x0 + half, step),
                       np.arange(y0 - half, y0 + half, step))
    rays = np.stack([x, y, np.ones_like(x)], axis=-1)
    rays /= np.linalg.norm(rays, axis=-1, keepdims=True)
    along = rays @ p_CS
    hit = (along > 0) & (p_CS @ p_CS - along ** 2 <= radius ** 2)
    half_size = [(x[hit].max() - x[hit].min()) / 2, (y[hit].max() - y[hit].min()) / 2]
    return np.array([x[hit].mean(), y[hit].mean()]), np.array(half_size)


@pytest.mark.parametrize("p_CS", [[0.0, 0.0, 1.5], [0.4, 0.0, 1.2], [0.3, -0.5, 1.0],
                                  [-0.6, 0.2, 0.9]])
def test_a_spheres_image_centre_in_closed_form_is_its_silhouettes_centroid(p_CS):
    p_CS = np.array(p_CS)
    radius = 0.1  # large, so that the bias is far above the grid's resolution
    centre, extent = ray_cast_ellipse(p_CS, radius)
    ellipse = sphere_image(p_CS, radius, CAMERA)
    assert ellipse.centre[0] == pytest.approx(CAMERA.pixels(centre[None])[0], abs=0.02)
    assert ellipse.half_extent()[0] == pytest.approx(extent * CAMERA.focal_px, abs=0.3)
    expected = CAMERA.pixels(centre[None])[0]
    projected = CAMERA.pixels((p_CS[:2] / p_CS[2])[None])[0]
    if p_CS[0] or p_CS[1]:  # off axis the bias is real: away from the principal point
        assert np.linalg.norm(expected - projected) > 0.5


def looking_at_the_target_from(p_WC: list[float], roll: float) -> RigidTransform:
    """A camera at p_WC whose optical axis passes through the target's origin."""
    z = -np.asarray(p_WC) / np.linalg.norm(p_WC)
    x = np.cross([0.0, 1.0, 0.0], z)
    x /= np.linalg.norm(x)
    R_WC = np.column_stack([x, np.cross(z, x), z])
    return RigidTransform(RotationMatrix(R_WC) @ RotationMatrix(RollPitchYaw(0, 0, roll)),
                          p_WC)


def poses() -> dict[str, RigidTransform]:
    at = {"X_WD": X_OD, "X_WO": RigidTransform()}
    return {
        "goal": X_OD,
        "general motion 30": initial_pose("general-motion", 30.0, **at),
        "optical-axis rotation 90": initial_pose("optical-axis-rotation", 90.0, **at),
        "oblique and near": looking_at_the_target_from([0.5, -0.35, -0.9], roll=0.4),
    }


@pytest.fixture(scope="module")
def measured() -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """Per pose: (rendered centroids, analytic projections, closed-form sphere centres), N×2
    each, in the target's point order."""
    view = TargetView(camera=CAMERA, target=TARGET, X_OD=X_OD, dot_radius_m=RADIUS)
    found = {}
    for name, X_WC in poses().items():
        p_CP = X_WC.inverse().multiply(TARGET.p_OP.T).T
        analytic = CAMERA.pixels(p_CP[:, :2] / p_CP[:, 2:])
        blobs = detect_blobs(view.render(X_WC))
        assert len(blobs.centroids) == len(p_CP) and not blobs.on_border.any(), name
        nearest = np.argmin(np.linalg.norm(analytic[:, None] - blobs.centroids[None], axis=2),
                            axis=1)
        found[name] = (blobs.centroids[nearest], analytic,
                       sphere_image_centre(p_CP, RADIUS, CAMERA))
    return found


def test_rendered_centroids_are_within_half_a_pixel_of_the_projection(measured):
    errors = np.concatenate([np.linalg.norm(rendered - analytic, axis=1)
                             for rendered, analytic, _ in measured.values()])
    assert np.median(errors) < 0.5
    assert errors.max() < 1.0


def test_what_is_left_is_the_perspective_bias_of_a_sphere(measured):
    for name, (rendered, analytic, centre) in measured.items():
        # The rendered centroid is the sphere image's centre, up to pixels and facets...
        assert np.abs(rendered - centre).max() < 0.15, name
        # ...so its distance from the projection is within the bias the geometry predicts,
        # the out-of-plane dots (4 and 5) included.
        bias = np.linalg.norm(centre - analytic, axis=1)
        assert np.all(np.linalg.norm(rendered - analytic, axis=1) <= bias + 0.15), name


def test_no_egl_library_is_one_line(monkeypatch, capsys):
    """Without Debian's libegl1 a rendered run ends with one line naming the package."""
    from drake_vs import cli
    from drake_vs.rendering import scene

    real_cdll = scene.ctypes.CDLL

    def without_egl(name, *args, **kwargs):
        if "libEGL" in str(name):
            raise OSError(f"{name}: cannot open shared object file")
        return real_cdll(name, *args, **kwargs)

    monkeypatch.setattr(scene.ctypes, "CDLL", without_egl)
    status = cli.main(["run", "--method", "pbvs", "--task", "general-motion", "--amount",
                       "30", "--set", "{sensor: {rendered: true}, horizon_s: 0.2, "
                       "camera: {image_size_px: [322, 244], principal_point_px: [161, 122]}}"])
    lines = capsys.readouterr().err.splitlines()
    assert status == 2
    assert lines == ["drake-vs: error: rendered images need the EGL library libEGL.so.1, "
                     "which is missing: install Debian's libegl1 (apt-get install libegl1)"]
