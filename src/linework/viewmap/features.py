"""Feature lines on mesh edges and smooth silhouettes inside faces.

Pure functions over a :class:`~linework.scene.mesh.Mesh` and a
:class:`~linework.scene.camera.Camera`; each returns edge masks or
:class:`~linework.viewmap.segments.FeatureSegments`.

Orientation convention, shared by every extractor: a segment runs so that the face it belongs
to (for silhouettes, the front-facing side) lies on its left, seen from outside the surface.
Seen from the camera, a front-facing face then lies on the left of the projected segment.
"""

from __future__ import annotations

import numpy as np

from linework.geometry.arrays import dot, normalize
from linework.viewmap import nature as N
from linework.viewmap.segments import (
    LINE_SILHOUETTE,
    FeatureSegments,
    edge_point_keys,
    vertex_keys,
)


def facing(mesh, camera, points=None):
    """Signed facing of each face: n · (eye − p), or n · (−forward) for orthographic views.

    Parameters
    ----------
    mesh : Mesh
    camera : Camera
    points : ndarray of shape (F, 3), optional
        Point of each face to test from (default: the first vertex).

    Returns
    -------
    ndarray of shape (F,)
        Positive where the face looks towards the camera.
    """
    n = mesh.face_normals
    if camera.is_orthographic:
        return n @ (-camera.forward)
    p = mesh.vertices[mesh.faces[:, 0]] if points is None else points
    return dot(n, camera.eye_array - p)


def silhouette_edge_mask(mesh, camera):
    """Polygonal silhouettes: interior edges between a front- and a back-facing face.

    A face's facing ``n · (eye − p)`` is the same for every point ``p`` of its plane, so one
    test per face decides every edge exactly.

    Returns
    -------
    ndarray of shape (E,), bool
    """
    front = facing(mesh, camera) > 0
    ef = mesh.edge_faces
    return (ef[:, 1] >= 0) & (front[ef[:, 0]] != front[np.maximum(ef[:, 1], 0)])


def border_edge_mask(mesh):
    """Edges with a single face, ndarray of shape (E,), bool."""
    return mesh.edge_face_count == 1


def material_boundary_mask(mesh):
    """Interior edges whose two faces have different materials, shape (E,), bool."""
    ef = mesh.edge_faces
    inner = ef[:, 1] >= 0
    out = np.zeros(len(ef), bool)
    fm = mesh.face_material
    out[inner] = fm[ef[inner, 0]] != fm[ef[inner, 1]]
    return out


def edge_mark_mask(mesh, marks):
    """Edges listed in ``marks`` (vertex-index pairs, shape (K, 2)), shape (E,), bool.

    Pairs that are not mesh edges are ignored.
    """
    out = np.zeros(len(mesh.edges), bool)
    marks = np.asarray(marks, np.int64).reshape(-1, 2)
    if len(marks) == 0 or len(mesh.edges) == 0:
        return out
    nv = np.int64(max(mesh.n_vertices, 1))
    key = mesh.edges[:, 0] * nv + mesh.edges[:, 1]
    want = np.minimum(marks[:, 0], marks[:, 1]) * nv + np.maximum(marks[:, 0], marks[:, 1])
    pos = np.searchsorted(key, want)
    pos = np.minimum(pos, len(key) - 1)
    hit = key[pos] == want
    out[pos[hit]] = True
    return out


def edge_segments(mesh, camera, edge_nature, front_first=None):
    """FeatureSegments for mesh edges with a non-zero nature mask.

    Each edge is oriented along the winding of its reference face, so that face lies on its
    left: the front-facing face for silhouettes, the only face for borders, the first face
    otherwise.

    Parameters
    ----------
    mesh : Mesh
    camera : Camera
    edge_nature : ndarray of shape (E,), int64
    front_first : ndarray of shape (E,), bool, optional
        Where True, the reference face is the front-facing one of the two.

    Returns
    -------
    FeatureSegments
    """
    idx = np.nonzero(edge_nature)[0]
    if len(idx) == 0:
        return FeatureSegments.empty()
    ef = mesh.edge_faces[idx]
    a, b = mesh.edges[idx, 0], mesh.edges[idx, 1]
    ref = ef[:, 0].copy()
    other = ef[:, 1].copy()
    if front_first is not None:
        sel = np.asarray(front_first)[idx] & (other >= 0)
        if sel.any():
            s_idx = np.nonzero(sel)[0]
            f0 = dot(mesh.face_normals[ref[s_idx]], _view(camera, mesh.vertices[a[s_idx]]))
            s_idx = s_idx[f0 <= 0]
            ref[s_idx], other[s_idx] = other[s_idx], ref[s_idx].copy()
    # does the reference face wind a -> b?
    fv = mesh.faces[ref]
    pos_a = np.argmax(fv == a[:, None], axis=1)
    forward = fv[np.arange(len(idx)), (pos_a + 1) % 3] == b
    start = np.where(forward, a, b)
    end = np.where(forward, b, a)
    points = np.stack([mesh.vertices[start], mesh.vertices[end]], axis=1)
    keys = np.stack([vertex_keys(start), vertex_keys(end)], axis=1)
    # the reference face's normal, as Freestyle's FEdgeSharp carries its faces' normals
    fn = mesh.face_normals[ref]
    normals = np.stack([fn, fn], axis=1)
    faces = np.stack([ref, other], axis=1)
    return FeatureSegments(
        points, keys, normals, edge_nature[idx].astype(np.int64), faces, np.zeros(len(idx), bool)
    )


