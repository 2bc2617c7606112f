"""freestyle.shaders: what each shader does to a stroke, and that every one runs on any stroke."""

import numpy as np
import pytest
import trimesh

from conftest import inline, make_scene
from linework.errors import StyleError
from linework.freestyle import shaders as S
from linework.freestyle.predicates import QuantitativeInvisibilityUP1D, TrueUP1D
from linework.freestyle.types import Noise, Operators, StrokeShader
from linework.style.context import StyleContext, using_context
from linework.style.curve import Stroke
from linework.style.operators import DeleteStroke
from linework.style.vector import Vector
from linework.viewmap.build import build_viewmap


def free_stroke(points):
    """A stroke of free vertices (no view map) through ``points`` (n, 2)."""
    p = np.asarray(points, float).reshape(-1, 2)
    n = len(p)
    return Stroke._from_points(None, np.full(n, -1), np.full(n, -1), np.zeros(n), p)


def line(n=101, length=100.0):
    return free_stroke(np.c_[np.linspace(0.0, length, n), np.zeros(n)])


def zigzag(n=41, step=2.0, height=2.0):
    x = np.arange(n) * step
    y = np.where(np.arange(n) % 2 == 0, 0.0, height)
    return free_stroke(np.c_[x, y])


def total_turning(p):
    d = np.diff(p, axis=0)
    a = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
    return float(np.abs(np.diff(a)).sum())


@pytest.fixture(scope="module")
def scene():
    """A view map (a cube and a ball), its context, and strokes made from its visible lines."""
    box = trimesh.creation.box()
    ball = trimesh.creation.icosphere(subdivisions=2, radius=0.6)
    ball.apply_translation((0.3, -1.2, 0.8))
    vm = build_viewmap(
        make_scene([inline(box, "cube"), inline(ball, "ball")], eye=(3.1, -4.3, 2.7))
    )
    ctx = StyleContext(vm, seed=3)
    with using_context(ctx):
        Operators.select(QuantitativeInvisibilityUP1D(0))
        Operators.create(TrueUP1D(), [S.SamplingShader(3.0)])
    strokes = list(ctx.strokes)
    assert len(strokes) >= 3
    return vm, strokes


# --- thickness and colour ---------------------------------------------------------------------


def test_constant_thickness_is_split_between_the_sides():
    s = line(11)
    S.ConstantThicknessShader(3.0).shade(s)
    assert np.allclose(s.thickness_array, 1.5)
    S.pyConstantThicknessShader(5.0).shade(s)
    assert np.allclose(s.thickness_array, 2.5)


def test_increasing_thickness_rises_from_the_ends_to_the_middle():
    s = line(21)
    S.IncreasingThicknessShader(2.0, 10.0).shade(s)
    total = s.thickness_array.sum(1)
    assert np.allclose(s.thickness_array[:, 0], s.thickness_array[:, 1])
    # Freestyle's profile: A at both ends, (A + B) / 2 at the middle vertex, linear between
    assert total[0] == pytest.approx(2.0) and total[-1] == pytest.approx(2.0)
    assert total[10] == pytest.approx(6.0)
    assert np.all(np.diff(total[:11]) > 0) and np.all(np.diff(total[10:]) < 0)
    assert np.allclose(total, total[::-1])


def test_constrained_thickness_is_capped_by_the_length():
    s = line(21, length=10.0)
    S.ConstrainedIncreasingThicknessShader(1.0, 50.0, 0.2).shade(s)
    assert s.thickness_array.sum(1).max() <= 0.2 * 10.0 + 1e-9
    assert s.thickness_array.sum(1)[-1] == pytest.approx(1.0)


def test_increasing_color_goes_from_the_first_colour_to_the_second():
    s = line(5)
    S.IncreasingColorShader(1, 0, 0, 1, 0, 0, 1, 0.5).shade(s)
    assert np.allclose(s.color_array[0], [1, 0, 0]) and np.allclose(s.color_array[-1], [0, 0, 1])
    assert np.allclose(s.alpha_array, np.linspace(1.0, 0.5, 5))


