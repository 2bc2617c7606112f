"""Colourisation of skeletal marks: the picture's colours from the stroke's, as art brushes do.

A picture colour ``p`` (sRGB, 0-1) becomes, for a stroke colour ``c``:

``"none"``
    ``p``: the picture's own colours.
``"tints"``
    ``c + Y (1 - c)`` with ``Y = 0.2126 r + 0.7152 g + 0.0722 b`` the luminance of ``p`` (Rec.
    709 weights on the sRGB values): black becomes ``c``, white stays white, a grey becomes
    the tint of ``c`` that lies ``Y`` of the way to white.
``"tints_and_shades"``
    black stays black, white stays white, and the greys between run from black through ``c``
    to white: ``2 Y c`` for ``Y <= 1/2`` (shades: mid grey, ``Y = 1/2``, is ``c`` itself),
    ``c + (2 Y - 1) (1 - c)`` above (tints).
``"hue_shift"``
    the picture's *key colour* ``k`` (the definition's ``meta["key_color"]``, a ``key_color``
    on the mark, or else the fill colour of the picture's largest area) becomes ``c``, and
    every other colour moves with it in HSV: its hue turns by ``h(c) - h(k)``, and its
    saturation and value move by ``w (s(c) - s(k))`` and ``w (v(c) - v(k))`` with the weight
    ``w = min(1, s(p) / s(k))``, clipped to [0, 1]. So ``k`` maps to ``c`` exactly, colours as
    saturated as the key or more take its full change, and greys (``s = 0``: black, white and
    every grey between) keep their colour, as Illustrator's hue shift keeps them. A grey key
    (``s(k) = 0``) gives no hue to shift from: the picture keeps its colours.
"""

from __future__ import annotations

import numpy as np

COLORIZE = ("tints", "none", "tints_and_shades", "hue_shift")
LUMA = np.array([0.2126, 0.7152, 0.0722])


def parse_colour(colour):
    """An SVG colour string (or RGB triple) as floats in [0, 1]; black if unreadable."""
    if colour is None:
        return np.zeros(3)
    if not isinstance(colour, str):
        return np.clip(np.asarray(colour, float).reshape(3), 0.0, 1.0)
    if len(colour) == 7 and colour.startswith("#"):
        try:
            return np.array([int(colour[i : i + 2], 16) for i in (1, 3, 5)]) / 255.0
        except ValueError:
            pass
    from svgelements import Color

    c = Color(colour)
    if c.value is None:
        return np.zeros(3)
    return np.array([c.red, c.green, c.blue], float) / 255.0


def rgb_to_hsv(rgb):
    """HSV (hue in [0, 1)) of RGB colours of shape (..., 3)."""
    rgb = np.asarray(rgb, float)
    mx = rgb.max(axis=-1)
    mn = rgb.min(axis=-1)
    d = mx - mn
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        h = np.where(mx == r, (g - b) / d, np.where(mx == g, 2.0 + (b - r) / d, 4.0 + (r - g) / d))
        s = np.where(mx > 0, d / mx, 0.0)
    h = np.where(d > 0, (h / 6.0) % 1.0, 0.0)
    return np.stack([h, s, mx], axis=-1)


def hsv_to_rgb(hsv):
    """RGB of HSV colours of shape (..., 3) (hue in turns)."""
    hsv = np.asarray(hsv, float)
    h, s, v = hsv[..., 0] % 1.0, hsv[..., 1], hsv[..., 2]
    i = np.floor(h * 6.0)
    f = h * 6.0 - i
    p, q, t = v * (1 - s), v * (1 - s * f), v * (1 - s * (1 - f))
    i = i.astype(np.int64) % 6
    table = np.stack([np.stack(x, axis=-1) for x in
                      ((v, t, p), (q, v, p), (p, v, t), (p, q, v), (t, p, v), (v, p, q))], axis=0)
    return np.take_along_axis(table, i[None, ..., None].repeat(3, axis=-1), axis=0)[0]


