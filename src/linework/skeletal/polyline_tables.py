"""Per-path tables of the skeletal map on polylines of constant width and twist.

On a polyline segment the curvature is 0, so the rib tilt ``τ`` is linear in the segment's
parameter ``σ``, ``κ_eff = −Δτ / ℓ`` is a constant and so is the compression; only the
joint outlines (bevel and round) and the non-local caps vary along a segment. Everything
the map of :class:`~linework.skeletal.deform.SkeletalMap` needs there is a per-segment
constant or a closed form, built here from the joints' columns (``_Joints`` in
:mod:`~linework.skeletal.deform`) in a few passes over the segments:

* :func:`polyline_geometry`: the segments' frames, tilts, compressions and joint wedges;
* :func:`polyline_end_factors`: the lateral factors at both ends of every segment and the
  corrections that make them agree across each joint. At a joint the rib is the bisector
  ``N_a − h T_a`` (``h = tan(θ/2)``), whose outer tip lies on the bisector inside the
  joint's wedge: there a round outline leaves ``q = 1 / √(1 + h²) = cos(θ/2)`` and a bevel
  ``q = 1 / (1 + h²) = cos²(θ/2)``, the same from both sides of the joint. So where no
  segment is compressed and no joint's wedge reaches across a whole segment the factors
  agree already and every correction is 1; otherwise they are matched joint by joint, the
  outline evaluated point by point (:func:`outline_lines`) only where a segment's other
  joint reaches across it;
* :func:`far_from_itself`: the cheap proof that the non-local fold analysis has nothing to
  do;
* :func:`outline_lines`: the outline factor of bevel and round joints in each segment's
  frame, for the points in a joint's wedge, from the joints' columns.

Per-segment columns are kept separate and contiguous (one ``take`` each is far cheaper than
gathering rows of a table). Side-dependent ones are arrays of shape (P, 2), side 0 the
right and 1 the left, kept raveled: entry ``2 k + side``, read by the map with one ``take``.
"""

from __future__ import annotations

import math

import numpy as np


def _at_starts(values, n, closed, fill):
    """Per-joint ``values`` (J,) at each segment's start joint, shape (n,).

    Joint ``i`` ends segment ``i`` and starts segment ``i + 1`` (a closed path's last joint
    starts segment 0).
    """
    out = np.empty(n, dtype=values.dtype)
    out[1:] = values[: n - 1]
    out[0] = values[-1] if closed else fill
    return out


def _at_ends(values, n, fill):
    """Per-joint ``values`` (J,) at each segment's end joint, shape (n,)."""
    if len(values) == n:
        return values
    out = np.empty(n, dtype=values.dtype)
    out[: len(values)] = values
    out[len(values):] = fill
    return out


