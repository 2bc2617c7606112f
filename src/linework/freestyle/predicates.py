"""``freestyle.predicates``: unary and binary predicates on points and lines.

Unary 1D predicates whose answer for a ViewEdge depends on that ViewEdge alone (not on the
order of the calls, nor on chaining's time stamps) also answer for many ViewEdges at once:
``_evaluate_viewedges(ctx, idx)`` returns a bool array over ViewEdge indices, computed from
the view map's arrays, which :func:`~linework.style.operators.select` and chaining may use in
one go. ``NotUP1D``, ``AndUP1D`` and ``OrUP1D`` have that form when all their operands have
it (each operand then answers only where the result is still open, as with ``and`` / ``or``);
otherwise, and for predicates with state (``pyNFirstUP1D``, the time-stamp tests), the
operators call them element by element, in order.
"""

from __future__ import annotations

import numpy as np

from linework.errors import StyleError
from linework.freestyle.functions import (
    Curvature2DAngleF0D,
    CurveNatureF1D,
    DensityF1D,
    GetCompleteViewMapDensityF1D,
    GetCurvilinearAbscissaF0D,
    GetDirectionalViewMapDensityF1D,
    GetOccludersF1D,
    GetProjectedXF1D,
    GetProjectedYF1D,
    GetProjectedZF1D,
    GetShapeF1D,
    GetSteerableViewMapDensityF1D,
    GetViewMapGradientNormF1D,
    GetZF1D,
    QuantitativeInvisibilityF0D,
    QuantitativeInvisibilityF1D,
    ZDiscontinuityF1D,
    _Geom,
    _material_of_fedge,
    integrate_vertices_many,
    pyCurvilinearLengthF0D,
    pyDensityAnisotropyF1D,
    pyViewMapGradientNormF1D,
)
from linework.freestyle.types import (
    BinaryPredicate1D,
    Id,
    IntegrationType,
    Interface0DIterator,
    Nature,
    TVertex,
    UnaryPredicate0D,
    UnaryPredicate1D,
)
from linework.freestyle.utils import material_from_fedge
from linework.style.context import current_context
from linework.style.elements import SVertex, ViewEdge, ViewVertex
from linework.style.forms import batch_form
from linework.viewmap import nature as N

_SIL_BORDER = N.SILHOUETTE | N.BORDER


def _check_number(who, name, value):
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise StyleError(f"{who}: {name} must be a number, got {value!r}") from None
    if not np.isfinite(out):
        raise StyleError(f"{who}: {name} must be finite, got {value!r}")
    return out


def _as_id(who, value):
    if isinstance(value, Id):
        return value
    if isinstance(value, (int, np.integer)):
        return Id(int(value), 0)
    raise StyleError(f"{who} expects an Id (freestyle.types.Id), got {type(value).__name__}")


def _shape_ids(vm):
    """Scene id of every object, ndarray of shape (n_objects,)."""
    return np.array([o.id for o in vm.scene.objects], np.int64)


def _id_matches_shape(vm, shapes, ident):
    """Whether shapes (object indices, ndarray) have the Id ``ident`` (Id(object id, 0))."""
    shapes = np.asarray(shapes, np.int64)
    if ident.second != 0 or len(vm.scene.objects) == 0:
        return np.zeros(shapes.shape, bool)
    ok = (shapes >= 0) & (shapes < len(vm.scene.objects))
    ids = _shape_ids(vm)[np.where(ok, shapes, 0)]
    return ok & (ids == ident.first)


def _occluders_match(vm, idx, match):
    """Per ViewEdge in ``idx``: does any occluder shape satisfy ``match(shapes, owner)``?"""
    idx = np.asarray(idx, np.int64)
    off = vm.ve_occluder_offsets
    counts = off[idx + 1] - off[idx]
    if counts.sum() == 0:
        return np.zeros(len(idx), bool)
    owner = np.repeat(np.arange(len(idx)), counts)
    pos = np.repeat(off[idx], counts) + (
        np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
    )
    hit = match(vm.ve_occluders[pos], idx[owner])
    return np.bincount(owner[hit], minlength=len(idx)) > 0


def _viewedge_reduce(vm, idx, per_svertex, kind):
    """Integrate a per-SVertex value over the SVertices of each ViewEdge in ``idx``."""
    idx = np.asarray(idx, np.int64)
    off = vm.polyline_offsets
    values = np.asarray(per_svertex)[vm.polyline_svertices]
    starts, stops = off[idx], off[idx + 1]
    kind = int(kind)
    if kind == IntegrationType.FIRST:
        return values[starts]
    if kind == IntegrationType.LAST:
        return values[stops - 1]
    if len(idx) == 0:
        return np.zeros(0)
    if kind == IntegrationType.MIN:
        red = np.minimum.reduceat(values, off[:-1])
    elif kind == IntegrationType.MAX:
        red = np.maximum.reduceat(values, off[:-1])
    else:
        red = np.add.reduceat(values, off[:-1]) / np.diff(off)
    return red[idx]


# --- unary 0D predicates -----------------------------------------------------------------


def _parameter(g, k):
    """The normalised curvilinear abscissa u of points ``k`` (``Interface0DIterator.u``)."""
    s = g.abscissa()
    if not len(s) or s[-1] == 0:
        return np.zeros(len(k))
    return s[k] / s[-1]


class TrueUP0D(UnaryPredicate0D):
    """Always true."""

    def __call__(self, it):
        return True

    def _holds(self, g, k):
        return np.ones(len(k), bool)


class FalseUP0D(UnaryPredicate0D):
    """Always false."""

    def __call__(self, it):
        return False

    def _holds(self, g, k):
        return np.zeros(len(k), bool)


class pyHigherCurvature2DAngleUP0D(UnaryPredicate0D):  # noqa: N801 - Blender's name
    """The 2D curvature angle at the point (:class:`Curvature2DAngleF0D`) exceeds ``a``."""

    def __init__(self, a):
        self._a = _check_number(self.name, "a", a)
        self.func = Curvature2DAngleF0D()

    def __call__(self, inter):
        return bool(self.func(inter) > self._a)

    def _holds(self, g, k):
        return np.asarray(self.func._values(g, k), float) > self._a


