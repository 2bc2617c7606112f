"""Drawing a :class:`~linework.marks.drawing.DrawingPicture`: a raster image or a colour
gradient deformed along a stroke, as a triangle mesh clipped by its outline.

A picture comes in Freestyle coordinates (y up); :func:`to_device` puts it in a back end's
output units (y down, scaled), and everything below works there.

**Raster (PNG).** The mesh is drawn with ``Canvas.drawVertices``, clipped by the outline with
an anti-aliased clip (skia does not anti-alias the triangles themselves; the mesh reaches a
little past the outline for that clip to have something under its edge pixels). The picture is
one layer composited with its medium's blend and its alpha; on the raster renderer's inverted
page (``raster.py``) that layer inverts its colours (a colour matrix), as every other mark
is drawn as ``1 - c``.

* An image is a texture: each vertex has its texel coordinates, and an image shader samples
  the texture (``SamplingOptions``, bilinear). skia's raster ``drawVertices`` chooses no
  mipmap level (measured: ``MipmapMode.kLinear`` and ``kNone`` give the same, aliased, result
  on a 14× shrink; ``drawImageRect`` does choose one), so the mipmapping is done here: a
  pyramid of 2×2 box-filtered levels (premultiplied), and per triangle the level of detail
  ``λ = log2 ρ`` with ``ρ`` the larger of the texel footprints of a device pixel step in x and
  in y (the triangle's affine texel-from-device map), averaged at each vertex. Each vertex
  gives levels ``⌊λ⌋`` and ``⌊λ⌋ + 1`` the weights ``1 − f`` and ``f`` (``f = λ − ⌊λ⌋``); the
  mesh is drawn once per level, the weights riding on vertex colours that modulate the level's
  shader, added up in a layer (``BlendMode.kPlus``). The weights sum to one at every vertex,
  hence at every pixel: trilinear filtering. Sampling ``"linear"`` and ``"nearest"`` use the
  full-size image alone.
* A gradient has per-vertex colours, interpolated across each triangle.

**SVG and PDF.** Neither can take skia's vertices (skia's PDF back end draws nothing for
``drawVertices``, measured), so the mesh is rendered into a raster tile over the outline's
bounding box, at a density that keeps the image's detail (its texels per output unit at the
90th percentile of the triangles, clamped to 2–8 pixels per unit; 3 for gradients), and the
tile is drawn clipped by the *vector* outline: in SVG an ``<image>`` with a data: URI (PNG)
and a ``clipPath``, in PDF an image under a clip path. The outline stays sharp at any zoom;
the inside is a raster of that density.
"""

from __future__ import annotations

import base64
import math
import weakref
from dataclasses import dataclass

import numpy as np

SAMPLINGS = ("mipmap", "linear", "nearest")
_MAX_TILE_PIXELS = 4_000_000
_PYRAMIDS = {}  # id(pixels) -> (weak reference to the pixels, skia images of the levels)


@dataclass
class DevicePicture:
    """A picture in output units (y down): what the drawing functions take.

    Attributes
    ----------
    outline : list of ndarray of shape (K, 2)
        Closed polygons; together one shape (holes by ``fill_rule``).
    positions : ndarray of shape (N, 2)
    triangles : ndarray of shape (T, 3), int
    tex : ndarray of shape (N, 2) or None
        Texel coordinates in the full-size image (x right, y down).
    colors : ndarray of shape (N, 4) or None
        Straight RGBA in [0, 1].
    pixels : ndarray of shape (H, W, 4), uint8, or None
        Straight RGBA.
    sampling : str
    fill_rule : str
    """

    outline: list
    positions: np.ndarray
    triangles: np.ndarray
    tex: np.ndarray | None = None
    colors: np.ndarray | None = None
    pixels: np.ndarray | None = None
    sampling: str = "mipmap"
    fill_rule: str = "nonzero"


