"""Douglas–Peucker simplification of many polylines at once, with a width along them.

A vertex is dropped when the polyline through the kept ones stays within ``eps`` of it, in
position and in half-width (the width interpolated linearly along the chord, as the mark
renderers interpolate it). All polylines are processed together, one level of the recursion
at a time: every interval still too far from its chord is split at its farthest vertex.
"""

from __future__ import annotations

import numpy as np

MAX_LEVELS = 200  # a spiral splits one vertex per level; beyond this, keep what is left


def simplify(points, width, offsets, eps):
    """Which vertices to keep.

    Parameters
    ----------
    points : ndarray of shape (V, 2)
        The polylines one after the other.
    width : ndarray of shape (V,)
    offsets : ndarray of shape (P + 1,), int
        Polyline ``k`` is ``points[offsets[k]:offsets[k + 1]]``.
    eps : float
        Largest distance from a dropped vertex to the chord replacing it, and largest error of
        its half-width.

    Returns
    -------
    ndarray of shape (V,), bool
        The first and last vertex of every polyline are kept.
    """
    points = np.asarray(points, float)
    half = 0.5 * np.asarray(width, float)
    offsets = np.asarray(offsets, np.int64)
    keep = np.zeros(len(points), bool)
    nonempty = offsets[1:] > offsets[:-1]
    keep[offsets[:-1][nonempty]] = True
    keep[offsets[1:][nonempty] - 1] = True
    starts, ends = offsets[:-1][nonempty], offsets[1:][nonempty] - 1
    for _level in range(MAX_LEVELS):
        cnt = ends - starts - 1
        live = cnt > 0
        starts, ends, cnt = starts[live], ends[live], cnt[live]
        if len(starts) == 0:
            return keep
        first = np.cumsum(cnt) - cnt
        iv = np.repeat(np.arange(len(starts)), cnt)
        idx = starts[iv] + 1 + np.arange(len(iv)) - first[iv]
        a, b, p = points[starts[iv]], points[ends[iv]], points[idx]
        d = b - a
        ln2 = d[:, 0] ** 2 + d[:, 1] ** 2
        ap = p - a
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.where(ln2 > 0, (ap[:, 0] * d[:, 0] + ap[:, 1] * d[:, 1]) / ln2, 0.0)
        t = np.clip(t, 0.0, 1.0)
        off = np.hypot(ap[:, 0] - t * d[:, 0], ap[:, 1] - t * d[:, 1])
        dh = np.abs(half[starts[iv]] + t * (half[ends[iv]] - half[starts[iv]]) - half[idx])
        err = np.maximum(off, dh)
        worst = np.maximum.reduceat(err, first)
        split = worst > eps
        if not split.any():
            return keep
        # the farthest vertex of each interval (the first one at its maximum)
        at_max = np.flatnonzero(err == worst[iv])
        lead = at_max[np.r_[True, iv[at_max[1:]] != iv[at_max[:-1]]]]
        mid = idx[lead][split]
        keep[mid] = True
        starts = np.r_[starts[split], mid]
        ends = np.r_[mid, ends[split]]
    keep[np.concatenate([np.arange(s, e) for s, e in zip(starts, ends, strict=True)]
                        + [np.zeros(0, np.int64)])] = True  # fmt: skip
    return keep


__all__ = ["simplify"]
