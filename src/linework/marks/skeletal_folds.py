"""Which skeletal-mark runs need the map's non-local fold avoidance: a cheap, safe test.

``SkeletalMap(nonlocal_folds=True)`` (``skeletal/deform.py``) adjusts ribs in two stages:

1. a half-rib cast to *twice* its reach that meets another part of the path, farther along
   the path than twice the distance (``ds > 2 |hit|``), is stopped half way;
2. half-ribs that cross other half-ribs (not their own rib's other half) are shortened to the
   crossing.

It costs milliseconds per stroke, and on most strokes of a drawing it changes nothing. This
module proves, per run, that it would change nothing, from the backbone polyline alone; the
runs it cannot clear get their own map with fold avoidance.

The bound. On backbone segment ``i`` (from ``a`` to ``b``, unit tangent ``T``, left normal
``N``) a rib is ``x(σ) + g r(σ)`` with ``r = N + τ T``, the tilt ``τ`` linear from ``τ0``
(``tan`` of half the turn at ``a``) to ``τ1`` (minus that at ``b``); ``g`` is the distance
from the segment's line, at most the side's depth ``G = D c`` (the picture's extent ``D``,
width times extent, times the segment's compression ``c = min(1, 1 / (κ_eff D))`` on the
concave side, ``κ_eff = (τ0 − τ1) / ℓ``; joint and end factors only shorten it). All the ribs
of a segment and side pass through one point (the macroscopic centre of curvature ``X``,
``1/|κ_eff|`` deep), so they fill the convex *fan* with corners ``a``, ``b``, ``b ± G r1``,
``a ± G r0``; cast to ``2G`` they fill the convex hull of ``a``, ``b``, ``b ± 2G r1``,
``a ± 2G r0`` (which holds ``X`` when they pass it).

* Fans of the same segment lie on either side of it; fans of neighbouring segments on either
  side of the bisector at their shared vertex (on both sides of the path: the bisector is
  the line of the last rib of one and the first of the other). So stage 2 changes nothing if
  no two fans of segments that are not neighbours overlap.
* A ray of segment ``i`` stays inside its doubled fan. It can reach segment ``j`` only if the
  doubled fan meets ``j``; for a neighbour only through the part beyond ``X`` (before ``X``
  the fan lies on its own side of the bisector). So stage 1 changes nothing if no doubled fan
  meets a segment ``j`` that is not a neighbour with ``ds_max(i, j) > 2 dist(i, j)``, and no
  doubled fan's part beyond ``X`` meets a neighbour.

Candidates are the pairs whose bounding capsules (the segment, grown by the doubled reach
``2 G |r|``) meet, found with a k-d tree on points along the segments; each is then tested
exactly with separating axes. Touching (within 1e-9 of the drawing's size) does not count.
"""

from __future__ import annotations

import numpy as np

_MAX_TURN = np.pi - 1e-6  # as the map: a full reversal is clipped just short of it


def _pair_normals(pts):
    """Unit normals of the lines through every pair of a point set, shape (M, P(P-1)/2, 2)."""
    k = pts.shape[1]
    i, j = _PAIRS.get(k) or _PAIRS.setdefault(k, np.triu_indices(k, 1))
    d = pts[:, j] - pts[:, i]
    ln = np.hypot(d[..., 0], d[..., 1])
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = np.where(ln > 0, 1.0 / ln, 0.0)
    return np.stack([-d[..., 1] * inv, d[..., 0] * inv], axis=-1)


_PAIRS = {}


def convex_overlap(p, q, eps):
    """Whether the convex hulls of point sets overlap by more than ``eps``.

    Parameters
    ----------
    p : ndarray of shape (M, A, 2)
    q : ndarray of shape (M, B, 2)
    eps : float

    Returns
    -------
    ndarray of shape (M,), bool
        False where a line through two points of either set separates them (or leaves them
        less than ``eps`` of overlap): the hulls' edges are among those lines.
    """
    if len(p) == 0:
        return np.zeros(0, bool)
    axes = np.concatenate([_pair_normals(p), _pair_normals(q)], axis=1)
    ax, ay = axes[:, :, None, 0], axes[:, :, None, 1]
    pp = p[:, None, :, 0] * ax + p[:, None, :, 1] * ay
    qq = q[:, None, :, 0] * ax + q[:, None, :, 1] * ay
    gap = np.maximum(pp.min(axis=2) - qq.max(axis=2), qq.min(axis=2) - pp.max(axis=2))
    # a pair of coincident points gives no line (a zero axis): it separates nothing
    gap = np.where((axes[..., 0] == 0) & (axes[..., 1] == 0), -np.inf, gap)
    return np.all(gap < -eps, axis=1)


