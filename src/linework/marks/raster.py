"""Raster rendering of a Drawing with skia: antialiased marks, the paper's media, textures.

Media (the paper's §5, after its OpenGL blending)
-------------------------------------------------
The picture is drawn *inverted*, as the paper does: a blank page is black (0, 0, 0) and a mark
of colour ``c`` and alpha ``a`` adds ``1 - c``. Then

* OPAQUE (oil and other thick media) is ordinary source-over: the top mark covers;
* HUMID (ink) is additive in the inverted picture (skia ``kPlus``), i.e. subtractive on the
  page: ``page -= a (1 - c)``; overlaps build up, darker than either mark;
* DRY (graphite) keeps the darkest value: the maximum in the inverted picture (skia
  ``kLighten``, which blends that maximum by the mark's alpha), so overlaps do not build up.

The picture is inverted back at the end, and only then is a paper texture multiplied over it:
the paper is never part of what the marks blend with.

Vector back ends (PDF here through :func:`draw_drawing` with ``inverted=False``, SVG in
``svg.py``) use the blend modes those formats have: multiply for HUMID, darken for DRY.

How a stroke is drawn
---------------------
Its outline (``outline.py``) is one polygon per visible run, filled non-zero, so a stroke never
darkens itself where its pieces overlap. A stroke of one colour and alpha without texture is one
``drawPath``; the outlines of all strokes are built at once with numpy and handed to skia as
serialised paths. A stroke whose colour or alpha varies, or that has a texture, is drawn in its
own layer: a triangle mesh (``stroke_mesh``) carrying the per-vertex colours (interpolated
along the stroke) and the texture, as an alpha map with ``u`` along the arc length and ``v``
across, replaces the layer's pixels, the antialiased outline then masks it (``kDstIn``), and the
layer is composited with the medium's blend mode.

Hairlines: a run whose width is under one output pixel is widened to one pixel and its alpha
scaled by its width, so it stays visible and antialiased and keeps its amount of ink.

Skeletal marks (``skeletal_marks.py``): all of a drawing's are made together first, their
fills turned into skia paths from one serialised buffer; a mark of several fills is one layer
blended with its medium. A fill whose colour varies along the mark is a colour mesh along the
run masked by the fill's path (PNG), or pieces of one colour (PDF); an image or a gradient in
the mark (``skeletal_pictures.py``) is a ``DrawingPicture`` drawn in its place in the mark's
layer as documents draw theirs (``picture_meshes.py``). A layer's filled shapes
(``DrawingShape``s, under its strokes) are drawn by :func:`draw_fills`, each one mark with its
medium. In PDF a textured stroke is its vector pieces multiplied by a soft mask of its texture
(``texture_masks.py``): skia's PDF back end drops meshes.
"""

from __future__ import annotations

import struct

import numpy as np

from linework.errors import RenderError
from linework.marks.outline import CAPS, outlines, stroke_mesh, visible_runs
from linework.marks.skeletal_marks import drawing_mark_fills, is_skeletal, vector_pieces
from linework.marks.skia_paths import paths_from_polygons

MEDIA = ("opaque", "humid", "dry")
TOLERANCE = 0.1  # output pixels between round joins and their polygons


def _skia():
    import skia

    return skia


_BLENDS = {}


def _blend(medium, inverted):
    key = (medium, inverted)
    if key not in _BLENDS:
        _BLENDS[key] = _blend_mode(medium, inverted)
    return _BLENDS[key]


def _blend_mode(medium, inverted):
    skia = _skia()
    if inverted:
        table = {"opaque": skia.BlendMode.kSrcOver, "humid": skia.BlendMode.kPlus,
                 "dry": skia.BlendMode.kLighten}  # fmt: skip
    else:
        table = {"opaque": skia.BlendMode.kSrcOver, "humid": skia.BlendMode.kMultiply,
                 "dry": skia.BlendMode.kDarken}  # fmt: skip
    return table[medium]


def check_stroke(stroke, where="stroke"):
    """Raise :class:`RenderError` for a stroke the back ends cannot draw.

    Parameters
    ----------
    stroke : DrawingStroke
    where : str
        Names the stroke in the message.
    """
    _check_kinds(stroke, where)
    _check_shapes(stroke, where)
    for name in ("points", "thickness", "color", "alpha"):
        if not np.all(np.isfinite(getattr(stroke, name))):
            raise RenderError(f"{where}: non-finite {name} (NaN or infinity)")


def _check_kinds(stroke, where):
    if stroke.medium not in MEDIA:
        raise RenderError(
            f"{where}: unknown medium {stroke.medium!r} (expected {', '.join(MEDIA)})"
        )
    cap = getattr(stroke, "cap", "butt")
    if cap not in CAPS:
        raise RenderError(f"{where}: unknown cap {cap!r} (expected {', '.join(CAPS)})")


def _check_shapes(stroke, where):
    n = len(stroke.points)
    for name, shape in (("points", (n, 2)), ("thickness", (n, 2)), ("color", (n, 3)),
                        ("alpha", (n,)), ("visible", (n,))):  # fmt: skip
        got = np.shape(getattr(stroke, name))
        if got != shape:
            raise RenderError(f"{where}: {name} has shape {got}, expected {shape}")


def _where(drawing, k):
    """'layer NAME, stroke I' for the k-th stroke of a drawing."""
    for layer in drawing.layers:
        if k < len(layer.strokes):
            return f"layer {layer.name!r}, stroke {k}"
        k -= len(layer.strokes)
    return "stroke"  # pragma: no cover


