"""Simplifying the backbones of skeletal marks, many at once, within a tolerance.

Douglas–Peucker, one level of the recursion at a time for all polylines together: every
interval of kept vertices whose chord is too far from a vertex between them is split at the
farthest one.

"Too far" is measured on what the skeletal map does with the backbone, not on the backbone
alone. A dropped vertex ``k`` (arc length ``s_k`` along its polyline, unit normal ``N_k``, the
mean of its segments', and the mark's reach ``r_k`` across) stands for three points: the
backbone point ``P_k`` and the two rib tips ``P_k ± r_k N_k``. On the chord from ``a`` to
``b`` the map puts them at the same arc-length fraction ``σ = (s_k - s_a) / (s_b - s_a)``:
``C = a + σ (b - a)`` and ``C ± r(σ) R(σ)``, with the reach interpolated linearly and the rib
``R`` the blend ``(1 - σ) N_a + σ N_b`` scaled to a unit normal component, as the map tilts its
ribs between the joints (at a free end, the chord's own normal). The error is the largest of
the three distances. So a wide mark keeps more vertices than a thin one on the same curve:
along a bend, its tips would otherwise slide along the stroke. At a free end the map's rib is
the end chord's normal: the vertex next to the end stays where that would move the end's
tips by more than ``eps``. The vertices around segments that the map compresses (a turn
tight for the mark's reach) are all kept: the compression spreads into the neighbouring
pieces over their whole length (:func:`compressed`).
"""

from __future__ import annotations

import numpy as np

from linework.marks.vec2 import hypot

MAX_LEVELS = 200  # a spiral splits one vertex per level; beyond this, keep what is left
BLOCK = 8  # every BLOCK-th vertex is kept: the recursion then goes a few levels deep only


def _left_units(d, ln):
    """Unit left normals of vectors ``d`` (shape (N, 2)) of lengths ``ln``; 0 for a zero one."""
    out = np.zeros_like(d)
    ok = ln > 0
    np.divide(-d[:, 1], ln, out=out[:, 0], where=ok)
    np.divide(d[:, 0], ln, out=out[:, 1], where=ok)
    return out


def vertex_normals(points, offsets, closed):
    """Unit left normals at the vertices: the mean of the adjacent segments' normals.

    Parameters
    ----------
    points : ndarray of shape (V, 2)
    offsets : ndarray of shape (P + 1,), int
    closed : ndarray of shape (P,), bool
        A closed polyline repeats its first point last; its seam takes both segments.

    Returns
    -------
    ndarray of shape (V, 2)
    """
    points = np.asarray(points, float)
    offsets = np.asarray(offsets, np.int64)
    first, last = offsets[:-1], offsets[1:] - 1
    d = np.zeros_like(points)
    d[:-1] = np.diff(points, axis=0)  # the segment leaving each vertex
    ln = hypot(d[:, 0], d[:, 1])
    n_out = _left_units(d, ln)
    n_out[last[last >= first]] = 0.0  # nothing leaves a polyline's last vertex
    n_in = np.zeros_like(n_out)
    n_in[1:] = n_out[:-1]
    n_in[first[last >= first]] = 0.0
    loop = np.asarray(closed, bool) & (last > first)
    # a loop's seam: its last segment comes in, its first goes out
    n_in[first[loop]] = n_out[last[loop] - 1]
    n_out[last[loop]] = n_out[first[loop]]
    mean = n_in + n_out
    norm = hypot(mean[:, 0], mean[:, 1])
    # a U-turn has no mean: the incoming segment's normal (by component: numpy broadcasts a
    # factor over (x, y) pairs slowly)
    has_in = hypot(n_in[:, 0], n_in[:, 1]) > 0
    ok = norm > 1e-9
    out = np.empty_like(mean)
    with np.errstate(divide="ignore", invalid="ignore"):
        for k in (0, 1):
            out[:, k] = np.where(ok, mean[:, k] / norm, np.where(has_in, n_in[:, k], n_out[:, k]))
    return out


