"""Analytic checks of the view map: shapes whose lines and visibility are known."""

import numpy as np
import pytest
import trimesh

from conftest import inline, make_scene
from linework.viewmap import nature as N
from linework.viewmap.build import build_viewmap


def silhouette_points(vm, qi=None):
    keep = (vm.fe_nature & N.SILHOUETTE) != 0
    if qi is not None:
        keep &= vm.fe_qi == qi
    sv = np.unique(vm.fe_vertices[keep].ravel())
    return vm.sv_point2d[sv, :2]


@pytest.mark.parametrize("smooth", [True, False])
def test_sphere_silhouette_is_a_circle_in_perspective(sphere, smooth):
    d = 6.0
    scene = make_scene(
        [inline(sphere, "ball")], eye=(0, -d, 0), up=(0, 0, 1), fov=30.0, smooth=smooth
    )
    vm = build_viewmap(scene)
    p = silhouette_points(vm)
    assert len(p) > 100
    focal = scene.camera.focal_pixels
    expected = focal * 1.0 / np.sqrt(d * d - 1.0)
    radius = np.hypot(p[:, 0] - 400, p[:, 1] - 300)
    tol = 0.5 if smooth else 1.5  # polygonal silhouettes zig-zag along mesh edges
    assert np.all(np.abs(radius - expected) < tol)
    assert np.all(vm.ve_qi[(vm.ve_nature & N.SILHOUETTE) != 0] == 0)


def test_sphere_silhouette_is_a_circle_in_orthographic_view(sphere):
    scene = make_scene(
        [inline(sphere, "ball")], eye=(0, 0, 5), up=(0, 1, 0), ortho_scale=3.0, smooth=True
    )
    vm = build_viewmap(scene)
    p = silhouette_points(vm)
    expected = 1.0 * scene.camera.pixels_per_unit
    radius = np.hypot(p[:, 0] - 400, p[:, 1] - 300)
    assert np.all(np.abs(radius - expected) < 0.5)


def length3d(vm, mask):
    a, b = vm.sv_point3d[vm.fe_vertices[mask, 0]], vm.sv_point3d[vm.fe_vertices[mask, 1]]
    return np.linalg.norm(b - a, axis=1).sum()


def test_cube_has_twelve_creases_nine_visible():
    box = trimesh.creation.box()
    scene = make_scene([inline(box, "cube")], eye=(3.1, -4.3, 2.7))
    vm = build_viewmap(scene)
    crease = (vm.fe_nature & N.CREASE) != 0
    assert length3d(vm, crease) == pytest.approx(12.0)
    assert length3d(vm, crease & (vm.fe_qi == 0)) == pytest.approx(9.0)
    # a generic view: the 6 outline edges are silhouettes too, all visible
    sil = (vm.fe_nature & N.SILHOUETTE) != 0
    assert length3d(vm, sil) == pytest.approx(6.0)
    assert np.all(vm.fe_qi[sil] == 0)
    # the hidden edges cross visible creases in the image, but a crease hides nothing: as in
    # Freestyle, only crossings with a silhouette or border make TVertices
    assert vm.counts()["tvertices"] == 0
    # as in Freestyle, every edge of a sharp line is a ViewEdge of its own
    assert vm.n_viewedges == 12
    assert np.all(np.diff(vm.ve_offsets) == 1)


def test_hidden_part_of_back_sphere_has_qi_two_and_front_occluder():
    front = trimesh.creation.icosphere(subdivisions=4, radius=1.0)
    back = trimesh.creation.icosphere(subdivisions=4, radius=1.5)
    back.apply_translation([1.2, 0, -4.0])
    scene = make_scene(
        [inline(front, "front"), inline(back, "back")], eye=(0, 0, 8), up=(0, 1, 0), smooth=True
    )
    vm = build_viewmap(scene)
    back_sil = (vm.ve_shape == 1) & ((vm.ve_nature & N.SILHOUETTE) != 0)
    length = vm.viewedge_length2d()
    hidden = back_sil & (vm.ve_qi > 0)
    assert hidden.any() and (back_sil & (vm.ve_qi == 0)).any()
    # (almost) all of the hidden length is behind both sides of the front sphere
    assert length[hidden & (vm.ve_qi == 2)].sum() > 0.98 * length[hidden].sum()
    for i in np.nonzero(hidden & (vm.ve_qi == 2))[0]:
        assert vm.occluders_of(i).tolist() == [0]
    # the front sphere's silhouette is in front of the back sphere: its occludee
    front_sil = (vm.ve_shape == 0) & ((vm.ve_nature & N.SILHOUETTE) != 0)
    assert 1 in set(vm.ve_occludee[front_sil].tolist())


