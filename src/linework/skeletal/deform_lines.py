"""Picture lines along polylines: exact joint crossings and closed-form chord errors.

On segment ``k`` of a polyline path of constant width the map of
:class:`~linework.skeletal.deform.SkeletalMap` is, at arc length ``s`` and offset ``d``,

    X(s, d) = A_k + (s − s_k) T_k + d m(s) (N_k + τ(s) T_k),
    τ = τ_0 + σ Δτ,   m = c f_0^{1−σ} f_1^σ · q · cap,   σ = (s − s_k) / ℓ_k,

and along a picture line both ``s`` and ``d`` are affine in the line's parameter (constant
width and shear). So between two consecutive crossings of segment boundaries the image is a
smooth curve whose second derivative is bounded in closed form, and where the factors ``q``
(bevel and round outlines) and ``cap`` (non-local folds) are 1 it is an exponential blend
of parabolas. The chord between the ends of an interval of length ``Δs`` then stays within

    Δs² / 8 · max |X''| ≤ Δs² (|δ| a_k + |d|max b_k),   δ = dd/ds,

of the image (the interpolation error of a C² curve), with per-segment constants ``a_k``,
``b_k`` computed once per path (:func:`line_tables`). An interval is accepted, or split into
the exact number of equal pieces that this bound asks for, without evaluating the map
inside it. The outline factor is bounded below on each segment (``q ≥ √(1 − τ_max²)`` for
round joints, ``q ≥ (cos h − τ_max sin h) / (cos h + τ_max sin h)`` for a bevel of half-turn
``h``, from the geometry of the rays in the joint's wedge) and so is its slope, which adds at
most ``min(2 max|Y|, Δs/2 max|Y'|)`` to the chord error, ``Y = d m (1 − q) r``, where an
interval touches a joint's wedge. A line with an interval that this cannot settle (sharp
bevel or round joints at a small tolerance, segments where the non-local caps act, the
straight extensions of a closed path) goes whole to the general adaptive subdivision, as do
picture curves.

The knots at segment boundaries are ``X_b + d · V_b`` with the boundary's point and rib
vector per side tabulated once; so a picture line costs one map evaluation at each of its
ends and a multiply-add per crossing.
"""

from __future__ import annotations

import numpy as np

from linework.skeletal.polyline_tables import cos_half_turns, joint_of, joint_sides

_MAX_PIECES = 4096  # most equal pieces of one interval; beyond, adaptive subdivision


def _raise_malloc_mmap_threshold():
    """Let the allocator keep the few-hundred-KiB temporaries of a call on its heap.

    glibc serves allocations above its mmap threshold (128 KiB at start) with fresh pages
    from the kernel, each of which faults on first touch; freeing one such block raises the
    threshold to its size. A subdivision of 30,000 output points makes a dozen temporaries
    of 160–480 KiB: about 950 page faults, a third of its time here, until something frees
    a large block. Allocating and freeing 4 MiB once, untouched, does that. Elsewhere it
    is a no-op.
    """
    np.empty(1 << 19)


_raise_malloc_mmap_threshold()


def _leaves_far_side(smap, k, end):
    """Whether a rib's tip can leave a joint's wedge on its far side (where q jumps to 1).

    The tip enters the wedge at the segment's own normal foot, where ``q = 1``; while it
    moves on towards the bisector ``q`` is continuous. Where the rib tilt changes faster
    than the tip advances (``D |dτ/ds| > 1``) the tip can turn back and cross the other
    normal's line inside the segment: the tip's coordinate along ``T`` is affine in ``σ``,
    so that crossing has one closed-form position.

    Parameters
    ----------
    k : ndarray of shape (M,), int
        Segments with an outline at their start (``end`` 0) or end (``end`` 1).

    Returns
    -------
    ndarray of shape (M,), bool
    """
    f = smap._fast
    j = smap._j
    jid = joint_of(f, 2 * k + end)[0]
    sg, dd = joint_sides(f, jid)
    ell = smap.path.piece_length.take(k)
    be = sg * dd
    a0 = -end * ell + be * f["tau0"].take(k)
    a1 = ell + be * f["dtau"].take(k)
    # far side: the other segment's normal (N_b after an end joint, N_a before a start),
    # met where the tip's coordinate across it vanishes; T_a × N_b = T_b × N_a = T_a · T_b
    # and N_a × N_b = T_a × T_b
    with np.errstate(divide="ignore", invalid="ignore"):
        a_star = be * j.cross.take(jid) / j.dot.take(jid)
        if end == 1:
            a_star = -a_star
        sig = (a_star - a0) / a1
        inside = (a_star > 0) if end == 1 else (a_star < 0)
        return (sig >= 0.0) & (sig <= 1.0) & inside & np.isfinite(sig)


