"""Raster images and gradient fills inside skeletal marks, deformed along the stroke.

A mark's definition may hold :class:`~linework.skeletal.picture_items.ImageItem`s and
:class:`~linework.skeletal.picture_items.GradientItem`s. They are drawn as documents draw
them (``skeletal/picture_mesh.py``, ``marks/picture_meshes.py``): a triangle mesh whose
vertices the mark's own skeletal map carries exactly (:func:`~linework.skeletal.picture_mesh.
adaptive_grid`, within the tolerance), texel coordinates (images) or colours (gradients) at
the vertices, clipped by the item's deformed outline. Each becomes a
:class:`~linework.marks.drawing.DrawingPicture` in the mark's parts, which the back ends draw
like a document's pictures: in PNG skia's ``drawVertices`` with trilinear mipmapping, in SVG
and PDF a raster tile clipped by the vector outline.

**Through the fit.** An image or gradient is placed by the definition's own box (as in a
document, anchoring moves the outline but not the box). Each tile of the fit stretches that
box over its span of the run, by the same affine map per piece (guides) as the picture's
segments; the mesh of all the tiles of one template is one grid in the map's ``(u, v)``, with
columns at every tile's and piece's ends, cut there into one block of vertices per tile, so
that each tile has its own texel coordinates and no triangle spans two tiles. Blocks reach one
output unit past the outline where they face no neighbour (the anti-aliased clip needs mesh
under its edge pixels) and meet exactly where tiles abut, so no pixel is drawn twice. An image
that reaches past its tile (over the backbone's ends) would overlap its neighbour's: then
each tile is a picture of its own.

**Colour.** ``colorize`` acts on images and gradients as on flat fills, colour by colour:

* a gradient's vertex colours take the stroke's colour and alpha *at each vertex* (its arc
  length along the mark: a vertex lies on the rib at that arc length), so a gradient follows
  the stroke's colour along the mark exactly at the vertices;
* an image's texels are colourised for the run's colour (its mean where the colour varies
  along the run), its alpha times the run's alpha (likewise): ``tints`` turns a photograph
  into tints of the stroke's colour by each texel's luminance (black texels become the stroke
  colour, white stays white) and keeps the texels' own alpha; ``none`` keeps the pixels as
  they are. The colourised pixels are kept per image, mode and 8-bit stroke colour, so that
  the mipmap pyramid is built once for all the strokes of one colour.
"""

from __future__ import annotations

import weakref
from collections import OrderedDict

import numpy as np

MARGIN = 1.0  # output units the mesh reaches past the outline for the anti-aliased clip
MIN_STEP = 4.0  # output units: the first mesh columns at most this close (see _initial_step)
_TINTED = OrderedDict()  # (id(pixels), mode, rgb8, key) -> (weak ref to pixels, tinted)
_TINTED_SIZE = 64


def is_mesh_item(item):
    """Whether a picture item is drawn as a mesh (an image or a gradient fill: the items with
    a ``deform_picture``, ``skeletal/picture_items.py``)."""
    return hasattr(item, "deform_picture")


def tinted_pixels(pixels, mode, rgb, key=None):
    """An image's straight RGBA texels colourised for one stroke colour (cached).

    Parameters
    ----------
    pixels : ndarray of shape (H, W, 4), uint8
    mode : str
        A colourisation (``skeletal_colour.COLORIZE``).
    rgb : ndarray of shape (3,)
        The stroke's colour (quantised to 8 bits for the cache).
    key : ndarray of shape (3,), optional

    Returns
    -------
    ndarray of shape (H, W, 4), uint8
        ``pixels`` itself for ``"none"``; the alpha is kept.
    """
    from linework.marks.skeletal_colour import colorize_many

    if mode == "none":
        return pixels
    rgb8 = tuple(np.clip(np.rint(np.asarray(rgb, float) * 255), 0, 255).astype(int).tolist())
    kk = None if key is None else tuple(np.round(np.asarray(key, float), 6).tolist())
    ck = (id(pixels), mode, rgb8, kk)
    got = _TINTED.get(ck)
    if got is not None and got[0]() is pixels:
        _TINTED.move_to_end(ck)
        return got[1]
    out = pixels.copy()
    flat = pixels[..., :3].reshape(-1, 3).astype(float) / 255.0
    c = np.asarray(rgb8, float) / 255.0
    done = colorize_many(flat, c[None, :], mode, key)
    out[..., :3] = np.clip(np.rint(done * 255.0), 0, 255).astype(np.uint8).reshape(
        pixels.shape[:2] + (3,))
    _TINTED[ck] = (weakref.ref(pixels, lambda _r, k=ck: _TINTED.pop(k, None)), out)
    if len(_TINTED) > _TINTED_SIZE:
        _TINTED.popitem(last=False)
    return out


