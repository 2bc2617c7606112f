"""``freestyle.shaders``: stroke shaders (geometry, thickness, colour, marks).

Every shader works on the stroke's arrays (``stroke.points``, ``stroke.thickness_array``,
``stroke.color_array``, ``stroke.alpha_array``, ``stroke.curvilinear_abscissa()``) where it
can. Thickness is (right, left); a thickness ``t`` given to a shader is split evenly, ``t / 2``
on each side, as in Freestyle. Every random choice comes from the running style module's
generator (``current_context().rng``), so that one ``--seed`` gives one drawing.

Shaders run on any stroke, even an empty or a one-vertex one: those they cannot change they
leave as they are (where Blender's Python shaders would raise IndexError or
ZeroDivisionError).

Where this differs from Blender 5.0 on purpose:

- ``BlenderTextureShader`` has no Blender texture to apply: it records its argument on the
  stroke (``stroke.blender_texture``; a string also becomes ``stroke.texture``).
- ``BezierCurveShader`` fits cubic pieces as Freestyle does (Schneider's algorithm, whose
  error bound Freestyle compares with squared distances) and samples each piece 12 times;
  the new vertices take the attributes at their fraction of the stroke's length.
- ``PolygonalizationShader`` cuts the stroke into straight pieces as Freestyle does and puts
  each vertex on its piece at its fraction of the piece's length. Freestyle places it at its
  fraction of the whole stroke's length, shifted sideways by the piece's error, which bunches
  the vertices of a piece together and draws lines that are not the pieces.
- ``SmoothingShader`` also smooths a closed stroke across its seam (Freestyle only moves the
  seam along its normal).
- The noise shaders use value noise drawn from the context's generator, not Freestyle's
  global table; ``ThicknessNoiseShader`` keeps the thickness at or above 0;
  ``pyRandomColorShader`` draws its colour from the context's generator (Blender sets
  ``random.seed = s``, which seeds nothing).
- Cap shaders extend each end by the stroke's half-thickness there, a round cap being a half
  disc of that radius (Blender's reaches a whole thickness out, its tip flattened);
  ``pyHLRShader`` starts from the visibility of the first segment;
  ``pySLERPThicknessShader`` divides by ``sin(omega)`` as slerp does (Blender's ``sinh``);
  ``pyBluePrint*Shader`` remove every vertex left over (Blender keeps one stray vertex).
"""

from __future__ import annotations

import math
import os
from math import pi

import numpy as np

from linework.errors import StyleError
from linework.freestyle import bezier_fit
from linework.freestyle import functions as _functions
from linework.freestyle.functions import (
    Curvature2DAngleF0D,
    DensityF0D,
    GetProjectedZF0D,
    MaterialF0D,  # noqa: F401 - freestyle.shaders has it in Blender's API
    Normal2DF0D,
    Orientation2DF1D,
    ZDiscontinuityF0D,
)
from linework.freestyle.predicates import pyUEqualsUP0D, pyVertexNatureUP0D
from linework.freestyle.types import (
    Interface0DIterator,
    Nature,
    Noise,
    StrokeAttribute,
    StrokeShader,
    StrokeVertex,
    StrokeVertexIterator,
)
from linework.freestyle.utils import BoundingBox, bound, pairwise, phase_to_direction
from linework.style import context as _context
from linework.style import curve as _curve
from linework.style.batch import rebuild_many
from linework.style.vector import Vector, as_array

# --- helpers on arrays ---------------------------------------------------------------------


def _rng():
    """The running style module's generator (a fixed one outside a style module)."""
    ctx = _context._current
    return ctx.rng if ctx is not None else np.random.default_rng(0)


def _num(owner, what, value):
    """``value`` as a float, or a StyleError that names the shader and the argument."""
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise StyleError(f"{owner}: {what} must be a number, got {value!r}") from None
    if not math.isfinite(out):
        raise StyleError(f"{owner}: {what} must be finite, got {value!r}")
    return out


def _int(owner, what, value):
    return int(round(_num(owner, what, value)))


def _unit(v):
    """Rows of ``v`` (ndarray of shape (n, d)) scaled to length 1; zero rows stay zero."""
    norm = np.linalg.norm(v, axis=-1, keepdims=True)
    return np.divide(v, norm, out=np.zeros_like(v), where=norm > 0)


def _perp(v):
    """Rows of ``v`` (n, 2) turned by +90 degrees (the left side of the direction)."""
    return np.stack([-v[..., 1], v[..., 0]], axis=-1)


def _tangents(p):
    """Unit tangent at each point of a polyline (n, 2): mean of the unit edges around it.

    As Freestyle's VertexOrientation2DF0D: the sum of the unit incoming and outgoing edge
    directions, normalised; an end uses its one edge.
    """
    t = np.zeros_like(p)
    if len(p) >= 2:
        d = _unit(np.diff(p, axis=0))
        t[:-1] += d
        t[1:] += d
    return _unit(t)


def _normals(p):
    """Unit 2D normal (left of the direction of travel) at each point, shape (n, 2)."""
    return _perp(_tangents(p))


def _index_param(n):
    """i / (n - 1) for i in 0..n-1 (0 for a single vertex), shape (n,)."""
    return np.arange(n) / (n - 1) if n > 1 else np.zeros(n)


def _index_params(counts):
    """:func:`_index_param` of strokes of ``counts`` vertices, concatenated, shape
    (sum(counts),) (the same divisions)."""
    counts = np.asarray(counts, np.int64)
    place = np.arange(int(counts.sum())) - np.repeat(np.cumsum(counts) - counts, counts)
    n = np.repeat(counts, counts)
    return np.divide(place, n - 1, out=np.zeros(len(place)), where=n > 1)


def _many_form(shader, cls, many):
    """``many`` (a shader's shade_many) unless a subclass changed ``shade``: then None, so
    that each stroke goes through its own ``shade``."""
    return many if type(shader).shade is cls.shade else None


def _set_thickness(stroke, total):
    """Give each vertex ``total`` (shape (n,) or scalar), split evenly between its sides."""
    stroke.thickness_array[:] = np.asarray(total, float).reshape(-1, 1) / 2.0


def _projected_z(stroke):
    """Projected depth of each vertex from the SVertices it lies between, shape (n,)."""
    vm = stroke._vm
    n = len(stroke)
    if vm is None or n == 0:
        return np.zeros(n)
    a = np.maximum(stroke._a, 0)
    b = np.where(stroke._b >= 0, stroke._b, a)
    za, zb = vm.sv_point2d[a, 2], vm.sv_point2d[b, 2]
    return za + stroke._t * (zb - za)


def _segment_fedges(stroke):
    """The FEdge joining each vertex of a stroke to the next, -1 for none, shape (n - 1,).

    As ``StrokeVertex.get_fedge``: the SVertices each vertex lies between (first, then
    second) are tried in pairs, the first FEdge found wins.
    """
    from linework.freestyle.functions import _lookup

    a, b = np.asarray(stroke._a, np.int64), np.asarray(stroke._b, np.int64)
    out = np.full(max(len(a) - 1, 0), -1, np.int64)
    if len(out) == 0:
        return out
    look = _lookup(stroke._vm)
    for u, v in ((a[:-1], a[1:]), (a[:-1], b[1:]), (b[:-1], a[1:]), (b[:-1], b[1:])):
        miss = out < 0
        if not miss.any():
            break
        out[miss] = look.find(u[miss], v[miss])
    return out


def _view_vertex_mask(stroke):
    """Which vertices of a stroke sit on a ViewVertex, shape (n,) bool."""
    g = _functions._Geom(stroke._vertex_sequence())
    return (g.natures(np.arange(len(stroke))) & int(Nature.VIEW_VERTEX)) != 0


def _nature_at(stroke, k):
    """The Nature of vertex ``k`` (0 for a stroke outside any view map)."""
    if stroke._vm is None or stroke._a[k] < 0:
        return 0
    return int(stroke[k].nature)


def _rebuild(stroke, seg, w):
    """Give the stroke new samples, interpolated between its current ones.

    New sample ``k`` lies at ``w[k]`` between old samples ``seg[k]`` and ``seg[k] + 1``; every
    per-sample array (position, thickness, colour, alpha, visibility, extra attributes) is
    interpolated, visibility taken from the nearer sample. A new sample that is exactly an old
    one keeps that vertex's identity (the first time it appears).

    Parameters
    ----------
    stroke : Stroke
    seg : ndarray of shape (m,), int
    w : ndarray of shape (m,), float in [0, 1]
    """
    n = len(stroke)
    seg = np.asarray(seg, np.int64).reshape(-1)
    w = np.asarray(w, float).reshape(-1)
    if n == 0:
        return
    i0 = np.clip(seg, 0, n - 1)
    i1 = np.minimum(i0 + 1, n - 1)
    w = np.where(i1 == i0, 0.0, np.clip(w, 0.0, 1.0))

    def lerp(arr):
        if arr.dtype == bool:
            return np.where(w < 0.5, arr[i0], arr[i1])
        shape = (-1,) + (1,) * (arr.ndim - 1)
        return arr[i0] + w.reshape(shape) * (arr[i1] - arr[i0])

    new = {name: lerp(arr) for name, arr in stroke._arr.items()}
    extra = {name: lerp(arr) for name, arr in stroke._extra.items()}
    a, b, t = stroke._a, stroke._b, stroke._t
    near = np.where(w < 0.5, i0, i1)
    # between two samples on one pair of SVertices the 2D parameter interpolates exactly;
    # between a sample and the next on the following FEdge the new one lies on the FEdge
    # leading on from the first (its pair, towards its B end: what the FEdge, the QI and the
    # nature of the new sample are read from); otherwise the nearer sample's point stands in
    same = (a[i0] == a[i1]) & (b[i0] == b[i1])
    leads = ~same & (b[i0] >= 0) & (t[i0] < 1.0)
    new_t = np.where(
        same, t[i0] + w * (t[i1] - t[i0]), np.where(leads, t[i0] + w * (1.0 - t[i0]), t[near])
    )
    near = np.where(same | leads, i0, near)
    exact = np.where(w == 0.0, i0, np.where(w == 1.0, i1, -1))
    uid = np.full(len(seg), -1, np.int64)
    hit = np.nonzero(exact >= 0)[0]
    if len(hit):
        _, first = np.unique(exact[hit], return_index=True)
        keep = hit[first]  # the first new sample that is each old one keeps its identity
        uid[keep] = stroke._uid[exact[keep]]
    fresh = uid < 0
    uid[fresh] = _curve._fresh_uids(int(fresh.sum()))
    stroke._arr = new
    stroke._extra = extra
    stroke._a, stroke._b, stroke._t = a[near].copy(), b[near].copy(), new_t
    stroke._uid = uid
    stroke._structure_changed()


def _keep(stroke, index):
    """Keep only the samples ``index`` (in that order)."""
    index = np.asarray(index, np.int64)
    _rebuild(stroke, index, np.zeros(len(index)))


def _drop_repeats(stroke, epsilon=1e-6):
    """Remove each vertex that lies within ``epsilon`` of the one before it."""
    p = stroke.points
    if len(p) < 2:
        return
    keep = np.ones(len(p), bool)
    keep[1:] = np.linalg.norm(np.diff(p, axis=0), axis=1) > epsilon
    if not keep.all():
        _keep(stroke, np.nonzero(keep)[0])


def _resample_every(stroke, spacing):
    """Freestyle's ``Stroke.resample(float)``: add vertices every ``spacing`` pixels.

    Inside each segment longer than ``spacing`` new vertices go at multiples of ``spacing``
    from its start (up to 99 % of it); the stroke's vertices stay. As in Freestyle, nothing
    happens unless ``spacing`` is finer than the stroke's sampling so far.
    """
    current = stroke._sampling if stroke._sampling > 0 else math.inf
    if not 0 < spacing < current:
        return
    stroke._sampling = spacing
    n = len(stroke)
    if n < 2:
        return
    length = np.diff(stroke._abscissa())
    ratio = np.divide(0.99 * length, spacing)
    inserts = np.where(length > spacing, np.ceil(ratio).astype(np.int64) - 1, 0)
    seg = np.repeat(np.arange(n - 1), inserts + 1)
    k = np.arange(len(seg)) - np.repeat(np.cumsum(inserts + 1) - (inserts + 1), inserts + 1)
    w = np.divide(k * spacing, length[seg], out=np.zeros(len(seg)), where=length[seg] > 0)
    _rebuild(stroke, np.concatenate([seg, [n - 1]]), np.concatenate([w, [0.0]]))


def _at_abscissa(stroke, s):
    """(segment, weight) of the points at arc lengths ``s`` (shape (m,)) of the stroke."""
    acc = stroke._abscissa()
    n = len(acc)
    if n < 2:
        return np.zeros(len(s), np.int64), np.zeros(len(s))
    seg = np.clip(np.searchsorted(acc, s, side="right") - 1, 0, n - 2)
    length = acc[seg + 1] - acc[seg]
    w = np.divide(s - acc[seg], length, out=np.zeros(len(s)), where=length > 0)
    return seg, np.clip(w, 0.0, 1.0)


def _end_direction(p, end):
    """Unit direction out of the stroke at its first (end=0) or last (end=-1) vertex.

    The nearest vertex that is not on top of the end gives it (zero if there is none).
    """
    q = p if end == 0 else p[::-1]
    d = q[0] - q[1:]
    far = np.nonzero(np.abs(d).sum(1) > 0)[0]
    if not len(far):
        return np.zeros(2)
    v = d[far[0]]
    return v / np.linalg.norm(v)


def _reciprocal(x, out, plain):
    """1 / x into ``out``; where x is 0, 1 (``plain``: x has no zero)."""
    if plain:
        np.divide(1.0, x, out=out)
    else:
        np.divide(1.0, np.where(x > 0, x, 1.0), out=out)


def _linear_filter():
    """scipy's linear filter ``f(b, a, x)`` along the last axis: its compiled core where scipy
    has it (lfilter's checks cost more than the filter on short strokes), else lfilter."""
    core = getattr(_sigtools(), "_linear_filter", None)
    if core is None:  # pragma: no cover - another scipy
        from scipy.signal import lfilter

        return lfilter
    return lambda b, a, x: core(b, a, x, -1)


