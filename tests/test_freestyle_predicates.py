"""freestyle.predicates: answers on a real view map (array forms agree with element-wise
calls), logic, binary predicates, and the contract on degenerate elements."""

import inspect
import json
import math
from pathlib import Path

import numpy as np
import pytest
import trimesh

from conftest import inline, make_scene
from linework.errors import StyleError
from linework.freestyle import functions as F
from linework.freestyle import predicates as P
from linework.freestyle.types import (
    BinaryPredicate1D,
    Chain,
    Id,
    IntegrationType,
    Interface0DIterator,
    Nature,
    Stroke,
    UnaryPredicate0D,
    UnaryPredicate1D,
)
from linework.style.context import StyleContext, using_context
from linework.style.elements import SVertex, ViewEdge
from linework.style.operators import Operators, _stroke_from
from linework.viewmap import nature as N
from linework.viewmap.build import build_viewmap

API = Path(__file__).parent / "data" / "freestyle_api.json"  # Blender 5.0.1's API listing


def free_stroke(points):
    pts = np.asarray(points, float)
    n = len(pts)
    return Stroke._from_points(None, np.full(n, -1), np.full(n, -1), np.zeros(n), pts)


def at(inter, k):
    it = Interface0DIterator(inter)
    it._k = k
    return it


@pytest.fixture(scope="module")
def balls():
    front = trimesh.creation.icosphere(subdivisions=3, radius=1.0)
    back = trimesh.creation.icosphere(subdivisions=3, radius=1.5)
    back.apply_translation([1.2, 0, -4.0])
    scene = make_scene(
        [inline(front, "front"), inline(back, "back")],
        eye=(0, 0, 8),
        up=(0, 1, 0),
        smooth=True,
        width=400,
        height=300,
    )
    return build_viewmap(scene)


@pytest.fixture(scope="module")
def cube():
    box = trimesh.creation.box()
    return build_viewmap(make_scene([inline(box, "cube")], eye=(3.1, -4.3, 2.7)))


@pytest.fixture(scope="module")
def empty_viewmap():
    ball = trimesh.creation.icosphere(subdivisions=2, radius=1.0)
    scene = make_scene(
        [inline(ball, "ball")], eye=(0, 0, 8), target=(0, 0, 16), up=(0, 1, 0), width=64, height=48
    )
    vm = build_viewmap(scene)
    assert vm.n_viewedges == 0
    return vm


def ids(vm):
    return np.arange(vm.n_viewedges)


def elementwise(pred, vm):
    return np.array([bool(pred(ViewEdge(vm, int(i)))) for i in ids(vm)], bool)


# --- view-map predicates against the arrays ---------------------------------------------------


@pytest.mark.parametrize("qi", [0, 1, 2])
def test_qi_predicates_match_the_view_map(balls, qi):
    vm = balls
    ctx = StyleContext(vm)
    with using_context(ctx):
        pred = P.QuantitativeInvisibilityUP1D(qi)
        expect = vm.ve_qi == qi
        assert np.array_equal(pred._evaluate_viewedges(ctx, ids(vm)), expect)
        assert np.array_equal(elementwise(pred, vm), expect)
        rng = P.QuantitativeInvisibilityRangeUP1D(qi, qi + 1)
        expect = (vm.ve_qi >= qi) & (vm.ve_qi <= qi + 1)
        assert np.array_equal(rng._evaluate_viewedges(ctx, ids(vm)), expect)
        assert np.array_equal(elementwise(rng, vm), expect)
        Operators.select(pred)
        assert sorted(e._i for e in ctx.active) == np.flatnonzero(vm.ve_qi == qi).tolist()
    assert (vm.ve_qi == 0).any() and (vm.ve_qi > 0).any()


