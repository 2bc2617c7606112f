"""Curvature estimation and curvature-based lines, against analytic surfaces."""

import numpy as np
import pytest
import trimesh

from linework.scene.camera import Camera
from linework.scene.mesh import Mesh
from linework.viewmap.curvature import (
    principal_curvatures,
    radial_curvature,
    ridge_valley_segments,
    suggestive_contour_segments,
)
from linework.viewmap.nature import RIDGE, SUGGESTIVE_CONTOUR, VALLEY
from linework.viewmap.segments import LINE_RIDGE, LINE_SUGGESTIVE, LINE_VALLEY


def grid(height, n=60, lim=1.0):
    """Height field z = height(x, y) on [-lim, lim]^2, counter-clockwise from +z."""
    x = np.linspace(-lim, lim, n)
    X, Y = np.meshgrid(x, x)
    V = np.stack([X, Y, height(X, Y)], -1).reshape(-1, 3)
    idx = np.arange(X.size).reshape(X.shape)
    a, b, c, d = idx[:-1, :-1], idx[:-1, 1:], idx[1:, :-1], idx[1:, 1:]
    F = np.concatenate([np.stack([a, b, d], -1), np.stack([a, d, c], -1)]).reshape(-1, 3)
    return Mesh(V, F)


def tube(r=1.5, sections=96, rings=30, half=2.0):
    """Open cylinder of radius r around z, outward normals."""
    th = np.linspace(0, 2 * np.pi, sections, endpoint=False)
    T, Z = np.meshgrid(th, np.linspace(-half, half, rings))
    V = np.stack([r * np.cos(T), r * np.sin(T), Z], -1).reshape(-1, 3)
    idx = np.arange(V.shape[0]).reshape(T.shape)
    a, b = idx[:-1], np.roll(idx, -1, 1)[:-1]
    c, d = idx[1:], np.roll(idx, -1, 1)[1:]
    F = np.concatenate([np.stack([a, b, d], -1), np.stack([a, d, c], -1)]).reshape(-1, 3)
    return Mesh(V, F)


def sphere(radius=2.0, subdivisions=4):
    s = trimesh.creation.icosphere(subdivisions=subdivisions, radius=radius)
    return Mesh(s.vertices, s.faces)


# sine bumps z = A sin(f x) sin(f y) and their analytic radial curvature
AMP, FREQ = 0.1, 3.0
VIEW = np.array([1.0, 0.4, 0.8]) / np.linalg.norm([1.0, 0.4, 0.8])


def bumps(x, y):
    return AMP * np.sin(FREQ * x) * np.sin(FREQ * y)


def bump_kr(x, y, normalized=False):
    """kr sin^2(theta) (or kr) for the orthographic view VIEW; positive = convex (our sign)."""
    sx, cx, sy, cy = np.sin(FREQ * x), np.cos(FREQ * x), np.sin(FREQ * y), np.cos(FREQ * y)
    hx, hy = AMP * FREQ * cx * sy, AMP * FREQ * sx * cy
    hxx = hyy = -AMP * FREQ**2 * sx * sy
    hxy = AMP * FREQ**2 * cx * cy
    W = np.sqrt(1 + hx * hx + hy * hy)
    n = np.stack([-hx, -hy, np.ones_like(hx)], -1) / W[..., None]
    w = VIEW - (n @ VIEW)[..., None] * n
    ax, ay = w[..., 0], w[..., 1]
    k = -(hxx * ax * ax + 2 * hxy * ax * ay + hyy * ay * ay) / W
    return k / np.sum(w * w, -1) if normalized else k


def bump_setup(n=90):
    mesh = grid(bumps, n=n, lim=2.0)
    cam = Camera(eye=tuple(VIEW * 10), target=(0, 0, 0), up=(0, 0, 1), ortho_scale=5.0)
    return mesh, cam, principal_curvatures(mesh)


