"""SVG of a Drawing: Inkscape layers, filled outlines, media as CSS blend modes; plotter lines.

Each layer (style module) is an Inkscape layer (``inkscape:groupmode="layer"``); its shapes
(``DrawingShape``) come first, as filled paths (a cosmetic line as a stroked path), then its
strokes, then its labels as ``<text>``. A stroke is a
*filled* path, its outline (``outline.py``), so its varying thickness survives; a stroke whose
colour or alpha varies is a group of pieces, one per run of segments of one colour (8-bit
colour, alpha to 1/1000), each piece ending in a round cap under the next one so that no seam
shows. The media use CSS ``mix-blend-mode`` (HUMID multiply, DRY darken, OPAQUE normal) on the
stroke, which also isolates a stroke's pieces from each other. A textured stroke is drawn the
same way with a soft mask over it: a ``<mask>`` holding an ``<image>`` of the texture's alpha
laid along the stroke (``texture_masks.py``: the raster renderer's own mesh, by default at one
pixel per drawing pixel, PNG in a data URI); its outline stays a vector path in its colour(s),
so that an illustrator can still edit or recolour it. A stroke with a skeletal mark is its
deformed picture's filled paths (all of a drawing's marks made together), a group when it has
several, a fill whose colour varies along the mark cut into pieces of one colour along the
ribs, an image or a gradient in it a raster tile clipped by its vector outline (as a
document's pictures).

With ``centerlines=True`` (pen plotters) a stroke is its centre line with a constant
``stroke-width`` (the mean width) and the mean colour, without its texture; within each
layer, lines drawn with the same pen (colour, alpha and width) are merged where their ends
meet and ordered greedily, each next line being the one whose start or end (it may be
reversed) is nearest the pen.
"""

from __future__ import annotations

from xml.sax.saxutils import quoteattr

import numpy as np

from linework.marks.outline import outlines, visible_runs
from linework.marks.raster import TOLERANCE, _check_kinds, _check_shapes, check_stroke
from linework.marks.skeletal_marks import drawing_mark_fills, is_skeletal, vector_pieces

BLEND_CSS = {"opaque": None, "humid": "multiply", "dry": "darken"}
_FORMATS = {}


def _fmt(n):
    """'%.2f,%.2f' n times, space-separated, cached."""
    f = _FORMATS.get(n)
    if f is None:
        f = _FORMATS[n] = " ".join(["%.2f,%.2f"] * n)
    return f


def _hex(rgb):
    # plain floats: three numbers, where numpy's per-call cost would dominate
    r, g, b = (int(round(min(max(float(c), 0.0), 1.0) * 255)) for c in rgb)
    return f"#{r:02x}{g:02x}{b:02x}"


def _header(drawing, mark_pictures=False):
    w, h = drawing.width, drawing.height
    # pictures' tiles are <image xlink:href>, which SVG 1.1 viewers need
    pictures = mark_pictures or any(hasattr(shape, "triangles") for layer in drawing.layers
                                    for shape in getattr(layer, "shapes", ()))  # fmt: skip
    xlink = 'xmlns:xlink="http://www.w3.org/1999/xlink" ' if pictures else ""
    return [
        '<?xml version="1.0" encoding="UTF-8"?>',
        '<svg xmlns="http://www.w3.org/2000/svg" '
        f'xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" {xlink}'
        f'width="{w}" height="{h}" viewBox="0 0 {w} {h}">',
        f'<rect width="{w}" height="{h}" fill="#ffffff"/>',
    ]


def _layer_open(k, layer):
    return (
        f'<g id="layer{k + 1}" inkscape:groupmode="layer" inkscape:label={quoteattr(layer.name)}>'
    )


def _blend_attr(medium):
    css = BLEND_CSS[medium]
    return f' style="mix-blend-mode:{css}"' if css else ""


