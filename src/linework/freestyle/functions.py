"""``freestyle.functions``: 0D and 1D functions (values at points and over lines).

A 0D function takes an :class:`Interface0DIterator` and is evaluated at the point it points
to *in the context of* the 1D element the iterator runs over: the neighbouring points give the
tangent, normal and 2D curvature, and the FEdges on either side of the point give its nature,
visibility, shape, occluders and material (Freestyle's rule: at an interior point the FEdge
coming in and the one going out, at an end the only one). A 1D function integrates a 0D
function over the element's vertices (or over points sampled along it) with
:func:`integrate` and the function's ``integration_type``, except where Blender documents
another rule (orientation of an FEdge, natures OR-ed, shapes collected, time stamps set).

The built-in 0D functions are vectorised: each computes its values for an array of point
indices at once (``_values``), so that :func:`integrate` evaluates a whole element in one go.
A subclass that overrides ``__call__`` is called point by point, as in Blender.
"""

from __future__ import annotations

import math
import weakref

import numpy as np

from linework.errors import LineworkError, StyleError
from linework.freestyle.types import (
    CurvePoint,
    IntegrationType,
    Interface0DIterator,
    Nature,
    UnaryFunction0DDouble,
    UnaryFunction0DEdgeNature,
    UnaryFunction0DFloat,
    UnaryFunction0DId,
    UnaryFunction0DMaterial,
    UnaryFunction0DUnsigned,
    UnaryFunction0DVec2f,
    UnaryFunction0DVec3f,
    UnaryFunction0DVectorViewShape,
    UnaryFunction0DViewShape,
    UnaryFunction1DDouble,
    UnaryFunction1DEdgeNature,
    UnaryFunction1DUnsigned,
    UnaryFunction1DVec2f,
    UnaryFunction1DVec3f,
    UnaryFunction1DVectorViewShape,
    UnaryFunction1DVoid,
)
from linework.style.context import current_context
from linework.style.curve import _PointSequence, _StrokeSequence
from linework.style.elements import (
    FEdge,
    Id,
    Material,
    ViewEdge,
    ViewShape,
    _shape_id,
    _SVertexSequence,
    graph,
)
from linework.style.vector import Vector
from linework.viewmap import nature as N

_SIL_BORDER = N.SILHOUETTE | N.BORDER

# --- per-view-map lookups --------------------------------------------------------------------


class _Lookup:
    """FEdges by SVertex pair, TVertex "brothers" and per-FEdge depth gaps of one view map."""

    def __init__(self, vm):
        self.vm = vm
        fv = np.asarray(vm.fe_vertices, np.int64).reshape(-1, 2)
        self.stride = max(int(vm.n_svertices), 1)
        keys = fv.min(axis=1) * self.stride + fv.max(axis=1)
        order = np.argsort(keys, kind="stable")
        self.keys = keys[order]
        self.fedge = order.astype(np.int64)
        # the two SVertices of a TVertex are one junction: an FEdge may start at either
        self.brother = np.full(int(vm.n_svertices), -1, np.int64)
        tv = (np.asarray(vm.vv_nature) & N.T_VERTEX) != 0
        if tv.any():
            front, back = vm.vv_svertices[tv, 0], vm.vv_svertices[tv, 1]
            ok = (front >= 0) & (back >= 0)
            self.brother[front[ok]] = back[ok]
            self.brother[back[ok]] = front[ok]
        self._zdisc = None
        self._pairs = None

    def find(self, u, v):
        """FEdge joining SVertices ``u`` and ``v`` (arrays), -1 where there is none."""
        u = np.asarray(u, np.int64)
        v = np.asarray(v, np.int64)
        if u.size <= 4:
            # a point at a time (0D functions): a dictionary beats array searches
            if self._pairs is None:
                self._pairs = dict(zip(self.keys.tolist(), self.fedge.tolist(), strict=True))
            pairs = zip(u.ravel().tolist(), v.ravel().tolist(), strict=True)
            return np.array([self._pair(a, b) for a, b in pairs], np.int64).reshape(u.shape)
        out = np.full(u.shape, -1, np.int64)
        ok = (u >= 0) & (v >= 0) & (u != v)
        if not ok.any() or len(self.keys) == 0:
            return out
        key = np.minimum(u[ok], v[ok]) * self.stride + np.maximum(u[ok], v[ok])
        pos = np.minimum(np.searchsorted(self.keys, key), len(self.keys) - 1)
        out[ok] = np.where(self.keys[pos] == key, self.fedge[pos], -1)
        return out

    def _pair(self, a, b):
        if a < 0 or b < 0 or a == b:
            return -1
        return self._pairs.get(min(a, b) * self.stride + max(a, b), -1)

    def _bro(self, s):
        return np.where(s >= 0, self.brother[np.maximum(s, 0)], -1)

    def find_near(self, u, v):
        """Like :meth:`find`, also through the other SVertex of a TVertex at either end."""
        out = self.find(u, v)
        for uu, vv in ((self._bro(u), v), (u, self._bro(v)), (self._bro(u), self._bro(v))):
            miss = out < 0
            if not miss.any():
                break
            out[miss] = self.find(uu[miss], vv[miss])
        return out

    @property
    def z_discontinuity(self):
        """Freestyle's ``FEdge.z_discontinuity`` of every FEdge, ndarray of shape (M,).

        0 for FEdges that are neither silhouettes nor borders; 1 where the background lies
        behind; otherwise the camera-space distance from the FEdge's midpoint to the surface
        seen behind it, divided by the diagonal of the scene's bounding box.
        """
        if self._zdisc is None:
            vm = self.vm
            edge = (np.asarray(vm.fe_nature) & _SIL_BORDER) != 0
            out = np.zeros(vm.n_fedges)
            dist = getattr(vm, "fe_occludee_distance", None)
            if dist is not None and len(dist) == vm.n_fedges:
                lo, hi = vm.scene.mesh.bounds
                diag = float(np.linalg.norm(np.asarray(hi) - np.asarray(lo)))
                d = np.asarray(dist, float)
                far = ~np.isfinite(d)
                rel = np.divide(d, diag, out=np.ones_like(d), where=(diag > 0) & ~far)
                out[edge] = np.minimum(np.where(far, 1.0, rel), 1.0)[edge]
            else:
                # without per-FEdge distances: 1 over the background, 0 over a surface
                behind = np.asarray(vm.ve_occludee)[vm.fe_viewedge]
                out[edge & (behind < 0)] = 1.0
            self._zdisc = out
        return self._zdisc


def _lookup(vm):
    """The :class:`_Lookup` of ``vm``, built once and kept on it."""
    cache = vm.__dict__.get("_lw_function_lookup")
    if cache is None:
        cache = _Lookup(vm)
        vm.__dict__["_lw_function_lookup"] = cache
    return cache


# --- the points an iterator runs over, as arrays ------------------------------------------------