def _item_box(item, definition):
    """The item's box in the definition's ``(u, v)``: its outline's extremes."""
    scale = np.array([definition.length, definition.thickness])
    c = np.concatenate([np.asarray(sp.ctrl, float).reshape(-1, 2) for sp in item.subpaths])
    uv = c / scale
    return float(uv[:, 0].min()), float(uv[:, 0].max()), float(uv[:, 1].min()), \
        float(uv[:, 1].max())


def _intervals(w, tiles_g, box, start, length):
    """Per tile, the mesh's span in the map's ``u`` and the tile's piece boundaries there.

    Returns
    -------
    spans : ndarray of shape (n, 2)
        ``[u_a, u_b]`` of each tile's block (margins included where no neighbour abuts).
    inner : ndarray of shape (m,)
        ``u`` of the pieces' boundaries inside the blocks (guides).
    """
    a, b = box[0], box[1]
    lo, hi, inner = [], [], []
    for t in tiles_g:
        knots = np.asarray(t.tpl.knots, float)
        za = int(np.clip(np.searchsorted(knots, a, side="right") - 1, 0, len(knots) - 2))
        zb = int(np.clip(np.searchsorted(knots, b, side="left") - 1, 0, len(knots) - 2))
        sa, sb = t.to_s(np.array([a, b]), np.array([za, zb]))
        lo.append(sa)
        hi.append(sb)
        inside = knots[1:-1][(knots[1:-1] > a) & (knots[1:-1] < b)]
        if len(inside):
            z = np.searchsorted(knots, inside, side="left") - 1
            inner.append(t.to_s(inside, z))
    to_u = lambda s: (start + w.to_mark(np.asarray(s, float))) / length  # noqa: E731
    ua, ub = to_u(lo), to_u(hi)
    inner = to_u(np.concatenate(inner)) if inner else np.zeros(0)
    m = MARGIN / length
    order = np.argsort(ua, kind="stable")
    ua_s, ub_s = ua[order], ub[order]
    ea, eb = ua_s - m, ub_s + m
    # where two blocks would overlap their margins, they meet between their spans
    if len(order) > 1:
        touch = eb[:-1] > ea[1:]
        mid = np.clip(0.5 * (ub_s[:-1] + ua_s[1:]), ub_s[:-1], None)
        eb[:-1] = np.where(touch, mid, eb[:-1])
        ea[1:] = np.where(touch, np.maximum(mid, ea[1:]), ea[1:])
    spans = np.empty((len(ua), 2))
    spans[order, 0], spans[order, 1] = ea, eb
    return spans, inner


def _overlap(spans):
    """Whether any two blocks overlap (an image reaching past its tile)."""
    s = spans[np.argsort(spans[:, 0])]
    return bool(np.any(s[1:, 0] < s[:-1, 1] - 1e-12))


def _definition_points(w, t, u_map, v, start, length, definition):
    """Definition coordinates of mesh vertices of tile ``t``: (N, 2)."""
    s = w.to_full(u_map * length - start)
    knots = np.asarray(t.tpl.knots, float)
    z = np.clip(np.searchsorted(t.s, s, side="right") - 1, 0, len(knots) - 2)
    ds = t.s[z + 1] - t.s[z]
    with np.errstate(divide="ignore", invalid="ignore"):
        u = np.where(ds > 0, knots[z] + (s - t.s[z]) * (knots[z + 1] - knots[z]) / ds,
                     knots[z])
    return np.column_stack([u * definition.length, v * definition.thickness])


