"""2D crossings of projected segments, found with a uniform grid.

The view map needs every point where two projected FEdges cross (the T-vertices). Segments are
binned into square cells of a grid sized to their typical length; only segments that share a
cell are tested, with exact orientation tests, all as whole-array operations.
"""

from __future__ import annotations

import numpy as np


def _cross(ax, ay, bx, by):
    return ax * by - ay * bx


def segment_crossings(p0, p1, exclude=None, cell=None):
    """Proper crossings between 2D segments.

    Parameters
    ----------
    p0, p1 : ndarray of shape (M, 2)
        Segment endpoints.
    exclude : ndarray of shape (M, 2), int, optional
        Endpoint ids; segments sharing an id are never reported (they meet at a vertex).
    cell : float, optional
        Grid cell size in the units of the points (default: twice the median segment length,
        at least 1, and at least 1/32 of the longest segment).

    Returns
    -------
    i, j : ndarray of shape (K,), int64
        Crossing segment pairs, ``i < j``.
    ti, tj : ndarray of shape (K,)
        Parameters of the crossing along each segment, in (0, 1).
    """
    p0 = np.asarray(p0, float).reshape(-1, 2)
    p1 = np.asarray(p1, float).reshape(-1, 2)
    m = len(p0)
    empty = (np.zeros(0, np.int64),) * 2 + (np.zeros(0),) * 2
    if m < 2:
        return empty
    d = p1 - p0
    length = np.hypot(d[:, 0], d[:, 1])
    valid = np.isfinite(length) & (length > 0)
    if valid.sum() < 2:
        return empty
    if cell is None:
        # long segments would cover too many cells of a fine grid: cap their cell count
        cell = max(2.0 * float(np.median(length[valid])), float(length[valid].max()) / 32.0, 1.0)
    lo = np.minimum(p0, p1)
    hi = np.maximum(p0, p1)
    origin = lo[valid].min(axis=0)
    c_lo = np.floor((lo - origin) / cell).astype(np.int64)
    c_hi = np.floor((hi - origin) / cell).astype(np.int64)
    ids = np.nonzero(valid)[0]
    nx = c_hi[ids, 0] - c_lo[ids, 0] + 1
    ny = c_hi[ids, 1] - c_lo[ids, 1] + 1
    count = nx * ny
    # one registration per (segment, covered cell)
    seg = np.repeat(ids, count)
    local = np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count)
    cx = c_lo[seg, 0] + local % np.repeat(nx, count)
    cy = c_lo[seg, 1] + local // np.repeat(nx, count)
    width = int(c_hi[ids, 0].max()) + 2
    cell_id = cy * width + cx
    order = np.argsort(cell_id, kind="stable")
    cell_id = cell_id[order]
    seg = seg[order]
    # all pairs within each cell
    start = np.r_[0, np.nonzero(np.diff(cell_id))[0] + 1]
    size = np.diff(np.r_[start, len(cell_id)])
    rank = np.arange(len(cell_id)) - np.repeat(start, size)
    later = np.repeat(size, size) - rank - 1
    first = np.repeat(np.arange(len(cell_id)), later)
    offset = np.arange(later.sum()) - np.repeat(np.cumsum(later) - later, later)
    second = first + 1 + offset
    a, b = seg[first], seg[second]
    i = np.minimum(a, b)
    j = np.maximum(a, b)
    keep = i != j
    i, j = i[keep], j[keep]
    if exclude is not None:
        ex = np.asarray(exclude)
        share = (
            (ex[i, 0] == ex[j, 0])
            | (ex[i, 0] == ex[j, 1])
            | (ex[i, 1] == ex[j, 0])
            | (ex[i, 1] == ex[j, 1])
        )
        i, j = i[~share], j[~share]
    key = np.unique(i * np.int64(m) + j)
    i, j = key // m, key % m
    # exact test for proper crossings
    r, s = d[i], d[j]
    qp = p0[j] - p0[i]
    denom = _cross(r[:, 0], r[:, 1], s[:, 0], s[:, 1])
    ok = denom != 0
    with np.errstate(divide="ignore", invalid="ignore"):
        ti = _cross(qp[:, 0], qp[:, 1], s[:, 0], s[:, 1]) / denom
        tj = _cross(qp[:, 0], qp[:, 1], r[:, 0], r[:, 1]) / denom
    hit = ok & (ti > 0) & (ti < 1) & (tj > 0) & (tj < 1)
    return i[hit], j[hit], ti[hit], tj[hit]