class _Pieces:
    """The visible runs of every stroke of a drawing, in drawing order, as ragged arrays.

    Points are scaled to output pixels (still y up); hairlines are widened (``alpha_factor``
    per piece). ``uniform`` tells, per stroke, whether its colour and alpha are constant.
    """

    def __init__(self, drawing, scale):
        pts, th, col, alp, owner, sizes = [], [], [], [], [], []
        self.strokes = []
        caps, textured, skeletal = [], [], []  # per stroke
        for layer in drawing.layers:
            for si, s in enumerate(layer.strokes):
                # the cheap checks here (this loop is the per-stroke cost of a big drawing);
                # the array shapes are checked once concatenated, or per stroke on a mismatch
                cap = getattr(s, "cap", "butt")
                if s.medium not in MEDIA or cap not in CAPS:
                    _check_kinds(s, f"layer {layer.name!r}, stroke {si}")
                k = len(self.strokes)
                self.strokes.append(s)
                caps.append(cap)
                textured.append(bool(s.texture))
                skeletal.append(is_skeletal(s))
                vis = s.visible
                n = len(s.points)
                if isinstance(vis, np.ndarray) and len(vis) == n and n and vis.all():
                    pts.append(s.points)
                    th.append(s.thickness)
                    col.append(s.color)
                    alp.append(s.alpha)
                    owner.append(k)
                    sizes.append(n)
                    continue
                _check_shapes(s, f"layer {layer.name!r}, stroke {si}")
                for lo, hi in visible_runs(np.asarray(vis, bool)):
                    pts.append(s.points[lo:hi])
                    th.append(s.thickness[lo:hi])
                    col.append(s.color[lo:hi])
                    alp.append(s.alpha[lo:hi])
                    owner.append(k)
                    sizes.append(hi - lo)
        self.caps = np.array(caps, object)
        self.textured = np.array(textured, bool)
        self.skeletal = np.array(skeletal, bool)
        # every piece's arrays as long as its points (the columns are checked concatenated)
        if not all(list(map(len, part)) == sizes for part in (pts, th, col, alp)):
            for layer in drawing.layers:
                for si, s in enumerate(layer.strokes):
                    _check_shapes(s, f"layer {layer.name!r}, stroke {si}")
        self.owner = np.asarray(owner, np.int64)
        # (np.r_, np.diff, ufunc.at cost microseconds a call: the causal density draws a
        # drawing in progress a stroke or two at a time)
        sizes = np.asarray(sizes, np.int64)
        self.offsets = np.zeros(len(sizes) + 1, np.int64)
        np.cumsum(sizes, out=self.offsets[1:])
        # the pieces of each stroke follow each other: where each stroke's run of them starts
        change = np.ones(len(owner) + 1, bool)
        change[1:-1] = self.owner[1:] != self.owner[:-1]
        self.bounds = np.flatnonzero(change)
        if not len(sizes):
            self.points = np.zeros((0, 2))
            self.thickness = np.zeros((0, 2))
            self.color = np.zeros((0, 3))
            self.alpha = np.zeros(0)
            self.alpha_factor = np.zeros(0)
            return
        arrays = {}
        for name, parts, columns in (("points", pts, (2,)), ("thickness", th, (2,)),
                                     ("color", col, (3,)), ("alpha", alp, ())):  # fmt: skip
            try:
                a = np.concatenate(parts).astype(float, copy=False)
            except ValueError:  # columns that differ between strokes
                a = None
            if a is None or a.shape[1:] != columns:
                for layer in drawing.layers:
                    for si, st in enumerate(layer.strokes):
                        _check_shapes(st, f"layer {layer.name!r}, stroke {si}")
                raise RenderError(f"{name}: arrays of different shapes")  # pragma: no cover
            if not np.isfinite(a).all():
                bad = ~np.isfinite(a)
                row = int(np.flatnonzero(bad.reshape(len(a), -1).any(axis=1))[0])
                piece = int(np.searchsorted(self.offsets, row, side="right") - 1)
                where = _where(drawing, int(self.owner[piece]))
                raise RenderError(f"{where}: non-finite {name} (NaN or infinity)")
            arrays[name] = a
        self.points = arrays["points"] * scale
        self.thickness = np.maximum(arrays["thickness"], 0.0) * scale
        self.color = np.clip(arrays["color"], 0.0, 1.0)
        self.alpha = np.clip(arrays["alpha"], 0.0, 1.0)
        width = self.thickness.sum(axis=1)
        starts = self.offsets[:-1]
        wmax = np.maximum.reduceat(width, starts)
        thin = wmax < 1.0
        if thin.any():
            grow = np.where(thin & (wmax > 0), 1.0 / np.maximum(wmax, 1e-12), 1.0)
            self.thickness *= np.repeat(grow, sizes)[:, None]
        self.alpha_factor = np.where(thin, wmax, 1.0)
        # constant colour and alpha per stroke (over all its pieces)
        ca = np.concatenate([self.color, self.alpha[:, None]], axis=1)
        spread = (np.maximum.reduceat(ca, starts) - np.minimum.reduceat(ca, starts)).max(axis=1)
        first = ca[starts]
        n = len(self.strokes)
        runs = self.bounds[:-1]  # each stroke's first piece
        ok = spread < 0.5 / 255
        if len(runs) < len(sizes):  # a stroke of several pieces: all of one colour too
            run_of = np.repeat(np.arange(len(runs)), np.diff(self.bounds))
            ok &= np.abs(first - first[runs][run_of]).max(axis=1) < 0.5 / 255
            ok = np.logical_and.reduceat(ok, runs)
        self.uniform = np.ones(n, bool)
        self.uniform[self.owner[runs]] = ok
        self.first_rgba = np.full((n, 4), np.nan)
        self.first_rgba[self.owner[runs]] = first[runs]


_TEXTURE_IMAGES = {}


