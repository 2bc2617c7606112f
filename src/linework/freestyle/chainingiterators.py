"""``freestyle.chainingiterators``: how chains pick the next ViewEdge at each ViewVertex."""

from __future__ import annotations

from linework.freestyle.types import (
    AdjacencyIterator,
    ChainingIterator,
    Nature,
    TVertex,
)

# natures in the order ChainSilhouetteIterator gives them precedence
NATURES = (
    Nature.SILHOUETTE,
    Nature.BORDER,
    Nature.CREASE,
    Nature.MATERIAL_BOUNDARY,
    Nature.EDGE_MARK,
    Nature.SUGGESTIVE_CONTOUR,
    Nature.VALLEY,
    Nature.RIDGE,
)


class ChainSilhouetteIterator(ChainingIterator):
    """Chains ViewEdges of one nature: through a TVertex, the edge that continues the line
    (its mate); elsewhere, the only other edge that shares the current edge's first nature
    (in the order silhouette, border, crease, material boundary, edge mark, suggestive
    contour, valley, ridge) — and it stops where there is none or more than one.

    Parameters
    ----------
    restrict_to_selection : bool
    begin : ViewEdge or None
    orientation : bool
    """

    def __init__(self, restrict_to_selection=True, begin=None, orientation=True):
        if isinstance(restrict_to_selection, ChainingIterator):
            super().__init__(restrict_to_selection)
        else:
            super().__init__(restrict_to_selection, True, begin, orientation)

    def traverse(self, it):
        current = self.current_edge
        vertex = self._vertex
        if isinstance(vertex, TVertex):
            mate = vertex.get_mate(current)
            if mate is None:
                return None
            allowed = {e._i for e in _candidates(it)}
            return mate if mate._i in allowed else None
        nature = current.nature
        for bit in NATURES:
            if nature & bit:
                found = [e for e in _candidates(it) if e != current and (e.nature & bit)]
                return found[0] if len(found) == 1 else None
        return None


def _candidates(it):
    """The edges an AdjacencyIterator offers, from its first position."""
    out = []
    for k in range(it._n):
        it._k = k
        out.append(it.object)
    it._k = 0
    return out


class ChainPredicateIterator(ChainingIterator):
    """Chains to the first candidate edge that satisfies a unary and a binary predicate.

    Parameters
    ----------
    upred : UnaryPredicate1D
        Must hold for the next edge.
    bpred : BinaryPredicate1D
        Must hold for (current edge, next edge).
    restrict_to_selection, restrict_to_unvisited : bool
    begin : ViewEdge or None
    orientation : bool
    """

    def __init__(self, upred=None, bpred=None, restrict_to_selection=True,
                 restrict_to_unvisited=True, begin=None, orientation=True):  # fmt: skip
        if isinstance(upred, ChainPredicateIterator):
            other = upred
            super().__init__(other)
            self._upred, self._bpred = other._upred, other._bpred
            return
        super().__init__(restrict_to_selection, restrict_to_unvisited, begin, orientation)
        self._upred = upred
        self._bpred = bpred

    def traverse(self, it):
        current = self.current_edge
        for e in _candidates(it):
            if e == current and not self._restrict_to_unvisited:
                continue
            if self._upred is not None and not self._upred(e):
                continue
            if self._bpred is not None and not self._bpred(current, e):
                continue
            return e
        return None


__all__ = [
    "AdjacencyIterator",
    "ChainPredicateIterator",
    "ChainSilhouetteIterator",
    "ChainingIterator",
    "NATURES",
    "Nature",
    "TVertex",
]
