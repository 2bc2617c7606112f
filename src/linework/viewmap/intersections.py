"""Intersection lines: where faces of the mesh pass through each other.

Freestyle only draws lines that lie on mesh edges or inside single faces; the curves along
which two objects interpenetrate (or one object passes through itself) are lost. This module
finds them as :class:`~linework.viewmap.segments.FeatureSegments` of nature ``INTERSECTION``.

Method
------
*Broad phase.* Each face is bounded by the ball about its centroid through its farthest
corner; pairs of overlapping balls are found with k-d trees (scipy's ``cKDTree``), by levels of
doubling face size so that a few large faces (a ground plane under a detailed model) do not
widen the search for all the others (:func:`candidate_pairs`); the faces' bounding boxes must
overlap too (balls are loose around long thin faces). Pairs of faces that share a
vertex are dropped (within one object, sharing a vertex position counts too, so that unwelded
seams do not count), and so are degenerate faces.

*Narrow phase.* A pair (f, g) intersects along the segment between the points where an edge of
one triangle pierces the other triangle (there are exactly two such points in general
position). An edge pierces a triangle when its end points lie on opposite sides of the
triangle's plane and its line passes inside the triangle's three edges (the orientations of the
line against the three cyclically directed edges agree). All these tests are signs of one
predicate, the orientation of four mesh vertices (:func:`orient3d`), which is evaluated on the
vertices sorted by index so that every face pair that meets the same mesh elements takes the
same decision about them in floating point, and whose exact zeros are resolved by Simulation
of Simplicity, a symbolic perturbation of the vertices. Degenerate configurations (a vertex on
another object's face, an edge through another edge, faces resting on each other) are thereby
handled as one consistent general-position configuration, and the curves stay closed. Coplanar
pairs (all six corners exactly on the other plane) are skipped: they give no line.

*Keys.* The end point where mesh edge ``e`` pierces face ``h`` gets the key
``(KEY_INTERSECTION, e, h)``, so the two face pairs on either side of ``e`` share it (and
compute it identically: the same point to the bit). Where a curve runs exactly through a mesh
vertex or an edge-edge crossing, the perturbation leaves segments of length zero between two
such keys; they are removed and their keys merged into the lexicographically smaller one, so
that chains stay connected (such a key may then name an edge or face of a neighbouring pair
through the same point).

*Orientation.* Every segment runs along ``cross(n0, n1)``, the face normals of
``faces[:, 0]`` and ``faces[:, 1]``: walking along it on ``faces[:, 1]`` (normal up),
``faces[:, 0]``'s normal points to the left, i.e. the part of surface 1 outside surface 0 is on
the left. The order of the two
faces is first chosen by (object, face index), which already orients every curve between two
objects consistently; then, so that self-intersection curves chain head to tail too, each chain
of segments is made consistent with its lowest-numbered segment by swapping the roles of the
two faces of the others where needed. (A double curve that swaps its two sheets after one turn,
as on a Boy's surface, cannot be oriented; it is left as it comes.)

``normals`` holds the face normal of ``faces[:, 0]`` at both ends (an intersection line is a
crease between two surfaces; the first face is the one it is drawn as part of), and ``smooth``
is False: the segments are straight within both faces.
"""

from __future__ import annotations

import numpy as np

from linework.errors import ViewMapError
from linework.viewmap.nature import INTERSECTION
from linework.viewmap.segments import KEY_INTERSECTION, FeatureSegments

# corner k of a face is followed by corner NEXT[k]; face edge k runs from k to NEXT[k]
NEXT = np.array([1, 2, 0])


