"""``Operators.recursive_split`` over arrays: all the pieces of one recursion level at once.

The operator cuts a chain at the interior sample where a 0D function is smallest, then cuts
each piece again while a 1D predicate lets it. Piece by piece that is a dozen small numpy calls
per piece and level (resampling, arc lengths, the predicate, the function); here every piece of
a level goes through the same few calls over the concatenated points, for the built-in
functions and predicates whose values over many pieces at once this module knows.

Nothing is approximated: each piece is still resampled from its own start and measured from its
own first point, with the same floating-point operations in the same order as the general path
(arc lengths restart at each piece, the function's values at a piece's points see only that
piece's points), so the pieces come out the same to the last bit, in the same order (depth
first, as the recursion makes them).
"""

from __future__ import annotations

import numpy as np

from linework.freestyle.functions import (
    Curvature2DAngleF0D,
    _Geom,
    pyInverseCurvature2DAngleF0D,
)
from linework.freestyle.predicates import (
    FalseUP0D,
    FalseUP1D,
    NotUP1D,
    TrueUP0D,
    TrueUP1D,
    pyHigherCurvature2DAngleUP0D,
    pyHigherLengthUP1D,
    pyHigherNumberOfTurnsUP1D,
    pyParameterUP0D,
    pyParameterUP0DGoodOne,
)
from linework.style.curve import Chain, _PointSequence, _samples_on_segments
from linework.style.elements import Id


def _runs(counts):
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
        row, col = _runs(nseg)
        z = np.zeros((len(ks), int(nseg.max()) + 1))
        src = np.repeat(starts[ks], nseg) + col
        z[row, col + 1] = d[src]
        np.cumsum(z, axis=1, out=z)
        out[src + 1] = z[row, col + 1]
    return out