class pyUEqualsUP0D(UnaryPredicate0D):  # noqa: N801 - Blender's name
    """The point's ``t2d`` (:class:`pyCurvilinearLengthF0D`) lies strictly within ``w`` of
    ``u``."""

    def __init__(self, u, w):
        self._u = _check_number(self.name, "u", u)
        self._w = _check_number(self.name, "w", w)
        self._func = pyCurvilinearLengthF0D()

    def __call__(self, inter):
        u = self._func(inter)
        return bool(self._u - self._w < u < self._u + self._w)

    def _holds(self, g, k):
        u = np.asarray(self._func._values(g, k), float)
        return (self._u - self._w < u) & (u < self._u + self._w)


class pyVertexNatureUP0D(UnaryPredicate0D):  # noqa: N801 - Blender's name
    """The point's nature has one of the bits of ``nature``."""

    def __init__(self, nature):
        self._nature = int(nature)

    def __call__(self, inter):
        return bool(int(inter.object.nature) & self._nature)

    def _holds(self, g, k):
        """The predicate at points ``k`` of the geometry ``g`` at once, bool (len(k),)."""
        return (g.natures(k) & self._nature) != 0


class pyBackTVertexUP0D(UnaryPredicate0D):  # noqa: N801 - Blender's name
    """The point is a TVertex and the line through it here is the hidden one (QI > 0)."""

    def __init__(self):
        self._getQI = QuantitativeInvisibilityF0D()

    def __call__(self, iter):  # noqa: A002 - Blender's argument name
        if iter.is_end or not (int(iter.object.nature) & N.T_VERTEX):
            return False
        return bool(self._getQI(iter) != 0)

    def _holds(self, g, k):
        out = (g.natures(k) & N.T_VERTEX) != 0
        if out.any():
            out[out] = np.asarray(self._getQI._values(g, k[out])) != 0
        return out


class pyParameterUP0DGoodOne(UnaryPredicate0D):  # noqa: N801 - Blender's name
    """The point's parameter u lies in [pmin, pmax]."""

    def __init__(self, pmin, pmax):
        self._m = _check_number(self.name, "pmin", pmin)
        self._M = _check_number(self.name, "pmax", pmax)

    def __call__(self, inter):
        return bool(self._m <= inter.u <= self._M)

    def _holds(self, g, k):
        u = _parameter(g, k)
        return (self._m <= u) & (u <= self._M)


class pyParameterUP0D(UnaryPredicate0D):  # noqa: N801 - Blender's name
    """The point's parameter u lies in [pmin, pmax] and its curvature angle exceeds 0.1."""

    def __init__(self, pmin, pmax):
        self._m = _check_number(self.name, "pmin", pmin)
        self._M = _check_number(self.name, "pmax", pmax)
        self._func = Curvature2DAngleF0D()

    def __call__(self, inter):
        if not self._m <= inter.u <= self._M:
            return False
        return bool(self._func(inter) > 0.1)

    def _holds(self, g, k):
        """The predicate at points ``k`` of the geometry ``g`` at once, bool (len(k),)."""
        u = _parameter(g, k)
        inside = (self._m <= u) & (u <= self._M)
        out = np.zeros(len(k), bool)
        if inside.any():
            out[inside] = np.asarray(self._func._values(g, k[inside]), float) > 0.1
        return out


# --- unary 1D predicates: logic ----------------------------------------------------------


class TrueUP1D(UnaryPredicate1D):
    """Always true."""

    def __call__(self, inter):
        return True

    def _evaluate_viewedges(self, ctx, idx):
        return np.ones(len(idx), bool)


class FalseUP1D(UnaryPredicate1D):
    """Always false."""

    def __call__(self, inter):
        return False

    def _evaluate_viewedges(self, ctx, idx):
        return np.zeros(len(idx), bool)


def _array_form(pred):
    """``pred``'s answer for many ViewEdges at once, unless a subclass changed ``__call__``
    (:func:`linework.style.forms.batch_form`)."""
    return batch_form(pred, "_evaluate_viewedges", "__call__")


class NotUP1D(UnaryPredicate1D):
    """The negation of a unary 1D predicate."""

    def __init__(self, pred):
        if not callable(pred):
            raise StyleError(f"NotUP1D expects a UnaryPredicate1D, got {type(pred).__name__}")
        self.predicate = pred

    def __call__(self, inter):
        return not self.predicate(inter)

    @property
    def _evaluate_viewedges(self):
        inner = _array_form(self.predicate)
        if inner is None:
            return None
        return lambda ctx, idx: ~np.asarray(inner(ctx, idx), bool).reshape(len(idx))


def _check_predicates(who, preds, base):
    if not preds or not all(isinstance(p, base) for p in preds):
        raise StyleError(
            f"{who}: expected one or more {base.__name__}, got "
            f"({', '.join(type(p).__name__ for p in preds)})"
        )
    return tuple(preds)


def _combined(preds, settled_by):
    """The array form of an And (``settled_by=False``) or Or (True) of array forms."""
    forms = [_array_form(p) for p in preds]
    if any(f is None for f in forms):
        return None

    def run(ctx, idx):
        idx = np.asarray(idx, np.int64)
        out = np.full(len(idx), not settled_by)
        for form in forms:
            open_ = np.flatnonzero(out != settled_by)
            if len(open_) == 0:
                break
            out[open_] = np.asarray(form(ctx, idx[open_]), bool).reshape(len(open_))
        return out

    return run


class AndUP1D(UnaryPredicate1D):
    """All of the unary 1D predicates hold (each is evaluated only while all before held)."""

    def __init__(self, *predicates):
        self.predicates = _check_predicates(self.name, predicates, UnaryPredicate1D)

    def __call__(self, inter):
        return all(bool(p(inter)) for p in self.predicates)

    @property
    def _evaluate_viewedges(self):
        return _combined(self.predicates, False)

    def _select_viewedges(self, ctx, idx):
        """Filter ViewEdges one predicate after the other: the vectorised ones over all that
        are left, the others called on the survivors only (as short-circuit evaluation)."""
        from linework.style.elements import ViewEdge

        keep = np.ones(len(idx), bool)
        for p in self.predicates:
            left = np.nonzero(keep)[0]
            if len(left) == 0:
                break
            fast = _array_form(p)
            if fast is not None:
                keep[left] = np.asarray(fast(ctx, idx[left]), bool)
            else:
                vm = ctx.viewmap
                keep[left] = [bool(p(ViewEdge(vm, int(i)))) for i in idx[left]]
        return keep