def _blocks(points, reach, offsets, closed, block):
    """What Douglas–Peucker starts from: the map's normals and arc lengths, the kept ends and
    block boundaries, and the blocks (intervals of at most ``block`` segments).

    Returns
    -------
    geo : tuple
        Per vertex: the points, their normals and the reach along them (``own``), by
        component, then arc length and whether a free end starts or ends there.
    keep : ndarray of shape (V,), bool
    starts, ends : ndarray of shape (B,), int
        The blocks' first and last vertices.
    """
    normal = vertex_normals(points, offsets, closed)
    own = np.stack([reach * normal[:, 0], reach * normal[:, 1]], axis=1)
    s = np.zeros(len(points))
    if len(points) > 1:
        s[1:] = np.cumsum(hypot(*np.diff(points, axis=0).T))
    keep = np.zeros(len(points), bool)
    nonempty = offsets[1:] > offsets[:-1]
    starts, ends = offsets[:-1][nonempty], offsets[1:][nonempty] - 1
    keep[starts] = True
    keep[ends] = True
    # start from blocks of `block` vertices (a few more vertices kept on long straight runs)
    size = ends - starts
    nblk = np.maximum(1, -(-size // block))
    blk = np.repeat(np.arange(len(starts)), nblk)
    step = np.arange(len(blk)) - np.repeat(np.cumsum(nblk) - nblk, nblk)
    cut = starts[blk] + step * block
    keep[cut] = True
    free_start = np.zeros(len(points), bool)
    free_end = np.zeros(len(points), bool)
    free_start[starts[~closed[nonempty]]] = True
    free_end[ends[~closed[nonempty]]] = True
    starts, ends = cut, np.append(cut[1:], 0)
    last_blk = np.append(blk[1:] != blk[:-1], True)
    ends[last_blk] = offsets[1:][nonempty] - 1
    geo = (points[:, 0].copy(), points[:, 1].copy(), normal[:, 0].copy(), normal[:, 1].copy(),
           own[:, 0].copy(), own[:, 1].copy(), s, free_start, free_end)
    return geo, keep, starts, ends


def _splits(reach, geo, eps, starts, ends, iv, idx, first):
    """Whether Douglas–Peucker splits each interval and at which vertex.

    Parameters
    ----------
    geo : tuple
        As :func:`_blocks` gives it.
    starts, ends : ndarray of shape (I,), int
        The intervals' end vertices (each with a vertex between them).
    iv, idx : ndarray of shape (K,), int
        Every vertex strictly inside an interval: its interval and itself, grouped by
        interval (``first[k]`` is interval ``k``'s first).

    Returns
    -------
    split : ndarray of shape (I,), bool
    mid : ndarray of shape (I,), int
        The vertex to split at (meaningful where ``split``).
    """
    px, py, nx, ny, ox, oy, s, free_start, free_end = geo
    # per interval: its chord, its normal and its end ribs (a free end's is the chord's); in
    # components (gathering 1-d arrays is cheaper than rows of 2-d ones)
    ax, ay = px[starts], py[starts]
    dx, dy = px[ends] - ax, py[ends] - ay
    ln = hypot(dx, dy)
    with np.errstate(divide="ignore", invalid="ignore"):
        ncx, ncy = -dy / ln, dx / ln
    has = ln > 0
    nsx, nsy, nex, ney = nx[starts], ny[starts], nx[ends], ny[ends]
    ncx, ncy = np.where(has, ncx, nsx), np.where(has, ncy, nsy)
    fs, fe = free_start[starts], free_end[ends]
    nax, nay = np.where(fs, ncx, nsx), np.where(fs, ncy, nsy)
    dnx, dny = np.where(fe, ncx, nex) - nax, np.where(fe, ncy, ney) - nay
    s0 = s[starts]
    span = s[ends] - s0
    inv = np.divide(1.0, span, out=np.zeros_like(span), where=span > 0)
    r0 = reach[starts]
    r1 = reach[ends]
    dr = r1 - r0
    # per vertex inside: where the map puts its three points, against where they are
    sig = (s[idx] - s0[iv]) * inv[iv]
    ribx, riby = nax[iv] + sig * dnx[iv], nay[iv] + sig * dny[iv]
    comp = ribx * ncx[iv] + riby * ncy[iv]
    scale = (r0[iv] + sig * dr[iv]) / np.where(np.abs(comp) > 1e-9, comp, 1.0)
    e0x = ax[iv] + sig * dx[iv] - px[idx]  # the backbone point
    e0y = ay[iv] + sig * dy[iv] - py[idx]
    e1x = scale * ribx - ox[idx]  # the tips, from there: c ± e1 - (p ± own)
    e1y = scale * riby - oy[idx]
    # the worse tip: |e0 ± e1|^2 = |e0|^2 + |e1|^2 ± 2 e0.e1
    err = np.sqrt((e0x * e0x + e0y * e0y) + (e1x * e1x + e1y * e1y)
                  + 2.0 * np.abs(e0x * e1x + e0y * e1y))  # fmt: skip
    worst = np.maximum.reduceat(err, first)
    # at a free end the map's end rib is the chord's normal: its tip must stay near the end
    # vertex's own (else keep the vertex next to the end, making the chord its own)
    head = fs & (r0 * hypot(ncx - nsx, ncy - nsy) > eps)
    tail = fe & (r1 * hypot(ncx - nex, ncy - ney) > eps)
    # the farthest vertex of each interval (the first one at its maximum), or the one next
    # to a free end whose rib is off
    at_max = np.flatnonzero(err == worst[iv])
    lead = at_max[np.concatenate([[True], iv[at_max[1:]] != iv[at_max[:-1]]])]
    mid = idx[lead]
    mid = np.where(tail, ends - 1, mid)
    mid = np.where(head, starts + 1, mid)
    return (worst > eps) | head | tail, mid


def _dp(points, reach, offsets, eps, closed):
    """Douglas–Peucker on the map's points, one level of the recursion at a time for all
    blocks together: the arrays and the result as :func:`simplify`'s (``closed`` given)."""
    keep = np.zeros(len(points), bool)
    if len(points) == 0:
        return keep
    geo, keep, starts, ends = _blocks(points, reach, offsets, closed, BLOCK)
    for _level in range(MAX_LEVELS):
        cnt = ends - starts - 1
        live = cnt > 0
        starts, ends, cnt = starts[live], ends[live], cnt[live]
        if len(starts) == 0:
            return keep
        first = np.cumsum(cnt) - cnt
        iv = np.repeat(np.arange(len(starts)), cnt)
        idx = starts[iv] + 1 + np.arange(len(iv)) - first[iv]
        split, mid = _splits(reach, geo, eps, starts, ends, iv, idx, first)
        if not split.any():
            return keep
        mid = mid[split]
        keep[mid] = True
        starts = np.concatenate([starts[split], mid])
        ends = np.concatenate([mid, ends[split]])
    keep[np.concatenate([np.arange(a, b) for a, b in zip(starts, ends, strict=True)]
                        + [np.zeros(0, np.int64)])] = True  # fmt: skip
    return keep


def compressed(points, reach, offsets, closed):
    """Vertices next to a segment that the map compresses, to keep (shape (V,), bool).

    On a segment whose effective curvature ``κ = (tan(θa/2) + tan(θb/2)) / ℓ`` (the turns at
    its two ends) exceeds ``1 / reach``, the map compresses the concave side, and the joint
    factors carry that compression into the two neighbouring pieces, blended along their
    whole length: dropping a vertex there, even one on a straight line, would lengthen the
    blend. So the segment's ends and their neighbours stay.
    """
    points = np.asarray(points, float)
    offsets = np.asarray(offsets, np.int64)
    v = len(points)
    out = np.zeros(v, bool)
    if v < 2:
        return out
    d = points[1:] - points[:-1]
    dx, dy = d[:, 0], d[:, 1]
    ln = hypot(dx, dy)

    def turn_between(i, j):
        """Signed turn from segment i to segment j."""
        return np.arctan2(dx[i] * dy[j] - dy[i] * dx[j], dx[i] * dx[j] + dy[i] * dy[j])

    # turn at each vertex between its segments (0 at ends and across polylines)
    turn = np.zeros(v)
    turn[1:-1] = np.arctan2(dx[:-1] * dy[1:] - dy[:-1] * dx[1:],
                            dx[:-1] * dx[1:] + dy[:-1] * dy[1:])
    first, last = offsets[:-1], offsets[1:] - 1
    turn[first] = 0.0
    turn[last] = 0.0
    loop = np.asarray(closed, bool) & (last - first >= 3)
    seam = turn_between(last[loop] - 1, first[loop])
    turn[first[loop]] = seam
    turn[last[loop]] = seam
    half = np.abs(np.tan(0.5 * np.minimum(np.maximum(turn, -np.pi + 1e-6), np.pi - 1e-6)))
    with np.errstate(divide="ignore", invalid="ignore"):
        kappa = (half[:-1] + half[1:]) / ln  # an upper bound of |κ_eff| per segment
    r = np.maximum(reach[:-1], reach[1:])
    hot = np.flatnonzero(np.nan_to_num(kappa) * r > 1.0)
    # not across polylines (the pseudo segment from one polyline's end to the next start)
    is_last = np.zeros(v, bool)
    is_last[last] = True
    hot = hot[~is_last[hot]]
    for k in (-1, 0, 1, 2):
        out[np.minimum(np.maximum(hot + k, 0), v - 1)] = True
    return out


def simplify(points, reach, offsets, eps, closed=None):
    """Which vertices of many polylines to keep (see the module docstring).

    Parameters
    ----------
    points : ndarray of shape (V, 2)
        The polylines one after the other.
    reach : ndarray of shape (V,)
        How far the mark reaches across at each vertex (0: the backbone alone).
    offsets : ndarray of shape (P + 1,), int
        Polyline ``k`` is ``points[offsets[k]:offsets[k + 1]]``.
    eps : float
        Largest error of a dropped vertex's points.
    closed : ndarray of shape (P,), bool, optional
        Closed polylines (first point repeated last).

    Returns
    -------
    ndarray of shape (V,), bool
        The first and last vertex of every polyline are kept.
    """
    points = np.asarray(points, float)
    reach = np.asarray(reach, float)
    offsets = np.asarray(offsets, np.int64)
    closed = np.zeros(len(offsets) - 1, bool) if closed is None else np.asarray(closed, bool)
    if len(points) == 0:
        return np.zeros(0, bool)
    forced = compressed(points, reach, offsets, closed)
    # vertices on a straight line between their neighbours (to rounding), with the reach
    # linear there, go first, but the first and last of each straight run stay: the map's
    # ribs tilt only on the pieces next to a joint, so between those two the map of the
    # merged piece is the map of the pieces it replaces (a view map's straight edges are
    # mostly such vertices)
    inner = np.ones(len(points), bool)
    inner[offsets[:-1]] = False
    inner[np.maximum(offsets[1:] - 1, 0)] = False
    d = np.diff(points, axis=0)
    cross = np.zeros(len(points))
    dot = np.ones(len(points))
    cross[1:-1] = d[:-1, 0] * d[1:, 1] - d[:-1, 1] * d[1:, 0]
    dot[1:-1] = d[:-1, 0] * d[1:, 0] + d[:-1, 1] * d[1:, 1]
    ln = np.zeros(len(points))
    ln[1:-1] = hypot(*d[:-1].T) * hypot(*d[1:].T)
    straight = (np.abs(cross) <= 1e-12 * ln) & (dot > 0)
    lin = np.zeros(len(points), bool)
    seg = hypot(*d.T)
    with np.errstate(divide="ignore", invalid="ignore"):
        f = seg[:-1] / (seg[:-1] + seg[1:])
        lin[1:-1] = np.abs(reach[:-2] + f * (reach[2:] - reach[:-2]) - reach[1:-1]) <= 1e-12 * (
            1.0 + np.abs(reach[1:-1]))
    flat = inner & straight & lin
    drop = flat & ~forced
    drop[1:] &= flat[:-1]
    drop[:-1] &= flat[1:]
    drop[[0, -1]] = False
    rest = np.flatnonzero(~drop)
    sub_offsets = np.searchsorted(rest, offsets)
    keep = np.zeros(len(points), bool)
    keep[rest] = _dp(points.take(rest, axis=0), reach[rest], sub_offsets, eps, closed)
    keep |= forced
    _true_ribs(points, reach, offsets, closed, keep, eps)
    return keep


def _true_ribs(points, reach, offsets, closed, keep, eps, rounds=12):
    """Keep more vertices where the map's rib at a kept vertex (the bisector of its two
    chords, or a free end's chord normal) would move its tips by more than ``eps`` from the
    vertex's own normal: next to a long chord meeting a short one on a bend (in place)."""
    normal = vertex_normals(points, offsets, closed)
    v = len(points)
    run = np.repeat(np.arange(len(offsets) - 1), np.diff(offsets))
    first, last = offsets[:-1], offsets[1:] - 1
    for _round in range(rounds):
        k = np.flatnonzero(keep)
        rk = run[k]
        same_next = np.append(rk[1:] == rk[:-1], False)
        # the chord leaving each kept vertex (to the next kept one of its polyline)
        d = np.zeros((len(k), 2))
        nk = same_next[:-1]
        d[same_next] = points.take(k[1:][nk], axis=0) - points.take(k[:-1][nk], axis=0)
        ln = hypot(d[:, 0], d[:, 1])
        n_out = _left_units(d, ln)
        n_in = np.zeros_like(n_out)
        n_in[1:] = n_out[:-1]
        n_in[1:][~same_next[:-1]] = 0.0
        # a loop's seam: its last chord comes in, its first goes out
        pos_first = np.searchsorted(k, first)
        pos_last = np.searchsorted(k, last)
        loop = np.flatnonzero(closed & (last > first))
        n_in[pos_first[loop]] = n_out[pos_last[loop] - 1]
        n_out[pos_last[loop]] = n_out[pos_first[loop]]
        mean = n_in + n_out
        norm = hypot(mean[:, 0], mean[:, 1])
        normal_k = normal.take(k, axis=0)
        ok = norm > 1e-9
        with np.errstate(divide="ignore", invalid="ignore"):
            dx = np.where(ok, mean[:, 0] / norm, normal_k[:, 0]) - normal_k[:, 0]
            dy = np.where(ok, mean[:, 1] / norm, normal_k[:, 1]) - normal_k[:, 1]
        err = reach[k] * hypot(dx, dy)
        bad = np.flatnonzero(err > eps)
        if len(bad) == 0:
            return keep
        # the middle vertex of the longer chord beside it (a chord with no vertex between is
        # the original segment: nothing to add on that side)
        prev_k = np.where(bad > 0, k[np.maximum(bad - 1, 0)], k[bad])
        prev_k = np.where(same_next[np.maximum(bad - 1, 0)] & (bad > 0), prev_k, k[bad])
        next_k = np.where(same_next[bad], k[np.minimum(bad + 1, len(k) - 1)], k[bad])
        gap_in, gap_out = k[bad] - prev_k, next_k - k[bad]
        add = np.where(gap_out >= gap_in, k[bad] + gap_out // 2, k[bad] - gap_in // 2)
        add = add[np.maximum(gap_in, gap_out) > 1]
        if len(add) == 0:
            return keep
        keep[np.minimum(np.maximum(add, 0), v - 1)] = True
    return keep


__all__ = ["simplify", "vertex_normals"]