def _boundary_ribs(smap):
    """The map's point and rib vectors at every knot of the arc-length table.

    Knot ``i < P`` is segment ``i`` at ``σ = 0``, the last one segment ``P − 1`` at
    ``σ = 1``. There the lateral factor is the end factor times the outline factor of the
    joint itself (closed form, :mod:`~linework.skeletal.polyline_tables`), and the caps; a
    knot in the wedge of the segment's other joint (a wedge across the whole segment) is
    evaluated as the map does.

    Returns
    -------
    px, py : ndarray of shape (P + 1,)
        The path's point.
    vx, vy : ndarray of shape (2 (P + 1),)
        The rib vector times the lateral factor, per knot and side (``2 i + side``): the
        map there is ``p + d v``.
    """
    path = smap.path
    f = smap._fast
    npc = len(path.kinds)
    nb = npc + 1
    last = npc - 1
    bounds = path._sub_cum
    # σ and τ at the end, as the map computes them there
    sig = min(max((bounds[-1] - f["ps"][last]) * f["inv"][last], 0.0), 1.0)
    tau_end = f["tau0"][last] + sig * f["dtau"][last]
    px, py = f["vx"], f["vy"]  # the vertices (the path's end: as the map finds it)
    # the rib N + τT, N = (−T_y, T_x)
    rx = np.empty(nb)
    ry = np.empty(nb)
    np.multiply(f["tau0"], f["tx"], out=rx[:-1])
    np.subtract(rx[:-1], f["ty"], out=rx[:-1])
    np.multiply(f["tau0"], f["ty"], out=ry[:-1])
    np.add(ry[:-1], f["tx"], out=ry[:-1])
    rx[-1] = tau_end * f["tx"][last] - f["ty"][last]
    ry[-1] = tau_end * f["ty"][last] + f["tx"][last]
    # the lateral factor per knot and side (2 i + side): m0 times the outline factor of
    # the segment's start joint, at the last knot its end joint's
    m = np.ones(2 * nb)
    m[f["at0"]] = f["q_joint"]
    end = slice(2 * last, 2 * npc)
    q_end = np.ones(2)
    if len(f["at1"]) and f["at1"][-1] >> 1 == last:  # a closed path's closing joint
        q_end[f["at1"][-1] & 1] = f["q_joint"][-1]
    if not f["unit"]:
        m[:-2] *= f["m0"]
    m[-2:] = q_end * f["m0"][end] * np.exp(f["beta"][end] * sig)
    if smap._cap is not None:
        cs, cl, cr = smap._cap
        m[0::2] *= np.interp(bounds, cs, cr)
        m[1::2] *= np.interp(bounds, cs, cl)
    # knots in the wedge of the segment's other joint
    ko = ()
    if f["reach_all"]:
        other = np.zeros(nb, bool)
        other[:-1] = np.maximum(f["w1"][0::2], f["w1"][1::2]) >= 1.0
        other[-1] = max(f["w0"][end]) >= 1.0
        ko = np.flatnonzero(other)
    if len(ko):
        k = np.minimum(ko, last)
        _, _, _, _, k_, sig_, tau_, ext_ = smap._line_frame(bounds[ko], k)
        for side in (0, 1):
            m[2 * ko + side] = smap._line_factor(k_, sig_, tau_, ext_,
                                                 np.full(len(ko), bool(side)), bounds[ko])
    return px, py, _times(m, rx), _times(m, ry)


