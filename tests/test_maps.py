"""Tests of the auxiliary maps: depth/item buffers, depth statistics, view density."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from linework.errors import ViewMapError
from linework.scene.camera import Camera
from linework.scene.mesh import Mesh
from linework.viewmap.maps import (
    AuxiliaryMaps,
    DensityPyramid,
    density_from_viewmap_polylines,
    pixel_centres,
    render_buffers,
    steerable_weights,
)

W, H = 200, 150
PPU = H / 4.0  # pixels per world unit of the orthographic camera


def ortho_camera(width=W, height=H):
    return Camera(
        eye=(0.0, 0.0, 5.0),
        target=(0.0, 0.0, 0.0),
        up=(0.0, 1.0, 0.0),
        ortho_scale=4.0,
        width=width,
        height=height,
    )


def persp_camera():
    return Camera(
        eye=(0.0, 0.0, 5.0), target=(0.0, 0.0, 0.0), up=(0.0, 1.0, 0.0), fov=40.0, width=W, height=H
    )


def sphere(radius=1.0, subdivisions=4):
    tm = trimesh.creation.icosphere(subdivisions=subdivisions, radius=radius)
    return Mesh(tm.vertices, tm.faces)


def box(extents, centre=(0.0, 0.0, 0.0)):
    tm = trimesh.creation.box(extents=extents)
    return np.asarray(tm.vertices) + np.asarray(centre), np.asarray(tm.faces)


def merge(*parts):
    """Merge (vertices, faces) parts into one Mesh, object k = part k."""
    verts, faces, obj, base = [], [], [], 0
    for k, (v, f) in enumerate(parts):
        verts.append(v)
        faces.append(f + base)
        obj.append(np.full(len(f), k))
        base += len(v)
    return Mesh(np.concatenate(verts), np.concatenate(faces), face_object=np.concatenate(obj))


def brute_first_hit(mesh, origin, direction):
    """Nearest ray parameter t against every triangle (Moller-Trumbore, float64)."""
    v = mesh.vertices[mesh.faces]
    e1, e2 = v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]
    p = np.cross(direction, e2)
    det = e1 @ p if e1.ndim == 1 else np.einsum("ij,ij->i", e1, p)
    ok = np.abs(det) > 1e-14
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    s = origin - v[:, 0]
    u = np.einsum("ij,ij->i", s, p) * inv
    q = np.cross(s, e1)
    w = (q @ direction) * inv
    t = np.einsum("ij,ij->i", e2, q) * inv
    hit = ok & (u >= 0) & (w >= 0) & (u + w <= 1) & (t > 0)
    return t[hit].min()


# --- depth and item buffers --------------------------------------------------------------


def test_sphere_item_buffer_matches_projected_disc():
    r = 1.0
    mesh = sphere(r)
    depth, item, face = render_buffers(mesh, ortho_camera())
    assert depth.shape == (H, W) and depth.dtype == np.float64
    assert item.shape == (H, W) and item.dtype == np.int32
    assert face.shape == (H, W) and face.dtype == np.int64
    xy = pixel_centres(W, H)
    dist = np.hypot(xy[:, 0] - W / 2, xy[:, 1] - H / 2).reshape(H, W)
    # the polyhedron's outline lies between its inscribed disc and the sphere's outline
    n = mesh.face_normals
    r_in = np.min(np.abs(np.einsum("ij,ij->i", n, mesh.vertices[mesh.faces[:, 0]])))
    inside = dist < r_in * PPU - 1e-6
    outside = dist > r * PPU + 1e-6
    assert np.all(item[inside] == 0)
    assert np.all(face[inside] >= 0)
    assert np.all(item[outside] == -1)
    assert np.all(face[outside] == -1)
    assert np.all(np.isinf(depth[outside]))
    assert np.all(np.isfinite(depth[inside]))
    # the undecided ring is thin: a few pixels per unit of outline length at most
    ring = ~inside & ~outside
    assert ring.sum() < 0.1 * 2 * np.pi * r * PPU
    # background corners
    assert item[0, 0] == -1 and np.isinf(depth[0, 0]) and item[-1, -1] == -1


def test_box_item_buffer_is_exact_rectangle():
    v, f = box((1.3, 0.7, 0.5))
    mesh = Mesh(v, f, face_object=np.full(len(f), 3))
    _, item, _ = render_buffers(mesh, ortho_camera())
    xy = pixel_centres(W, H).reshape(H, W, 2)
    in_x = np.abs(xy[..., 0] - W / 2) < 0.65 * PPU
    in_y = np.abs(xy[..., 1] - H / 2) < 0.35 * PPU
    expected = np.where(in_x & in_y, 3, -1)
    np.testing.assert_array_equal(item, expected)


def test_row_zero_is_the_bottom_row():
    # a box above the image centre (world +y is image up) only covers upper rows
    v, f = box((1.0, 0.5, 0.5), centre=(0.0, 1.2, 0.0))
    _, item, _ = render_buffers(Mesh(v, f), ortho_camera())
    rows = np.flatnonzero((item >= 0).any(axis=1))
    assert rows.min() > H / 2
    # the box's lower edge is at y = 110.625: row 110 (centre 110.5) is below it
    assert rows.min() == 111


@pytest.mark.parametrize("camera_kind", ["ortho", "persp"])
def test_depth_at_centre_pixel(camera_kind):
    r = 1.0
    mesh = sphere(r)
    camera = ortho_camera() if camera_kind == "ortho" else persp_camera()
    maps = AuxiliaryMaps(mesh, camera)
    i, j = W // 2, H // 2
    got = maps.depth[j, i]
    assert maps.depth_at(i + 0.5, j + 0.5) == got
    origins, directions = camera.rays(np.array([[i + 0.5, j + 0.5]]))
    t = brute_first_hit(mesh, origins[0], directions[0])
    expected = float(camera.depth(origins + t * directions)[0])
    assert abs(got - expected) < 1e-5
    # and close to the sphere itself: the pixel centre is half a pixel off the axis, and the
    # facets sit inside the sphere by at most r - r_in
    assert abs(got - (5.0 - r)) < 1e-3


def test_two_objects_item_ids():
    a = box((1.0, 1.0, 1.0), centre=(-1.0, 0.0, 0.0))
    b = box((1.0, 1.0, 1.0), centre=(1.0, 0.0, 0.0))
    mesh = merge(a, b)
    camera = ortho_camera()
    maps = AuxiliaryMaps(mesh, camera)
    cx = camera.project(np.array([[-1.0, 0.0, 0.5], [1.0, 0.0, 0.5]]))
    np.testing.assert_array_equal(maps.item_at(cx[:, 0], cx[:, 1]), [0, 1])
    assert maps.item_at(W / 2, H / 2) == -1
    assert np.isinf(maps.depth_at(W / 2, H / 2))
    np.testing.assert_allclose(maps.depth_at(cx[:, 0], cx[:, 1]), [4.5, 4.5], atol=1e-5)
    # each box covers the same number of pixels: a 1x1 unit square
    counts = [np.sum(maps.item == k) for k in (0, 1)]
    assert counts[0] == counts[1]
    assert abs(counts[0] - PPU * PPU) <= 4 * PPU
    # object ids of hit faces agree with the face buffer
    hit = maps.face >= 0
    np.testing.assert_array_equal(maps.item[hit], mesh.face_object[maps.face[hit]])


def test_queries_clamp_and_broadcast():
    maps = AuxiliaryMaps(sphere(), ortho_camera())
    assert maps.item_at(-50.0, -50.0) == maps.item[0, 0]
    assert maps.item_at(1e6, 1e6) == maps.item[-1, -1]
    out = maps.depth_at(np.full((3, 4), W / 2), H / 2)
    assert out.shape == (3, 4)
    with pytest.raises(ViewMapError):
        maps.depth_at(np.nan, 1.0)


def test_maps_are_lazy_and_timed():
    maps = AuxiliaryMaps(sphere(), ortho_camera())
    assert maps.timings == {}
    assert "depth" not in maps.__dict__
    maps.average_depth(100.0, 75.0, 2.0)
    assert "depth_item_buffer" in maps.timings
    assert "depth_statistics[2]" in maps.timings
    stats = maps._statistics_images(2.0)
    maps.depth_variance(10.0, 10.0, 2.0)
    assert maps._statistics_images(2.0) is stats


# --- depth statistics --------------------------------------------------------------------


def plane_maps(step=0.0):
    """Two half planes z = 0 (x < 0) and z = step (x > 0) covering the whole image."""
    left = box((5.0, 10.0, 1.0), centre=(-2.5, 0.0, -0.5))
    right = box((5.0, 10.0, 1.0), centre=(2.5, 0.0, step - 0.5))
    return AuxiliaryMaps(merge(left, right), ortho_camera())


def test_depth_statistics_on_flat_plane():
    maps = plane_maps(0.0)
    assert np.all(np.isfinite(maps.depth))
    rng = np.random.default_rng(1)
    x = rng.uniform(-10, W + 10, 200)
    y = rng.uniform(-10, H + 10, 200)
    for scale in (0.0, 1.0, 4.0):
        np.testing.assert_allclose(maps.average_depth(x, y, scale), 5.0, atol=1e-5)
        assert np.all(maps.depth_variance(x, y, scale) < 1e-10)


def test_depth_statistics_across_step():
    maps = plane_maps(1.0)
    y = np.full(3, H / 2)
    x = np.array([30.0, W / 2, 170.0])
    var = maps.depth_variance(x, y, 2.0)
    assert var[1] > 0.2  # half the window at depth 5, half at 4: variance 0.25
    assert var[0] < 1e-10 and var[2] < 1e-10
    mean = maps.average_depth(x, y, 2.0)
    np.testing.assert_allclose(mean[[0, 2]], [5.0, 4.0], atol=1e-5)
    assert abs(mean[1] - 4.5) < 0.1
    # a larger window sees the step from farther away
    assert maps.depth_variance(W / 2 + 6, H / 2, 4.0) > 10 * maps.depth_variance(
        W / 2 + 6, H / 2, 1.0
    )


def test_depth_statistics_exclude_background():
    maps = AuxiliaryMaps(sphere(1.0), ortho_camera())
    # just inside the outline, half the window is background: the mean stays on the sphere
    x = W / 2 + 0.97 * PPU
    mean = maps.average_depth(x, H / 2, 3.0)
    assert 4.0 < mean < 5.0
    assert np.isinf(maps.average_depth(0.5, 0.5, 3.0))
    assert maps.depth_variance(0.5, 0.5, 3.0) == 0.0
    with pytest.raises(ViewMapError):
        maps.average_depth(1.0, 1.0, -1.0)


# --- density -----------------------------------------------------------------------------


def test_horizontal_line_density():
    pts = np.array([[50.3, 70.5], [150.3, 70.5]])
    dens = density_from_viewmap_polylines(pts, np.array([0, 2]), W, H)
    level0 = dens.images[0]
    assert level0.shape == (H, W)
    assert abs(level0.sum() - 100.0) < 2.0
    assert np.all(dens.density(np.linspace(55, 145, 20), 70.5, 0) > 0)
    assert dens.density(100.0, 20.0, 0) == 0.0
    assert dens.density(100.0, 70.5, 0) == pytest.approx(1.0, abs=0.05)
    # bilinear between pixel centres: 0.3 px below row 70's centre reads 70% of it
    assert dens.density(100.0, 70.2, 0) == pytest.approx(0.7, abs=0.05)
    # stored on row 70 (row 0 at the bottom)
    assert level0[70].sum() == pytest.approx(level0.sum())
    # coarser levels still see it, and not in the far corner
    assert dens.density(100.0, 70.5, 2) > 0
    assert dens.density(195.0, 145.0, 2) < 1e-6


@pytest.mark.parametrize("size", [(W, H), (201, 149), (1, 1), (7, 300)])
def test_pyramid_level_shapes(size):
    w, h = size
    dens = DensityPyramid(np.zeros((0, 2)), np.array([0]), w, h)
    assert dens.levels == int(np.ceil(np.log2(max(w, h))))
    assert dens.images[-1].shape == (1, 1) or max(w, h) == 1
    for k, img in enumerate(dens.images):
        assert img.shape == (int(np.ceil(h / 2**k)), int(np.ceil(w / 2**k)))
        for o in range(4):
            assert dens.directional_images[o][k].shape == img.shape


def test_uniform_density_is_one_at_every_level():
    # one horizontal line through every row: density 1 everywhere
    y = np.arange(H) + 0.5
    pts = np.stack(
        [np.stack([np.zeros(H), y], 1), np.stack([np.full(H, float(W)), y], 1)], 1
    ).reshape(-1, 2)
    dens = DensityPyramid(pts, np.arange(0, 2 * H + 1, 2), W, H, levels=4)
    rng = np.random.default_rng(3)
    x, yq = rng.uniform(0, W, 50), rng.uniform(0, H, 50)
    for k in range(5):
        np.testing.assert_allclose(dens.density(x, yq, k), 1.0, atol=1e-6)


def test_diagonal_line_length():
    pts = np.array([[10.0, 10.0], [110.0, 110.0], [150.0, 30.0]])
    dens = DensityPyramid(pts, np.array([0, 3]), W, H)
    expected = np.hypot(100, 100) + np.hypot(40, 80)
    assert abs(dens.images[0].sum() - expected) < 0.02 * expected


def test_polylines_are_not_joined_and_mask():
    pts = np.array([[10.0, 10.5], [30.0, 10.5], [170.0, 10.5], [190.0, 10.5]])
    off = np.array([0, 2, 4])
    dens = DensityPyramid(pts, off, W, H)
    assert dens.images[0].sum() == pytest.approx(40.0, rel=0.02)
    assert dens.density(100.0, 10.5, 0) == 0.0
    masked = DensityPyramid(pts, off, W, H, mask=np.array([False, True]))
    assert masked.density(20.0, 10.5, 0) == 0.0
    assert masked.density(180.0, 10.5, 0) > 0
    assert masked.images[0].sum() == pytest.approx(20.0, rel=0.02)


def test_vertical_line_in_90_degree_map():
    pts = np.array([[100.5, 20.0], [100.5, 130.0]])
    dens = DensityPyramid(pts, np.array([0, 2]), W, H)
    y = np.linspace(25, 125, 30)
    assert np.all(dens.directional_density(100.5, y, 2, 0) > 0.9)
    assert np.all(dens.directional_density(100.5, y, 0, 0) == 0.0)
    assert np.all(dens.directional_density(100.5, y, 0, 2) < 1e-9)
    total = sum(dens.directional_images[o][1] for o in range(4))
    np.testing.assert_allclose(total, dens.images[1], atol=1e-12)


def test_steerable_weights():
    np.testing.assert_allclose(steerable_weights(0.0), [1, 0, 0, 0], atol=1e-15)
    np.testing.assert_allclose(steerable_weights(np.pi / 2), [0, 0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(steerable_weights(-np.pi / 4), [0, 0, 0, 1], atol=1e-15)
    np.testing.assert_allclose(steerable_weights(np.pi), steerable_weights(0.0), atol=1e-15)
    np.testing.assert_allclose(steerable_weights(np.radians(22.5)), [0.5, 0.5, 0, 0])
    rng = np.random.default_rng(7)
    a = rng.uniform(-10, 10, 1000)
    wts = steerable_weights(a)
    assert wts.shape == (1000, 4)
    assert np.all(wts >= 0)
    np.testing.assert_allclose(wts.sum(axis=1), 1.0)
    assert np.all((wts > 0).sum(axis=1) <= 2)
    # the heaviest orientation is the nearest one (modulo 180 degrees)
    nearest = np.round(np.mod(a, np.pi) / (np.pi / 4)).astype(int) % 4
    np.testing.assert_array_equal(np.argmax(wts, axis=1), nearest)


def test_empty_and_degenerate_density():
    for pts, off in [
        (np.zeros((0, 2)), np.array([0])),
        (np.zeros((0, 2)), np.zeros(0, np.int64)),
        (np.array([[5.0, 5.0], [8.0, 8.0]]), np.array([0, 1, 1, 2])),  # one-point polylines
        (np.array([[5.0, 5.0], [5.0, 5.0]]), np.array([0, 2])),  # zero-length segment
        (np.array([[-50.0, -50.0], [-10.0, -20.0]]), np.array([0, 2])),  # off-image
    ]:
        dens = DensityPyramid(pts, off, W, H, levels=3)
        for k in range(4):
            assert not np.any(dens.images[k])
            assert dens.density(10.0, 10.0, k) == 0.0
            assert dens.directional_density(10.0, 10.0, 3, k) == 0.0


def test_density_bad_input():
    pts = np.array([[0.0, 0.0], [1.0, 1.0]])
    with pytest.raises(ViewMapError):
        DensityPyramid(pts, np.array([0, 3]), W, H)
    with pytest.raises(ViewMapError):
        DensityPyramid(pts, np.array([0, 2]), W, H, mask=np.array([True, False]))
    with pytest.raises(ViewMapError):
        DensityPyramid(pts, np.array([0, 2]), W, H, sigma=-1.0)
    dens = DensityPyramid(pts, np.array([0, 2]), W, H, levels=2)
    with pytest.raises(ViewMapError):
        dens.density(0.0, 0.0, 3)
    with pytest.raises(ViewMapError):
        dens.directional_density(0.0, 0.0, 4, 0)


def test_auxiliary_maps_density():
    maps = AuxiliaryMaps(sphere(), ortho_camera())
    with pytest.raises(ViewMapError):
        maps.density(1.0, 1.0)
    maps.set_view_map_polylines(np.array([[50.3, 70.5], [150.3, 70.5]]), np.array([0, 2]))
    assert "density_pyramid" not in maps.timings
    assert maps.density(100.0, 70.5) > 0
    assert maps.directional_density(100.0, 70.5, 0) > 0
    assert maps.directional_density(100.0, 70.5, 2) == 0.0
    assert {"density_rasterise", "density_pyramid", "directional_density_pyramids"} <= set(
        maps.timings
    )
    assert "depth_item_buffer" not in maps.timings  # density needs no ray casting
    maps.set_view_map_polylines(np.zeros((0, 2)), np.array([0]))
    assert maps.density(100.0, 70.5) == 0.0