def intersection_segments(mesh, *, self_intersections=True, level_ratio=1.5):
    """Segments along which faces of ``mesh`` cross each other.

    Parameters
    ----------
    mesh : Mesh
        The whole scene; faces of different objects and of the same object are tested.
    self_intersections : bool, optional
        If False, only pairs of faces of different objects (``mesh.face_object``) count.
    level_ratio : float, optional
        Broad phase: faces up to this many median face radii are searched together, larger
        ones by doubling levels (see :func:`candidate_pairs`). Only speed depends on it.

    Returns
    -------
    FeatureSegments
        One row per intersecting face pair; see the module docstring for keys, orientation and
        normals. ``faces`` holds the two faces.
    """
    if not level_ratio > 0:
        raise ViewMapError(f"intersection level_ratio must be positive, got {level_ratio!r}")
    if mesh.n_faces < 2:
        return FeatureSegments.empty()
    verts = mesh.vertices
    tri = verts[mesh.faces]
    usable = np.any(mesh.face_cross != 0, axis=1) & np.isfinite(tri).all(axis=(1, 2))
    idx = np.nonzero(usable)[0]
    if len(idx) < 2:
        return FeatureSegments.empty()
    # every point of a triangle lies within its bounding ball about the centroid (with a little
    # slack for rounding), so triangles that meet have overlapping balls
    centers = tri[idx].mean(axis=1)
    radii = np.sqrt(np.max(np.sum((tri[idx] - centers[:, None, :]) ** 2, axis=2), axis=1))
    radii = radii * (1.0 + 1e-9) + 1e-300
    a, b = candidate_pairs(centers, radii, level_ratio)
    face_radius = np.zeros(mesh.n_faces)
    face_radius[idx] = radii
    a, b = idx[a], idx[b]
    # balls are loose around long thin faces: the bounding boxes must overlap too
    lo, hi = tri.min(axis=1), tri.max(axis=1)
    for ax in range(3):
        lo_ax, hi_ax = np.ascontiguousarray(lo[:, ax]), np.ascontiguousarray(hi[:, ax])
        ok = (lo_ax[a] <= hi_ax[b]) & (lo_ax[b] <= hi_ax[a])
        a, b = a[ok], b[ok]

    # adjacent faces touch by construction: not a crossing. Within an object, a common vertex
    # position counts too (unwelded seams); across objects it does not, since a surface may
    # well pass through another's vertex
    same_object = mesh.face_object[a] == mesh.face_object[b]
    pos = _position_ids(verts)
    share = np.zeros(len(a), bool)
    for j in range(3):
        va = np.where(same_object, pos[mesh.faces[a, j]], mesh.faces[a, j])
        for k in range(3):
            vb = mesh.faces[b, k]
            share |= va == np.where(same_object, pos[vb], vb)
    keep = ~share
    if not self_intersections:
        keep &= ~same_object
    a, b = a[keep], b[keep]

    # the first face of a pair is the lower one by (object, face index)
    obj = mesh.face_object.astype(np.int64)
    swap = (obj[b] < obj[a]) | ((obj[b] == obj[a]) & (b < a))
    f = np.where(swap, b, a)
    g = np.where(swap, a, b)

    f, g, points, keys = _pair_segments(mesh, f, g, face_radius)
    if len(f) == 0:
        return FeatureSegments.empty()
    f, g, points, keys = _merge_degenerate(mesh, f, g, points, keys)
    if len(f) == 0:
        return FeatureSegments.empty()
    flip = _chain_flips(keys)
    points[flip] = points[flip][:, ::-1]
    keys[flip] = keys[flip][:, ::-1]
    faces = np.stack([np.where(flip, g, f), np.where(flip, f, g)], axis=1)
    n = len(faces)
    normals = np.repeat(mesh.face_normals[faces[:, 0]][:, None, :], 2, axis=1)
    return FeatureSegments(
        points=points,
        keys=keys,
        normals=normals,
        nature=np.full(n, INTERSECTION, np.int64),
        faces=faces,
        smooth=np.zeros(n, bool),
    )


# --- broad phase -----------------------------------------------------------------------------