def _view(camera, points):
    if camera.is_orthographic:
        return np.broadcast_to(-camera.forward, points.shape)
    return camera.eye_array - points


def smooth_silhouette_segments(mesh, camera, corner_normals, split_edges):
    """Interpolated silhouettes (Hertzmann & Zorin 2000): zero crossings of n · v.

    ``g = n · v / |v|`` is evaluated at each face corner with the corner's (crease-split)
    normal and interpolated linearly along the face's edges; a face whose corners change sign
    holds one silhouette segment between the two edges where ``g`` vanishes. A point on an edge
    is shared by both faces unless the edge is split, so segments chain across faces.

    Parameters
    ----------
    mesh : Mesh
    camera : Camera
    corner_normals : ndarray of shape (F, 3, 3)
    split_edges : ndarray of shape (E,), bool
        Edges whose normals are not shared (creases, borders).

    Returns
    -------
    FeatureSegments
        Oriented with the front-facing side (g > 0) on the left.
    """
    nf = mesh.n_faces
    if nf == 0:
        return FeatureSegments.empty()
    corners = mesh.vertices[mesh.faces]  # (F, 3, 3)
    view = _view(camera, corners.reshape(-1, 3)).reshape(nf, 3, 3)
    view = normalize(view, axis=2)
    g = np.einsum("fki,fki->fk", corner_normals, view)
    g = np.where(g == 0.0, 1e-12, g)  # a zero never sits exactly on a vertex
    pos = g > 0
    crossing = pos != np.roll(pos, -1, axis=1)  # edge k: corner k -> k+1
    faces = np.nonzero(crossing.sum(axis=1) == 2)[0]
    if len(faces) == 0:
        return FeatureSegments.empty()
    cr = crossing[faces]
    # the corner whose sign differs from the other two sits between the two crossed edges;
    # edge (lone - 1) enters it and edge lone leaves it
    p = pos[faces]
    lone = np.where(p.sum(axis=1) == 1, np.argmax(p, axis=1), np.argmax(~p, axis=1))
    lone_positive = p[np.arange(len(faces)), lone]
    e_in = (lone + 2) % 3
    e_out = lone
    assert np.all(cr[np.arange(len(faces)), e_in]) and np.all(cr[np.arange(len(faces)), e_out])

    def crossing_point(k):
        i0, i1 = k, (k + 1) % 3
        f = faces
        g0, g1 = g[f, i0], g[f, i1]
        t = g0 / (g0 - g1)
        pt = corners[f, i0] + t[:, None] * (corners[f, i1] - corners[f, i0])
        nrm = normalize(
            corner_normals[f, i0] + t[:, None] * (corner_normals[f, i1] - corner_normals[f, i0])
        )
        edge = mesh.face_edges[f, k]
        side = (split_edges[edge] & (mesh.edge_faces[edge, 1] == f)).astype(np.int64)
        return pt, nrm, edge_point_keys(edge, side, LINE_SILHOUETTE)

    pa, na, ka = crossing_point(e_in)
    pb, nb, kb = crossing_point(e_out)
    # going round the face counter-clockwise, the lone corner lies between the e_in point
    # and the e_out point; walking from e_in's point to e_out's point it lies on the right,
    # so the segment a -> b has the lone corner's side on its right. Flip when that side is
    # the front-facing one, to keep g > 0 on the left.
    flip = lone_positive
    seg = FeatureSegments(
        np.stack([pa, pb], axis=1),
        np.stack([ka, kb], axis=1),
        np.stack([na, nb], axis=1),
        np.full(len(faces), N.SILHOUETTE, np.int64),
        np.stack([faces, np.full(len(faces), -1, np.int64)], axis=1),
        np.ones(len(faces), bool),
    )
    seg.reversed_where(flip)
    seg.faces[:, 0] = faces
    seg.faces[:, 1] = -1
    return seg
