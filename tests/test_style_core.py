"""The style engine: strokes, chains, operators, and running style modules."""

import sys

import numpy as np
import pytest
import trimesh

from conftest import inline, make_scene
from linework.errors import StyleError
from linework.style.context import StyleContext, using_context
from linework.style.curve import Stroke, StrokeAttribute, StrokeVertex
from linework.style.runner import run_style_module, run_style_modules
from linework.viewmap.build import build_viewmap


def straight_stroke(n=5, length=100.0):
    pts = np.c_[np.linspace(0, length, n), np.zeros(n)]
    return Stroke._from_points(None, np.full(n, -1), np.full(n, -1), np.zeros(n), pts)


def test_resample_by_spacing_keeps_vertices_and_interpolates_attributes():
    s = straight_stroke(2, 100.0)
    s.thickness_array[:] = [[1.0, 1.0], [3.0, 3.0]]
    s.resample(10.0)
    assert len(s) == 11
    assert np.allclose(np.diff(s.points[:, 0]), 10.0)
    assert np.allclose(s.thickness_array[:, 0], np.linspace(1, 3, 11))


def test_resample_by_count_distributes_by_length():
    pts = np.array([[0.0, 0], [90, 0], [100, 0]])
    s = Stroke._from_points(None, [-1] * 3, [-1] * 3, [0.0] * 3, pts)
    s.resample(12)
    assert len(s) == 12
    # the long segment gets most of the new vertices, and the originals stay
    assert {0.0, 90.0, 100.0} <= set(np.round(s.points[:, 0], 9).tolist())
    assert (s.points[:, 0] < 90).sum() > 8


def test_resample_by_count_gives_equal_segments_their_vertices_in_order():
    # five segments of one length but for rounding (0.1 steps are not exact in binary):
    # the two new vertices go to the first two, whatever the last bits of the lengths say
    x = np.cumsum(np.r_[0.0, [0.1] * 5])
    s = Stroke._from_points(None, [-1] * 6, [-1] * 6, [0.0] * 6, np.c_[x * 7.3, x * 1.1])
    assert np.ptp(np.diff(s._abscissa())) > 0  # the lengths do differ in their last bits
    s.resample(8)
    mid = (x[:-1] + x[1:]) / 2 * 7.3
    assert np.allclose(s.points[[1, 3], 0], mid[:2])
    assert np.allclose(s.points[4:, 0], x[2:] * 7.3)


def test_stroke_vertex_views_survive_insertion_and_removal():
    s = straight_stroke(5)
    third = s[2]
    third.attribute.alpha = 0.25
    it = s.stroke_vertices_begin()
    it.increment()
    new = StrokeVertex()
    new.point = (12.5, 7.0)
    s.insert_vertex(new, it)
    assert len(s) == 6
    assert s[1].point.y == 7.0 and new.point.y == 7.0  # the inserted object is now a view
    assert third.attribute.alpha == 0.25 and third.point.x == 50.0
    s.remove_vertex(s[0])
    assert third.point.x == 50.0 and len(s) == 5
    assert third.u == pytest.approx(third.curvilinear_abscissa / s.length_2d)


def test_stroke_attribute_forms_and_extra_attributes():
    a = StrokeAttribute(1.0, 0.0, 0.0, 0.5, 2.0, 4.0)
    b = StrokeAttribute(0.0, 0.0, 1.0, 1.0, 4.0, 2.0)
    mid = StrokeAttribute(a, b, 0.5)
    assert tuple(mid.color) == pytest.approx((0.5, 0.0, 0.5))
    assert tuple(mid.thickness) == pytest.approx((3.0, 3.0))
    s = straight_stroke(3)
    s[1].attribute = a
    assert s[1].attribute.alpha == 0.5
    s[1].attribute.set_attribute_real("pressure", 0.7)
    assert s[1].attribute.has_attribute_real("pressure")
    assert s[1].attribute.get_attribute_real("pressure") == pytest.approx(0.7)
    assert s[0].attribute.get_attribute_real("pressure") == 0.0


@pytest.fixture(scope="module")
def cube_viewmap():
    box = trimesh.creation.box()
    return build_viewmap(make_scene([inline(box, "cube")], eye=(3.1, -4.3, 2.7)))


QI0 = """
from freestyle.chainingiterators import ChainSilhouetteIterator
from freestyle.predicates import NotUP1D, QuantitativeInvisibilityUP1D, TrueUP1D
from freestyle.shaders import ConstantColorShader, ConstantThicknessShader, SamplingShader
from freestyle.types import Operators
Operators.select(QuantitativeInvisibilityUP1D(0))
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(QuantitativeInvisibilityUP1D(0)))
Operators.create(TrueUP1D(), [SamplingShader(5.0), ConstantThicknessShader(4.0),
                              ConstantColorShader(0.0, 0.0, 0.0)])
"""