def line_tables(smap):
    """Per-path tables of the analytic line subdivision (see the module docstring).

    Regions ``r = 0 .. P + 1`` are the path's straight extension before its start, its
    segments ``r − 1``, and the extension after its end; region ``r`` lies between knots
    ``r − 1`` and ``r`` of the arc-length table ``bounds`` (``P + 1`` knots). Side-dependent
    entries are interleaved as ``2 r + side`` (side 1 on the left).

    Returns
    -------
    dict
    """
    path = smap.path
    f = smap._fast
    npc = len(path.kinds)
    bounds = path._sub_cum
    px, py, vx, vy = _boundary_ribs(smap)
    ell = path.piece_length
    taum = f["taum"]
    taum2 = taum * taum
    rmax = np.sqrt(1.0 + taum2)  # |N + τT| ≤ √(1 + τ²)
    adt = np.abs(f["dtau"])
    # per segment and side: the largest m on the segment (1 where nothing is compressed
    # and no joint needs a correction)
    unit = f["matched"] and not f["squeezed"]
    mbar = f["c"] if f["matched"] else f["c"] * np.maximum(f["f0"], f["f1"])
    # |X''| ≤ |(dm)''| |r| + 2 |(dm)'| |Δτ| / ℓ, with (dm)' = δ m + d m β / ℓ and
    # (dm)'' = 2 δ m β / ℓ + d m β² / ℓ²; the 1/8 of the interpolation error folded in.
    # Only the largest values per side are needed here (line_details builds the rest)
    if f["any_beta"]:
        beta = np.abs(f["beta"])
        coef_a = mbar * (2.0 * beta * _per_segment(rmax) + 2.0 * _per_segment(adt)) / (
            8.0 * _per_segment(ell))
        coef_b = mbar * (beta * beta * _per_segment(rmax) + 2.0 * beta * _per_segment(adt)) / (
            8.0 * _per_segment(ell * ell))
    else:  # the factors are constant along every segment
        beta = None
        ca = (2.0 * adt) / (8.0 * ell)
        coef_a = ca if unit else _times(mbar, ca)
        coef_b = None
    # the outline factor q on the convex side of bevel and round joints: a lower bound
    # over the joint's wedge (a point near both joints takes both factors: their product).
    # In the wedge the rib's tip is within D τ_max of the joint along T, and so is the hit
    # Z of the outline:
    # round: q = λ / D = √(D² − ζ²) / D with ζ the hit's T coordinate, |ζ| ≤ D τ_max;
    # bevel: q = (D cos h ∓ ξ sin h) / (D (cos h ± τ sin h)), h half the turn.
    qlo = np.ones(2 * npc)
    if f["outline"]:
        jids = f["joint_ids"]
        if smap.joint == "round":
            bev = ()
        else:
            kind = smap._j.kind.take(jids)
            bev = slice(None) if smap.joint == "bevel" else np.flatnonzero(kind == 1)
            jb = jids[bev]
            cs = cos_half_turns(f).take(jb)
            sn = np.abs(smap._j.half.take(jb)) * cs
        q_round = None if smap.joint == "bevel" else np.sqrt(np.maximum(1.0 - taum2, 0.0))
        # each segment's end joint first (entries 2 k + side, distinct), then its start
        for first, at in ((True, f["at1"]), (False, f["at0"])):
            k = at >> 1
            q_end = np.empty(len(k)) if q_round is None else q_round.take(k)
            if smap.joint != "round":
                tm = taum.take(k[bev])
                den_b = cs - tm * sn
                with np.errstate(invalid="ignore", divide="ignore"):
                    q_b = den_b / (cs + tm * sn)
                if not den_b.min(initial=1.0) > 0:
                    q_b[~(den_b > 0)] = 0.0
                q_end[bev] = q_b
            if first:
                qlo[at] = q_end
            else:
                qlo[at] *= q_end
    # Y = d m (1 − q) r, what the outline takes off the smooth map: its chord error is at
    # most 2 max|Y| ≤ |d| w, w = 2 m r (1 − q) (per side, its largest value below)
    coef_w = 1.0 - qlo
    if not unit:
        coef_w *= mbar
    # fallback regions: where the caps act, and a closed path's extensions (its first
    # segment's joint outline reaches into them)
    fb = np.zeros(npc + 2, bool)
    fb[0] = fb[-1] = path.closed
    any_fb = path.closed
    if smap._cap is not None:
        cs, cl, cr = smap._cap
        act = np.flatnonzero((cl < 1.0) | (cr < 1.0))
        if len(act):
            # the factors are linear between samples: below 1 on (cs[i-1], cs[i+1])
            lo = cs[np.maximum(act - 1, 0)]
            hi = cs[np.minimum(act + 1, len(cs) - 1)]
            # regions r cover [bounds[r-1], bounds[r]): from the one ending at lo (counted
            # generously) to the one holding hi
            r_lo = path.knot_index().counts(lo)[1]
            r_hi = path.knot_index().counts(hi)[0]
            diff = np.zeros(npc + 3, np.int64)
            np.add.at(diff, r_lo, 1)
            np.add.at(diff, r_hi + 1, -1)
            fb |= np.cumsum(diff)[: npc + 2] > 0
            any_fb = bool(fb.any())
    # segments that need no fallback (the extensions have no bound terms); None: all
    ok = ~fb[1:-1] if any_fb else None
    a_max = [_side_max(coef_a, side, ok, npc) for side in (0, 1)]
    b_max = [_side_max(coef_b, side, ok, npc) for side in (0, 1)]
    w_max = [2.0 * _side_max(coef_w, side, ok, npc, rmax) for side in (0, 1)]
    return {
        "bounds": bounds, "bpx": px, "bpy": py, "bvx": vx, "bvy": vy,
        "fb": fb, "any_fb": any_fb,
        "fb_cum": np.concatenate([[0], np.cumsum(fb)]) if any_fb else np.zeros(npc + 3, np.int64),
        "ell_max": f["ell_max"],
        # per side (rows): the largest a, b, w over the segments that need no fallback
        "max": np.array([a_max, b_max, w_max]).T,
        # kept for the per-interval bounds (line_details)
        "seg": {"mbar": mbar, "beta": beta, "rmax": rmax, "adt": adt, "qlo": qlo,
                "taum": taum},
        "detail": None,
    }


