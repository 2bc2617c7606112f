"""``Operators.sequential_split`` over arrays: every chain's points at once.

Chain by chain the operator is a dozen small numpy calls (resampling, arc lengths, the
predicates); here all chains go through the same few calls over their concatenated points, for
the built-in 0D predicates whose value at a point depends on that point alone (or on it and
its neighbours on its own curve: pyBackTVertexUP0D's quantitative invisibility).

Nothing is approximated: each chain is still resampled from its own start, with the same
floating-point operations in the same order as the general path, so the pieces come out the
same to the last bit, in the same order.
"""

from __future__ import annotations

import numpy as np

from linework.freestyle.predicates import FalseUP0D, TrueUP0D
from linework.style.curve import Chain, _PointSequence
from linework.style.elements import Id
from linework.style.pieces import chain_pieces, runs, sample_pieces


def _piece_chain(top, vm, a, b, t, x=None):
    """The chain of one piece of ``top``, its point sequence (and arc lengths, when given)
    made already."""
    out = Chain._bare(vm, Id(top.id))
    out._nature = top._nature
    out._edges = list(top._edges)
    out._a, out._b, out._t = a.tolist(), b.tolist(), t.tolist()
    seq = _PointSequence(vm, a.copy(), b.copy(), t.copy())
    if x is not None:
        seq._abscissa = x.copy()
    out._keep_sequence(seq)
    return out



def _pointwise_holds(pred):
    """``holds(geom, k, pieces)`` of a built-in 0D predicate whose value at a point depends on
    that point alone, or on it and its neighbours on its own curve (so that it can be asked
    about many curves' points at once), else None."""
    from linework.freestyle.functions import QuantitativeInvisibilityF0D, pyCurvilinearLengthF0D
    from linework.freestyle.predicates import (
        pyBackTVertexUP0D,
        pyUEqualsUP0D,
        pyVertexNatureUP0D,
    )

    kind = type(pred)
    if kind in (TrueUP0D, FalseUP0D, pyVertexNatureUP0D) or (
        kind is pyUEqualsUP0D and type(pred._func) is pyCurvilinearLengthF0D
    ):
        return lambda geom, k, pieces: pred._holds(geom, k)
    if kind is pyBackTVertexUP0D and type(pred._getQI) is QuantitativeInvisibilityF0D:
        return _back_tvertex_holds
    return None


def _back_tvertex_holds(geom, k, pieces):
    """pyBackTVertexUP0D at points ``k`` of many curves: a TVertex where the quantitative
    invisibility (the ViewEdge of the FEdge before the point, after it at a curve's start)
    is not 0 -- what ``_holds`` finds on each curve alone."""
    from linework.viewmap import nature as N

    out = (geom.natures(k) & N.T_VERTEX) != 0
    if out.any():
        out[out] = _qi_on_pieces(geom, pieces, k[out]) != 0
    return out


def _qi_on_pieces(geom, pieces, k):
    """QuantitativeInvisibilityF0D at points ``k`` of ``pieces`` (each of two points or more),
    the FEdges taken on each point's own curve as :meth:`_Geom.fedges_at` takes them."""
    run, place = runs(pieces.counts)
    r, i = run[k], place[k]
    n = pieces.counts[r]
    fe1 = geom.segment_fedges(np.where(i == 0, k, k - 1))
    interior = (i > 0) & (i < n - 1)
    fe2 = np.full(len(k), -1, np.int64)
    if interior.any():
        fe2[interior] = geom.segment_fedges(k[interior])
    borrow = (fe1 < 0) & (fe2 >= 0)
    fe1[borrow] = fe2[borrow]
    vm = geom.vm
    ve1 = np.where(fe1 >= 0, vm.fe_viewedge[np.maximum(fe1, 0)], -1)
    return np.where(ve1 >= 0, vm.ve_qi[np.maximum(ve1, 0)], 0).astype(np.int64)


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
        cut = inner & np.asarray(holds[0](geom, every, pieces), bool)
        cuts = np.flatnonzero(first | last | cut)
        same = run[cuts[:-1]] == run[cuts[1:]]
        lo, hi = cuts[:-1][same], cuts[1:][same]
    else:
        # a piece starts at the first point and where the start holds inside, and ends at
        # the first point after its start where the stop holds (else at the last point)
        lo = np.flatnonzero(first | (inner & np.asarray(holds[0](geom, every, pieces), bool)))
        # as Freestyle walks, a piece holds at least the point after its start: the stop is
        # asked from the second point after it (and never at a chain's first two points)
        early = first.copy()
        early[pieces.starts + 1] = True
        stops = np.flatnonzero(~early & np.asarray(holds[1](geom, every, pieces), bool))
        j = np.searchsorted(stops, lo + 1, side="right")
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
