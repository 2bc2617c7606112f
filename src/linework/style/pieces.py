"""Many curves' points as one set of arrays, for operations over all of them at once.

A :class:`Pieces` holds the CurvePoint (a, b, t) triples of many curves concatenated. What is
computed over it is computed for each curve as if it were alone, with the same floating-point
operations in the same order (arc lengths restart at each curve, sampling starts at each
curve's start), so the results equal the one-curve-at-a-time ones bit for bit
(:func:`linework.style.curve._sample`, ``_PointSequence.abscissa``, the 0D functions).
"""

from __future__ import annotations

import itertools

import numpy as np

from linework.style.curve import _PointSequence, _samples_on_segments


def runs(counts):
    """For runs of ``counts`` items: the run of each item and its place in the run, both
    ndarrays of shape (sum(counts),)."""
    counts = np.asarray(counts, np.int64)
    total = int(counts.sum())
    run = np.repeat(np.arange(len(counts)), counts)
    place = np.arange(total) - np.repeat(np.cumsum(counts) - counts, counts)
    return run, place


def restarting_cumsum(d, starts, counts):
    """Arc lengths that restart at each piece, as ``np.r_[0, np.cumsum(d_piece)]`` gives them.

    A running sum over the concatenated pieces minus its value at each piece's start would
    round differently; instead each piece is a row of a zero-padded matrix summed along its
    rows (the same additions in the same order). Pieces are grouped by size (within a factor
    of two) so that the padding stays small.

    Parameters
    ----------
    d : ndarray of shape (sum(counts) - 1,)
        Segment lengths of the concatenated points (those across two pieces are ignored).
    starts, counts : ndarray of shape (m,)
        First point and number of points of each piece.

    Returns
    -------
    ndarray of shape (sum(counts),)
    """
    out = np.zeros(int(counts.sum()))
    many = np.flatnonzero(counts > 1)
    if not len(many):
        return out
    group = np.frexp((counts[many] - 1).astype(float))[1]  # (c - 1) in [2^(g-1), 2^g)
    for g in np.unique(group).tolist():
        ks = many[group == g]
        nseg = counts[ks] - 1
        row, col = runs(nseg)
        z = np.zeros((len(ks), int(nseg.max()) + 1))
        src = np.repeat(starts[ks], nseg) + col
        z[row, col + 1] = d[src]
        np.cumsum(z, axis=1, out=z)
        out[src + 1] = z[row, col + 1]
    return out


class Pieces:
    """Curves given by their points concatenated: piece k is rows ``starts[k]:ends[k]``.

    Parameters
    ----------
    vm : ViewMap
    a, b, t : ndarray of shape (n,)
        The points, as CurvePoint (a, b, t) triples.
    counts : ndarray of shape (m,)
        Points per piece.
    abscissa : ndarray of shape (n,), optional
        Arc length from each piece's first point, when known.
    """

    def __init__(self, vm, a, b, t, counts, abscissa=None):
        self.vm = vm
        self.a, self.b, self.t = a, b, t
        self.counts = np.asarray(counts, np.int64)
        self.ends = np.cumsum(self.counts)
        self.starts = self.ends - self.counts
        self._abscissa = abscissa

    def __len__(self):
        return len(self.counts)

    def points2d(self):
        """2D positions, shape (n, 2), as ``_PointSequence.points2d`` computes them."""
        p2 = self.vm.sv_point2d
        pa = p2[self.a, :2]
        pb = p2[np.maximum(self.b, 0), :2]
        return pa + self.t[:, None] * (pb - pa)

    def abscissa(self):
        """Arc length of each point from its piece's first point, shape (n,) (as
        ``_PointSequence.abscissa`` of the piece alone)."""
        if self._abscissa is None:
            p = self.points2d()
            d = np.linalg.norm(np.diff(p, axis=0), axis=1) if len(p) > 1 else np.zeros(0)
            self._abscissa = restarting_cumsum(d, self.starts, self.counts)
        return self._abscissa

    def lengths(self):
        """2D length of each piece (``Curve.length_2d``), shape (m,)."""
        if not len(self.a):
            return np.zeros(len(self))
        x = self.abscissa()
        return np.where(self.counts > 0, x[np.maximum(self.ends - 1, 0)], 0.0)

    def curvatures(self, k):
        """:class:`Curvature2DAngleF0D` at points ``k``, each an interior point of its piece
        (so its two neighbours are of the same piece), shape (len(k),)."""
        from linework.freestyle.functions import Curvature2DAngleF0D, _Geom

        geom = _Geom(_PointSequence(self.vm, self.a, self.b, self.t))
        return np.asarray(Curvature2DAngleF0D()._values(geom, k), float)

    def interior(self, which=None):
        """Interior points of pieces ``which`` (all when None): their pieces and indices."""
        which = np.arange(len(self)) if which is None else which
        which = which[self.counts[which] >= 3]
        inner = self.counts[which] - 2
        run, place = runs(inner)
        return which[run], self.starts[which][run] + 1 + place

    def take(self, which):
        """The pieces ``which`` (indices, in order), their arc lengths kept."""
        run, place = runs(self.counts[which])
        rows = self.starts[which][run] + place
        x = None if self._abscissa is None else self._abscissa[rows]
        return Pieces(self.vm, self.a[rows], self.b[rows], self.t[rows],
                       self.counts[which], x)  # fmt: skip


