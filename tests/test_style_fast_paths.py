"""Fast paths of built-in operators, predicates and shaders against the slow general path.

A style module written with user-defined classes (which linework cannot look inside) takes the
general, one-element-at-a-time path; the same module with the built-ins takes the vectorised
one. Both must draw the same strokes.
"""

import numpy as np
import pytest
import trimesh

from conftest import inline, make_scene
from linework.style.runner import run_style_modules
from linework.viewmap.build import build_viewmap


@pytest.fixture(scope="module")
def torus_vm():
    t = trimesh.creation.torus(1.0, 0.35, major_sections=64, minor_sections=32)
    return build_viewmap(make_scene([inline(t, "torus")], eye=(2.5, -3.5, 3.0), smooth=True))


def run(vm, source, tmp_path, name):
    path = tmp_path / f"{name}.py"
    path.write_text(source)
    layers, _ = run_style_modules(vm, [str(path)])
    return [s for layer in layers for s in layer.strokes]


def same_strokes(a, b):
    assert len(a) == len(b) > 0
    for s, t in zip(a, b, strict=True):
        assert np.array_equal(s.points, t.points)
        assert np.array_equal(s.visible_array, t.visible_array)
        assert np.array_equal(s.color_array, t.color_array)


HEAD = """
import math
from freestyle.chainingiterators import ChainSilhouetteIterator
from freestyle.functions import Curvature2DAngleF0D, GetZF1D, MaterialF0D
from freestyle.predicates import (NotUP1D, QuantitativeInvisibilityUP1D, TrueUP1D,
                                  pyHigherLengthUP1D, pyParameterUP0D, pyZBP1D)
from freestyle.shaders import pyHLRShader, pyMaterialColorShader, SamplingShader
from freestyle.types import (BinaryPredicate1D, Operators, UnaryFunction0DDouble,
                             UnaryPredicate0D, UnaryPredicate1D)

class UserAngle(UnaryFunction0DDouble):
    def __init__(self):
        UnaryFunction0DDouble.__init__(self)
        self.f = Curvature2DAngleF0D()
    def __call__(self, it):
        return math.pi - self.f(it)

class UserParameter(UnaryPredicate0D):
    def __init__(self, lo, hi):
        UnaryPredicate0D.__init__(self)
        self.p = pyParameterUP0D(lo, hi)
    def __call__(self, it):
        return self.p(it)

# Slow1D and Slow0D: any predicate, hidden from linework's fast paths
class Slow1D(UnaryPredicate1D):
    def __init__(self, p):
        UnaryPredicate1D.__init__(self)
        self.p = p
    def __call__(self, inter):
        return self.p(inter)

class Slow0D(UnaryPredicate0D):
    def __init__(self, p):
        UnaryPredicate0D.__init__(self)
        self.p = p
    def __call__(self, it):
        return self.p(it)

class UserZ(BinaryPredicate1D):
    def __init__(self):
        BinaryPredicate1D.__init__(self)
        self.f = GetZF1D()
    def __call__(self, a, b):
        return self.f(a) > self.f(b)
"""

SPLIT = HEAD + """
Operators.select(QuantitativeInvisibilityUP1D(0))
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(QuantitativeInvisibilityUP1D(0)))
Operators.recursive_split(@FUNC@, @PRED@, pyHigherLengthUP1D(40), 2)
Operators.sort(@SORT@)
Operators.create(TrueUP1D(), [SamplingShader(3)])
"""


def test_recursive_split_and_sort_fast_paths_equal_the_general_path(torus_vm, tmp_path):
    from linework.freestyle.functions import Curvature2DAngleF0D, pyInverseCurvature2DAngleF0D

    assert pyInverseCurvature2DAngleF0D is not None and Curvature2DAngleF0D is not None
    fast = run(torus_vm, SPLIT.replace("@FUNC@", "pyInverseCurvature2DAngleF0D()")
               .replace("@PRED@", "pyParameterUP0D(0.2, 0.8)").replace("@SORT@", "pyZBP1D()")
               .replace("Curvature2DAngleF0D, ", "Curvature2DAngleF0D, "
                        "pyInverseCurvature2DAngleF0D, "), tmp_path, "fast")  # fmt: skip
    slow = run(torus_vm, SPLIT.replace("@FUNC@", "UserAngle()")
               .replace("@PRED@", "UserParameter(0.2, 0.8)").replace("@SORT@", "UserZ()"),
               tmp_path, "slow")  # fmt: skip
    assert len(fast) > 6  # the torus's lines were split
    same_strokes(fast, slow)