class _Geom:
    """Arrays of the points of an iterator's sequence, read on demand (strokes stay live).

    Parameters
    ----------
    seq : sequence of an Interface0DIterator
        ``_SVertexSequence`` (ViewEdge, FEdge), ``_PointSequence`` (Curve, Chain),
        ``_StrokeSequence`` (Stroke) or any object with ``__len__`` and ``item(k)``.
    """

    def __init__(self, seq):
        self.seq = seq
        self.n = len(seq) if seq is not None else 0
        if isinstance(seq, _SVertexSequence):
            self.kind, self.vm = "sv", seq.vm
        elif isinstance(seq, _PointSequence):
            self.kind, self.vm = "cp", seq.vm
        elif isinstance(seq, _StrokeSequence):
            self.kind, self.vm = "stroke", seq.stroke._vm
        else:
            self.kind, self.vm = "generic", getattr(seq, "vm", None)

    @classmethod
    def of(cls, it, who):
        """The geometry of the sequence ``it`` runs over (``who`` names the caller)."""
        if not isinstance(it, Interface0DIterator):
            raise StyleError(
                f"{who} expects an Interface0DIterator, got {type(it).__name__} "
                "(use inter.vertices_begin() or Interface0DIterator(stroke))"
            )
        return cls(it._seq)

    def _objects(self, k):
        return [self.seq.item(int(i)) for i in k]

    def abt(self, k):
        """(a, b, t) of points ``k``: the SVertices each lies between and its parameter."""
        if self.kind == "sv":
            ids = self.seq.ids[k]
            return ids, np.full(len(ids), -1, np.int64), np.zeros(len(ids))
        if self.kind == "cp":
            return self.seq.a[k], self.seq.b[k], self.seq.t[k]
        if self.kind == "stroke":
            s = self.seq.stroke
            return s._a[k], s._b[k], s._t[k]
        objs = self._objects(k)
        a = np.array([getattr(o, "_a", getattr(o, "_i", -1)) for o in objs], np.int64)
        b = np.array([getattr(o, "_b", -1) for o in objs], np.int64)
        t = np.array([getattr(o, "_t", 0.0) for o in objs], float)
        return a, b, t

    def _interp(self, table, k):
        """Linear interpolation of a per-SVertex table at points ``k`` (0 where unknown)."""
        a, b, t = self.abt(k)
        out = np.zeros((len(a),) + table.shape[1:])
        ok = a >= 0
        if ok.any():
            pa = table[a[ok]]
            w = np.where(b[ok] >= 0, t[ok], 0.0)
            pb = table[np.where(b[ok] >= 0, b[ok], a[ok])]
            shape = (-1,) + (1,) * (table.ndim - 1)
            out[ok] = pa + w.reshape(shape) * (pb - pa)
        return out

    def xy(self, k):
        """2D positions of points ``k``, ndarray of shape (len(k), 2)."""
        k = np.asarray(k, np.int64)
        if self.kind == "sv":
            return self.vm.sv_point2d[self.seq.ids[k], :2]
        if self.kind == "stroke":
            return np.asarray(self.seq.stroke.points[k], float)
        if self.kind == "cp":
            if self.vm is None:
                return np.zeros((len(k), 2))
            # all the points of a curve's sequence: kept on it (a 1D function often asks
            # twice, its mean and its maximum, at the same sampled points)
            whole = getattr(self.seq, "_xy", None)
            if whole is None and len(k) == self.n:
                whole = self.seq._xy = self._interp(self.vm.sv_point2d[:, :2], np.arange(self.n))
            if whole is not None:
                return whole[k]
            return self._interp(self.vm.sv_point2d[:, :2], k)
        objs = self._objects(k)
        return np.array([[o.projected_x, o.projected_y] for o in objs], float).reshape(-1, 2)

    def z(self, k):
        """Projected z (the camera z, as Freestyle) of points ``k``, ndarray of shape (len(k),)."""
        k = np.asarray(k, np.int64)
        if self.kind == "sv":
            return self.vm.sv_point2d[self.seq.ids[k], 2]
        if self.kind in ("cp", "stroke"):
            if self.vm is None:
                return np.zeros(len(k))
            return self._interp(self.vm.sv_point2d[:, 2], k)
        return np.array([o.projected_z for o in self._objects(k)], float)

    def p3(self, k):
        """3D positions of points ``k`` in camera coordinates (Freestyle's ``point_3d``),
        perspective-correct between SVertices, shape (len(k), 3)."""
        k = np.asarray(k, np.int64)
        if self.kind == "sv":
            return self.vm.sv_point_camera[self.seq.ids[k]]
        if self.kind in ("cp", "stroke"):
            out = np.zeros((len(k), 3))
            if self.vm is None:
                return out
            a, b, t = self.abt(k)
            ok = a >= 0
            if not ok.any():
                return out
            vm = self.vm
            a, b, t = a[ok], b[ok], t[ok]
            t = np.where(b >= 0, t, 0.0)
            b = np.where(b >= 0, b, a)
            pa, pb = vm.sv_point3d[a], vm.sv_point3d[b]
            s = t
            if not vm.camera.is_orthographic:
                # a 2D parameter maps to 3D through the depths of the two ends
                da, db = vm.camera.depth(pa), vm.camera.depth(pb)
                den = (1.0 - t) * db + t * da
                s = np.divide(t * da, den, out=t.copy(), where=den > 0)
            out[ok] = vm.camera.to_camera(pa + s[:, None] * (pb - pa))
            return out
        return np.array([list(o.point_3d) for o in self._objects(k)], float).reshape(-1, 3)

    def natures(self, k):
        """Freestyle's vertex Nature of points ``k``, ndarray of int64 of shape (len(k),).

        A point at an SVertex has S_VERTEX and the natures of the ViewVertex there, if any; a
        point strictly inside an FEdge (or outside any view map) is a plain POINT.
        """
        k = np.asarray(k, np.int64)
        if self.vm is None:
            return np.zeros(len(k), np.int64)
        if self.kind == "generic":
            return np.array([int(self.seq.item(int(i)).nature) for i in k], np.int64)
        if self.kind == "sv":
            sv = self.seq.ids[k]
        else:
            a, b, t = self.abt(k)
            sv = np.where((t == 0.0) | (b < 0), a, np.where(t == 1.0, b, -1))
            sv = np.where(a >= 0, sv, -1)
        vv = np.where(sv >= 0, graph(self.vm).vv_of_sv[np.maximum(sv, 0)], -1)
        extra = np.where(vv >= 0, np.asarray(self.vm.vv_nature, np.int64)[np.maximum(vv, 0)], 0)
        return np.where(sv >= 0, N.S_VERTEX, N.POINT) | extra

    def abscissa(self):
        """Curvilinear abscissa of every point, ndarray of shape (n,)."""
        if self.n == 0:
            return np.zeros(0)
        return np.asarray(self.seq.abscissa, float)

    def segment_fedges(self, j):
        """FEdge under each segment j -> j + 1, ndarray of shape (len(j),); -1 for none."""
        j = np.asarray(j, np.int64)
        if self.vm is None or len(j) == 0 or self.vm.n_fedges == 0:
            return np.full(len(j), -1, np.int64)
        look = _lookup(self.vm)
        if self.kind == "sv":
            ids = self.seq.ids
            return look.find_near(ids[j], ids[j + 1])
        return _fedges_between(look, *self.abt(j), *self.abt(j + 1))

    def fedges_at(self, k):
        """Freestyle's (fe1, fe2) at points ``k``: at an interior point the FEdges coming in
        and going out, at an end the only one (fe2 = -1)."""
        k = np.asarray(k, np.int64)
        n = self.n
        none = np.full(len(k), -1, np.int64)
        if n < 2:
            return none, none.copy()
        fe1 = self.segment_fedges(np.where(k == 0, 0, np.minimum(k - 1, n - 2)))
        interior = (k > 0) & (k < n - 1)
        fe2 = none.copy()
        if interior.any():
            fe2[interior] = self.segment_fedges(k[interior])
        borrow = (fe1 < 0) & (fe2 >= 0)
        fe1[borrow], fe2[borrow] = fe2[borrow], -1
        return fe1, fe2

    def viewedges_at(self, k):
        """ViewEdges of (fe1, fe2) at points ``k`` (-1 for none)."""
        fe1, fe2 = self.fedges_at(k)
        if self.vm is None:
            return fe1, fe2
        fv = self.vm.fe_viewedge
        return (
            np.where(fe1 >= 0, fv[np.maximum(fe1, 0)], -1),
            np.where(fe2 >= 0, fv[np.maximum(fe2, 0)], -1),
        )



def _fedges_between(look, a0, b0, t0, a1, b1, t1):
    """FEdge under each segment from point (a0, b0, t0) to point (a1, b1, t1) (CurvePoint
    triples, arrays of one shape), -1 where none."""
    # the FEdge the first point lies on, unless it sits at that FEdge's far end
    out = look.find(a0, b0)
    out[t0 >= 1.0] = -1
    for u, v in ((a1, b1), (a0, b0), (a0, a1), (b0, a1), (a0, b1), (b0, b1)):
        miss = out < 0
        if not miss.any():
            break
        out[miss] = look.find_near(u[miss], v[miss])
    return out


def strokes_fedges_at(strokes):
    """:meth:`_Geom.fedges_at` of every vertex of many strokes at once.

    Parameters
    ----------
    strokes : list of Stroke
        Strokes of one view map (or of none).

    Returns
    -------
    fe1, fe2 : ndarray of shape (sum of the strokes' lengths,), int
        The strokes' vertices concatenated; -1 for none.
    """
    counts = np.array([len(st) for st in strokes], np.int64)
    total = int(counts.sum())
    fe1, fe2 = np.full(total, -1, np.int64), np.full(total, -1, np.int64)
    vm = next((st._vm for st in strokes if st._vm is not None), None)
    if total == 0 or vm is None or vm.n_fedges == 0:
        return fe1, fe2
    a = np.concatenate([st._a for st in strokes])
    b = np.concatenate([st._b for st in strokes])
    t = np.concatenate([st._t for st in strokes])
    base = np.repeat(np.cumsum(counts) - counts, counts)
    n = np.repeat(counts, counts)
    k = np.arange(total) - base
    look = _lookup(vm)

    def under(j):  # the FEdge under each segment j -> j + 1 (global indices)
        return _fedges_between(look, a[j], b[j], t[j], a[j + 1], b[j + 1], t[j + 1])

    multi = np.flatnonzero(n >= 2)
    fe1[multi] = under(base[multi] + np.where(k[multi] == 0, 0,
                                              np.minimum(k[multi] - 1, n[multi] - 2)))  # fmt: skip
    interior = np.flatnonzero((k > 0) & (k < n - 1))
    fe2[interior] = under(interior)
    borrow = (fe1 < 0) & (fe2 >= 0)
    fe1[borrow], fe2[borrow] = fe2[borrow], -1
    return fe1, fe2

def _unit(d):
    """Rows of ``d`` scaled to length 1 (zero rows stay zero)."""
    norm = np.linalg.norm(d, axis=-1, keepdims=True)
    return np.divide(d, norm, out=np.zeros_like(d), where=norm > 0)


