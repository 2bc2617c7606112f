"""Per-path tables of the skeletal map on polylines of constant width and twist.

On a polyline segment the curvature is 0, so the rib tilt ``τ`` is linear in the segment's
parameter ``σ``, ``κ_eff = −Δτ / ℓ`` is a constant and so is the compression; only the
joint outlines (bevel and round) and the non-local caps vary along a segment. Everything
the map of :class:`~linework.skeletal.deform.SkeletalMap` needs there is a per-segment
constant or a closed form, built here from the joints' columns (:class:`_Joints` in
:mod:`~linework.skeletal.deform`) in a few passes over the segments:

* :func:`polyline_geometry`: the segments' frames, tilts, compressions, joint wedges and
  joint outlines in each segment's frame;
* :func:`polyline_end_factors`: the lateral factors at both ends of every segment and the
  corrections that make them agree across each joint. At a joint the rib is the bisector
  ``N_a − h T_a`` (``h = tan(θ/2)``), whose outer tip lies on the bisector inside the
  joint's wedge: there a round outline leaves ``q = 1 / √(1 + h²) = cos(θ/2)`` and a bevel
  ``q = 1 / (1 + h²) = cos²(θ/2)``, the same from both sides of the joint. Only where the
  wedge of a segment's other joint reaches across the whole segment is the outline
  evaluated point by point (:func:`outline_lines`);
* :func:`far_from_itself`: the cheap proof that the non-local fold analysis has nothing to
  do;
* :func:`finish_tables`: the factors' exponential blend along each segment.

Per-segment columns are kept separate and contiguous (one ``take`` each is far cheaper than
gathering rows of a table); side-dependent ones are interleaved as ``2 k + side`` (side 1
on the left) so that the map reads them with one ``take``.
"""

from __future__ import annotations

import math

import numpy as np