SHADE = HEAD + """
import numpy as np
from freestyle.types import StrokeShader, Nature
from freestyle.types import Interface0DIterator

class UserMaterial(StrokeShader):
    def shade(self, stroke):
        f = MaterialF0D()
        it = Interface0DIterator(stroke)
        rgb = np.array([np.asarray(f(it).diffuse)[:3] for _ in it])
        stroke.color_array[:] = pyMaterialColorShader(50)._adjust(rgb)

class UserHLR(StrokeShader):
    def shade(self, stroke):
        if len(stroke) < 4:
            return
        vs = list(stroke)
        visible = None
        for k in range(len(vs) - 1):
            if visible is None or int(vs[k].nature) & int(Nature.VIEW_VERTEX):
                fe = vs[k].get_fedge(vs[k + 1])
                if fe is not None:
                    visible = fe.viewedge.qi == 0
            if visible is not None:
                stroke.visible_array[k] = visible

Operators.select(TrueUP1D())
Operators.bidirectional_chain(ChainSilhouetteIterator(False))
Operators.create(TrueUP1D(), [SamplingShader(4), @MATERIAL@, @HLR@])
"""


def test_material_and_hlr_shaders_equal_their_vertex_by_vertex_versions(torus_vm, tmp_path):
    fast = run(torus_vm, SHADE.replace("@MATERIAL@", "pyMaterialColorShader(50)")
               .replace("@HLR@", "pyHLRShader()"), tmp_path, "fast")  # fmt: skip
    slow = run(torus_vm, SHADE.replace("@MATERIAL@", "UserMaterial()")
               .replace("@HLR@", "UserHLR()"), tmp_path, "slow")  # fmt: skip
    assert any(not s.visible_array.all() for s in fast)  # hidden parts were found
    same_strokes(fast, slow)


@pytest.mark.parametrize("integration", ["MEAN", "MIN", "MAX", "FIRST", "LAST", "VARIANCE"])
def test_view_map_density_over_many_viewedges_equals_one_at_a_time(torus_vm, integration):
    from linework.freestyle.functions import (
        GetCompleteViewMapDensityF1D,
        GetDirectionalViewMapDensityF1D,
    )
    from linework.freestyle.types import IntegrationType
    from linework.style.elements import ViewEdge

    kind = getattr(IntegrationType, integration)
    idx = np.arange(torus_vm.n_viewedges)
    funcs = (GetCompleteViewMapDensityF1D(1, kind), GetDirectionalViewMapDensityF1D(2, 0, kind))
    for func in funcs:
        many = func._viewedge_values(torus_vm, idx)
        one = np.array([func(ViewEdge(torus_vm, int(i))) for i in idx])
        assert np.allclose(many, one, rtol=1e-12, atol=1e-15)
        assert many.std() > 0  # densities differ along the torus
    assert len(GetCompleteViewMapDensityF1D(0)._viewedge_values(torus_vm, idx[:0])) == 0


def test_density_predicates_select_the_same_viewedges_at_once(torus_vm, tmp_path):
    module = HEAD + """
from freestyle.predicates import pyHighViewMapDensityUP1D, pyLowDirectionalViewMapDensityUP1D

Operators.select(@A@)
Operators.select(@B@)
Operators.bidirectional_chain(ChainSilhouetteIterator(False))
Operators.create(TrueUP1D(), [])
"""
    # thresholds inside the spread of the torus's densities: some edges pass, some do not
    a, b = "pyHighViewMapDensityUP1D(0.17, 2)", "pyLowDirectionalViewMapDensityUP1D(0.06, 1, 2)"
    fast = run(torus_vm, module.replace("@A@", a).replace("@B@", b), tmp_path, "fast")
    slow = run(torus_vm, module.replace("@A@", f"Slow1D({a})").replace("@B@", f"Slow1D({b})"),
               tmp_path, "slow")  # fmt: skip
    same_strokes(fast, slow)
    everything = run(torus_vm, module.replace("@A@", "TrueUP1D()").replace("@B@", "TrueUP1D()"),
                     tmp_path, "all")  # fmt: skip
    drawn = sum(s.length_2d for s in fast)
    assert 0 < drawn < 0.9 * sum(s.length_2d for s in everything)


def test_predicate_chaining_with_an_array_predicate_equals_calling_it(torus_vm, tmp_path):
    module = HEAD + """
from freestyle.chainingiterators import ChainPredicateIterator
from freestyle.predicates import AndUP1D, TrueBP1D, pyHighViewMapDensityUP1D

Operators.select(QuantitativeInvisibilityUP1D(0))
upred = @U@
Operators.bidirectional_chain(ChainPredicateIterator(upred, TrueBP1D()),
                              NotUP1D(QuantitativeInvisibilityUP1D(0)))
Operators.create(TrueUP1D(), [])
"""
    u = "AndUP1D(QuantitativeInvisibilityUP1D(0), pyHighViewMapDensityUP1D(0.17, 2))"
    fast = run(torus_vm, module.replace("@U@", u), tmp_path, "fast")
    slow = run(torus_vm, module.replace("@U@", f"Slow1D({u})"), tmp_path, "slow")
    same_strokes(fast, slow)


