"""PDF of a Drawing through skia's PDF back end.

The page is white and the strokes are drawn as vector paths (``raster.draw_drawing`` with
``inverted=False``): the media become PDF blend modes (HUMID multiply, DRY darken, OPAQUE
normal). A stroke whose colour or alpha varies is drawn as pieces of one colour (as in SVG) in
a group blended with its medium. A textured stroke is drawn the same way, its group multiplied
by the texture as a soft mask (``/SMask``): an image of the texture's alpha laid along the
stroke by the raster renderer's own mesh, at ``texture_masks.RESOLUTION`` pixels per point
(``texture_masks.py``; skia's PDF back end drops meshes, so the raster path cannot be used as
it is). One drawing pixel is one PDF point unless ``scale`` says otherwise.
"""

from __future__ import annotations

from linework.errors import RenderError
from linework.marks.raster import draw_drawing


def render_pdf(drawing, scale=1.0, paper=None):
    """PDF bytes of a drawing (one page).

    Parameters
    ----------
    drawing : Drawing
    scale : float
        PDF points per drawing pixel.
    paper : str, ndarray of shape (H, W) or None
        A paper texture multiplied over the page at the end (see ``raster.render_surface``).

    Returns
    -------
    bytes

    Raises
    ------
    RenderError
    """
    import numpy as np
    import skia

    from linework.marks.raster import _paper_image

    if not scale > 0 or not np.isfinite(scale):
        raise RenderError(f"scale must be a positive number, not {scale}")
    image = _paper_image(paper) if paper is not None else None
    stream = skia.DynamicMemoryWStream()
    doc = skia.PDF.MakeDocument(stream, Creator="linework")
    canvas = doc.beginPage(drawing.width * scale, drawing.height * scale)
    try:
        canvas.drawColor(skia.ColorWHITE)
        draw_drawing(canvas, drawing, scale, inverted=False)
        if image is not None:
            shader = image.makeShader(skia.TileMode.kRepeat, skia.TileMode.kRepeat,
                                      skia.SamplingOptions(skia.FilterMode.kLinear))  # fmt: skip
            canvas.drawPaint(skia.Paint(Shader=shader, BlendMode=skia.BlendMode.kMultiply))
    except BaseException:
        # a document left open with its page crashes the interpreter when freed (skia 144)
        del canvas
        doc.abort()
        raise
    doc.endPage()
    doc.close()
    return bytes(stream.detachAsData())