def _neighbours(n, k):
    """Indices of the previous and next points (clamped to the element)."""
    return np.maximum(k - 1, 0), np.minimum(k + 1, n - 1)


# --- evaluating 0D functions -----------------------------------------------------------------


def _call0d(self, it):
    """Evaluate a vectorised 0D function at the point ``it`` points to."""
    g = _Geom.of(it, self.name)
    if it.is_end:
        raise StyleError(f"{self.name}: the iterator is at its end, there is no point there")
    return self._box(self._values(g, np.array([it._k], np.int64))[0])


def _is_vectorised(func):
    return type(func).__call__ is _ArrayF0D.__call__ and hasattr(func, "_values")


class _ArrayF0D:
    """Base of the built-in 0D functions evaluated over whole arrays of points.

    A subclass defines ``_values(g, k)`` (the values at points ``k`` of the geometry ``g``);
    ``__call__`` evaluates one point through it, and :func:`integrate` many at once. ``_box``
    turns one value into what Freestyle returns (a float here; vectors and natures override
    it).
    """

    _box = staticmethod(float)

    def __call__(self, it):
        return _call0d(self, it)


def _as_vector(v):
    return Vector(np.asarray(v, float))


def _reduce(values, kind, unsigned):
    """Combine per-point values (ndarray of shape (m,) or (m, d)) by an integration type."""
    if kind == IntegrationType.FIRST:
        return values[0]
    if kind == IntegrationType.LAST:
        return values[-1]
    if kind == IntegrationType.VARIANCE:
        v = np.linalg.norm(values, axis=1) if values.ndim == 2 else values
        return float(np.var(v))
    if values.ndim == 2:
        if kind == IntegrationType.MEAN:
            return values.mean(axis=0)
        # vectors compare lexicographically, as Freestyle's do
        order = np.lexsort(values.T[::-1])
        return values[order[0] if kind == IntegrationType.MIN else order[-1]]
    if kind == IntegrationType.MIN:
        return values.min()
    if kind == IntegrationType.MAX:
        return values.max()
    if unsigned:
        # Freestyle sums unsigned integers and divides them as integers
        return int(np.sum(values.astype(np.int64)) // len(values))
    if values.dtype == np.float64 and values.ndim == 1:
        # np.mean's own sum and division, without its wrappers (integrate runs per element)
        return float(np.add.reduce(values) / len(values))
    return float(np.mean(values))


def _numeric(v, who):
    if isinstance(v, Vector):
        return np.asarray(v, float)
    if isinstance(v, (bool, int, float, np.number)):
        return float(v)
    raise StyleError(
        f"integrate: {who} returned {type(v).__name__}; only functions returning numbers "
        "or vectors can be integrated"
    )


def integrate(func, it, it_end=None, integration_type=IntegrationType.MEAN):
    """Integrate a 0D function over the points from ``it`` up to ``it_end``.

    Parameters
    ----------
    func : UnaryFunction0D
        Returns numbers (Double, Float, Unsigned) or vectors at each point.
    it : Interface0DIterator
        The first point.
    it_end : Interface0DIterator, optional
        The end (past the last point); the element's end when None.
    integration_type : IntegrationType
        MEAN (default), MIN, MAX, FIRST, LAST, or VARIANCE (linework's addition: the
        population variance of the values; of their lengths' for vectors).

    Returns
    -------
    float, int or Vector
        An int for an Unsigned function (the MEAN of integers is floored, as in Freestyle),
        a Vector for a vector function, a float otherwise; 0 when there is no point.
    """
    who = getattr(func, "name", type(func).__name__)
    if not isinstance(it, Interface0DIterator):
        raise StyleError(f"integrate: expected an Interface0DIterator, got {type(it).__name__}")
    try:
        kind = int(integration_type)
    except (TypeError, ValueError):
        raise StyleError(f"integrate: not an IntegrationType: {integration_type!r}") from None
    if kind not in range(6):
        raise StyleError(f"integrate: not an IntegrationType: {integration_type!r}")
    unsigned = isinstance(func, UnaryFunction0DUnsigned)
    start = max(it._k, 0)
    stop = it._n if it_end is None else min(max(it_end._k, 0), it._n)
    if stop <= start:
        return 0 if unsigned else 0.0
    if kind == IntegrationType.FIRST:
        idx = np.array([start], np.int64)
    elif kind == IntegrationType.LAST:
        idx = np.array([stop - 1], np.int64)
    else:
        idx = np.arange(start, stop, dtype=np.int64)
    if _is_vectorised(func):
        values = np.asarray(func._values(_Geom(it._seq), idx), float)
    else:
        values = []
        for k in idx.tolist():
            # a fresh iterator per point: user functions may move the one they are given
            cur = it._copy()
            cur._k = k
            values.append(_numeric(func(cur), who))
        values = np.array(values, float)
    out = _reduce(values, kind, unsigned)
    if isinstance(out, np.ndarray) and out.ndim == 1:
        return _as_vector(out)
    if unsigned and kind != IntegrationType.VARIANCE:
        return int(out)
    return float(out)


def _reduce_runs(values, counts, kind):
    """:func:`_reduce` over consecutive runs of scalar values at once.

    Parameters
    ----------
    values : ndarray of shape (sum(counts),)
    counts : ndarray of shape (m,)
        Run lengths, each at least 1.
    kind : int
        An IntegrationType.

    Returns
    -------
    ndarray of shape (m,)
    """
    starts = np.r_[0, np.cumsum(counts)[:-1]].astype(np.int64)
    if kind == IntegrationType.FIRST:
        return values[starts]
    if kind == IntegrationType.LAST:
        return values[starts + counts - 1]
    if kind == IntegrationType.MIN:
        return np.minimum.reduceat(values, starts)
    if kind == IntegrationType.MAX:
        return np.maximum.reduceat(values, starts)
    mean = np.add.reduceat(values, starts) / counts
    if kind == IntegrationType.VARIANCE:
        return np.add.reduceat((values - np.repeat(mean, counts)) ** 2, starts) / counts
    return mean


def _integrate_viewedges(func0d, vm, idx, integration_type):
    """A pointwise 0D function integrated over the SVertices of many ViewEdges at once.

    A ViewEdge's points are its SVertices whatever the sampling (as for one ViewEdge, see
    ``ViewEdge.points_begin``), so this equals :func:`integrate` on each, for functions whose
    value at a point depends on that point alone.

    Parameters
    ----------
    func0d : _ArrayF0D
    vm : ViewMap
    idx : ndarray of shape (m,)
        ViewEdge indices.
    integration_type : IntegrationType

    Returns
    -------
    ndarray of shape (m,)
    """
    idx = np.asarray(idx, np.int64)
    if len(idx) == 0:
        return np.zeros(0)
    off = vm.polyline_offsets
    counts = off[idx + 1] - off[idx]
    first = np.r_[0, np.cumsum(counts)[:-1]]
    flat = np.repeat(off[idx] - first, counts) + np.arange(int(counts.sum()))
    seq = _SVertexSequence(vm, vm.polyline_svertices[flat])
    values = np.asarray(func0d._values(_Geom(seq), np.arange(len(flat))), float)
    return _reduce_runs(values, counts, int(integration_type))


def _vertices(inter, who):
    if not hasattr(inter, "vertices_begin"):
        raise StyleError(f"{who} expects an Interface1D, got {type(inter).__name__}")
    return inter.vertices_begin(), inter.vertices_end()


def _points(inter, sampling, who):
    if not hasattr(inter, "points_begin"):
        raise StyleError(f"{who} expects an Interface1D, got {type(inter).__name__}")
    return inter.points_begin(sampling), inter.points_end(sampling)


def _over_vertices(func, inter, integration, who):
    begin, end = _vertices(inter, who)
    return integrate(func, begin, end, integration)


def _over_points(func, inter, sampling, integration, who):
    begin, end = _points(inter, sampling, who)
    return integrate(func, begin, end, integration)


def _check_sampling(sampling):
    try:
        value = float(sampling)
    except (TypeError, ValueError):
        raise StyleError(f"sampling must be a number of pixels, got {sampling!r}") from None
    if not math.isfinite(value) or value < 0:
        raise StyleError(f"sampling must be a non-negative number of pixels, got {sampling!r}")
    return value


def _check_level(level):
    if isinstance(level, float) and level.is_integer():
        level = int(level)
    if not isinstance(level, (int, np.integer)) or isinstance(level, bool) or level < 0:
        raise StyleError(f"pyramid level must be a non-negative integer, got {level!r}")
    return int(level)


def _check_orientation(orientation):
    if isinstance(orientation, float) and orientation.is_integer():
        orientation = int(orientation)
    if not isinstance(orientation, (int, np.integer)) or not 0 <= orientation <= 4:
        raise StyleError(
            f"orientation must be 0, 1, 2, 3 (E, NE, N, NW) or 4 (all), got {orientation!r}"
        )
    return int(orientation)


# --- reading the view map's images -------------------------------------------------------------


def _viewmap_of(g=None):
    vm = g.vm if g is not None else None
    return vm if vm is not None else current_context().viewmap


def read_view_map_pixels(vm, level, x, y, orientation=4):
    """Density of the view map at integer pixels (Freestyle's steerable view map reads).

    Parameters
    ----------
    vm : ViewMap
    level : int
        Pyramid level; ``x``, ``y`` are level-0 pixels whatever the level.
    x, y : ndarray of int
        Pixel columns and rows (origin bottom left); pixels outside the image read 0.
    orientation : int
        0..3 for the directional maps (E, NE, N, NW), 4 for the complete map.

    Returns
    -------
    ndarray of float, the shape of ``x``
    """
    x = np.asarray(x, np.int64)
    y = np.asarray(y, np.int64)
    out = np.zeros(x.shape)
    inside = (x >= 0) & (x < vm.width) & (y >= 0) & (y < vm.height)
    if not inside.any():
        return out
    px, py = x[inside] + 0.5, y[inside] + 0.5
    try:
        if orientation == 4:
            out[inside] = vm.maps.density(px, py, int(level))
        else:
            out[inside] = vm.maps.directional_density(px, py, int(orientation), int(level))
    except LineworkError as exc:
        raise StyleError(f"view map density: {exc}") from None
    return out


def _pixel(v):
    """Freestyle's (int) conversion of coordinates (truncation towards zero)."""
    return np.trunc(np.asarray(v, float)).astype(np.int64)


# user maps loaded with ContextFunctions.load_map, per running context
_USER_MAPS = weakref.WeakKeyDictionary()


def load_map(file_name, map_name, num_levels=4, sigma=1.0):
    """Load a grey-level image as a Gaussian pyramid named ``map_name`` (see ``utils``)."""
    from PIL import Image, UnidentifiedImageError
    from scipy.ndimage import gaussian_filter

    levels = _check_level(num_levels)
    try:
        sigma = float(sigma)
    except (TypeError, ValueError):
        raise StyleError(f"load_map: sigma must be a number, got {sigma!r}") from None
    try:
        with Image.open(file_name) as img:
            grey = np.asarray(img.convert("L"), float) / 255.0
    except (OSError, UnidentifiedImageError) as exc:
        raise StyleError(f"load_map: cannot read image {file_name!r}: {exc}") from None
    image = np.ascontiguousarray(grey[::-1])  # row 0 at the bottom, as Freestyle's y
    if levels == 0:
        levels = int(np.ceil(np.log2(max(image.shape)))) + 1
    pyramid = [image]
    for _ in range(1, levels):
        prev = pyramid[-1]
        if min(prev.shape) <= 1:
            break
        blurred = gaussian_filter(prev, sigma, mode="reflect") if sigma > 0 else prev
        pyramid.append(np.ascontiguousarray(blurred[::2, ::2]))
    _USER_MAPS.setdefault(current_context(), {})[str(map_name)] = pyramid


def read_map_pixels(map_name, level, x, y):
    """Values of a loaded map at level-0 pixels ``x``, ``y`` read at ``level`` (0 outside)."""
    from scipy.ndimage import map_coordinates

    maps = _USER_MAPS.get(current_context(), {})
    if map_name not in maps:
        raise StyleError(f"no map named {map_name!r}: load it first with ContextFunctions.load_map")
    pyramid = maps[map_name]
    level = _check_level(level)
    if level >= len(pyramid):
        raise StyleError(f"map {map_name!r} has levels 0..{len(pyramid) - 1}, not {level}")
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    h, w = pyramid[0].shape
    inside = (x >= 0) & (x < w) & (y >= 0) & (y < h)
    out = np.zeros(np.broadcast(x, y).shape)
    if inside.any():
        xs, ys = np.broadcast_arrays(x, y)
        scale = 2.0**-level
        coords = np.stack([ys[inside] * scale, xs[inside] * scale])
        out[inside] = map_coordinates(pyramid[level], coords, order=1, mode="nearest")
    return out


# --- 0D functions: geometry ------------------------------------------------------------------


class GetXF0D(_ArrayF0D, UnaryFunction0DDouble):
    """The X 3D coordinate of the point."""

    def _values(self, g, k):
        return g.p3(k)[:, 0]


class GetYF0D(_ArrayF0D, UnaryFunction0DDouble):
    """The Y 3D coordinate of the point."""

    def _values(self, g, k):
        return g.p3(k)[:, 1]


class GetZF0D(_ArrayF0D, UnaryFunction0DDouble):
    """The Z 3D coordinate of the point."""

    def _values(self, g, k):
        return g.p3(k)[:, 2]


class GetProjectedXF0D(_ArrayF0D, UnaryFunction0DDouble):
    """The projected (2D, pixels) X coordinate of the point."""

    def _values(self, g, k):
        return g.xy(k)[:, 0]


class GetProjectedYF0D(_ArrayF0D, UnaryFunction0DDouble):
    """The projected (2D, pixels) Y coordinate of the point."""

    def _values(self, g, k):
        return g.xy(k)[:, 1]


class GetProjectedZF0D(_ArrayF0D, UnaryFunction0DDouble):
    """The projected z of the point: the camera z (minus the depth), as Freestyle gives it."""

    def _values(self, g, k):
        return g.z(k)


class GetCurvilinearAbscissaF0D(_ArrayF0D, UnaryFunction0DFloat):
    """The curvilinear abscissa (2D arc length from the start) of the point."""

    def _values(self, g, k):
        return g.abscissa()[k]


class GetParameterF0D(_ArrayF0D, UnaryFunction0DFloat):
    """The parameter u in [0, 1] of the point (arc length over the element's length)."""

    def _values(self, g, k):
        s = g.abscissa()
        total = s[-1] if len(s) else 0.0
        return s[k] / total if total > 0 else np.zeros(len(k))


class Curvature2DAngleF0D(_ArrayF0D, UnaryFunction0DDouble):
    """The 2D curvature at the point as an angle (radians, in [0, pi]): the turn between
    the segments before and after it (0 on a straight line, pi/2 at a right-angle corner).

    At an end the value of its neighbour is given; an element of fewer than three points,
    or a point whose two segments both have zero length, gives 0. A single zero-length
    segment also gives 0 (Freestyle would report pi/2 there).
    """

    def _values(self, g, k):
        n = g.n
        k = np.asarray(k, np.int64)
        if n < 3:
            return np.zeros(len(k))
        v = np.clip(k, 1, n - 2)
        p = g.xy(np.concatenate([v - 1, v, v + 1])).reshape(3, len(k), 2)
        d1 = _unit(p[1] - p[0])
        d2 = _unit(p[2] - p[1])
        ok = (np.abs(d1).sum(axis=1) > 0) & (np.abs(d2).sum(axis=1) > 0)
        cos = np.clip(np.einsum("ij,ij->i", d1, d2), -1.0, 1.0)
        return np.where(ok, np.arccos(cos), 0.0)


def _tangents(g, k, fedges=None):
    """Freestyle's per-point directions: (incoming, outgoing) segment vectors (unnormalised),
    from the FEdges where there are some, from the points otherwise.

    ``fedges`` is ``g.fedges_at(k)`` when the caller has it already (it depends only on where
    the points lie on the view map, not on where a shader has moved them)."""
    n = g.n
    k = np.asarray(k, np.int64)
    d1 = np.zeros((len(k), 2))
    d2 = np.zeros((len(k), 2))
    if n < 2:
        return d1, d2
    prev, nxt = _neighbours(n, k)
    first = k == 0
    last = k == n - 1
    pp, pk, pn = g.xy(np.concatenate([prev, k, nxt])).reshape(3, len(k), 2)
    d1[:] = np.where(first[:, None], pn - pk, pk - pp)
    interior = ~first & ~last
    d2[interior] = (pn - pk)[interior]
    vm = g.vm
    if vm is not None and vm.n_fedges:
        fe1, fe2 = g.fedges_at(k) if fedges is None else fedges
        p2 = vm.sv_point2d[:, :2]
        fv = vm.fe_vertices

        def orient(fe):
            return p2[fv[np.maximum(fe, 0), 1]] - p2[fv[np.maximum(fe, 0), 0]]

        has1 = fe1 >= 0
        d1[has1] = orient(fe1)[has1]
        d2[has1] = np.where((fe2 >= 0)[has1, None], orient(fe2)[has1], 0.0)
    return d1, d2


class Normal2DF0D(_ArrayF0D, UnaryFunction0DVec2f):
    """The unit 2D normal of the element at the point.

    As in Freestyle it is computed from the FEdges around the point (the underlying view
    map lines, not a stroke's moved vertices): the right-hand normal ``(dy, -dx)`` of each
    FEdge's own direction, summed and normalised. Points without an FEdge (a stroke made of
    free vertices) use the directions to their neighbours instead.
    """

    _box = staticmethod(_as_vector)

    def _values(self, g, k, fedges=None):
        d1, d2 = _tangents(g, k, fedges)
        n = np.stack([d1[:, 1], -d1[:, 0]], axis=1) + np.stack([d2[:, 1], -d2[:, 0]], axis=1)
        return _unit(n)


class VertexOrientation2DF0D(_ArrayF0D, UnaryFunction0DVec2f):
    """The unit 2D tangent of the element at the point (the mean of the unit directions of
    the segments before and after it)."""

    _box = staticmethod(_as_vector)

    def _values(self, g, k):
        return _orientation(g, k, g.xy)


class VertexOrientation3DF0D(_ArrayF0D, UnaryFunction0DVec3f):
    """The unit 3D tangent of the element at the point."""

    _box = staticmethod(_as_vector)

    def _values(self, g, k):
        return _orientation(g, k, g.p3)


def _orientation(g, k, points):
    k = np.asarray(k, np.int64)
    if g.n == 0:
        return np.zeros((len(k), 2))
    prev, nxt = _neighbours(g.n, k)
    a, b, c = points(prev), points(k), points(nxt)
    return _unit(_unit(b - a) + _unit(c - b))


class pyInverseCurvature2DAngleF0D(_ArrayF0D, UnaryFunction0DDouble):  # noqa: N801 - Blender's name
    """pi minus :class:`Curvature2DAngleF0D` (the angle between the two segments: pi where
    the line is straight)."""

    def _values(self, g, k):
        return np.pi - Curvature2DAngleF0D()._values(g, k)


class pyCurvilinearLengthF0D(_ArrayF0D, UnaryFunction0DDouble):  # noqa: N801 - Blender's name
    """The ``t2d`` parameter of the curve point (its position between its two SVertices;
    0 for an SVertex)."""

    def _values(self, g, k):
        return np.asarray(g.abt(k)[2], float)


# --- 0D functions: the view map around the point ---------------------------------------------


class QuantitativeInvisibilityF0D(_ArrayF0D, UnaryFunction0DUnsigned):
    """The quantitative invisibility at the point: that of the ViewEdge of the FEdge before
    it (after it at the start), which settles the ambiguity of a TVertex from the element's
    own line. 0 where the point has no FEdge."""

    _box = staticmethod(int)

    def _values(self, g, k):
        ve1, _ = g.viewedges_at(k)
        if g.vm is None:
            return np.zeros(len(k), np.int64)
        return np.where(ve1 >= 0, g.vm.ve_qi[np.maximum(ve1, 0)], 0).astype(np.int64)


class CurveNatureF0D(_ArrayF0D, UnaryFunction0DEdgeNature):
    """The nature of the element at the point: the natures of the FEdges around it, OR-ed."""

    _box = staticmethod(lambda v: Nature(int(v)))

    def _values(self, g, k):
        fe1, fe2 = g.fedges_at(k)
        if g.vm is None:
            return np.zeros(len(k), np.int64)
        nat = np.asarray(g.vm.fe_nature, np.int64)
        return np.where(fe1 >= 0, nat[np.maximum(fe1, 0)], 0) | np.where(
            fe2 >= 0, nat[np.maximum(fe2, 0)], 0
        )


class ZDiscontinuityF0D(_ArrayF0D, UnaryFunction0DDouble):
    """Distance between the point and the surface that lies behind it, normalised to [0, 1].

    Freestyle's definition, per FEdge: 0 for an FEdge that is neither a silhouette nor a
    border; 1 where the background lies behind (no occludee); otherwise the camera-space
    distance from the FEdge's midpoint to the surface seen behind it (the view map's
    ``fe_occludee_distance``, ray cast behind the midpoint) over the diagonal of the scene's
    bounding box. At a point the FEdges around it are averaged. (Blender measures from half
    the FEdge's vector instead of its midpoint, a slip this does not repeat.)
    """

    def _values(self, g, k):
        fe1, fe2 = g.fedges_at(k)
        if g.vm is None or g.vm.n_fedges == 0:
            return np.zeros(len(k))
        z = _lookup(g.vm).z_discontinuity
        v1 = np.where(fe1 >= 0, z[np.maximum(fe1, 0)], 0.0)
        v2 = z[np.maximum(fe2, 0)]
        return np.where(fe2 >= 0, 0.5 * (v1 + v2), v1)


class LocalAverageDepthF0D(_ArrayF0D, UnaryFunction0DDouble):
    """The mean view depth around the point: the depth buffer averaged in a Gaussian window
    of standard deviation ``mask_size / 2`` pixels (background excluded; a window over the
    background alone gives the camera's far distance).

    Parameters
    ----------
    mask_size : float
    """

    def __init__(self, mask_size=5.0):
        try:
            self._mask = float(mask_size)
        except (TypeError, ValueError):
            raise StyleError(f"mask_size must be a number, got {mask_size!r}") from None
        if not math.isfinite(self._mask) or self._mask < 0:
            raise StyleError(f"mask_size must be a non-negative number, got {mask_size!r}")

    def _values(self, g, k):
        vm = _viewmap_of(g)
        xy = g.xy(k)
        try:
            d = vm.maps.average_depth(xy[:, 0], xy[:, 1], self._mask / 2.0)
        except LineworkError as exc:
            raise StyleError(f"{self.name}: {exc}") from None
        return np.where(np.isfinite(d), d, vm.camera.far)


class DensityF0D(_ArrayF0D, UnaryFunction0DDouble):
    """The causal density at the point: how much of the image around it the strokes drawn
    so far cover (Gaussian-weighted mean coverage in [0, 1]; see
    :class:`linework.style.density.CausalDensity`).

    Parameters
    ----------
    sigma : float
        Standard deviation of the Gaussian window, pixels.
    """

    def __init__(self, sigma=2.0):
        try:
            self._sigma = float(sigma)
        except (TypeError, ValueError):
            raise StyleError(f"sigma must be a number, got {sigma!r}") from None
        if not math.isfinite(self._sigma) or self._sigma < 0:
            raise StyleError(f"sigma must be a non-negative number, got {sigma!r}")

    def _values(self, g, k):
        xy = g.xy(k)
        return _causal_density(xy[:, 0], xy[:, 1], self._sigma)


def _causal_density(x, y, sigma):
    ctx = current_context()
    provider = ctx.causal_density() if hasattr(ctx, "causal_density") else ctx.density
    if provider is None:
        return np.zeros(len(x))
    out = np.asarray(provider.density(x, y, sigma), float)
    if out.shape != np.shape(x):
        # a provider that answers one point at a time
        out = np.array([float(provider.density(a, b, sigma)) for a, b in zip(x, y, strict=True)])
    return out


class ReadMapPixelF0D(_ArrayF0D, UnaryFunction0DFloat):
    """The value of a map loaded with ``ContextFunctions.load_map`` at the point's pixel.

    Parameters
    ----------
    map_name : str
    level : int
    """

    def __init__(self, map_name, level):
        self._map = str(map_name)
        self._level = _check_level(level)

    def _values(self, g, k):
        xy = g.xy(k)
        return read_map_pixels(self._map, self._level, _pixel(xy[:, 0]), _pixel(xy[:, 1]))


class ReadCompleteViewMapPixelF0D(_ArrayF0D, UnaryFunction0DFloat):
    """The complete view-map density at the point's pixel, read at a pyramid level.

    Parameters
    ----------
    level : int
    """

    def __init__(self, level):
        self._level = _check_level(level)

    def _values(self, g, k):
        xy = g.xy(k)
        return read_view_map_pixels(_viewmap_of(g), self._level, _pixel(xy[:, 0]), _pixel(xy[:, 1]))


class ReadSteerableViewMapPixelF0D(_ArrayF0D, UnaryFunction0DFloat):
    """The density of one directional view map (E, NE, N, NW) at the point's pixel.

    Parameters
    ----------
    orientation : int
        0..3 (E, NE, N, NW); 4 reads the complete map.
    level : int
    """

    def __init__(self, orientation, level):
        self._orientation = _check_orientation(orientation)
        self._level = _check_level(level)

    def _values(self, g, k):
        xy = g.xy(k)
        return read_view_map_pixels(
            _viewmap_of(g), self._level, _pixel(xy[:, 0]), _pixel(xy[:, 1]), self._orientation
        )


def _gradient(g, k, level):
    """Forward differences of the complete density map at the points' pixels, (len(k), 2)."""
    vm = _viewmap_of(g)
    xy = g.xy(k)
    step = 2**level
    x, y = _pixel(xy[:, 0]), _pixel(xy[:, 1])
    p = read_view_map_pixels(vm, level, x, y)
    gx = read_view_map_pixels(vm, level, x + step, y) - p
    gy = read_view_map_pixels(vm, level, x, y + step) - p
    return np.stack([gx, gy], axis=1)


class GetViewMapGradientNormF0D(_ArrayF0D, UnaryFunction0DFloat):
    """The norm of the gradient of the complete view-map density at the point (forward
    differences ``2**level`` pixels apart).

    Parameters
    ----------
    level : int
    """

    def __init__(self, level):
        self._level = _check_level(level)

    def _values(self, g, k):
        return np.linalg.norm(_gradient(g, k, self._level), axis=1)


class pyViewMapGradientVectorF0D(_ArrayF0D, UnaryFunction0DVec2f):  # noqa: N801 - Blender's name
    """The gradient vector of the complete view-map density at the point.

    Parameters
    ----------
    level : int
    """

    _box = staticmethod(_as_vector)

    def __init__(self, level):
        self._l = _check_level(level)
        self._step = 2**self._l

    def _values(self, g, k):
        return _gradient(g, k, self._l)


class pyViewMapGradientNormF0D(_ArrayF0D, UnaryFunction0DDouble):  # noqa: N801 - Blender's name
    """The norm of :class:`pyViewMapGradientVectorF0D`.

    Parameters
    ----------
    l : int
        Pyramid level.
    """

    def __init__(self, l):  # noqa: E741 - Blender's argument name
        self._l = _check_level(l)
        self._step = 2**self._l

    def _values(self, g, k):
        return np.linalg.norm(_gradient(g, k, self._l), axis=1)


class pyDensityAnisotropyF0D(_ArrayF0D, UnaryFunction0DDouble):  # noqa: N801 - Blender's name
    """Anisotropy of the view-map density at the point: the spread of the four directional
    densities (max - min) over the complete density (0 where that is 0).

    Parameters
    ----------
    level : int
    """

    def __init__(self, level):
        self._level = _check_level(level)

    def _values(self, g, k):
        vm = _viewmap_of(g)
        xy = g.xy(k)
        x, y = _pixel(xy[:, 0]), _pixel(xy[:, 1])
        iso = read_view_map_pixels(vm, self._level, x, y)
        d = np.stack([read_view_map_pixels(vm, self._level, x, y, o) for o in range(4)])
        spread = d.max(axis=0) - d.min(axis=0)
        return np.divide(spread, iso, out=np.zeros_like(iso), where=iso != 0)


# --- 0D functions returning view-map objects --------------------------------------------------


def _point_context(self, it):
    """(geometry, ViewEdge before, ViewEdge after) of the point ``it`` points to."""
    g = _Geom.of(it, self.name)
    if it.is_end:
        raise StyleError(f"{self.name}: the iterator is at its end, there is no point there")
    ve1, ve2 = g.viewedges_at(np.array([it._k], np.int64))
    return g, int(ve1[0]), int(ve2[0])


def _material_of_fedge(vm, fe, rule):
    """The material of FEdge ``fe``: a smooth FEdge's own; for a sharp one, the left face's
    (``rule="left"``) or the one of higher line priority (``rule="priority"``)."""
    f = FEdge.make(vm, int(fe))
    if f.is_smooth:
        return f.material
    if rule == "left":
        return f.material_left
    right, left = f.material_right, f.material_left
    return right if right.priority > left.priority else left


class ShapeIdF0D(UnaryFunction0DId):
    """The Id of the shape (object) the point belongs to, from its element's FEdge."""

    def __call__(self, it):
        g, ve1, _ = _point_context(self, it)
        if ve1 < 0:
            obj = it.object
            ident = getattr(obj, "id", None)
            return Id(ident.first, 0) if isinstance(ident, Id) else Id(0, 0)
        return Id(_shape_id(g.vm, int(g.vm.ve_shape[ve1])), 0)


class GetShapeF0D(UnaryFunction0DViewShape):
    """The ViewShape the point belongs to (None where the point has no FEdge)."""

    def __call__(self, it):
        g, ve1, _ = _point_context(self, it)
        return ViewShape(g.vm, int(g.vm.ve_shape[ve1])) if ve1 >= 0 else None


class GetOccludeeF0D(UnaryFunction0DViewShape):
    """The ViewShape seen just behind the point's line (None: the background, or not a
    silhouette or border)."""

    def __call__(self, it):
        g, ve1, _ = _point_context(self, it)
        if ve1 < 0:
            return None
        s = int(g.vm.ve_occludee[ve1])
        return ViewShape(g.vm, s) if s >= 0 else None


class GetOccludersF0D(UnaryFunction0DVectorViewShape):
    """The ViewShapes in front of the point: the occluders of the ViewEdges around it."""

    def __call__(self, it):
        g, ve1, ve2 = _point_context(self, it)
        shapes = set()
        for ve in (ve1, ve2):
            if ve >= 0:
                shapes.update(int(s) for s in g.vm.occluders_of(ve))
        return [ViewShape(g.vm, s) for s in sorted(shapes)]


class MaterialF0D(UnaryFunction0DMaterial):
    """The material at the point: that of the FEdge before it (after it at the start); for
    a sharp FEdge, the face on its left, as Freestyle chooses. A default material where the
    point has no FEdge."""

    def __call__(self, it):
        g = _Geom.of(it, self.name)
        if it.is_end:
            raise StyleError(f"{self.name}: the iterator is at its end, there is no point there")
        return self._materials(g, np.array([it._k], np.int64))[0]

    @staticmethod
    def _materials(g, k):
        """The materials at points ``k`` of the geometry ``g``, a list of len(k).

        Each distinct FEdge's material is looked up once: a stroke runs over few of them.
        """
        fe1, _ = g.fedges_at(k)
        distinct, inverse = np.unique(fe1, return_inverse=True)
        table = [MaterialF0D._material_of(g.vm, f) for f in distinct.tolist()]
        return [table[i] for i in inverse.ravel().tolist()]

    @staticmethod
    def _material_of(vm, fedge):
        """The material of FEdge ``fedge`` (an int) as this function chooses it; a default
        material for -1 (no FEdge)."""
        return Material() if fedge < 0 else _material_of_fedge(vm, fedge, "left")


class CurveMaterialF0D(UnaryFunction0DMaterial):
    """The material at a curve point, for strokes: a smooth FEdge's own, else the one of the
    two faces with the higher line priority. None where no FEdge can be found."""

    def __call__(self, it):
        g = _Geom.of(it, self.name)
        if it.is_end:
            raise StyleError(f"{self.name}: the iterator is at its end, there is no point there")
        fe = getattr(it.object, "fedge", None)
        if fe is not None:
            return _material_of_fedge(fe._vm, fe._i, "priority")
        fe1, _ = g.fedges_at(np.array([it._k], np.int64))
        if fe1[0] < 0:
            return None
        return _material_of_fedge(g.vm, fe1[0], "priority")


# --- 1D functions ----------------------------------------------------------------------------


def _integrating(make0d, pointwise=False):
    """The ``__call__`` of a 1D function integrating ``make0d()`` over an element's vertices
    (``pointwise``: a 0D function whose value at a point depends on that point alone)."""

    def call(self, inter):
        return _over_vertices(make0d(), inter, self.integration_type, self.name)

    if pointwise:
        call._pointwise_function = make0d  # (for integrate_vertices_many)
    return call


def integrate_vertices_many(func1d, inters):
    """``func1d(inter)`` for many chains at once, or None where that does not apply.

    It applies to a built-in 1D function integrating a pointwise scalar 0D function over an
    element's vertices (``GetZF1D``, ``GetProjectedXF1D``, ...) and to Chains of one view
    map: their vertices are gathered together and the 0D function evaluated over all of them
    in one pass; each chain's values are then combined as :func:`integrate` combines them
    (the same numbers).

    Parameters
    ----------
    func1d : UnaryFunction1D
    inters : list of Interface1D

    Returns
    -------
    list of float, or None
    """
    from linework.style.curve import Chain
    from linework.style.pieces import curve_points

    make0d = getattr(type(func1d).__call__, "_pointwise_function", None)
    if make0d is None or not inters:
        return None
    func0d = make0d()
    if not (_is_vectorised(func0d) and isinstance(func0d, UnaryFunction0DDouble)):
        return None
    if any(type(c) is not Chain or c._vm is None for c in inters):
        return None
    vm = inters[0]._vm
    if any(c._vm is not vm for c in inters):
        return None
    kind = int(func1d.integration_type)
    a, b, t, counts = curve_points(inters)
    values = np.asarray(func0d._values(_Geom(_PointSequence(vm, a, b, t)), np.arange(len(a))),
                        float)  # fmt: skip
    out = []
    for lo, n in zip((np.cumsum(counts) - counts).tolist(), counts.tolist(), strict=True):
        out.append(float(_reduce(values[lo : lo + n], kind, False)) if n else 0.0)
    return out


class GetXF1D(UnaryFunction1DDouble):
    """The X 3D coordinate of a 1D element, integrated over its vertices."""

    __call__ = _integrating(GetXF0D, pointwise=True)


class GetYF1D(UnaryFunction1DDouble):
    """The Y 3D coordinate of a 1D element, integrated over its vertices."""

    __call__ = _integrating(GetYF0D, pointwise=True)


class GetZF1D(UnaryFunction1DDouble):
    """The Z 3D coordinate of a 1D element, integrated over its vertices."""

    __call__ = _integrating(GetZF0D, pointwise=True)


class GetProjectedXF1D(UnaryFunction1DDouble):
    """The projected X coordinate of a 1D element, integrated over its vertices."""

    __call__ = _integrating(GetProjectedXF0D, pointwise=True)


class GetProjectedYF1D(UnaryFunction1DDouble):
    """The projected Y coordinate of a 1D element, integrated over its vertices."""

    __call__ = _integrating(GetProjectedYF0D, pointwise=True)


class GetProjectedZF1D(UnaryFunction1DDouble):
    """The projected depth of a 1D element, integrated over its vertices."""

    __call__ = _integrating(GetProjectedZF0D, pointwise=True)


class Curvature2DAngleF1D(UnaryFunction1DDouble):
    """The 2D curvature (as an angle) of a 1D element, integrated over its vertices."""

    __call__ = _integrating(Curvature2DAngleF0D)


class Normal2DF1D(UnaryFunction1DVec2f):
    """The 2D normal of a 1D element: :class:`Normal2DF0D` integrated over its vertices
    (the MEAN is not renormalised, as in Freestyle)."""

    __call__ = _integrating(Normal2DF0D)


class Orientation3DF1D(UnaryFunction1DVec3f):
    """The 3D orientation of a 1D element: :class:`VertexOrientation3DF0D` integrated."""

    __call__ = _integrating(VertexOrientation3DF0D)


class ZDiscontinuityF1D(UnaryFunction1DDouble):
    """:class:`ZDiscontinuityF0D` integrated over the vertices of a 1D element."""

    __call__ = _integrating(ZDiscontinuityF0D)


class Orientation2DF1D(UnaryFunction1DVec2f):
    """The 2D orientation of a 1D element: an FEdge's own direction (B - A); otherwise
    :class:`VertexOrientation2DF0D` integrated over the element's vertices."""

    def __call__(self, inter):
        if isinstance(inter, FEdge):
            p = inter._vm.sv_point2d[inter._vm.fe_vertices[inter._i], :2]
            return Vector(p[1] - p[0])
        return _over_vertices(VertexOrientation2DF0D(), inter, self.integration_type, self.name)


class QuantitativeInvisibilityF1D(UnaryFunction1DUnsigned):
    """The QI of a 1D element: a ViewEdge's or FEdge's own; for a chain or stroke,
    :class:`QuantitativeInvisibilityF0D` integrated over its vertices."""

    def __call__(self, inter):
        if isinstance(inter, ViewEdge):
            return int(inter._vm.ve_qi[inter._i])
        if isinstance(inter, FEdge):
            return int(inter._vm.fe_qi[inter._i])
        return _over_vertices(
            QuantitativeInvisibilityF0D(), inter, self.integration_type, self.name
        )


class CurveNatureF1D(UnaryFunction1DEdgeNature):
    """The nature of a 1D element: a ViewEdge's own; for any other element, every nature
    met along it (the natures at its vertices, OR-ed)."""

    def __call__(self, inter):
        if isinstance(inter, ViewEdge):
            return Nature(int(inter._vm.ve_nature[inter._i]))
        begin, _ = _vertices(inter, self.name)
        g = _Geom(begin._seq)
        if g.n == 0:
            return Nature(0)
        nat = CurveNatureF0D()._values(g, np.arange(g.n))
        return Nature(int(np.bitwise_or.reduce(nat.astype(np.int64))))


def _element_viewedges(inter, who):
    """(view map, ViewEdges before and after each vertex of ``inter``), -1 for none."""
    begin, _ = _vertices(inter, who)
    g = _Geom(begin._seq)
    if g.n == 0 or g.vm is None:
        empty = np.zeros(0, np.int64)
        return g.vm, empty, empty
    ve1, ve2 = g.viewedges_at(np.arange(g.n))
    return g.vm, ve1, ve2


class GetShapeF1D(UnaryFunction1DVectorViewShape):
    """The ViewShapes a 1D element lies on (a ViewEdge's own shape)."""

    def __call__(self, inter):
        if isinstance(inter, ViewEdge):
            return [inter.viewshape]
        vm, ve, _ = _element_viewedges(inter, self.name)
        ve = ve[ve >= 0]
        if vm is None or len(ve) == 0:
            return []
        return [ViewShape(vm, int(s)) for s in np.unique(vm.ve_shape[ve])]


class GetOccludersF1D(UnaryFunction1DVectorViewShape):
    """The ViewShapes in front of a 1D element (union over its vertices)."""

    def __call__(self, inter):
        if isinstance(inter, ViewEdge):
            vm, shapes = inter._vm, np.unique(inter._vm.occluders_of(inter._i))
            return [ViewShape(vm, int(s)) for s in shapes]
        vm, ve1, ve2 = _element_viewedges(inter, self.name)
        if vm is None:
            return []
        edges = np.unique(np.concatenate([ve1, ve2]))
        shapes = set()
        for e in edges[edges >= 0].tolist():
            shapes.update(int(s) for s in vm.occluders_of(e))
        return [ViewShape(vm, s) for s in sorted(shapes)]


class GetOccludeeF1D(UnaryFunction1DVectorViewShape):
    """The ViewShapes seen just behind a 1D element (the background is left out)."""

    def __call__(self, inter):
        if isinstance(inter, ViewEdge):
            s = int(inter._vm.ve_occludee[inter._i])
            return [ViewShape(inter._vm, s)] if s >= 0 else []
        vm, ve, _ = _element_viewedges(inter, self.name)
        ve = ve[ve >= 0]
        if vm is None or len(ve) == 0:
            return []
        occ = np.unique(vm.ve_occludee[ve])
        return [ViewShape(vm, int(s)) for s in occ[occ >= 0]]


class LocalDepthVarianceF0D(_ArrayF0D, UnaryFunction0DDouble):
    """The variance of the view depth around the point (linework's addition, §2.6): the
    depth buffer's variance in a Gaussian window of standard deviation ``mask_size / 2``
    pixels, background excluded. Large where surfaces at different depths meet.

    Parameters
    ----------
    mask_size : float
    """

    def __init__(self, mask_size=5.0):
        self._mask = LocalAverageDepthF0D(mask_size)._mask

    def _values(self, g, k):
        vm = _viewmap_of(g)
        xy = g.xy(k)
        try:
            return vm.maps.depth_variance(xy[:, 0], xy[:, 1], self._mask / 2.0)
        except LineworkError as exc:
            raise StyleError(f"{self.name}: {exc}") from None


class LocalDepthVarianceF1D(UnaryFunction1DDouble):
    """:class:`LocalDepthVarianceF0D` integrated over the vertices.

    Parameters
    ----------
    sigma : float
    integration_type : IntegrationType
    """

    def __init__(self, sigma, integration_type=IntegrationType.MEAN):
        super().__init__(integration_type)
        self._func = LocalDepthVarianceF0D(sigma)

    def __call__(self, inter):
        return _over_vertices(self._func, inter, self.integration_type, self.name)


class ObjectImportanceF0D(UnaryFunction0DDouble):
    """The importance the scene file gives the point's object (linework's addition: the
    paper's §2.1 keeps style apart from content, and this is content's say; 1 by default)."""

    def __call__(self, it):
        g, ve1, _ = _point_context(self, it)
        if ve1 < 0 or g.vm is None:
            return 1.0
        return float(g.vm.scene.objects[int(g.vm.ve_shape[ve1])].importance)


class ObjectImportanceF1D(UnaryFunction1DDouble):
    """:class:`ObjectImportanceF0D` integrated over the vertices (MEAN: a line between two
    objects takes the mean of their importances)."""

    def __call__(self, inter):
        return _over_vertices(ObjectImportanceF0D(), inter, self.integration_type, self.name)


class LocalAverageDepthF1D(UnaryFunction1DDouble):
    """:class:`LocalAverageDepthF0D` (window ``sigma``) integrated over the vertices.

    Parameters
    ----------
    sigma : float
    integration_type : IntegrationType
    """

    def __init__(self, sigma, integration_type=IntegrationType.MEAN):
        super().__init__(integration_type)
        self._func = LocalAverageDepthF0D(sigma)

    def __call__(self, inter):
        return _over_vertices(self._func, inter, self.integration_type, self.name)


class DensityF1D(UnaryFunction1DDouble):
    """The causal density along a 1D element: :class:`DensityF0D` at points sampled every
    ``sampling`` pixels, integrated.

    Parameters
    ----------
    sigma : float
    integration_type : IntegrationType
    sampling : float
    """

    def __init__(self, sigma=2.0, integration_type=IntegrationType.MEAN, sampling=2.0):
        super().__init__(integration_type)
        self._func = DensityF0D(sigma)
        self._sampling = _check_sampling(sampling)

    def __call__(self, inter):
        return _over_points(self._func, inter, self._sampling, self.integration_type, self.name)


class GetCompleteViewMapDensityF1D(UnaryFunction1DDouble):
    """The complete view-map density along a 1D element (:class:`ReadCompleteViewMapPixelF0D`
    at sampled points, integrated).

    Parameters
    ----------
    level : int
    integration_type : IntegrationType
    sampling : float
    """

    def __init__(self, level, integration_type=IntegrationType.MEAN, sampling=2.0):
        super().__init__(integration_type)
        self._func = ReadCompleteViewMapPixelF0D(level)
        self._sampling = _check_sampling(sampling)

    def __call__(self, inter):
        return _over_points(self._func, inter, self._sampling, self.integration_type, self.name)

    def _viewedge_values(self, vm, idx):
        """The function on ViewEdges ``idx`` at once, ndarray of shape (len(idx),)."""
        return _integrate_viewedges(self._func, vm, idx, self.integration_type)


class GetDirectionalViewMapDensityF1D(UnaryFunction1DDouble):
    """The density of one directional view map along a 1D element.

    Parameters
    ----------
    orientation : int
        0..3 (E, NE, N, NW).
    level : int
    integration_type : IntegrationType
    sampling : float
    """

    def __init__(self, orientation, level, integration_type=IntegrationType.MEAN, sampling=2.0):
        super().__init__(integration_type)
        self._func = ReadSteerableViewMapPixelF0D(orientation, level)
        self._sampling = _check_sampling(sampling)

    def __call__(self, inter):
        return _over_points(self._func, inter, self._sampling, self.integration_type, self.name)

    def _viewedge_values(self, vm, idx):
        """The function on ViewEdges ``idx`` at once, ndarray of shape (len(idx),)."""
        return _integrate_viewedges(self._func, vm, idx, self.integration_type)


class GetViewMapGradientNormF1D(UnaryFunction1DDouble):
    """:class:`GetViewMapGradientNormF0D` at sampled points, integrated.

    Parameters
    ----------
    level : int
    integration_type : IntegrationType
    sampling : float
    """

    def __init__(self, level, integration_type=IntegrationType.MEAN, sampling=2.0):
        super().__init__(integration_type)
        self._func = GetViewMapGradientNormF0D(level)
        self._sampling = _check_sampling(sampling)

    def __call__(self, inter):
        return _over_points(self._func, inter, self._sampling, self.integration_type, self.name)


class GetSteerableViewMapDensityF1D(UnaryFunction1DDouble):
    """The view-map density along a 1D element, each segment read in the directional map of
    its own orientation (that of its FEdge, or of the segment where there is none), at the
    segment's midpoint; the values are integrated (0 for fewer than two points).

    Parameters
    ----------
    level : int
    integration_type : IntegrationType
    sampling : float
    """

    def __init__(self, level, integration_type=IntegrationType.MEAN, sampling=2.0):
        super().__init__(integration_type)
        self._level = _check_level(level)
        self._sampling = _check_sampling(sampling)

    def __call__(self, inter):
        from linework.viewmap.maps import steerable_weights

        begin, _ = _points(inter, self._sampling, self.name)
        g = _Geom(begin._seq)
        if g.n < 2:
            return 0.0
        j = np.arange(g.n - 1)
        xy = g.xy(np.arange(g.n))
        d = xy[1:] - xy[:-1]
        vm = _viewmap_of(g)
        fe = g.segment_fedges(j)
        has = fe >= 0
        if has.any():
            p2 = vm.sv_point2d[:, :2]
            fv = vm.fe_vertices[fe[has]]
            d[has] = p2[fv[:, 1]] - p2[fv[:, 0]]
        orientation = np.argmax(steerable_weights(np.arctan2(d[:, 1], d[:, 0])), axis=1)
        mid = 0.5 * (xy[1:] + xy[:-1])
        x, y = _pixel(mid[:, 0]), _pixel(mid[:, 1])
        values = np.zeros(len(j))
        for o in range(4):
            sel = orientation == o
            if sel.any():
                values[sel] = read_view_map_pixels(vm, self._level, x[sel], y[sel], o)
        return float(_reduce(values, int(self.integration_type), False))


class TimeStampF1D(UnaryFunction1DVoid):
    """Sets the element's time stamp to the current one (for a ViewEdge: its stamp in the
    view map, which linework shares with chaining)."""

    def __call__(self, inter):
        ts = current_context().time_stamp
        if isinstance(inter, ViewEdge):
            inter._vm.ve_time_stamp[inter._i] = ts
        elif hasattr(inter, "_time_stamp"):
            inter._time_stamp = ts


class ChainingTimeStampF1D(UnaryFunction1DVoid):
    """Sets a ViewEdge's chaining time stamp to the current time stamp (marks it chained in
    this operation); other elements are left alone."""

    def __call__(self, inter):
        if isinstance(inter, ViewEdge):
            inter.chaining_time_stamp = current_context().time_stamp


class IncrementChainingTimeStampF1D(UnaryFunction1DVoid):
    """Adds one to a ViewEdge's chaining time stamp; other elements are left alone."""

    def __call__(self, inter):
        if isinstance(inter, ViewEdge):
            inter.chaining_time_stamp = inter.chaining_time_stamp + 1


class pyGetInverseProjectedZF1D(UnaryFunction1DDouble):  # noqa: N801 - Blender's name
    """1 minus the element's projected depth (:class:`GetProjectedZF1D`)."""

    def __call__(self, inter):
        return 1.0 - GetProjectedZF1D(self.integration_type)(inter)


class pyGetSquareInverseProjectedZF1D(UnaryFunction1DDouble):  # noqa: N801 - Blender's name
    """1 minus the square of the element's projected depth."""

    def __call__(self, inter):
        z = GetProjectedZF1D(self.integration_type)(inter)
        return 1.0 - z * z


class pyDensityAnisotropyF1D(UnaryFunction1DDouble):  # noqa: N801 - Blender's name
    """:class:`pyDensityAnisotropyF0D` at sampled points, integrated.

    Parameters
    ----------
    level : int
    integrationType : IntegrationType
    sampling : float
    """

    def __init__(self, level, integrationType=IntegrationType.MEAN, sampling=2.0):  # noqa: N803
        super().__init__(integrationType)
        self._func = pyDensityAnisotropyF0D(level)
        self._sampling = _check_sampling(sampling)

    def __call__(self, inter):
        return _over_points(self._func, inter, self._sampling, self.integration_type, self.name)


class pyViewMapGradientNormF1D(UnaryFunction1DDouble):  # noqa: N801 - Blender's name
    """:class:`pyViewMapGradientNormF0D` at sampled points, integrated.

    Parameters
    ----------
    l : int
        Pyramid level.
    integrationType : IntegrationType
    sampling : float
    """

    def __init__(self, l, integrationType=IntegrationType.MEAN, sampling=2.0):  # noqa: E741, N803
        super().__init__(integrationType)
        self._func = pyViewMapGradientNormF0D(l)
        self._sampling = _check_sampling(sampling)

    def __call__(self, inter):
        return _over_points(self._func, inter, self._sampling, self.integration_type, self.name)


__all__ = [
    "ChainingTimeStampF1D", "Curvature2DAngleF0D", "Curvature2DAngleF1D", "CurveMaterialF0D",
    "CurveNatureF0D", "CurveNatureF1D", "CurvePoint", "DensityF0D", "DensityF1D",
    "GetCompleteViewMapDensityF1D", "GetCurvilinearAbscissaF0D",
    "GetDirectionalViewMapDensityF1D", "GetOccludeeF0D", "GetOccludeeF1D", "GetOccludersF0D",
    "GetOccludersF1D", "GetParameterF0D", "GetProjectedXF0D", "GetProjectedXF1D",
    "GetProjectedYF0D", "GetProjectedYF1D", "GetProjectedZF0D", "GetProjectedZF1D",
    "GetShapeF0D", "GetShapeF1D", "GetSteerableViewMapDensityF1D", "GetViewMapGradientNormF0D",
    "GetViewMapGradientNormF1D", "GetXF0D", "GetXF1D", "GetYF0D", "GetYF1D", "GetZF0D",
    "GetZF1D", "IncrementChainingTimeStampF1D", "IntegrationType", "LocalAverageDepthF0D",
    "LocalAverageDepthF1D",
    "LocalDepthVarianceF0D",
    "LocalDepthVarianceF1D",
    "ObjectImportanceF0D",
    "ObjectImportanceF1D", "MaterialF0D", "Nature", "Normal2DF0D", "Normal2DF1D",
    "Orientation2DF1D", "Orientation3DF1D", "QuantitativeInvisibilityF0D",
    "QuantitativeInvisibilityF1D", "ReadCompleteViewMapPixelF0D", "ReadMapPixelF0D",
    "ReadSteerableViewMapPixelF0D", "ShapeIdF0D", "TimeStampF1D", "UnaryFunction0DDouble",
    "UnaryFunction0DMaterial", "UnaryFunction0DVec2f", "UnaryFunction1DDouble", "Vector",
    "VertexOrientation2DF0D", "VertexOrientation3DF0D", "ZDiscontinuityF0D",
    "ZDiscontinuityF1D", "integrate", "pyCurvilinearLengthF0D", "pyDensityAnisotropyF0D",
    "pyDensityAnisotropyF1D", "pyGetInverseProjectedZF1D", "pyGetSquareInverseProjectedZF1D",
    "pyInverseCurvature2DAngleF0D", "pyViewMapGradientNormF0D", "pyViewMapGradientNormF1D",
    "pyViewMapGradientVectorF0D",
]  # fmt: skip