def to_device(picture, scale, height):
    """A :class:`DevicePicture` of a DrawingPicture: ``(x, y) -> (x s, height - y s)``."""

    def dev(xy):
        out = np.asarray(xy, float).reshape(-1, 2) * scale
        out[:, 1] = height - out[:, 1]
        return out

    return DevicePicture([dev(p) for p in picture.outline], dev(picture.positions),
                         np.asarray(picture.triangles, np.int64).reshape(-1, 3),
                         None if picture.tex is None else np.asarray(picture.tex, float),
                         None if picture.colors is None else np.asarray(picture.colors, float),
                         picture.image, picture.sampling, picture.fill_rule)


def mip_pyramid(pixels):
    """Mipmap levels of straight RGBA uint8 pixels: premultiplied, 2×2 box filtered.

    Parameters
    ----------
    pixels : ndarray of shape (H, W, 4), uint8

    Returns
    -------
    list of ndarray of shape (H_k, W_k, 4), uint8
        Level k is ``ceil(H / 2^k) × ceil(W / 2^k)`` (an odd edge is repeated before
        halving), down to 1×1; premultiplied alpha.
    """
    a = pixels.astype(np.float32)
    a[..., :3] *= a[..., 3:4] / 255.0
    levels = [np.clip(np.rint(a), 0, 255).astype(np.uint8)]
    while a.shape[0] > 1 or a.shape[1] > 1:
        if a.shape[0] % 2:
            a = np.concatenate([a, a[-1:]], axis=0)
        if a.shape[1] % 2:
            a = np.concatenate([a, a[:, -1:]], axis=1)
        h, w = a.shape[0] // 2, a.shape[1] // 2
        a = a.reshape(h, 2, w, 2, 4).mean(axis=(1, 3))
        levels.append(np.clip(np.rint(a), 0, 255).astype(np.uint8))
    return levels


def _skia_levels(pixels):
    """skia images of the pyramid of ``pixels``, built once per pixel array.

    Many strokes of a page share one definition's image array; the cache holds it weakly, so
    that the pyramid goes when the image does.
    """
    import skia

    key = id(pixels)
    got = _PYRAMIDS.get(key)
    if got is not None and got[0]() is pixels:
        return got[1]
    levels = [skia.Image.fromarray(np.ascontiguousarray(lv),
                                   colorType=skia.ColorType.kRGBA_8888_ColorType,
                                   alphaType=skia.AlphaType.kPremul_AlphaType)
              for lv in mip_pyramid(pixels)]
    ref = weakref.ref(pixels, lambda _r, k=key: _PYRAMIDS.pop(k, None))
    _PYRAMIDS[key] = (ref, levels)
    return levels


def _points(a):
    import skia

    return [skia.Point(x, y) for x, y in np.asarray(a, float).tolist()]


def outline_path(pic):
    """The skia path of a DevicePicture's outline (closed polygons, its fill rule)."""
    import skia

    path = skia.Path()
    for pl in pic.outline:
        if len(pl):
            path.addPoly(_points(pl), True)
    path.setFillType(skia.PathFillType.kEvenOdd if pic.fill_rule == "evenodd"
                     else skia.PathFillType.kWinding)
    return path


def _device(canvas, xy):
    """Points in the canvas's device pixels (its matrix is affine here)."""
    m = canvas.getTotalMatrix()
    a = np.array([[m.getScaleX(), m.getSkewX(), m.getTranslateX()],
                  [m.getSkewY(), m.getScaleY(), m.getTranslateY()]])
    return xy @ a[:, :2].T + a[:, 2]


def level_of_detail(device_xy, tex, triangles):
    """λ = log2 of the texels a device pixel spans, per triangle (0 where undefined).

    Parameters
    ----------
    device_xy, tex : ndarray of shape (N, 2)
    triangles : ndarray of shape (T, 3)

    Returns
    -------
    ndarray of shape (T,)
    """
    p = device_xy[triangles]
    t = tex[triangles]
    e1, e2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    f1, f2 = t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]
    det = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
    ok = np.abs(det) > 1e-12
    safe = np.where(ok, det, 1.0)
    # the texel-from-device Jacobian's columns: d tex / d x and d tex / d y
    dx = (f1 * e2[:, 1:2] - f2 * e1[:, 1:2]) / safe[:, None]
    dy = (f2 * e1[:, 0:1] - f1 * e2[:, 0:1]) / safe[:, None]
    rho = np.maximum(np.linalg.norm(dx, axis=1), np.linalg.norm(dy, axis=1))
    with np.errstate(divide="ignore"):
        lam = np.log2(np.where(ok & (rho > 0), rho, 1.0))
    return np.where(ok, lam, 0.0)