def _sigtools():
    """scipy.signal's compiled ``_sigtools`` module, or None.

    Importing ``scipy.signal`` imports all of its submodules, half a second; its compiled
    core alone loads in a millisecond. It is loaded from scipy's folder under its own name,
    so that a later ``import scipy.signal`` finds it and uses the same module.
    """
    import importlib.machinery
    import importlib.util
    import sys

    name = "scipy.signal._sigtools"
    if name in sys.modules:
        return sys.modules[name]
    scipy_spec = importlib.util.find_spec("scipy")
    for folder in scipy_spec.submodule_search_locations or ():
        for suffix in importlib.machinery.EXTENSION_SUFFIXES:
            path = os.path.join(folder, "signal", "_sigtools" + suffix)
            if not os.path.exists(path):
                continue
            try:
                spec = importlib.util.spec_from_file_location(name, path)
                module = importlib.util.module_from_spec(spec)
                spec.loader.exec_module(module)
            except ImportError:  # pragma: no cover - then through scipy.signal
                break
            sys.modules[name] = module
            return module
    try:  # pragma: no cover - a scipy laid out otherwise
        from scipy.signal import _sigtools

        return _sigtools
    except ImportError:  # pragma: no cover
        return None


def _stop(x, sigma):
    """Edge-stopping weight exp(-x^2 / sigma^2); 1 everywhere when sigma is 0."""
    if sigma == 0.0:
        return np.ones_like(x)
    return np.exp(-(x * x) / (sigma * sigma))


class _ValueNoise:
    """1D value noise as Freestyle's PseudoNoise: 512 random values in [-1, 1], one per unit
    of the lattice coordinate (which wraps round), interpolated linearly or smoothly.

    The values are drawn from the running style module's generator when the noise is made,
    as Freestyle draws its table from its seed.
    """

    SIZE = 512

    def __init__(self):
        self._values = _rng().uniform(-1.0, 1.0, self.SIZE)

    def noise(self, x, smooth=True):
        """Noise at lattice coordinates ``x`` (ndarray), about [-1, 1].

        Smooth noise interpolates four values with a windowed sinc (Lanczos, a = 2), weights
        normalised; linear noise interpolates two.
        """
        i = np.floor(x)
        t = x - i
        i = i.astype(np.int64)
        v = self._values
        if not smooth:
            v1, v2 = v[i % self.SIZE], v[(i + 1) % self.SIZE]
            return v1 + t * (v2 - v1)
        total = np.zeros_like(t)
        weights = np.zeros_like(t)
        for j in (-1, 0, 1, 2):
            d = j - t
            w = np.sinc(d) * np.sinc(d / 2.0)  # zero outside |d| < 2, and d stays within it
            total = total + w * v[(i + j) % self.SIZE]
            weights = weights + w
        return total / weights

    def turbulence(self, x, octaves, smooth=True):
        """Octaves of noise at frequencies 1, 1/2, 1/4 … with amplitudes 1, 1/2, 1/4 …"""
        out = np.zeros_like(np.asarray(x, float))
        k = 1.0
        for _ in range(max(int(octaves), 1)):
            out = out + k * self.noise(x * k, smooth)
            k *= 0.5
        return out


def _turbulence1(noise, x, freq, amp, octaves):
    """Noise.turbulence1 over an array of floats (same values, vectorised)."""
    out = np.zeros_like(x)
    f, a = float(freq), float(amp)
    for _ in range(max(int(octaves), 1)):
        out = out + a * np.abs(noise._noise1(x * f))
        f *= 2.0
        a *= 0.5
    return out


def _turbulence2(noise, p, freq, amp, octaves):
    """Noise.turbulence2 over an (n, 2) array of points, shape (n,)."""
    out = np.zeros(len(p))
    f, a = float(freq), float(amp)
    for _ in range(max(int(octaves), 1)):
        out = out + a * np.abs(noise._noise2(p * f))
        f *= 2.0
        a *= 0.5
    return out


def _along(func, stroke):
    """Values of the 0D function ``func`` at every vertex of ``stroke``.

    Returns
    -------
    ndarray of shape (n,) or (n, d)
    """
    n = len(stroke)
    it = Interface0DIterator(stroke)
    geom, values = getattr(_functions, "_Geom", None), getattr(func, "_values", None)
    if geom is not None and values is not None:  # the functions' whole-element evaluation
        return np.asarray(values(geom.of(it, func.name), np.arange(n)), float)
    out = [func(it) for _ in it]
    return np.array([as_array(v) if isinstance(v, Vector) else float(v) for v in out])


def _polygon_corners_many(p, offsets, tolerance):
    """The corners of Freestyle's polygonal approximation of many polylines at once.

    From the piece joining a polyline's first and last vertices, a piece of more than two
    vertices whose vertices stray farther than ``tolerance`` from its chord is cut in two at
    its middle vertex (by count), until every piece fits. All polylines' pieces that still
    need the test are tested in the same round.

    Parameters
    ----------
    p : ndarray of shape (N, 2)
        The polylines' vertices, concatenated.
    offsets : ndarray of shape (S + 1,), int
        Polyline ``i`` is ``p[offsets[i]:offsets[i + 1]]``, of at least 2 vertices.
    tolerance : float

    Returns
    -------
    ndarray of shape (N,), bool
        Whether each vertex is a corner.
    """
    offsets = np.asarray(offsets, np.int64)
    corner = np.zeros(len(p), bool)
    corner[offsets[:-1]] = corner[offsets[1:] - 1] = True
    i, j = offsets[:-1], offsets[1:] - 1
    while len(i):
        wide = j - i >= 2
        i, j = i[wide], j[wide]
        if not len(i):
            break
        # the vertices i .. j - 1 of every piece, against its chord
        counts = j - i
        piece = np.repeat(np.arange(len(i)), counts)
        first = np.cumsum(counts) - counts
        rows = i[piece] + (np.arange(int(counts.sum())) - first[piece])
        ab = p[j] - p[i]
        den = (ab * ab).sum(axis=1)
        q = p[rows] - p[i][piece]
        along = (q * ab[piece]).sum(axis=1)
        t = np.clip(np.divide(along, den[piece], out=np.zeros(len(q)), where=den[piece] > 0),
                    0.0, 1.0)  # fmt: skip
        gap = np.linalg.norm(q - t[:, None] * ab[piece], axis=1)
        cut = np.maximum.reduceat(gap, first) > tolerance
        i, j = i[cut], j[cut]
        m = i + (j - i) // 2
        corner[m] = True
        i, j = np.r_[i, m], np.r_[m, j]
    return corner


# --- Freestyle's C++ shaders: geometry ---------------------------------------------------------


class SamplingShader(StrokeShader):
    """Add vertices every ``sampling`` pixels along each segment (the vertices stay).

    As Freestyle's resampling: new vertices at multiples of ``sampling`` from each segment's
    start, and nothing when the stroke is already sampled as finely.

    Parameters
    ----------
    sampling : float
    """

    def __init__(self, sampling=5.0):
        self._sampling = _num("SamplingShader", "sampling", sampling)

    def shade(self, stroke):
        _resample_every(stroke, self._sampling)
        stroke.update_length()

    def shade_many(self, strokes):
        """The same on many strokes in one pass (see :mod:`linework.style.batch`)."""
        from linework.style.batch import resample_every

        resample_every(strokes, self._sampling)


class BackboneStretcherShader(StrokeShader):
    """Move both end vertices outwards by ``amount`` pixels, along v(1)v(0) and v(n-1)v(n).

    Parameters
    ----------
    amount : float
    """

    def __init__(self, amount=2.0):
        self._amount = _num("BackboneStretcherShader", "amount", amount)

    def shade(self, stroke):
        p = stroke.points
        if len(p) < 2 or stroke.length_2d <= 1e-6:
            return
        first, last = _end_direction(p, 0), _end_direction(p, -1)
        p[0] += self._amount * first
        p[-1] += self._amount * last
        stroke.update_length()

    @property
    def shade_many(self):
        return _many_form(self, BackboneStretcherShader, self._shade_many)

    def _shade_many(self, strokes):
        """:meth:`shade` on many strokes: every end's direction found at once."""
        batch = [st for st in strokes if len(st) >= 2 and st.length_2d > 1e-6]
        if not batch:
            return
        counts = np.array([len(st) for st in batch], np.int64)
        ends = np.cumsum(counts)
        starts = ends - counts
        p = np.concatenate([st.points for st in batch])
        owner = np.repeat(np.arange(len(batch)), counts)
        out = []
        for end, step in ((starts, 1), (ends - 1, -1)):
            # the nearest vertex not on top of the end gives its direction (as _end_direction)
            d = p[end][owner] - p
            away = np.flatnonzero(np.abs(d).sum(axis=1) > 0)
            order = away if step == 1 else away[::-1]
            who, first = np.unique(owner[order], return_index=True)
            v = np.zeros((len(batch), 2))
            v[who] = d[order[first]]
            norm = np.linalg.norm(v, axis=1, keepdims=True)
            out.append(np.divide(v, norm, out=np.zeros_like(v), where=norm > 0))
        for k, st in enumerate(batch):
            q = st.points
            q[0] += self._amount * out[0][k]
            q[-1] += self._amount * out[1][k]
            st.update_length()


class TipRemoverShader(StrokeShader):
    """Remove the vertices closer than ``tip_length`` to either end (arc length).

    The stroke is then resampled back to its vertex count, and the vertices get the old
    attributes in order, as in Freestyle. Strokes of fewer than 4 vertices, or that would keep
    fewer than 2, are left alone.

    Parameters
    ----------
    tip_length : float
    """

    def __init__(self, tip_length):
        self._length = _num("TipRemoverShader", "tip_length", tip_length)

    def shade(self, stroke):
        _remove_tips(stroke, self._length)


def _remove_tips(stroke, length):
    n = len(stroke)
    if n < 4:
        return
    s = stroke._abscissa()
    total = s[-1]
    keep = (s >= length) & (total - s >= length)
    if keep.sum() < 2:
        return
    old = {k: stroke._arr[k].copy() for k in ("thickness", "color", "alpha", "visible")}
    old_extra = {k: v.copy() for k, v in stroke._extra.items()}
    _keep(stroke, np.nonzero(keep)[0])
    stroke.resample(n)
    m = min(n, len(stroke))
    for k, v in old.items():
        stroke._arr[k][:m] = v[:m]
    for k, v in old_extra.items():
        if k in stroke._extra:
            stroke._extra[k][:m] = v[:m]
    stroke.update_length()


class BezierCurveShader(StrokeShader):
    """Replace the backbone by a piecewise cubic Bézier approximation of it.

    The pieces are fitted as in Freestyle (Schneider's algorithm; ``error`` bounds the
    squared distance of the stroke's vertices to the curve, so the default 4.0 allows 2 px)
    and each is sampled 12 times, so the stroke gets ``1 + 12 * pieces`` vertices, whose
    attributes are interpolated from the old stroke at the same fraction of the length. The
    end points stay where they are. Strokes of fewer than 4 vertices are left alone.

    Parameters
    ----------
    error : float
    """

    SAMPLES_PER_PIECE = 12

    def __init__(self, error=4.0):
        self._error = _num("BezierCurveShader", "error", error)

    def shade(self, stroke):
        self.shade_many([stroke])

    def shade_many(self, strokes):
        """Fit every stroke's pieces together (:func:`bezier_fit.fit_many`), then give each
        stroke its new samples; a stroke shaded alone takes this same path."""
        batch, runs = [], []
        for stroke in strokes:
            if len(stroke) < 4:
                continue
            p = stroke.points
            keep = np.ones(len(p), bool)
            keep[1:] = np.abs(np.diff(p, axis=0)).max(1) >= 1e-6
            if keep.sum() >= 2:
                batch.append(stroke)
                runs.append(p[keep])
        if not batch:
            return
        sizes = np.array([len(r) for r in runs], np.int64)
        ctrl, counts = bezier_fit.fit_many(
            np.concatenate(runs), np.r_[0, np.cumsum(sizes)], max(self._error, 1e-12)
        )
        k = self.SAMPLES_PER_PIECE
        basis = np.stack(bezier_fit.bernstein(np.arange(1, k + 1) / k), axis=1)  # (k, 4)
        samples = basis @ ctrl  # (pieces, k, 2)
        # each stroke's curve: its first piece's start, then every piece's samples
        first_piece = np.cumsum(counts) - counts
        curve_sizes = 1 + k * counts
        curve_ends = np.cumsum(curve_sizes)
        curve_starts = curve_ends - curve_sizes
        curve = np.empty((int(curve_ends[-1]), 2))
        heads = np.zeros(len(curve), bool)
        heads[curve_starts] = True
        curve[heads] = ctrl[first_piece, 0]
        curve[~heads] = samples.reshape(-1, 2)
        # each new vertex takes the attributes at its fraction of the length
        step = np.zeros(len(curve))
        step[1:] = np.linalg.norm(curve[1:] - curve[:-1], axis=1)
        step[curve_starts] = 0.0
        s_new = np.cumsum(step)
        s_new -= np.repeat(s_new[curve_starts], curve_sizes)
        total = np.repeat(s_new[curve_ends - 1], curve_sizes)
        place = np.arange(len(curve)) - np.repeat(curve_starts, curve_sizes)
        by_index = place / np.repeat(curve_sizes - 1, curve_sizes)
        frac = np.divide(s_new, total, out=by_index, where=total > 0)
        segs, weights = [], []
        for stroke, lo, hi in zip(batch, curve_starts.tolist(), curve_ends.tolist(),
                                  strict=True):  # fmt: skip
            seg, w = _at_abscissa(stroke, frac[lo:hi] * stroke.length_2d)
            segs.append(seg)
            weights.append(w)
        rebuild_many(batch, np.concatenate(segs), np.concatenate(weights), curve_sizes)
        curves = np.split(curve, curve_ends[:-1])
        for stroke, curve in zip(batch, curves, strict=True):
            stroke.points[:] = curve
            stroke.update_length()


