"""Shading many strokes at once: their arrays concatenated, one numpy pass, split back.

``Operators.create`` hands the whole list of new strokes to a shader that defines
``shade_many(strokes)``; built-in shaders whose work is per-sample arithmetic use the helpers
here so that the cost per stroke is a few array slices instead of a Python call chain.
"""

from __future__ import annotations

import math

import numpy as np

from linework.style.curve import _fresh_uids


def resample_every(strokes, spacing):
    """Freestyle's ``Stroke.resample(float)`` on many strokes at once.

    Inside each segment longer than ``spacing`` new vertices go at multiples of ``spacing``
    from its start (up to 99 % of it); the vertices stay; attributes are interpolated, the
    visibility taken from the nearer vertex. A stroke already sampled as finely is left alone.

    Parameters
    ----------
    strokes : list of Stroke
    spacing : float
    """
    todo = []
    for s in strokes:
        current = s._sampling if s._sampling > 0 else math.inf
        if 0 < spacing < current:
            s._sampling = spacing
            if len(s) >= 2:
                todo.append(s)
    if not todo:
        return
    counts = np.array([len(s) for s in todo], np.int64)
    ends = np.cumsum(counts)
    starts = ends - counts
    points = np.concatenate([s._arr["point"] for s in todo])
    d = np.sqrt(((points[1:] - points[:-1]) ** 2).sum(axis=1))
    # segment i joins samples i and i + 1; the last sample of a stroke starts no segment
    is_seg = np.ones(len(points) - 1, bool)
    is_seg[ends[:-1] - 1] = False
    inserts = np.where(is_seg & (d > spacing), np.ceil(0.99 * d / spacing).astype(np.int64) - 1, 0)
    # every sample starts 1 + inserts new samples, except a stroke's last (just itself)
    per = np.ones(len(points), np.int64)
    per[:-1] += inserts
    src = np.repeat(np.arange(len(points)), per)
    k = np.arange(len(src)) - np.repeat(np.cumsum(per) - per, per)
    length = np.concatenate([d, [0.0]])[src]
    w = np.divide(k * spacing, length, out=np.zeros(len(src)), where=length > 0)
    i0 = src
    i1 = np.where(k > 0, src + 1, src)
    new_counts = np.add.reduceat(per, starts)

    def lerp(arrays):
        arr = np.concatenate(arrays)
        if arr.dtype == bool:
            return np.where(w < 0.5, arr[i0], arr[i1])
        shape = (-1,) + (1,) * (arr.ndim - 1)
        return arr[i0] + w.reshape(shape) * (arr[i1] - arr[i0])

    names = list(todo[0]._arr)
    new = {name: lerp([s._arr[name] for s in todo]) for name in names}
    extra_names = set().union(*(s._extra.keys() for s in todo))
    a = np.concatenate([s._a for s in todo])
    b = np.concatenate([s._b for s in todo])
    t = np.concatenate([s._t for s in todo])
    near = np.where(w < 0.5, i0, i1)
    same = (a[i0] == a[i1]) & (b[i0] == b[i1])
    # a new vertex before the next FEdge lies on the one leading on (as shaders._rebuild)
    leads = ~same & (b[i0] >= 0) & (t[i0] < 1.0)
    new_t = np.where(
        same, t[i0] + w * (t[i1] - t[i0]), np.where(leads, t[i0] + w * (1.0 - t[i0]), t[near])
    )
    near = np.where(same | leads, i0, near)
    new_a, new_b = a[near], b[near]
    old_uid = np.concatenate([s._uid for s in todo])
    uid = np.where(k == 0, old_uid[src], -1)
    fresh = uid < 0
    uid[fresh] = _fresh_uids(int(fresh.sum()))
    out_ends = np.cumsum(new_counts)
    out_starts = out_ends - new_counts
    for s, lo, hi in zip(todo, out_starts.tolist(), out_ends.tolist(), strict=True):
        s._arr = {name: new[name][lo:hi] for name in names}
        for name in extra_names:
            if name in s._extra:
                # extras differ between strokes: interpolate this stroke's own
                arr = s._extra[name]
                base = starts[todo.index(s)]
                j0, j1 = i0[lo:hi] - base, i1[lo:hi] - base
                ww = w[lo:hi].reshape((-1,) + (1,) * (arr.ndim - 1))
                s._extra[name] = arr[j0] + ww * (arr[j1] - arr[j0])
        s._a, s._b, s._t = new_a[lo:hi], new_b[lo:hi], new_t[lo:hi]
        s._uid = uid[lo:hi]
        s._structure_changed()