class OrUP1D(UnaryPredicate1D):
    """One of the unary 1D predicates holds (each is evaluated only while none before held)."""

    def __init__(self, *predicates):
        self.predicates = _check_predicates(self.name, predicates, UnaryPredicate1D)

    def __call__(self, inter):
        return any(bool(p(inter)) for p in self.predicates)

    @property
    def _evaluate_viewedges(self):
        return _combined(self.predicates, True)


# --- unary 1D predicates: the view map ---------------------------------------------------


class QuantitativeInvisibilityUP1D(UnaryPredicate1D):
    """The element's quantitative invisibility (:class:`QuantitativeInvisibilityF1D`) is
    ``qi`` (default 0: visible)."""

    def __init__(self, qi=0):
        self._qi = int(qi)

    def __call__(self, inter):
        return QuantitativeInvisibilityF1D()(inter) == self._qi

    def _evaluate_viewedges(self, ctx, idx):
        return ctx.viewmap.ve_qi[idx] == self._qi


class QuantitativeInvisibilityRangeUP1D(UnaryPredicate1D):
    """The element's quantitative invisibility lies in [qi_start, qi_end]."""

    def __init__(self, qi_start, qi_end):
        self._start, self._end = int(qi_start), int(qi_end)
        self._getQI = QuantitativeInvisibilityF1D()

    def __call__(self, inter):
        return self._start <= self._getQI(inter) <= self._end

    def _evaluate_viewedges(self, ctx, idx):
        qi = ctx.viewmap.ve_qi[idx]
        return (qi >= self._start) & (qi <= self._end)


class ContourUP1D(UnaryPredicate1D):
    """A contour: a silhouette or border with something other than its own shape behind it
    (another object, or the background) at one of its points."""

    def __call__(self, inter):
        if isinstance(inter, ViewEdge):
            return bool(self._evaluate_viewedges(_Ctx(inter._vm), [inter._i])[0])
        if not int(CurveNatureF1D()(inter)) & _SIL_BORDER:
            return False
        g = _Geom(inter.vertices_begin()._seq)
        if g.vm is None or g.n == 0:
            return False
        ve, _ = g.viewedges_at(np.arange(g.n))
        ve = ve[ve >= 0]
        return bool(np.any(g.vm.ve_occludee[ve] != g.vm.ve_shape[ve]))

    def _evaluate_viewedges(self, ctx, idx):
        vm = ctx.viewmap
        edge = (vm.ve_nature[idx] & _SIL_BORDER) != 0
        return edge & (vm.ve_occludee[idx] != vm.ve_shape[idx])


class ExternalContourUP1D(UnaryPredicate1D):
    """An external contour: a silhouette or border with nothing (the background) behind it
    at one of its points."""

    def __call__(self, inter):
        if isinstance(inter, ViewEdge):
            return bool(self._evaluate_viewedges(_Ctx(inter._vm), [inter._i])[0])
        if not int(CurveNatureF1D()(inter)) & _SIL_BORDER:
            return False
        g = _Geom(inter.vertices_begin()._seq)
        if g.vm is None or g.n == 0:
            return False
        ve, _ = g.viewedges_at(np.arange(g.n))
        ve = ve[ve >= 0]
        return bool(np.any(g.vm.ve_occludee[ve] < 0))

    def _evaluate_viewedges(self, ctx, idx):
        vm = ctx.viewmap
        edge = (vm.ve_nature[idx] & _SIL_BORDER) != 0
        return edge & (vm.ve_occludee[idx] < 0)


class _Ctx:
    """Just enough of a context to run an array form on one view map."""

    def __init__(self, vm):
        self.viewmap = vm


class EqualToTimeStampUP1D(UnaryPredicate1D):
    """The element's time stamp equals ``ts``."""

    def __init__(self, ts):
        self._ts = int(ts)

    def __call__(self, inter):
        return int(inter.time_stamp) == self._ts


class EqualToChainingTimeStampUP1D(UnaryPredicate1D):
    """A ViewEdge chained at time stamp ``ts`` or later (false for other elements).

    Blender documents "equal to", but Blender 5.0 answers ``chaining_time_stamp >= ts``
    (so that ``EqualToChainingTimeStampUP1D(current)`` means "already chained in this
    operation"); this follows what Blender does.
    """

    def __init__(self, ts):
        self._ts = int(ts)

    def __call__(self, inter):
        return isinstance(inter, ViewEdge) and inter.chaining_time_stamp >= self._ts


class ShapeUP1D(UnaryPredicate1D):
    """The element lies on the shape of Id (first, second).

    Parameters
    ----------
    first : int or Id
    second : int
    """

    def __init__(self, first, second=0):
        if isinstance(first, Id):
            self._id = Id(first)
        else:
            self._id = Id(int(first), int(second))

    def __call__(self, inter):
        return any(s.id == self._id for s in GetShapeF1D()(inter))

    def _evaluate_viewedges(self, ctx, idx):
        vm = ctx.viewmap
        return _id_matches_shape(vm, vm.ve_shape[idx], self._id)


class ObjectNamesUP1D(UnaryPredicate1D):
    """The element lies on an object named in ``names`` (or on none, with ``negative``)."""

    def __init__(self, names, negative=False):
        self._names = {names} if isinstance(names, str) else set(names)
        self._negative = bool(negative)

    def __call__(self, inter):
        if isinstance(inter, ViewEdge):
            found = inter.viewshape.name in self._names
        else:
            found = any(s.name in self._names for s in GetShapeF1D()(inter))
        return found != self._negative

    def _evaluate_viewedges(self, ctx, idx):
        vm = ctx.viewmap
        named = np.array([o.name in self._names for o in vm.scene.objects], bool)
        found = named[vm.ve_shape[idx]] if len(named) else np.zeros(len(idx), bool)
        return found != self._negative