class PolygonalizationShader(StrokeShader):
    """Make the stroke polygonal: straight pieces that stay within ``error`` pixels of it.

    Starting from the line joining the first and last vertices, a piece is split at its
    middle vertex while some vertex lies farther than ``error`` from it (as Freestyle does);
    every vertex is then moved onto its piece, at its fraction of the piece's arc length.

    Parameters
    ----------
    error : float
    """

    def __init__(self, error):
        self._error = _num("PolygonalizationShader", "error", error)

    def shade(self, stroke):
        self.shade_many([stroke])

    def shade_many(self, strokes):
        """Every stroke's corners found together (:func:`_polygon_corners_many`), then each
        vertex moved onto its piece; a stroke shaded alone takes this same path."""
        batch = [st for st in strokes if len(st) >= 3]
        if not batch:
            return
        counts = np.array([len(st) for st in batch], np.int64)
        ends = np.cumsum(counts)
        starts = ends - counts
        p = np.concatenate([st.points for st in batch])
        s = np.concatenate([st._abscissa() for st in batch])
        corner = _polygon_corners_many(p, np.r_[0, ends], self._error)
        idx = np.arange(len(p))
        # each vertex's piece: from the last corner at or before it (before it, for a
        # stroke's last vertex) to the corner after that one
        at_or_before = np.maximum.accumulate(np.where(corner, idx, -1))
        k0 = at_or_before.copy()
        k0[ends - 1] = at_or_before[ends - 2]
        after = np.minimum.accumulate(np.where(corner, idx, len(p))[::-1])[::-1]
        k1 = after[k0 + 1]
        span = s[k1] - s[k0]
        f = np.divide(s - s[k0], span, out=np.zeros(len(p)), where=span > 0)
        moved = p[k0] + f[:, None] * (p[k1] - p[k0])
        for st, lo, hi in zip(batch, starts.tolist(), ends.tolist(), strict=True):
            st.points[:] = moved[lo:hi]
            st.update_length()


class GuidingLinesShader(StrokeShader):
    """Replace the stroke by its main direction line.

    The line runs parallel to the chord from the first to the last vertex, through the middle
    of the stroke's extent across that chord (the middle of its bounding box in the chord's
    frame), then moves ``offset`` pixels along its normal (the side the stroke's normals
    point to on average). Each vertex goes to its arc-length fraction of the line, as in
    Freestyle. Meant to follow a split at high curvature: short pieces give close lines.

    Parameters
    ----------
    offset : float
    """

    def __init__(self, offset):
        self._offset = _num("GuidingLinesShader", "offset", offset)

    def shade(self, stroke):
        p = stroke.points
        if len(p) < 2 or stroke.length_2d <= 0:
            return
        chord = p[-1] - p[0]
        if not np.linalg.norm(chord) > 1e-12:
            return
        normal = np.array([chord[1], -chord[0]]) / np.linalg.norm(chord)
        if normal @ -_perp(_tangents(p)).sum(0) < 0:  # towards the stroke's right normals
            normal = -normal
        across = (p - p[0]) @ normal
        shift = (across.min() + across.max()) / 2.0 + self._offset
        u = stroke._abscissa() / stroke.length_2d
        stroke.points[:] = p[0] + u[:, None] * chord + shift * normal
        stroke.update_length()


class SmoothingShader(StrokeShader):
    """Smooth the backbone by anisotropic diffusion (Freestyle's Smoother).

    Each iteration moves the inner vertices one after the other, as Freestyle does (the ends
    stay; a closed stroke also moves its seam):

    - towards its neighbours by ``factor_point`` of each edge, each weighted by the
      edge-stopping function exp(-length^2 / aniso_point^2) of the other edge;
    - along its normal by ``factor_curvature`` times its curvature (weighted by
      exp(-curvature^2 / aniso_normal^2)), a curvature flow;
    - along its normal by ``factor_curvature_difference`` times its curvature's differences
      with its neighbours (each weighted by exp(-difference^2 / aniso_curvature^2)), which
      drives the line towards a constant curvature without diffusing across corners.

    A sigma of 0 turns its stopping off. The two normal moves apply only to strokes of more
    than 4 vertices. At the end each vertex moves ``carricature_factor`` of the way from where
    it was to where smoothing took it (above 1 exaggerates, below 1 holds back).

    Parameters
    ----------
    num_iterations : int
    factor_point, factor_curvature, factor_curvature_difference : float
    aniso_point, aniso_normal, aniso_curvature : float
    carricature_factor : float
    """

    def __init__(self, num_iterations=100, factor_point=0.1, factor_curvature=0.0,
                 factor_curvature_difference=0.2, aniso_point=0.0, aniso_normal=0.0,
                 aniso_curvature=0.0, carricature_factor=1.0):  # fmt: skip
        name = "SmoothingShader"
        self._iterations = max(_int(name, "num_iterations", num_iterations), 0)
        self._fp = _num(name, "factor_point", factor_point)
        self._fc = _num(name, "factor_curvature", factor_curvature)
        self._fcd = _num(name, "factor_curvature_difference", factor_curvature_difference)
        self._ap = _num(name, "aniso_point", aniso_point)
        self._an = _num(name, "aniso_normal", aniso_normal)
        self._ac = _num(name, "aniso_curvature", aniso_curvature)
        self._carricature = _num(name, "carricature_factor", carricature_factor)

    def shade(self, stroke):
        p = stroke.points
        n = len(p)
        if n < 3 or self._iterations == 0:
            return
        closed = n >= 4 and np.linalg.norm(p[0] - p[-1]) < 1e-6
        if not self._one_by_one(closed):
            # the same arithmetic as a batch: smoothing many iterations amplifies rounding
            self.shade_many([stroke])
            return
        self._sweep(stroke, closed)

    def _one_by_one(self, closed):
        """Whether a stroke needs the vertex-by-vertex sweep rather than the batched filter:
        closed strokes (their seam), the edge-stopping variant and strong point diffusion."""
        return closed or self._ap != 0.0 or not 0.0 <= self._fp < 0.5

    def _sweep(self, stroke, closed):
        """Smooth one stroke vertex by vertex (:meth:`_iteration`), as Freestyle's loop."""
        p = stroke.points
        n = len(p)
        q = p.copy()
        for _ in range(self._iterations):
            self._iteration(q, closed, normal_moves=n > 4)
        stroke.points[:] = p + self._carricature * (q - p)
        stroke.update_length()

    def shade_many(self, strokes):
        """Smooth many open strokes together, their vertices concatenated (closed strokes,
        strong point diffusion and the edge-stopping variant go one by one, :meth:`_sweep`).

        The one-after-the-other sweep is the recurrence y_i = fp y_(i-1) + c_i along each
        stroke, a first-order linear filter. The strokes are laid out with K empty slots
        between them, where fp^K is below double precision, and one filter runs over all.
        A stroke smoothed alone takes this same path (:meth:`shade`): hundreds of
        curvature-flow iterations amplify any difference in rounding.
        """
        fp = self._fp
        batch, rest = [], []
        for st in strokes:
            p = st.points
            n = len(p)
            if n < 3 or self._iterations == 0:
                continue
            closed = n >= 4 and np.linalg.norm(p[0] - p[-1]) < 1e-6
            (rest if self._one_by_one(closed) else batch).append((st, closed))
        for st, closed in rest:
            self._sweep(st, closed)
        batch = [st for st, _ in batch]
        if not batch:
            return
        lengths = np.array([len(st) for st in batch], np.int64)
        ends = np.cumsum(lengths)
        starts = ends - lengths
        q = np.concatenate([st.points for st in batch])
        p0 = q.copy()
        n_all = len(q)
        first = np.zeros(n_all, bool)
        first[starts] = True
        last = np.zeros(n_all, bool)
        last[ends - 1] = True
        idx = np.flatnonzero(~(first | last))  # the vertices that move, run by run
        run = np.repeat(np.arange(len(batch)), lengths)[idx]
        # per vertex 1 .. n_all - 2 (every vertex but the very first and last: arrays over
        # them are slices, not gathers; the values at strokes' ends are computed, unused)
        moves_normal = np.repeat(lengths > 4, lengths)[1:-1]
        inner = idx - 1  # the moving vertices among 1 .. n_all - 2
        horizon = int(np.ceil(np.log(1e-17) / np.log(fp))) if fp > 0 else 0
        # the strokes' moving vertices laid out with ``horizon`` empty slots between strokes:
        # one linear filter over the whole layout then sums each stroke's recurrence, what
        # leaks from the stroke before having faded below double precision
        pos = idx + run * horizon
        # 2D points as complex numbers: a difference, a length and a turn by 90° are one
        # operation each, which matters over hundreds of iterations
        z = q[:, 0] + 1j * q[:, 1]
        self._iterate(z, starts, ends, idx, inner, pos, moves_normal)
        q = np.stack([z.real, z.imag], axis=-1)
        out = p0 + self._carricature * (q - p0)
        for st, lo, hi in zip(batch, starts.tolist(), ends.tolist(), strict=True):
            st.points[:] = out[lo:hi]
            st.update_length()

    def _iterate(self, z, starts, ends, idx, inner, pos, moves_normal):
        """The iterations of :meth:`shade_many` on the strokes' points ``z`` (n,), complex,
        in place.

        Each step is the arithmetic of the vertex-by-vertex sweep, rounded the same way:
        divisions by a length are multiplications by its reciprocal (which is what dividing
        a complex number by a real one does), the complex products and moduli are numpy's
        own, on contiguous arrays; outputs go to buffers made once.

        Parameters
        ----------
        z : ndarray of shape (n,), complex
            The strokes' vertices, one stroke after the other.
        starts, ends : ndarray of shape (s,)
            Where each stroke's vertices start and end in ``z``.
        idx : ndarray of shape (m,)
            The vertices that move (all but each stroke's ends).
        inner : ndarray of shape (m,)
            The same among vertices 1 .. n - 2.
        pos : ndarray of shape (m,)
            Their places in the filter's layout (``horizon`` empty slots between strokes).
        moves_normal : ndarray of shape (n - 2,), bool
            Whether vertices 1 .. n - 2 move along their normals.
        """
        fp, fc, fcd, an, ac = self._fp, self._fc, self._fcd, self._an, self._ac
        n = len(z)
        # the filter y_i = c_i + fp y_(i-1) runs on the real and imaginary parts at once: as
        # interleaved reals, y_j = c_j + fp y_(j-2) (the same additions and products)
        padded = np.zeros(int(pos[-1]) + 1 if len(pos) else 0, complex)
        padded_re = padded.view(np.float64)
        linear_filter = _linear_filter()
        feedback = np.array([1.0, 0.0, -fp])
        forward = np.array([1.0])
        still = None if moves_normal.all() else np.flatnonzero(~moves_normal)
        k = np.zeros(n)
        k_in = k[1:-1]  # the inner vertices' curvature, written in place
        edge, unit = np.empty(n - 1, complex), np.empty(n - 1, complex)
        length, inv_length = np.empty(n - 1), np.empty(n - 1)
        lba, lbc = length[:-1], length[1:]
        turn, normal = np.empty(n - 2, complex), np.empty(n - 2, complex)
        bend_c, work = np.empty(n - 2, complex), np.empty(n - 2, complex)
        bend = bend_c.real
        turn_length, inv_turn = np.empty(n - 2), np.empty(n - 2)
        den, dc1, dc2, move = (np.empty(n - 2) for _ in range(4))
        first_pull = fp * z[starts]  # the strokes' first vertices stay where they are
        for _ in range(self._iterations):
            np.subtract(z[1:], z[:-1], out=edge)  # every edge, those between strokes unused
            np.absolute(edge, out=length)
            # no edge shorter than 1e-12: no guard below changes anything
            plain = length.min() > 1e-12
            _reciprocal(length, inv_length, plain)
            np.multiply(edge, inv_length, out=unit)
            # ubc - uba with uba = -unit[:-1], ubc = unit[1:]: the normal is i (ubc - uba)
            # over its modulus (the modulus of i w is that of w)
            np.add(unit[1:], unit[:-1], out=turn)
            np.absolute(turn, out=turn_length)
            _reciprocal(turn_length, inv_turn, turn_length.min() > 0)
            np.multiply(turn, 1j, out=normal)
            np.multiply(normal, inv_turn, out=normal)
            # the bend: the real part of (uba + ubc) times the conjugate normal
            np.subtract(unit[1:], unit[:-1], out=bend_c)
            np.conjugate(normal, out=work)
            np.multiply(bend_c, work, out=bend_c)
            np.multiply(lba, 0.5, out=den)
            np.add(den, lbc, out=den)
            if plain:
                np.divide(bend, den, out=k_in)
            else:
                k_in[:] = np.where(lba + lbc > 1e-12, bend / np.where(den != 0, den, 1.0),
                                   bend)  # fmt: skip
            # the ends take their neighbours' curvature (k_in there is unused)
            k[starts] = k[starts + 1]
            k[ends - 1] = k[ends - 2]
            np.subtract(k_in, k[:-2], out=dc1)
            np.subtract(k_in, k[2:], out=dc2)
            # (a weight of 1, sigma 0, multiplies nothing: left out, the same numbers)
            if ac == 0.0:
                np.add(dc1, dc2, out=move)
                np.multiply(move, fcd, out=move)
            else:
                move[:] = fcd * (_stop(dc1, ac) * dc1 + _stop(dc2, ac) * dc2)
            if fc != 0.0:
                move += fc * k_in if an == 0.0 else fc * k_in * _stop(k_in, an)
            if still is not None:
                move[still] = 0.0
            # c = (1 - 2 fp) (z + move normal) + fp z_next, and fp z_prev at a stroke's start
            np.multiply(normal, move, out=work)
            np.add(z[1:-1], work, out=work)
            np.multiply(work, 1.0 - 2.0 * fp, out=work)
            np.multiply(z[2:], fp, out=bend_c)
            np.add(work, bend_c, out=work)
            work[starts] += first_pull  # the first moving vertex follows its fixed end
            if fp > 0:
                padded[pos] = work[inner]
                z[idx] = linear_filter(forward, feedback, padded_re).view(complex)[pos]
            else:
                z[idx] = work[inner]

    @staticmethod
    def _curvature(q, closed):
        """Signed curvature and unit normal at every vertex, shapes (n,) and (n, 2).

        The curvature is the bend (sum of the unit vectors to both neighbours) along the
        normal, divided by half the previous edge plus the next one, as Freestyle divides;
        an open stroke's ends take their neighbours' curvature.
        """
        if closed:  # vertex 0 (and its copy n - 1) between n - 2 and 1
            prev, cur, nxt = np.r_[q[-2:-1], q[:-2]], q[:-1], q[1:]
        else:
            prev, cur, nxt = q[:-2], q[1:-1], q[2:]
        ba, bc = prev - cur, nxt - cur
        lba, lbc = np.linalg.norm(ba, axis=1), np.linalg.norm(bc, axis=1)
        uba, ubc = _unit(ba), _unit(bc)
        normal = _unit(_perp(ubc - uba))
        bend = np.einsum("ij,ij->i", uba + ubc, normal)
        den = 0.5 * lba + lbc
        k = np.divide(bend, den, out=bend.copy(), where=lba + lbc > 1e-12)
        if closed:
            return np.r_[k, k[:1]], np.r_[normal, normal[:1]]
        return np.r_[k[:1], k, k[-1:]], np.r_[normal[:1], normal, normal[-1:]]

    def _iteration(self, q, closed, normal_moves):
        """One smoothing step of the vertices ``q`` (n, 2), in place."""
        k, normal = self._curvature(q, closed)
        m = q[1:-1].copy()
        if normal_moves:
            kc = k[1:-1]
            dc1, dc2 = kc - k[:-2], kc - k[2:]
            move = self._fc * kc * _stop(kc, self._an) + self._fcd * (
                _stop(dc1, self._ac) * dc1 + _stop(dc2, self._ac) * dc2
            )
            m += move[:, None] * normal[1:-1]
        q[1:-1] = self._diffuse(q[0], m, q[2:])
        if closed:
            # the seam, between the updated vertices on either side of it
            m0 = q[0].copy()
            if normal_moves:
                dc1, dc2 = k[0] - k[-2], k[0] - k[1]
                move = self._fc * k[0] * _stop(k[0], self._an) + self._fcd * (
                    _stop(dc1, self._ac) * dc1 + _stop(dc2, self._ac) * dc2
                )
                m0 += move * normal[0]
            q[0] = self._diffuse(q[-2], m0[None], q[1:2])[0]
            q[-1] = q[0]

    def _diffuse(self, first, m, nxt):
        """Move each of the points ``m`` (k, 2) towards its neighbours, one after the other.

        Point i moves towards point i - 1 as already moved (``first`` before point 0) and
        towards ``nxt[i]`` (not moved yet), by ``factor_point`` of each edge, weighted by the
        edge-stopping function of the other edge's length, as Freestyle's Gauss-Seidel sweep.
        """
        fp = self._fp
        if self._ap == 0.0:
            # every weight is fp: y_i = fp y_(i-1) + (1 - 2 fp) m_i + fp nxt_i, a linear filter
            c = (1.0 - 2.0 * fp) * m + fp * nxt
            c[0] += fp * first
            from scipy.signal import lfilter  # imported on first use: it costs half a second

            return lfilter([1.0], [1.0, -fp], c, axis=0)
        out = np.empty_like(m)
        px, py = float(first[0]), float(first[1])
        sigma2 = self._ap * self._ap
        for i, ((mx, my), (nx, ny)) in enumerate(zip(m.tolist(), nxt.tolist(), strict=True)):
            ax, ay, bx, by = px - mx, py - my, nx - mx, ny - my
            w_prev = fp * math.exp(-(bx * bx + by * by) / sigma2)
            w_next = fp * math.exp(-(ax * ax + ay * ay) / sigma2)
            px, py = mx + w_prev * ax + w_next * bx, my + w_prev * ay + w_next * by
            out[i] = px, py
        return out