def _bounds(xy):
    import skia

    lo, hi = xy.min(axis=0), xy.max(axis=0)
    return skia.Rect.MakeLTRB(float(lo[0]) - 1, float(lo[1]) - 1, float(hi[0]) + 1,
                              float(hi[1]) + 1)


def _chunks(triangles):
    """The mesh in pieces skia can index (its indices are 16 bits).

    Yields
    ------
    (ndarray of shape (K,), ndarray of shape (T_c, 3))
        The piece's vertex ids (K <= 65535) and its triangles in them.
    """
    step = 65535 // 3  # even if no two triangles of a piece shared a vertex
    for start in range(0, len(triangles), step):
        ids, local = np.unique(triangles[start:start + step].ravel(), return_inverse=True)
        yield ids, local.reshape(-1, 3)


def _vertices(positions, triangles, tex=None, colors=None):
    """skia.Vertices for the mesh, one per piece of :func:`_chunks`."""
    import skia

    for ids, local in _chunks(triangles):
        yield skia.Vertices.MakeCopy(
            skia.Vertices.kTriangles_VertexMode, _points(positions[ids]),
            None if tex is None else _points(tex[ids]),
            None if colors is None else colors[ids].tolist(), local.ravel().tolist())


def vertex_levels(device_xy, tex, triangles, n_levels):
    """Per-vertex mipmap weights: ``(levels, weights)`` where ``weights[k]`` (8 bits) is level
    ``levels[k]``'s share at every vertex, the shares of a vertex summing to 255.

    The level of detail of a vertex is the mean of its triangles' (:func:`level_of_detail`);
    its weights are the tent functions ``1 − |λ − k|`` of the two levels around it. Weights
    interpolated linearly across a triangle still sum to one at every pixel: trilinear
    filtering that varies smoothly over the mesh.
    """
    n = len(device_xy)
    lam_t = np.clip(level_of_detail(device_xy, tex, triangles), 0.0, n_levels - 1.0)
    count = np.bincount(triangles.ravel(), minlength=n)
    total = np.bincount(triangles.ravel(), weights=np.repeat(lam_t, 3), minlength=n)
    lam = np.divide(total, count, out=np.zeros(n), where=count > 0)
    lo = np.floor(lam).astype(int)
    q = np.rint(255.0 * (lam - lo)).astype(np.int64)
    levels = np.unique(np.concatenate([lo, np.minimum(lo + 1, n_levels - 1)]))
    weights = [np.where(lo == k, 255 - q, 0) + np.where((lo + 1 == k) & (k < n_levels), q, 0)
               for k in levels]
    return levels, weights


def _draw_image_mesh(canvas, pic):
    import skia

    levels = _skia_levels(pic.pixels)
    tri = pic.triangles
    if pic.sampling == "mipmap":
        passes = zip(*vertex_levels(_device(canvas, pic.positions), pic.tex, tri, len(levels)),
                     strict=True)
        filt = skia.FilterMode.kLinear
    else:
        passes = [(0, np.full(len(pic.positions), 255, np.int64))]
        filt = skia.FilterMode.kNearest if pic.sampling == "nearest" else skia.FilterMode.kLinear
    options = skia.SamplingOptions(filt, skia.MipmapMode.kNone)
    canvas.saveLayer(_bounds(pic.positions), None)  # the passes add up here, from nothing
    for k, weight in passes:
        k = int(k)
        used = np.any(weight[tri] > 0, axis=1)
        if not np.any(used):
            continue
        # white at the weight's alpha: premultiplied it scales the texel by the weight
        colors = (weight << 24) | 0xFFFFFF
        shader = levels[k].makeShader(skia.TileMode.kClamp, skia.TileMode.kClamp, options)
        paint = skia.Paint(Shader=shader, BlendMode=skia.BlendMode.kPlus)
        for verts in _vertices(pic.positions, tri[used], pic.tex / 2.0**k, colors):
            canvas.drawVertices(verts, paint, skia.BlendMode.kModulate)
    canvas.restore()


