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
from linework.viewmap.creation import first_corner, freestyle_order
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
    sv_key = segments.keys.reshape(-1, 3)[first]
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

    # 2D crossings: split both FEdges, the nearer one gives the TVertex's front SVertex. As
    # in Freestyle, only crossings with a silhouette or a border count: where two lines on
    # surfaces (creases, say) cross in the image, neither hides the other there
    sv_point2d = camera.project(sv_point3d) if len(sv_point3d) else np.zeros((0, 3))
    p2 = sv_point2d[:, :2]
    ci, cj, ti, tj = segment_crossings(p2[fe_v[:, 0]], p2[fe_v[:, 1]], exclude=fe_v)
    outline = (fe_nature & (N.SILHOUETTE | N.BORDER)) != 0
    occluding = outline[ci] | outline[cj]
    ci, cj, ti, tj = ci[occluding], cj[occluding], ti[occluding], tj[occluding]
    n_sv = len(sv_point3d)
    k = len(ci)
    t_pairs = np.zeros((0, 2), np.int64)
    # the FEdges before cutting, and where each cut SVertex lies on them (Freestyle's order)
    parent_v, parent_smooth, parent_faces = fe_v.copy(), fe_smooth.copy(), fe_faces.copy()
    parent_nature = fe_nature.copy()
    fe_parent = np.arange(m)
    sv_cut, sv_cut_t = np.full(n_sv, -1, np.int64), np.zeros(n_sv)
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
        fe_parent = parent
        sv_cut = np.concatenate([sv_cut, cut_fe])
        sv_cut_t = np.concatenate([sv_cut_t, cut_t])
        sv_key = np.concatenate([sv_key, np.zeros((2 * k, 3), sv_key.dtype)])
        m = len(fe_v)
        sv_point2d = camera.project(sv_point3d)

    # a closed loop of smooth lines is opened where Freestyle's walk over the faces found it
    dup = _smooth_loop_starts(fe_v, fe_smooth, fe_faces[:, 0], len(sv_point3d))
    if len(dup):
        fe_v = _open_loops(fe_v, dup, len(sv_point3d))
        sv_point3d, sv_normal, sv_shape, sv_k, sv_dirs, sv_point2d, sv_cut, sv_cut_t = (
            np.concatenate([x, x[dup]])
            for x in (sv_point3d, sv_normal, sv_shape, sv_k, sv_dirs, sv_point2d, sv_cut, sv_cut_t)
        )
    n_sv = len(sv_point3d)

    # incidence of SVertices
    inc_sv = fe_v.ravel()
    inc_order = np.argsort(inc_sv, kind="stable")
    degree = np.bincount(inc_sv, minlength=n_sv)
    inc_ptr = np.r_[0, np.cumsum(degree)]
    inc_fe = inc_order // 2
    inc_end = inc_order % 2

    cusp = _cusps(camera, sv_point3d, sv_normal, fe_v, fe_smooth, fe_nature)

    # visibility of every FEdge
    mid = 0.5 * (sv_point3d[fe_v[:, 0]] + sv_point3d[fe_v[:, 1]]) if m else np.zeros((0, 3))
    occludee_mask = (fe_nature & (N.SILHOUETTE | N.BORDER)) != 0
    vis = fedge_visibility(mesh, camera, mid, fe_faces, occludee_mask, fe_smooth)
    fe_qi = vis.qi

    # break SVertices: where a ViewEdge must end
    brk = degree != 2
    brk[t_pairs.ravel()] = True
    brk |= cusp
    # Freestyle makes one ViewEdge of every mesh edge of a sharp line (crease, border, polygonal
    # silhouette …): a ViewVertex at each mesh vertex along it
    sharp_sv = np.zeros(n_sv, bool)
    sharp_sv[fe_v[~fe_smooth].ravel()] = True
    sharp_sv[t_pairs.ravel()] = False
    brk |= sharp_sv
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
    # ViewEdges in the order Freestyle makes them, with its Ids
    line_key = _line_keys(mesh, parent_v, parent_smooth, parent_faces, parent_nature, sv_shape,
                          sv_key)  # fmt: skip
    order, ve_ids = freestyle_order(chains, fe_v, rev, fe_parent, parent_v, sv_cut, sv_cut_t,
                                    cusp, line_key, sv_point2d[:, :2])  # fmt: skip
    chains = [chains[i] for i in order.tolist()]
    ve_ids = ve_ids[order]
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

    # adjacency: edges around each vertex, counter-clockwise by the direction of each
    # ViewEdge's FEdge at the vertex (along the ViewEdge: an incoming edge points at the
    # vertex), from just above the +x axis round to it, as Freestyle orders them
    p2 = sv_point2d[:, :2]
    dir_a = p2[fe_v[first_fe, 1]] - p2[sv_a]
    dir_b = p2[sv_b] - p2[fe_v[last_fe, 0]]
    inc_vv = np.concatenate([ve_vertices[:, 0], ve_vertices[:, 1]])
    inc_edge = np.concatenate([np.arange(n_ve), np.arange(n_ve)])
    inc_in = np.concatenate([np.zeros(n_ve, bool), np.ones(n_ve, bool)])
    inc_svx = np.concatenate([sv_a, sv_b])
    order = np.lexsort((inc_in, _turn_from_x_axis(np.concatenate([dir_a, dir_b])), inc_vv))
    n_vv = len(vv_nature)
    vv_edge_offsets = np.r_[0, np.cumsum(np.bincount(inc_vv, minlength=n_vv))].astype(np.int64)

    # per-ViewEdge visibility, by Freestyle's majority rule, which all its FEdges then take
    occludee = np.where(
        vis.occludee_face >= 0, mesh.face_object[np.maximum(vis.occludee_face, 0)], -1
    )
    ve_qi, ve_occludee = _majority_visibility(ve_fedges, ve_offsets, fe_qi, occludee)
    agrees = fe_qi == ve_qi[fe_viewedge] if m else np.zeros(0, bool)
    fe_qi = ve_qi[fe_viewedge].astype(np.int32) if m else fe_qi
    ve_nature = fe_nature[first_fe] if n_ve else np.zeros(0, np.int64)
    ve_shape = sv_shape[sv_a] if n_ve else np.zeros(0, np.int32)
    occ_shapes, occ_offsets = _occluder_shapes(mesh, vis, fe_viewedge, n_ve, agrees)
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
        ve_id=ve_ids,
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