def _texture_image(name):
    """The skia image (white, alpha = the texture) of a stroke texture, cached."""
    from linework.marks.textures import load_texture

    skia = _skia()
    alpha = load_texture(name)
    key = (name, alpha.shape)
    if key not in _TEXTURE_IMAGES:
        a8 = np.round(alpha * 255).astype(np.uint8)
        rgba = np.empty(a8.shape + (4,), np.uint8)
        rgba[..., :3] = a8[..., None]  # premultiplied white
        rgba[..., 3] = a8
        _TEXTURE_IMAGES[key] = skia.Image.fromarray(
            rgba, skia.ColorType.kRGBA_8888_ColorType, skia.AlphaType.kPremul_AlphaType
        )
    return _TEXTURE_IMAGES[key]


class _StrokePlan:
    """What :func:`draw_drawing` draws for each stroke of a drawing (of strokes alone): the
    visible pieces, the outline paths (all made at once), and per stroke that has pieces
    whether it is one ``drawPath`` (``simple``) with its colour and blend."""

    def __init__(self, drawing, scale, inverted, tolerance):
        self.pieces = pieces = _Pieces(drawing, scale)
        self.empty = len(pieces.owner) == 0
        if self.empty:
            return
        for k in np.flatnonzero(pieces.textured).tolist():  # fail before drawing anything
            _texture_image(pieces.strokes[k].texture)
        height = drawing.height * scale
        skeletal = pieces.skeletal
        marks = _skeletal_paths(drawing, pieces, skeletal, scale, height, tolerance, inverted)
        # the strip outlines of the other strokes, all at once; a skeletal stroke's pieces get
        # empty outlines, so that every piece keeps its place in the arrays
        owner = pieces.owner
        plain = ~skeletal[owner]
        sizes_in = np.diff(pieces.offsets)
        poly = np.zeros((0, 2))
        sizes = np.zeros(len(plain), np.int64)
        if plain.all():  # (the usual case: no copies)
            poly, poff_in = outlines(pieces.points, pieces.thickness, pieces.offsets,
                                     pieces.caps[owner], tolerance)  # fmt: skip
            sizes = np.diff(poff_in)
        elif plain.any():
            rows = np.repeat(plain, sizes_in)
            offs_in = np.r_[0, np.cumsum(sizes_in[plain])]
            poly, poff_in = outlines(pieces.points[rows], pieces.thickness[rows], offs_in,
                                     pieces.caps[owner[plain]], tolerance)  # fmt: skip
            sizes[plain] = np.diff(poff_in)
        poly[:, 1] = height - poly[:, 1]
        # one path per stroke: the polygons of its pieces follow each other
        bounds = pieces.bounds  # (where each stroke's pieces start)
        starts, ends = bounds[:-1], bounds[1:]
        paths = paths_from_polygons(poly, sizes, bounds)

        # a stroke of one colour and alpha, untextured, with one hairline factor, is one drawPath
        factor = pieces.alpha_factor
        one_factor = np.maximum.reduceat(factor, starts) == np.minimum.reduceat(factor, starts)
        ks = owner[starts]
        simple = (pieces.uniform[ks] & ~pieces.textured[ks] & one_factor & ~skeletal[ks]).tolist()
        rgba = pieces.first_rgba[ks]
        if inverted:
            rgba[:, :3] = 1.0 - rgba[:, :3]
        rgba[:, 3] *= factor[starts]
        blends = [_blend(pieces.strokes[k].medium, inverted) for k in ks.tolist()]
        self.marks, self.height, self.skeletal, self.sizes_in = marks, height, skeletal, sizes_in
        self.starts, self.ends, self.paths, self.ks = starts, ends, paths, ks
        self.simple, self.rgba, self.blends = simple, rgba, blends


def prepare_strokes(strokes, width, height, scale=1.0, inverted=True, tolerance=TOLERANCE):
    """What :func:`draw_drawing` draws of each of ``strokes``, made for all of them at once,
    to be drawn later a few at a time (:func:`draw_prepared`): the same paths, colours and
    blends, so the same pixels. (The causal density draws the strokes of a drawing in
    progress one or two at a time, as it needs them: one outline pass for all of them then.)

    Parameters
    ----------
    strokes : list of DrawingStroke
    width, height : int
        The drawing's size.
    scale, inverted, tolerance
        As for :func:`draw_drawing`.

    Returns
    -------
    list
        Per stroke: a tuple of draw commands (``(path, rgba, blend)``, none when it draws
        nothing) for a stroke drawn as one path of one colour, else None (a stroke with a
        texture, a mark or a varying colour, or one the renderer would reject: to be drawn by
        :func:`draw_drawing` itself, which says what is wrong).
    """
    from linework.marks.drawing import Drawing, DrawingLayer

    out = [None] * len(strokes)
    plain = [k for k, st in enumerate(strokes) if not st.texture and st.mark is None]
    if not plain:
        return out
    try:
        plan = _StrokePlan(Drawing(width, height, [DrawingLayer("prepared", [strokes[k] for k in
                                                                            plain])]),
                           scale, inverted, tolerance)  # fmt: skip
    except RenderError:  # (draw_drawing will raise it when the stroke is drawn, if ever)
        return out
    for k in plain:
        out[k] = ()  # no visible piece: nothing drawn
    if plan.empty:
        return out
    for k, path, easy, colour, blend in zip(plan.ks.tolist(), plan.paths, plan.simple,
                                            plan.rgba.tolist(), plan.blends,
                                            strict=True):  # fmt: skip
        out[plain[k]] = (((path, colour, blend),) if path is not None else ()) if easy else None
    return out


