"""Sub-strokes of higher-order definitions inside skeletal marks, tile by tile.

A higher-order definition (``skeletal/compose.py``) holds applications of other definitions
along paths in its own coordinates. In a mark every tile of the fit is a full application of
its definition: the tile's template is laid out for the tile's aspect factor (anchoring,
``skeletal_fit.template``), its picture items go through the mark's map with the rest of the
run (``skeletal_tessellate.py``), and each of its sub-strokes is applied along its *deformed*
path through the same map (deferred application, ``compose.apply_substrokes``: the path mapped
within half the tolerance, the sub-stroke's width scaled with the mark's width where its path
lands, ``w W / T``, its own shear and joint, its own anchoring, recursion through ``self``).
So a sub-stroke is where the picture around it is, whatever the mark's fit.

The sub-strokes' output (``DeformedItem``s, already in the drawing's coordinates) becomes
the mark's parts: fills (:class:`~linework.marks.skeletal_marks.MarkFill`), colourised like the
picture's own; cosmetic strokes outlined at their width; images and gradients as
``DrawingPicture``s (``skeletal/picture_render.py``), colourised as in
``skeletal_pictures.py``. Where the stroke's colour varies along the mark a sub-stroke's fill
takes it as the picture's fills do (a colour mesh along the backbone in PNG; pieces cut along
the mark in SVG and PDF, each polygon vertex at the arc length of its nearest backbone point).

A recursive definition drawn with ``rendering="measured"`` is drawn by escape time in a mark
(the chaos game needs a path of its own, not a tile of a mark's map).
"""

from __future__ import annotations

import numpy as np

from linework.marks.skeletal_fit import shape_zones


def tile_shapes(w, tile, start, length):
    """A tile's laid-out sub-stroke paths in the map's ``(u, v)``.

    Parameters
    ----------
    w : skeletal_marks._RunWork
    tile : skeletal_fit.Tile
    start : float
        The run's arc length on the map's path.
    length : float
        The map's path length.

    Returns
    -------
    list of SubStrokeShape
    """
    from linework.skeletal.anchoring import SubStrokeShape

    out = []
    for sh in tile.tpl.shapes:
        c = np.array(sh.ctrl, float)
        z = shape_zones(tile.tpl, sh)
        s = tile.to_s(c[..., 0], z[:, None])
        c[..., 0] = (start + w.to_mark(s)) / length
        out.append(SubStrokeShape(c, sh.is_line, sh.closed, sh.width, sh.shear))
    return out


