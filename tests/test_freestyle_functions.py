"""freestyle.functions and freestyle.utils: values on known shapes, and the contract that
every function answers any element (or fails with a clean StyleError)."""

import inspect
import json
import math
from pathlib import Path

import numpy as np
import pytest
import trimesh
from PIL import Image

from conftest import inline, make_scene
from linework.errors import StyleError
from linework.freestyle import functions as F
from linework.freestyle import utils as U
from linework.freestyle.types import (
    Chain,
    IntegrationType,
    Interface0DIterator,
    Stroke,
    UnaryFunction0D,
    UnaryFunction0DDouble,
    UnaryFunction0DUnsigned,
    UnaryFunction1D,
)
from linework.style.context import StyleContext, using_context
from linework.style.density import CausalDensity
from linework.style.elements import SVertex, ViewEdge
from linework.viewmap import nature as N
from linework.viewmap.build import build_viewmap

API = Path(__file__).parent / "data" / "freestyle_api.json"  # Blender 5.0.1's API listing


def free_stroke(points):
    """A stroke of free vertices (no view map) through ``points``."""
    pts = np.asarray(points, float)
    n = len(pts)
    return Stroke._from_points(None, np.full(n, -1), np.full(n, -1), np.zeros(n), pts)


def at(inter, k):
    it = Interface0DIterator(inter)
    it._k = k
    return it


@pytest.fixture(scope="module")
def balls():
    """A small sphere in front of a big one: visible, hidden and self-hidden lines."""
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
def empty_viewmap():
    """Faces but no line in view: the camera looks away from the sphere."""
    ball = trimesh.creation.icosphere(subdivisions=2, radius=1.0)
    scene = make_scene(
        [inline(ball, "ball")], eye=(0, 0, 8), target=(0, 0, 16), up=(0, 1, 0), width=64, height=48
    )
    vm = build_viewmap(scene)
    assert vm.n_viewedges == 0 and scene.mesh.n_faces > 0
    return vm


# --- geometry on free strokes ----------------------------------------------------------------


def test_straight_stroke_normal_is_perpendicular_and_curvature_zero():
    d = np.array([3.0, 4.0]) / 5.0
    s = free_stroke([d * t for t in (0.0, 10.0, 20.0, 35.0, 50.0)])
    for k in range(len(s)):
        n = np.asarray(F.Normal2DF0D()(at(s, k)))
        assert np.dot(n, d) == pytest.approx(0.0, abs=1e-12)
        assert np.linalg.norm(n) == pytest.approx(1.0)
        # Freestyle's normal is the right-hand one, (dy, -dx)
        assert np.allclose(n, [d[1], -d[0]])
        assert np.allclose(np.asarray(F.VertexOrientation2DF0D()(at(s, k))), d)
        if 0 < k < len(s) - 1:
            assert F.Curvature2DAngleF0D()(at(s, k)) == pytest.approx(0.0, abs=1e-9)
    # utils' normals follow mathutils' orthogonal(): the opposite side, as in Blender
    normals = [np.asarray(v) for v in U.stroke_normal(s)]
    assert np.allclose(normals, [-d[1], d[0]])
    assert np.allclose(np.asarray(U.normal_at_I0D(at(s, 2))), [-d[1], d[0]])


def test_right_angle_corner_has_curvature_half_pi():
    s = free_stroke([[0, 0], [10, 0], [20, 0], [20, 10], [20, 20]])
    f = F.Curvature2DAngleF0D()
    assert f(at(s, 2)) == pytest.approx(math.pi / 2)
    assert f(at(s, 1)) == pytest.approx(0.0, abs=1e-12)
    # the ends take their neighbour's value
    assert f(at(s, 0)) == pytest.approx(f(at(s, 1)))
    assert F.pyInverseCurvature2DAngleF0D()(at(s, 2)) == pytest.approx(math.pi / 2)
    assert U.stroke_curvature(at(s, 0)) is not None
    k = list(U.stroke_curvature(at(s, 0)))
    assert k[0] == 0.0 and k[-1] == 0.0
    # the circle through (10, 0), (20, 0), (20, 10) has radius 5 * sqrt(2)
    assert k[2] == pytest.approx(1 / (5 * math.sqrt(2)))