class SpatialNoiseShader(StrokeShader):
    """Move the vertices along their normals by smooth noise of the arc length.

    Each vertex moves by ``amount`` times a turbulence (``num_octaves`` octaves, sum of
    amplitudes below 2) of its arc length divided by ``scale``, across the direction from the
    previous vertex. With ``pure_random`` False the noise depends only on the stroke's length
    (strokes of one length are displaced alike); True adds a random offset from the context's
    generator. ``smooth`` chooses cosine rather than linear interpolation of the noise.

    Parameters
    ----------
    amount, scale : float
    num_octaves : int
    smooth, pure_random : bool
    """

    def __init__(self, amount, scale, num_octaves, smooth, pure_random):
        name = "SpatialNoiseShader"
        self._amount = _num(name, "amount", amount)
        self._scale = _num(name, "scale", scale)
        self._octaves = max(_int(name, "num_octaves", num_octaves), 1)
        self._smooth = bool(smooth)
        self._pure_random = bool(pure_random)
        self._noise = _ValueNoise()

    def shade(self, stroke):
        p = stroke.points
        n = len(p)
        if n < 2:
            return
        size = _ValueNoise.SIZE
        offset = (stroke.length_2d * size) % size
        if self._pure_random:
            offset += _rng().uniform(0.0, size)
        s = stroke._abscissa()
        x = (s / self._scale if self._scale != 0 else np.zeros(n)) + offset
        bruit = self._noise.turbulence(x, self._octaves, self._smooth)
        # across the direction from the previous vertex (the first uses its next edge)
        d = np.empty_like(p)
        d[1:] = np.diff(p, axis=0)
        d[0] = p[1] - p[0]
        normal = _perp(_unit(d))
        stroke.points[:] = p + (self._amount * bruit)[:, None] * normal
        stroke.update_length()

    def shade_many(self, strokes):
        """:meth:`shade` on many strokes at once: one turbulence over all their vertices.

        The random offsets are drawn in the strokes' order, as one by one.
        """
        batch = [st for st in strokes if len(st) >= 2]
        if not batch:
            return
        size = _ValueNoise.SIZE
        lengths = np.array([len(st) for st in batch], np.int64)
        starts = np.r_[0, np.cumsum(lengths)[:-1]]
        offset = np.array([(st.length_2d * size) % size for st in batch])
        if self._pure_random:
            offset = offset + _rng().uniform(0.0, size, len(batch))
        s = np.concatenate([st._abscissa() for st in batch])
        x = (s / self._scale if self._scale != 0 else np.zeros(len(s))) + np.repeat(offset, lengths)
        bruit = self._noise.turbulence(x, self._octaves, self._smooth)
        p = np.concatenate([st.points for st in batch])
        d = np.empty_like(p)
        d[1:] = p[1:] - p[:-1]
        d[starts] = p[starts + 1] - p[starts]  # a stroke's first vertex uses its next edge
        moved = p + (self._amount * bruit)[:, None] * _perp(_unit(d))
        for st, lo, n in zip(batch, starts.tolist(), lengths.tolist(), strict=True):
            st.points[:] = moved[lo : lo + n]
            st.update_length()


# --- Freestyle's C++ shaders: thickness -------------------------------------------------------


class ConstantThicknessShader(StrokeShader):
    """The same thickness everywhere, split evenly between the two sides."""

    def __init__(self, thickness):
        self._t = _num("ConstantThicknessShader", "thickness", thickness)

    def shade(self, stroke):
        stroke.thickness_array[:] = self._t / 2.0

    @property
    def shade_many(self):
        return _many_form(self, ConstantThicknessShader, self._shade_many)

    def _shade_many(self, strokes):
        half = self._t / 2.0
        for stroke in strokes:
            stroke.thickness_array[:] = half


def _rise_and_fall(n, t_a, t_b):
    """Freestyle's increasing profile: A to (A + B) / 2 at the middle vertex, back to A.

    Vertex i of n, c = i / (n - 1): (1 - c) A + c B before the middle, (1 - c) B + c A
    after, shape (n,).
    """
    c = _index_param(n)
    first_half = np.arange(n) < (n - 1) / 2.0
    return np.where(first_half, (1 - c) * t_a + c * t_b, (1 - c) * t_b + c * t_a)


class IncreasingThicknessShader(StrokeShader):
    """Thickness rising from ``thickness_A`` at the ends towards ``thickness_B`` at the middle.

    As Freestyle computes it (by vertex index): linear from A at the first vertex to
    (A + B) / 2 at the middle one, and back to A at the last.

    Parameters
    ----------
    thickness_A, thickness_B : float
    """

    def __init__(self, thickness_A, thickness_B):  # noqa: N803 - Blender's argument names
        self._a = _num("IncreasingThicknessShader", "thickness_A", thickness_A)
        self._b = _num("IncreasingThicknessShader", "thickness_B", thickness_B)

    def shade(self, stroke):
        _set_thickness(stroke, _rise_and_fall(len(stroke), self._a, self._b))

    @property
    def shade_many(self):
        return _many_form(self, IncreasingThicknessShader, self._shade_many)

    def _shade_many(self, strokes):
        """:meth:`shade` of many strokes, their profiles computed together."""
        counts = np.array([len(st) for st in strokes], np.int64)
        starts = np.cumsum(counts) - counts
        c = _index_params(counts)
        place = np.arange(len(c)) - np.repeat(starts, counts)
        first_half = place < np.repeat((counts - 1) / 2.0, counts)
        t_a, t_b = self._a, self._b
        total = np.where(first_half, (1 - c) * t_a + c * t_b, (1 - c) * t_b + c * t_a)
        half = total.reshape(-1, 1) / 2.0
        for st, lo, n in zip(strokes, starts.tolist(), counts.tolist(), strict=True):
            st.thickness_array[:] = half[lo : lo + n]


class ConstrainedIncreasingThicknessShader(StrokeShader):
    """IncreasingThicknessShader whose maximum is at most ``ratio`` times the stroke length.

    Parameters
    ----------
    thickness_min, thickness_max, ratio : float
    """

    def __init__(self, thickness_min, thickness_max, ratio):
        name = "ConstrainedIncreasingThicknessShader"
        self._min = _num(name, "thickness_min", thickness_min)
        self._max = _num(name, "thickness_max", thickness_max)
        self._ratio = _num(name, "ratio", ratio)

    def shade(self, stroke):
        top = min(self._ratio * stroke.length_2d, self._max)
        t = _rise_and_fall(len(stroke), self._min, top)
        if len(t):
            t[-1] = self._min
        _set_thickness(stroke, t)


class CalligraphicShader(StrokeShader):
    """Thickness of a broad nib: thickest across ``orientation``, thinnest along it.

    At each vertex the thickness is ``thickness_min + |n . o| (thickness_max -
    thickness_min)``, n the stroke's unit 2D normal and o the unit orientation. With
    ``clamp``, vertices whose normal faces away from the orientation (n . o < 0) get the
    minimum thickness and are coloured white, the others black; without it every vertex is
    black.

    Parameters
    ----------
    thickness_min, thickness_max : float
    orientation : Vector
        2D main direction.
    clamp : bool
    """

    def __init__(self, thickness_min, thickness_max, orientation, clamp):
        name = "CalligraphicShader"
        self._min = _num(name, "thickness_min", thickness_min)
        self._max = _num(name, "thickness_max", thickness_max)
        try:
            o = np.array(as_array(orientation)[:2], float)
        except (TypeError, ValueError):
            raise StyleError(f"{name}: orientation must be a 2D vector") from None
        if len(o) != 2 or not np.linalg.norm(o) > 0:
            raise StyleError(f"{name}: orientation must be a non-zero 2D vector")
        self._orientation = o / np.linalg.norm(o)
        self._clamp = bool(clamp)

    def shade(self, stroke):
        p = stroke.points
        if not len(p):
            return
        scal = _normals(p) @ self._orientation
        if self._clamp:
            back = scal < 0
            scal = np.where(back, 0.0, scal)
            stroke.color_array[:] = np.where(back[:, None], 1.0, 0.0)
        else:
            scal = np.abs(scal)
            stroke.color_array[:] = 0.0
        t = np.maximum(self._min + scal * (self._max - self._min), 0.0)
        _set_thickness(stroke, t)


class _NoiseAlongStroke(StrokeShader):
    """Smooth noise of an amplitude and a period (pixels of arc length) along a stroke."""

    def __init__(self, amplitude, period):
        self._amplitude = _num(self.name, "amplitude", amplitude)
        self._period = _num(self.name, "period", period)
        self._noise = _ValueNoise()

    def _along(self, stroke, count):
        """``count`` independent noises times the amplitude, ndarray of shape (n, count)."""
        s = stroke._abscissa()
        x = s / self._period if self._period != 0 else np.zeros(len(s))
        offsets = _rng().uniform(0.0, _ValueNoise.SIZE, count)
        noise = [self._noise.turbulence(x + offsets[k], 2) for k in range(count)]
        return self._amplitude * np.stack(noise, axis=1)


class ThicknessNoiseShader(_NoiseAlongStroke):
    """Add smooth noise of amplitude ``amplitude`` and period ``period`` (pixels of arc
    length) to the thickness; each side gets its own noise (kept at or above 0).

    Parameters
    ----------
    amplitude, period : float
    """

    def shade(self, stroke):
        if len(stroke):
            th = stroke.thickness_array
            th[:] = np.maximum(th + self._along(stroke, 2), 0.0)


# --- Freestyle's C++ shaders: colour ----------------------------------------------------------


class ConstantColorShader(StrokeShader):
    """The same colour and alpha everywhere."""

    def __init__(self, red, green, blue, alpha=1.0):
        name = "ConstantColorShader"
        rgb = zip("rgb", (red, green, blue), strict=True)
        self._c = np.array([_num(name, k, v) for k, v in rgb])
        self._a = _num(name, "alpha", alpha)

    def shade(self, stroke):
        stroke.color_array[:] = self._c
        stroke.alpha_array[:] = self._a

    @property
    def shade_many(self):
        return _many_form(self, ConstantColorShader, self._shade_many)

    def _shade_many(self, strokes):
        for stroke in strokes:
            stroke.color_array[:] = self._c
            stroke.alpha_array[:] = self._a


class IncreasingColorShader(StrokeShader):
    """Colour and alpha changing linearly from the first colour (first vertex) to the second
    (last vertex), by vertex index.

    Parameters
    ----------
    red_min, green_min, blue_min, alpha_min, red_max, green_max, blue_max, alpha_max : float
    """

    def __init__(self, red_min, green_min, blue_min, alpha_min,
                 red_max, green_max, blue_max, alpha_max):  # fmt: skip
        name = "IncreasingColorShader"
        self._c1 = np.array([_num(name, "colour", v) for v in (red_min, green_min, blue_min,
                                                               alpha_min)])  # fmt: skip
        self._c2 = np.array([_num(name, "colour", v) for v in (red_max, green_max, blue_max,
                                                               alpha_max)])  # fmt: skip

    def shade(self, stroke):
        c = _index_param(len(stroke))[:, None]
        rgba = (1 - c) * self._c1 + c * self._c2
        stroke.color_array[:] = rgba[:, :3]
        stroke.alpha_array[:] = rgba[:, 3]

    @property
    def shade_many(self):
        return _many_form(self, IncreasingColorShader, self._shade_many)

    def _shade_many(self, strokes):
        """:meth:`shade` of many strokes, their colours computed together."""
        counts = np.array([len(st) for st in strokes], np.int64)
        c = _index_params(counts)[:, None]
        rgba = (1 - c) * self._c1 + c * self._c2
        starts = (np.cumsum(counts) - counts).tolist()
        for st, lo, n in zip(strokes, starts, counts.tolist(), strict=True):
            st.color_array[:] = rgba[lo : lo + n, :3]
            st.alpha_array[:] = rgba[lo : lo + n, 3]


