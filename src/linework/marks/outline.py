"""Stroke geometry: the outline of a stroke from its backbone and right/left thickness.

The method (the paper's §5 asks for an offset curve without singularities at high curvature)
--------------------------------------------------------------------------------------------
A stroke is the union of one quadrilateral per backbone segment (the segment offset by the
right and left thickness of its two end vertices) and one circular wedge at every joint, on
the outer side of the turn (round joins). That union never has spikes or loops, whatever the
thickness and the turn: every point of it lies within the thickness of the backbone.

The union is written as *one* closed polygon, filled with the non-zero winding rule: the right
side runs forward, the left side backward, and at a joint

* the outer side follows the wedge's arc, and
* the inner side goes from the end of one quad's offset edge *through the backbone vertex* to
  the start of the next quad's offset edge.

As a 1-chain this polygon is exactly the sum of the positively oriented quads and wedges (the
two radial edges through the vertex cancel the quads' shared rungs), so its winding number is
the number of pieces covering a point: >= 1 inside the union, 0 outside. A non-zero fill is
therefore the union itself, with no path boolean operations, and a rasteriser gives it one
antialiased coverage (overlaps are not counted twice). Arcs are sampled so that the chord error
stays under a tolerance, with a number of points per joint that depends on its turn.

Most joints of a smooth stroke turn a little: there one point per side is enough, the mitre point
inside (where the two offset edges cross, which lies on both segments: checked) and the round
join's midpoint outside (within the tolerance of the arc, never beyond the thickness). That
halves the polygon of a densely sampled stroke, which is what the rasteriser pays for.

Caps: ``"butt"`` (none), ``"round"`` (a half disc whose radius goes from the right to the left
thickness) and ``"square"`` (the ends extended by half the width). A stroke with a single
distinct point is a dot: a disc for round caps, a square for square caps, nothing for butt.

Coordinates are Freestyle's (pixels, y up); the right side is to the right of the direction of
travel in those coordinates.
"""

from __future__ import annotations

import numpy as np

CAPS = ("butt", "round", "square")
_CHUNK = 32_768  # vertices of the strokes outlined together
_EPS = 1e-9
_FLIP = np.array([1.0, -1.0])


def visible_runs(visible):
    """Index ranges of the runs of visible vertices.

    Parameters
    ----------
    visible : ndarray of shape (N,), bool

    Returns
    -------
    list of (int, int)
        ``(start, stop)`` slices, in order; a run may hold a single vertex.
    """
    v = np.asarray(visible, bool)
    if v.size == 0:
        return []
    if v.all():
        return [(0, len(v))]
    edges = np.flatnonzero(np.diff(np.r_[False, v, False].astype(np.int8)))
    return list(zip(edges[0::2].tolist(), edges[1::2].tolist(), strict=True))


def dedupe(points, *attributes):
    """Drop vertices that repeat the previous one (zero-length segments).

    Parameters
    ----------
    points : ndarray of shape (N, 2)
    *attributes : ndarray of shape (N, ...)
        Per-vertex arrays, filtered alike.

    Returns
    -------
    tuple
        ``(points, *attributes)`` without the repeated vertices; the first is always kept.
    """
    pts = np.asarray(points, float)
    if len(pts) < 2:
        return (pts, *attributes)
    keep = np.r_[True, np.hypot(*np.diff(pts, axis=0).T) > _EPS]
    if keep.all():
        return (pts, *attributes)
    return (pts[keep], *(np.asarray(a)[keep] for a in attributes))


def _arc_steps(angle, radius, tolerance):
    """How many chords an arc of ``angle`` radians and ``radius`` needs (>= 1).

    Parameters
    ----------
    angle, radius : ndarray of shape (J,)
    tolerance : float
        Largest distance between the arc and its chords.
    """
    r = np.maximum(radius, _EPS)
    cos_half = np.clip(1.0 - tolerance / r, -1.0, 1.0)
    step = np.maximum(2.0 * np.arccos(cos_half), 1e-3)
    return np.maximum(np.ceil(np.abs(angle) / step), 1).astype(np.int64)