def polyline_geometry(smap):
    """Per-segment constants of the map on a polyline of constant width and twist.

    Returns
    -------
    dict or None
        ``None`` unless the path is all lines and the width and twist are constants.
        Per segment (P,): ``ps`` (arc length at the start), ``inv`` (1 / length), ``ax``,
        ``ay`` (start point), ``ex``, ``ey`` (chord), ``tx``, ``ty`` (tangent), ``tau0``,
        ``dtau`` (tilt at the start and its change), ``taum`` (largest |tilt|), ``keff``,
        ``reach`` (how far into the segment, as a fraction, a joint's wedge can reach).
        Per segment and side (2 P,): ``c`` (compression), ``w0``, ``w1`` (the reach of the
        start and end joint's wedge on its convex side, -1 elsewhere), ``w1_from``
        (``1 − w1``). Per joint (J,): ``outlined`` (bevel or round, with a turn), ``left``
        (its convex side is the left); ``joint_ids`` (the outlined ones) with the entries
        ``at0``, ``at1`` (``2 k + side``) of their wedges at the segments they start and
        end. Flags: ``tight`` (a bend tight for the width), ``squeezed`` (a segment
        compressed), ``reach_all`` (a wedge across a whole segment), ``outline``.
    """
    path = smap.path
    if not path.all_lines or not all(hasattr(f, "constant")
                                     for f in (smap._width, smap._twist)):
        return None
    j = smap._j
    n = len(path.kinds)
    nj = len(j.s)
    closed = path.closed
    ell = path.piece_length
    inv = 1.0 / ell
    ex, ey = path.chords()
    tx, ty = path.tangent_columns()
    vx, vy = path.vertex_columns()
    dtau = j.tau1 - j.tau0
    keff = dtau * inv  # κ_eff = −Δτ / ℓ, negated below
    np.negative(keff, out=keff)
    w = smap._width.constant * math.cos(smap._twist.constant)
    dl, dr = smap._extents_of(w)
    # bends tight for the width (|κ_eff| D > 1/2; D > 0 scales keep the extremes), and the
    # compression on the concave side, 1 / (κ_eff D) where that exceeds 1
    tight = bool(len(keff)) and (float(keff.max()) * dl > 0.5 or float(keff.min()) * dr < -0.5)
    c = np.broadcast_to(1.0, 2 * n)  # read-only ones, no memory
    squeezed = False
    if tight:
        kdl, kdr = keff * dl, keff * dr
        squeeze_r, squeeze_l = np.flatnonzero(kdr < -1.0), np.flatnonzero(kdl > 1.0)
        squeezed = len(squeeze_r) + len(squeeze_l) > 0
        if squeezed:
            c = np.ones(2 * n)
            c[2 * squeeze_r] = -1.0 / kdr[squeeze_r]
            c[2 * squeeze_l + 1] = 1.0 / kdl[squeeze_l]
    # how far from each joint (as a fraction of the segment) a ray's full-width point
    # can fall in the joint's wedge: tip·T = σℓ ± D τ, so only where σℓ < D max|τ|
    taum = np.maximum(np.abs(j.tau0), np.abs(j.tau1))
    reach = taum * (max(dl, dr) * (1 + 1e-9))
    reach *= inv
    np.minimum(reach, 1.0, out=reach)
    # only the convex side of a bevel or round joint has an outline (the convex side of
    # a right turn is the left): elsewhere the wedge test is skipped outright (-1: no σ
    # is that close)
    outlined = ~j.smooth if j.any_smooth else np.ones(nj, bool)
    if smap.joint == "mitre":  # only those past the mitre limit are bevelled
        outlined &= j.kind > 0
    left = j.turns_right()
    jo = np.arange(nj) if np.all(outlined) else np.flatnonzero(outlined)
    side = left.view(np.int8) if len(jo) == nj else left.take(jo).view(np.int8)
    # joint i ends segment i and starts segment i + 1 (a closed path's last one: 0)
    at1 = 2 * jo + side
    at0 = at1 + 2
    if closed and len(jo) and jo[-1] == n - 1:
        at0[-1] -= 2 * n
    w0 = np.full(2 * n, -1.0)
    w1 = np.full(2 * n, -1.0)
    w1[at1] = reach[:nj] if len(jo) == nj else reach.take(jo)
    w0[at0] = reach.take(at0 >> 1)
    w1_from = 1.0 - w1  # the end joint's wedge starts at σ = 1 − w1 (2: nowhere)
    return {
        "ps": path.piece_start, "inv": inv, "ax": vx[:-1], "ay": vy[:-1], "ex": ex, "ey": ey,
        "tx": tx, "ty": ty, "tau0": j.tau0, "dtau": dtau, "taum": taum,
        "keff": keff, "tight": tight, "c": c, "squeezed": squeezed, "reach": reach,
        "reach_all": bool(len(jo)) and float(np.max(reach)) >= 1.0,
        "w0": w0, "w1": w1, "w1_from": w1_from, "dl": dl, "dr": dr, "outline": len(jo) > 0,
        "outlined": outlined, "left": left, "joint_ids": jo, "at0": at0, "at1": at1,
        "vx": vx, "vy": vy, "ell": ell, "ell_max": float(ell.max()), "closed": closed,
        "joints": j, "round": smap.joint == "round",
    }


def cos_half_turns(geo):
    """``cos h`` of every joint, ``h`` half its turn, shape (J,) (kept in ``geo``).

    The bisector ``B`` of a joint has ``N_a · B = N_b · B = cos h`` and
    ``T_b · B = −T_a · B = sin h = tan h cos h``.
    """
    if geo.get("cos_h") is None:
        half = geo["joints"].half
        geo["cos_h"] = 1.0 / np.sqrt(1.0 + half * half)
    return geo["cos_h"]