def rebuild_many(strokes, seg, w, counts):
    """``shaders._rebuild`` of many strokes at once: new samples between their old ones.

    New sample ``k`` of a stroke lies at ``w[k]`` between its old samples ``seg[k]`` and
    ``seg[k] + 1``; every per-sample array is interpolated, visibility taken from the nearer
    sample, and a new sample that is exactly an old one keeps that vertex's identity (the
    first time it appears).

    Parameters
    ----------
    strokes : list of Stroke
        Each with at least one sample and the same per-sample arrays.
    seg : ndarray of shape (m,), int
        Old sample indices within each stroke, the strokes' new samples concatenated.
    w : ndarray of shape (m,), float in [0, 1]
    counts : ndarray of shape (len(strokes),), int
        How many new samples each stroke gets.
    """
    if not strokes:
        return
    old_counts = np.array([len(s) for s in strokes], np.int64)
    old_starts = np.cumsum(old_counts) - old_counts
    counts = np.asarray(counts, np.int64)
    owner = np.repeat(np.arange(len(strokes)), counts)
    n, base = old_counts[owner], old_starts[owner]
    local0 = np.clip(np.asarray(seg, np.int64), 0, n - 1)
    i0 = base + local0
    i1 = base + np.minimum(local0 + 1, n - 1)
    w = np.where(i1 == i0, 0.0, np.clip(np.asarray(w, float), 0.0, 1.0))

    def lerp(arr):
        if arr.dtype == bool:
            return np.where(w < 0.5, arr[i0], arr[i1])
        shape = (-1,) + (1,) * (arr.ndim - 1)
        return arr[i0] + w.reshape(shape) * (arr[i1] - arr[i0])

    names = list(strokes[0]._arr)
    new = {name: lerp(np.concatenate([s._arr[name] for s in strokes])) for name in names}
    a = np.concatenate([s._a for s in strokes])
    b = np.concatenate([s._b for s in strokes])
    t = np.concatenate([s._t for s in strokes])
    near = np.where(w < 0.5, i0, i1)
    same = (a[i0] == a[i1]) & (b[i0] == b[i1])
    leads = ~same & (b[i0] >= 0) & (t[i0] < 1.0)
    new_t = np.where(
        same, t[i0] + w * (t[i1] - t[i0]), np.where(leads, t[i0] + w * (1.0 - t[i0]), t[near])
    )
    near = np.where(same | leads, i0, near)
    exact = np.where(w == 0.0, i0, np.where(w == 1.0, i1, -1))
    old_uid = np.concatenate([s._uid for s in strokes])
    uid = np.full(len(i0), -1, np.int64)
    hit = np.flatnonzero(exact >= 0)
    if len(hit):
        _, first = np.unique(exact[hit], return_index=True)
        keep = hit[first]  # the first new sample that is each old one keeps its identity
        uid[keep] = old_uid[exact[keep]]
    fresh = uid < 0
    uid[fresh] = _fresh_uids(int(fresh.sum()))
    new_a, new_b = a[near], b[near]
    ends = np.cumsum(counts).tolist()
    lo = 0
    for k, (s, hi) in enumerate(zip(strokes, ends, strict=True)):
        s._arr = {name: new[name][lo:hi] for name in names}
        if s._extra:
            j0, j1 = i0[lo:hi] - old_starts[k], i1[lo:hi] - old_starts[k]
            ww = w[lo:hi]
            s._extra = {name: (np.where(ww < 0.5, arr[j0], arr[j1]) if arr.dtype == bool else
                               arr[j0] + ww.reshape((-1,) + (1,) * (arr.ndim - 1))
                               * (arr[j1] - arr[j0]))
                        for name, arr in s._extra.items()}  # fmt: skip
        s._a, s._b, s._t = new_a[lo:hi], new_b[lo:hi], new_t[lo:hi]
        s._uid = uid[lo:hi]
        s._structure_changed()
        lo = hi