def _overlap(g, x, y, p, q, eps):
    """:func:`convex_overlap` of sets ``p`` (from segment ``x``) and ``q`` (segment ``y``).

    First, one direction at a time, the lines that separate them in most cases: across the
    end ribs of the two segments (the bisectors at their joints: a fan lies on one side of
    each of its end ribs' lines), then along the segments; only the pairs none of these
    separates get the full test.
    """
    out = np.zeros(len(x), bool)
    live = np.arange(len(x))
    for axis in (lambda k: g["across1"][x[k]], lambda k: g["across0"][y[k]],
                 lambda k: g["across0"][x[k]], lambda k: g["across1"][y[k]],
                 lambda k: g["t"][x[k]], lambda k: g["t"][y[k]]):
        if len(live) == 0:
            return out
        ax = axis(live)
        pp = np.einsum("mpk,mk->mp", p[live], ax)
        qq = np.einsum("mqk,mk->mq", q[live], ax)
        gap = np.maximum(pp.min(axis=1) - qq.max(axis=1), qq.min(axis=1) - pp.max(axis=1))
        live = live[gap < -eps]
    if len(live):
        out[live] = convex_overlap(p[live], q[live], eps)
    return out


def _segment_distance(a0, a1, b0, b1):
    """Smallest distance between segments ``a0-a1`` and ``b0-b1``, all of shape (M, 2)."""

    def point_seg(p, s0, s1):
        d = s1 - s0
        den = d[:, 0] ** 2 + d[:, 1] ** 2
        with np.errstate(divide="ignore", invalid="ignore"):
            t = ((p[:, 0] - s0[:, 0]) * d[:, 0] + (p[:, 1] - s0[:, 1]) * d[:, 1]) / den
        t = np.where(den > 0, np.clip(t, 0.0, 1.0), 0.0)
        return np.hypot(p[:, 0] - s0[:, 0] - t * d[:, 0], p[:, 1] - s0[:, 1] - t * d[:, 1])

    def cross(u, v):
        return u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]

    da, db = a1 - a0, b1 - b0
    o1, o2 = cross(da, b0 - a0), cross(da, b1 - a0)
    o3, o4 = cross(db, a0 - b0), cross(db, a1 - b0)
    meet = (o1 * o2 <= 0) & (o3 * o4 <= 0) & ((o1 != 0) | (o2 != 0))
    dist = np.minimum(np.minimum(point_seg(a0, b0, b1), point_seg(a1, b0, b1)),
                      np.minimum(point_seg(b0, a0, a1), point_seg(b1, a0, a1)))
    return np.where(meet, 0.0, dist)