def _cusps(camera, points, normals, fe_v, fe_smooth, fe_nature):
    """SVertices where a smooth silhouette turns back on itself in the image.

    Along a silhouette oriented with the front-facing side on its left, the view vector lies
    in the tangent plane; the cosine between the unit ``AB × n`` and the unit view vector
    changes sign where the line crosses the tangent (a cusp), between the visible convex part
    and the hidden concave part. As in Freestyle, each line is walked from its start with a
    state taken from the sign on its first FEdge, and the state flips only where the cosine
    passes beyond 0.1 the other way (so that a line grazing the tangent does not flicker); the
    cusp is the start of the FEdge where it flips. ``n`` is the normal at the FEdge's end (at
    the line's first FEdge, the sum of the normals at both ends), as Freestyle's smooth FEdges
    carry it.

    Returns
    -------
    ndarray of shape (S,), bool
    """
    n_sv = len(points)
    out = np.zeros(n_sv, bool)
    sil = np.nonzero(fe_smooth & ((fe_nature & N.SILHOUETTE) != 0))[0]
    if len(sil) == 0:
        return out
    # the lines: runs of smooth silhouette FEdges between SVertices that do not join two
    sub_v = fe_v[sil]
    sub_inc = sub_v.ravel()
    sub_order = np.argsort(sub_inc, kind="stable")
    sub_degree = np.bincount(sub_inc, minlength=n_sv)
    sub_ptr = np.r_[0, np.cumsum(sub_degree)]
    lines, reversed_fe, _ = _chain(sub_v, sub_degree != 2, sub_ptr, sub_order // 2, sub_order % 2)
    walk = np.concatenate(lines)
    flip = reversed_fe[walk]
    a = np.where(flip, sub_v[walk, 1], sub_v[walk, 0])
    b = np.where(flip, sub_v[walk, 0], sub_v[walk, 1])
    first = np.zeros(len(walk), bool)
    first[np.r_[0, np.cumsum([len(c) for c in lines])[:-1]]] = True
    n = np.where(first[:, None], normals[a] + normals[b], normals[b])
    across = normalize(np.cross(points[b] - points[a], n))
    cosine = dot(across, -camera.view_vectors(0.5 * (points[a] + points[b])))
    # +1 / -1 where the cosine decides the state, 0 where the state carries on
    mark = np.where(cosine > 0.1, 1, np.where(cosine < -0.1, -1, 0))
    mark[first] = np.where(cosine[first] > 0.0, 1, -1)
    last_mark = np.maximum.accumulate(np.where(mark != 0, np.arange(len(walk)), 0))
    state = mark[last_mark]
    flips = np.r_[False, state[1:] != state[:-1]] & ~first
    out[a[flips]] = True
    return out


def _line_keys(mesh, parent_v, parent_smooth, parent_faces, parent_nature, sv_shape, sv_key):
    """Sort keys of the lines Freestyle makes first (see :mod:`linework.viewmap.creation`).

    Per object, smooth lines by the first face they cross, then sharp ones by where their
    mesh edge first comes up in the faces (lines on no mesh edge last).

    Returns
    -------
    ndarray of shape (P, 4), int64
        (object, 0 smooth / 1 sharp, face or position, nature) of each FEdge before cutting.
    """
    p = len(parent_v)
    out = np.zeros((p, 4), np.int64)
    if p == 0:
        return out
    out[:, 0] = sv_shape[parent_v[:, 0]]
    out[:, 1] = ~parent_smooth
    out[:, 3] = parent_nature
    out[:, 2] = np.where(parent_smooth, parent_faces[:, 0], 0)
    sharp = np.nonzero(~parent_smooth)[0]
    if len(sharp):
        ka, kb = sv_key[parent_v[sharp, 0]], sv_key[parent_v[sharp, 1]]
        on_vertices = (ka[:, 0] == KEY_VERTEX) & (kb[:, 0] == KEY_VERTEX)
        where = first_corner(mesh.faces, parent_faces[sharp], ka[:, 1], kb[:, 1])
        beyond = 3 * len(mesh.faces) + sharp  # not along a mesh edge: after the others
        out[sharp, 2] = np.where(on_vertices & (where < 3 * len(mesh.faces)), where, beyond)
    return out


def _turn_from_x_axis(d):
    """Angles of 2D directions in (0, 2π], rounded to 1e-9 so that the two halves of an FEdge
    cut at a crossing tie (the outgoing half then comes first, as in Freestyle).

    Parameters
    ----------
    d : ndarray of shape (k, 2)

    Returns
    -------
    ndarray of shape (k,)
    """
    if len(d) == 0:
        return np.zeros(0)
    angle = np.arctan2(d[:, 1], d[:, 0])
    angle = np.where(angle <= 0.0, angle + 2.0 * np.pi, angle)
    return np.round(angle, 9)


def _smooth_loop_starts(fe_v, fe_smooth, fe_face, n_sv):
    """The SVertex at which each closed loop of smooth FEdges begins.

    Freestyle builds smooth lines by walking from face to face, starting from the first face
    (in the mesh's order) that a line crosses; on a closed loop the walk comes back to that
    face and stops, so the loop is a line from the point where it enters its first face round
    to the same point, with a ViewVertex at each end. A loop here is a connected set of
    smooth FEdges whose SVertices all join exactly two FEdges; a loop whose FEdges do not
    follow one another head to tail is left closed.

    Parameters
    ----------
    fe_v : ndarray of shape (M, 2)
        SVertex ids of each FEdge (smooth ones oriented along their line).
    fe_smooth : ndarray of shape (M,), bool
    fe_face : ndarray of shape (M,)
        The face a smooth FEdge lies in.
    n_sv : int
        Number of SVertices.

    Returns
    -------
    ndarray of shape (L,), int64
        One SVertex per loop, where the loop enters the lowest-numbered face it crosses.
    """
    smooth = np.nonzero(fe_smooth)[0]
    if len(smooth) == 0:
        return np.zeros(0, np.int64)
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    degree = np.bincount(fe_v.ravel(), minlength=n_sv)
    e = fe_v[smooth]
    graph = coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(n_sv, n_sv))
    _, label = connected_components(graph, directed=False)
    n_label = int(label.max()) + 1
    fe_label = label[e[:, 0]]
    n_fe = np.bincount(fe_label, minlength=n_label)
    used = np.unique(e.ravel())
    n_used = np.bincount(label[used], minlength=n_label)
    bad = np.bincount(label[used], weights=degree[used] != 2, minlength=n_label)
    starts_once = np.bincount(e[:, 0], minlength=n_sv) == 1
    tail_to_head = np.bincount(label[used], weights=~starts_once[used], minlength=n_label)
    closed = (n_fe == n_used) & (bad == 0) & (tail_to_head == 0) & (n_fe > 0)
    keep = closed[fe_label]
    if not keep.any():
        return np.zeros(0, np.int64)
    loop_fe, loop_label = smooth[keep], fe_label[keep]
    # the FEdge ending where each loop FEdge starts: a face's line may be cut in pieces (at
    # crossings), and the walk enters the face at the piece whose predecessor lies elsewhere
    prev = np.full(n_sv, -1, np.int64)
    prev[fe_v[loop_fe, 1]] = loop_fe
    before = prev[fe_v[loop_fe, 0]]
    same_face = fe_face[before] == fe_face[loop_fe]
    order = np.lexsort((same_face, fe_face[loop_fe], loop_label))
    first = np.r_[True, loop_label[order][1:] != loop_label[order][:-1]]
    return fe_v[loop_fe[order[first]], 0].astype(np.int64)