@pytest.mark.parametrize("form", ["one", "two"])
def test_sequential_split_at_back_t_vertices_over_all_chains_equals_calling_it(torus_vm,
                                                                              tmp_path, form):
    """pyBackTVertexUP0D (a point's QI comes from the FEdge before it on its own chain): all
    chains' points at once against the predicate asked point by point."""
    module = HEAD + """
from freestyle.predicates import pyBackTVertexUP0D, pyVertexNatureUP0D
from freestyle.types import Nature

Operators.bidirectional_chain(ChainSilhouetteIterator(False))
Operators.sequential_split(@SPLIT@)
Operators.create(TrueUP1D(), [])
"""
    start, stop = "pyVertexNatureUP0D(Nature.T_VERTEX)", "pyBackTVertexUP0D()"
    fast_args = stop if form == "one" else f"{start}, {stop}, 3.0"
    slow_args = f"Slow0D({stop})" if form == "one" else f"Slow0D({start}), Slow0D({stop}), 3.0"
    fast = run(torus_vm, module.replace("@SPLIT@", fast_args), tmp_path, "fast")
    slow = run(torus_vm, module.replace("@SPLIT@", slow_args), tmp_path, "slow")
    whole = run(torus_vm, module.replace("Operators.sequential_split(@SPLIT@)", ""), tmp_path, "w")
    assert len(fast) > len(whole)  # the hidden lines' T-vertices cut them
    same_strokes(fast, slow)


@pytest.mark.parametrize("form", ["one", "two"])
def test_sequential_split_with_nature_predicates_equals_calling_them(torus_vm, tmp_path, form):
    module = HEAD + """
from freestyle.predicates import pyVertexNatureUP0D
from freestyle.types import Nature

Operators.select(QuantitativeInvisibilityUP1D(0))
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(QuantitativeInvisibilityUP1D(0)))
Operators.sequential_split(@SPLIT@)
Operators.create(TrueUP1D(), [])
"""
    start = "pyVertexNatureUP0D(Nature.T_VERTEX)"
    stop = "pyVertexNatureUP0D(Nature.VIEW_VERTEX)"
    fast_args = start if form == "one" else f"{start}, {stop}, 2.0"
    slow_args = f"Slow0D({start})" if form == "one" else f"Slow0D({start}), Slow0D({stop}), 2.0"
    fast = run(torus_vm, module.replace("@SPLIT@", fast_args), tmp_path, "fast")
    slow = run(torus_vm, module.replace("@SPLIT@", slow_args), tmp_path, "slow")
    whole = run(torus_vm, module.replace("Operators.sequential_split(@SPLIT@)", ""), tmp_path, "w")
    assert len(fast) > len(whole)  # the torus's T-vertices cut its lines
    same_strokes(fast, slow)


def test_diffusion_equals_moving_the_vertices_one_after_the_other(torus_vm, tmp_path):
    # Blender's pyDiffusion2Shader: each pass moves the vertices in turn, each one's angle
    # measured with those before it moved already
    module = HEAD + """
import numpy as np
from freestyle.functions import Normal2DF0D
from freestyle.shaders import pyDiffusion2Shader
from freestyle.types import Interface0DIterator, StrokeShader

class Slow(StrokeShader):
    def shade(self, stroke):
        normal, angle = Normal2DF0D(), Curvature2DAngleF0D()
        for _ in range(1, 6):
            it = Interface0DIterator(stroke)
            for v in it:
                v.point = np.asarray(v.point) + np.asarray(normal(it)) * 0.25 * angle(it)
            stroke.update_length()

Operators.select(QuantitativeInvisibilityUP1D(0))
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(QuantitativeInvisibilityUP1D(0)))
Operators.create(TrueUP1D(), [SamplingShader(2), @D@])
"""
    fast = run(torus_vm, module.replace("@D@", "pyDiffusion2Shader(0.25, 6)"), tmp_path, "f")
    slow = run(torus_vm, module.replace("@D@", "Slow()"), tmp_path, "s")
    plain = run(torus_vm, module.replace(", @D@", ""), tmp_path, "p")
    assert len(fast) == len(slow) > 0
    moved = max(np.abs(a.points - b.points).max() for a, b in zip(fast, plain, strict=True))
    assert moved > 0.01
    for a, b in zip(fast, slow, strict=True):
        # arccos is steep near straight runs (cos ~ 1): rounding the cosine differently moves
        # the angle by ~1e-8
        assert np.abs(a.points - b.points).max() < 1e-6


