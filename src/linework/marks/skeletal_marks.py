"""Skeletal strokes as marks: a stroke definition's picture bent along a drawing stroke.

A stroke whose ``mark`` is ``{"type": "skeletal", "definition": NAME_OR_FILE, ...}`` (set by
``freestyle.shaders.SkeletalStrokeShader``) is drawn as the filled paths of its definition,
deformed along the stroke (``linework.skeletal``), instead of its strip outline. This module
turns such strokes into filled polygons; the back ends (``raster.py``, ``svg.py``,
``pdf.py``) draw them with the stroke's medium.

The mark's keys: ``definition`` (a library name or a definition JSON file); ``fit``
(``"stretch"``, ``"guides"`` or ``"repeat"``) with ``guides`` ``[g0, g1]``, or ``repeat``
(tile length, drawing pixels), ``gap`` (pixels between tiles) and ``remainder``
(``"stretch"`` or ``"space"``): see ``skeletal_fit.py``; ``colorize`` (``"tints"``,
``"none"``, ``"tints_and_shades"``, ``"hue_shift"``) with an optional ``key_color``: see
``skeletal_colour.py``.

The geometry, per visible run of the stroke:

* **Backbone.** The run's points, repeated points dropped, as a polyline with round joints
  (the skeletal joints: the convex side of a corner follows a circle, the concave side is
  compressed towards the macroscopic centre of curvature, and ribs from distant parts are kept
  from crossing: the fold avoidance of ``skeletal/deform.py``). A run that ends where it
  starts (within 1e-6 of its length) is a loop, its seam a joint.
* **Width and offset.** Freestyle's thickness is (right, left) with the right to the right of
  travel in its y-up coordinates. The mark's width at a vertex is ``right + left`` (linear in
  arc length between vertices, as the strip renderer's is) and its backbone is the stroke's
  shifted by ``(left - right) / 2`` along the left normal, which is the skeletal map's ``+v``
  side (the direction of travel turned +90°), so the mark covers exactly the strip's band.
* **Fit** (``skeletal_fit.py``): the picture's ``u`` becomes arc length along the run.

Colour along the mark: the stroke's colour and alpha vary along it. Each visible run is cut
into pieces of one colour and alpha, as SVG cuts plain strokes (a segment takes the mean of
its two vertices, quantised to 8-bit colour and alpha to 1/1000; consecutive segments that
agree form a piece), and every picture fill is cut across the run at the pieces' ends: the
cut follows the rib there, exactly, since ribs are straight. Each piece of a fill takes its
piece's colour through the colourisation mode and its alpha times the item's opacity. A
piece reaches half a pixel under the next one (drawn after it), so that no seam shows.

Speed. A drawing's marks are made together (:func:`drawing_mark_fills`): runs that provably
need no fold avoidance (``skeletal_folds.py``) are mapped through one skeletal map over all of
them end to end (``skeletal_chain.py``), the others through a map of their own, and the
pictures are polygonised by ``skeletal_tessellate.py``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from linework.errors import LineworkError, RenderError
from linework.marks.outline import dedupe, stroke_outline
from linework.marks.skeletal_chain import Run, chain_runs, single_chain
from linework.marks.skeletal_colour import COLORIZE, colorize, key_colour, parse_colour
from linework.marks.skeletal_fit import FITS, check_fit, place, template
from linework.marks.vec2 import hypot

_MIN_WIDTH = 1e-3  # a zero width would make the compression limits divide by zero
SEAM_OVERLAP = 0.5  # drawing pixels a colour piece reaches under the next one
SIMPLIFY_SHARE = 0.25  # of the tolerance, for simplifying the backbones


@dataclass
class MarkFill:
    """One filled shape of a deformed picture.

    Attributes
    ----------
    polygons : list of ndarray of shape (K, 2)
        Closed polygons (the first point not repeated), Freestyle coordinates (y up).
    rgb : ndarray of shape (3,)
    alpha : float
    fill_rule : str
        ``"nonzero"`` or ``"evenodd"``.
    along : list of ndarray of shape (K,), optional
        Each polygon vertex's arc length along the mark.
    shade : Shade, optional
        The colour along the mark where it varies (``rgb`` and ``alpha`` are then its mean);
        :func:`vector_pieces` cuts the fill into pieces of one colour.
    """

    polygons: list
    rgb: np.ndarray
    alpha: float
    fill_rule: str = "nonzero"
    along: list | None = None
    shade: Shade | None = None


@dataclass
class Shade:
    """The colour of a fill along its mark, where the stroke's colour or alpha varies.

    Attributes
    ----------
    s : ndarray of shape (M,)
        Arc length along the mark (as ``MarkFill.along``) at the run's vertices.
    rgb : ndarray of shape (M, 3)
        The fill's colour there (colourised).
    alpha : ndarray of shape (M,)
        Its alpha there (times the picture item's opacity).
    points : ndarray of shape (M, 2)
        The run's backbone (Freestyle coordinates), for a colour mesh under the fill.
    reach : ndarray of shape (M,)
        How far the fill may reach from the backbone there.
    """

    s: np.ndarray
    rgb: np.ndarray
    alpha: np.ndarray
    points: np.ndarray
    reach: np.ndarray


@dataclass
class MarkSettings:
    """A skeletal mark's settings, checked (see :func:`check_mark`)."""

    definition: object
    fit: str
    colorize: str
    repeat: float | None = None
    gap: float = 0.0
    remainder: str = "stretch"
    guides: tuple | None = None
    key: np.ndarray | None = None


def is_skeletal(stroke):
    """Whether a drawing stroke is drawn with a skeletal mark."""
    mark = getattr(stroke, "mark", None)
    return isinstance(mark, dict) and mark.get("type") == "skeletal"


def check_mark(mark, where="stroke"):
    """The mark's settings, checked.

    Returns
    -------
    MarkSettings

    Raises
    ------
    RenderError
        A missing or unknown definition, fit, remainder or colourisation, a bad repeat
        length, gap or guides.
    """
    from linework.skeletal.library import resolve

    name = mark.get("definition")
    if name is None:
        raise RenderError(f"{where}: skeletal mark has no 'definition'")
    try:
        definition = resolve(name)
    except LineworkError as exc:
        raise RenderError(f"{where}: {exc}") from None
    fit, repeat, gap, remainder, guides = check_fit(mark, definition, where)
    mode = mark.get("colorize", "tints")
    if mode not in COLORIZE:
        raise RenderError(f"{where}: unknown colorize {mode!r} (expected {', '.join(COLORIZE)})")
    key = key_colour(definition, mark.get("key_color")) if mode == "hue_shift" else None
    return MarkSettings(definition, fit, mode, repeat, gap, remainder, guides, key)


def _left_normals(pts):
    """Unit left normals at the vertices: the mean of the adjacent segments' normals."""
    seg = np.diff(pts, axis=0)
    seg /= hypot(seg[:, 0], seg[:, 1])[:, None]
    n_seg = np.column_stack([-seg[:, 1], seg[:, 0]])
    n = np.empty_like(pts)
    n[0], n[-1] = n_seg[0], n_seg[-1]
    mid = n_seg[:-1] + n_seg[1:]
    norm = hypot(mid[:, 0], mid[:, 1])
    # a U-turn has no mean: keep the incoming segment's normal there
    n[1:-1] = np.where(norm[:, None] > 1e-9, mid / np.maximum(norm, 1e-12)[:, None], n_seg[:-1])
    return n


def _backbone(points, thickness):
    """The shifted backbone, the width and the kept vertices' indices, or None."""
    pts = np.asarray(points, float)
    th = np.maximum(np.asarray(thickness, float), 0.0)
    idx = np.arange(len(pts))
    pts, th, idx = dedupe(pts, th, idx)
    if len(pts) < 2:
        return None
    shift = 0.5 * (th[:, 1] - th[:, 0])
    if np.any(np.abs(shift) > 1e-9):
        pts = pts + shift[:, None] * _left_normals(pts)
        pts, th, idx = dedupe(pts, th, idx)
        if len(pts) < 2:
            return None
    return pts, np.maximum(th.sum(axis=1), _MIN_WIDTH), idx


def run_backbone(points, thickness):
    """The mark's backbone and width knots for one run of a stroke.

    Parameters
    ----------
    points : ndarray of shape (N, 2)
    thickness : ndarray of shape (N, 2)
        (right, left).

    Returns
    -------
    (ndarray of shape (M, 2), ndarray of shape (M,)) or None
        The shifted backbone (repeated points dropped) and the width at its vertices; None for
        a run of no length.
    """
    got = _backbone(points, thickness)
    return None if got is None else got[:2]


def colour_pieces(color, alpha):
    """Pieces of one colour and alpha along a run (see the module docstring).

    Parameters
    ----------
    color : ndarray of shape (M, 3)
    alpha : ndarray of shape (M,)
        At the run's (kept) vertices.

    Returns
    -------
    bounds : ndarray of shape (P + 1,), int
        Piece ``k`` runs from vertex ``bounds[k]`` to vertex ``bounds[k + 1]``.
    rgb : ndarray of shape (P, 3)
    alpha : ndarray of shape (P,)
        The mean of the first segment's two vertices (all segments of a piece agree to the
        quantisation).
    """
    c = np.round((color[:-1] + color[1:]) * 127.5).astype(np.int64)
    a = np.round((alpha[:-1] + alpha[1:]) * 500).astype(np.int64)
    key = np.column_stack([c, a])
    change = np.flatnonzero((np.diff(key, axis=0) != 0).any(axis=1)) + 1
    bounds = np.r_[0, change, len(color) - 1]
    # the piece's colour: its first segment's mean, unquantised (a uniform stroke keeps its own)
    s0 = bounds[:-1]
    return bounds, 0.5 * (color[s0] + color[s0 + 1]), 0.5 * (alpha[s0] + alpha[s0 + 1])


def _clip_half(xy, w, c, above):
    """The part of a closed polygon where ``w >= c`` (``above``) or ``w <= c``."""
    inside = w >= c if above else w <= c
    if inside.all() or not inside.any():
        return (xy, w) if inside.all() else (xy[:0], w[:0])
    nxt = np.roll(np.arange(len(w)), -1)
    cross = inside != inside[nxt]
    count = inside.astype(np.int64) + cross
    src = np.repeat(np.arange(len(w)), count)
    first = np.cumsum(count) - count
    is_cross = (np.arange(len(src)) - first[src] == inside[src].astype(np.int64))
    with np.errstate(divide="ignore", invalid="ignore"):
        f = (c - w[src]) / (w[nxt[src]] - w[src])
    out = xy[src].copy()
    sel = is_cross
    out[sel] = xy[src[sel]] + f[sel, None] * (xy[nxt[src[sel]]] - xy[src[sel]])
    wout = np.where(sel, c, w[src])
    return out, wout


def _clip_along(xy, w, lo, hi):
    """The part of a closed polygon with ``lo <= w <= hi`` (a polygon, maybe empty)."""
    xy, w = _clip_half(xy, w, lo, True)
    if len(xy):
        xy, w = _clip_half(xy, w, hi, False)
    return xy


@dataclass
class _RunWork:
    stroke: int
    run: Run
    settings: MarkSettings
    color: np.ndarray  # (M, 3) at the run's vertices before simplification
    alpha: np.ndarray  # (M,)
    s_full: np.ndarray  # (M,) their arc length
    kept: np.ndarray  # (M,) bool: the vertices of the simplified backbone
    points_full: np.ndarray = None  # (M, 2) the backbone before simplification
    width_full: np.ndarray = None  # (M,)
    tpl: object = None  # the definition's Template
    ctrl: np.ndarray = None
    is_line: np.ndarray = None
    sub: np.ndarray = None
    copies: int = 1
    result: tuple = None
    uniform: bool = True  # one colour and alpha all along (to the quantisation)


def _all_runs(strokes):
    """Every visible run of every stroke as the mark's backbone, all at once.

    Returns
    -------
    points : ndarray of shape (V, 2)
        The runs' backbones (shifted between right and left, repeated points dropped; a loop
        ends exactly where it starts), one after the other.
    width, color, alpha : ndarray of shape (V,), (V, 3), (V,)
    offsets : ndarray of shape (R + 1,), int
    owner : ndarray of shape (R,), int
        Stroke of each run.
    closed : ndarray of shape (R,), bool
    """
    from linework.marks.simplify import vertex_normals

    n = np.array([len(s.points) for s in strokes], np.int64)
    if n.sum() == 0:
        z = np.zeros(0)
        return (np.zeros((0, 2)), z, np.zeros((0, 3)), z, np.zeros(1, np.int64),
                np.zeros(0, np.int64), np.zeros(0, bool))
    pts = np.concatenate([np.asarray(s.points, float).reshape(-1, 2) for s in strokes])
    th = np.maximum(np.concatenate([np.asarray(s.thickness, float).reshape(-1, 2)
                                    for s in strokes]), 0.0)  # fmt: skip
    col = np.clip(np.concatenate([np.asarray(s.color, float).reshape(-1, 3) for s in strokes]),
                  0, 1)  # fmt: skip
    alp = np.clip(np.concatenate([np.asarray(s.alpha, float).reshape(-1) for s in strokes]), 0, 1)
    vis = np.concatenate([np.asarray(s.visible, bool).reshape(-1) for s in strokes])
    stroke_of = np.repeat(np.arange(len(strokes)), n)
    # a run starts at a visible vertex after an invisible one or at a stroke's first vertex
    start = vis.copy()
    start[1:] &= (stroke_of[1:] != stroke_of[:-1]) | ~vis[:-1]
    run_of = np.cumsum(start) - 1

    def drop_repeats(keep_mask):
        same = np.zeros(len(pts_k), bool)
        same[1:] = ((pts_k[1:, 0] == pts_k[:-1, 0]) & (pts_k[1:, 1] == pts_k[:-1, 1])
                    & (run_k[1:] == run_k[:-1]))  # fmt: skip
        return keep_mask & ~same

    def subset(ok, *arrays):
        # (most drawings drop nothing here: then no copies)
        return arrays if ok.all() else tuple(x[ok] for x in arrays)

    sel, pts_k, th_k, run_k = subset(vis, np.arange(len(vis)), pts, th, run_of)
    ok = drop_repeats(np.ones(len(sel), bool))
    sel, pts_k, th_k, run_k = subset(ok, sel, pts_k, th_k, run_k)
    shift = 0.5 * (th_k[:, 1] - th_k[:, 0])
    if np.any(np.abs(shift) > 1e-9):
        offs = np.searchsorted(run_k, np.arange(run_k[-1] + 2)) if len(run_k) else [0]
        normal = vertex_normals(pts_k, offs, np.zeros(len(offs) - 1, bool))
        pts_k = pts_k + shift[:, None] * normal
        ok = drop_repeats(np.ones(len(sel), bool))
        sel, pts_k, th_k, run_k = subset(ok, sel, pts_k, th_k, run_k)
    # runs of at least two vertices
    # (run_k is sorted: each run's vertices are together)
    bounds = np.flatnonzero(run_k[1:] != run_k[:-1]) + 1
    count = np.diff(np.concatenate([[0], bounds, [len(run_k)]])) if len(run_k) else bounds
    long_enough = count >= 2
    rows = np.repeat(long_enough, count)
    sel, pts_k, th_k, run_k = subset(rows, sel, pts_k, th_k, run_k)
    count = count[long_enough]
    offsets = np.zeros(len(count) + 1, np.int64)
    np.cumsum(count, out=offsets[1:])
    owner = stroke_of[sel[offsets[:-1]]]
    # a run that ends where it starts is a loop: its ends made one point
    d = pts_k[1:] - pts_k[:-1]
    cum = np.zeros(len(pts_k))
    np.cumsum(hypot(d[:, 0], d[:, 1]), out=cum[1:])
    length = cum[offsets[1:] - 1] - cum[offsets[:-1]]
    gap = hypot(*(pts_k[offsets[1:] - 1] - pts_k[offsets[:-1]]).T)
    closed = (count > 3) & (gap < 1e-6 * np.maximum(length, 1.0))
    pts_k[offsets[1:][closed] - 1] = pts_k[offsets[:-1][closed]]
    width = np.maximum(th_k[:, 0] + th_k[:, 1], _MIN_WIDTH)
    return pts_k, width, col.take(sel, axis=0), alp[sel], offsets, owner, closed


_SETTINGS = {}


def _settings(mark, where):
    """:func:`check_mark`, remembered for marks seen before (a style gives many strokes one)."""
    if not isinstance(mark.get("definition"), str):  # a definition itself: cheap to check
        return check_mark(mark, where)
    try:
        key = repr(sorted(mark.items()))
    except TypeError:  # keys that do not sort: check every time
        return check_mark(mark, where)
    got = _SETTINGS.get(key)
    if got is None or not _fresh(mark):
        got = check_mark(mark, where)
        if len(_SETTINGS) > 256:
            _SETTINGS.clear()
        _SETTINGS[key] = got
    return got


def _fresh(mark):
    """Whether a definition file named by the mark is unchanged since it was resolved."""
    from linework.skeletal.library import is_cached

    return is_cached(mark["definition"])


def _prepare(strokes, wheres, tolerance):
    """Settings per stroke and the runs to draw, simplified, with their pictures fitted."""
    from linework.marks.simplify import simplify

    settings = [_settings(s.mark, where) for s, where in zip(strokes, wheres, strict=True)]
    pts, width, color, alpha, offsets, owner, closed = _all_runs(strokes)
    if len(owner) == 0:
        return settings, []
    tpls = [template(st.definition, st.guides) for st in settings]
    # the backbones within a share of the tolerance: fewer joints to map, same picture
    ext = np.array([max(t.extent) for t in tpls])
    sizes = np.diff(offsets)
    keep = simplify(pts, width * np.repeat(ext[owner], sizes), offsets,
                    SIMPLIFY_SHARE * tolerance, closed)
    # a loop keeps at least 4 vertices
    few = closed & (np.add.reduceat(keep, offsets[:-1]) < 4)
    keep[np.repeat(few, sizes)] = True
    # arc length along every run, before and after simplification, all at once
    s_full_all = _run_arclength(pts, offsets)
    n_kept = np.add.reduceat(keep, offsets[:-1])
    kept_offsets = np.concatenate([[0], np.cumsum(n_kept)])
    kept_pts = pts.compress(keep, axis=0)
    s_kept_all = _run_arclength(kept_pts, kept_offsets)
    kept_width = width[keep]
    # which runs have one colour and alpha (to the quantisation), all at once
    first = offsets[:-1]
    spread = np.maximum.reduceat(color, first) - np.minimum.reduceat(color, first)
    uniform = (spread.max(axis=1) < 0.5 / 255) & (
        np.maximum.reduceat(alpha, first) - np.minimum.reduceat(alpha, first) < 0.5 / 1000)
    work = []
    for m in range(len(owner)):
        lo, hi = offsets[m], offsets[m + 1]
        klo, khi = kept_offsets[m], kept_offsets[m + 1]
        k = int(owner[m])
        kept = keep[lo:hi]
        st = settings[k]
        p, wd = pts[lo:hi], width[lo:hi]
        s_full = s_full_all[lo:hi]
        run = Run(kept_pts[klo:khi], kept_width[klo:khi], bool(closed[m]), s_kept_all[klo:khi])
        w = _RunWork(k, run, st, color[lo:hi], alpha[lo:hi], s_full, kept, p, wd,
                     tpls[k], uniform=bool(uniform[m]))  # fmt: skip
        # fitted along the run's own length (tiles and guides at its arc lengths), then
        # carried onto the simplified backbone through its kept vertices (it is a hair
        # shorter where the sampling's jitter went: a picture point stays beside the point of
        # the stroke it was fitted to, within a hair's change of scale along a chord)
        w.ctrl, w.is_line, w.sub, w.copies = place(
            w.tpl, st.fit, float(s_full[-1]), float(np.mean(wd)), st.repeat, st.gap,
            st.remainder)  # fmt: skip
        w.ctrl[..., 0] = np.interp(w.ctrl[..., 0], s_full[kept], run.arclength)
        work.append(w)
    return settings, work


def _run_arclength(points, offsets):
    """Arc length along each polyline from its first vertex, shape (V,) (polylines one after
    the other, ``offsets`` of shape (R + 1,), none empty)."""
    seg = np.zeros(len(points))
    d = points[1:] - points[:-1]
    seg[1:] = hypot(d[:, 0], d[:, 1])
    seg[offsets[:-1]] = 0.0  # not across from the previous polyline's end
    s = np.cumsum(seg)
    return s - np.repeat(s[offsets[:-1]], np.diff(offsets))


def _map(chain, extent, folds, tolerance):
    from linework.skeletal.deform import SkeletalMap
    from linework.skeletal.path import Path

    path = Path.polyline(chain.points, closed=chain.closed)
    w = chain.knots[:, 1]
    # one width for all: a number, so the map takes its fast path for constant widths
    width = float(w[0]) if np.all(w == w[0]) else np.column_stack([chain.knots[:, 0]
                                                                   / path.length, w])
    return SkeletalMap(path, width=width, joint="round", extent=extent, nonlocal_folds=folds,
                       fold_step=tolerance)


def _deform_chain(chain, members, work, extent, folds, tolerance):
    """Map the pictures of the runs ``members`` (of ``work``) along ``chain``."""
    from linework.marks.skeletal_tessellate import deform_polygons

    smap = _map(chain, extent, folds, tolerance)
    # every member's picture segments at once, moved to where its run starts on the chain
    ws = [work[k] for k in members]
    count = np.array([len(w.ctrl) for w in ws])
    n_sub = np.array([len(w.tpl.sub_closed) * w.copies for w in ws])
    ctrl = np.concatenate([w.ctrl for w in ws])
    ctrl[..., 0] += np.repeat(chain.start, count)[:, None]
    sub = np.concatenate([w.sub for w in ws]) + np.repeat(np.cumsum(n_sub) - n_sub, count)
    closed = np.concatenate([np.tile(w.tpl.sub_closed, w.copies) if w.copies > 1
                             else w.tpl.sub_closed for w in ws])  # fmt: skip
    across = np.repeat([w.run.width.max() for w in ws], count).astype(float)
    xy, along, offsets = deform_polygons(smap, ctrl, np.concatenate([w.is_line for w in ws]),
                                         sub, closed, across, tolerance)  # fmt: skip
    base = 0
    for j, k in enumerate(members):
        w = work[k]
        n = len(w.tpl.sub_closed) * w.copies
        offs = offsets[base : base + n + 1]
        lo, hi = offs[0], offs[-1]
        w.result = (xy[lo:hi], along[lo:hi] - chain.start[j], offs - lo)
        base += n


def _deform_all(work, tolerance, wheres):
    """Map every run's picture: one chain per picture extent, fold-avoiding runs alone."""
    from linework.marks.skeletal_folds import needs_fold_avoidance

    groups = {}
    for k, w in enumerate(work):
        groups.setdefault(w.tpl.extent, []).append(k)
    for extent, members in groups.items():
        runs = [work[k].run for k in members]
        ext = np.tile(np.asarray(extent, float), (len(runs), 1))
        folds = needs_fold_avoidance(runs, ext)
        batch = [k for k, f in zip(members, folds, strict=True) if not f]
        alone = [k for k, f in zip(members, folds, strict=True) if f]
        reach = np.array([work[k].run.width.max() * max(extent) for k in batch])
        jobs = [(chain, [batch[m] for m in idx], False)
                for chain, idx in chain_runs([work[k].run for k in batch], reach)]
        jobs += [(single_chain(work[k].run), [k], True) for k in alone]
        for chain, ids, fold in jobs:
            try:
                _deform_chain(chain, ids, work, extent, fold, tolerance)
            except LineworkError:
                # find the stroke at fault: each run on its own map
                for k in ids:
                    try:
                        _deform_chain(single_chain(work[k].run), [k], work, extent, True,
                                      tolerance)
                    except LineworkError as exc:
                        where = wheres[work[k].stroke]
                        raise RenderError(f"{where}: skeletal mark: {exc}") from None


def _fills_of_run(w, tolerance):
    """MarkFills of one run's deformed picture, in the picture's order."""
    st = w.settings
    definition = st.definition
    tpl = w.tpl
    xy, along, offs = w.result
    nsub = len(tpl.sub_item)
    uniform = w.uniform
    # one colour: the stroke's own (a mean would add rounding); else the mean
    mean_rgb = w.color[:1] if uniform else w.color.mean(axis=0, keepdims=True)
    mean_alpha = float(w.alpha[0] if uniform else w.alpha.mean())
    out = []
    for item_index, item in enumerate(definition.items):
        mine = tpl.item_subs[item_index]
        subs = mine if w.copies == 1 else (np.arange(w.copies)[:, None] * nsub + mine).ravel()
        polys = [(xy[offs[i] : offs[i + 1]], along[offs[i] : offs[i + 1]]) for i in subs]
        if item.stroke_width > 0 and item.stroke and item.cosmetic:
            # a cosmetic stroke: constant width, in the run's mean colour
            half = 0.5 * item.stroke_width
            outlines = []
            for (pl, _), i in zip(polys, subs, strict=True):
                closed = tpl.sub_closed[i % nsub]
                line = np.vstack([pl, pl[:1]]) if closed else pl
                poly = stroke_outline(line, np.full((len(line), 2), half), "round", tolerance)
                if len(poly) >= 3:
                    outlines.append(poly)
            colour = colorize(parse_colour(item.stroke), mean_rgb, st.colorize, st.key)
            out.append(MarkFill(outlines, colour[0], mean_alpha * item.opacity))
            continue
        if not item.fill:
            continue
        polys = [(p, a) for p, a in polys if len(p) >= 3]
        if not polys:
            continue
        picture = _parsed(item.fill)
        fill = MarkFill([p for p, _ in polys], _colorize_one(picture, mean_rgb[0], st),
                        mean_alpha * item.opacity, item.fill_rule, [a for _, a in polys])
        if not uniform:
            # the run's vertices on the simplified backbone's length scale
            s_mark = np.interp(w.s_full, w.s_full[w.kept], w.run.arclength)
            reach = w.width_full * max(tpl.extent)
            fill.shade = Shade(s_mark, colorize(picture, w.color, st.colorize, st.key),
                               w.alpha * item.opacity, w.points_full, reach)
        out.append(fill)
    return out


_COLOURS = {}


def _parsed(colour):
    """:func:`parse_colour`, remembered (a picture's few colours, for every stroke)."""
    got = _COLOURS.get(colour)
    if got is None:
        got = _COLOURS[colour] = parse_colour(colour)
        if len(_COLOURS) > 1024:
            _COLOURS.clear()
    return got


_TINTED = {}


def _colorize_one(picture, rgb, st):
    """:func:`colorize` of one picture colour for one stroke colour, remembered."""
    key = (tuple(picture.tolist()), tuple(rgb.tolist()), st.colorize,
           None if st.key is None else tuple(st.key.tolist()))  # fmt: skip
    got = _TINTED.get(key)
    if got is None:
        got = _TINTED[key] = colorize(picture, rgb[None], st.colorize, st.key)[0]
        if len(_TINTED) > 4096:
            _TINTED.clear()
    return got


def vector_pieces(fill):
    """A fill whose colour varies along its mark, as pieces of one colour each.

    The pieces follow :func:`colour_pieces` on the fill's shade and are cut across the mark at
    the pieces' ends. Where the alpha is the same all along, every piece is opaque and reaches
    ``SEAM_OVERLAP`` under the next one (so that no seam shows), and the alpha is the whole
    group's; otherwise the pieces abut, each with its own alpha.

    Parameters
    ----------
    fill : MarkFill
        With a ``shade``.

    Returns
    -------
    pieces : list of MarkFill
        In drawing order.
    group_alpha : float
        To apply to the pieces together.
    """
    sh = fill.shade
    bounds, rgb, alpha = colour_pieces(sh.rgb, sh.alpha)
    cuts = sh.s[bounds]
    same_alpha = np.ptp(sh.alpha) < 0.5 / 1000
    overlap = SEAM_OVERLAP if same_alpha else 0.0
    pieces = []
    for k in range(len(rgb)):
        lo = cuts[k] if k else -np.inf
        hi = cuts[k + 1] + overlap if k < len(rgb) - 1 else np.inf
        polys = []
        for p, a in zip(fill.polygons, fill.along, strict=True):
            if a.max() < lo or a.min() > hi:
                continue
            q = _clip_along(p, a, lo, hi)
            if len(q) >= 3:
                polys.append(q)
        if polys:
            pieces.append(MarkFill(polys, rgb[k], 1.0 if same_alpha else float(alpha[k]),
                                   fill.fill_rule))  # fmt: skip
    return pieces, float(sh.alpha[0]) if same_alpha else 1.0


def drawing_mark_fills(strokes, tolerance=0.1, wheres=None):
    """The filled shapes of many strokes' skeletal marks, made together.

    Parameters
    ----------
    strokes : list of DrawingStroke
        Each with a skeletal mark (see :func:`is_skeletal`).
    tolerance : float
        Largest distance between the polygons and the exact deformation, in drawing pixels.
    wheres : list of str, optional
        Names the strokes in error messages.

    Returns
    -------
    list of list of MarkFill
        Per stroke, in the picture's order (later items drawn over earlier ones).

    Raises
    ------
    RenderError
        A bad mark (see :func:`check_mark`).
    """
    if wheres is None:
        wheres = ["stroke"] * len(strokes)
    _, work = _prepare(strokes, wheres, tolerance)
    if work:
        _deform_all(work, tolerance, wheres)
    out = [[] for _ in strokes]
    for w in work:
        out[w.stroke].extend(_fills_of_run(w, tolerance))
    return out


def mark_fills(stroke, tolerance=0.1, where="stroke"):
    """The filled shapes of one stroke's skeletal mark (see :func:`drawing_mark_fills`).

    Returns
    -------
    list of MarkFill
    """
    return drawing_mark_fills([stroke], tolerance, [where])[0]


__all__ = ["COLORIZE", "FITS", "MarkFill", "MarkSettings", "Shade", "check_mark",
           "colour_pieces", "drawing_mark_fills", "is_skeletal", "mark_fills", "run_backbone",
           "vector_pieces"]  # fmt: skip
