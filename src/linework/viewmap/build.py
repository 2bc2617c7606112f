"""Building the view map from a scene: prepare, features, graph and visibility.

The stages, timed apart (``ViewMap.timings``):

``prepare``   topology, crease-split normals, curvature (when needed), the ray-casting BVH
``features``  feature segments on edges and inside faces
``viewmap``   near-plane clipping, SVertices, 2D crossings (TVertices), cusps, visibility,
              chaining into ViewEdges and the adjacency around ViewVertices
"""

from __future__ import annotations

import time

import numpy as np

from linework.errors import ViewMapError
from linework.geometry.arrays import dot, normalize
from linework.memory import ordinary_pages
from linework.viewmap import nature as N
from linework.viewmap.crossings import segment_crossings
from linework.viewmap.features import (
    border_edge_mask,
    edge_mark_mask,
    edge_segments,
    material_boundary_mask,
    silhouette_edge_mask,
    smooth_silhouette_segments,
)
from linework.viewmap.raycast import RayCaster
from linework.viewmap.segments import (
    KEY_CLIP,
    KEY_EDGE_POINT,
    KEY_INTERSECTION,
    KEY_VERTEX,
    FeatureSegments,
)
from linework.viewmap.viewmap import ViewMap
from linework.viewmap.visibility import fedge_visibility


def build_viewmap(scene):
    """Build the view map of a scene.

    Parameters
    ----------
    scene : Scene

    Returns
    -------
    ViewMap
        With ``timings`` holding the scene's ``load`` time and ``prepare``, ``features`` and
        ``viewmap`` in seconds.
    """
    with ordinary_pages():  # (see linework.memory: huge pages stall on this work)
        return _build_viewmap(scene)