def _argb(rgba):
    c = np.clip(np.rint(np.asarray(rgba) * 255.0), 0, 255).astype(np.int64)
    return (c[:, 3] << 24) | (c[:, 0] << 16) | (c[:, 1] << 8) | c[:, 2]


def _draw_colour_mesh(canvas, pic):
    import skia

    for verts in _vertices(pic.positions, pic.triangles, colors=_argb(pic.colors)):
        # kDst: the vertex colours alone (the paint's colour would be the other operand)
        canvas.drawVertices(verts, skia.Paint(), skia.BlendMode.kDst)


def draw_mesh(canvas, pic, clip=True):
    """Draw a DevicePicture's mesh on a raster canvas, source-over, at full opacity.

    Parameters
    ----------
    canvas : skia.Canvas
        A raster canvas (its matrix may scale and translate).
    pic : DevicePicture
    clip : bool
        Clip by the outline (anti-aliased); off when the caller clips (tiles).
    """
    import skia

    if len(pic.triangles) == 0:
        return
    canvas.save()
    if clip:
        canvas.clipPath(outline_path(pic), skia.ClipOp.kIntersect, True)
    if pic.pixels is not None:
        _draw_image_mesh(canvas, pic)
    else:
        _draw_colour_mesh(canvas, pic)
    canvas.restore()


def _inverting_filter():
    """A colour filter ``rgb -> 1 - rgb`` (alpha kept): the raster renderer's inverted page."""
    import skia

    return skia.ColorFilters.Matrix([-1, 0, 0, 0, 1,
                                     0, -1, 0, 0, 1,
                                     0, 0, -1, 0, 1,
                                     0, 0, 0, 1, 0])  # fmt: skip


def draw_picture(canvas, picture, blend, scale, height, inverted):
    """Draw a DrawingPicture on a skia canvas, as one mark blended with ``blend``.

    Parameters
    ----------
    canvas : skia.Canvas
    picture : DrawingPicture
    blend : skia.BlendMode
        The medium's.
    scale : float
        Output units per drawing pixel.
    height : float
        Output height: y is flipped to skia's y down.
    inverted : bool
        True: a raster canvas holding the inverted picture (``raster.py``): the mesh is drawn
        with its colours inverted. False: a vector canvas (PDF): a raster tile under the
        vector outline.
    """
    import skia

    pic = to_device(picture, scale, height)
    if len(pic.triangles) == 0 or not any(len(p) for p in pic.outline):
        return
    paint = skia.Paint(BlendMode=blend, Alphaf=float(picture.alpha))
    if not inverted:
        got = raster_tile(pic)
        if got is None:
            return
        tile, (x0, y0, x1, y1) = got
        canvas.save()
        canvas.clipPath(outline_path(pic), skia.ClipOp.kIntersect, True)
        canvas.drawImageRect(tile, skia.Rect.MakeLTRB(x0, y0, x1, y1),
                             skia.SamplingOptions(skia.FilterMode.kLinear, skia.MipmapMode.kNone),
                             paint)  # fmt: skip
        canvas.restore()
        return
    paint.setColorFilter(_inverting_filter())
    canvas.saveLayer(_bounds(np.vstack([p for p in pic.outline if len(p)])), paint)
    draw_mesh(canvas, pic)
    canvas.restore()


def tile_density(pic):
    """Pixels per output unit for a raster tile of a DevicePicture (see the module notes)."""
    if pic.pixels is None:
        return 3.0
    if len(pic.triangles) == 0:
        return 2.0
    lam = level_of_detail(pic.positions, pic.tex, pic.triangles)
    return float(np.clip(2.0 ** np.percentile(lam, 90), 2.0, 8.0))


