"""The built-in library of stroke definitions, built by our own code.

Every definition is written directly in definition coordinates (the backbone from (0, 0) to
(L, 0), the reference band ``|y| <= T/2``, y positive to the left of travel), as SVG path data
or as polylines computed here, and filled black so that a colourisation mode can turn it into
the stroke's colour.

========== ======================================================================================
name       picture
========== ======================================================================================
rectangle  the reference band itself, L = 100, T = 10: drawn along a stroke it is the plain strip
           with butt caps (the identity check)
taper      a lens: two cubic arcs meeting in points at both ends, reaching the band's edges at
           the middle
arrow      a shaft of 2/5 the thickness ending in a barbed arrowhead 6/5 the thickness wide;
           guides (0, 0.74): with ``fit="guides"`` the head keeps its shape
brush      an irregular blob: a blunt, uneven start swelling and thinning to a pointed tip, its
           edges wobbling by a fixed sum of sines (no random numbers: the same picture always);
           guides (0.1, 0.6): the start and the tip keep their shape
rope       one slanted strand between two S-curves, L = 20: repeated along a stroke, a twisted
           rope
chain      a pattern brush's side tile, L = 24, T = 10: a link seen flat (a stadium ring, even-odd
           hole) and the halves of the next link seen edge on (thin bars at both ends, meeting
           the neighbouring tiles'); ``meta["pattern"]`` names ``chain_corner`` as its outer and
           inner corner tiles (``marks/skeletal_pattern.py``)
chain_corner  a round ring, L = T = 10, with bar stubs at both ends: the chain's corner link
========== ======================================================================================
"""

from __future__ import annotations

import math
import os

import numpy as np

from linework.errors import DocumentError
from linework.skeletal.definition import PictureItem, StrokeDefinition, _subpaths_from_d

_CACHE = {}


def _from_d(name, d, length, thickness):
    items = [PictureItem(_subpaths_from_d(d), fill="#000000", fill_rule="nonzero")]
    return StrokeDefinition(items, float(length), float(thickness), name=name)


def _polygon_d(points):
    """SVG path data of a closed polygon (full precision, so the definition is exact)."""
    return "M" + " L".join(f"{x!r},{y!r}" for x, y in np.asarray(points, float).tolist()) + " Z"


def _rectangle():
    return _from_d("rectangle", "M0,-5 L100,-5 L100,5 L0,5 Z", 100, 10)


def _taper():
    # a cubic whose inner control points sit at height h peaks at 3h/4: h = 20/3 reaches 5
    h = 20.0 / 3.0
    d = (f"M0,0 C{100 / 3!r},{h!r} {200 / 3!r},{h!r} 100,0 "
         f"C{200 / 3!r},{-h!r} {100 / 3!r},{-h!r} 0,0 Z")  # fmt: skip
    return _from_d("taper", d, 100, 10)


def _arrow():
    d = _from_d("arrow", "M0,-2 L80,-2 L74,-6 L100,0 L74,6 L80,2 L0,2 Z", 100, 10)
    d.meta["guides"] = (0.0, 0.74)  # the head (from its barbs at x = 74) keeps its shape
    return d


def _brush():
    length, half = 100.0, 5.0
    x = np.linspace(0.0, length, 61)
    t = x / length
    # the body: blunt at the start (square root rise), fullest at a third, pointed at the end
    body = np.sqrt(np.clip(t / 0.08, 0, 1)) * (1.0 - t) ** 0.7 * 1.45
    # uneven edges, different on the two sides, as a dragged brush leaves them
    top = half * body * (1 + 0.12 * np.sin(2 * math.pi * 3.1 * t + 0.4)
                         + 0.06 * np.sin(2 * math.pi * 7.3 * t + 1.9))  # fmt: skip
    bottom = half * body * (1 + 0.10 * np.sin(2 * math.pi * 2.3 * t + 2.2)
                            + 0.07 * np.sin(2 * math.pi * 8.9 * t + 0.3))  # fmt: skip
    pts = np.vstack([np.column_stack([x, -bottom]), np.column_stack([x[::-1], top[::-1]])])
    d = _from_d("brush", _polygon_d(pts), length, 2 * half)
    d.meta["guides"] = (0.1, 0.6)  # the blunt start and the tapering tip keep their shape
    return d


def _rope():
    d = "M0,-5 L9,-5 C14,-5 14,5 19,5 L10,5 C5,5 5,-5 0,-5 Z"
    return _from_d("rope", d, 20, 10)


def _stadium(x0, x1, half, n=16):
    """A stadium's outline (two half circles of radius ``half`` joined by lines), CCW."""
    a = np.linspace(-0.5 * math.pi, 0.5 * math.pi, n)
    right = np.column_stack([x1 - half + half * np.cos(a), half * np.sin(a)])
    left = np.column_stack([x0 + half - half * np.cos(a), -half * np.sin(a)])
    return np.vstack([right, left])


