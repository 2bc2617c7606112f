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
``skeletal_colour.py``; with ``fit="repeat"``, pattern tiles ``outer_corner``,
``inner_corner``, ``start_tile``, ``end_tile`` and ``corner_angle``: see
``skeletal_pattern.py``.

Each tile of the fit is a whole application of its definition: anchored parts laid out for
its aspect factor, sub-strokes applied along their deformed paths through the mark's map
(``skeletal_substrokes.py``), images and gradients drawn as meshes through that map
(``skeletal_pictures.py``) and returned among the fills as ``DrawingPicture``s, which the back
ends draw as documents' pictures.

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
from linework.marks.skeletal_fit import (
    FITS,
    check_fit,
    guide_tile,
    placement,
    span_tile,
    template,
    tiles,
)
from linework.marks.skeletal_pattern import check_pattern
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
    pattern: object = None  # skeletal_pattern.Pattern: corner, start and end tiles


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
    pattern = check_pattern(mark, fit, where)
    return MarkSettings(definition, fit, mode, repeat, gap, remainder, guides, key, pattern)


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
    placement: object = None  # skeletal_fit.Placement: the tiles' segments in (s, v)
    ctrl: np.ndarray = None  # the placement's segments, s carried onto the simplified run
    extent: tuple = (0.5, 0.5)
    result: tuple = None
    extras: dict = None  # (group, item) -> DrawingPicture; ("sub", group) -> parts
    uniform: bool = True  # one colour and alpha all along (to the quantisation)

    def to_mark(self, s):
        """Arc length along the run (as fitted) -> along the simplified backbone."""
        return np.interp(s, self.s_full[self.kept], self.run.arclength)

    def to_full(self, s):
        """The inverse of :meth:`to_mark`."""
        return np.interp(s, self.run.arclength, self.s_full[self.kept])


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
    from linework.marks.skeletal_pattern import ROLES

    refs = [mark.get("definition")] + [mark[r] for r in ROLES if mark.get(r) is not None]
    if not all(isinstance(r, str) for r in refs):  # definitions themselves: cheap to check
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
    """Whether the definition files named by the mark (its own, its pattern tiles') are
    unchanged since they were resolved."""
    from linework.marks.skeletal_pattern import ROLES
    from linework.skeletal.library import is_cached

    return all(is_cached(mark[k]) for k in ("definition", *ROLES) if mark.get(k) is not None)


def _mean_width(s, width, s0, s1):
    """The mean of a run's width (linear between vertices) over ``[s0, s1]``."""
    if not s1 > s0:
        return float(np.interp(s0, s, width))
    return float(np.mean(np.interp(np.linspace(s0, s1, 33), s, width)))


def _run_tiles(st, p, wd, s_full, closed, may_roll=True):
    """The tiles of one run (``skeletal_fit.Tile``) and, for a loop with pattern corners, the
    arc length it should start at instead (its first corner tile's end; the tiles are then
    those of the loop started there, which the caller makes with ``may_roll=False``):
    ``(tiles, s_new or None)``."""
    from linework.marks import skeletal_pattern as pat
    from linework.marks.skeletal_fit import Tile, drawn_form

    length = float(s_full[-1])
    if st.fit == "stretch":
        return _spans_to_tiles(st, [("side", 0.0, length)], s_full, wd), None
    if st.fit == "guides":
        wmean = _mean_width(s_full, wd, 0.0, length)
        return [guide_tile(st.definition, st.guides, length, wmean)], None
    pattern, rolled = st.pattern, None
    if pattern is None:
        starts, sizes = tiles(length, st.repeat, st.gap, st.remainder)
        if not drawn_form(st.definition)[0].anchoring:  # one template: the spans as an array
            return [Tile(template(st.definition), np.column_stack([starts, starts + sizes]))], \
                None
        return _spans_to_tiles(st, [("side", a, a + b) for a, b in
                                    zip(starts.tolist(), sizes.tolist(), strict=True)],
                               s_full, wd), None
    cs, ct = np.zeros(0), np.zeros(0)
    wmean = _mean_width(s_full, wd, 0.0, length)
    if pattern.corners:
        corner_defs = [d for r, d in pattern.tiles.items() if r.endswith("corner")]
        radius = 0.5 * max(pat.tile_length(d, wmean) for d in corner_defs)
        cs, ct = pat.find_corners(p, s_full, radius, pattern.angle, closed)
        if closed and len(cs) and may_roll:
            s_new = pat.first_corner_end(length, cs, ct, pattern, wmean)
            if s_new is not None and s_new > 1e-9 * length:
                return [], s_new
    spans = pat.pattern_spans(length, closed, cs, ct, pattern, wmean, st.repeat, st.gap,
                              st.remainder)  # fmt: skip
    return _spans_to_tiles(st, spans, s_full, wd), rolled


