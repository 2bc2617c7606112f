"""Tests of the intersection lines (faces of the mesh crossing each other)."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
import trimesh

from linework.errors import ViewMapError
from linework.scene.mesh import Mesh
from linework.viewmap.intersections import candidate_pairs, intersection_segments, orient3d
from linework.viewmap.nature import INTERSECTION
from linework.viewmap.segments import KEY_INTERSECTION


def merged(*parts, same_object=False):
    """One Mesh from trimesh parts, one object per part unless ``same_object``."""
    verts, faces, objects = [], [], []
    offset = 0
    for i, part in enumerate(parts):
        verts.append(np.asarray(part.vertices, float))
        faces.append(np.asarray(part.faces) + offset)
        objects.append(np.full(len(part.faces), 0 if same_object else i))
        offset += len(part.vertices)
    return Mesh(np.concatenate(verts), np.concatenate(faces), np.concatenate(objects))


def box(extents, centre, subdivisions=0):
    b = trimesh.creation.box(extents=extents)
    b.apply_translation(centre)
    for _ in range(subdivisions):
        b = b.subdivide()
    return b


def lengths(segs):
    return np.linalg.norm(segs.points[:, 1] - segs.points[:, 0], axis=1)


def key_counts(segs):
    return np.unique(segs.keys.reshape(-1, 3), axis=0, return_counts=True)[1]


def assert_closed_head_to_tail(segs):
    """Every key is the head of exactly one segment and the tail of exactly one."""
    heads = np.unique(segs.keys[:, 1], axis=0, return_counts=True)
    tails = np.unique(segs.keys[:, 0], axis=0, return_counts=True)
    assert (heads[1] == 1).all() and (tails[1] == 1).all()
    np.testing.assert_array_equal(heads[0], tails[0])


def n_loops(segs):
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    ids = np.unique(segs.keys.reshape(-1, 3), axis=0, return_inverse=True)[1].reshape(-1, 2)
    n = int(ids.max()) + 1
    graph = coo_matrix((np.ones(len(ids)), (ids[:, 0], ids[:, 1])), shape=(n, n))
    return connected_components(graph, directed=False)[0]


def assert_well_formed(mesh, segs):
    n = len(segs)
    assert segs.points.shape == (n, 2, 3) and segs.keys.shape == (n, 2, 3)
    assert (segs.nature == INTERSECTION).all()
    assert not segs.smooth.any()
    assert (segs.keys[:, :, 0] == KEY_INTERSECTION).all()
    f, g = segs.faces[:, 0], segs.faces[:, 1]
    assert (f != g).all()
    # no adjacent faces
    share = (mesh.faces[f][:, :, None] == mesh.faces[g][:, None, :]).any(axis=(1, 2))
    assert not share.any()
    # normals: the face normal of faces[:, 0] at both ends
    np.testing.assert_array_equal(segs.normals[:, 0], mesh.face_normals[f])
    np.testing.assert_array_equal(segs.normals[:, 1], mesh.face_normals[f])
    # orientation: along cross(n0, n1)
    d = segs.points[:, 1] - segs.points[:, 0]
    along = np.einsum("ij,ij->i", d, np.cross(mesh.face_normals[f], mesh.face_normals[g]))
    assert (along > 0).all()
    # both ends lie on both faces' planes
    for col in (0, 1):
        face = segs.faces[:, col]
        v0 = mesh.vertices[mesh.faces[face, 0]]
        for end in (0, 1):
            off = np.einsum("ij,ij->i", segs.points[:, end] - v0, mesh.face_normals[face])
            assert np.abs(off).max(initial=0) < 1e-9
    # each end lies on its key's mesh edge and in the plane of its key's face (after merging
    # zero-length links, the key may name a neighbouring edge or face through the same point)
    edge, other = segs.keys[:, :, 1], segs.keys[:, :, 2]
    for end in (0, 1):
        p = segs.points[:, end]
        e0 = mesh.vertices[mesh.edges[edge[:, end], 0]]
        e1 = mesh.vertices[mesh.edges[edge[:, end], 1]]
        t = np.einsum("ij,ij->i", p - e0, e1 - e0) / np.einsum("ij,ij->i", e1 - e0, e1 - e0)
        assert (t > -1e-9).all() and (t < 1 + 1e-9).all()
        assert np.abs(e0 + t[:, None] * (e1 - e0) - p).max(initial=0) < 1e-9
        v0 = mesh.vertices[mesh.faces[other[:, end], 0]]
        off = np.einsum("ij,ij->i", p - v0, mesh.face_normals[other[:, end]])
        assert np.abs(off).max(initial=0) < 1e-9
    # equal keys are the same point, to the bit
    flat_k = segs.keys.reshape(-1, 3)
    flat_p = segs.points.reshape(-1, 3)
    _, first, inverse = np.unique(flat_k, axis=0, return_index=True, return_inverse=True)
    np.testing.assert_array_equal(flat_p, flat_p[first][inverse.reshape(-1)])


# --- boxes ---------------------------------------------------------------------------------


@pytest.mark.parametrize("subdivisions", [0, 2])
def test_interpenetrating_boxes_give_the_intersection_perimeter(subdivisions):
    # A = [-1, 1]^3, B = [-0.1, 1.5] x [-0.1, 2.3] x [-0.5, 1.3]: B's minimum corner is inside A
    # and A's maximum corner inside B, so the surfaces cross along the six edges of the box
    # [-0.1, 1] x [-0.1, 1] x [-0.5, 1] that touch neither corner: a skew hexagon of length
    # 2 (1.1 + 1.1 + 1.5)
    a = box((2, 2, 2), (0, 0, 0), subdivisions)
    b = box((1.6, 2.4, 1.8), (0.7, 1.1, 0.4), subdivisions)
    mesh = merged(a, b)
    segs = intersection_segments(mesh)
    assert len(segs) >= 6
    assert_well_formed(mesh, segs)
    expected = 2 * (1.1 + 1.1 + 1.5)
    assert abs(lengths(segs).sum() - expected) <= 1e-9 * expected
    assert (key_counts(segs) == 2).all()
    assert_closed_head_to_tail(segs)
    assert n_loops(segs) == 1
    # between two objects, faces[:, 0] is on the first (lower object index)
    assert (mesh.face_object[segs.faces[:, 0]] == 0).all()
    assert (mesh.face_object[segs.faces[:, 1]] == 1).all()
    # the loop runs on the intersection box's edges
    p = segs.points.reshape(-1, 3)
    lo, hi = np.array([-0.1, -0.1, -0.5]), np.array([1.0, 1.0, 1.0])
    on_face = np.isclose(p, lo, atol=1e-12) | np.isclose(p, hi, atol=1e-12)
    assert (on_face.sum(axis=1) >= 2).all()


def test_degenerate_boxes_with_coincident_vertices_close():
    # dyadic coordinates: vertices of one box lie exactly on the other's faces, edges cross
    # exactly; the symbolic perturbation must still produce closed curves of the exact length
    # (intersection box [-0.5, 1]^3, perimeter 2 * 3 * 1.5)
    mesh = merged(box((2, 2, 2), (0, 0, 0), 3), box((2, 2, 2), (0.5, 0.5, 0.5), 3))
    segs = intersection_segments(mesh)
    assert_well_formed(mesh, segs)
    assert abs(lengths(segs).sum() - 9.0) <= 1e-12
    assert (key_counts(segs) == 2).all()
    assert_closed_head_to_tail(segs)
    assert n_loops(segs) == 1
    assert (lengths(segs) > 0).all()


def test_box_poking_through_a_face():
    mesh = merged(box((2, 2, 2), (0, 0, 0), 1), box((1, 1, 1), (0.1, -0.2, 1.0)))
    segs = intersection_segments(mesh)
    assert_well_formed(mesh, segs)
    assert abs(lengths(segs).sum() - 4.0) <= 1e-12
    assert (key_counts(segs) == 2).all()
    np.testing.assert_allclose(segs.points[:, :, 2], 1.0, atol=1e-15)


def test_disjoint_boxes_give_nothing():
    mesh = merged(box((2, 2, 2), (0, 0, 0), 1), box((2, 2, 2), (2.001, 0.3, 0)))
    assert len(intersection_segments(mesh)) == 0


@pytest.mark.parametrize(
    ("extents", "centre"),
    [
        ((2, 2, 2), (2.0, 0.0, 0.0)),
        ((2, 2, 2), (2.0, 0.5, 0.25)),
        ((2, 2, 2), (0.0, 0.0, 0.0)),
        ((1, 1, 0.5), (0.0, 0.0, 1.25)),
        ((1, 1, 0.5), (0.0, 0.0, 0.75)),
    ],
    ids=["face-to-face", "shifted-in-plane", "identical", "resting-on-top", "sunk-flush"],
)
def test_touching_and_coplanar_boxes_do_not_crash(extents, centre):
    mesh = merged(box((2, 2, 2), (0, 0, 0)), box(extents, centre))
    segs = intersection_segments(mesh)
    assert np.isfinite(segs.points).all()
    if len(segs):
        assert_well_formed(mesh, segs)
        # whatever the perturbation decides, its curves are closed
        assert (key_counts(segs) % 2 == 0).all()


# --- spheres -------------------------------------------------------------------------------


def test_overlapping_spheres_meet_in_a_circle():
    sphere = trimesh.creation.icosphere(subdivisions=4)
    axis = np.array([0.6, 0.5, 0.5]) / np.linalg.norm([0.6, 0.5, 0.5])
    dist = 1.2
    other = sphere.copy()
    other.apply_translation(dist * axis)
    mesh = merged(sphere, other)
    segs = intersection_segments(mesh)
    assert_well_formed(mesh, segs)
    assert (key_counts(segs) == 2).all()
    assert_closed_head_to_tail(segs)
    assert n_loops(segs) == 1
    # the polyhedra lie between radius 1 - h (the deepest face plane) and 1 of their centres
    c = mesh.face_centroids[: len(sphere.faces)]
    h = 1.0 - np.einsum("ij,ij->i", mesh.face_normals[: len(sphere.faces)], c).min()
    p = segs.points.reshape(-1, 3)
    r1 = np.linalg.norm(p, axis=1)
    r2 = np.linalg.norm(p - dist * axis, axis=1)
    for r in (r1, r2):
        assert (r <= 1 + 1e-12).all() and (r >= 1 - h - 1e-12).all()
    # hence a circle about the axis, in the bisecting plane, of radius sqrt(1 - (d / 2)^2)
    along = p @ axis
    radius = np.linalg.norm(p - along[:, None] * axis, axis=1)
    exact = np.sqrt(1 - (dist / 2) ** 2)
    assert np.abs(along - dist / 2).max() <= 2 * h / dist
    assert np.abs(radius - exact).max() <= 4 * h / exact
    assert abs(lengths(segs).sum() - 2 * np.pi * exact) <= 0.01 * 2 * np.pi * exact


def test_a_closed_sphere_does_not_intersect_itself():
    sphere = trimesh.creation.icosphere(subdivisions=4)
    assert len(intersection_segments(merged(sphere))) == 0
    # nor with its vertices unwelded (every face its own corners, as at UV seams)
    tri = sphere.vertices[sphere.faces].reshape(-1, 3)
    soup = Mesh(tri, np.arange(len(tri)).reshape(-1, 3))
    assert len(intersection_segments(soup)) == 0


def test_self_intersections_chain_head_to_tail():
    # two spheres as one object with shuffled faces: face index order says nothing about which
    # sheet is which, yet the loop must run head to tail
    sphere = trimesh.creation.icosphere(subdivisions=3)
    other = sphere.copy()
    other.apply_translation((0.9, 0.3, 0.1))
    both = merged(sphere, other, same_object=True)
    order = np.random.default_rng(3).permutation(both.n_faces)
    mesh = Mesh(both.vertices, both.faces[order])
    segs = intersection_segments(mesh)
    assert len(segs) > 20
    assert_well_formed(mesh, segs)
    assert_closed_head_to_tail(segs)
    assert n_loops(segs) == 1
    # consistent orientation keeps faces[:, 0] on the same sheet all along
    first_sheet = mesh.faces[segs.faces[:, 0], 0] < len(sphere.vertices)
    assert first_sheet.all() or not first_sheet.any()
    assert len(intersection_segments(mesh, self_intersections=False)) == 0


def test_empty_and_tiny_meshes():
    assert len(intersection_segments(Mesh(np.zeros((0, 3)), np.zeros((0, 3), int)))) == 0
    one = Mesh(np.eye(3), [[0, 1, 2]])
    assert len(intersection_segments(one)) == 0
    # a degenerate face is ignored
    flat = Mesh(
        [[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, -1, -1], [0, 1, -1], [0, 0, 1]],
        [[0, 1, 2], [3, 4, 5]],
    )
    assert len(intersection_segments(flat)) == 0
    with pytest.raises(ViewMapError):
        intersection_segments(one, level_ratio=0)


# --- random triangle pairs against a slow reference ------------------------------------------


def reference_piercings(p, q):
    """Points where the edges of triangle p pierce triangle q (Moller-Trumbore), slowly.

    Returns the points and the smallest margin of any test to its decision boundary.
    """
    out, margin = [], np.inf
    for k in range(3):
        o, e = p[k], p[(k + 1) % 3] - p[k]
        e1, e2 = q[1] - q[0], q[2] - q[0]
        h = np.cross(e, e2)
        det = e1 @ h
        s = o - q[0]
        u = (s @ h) / det
        qq = np.cross(s, e1)
        v = (e @ qq) / det
        t = (e2 @ qq) / det
        margin = min(margin, abs(u), abs(v), abs(1 - u - v), abs(t), abs(1 - t))
        if u >= 0 and v >= 0 and u + v <= 1 and 0 <= t <= 1:
            out.append(o + t * e)
    return out, margin


def test_random_triangle_pairs_match_a_slow_reference():
    rng = np.random.default_rng(12345)
    n = 600
    tris = rng.uniform(-1, 1, size=(n, 2, 3, 3))
    # pull the second triangle towards the first: many pairs meet, many do not
    tris[:, 1] = 0.3 * tris[:, 0] + 0.7 * tris[:, 1]
    # pair i lives in its own far-away cell, so only the two triangles of a pair can meet
    cells = 10.0 * np.stack([np.arange(n) % 10, (np.arange(n) // 10) % 10, np.arange(n) // 100], 1)
    verts = (tris + cells[:, None, None, :]).reshape(-1, 3)
    mesh = Mesh(verts, np.arange(6 * n).reshape(-1, 3), np.tile([0, 1], n))
    segs = intersection_segments(mesh)
    assert_well_formed(mesh, segs)
    pair_of = segs.faces[:, 0] // 2
    assert (segs.faces // 2 == pair_of[:, None]).all()
    assert len(np.unique(pair_of)) == len(pair_of)
    got = dict(zip(pair_of.tolist(), range(len(segs)), strict=True))
    checked = hits = 0
    for i in range(n):
        p, q = tris[i, 0] + cells[i], tris[i, 1] + cells[i]
        a, m1 = reference_piercings(p, q)
        b, m2 = reference_piercings(q, p)
        if min(m1, m2) < 1e-9:
            continue  # too close to a boundary for a float reference to be trusted
        checked += 1
        points = a + b
        assert (i in got) == bool(points), i
        if points:
            hits += 1
            assert len(points) == 2
            seg = segs.points[got[i]]
            ok = (np.allclose(seg, points, atol=1e-9)) or np.allclose(seg, points[::-1], atol=1e-9)
            assert ok, i
    assert checked > 0.95 * n and 0.2 * checked < hits < 0.8 * checked


# --- predicates and broad phase ----------------------------------------------------------------


def exact_perturbed_sign(points, index):
    """Sign of det[q1 - q0, q2 - q0, q3 - q0] with SoS perturbation, in exact rationals."""
    eps = Fraction(1, 2**12)  # small enough for coordinates in {-1, 0, 1}: 72 terms * 8 < 2**12
    rank = np.argsort(np.argsort(index))
    rows = []
    for row, r in zip(points, rank, strict=True):
        rows.append(
            [Fraction(float(row[j])) + eps ** (2 ** (3 * int(r) + 2 - j)) for j in range(3)]
        )
    a, b, c = ([x - y for x, y in zip(rows[k], rows[0], strict=True)] for k in (1, 2, 3))
    det = (
        a[0] * (b[1] * c[2] - b[2] * c[1])
        - a[1] * (b[0] * c[2] - b[2] * c[0])
        + a[2] * (b[0] * c[1] - b[1] * c[0])
    )
    assert det != 0
    return det > 0


def test_orient3d_simulation_of_simplicity_matches_exact_perturbation():
    rng = np.random.default_rng(7)
    verts = rng.integers(-1, 2, size=(8, 3)).astype(float)
    verts[:4, 2] = 0.0  # coplanar and collinear quadruples, repeated points
    quads = np.array([rng.choice(8, 4, replace=False) for _ in range(150)])
    value, positive, zero = orient3d(verts, quads)
    assert zero.sum() > 30
    for k in range(len(quads)):
        assert positive[k] == exact_perturbed_sign(verts[quads[k]], quads[k]), quads[k]
    # an odd permutation flips the sign, the value is the same up to sign
    swapped = quads[:, [1, 0, 2, 3]]
    value2, positive2, _ = orient3d(verts, swapped)
    np.testing.assert_array_equal(positive2, ~positive)
    np.testing.assert_array_equal(value2, -value)


def test_candidate_pairs_match_brute_force_with_mixed_sizes():
    rng = np.random.default_rng(11)
    n = 400
    centres = rng.uniform(0, 10, size=(n, 3))
    radii = rng.uniform(0.05, 0.3, size=n)
    radii[:5] = [3.0, 1.5, 0.9, 6.0, 0.7]  # a few large balls on coarser levels
    a, b = candidate_pairs(centres, radii)
    got = {(min(i, j), max(i, j)) for i, j in zip(a.tolist(), b.tolist(), strict=True)}
    assert len(got) == len(a)  # each pair once
    gap = np.linalg.norm(centres[:, None] - centres[None], axis=2)
    i, j = np.nonzero(np.triu(gap <= radii[:, None] + radii[None], 1))
    assert got == set(zip(i.tolist(), j.tolist(), strict=True))