def candidate_pairs(centers, radii, level_ratio=1.5):
    """Pairs of balls that overlap (touching counts), through k-d trees.

    A single radius query over all balls costs little when the balls are of similar sizes but
    degenerates when a few are much larger (a ground plane under a detailed model). So the
    balls are split into levels: level 0 holds those up to ``level_ratio`` median radii,
    level L those up to twice the size of level L - 1, and each pair is found once, at the
    level of its larger ball, with a search radius set by that level's largest ball.

    Parameters
    ----------
    centers : ndarray of shape (N, 3)
    radii : ndarray of shape (N,)
    level_ratio : float, optional
        Size of the finest level, in median radii. Only speed depends on it.

    Returns
    -------
    a, b : ndarray of shape (P,), int64
        Each overlapping pair once, in no particular order.
    """
    from scipy.spatial import cKDTree

    centers = np.asarray(centers, np.float64)
    radii = np.asarray(radii, np.float64)
    n = len(centers)
    empty = np.zeros(0, np.int64)
    if n < 2:
        return empty, empty
    base = level_ratio * float(np.median(radii))
    level = np.zeros(n, np.int64)
    if base > 0:
        big = radii > base
        if big.any():
            level[big] = np.ceil(np.log2(radii[big] / base)).astype(np.int64)
            level[big] += radii[big] > base * 2.0 ** level[big]  # log2 rounding
    levels = np.unique(level)
    tree = cKDTree(centers)
    out_a, out_b = [], []
    first = levels[0]
    reach = 2.0 * float(radii[level == first].max())
    pairs = tree.query_pairs(reach, output_type="ndarray").astype(np.int64, copy=False)
    if len(levels) > 1:
        # larger balls near small ones are found again at their own level
        pairs = pairs[(level[pairs[:, 0]] == first) & (level[pairs[:, 1]] == first)]
    out_a.append(pairs[:, 0])
    out_b.append(pairs[:, 1])
    for lev in levels[1:]:
        top = np.nonzero(level == lev)[0]
        reach = 2.0 * float(radii[top].max())
        found = cKDTree(centers[top]).sparse_distance_matrix(tree, reach, output_type="ndarray")
        i = top[found["i"].astype(np.int64)]
        j = found["j"].astype(np.int64)
        keep = (level[j] < lev) | ((level[j] == lev) & (j > i))
        out_a.append(i[keep])
        out_b.append(j[keep])
    a = np.concatenate(out_a)
    b = np.concatenate(out_b)
    # exact ball test on the candidates, column by column for speed
    gap = np.zeros(len(a))
    for ax in range(3):
        col = np.ascontiguousarray(centers[:, ax])
        gap += (col[a] - col[b]) ** 2
    keep = gap <= (radii[a] + radii[b]) ** 2
    return a[keep], b[keep]


def _position_ids(points):
    """Ids of the distinct positions, equal for exactly coincident points, shape (V,)."""
    n = len(points)
    if n == 0:
        return np.zeros(0, np.int64)
    order = np.lexsort((points[:, 2], points[:, 1], points[:, 0]))
    p = points[order]
    new = np.ones(n, bool)
    new[1:] = np.any(p[1:] != p[:-1], axis=1)
    ids = np.empty(n, np.int64)
    ids[order] = np.cumsum(new) - 1
    return ids


# --- narrow phase ----------------------------------------------------------------------------


def _pair_segments(mesh, f, g, radius, chunk=1 << 20):
    """Intersection segments of the face pairs (f, g), in chunks to bound memory."""
    out = [
        _pair_segments_chunk(mesh, f[i : i + chunk], g[i : i + chunk], radius)
        for i in range(0, len(f), chunk)
    ]
    if not out:
        out = [_pair_segments_chunk(mesh, f, g, radius)]
    return tuple(np.concatenate(parts) for parts in zip(*out, strict=True))