def test_a_u_turn_is_pi_and_short_elements_give_zero():
    s = free_stroke([[0, 0], [10, 0], [0, 0.0]])
    assert F.Curvature2DAngleF0D()(at(s, 1)) == pytest.approx(math.pi)
    assert F.Curvature2DAngleF0D()(at(free_stroke([[0, 0], [5, 5]]), 0)) == 0.0


class _X(UnaryFunction0DDouble):
    """A user function (not vectorised): the point's x."""

    def __call__(self, it):
        return it.object.point.x


class _Rank(UnaryFunction0DUnsigned):
    def __call__(self, it):
        return [1, 2, 2, 2][it._k]


@pytest.mark.parametrize("func", [F.GetProjectedXF0D(), _X()], ids=["builtin", "user"])
def test_integrate_each_type_on_known_values(func):
    s = free_stroke([[1, 0], [5, 1], [3, 2], [9, 3]])
    it, end = s.vertices_begin(), s.vertices_end()
    expect = {
        IntegrationType.MEAN: 4.5,
        IntegrationType.MIN: 1.0,
        IntegrationType.MAX: 9.0,
        IntegrationType.FIRST: 1.0,
        IntegrationType.LAST: 9.0,
    }
    for kind, value in expect.items():
        got = F.integrate(func, it, end, kind)
        assert isinstance(got, float) and got == pytest.approx(value)
    # from the second point to before the last one
    it.increment()
    end.decrement()
    assert F.integrate(func, it, end, IntegrationType.MEAN) == pytest.approx(4.0)
    assert F.integrate(func, it, end, IntegrationType.LAST) == pytest.approx(3.0)


def test_integrate_unsigned_mean_is_floored_and_vectors_average():
    s = free_stroke([[0, 0], [1, 0], [2, 0], [3, 0]])
    got = F.integrate(_Rank(), s.vertices_begin(), None, IntegrationType.MEAN)
    assert got == 1 and isinstance(got, int)
    assert F.integrate(_Rank(), s.vertices_begin(), None, IntegrationType.MAX) == 2
    n = F.Normal2DF1D()(s)
    assert np.allclose(np.asarray(n), [0.0, -1.0])
    with pytest.raises(StyleError, match="IntegrationType"):
        F.integrate(_X(), s.vertices_begin(), None, 7)


def test_a_for_loop_leaves_the_iterator_on_the_point_it_yields():
    s = free_stroke([[1, 0], [5, 1], [3, 2]])
    it = Interface0DIterator(s)
    xs = [F.GetProjectedXF0D()(it) for _ in it]
    assert xs == [1.0, 5.0, 3.0]


def test_parameter_and_abscissa_follow_the_iterator():
    s = free_stroke([[0, 0], [3, 4], [3, 10]])
    for k in range(3):
        it = at(s, k)
        assert F.GetCurvilinearAbscissaF0D()(it) == pytest.approx(it.t)
        assert F.GetParameterF0D()(it) == pytest.approx(it.u)
    assert F.GetParameterF0D()(at(s, 1)) == pytest.approx(5 / 11)


# --- the view map ---------------------------------------------------------------------------