def _within(points, offsets, box):
    """Per polyline: does a vertex lie in ``box`` or a segment cross it? (n,) bool."""
    xmin, ymin, xmax, ymax = box
    n = len(offsets) - 1
    if n <= 0 or len(points) == 0:
        return np.zeros(max(n, 0), bool)
    x, y = points[:, 0], points[:, 1]
    line = np.repeat(np.arange(n), np.diff(offsets))
    inside = (x >= xmin) & (x <= xmax) & (y >= ymin) & (y <= ymax)
    out = np.bincount(line[inside], minlength=n) > 0
    seg = np.flatnonzero(line[:-1] == line[1:])
    seg = seg[~out[line[seg]]]
    if len(seg):
        # Liang-Barsky: clip each segment by the four sides of the box
        x0, y0 = x[seg], y[seg]
        dx, dy = x[seg + 1] - x0, y[seg + 1] - y0
        t0, t1 = np.zeros(len(seg)), np.ones(len(seg))
        ok = np.ones(len(seg), bool)
        for p, q in ((-dx, x0 - xmin), (dx, xmax - x0), (-dy, y0 - ymin), (dy, ymax - y0)):
            zero = p == 0
            ok &= ~(zero & (q < 0))
            t = np.divide(q, p, out=np.zeros_like(q), where=~zero)
            t0 = np.where(~zero & (p < 0), np.maximum(t0, t), t0)
            t1 = np.where(~zero & (p > 0), np.minimum(t1, t), t1)
        crossing = ok & (t0 <= t1)
        out |= np.bincount(line[seg[crossing]], minlength=n) > 0
    return out


class WithinImageBoundaryUP1D(UnaryPredicate1D):
    """The element meets the box [xmin, xmax] x [ymin, ymax]: a vertex inside it, or a
    segment crossing it."""

    def __init__(self, xmin, ymin, xmax, ymax):
        who = self.name
        self._box = tuple(
            _check_number(who, n, v)
            for n, v in (("xmin", xmin), ("ymin", ymin), ("xmax", xmax), ("ymax", ymax))
        )

    def __call__(self, inter):
        g = _Geom(inter.vertices_begin()._seq)
        p = g.xy(np.arange(g.n))
        return bool(_within(p, np.array([0, len(p)]), self._box)[0]) if len(p) else False

    def _evaluate_viewedges(self, ctx, idx):
        vm = ctx.viewmap
        all_ = vm.__dict__.get("_lw_within")
        if all_ is None or all_[0] != self._box:
            p = vm.sv_point2d[vm.polyline_svertices, :2]
            all_ = (self._box, _within(p, vm.polyline_offsets, self._box))
            vm.__dict__["_lw_within"] = all_
        return all_[1][np.asarray(idx, np.int64)]


class DensityLowerThanUP1D(UnaryPredicate1D):
    """The causal density along the element (:class:`DensityF1D`, window ``sigma``) is below
    ``threshold``."""

    def __init__(self, threshold, sigma=2.0):
        self._threshold = _check_number(self.name, "threshold", threshold)
        self._func = DensityF1D(sigma)

    def __call__(self, inter):
        return bool(self._func(inter) < self._threshold)


class pyNFirstUP1D(UnaryPredicate1D):  # noqa: N801 - Blender's name
    """True for the first ``n`` elements it is asked about, false afterwards."""

    def __init__(self, n):
        self.__n = int(n)
        self.__count = 0

    def __call__(self, inter):
        self.__count += 1
        return self.__count <= self.__n


class pyHigherLengthUP1D(UnaryPredicate1D):  # noqa: N801 - Blender's name
    """The element's 2D length exceeds ``l``."""

    def __init__(self, l):  # noqa: E741 - Blender's argument name
        self._l = _check_number(self.name, "l", l)

    def __call__(self, inter):
        return bool(inter.length_2d > self._l)

    def _evaluate_viewedges(self, ctx, idx):
        return ctx.viewmap.viewedge_lengths2d[idx] > self._l


class pyNatureUP1D(UnaryPredicate1D):  # noqa: N801 - Blender's name
    """The element's nature (:class:`CurveNatureF1D`) has one of the bits of ``nature``."""

    def __init__(self, nature):
        self._nature = int(nature)
        self._getNature = CurveNatureF1D()

    def __call__(self, inter):
        return bool(int(self._getNature(inter)) & self._nature)

    def _evaluate_viewedges(self, ctx, idx):
        return (ctx.viewmap.ve_nature[idx] & self._nature) != 0


class pyHigherNumberOfTurnsUP1D(UnaryPredicate1D):  # noqa: N801 - Blender's name
    """More than ``n`` of the element's vertices turn by more than ``a`` radians."""

    def __init__(self, n, a):
        self._n = _check_number(self.name, "n", n)
        self._a = _check_number(self.name, "a", a)
        self.func = Curvature2DAngleF0D()

    def __call__(self, inter):
        g = _Geom(Interface0DIterator(inter)._seq)
        angles = self.func._values(g, np.arange(g.n))
        return bool(np.count_nonzero(angles > self._a) > self._n)


class pyDensityUP1D(UnaryPredicate1D):  # noqa: N801 - Blender's name
    """The causal density along the element (:class:`DensityF1D`) is below ``threshold``."""

    def __init__(self, wsize, threshold, integration=IntegrationType.MEAN, sampling=2.0):
        self._wsize = wsize
        self._threshold = _check_number(self.name, "threshold", threshold)
        self._integration = integration
        self._func = DensityF1D(wsize, integration, sampling)

    def __call__(self, inter):
        return bool(self._func(inter) < self._threshold)