def _spans_to_tiles(st, spans, s_full, wd):
    """``(role, s0, s1)`` spans as tiles: each a whole application of its definition, laid
    out for its own aspect factor where the definition is anchored (one template shared by
    all the tiles of an unanchored one)."""
    from linework.marks.skeletal_fit import Tile, drawn_form

    out, rows = [], {}
    for role, a, b in spans:
        definition = st.definition if role == "side" else st.pattern.tiles[role]
        if drawn_form(definition)[0].anchoring:
            out.append(span_tile(definition, a, b, _mean_width(s_full, wd, a, b), role))
        else:
            rows.setdefault(role, (definition, []))[1].append((a, b))
    # the tiles of an unanchored definition: one template, all their spans at once
    out += [Tile(template(d), np.array(ab, float), role) for role, (d, ab) in rows.items()]
    return out


def _prepare(strokes, wheres, tolerance):
    """Settings per stroke and the runs to draw, simplified, with their pictures fitted."""
    from linework.marks.simplify import simplify
    from linework.marks.skeletal_pattern import roll_start

    settings = [_settings(s.mark, where) for s, where in zip(strokes, wheres, strict=True)]
    pts, width, color, alpha, offsets, owner, closed = _all_runs(strokes)
    if len(owner) == 0:
        return settings, []
    try:
        ext = np.array([max(_settings_extent(st)) for st in settings])
    except LineworkError as exc:  # anchoring or flattening that cannot be done
        k = next(k for k, st in enumerate(settings) if not _extent_ok(st))
        raise RenderError(f"{wheres[k]}: skeletal mark: {exc}") from None
    # the backbones within a share of the tolerance: fewer joints to map, same picture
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
        p, wd, col, alp = pts[lo:hi], width[lo:hi], color[lo:hi], alpha[lo:hi]
        s_full = s_full_all[lo:hi]
        run_pts, run_width, run_s = kept_pts[klo:khi], kept_width[klo:khi], s_kept_all[klo:khi]
        try:
            run_tiles, rolled = _run_tiles(st, p, wd, s_full, bool(closed[m]))
            if rolled is not None:  # a loop started where its first corner tile ends
                p, (wd, col, alp, kept) = roll_start(rolled, p, s_full, [wd, col, alp, kept])
                s_full = _run_arclength(p, np.array([0, len(p)]))
                run_tiles, _ = _run_tiles(st, p, wd, s_full, True, may_roll=False)
                run_pts, run_width = p[kept], wd[kept]
                run_s = _run_arclength(run_pts, np.array([0, len(run_pts)]))
        except LineworkError as exc:
            raise RenderError(f"{wheres[k]}: skeletal mark: {exc}") from None
        run = Run(run_pts, run_width, bool(closed[m]), run_s)
        w = _RunWork(k, run, st, col, alp, s_full, kept, p, wd, uniform=bool(uniform[m]))
        w.placement = placement(run_tiles)
        w.extent = w.placement.extent
        # fitted along the run's own length (tiles and guides at its arc lengths), then
        # carried onto the simplified backbone through its kept vertices (it is a hair
        # shorter where the sampling's jitter went: a picture point stays beside the point of
        # the stroke it was fitted to, within a hair's change of scale along a chord)
        w.ctrl = w.placement.ctrl.copy()
        w.ctrl[..., 0] = w.to_mark(w.ctrl[..., 0])
        work.append(w)
    return settings, work


def _settings_extent(st):
    """The widest extent of a mark's definitions (its own and its pattern tiles')."""
    got = st.__dict__.get("_extent")
    if got is None:
        defs = [st.definition] + ([] if st.pattern is None else list(st.pattern.tiles.values()))
        e = np.array([template(d, st.guides if d is st.definition else None).extent
                      for d in defs])
        got = st.__dict__["_extent"] = (float(e[:, 0].max()), float(e[:, 1].max()))
    return got


