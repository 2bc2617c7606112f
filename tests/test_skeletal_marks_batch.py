"""Skeletal marks made together: chained runs, the fold test, simplification, polygons."""

import numpy as np
import pytest

import linework.skeletal.deform as deform
from linework.marks.simplify import simplify, vertex_normals
from linework.marks.skeletal_chain import MAX_TURN, Run, chain_runs, connector
from linework.marks.skeletal_folds import convex_overlap, needs_fold_avoidance
from linework.marks.skeletal_marks import drawing_mark_fills, mark_fills
from linework.marks.skeletal_tessellate import deform_polygons
from linework.skeletal.apply import apply_stroke
from linework.skeletal.deform import SkeletalMap
from linework.skeletal.library import builtin
from linework.skeletal.path import Path
from marks_util import stroke

TAPER = {"type": "skeletal", "definition": "taper", "fit": "stretch"}


def arclength(p):
    return np.r_[0.0, np.cumsum(np.hypot(*np.diff(p, axis=0).T))]


def knots(p, w):
    s = arclength(p)
    return np.column_stack([s / s[-1], w])


def wavy(rng, n=40, scale=60.0):
    t = np.linspace(0, 1, n)
    a = rng.uniform(-1, 1, 3)
    y = scale * 0.3 * (a[0] * np.sin(3 * t) + a[1] * np.sin(7 * t) + a[2] * t)
    return np.column_stack([scale * 2 * t, y]) + rng.uniform(-100, 100, 2)


def dense(poly, step=0.01, closed=True):
    p = np.vstack([poly, poly[:1]]) if closed else poly
    seg = np.diff(p, axis=0)
    n = np.maximum(1, np.ceil(np.hypot(*seg.T) / step).astype(int))
    k = np.repeat(np.arange(len(seg)), n)
    f = (np.arange(n.sum()) - np.repeat(np.cumsum(n) - n, n)) / np.repeat(n, n)
    return p[k] + f[:, None] * seg[k]


def hausdorff(a, b):
    from scipy.spatial import cKDTree

    da, db = dense(a), dense(b)
    return max(cKDTree(db).query(da)[0].max(), cKDTree(da).query(db)[0].max())


# -- one map over chained runs -----------------------------------------------------------------


def test_chained_map_is_each_runs_own_map():
    """On every run the chain's map equals the map of the run alone (to rounding)."""
    rng = np.random.default_rng(5)
    runs = []
    for k in range(6):
        p = wavy(rng, n=int(rng.integers(3, 30)))
        w = rng.uniform(1, 6, len(p))
        closed = k == 4
        if closed:  # a loop
            t = np.linspace(0, 2 * np.pi, 25)
            p = np.column_stack([30 * np.cos(t), 20 * np.sin(t)]) + 200
            p[-1] = p[0]
            w = np.full(len(p), 4.0)
        runs.append(Run(p, w, closed))
    reach = np.array([r.width.max() * 0.6 for r in runs])
    ((chain, members),) = chain_runs(runs, reach)
    assert members == list(range(6))
    path = Path.polyline(chain.points)
    width = np.column_stack([chain.knots[:, 0] / path.length, chain.knots[:, 1]])
    big = SkeletalMap(path, width=width, joint="round", extent=(0.6, 0.7),
                      nonlocal_folds=False)  # fmt: skip
    for k, run in enumerate(runs):
        own = SkeletalMap(Path.polyline(run.points, closed=run.closed),
                          width=knots(run.points, run.width), joint="round",
                          extent=(0.6, 0.7), nonlocal_folds=False)  # fmt: skip
        u = np.linspace(0, 1, 301)
        for v in (-0.7, -0.3, 0.0, 0.45, 0.6):
            mine = big.map_uv((chain.start[k] + u * chain.length[k]) / path.length,
                              np.full_like(u, v))  # fmt: skip
            theirs = own.map_uv(u, np.full_like(u, v))
            assert np.abs(mine - theirs).max() < 1e-8 * max(1.0, np.abs(theirs).max())