def joint_sides(geo, jid):
    """The convex side ``σ`` (+1 left, −1 right) and the picture's extent ``D`` there.

    Parameters
    ----------
    jid : ndarray of shape (M,), int
        Joints (outlined ones).

    Returns
    -------
    sg, dd : ndarray of shape (M,)
    """
    left = geo["left"].take(jid)
    return np.where(left, 1.0, -1.0), np.where(left, geo["dl"], geo["dr"])


def joint_of(geo, row):
    """The joint at ``row = 2 k + end`` (segment ``k``'s start or end), and ``end``."""
    end = row & 1
    # segment k starts at joint k - 1 (a closed path's first at the last) and ends at k
    jid = (row - 1) >> 1
    if geo["closed"]:
        jid %= len(geo["ps"])
    return jid, end


def outline_lines(geo, row, xi, tau):
    """The outline factor ``q`` on polyline segments, for points on the convex side.

    The geometry of the general map's joint outlines in the segment's frame ``(T, N)``:
    the point lies at ``ξ`` along ``T`` from the joint, its ray ``σ(N + τT)`` (``σ`` the
    convex side) reaches the tip ``(ξ + σDτ) T + σD N``. At a segment's end joint the
    frame is the joint's incoming one (``T = T_a``), at its start joint the outgoing one.

    Parameters
    ----------
    geo : dict
        :func:`polyline_geometry`'s tables.
    row : ndarray of shape (M,), int
        ``2 k + end``: segment ``k``'s start (``end`` 0) or end joint.
    xi, tau : ndarray of shape (M,)
        Signed distance from the joint along ``T`` and rib tilt of each point (all on
        the convex side).

    Returns
    -------
    ndarray of shape (M,)
        The factor ``q`` (1 outside the joint's wedge).
    """
    jid, end = joint_of(geo, row)
    j = geo["joints"]
    sg, dd = joint_sides(geo, jid)
    al = xi + sg * dd * tau
    be = sg * dd
    # past the incoming normal's foot and before the outgoing one's: tip × N_a > 0 and
    # tip × N_b < 0, with T_a × N_b = T_b × N_a = T_a · T_b and N_a × N_b = T_a × T_b
    u = al * j.dot.take(jid)
    v = be * j.cross.take(jid)
    wedge = np.where(end == 1, (u + v < 0) & (al > 0), (al < 0) & (u - v > 0))
    q = np.ones(len(row))
    sel = np.flatnonzero(wedge)
    if len(sel) == 0:
        return q
    if len(sel) < len(row):
        jid, xi, tau, sg, dd, end = jid[sel], xi[sel], tau[sel], sg[sel], dd[sel], end[sel]
    with np.errstate(divide="ignore", invalid="ignore"):
        if geo["round"]:
            # round (every outlined joint): |ξT + λσ(N + τT)| = D, the larger root
            a = 1.0 + tau * tau
            b = 2.0 * sg * xi * tau
            disc = b * b - 4.0 * a * (xi * xi - dd * dd)
            okr = disc >= 0
            lam = np.where(okr, (-b + np.sqrt(np.where(okr, disc, 0.0))) / (2.0 * a), np.inf)
        else:
            # bevel (every outlined joint, mitres past their limit too): the chord between
            # the feet, across the bisector (N · B = cos h, T · B = ∓ sin h before and
            # after the joint)
            cos_h = cos_half_turns(geo).take(jid)
            sin_h = j.half.take(jid) * cos_h
            tb = np.where(end == 1, -sin_h, sin_h)
            den = cos_h + tau * tb
            lam = np.where(den > 0, (dd * cos_h - sg * xi * tb) / den, np.inf)
        qs = np.where(np.isfinite(lam) & (lam > 0), lam / dd, 1.0)
    q[sel] = np.clip(qs, 1e-300, 1.0)
    return q