def _extent_ok(st):
    try:
        _settings_extent(st)
    except LineworkError:
        return False
    return True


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
    """Map the pictures of the runs ``members`` (of ``work``) along ``chain``: their
    polygons, and their images, gradients and sub-strokes through the same map."""
    from linework.marks.skeletal_pictures import run_pictures
    from linework.marks.skeletal_substrokes import run_substrokes
    from linework.marks.skeletal_tessellate import deform_polygons

    smap = _map(chain, extent, folds, tolerance)
    # every member's picture segments at once, moved to where its run starts on the chain
    ws = [work[k] for k in members]
    count = np.array([len(w.ctrl) for w in ws])
    n_sub = np.array([len(w.placement.sub_closed) for w in ws])
    ctrl = np.concatenate([w.ctrl for w in ws])
    ctrl[..., 0] += np.repeat(chain.start, count)[:, None]
    sub = (np.concatenate([w.placement.sub for w in ws])
           + np.repeat(np.cumsum(n_sub) - n_sub, count))  # fmt: skip
    closed = np.concatenate([w.placement.sub_closed for w in ws])
    across = np.repeat([w.run.width.max() for w in ws], count).astype(float)
    lines = np.concatenate([w.placement.is_line for w in ws])
    xy, along, offsets = deform_polygons(smap, ctrl, lines, sub, closed, across, tolerance)
    base = 0
    for j, k in enumerate(members):
        w = work[k]
        n = len(w.placement.sub_closed)
        offs = offsets[base : base + n + 1]
        lo, hi = offs[0], offs[-1]
        w.result = (xy[lo:hi], along[lo:hi] - chain.start[j], offs - lo)
        base += n
        # images and gradients as meshes, sub-strokes applied along their deformed paths
        w.extras = {**run_pictures(smap, float(chain.start[j]), w, tolerance),
                    **run_substrokes(smap, float(chain.start[j]), w, tolerance)}


def _deform_all(work, tolerance, wheres):
    """Map every run's picture: one chain per picture extent, fold-avoiding runs alone."""
    from linework.marks.skeletal_folds import needs_fold_avoidance

    groups = {}
    for k, w in enumerate(work):
        groups.setdefault(w.extent, []).append(k)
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
    """The parts of one run's deformed picture, in painting order: :class:`MarkFill`s and,
    for images and gradient fills, ``DrawingPicture``s (template by template: each picture
    item over all the tiles of that template, then the template's sub-strokes)."""
    st = w.settings
    xy, along, offs = w.result
    closed_of = w.placement.sub_closed
    uniform = w.uniform
    # the run's vertices on the simplified backbone's length scale (where colour varies)
    s_mark = None if uniform else w.to_mark(w.s_full)
    # one colour: the stroke's own (a mean would add rounding); else the mean
    mean_rgb = w.color[:1] if uniform else w.color.mean(axis=0, keepdims=True)
    mean_alpha = float(w.alpha[0] if uniform else w.alpha.mean())
    extras = w.extras or {}
    out = []
    for g, (tpl, item_subs) in enumerate(w.placement.groups):
        for item_index, item in enumerate(tpl.main.items):
            if (g, item_index) in extras:  # an image or a gradient: its mesh
                out.extend(extras[g, item_index])
                continue
            subs = item_subs[item_index]
            polys = [(xy[offs[i] : offs[i + 1]], along[offs[i] : offs[i + 1]]) for i in subs]
            if item.stroke_width > 0 and item.stroke and item.cosmetic:
                # a cosmetic stroke: constant width, in the run's mean colour
                half = 0.5 * item.stroke_width
                outlines = []
                for (pl, _), i in zip(polys, subs, strict=True):
                    line = np.vstack([pl, pl[:1]]) if closed_of[i] else pl
                    poly = stroke_outline(line, np.full((len(line), 2), half), "round",
                                          tolerance)  # fmt: skip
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
                fill.shade = shade_of(w, picture, item.opacity, s_mark)
            out.append(fill)
        out.extend(extras.get(("sub", g), []))
    return out


def shade_of(w, picture, opacity, s_mark=None):
    """The :class:`Shade` of a fill of picture colour ``picture`` along a run of varying
    colour: the stroke's colour at the run's vertices, colourised, and its alpha."""
    st = w.settings
    s_mark = w.to_mark(w.s_full) if s_mark is None else s_mark
    reach = w.width_full * max(w.extent)
    return Shade(s_mark, colorize(picture, w.color, st.colorize, st.key), w.alpha * opacity,
                 w.points_full, reach)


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
