"""Surface curvature and the curvature-based feature lines: suggestive contours, ridges, valleys.

Curvatures follow Rusinkiewicz, "Estimating Curvatures and Their Derivatives on Triangle
Meshes" (3DPVT 2004): each face fits its second fundamental form to the differences of the
vertex normals along its edges, the fits are rotated into each vertex's tangent frame and
averaged with Voronoi (mixed) corner areas, and the same scheme applied to the per-vertex
curvature tensors gives the derivative of curvature, a symmetric 3-tensor ``C``.

Sign convention: the shape operator is ``S = dn/dp`` for the unit normals ``mesh.vertex_normals``
(outward for counter-clockwise faces), so a sphere with outward normals has positive curvature
``1/r`` and a saddle has ``k1 > 0 > k2``. ``k1 >= k2`` always (signed order).

Derivative tensor: ``dcurv[:, 0..3] = C(d1,d1,d1), C(d1,d1,d2), C(d1,d2,d2), C(d2,d2,d2)``, where
``C(a, b, c)`` is the derivative along ``a`` of ``II(b, c)``; so ``dcurv[:, 0]`` is the
derivative of ``k1`` along ``d1`` and ``dcurv[:, 3]`` that of ``k2`` along ``d2``.

Scale: thresholds are dimensionless and scaled by the mesh's feature size, its mean edge length
(rtsc uses a median-like edge length for the same purpose).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from linework.geometry.arrays import dot, normalize, scatter_add
from linework.viewmap.nature import RIDGE, SUGGESTIVE_CONTOUR, VALLEY
from linework.viewmap.segments import (
    LINE_RIDGE,
    LINE_SUGGESTIVE,
    LINE_VALLEY,
    FeatureSegments,
    edge_point_keys,
)

# Faces whose area is below this fraction of their longest edge squared are skipped: their
# frames and fits are meaningless and would make the normal equations singular.
_DEGENERATE = 1e-12


@dataclass
class Curvature:
    """Per-vertex curvature of a mesh.

    Attributes
    ----------
    k1, k2 : ndarray of shape (V,)
        Principal curvatures, ``k1 >= k2`` (1 / length; see the module docstring for the sign).
    d1, d2 : ndarray of shape (V, 3)
        Unit principal directions, tangent (orthogonal to ``normals``), ``d2 = normals x d1``.
    dcurv : ndarray of shape (V, 4)
        Curvature-derivative tensor ``C0..C3`` in the ``(d1, d2)`` frame (1 / length^2).
    normals : ndarray of shape (V, 3)
        The unit vertex normals the estimate used.
    feature_size : float
        The mesh's mean edge length, the scale of the dimensionless thresholds.
    """

    k1: np.ndarray
    k2: np.ndarray
    d1: np.ndarray
    d2: np.ndarray
    dcurv: np.ndarray
    normals: np.ndarray
    feature_size: float


def _corner_areas(area, l2):
    """Mixed Voronoi areas (Meyer et al. 2002) of the face corners, shape (F, 3).

    ``area`` (F,) are the face areas, ``l2`` (F, 3) the squared lengths of edges k (corner k
    to k+1); corner k lies between edges k and k-1 and faces edge k+1.
    """
    prev, opp = np.roll(l2, 1, axis=1), np.roll(l2, -1, axis=1)
    ok = area > 0
    # cot of corner k = (a.b) / |a x b| with a.b from the law of cosines
    cot = np.divide(l2 + prev - opp, 4 * area[:, None], out=np.zeros_like(l2), where=ok[:, None])
    # Voronoi part: each edge at corner k weighted by the cotangent of the corner facing it
    vor = (l2 * np.roll(cot, -2, axis=1) + prev * np.roll(cot, -1, axis=1)) / 8
    obtuse = cot < 0
    part = np.where(obtuse, 0.5, 0.25) * area[:, None]
    out = np.where(obtuse.any(axis=1)[:, None], part, vor)
    out[~ok] = 0.0
    return out


def _dot3(a, b):
    """Dot products over the last axis of (..., 3) arrays (faster than sum or einsum)."""
    return a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1] + a[..., 2] * b[..., 2]


def _cross3(a, b):
    """Cross products over the last axis of broadcastable (..., 3) arrays."""
    a0, a1, a2, b0, b1, b2 = a[..., 0], a[..., 1], a[..., 2], b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def _tangent_basis(n):
    """Orthonormal tangent vectors ``pu``, ``pv = n x pu`` for unit normals n (N, 3)."""
    n = np.where((np.abs(n).sum(axis=1) > 0)[:, None], n, [0.0, 0.0, 1.0])
    axis = np.zeros_like(n)
    axis[np.arange(len(n)), np.argmin(np.abs(n), axis=1)] = 1.0
    pu = normalize(_cross3(n, axis))
    return pu, _cross3(n, pu)


def _rotate(x, a, b):
    """Rotate vectors x (..., 3) by the rotation taking unit a to unit b (Rodrigues)."""
    c = _dot3(a, b)[..., None]
    k = _cross3(a, b)
    flipped = c <= -1.0 + 1e-12
    # opposite normals (a face folded over its vertex) have no unique rotation; any choice
    # is as meaningless as the data, so take the cheap one
    denom = np.where(flipped, 1.0, 1.0 + c)
    out = c * x + _cross3(k, x) + k * (_dot3(k, x)[..., None] / denom)
    return np.where(flipped, -x, out)


def _fit(et, eb, y, ok):
    """Per-face least squares of a symmetric tensor field's derivative along the edges.

    Each edge k with coordinates (et, eb) (F, 3) in the face frame gives R equations
    ``et * x[i] + eb * x[i + 1] = y[..., i]`` (y of shape (F, 3, R)), the pattern shared by
    the second fundamental form (R = 2, unknowns e f g) and its derivative (R = 3, unknowns
    C0..C3). The normal matrix is symmetric, positive definite and tridiagonal (diagonal
    tt, tt + bb, ..., bb; off-diagonal tb), so the Thomas algorithm solves it exactly.

    Returns
    -------
    ndarray of shape (F, R + 1), zero where ``ok`` is False.
    """
    R = y.shape[2]

    def esum(p, q):
        return p[:, 0] * q[:, 0] + p[:, 1] * q[:, 1] + p[:, 2] * q[:, 2]

    tt, tb, bb = esum(et, et), esum(et, eb), esum(eb, eb)
    rhs = [esum(et, y[:, :, i]) for i in range(R)] + [0.0]
    for i in range(R):
        rhs[i + 1] = rhs[i + 1] + esum(eb, y[:, :, i])
    diag = [tt] + [tt + bb] * (R - 1) + [bb]
    ok = ok & (tt > 0) & (bb > 0)
    safe = np.where(ok, 1.0, 0.0)
    # forward sweep, then back substitution; degenerate faces get zeros
    cp, rp = [], []
    for i in range(R + 1):
        m = diag[i] - (tb * cp[-1] if i else 0.0)
        m = np.where(ok, m, 1.0)
        cp.append(tb / m)
        rp.append((rhs[i] - (tb * rp[-1] if i else 0.0)) / m)
    out = np.empty((len(tt), R + 1))
    out[:, R] = rp[R] * safe
    for i in range(R - 1, -1, -1):
        out[:, i] = (rp[i] - cp[i] * out[:, i + 1]) * safe
    return out


def _trilinear(C, x, y, z):
    """C(x, y, z) for symmetric 3-tensors C (..., 4) and 2D vectors x, y, z (..., 2)."""
    x0, x1, y0, y1, z0, z1 = x[..., 0], x[..., 1], y[..., 0], y[..., 1], z[..., 0], z[..., 1]
    return (
        C[..., 0] * x0 * y0 * z0
        + C[..., 1] * (x0 * y0 * z1 + x0 * y1 * z0 + x1 * y0 * z0)
        + C[..., 2] * (x0 * y1 * z1 + x1 * y0 * z1 + x1 * y1 * z0)
        + C[..., 3] * x1 * y1 * z1
    )


def _diagonalize(e, f, g, pu, pv):
    """Eigen-decomposition of [[e, f], [f, g]] in the basis (pu, pv): k1 >= k2, d1, d2."""
    half, mean = (e - g) / 2, (e + g) / 2
    r = np.hypot(half, f)
    theta = 0.5 * np.arctan2(f, half)
    c, s = np.cos(theta)[:, None], np.sin(theta)[:, None]
    return mean + r, mean - r, c * pu + s * pv, c * pv - s * pu


def principal_curvatures(mesh, sphere_radius=None):
    """Per-vertex principal curvatures, directions and curvature derivatives.

    Parameters
    ----------
    mesh : Mesh
    sphere_radius : float, optional
        When > 0, each vertex's curvature tensor (as a 3x3 world-space matrix) is replaced by
        the area-weighted mean of the tensors of all vertices within
        ``sphere_radius * mesh.mean_edge_length`` (itself included), projected back onto its
        tangent plane, before the principal values and the derivatives are computed. This is
        a simple smoothing in the spirit of Blender's "sphere radius", not its normal-cycle
        estimator.

    Returns
    -------
    Curvature
    """
    nv, nf = mesh.n_vertices, mesh.n_faces
    normals = mesh.vertex_normals
    pu, pv = _tangent_basis(normals)
    fs = mesh.mean_edge_length if nf else 0.0
    if nf == 0:
        z = np.zeros(nv)
        return Curvature(z, z.copy(), pu, pv, np.zeros((nv, 4)), normals, fs)

    faces = mesh.faces
    x = mesh.vertices[faces]  # (F, 3, 3)
    edge = np.roll(x, -1, axis=1) - x  # edge k: corner k -> k+1
    l2 = _dot3(edge, edge)
    area = mesh.face_areas
    ok = area > _DEGENERATE * l2.max(axis=1)
    fn = mesh.face_normals
    t = normalize(edge[:, 0])
    b = _cross3(fn, t)
    et, eb = _dot3(edge, t[:, None]), _dot3(edge, b[:, None])
    weight = _corner_areas(area, l2) * ok[:, None]
    wsum = scatter_add(faces, weight.ravel(), nv)
    inv_w = np.divide(1.0, wsum, out=np.zeros(nv), where=wsum > 0)

    # the face axes rotated into each corner's vertex tangent plane: the coordinates of a
    # vertex tangent vector in them are those of the vector rotated into the face plane
    nc = normals[faces]
    tc = _rotate(t[:, None], fn[:, None], nc)
    bc = _cross3(nc, tc)  # rotations keep cross products: R(n_f x t) = n_v x R t

    def to_face(vecs):
        v = vecs[faces]
        return np.stack([_dot3(v, tc), _dot3(v, bc)], axis=2)  # (F, 3, 2)

    def accumulate(values):
        flat = (values * weight[..., None]).reshape(-1, values.shape[-1])
        return scatter_add(faces, flat, nv) * inv_w[:, None]

    # second fundamental form (e, f, g) per face from II(edge) = dn(edge), both components
    dn = np.roll(nc, -1, axis=1) - nc
    dnt, dnb = _dot3(dn, t[:, None]), _dot3(dn, b[:, None])
    II = _fit(et, eb, np.stack([dnt, dnb], axis=2), ok)[:, None]  # (F, 1, 3)
    u, w = to_face(pu), to_face(pv)

    def quad(p, q):
        return (
            II[..., 0] * p[..., 0] * q[..., 0]
            + II[..., 1] * (p[..., 0] * q[..., 1] + p[..., 1] * q[..., 0])
            + II[..., 2] * p[..., 1] * q[..., 1]
        )

    efg = accumulate(np.stack([quad(u, u), quad(u, w), quad(w, w)], axis=2))
    if sphere_radius is not None and sphere_radius > 0 and fs > 0:
        efg = _smooth_tensors(mesh.vertices, efg, pu, pv, wsum, sphere_radius * fs)
    k1, k2, d1, d2 = _diagonalize(efg[:, 0], efg[:, 1], efg[:, 2], pu, pv)

    # derivative tensor (C0..C3) per face from the differences of the corner tensors
    a1, a2 = to_face(d1), to_face(d2)
    # corner tensors k1 d1 d1^T + k2 d2 d2^T in face coordinates, entries (xx, xy, yy)
    r, c = [0, 0, 1], [0, 1, 1]
    tens = k1[faces, None] * a1[..., r] * a1[..., c] + k2[faces, None] * a2[..., r] * a2[..., c]
    C = _fit(et, eb, np.roll(tens, -1, axis=1) - tens, ok)[:, None]  # (F, 1, 4)
    frames = ((a1, a1, a1), (a1, a1, a2), (a1, a2, a2), (a2, a2, a2))
    proj = np.stack([_trilinear(C, *abc) for abc in frames], axis=2)
    return Curvature(k1, k2, d1, d2, accumulate(proj), normals, fs)


def _smooth_tensors(points, efg, pu, pv, area, radius):
    """Area-weighted mean of curvature tensors over balls of ``radius``; returns (V, 3)."""
    from scipy.spatial import cKDTree

    def outer(p, q):
        return p[:, :, None] * q[:, None, :]

    # frame-free world-space tensors, so that neighbours with other frames can be averaged
    e, f, g = (efg[:, i, None, None] for i in range(3))
    T = e * outer(pu, pu) + f * (outer(pu, pv) + outer(pv, pu)) + g * outer(pv, pv)
    n = len(points)
    pairs = cKDTree(points).query_pairs(radius, output_type="ndarray")
    src = np.concatenate([np.arange(n), pairs[:, 0], pairs[:, 1]])
    dst = np.concatenate([np.arange(n), pairs[:, 1], pairs[:, 0]])
    total = scatter_add(dst, area[src], n)
    acc = scatter_add(dst, T.reshape(n, 9)[src] * area[src, None], n).reshape(n, 3, 3)
    acc *= np.divide(1.0, total, out=np.zeros_like(total), where=total > 0)[:, None, None]
    Tu, Tv = np.einsum("nij,nj->ni", acc, pu), np.einsum("nij,nj->ni", acc, pv)
    return np.stack([dot(pu, Tu), dot(pu, Tv), dot(pv, Tv)], axis=1)


def radial_curvature(mesh, camera, curvature):
    """Per-vertex radial curvature and the suggestive-contour test (DeCarlo et al. 2003).

    With ``w`` the unit vector to the viewer, ``u = w.d1``, ``v = w.d2`` (so ``u^2 + v^2 =
    sin^2(theta)``): ``kr = k1 u^2 + k2 v^2`` (the radial curvature times ``sin^2(theta)``),
    ``num = C(w, w, w) / sin^2(theta) - 2 (n.w) tau^2`` with ``tau = (k2 - k1) u v /
    sin^2(theta)``, and ``den = n.w``. ``num / den`` is ``D_w kr * tan(theta)``, exact for an
    orthographic view (the change of the view vector with position is ignored).

    Returns
    -------
    kr, num, den : ndarray of shape (V,)
    """
    c = curvature
    w = camera.view_vectors(mesh.vertices)
    u, v = dot(w, c.d1), dot(w, c.d2)
    den = dot(w, c.normals)
    s2 = u * u + v * v
    inv = np.divide(1.0, s2, out=np.zeros_like(s2), where=s2 > 1e-24)
    C = c.dcurv
    cwww = u * u * (u * C[:, 0] + 3 * v * C[:, 1]) + v * v * (3 * u * C[:, 2] + v * C[:, 3])
    tau = (c.k2 - c.k1) * u * v * inv
    return c.k1 * u * u + c.k2 * v * v, cwww * inv - 2 * den * tau * tau, den


def _edge_crossings(mesh, values, level):
    """Parameter t (E,) along each edge (from ``edges[:, 0]``) where ``values`` meets ``level``."""
    a = values[mesh.edges[:, 0]] - level
    diff = a - (values[mesh.edges[:, 1]] - level)
    return np.clip(np.divide(a, diff, out=np.full_like(a, 0.5), where=diff != 0), 0.0, 1.0)


def _edge_lerp(mesh, values, t):
    """Values (V, ...) interpolated at parameter t (E,) along every edge."""
    vi, vj = values[mesh.edges[:, 0]], values[mesh.edges[:, 1]]
    tt = t.reshape((-1,) + (1,) * (vi.ndim - 1))
    return vi + tt * (vj - vi)


def _make_segments(face, e0, e1, pts, nrm, nature, line_kind):
    """FeatureSegments for smooth segments inside ``face`` from edge point e0 to e1."""
    n = len(face)
    keys = np.stack([edge_point_keys(e0, 0, line_kind), edge_point_keys(e1, 0, line_kind)], 1)
    return FeatureSegments(
        np.stack([pts[e0], pts[e1]], axis=1),
        keys,
        np.stack([nrm[e0], nrm[e1]], axis=1),
        np.full(n, nature, np.int64),
        np.stack([face, np.full(n, -1, np.int64)], axis=1),
        np.ones(n, bool),
    )


def suggestive_contour_segments(mesh, camera, curvature, kr_epsilon=0.0):
    """Suggestive contours: zero crossings of the radial curvature where it increases.

    A face holds a segment where ``kr`` (see :func:`radial_curvature`) changes sign across
    two of its edges; the endpoints are the linear zero crossings on those edges. The segment
    is kept when, at its midpoint (the mean of the values interpolated at its endpoints),
    ``n.w > 0`` and ``num / den > kr_epsilon / feature_size^2``: ``kr_epsilon`` is Blender's
    ``kr_derivative_epsilon`` made dimensionless with the mean edge length, as rtsc does with its
    ``sug_thresh``. Segments run with ``kr > 0`` on their left, looking down the face normal,
    so that segments of neighbouring faces chain head to tail.

    Parameters
    ----------
    mesh : Mesh
    camera : Camera
    curvature : Curvature
    kr_epsilon : float

    Returns
    -------
    FeatureSegments
    """
    fs = curvature.feature_size
    if mesh.n_faces == 0 or fs <= 0:
        return FeatureSegments.empty()
    kr, num, den = radial_curvature(mesh, camera, curvature)
    # a tiny positive iso-level keeps round-off (kr ~ 1e-16 / fs on flat regions) from making
    # spurious crossings; it moves real contours by a negligible amount
    level = 1e-9 / fs
    pos = kr[mesh.faces] > level
    count = pos.sum(axis=1)
    face = np.nonzero((count == 1) | (count == 2))[0]
    odd_positive = count[face] == 1
    odd = np.where(odd_positive, np.argmax(pos[face], axis=1), np.argmin(pos[face], axis=1))
    e_in = mesh.face_edges[face, (odd + 2) % 3]  # corner odd-1 -> odd
    e_out = mesh.face_edges[face, odd]  # corner odd -> odd+1
    # going e_in -> e_out leaves the odd corner on the right (counter-clockwise faces)
    e0, e1 = np.where(odd_positive, e_out, e_in), np.where(odd_positive, e_in, e_out)
    t = _edge_crossings(mesh, kr, level)
    pts = _edge_lerp(mesh, mesh.vertices, t)
    nrm = normalize(_edge_lerp(mesh, curvature.normals, t))
    test = _edge_lerp(mesh, num - (kr_epsilon / fs**2) * den, t)
    den_e = _edge_lerp(mesh, den, t)
    mid_test, mid_den = test[e0] + test[e1], den_e[e0] + den_e[e1]
    keep = (mid_den > 0) & (mid_test > 0)
    return _make_segments(
        face[keep], e0[keep], e1[keep], pts, nrm, SUGGESTIVE_CONTOUR, LINE_SUGGESTIVE
    )


def _extremal_lines(mesh, curvature, d, deriv, k, other, threshold, nature, line_kind):
    """Maxima of ``k`` along its direction field ``d`` (derivative ``deriv``), as segments."""
    i, j = mesh.edges[:, 0], mesh.edges[:, 1]
    # principal directions are sign-free: align d_j with d_i (which flips the odd deriv too)
    s = np.where(dot(d[i], d[j]) < 0, -1.0, 1.0)
    ei, ej = deriv[i], s * deriv[j]
    along = dot(mesh.vertices[j] - mesh.vertices[i], d[i] + s[:, None] * d[j])
    # a zero of the derivative, with k increasing from i towards the crossing: a maximum
    cross = (ei * ej < 0) & (ei * along > 0)
    t = np.divide(ei, ei - ej, out=np.zeros_like(ei), where=cross)
    k_at, o_at = _edge_lerp(mesh, k, t), _edge_lerp(mesh, other, t)
    cross &= (k_at > threshold) & (k_at > np.abs(o_at))
    pts = _edge_lerp(mesh, mesh.vertices, t)
    nrm = normalize(_edge_lerp(mesh, curvature.normals, t))
    # per face: two crossing edges make a segment; with three, the weakest is dropped
    strength = np.where(cross, k_at, -np.inf)[mesh.face_edges]  # (F, 3)
    order = np.argsort(-strength, axis=1)[:, :2]
    face = np.nonzero(np.isfinite(np.take_along_axis(strength, order, axis=1)).all(axis=1))[0]
    pick = np.sort(order[face], axis=1)
    e0 = mesh.face_edges[face, pick[:, 0]]
    e1 = mesh.face_edges[face, pick[:, 1]]
    return _make_segments(face, e0, e1, pts, nrm, nature, line_kind)


def ridge_valley_segments(mesh, curvature, threshold=None):
    """Ridges and valleys (Ohtake, Belyaev and Seidel 2004).

    Ridges are where ``k1`` is maximal along ``d1`` (a zero of ``C(d1,d1,d1)``), with ``k1 >
    |k2|`` and ``k1 > threshold``; valleys where ``k2`` is minimal along ``d2``, with ``k2 <
    -|k1|`` and ``k2 < -threshold``. Zeros are located on mesh edges by linear interpolation
    after aligning the principal directions of the edge's two vertices. A face with two such
    edge points holds one segment (three: the one with the weakest curvature is dropped).
    Ridge and valley lines have no natural orientation: segments run from the face's lower
    face-edge slot to the higher one, so chaining must accept either direction.

    Parameters
    ----------
    mesh : Mesh
    curvature : Curvature
    threshold : float, optional
        Minimum curvature magnitude (1 / length); by default rtsc's ``0.1 / feature_size``.

    Returns
    -------
    FeatureSegments
        Ridges (nature RIDGE) then valleys (VALLEY).
    """
    c = curvature
    if mesh.n_faces == 0 or c.feature_size <= 0:
        return FeatureSegments.empty()
    if threshold is None:
        threshold = 0.1 / c.feature_size
    ridges = _extremal_lines(mesh, c, c.d1, c.dcurv[:, 0], c.k1, c.k2, threshold, RIDGE, LINE_RIDGE)
    # a minimum of k2 along d2 is a maximum of -k2, whose derivative is -C(d2,d2,d2)
    valleys = _extremal_lines(
        mesh, c, c.d2, -c.dcurv[:, 3], -c.k2, -c.k1, threshold, VALLEY, LINE_VALLEY
    )
    return FeatureSegments.concatenate([ridges, valleys])