def polyline_end_factors(smap, geo):
    """Per-segment corrections so that the lateral factors agree across every joint.

    The raw factor at a segment's end is its compression times the outline factor of the
    joint there (on its convex side) and, where the other joint's wedge reaches across the
    whole segment, the smaller of the two outline factors. Every joint (smooth ones too)
    takes the smaller factor of its two sides; each segment's end corrections are that over
    its own (at most 1). Also keeps in ``geo`` the outline factor at each outlined joint
    (``q_joint``), which the map's knot table reads, and ``matched``: whether every
    correction is 1.

    Returns
    -------
    dict
        ``{"l": (f0, f1), "r": (f0, f1)}``, the corrections at each segment's start and end,
        shape (P,) each.
    """
    path = smap.path
    j = smap._j
    n = len(path.kinds)
    jo = geo["joint_ids"]
    # the outline factor at the joint itself, on its convex side (1 for mitres and on the
    # concave side)
    half = j.half if len(jo) == len(j.half) else j.half.take(jo)
    h2 = half * half
    h2 += 1.0
    kind = j.kind if len(jo) == len(j.kind) else j.kind.take(jo)
    all_round = smap.joint == "round"  # no mitre limit turns these into bevels
    q = np.sqrt(h2) if all_round else h2 if np.all(kind == 1) else np.where(
        kind == 2, np.sqrt(h2), h2)
    np.divide(1.0, q, out=q)
    if all_round and len(jo) == len(j.half):
        geo["cos_h"] = q  # cos(θ/2) of every joint, which outline_lines needs too
    geo["q_joint"] = q  # per outlined joint, at its wedges' entries at0 and at1
    # the other joint, where its wedge covers the whole segment
    across = []
    if geo["reach_all"]:
        for sig, at in ((0, geo["at1"]), (1, geo["at0"])):
            k = at >> 1
            sel = np.flatnonzero(geo["reach"].take(k) >= 1.0)
            if len(sel) == 0:
                continue
            k = k[sel]
            end = 1 - sig
            qo = outline_lines(geo, 2 * k + end, (sig - end) * geo["ell"][k],
                               geo["tau0"][k] + sig * geo["dtau"][k])
            across.append((sig, at[sel], qo))
    geo["matched"] = not geo["squeezed"] and not across
    if geo["matched"]:
        # both ends of every joint have the same factor: nothing to correct (read-only
        # ones, no memory)
        ones = np.broadcast_to(1.0, n)
        return {"l": (ones, ones), "r": (ones, ones)}
    q0, q1 = outline_at_ends(geo)
    a0 = geo["c"] * q0
    a1 = geo["c"] * q1
    for sig, col, qo in across:
        if sig == 0:
            a0[col] = geo["c"][col] * np.minimum(q0[col], qo)
        else:
            a1[col] = geo["c"][col] * np.minimum(q1[col], qo)
    f0 = np.ones(2 * n)
    f1 = np.ones(2 * n)
    # joint i joins the end of segment i and the start of segment i + 1 (both sides)
    if path.closed:
        a0n = np.roll(a0, -2)
        shared = np.minimum(a1, a0n)
        f1[:] = shared / a1
        f0[:] = np.roll(shared / a0n, 2)
    elif n > 1:
        shared = np.minimum(a1[:-2], a0[2:])
        f1[:-2] = shared / a1[:-2]
        f0[2:] = shared / a0[2:]
    np.minimum(f0, 1.0, out=f0)
    np.minimum(f1, 1.0, out=f1)
    return {"l": (f0[1::2].copy(), f1[1::2].copy()), "r": (f0[0::2].copy(), f1[0::2].copy())}


def outline_at_ends(geo):
    """The outline factors of each segment's own joints at its ends, per segment and side.

    Returns
    -------
    q0, q1 : ndarray of shape (2 P,)
        At ``σ = 0`` and ``σ = 1`` (1 on the concave side and without an outline).
    """
    n = len(geo["ps"])
    q0 = np.ones(2 * n)
    q1 = np.ones(2 * n)
    q0[geo["at0"]] = geo["q_joint"]
    q1[geo["at1"]] = geo["q_joint"]
    return q0, q1