def test_every_array_form_0d_predicate_equals_its_call(torus_vm):
    """``_holds`` (all points at once) against ``__call__`` (one point) on sampled chains."""
    from linework.freestyle import predicates as P
    from linework.freestyle.functions import _Geom
    from linework.freestyle.types import Nature
    from linework.style.curve import Chain
    from linework.style.iterators import Interface0DIterator
    from linework.style.operators import _points_of

    preds = [P.TrueUP0D(), P.FalseUP0D(), P.pyHigherCurvature2DAngleUP0D(0.05),
             P.pyUEqualsUP0D(0.5, 0.3), P.pyVertexNatureUP0D(Nature.T_VERTEX),
             P.pyVertexNatureUP0D(Nature.VIEW_VERTEX | Nature.CUSP), P.pyBackTVertexUP0D(),
             P.pyParameterUP0DGoodOne(0.2, 0.7), P.pyParameterUP0D(0.1, 0.9)]  # fmt: skip
    assert all(hasattr(p, "_holds") for p in preds)
    seen = {type(p).__name__: 0 for p in preds}
    for e in range(torus_vm.n_viewedges):
        chain = Chain._from_edges(torus_vm, [(e, True)])
        for sampling in (0.0, 3.0):
            seq = _points_of(chain, sampling)
            k = np.arange(len(seq))
            for p in preds:
                fast = p._holds(_Geom(seq), k)
                slow = [bool(p(Interface0DIterator(seq, position=int(i)))) for i in k]
                assert fast.tolist() == slow, type(p).__name__
                seen[type(p).__name__] += int(fast.sum())
    # each predicate held somewhere and (but for TrueUP0D) failed somewhere
    assert all(seen[n] > 0 for n in seen if n != "FalseUP0D"), seen


def _smooth_by_gathers(shader, strokes):
    """SmoothingShader.shade_many as first written: each iteration over the moving vertices
    alone (gathers), the weights multiplied in, one complex filter: the reference the slice
    form must equal bit for bit."""
    from scipy.signal import lfilter

    from linework.freestyle.shaders import _stop

    fp = shader._fp
    lengths = np.array([len(p) for p in strokes], np.int64)
    ends = np.cumsum(lengths)
    starts = ends - lengths
    q = np.concatenate(strokes)
    n_all = len(q)
    moving = np.ones(n_all, bool)
    moving[starts] = moving[ends - 1] = False
    idx = np.flatnonzero(moving)
    run = np.repeat(np.arange(len(strokes)), lengths)[idx]
    moves_normal = np.repeat(lengths > 4, lengths)[idx]
    starts_next = np.zeros(len(idx), bool)
    starts_next[np.searchsorted(idx, starts + 1)] = True
    horizon = int(np.ceil(np.log(1e-17) / np.log(fp)))
    pos = idx + run * horizon
    padded = np.zeros(int(pos[-1]) + 1, complex)
    prev_i, next_i = idx - 1, idx + 1
    first_of = starts[np.searchsorted(starts, idx, side="right") - 1]
    z = q[:, 0] + 1j * q[:, 1]
    k = np.zeros(n_all)
    for _ in range(shader._iterations):
        edge = z[1:] - z[:-1]
        length = np.abs(edge)
        unit = edge / np.where(length > 0, length, 1.0)
        lba, lbc = length[prev_i], length[idx]
        uba, ubc = -unit[prev_i], unit[idx]
        perp = 1j * (ubc - uba)
        lp = np.abs(perp)
        normal = perp / np.where(lp > 0, lp, 1.0)
        bend = ((uba + ubc) * normal.conjugate()).real
        den = 0.5 * lba + lbc
        k_in = np.where(lba + lbc > 1e-12, bend / np.where(den != 0, den, 1.0), bend)
        k[idx] = k_in
        k[starts] = k[starts + 1]
        k[ends - 1] = k[ends - 2]
        dc1, dc2 = k_in - k[prev_i], k_in - k[next_i]
        move = shader._fc * k_in * _stop(k_in, shader._an) + shader._fcd * (
            _stop(dc1, shader._ac) * dc1 + _stop(dc2, shader._ac) * dc2
        )
        m = z[idx] + np.where(moves_normal, move, 0.0) * normal
        c = (1.0 - 2.0 * fp) * m + fp * z[next_i]
        c[starts_next] += fp * z[first_of[starts_next]]
        padded[pos] = c
        z[idx] = lfilter([1.0], [1.0, -fp], padded)[pos]
    out = np.stack([z.real, z.imag], axis=-1)
    return q + shader._carricature * (out - q)


@pytest.mark.parametrize("args", [(300, 0.05, 0, 0.2, 0, 0, 0, 0.5), (100, 0.1, 0, 0.2, 0, 0, 0, 1),
                                  (40, 0.2, 0.3, 0.1, 0.0, 2.0, 1.5, 1.5)])  # fmt: skip
