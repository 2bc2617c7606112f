"""Picture lines along polylines: bucketed lookups, closed-form chord bounds, fallbacks."""

import math

import numpy as np
import pytest

from linework.skeletal.deform import SkeletalMap, _deform_adaptive, deform_segments
from linework.skeletal.deform_lines import deform_lines, line_details
from linework.skeletal.path import Path, SortedKnots


def _lines(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return np.stack([a, a + (b - a) / 3, a + 2 * (b - a) / 3, b], axis=1)


def _deviation(smap, ctrl, seg, t, pts, end, n=33):
    """Largest distance of the exact map from the output chords, n samples per chord."""
    nxt = np.append(seg[1:] == seg[:-1], False)
    t1 = np.where(nxt, np.append(t[1:], 1.0), 1.0)
    x1 = np.where(nxt[:, None], np.roll(pts, -1, axis=0), end[seg])
    f = np.linspace(0.0, 1.0, n)[1:-1]
    tt = (t[:, None] + (t1 - t)[:, None] * f).ravel()
    c = ctrl[np.repeat(seg, len(f))]
    mt = 1.0 - tt[:, None]
    q = (mt**3 * c[:, 0] + 3 * mt * mt * tt[:, None] * c[:, 1]
         + 3 * mt * tt[:, None] ** 2 * c[:, 2] + tt[:, None] ** 3 * c[:, 3])
    exact = smap.map_uv(q[:, 0], q[:, 1])
    a = np.repeat(pts, len(f), axis=0)
    ab = np.repeat(x1, len(f), axis=0) - a
    lam = np.clip(np.sum((exact - a) * ab, axis=1) / np.maximum(np.sum(ab * ab, axis=1),
                                                                 1e-300), 0, 1)
    return float(np.max(np.linalg.norm(exact - (a + lam[:, None] * ab), axis=1)))


def _check_order(seg, t, k):
    assert np.all(np.diff(seg) >= 0)
    firsts = np.r_[True, seg[1:] != seg[:-1]]
    assert np.array_equal(np.unique(seg), np.arange(k))
    assert np.all(t[firsts] == 0.0)
    assert np.all((np.diff(t) > 0) | (np.diff(seg) > 0))


def _no_fallback(*args):
    raise AssertionError("the closed-form subdivision should have settled every line")


def _gentle_polyline(rng, n, max_turn):
    """A polyline of n segments with turns below max_turn (radians)."""
    heading = np.cumsum(rng.uniform(-max_turn, max_turn, n))
    step = rng.uniform(0.5, 3.0, n)[:, None] * np.c_[np.cos(heading), np.sin(heading)]
    return np.vstack([[0.0, 0.0], np.cumsum(step, axis=0)])


def _gentle_loop(rng, n, radius):
    """A closed polygon of n vertices near a circle."""
    ang = (np.arange(n) + rng.uniform(-0.3, 0.3, n)) * (2 * np.pi / n)
    r = radius * rng.uniform(0.97, 1.03, n)
    return np.c_[r * np.cos(ang), r * np.sin(ang)]


# -- the bucketed knot index -----------------------------------------------------------------


@pytest.mark.parametrize("kind", ["even", "uneven", "duplicates", "clustered"])
def test_sorted_knots_count_like_a_binary_search(kind):
    rng = np.random.default_rng(11)
    if kind == "even":
        kn = np.concatenate([[0.0], np.cumsum(rng.uniform(0.5, 1.5, 500))])
    elif kind == "uneven":
        kn = np.concatenate([[0.0], np.cumsum(rng.exponential(1.0, 500))])
    elif kind == "duplicates":
        kn = np.concatenate([[0.0], np.cumsum(rng.choice([0.0, 1.0, 0.25], 500))])
    else:  # a cluster far tighter than the rest: more than 4 knots in a bucket
        kn = np.sort(np.concatenate([[0.0], rng.uniform(0, 100, 50), 50 + 1e-9 * np.arange(9)]))
    index = SortedKnots(kn)
    if kind == "even":
        assert index._first is not None  # the buckets are used
    if kind == "clustered":
        assert index._first is None  # the binary search is kept
    q = np.concatenate([rng.uniform(-5, kn[-1] + 5, 2000), kn, kn[-1] + [0.0, 1.0],
                        [-1.0, -0.0, 0.0], np.arange(0, kn[-1], 0.125)])  # bucket edges too
    le, lt = index.counts(q)
    assert np.array_equal(le, np.searchsorted(kn, q, side="right"))
    assert np.array_equal(lt, np.searchsorted(kn, q, side="left"))


def test_polyline_locate_uses_the_index():
    pts = np.c_[np.arange(101.0), np.sin(np.arange(101.0))]
    path = Path.polyline(pts)
    s = np.concatenate([path._sub_cum, np.random.default_rng(2).uniform(0, path.length, 300)])
    piece, t = path.locate(s)
    k = np.clip(np.searchsorted(path._sub_cum, s, side="right") - 1, 0, 99)
    assert np.array_equal(piece, k)


# -- the closed-form subdivision -------------------------------------------------------------


@pytest.mark.parametrize("joint", ["mitre", "bevel", "round"])
@pytest.mark.parametrize("seed,opts", [(1, {}), (2, {"reverse": True}), (3, {"shear": 0.4}),
                                       (4, {"closed": True}), (5, {"extent": (0.9, 0.6)})])
def test_lines_on_gentle_polylines_stay_within_tolerance(joint, seed, opts):
    rng = np.random.default_rng(seed)
    opts = dict(opts)
    closed = opts.pop("closed", False)
    pts = _gentle_loop(rng, 60, 15.0) if closed else _gentle_polyline(rng, 60, 0.25)
    path = Path.polyline(pts, closed=closed)
    smap = SkeletalMap(path, width=6.0, joint=joint, **opts)
    assert smap._cap is None  # far from itself: no line needs the general subdivision
    m = 300
    lo, hi = ([0.02, -0.55], [0.98, 0.55]) if closed else ([-0.05, -0.55], [1.05, 0.55])
    a = rng.uniform(lo, hi, (m, 2))
    b = a + rng.normal(0, 0.05, (m, 2)) * rng.choice([0.1, 1.0, 6.0], (m, 1))
    b = np.clip(b, lo, hi)
    b[:-1:3] = a[1::3]  # chains sharing their nodes
    b[5:10, 0] = a[5:10, 0]  # along a rib
    b[10:15, 1] = a[10:15, 1] = 0.0  # along the backbone
    ctrl = _lines(a, b)
    for tol in (0.2, 0.02):
        out = deform_lines(smap, ctrl, tol, 24, _no_fallback)
        _check_order(out[0], out[1], m)
        assert _deviation(smap, ctrl, *out) <= tol
        # the segment ends are the exact map of the line ends
        assert np.allclose(out[3], smap.map_uv(b[:, 0], b[:, 1]), atol=1e-12 * path.length)


def test_chord_bound_covers_the_second_derivative_and_is_tight():
    # on each segment |X''| along a picture line is at most 8 (|δ| a + |d| b), and for a
    # segment whose factors do not vary (b = 0) not much less: the bound is the parabola's
    rng = np.random.default_rng(4)
    path = Path.polyline(_gentle_polyline(rng, 30, 0.5))
    smap = SkeletalMap(path, width=5.0, joint="mitre")
    tab = line_details(smap, smap._line_tables())
    ratios = []
    for k in range(1, 29):
        s0, ell = path.piece_start[k], path.piece_length[k]
        s = s0 + ell * np.linspace(0.01, 0.99, 401)
        for d0, d1 in ((0.5, 2.5), (-2.5, -0.2), (2.0, 2.0)):
            d = d0 + (d1 - d0) * (s - s[0]) / (s[-1] - s[0])
            x = smap._map_lines(s, d)
            h = s[1] - s[0]
            x2 = np.linalg.norm(x[2:] - 2 * x[1:-1] + x[:-2], axis=1) / (h * h)
            side = int(d0 > 0)
            delta = abs(d1 - d0) / (s[-1] - s[0])
            bound = 8 * (delta * tab["a"][2 * (k + 1) + side]
                         + max(abs(d0), abs(d1)) * tab["b"][2 * (k + 1) + side])
            assert x2.max() <= bound * (1 + 1e-6) + 1e-7  # finite differences: noise
            if d0 != d1 and tab["b"][2 * (k + 1) + side] == 0.0:
                ratios.append(x2.max() / bound)
    assert ratios and min(ratios) > 0.5


@pytest.mark.parametrize("joint", ["bevel", "round"])
def test_outline_factor_bounds_hold_in_every_wedge(joint):
    # q ≥ q_min and |dq/ds| ≤ the tabulated slope bound, sampled densely in each wedge
    rng = np.random.default_rng(12)
    path = Path.polyline(_gentle_polyline(rng, 40, 0.6))
    smap = SkeletalMap(path, width=5.0, joint=joint, extent=(0.7, 0.5))
    f, tab = smap._fast, line_details(smap, smap._line_tables())
    checked = 0
    for k in range(40):
        for end, wcol in ((0, f["w0"]), (1, f["w1"])):
            for side in (0, 1):
                w = wcol[2 * k + side]
                if w < 0:
                    continue
                sig = np.linspace(0.0, w, 2001) if end == 0 else np.linspace(1.0 - w, 1.0, 2001)
                ell = path.piece_length[k]
                tau = f["tau0"][k] + sig * f["dtau"][k]
                q = smap._outline_lines(np.full(len(sig), 2 * k + end), (sig - end) * ell, tau)
                r = 2 * (k + 1) + side
                assert np.min(q) >= tab["qlo"][r] - 1e-12
                slope = np.abs(np.diff(q)) / (np.diff(sig) * ell)
                assert np.max(slope) <= tab["dq"][r] * (1 + 1e-9)
                checked += int(np.any(q < 1))
    assert checked > 10


def test_long_slanted_lines_are_split_into_equal_pieces():
    # one joint-free stretch where lines slanted across the band bend as parabolas
    path = Path.polyline([(0, 0), (10, 0), (20, 4), (26, 12)])  # two left turns
    smap = SkeletalMap(path, width=8.0)
    u0, u1 = path.piece_start[1] / path.length, path.piece_start[2] / path.length
    ctrl = _lines([[u0 + 0.01, 0.05]], [[u1 - 0.01, 0.5]])
    for tol in (1e-2, 1e-3, 1e-4):
        seg, t, pts, end = deform_lines(smap, ctrl, tol, 24, _no_fallback)
        assert len(pts) > 2
        assert np.allclose(np.diff(t), t[1] - t[0])  # equal pieces
        assert _deviation(smap, ctrl, seg, t, pts, end, n=65) <= tol


def test_a_vertex_on_every_joint_rib():
    th = np.radians([20.0, -35.0, 50.0])
    pts = [(0, 0), (6, 0)]
    heading = 0.0
    for a in th:
        heading += a
        pts.append((pts[-1][0] + 6 * math.cos(heading), pts[-1][1] + 6 * math.sin(heading)))
    path = Path.polyline(pts)
    smap = SkeletalMap(path, width=3.0, joint="mitre")
    ctrl = _lines([[0.02, 0.4], [0.98, -0.3]], [[0.98, 0.4], [0.02, -0.3]])
    seg, t, x, end = deform_lines(smap, ctrl, 0.1, 24, _no_fallback)
    j = smap._j
    for k, v in ((0, 0.4), (1, -0.3)):
        xs = x[seg == k]
        assert len(xs) == 1 + len(th)  # the start and one vertex per joint, nothing more
        for jp, mit in zip(j.point, j.mitre, strict=True):
            rel = xs - jp
            on_rib = np.abs(rel[:, 0] * mit[1] - rel[:, 1] * mit[0]) <= 1e-12 * path.length
            assert np.sum(on_rib & (np.linalg.norm(rel, axis=1) < 3.0)) == 1
            hit = xs[on_rib & (np.linalg.norm(rel, axis=1) < 3.0)][0]
            assert np.allclose(hit, jp + v * 3.0 * mit, atol=1e-12 * path.length)


def test_sharp_joints_fall_back_to_the_general_subdivision():
    # a 150° bevel turn as wide as the segments: lines on its convex side go whole to the
    # general subdivision, the others are settled in closed form
    th = np.radians(150)
    pts = [(0, 0), (20, 0), (20 + 20 * math.cos(th), 20 * math.sin(th)), (0, 30)]
    path = Path.polyline(pts)
    smap = SkeletalMap(path, width=12.0, joint="bevel")
    uj = path.piece_start[1] / path.length
    a = np.array([[0.02, 0.4], [uj - 0.02, -0.45], [0.9, 0.3]])
    b = np.array([[0.1, 0.4], [uj + 0.03, -0.4], [0.95, 0.35]])
    ctrl = _lines(a, b)
    taken = []

    def adaptive(smap_, sub, is_line, tol, md):
        taken.append(sub)
        return _deform_adaptive(smap_, sub, is_line, tol, md)

    seg, t, x, end = deform_lines(smap, ctrl, 0.05, 24, adaptive)
    assert len(taken) == 1 and np.array_equal(taken[0], ctrl[1:2])
    ref = _deform_adaptive(smap, ctrl[1:2], np.array([True]), 0.05, 24)
    assert np.array_equal(x[seg == 1], ref[2]) and np.array_equal(t[seg == 1], ref[1])
    _check_order(seg, t, 3)
    assert _deviation(smap, ctrl, seg, t, x, end) <= 0.05


def test_lines_where_the_nonlocal_caps_act_fall_back():
    # a hairpin narrower than the width: the caps act, and lines there are subdivided by
    # the general code, within tolerance
    w = 6.0
    path = Path.polyline([(0, 0), (10, 0), (10, 10), (0, 10), (0, 0.5)])
    smap = SkeletalMap(path, width=w)
    assert smap._cap is not None
    rng = np.random.default_rng(8)
    a = rng.uniform([0, -0.5], [1, 0.5], (40, 2))
    b = np.clip(a + rng.normal(0, 0.1, (40, 2)), [0, -0.5], [1, 0.5])
    ctrl = _lines(a, b)
    out = deform_segments(smap, ctrl, np.ones(40, bool), tolerance=0.05)
    _check_order(out[0], out[1], 40)
    assert _deviation(smap, ctrl, *out) <= 0.05


def test_lines_and_curves_together_keep_their_order():
    rng = np.random.default_rng(9)
    path = Path.polyline(_gentle_polyline(rng, 20, 0.3))
    smap = SkeletalMap(path, width=4.0, joint="round")
    a = rng.uniform([0, -0.5], [1, 0.5], (12, 2))
    b = rng.uniform([0, -0.5], [1, 0.5], (12, 2))
    ctrl = _lines(a, b)
    is_line = np.arange(12) % 3 != 1
    ctrl[~is_line] = rng.uniform([0, -0.5], [1, 0.5], (int(np.sum(~is_line)), 4, 2))
    out = deform_segments(smap, ctrl, is_line, tolerance=0.05)
    _check_order(out[0], out[1], 12)
    assert _deviation(smap, ctrl, *out) <= 0.05
    # the curves come out exactly as the general subdivision makes them
    ref = _deform_adaptive(smap, ctrl[~is_line], is_line[~is_line], 0.05, 24)
    curves = np.flatnonzero(~is_line)
    assert np.array_equal(out[2][np.isin(out[0], curves)], ref[2])


def test_degenerate_lines():
    path = Path.polyline([(0, 0), (5, 0), (8, 4), (12, 4)])
    smap = SkeletalMap(path, width=2.0, joint="mitre")
    uj = path.piece_start[1] / path.length
    a = np.array([[0.3, 0.2], [0.5, -0.5], [uj, 0.3], [0.2, 0.0], [0.4, -0.3], [-0.2, 0.1]])
    b = np.array([[0.3, 0.2], [0.5, 0.5], [0.9, 0.3], [0.8, 0.0], [0.4, 0.3], [1.3, 0.1]])
    # a point, a rib across v = 0, a line from a joint, the backbone, a rib, past both ends
    ctrl = _lines(a, b)
    seg, t, x, end = deform_lines(smap, ctrl, 0.01, 24, _no_fallback)
    _check_order(seg, t, len(a))
    assert _deviation(smap, ctrl, seg, t, x, end) <= 0.01
    assert np.sum(seg == 0) == 1 and np.sum(seg == 4) == 2  # the rib splits at v = 0 only
    empty = deform_segments(smap, np.zeros((0, 4, 2)), np.zeros(0, bool))
    assert [len(e) for e in empty] == [0, 0, 0, 0]


def test_maps_on_one_path_share_their_tables():
    rng = np.random.default_rng(13)
    path = Path.polyline(_gentle_polyline(rng, 30, 0.3))
    a = SkeletalMap(path, width=3.0, joint="round")
    ctrl = _lines(rng.uniform([0, -0.5], [1, 0.5], (20, 2)),
                  rng.uniform([0, -0.5], [1, 0.5], (20, 2)))
    out_a = deform_segments(a, ctrl, np.ones(20, bool), tolerance=0.05)
    b = SkeletalMap(path, width=3.0, joint="round")
    assert b._fast is a._fast and b._shared["lines"] is a._shared["lines"]
    out_b = deform_segments(b, ctrl, np.ones(20, bool), tolerance=0.05)
    for x, y in zip(out_a, out_b, strict=True):
        assert np.array_equal(x, y)
    # other parameters, or a profile given as a callable, build their own
    assert SkeletalMap(path, width=3.5, joint="round")._fast is not a._fast
    assert SkeletalMap(path, width=3.0, joint="bevel")._fast is not a._fast
    c = SkeletalMap(path, width=lambda u: np.full(np.shape(u), 3.0), joint="round")
    assert c._shared is not a._shared
    assert np.allclose(c.map_uv(ctrl[:, 0, 0], ctrl[:, 0, 1]),
                       a.map_uv(ctrl[:, 0, 0], ctrl[:, 0, 1]), atol=1e-12 * path.length)
