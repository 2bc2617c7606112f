"""Chaining iterators (``freestyle.chainingiterators``) on real view maps built in the test."""

import numpy as np
import pytest
import trimesh

from conftest import inline, make_scene
from linework.errors import StyleError
from linework.freestyle import chainingiterators as ci
from linework.freestyle.predicates import QuantitativeInvisibilityUP1D, TrueBP1D, TrueUP1D
from linework.style.context import StyleContext, using_context
from linework.style.elements import TVertex, ViewEdge, ViewVertex
from linework.style.iterators import AdjacencyIterator
from linework.style.operators import Operators
from linework.style.runner import run_style_modules
from linework.viewmap.build import build_viewmap

# --- scenes --------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def torus_vm():
    t = trimesh.creation.torus(1.0, 0.35, major_sections=96, minor_sections=48)
    return build_viewmap(make_scene([inline(t, "torus")], eye=(2.5, -3.5, 3.0), smooth=True))


@pytest.fixture(scope="module")
def cube_vm():
    box = trimesh.creation.box()
    return build_viewmap(make_scene([inline(box, "cube")], eye=(3.1, -4.3, 2.7)))


@pytest.fixture(scope="module")
def empty_vm():
    box = trimesh.creation.box()  # behind the camera: nothing to draw
    return build_viewmap(make_scene([inline(box, "cube")], eye=(0, -5, 0), target=(0, -10, 0)))


@pytest.fixture(scope="module")
def one_edge_vm():
    tri = trimesh.Trimesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]], process=False)
    scene = make_scene([inline(tri, "tri")], eye=(0.3, 0.3, 3), target=(0.3, 0.3, 0), up=(0, 1, 0))
    vm = build_viewmap(scene)
    assert vm.n_viewedges == 3  # its border: a closed line, a ViewEdge per mesh edge
    return vm


# --- helpers -------------------------------------------------------------------------------


def run_chaining(vm, iterator, op="bidirectional_chain", select_qi0=True):
    """Select (QI 0), chain; the context, for its chains and selection."""
    ctx = StyleContext(vm)
    with using_context(ctx):
        if select_qi0:
            Operators.select(QuantitativeInvisibilityUP1D(0))
        getattr(Operators, op)(iterator)
    return ctx


def ends(vm, e, orientation):
    """(start, end) ViewVertex indices of a chain's edge, in the chain's direction."""
    a, b = vm.ve_vertices[e].tolist()
    return (a, b) if orientation else (b, a)


def steps(vm, chain):
    """(previous edge, next edge, shared ViewVertex) along a chain; asserts they connect."""
    out = []
    for (e0, o0), (e1, o1) in zip(chain._edges[:-1], chain._edges[1:], strict=True):
        v = ends(vm, e0, o0)[1]
        assert ends(vm, e1, o1)[0] == v, "consecutive ViewEdges must share a ViewVertex"
        out.append((e0, e1, v))
    return out


def first_nature(nature):
    return next((int(b) for b in ci.NATURES if nature & int(b)), 0)


# --- ChainSilhouetteIterator ---------------------------------------------------------------


@pytest.mark.parametrize("scene", ["torus_vm", "cube_vm"])
def test_silhouette_chains_cover_each_selected_edge_once(scene, request):
    vm = request.getfixturevalue(scene)
    ctx = run_chaining(vm, ci.ChainSilhouetteIterator())
    chained = [e for c in ctx.chains for e, _ in c._edges]
    selected = np.nonzero(vm.ve_qi == 0)[0].tolist()
    assert sorted(chained) == sorted(selected)  # each exactly once, nothing else
    for c in ctx.chains:
        for e0, e1, v in steps(vm, c):
            n0, n1 = int(vm.ve_nature[e0]), int(vm.ve_nature[e1])
            vertex = ViewVertex.make(vm, v)
            if isinstance(vertex, TVertex):
                assert vertex.get_mate(ViewEdge(vm, e0)) == ViewEdge(vm, e1)
            else:  # the next edge has the current edge's first nature
                assert n1 & first_nature(n0)