def test_external_contours_have_the_background_behind(balls):
    vm = balls
    ctx = StyleContext(vm)
    sil = (vm.ve_nature & (N.SILHOUETTE | N.BORDER)) != 0
    with using_context(ctx):
        ext = P.ExternalContourUP1D()._evaluate_viewedges(ctx, ids(vm))
        contour = P.ContourUP1D()._evaluate_viewedges(ctx, ids(vm))
    assert np.array_equal(ext, sil & (vm.ve_occludee < 0))
    assert np.array_equal(contour, sil & (vm.ve_occludee != vm.ve_shape))
    # the front ball's outline over the back ball is a contour, not an external one
    over_back = sil & (vm.ve_shape == 0) & (vm.ve_occludee == 1)
    assert over_back.any() and np.all(contour[over_back]) and not np.any(ext[over_back])
    assert ext.any()


def test_cube_creases_are_not_contours(cube):
    vm = cube
    ctx = StyleContext(vm)
    with using_context(ctx):
        contour = P.ContourUP1D()._evaluate_viewedges(ctx, ids(vm))
        nature = P.pyNatureUP1D(Nature.CREASE)._evaluate_viewedges(ctx, ids(vm))
    crease_only = ((vm.ve_nature & N.CREASE) != 0) & ((vm.ve_nature & N.SILHOUETTE) == 0)
    assert crease_only.any() and not np.any(contour[crease_only])
    assert np.array_equal(nature, (vm.ve_nature & N.CREASE) != 0)


def array_cases(vm):
    front = vm.scene.objects[0].id
    return [
        P.TrueUP1D(),
        P.FalseUP1D(),
        P.QuantitativeInvisibilityUP1D(0),
        P.QuantitativeInvisibilityRangeUP1D(1, 3),
        P.ContourUP1D(),
        P.ExternalContourUP1D(),
        P.ShapeUP1D(front),
        P.ObjectNamesUP1D(["back"]),
        P.ObjectNamesUP1D(["back"], True),
        P.WithinImageBoundaryUP1D(0, 0, 200, 150),
        P.WithinImageBoundaryUP1D(180, 120, 220, 180),
        P.pyHigherLengthUP1D(20),
        P.pyNatureUP1D(Nature.SILHOUETTE),
        P.pyZSmallerUP1D(0.9987),
        P.pyZSmallerUP1D(0.9987, IntegrationType.MAX),
        P.pyIsInOccludersListUP1D(Id(front, 0)),
        P.pyIsOccludedByItselfUP1D(),
        P.pyIsOccludedByUP1D(Id(front, 0)),
        P.pyIsOccludedByUP1D(Id(vm.scene.objects[1].id, 0)),
        P.pyIsOccludedByIdListUP1D([Id(front, 0)]),
        P.pyShapeIdListUP1D([Id(front, 0)]),
        P.pyShapeIdUP1D(Id(front, 0)),
        P.pyClosedCurveUP1D(),
        P.NotUP1D(P.QuantitativeInvisibilityUP1D(0)),
        P.AndUP1D(P.QuantitativeInvisibilityUP1D(0), P.ExternalContourUP1D()),
        P.OrUP1D(P.ContourUP1D(), P.pyHigherLengthUP1D(50), P.FalseUP1D()),
        P.AndUP1D(P.NotUP1D(P.ContourUP1D()), P.OrUP1D(P.pyHigherLengthUP1D(9), P.TrueUP1D())),
    ]


def test_array_forms_agree_with_element_wise_calls(balls):
    vm = balls
    ctx = StyleContext(vm)
    with using_context(ctx):
        for pred in array_cases(vm):
            fast = pred._evaluate_viewedges(ctx, ids(vm))
            assert fast.dtype == bool and fast.shape == (vm.n_viewedges,)
            assert np.array_equal(fast, elementwise(pred, vm)), pred.name
        # a non-trivial mix of answers, so that the comparison means something
        answers = {pred.name: pred._evaluate_viewedges(ctx, ids(vm)).sum() for pred in [
            P.ShapeUP1D(vm.scene.objects[0].id), P.pyIsInOccludersListUP1D(
                Id(vm.scene.objects[0].id, 0)), P.pyIsOccludedByUP1D(
                Id(vm.scene.objects[0].id, 0))]}  # fmt: skip
        assert all(0 < v < vm.n_viewedges for v in answers.values())