def torus_scene(eye=(2.5, -3.5, 3.0)):
    t = trimesh.creation.torus(1.0, 0.35, major_sections=96, minor_sections=48)
    return make_scene([inline(t, "torus")], eye=eye, smooth=True)


def test_oblique_torus_has_t_vertices_and_cusps():
    vm = build_viewmap(torus_scene())
    counts = vm.counts()
    assert counts["tvertices"] >= 2
    # from above, the inner silhouette's swallowtails are too shallow for Freestyle's cusp
    # test (the cosine must pass 0.1 the other way); seen lower they are not
    assert counts["cusps"] == 0
    low = build_viewmap(torus_scene(eye=(3.0, -3.5, 1.0)))
    assert low.counts()["cusps"] == 4
    # each TVertex has a front and a back SVertex, the front one nearer the eye
    tv = np.nonzero(vm.vv_nature & N.T_VERTEX)[0]
    front, back = vm.vv_svertices[tv, 0], vm.vv_svertices[tv, 1]
    assert np.all(vm.camera.depth(vm.sv_point3d[front]) <= vm.camera.depth(vm.sv_point3d[back]))
    assert np.allclose(vm.sv_point2d[front, :2], vm.sv_point2d[back, :2], atol=1e-6)
    # four edges meet at a TVertex; a mate shares its SVertex
    for v in tv:
        around = vm.edges_around(v)
        assert len(around) == 4
        svs = [s for _, _, s in around]
        assert sorted(set(svs)) == sorted({vm.vv_svertices[v, 0], vm.vv_svertices[v, 1]})
        assert all(svs.count(s) == 2 for s in svs)


def test_viewedge_qi_agrees_with_its_fedges():
    vm = build_viewmap(torus_scene())
    assert np.all(vm.fe_qi == vm.ve_qi[vm.fe_viewedge])
    assert np.all(vm.fe_nature == vm.ve_nature[vm.fe_viewedge])


def test_viewedges_are_connected_chains_between_their_vertices():
    vm = build_viewmap(torus_scene())
    for i in range(vm.n_viewedges):
        fes = vm.ve_fedges[vm.ve_offsets[i] : vm.ve_offsets[i + 1]]
        assert np.all(vm.fe_vertices[fes[:-1], 1] == vm.fe_vertices[fes[1:], 0])
        a, b = vm.ve_vertices[i]
        assert vm.fe_vertices[fes[0], 0] in vm.vv_svertices[a]
        assert vm.fe_vertices[fes[-1], 1] in vm.vv_svertices[b]


def test_geometry_through_the_near_plane_is_clipped():
    # a long plane that passes beside and behind the eye
    plane = trimesh.creation.box(extents=(0.5, 40.0, 0.5))
    scene = make_scene([inline(plane, "bar")], eye=(0, 0, 1.0), target=(0, 5, 0.0), fov=60.0)
    vm = build_viewmap(scene)
    assert vm.n_fedges > 0
    assert np.all(np.isfinite(vm.sv_point2d))
    assert np.all(scene.camera.depth(vm.sv_point3d) >= scene.camera.near * 0.999)
    # nothing is absurdly far outside the image
    assert np.abs(vm.sv_point2d[:, :2]).max() < 1e7


def test_smooth_cad_model_keeps_creases_and_has_no_stray_lines():
    box = trimesh.creation.box()
    scene = make_scene([inline(box, "cube")], eye=(3.1, -4.3, 2.7), smooth=True)
    vm = build_viewmap(scene)
    assert length3d(vm, (vm.fe_nature & N.CREASE) != 0) == pytest.approx(12.0)
    # every line lies on a cube edge: no diagonal across a face
    p3 = vm.sv_point3d
    on_edge = np.isclose(np.abs(p3), 0.5).sum(axis=1) >= 2
    assert on_edge.all()


def test_border_of_an_open_mesh():
    box = trimesh.creation.box()
    tray = trimesh.Trimesh(box.vertices, box.faces[box.face_normals[:, 2] < 0.5], process=False)
    scene = make_scene([inline(tray, "tray")], eye=(2.0, -3.0, 2.5))
    vm = build_viewmap(scene)
    border = (vm.fe_nature & N.BORDER) != 0
    assert length3d(vm, border) == pytest.approx(4.0)
    assert np.allclose(vm.sv_point3d[vm.fe_vertices[border].ravel(), 2], 0.5)