def test_calligraphic_thickness_follows_the_nib_orientation():
    across, along = line(11), line(11)
    S.CalligraphicShader(1.0, 9.0, Vector((0.0, 1.0)), False).shade(across)
    S.CalligraphicShader(1.0, 9.0, Vector((1.0, 0.0)), False).shade(along)
    assert np.allclose(across.thickness_array.sum(1), 9.0)
    assert np.allclose(along.thickness_array.sum(1), 1.0)
    with pytest.raises(StyleError):
        S.CalligraphicShader(1.0, 9.0, (0.0, 0.0), True)


def test_shader_arguments_are_checked():
    with pytest.raises(StyleError, match="ConstantThicknessShader: thickness"):
        S.ConstantThicknessShader("thick")


# --- geometry ---------------------------------------------------------------------------------


def test_sampling_every_5px_keeps_the_ends():
    s = line(2, 100.0)
    S.SamplingShader(5.0).shade(s)
    p = s.points
    assert np.allclose(p[0], [0, 0]) and np.allclose(p[-1], [100, 0])
    spacing = np.linalg.norm(np.diff(p, axis=0), axis=1)
    assert spacing.max() <= 5.0 + 1e-9 and len(s) == 21
    # as in Freestyle, a coarser sampling afterwards changes nothing
    S.SamplingShader(10.0).shade(s)
    assert len(s) == 21


def test_spatial_noise_moves_vertices_within_its_amount():
    ctx = StyleContext(_FakeViewMap(), seed=5)
    with using_context(ctx):
        still = line(51)
        S.SpatialNoiseShader(0.0, 20.0, 2, True, True).shade(still)
        assert np.array_equal(still.points, line(51).points)
        s = line(51)
        S.SpatialNoiseShader(4.0, 20.0, 2, True, True).shade(s)
    moved = s.points - line(51).points
    assert np.abs(moved[:, 0]).max() < 1e-9  # across the (horizontal) stroke only
    assert 0.1 < np.abs(moved[:, 1]).max() <= 2.0 * 4.0


@pytest.mark.parametrize(
    "shader",
    [S.BezierCurveShader(4.0), S.SmoothingShader(100, 0.1, 0.0, 0.2, 0, 0, 0, 1.0)],
    ids=["bezier", "smoothing"],
)
def test_smoothing_shaders_keep_the_ends_and_flatten_a_zigzag(shader):
    s = zigzag()
    before = zigzag().points
    shader.shade(s)
    assert np.allclose(s.points[0], before[0]) and np.allclose(s.points[-1], before[-1])
    assert total_turning(s.points) < 0.5 * total_turning(before)
    assert np.all(np.isfinite(s.points))


def test_bezier_samples_each_piece_twelve_times():
    s = free_stroke([[0, 0], [10, 0], [20, 0], [30, 0]])
    S.BezierCurveShader().shade(s)
    assert len(s) == 13 and np.allclose(s.points[:, 1], 0.0)


def test_smoothing_sweep_matches_its_filtered_form():
    rng = np.random.default_rng(1)
    x = np.linspace(0, 100, 60)
    pts = np.c_[x, 3 * np.sin(x) + rng.normal(0, 1, 60)]
    fast, slow = free_stroke(pts), free_stroke(pts)
    S.SmoothingShader(30, 0.1, 0.05, 0.2, 0.0, 0, 0, 1).shade(fast)
    S.SmoothingShader(30, 0.1, 0.05, 0.2, 1e9, 0, 0, 1).shade(slow)  # no stopping: same sweep
    assert np.allclose(fast.points, slow.points, atol=1e-9)


