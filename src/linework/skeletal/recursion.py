"""Measured rendering of recursive strokes: random iteration over the strokes' maps (§5.3).

A recursive stroke is an iterated function system: each ``self`` sub-stroke is a map ``f_i``
of the definition box into itself (its path, width and shear in definition coordinates make
a :class:`~linework.skeletal.deform.SkeletalMap`), and the rest of the picture (its items)
is the condensation set. The attractor ``A = C ∪ f_1(A) ∪ … ∪ f_k(A)`` is drawn along the
application path by the chaos game: many chains at once (vectorised), each step sending a
chain's point through a map drawn at random (weighted by how much area the map keeps) or, with
probability ``q`` (¼ when there is a condensation set), to a random point of the
condensation set. After a burn-in the points are mapped by the main stroke's map and drawn
as small squares (``recursion.dot`` wide), coloured by the item they came from (the terminal
stroke's first colour for points of a pure attractor). The seed is fixed (``recursion.seed``)
so the picture is the same on every render.

This is the quick approximate picture of the paper: anchoring is not applied (the points of
the attractor have no counterparts in the instances) and a non-contractive definition gives
a scatter rather than a picture.
"""

from __future__ import annotations

import numpy as np

from linework.skeletal.apply import DeformedItem
from linework.skeletal.deform import SkeletalMap
from linework.skeletal.path import Path
from linework.skeletal.substroke import DEFAULT_TERMINAL, SELF

_BURN = 24  # steps before recording: a map halving sizes forgets its start by 2^-24
_CHAINS = 4096
_CURVE_SAMPLES = 12  # points per cubic when the condensation set's outlines are flattened


def _map_of(sub, definition):
    pieces = [("line", c[0], c[3]) if line else ("cubic", *c)
              for c, line in zip(sub.ctrl, sub.is_line, strict=True)]
    path = Path.from_pieces(pieces, closed=sub.closed)
    smap = SkeletalMap(path, width=sub.sign * sub.width, shear=sub.shear, reverse=sub.reverse,
                       joint=sub.joint, miter_limit=sub.miter_limit,
                       extent=definition.extent())
    return smap, path.length * sub.width / (definition.length * definition.thickness)


def _polygons(item):
    """The item's sub-paths as closed polygons (cubics sampled evenly)."""
    t = np.linspace(0.0, 1.0, _CURVE_SAMPLES, endpoint=False)[:, None, None]
    out = []
    for sp in item.subpaths:
        c = sp.ctrl[None]
        mt = 1.0 - t
        pts = (mt**3 * c[:, :, 0] + 3 * mt * mt * t * c[:, :, 1] + 3 * mt * t * t * c[:, :, 2]
               + t**3 * c[:, :, 3])  # (samples, K, 2)
        line = sp.is_line
        pts[1:, line] = np.nan  # a line needs its start only
        pts = pts.transpose(1, 0, 2).reshape(-1, 2)
        out.append(pts[~np.isnan(pts[:, 0])])
    return out


def _inside(points, polygons, rule, chunk=4096):
    """Which points the polygons enclose (winding number; nonzero or even-odd)."""
    edges_a = np.vstack(polygons)
    edges_b = np.vstack([np.roll(p, -1, axis=0) for p in polygons])
    out = np.zeros(len(points), bool)
    for lo in range(0, len(points), chunk):  # chunks of points bound the (points, edges) arrays
        x = points[lo:lo + chunk, 0:1]
        y = points[lo:lo + chunk, 1:2]
        a, b = edges_a[None], edges_b[None]
        up = (a[..., 1] <= y) & (b[..., 1] > y)
        down = (a[..., 1] > y) & (b[..., 1] <= y)
        cross = (b[..., 0] - a[..., 0]) * (y - a[..., 1]) - (x - a[..., 0]) * (
            b[..., 1] - a[..., 1])
        wind = np.sum(up & (cross > 0), axis=1) - np.sum(down & (cross < 0), axis=1)
        out[lo:lo + chunk] = (wind % 2 == 1) if rule == "evenodd" else (wind != 0)
    return out