def write(tmp_path, text, name="style.py"):
    p = tmp_path / name
    p.write_text(text)
    return str(p)


def test_visible_cube_edges_chain_into_strokes(tmp_path, cube_viewmap):
    layers, _ = run_style_modules(cube_viewmap, [write(tmp_path, QI0)])
    (layer,) = layers
    assert layer.name == "style"
    total = sum(s.length_2d for s in layer.strokes)
    vis = cube_viewmap.viewedge_length2d()[cube_viewmap.ve_qi == 0].sum()
    assert total == pytest.approx(vis, rel=1e-9)
    for s in layer.strokes:
        assert np.allclose(s.thickness_array, 2.0)
        assert np.all(np.diff(s.curvilinear_abscissa()) < 2 * 5.0)


def test_each_module_is_a_layer_and_sees_a_fresh_selection(tmp_path, cube_viewmap):
    hidden = QI0.replace(
        "Operators.select(QuantitativeInvisibilityUP1D(0))",
        "Operators.select(NotUP1D(QuantitativeInvisibilityUP1D(0)))",
    )
    layers, _ = run_style_modules(
        cube_viewmap, [write(tmp_path, QI0, "a.py"), write(tmp_path, hidden, "b.py")]
    )
    assert [layer.name for layer in layers] == ["a", "b"]
    assert layers[0].strokes and layers[1].strokes


def test_freestyle_names_are_bound_only_while_a_module_runs(tmp_path, cube_viewmap):
    assert "freestyle" not in sys.modules
    run_style_modules(cube_viewmap, [write(tmp_path, QI0)])
    assert "freestyle" not in sys.modules and "freestyle.types" not in sys.modules


def test_an_error_names_the_module_line_and_operator(tmp_path, cube_viewmap):
    text = QI0.replace("SamplingShader(5.0),", "SamplingShader(5.0), BrokenShader(),")
    text = text.replace(
        "from freestyle.types import Operators",
        """from freestyle.types import Operators, StrokeShader
class BrokenShader(StrokeShader):
    def shade(self, stroke):
        raise ValueError("no ink")""",
    )
    path = write(tmp_path, text)
    with pytest.raises(StyleError) as err:
        run_style_modules(cube_viewmap, [path])
    msg = str(err.value)
    assert msg.startswith(path + ":")
    assert "shader BrokenShader" in msg and "ValueError: no ink" in msg
    line = int(msg.split(":")[1])
    assert "raise ValueError" in text.splitlines()[line - 1]


def test_syntax_error_and_missing_module(tmp_path, cube_viewmap):
    with pytest.raises(StyleError, match="syntax error"):
        run_style_modules(cube_viewmap, [write(tmp_path, "Operators.select(\n")])
    with pytest.raises(StyleError, match="no such style module"):
        run_style_modules(cube_viewmap, [str(tmp_path / "absent.py")])


def test_a_chaining_iterator_that_never_stops_is_cut_off(tmp_path, cube_viewmap):
    text = """
from freestyle.types import ChainingIterator, Operators
from freestyle.predicates import TrueUP1D
class Forever(ChainingIterator):
    def __init__(self):
        ChainingIterator.__init__(self, False, False, None, True)
    def traverse(self, it):
        return self.current_edge
Operators.bidirectional_chain(Forever())
"""
    with pytest.raises(StyleError, match="did not stop"):
        run_style_modules(cube_viewmap, [write(tmp_path, text)])


def test_operators_outside_a_module_are_a_clear_error():
    from linework.style.operators import Operators

    with pytest.raises(StyleError, match="no style module is running"):
        Operators.get_strokes_size()


def test_sort_split_and_accessors(tmp_path, cube_viewmap):
    text = QI0.replace(
        "Operators.create(",
        """from freestyle.types import BinaryPredicate1D, UnaryPredicate0D
class Longer(BinaryPredicate1D):
    def __call__(self, a, b):
        return a.length_2d > b.length_2d
class Never(UnaryPredicate0D):
    def __call__(self, it):
        return False
Operators.sequential_split(Never(), 2.0)
Operators.sort(Longer())
n = Operators.get_chains_size()
lengths = [Operators.get_chain_from_index(i).length_2d for i in range(n)]
assert lengths == sorted(lengths, reverse=True), lengths
Operators.create(""",
    )
    layers, _ = run_style_modules(cube_viewmap, [write(tmp_path, text)])
    assert layers[0].strokes


def test_context_time_stamps_prevent_chaining_twice(cube_viewmap):
    ctx = StyleContext(cube_viewmap)
    with using_context(ctx):
        from linework.freestyle.chainingiterators import ChainSilhouetteIterator
        from linework.style.operators import Operators

        Operators.bidirectional_chain(ChainSilhouetteIterator())
        edges = [i for c in ctx.chains for i, _ in c._edges]
    assert sorted(edges) == list(range(cube_viewmap.n_viewedges))