class pyLowSteerableViewMapDensityUP1D(UnaryPredicate1D):  # noqa: N801 - Blender's name
    """The steerable view-map density along the element is below ``threshold``."""

    def __init__(self, threshold, level, integration=IntegrationType.MEAN):
        self._threshold = _check_number(self.name, "threshold", threshold)
        self._func = GetSteerableViewMapDensityF1D(level, integration)

    def __call__(self, inter):
        return bool(self._func(inter) < self._threshold)


class pyLowDirectionalViewMapDensityUP1D(UnaryPredicate1D):  # noqa: N801 - Blender's name
    """The density of one directional view map along the element is below ``threshold``."""

    def __init__(self, threshold, orientation, level, integration=IntegrationType.MEAN):
        self._threshold = _check_number(self.name, "threshold", threshold)
        self._func = GetDirectionalViewMapDensityF1D(orientation, level, integration)

    def __call__(self, inter):
        return bool(self._func(inter) < self._threshold)

    def _evaluate_viewedges(self, ctx, idx):
        return self._func._viewedge_values(ctx.viewmap, idx) < self._threshold


class pyHighSteerableViewMapDensityUP1D(UnaryPredicate1D):  # noqa: N801 - Blender's name
    """The steerable view-map density along the element exceeds ``threshold``."""

    def __init__(self, threshold, level, integration=IntegrationType.MEAN):
        self._threshold = _check_number(self.name, "threshold", threshold)
        self._func = GetSteerableViewMapDensityF1D(level, integration)

    def __call__(self, inter):
        return bool(self._func(inter) > self._threshold)


class pyHighDirectionalViewMapDensityUP1D(UnaryPredicate1D):  # noqa: N801 - Blender's name
    """The density of one directional view map along the element exceeds ``threshold``."""

    def __init__(
        self, threshold, orientation, level, integration=IntegrationType.MEAN, sampling=2.0
    ):
        self._threshold = _check_number(self.name, "threshold", threshold)
        self._func = GetDirectionalViewMapDensityF1D(orientation, level, integration, sampling)

    def __call__(self, inter):
        return bool(self._func(inter) > self._threshold)

    def _evaluate_viewedges(self, ctx, idx):
        return self._func._viewedge_values(ctx.viewmap, idx) > self._threshold


class pyHighViewMapDensityUP1D(UnaryPredicate1D):  # noqa: N801 - Blender's name
    """The complete view-map density along the element exceeds ``threshold``."""

    def __init__(self, threshold, level, integration=IntegrationType.MEAN, sampling=2.0):
        self._threshold = _check_number(self.name, "threshold", threshold)
        self._func = GetCompleteViewMapDensityF1D(level, integration, sampling)

    def __call__(self, inter):
        return bool(self._func(inter) > self._threshold)

    def _evaluate_viewedges(self, ctx, idx):
        return self._func._viewedge_values(ctx.viewmap, idx) > self._threshold


class pyDensityFunctorUP1D(UnaryPredicate1D):  # noqa: N801 - Blender's name
    """The causal density along the element is below ``threshold`` scaled by where
    ``functor(inter)`` lies between ``funcmin`` and ``funcmax``."""

    def __init__(
        self, wsize, threshold, functor, funcmin=0.0, funcmax=1.0, integration=IntegrationType.MEAN
    ):
        self._threshold = _check_number(self.name, "threshold", threshold)
        self._functor = functor
        self._funcmin = _check_number(self.name, "funcmin", funcmin)
        self._funcmax = _check_number(self.name, "funcmax", funcmax)
        if self._funcmax == self._funcmin:
            raise StyleError(f"{self.name}: funcmin and funcmax must differ")
        self._func = DensityF1D(wsize, integration)

    def __call__(self, inter):
        k = (float(self._functor(inter)) - self._funcmin) / (self._funcmax - self._funcmin)
        return bool(self._func(inter) < self._threshold * k)


class pyZSmallerUP1D(UnaryPredicate1D):  # noqa: N801 - Blender's name
    """The element's projected depth (:class:`GetProjectedZF1D`) is below ``z``."""

    def __init__(self, z, integration=IntegrationType.MEAN):
        self._z = _check_number(self.name, "z", z)
        self._integration = IntegrationType(int(integration))
        self.func = GetProjectedZF1D(integration)

    def __call__(self, inter):
        return bool(self.func(inter) < self._z)

    def _evaluate_viewedges(self, ctx, idx):
        vm = ctx.viewmap
        return _viewedge_reduce(vm, idx, vm.sv_point2d[:, 2], self._integration) < self._z


def _end_viewvertex(p):
    """The ViewVertex an element's end point sits on (None when it sits on none)."""
    if isinstance(p, ViewVertex):
        return p
    if isinstance(p, SVertex):
        return p.viewvertex
    t = getattr(p, "t2d", 0.0)
    sv = p.first_svertex if t < 1.0 else p.second_svertex
    if sv is None or t not in (0.0, 1.0):
        return None
    return sv.viewvertex


class pyIsOccludedByUP1D(UnaryPredicate1D):  # noqa: N801 - Blender's name
    """The element lies on another shape than ``id``, and an end of it is a TVertex where
    a line of shape ``id`` passes (the shape ``id`` hides it there).

    Parameters
    ----------
    id : Id
        Blender compares it with the ViewEdges' ids; here, with their shapes' ids.
    """

    def __init__(self, id):  # noqa: A002 - Blender's argument name
        self._id = _as_id(self.name, id)

    def __call__(self, inter):
        if any(s.id == self._id for s in GetShapeF1D()(inter)):
            return False
        seq = inter.vertices_begin()._seq
        if seq is None or len(seq) == 0:
            return False
        for k in {0, len(seq) - 1}:
            vv = _end_viewvertex(seq.item(k))
            if isinstance(vv, TVertex):
                if any(ve.viewshape.id == self._id for ve, _ in vv.edges_begin()):
                    return True
        return False

    def _evaluate_viewedges(self, ctx, idx):
        """:meth:`__call__` on ViewEdges ``idx`` at once: their end SVertices' ViewVertices,
        and per TVertex whether an edge of shape ``id`` passes there."""
        from linework.style.elements import graph

        vm = ctx.viewmap
        idx = np.asarray(idx, np.int64)
        if len(idx) == 0 or vm.n_viewvertices == 0:
            return np.zeros(len(idx), bool)
        edge_hit = _id_matches_shape(vm, vm.ve_shape[vm.vv_edges], self._id)
        hits_before = np.concatenate([[0], np.cumsum(edge_hit)])
        off = vm.vv_edge_offsets
        vertex_hit = (hits_before[off[1:]] > hits_before[off[:-1]]) & (
            (vm.vv_nature & N.T_VERTEX) != 0
        )
        vv_of_sv = graph(vm).vv_of_sv
        line = vm.polyline_offsets
        ends = vm.polyline_svertices[np.stack([line[idx], line[idx + 1] - 1], axis=1)]
        vv = vv_of_sv[ends]  # (k, 2) the ViewVertex at each end, -1 for none
        at_end = np.where(vv >= 0, vertex_hit[np.maximum(vv, 0)], False).any(axis=1)
        own = _id_matches_shape(vm, vm.ve_shape[idx], self._id)
        return at_end & ~own