def _sides(right, left):
    """Interleave per-segment values of the right and left side as ``2 k + side``."""
    out = np.empty(2 * len(right), dtype=np.result_type(right, left))
    out[0::2], out[1::2] = right, left
    return out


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
    """
    path = smap.path
    if not path.all_lines or not all(hasattr(f, "constant")
                                     for f in (smap._width, smap._twist)):
        return None
    j = smap._j
    n = len(path.kinds)
    nj = len(j.s)
    ell = path.piece_length
    ex, ey = path.chords()
    tx, ty = path.tangent_columns()
    ax, ay = path.start_columns()
    dtau = j.tau1 - j.tau0
    keff = -dtau / ell
    w = smap._width.constant * math.cos(smap._twist.constant)
    dl, dr = smap._extents(np.array([w]))
    dl, dr = float(dl[0]), float(dr[0])
    with np.errstate(divide="ignore", invalid="ignore"):
        cl = np.where(keff * dl > 1.0, 1.0 / (keff * dl), 1.0)
        cr = np.where(-keff * dr > 1.0, -1.0 / (keff * dr), 1.0)
    # how far from each joint (as a fraction of the segment) a ray's full-width point
    # can fall in the joint's wedge: tip·T = σℓ ± D τ, so only where σℓ < D max|τ|
    reach = max(dl, dr) * np.maximum(np.abs(j.tau0), np.abs(j.tau1)) / ell
    reach = np.minimum(reach * (1 + 1e-9), 1.0)
    wedge0 = np.where(j.start_joint >= 0, reach, -1.0)
    wedge1 = np.where(j.end_joint >= 0, reach, -1.0)
    # the convex side of a left turn is the right (-1); only there do bevel and round
    # joints have an outline: elsewhere the wedge test is skipped outright (-1: no σ is
    # that close)
    sgn = -np.sign(j.turn)
    outlined = (j.kind > 0) & ~j.smooth
    has0 = _at_starts(outlined, n, path.closed, False)
    has1 = _at_ends(outlined, n, False)
    left0 = _at_starts(sgn > 0, n, path.closed, False)
    left1 = _at_ends(sgn > 0, n, False)
    w0 = _sides(np.where(has0 & ~left0, wedge0, -1.0), np.where(has0 & left0, wedge0, -1.0))
    w1 = _sides(np.where(has1 & ~left1, wedge1, -1.0), np.where(has1 & left1, wedge1, -1.0))
    return {
        "ps": path.piece_start, "inv": 1.0 / ell, "ax": ax, "ay": ay, "ex": ex, "ey": ey,
        "tx": tx, "ty": ty, "nx": -ty, "ny": tx, "tau0": j.tau0, "dtau": dtau,
        "keff": keff, "cl": cl, "cr": cr, "c": _sides(cr, cl),
        "w0": w0, "w1": w1, "wedge0": wedge0, "wedge1": wedge1,
        "dl": dl, "dr": dr, "outline": bool(np.any(outlined)),
        # per joint: its convex side (+1 left), whether it has an outline; per segment:
        # whether the joint at its start, its end has one
        "joint_sgn": sgn, "outlined": outlined, "has0": has0, "has1": has1,
        "outl": _outline_table(j, n, nj, path.closed, tx, ty, sgn, dl, dr), "ell": ell,
    }


def _outline_table(j, n, nj, closed, tx, ty, sgn, dl, dr):
    """The joint outlines in each segment's frame ``(T, N)``, per segment end.

    A point at distance ``ξ`` from the joint along ``T``, rib ``N + τT``, convex side
    ``σ = ±1``, extent ``D`` has its rib's tip at ``(ξ + σDτ) T + σD N``; see
    :func:`outline_lines`. Columns ``2 k + end`` (0 start, 1 end) of one table, one row per
    quantity: ``T × N_a``, ``N × N_a``, ``T × N_b``, ``N × N_b``, ``N_a · B``, ``T · B``,
    ``N · B`` (``B`` the bisector's unit vector), round or not, ``σ``, ``D``. At a
    segment's end joint its frame is the joint's incoming one (``T = T_a``), at its start
    joint the outgoing one, so the cross products are the joint's turn (``T_a × T_b`` and
    ``T_a · T_b``) or 0 and 1. Ends without a joint hold zeros.
    """
    outl = np.zeros((10, 2 * n))
    if nj == 0:
        return outl
    tax, tay, tbx, tby = j.tax, j.tay, j.tbx, j.tby
    mx = -tay - j.half * tax  # the mitre vector N_a − h T_a
    my = tax - j.half * tay
    inv = 1.0 / np.sqrt(mx * mx + my * my)
    bx, by = mx * inv, my * inv
    nab = -tay * bx + tax * by  # N_a · B
    rnd = (j.kind == 2).astype(np.float64)
    side_d = np.where(sgn > 0, dl, dr)
    one = tx * tx + ty * ty  # T × N of the segment's own frame
    start = outl[:, 0::2]
    end = outl[:, 1::2]
    rows_end = (None, None, j.dot, j.cross, nab, tax * bx + tay * by, nab, rnd, sgn, side_d)
    rows_start = (j.dot, -j.cross, None, None, nab, tbx * bx + tby * by, -tby * bx + tbx * by,
                  rnd, sgn, side_d)
    for row, (ve, vs) in enumerate(zip(rows_end, rows_start, strict=True)):
        if ve is not None:
            end[row, :nj] = ve
        if vs is not None:
            start[row, 1:] = vs[: n - 1]
            if closed:
                start[row, 0] = vs[-1]
    end[0, :nj] = one[:nj]
    if closed:
        start[2] = one
    else:
        start[2, 1:] = one[1:]
    return outl


def outline_lines(geo, row, xi, tau):
    """The outline factor ``q`` on polyline segments, for points on the convex side.

    The geometry of the general map's joint outlines in the segment's frame: the point lies
    at ``ξ`` along ``T`` from the joint, its ray ``σ(N + τT)`` reaches the tip
    ``(ξ + σDτ) T + σD N``.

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
    o = geo["outl"].take(row, axis=1)
    sg, dd = o[8], o[9]
    al = xi + sg * dd * tau
    be = sg * dd
    # past the incoming normal's foot and before the outgoing one's
    wedge = ((al * o[2] + be * o[3]) < 0) & ((al * o[0] + be * o[1]) > 0)
    q = np.ones(len(row))
    sel = np.flatnonzero(wedge)
    if len(sel) == 0:
        return q
    if len(sel) < len(row):
        o, xi, tau, sg, dd = o[:, sel], xi[sel], tau[sel], sg[sel], dd[sel]
    rnd = o[7] > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        # round: |ξT + λσ(N + τT)| = D, the larger root
        a = 1.0 + tau * tau
        b = 2.0 * sg * xi * tau
        disc = b * b - 4.0 * a * (xi * xi - dd * dd)
        okr = rnd & (disc >= 0)
        lam = np.where(okr, (-b + np.sqrt(np.where(okr, disc, 0.0))) / (2.0 * a), np.inf)
        # bevel: the chord between the feet, across the bisector
        den = o[6] + tau * o[5]
        okb = ~rnd & (den > 0)
        lam = np.where(okb, (dd * o[4] - sg * xi * o[5]) / den, lam)
        qs = np.where(np.isfinite(lam) & (lam > 0), lam / dd, 1.0)
    q[sel] = np.clip(qs, 1e-300, 1.0)
    return q