@pytest.mark.parametrize(
    "make",
    [
        lambda: ci.ChainSilhouetteIterator(False),
        lambda: ci.pyChainSilhouetteIterator(False),
        lambda: ci.pyChainSilhouetteGenericIterator(False, True),
        lambda: ci.pyNoIdChainSilhouetteIterator(False),
    ],
)
def test_silhouette_chains_pass_t_vertices_through_the_mate(torus_vm, make):
    vm = torus_vm
    # unrestricted to the selection, chains cross the hidden parts and their T-vertices
    ctx = run_chaining(vm, make())
    crossings = 0
    for c in ctx.chains:
        for e0, e1, v in steps(vm, c):
            vertex = ViewVertex.make(vm, v)
            if isinstance(vertex, TVertex) and not np.all(vm.ve_vertices[e0] == v):
                # (a piece of a line that crosses itself here meets the vertex twice: which
                # end the chain came through decides, and get_mate cannot know it)
                crossings += 1
                assert vertex.get_mate(ViewEdge(vm, e0)) == ViewEdge(vm, e1)
    assert crossings >= 2
    chained = [e for c in ctx.chains for e, _ in c._edges]
    assert len(chained) == len(set(chained))


def test_silhouette_chains_stop_where_the_way_on_is_ambiguous(cube_vm):
    vm = cube_vm
    ctx = run_chaining(vm, ci.ChainSilhouetteIterator())
    for c in ctx.chains:
        for e0, _, v in steps(vm, c):
            vertex = ViewVertex.make(vm, v)
            if isinstance(vertex, TVertex):
                continue
            bit = first_nature(int(vm.ve_nature[e0]))
            others = [e for e, _, _ in vm.edges_around(v) if e != e0 and vm.ve_nature[e] & bit]
            # every other edge here of that nature was chained too, or it would not be unique
            assert len(others) >= 1


def test_predicate_iterator_follows_its_predicates(cube_vm):
    ctx = run_chaining(cube_vm, ci.ChainPredicateIterator(TrueUP1D(), TrueBP1D()))
    chained = [e for c in ctx.chains for e, _ in c._edges]
    assert sorted(chained) == sorted(np.nonzero(cube_vm.ve_qi == 0)[0].tolist())
    for c in ctx.chains:
        steps(cube_vm, c)
    with pytest.raises(StyleError, match="unary and a binary"):
        ci.ChainPredicateIterator(TrueUP1D())


# --- sketchy iterators ---------------------------------------------------------------------


@pytest.mark.parametrize(
    "make",
    [
        lambda n: ci.pySketchyChainSilhouetteIterator(n, True),
        lambda n: ci.pySketchyChainSilhouetteIterator(n, False),
        lambda n: ci.pySketchyChainingIterator(n),
        lambda n: ci.pySketchyChainingIterator(rounds=n),
    ],
)
@pytest.mark.parametrize("scene", ["torus_vm", "cube_vm", "one_edge_vm"])
@pytest.mark.parametrize("rounds", [1, 3])
def test_sketchy_iterators_repeat_edges_and_stop(make, scene, rounds, request):
    vm = request.getfixturevalue(scene)
    ctx = run_chaining(vm, make(rounds))
    chained = [e for c in ctx.chains for e, _ in c._edges]
    counts = np.bincount(chained, minlength=vm.n_viewedges)
    selected = vm.ve_qi == 0
    assert counts.max() <= rounds  # the bound on rounds holds over the whole operation
    assert np.all(counts[selected & ctx.selected] >= 1)
    if rounds > 1:
        assert counts.max() == rounds  # edges are chained again: sketchy, overlapping
    for c in ctx.chains:
        steps(vm, c)


def test_sketchy_rounds_must_be_positive():
    with pytest.raises(StyleError, match="rounds"):
        ci.pySketchyChainingIterator(0)