def test_polygonalization_puts_vertices_on_few_straight_pieces():
    t = np.linspace(0, np.pi, 80)
    s = free_stroke(np.c_[100 * np.cos(t), 100 * np.sin(t)])
    S.PolygonalizationShader(3.0).shade(s)
    d = np.diff(s.points, axis=0)
    turns = np.abs(np.diff(np.arctan2(d[:, 1], d[:, 0]))) > 1e-6
    assert 2 <= turns.sum() <= 20


def test_round_cap_adds_half_the_thickness_at_each_end():
    s = line(11)
    S.ConstantThicknessShader(6.0).shade(s)
    S.RoundCapShader().shade(s)
    assert s.length_2d == pytest.approx(100.0 + 6.0)
    assert len(s) > 11 and s.thickness_array[0].sum() == pytest.approx(0.0)
    assert S.RoundCapShader().round_cap_thickness(0.0) == 1.0


def test_square_cap_adds_half_the_thickness_at_each_end():
    s = line(11)
    S.ConstantThicknessShader(4.0).shade(s)
    S.SquareCapShader().shade(s)
    assert len(s) == 13 and s.length_2d == pytest.approx(104.0)
    assert np.allclose(s.thickness_array, 2.0)


def test_tip_remover_removes_the_tip_length_at_both_ends():
    s = line(101)
    s.thickness_array[:, 0] = np.arange(101)
    S.TipRemoverShader(10.0).shade(s)
    assert len(s) == 101
    assert s.points[0, 0] == pytest.approx(10.0) and s.points[-1, 0] == pytest.approx(90.0)
    # the vertices get the old attributes in order, as in Freestyle
    assert np.allclose(s.thickness_array[:, 0], np.arange(101))
    s = line(101)
    S.pyTipRemoverShader(10.0).shade(s)
    assert s.length_2d == pytest.approx(80.0)


def test_backbone_stretcher_lengthens_both_ends():
    s = line(11)
    S.BackboneStretcherShader(5.0).shade(s)
    assert np.allclose(s.points[[0, -1], 0], [-5.0, 105.0])


def test_guiding_line_is_straight():
    s = zigzag()
    S.GuidingLinesShader(0.0).shade(s)
    assert np.allclose(s.points[:, 1], 1.0)  # the middle of the zigzag's band


def test_blueprint_circles_replace_the_stroke_by_circles():
    ctx = StyleContext(_FakeViewMap(), seed=2)
    t = np.linspace(0, 2 * np.pi, 50)
    s = free_stroke(np.c_[200 + 40 * np.cos(t), 100 + 40 * np.sin(t)])
    centre = (s.points.min(0) + s.points.max(0)) / 2
    with using_context(ctx):
        S.pyBluePrintCirclesShader(3, 0, 0).shade(s)
    assert len(s) == 96
    r = np.linalg.norm(s.points - centre, axis=1)
    assert np.allclose(r, r[0]) and r[0] == pytest.approx(40.0, abs=0.1)  # the bounding box


def test_texture_shaders_record_their_argument():
    s = line(3)
    S.BlenderTextureShader("paper").shade(s)
    S.StrokeTextureStepShader(2.5).shade(s)
    assert s.blender_texture == "paper" and s.texture == "paper" and s.texture_step == 2.5


def test_vectorised_perlin_turbulence_matches_noise():
    noise = Noise(7)
    x = np.linspace(0.0, 40.0, 17)
    fast = S._turbulence1(noise, x, 0.1, 10.0, 4)
    slow = [noise.turbulence1(v, 0.1, 10.0, 4) for v in x]
    assert np.allclose(fast, slow)