def test_connectors_turn_little_and_run_long():
    rng = np.random.default_rng(11)
    for _ in range(200):
        end, start = rng.uniform(-50, 50, 2), rng.uniform(-50, 50, 2)
        a, b = (np.array([np.cos(x), np.sin(x)]) for x in rng.uniform(0, 2 * np.pi, 2))
        piece = rng.uniform(1, 20)
        mid = connector(end, a, start, b, piece)
        assert mid is not None
        pts = np.vstack([end, mid, start])
        seg = np.diff(pts, axis=0)
        ln = np.hypot(*seg.T)
        assert ln.min() >= piece * (1 - 1e-9)
        d = seg / ln[:, None]
        np.testing.assert_allclose(d[0], a, atol=1e-12)  # leaves along the run's end
        np.testing.assert_allclose(d[-1], b, atol=1e-12)  # arrives along the next start
        turns = np.abs(np.arctan2(d[:-1, 0] * d[1:, 1] - d[:-1, 1] * d[1:, 0],
                                  np.sum(d[:-1] * d[1:], axis=1)))  # fmt: skip
        assert turns.max() <= MAX_TURN + 1e-12


def test_detours_for_many_junctions_are_connectors_one_by_one():
    """The vectorised search takes the option connector takes, junction by junction (some
    with nothing found: near the next start, turned back)."""
    from linework.marks.skeletal_chain import _detours

    rng = np.random.default_rng(12)
    n = 300
    end, start = rng.uniform(-40, 40, (n, 2)), rng.uniform(-40, 40, (n, 2))
    start[:60] = end[:60] + rng.uniform(-3, 3, (60, 2))  # close: long pieces do not fit
    ang = rng.uniform(0, 2 * np.pi, (n, 2))
    leave = np.column_stack([np.cos(ang[:, 0]), np.sin(ang[:, 0])])
    arrive = np.column_stack([np.cos(ang[:, 1]), np.sin(ang[:, 1])])
    piece = rng.uniform(1, 20, n)
    got = _detours(end, leave, start, arrive, piece)
    kinds = set()
    for k in range(n):
        one = connector(end[k], leave[k], start[k], arrive[k], float(piece[k]))
        assert (got[k] is None) == (one is None), k
        if one is not None:
            np.testing.assert_array_equal(got[k], one)
        kinds.add(-1 if one is None else len(one))
    assert kinds >= {2, 3, 4}  # the direct route, one and two side steps
    assert _detours(np.zeros((0, 2)), np.zeros((0, 2)), np.zeros((0, 2)), np.zeros((0, 2)),
                    np.zeros(0)) == []  # fmt: skip


def test_batch_marks_match_the_exact_map_of_each_stroke():
    """Many strokes at once, against apply_stroke on each stroke's exact backbone."""
    rng = np.random.default_rng(2)
    strokes = [stroke(wavy(rng), width=rng.uniform(1, 10)) for _ in range(8)]
    for s in strokes:
        s.mark = dict(TAPER)
    batch = drawing_mark_fills(strokes, 0.1)
    for s, fills in zip(strokes, batch, strict=True):
        (fill,) = fills
        ref = apply_stroke(builtin("taper"), Path.polyline(s.points), width=s.thickness[0].sum(),
                           joint="round", tolerance=0.005)[0].polylines[0]  # fmt: skip
        # within the tolerance (0.1) of the exact map: simplification and polygons together
        assert hausdorff(fill.polygons[0], ref) <= 0.1
        assert mark_fills(s)[0].polygons[0].shape == fill.polygons[0].shape  # alone: the same


def test_simplified_corner_keeps_the_map():
    """A straight run sampled every 2 px into a sharp corner after a short segment: the map
    compresses the short segment's inner side, and the joint factors carry that into the
    straight run next to it, over that piece's length. The simplified backbone keeps the
    vertices there, so the mark stays within the tolerance of the exact map."""
    line = np.column_stack([np.linspace(0, 60, 31), np.zeros(31)])
    corner = np.array([[61.4, 0.0], [61.4 + 20 * np.cos(1.4), 20 * np.sin(1.4)]])
    pts = np.vstack([line, corner]) + 20
    s = stroke(pts, width=4.0, mark=dict(TAPER, definition="rectangle"))
    (fill,) = mark_fills(s)
    ref = apply_stroke(builtin("rectangle"), Path.polyline(pts), width=4.0, joint="round",
                       tolerance=0.005)[0].polylines[0]  # fmt: skip
    assert hausdorff(fill.polygons[0], ref) <= 0.1


