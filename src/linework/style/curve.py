"""Curves made of view-map points: CurvePoint, Chain, and the Stroke with its attributes.

A :class:`Chain` is a list of oriented ViewEdges; it samples its points on demand at any rate
and stores none. A :class:`Stroke` stores its samples in arrays (2D positions, the SVertices
each sample lies between, thickness, colour, alpha, visibility and named extra attributes);
:class:`StrokeVertex` objects are stable views onto one sample, which survive insertions and
removals of other samples.
"""

from __future__ import annotations

import itertools

import numpy as np

from linework.style.elements import (
    FEdge,
    Id,
    Interface0D,
    Interface1D,
    Nature,
    SVertex,
    ViewEdge,
    graph,
)
from linework.style.vector import Vector, as_array
from linework.viewmap import nature as N

# --- CurvePoint --------------------------------------------------------------------------


def _interp3d(vm, a, b, t):
    """3D point at 2D parameter ``t`` between SVertices ``a`` and ``b`` (perspective-correct)."""
    pa, pb = vm.sv_point3d[a], vm.sv_point3d[b]
    cam = vm.camera
    if cam.is_orthographic or t in (0.0, 1.0):
        s = t
    else:
        da, db = cam.depth(np.stack([pa, pb]))
        den = (1.0 - t) * db + t * da
        s = t * da / den if den > 0 else t
    return pa + s * (pb - pa)


class CurvePoint(Interface0D):
    """A point of a curve, between two SVertices at a 2D parameter ``t2d``."""

    def __init__(self, *args):
        self._vm = None
        self._a = self._b = -1
        self._t = 0.0
        if len(args) == 1 and isinstance(args[0], CurvePoint):
            o = args[0]
            self._vm, self._a, self._b, self._t = o._vm, o._a, o._b, o._t
        elif len(args) == 3 and isinstance(args[0], SVertex):
            self._vm, self._a, self._b, self._t = (
                args[0]._vm,
                args[0]._i,
                args[1]._i,
                float(args[2]),
            )
        elif len(args) == 3 and isinstance(args[0], CurvePoint):
            # between two curve points, as Freestyle interpolates
            p, q, t = args
            self._vm = p._vm
            self._a, self._b = (p._a, q._a if q._t == 0.0 else q._b)
            self._t = float(t)
        elif args:
            raise TypeError("CurvePoint() takes a CurvePoint, or (SVertex, SVertex, t2d)")

    @classmethod
    def _make(cls, vm, a, b, t):
        out = cls.__new__(cls)
        out._vm, out._a, out._b, out._t = vm, int(a), int(b), float(t)
        return out

    def _p2(self):
        vm = self._vm
        pa = vm.sv_point2d[self._a]
        if self._t == 0.0 or self._b < 0:
            return pa
        return pa + self._t * (vm.sv_point2d[self._b] - pa)

    def __repr__(self):
        return f"CurvePoint({self._a}, {self._b}, {self._t:.3f})"

    @property
    def first_svertex(self):
        return SVertex(self._vm, self._a) if self._a >= 0 else None

    @first_svertex.setter
    def first_svertex(self, sv):
        self._vm, self._a = sv._vm, sv._i

    @property
    def second_svertex(self):
        return SVertex(self._vm, self._b) if self._b >= 0 else None

    @second_svertex.setter
    def second_svertex(self, sv):
        self._vm, self._b = sv._vm, sv._i

    @property
    def t2d(self):
        return self._t

    @t2d.setter
    def t2d(self, value):
        self._t = float(value)

    @property
    def point_3d(self):
        """The point in camera coordinates, as Freestyle gives it."""
        vm = self._vm
        if self._t == 0.0 or self._b < 0:
            return Vector(vm.sv_point_camera[self._a])
        return Vector(vm.camera.to_camera(_interp3d(vm, self._a, self._b, self._t)[None])[0])

    @property
    def id(self):
        if self._vm is None or self._a < 0:  # a free stroke vertex has no view-map id
            return Id(0, 0)
        return SVertex(self._vm, self._a if self._t < 1.0 or self._b < 0 else self._b).id

    @property
    def nature(self):
        if self._vm is None or self._a < 0:  # a free stroke vertex lies on no view-map point
            return Nature(N.POINT)
        if self._t == 0.0 or self._b < 0:
            return SVertex(self._vm, self._a).nature
        if self._t == 1.0:
            return SVertex(self._vm, self._b).nature
        return Nature(N.POINT)

    @property
    def fedge(self):
        if self._b < 0:
            return None
        fe = graph(self._vm).fedge_between(self._a, self._b)
        return FEdge.make(self._vm, fe) if fe is not None else None

    def _svertex_ids(self):
        return [i for i in (self._a, self._b) if i >= 0]


# --- curves and chains ---------------------------------------------------------------------


class _PointSequence:
    """The points of a curve as (a, b, t) triples, with their curvilinear abscissa."""

    def __init__(self, vm, a, b, t, factory=CurvePoint._make):
        self.vm = vm
        self.a = np.asarray(a, np.int64)
        self.b = np.asarray(b, np.int64)
        self.t = np.asarray(t, np.float64)
        self.factory = factory
        self._abscissa = None

    def __len__(self):
        return len(self.a)

    def item(self, k):
        return self.factory(self.vm, self.a[k], self.b[k], self.t[k])

    def items(self):
        return [self.item(k) for k in range(len(self))]

    def points2d(self):
        vm = self.vm
        pa = vm.sv_point2d[self.a, :2]
        pb = vm.sv_point2d[np.maximum(self.b, 0), :2]
        return pa + self.t[:, None] * (pb - pa)

    @property
    def abscissa(self):
        if self._abscissa is None:
            p = self.points2d()
            self._abscissa = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))]
        return self._abscissa


