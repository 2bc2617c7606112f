"""Polygons of pictures bent by a skeletal map, within a tolerance, for the marks.

``skeletal.deform.deform_segments`` is the general tool. The marks take a cheaper route that
their backbones allow (always polylines, drawn at an output tolerance):

1. **Flatten in picture space.** A picture cubic becomes ``n`` chords, uniform in its
   parameter, with ``n`` from the bound on a cubic's second derivative: a chord over ``1/n``
   of the parameter is within ``(3/4) max|Δ²P| / n²`` of the curve, measured in output units
   (arc length along, the run's width across). The flattening takes a quarter of the
   tolerance.
2. **Forced knots.** Each chord gets a vertex wherever it crosses a backbone vertex (the map
   has a kink at every joint) and where it crosses ``v = 0`` (the two sides' lateral factors
   meet there). Between those, on one backbone segment, the map of a chord is smooth and bends
   one way: a parabola (the rib tilt is linear along a segment) or, on the convex side of a
   round joint, an arc that meets the straight part tangentially.
3. **Midpoint test.** Every interval's midpoint is mapped, and the interval split until the
   midpoint is within a third of the tolerance of the chord and the two half-chords do not
   turn back on each other, as ``deform_segments`` does. For a curve that bends one way the
   chord's error is a concave function along it, at most twice its midpoint value. A failing
   interval is split at once into ``n`` parts, ``n`` from the midpoint's error (a chord's
   error falls as ``1/n²``; twice as many, as the arcs of round joints are swept unevenly in
   ``u``), each part's midpoint mapped with the new vertices: one map evaluation per round,
   and seldom more than two rounds.

What the general tool does beyond this: a priori splits every quarter of the picture's reach
along the path, there to catch kinks that a midpoint could step over on curved paths and
picture curves. On a polyline, with curves flattened first, every kink is a forced knot or a
tangential meeting, so they are not needed; they cost most of the time for thin marks (a
1.5-pixel-wide mark along a 1000-pixel stroke would get 5000 a priori points per picture
edge).
"""

from __future__ import annotations

import numpy as np

from linework.marks.vec2 import hypot

FLATTEN_SHARE = 0.25  # of the tolerance, for flattening picture curves
MAX_FLATTEN = 4096  # chords per picture curve at most
MAX_DEPTH = 24


def flatten(ctrl, is_line, across, tolerance):
    """Chord vertices of picture segments: the segment and parameter of each.

    Parameters
    ----------
    ctrl : ndarray of shape (K, 4, 2)
        Cubic Béziers (lines with inner points at thirds) in ``(s, v)``: arc length in output
        units along, reference thicknesses across.
    is_line : ndarray of shape (K,), bool
    across : ndarray of shape (K,)
        Output units per unit of ``v`` (the largest width of the segment's run).
    tolerance : float

    Returns
    -------
    seg : ndarray of shape (P,), int
    t : ndarray of shape (P,)
        Each segment's chord vertices from ``t = 0`` (its end excluded), in order.
    """
    k = len(ctrl)
    scaled = ctrl * np.stack([np.ones(k), across], axis=1)[:, None, :]
    d2 = np.maximum(hypot(*(scaled[:, 0] - 2 * scaled[:, 1] + scaled[:, 2]).T),
                    hypot(*(scaled[:, 1] - 2 * scaled[:, 2] + scaled[:, 3]).T))
    n = np.ceil(np.sqrt(0.75 * d2 / (FLATTEN_SHARE * tolerance)))
    n = np.where(is_line, 1, np.minimum(np.maximum(n, 1), MAX_FLATTEN)).astype(np.int64)
    seg = np.repeat(np.arange(k), n)
    first = np.cumsum(n) - n
    t = (np.arange(len(seg)) - np.repeat(first, n)) / np.repeat(n, n)
    return seg, t


# Row-wise 2-d arithmetic here goes by component (numpy broadcasts an (N, 1) factor over
# (N, 2) rows several times slower than it runs two 1-d operations).