class pyIsInOccludersListUP1D(UnaryPredicate1D):  # noqa: N801 - Blender's name
    """One of the shapes in front of the element (:class:`GetOccludersF1D`) has Id ``id``."""

    def __init__(self, id):  # noqa: A002 - Blender's argument name
        self._id = _as_id(self.name, id)

    def __call__(self, inter):
        return any(s.id == self._id for s in GetOccludersF1D()(inter))

    def _evaluate_viewedges(self, ctx, idx):
        vm = ctx.viewmap
        return _occluders_match(vm, idx, lambda s, owner: _id_matches_shape(vm, s, self._id))


class pyIsOccludedByItselfUP1D(UnaryPredicate1D):  # noqa: N801 - Blender's name
    """The element's own shape is among the shapes in front of it."""

    def __init__(self):
        self.__func1 = GetOccludersF1D()
        self.__func2 = GetShapeF1D()

    def __call__(self, inter):
        own = {s.id for s in self.__func2(inter)}
        return any(s.id in own for s in self.__func1(inter))

    def _evaluate_viewedges(self, ctx, idx):
        vm = ctx.viewmap
        return _occluders_match(vm, idx, lambda s, owner: s == vm.ve_shape[owner])


class pyIsOccludedByIdListUP1D(UnaryPredicate1D):  # noqa: N801 - Blender's name
    """One of the shapes in front of the element has an Id in ``idlist``."""

    def __init__(self, idlist):
        self._idlist = [_as_id(self.name, i) for i in idlist]
        self.__func1 = GetOccludersF1D()

    def __call__(self, inter):
        ids = set(self._idlist)
        return any(s.id in ids for s in self.__func1(inter))

    def _evaluate_viewedges(self, ctx, idx):
        vm = ctx.viewmap

        def match(s, owner):
            out = np.zeros(len(s), bool)
            for ident in self._idlist:
                out |= _id_matches_shape(vm, s, ident)
            return out

        return _occluders_match(vm, idx, match)


class pyShapeIdListUP1D(UnaryPredicate1D):  # noqa: N801 - Blender's name
    """The element lies on a shape whose Id is in ``idlist``."""

    def __init__(self, idlist):
        self._funcs = tuple(ShapeUP1D(_as_id(self.name, i), 0) for i in idlist)

    def __call__(self, inter):
        return any(f(inter) for f in self._funcs)

    def _evaluate_viewedges(self, ctx, idx):
        out = np.zeros(len(idx), bool)
        for f in self._funcs:
            out |= f._evaluate_viewedges(ctx, idx)
        return out


class pyShapeIdUP1D(UnaryPredicate1D):  # noqa: N801 - Blender's name
    """The element lies on the shape of Id ``_id``."""

    def __init__(self, _id):
        self._id = _as_id(self.name, _id)

    def __call__(self, inter):
        return any(s.id == self._id for s in GetShapeF1D()(inter))

    def _evaluate_viewedges(self, ctx, idx):
        vm = ctx.viewmap
        return _id_matches_shape(vm, vm.ve_shape[idx], self._id)


class pyHighDensityAnisotropyUP1D(UnaryPredicate1D):  # noqa: N801 - Blender's name
    """The anisotropy of the view-map density along the element exceeds ``threshold``."""

    def __init__(self, threshold, level, sampling=2.0):
        self._l = _check_number(self.name, "threshold", threshold)
        self.func = pyDensityAnisotropyF1D(level, IntegrationType.MEAN, sampling)

    def __call__(self, inter):
        return bool(self.func(inter) > self._l)


class pyHighViewMapGradientNormUP1D(UnaryPredicate1D):  # noqa: N801 - Blender's name
    """The norm of the view-map density gradient along the element exceeds ``threshold``."""

    def __init__(self, threshold, l, sampling=2.0):  # noqa: E741 - Blender's argument name
        self._threshold = _check_number(self.name, "threshold", threshold)
        self._GetGradient = pyViewMapGradientNormF1D(l, IntegrationType.MEAN, sampling)

    def __call__(self, inter):
        return bool(self._GetGradient(inter) > self._threshold)


class pyDensityVariableSigmaUP1D(UnaryPredicate1D):  # noqa: N801 - Blender's name
    """The causal density along the element is below a threshold, both the threshold and
    the window growing linearly with ``functor(inter)`` from (lmin: tmin, sigmaMin) to
    (lmax: tmax, sigmaMax); the window is never below sigmaMin."""

    def __init__(self, functor, sigmaMin, sigmaMax, lmin, lmax, tmin, tmax,  # noqa: N803
                 integration=IntegrationType.MEAN, sampling=2.0):  # fmt: skip
        who = self.name
        self._functor = functor
        self._sigmaMin = _check_number(who, "sigmaMin", sigmaMin)
        self._sigmaMax = _check_number(who, "sigmaMax", sigmaMax)
        self._lmin = _check_number(who, "lmin", lmin)
        self._lmax = _check_number(who, "lmax", lmax)
        if self._lmax == self._lmin:
            raise StyleError(f"{who}: lmin and lmax must differ")
        self._tmin = _check_number(who, "tmin", tmin)
        self._tmax = _check_number(who, "tmax", tmax)
        self._integration = integration
        self._sampling = sampling

    def __call__(self, inter):
        r = float(self._functor(inter)) - self._lmin
        span = self._lmax - self._lmin
        sigma = (self._sigmaMax - self._sigmaMin) / span * r + self._sigmaMin
        t = (self._tmax - self._tmin) / span * r + self._tmin
        sigma = max(sigma, self._sigmaMin, 0.0)
        self._func = DensityF1D(sigma, self._integration, self._sampling)
        return bool(self._func(inter) < t)


