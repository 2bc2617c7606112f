"""Plain renderings of a Drawing: each visible run of a stroke as a polyline of its mean
width and colour. (The full mark backend, with varying width, media and textures, builds on
the same Drawing.)"""

from __future__ import annotations

import numpy as np


def _runs(stroke):
    """Index ranges (start, stop) of the stroke's visible runs of two or more vertices."""
    v = np.asarray(stroke.visible, bool)
    n = len(v)
    if n < 2:
        return []
    seg = v[:-1] & v[1:]
    out, start = [], None
    for i, ok in enumerate(seg.tolist()):
        if ok and start is None:
            start = i
        elif not ok and start is not None:
            out.append((start, i + 1))
            start = None
    if start is not None:
        out.append((start, n))
    return out


def _style(stroke, lo, hi):
    width = float(np.mean(stroke.thickness[lo:hi].sum(axis=1)))
    rgb = np.clip(np.mean(stroke.color[lo:hi], axis=0), 0, 1)
    alpha = float(np.clip(np.mean(stroke.alpha[lo:hi]), 0, 1))
    return max(width, 0.0), rgb, alpha


def drawing_to_svg(drawing):
    """SVG text: one group per layer (Inkscape layers), one path per visible run."""
    h = drawing.height
    out = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" '
        f'xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" '
        f'width="{drawing.width}" height="{h}" viewBox="0 0 {drawing.width} {h}">',
        f'<rect width="{drawing.width}" height="{h}" fill="white"/>',
    ]
    for k, layer in enumerate(drawing.layers):
        out.append(f'<g id="layer{k}" inkscape:groupmode="layer" inkscape:label="{layer.name}">')
        for s in layer.strokes:
            for lo, hi in _runs(s):
                width, rgb, alpha = _style(s, lo, hi)
                pts = s.points[lo:hi]
                d = "M" + " L".join(f"{x:.2f},{h - y:.2f}" for x, y in pts)
                colour = "#" + "".join(f"{int(round(c * 255)):02x}" for c in rgb)
                out.append(
                    f'<path d="{d}" fill="none" stroke="{colour}" stroke-opacity="{alpha:.3f}" '
                    f'stroke-width="{width:.3f}" stroke-linecap="butt" stroke-linejoin="round"/>'
                )
        out.append("</g>")
    out.append("</svg>")
    return "\n".join(out) + "\n"


def drawing_to_png(drawing, scale=1.0):
    """PNG bytes (skia, antialiased)."""
    import skia

    w = max(1, round(drawing.width * scale))
    h = max(1, round(drawing.height * scale))
    surface = skia.Surface(w, h)
    canvas = surface.getCanvas()
    canvas.clear(skia.ColorWHITE)
    for layer in drawing.layers:
        for s in layer.strokes:
            for lo, hi in _runs(s):
                width, rgb, alpha = _style(s, lo, hi)
                r, g, b = (int(round(c * 255)) for c in rgb)
                paint = skia.Paint(
                    AntiAlias=True,
                    Style=skia.Paint.kStroke_Style,
                    StrokeWidth=width * scale,
                    StrokeJoin=skia.Paint.kRound_Join,
                    Color=skia.Color(r, g, b, int(round(alpha * 255))),
                )
                pts = s.points[lo:hi]
                path = skia.Path()
                path.moveTo(pts[0, 0] * scale, (drawing.height - pts[0, 1]) * scale)
                for x, y in pts[1:]:
                    path.lineTo(x * scale, (drawing.height - y) * scale)
                canvas.drawPath(path, paint)
    return bytes(surface.makeImageSnapshot().encodeToData())