def colour_pieces(stroke):
    """Split a stroke's visible runs into pieces of one colour and alpha.

    A segment takes the mean colour and alpha of its two vertices, quantised (8-bit colour,
    alpha to 1/1000); consecutive segments that agree form one piece.

    Parameters
    ----------
    stroke : DrawingStroke

    Returns
    -------
    list of (int, int, ndarray of shape (3,), float, bool, bool)
        ``(start, stop, rgb, alpha, first, last)``: vertices ``start:stop`` (overlapping their
        neighbours by one vertex), and whether the piece begins / ends its run.
    """
    out = []
    color = np.clip(np.asarray(stroke.color, float), 0, 1)
    alpha = np.clip(np.asarray(stroke.alpha, float), 0, 1)
    for lo, hi in visible_runs(stroke.visible):
        if hi - lo == 1:
            out.append((lo, hi, color[lo], float(alpha[lo]), True, True))
            continue
        c = np.round((color[lo : hi - 1] + color[lo + 1 : hi]) * 127.5).astype(int)
        a = np.round((alpha[lo : hi - 1] + alpha[lo + 1 : hi]) * 500).astype(int)
        key = np.column_stack([c, a])
        change = np.flatnonzero((np.diff(key, axis=0) != 0).any(axis=1)) + 1
        bounds = np.r_[0, change, hi - lo - 1]
        for i in range(len(bounds) - 1):
            s0, s1 = int(bounds[i]), int(bounds[i + 1])
            out.append((lo + s0, lo + s1 + 1, key[s0, :3] / 255.0, key[s0, 3] / 1000.0,
                        s0 == 0, s1 == hi - lo - 1))  # fmt: skip
    return out


def _uniform(stroke):
    c = np.asarray(stroke.color)
    a = np.asarray(stroke.alpha)
    if len(c) == 0 or ((c == c[0]).all() and (a == a[0]).all()):
        return True
    return np.ptp(c, axis=0).max() < 0.5 / 255 and np.ptp(a) < 0.5 / 1000