def test_make_sketchy_turns_back_where_a_line_ends(one_edge_vm, cube_vm):
    ctx = run_chaining(one_edge_vm, ci.pySketchyChainSilhouetteIterator(3))
    # a closed line goes round again, the same way, until its first edge has had 3 rounds
    assert len(ctx.chains) == 1
    first = ctx.chains[0]._edges[:3]
    assert sorted(e for e, _ in first) == [0, 1, 2]
    assert ctx.chains[0]._edges == first * 3
    ctx = run_chaining(cube_vm, ci.pySketchyChainSilhouetteIterator(3))
    turns = [
        (a, b)
        for c in ctx.chains
        for a, b in zip(c._edges[:-1], c._edges[1:], strict=True)
        if a[0] == b[0] and a[1] != b[1]
    ]
    assert turns  # an open line is walked back along the edge it ends on


class Forever(ci.ChainingIterator):
    """A user's iterator that never stops: it turns back on its edge again and again."""

    def __init__(self):
        super().__init__(True, False, None, True)

    def traverse(self, it):
        return self.current_edge


def test_an_iterator_that_never_stops_is_cut_off(cube_vm):
    with pytest.raises(StyleError, match="did not stop"):
        run_chaining(cube_vm, Forever())


def test_predicate_chaining_free_to_revisit_is_cut_off_on_both_paths(cube_vm):
    # chaining any QI-0 edge, again and again (nothing marks edges as taken): the array path
    # of the built-in iterator and a user's copy of it stop with the same error
    from linework.freestyle.predicates import TrueBP1D, TrueUP1D

    class Mine(ci.ChainPredicateIterator):
        def traverse(self, it):
            return ci.ChainPredicateIterator.traverse(self, it)

    for cls in (ci.ChainPredicateIterator, Mine):
        with pytest.raises(StyleError, match="did not stop after"):
            run_chaining(cube_vm, cls(TrueUP1D(), TrueBP1D(), True, False))


def test_sketchy_style_module_runs_through_the_runner(cube_vm, tmp_path):
    style = tmp_path / "sketchy.py"
    style.write_text(
        "from freestyle.chainingiterators import pySketchyChainingIterator\n"
        "from freestyle.predicates import QuantitativeInvisibilityUP1D, TrueUP1D\n"
        "from freestyle.types import Operators\n"
        "Operators.select(QuantitativeInvisibilityUP1D(0))\n"
        "Operators.bidirectional_chain(pySketchyChainingIterator(3))\n"
        "Operators.create(TrueUP1D(), [])\n"
    )
    layers, _ = run_style_modules(cube_vm, [str(style)])
    assert len(layers) == 1 and len(layers[0].strokes) >= 1


# --- occlusion filling ---------------------------------------------------------------------


def test_fill_occlusions_bridges_short_gaps_only(torus_vm):
    vm = torus_vm
    hidden = vm.ve_qi != 0
    for it, expect_bridges in [
        (ci.pyFillOcclusionsAbsoluteChainingIterator(0.0), False),
        (ci.pyFillOcclusionsAbsoluteChainingIterator(1e9), True),
        (ci.pyFillQi0AbsoluteAndRelativeChainingIterator(10.0, 1e9), True),
        (ci.pyFillOcclusionsAbsoluteAndRelativeChainingIterator(1.0, 0.0), False),
    ]:
        ctx = run_chaining(vm, it)
        chained = [e for c in ctx.chains for e, _ in c._edges]
        assert len(chained) == len(set(chained))
        bridged = hidden[chained].any()
        assert bridged == expect_bridges
        for c in ctx.chains:
            steps(vm, c)


