"""Shading many strokes at once: their arrays concatenated, one numpy pass, split back.

``Operators.create`` hands the whole list of new strokes to a shader that defines
``shade_many(strokes)``; built-in shaders whose work is per-sample arithmetic use the helpers
here so that the cost per stroke is a few array slices instead of a Python call chain. Each
does the per-stroke arithmetic elementwise over the strokes' concatenated arrays, so a stroke
comes out as it would alone (arc lengths restart at each stroke, as
:func:`linework.style.pieces.restarting_cumsum` sums them).
"""

from __future__ import annotations

import math

import numpy as np

from linework.style.curve import _fresh_uids
from linework.style.pieces import restarting_cumsum


def resample_every(strokes, spacing):
    """``SamplingShader(spacing).shade`` of every stroke, bit for bit, all at once.

    Freestyle's ``Stroke.resample(float)`` (``shaders._resample_every`` then
    ``shaders._rebuild``): inside each segment longer than ``spacing`` new vertices go at
    multiples of ``spacing`` from its start (up to 99 % of it), the vertices stay, attributes
    are interpolated, the visibility taken from the nearer vertex; a stroke already sampled as
    finely is left alone. Strokes with extra attributes are resampled one by one.

    Parameters
    ----------
    strokes : list of Stroke
    spacing : float
    """
    from linework.freestyle.shaders import _resample_every

    todo = []
    for s in strokes:
        current = s._sampling if s._sampling > 0 else math.inf
        if not 0 < spacing < current:
            s.update_length()
            continue
        if s._extra or len(s) < 2 or (todo and s._arr.keys() != todo[0]._arr.keys()):
            _resample_every(s, spacing)  # (an uncommon stroke: on its own)
            s.update_length()
            continue
        s._sampling = spacing
        todo.append(s)
    if not todo:
        return
    counts = np.array([len(s) for s in todo], np.int64)
    ends = np.cumsum(counts)
    starts = ends - counts
    # each stroke's arc lengths, as Stroke._abscissa measures them, and its segments' lengths
    p = np.concatenate([s._arr["point"] for s in todo])
    d = np.sqrt(((p[1:] - p[:-1]) ** 2).sum(axis=1))
    length = np.diff(restarting_cumsum(d, starts, counts))  # (across two strokes: not used)
    last = ends - 1  # a stroke's last vertex starts no segment
    ratio = np.divide(0.99 * length, spacing)
    inserts = np.where(length > spacing, np.ceil(ratio).astype(np.int64) - 1, 0)
    per = np.ones(len(p), np.int64)  # new samples per old vertex: 1 + inserts; the last, 1
    per[:-1] += inserts
    per[last] = 1
    i0 = np.repeat(np.arange(len(p)), per)  # each new sample's segment (its first vertex)
    k = np.arange(len(i0)) - np.repeat(np.cumsum(per) - per, per)
    seg_len = np.zeros(len(p))
    seg_len[:-1] = length
    ls = seg_len[i0]
    w = np.divide(k * spacing, ls, out=np.zeros(len(i0)), where=ls > 0)
    # as _rebuild: i1 the segment's other end; a stroke's last vertex is itself (weight 0)
    at_last = np.zeros(len(p), bool)
    at_last[last] = True
    i1 = np.where(at_last[i0], i0, i0 + 1)
    w = np.where(i1 == i0, 0.0, np.clip(w, 0.0, 1.0))
    _interpolate(todo, i0, i1, w, np.add.reduceat(per, starts), starts)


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

    _interpolate(strokes, i0, i1, w, counts, old_starts)


def _interpolate(strokes, i0, i1, w, counts, old_starts):
    """Give many strokes new samples, as ``shaders._rebuild`` gives one.

    New sample ``j`` (the strokes' new samples concatenated) lies at ``w[j]`` between old
    samples ``i0[j]`` and ``i1[j]`` (indices into the strokes' old samples concatenated);
    every per-sample array is interpolated, visibility taken from the nearer sample, the
    CurvePoint of a sample between two FEdges' SVertices on the FEdge leading on; the first
    new sample that is exactly an old one keeps that vertex's identity.

    Parameters
    ----------
    strokes : list of Stroke
        With the same per-sample arrays.
    i0, i1 : ndarray of shape (m,), int
    w : ndarray of shape (m,), float in [0, 1]
    counts : ndarray of shape (len(strokes),), int
        How many new samples each stroke gets.
    old_starts : ndarray of shape (len(strokes),), int
        Where each stroke's old samples start.
    """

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
    lo = 0
    for k, (s, hi) in enumerate(zip(strokes, np.cumsum(counts).tolist(), strict=True)):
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