class ColorNoiseShader(_NoiseAlongStroke):
    """Add smooth noise of amplitude ``amplitude`` and period ``period`` (pixels of arc
    length) to the colour (the same noise on red, green and blue).

    Parameters
    ----------
    amplitude, period : float
    """

    def shade(self, stroke):
        if len(stroke):
            stroke.color_array[:] += self._along(stroke, 1)


# --- Freestyle's C++ shaders: texture -----------------------------------------------------------


class BlenderTextureShader(StrokeShader):
    """Record a texture for the stroke's marks.

    linework has no Blender textures: the argument is stored on the stroke as
    ``stroke.blender_texture`` (and, when it is a string naming a texture, as
    ``stroke.texture``); nothing else changes.

    Parameters
    ----------
    texture : object
        A line style texture slot or shader node tree in Blender; anything here.
    """

    def __init__(self, texture):
        self._texture = texture

    def shade(self, stroke):
        stroke.blender_texture = self._texture
        if isinstance(self._texture, str):
            stroke.texture = self._texture


class StrokeTextureStepShader(StrokeShader):
    """Set the spacing factor of the stroke's texture coordinates (``stroke.texture_step``).

    Parameters
    ----------
    step : float
    """

    def __init__(self, step):
        self._step = _num("StrokeTextureStepShader", "step", step)

    def shade(self, stroke):
        stroke.texture_step = self._step


class StrokeTextureShader(StrokeShader):
    """The paper's mark-style operator (§3.2): the stroke's texture, medium and tips.

    A linework addition beside Blender's :class:`StrokeTextureStepShader`, which Blender's
    own renderer never honours; linework's mark backend draws the texture as an alpha map
    along the stroke and the medium as its blending.

    Parameters
    ----------
    texture : str or None
        A built-in brush texture (``pencil``, ``charcoal``, ``ink``, ``dry_brush``,
        ``felt_pen``) or an image file; None for a plain mark.
    medium : MediumType or str
        ``Stroke.OPAQUE_MEDIUM`` / ``HUMID_MEDIUM`` / ``DRY_MEDIUM``, or "opaque", "humid",
        "dry".
    tips : bool
        Whether the texture has tips (kept on the stroke).
    """

    def __init__(self, texture=None, medium=None, tips=False):
        import os

        from linework.marks.textures import BUILTIN_TEXTURES
        from linework.style.curve import MediumType

        if texture is not None:
            if not isinstance(texture, str):
                raise StyleError(
                    f"StrokeTextureShader: texture must be a name or a file, got {texture!r}"
                )
            if texture not in BUILTIN_TEXTURES and not os.path.isfile(texture):
                raise StyleError(
                    f"StrokeTextureShader: unknown texture {texture!r} (built in: "
                    f"{', '.join(BUILTIN_TEXTURES)}; or an image file)"
                )
        names = {"opaque": 0, "humid": 1, "dry": 2}
        if medium is None:
            medium = MediumType.OPAQUE_MEDIUM
        elif isinstance(medium, str):
            if medium.lower() not in names:
                raise StyleError(
                    f"StrokeTextureShader: unknown medium {medium!r} (opaque, humid, dry)"
                )
            medium = MediumType(names[medium.lower()])
        elif isinstance(medium, (int, np.integer)) and int(medium) in names.values():
            medium = MediumType(int(medium))
        else:
            raise StyleError(f"StrokeTextureShader: unknown medium {medium!r} (opaque, humid, dry)")
        self._texture, self._medium, self._tips = texture, medium, bool(tips)

    def shade(self, stroke):
        stroke.texture = self._texture
        stroke.medium_type = self._medium
        stroke.tips = self._tips


class SkeletalStrokeShader(StrokeShader):
    """Draw the stroke with a skeletal stroke (Hsu & Lee 1994): a picture bent along it.

    A linework addition. The stroke's mark becomes the definition's picture, deformed along
    the stroke's backbone with round joints and fold avoidance; its width follows the
    stroke's thickness (right + left, centred between them) and its fills take the stroke's
    colour and alpha along its length (``linework.marks.skeletal_marks`` describes the mark
    backend, ``skeletal_fit`` the fits and ``skeletal_colour`` the colourisations).

    Parameters
    ----------
    definition : str or os.PathLike
        A built-in definition (``rectangle``, ``taper``, ``arrow``, ``brush``, ``rope``,
        ``chain``, ``chain_corner``, or a name of the starter library; see
        ``linework.skeletal.library``) or a definition JSON file (``StrokeDefinition.save``).
        Its images and gradients, anchored parts and sub-strokes are drawn too.
    fit : {"stretch", "guides", "repeat"}
        ``stretch``: the picture over the whole stroke; ``guides``: only the part between
        the two guides stretches, the ends keep their shape (in proportion to the width);
        ``repeat``: a copy every ``repeat`` pixels.
    colorize : {"tints", "none", "tints_and_shades", "hue_shift"}
        ``tints``: the picture's black becomes the stroke's colour and its greys tints of it;
        ``tints_and_shades``: black and white stay, mid grey becomes the stroke's colour;
        ``hue_shift``: the key colour becomes the stroke's colour, the others turn with it;
        ``none``: the picture's own colours.
    repeat : float, optional
        Tile length in pixels for ``fit="repeat"`` (default: the definition's own length).
    gap : float
        Pixels between tiles.
    remainder : {"stretch", "space"}
        What takes the length left over by whole tiles: the last tile (``stretch``) or the
        gaps (``space``).
    guides : (float, float), optional
        ``(g0, g1)`` in ``u`` (0 to 1 along the definition), ``g0 < g1``, for
        ``fit="guides"``; default: the definition's own (``meta["guides"]``).
    key_color : str or (float, float, float), optional
        The picture colour that ``hue_shift`` maps to the stroke's colour (default: the
        definition's ``meta["key_color"]``, else its largest fill's colour).
    outer_corner, inner_corner, start_tile, end_tile : str or os.PathLike, optional
        Pattern-brush tiles for ``fit="repeat"`` (definitions named like ``definition``;
        ``linework.marks.skeletal_pattern``): a corner tile is centred on every corner that
        turns by more than ``corner_angle`` (left turns are outer corners, right turns inner
        ones: a tile's right side is its outside), a start and an end tile at the stroke's
        ends; the side tiles repeat between them. Default: the definition's own
        (``meta["pattern"]``), if any.
    corner_angle : float, optional
        Degrees in (0, 180); default 45.

    Raises
    ------
    StyleError
        An unknown definition name, a file that does not load, an unknown fit, remainder or
        colouring, a repeat length that is not positive, a negative gap, guides that are not
        ``0 <= g0 < g1 <= 1`` or a definition without guides for ``fit="guides"``; pattern
        tiles without ``fit="repeat"`` or that do not resolve, a bad corner angle.
    """

    def __init__(self, definition, fit="stretch", colorize="tints", repeat=None, gap=0.0,
                 remainder="stretch", guides=None, key_color=None, outer_corner=None,
                 inner_corner=None, start_tile=None, end_tile=None, corner_angle=None):
        import os

        from linework.errors import LineworkError
        from linework.marks.skeletal_colour import parse_colour
        from linework.marks.skeletal_fit import REMAINDERS, check_guides
        from linework.marks.skeletal_marks import COLORIZE, FITS
        from linework.skeletal.library import resolve

        name = "SkeletalStrokeShader"
        if not isinstance(definition, (str, os.PathLike)):
            raise StyleError(f"{name}: definition must be a name or a file, got {definition!r}")
        definition = os.fspath(definition)
        try:
            loaded = resolve(definition)
        except LineworkError as exc:
            raise StyleError(f"{name}: {exc}") from None
        if fit not in FITS:
            raise StyleError(f"{name}: unknown fit {fit!r} ({', '.join(FITS)})")
        if colorize not in COLORIZE:
            raise StyleError(f"{name}: unknown colorize {colorize!r} ({', '.join(COLORIZE)})")
        self._mark = {"type": "skeletal", "definition": definition, "fit": fit,
                      "colorize": colorize}  # fmt: skip
        if fit == "repeat":
            tile = loaded.length if repeat is None else _num(name, "repeat", repeat)
            if not tile > 0:
                raise StyleError(f"{name}: repeat must be a positive length, got {repeat!r}")
            self._mark["repeat"] = float(tile)
            space = _num(name, "gap", gap)
            if space < 0:
                raise StyleError(f"{name}: gap must not be negative, got {gap!r}")
            if remainder not in REMAINDERS:
                raise StyleError(f"{name}: unknown remainder {remainder!r} "
                                 f"({', '.join(REMAINDERS)})")  # fmt: skip
            if space or remainder != "stretch":
                self._mark.update(gap=space, remainder=remainder)
        if fit == "guides":
            given = guides if guides is not None else loaded.meta.get("guides")
            if given is None:
                raise StyleError(f"{name}: fit 'guides' needs guides: definition "
                                 f"{definition!r} has none")  # fmt: skip
            try:
                g0, g1 = check_guides(given, name)
            except LineworkError as exc:
                raise StyleError(str(exc)) from None
            if guides is not None:
                self._mark["guides"] = [g0, g1]
        if key_color is not None:
            if isinstance(key_color, str):
                self._mark["key_color"] = key_color
            else:
                try:
                    rgb = parse_colour(key_color)
                except (TypeError, ValueError):
                    raise StyleError(f"{name}: key_color must be a colour name or three "
                                     f"numbers, got {key_color!r}") from None
                self._mark["key_color"] = [float(c) for c in rgb]
        tiles = {"outer_corner": outer_corner, "inner_corner": inner_corner,
                 "start_tile": start_tile, "end_tile": end_tile}
        for role, tile in tiles.items():
            if tile is None:
                continue
            if not isinstance(tile, (str, os.PathLike)):
                raise StyleError(f"{name}: {role} must be a name or a file, got {tile!r}")
            self._mark[role] = os.fspath(tile)
        if corner_angle is not None:
            self._mark["corner_angle"] = _num(name, "corner_angle", corner_angle)
        from linework.marks.skeletal_pattern import check_pattern

        try:  # the pattern's tiles resolve, the angle is one (a mark with none checks nothing)
            check_pattern(self._mark, fit, name)
        except LineworkError as exc:
            raise StyleError(str(exc)) from None

    def shade(self, stroke):
        stroke.mark = dict(self._mark)


# --- thickness shaders written in Python in Blender --------------------------------------------


class pyDepthDiscontinuityThicknessShader(StrokeShader):  # noqa: N801 - Blender's names
    """Thickness ``min + (max - min) z`` (each side), z the depth discontinuity at the
    vertex (ZDiscontinuityF0D)."""

    def __init__(self, min, max):  # noqa: A002 - Blender's argument names
        self._a = _num(self.name, "max", max) - _num(self.name, "min", min)
        self._b = _num(self.name, "min", min)
        self._func = None

    def shade(self, stroke):
        if not len(stroke):
            return
        if self._func is None:
            self._func = ZDiscontinuityF0D()
        z = _along(self._func, stroke)
        stroke.thickness_array[:] = (self._a * z + self._b)[:, None]

    @property
    def shade_many(self):
        return _many_form(self, pyDepthDiscontinuityThicknessShader, self._shade_many)

    def _shade_many(self, strokes):
        """:meth:`shade` on many strokes: the FEdges under all their vertices found at once
        (``ZDiscontinuityF0D`` per vertex, the same numbers)."""
        batch = [st for st in strokes if len(st)]
        if not batch:
            return
        fe1, fe2 = _functions.strokes_fedges_at(batch)
        vm = next((st._vm for st in batch if st._vm is not None), None)
        z = np.zeros(len(fe1))
        if vm is not None and vm.n_fedges:
            table = _functions._lookup(vm).z_discontinuity
            v1 = np.where(fe1 >= 0, table[np.maximum(fe1, 0)], 0.0)
            v2 = table[np.maximum(fe2, 0)]
            z = np.where(fe2 >= 0, 0.5 * (v1 + v2), v1)
        total = self._a * z + self._b
        lo = 0
        for st in batch:
            st.thickness_array[:] = total[lo : lo + len(st), None]
            lo += len(st)


class pyConstantThicknessShader(StrokeShader):  # noqa: N801
    """The same thickness everywhere, half on each side."""

    def __init__(self, thickness):
        self._t = _num(self.name, "thickness", thickness) / 2.0

    def shade(self, stroke):
        stroke.thickness_array[:] = self._t


class pyFXSVaryingThicknessWithDensityShader(StrokeShader):  # noqa: N801
    """Thickness from ``thicknessMax`` (density at or below ``threshold_min``) down to
    ``thicknessMin`` (at or above ``threshold_max``), the density measured in a window of
    ``wsize`` pixels (DensityF0D)."""

    def __init__(self, wsize, threshold_min, threshold_max, thicknessMin, thicknessMax):  # noqa: N803
        self._wsize = _num(self.name, "wsize", wsize)
        self._lo = _num(self.name, "threshold_min", threshold_min)
        self._hi = _num(self.name, "threshold_max", threshold_max)
        self._tmin = _num(self.name, "thicknessMin", thicknessMin)
        self._tmax = _num(self.name, "thicknessMax", thicknessMax)
        self._func = None

    def shade(self, stroke):
        if not len(stroke):
            return
        if self._func is None:
            self._func = DensityF0D(self._wsize)
        c = np.clip(_along(self._func, stroke), self._lo, self._hi)
        span = self._hi - self._lo
        f = (self._hi - c) / span if span != 0 else np.zeros_like(c)
        _set_thickness(stroke, f * (self._tmax - self._tmin) + self._tmin)


def _py_profile(n):
    """(i, c = i / n) for vertex i of n, as Blender's Python thickness shaders index."""
    i = np.arange(n)
    return i, i / n if n else np.zeros(0)


class pyIncreasingThicknessShader(StrokeShader):  # noqa: N801
    """Thickness from ``thicknessMin`` at the ends towards ``thicknessMax`` at the middle
    (c = i / n: it reaches their mean)."""

    def __init__(self, thicknessMin, thicknessMax):  # noqa: N803
        self._min = _num(self.name, "thicknessMin", thicknessMin)
        self._max = _num(self.name, "thicknessMax", thicknessMax)

    def shade(self, stroke):
        n = len(stroke)
        i, c = _py_profile(n)
        t = np.where(i < n * 0.5, (1 - c) * self._min + c * self._max,
                     (1 - c) * self._max + c * self._min)  # fmt: skip
        _set_thickness(stroke, t)