def _pair_segments_chunk(mesh, f, g, radius):
    """Vectorised triangle-triangle intersection of the pairs (f, g).

    Returns
    -------
    f, g : ndarray of shape (P,)
        The pairs that intersect.
    points : ndarray of shape (P, 2, 3)
        Their segments, from lower to higher ``dot(cross(n_f, n_g), x)``.
    keys : ndarray of shape (P, 2, 3)
    """
    verts = mesh.vertices
    # cheap rejection of the pairs where one triangle is certainly on one side of the other's
    # plane; only the others pay for the canonical predicate, which decides the same way
    # (the four points of a predicate lie in the two overlapping bounding balls, so no distance
    # between them exceeds twice the sum of the radii)
    reach = 2.0 * (radius[f] + radius[g])
    plausible = _straddle_possible(mesh, f, g, reach) & _straddle_possible(mesh, g, f, reach)
    f, g = f[plausible], g[plausible]
    fv, gv = mesh.faces[f], mesh.faces[g]
    # orientation of each triangle's corners against the other's plane
    df, sf, zf = _corner_sides(verts, fv, gv)
    dg, sg, zg = _corner_sides(verts, gv, fv)
    coplanar = zf.all(axis=1) & zg.all(axis=1)
    crosses = sf.any(axis=1) & ~sf.all(axis=1) & sg.any(axis=1) & ~sg.all(axis=1) & ~coplanar
    f, g, fv, gv, df, dg, sf, sg = (x[crosses] for x in (f, g, fv, gv, df, dg, sf, sg))
    fe, ge = mesh.face_edges[f], mesh.face_edges[g]

    # orientation of each (edge of f, edge of g) pair, along the face edges' directions
    orient = np.empty((len(f), 3, 3), bool)
    for i in range(3):
        for j in range(3):
            quad = np.stack([fv[:, i], fv[:, NEXT[i]], gv[:, j], gv[:, NEXT[j]]], axis=1)
            orient[:, i, j] = orient3d(verts, quad)[1]
    # a line pierces a triangle when its orientations to the triangle's three cyclically
    # directed edges agree (reversing the line flips all three)
    f_inside = orient.all(axis=2) | ~orient.any(axis=2)
    g_inside = orient.all(axis=1) | ~orient.any(axis=1)
    f_hit = (sf != sf[:, NEXT]) & f_inside
    g_hit = (sg != sg[:, NEXT]) & g_inside

    fx, fk = _edge_plane_points(verts, fv, df, sf, fe, g)
    gx, gk = _edge_plane_points(verts, gv, dg, sg, ge, f)
    hit = np.concatenate([f_hit, g_hit], axis=1)
    x = np.concatenate([fx, gx], axis=1)
    k = np.concatenate([fk, gk], axis=1)
    direction = np.cross(mesh.face_cross[f], mesh.face_cross[g])
    t = np.einsum("pj,pkj->pk", direction, x)
    # two piercings in general position; anything else is a rounding accident near a
    # degenerate configuration: use the extreme ones, drop a lone one
    enough = hit.sum(axis=1) >= 2
    hit, x, k, t, f, g = hit[enough], x[enough], k[enough], t[enough], f[enough], g[enough]
    lo_i = np.argmin(np.where(hit, t, np.inf), axis=1)
    hi_i = 5 - np.argmax(np.where(hit, t, -np.inf)[:, ::-1], axis=1)
    rows = np.arange(len(f))
    points = np.stack([x[rows, lo_i], x[rows, hi_i]], axis=1)
    keys = np.stack([k[rows, lo_i], k[rows, hi_i]], axis=1)
    return f, g, points, keys