def draw_prepared(canvas, commands):
    """Draw the commands of :func:`prepare_strokes` (tuples, in order) as :func:`draw_drawing`
    draws them."""
    skia = _skia()
    paint = skia.Paint(AntiAlias=True)
    for command in commands:
        for path, colour, blend in command:
            paint.setColor4f(skia.Color4f(*colour))
            paint.setBlendMode(blend)
            canvas.drawPath(path, paint)


def draw_drawing(canvas, drawing, scale=1.0, inverted=True, tolerance=TOLERANCE):
    """Draw every stroke of a drawing on a skia canvas, in order.

    Parameters
    ----------
    canvas : skia.Canvas
        Its pixels are ``drawing.width * scale`` by ``drawing.height * scale``.
    drawing : Drawing
    scale : float
    inverted : bool
        True: the canvas holds the inverted picture (black page) and the media use the paper's
        additive and maximum blends; False: a white page and multiply/darken (for PDF).
    tolerance : float
        Output pixels.

    Raises
    ------
    RenderError
        An unknown medium, cap or texture, an unreadable texture file, a malformed stroke.
    """
    skia = _skia()
    if any(getattr(la, "shapes", None) or getattr(la, "labels", None) for la in drawing.layers):
        return _draw_layers(canvas, drawing, scale, inverted, tolerance)
    plan = _StrokePlan(drawing, scale, inverted, tolerance)
    if plan.empty:
        return
    pieces, marks, height, skeletal = plan.pieces, plan.marks, plan.height, plan.skeletal
    starts, ends, paths = plan.starts, plan.ends, plan.paths
    factor, sizes_in = pieces.alpha_factor, plan.sizes_in
    paint = skia.Paint(AntiAlias=True)
    offs = pieces.offsets
    for a, b, k, path, easy, colour, blend in zip(starts.tolist(), ends.tolist(),
                                                  plan.ks.tolist(), paths, plan.simple,
                                                  plan.rgba.tolist(), plan.blends,
                                                  strict=True):  # fmt: skip
        if easy:
            if path is not None:
                paint.setColor4f(skia.Color4f(*colour))
                paint.setBlendMode(blend)
                canvas.drawPath(path, paint)
            continue
        stroke = pieces.strokes[k]
        if skeletal[k]:  # the deformed picture instead of the strip
            _draw_skeletal(canvas, marks.get(k, []), blend, inverted, scale, height, tolerance)
            continue
        if path is None:
            continue
        if not inverted:  # vector output: pieces of one colour, texture as a mask (pdf.py)
            _draw_pieces(canvas, stroke, path, blend, scale, height, tolerance)
            continue
        alpha = pieces.alpha[offs[a] : offs[b]] * np.repeat(factor[a:b], sizes_in[a:b])
        _draw_layered(canvas, pieces, a, b, path, blend, inverted, height, tolerance, alpha)


FILL_RULES = ("nonzero", "evenodd")


def check_shape(shape, where="shape"):
    """Raise :class:`RenderError` for a :class:`~linework.marks.drawing.DrawingShape` the back
    ends cannot draw (an unknown medium or fill rule, malformed or non-finite arrays).

    Parameters
    ----------
    shape : DrawingShape or DrawingPicture
    where : str
        Names the shape in the message.
    """
    if hasattr(shape, "triangles"):
        return check_picture(shape, where)
    if shape.medium not in MEDIA:
        raise RenderError(f"{where}: unknown medium {shape.medium!r} (expected {', '.join(MEDIA)})")
    if shape.fill_rule not in FILL_RULES:
        raise RenderError(f"{where}: unknown fill rule {shape.fill_rule!r} "
                          f"(expected {', '.join(FILL_RULES)})")  # fmt: skip
    rgb = np.asarray(shape.rgb, float)
    if rgb.shape != (3,) or not np.all(np.isfinite(rgb)):
        raise RenderError(f"{where}: color must be 3 finite numbers, got {shape.rgb!r}")
    for name in ("alpha", "line_width"):
        v = float(getattr(shape, name))
        if not (np.isfinite(v) and v >= 0):
            raise RenderError(f"{where}: {name} must be a finite number >= 0, got {v!r}")
    for i, poly in enumerate(shape.polygons):
        xy = np.asarray(poly, float)
        if xy.ndim != 2 or xy.shape[1:] != (2,):
            raise RenderError(f"{where}: polygon {i} has shape {xy.shape}, expected (K, 2)")
        if not np.all(np.isfinite(xy)):
            raise RenderError(f"{where}: polygon {i}: non-finite points (NaN or infinity)")
    if shape.closed is not None and len(shape.closed) != len(shape.polygons):
        raise RenderError(f"{where}: {len(shape.closed)} closed flags for "
                          f"{len(shape.polygons)} polylines")  # fmt: skip