def _cumulative_length(p):
    """Arc length at each vertex of a polyline (N, 2), shape (N,)."""
    if len(p) == 0:
        return np.zeros(0)
    out = np.empty(len(p))
    out[0] = 0.0
    np.cumsum(np.sqrt(((p[1:] - p[:-1]) ** 2).sum(axis=1)), out=out[1:])
    return out


def _vertices_as_points(vm, svs):
    """CurvePoint triples for a run of SVertices: each lies at t = 0 towards the next."""
    svs = np.asarray(svs, np.int64)
    n = len(svs)
    if n >= 2:
        # the last point sits at t = 1 on the last segment, so it knows its FEdge
        a = svs.copy()
        a[-1] = svs[-2]
        b = np.empty_like(svs)
        b[:-1] = svs[1:]
        b[-1] = svs[-1]
        t = np.zeros(n)
        t[-1] = 1.0
        return a, b, t
    return svs, np.full(n, -1, np.int64), np.zeros(n)


def _sample(vm, a, b, t, abscissa, step):
    """Points every ``step`` along the curve, plus its own vertices."""
    if step <= 0 or len(a) < 2:
        return a, b, t
    total = abscissa[-1]
    extra = np.arange(step, total, step)
    s = np.union1d(abscissa, extra)
    seg = np.clip(np.searchsorted(abscissa, s, side="right") - 1, 0, len(a) - 2)
    out_a, out_b, out_t, end_t = _samples_on_segments(a, b, t, abscissa, s, seg)
    # the very last sample is the curve's end point
    out_t[-1] = end_t[-1]
    return out_a, out_b, out_t


def _samples_on_segments(a, b, t, abscissa, s, seg):
    """The (a, b, t) of samples at abscissae ``s`` on segments ``seg`` -> ``seg + 1``.

    Elementwise, so many curves' samples can be placed at once (``seg`` indexes the
    concatenated points, never across two curves). Also returns, per sample, the parameter
    its segment's far end has on the sample's FEdge (a curve's last sample takes it).

    Parameters
    ----------
    a, b, t : ndarray of shape (n,)
        The curve points.
    abscissa : ndarray of shape (n,)
    s : ndarray of shape (m,)
        Abscissae of the samples.
    seg : ndarray of shape (m,)
        The segment of each sample: ``abscissa[seg] <= s``, ``seg + 1`` on the same curve.

    Returns
    -------
    out_a, out_b, out_t, end_t : ndarrays of shape (m,)
    """
    seg_len = abscissa[seg + 1] - abscissa[seg]
    local = np.divide(s - abscissa[seg], seg_len, out=np.zeros_like(s), where=seg_len > 0)
    # express each sample on the FEdge (A, B) its segment lies on. A point strictly inside an
    # FEdge (0 < t < 1) names it; a point at an SVertex (t = 0 at a, t = 1 at b) does not,
    # so the segment's other end does, or both ends are SVertices. (Curves that were sampled
    # or split before have such inner points: they must not snap to an SVertex.)
    ak, bk, tk = a[seg], b[seg], t[seg]
    an, bn, tn = a[seg + 1], b[seg + 1], t[seg + 1]
    v0 = np.where(tk >= 1.0, bk, ak)
    v1 = np.where(tn >= 1.0, bn, an)
    in0 = (tk > 0.0) & (tk < 1.0)
    in1 = (tn > 0.0) & (tn < 1.0)
    out_a = np.where(in0, ak, np.where(in1, an, v0))
    out_b = np.where(in0, bk, np.where(in1, bn, v1))
    # an end at another SVertex than A or B sits where A (start) or B (end) is: sampling
    # merged the points of a zero-length FEdge there
    s0 = np.where(in0, tk, np.where((v0 == out_b) & (v0 != out_a), 1.0, 0.0))
    same = (an == out_a) & (bn == out_b)
    s1 = np.where(in1 & same, tn, np.where((v1 == out_a) & (v1 != out_b), 0.0, 1.0))
    out_t = s0 + local * (s1 - s0)
    return out_a, out_b, out_t, s1


