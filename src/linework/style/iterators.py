"""Freestyle's iterators: over the points of 1D elements, around ViewVertices, along chains.

Every iterator is also a Python iterator (``for v in it``) from its current position to its
end, as in Blender.
"""

from __future__ import annotations

from linework.style.vector import Vector


class BBox:
    """An axis-aligned bounding box."""

    def __init__(self, lo=None, hi=None):
        self.min = lo if lo is not None else Vector((0.0, 0.0, 0.0))
        self.max = hi if hi is not None else Vector((0.0, 0.0, 0.0))

    def get_min(self):
        return self.min

    def get_max(self):
        return self.max


class Iterator:
    """Base of every iterator: a position in a sequence."""

    def __init__(self):
        self._k = 0
        self._n = 0

    @property
    def name(self):
        return type(self).__name__

    @property
    def is_begin(self):
        return self._k == 0

    @property
    def is_end(self):
        return self._k >= self._n or self._k < 0

    def increment(self):
        self._k += 1

    def decrement(self):
        self._k -= 1

    def __iter__(self):
        return self

    def __next__(self):
        if self.is_end:
            raise StopIteration
        out = self.object
        self.increment()
        return out

    def _position(self):
        return self._k


class Interface0DIterator(Iterator):
    """Iterates over the 0D elements (points) of a 1D element.

    ``Interface0DIterator(other)`` copies another point iterator (a StrokeVertexIterator,
    say), keeping its position.
    """

    def __init__(self, seq=None, at_end=False, position=0):
        super().__init__()
        if isinstance(seq, Iterator) and hasattr(seq, "_seq"):
            other = seq
            self._seq, self._n, self._k = other._seq, other._n, other._k
            return
        if hasattr(seq, "_vertex_sequence"):  # Interface0DIterator(stroke), as Blender allows
            seq = seq._vertex_sequence()
        self._seq = seq
        self._n = len(seq) if seq is not None else 0
        self._k = self._n if at_end else position

    @property
    def object(self):
        if self.is_end:
            raise RuntimeError("iterator is at its end")
        return self._seq.item(self._k)

    @property
    def at_last(self):
        return self._k == self._n - 1

    def __next__(self):
        # as in Blender, a for loop leaves the iterator on the point it yields, so that a
        # function called with the iterator in the loop body sees that point
        if getattr(self, "_started", False):
            self.increment()
        self._started = True
        if self.is_end:
            raise StopIteration
        return self.object

    @property
    def t(self):
        """Curvilinear abscissa of the current point."""
        a = self._seq.abscissa
        return float(a[min(self._k, len(a) - 1)]) if len(a) else 0.0

    @property
    def u(self):
        """Normalised curvilinear abscissa (0 at the start, 1 at the end)."""
        a = self._seq.abscissa
        if not len(a) or a[-1] == 0:
            return 0.0
        return float(a[min(self._k, len(a) - 1)] / a[-1])

    def _copy(self):
        out = Interface0DIterator.__new__(type(self))
        Iterator.__init__(out)
        out._seq, out._n, out._k = self._seq, self._n, self._k
        return out

    def incremented(self):
        out = self._copy()
        out.increment()
        return out

    def decremented(self):
        out = self._copy()
        out.decrement()
        return out

    def __eq__(self, other):
        return (
            isinstance(other, Interface0DIterator)
            and self._seq is other._seq
            and self._k == other._k
        )

    def __hash__(self):
        return hash((id(self._seq), self._k))


class SVertexIterator(Interface0DIterator):
    """Iterates over the SVertices of a ViewEdge or FEdge."""


class CurvePointIterator(Interface0DIterator):
    """Iterates over the points of a curve."""


class StrokeVertexIterator(Interface0DIterator):
    """Iterates over the StrokeVertices of a stroke."""

    def __init__(self, stroke=None, at_end=False, position=0):
        if isinstance(stroke, Interface0DIterator):
            super().__init__(stroke)
            self._stroke = getattr(stroke, "_stroke", None)
            self._reversed = getattr(stroke, "_reversed", False)
            return
        from linework.style.curve import _StrokeSequence

        self._stroke = stroke
        self._reversed = False
        super().__init__(_StrokeSequence(stroke) if stroke is not None else None, at_end, position)

    def _copy(self):
        out = super()._copy()
        out._stroke, out._reversed = self._stroke, self._reversed
        return out

    def reversed(self):
        """An iterator from the last vertex to the first."""
        return _ReversedStrokeVertexIterator(self._stroke)

    @property
    def is_end(self):
        return self._k >= len(self._stroke) or self._k < 0 if self._stroke is not None else True

    @property
    def object(self):
        if self.is_end:
            raise RuntimeError("iterator is at its end")
        return self._stroke[self._k]

    @property
    def at_last(self):
        return self._k == len(self._stroke) - 1


class _ReversedStrokeVertexIterator(StrokeVertexIterator):
    def __init__(self, stroke):
        super().__init__(stroke)
        self._k = len(stroke) - 1

    def increment(self):
        self._k -= 1

    def decrement(self):
        self._k += 1

    @property
    def is_begin(self):
        return self._k == len(self._stroke) - 1

    @property
    def at_last(self):
        return self._k == 0


class orientedViewEdgeIterator(Iterator):  # noqa: N801 - Freestyle's name
    """Iterates over the (ViewEdge, is_incoming) pairs around a ViewVertex, counter-clockwise."""

    def __init__(self, vm=None, around=(), at_end=False, start=0):
        super().__init__()
        self._vm = vm
        self._around = list(around)
        self._n = len(self._around)
        self._k = self._n if at_end else start

    @property
    def object(self):
        from linework.style.elements import ViewEdge

        e, incoming, _ = self._around[self._k]
        return (ViewEdge(self._vm, e), bool(incoming))