def drawing_to_svg(drawing, centerlines=False, paper=None, texture_resolution=1.0):
    """The SVG text of a drawing.

    Parameters
    ----------
    drawing : Drawing
    centerlines : bool
        Centre lines with a stroke width, merged and ordered for pen plotters, instead of
        filled outlines.
    paper : str, ndarray of shape (H, W) or None
        A paper texture (built-in name or image file, or grey levels): a last layer, tiled,
        multiplied over the drawing.
    texture_resolution : float
        Pixels per drawing pixel of the texture masks: 1 shows the texture as the PNG at
        ``--scale 1`` does; more keeps its detail when zoomed in, at about the square of it in
        file size.

    Returns
    -------
    str

    Raises
    ------
    RenderError
        A stroke with an unknown medium or cap, or malformed arrays.
    """
    paper_layer = _paper_layer(drawing, paper) if paper is not None else []
    _check_shapes_of(drawing)
    if centerlines:
        text = _centerline_svg(drawing)[0]
        return text.replace("</svg>\n", "\n".join(paper_layer + ["</svg>\n"]))
    h = drawing.height
    # every piece of every stroke, so that all outlines are built in one call
    pts, th, offs, caps, end_caps, items = [], [], [0], [], [], []
    skeletal = []
    for li, layer in enumerate(drawing.layers):
        for si, s in enumerate(layer.strokes):
            _check_kinds(s, f"layer {layer.name!r}, stroke {si}")
            _check_shapes(s, f"layer {layer.name!r}, stroke {si}")
            cap = getattr(s, "cap", "butt")
            if is_skeletal(s):  # drawn from its deformed picture below
                skeletal.append(s)
                continue
            if _uniform(s):
                runs = visible_runs(s.visible)
                pieces = [(lo, hi, s.color[lo], float(s.alpha[lo]), True, True)
                          for lo, hi in runs]  # fmt: skip
                grouped = False
            else:
                check_stroke(s, f"layer {layer.name!r}, stroke {si}")  # NaN colours end here
                pieces = colour_pieces(s)
                grouped = True
            for lo, hi, rgb, alpha, first, last in pieces:
                pts.append(s.points[lo:hi])
                th.append(s.thickness[lo:hi])
                offs.append(offs[-1] + hi - lo)
                caps.append(cap if first else "butt")
                end_caps.append(cap if last else "round")
                items.append((li, si, grouped, _hex(rgb), alpha, s.medium))
    if items:
        pts, th = np.concatenate(pts), np.concatenate(th)
        if not (np.isfinite(pts).all() and np.isfinite(th).all()):
            for layer in drawing.layers:  # the per-stroke check names the bad stroke
                for si, s in enumerate(layer.strokes):
                    check_stroke(s, f"layer {layer.name!r}, stroke {si}")
        poly, poff = outlines(
            pts,
            th,
            np.array(offs),
            np.array(caps, object),
            TOLERANCE,
            np.array(end_caps, object),
        )
        poly[:, 1] = h - poly[:, 1]
    if skeletal and not _all_finite(skeletal):
        for layer in drawing.layers:  # the per-stroke check names the bad stroke
            for si, s in enumerate(layer.strokes):
                check_stroke(s, f"layer {layer.name!r}, stroke {si}")
    marks = _skeletal_fills(drawing)
    # The whole document is one format string, filled by one % with every coordinate: the
    # formatting then runs in C, not once per stroke. Literal text has its % doubled.
    in_marks = any(hasattr(f, "triangles") for fills in marks.values() for f in fills)
    out = [_esc(line) for line in _header(drawing, in_marks)]
    coords = []  # coordinate arrays in document order (with skeletal marks)
    up = []  # per array: whether it is a mark's, still y up
    kept = np.zeros(len(items), bool)
    k = 0
    n_masks = 0
    for li, layer in enumerate(drawing.layers):
        out.append(_esc(_layer_open(li, layer)))
        out.extend(_esc(line) for line in _shapes_svg(layer, h, li))
        for si, s in enumerate(layer.strokes):
            if is_skeletal(s):
                out.extend(_skeletal_svg(marks[li, si], s.medium, h, coords, up,
                                         f"mark{li + 1}-{si + 1}"))
                continue
            subs = []
            while k < len(items) and items[k][:2] == (li, si):
                n = poff[k + 1] - poff[k]
                if n >= 3:
                    subs.append((items[k], "M" + _fmt(n) + "Z"))
                    kept[k] = True
                    if marks:  # interleaved with skeletal marks: in document order
                        coords.append(poly[poff[k] : poff[k + 1]])
                        up.append(False)
                k += 1
            if not subs:
                continue
            grouped = subs[0][0][2]
            blend = _blend_attr(s.medium)
            if s.texture:  # a soft mask over the stroke (texture_masks.py)
                defs, mask_ref = _texture_mask_svg(s, h, n_masks, texture_resolution)
                n_masks += 1
                out.append(_esc(defs))
                blend = mask_ref + blend
            if not grouped:
                (_, _, _, colour, alpha, _), _ = subs[0]
                d = "".join(p for _, p in subs)
                opacity = f' fill-opacity="{alpha:.3f}"' if alpha < 1 else ""
                out.append(f'<path d="{d}" fill="{colour}"{opacity}{blend}/>')
                continue
            out.append(f"<g{blend}>")
            for (_, _, _, colour, alpha, _), d in subs:
                opacity = f' fill-opacity="{alpha:.3f}"' if alpha < 1 else ""
                out.append(f'<path d="{d}" fill="{colour}"{opacity}/>')
            out.append("</g>")
        out.extend(_esc(line) for line in _labels_svg(layer, h))
        out.append("</g>")
    out.extend(_esc(line) for line in paper_layer)
    out.append("</svg>")
    template = "\n".join(out) + "\n"
    if not marks:  # the plain strokes' outlines only: already in document order
        if not kept.any():
            return template % ()
        return template % tuple(poly[np.repeat(kept, np.diff(poff))].reshape(-1).tolist())
    if not coords:
        return template % ()
    xy = np.concatenate(coords)
    # the marks' coordinates, y up until here, flipped all at once
    flip = np.repeat(np.array(up), [len(c) for c in coords])
    xy[flip, 1] = h - xy[flip, 1]
    return template % tuple(xy.reshape(-1).tolist())


def _all_finite(strokes):
    """Whether every number of the strokes' points, thickness, colour and alpha is finite
    (one check over them all: the strokes' shapes are checked already)."""
    return all(np.isfinite(np.concatenate([np.asarray(getattr(s, name), float).reshape(-1)
                                           for s in strokes])).all()
               for name in ("points", "thickness", "color", "alpha"))  # fmt: skip


def _skeletal_fills(drawing):
    """The fills of every skeletal mark of a drawing, made together: {(layer, stroke): fills}."""
    keys, strokes, wheres = [], [], []
    for li, layer in enumerate(drawing.layers):
        for si, s in enumerate(layer.strokes):
            if is_skeletal(s):
                keys.append((li, si))
                strokes.append(s)
                wheres.append(f"layer {layer.name!r}, stroke {si}")
    if not strokes:
        return {}
    return dict(zip(keys, drawing_mark_fills(strokes, TOLERANCE, wheres), strict=True))