def sample_pieces(pieces, step):
    """Each piece sampled every ``step`` from its own start, plus its own points (as
    :func:`linework.style.curve._sample` samples one curve). Every piece has two or more
    points.

    Parameters
    ----------
    pieces : _Pieces
    step : float

    Returns
    -------
    _Pieces
    """
    if step <= 0 or not len(pieces):
        return pieces
    x = pieces.abscissa()
    m = len(pieces)
    totals = x[pieces.ends - 1]
    # the samples np.arange(step, total, step) gives each piece: it has ceil((total - step) /
    # step) of them, at values that depend on their rank alone (one arange serves them all)
    n_extra = np.ceil((totals - step) / step)
    n_extra = np.where(n_extra > 0, n_extra, 0).astype(np.int64)
    run, place = runs(n_extra)
    extra = np.arange(step, float(totals.max()), step)[place] if len(place) else np.zeros(0)
    # the union of each piece's abscissae and samples, sorted: np.union1d per piece
    values = np.concatenate([x, extra])
    piece = np.concatenate([np.repeat(np.arange(m), pieces.counts), run])
    own = np.concatenate([np.ones(len(x), bool), np.zeros(len(extra), bool)])
    order = np.lexsort((~own, values, piece))
    values, piece, own = values[order], piece[order], own[order]
    first = np.ones(len(values), bool)
    first[1:] = (piece[1:] != piece[:-1]) | (values[1:] != values[:-1])
    last = np.flatnonzero(np.r_[first[1:], True])
    s, s_piece = values[first], piece[first]
    # searchsorted(abscissa, s, "right") per piece: the piece's own points up to s (all points
    # of the pieces before it come earlier in this order)
    at_or_below = np.cumsum(own)[last] - pieces.starts[s_piece]
    seg = pieces.starts[s_piece] + np.clip(at_or_below - 1, 0, pieces.counts[s_piece] - 2)
    a, b, t, end_t = _samples_on_segments(pieces.a, pieces.b, pieces.t, x, s, seg)
    counts = np.bincount(s_piece, minlength=m)
    ends = np.cumsum(counts) - 1
    t[ends] = end_t[ends]  # each piece's last sample is its end point
    return Pieces(pieces.vm, a, b, t, counts)


def sample_curves(vm, a, b, t, counts, step):
    """The points of curves sampled every ``step`` (each as ``Curve._point_sequence(step)``:
    a curve of fewer than two points keeps its own).

    Parameters
    ----------
    vm : ViewMap
    a, b, t : ndarray of shape (n,)
        The curves' points, one curve after the other.
    counts : ndarray of shape (m,), int
    step : float

    Returns
    -------
    a, b, t : ndarray of shape (n2,)
    counts : ndarray of shape (m,)
    """
    many = counts >= 2
    if not many.any():
        return a, b, t, counts
    sampled = sample_pieces(Pieces(vm, a, b, t, counts).take(np.flatnonzero(many)), step)
    new_counts = counts.copy()
    new_counts[many] = sampled.counts
    into = np.repeat(many, new_counts)  # the new rows that are samples
    own = np.repeat(~many, counts)  # the old rows kept as they are
    out = []
    for old, new in ((a, sampled.a), (b, sampled.b), (t, sampled.t)):
        arr = np.empty(int(new_counts.sum()), old.dtype)
        arr[into] = new
        arr[~into] = old[own]
        out.append(arr)
    return (*out, new_counts)