def polyline_end_factors(smap, geo):
    """Per-segment corrections so that the lateral factors agree across every joint.

    The raw factor at a segment's end is its compression times the outline factor of the
    joint there (on its convex side) and, where the other joint's wedge reaches across the
    whole segment, the smaller of the two outline factors. Every joint (smooth ones too)
    takes the smaller factor of its two sides; each segment's end corrections are that over
    its own (at most 1).

    Returns
    -------
    dict
        ``{"l": (f0, f1), "r": (f0, f1)}``, the corrections at each segment's start and end,
        shape (P,) each.
    """
    path = smap.path
    j = smap._j
    n = len(path.kinds)
    nj = len(j.s)
    closed = path.closed
    # the outline factor at the joint itself, on its convex side (1 for mitres and on the
    # concave side)
    sgn = geo["joint_sgn"]
    h2 = 1.0 + j.half * j.half
    q = np.where(geo["outlined"], np.where(j.kind == 2, 1.0 / np.sqrt(h2), 1.0 / h2), 1.0)
    q_left = np.where(sgn > 0, q, 1.0)
    q_right = np.where(sgn < 0, q, 1.0)
    ql = [_at_starts(q_left, n, closed, 1.0), _at_ends(q_left, n, 1.0).copy()]
    qr = [_at_starts(q_right, n, closed, 1.0), _at_ends(q_right, n, 1.0).copy()]
    # the map at the segments' ends (deform_lines' boundary ribs) takes these
    geo["q0"] = _sides(qr[0], ql[0])
    geo["q1"] = _sides(qr[1], ql[1])
    # the other joint, where its wedge covers the whole segment
    has = (geo["has0"], geo["has1"])
    for sig in (0, 1):
        reach = geo["wedge1"] if sig == 0 else geo["wedge0"]
        k = np.flatnonzero(has[1 - sig] & (reach >= 1.0))
        if len(k) == 0:
            continue
        end = 1 - sig
        qo = outline_lines(geo, 2 * k + end, (sig - end) * geo["ell"][k],
                           geo["tau0"][k] + sig * geo["dtau"][k])
        left = geo["outl"][8, 2 * k + end] > 0
        ql[sig][k[left]] = np.minimum(ql[sig][k[left]], qo[left])
        qr[sig][k[~left]] = np.minimum(qr[sig][k[~left]], qo[~left])
    out = {}
    for name, c, qs in (("l", geo["cl"], ql), ("r", geo["cr"], qr)):
        a0, a1 = c * qs[0], c * qs[1]
        f0 = np.ones(n)
        f1 = np.ones(n)
        # joint i joins the end of segment i and the start of segment i + 1
        if closed:
            a0n = np.roll(a0, -1)
            shared = np.minimum(a1, a0n)
            f1[:] = shared / a1
            f0[:] = np.roll(shared / a0n, 1)
        elif nj:
            shared = np.minimum(a1[:-1], a0[1:])
            f1[:-1] = shared / a1[:-1]
            f0[1:] = shared / a0[1:]
        out[name] = (np.minimum(f0, 1.0, out=f0), np.minimum(f1, 1.0, out=f1))
    return out