def test_point_functions_read_the_view_map(balls):
    vm = balls
    with using_context(StyleContext(vm)):
        for i in range(vm.n_viewedges):
            ve = ViewEdge(vm, i)
            ids = vm.viewedge_svertices(i)
            for k in (0, len(ids) // 2, len(ids) - 1):
                it = at(ve, k)
                assert F.GetProjectedXF0D()(it) == vm.sv_point2d[ids[k], 0]
                assert F.GetProjectedZF0D()(it) == vm.sv_point2d[ids[k], 2]
                assert F.GetZF0D()(it) == vm.sv_point_camera[ids[k], 2]  # camera space, as Blender
                assert F.QuantitativeInvisibilityF0D()(it) == vm.ve_qi[i]
                assert int(F.CurveNatureF0D()(it)) == vm.ve_nature[i]
                assert F.ShapeIdF0D()(it).first == vm.scene.objects[vm.ve_shape[i]].id
            # 1D functions integrate (the array path) what the points give one by one
            z = [F.GetProjectedZF0D()(at(ve, k)) for k in range(len(ids))]
            assert F.GetProjectedZF1D()(ve) == pytest.approx(np.mean(z))
            assert F.GetProjectedZF1D(IntegrationType.MAX)(ve) == pytest.approx(max(z))
            assert F.QuantitativeInvisibilityF1D()(ve) == vm.ve_qi[i]
            assert int(F.CurveNatureF1D()(ve)) == vm.ve_nature[i]


def test_chains_carry_their_viewedges_values(balls):
    vm = balls
    with using_context(StyleContext(vm)):
        for i in range(vm.n_viewedges):
            chain = Chain()
            chain.push_viewedge_back(ViewEdge(vm, i), True)
            assert F.QuantitativeInvisibilityF1D()(chain) == vm.ve_qi[i]
            assert int(F.CurveNatureF1D()(chain)) == vm.ve_nature[i]
            assert [s._i for s in F.GetShapeF1D()(chain)] == [vm.ve_shape[i]]
            assert F.GetProjectedXF1D()(chain) == pytest.approx(
                F.GetProjectedXF1D()(ViewEdge(vm, i))
            )


def test_hidden_back_sphere_lines_have_the_front_sphere_as_occluder(balls):
    vm = balls
    hidden = [i for i in range(vm.n_viewedges) if vm.ve_shape[i] == 1 and vm.ve_qi[i] > 0]
    assert hidden
    with using_context(StyleContext(vm)):
        for i in hidden:
            ve = ViewEdge(vm, i)
            assert [s.name for s in F.GetShapeF1D()(ve)] == ["back"]
            assert "front" in [s.name for s in F.GetOccludersF1D()(ve)]
            assert "front" in [s.name for s in F.GetOccludersF0D()(at(ve, 1))]


def test_z_discontinuity_is_one_over_the_background_and_less_over_a_surface(balls):
    vm = balls
    with using_context(StyleContext(vm)):
        sil = (vm.ve_nature & N.SILHOUETTE) != 0
        over_bg = np.flatnonzero(sil & (vm.ve_occludee < 0))
        over_surface = np.flatnonzero(sil & (vm.ve_occludee >= 0))
        assert len(over_bg) and len(over_surface)
        for i in over_bg:
            ve = ViewEdge(vm, int(i))
            assert F.ZDiscontinuityF1D()(ve) == pytest.approx(1.0)
            assert F.GetOccludeeF1D()(ve) == []
            assert F.GetOccludeeF0D()(at(ve, 0)) is None
        front_over_back = [i for i in over_surface if vm.ve_shape[i] == 0 and vm.ve_qi[i] == 0]
        assert front_over_back
        for i in front_over_back:
            ve = ViewEdge(vm, int(i))
            z = F.ZDiscontinuityF1D()(ve)
            assert 0.0 < z < 1.0
            assert [s.name for s in F.GetOccludeeF1D()(ve)] == ["back"]


def test_orientation_of_an_fedge_is_its_direction(balls):
    vm = balls
    fe = ViewEdge(vm, 0).first_fedge
    a, b = vm.sv_point2d[vm.fe_vertices[fe._i], :2]
    assert np.allclose(np.asarray(F.Orientation2DF1D()(fe)), b - a)


def test_view_map_density_reads_pixels_and_zero_outside(balls):
    vm = balls
    with using_context(StyleContext(vm)):
        ve = ViewEdge(vm, 0)
        it = at(ve, 3)
        x, y = vm.sv_point2d[vm.viewedge_svertices(0)[3], :2]
        expect = float(vm.maps.density(math.floor(x) + 0.5, math.floor(y) + 0.5, 0))
        assert F.ReadCompleteViewMapPixelF0D(0)(it) == pytest.approx(expect)
        assert expect > 0  # a line passes through its own pixel
        assert U.ContextFunctions.read_complete_view_map_pixel(0, int(x), int(y)) == pytest.approx(
            expect
        )
        assert U.ContextFunctions.read_complete_view_map_pixel(0, -5, -5) == 0.0
        total = sum(F.ReadSteerableViewMapPixelF0D(o, 0)(it) for o in range(4))
        assert total == pytest.approx(expect)
        assert F.GetCompleteViewMapDensityF1D(0)(ve) > 0
        with pytest.raises(StyleError, match="orientation"):
            F.ReadSteerableViewMapPixelF0D(7, 0)
        with pytest.raises(StyleError, match="level"):
            F.ReadCompleteViewMapPixelF0D(99)(it)


# --- causal density ---------------------------------------------------------------------------


def test_causal_density_covers_drawn_strokes_only():
    d = CausalDensity(100, 50)
    s = free_stroke([[10, 25], [90, 25]])
    s.thickness_array[:] = 3.0  # 6 px wide
    d.add(s)
    assert d.density(50, 25, 0.5) > 0.9
    assert d.density(50, 5, 1.0) == pytest.approx(0.0, abs=1e-6)
    # a wide window around the line sees about its share of the area
    assert 0.05 < d.density(50, 25, 10.0) < 0.5
    # the coverage image has Freestyle's orientation: row 0 at the bottom
    assert d.coverage[25, 50] > 0.9 and d.coverage[5, 50] == 0.0
    hidden = free_stroke([[10, 10], [90, 10]])
    hidden.visible_array[:] = False
    d.commit([hidden])
    assert d.density(50, 10, 0.5) == pytest.approx(0.0, abs=1e-6)


def test_density_f0d_sees_the_drawing_so_far(balls):
    vm = balls
    ctx = StyleContext(vm)
    s = free_stroke([[0, 150], [400, 150]])
    s.thickness_array[:] = 4.0
    probe = free_stroke([[200, 150], [201, 150]])
    with using_context(ctx):
        ctx.begin_layer("first")
        assert F.DensityF0D(1.0)(at(probe, 0)) == pytest.approx(0.0, abs=1e-9)
        ctx.strokes.append(s)
        ctx.stroke_made(s)
        # the drawing so far: this module's strokes count as soon as they are made
        assert F.DensityF0D(1.0)(at(probe, 0)) > 0.8
        ctx.end_layer()
        ctx.begin_layer("second")
        assert F.DensityF0D(1.0)(at(probe, 0)) > 0.8
        assert F.DensityF1D(1.0)(probe) > 0.8
    # a context made without a density provider gets one, from the layers drawn before
    later = StyleContext(vm)
    later.layers = list(ctx.layers)
    with using_context(later):
        assert later.density is None
        assert F.DensityF0D(1.0)(at(probe, 0)) > 0.8
        assert isinstance(later.density, CausalDensity)


# --- utils ------------------------------------------------------------------------------------


def test_context_functions_is_a_module_with_blenders_functions(balls, tmp_path):
    cf = U.ContextFunctions
    assert inspect.ismodule(cf)
    with using_context(StyleContext(balls)):
        assert cf.get_canvas_width() == 400 and cf.get_canvas_height() == 300
        assert cf.get_border() == (0, 0, 400, 300)
        assert cf.get_time_stamp() == 1
        assert cf.get_selected_fedge() is None
        img = np.zeros((20, 30), np.uint8)
        img[:10, :] = 255  # the top half white: y >= 10 in Freestyle's coordinates
        path = tmp_path / "map.png"
        Image.fromarray(img).save(path)
        cf.load_map(str(path), "paper", 3, 1.0)
        assert cf.read_map_pixel("paper", 0, 5, 15) == pytest.approx(1.0)
        assert cf.read_map_pixel("paper", 0, 5, 2) == pytest.approx(0.0)
        assert cf.read_map_pixel("paper", 0, 500, 2) == 0.0
        assert F.ReadMapPixelF0D("paper", 0)(at(free_stroke([[5, 15], [6, 15]]), 0)) == 1.0
        with pytest.raises(StyleError, match="no map named"):
            cf.read_map_pixel("nothing", 0, 1, 1)
        with pytest.raises(StyleError, match="cannot read"):
            cf.load_map(str(tmp_path / "absent.png"), "x")


def test_small_helpers():
    assert U.rgb_to_bw(1, 1, 1) == pytest.approx(1.0)
    assert U.bound(0, 5, 3) == 3 and U.bound(0, -1, 3) == 0 and U.bound(0, 2, 3) == 2
    bp = U.BoundedProperty(2.0, 6.0)
    assert bp.delta == 4.0 and bp.interpolate(4.0) == pytest.approx(0.5)
    assert bp.interpolate(10) == 1.0 and bp.interpolate(-3) == 0.0
    assert U.pi == math.pi
    dirs = U.phase_to_direction(5)
    assert [p for p, _ in dirs] == [0.0, 0.25, 0.5, 0.75, 1.0]
    assert np.allclose(np.asarray(dirs[1][1]), [0.0, 1.0], atol=1e-12)
    pts = [U.Vector((x, 0.01 * (x % 2))) for x in range(10)] + [U.Vector((9, 5))]
    kept = U.simplify(pts, 0.5)
    assert [tuple(p) for p in kept] == [(0.0, 0.0), (9.0, 0.01), (9.0, 5.0)]
    assert U.getSquareSegmentDistance(U.Vector((0, 3)), U.Vector((-1, 0)), U.Vector((1, 0))) == 9
    box = U.BoundingBox.from_sequence([U.Vector((1, 5)), U.Vector((3, -2))])
    assert tuple(box.minimum) == (1, -2) and tuple(box.maximum) == (3, 5)
    assert box.inside(U.BoundingBox(U.Vector((0, -3)), U.Vector((4, 6))))


def test_stroke_helpers():
    s = U.get_test_stroke()
    assert len(s) == 6
    lo, hi = U.bounding_box(s)
    assert tuple(lo) == (1, 2) and tuple(hi) == (7, 8)
    pairs = list(U.pairwise(s))
    assert len(pairs) == 5 and pairs[0][1] == s[1]
    assert len(list(U.tripplewise(s))) == 4
    assert list(U.pairwise([1, 2, 3])) == [(1, 2), (2, 3)]
    t = list(U.iter_t2d_along_stroke(s))
    assert t[0] == 0.0 and t[-1] == pytest.approx(1.0) and np.all(np.diff(t) > 0)
    dist = list(U.iter_distance_along_stroke(s))
    assert dist[-1] == pytest.approx(s.length_2d)
    # a square walked with the inside on the right turns clockwise
    cw = free_stroke([[0, 0], [0, 1], [1, 1], [1, 0]])
    ccw = free_stroke([[0, 0], [1, 0], [1, 1], [0, 1]])
    assert U.is_poly_clockwise(cw) and not U.is_poly_clockwise(ccw)
    collector = U.StrokeCollector()
    collector.shade(s)
    assert collector.strokes == [s]


def test_distance_and_material_iterators(balls):
    vm = balls
    with using_context(StyleContext(vm)):
        chain = Chain()
        chain.push_viewedge_back(ViewEdge(vm, 0), True)
        from linework.style.operators import _stroke_from

        stroke = _stroke_from(chain)
        d = np.linalg.norm(vm.sv_point3d[vm.viewedge_svertices(0)] - vm.camera.eye_array, axis=1)
        lo, hi = float(d.min()) - 0.1, float(d.max()) + 0.1
        got = [t for _, t in U.iter_distance_from_camera(stroke, lo, hi, hi - lo)]
        assert np.all((np.array(got) > 0) & (np.array(got) < 1))
        assert all(t == 1.0 for _, t in U.iter_distance_from_camera(stroke, 0.0, 0.5, 0.5))
        values = [v for _, v in U.iter_material_value(stroke, F.MaterialF0D(), "DIFF_R")]
        assert values == [pytest.approx(F.MaterialF0D()(at(stroke, 0)).diffuse[0])] * len(stroke)
        with pytest.raises(StyleError, match="material attribute"):
            list(U.iter_material_value(stroke, F.MaterialF0D(), "COLOUR"))
        assert U.get_object_name(stroke) == "front" or U.get_object_name(stroke) == "back"
        assert U.material_from_fedge(None) is None
        assert U.get_chain_length(ViewEdge(vm, 0), True) == pytest.approx(vm.viewedge_lengths2d[0])


# --- the API surface and the contract ---------------------------------------------------------


@pytest.mark.skipif(not API.exists(), reason="Blender's API listing is not available")
@pytest.mark.parametrize("module", ["functions", "utils"])
def test_every_blender_name_is_there(module):
    spec = json.loads(API.read_text())[module]
    mod = {"functions": F, "utils": U}[module]
    for name, info in spec.items():
        assert hasattr(mod, name), name
        obj = getattr(mod, name)
        if info["kind"] == "class":
            assert inspect.isclass(obj), name
            if mod is F and issubclass(obj, (UnaryFunction0D, UnaryFunction1D)):
                mro = [b.__name__ for b in obj.__mro__[1:] if not b.__name__.startswith("_")]
                assert mro[: len(info["bases"])] == info["bases"], name
        elif info["kind"] == "function":
            assert callable(obj) and not inspect.isclass(obj), name
        elif info["kind"] == "module":
            assert inspect.ismodule(obj), name
            assert all(hasattr(obj, m) for m in info["own_members"]), name


# constructor arguments of every function class (the contract needs them all)
ARGS = {
    "DensityF0D": (2.0,),
    "LocalAverageDepthF0D": (5.0,),
    "ReadMapPixelF0D": ("contract", 0),
    "ReadCompleteViewMapPixelF0D": (0,),
    "ReadSteerableViewMapPixelF0D": (1, 0),
    "GetViewMapGradientNormF0D": (0,),
    "pyViewMapGradientVectorF0D": (1,),
    "pyViewMapGradientNormF0D": (1,),
    "pyDensityAnisotropyF0D": (0,),
    "LocalAverageDepthF1D": (5.0,),
    "LocalDepthVarianceF1D": (5.0,),
    "DensityF1D": (2.0, IntegrationType.MEAN, 2.0),
    "GetCompleteViewMapDensityF1D": (1,),
    "GetDirectionalViewMapDensityF1D": (2, 0),
    "GetSteerableViewMapDensityF1D": (0,),
    "GetViewMapGradientNormF1D": (0,),
    "pyDensityAnisotropyF1D": (0,),
    "pyViewMapGradientNormF1D": (0, IntegrationType.MAX),
}


def function_classes():
    out = []
    for name, obj in vars(F).items():
        if inspect.isclass(obj) and obj.__module__ == F.__name__ and not name.startswith("_"):
            if issubclass(obj, (UnaryFunction0D, UnaryFunction1D)):
                out.append(obj)
    return out


def elements(vm):
    """(name, element) pairs to call everything on, for a view map with lines."""
    sv = SVertex(vm, int(vm.fe_vertices[0, 0]))
    single = Chain()
    single.push_vertex_back(sv)
    zero = Stroke._from_points(
        vm, [sv._i, sv._i], [-1, -1], [0.0, 0.0], [list(sv.point_2d)[:2]] * 2
    )
    chain = Chain()
    for i in range(min(3, vm.n_viewedges)):
        chain.push_viewedge_back(ViewEdge(vm, i), True)
    from linework.style.operators import _stroke_from

    return [
        ("single-vertex chain", single),
        ("zero-length stroke", zero),
        ("free zero-length stroke", free_stroke([[5, 5], [5, 5]])),
        ("viewedge", ViewEdge(vm, 0)),
        ("fedge", ViewEdge(vm, 0).first_fedge),
        ("chain", chain),
        ("stroke", _stroke_from(chain)),
    ]


def call_all(element):
    """Every function on ``element`` (0D ones at each of its points): only StyleError."""
    for cls in function_classes():
        f = cls(*ARGS.get(cls.__name__, ()))
        try:
            if issubclass(cls, UnaryFunction0D):
                it = element.vertices_begin()
                n = it._n
                for k in range(n):
                    f(at(element, k))
            else:
                f(element)
        except StyleError:
            pass


def _map(tmp_path):
    path = tmp_path / "contract.png"
    Image.fromarray(np.full((8, 8), 128, np.uint8)).save(path)
    return str(path)


def test_contract_every_function_on_every_element(balls, tmp_path):
    with using_context(StyleContext(balls)):
        U.ContextFunctions.load_map(_map(tmp_path), "contract")
        for _, element in elements(balls):
            call_all(element)


def test_contract_every_function_on_an_empty_viewmap(empty_viewmap, tmp_path):
    vm = empty_viewmap
    with using_context(StyleContext(vm)):
        U.ContextFunctions.load_map(_map(tmp_path), "contract")
        empty = Chain()
        empty._vm = vm
        call_all(empty)
        call_all(free_stroke([[5, 5], [20, 9], [30, 30]]))
        assert F.ReadCompleteViewMapPixelF0D(0)(at(free_stroke([[5, 5], [6, 6]]), 0)) == 0.0
        assert F.ZDiscontinuityF1D()(free_stroke([[5, 5], [6, 6]])) == 0.0


def test_contract_misuse_is_a_style_error(balls):
    with using_context(StyleContext(balls)):
        ve = ViewEdge(balls, 0)
        with pytest.raises(StyleError, match="Interface0DIterator"):
            F.Normal2DF0D()(ve)
        with pytest.raises(StyleError, match="at its end"):
            F.GetXF0D()(ve.vertices_end())
        with pytest.raises(StyleError, match="Interface1D"):
            F.GetXF1D()(42)
        with pytest.raises(StyleError):
            F.DensityF0D("wide")
        with pytest.raises(StyleError):
            F.DensityF1D(2.0, IntegrationType.MEAN, -1.0)


def test_array_evaluation_matches_point_by_point(balls, tmp_path):
    """integrate's array path gives what calling each point in turn gives."""
    vm = balls
    with using_context(StyleContext(vm)):
        U.ContextFunctions.load_map(_map(tmp_path), "contract")
        chain = Chain()
        for i in range(min(3, vm.n_viewedges)):
            chain.push_viewedge_back(ViewEdge(vm, i), True)
        from linework.style.operators import _stroke_from

        stroke = _stroke_from(chain)
        stroke.resample(3.0)
        for cls in function_classes():
            if not (issubclass(cls, UnaryFunction0D) and hasattr(cls, "_values")):
                continue
            f = cls(*ARGS.get(cls.__name__, ()))

            class PointByPoint(cls):
                def __call__(self, it, _f=f):
                    return _f(it)

            slow = PointByPoint(*ARGS.get(cls.__name__, ()))
            for element in (ViewEdge(vm, 1), chain, stroke):
                for kind in (IntegrationType.MEAN, IntegrationType.MAX, IntegrationType.LAST):
                    fast = F.integrate(f, element.vertices_begin(), None, kind)
                    ref = F.integrate(slow, element.vertices_begin(), None, kind)
                    assert np.allclose(np.asarray(fast), np.asarray(ref)), (cls.__name__, kind)


def test_local_density_agrees_with_the_blurred_picture():
    from linework.style.density import CausalDensity

    d = CausalDensity(120, 90)
    s = free_stroke([[10, 20], [100, 70], [60, 85]])
    s.thickness_array[:] = 3.0
    d.add(s)
    rng = np.random.default_rng(5)
    x, y = rng.uniform(0, 120, 40), rng.uniform(0, 90, 40)
    local = d.density(x, y, 2.0)  # read around each point
    d.density(np.zeros(5000), np.zeros(5000), 2.0)  # many points: blurs the whole picture
    whole = d.density(x, y, 2.0)
    assert np.allclose(local, whole, atol=0.02)
    assert local.max() > 0.2


def test_local_density_reads_each_points_own_pixels():
    """The windows of the coverage around the points (strided views) hold the same pixels as
    a per-pixel gather, so the density is the same to the last bit, on and off the picture."""
    from linework.style.density import CausalDensity, _gaussian

    d = CausalDensity(120, 90)
    s = free_stroke([[10, 20], [100, 70], [60, 85]])
    s.thickness_array[:] = 3.0
    d.add(s)
    rng = np.random.default_rng(7)
    x, y = rng.uniform(-20, 140, 300), rng.uniform(-20, 110, 300)
    sigma = 2.5
    got = d.density(x, y, sigma)
    # the same sums over a gather of single pixels (zero beyond the picture)
    r = int(np.ceil(4.0 * sigma))
    cx, cy = x - 0.5, y - 0.5
    offsets = np.arange(-r, r + 2)
    gx = np.floor(cx).astype(np.int64)[:, None] + offsets
    gy = np.floor(cy).astype(np.int64)[:, None] + offsets
    norm = sigma * np.sqrt(2.0 * np.pi)
    wx = _gaussian(gx - cx[:, None], sigma) / norm
    wy = _gaussian(gy - cy[:, None], sigma) / norm
    m = 40  # beyond every window
    pad = np.zeros((90 + 2 * m, 120 + 2 * m))
    pad[m:-m, m:-m] = d.coverage
    patch = pad[(gy + m)[:, :, None], (gx + m)[:, None, :]]
    want = np.clip(np.einsum("qi,qi->q", wy, (patch @ wx[:, :, None])[:, :, 0]), 0.0, 1.0)
    assert np.array_equal(got, want)
    # (and the Gaussian sums themselves, to rounding)
    assert np.allclose(got, np.clip(np.einsum("qi,qij,qj->q", wy, patch, wx), 0, 1), atol=1e-12)
    assert got.max() > 0.2 and got.min() == 0.0


def test_a_repeated_local_query_is_answered_again_only_when_the_drawing_changed():
    from linework.style.density import CausalDensity

    d = CausalDensity(120, 90)
    s = free_stroke([[10, 20], [100, 70]])
    s.thickness_array[:] = 3.0
    d.add(s)
    x, y = np.linspace(20, 90, 50), np.linspace(25, 65, 50)
    first = d.density(x, y, 2.0)
    again = d.density(x.copy(), y.copy(), 2.0)
    assert np.array_equal(first, again) and again is not first and first.max() > 0.2
    again[:] = -1.0  # the caller's to change: the next answer is not that array
    assert np.array_equal(d.density(x, y, 2.0), first)
    far = free_stroke([[110, 5], [118, 5]])  # added away from the points: the same answer
    d.add(far)
    assert np.array_equal(d.density(x, y, 2.0), first)
    near = free_stroke([[20, 40], [90, 40]])  # across them: drawn, and seen
    near.thickness_array[:] = 3.0
    d.add(near)
    assert d.density(x, y, 2.0).sum() > first.sum() + 1.0
    assert d.density(x, y, 3.0).shape == first.shape  # another window: its own answer


def test_causal_density_counts_what_the_renderer_draws():
    from linework.style.density import CausalDensity

    def density_of(color, medium=0):
        d = CausalDensity(120, 90)
        s = free_stroke([[10, 45], [110, 45]])
        s.thickness_array[:] = 4.0
        s.color_array[:] = color
        s.medium_type = medium
        d.add(s)
        return d.density(60.0, 45.0, 1.0)

    black, grey = density_of(0.0), density_of(0.75)
    assert black > 0.8
    assert grey == pytest.approx(0.25 * black, rel=0.15)  # a light mark puts little ink down


def test_strokes_drawn_when_a_query_needs_them_give_the_density_of_drawing_each_at_once():
    """Pending strokes are drawn in order when a query comes near one of them: the answers
    equal those of drawing every stroke the moment it is added (opaque colours, so that
    the order shows)."""
    from linework.style.density import CausalDensity

    rng = np.random.default_rng(7)
    lazy, eager = CausalDensity(160, 120), CausalDensity(160, 120)
    for step in range(40):
        if rng.uniform() < 0.5:
            a = rng.uniform(0, 160, 2) * [1, 0.75]
            s = free_stroke([a, a + rng.normal(0, 25, 2)])
            s.thickness_array[:] = rng.uniform(0.5, 4)
            s.color_array[:] = rng.uniform(0, 1, 3)
            lazy.add(s)
            eager.add(s)
            eager._flush()
        else:
            x, y = rng.uniform(0, 160, 3), rng.uniform(0, 120, 3)
            sigma = float(rng.choice([0.0, 1.0, 3.0]))
            np.testing.assert_allclose(lazy.density(x, y, sigma), eager.density(x, y, sigma),
                                       atol=1e-12, err_msg=f"query {step}")  # fmt: skip
    np.testing.assert_array_equal(lazy.coverage, eager.coverage)
    assert lazy.coverage.max() > 0.5


def test_linework_statistics_variance_depth_variance_and_importance():
    from linework.style.elements import ViewEdge

    front = trimesh.creation.icosphere(subdivisions=3, radius=1.0)
    back = trimesh.creation.icosphere(subdivisions=3, radius=1.5)
    back.apply_translation([1.2, 0, -4.0])
    scene = make_scene(
        [inline(front, "front", importance=0.25), inline(back, "back")],
        eye=(0, 0, 8), up=(0, 1, 0), smooth=True, width=400, height=300,
    )  # fmt: skip
    vm = build_viewmap(scene)
    with using_context(StyleContext(vm)):
        for i in range(vm.n_viewedges):
            ve = ViewEdge(vm, i)
            expected = 0.25 if vm.ve_shape[i] == 0 else 1.0
            assert F.ObjectImportanceF1D()(ve) == pytest.approx(expected)
        # the variance among a line's values: 0 for a constant, > 0 for a varying one
        ve = ViewEdge(vm, int(np.argmax(vm.viewedge_length2d())))
        assert F.ObjectImportanceF1D(IntegrationType.VARIANCE)(ve) == pytest.approx(0.0)
        assert F.GetProjectedXF1D(IntegrationType.VARIANCE)(ve) > 1.0
        # depth varies across a silhouette, and the local variance sees it
        sil = ViewEdge(vm, int(np.nonzero(vm.ve_shape == 0)[0][0]))
        assert F.LocalDepthVarianceF1D(6.0)(sil) > 0.0