# --- built-in 1D predicates over many pieces ---------------------------------------------


def _turns(pieces, angle):
    """Per piece, how many of its points turn by more than ``angle`` (the curvature at an
    end is its neighbour's; a piece of fewer than three points turns by 0 everywhere)."""
    counts = pieces.counts
    out = np.where(counts < 3, counts if 0.0 > angle else 0, 0).astype(np.int64)
    piece, k = pieces.interior()
    if len(k):
        turned = (pieces.curvatures(k) > angle).astype(np.int64)
        big = np.unique(piece)
        first = pieces.starts[big] + 1  # the interior runs, in order
        start_in_k = np.searchsorted(k, first)
        end_in_k = np.searchsorted(k, pieces.ends[big] - 2)
        out[big] = np.add.reduceat(turned, start_in_k) + turned[start_in_k] + turned[end_in_k]
    return out


def predicate_1d_form(pred):
    """``holds(pieces)`` for a built-in 1D predicate, bool (m,) (what calling it on each
    piece as a Chain gives), else None."""
    from linework.freestyle.functions import (
        Curvature2DAngleF0D,
        pyDensityAnisotropyF0D,
        pyDensityAnisotropyF1D,
    )
    from linework.freestyle.predicates import (
        FalseUP1D,
        NotUP1D,
        TrueUP1D,
        pyHighDensityAnisotropyUP1D,
        pyHigherLengthUP1D,
        pyHigherNumberOfTurnsUP1D,
    )

    kind = type(pred)
    if kind is TrueUP1D:
        return lambda pieces: np.ones(len(pieces), bool)
    if kind is FalseUP1D:
        return lambda pieces: np.zeros(len(pieces), bool)
    if kind is NotUP1D:
        inner = predicate_1d_form(pred.predicate)
        return None if inner is None else (lambda pieces: ~inner(pieces))
    if kind is pyHigherLengthUP1D:
        return lambda pieces: pieces.lengths() > pred._l
    if kind is pyHigherNumberOfTurnsUP1D and type(pred.func) is Curvature2DAngleF0D:
        return lambda pieces: _turns(pieces, pred._a) > pred._n
    if (kind is pyHighDensityAnisotropyUP1D and type(pred.func) is pyDensityAnisotropyF1D
            and type(pred.func._func) is pyDensityAnisotropyF0D):  # fmt: skip
        integration = _integration_kind(pred.func.integration_type)
        if integration is None:
            return None  # (the general path says what is wrong)
        f = pred.func
        return lambda pieces: _pointwise_integrals(pieces, f._func, f._sampling,
                                                   integration) > pred._l  # fmt: skip
    return None


def _integration_kind(integration_type):
    """The IntegrationType as an int, or None when it is not one."""
    try:
        kind = int(integration_type)
    except (TypeError, ValueError):
        return None
    return kind if kind in range(6) else None


def _pointwise_integrals(pieces, func0d, step, kind):
    """Per piece, what ``integrate(func0d, points_begin(step), points_end(step), kind)`` gives
    on it as a Chain, for a 0D function whose value at a point depends on that point alone
    (evaluated at every piece's samples at once, reduced piece by piece as ``integrate``
    reduces them), ndarray of shape (m,)."""
    from linework.freestyle.functions import _Geom, _reduce

    a, b, t, counts = pieces.a, pieces.b, pieces.t, pieces.counts
    if step > 0:
        a, b, t, counts = sample_curves(pieces.vm, a, b, t, counts, step)
    values = np.asarray(func0d._values(_Geom(_PointSequence(pieces.vm, a, b, t)),
                                       np.arange(len(a))), float)  # fmt: skip
    ends = np.cumsum(counts)
    out = np.zeros(len(counts))  # (no point: 0)
    for k, (lo, hi) in enumerate(zip((ends - counts).tolist(), ends.tolist(), strict=True)):
        if hi > lo:
            part = values[lo:lo + 1] if kind == 3 else values[hi - 1:hi] if kind == 4 else (
                values[lo:hi])  # (FIRST, LAST, or all the points)
            out[k] = float(_reduce(part, kind, False))
    return out



