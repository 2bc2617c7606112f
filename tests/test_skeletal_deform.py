"""The deformation map: analytic identities, MCC, joints, fold avoidance, subdivision."""

import math

import numpy as np
import pytest

from linework.errors import DocumentError
from linework.skeletal.deform import SkeletalMap, deform_segments
from linework.skeletal.path import Path

RNG = np.random.default_rng(5)


def _grid(nu=200, nv=50, umin=0.0, umax=1.0):
    u = np.linspace(umin, umax, nu)
    v = np.linspace(-0.5, 0.5, nv)
    uu, vv = np.meshgrid(u, v, indexing="ij")
    return uu.ravel(), vv.ravel()


def _jacobian(smap, u, v, h=1e-6):
    """Finite-difference Jacobian determinant; each v-side differenced on its own side."""
    sgn = np.where(v >= 0, 1.0, -1.0)
    vin = v - sgn * 2 * h  # keep the stencil on one side of the backbone
    xu = (smap.map_uv(u + h, vin) - smap.map_uv(u - h, vin)) / (2 * h)
    xv = (smap.map_uv(u, vin + h) - smap.map_uv(u, vin - h)) / (2 * h)
    return xu[:, 0] * xv[:, 1] - xu[:, 1] * xv[:, 0]


def _proper_crossings(seg):
    """Number of pairs of segments (M, 2, 2) crossing strictly inside both."""
    a, b = seg[:, 0], seg[:, 1]
    d = b - a
    n = len(seg)
    i, j = np.triu_indices(n, 1)
    den = d[i, 0] * d[j, 1] - d[i, 1] * d[j, 0]
    w = a[j] - a[i]
    with np.errstate(divide="ignore", invalid="ignore"):
        ti = (w[:, 0] * d[j, 1] - w[:, 1] * d[j, 0]) / den
        tj = (w[:, 0] * d[i, 1] - w[:, 1] * d[i, 0]) / den
    eps = 1e-9
    hit = (np.abs(den) > 1e-14) & (ti > eps) & (ti < 1 - eps) & (tj > eps) & (tj < 1 - eps)
    return int(np.sum(hit))