def check_picture(picture, where="picture"):
    """Raise :class:`RenderError` for a :class:`~linework.marks.drawing.DrawingPicture` the
    back ends cannot draw (unknown medium, fill rule or sampling; malformed arrays; triangles
    naming no vertex; neither an image with texel coordinates nor vertex colours)."""
    from linework.marks.picture_meshes import SAMPLINGS

    if picture.medium not in MEDIA:
        raise RenderError(f"{where}: unknown medium {picture.medium!r} "
                          f"(expected {', '.join(MEDIA)})")  # fmt: skip
    if picture.fill_rule not in FILL_RULES:
        raise RenderError(f"{where}: unknown fill rule {picture.fill_rule!r} "
                          f"(expected {', '.join(FILL_RULES)})")  # fmt: skip
    if picture.sampling not in SAMPLINGS:
        raise RenderError(f"{where}: unknown sampling {picture.sampling!r} "
                          f"(expected {', '.join(SAMPLINGS)})")  # fmt: skip
    a = float(picture.alpha)
    if not (np.isfinite(a) and 0 <= a):
        raise RenderError(f"{where}: alpha must be a finite number >= 0, got {a!r}")
    pos = np.asarray(picture.positions, float)
    if pos.ndim != 2 or pos.shape[1:] != (2,) or not np.all(np.isfinite(pos)):
        raise RenderError(f"{where}: positions must be finite, of shape (N, 2)")
    tri = np.asarray(picture.triangles)
    if (tri.ndim != 2 or tri.shape[1:] != (3,) or not np.issubdtype(tri.dtype, np.integer)
            or (tri.size and (tri.min() < 0 or tri.max() >= len(pos)))):
        raise RenderError(f"{where}: triangles must be (T, 3) indices into the "
                          f"{len(pos)} positions")  # fmt: skip
    if picture.image is not None:
        img = np.asarray(picture.image)
        if img.ndim != 3 or img.shape[2] != 4 or img.dtype != np.uint8 or 0 in img.shape:
            raise RenderError(f"{where}: image must be (H, W, 4) uint8 RGBA pixels")
        per_vertex, name, cols = picture.tex, "tex", 2
    else:
        per_vertex, name, cols = picture.colors, "colors", 4
    v = None if per_vertex is None else np.asarray(per_vertex, float)
    if v is None or v.shape != (len(pos), cols) or not np.all(np.isfinite(v)):
        raise RenderError(f"{where}: {name} must be finite, of shape ({len(pos)}, {cols})")
    for i, poly in enumerate(picture.outline):
        xy = np.asarray(poly, float)
        if xy.ndim != 2 or xy.shape[1:] != (2,) or not np.all(np.isfinite(xy)):
            raise RenderError(f"{where}: outline polygon {i} must be finite, of shape (K, 2)")


def _draw_layers(canvas, drawing, scale, inverted, tolerance):
    """A drawing whose layers hold shapes or labels: layer by layer, its shapes (each one mark
    with its medium; pictures as meshes, ``picture_meshes.py``), its strokes
    (:func:`draw_drawing` of that layer alone), its labels."""
    from linework.marks.drawing import Drawing, DrawingLayer

    for layer in drawing.layers:  # fail before drawing anything
        for i, shape in enumerate(getattr(layer, "shapes", ())):
            check_shape(shape, f"layer {layer.name!r}, shape {i}")
    height = drawing.height * scale
    for layer in drawing.layers:
        for shape in getattr(layer, "shapes", ()):
            blend = _blend(shape.medium, inverted)
            if hasattr(shape, "triangles"):  # a DrawingPicture (picture_meshes.py)
                from linework.marks.picture_meshes import draw_picture

                draw_picture(canvas, shape, blend, scale, height, inverted)
            else:
                draw_fills(canvas, [shape], blend, scale, height, inverted)
        if layer.strokes:
            alone = DrawingLayer(layer.name, layer.strokes)
            draw_drawing(canvas, Drawing(drawing.width, drawing.height, [alone]), scale, inverted,
                         tolerance)  # fmt: skip
        _draw_labels(canvas, getattr(layer, "labels", ()), scale, height, inverted)


def _draw_labels(canvas, labels, scale, height, inverted):
    """Text labels (sans-serif), source-over."""
    if not labels:
        return
    skia = _skia()
    # a named family: skia's "default font" (Font(None)) is deprecated and warns
    face = skia.Typeface.MakeFromName("sans-serif", skia.FontStyle())
    paint = skia.Paint(AntiAlias=True)
    for t in labels:
        rgb = np.clip(np.asarray(t.rgb, float), 0, 1)
        rgb = 1.0 - rgb if inverted else rgb
        paint.setColor4f(skia.Color4f(*rgb.tolist(), 1.0))
        canvas.drawString(str(t.text), float(t.x) * scale, height - float(t.y) * scale,
                          skia.Font(face, float(t.size) * scale), paint)  # fmt: skip


def _skeletal_paths(drawing, pieces, skeletal, scale, height, tolerance, inverted):
    """The skia paths of every skeletal mark of a drawing, made together.

    Returns
    -------
    dict of int to list of (str, list of (skia.Path, MarkFill), MarkFill, float)
        Per stroke (index into ``pieces.strokes``), its parts in drawing order: the kind
        (``"fill"``: one colour; ``"mesh"``: a colour varying along the mark, drawn through a
        colour mesh under the fill's path; ``"pieces"``: the same cut into pieces of one
        colour, for vector output), the paths, the fill itself and the parts' group alpha.
    """
    ks = np.flatnonzero(skeletal)
    if len(ks) == 0:
        return {}
    strokes = [pieces.strokes[k] for k in ks]
    marks = drawing_mark_fills(strokes, tolerance / scale, [_where(drawing, k) for k in ks])
    parts = {}
    flat = []  # every MarkFill to make a path of, in order
    for k, fills in zip(ks.tolist(), marks, strict=True):
        out = parts[k] = []
        for f in fills:
            if hasattr(f, "triangles"):  # an image or gradient (skeletal_pictures.py)
                out.append(["picture", [], f, 1.0])
                continue
            if f.shade is None or inverted:
                out.append(["fill" if f.shade is None else "mesh", [f], f, 1.0])
                flat.append(f)
                continue
            cut, group_alpha = vector_pieces(f)
            out.append(["pieces", cut, f, group_alpha])
            flat.extend(cut)
    polys = [p for f in flat for p in f.polygons]
    if not polys:
        return parts
    # every polygon of every fill in one buffer, read back as one path per fill
    pts = np.concatenate(polys) * scale
    pts[:, 1] = height - pts[:, 1]
    sizes = np.array([len(p) for p in polys], np.int64)
    groups = np.r_[0, np.cumsum([len(f.polygons) for f in flat])]
    skia = _skia()
    paths = {}
    for f, path in zip(flat, paths_from_polygons(pts, sizes, groups), strict=True):
        if path is not None:
            if f.fill_rule == "evenodd":
                path.setFillType(skia.PathFillType.kEvenOdd)
            paths[id(f)] = path
    for out in parts.values():
        for part in out:
            part[1] = [(paths[id(f)], f) for f in part[1] if id(f) in paths]
    return parts