@pytest.mark.parametrize("closed", [False, True])
@pytest.mark.parametrize("step, width", [(2.0, 7.0), (10.0, 4.0)],
                         ids=["compressed-corners", "tilted-corners"])
def test_simplified_polygon_keeps_the_map(closed, step, width):
    """A polygon's straight sides sampled evenly (as a view map samples straight edges): the
    ribs tilt only on the pieces next to its corners (and, on short ones, the map compresses
    the inner side), so the simplified backbone must keep a vertex next to each corner. The
    map of the simplified backbone, at the same arc lengths, stays within twice the
    simplification's eps of the original's everywhere."""
    corners = np.array([[0, 0], [120, -20], [150, 60], [30, 90], [0, 0]], float) + 50
    sides = [np.linspace(a, b, int(np.ceil(np.hypot(*(b - a)) / step)) + 1)[:-1]
             for a, b in zip(corners[:-1], corners[1:], strict=True)]
    pts = np.vstack(sides + [corners[-1:]])
    if not closed:
        pts = pts[:-3]
    s = stroke(pts, width=width, mark={"type": "skeletal", "definition": "rectangle"})
    (fill,) = mark_fills(s)
    from linework.marks.skeletal_marks import _prepare

    (w,) = _prepare([s], ["s"], 0.1)[1]
    assert w.run.closed == closed and w.kept.sum() < len(pts) // 2
    own = SkeletalMap(Path.polyline(pts, closed=closed), width=width, joint="round",
                      nonlocal_folds=False)  # fmt: skip
    simple = SkeletalMap(Path.polyline(w.run.points, closed=closed), width=width,
                         joint="round", nonlocal_folds=False)  # fmt: skip
    u = np.linspace(0, own.length, 5001)
    su = np.interp(u, w.s_full[w.kept], w.run.arclength)
    for v in (-0.5, 0.0, 0.5):
        a = simple.map_uv(su / simple.length, np.full_like(u, v))
        b = own.map_uv(u / own.length, np.full_like(u, v))
        assert np.hypot(*(a - b).T).max() <= 2 * 0.025, v
    ref = apply_stroke(builtin("rectangle"), Path.polyline(pts, closed=closed), width=width,
                       joint="round", tolerance=0.005)[0].polylines[0]  # fmt: skip
    assert hausdorff(fill.polygons[0], ref) <= 0.1


# -- the fold test -------------------------------------------------------------------------------


def random_run(rng, kind):
    n = int(rng.integers(4, 50))
    if kind == 0:  # a random walk that turns a lot
        ang = np.cumsum(rng.normal(0, rng.uniform(0.1, 1.5), n))
        step = rng.uniform(0.05, 4, n)
        p = np.cumsum(np.column_stack([np.cos(ang), np.sin(ang)]) * step[:, None], axis=0)
    elif kind == 1:  # a hairpin
        t = np.linspace(0, np.pi, n)
        r, leg = rng.uniform(0.5, 6), rng.uniform(2, 20)
        arc = np.column_stack([r * np.cos(t + np.pi / 2), r * np.sin(t + np.pi / 2)])
        p = np.vstack([[[leg, r]], arc, [[leg, -r]]])
    elif kind == 2:  # a spiral
        t = np.linspace(0, rng.uniform(2, 12), 3 * n)
        g = rng.uniform(0.2, 1.5)
        p = np.column_stack([(1 + g * t) * np.cos(t), (1 + g * t) * np.sin(t)])
    else:  # almost a loop
        t = np.linspace(0, 2 * np.pi * rng.uniform(0.9, 1.1), n)
        p = np.column_stack([5 * np.cos(t), 5 * np.sin(t)]) + rng.normal(0, 0.05, (n, 2))
    p = p[np.r_[True, np.hypot(*np.diff(p, axis=0).T) > 1e-6]]
    w = rng.uniform(0.5, 6) * (1 + 0.5 * rng.uniform(-1, 1) * np.linspace(0, 1, len(p)))
    return p, np.maximum(w, 0.1)


def changed_by_fold_avoidance(p, w, ext, closed=False):
    path = Path.polyline(p, closed=closed)
    width = float(w[0]) if np.all(w == w[0]) else knots(p, w)
    m = SkeletalMap(path, width=width, joint="round", extent=ext, nonlocal_folds=True,
                    fold_step=0.1)  # fmt: skip
    return m._cap is not None and min(m._cap[1].min(), m._cap[2].min()) < 1 - 1e-9