class pyClosedCurveUP1D(UnaryPredicate1D):  # noqa: N801 - Blender's name
    """The element's first and last vertices have the same Id (a closed loop); for free
    stroke vertices, which have none, the same position."""

    def __call__(self, inter):
        g = _Geom(inter.vertices_begin()._seq)
        if g.n == 0:
            return False
        ends = np.array([0, g.n - 1])
        a, b, t = g.abt(ends)
        if g.vm is None or np.any(a < 0):
            p = g.xy(ends)
            return bool(np.all(p[0] == p[1]))
        return g.seq.item(0).id == g.seq.item(g.n - 1).id

    def _evaluate_viewedges(self, ctx, idx):
        vm = ctx.viewmap
        off = vm.polyline_offsets
        svs = vm.polyline_svertices
        idx = np.asarray(idx, np.int64)
        return svs[off[idx]] == svs[off[idx + 1] - 1]


# --- binary 1D predicates --------------------------------------------------------------------


def _value_of_func(self, inter):
    """The ``_value`` of a sorting predicate that compares a 1D function's values."""
    return self.func(inter)


class _GreaterValueBP1D(BinaryPredicate1D):
    """``inter1`` comes first when its value (``_value``) is greater than ``inter2``'s.

    Sorting knows these predicates: it evaluates ``_value`` once per element and sorts by it
    (stable, so ties keep their order, as a comparison sort with this predicate does) instead
    of evaluating the predicate twice per comparison.
    """

    def _value(self, inter):
        raise NotImplementedError

    def _values(self, inters):
        """``_value`` of each element, a list (a built-in integral over chains at once)."""
        func = getattr(self, "func", None)
        many = None
        if func is not None and type(self)._value is _value_of_func:
            many = integrate_vertices_many(func, inters)
        return many if many is not None else [self._value(x) for x in inters]

    def __call__(self, inter1, inter2):
        return bool(self._value(inter1) > self._value(inter2))


class TrueBP1D(BinaryPredicate1D):
    """Always true."""

    def __call__(self, inter1, inter2):
        return True


class FalseBP1D(BinaryPredicate1D):
    """Always false."""

    def __call__(self, inter1, inter2):
        return False


class AndBP1D(BinaryPredicate1D):
    """All of the binary 1D predicates hold."""

    def __init__(self, *predicates):
        self.predicates = _check_predicates(self.name, predicates, BinaryPredicate1D)

    def __call__(self, i1, i2):
        return all(bool(p(i1, i2)) for p in self.predicates)


class OrBP1D(BinaryPredicate1D):
    """One of the binary 1D predicates holds."""

    def __init__(self, *predicates):
        self.predicates = _check_predicates(self.name, predicates, BinaryPredicate1D)

    def __call__(self, i1, i2):
        return any(bool(p(i1, i2)) for p in self.predicates)


class NotBP1D(BinaryPredicate1D):
    """The negation of a binary 1D predicate."""

    def __init__(self, predicate):
        if not callable(predicate):
            raise StyleError(f"NotBP1D expects a BinaryPredicate1D, got {type(predicate).__name__}")
        self.predicate = predicate

    def __call__(self, i1, i2):
        return not self.predicate(i1, i2)


class Length2DBP1D(_GreaterValueBP1D):
    """``inter1`` is longer (in 2D) than ``inter2``: as a sort predicate, the longest first.

    Blender's documentation says "less than", but Blender 5.0 answers "greater than" (its
    C++ compares with ``>``); this follows what Blender does, so that sorted style modules
    draw in Blender's order.
    """

    def _value(self, inter):
        return inter.length_2d


class SameShapeIdBP1D(BinaryPredicate1D):
    """The two elements share a shape (by Id)."""

    def __call__(self, inter1, inter2):
        ids = {s.id for s in GetShapeF1D()(inter1)}
        return any(s.id in ids for s in GetShapeF1D()(inter2))


class ViewMapGradientNormBP1D(_GreaterValueBP1D):
    """The view-map gradient norm (:class:`GetViewMapGradientNormF1D`) is higher along
    ``inter1`` than along ``inter2``.

    Parameters
    ----------
    level : int
    integration_type : IntegrationType
    sampling : float
    """

    def __init__(self, level, integration_type=IntegrationType.MEAN, sampling=2.0):
        self._func = GetViewMapGradientNormF1D(level, integration_type, sampling)

    def _value(self, inter):
        return self._func(inter)


def _end_materials(inter):
    """Materials of the FEdges at the two ends of an element."""
    if isinstance(inter, ViewEdge):
        return [material_from_fedge(inter.first_fedge), material_from_fedge(inter.last_fedge)]
    g = _Geom(inter.vertices_begin()._seq)
    if g.n == 0 or g.vm is None:
        return [None]
    fe, _ = g.fedges_at(np.array([0, g.n - 1]))
    return [_material_of_fedge(g.vm, f, "priority") if f >= 0 else None for f in fe.tolist()]


class MaterialBP1D(BinaryPredicate1D):
    """The two elements have the same material (at the FEdges of their ends)."""

    def __call__(self, i1, i2):
        return len(set(_end_materials(i1)) | set(_end_materials(i2))) < 2


class pyZBP1D(_GreaterValueBP1D):  # noqa: N801 - Blender's name
    """``i1`` has a greater Z 3D coordinate (:class:`GetZF1D`) than ``i2``."""

    def __init__(self, iType=IntegrationType.MEAN):  # noqa: N803 - Blender's argument name
        self.func = GetZF1D(iType)

    _value = _value_of_func