def _segments(runs, extents):
    """Per-segment geometry of all runs, concatenated (see the module docstring)."""
    pts = np.concatenate([r.points for r in runs])
    wid = np.concatenate([r.width for r in runs])
    nv = np.array([len(r.points) for r in runs], np.int64)
    vstart = np.cumsum(nv) - nv
    m = nv - 1  # segments per run
    run_of = np.repeat(np.arange(len(runs)), m)
    seg_first = np.cumsum(m) - m
    index = np.arange(m.sum()) - seg_first[run_of]
    va = vstart[run_of] + index  # each segment's first vertex
    a, b = pts[va], pts[va + 1]
    seg_len = np.hypot(*(b - a).T)
    s0 = np.cumsum(seg_len) - seg_len
    s0 -= s0[seg_first][run_of]
    # the runs shifted apart in x (for the k-d search): each past the previous one's extent
    span = np.array([float(np.ptp(r.points[:, 0])) + 1.0 for r in runs])
    g = {"a": a, "b": b, "run": run_of, "i": index, "m": m[run_of],
         "closed": np.array([r.closed for r in runs], bool)[run_of], "s0": s0,
         "shift": (np.cumsum(span) - span)[run_of]}  # fmt: skip
    wa, wb = wid[va], wid[va + 1]
    e = g["b"] - g["a"]
    g["len"] = seg_len
    t = e / g["len"][:, None]
    nrm = np.stack([-t[:, 1], t[:, 0]], axis=1)
    # the turn from each segment to the next one of its run (a loop's last to its first)
    nxt = np.arange(1, len(t) + 1)
    last = g["i"] == g["m"] - 1
    nxt[last] = np.flatnonzero(g["i"] == 0)[g["run"][last]]
    free_end = last & ~g["closed"]
    tb = t[nxt]
    turn = np.arctan2(t[:, 0] * tb[:, 1] - t[:, 1] * tb[:, 0], np.einsum("ij,ij->i", t, tb))
    turn = np.where(free_end, 0.0, np.clip(turn, -_MAX_TURN, _MAX_TURN))
    turn = np.where(np.abs(turn) < 1e-12, 0.0, turn)
    half = np.tan(0.5 * turn)
    tau1 = -half
    tau0 = np.zeros_like(half)
    tau0[nxt] = half  # the turn at a segment's start is its predecessor's (0 at a free end)
    prv = np.empty_like(nxt)
    prv[nxt] = np.arange(len(nxt))
    free_start = np.zeros(len(nxt), bool)
    free_start[nxt[free_end]] = True
    keff = (tau0 - tau1) / g["len"]
    ext = extents[g["run"]]
    depth = {}
    for col, side, kappa in ((0, "l", np.maximum(keff, 0.0)), (1, "r", np.maximum(-keff, 0.0))):
        # compression at both ends (the width there), then the joint factors: the smaller of
        # the two pieces' compressions at a shared vertex
        with np.errstate(divide="ignore"):
            inv = np.where(kappa > 0, 1.0 / kappa, np.inf)
        da, db = wa * ext[:, col], wb * ext[:, col]
        ca, cb = np.minimum(1.0, inv / da), np.minimum(1.0, inv / db)
        f0 = np.where(free_start, 1.0, np.minimum(cb[prv], ca) / ca)
        f1 = np.where(free_end, 1.0, np.minimum(ca[nxt], cb) / cb)
        big = np.minimum(np.maximum(da, db), inv)
        # the ribs' common point: in front on the concave side (at 1 / κ), behind otherwise
        with np.errstate(divide="ignore"):
            behind = np.where((kappa == 0) & (keff != 0), 1.0 / np.abs(keff), np.inf)
        depth[side] = (big * f0, big * f1, big * np.maximum(f0, f1), inv, behind)
    g.update(t=t, n=nrm, tau0=tau0, tau1=tau1, keff=keff, depth=depth,
             r0=nrm + tau0[:, None] * t, r1=nrm + tau1[:, None] * t,
             rmax=np.sqrt(1.0 + np.maximum(tau0**2, tau1**2)))  # fmt: skip
    for name, r in (("across0", g["r0"]), ("across1", g["r1"])):
        ln = np.hypot(r[:, 0], r[:, 1])
        g[name] = np.stack([-r[:, 1] / ln, r[:, 0] / ln], axis=1)
    g["reach1"] = np.maximum(depth["l"][2], depth["r"][2]) * g["rmax"]
    g["reach2"] = 2.0 * g["reach1"]
    g["next"] = np.where(free_end, -1, nxt)
    return g


_SIGMA = np.linspace(0.0, 1.0, 17)


def _convex_excess(g0, g1, behind):
    """How far the ribs on a convex side may reach past the straight edge between their end
    depths, shape (N,).

    The ribs' depth is at most ``g0^(1-σ) g1^σ`` (the map's geometric blend of its joint
    factors). Their lines meet behind the segment, ``behind`` away, so points of one depth lie
    on a line, and the straight edge between the end depths has depth
    ``H (1 / ((1 - σ) / (1 + g0 / H) + σ / (1 + g1 / H)) - 1)`` along rib ``σ`` (``H`` =
    ``behind``; linear in ``σ`` when the ribs are parallel). Where the blend exceeds it (only
    for ribs fanning out fast between very different end depths) the edge is pushed out by the
    largest excess on a grid of ``σ``, with a margin for between the grid's points.
    """
    sig = _SIGMA[None, :]
    a, b = g0[:, None], g1[:, None]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        geo = a ** (1.0 - sig) * b**sig
        h = behind[:, None]
        edge = np.where(np.isfinite(h), h * (1.0 / ((1.0 - sig) / (1.0 + a / h)
                                                   + sig / (1.0 + b / h)) - 1.0),
                        (1.0 - sig) * a + sig * b)  # fmt: skip
    over = np.nan_to_num(geo - edge, nan=0.0).max(axis=1)
    return np.where(over > 0, 1.5 * over, 0.0)