class pyConstrainedIncreasingThicknessShader(StrokeShader):  # noqa: N801
    """pyIncreasingThicknessShader with its maximum at most ``ratio`` times the length; the
    last vertex gets ``thicknessMin``."""

    def __init__(self, thicknessMin, thicknessMax, ratio):  # noqa: N803
        self._min = _num(self.name, "thicknessMin", thicknessMin)
        self._max = _num(self.name, "thicknessMax", thicknessMax)
        self._ratio = _num(self.name, "ratio", ratio)

    def shade(self, stroke):
        n = len(stroke)
        top = min(self._ratio * stroke.length_2d, self._max)
        i, c = _py_profile(n)
        t = np.where(i < n * 0.5, (1 - c) * self._min + c * top, (1 - c) * top + c * self._min)
        if n:
            t[-1] = self._min
        _set_thickness(stroke, t)


class pyDecreasingThicknessShader(StrokeShader):  # noqa: N801
    """Thickness decreasing from ``thicknessMax`` to ``thicknessMin`` (each capped by a share
    of the stroke's length: 33 % and 10 %)."""

    def __init__(self, thicknessMin, thicknessMax):  # noqa: N803
        self._min = _num(self.name, "thicknessMin", thicknessMin)
        self._max = _num(self.name, "thicknessMax", thicknessMax)

    def shade(self, stroke):
        length = stroke.length_2d
        t_max, t_min = min(self._max, 0.33 * length), min(self._min, 0.10 * length)
        _, c = _py_profile(len(stroke))
        _set_thickness(stroke, (1 - c) * t_max + c * t_min)


class pyNonLinearVaryingThicknessShader(StrokeShader):  # noqa: N801
    """Thickness ``thicknessExtremity`` at the ends and ``thicknessMiddle`` at the middle,
    varying as a power ``exponent`` of the distance (in vertices) to the nearer end."""

    def __init__(self, thicknessExtremity, thicknessMiddle, exponent):  # noqa: N803
        self._ext = _num(self.name, "thicknessExtremity", thicknessExtremity)
        self._mid = _num(self.name, "thicknessMiddle", thicknessMiddle)
        self._exp = _num(self.name, "exponent", exponent)

    def shade(self, stroke):
        n = len(stroke)
        i, c = _py_profile(n)
        c = np.where(i < n / 2.0, c, (n - i) / max(n, 1))
        c = np.power(c, self._exp) * 2.0**self._exp
        _set_thickness(stroke, (1 - c) * self._ext + c * self._mid)


class pySLERPThicknessShader(StrokeShader):  # noqa: N801
    """Thickness from ``thicknessMin`` at the ends towards ``thicknessMax`` (capped at 33 %
    of the length) by spherical linear interpolation of angle ``omega``."""

    def __init__(self, thicknessMin, thicknessMax, omega=1.2):  # noqa: N803
        self._min = _num(self.name, "thicknessMin", thicknessMin)
        self._max = _num(self.name, "thicknessMax", thicknessMax)
        self._omega = _num(self.name, "omega", omega)

    def shade(self, stroke):
        n = len(stroke)
        top = min(self._max, 0.33 * stroke.length_2d)
        w = self._omega
        s = math.sin(w)
        if abs(s) < 1e-12:  # slerp's limit: linear interpolation
            i, c = _py_profile(n)
            a, b = 1 - c, c
        else:
            i, c = _py_profile(n)
            a, b = np.sin((1 - c) * w) / s, np.sin(c * w) / s
        t = np.where(i < n * 0.5, a * self._min + b * top, a * top + b * self._min)
        _set_thickness(stroke, t)


class pyTVertexThickenerShader(StrokeShader):  # noqa: N801
    """Thicken the ``n`` vertices next to an end that is a T-vertex, up to ``a`` times at
    the end itself."""

    def __init__(self, a=1.5, n=3):
        self._a = _num(self.name, "a", a)
        self._n = max(_int(self.name, "n", n), 1)

    def shade(self, stroke):
        size = len(stroke)
        if not size:
            return
        n, a = self._n, self._a
        term = (a - 1.0) / (n - 1.0) if n > 1 else 0.0
        count = np.arange(min(n, size))
        r = term * (n / (count + 1.0) - 1.0) + 1.0
        th = stroke.thickness_array
        if _nature_at(stroke, 0) & Nature.T_VERTEX:
            th[: len(r)] *= r[:, None]
        if _nature_at(stroke, size - 1) & Nature.T_VERTEX:
            th[size - len(r) :] *= r[::-1, None]


class pyImportance2DThicknessShader(StrokeShader):  # noqa: N801
    """Scale the thickness by ``kmax`` at the 2D point (x, y), falling linearly to ``kmin``
    at distance ``w`` and beyond, then halve it."""

    def __init__(self, x, y, w, kmin, kmax):
        self._origin = np.array([_num(self.name, "x", x), _num(self.name, "y", y)])
        self._w = _num(self.name, "w", w)
        self._kmin, self._kmax = _num(self.name, "kmin", kmin), _num(self.name, "kmax", kmax)

    def shade(self, stroke):
        d = np.linalg.norm(stroke.points - self._origin, axis=1)
        stroke.thickness_array[:] *= (_importance(d, self._w, self._kmin, self._kmax) / 2.0)[
            :, None
        ]


def _importance(d, w, kmin, kmax):
    """kmax at distance 0, linear to kmin at ``w``, kmin beyond, shape of ``d``."""
    if w <= 0:
        return np.full_like(d, kmin)
    return np.where(d > w, kmin, (kmax * (w - d) + kmin * d) / w)


class pyImportance3DThicknessShader(StrokeShader):  # noqa: N801
    """pyImportance2DThicknessShader with the distance measured in 3D from (x, y, z)."""

    def __init__(self, x, y, z, w, kmin, kmax):
        xyz = zip("xyz", (x, y, z), strict=True)
        self._origin = np.array([_num(self.name, k, v) for k, v in xyz])
        self._w = _num(self.name, "w", w)
        self._kmin, self._kmax = _num(self.name, "kmin", kmin), _num(self.name, "kmax", kmax)

    def shade(self, stroke):
        if stroke._vm is None or not len(stroke):
            return
        p3 = np.array([as_array(v.point_3d) for v in stroke])
        d = np.linalg.norm(p3 - self._origin, axis=1)
        k = _importance(d, self._w, self._kmin, self._kmax)
        stroke.thickness_array[:] *= (k / 2.0)[:, None]


class pyZDependingThicknessShader(StrokeShader):  # noqa: N801
    """Thickness (each side) from ``max`` at the nearest vertex to ``min`` at the farthest,
    by projected depth."""

    def __init__(self, min, max):  # noqa: A002
        self._min = _num(self.name, "min", min)
        self._max = _num(self.name, "max", max)

    def shade(self, stroke):
        if not len(stroke):
            return
        z = _projected_z(stroke)
        lo, hi = min(1.0, float(z.min())), max(0.0, float(z.max()))
        f = (z - lo) / (hi - lo) if hi > lo else np.zeros_like(z)
        stroke.thickness_array[:] = ((1 - f) * self._max + f * self._min)[:, None]


# --- colour and alpha shaders written in Python in Blender --------------------------------------


class pyConstantColorShader(StrokeShader):  # noqa: N801
    """The same colour and alpha everywhere."""

    def __init__(self, r, g, b, a=1):
        self._c = np.array([_num(self.name, k, v) for k, v in zip("rgb", (r, g, b), strict=True)])
        self._a = _num(self.name, "a", a)

    def shade(self, stroke):
        stroke.color_array[:] = self._c
        stroke.alpha_array[:] = self._a


class _TwoColors(StrokeShader):
    def __init__(self, r1, g1, b1, a1, r2, g2, b2, a2):
        self._c1 = np.array([_num(self.name, "colour", v) for v in (r1, g1, b1, a1)])
        self._c2 = np.array([_num(self.name, "colour", v) for v in (r2, g2, b2, a2)])

    def _paint(self, stroke, c):
        rgba = (1 - c[:, None]) * self._c1 + c[:, None] * self._c2
        stroke.color_array[:] = rgba[:, :3]
        stroke.alpha_array[:] = rgba[:, 3]


class pyIncreasingColorShader(_TwoColors):  # noqa: N801
    """Colour and alpha fading from the first colour to the second along the stroke."""

    def shade(self, stroke):
        self._paint(stroke, _index_param(len(stroke)))


class pyInterpolateColorShader(_TwoColors):  # noqa: N801
    """Colour and alpha fading from the first colour (ends) to the second (middle)."""

    def shade(self, stroke):
        c = 1.0 - 2.0 * np.abs(_index_param(len(stroke)) - 0.5)
        self._paint(stroke, c)


class pyModulateAlphaShader(StrokeShader):  # noqa: N801
    """Alpha times 0.0025 y (brighter higher up), kept within [min, max]."""

    def __init__(self, min=0, max=1):  # noqa: A002
        self._min = _num(self.name, "min", min)
        self._max = _num(self.name, "max", max)

    def shade(self, stroke):
        a = stroke.alpha_array * stroke.points[:, 1] * 0.0025
        stroke.alpha_array[:] = np.minimum(np.maximum(a, self._min), self._max)


# sRGB primaries (D65) to CIE XYZ, and back
_RGB_TO_XYZ = np.array(
    [[0.412453, 0.35758, 0.180423], [0.212671, 0.71516, 0.072169], [0.019334, 0.11919, 0.950227]]
)
_XYZ_TO_RGB = np.array(
    [[3.240479, -1.53715, -0.498535], [-0.969256, 1.875991, 0.041556],
     [0.055648, -0.204043, 1.057311]]
)  # fmt: skip


def _left_diffuse(vm, fedges):
    """``MaterialF0D``'s diffuse RGB for FEdges ``fedges`` (shape (m,); -1: none, the default
    material's): the material of the face on an FEdge's left, else its right, shape (m, 3)."""
    from linework.scene.scene import Material as SceneMaterial

    fedges = np.asarray(fedges, np.int64)
    default = np.asarray(SceneMaterial().diffuse, float)[:3]
    if vm is None or len(fedges) == 0:
        return np.tile(default, (len(fedges), 1))
    materials = vm.scene.materials
    table = np.array([np.asarray(m.diffuse, float)[:3] for m in materials] + [default])
    faces = vm.fe_faces[np.maximum(fedges, 0)]
    face = np.where(faces[:, 0] >= 0, faces[:, 0], faces[:, 1])
    index = np.where(face >= 0, vm.scene.mesh.face_material[np.maximum(face, 0)], 0)
    return table[np.where(fedges >= 0, index, len(materials))]


class pyMaterialColorShader(StrokeShader):  # noqa: N801
    """The colour of the material under each vertex, adjusted in CIE L*u*v*: materials
    lighter than ``threshold`` (L*) are darkened and reddened, darker ones lightened and
    desaturated."""

    def __init__(self, threshold=50):
        self._threshold = _num(self.name, "threshold", threshold)

    def shade(self, stroke):
        self.shade_many([stroke])

    def shade_many(self, strokes):
        """:meth:`shade` on many strokes: each FEdge's material looked up once, and one
        colour adjustment over all their vertices."""
        batch = [st for st in strokes if len(st)]
        if not batch:
            return
        fedges, _ = _functions.strokes_fedges_at(batch)
        rgb = self._adjust(_left_diffuse(batch[0]._vm, fedges))
        start = 0
        for st in batch:
            stroke_rgb, start = rgb[start : start + len(st)], start + len(st)
            st.color_array[:] = stroke_rgb

    def _adjust(self, rgb):
        """Colours (n, 3) after the L*u*v* adjustment, shape (n, 3)."""
        xn, yn = 0.312713, 0.329016
        un = 4.0 * xn / (-2.0 * xn + 12.0 * yn + 3.0)
        vn = 9.0 * yn / (-2.0 * xn + 12.0 * yn + 3.0)
        xyz = rgb @ _RGB_TO_XYZ.T
        xyz[~xyz.any(axis=1)] = 0.01
        x, y, z = xyz.T
        den = x + 15.0 * y + 3.0 * z
        u = np.divide(4.0 * x, den, out=np.full_like(x, un), where=den != 0)
        v = np.divide(9.0 * y, den, out=np.full_like(x, vn), where=den != 0)
        lum = 116.0 * np.cbrt(y) - 16.0
        big_u, big_v = 13.0 * lum * (u - un), 13.0 * lum * (v - vn)
        light = lum > self._threshold
        lum = np.where(light, lum / 1.3, lum + 2.5 * (100.0 - lum) * 0.2)
        big_u = np.where(light, big_u + 10.0, big_u / 3.0)
        big_v = np.where(light, big_v, big_v / 3.0)
        scale = 13.0 * lum
        u = np.divide(big_u, scale, out=np.zeros_like(u), where=scale != 0) + un
        v = np.divide(big_v, scale, out=np.zeros_like(v), where=scale != 0) + vn
        y = ((lum + 16.0) / 116.0) ** 3
        ok = v != 0
        x = np.divide(9.0 * y * u, 4.0 * v, out=np.zeros_like(y), where=ok)
        z = np.divide(9.0 * y - 15.0 * v * y - v * x, 3.0 * v, out=np.zeros_like(y), where=ok)
        return np.maximum(np.stack([x, y, z], 1) @ _XYZ_TO_RGB.T, 0.0)


class pyRandomColorShader(StrokeShader):  # noqa: N801
    """One random colour per stroke (each component in [0.15, 0.75]).

    The colour comes from the running style module's generator (``--seed``); ``s`` is kept
    for Blender's signature.
    """

    def __init__(self, s=1):
        self._seed = s

    def shade(self, stroke):
        stroke.color_array[:] = _rng().uniform(0.15, 0.75, 3)