def _condensation(definition, rng, pool=20000):
    """Random points spread evenly over the filled picture items, and the item of each."""
    boxes = []
    for k, item in enumerate(definition.items):
        polys = _polygons(item) if item.fill else []
        if polys:
            allp = np.vstack(polys)
            boxes.append((k, polys, allp.min(axis=0), allp.max(axis=0)))
    if not boxes:
        return None, None
    # candidates in proportion to each item's bounding box: the accepted ones then in
    # proportion to its area
    sizes = np.array([np.prod(np.maximum(hi - lo, 1e-12)) for _k, _p, lo, hi in boxes])
    counts = np.maximum(1, np.round(4 * pool * sizes / sizes.sum()).astype(int))
    pts, owner = [], []
    for (k, polys, lo, hi), n in zip(boxes, counts.tolist(), strict=True):
        cand = rng.uniform(lo, hi, size=(n, 2))
        keep = cand[_inside(cand, polys, definition.items[k].fill_rule)]
        pts.append(keep)
        owner.append(np.full(len(keep), k))
    pts = np.vstack(pts)
    if len(pts) == 0:
        return None, None
    return pts, np.concatenate(owner)


def measured_points(definition, path, width=None, shear=0.0, twist=0.0, reverse=False,
                    joint="mitre", miter_limit=4.0, library=None):
    """The chaos game's points along the path and the picture item each belongs to.

    Returns
    -------
    points : ndarray of shape (N, 2)
    owner : ndarray of shape (N,), int
        Index of the picture item a point came from, -1 for the pure attractor.
    """
    rec = definition.recursion
    rng = np.random.default_rng(rec.seed)
    L, T = definition.length, definition.thickness
    maps, area = [], []
    for sub in definition.substrokes:
        if sub.definition == SELF:
            m, a = _map_of(sub, definition)
            maps.append(m)
            area.append(a)
    chains = min(_CHAINS, rec.points)
    keep_steps = -(-rec.points // chains)
    steps = _BURN + keep_steps
    cond_pts, cond_own = _condensation(definition, rng)
    weights = np.asarray(area) / np.sum(area)
    q = 0.25 if cond_pts is not None else 0.0
    probs = np.append((1.0 - q) * weights, q)
    x = rng.uniform([0.0, -T / 2], [L, T / 2], size=(chains, 2))
    own = np.full(chains, -1)
    got, got_own = [], []
    for step in range(steps):
        pick = rng.choice(len(probs), size=chains, p=probs)
        for i, m in enumerate(maps):
            sel = pick == i
            if np.any(sel):
                x[sel] = m.map_uv(x[sel, 0] / L, x[sel, 1] / T)
        jump = pick == len(maps)
        nj = int(np.count_nonzero(jump))
        if nj:
            at = rng.integers(0, len(cond_pts), size=nj)
            x[jump] = cond_pts[at]
            own[jump] = cond_own[at]
        if step >= _BURN:
            got.append(x.copy())
            got_own.append(own.copy())
    pts = np.vstack(got)[:rec.points]
    owner = np.concatenate(got_own)[:rec.points]
    smap = SkeletalMap(path, width=T if width is None else width, shear=shear, twist=twist,
                       reverse=reverse, joint=joint, miter_limit=miter_limit,
                       extent=definition.extent())
    return smap.map_uv(pts[:, 0] / L, pts[:, 1] / T), owner


def measured_items(definition, path, width=None, shear=0.0, twist=0.0, reverse=False,
                   joint="mitre", miter_limit=4.0, fill=None, library=None):
    """Measured rendering as page items: one item of small squares per colour.

    Returns
    -------
    list of DeformedItem
    """
    from linework.skeletal.compose import resolve_name

    pts, owner = measured_points(definition, path, width, shear, twist, reverse, joint,
                                 miter_limit, library)
    rec = definition.recursion
    term = rec.terminal if rec.terminal is not None else DEFAULT_TERMINAL
    if isinstance(term, str):
        term = resolve_name(term, library, f"definition {definition.name!r}: terminal")
    term_fill = next((it.fill for it in term.items if it.fill), "#000000")
    # a colour per item, the terminal's last (index -1): one page item per colour
    palette = [it.fill or term_fill for it in definition.items] + [term_fill]
    names, which = np.unique(np.array(palette)[owner], return_inverse=True)
    half = 0.5 * rec.dot
    square = np.array([[-half, -half], [half, -half], [half, half], [-half, half]])
    out = []
    for c, colour in enumerate(names.tolist()):
        dots = pts[which == c][:, None, :] + square[None]
        out.append(DeformedItem(list(dots), [True] * len(dots),
                                fill=fill if fill is not None else colour, stroke=None,
                                fill_rule="nonzero", stroke_width=0.0, opacity=1.0))
    return out


__all__ = ["measured_items", "measured_points"]