def _skeletal_svg(fills, medium, height, coords, up, ident="mark"):
    """SVG lines (format strings) of a skeletal mark's fills; their coordinates go to
    ``coords`` as they are, y up (``up`` says so for each: the caller flips them all at once).

    One fill is one ``path`` with the medium's blend; several are a group carrying the blend,
    so that the picture's parts cover each other and the medium acts on the whole mark. A fill
    whose colour varies along the mark is a group of pieces of one colour
    (``skeletal_marks.vector_pieces``), carrying their common opacity. An image or a gradient
    (a ``DrawingPicture``) is a raster tile clipped by its vector outline
    (``picture_meshes.picture_svg``), its clip path named ``ident`` and its place in the mark.
    """
    from linework.marks.picture_meshes import picture_svg

    def path(f):
        d = []
        for poly in f.polygons:
            coords.append(poly)
            up.append(True)
            d.append("M" + _fmt(len(poly)) + "Z")
        opacity = f' fill-opacity="{f.alpha:.3f}"' if f.alpha < 1 else ""
        rule = ' fill-rule="evenodd"' if f.fill_rule == "evenodd" else ""
        return f'<path d="{"".join(d)}" fill="{_hex(f.rgb)}"{opacity}{rule}'

    lines = []
    pictures = False
    for k, f in enumerate(fills):
        if hasattr(f, "triangles"):
            lines.extend(_esc(line) for line in picture_svg(f, f"{ident}-{k + 1}", height))
            pictures = True
            continue
        if f.shade is None:
            lines.append(path(f) + "/>")
            continue
        pieces, group_alpha = vector_pieces(f)
        lines.append(f'<g opacity="{group_alpha:.3f}">' if group_alpha < 1 else "<g>")
        lines.extend(path(p) + "/>" for p in pieces)
        lines.append("</g>")
    blend = _blend_attr(medium)
    if len(lines) == 1 and not pictures:
        return [lines[0][:-2] + f"{blend}/>"]
    if not lines:
        return []
    return [f"<g{blend}>", *lines, "</g>"]


def _fills_svg(fills, height, medium):
    """SVG lines of filled shapes (or constant-width lines) drawn as one mark with a medium.

    One fill is one ``path`` with the medium's blend; several are a group carrying the blend,
    so that the parts cover each other and the medium acts on the whole mark (as
    ``raster.draw_fills``).

    Parameters
    ----------
    fills : sequence of MarkFill or DrawingShape
        See ``raster.draw_fills``.
    height : float
        The page height: y is flipped to SVG's y down.
    medium : str
    """
    paths = []
    for f in fills:
        line = getattr(f, "line_width", 0.0) > 0
        closed = getattr(f, "closed", None)
        d = []
        for i, poly in enumerate(f.polygons):
            xy = np.asarray(poly, float).copy()
            if not len(xy):
                continue
            xy[:, 1] = height - xy[:, 1]
            shut = True if not line or closed is None else bool(closed[i])
            d.append("M" + _fmt(len(xy)) % tuple(xy.reshape(-1).tolist()) + ("Z" if shut else ""))
        if not d:
            continue
        if line:
            opacity = f' stroke-opacity="{f.alpha:.3f}"' if f.alpha < 1 else ""
            paint = f'fill="none" stroke="{_hex(f.rgb)}" stroke-width="{f.line_width:.4g}"'
            paths.append(f'<path d="{"".join(d)}" {paint}{opacity}')
            continue
        opacity = f' fill-opacity="{f.alpha:.3f}"' if f.alpha < 1 else ""
        rule = ' fill-rule="evenodd"' if f.fill_rule == "evenodd" else ""
        paths.append(f'<path d="{"".join(d)}" fill="{_hex(f.rgb)}"{opacity}{rule}')
    blend = _blend_attr(medium)
    if len(paths) == 1:
        return [paths[0] + f"{blend}/>"]
    if not paths:
        return []
    return [f"<g{blend}>", *(p + "/>" for p in paths), "</g>"]


def _shapes_svg(layer, height, index=0):
    """SVG lines of a layer's shapes, each one mark with its own medium.

    A :class:`~linework.marks.drawing.DrawingPicture` is a raster tile clipped by its vector
    outline (``picture_meshes.picture_svg``), its clip path named by the layer's ``index``.
    """
    from linework.marks.picture_meshes import picture_svg

    out = []
    for i, shape in enumerate(getattr(layer, "shapes", ())):
        if hasattr(shape, "triangles"):
            out.extend(picture_svg(shape, f"picture{index + 1}-{i + 1}", height,
                                   _blend_attr(shape.medium)))
        else:
            out.extend(_fills_svg([shape], height, shape.medium))
    return out