def finish_tables(geo, f):
    """The fast map's tables: :func:`polyline_geometry`'s and the end factors' blend.

    Along a segment ``m = c f0^(1−σ) f1^σ = m0 exp(β σ)`` with ``β = log(f1 / f0)``, zero
    wherever the corrections at both ends agree (no logarithm taken there).
    """
    fl0, fl1 = f["l"]
    fr0, fr1 = f["r"]
    n = len(fl0)
    if geo.get("matched"):
        # every correction is 1: the compression alone (c, itself 1 where not squeezed)
        ones = np.broadcast_to(1.0, 2 * n)
        geo.update({"m0": geo["c"], "f0": ones, "f1": ones, "beta": np.broadcast_to(0.0, 2 * n),
                    "any_beta": False, "unit": not geo["squeezed"]})
        return geo
    f0 = np.empty((n, 2))
    f1 = np.empty((n, 2))
    f0[:, 0], f0[:, 1] = fr0, fl0
    f1[:, 0], f1[:, 1] = fr1, fl1
    f0, f1 = f0.ravel(), f1.ravel()
    beta = np.zeros(2 * n)
    nz = np.flatnonzero(f0 != f1)
    if len(nz):
        beta[nz] = np.log(f1[nz]) - np.log(f0[nz])
    geo.update({"m0": geo["c"] * f0, "f0": f0, "f1": f1, "beta": beta,
                "any_beta": bool(len(nz)), "unit": False})
    return geo


def far_from_itself(smap, geo):
    """Whether the non-local fold analysis would find nothing to adjust on this polyline.

    The same two tests that start it (``SkeletalMap._nonlocal_caps``), from per-segment
    constants and without sampling any rib: no bend tight for the width
    (``|κ_eff| D > 1/2`` on some segment) and no pair of path chunks near each other but
    far apart along the path (:func:`any_far_chunks`), searched with a radius at least as
    large as the one the analysis uses (every rib reaches at most ``D √(1 + τ²)``, the
    lateral factors being at most 1).
    """
    path = smap.path
    dmax = abs(smap._width.constant * math.cos(smap._twist.constant)) * max(smap._ext)
    if not dmax > 0:
        return True
    if geo["tight"]:
        return False
    taum = float(np.max(geo["taum"]))
    radius = (2.0 * max(geo["dl"], geo["dr"]) * math.sqrt(1.0 + taum * taum)
              + 0.5 * geo["ell_max"]) * (1.0 + 1e-9)
    step = 0.5 * dmax
    cs = np.linspace(0.0, path.length, int(math.ceil(path.length / step)) + 1)
    # the chunks' points: the polyline is linear in arc length between its vertices
    px = np.interp(cs, path._sub_cum, geo["vx"])
    py = np.interp(cs, path._sub_cum, geo["vy"])
    return not any_far_chunks(px, py, cs, path.closed, radius + step, dmax, step)


def _far(dsc, dist, reach, dmax, step):
    """The fold analysis' test of chunk pairs: near in space, far along the path."""
    return (dist <= reach) & (dsc > np.maximum(2.0 * dist - 3.0 * step, 2.0 * dmax))


def _shifted_rows(values, first, rows, n):
    """``values[:, first + r : first + r + n]`` for ``r < rows``, shape (C, rows, n).

    A read-only view of ``values`` (shape (C, N)): no copy.
    """
    s0, s1 = values.strides
    view = np.ndarray((len(values), rows, n), values.dtype, values, first * s1, (s0, s1, s1))
    view.flags.writeable = False
    return view