def _open_loops(fe_v, starts, n_sv):
    """Give each loop a second SVertex at its start: the FEdge that closed it ends there.

    The new SVertices are numbered ``n_sv, n_sv + 1, …`` in the order of ``starts``.

    Returns
    -------
    ndarray of shape (M, 2)
    """
    fe_v = fe_v.copy()
    new_id = np.full(n_sv, -1, np.int64)
    new_id[starts] = n_sv + np.arange(len(starts))
    ends = new_id[fe_v[:, 1]] >= 0
    fe_v[ends, 1] = new_id[fe_v[ends, 1]]
    return fe_v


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


def _majority_visibility(ve_fedges, ve_offsets, fe_qi, fe_occludee):
    """QI and occludee of each ViewEdge from its FEdges', as Freestyle takes them.

    With ``h = ceil(n / 2)`` for a ViewEdge of ``n`` FEdges, its FEdges are looked at in
    order until one QI has come up ``h`` times (or all are seen); the ViewEdge's QI is the
    smallest value that ``h`` of those seen are at or below (an upper median). Its occludee
    is the object behind the first of them that has one, if more than half of them have one.

    Parameters
    ----------
    ve_fedges, ve_offsets : ndarray
        The FEdges of each ViewEdge in order (ragged).
    fe_qi : ndarray of shape (M,)
    fe_occludee : ndarray of shape (M,)
        Object behind each FEdge, -1 for none.

    Returns
    -------
    qi, occludee : ndarray of shape (n,), int64
    """
    n_ve = len(ve_offsets) - 1
    if n_ve <= 0 or len(ve_fedges) == 0:
        return np.zeros(max(n_ve, 0), np.int64), np.full(max(n_ve, 0), -1, np.int64)
    counts = np.diff(ve_offsets)
    ve = np.repeat(np.arange(n_ve), counts)
    pos = np.arange(len(ve_fedges)) - ve_offsets[ve]
    q = np.asarray(fe_qi, np.int64)[ve_fedges]
    half = (counts + 1) // 2
    # how often each FEdge's QI has come up on its ViewEdge so far (itself included)
    by = np.lexsort((pos, q, ve))
    group_start = np.r_[True, (ve[by][1:] != ve[by][:-1]) | (q[by][1:] != q[by][:-1])]
    start_at = np.maximum.accumulate(np.where(group_start, np.arange(len(by)), 0))
    seen = np.empty(len(by), np.int64)
    seen[by] = np.arange(len(by)) - start_at + 1
    # the FEdges looked at: up to the first where a QI reaches h
    stop = np.full(n_ve, np.iinfo(np.int64).max)
    reached = seen >= half[ve]
    np.minimum.at(stop, ve[reached], pos[reached])
    looked = pos <= stop[ve]
    # the h-th smallest QI among them
    lv, lq = ve[looked], q[looked]
    srt = np.lexsort((lq, lv))
    first = np.searchsorted(lv[srt], np.arange(n_ve))
    qi = lq[srt][first + half - 1]
    # the occludee: the first looked-at FEdge's that has one, if more than half have one
    occ = np.asarray(fe_occludee, np.int64)[ve_fedges]
    n_looked = np.bincount(lv, minlength=n_ve)
    has = looked & (occ >= 0)
    n_has = np.bincount(ve[has], minlength=n_ve)
    first_has = np.full(n_ve, np.iinfo(np.int64).max)
    np.minimum.at(first_has, ve[has], pos[has])
    occludee = np.full(n_ve, -1, np.int64)
    keep = 2 * n_has > n_looked
    occludee[keep] = occ[ve_offsets[:-1][keep] + first_has[keep]]
    return qi.astype(np.int64), occludee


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