def _build_viewmap(scene):
    timings = dict(scene.timings)
    t0 = time.perf_counter()
    mesh, opt = scene.mesh, scene.options
    split = mesh.crease_mask(opt.crease_angle) | (mesh.edge_face_count != 2)
    corner_normals = mesh.corner_normals(split) if opt.smooth else None
    curvature = None
    if opt.suggestive or opt.ridges:
        from linework.viewmap.curvature import principal_curvatures

        curvature = principal_curvatures(mesh, sphere_radius=opt.sphere_radius)
    # embreex holds the GIL while it copies the triangles and builds its BVH, so a thread
    # would not overlap it with the work above: build it here, once per mesh
    RayCaster.for_mesh(mesh)
    timings["prepare"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    segments = find_feature_segments(scene, split, corner_normals, curvature)
    timings["features"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    vm = assemble_viewmap(scene, segments, curvature)
    timings["viewmap"] = time.perf_counter() - t0
    vm.timings = timings
    return vm


def find_feature_segments(scene, split, corner_normals=None, curvature=None):
    """Every kind of feature line the scene's options ask for, as one batch.

    Parameters
    ----------
    scene : Scene
    split : ndarray of shape (E,), bool
        Edges whose normals are split (creases, borders, non-manifold edges).
    corner_normals : ndarray of shape (F, 3, 3), optional
        Needed when ``scene.options.smooth``.
    curvature : Curvature, optional
        Needed for suggestive contours and ridges.

    Returns
    -------
    FeatureSegments
    """
    mesh, camera, opt = scene.mesh, scene.camera, scene.options
    nature = np.zeros(len(mesh.edges), np.int64)
    sil = silhouette_edge_mask(mesh, camera)
    if opt.smooth:
        # smooth surfaces get interpolated silhouettes; only where normals are split does
        # the mesh edge itself bound the visible surface
        sil &= split
    nature[sil] |= N.SILHOUETTE
    nature[border_edge_mask(mesh)] |= N.BORDER
    nature[mesh.crease_mask(opt.crease_angle)] |= N.CREASE
    if opt.material_boundaries:
        nature[material_boundary_mask(mesh)] |= N.MATERIAL_BOUNDARY
    if len(scene.edge_marks):
        nature[edge_mark_mask(mesh, scene.edge_marks)] |= N.EDGE_MARK
    parts = [edge_segments(mesh, camera, nature, front_first=sil)]
    if opt.smooth:
        parts.append(smooth_silhouette_segments(mesh, camera, corner_normals, split))
    if opt.suggestive:
        from linework.viewmap.curvature import suggestive_contour_segments

        parts.append(suggestive_contour_segments(mesh, camera, curvature, opt.kr_epsilon))
    if opt.ridges:
        from linework.viewmap.curvature import ridge_valley_segments

        parts.append(ridge_valley_segments(mesh, curvature))
    if opt.intersections:
        from linework.viewmap.intersections import intersection_segments

        parts.append(intersection_segments(mesh))
    return FeatureSegments.concatenate(parts)


# --- the graph ---------------------------------------------------------------------------


def clip_near(segments, camera):
    """Clip segments to the part in front of the near plane (never project behind the eye).

    Segments wholly behind are dropped; crossing ones get a new endpoint on the plane, keyed
    ``(KEY_CLIP, row, end)``.

    Returns
    -------
    FeatureSegments
    """
    if len(segments) == 0:
        return segments
    near = camera.near * (1.0 + 1e-9)
    d = camera.depth(segments.points.reshape(-1, 3)).reshape(-1, 2)
    inside = d > near
    keep = inside.any(axis=1)
    seg = segments.take(keep)
    d = d[keep]
    inside = inside[keep]
    for end in (0, 1):
        cut = ~inside[:, end]
        if not cut.any():
            continue
        other = 1 - end
        s = (near - d[cut, other]) / (d[cut, end] - d[cut, other])
        p_o, p_e = seg.points[cut, other], seg.points[cut, end]
        seg.points[cut, end] = p_o + s[:, None] * (p_e - p_o)
        n_o, n_e = seg.normals[cut, other], seg.normals[cut, end]
        seg.normals[cut, end] = normalize(n_o + s[:, None] * (n_e - n_o))
        rows = np.nonzero(cut)[0]
        seg.keys[cut, end] = np.stack(
            [np.full(len(rows), KEY_CLIP), rows, np.full(len(rows), end)], 1
        )
    return seg


def cull_outside(segments, camera, margin=2.0):
    """Drop segments whose 2D bounding box misses the image (with a margin in pixels)."""
    if len(segments) == 0:
        return segments
    p = camera.project(segments.points.reshape(-1, 3))[:, :2].reshape(-1, 2, 2)
    lo, hi = p.min(axis=1), p.max(axis=1)
    keep = (
        (hi[:, 0] >= -margin)
        & (lo[:, 0] <= camera.width + margin)
        & (hi[:, 1] >= -margin)
        & (lo[:, 1] <= camera.height + margin)
    )
    return segments.take(keep)


def _unique_keys(keys):
    """Ids of equal key rows: (ids (K,), first row of each id (S,))."""
    keys = np.asarray(keys, np.int64)
    if len(keys) == 0:
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    span = keys.max(axis=0) - keys.min(axis=0) + 1
    k = keys - keys.min(axis=0)
    if float(span[0]) * float(span[1]) * float(span[2]) < 2.0**62:
        flat = (k[:, 0] * span[1] + k[:, 1]) * span[2] + k[:, 2]
        _, first, ids = np.unique(flat, return_index=True, return_inverse=True)
    else:
        _, first, ids = np.unique(k, axis=0, return_index=True, return_inverse=True)
    return ids.ravel(), first


def _perspective_param(t, depth_a, depth_b, orthographic):
    """3D parameter along a segment for a 2D parameter ``t`` (1/depth is linear in 2D)."""
    if orthographic:
        return t
    return t * depth_a / ((1.0 - t) * depth_b + t * depth_a)


def _svertex_curvature(mesh, curvature, keys, points):
    """Principal curvatures and directions at SVertices, from their keys.

    A mesh-vertex SVertex takes its vertex's values; a point inside a mesh edge interpolates
    the edge's two vertices; points made by clipping get NaN.

    Returns
    -------
    k : ndarray of shape (S, 2)
    directions : ndarray of shape (S, 2, 3)
    """
    n = len(keys)
    k = np.full((n, 2), np.nan)
    d = np.full((n, 2, 3), np.nan)
    kind = keys[:, 0]
    vertex = kind == KEY_VERTEX
    v = keys[vertex, 1]
    k[vertex] = np.stack([curvature.k1[v], curvature.k2[v]], axis=1)
    d[vertex] = np.stack([curvature.d1[v], curvature.d2[v]], axis=1)
    on_edge = (kind == KEY_EDGE_POINT) | (kind == KEY_INTERSECTION)
    edge = np.where(kind == KEY_EDGE_POINT, keys[:, 1] // 2, keys[:, 1])[on_edge]
    a, b = mesh.edges[edge, 0], mesh.edges[edge, 1]
    pa, pb = mesh.vertices[a], mesh.vertices[b]
    span = pb - pa
    den = np.einsum("ij,ij->i", span, span)
    t = np.clip(
        np.einsum("ij,ij->i", points[on_edge] - pa, span) / np.where(den > 0, den, 1.0), 0, 1
    )
    k[on_edge, 0] = (1 - t) * curvature.k1[a] + t * curvature.k1[b]
    k[on_edge, 1] = (1 - t) * curvature.k2[a] + t * curvature.k2[b]
    for j, dirs in enumerate((curvature.d1, curvature.d2)):
        da, db = dirs[a], dirs[b]
        db = np.where(np.einsum("ij,ij->i", da, db)[:, None] < 0, -db, db)  # same sense
        d[on_edge, j] = normalize((1 - t)[:, None] * da + t[:, None] * db)
    return k, d


def assemble_viewmap(scene, segments, curvature=None):
    """Turn feature segments into the view map graph with visibility.

    Parameters
    ----------
    scene : Scene
    segments : FeatureSegments
    curvature : Curvature, optional
        When given, SVertices carry principal curvatures and directions.

    Returns
    -------
    ViewMap
    """
    mesh, camera = scene.mesh, scene.camera
    segments = clip_near(segments, camera)
    if scene.options.culling:
        segments = cull_outside(segments, camera)
    # drop segments of zero 3D length (two keys at one point give nothing to draw)
    seg_len = np.linalg.norm(segments.points[:, 1] - segments.points[:, 0], axis=1)
    segments = segments.take(seg_len > 0)
    m = len(segments)

    # SVertices
    ids, first = _unique_keys(segments.keys.reshape(-1, 3))
    fe_v = ids.reshape(m, 2)
    sv_point3d = segments.points.reshape(-1, 3)[first]
    sv_normal = segments.normals.reshape(-1, 3)[first]
    if curvature is not None:
        sv_k, sv_dirs = _svertex_curvature(
            mesh, curvature, segments.keys.reshape(-1, 3)[first], sv_point3d
        )
    else:
        sv_k, sv_dirs = np.full((len(first), 2), np.nan), np.full((len(first), 2, 3), np.nan)
    seg_face = segments.faces[:, 0]
    sv_shape = (
        mesh.face_object[np.maximum(seg_face, 0)].repeat(2)[first] if m else np.zeros(0, np.int32)
    )
    fe_nature = segments.nature.copy()
    fe_faces = segments.faces.copy()
    fe_smooth = segments.smooth.copy()
    loops = fe_v[:, 0] == fe_v[:, 1]
    if loops.any():  # a segment whose ends merged into one SVertex carries nothing
        keep = ~loops
        fe_v, fe_nature, fe_faces, fe_smooth = (
            fe_v[keep],
            fe_nature[keep],
            fe_faces[keep],
            fe_smooth[keep],
        )
        m = len(fe_v)

    # 2D crossings: split both FEdges, the nearer one gives the TVertex's front SVertex
    sv_point2d = camera.project(sv_point3d) if len(sv_point3d) else np.zeros((0, 3))
    p2 = sv_point2d[:, :2]
    ci, cj, ti, tj = segment_crossings(p2[fe_v[:, 0]], p2[fe_v[:, 1]], exclude=fe_v)
    n_sv = len(sv_point3d)
    k = len(ci)
    t_pairs = np.zeros((0, 2), np.int64)
    if k:
        depth = camera.depth(sv_point3d)
        new_points, new_normals, new_shape, new_depth = [], [], [], []
        new_k, new_dirs = [], []
        for fe, t in ((ci, ti), (cj, tj)):
            a, b = fe_v[fe, 0], fe_v[fe, 1]
            s = _perspective_param(t, depth[a], depth[b], camera.is_orthographic)
            pt = sv_point3d[a] + s[:, None] * (sv_point3d[b] - sv_point3d[a])
            new_points.append(pt)
            new_normals.append(normalize(sv_normal[a] + s[:, None] * (sv_normal[b] - sv_normal[a])))
            new_shape.append(sv_shape[a])
            new_k.append(sv_k[a] + s[:, None] * (sv_k[b] - sv_k[a]))
            new_dirs.append(sv_dirs[a])
            new_depth.append(camera.depth(pt))
        sv_i = n_sv + np.arange(k)
        sv_j = n_sv + k + np.arange(k)
        i_front = new_depth[0] <= new_depth[1]
        t_pairs = np.stack([np.where(i_front, sv_i, sv_j), np.where(i_front, sv_j, sv_i)], axis=1)
        sv_point3d = np.concatenate([sv_point3d, *new_points])
        sv_normal = np.concatenate([sv_normal, *new_normals])
        sv_shape = np.concatenate([sv_shape, *new_shape])
        sv_k = np.concatenate([sv_k, *new_k])
        sv_dirs = np.concatenate([sv_dirs, *new_dirs])
        # split FEdges at their crossings, in order along each FEdge
        cut_fe = np.concatenate([ci, cj])
        cut_t = np.concatenate([ti, tj])
        cut_sv = np.concatenate([sv_i, sv_j])
        all_fe = np.concatenate([np.arange(m), np.arange(m), cut_fe])
        all_t = np.concatenate([np.zeros(m), np.ones(m), cut_t])
        all_sv = np.concatenate([fe_v[:, 0], fe_v[:, 1], cut_sv])
        order = np.lexsort((all_t, all_fe))
        all_fe, all_sv = all_fe[order], all_sv[order]
        piece = all_fe[:-1] == all_fe[1:]
        parent = all_fe[:-1][piece]
        fe_v = np.stack([all_sv[:-1][piece], all_sv[1:][piece]], axis=1)
        fe_nature, fe_faces, fe_smooth = fe_nature[parent], fe_faces[parent], fe_smooth[parent]
        m = len(fe_v)
        sv_point2d = camera.project(sv_point3d)
    n_sv = len(sv_point3d)

    # incidence of SVertices
    inc_sv = fe_v.ravel()
    inc_order = np.argsort(inc_sv, kind="stable")
    degree = np.bincount(inc_sv, minlength=n_sv)
    inc_ptr = np.r_[0, np.cumsum(degree)]
    inc_fe = inc_order // 2
    inc_end = inc_order % 2

    cusp = _cusps(
        camera, sv_point3d, sv_normal, fe_v, fe_smooth, fe_nature, degree, inc_ptr, inc_fe, inc_end
    )

    # visibility of every FEdge
    mid = 0.5 * (sv_point3d[fe_v[:, 0]] + sv_point3d[fe_v[:, 1]]) if m else np.zeros((0, 3))
    occludee_mask = (fe_nature & (N.SILHOUETTE | N.BORDER)) != 0
    vis = fedge_visibility(mesh, camera, mid, fe_faces, occludee_mask, fe_smooth)
    fe_qi = vis.qi

    # break SVertices: where a ViewEdge must end
    brk = degree != 2
    brk[t_pairs.ravel()] = True
    brk |= cusp
    two = np.nonzero(degree == 2)[0]
    if len(two):
        f1, f2 = inc_fe[inc_ptr[two]], inc_fe[inc_ptr[two] + 1]
        # visibility changes where lines cross in the image (TVertices) or at cusps, so a
        # ViewEdge ends there and at nature changes; QI noise between FEdges is voted away
        differ = (
            (fe_nature[f1] != fe_nature[f2])
            | (fe_smooth[f1] != fe_smooth[f2])
            | (sv_shape[fe_v[f1, 0]] != sv_shape[fe_v[f2, 0]])
        )
        brk[two[differ]] = True

    chains, reversed_fe, brk = _chain(fe_v, brk, inc_ptr, inc_fe, inc_end)
    # orient FEdges along their ViewEdge
    rev = reversed_fe
    fe_v[rev] = fe_v[rev][:, ::-1]
    fe_faces[rev] = fe_faces[rev][:, ::-1]
    ve_fedges = np.concatenate(chains) if chains else np.zeros(0, np.int64)
    ve_offsets = np.r_[0, np.cumsum([len(c) for c in chains])].astype(np.int64)
    n_ve = len(chains)
    fe_viewedge = np.empty(m, np.int64)
    fe_viewedge[ve_fedges] = np.repeat(np.arange(n_ve), np.diff(ve_offsets))
    first_fe = ve_fedges[ve_offsets[:-1]] if n_ve else np.zeros(0, np.int64)
    last_fe = ve_fedges[ve_offsets[1:] - 1] if n_ve else np.zeros(0, np.int64)

    # ViewVertices: one per break SVertex, a TVertex for each front/back pair
    vv_of_sv = np.full(n_sv, -1, np.int64)
    t_front, t_back = t_pairs[:, 0], t_pairs[:, 1]
    n_t = len(t_pairs)
    vv_of_sv[t_front] = np.arange(n_t)
    vv_of_sv[t_back] = np.arange(n_t)
    others = np.nonzero(brk & (vv_of_sv < 0))[0]
    vv_of_sv[others] = n_t + np.arange(len(others))
    vv_nature = np.concatenate(
        [
            np.full(n_t, N.VIEW_VERTEX | N.T_VERTEX),
            np.full(len(others), N.VIEW_VERTEX | N.NON_T_VERTEX),
        ]
    ).astype(np.int64)
    vv_nature[n_t:][cusp[others]] |= N.CUSP
    vv_svertices = np.concatenate(
        [t_pairs, np.stack([others, np.full(len(others), -1)], axis=1)]
    ).astype(np.int64)
    sv_a = fe_v[first_fe, 0]
    sv_b = fe_v[last_fe, 1]
    ve_vertices = np.stack([vv_of_sv[sv_a], vv_of_sv[sv_b]], axis=1)
    if np.any(ve_vertices < 0):
        raise ViewMapError("internal error: a ViewEdge ends at no ViewVertex")

    # adjacency: edges around each vertex, counter-clockwise by their direction there
    p2 = sv_point2d[:, :2]
    dir_a = p2[fe_v[first_fe, 1]] - p2[sv_a]
    dir_b = p2[fe_v[last_fe, 0]] - p2[sv_b]
    inc_vv = np.concatenate([ve_vertices[:, 0], ve_vertices[:, 1]])
    inc_edge = np.concatenate([np.arange(n_ve), np.arange(n_ve)])
    inc_in = np.concatenate([np.zeros(n_ve, bool), np.ones(n_ve, bool)])
    inc_svx = np.concatenate([sv_a, sv_b])
    d = np.concatenate([dir_a, dir_b])
    angle = np.arctan2(d[:, 1], d[:, 0]) if len(d) else np.zeros(0)
    order = np.lexsort((angle, inc_vv))
    n_vv = len(vv_nature)
    vv_edge_offsets = np.r_[0, np.cumsum(np.bincount(inc_vv, minlength=n_vv))].astype(np.int64)

    # per-ViewEdge visibility: the QI most of its length has, which all its FEdges then take
    p2 = sv_point2d[:, :2]
    weight = np.linalg.norm(p2[fe_v[:, 1]] - p2[fe_v[:, 0]], axis=1) + 1e-9
    ve_qi = _vote(fe_viewedge, fe_qi.astype(np.int64), weight, n_ve)
    agrees = fe_qi == ve_qi[fe_viewedge] if m else np.zeros(0, bool)
    fe_qi = ve_qi[fe_viewedge].astype(np.int32) if m else fe_qi
    ve_nature = fe_nature[first_fe] if n_ve else np.zeros(0, np.int64)
    ve_shape = sv_shape[sv_a] if n_ve else np.zeros(0, np.int32)
    occ_shapes, occ_offsets = _occluder_shapes(mesh, vis, fe_viewedge, n_ve, agrees)
    occludee = np.where(
        vis.occludee_face >= 0, mesh.face_object[np.maximum(vis.occludee_face, 0)], -1
    )
    ve_occludee = _vote(fe_viewedge, occludee + 1, weight, n_ve) - 1
    # a depth discontinuity: the surface behind is farther than a few pixel footprints
    if n_ve:
        foot = camera.pixel_footprint(mid[first_fe])
        ve_depth_discontinuity = occludee_mask[first_fe] & (
            vis.occludee_distance[first_fe] > 4.0 * foot
        )
    else:
        ve_depth_discontinuity = np.zeros(0, bool)

    return ViewMap(
        scene=scene,
        sv_point3d=sv_point3d,
        sv_point2d=sv_point2d,
        sv_normal=sv_normal,
        sv_shape=sv_shape.astype(np.int64),
        fe_vertices=fe_v,
        fe_nature=fe_nature,
        fe_faces=fe_faces,
        fe_smooth=fe_smooth,
        fe_qi=fe_qi,
        fe_viewedge=fe_viewedge,
        ve_offsets=ve_offsets,
        ve_fedges=ve_fedges,
        ve_nature=ve_nature,
        ve_qi=ve_qi.astype(np.int64),
        ve_shape=ve_shape.astype(np.int64),
        ve_vertices=ve_vertices,
        ve_occluder_offsets=occ_offsets,
        ve_occluders=occ_shapes,
        ve_occludee=ve_occludee.astype(np.int64),
        ve_depth_discontinuity=ve_depth_discontinuity,
        ve_time_stamp=np.zeros(n_ve, np.int64),
        vv_nature=vv_nature,
        vv_svertices=vv_svertices,
        vv_edge_offsets=vv_edge_offsets,
        vv_edges=inc_edge[order],
        vv_edge_incoming=inc_in[order],
        vv_edge_svertex=inc_svx[order],
        sv_curvature=sv_k,
        sv_principal_directions=sv_dirs,
        fe_occludee=occludee.astype(np.int64),
        fe_occludee_distance=vis.occludee_distance,
    )


def _cusps(camera, points, normals, fe_v, fe_smooth, fe_nature, degree, inc_ptr, inc_fe, inc_end):
    """SVertices where a smooth silhouette turns back on itself in the image.

    Along a silhouette oriented with the front-facing side on its left, the view vector lies
    in the tangent plane; ``(AB × n) · v`` changes sign where it crosses the tangent (a cusp),
    between the visible convex part and the hidden concave part.

    Returns
    -------
    ndarray of shape (S,), bool
    """
    n_sv = len(points)
    out = np.zeros(n_sv, bool)
    smooth_sil = fe_smooth & ((fe_nature & N.SILHOUETTE) != 0)
    if not smooth_sil.any():
        return out
    a, b = fe_v[:, 0], fe_v[:, 1]
    mid = 0.5 * (points[a] + points[b])
    n = normalize(normals[a] + normals[b])
    v = camera.view_vectors(mid)
    side = dot(np.cross(points[b] - points[a], n), v)
    two = np.nonzero(degree == 2)[0]
    f1, f2 = inc_fe[inc_ptr[two]], inc_fe[inc_ptr[two] + 1]
    e1, e2 = inc_end[inc_ptr[two]], inc_end[inc_ptr[two] + 1]
    both = smooth_sil[f1] & smooth_sil[f2]
    # orientation-consistent comparison: one FEdge must end where the other starts
    consistent = e1 != e2
    s1, s2 = side[f1], np.where(consistent, side[f2], -side[f2])
    out[two[both & (np.sign(s1) * np.sign(s2) < 0)]] = True
    return out


def _chain(fe_v, brk, inc_ptr, inc_fe, inc_end):
    """Walk FEdges into maximal chains between break SVertices.

    Returns
    -------
    chains : list of ndarray
        FEdge ids of each chain, in order.
    reversed_fe : ndarray of shape (M,), bool
        FEdges walked from their second vertex to their first.
    brk : ndarray of shape (S,), bool
        Break vertices, with the start of each closed loop added.
    """
    m = len(fe_v)
    a = fe_v[:, 0].tolist()
    b = fe_v[:, 1].tolist()
    ptr = inc_ptr.tolist()
    ife = inc_fe.tolist()
    iend = inc_end.tolist()
    br = brk.tolist()
    visited = bytearray(m)
    rev = bytearray(m)
    chains = []

    def walk(fe, backwards):
        seq = []
        while True:
            visited[fe] = 1
            rev[fe] = backwards
            seq.append(fe)
            v = a[fe] if backwards else b[fe]
            if br[v]:
                return seq
            p = ptr[v]
            nxt, end = (ife[p + 1], iend[p + 1]) if ife[p] == fe else (ife[p], iend[p])
            if visited[nxt]:
                return seq
            fe, backwards = nxt, end == 1

    starts = np.nonzero(brk)[0].tolist()
    for wanted_end in (0, 1):  # prefer walking FEdges forwards
        for v in starts:
            for p in range(ptr[v], ptr[v + 1]):
                fe = ife[p]
                if iend[p] == wanted_end and not visited[fe]:
                    chains.append(walk(fe, wanted_end == 1))
    for fe in range(m):  # what is left are closed loops with no vertex on them
        if not visited[fe]:
            br[a[fe]] = True
            chains.append(walk(fe, False))
    return (
        [np.asarray(c, np.int64) for c in chains],
        np.frombuffer(bytes(rev), np.uint8).astype(bool) if m else np.zeros(0, bool),
        np.asarray(br, bool),
    )


def _vote(group, value, weight, n):
    """Per group, the value with the largest total weight (ties: the smallest value).

    Parameters
    ----------
    group : ndarray of shape (M,), int
    value : ndarray of shape (M,), non-negative int
    weight : ndarray of shape (M,)
    n : int
        Number of groups.

    Returns
    -------
    ndarray of shape (n,), int64
    """
    if n == 0 or len(group) == 0:
        return np.zeros(n, np.int64)
    k = int(value.max()) + 1
    total = np.bincount(group * k + value, weights=weight, minlength=n * k).reshape(n, k)
    return np.argmax(total, axis=1).astype(np.int64)


def _occluder_shapes(mesh, vis, fe_viewedge, n_ve, use=None):
    """Unique object indices in front of each ViewEdge, as (values, offsets).

    ``use`` (M,) bool picks the FEdges whose occluders count (those agreeing with their
    ViewEdge's QI).
    """
    counts = np.diff(vis.occluder_offsets)
    if len(vis.occluder_faces) == 0 or n_ve == 0:
        return np.zeros(0, np.int64), np.zeros(n_ve + 1, np.int64)
    owner = np.repeat(fe_viewedge, counts)
    shape = mesh.face_object[vis.occluder_faces].astype(np.int64)
    if use is not None:
        keep = np.repeat(use, counts)
        owner, shape = owner[keep], shape[keep]
        if len(owner) == 0:
            return np.zeros(0, np.int64), np.zeros(n_ve + 1, np.int64)
    key = np.unique(owner * np.int64(len(mesh.face_object) + 1) + shape)
    ve = key // (len(mesh.face_object) + 1)
    sh = key % (len(mesh.face_object) + 1)
    offsets = np.r_[0, np.cumsum(np.bincount(ve, minlength=n_ve))].astype(np.int64)
    return sh, offsets