class Curve(Interface1D):
    """A polyline of points; base of :class:`Chain`."""

    def __init__(self, *args):
        self._vm = None
        self._a, self._b, self._t = [], [], []
        self._id = Id(0, 0)
        self._nature = 0
        self._time_stamp = 0
        if args and isinstance(args[0], Curve):
            o = args[0]
            self._vm, self._a, self._b, self._t = o._vm, list(o._a), list(o._b), list(o._t)
            self._id, self._nature = Id(o._id), o._nature
        elif args and isinstance(args[0], Id):
            self._id = Id(args[0])

    def _sequence(self):
        return self._cached(None, self._build_sequence)

    def _build_sequence(self):
        return _PointSequence(self._vm, self._a, self._b, self._t)

    def _cached(self, key, build):
        """``build()``, kept until the curve changes.

        Curves only ever grow (vertices and ViewEdges are pushed, never removed in place), so
        the lengths of the point and SVertex lists tell whether a cached sequence is stale.
        Predicates, functions and sorts ask for the same sequences many times over.
        """
        stamp = (len(self._a), len(getattr(self, "_svs", ())), id(self._vm))
        cache = self.__dict__.get("_seq_cache")
        if cache is None or cache[0] != stamp:
            cache = (stamp, {})
            self.__dict__["_seq_cache"] = cache
        out = cache[1].get(key)
        if out is None:
            out = cache[1][key] = build()
        return out

    def _keep_sequence(self, seq):
        """Take ``seq`` as the curve's point sequence until the curve changes (it must be what
        ``_build_sequence`` would make: a maker of curves that has the arrays already)."""
        self._cached(None, lambda: seq)

    def _vertex_sequence(self):
        return self._sequence()

    def _point_sequence(self, t):
        seq = self._sequence()
        if t <= 0 or len(seq) < 2:
            return seq

        def build():
            a, b, tt = _sample(self._vm, seq.a, seq.b, seq.t, seq.abscissa, t)
            return _PointSequence(self._vm, a, b, tt)

        return self._cached(float(t), build)

    def _has_sequence(self, key=None):
        """Whether the sequence of ``key`` (None: the points; a float: the points sampled
        that often) is made already and still current."""
        cache = self.__dict__.get("_seq_cache")
        stamp = (len(self._a), len(getattr(self, "_svs", ())), id(self._vm))
        return cache is not None and cache[0] == stamp and key in cache[1]

    def _has_point_sequence(self, t):
        """Whether the points sampled every ``t`` are made already (and still current)."""
        return self._has_sequence(float(t))

    def _keep_point_sequence(self, t, seq):
        """Take ``seq`` as the points sampled every ``t`` (it must be what
        ``_point_sequence(t)`` would make: a maker of many curves' samples at once)."""
        self._cached(float(t), lambda: seq)

    @property
    def id(self):
        return self._id

    @id.setter
    def id(self, value):
        self._id = Id(value)

    @property
    def nature(self):
        return Nature(self._nature)

    @property
    def time_stamp(self):
        return self._time_stamp

    @property
    def length_2d(self):
        seq = self._sequence()
        return float(seq.abscissa[-1]) if len(seq) else 0.0

    @property
    def is_empty(self):
        return len(self._a) == 0

    @property
    def segments_size(self):
        return max(len(self._a) - 1, 0)

    def __len__(self):
        return len(self._a)

    def push_vertex_back(self, vertex):
        self._push(vertex, back=True)

    def push_vertex_front(self, vertex):
        self._push(vertex, back=False)

    def _push(self, vertex, back):
        if isinstance(vertex, SVertex):
            self._vm = vertex._vm
            a, b, t = vertex._i, -1, 0.0
        else:
            self._vm = vertex._vm
            a, b, t = vertex._a, vertex._b, vertex._t
        if back:
            self._a.append(a), self._b.append(b), self._t.append(t)
        else:
            self._a.insert(0, a), self._b.insert(0, b), self._t.insert(0, t)


