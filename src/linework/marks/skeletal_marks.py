"""Skeletal strokes as marks: a stroke definition's picture bent along a drawing stroke.

A stroke whose ``mark`` is ``{"type": "skeletal", "definition": NAME_OR_FILE, "fit": ...,
"colorize": ..., "repeat": N}`` (set by ``freestyle.shaders.SkeletalStrokeShader``) is drawn
as the filled paths of its definition, deformed along the stroke (``linework.skeletal``),
instead of its strip outline. This module turns such a stroke into filled polygons; the back
ends (``raster.py``, ``svg.py``, ``pdf.py``) draw them with the stroke's medium.

The geometry, per visible run of the stroke:

* **Backbone.** The run's points, repeated points dropped, as a polyline ``Path`` with round
  joints (the skeletal joints: the convex side of a corner follows a circle, the concave side
  is compressed towards the macroscopic centre of curvature, and ribs from distant parts are
  kept from crossing: the fold avoidance of ``skeletal/deform.py``).
* **Width and offset.** Freestyle's thickness is (right, left) with the right to the right of
  travel in its y-up coordinates. The mark's width at a vertex is ``right + left`` (linear in
  arc length between vertices, as the strip renderer's is) and its backbone is the stroke's
  shifted by ``(left - right) / 2`` along the left normal, which is the skeletal map's ``+v``
  side (the direction of travel turned +90°), so the mark covers exactly the strip's band.
* **Fit.** ``"stretch"``: the definition is stretched over the whole run, however short.
  ``"repeat"``: copies of the definition, each ``repeat`` pixels long along the run, placed end
  to end; the last copy is stretched to end with the run (between one and two tiles long),
  and a run shorter than one tile has one stretched copy. The copies are put into one picture
  first, so they bend through joints together and fold avoidance sees them all.

Colour (``colorize``):

* ``"tints"`` (the default; art brushes' *tints*): each picture fill's luminance ``Y`` (Rec.
  709 weights on its sRGB values) becomes a tint of the stroke's colour ``c``: ``c + Y (1 - c)``.
  Black parts take the stroke's colour, white stays white, greys become lighter tints.
* ``"none"``: the picture's own colours.

The stroke's colour and alpha are their means over the run's vertices (a colour varying along
a skeletal mark is not drawn yet); the alpha multiplies each picture item's opacity.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from linework.errors import LineworkError, RenderError
from linework.marks.outline import dedupe, stroke_outline, visible_runs

FITS = ("stretch", "repeat")
COLORIZE = ("tints", "none")
_LUMA = np.array([0.2126, 0.7152, 0.0722])
_MIN_WIDTH = 1e-3  # a zero width would make the compression limits divide by zero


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
    """

    polygons: list
    rgb: np.ndarray
    alpha: float
    fill_rule: str = "nonzero"


def is_skeletal(stroke):
    """Whether a drawing stroke is drawn with a skeletal mark."""
    mark = getattr(stroke, "mark", None)
    return isinstance(mark, dict) and mark.get("type") == "skeletal"


def check_mark(mark, where="stroke"):
    """The mark's settings, checked: ``(definition, fit, colorize, repeat)``.

    Raises
    ------
    RenderError
        A missing or unknown definition, fit or colourisation, or a bad repeat length.
    """
    from linework.skeletal.library import resolve

    name = mark.get("definition")
    if name is None:
        raise RenderError(f"{where}: skeletal mark has no 'definition'")
    try:
        definition = resolve(name)
    except LineworkError as exc:
        raise RenderError(f"{where}: {exc}") from None
    fit = mark.get("fit", "stretch")
    if fit not in FITS:
        raise RenderError(f"{where}: unknown skeletal fit {fit!r} (expected {', '.join(FITS)})")
    colorize = mark.get("colorize", "tints")
    if colorize not in COLORIZE:
        raise RenderError(
            f"{where}: unknown colorize {colorize!r} (expected {', '.join(COLORIZE)})"
        )
    repeat = mark.get("repeat")
    if fit == "repeat":
        try:
            repeat = float(repeat)
        except (TypeError, ValueError):
            raise RenderError(
                f"{where}: fit 'repeat' needs a repeat length, got {repeat!r}"
            ) from None
        if not (repeat > 0 and np.isfinite(repeat)):
            raise RenderError(f"{where}: repeat length must be positive, got {repeat!r}")
    return definition, fit, colorize, repeat


def _rgb(colour):
    """An SVG colour string as floats in [0, 1] (black for anything unreadable)."""
    if isinstance(colour, str) and len(colour) == 7 and colour.startswith("#"):
        try:
            return np.array([int(colour[i : i + 2], 16) for i in (1, 3, 5)]) / 255.0
        except ValueError:
            pass
    from svgelements import Color

    c = Color(colour)
    if c.value is None:
        return np.zeros(3)
    return np.array([c.red, c.green, c.blue], float) / 255.0