class py2DCurvatureColorShader(StrokeShader):  # noqa: N801
    """Grey level 10 a / pi, a the 2D turning angle at the vertex: brighter where it bends."""

    def shade(self, stroke):
        if not len(stroke):
            return
        c = 10.0 * _along(Curvature2DAngleF0D(), stroke) / pi
        stroke.color_array[:] = c[:, None]

    @property
    def shade_many(self):
        return _many_form(self, py2DCurvatureColorShader, self._shade_many)

    def _shade_many(self, strokes):
        """:meth:`shade` on many strokes: ``Curvature2DAngleF0D`` over all their vertices at
        once (each vertex's neighbours within its own stroke)."""
        batch = [st for st in strokes if len(st)]
        if not batch:
            return
        counts = np.array([len(st) for st in batch], np.int64)
        base = np.repeat(np.cumsum(counts) - counts, counts)
        n = np.repeat(counts, counts)
        k = np.arange(len(n)) - base
        p = np.concatenate([st.points for st in batch])
        v = base + np.clip(k, 1, np.maximum(n - 2, 1))
        short = n < 3
        v[short] = base[short]  # (no angle: any point will do)
        d1 = _functions._unit(p[v] - p[np.maximum(v - 1, 0)])
        d2 = _functions._unit(p[np.minimum(v + 1, len(p) - 1)] - p[v])
        ok = (np.abs(d1).sum(axis=1) > 0) & (np.abs(d2).sum(axis=1) > 0) & ~short
        cos = np.clip(np.einsum("ij,ij->i", d1, d2), -1.0, 1.0)
        c = 10.0 * np.where(ok, np.arccos(cos), 0.0) / pi
        for st, lo, m in zip(batch, (np.cumsum(counts) - counts).tolist(), counts.tolist(),
                             strict=True):  # fmt: skip
            st.color_array[:] = c[lo : lo + m, None]


class pyTimeColorShader(StrokeShader):  # noqa: N801
    """Grey level ``i * step`` at vertex i: brightening along the stroke."""

    def __init__(self, step=0.01):
        self._step = _num(self.name, "step", step)

    def shade(self, stroke):
        stroke.color_array[:] = (np.arange(len(stroke)) * self._step)[:, None]


# --- geometry shaders written in Python in Blender ----------------------------------------------


class pySamplingShader(StrokeShader):  # noqa: N801
    """Resample the stroke every ``sampling`` pixels."""

    def __init__(self, sampling):
        self._sampling = _num(self.name, "sampling", sampling)

    def shade(self, stroke):
        _resample_every(stroke, self._sampling)
        stroke.update_length()


def _stretch(stroke, amount, ends=(True, True)):
    p = stroke.points
    if len(p) < 2:
        return
    if ends[0]:
        p[0] += amount * _end_direction(p, 0)
    if ends[1]:
        p[-1] += amount * _end_direction(p, -1)
    stroke.update_length()


class pyBackboneStretcherShader(StrokeShader):  # noqa: N801
    """Move both end vertices outwards by ``l`` pixels."""

    def __init__(self, l):  # noqa: E741 - Blender's argument name
        self._l = _num(self.name, "l", l)

    def shade(self, stroke):
        _stretch(stroke, self._l)


class pyLengthDependingBackboneStretcherShader(StrokeShader):  # noqa: N801
    """Move both end vertices outwards by ``l`` times the stroke's length."""

    def __init__(self, l):  # noqa: E741
        self._l = _num(self.name, "l", l)

    def shade(self, stroke):
        _stretch(stroke, self._l * stroke.length_2d)


class pyBackboneStretcherNoCuspShader(StrokeShader):  # noqa: N801
    """Move the end vertices outwards by ``l`` pixels, except an end whose two last vertices
    are both cusps."""

    def __init__(self, l):  # noqa: E741
        self._l = _num(self.name, "l", l)

    def shade(self, stroke):
        n = len(stroke)
        if n < 2:
            return
        cusp = int(Nature.CUSP)
        first = not (_nature_at(stroke, 0) & _nature_at(stroke, 1) & cusp)
        last = not (_nature_at(stroke, n - 1) & _nature_at(stroke, n - 2) & cusp)
        _stretch(stroke, self._l, (first, last))


class pyGuidingLineShader(StrokeShader):  # noqa: N801
    """Lay the stroke on the straight line joining its ends, through its middle vertex.

    Vertices keep their arc-length parameter u: each lies at ``middle + (u - u_mid) (last -
    first)``.
    """

    def shade(self, stroke):
        p = stroke.points
        if len(p) < 2 or stroke.length_2d <= 0:
            return
        u = stroke._abscissa() / stroke.length_2d
        t = p[-1] - p[0]
        mid = int(np.argmax(u >= 0.5))
        stroke.points[:] = p[mid] + (u - u[mid])[:, None] * t
        stroke.update_length()


class pyDiffusion2Shader(StrokeShader):  # noqa: N801
    """Move each vertex along its 2D normal by ``lambda1`` times its 2D turning angle,
    ``nbIter - 1`` times.

    As Blender's shader, each pass moves the vertices one after the other, from the first:
    a vertex's angle (``Curvature2DAngleF0D``: an end takes its neighbour's) is measured with
    the vertices before it already moved in this pass. The normal (``Normal2DF0D``) of a
    vertex on an FEdge is that FEdge's, which moving the vertex does not change; a free
    vertex's follows its neighbours as they move.
    """

    def __init__(self, lambda1, nbIter):  # noqa: N803
        self._lambda = _num(self.name, "lambda1", lambda1)
        self._iterations = _int(self.name, "nbIter", nbIter)

    def shade(self, stroke):
        n = len(stroke)
        if n < 3 or self._iterations <= 1:
            return
        g = _functions._Geom(stroke._vertex_sequence())
        k = np.arange(n)
        fedges = g.fedges_at(k)
        lam = self._lambda
        normals = Normal2DF0D()._values(g, k, fedges)
        # the moves of vertices on FEdges, fixed; None for a free vertex
        fixed = [lam * complex(x, y) if on else None
                 for (x, y), on in zip(normals.tolist(), (fedges[0] >= 0).tolist(),
                                       strict=True)]  # fmt: skip
        z = [complex(x, y) for x, y in stroke.points.tolist()]
        last = n - 1
        for _ in range(1, self._iterations):
            for i in range(n):
                c = 1 if i == 0 else (last - 1 if i == last else i)
                d1, d2 = z[c] - z[c - 1], z[c + 1] - z[c]
                l1, l2 = abs(d1), abs(d2)
                if l1 == 0.0 or l2 == 0.0:
                    continue  # no angle: the vertex stays
                cos = (d1.real * d2.real + d1.imag * d2.imag) / (l1 * l2)
                angle = math.acos(1.0 if cos > 1.0 else (-1.0 if cos < -1.0 else cos))
                move = fixed[i]
                if move is None:
                    move = lam * _free_normal(z, i)
                z[i] += move * angle
        stroke.points[:] = np.array([[w.real, w.imag] for w in z])
        stroke.update_length()


def _free_normal(z, i):
    """``Normal2DF0D`` at vertex ``i`` of points ``z`` (complex) that lie on no FEdge: the
    right-hand normals of the segments before and after it, summed and normalised."""
    last = len(z) - 1
    d = z[1] - z[0] if i == 0 else z[i] - z[i - 1]
    if 0 < i < last:
        d = d + (z[i + 1] - z[i])
    length = abs(d)
    # the right-hand normal (dy, -dx) of d is -i d
    return -1j * d / length if length > 0 else 0j

class pyTipRemoverShader(StrokeShader):  # noqa: N801
    """Remove the vertices closer than ``l`` to either end (as TipRemoverShader)."""

    def __init__(self, l):  # noqa: E741
        self._l = _num(self.name, "l", l)

    @staticmethod
    def check_vertex(v, length):
        """True when the StrokeVertex ``v`` is closer than ``length`` to an end of its stroke."""
        s = v.curvilinear_abscissa
        return s < length or v.stroke_length - s < length

    def shade(self, stroke):
        _remove_tips(stroke, self._l)


class pyTVertexRemoverShader(StrokeShader):  # noqa: N801
    """Remove an end vertex that is a T-vertex (strokes of 4 vertices or more)."""

    def shade(self, stroke):
        n = len(stroke)
        if n < 4:
            return
        keep = np.ones(n, bool)
        keep[0] = not (_nature_at(stroke, 0) & Nature.T_VERTEX)
        keep[-1] = not (_nature_at(stroke, n - 1) & Nature.T_VERTEX)
        if not keep.all():
            _keep(stroke, np.nonzero(keep)[0])
        stroke.update_length()

    @property
    def shade_many(self):
        return _many_form(self, pyTVertexRemoverShader, self._shade_many)

    def _shade_many(self, strokes):
        """:meth:`shade` on many strokes: their end vertices' natures read at once, and the
        strokes that lose an end rebuilt together."""
        batch = [st for st in strokes if len(st) >= 4]
        for st in batch:
            st.update_length()
        batch = [st for st in batch if st._vm is not None]
        if not batch:
            return
        ends = np.array([[0, len(st) - 1] for st in batch], np.int64)
        a = np.array([st._a[[0, -1]] for st in batch], np.int64)
        b = np.array([st._b[[0, -1]] for st in batch], np.int64)
        t = np.array([st._t[[0, -1]] for st in batch], float)
        # the SVertex an end lies on (StrokeVertex.nature), and whether it is a TVertex's
        sv = np.where((t == 0.0) | (b < 0), a, np.where(t == 1.0, b, -1))
        sv = np.where(a >= 0, sv, -1)
        vm = batch[0]._vm
        vv = np.where(sv >= 0, _functions.graph(vm).vv_of_sv[np.maximum(sv, 0)], -1)
        t_end = (vv >= 0) & ((vm.vv_nature[np.maximum(vv, 0)] & int(Nature.T_VERTEX)) != 0)
        losing = np.flatnonzero(t_end.any(axis=1))
        if not len(losing):
            return
        cut = [batch[k] for k in losing.tolist()]
        keep = [np.arange(int(t_end[k, 0]), ends[k, 1] + 1 - int(t_end[k, 1]))
                for k in losing.tolist()]  # fmt: skip
        rebuild_many(cut, np.concatenate(keep), np.zeros(sum(len(x) for x in keep)),
                     [len(x) for x in keep])  # fmt: skip


class pyHLRShader(StrokeShader):  # noqa: N801
    """Show only the visible parts: at each view vertex, visibility becomes that of the
    ViewEdge that leaves it (QI 0), and holds until the next view vertex."""

    def shade(self, stroke):
        n = len(stroke)
        vm = stroke._vm
        if n < 4 or vm is None:
            return
        fedge = _segment_fedges(stroke)
        found = np.flatnonzero(fedge >= 0)
        if len(found) == 0:
            return
        # visibility is read where a view vertex starts a segment on an FEdge, and at the
        # first segment that has one; it holds from there to the next such segment
        k = np.arange(n - 1)
        update = (_view_vertex_mask(stroke)[:-1] & (fedge >= 0)) | (k == found[0])
        update[: found[0]] = False
        last = np.maximum.accumulate(np.where(update, k, -1))
        qi0 = vm.ve_qi[vm.fe_viewedge[np.maximum(fedge, 0)]] == 0
        held = last >= 0
        stroke.visible_array[k[held]] = qi0[last[held]]

    @property
    def shade_many(self):
        return _many_form(self, pyHLRShader, self._shade_many)

    def _shade_many(self, strokes):
        """:meth:`shade` on many strokes of one view map: every segment's FEdge and every
        vertex's nature found at once."""
        batch = [st for st in strokes if len(st) >= 4 and st._vm is not None]
        if not batch:
            return
        vm = batch[0]._vm
        counts = np.array([len(st) for st in batch], np.int64)
        ends = np.cumsum(counts)
        starts = ends - counts
        a = np.concatenate([st._a for st in batch]).astype(np.int64)
        b = np.concatenate([st._b for st in batch]).astype(np.int64)
        t = np.concatenate([st._t for st in batch])
        # segment g joins vertices g and g + 1 (not across strokes: the last vertex of each)
        fedge = np.full(len(a), -1, np.int64)
        fedge[ends - 1] = -2
        look = _functions._lookup(vm)
        for u, v in ((a[:-1], a[1:]), (a[:-1], b[1:]), (b[:-1], a[1:]), (b[:-1], b[1:])):
            miss = np.flatnonzero(fedge[:-1] == -1)
            if not len(miss):
                break
            fedge[miss] = look.find(u[miss], v[miss])
        fedge[ends - 1] = -1
        sv = np.where((t == 0.0) | (b < 0), a, np.where(t == 1.0, b, -1))
        sv = np.where(a >= 0, sv, -1)
        vv = np.where(sv >= 0, _functions.graph(vm).vv_of_sv[np.maximum(sv, 0)], -1)
        vv_nature = np.asarray(vm.vv_nature)[np.maximum(vv, 0)]
        at_vv = (vv >= 0) & ((vv_nature & int(Nature.VIEW_VERTEX)) != 0)
        owner = np.repeat(np.arange(len(batch)), counts)
        on = np.flatnonzero(fedge >= 0)
        has, first_on = np.unique(owner[on], return_index=True)
        first = np.full(len(batch), np.iinfo(np.int64).max)
        first[has] = on[first_on]  # each stroke's first segment on an FEdge
        g = np.arange(len(a))
        is_seg = g != np.repeat(ends - 1, counts)
        update = ((at_vv & (fedge >= 0)) | (g == first[owner])) & (g >= first[owner]) & is_seg
        last = np.maximum.accumulate(np.where(update, g, -1))
        held = is_seg & (last >= np.repeat(starts, counts))
        qi0 = vm.ve_qi[vm.fe_viewedge[np.maximum(fedge, 0)]] == 0
        visible = np.concatenate([st.visible_array for st in batch])
        visible[held] = qi0[last[held]]
        for st, lo, hi in zip(batch, starts.tolist(), ends.tolist(), strict=True):
            st.visible_array[:] = visible[lo:hi]


class pySinusDisplacementShader(StrokeShader):  # noqa: N801
    """Displace the stroke along its normals by a sine wave of frequency ``f`` (periods per
    stroke) and amplitude ``a``, tapering to nothing at both ends."""

    def __init__(self, f, a):
        self._f = _num(self.name, "f", f)
        self._a = _num(self.name, "a", a)

    def shade(self, stroke):
        p = stroke.points
        if len(p) < 2 or stroke.length_2d <= 0:
            return
        u = stroke._abscissa() / stroke.length_2d
        amp = self._a * (1 - 2 * np.abs(u - 0.5)) * np.cos(self._f * u * 6.28)
        stroke.points[:] = p + _along(Normal2DF0D(), stroke) * amp[:, None]
        stroke.update_length()


