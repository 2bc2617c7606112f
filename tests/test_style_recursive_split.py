"""``Operators.recursive_split`` over all chains at once (linework.style.fastrecursive) against
chain by chain: the same pieces to the last bit, in the same order."""

import numpy as np
import pytest
import trimesh

from conftest import inline, make_scene
from linework.freestyle.chainingiterators import ChainSilhouetteIterator
from linework.freestyle.functions import (
    Curvature2DAngleF0D,
    GetProjectedXF0D,
    GetProjectedYF0D,
    pyCurvilinearLengthF0D,
    pyInverseCurvature2DAngleF0D,
)
from linework.freestyle.predicates import (
    FalseUP0D,
    FalseUP1D,
    NotUP1D,
    QuantitativeInvisibilityUP1D,
    TrueUP0D,
    TrueUP1D,
    pyHigherCurvature2DAngleUP0D,
    pyHigherLengthUP1D,
    pyHigherNumberOfTurnsUP1D,
    pyParameterUP0D,
    pyParameterUP0DGoodOne,
    pyUEqualsUP0D,
    pyVertexNatureUP0D,
)
from linework.freestyle.types import Operators, UnaryFunction0DDouble
from linework.style import fastrecursive, operators
from linework.style.context import StyleContext, using_context
from linework.style.curve import Chain, _sample
from linework.style.elements import Id
from linework.viewmap import nature as N
from linework.viewmap.build import build_viewmap


@pytest.fixture(scope="module")
def torus_vm():
    t = trimesh.creation.torus(1.0, 0.35, major_sections=48, minor_sections=24)
    return build_viewmap(make_scene([inline(t, "torus")], eye=(2.5, -3.5, 3.0), smooth=True))


def silhouette_chains(vm):
    ctx = StyleContext(vm)
    with using_context(ctx):
        Operators.select(QuantitativeInvisibilityUP1D(0))
        Operators.bidirectional_chain(
            ChainSilhouetteIterator(), NotUP1D(QuantitativeInvisibilityUP1D(0))
        )
    return list(ctx.chains)


def chain_of(vm, a, b, t, like=None):
    c = Chain(Id(like.id) if like is not None else Id(7, 0))
    c._vm = vm
    if like is not None:
        c._edges, c._nature = list(like._edges), like._nature
    c._a, c._b, c._t = list(map(int, a)), list(map(int, b)), list(map(float, t))
    return c