def prime_point_sequences(curves, step):
    """Sample all ``curves`` every ``step`` at once and keep each one's samples, as its own
    ``_point_sequence(step)`` would make them (for operators about to ask every curve).

    Parameters
    ----------
    curves : list of Curve
        Curves of one view map; those of fewer than two points, or already sampled at
        ``step``, are left alone.
    step : float
    """
    if step <= 0:
        return
    todo = [c for c in curves if c._vm is not None and not c._has_point_sequence(step)]
    todo = [c for c in todo if len(c._sequence()) >= 2]
    if not todo:
        return
    vm = todo[0]._vm
    todo = [c for c in todo if c._vm is vm]
    seqs = [c._sequence() for c in todo]
    a, b, t = (np.concatenate([getattr(q, k) for q in seqs]) for k in "abt")
    pieces = Pieces(vm, a, b, t, [len(q) for q in seqs])
    x = pieces.abscissa()
    out = sample_pieces(pieces, step)
    starts, ends = out.starts.tolist(), out.ends.tolist()
    for k, (c, q) in enumerate(zip(todo, seqs, strict=True)):
        if q._abscissa is None:  # measured here already: keep it
            q._abscissa = x[pieces.starts[k] : pieces.ends[k]].copy()
        lo, hi = starts[k], ends[k]
        c._keep_point_sequence(step, _PointSequence(vm, out.a[lo:hi].copy(), out.b[lo:hi].copy(),
                                                    out.t[lo:hi].copy()))  # fmt: skip


def curve_points(curves):
    """The (a, b, t) points of many curves, concatenated, as each one's ``_sequence()`` has
    them; chains fresh from chaining (their SVertices only) are converted all together.

    Parameters
    ----------
    curves : list of Curve

    Returns
    -------
    a, b, t : ndarrays of shape (n,)
    counts : ndarray of shape (len(curves),)
    """
    from linework.style.curve import Chain

    fresh = [type(c) is Chain and bool(c._svs) and not c._a and not c._has_sequence()
             for c in curves]  # fmt: skip
    counts = np.array([len(c._svs) if f else len(c._sequence()) for c, f in zip(curves, fresh,
                       strict=True)], np.int64)  # fmt: skip
    n = int(counts.sum())
    a = np.empty(n, np.int64)
    b = np.empty(n, np.int64)
    t = np.zeros(n)
    fresh = np.array(fresh, bool)
    ends = np.cumsum(counts)
    starts = ends - counts
    if fresh.any():
        # each SVertex at t = 0 towards the next; the last at t = 1 on the last segment (so
        # that it knows its FEdge), a lone one alone (_vertices_as_points for all at once)
        rows = np.concatenate([np.arange(s, e) for s, e in zip(starts[fresh].tolist(),
                               ends[fresh].tolist(), strict=True)])  # fmt: skip
        svs = np.fromiter(itertools.chain.from_iterable(c._svs for c, f in zip(curves, fresh,
                          strict=True) if f), np.int64, len(rows))  # fmt: skip
        a[rows] = svs
        b[rows[:-1]] = svs[1:]  # (wrong at each run's end: set below)
        last = ends[fresh] - 1
        many = last[counts[fresh] >= 2]
        b[many] = a[many]
        a[many] = a[many - 1]
        t[many] = 1.0
        b[last[counts[fresh] == 1]] = -1
    for k in np.flatnonzero(~fresh).tolist():
        q = curves[k]._sequence()
        a[starts[k] : ends[k]], b[starts[k] : ends[k]], t[starts[k] : ends[k]] = q.a, q.b, q.t
    return a, b, t, counts


def chain_pieces(chains):
    """The points of ``chains`` (of one view map) as :class:`Pieces` (their arc lengths measured
    anew, all together); None when they are not all Chains of one view map."""
    from linework.style.curve import Chain

    if not chains or any(type(c) is not Chain or c._vm is None for c in chains):
        return None
    vm = chains[0]._vm
    if any(c._vm is not vm for c in chains):
        return None
    # (fresh chains' points made all together, not each chain's sequence one by one)
    a, b, t, counts = curve_points(chains)
    return Pieces(vm, a, b, t, counts)
