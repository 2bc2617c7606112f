"""The causal density's fast paths against its general path, bit for bit.

``Operators.create`` with the built-in ``pyDensityUP1D`` prepares every chain's points and
weights at once (``style/fastdensity.py``, ``PreparedQueries``); a large query reads only the
windows that meet inked tiles. Both must answer what the general path answers, to the last
bit, or a chain near the threshold would be chosen differently.
"""

import numpy as np
import pytest
import trimesh

from conftest import inline, make_scene
from linework.errors import StyleError
from linework.style import density as D
from linework.style.curve import Stroke
from linework.style.density import CausalDensity, PreparedQueries
from linework.style.runner import run_style_modules
from linework.viewmap.build import build_viewmap


@pytest.fixture(scope="module")
def torus_vm():
    t = trimesh.creation.torus(1.0, 0.35, major_sections=64, minor_sections=32)
    return build_viewmap(make_scene([inline(t, "torus")], eye=(2.5, -3.5, 3.0), smooth=True))


def free_stroke(points, thickness=3.0):
    pts = np.asarray(points, float)
    n = len(pts)
    s = Stroke._from_points(None, np.full(n, -1), np.full(n, -1), np.zeros(n), pts)
    s.thickness_array[:] = thickness
    return s


def drawn(seed, width=160, height=120, strokes=6):
    """A density with a few strokes added (not yet drawn: queries draw what they need)."""
    rng = np.random.default_rng(seed)
    d = CausalDensity(width, height)
    for _ in range(strokes):
        d.add(free_stroke(rng.uniform((-10, -10), (width + 10, height + 10), (4, 2)),
                          rng.uniform(0.5, 4)))  # fmt: skip
    return d


def point_sets(rng, width, height, m):
    """m sets of points along short random walks, some off the picture."""
    counts = rng.integers(1, 40, m)
    starts = rng.uniform((-30, -30), (width + 30, height + 30), (m, 2))
    steps = rng.normal(0, 2, (int(counts.sum()), 2))
    run = np.repeat(np.arange(m), counts)
    xy = starts[run] + steps
    return xy[:, 0], xy[:, 1], counts


@pytest.mark.parametrize("sigma", [0.0, 0.4, 1.0, 2.0, 3.0, 8.0])
def test_prepared_queries_answer_as_density_does(sigma):
    rng = np.random.default_rng(int(sigma * 10))
    x, y, counts = point_sets(rng, 160, 120, 30)
    fast, slow = drawn(3), drawn(3)
    queries = PreparedQueries(x, y, counts, sigma)
    ends = np.cumsum(counts)
    for k, (lo, hi) in enumerate(zip((ends - counts).tolist(), ends.tolist(), strict=True)):
        got = fast.prepared_density(queries, k)
        want = slow.density(x[lo:hi], y[lo:hi], sigma)
        assert np.array_equal(got, want), k
        if k == 10:  # strokes added between queries are drawn when a query needs them
            for d in (fast, slow):
                d.add(free_stroke([[20, 20], [140, 100]], 5.0))
    assert np.array_equal(fast.coverage, slow.coverage) and fast.coverage.max() > 0.5


def test_prepared_queries_of_bad_points_fail_as_density_does():
    d = drawn(1)
    queries = PreparedQueries(np.array([10.0, np.nan, 30.0]), np.array([10.0, 20.0, 30.0]),
                              np.array([1, 2]), 2.0)  # fmt: skip
    assert d.prepared_density(queries, 0).shape == (1,)
    with pytest.raises(StyleError, match="finite"):
        d.prepared_density(queries, 1)
    empty = PreparedQueries(np.zeros(0), np.zeros(0), np.zeros(0, np.int64), 2.0)
    assert empty.boxes == [] and empty.spans == []


def test_prepared_queries_after_a_blur_take_the_blurred_picture():
    d, ref = drawn(2), drawn(2)
    for c in (d, ref):
        c.density(np.zeros(5000), np.zeros(5000), 2.0)  # many points: the picture is blurred
    x, y = np.linspace(5, 150, 20), np.linspace(5, 110, 20)
    got = d.prepared_density(PreparedQueries(x, y, np.array([20]), 2.0), 0)
    assert np.array_equal(got, ref.density(x, y, 2.0))