def _arc(centre, start_angle, sweep, r0, r1, n):
    """Points on arcs around ``centre``, radius going from ``r0`` to ``r1``; ragged by ``n``.

    Parameters
    ----------
    centre : ndarray of shape (J, 2)
    start_angle, sweep, r0, r1 : ndarray of shape (J,)
    n : ndarray of shape (J,), int
        Chords per arc; arc ``j`` gets its ``n[j] - 1`` interior points.

    Returns
    -------
    pts : ndarray of shape (J, K, 2)
        Interior points, ``K = max(n) - 1`` (at least 1), padded.
    mask : ndarray of shape (J, K), bool
        Which of them are real.
    """
    k_max = max(int(n.max(initial=1)) - 1, 1)
    k = np.arange(1, k_max + 1)[None, :]
    t = k / n[:, None]
    mask = k < n[:, None]
    ang = start_angle[:, None] + sweep[:, None] * t
    rad = r0[:, None] + (r1 - r0)[:, None] * t
    pts = centre[:, None, :] + rad[..., None] * np.stack([np.cos(ang), np.sin(ang)], axis=-1)
    return pts, mask


def dot_outline(point, thickness, cap="round", tolerance=0.1):
    """The outline of a stroke reduced to one point.

    Parameters
    ----------
    point : ndarray of shape (2,)
    thickness : ndarray of shape (2,)
        Right and left thickness; the dot's radius is their mean.
    cap : str
    tolerance : float

    Returns
    -------
    ndarray of shape (M, 2)
        A disc (round caps), a square (square caps) or nothing (butt caps: ``M == 0``).
    """
    h = float(np.sum(np.maximum(thickness, 0.0))) / 2.0
    if cap == "butt" or h <= 0.0:
        return np.zeros((0, 2))
    p = np.asarray(point, float)
    if cap == "square":
        return p + h * np.array([[1.0, -1.0], [1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0]])
    n = int(_arc_steps(np.array([2 * np.pi]), np.array([h]), tolerance)[0])
    a = np.linspace(0.0, 2 * np.pi, max(n, 8), endpoint=False)
    return p + h * np.stack([np.cos(a), np.sin(a)], axis=1)


def stroke_outline(points, thickness, cap="butt", tolerance=0.1):
    """The outline polygon of one stroke (to be filled with the non-zero winding rule).

    Parameters
    ----------
    points : ndarray of shape (N, 2)
        The backbone, Freestyle coordinates (y up).
    thickness : ndarray of shape (N, 2)
        Right and left thickness at each vertex (negative values count as 0).
    cap : {"butt", "round", "square"}
    tolerance : float
        Largest distance between round joins/caps and their polygon, in the points' units.

    Returns
    -------
    ndarray of shape (M, 2)
        A closed polygon (the last point joins the first), positively oriented in y-up
        coordinates; ``M == 0`` when nothing is drawn.
    """
    pts = np.asarray(points, float).reshape(-1, 2)
    out, offsets = outlines(pts, thickness, np.array([0, len(pts)]), cap, tolerance)
    return out[offsets[0] : offsets[1]]