def raster_tile(pic, density=None):
    """The mesh rendered into a tile over the outline's bounding box.

    Parameters
    ----------
    pic : DevicePicture
    density : float, optional
        Pixels per output unit (default :func:`tile_density`).

    Returns
    -------
    (skia.Image, (x0, y0, x1, y1)) or None
        The tile (premultiplied RGBA, transparent outside the mesh) and the rectangle it
        covers in output units; None for an empty outline.
    """
    import skia

    pts = [pl for pl in pic.outline if len(pl)]
    if not pts:
        return None
    xy = np.vstack(pts)
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    density = tile_density(pic) if density is None else float(density)
    size = (hi - lo) * density + 2.0
    if size[0] * size[1] > _MAX_TILE_PIXELS:
        density *= math.sqrt(_MAX_TILE_PIXELS / (size[0] * size[1]))
    # whole pixels, one beyond the outline on every side
    x0, y0 = (np.floor(lo * density) - 1) / density
    w = int(np.ceil(hi[0] * density) + 1 - np.floor(lo[0] * density) + 1)
    h = int(np.ceil(hi[1] * density) + 1 - np.floor(lo[1] * density) + 1)
    w, h = max(w, 1), max(h, 1)
    surface = skia.Surface.MakeRaster(skia.ImageInfo.MakeN32Premul(w, h))
    canvas = surface.getCanvas()
    canvas.clear(skia.ColorTRANSPARENT)
    canvas.scale(density, density)
    canvas.translate(-float(x0), -float(y0))
    draw_mesh(canvas, pic, clip=False)
    return surface.makeImageSnapshot(), (float(x0), float(y0), float(x0) + w / density,
                                         float(y0) + h / density)


def picture_svg(picture, ident, height, blend_attr=""):
    """SVG lines of a DrawingPicture: a clip path of its outline and the tile inside it.

    Parameters
    ----------
    picture : DrawingPicture
    ident : str
        Unique within the document (the clip path's id).
    height : float
        The page height: y is flipped to SVG's y down.
    blend_attr : str
        The medium's ``style`` attribute (``svg._blend_attr``), or empty.

    Returns
    -------
    list of str
    """
    import skia

    pic = to_device(picture, 1.0, height)
    if len(pic.triangles) == 0:
        return []
    got = raster_tile(pic)
    if got is None:
        return []
    tile, (x0, y0, x1, y1) = got
    d = "".join("M" + " ".join(f"{x:.2f},{y:.2f}" for x, y in p.tolist()) + "Z"
                for p in pic.outline if len(p))
    png = bytes(tile.encodeToData(skia.EncodedImageFormat.kPNG, 100))
    op = "" if picture.alpha >= 1 else f' opacity="{picture.alpha:.4g}"'
    return [
        f'<clipPath id="{ident}"><path d="{d}" clip-rule="{pic.fill_rule}"/></clipPath>',
        f'<image x="{x0:.6g}" y="{y0:.6g}" width="{x1 - x0:.6g}" height="{y1 - y0:.6g}" '
        f'preserveAspectRatio="none" clip-path="url(#{ident})"{op}{blend_attr} '
        f'xlink:href="data:image/png;base64,{base64.b64encode(png).decode("ascii")}"/>',
    ]


def encode_rgba_png(rgba):
    """PNG bytes of straight RGBA uint8 pixels (lossless), for JSON and data URIs."""
    import io

    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(rgba, dtype=np.uint8), "RGBA").save(buf, "PNG")
    return buf.getvalue()


def decode_rgba_png(data, where="picture"):
    """Straight RGBA uint8 pixels of PNG bytes, shape (H, W, 4); RenderError if unreadable."""
    import io

    from PIL import Image

    from linework.errors import RenderError

    try:
        with Image.open(io.BytesIO(data)) as im:
            return np.ascontiguousarray(np.asarray(im.convert("RGBA")), dtype=np.uint8)
    except (OSError, ValueError, SyntaxError, EOFError) as exc:
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise RenderError(f"{where}: cannot read its image: {first}") from None


__all__ = ["SAMPLINGS", "DevicePicture", "decode_rgba_png", "draw_mesh", "draw_picture",
           "encode_rgba_png", "level_of_detail", "mip_pyramid", "outline_path", "picture_svg",
           "raster_tile", "tile_density", "to_device", "vertex_levels"]