def _straddle_possible(mesh, f, g, reach):
    """False where the corners of f are certainly all on one side of g's plane.

    The plain ``det[g1 - g0, g2 - g0, p - g0]`` is trusted where it exceeds a bound far above
    its rounding error in any order of evaluation (about ``10 eps L**3``, with ``L`` = ``reach``
    bounding every distance between the four points), so :func:`orient3d` would find the same
    signs.

    Returns
    -------
    ndarray of shape (P,), bool
    """
    verts = mesh.vertices
    g0 = verts[mesh.faces[g, 0]]
    d = _dot3(mesh.face_cross[g][:, None, :], verts[mesh.faces[f]] - g0[:, None, :])
    sure = np.abs(d) > (1e-12 * reach**3)[:, None]
    pos = d > 0
    one_side = sure.all(axis=1) & (pos.all(axis=1) | ~pos.any(axis=1))
    return ~one_side


def _dot3(a, b):
    """Dot product over a last axis of length 3, ndarray of shape ``a.shape[:-1]``."""
    return a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1] + a[..., 2] * b[..., 2]


def _corner_sides(verts, fv, gv):
    """Orientation of each corner of one face against the plane of the other.

    Returns
    -------
    value : ndarray of shape (P, 3)
        ``det[g1 - g0, g2 - g0, p - g0]`` for corner ``p``: six times the signed volume.
    positive : ndarray of shape (P, 3), bool
        Its sign, never zero (see :func:`orient3d`).
    zero : ndarray of shape (P, 3), bool
        Where the value is exactly zero (the corner lies on the plane).
    """
    out = [
        orient3d(verts, np.stack([gv[:, 0], gv[:, 1], gv[:, 2], fv[:, k]], axis=1))
        for k in range(3)
    ]
    return tuple(np.stack(parts, axis=1) for parts in zip(*out, strict=True))


def _edge_plane_points(verts, fv, d, positive, fe, other):
    """Where each edge of a face meets the other face's plane, and the point's key.

    Parameters
    ----------
    verts : ndarray of shape (V, 3)
    fv : ndarray of shape (P, 3)
        Corner vertices of the faces.
    d, positive : ndarray of shape (P, 3)
        Orientations of the corners against the other face's plane (:func:`_corner_sides`).
    fe : ndarray of shape (P, 3)
        Mesh edge of each face edge.
    other : ndarray of shape (P,)
        The other face.

    Returns
    -------
    points : ndarray of shape (P, 3, 3)
        Meaningful only for edges whose ends are on opposite sides.
    keys : ndarray of shape (P, 3, 3)
    """
    nxt = positive[:, NEXT]
    # interpolate from the negative end to the positive one, the same way for both faces of the
    # edge (the orientations are canonical); a zero orientation gives the vertex itself exactly
    neg0 = ~positive
    vn = np.where(neg0, fv, fv[:, NEXT])
    vp = np.where(neg0, fv[:, NEXT], fv)
    dn = np.where(neg0, d, d[:, NEXT])
    dp = np.where(neg0, d[:, NEXT], d)
    with np.errstate(divide="ignore", invalid="ignore"):
        w = dn / (dn - dp)
    # both ends on the plane (an edge lying in it): the symbolic perturbation decides that the
    # edge crosses it, somewhere; take the negative end
    ok = (positive != nxt) & np.isfinite(w)
    w = np.where(ok, np.clip(w, 0.0, 1.0), 0.0)[:, :, None]
    points = verts[vp] * w + verts[vn] * (1.0 - w)
    keys = np.empty(fv.shape + (3,), np.int64)
    keys[:, :, 0] = KEY_INTERSECTION
    keys[:, :, 1] = fe
    keys[:, :, 2] = other[:, None]
    return points, keys


# --- orientation predicate with Simulation of Simplicity ------------------------------------------