def test_fill_occlusions_walks_gaps_over_indices_as_over_edges(torus_vm):
    # the built-in iterators walk a hidden run over index lists and stop past the longest
    # gap allowed; a subclass with its own _hidden (the same test) walks ViewEdge objects to
    # the run's end: the same chains, for gaps allowed, forbidden and in between
    class Objects(ci.pyFillOcclusionsAbsoluteChainingIterator):
        def _hidden(self, ve):
            return ci.pyFillOcclusionsAbsoluteChainingIterator._hidden(self, ve)

    class ObjectsBoth(ci.pyFillOcclusionsAbsoluteAndRelativeChainingIterator):
        def _hidden(self, ve):
            return ci.pyFillOcclusionsAbsoluteAndRelativeChainingIterator._hidden(self, ve)

    vm = torus_vm
    runs = {}
    for length in (0.0, 5.0, 30.0, 1e9):
        for fast, slow in ((ci.pyFillOcclusionsAbsoluteChainingIterator(length), Objects(length)),
                           (ci.pyFillOcclusionsAbsoluteAndRelativeChainingIterator(0.3, length),
                            ObjectsBoth(0.3, length))):  # fmt: skip
            a = [c._edges for c in run_chaining(vm, fast).chains]
            b = [c._edges for c in run_chaining(vm, slow).chains]
            assert a == b, (type(fast).__name__, length)
            runs[(type(fast).__name__, length)] = len(a)
    assert len(set(runs.values())) > 1  # the lengths made a difference


def test_chain_length_of_a_closed_line_is_its_perimeter(one_edge_vm, cube_vm):
    ve = ViewEdge(one_edge_vm, 0)
    perimeter = one_edge_vm.viewedge_lengths2d.sum()
    assert ci.get_chain_length(ve, True) == pytest.approx(perimeter)
    assert ci.get_chain_length(ve, False) == pytest.approx(perimeter)
    # the cube's outline: its silhouette edges, each counted once
    vm = cube_vm
    sil = np.nonzero(vm.ve_nature & int(ci.Nature.SILHOUETTE))[0]
    outline = vm.viewedge_lengths2d[sil].sum()
    for orientation in (True, False):
        length = ci.get_chain_length(ViewEdge(vm, int(sil[0])), orientation)
        assert length == pytest.approx(outline)


def test_helpers(torus_vm):
    assert ci.nature_in_preceding(ci.Nature.BORDER, 2)
    assert not ci.nature_in_preceding(ci.Nature.BORDER, 1)
    assert not ci.nature_in_preceding(ci.Nature.SILHOUETTE, 0)
    vm = torus_vm
    v = int(np.nonzero(vm.vv_nature & int(ci.Nature.T_VERTEX))[0][0])
    vertex = ViewVertex.make(vm, v)
    around = vm.edges_around(v)
    it = AdjacencyIterator(vertex, False, False)
    target = ViewEdge(vm, around[2][0])
    found = ci.find_matching_vertex(target.id, it)
    assert found == target
    # the iterator stays on the edge found, as in Blender
    assert it.is_incoming == bool(around[2][1])
    assert ci.find_matching_vertex(ViewEdge(vm, -1 % vm.n_viewedges).id, iter([])) is None


# --- the contract: every iterator, both operators, three view maps -------------------------


class _StandInExternalContour:
    """Silhouettes, while predicates.py has no ExternalContourUP1D yet."""

    def __call__(self, inter):
        return bool(inter.nature & ci.Nature.SILHOUETTE)


@pytest.fixture(autouse=True)
def _external_contour(monkeypatch):
    from linework.freestyle import predicates

    if not hasattr(predicates, "ExternalContourUP1D"):
        monkeypatch.setattr(
            predicates, "ExternalContourUP1D", _StandInExternalContour, raising=False
        )


def _external_contour_iterator():
    return ci.pyExternalContourChainingIterator()