def test_run_style_module_directly(tmp_path, cube_viewmap):
    ctx = StyleContext(cube_viewmap, seed=3)
    run_style_module(ctx, write(tmp_path, QI0))
    assert len(ctx.layers) == 1 and ctx.layers[0].strokes


def test_batched_sampling_equals_one_stroke_at_a_time():
    from linework.freestyle.shaders import SamplingShader

    rng = np.random.default_rng(7)
    made = []
    for n in (2, 3, 7, 1, 12):
        pts = np.cumsum(rng.uniform(-9, 9, (n, 2)), axis=0)
        s = Stroke._from_points(None, np.arange(n), np.arange(n) + 1, np.zeros(n), pts)
        s.thickness_array[:] = rng.uniform(0.5, 3, (n, 2))
        s.visible_array[:] = rng.random(n) > 0.3
        made.append(s)
    one = [Stroke(s) for s in made]
    for s in one:
        SamplingShader(2.5).shade(s)
    many = [Stroke(s) for s in made]
    SamplingShader(2.5).shade_many(many)
    for a, b in zip(one, many, strict=True):
        assert len(a) == len(b)
        # the same arithmetic, stroke by stroke: equal to the last bit
        for name in ("point", "thickness", "color", "alpha", "visible"):
            assert np.array_equal(a._arr[name], b._arr[name])
        assert np.array_equal(a._a, b._a) and np.array_equal(a._b, b._b)
        assert np.array_equal(a._t, b._t)


@pytest.mark.parametrize(
    "args",
    [
        (100, 0.1, 0.0, 0.2, 0, 0, 0, 1.0),
        (40, 0.2, 0.3, 0.1, 0.0, 2.0, 1.5, 1.5),
        (300, 0.05, 0, 0.2, 0, 0, 0, 0.5),  # sketchy_topology_preserved's
    ],
)
def test_batched_smoothing_equals_one_stroke_at_a_time(args):
    from linework.freestyle.shaders import SmoothingShader

    rng = np.random.default_rng(11)
    made = []
    # long strokes too: the sweep's recurrence reaches further than a few vertices
    for n in (3, 4, 5, 9, 16, 2, 40, 90, 300):
        pts = np.cumsum(rng.uniform(-6, 6, (n, 2)), axis=0)
        made.append(Stroke._from_points(None, [-1] * n, [-1] * n, [0.0] * n, pts))
    one = [Stroke(s) for s in made]
    for s in one:
        SmoothingShader(*args).shade(s)
    many = [Stroke(s) for s in made]
    SmoothingShader(*args).shade_many(many)
    for a, b in zip(one, many, strict=True):
        assert np.allclose(a.points, b.points, atol=1e-9)


@pytest.mark.parametrize("args", [(3, 0.05, 0, 0.2, 0, 0, 0, 0.5), (2, 0.3, 0.4, 0.1, 0, 1, 2, 1)])
def test_batched_smoothing_equals_the_vertex_by_vertex_sweep(args):
    """A few iterations (many amplify rounding chaotically) against Freestyle's loop."""
    from linework.freestyle.shaders import SmoothingShader

    rng = np.random.default_rng(5)
    shader = SmoothingShader(*args)
    for n in (3, 5, 12, 200):
        pts = np.cumsum(rng.uniform(-6, 6, (n, 2)), axis=0)
        made = Stroke._from_points(None, [-1] * n, [-1] * n, [0.0] * n, pts)
        batched, swept = Stroke(made), Stroke(made)
        shader.shade_many([batched])
        shader._sweep(swept, closed=False)
        assert np.abs(batched.points - swept.points).max() < 1e-9
        assert np.abs(batched.points - pts).max() > 1e-3  # it did smooth


def test_stroke_texture_shader_sets_the_mark_style(tmp_path, cube_viewmap):
    from linework.freestyle.shaders import StrokeTextureShader
    from linework.marks.drawing import drawing_from_layers

    text = QI0.replace(
        "ConstantColorShader(0.0, 0.0, 0.0)])",
        "ConstantColorShader(0.0, 0.0, 0.0), StrokeTextureShader('pencil', 'dry', True)])",
    ).replace(
        "from freestyle.types import Operators",
        "from freestyle.types import Operators\nfrom freestyle.shaders import StrokeTextureShader",
    )
    layers, _ = run_style_modules(cube_viewmap, [write(tmp_path, text)])
    stroke = drawing_from_layers(100, 100, layers).layers[0].strokes[0]
    assert (stroke.texture, stroke.medium) == ("pencil", "dry")
    for bad in [("crayon",), ("pencil", "watery"), (42,)]:
        with pytest.raises(StyleError, match="StrokeTextureShader: unknown|must be a name"):
            StrokeTextureShader(*bad)