def orient3d(verts, quad):
    """Orientation of four mesh vertices, with degeneracies broken symbolically.

    The value is ``det[q1 - q0, q2 - q0, q3 - q0]``. It is evaluated on the four vertices
    sorted by index, whatever order they come in, so the same four vertices always give the
    same number up to the permutation's sign: every decision about a mesh element is taken
    identically by all the face pairs that meet it. Where the value is exactly zero, the sign is
    that of the determinant after the symbolic perturbation of Edelsbrunner & Mücke's
    *Simulation of Simplicity* (1990): vertex ``i``'s coordinate ``j`` moves by
    ``eps ** 2 ** (3 * i - j)``, which puts every configuration in general position
    consistently across all predicates. (Signs are those of floating-point evaluation: exact
    where the arithmetic is, as for coordinates with few significant bits.)

    Parameters
    ----------
    verts : ndarray of shape (V, 3)
    quad : ndarray of shape (N, 4), int
        Distinct vertex indices ``q0 .. q3``.

    Returns
    -------
    value : ndarray of shape (N,)
    positive : ndarray of shape (N,), bool
        The (perturbed) sign; never zero.
    zero : ndarray of shape (N,), bool
        Where ``value`` is exactly zero.
    """
    quad = np.asarray(quad, np.int64)
    order = np.argsort(quad, axis=1)
    ranked = np.take_along_axis(quad, order, axis=1)
    inversions = sum(
        (quad[:, a] > quad[:, b]).astype(np.int64) for a in range(4) for b in range(a + 1, 4)
    )
    parity = np.where(inversions % 2 == 1, -1.0, 1.0)
    p = verts[ranked]
    d = _det3(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0], p[:, 3] - p[:, 0])
    zero = d == 0
    sign = np.sign(d)
    if zero.any():
        # det of the 4 x 4 matrix of rows (q, 1) is minus the 3 x 3 determinant above
        sign[zero] = -_sos_det4_sign(p[zero])
    value = parity * d
    return value, parity * sign > 0, zero


def _det3(a, b, c):
    """``det[a, b, c]`` of row vectors, ndarray of shape (N,), in a fixed order of operations."""
    return (
        a[:, 0] * (b[:, 1] * c[:, 2] - b[:, 2] * c[:, 1])
        - a[:, 1] * (b[:, 0] * c[:, 2] - b[:, 2] * c[:, 0])
        + a[:, 2] * (b[:, 0] * c[:, 1] - b[:, 1] * c[:, 0])
    )


def _sos_terms():
    """The perturbation terms of the 4 x 4 determinant of rows (x, y, z, 1), in order.

    Row ``r`` (0-based, by vertex index) and column ``j`` (0-based x, y, z) carry
    ``eps ** 2 ** (3 * r + 2 - j)``. The coefficient of the product over a set S of distinct
    (row, column) pairs is, by Laplace expansion along S's rows, a signed minor over the other
    rows and columns; terms are ordered by their exponent sums (distinct powers of two compare
    as binary numbers). The first set of three rows leaves the minor ``[1]`` and ends the list.

    Returns
    -------
    list of (sign, rows, columns)
        ``rows`` and ``columns`` of the minor (columns exclude the column of ones).
    """
    from itertools import combinations, permutations

    terms = []
    for k in (1, 2, 3):
        for rows in combinations(range(4), k):
            for cols in permutations(range(3), k):
                weight = sum(2 ** (3 * r + 2 - c) for r, c in zip(rows, cols, strict=True))
                sorted_cols = sorted(cols)
                perm = [sorted_cols.index(c) for c in cols]
                inv = sum(perm[a] > perm[b] for a in range(k) for b in range(a + 1, k))
                sign = (-1) ** (sum(rows) + sum(sorted_cols) + inv)
                rest_rows = tuple(r for r in range(4) if r not in rows)
                rest_cols = tuple(c for c in range(3) if c not in cols)
                terms.append((weight, sign, rest_rows, rest_cols))
    terms.sort()
    out = []
    for _, sign, rows, cols in terms:
        out.append((sign, rows, cols))
        if len(rows) == 1:
            break
    return out


SOS_TERMS = _sos_terms()