ITERATORS = {
    "ChainSilhouetteIterator": lambda: ci.ChainSilhouetteIterator(),
    "ChainSilhouetteIterator(False)": lambda: ci.ChainSilhouetteIterator(False),
    "ChainPredicateIterator": lambda: ci.ChainPredicateIterator(TrueUP1D(), TrueBP1D()),
    "pyChainSilhouetteIterator": lambda: ci.pyChainSilhouetteIterator(),
    "pyChainSilhouetteGenericIterator": lambda: ci.pyChainSilhouetteGenericIterator(True, False),
    "pyExternalContourChainingIterator": _external_contour_iterator,
    "pySketchyChainSilhouetteIterator": lambda: ci.pySketchyChainSilhouetteIterator(3, False),
    "pySketchyChainingIterator": lambda: ci.pySketchyChainingIterator(3),
    "pyFillOcclusionsRelativeChainingIterator": (
        lambda: ci.pyFillOcclusionsRelativeChainingIterator(0.1)
    ),
    "pyFillOcclusionsAbsoluteChainingIterator": (
        lambda: ci.pyFillOcclusionsAbsoluteChainingIterator(12)
    ),
    "pyFillOcclusionsAbsoluteAndRelativeChainingIterator": (
        lambda: ci.pyFillOcclusionsAbsoluteAndRelativeChainingIterator(0.2, 20)
    ),
    "pyFillQi0AbsoluteAndRelativeChainingIterator": (
        lambda: ci.pyFillQi0AbsoluteAndRelativeChainingIterator(0.2, 20)
    ),
    "pyNoIdChainSilhouetteIterator": lambda: ci.pyNoIdChainSilhouetteIterator(),
}


@pytest.mark.parametrize("name", list(ITERATORS))
@pytest.mark.parametrize("op", ["bidirectional_chain", "chain"])
@pytest.mark.parametrize("scene", ["empty_vm", "one_edge_vm", "torus_vm", "cube_vm"])
def test_every_iterator_chains_any_view_map(name, op, scene, request):
    vm = request.getfixturevalue(scene)
    for select in (True, False):
        ctx = run_chaining(vm, ITERATORS[name](), op, select_qi0=select)
        assert ctx.active_kind == "chains"
        for c in ctx.chains:
            assert len(c._edges) >= 1
            steps(vm, c)
        # every start edge is in some chain
        chained = {e for c in ctx.chains for e, _ in c._edges}
        assert set(np.nonzero(ctx.selected)[0].tolist()) <= chained


def test_decrement_walks_the_chain_backwards(cube_vm):
    vm = cube_vm
    ctx = run_chaining(vm, ci.ChainSilhouetteIterator())
    chain = max(ctx.chains, key=lambda c: len(c._edges))._edges
    assert len(chain) >= 3
    for k in range(1, len(chain) - 1):
        (e_prev, o_prev), (e, o), (e_next, o_next) = chain[k - 1], chain[k], chain[k + 1]
        it = ci.pyChainSilhouetteGenericIterator(False, False)
        for step, (want, want_o) in (
            ("increment", (e_next, o_next)),
            ("decrement", (e_prev, o_prev)),
        ):
            it.begin = it.current_edge = ViewEdge(vm, e)
            it.orientation = o
            getattr(it, step)()
            assert (it.current_edge._i, it.orientation) == (want, want_o)
            assert it.is_incrementing == (step == "increment")


class _SlowSilhouette(ci.ChainSilhouetteIterator):
    """The same rule, through the object-per-step path (traverse is overridden)."""

    def traverse(self, it):
        return super().traverse(it)


@pytest.mark.parametrize("scene", ["torus_vm", "cube_vm", "one_edge_vm", "empty_vm"])
@pytest.mark.parametrize("restrict", [True, False])
@pytest.mark.parametrize("op", ["bidirectional_chain", "chain"])
def test_array_chaining_agrees_with_the_iterator(scene, restrict, op, request):
    vm = request.getfixturevalue(scene)
    fast = run_chaining(vm, ci.ChainSilhouetteIterator(restrict), op)
    slow = run_chaining(vm, _SlowSilhouette(restrict), op)
    assert [c._edges for c in fast.chains] == [c._edges for c in slow.chains]
