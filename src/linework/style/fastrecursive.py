"""``Operators.recursive_split`` over arrays: the split tree grown level by level.

Chain by chain the operator samples a chain, evaluates the function at its inner points, cuts
it and asks the stopping predicate about both halves, for every node of the split tree, each
step a few small numpy calls. Here every chain of one level of the tree (all chains of depth
0, then all halves of depth 1, ...) goes through the same few calls over their concatenated
points, for the built-in functions and predicates whose values over many curves at once this
module knows; the tree is walked depth first at the end, so the pieces come out in the
chain-by-chain order (a chain's first half's pieces before its second's).

Nothing is approximated: each chain is sampled from its own start, its arc lengths restart at
its first point (:mod:`linework.style.pieces`), and the values are computed by the same
floating-point operations, so the cuts and the pieces are the same to the last bit.
"""

from __future__ import annotations

import numpy as np

from linework.style.curve import Chain, _PointSequence
from linework.style.elements import Id
from linework.style.pieces import Pieces, curve_points, predicate_1d_form, runs, sample_pieces

# --- built-in 0D functions and predicates at the inner points of many pieces ----------------
#
# The cut is sought from each piece's third point to its last but one, so a value that
# depends on the point and its two neighbours only is the same computed over the
# concatenated points of all pieces as over the piece alone.


def _inner_values(func):
    """``values(pieces, geom, k, piece)`` of a built-in 0D function whose value at a point
    needs no more than the point and its two neighbours, float (len(k),); else None."""
    from linework.freestyle import functions as F

    local = (F.Curvature2DAngleF0D, F.pyInverseCurvature2DAngleF0D, F.GetProjectedXF0D,
             F.GetProjectedYF0D, F.GetProjectedZF0D, F.pyCurvilinearLengthF0D)  # fmt: skip
    if type(func) not in local:
        return None
    return lambda pieces, geom, k, piece: np.asarray(func._values(geom, k), float)


def _parameter(pieces, k, piece):
    """The parameter u of points ``k`` of ``pieces`` (``piece``: the piece of each), as
    ``predicates._parameter`` gives it on each piece alone (0 on a piece of length 0)."""
    x = pieces.abscissa()
    total = x[pieces.ends - 1][piece]
    return np.divide(x[k], total, out=np.zeros(len(k)), where=total != 0)


def _inner_holds(pred):
    """``holds(pieces, geom, k, piece)`` of a built-in 0D predicate (all True for None) at
    inner points of pieces, bool (len(k),); else None."""
    from linework.freestyle import predicates as P
    from linework.freestyle.functions import Curvature2DAngleF0D, pyCurvilinearLengthF0D

    kind = type(pred)
    if pred is None:
        return lambda pieces, geom, k, piece: np.ones(len(k), bool)
    pointwise = kind in (P.TrueUP0D, P.FalseUP0D, P.pyVertexNatureUP0D) or (
        kind is P.pyUEqualsUP0D and type(pred._func) is pyCurvilinearLengthF0D
    )
    if pointwise or (kind is P.pyHigherCurvature2DAngleUP0D
                     and type(pred.func) is Curvature2DAngleF0D):  # fmt: skip
        return lambda pieces, geom, k, piece: np.asarray(pred._holds(geom, k), bool)
    if kind is P.pyParameterUP0DGoodOne:

        def good_one(pieces, geom, k, piece):
            u = _parameter(pieces, k, piece)
            return (pred._m <= u) & (u <= pred._M)

        return good_one
    if kind is P.pyParameterUP0D and type(pred._func) is Curvature2DAngleF0D:

        def parameter(pieces, geom, k, piece):
            u = _parameter(pieces, k, piece)
            inside = (pred._m <= u) & (u <= pred._M)
            out = np.zeros(len(k), bool)
            if inside.any():
                out[inside] = np.asarray(pred._func._values(geom, k[inside]), float) > 0.1
            return out

        return parameter
    return None


def _first_minima(values, piece):
    """For each piece among ``piece`` (nondecreasing), the index into ``values`` of its
    smallest value, the first of equal ones, as ``np.argmin`` picks it (a NaN, the first
    one, wins).

    Returns
    -------
    pieces, at : ndarrays of shape (p,)
        The pieces that have values, and where each one's minimum is.
    """
    if not len(values):
        return piece, piece
    nan = np.isnan(values)
    key = np.where(nan, -np.inf, values)
    order = np.lexsort((~nan, key, piece))  # stable: equal values keep their order
    sorted_piece = piece[order]
    head = np.r_[True, sorted_piece[1:] != sorted_piece[:-1]]
    return sorted_piece[head], order[head]


# --- the split tree ------------------------------------------------------------------------


def _one_view_map(chains):
    """The view map of ``chains``, or None unless they are all plain Chains of one."""
    vm = chains[0]._vm
    if vm is None or any(type(c) is not Chain or c._vm is not vm for c in chains):
        return None
    return vm


def _top_pieces(vm, chains):
    """The points of ``chains`` as :class:`Pieces` (their arc lengths where all have them)."""
    a, b, t, counts = curve_points(chains)
    x = None
    if all(c._has_sequence() for c in chains):
        seqs = [c._sequence() for c in chains]
        if all(q._abscissa is not None for q in seqs):
            x = np.concatenate([q._abscissa for q in seqs])
    return Pieces(vm, a, b, t, counts, x)