def check_segments(seg, nature, line_kind):
    """Shapes, dtypes and key/position consistency of a FeatureSegments batch."""
    n = len(seg)
    assert seg.points.shape == (n, 2, 3) and seg.normals.shape == (n, 2, 3)
    assert seg.keys.shape == (n, 2, 3) and seg.keys.dtype == np.int64
    assert seg.faces.shape == (n, 2) and seg.nature.shape == (n,) and seg.smooth.shape == (n,)
    assert np.all(np.isfinite(seg.points)) and np.all(np.isfinite(seg.normals))
    assert np.all(seg.smooth) and np.all(seg.faces[:, 1] == -1) and np.all(seg.faces[:, 0] >= 0)
    assert np.all(seg.nature == nature)
    assert np.all(seg.keys[:, :, 0] == 1) and np.all(seg.keys[:, :, 2] == line_kind)
    np.testing.assert_allclose(np.linalg.norm(seg.normals, axis=2), 1.0)
    assert np.all(np.any(seg.keys[:, 0] != seg.keys[:, 1], axis=1))
    keys = seg.keys.reshape(-1, 3)
    _, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    pts = seg.points.reshape(-1, 3)
    np.testing.assert_array_equal(pts, pts[first][inverse.ravel()])


# --- principal curvatures -------------------------------------------------------------------


def test_sphere_curvature_and_sign():
    mesh = sphere(radius=2.0)
    c = principal_curvatures(mesh)
    assert np.all(c.k1 >= c.k2)
    np.testing.assert_allclose(c.k1, 0.5, rtol=0.05)
    np.testing.assert_allclose(c.k2, 0.5, rtol=0.05)
    # derivatives of a constant curvature are small next to 1 / r^2
    assert np.median(np.abs(c.dcurv)) < 0.05 * 0.25
    # frames: unit, tangent, orthogonal, right-handed
    for d in (c.d1, c.d2):
        np.testing.assert_allclose(np.linalg.norm(d, axis=1), 1.0)
        assert np.abs(np.einsum("ij,ij->i", d, c.normals)).max() < 1e-12
    np.testing.assert_allclose(np.cross(c.normals, c.d1), c.d2, atol=1e-12)
    # inward normals (reversed faces): curvature changes sign
    flipped = principal_curvatures(Mesh(mesh.vertices, mesh.faces[:, ::-1]))
    np.testing.assert_allclose(flipped.k1, -0.5, rtol=0.05)


def test_cylinder_curvature():
    r = 1.5
    mesh = tube(r=r)
    c = principal_curvatures(mesh)
    inner = np.abs(mesh.vertices[:, 2]) < 1.8  # away from the open ends
    np.testing.assert_allclose(c.k1[inner], 1 / r, rtol=0.02)
    assert np.abs(c.k2[inner]).max() < 0.02 / r
    assert np.abs(c.d1[inner, 2]).max() < 1e-6  # around the axis
    assert np.all(np.abs(c.d2[inner, 2]) > 1 - 1e-6)  # along the axis


def test_parabola_curvature_derivative():
    # z = -a x^2: k1(x) = 2a / (1 + 4a^2 x^2)^1.5 along x, k2 = 0
    a = 2.0
    mesh = grid(lambda x, y: -a * x**2, n=40)
    c = principal_curvatures(mesh)
    x = mesh.vertices[:, 0]
    inner = np.all(np.abs(mesh.vertices[:, :2]) < 0.8, axis=1)
    q = 1 + 4 * a * a * x * x
    k = 2 * a / q**1.5
    dk = -24 * a**3 * x / q**3  # d k1 / d arclength along +x
    assert np.abs(c.k1 - k)[inner].max() < 0.05 * k.max()
    assert np.abs(c.k2[inner]).max() < 1e-9
    est = np.sign(c.d1[:, 0]) * c.dcurv[:, 0]
    err = np.abs(est - dk)[inner] / np.abs(dk).max()
    assert err.max() < 0.2 and np.median(err) < 0.02


def test_smoothing_reduces_noise():
    mesh = sphere(radius=1.0)
    rng = np.random.default_rng(3)
    scale = 1 + 0.002 * rng.standard_normal((mesh.n_vertices, 1))
    noisy = Mesh(mesh.vertices * scale, mesh.faces)
    raw = principal_curvatures(noisy)
    smooth = principal_curvatures(noisy, sphere_radius=3.0)
    mean_raw = (raw.k1 + raw.k2) / 2
    mean_smooth = (smooth.k1 + smooth.k2) / 2
    assert np.std(mean_smooth) < 0.5 * np.std(mean_raw)
    assert abs(np.median(mean_smooth) - 1.0) < 0.05
    same = principal_curvatures(noisy, sphere_radius=0)
    np.testing.assert_array_equal(same.k1, raw.k1)