class Chain(Curve):
    """A chain of oriented ViewEdges (the result of chaining)."""

    def __init__(self, *args):
        super().__init__(*args)
        self._edges = []  # (viewedge index, along its own direction)
        self._svs = []
        if args and isinstance(args[0], Chain):
            self._edges = list(args[0]._edges)
            self._svs = list(args[0]._svs)

    def _build_sequence(self):
        if self._svs and not self._a:
            return _PointSequence(self._vm, *_vertices_as_points(self._vm, self._svs))
        return super()._build_sequence()

    def __len__(self):
        return len(self._svs) if self._svs and not self._a else super().__len__()

    @property
    def is_empty(self):
        return len(self) == 0

    @property
    def segments_size(self):
        return max(len(self) - 1, 0)

    @classmethod
    def _from_edges(cls, vm, edges, start=None):
        """A chain of ``(viewedge index, orientation)`` pairs, built from the view map's
        polyline arrays at once."""
        out = cls()
        out._vm = vm
        if not edges:
            return out
        svs_all = vm.__dict__.get("_polyline_list")
        if svs_all is None:
            svs_all = vm.polyline_svertices.tolist()
            vm.__dict__["_polyline_list"] = svs_all
        off = vm.__dict__.get("_polyline_offsets_list")
        natures = vm.__dict__.get("_ve_nature_list")
        if off is None:
            off = vm.__dict__["_polyline_offsets_list"] = vm.polyline_offsets.tolist()
            natures = vm.__dict__["_ve_nature_list"] = [int(n) for n in vm.ve_nature.tolist()]
        svs = []
        nature = 0
        for e, o in edges:
            run = svs_all[off[e] : off[e + 1]]
            if not o:
                run = run[::-1]
            if svs and run and _same_point(vm, svs[-1], run[0]):
                run = run[1:]
            svs.extend(run)
            nature |= natures[e]
        out._svs = svs
        out._edges = [(int(e), bool(o)) for e, o in edges]
        out._nature = nature
        from linework.style.elements import ViewEdge as _VE

        out._id = Id(_VE(vm, edges[0][0] if start is None else start).id)
        return out

    @classmethod
    def _bare(cls, vm, ident=None):
        """An empty chain of ``vm`` with Id ``ident`` (default Id(0, 0)), made without
        ``__init__``'s argument forms (chaining makes thousands)."""
        c = cls.__new__(cls)
        c._vm = vm
        c._a, c._b, c._t = [], [], []
        c._id = ident if ident is not None else Id(0, 0)
        c._nature = 0
        c._time_stamp = 0
        c._edges = []
        c._svs = []
        return c

    @classmethod
    def _many_from_edges(cls, vm, lists):
        """Chains from many ``(start edge, [(viewedge index, orientation), ...], pushed
        front)`` triples at once, as a chaining walk builds them: the start edge pushed, then
        the edges after it pushed back one by one, then the ``pushed front`` first edges
        (the backward walk) pushed to the front; the SVertex runs gathered by numpy.

        Where two runs meet at one 2D point (at a TVertex, the front and back SVertices) the
        run already in the chain keeps its SVertex, as ``push_viewedge_back`` and
        ``push_viewedge_front`` do. The edge lists are taken over as the chains' ``_edges``
        (pairs of Python int and bool).
        """
        if not lists:
            return []
        counts = np.array([len(edges) for _, edges, _ in lists], np.int64)
        flat = list(itertools.chain.from_iterable(edges for _, edges, _ in lists))
        if not flat:
            return [cls._from_edges(vm, edges, start) for start, edges, _ in lists]
        pairs = np.fromiter(itertools.chain.from_iterable(flat), np.int64, 2 * len(flat))
        pairs = pairs.reshape(-1, 2)
        e, forward = pairs[:, 0], pairs[:, 1].astype(bool)
        off = vm.polyline_offsets
        first, last = off[e], off[e + 1] - 1
        run_start = np.where(forward, first, last)  # each run's first SVertex position
        run_end = np.where(forward, last, first)
        sv_all = vm.polyline_svertices
        chain_of = np.repeat(np.arange(len(lists)), counts)
        pos = np.arange(len(e)) - np.repeat(np.cumsum(counts) - counts, counts)
        pushed_front = np.array([front for _, _, front in lists], np.int64)[chain_of]
        # where a run meets the one before it in the same chain at one junction (the same
        # SVertex or the same 2D point), one of the two SVertices goes: the later run's
        # first after the start edge, the earlier run's last up to it
        head, tail = sv_all[run_start], sv_all[run_end]
        p = vm.sv_point2d
        cont = chain_of[1:] == chain_of[:-1]
        same = (head[1:] == tail[:-1]) | (
            (p[head[1:], 0] == p[tail[:-1], 0]) & (p[head[1:], 1] == p[tail[:-1], 1])
        )
        meet = cont & same
        before_start = pos[1:] <= pushed_front[1:]
        skip_first = np.zeros(len(e), bool)
        skip_last = np.zeros(len(e), bool)
        skip_first[1:] = meet & ~before_start
        skip_last[:-1] = meet & before_start
        skip = skip_first
        step = np.where(forward, 1, -1)
        length = off[e + 1] - off[e] - skip - skip_last
        begin = run_start + step * skip
        # positions into the polylines, run by run: begin + step * (0 .. length - 1)
        total = int(length.sum())
        run_of = np.repeat(np.arange(len(e)), length)
        within = np.arange(total) - np.repeat(np.cumsum(length) - length, length)
        svs = sv_all[begin[run_of] + step[run_of] * within].tolist()
        sv_counts = np.bincount(chain_of, weights=length, minlength=len(lists)).astype(np.int64)
        sv_ends = np.cumsum(sv_counts).tolist()
        natures = np.zeros(len(lists), np.int64)
        np.bitwise_or.at(natures, chain_of, vm.ve_nature[e].astype(np.int64))
        natures = natures.tolist()
        ids = vm.ve_id_keys
        out = []
        lo = 0
        for k, (start, edges, _) in enumerate(lists):
            ident = None
            if edges:
                s = edges[0][0] if start is None else start
                ident = Id(*ids[s]) if ids is not None else Id(ViewEdge(vm, s).id)
            c = cls._bare(vm, ident)
            hi = sv_ends[k]
            c._svs = svs[lo:hi]
            lo = hi
            c._edges = edges
            c._nature = natures[k]
            out.append(c)
        return out

    def push_viewedge_back(self, viewedge, orientation=True):
        self._add(viewedge, orientation, back=True)

    def push_viewedge_front(self, viewedge, orientation=True):
        self._add(viewedge, orientation, back=False)

    def _add(self, viewedge, orientation, back):
        vm = viewedge._vm
        if self._vm is None:
            self._vm = vm
            self._id = Id(viewedge.id)
        svs = vm.viewedge_svertices(viewedge._i).tolist()
        if not orientation:
            svs.reverse()
        self._nature |= int(vm.ve_nature[viewedge._i])
        if back:
            if self._svs and svs and _same_point(vm, self._svs[-1], svs[0]):
                svs = svs[1:]
            self._svs.extend(svs)
            self._edges.append((viewedge._i, bool(orientation)))
        else:
            if self._svs and svs and _same_point(vm, svs[-1], self._svs[0]):
                svs = svs[:-1]
            self._svs[:0] = svs
            self._edges.insert(0, (viewedge._i, bool(orientation)))

    @property
    def viewedges(self):
        """The chain's ViewEdges with their orientations, in order."""
        return [(ViewEdge(self._vm, i), o) for i, o in self._edges]


def _same_point(vm, a, b):
    """Two SVertices that are one junction: the same, or a TVertex's front/back pair."""
    if a == b:
        return True
    points = vm.__dict__.get("_point2d_list")
    if points is None:  # Python pairs: chaining compares a few points at a time, many times
        points = vm.__dict__["_point2d_list"] = [tuple(p) for p in vm.sv_point2d[:, :2].tolist()]
    return points[a] == points[b]


# --- strokes -------------------------------------------------------------------------------


class MediumType(int):
    """The paper's media: how overlapping marks combine."""


MediumType.OPAQUE_MEDIUM = MediumType(0)
MediumType.HUMID_MEDIUM = MediumType(1)
MediumType.DRY_MEDIUM = MediumType(2)

_DEFAULT_COLOR = (0.0, 0.0, 0.0)
_DEFAULT_THICKNESS = (1.0, 1.0)