@pytest.mark.parametrize("degenerate", [False, True])
def test_smoothing_over_slices_equals_the_gathers_bit_for_bit(args, degenerate):
    from linework.freestyle.shaders import SmoothingShader
    from linework.style.curve import Stroke

    rng = np.random.default_rng(2)
    strokes = []
    for n in (3, 4, 5, 9, 40, 120, 7):
        pts = np.cumsum(rng.uniform(-6, 6, (n, 2)), axis=0) + 200
        strokes.append(pts)
    # level and upright runs (exact zeros in the edge vectors)
    strokes.append(np.c_[np.linspace(10, 90, 30), np.full(30, 50.0)])
    strokes.append(np.c_[np.full(12, 20.0), np.linspace(5, 60, 12)])
    if degenerate:  # a repeated point (an edge of length 0), a line that turns right back
        strokes.append(np.array([[1.0, 1.0], [5.0, 2.0], [5.0, 2.0], [9.0, 7.0], [12.0, 3.0]]))
        strokes.append(np.array([[10.0, 10.0], [20.0, 10.0], [10.0, 10.0], [15.0, 30.0],
                                 [40.0, 5.0], [41.0, 6.0]]))  # fmt: skip
    shader = SmoothingShader(*args)
    made = [Stroke._from_points(None, [-1] * len(p), [-1] * len(p), [0.0] * len(p), p.copy())
            for p in strokes]  # fmt: skip
    shader.shade_many(made)
    got = np.concatenate([s.points for s in made])
    want = _smooth_by_gathers(shader, strokes)
    assert np.array_equal(got, want)
    assert np.abs(got - np.concatenate(strokes)).max() > 1e-2  # it did smooth


DENSITY = HEAD + """
from freestyle.predicates import pyDensityUP1D
from freestyle.shaders import ConstantThicknessShader
from freestyle.types import IntegrationType
Operators.select(QuantitativeInvisibilityUP1D(0))
Operators.bidirectional_chain(ChainSilhouetteIterator())
Operators.sequential_split(pyParameterUP0D(0.0, 1.0), 30)  # many pieces, side by side
Operators.create(@PRED@, [ConstantThicknessShader(4), SamplingShader(5.0)])
"""


def test_causal_density_create_with_chains_sampled_at_once_equals_one_by_one(torus_vm, tmp_path):
    """pyDensityUP1D: all chains sampled and their strokes made together, against the same
    predicate hidden from linework (each chain sampled, each stroke made when chosen)."""
    pred = "pyDensityUP1D(2, 0.05, IntegrationType.MEAN, 4)"
    fast = run(torus_vm, DENSITY.replace("@PRED@", pred), tmp_path, "fast")
    slow = run(torus_vm, DENSITY.replace("@PRED@", f"Slow1D({pred})"), tmp_path, "slow")
    everything = run(torus_vm, DENSITY.replace("@PRED@", "TrueUP1D()"), tmp_path, "all")
    same_strokes(fast, slow)
    assert np.array_equal(fast[0].thickness_array, slow[0].thickness_array)
    assert 0 < len(fast) < len(everything)  # the density left some out


def test_simple_shaders_over_many_strokes_equal_one_at_a_time():
    from linework.freestyle import shaders as S
    from linework.style.curve import Stroke

    rng = np.random.default_rng(4)
    made = [Stroke._from_points(None, [-1] * n, [-1] * n, [0.0] * n, rng.uniform(0, 50, (n, 2)))
            for n in (0, 1, 2, 3, 4, 7, 30)]  # fmt: skip
    for shader in (S.IncreasingColorShader(1, 0, 0, 1, 0, 1, 0, 0.5),
                   S.IncreasingThicknessShader(1.5, 30), S.ConstantThicknessShader(3),
                   S.ConstantColorShader(0.2, 0.3, 0.4, 0.5),
                   S.py2DCurvatureColorShader()):  # fmt: skip
        one, many = [Stroke(s) for s in made], [Stroke(s) for s in made]
        for s in one:
            shader.shade(s)
        shader.shade_many(many)
        for a, b in zip(one, many, strict=True):
            assert np.array_equal(a.color_array, b.color_array)
            assert np.array_equal(a.alpha_array, b.alpha_array)
            assert np.array_equal(a.thickness_array, b.thickness_array)
        assert not np.array_equal(one[-1].thickness_array, made[-1].thickness_array) or (
            not np.array_equal(one[-1].color_array, made[-1].color_array))  # it shaded

    class Mine(S.IncreasingColorShader):  # its own shade: no batch form that would skip it
        def shade(self, stroke):
            stroke.alpha_array[:] = 0.25

    assert Mine(1, 0, 0, 1, 0, 1, 0, 1).shade_many is None
    assert S.IncreasingColorShader(1, 0, 0, 1, 0, 1, 0, 1).shade_many is not None


def walked(vm, start, edges, pushed_front):
    """A chain built as a chaining walk builds it: the start edge, the edges after it pushed
    back, then the ones before it pushed to the front."""
    from linework.style.curve import Chain
    from linework.style.elements import Id, ViewEdge

    c = Chain(Id(ViewEdge(vm, start).id))
    for e, o in edges[pushed_front:]:
        c.push_viewedge_back(ViewEdge(vm, e), o)
    for e, o in reversed(edges[:pushed_front]):
        c.push_viewedge_front(ViewEdge(vm, e), o)
    return c


def two_tori():
    a = trimesh.creation.torus(1.0, 0.35, major_sections=48, minor_sections=24)
    b = a.copy()
    b.apply_translation((0.9, 0.4, -1.5))
    return build_viewmap(make_scene([inline(a, "front"), inline(b, "back")], eye=(0.5, -1.0, 6.0)))