def test_degenerate_inputs_no_nan():
    # a zero-area face (repeated vertex) and a collinear one inside a sphere
    base = sphere(radius=1.0, subdivisions=2)
    f = np.concatenate([base.faces, [[0, 0, 1]]])
    v = np.concatenate([base.vertices, [[2, 0, 0], [3, 0, 0], [4, 0, 0]]])
    f = np.concatenate([f, [[len(v) - 3, len(v) - 2, len(v) - 1]]])
    c = principal_curvatures(Mesh(v, f))
    for arr in (c.k1, c.k2, c.d1, c.d2, c.dcurv):
        assert np.all(np.isfinite(arr))
    np.testing.assert_allclose(c.k1[: base.n_vertices], 1.0, rtol=0.1)
    assert np.all(c.k1[base.n_vertices :] == 0)
    # no faces at all
    c = principal_curvatures(Mesh(np.zeros((3, 3)), np.zeros((0, 3))))
    assert c.k1.shape == (3,) and c.dcurv.shape == (3, 4)
    empty = Mesh(np.zeros((3, 3)), np.zeros((0, 3)))
    cam = Camera(eye=(0.0, -5.0, 1.0))
    assert len(suggestive_contour_segments(empty, cam, c)) == 0
    assert len(ridge_valley_segments(empty, c)) == 0


@pytest.mark.parametrize(
    "mesh",
    [
        Mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]]),
        # a tilted plane: round-off makes the curvature ~1e-16, not exactly 0
        grid(lambda x, y: 0.3 * x - 0.7 * y + 0.1, n=20),
    ],
)
def test_flat_meshes_have_no_lines(mesh):
    c = principal_curvatures(mesh)
    assert np.abs(c.k1).max() < 1e-9 and np.abs(c.k2).max() < 1e-9
    cam = Camera(eye=(3.0, -2.0, 4.0), target=(0.0, 0.0, 0.0))
    assert len(suggestive_contour_segments(mesh, cam, c)) == 0
    assert len(ridge_valley_segments(mesh, c)) == 0


# --- suggestive contours --------------------------------------------------------------------


def test_no_suggestive_contours_on_sphere():
    mesh = sphere(radius=2.0)
    c = principal_curvatures(mesh)
    for cam in (
        Camera(eye=(0.0, -8.0, 3.0), target=(0.0, 0.0, 0.0)),
        Camera(eye=(5.0, 5.0, 5.0), target=(0.0, 0.0, 0.0), ortho_scale=6.0),
    ):
        kr, _, _ = radial_curvature(mesh, cam, c)
        assert kr.min() >= 0
        assert len(suggestive_contour_segments(mesh, cam, c)) == 0


def test_radial_curvature_and_derivative_match_analytic():
    mesh, cam, c = bump_setup()
    v = mesh.vertices
    inner = np.all(np.abs(v[:, :2]) < 1.8, axis=1)
    kr, num, den = radial_curvature(mesh, cam, c)
    exact = bump_kr(v[:, 0], v[:, 1])
    assert np.abs(kr - exact)[inner].max() < 0.03 * np.abs(exact).max()
    # num / sin(theta) is D_w kr (orthographic view); compare to a central difference
    u, w = np.einsum("ij,j->i", c.d1, VIEW), np.einsum("ij,j->i", c.d2, VIEW)
    s = np.hypot(u, w)
    wt = VIEW - np.outer(np.einsum("ij,j->i", c.normals, VIEW), np.ones(3)) * c.normals
    step = 1e-5 * wt[:, :2] / s[:, None]  # xy of the unit tangent w / |w|
    p, m = v[:, :2] + step, v[:, :2] - step
    dwkr = (bump_kr(p[:, 0], p[:, 1], True) - bump_kr(m[:, 0], m[:, 1], True)) / 2e-5
    err = np.abs(num / s - dwkr)[inner]
    assert np.median(err) < 0.03 * np.abs(dwkr).max() and err.max() < 0.1 * np.abs(dwkr).max()
    np.testing.assert_allclose(den, np.einsum("ij,j->i", c.normals, VIEW))