def outlines(points, thickness, offsets, cap="butt", tolerance=0.1, end_cap=None):
    """The outline polygons of many strokes at once (see the module's docstring).

    Parameters
    ----------
    points : ndarray of shape (V, 2)
        The backbones of S strokes, one after the other (Freestyle coordinates, y up).
    thickness : ndarray of shape (V, 2)
        Right and left thickness at each vertex (negative values count as 0).
    offsets : ndarray of shape (S + 1,), int
        Stroke ``s`` is ``points[offsets[s]:offsets[s + 1]]``.
    cap : str or sequence of str
        One cap for all strokes, or one per stroke: ``"butt"``, ``"round"`` or ``"square"``.
    tolerance : float
        Largest distance between round joins/caps and their polygon, in the points' units.
    end_cap : str or sequence of str, optional
        A different cap for the ends (``cap`` is then the starts' cap).

    Returns
    -------
    polygons : ndarray of shape (M, 2)
        The closed polygons, one per stroke, one after the other; a polygon is empty when its
        stroke draws nothing.
    poly_offsets : ndarray of shape (S + 1,), int
    """
    pts = np.asarray(points, float).reshape(-1, 2)
    th = np.asarray(thickness, float).reshape(-1, 2)
    offsets = np.asarray(offsets, np.int64)
    n_strokes = len(offsets) - 1
    caps = np.broadcast_to(np.asarray(cap, dtype=object), (n_strokes,))
    end_caps = caps if end_cap is None else np.broadcast_to(np.asarray(end_cap, dtype=object),
                                                            (n_strokes,))  # fmt: skip
    if offsets[-1] <= _CHUNK:
        return _outlines(pts, th, offsets, caps, end_caps, tolerance)
    # A few tens of thousands of vertices at a time: the temporaries then stay in the cache
    # and on the allocator's heap (a third faster than one pass over a million vertices).
    bounds = np.unique(np.r_[np.searchsorted(offsets, np.arange(0, offsets[-1], _CHUNK)),
                             n_strokes])  # fmt: skip
    polys, poly_offsets, base = [], [np.zeros(1, np.int64)], 0
    for a, b in zip(bounds[:-1].tolist(), bounds[1:].tolist(), strict=True):
        lo, hi = offsets[a], offsets[b]
        poly, off = _outlines(pts[lo:hi], th[lo:hi], offsets[a : b + 1] - lo, caps[a:b],
                              end_caps[a:b], tolerance)  # fmt: skip
        polys.append(poly)
        poly_offsets.append(off[1:] + base)
        base += len(poly)
    return np.concatenate(polys), np.concatenate(poly_offsets)


