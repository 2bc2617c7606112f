"""Sketchy chaining over index lists (``linework.style.fastsketchy``) against the iterators.

The built-in sketchy iterators take the array path; a subclass that overrides ``traverse``
(calling the built-in one) takes the general walk with an object per step. Both must make
the same chains, leave the same round counts, time stamps and iterator state.
"""

import numpy as np
import pytest
import trimesh

from conftest import inline, make_scene
from linework.freestyle import chainingiterators as ci
from linework.freestyle.predicates import (
    NotUP1D,
    QuantitativeInvisibilityUP1D,
    UnaryPredicate1D,
)
from linework.style import fastsketchy
from linework.style.context import StyleContext, using_context
from linework.style.operators import Operators
from linework.viewmap.build import build_viewmap


@pytest.fixture(scope="module")
def torus_vm():
    t = trimesh.creation.torus(1.0, 0.35, major_sections=64, minor_sections=32)
    return build_viewmap(make_scene([inline(t, "torus")], eye=(2.5, -3.5, 3.0), smooth=True))


@pytest.fixture(scope="module")
def boxes_vm():
    # two boxes, one partly behind the other: T-vertices (one whose front and back SVertex
    # lie at one point), creases
    a = trimesh.creation.box()
    b = trimesh.creation.box()
    b.apply_translation((0.3, 1.5, 0.3))
    return build_viewmap(make_scene([inline(a, "a"), inline(b, "b")], eye=(3.1, -4.3, 2.7)))


@pytest.fixture(scope="module")
def empty_vm():
    box = trimesh.creation.box()  # behind the camera: nothing to draw
    return build_viewmap(make_scene([inline(box, "cube")], eye=(0, -5, 0), target=(0, -10, 0)))


class _SlowSilhouette(ci.pySketchyChainSilhouetteIterator):
    """The same rule through the general walk (traverse is overridden)."""

    def traverse(self, it):
        return super().traverse(it)


class _SlowAny(ci.pySketchyChainingIterator):
    def traverse(self, it):
        return super().traverse(it)


class _Slow1D(UnaryPredicate1D):
    """A predicate without an array form: chaining with it takes the general walk."""

    def __init__(self, p):
        UnaryPredicate1D.__init__(self)
        self.p = p

    def __call__(self, inter):
        return self.p(inter)


MAKERS = {
    "silhouette": (ci.pySketchyChainSilhouetteIterator, _SlowSilhouette),
    "any": (ci.pySketchyChainingIterator, _SlowAny),
}


def chained(vm, it, op, select, stop):
    """Chain with ``it``; everything the operation leaves behind that the two paths share."""
    ctx = StyleContext(vm)
    with using_context(ctx):
        if select:
            Operators.select(QuantitativeInvisibilityUP1D(0))
        getattr(Operators, op)(it, stop) if stop is not None else getattr(Operators, op)(it)
        stamps = vm.ve_time_stamp.copy()
    chains = [(c._edges, c._svs, c._nature, c.id, len(c)) for c in ctx.chains]
    state = (it._begin, it._edge, it._orientation, it._incrementing, it._vertex)
    return chains, dict(it._counts), stamps.tolist(), state


@pytest.mark.parametrize("scene", ["torus_vm", "boxes_vm", "empty_vm"])
@pytest.mark.parametrize("rule", ["silhouette", "any"])
@pytest.mark.parametrize("op", ["bidirectional_chain", "chain"])
def test_array_sketchy_chaining_equals_the_general_walk(scene, rule, op, request):
    vm = request.getfixturevalue(scene)
    fast_cls, slow_cls = MAKERS[rule]
    for rounds in (1, 3):
        for restrict in (True, False):
            for select in (True, False):
                hidden = NotUP1D(QuantitativeInvisibilityUP1D(0))
                for stop in [None] if op == "chain" else [None, hidden]:
                    fast_it, slow_it = fast_cls(rounds, restrict), slow_cls(rounds, restrict)
                    assert fastsketchy.sketchy_rule(fast_it) == rule
                    assert fastsketchy.sketchy_rule(slow_it) is None
                    fast = chained(vm, fast_it, op, select, stop)
                    slow = chained(vm, slow_it, op, select, stop)
                    assert fast == slow
                    if scene != "empty_vm" and select:
                        assert len(fast[0]) > 0


def test_the_general_walk_takes_predicates_without_an_array_form(torus_vm):
    stop = NotUP1D(QuantitativeInvisibilityUP1D(0))
    fast = chained(torus_vm, ci.pySketchyChainingIterator(3), "bidirectional_chain", True, stop)
    slow = chained(torus_vm, ci.pySketchyChainingIterator(3), "bidirectional_chain", True,
                   _Slow1D(stop))  # fmt: skip
    assert fast == slow


def test_the_walk_sees_t_vertices_and_turns_back(torus_vm):
    vm = torus_vm
    assert ((vm.vv_nature & 8) != 0).any()  # the torus hides part of itself: TVertices
    chains, counts, _, _ = chained(vm, ci.pySketchyChainSilhouetteIterator(3), "chain", True,
                                   None)  # fmt: skip
    # every chained edge is chained at most three times, some more than once
    assert max(counts.values()) == 3
    per_chain = [len(edges) for edges, *_ in chains]
    assert max(per_chain) > 1


