"""The explicit context that style-module operators work on.

It holds the view map, the *active set* (ViewEdges before chaining, chains after), the time
stamps that keep an edge from being chained twice in one operation, the strokes made so far,
the finished layers, and the random generator that every noisy shader draws from.
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass, field

import numpy as np

from linework.errors import StyleError


@dataclass
class Layer:
    """The strokes one style module made."""

    name: str
    strokes: list = field(default_factory=list)


class StyleContext:
    """State shared by the operators while style modules run.

    Parameters
    ----------
    viewmap : ViewMap
    seed : int
        Seed of :attr:`rng`, the generator of every random choice.
    density : object, optional
        Provides causal density (``density(x, y, sigma)``) from what was drawn so far.
    """

    def __init__(self, viewmap, seed=0, density=None):
        self.viewmap = viewmap
        self.seed = int(seed)
        self.rng = np.random.default_rng(self.seed)
        self.layers = []
        self.density = density
        self.operation = None  # what is running now, for error messages
        self.failed_in = []  # where the last error happened, innermost first
        self.max_chain_steps = 10 * max(viewmap.n_viewedges, 1) + 1000
        self.begin_layer("layer")

    # --- layers -------------------------------------------------------------------------

    def begin_layer(self, name):
        """Start a new style module: everything but the view map and the drawing is reset."""
        vm = self.viewmap
        self.layer = Layer(name)
        self.time_stamp = 1
        vm.ve_time_stamp[:] = 0
        self.selected = np.ones(vm.n_viewedges, bool)
        self.set_active_edges(np.arange(vm.n_viewedges))
        self.chains = []
        self.strokes = []
        self._drawn = set()  # strokes of this layer already in the causal density

    def end_layer(self):
        self.layer.strokes = list(self.strokes)
        self.layers.append(self.layer)
        if self.density is not None:
            self.density.commit([s for s in self.layer.strokes if id(s) not in self._drawn])
        self._drawn = set()

    def stroke_made(self, stroke):
        """A stroke is finished: the causal density counts it from now on (the paper's
        "density of the drawing so far", so later strokes of the same module see it)."""
        if self.density is not None:
            self.density.add(stroke)
            self._drawn.add(id(stroke))

    def causal_density(self):
        """The causal density provider: what was drawn so far, previous layers and this
        module's strokes; a :class:`~linework.style.density.CausalDensity` is made on first
        use when none was given."""
        if self.density is None:
            from linework.style.density import CausalDensity

            self.density = CausalDensity(self.viewmap.width, self.viewmap.height)
            for layer in self.layers:
                self.density.commit(layer.strokes)
            self.density.commit(self.strokes)
            self._drawn = {id(s) for s in self.strokes}
        return self.density

    # --- the active set ---------------------------------------------------------------

    def set_active_edges(self, indices):
        """Make ViewEdges (by index, in order) the active set; views are made on demand."""
        self.active_kind = "viewedges"
        self._active_idx = np.asarray(indices, np.int64)
        self._active_list = None

    @property
    def active(self):
        """The active set as a list (ViewEdges or chains)."""
        if self._active_list is None:
            vm = self.viewmap
            self._active_list = [_viewedge(vm, int(i)) for i in self._active_idx]
        return self._active_list

    @active.setter
    def active(self, items):
        self._active_list = list(items)
        self._active_idx = None

    def active_edge_indices(self):
        """Indices of the active ViewEdges, ndarray of shape (k,) (active set of ViewEdges)."""
        if self._active_idx is None:
            self._active_idx = np.array([e._i for e in self._active_list], np.int64)
        return self._active_idx

    # --- selection and visits -----------------------------------------------------------

    def in_selection(self, viewedge_index):
        return bool(self.selected[viewedge_index])

    def visited(self, viewedge_index):
        return bool(self.viewmap.ve_time_stamp[viewedge_index] >= self.time_stamp)

    def visit(self, viewedge_index):
        self.viewmap.ve_time_stamp[viewedge_index] = self.time_stamp

    def next_time_stamp(self):
        self.time_stamp += 1

    @contextlib.contextmanager
    def running(self, what):
        """Name the operator or shader that runs, for error messages."""
        outer = self.operation
        self.operation = what
        try:
            yield
        except BaseException:
            self.failed_in.append(what)
            raise
        finally:
            self.operation = outer


def _viewedge(vm, i):
    from linework.style.elements import ViewEdge

    return ViewEdge(vm, i)


_current = None


def current_context():
    """The context of the style module that runs now."""
    if _current is None:
        raise StyleError("no style module is running: Operators need a view map")
    return _current


@contextlib.contextmanager
def using_context(ctx):
    global _current
    outer = _current
    _current = ctx
    try:
        yield ctx
    finally:
        _current = outer