def test_shape_and_name_predicates(balls):
    vm = balls
    front, back = (o.id for o in vm.scene.objects)
    with using_context(StyleContext(vm)):
        for i in ids(vm):
            ve = ViewEdge(vm, int(i))
            on_front = vm.ve_shape[i] == 0
            assert P.ShapeUP1D(front)(ve) == on_front
            assert P.ShapeUP1D(back)(ve) == (not on_front)
            assert P.ShapeUP1D(front, 1)(ve) is False
            assert P.ObjectNamesUP1D({"front"})(ve) == on_front
            assert P.pyShapeIdUP1D(Id(back, 0))(ve) == (not on_front)


def test_within_image_boundary_counts_segments_crossing_the_box():
    # a segment from left to right over a box whose inside holds no vertex
    s = free_stroke([[0, 50], [100, 50]])
    assert P.WithinImageBoundaryUP1D(40, 40, 60, 60)(s)
    assert not P.WithinImageBoundaryUP1D(40, 60, 60, 80)(s)
    assert P.WithinImageBoundaryUP1D(-10, 45, 5, 55)(s)


def test_logic_short_circuits_like_python(balls):
    vm = balls
    ctx = StyleContext(vm)
    with using_context(ctx):
        # a predicate with state has no array form, nor has a combination using it: the
        # operators then ask element by element, in order, and only while still undecided
        first = P.pyNFirstUP1D(2)
        both = P.AndUP1D(P.QuantitativeInvisibilityUP1D(0), first)
        assert both._evaluate_viewedges is None and P.NotUP1D(first)._evaluate_viewedges is None
        Operators.select(both)
        visible = np.flatnonzero(vm.ve_qi == 0)
        assert [e._i for e in ctx.active] == visible[:2].tolist()
        for stateful in (P.EqualToTimeStampUP1D(0), P.EqualToChainingTimeStampUP1D(1)):
            assert getattr(stateful, "_evaluate_viewedges", None) is None
        assert P.AndUP1D(P.TrueUP1D(), P.DensityLowerThanUP1D(0.5))._evaluate_viewedges is None
        either = P.OrUP1D(P.TrueUP1D(), P.ContourUP1D())
        assert either._evaluate_viewedges(ctx, ids(vm)).all()
        with pytest.raises(StyleError, match="UnaryPredicate1D"):
            P.AndUP1D(P.TrueUP1D(), 3)
        with pytest.raises(StyleError):
            P.OrUP1D()
        assert P.NotUP1D(P.TrueUP1D())(ViewEdge(vm, 0)) is False


def test_chaining_stops_on_vectorised_predicates(balls):
    vm = balls
    ctx = StyleContext(vm)
    with using_context(ctx):
        from linework.freestyle.chainingiterators import ChainSilhouetteIterator

        upred = P.AndUP1D(P.QuantitativeInvisibilityUP1D(0), P.ExternalContourUP1D())
        Operators.select(upred)
        Operators.bidirectional_chain(ChainSilhouetteIterator(), P.NotUP1D(upred))
        for chain in ctx.chains:
            for ve, _ in chain.viewedges:
                assert vm.ve_qi[ve._i] == 0 and vm.ve_occludee[ve._i] < 0
            # chains are not ViewEdges: the element-wise forms answer for them
            assert P.ExternalContourUP1D()(chain)
            assert P.QuantitativeInvisibilityUP1D(0)(chain)


# --- 0D predicates ----------------------------------------------------------------------------


def test_point_predicates():
    s = free_stroke([[0, 0], [10, 0], [20, 0], [20, 10], [20, 20]])
    turn = P.pyHigherCurvature2DAngleUP0D(1.0)
    assert [turn(at(s, k)) for k in range(5)] == [False, False, True, False, False]
    good = P.pyParameterUP0DGoodOne(0.4, 0.6)
    assert [good(at(s, k)) for k in range(5)] == [False, False, True, False, False]
    assert P.pyParameterUP0D(0.4, 0.6)(at(s, 2)) is True
    assert P.pyParameterUP0D(0.0, 0.3)(at(s, 1)) is False
    assert P.TrueUP0D()(at(s, 0)) and not P.FalseUP0D()(at(s, 0))
    assert P.pyHigherNumberOfTurnsUP1D(0, 1.0)(s) and not P.pyHigherNumberOfTurnsUP1D(1, 1.0)(s)