class _Pieces:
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
        geom = _Geom(_PointSequence(self.vm, self.a, self.b, self.t))
        return np.asarray(Curvature2DAngleF0D()._values(geom, k), float)

    def interior(self, which=None):
        """Interior points of pieces ``which`` (all when None): their pieces and indices."""
        which = np.arange(len(self)) if which is None else which
        which = which[self.counts[which] >= 3]
        inner = self.counts[which] - 2
        run, place = _runs(inner)
        return which[run], self.starts[which][run] + 1 + place

    def take(self, which):
        """The pieces ``which`` (indices, in order), their arc lengths kept."""
        run, place = _runs(self.counts[which])
        rows = self.starts[which][run] + place
        x = None if self._abscissa is None else self._abscissa[rows]
        return _Pieces(self.vm, self.a[rows], self.b[rows], self.t[rows],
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
    run, place = _runs(n_extra)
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
    return _Pieces(pieces.vm, a, b, t, counts)


# --- the built-in functions and predicates, over many pieces --------------------------------


def _function_form(func):
    """``values(curvatures)`` for a built-in curvature function, else None."""
    if type(func) is Curvature2DAngleF0D:
        return lambda curv: curv
    if type(func) is pyInverseCurvature2DAngleF0D:
        return lambda curv: np.pi - curv
    return None


def _parameters(pieces, piece, k):
    """u (arc length over the piece's length) at points ``k`` of pieces ``piece``."""
    x = pieces.abscissa()
    total = x[pieces.ends[piece] - 1]
    return np.divide(x[k], total, out=np.zeros(len(k)), where=total != 0)


def _pred0_form(pred):
    """``holds(pieces, piece, k, curvatures)`` for a built-in 0D predicate (or None: all
    points), else None."""
    kind = type(pred)
    if pred is None or kind is TrueUP0D:
        return lambda pieces, piece, k, curv: np.ones(len(k), bool)
    if kind is FalseUP0D:
        return lambda pieces, piece, k, curv: np.zeros(len(k), bool)
    if kind is pyHigherCurvature2DAngleUP0D and type(pred.func) is Curvature2DAngleF0D:
        return lambda pieces, piece, k, curv: curv > pred._a
    if kind in (pyParameterUP0D, pyParameterUP0DGoodOne):
        curved = kind is pyParameterUP0D
        if curved and type(pred._func) is not Curvature2DAngleF0D:
            return None

        def holds(pieces, piece, k, curv):
            u = _parameters(pieces, piece, k)
            inside = (pred._m <= u) & (u <= pred._M)
            return inside & (curv > 0.1) if curved else inside

        return holds
    return None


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


def _pred1_form(pred):
    """``holds(pieces)`` for a built-in 1D predicate, bool (m,), else None."""
    kind = type(pred)
    if kind is TrueUP1D:
        return lambda pieces: np.ones(len(pieces), bool)
    if kind is FalseUP1D:
        return lambda pieces: np.zeros(len(pieces), bool)
    if kind is NotUP1D:
        inner = _pred1_form(pred.predicate)
        return None if inner is None else (lambda pieces: ~inner(pieces))
    if kind is pyHigherLengthUP1D:
        return lambda pieces: pieces.lengths() > pred._l
    if kind is pyHigherNumberOfTurnsUP1D and type(pred.func) is Curvature2DAngleF0D:
        return lambda pieces: _turns(pieces, pred._a) > pred._n
    return None


def _split_points(pieces, values_of, holds):
    """Per piece, the interior point where the function is smallest (the first of equals)
    among those where the 0D predicate holds; -1 where there is none."""
    best = np.full(len(pieces), -1, np.int64)
    piece, k = pieces.interior()
    if not len(k):
        return best
    curv = pieces.curvatures(k)
    keep = np.asarray(holds(pieces, piece, k, curv), bool)
    piece, k = piece[keep], k[keep]
    if not len(k):
        return best
    values = np.asarray(values_of(curv[keep]), float)
    # np.argmin per piece: the smallest value, the first of equals (and a NaN before all)
    order = np.lexsort((k, values, ~np.isnan(values), piece))
    piece, k = piece[order], k[order]
    first = np.ones(len(k), bool)
    first[1:] = piece[1:] != piece[:-1]
    best[piece[first]] = k[first]
    return best


# --- the operator ---------------------------------------------------------------------------


def _piece_chain(top, vm, a, b, t, x):
    """The chain of one piece of ``top``, its point sequence (and arc lengths) made already."""
    out = Chain(Id(top.id))
    out._vm = vm
    out._nature = top._nature
    out._edges = list(top._edges)
    out._a, out._b, out._t = a.tolist(), b.tolist(), t.tolist()
    seq = _PointSequence(vm, a.copy(), b.copy(), t.copy())
    seq._abscissa = x.copy()
    out._keep_sequence(seq)
    return out


def recursive_split_arrays(chains, func, pred0, pred1, sampling, max_depth):
    """The pieces of ``Operators.recursive_split``, level by level over arrays.

    Parameters
    ----------
    chains : list of Chain
    func, pred0, pred1, sampling
        As ``Operators.recursive_split`` takes them (``pred0`` None without a 0D predicate).
    max_depth : int
        Pieces deeper than this are kept as they are.

    Returns
    -------
    list of Chain or None
        The pieces in the order the recursion makes them (a chain that is not split is kept
        as it is); None when the function or a predicate is not one this module can evaluate
        over arrays (the caller then takes the general path).
    """
    values_of, holds, splits = _function_form(func), _pred0_form(pred0), _pred1_form(pred1)
    if values_of is None or holds is None or splits is None:
        return None
    if not chains:
        return []
    if any(type(c) is not Chain or c._vm is None for c in chains):
        return None
    vm = chains[0]._vm
    if any(c._vm is not vm for c in chains):
        return None
    seqs = [c._sequence() for c in chains]
    level = _Pieces(vm, np.concatenate([q.a for q in seqs]), np.concatenate([q.b for q in seqs]),
                    np.concatenate([q.t for q in seqs]), [len(q) for q in seqs])  # fmt: skip
    top = np.arange(len(chains))
    keys = [(i,) for i in range(len(chains))]
    leaves = []  # (key, chain)

    def keep(which, depth):
        if depth == 0:
            leaves.extend((keys[i], chains[top[i]]) for i in which.tolist())
            return
        a, b, t, x = level.a, level.b, level.t, level.abscissa()
        for i in which.tolist():
            lo, hi = int(level.starts[i]), int(level.ends[i])
            piece = _piece_chain(chains[top[i]], vm, a[lo:hi], b[lo:hi], t[lo:hi], x[lo:hi])
            leaves.append((keys[i], piece))

    for depth in range(max_depth + 2):
        if not len(level):
            break
        if depth > max_depth:
            keep(np.arange(len(level)), depth)
            break
        go = np.asarray(splits(level), bool)
        go &= level.counts >= 2  # fewer points have no interior point, whatever the sampling
        keep(np.flatnonzero(~go), depth)
        which = np.flatnonzero(go)
        sampled = sample_pieces(level.take(which), sampling)
        best = _split_points(sampled, values_of, holds)
        keep(which[best < 0], depth)
        cut = np.flatnonzero(best >= 0)
        if not len(cut):
            break
        # the two halves of each cut piece share the point it is cut at
        lo, at, hi = sampled.starts[cut], best[cut], sampled.ends[cut]
        starts = np.stack([lo, at], axis=1).ravel()
        counts = np.stack([at - lo + 1, hi - at], axis=1).ravel()
        run, place = _runs(counts)
        rows = starts[run] + place
        parents = which[cut].tolist()
        keys = [keys[i] + (half,) for i in parents for half in (0, 1)]
        top = np.repeat(top[which[cut]], 2)
        level = _Pieces(vm, sampled.a[rows], sampled.b[rows], sampled.t[rows], counts)
    leaves.sort(key=lambda leaf: leaf[0])
    return [c for _, c in leaves]
