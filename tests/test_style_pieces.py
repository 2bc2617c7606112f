"""Many curves at once (linework.style.pieces) against one curve at a time, and
sequential_split over all chains at once (linework.style.fastsplit) against chain by chain:
the same points to the last bit, in the same order."""


import numpy as np
import pytest
import trimesh

from conftest import inline, make_scene
from linework.freestyle.chainingiterators import ChainSilhouetteIterator
from linework.freestyle.functions import (
    pyInverseCurvature2DAngleF0D,
)
from linework.freestyle.predicates import (
    FalseUP0D,
    NotUP1D,
    QuantitativeInvisibilityUP1D,
    TrueUP0D,
    TrueUP1D,
    pyHigherLengthUP1D,
    pyHigherNumberOfTurnsUP1D,
    pyUEqualsUP0D,
    pyVertexNatureUP0D,
)
from linework.freestyle.types import Operators
from linework.style import fastsplit, operators, pieces
from linework.style.context import StyleContext, using_context
from linework.style.curve import _PointSequence, _sample
from linework.viewmap import nature as N
from linework.viewmap.build import build_viewmap


@pytest.fixture(scope="module")
def torus_vm():
    t = trimesh.creation.torus(1.0, 0.35, major_sections=48, minor_sections=24)
    return build_viewmap(make_scene([inline(t, "torus")], eye=(2.5, -3.5, 3.0), smooth=True))


def chains_of(vm):
    """The visible silhouette chains of ``vm`` (a fresh context each time)."""
    ctx = StyleContext(vm)
    with using_context(ctx):
        Operators.select(QuantitativeInvisibilityUP1D(0))
        Operators.bidirectional_chain(
            ChainSilhouetteIterator(), NotUP1D(QuantitativeInvisibilityUP1D(0))
        )
    return ctx, list(ctx.chains)


def split(vm, monkeypatch, args, general, op="sequential_split"):
    """The chains ``op`` makes, by the array path or (``general``) the general one."""
    with monkeypatch.context() as m:
        if general:
            m.setattr(fastsplit, f"{op}_arrays", lambda *a: None)
        ctx, _ = chains_of(vm)
        with using_context(ctx):
            getattr(Operators, op)(*args)
    out = []
    for c in ctx.chains:
        q = c._sequence()
        out.append((q.a, q.b, q.t, q.abscissa, (c.id.first, c.id.second), c._edges, c._nature))
    return out


def assert_same_pieces(fast, slow):
    assert len(fast) == len(slow)
    for p, q in zip(fast, slow, strict=True):
        for x, y in zip(p[:4], q[:4], strict=True):
            assert x.dtype == y.dtype and np.array_equal(x, y)  # bit for bit, not close
        assert p[4:] == q[4:]


def test_restarting_cumsum_is_each_pieces_own_cumsum():
    rng = np.random.default_rng(3)
    counts = np.array([0, 1, 2, 3, 5, 1, 0, 40, 2, 300, 7, 1000, 2])
    starts = np.cumsum(counts) - counts
    n_seg = int(counts.sum()) - 1
    # zero-length segments among lengths of very different sizes
    d = rng.exponential(1.0, n_seg) * rng.choice([0.0, 1e-3, 1.0, 1e3], n_seg)
    out = pieces.restarting_cumsum(d, starts, counts)
    for s, c in zip(starts.tolist(), counts.tolist(), strict=True):
        if c:
            assert np.array_equal(out[s : s + c], np.r_[0.0, np.cumsum(d[s : s + c - 1])])
    one = np.ones(1, np.int64)
    assert pieces.restarting_cumsum(np.zeros(0), one * 0, one).tolist() == [0.0]


@pytest.mark.parametrize("step", [2.0, 0.7, 0.1, 1e3])
def test_sampled_pieces_are_each_curve_sampled_alone(torus_vm, step):
    _, chains = chains_of(torus_vm)
    seqs = [c._sequence() for c in chains if len(c) >= 2]
    # pieces of pieces too: points inside FEdges, and a piece starting at an inner point
    inner = [_PointSequence(torus_vm, *_sample(torus_vm, q.a, q.b, q.t, q.abscissa, 1.3))
             for q in seqs[:4]]  # fmt: skip
    seqs += [_PointSequence(torus_vm, q.a[3:9], q.b[3:9], q.t[3:9]) for q in inner]
    a, b, t = (np.concatenate([getattr(q, k) for q in seqs]) for k in "abt")
    many = pieces.Pieces(torus_vm, a, b, t, [len(q) for q in seqs])
    out = pieces.sample_pieces(many, step)
    assert len(out) == len(seqs)
    for k, q in enumerate(seqs):
        lo, hi = out.starts[k], out.ends[k]
        want = _sample(torus_vm, q.a, q.b, q.t, q.abscissa, step)
        for got, exp in zip((out.a[lo:hi], out.b[lo:hi], out.t[lo:hi]), want, strict=True):
            assert np.array_equal(got, exp)