def test_fold_test_never_clears_a_run_that_fold_avoidance_changes():
    rng = np.random.default_rng(1)
    needed = cleared = 0
    for trial in range(120):
        p, w = random_run(rng, trial % 4)
        ext = (rng.uniform(0.5, 1.0), rng.uniform(0.5, 1.0))
        need = changed_by_fold_avoidance(p, w, ext)
        flag = needs_fold_avoidance([Run(p, w)], np.array([ext]))[0]
        assert flag or not need, trial
        needed += need
        cleared += not flag
    assert needed > 30 and cleared > 15  # the cases test both answers


def test_fold_test_on_loops(monkeypatch):
    """Loops too. The map's crossing search samples a loop's seam rib twice (at s = 0 and at
    s = L, as two ribs) and can take the coincident pair for a crossing; that artefact is
    removed here by giving coincident half-ribs one rib id."""
    original = deform._resolve_crossings

    def one_seam_rib(start, direc, reach, rib, **kw):
        n = len(rib) // 2
        same = (np.abs(start[:n, None] - start[None, :n]).max(-1) < 1e-9) & (
            np.abs(direc[:n, None] - direc[None, :n]).max(-1) < 1e-9)
        return original(start, direc, reach, np.tile(np.argmax(same, axis=1), 2), **kw)

    monkeypatch.setattr(deform, "_resolve_crossings", one_seam_rib)
    rng = np.random.default_rng(7)
    needed = cleared = 0
    for _ in range(80):
        n = int(rng.integers(5, 50))
        t = np.linspace(0, 2 * np.pi, n)
        r = rng.uniform(1, 8) * (1 + rng.uniform(0, 0.6) * np.sin(rng.integers(2, 6) * t))
        p = np.column_stack([r * np.cos(t), r * np.sin(t)]) + rng.normal(0, 0.2, (n, 2))
        p[-1] = p[0]
        p = p[np.r_[True, np.hypot(*np.diff(p, axis=0).T) > 1e-6]]
        if len(p) < 5:
            continue
        p[-1] = p[0]
        w = np.full(len(p), rng.uniform(0.3, 5))
        ext = (rng.uniform(0.5, 1.0), rng.uniform(0.5, 1.0))
        need = changed_by_fold_avoidance(p, w, ext, closed=True)
        flag = needs_fold_avoidance([Run(p, w, True)], np.array([ext]))[0]
        assert flag or not need
        needed += need
        cleared += not flag
    assert needed > 10 and cleared > 10


def test_fold_test_answers():
    line = np.column_stack([np.linspace(0, 100, 30), np.zeros(30)])
    t = np.linspace(0, np.pi, 40)
    arc = np.column_stack([50 * np.cos(t), 50 * np.sin(t)])
    zigzag = np.array([[0, 0], [40, 30], [80, 0], [120, 30]], float)
    hairpin = np.vstack([[[20, 1.0]], np.column_stack([np.cos(t + np.pi / 2),
                                                       np.sin(t + np.pi / 2)]), [[20, -1.0]]])
    runs = [Run(p, np.full(len(p), 4.0)) for p in (line, arc, zigzag, hairpin)]
    got = needs_fold_avoidance(runs, np.full((4, 2), 0.5))
    np.testing.assert_array_equal(got, [False, False, False, True])
    assert changed_by_fold_avoidance(hairpin, np.full(len(hairpin), 4.0), (0.5, 0.5))
    assert needs_fold_avoidance([], np.zeros((0, 2))).shape == (0,)


def test_convex_overlap():
    sq = np.array([[[0, 0], [1, 0], [1, 1], [0, 1]]], float)
    assert convex_overlap(sq, sq + [0.5, 0.5], 1e-9)[0]
    assert not convex_overlap(sq, sq + [1.0, 0.0], 1e-9)[0]  # touching is no overlap
    assert not convex_overlap(sq, sq + [2.0, 2.0], 1e-9)[0]
    tri = np.array([[[0, 0], [0, 0], [2, 0], [0, 2]]], float)  # a repeated point
    assert convex_overlap(tri, sq + [0.4, 0.4], 1e-9)[0]
    assert not convex_overlap(tri, sq + [1.1, 1.1], 1e-9)[0]  # beyond the hypotenuse