def _bezier(c, t):
    mt = 1.0 - t
    out = np.empty((len(t), 2))
    for k in (0, 1):
        out[:, k] = (mt**3 * c[:, 0, k] + 3 * mt * mt * t * c[:, 1, k]
                     + 3 * mt * t * t * c[:, 2, k] + t**3 * c[:, 3, k])  # fmt: skip
    return out


def _lerp(a, f, b):
    """``a + f (b - a)`` for rows ``a``, ``b`` of shape (N, 2) and factors ``f`` (N,)."""
    out = np.empty_like(a)
    for k in (0, 1):
        out[:, k] = a[:, k] + f * (b[:, k] - a[:, k])
    return out


def _chord_error(mid, a, b):
    abx, aby = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
    amx, amy = mid[:, 0] - a[:, 0], mid[:, 1] - a[:, 1]
    den = abx * abx + aby * aby
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.minimum(np.maximum((amx * abx + amy * aby) / den, 0.0), 1.0)
    t = np.where(den > 0, t, 0.0)
    return hypot(mid[:, 0] - (a[:, 0] + t * abx), mid[:, 1] - (a[:, 1] + t * aby))


def _next_in_sub(psub, nsub, closed):
    """Consecutive pairs of points within each sub-path, a closed one's last back to its first.

    Parameters
    ----------
    psub : ndarray of shape (N,), int
        Each point's sub-path, sorted.
    nsub : int
    closed : ndarray of shape (nsub,), bool

    Returns
    -------
    first, second : ndarray of shape (E,), int
        The pairs' point indices.
    is_last : ndarray of shape (N,), bool
        The last point of each sub-path.
    """
    start = np.searchsorted(psub, np.arange(nsub))
    stop = np.append(start[1:], len(psub))
    nxt = np.arange(1, len(psub) + 1)
    is_last = np.zeros(len(psub), bool)
    is_last[stop[stop > start] - 1] = True
    nxt[is_last] = start[psub[is_last]]
    first = np.flatnonzero(~is_last | np.asarray(closed, bool)[psub])
    return first, nxt[first], is_last