def test_edge_marks_and_material_boundaries():
    box = trimesh.creation.box()
    obj = inline(box, "cube", edge_marks=[[0, 1]])
    scene = make_scene([obj], eye=(3.1, -4.3, 2.7))
    vm = build_viewmap(scene)
    marked = (vm.fe_nature & N.EDGE_MARK) != 0
    assert marked.sum() == 1
    assert sorted(np.round(vm.sv_point3d[vm.fe_vertices[marked][0]], 6).tolist()) == sorted(
        np.round(box.vertices[[0, 1]], 6).tolist()
    )


def bumped_grid(n=80, amplitude=0.1, freq=3.0):
    x, y = np.meshgrid(np.linspace(-2, 2, n), np.linspace(-2, 2, n), indexing="ij")
    z = amplitude * np.sin(freq * x) * np.sin(freq * y)
    verts = np.stack([x, y, z], -1).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(n - 1), np.arange(n - 1), indexing="ij")
    a = (i * n + j).ravel()
    faces = np.concatenate([np.stack([a, a + n, a + n + 1], 1), np.stack([a, a + n + 1, a + 1], 1)])
    return trimesh.Trimesh(verts, faces, process=False)


def test_suggestive_contours_on_bumps_and_not_on_a_sphere(sphere):
    on_sphere = build_viewmap(
        make_scene([inline(sphere, "ball")], eye=(0, -6, 1), smooth=True, suggestive=True)
    )
    assert not np.any(on_sphere.ve_nature & N.SUGGESTIVE_CONTOUR)
    bumps = build_viewmap(
        make_scene(
            [inline(bumped_grid(), "bumps")], eye=(0.3, -5, 2.5), smooth=True, suggestive=True
        )
    )
    sc = (bumps.fe_nature & N.SUGGESTIVE_CONTOUR) != 0
    assert sc.sum() > 20
    # off unless asked for, as in Blender
    plain = build_viewmap(
        make_scene([inline(bumped_grid(), "bumps")], eye=(0.3, -5, 2.5), smooth=True)
    )
    assert not np.any(plain.fe_nature & N.SUGGESTIVE_CONTOUR)


def test_ridges_and_valleys_on_bumps():
    vm = build_viewmap(
        make_scene(
            [inline(bumped_grid(amplitude=0.3), "bumps")],
            eye=(0.3, -5, 2.5),
            smooth=True,
            ridges=True,
        )
    )
    assert np.any(vm.fe_nature & N.RIDGE) and np.any(vm.fe_nature & N.VALLEY)


def test_interpenetrating_boxes_give_their_intersection_line():
    a = trimesh.creation.box(extents=(2.0, 2.0, 2.0))
    b = trimesh.creation.box(bounds=[[-0.1, -0.1, -0.5], [1.5, 2.3, 1.3]])
    objects = [inline(a, "a"), inline(b, "b")]
    vm = build_viewmap(make_scene(objects, eye=(5.0, -6.0, 4.0), intersections=True))
    inter = (vm.fe_nature & N.INTERSECTION) != 0
    # the curve where the two box surfaces cross: 2 (1.1 + 1.1 + 1.5)
    assert length3d(vm, inter) == pytest.approx(7.4, rel=1e-9)
    assert ((vm.ve_nature & N.INTERSECTION) != 0).any()
    assert (vm.fe_qi[inter] == 0).any() and (vm.fe_qi[inter] > 0).any()
    # off unless asked for, as Blender cannot draw them at all
    plain = build_viewmap(make_scene(objects, eye=(5.0, -6.0, 4.0)))
    assert not np.any(plain.fe_nature & N.INTERSECTION)


def test_svertices_carry_curvature_when_it_is_computed(sphere):
    from linework.style.elements import SVertex

    r = 2.0
    ball = trimesh.creation.icosphere(subdivisions=4, radius=r)
    vm = build_viewmap(
        make_scene([inline(ball, "ball")], eye=(0, -9, 1), smooth=True, suggestive=True)
    )
    k = vm.sv_curvature
    assert np.all(np.isfinite(k)) and np.allclose(k, 1.0 / r, rtol=0.1)
    k1, e1, k2, e2, kr, er, dkr = SVertex(vm, 0).curvatures
    assert kr == pytest.approx(1.0 / r, rel=0.1)
    assert abs(e1.dot(e2)) < 1e-2  # interpolated between two vertex frames
    plain = build_viewmap(make_scene([inline(ball, "ball")], eye=(0, -9, 1), smooth=True))
    assert SVertex(plain, 0).curvatures is None
