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

from linework.marks.vec2 import hypot

_MAX_TURN = np.pi - 1e-6  # as the map: a full reversal is clipped just short of it


def _pair_normals(pts):
    """Unit normals of the lines through every pair of a point set, shape (M, P(P-1)/2, 2)."""
    k = pts.shape[1]
    i, j = _PAIRS.get(k) or _PAIRS.setdefault(k, np.triu_indices(k, 1))
    d = pts[:, j] - pts[:, i]
    ln = hypot(d[..., 0], d[..., 1])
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


def _gaps(p, q, ax, ay):
    """How far point sets lie apart along axes (negative: they overlap by that much).

    Parameters
    ----------
    p, q : ndarray of shape (A, M, 2) and (B, M, 2)
        Point-major (the min and max over a set's points are then elementwise over whole
        arrays: numpy reduces a short last axis slowly).
    ax, ay : ndarray of shape (M,) or (K, M)
        Unit axes, by component.

    Returns
    -------
    ndarray of shape (M,) or (K, M)
    """
    if ax.ndim == 2:
        p, q = p[:, None], q[:, None]
    pp = p[..., 0] * ax + p[..., 1] * ay
    qq = q[..., 0] * ax + q[..., 1] * ay
    return np.maximum(pp.min(axis=0) - qq.max(axis=0), qq.min(axis=0) - pp.max(axis=0))


def _overlap(g, x, y, p, q, eps):
    """:func:`convex_overlap` of sets ``p`` (from segment ``x``) and ``q`` (segment ``y``).

    ``p`` and ``q`` are point-major, shape (5, M, 2). First the lines that separate them in
    most cases: across the end rib of ``x`` (the bisector at its end joint: a fan lies on one
    side of each of its end ribs' lines; this one alone separates almost every pair), then,
    for the rest, across the other end ribs, along the segments and across them (a fan lies
    on one side of its segment); only the pairs none of these separates get the full test.
    Any axis may serve: the smallest overlap of two convex sets over all directions is
    reached across one of their edges, which the full test tries, so the answer is the full
    test's whatever lines are tried first.
    """
    out = np.zeros(len(x), bool)
    live = np.flatnonzero(_gaps(p, q, g["across1"][:, 0][x], g["across1"][:, 1][x]) < -eps)
    if len(live) == 0:
        return out
    xl, yl = x[live], y[live]
    axes = np.stack([g["across0"].take(yl, axis=0), g["across0"].take(xl, axis=0),
                     g["across1"].take(yl, axis=0), g["t"].take(xl, axis=0),
                     g["t"].take(yl, axis=0), g["n"].take(xl, axis=0), g["n"].take(yl, axis=0)])
    p, q = p.take(live, axis=1), q.take(live, axis=1)
    gap = _gaps(p, q, axes[..., 0], axes[..., 1])
    keep = np.all(gap < -eps, axis=0)
    if keep.any():
        out[live[keep]] = convex_overlap(p.compress(keep, axis=1).transpose(1, 0, 2),
                                         q.compress(keep, axis=1).transpose(1, 0, 2), eps)
    return out