def _area(poly):
    x, y = poly[:, 0], poly[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def test_straight_path_reference_length_and_width_is_identity():
    L, T = 37.5, 6.25
    smap = SkeletalMap(Path.polyline([(0, 0), (L, 0)]), width=T)
    u = RNG.uniform(-0.1, 1.1, 1000)
    v = RNG.uniform(-0.7, 0.7, 1000)
    x = smap.map_uv(u, v)
    assert np.max(np.abs(x - np.c_[u * L, v * T])) <= 1e-12 * L


def test_straight_cubic_path_is_identity_too():
    # a straight cubic with uneven speed: arc length, not the parameter, carries u
    L, T = 10.0, 2.0
    smap = SkeletalMap(Path.from_pieces([("cubic", (0, 0), (0.1, 0), (2, 0), (L, 0))]), width=T)
    u = RNG.uniform(0, 1, 500)
    v = RNG.uniform(-0.5, 0.5, 500)
    assert np.max(np.abs(smap.map_uv(u, v) - np.c_[u * L, v * T])) <= 1e-12 * L


@pytest.mark.parametrize("angle,scale", [(0.7, 1.0), (2.0, 3.5), (-1.2, 0.25)])
def test_rotating_and_scaling_the_path_rotates_and_scales_the_result(angle, scale):
    base = Path.from_pieces([("cubic", (0, 0), (3, 4), (7, -2), (10, 1)), ("line", (10, 1),
                                                                            (14, 6))])
    c, s = math.cos(angle), math.sin(angle)
    m = np.array([[scale * c, -scale * s, 5.0], [scale * s, scale * c, -2.0]])
    moved = base.transformed(m)
    a = SkeletalMap(base, width=2.0, joint="round")
    b = SkeletalMap(moved, width=2.0 * scale, joint="round")
    u = RNG.uniform(0, 1, 800)
    v = RNG.uniform(-0.5, 0.5, 800)
    xa = a.map_uv(u, v) @ m[:, :2].T + m[:, 2]
    xb = b.map_uv(u, v)
    assert np.max(np.abs(xa - xb)) <= 1e-9 * scale * base.length


@pytest.mark.parametrize("radius,width", [(3.0, 4.0), (10.0, 19.0), (1.0, 0.3)])
def test_circular_arc_offset_rule(radius, width):
    centre = np.array([2.0, -1.0])
    smap = SkeletalMap(Path.arc(centre, radius, 0.4, 2.5), width=width)
    u, v = _grid(60, 21)
    x = smap.map_uv(u, v)
    dist = np.linalg.norm(x - centre, axis=1)
    assert np.max(np.abs(dist - (radius - v * width))) <= 1e-12 * radius


def _mcc(a, j, b):
    """Intersection of the angle bisectors at the ends of segment a–j of polyline a, j, b."""
    t1 = (j - a) / np.linalg.norm(j - a)
    t2 = (b - j) / np.linalg.norm(b - j)
    n1 = np.array([-t1[1], t1[0]])
    n2 = np.array([-t2[1], t2[0]])
    bis = n1 + n2
    # start rib is the normal at a; solve a + x n1 = j + y bis
    mat = np.c_[n1, -bis]
    x, _ = np.linalg.solve(mat, j - a)
    return a + x * n1


def test_every_rib_of_a_polyline_segment_passes_through_its_mcc():
    pts = np.array([[0.0, 0.0], [10.0, 0.0], [14.0, 7.0], [22.0, 6.0], [25.0, -3.0]])
    path = Path.polyline(pts)
    smap = SkeletalMap(path, width=3.0)
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    cum = np.concatenate([[0], np.cumsum(seg)]) / path.length
    # an independent MCC for the inner segments: bisectors at both of its joints
    for i in (1, 2):
        a, b = pts[i], pts[i + 1]
        ta = (a - pts[i - 1]) / seg[i - 1]
        tm = (b - a) / seg[i]
        tb = (pts[i + 2] - b) / seg[i + 1]

        def n(t):
            return np.array([-t[1], t[0]])

        ba, bb = n(ta) + n(tm), n(tm) + n(tb)
        x, _ = np.linalg.solve(np.c_[ba, -bb], b - a)
        mcc = a + x * ba
        u = np.linspace(cum[i], cum[i + 1], 50)[1:-1]
        ribs = smap.ribs(u)
        d = ribs[:, 1] - ribs[:, 0]
        w = mcc - ribs[:, 0]
        resid = np.abs(d[:, 0] * w[:, 1] - d[:, 1] * w[:, 0]) / np.linalg.norm(d, axis=1)
        assert np.max(resid) <= 1e-12 * path.length
    # first segment: the start rib is the normal there, the end rib the bisector
    mcc0 = _mcc(pts[0], pts[1], pts[2])
    ribs = smap.ribs(np.linspace(0, cum[1], 30)[1:-1])
    d = ribs[:, 1] - ribs[:, 0]
    w = mcc0 - ribs[:, 0]
    assert np.max(np.abs(d[:, 0] * w[:, 1] - d[:, 1] * w[:, 0]) / np.linalg.norm(d, axis=1)) \
        <= 1e-12 * path.length


@pytest.mark.parametrize("joint", ["mitre", "bevel", "round"])
@pytest.mark.parametrize("turn", [30.0, 90.0, -120.0, 170.0])
def test_joint_zones_meet_without_a_gap(joint, turn):
    th = math.radians(turn)
    pts = [(0, 0), (5, 0), (5 + 5 * math.cos(th), 5 * math.sin(th)), (2, 8)]
    path = Path.polyline(pts)
    smap = SkeletalMap(path, width=4.0, joint=joint)
    v = np.linspace(-0.5, 0.5, 41)
    for uj in smap.breaks():
        left = smap.map_uv(np.full_like(v, uj - 1e-13), v)
        right = smap.map_uv(np.full_like(v, uj + 1e-13), v)
        assert np.max(np.linalg.norm(left - right, axis=1)) <= 1e-9
        # and the whole map is continuous across the joint zone
        us = uj + np.linspace(-1e-3, 1e-3, 201)
        x = smap.map_uv(np.repeat(us, len(v)), np.tile(v, len(us))).reshape(len(us), len(v), 2)
        step = np.max(np.linalg.norm(np.diff(x, axis=0), axis=2))
        assert step <= 1e-3 * path.length


def test_round_and_bevel_outer_edges():
    th = math.radians(90)
    path = Path.polyline([(0, 0), (10, 0), (10 + 10 * math.cos(th), 10 * math.sin(th))])
    w = 4.0
    u = np.linspace(0.3, 0.7, 401)
    rnd = SkeletalMap(path, width=w, joint="round").map_uv(u, np.full_like(u, -0.5))
    # near the joint the outer edge never comes closer than W/2 to it (no pinch) and the
    # round joint's edge lies on the circle of radius W/2 inside the wedge
    dist = np.linalg.norm(rnd - [10, 0], axis=1)
    assert np.min(dist) >= w / 2 * (1 - 1e-9)
    wedge = (rnd[:, 0] > 10) & (rnd[:, 1] < 0)
    assert np.any(wedge)
    assert np.allclose(dist[wedge], w / 2, atol=1e-9)
    mit = SkeletalMap(path, width=w, joint="mitre").map_uv(np.array([0.5]), np.array([-0.5]))
    assert np.allclose(mit, [[12, -2]], atol=1e-12)
    bev = SkeletalMap(path, width=w, joint="bevel").map_uv(np.array([0.5]), np.array([-0.5]))
    assert np.allclose(bev, [[11, -1]], atol=1e-12)


def test_mitre_limit_falls_back_to_bevel():
    th = math.radians(150)  # mitre length ratio 1/cos(75°) = 3.86
    path = Path.polyline([(0, 0), (10, 0), (10 + 10 * math.cos(th), 10 * math.sin(th))])
    ratio = 1 / math.cos(math.radians(75))
    u = np.array([0.5])
    v = np.array([-0.5])
    lo = SkeletalMap(path, width=2.0, joint="mitre", miter_limit=ratio * (1 - 1e-9))
    hi = SkeletalMap(path, width=2.0, joint="mitre", miter_limit=ratio * (1 + 1e-9))
    bev = SkeletalMap(path, width=2.0, joint="bevel")
    assert np.allclose(lo.map_uv(u, v), bev.map_uv(u, v), atol=1e-12)
    assert abs(np.linalg.norm(hi.map_uv(u, v) - [10, 0]) - ratio) < 1e-9


def _fold_checks(smap, nu=200, nv=50):
    u, v = _grid(nu, nv, 0.002, 0.998)
    det = _jacobian(smap, u, v)
    scale = smap.length
    assert np.min(det) >= -1e-6 * scale, np.min(det)
    ribs = smap.ribs(np.linspace(0.0, 1.0, 401))
    assert _proper_crossings(ribs) == 0
    # closed sub-paths keep their orientation: little squares all over the band
    for u0 in np.linspace(0.02, 0.9, 23):
        for v0 in (-0.5, -0.25, 0.0, 0.25):
            sq = np.array([[u0, v0], [u0 + 0.05, v0], [u0 + 0.05, v0 + 0.25], [u0, v0 + 0.25]])
            t = np.linspace(0, 1, 30, endpoint=False)
            ring = np.concatenate([sq[k] + t[:, None] * (sq[(k + 1) % 4] - sq[k])
                                   for k in range(4)])
            assert _area(smap.map_uv(ring[:, 0], ring[:, 1])) >= 0.0


@pytest.mark.parametrize("joint", ["mitre", "bevel", "round"])
def test_no_fold_at_170_degree_turn_with_width_twice_the_segment(joint):
    ell = 1.0
    th = math.radians(170)
    path = Path.polyline([(0, 0), (ell, 0), (ell + ell * math.cos(th), ell * math.sin(th))])
    smap = SkeletalMap(path, width=2 * ell, joint=joint, miter_limit=100.0)
    _fold_checks(smap)
    # and the same turning right
    path = Path.polyline([(0, 0), (ell, 0), (ell + ell * math.cos(th), -ell * math.sin(th))])
    _fold_checks(SkeletalMap(path, width=2 * ell, joint=joint, miter_limit=100.0))


def test_naive_normals_would_fold_there():
    # the test above can fail: without compression the Jacobian goes negative
    th = math.radians(170)
    path = Path.polyline([(0, 0), (1, 0), (1 + math.cos(th), math.sin(th))])
    smap = SkeletalMap(path, width=2.0, nonlocal_folds=False)
    smap._fast = None  # the general code path, which the patch below reaches
    smap._f = {"l": (np.ones(2), np.ones(2)), "r": (np.ones(2), np.ones(2))}
    orig = smap._raw_factors

    def naive(*args):
        ml, mr, r, k = orig(*args)
        return np.ones_like(ml), np.ones_like(mr), r, k

    smap._raw_factors = naive
    u, v = _grid(100, 20, 0.01, 0.99)
    assert np.min(_jacobian(smap, u, v)) < 0


@pytest.mark.parametrize("joint", ["mitre", "round"])
def test_no_fold_on_a_u_turn_tighter_than_half_the_width(joint):
    w = 4.0
    # a smooth U-turn: a half circle of radius 0.3 W
    _fold_checks(SkeletalMap(Path.arc((0, 0), 0.3 * w, 0.0, math.pi), width=w, joint=joint))
    _fold_checks(SkeletalMap(Path.arc((0, 0), 0.3 * w, 0.0, -math.pi), width=w, joint=joint))
    # a polyline U-turn: two right angles 0.4 W apart
    a = 0.4 * w
    path = Path.polyline([(0, a / 2), (0, 0), (a, 0), (a, a / 2)])
    _fold_checks(SkeletalMap(path, width=w, joint=joint))
    # a cubic hairpin with a curvature peak far tighter than W/2
    path = Path.from_pieces([("cubic", (0, 0), (6, 0), (6, 1), (0, 1))])
    _fold_checks(SkeletalMap(path, width=w, joint=joint))


def test_varying_width_shear_twist_and_reverse():
    path = Path.polyline([(0, 0), (10, 0)])
    smap = SkeletalMap(path, width=[(0, 2.0), (1, 4.0)], shear=math.radians(30))
    x = smap.map_uv(np.array([0.5]), np.array([0.5]))
    assert np.allclose(x, [[5 + 1.5 * math.tan(math.radians(30)), 1.5]], atol=1e-12)
    tw = SkeletalMap(path, width=2.0, twist=lambda u: np.pi / 3 * np.ones_like(u))
    assert np.allclose(tw.map_uv(np.array([0.2]), np.array([0.5])), [[2, 0.5]], atol=1e-12)
    rv = SkeletalMap(path, width=2.0, reverse=True)
    assert np.allclose(rv.map_uv(np.array([0.2]), np.array([0.5])), [[8, -1]], atol=1e-12)


def test_bad_parameters():
    path = Path.polyline([(0, 0), (1, 0)])
    with pytest.raises(DocumentError, match="unknown joint"):
        SkeletalMap(path, joint="square")
    with pytest.raises(DocumentError, match="miter_limit"):
        SkeletalMap(path, miter_limit=0.5)


def _check_tolerance(smap, ctrl, is_line, tol):
    seg, t, pts, end = deform_segments(smap, ctrl, is_line, tolerance=tol)
    worst = 0.0
    for k in range(len(ctrl)):
        m = seg == k
        ts = np.append(t[m], 1.0)
        xs = np.vstack([pts[m], end[k]])
        for a in range(len(ts) - 1):
            tt = np.linspace(ts[a], ts[a + 1], 33)
            c = ctrl[k]
            mt = 1 - tt[:, None]
            q = (mt**3 * c[0] + 3 * mt * mt * tt[:, None] * c[1]
                 + 3 * mt * tt[:, None] ** 2 * c[2] + tt[:, None] ** 3 * c[3])
            exact = smap.map_uv(q[:, 0], q[:, 1])
            ab = xs[a + 1] - xs[a]
            lam = np.clip((exact - xs[a]) @ ab / max(ab @ ab, 1e-300), 0, 1)
            dist = np.linalg.norm(exact - (xs[a] + lam[:, None] * ab), axis=1)
            worst = max(worst, float(dist.max()))
    return worst, len(pts)


@pytest.mark.parametrize("tol", [0.1, 0.01])
def test_adaptive_subdivision_stays_within_tolerance(tol):
    path = Path.from_pieces([("cubic", (0, 0), (40, 0), (60, 60), (100, 40)),
                             ("line", (100, 40), (130, 0)), ("line", (130, 0), (140, 50))])
    smap = SkeletalMap(path, width=12.0, joint="round")
    # straight picture lines across the band and along it, and a cubic
    lines = np.array([[[0.0, -0.5], [1.0, 0.5]], [[0.0, 0.3], [1.0, 0.3]],
                      [[0.1, 0.5], [0.9, -0.5]], [[0.55, -0.5], [0.56, 0.5]]])
    ctrl = np.stack([lines[:, 0], lines[:, 0] + (lines[:, 1] - lines[:, 0]) / 3,
                     lines[:, 0] + 2 * (lines[:, 1] - lines[:, 0]) / 3, lines[:, 1]], axis=1)
    cub = np.array([[[0.0, 0.0], [0.3, 0.5], [0.7, -0.5], [1.0, 0.0]]])
    ctrl = np.concatenate([ctrl, cub])
    is_line = np.array([True, True, True, True, False])
    worst, n = _check_tolerance(smap, ctrl, is_line, tol)
    assert worst <= tol
    assert n > 10  # a straight picture segment bends with the path


def test_straight_segment_bends_with_the_path():
    smap = SkeletalMap(Path.arc((0, 0), 10.0, 0.0, math.pi), width=2.0)
    line = np.array([[[0.0, 0.0], [1 / 3, 0.0], [2 / 3, 0.0], [1.0, 0.0]]])
    seg, t, pts, end = deform_segments(smap, line, np.array([True]), tolerance=0.1)
    allp = np.vstack([pts, end])
    assert np.allclose(np.linalg.norm(allp, axis=1), 10.0, atol=1e-9)
    assert len(allp) > 10


def _crossing_depth(seg):
    """Largest depth (length past the crossing, on the shorter side) of any rib crossing."""
    a, b = seg[:, 0], seg[:, 1]
    d = b - a
    i, j = np.triu_indices(len(seg), 1)
    den = d[i, 0] * d[j, 1] - d[i, 1] * d[j, 0]
    w = a[j] - a[i]
    with np.errstate(divide="ignore", invalid="ignore"):
        ti = (w[:, 0] * d[j, 1] - w[:, 1] * d[j, 0]) / den
        tj = (w[:, 0] * d[i, 1] - w[:, 1] * d[i, 0]) / den
    hit = (np.abs(den) > 1e-14) & (ti > 0) & (ti < 1) & (tj > 0) & (tj < 1)
    if not np.any(hit):
        return 0.0
    ln = np.linalg.norm(d, axis=1)
    di = np.minimum(ti, 1 - ti) * ln[i]
    dj = np.minimum(tj, 1 - tj) * ln[j]
    return float(np.max(np.minimum(di, dj)[hit]))


def test_path_ending_beside_its_start():
    # no joint there and no ray meets the path, yet the ribs of the two ends would cross
    w = 6.0
    path = Path.polyline([(0, 0), (10, 0), (10, 10), (0, 10), (0, 0.5)])
    smap = SkeletalMap(path, width=w)
    ribs = smap.ribs(np.linspace(0.001, 0.999, 301))
    plain = SkeletalMap(path, width=w, nonlocal_folds=False).ribs(np.linspace(0.001, 0.999, 301))
    assert _crossing_depth(plain) > 0.1 * w  # the unadjusted ribs do cross deeply
    # adjusted at samples D/64 apart; between samples a crossing stays far below the
    # output tolerance
    assert _crossing_depth(ribs) <= 2e-3 * w
    u, v = _grid(200, 40, 0.002, 0.998)
    assert np.min(_jacobian(smap, u, v)) >= 0.0


@pytest.mark.parametrize("kw", [dict(reverse=True), dict(shear=0.4), dict(twist=0.9),
                                dict(width=[(0.0, 4.0), (1.0, 14.0)], joint="bevel")])
def test_adaptive_subdivision_with_options(kw):
    path = Path.from_pieces([("line", (0, 0), (40, 0)), ("arc", (40, 20), 20, 20, 0.0,
                                                          -math.pi / 2, math.pi),
                             ("line", (40, 40), (10, 60))])
    args = dict(width=10.0, joint="round") | kw
    smap = SkeletalMap(path, **args)
    lines = np.array([[[0.0, -0.5], [1.0, 0.5]], [[0.0, 0.4], [1.0, 0.4]]])
    ctrl = np.stack([lines[:, 0], lines[:, 0] + (lines[:, 1] - lines[:, 0]) / 3,
                     lines[:, 0] + 2 * (lines[:, 1] - lines[:, 0]) / 3, lines[:, 1]], axis=1)
    worst, _ = _check_tolerance(smap, ctrl, np.array([True, True]), 0.05)
    assert worst <= 0.05


def _max_deviation(smap, ctrl, seg, t, pts, end, n=17):
    """Largest distance of the exact map from the output chords, sampled n per chord."""
    nxt = np.append(seg[1:] == seg[:-1], False)
    t1 = np.where(nxt, np.append(t[1:], 1.0), 1.0)
    x1 = np.where(nxt[:, None], np.roll(pts, -1, axis=0), end[seg])
    f = np.linspace(0.0, 1.0, n)[1:-1]
    tt = (t[:, None] + (t1 - t)[:, None] * f).ravel()
    ss = np.repeat(seg, len(f))
    c = ctrl[ss]
    mt = 1.0 - tt[:, None]
    q = (mt**3 * c[:, 0] + 3 * mt * mt * tt[:, None] * c[:, 1]
         + 3 * mt * tt[:, None] ** 2 * c[:, 2] + tt[:, None] ** 3 * c[:, 3])
    exact = smap.map_uv(q[:, 0], q[:, 1])
    a = np.repeat(pts, len(f), axis=0)
    b = np.repeat(x1, len(f), axis=0)
    ab = b - a
    lam = np.clip(np.sum((exact - a) * ab, axis=1) / np.maximum(np.sum(ab * ab, axis=1),
                                                                 1e-300), 0, 1)
    return float(np.max(np.linalg.norm(exact - (a + lam[:, None] * ab), axis=1)))


@pytest.mark.parametrize("trial", range(12))
def test_adaptive_subdivision_on_random_paths(trial):
    rng = np.random.default_rng(100 + trial)
    pieces, p = [], np.zeros(2)
    for _ in range(int(rng.integers(1, 5))):
        q = p + rng.normal(0, 20, 2)
        if rng.random() < 0.5:
            pieces.append(("line", p, q))
        else:
            pieces.append(("cubic", p, p + rng.normal(0, 15, 2), q + rng.normal(0, 15, 2), q))
        p = q
    path = Path.from_pieces(pieces)
    ts, te = path.end_tangents()
    if np.any(np.sum(te[:-1] * ts[1:], axis=1) < -0.95):
        pytest.skip("a turn of nearly 180° between pieces (a documented limitation)")
    smap = SkeletalMap(path, width=float(rng.uniform(2, 20)),
                       joint=("mitre", "bevel", "round")[trial % 3],
                       shear=float(rng.uniform(-0.5, 0.5)) * (trial % 2),
                       reverse=bool(trial % 4 == 0))
    a = rng.uniform([0, -0.5], [1, 0.5], (6, 2))
    b = rng.uniform([0, -0.5], [1, 0.5], (6, 2))
    lines = np.stack([a, a + (b - a) / 3, a + 2 * (b - a) / 3, b], axis=1)
    ctrl = np.concatenate([lines, rng.uniform([0, -0.5], [1, 0.5], (3, 4, 2))])
    is_line = np.r_[np.ones(6, bool), np.zeros(3, bool)]
    tol = 0.05
    seg, t, pts, end = deform_segments(smap, ctrl, is_line, tolerance=tol)
    assert _max_deviation(smap, ctrl, seg, t, pts, end) <= tol