def test_staged_separating_axes_give_the_full_test():
    """The fold test's overlap: the lines tried first (any axes) never change the answer of
    the full separating-axis test (random convex point sets, axes, near misses)."""
    from linework.marks.skeletal_folds import _overlap

    rng = np.random.default_rng(21)
    m = 4000
    p = rng.normal(0, 1, (m, 5, 2)) + rng.normal(0, 1, (m, 1, 2))
    q = rng.normal(0, 1, (m, 5, 2)) * rng.uniform(0.1, 1, (m, 1, 1)) + rng.normal(0, 1, (m, 1, 2))
    q[:50] = p[:50] + [3.0, 0.0]  # translated copies: apart, or touching along an axis
    q[50:100, :3] = p[50:100, :3]  # sharing points
    ang = rng.uniform(0, 2 * np.pi, (5, m))
    unit = np.stack([np.cos(ang), np.sin(ang)], axis=-1)
    g = {name: unit[k] for k, name in enumerate(("across0", "across1", "t", "n", "spare"))}
    x, y = np.arange(m), np.arange(m)
    got = _overlap(g, x, y, p.transpose(1, 0, 2), q.transpose(1, 0, 2), 1e-9)
    np.testing.assert_array_equal(got, convex_overlap(p, q, 1e-9))
    assert 0.2 < got.mean() < 0.8  # both answers tested


def test_segment_distance_against_dense_samples():
    from linework.marks.skeletal_folds import _segment_distance

    rng = np.random.default_rng(22)
    m = 200
    a0, a1, b0, b1 = (rng.uniform(-5, 5, (m, 2)) for _ in range(4))
    b1[:40] = b0[:40]  # a point
    a1[40:80] = a0[40:80] + 0.3 * (b1[40:80] - b0[40:80])  # parallel
    b0[80:120], b1[80:120] = a0[80:120] + [0.0, 1.0], a1[80:120] + [0.0, 1.0]  # parallel
    got = _segment_distance(a0, a1, b0, b1)
    t = np.linspace(0, 1, 201)[:, None, None]
    pa, pb = a0 + t * (a1 - a0), b0 + t * (b1 - b0)  # (T, M, 2)
    dense = np.hypot(*(pa[:, None] - pb[None]).transpose(3, 0, 1, 2)).min(axis=(0, 1))
    assert np.all(got <= dense + 1e-12)
    assert np.all(dense - got <= 0.05)  # samples 1/200 of a segment (at most 15) apart
    assert np.sum(got == 0) > 10  # some cross


def test_fold_test_on_many_runs_at_once_is_each_runs_own():
    """Runs tested together (shifted apart, one k-d tree) get their answers alone."""
    rng = np.random.default_rng(23)
    runs, ext = [], []
    for trial in range(40):
        p, w = random_run(rng, trial % 4)
        closed = trial % 5 == 0 and len(p) > 5
        if closed:
            p, w = np.vstack([p, p[:1]]), np.r_[w, w[:1]]
        runs.append(Run(p * rng.uniform(0.5, 3), w, closed))
        ext.append((rng.uniform(0.5, 1.0), rng.uniform(0.5, 1.0)))
    together = needs_fold_avoidance(runs, np.array(ext))
    alone = [needs_fold_avoidance([r], np.array([e]))[0] for r, e in zip(runs, ext, strict=True)]
    np.testing.assert_array_equal(together, alone)
    assert 5 < together.sum() < 35


# -- simplification ------------------------------------------------------------------------------


def test_simplify_drops_collinear_vertices_and_keeps_ends():
    p = np.column_stack([np.linspace(0, 10, 11), np.zeros(11)])
    keep = simplify(p, np.zeros(11), [0, 11], 1e-3)
    np.testing.assert_array_equal(np.flatnonzero(keep), [0, 10])
    assert simplify(np.zeros((0, 2)), np.zeros(0), [0], 0.1).shape == (0,)