def _fans(g, idx, side, scale):
    """Points whose hull holds the ribs of segments ``idx`` on one side, shape (M, 5, 2).

    ``side`` is +1 (left) or -1 (right); ``scale`` 1 for the ribs, 2 for the rays cast to
    twice their reach (see the module docstring).
    """
    g0, g1, gmax, front, behind = (d[idx] for d in g["depth"]["l" if side > 0 else "r"])
    g0, g1, gmax = scale * g0, scale * g1, scale * gmax
    a, b = g["a"][idx], g["b"][idx]
    r0, r1 = side * g["r0"][idx], side * g["r1"][idx]
    # on the concave side the ribs converge: the straight edge between the end depths bounds
    # them while they stay short of their common point; past it the largest depth does (with
    # the common point itself); on the convex side the edge pushed out where needed
    concave = np.isfinite(front)
    short = concave & (gmax <= front)
    past = concave & ~short
    push = np.zeros(len(idx))
    some = np.flatnonzero(~concave & (g0 != g1))  # equal end depths: the edge is exact
    if len(some):
        push[some] = _convex_excess(g0[some], g1[some], behind[some])
    d0 = np.where(past, gmax, g0 + push)[:, None]
    d1 = np.where(past, gmax, g1 + push)[:, None]
    centre = np.where(past[:, None], a + np.where(past, front, 0.0)[:, None] * r0, a)
    return np.stack([a, b, b + d1 * r1, a + d0 * r0, centre], axis=1)