class pyProjectedXBP1D(_GreaterValueBP1D):  # noqa: N801 - Blender's name
    """``i1`` has a greater projected X than ``i2``."""

    def __init__(self, iType=IntegrationType.MEAN):  # noqa: N803 - Blender's argument name
        self.func = GetProjectedXF1D(iType)

    _value = _value_of_func


class pyProjectedYBP1D(_GreaterValueBP1D):  # noqa: N801 - Blender's name
    """``i1`` has a greater projected Y than ``i2``."""

    def __init__(self, iType=IntegrationType.MEAN):  # noqa: N803 - Blender's argument name
        self.func = GetProjectedYF1D(iType)

    _value = _value_of_func


class pyZDiscontinuityBP1D(_GreaterValueBP1D):  # noqa: N801 - Blender's name
    """``i1`` has a greater depth discontinuity (:class:`ZDiscontinuityF1D`) than ``i2``."""

    def __init__(self, iType=IntegrationType.MEAN):  # noqa: N803 - Blender's argument name
        self._GetZDiscontinuity = ZDiscontinuityF1D(iType)

    def _value(self, inter):
        return self._GetZDiscontinuity(inter)


class pyLengthBP1D(_GreaterValueBP1D):  # noqa: N801 - Blender's name
    """``i1`` is longer (in 2D) than ``i2``."""

    def _value(self, inter):
        return inter.length_2d


class pySilhouetteFirstBP1D(BinaryPredicate1D):  # noqa: N801 - Blender's name
    """Of two elements of one shape: a silhouette goes with a silhouette, any other with
    the same nature (false for elements of different shapes)."""

    def __call__(self, inter1, inter2):
        if not SameShapeIdBP1D()(inter1, inter2):
            return False
        if int(inter1.nature) & N.SILHOUETTE:
            return bool(int(inter2.nature) & N.SILHOUETTE)
        return int(inter1.nature) == int(inter2.nature)


class pyNatureBP1D(BinaryPredicate1D):  # noqa: N801 - Blender's name
    """The two elements share a nature bit."""

    def __call__(self, inter1, inter2):
        return bool(int(inter1.nature) & int(inter2.nature))


class pyViewMapGradientNormBP1D(BinaryPredicate1D):  # noqa: N801 - Blender's name
    """``i1`` has a higher view-map gradient norm (:class:`pyViewMapGradientNormF1D`)."""

    def __init__(self, l, sampling=2.0):  # noqa: E741 - Blender's argument name
        self._GetGradient = pyViewMapGradientNormF1D(l, IntegrationType.MEAN, sampling)

    def __call__(self, i1, i2):
        return bool(self._GetGradient(i1) > self._GetGradient(i2))


class pyShuffleBP1D(BinaryPredicate1D):  # noqa: N801 - Blender's name
    """A random order: each comparison draws two numbers from the context's generator."""

    def __call__(self, inter1, inter2):
        rng = current_context().rng
        return bool(rng.uniform() < rng.uniform())


__all__ = [
    "AndBP1D", "AndUP1D", "BinaryPredicate1D", "ContourUP1D", "Curvature2DAngleF0D",
    "CurveNatureF1D", "DensityF1D", "DensityLowerThanUP1D", "EqualToChainingTimeStampUP1D",
    "EqualToTimeStampUP1D", "ExternalContourUP1D", "FalseBP1D", "FalseUP0D", "FalseUP1D",
    "GetCompleteViewMapDensityF1D", "GetCurvilinearAbscissaF0D",
    "GetDirectionalViewMapDensityF1D", "GetOccludersF1D", "GetProjectedXF1D", "GetProjectedYF1D",
    "GetProjectedZF1D", "GetShapeF1D", "GetSteerableViewMapDensityF1D", "GetZF1D", "Id",
    "IntegrationType", "Interface0DIterator", "Length2DBP1D", "MaterialBP1D", "Nature",
    "NotBP1D", "NotUP1D", "ObjectNamesUP1D", "OrBP1D", "OrUP1D", "QuantitativeInvisibilityF0D",
    "QuantitativeInvisibilityRangeUP1D", "QuantitativeInvisibilityUP1D", "SameShapeIdBP1D",
    "ShapeUP1D", "TVertex", "TrueBP1D", "TrueUP0D", "TrueUP1D", "UnaryPredicate0D",
    "UnaryPredicate1D", "ViewMapGradientNormBP1D", "WithinImageBoundaryUP1D",
    "ZDiscontinuityF1D", "material_from_fedge", "pyBackTVertexUP0D", "pyClosedCurveUP1D",
    "pyCurvilinearLengthF0D", "pyDensityAnisotropyF1D", "pyDensityFunctorUP1D",
    "pyDensityUP1D", "pyDensityVariableSigmaUP1D", "pyHighDensityAnisotropyUP1D",
    "pyHighDirectionalViewMapDensityUP1D", "pyHighSteerableViewMapDensityUP1D",
    "pyHighViewMapDensityUP1D", "pyHighViewMapGradientNormUP1D", "pyHigherCurvature2DAngleUP0D",
    "pyHigherLengthUP1D", "pyHigherNumberOfTurnsUP1D", "pyIsInOccludersListUP1D",
    "pyIsOccludedByIdListUP1D", "pyIsOccludedByItselfUP1D", "pyIsOccludedByUP1D",
    "pyLengthBP1D", "pyLowDirectionalViewMapDensityUP1D", "pyLowSteerableViewMapDensityUP1D",
    "pyNFirstUP1D", "pyNatureBP1D", "pyNatureUP1D", "pyParameterUP0D", "pyParameterUP0DGoodOne",
    "pyProjectedXBP1D", "pyProjectedYBP1D", "pyShapeIdListUP1D", "pyShapeIdUP1D",
    "pyShuffleBP1D", "pySilhouetteFirstBP1D", "pyUEqualsUP0D", "pyVertexNatureUP0D",
    "pyViewMapGradientNormBP1D", "pyViewMapGradientNormF1D", "pyZBP1D", "pyZDiscontinuityBP1D",
    "pyZSmallerUP1D",
]  # fmt: skip