@pytest.mark.parametrize("scene", ["torus_vm", "boxes_vm"])
@pytest.mark.parametrize("rule", ["silhouette", "any"])
def test_proposal_table_equals_the_proposer_at_every_edge_end(scene, rule, request):
    vm = request.getfixturevalue(scene)
    n = vm.n_viewedges
    rng = np.random.default_rng(7)
    tables = fastsketchy._tables(vm)
    make = fastsketchy._silhouette_proposer if rule == "silhouette" else fastsketchy._any_proposer
    for selected in (None, vm.ve_qi == 0, rng.random(n) < 0.5):
        domain = np.ones(n, bool) if selected is None else rng.random(n) < 0.7
        propose = make(vm, tables, None if selected is None else selected.tolist())
        table = fastsketchy.proposal_table(vm, rule, selected, domain)
        known = 0
        for e in range(n):
            for end in (0, 1):
                got = table[2 * e + end]
                if not domain[e]:
                    assert got == fastsketchy._UNKNOWN
                elif got != fastsketchy._UNKNOWN:
                    assert got == propose(e, int(vm.ve_vertices[e, end]))
                    known += 1
        assert known > 0


def test_proposal_table_of_no_edges_and_no_chains(empty_vm, boxes_vm):
    for rule in ("silhouette", "any"):
        n = boxes_vm.n_viewedges
        table = fastsketchy.proposal_table(boxes_vm, rule, None, np.zeros(n, bool))
        assert table == [fastsketchy._UNKNOWN] * (2 * n)
        m = empty_vm.n_viewedges
        assert len(fastsketchy.proposal_table(empty_vm, rule, None, np.ones(m, bool))) == 2 * m
    assert fastsketchy.chains_from_walks(boxes_vm, []) == []


def test_only_unmodified_sketchy_iterators_take_the_array_path():
    class OwnTake(ci.pySketchyChainingIterator):
        def _take(self, ve):
            return super()._take(ve)

    class OwnSketchy(ci.pySketchyChainSilhouetteIterator):
        def make_sketchy(self, ve):
            return super().make_sketchy(ve)

    assert fastsketchy.sketchy_rule(OwnTake(3)) is None
    assert fastsketchy.sketchy_rule(OwnSketchy(3)) is None
    patched = ci.pySketchyChainingIterator(3)
    patched.traverse = lambda it: None  # an instance's own method
    assert fastsketchy.sketchy_rule(patched) is None
    unvisited = ci.pySketchyChainingIterator(3)
    unvisited._restrict_to_unvisited = True
    assert fastsketchy.sketchy_rule(unvisited) is None
    assert fastsketchy.sketchy_rule(ci.ChainSilhouetteIterator()) is None


def test_chains_from_walks_keeps_the_svertex_each_push_keeps(boxes_vm):
    # a chain pushed by hand, edge by edge, against the same walk joined at once
    from linework.style.curve import Chain
    from linework.style.elements import Id, ViewEdge

    vm = boxes_vm
    chains, *_ = chained(vm, ci.pySketchyChainingIterator(2), "bidirectional_chain", True, None)
    edges = max(chains, key=lambda c: len(c[0]))[0]
    for split in range(len(edges)):  # any edge may have been the start
        start = edges[split][0]
        back = edges[split:]
        front = list(reversed(edges[:split]))
        by_hand = Chain(Id(ViewEdge(vm, start).id))
        for e, o in back:
            by_hand.push_viewedge_back(ViewEdge(vm, e), o)
        for e, o in front:
            by_hand.push_viewedge_front(ViewEdge(vm, e), o)
        (joined,) = fastsketchy.chains_from_walks(vm, [(start, back, front)])
        assert joined._svs == by_hand._svs
        assert joined._edges == by_hand._edges
        assert (joined._nature, joined.id) == (by_hand._nature, by_hand.id)


def test_runs_meeting_at_a_tvertex_keep_the_svertex_each_push_keeps(boxes_vm):
    from linework.style.curve import Chain
    from linework.style.elements import Id, ViewEdge

    vm = boxes_vm
    t = np.flatnonzero(vm.vv_nature & 8)
    front, back = vm.vv_svertices[t, 0], vm.vv_svertices[t, 1]
    at_one_point = t[np.all(vm.sv_point2d[front, :2] == vm.sv_point2d[back, :2], axis=1)]
    assert len(at_one_point) > 0
    v = int(at_one_point[0])
    ends = [(e, bool(inc)) for e, inc, _ in vm.edges_around(v)]
    tried = 0
    for e, e_in in ends:
        for f, f_in in ends:
            if e == f:
                continue
            # e walked into v, then f walked out of it: two SVertices at one point meet
            walk = [(e, e_in), (f, not f_in)]
            svs_e = vm.viewedge_svertices(e)
            svs_f = vm.viewedge_svertices(f)
            a = svs_e[-1] if e_in else svs_e[0]
            b = svs_f[-1] if f_in else svs_f[0]
            tried += a != b
            for split in (0, 1):
                start = walk[split][0]
                back, front_pushes = walk[split:], list(reversed(walk[:split]))
                by_hand = Chain(Id(ViewEdge(vm, start).id))
                for g, o in back:
                    by_hand.push_viewedge_back(ViewEdge(vm, g), o)
                for g, o in front_pushes:
                    by_hand.push_viewedge_front(ViewEdge(vm, g), o)
                (joined,) = fastsketchy.chains_from_walks(vm, [(start, back, front_pushes)])
                assert joined._svs == by_hand._svs
                assert len(joined._svs) == len(svs_e) + len(svs_f) - 1
    assert tried > 0