def _outlines(pts, th, offsets, caps, end_caps, tolerance):
    """:func:`outlines` of checked arrays; ``caps`` and ``end_caps`` one per stroke."""
    th = np.maximum(th, 0.0)
    n_strokes = len(offsets) - 1
    kinds = set(caps.tolist()) | set(end_caps.tolist())
    for c in kinds:
        if c not in CAPS:
            raise ValueError(f"unknown cap {c!r}")
    counts = offsets[1:] - offsets[:-1]
    sid = np.repeat(np.arange(n_strokes), counts)
    # drop repeated vertices (zero-length segments): their direction is undefined
    seg = pts[1:] - pts[:-1]
    seg_len = np.hypot(seg[:, 0], seg[:, 1])
    new_stroke = sid[1:] != sid[:-1]
    first = np.ones(len(pts), bool)
    first[1:] = new_stroke | (seg_len > _EPS)
    changed = not first.all()
    if changed:  # (the copies cost as much as a third of the work: only if needed)
        pts, th, sid = pts[first], th[first], sid[first]
        counts = np.bincount(sid, minlength=n_strokes)
    dots = {}
    if (counts < 2).any():
        for s in np.flatnonzero(counts == 1):
            j = np.searchsorted(sid, s)
            dots[s] = dot_outline(pts[j], th[j], caps[s], tolerance)
        keep = (counts >= 2)[sid]
        if not keep.all():
            pts, th, sid = pts[keep], th[keep], sid[keep]
            changed = True
    nv = len(pts)
    r, lt = th[:, 0], th[:, 1]

    # (np.r_, np.diff and friends cost microseconds a call: this runs for small drawings too,
    # so the segments above serve again when no vertex was dropped)
    if changed:
        seg = pts[1:] - pts[:-1]
        seg_len = np.hypot(seg[:, 0], seg[:, 1])
        new_stroke = sid[1:] != sid[:-1]
    is_first = np.ones(nv, bool)
    is_last = np.ones(nv, bool)
    if nv:
        is_last[:-1] = is_first[1:] = new_stroke
    with np.errstate(invalid="ignore", divide="ignore"):
        dseg = seg / seg_len[:, None]
    # outgoing (b) and incoming (a) directions at each vertex; ends borrow their one segment
    db = np.zeros((nv, 2))
    db[:-1] = dseg
    da = np.zeros((nv, 2))
    da[1:] = dseg
    db[is_last] = da[is_last]
    da[is_first] = db[is_first]
    len_b = np.zeros(nv)
    len_b[:-1] = seg_len
    len_a = np.zeros(nv)
    len_a[1:] = seg_len
    na = da[:, ::-1] * _FLIP  # right normals in y-up coordinates
    nb = db[:, ::-1] * _FLIP
    cross = da[:, 0] * db[:, 1] - da[:, 1] * db[:, 0]
    dotp = da[:, 0] * db[:, 0] + da[:, 1] * db[:, 1]
    right_out = cross >= 0  # a left turn (or none): the right side is outside
    t_out = np.where(right_out, r, lt)

    # A gentle joint is one mitre point per side: within the tolerance of the round join
    # outside, and the mitre inside stays on both segments (no loop). Others get the exact
    # construction: outer arc, inner side through the backbone vertex. (Half-angle formulas:
    # tan(turn / 2) = |cross| / (1 + dot), 1 / cos(turn / 2) = sqrt(2 / (1 + dot)).)
    one_plus = np.maximum(1.0 + dotp, 1e-12)
    ext = np.maximum(r, lt) * (np.abs(cross) / one_plus)
    ext_next = np.zeros(nv)
    ext_next[:-1] = ext[1:]
    ext_prev = np.zeros(nv)
    ext_prev[1:] = ext[:-1]
    simple = (
        (dotp > 0)
        & (t_out * (np.sqrt(2.0 / one_plus) - 1.0) <= tolerance)
        & (is_last | (ext + np.where(is_last, 0, ext_next) <= len_b))
        & (is_first | (ext + np.where(is_first, 0, ext_prev) <= len_a))
    )
    simple |= is_first | is_last
    hard = ~simple
    h = np.flatnonzero(hard)
    theta = np.zeros(nv)
    steps = np.zeros(0, np.int64)
    if len(h):  # (a smooth stroke has no hard joint: none of this then)
        theta[h] = np.arctan2(cross[h], dotp[h])
        reverse = h[(cross[h] == 0) & (dotp[h] < 0)]
        theta[reverse] = np.pi  # a U-turn: taken as a left turn, like right_out above
        steps = _arc_steps(theta[h], t_out[h], tolerance)
    # inside, the mitre point (where the two offset edges cross); outside, the point of the
    # round join on the bisector, so that nothing lies farther than the thickness
    mitre = (na + nb) / one_plus[:, None]
    bisector = mitre * np.sqrt(one_plus / 2.0)[:, None]

    # Each side has one point per gentle vertex; a hard one gets: start, arc or backbone
    # vertex, end. The polygon of a stroke is its right side, the end cap, its left side
    # backwards and the start cap, so each side's points go straight to their place in it.
    def side_counts(outer):
        cnt = np.ones(nv, np.int64)
        if len(h):
            cnt[h] = 2 + np.where(outer[h], steps - 1, 1)
        return cnt

    cnt_r, cnt_l = side_counts(right_out), side_counts(~right_out)
    n_r = np.bincount(sid, weights=cnt_r, minlength=n_strokes).astype(np.int64)
    n_l = np.bincount(sid, weights=cnt_l, minlength=n_strokes).astype(np.int64)

    fi, la = np.flatnonzero(is_first), np.flatnonzero(is_last)
    cs = sid[fi]
    stroke_first = np.repeat(fi, la - fi + 1)  # per vertex, its stroke's first vertex
    cap_kind = caps[cs] if len(cs) else np.zeros(0, object)
    end_kind = end_caps[cs] if len(cs) else np.zeros(0, object)
    n_e = np.zeros(n_strokes, np.int64)
    n_s = np.zeros(n_strokes, np.int64)
    capped = kinds != {"butt"}  # (butt caps add no point)
    if capped:
        end_pts, end_mask = _caps(pts[la], db[la], nb[la], r[la], lt[la], end_kind, tolerance)
        start_pts, start_mask = _caps(pts[fi], -da[fi], -na[fi], lt[fi], r[fi], cap_kind,
                                      tolerance)  # fmt: skip
        n_e[cs] = end_mask.sum(axis=1)
        n_s[cs] = start_mask.sum(axis=1)
    n_dot = np.zeros(n_strokes, np.int64)
    for s, d in dots.items():
        n_dot[s] = len(d)
    total = n_r + n_e + n_l + n_s + n_dot
    poly_offsets = np.zeros(n_strokes + 1, np.int64)
    np.cumsum(total, out=poly_offsets[1:])
    out = np.zeros((poly_offsets[-1], 2))
    o = poly_offsets[:-1]

    def side(t, sign, outer, angle0, cnt, place):
        # ``place[s] + order * k`` is where the k-th point of stroke s's side goes
        off = np.cumsum(cnt) - cnt
        off -= off[stroke_first]  # each vertex's first point, counted along its stroke
        order = 1 if sign > 0 else -1
        at = place[sid] + order * off
        first_pt = pts + sign * t[:, None] * np.where(outer[:, None], bisector, mitre)
        if not len(h):
            out[at] = first_pt
            return
        first_pt[h] = pts[h] + sign * t[h, None] * na[h]
        out[at] = first_pt
        out[at[h] + order * (cnt[h] - 1)] = pts[h] + sign * t[h, None] * nb[h]
        o_h = outer[h]
        inner = h[~o_h]
        out[at[inner] + order] = pts[inner]  # the inner side passes through the vertex
        ho = h[o_h]
        if len(ho):
            arc, amask = _arc(pts[ho], angle0[ho], theta[ho], t[ho], t[ho], steps[o_h])
            dest = at[ho][:, None] + order * (1 + np.arange(arc.shape[1]))[None, :]
            out[dest[amask]] = arc[amask]

    a_right = np.zeros(nv)
    if len(h):
        a_right[h] = np.arctan2(na[h, 1], na[h, 0])
    side(r, 1.0, right_out, a_right, cnt_r, o)
    side(lt, -1.0, ~right_out, a_right + np.pi, cnt_l, o + n_r + n_e + n_l - 1)

    def place_caps(kind_pts, mask, shift):
        if not mask.any():  # butt caps
            return
        ids = np.broadcast_to(cs[:, None], mask.shape)[mask]
        rank = np.cumsum(mask, axis=1)[mask] - 1
        out[(o + shift)[ids] + rank] = kind_pts[mask]

    if capped:
        place_caps(end_pts, end_mask, n_r)
        place_caps(start_pts, start_mask, n_r + n_e + n_l)
    for s, d in dots.items():
        out[o[s] : o[s] + len(d)] = d
    return out, poly_offsets