def _halves(whole, samples, piece, best):
    """The two halves of pieces ``piece`` of ``whole`` cut at rows ``best`` of their
    samples (``samples``: ``whole`` sampled, piece for piece), as ``operators._halves_at``
    makes them.

    Returns
    -------
    cut : ndarray of shape (p,)
        Whether each piece has a vertex after its cut (else it is not cut).
    halves : Pieces
        First and second halves of each cut piece, interleaved: 2 * cut.sum() pieces.
    """
    x = whole.abscissa()
    at_cut = np.full(len(whole), np.nan)
    at_cut[piece] = samples.abscissa()[best]
    # the first vertex at or beyond the cut: np.searchsorted(abscissa, cut, "left") on each
    # piece's nondecreasing arc lengths counts its vertices before the cut
    row_piece, _ = runs(whole.counts)
    before = np.bincount(row_piece[x < at_cut[row_piece]], minlength=len(whole))[piece]
    after = np.maximum(before, 1)
    cut = after < whole.counts[piece]
    piece, best, after = piece[cut], best[cut], after[cut]
    n = whole.counts[piece]
    counts = np.stack([after + 1, n - after + 1], axis=1).ravel()
    half, place = runs(counts)
    second = (half % 2).astype(bool)
    half //= 2
    start, after, best = whole.starts[piece][half], after[half], best[half] + len(whole.a)
    # the first half: the vertices before the cut, then the cut point; the second: the cut
    # point, then the vertices at and after it (rows of whole, then of samples)
    rows = np.where(second, np.where(place == 0, best, start + after + place - 1),
                    np.where(place < after, start + place, best))  # fmt: skip
    a, b, t = (np.concatenate([getattr(whole, k), getattr(samples, k)])[rows] for k in "abt")
    return cut, Pieces(whole.vm, a, b, t, counts)


def _half_chain(parent, pieces, j):
    """Piece ``j`` of ``pieces`` as a Chain of ``parent``'s id, nature and ViewEdges (as
    ``operators._sub_chain`` makes it), its point sequence made already."""
    lo, hi = int(pieces.starts[j]), int(pieces.ends[j])
    a, b, t = pieces.a[lo:hi].copy(), pieces.b[lo:hi].copy(), pieces.t[lo:hi].copy()
    out = Chain(Id(parent.id))
    out._vm = pieces.vm
    out._nature = parent._nature
    out._edges = list(parent._edges)
    out._a, out._b, out._t = a.tolist(), b.tolist(), t.tolist()
    seq = _PointSequence(pieces.vm, a, b, t)
    if pieces._abscissa is not None:
        seq._abscissa = pieces._abscissa[lo:hi].copy()
    out._keep_sequence(seq)
    return out


def recursive_split_arrays(chains, func, pred0, pred1, sampling, max_depth):
    """The pieces of ``Operators.recursive_split`` for all chains at once.

    Parameters
    ----------
    chains : list of Chain
    func : UnaryFunction0D
        Cuts go where it is smallest.
    pred0 : UnaryPredicate0D or None
        Where cuts may go (anywhere when None).
    pred1 : UnaryPredicate1D
        Holds for a chain that is to be kept whole.
    sampling : float
    max_depth : int
        Pieces deeper than this are kept as they are.

    Returns
    -------
    list of Chain or None
        The pieces in order; None when a function or predicate is not one whose values over
        many curves at once this module knows, or the chains are not plain Chains of one
        view map.
    """
    from linework.freestyle.functions import _Geom

    stops, values, holds = predicate_1d_form(pred1), _inner_values(func), _inner_holds(pred0)
    if stops is None or values is None or holds is None:
        return None
    if not chains:
        return []
    vm = _one_view_map(chains)
    if vm is None:
        return None
    top = _top_pieces(vm, chains)
    node_chain = list(chains)  # the chain of each node of the tree; the first are the chains
    children = {}  # node -> (first half's node, second half's node)
    level = np.flatnonzero(~np.asarray(stops(top), bool))  # nodes to split at this depth
    whole = top.take(level)
    depth = 0
    while len(level) and depth <= max_depth:
        # (the stopping predicate fails for each of them) kept as they are: fewer than two
        # points, two without sampling, no longer than the sampling step
        n = whole.counts
        go = n >= (2 if sampling > 0 else 3)
        go[go] = ~(whole.lengths()[go] <= sampling)
        take = np.flatnonzero(go)
        level, whole = level[take], whole.take(take)
        if not len(level):
            break
        samples = sample_pieces(whole, sampling)
        # where a cut may go: from each piece's third point to its last but one
        piece, place = runs(np.maximum(samples.counts - 3, 0))
        k = samples.starts[piece] + 2 + place
        geom = _Geom(_PointSequence(vm, samples.a, samples.b, samples.t))
        ok = np.asarray(holds(samples, geom, k, piece), bool)
        k, piece = k[ok], piece[ok]
        piece, at = _first_minima(values(samples, geom, k, piece), piece)
        cut, halves = _halves(whole, samples, piece, k[at])
        piece = piece[cut]
        # a chain is cut only where the stopping predicate fails for both halves
        stop = np.asarray(stops(halves), bool).reshape(-1, 2).any(axis=1)
        go = np.flatnonzero(~stop)
        next_level = []
        for j, node in zip(go.tolist(), level[piece[go]].tolist(), strict=True):
            parent = node_chain[node]
            children[node] = (len(node_chain), len(node_chain) + 1)
            next_level += children[node]
            node_chain += [_half_chain(parent, halves, h) for h in (2 * j, 2 * j + 1)]
        level = np.array(next_level, np.int64)
        whole = halves.take(np.stack([2 * go, 2 * go + 1], axis=1).ravel())
        depth += 1
    # depth first: each chain's pieces in order, a first half's before the second's
    out = []
    for root in range(len(chains)):
        todo = [root]
        while todo:
            node = todo.pop()
            if node in children:
                todo += children[node][::-1]
            else:
                out.append(node_chain[node])
    return out