def _items(parts):
    """Picture items of ``(path data, fill, fill rule)``."""
    return [PictureItem(_subpaths_from_d(d), fill=fill, fill_rule=rule)
            for d, fill, rule in parts]


def _chain():
    # the flat link: a ring 1..15 long, 9 wide, its hole 10 by 4; the edge-on link's halves
    ring = _polygon_d(_stadium(1.0, 15.0, 4.5)) + " " + _polygon_d(_stadium(4.0, 12.0, 2.0))
    bars = (_polygon_d([(0, -1.2), (3.5, -1.2), (3.5, 1.2), (0, 1.2)]) + " "
            + _polygon_d([(12.5, -1.2), (24, -1.2), (24, 1.2), (12.5, 1.2)]))
    out = StrokeDefinition(_items([(ring, "#000000", "evenodd"), (bars, "#303030", "nonzero")]),
                           24.0, 10.0, name="chain")
    out.meta["pattern"] = {"outer_corner": "chain_corner", "inner_corner": "chain_corner"}
    return out


def _chain_corner():
    a = np.linspace(0.0, 2.0 * math.pi, 40, endpoint=False)
    circle = np.column_stack([np.cos(a), np.sin(a)])
    ring = _polygon_d(np.array([5.0, 0.0]) + 4.5 * circle) + " " + _polygon_d(
        np.array([5.0, 0.0]) + 2.5 * circle)
    stubs = (_polygon_d([(0, -1.2), (1.5, -1.2), (1.5, 1.2), (0, 1.2)]) + " "
             + _polygon_d([(8.5, -1.2), (10, -1.2), (10, 1.2), (8.5, 1.2)]))
    return StrokeDefinition(_items([(stubs, "#303030", "nonzero"), (ring, "#000000", "evenodd")]),
                            10.0, 10.0, name="chain_corner")


_BUILDERS = {
    "rectangle": _rectangle,
    "taper": _taper,
    "arrow": _arrow,
    "brush": _brush,
    "rope": _rope,
    "chain": _chain,
    "chain_corner": _chain_corner,
}

NAMES = tuple(_BUILDERS)


def _starter(name):
    """The skeletal starter library's definition ``name`` (``skeletal/starter.py``), if any.

    That library (issue 5's pictures: brushes, pens, wood cut, fish...) is looked up after
    this one, so every picture linework ships can be a mark by name.
    """
    try:
        from linework.skeletal.starter import STARTER_NAMES, starter_definition
    except ImportError:
        return None
    if name not in STARTER_NAMES:
        return None
    key = ("starter", name)
    if key not in _CACHE:
        _CACHE[key] = starter_definition(name)
    return _CACHE[key]


def _all_names():
    try:
        from linework.skeletal.starter import STARTER_NAMES
    except ImportError:
        return NAMES
    return NAMES + tuple(n for n in STARTER_NAMES if n not in NAMES)


def builtin(name):
    """The built-in definition called ``name`` (built once, then shared: do not modify it).

    Names of the starter library (``skeletal/starter.py``) are found too.

    Raises
    ------
    DocumentError
        For a name the library does not have.
    """
    if name not in _BUILDERS:
        starter = _starter(name)
        if starter is not None:
            return starter
        raise DocumentError(
            f"unknown stroke definition {name!r} (built in: {', '.join(_all_names())}; "
            "or a definition JSON file)"
        )
    if name not in _CACHE:
        _CACHE[name] = _BUILDERS[name]()
    return _CACHE[name]


def resolve(definition):
    """A definition from a library name, a definition JSON file, or a definition itself.

    Parameters
    ----------
    definition : str, os.PathLike or StrokeDefinition

    Returns
    -------
    StrokeDefinition

    Raises
    ------
    DocumentError
        An unknown name, or a file that does not load.
    """
    if isinstance(definition, StrokeDefinition):
        return definition
    key = str(definition)
    if key in _BUILDERS or _starter(key) is not None:
        return builtin(key)
    if not (key.endswith(".json") or "/" in key or "\\" in key):
        return builtin(key)  # a mistyped name: the message lists the library
    try:  # cached per file version: a file rewritten in one session is read again
        stamp = os.stat(key).st_mtime_ns
    except OSError:
        stamp = None  # load() gives the error message
    cached = _CACHE.get(("file", key, stamp))
    if cached is None or stamp is None:
        try:
            cached = StrokeDefinition.load(key)
        except DocumentError as exc:
            msg = str(exc)  # every message names the file it is about
            raise DocumentError(msg if key in msg else f"{key}: {msg}") from None
        _CACHE[("file", key, stamp)] = cached
    return cached


def is_cached(definition):
    """Whether :func:`resolve` would give ``definition`` from its cache without reading: a
    library name, or a definition file unchanged since it was last read."""
    key = str(definition)
    if key in _BUILDERS or key in _CACHE or ("starter", key) in _CACHE:
        return True
    try:
        stamp = os.stat(key).st_mtime_ns
    except OSError:
        return False
    return ("file", key, stamp) in _CACHE


__all__ = ["NAMES", "builtin", "is_cached", "resolve"]