class pyPerlinNoise1DShader(StrokeShader):  # noqa: N801
    """Displace each vertex diagonally by a turbulence of x + y (Noise.turbulence1 with
    ``freq``, ``amp``, ``oct``): strokes at one place are displaced alike."""

    def __init__(self, freq=10, amp=10, oct=4, seed=-1):  # noqa: A002
        self._noise = Noise(_int(self.name, "seed", seed))
        self._freq = _num(self.name, "freq", freq)
        self._amp = _num(self.name, "amp", amp)
        self._oct = _int(self.name, "oct", oct)

    def shade(self, stroke):
        p = stroke.points
        if not len(p):
            return
        res = _turbulence1(self._noise, p[:, 0] + p[:, 1], self._freq, self._amp, self._oct)
        stroke.points[:] = p + res[:, None]
        stroke.update_length()


class pyPerlinNoise2DShader(StrokeShader):  # noqa: N801
    """Displace each vertex diagonally by a turbulence of its 2D position
    (Noise.turbulence2)."""

    def __init__(self, freq=10, amp=10, oct=4, seed=-1):  # noqa: A002
        self._noise = Noise(_int(self.name, "seed", seed))
        self._freq = _num(self.name, "freq", freq)
        self._amp = _num(self.name, "amp", amp)
        self._oct = _int(self.name, "oct", oct)

    def shade(self, stroke):
        p = stroke.points
        if not len(p):
            return
        res = _turbulence2(self._noise, p, self._freq, self._amp, self._oct)
        stroke.points[:] = p + res[:, None]
        stroke.update_length()


# --- blueprint shaders -------------------------------------------------------------------------


def _phases(count):
    """Phase i / (count - 1) and unit direction (cos 2 pi phase, sin 2 pi phase)."""
    phase = np.arange(count) / (count - 1)
    return phase, np.c_[np.cos(2 * pi * phase), np.sin(2 * pi * phase)]


def _blueprint_layout(stroke, turns):
    """Resample for ``turns`` turns of 32 vertices; (per_turn, bounding box) or None."""
    p = stroke.points
    if len(p) < 2:
        return None
    lo, hi = p.min(0), p.max(0)
    stroke.resample(32 * turns)
    per_turn = len(stroke) // turns
    if per_turn < 2:
        return None
    if len(stroke) > per_turn * turns:  # the vertices no turn uses
        _keep(stroke, np.arange(per_turn * turns))
    return per_turn, lo, hi


def _jitter(rng, limit, size=None):
    limit = abs(int(limit))
    return rng.integers(-limit, limit + 1, size=size).astype(float)


class _BluePrintTurns(StrokeShader):
    """``turns`` closed curves round the stroke's bounding box, each turn's radius (one, or one
    per axis) and centre jittered by up to ``random_radius`` and ``random_center`` pixels, the
    jitter blended in along the turn. Subclasses give the first radius."""

    _radius_axes = None  # None: one radius; 2: a radius per axis

    def __init__(self, turns=1, random_radius=3, random_center=5):
        self._turns = max(_int(self.name, "turns", turns), 1)
        self._rr = _int(self.name, "random_radius", random_radius)
        self._rc = _int(self.name, "random_center", random_center)

    def _first_radius(self, centre, lo):
        raise NotImplementedError

    def shade(self, stroke):
        layout = _blueprint_layout(stroke, self._turns)
        if layout is None:
            return
        per_turn, lo, hi = layout
        rng = _rng()
        phase, direction = _phases(per_turn)
        centre = (lo + hi) / 2.0
        radius = self._first_radius(centre, lo)
        out = []
        for _ in range(self._turns):
            r0, c0 = radius, centre
            radius = radius + _jitter(rng, self._rr, self._radius_axes)
            centre = centre + _jitter(rng, self._rc, 2)
            r = np.atleast_1d(r0) + np.atleast_1d(radius - r0) * phase[:, None]  # (n, 1 or 2)
            c = c0 + (centre - c0) * phase[:, None]
            out.append(c + r * direction)
        stroke.points[:] = np.concatenate(out)
        stroke.update_length()


class pyBluePrintCirclesShader(_BluePrintTurns):  # noqa: N801
    """Replace the stroke by ``turns`` circles round its bounding box, each turn's radius
    and centre jittered by up to ``random_radius`` and ``random_center`` pixels."""

    def _first_radius(self, centre, lo):
        return float((centre - lo).sum() / 2.0)


class pyBluePrintEllipsesShader(_BluePrintTurns):  # noqa: N801
    """Replace the stroke by ``turns`` ellipses fitting its bounding box, jittered as
    pyBluePrintCirclesShader (each radius on its own)."""

    _radius_axes = 2

    def _first_radius(self, centre, lo):
        return centre - lo


def _square_sides(per_turn, starts, vectors):
    """Points and visibility of four sides, each drawn from ``starts[k]`` along
    ``vectors[k]``; the last vertex of each side is hidden (sides overshoot their corners)."""
    f = per_turn // 4
    bounds = [0, f, 2 * f, 3 * f, per_turn]
    points = np.empty((per_turn, 2))
    visible = np.ones(per_turn, bool)
    for k in range(4):
        lo, hi = bounds[k], bounds[k + 1]
        if hi <= lo:
            continue
        i = np.arange(lo, hi)
        points[lo:hi] = starts[k] + vectors[k] * ((i - lo) / max(hi - lo - 1, 1))[:, None]
        visible[hi - 1] = False
    return points, visible


class pyBluePrintSquaresShader(StrokeShader):  # noqa: N801
    """Replace the stroke by the four sides of its bounding box, each overshooting its
    corners by ``bb_len`` pixels; ``bb_rand`` jitters the side ends (``turns`` repeats the
    square)."""

    def __init__(self, turns=1, bb_len=10, bb_rand=0):
        self._turns = max(_int(self.name, "turns", turns), 1)
        self._bb_len = _num(self.name, "bb_len", bb_len)
        self._bb_rand = _int(self.name, "bb_rand", bb_rand)

    def shade(self, stroke):
        layout = _blueprint_layout(stroke, self._turns)
        if layout is None:
            return
        per_turn, lo, hi = layout
        e = self._bb_len
        ends = np.array([
            [lo[0] - e, lo[1]], [hi[0] + e, lo[1]],  # bottom, left to right
            [hi[0], lo[1] - e], [hi[0], hi[1] + e],  # right, upwards
            [hi[0] + e, hi[1]], [lo[0] - e, hi[1]],  # top, right to left
            [lo[0], hi[1] + e], [lo[0], lo[1] - e],  # left, downwards
        ])  # fmt: skip
        if self._bb_rand:
            rng = _rng()
            big, small = self._bb_rand, self._bb_rand // 2
            for k in range(8):
                along_x = k in (0, 1, 4, 5)  # a horizontal side's ends move most along x
                jx, jy = (big, small) if along_x else (small, big)
                ends[k] += (_jitter(rng, jx), _jitter(rng, jy))
        starts, vectors = ends[0::2], ends[1::2] - ends[0::2]
        points, visible = _square_sides(per_turn, starts, vectors)
        stroke.points[:] = np.tile(points, (self._turns, 1))
        stroke.visible_array[:] = np.tile(visible, self._turns)
        stroke.update_length()


class pyBluePrintDirectedSquaresShader(StrokeShader):  # noqa: N801
    """Replace the stroke by a square along its principal directions (the eigenvectors of
    its vertices' covariance), sides scaled by ``mult`` and overshooting by ``bb_len`` %."""

    def __init__(self, turns=1, bb_len=10, mult=1):
        self._turns = max(_int(self.name, "turns", turns), 1)
        self._bb_len = 1.0 + _num(self.name, "bb_len", bb_len) * 0.01
        self._mult = _num(self.name, "mult", mult)

    def shade(self, stroke):
        if len(stroke) < 2:
            return
        stroke.resample(32 * self._turns)
        p = stroke.points
        mean = p.mean(0)
        d = p - mean
        vx, vy = (d * d).mean(0)
        vxy = float((d[:, 0] * d[:, 1]).mean())
        trace, det = vx + vy, vx * vy - vxy * vxy
        root = math.sqrt(max(trace * trace - 4.0 * det, 0.0))
        l1, l2 = max(1e-12, (trace + root) / 2.0), max(1e-12, (trace - root) / 2.0)
        if vx != vy:
            theta = math.atan(2.0 * vxy / (vx - vy)) / 2.0
        else:  # atan's limit at infinity
            theta = math.copysign(pi / 4.0, vxy) if vxy else 0.0
        if vy > vx:
            a1, a2 = theta + pi / 2.0, theta + pi
        else:
            a1, a2 = theta, theta + pi / 2.0
        e1 = np.array([math.cos(a1), math.sin(a1)]) * math.sqrt(l1) * self._mult
        e2 = np.array([math.cos(a2), math.sin(a2)]) * math.sqrt(l2) * self._mult
        per_turn = len(stroke) // self._turns
        if per_turn < 2:
            return
        if len(stroke) > per_turn * self._turns:
            _keep(stroke, np.arange(per_turn * self._turns))
        b1 = self._bb_len
        b2 = 1.0 + (b1 - 1.0) * math.sqrt(l1 / l2)
        starts = np.array([mean - e1 - e2 * b2, mean - e1 * b1 + e2,
                           mean + e1 + e2 * b2, mean + e1 * b1 - e2])  # fmt: skip
        vectors = np.array([e2 * b2 * 2, e1 * b1 * 2, -e2 * b2 * 2, -e1 * b1 * 2])
        points, visible = _square_sides(per_turn, starts, vectors)
        stroke.points[:] = np.tile(points, (self._turns, 1))
        stroke.visible_array[:] = np.tile(visible, self._turns)
        stroke.update_length()


# --- caps (used by Blender's parameter editor) ---------------------------------------------------


def iter_stroke_vertices(stroke, epsilon=1e-6):
    """Yield the stroke's vertices, skipping each that lies within ``epsilon`` of the one
    before it."""
    p = stroke.points
    if not len(p):
        return
    yield stroke[0]
    for k in range(1, len(p)):
        if np.linalg.norm(p[k] - p[k - 1]) > epsilon:
            yield stroke[k]


class RoundCapShader(StrokeShader):
    """Round both ends: a half disc whose radius is the half-thickness at each end.

    Repeated vertices are dropped, then max(5, thickness) vertices are added beyond each end,
    out to the radius, their thickness following the disc's profile down to 0 at the tip. The
    stroke gets longer by half its thickness at each end.
    """

    def round_cap_thickness(self, x):
        """The disc's half-width at ``x`` in [0, 1] along the cap (0 at its base, 1 at its tip)."""
        x = max(0.0, min(float(x), 1.0))
        return (1.0 - x * x) ** 0.5

    def shade(self, stroke):
        _drop_repeats(stroke)
        n = len(stroke)
        if n < 2:
            return
        p, th = stroke.points.copy(), stroke.thickness_array.copy()
        counts = [max(5, int(th[0].sum())), max(5, int(th[-1].sum()))]
        _rebuild(stroke, np.r_[np.zeros(counts[0]), np.arange(n), np.full(counts[1], n - 1)],
                 np.zeros(n + sum(counts)))  # fmt: skip
        for end, k in ((0, counts[0]), (-1, counts[1])):
            x = np.arange(k, 0, -1) / k  # from the tip inwards
            radius = th[end].sum() / 2.0
            tip = p[end] + _end_direction(p, end) * radius * x[:, None]
            scale = np.sqrt(1.0 - np.clip(x, 0.0, 1.0) ** 2)
            cap = slice(0, k) if end == 0 else slice(len(stroke) - k, None)
            order = slice(None) if end == 0 else slice(None, None, -1)
            stroke.points[cap] = tip[order]
            stroke.thickness_array[cap] = (th[end] * scale[:, None])[order]
        stroke.update_length()


class SquareCapShader(StrokeShader):
    """Square both ends: one vertex added beyond each end at the half-thickness there.

    Repeated vertices are dropped first; the new end vertices take the old ends' attributes.
    """

    def shade(self, stroke):
        _drop_repeats(stroke)
        n = len(stroke)
        if n < 2:
            return
        p, th = stroke.points.copy(), stroke.thickness_array
        reach = th[0].sum() / 2.0, th[-1].sum() / 2.0
        _keep(stroke, np.r_[0, np.arange(n), n - 1])
        stroke.points[0] = p[0] + _end_direction(p, 0) * reach[0]
        stroke.points[-1] = p[-1] + _end_direction(p, -1) * reach[1]
        stroke.update_length()


__all__ = [
    "BackboneStretcherShader", "BezierCurveShader", "BlenderTextureShader",
    "CalligraphicShader", "ColorNoiseShader", "ConstantColorShader", "ConstantThicknessShader",
    "ConstrainedIncreasingThicknessShader", "GuidingLinesShader", "IncreasingColorShader",
    "IncreasingThicknessShader", "PolygonalizationShader", "RoundCapShader", "SamplingShader",
    "SkeletalStrokeShader", "SmoothingShader", "SpatialNoiseShader", "SquareCapShader",
    "StrokeShader", "StrokeTextureShader",
    "StrokeTextureStepShader", "ThicknessNoiseShader", "TipRemoverShader",
    "py2DCurvatureColorShader", "pyBackboneStretcherNoCuspShader", "pyBackboneStretcherShader",
    "pyBluePrintCirclesShader", "pyBluePrintDirectedSquaresShader", "pyBluePrintEllipsesShader",
    "pyBluePrintSquaresShader", "pyConstantColorShader", "pyConstantThicknessShader",
    "pyConstrainedIncreasingThicknessShader", "pyDecreasingThicknessShader",
    "pyDepthDiscontinuityThicknessShader", "pyDiffusion2Shader",
    "pyFXSVaryingThicknessWithDensityShader", "pyGuidingLineShader", "pyHLRShader",
    "pyImportance2DThicknessShader", "pyImportance3DThicknessShader", "pyIncreasingColorShader",
    "pyIncreasingThicknessShader", "pyInterpolateColorShader",
    "pyLengthDependingBackboneStretcherShader", "pyMaterialColorShader",
    "pyModulateAlphaShader", "pyNonLinearVaryingThicknessShader", "pyPerlinNoise1DShader",
    "pyPerlinNoise2DShader", "pyRandomColorShader", "pySLERPThicknessShader",
    "pySamplingShader", "pySinusDisplacementShader", "pyTVertexRemoverShader",
    "pyTVertexThickenerShader", "pyTimeColorShader", "pyTipRemoverShader",
    "pyZDependingThicknessShader",
]  # fmt: skip

# Blender's module exposes these too (its own imports)
_ = (BoundingBox, GetProjectedZF0D, Orientation2DF1D, StrokeAttribute, StrokeVertex,
     StrokeVertexIterator, bound, pairwise, phase_to_direction, pyUEqualsUP0D,
     pyVertexNatureUP0D)  # fmt: skip