def test_chains_made_at_once_equal_chains_made_by_walking(torus_vm):
    from linework.style.curve import Chain
    from linework.style.fastchain import chain_by_predicate, chain_silhouettes

    rng = np.random.default_rng(3)
    shapes = {"front": 0, "reversed": 0, "met": 0, "front and back SVertices met": 0}
    tori = two_tori()
    for vm in (tori, tori, tori, torus_vm):
        n = vm.n_viewedges
        p = vm.sv_point2d[:, :2]
        starts = rng.permutation(n).tolist()  # starting mid-line: walks both ways
        stop = rng.random(n) < 0.1
        lists = chain_silhouettes(vm, starts, np.ones(n, bool), stop, np.zeros(n, np.int64),
                                  1, bidirectional=True)  # fmt: skip
        # the predicate rule crosses TVertices onto other lines: front and back SVertices
        lists += chain_by_predicate(vm, starts, np.ones(n, bool), stop, np.zeros(n, np.int64),
                                    1, True, True, 10 * n)  # fmt: skip
        many = Chain._many_from_edges(vm, lists)
        for (start, edges, front), c in zip(lists, many, strict=True):
            one = walked(vm, start, edges, front)
            assert c._svs == one._svs and c._edges == one._edges
            assert c._nature == one._nature and c.id == one.id
            shapes["front"] += 0 < front < len(edges) - 1
            shapes["reversed"] += any(not o for _, o in edges)
            shapes["met"] += len(c._svs) < sum(len(vm.viewedge_svertices(e)) for e, _ in edges)
            # before the start edge, where a TVertex's two SVertices meet, the later keeps
            for k in range(1, front + 1):
                (e0, o0), (e1, o1) = edges[k - 1], edges[k]
                tail = vm.viewedge_svertices(e0)[-1 if o0 else 0]
                head = vm.viewedge_svertices(e1)[0 if o1 else -1]
                shapes["front and back SVertices met"] += bool(
                    tail != head and (p[tail] == p[head]).all())
        assert Chain._many_from_edges(vm, []) == []
    # walks both ways, edges against their direction, and runs meeting at a junction
    assert min(shapes.values()) > 0, shapes


@pytest.mark.parametrize("integration", ["MEAN", "MIN", "MAX", "FIRST", "LAST"])
def test_vertex_integrals_over_many_chains_equal_one_at_a_time(torus_vm, integration):
    from linework.freestyle import functions as F
    from linework.freestyle.types import IntegrationType
    from linework.style.context import StyleContext, using_context
    from linework.style.curve import Chain
    from linework.style.fastchain import chain_silhouettes

    vm = torus_vm
    n = vm.n_viewedges
    lists = chain_silhouettes(vm, list(range(n)), np.ones(n, bool), np.zeros(n, bool),
                              np.zeros(n, np.int64), 1, bidirectional=True)  # fmt: skip
    chains = Chain._many_from_edges(vm, lists)
    kind = getattr(IntegrationType, integration)
    with using_context(StyleContext(vm)):
        for func in (F.GetZF1D(kind), F.GetProjectedXF1D(kind), F.GetProjectedYF1D(kind)):
            many = F.integrate_vertices_many(func, chains)
            assert many == [func(c) for c in chains]
            assert len(set(many)) > 1
        # not a vertex integral, or not chains: no batch form
        assert F.integrate_vertices_many(F.Curvature2DAngleF1D(kind), chains) is None
        assert F.integrate_vertices_many(F.GetZF1D(kind), [vm_edge(vm)]) is None


def vm_edge(vm):
    from linework.style.elements import ViewEdge

    return ViewEdge(vm, 0)


def test_quantitative_invisibility_over_all_chains_equals_each_chain_alone(torus_vm):
    """The QI that pyBackTVertexUP0D reads, at every point of many sampled chains at once,
    against QuantitativeInvisibilityF0D on each chain's own points (ends included)."""
    from linework.freestyle.chainingiterators import ChainSilhouetteIterator
    from linework.freestyle.functions import QuantitativeInvisibilityF0D, _Geom
    from linework.style.context import StyleContext, using_context
    from linework.style.curve import _PointSequence
    from linework.style.fastsplit import _qi_on_pieces
    from linework.style.operators import Operators
    from linework.style.pieces import chain_pieces, sample_pieces

    ctx = StyleContext(torus_vm)
    with using_context(ctx):
        Operators.bidirectional_chain(ChainSilhouetteIterator(False))
    chains = [c for c in ctx.chains if len(c) >= 2]
    pieces = sample_pieces(chain_pieces(chains), 3.0)
    geom = _Geom(_PointSequence(torus_vm, pieces.a, pieces.b, pieces.t))
    got = _qi_on_pieces(geom, pieces, np.arange(len(pieces.a)))
    want = []
    for lo, hi in zip(pieces.starts.tolist(), pieces.ends.tolist(), strict=True):
        own = _Geom(_PointSequence(torus_vm, pieces.a[lo:hi], pieces.b[lo:hi], pieces.t[lo:hi]))
        want.append(QuantitativeInvisibilityF0D()._values(own, np.arange(hi - lo)))
    want = np.concatenate(want)
    assert np.array_equal(got, want)
    assert (want > 0).any() and (want == 0).any()