def _draw_skeletal(canvas, parts, blend, inverted, scale, height, tolerance):
    """A stroke with a skeletal mark: its deformed picture's fills (``skeletal_marks.py``).

    A picture of several parts (fills, pieces of colour, a colour mesh) is drawn in one layer
    composited with the medium's blend, so that its parts cover each other as in the picture
    and the medium acts on the whole mark.
    """
    parts = [p for p in parts if p[1] or p[0] == "picture"]
    if not parts:
        return
    skia = _skia()
    grouped = len(parts) > 1 or parts[0][0] != "fill"
    if grouped:
        bounds = skia.Rect.MakeEmpty()
        for kind, paths, fill, _ in parts:
            if kind == "picture":
                bounds.join(_picture_bounds(fill, scale, height))
            for p, _ in paths:
                bounds.join(p.computeTightBounds())
        bounds = bounds.makeOutset(2, 2)
        canvas.saveLayer(bounds, skia.Paint(BlendMode=blend))
    paint = skia.Paint(AntiAlias=True, BlendMode=skia.BlendMode.kSrcOver if grouped else blend)
    for kind, paths, fill, group_alpha in parts:
        if kind == "picture":  # a deformed image or gradient: its mesh, as in documents
            from linework.marks.picture_meshes import draw_picture

            draw_picture(canvas, fill, skia.BlendMode.kSrcOver, scale, height, inverted)
            continue
        if kind == "mesh":
            _draw_shaded(canvas, paths[0][0], fill.shade, inverted, scale, height, tolerance)
            continue
        if group_alpha < 1:
            canvas.saveLayer(bounds, skia.Paint(Alphaf=group_alpha))
        for path, f in paths:
            r, g, b = (1.0 - f.rgb if inverted else f.rgb).tolist()
            paint.setColor4f(skia.Color4f(r, g, b, float(f.alpha)))
            canvas.drawPath(path, paint)
        if group_alpha < 1:
            canvas.restore()
    if grouped:
        canvas.restore()


def _picture_bounds(picture, scale, height):
    """The skia rectangle of a DrawingPicture's outline on the canvas (y flipped)."""
    skia = _skia()
    xy = np.vstack([np.asarray(p, float).reshape(-1, 2) for p in picture.outline]) * scale
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    return skia.Rect.MakeLTRB(float(lo[0]), float(height - hi[1]), float(hi[0]),
                              float(height - lo[1]))  # fmt: skip


def draw_fills(canvas, fills, blend, scale, height, inverted):
    """Draw filled shapes (or constant-width lines) as one mark blended with ``blend``.

    Several fills are drawn in one layer composited with ``blend``, so that they cover each
    other as a picture's parts do and the medium acts on the whole mark.

    Parameters
    ----------
    canvas : skia.Canvas
    fills : sequence of MarkFill or DrawingShape
        Anything with ``polygons`` (Freestyle coordinates, y up), ``rgb``, ``alpha`` and
        ``fill_rule``; a ``line_width > 0`` (DrawingShape) draws lines of that width along the
        polylines instead, closed where ``closed`` says (all of them when it is None).
    blend : skia.BlendMode
    scale : float
        Output pixels per drawing pixel.
    height : float
        Output height: y is flipped to skia's y down.
    inverted : bool
        Whether the canvas holds the inverted picture (colours are drawn as ``1 - rgb``).
    """
    skia = _skia()
    if not fills:
        return
    paths = []
    for f in fills:
        path = skia.Path()
        line = getattr(f, "line_width", 0.0) > 0
        closed = getattr(f, "closed", None)
        for i, poly in enumerate(f.polygons):
            xy = np.asarray(poly, float) * scale
            if len(xy):
                shut = True if not line or closed is None else bool(closed[i])
                path.addPoly([skia.Point(x, height - y) for x, y in xy.tolist()], shut)
        if f.fill_rule == "evenodd":
            path.setFillType(skia.PathFillType.kEvenOdd)
        paths.append(path)
    grouped = len(fills) > 1
    if grouped:
        bounds = paths[0].computeTightBounds()
        for p in paths[1:]:
            bounds.join(p.computeTightBounds())
        width = max((getattr(f, "line_width", 0.0) for f in fills), default=0.0) * scale
        canvas.saveLayer(bounds.makeOutset(2 + 2 * width, 2 + 2 * width),
                         skia.Paint(BlendMode=blend))  # fmt: skip
    paint = skia.Paint(AntiAlias=True, BlendMode=skia.BlendMode.kSrcOver if grouped else blend)
    for f, path in zip(fills, paths, strict=True):
        rgb = 1.0 - np.asarray(f.rgb, float) if inverted else f.rgb
        paint.setColor4f(skia.Color4f(*np.asarray(rgb, float).tolist(), float(f.alpha)))
        width = getattr(f, "line_width", 0.0)
        paint.setStyle(skia.Paint.kStroke_Style if width > 0 else skia.Paint.kFill_Style)
        paint.setStrokeWidth(float(width) * scale)
        canvas.drawPath(path, paint)
    if grouped:
        canvas.restore()


