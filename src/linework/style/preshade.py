"""The strokes of a one-at-a-time ``Operators.create``, shaded all together beforehand.

A predicate that reads the drawing so far (the causal density) makes ``create`` choose the
chains one at a time, each stroke made and shaded before the next chain is asked about. When
the predicate is a built-in (it leaves the chains and strokes alone) and every shader is a
built-in whose work on a stroke depends on that stroke alone (no random numbers, no deleting,
no error on a finite stroke), each stroke comes out of the shaders the same whenever it is
shaded: so all of them are shaded first, together, and the chosen ones are taken as they come.

"The same" is bit for bit: the shaders below are the per-stroke arithmetic done elementwise
over the strokes' concatenated arrays (arc lengths restarting at each stroke, as
:func:`linework.style.pieces.restarting_cumsum` sums them). Only the identities given to new
vertices (uids, tokens that are compared, never read) come in another order.
"""

from __future__ import annotations

import math

import numpy as np

from linework.style.curve import _fresh_uids
from linework.style.pieces import restarting_cumsum


def _resample_all(shader, strokes):
    resample_every(strokes, shader._sampling)


def _shade_each(shader, strokes):
    for s in strokes:
        shader.shade(s)


def _forms():
    from linework.freestyle import shaders as S

    return {
        S.ConstantThicknessShader: _shade_each,
        S.ConstantColorShader: _shade_each,
        S.SamplingShader: _resample_all,
    }


def shades_alone(shaders):
    """Whether every shader of ``shaders`` is one that :func:`preshade` can run over all the
    strokes beforehand (its own class, not a subclass: a subclass may do anything)."""
    forms = _forms()
    return all(type(s) in forms for s in shaders)


def preshade(ctx, shaders, strokes):
    """Run ``shaders`` (for which :func:`shades_alone` holds) over all ``strokes``, in order,
    as ``create`` would run them on each stroke."""
    from linework.style.operators import _name

    forms = _forms()
    for shader in shaders:
        with ctx.running(f"shader {_name(shader)}"):
            forms[type(shader)](shader, strokes)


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

    def lerp(arr):
        if arr.dtype == bool:
            return np.where(w < 0.5, arr[i0], arr[i1])
        shape = (-1,) + (1,) * (arr.ndim - 1)
        return arr[i0] + w.reshape(shape) * (arr[i1] - arr[i0])

    names = list(todo[0]._arr)
    new = {name: lerp(np.concatenate([s._arr[name] for s in todo])) for name in names}
    a = np.concatenate([s._a for s in todo])
    b = np.concatenate([s._b for s in todo])
    t = np.concatenate([s._t for s in todo])
    near = np.where(w < 0.5, i0, i1)
    same = (a[i0] == a[i1]) & (b[i0] == b[i1])
    leads = ~same & (b[i0] >= 0) & (t[i0] < 1.0)
    new_t = np.where(
        same, t[i0] + w * (t[i1] - t[i0]), np.where(leads, t[i0] + w * (1.0 - t[i0]), t[near])
    )
    near = np.where(same | leads, i0, near)
    # the first new sample that is exactly an old vertex keeps its identity
    exact = np.where(w == 0.0, i0, np.where(w == 1.0, i1, -1))
    uid = np.full(len(i0), -1, np.int64)
    hit = np.flatnonzero(exact >= 0)
    if len(hit):
        _, first = np.unique(exact[hit], return_index=True)
        keep = hit[first]
        uid[keep] = np.concatenate([s._uid for s in todo])[exact[keep]]
    fresh = uid < 0
    uid[fresh] = _fresh_uids(int(fresh.sum()))
    new_a, new_b = a[near], b[near]
    new_counts = np.add.reduceat(per, starts)
    out_ends = np.cumsum(new_counts)
    for s, lo, hi in zip(todo, (out_ends - new_counts).tolist(), out_ends.tolist(), strict=True):
        s._arr = {name: new[name][lo:hi] for name in names}
        s._a, s._b, s._t = new_a[lo:hi], new_b[lo:hi], new_t[lo:hi]
        s._uid = uid[lo:hi]
        s._structure_changed()