def finish_tables(geo, f):
    """The fast map's tables: :func:`polyline_geometry`'s and the end factors' blend.

    Along a segment ``m = c f0^(1−σ) f1^σ = m0 exp(β σ)`` with ``β = log(f1 / f0)``, zero
    wherever the corrections at both ends agree (no logarithm taken there).
    """
    fl0, fl1 = f["l"]
    fr0, fr1 = f["r"]
    f0 = _sides(fr0, fl0)
    f1 = _sides(fr1, fl1)
    beta = np.zeros(len(f0))
    nz = np.flatnonzero(f0 != f1)
    if len(nz):
        beta[nz] = np.log(f1[nz]) - np.log(f0[nz])
    geo.update({"m0": geo["c"] * f0, "f0": f0, "f1": f1, "beta": beta,
                "any_beta": bool(len(nz))})
    return geo


def positions(geo, path, s):
    """Points of the polyline at arc lengths ``s`` (clamped to the path), columns (M,)."""
    sc = np.clip(s, 0.0, path.length)
    k = path.knot_index().counts(sc)[0] - 1
    np.clip(k, 0, len(path.kinds) - 1, out=k)
    sigma = (sc - geo["ps"].take(k)) * geo["inv"].take(k)
    np.clip(sigma, 0.0, 1.0, out=sigma)
    return geo["ax"].take(k) + sigma * geo["ex"].take(k), geo["ay"].take(k) + sigma * geo[
        "ey"].take(k)


def far_from_itself(smap, geo):
    """Whether the non-local fold analysis would find nothing to adjust on this polyline.

    The same two tests that start it (``SkeletalMap._nonlocal_caps``), from per-segment
    constants and without sampling any rib: no bend tight for the width
    (``|κ_eff| D > 1/2`` on some segment) and no pair of path chunks near each other but
    far apart along the path, searched with a radius at least as large as the one the
    analysis uses (every rib reaches at most ``D √(1 + τ²)``, the lateral factors being at
    most 1). A polyline that is far from itself then costs one neighbour query of its coarse
    chunks.
    """
    path = smap.path
    dmax = abs(smap._width.constant * math.cos(smap._twist.constant)) * max(smap._ext)
    if not dmax > 0:
        return True
    keff = geo["keff"]
    if np.any(keff * geo["dl"] > 0.5) or np.any(-keff * geo["dr"] > 0.5):
        return False
    from scipy.spatial import cKDTree

    j = smap._j
    taum = max(float(np.max(np.abs(j.tau0))), float(np.max(np.abs(j.tau1))))
    radius = (2.0 * max(geo["dl"], geo["dr"]) * math.sqrt(1.0 + taum * taum)
              + 0.5 * float(np.max(path.piece_length))) * (1.0 + 1e-9)
    step = 0.5 * dmax
    cs = np.linspace(0.0, path.length, int(math.ceil(path.length / step)) + 1)
    cp = np.empty((len(cs), 2))
    cp[:, 0], cp[:, 1] = positions(geo, path, cs)
    # the pairs found do not depend on how the tree is balanced: the quickest build
    tree = cKDTree(cp, balanced_tree=False, compact_nodes=False)
    cpairs = tree.query_pairs(radius + step, output_type="ndarray")
    if len(cpairs) == 0:
        return True
    i, k = cpairs[:, 0], cpairs[:, 1]
    dx, dy = cp[i, 0] - cp[k, 0], cp[i, 1] - cp[k, 1]
    dist = np.sqrt(dx * dx + dy * dy)
    dsc = np.abs(cs[i] - cs[k])
    if path.closed:
        dsc = np.minimum(dsc, path.length - dsc)
    return not np.any(dsc > np.maximum(2.0 * dmax, 2.0 * dist - 3.0 * step))