def _draw_shaded(canvas, path, shade, inverted, scale, height, tolerance):
    """A fill whose colour varies along its mark: a colour mesh along the run, masked by the
    fill's antialiased path (as :func:`_draw_layered` draws a plain stroke of varying colour)."""
    skia = _skia()
    canvas.saveLayer(path.computeTightBounds().makeOutset(2, 2), None)
    half = np.repeat(shade.reach[:, None] * scale, 2, axis=1)
    pos, _uv, src, tri = stroke_mesh(shade.points * scale, half, "square", tolerance,
                                     inflate=1.0)  # fmt: skip
    if len(tri):
        c = shade.rgb[src]
        if inverted:
            c = 1.0 - c
        argb = np.round(np.column_stack([shade.alpha[src], c]) * 255).astype(np.uint32)
        colors = (argb[:, 0] << 24) | (argb[:, 1] << 16) | (argb[:, 2] << 8) | argb[:, 3]
        verts = skia.Vertices(
            skia.Vertices.kTriangles_VertexMode,
            [skia.Point(x, height - y) for x, y in pos.tolist()], None, colors.tolist(),
            tri.reshape(-1).tolist(),
        )  # fmt: skip
        mesh_paint = skia.Paint(Color=skia.ColorWHITE, BlendMode=skia.BlendMode.kSrc)
        canvas.drawVertices(verts, mesh_paint, skia.BlendMode.kModulate)
    canvas.drawPath(path, skia.Paint(AntiAlias=True, BlendMode=skia.BlendMode.kDstIn))
    canvas.restore()


def _draw_pieces(canvas, stroke, path, blend, scale, height, tolerance):
    """A stroke of varying colour, or with a texture, as vector pieces of one colour each, in
    one blended group; a texture multiplies the group as a soft mask."""
    from linework.marks.svg import colour_pieces

    skia = _skia()
    cap = getattr(stroke, "cap", "butt")
    canvas.saveLayer(path.getBounds().makeOutset(2, 2), skia.Paint(BlendMode=blend))
    paint = skia.Paint(AntiAlias=True)
    for lo, hi, rgb, alpha, first, last in colour_pieces(stroke):
        pts = np.asarray(stroke.points[lo:hi], float) * scale
        th = np.maximum(np.asarray(stroke.thickness[lo:hi], float), 0) * scale
        poly, _ = outlines(pts, th, [0, hi - lo], cap if first else "butt", tolerance,
                           cap if last else "round")  # fmt: skip
        if len(poly) < 3:
            continue
        piece = skia.Path()
        piece.addPoly([skia.Point(x, height - y) for x, y in poly.tolist()], True)
        paint.setColor4f(skia.Color4f(*np.asarray(rgb, float).tolist(), float(alpha)))
        canvas.drawPath(piece, paint)
    if stroke.texture:  # the texture as a soft mask over the pieces (texture_masks.py)
        from linework.marks.texture_masks import draw_mask, texture_mask

        mask = texture_mask(stroke, height, scale, tolerance=tolerance)
        if mask is not None:
            draw_mask(canvas, mask)
    canvas.restore()


def _draw_layered(canvas, pieces, a, b, path, blend, inverted, height, tolerance, alpha):
    """A stroke with varying colour or alpha, or a texture: mesh in a layer, masked."""
    skia = _skia()
    stroke = pieces.strokes[pieces.owner[a]]
    cap = getattr(stroke, "cap", "butt")
    bounds = path.getBounds().makeOutset(2, 2)
    canvas.saveLayer(bounds, skia.Paint(BlendMode=blend))
    image = _texture_image(stroke.texture) if stroke.texture else None
    mesh_paint = _mesh_paint(image)
    offs = pieces.offsets
    for k in range(a, b):
        lo, hi = offs[k], offs[k + 1]
        c = pieces.color[lo:hi]
        if inverted:
            c = 1.0 - c
        al = alpha[lo - offs[a] : hi - offs[a]]
        verts = stroke_vertices(pieces.points[lo:hi], pieces.thickness[lo:hi], c, al, cap,
                                image, height, tolerance)  # fmt: skip
        if verts is not None:
            canvas.drawVertices(verts, mesh_paint, skia.BlendMode.kModulate)
    canvas.drawPath(path, skia.Paint(AntiAlias=True, BlendMode=skia.BlendMode.kDstIn))
    canvas.restore()


def _mesh_paint(image):
    """The paint of :func:`stroke_vertices` meshes: replaces, with the texture as shader.

    White: with no shader, ``kModulate`` then keeps the vertex colours as they are.
    """
    skia = _skia()
    if image is None:
        return skia.Paint(Color=skia.ColorWHITE, BlendMode=skia.BlendMode.kSrc)
    shader = image.makeShader(skia.TileMode.kRepeat, skia.TileMode.kClamp,
                              skia.SamplingOptions(skia.FilterMode.kLinear))  # fmt: skip
    # the shader given to the constructor: Paint.setShader costs about 7 ms a call (skia-python
    # 144, measured), 150 times more than this
    return skia.Paint(Color=skia.ColorWHITE, BlendMode=skia.BlendMode.kSrc, Shader=shader)