def _caps(p, forward, normal, r_from, r_to, kind, tolerance):
    """Cap points from the side at ``normal`` (radius ``r_from``) round to the opposite side.

    Parameters
    ----------
    p, forward, normal : ndarray of shape (C, 2)
        The end vertex, the direction out of the stroke there, and the normal of the side the
        cap starts from (the right normal at the end; the left one, negated, at the start).
    r_from, r_to : ndarray of shape (C,)
    kind : ndarray of shape (C,), object
        The cap of each stroke.

    Returns
    -------
    pts : ndarray of shape (C, K, 2)
    mask : ndarray of shape (C, K), bool
    """
    c = len(p)
    rnd = np.flatnonzero(kind == "round")
    sq = np.flatnonzero(kind == "square")
    width = 2
    if len(rnd):  # (only the round caps' arcs: a drawing of a few butt strokes is common)
        angle = np.arctan2(normal[:, 1], normal[:, 0])[rnd]
        steps = _arc_steps(np.full(len(rnd), np.pi), np.maximum(r_from[rnd], r_to[rnd]),
                           tolerance)  # fmt: skip
        arc, amask = _arc(p[rnd], angle, np.full(len(rnd), np.pi), r_from[rnd], r_to[rnd],
                          steps)  # fmt: skip
        width = max(arc.shape[1], 2)
    pts = np.zeros((c, width, 2))
    mask = np.zeros((c, width), bool)
    if len(rnd):
        pts[rnd, : arc.shape[1]] = arc
        mask[rnd, : arc.shape[1]] = amask
    if len(sq):
        h = ((r_from + r_to) / 2.0)[:, None]
        pts[sq, 0] = (p + r_from[:, None] * normal + h * forward)[sq]
        pts[sq, 1] = (p - r_to[:, None] * normal + h * forward)[sq]
        mask[sq, :2] = True
    return pts, mask


