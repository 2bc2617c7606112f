"""Stroke textures for the vector back ends: a stroke's texture as an alpha image, a soft mask.

SVG and PDF keep a textured stroke as it is without its texture (its outline, a vector path,
in its colour or its pieces of one colour each, with its alpha) and add the texture as a soft
mask over it: an image of the texture's alpha laid along the stroke, cropped to the stroke's
bounds. The image is drawn by the raster renderer's own mesh (``raster.stroke_vertices``: ``u``
along the arc length, ``v`` across, one texture height per mean width), so that the three
formats show the same texture at the same place; only the antialiased edge differs (vector in
SVG and PDF, where the outline path cuts the mask).

In SVG the mask is a ``<mask>`` holding an ``<image>`` (white, alpha = the texture: a luminance
mask and an alpha mask then agree, whatever colour space a viewer computes luminance in); in PDF
it is the image drawn with ``kDstIn`` in the stroke's layer, which skia's PDF back end writes as
a soft mask (``/SMask``). Meshes themselves are not an option in PDF: skia's PDF back end drops
``drawVertices``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from linework.marks.outline import outlines, visible_runs

RESOLUTION = 2.0  # mask pixels per PDF point (144 per inch); SVG: see svg.py
MAX_PIXELS = 8_000_000  # a bigger mask is made at a lower resolution (memory, file size)


@dataclass
class TextureMask:
    """The alpha of a stroke's texture over the stroke's bounds.

    Attributes
    ----------
    alpha : ndarray of shape (H, W), uint8
        Row 0 at the top.
    x, y : float
        Top-left corner in output coordinates (y down).
    pixel : float
        Output units per mask pixel.
    """

    alpha: np.ndarray
    x: float
    y: float
    pixel: float

    @property
    def width(self):
        """Width in output units."""
        return self.alpha.shape[1] * self.pixel

    @property
    def height(self):
        """Height in output units."""
        return self.alpha.shape[0] * self.pixel


def texture_mask(stroke, height, scale=1.0, resolution=RESOLUTION, tolerance=0.1):
    """The texture of a stroke as an alpha image over its bounds (see the module's docstring).

    Parameters
    ----------
    stroke : DrawingStroke
        With a ``texture`` (a built-in name or an image file).
    height : float
        Output height (output units): y is flipped to y down.
    scale : float
        Output units per drawing pixel.
    resolution : float
        Mask pixels per output unit (lowered for a mask of more than ``MAX_PIXELS``).
    tolerance : float
        Output units, for the round joins and caps.

    Returns
    -------
    TextureMask or None
        None when the stroke covers nothing.

    Raises
    ------
    RenderError
        An unknown texture or an unreadable texture file.
    """
    import skia

    from linework.marks.raster import _mesh_paint, _texture_image, stroke_vertices

    image = _texture_image(stroke.texture)
    cap = getattr(stroke, "cap", "butt")
    runs = visible_runs(np.asarray(stroke.visible, bool))
    if not runs:
        return None
    pts = [np.asarray(stroke.points[lo:hi], float) * scale for lo, hi in runs]
    th = [np.maximum(np.asarray(stroke.thickness[lo:hi], float), 0.0) * scale for lo, hi in runs]
    offsets = np.r_[0, np.cumsum([len(p) for p in pts])]
    poly, _ = outlines(np.concatenate(pts), np.concatenate(th), offsets, cap, tolerance)
    if len(poly) < 3:
        return None
    lo_xy = poly.min(axis=0) - 1.0  # the mesh reaches one output unit past the outline
    hi_xy = poly.max(axis=0) + 1.0
    span = hi_xy - lo_xy
    res = min(float(resolution), math.sqrt(MAX_PIXELS / max(float(span[0] * span[1]), 1e-12)))
    # on the grid of mask pixels (so that masks of neighbouring strokes sample alike)
    x0 = math.floor(lo_xy[0] * res) / res
    y0 = math.floor((height - hi_xy[1]) * res) / res
    w = max(1, math.ceil((hi_xy[0] - x0) * res))
    h = max(1, math.ceil((height - lo_xy[1] - y0) * res))
    surface = skia.Surface(w, h)
    canvas = surface.getCanvas()
    canvas.clear(skia.ColorTRANSPARENT)
    canvas.scale(res, res)
    canvas.translate(-x0, -y0)
    paint = _mesh_paint(image)
    for p, t in zip(pts, th, strict=True):
        white = np.ones((len(p), 3))
        verts = stroke_vertices(p, t, white, np.ones(len(p)), cap, image, height, tolerance)
        if verts is not None:
            canvas.drawVertices(verts, paint, skia.BlendMode.kModulate)
    rgba = surface.makeImageSnapshot().toarray(colorType=skia.ColorType.kRGBA_8888_ColorType)
    return TextureMask(np.ascontiguousarray(rgba[..., 3]), x0, y0, 1.0 / res)


def encode_alpha_png(alpha):
    """PNG bytes of a white image with the given alpha (8-bit grey and alpha).

    Pillow at zlib level 6 with its choice of filter per row. Measured on 200 random
    50-vertex pencil strokes' masks at 2 pixels per unit: 4.6 KB and 2.5 ms a mask; level 9
    with ``optimize`` 4.1 KB but 11.9 ms; no filter at level 9 about 20 % bigger still.

    Parameters
    ----------
    alpha : ndarray of shape (H, W), uint8

    Returns
    -------
    bytes
    """
    import io

    from PIL import Image

    a = np.asarray(alpha, np.uint8)
    la = np.stack([np.full_like(a, 255), a], axis=-1)
    out = io.BytesIO()
    Image.fromarray(la).save(out, "PNG", compress_level=6)
    return out.getvalue()


def mask_image(mask):
    """The skia image of a mask: white, premultiplied by its alpha (for ``kDstIn``)."""
    import skia

    a = mask.alpha
    rgba = np.empty(a.shape + (4,), np.uint8)
    rgba[..., :3] = a[..., None]
    rgba[..., 3] = a
    return skia.Image.fromarray(
        rgba, skia.ColorType.kRGBA_8888_ColorType, skia.AlphaType.kPremul_AlphaType
    )


def draw_mask(canvas, mask):
    """Multiply what a layer of ``canvas`` holds by a mask's alpha (``kDstIn``).

    Outside the mask's rectangle the layer keeps its pixels: the mask covers the stroke's
    bounds, so that is only what lies outside the stroke.
    """
    import skia

    rect = skia.Rect.MakeXYWH(mask.x, mask.y, mask.width, mask.height)
    canvas.drawImageRect(mask_image(mask), rect, skia.SamplingOptions(skia.FilterMode.kLinear),
                         skia.Paint(BlendMode=skia.BlendMode.kDstIn))  # fmt: skip


__all__ = ["RESOLUTION", "TextureMask", "draw_mask", "encode_alpha_png", "mask_image",
           "texture_mask"]  # fmt: skip