def stroke_vertices(points, thickness, color, alpha, cap, image, height, tolerance):
    """The skia mesh of one visible run: vertex colours and the texture laid along it.

    The texture's rows run across the stroke (``v``), its columns along it (``u``, the arc
    length), one texture height per mean width of the run, so that the texture keeps its
    aspect ratio; it repeats along the stroke and is clamped across. Draw it with
    :func:`_mesh_paint` and ``kModulate`` (the texture's alpha times the vertex alpha).

    Parameters
    ----------
    points, thickness : ndarray of shape (N, 2)
        Output pixels, y up.
    color : ndarray of shape (N, 3)
        As it is to be drawn (already inverted for the inverted picture).
    alpha : ndarray of shape (N,)
    cap : str
    image : skia.Image or None
        The texture (:func:`_texture_image`).
    height : float
        Output height: y is flipped to skia's y down.
    tolerance : float

    Returns
    -------
    skia.Vertices or None
        None when the run covers nothing.
    """
    skia = _skia()
    t = np.asarray(thickness, float)
    pos, uv, src, tri = stroke_mesh(points, t, cap, tolerance, inflate=1.0)
    if len(tri) == 0:
        return None
    c = np.asarray(color, float)[src]
    al = np.asarray(alpha, float)[src]
    argb = np.round(np.column_stack([al, c]) * 255).astype(np.uint32)
    colors = (argb[:, 0] << 24) | (argb[:, 1] << 16) | (argb[:, 2] << 8) | argb[:, 3]
    positions = [skia.Point(x, height - y) for x, y in pos.tolist()]
    texs = None
    if image is not None:
        th_img = image.height()
        w_mean = max(float(np.mean(t.sum(axis=1))), 1e-6)
        tex = np.column_stack([uv[:, 0] * th_img / w_mean, uv[:, 1] * th_img])
        texs = [skia.Point(x, y) for x, y in tex.tolist()]
    return skia.Vertices(
        skia.Vertices.kTriangles_VertexMode, positions, texs, colors.tolist(),
        tri.reshape(-1).tolist(),
    )  # fmt: skip


def _paper_image(paper):
    from linework.marks.textures import load_paper

    skia = _skia()
    grey = load_paper(paper) if isinstance(paper, str) else np.asarray(paper, np.float32)
    g8 = np.round(np.clip(grey, 0, 1) * 255).astype(np.uint8)
    rgba = np.empty(g8.shape + (4,), np.uint8)
    rgba[..., :3] = g8[..., None]
    rgba[..., 3] = 255
    return skia.Image.fromarray(rgba, skia.ColorType.kRGBA_8888_ColorType)


def render_surface(drawing, scale=1.0, paper=None):
    """Render a drawing on a new skia raster surface.

    Parameters
    ----------
    drawing : Drawing
    scale : float
        Output pixels per drawing pixel.
    paper : str, ndarray of shape (H, W) or None
        A paper texture (built-in name or image file, or grey levels), multiplied over the
        finished picture, tiled.

    Returns
    -------
    skia.Surface
        ``round(width * scale)`` by ``round(height * scale)`` pixels.
    """
    skia = _skia()
    if not scale > 0 or not np.isfinite(scale):
        raise RenderError(f"scale must be a positive number, not {scale}")
    w = max(1, round(drawing.width * scale))
    h = max(1, round(drawing.height * scale))
    image = _paper_image(paper) if paper is not None else None  # fail before drawing
    surface = skia.Surface(w, h)
    canvas = surface.getCanvas()
    canvas.clear(skia.ColorBLACK)  # the inverted blank page
    draw_drawing(canvas, drawing, scale, inverted=True)
    canvas.drawPaint(skia.Paint(Color=skia.ColorWHITE, BlendMode=skia.BlendMode.kDifference))
    if image is not None:
        shader = image.makeShader(skia.TileMode.kRepeat, skia.TileMode.kRepeat,
                                  skia.SamplingOptions(skia.FilterMode.kLinear))  # fmt: skip
        canvas.drawPaint(skia.Paint(Shader=shader, BlendMode=skia.BlendMode.kMultiply))
    return surface


def render_pixels(drawing, scale=1.0, paper=None):
    """Render a drawing to pixels.

    Parameters
    ----------
    drawing : Drawing
    scale : float
    paper : str, ndarray or None
        See :func:`render_surface`.

    Returns
    -------
    ndarray of shape (H, W, 4), uint8
        RGBA, row 0 at the top; opaque.
    """
    skia = _skia()
    image = render_surface(drawing, scale, paper).makeImageSnapshot()
    return image.toarray(colorType=skia.ColorType.kRGBA_8888_ColorType)


def render_png(drawing, scale=1.0, paper=None, compress_level=1):
    """Render a drawing to PNG bytes (8-bit RGB; a fast zlib level by default).

    Parameters
    ----------
    drawing : Drawing
    scale : float
    paper : str, ndarray or None
        See :func:`render_surface`.
    compress_level : int
        zlib level, 0-9.

    Returns
    -------
    bytes
    """
    rgb = render_pixels(drawing, scale, paper)[..., :3]
    return encode_png(rgb, compress_level)


def encode_png(rgb, compress_level=1):
    """PNG bytes of an RGB image, every row with PNG filter 0 (none), deflated by zlib.

    Why not Pillow: it chooses a filter per row, which doubles the time, and on line drawings
    (long runs of white) the unfiltered rows compress as well or better (measured on a view map
    drawing at 2000x1500: 90 KB in 0.035 s here, 96 KB in 0.12 s with Pillow at level 1).

    Parameters
    ----------
    rgb : ndarray of shape (H, W, 3), uint8
    compress_level : int

    Returns
    -------
    bytes
    """
    import zlib

    h, w, _ = rgb.shape
    raw = np.empty((h, 3 * w + 1), np.uint8)
    raw[:, 0] = 0  # filter type of each row
    raw[:, 1:] = rgb.reshape(h, 3 * w)

    def chunk(kind, body):
        crc = zlib.crc32(kind + body) & 0xFFFFFFFF
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", crc)

    header = struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)  # 8-bit RGB, no interlace
    data = zlib.compress(raw.tobytes(), compress_level)
    return (
        b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", data) + chunk(b"IEND", b"")
    )