def test_back_tvertex_and_vertex_nature_on_two_balls(balls):
    vm = balls
    tv = np.flatnonzero(vm.vv_nature & N.T_VERTEX)
    assert len(tv)
    with using_context(StyleContext(vm)):
        seen = set()
        for i in ids(vm):
            ve = ViewEdge(vm, int(i))
            n = ve.vertices_begin()._n
            for k in (0, n - 1):
                it = at(ve, k)
                is_t = bool(int(it.object.nature) & N.T_VERTEX)
                assert P.pyVertexNatureUP0D(Nature.T_VERTEX)(it) == is_t
                back = P.pyBackTVertexUP0D()(it)
                assert back == (is_t and vm.ve_qi[i] != 0)
                seen.add((is_t, back))
        assert (True, True) in seen and (True, False) in seen


# --- binary predicates ----------------------------------------------------------------------


def test_binary_predicates(balls):
    vm = balls
    with using_context(StyleContext(vm, seed=3)):
        lengths = vm.viewedge_lengths2d
        a, b = (ViewEdge(vm, int(i)) for i in np.argsort(lengths)[[-1, 0]])  # long, short
        assert P.Length2DBP1D()(a, b) and not P.Length2DBP1D()(b, a)
        assert P.pyLengthBP1D()(a, b) and not P.pyLengthBP1D()(b, a)
        same = [ViewEdge(vm, int(i)) for i in np.flatnonzero(vm.ve_shape == 0)[:2]]
        other = ViewEdge(vm, int(np.flatnonzero(vm.ve_shape == 1)[0]))
        assert P.SameShapeIdBP1D()(*same) and not P.SameShapeIdBP1D()(same[0], other)
        assert P.MaterialBP1D()(same[0], other)  # one default material everywhere
        assert P.pyNatureBP1D()(same[0], other)
        assert P.pySilhouetteFirstBP1D()(*same) and not P.pySilhouetteFirstBP1D()(same[0], other)
        assert P.AndBP1D(P.TrueBP1D(), P.pyLengthBP1D())(a, b)
        assert not P.AndBP1D(P.TrueBP1D(), P.FalseBP1D())(a, b)
        assert P.OrBP1D(P.FalseBP1D(), P.TrueBP1D())(a, b)
        assert P.NotBP1D(P.FalseBP1D())(a, b)
        z1, z2 = F.GetZF1D()(a), F.GetZF1D()(b)
        assert P.pyZBP1D()(a, b) == (z1 > z2)
        assert P.pyProjectedXBP1D()(a, b) == (F.GetProjectedXF1D()(a) > F.GetProjectedXF1D()(b))
        draws = [P.pyShuffleBP1D()(a, b) for _ in range(50)]
        assert 0 < sum(draws) < 50
    with using_context(StyleContext(vm, seed=3)):
        assert [P.pyShuffleBP1D()(a, b) for _ in range(50)] == draws  # the context's generator


def test_time_stamp_predicates_follow_chaining(balls):
    vm = balls
    ctx = StyleContext(vm)
    with using_context(ctx):
        ve = ViewEdge(vm, 0)
        assert P.EqualToTimeStampUP1D(0)(ve)
        F.ChainingTimeStampF1D()(ve)
        assert ve.chaining_time_stamp == ctx.time_stamp
        assert P.EqualToChainingTimeStampUP1D(ctx.time_stamp)(ve)
        F.IncrementChainingTimeStampF1D()(ve)
        assert ve.chaining_time_stamp == ctx.time_stamp + 1
        # Blender's rule is "at least": chained at this stamp or later
        assert P.EqualToChainingTimeStampUP1D(ctx.time_stamp)(ve)
        assert not P.EqualToChainingTimeStampUP1D(ctx.time_stamp + 2)(ve)
        assert not P.EqualToChainingTimeStampUP1D(0)(free_stroke([[0, 0], [1, 1]]))
    ctx.begin_layer("again")  # resets the stamps


# --- the API surface and the contract ---------------------------------------------------------