def _tiled(definition, length, tile):
    """``definition`` repeated every ``tile`` along ``length``, the last copy stretched.

    The copies go into one definition ``length`` long (same thickness), each copy's picture
    scaled along the backbone into its slot: an affine map, exact for the Béziers.
    """
    from linework.skeletal.definition import PictureItem, StrokeDefinition, SubPath

    n = max(1, int(length // tile))
    starts = np.arange(n) * tile
    sizes = np.full(n, float(tile))
    sizes[-1] = length - starts[-1]
    if n == 1:
        return definition
    fx = sizes / definition.length
    items = []
    for it in definition.items:
        subs = []
        for sp in it.subpaths:
            for x0, f in zip(starts.tolist(), fx.tolist(), strict=True):
                c = sp.ctrl.copy()
                c[..., 0] = x0 + c[..., 0] * f
                subs.append(SubPath(c, sp.is_line, sp.closed))
        items.append(PictureItem(subs, fill=it.fill, fill_rule=it.fill_rule, stroke=it.stroke,
                                 stroke_width=it.stroke_width, cosmetic=it.cosmetic,
                                 opacity=it.opacity))  # fmt: skip
    return StrokeDefinition(items, float(length), definition.thickness, name=definition.name)


def _left_normals(pts):
    """Unit left normals at the vertices: the mean of the adjacent segments' normals."""
    seg = np.diff(pts, axis=0)
    seg /= np.hypot(seg[:, 0], seg[:, 1])[:, None]
    n_seg = np.column_stack([-seg[:, 1], seg[:, 0]])
    n = np.empty_like(pts)
    n[0], n[-1] = n_seg[0], n_seg[-1]
    mid = n_seg[:-1] + n_seg[1:]
    norm = np.hypot(mid[:, 0], mid[:, 1])
    # a U-turn has no mean: keep the incoming segment's normal there
    n[1:-1] = np.where(norm[:, None] > 1e-9, mid / np.maximum(norm, 1e-12)[:, None], n_seg[:-1])
    return n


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
    pts, th = dedupe(np.asarray(points, float), np.maximum(np.asarray(thickness, float), 0.0))
    if len(pts) < 2:
        return None
    shift = 0.5 * (th[:, 1] - th[:, 0])
    if np.any(np.abs(shift) > 1e-9):
        pts = pts + shift[:, None] * _left_normals(pts)
        pts, th = dedupe(pts, th)
        if len(pts) < 2:
            return None
    return pts, np.maximum(th.sum(axis=1), _MIN_WIDTH)


def mark_fills(stroke, tolerance=0.1, where="stroke"):
    """The filled shapes of a stroke's skeletal mark.

    Parameters
    ----------
    stroke : DrawingStroke
        Its ``mark`` is a skeletal mark (see :func:`is_skeletal`).
    tolerance : float
        Largest distance between the polygons and the exact deformation, in drawing pixels.
    where : str
        Names the stroke in error messages.

    Returns
    -------
    list of MarkFill
        In the picture's order (later items drawn over earlier ones).

    Raises
    ------
    RenderError
        A bad mark (see :func:`check_mark`).
    """
    from linework.skeletal.apply import apply_stroke
    from linework.skeletal.path import Path

    definition, fit, colorize, repeat = check_mark(stroke.mark, where)
    out = []
    color = np.clip(np.asarray(stroke.color, float), 0, 1)
    alpha = np.clip(np.asarray(stroke.alpha, float), 0, 1)
    for lo, hi in visible_runs(np.asarray(stroke.visible, bool)):
        got = run_backbone(stroke.points[lo:hi], stroke.thickness[lo:hi])
        if got is None:
            continue
        pts, width = got
        s = np.r_[0.0, np.cumsum(np.hypot(*np.diff(pts, axis=0).T))]
        length = float(s[-1])
        defn = _tiled(definition, length, repeat) if fit == "repeat" else definition
        # a constant width as a number: the map then takes its per-segment fast path
        knots = float(width[0]) if np.ptp(width) == 0 else np.column_stack([s / length, width])
        try:
            # fold avoidance need not look at ribs closer than the output can show
            # a run that ends where it starts is a closed path: its seam is a joint, and fold
            # avoidance does not take its two ends for distant parts that meet
            closed = len(pts) > 3 and np.hypot(*(pts[-1] - pts[0])) < 1e-6 * max(length, 1.0)
            items = apply_stroke(defn, Path.polyline(pts, closed=closed), width=knots,
                                 joint="round",
                                 tolerance=tolerance, fold_step=tolerance)  # fmt: skip
        except LineworkError as exc:
            raise RenderError(f"{where}: skeletal mark: {exc}") from None
        c = color[lo:hi].mean(axis=0)
        a = float(alpha[lo:hi].mean())
        for it in items:
            if it.stroke_width > 0 and it.stroke:  # a cosmetic stroke: constant width
                polys = []
                half = 0.5 * it.stroke_width
                for pl, closed in zip(it.polylines, it.closed, strict=True):
                    line = np.vstack([pl, pl[:1]]) if closed else pl
                    th = np.full((len(line), 2), half)
                    poly = stroke_outline(line, th, "round", tolerance)
                    if len(poly) >= 3:
                        polys.append(poly)
                out.append(MarkFill(polys, _colour(it.stroke, c, colorize), a * it.opacity))
                continue
            if not it.fill:
                continue
            polys = [pl for pl in it.polylines if len(pl) >= 3]
            if polys:
                out.append(MarkFill(polys, _colour(it.fill, c, colorize), a * it.opacity,
                                    it.fill_rule))  # fmt: skip
    return out


def _colour(picture_colour, stroke_rgb, colorize):
    pic = _rgb(picture_colour)
    if colorize == "none":
        return pic
    y = float(_LUMA @ pic)
    return stroke_rgb + y * (1.0 - stroke_rgb)


__all__ = ["COLORIZE", "FITS", "MarkFill", "check_mark", "is_skeletal", "mark_fills",
           "run_backbone"]  # fmt: skip
