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

from linework.freestyle.functions import Curvature2DAngleF0D, pyInverseCurvature2DAngleF0D
from linework.freestyle.predicates import (
    FalseUP0D,
    TrueUP0D,
    pyHigherCurvature2DAngleUP0D,
    pyParameterUP0D,
    pyParameterUP0DGoodOne,
)
from linework.style.curve import Chain, _PointSequence
from linework.style.elements import Id
from linework.style.pieces import Pieces, chain_pieces, predicate_1d_form, runs, sample_pieces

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


def _piece_chain(top, vm, a, b, t, x=None):
    """The chain of one piece of ``top``, its point sequence (and arc lengths, when given)
    made already."""
    out = Chain(Id(top.id))
    out._vm = vm
    out._nature = top._nature
    out._edges = list(top._edges)
    out._a, out._b, out._t = a.tolist(), b.tolist(), t.tolist()
    seq = _PointSequence(vm, a.copy(), b.copy(), t.copy())
    if x is not None:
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
    values_of, holds, splits = _function_form(func), _pred0_form(pred0), predicate_1d_form(pred1)
    if values_of is None or holds is None or splits is None:
        return None
    if not chains:
        return []
    level = chain_pieces(chains)
    if level is None:
        return None
    vm = level.vm
    seqs = [c._sequence() for c in chains]
    top = np.arange(len(chains))
    keys = [(i,) for i in range(len(chains))]
    leaves = []  # (key, chain)

    def keep(which, depth):
        a, b, t, x = level.a, level.b, level.t, level.abscissa()
        if depth == 0:
            for i, seq in ((i, seqs[i]) for i in which.tolist()):
                if seq._abscissa is None and len(seq):  # measured here already: keep it
                    seq._abscissa = x[level.starts[i] : level.ends[i]].copy()
                leaves.append((keys[i], chains[i]))
            return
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
        run, place = runs(counts)
        rows = starts[run] + place
        parents = which[cut].tolist()
        keys = [keys[i] + (half,) for i in parents for half in (0, 1)]
        top = np.repeat(top[which[cut]], 2)
        level = Pieces(vm, sampled.a[rows], sampled.b[rows], sampled.t[rows], counts)
    leaves.sort(key=lambda leaf: leaf[0])
    return [c for _, c in leaves]


# --- sequential_split ---------------------------------------------------------------------


def _pointwise_holds(pred):
    """``holds(geom, k)`` of a built-in 0D predicate whose value at a point depends on that
    point alone (so that it can be asked about many curves' points at once), else None."""
    from linework.freestyle.functions import pyCurvilinearLengthF0D
    from linework.freestyle.predicates import pyUEqualsUP0D, pyVertexNatureUP0D

    kind = type(pred)
    if kind in (TrueUP0D, FalseUP0D, pyVertexNatureUP0D):
        return pred._holds
    if kind is pyUEqualsUP0D and type(pred._func) is pyCurvilinearLengthF0D:
        return pred._holds
    return None


def sequential_split_arrays(chains, preds, sampling):
    """The pieces of ``Operators.sequential_split`` for all chains at once.

    Parameters
    ----------
    chains : list of Chain
    preds : list of one or two UnaryPredicate0D
        The cutting predicate, or the starting and stopping ones.
    sampling : float

    Returns
    -------
    list of Chain or None
        The pieces in order (a chain of fewer than two points kept as it is); None when a
        predicate is not one whose values over many curves at once this module knows.
    """
    from linework.freestyle.functions import _Geom

    holds = [_pointwise_holds(p) for p in preds]
    if not 1 <= len(holds) <= 2 or any(h is None for h in holds):
        return None
    if not chains:
        return []
    level = chain_pieces(chains)
    if level is None:
        return None
    vm = level.vm
    which = np.flatnonzero(level.counts >= 2)  # fewer points: kept as they are
    pieces = sample_pieces(level.take(which), sampling)
    n = len(pieces.a)
    run, _ = runs(pieces.counts)
    first = np.zeros(n, bool)
    first[pieces.starts] = True
    last = np.zeros(n, bool)
    last[pieces.ends - 1] = True
    geom = _Geom(_PointSequence(vm, pieces.a, pieces.b, pieces.t))
    every = np.arange(n, dtype=np.int64)
    inner = ~first & ~last
    if len(holds) == 1:
        # cut at the inner points where it holds: pieces between consecutive cuts
        cuts = np.flatnonzero(first | last | (inner & np.asarray(holds[0](geom, every), bool)))
        same = run[cuts[:-1]] == run[cuts[1:]]
        lo, hi = cuts[:-1][same], cuts[1:][same]
    else:
        # a piece starts at the first point and where the start holds inside, and ends at
        # the first point after its start where the stop holds (else at the last point)
        lo = np.flatnonzero(first | (inner & np.asarray(holds[0](geom, every), bool)))
        stops = np.flatnonzero(~first & np.asarray(holds[1](geom, every), bool))
        j = np.searchsorted(stops, lo, side="right")
        at = stops[np.minimum(j, len(stops) - 1)] if len(stops) else lo
        found = (j < len(stops)) & (run[at] == run[lo])
        hi = np.where(found, at, pieces.ends[run[lo]] - 1)
    owner = run[lo]  # index into ``which``
    per_chain = [[c] for c in chains]
    for i in which.tolist():
        per_chain[i] = []
    a, b, t = pieces.a, pieces.b, pieces.t
    for r, s, e in zip(which[owner].tolist(), lo.tolist(), (hi + 1).tolist(), strict=True):
        per_chain[r].append(_piece_chain(chains[r], vm, a[s:e], b[s:e], t[s:e]))
    return [c for cs in per_chain for c in cs]