ENDS = """
from freestyle.chainingiterators import ChainSilhouetteIterator
from freestyle.predicates import QuantitativeInvisibilityUP1D, TrueUP1D, NotUP1D
from freestyle.shaders import (SamplingShader, pyDepthDiscontinuityThicknessShader,
                               pyTVertexRemoverShader)
from freestyle.types import Operators

class OneByOneRemover(pyTVertexRemoverShader):
    def shade(self, stroke):
        pyTVertexRemoverShader.shade(self, stroke)

class OneByOneDepth(pyDepthDiscontinuityThicknessShader):
    def shade(self, stroke):
        pyDepthDiscontinuityThicknessShader.shade(self, stroke)

Operators.select(QuantitativeInvisibilityUP1D(0))
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(QuantitativeInvisibilityUP1D(0)))
Operators.create(TrueUP1D(), [SamplingShader(3), @DEPTH@(0.8, 6), @REMOVER@()])
"""


def test_end_and_depth_shaders_over_many_strokes_equal_one_at_a_time(tmp_path):
    # two tori, one in front of the other: T-vertices where the front one hides the back one
    a = trimesh.creation.torus(1.0, 0.35, major_sections=48, minor_sections=24)
    b = a.copy()
    b.apply_translation((0.9, 0.4, -1.5))
    vm = build_viewmap(make_scene([inline(a, "front"), inline(b, "back")], eye=(0.5, -1.0, 6.0)))
    src = ENDS.replace("@DEPTH@", "pyDepthDiscontinuityThicknessShader")
    fast = run(vm, src.replace("@REMOVER@", "pyTVertexRemoverShader"), tmp_path, "fast")
    slow = run(vm, ENDS.replace("@DEPTH@", "OneByOneDepth").replace("@REMOVER@",
               "OneByOneRemover"), tmp_path, "slow")  # fmt: skip
    kept = run(vm, src.replace(", @REMOVER@()", ""), tmp_path, "kept")
    same_strokes(fast, slow)
    for s, t in zip(fast, slow, strict=True):
        assert np.array_equal(s.thickness_array, t.thickness_array)
    assert sum(len(s) for s in fast) < sum(len(s) for s in kept)  # T-vertex ends removed
    assert len({float(x) for s in fast for x in s.thickness_array[:, 0]}) > 2


STRETCH = """
from freestyle.chainingiterators import ChainSilhouetteIterator
from freestyle.predicates import QuantitativeInvisibilityUP1D, TrueUP1D
from freestyle.shaders import BackboneStretcherShader, SamplingShader, pyHLRShader
from freestyle.types import Operators

class OneByOneStretcher(BackboneStretcherShader):
    def shade(self, stroke):
        BackboneStretcherShader.shade(self, stroke)

class OneByOneHLR(pyHLRShader):
    def shade(self, stroke):
        pyHLRShader.shade(self, stroke)

Operators.select(QuantitativeInvisibilityUP1D(0))
Operators.bidirectional_chain(ChainSilhouetteIterator(False))
Operators.create(TrueUP1D(), [SamplingShader(4), @STRETCH@(15), @HLR@()])
"""


def test_stretcher_and_hlr_over_many_strokes_equal_one_at_a_time(tmp_path):
    a = trimesh.creation.torus(1.0, 0.35, major_sections=48, minor_sections=24)
    b = a.copy()
    b.apply_translation((0.9, 0.4, -1.5))
    vm = build_viewmap(make_scene([inline(a, "front"), inline(b, "back")], eye=(0.5, -1.0, 6.0)))
    fast = run(vm, STRETCH.replace("@STRETCH@", "BackboneStretcherShader")
               .replace("@HLR@", "pyHLRShader"), tmp_path, "fast")  # fmt: skip
    slow = run(vm, STRETCH.replace("@STRETCH@", "OneByOneStretcher")
               .replace("@HLR@", "OneByOneHLR"), tmp_path, "slow")  # fmt: skip
    same_strokes(fast, slow)
    hidden = sum(int((~s.visible_array).sum()) for s in fast)
    assert 0 < hidden < sum(len(s) for s in fast)  # chained through hidden parts, then hid