def _per_segment(values):
    """Per-segment ``values`` (P,) for both sides, shape (2 P,)."""
    return np.repeat(values, 2)


def _times(per_side, per_segment):
    """``per_side`` (2 P,) times ``per_segment`` (P,) side by side, shape (2 P,)."""
    out = np.empty(len(per_side))
    np.multiply(per_side[0::2], per_segment, out=out[0::2])
    np.multiply(per_side[1::2], per_segment, out=out[1::2])
    return out


def _side_max(coef, side, ok, npc, times=None):
    """The largest ``coef`` (times ``times``) on one side over the segments ``ok``.

    ``coef`` is per segment and side (2 P,), per segment alone (P,: the same on both
    sides), or ``None`` (0 everywhere); ``times`` per segment (P,) or ``None``; ``ok`` a
    mask of segments, ``None`` for all.
    """
    if coef is None:
        return 0.0
    col = coef[side::2] if len(coef) == 2 * npc else coef
    if times is not None:
        col = col * times
    if ok is not None:
        col = col[ok]
    return float(col.max(initial=0.0))


def line_details(smap, tab):
    """The per-interval bound terms (built on first need, kept in ``tab``).

    Per region and side (``2 r + side``): ``a``, ``b``, ``w`` as in :func:`line_tables`;
    ``w1``, ``w2``, the slope terms of the outline's share; ``z0``, ``z1``, where each
    segment's start and end wedges end and begin; ``qlo``, ``dq``, the outline factor's
    lower bound and slope bound.
    """
    if tab["detail"] is not None:
        return tab["detail"]
    f = smap._fast
    path = smap.path
    npc = len(path.kinds)
    g = tab["seg"]
    ell = path.piece_length
    ell2 = np.repeat(ell, 2)
    taum, qlo, mbar = g["taum"], g["qlo"], g["mbar"]
    rmax, adt = np.repeat(g["rmax"], 2), np.repeat(g["adt"], 2)
    beta = np.zeros(2 * npc) if g["beta"] is None else g["beta"]
    # the bounds of line_tables, per segment and side
    coef_a = mbar * (2.0 * beta * rmax + 2.0 * adt) / (8.0 * ell2)
    coef_b = mbar * (beta * beta * rmax + 2.0 * beta * adt) / (8.0 * ell2 * ell2)
    coef_w = 2.0 * mbar * rmax * (1.0 - qlo)
    # a bound of |dq/ds| over each wedge (a point near both joints takes both factors:
    # the sum of the slopes). In the wedge the rib's tip is within D τ_max of the joint
    # along T, and so is the hit Z of the outline:
    # round: q = λ / D = √(D² − ζ²) / D with ζ the hit's T coordinate, |ζ| ≤ D τ_max, and
    #   ζ = ξ ± τ λ gives ζ' = (1 ± κ λ) / (1 ± τ ζ / λ);
    # bevel: q = (D cos h ∓ ξ sin h) / (D (cos h ± τ sin h)), h half the turn.
    dq = np.zeros(2 * npc)
    kap_p = np.abs(f["dtau"]) / ell
    kap = np.repeat(kap_p, 2)
    for end, wcol in ((0, f["w0"]), (1, f["w1"])):
        on = np.flatnonzero(wcol >= 0)
        if len(on) == 0:
            continue
        k = on >> 1
        jid = joint_of(f, 2 * k + end)[0]
        tm, kp, dd = taum.take(k), kap_p.take(k), joint_sides(f, jid)[1]
        with np.errstate(divide="ignore", invalid="ignore"):
            c = np.sqrt(np.maximum(1.0 - tm * tm, 0.0))
            den_r = c * (1.0 - tm * tm / c)
            dq_r = np.where(den_r > 0, tm * (1.0 + kp * dd) / (dd * den_r), np.inf)
            cs = cos_half_turns(f).take(jid)
            sn = np.abs(smap._j.half.take(jid)) * cs
            den_b = cs - tm * sn
            dq_b = np.where(den_b > 0, sn * (1.0 + kp * dd) / (dd * den_b), np.inf)
        rnd = smap._j.kind.take(jid) == 2
        dq[on] += np.where(_leaves_far_side(smap, k, end), np.inf, np.where(rnd, dq_r, dq_b))
    # the chord error of Y is also at most h/2 max|Y'| ≤ (|Δd| w1 + |d| h w2) / 2 where
    # |Y'| ≤ |(dm)'| (1 − q) |r| + |dm| |q'| |r| + |dm| (1 − q) |r'|
    coef_w1 = 0.5 * mbar * rmax * (1.0 - qlo)
    with np.errstate(invalid="ignore"):
        coef_w2 = 0.5 * mbar * ((beta / ell2) * (1.0 - qlo) * rmax + dq * rmax
                                + (1.0 - qlo) * kap)
    coef_w2 = np.where(qlo < 1.0, coef_w2, 0.0)
    ps2 = np.repeat(path.piece_start, 2)
    with np.errstate(invalid="ignore"):
        z0 = np.where(f["w0"] >= 0, ps2 + f["w0"] * ell2, -np.inf)
        z1 = np.where(f["w1"] >= 0, ps2 + (1.0 - f["w1"]) * ell2, np.inf)

    def regions(col, fill):
        return np.concatenate([[fill, fill], col, [fill, fill]])

    tab["detail"] = {
        "a": regions(coef_a, 0.0), "b": regions(coef_b, 0.0), "w": regions(coef_w, 0.0),
        "w1": regions(coef_w1, 0.0), "w2": regions(coef_w2, 0.0),
        "qlo": regions(qlo, 1.0), "dq": regions(dq, 0.0),
        "z0": regions(z0, -np.inf), "z1": regions(z1, np.inf),
    }
    return tab["detail"]