def nearest_along(points, backbone, s):
    """The arc length of each point's nearest point on a polyline (vectorised, chunked).

    Parameters
    ----------
    points : ndarray of shape (P, 2)
    backbone : ndarray of shape (M, 2)
    s : ndarray of shape (M,)
        Arc length at the backbone's vertices.

    Returns
    -------
    ndarray of shape (P,)
    """
    a, b = backbone[:-1], backbone[1:]
    d = b - a
    dd = np.sum(d * d, axis=1)
    out = np.empty(len(points))
    step = max(1, 2_000_000 // max(len(a), 1))
    for lo in range(0, len(points), step):
        p = points[lo : lo + step]
        rel = p[:, None, :] - a[None]
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.clip(np.where(dd > 0, np.sum(rel * d[None], axis=2) / dd, 0.0), 0.0, 1.0)
        gap = rel - t[..., None] * d[None]
        k = np.argmin(np.sum(gap * gap, axis=2), axis=1)
        rows = np.arange(len(p))
        out[lo : lo + step] = s[k] + t[rows, k] * (s[k + 1] - s[k])
    return out


def _parts(items, w, tolerance):
    """The mark's parts of sub-strokes' DeformedItems (see the module docstring)."""
    from linework.marks.outline import stroke_outline
    from linework.marks.skeletal_colour import colorize, colorize_many, parse_colour
    from linework.marks.skeletal_marks import MarkFill, shade_of
    from linework.marks.skeletal_pictures import tinted_pixels
    from linework.skeletal.picture_mesh import DeformedImage, DeformedShading
    from linework.skeletal.picture_render import drawing_picture

    st = w.settings
    uniform = (np.ptp(w.color, axis=0).max() < 0.5 / 255) and (np.ptp(w.alpha) < 0.5 / 1000)
    mean_rgb = w.color[:1] if uniform else w.color.mean(axis=0, keepdims=True)
    mean_alpha = float(w.alpha[0] if uniform else w.alpha.mean())
    s_mark = w.to_mark(w.s_full)
    out = []
    for it in items:
        if isinstance(it, DeformedImage | DeformedShading) and it.mesh is not None:
            pic = drawing_picture(it, None)
            if pic is None:
                continue
            if pic.image is not None:
                pic.image = tinted_pixels(pic.image, st.colorize, mean_rgb[0], st.key)
                pic.alpha *= mean_alpha
            else:
                c = np.array(pic.colors, float)
                c[:, :3] = colorize_many(c[:, :3], mean_rgb, st.colorize, st.key)
                c[:, 3] *= mean_alpha
                pic.colors = c
            out.append(pic)
            continue
        if it.stroke_width > 0 and it.stroke:
            half = 0.5 * it.stroke_width
            polys = []
            for pl, closed in zip(it.polylines, it.closed, strict=True):
                line = np.vstack([pl, pl[:1]]) if closed and len(pl) else pl
                if len(line) >= 2:
                    poly = stroke_outline(line, np.full((len(line), 2), half), "round",
                                          tolerance)  # fmt: skip
                    if len(poly) >= 3:
                        polys.append(poly)
            if polys:
                colour = colorize(parse_colour(it.stroke), mean_rgb, st.colorize, st.key)
                out.append(MarkFill(polys, colour[0], mean_alpha * it.opacity))
            continue
        if not it.fill:
            continue
        polys = [np.asarray(pl, float) for pl in it.polylines if len(pl) >= 3]
        if not polys:
            continue
        picture = parse_colour(it.fill)
        fill = MarkFill(polys, colorize(picture, mean_rgb, st.colorize, st.key)[0],
                        mean_alpha * it.opacity, it.fill_rule)  # fmt: skip
        if not uniform:
            fill.along = [nearest_along(p, w.points_full, s_mark) for p in polys]
            fill.shade = shade_of(w, picture, it.opacity, s_mark)
        out.append(fill)
    return out


def run_substrokes(smap, start, w, tolerance):
    """The sub-strokes of one run's tiles, applied through the run's map.

    Parameters
    ----------
    smap : SkeletalMap
        The map the run's polygons were drawn through.
    start : float
        The run's arc length on the map's path.
    w : skeletal_marks._RunWork
    tolerance : float

    Returns
    -------
    dict of ("sub", int) to list
        By template group: its tiles' sub-strokes' parts, tile after tile, in each tile the
        sub-strokes in order (groups without sub-strokes are left out).

    Raises
    ------
    DocumentError
        A sub-stroke naming a definition the library does not hold, definitions applying each
        other in a loop, too many applications.
    """
    from linework.skeletal.compose import _Walk, apply_substrokes

    out = {}
    for g, (tpl, _subs) in enumerate(w.placement.groups):
        if not tpl.shapes:
            continue
        items = []
        for t in w.placement.tiles:
            if t.tpl is not tpl or not t.s[-1] > t.s[0]:
                continue
            shapes = tile_shapes(w, t, start, smap.length)
            # the mark's width at the map's u: the chain's own width knots (smap._width)
            items += apply_substrokes(tpl.definition, tpl.main, shapes, smap, smap._width,
                                      tolerance, fold_step=tolerance, walk=_Walk(None))
        parts = _parts(items, w, tolerance)
        if parts:
            out["sub", g] = parts
    return out


__all__ = ["nearest_along", "run_substrokes", "tile_shapes"]