def any_far_chunks(px, py, cs, closed, reach, dmax, step, block=6):
    """Whether two chunks of a path lie within ``reach`` but far apart along it.

    Chunk ``i`` is at ``(px[i], py[i])``, arc length ``cs[i]`` (evenly spaced, from 0 to the
    path's length; a closed path's last chunk is its first). A pair is far when
    ``Δs > max(2 D, 2 dist − 3 step)``, ``Δs`` the arc length between them (the shorter way
    round a closed path), as ``SkeletalMap._nonlocal_caps`` decides. Exact, without a
    neighbour search over all chunks: pairs at most ``2 block − 1`` chunks apart are tested
    all at once (gaps at which ``Δs ≤ 2 D`` skipped); pairs farther apart lie in blocks of
    ``block`` consecutive chunks that are not neighbours, and only blocks whose bounding
    circles come within ``reach`` have their pairs tested.

    Parameters
    ----------
    px, py, cs : ndarray of shape (M + 1,)
    closed : bool
    reach, dmax, step : float

    Returns
    -------
    bool
    """
    m = len(cs) - 1
    if m < 1:
        return False
    length = float(cs[-1])
    pts = np.empty((3, len(cs)))  # rows x, y, s
    pts[0], pts[1], pts[2] = px, py, cs
    if closed:  # the chunks round the loop, the seam included
        pts = pts[:, :-1]
    n = pts.shape[1]
    wide = 2 * block - 1
    first_gap = max(1, int(2.0 * dmax * (1.0 - 1e-9) / (length / m)))  # below: Δs ≤ 2 D
    last_gap = min(wide, n // 2 if closed else n - 1)
    if last_gap >= first_gap:
        # pairs up to `wide` apart, all gaps at once: row g of a sliding window over the
        # chunks (extended by the loop's start round a closed path, by NaN, never near, past
        # an open path's end) is the chunk g further on
        if closed:
            ext = pts[:, :wide] + np.array([[0.0], [0.0], [length]])
        else:
            ext = np.full((3, wide), np.nan)
        rows = _shifted_rows(np.concatenate([pts, ext], axis=1), first_gap,
                             last_gap + 1 - first_gap, n)
        dx, dy, dsc = rows - pts[:, None, :]
        if closed:
            np.minimum(dsc, length - dsc, out=dsc)
        with np.errstate(invalid="ignore"):
            if np.any(_far(dsc, np.sqrt(dx * dx + dy * dy), reach, dmax, step)):
                return True
    if (n // 2 if closed else n - 1) <= wide:
        return False  # no pair is farther apart
    # farther pairs lie in blocks that are not neighbours (round a loop too): those whose
    # bounding circles come within reach
    starts = np.arange(0, n, block)
    lo = np.minimum.reduceat(pts[:2], starts, axis=1)
    hi = np.maximum.reduceat(pts[:2], starts, axis=1)
    cx, cy = 0.5 * (lo + hi)
    rad = 0.5 * np.hypot(*(hi - lo))
    a, b = _near_blocks(cx, cy, rad, reach, closed)
    if len(a) == 0:
        return False
    # every pair of chunks of those blocks (past the end: the last chunk again)
    off = np.arange(block)
    i = np.minimum((starts.take(a)[:, None, None] + off[None, :, None]), n - 1)
    k = np.minimum((starts.take(b)[:, None, None] + off[None, None, :]), n - 1)
    i, k = (v.ravel() for v in np.broadcast_arrays(i, k))
    x, y, s = pts
    dsc = np.abs(s.take(k) - s.take(i))
    if closed:
        dsc = np.minimum(dsc, length - dsc)
    dx, dy = x.take(k) - x.take(i), y.take(k) - y.take(i)
    return bool(np.any(_far(dsc, np.sqrt(dx * dx + dy * dy), reach, dmax, step)))


def _near_blocks(cx, cy, rad, reach, closed):
    """Pairs of blocks, not neighbours, whose bounding circles come within ``reach``.

    Returns
    -------
    a, b : ndarray of shape (K,), int
        ``a < b``.
    """
    from scipy.spatial import cKDTree

    nblk = len(cx)
    centres = np.empty((nblk, 2))
    centres[:, 0], centres[:, 1] = cx, cy
    # the pairs found do not depend on how the tree is balanced: the quickest build
    tree = cKDTree(centres, balanced_tree=False, compact_nodes=False)
    a, b = tree.query_pairs(reach + 2.0 * float(rad.max()), output_type="ndarray").T
    far_apart = b - a >= 2
    a, b = a[far_apart], b[far_apart]
    if closed:  # the first and the last block are neighbours round the loop
        keep = nblk - (b - a) >= 2
        a, b = a[keep], b[keep]
    dcx, dcy = cx.take(b) - cx.take(a), cy.take(b) - cy.take(a)
    near = np.flatnonzero(np.sqrt(dcx * dcx + dcy * dcy) <= reach + rad.take(a) + rad.take(b))
    return a.take(near), b.take(near)