def test_large_queries_reading_only_inked_windows_equal_reading_all(monkeypatch):
    """Windows that meet no inked tile are left out: the same sums, to the last bit."""
    rng = np.random.default_rng(11)
    x, y = rng.uniform(-40, 200, 3000), rng.uniform(-40, 160, 3000)
    skipping, reading = drawn(5), drawn(5)
    got = skipping.density(x, y, 3.0)
    monkeypatch.setattr(D, "SKIP_WORK", np.inf)
    want = reading.density(x, y, 3.0)
    assert np.array_equal(got, want)
    assert 0 < np.count_nonzero(got) < len(got) // 2  # ink in some windows, not most
    # the tiles marked inked are those with a nonzero pixel
    cov = skipping.coverage
    h, w = cov.shape
    pad = np.zeros((-(-h // D.TILE) * D.TILE, -(-w // D.TILE) * D.TILE))
    pad[:h, :w] = cov
    tiles = pad.reshape(pad.shape[0] // D.TILE, D.TILE, -1, D.TILE).any(axis=(1, 3))
    assert np.array_equal(skipping._inked, tiles) and tiles.any() and not tiles.all()


def test_a_window_sum_does_not_depend_on_the_others_computed_with_it():
    """The batched product gives each point the same value, whatever points come with it
    (what reading only some windows relies on)."""
    rng = np.random.default_rng(2)
    for w in (4, 10, 18, 66):
        wx, wy = rng.random((200, w)), rng.random((200, w))
        patch = rng.random((200, w, w)) * (rng.random((200, 1, 1)) < 0.5)
        every = np.einsum("qi,qi->q", wy, (patch @ wx[:, :, None])[:, :, 0])
        for _ in range(50):
            some = np.sort(rng.choice(200, rng.integers(1, 30), replace=False))
            part = np.einsum("qi,qi->q", wy[some], (patch[some] @ wx[some][:, :, None])[:, :, 0])
            assert np.array_equal(part, every[some])


MODULE = """
from freestyle.chainingiterators import ChainSilhouetteIterator
from freestyle.predicates import (QuantitativeInvisibilityUP1D, TrueUP1D, pyDensityUP1D,
                                  pyParameterUP0D)
from freestyle.shaders import ConstantThicknessShader, SamplingShader
from freestyle.types import IntegrationType, Operators, UnaryPredicate1D

class Slow1D(UnaryPredicate1D):  # the same predicate, hidden from linework's fast paths
    def __init__(self, p):
        UnaryPredicate1D.__init__(self)
        self.p = p
    def __call__(self, inter):
        return self.p(inter)

Operators.select(QuantitativeInvisibilityUP1D(0))
Operators.bidirectional_chain(ChainSilhouetteIterator())
Operators.sequential_split(pyParameterUP0D(0.0, 1.0), 30)  # many pieces, side by side
Operators.create(@PRED@, [ConstantThicknessShader(4), SamplingShader(5.0)])
"""


def strokes_of(vm, source, tmp_path, name):
    path = tmp_path / f"{name}.py"
    path.write_text(source)
    layers, _ = run_style_modules(vm, [str(path)])
    return [s for layer in layers for s in layer.strokes]


@pytest.mark.parametrize("kind, sigma, threshold, sampling", [
    ("MEAN", 2, 0.05, 4), ("MIN", 2, 0.02, 2), ("MAX", 3, 0.3, 4), ("FIRST", 1, 0.2, 2),
    ("LAST", 2, 0.2, 0), ("VARIANCE", 2, 0.001, 4), ("MEAN", 0, 0.1, 3)])  # fmt: skip
def test_density_create_equals_the_predicate_called_chain_by_chain(torus_vm, tmp_path, kind,
                                                                   sigma, threshold, sampling,
                                                                   monkeypatch):  # fmt: skip
    from linework.style.fastdensity import DensityPlan

    asked = []
    holds = DensityPlan.holds
    monkeypatch.setattr(DensityPlan, "holds", lambda self, k: asked.append(k) or holds(self, k))
    pred = f"pyDensityUP1D({sigma}, {threshold}, IntegrationType.{kind}, {sampling})"
    fast = strokes_of(torus_vm, MODULE.replace("@PRED@", pred), tmp_path, "fast")
    assert len(asked) > 20  # (the fast path answered)
    asked.clear()
    slow = strokes_of(torus_vm, MODULE.replace("@PRED@", f"Slow1D({pred})"), tmp_path, "slow")
    every = strokes_of(torus_vm, MODULE.replace("@PRED@", "TrueUP1D()"), tmp_path, "all")
    assert not asked  # (and the slow one did not)
    assert len(fast) == len(slow)
    for s, t in zip(fast, slow, strict=True):
        assert np.array_equal(s.points, t.points)
        assert np.array_equal(s.thickness_array, t.thickness_array)
    if kind in ("MEAN", "MIN", "FIRST"):
        assert 0 < len(fast) < len(every)  # the density left some out


def test_density_plan_applies_to_the_built_in_alone(torus_vm):
    from linework.freestyle.predicates import pyDensityUP1D
    from linework.style.fastdensity import density_plan

    class Mine(pyDensityUP1D):
        pass

    assert density_plan(pyDensityUP1D(2, 0.1), [], None) is None  # nothing to ask about
    assert density_plan(Mine(2, 0.1), [object()], None) is None
    assert density_plan(pyDensityUP1D(2, 0.1), [object()], None) is None  # not a Chain


def random_strokes(rng, sizes):
    out = []
    for n in sizes:
        p = np.cumsum(rng.normal(0, rng.choice([0.5, 3.0, 20.0]), (n, 2)), axis=0)
        if n > 3:
            p[2] = p[1]  # a zero-length segment
        s = Stroke._from_points(None, np.full(n, -1), np.full(n, -1), np.zeros(n), p)
        s.thickness_array[:] = rng.uniform(0, 3, (n, 2))
        s.color_array[:] = rng.random((n, 3))
        s.alpha_array[:] = rng.random(n)
        out.append(s)
    return out


@pytest.mark.parametrize("spacing", [0.5, 2.0, 5.0, 7.3])
def test_resampling_all_strokes_at_once_equals_the_shader_on_each(spacing):
    from linework.freestyle.shaders import SamplingShader
    from linework.style.preshade import resample_every

    rng = np.random.default_rng(int(spacing * 10))
    made = random_strokes(rng, [0, 1, 2, 3, 5, 20, 60, 7, 2, 40])
    made[4]._sampling = 1.0  # sampled finely already: left alone
    made[5]._sampling = 10.0
    made[6]._set_extra("mine", 3, [1.0, 2.0])  # an extra attribute: resampled on its own
    one, many = [Stroke(s) for s in made], [Stroke(s) for s in made]
    before = [(s._uid.tolist(), t._uid.tolist()) for s, t in zip(one, many, strict=True)]
    for s in one:
        SamplingShader(spacing).shade(s)
    resample_every(many, spacing)
    for a, b, old in zip(one, many, before, strict=True):
        assert a._arr.keys() == b._arr.keys()
        for name in a._arr:
            assert np.array_equal(a._arr[name], b._arr[name]), name
        assert np.array_equal(a._a, b._a) and np.array_equal(a._t, b._t)
        assert a._extra.keys() == b._extra.keys() and a._sampling == b._sampling
        # the old vertices keep their identities (the same ones), the new get fresh ones
        where_a, where_b = ({u: i for i, u in enumerate(o)} for o in old)
        assert [where_a.get(u) for u in a._uid.tolist()] == [where_b.get(u) for u in
                                                              b._uid.tolist()]  # fmt: skip
        assert len(set(b._uid.tolist())) == len(b)
    assert sum(len(s) for s in many) > sum(len(s) for s in made)  # it resampled
    resample_every([], spacing)  # nothing to do


def test_preshading_takes_only_built_in_shaders_of_one_stroke():
    from linework.freestyle import shaders as S
    from linework.style.preshade import shades_alone

    class Mine(S.SamplingShader):
        pass

    assert shades_alone([S.ConstantThicknessShader(3), S.SamplingShader(5.0),
                         S.ConstantColorShader(0, 0, 0, 1)])  # fmt: skip
    assert shades_alone([])
    assert not shades_alone([Mine(5.0)])
    assert not shades_alone([S.SamplingShader(5.0), S.TipRemoverShader(10)])


ANISOTROPY = """
from freestyle.chainingiterators import ChainSilhouetteIterator
from freestyle.predicates import (NotUP1D, QuantitativeInvisibilityUP1D, TrueUP1D,
                                  pyHighDensityAnisotropyUP1D, pyHigherLengthUP1D,
                                  pyParameterUP0D)
from freestyle.shaders import ConstantThicknessShader
from freestyle.types import Operators, UnaryPredicate1D

class Slow1D(UnaryPredicate1D):
    def __init__(self, p):
        UnaryPredicate1D.__init__(self)
        self.p = p
    def __call__(self, inter):
        return self.p(inter)

Operators.select(QuantitativeInvisibilityUP1D(0))
Operators.bidirectional_chain(ChainSilhouetteIterator(), NotUP1D(QuantitativeInvisibilityUP1D(0)))
Operators.sequential_split(pyParameterUP0D(0.0, 1.0), 20)  # many pieces
Operators.select(@LENGTH@)
Operators.select(@PRED@)
Operators.create(TrueUP1D(), [ConstantThicknessShader(2)])
"""


@pytest.mark.parametrize("threshold, level", [(0.3, 4), (0.7, 0), (0.8, 0), (0.6, 1)])
def test_density_anisotropy_over_all_chains_equals_asking_each(torus_vm, tmp_path, threshold,
                                                               level):
    pred = f"pyHighDensityAnisotropyUP1D({threshold}, {level})"
    length = "pyHigherLengthUP1D(10)"
    src = ANISOTROPY.replace("@PRED@", pred).replace("@LENGTH@", length)
    fast = strokes_of(torus_vm, src, tmp_path, "fast")
    src = ANISOTROPY.replace("@PRED@", f"Slow1D({pred})").replace("@LENGTH@", f"Slow1D({length})")
    slow = strokes_of(torus_vm, src, tmp_path, "slow")
    assert len(fast) == len(slow) > 0
    for s, t in zip(fast, slow, strict=True):
        assert np.array_equal(s.points, t.points)
    if threshold >= 0.7:  # (where the anisotropy leaves some out)
        src = ANISOTROPY.replace("@PRED@", "TrueUP1D()").replace("@LENGTH@", length)
        assert len(fast) < len(strokes_of(torus_vm, src, tmp_path, "all"))


@pytest.mark.parametrize("kind", range(6))
def test_pointwise_integrals_equal_integrate_on_each_chain(torus_vm, kind):
    from linework.freestyle.functions import integrate, pyDensityAnisotropyF0D
    from linework.style.curve import Chain
    from linework.style.elements import ViewEdge
    from linework.style.pieces import _pointwise_integrals, chain_pieces

    vm = torus_vm
    chains = []
    for i in range(0, min(vm.n_viewedges, 60), 3):
        c = Chain()
        c.push_viewedge_back(ViewEdge(vm, i), True)
        chains.append(c)
    f = pyDensityAnisotropyF0D(1)
    for step in (0.0, 2.0, 7.5):
        got = _pointwise_integrals(chain_pieces(chains), f, step, kind)
        want = [integrate(f, c.points_begin(step), c.points_end(step), kind) for c in chains]
        assert np.array_equal(got, np.array(want, float)), step
    assert np.any(got != 0)


def drawing_strokes(rng, n_strokes):
    """Drawing strokes of every kind the renderer draws as one path, and some it does not."""
    from linework.marks.drawing import DrawingStroke

    out = []
    for i in range(n_strokes):
        n = int(rng.choice([1, 2, 3, 8, 30]))
        pts = rng.uniform(-20, 140, 2) + np.cumsum(rng.normal(0, 8, (n, 2)), axis=0)
        th = np.full((n, 2), rng.uniform(0.2, 4))
        col = np.tile(rng.random(3), (n, 1))
        alpha = np.full(n, rng.uniform(0.2, 1))
        vis = np.ones(n, bool)
        if i % 5 == 1:
            col = rng.random((n, 3))  # varying colour: drawn in a layer
        if i % 7 == 2 and n > 2:
            vis[1] = False  # pieces
        if i % 11 == 3:
            vis[:] = False  # nothing to draw
        out.append(DrawingStroke(pts, th, col, alpha, vis, medium=("opaque", "humid", "dry")[i % 3],
                                 cap=("butt", "round", "square")[i % 3]))  # fmt: skip
    return out


def test_prepared_strokes_draw_the_pixels_draw_drawing_draws():
    import skia

    from linework.marks.drawing import Drawing, DrawingLayer
    from linework.marks.raster import draw_drawing, draw_prepared, prepare_strokes

    rng = np.random.default_rng(8)
    strokes = drawing_strokes(rng, 40)
    commands = prepare_strokes(strokes, 120, 100)
    assert sum(c is None for c in commands) >= 5 and sum(bool(c) for c in commands) >= 20
    assert any(c == () for c in commands)
    one, other = skia.Surface(120, 100), skia.Surface(120, 100)
    for surface in (one, other):
        surface.getCanvas().clear(skia.ColorBLACK)
    for k, (s, c) in enumerate(zip(strokes, commands, strict=True)):
        draw_drawing(one.getCanvas(), Drawing(120, 100, [DrawingLayer("a", [s])]))
        if c is None:
            draw_drawing(other.getCanvas(), Drawing(120, 100, [DrawingLayer("b", [s])]))
        else:
            draw_prepared(other.getCanvas(), [c])
        if k % 10 == 9:
            assert np.array_equal(one.makeImageSnapshot().toarray(),
                                  other.makeImageSnapshot().toarray())  # fmt: skip
    assert one.makeImageSnapshot().toarray().max() > 200
    assert prepare_strokes([], 10, 10) == []


def test_strokes_frozen_together_equal_each_frozen_alone():
    from linework.marks.drawing import stroke_to_drawing, strokes_to_drawings

    rng = np.random.default_rng(9)
    made = random_strokes(rng, [0, 1, 2, 5, 30, 4])
    made[3].color_array[:] = 1.5  # clipped
    made[5].thickness_array[1] = np.nan  # left to stroke_to_drawing, which rejects it
    made[4].medium_type = 2
    got = strokes_to_drawings(made, "x")
    assert got[0] is None and got[5] is None
    with pytest.raises(StyleError, match="non-finite"):
        stroke_to_drawing(made[5], "x")
    for s, d in zip(made[1:5], got[1:5], strict=True):
        want = stroke_to_drawing(s, "x")
        for name in ("points", "thickness", "color", "alpha", "visible"):
            assert np.array_equal(getattr(d, name), getattr(want, name)), name
        assert (d.medium, d.texture, d.mark, d.cap) == (want.medium, want.texture, want.mark,
                                                        want.cap)  # fmt: skip
    got[1].points[0] = 99.0  # a snapshot: the stroke is not changed
    assert made[1].points[0, 0] != 99.0


def test_expected_strokes_count_as_strokes_added_alone():
    rng = np.random.default_rng(10)
    made = random_strokes(rng, [5, 30, 8, 2, 12, 3, 40])
    for s in made:
        s.points[:] = s.points + (60, 50)
        s.color_array[:] = rng.random(3)
        s.alpha_array[:] = rng.uniform(0.3, 1)
    made[2].color_array[:] = rng.random((8, 3))  # varying colour: drawn by draw_drawing
    fast, slow = CausalDensity(160, 120), CausalDensity(160, 120)
    fast.expect(made)
    assert len(fast._expected) == len(made)
    assert sum(c is not None for _, _, c, _ in fast._expected.values()) == len(made) - 1
    for _, mark, _, box in fast._expected.values():  # the bounds as each stroke's own
        assert box == D._bounds(mark, 160, 120)
    x, y = np.linspace(20, 140, 40), np.linspace(10, 110, 40)
    for k, s in enumerate(made):
        if k % 3 == 1:
            continue
        fast.add(s)
        slow.add(s)
        assert np.array_equal(fast.density(x, y, 2.0), slow.density(x, y, 2.0))
    fast.expect([])
    assert not fast._expected
    assert np.array_equal(fast.coverage, slow.coverage) and fast.coverage.max() > 0.3


def test_the_mean_of_a_plan_is_numpys_mean():
    """DensityPlan takes the mean as np.mean does (the same sum, the same division)."""
    rng = np.random.default_rng(12)
    for n in (1, 2, 7, 8, 9, 31, 128, 129, 300, 1000):
        v = rng.random(n) * rng.choice([1e-3, 1.0])
        assert float(np.add.reduce(v) / len(v)) == float(np.mean(v))


def test_outlines_of_many_strokes_at_once_equal_each_alone():
    """What prepare_strokes relies on: a stroke's outline does not depend on the strokes
    outlined with it (to the last bit), whatever its caps, joints and repeated points."""
    from linework.marks.outline import outlines

    rng = np.random.default_rng(13)
    caps = ("butt", "round", "square")
    for _ in range(40):
        pts, th, offs, cap, end = [], [], [0], [], []
        for _ in range(int(rng.integers(1, 6))):
            n = int(rng.choice([0, 1, 2, 3, 6, 25]))
            p = np.cumsum(rng.normal(0, rng.choice([0.3, 4.0]), (n, 2)), axis=0)
            if n > 3:
                p[2] = p[1]
            pts.append(p)
            th.append(rng.uniform(0, 4, (n, 2)))
            offs.append(offs[-1] + n)
            cap.append(caps[rng.integers(3)])
            end.append(caps[rng.integers(3)])
        poly, poff = outlines(np.concatenate(pts), np.concatenate(th), offs, cap, 0.1, end)
        for k in range(len(pts)):
            alone, _ = outlines(pts[k], th[k], [0, len(pts[k])], cap[k], 0.1, end[k])
            assert np.array_equal(poly[poff[k] : poff[k + 1]], alone)


def test_a_few_paths_written_one_by_one_are_the_bytes_of_the_one_buffer():
    from linework.marks import skia_paths as P

    rng = np.random.default_rng(14)
    for _ in range(200):
        per = rng.integers(0, 4, int(rng.integers(1, 6)))
        sizes = rng.integers(3, 30, int(per.sum()))
        groups = np.r_[0, np.cumsum(per)]
        pts = (rng.normal(size=(int(sizes.sum()), 2)) * 100).astype(np.float32)
        many, at_many = P._serialise(pts, sizes, groups)
        few, at_few = P._serialise_few(pts, sizes, groups)
        assert np.array_equal(at_many, at_few) and many.tobytes() == few.tobytes()
    paths = P.paths_from_polygons(pts, sizes, groups)
    assert [p is None for p in paths] == (per == 0).tolist()
    for g, p in enumerate(paths):
        if p is not None:
            assert bytes(p.serialize()) == many[at_many[g] : at_many[g + 1]].tobytes()


def test_a_sequence_keeps_its_points_positions_once_asked_for_all(torus_vm):
    from linework.freestyle.functions import _Geom
    from linework.style.curve import Chain
    from linework.style.elements import ViewEdge

    c = Chain()
    for i in range(3):
        c.push_viewedge_back(ViewEdge(torus_vm, i), True)
    seq = c._point_sequence(0.7)
    n = len(seq)
    part = np.array([0, n // 2, n - 1])
    before = _Geom(seq).xy(part)  # (a few points: not kept)
    assert getattr(seq, "_xy", None) is None
    every = _Geom(seq).xy(np.arange(n))
    assert seq._xy is not None and np.array_equal(_Geom(seq).xy(part), before)
    every[:] = 0.0  # a copy: the kept positions stay
    assert np.array_equal(_Geom(seq).xy(np.arange(n))[part], before) and before.any()