def _segment_distance(a0, a1, b0, b1):
    """Smallest distance between segments ``a0-a1`` and ``b0-b1``, all of shape (M, 2)."""
    # each end to the other segment: the four point-segment distances as one stack
    p = np.stack([a0, a1, b0, b1])
    s0 = np.stack([b0, b0, a0, a0])
    d = np.stack([b1 - b0, b1 - b0, a1 - a0, a1 - a0])
    px, py = p[..., 0] - s0[..., 0], p[..., 1] - s0[..., 1]
    dx, dy = d[..., 0], d[..., 1]
    den = dx**2 + dy**2
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (px * dx + py * dy) / den
    t = np.where(den > 0, np.clip(t, 0.0, 1.0), 0.0)
    each = hypot(px - t * dx, py - t * dy)
    dist = np.minimum(np.minimum(each[0], each[1]), np.minimum(each[2], each[3]))
    # segments that cross are at distance 0
    da, db = d[2], d[0]
    o1 = da[:, 0] * (b0 - a0)[:, 1] - da[:, 1] * (b0 - a0)[:, 0]
    o2 = da[:, 0] * (b1 - a0)[:, 1] - da[:, 1] * (b1 - a0)[:, 0]
    o3 = db[:, 0] * (a0 - b0)[:, 1] - db[:, 1] * (a0 - b0)[:, 0]
    o4 = db[:, 0] * (a1 - b0)[:, 1] - db[:, 1] * (a1 - b0)[:, 0]
    meet = (o1 * o2 <= 0) & (o3 * o4 <= 0) & ((o1 != 0) | (o2 != 0))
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
    a, b = pts.take(va, axis=0), pts.take(va + 1, axis=0)
    seg_len = hypot(*(b - a).T)
    s0 = np.cumsum(seg_len) - seg_len
    s0 -= s0[seg_first][run_of]
    # the runs shifted apart in x (for the k-d search): each past the previous one's extent
    span = np.maximum.reduceat(pts[:, 0], vstart) - np.minimum.reduceat(pts[:, 0], vstart) + 1.0
    g = {"a": a, "b": b, "run": run_of, "i": index, "m": m[run_of],
         "closed": np.array([r.closed for r in runs], bool)[run_of], "s0": s0,
         "shift": (np.cumsum(span) - span)[run_of]}  # fmt: skip
    wa, wb = wid[va], wid[va + 1]
    e = g["b"] - g["a"]
    g["len"] = seg_len
    t = np.stack([e[:, 0] / seg_len, e[:, 1] / seg_len], axis=1)
    nrm = np.stack([-t[:, 1], t[:, 0]], axis=1)
    # the turn from each segment to the next one of its run (a loop's last to its first)
    nxt = np.arange(1, len(t) + 1)
    last = g["i"] == g["m"] - 1
    nxt[last] = np.flatnonzero(g["i"] == 0)[g["run"][last]]
    free_end = last & ~g["closed"]
    tb = t.take(nxt, axis=0)
    turn = np.arctan2(t[:, 0] * tb[:, 1] - t[:, 1] * tb[:, 0],
                      t[:, 0] * tb[:, 0] + t[:, 1] * tb[:, 1])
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
    ext = extents.take(g["run"], axis=0)
    # both sides at once (row 0 left, row 1 right): the concave side's curvature
    kappa = np.stack([np.maximum(keff, 0.0), np.maximum(-keff, 0.0)])
    # compression at both ends (the width there), then the joint factors: the smaller of
    # the two pieces' compressions at a shared vertex
    with np.errstate(divide="ignore"):
        inv = np.where(kappa > 0, 1.0 / kappa, np.inf)
    da, db = wa * ext.T, wb * ext.T
    ca, cb = np.minimum(1.0, inv / da), np.minimum(1.0, inv / db)
    f0 = np.where(free_start, 1.0, np.minimum(cb.take(prv, axis=1), ca) / ca)
    f1 = np.where(free_end, 1.0, np.minimum(ca.take(nxt, axis=1), cb) / cb)
    big = np.minimum(np.maximum(da, db), inv)
    # the ribs' common point: in front on the concave side (at 1 / κ), behind otherwise
    with np.errstate(divide="ignore"):
        behind = np.where((kappa == 0) & (keff != 0), 1.0 / np.abs(keff), np.inf)
    # per side (2, S): depths at the ends and at most, the common point in front and behind
    g.update(d0=big * f0, d1=big * f1, dmax=big * np.maximum(f0, f1), front=inv,
             behind=behind)  # fmt: skip
    g.update(t=t, n=nrm, tau0=tau0, tau1=tau1, keff=keff,
             r0=np.stack([nrm[:, 0] + tau0 * t[:, 0], nrm[:, 1] + tau0 * t[:, 1]], axis=1),
             r1=np.stack([nrm[:, 0] + tau1 * t[:, 0], nrm[:, 1] + tau1 * t[:, 1]], axis=1),
             rmax=np.sqrt(1.0 + np.maximum(tau0**2, tau1**2)))  # fmt: skip
    for name, r in (("across0", g["r0"]), ("across1", g["r1"])):
        ln = hypot(r[:, 0], r[:, 1])
        g[name] = np.stack([-r[:, 1] / ln, r[:, 0] / ln], axis=1)
    g["reach1"] = np.maximum(g["dmax"][0], g["dmax"][1]) * g["rmax"]
    g["reach2"] = 2.0 * g["reach1"]
    g["next"] = np.where(free_end, -1, nxt)
    g["cx"], g["cy"] = 0.5 * (a[:, 0] + b[:, 0]), 0.5 * (a[:, 1] + b[:, 1])
    g["half"] = 0.5 * seg_len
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
    # the grid leading (shape (17, N)): the max over it is then elementwise over whole rows
    sig = _SIGMA[:, None]
    a, b = g0[None, :], g1[None, :]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        geo = a ** (1.0 - sig) * b**sig
        h = behind[None, :]
        edge = np.where(np.isfinite(h), h * (1.0 / ((1.0 - sig) / (1.0 + a / h)
                                                   + sig / (1.0 + b / h)) - 1.0),
                        (1.0 - sig) * a + sig * b)  # fmt: skip
    over = np.nan_to_num(geo - edge, nan=0.0).max(axis=0)
    return np.where(over > 0, 1.5 * over, 0.0)