def colorize(picture, stroke, mode, key=None):
    """Colourise one picture colour for many stroke colours.

    Parameters
    ----------
    picture : ndarray of shape (3,)
    stroke : ndarray of shape (N, 3)
    mode : str
        One of :data:`COLORIZE` (see the module docstring).
    key : ndarray of shape (3,), optional
        The key colour (``"hue_shift"``).

    Returns
    -------
    ndarray of shape (N, 3)
    """
    stroke = np.atleast_2d(np.clip(np.asarray(stroke, float), 0.0, 1.0))
    p = np.clip(np.asarray(picture, float), 0.0, 1.0).reshape(1, 3)
    return colorize_many(np.broadcast_to(p, stroke.shape), stroke, mode, key)


def colorize_many(picture, stroke, mode, key=None):
    """Colourise picture colours for stroke colours, element by element (broadcast).

    The same formulas as :func:`colorize`, over whole arrays: an image's texels for one
    stroke colour, a gradient mesh's vertex colours for the stroke's colour at each vertex.

    Parameters
    ----------
    picture : ndarray of shape (..., 3)
    stroke : ndarray of shape (..., 3)
        Broadcast against ``picture``.
    mode : str
    key : ndarray of shape (3,), optional

    Returns
    -------
    ndarray of shape (..., 3)
        The broadcast shape.
    """
    p = np.clip(np.asarray(picture, float), 0.0, 1.0)
    c = np.clip(np.asarray(stroke, float), 0.0, 1.0)
    shape = np.broadcast_shapes(p.shape, c.shape)
    if mode == "none":
        return np.broadcast_to(p, shape).copy()
    if mode == "hue_shift":
        k = np.clip(np.asarray(key if key is not None else p, float), 0.0, 1.0)
        hk, sk, vk = np.moveaxis(rgb_to_hsv(k), -1, 0)
        if np.all(sk <= 0):
            return np.broadcast_to(p, shape).copy()
        hp, sp, vp = np.moveaxis(rgb_to_hsv(p), -1, 0)
        hc, sc, vc = np.moveaxis(rgb_to_hsv(c), -1, 0)
        with np.errstate(divide="ignore", invalid="ignore"):
            w = np.minimum(1.0, np.where(sk > 0, sp / sk, 0.0))
        out = np.stack(np.broadcast_arrays(hp + (hc - hk), np.clip(sp + w * (sc - sk), 0, 1),
                                           np.clip(vp + w * (vc - vk), 0, 1)), axis=-1)
        return np.broadcast_to(hsv_to_rgb(out), shape).copy()
    y = (p @ LUMA)[..., None]
    if mode == "tints_and_shades":
        return np.where(y <= 0.5, 2.0 * y * c, c + (2.0 * y - 1.0) * (1.0 - c))
    return np.broadcast_to(c + y * (1.0 - c), shape).copy()


def key_colour(definition, given=None):
    """The key colour of a definition for ``"hue_shift"`` (see the module docstring).

    Parameters
    ----------
    definition : StrokeDefinition
    given : str or sequence of float, optional
        A key colour named on the mark; it wins over the definition's own.

    Returns
    -------
    ndarray of shape (3,)
    """
    if given is not None:
        return parse_colour(given)
    if definition.meta.get("key_color") is not None:
        return parse_colour(definition.meta["key_color"])
    best, area = None, -1.0
    for item in definition.items:
        colour = item.fill or item.stroke
        if not colour:
            continue
        a = 0.0
        for sp in item.subpaths:
            # the control polygon's area: exact for lines, close enough to rank the items
            p = np.vstack([sp.ctrl[:, 0], sp.ctrl[-1:, 3]])
            a += 0.5 * abs(float(np.sum(p[:-1, 0] * p[1:, 1] - p[1:, 0] * p[:-1, 1])))
        if a > area:
            best, area = colour, a
    return parse_colour(best)


__all__ = ["COLORIZE", "LUMA", "colorize", "colorize_many", "hsv_to_rgb", "key_colour",
           "parse_colour", "rgb_to_hsv"]  # fmt: skip