def stroke_mesh(points, thickness, cap="butt", tolerance=0.1, inflate=0.0):
    """Triangles covering a stroke, with texture coordinates, for colour and texture fills.

    The triangles are the quads, joint wedges and caps of :func:`stroke_outline`, pushed out
    by ``inflate`` so that, clipped by the antialiased outline, they leave no unpainted edge
    pixels; on the inner side of gentle joints the two quads meet at the mitre point. At
    sharp joints and caps they overlap: draw them with a replacing blend mode.

    Parameters
    ----------
    points : ndarray of shape (N, 2)
    thickness : ndarray of shape (N, 2)
    cap : {"butt", "round", "square"}
    tolerance : float
    inflate : float
        Extra radius, in the points' units.

    Returns
    -------
    positions : ndarray of shape (V, 2)
    uv : ndarray of shape (V, 2)
        ``u``: arc length along the backbone; ``v``: 0 on the right edge, 1 on the left edge
        (beyond [0, 1] on the inflated rim).
    source : ndarray of shape (V,), int
        The input vertex whose colour and alpha each mesh vertex takes.
    triangles : ndarray of shape (T, 3), int
    """
    pts = np.asarray(points, float)
    th = np.maximum(np.asarray(thickness, float), 0.0)
    keep = np.r_[True, np.hypot(*np.diff(pts, axis=0).T) > _EPS] if len(pts) > 1 else None
    idx = np.flatnonzero(keep) if keep is not None else np.arange(len(pts))
    pts, th = pts[idx], th[idx]
    n = len(pts)
    empty = (np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0, np.int64), np.zeros((0, 3), int))
    if n == 0:
        return empty
    r, lt = th[:, 0], th[:, 1]
    w = np.maximum(r + lt, _EPS)
    pos, uv, src, tris = [], [], [], []
    count = 0

    def add(p, t, s, f):
        nonlocal count
        pos.append(p)
        uv.append(t)
        src.append(s)
        tris.append(f + count)
        count += len(p)

    def fan(centre, c_uv, c_src, rim, rim_uv):
        # centre (J, 2), rim (J, K, 2): triangles (centre, rim k, rim k+1)
        j, kk = rim.shape[:2]
        p = np.concatenate([centre[:, None], rim], axis=1).reshape(-1, 2)
        t = np.concatenate([c_uv[:, None], rim_uv], axis=1).reshape(-1, 2)
        s = np.repeat(c_src, kk + 1)
        base = (np.arange(j) * (kk + 1))[:, None]
        kidx = np.arange(1, kk)[None, :]
        f = np.stack(
            [np.broadcast_to(base, (j, kk - 1)), base + kidx, base + kidx + 1], axis=-1
        ).reshape(-1, 3)
        add(p, t, s, f)

    if n == 1:
        h = (r[0] + lt[0]) / 2.0 + inflate
        if cap == "butt" or h <= inflate:
            return empty
        steps = max(int(_arc_steps(np.array([2 * np.pi]), np.array([h]), tolerance)[0]), 8)
        a = np.linspace(0, 2 * np.pi, steps + 1)
        rad = h * (np.sqrt(2) if cap == "square" else 1.0)
        rim = pts[0] + rad * np.stack([np.cos(a), np.sin(a)], axis=1)
        fan(
            pts[:1], np.array([[0.0, 0.5]]), idx[:1], rim[None], np.tile([0.0, 0.5], (1, len(a), 1))
        )
        return tuple(np.concatenate(x) for x in (pos, uv, src, tris))

    seg = np.diff(pts, axis=0)
    length = np.hypot(seg[:, 0], seg[:, 1])
    u = np.r_[0.0, np.cumsum(length)]
    d = seg / length[:, None]
    nr = np.stack([d[:, 1], -d[:, 0]], axis=1)
    m = n - 1
    ri, li = r + inflate, lt + inflate
    v_r, v_l = -inflate / w, 1.0 + inflate / w  # v on the inflated right / left rim
    v_c = r / w  # v on the backbone

    # Each segment is two quads, right and left of the backbone, corners: start and end on
    # the rim, end and start on the backbone. On the inner side of a gentle joint (a turn
    # under 90° whose inner mitre point lies on both segments) the two segments' rims end at
    # that mitre point, so that they meet there instead of overlapping: drawn with a replacing
    # blend, the later segment's edge would cover the earlier one's inside (a light notch
    # across a texture's soft edge). Outside, the rims end square and a round wedge about the
    # backbone vertex fills the gap, so a texture's edge follows the round join. Sharper
    # joints overlap inside, as the outline's pieces do.
    r_start, r_end = ri[:-1, None] * nr, ri[1:, None] * nr
    l_start, l_end = li[:-1, None] * nr, li[1:, None] * nr
    if m >= 2:
        dotp = np.einsum("ij,ij->i", d[:-1], d[1:])
        cross = d[:-1, 0] * d[1:, 1] - d[:-1, 1] * d[1:, 0]
        one_plus = np.maximum(1.0 + dotp, 1e-12)
        inner = np.where(cross >= 0, li[1:-1], ri[1:-1])  # a left turn: the left side is inside
        # how far along each segment the inner mitre point lies from the joint
        reach = np.r_[0.0, inner * np.abs(cross) / one_plus, 0.0]
        fits = reach[:-1] + reach[1:] <= length  # per segment: its two joints' reaches
        gentle = (dotp > 0) & fits[:-1] & fits[1:]
        mitre = (nr[:-1] + nr[1:]) / one_plus[:, None]
        left = np.flatnonzero(gentle & (cross >= 0))  # joint k is vertex k + 1
        l_end[left] = l_start[left + 1] = li[left + 1, None] * mitre[left]
        right = np.flatnonzero(gentle & (cross < 0))
        r_end[right] = r_start[right + 1] = ri[right + 1, None] * mitre[right]

    # per segment: right rim start, right rim end, backbone end, left rim end, left rim start,
    # backbone start
    a, b = pts[:-1], pts[1:]
    quad = np.stack([a + r_start, b + r_end, b, b - l_end, a - l_start, a], axis=1).reshape(-1, 2)
    quv = np.stack(
        [
            np.stack([u[:-1], v_r[:-1]], 1),
            np.stack([u[1:], v_r[1:]], 1),
            np.stack([u[1:], v_c[1:]], 1),
            np.stack([u[1:], v_l[1:]], 1),
            np.stack([u[:-1], v_l[:-1]], 1),
            np.stack([u[:-1], v_c[:-1]], 1),
        ],
        axis=1,
    ).reshape(-1, 2)
    i0, i1 = idx[:-1], idx[1:]
    qsrc = np.stack([i0, i1, i1, i1, i0, i0], axis=1).reshape(-1)
    base = (np.arange(m) * 6)[:, None]
    qtri = np.concatenate([base + [0, 1, 2], base + [0, 2, 5], base + [5, 2, 3],
                           base + [5, 3, 4]])  # fmt: skip
    add(quad, quv, qsrc, qtri)

    def wedges(centre, c_uv, c_src, a0, sweep, r0, r1, v0, v1, tangent, left=None):
        # u continues along ``tangent`` past the vertex (so a cap's texture carries on beyond
        # the end instead of fanning out); v is v0..v1 along the rim, or, for caps, the
        # position across the stroke (along ``left``)
        steps = _arc_steps(sweep, np.maximum(r0, r1), tolerance)
        k = int(steps.max(initial=1))
        t = np.arange(k + 1)[None, :] / k
        ang = a0[:, None] + sweep[:, None] * t
        rad = r0[:, None] + (r1 - r0)[:, None] * t
        rel = rad[..., None] * np.stack([np.cos(ang), np.sin(ang)], -1)
        rim = centre[:, None] + rel
        uu = c_uv[:, None, 0] + np.einsum("jkc,jc->jk", rel, tangent)
        if left is None:
            vv = v0[:, None] + (v1 - v0)[:, None] * t
        else:
            vv = c_uv[:, None, 1] + np.einsum("jkc,jc->jk", rel, left) / w_c[:, None]
        fan(centre, c_uv, c_src, rim, np.stack([uu, vv], axis=-1))

    if m >= 2:
        theta = np.arctan2(cross, dotp)
        a_r = np.arctan2(nr[:-1, 1], nr[:-1, 0])
        out_r = theta >= 0
        rad = np.where(out_r, ri[1:-1], li[1:-1])
        a0 = np.where(out_r, a_r, a_r + np.pi)
        vv = np.where(out_r, v_r[1:-1], v_l[1:-1])
        c_uv = np.stack([u[1:-1], v_c[1:-1]], axis=1)
        tangent = d[:-1] + d[1:]
        tangent /= np.maximum(np.hypot(tangent[:, 0], tangent[:, 1]), _EPS)[:, None]
        w_c = w[1:-1]
        wedges(pts[1:-1], c_uv, idx[1:-1], a0, theta, rad, rad, vv, vv, tangent)
    if cap != "butt":
        ends = np.array([0, n - 1])
        dirs = np.stack([-d[0], d[-1]])
        if cap == "round":
            a_end = np.arctan2(nr[-1, 1], nr[-1, 0])
            a_start = np.arctan2(nr[0, 1], nr[0, 0]) + np.pi
            w_c = w[ends]
            along = np.stack([d[0], d[-1]])
            wedges(
                pts[ends],
                np.stack([u[ends], v_c[ends]], axis=1),
                idx[ends],
                np.array([a_start, a_end]),
                np.array([np.pi, np.pi]),
                np.array([li[0], ri[-1]]),
                np.array([ri[0], li[-1]]),
                np.array([v_l[0], v_r[-1]]),
                np.array([v_r[0], v_l[-1]]),
                along,
                np.stack([-nr[0], -nr[-1]]),
            )
        else:
            h = (r[ends] + lt[ends]) / 2.0 + inflate
            nrm = np.stack([nr[0], nr[-1]])
            p = pts[ends]
            sq = np.stack(
                [
                    p + ri[ends, None] * nrm,
                    p + ri[ends, None] * nrm + h[:, None] * dirs,
                    p - li[ends, None] * nrm + h[:, None] * dirs,
                    p - li[ends, None] * nrm,
                ],
                axis=1,
            ).reshape(-1, 2)
            ue = u[ends] + np.array([-1.0, 1.0]) * h  # u goes on past the ends
            suv = np.stack(
                [
                    np.stack([u[ends], v_r[ends]], 1),
                    np.stack([ue, v_r[ends]], 1),
                    np.stack([ue, v_l[ends]], 1),
                    np.stack([u[ends], v_l[ends]], 1),
                ],
                axis=1,
            ).reshape(-1, 2)
            ssrc = np.repeat(idx[ends], 4)
            b = np.array([[0], [4]])
            add(sq, suv, ssrc, np.concatenate([b + [0, 1, 2], b + [0, 2, 3]]))
    return tuple(np.concatenate(x) for x in (pos, uv, src, tris))