def _all_fans(g):
    """Points whose hulls hold the ribs of every segment, shape (2, 2, 5, S, 2).

    Indexed ``[side, scale, point, segment]``: side 0 the left, 1 the right; scale 0 the
    ribs, 1 the rays cast to twice their reach (see the module docstring); point-major, as
    :func:`_overlap` takes them.
    """
    scale = np.array([1.0, 2.0])[None, :, None]
    g0, g1, gmax = scale * g["d0"][:, None], scale * g["d1"][:, None], scale * g["dmax"][:, None]
    front = np.broadcast_to(g["front"][:, None], g0.shape)
    behind = np.broadcast_to(g["behind"][:, None], g0.shape)
    a, b = g["a"], g["b"]
    side = np.array([1.0, -1.0])[:, None, None]
    # on the concave side the ribs converge: the straight edge between the end depths bounds
    # them while they stay short of their common point; past it the largest depth does (with
    # the common point itself); on the convex side the edge pushed out where needed
    concave = np.isfinite(front)
    past = concave & ~(gmax <= front)
    push = np.zeros(g0.shape)
    some = ~concave & (g0 != g1)  # equal end depths: the edge is exact
    if some.any():
        push[some] = _convex_excess(g0[some], g1[some], behind[some])
    d0 = np.where(past, gmax, g0 + push)
    d1 = np.where(past, gmax, g1 + push)
    centre = np.where(past, front, 0.0)
    out = np.empty((2, 2, 5, len(a), 2))
    out[:, :, 0] = a
    out[:, :, 1] = b
    # by component: numpy broadcasts a factor over the (x, y) pairs slowly
    for k in (0, 1):
        r0, r1 = side * g["r0"][:, k], side * g["r1"][:, k]  # (side, 1, S)
        out[:, :, 2, :, k] = b[:, k] + d1 * r1
        out[:, :, 3, :, k] = a[:, k] + d0 * r0
        out[:, :, 4, :, k] = np.where(past, a[:, k] + centre * r0, a[:, k])
    return out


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
    loops = np.flatnonzero(g["closed"] & (g["i"] == 0))
    if len(loops):
        # a loop's end is near its start along the loop: pair them directly (every segment
        # starting within r_wide of the seam with every one ending within r_wide before it)
        m = g["m"][loops]
        which = np.repeat(np.arange(len(loops)), m)
        idx = loops[which] + np.arange(m.sum()) - np.repeat(np.cumsum(m) - m, m)
        last = loops + m - 1
        total = (g["s0"][last] + g["len"][last])[which]
        head = g["s0"][idx] <= r_wide
        tail = g["s0"][idx] + g["len"][idx] >= total - r_wide
        k, k_loop = idx[head], which[head]
        k2 = idx[tail]
        n2 = np.bincount(which[tail], minlength=len(loops))
        first2 = np.cumsum(n2) - n2
        cnt2 = n2[k_loop]
        pairs_i.append(np.repeat(k, cnt2))
        pairs_j.append(k2[np.repeat(first2[k_loop], cnt2) + np.arange(cnt2.sum())
                          - np.repeat(np.cumsum(cnt2) - cnt2, cnt2)])  # fmt: skip
    # far along the run, near in space
    n = np.maximum(1, np.ceil(g["len"] / h)).astype(np.int64)
    seg = np.repeat(np.arange(nseg), n)
    f = (np.arange(len(seg)) - np.repeat(np.cumsum(n) - n, n) + 0.5) / n[seg]
    a_seg = g["a"].take(seg, axis=0)
    pts = a_seg + f[:, None] * (g["b"].take(seg, axis=0) - a_seg)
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
    # first a bound from the segments' midpoints (a segment lies within half its length of
    # its midpoint): most pairs listed for being near along the run are far apart in space
    reach = g["reach2"][i] + g["reach2"][j]
    gap = hypot(g["cx"][i] - g["cx"][j], g["cy"][i] - g["cy"][j]) - g["half"][i] - g["half"][j]
    maybe = gap <= reach * (1.0 + 1e-9) + eps
    i, j, reach = i[maybe], j[maybe], reach[maybe]
    neighbours = (g["next"][i] == j) | (g["next"][j] == i)
    dist = _segment_distance(g["a"].take(i, axis=0), g["b"].take(i, axis=0),
                             g["a"].take(j, axis=0), g["b"].take(j, axis=0))
    near = dist <= reach
    i, j, neighbours, dist = i[near], j[near], neighbours[near], dist[near]
    fans = _all_fans(g)  # [side, scale]
    tests_x, tests_y, tests_p, tests_q, tests_row = [], [], [], [], []

    def test(rows, x, y, p, q):
        tests_x.append(x)
        tests_y.append(y)
        tests_p.append(p)
        tests_q.append(q)
        tests_row.append(rows)

    # every segment as a point set of the fans' size (its end repeated)
    as_set = np.stack([g["a"], g["b"], g["b"], g["b"], g["b"]])
    # stage 2: fans of segments that are not neighbours
    sel = np.flatnonzero(~neighbours & (dist <= g["reach1"][i] + g["reach1"][j]))
    x, y = i[sel], j[sel]
    for si in (0, 1):
        for sj in (0, 1):
            test(sel, x, y, fans[si, 0].take(x, axis=1), fans[sj, 0].take(y, axis=1))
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
        for side in (0, 1):
            test(sel, x, y, fans[side, 1].take(x, axis=1), as_set.take(y, axis=1))
    # stage 1 for neighbours: only the doubled fan's part beyond the centre of curvature
    for x_of, y_of in ((i, j), (j, i)):
        for side in (0, 1):
            sel = np.flatnonzero(neighbours & (2.0 * g["dmax"][side, x_of] > g["front"][side,
                                                                                      x_of]))
            x, y = x_of[sel], y_of[sel]
            # the far corners and the centre of curvature (the last repeated)
            tri = fans[side, 1][[2, 3, 4, 4, 4]].take(x, axis=1)
            test(sel, x, y, tri, as_set.take(y, axis=1))
    rows = np.concatenate(tests_row)
    hit = _overlap(g, np.concatenate(tests_x), np.concatenate(tests_y),
                   np.concatenate(tests_p, axis=1), np.concatenate(tests_q, axis=1), eps)
    bad = np.zeros(len(i), bool)
    bad[rows[hit]] = True
    flag[np.unique(g["run"][i[bad]])] = True
    return flag


__all__ = ["convex_overlap", "needs_fold_avoidance"]