def test_suggestive_contours_on_bumps():
    mesh, cam, c = bump_setup()
    seg = suggestive_contour_segments(mesh, cam, c)
    assert len(seg) > 100
    check_segments(seg, SUGGESTIVE_CONTOUR, LINE_SUGGESTIVE)
    pts = seg.points.reshape(-1, 3)
    inner = np.all(np.abs(pts[:, :2]) < 1.8, axis=1)
    # on the analytic kr = 0 curve (up to discretisation) and front facing
    scale = np.abs(bump_kr(mesh.vertices[:, 0], mesh.vertices[:, 1])).max()
    assert np.abs(bump_kr(pts[inner, 0], pts[inner, 1])).max() < 0.01 * scale
    assert np.all(seg.normals.reshape(-1, 3) @ VIEW > 0)
    # kr > 0 on the left looking down the face normal
    kr, _, _ = radial_curvature(mesh, cam, c)
    fv = mesh.faces[seg.faces[:, 0]]
    corner = np.argmax(kr[fv], axis=1)
    x = mesh.vertices[fv[np.arange(len(fv)), corner]]
    side = np.cross(seg.points[:, 1] - seg.points[:, 0], x - seg.points[:, 0])
    assert np.all(np.einsum("ij,ij->i", side, mesh.face_normals[seg.faces[:, 0]]) > 0)
    # consecutive segments chain head to tail: a key starts and ends at most one segment each
    for end in (0, 1):
        _, counts = np.unique(seg.keys[:, end], axis=0, return_counts=True)
        assert counts.max() == 1
    tails = {tuple(k) for k in seg.keys[:, 1]}
    assert sum(tuple(k) in tails for k in seg.keys[:, 0]) > 0.8 * len(seg)
    # the derivative threshold removes segments, eventually all of them
    fewer = suggestive_contour_segments(mesh, cam, c, kr_epsilon=0.01)
    assert len(fewer) < len(seg)
    assert len(suggestive_contour_segments(mesh, cam, c, kr_epsilon=1.0)) == 0


# --- ridges and valleys ---------------------------------------------------------------------


@pytest.mark.parametrize("sign", [-1.0, 1.0])
def test_ridge_and_valley_of_parabolic_crest(sign):
    # z = -2x^2 has a ridge along x = 0, z = +2x^2 a valley; curvature 4 there
    mesh = grid(lambda x, y: sign * 2.0 * x**2, n=40)
    c = principal_curvatures(mesh)
    seg = ridge_valley_segments(mesh, c)
    nature, kind = (RIDGE, LINE_RIDGE) if sign < 0 else (VALLEY, LINE_VALLEY)
    check_segments(seg, nature, kind)
    pts = seg.points.reshape(-1, 3)
    assert np.abs(pts[:, 0]).max() < 0.01  # on the crest (grid spacing 0.05)
    assert pts[:, 1].min() < -0.95 and pts[:, 1].max() > 0.95  # all along it
    assert len(seg) >= 39
    # the threshold is a curvature: above the crest's 4, nothing is left
    assert len(ridge_valley_segments(mesh, c, threshold=4.5)) == 0


def test_ridges_are_maxima_not_minima():
    # z = -x^2/2 - 2x^4: k1 along x is 1 at x = 0 (a minimum), largest at |x| = x_max
    mesh = grid(lambda x, y: -0.5 * x**2 - 2.0 * x**4, n=40)
    x = np.linspace(0, 1, 100001)
    k = (1 + 24 * x**2) / (1 + (x + 8 * x**3) ** 2) ** 1.5
    x_max = x[np.argmax(k)]
    seg = ridge_valley_segments(mesh, principal_curvatures(mesh), threshold=0.5)
    check_segments(seg, RIDGE, LINE_RIDGE)
    px = seg.points[:, :, 0].ravel()
    assert np.abs(np.abs(px) - x_max).max() < 0.01
    assert np.sum(px > 0) == np.sum(px < 0) >= 2 * 39


def test_ridges_on_bumps_are_convex_maxima():
    mesh, cam, c = bump_setup()
    seg = ridge_valley_segments(mesh, c, threshold=0.3)
    ridges, valleys = seg.take(seg.nature == RIDGE), seg.take(seg.nature == VALLEY)
    assert len(ridges) > 20 and len(valleys) > 20
    check_segments(ridges, RIDGE, LINE_RIDGE)
    check_segments(valleys, VALLEY, LINE_VALLEY)
    # ridges of sin(3x) sin(3y) pass through its convex peaks (z = +A), valleys through pits
    for part, z in ((ridges, AMP), (valleys, -AMP)):
        pts = part.points.reshape(-1, 3)
        assert np.all(np.sign(pts[:, 2]) == np.sign(z))
        assert np.abs(pts[:, 2]).max() > 0.97 * AMP