@pytest.mark.skipif(not API.exists(), reason="Blender's API listing is not available")
def test_every_blender_name_is_there():
    spec = json.loads(API.read_text())["predicates"]
    for name, info in spec.items():
        assert hasattr(P, name), name
        obj = getattr(P, name)
        if info["kind"] == "class":
            assert inspect.isclass(obj), name
            mro = [b.__name__ for b in obj.__mro__[1:] if not b.__name__.startswith("_")]
            assert mro[: len(info["bases"])] == info["bases"], name
        else:
            assert callable(obj), name


def contract_table(vm):
    """Constructor arguments of every predicate class of the module."""
    some = Id(vm.scene.objects[0].id, 0)
    q0 = P.QuantitativeInvisibilityUP1D(0)
    return {
        "TrueUP0D": (),
        "FalseUP0D": (),
        "pyHigherCurvature2DAngleUP0D": (0.5,),
        "pyUEqualsUP0D": (0.5, 0.2),
        "pyVertexNatureUP0D": (Nature.T_VERTEX,),
        "pyBackTVertexUP0D": (),
        "pyParameterUP0DGoodOne": (0.2, 0.8),
        "pyParameterUP0D": (0.2, 0.8),
        "TrueUP1D": (),
        "FalseUP1D": (),
        "NotUP1D": (q0,),
        "AndUP1D": (q0, P.ContourUP1D()),
        "OrUP1D": (q0, P.ExternalContourUP1D()),
        "QuantitativeInvisibilityUP1D": (1,),
        "QuantitativeInvisibilityRangeUP1D": (0, 2),
        "ContourUP1D": (),
        "ExternalContourUP1D": (),
        "EqualToTimeStampUP1D": (1,),
        "EqualToChainingTimeStampUP1D": (1,),
        "ShapeUP1D": (some.first, 0),
        "ObjectNamesUP1D": (["front", "cube"], True),
        "WithinImageBoundaryUP1D": (0, 0, 100, 100),
        "DensityLowerThanUP1D": (0.5, 2.0),
        "pyNFirstUP1D": (3,),
        "pyHigherLengthUP1D": (10,),
        "pyNatureUP1D": (Nature.SILHOUETTE,),
        "pyHigherNumberOfTurnsUP1D": (2, 0.5),
        "pyDensityUP1D": (2.0, 0.5),
        "pyLowSteerableViewMapDensityUP1D": (0.5, 0),
        "pyLowDirectionalViewMapDensityUP1D": (0.5, 1, 0),
        "pyHighSteerableViewMapDensityUP1D": (0.5, 1),
        "pyHighDirectionalViewMapDensityUP1D": (0.5, 2, 0),
        "pyHighViewMapDensityUP1D": (0.3, 0),
        "pyDensityFunctorUP1D": (2.0, 0.5, F.GetProjectedZF1D()),
        "pyZSmallerUP1D": (0.5,),
        "pyIsOccludedByUP1D": (some,),
        "pyIsInOccludersListUP1D": (some,),
        "pyIsOccludedByItselfUP1D": (),
        "pyIsOccludedByIdListUP1D": ([some],),
        "pyShapeIdListUP1D": ([some],),
        "pyShapeIdUP1D": (some,),
        "pyHighDensityAnisotropyUP1D": (0.3, 0),
        "pyHighViewMapGradientNormUP1D": (0.3, 1),
        "pyDensityVariableSigmaUP1D": (F.GetProjectedZF1D(), 1.0, 3.0, 0.0, 1.0, 0.1, 0.5),
        "pyClosedCurveUP1D": (),
        "TrueBP1D": (),
        "FalseBP1D": (),
        "AndBP1D": (P.TrueBP1D(), P.pyLengthBP1D()),
        "OrBP1D": (P.FalseBP1D(), P.SameShapeIdBP1D()),
        "NotBP1D": (P.MaterialBP1D(),),
        "Length2DBP1D": (),
        "SameShapeIdBP1D": (),
        "ViewMapGradientNormBP1D": (0,),
        "MaterialBP1D": (),
        "pyZBP1D": (),
        "pyProjectedXBP1D": (),
        "pyProjectedYBP1D": (),
        "pyZDiscontinuityBP1D": (),
        "pyLengthBP1D": (),
        "pySilhouetteFirstBP1D": (),
        "pyNatureBP1D": (),
        "pyViewMapGradientNormBP1D": (1,),
        "pyShuffleBP1D": (),
    }