class ViewEdgeIterator(Iterator):
    """Walks from ViewEdge to ViewEdge through ViewVertices (base of ChainingIterator).

    Parameters
    ----------
    begin : ViewEdge or None
        The edge the walk starts from.
    orientation : bool
        True to leave the current edge through its last ViewVertex.
    """

    def __init__(self, begin=None, orientation=True):
        super().__init__()
        if isinstance(begin, ViewEdgeIterator):
            other = begin
            begin, orientation = other._begin, other._orientation
        self._begin = begin
        self._edge = begin
        self._orientation = bool(orientation)

    @property
    def object(self):
        return self._edge

    @property
    def current_edge(self):
        return self._edge

    @current_edge.setter
    def current_edge(self, edge):
        self._edge = edge

    @property
    def begin(self):
        return self._begin

    @begin.setter
    def begin(self, edge):
        self._begin = edge

    @property
    def orientation(self):
        return self._orientation

    @orientation.setter
    def orientation(self, value):
        self._orientation = bool(value)

    def change_orientation(self):
        self._orientation = not self._orientation

    @property
    def is_end(self):
        return self._edge is None

    @property
    def is_begin(self):
        return self._edge is not None and self._edge == self._begin

    def __next__(self):
        if self.is_end:
            raise StopIteration
        out = self._edge
        self.increment()
        return out


class AdjacencyIterator(Iterator):
    """The ViewEdges around a ViewVertex that a chaining iterator may take next.

    Edges outside the selection (when chaining is restricted to it) and edges already chained
    in this operation (when restricted to unvisited ones) are skipped.
    """

    def __init__(
        self, vertex=None, restrict_to_selection=True, restrict_to_unvisited=True, _context=None
    ):
        super().__init__()
        self._items = []
        self._started = False  # Python iteration stays on the item it gave, as in Blender
        if isinstance(vertex, AdjacencyIterator):  # copy, keeping the position
            self._items, self._vm, self._k = list(vertex._items), vertex._vm, vertex._k
            self._n = len(self._items)
            return
        if vertex is not None:
            ctx = _context
            if ctx is None:  # built by a style module: restrict with the running context
                from linework.style import context as _ctx_module

                ctx = _ctx_module._current
            for e, incoming, _ in vertex._vm.edges_around(vertex._i):
                if ctx is not None:
                    if restrict_to_selection and not ctx.in_selection(e):
                        continue
                    if restrict_to_unvisited and ctx.visited(e):
                        continue
                self._items.append((e, bool(incoming)))
            self._vm = vertex._vm
        self._n = len(self._items)

    @property
    def object(self):
        from linework.style.elements import ViewEdge

        return ViewEdge(self._vm, self._items[self._k][0])

    @property
    def is_incoming(self):
        return self._items[self._k][1]

    def __next__(self):
        # Blender's iteration leaves the iterator on the edge it yields, so that
        # ``it.is_incoming`` inside (or after breaking out of) a for loop refers to it
        if self._started and not self.is_end:
            self._k += 1
        self._started = True
        if self.is_end:
            raise StopIteration
        return self.object


class ChainingIterator(ViewEdgeIterator):
    """Base of chaining iterators: ``traverse`` picks the next ViewEdge at each ViewVertex.

    Subclasses override :meth:`init` (called at the start of each chain) and
    :meth:`traverse` (given an :class:`AdjacencyIterator` over the candidate edges, return the
    next ViewEdge, or None to stop).

    Parameters
    ----------
    restrict_to_selection : bool
        Only chain edges of the current selection.
    restrict_to_unvisited : bool
        Never chain an edge twice in one operation (False allows sketchy, overlapping
        strokes).
    begin : ViewEdge or None
    orientation : bool
    """

    def __init__(self, restrict_to_selection=True, restrict_to_unvisited=True, begin=None,
                 orientation=True):  # fmt: skip
        if isinstance(restrict_to_selection, ChainingIterator):
            other = restrict_to_selection
            super().__init__(other)
            self._restrict_to_selection = other._restrict_to_selection
            self._restrict_to_unvisited = other._restrict_to_unvisited
        else:
            super().__init__(begin, orientation)
            self._restrict_to_selection = bool(restrict_to_selection)
            self._restrict_to_unvisited = bool(restrict_to_unvisited)
        self._incrementing = True
        self._context = None
        self._vertex = None

    def init(self):
        """Called before each new chain."""

    def traverse(self, it):
        """Return the next ViewEdge from the candidates ``it`` (None: stop)."""
        raise NotImplementedError("a ChainingIterator must define traverse()")

    @property
    def is_incrementing(self):
        return self._incrementing

    @property
    def next_vertex(self):
        """The ViewVertex at which the walk leaves the current edge."""
        if self._edge is None:
            return None
        # decrementing walks against the orientation
        if self._orientation == self._incrementing:
            return self._edge.last_viewvertex
        return self._edge.first_viewvertex

    def increment(self):
        self._step(True)

    def decrement(self):
        self._step(False)

    def _step(self, incrementing):
        if self._edge is None:
            return
        self._incrementing = incrementing
        vertex = self.next_vertex
        self._vertex = vertex
        it = AdjacencyIterator(vertex, self._restrict_to_selection, self._restrict_to_unvisited,
                               _context=self._context)  # fmt: skip
        nxt = self.traverse(it)
        if nxt is None:
            self._edge = None
            return
        # incrementing, the next edge is walked away from the shared vertex; decrementing,
        # towards it (Blender keeps a chain's orientation the same both ways)
        end = nxt.first_viewvertex if incrementing else nxt.last_viewvertex
        self._orientation = end == vertex
        self._edge = nxt