class StrokeAttribute:
    """Colour, alpha, thickness (right, left), visibility and named extra attributes.

    Either free-standing (its own values) or a view onto one sample of a stroke, whose
    arrays it then reads and writes.

    Forms: ``StrokeAttribute()``, ``StrokeAttribute(brother)``,
    ``StrokeAttribute(red, green, blue, alpha, thickness_right, thickness_left)`` and
    ``StrokeAttribute(attribute1, attribute2, t)`` (interpolation).
    """

    def __init__(self, *args):
        self._stroke = None
        self._uid = -1
        self._own = {
            "color": np.array(_DEFAULT_COLOR),
            "alpha": 1.0,
            "thickness": np.array(_DEFAULT_THICKNESS),
            "visible": True,
            "extra": {},
        }
        if len(args) == 1 and isinstance(args[0], StrokeAttribute):
            self._copy_from(args[0])
        elif len(args) == 6:
            r, g, b, a, tr, tl = (float(x) for x in args)
            self._own.update(color=np.array([r, g, b]), alpha=a, thickness=np.array([tr, tl]))
        elif len(args) == 3 and isinstance(args[0], StrokeAttribute):
            p, q, t = args[0], args[1], float(args[2])
            self._own.update(
                color=(1 - t) * p._get("color") + t * q._get("color"),
                alpha=(1 - t) * p._get("alpha") + t * q._get("alpha"),
                thickness=(1 - t) * p._get("thickness") + t * q._get("thickness"),
                visible=p._get("visible"),
            )
        elif args:
            raise TypeError(
                "StrokeAttribute() takes no argument, a StrokeAttribute, 6 numbers, "
                "or (attribute, attribute, t)"
            )

    @classmethod
    def _bound(cls, stroke, uid):
        out = cls.__new__(cls)
        out._stroke, out._uid, out._own = stroke, uid, None
        return out

    def _get(self, name):
        if self._stroke is None:
            v = self._own[name]
            return v.copy() if isinstance(v, np.ndarray) else v
        k = self._stroke._index(self._uid)
        v = self._stroke._arr[name][k]
        return v.copy() if isinstance(v, np.ndarray) else v.item()

    def _set(self, name, value):
        if self._stroke is None:
            self._own[name] = value
        else:
            self._stroke._arr[name][self._stroke._index(self._uid)] = value

    def _copy_from(self, other):
        for name in ("color", "alpha", "thickness", "visible"):
            self._set(name, other._get(name))
        for name, value in other._extras().items():
            self._set_extra(name, value)

    def _extras(self):
        if self._stroke is None:
            return dict(self._own["extra"])
        k = self._stroke._index(self._uid)
        return {
            n: a[k].copy() if a.ndim > 1 else float(a[k]) for n, a in self._stroke._extra.items()
        }

    def _set_extra(self, name, value):
        if self._stroke is None:
            self._own["extra"][name] = value
        else:
            self._stroke._set_extra(name, self._stroke._index(self._uid), value)

    @property
    def color(self):
        return Vector(self._get("color"))

    @color.setter
    def color(self, value):
        self._set("color", as_array(value, 3))

    @property
    def alpha(self):
        return float(self._get("alpha"))

    @alpha.setter
    def alpha(self, value):
        self._set("alpha", float(value))

    @property
    def thickness(self):
        return Vector(self._get("thickness"))

    @thickness.setter
    def thickness(self, value):
        self._set("thickness", as_array(value, 2))

    @property
    def visible(self):
        return bool(self._get("visible"))

    @visible.setter
    def visible(self, value):
        self._set("visible", bool(value))

    def get_attribute_real(self, name):
        return float(self._extras()[name])

    def get_attribute_vec2(self, name):
        return Vector(self._extras()[name])

    def get_attribute_vec3(self, name):
        return Vector(self._extras()[name])

    def has_attribute_real(self, name):
        v = self._extras().get(name)
        return v is not None and np.ndim(v) == 0

    def has_attribute_vec2(self, name):
        v = self._extras().get(name)
        return v is not None and np.size(v) == 2

    def has_attribute_vec3(self, name):
        v = self._extras().get(name)
        return v is not None and np.size(v) == 3

    def set_attribute_real(self, name, value):
        self._set_extra(name, float(value))

    def set_attribute_vec2(self, name, value):
        self._set_extra(name, as_array(value, 2).copy())

    def set_attribute_vec3(self, name, value):
        self._set_extra(name, as_array(value, 3).copy())

    def __repr__(self):
        c = self._get("color")
        t = self._get("thickness")
        return (
            f"StrokeAttribute(color=({c[0]:.3f}, {c[1]:.3f}, {c[2]:.3f}), "
            f"alpha={self._get('alpha'):.3f}, thickness=({t[0]:.3f}, {t[1]:.3f}), "
            f"visible={self._get('visible')})"
        )


_uids = itertools.count()


def _fresh_uids(n):
    """``n`` new stroke-vertex ids, ndarray of shape (n,)."""
    global _uids
    first = next(_uids)
    _uids = itertools.count(first + n)
    return np.arange(first, first + n, dtype=np.int64)