def predicate_classes():
    out = []
    for name, obj in vars(P).items():
        if inspect.isclass(obj) and obj.__module__ == P.__name__ and not name.startswith("_"):
            if issubclass(obj, (UnaryPredicate0D, UnaryPredicate1D, BinaryPredicate1D)):
                out.append(obj)
    return out


def call_all(vm, element):
    """Every predicate on ``element`` (0D ones at each point): only a clean StyleError."""
    table = contract_table(vm)
    for cls in predicate_classes():
        pred = cls(*table[cls.__name__])
        try:
            if issubclass(cls, UnaryPredicate0D):
                for k in range(element.vertices_begin()._n):
                    assert isinstance(pred(at(element, k)), bool)
            elif issubclass(cls, UnaryPredicate1D):
                assert isinstance(pred(element), bool), cls.__name__
            else:
                assert isinstance(pred(element, element), bool), cls.__name__
        except StyleError:
            pass


def degenerate_elements(vm):
    sv = SVertex(vm, int(vm.fe_vertices[0, 0]))
    single = Chain()
    single.push_vertex_back(sv)
    p = list(sv.point_2d)[:2]
    zero = Stroke._from_points(vm, [sv._i, sv._i], [-1, -1], [0.0, 0.0], [p, p])
    return [single, zero, free_stroke([[5, 5], [5, 5]]), free_stroke([[5, 5]])]


def test_the_table_covers_every_predicate(balls):
    assert {c.__name__ for c in predicate_classes()} == set(contract_table(balls))


@pytest.mark.parametrize("kind", ["single-vertex chain", "zero-length stroke", "real scene"])
def test_contract_every_predicate(balls, kind):
    vm = balls
    ctx = StyleContext(vm)
    with using_context(ctx):
        if kind == "real scene":
            chain = Chain()
            for i in range(min(4, vm.n_viewedges)):
                chain.push_viewedge_back(ViewEdge(vm, i), True)
            items = [ViewEdge(vm, 0), ViewEdge(vm, vm.n_viewedges - 1), chain, _stroke_from(chain)]
        elif kind == "single-vertex chain":
            items = degenerate_elements(vm)[:1] + degenerate_elements(vm)[3:]
        else:
            items = degenerate_elements(vm)[1:3]
        for element in items:
            call_all(vm, element)
        if kind == "real scene":
            table = contract_table(vm)
            for cls in predicate_classes():
                if issubclass(cls, UnaryPredicate1D):
                    pred = cls(*table[cls.__name__])
                    form = getattr(pred, "_evaluate_viewedges", None)
                    if form is not None:
                        assert np.array_equal(form(ctx, ids(vm)), elementwise(pred, vm))


def test_contract_every_predicate_on_an_empty_viewmap(empty_viewmap):
    vm = empty_viewmap
    ctx = StyleContext(vm)
    # the view map has no object id to name: use the scene's own
    table = contract_table(vm)
    with using_context(ctx):
        empty = Chain()
        empty._vm = vm
        for element in (empty, free_stroke([[5, 5], [9, 9], [20, 9]])):
            call_all(vm, element)
        for cls in predicate_classes():
            if issubclass(cls, UnaryPredicate1D):
                pred = cls(*table[cls.__name__])
                Operators.select(pred)
                assert ctx.active == []
                form = getattr(pred, "_evaluate_viewedges", None)
                if form is not None:
                    assert form(ctx, ids(vm)).shape == (0,)


def test_misuse_is_a_style_error():
    with pytest.raises(StyleError, match="Id"):
        P.pyIsOccludedByUP1D("front")
    with pytest.raises(StyleError, match="differ"):
        P.pyDensityFunctorUP1D(2.0, 0.5, F.GetProjectedZF1D(), 1.0, 1.0)
    with pytest.raises(StyleError, match="number"):
        P.pyHigherLengthUP1D("long")
    assert math.isfinite(P.pyHigherLengthUP1D(3)._l)