def test_the_same_seed_gives_the_same_strokes(scene):
    vm, strokes = scene

    def run(seed):
        ctx = StyleContext(vm, seed=seed)
        out = []
        with using_context(ctx):
            chain = [
                S.SpatialNoiseShader(5, 30, 2, True, True),
                S.ThicknessNoiseShader(2, 20),
                S.ColorNoiseShader(0.3, 20),
                S.pyPerlinNoise1DShader(0.1, 5, 4),
                S.pyRandomColorShader(),
                S.pyBluePrintEllipsesShader(2),
            ]
            for base in strokes:
                s = Stroke(base)
                for shader in chain:
                    shader.shade(s)
                out.append(np.concatenate([s.points.ravel(), s.thickness_array.ravel(),
                                           s.color_array.ravel()]))  # fmt: skip
        return np.concatenate(out)

    a, b, c = run(11), run(11), run(12)
    assert a.tobytes() == b.tobytes()
    assert a.tobytes() != c.tobytes()


# --- the contract: every shader runs on every kind of stroke -----------------------------------

TABLE = [
    S.BackboneStretcherShader(5), S.BezierCurveShader(4), S.BlenderTextureShader("paper"),
    S.CalligraphicShader(1, 8, Vector((1, 1)), True), S.ColorNoiseShader(0.2, 10),
    S.ConstantColorShader(1, 0, 0), S.ConstantThicknessShader(3),
    S.ConstrainedIncreasingThicknessShader(1, 8, 0.2), S.GuidingLinesShader(3),
    S.IncreasingColorShader(1, 0, 0, 1, 0, 1, 0, 1), S.IncreasingThicknessShader(2, 8),
    S.PolygonalizationShader(3), S.RoundCapShader(), S.SamplingShader(2), S.SmoothingShader(50),
    S.SmoothingShader(20, 0.1, 0.1, 0.2, 2.0, 1.0, 1.0, 1.5),
    S.SpatialNoiseShader(4, 50, 2, True, True), S.SpatialNoiseShader(4, 50, 3, False, False),
    S.SkeletalStrokeShader("taper", "repeat", repeat=20),
    S.SquareCapShader(), S.StrokeTextureStepShader(2), S.StrokeTextureShader("ink", "humid"),
    S.ThicknessNoiseShader(2, 20),
    S.TipRemoverShader(5), S.py2DCurvatureColorShader(), S.pyBackboneStretcherNoCuspShader(5),
    S.pyBackboneStretcherShader(5), S.pyBluePrintCirclesShader(2),
    S.pyBluePrintDirectedSquaresShader(2), S.pyBluePrintEllipsesShader(2),
    S.pyBluePrintSquaresShader(2, 10, 4), S.pyConstantColorShader(0, 0, 1),
    S.pyConstantThicknessShader(3), S.pyConstrainedIncreasingThicknessShader(1, 8, 0.3),
    S.pyDecreasingThicknessShader(1, 8), S.pyDepthDiscontinuityThicknessShader(1, 5),
    S.pyDiffusion2Shader(0.25, 5), S.pyFXSVaryingThicknessWithDensityShader(5, 0.1, 0.5, 1, 6),
    S.pyGuidingLineShader(), S.pyHLRShader(),
    S.pyImportance2DThicknessShader(400, 300, 100, 0.5, 2),
    S.pyImportance3DThicknessShader(0, 0, 0, 3, 0.5, 2),
    S.pyIncreasingColorShader(1, 0, 0, 1, 0, 1, 0, 1), S.pyIncreasingThicknessShader(1, 8),
    S.pyInterpolateColorShader(1, 0, 0, 1, 0, 1, 0, 1),
    S.pyLengthDependingBackboneStretcherShader(0.1), S.pyMaterialColorShader(50),
    S.pyModulateAlphaShader(), S.pyNonLinearVaryingThicknessShader(2, 8, 0.6),
    S.pyPerlinNoise1DShader(0.1, 5, 4), S.pyPerlinNoise2DShader(0.1, 5, 4),
    S.pyRandomColorShader(), S.pySLERPThicknessShader(1, 8), S.pySamplingShader(2),
    S.pySinusDisplacementShader(2, 5), S.pyTVertexRemoverShader(), S.pyTVertexThickenerShader(),
    S.pyTimeColorShader(), S.pyTipRemoverShader(5), S.pyZDependingThicknessShader(1, 5),
]  # fmt: skip


