"""Small drawings for the mark back-end tests."""

import numpy as np

from linework.marks.drawing import Drawing, DrawingLayer, DrawingStroke


def stroke(points, width=4.0, color=(0.0, 0.0, 0.0), alpha=1.0, **kw):
    """A stroke of constant (or per-vertex, when arrays are given) width, colour and alpha."""
    pts = np.asarray(points, float).reshape(-1, 2)
    n = len(pts)
    w = np.broadcast_to(np.asarray(width, float), (n,))
    col = np.broadcast_to(np.asarray(color, float), (n, 3)).copy()
    a = np.broadcast_to(np.asarray(alpha, float), (n,)).copy()
    vis = np.asarray(kw.pop("visible", np.ones(n, bool)), bool)
    return DrawingStroke(pts, np.column_stack([w / 2, w / 2]), col, a, vis, **kw)


def drawing(strokes, width=80, height=60, name="lines"):
    return Drawing(width, height, [DrawingLayer(name, list(strokes))])


def grey(pixels):
    """Mean of RGB, 0-255 float."""
    return pixels[..., :3].astype(float).mean(axis=-1)


def at(pixels, height, x, y):
    """The grey level at Freestyle point (x, y) (y up) of a scale-1 rendering."""
    return grey(pixels)[int(height - y), int(x)]