def test_simplify_keeps_the_map_points_within_eps():
    """Backbone points and rib tips of the dropped vertices are within eps of the simplified
    map's, at their arc lengths."""
    t = np.linspace(0, 3, 300)
    p = np.column_stack([40 * np.cos(t), 25 * np.sin(t)])
    for reach in (0.0, 2.0, 10.0):
        r = np.full(len(p), reach)
        keep = simplify(p, r, [0, len(p)], 0.02)
        q = p[keep]
        path = Path.polyline(q)
        m = SkeletalMap(path, width=2 * reach if reach else 1.0, joint="round",
                        nonlocal_folds=False)  # fmt: skip
        s = arclength(p) * (path.length / arclength(p)[-1])
        n = vertex_normals(p, np.array([0, len(p)]), np.zeros(1, bool))
        for v, sign in ((0.0, 0.0), (0.5, 1.0), (-0.5, -1.0)):
            if reach == 0 and v:
                continue
            mine = m.map_uv(s / path.length, np.full(len(p), v))
            want = p + sign * reach * n
            # dropped vertices within eps of the chords, the ribs at kept vertices (bisectors
            # of the new chords) within eps of their own: twice eps, and a little for the
            # ribs' scaling to a unit normal component in between
            assert np.abs(mine - want).max() <= 2.5 * 0.02, (reach, v)
        assert keep.sum() < (len(p) // 3 if reach < 5 else len(p))
    # wider marks keep more vertices on the same curve
    few = simplify(p, np.zeros(len(p)), [0, len(p)], 0.02).sum()
    many = simplify(p, np.full(len(p), 10.0), [0, len(p)], 0.02).sum()
    assert many > few


def test_simplify_many_polylines_at_once():
    rng = np.random.default_rng(4)
    parts = [wavy(rng, n=int(rng.integers(2, 90))) for _ in range(7)]
    offs = np.r_[0, np.cumsum([len(x) for x in parts])]
    reach = rng.uniform(0, 3, offs[-1])
    together = simplify(np.concatenate(parts), reach, offs, 0.05)
    for k, part in enumerate(parts):
        alone = simplify(part, reach[offs[k] : offs[k + 1]], [0, len(part)], 0.05)
        np.testing.assert_array_equal(together[offs[k] : offs[k + 1]], alone)


def _dp_one_by_one(p, reach, eps, closed=False):
    """Douglas–Peucker on one polyline, one interval at a time (recursion on a stack), with
    the map's error as simplify.py measures it: the reference for the vectorised levels."""
    from linework.marks.simplify import BLOCK

    n = vertex_normals(p, np.array([0, len(p)]), np.array([closed]))
    s = arclength(p)
    keep = np.zeros(len(p), bool)
    keep[[0, -1]] = True
    keep[0 : len(p) - 1 : BLOCK] = True
    stack = [(a, min(a + BLOCK, len(p) - 1)) for a in range(0, len(p) - 1, BLOCK)]
    while stack:
        a, b = stack.pop()
        if b - a < 2:
            continue
        d = p[b] - p[a]
        ln = np.hypot(*d)
        nc = np.array([-d[1], d[0]]) / ln if ln > 0 else n[a]
        na = nc if (a == 0 and not closed) else n[a]
        nb = nc if (b == len(p) - 1 and not closed) else n[b]
        span = s[b] - s[a]
        errs = []
        for k in range(a + 1, b):
            sig = (s[k] - s[a]) / span if span > 0 else 0.0
            rib = na + sig * (nb - na)
            comp = rib @ nc
            scale = (reach[a] + sig * (reach[b] - reach[a])) / (comp if abs(comp) > 1e-9 else 1)
            e0 = p[a] + sig * d - p[k]
            e1 = scale * rib - reach[k] * n[k]
            errs.append(np.sqrt(e0 @ e0 + e1 @ e1 + 2 * abs(e0 @ e1)))
        head = a == 0 and not closed and reach[a] * np.hypot(*(nc - n[a])) > eps
        tail = b == len(p) - 1 and not closed and reach[b] * np.hypot(*(nc - n[b])) > eps
        if max(errs) > eps or head or tail:
            mid = a + 1 + int(np.argmax(errs))
            mid = b - 1 if tail else mid
            mid = a + 1 if head else mid
            keep[mid] = True
            stack += [(a, mid), (mid, b)]
    return keep


def test_douglas_peucker_levels_are_the_recursion_one_interval_at_a_time():
    from linework.marks.simplify import _dp

    rng = np.random.default_rng(24)
    parts, reach, closed = [], [], []
    for k in range(30):
        p = wavy(rng, n=int(rng.integers(3, 60)), scale=float(rng.uniform(5, 80)))
        loop = k % 6 == 0 and len(p) > 4
        if loop:
            p = np.vstack([p, p[:1]])
        parts.append(p)
        reach.append(rng.uniform(0, 4) * np.ones(len(p)) + rng.uniform(0, 0.5, len(p)))
        closed.append(loop)
    offs = np.r_[0, np.cumsum([len(x) for x in parts])]
    got = _dp(np.concatenate(parts), np.concatenate(reach), offs, 0.05, np.array(closed))
    for k, p in enumerate(parts):
        want = _dp_one_by_one(p, reach[k], 0.05, closed[k])
        np.testing.assert_array_equal(got[offs[k] : offs[k + 1]], want, err_msg=str(k))


def test_run_arc_lengths_all_at_once():
    from linework.marks.skeletal_marks import _run_arclength

    rng = np.random.default_rng(25)
    parts = [rng.uniform(-50, 50, (int(rng.integers(1, 40)), 2)) for _ in range(12)]
    offs = np.r_[0, np.cumsum([len(x) for x in parts])]
    got = _run_arclength(np.concatenate(parts), offs)
    for k, p in enumerate(parts):
        np.testing.assert_allclose(got[offs[k] : offs[k + 1]], Run(p, np.ones(len(p))).arclength,
                                   rtol=0, atol=1e-9)  # fmt: skip


def test_marks_of_one_colour_and_of_varying_colour_together():
    """Each run's colour test is its own (all runs' spreads are taken at once)."""
    a = stroke([[0, 0], [40, 5], [80, 0]], 4)
    b = stroke([[0, 20], [40, 25], [80, 20]], 4)
    b.color[2] = [1.0, 0.0, 0.0]
    c = stroke([[0, 40], [40, 45], [80, 40]], 4, alpha=[1.0, 1.0, 0.5])
    for s in (a, b, c):
        s.mark = {"type": "skeletal", "definition": "taper"}
    fills = drawing_mark_fills([a, b, c])
    assert [f.shade is None for f in fills[0]] == [True]
    assert all(f.shade is not None for f in fills[1] + fills[2])


# -- polygons within the tolerance ---------------------------------------------------------------


@pytest.mark.parametrize("name", ["taper", "brush", "arrow", "rope"])
def test_polygons_are_within_tolerance_of_the_map(name):
    """Every output chord, sampled at 9 points, is within the tolerance of the exact map of
    the picture (the flattened picture's chord, mapped)."""
    rng = np.random.default_rng(9)
    d = builtin(name)
    tol = 0.05
    for _ in range(3):
        p = wavy(rng, n=25, scale=40)
        w = float(rng.uniform(2, 12))
        m = SkeletalMap(Path.polyline(p), width=w, joint="round", extent=d.extent(),
                        nonlocal_folds=False)  # fmt: skip
        ctrl = np.concatenate([sp.ctrl for it in d.items for sp in it.subpaths])
        ctrl = ctrl / [d.length, d.thickness] * [m.length, 1.0]
        lines = np.concatenate([sp.is_line for it in d.items for sp in it.subpaths])
        sub = np.concatenate([np.full(len(sp.ctrl), k) for k, sp in
                              enumerate(sp for it in d.items for sp in it.subpaths)])
        closed = np.ones(sub.max() + 1, bool)
        xy, along, offs = deform_polygons(m, ctrl, lines, sub, closed, np.full(len(ctrl), w),
                                          tol)  # fmt: skip
        # the exact image of the picture: dense points along every segment
        tt = np.linspace(0, 1, 400)
        c = ctrl[:, None]
        mt = 1 - tt[None, :, None]
        ti = tt[None, :, None]
        curve = (mt**3 * c[:, :, 0] + 3 * mt**2 * ti * c[:, :, 1] + 3 * mt * ti**2 * c[:, :, 2]
                 + ti**3 * c[:, :, 3]).reshape(-1, 2)  # fmt: skip
        exact = m.map_uv(curve[:, 0] / m.length, curve[:, 1])
        for k in range(len(offs) - 1):
            poly = xy[offs[k] : offs[k + 1]]
            sel = sub[np.repeat(np.arange(len(ctrl)), 400)] == k
            assert hausdorff(poly, exact[sel]) <= tol * 1.05