def _sos_det4_sign(p):
    """Sign of the perturbed 4 x 4 determinant for rows ``p`` whose plain value is zero.

    Parameters
    ----------
    p : ndarray of shape (N, 4, 3)
        The four points, by increasing vertex index.

    Returns
    -------
    ndarray of shape (N,), float (+1 or -1)
    """
    out = np.zeros(len(p))
    todo = np.arange(len(p))
    for sign, rows, cols in SOS_TERMS:
        q = p[todo]
        if len(rows) == 3:
            (a, b, c), (u, v) = rows, cols
            # det of rows (q_u, q_v, 1): the 2D orientation of the three points
            minor = (q[:, b, u] - q[:, a, u]) * (q[:, c, v] - q[:, a, v]) - (
                q[:, c, u] - q[:, a, u]
            ) * (q[:, b, v] - q[:, a, v])
        elif len(rows) == 2:
            (a, b), (u,) = rows, cols
            minor = q[:, a, u] - q[:, b, u]
        else:
            minor = np.ones(len(q))
        value = sign * np.sign(minor)
        done = value != 0
        out[todo[done]] = value[done]
        todo = todo[~done]
        if len(todo) == 0:
            break
    return out


# --- clean-up and orientation ------------------------------------------------------------------


def _merge_degenerate(mesh, f, g, points, keys):
    """Drop zero-length segments, merging their end keys so that chains stay connected."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    lo, hi = mesh.bounds
    tol = 1e-12 * max(float(np.linalg.norm(hi - lo)), 1e-300)
    length = np.linalg.norm(points[:, 1] - points[:, 0], axis=1)
    short = length <= tol
    uniq, inverse = np.unique(keys.reshape(-1, 3), axis=0, return_inverse=True)
    ids = inverse.reshape(-1, 2)
    nk = len(uniq)
    # one position per key: any of its occurrences, since equal keys are computed to the same
    # bits (and merged ones lie within tol of each other)
    where = np.zeros(nk, np.int64)
    where[ids.ravel()] = np.arange(ids.size)
    if short.any():
        s = ids[short]
        graph = coo_matrix((np.ones(len(s), np.int8), (s[:, 0], s[:, 1])), shape=(nk, nk))
        _, comp = connected_components(graph, directed=False)
        rep = np.full(comp.max() + 1, nk, np.int64)
        np.minimum.at(rep, comp, np.arange(nk))  # lowest id = lexicographically smallest key
        ids = rep[comp][ids]
    keep = ~short
    ids = ids[keep]
    flat_points = points.reshape(-1, 3)
    return f[keep], g[keep], flat_points[where[ids]], uniq[ids]


def _chain_flips(keys):
    """Which segments to reverse so that every chain runs head to tail.

    Segments meeting at a key must have it at opposite ends; that is a parity constraint
    between them, solved for all chains at once as connected components of the graph on
    (segment, flipped?) states. Each chain keeps the orientation of its lowest segment.

    Parameters
    ----------
    keys : ndarray of shape (n, 2, 3)

    Returns
    -------
    ndarray of shape (n,), bool
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    n = len(keys)
    ids = np.unique(keys.reshape(-1, 3), axis=0, return_inverse=True)[1].reshape(-1)
    order = np.argsort(ids, kind="stable")
    seg = order // 2
    end = order % 2
    same = ids[order][1:] == ids[order][:-1]
    s1, s2 = seg[:-1][same], seg[1:][same]
    parity = (end[:-1][same] == end[1:][same]).astype(np.int64)
    # node s: segment s as it is; node n + s: segment s reversed
    rows = np.concatenate([s1, s1 + n])
    cols = np.concatenate([s2 + parity * n, s2 + (1 - parity) * n])
    graph = coo_matrix((np.ones(len(rows), np.int8), (rows, cols)), shape=(2 * n, 2 * n))
    _, comp = connected_components(graph, directed=False)
    first = np.full(comp.max() + 1, 2 * n, np.int64)
    np.minimum.at(first, comp, np.arange(2 * n))
    return first[comp[:n]] > first[comp[n:]]