def _candidates(g):
    """Pairs ``i < j`` of segments of one run whose doubled-reach capsules may meet.

    Pairs close along the run (less than a search radius of arc length between them) are
    listed by index. Pairs farther along it are found with a k-d tree on points along the
    segments, the runs shifted apart so that they never meet: any two points of the two
    capsules' segments within their reach of each other have sample points within the
    radius. Segments of unusual reach (next to sharp turns) search with their own radius.
    """
    from scipy.spatial import cKDTree

    reach = g["reach2"]
    nseg = len(reach)
    srt = np.sort(reach)
    # the reach searched for by all (a few segments beside sharp turns may reach farther:
    # they search with their own radius), and the sample spacing: twice that, or half the
    # usual segment where segments are long (a simplified backbone); larger spacings give
    # fewer samples and, with the radius grown to match, fewer pairs
    usual = min(float(srt[-1]), 3.0 * float(srt[min(nseg - 1, int(0.95 * nseg))]))
    h = max(2.0 * usual, 0.5 * float(np.partition(g["len"], nseg // 2)[nseg // 2]), 1e-9)
    r = h + 2.0 * usual
    r_wide = h + usual + float(srt[-1])
    # near along the run: segments j > i + 1 starting within r of i's end
    s_glob = g["s0"] + g["run"] * (float(np.sum(g["len"])) + 4.0 * r_wide)
    end = s_glob + g["len"]
    wide = reach > usual
    window = np.where(wide, r_wide, r)
    hi = np.searchsorted(s_glob, end + window, side="right")
    cnt = np.maximum(hi - np.arange(nseg) - 2, 0)
    i_near = np.repeat(np.arange(nseg), cnt)
    j_near = i_near + 2 + np.arange(cnt.sum()) - np.repeat(np.cumsum(cnt) - cnt, cnt)
    pairs_i, pairs_j = [i_near], [j_near]
    for first in np.flatnonzero(g["closed"] & (g["i"] == 0)):
        # a loop's end is near its start along the loop: pair them directly
        idx = np.arange(first, first + g["m"][first])
        total = g["s0"][idx[-1]] + g["len"][idx[-1]]
        k = idx[g["s0"][idx] <= r_wide]
        k2 = idx[g["s0"][idx] + g["len"][idx] >= total - r_wide]
        ii, jj = np.meshgrid(k, k2, indexing="ij")
        pairs_i.append(ii.ravel())
        pairs_j.append(jj.ravel())
    # far along the run, near in space
    n = np.maximum(1, np.ceil(g["len"] / h)).astype(np.int64)
    seg = np.repeat(np.arange(nseg), n)
    f = (np.arange(len(seg)) - np.repeat(np.cumsum(n) - n, n) + 0.5) / n[seg]
    pts = g["a"][seg] + f[:, None] * (g["b"][seg] - g["a"][seg])
    pts[:, 0] += g["shift"][seg] + g["run"][seg] * (r_wide + h + 1.0)
    ps = s_glob[seg] + f * g["len"][seg]
    tree = cKDTree(pts)
    got = [tree.query_pairs(r, output_type="ndarray")]
    few = np.flatnonzero(wide[seg])
    if len(few):
        m = cKDTree(pts[few]).sparse_distance_matrix(tree, r_wide, output_type="ndarray")
        got.append(np.column_stack([few[m["i"]], m["j"]]))
    far_i, far_j = [], []
    for pr in got:
        a, b = pr[:, 0], pr[:, 1]
        far = np.abs(ps[a] - ps[b]) > np.minimum(window[seg[a]], window[seg[b]])
        far_i.append(seg[a[far]])
        far_j.append(seg[b[far]])
    fi, fj = np.concatenate(far_i), np.concatenate(far_j)
    if len(fi):
        # many sample pairs per segment pair: once each (the near pairs are unique already)
        code = np.unique(np.minimum(fi, fj) * np.int64(nseg) + np.maximum(fi, fj))
        pairs_i.append(code // nseg)
        pairs_j.append(code % nseg)
    i = np.concatenate(pairs_i)
    j = np.concatenate(pairs_j)
    keep = (g["run"][i] == g["run"][j]) & (i != j)
    return i[keep], j[keep]


def needs_fold_avoidance(runs, extents):
    """Whether fold avoidance might change each run's mark (False: it provably does not).

    Parameters
    ----------
    runs : list of skeletal_chain.Run
    extents : ndarray of shape (R, 2)
        The picture's extent left and right of its backbone, in widths, per run.

    Returns
    -------
    ndarray of shape (R,), bool
    """
    flag = np.zeros(len(runs), bool)
    if not runs:
        return flag
    g = _segments(runs, np.asarray(extents, float))
    eps = 1e-9 * max(1.0, float(np.abs(g["a"]).max()))
    i, j = _candidates(g)
    if len(i) == 0:
        return flag
    neighbours = (g["next"][i] == j) | (g["next"][j] == i)
    dist = _segment_distance(g["a"][i], g["b"][i], g["a"][j], g["b"][j])
    near = dist <= g["reach2"][i] + g["reach2"][j]
    i, j, neighbours, dist = i[near], j[near], neighbours[near], dist[near]
    everyone = np.arange(len(g["len"]))
    fans = {(side, k): _fans(g, everyone, side, k) for side in (1.0, -1.0) for k in (1.0, 2.0)}
    tests_x, tests_y, tests_p, tests_q, tests_row = [], [], [], [], []

    def test(rows, x, y, p, q):
        tests_x.append(x)
        tests_y.append(y)
        tests_p.append(p)
        tests_q.append(q)
        tests_row.append(rows)

    # every segment as a point set of the fans' size (its end repeated)
    as_set = np.stack([g["a"], g["b"], g["b"], g["b"], g["b"]], axis=1)

    def seg_points(y):
        return as_set[y]

    # stage 2: fans of segments that are not neighbours
    sel = np.flatnonzero(~neighbours & (dist <= g["reach1"][i] + g["reach1"][j]))
    x, y = i[sel], j[sel]
    for si in (1.0, -1.0):
        for sj in (1.0, -1.0):
            test(sel, x, y, fans[si, 1.0][x], fans[sj, 1.0][y])
    # stage 1: doubled fans against segments far enough along the run
    ds = g["s0"][j] + g["len"][j] - g["s0"][i]
    loop = g["closed"][i]
    if loop.any():
        runlen = (g["s0"] + g["len"])[np.cumsum(np.bincount(g["run"], minlength=len(runs)))
                                      - 1][g["run"][i]]
        # round a loop the other way: from the start of j through the seam to the end of i
        other = runlen - g["s0"][j] + g["s0"][i] + g["len"][i]
        ds = np.where(loop, np.minimum(ds, other), ds)
    cast = ~neighbours & (ds > 2.0 * dist)
    for x_of, y_of in ((i, j), (j, i)):
        sel = np.flatnonzero(cast & (dist <= g["reach2"][x_of]))
        x, y = x_of[sel], y_of[sel]
        for side in (1.0, -1.0):
            test(sel, x, y, fans[side, 2.0][x], seg_points(y))
    # stage 1 for neighbours: only the doubled fan's part beyond the centre of curvature
    for x_of, y_of in ((i, j), (j, i)):
        for side in (1.0, -1.0):
            _, _, gmax, hcc, _ = (d[x_of] for d in g["depth"]["l" if side > 0 else "r"])
            sel = np.flatnonzero(neighbours & (2.0 * gmax > hcc))
            x, y = x_of[sel], y_of[sel]
            # the far corners and the centre of curvature (the first two repeated)
            tri = fans[side, 2.0][x][:, [2, 3, 4, 4, 4]]
            test(sel, x, y, tri, seg_points(y))
    rows = np.concatenate(tests_row)
    hit = _overlap(g, np.concatenate(tests_x), np.concatenate(tests_y),
                   np.concatenate(tests_p), np.concatenate(tests_q), eps)
    bad = np.zeros(len(i), bool)
    bad[rows[hit]] = True
    flag[np.unique(g["run"][i[bad]])] = True
    return flag


__all__ = ["convex_overlap", "needs_fold_avoidance"]