def _initial_step(w):
    """Output units between a mark's first mesh columns: a quarter of the run's picture reach
    (as documents), but at least ``MIN_STEP`` (a thin mark would get columns a fraction of a
    pixel apart, for a map that is smooth between the backbone's vertices, which are columns
    anyway)."""
    return max(0.25 * float(w.run.width.max()) * max(w.extent), MIN_STEP)


def _blocks(uv, spans):
    """The grid cut into one block per span: (vertex ids, triangles in the block's ids)."""
    us = np.unique(uv[:, 0])
    nv = len(uv) // len(us)
    out = []
    for ua, ub in spans:
        i0 = int(np.searchsorted(us, ua - 1e-15 * max(1.0, abs(ua)), side="left"))
        i1 = int(np.searchsorted(us, ub + 1e-15 * max(1.0, abs(ub)), side="right")) - 1
        if i1 <= i0:
            out.append((np.zeros(0, np.int64), np.zeros((0, 3), np.int64)))
            continue
        ids = np.arange(i0 * nv, (i1 + 1) * nv)
        i, j = np.meshgrid(np.arange(i1 - i0), np.arange(nv - 1), indexing="ij")
        a = (i * nv + j).ravel()
        b = a + nv
        tri = np.concatenate([np.column_stack([a, b, b + 1]), np.column_stack([a, b + 1, a + 1])])
        out.append((ids, tri.astype(np.int64)))
    return out


def _item_mesh(smap, w, item, definition, tiles_g, start, tolerance, values, refine):
    """The meshes of one image or gradient item over the tiles ``tiles_g``.

    One grid for all the tiles, cut into a block per tile; where the blocks would overlap
    (an image reaching past its tile), one grid per tile.

    Parameters
    ----------
    values : callable
        ``(definition points (N, 2), map uv (N, 2)) -> (N, C)``: texel coordinates or colours.
    refine : bool
        Refine the grid for ``values`` as colours too (gradients).

    Returns
    -------
    list of (list of int, ndarray (N, 2), ndarray (T, 3), ndarray (N, C))
        The tiles of each mesh, its positions, triangles and per-vertex values.
    """
    length = smap.length
    box = _item_box(item, definition)
    spans, inner = _intervals(w, tiles_g, box, start, length)
    wmax = float(w.run.width.max())
    mv = MARGIN / wmax if wmax > 0 else 0.0
    v0, v1 = box[2] - mv, box[3] + mv
    if _overlap(spans):
        parts = [[k] for k in range(len(tiles_g))]
    else:
        parts = [list(range(len(tiles_g)))]
    return [got for members in parts
            if (got := _mesh_over(smap, w, tiles_g, np.asarray(members), spans[members], inner,
                                  (v0, v1), start, definition, tolerance, values, refine))]


def _mesh_over(smap, w, tiles_g, members, sp, inner, vrange, start, definition, tolerance,
               values, refine):
    """One grid over the blocks ``sp`` of the tiles ``members``, cut into them (see
    :func:`_item_mesh`); None when no block has a cell."""
    from linework.skeletal.picture_mesh import adaptive_grid

    length = smap.length
    order = np.argsort(sp[:, 0])

    def data(uv, tile_of):
        pts = np.empty((len(uv), 2))
        for k in np.unique(tile_of):
            sel = tile_of == k
            pts[sel] = _definition_points(w, tiles_g[k], uv[sel, 0], uv[sel, 1], start, length,
                                          definition)  # fmt: skip
        return values(pts, uv)

    def colour(q):
        # the tile whose block holds each point (in a gap: the one before)
        j = np.clip(np.searchsorted(sp[order, 0], q[:, 0], side="right") - 1, 0, len(order) - 1)
        return data(q, members[order[j]])

    uv, xy, _tri = adaptive_grid(smap, (float(sp[:, 0].min()), float(sp[:, 1].max()), *vrange),
                                 tolerance, colour=colour if refine else None,
                                 columns=np.concatenate([sp.ravel(), inner]),
                                 initial_step=_initial_step(w))  # fmt: skip
    pos, tris, vals, n = [], [], [], 0
    for k, (ids, t) in zip(members, _blocks(uv, sp), strict=True):
        if not len(t):
            continue
        pos.append(xy[ids])
        tris.append(t + n)
        vals.append(data(uv[ids], np.full(len(ids), k)))
        n += len(ids)
    if not pos:
        return None
    return list(members), np.concatenate(pos), np.concatenate(tris), np.concatenate(vals)