def random_chains(vm, seed):
    """Chains of random points of ``vm`` (zigzags, with repeated points, points at and
    between SVertices, empty and one-point chains), and pieces of its silhouette chains
    resampled at random steps (points inside FEdges, as split chains have them)."""
    rng = np.random.default_rng(seed)
    n_sv = len(vm.sv_point2d)
    out = [chain_of(vm, [], [], []), chain_of(vm, [3], [-1], [0.0])]
    for _ in range(25):
        m = int(rng.integers(0, 25))
        a = rng.integers(0, n_sv, m)
        b = rng.integers(0, n_sv, m)
        t = rng.choice([0.0, 1.0, 0.5, 0.25], m) * rng.integers(0, 2, m)
        t = np.where(rng.random(m) < 0.5, t, rng.random(m))
        dup = rng.random(m) < 0.15  # a point where the previous one is
        for name in ("a", "b", "t"):
            arr = locals()[name]
            arr[1:][dup[1:]] = arr[:-1][dup[1:]]
        out.append(chain_of(vm, a, b, t))
    for c in silhouette_chains(vm):
        q = c._sequence()
        if len(q) < 2:
            out.append(c)
            continue
        a, b, t = _sample(vm, q.a, q.b, q.t, q.abscissa, float(rng.uniform(0.5, 6.0)))
        lo = int(rng.integers(0, len(a) // 3 + 1))
        hi = int(rng.integers(lo + 1, len(a) + 1))
        out.append(chain_of(vm, a[lo:hi], b[lo:hi], t[lo:hi], like=c))
        out.append(c)
    return out


def pieces_of(vm, make, args, monkeypatch, fast):
    """What recursive_split makes of the chains ``make()`` gives, by the array path or the
    chain-by-chain one: per piece its points, abscissae, id, ViewEdges and nature, or the
    index of the chain it is when kept whole."""
    chains = make()
    ctx = StyleContext(vm)
    ctx.active, ctx.active_kind, ctx.chains = list(chains), "chains", list(chains)
    with monkeypatch.context() as m:
        if not fast:
            m.setattr(fastrecursive, "recursive_split_arrays", lambda *a: None)
            m.setattr(operators, "_stop_all", lambda *a: None)
        with using_context(ctx):
            Operators.recursive_split(*args)
    out = []
    for c in ctx.chains:
        kept = [k for k, d in enumerate(chains) if d is c]
        q = c._sequence()
        out.append((kept, q.a, q.b, q.t, q.abscissa, (c.id.first, c.id.second), c._edges,
                    c._nature, type(c)))  # fmt: skip
    return out


def assert_same(fast, slow):
    assert len(fast) == len(slow)
    for p, q in zip(fast, slow, strict=True):
        assert p[0] == q[0]
        for x, y in zip(p[1:5], q[1:5], strict=True):
            assert x.dtype == y.dtype and np.array_equal(x, y)  # bit for bit, not close
        assert p[5:] == q[5:]


FUNCS = [pyInverseCurvature2DAngleF0D(), Curvature2DAngleF0D(), GetProjectedXF0D(),
         GetProjectedYF0D(), pyCurvilinearLengthF0D()]  # fmt: skip
PRED0 = [None, pyParameterUP0D(0.2, 0.8), pyParameterUP0DGoodOne(0.3, 0.9), TrueUP0D(),
         FalseUP0D(), pyHigherCurvature2DAngleUP0D(0.4), pyVertexNatureUP0D(N.S_VERTEX),
         pyUEqualsUP0D(0.5, 0.4)]  # fmt: skip
PRED1 = [NotUP1D(pyHigherLengthUP1D(30)), NotUP1D(pyHigherNumberOfTurnsUP1D(2, 0.4)),
         FalseUP1D(), TrueUP1D(), pyHigherLengthUP1D(200)]  # fmt: skip


@pytest.mark.parametrize("seed", range(8))
def test_random_chains_split_as_chain_by_chain(torus_vm, monkeypatch, seed):
    func = FUNCS[seed % len(FUNCS)]
    pred0 = PRED0[seed % len(PRED0)]
    pred1 = PRED1[seed % 3]  # (never-stopping FalseUP1D without fine sampling: deep, not slow)
    sampling = [2.0, 0.0, 5.0, 0.7][seed % 4]
    args = (func, pred1, sampling) if pred0 is None else (func, pred0, pred1, sampling)
    fast = pieces_of(torus_vm, lambda: random_chains(torus_vm, seed), args, monkeypatch, True)
    slow = pieces_of(torus_vm, lambda: random_chains(torus_vm, seed), args, monkeypatch, False)
    assert_same(fast, slow)
    # the chains were cut (some several times over), and some were kept whole
    n_chains = len(random_chains(torus_vm, seed))
    if isinstance(pred0, FalseUP0D):
        assert len(fast) == n_chains  # nowhere to cut
    else:
        assert len(fast) > n_chains + 4
    assert any(p[0] for p in fast)


@pytest.mark.parametrize("pred1", PRED1)
def test_every_stopping_predicate_on_the_silhouettes(torus_vm, monkeypatch, pred1):
    for pred0 in (None, pyParameterUP0D(0.2, 0.8)):
        for sampling in (2.0, 0.0):
            args = [pyInverseCurvature2DAngleF0D(), pred0, pred1, sampling]
            args = [a for a in args if a is not None]
            make = lambda: silhouette_chains(torus_vm)  # noqa: E731
            fast = pieces_of(torus_vm, make, args, monkeypatch, True)
            assert_same(fast, pieces_of(torus_vm, make, args, monkeypatch, False))


def test_split_depth_is_limited_as_chain_by_chain(torus_vm, monkeypatch):
    args = (pyInverseCurvature2DAngleF0D(), FalseUP1D(), 5.0)
    make = lambda: random_chains(torus_vm, 5)  # noqa: E731
    whole = pieces_of(torus_vm, make, args, monkeypatch, True)
    for depth in (0, 1, 3):
        monkeypatch.setattr(operators, "MAX_SPLIT_DEPTH", depth)
        fast = pieces_of(torus_vm, make, args, monkeypatch, True)
        assert_same(fast, pieces_of(torus_vm, make, args, monkeypatch, False))
        # depth d cuts a chain into at most 2 ** (d + 1) pieces
        assert len(make()) < len(fast) <= (2 ** (depth + 1)) * len(make())
        assert len(fast) < len(whole)


def test_a_cut_at_the_start_keeps_the_first_vertex(torus_vm, monkeypatch):
    """Three points at one place, then a zigzag: the flattest point is the third, at
    abscissa 0, and the first half still holds the first vertex (and the cut point)."""
    zigzag = [40, 41, 42, 43, 44, 45, 46]
    make = lambda: [chain_of(torus_vm, [40, 40] + zigzag, [41] * 9, [0.0] * 9)]  # noqa: E731
    args = (Curvature2DAngleF0D(), FalseUP1D(), 0.0)
    fast = pieces_of(torus_vm, make, args, monkeypatch, True)
    assert_same(fast, pieces_of(torus_vm, make, args, monkeypatch, False))
    assert fast[0][1].tolist() == [40, 40] and fast[0][4].tolist() == [0.0, 0.0]


def test_empty_and_one_point_chains_are_kept(torus_vm, monkeypatch):
    def make():
        return [chain_of(torus_vm, [], [], []), chain_of(torus_vm, [5], [-1], [0.0]),
                chain_of(torus_vm, [5, 9], [9, 11], [0.0, 1.0])]  # fmt: skip

    for sampling in (0.0, 2.0):
        args = (pyInverseCurvature2DAngleF0D(), FalseUP1D(), sampling)
        fast = pieces_of(torus_vm, make, args, monkeypatch, True)
        assert_same(fast, pieces_of(torus_vm, make, args, monkeypatch, False))
        # (two points are cut only once sampled: one is the cut point)
        assert [p[0] for p in fast[:2]] == [[0], [1]]
        assert len(fast) == 3 if sampling == 0 else len(fast) > 3
    assert pieces_of(torus_vm, list, args, monkeypatch, True) == []


class UserAngle(UnaryFunction0DDouble):
    def __init__(self):
        self.f = pyInverseCurvature2DAngleF0D()
        self.calls = []

    def __call__(self, it):
        self.calls.append(it._k)
        return self.f(it)


def test_a_users_function_is_called_as_chain_by_chain(torus_vm, monkeypatch):
    """A function linework cannot look inside takes the chain-by-chain path (only the
    built-in stopping predicate is asked about all chains at once): same calls, same
    order, same pieces."""
    make = lambda: random_chains(torus_vm, 2)[:16]  # noqa: E731
    runs = []
    for fast in (True, False):
        f = UserAngle()
        args = (f, NotUP1D(pyHigherLengthUP1D(40)), 5.0)
        runs.append((pieces_of(torus_vm, make, args, monkeypatch, fast), f.calls))
    assert_same(runs[0][0], runs[1][0])
    assert runs[0][1] == runs[1][1] and len(runs[0][1]) > 100
    assert fastrecursive.recursive_split_arrays(make(), UserAngle(), None, TrueUP1D(), 2.0,
                                                64) is None  # fmt: skip


def test_chains_of_no_view_map_take_the_general_path(torus_vm):
    split = fastrecursive.recursive_split_arrays
    assert split([Chain()], pyInverseCurvature2DAngleF0D(), None, TrueUP1D(), 2.0, 64) is None


def test_first_of_equal_minima_as_argmin():
    values = np.array([3.0, 1.0, 1.0, 0.5, 0.5, np.nan, 2.0, np.nan, -np.inf, 4.0])
    piece = np.array([0, 0, 0, 1, 1, 1, 2, 2, 2, 5])
    pieces, at = fastrecursive._first_minima(values, piece)
    assert pieces.tolist() == [0, 1, 2, 5]
    want = [np.argmin(values[piece == p]) + np.flatnonzero(piece == p)[0] for p in (0, 1, 2, 5)]
    assert at.tolist() == want == [1, 5, 7, 9]
    empty = np.zeros(0, np.int64)
    assert [len(x) for x in fastrecursive._first_minima(np.zeros(0), empty)] == [0, 0]