def deform_lines(smap, ctrl, tolerance, max_depth, adaptive):
    """Deform picture lines along a polyline path of constant width (see the module doc).

    Parameters
    ----------
    smap : SkeletalMap
        With its polyline tables (``smap._fast``) and a constant shear.
    ctrl : ndarray of shape (K, 4, 2)
        Picture lines (only rows 0 and 3 are used).
    tolerance : float
    max_depth : int
    adaptive : callable
        ``adaptive(smap, ctrl, is_line, tolerance, max_depth)``, the general subdivision,
        for the intervals the closed-form bound cannot settle.

    Returns
    -------
    seg, t, points, end
        As :func:`~linework.skeletal.deform.deform_segments`.
    """
    tab = smap._line_tables()
    path = smap.path
    npc = len(path.kinds)
    k = len(ctrl)
    a = ctrl[:, 0]
    b = ctrl[:, 3]
    # picture nodes: each line's start, and its end unless the next line starts there
    shared = np.zeros(k, bool)
    shared[:-1] = (b[:-1, 0] == a[1:, 0]) & (b[:-1, 1] == a[1:, 1])
    own_end = np.flatnonzero(~shared)
    end_node = np.arange(1, k + 1)
    end_node[own_end] = k + np.arange(len(own_end))
    if len(own_end) == 1:
        nu = np.append(a[:, 0], b[own_end, 0])
        nv = np.append(a[:, 1], b[own_end, 1])
    else:
        nu = np.concatenate([a[:, 0], b[own_end, 0]])
        nv = np.concatenate([a[:, 1], b[own_end, 1]])
    s, d, _ = smap._pre(nu, nv)
    na = np.arange(k)
    nb = end_node
    sub_seg = na
    t0 = np.zeros(k)
    t1 = np.ones(k)
    # the two sides have their own lateral factors: split lines where they cross v = 0
    da, db = d[:k], d.take(nb)
    cross = np.flatnonzero(da * db < 0)
    if len(cross):
        na_c, nb_c = na[cross], nb[cross]
        tv = da[cross] / (da[cross] - d[nb_c])
        sv = s[na_c] + tv * (s[nb_c] - s[na_c])
        vnode = len(s) + np.arange(len(cross))
        s = np.concatenate([s, sv])
        d = np.concatenate([d, np.zeros(len(cross))])
        two = np.ones(k, np.intp)
        two[cross] = 2
        sub_seg = np.repeat(na, two)
        # the first half of the i-th split line lands at cross[i] + i, the second after it
        first = cross + np.arange(len(cross))
        na = sub_seg.copy()
        nb = end_node.take(sub_seg)
        t0 = np.zeros(len(sub_seg))
        t1 = np.ones(len(sub_seg))
        nb[first] = vnode
        na[first + 1] = vnode
        t1[first] = tv
        t0[first + 1] = tv
    le, lt = path.knot_index().counts(s)
    xn, yn = smap._map_lines_xy(s, d, np.clip(le - 1, 0, npc - 1))
    sa, sb, da, db = s.take(na), s.take(nb), d.take(na), d.take(nb)
    inc = sb > sa
    ilo = np.where(inc, le.take(na), le.take(nb))
    ihi = np.where(inc, lt.take(nb), lt.take(na))
    cnt = np.maximum(ihi - ilo, 0)
    side = (da + db > 0).astype(np.intp)
    nsub = len(sa)
    # crossings of segment boundaries, in order along each line: boundary bidx of the j-th
    # crossing is base + step j, its entries per side at 2 bidx + side
    nk = int(cnt.sum())
    rep = np.repeat(np.arange(nsub), cnt)
    koff = np.cumsum(cnt) - cnt
    step2 = np.where(inc, 2, -2)
    c0 = 2 * np.where(inc, ilo, ihi - 1) + side - step2 * koff
    bk = c0.take(rep) + step2.take(rep) * np.arange(nk)
    bidx = bk >> 1
    bs = tab["bounds"].take(bidx)
    # d and t are affine in s along each line: d = d0 + s δ, t = τ0 + s τ1
    dsa = sb - sa
    # lines along a rib (no crossings) keep 0 here
    inv_ds = np.divide(1.0, dsa, out=np.zeros(nsub), where=dsa != 0)
    dsl = (db - da) * inv_ds
    tsl = (t1 - t0) * inv_ds
    dk = (da - sa * dsl).take(rep) + bs * dsl.take(rep)
    xk = tab["bpx"].take(bidx) + dk * tab["bvx"].take(bk)
    yk = tab["bpy"].take(bidx) + dk * tab["bvy"].take(bk)
    tk = (t0 - sa * tsl).take(rep) + bs * tsl.take(rep)
    # intervals: each line's start, then one per crossing
    n_iv = nsub + nk
    first = koff + np.arange(nsub)
    kpos = np.arange(1, nk + 1) + rep
    iv_x = np.empty(n_iv)
    iv_y = np.empty(n_iv)
    iv_t = np.empty(n_iv)
    iv_x[first] = xn.take(na)
    iv_y[first] = yn.take(na)
    iv_t[first] = t0
    iv_x[kpos] = xk
    iv_y[kpos] = yk
    iv_t[kpos] = tk
    # a cheap test per line first: every interval is at most min(Δs, ℓ_max) long
    dabs = np.maximum(np.abs(da), np.abs(db))
    span = np.minimum(np.abs(sb - sa), tab["ell_max"])
    # the largest bound terms on the line's side (one number where both sides agree)
    amax, bmax, wmax = (float(col[0]) if col[0] == col[1] else col.take(side)
                        for col in tab["max"].T)
    coarse = np.abs(db - da) * span * amax
    if isinstance(bmax, float) and bmax == 0.0:
        coarse += dabs * wmax
    else:
        coarse += dabs * (span * span * bmax + wmax)
    line_ok = coarse <= tolerance
    if tab["any_fb"]:
        fbc = tab["fb_cum"]
        line_ok &= (fbc.take(np.maximum(ilo, ihi) + 1) == fbc.take(np.minimum(ilo, ihi)))
    seg_iv = np.repeat(sub_seg, cnt + 1)
    end = np.empty((k, 2))
    end[:, 0] = xn.take(end_node)
    end[:, 1] = yn.take(end_node)
    if np.all(line_ok):
        out = np.empty((n_iv, 2))
        out[:, 0] = iv_x
        out[:, 1] = iv_y
        return seg_iv, iv_t, out, end
    # the per-interval bound where the cheap test fails
    iv_s = np.empty(n_iv)
    iv_s[first] = sa
    iv_s[kpos] = bs
    iv_d = np.empty(n_iv)
    iv_d[first] = da
    iv_d[kpos] = dk
    last = first + cnt
    iv_s1 = np.empty(n_iv)
    iv_s1[:-1] = iv_s[1:]
    iv_s1[last] = sb
    iv_d1 = np.empty(n_iv)
    iv_d1[:-1] = iv_d[1:]
    iv_d1[last] = db
    iv_t1 = np.empty(n_iv)
    iv_t1[:-1] = iv_t[1:]
    iv_t1[last] = t1
    region = np.empty(n_iv, np.intp)
    region[first] = np.where(inc, ilo, ihi)
    region[kpos] = bidx + inc[rep]
    rs = 2 * region + np.repeat(side, cnt + 1)
    det = line_details(smap, tab)
    lo_s = np.minimum(iv_s, iv_s1)
    hi_s = np.maximum(iv_s, iv_s1)
    ds = hi_s - lo_s
    dmax = np.maximum(np.abs(iv_d), np.abs(iv_d1))
    # |δ| Δs² = |Δd| Δs
    smooth = np.abs(iv_d1 - iv_d) * ds * det["a"][rs] + dmax * ds * ds * det["b"][rs]
    margin = 1e-9 * tab["ell_max"]
    touch = (lo_s <= det["z0"][rs] + margin) | (hi_s >= det["z1"][rs] - margin)
    wedge = np.where(touch, dmax * det["w"][rs], 0.0)
    with np.errstate(invalid="ignore"):  # 0 · ∞ where no slope bound exists: no bound
        lip = np.abs(iv_d1 - iv_d) * det["w1"][rs] + dmax * ds * det["w2"][rs]
    lip = np.where(touch, np.where(np.isnan(lip), np.inf, lip), 0.0)
    # n equal pieces: smooth / n² + min(wedge, lip / n) ≤ tolerance
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        n_a = np.where(wedge < tolerance,
                       np.ceil(np.sqrt(smooth / np.maximum(tolerance - wedge, 1e-300))), np.inf)
        x = 2.0 * tolerance / (lip + np.sqrt(lip * lip + 4.0 * smooth * tolerance))
        n_b = np.ceil(1.0 / x)
    pieces = np.maximum(np.minimum(n_a, n_b), 1.0)
    pieces = np.where(smooth + np.minimum(wedge, lip) <= tolerance, 1.0, pieces)
    cap = min(_MAX_PIECES, 2 ** min(max_depth, 12))
    fallback = tab["fb"][region] | ~(pieces <= cap)
    # a line with an unsettled interval goes whole to the general subdivision (which then
    # sees it exactly as it would without this fast path)
    fb_seg = np.zeros(k, bool)
    fb_seg[seg_iv[fallback]] = True
    keep = ~fb_seg[seg_iv]
    count = np.where(keep, pieces, 0).astype(np.intp)
    pos = np.cumsum(count) - count
    total = int(count.sum())
    out_x = np.empty((total, 2))
    out_t = np.empty(total)
    out_x[pos[keep], 0] = iv_x[keep]
    out_x[pos[keep], 1] = iv_y[keep]
    out_t[pos[keep]] = iv_t[keep]
    split = np.flatnonzero(keep & (count > 1))
    if len(split):
        # equal pieces in s (and t): evaluate the inner points on the known segment
        nin = count[split] - 1
        rs_ = np.repeat(np.arange(len(split)), nin)
        jj = np.arange(int(nin.sum())) - np.repeat(np.cumsum(nin) - nin, nin) + 1
        iv = split[rs_]
        fr = jj / count[iv]
        ss = iv_s[iv] + fr * (iv_s1[iv] - iv_s[iv])
        dd = iv_d[iv] + fr * (iv_d1[iv] - iv_d[iv])
        kk = np.clip(region[iv] - 1, 0, npc - 1)
        out_x[pos[iv] + jj] = smap._map_lines(ss, dd, kk)
        out_t[pos[iv] + jj] = iv_t[iv] + fr * (iv_t1[iv] - iv_t[iv])
    out_seg = np.repeat(seg_iv, count)
    fb_lines = np.flatnonzero(fb_seg)
    if len(fb_lines) == 0:
        return out_seg, out_t, out_x, end
    f_seg, f_t, f_x, _ = adaptive(smap, ctrl[fb_lines], np.ones(len(fb_lines), bool),
                                  tolerance, max_depth)
    seg_all = np.concatenate([out_seg, fb_lines[f_seg]])
    # both parts are ordered by (line, t) and hold different lines: a stable sort merges
    order = np.argsort(seg_all, kind="stable")
    return (seg_all[order], np.concatenate([out_t, f_t])[order],
            np.concatenate([out_x, f_x])[order], end)