class StrokeVertex(CurvePoint):
    """One sample of a stroke: a curve point with its own 2D position and attributes.

    Forms: ``StrokeVertex()``, ``StrokeVertex(brother)``, ``StrokeVertex(first, second, t)``
    (between two stroke vertices), ``StrokeVertex(curve_point)``, ``StrokeVertex(svertex)`` and
    ``StrokeVertex(svertex, attribute)``.
    """

    def __init__(self, *args):
        self._stroke = None
        self._uid = next(_uids)
        self._vm, self._a, self._b, self._t = None, -1, -1, 0.0
        attr = StrokeAttribute()
        point = np.zeros(2)
        if len(args) == 1 and isinstance(args[0], StrokeVertex):
            o = args[0]
            self._vm, self._a, self._b, self._t = o._vm, o._a, o._b, o._t
            point = as_array(o.point).copy()
            attr = StrokeAttribute(o.attribute)
        elif len(args) == 3 and isinstance(args[0], StrokeVertex):
            p, q, t = args[0], args[1], float(args[2])
            self._vm, self._a, self._b, self._t = p._vm, p._a, p._b, p._t
            point = (1 - t) * as_array(p.point) + t * as_array(q.point)
            attr = StrokeAttribute(p.attribute, q.attribute, t)
        elif len(args) >= 1 and isinstance(args[0], SVertex):
            sv = args[0]
            self._vm, self._a = sv._vm, sv._i
            point = sv._vm.sv_point2d[sv._i, :2].copy()
            if len(args) == 2:
                attr = StrokeAttribute(args[1])
        elif len(args) == 1 and isinstance(args[0], CurvePoint):
            cp = args[0]
            self._vm, self._a, self._b, self._t = cp._vm, cp._a, cp._b, cp._t
            point = cp._p2()[:2].copy()
        elif args:
            raise TypeError("unsupported StrokeVertex() arguments")
        self._own = {"point": point, "attribute": attr}

    @classmethod
    def _view(cls, stroke, uid):
        out = cls.__new__(cls)
        out._stroke, out._uid, out._own = stroke, uid, None
        out._vm = stroke._vm
        k = stroke._index(uid)
        out._a, out._b, out._t = int(stroke._a[k]), int(stroke._b[k]), float(stroke._t[k])
        return out

    def _k(self):
        return self._stroke._index(self._uid)

    def __eq__(self, other):
        if not isinstance(other, StrokeVertex):
            return False
        return self._uid == other._uid and self._stroke is other._stroke

    def __hash__(self):
        return hash(("sv", self._uid))

    def __repr__(self):
        p = self.point
        return f"StrokeVertex(({p.x:.2f}, {p.y:.2f}))"

    def _p2(self):
        pz = super()._p2() if self._vm is not None and self._a >= 0 else np.zeros(3)
        p = self._point_array()
        return np.array([p[0], p[1], pz[2]])

    def _point_array(self):
        if self._stroke is None:
            return self._own["point"]
        return self._stroke._arr["point"][self._k()]

    @property
    def point(self):
        return Vector(self._point_array())

    @point.setter
    def point(self, value):
        v = as_array(value)[:2]
        if self._stroke is None:
            self._own["point"] = v.copy()
        else:
            self._stroke._arr["point"][self._k()] = v
            self._stroke._geometry_changed()

    @property
    def x(self):
        return float(self._point_array()[0])

    @x.setter
    def x(self, value):
        p = self._point_array().copy()
        p[0] = value
        self.point = p

    @property
    def y(self):
        return float(self._point_array()[1])

    @y.setter
    def y(self, value):
        p = self._point_array().copy()
        p[1] = value
        self.point = p

    @property
    def attribute(self):
        if self._stroke is None:
            return self._own["attribute"]
        return StrokeAttribute._bound(self._stroke, self._uid)

    @attribute.setter
    def attribute(self, value):
        if self._stroke is None:
            self._own["attribute"] = StrokeAttribute(value)
        else:
            StrokeAttribute._bound(self._stroke, self._uid)._copy_from(value)

    @property
    def curvilinear_abscissa(self):
        if self._stroke is None:
            return 0.0
        return float(self._stroke._abscissa()[self._k()])

    @property
    def stroke_length(self):
        return self._stroke.length_2d if self._stroke is not None else 0.0

    @property
    def u(self):
        if self._stroke is None:
            return 0.0
        length = self._stroke.length_2d
        return float(self._stroke._abscissa()[self._k()] / length) if length > 0 else 0.0