def test_chaining_within_one_shape_over_arrays_equals_calling_the_predicate(tmp_path):
    module = """
from freestyle.chainingiterators import ChainPredicateIterator
from freestyle.predicates import (NotUP1D, QuantitativeInvisibilityUP1D, SameShapeIdBP1D,
                                  TrueUP1D)
from freestyle.types import BinaryPredicate1D, Operators

class MySameShape(BinaryPredicate1D):
    def __call__(self, a, b):
        return SameShapeIdBP1D()(a, b)

Operators.select(TrueUP1D())
Operators.bidirectional_chain(ChainPredicateIterator(TrueUP1D(), @B@()),
                              NotUP1D(QuantitativeInvisibilityUP1D(0)))
Operators.create(TrueUP1D(), [])
"""
    vm = two_tori()
    fast = run(vm, module.replace("@B@", "SameShapeIdBP1D"), tmp_path, "fast")
    slow = run(vm, module.replace("@B@", "MySameShape"), tmp_path, "slow")
    same_strokes(fast, slow)
    free = run(vm, module.replace("@B@()", "TrueBP1D()").replace(
        "SameShapeIdBP1D,", "SameShapeIdBP1D, TrueBP1D,"), tmp_path, "free")  # fmt: skip
    assert len(free) != len(fast)  # the shape rule changed where chains end


def test_material_colours_of_many_fedges_equal_one_at_a_time(tmp_path):
    from linework.freestyle.functions import MaterialF0D
    from linework.freestyle.shaders import _left_diffuse
    from linework.scene.load import load_scene

    box = trimesh.creation.box()
    (tmp_path / "two.mtl").write_text("newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\n")
    lines = ["mtllib two.mtl"] + [f"v {x} {y} {z}" for x, y, z in box.vertices]
    for k, (a, b, c) in enumerate(box.faces):
        lines += [f"usemtl {'red' if k < 6 else 'blue'}", f"f {a + 1} {b + 1} {c + 1}"]
    (tmp_path / "box.obj").write_text("\n".join(lines) + "\n")
    scene = {"objects": [{"mesh": "box.obj"}],
             "camera": {"eye": [3, -4, 2.5], "target": [0, 0, 0], "up": [0, 0, 1]},
             "width": 200, "height": 150}  # fmt: skip
    (tmp_path / "scene.json").write_text(__import__("json").dumps(scene))
    vm = build_viewmap(load_scene(str(tmp_path / "scene.json")))
    fedges = np.r_[np.arange(vm.n_fedges), -1]
    want = np.array([np.asarray(MaterialF0D._material_of(vm, int(f)).diffuse)[:3]
                     for f in fedges])  # fmt: skip
    assert np.array_equal(_left_diffuse(vm, fedges), want)
    assert len({tuple(c) for c in want.tolist()}) == 3  # red, blue and the default


SUBCLASSED = """
from freestyle.chainingiterators import ChainSilhouetteIterator
from freestyle.predicates import (NotUP1D, QuantitativeInvisibilityUP1D, TrueUP1D,
                                  pyVertexNatureUP0D)
from freestyle.shaders import BezierCurveShader, ConstantThicknessShader, SamplingShader
from freestyle.types import Nature, Operators

class ShortOnly(QuantitativeInvisibilityUP1D):   # a built-in, its __call__ changed
    def __call__(self, inter):
        return QuantitativeInvisibilityUP1D.__call__(self, inter) and inter.length_2d < 20

class NoCuts(pyVertexNatureUP0D):
    def __call__(self, it):
        return False

class Wide(ConstantThicknessShader):              # a built-in, its shade changed
    def shade(self, stroke):
        stroke.thickness_array[:] = 7.0

class Straight(BezierCurveShader):
    def shade(self, stroke):
        pass

Operators.select(ShortOnly(0))
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(ShortOnly(0)))
Operators.sequential_split(NoCuts(Nature.VIEW_VERTEX), 2)
Operators.create(TrueUP1D(), [SamplingShader(3), Wide(2), Straight(4)])
"""


def test_a_built_in_subclassed_with_its_own_method_is_asked_item_by_item(torus_vm, tmp_path):
    from linework.style.forms import batch_form

    strokes = run(torus_vm, SUBCLASSED, tmp_path, "sub")
    assert strokes and all(s.length_2d < 20 + 1e-6 for s in strokes)
    assert all(np.all(s.thickness_array == 7.0) for s in strokes)
    everything = SUBCLASSED.replace("select(ShortOnly(0))", "select(TrueUP1D())")
    plain = run(torus_vm, everything, tmp_path, "plain")
    assert len(plain) != len(strokes)
    unbent = run(torus_vm, SUBCLASSED.replace(", Straight(4)", ""), tmp_path, "unbent")
    same_strokes(strokes, unbent)  # Straight's own shade (nothing) ran, not the Bézier fit

    class Mine:
        def __call__(self, x):
            return x

        def _holds(self, g, k):
            return k

    class Yours(Mine):
        def __call__(self, x):
            return not x

    class Theirs(Mine):  # the batch form kept with the method
        pass

    assert batch_form(Mine(), "_holds", "__call__") is not None
    assert batch_form(Yours(), "_holds", "__call__") is None
    assert batch_form(Theirs(), "_holds", "__call__") is not None
    assert batch_form(object(), "_holds", "__call__") is None