def _labels_svg(layer, height):
    """SVG ``<text>`` lines of a layer's labels."""
    from xml.sax.saxutils import escape

    return [f'<text x="{t.x:.2f}" y="{height - t.y:.2f}" font-family="sans-serif" '
            f'font-size="{t.size:.4g}" fill="{_hex(t.rgb)}">{escape(str(t.text))}</text>'
            for t in getattr(layer, "labels", ())]  # fmt: skip


def _check_shapes_of(drawing):
    from linework.marks.raster import check_shape

    for layer in drawing.layers:
        for i, shape in enumerate(getattr(layer, "shapes", ())):
            check_shape(shape, f"layer {layer.name!r}, shape {i}")


def _texture_mask_svg(stroke, height, index, resolution):
    """A textured stroke's ``<mask>`` (in a ``<defs>``) and the attribute that applies it.

    The mask is an image, white with the texture's alpha laid along the stroke
    (:func:`~linework.marks.texture_masks.texture_mask`), PNG in a data URI.

    Returns
    -------
    (str, str)
        The ``<defs>`` line (empty when the stroke covers nothing) and `` mask="url(#...)"``.
    """
    import base64

    from linework.marks.texture_masks import encode_alpha_png, texture_mask

    mask = texture_mask(stroke, height, 1.0, resolution, TOLERANCE)
    if mask is None:
        return "", ""
    ident = f"texture{index + 1}"
    data = base64.b64encode(encode_alpha_png(mask.alpha)).decode()
    box = f'x="{mask.x:.2f}" y="{mask.y:.2f}" width="{mask.width:.2f}" height="{mask.height:.2f}"'
    defs = (
        f'<defs><mask id="{ident}" maskUnits="userSpaceOnUse" {box}>'
        f'<image {box} preserveAspectRatio="none" href="data:image/png;base64,{data}"/>'
        "</mask></defs>"
    )
    return defs, f' mask="url(#{ident})"'


def _paper_layer(drawing, paper):
    """SVG lines of a locked top layer tiling the paper, blended by multiply."""
    import base64

    from linework.marks.raster import encode_png
    from linework.marks.textures import load_paper

    grey = load_paper(paper) if isinstance(paper, str) else np.asarray(paper, np.float32)
    g8 = np.round(np.clip(grey, 0, 1) * 255).astype(np.uint8)
    th, tw = g8.shape
    data = base64.b64encode(encode_png(np.repeat(g8[..., None], 3, axis=2), 9)).decode()
    w, h = drawing.width, drawing.height
    return [
        '<g id="paper" inkscape:groupmode="layer" inkscape:label="paper" '
        'style="mix-blend-mode:multiply" sodipodi:insensitive="true" '
        'xmlns:sodipodi="http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd">',
        f'<defs><pattern id="paper-tile" width="{tw}" height="{th}" '
        'patternUnits="userSpaceOnUse">'
        f'<image width="{tw}" height="{th}" href="data:image/png;base64,{data}"/></pattern></defs>',
        f'<rect width="{w}" height="{h}" fill="url(#paper-tile)"/>',
        "</g>",
    ]


def _esc(text):
    """Literal text inside the document's format string."""
    return text.replace("%", "%%")


# --- centre lines for pen plotters -------------------------------------------------------------


def _merge(lines, eps=1e-2):
    """Join polylines whose ends meet (within ``eps``), reversing them where needed.

    Parameters
    ----------
    lines : list of ndarray of shape (n_i, 2)

    Returns
    -------
    list of ndarray of shape (m_j, 2)
    """

    def key(p):
        return (round(p[0] / eps), round(p[1] / eps))

    ends = {}
    for i, ln in enumerate(lines):
        ends.setdefault(key(ln[0]), []).append((i, 0))
        ends.setdefault(key(ln[-1]), []).append((i, 1))
    used = [False] * len(lines)

    def take(p, exclude):
        for i, side in ends.get(key(p), []):
            if not used[i] and i != exclude:
                return i, side
        return None

    merged = []
    for i in range(len(lines)):
        if used[i]:
            continue
        used[i] = True
        chain = [lines[i]]
        for direction in (1, 0):  # grow forward from the end, then backward from the start
            while True:
                tip = chain[-1][-1] if direction else chain[0][0]
                nxt = take(tip, i)
                if nxt is None:
                    break
                j, side = nxt
                used[j] = True
                ln = lines[j]
                if direction:
                    chain.append(ln if side == 0 else ln[::-1])
                else:
                    chain.insert(0, ln if side == 1 else ln[::-1])
        merged.append(np.concatenate([chain[0]] + [c[1:] for c in chain[1:]]))
    return merged