def run_pictures(smap, start, w, tolerance):
    """The images and gradients of one run's tiles, as ``DrawingPicture``s.

    Parameters
    ----------
    smap : SkeletalMap
        The map the run's polygons were drawn through (its chain's).
    start : float
        The run's arc length on that map's path.
    w : skeletal_marks._RunWork
        With its ``result`` (the deformed outlines).
    tolerance : float

    Returns
    -------
    dict of (int, int) to list of DrawingPicture
        By (template group, item index), in painting order (empty for an empty outline).
    """
    from linework.marks.drawing import DrawingPicture
    from linework.marks.skeletal_colour import colorize_many
    from linework.skeletal.picture_items import ImageItem

    if not any(is_mesh_item(it) for tpl, _ in w.placement.groups for it in tpl.main.items):
        return {}
    st = w.settings
    xy, _along, offs = w.result
    uniform = (np.ptp(w.color, axis=0).max() < 0.5 / 255) and (np.ptp(w.alpha) < 0.5 / 1000)
    mean_rgb = w.color[0] if uniform else w.color.mean(axis=0)
    mean_alpha = float(w.alpha[0] if uniform else w.alpha.mean())
    s_mark = w.to_mark(w.s_full)

    def gradient_values(grad):
        def values(pts, uv):
            c = np.asarray(grad.colour_at(pts), float)
            # the stroke's colour and alpha where each vertex lies along the mark
            s = uv[:, 0] * smap.length - start
            rgb = np.column_stack([np.interp(s, s_mark, w.color[:, i]) for i in range(3)])
            c[:, :3] = colorize_many(c[:, :3], rgb, st.colorize, st.key)
            c[:, 3] *= np.interp(s, s_mark, w.alpha)
            return np.clip(c, 0.0, 1.0)
        return values

    out = {}
    for g, (tpl, item_subs) in enumerate(w.placement.groups):
        tiles_g = [t for t in w.placement.tiles if t.tpl is tpl]
        definition = tpl.main
        for k, item in enumerate(definition.items):
            if not is_mesh_item(item):
                continue
            out[g, k] = []
            per_tile = np.asarray(item_subs[k]).reshape(max(len(tiles_g), 1), -1)
            if not tiles_g or per_tile.size == 0:
                continue
            image = isinstance(item, ImageItem)
            values = (lambda pts, _uv, _it=item: _it.texel(pts)) if image else \
                gradient_values(item.gradient)
            meshes = _item_mesh(smap, w, item, definition, tiles_g, start, tolerance, values,
                                refine=not image)  # fmt: skip
            pixels = tinted_pixels(item.pixels, st.colorize, mean_rgb, st.key) if image \
                else None
            for members, pos, tri, vals in meshes:
                outline = [xy[offs[i] : offs[i + 1]] for i in per_tile[members].ravel()]
                outline = [p for p in outline if len(p) >= 3]
                if not outline:
                    continue
                out[g, k].append(DrawingPicture(
                    outline=outline, positions=pos, triangles=tri,
                    tex=vals if image else None, colors=None if image else vals, image=pixels,
                    sampling=item.sampling if image else "mipmap",
                    alpha=float(item.opacity) * (mean_alpha if image else 1.0),
                    fill_rule=item.fill_rule))  # fmt: skip
    return out


__all__ = ["MARGIN", "is_mesh_item", "run_pictures", "tinted_pixels"]