def test_extra_sample_count_is_numpys_arange_length():
    rng = np.random.default_rng(5)
    for step in (2.0, 0.7, 0.1, 3.3):
        totals = np.r_[rng.uniform(0, 50, 2000), step * np.arange(0, 30), step * 0.999999, 0.0]
        n = np.ceil((totals - step) / step)
        n = np.where(n > 0, n, 0).astype(np.int64)
        assert n.tolist() == [len(np.arange(step, x, step)) for x in totals]
        # one arange holds every shorter one's values
        master = np.arange(step, totals.max(), step)
        for x in totals[:50]:
            short = np.arange(step, x, step)
            assert np.array_equal(master[: len(short)], short)


@pytest.mark.parametrize("step", [4.0, 0.3])
def test_primed_point_sequences_are_what_each_chain_samples(torus_vm, step):
    _, chains = chains_of(torus_vm)
    _, primed = chains_of(torus_vm)
    pieces.prime_point_sequences(primed, step)
    assert all(c._has_point_sequence(step) for c in primed if len(c) >= 2)
    for c, p in zip(chains, primed, strict=True):
        want, got = c._point_sequence(step), p._point_sequence(step)
        for k in "abt":
            assert np.array_equal(getattr(got, k), getattr(want, k))
        assert np.array_equal(got.abscissa, want.abscissa)
        assert np.array_equal(p._sequence().abscissa, c._sequence().abscissa)
    # a chain that grows afterwards samples itself again
    p = primed[0]
    p.push_viewedge_back(*p.viewedges[0])
    assert not p._has_point_sequence(step)
    pieces.prime_point_sequences([], step)  # nothing to do


@pytest.mark.parametrize("pred", [pyHigherLengthUP1D(40), NotUP1D(pyHigherLengthUP1D(100)),
                                  pyHigherNumberOfTurnsUP1D(2, 0.3), TrueUP1D()])  # fmt: skip
def test_select_over_chains_at_once_equals_calling_the_predicate(torus_vm, monkeypatch, pred):
    def selected(pieces_too):
        ctx, _ = chains_of(torus_vm)
        with using_context(ctx):
            # pieces of pieces as well as whole chains
            Operators.recursive_split(pyInverseCurvature2DAngleF0D(), pyHigherLengthUP1D(60), 2)
            before = list(ctx.chains)
            with monkeypatch.context() as m:
                if not pieces_too:
                    m.setattr(operators, "_chains_where", lambda *a: None)
                Operators.select(pred)
        return [before.index(c) for c in ctx.active], len(before)

    fast, n = selected(True)
    slow, _ = selected(False)
    assert fast == slow and n > len(chains_of(torus_vm)[1])
    assert isinstance(pred, TrueUP1D) or 0 < len(fast) < n  # it chose


TVERTEX, NON_T = pyVertexNatureUP0D(N.T_VERTEX), pyVertexNatureUP0D(N.NON_T_VERTEX)


@pytest.mark.parametrize("preds", [[TVERTEX], [TVERTEX, TVERTEX], [NON_T, TVERTEX], [TrueUP0D()],
                                   [FalseUP0D()], [pyUEqualsUP0D(0.5, 0.2)],
                                   [TrueUP0D(), pyUEqualsUP0D(0.3, 0.1)]])  # fmt: skip
def test_sequential_split_at_once_equals_chain_by_chain(torus_vm, monkeypatch, preds):
    for sampling in (10, 0, 2.5):
        args = [*preds, sampling]
        fast = split(torus_vm, monkeypatch, args, False, "sequential_split")
        slow = split(torus_vm, monkeypatch, args, True, "sequential_split")
        assert_same_pieces(fast, slow)
    assert len(fast) >= len(chains_of(torus_vm)[1])


def test_curve_points_are_each_curves_own_sequence(torus_vm):
    from linework.style.curve import Chain
    from linework.style.elements import ViewEdge

    _, chains = chains_of(torus_vm)
    chains[1]._sequence()  # one made already
    lone = Chain()  # a chain of one ViewEdge of one SVertex, and an empty one
    lone._vm, lone._svs = torus_vm, [int(torus_vm.polyline_svertices[0])]
    single = Chain()
    single.push_viewedge_back(ViewEdge(torus_vm, 0), True)
    cut = Chain(chains[0])
    cut._a, cut._b, cut._t = [3, 4], [4, 5], [0.25, 0.5]  # a piece: its own points
    curves = [*chains, lone, Chain(), single, cut, chains[2]]
    a, b, t, counts = pieces.curve_points(curves)
    assert not chains[0]._has_sequence()  # fresh chains read all together, nothing kept
    want = [c._sequence() for c in curves]
    assert counts.tolist() == [len(q) for q in want]
    for got, k in zip((a, b, t), "abt", strict=True):
        exp = np.concatenate([getattr(q, k) for q in want])
        assert got.dtype == exp.dtype and np.array_equal(got, exp)