def order_greedy(lines, start=(0.0, 0.0)):
    """Order polylines so that each next one starts nearest the pen (reversal allowed).

    Parameters
    ----------
    lines : list of ndarray of shape (n_i, 2)
    start : (float, float)
        Where the pen is at first.

    Returns
    -------
    ordered : list of ndarray of shape (n_i, 2)
        The same lines, some reversed.
    end : ndarray of shape (2,)
        Where the pen is at the end.
    """
    from scipy.spatial import cKDTree

    n = len(lines)
    if n == 0:
        return [], np.asarray(start, float)
    ends = np.array([[ln[0], ln[-1]] for ln in lines]).reshape(-1, 2)
    tree = cKDTree(ends)
    used = np.zeros(n, bool)
    pos = np.asarray(start, float)
    out = []
    for _ in range(n):
        k = 8
        while True:
            kk = min(k, 2 * n)
            _, idx = tree.query(pos, k=kk)
            idx = np.atleast_1d(idx)
            free = idx[~used[idx // 2]]
            if len(free) or kk == 2 * n:
                break
            k *= 4
        j = int(free[0])
        ln = lines[j // 2] if j % 2 == 0 else lines[j // 2][::-1]
        used[j // 2] = True
        out.append(ln)
        pos = ln[-1]
    return out, pos


def pen_travel(lines, start=(0.0, 0.0)):
    """Pen-up travel: the distance from each line's end (or ``start``) to the next start.

    Parameters
    ----------
    lines : list of ndarray of shape (n_i, 2)
    start : (float, float)

    Returns
    -------
    float
    """
    pos = np.asarray(start, float)
    total = 0.0
    for ln in lines:
        total += float(np.hypot(*(ln[0] - pos)))
        pos = ln[-1]
    return total


def _centerline_svg(drawing):
    """Centre-line SVG text, and the pen travel (before, after) merging and ordering."""
    h = drawing.height
    out = _header(drawing)
    before = after = 0.0
    pos_before = pos_after = np.zeros(2)
    for li, layer in enumerate(drawing.layers):
        out.append(_layer_open(li, layer))
        out.extend(_shapes_svg(layer, h, li))  # shapes stay filled: they have no centre line
        pens = {}
        for si, s in enumerate(layer.strokes):
            check_stroke(s, f"layer {layer.name!r}, stroke {si}")
            cap = getattr(s, "cap", "butt")
            for lo, hi in visible_runs(s.visible):
                if hi - lo < 2 and cap == "butt":
                    continue
                width = float(np.mean(np.maximum(s.thickness[lo:hi], 0).sum(axis=1)))
                if width <= 0:
                    continue
                rgb = np.mean(s.color[lo:hi], axis=0)
                alpha = float(np.mean(s.alpha[lo:hi]))
                pen = (_hex(rgb), round(alpha, 3), round(width, 2), cap, s.medium)
                line = np.column_stack([s.points[lo:hi, 0], h - s.points[lo:hi, 1]])
                pens.setdefault(pen, []).append(line)
        for (colour, alpha, width, cap, medium), lines in pens.items():
            before += pen_travel(lines, pos_before)
            pos_before = lines[-1][-1]
            ordered, pos = order_greedy(_merge(lines), pos_after)
            after += pen_travel(ordered, pos_after)
            pos_after = pos
            opacity = f' stroke-opacity="{alpha:.3f}"' if alpha < 1 else ""
            out.append(
                f'<g fill="none" stroke="{colour}" stroke-width="{width:.2f}"{opacity} '
                f'stroke-linecap="{cap}" stroke-linejoin="round"{_blend_attr(medium)}>'
            )
            for ln in ordered:
                flat = ln.reshape(-1).tolist()
                d = "M" + _fmt(len(ln)) % tuple(flat)
                if len(ln) == 1:
                    d += " l0,0"
                out.append(f'<path d="{d}"/>')
            out.append("</g>")
        out.extend(_labels_svg(layer, h))
        out.append("</g>")
    out.append("</svg>")
    return "\n".join(out) + "\n", (before, after)


def centerline_travel(drawing):
    """Pen-up travel of :func:`drawing_to_svg` with ``centerlines=True``, in pixels.

    Parameters
    ----------
    drawing : Drawing

    Returns
    -------
    (float, float)
        The travel drawing the lines in their drawing order, and after merging and ordering.
    """
    return _centerline_svg(drawing)[1]
