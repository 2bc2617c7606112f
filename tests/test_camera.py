import numpy as np
import pytest

from linework.errors import SceneError
from linework.scene.camera import Camera, framing_camera


def test_centre_projects_to_image_centre():
    cam = Camera(eye=(0, -5, 0), target=(0, 0, 0), up=(0, 0, 1), width=640, height=480)
    p = cam.project(np.array([[0.0, 0.0, 0.0]]))
    assert p[0, :2] == pytest.approx([320, 240])


def test_freestyle_axes_origin_bottom_left_y_up():
    cam = Camera(eye=(0, -5, 0), target=(0, 0, 0), up=(0, 0, 1), width=640, height=480)
    up_right = cam.project(np.array([[1.0, 0.0, 1.0]]))[0]
    assert up_right[0] > 320 and up_right[1] > 240


def test_perspective_scale_matches_field_of_view():
    cam = Camera(eye=(0, 0, 10), target=(0, 0, 0), up=(0, 1, 0), fov=90.0, width=200, height=200)
    # at depth 10 with a 90 degree field of view, y = 10 reaches the top edge
    p = cam.project(np.array([[0.0, 10.0, 0.0]]))
    assert p[0, 1] == pytest.approx(200.0)


def test_orthographic_scale():
    cam = Camera(
        eye=(0, 0, 10), target=(0, 0, 0), up=(0, 1, 0), ortho_scale=4.0, width=300, height=200
    )
    p = cam.project(np.array([[1.0, 2.0, 3.0]]))
    assert p[0, :2] == pytest.approx([150 + 50, 100 + 100])


def test_window_z_is_zero_at_near_and_one_at_far():
    for kw in ({"fov": 50.0}, {"ortho_scale": 3.0}):
        cam = Camera(eye=(0, 0, 0), target=(0, 0, -1), up=(0, 1, 0), near=0.5, far=20.0, **kw)
        z = cam.window_z(np.array([[0, 0, -0.5], [0, 0, -20.0], [0, 0, -3.0]]))
        assert z[0] == pytest.approx(0.0, abs=1e-12)
        assert z[1] == pytest.approx(1.0, abs=1e-12)
        assert 0 < z[2] < 1


def test_projected_z_is_the_camera_z_as_in_freestyle():
    cam = Camera(eye=(3, -4, 2), target=(0, 0, 0.2), up=(0, 0, 1))
    pts = np.array([[0.0, 0.0, 0.2], [1.0, 1.0, 1.0]])
    z = cam.project(pts)[:, 2]
    assert z == pytest.approx(-cam.depth(pts))
    assert z == pytest.approx(cam.to_camera(pts)[:, 2])


def test_rays_hit_the_projected_points():
    rng = np.random.default_rng(3)
    for kw in ({"fov": 35.0}, {"ortho_scale": 2.5}):
        cam = Camera(eye=(3, -4, 2), target=(0, 0, 0.2), up=(0, 0, 1), **kw)
        pts = rng.normal(size=(50, 3))
        xy = cam.project(pts)[:, :2]
        o, d = cam.rays(xy)
        # the point lies on its ray
        t = np.einsum("ij,ij->i", pts - o, d)
        assert np.allclose(o + t[:, None] * d, pts, atol=1e-9)


def test_eye_equal_to_target_is_an_error():
    with pytest.raises(SceneError, match="eye equals its target"):
        Camera(eye=(1, 2, 3), target=(1, 2, 3))


def test_up_parallel_to_view_is_an_error():
    with pytest.raises(SceneError, match="parallel"):
        Camera(eye=(0, 0, 5), target=(0, 0, 0), up=(0, 0, 1))


def test_framing_camera_sees_the_whole_box():
    bounds = np.array([[-1.0, -2.0, -0.5], [3.0, 1.0, 2.0]])
    cam = framing_camera(bounds, 400, 300)
    corners = np.array(
        [[x, y, z] for x in bounds[:, 0] for y in bounds[:, 1] for z in bounds[:, 2]]
    )
    p = cam.project(corners)
    assert np.all((p[:, 0] > 0) & (p[:, 0] < 400) & (p[:, 1] > 0) & (p[:, 1] < 300))