def deform_polygons(smap, ctrl, is_line, sub, closed, across, tolerance):
    """Picture sub-paths bent by ``smap``, as polylines within ``tolerance``.

    Parameters
    ----------
    smap : SkeletalMap
        On a polyline; ``reverse``, shear and twist unused.
    ctrl : ndarray of shape (K, 4, 2)
        The picture's segments in ``(s, v)``: ``s`` arc length along the map's path, ``v``
        in reference thicknesses (positive to the left).
    is_line : ndarray of shape (K,), bool
    sub : ndarray of shape (K,), int
        Sub-path of each segment, non-decreasing; a sub-path's segments in order.
    closed : ndarray of shape (S,), bool
        Whether each sub-path closes (its last segment's end is its first's start).
    across : ndarray of shape (K,)
        Output units per unit of ``v`` (for flattening).
    tolerance : float

    Returns
    -------
    points : ndarray of shape (P, 2)
        The polylines one after the other; a closed one does not repeat its first point.
    along : ndarray of shape (P,)
        Each point's picture ``s`` (for cutting the mark along its length).
    offsets : ndarray of shape (S + 1,), int
        Sub-path ``i`` is ``points[offsets[i]:offsets[i + 1]]``.
    """
    ctrl = np.asarray(ctrl, float).reshape(-1, 4, 2)
    nsub = len(closed)
    if len(ctrl) == 0:
        return np.zeros((0, 2)), np.zeros(0), np.zeros(nsub + 1, np.int64)
    length = smap.length
    seg, t = flatten(ctrl, is_line, across, tolerance)
    sv = _bezier(ctrl.take(seg, axis=0), t)
    psub = sub[seg]
    # vertex ordinal within its sub-path: the key that orders everything inserted later
    sub_first = np.searchsorted(psub, np.arange(nsub))
    count = np.diff(np.append(sub_first, len(psub)))
    key = (np.arange(len(psub)) - sub_first[psub]).astype(float)
    # open sub-paths end at their last segment's end point
    last_seg = np.searchsorted(sub, np.arange(nsub), side="right") - 1
    opened = np.flatnonzero(~np.asarray(closed, bool) & (count > 0))
    if len(opened):
        sv = np.vstack([sv, ctrl[:, 3].take(last_seg[opened], axis=0)])
        psub = np.concatenate([psub, opened])
        key = np.concatenate([key, count[opened].astype(float)])
        # (the chords' vertices are in order already: only the end points need placing)
        order = np.lexsort((key, psub))
        sv, psub, key = sv.take(order, axis=0), psub[order], key[order]
    # edges: each vertex to the next of its sub-path (a closed one back to its start)
    ea, eb, is_last = _next_in_sub(psub, nsub, closed)
    a, b = sv.take(ea, axis=0), sv.take(eb, axis=0)
    key_b = np.where(is_last[ea], key[ea] + 1.0, key[eb])
    # forced knots: backbone vertices and v = 0 crossings, exact on the straight chords
    brk = np.asarray(smap.path.piece_start[1:], float)
    lo, hi = np.minimum(a[:, 0], b[:, 0]), np.maximum(a[:, 0], b[:, 0])
    i0 = np.searchsorted(brk, lo, side="right")
    cnt = np.maximum(np.searchsorted(brk, hi, side="left") - i0, 0)
    rep = np.repeat(np.arange(len(ea)), cnt)
    off = np.arange(cnt.sum()) - np.repeat(np.cumsum(cnt) - cnt, cnt)
    with np.errstate(divide="ignore", invalid="ignore"):
        a_s = a[:, 0][rep]
        tb = (brk[i0[rep] + off] - a_s) / (b[:, 0][rep] - a_s)
    cross = a[:, 1] * b[:, 1] < 0
    a_v = a[:, 1][cross]
    tv = a_v / (a_v - b[:, 1][cross])
    fe = np.concatenate([rep, np.flatnonzero(cross)])
    ft = np.concatenate([tb, tv])
    keep = (ft > 1e-12) & (ft < 1 - 1e-12)
    fe, ft = fe[keep], ft[keep]
    pts_sv = np.vstack([sv, _lerp(a.take(fe, axis=0), ft, b.take(fe, axis=0))])
    pts_sub = np.concatenate([psub, psub[ea[fe]]])
    pts_key = np.concatenate([key, key[ea[fe]] + ft * (key_b[fe] - key[ea[fe]])])
    order = np.lexsort((pts_key, pts_sub))
    pts_sv, pts_sub, pts_key = pts_sv.take(order, axis=0), pts_sub[order], pts_key[order]
    # intervals between consecutive points of a sub-path (a closed one's last back to first)
    ia, ib, is_last = _next_in_sub(pts_sub, nsub, closed)
    # the points and every interval's midpoint, mapped together
    a_sv, b_sv = pts_sv.take(ia, axis=0), pts_sv.take(ib, axis=0)
    m_sv = 0.5 * (a_sv + b_sv)
    both = smap.map_uv(np.concatenate([pts_sv[:, 0], m_sv[:, 0]]) / length,
                      np.concatenate([pts_sv[:, 1], m_sv[:, 1]]))
    xy, m_xy = both[: len(pts_sv)], both[len(pts_sv) :]
    a_xy, b_xy = xy.take(ia, axis=0), xy.take(ib, axis=0)
    a_key = pts_key[ia]
    b_key = np.where(is_last[ia], a_key + 1.0, pts_key[ib])
    a_sub = pts_sub[ia]
    new_sv, new_xy, new_sub, new_key = [pts_sv], [xy], [pts_sub], [pts_key]
    for _round in range(MAX_DEPTH):
        err = _chord_error(m_xy, a_xy, b_xy)
        h0 = m_xy - a_xy
        h1 = b_xy - m_xy
        turn_ok = (h0[:, 0] * h1[:, 0] + h0[:, 1] * h1[:, 1]
                   >= 0.7 * hypot(h0[:, 0], h0[:, 1]) * hypot(h1[:, 0], h1[:, 1]))
        short = hypot(*(b_xy - a_xy).T) <= 0.5 * tolerance
        bad = np.flatnonzero((err > tolerance / 3.0) | ~(turn_ok | short))
        if len(bad) == 0:
            break
        # split each failing interval into n parts at once: the chord error of a smooth arc
        # falls as 1/n^2 (a turn-back, seen only as a bend, into 4); the parts' midpoints are
        # mapped with the new vertices, so that the next round tests the parts straight away
        # (twice that: near round joints the image sweeps an arc unevenly in u)
        n = np.where(turn_ok[bad], np.ceil(2.0 * np.sqrt(err[bad] / (tolerance / 4.0))), 4.0)
        n = np.minimum(np.maximum(n, 2), 64).astype(np.int64)
        size = 2 * n - 1  # points per failing interval: at f = t / (2 n), t = 1 .. 2n - 1
        gs = np.cumsum(size) - size
        k = np.repeat(np.arange(len(bad)), size)
        t = np.arange(len(k)) - gs[k] + 1
        f = t / (2.0 * n[k])
        src = bad[k]
        q_sv = _lerp(a_sv.take(src, axis=0), f, b_sv.take(src, axis=0))
        q_xy = smap.map_uv(q_sv[:, 0] / length, q_sv[:, 1])
        q_key = a_key[src] + f * (b_key[src] - a_key[src])
        vert = t % 2 == 0  # f = j / n: the new vertices; odd t: the parts' midpoints
        new_sv.append(q_sv.compress(vert, axis=0))
        new_xy.append(q_xy.compress(vert, axis=0))
        new_sub.append(a_sub[src[vert]])
        new_key.append(q_key[vert])
        # part p of a failing interval runs from f = p / n to (p + 1) / n; its midpoint is
        # point 2p of the interval's group, its ends points 2p - 1 and 2p + 1 (or the ends)
        part_of = np.repeat(np.arange(len(bad)), n)
        p = np.arange(len(part_of)) - (np.cumsum(n) - n)[part_of]
        nn = n[part_of]
        base = gs[part_of] + 2 * p
        top = len(q_xy) - 1
        ob = bad[part_of]
        a_xy_old, b_xy_old = a_xy, b_xy
        # (the ends of the first and last parts are the failing interval's own)
        a_xy = q_xy.take(np.maximum(base - 1, 0), axis=0)
        a_xy[p == 0] = a_xy_old.take(ob[p == 0], axis=0)
        b_xy = q_xy.take(np.minimum(base + 1, top), axis=0)
        b_xy[p == nn - 1] = b_xy_old.take(ob[p == nn - 1], axis=0)
        m_xy = q_xy.take(base, axis=0)
        f0, f1 = p / nn, (p + 1) / nn
        a_ob, b_ob = a_sv.take(ob, axis=0), b_sv.take(ob, axis=0)
        a_sv, b_sv = _lerp(a_ob, f0, b_ob), _lerp(a_ob, f1, b_ob)
        a_key, b_key = a_key[ob] + f0 * (b_key[ob] - a_key[ob]), a_key[ob] + f1 * (b_key[ob]
                                                                                  - a_key[ob])
        a_sub = a_sub[ob]
    if len(new_sv) > 1:
        pts_sv = np.vstack(new_sv)
        xy = np.vstack(new_xy)
        pts_sub = np.concatenate(new_sub)
        pts_key = np.concatenate(new_key)
        order = np.lexsort((pts_key, pts_sub))
        pts_sv, xy, pts_sub = pts_sv.take(order, axis=0), xy.take(order, axis=0), pts_sub[order]
    offsets = np.searchsorted(pts_sub, np.arange(nsub + 1))
    return xy, pts_sv[:, 0], offsets


__all__ = ["deform_polygons", "flatten"]