class Stroke(Interface1D):
    """A mark: samples along a backbone with thickness, colour, alpha and visibility.

    Attributes
    ----------
    medium_type : MediumType
    texture_id : int
    tips : bool
    mark : object or None
        What draws the stroke (None: a plain strip); set by mark shaders.
    """

    OPAQUE_MEDIUM = MediumType.OPAQUE_MEDIUM
    HUMID_MEDIUM = MediumType.HUMID_MEDIUM
    DRY_MEDIUM = MediumType.DRY_MEDIUM
    # class-level defaults, shadowed by each stroke's own values
    medium_type = MediumType.OPAQUE_MEDIUM
    texture_id = 0
    tips = False

    def __init__(self, *args):
        self._vm = None
        self._id = Id(0, 0)
        self._nature = 0
        self.medium_type = MediumType.OPAQUE_MEDIUM
        self.texture_id = 0
        self.texture = None
        self.tips = False
        self.mark = None
        self._sampling = 0.0
        self._length = None
        self._reset_arrays(0)
        if args and isinstance(args[0], Stroke):
            o = args[0]
            self._vm, self._id, self._nature = o._vm, Id(o._id), o._nature
            self.medium_type, self.texture_id, self.texture = o.medium_type, o.texture_id, o.texture
            self.tips, self.mark, self._sampling = o.tips, o.mark, o._sampling
            self._arr = {k: v.copy() for k, v in o._arr.items()}
            self._extra = {k: v.copy() for k, v in o._extra.items()}
            self._a, self._b, self._t = o._a.copy(), o._b.copy(), o._t.copy()
            self._uid = _fresh_uids(len(o))
            self._positions = None

    # --- storage ------------------------------------------------------------------------

    def _reset_arrays(self, n):
        self._arr = {
            "point": np.zeros((n, 2)),
            "color": np.zeros((n, 3)) + _DEFAULT_COLOR,
            "alpha": np.ones(n),
            "thickness": np.zeros((n, 2)) + _DEFAULT_THICKNESS,
            "visible": np.ones(n, bool),
        }
        self._extra = {}
        self._a = np.full(n, -1, np.int64)
        self._b = np.full(n, -1, np.int64)
        self._t = np.zeros(n)
        self._uid = _fresh_uids(n)
        self._positions = None
        self._length = None

    @classmethod
    def _from_points(cls, vm, a, b, t, points, stroke_id=None, nature=0):
        """A stroke with one sample per (a, b, t) point, default attributes."""
        s = cls.__new__(cls)
        s._vm = vm
        s._id = Id(stroke_id) if stroke_id is not None else Id(0, 0)
        s._nature = nature
        s.medium_type = MediumType.OPAQUE_MEDIUM
        s.texture_id = 0
        s.texture = None
        s.tips = False
        s.mark = None
        s._sampling = 0.0
        n = len(a)
        s._arr = {
            "point": np.array(points, dtype=float).reshape(-1, 2),
            "color": np.zeros((n, 3)) + _DEFAULT_COLOR,
            "alpha": np.ones(n),
            "thickness": np.ones((n, 2)) * _DEFAULT_THICKNESS,
            "visible": np.ones(n, bool),
        }
        s._extra = {}
        s._a, s._b, s._t = np.asarray(a, np.int64), np.asarray(b, np.int64), np.asarray(t, float)
        s._uid = _fresh_uids(n)
        s._positions = None
        s._length = None
        return s

    @classmethod
    def _many_from_points(cls, vm, a, b, t, points, starts, ends, ids, natures):
        """Many strokes at once: stroke k takes samples ``starts[k]:ends[k]`` of the given
        arrays. Their attribute arrays are slices of shared buffers (disjoint, so each stroke
        still owns its samples)."""
        n = len(a)
        color = np.zeros((n, 3)) + _DEFAULT_COLOR
        alpha = np.ones(n)
        thickness = np.ones((n, 2)) * _DEFAULT_THICKNESS
        visible = np.ones(n, bool)
        points = np.array(points, dtype=float).reshape(-1, 2)
        uid = _fresh_uids(n)
        a, b, t = np.asarray(a, np.int64), np.asarray(b, np.int64), np.asarray(t, float)
        out = []
        for lo, hi, sid, nat in zip(starts, ends, ids, natures, strict=True):
            s = cls.__new__(cls)
            s._vm = vm
            s._id = Id(sid)
            s._nature = nat
            s.medium_type = MediumType.OPAQUE_MEDIUM
            s.texture_id = 0
            s.texture = None
            s.tips = False
            s.mark = None
            s._sampling = 0.0
            s._arr = {
                "point": points[lo:hi],
                "color": color[lo:hi],
                "alpha": alpha[lo:hi],
                "thickness": thickness[lo:hi],
                "visible": visible[lo:hi],
            }
            s._extra = {}
            s._a, s._b, s._t = a[lo:hi], b[lo:hi], t[lo:hi]
            s._uid = uid[lo:hi]
            s._positions = None
            s._length = None
            out.append(s)
        return out

    def _index(self, uid):
        if self._positions is None:
            self._positions = {int(u): k for k, u in enumerate(self._uid.tolist())}
        try:
            return self._positions[uid]
        except KeyError:
            raise ValueError("this StrokeVertex is no longer part of its stroke") from None

    def _structure_changed(self):
        self._positions = None
        self._length = None

    def _geometry_changed(self):
        self._length = None

    def _set_extra(self, name, k, value):
        value = np.asarray(value, float)
        arr = self._extra.get(name)
        if arr is None or arr.shape[1:] != value.shape:
            arr = np.zeros((len(self),) + value.shape)
            self._extra[name] = arr
        arr[k] = value

    def _abscissa(self):
        if self._length is None:
            self._length = _cumulative_length(self._arr["point"])
        return self._length

    # --- arrays for whole-stroke shaders ------------------------------------------------

    @property
    def points(self):
        """2D positions, ndarray of shape (n, 2) (a live array: writes move the samples)."""
        return self._arr["point"]

    @points.setter
    def points(self, value):
        value = np.asarray(value, float).reshape(-1, 2)
        if len(value) != len(self):
            raise ValueError("points must keep the stroke's sample count")
        self._arr["point"][:] = value
        self._geometry_changed()

    @property
    def thickness_array(self):
        """(right, left) thickness per sample, ndarray of shape (n, 2), live."""
        return self._arr["thickness"]

    @property
    def color_array(self):
        """RGB per sample, ndarray of shape (n, 3), live."""
        return self._arr["color"]

    @property
    def alpha_array(self):
        """ndarray of shape (n,), live."""
        return self._arr["alpha"]

    @property
    def visible_array(self):
        """ndarray of shape (n,), bool, live."""
        return self._arr["visible"]

    def curvilinear_abscissa(self):
        """Arc length at each sample, ndarray of shape (n,)."""
        return self._abscissa().copy()

    # --- Interface1D --------------------------------------------------------------------

    def __len__(self):
        return len(self._uid)

    def __iter__(self):
        return iter([StrokeVertex._view(self, int(u)) for u in self._uid])

    def __getitem__(self, k):
        if not -len(self) <= k < len(self):
            raise IndexError("stroke vertex index out of range")
        return StrokeVertex._view(self, int(self._uid[k]))

    def _vertex_sequence(self):
        return _StrokeSequence(self)

    def _point_sequence(self, t):
        return _StrokeSequence(self)

    @property
    def id(self):
        return self._id

    @id.setter
    def id(self, value):
        self._id = Id(value)

    @property
    def nature(self):
        return Nature(self._nature)

    @property
    def length_2d(self):
        a = self._abscissa()
        return float(a[-1]) if len(a) else 0.0

    def update_length(self):
        self._length = None

    def stroke_vertices_begin(self, t=0.0):
        from linework.style.iterators import StrokeVertexIterator

        return StrokeVertexIterator(self)

    def stroke_vertices_end(self):
        from linework.style.iterators import StrokeVertexIterator

        return StrokeVertexIterator(self, at_end=True)

    def stroke_vertices_size(self):
        return len(self)

    def compute_sampling(self, n):
        """The spacing that gives about ``n`` samples along the stroke."""
        if n <= 1:
            return self.length_2d
        return self.length_2d / (n - 1)

    # --- editing ------------------------------------------------------------------------

    def _take(self, index):
        index = np.asarray(index, np.int64)
        for k in self._arr:
            self._arr[k] = self._arr[k][index]
        for k in self._extra:
            self._extra[k] = self._extra[k][index]
        self._a, self._b, self._t = self._a[index], self._b[index], self._t[index]
        self._uid = self._uid[index]
        self._structure_changed()

    def remove_vertex(self, vertex):
        k = self._index(vertex._uid)
        # the removed vertex keeps its values, free-standing
        own = {
            "point": self._arr["point"][k].copy(),
            "attribute": StrokeAttribute(vertex.attribute),
        }
        self._take(np.r_[0:k, k + 1 : len(self)])
        vertex._stroke, vertex._own = None, own

    def remove_all_vertices(self):
        self._take(np.zeros(0, np.int64))

    def insert_vertex(self, vertex, next):  # noqa: A002 - Blender's argument name
        """Insert ``vertex`` before the vertex ``next`` points at (a StrokeVertexIterator)."""
        k = len(self) if next.is_end else next._position()
        own = vertex._own if vertex._stroke is None else None
        point = own["point"] if own else as_array(vertex.point)
        attr = own["attribute"] if own else vertex.attribute
        n = len(self)
        order = np.r_[0:k, n, k:n]
        for name, arr in self._arr.items():
            extra = np.zeros((1,) + arr.shape[1:], arr.dtype)
            self._arr[name] = np.concatenate([arr, extra])[order]
        for name, arr in self._extra.items():
            self._extra[name] = np.concatenate([arr, np.zeros((1,) + arr.shape[1:])])[order]
        self._a = np.r_[self._a, vertex._a][order]
        self._b = np.r_[self._b, vertex._b][order]
        self._t = np.r_[self._t, vertex._t][order]
        self._uid = np.r_[self._uid, vertex._uid][order]
        if self._vm is None:
            self._vm = vertex._vm
        self._structure_changed()
        self._arr["point"][k] = point
        bound = StrokeAttribute._bound(self, vertex._uid)
        bound._copy_from(attr)
        vertex._stroke, vertex._own = self, None

    def resample(self, value):
        """Resample by count (an int: the new number of samples) or by spacing (a float).

        Original samples are kept; new ones are interpolated along the segments, their
        attributes interpolated linearly.
        """
        n = len(self)
        if n < 2:
            return
        if isinstance(value, (int, np.integer)) and not isinstance(value, bool):
            self._resample_count(int(value))
        else:
            self._resample_spacing(float(value))

    def _resample_spacing(self, spacing):
        if spacing <= 0:
            return
        self._sampling = spacing
        seg = np.diff(self._abscissa())
        inserts = np.maximum(np.ceil(seg / spacing).astype(np.int64) - 1, 0)
        self._subdivide(inserts)

    def _resample_count(self, count):
        n = len(self)
        if count <= n:
            return
        seg = np.diff(self._abscissa())
        total = seg.sum()
        extra = count - n
        if total <= 0:
            inserts = np.zeros(n - 1, np.int64)
            inserts[0] = extra
        else:
            # distribute new samples in proportion to segment lengths (largest remainders)
            share = seg / total * extra
            inserts = np.floor(share).astype(np.int64)
            rest = extra - inserts.sum()
            if rest > 0:
                # remainders equal but for rounding (segments of one length) go by order,
                # not by the last bits of how their lengths were summed
                remainder = np.round(share - inserts, 9)
                inserts[np.argsort(-remainder, kind="stable")[:rest]] += 1
        self._subdivide(inserts)

    def _subdivide(self, inserts):
        """Insert ``inserts[i]`` evenly spaced samples inside segment i."""
        n = len(self)
        if n < 2 or inserts.sum() == 0:
            return
        counts = inserts + 1  # pieces per segment
        seg = np.repeat(np.arange(n - 1), counts)
        local = (
            np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
        ) / np.repeat(counts, counts)
        seg = np.r_[seg, n - 2]
        local = np.r_[local, 1.0]
        i0, i1 = seg, seg + 1
        w = local
        new = {}
        for name, arr in self._arr.items():
            if arr.dtype == bool:
                new[name] = np.where(w < 1.0, arr[i0], arr[i1])
            else:
                shape = (-1,) + (1,) * (arr.ndim - 1)
                new[name] = arr[i0] + w.reshape(shape) * (arr[i1] - arr[i0])
        for name, arr in self._extra.items():
            shape = (-1,) + (1,) * (arr.ndim - 1)
            self._extra[name] = arr[i0] + w.reshape(shape) * (arr[i1] - arr[i0])
        # the CurvePoint of each new sample: between the SVertices of its segment
        a0 = np.where(self._t[i0] < 1.0, self._a[i0], self._b[i0])
        b0 = np.where(self._t[i1] == 0.0, self._a[i1], self._b[i1])
        same = a0 == b0
        original = w == 0.0
        new_a = np.where(original, self._a[i0], a0)
        new_b = np.where(original, self._b[i0], np.where(same, self._b[i0], b0))
        new_t = np.where(original, self._t[i0], np.where(same, self._t[i0], w))
        new_a[-1], new_b[-1], new_t[-1] = self._a[-1], self._b[-1], self._t[-1]
        keep_uid = np.where(original, self._uid[i0], -1)
        keep_uid[-1] = self._uid[-1]
        fresh = keep_uid < 0
        keep_uid[fresh] = _fresh_uids(int(fresh.sum()))
        self._arr = new
        self._a, self._b, self._t = new_a, new_b, new_t
        self._uid = keep_uid
        self._structure_changed()


class _StrokeSequence:
    """A stroke's samples as views (for iterators)."""

    def __init__(self, stroke):
        self.stroke = stroke

    def __len__(self):
        return len(self.stroke)

    def item(self, k):
        return self.stroke[k]

    def items(self):
        return list(self.stroke)

    @property
    def abscissa(self):
        return self.stroke._abscissa()