def test_the_table_holds_every_shader():
    names = {type(s).__name__ for s in TABLE}
    shaders = [n for n in S.__all__ if n != "StrokeShader"]
    assert sorted(set(shaders) - names) == []
    for n in shaders:
        assert issubclass(getattr(S, n), StrokeShader)
    for helper in ("bound", "iter_stroke_vertices", "pairwise", "phase_to_direction"):
        assert callable(getattr(S, helper))
    assert S.pi == pytest.approx(np.pi) and hasattr(S.BoundingBox, "from_sequence")
    assert callable(S.pyTipRemoverShader.check_vertex)


def _cases(vm, strokes):
    sv = int(vm.viewedge_svertices(0)[0])
    p = vm.sv_point2d[sv, :2]
    yield "one vertex", Stroke._from_points(vm, [sv], [-1], [0.0], [p])
    yield "zero length", Stroke._from_points(vm, [sv, sv], [-1, -1], [0.0, 0.0], [p, p])
    yield "empty", Stroke()
    for i, s in enumerate(strokes):
        yield f"scene {i}", s


@pytest.mark.parametrize("shader", TABLE, ids=lambda s: s.name)
def test_every_shader_runs_on_every_stroke(scene, shader):
    vm, strokes = scene
    with using_context(StyleContext(vm, seed=1)):
        for case, base in _cases(vm, strokes):
            s = Stroke(base)
            try:
                shader.shade(s)
            except (StyleError, DeleteStroke):
                continue
            n = len(s)
            for name, arr in s._arr.items():
                assert len(arr) == n, (case, name)
                if arr.dtype != bool:
                    assert np.all(np.isfinite(arr)), (case, name)
            assert len(set(s._uid.tolist())) == n, case
            assert [v.point.x for v in s] == pytest.approx(s.points[:, 0].tolist())


class _FakeViewMap:
    """Just enough of a view map for a StyleContext (shaders on free strokes need no more)."""

    n_viewedges = 0
    ve_time_stamp = np.zeros(0)


@pytest.mark.parametrize("shader", [s for s in TABLE if getattr(s, "shade_many", None)],
                         ids=lambda s: s.name)  # fmt: skip
def test_every_batch_shader_on_all_kinds_of_strokes_at_once_equals_one_at_a_time(scene, shader):
    vm, strokes = scene
    cases = list(_cases(vm, strokes))
    alone = [Stroke(base) for _, base in cases]
    with using_context(StyleContext(vm, seed=1)):
        for s in alone:
            shader.shade(s)
    together = [Stroke(base) for _, base in cases]
    with using_context(StyleContext(vm, seed=1)):
        shader.shade_many(together)
    for (case, _), a, b in zip(cases, alone, together, strict=True):
        assert len(a) == len(b), case
        for name in a._arr:
            x, y = a._arr[name], b._arr[name]
            if x.dtype == bool:
                assert np.array_equal(x, y), (case, name)
            else:
                assert np.all(np.isfinite(y)), (case, name)
                assert np.allclose(x, y, atol=1e-9, rtol=0), (case, name)


def test_the_smoothing_filter_is_scipys_without_importing_scipy_signal():
    import subprocess
    import sys

    code = (
        "import sys, numpy as np\n"
        "from linework.freestyle import shaders as S\n"
        "f = S._linear_filter()\n"
        "assert 'scipy.signal' not in sys.modules, 'scipy.signal was imported'\n"
        "x = np.random.default_rng(0).random(50)\n"
        "y = f(np.array([1.0]), np.array([1.0, 0.0, -0.3]), x)\n"
        "from scipy.signal import lfilter\n"
        "assert np.array_equal(y, lfilter([1.0], [1.0, 0.0, -0.3], x))\n"
        "print('ok')\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr
