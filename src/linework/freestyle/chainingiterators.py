"""``freestyle.chainingiterators``: how chains pick the next ViewEdge at each ViewVertex.

A chaining iterator's ``traverse`` is given the candidate edges around the vertex the chain
has reached (an :class:`AdjacencyIterator`, already filtered by selection and visits) and
returns the edge to continue with, or None to end the chain there.

Two families live here. The built-ins, :class:`ChainSilhouetteIterator` and
:class:`ChainPredicateIterator`, follow Blender's C++ rules. The ``py…`` iterators follow
the behaviour Blender documents for its Python ones: natural chaining with priorities
between natures, sketchy chaining that runs over the same edges several times, and
chaining that bridges short hidden gaps.
"""

from __future__ import annotations

import math

import numpy as np

from linework.errors import StyleError
from linework.freestyle.types import (
    AdjacencyIterator,
    ChainingIterator,
    Nature,
    TVertex,
)
from linework.style import context as _context_module
from linework.style.elements import ViewEdge

try:  # another part of the API may still be on its way: see __getattr__ below
    from linework.freestyle.predicates import ExternalContourUP1D  # noqa: F401 - re-exported
except ImportError:  # pragma: no cover - only while predicates.py lacks it
    pass

# natures in the order the silhouette iterators give them precedence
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


def __getattr__(name):
    # re-exported lazily so that this module imports even before predicates.py defines it
    if name == "ExternalContourUP1D":
        from linework.freestyle import predicates

        if hasattr(predicates, name):
            return predicates.ExternalContourUP1D
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


# --- helpers ---------------------------------------------------------------------------------


def nature_in_preceding(nature, index):
    """Whether ``nature`` has one of the first ``index`` natures of :data:`NATURES`.

    Parameters
    ----------
    nature : Nature or int
    index : int

    Returns
    -------
    bool
    """
    return any(int(nature) & int(bit) for bit in NATURES[: max(int(index), 0)])


def find_matching_vertex(id, it):
    """The first ViewEdge of ``it`` whose id is ``id``, or None.

    The iterator is left on the edge found (at its end when none is), so that
    ``it.is_incoming`` then tells how that edge meets the vertex.

    Parameters
    ----------
    id : Id
    it : AdjacencyIterator

    Returns
    -------
    ViewEdge or None
    """
    return next((ve for ve in it if ve.id == id), None)


def get_chain_length(ve, orientation):
    """2D length of the natural chain through ``ve``, ignoring selection and visits.

    The chain is followed both ways from ``ve`` with the rule of
    :class:`pyChainSilhouetteGenericIterator` and stops where that rule stops or where it
    comes back to ``ve`` (a closed line is counted once).

    Parameters
    ----------
    ve : ViewEdge
    orientation : bool
        True when the chain leaves ``ve`` through its last ViewVertex.

    Returns
    -------
    float
    """
    if ve is None:
        return 0.0
    total = 0.0
    closed = False
    for edge, back_at_start in _natural_walk(ve, orientation):
        if back_at_start:
            closed = True
            break
        total += edge.length_2d
    if not closed:
        for k, (edge, back_at_start) in enumerate(_natural_walk(ve, not orientation)):
            if back_at_start:
                break
            if k:  # ``ve`` itself was counted above
                total += edge.length_2d
    return total


def _natural_walk(ve, orientation):
    """Edges along the natural chain from ``ve`` (included), unrestricted.

    Yields ``(edge, back_at_start)``; the second is True (once, last) when the walk comes
    back to ``ve``. Every edge is given at most once, so the walk always ends.
    """
    vm = ve._vm
    steps = _natural_steps(vm)
    e, o = ve._i, bool(orientation)
    seen = set()
    while e is not None:
        if e in seen:
            if e == ve._i:
                yield ViewEdge(vm, e), True
            return
        seen.add(e)
        yield ViewEdge(vm, e), False
        key = (e, o)
        if key not in steps:
            steps[key] = _natural_step(vm, e, o)
        e, o = steps[key]


def _natural_steps(vm):
    """The memo of :func:`_natural_step` for one view map: (edge, orientation) -> next.

    The unrestricted natural walk depends on the view map alone, and gap filling and chain
    lengths walk the same lines again and again.
    """
    steps = vm.__dict__.get("_natural_steps")
    if steps is None:
        steps = vm.__dict__["_natural_steps"] = {}
    return steps


def _natural_step(vm, e, orientation):
    """(edge, orientation) after ViewEdge ``e`` on the unrestricted natural walk, or
    (None, None) where it stops."""
    it = pyChainSilhouetteGenericIterator(False, False)
    it._held = None  # the walker above watches for the way back to its start itself
    edge = ViewEdge(vm, e)
    it.begin = edge
    it.current_edge = edge
    it.orientation = orientation
    it.increment()
    if it.is_end:
        return None, None
    return it.current_edge._i, bool(it.orientation)


def _candidates(it):
    """The (ViewEdge, is_incoming) pairs that an AdjacencyIterator offers, in order."""
    vm = getattr(it, "_vm", None)
    return [(ViewEdge(vm, e), bool(inc)) for e, inc in getattr(it, "_items", ())]


def _first_nature(edge):
    """(index, bit) of the first nature of :data:`NATURES` that ``edge`` has, else (-1, 0)."""
    nature = int(edge.nature)
    for i, bit in enumerate(NATURES):
        if nature & int(bit):
            return i, int(bit)
    return -1, 0


_AMBIGUOUS = object()  # more than one way on: the natural rules stop there


def _key(ve):
    """A ViewEdge's Id as a tuple: Blender's Python chaining iterators tell edges apart by Id,
    and Ids repeat (:mod:`linework.viewmap.creation`), so an edge with the current edge's Id
    counts as the current edge there."""
    keys = getattr(ve._vm, "ve_id_keys", None)
    return (-1, ve._i) if keys is None else keys[ve._i]


def _by_priority(current, candidates, skip_current):
    """Natural continuation at a non-T vertex, with priorities between natures.

    The candidates sharing the current edge's first nature (in :data:`NATURES` order) are
    looked at in order; one that also carries a nature of higher priority ends the search
    (the line of higher priority takes the vertex); a second match makes it ambiguous.
    ``skip_current`` passes over the candidates with the current edge's Id.

    Returns
    -------
    ViewEdge, None or _AMBIGUOUS
    """
    index, bit = _first_nature(current)
    if not bit:
        return None
    winner = None
    current_key = _key(current)
    for ve, _ in candidates:
        if skip_current and _key(ve) == current_key:
            continue
        nature = int(ve.nature)
        if not nature & bit:
            continue
        if nature != bit and nature_in_preceding(nature, index):
            break
        if winner is not None:
            return _AMBIGUOUS
        winner = ve
    return winner


def _single_of_nature(current, candidates):
    """The one candidate sharing the current edge's first nature, with its orientation.

    Returns
    -------
    (ViewEdge or None, bool)
        None when there is none or more than one; the bool is True when the chain leaves
        that edge through its last ViewVertex.
    """
    _, bit = _first_nature(current)
    found = [(ve, inc) for ve, inc in candidates if int(ve.nature) & bit] if bit else []
    if len(found) != 1:
        return None, False
    ve, incoming = found[0]
    return ve, not incoming


def _mate_among(vertex, current, candidates, by_id=False, leaving_by_last=None):
    """At a TVertex: the candidate that continues the current line, with its orientation.

    ``by_id`` takes the first candidate with the mate's Id (the mate as
    :meth:`TVertex.get_mate` gives it), as Blender's Python iterators find it
    (``find_matching_vertex``): where Ids repeat that may be another edge, even the current
    one. Otherwise, given ``leaving_by_last`` (whether the chain leaves the current edge
    through its last ViewVertex), the mate is the edge on the same SVertex as the end the
    chain arrives by, which differs from ``get_mate`` only for an edge that meets the vertex at
    both ends.
    """
    if by_id or leaving_by_last is None:
        mate = vertex.get_mate(current)
        if mate is None:
            return None, False
        if by_id:
            mate_key = _key(mate)
            for ve, incoming in candidates:
                if _key(ve) == mate_key:
                    return ve, not incoming
            return None, False
        for ve, incoming in candidates:
            if ve == mate:
                return ve, not incoming
        return None, False
    around = vertex._vm.edges_around(vertex._i)
    mine = next((s for e, inc, s in around if e == current._i and inc == leaving_by_last), None)
    for ve, incoming in candidates:
        if (ve._i, incoming) == (current._i, leaving_by_last):
            continue
        if any(e == ve._i and inc == incoming and s == mine for e, inc, s in around):
            return ve, not incoming
    return None, False


def _running_context(it):
    return it._context if it._context is not None else _context_module._current


# --- Blender's built-ins ---------------------------------------------------------------------


class ChainSilhouetteIterator(ChainingIterator):
    """Chains ViewEdges of one nature, each once.

    Through a TVertex the chain takes the edge that continues the line (its mate) when it
    is a candidate. Elsewhere it takes the only candidate that shares the current edge's
    first nature (in the order silhouette, border, crease, material boundary, edge mark,
    suggestive contour, valley, ridge), and stops where there is none or more than one.

    Parameters
    ----------
    restrict_to_selection : bool
        Chain only selected edges.
    begin : ViewEdge or None
    orientation : bool
    """

    def __init__(self, restrict_to_selection=True, begin=None, orientation=True):
        if isinstance(restrict_to_selection, ChainingIterator):
            super().__init__(restrict_to_selection)
        else:
            super().__init__(restrict_to_selection, True, begin, orientation)

    def traverse(self, it):
        vertex = self.next_vertex
        candidates = _candidates(it)
        if isinstance(vertex, TVertex):
            leaving_by_last = self.orientation == self.is_incrementing
            return _mate_among(vertex, self.current_edge, candidates,
                               leaving_by_last=leaving_by_last)[0]  # fmt: skip
        # the current edge is visited, so never among the candidates
        return _single_of_nature(self.current_edge, candidates)[0]

    # Operators chain with this rule over whole arrays (linework.style.fastchain) while
    # neither traverse nor init is overridden
    _fast_rule = ("silhouette", traverse, ChainingIterator.init)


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

    Notes
    -----
    ``ChainPredicateIterator(other)`` copies another one.
    """

    def __init__(self, upred=None, bpred=None, restrict_to_selection=True,
                 restrict_to_unvisited=True, begin=None, orientation=True):  # fmt: skip
        if isinstance(upred, ChainPredicateIterator):
            other = upred
            super().__init__(other)
            self._upred, self._bpred = other._upred, other._bpred
            return
        if upred is None or bpred is None:
            raise StyleError(
                "ChainPredicateIterator needs a unary and a binary 1D predicate: "
                "ChainPredicateIterator(upred, bpred, ...)"
            )
        super().__init__(restrict_to_selection, restrict_to_unvisited, begin, orientation)
        self._upred = upred
        self._bpred = bpred

    def traverse(self, it):
        current = self.current_edge
        table = self._unary_table(getattr(it, "_vm", None))
        for ve, _ in _candidates(it):
            holds = table[ve._i] if table is not None else self._upred(ve)
            if holds and self._bpred(current, ve):
                return ve
        return None

    def _unary_table(self, vm):
        """The unary predicate on every ViewEdge of ``vm``, when it has an array form (its
        answer then depends on the ViewEdge alone); None otherwise. Computed once."""
        if vm is None:
            return None
        cached = self.__dict__.get("_table")
        if cached is not None and cached[0] is vm:
            return cached[1]
        from linework.freestyle.predicates import _array_form

        fast = _array_form(self._upred)
        ctx = _running_context(self)
        table = None
        if fast is not None and ctx is not None and ctx.viewmap is vm:
            table = np.asarray(fast(ctx, np.arange(vm.n_viewedges)), bool).tolist()
        self.__dict__["_table"] = (vm, table)
        return table

    # with a binary predicate that always holds, Operators chain with this rule over arrays
    # (linework.style.fastchain) while neither traverse nor init is overridden
    _fast_rule = ("predicate", traverse, ChainingIterator.init)


# --- natural chaining ------------------------------------------------------------------------


class pyChainSilhouetteIterator(ChainingIterator):
    """Natural chaining: follows lines of the same nature, each edge once.

    Silhouettes take precedence over borders, borders over creases, and so on (the order of
    :data:`NATURES`); through a TVertex the chain continues on the same line.

    Parameters
    ----------
    stayInSelection : bool
        Chain only selected edges.
    """

    def __init__(self, stayInSelection=True):
        super().__init__(stayInSelection, True, None, True)

    def init(self):
        pass

    def traverse(self, it):
        vertex = self.next_vertex
        candidates = _candidates(it)
        if isinstance(vertex, TVertex):
            return _mate_among(vertex, self.current_edge, candidates, by_id=True)[0]
        winner = _by_priority(self.current_edge, candidates, skip_current=False)
        return None if winner is _AMBIGUOUS else winner


class pyChainSilhouetteGenericIterator(ChainingIterator):
    """Natural chaining as :class:`pyChainSilhouetteIterator`, optionally revisiting edges.

    Parameters
    ----------
    stayInSelection : bool
        Chain only selected edges.
    stayInUnvisited : bool
        Never chain an edge twice in one operation. When False, chains may overlap, but a
        chain still ends where it would take an edge it already holds (a closed line is
        gone round once, not forever).
    """

    def __init__(self, stayInSelection=True, stayInUnvisited=True):
        super().__init__(stayInSelection, stayInUnvisited, None, True)
        self._held = set()

    def init(self):
        # a new chain starts on an edge not yet chained; its backward walk keeps what the
        # forward walk took
        ctx = _running_context(self)
        begin = self.begin
        if begin is None or ctx is None or not ctx.visited(begin._i):
            self._held = set()

    def traverse(self, it):
        vertex = self.next_vertex
        current = self.current_edge
        if self._held is not None:
            self._held.add(current._i)
        candidates = _candidates(it)
        if isinstance(vertex, TVertex):
            winner = _mate_among(vertex, current, candidates, by_id=True)[0]
        else:
            # the current edge may be a candidate when visits are allowed: never turn back on it
            winner = _by_priority(current, candidates, skip_current=True)
        if winner is _AMBIGUOUS:
            return None
        if winner is not None and self._held is not None and winner._i in self._held:
            return None
        return winner


class pyNoIdChainSilhouetteIterator(ChainingIterator):
    """Natural chaining that crosses TVertices by shared points rather than edge ids.

    At a TVertex the chain continues on the candidate that meets the vertex at the same
    SVertex as the current edge (the other side of the same line); elsewhere it follows
    the rule of :class:`pyChainSilhouetteIterator`. Each edge is chained once.

    Parameters
    ----------
    stayInSelection : bool
        Chain only selected edges.
    """

    def __init__(self, stayInSelection=True):
        super().__init__(stayInSelection, True, None, True)

    def init(self):
        pass

    def traverse(self, it):
        vertex = self.next_vertex
        current = self.current_edge
        candidates = _candidates(it)
        if isinstance(vertex, TVertex):
            # which SVertex of the TVertex each edge end is attached to
            attached = {(e, bool(inc)): s for e, inc, s in vertex._vm.edges_around(vertex._i)}
            leaving_by_last = self.orientation == self.is_incrementing
            mine = attached.get((current._i, leaving_by_last))
            for ve, incoming in candidates:
                if ve != current and attached.get((ve._i, incoming)) == mine:
                    return ve
            return None
        winner = _by_priority(current, candidates, skip_current=False)
        return None if winner is _AMBIGUOUS else winner


class pyExternalContourChainingIterator(ChainingIterator):
    """Chains along the external contour, crossing unselected edges to reach more of it.

    At each vertex the chain prefers a selected external-contour edge; failing that, an edge
    whose far end leads on to one. Edges outside the selection may be chained; each edge is
    chained once.
    """

    def __init__(self):
        super().__init__(False, True, None, True)
        from linework.freestyle.predicates import ExternalContourUP1D as external

        self.ExternalContour = external()
        self._nEdges = 0

    def init(self):
        self._nEdges = 0

    def checkViewEdge(self, ve, orientation):
        """Whether a selected, unvisited external-contour edge meets the far end of ``ve``.

        Parameters
        ----------
        ve : ViewEdge
        orientation : bool
            True when the chain would leave ``ve`` through its last ViewVertex.

        Returns
        -------
        bool
        """
        vertex = ve.last_viewvertex if orientation else ve.first_viewvertex
        it = AdjacencyIterator(vertex, True, True, _context=_running_context(self))
        return any(e != ve and self.ExternalContour(e) for e, _ in _candidates(it))

    def traverse(self, it):
        self._nEdges += 1
        ctx = _running_context(self)
        candidates = _candidates(it)
        winner = None
        for ve, _ in candidates:  # the last suitable candidate wins, as in Blender
            if (ctx is None or ctx.in_selection(ve._i)) and self.ExternalContour(ve):
                winner = ve
        if winner is None:
            for ve, incoming in candidates:
                if self.checkViewEdge(ve, not incoming):
                    winner = ve
        return winner


# --- sketchy chaining ------------------------------------------------------------------------


class _Rounds:
    """Counts how often each edge has been chained in the running chaining operation.

    Blender counts with the edges' chaining time stamps; here the counts are kept by the
    iterator and trusted only for edges the running operation has visited, so they reset by
    themselves between operations.
    """

    def _setup_rounds(self, n_rounds, rounds):
        n = int(rounds if rounds is not None else n_rounds)
        if n < 1:
            raise StyleError(f"{type(self).__name__}: the number of rounds must be ≥ 1, not {n}")
        self._nRounds = n
        self._counts = {}

    def _chained(self, ve):
        """How often ``ve`` was chained in this operation."""
        ctx = _running_context(self)
        if ctx is not None and not ctx.visited(ve._i):
            return 0
        return self._counts.get(ve._i, 0)

    def _take(self, ve):
        """``ve`` (counted once more), or None once it has been chained ``nRounds`` times."""
        if ve is None:
            return None
        n = self._chained(ve)
        if n >= self._nRounds:
            return None
        self._counts[ve._i] = n + 1
        return ve

    def _start_chain(self):
        # a forward walk starts on an edge not yet chained; the backward walk of the same
        # chain starts on it again without chaining it again
        begin = self.begin
        ctx = _running_context(self)
        if begin is not None and (ctx is None or not ctx.visited(begin._i)):
            self._counts[begin._i] = 1


class pySketchyChainSilhouetteIterator(_Rounds, ChainingIterator):
    """Natural chaining that runs over the same edges several times, for sketchy strokes.

    It follows lines as :class:`pyChainSilhouetteIterator` does, but where a line ends (or
    the way on is ambiguous) the chain turns back along the edge it is on, so the line is
    drawn again; it stops once the next edge has been chained ``nRounds`` times.

    Parameters
    ----------
    nRounds : int
        How many times each ViewEdge is chained (≥ 1).
    stayInSelection : bool
        Chain only selected edges.
    rounds : int, optional
        The same as ``nRounds``, by keyword.
    """

    def __init__(self, nRounds=3, stayInSelection=True, *, rounds=None):
        super().__init__(stayInSelection, False, None, True)
        self._setup_rounds(nRounds, rounds)

    def init(self):
        self._start_chain()

    def make_sketchy(self, ve):
        """``ve`` (the current edge when None), or None once chained ``nRounds`` times.

        Parameters
        ----------
        ve : ViewEdge or None

        Returns
        -------
        ViewEdge or None
        """
        return self._take(self.current_edge if ve is None else ve)

    def traverse(self, it):
        vertex = self.next_vertex
        candidates = _candidates(it)
        if isinstance(vertex, TVertex):
            mate = _mate_among(vertex, self.current_edge, candidates, by_id=True)[0]
            return self.make_sketchy(mate)
        winner = _by_priority(self.current_edge, candidates, skip_current=True)
        return self.make_sketchy(None if winner is _AMBIGUOUS else winner)


class pySketchyChainingIterator(_Rounds, ChainingIterator):
    """Sketchy chaining regardless of natures: any other edge at the vertex continues it.

    The last candidate other than the current edge is taken; where there is none the chain
    turns back along the current edge. It stops once the next edge has been chained
    ``nRounds`` times, so every ViewEdge gives several overlapping strokes. As in Blender,
    edges are told apart by Id, so a candidate with the current edge's Id is passed over.

    Parameters
    ----------
    nRounds : int
        How many times each ViewEdge is chained (≥ 1).
    stayInSelection : bool
        Chain only selected edges.
    rounds : int, optional
        The same as ``nRounds``, by keyword.
    """

    def __init__(self, nRounds=3, stayInSelection=True, *, rounds=None):
        super().__init__(stayInSelection, False, None, True)
        self._setup_rounds(nRounds, rounds)
        self.t = False

    def init(self):
        self._start_chain()

    def traverse(self, it):
        current = self.current_edge
        current_key = _key(current)
        candidates = _candidates(it)
        if not any(_key(ve) == current_key for ve, _ in candidates):
            return None  # the chain left the selection: nothing to turn back on
        winner = None
        for ve, _ in candidates:
            if _key(ve) != current_key:  # an edge with the current edge's Id counts as it
                winner = ve
        return self._take(current if winner is None else winner)


# --- chaining across small occlusions --------------------------------------------------------


class _FillGaps(ChainingIterator):
    """Natural chaining that may cross a run of hidden edges when it is short enough.

    Subclasses say which edges are hidden (:meth:`_hidden`) and how long a run may be
    (:meth:`_gap_allowed`).
    """

    def __init__(self):
        super().__init__(False, True, None, True)
        self._length = 0.0

    def init(self):
        # the chain length is measured once per chain, when a gap first needs it
        self._length = 0.0

    def _hidden(self, ve):
        ctx = _running_context(self)
        return ctx is not None and not ctx.in_selection(ve._i)

    def _gap_allowed(self, gap, winner, orientation):
        raise NotImplementedError

    def _longest_gap(self):
        """A length past which no gap is allowed (whatever else ``_gap_allowed`` asks): the
        walk along a hidden run stops there, since the run only grows."""
        return getattr(self, "_absLength", math.inf)

    def _chain_length(self, winner, orientation):
        if self._length == 0.0:
            self._length = get_chain_length(winner, orientation)
        return self._length

    def traverse(self, it):
        vertex = self.next_vertex
        candidates = _candidates(it)
        if isinstance(vertex, TVertex):
            winner, orientation = _mate_among(vertex, self.current_edge, candidates, by_id=True)
        else:
            winner, orientation = _single_of_nature(self.current_edge, candidates)
        if winner is None or not self._hidden(winner):
            return winner
        gap = self._gap(winner, orientation)
        return winner if gap is not None and self._gap_allowed(gap, winner, orientation) else None

    def _walk_lists(self, ctx, vm):
        """The selection and the ViewEdges' lengths as Python lists, made once per chaining
        operation (the time stamp tells them apart; walks read them one edge at a time)."""
        key = (id(ctx), ctx.time_stamp, id(vm))
        cached = self.__dict__.get("_lists")
        if cached is None or cached[0] != key:
            lengths = vm.__dict__.get("_lengths2d_list")
            if lengths is None:
                lengths = vm.__dict__["_lengths2d_list"] = vm.viewedge_lengths2d.tolist()
            cached = self.__dict__["_lists"] = (key, ctx.selected.tolist(), lengths)
        return cached[1], cached[2]

    def _gap(self, winner, orientation):
        """The length of the hidden run that starts with ``winner`` on the natural walk, or
        None once it is longer than :meth:`_longest_gap`."""
        longest = self._longest_gap()
        ctx = _running_context(self)
        if type(self)._hidden is not _FillGaps._hidden or ctx is None:
            gap = 0.0
            for edge, back_at_start in _natural_walk(winner, orientation):
                if back_at_start or not self._hidden(edge):
                    break
                gap += edge.length_2d
                if gap > longest:
                    return None
            return gap
        # the same walk over indices: hidden means outside the selection
        vm = winner._vm
        steps = _natural_steps(vm)
        selected, lengths = self._walk_lists(ctx, vm)
        e, o, seen, gap = winner._i, bool(orientation), set(), 0.0
        while e is not None and e not in seen and not selected[e]:
            seen.add(e)
            gap += lengths[e]
            if gap > longest:
                return None
            key = (e, o)
            if key not in steps:
                steps[key] = _natural_step(vm, e, o)
            e, o = steps[key]
        return gap


class pyFillOcclusionsRelativeChainingIterator(_FillGaps):
    """Natural chaining that bridges unselected stretches shorter than a share of the chain.

    Parameters
    ----------
    percent : float
        The longest gap, as a fraction of the length of the chain through it.
    """

    def __init__(self, percent):
        super().__init__()
        self._percent = float(percent)

    def _gap_allowed(self, gap, winner, orientation):
        return gap <= self._percent * self._chain_length(winner, orientation)


class pyFillOcclusionsAbsoluteChainingIterator(_FillGaps):
    """Natural chaining that bridges unselected stretches up to a length in pixels.

    Parameters
    ----------
    length : float
        The longest gap, in pixels.
    """

    def __init__(self, length):
        super().__init__()
        self._absLength = float(length)

    def _gap_allowed(self, gap, winner, orientation):
        return gap <= self._absLength


class pyFillOcclusionsAbsoluteAndRelativeChainingIterator(_FillGaps):
    """Natural chaining that bridges unselected stretches short both ways.

    Parameters
    ----------
    percent : float
        The longest gap, as a fraction of the length of the chain through it.
    l : float
        The longest gap, in pixels.
    """

    def __init__(self, percent, l):
        super().__init__()
        self._percent = float(percent)
        self._absLength = float(l)

    def _gap_allowed(self, gap, winner, orientation):
        if gap > self._absLength:
            return False
        return gap <= self._percent * self._chain_length(winner, orientation)


class pyFillQi0AbsoluteAndRelativeChainingIterator(_FillGaps):
    """Natural chaining that bridges hidden (QI > 0) stretches short both ways.

    Unlike the other fill iterators, "hidden" means occluded, whatever the selection.

    Parameters
    ----------
    percent : float
        The longest gap, as a fraction of the length of the chain through it.
    l : float
        The longest gap, in pixels.
    """

    def __init__(self, percent, l):
        super().__init__()
        self._percent = float(percent)
        self._absLength = float(l)

    def _hidden(self, ve):
        return ve.qi != 0

    def _gap_allowed(self, gap, winner, orientation):
        if gap > self._absLength:
            return False
        return gap <= self._percent * self._chain_length(winner, orientation)


__all__ = [
    "NATURES",
    "AdjacencyIterator",
    "ChainPredicateIterator",
    "ChainSilhouetteIterator",
    "ChainingIterator",
    "Nature",
    "TVertex",
    "find_matching_vertex",
    "get_chain_length",
    "nature_in_preceding",
    "pyChainSilhouetteGenericIterator",
    "pyChainSilhouetteIterator",
    "pyExternalContourChainingIterator",
    "pyFillOcclusionsAbsoluteAndRelativeChainingIterator",
    "pyFillOcclusionsAbsoluteChainingIterator",
    "pyFillOcclusionsRelativeChainingIterator",
    "pyFillQi0AbsoluteAndRelativeChainingIterator",
    "pyNoIdChainSilhouetteIterator",
    "pySketchyChainSilhouetteIterator",
    "pySketchyChainingIterator",
]
if "ExternalContourUP1D" in globals():  # ``import *`` must not fail while it is missing
    __all__.append("ExternalContourUP1D")
